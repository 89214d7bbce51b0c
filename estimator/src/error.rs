//! The error of a refused parameter or state, and the checks that make one.
//!
//! A [`ParamError`] names the value as the FMU does ("linkage.L"), gives
//! the value, its unit and what it must satisfy, so that every refusal
//! reads the same whether it reaches a user through the FMU's log, the C
//! API or Rust.
use crate::Real;
use core::fmt;

/// A parameter the constructor refused, e.g. "linkage.L (0.02 m) must exceed linkage.R (0.03 m)".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Dotted name as the FMU exposes it, e.g. "linkage.L" (compares equal
    /// to a `&str`; a state's field has a path, e.g. "state.observer.r").
    pub name: Name,
    /// The offending value, SI.
    pub value: f64,
    /// What it must satisfy, e.g. "must exceed linkage.R".
    pub requirement: &'static str,
    /// A second value the requirement refers to (NaN if none).
    pub other: f64,
    /// SI unit of `value` and `other` ("" if dimensionless).
    pub unit: &'static str,
}

/// The dotted name of a refused value: a parameter's static FMI name, or a
/// root ("state") and the path of a field below it, found by walking the
/// value ([`crate::validation::validate_state`]) and so never stored as one
/// string. Prints, and compares with a `&str`, as the dotted name.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Name {
    root: &'static str,
    path: FieldPath,
}

impl Name {
    /// `root.path`, e.g. "state" and `observer.r`.
    pub fn at(root: &'static str, path: FieldPath) -> Self {
        Name { root, path }
    }

    /// The name when it is one static string (every parameter's).
    pub fn as_static(&self) -> Option<&'static str> {
        if self.path.len == 0 && self.path.index.is_none() {
            Some(self.root)
        } else {
            None
        }
    }
}

impl From<&'static str> for Name {
    fn from(root: &'static str) -> Self {
        Name::at(root, FieldPath::EMPTY)
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.root)?;
        if self.path.len > 0 {
            write!(f, ".{}", self.path)?;
        }
        Ok(())
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "\"{self}\"")
    }
}

impl PartialEq<&str> for Name {
    fn eq(&self, other: &&str) -> bool {
        /// Consumes `rest` as the name is printed; a mismatch sticks.
        struct Match<'a> {
            rest: &'a str,
            same: bool,
        }
        impl fmt::Write for Match<'_> {
            fn write_str(&mut self, s: &str) -> fmt::Result {
                match self.rest.strip_prefix(s) {
                    Some(r) if self.same => self.rest = r,
                    _ => self.same = false,
                }
                Ok(())
            }
        }
        let mut m = Match {
            rest: other,
            same: true,
        };
        let _ = fmt::write(&mut m, format_args!("{self}"));
        m.same && m.rest.is_empty()
    }
}

/// The path of a field inside a nested value, e.g. `stiffness.p[1]`: up to
/// [`FieldPath::DEPTH`] static field names and the index of an array
/// element. A plain value (`Copy`, no allocation), so it fits a `no_std`
/// error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct FieldPath {
    names: [&'static str; FieldPath::DEPTH],
    len: usize,
    index: Option<usize>,
}

impl FieldPath {
    /// Deepest nesting a path records (the estimator's state nests three deep).
    pub const DEPTH: usize = 6;

    /// No path: the error is about `name` itself.
    pub const EMPTY: FieldPath = FieldPath {
        names: [""; FieldPath::DEPTH],
        len: 0,
        index: None,
    };

    /// The field names, outermost first.
    pub fn names(&self) -> &[&'static str] {
        &self.names[..self.len]
    }

    /// The array element the path ends in, if any.
    pub fn index(&self) -> Option<usize> {
        self.index
    }

    /// Enters field `name` (ignored beyond [`FieldPath::DEPTH`]).
    pub(crate) fn push(&mut self, name: &'static str) {
        if self.len < Self::DEPTH {
            self.names[self.len] = name;
            self.len += 1;
        }
        self.index = None;
    }

    /// Leaves the innermost field.
    pub(crate) fn pop(&mut self) {
        self.len = self.len.saturating_sub(1);
        self.index = None;
    }

    /// Points at element `i` of the innermost field (an array).
    pub(crate) fn at(&mut self, i: usize) {
        self.index = Some(i);
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, n) in self.names().iter().enumerate() {
            if i > 0 {
                f.write_str(".")?;
            }
            f.write_str(n)?;
        }
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        Ok(())
    }
}

impl ParamError {
    /// A refused value with no second value.
    pub fn new(
        name: &'static str,
        value: f64,
        unit: &'static str,
        requirement: &'static str,
    ) -> Self {
        ParamError {
            name: Name::from(name),
            value,
            requirement,
            other: f64::NAN,
            unit,
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sep = if self.unit.is_empty() { "" } else { " " };
        write!(
            f,
            "{} ({}{}{}) {}",
            self.name, self.value, sep, self.unit, self.requirement
        )?;
        if !self.other.is_nan() {
            write!(f, " ({}{}{})", self.other, sep, self.unit)?;
        }
        Ok(())
    }
}

impl core::error::Error for ParamError {}

pub(crate) fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

pub(crate) fn err<T: Real>(
    name: &'static str,
    x: T,
    unit: &'static str,
    requirement: &'static str,
) -> ParamError {
    ParamError {
        name: Name::from(name),
        value: to_f64(x),
        requirement,
        other: f64::NAN,
        unit,
    }
}

pub(crate) fn err2<T: Real>(
    name: &'static str,
    x: T,
    unit: &'static str,
    requirement: &'static str,
    other: T,
) -> ParamError {
    ParamError {
        name: Name::from(name),
        value: to_f64(x),
        requirement,
        other: to_f64(other),
        unit,
    }
}

pub(crate) fn finite<T: Real>(
    name: &'static str,
    x: T,
    unit: &'static str,
) -> Result<(), ParamError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(err(name, x, unit, "must be finite"))
    }
}

pub(crate) fn positive<T: Real>(
    name: &'static str,
    x: T,
    unit: &'static str,
) -> Result<(), ParamError> {
    finite(name, x, unit)?;
    if x > T::zero() {
        Ok(())
    } else {
        Err(err(name, x, unit, "must be positive"))
    }
}

pub(crate) fn non_negative<T: Real>(
    name: &'static str,
    x: T,
    unit: &'static str,
) -> Result<(), ParamError> {
    finite(name, x, unit)?;
    if x >= T::zero() {
        Ok(())
    } else {
        Err(err(name, x, unit, "must not be negative"))
    }
}
