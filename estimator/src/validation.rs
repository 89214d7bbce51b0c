//! Validation of parameters and of restored states.
//!
//! The one-parameter bounds come from the schema ([`crate::schema`]);
//! what relates two parameters, or a parameter to the linkage's geometry,
//! is written here by hand. [`validate_state`] walks every number of a
//! state through its `Serialize` implementation, so a field added to any
//! state struct is checked without being listed.
use crate::error::{err, err2, finite, non_negative, positive, FieldPath, Name, ParamError};
use crate::params::{Params, SpringKind};
use crate::state::EstimatorState;
use crate::step::THETA_MARGIN;
use crate::{c, Real};
use core::fmt;
use serde::ser::{self, Serialize};

/// Half-stroke the linkage must reach for a parameter set to be accepted, m.
///
/// The paper's antagonistic pair works in |y| < 16.1 mm (ERRATA 1) and its
/// stiffness is linear over the inner ±8 mm (ERRATA 4); the gripper of Fig. 17
/// is driven to y = 6 mm and beyond. 10 mm is a stroke every usable gripper reaches.
pub const STROKE_CHECK: f64 = 0.010;

/// One schema rule on one value ([`crate::schema`]); the `fmi_*` rules are
/// attributes of the FMU only.
macro_rules! rule {
    (finite, $name:expr, $x:expr, $unit:expr) => {
        finite($name, $x, $unit)?
    };
    (positive, $name:expr, $x:expr, $unit:expr) => {
        positive($name, $x, $unit)?
    };
    (non_negative, $name:expr, $x:expr, $unit:expr) => {
        non_negative($name, $x, $unit)?
    };
    (below($bound:expr, $msg:literal), $name:expr, $x:expr, $unit:expr) => {
        if !($x < c::<T>($bound)) {
            return Err(err($name, $x, $unit, $msg));
        }
    };
    (at_most($bound:expr, $msg:literal), $name:expr, $x:expr, $unit:expr) => {
        if !($x <= c::<T>($bound)) {
            return Err(err($name, $x, $unit, $msg));
        }
    };
    (at_least($bound:expr, $msg:literal), $name:expr, $x:expr, $unit:expr) => {
        if !($x >= c::<T>($bound)) {
            return Err(err($name, $x, $unit, $msg));
        }
    };
    (fmi_min($bound:expr), $name:expr, $x:expr, $unit:expr) => {};
    (fmi_max($bound:expr), $name:expr, $x:expr, $unit:expr) => {};
}

/// `check_bounds`: every schema rule of every parameter, in the schema's order.
macro_rules! bound_checks {
    (()
        $(#[$tm:meta])*
        top { $($(#[$tfm:meta])* $tf:ident : $tk:ident = $td:expr ;
            $tvr:literal, $tvar:ident, $tu:literal, $tdu:literal,
            [$($tr:ident $(($($ta:tt)*))?),*], $teq:literal, $tdesc:literal ;)* }
        $($(#[$gm:meta])* $g:ident : $S:ident = $C:ident { $($(#[$fm:meta])* $f:ident : $k:ident = $d:expr ;
            $vr:literal, $var:ident, $u:literal, $du:literal,
            [$($r:ident $(($($a:tt)*))?),*], $eq:literal, $desc:literal ;)* })*
    ) => {
        /// The schema's one-parameter rules ([`crate::schema`]).
        fn check_bounds<T: Real>(p: &Params<T>) -> Result<(), ParamError> {
            $($(rule!($tr $(($($ta)*))?, stringify!($tf), p.$tf, $tu);)*)*
            $($($(rule!($r $(($($a)*))?, concat!(stringify!($g), ".", stringify!($f)), p.$g.$f, $u);)*)*)*
            Ok(())
        }
    };
}
crate::for_each_param!(bound_checks);

/// Checks every parameter; the first violation is reported: first the
/// schema's bounds, parameter by parameter in the schema's order, then the
/// rules between parameters below.
pub fn validate<T: Real>(p: &Params<T>) -> Result<(), ParamError> {
    check_bounds(p)?;
    if p.p_max <= p.p_min {
        return Err(err2("p_max", p.p_max, "Pa", "must exceed p_min", p.p_min));
    }

    let b = &p.bellows;
    if b.D0 <= b.d {
        return Err(err2("bellows.D0", b.D0, "m", "must exceed bellows.d", b.d));
    }
    if b.h0 <= b.t * c(2.0) {
        return Err(err2(
            "bellows.h0",
            b.h0,
            "m",
            "must exceed twice bellows.t",
            b.t,
        ));
    }

    let k = &p.calib;
    let stroke = c::<T>(STROKE_CHECK);
    match k.spring_model {
        SpringKind::Linear => {}
        SpringKind::Analytic => {
            // Eq. 11 with ERRATA 1: the analytic force is undefined beyond the workable stroke.
            let reach = b.antagonistic_stroke();
            if !reach.is_finite() || reach <= stroke {
                return Err(err2(
                    "bellows.D0",
                    b.D0,
                    "m",
                    "gives an antagonistic half-stroke (Eq. 11, ERRATA 1) under the 10 mm check stroke:",
                    reach,
                ));
            }
        }
        SpringKind::OddPolynomial => {
            positive("calib.k1", k.k1, "N/m")?;
            // The restoring force must keep rising over the stroke: dF/dy > 0 at |y| = 10 mm.
            let y2 = stroke * stroke;
            let slope = k.k1 + c::<T>(3.0) * k.k3 * y2 + c::<T>(5.0) * k.k5 * y2 * y2;
            if !slope.is_finite() || slope <= T::zero() {
                return Err(err(
                    "calib.k3",
                    k.k3,
                    "N/m3",
                    "with calib.k1 and calib.k5 gives a non-positive stiffness dF_s/dy at |y| = 10 mm",
                ));
            }
        }
    }

    let l = &p.linkage;
    if l.L <= l.R {
        return Err(err2("linkage.L", l.L, "m", "must exceed linkage.R", l.R));
    }
    // The whole stroke must be reachable, away from the dead points, with a
    // positive inertia and a fingertip that moves (∂x/∂θ ≠ 0, one sign: Eq. 34 divides by it).
    let margin = c::<T>(THETA_MARGIN);
    let y_hi = l.y_of_theta(margin);
    let y_lo = l.y_of_theta(T::pi() - margin);
    if !y_hi.is_finite() || y_hi < stroke {
        return Err(err2(
            "linkage.y_C",
            l.y_C,
            "m",
            "puts y = +10 mm beyond the linkage's reach; the largest reachable y is",
            y_hi,
        ));
    }
    if !y_lo.is_finite() || y_lo > -stroke {
        return Err(err2(
            "linkage.y_C",
            l.y_C,
            "m",
            "puts y = -10 mm beyond the linkage's reach; the smallest reachable y is",
            y_lo,
        ));
    }
    // A_eff(y) = A_eff + dA_eff_dy · y is linear, so it is positive over the
    // reach [y_lo, y_hi] (where the estimated y is clamped) when it is at
    // the end the slope points away from.
    let slope = p.actuator.dA_eff_dy;
    let y_end = if slope < T::zero() { y_hi } else { y_lo };
    if !(p.actuator.A_eff + slope * y_end > T::zero()) {
        return Err(err2(
            "actuator.dA_eff_dy",
            slope,
            "m2/m",
            "with actuator.A_eff makes A_eff(y) = A_eff + dA_eff_dy y non-positive within the linkage's reach; \
             its magnitude must stay under A_eff / |y| at the reach's end:",
            p.actuator.A_eff / y_end.abs(),
        ));
    }
    let mut dx_sign = T::zero();
    for i in 0..=20 {
        let y = stroke * (c::<T>(i as f64 / 10.0) - T::one());
        let theta = match l.theta_of_y(y) {
            Some(th) => th,
            None => {
                return Err(err(
                    "linkage.y_C",
                    l.y_C,
                    "m",
                    "leaves part of |y| <= 10 mm outside the linkage's reach",
                ))
            }
        };
        let m = l.mass(theta);
        if !m.is_finite() || m <= T::zero() {
            return Err(err(
                "linkage.m1",
                l.m1,
                "kg",
                "with the other masses and inertias gives no positive inertia M(θ) (A17)",
            ));
        }
        let dx = l.dx_dtheta(theta);
        if !dx.is_finite() || dx == T::zero() || dx * dx_sign < T::zero() {
            return Err(err(
                "linkage.theta_0",
                l.theta_0,
                "rad",
                "makes ∂x/∂θ vanish within |y| <= 10 mm, so F_e (Eq. 34) is unobservable there",
            ));
        }
        dx_sign = dx;
    }

    let st = &p.stop;
    if st.y_max - st.band <= T::zero() {
        return Err(err2(
            "stop.y_max",
            st.y_max,
            "m",
            "minus stop.band must be above y = 0 (the rest position would be at the stop)",
            st.band,
        ));
    }
    if st.y_min + st.band >= T::zero() {
        return Err(err2(
            "stop.y_min",
            st.y_min,
            "m",
            "plus stop.band must be below y = 0 (the rest position would be at the stop)",
            st.band,
        ));
    }

    let d = &p.detect;
    if d.hysteresis >= d.mu_cd {
        return Err(err2(
            "detect.hysteresis",
            d.hysteresis,
            "N",
            "must be below detect.mu_cd",
            d.mu_cd,
        ));
    }
    Ok(())
}

/// Checks a state handed to `Estimator::set_state`: every number finite
/// (found by walking the state's fields), `skipped` not negative, P0 positive.
pub fn validate_state<T: Real + Serialize>(s: &EstimatorState<T>) -> Result<(), ParamError> {
    let mut walker = FiniteWalker {
        path: FieldPath::EMPTY,
    };
    match s.serialize(&mut walker) {
        Ok(()) => {}
        Err(Refusal::NotFinite(path, value)) => {
            return Err(ParamError {
                name: Name::at("state", path),
                ..ParamError::new("state", value, "", "must be finite")
            })
        }
        Err(Refusal::Custom) => {
            return Err(ParamError::new("state", f64::NAN, "", "cannot be read"))
        }
    }
    non_negative("state.skipped", s.skipped, "s")?;
    positive("state.p0", s.p0, "Pa")
}

/// Why [`FiniteWalker`] stopped.
#[derive(Debug)]
enum Refusal {
    /// The number at this path is NaN or infinite.
    NotFinite(FieldPath, f64),
    /// A `Serialize` implementation reported an error of its own.
    Custom,
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::NotFinite(path, x) => write!(f, "{path} ({x}) must be finite"),
            Refusal::Custom => f.write_str("the state cannot be serialised"),
        }
    }
}

impl core::error::Error for Refusal {}

impl ser::Error for Refusal {
    fn custom<M: fmt::Display>(_msg: M) -> Self {
        Refusal::Custom
    }
}

/// A serde `Serializer` that writes nothing: it walks a value's fields,
/// keeping the path of field names, and stops at the first non-finite
/// number. No allocation, so it runs in `no_std`.
struct FiniteWalker {
    path: FieldPath,
}

impl FiniteWalker {
    fn number(&mut self, x: f64) -> Result<(), Refusal> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(Refusal::NotFinite(self.path, x))
        }
    }
}

/// The serializer methods for values that hold no float: accepted as they are.
macro_rules! accept {
    ($($method:ident($($t:ty),*);)*) => {
        $(fn $method(self, $(_: $t),*) -> Result<(), Refusal> {
            Ok(())
        })*
    };
}

impl<'a> ser::Serializer for &'a mut FiniteWalker {
    type Ok = ();
    type Error = Refusal;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    fn serialize_f64(self, x: f64) -> Result<(), Refusal> {
        self.number(x)
    }
    fn serialize_f32(self, x: f32) -> Result<(), Refusal> {
        self.number(x as f64)
    }
    accept! {
        serialize_bool(bool);
        serialize_i8(i8);
        serialize_i16(i16);
        serialize_i32(i32);
        serialize_i64(i64);
        serialize_u8(u8);
        serialize_u16(u16);
        serialize_u32(u32);
        serialize_u64(u64);
        serialize_char(char);
        serialize_str(&str);
        serialize_bytes(&[u8]);
        serialize_none();
        serialize_unit();
        serialize_unit_struct(&'static str);
        serialize_unit_variant(&'static str, u32, &'static str);
    }
    fn serialize_some<V: ?Sized + Serialize>(self, value: &V) -> Result<(), Refusal> {
        value.serialize(self)
    }
    fn serialize_newtype_struct<V: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &V,
    ) -> Result<(), Refusal> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<V: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        value: &V,
    ) -> Result<(), Refusal> {
        value.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Refusal> {
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Refusal> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, Refusal> {
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Refusal> {
        Ok(self)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Refusal> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Refusal> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Refusal> {
        Ok(self)
    }
    fn collect_str<V: ?Sized + fmt::Display>(self, _: &V) -> Result<(), Refusal> {
        Ok(())
    }
}

/// Elements of sequences and tuples, with their index in the path.
macro_rules! elements {
    ($($tr:ident :: $m:ident),*) => {
        $(impl<'a> ser::$tr for &'a mut FiniteWalker {
            type Ok = ();
            type Error = Refusal;
            fn $m<V: ?Sized + Serialize>(&mut self, value: &V) -> Result<(), Refusal> {
                let i = self.path.index().map_or(0, |i| i + 1);
                let saved = self.path;
                self.path.at(i);
                let r = value.serialize(&mut **self);
                self.path = saved;
                self.path.at(i);
                r
            }
            fn end(self) -> Result<(), Refusal> {
                Ok(())
            }
        })*
    };
}
elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

/// Fields of structs, with their name in the path.
macro_rules! fields {
    ($($tr:ident),*) => {
        $(impl<'a> ser::$tr for &'a mut FiniteWalker {
            type Ok = ();
            type Error = Refusal;
            fn serialize_field<V: ?Sized + Serialize>(
                &mut self,
                key: &'static str,
                value: &V,
            ) -> Result<(), Refusal> {
                self.path.push(key);
                let r = value.serialize(&mut **self);
                self.path.pop();
                r
            }
            fn end(self) -> Result<(), Refusal> {
                Ok(())
            }
        })*
    };
}
fields!(SerializeStruct, SerializeStructVariant);

impl<'a> ser::SerializeMap for &'a mut FiniteWalker {
    type Ok = ();
    type Error = Refusal;
    fn serialize_key<V: ?Sized + Serialize>(&mut self, _: &V) -> Result<(), Refusal> {
        Ok(())
    }
    fn serialize_value<V: ?Sized + Serialize>(&mut self, value: &V) -> Result<(), Refusal> {
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Refusal> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Estimator;

    fn refusal(edit: impl Fn(&mut EstimatorState<f64>)) -> String {
        let est = Estimator::new(Params::<f64>::default()).unwrap();
        let mut s = *est.state();
        edit(&mut s);
        validate_state(&s).unwrap_err().to_string()
    }

    /// The walk reaches nested fields, array elements and fields that no
    /// list names, and reports each by its path.
    #[test]
    fn the_walk_names_the_non_finite_number_by_its_path() {
        assert_eq!(
            refusal(|s| s.stiffness.p[2] = f64::INFINITY),
            "state.stiffness.p[2] (inf) must be finite"
        );
        assert_eq!(
            refusal(|s| s.stiffness.theta[0] = f64::NAN),
            "state.stiffness.theta[0] (NaN) must be finite"
        );
        assert_eq!(
            refusal(|s| s.observer.innovation.var = f64::NAN),
            "state.observer.innovation.var (NaN) must be finite"
        );
        assert_eq!(
            refusal(|s| s.monitor.p2.jump_first = f64::NEG_INFINITY),
            "state.monitor.p2.jump_first (-inf) must be finite"
        );
        assert_eq!(
            refusal(|s| s.last.F_e_sigma = f64::NAN),
            "state.last.F_e_sigma (NaN) must be finite"
        );
    }

    /// After the walk, the two rules on values: time skipped is not
    /// negative, P0 is positive. A finite state passes.
    #[test]
    fn finite_states_pass_and_the_value_rules_still_apply() {
        let est = Estimator::new(Params::<f64>::default()).unwrap();
        assert_eq!(validate_state(est.state()), Ok(()));
        assert_eq!(
            refusal(|s| s.skipped = -1e-3),
            "state.skipped (-0.001 s) must not be negative"
        );
        assert_eq!(refusal(|s| s.p0 = 0.0), "state.p0 (0 Pa) must be positive");
    }

    /// The same walk on an f32 state.
    #[test]
    fn the_walk_checks_f32_states() {
        let est = Estimator::new(Params::<f64>::default().cast::<f32>()).unwrap();
        let mut s = *est.state();
        s.filter.v_hat = f32::NAN;
        let e = validate_state(&s).unwrap_err();
        assert_eq!(e.name, "state.filter.v_hat");
    }
}
