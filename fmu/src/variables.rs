//! The variable table of the Mechanoreception FMU: the one declaration from
//! which the model description, the GUID, the documentation and the get/set
//! dispatch all come.
//!
//! The inputs and outputs are written here; the parameter rows are
//! generated from the estimator's parameter schema
//! (`estimator::for_each_param!`, in `estimator/src/schema.rs`), which holds
//! each parameter's name, value reference, variability, units, bounds and
//! description. To add a parameter, add its row there, not here.
//!
//! Value references (in the schema) are grouped so that a new estimator
//! parameter gets the next free number of its group without disturbing the
//! others:
//! inputs 0–9, outputs 10–49, top-level parameters 100–199, `bellows.*` 200,
//! `calib.*` 300, `actuator.*` 400, `linkage.*` 500, `observer.*` 600,
//! `detect.*` 700, `passive.*` 800, `faults.*` 900, `stop.*` 1000.
//!
//! Parameter names are the field paths of `estimator::Params` (the row macro
//! derives the name from the path, so they cannot drift apart), and a test
//! checks that every field of `Params` has exactly one row.
//!
//! Variability is chosen per physics: geometry, masses, the bellows and the
//! internal period are `fixed` (they shape the estimator's structure);
//! calibration constants, the observer gain and bandwidth, detection
//! thresholds and sensor limits are `tunable` (they are what one adjusts
//! while watching a running gripper; every change is validated by rebuilding
//! the estimator, keeping its state).
use crate::model::Mechanoreception;
use fmi2::{Dependencies, Variability::*, Variable};

type V = Variable<Mechanoreception>;

pub use estimator::params::{spring_code, spring_kind};

/// Sets the unit and display unit a schema row declares ("" for none).
const fn with_units(v: V, unit: &'static str, display: &'static str) -> V {
    if !display.is_empty() {
        v.units(unit, display)
    } else if !unit.is_empty() {
        v.unit(unit)
    } else {
        v
    }
}

/// The `min`/`max` attribute one schema rule implies ([`estimator::schema`]).
macro_rules! bound {
    ($v:expr, finite) => {
        $v
    };
    ($v:expr, positive) => {
        $v.min(0.0)
    };
    ($v:expr, non_negative) => {
        $v.min(0.0)
    };
    ($v:expr, below($x:expr, $msg:literal)) => {
        $v.max($x)
    };
    ($v:expr, at_most($x:expr, $msg:literal)) => {
        $v.max($x)
    };
    ($v:expr, at_least($x:expr, $msg:literal)) => {
        $v.min($x)
    };
    ($v:expr, fmi_min($x:expr)) => {
        $v.min($x)
    };
    ($v:expr, fmi_max($x:expr)) => {
        $v.max($x)
    };
}

/// Every rule of a row, in order.
macro_rules! bounds {
    ($v:expr, []) => {
        $v
    };
    ($v:expr, [$r:ident $(($($a:tt)*))? $(, $($rest:tt)*)?]) => {
        bounds!(bound!($v, $r $(($($a)*))?), [$($($rest)*)?])
    };
}

/// One parameter row: the FMI type from the schema's kind, the getter and
/// setter from the field's path in `Params`.
macro_rules! row {
    (Real, $name:expr, $vr:literal, $var:ident, [$($p:ident).+], $u:literal, $du:literal, $rules:tt, $desc:literal) => {
        bounds!(
            with_units(
                V::real_param($name, $vr, $var, |m| m.params.$($p).+, |m, v| m.params.$($p).+ = v),
                $u,
                $du
            ),
            $rules
        )
        .describe($desc)
    };
    (Bool, $name:expr, $vr:literal, $var:ident, [$($p:ident).+], $u:literal, $du:literal, $rules:tt, $desc:literal) => {
        bounds!(
            V::bool_param($name, $vr, $var, |m| m.params.$($p).+, |m, v| m.params.$($p).+ = v),
            $rules
        )
        .describe($desc)
    };
    (Spring, $name:expr, $vr:literal, $var:ident, [$($p:ident).+], $u:literal, $du:literal, $rules:tt, $desc:literal) => {
        bounds!(
            V::int_param($name, $vr, $var, |m| spring_code(m.params.$($p).+), |m, v| {
                // An out-of-range code is refused by the range check before it gets here.
                if let Some(k) = spring_kind(v) {
                    m.params.$($p).+ = k
                }
            }),
            $rules
        )
        .describe($desc)
    };
}

/// `VARIABLES`: the inputs and outputs written below, then one row per
/// parameter of the schema (`estimator::for_each_param!`), in its order.
macro_rules! variable_table {
    (([$($io:expr,)*])
        $(#[$tm:meta])*
        top { $($(#[$tfm:meta])* $tf:ident : $tk:ident = $td:expr ;
            $tvr:literal, $tvar:ident, $tu:literal, $tdu:literal, $tr:tt, $teq:literal, $tdesc:literal ;)* }
        $($(#[$gm:meta])* $g:ident : $S:ident = $C:ident { $($(#[$fm:meta])* $f:ident : $k:ident = $d:expr ;
            $vr:literal, $var:ident, $u:literal, $du:literal, $r:tt, $eq:literal, $desc:literal ;)* })*
    ) => {
        /// The table (order = order in the model description).
        pub static VARIABLES: &[V] = &[
            $($io,)*
            $(row!($tk, stringify!($tf), $tvr, $tvar, [$tf], $tu, $tdu, $tr, $tdesc),)*
            $($(row!($k, concat!(stringify!($g), ".", stringify!($f)), $vr, $var, [$g.$f], $u, $du, $r, $desc),)*)*
        ];
    };
}

/// Outputs only change inside `fmi2DoStep`: no direct feedthrough.
const NO_FEEDTHROUGH: Dependencies = Dependencies::None;

estimator::for_each_param!(variable_table, [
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
    V::bool_output("contact", 16, |m| m.out.contact).depends(NO_FEEDTHROUGH).describe("Contact established (debounced F_e > detect.mu_cd, detect.onset_sigmas times F_e_sigma above zero at the onset)"),
    V::bool_output("contact_lost", 17, |m| m.out.contact_lost).depends(NO_FEEDTHROUGH).describe("Contact loss latched (dF_e/dt < detect.mu_cld)"),
    V::bool_output("stiffness_valid", 18, |m| m.out.stiffness_valid).depends(NO_FEEDTHROUGH).describe("Compression since onset reached detect.min_travel"),
    V::bool_output("leak_suspected", 19, |m| m.out.leak_suspected).depends(NO_FEEDTHROUGH).describe("The two passive-mode displacement estimates disagree persistently"),
    V::bool_output("sensor_fault", 20, |m| m.out.sensor_fault).depends(NO_FEEDTHROUGH).describe("Last sample rejected (last valid output repeated), y beyond the linkage's reach, or a sensor offset being compensated"),
    V::real_output("F_e_sigma", 21, |m| m.out.F_e_sigma).unit("N").depends(NO_FEEDTHROUGH).describe("1-sigma uncertainty of F_e: observer.sigma_model, the sensor noise through the observer at its present gain, and the lag of a transient not yet caught up"),
    V::bool_output("at_stop", 22, |m| m.out.at_stop).depends(NO_FEEDTHROUGH).describe("The slider is at (or bouncing on) an end stop: y within stop.band of stop.y_min or stop.y_max, or was less than stop.hold ago. The stop's force is not reported: F_e is the external force alone, held from before the arrival through impacts and a loaded stop, followed where the one-way stop leaves it observable (at most 0 at the upper stop, at least 0 at the lower); F_e_sigma grows by stop.drift per second while it is held; no contact is declared"),
]);
