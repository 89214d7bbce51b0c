//! The FMU's model: the estimator, its parameters and inputs, and the
//! fixed-period stepping inside `fmi2DoStep`.
use crate::calibration_file;
use crate::variables::VARIABLES;
use estimator::{Estimator, Input, Output, Params};
use fmi2::clock::TickClock;
use fmi2::variables::{units, BaseUnit, DisplayUnit, Unit};
use fmi2::{
    DefaultExperiment, Fmi2Error, Fmi2Result, InstantiateContext, Log, Model, ModelInfo, Variable,
};
use serde::{Deserialize, Serialize};

/// Most internal periods one `fmi2DoStep` may run (10⁷: 10 000 s at 1 kHz),
/// so a mistyped step size is refused instead of hanging the importer.
pub const MAX_TICKS_PER_STEP: u64 = 10_000_000;

/// One FMU instance's whole state: a plain value, cloned for
/// `fmi2GetFMUstate` and written with postcard for serialization.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Mechanoreception {
    /// Parameters as set by the importer (validated when the estimator is built).
    pub params: Params<f64>,
    /// Inputs, held constant over a communication step.
    pub input: Input<f64>,
    /// Built at `fmi2ExitInitializationMode`.
    pub est: Option<Estimator<f64>>,
    /// Internal periods since the start time.
    pub clock: Option<TickClock>,
    /// Outputs after the last internal period (zero before initialization).
    pub out: Output<f64>,
    /// The implausible-absolute-pressure warning was logged (once per
    /// instance; not part of a serialized state, so a restored instance may
    /// warn once more).
    #[serde(skip)]
    pub warned_gauge: bool,
}

/// Below this an input declared absolute (`gauge_inputs` false) cannot be a
/// chamber pressure of this gripper: the active chamber is fed from the
/// supply and exhausted to the atmosphere, and Boyle's law keeps the sealed
/// chamber within about 0.8-1.2 P0 over the slider's stroke (Eq. 22 with
/// y in stop.y_min..stop.y_max), so both stay near 100 kPa absolute. A gauge
/// reading of either chamber at rest is near 0, far below it.
pub const IMPLAUSIBLE_ABSOLUTE_PA: f64 = 20e3;

/// The one warning for gauge readings fed to absolute inputs, which is what
/// connecting GripperPlant's P1, P2 (gauge by default, sensor.gauge) to
/// these inputs by name gives unless gauge_inputs is set.
#[cold]
fn warn_gauge_as_absolute(log: &Log, name: &str, value: f64) {
    log.warning(&format!(
        "{name} = {value} Pa is not a plausible absolute pressure (below {} kPa; both chambers stay near \
         atmospheric): it looks like a gauge reading. Set the parameter gauge_inputs = true if the sensors \
         report gauge pressure (GripperPlant's P1 and P2 do by default, sensor.gauge = true); until then \
         y and F_e are wrong. Logged once per instance.",
        IMPLAUSIBLE_ABSOLUTE_PA / 1e3
    ));
}

const fn u(name: &'static str, kg: i8, m: i8, s: i8) -> Unit {
    Unit {
        name,
        base: BaseUnit {
            kg,
            m,
            s,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
        },
        display: &[],
    }
}
const NO_DISPLAY: &[DisplayUnit] = &[];
/// Units of the odd-polynomial coefficients k3 (N/m³) and k5 (N/m⁵).
const N_PER_M3: Unit = Unit {
    display: NO_DISPLAY,
    ..u("N/m3", 1, -2, -2)
};
const N_PER_M5: Unit = Unit {
    display: NO_DISPLAY,
    ..u("N/m5", 1, -4, -2)
};

/// Unit of the supervision's rate limits `faults.max_rate_*`.
const PA_PER_S: Unit = Unit {
    display: &[DisplayUnit {
        name: "kPa/s",
        factor: 1e-3,
        offset: 0.0,
    }],
    ..u("Pa/s", 1, -1, -3)
};

/// Unit of the piston area's slope `actuator.dA_eff_dy` (m²/m; 1 m²/m = 1000 mm²/mm).
const M2_PER_M: Unit = Unit {
    display: &[DisplayUnit {
        name: "mm2/mm",
        factor: 1e3,
        offset: 0.0,
    }],
    ..u("m2/m", 0, 1, 0)
};

/// Unit of the stop's speed term `stop.sigma_speed` (N per m/s).
const N_S_PER_M: Unit = Unit {
    display: NO_DISPLAY,
    ..u("N.s/m", 1, 0, -1)
};

/// Unit of the tube's sonic conductance `actuator.C_tube` (ISO 6358,
/// m³/(s Pa); valve and fitting catalogues give dm³/(s bar) = 1e-8 m³/(s Pa)).
const M3_PER_S_PA: Unit = Unit {
    display: &[DisplayUnit {
        name: "dm3/(s bar)",
        factor: 1e8,
        offset: 0.0,
    }],
    ..u("m3/(s Pa)", -1, 4, 1)
};

const UNITS: &[Unit] = &[
    units::PA,
    units::M,
    units::N,
    units::RAD,
    units::N_PER_M,
    units::S,
    units::M_PER_S,
    units::M2,
    units::KG,
    units::KG_M2,
    units::PER_S,
    units::N_PER_S,
    units::RAD_PER_S,
    N_PER_M3,
    N_PER_M5,
    PA_PER_S,
    M2_PER_M,
    N_S_PER_M,
    M3_PER_S_PA,
];

const DOCUMENTATION: &str = "\
This FMU gives a pneumatic soft gripper a sense of touch from the two pressure sensors it already has. \
The gripper is driven by a linear actuator made of two bellows mounted antagonistically: the active \
chamber is inflated and exhausted through two valves, the passive chamber is sealed. From the pressure \
of the sealed chamber Boyle's law gives the actuator displacement y (Eq. 22); the six-bar linkage maps \
y to the crank angle theta and the fingertip position x_f (Eq. A1-A11); a momentum observer on the \
linkage dynamics (Eq. 23-34) turns the actuator force A_eff (P1 - P2) into the external contact force \
F_e; contact, contact loss and the object's stiffness follow from F_e and y. With both valves closed \
(passive mode) the active chamber gives a second displacement measurement, and persistent \
disagreement between the two flags a leak.

Transients and end stops. The observer gain rises from observer.K_O towards observer.K_max while the \
observer's mean innovation (and the velocity filter's) is more than observer.n_sigma of its noise level \
away from zero, so a fast force rise is followed without the noise of a fast fixed gain. With \
observer.lag_match (off by default) the K_O part compares the momentum with the model's prediction given \
the velocity filter's lag: a slider swinging freely on the sealed chambers then reads no force from that \
lag, but F_e answers the pressures some 5 ms later, so it is not for closed force loops. F_e_sigma is \
the 1-sigma uncertainty of F_e: observer.sigma_model, the sensor noise through the observer at its \
present gain, and the lag of a transient not yet caught up; on the simulated gripper the true force \
lies within +-2 F_e_sigma 92.7-99.0 % of each whole run with an object. While y is within stop.band of \
stop.y_min or stop.y_max, and for stop.hold after it last was (the bounces), at_stop is true and the \
stop's force is not reported as an object's: F_e is the external force alone, held from the estimate \
before the arrival (its F_e_sigma growing by stop.drift per second), changed only by evidence beyond the \
observer's error, which grows with speed (stop.sigma_speed), and never past the side a stop leaves open \
(at most 0 at the upper stop, so a hand squeezing the fingers shut shows; at least 0 at the lower). A \
slider that leaves the stop after resting on it (speed below stop.v_rest) voids a held force, which the \
stop carried, and F_e is the observer's again. While the slider bounces in the band, and for \
6 / observer.omega_v after an impact (15 ms at the default) while the velocity filter still carries the \
impact's momentum, a reading on the stop's side is not taken for the object's force; the force held \
from the arrival is corrected by the observer's speed error there (stop.sigma_speed times the speed). \
Contact is not declared at a stop; reaching the closing \
stop (stop.y_max) during a contact ends it, as a contact loss when the exhaust valve is closed (the \
fingers closed through where the object was); at the opening stop the touch that forces the fingers \
open goes on. While the fingers open fast, the contact decision takes F_e less the observer's speed \
error (stop.sigma_speed times the speed beyond stop.v_rest); a contact onset also needs F_e to stand \
detect.onset_sigmas times F_e_sigma above zero (a force the estimator cannot tell from none is not a \
contact), and a contact loss needs the fingertip past the place where the touch held it \
(detect.loss_hold_tau).

Inputs are held constant over a communication step. Inside fmi2DoStep the estimator runs at its \
fixed period observer.dt: a step of any length runs the whole periods that fall into it and carries \
the remainder to the next step, so no time is lost or gained however the importer chooses its steps. \
Outputs are those after the last internal period. Pressures are absolute unless gauge_inputs is set; \
an input below 20 kPa while they are declared absolute is a gauge reading (GripperPlant's sensors are \
gauge by default) and is logged once as a warning that names gauge_inputs. \
Parameters are validated when initialization ends; tunable ones may be changed while stepping and are \
validated again, keeping the old value if the new one is refused. An optional resources/calibration.toml \
with a [calib] table overrides the calibration defaults at instantiation.

Equation numbers refer to the paper below; corrections to misprinted equations are applied as listed in \
the project's ERRATA.";

impl Mechanoreception {
    fn build(ctx: &InstantiateContext) -> Result<(Self, Option<calibration_file::Origin>), String> {
        let mut params = Params::<f64>::default();
        let origin = match &ctx.resource_dir {
            Some(dir) => {
                calibration_file::apply(&dir.join(calibration_file::FILE_NAME), &mut params)?
            }
            None => None,
        };
        let model = Mechanoreception {
            input: Input {
                p1: params.p_atm,
                p2: params.p_atm,
                valve_inflate: false,
                valve_exhaust: false,
                gravity_dir: 1.0,
                dt: params.observer.dt,
            },
            params,
            est: None,
            clock: None,
            out: Output::default(),
            warned_gauge: false,
        };
        Ok((model, origin))
    }
}

/// The one warning for a gauge reading fed to absolute inputs, once an
/// input is below [`IMPLAUSIBLE_ABSOLUTE_PA`]. A gauge reading lies between
/// -p_atm (vacuum) and a few hundred kPa; only one below 20 kPa gives it
/// away. NaN, infinities and readings below -p_atm are bad samples
/// (sensor_fault), not a wrong setting, and get no hint.
#[cold]
#[inline(never)]
fn check_gauge(input: &Input<f64>, p_atm: f64, warned: &mut bool, log: &Log) {
    let low = [("P1", input.p1), ("P2", input.p2)]
        .into_iter()
        .find(|(_, p)| p.is_finite() && *p >= -p_atm && *p < IMPLAUSIBLE_ABSOLUTE_PA);
    if let Some((name, p)) = low {
        *warned = true;
        warn_gauge_as_absolute(log, name, p);
    }
}

/// What running on the built-in constants means, for the warning.
const UNCALIBRATED: &str = "the estimator runs on the built-in constants of the paper's gripper \
(S = 58.658 mm, k_a = 2.3167 N/mm, A_eff = pi d^2/4, tau_th = 1 s). On any other gripper y is then off \
by up to millimetres and F_e by up to newtons, and sensor faults may be flagged. Calibrate it on the rig \
(`mechano calibrate`, README: Calibrating a real gripper) and package with `fmu-build --calibration`, \
or set the calib.* and actuator.* parameters";

/// The one instantiate message about the calibration (see `instantiate_logged`).
#[cold]
fn calibration_note(
    ctx: &InstantiateContext,
    origin: Option<&calibration_file::Origin>,
    log: &Log,
) {
    use calibration_file::Origin;
    let file = format!("resources/{}", calibration_file::FILE_NAME);
    match origin {
        None if ctx.resource_dir.is_none() => log.warning(&format!(
            "uncalibrated: no fmuResourceLocation was given, so {file} cannot be read and {UNCALIBRATED}."
        )),
        None => log.warning(&format!("uncalibrated: there is no {file}, so {UNCALIBRATED}.")),
        Some(Origin::Unrecorded) => log.warning(&format!(
            "{file} does not record which experiments it came from (no [calibration] table; \
             `mechano calibrate` writes one); whatever it does not set keeps the built-in value, and if it \
             holds the built-in values {UNCALIBRATED}."
        )),
        Some(Origin::Recorded(p)) if p.experiments.is_empty() => {
            log.warning(&format!("uncalibrated: {file} records no experiments (it is fmu-build's default file), so {UNCALIBRATED}."))
        }
        Some(Origin::Recorded(p)) => {
            let date = p.date.as_deref().unwrap_or("an unrecorded date");
            let missing = p.missing();
            if missing.is_empty() {
                log.event(&format!("calibrated on {date} from {} ({file})", p.describe()));
            } else {
                // What each missing experiment would have measured.
                let kept: Vec<&str> = missing
                    .iter()
                    .map(|e| match *e {
                        "displacement" => "calib.S, calib.P0",
                        "force" => "calib.k_a, calib.k1, calib.k3, calib.k5",
                        "area" => "actuator.A_eff, actuator.dA_eff_dy",
                        _ => "calib.tau_th",
                    })
                    .collect();
                log.warning(&format!(
                    "partly calibrated: {file} was calibrated on {date} from {}, but not from {} data, so {} \
                     keep the built-in values of the paper's gripper",
                    p.describe(),
                    missing.join(", "),
                    kept.join(", ")
                ));
            }
        }
    }
}

impl Model for Mechanoreception {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Mechanoreception",
        model_identifier: "Mechanoreception",
        description: "Pressure-only proprioception and contact sensing for an antagonistic-bellows soft gripper",
        documentation: DOCUMENTATION,
        references: &["\"Mechanoreception for Soft Robots via Intuitive Body Cues\": the paper whose equations (Eq. n, An) this FMU implements, with the corrections of the project's ERRATA."],
        author: "mechanoreception project",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: concat!("mechanoreception-fmu ", env!("CARGO_PKG_VERSION"), " (Rust fmi2 layer)"),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3, tolerance: None },
        log_categories: &[],
        units: UNITS,
    };

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    /// Default parameters (`Params::default()`), then the calibration file if
    /// the resources folder has one.
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        Self::build(ctx).map(|(m, _)| m)
    }

    /// As `instantiate`, and says once whether the instance is calibrated:
    /// a warning when it runs on built-in constants (wrong by millimetres and
    /// newtons on another gripper), otherwise when and from what.
    fn instantiate_logged(ctx: &InstantiateContext, log: &Log) -> Result<Self, String> {
        let (model, origin) = Self::build(ctx)?;
        calibration_note(ctx, origin.as_ref(), log);
        Ok(model)
    }

    fn exit_initialization(&mut self, start_time: f64, _log: &Log) -> Fmi2Result<()> {
        let est = Estimator::new(self.params).map_err(|e| Fmi2Error::error(e.to_string()))?;
        self.clock = Some(TickClock::new(start_time, self.params.observer.dt)?);
        self.out = est.output();
        self.est = Some(est);
        Ok(())
    }

    /// Rebuilds the estimator with the new tunable values (full validation)
    /// and carries its state over, so a retuned observer continues where it was.
    fn parameters_changed(&mut self, _log: &Log) -> Fmi2Result<()> {
        let mut est = Estimator::new(self.params).map_err(|e| Fmi2Error::error(e.to_string()))?;
        if let Some(old) = &self.est {
            est.set_state(*old.state())
                .map_err(|e| Fmi2Error::error(e.to_string()))?;
        }
        self.est = Some(est);
        Ok(())
    }

    #[inline(always)]
    fn do_step(&mut self, t_end: f64, h: f64, log: &Log) -> Fmi2Result<()> {
        let (Some(est), Some(clock)) = (self.est.as_mut(), self.clock.as_mut()) else {
            return Err(Fmi2Error::error(
                "the estimator was not built (fmi2ExitInitializationMode missing)",
            ));
        };
        let n = clock.due(t_end);
        if n > MAX_TICKS_PER_STEP {
            return Err(Fmi2Error::error(format!(
                "a step of {h} s would run {n} internal periods of {} s; at most {MAX_TICKS_PER_STEP} per step",
                clock.dt
            )));
        }
        self.input.dt = clock.dt;
        // Two comparisons on every step (NaN fails them): only a reading
        // below the limit needs the closer look, which is cold.
        if (self.input.p1 < IMPLAUSIBLE_ABSOLUTE_PA || self.input.p2 < IMPLAUSIBLE_ABSOLUTE_PA)
            && !self.params.gauge_inputs
            && !self.warned_gauge
        {
            check_gauge(&self.input, self.params.p_atm, &mut self.warned_gauge, log);
        }
        // The inputs are held over the step: one new reading, checked once
        // against the time since the previous one (the supervision's clock).
        let readings = est.check_readings(&self.input, h);
        let mut flags = (self.out.contact, self.out.contact_lost);
        for _ in 0..n {
            self.out = est.step_checked(&self.input, readings);
            clock.ticks += 1;
            if (self.out.contact, self.out.contact_lost) != flags {
                flags = (self.out.contact, self.out.contact_lost);
                log_flags(log, clock, &self.out);
            }
        }
        Ok(())
    }

    /// The estimator's defaults as `resources/calibration.toml`, so a user
    /// sees in the package what a calibration file holds.
    fn default_resources() -> Vec<(&'static str, Vec<u8>)> {
        vec![(calibration_file::FILE_NAME, calibration_file::default_toml().into_bytes())]
    }

    /// A calibration file goes through the parser instantiation uses.
    fn check_resource(name: &str, contents: &[u8]) -> Result<(), String> {
        if name != calibration_file::FILE_NAME {
            return Err(format!(
                "resources/{name} is not a file Mechanoreception reads (it reads resources/{})",
                calibration_file::FILE_NAME
            ));
        }
        let text = std::str::from_utf8(contents).map_err(|e| format!("is not UTF-8 text: {e}"))?;
        calibration_file::parse(text, &mut Params::<f64>::default()).map(|_| ())
    }
}

/// The `logEvents` line for a change of the contact flags (cold: a few per grasp).
#[cold]
fn log_flags(log: &Log, clock: &TickClock, out: &Output<f64>) {
    if log.is_enabled(fmi2::logging::LOG_EVENTS) {
        log.event(&format!(
            "t = {} s: contact {}, contact_lost {}, F_e = {} N, y = {} m",
            clock.last_tick_time(),
            out.contact,
            out.contact_lost,
            out.F_e,
            out.y
        ));
    }
}
