//! The C parameter structs (`mech_params` and its `mech_*_params` groups),
//! generated from the estimator's parameter schema
//! (`estimator::for_each_param!`, `estimator/src/schema.rs`), with the
//! conversions to and from the Rust `Params`.
//!
//! A parameter is declared only by its schema row; its C field, with its
//! type (`double` for a number, `bool` for a flag, `int32_t` for
//! `calib.spring_model`) and its documentation (the row's description and
//! SI unit), comes from there, in the row's order. The field order is the
//! ABI: the schema says to append new rows at the end of their group.
//!
//! cbindgen, which writes the C header, does not expand macros, so this
//! module also gives it the source of the same structs as text
//! ([`PARAMS_C_SOURCE`], built from the same rows by `concat!`);
//! `capi/tests/header.rs` hands that text to cbindgen with the crate, and
//! checks with a C compiler that the header's layout is the one compiled
//! here ([`param_layout`]: every field's offset and size).
use crate::ffi::{MECH_SPRING_ANALYTIC, MECH_SPRING_LINEAR, MECH_SPRING_ODD_POLYNOMIAL};
use core::mem::{offset_of, size_of_val};
use estimator::params::SpringKind;
use estimator::{ParamError, Params};

/// A struct from its head, its fields' `[docs] name Kind,`, each typed by its
/// kind's C type, and fields written out to close it. A muncher, because
/// `derive` refuses fields whose type is a macro call.
macro_rules! c_struct {
    ([$($head:tt)*] { $($done:tt)* } { $($tail:tt)* }) => {
        $($head)* { $($done)* $($tail)* }
    };
    ([$($head:tt)*] { $($done:tt)* } $tail:tt [$($doc:tt)*] $f:ident Real, $($rest:tt)*) => {
        c_struct!([$($head)*] { $($done)* $($doc)* pub $f: f64, } $tail $($rest)*);
    };
    ([$($head:tt)*] { $($done:tt)* } $tail:tt [$($doc:tt)*] $f:ident Bool, $($rest:tt)*) => {
        c_struct!([$($head)*] { $($done)* $($doc)* pub $f: bool, } $tail $($rest)*);
    };
    ([$($head:tt)*] { $($done:tt)* } $tail:tt [$($doc:tt)*] $f:ident Spring, $($rest:tt)*) => {
        c_struct!([$($head)*] { $($done)* $($doc)* pub $f: i32, } $tail $($rest)*);
    };
}

/// The Rust spelling of a kind's C type, for [`PARAMS_C_SOURCE`]; the same
/// types as [`c_struct!`]'s (the header test checks the layouts agree).
macro_rules! c_type_name {
    (Real) => {
        "f64"
    };
    (Bool) => {
        "bool"
    };
    (Spring) => {
        "i32"
    };
}

/// A C field's documentation: the row's description and its SI unit.
macro_rules! c_doc {
    ($desc:literal, "") => {
        concat!(" ", $desc, ".")
    };
    ($desc:literal, $u:literal) => {
        concat!(" ", $desc, ", ", $u, ".")
    };
}

/// The documentation of `mech_params` (a fact of the C API, not of a
/// parameter), its lines joined by `$sep`.
macro_rules! mech_params_doc {
    ($sep:literal) => {
        concat!(
            " Every estimator parameter, f64 and SI, grouped and named as the FMU's",
            $sep,
            " dotted parameters: `p.linkage.L` is \"linkage.L\" in error messages.",
            $sep,
            " Fill it with mech_params_default() and change what you calibrated."
        )
    };
}

/// The structs, their source text, their layout and the conversions, from
/// the schema's rows.
macro_rules! c_params {
    (()
        $(#[$tm:meta])*
        top { $($(#[$tfm:meta])* $tf:ident : $tk:ident = $td:expr ;
            $tvr:literal, $tvar:ident, $tu:tt, $tdu:tt, $tr:tt, $teq:tt, $tdesc:literal ;)* }
        $(#[doc = $title:literal] $(#[$gm:meta])*
        $g:ident : $S:ident = $C:ident { $($(#[$fm:meta])* $f:ident : $k:ident = $d:expr ;
            $vr:literal, $var:ident, $u:tt, $du:tt, $r:tt, $eq:tt, $desc:literal ;)* })*
    ) => {
        $(
            c_struct! {
                [
                    #[doc = concat!(" `", stringify!($g), ".*`:", $title)]
                    #[repr(C)]
                    #[derive(Clone, Copy, Debug, PartialEq)]
                    pub struct $C
                ]
                {}
                {}
                $([#[doc = c_doc!($desc, $u)]] $f $k,)*
            }
        )*

        c_struct! {
            [
                #[doc = mech_params_doc!("\n")]
                #[repr(C)]
                #[derive(Clone, Copy, Debug, PartialEq)]
                pub struct mech_params
            ]
            {}
            {
                $(
                    #[doc = concat!(" `", stringify!($g), ".*`:", $title)]
                    pub $g: $C,
                )*
            }
            $([#[doc = c_doc!($tdesc, $tu)]] $tf $tk,)*
        }

        /// The Rust source of the structs above as cbindgen should read it
        /// (the same rows, names, types and documentation).
        pub const PARAMS_C_SOURCE: &str = concat!(
            $(
                "/// `", stringify!($g), ".*`:", $title, "\n",
                "#[repr(C)]\n",
                "pub struct ", stringify!($C), " {\n",
                $(
                    "    ///", c_doc!($desc, $u), "\n",
                    "    pub ", stringify!($f), ": ", c_type_name!($k), ",\n",
                )*
                "}\n\n",
            )*
            "///", mech_params_doc!("\n///"), "\n",
            "#[repr(C)]\n",
            "pub struct mech_params {\n",
            $(
                "    ///", c_doc!($tdesc, $tu), "\n",
                "    pub ", stringify!($tf), ": ", c_type_name!($tk), ",\n",
            )*
            $(
                "    /// `", stringify!($g), ".*`:", $title, "\n",
                "    pub ", stringify!($g), ": ", stringify!($C), ",\n",
            )*
            "}\n",
        );

        /// Number of parameters (fields of the C structs).
        pub const PARAM_COUNT: usize =
            [$(stringify!($tf),)* $($(stringify!($f),)*)*].len();

        /// Every parameter's dotted name with the offset of its field in
        /// `mech_params` and its size, in bytes, as compiled; the header test
        /// compares them with what a C compiler makes of the header.
        pub fn param_layout() -> [(&'static str, usize, usize); PARAM_COUNT] {
            let p = params_to_c(&Params::default());
            [
                $((stringify!($tf), offset_of!(mech_params, $tf), size_of_val(&p.$tf)),)*
                $($((
                    concat!(stringify!($g), ".", stringify!($f)),
                    offset_of!(mech_params, $g) + offset_of!($C, $f),
                    size_of_val(&p.$g.$f),
                ),)*)*
            ]
        }

        /// The Rust parameters of a C struct. Only `calib.spring_model` can be
        /// refused here (an integer from C must not become an invalid Rust
        /// enum); every other value is checked by `Estimator::new`.
        pub fn params_from_c(p: &mech_params) -> Result<Params<f64>, ParamError> {
            let mech_params { $($tf,)* $($g: $C { $($f,)* },)* } = *p;
            Ok(Params {
                $($tf: CField::into_rust($tf)?,)*
                $($g: estimator::params::$S { $($f: CField::into_rust($f)?,)* },)*
            })
        }

        /// The C struct of Rust parameters.
        pub fn params_to_c(p: &Params<f64>) -> mech_params {
            let Params { $($tf,)* $($g: estimator::params::$S { $($f,)* },)* } = *p;
            mech_params {
                $($tf: CField::from_rust($tf),)*
                $($g: $C { $($f: CField::from_rust($f),)* },)*
            }
        }
    };
}
estimator::for_each_param!(c_params);

/// One parameter between its C form and its Rust form: the identity for the
/// numbers and flags, an integer code for the spring model (a C enum's value
/// is not checked by C, so it becomes a Rust enum only after a check).
trait CField<R>: Sized {
    fn into_rust(self) -> Result<R, ParamError>;
    fn from_rust(r: R) -> Self;
}

impl CField<f64> for f64 {
    fn into_rust(self) -> Result<f64, ParamError> {
        Ok(self)
    }
    fn from_rust(r: f64) -> Self {
        r
    }
}

impl CField<bool> for bool {
    fn into_rust(self) -> Result<bool, ParamError> {
        Ok(self)
    }
    fn from_rust(r: bool) -> Self {
        r
    }
}

/// `calib.spring_model`, the only integer parameter.
impl CField<SpringKind> for i32 {
    fn into_rust(self) -> Result<SpringKind, ParamError> {
        match self {
            MECH_SPRING_LINEAR => Ok(SpringKind::Linear),
            MECH_SPRING_ANALYTIC => Ok(SpringKind::Analytic),
            MECH_SPRING_ODD_POLYNOMIAL => Ok(SpringKind::OddPolynomial),
            other => Err(ParamError::new(
                "calib.spring_model",
                other as f64,
                "",
                "must be 0 (linear), 1 (analytic) or 2 (odd polynomial)",
            )),
        }
    }
    fn from_rust(r: SpringKind) -> Self {
        match r {
            SpringKind::Linear => MECH_SPRING_LINEAR,
            SpringKind::Analytic => MECH_SPRING_ANALYTIC,
            SpringKind::OddPolynomial => MECH_SPRING_ODD_POLYNOMIAL,
        }
    }
}
