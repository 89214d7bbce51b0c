//! The variable table of the Mechanoreception FMU: the one declaration from
//! which the model description, the GUID, the documentation and the get/set
//! dispatch all come.
//!
//! Value references are grouped so that a new estimator parameter gets the
//! next free number of its group without disturbing the others:
//! inputs 0–9, outputs 10–49, top-level parameters 100–199, `bellows.*` 200,
//! `calib.*` 300, `actuator.*` 400, `linkage.*` 500, `observer.*` 600,
//! `detect.*` 700, `passive.*` 800, `faults.*` 900, `stop.*` 1000.
//!
//! Parameter names are the field paths of `estimator::Params` (the [`param!`]
//! macro derives the name from the path, so they cannot drift apart), and a
//! test checks that every field of `Params` has exactly one row.
//!
//! Variability is chosen per physics: geometry, masses, the bellows and the
//! internal period are `fixed` (they shape the estimator's structure);
//! calibration constants, the observer gain and bandwidth, detection
//! thresholds and sensor limits are `tunable` (they are what one adjusts
//! while watching a running gripper; every change is validated by rebuilding
//! the estimator, keeping its state).
use crate::model::Mechanoreception;
use estimator::estimator::SpringKind;
use fmi2::{Dependencies, Variability::*, Variable};

type V = Variable<Mechanoreception>;

/// A Real parameter whose FMI name is its path in `Params`.
macro_rules! param {
    ($vr:literal, $var:ident, $head:ident $(. $tail:ident)*) => {
        V::real_param(
            concat!(stringify!($head) $(, ".", stringify!($tail))*),
            $vr,
            $var,
            |m| m.params.$head$(.$tail)*,
            |m, v| m.params.$head$(.$tail)* = v,
        )
    };
}

/// A Boolean parameter whose FMI name is its path in `Params`.
macro_rules! bool_param {
    ($vr:literal, $var:ident, $head:ident $(. $tail:ident)*) => {
        V::bool_param(
            concat!(stringify!($head) $(, ".", stringify!($tail))*),
            $vr,
            $var,
            |m| m.params.$head$(.$tail)*,
            |m, v| m.params.$head$(.$tail)* = v,
        )
    };
}

/// `calib.spring_model` as an Integer (0 linear, 1 analytic, 2 odd polynomial).
pub fn spring_code(k: SpringKind) -> i32 {
    match k {
        SpringKind::Linear => 0,
        SpringKind::Analytic => 1,
        SpringKind::OddPolynomial => 2,
    }
}

/// Inverse of [`spring_code`]; `None` outside 0..=2.
pub fn spring_kind(code: i32) -> Option<SpringKind> {
    match code {
        0 => Some(SpringKind::Linear),
        1 => Some(SpringKind::Analytic),
        2 => Some(SpringKind::OddPolynomial),
        _ => None,
    }
}

/// Outputs only change inside `fmi2DoStep`: no direct feedthrough.
const NO_FEEDTHROUGH: Dependencies = Dependencies::None;

/// The table (order = order in the model description).
pub static VARIABLES: &[V] = &[
    // ---- inputs ----
    V::real_input("P1", 0, |m| m.input.p1, |m, v| m.input.p1 = v)
        .units("Pa", "kPa")
        .describe("Pressure of the active chamber (absolute; gauge if gauge_inputs)"),
    V::real_input("P2", 1, |m| m.input.p2, |m, v| m.input.p2 = v)
        .units("Pa", "kPa")
        .describe("Pressure of the sealed passive chamber (absolute; gauge if gauge_inputs)"),
    V::bool_input("valve_inflate", 2, |m| m.input.valve_inflate, |m, v| m.input.valve_inflate = v)
        .describe("Inflation valve of the active chamber is open"),
    V::bool_input("valve_exhaust", 3, |m| m.input.valve_exhaust, |m, v| m.input.valve_exhaust = v)
        .describe("Exhaust valve of the active chamber is open (both closed: passive mode)"),
    V::real_input("gravity_dir", 4, |m| m.input.gravity_dir, |m, v| m.input.gravity_dir = v)
        .min(-1.0)
        .max(1.0)
        .describe("-Y_G.Z_U: 1 when the gripper points down, 0 horizontal (A23)"),
    // ---- outputs ----
    V::real_output("y", 10, |m| m.out.y).units("m", "mm").depends(NO_FEEDTHROUGH).describe("Actuator displacement (> 0 closes the fingers), Eq. 22"),
    V::real_output("y_dot", 11, |m| m.out.y_dot).units("m/s", "mm/s").depends(NO_FEEDTHROUGH).describe("Actuator velocity"),
    V::real_output("theta", 12, |m| m.out.theta).units("rad", "deg").depends(NO_FEEDTHROUGH).describe("Crank angle from the inverse of A7"),
    V::real_output("x_f", 13, |m| m.out.x_f).units("m", "mm").depends(NO_FEEDTHROUGH).describe("Right fingertip position (contour trace)"),
    V::real_output("F_e", 14, |m| m.out.F_e).unit("N").depends(NO_FEEDTHROUGH).describe("External contact force per finger from the momentum observer, Eq. 27-34"),
    V::real_output("stiffness", 15, |m| m.out.stiffness).units("N/m", "N/mm").depends(NO_FEEDTHROUGH).describe("Object stiffness per finger since contact onset"),
    V::bool_output("contact", 16, |m| m.out.contact).depends(NO_FEEDTHROUGH).describe("Contact established (debounced F_e > detect.mu_cd)"),
    V::bool_output("contact_lost", 17, |m| m.out.contact_lost).depends(NO_FEEDTHROUGH).describe("Contact loss latched (dF_e/dt < detect.mu_cld)"),
    V::bool_output("stiffness_valid", 18, |m| m.out.stiffness_valid).depends(NO_FEEDTHROUGH).describe("Compression since onset reached detect.min_travel"),
    V::bool_output("leak_suspected", 19, |m| m.out.leak_suspected).depends(NO_FEEDTHROUGH).describe("The two passive-mode displacement estimates disagree persistently"),
    V::bool_output("sensor_fault", 20, |m| m.out.sensor_fault).depends(NO_FEEDTHROUGH).describe("Last sample rejected (last valid output repeated), y beyond the linkage's reach, or a sensor offset being compensated"),
    V::real_output("F_e_sigma", 21, |m| m.out.F_e_sigma).unit("N").depends(NO_FEEDTHROUGH).describe("1-sigma uncertainty of F_e: observer.sigma_model, the sensor noise through the observer at its present gain, and the lag of a transient not yet caught up"),
    V::bool_output("at_stop", 22, |m| m.out.at_stop).depends(NO_FEEDTHROUGH).describe("The slider is at (or bouncing on) an end stop: y within stop.band of stop.y_min or stop.y_max, or was less than stop.hold ago. The stop's force is not reported: F_e is 0 during the impact and bounces; resting on the stop, F_e is the bound a one-way stop leaves (at most 0 at the upper stop, at least 0 at the lower); no contact is declared"),
    // ---- top-level parameters ----
    param!(100, Tunable, p_atm).units("Pa", "kPa").min(0.0).describe("Atmospheric pressure, added to gauge inputs (ERRATA 5)"),
    bool_param!(101, Fixed, gauge_inputs).describe("P1 and P2 are gauge pressures (true) or absolute (false)"),
    param!(102, Tunable, p_min).units("Pa", "kPa").min(0.0).describe("Lowest plausible absolute sensor pressure; below is a sensor fault"),
    param!(103, Tunable, p_max).units("Pa", "kPa").min(0.0).describe("Highest plausible absolute sensor pressure; above is a sensor fault"),
    // ---- bellows (Table 1) ----
    param!(200, Fixed, bellows.d).units("m", "mm").min(0.0).describe("Inner (clamped) diameter d"),
    param!(201, Fixed, bellows.t).units("m", "mm").min(0.0).describe("Wall thickness t"),
    param!(202, Fixed, bellows.N).min(1.0).describe("Number of convolutions N"),
    param!(203, Fixed, bellows.D0).units("m", "mm").min(0.0).describe("Initial outer diameter D0"),
    param!(204, Fixed, bellows.h0).units("m", "mm").min(0.0).describe("Initial length of one convolution h0"),
    param!(205, Fixed, bellows.E).units("Pa", "kPa").min(0.0).describe("Young's modulus E of the wall"),
    param!(206, Fixed, bellows.mu).min(0.0).max(0.5).describe("Poisson's ratio of the wall"),
    // ---- calibration ----
    param!(300, Tunable, calib.S).units("m", "mm").min(0.0).describe("Effective length of the passive chamber S2 = N h0 + S_inactive (Eq. 22, ERRATA 5)"),
    param!(301, Tunable, calib.P0).units("Pa", "kPa").min(0.0).describe("Rest pressure of the passive chamber P0,2 (absolute)"),
    bool_param!(302, Fixed, calib.tare_at_init).describe("Take P0,2 from the first valid P2 sample (gripper at rest at start-up)"),
    param!(303, Tunable, calib.tau_th).units("s", "ms").min(0.0).describe("Thermal time constant of the sealed chamber; 0 = isothermal Eq. 22 (ERRATA 6)"),
    param!(304, Tunable, calib.S1).units("m", "mm").min(0.0).describe("Effective length of the active chamber S1 (passive-mode second measurement)"),
    V::int_param("calib.spring_model", 305, Tunable, |m| spring_code(m.params.calib.spring_model), |m, v| {
        if let Some(k) = spring_kind(v) {
            m.params.calib.spring_model = k
        }
    })
    .min(0.0)
    .max(2.0)
    .describe("Restoring-force law: 0 linear k_a y (Eq. 24), 1 analytic F_a(y) (Eq. 16), 2 odd polynomial k1 y + k3 y^3 + k5 y^5"),
    param!(306, Tunable, calib.k_a).units("N/m", "N/mm").min(0.0).describe("Linear antagonistic stiffness k_a (paper: 2.3167 N/mm)"),
    param!(307, Tunable, calib.k1).units("N/m", "N/mm").describe("Odd polynomial: linear coefficient k1"),
    param!(308, Tunable, calib.k3).unit("N/m3").describe("Odd polynomial: cubic coefficient k3"),
    param!(309, Tunable, calib.k5).unit("N/m5").describe("Odd polynomial: quintic coefficient k5"),
    param!(310, Tunable, calib.P1_offset).units("Pa", "kPa").min(-20e3).max(20e3).describe("Zero offset of the P1 sensor (its reading above the true pressure), subtracted from every P1 sample; mechano calibrate --force measures it with the active chamber vented"),
    // ---- actuator ----
    param!(400, Fixed, actuator.A_eff).units("m2", "mm2").min(0.0).describe("Effective piston area at y = 0: F_a = A_eff(y) (P1 - P2) (paper: pi d^2/4)"),
    param!(401, Fixed, actuator.dA_eff_dy).units("m2/m", "mm2/mm").describe("Change of the piston area with extension: A_eff(y) = A_eff + dA_eff_dy y (0: the paper's constant area)"),
    // ---- linkage (Table 2, Appendix 1) ----
    param!(500, Fixed, linkage.L).units("m", "mm").min(0.0).describe("|AB|, slider-to-crank link"),
    param!(501, Fixed, linkage.R).units("m", "mm").min(0.0).describe("|CB|, crank radius"),
    param!(502, Fixed, linkage.l).units("m", "mm").min(0.0).describe("|CD| = |EF|, crank pivot to finger joint"),
    param!(503, Fixed, linkage.y_C).units("m", "mm").describe("y of the fixed crank pivot C (x_C = 0, ERRATA 7)"),
    param!(504, Fixed, linkage.theta_0).units("rad", "deg").describe("Fixed angle between CD and CB"),
    param!(505, Fixed, linkage.beta_0).units("rad", "deg").describe("Fixed angle between CD and the centre of mass of link 3"),
    param!(506, Fixed, linkage.x_tip).units("m", "mm").describe("Fingertip offset along x from joint D: x_f = l sin(theta - theta_0) + x_tip"),
    param!(507, Fixed, linkage.y_E).units("m", "mm").describe("y of the fixed pivot E"),
    param!(508, Fixed, linkage.r_c2).units("m", "mm").describe("Distance A to the centre of mass of link 2"),
    param!(509, Fixed, linkage.r_c3).units("m", "mm").describe("Distance C to the centre of mass of link 3"),
    param!(510, Fixed, linkage.r_c4).units("m", "mm").describe("Distance E to the centre of mass of link 4"),
    param!(511, Fixed, linkage.s).units("m", "mm").describe("Offset of link 5's centre of mass from D along x (A5)"),
    param!(512, Fixed, linkage.h).units("m", "mm").describe("Offset of link 5's centre of mass from D along y (A5)"),
    param!(513, Fixed, linkage.m1).units("kg", "g").min(0.0).describe("Mass of the slider (link 1, shared by both sides)"),
    param!(514, Fixed, linkage.m2).units("kg", "g").min(0.0).describe("Mass of link 2"),
    param!(515, Fixed, linkage.m3).units("kg", "g").min(0.0).describe("Mass of link 3"),
    param!(516, Fixed, linkage.m4).units("kg", "g").min(0.0).describe("Mass of link 4"),
    param!(517, Fixed, linkage.m5).units("kg", "g").min(0.0).describe("Mass of the finger (link 5)"),
    param!(518, Fixed, linkage.I2).unit("kg.m2").min(0.0).describe("Moment of inertia of link 2 about its centre of mass"),
    param!(519, Fixed, linkage.I3).unit("kg.m2").min(0.0).describe("Moment of inertia of link 3 about its centre of mass"),
    param!(520, Fixed, linkage.I4).unit("kg.m2").min(0.0).describe("Moment of inertia of link 4 about its centre of mass"),
    // ---- observer ----
    param!(600, Tunable, observer.K_O).unit("1/s").min(0.0).describe("Momentum-observer gain K_O (Eq. 30-32)"),
    param!(601, Fixed, observer.dt).units("s", "ms").min(0.0).describe("Internal sample period; each fmi2DoStep runs whole periods"),
    param!(602, Tunable, observer.omega_v).unit("rad/s").min(0.0).describe("Bandwidth of the velocity filter"),
    param!(606, Tunable, observer.omega_max).unit("rad/s").min(0.0).describe("Highest bandwidth of the velocity filter during a force transient; at most omega_v keeps it fixed"),
    param!(603, Tunable, observer.K_max).unit("1/s").min(0.0).describe("Highest observer gain during a force transient; at most K_O keeps the gain fixed at K_O"),
    param!(604, Tunable, observer.n_sigma).min(0.0).describe("Transient threshold: the mean innovation must exceed this many of its standard deviations before the observer gain rises"),
    param!(605, Tunable, observer.sigma_model).unit("N").min(0.0).describe("Model part of F_e_sigma (friction, spring-law misfit), N"),
    // ---- detection ----
    param!(700, Tunable, detect.mu_cd).unit("N").min(0.0).describe("Contact threshold mu_cd"),
    param!(701, Tunable, detect.hysteresis).unit("N").min(0.0).describe("Release hysteresis: contact ends below mu_cd - hysteresis"),
    param!(702, Tunable, detect.debounce).units("s", "ms").min(0.0).describe("Time a threshold crossing must persist"),
    param!(703, Tunable, detect.mu_cld).unit("N/s").max(0.0).describe("Contact-loss threshold mu_cld on the filtered dF_e/dt (negative)"),
    param!(704, Tunable, detect.tau_fdot).units("s", "ms").min(0.0).describe("Time constant of the dF_e/dt low-pass (0 = raw difference)"),
    param!(705, Tunable, detect.min_travel).units("m", "mm").min(0.0).describe("Compression after onset before the stiffness is reported valid"),
    param!(707, Tunable, detect.loss_arm).units("s", "ms").min(0.0).describe("Time after the contact onset before a contact loss can be declared (the bounce of an impact is not a loss)"),
    param!(706, Tunable, detect.forgetting).min(0.0).max(1.0).describe("Forgetting factor of the stiffness fit (1 = plain least squares)"),
    // ---- passive mode ----
    param!(800, Tunable, passive.leak_threshold).units("m", "mm").min(0.0).describe("Displacement disagreement |y1 - y2| that counts towards a leak"),
    param!(801, Tunable, passive.leak_time).units("s", "ms").min(0.0).describe("How long the disagreement must persist"),
    param!(802, Tunable, passive.noise_p1).units("Pa", "kPa").min(0.0).describe("Standard deviation of the P1 sensor noise"),
    param!(803, Tunable, passive.noise_p2).units("Pa", "kPa").min(0.0).describe("Standard deviation of the P2 sensor noise"),
    param!(804, Tunable, passive.settle_time).units("s", "ms").min(0.0).describe("After sealing, the passive reference keeps following the samples this long"),
    // ---- sensor supervision (all off at 0) ----
    param!(900, Tunable, faults.stuck_readings).min(0.0).describe("A reading equal to this many readings before it is a stuck sensor or a dropout (0 = off; needs a sensor whose noise exceeds its resolution)"),
    param!(901, Tunable, faults.max_rate_p1).units("Pa/s", "kPa/s").min(0.0).describe("Fastest physical change of P1; a larger jump (plus 10 passive.noise_p1) is a spike (0 = off)"),
    param!(902, Tunable, faults.max_rate_p2).units("Pa/s", "kPa/s").min(0.0).describe("Fastest physical change of P2; a larger jump (plus 10 passive.noise_p2) is a spike (0 = off)"),
    param!(903, Tunable, faults.step_time).units("s", "ms").min(0.0).describe("A jumped level persisting this long is an offset step and is compensated (0 = never)"),
    // ---- end stops ----
    param!(1000, Tunable, stop.y_min).units("m", "mm").describe("Lower stroke limit of the slider (fingers open)"),
    param!(1001, Tunable, stop.y_max).units("m", "mm").describe("Upper stroke limit of the slider (fingers closed)"),
    param!(1002, Tunable, stop.band).units("m", "mm").min(0.0).describe("Distance from a stroke limit within which the slider counts as at the stop"),
    param!(1003, Tunable, stop.hold).units("s", "ms").min(0.0).describe("How long the stop state outlasts the band (the ringing after an impact)"),
];
