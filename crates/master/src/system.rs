//! A package resolved once for every front end (`simulate`, `sweep`, `animate`, `linearize`,
//! `plot`, `info`, the Python module): its components with their model descriptions, and the
//! value of every variable under one merge rule. Each layer goes over the one before, the last
//! value given to a variable winning:
//!
//! 1. the start values of each unit's model description;
//! 2. the parameter set: the files the SSD binds to each component, or, for a set the package
//!    carries named (`MFI`), its `resources/<set>/<component>.ssv`, which replace every bound
//!    file (the system's too: a carried set gives each component all its values);
//! 3. the SSD's inline values of each component;
//! 4. the system-level parameters, facts such as `insect.mass` set on each of their targets
//!    through the package's mapping (`resources/facts.ssm`): the bound system-level files (not
//!    with a carried set named, which replaced them), then a `.ssv` file of one's own, which must
//!    give every fact of the system that has no default value ([`crate::ssp::FACTS`]);
//! 5. the overrides (`--set`, Python's assignments), `component.variable=value` or
//!    `fact=value`, in order: a fact sets each of its targets, so a component's own name after it
//!    overrides one target.

use std::collections::BTreeMap;
use std::path::Path;

use vifs_modeldescription::{Causality, Initial, ModelDescription, VarType};

use crate::error::Error;
use crate::facts::{Mapping, retype};
use crate::names::{no_component_nor_fact, no_variable};
use crate::replace::{Fit, Replacement, check_interface};
use crate::ssp::{FACTS, Package, SYSTEMS, Ssd, Value, parse_ssv};

/// What a front end chooses over the package's own values (layers 2, 4 and 5 of the rule).
#[derive(Clone, Debug, Default)]
pub struct Choice {
    /// A set the package carries (`resources/<set>/`), or a `.ssv` file of facts and
    /// component.variable names.
    pub parameter_set: Option<String>,
    /// `component.variable=value` or `fact=value`, in order.
    pub assignments: Vec<String>,
    /// Components replaced by FMUs of one's own ([`crate::replace`]), checked against their
    /// connections before anything runs.
    pub replacements: Vec<Replacement>,
}

impl Choice {
    /// A parameter set (carried or a `.ssv` file), or none for the bound one, with no overrides.
    pub fn set(parameter_set: Option<String>) -> Choice {
        Choice {
            parameter_set,
            ..Choice::default()
        }
    }
}

/// One component of a resolved system.
#[derive(Clone, Debug)]
pub struct Component {
    pub name: String,
    /// Path of its FMU inside the package.
    pub source: String,
    pub md: ModelDescription,
    /// The values layers 2 to 5 give, one per variable in the order first given, each the last
    /// value given: what a master sets before initialisation.
    pub(crate) given: Vec<(String, Value)>,
}

impl Component {
    /// A component of unit `md` named `name` with its start values only (a unit drawn without a
    /// package).
    pub fn with_start_values(name: &str, md: ModelDescription) -> Component {
        Component {
            name: name.to_owned(),
            source: String::new(),
            md,
            given: Vec::new(),
        }
    }

    /// The values set over the start values, in the order first given.
    pub fn given(&self) -> &[(String, Value)] {
        &self.given
    }

    /// The resolved value of `variable`: the value given, else its start value; None for a
    /// variable it does not have or one without a start value.
    pub fn value(&self, variable: &str) -> Option<Value> {
        match self.given.iter().find(|(name, _)| name == variable) {
            Some((_, value)) => Some(value.clone()),
            None => {
                let v = self.md.variable(variable)?;
                Value::parse(v.ty, v.start.as_deref()?).ok()
            }
        }
    }

    /// Every variable with a resolved value, by name.
    pub fn values(&self) -> BTreeMap<String, Value> {
        self.md
            .variables
            .iter()
            .filter_map(|v| Some((v.name.clone(), self.value(&v.name)?)))
            .collect()
    }

    /// A resolved value as a number (Integer and Boolean too), or why it has none: a variable
    /// with no value is an [`Error::UnknownName`], a String an [`Error::Parameter`].
    pub fn number(&self, variable: &str) -> Result<f64, Error> {
        match self.resolved(variable).map_err(Error::UnknownName)? {
            Value::Real(x) => Ok(x),
            Value::Integer(x) => Ok(x.into()),
            Value::Boolean(x) => Ok(f64::from(u8::from(x))),
            Value::String(_) => Err(Error::Parameter(format!(
                "{}.{variable} is a String",
                self.name
            ))),
        }
    }

    fn resolved(&self, variable: &str) -> Result<Value, String> {
        self.value(variable)
            .ok_or_else(|| format!("{} has no parameter {variable}", self.name))
    }

    fn give(&mut self, variable: String, value: Value) {
        match self.given.iter_mut().find(|(name, _)| *name == variable) {
            Some((_, old)) => *old = value,
            None => self.given.push((variable, value)),
        }
    }
}

/// The physics' constructors read a component's resolved values, as its unit reads its own.
impl vifs_physics::parameters::Parameters for Component {
    fn real(&self, name: &str) -> Result<f64, String> {
        match self.resolved(name)? {
            Value::Real(x) => Ok(x),
            other => Err(format!("{}.{name} is {other:?}, not a Real", self.name)),
        }
    }
    fn integer(&self, name: &str) -> Result<i32, String> {
        match self.resolved(name)? {
            Value::Integer(x) => Ok(x),
            other => Err(format!("{}.{name} is {other:?}, not an Integer", self.name)),
        }
    }
    fn boolean(&self, name: &str) -> Result<bool, String> {
        match self.resolved(name)? {
            Value::Boolean(x) => Ok(x),
            other => Err(format!("{}.{name} is {other:?}, not a Boolean", self.name)),
        }
    }
}

/// A package with every component's values resolved by the rule of this module.
pub struct System {
    pub package: Package,
    pub components: Vec<Component>,
    /// The facts of the package and their targets (empty for a package without facts).
    pub mapping: Mapping,
    /// What a front end shows the user before the run: the units converted on a replaced
    /// component's connections, the inputs no connection feeds, and, as warnings, the
    /// parameters a replaced unit lacks (skipped: a unit of one's own need not have every
    /// parameter of the project's).
    pub notes: Vec<String>,
    /// The components [`System::leave_out`] took out: the facts' targets in them are passed over.
    left_out: Vec<String>,
}

/// Whether `target` (`component.variable`) is a variable of `component`.
fn in_component(target: &str, component: &str) -> bool {
    target.split_once('.').is_some_and(|(c, _)| c == component)
}

impl std::fmt::Debug for System {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "System({}, {:?})",
            self.package.path.display(),
            self.names()
        )
    }
}

impl System {
    /// Opens the package at `path` and resolves it under `choice`.
    pub fn open(path: &Path, choice: &Choice) -> Result<System, Error> {
        let mut package = Package::open_replaced(path, &choice.replacements)?;
        let mds = package
            .model_descriptions()?
            .into_iter()
            .map(|(_, md)| md)
            .collect();
        System::resolve(package, mds, choice)
    }

    /// Resolves `package` under `choice`, with its components' model descriptions `mds` (in the
    /// SSD's order) read already.
    pub fn resolve(
        package: Package,
        mds: Vec<ModelDescription>,
        choice: &Choice,
    ) -> Result<System, Error> {
        System::resolve_fitted(package, mds, choice, &mut BTreeMap::new())
    }

    /// [`System::resolve`] with the interface checks of replaced components found in `fits`
    /// (by component) taken as made, and those not there made and added.
    pub fn resolve_fitted(
        mut package: Package,
        mds: Vec<ModelDescription>,
        choice: &Choice,
        fits: &mut BTreeMap<String, Fit>,
    ) -> Result<System, Error> {
        let mapping = package.mapping()?;
        let components = package
            .ssd
            .components
            .iter()
            .zip(mds)
            .map(|(c, md)| Component {
                name: c.name.clone(),
                source: c.source.clone(),
                md,
                given: Vec::new(),
            })
            .collect();
        let mut system = System {
            package,
            components,
            mapping,
            notes: Vec::new(),
            left_out: Vec::new(),
        };
        system.check_replaced(fits)?;
        let mut skipped = BTreeMap::new();
        system.parameter_set(choice.parameter_set.as_deref(), &mut skipped)?;
        system.skip_facts(&mut skipped);
        system.system_level(choice.parameter_set.as_deref())?;
        for assignment in &choice.assignments {
            system.assign(assignment)?;
        }
        for (component, names) in skipped {
            let r = system
                .replacement(&component)
                .expect("a replaced component");
            let names: Vec<String> = names.into_iter().collect();
            system.notes.push(format!(
                "warning: {component}: {} lacks {} parameter(s) the system gives it, skipped: {}",
                r.fmu.display(),
                names.len(),
                names.join(", ")
            ));
        }
        Ok(system)
    }

    /// Takes the component `name` out of the system, with its connections and its rate: a unit
    /// whose outputs no other reads, left out of a flight that needs nothing of it (its values
    /// given already; a fact's targets in it are passed over from then on).
    pub fn leave_out(&mut self, name: &str) {
        let ssd = &mut self.package.ssd;
        ssd.components.retain(|c| c.name != name);
        ssd.connections
            .retain(|k| k.start_element != name && k.end_element != name);
        ssd.rates.retain(|(c, _)| c != name);
        self.components.retain(|c| c.name != name);
        self.left_out.push(name.to_owned());
    }

    /// The replacement of `component`, if it is replaced.
    fn replacement(&self, component: &str) -> Option<&Replacement> {
        self.package
            .replaced
            .iter()
            .find(|r| r.component == component)
    }

    /// Each replaced component's unit against its connections (unless `fits` holds its check
    /// already); the notes of the checks made here kept.
    fn check_replaced(&mut self, fits: &mut BTreeMap<String, Fit>) -> Result<(), Error> {
        let all: Vec<ModelDescription> = self.components.iter().map(|c| c.md.clone()).collect();
        let mds: Vec<&ModelDescription> = all.iter().collect();
        for r in self.package.replaced.clone() {
            if !fits.contains_key(&r.component) {
                let fit = self.check(&r, &mds)?;
                let noted = |n: &String| match n.starts_with("warning: ") {
                    true => n.clone(),
                    false => format!("note: {n}"),
                };
                self.notes.extend(fit.notes.iter().map(noted));
                fits.insert(r.component.clone(), fit);
            }
            let dropped = &fits[&r.component].dropped;
            let connections = &mut self.package.ssd.connections;
            connections.retain(|k| !dropped.contains(k));
        }
        Ok(())
    }

    /// The unit replacing `r.component` against the component's connections, the other ends'
    /// units being `mds`.
    fn check(&mut self, r: &Replacement, mds: &[&ModelDescription]) -> Result<Fit, Error> {
        let c = self
            .components
            .iter()
            .find(|c| c.name == r.component)
            .expect("a replaced component is one of the system's");
        let source = self.package.originals[&r.component].clone();
        let fmu = std::io::Cursor::new(self.package.read(&source)?);
        let original = crate::unpack::model_description_of(fmu, &source)?;
        check_interface(
            &self.package.ssd,
            &r.component,
            &c.md,
            &original,
            mds,
            &r.fmu,
        )
    }

    /// Whether `target` (`component.variable`) is a parameter the unit replacing its component
    /// lacks: passed over, not refused.
    fn lacks(&self, target: &str) -> bool {
        let Some((component, variable)) = target.split_once('.') else {
            return false;
        };
        self.replacement(component).is_some()
            && self
                .component(component)
                .is_some_and(|c| c.md.variable(variable).is_none())
    }

    /// The facts' targets that a replaced unit lacks, named in `skipped`.
    fn skip_facts(&self, skipped: &mut Skipped) {
        for (_, target) in &self.mapping.entries {
            if self.lacks(target) {
                let (component, variable) = target.split_once('.').expect("checked by lacks");
                skipped
                    .entry(component.to_owned())
                    .or_default()
                    .insert(variable.to_owned());
            }
        }
    }

    /// The package's system structure.
    pub fn ssd(&self) -> &Ssd {
        &self.package.ssd
    }

    /// The components' names, in the SSD's order.
    pub fn names(&self) -> Vec<&str> {
        self.components.iter().map(|c| c.name.as_str()).collect()
    }

    /// The component named `name`.
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// Every component's values as given so far, for [`System::give_back`].
    pub(crate) fn given(&self) -> Vec<Vec<(String, Value)>> {
        self.components.iter().map(|c| c.given.clone()).collect()
    }

    /// Every component's values back to those [`System::given`] returned: what a run's own
    /// values (a reset's, a sweep run's factors) then go over.
    pub(crate) fn give_back(&mut self, given: &[Vec<(String, Value)>]) {
        for (c, values) in self.components.iter_mut().zip(given) {
            c.given.clone_from(values);
        }
    }

    /// The first component that is an instance of the unit `model_identifier`.
    pub fn unit(&self, model_identifier: &str) -> Option<&Component> {
        self.components
            .iter()
            .find(|c| c.md.model_identifier == model_identifier)
    }

    /// Layers 2 and 3: each component's set (bound or carried) and its inline values.
    fn parameter_set(&mut self, set: Option<&str>, skipped: &mut Skipped) -> Result<(), Error> {
        let carried = set.filter(|s| !s.ends_with(".ssv"));
        if let Some(set) = carried {
            self.package.check_parameter_set(set)?;
        }
        for (i, ssd) in self.package.ssd.components.clone().into_iter().enumerate() {
            let files = match carried {
                Some(set) => vec![format!("resources/{set}/{}.ssv", ssd.name)],
                None => ssd.parameter_files,
            };
            let mut given = Vec::new();
            for file in files {
                given.extend(read_ssv(&mut self.package, &file)?);
            }
            given.extend(ssd.parameters);
            for (name, value) in given {
                if self.lacks(&format!("{}.{name}", ssd.name)) {
                    skipped.entry(ssd.name.clone()).or_default().insert(name);
                } else {
                    self.components[i].give(name, value);
                }
            }
        }
        Ok(())
    }

    /// Layer 4: the bound system-level files (unless a carried set replaced them), then a
    /// `.ssv` file of one's own.
    fn system_level(&mut self, set: Option<&str>) -> Result<(), Error> {
        if set.is_none_or(|s| s.ends_with(".ssv")) {
            for binding in self.package.system_bindings.clone() {
                let file = &binding.source;
                let parameters = read_ssv(&mut self.package, file)?;
                self.add_set(&parameters)
                    .map_err(|e| e.context(file.as_str()))?;
            }
        }
        let Some(file) = set.filter(|s| s.ends_with(".ssv")) else {
            return Ok(());
        };
        let text = std::fs::read_to_string(file).map_err(|source| Error::Io {
            path: file.into(),
            source,
        })?;
        let parameters = parse_ssv(&text).map_err(|e| e.context(file))?;
        let missing: Vec<&str> = self
            .mapping
            .sources()
            .into_iter()
            .filter(|fact| !parameters.iter().any(|(n, _)| n == fact))
            .filter(|fact| !FACTS.iter().any(|f| f.name == *fact && f.default.is_some()))
            .collect();
        if !missing.is_empty() {
            return Err(Error::Parameter(format!(
                "{file} lacks {}, which the {} system needs: a set of one's own gives every fact \
                 without a default (start from a shipped set's file, ssp/MFI.ssv in the sources); \
                 to change a few values, give them with --set over the bound set",
                missing.join(", "),
                self.package.ssd.name
            )));
        }
        self.add_set(&parameters).map_err(|e| e.context(file))
    }

    /// Gives the values of a system-level file (facts or `component.variable` names); a name of
    /// the project's other systems is passed over, any other unknown one refused (an
    /// [`Error::Parameter`]: the file's, not the caller's, name).
    fn add_set(&mut self, parameters: &[(String, Value)]) -> Result<(), Error> {
        let refused = |name: &str, e: String| Error::Parameter(format!("{name}: {e}"));
        let component = |name: &str| name.split_once('.').map(|(c, _)| c.to_owned());
        for (name, value) in parameters {
            let here = self.mapping.is_fact(name)
                || self
                    .components
                    .iter()
                    .any(|c| component(name) == Some(c.name.clone()));
            let elsewhere = FACTS.iter().any(|f| f.name == name)
                || SYSTEMS
                    .iter()
                    .flat_map(|s| s.components)
                    .any(|(i, _)| component(name).as_deref() == Some(*i));
            if !here && elsewhere {
                continue;
            }
            for (c, variable, ty) in self.destinations(name).map_err(|e| refused(name, e))? {
                let value = retype(value, ty).map_err(|e| refused(name, e))?;
                self.components[c].give(variable, value);
            }
        }
        Ok(())
    }

    /// Layer 5: one `component.variable=value` or `fact=value` (`--set`, Python's
    /// `parameters`); a name the system lacks is its own kind of error (Python's KeyError).
    pub(crate) fn assign(&mut self, assignment: &str) -> Result<(), Error> {
        let bad = |e: String| format!("{assignment}: {e}");
        let (name, text) = assignment.split_once('=').ok_or_else(|| {
            Error::Parameter(bad("expected component.variable=value or fact=value".into()))
        })?;
        let destinations = self
            .destinations(name)
            .map_err(|e| Error::UnknownName(bad(e)))?;
        for (c, variable, ty) in destinations {
            self.computed(c, &variable)
                .map_err(|e| Error::Parameter(bad(e)))?;
            let value = Value::parse(ty, text).map_err(|e| Error::Parameter(bad(e)))?;
            self.components[c].give(variable, value);
        }
        Ok(())
    }

    /// Refuses `variable` of component `c` where the unit computes it (FMI 2.0: `initial`
    /// calculated, or the time), so no value given before the run can set it, naming the
    /// unit's variables that may be given whose names end as it does (`body.position.y`: its
    /// start is `body.initial.position.y`).
    fn computed(&self, c: usize, variable: &str) -> Result<(), String> {
        let md = &self.components[c].md;
        let computed = |v: &vifs_modeldescription::ScalarVariable| {
            v.causality == Causality::Independent
                || v.initial_or_default() == Some(Initial::Calculated)
        };
        match md.variable(variable) {
            Some(v) if computed(v) => {
                let component = &self.components[c].name;
                let like: Vec<String> = md
                    .variables
                    .iter()
                    .filter(|w| !computed(w) && w.name.ends_with(&format!(".{variable}")))
                    .map(|w| format!("{component}.{}", w.name))
                    .collect();
                Err(format!(
                    "{component} computes {variable} ({}), which no value can set{}",
                    match v.causality {
                        Causality::Output => "an output",
                        Causality::Independent => "its time",
                        Causality::CalculatedParameter => "a calculated parameter",
                        _ => "a variable it calculates",
                    },
                    match like.is_empty() {
                        true => String::new(),
                        false => format!("; give {}", like.join(" or ")),
                    }
                ))
            }
            _ => Ok(()),
        }
    }

    /// Gives `name` (`component.variable` or a fact, set on each of its targets) the value
    /// `value`, converted to each target's type, over what the layers gave it: the `parameters`
    /// of [`crate::flight::Flight::reset`]. A name the system lacks is
    /// [`crate::error::Kind::UnknownName`] (its message gives the nearest names).
    pub fn set(&mut self, name: &str, value: &Value) -> Result<(), Error> {
        let destinations = self
            .destinations(name)
            .map_err(|e| Error::UnknownName(format!("{name}: {e}")))?;
        for (c, variable, ty) in destinations {
            self.computed(c, &variable)
                .map_err(|e| Error::Parameter(format!("{name}: {e}")))?;
            let value = retype(value, ty).map_err(|e| Error::Parameter(format!("{name}: {e}")))?;
            self.components[c].give(variable, value);
        }
        Ok(())
    }

    /// Where the value of `name` goes: each target of a fact (through the package's mapping),
    /// else `name` itself as `component.variable`; each as (component index, variable, its FMI
    /// type).
    fn destinations(&self, name: &str) -> Result<Vec<(usize, String, VarType)>, String> {
        // a fact's target that a replaced unit lacks is passed over (named by `skip_facts`)
        let targets: Vec<&str> = self
            .mapping
            .targets(name)
            .filter(|t| !self.lacks(t) && !self.left_out.iter().any(|c| in_component(t, c)))
            .collect();
        if targets.is_empty() && self.mapping.is_fact(name) {
            return Ok(Vec::new());
        }
        let names = if targets.is_empty() {
            vec![name]
        } else {
            targets
        };
        let expected = || {
            let facts = self.mapping.sources();
            format!(
                "expected component.variable{}",
                if facts.is_empty() {
                    String::new()
                } else {
                    format!(" or a fact ({})", facts.join(", "))
                }
            )
        };
        names
            .into_iter()
            .map(|target| {
                let (component, variable) = target.split_once('.').ok_or_else(expected)?;
                let i = self
                    .components
                    .iter()
                    .position(|c| c.name == component)
                    .ok_or_else(|| {
                        let hint = format!("; {}", expected());
                        no_component_nor_fact(target, &self.names(), &self.mapping.sources(), &hint)
                    })?;
                let c = &self.components[i];
                let v =
                    c.md.variable(variable)
                        .ok_or_else(|| no_variable(component, variable, &c.md))?;
                Ok((i, variable.to_owned(), v.ty))
            })
            .collect()
    }
}

/// The parameters a replaced unit lacks, by component.
type Skipped = BTreeMap<String, std::collections::BTreeSet<String>>;

/// The parameters of the package's SSV `file`; one that is not an SSV is refused, named (an
/// [`Error::Parameter`]).
fn read_ssv(package: &mut Package, file: &str) -> Result<Vec<(String, Value)>, Error> {
    let bytes = package.read(file)?;
    let place = format!("{}: {file}", package.path.display());
    let text = String::from_utf8(bytes)
        .map_err(|_| Error::Parameter(format!("{place}: not UTF-8 text")))?;
    parse_ssv(&text).map_err(|e| e.context(place))
}
