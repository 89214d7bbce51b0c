//! The variable table: the one declaration from which the model description
//! (names, value references, units, causality, start values), the GUID and
//! the get/set dispatch are all derived ("one source of truth").
//!
//! Each entry carries plain function pointers into the model, so the table is
//! a `static` array per model and dispatch needs no code generation. Start
//! values are not written in the table: they are read through the getters
//! from a freshly instantiated model, so the XML can never disagree with what
//! the FMU actually starts from.
use crate::state::State;

/// `causality` (FMI 2.0.4 §2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// `variability` (FMI 2.0.4 §2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial` (FMI 2.0.4 §2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

macro_rules! xml_names {
    ($t:ty { $($v:ident => $s:literal),* $(,)? }) => {
        impl $t {
            /// The attribute value in the model description.
            pub fn as_str(self) -> &'static str {
                match self { $(<$t>::$v => $s),* }
            }
        }
    };
}
xml_names!(Causality { Parameter => "parameter", CalculatedParameter => "calculatedParameter", Input => "input",
    Output => "output", Local => "local", Independent => "independent" });
xml_names!(Variability { Constant => "constant", Fixed => "fixed", Tunable => "tunable", Discrete => "discrete",
    Continuous => "continuous" });
xml_names!(Initial { Exact => "exact", Approx => "approx", Calculated => "calculated" });

/// The FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    /// Element name in the model description (also used in messages).
    pub fn as_str(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// How the FMU reads and writes one variable of model `M`.
/// A `None` setter means the importer can never set it (outputs).
pub enum Access<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    },
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
    String {
        get: for<'a> fn(&'a M) -> &'a str,
        set: Option<fn(&mut M, &str)>,
    },
}

impl<M> Access<M> {
    /// The FMI type.
    pub fn var_type(&self) -> VarType {
        match self {
            Access::Real { .. } => VarType::Real,
            Access::Integer { .. } => VarType::Integer,
            Access::Boolean { .. } => VarType::Boolean,
            Access::String { .. } => VarType::String,
        }
    }
    fn has_setter(&self) -> bool {
        match self {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
            Access::String { set, .. } => set.is_some(),
        }
    }
}

/// A typed value, as read from a model (start values, documentation).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    /// The value as the model description writes it (`xs:double` etc.).
    pub fn to_xml(&self) -> String {
        match self {
            Value::Real(x) => format_real(*x),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
            Value::String(s) => s.clone(),
        }
    }
}

/// Shortest text that reads back to the same `f64` (Rust's `Display`/`LowerExp`
/// both round-trip), with an exponent only where plain digits would be long.
pub fn format_real(x: f64) -> String {
    if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Dependencies of an output in `<ModelStructure><Outputs>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dependencies {
    /// `dependencies=""`: no direct feedthrough. Right for a Co-Simulation
    /// output that only changes inside `fmi2DoStep`.
    None,
    /// No attribute: depends on every known (the safe default of §2.2.8).
    All,
    /// `dependencies="…"`: these value references (inputs) feed through directly.
    On(&'static [u32]),
}

/// The `const` constructors of [`Variable`], one per kind of row: inputs
/// (fixed variability, a setter), outputs (no setter), parameters (the
/// variability as an argument, a setter).
macro_rules! constructors {
    ($($(#[$doc:meta])* $kind:ident $f:ident: $variant:ident($t:ty) $(, $var:ident)?;)*) => {
        $(constructors!(@ $kind $(#[$doc])* $f, $variant, $t $(, $var)?);)*
    };
    (@ input $(#[$doc:meta])* $f:ident, $variant:ident, $t:ty, $var:ident) => {
        $(#[$doc])*
        pub const fn $f(name: &'static str, vr: u32, get: fn(&M) -> $t, set: fn(&mut M, $t)) -> Self {
            let access = Access::$variant { get, set: Some(set) };
            Self::base(name, vr, Causality::Input, Variability::$var, access)
        }
    };
    (@ output $(#[$doc:meta])* $f:ident, $variant:ident, $t:ty, $var:ident) => {
        $(#[$doc])*
        pub const fn $f(name: &'static str, vr: u32, get: fn(&M) -> $t) -> Self {
            let access = Access::$variant { get, set: None };
            Self::base(name, vr, Causality::Output, Variability::$var, access)
        }
    };
    (@ parameter $(#[$doc:meta])* $f:ident, $variant:ident, $t:ty) => {
        $(#[$doc])*
        pub const fn $f(
            name: &'static str,
            vr: u32,
            variability: Variability,
            get: fn(&M) -> $t,
            set: fn(&mut M, $t),
        ) -> Self {
            let access = Access::$variant { get, set: Some(set) };
            Self::base(name, vr, Causality::Parameter, variability, access)
        }
    };
}

/// One row of the variable table.
pub struct Variable<M> {
    /// Dotted, structured name (`variableNamingConvention="structured"`), e.g. `valve.area`.
    pub name: &'static str,
    /// Value reference; unique across all types in this layer.
    pub vr: u32,
    pub causality: Causality,
    pub variability: Variability,
    /// `None`: attribute omitted, FMI's default for the causality/variability applies.
    pub initial: Option<Initial>,
    pub description: &'static str,
    /// Unit name; must be one of the model's `UnitDefinitions`.
    pub unit: Option<&'static str>,
    /// Display unit; must be a `DisplayUnit` of `unit`.
    pub display_unit: Option<&'static str>,
    /// Inclusive bounds (Real and Integer), enforced on every set.
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Output dependencies for `ModelStructure` (only read for outputs).
    pub dependencies: Dependencies,
    pub access: Access<M>,
}

impl<M> Variable<M> {
    const fn base(
        name: &'static str,
        vr: u32,
        causality: Causality,
        variability: Variability,
        access: Access<M>,
    ) -> Self {
        Variable {
            name,
            vr,
            causality,
            variability,
            initial: None,
            description: "",
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            dependencies: Dependencies::None,
            access,
        }
    }

    constructors! {
        /// A continuous Real input.
        input real_input: Real(f64), Continuous;
        /// A discrete Boolean input.
        input bool_input: Boolean(bool), Discrete;
        /// A continuous Real output.
        output real_output: Real(f64), Continuous;
        /// A discrete Boolean output.
        output bool_output: Boolean(bool), Discrete;
        /// A discrete Integer output.
        output int_output: Integer(i32), Discrete;
        /// A Real parameter (`variability` fixed or tunable).
        parameter real_param: Real(f64);
        /// An Integer parameter.
        parameter int_param: Integer(i32);
        /// A Boolean parameter.
        parameter bool_param: Boolean(bool);
        /// A String parameter.
        parameter string_param: String(&str);
    }

    /// Sets the unit.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }
    /// Sets unit and display unit.
    pub const fn units(mut self, unit: &'static str, display: &'static str) -> Self {
        self.unit = Some(unit);
        self.display_unit = Some(display);
        self
    }
    /// Sets the lower bound.
    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }
    /// Sets the upper bound.
    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }
    /// Sets the description.
    pub const fn describe(mut self, text: &'static str) -> Self {
        self.description = text;
        self
    }
    /// Sets the output dependencies.
    pub const fn depends(mut self, deps: Dependencies) -> Self {
        self.dependencies = deps;
        self
    }
    /// Sets `initial` explicitly.
    pub const fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    /// FMI type.
    pub fn var_type(&self) -> VarType {
        self.access.var_type()
    }

    /// `initial` with FMI's defaults filled in (FMI 2.0.4 §2.2.7 table of
    /// causality × variability): parameters are exact, calculated
    /// quantities are calculated; inputs and independents have none.
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match self.causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::CalculatedParameter | Causality::Output | Causality::Local => {
                if self.variability == Variability::Constant {
                    Some(Initial::Exact)
                } else {
                    Some(Initial::Calculated)
                }
            }
            Causality::Input | Causality::Independent => None,
        }
    }

    /// Whether the model description carries a start value for this variable.
    pub fn has_start(&self) -> bool {
        self.causality == Causality::Input
            || matches!(
                self.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            )
    }

    /// Reads the current value.
    pub fn read(&self, model: &M) -> Value {
        match &self.access {
            Access::Real { get, .. } => Value::Real(get(model)),
            Access::Integer { get, .. } => Value::Integer(get(model)),
            Access::Boolean { get, .. } => Value::Boolean(get(model)),
            Access::String { get, .. } => Value::String(get(model).to_owned()),
        }
    }

    /// May the importer set this variable in `state`? The rules of FMI 2.0.4
    /// §4.2.4 (footnotes of the Co-Simulation state table):
    /// - Instantiated: any non-constant variable with initial exact/approx, and inputs;
    /// - InitializationMode: non-constant variables with initial exact, and inputs;
    /// - StepComplete: inputs and tunable parameters only.
    ///
    /// `Err` says why not, naming the variable. The text is only built on
    /// that path: every `fmi2Set*` of every step passes through here.
    pub fn settable(&self, state: State) -> Result<(), String> {
        let fixed = !self.access.has_setter() || self.variability == Variability::Constant;
        let input = self.causality == Causality::Input;
        let init = self.effective_initial();
        let ok = !fixed
            && match state {
                State::Instantiated => {
                    input || matches!(init, Some(Initial::Exact | Initial::Approx))
                }
                State::InitializationMode => input || init == Some(Initial::Exact),
                State::StepComplete => {
                    input
                        || (self.causality == Causality::Parameter
                            && self.variability == Variability::Tunable)
                }
                _ => false,
            };
        if ok {
            return Ok(());
        }
        let (name, vr) = (self.name, self.vr);
        let (causality, variability) = (self.causality.as_str(), self.variability.as_str());
        Err(if fixed {
            format!(
                "variable '{name}' (valueReference {vr}) has causality {causality} and \
                 variability {variability} and cannot be set"
            )
        } else if state == State::StepComplete {
            format!(
                "variable '{name}' (valueReference {vr}) is a {variability} {causality} and cannot \
                 be set after initialization (only inputs and tunable parameters can)"
            )
        } else {
            format!(
                "variable '{name}' (valueReference {vr}) cannot be set in state {}",
                state.name()
            )
        })
    }

    /// Checks a Real/Integer value against `min`/`max` (NaN never passes a bound,
    /// and a Real parameter may never be NaN). Allocation-free when the value
    /// passes, since it runs on every set of every step.
    pub fn check_range(&self, x: f64) -> Result<(), String> {
        if x.is_nan() && self.causality == Causality::Parameter {
            return Err(format!(
                "{} = NaN is not a valid parameter value",
                self.name
            ));
        }
        // " Pa" after each number when the variable has a unit.
        let (sep, unit) = match self.unit {
            Some(u) => (" ", u),
            None => ("", ""),
        };
        if let Some(min) = self.min {
            if !(x >= min) {
                return Err(format!(
                    "{} = {x}{sep}{unit} is below its minimum {min}{sep}{unit}",
                    self.name
                ));
            }
        }
        if let Some(max) = self.max {
            if !(x <= max) {
                return Err(format!(
                    "{} = {x}{sep}{unit} is above its maximum {max}{sep}{unit}",
                    self.name
                ));
            }
        }
        Ok(())
    }
}

/// Exponents of the SI base units (FMI 2.0.4 §2.2.2 `BaseUnit`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub a: i8,
    pub k: i8,
    pub mol: i8,
    pub cd: i8,
    pub rad: i8,
}

/// A display unit: `display = factor * value + offset` (FMI 2.0.4 §2.2.2),
/// so kPa from Pa has factor 0.001 and mm from m has factor 1000.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// One `<Unit>` of `UnitDefinitions`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display: &'static [DisplayUnit],
}

/// A vocabulary of common SI units with the display units people read, for
/// any model to pick from. The layer declares none of them by itself: a
/// model's `ModelInfo::units` lists the ones its XML defines, and
/// [`validate`] checks that every variable's unit is among them.
pub mod units {
    use super::{BaseUnit, DisplayUnit, Unit};

    const fn b(kg: i8, m: i8, s: i8, rad: i8) -> BaseUnit {
        BaseUnit {
            kg,
            m,
            s,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad,
        }
    }
    const fn d(name: &'static str, factor: f64) -> DisplayUnit {
        DisplayUnit {
            name,
            factor,
            offset: 0.0,
        }
    }
    const fn u(name: &'static str, base: BaseUnit, display: &'static [DisplayUnit]) -> Unit {
        Unit {
            name,
            base,
            display,
        }
    }
    /// Degrees per radian.
    const DEG: f64 = 180.0 / core::f64::consts::PI;

    pub const PA: Unit = u("Pa", b(1, -1, -2, 0), &[d("kPa", 1e-3)]);
    pub const M: Unit = u("m", b(0, 1, 0, 0), &[d("mm", 1e3)]);
    pub const N: Unit = u("N", b(1, 1, -2, 0), &[]);
    pub const RAD: Unit = u("rad", b(0, 0, 0, 1), &[d("deg", DEG)]);
    pub const N_PER_M: Unit = u("N/m", b(1, 0, -2, 0), &[d("N/mm", 1e-3)]);
    pub const S: Unit = u("s", b(0, 0, 1, 0), &[d("ms", 1e3)]);
    pub const M_PER_S: Unit = u("m/s", b(0, 1, -1, 0), &[d("mm/s", 1e3)]);
    pub const M2: Unit = u("m2", b(0, 2, 0, 0), &[d("mm2", 1e6)]);
    pub const KG: Unit = u("kg", b(1, 0, 0, 0), &[d("g", 1e3)]);
    pub const KG_M2: Unit = u("kg.m2", b(1, 2, 0, 0), &[]);
    pub const PER_S: Unit = u("1/s", b(0, 0, -1, 0), &[]);
    pub const N_PER_S: Unit = u("N/s", b(1, 1, -3, 0), &[]);
    pub const RAD_PER_S: Unit = u("rad/s", b(0, 0, -1, 1), &[]);

    /// All of the above.
    pub const STANDARD: &[Unit] = &[
        PA, M, N, RAD, N_PER_M, S, M_PER_S, M2, KG, KG_M2, PER_S, N_PER_S, RAD_PER_S,
    ];
}

/// The variable called `name` in a model's table (names are unique:
/// [`validate`] checks it), for tools and tests that address variables the
/// way a user does.
pub fn by_name<'a, M>(vars: &'a [Variable<M>], name: &str) -> Option<&'a Variable<M>> {
    vars.iter().find(|v| v.name == name)
}

/// Checks a table for the mistakes the XML schema and the dispatch cannot
/// tolerate: duplicate names or value references, undefined units, missing
/// setters, start values outside their bounds.
pub fn validate<M>(vars: &[Variable<M>], units: &[Unit], defaults: &M) -> Result<(), String> {
    let mut names = std::collections::HashSet::new();
    let mut vrs = std::collections::HashSet::new();
    for v in vars {
        if v.name.is_empty() {
            return Err(format!("valueReference {} has an empty name", v.vr));
        }
        if !names.insert(v.name) {
            return Err(format!("variable name '{}' appears twice", v.name));
        }
        if !vrs.insert(v.vr) {
            return Err(format!(
                "valueReference {} is used twice (second: '{}')",
                v.vr, v.name
            ));
        }
        if let Some(u) = v.unit {
            let Some(def) = units.iter().find(|d| d.name == u) else {
                return Err(format!(
                    "'{}' uses unit '{u}', which is not in UnitDefinitions",
                    v.name
                ));
            };
            if let Some(du) = v.display_unit {
                if !def.display.iter().any(|d| d.name == du) {
                    return Err(format!(
                        "'{}' uses displayUnit '{du}', which unit '{u}' does not define",
                        v.name
                    ));
                }
            }
        } else if v.display_unit.is_some() {
            return Err(format!("'{}' has a displayUnit but no unit", v.name));
        }
        if (v.unit.is_some() || v.min.is_some() || v.max.is_some())
            && !matches!(v.var_type(), VarType::Real | VarType::Integer)
        {
            return Err(format!(
                "'{}' is {} and cannot have a unit or bounds",
                v.name,
                v.var_type().as_str()
            ));
        }
        let needs_setter = matches!(v.causality, Causality::Input | Causality::Parameter);
        if needs_setter != v.access.has_setter() {
            return Err(format!(
                "'{}' ({}) {} a setter",
                v.name,
                v.causality.as_str(),
                if needs_setter {
                    "needs"
                } else {
                    "must not have"
                }
            ));
        }
        if v.has_start() {
            match v.read(defaults) {
                Value::Real(x) => v.check_range(x).map_err(|e| format!("start value: {e}"))?,
                Value::Integer(i) => v
                    .check_range(i as f64)
                    .map_err(|e| format!("start value: {e}"))?,
                _ => {}
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    type V = Variable<f64>;

    /// The refusals, in full: they are built only on the error path now, and
    /// importers' users read them.
    #[test]
    fn settable_messages_name_the_variable_and_the_rule() {
        let out = V::real_output("y", 10, |m| *m);
        assert_eq!(
            out.settable(State::StepComplete).unwrap_err(),
            "variable 'y' (valueReference 10) has causality output and variability continuous and cannot be set"
        );
        let fixed = V::real_param("m", 101, Variability::Fixed, |m| *m, |m, v| *m = v);
        assert_eq!(fixed.settable(State::Instantiated), Ok(()));
        assert_eq!(fixed.settable(State::InitializationMode), Ok(()));
        assert_eq!(
            fixed.settable(State::StepComplete).unwrap_err(),
            "variable 'm' (valueReference 101) is a fixed parameter and cannot be set after \
             initialization (only inputs and tunable parameters can)"
        );
        assert_eq!(
            fixed.settable(State::Terminated).unwrap_err(),
            "variable 'm' (valueReference 101) cannot be set in state Terminated"
        );
        let approx = V::real_param("a", 102, Variability::Fixed, |m| *m, |m, v| *m = v)
            .initial(Initial::Approx);
        assert_eq!(approx.settable(State::Instantiated), Ok(()));
        assert_eq!(
            approx.settable(State::InitializationMode).unwrap_err(),
            "variable 'a' (valueReference 102) cannot be set in state InitializationMode"
        );
        let input = V::real_input("u", 0, |m| *m, |m, v| *m = v);
        for s in [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
        ] {
            assert_eq!(input.settable(s), Ok(()), "{s:?}");
        }
        assert!(input.settable(State::StepFailed).is_err());
        let tunable = V::real_param("k", 103, Variability::Tunable, |m| *m, |m, v| *m = v);
        assert_eq!(tunable.settable(State::StepComplete), Ok(()));
    }

    #[test]
    fn range_messages_carry_the_unit_only_when_there_is_one() {
        let p = V::real_param("p", 1, Variability::Tunable, |m| *m, |m, v| *m = v)
            .unit("Pa")
            .min(0.0)
            .max(1e6);
        assert_eq!(p.check_range(0.0), Ok(()));
        assert_eq!(p.check_range(1e6), Ok(()));
        assert_eq!(
            p.check_range(-2.5).unwrap_err(),
            "p = -2.5 Pa is below its minimum 0 Pa"
        );
        assert_eq!(
            p.check_range(2e6).unwrap_err(),
            "p = 2000000 Pa is above its maximum 1000000 Pa"
        );
        assert_eq!(
            p.check_range(f64::NAN).unwrap_err(),
            "p = NaN is not a valid parameter value"
        );
        let n = V::real_input("n", 2, |m| *m, |m, v| *m = v).max(3.0);
        assert_eq!(
            n.check_range(4.0).unwrap_err(),
            "n = 4 is above its maximum 3"
        );
        assert_eq!(
            n.check_range(f64::NAN).unwrap_err(),
            "n = NaN is above its maximum 3",
            "NaN fails a bound of an input"
        );
        let free = V::real_input("f", 3, |m| *m, |m, v| *m = v);
        assert_eq!(
            free.check_range(f64::NAN),
            Ok(()),
            "no bound, an input: NaN passes"
        );
    }
}
