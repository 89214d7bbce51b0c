//! The parameters: their types, and the `Default`, `cast` and the
//! by-name table [`SPECS`] generated from the schema ([`crate::schema`]).
use crate::bellows::Bellows;
use crate::detection::DetectParams;
use crate::dynamics::SpringModel;
use crate::faults::FaultParams;
use crate::kinematics::Linkage;
use crate::passive::PassiveParams;
use crate::stop::StopParams;
use crate::{c, Real};
use serde::{Deserialize, Serialize};

/// Which restoring-force law the observer uses (`calib.spring_model`: 0, 1, 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpringKind {
    /// 0: the paper's linear k_a y.
    Linear,
    /// 1: the analytic F_a(y) from the bellows geometry.
    Analytic,
    /// 2: the calibrated odd polynomial k1 y + k3 y³ + k5 y⁵.
    OddPolynomial,
}

/// Calibration constants (`calib.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct Calib<T> {
    /// Effective length of the passive chamber S2 = N h0 + S_inactive, m (Eq. 22).
    pub S: T,
    /// Rest pressure of the passive chamber P0,2 (absolute), Pa.
    pub P0: T,
    /// Take P0 from the first valid P2 sample (a known rest at start-up).
    pub tare_at_init: bool,
    /// Thermal time constant of the sealed chamber, s; 0 = isothermal (Eq. 22).
    pub tau_th: T,
    /// Effective length of the active chamber S1, m (passive-mode second measurement).
    pub S1: T,
    /// Restoring-force law used by the observer.
    pub spring_model: SpringKind,
    /// Linear antagonistic stiffness k_a, N/m (paper: 2.3167 N/mm).
    pub k_a: T,
    /// Odd polynomial coefficient of y, N/m.
    pub k1: T,
    /// Odd polynomial coefficient of y³, N/m³.
    pub k3: T,
    /// Odd polynomial coefficient of y⁵, N/m⁵.
    pub k5: T,
    /// Zero offset of the P1 sensor, Pa: what it reads above the true
    /// pressure. Subtracted from every P1 sample before anything else.
    ///
    /// Why: F_a = A_eff (P1 − P2) (Eq. 25) turns a P1 offset into a constant
    /// force that the observer reports as contact force (about 0.1 N per
    /// kPa on the paper's gripper), a bias of a held grasp. P1 has a known
    /// zero, atmospheric pressure with the active chamber vented, which the
    /// force experiment records (`mechano calibrate --force`). P2's offset
    /// has no such zero (the chamber is sealed) and is left alone: the tare
    /// of P0 absorbs it for y. Bounded by ±[`MAX_P1_OFFSET`] in the schema.
    pub P1_offset: T,
}

/// Largest |calib.P1_offset| accepted, Pa (the schema's bounds): ten times
/// the zero error of the sensors this gripper uses (XGZP6847 class,
/// ±600 Pa); more is a wrong unit or a broken sensor, not an offset.
pub const MAX_P1_OFFSET: f64 = 20e3;

/// Actuator constants (`actuator.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct Actuator<T> {
    /// Effective piston area at y = 0, m²: F_a = A_eff(y) (P1 − P2) (Eq. 25;
    /// paper: π d²/4).
    pub A_eff: T,
    /// Change of the effective area with extension, m²/m:
    /// A_eff(y) = A_eff + dA_eff_dy · y at the estimated y.
    ///
    /// Why: a bellows' effective area is that of its mean convolution
    /// diameter, and the convolutions change shape as the bellows extends or
    /// compresses, so the area is not quite constant over the stroke (on a
    /// rolling or convoluted bellows typically a fraction of a percent per
    /// millimetre). The paper treats it as constant; 0, the default, is that.
    /// `mechano calibrate --area` fits the slope where the data shows one.
    pub dA_eff_dy: T,
    /// Sonic conductance of the tube and fittings between the P1 sensor and
    /// the active chamber, m³/(s Pa) (ISO 6358; 1e-8 is 1 dm³/(s bar)).
    ///
    /// Why: with the sensor on the valve manifold, the flow of an inflation
    /// puts the manifold kilopascals above the chamber, and F_a (Eq. 25)
    /// from the manifold's reading is then read by the observer as a contact
    /// ([`crate::tube`]). With C set, F_a uses the chamber pressure
    /// P1 − ΔP of the flow the chamber shows (T1–T2 there). 0, the default,
    /// is the paper's sensor on the chamber: no correction. The catalogue
    /// values of a tube and its push-in fittings are the number to enter.
    pub C_tube: T,
    /// Time constant of the line between the active chamber and the P1
    /// sensor, s: about its acoustic transit time ℓ/c (1.5 ms for 0.5 m).
    ///
    /// Why: the reading lags the pressure by τ, P1 ≈ P(t − τ) ≈ P − τ Ṗ, so
    /// while the chamber fills at 1 kPa/ms it reads 1.5 kPa low, the same
    /// order as the tube's drop of the opposite sign; F_a uses
    /// P1 + τ Ṗ1 − ΔP ([`crate::tube`]). 0, the default, is no line.
    pub tau_line: T,
}

/// Observer constants (`observer.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct ObserverParams<T> {
    /// Momentum-observer gain K_O, 1/s (Eq. 30–32).
    pub K_O: T,
    /// Nominal sample period, s. `step` uses each sample's own `Input::dt`; this is
    /// the period the FMU sub-steps at.
    pub dt: T,
    /// Bandwidth of the velocity filter ω_v, rad/s ([`crate::filter`]).
    pub omega_v: T,
    /// Highest bandwidth of the velocity filter during a transient, rad/s
    /// ([`crate::observer`]); at most ω_v keeps it fixed.
    pub omega_max: T,
    /// Highest gain the observer uses during a transient, 1/s
    /// ([`crate::observer`]); at most K_O keeps the gain fixed at K_O.
    pub K_max: T,
    /// Transient threshold n: the mean innovation must leave n of its
    /// standard deviations before the gain rises ([`crate::observer`]).
    pub n_sigma: T,
    /// Model part σ_model of the F_e uncertainty `F_e_sigma`, N.
    pub sigma_model: T,
}

/// Every estimator parameter, grouped as the FMU names them.
///
/// The facts of each parameter (FMI name, value reference, unit, bounds,
/// default, variability, equation) are declared once, in [`crate::schema`];
/// `Default`, `cast` and the bound checks are generated from there.
///
/// # Defaults
///
/// The paper's gripper where the paper gives numbers, documented choices elsewhere:
///
/// - bellows of Table 1, A_eff = π d²/4 = 4.909 cm² (Eq. 25 text);
/// - S = 58.658 mm (Fig. 11 calibration, in m: ERRATA 5), S1 = S (the two
///   chambers are the same bellows; calibrate S1 separately if the tubing differs);
/// - P0 = 101 325 Pa, taken again from the first sample (`tare_at_init`);
/// - k_a = 2316.7 N/m (measured, Fig. 10b), linear spring model as in Eq. 24;
/// - τ_th = 0: the paper's isothermal Eq. 22 (set it to the chamber's thermal
///   time constant to correct fast strokes, ERRATA 6);
/// - XGZP6847 range −100…+300 kPa gauge: 1.325…401.325 kPa absolute at
///   standard atmosphere;
/// - K_O = 100 1/s: a 10 ms force time constant (Eq. 32). The inflation
///   valve raises a grip force at up to ~100 N/s, which a 20 ms observer
///   (K_O = 50) trails by more than 1 N (co-simulated against the plant,
///   Fig. 13 scenario: max error 1.41 N at 50, 0.92 N at 100); the price is
///   about twice the force noise; K_O T = 0.1;
/// - transients (`observer.K_max`, `n_sigma`, `omega_max`, [`crate::observer`]):
///   the gain rises to K_max = 500 1/s when the mean innovation leaves 3 of its
///   standard deviations. Measured on the demo's recorded runs against the
///   fixed K_O = 100: Fig. 13 spring p99 error 0.66 → 0.59 N, std 0.186 →
///   0.172 N; grasp cycles max 1.05 → 1.00 N. Scheduling the velocity
///   filter's bandwidth too (ω up to 1200 rad/s) made the spring's onset
///   overshoot to 6.2 N, so `omega_max` defaults to ω_v (off);
/// - ω_v = 400 rad/s: the default linkage's small-signal modes
///   √(k_a (∂y/∂θ)²/M) span 25–90 rad/s over |y| ≤ 10 mm, and the type-2
///   loop follows 90 rad/s within 5 %; ẏ lags 4.6 ms on accelerations, ŷ
///   not at all on ramps; σ_ŷ = 0.65 σ_y and σ_ẏ = 124 σ_y per second
///   ([`crate::filter`]); for 50 Pa of sensor noise at rest that is
///   σ_y = 19 µm and σ_F = 31 mN (16 mN at K_O = 50), mostly from the momentum term
///   (measured in `tests/noise.rs`; ω_v = 100 rad/s would give less noise
///   but a 20 % tracking error at the linkage's modes).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params<T> {
    /// Atmospheric pressure, Pa (added to gauge readings, ERRATA 5).
    pub p_atm: T,
    /// Inputs are gauge pressures (true) or absolute (false).
    pub gauge_inputs: bool,
    /// Lowest plausible absolute pressure from the sensor, Pa.
    pub p_min: T,
    /// Highest plausible absolute pressure from the sensor, Pa.
    pub p_max: T,
    pub bellows: Bellows<T>,
    pub calib: Calib<T>,
    pub actuator: Actuator<T>,
    pub linkage: Linkage<T>,
    pub observer: ObserverParams<T>,
    pub detect: DetectParams<T>,
    pub passive: PassiveParams<T>,
    /// Stroke limits of the slider ([`crate::stop`]).
    pub stop: StopParams<T>,
    /// Sensor supervision over time (stuck, spike, offset step); all off by default.
    pub faults: FaultParams<T>,
}

impl<T: Real> Params<T> {
    /// The restoring-force law selected by `calib.spring_model`.
    pub fn spring(&self) -> SpringModel<T> {
        match self.calib.spring_model {
            SpringKind::Linear => SpringModel::Linear {
                k_a: self.calib.k_a,
            },
            SpringKind::Analytic => SpringModel::Analytic(self.bellows),
            SpringKind::OddPolynomial => SpringModel::OddPolynomial {
                k1: self.calib.k1,
                k3: self.calib.k3,
                k5: self.calib.k5,
            },
        }
    }
}

/// How a parameter may change once the estimator runs (the FMU's variability).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Shapes the estimator's structure: set before initialisation only.
    Fixed,
    /// May change between steps; every change is validated again.
    Tunable,
}

/// The type of a parameter's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// A number in the scalar `T` (an FMI Real).
    Real,
    /// A flag (an FMI Boolean).
    Bool,
    /// [`SpringKind`] as its code 0, 1, 2 (an FMI Integer).
    Spring,
}

/// One parameter's declaration, as the schema states it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Dotted FMI name, e.g. "observer.K_O".
    pub name: &'static str,
    /// The group (`Params` field) it belongs to, "" for a top-level one.
    pub group: &'static str,
    /// Its field in the group.
    pub field: &'static str,
    /// The FMU's value reference.
    pub vr: u32,
    /// Number, flag or spring-model code.
    pub kind: ParamKind,
    /// Fixed or tunable.
    pub variability: Variability,
    /// SI unit ("" if dimensionless).
    pub unit: &'static str,
    /// The unit a tool should display ("" for the SI unit).
    pub display_unit: &'static str,
    /// The equation (or ERRATA entry) it belongs to, "" if none.
    pub equation: &'static str,
    /// One-line description.
    pub description: &'static str,
}

/// A parameter value of any kind, for by-name access.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// A [`ParamKind::Real`] value, SI.
    Real(f64),
    /// A [`ParamKind::Bool`] value.
    Bool(bool),
    /// A [`ParamKind::Spring`] value.
    Spring(SpringKind),
}

/// `calib.spring_model` as its integer code (0 linear, 1 analytic, 2 odd polynomial).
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

/// Default `linkage.y_C` (and `linkage.y_E`): √(L² − R²) with L = 30 mm and
/// R = 20 mm, so that y = 0 at θ = 90° (see [`Linkage`]).
pub fn y_c_default() -> f64 {
    let (big_l, r) = (0.030, 0.020);
    libm::sqrt((big_l - r) * (big_l + r))
}

/// The working scalar of a kind: `T` for a number, the value itself otherwise.
macro_rules! cast_kind {
    (Real, $x:expr) => {
        c($x)
    };
    (Bool, $x:expr) => {
        $x
    };
    (Spring, $x:expr) => {
        $x
    };
}

/// A field's value as a [`ParamValue`].
macro_rules! to_value {
    ($kind:ident, $x:expr) => {
        ParamValue::$kind($x)
    };
}

/// `Default`, `cast`, [`SPECS`] and by-name access from the schema's rows.
macro_rules! param_types {
    (()
        top { $($tf:ident : $tk:ident = $td:expr ;
            $tvr:literal, $tvar:ident, $tu:literal, $tdu:literal, [$($tr:tt)*], $teq:literal, $tdesc:literal ;)* }
        $($g:ident : $S:ident = $C:ident { $($f:ident : $k:ident = $d:expr ;
            $vr:literal, $var:ident, $u:literal, $du:literal, [$($r:tt)*], $eq:literal, $desc:literal ;)* })*
    ) => {
        $(
            impl Default for $S<f64> {
                /// The schema's defaults ([`crate::schema`]; why each, at the type).
                fn default() -> Self {
                    $S { $($f: $d,)* }
                }
            }

            impl $S<f64> {
                /// The same values in another scalar (rounded to nearest).
                pub fn cast<T: Real>(&self) -> $S<T> {
                    $S { $($f: cast_kind!($k, self.$f),)* }
                }
            }
        )*

        impl Default for Params<f64> {
            /// The schema's defaults ([`crate::schema`]; why each, at [`Params`]).
            fn default() -> Self {
                Params {
                    $($tf: $td,)*
                    $($g: $S::default(),)*
                }
            }
        }

        impl Params<f64> {
            /// The same parameters in another scalar (f32 for a microcontroller).
            pub fn cast<T: Real>(&self) -> Params<T> {
                Params {
                    $($tf: cast_kind!($tk, self.$tf),)*
                    $($g: self.$g.cast(),)*
                }
            }

            /// The value of the parameter called `name` (its FMI name), `None`
            /// for an unknown name.
            pub fn get(&self, name: &str) -> Option<ParamValue> {
                match name {
                    $(stringify!($tf) => Some(to_value!($tk, self.$tf)),)*
                    $($(concat!(stringify!($g), ".", stringify!($f)) => Some(to_value!($k, self.$g.$f)),)*)*
                    _ => None,
                }
            }

            /// Sets the parameter called `name`; `false` (and no change) for an
            /// unknown name or a value of another kind. The value is not
            /// validated here: `Estimator::new` does that for the whole set.
            pub fn set(&mut self, name: &str, value: ParamValue) -> bool {
                match (name, value) {
                    $((stringify!($tf), ParamValue::$tk(v)) => self.$tf = v,)*
                    $($((concat!(stringify!($g), ".", stringify!($f)), ParamValue::$k(v)) => self.$g.$f = v,)*)*
                    _ => return false,
                }
                true
            }
        }

        /// Every parameter's declaration, in the schema's order (the FMU's).
        pub static SPECS: &[ParamSpec] = &[
            $(ParamSpec {
                name: stringify!($tf),
                group: "",
                field: stringify!($tf),
                vr: $tvr,
                kind: ParamKind::$tk,
                variability: Variability::$tvar,
                unit: $tu,
                display_unit: $tdu,
                equation: $teq,
                description: $tdesc,
            },)*
            $($(ParamSpec {
                name: concat!(stringify!($g), ".", stringify!($f)),
                group: stringify!($g),
                field: stringify!($f),
                vr: $vr,
                kind: ParamKind::$k,
                variability: Variability::$var,
                unit: $u,
                display_unit: $du,
                equation: $eq,
                description: $desc,
            },)*)*
        ];
    };
}
crate::for_each_param!(param_types);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Estimator;

    /// The FMU keeps names and value references unique; the schema is where
    /// they are declared, so it is checked here too.
    #[test]
    fn names_and_value_references_are_unique() {
        for (i, a) in SPECS.iter().enumerate() {
            for b in &SPECS[i + 1..] {
                assert_ne!(a.name, b.name);
                assert_ne!(a.vr, b.vr, "{} and {}", a.name, b.name);
            }
            let dotted = if a.group.is_empty() {
                a.field.to_string()
            } else {
                format!("{}.{}", a.group, a.field)
            };
            assert_eq!(a.name, dotted);
        }
    }

    /// `get` reads the field the name says and `set` writes it: a changed
    /// value changes its own group (compared with the derived `PartialEq`,
    /// independently of the generated code) and no other parameter.
    #[test]
    fn get_and_set_reach_the_named_field_only() {
        let d = Params::<f64>::default();
        let groups = |p: &Params<f64>| {
            [
                p.bellows == d.bellows,
                p.calib == d.calib,
                p.actuator == d.actuator,
                p.linkage == d.linkage,
                p.observer == d.observer,
                p.detect == d.detect,
                p.passive == d.passive,
                p.stop == d.stop,
                p.faults == d.faults,
            ]
        };
        let names = [
            "bellows", "calib", "actuator", "linkage", "observer", "detect", "passive", "stop",
            "faults",
        ];
        for s in SPECS {
            let mut p = d;
            let changed = match p.get(s.name).unwrap() {
                ParamValue::Real(x) => ParamValue::Real(x + 1.0),
                ParamValue::Bool(b) => ParamValue::Bool(!b),
                ParamValue::Spring(_) => ParamValue::Spring(SpringKind::Analytic),
            };
            assert!(p.set(s.name, changed), "{}", s.name);
            assert_eq!(p.get(s.name), Some(changed));
            assert_ne!(p, d, "{}", s.name);
            for (g, same) in names.iter().zip(groups(&p)) {
                assert_eq!(same, *g != s.group, "{} changed {g}", s.name);
            }
            for other in SPECS.iter().filter(|o| o.name != s.name) {
                assert_eq!(
                    p.get(other.name),
                    d.get(other.name),
                    "{} changed {}",
                    s.name,
                    other.name
                );
            }
            // A value of another kind is refused and changes nothing.
            let wrong = match s.kind {
                ParamKind::Real => ParamValue::Bool(true),
                _ => ParamValue::Real(1.0),
            };
            let q = p;
            assert!(!p.set(s.name, wrong), "{}", s.name);
            assert_eq!(p, q);
        }
        assert_eq!(d.get("observer.nothing"), None);
    }

    /// Every number parameter has at least the `finite` rule: NaN is
    /// refused with the parameter's own name.
    #[test]
    fn every_number_refuses_nan_by_name() {
        for s in SPECS.iter().filter(|s| s.kind == ParamKind::Real) {
            let mut p = Params::<f64>::default();
            p.set(s.name, ParamValue::Real(f64::NAN));
            let e = Estimator::new(p).unwrap_err();
            assert_eq!(e.name, s.name, "{e}");
            assert_eq!(e.requirement, "must be finite", "{e}");
        }
    }

    /// `cast` rounds every number to nearest and keeps the rest.
    #[test]
    fn cast_to_f32_rounds_each_value() {
        let d = Params::<f64>::default();
        let f = d.cast::<f32>();
        assert_eq!(f.calib.S, 0.058658_f32);
        assert_eq!(f.linkage.y_C, y_c_default() as f32);
        assert_eq!(f.calib.spring_model, d.calib.spring_model);
        assert_eq!(f.gauge_inputs, d.gauge_inputs);
        assert_eq!(f.actuator.A_eff, d.actuator.A_eff as f32);
    }
}
