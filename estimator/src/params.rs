//! The parameters: [`Params`] and its group structs, their `Default`,
//! `cast` and the by-name table [`SPECS`], all generated from the schema
//! ([`crate::schema`]).
//!
//! The group structs are declared here, by the schema's rows, and the
//! physics modules re-export the ones they work with
//! (`crate::bellows::Bellows`, `crate::kinematics::Linkage`,
//! `crate::detection::DetectParams`, `crate::passive::PassiveParams`,
//! `crate::stop::StopParams`, `crate::faults::FaultParams`), so a parameter
//! has no declaration outside its row.
use crate::dynamics::SpringModel;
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

/// Largest |calib.P1_offset| accepted, Pa (the schema's bounds): ten times
/// the zero error of the sensors this gripper uses (XGZP6847 class,
/// ±600 Pa); more is a wrong unit or a broken sensor, not an offset.
pub const MAX_P1_OFFSET: f64 = 20e3;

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

/// A struct from its head, its fields' `[docs] name Kind,`, each typed by
/// its kind (the scalar `T` for a number), and fields written out to close
/// it. A muncher rather than a type macro, because `derive` refuses fields
/// whose type is a macro call.
macro_rules! typed_struct {
    ([$($head:tt)*] { $($done:tt)* } { $($tail:tt)* }) => {
        $($head)* { $($done)* $($tail)* }
    };
    ([$($head:tt)*] { $($done:tt)* } $tail:tt [$($doc:tt)*] $f:ident Real, $($rest:tt)*) => {
        typed_struct!([$($head)*] { $($done)* $($doc)* pub $f: T, } $tail $($rest)*);
    };
    ([$($head:tt)*] { $($done:tt)* } $tail:tt [$($doc:tt)*] $f:ident Bool, $($rest:tt)*) => {
        typed_struct!([$($head)*] { $($done)* $($doc)* pub $f: bool, } $tail $($rest)*);
    };
    ([$($head:tt)*] { $($done:tt)* } $tail:tt [$($doc:tt)*] $f:ident Spring, $($rest:tt)*) => {
        typed_struct!([$($head)*] { $($done)* $($doc)* pub $f: SpringKind, } $tail $($rest)*);
    };
}

/// "in m (shown in mm)" for a row's units, "dimensionless" for none.
macro_rules! unit_doc {
    ("", "") => {
        "dimensionless"
    };
    ($u:literal, "") => {
        concat!("in ", $u)
    };
    ($u:literal, $du:literal) => {
        concat!("in ", $u, " (shown in ", $du, ")")
    };
}

/// ", Eq. 22" for a row's equation, nothing for none.
macro_rules! equation_doc {
    ("") => {
        ""
    };
    ($eq:literal) => {
        concat!(", ", $eq)
    };
}

/// A row's variability in words.
macro_rules! variability_doc {
    (Fixed) => {
        "fixed (set before initialisation)"
    };
    (Tunable) => {
        "tunable (may change between steps)"
    };
}

/// The structs, `Default`, `cast`, [`SPECS`] and by-name access from the
/// schema's rows.
macro_rules! param_types {
    (()
        $(#[$tm:meta])*
        top { $($(#[$tfm:meta])* $tf:ident : $tk:ident = $td:expr ;
            $tvr:literal, $tvar:ident, $tu:tt, $tdu:tt, [$($tr:tt)*], $teq:tt, $tdesc:literal ;)* }
        $(#[doc = $title:literal] $(#[$gm:meta])*
        $g:ident : $S:ident = $C:ident { $($(#[$fm:meta])* $f:ident : $k:ident = $d:expr ;
            $vr:literal, $var:ident, $u:tt, $du:tt, [$($r:tt)*], $eq:tt, $desc:literal ;)* })*
    ) => {
        typed_struct! {
            [
                $(#[$tm])*
                #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
                pub struct Params<T>
            ]
            {}
            {
                $(
                    #[doc = concat!(" The `", stringify!($g), ".*` parameters:", $title)]
                    pub $g: $S<T>,
                )*
            }
            $([
                #[doc = concat!(" ", $tdesc, ".")]
                #[doc = ""]
                $(#[$tfm])*
                #[doc = ""]
                #[doc = concat!(
                    " `", stringify!($tf), "`: ", unit_doc!($tu, $tdu), equation_doc!($teq), "; ",
                    variability_doc!($tvar), "; value reference ", stringify!($tvr), "."
                )]
            ] $tf $tk,)*
        }

        $(
            typed_struct! {
                [
                    #[doc = $title]
                    $(#[$gm])*
                    #[doc = ""]
                    #[doc = concat!(
                        " Declared by the `", stringify!($g), "` group of [`crate::schema`]; ",
                        "its C mirror is `", stringify!($C), "`."
                    )]
                    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
                    #[allow(non_snake_case)]
                    pub struct $S<T>
                ]
                {}
                {}
                $([
                    #[doc = concat!(" ", $desc, ".")]
                    #[doc = ""]
                    $(#[$fm])*
                    #[doc = ""]
                    #[doc = concat!(
                        " `", stringify!($g), ".", stringify!($f), "`: ", unit_doc!($u, $du),
                        equation_doc!($eq), "; ", variability_doc!($var), "; value reference ",
                        stringify!($vr), "."
                    )]
                ] $f $k,)*
            }
        )*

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
