//! One value for one fact across units: a quantity several components state (the body's mass in
//! BodyDynamics and in the controller's model of the insect, the tunnel's width in the eyes and
//! the controller) is one system-level parameter of the package, such as `insect.mass`, whose
//! component parameters are listed once, in [`crate::ssp::FACTS`].
//!
//! The masters apply different parts of SSP 1.0 (tried with OMSimulator 3.0, libcosim and fmpy
//! 0.3.32): libcosim refuses system-level parameter connectors and applies component bindings
//! only; OMSimulator applies a system-level parameter set through an `ssd:ParameterMapping`;
//! fmpy applies no binding. So `vifs package` writes each fact's value into every component's
//! SSV that needs it, and also the facts by name as a system-level SSV
//! (`resources/<set>/facts.ssv`) with the mapping (`resources/facts.ssm`). The own master reads
//! the mapping, so `--set insect.mass=...`, a parameter-set file and a sweep over a fact set
//! every target; a component's own name after it (`--set controller.tunnel.width=0.4`)
//! overrides that one target.

use std::collections::BTreeMap;

use vifs_modeldescription::{ModelDescription, VarType, walk};

use crate::error::Error;
use crate::ssp::{FACTS, Fact, SYSTEMS, SystemSpec, Value};

/// The system-level parameter set of a package's set `<set>`: `resources/<set>/facts.ssv`.
pub const FACTS_FILE: &str = "facts.ssv";
/// The mapping of the facts to the components' parameters, one for every set.
pub const MAPPING_FILE: &str = "resources/facts.ssm";

/// (fact, target) pairs: the fact's value goes to the target `component.variable`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mapping {
    pub entries: Vec<(String, String)>,
}

impl Mapping {
    /// The targets of `name`, none if it is no fact.
    pub fn targets<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.entries
            .iter()
            .filter(move |(source, _)| source == name)
            .map(|(_, target)| target.as_str())
    }

    /// The facts, each once, in order.
    pub fn sources(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for (source, _) in &self.entries {
            if !out.contains(&source.as_str()) {
                out.push(source);
            }
        }
        out
    }

    pub fn is_fact(&self, name: &str) -> bool {
        self.entries.iter().any(|(source, _)| source == name)
    }

    fn extend(&mut self, other: Mapping) {
        for entry in other.entries {
            if !self.entries.contains(&entry) {
                self.entries.push(entry);
            }
        }
    }
}

/// A `.ssm` file's entries; a transformation (which this master does not apply) is refused
/// ([`Error::Package`]).
pub fn parse_ssm(xml: &str) -> Result<Mapping, Error> {
    crate::ssp::check_root(xml, "ParameterMapping")?;
    let mut mapping = Mapping::default();
    let mut root = None;
    walk(xml, |name, parent, a| {
        root.get_or_insert_with(|| name.to_owned());
        match (parent, name) {
            ("ParameterMapping", "MappingEntry") => {
                let get = |k: &str| {
                    a.get(k)
                        .cloned()
                        .ok_or_else(|| format!("ssm:MappingEntry without {k}"))
                };
                mapping.entries.push((get("source")?, get("target")?));
            }
            ("MappingEntry", transformation) if transformation != "Annotations" => {
                return Err(format!(
                    "ssm:MappingEntry with a {transformation}: this master applies no transformation"
                ));
            }
            _ => {}
        }
        Ok(())
    })
    .map_err(Error::Package)?;
    match root.as_deref() {
        Some("ParameterMapping") => Ok(mapping),
        other => Err(Error::Package(format!(
            "not an SSP parameter mapping (root {}, not ssm:ParameterMapping)",
            other.unwrap_or("none")
        ))),
    }
}

pub fn ssm(mapping: &Mapping) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssm:ParameterMapping xmlns:ssm=\"http://ssp-standard.org/SSP1/SystemStructureParameterMapping\" version=\"1.0\">\n",
    );
    for (source, target) in &mapping.entries {
        out += &format!("  <ssm:MappingEntry source=\"{source}\" target=\"{target}\"/>\n");
    }
    out + "</ssm:ParameterMapping>\n"
}

/// A system-level parameter binding: its parameter set and its mapping, paths in the package.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemBinding {
    pub source: String,
    pub mapping: Option<String>,
}

/// The connector kinds of SSP 1.0 (`kind` of `ssd:Connector`, SystemStructureDescription.xsd).
const CONNECTOR_KINDS: &[&str] = &[
    "input",
    "output",
    "parameter",
    "calculatedParameter",
    "inout",
    "unspecified",
];

/// The system-level parameter bindings of an SSD. Refuses what the own master would otherwise
/// drop: a binding's `prefix`, a component's parameter mapping, inline system-level values or
/// mappings, system-level connectors, nested systems, and a connector kind SSP does not have
/// ([`Error::Package`]).
pub fn system_bindings(xml: &str) -> Result<Vec<SystemBinding>, Error> {
    let mut bindings = Vec::new();
    let mut system_level = false;
    walk(xml, |name, parent, a| {
        let not_applied = |what: &str| Err(format!("{what}: the own master does not apply it"));
        match (parent, name) {
            ("System", "ParameterBindings") => system_level = true,
            ("Component", "ParameterBindings") => system_level = false,
            ("ParameterBindings", "ParameterBinding") => {
                if a.get("prefix").is_some_and(|p| !p.is_empty()) {
                    return not_applied("an ssd:ParameterBinding with a prefix");
                }
                if system_level {
                    let source = a.get("source").cloned().ok_or(
                        "a system-level ssd:ParameterBinding without a source: the own master applies only a bound .ssv file",
                    )?;
                    bindings.push(SystemBinding {
                        source,
                        mapping: None,
                    });
                }
            }
            ("ParameterBinding", "ParameterMapping") => {
                let Some(binding) = bindings.last_mut().filter(|_| system_level) else {
                    return not_applied("a component's ssd:ParameterMapping");
                };
                binding.mapping = Some(a.get("source").cloned().ok_or(
                    "an inline ssd:ParameterMapping: the own master applies only a .ssm file",
                )?);
            }
            ("ParameterBinding", "ParameterValues") if system_level => {
                return not_applied("inline system-level ssd:ParameterValues");
            }
            ("System", "Connectors") => {
                return not_applied(
                    "system-level connectors (state a shared value as a fact: a system-level .ssv with an .ssm mapping)",
                );
            }
            ("Elements", "System") => return not_applied("a nested ssd:System"),
            ("Connectors", "Connector") => {
                let kind = a.get("kind").map(String::as_str).unwrap_or("");
                if !CONNECTOR_KINDS.contains(&kind) {
                    return Err(format!(
                        "connector {} has kind \"{kind}\", not one of SSP's: {}",
                        a.get("name").map(String::as_str).unwrap_or("?"),
                        CONNECTOR_KINDS.join(", ")
                    ));
                }
            }
            _ => {}
        }
        Ok(())
    })
    .map_err(Error::Package)?;
    Ok(bindings)
}

/// The mapping of every system-level binding, read through `read` (a package's entry by path,
/// or why it cannot be read).
pub fn mapping_of(
    bindings: &[SystemBinding],
    mut read: impl FnMut(&str) -> Result<String, Error>,
) -> Result<Mapping, Error> {
    let mut mapping = Mapping::default();
    for file in bindings.iter().filter_map(|b| b.mapping.as_deref()) {
        let text = read(file)?;
        mapping.extend(parse_ssm(&text).map_err(|e| e.context(file))?);
    }
    Ok(mapping)
}

/// `value` as a value of the FMI type `ty` (a fact's value in each target's type).
pub fn retype(value: &Value, ty: VarType) -> Result<Value, String> {
    let text = match value {
        Value::Real(x) => format!("{x:?}"),
        Value::Integer(x) => x.to_string(),
        Value::Boolean(x) => x.to_string(),
        Value::String(x) => x.clone(),
    };
    Value::parse(ty, &text)
}

/// The facts `spec` carries, each with its targets among the system's components: those that
/// name the system (a scenario's values), or name none and have a target in it.
pub fn facts_of(spec: &SystemSpec) -> Vec<(&'static Fact, Vec<&'static str>)> {
    FACTS
        .iter()
        .filter(|f| f.systems.is_empty() || f.systems.contains(&spec.name))
        .map(|f| {
            let targets = f
                .targets
                .iter()
                .copied()
                .filter(|t| {
                    spec.components
                        .iter()
                        .any(|(i, _)| Some(*i) == t.split_once('.').map(|(c, _)| c))
                })
                .collect::<Vec<_>>();
            (f, targets)
        })
        .filter(|(_, targets)| !targets.is_empty())
        .collect()
}

/// A system's values under one parameter set.
#[derive(Debug)]
pub struct Expanded {
    /// (fact, value) of the system's facts, in the table's order.
    pub facts: Vec<(String, Value)>,
    /// Per component, (variable, value): the facts' targets, then the component's own values.
    pub components: BTreeMap<String, Vec<(String, Value)>>,
    pub mapping: Mapping,
}

/// The values of `spec` under the parameter set `set` (fact or `component.variable` names) and
/// the system's fixed values: each fact's value (the set's, the system's or the table's
/// default) written to each of its targets. Refuses a fact no one gives (naming every one
/// missing), a name stated twice or stated both as a fact and as one of its targets, and a name
/// that is neither a fact nor a component of any system. A name the system lacks is an
/// [`Error::UnknownName`], any other refusal an [`Error::Parameter`].
pub fn expand(
    spec: &SystemSpec,
    units: &BTreeMap<&str, ModelDescription>,
    set: &[(String, Value)],
) -> Result<Expanded, Error> {
    let scope = Scope {
        spec,
        units,
        facts: facts_of(spec),
    };
    let fixed = scope.fixed()?;
    let (given, own) = scope.sort(set.iter().chain(&fixed))?;
    scope.complete(&given)?;
    let mut expanded = Expanded {
        facts: Vec::new(),
        components: spec
            .components
            .iter()
            .map(|(i, _)| ((*i).to_owned(), Vec::new()))
            .collect(),
        mapping: Mapping::default(),
    };
    for ((fact, targets), value) in scope.facts.iter().zip(given) {
        let value = match value {
            Some(v) => v,
            None => Value::parse(scope.type_of(targets[0])?, fact.default.expect("checked"))
                .map_err(Error::Parameter)?,
        };
        for target in targets {
            expanded
                .assign(&scope, target, &value)
                .map_err(|e| e.context(fact.name))?;
            expanded
                .mapping
                .entries
                .push((fact.name.to_owned(), (*target).to_owned()));
        }
        let value = retype(&value, scope.type_of(targets[0])?).map_err(Error::Parameter)?;
        expanded.facts.push((fact.name.to_owned(), value));
    }
    for (name, value) in &own {
        expanded.assign(&scope, name, value)?;
    }
    Ok(expanded)
}

/// A set's values sorted: per fact the value given (in the facts' order), then the components'
/// own values.
type Sorted = (Vec<Option<Value>>, Vec<(String, Value)>);

/// One system's components and facts, which [`expand`] sorts a set's names by.
struct Scope<'a> {
    spec: &'a SystemSpec,
    units: &'a BTreeMap<&'a str, ModelDescription>,
    facts: Vec<(&'static Fact, Vec<&'static str>)>,
}

impl Scope<'_> {
    fn unit_of(&self, component: &str) -> Option<&ModelDescription> {
        self.spec
            .components
            .iter()
            .find(|(i, _)| *i == component)
            .map(|(_, u)| &self.units[u])
    }

    /// The FMI type of `component.variable`, or why the system has no such variable.
    fn type_of(&self, name: &str) -> Result<VarType, Error> {
        let unknown = |why: String| Error::UnknownName(why);
        let (component, variable) = name
            .split_once('.')
            .ok_or_else(|| unknown(format!("{name} names no component (component.variable)")))?;
        let md = self.unit_of(component).ok_or_else(|| {
            unknown(format!(
                "{name}: the {} system has no {component}",
                self.spec.name
            ))
        })?;
        md.variable(variable).map(|v| v.ty).ok_or_else(|| {
            unknown(format!(
                "{}: {component} has no variable {variable}",
                self.spec.name
            ))
        })
    }

    /// The system's fixed values, each typed as the variable (or the fact's first target).
    fn fixed(&self) -> Result<Vec<(String, Value)>, Error> {
        self.spec
            .fixed
            .iter()
            .map(|(name, text)| {
                let target = self
                    .facts
                    .iter()
                    .find(|(f, _)| f.name == *name)
                    .map_or(*name, |(_, t)| t[0]);
                Ok((
                    (*name).to_owned(),
                    Value::parse(self.type_of(target)?, text).map_err(Error::Parameter)?,
                ))
            })
            .collect()
    }

    /// Sorts the set's values ([`Sorted`]); a name stated twice, a fact's target named in its place, or a name of no system is refused. A
    /// component of the project's other systems is passed over.
    fn sort<'v>(
        &self,
        entries: impl Iterator<Item = &'v (String, Value)>,
    ) -> Result<Sorted, Error> {
        let mut given: Vec<Option<Value>> = vec![None; self.facts.len()];
        let mut own: Vec<(String, Value)> = Vec::new();
        for (name, value) in entries {
            let twice = || {
                Error::Parameter(format!(
                    "{name} is stated twice (by the set and the {} system)",
                    self.spec.name
                ))
            };
            if let Some(k) = self.facts.iter().position(|(f, _)| f.name == name) {
                if given[k].replace(value.clone()).is_some() {
                    return Err(twice());
                }
            } else if let Some((fact, _)) =
                self.facts.iter().find(|(_, t)| t.contains(&name.as_str()))
            {
                return Err(Error::Parameter(format!(
                    "{name} is the fact {}: give {} instead (one value for every unit that states it)",
                    fact.name, fact.name
                )));
            } else if name
                .split_once('.')
                .is_some_and(|(c, _)| self.unit_of(c).is_some())
            {
                if own.iter().any(|(n, _)| n == name) {
                    return Err(twice());
                }
                own.push((name.clone(), value.clone()));
            } else if !known(name) {
                return Err(Error::UnknownName(format!(
                    "{name} is neither a fact (insect.mass, ...) nor component.variable of any system"
                )));
            }
        }
        Ok((given, own))
    }

    /// Refuses a set that leaves a fact without a value and the table without a default,
    /// naming every one.
    fn complete(&self, given: &[Option<Value>]) -> Result<(), Error> {
        let missing: Vec<&str> = self
            .facts
            .iter()
            .zip(given)
            .filter(|((f, _), v)| v.is_none() && f.default.is_none())
            .map(|((f, _), _)| f.name)
            .collect();
        if missing.is_empty() {
            return Ok(());
        }
        Err(Error::Parameter(format!(
            "the set lacks {}, which the {} system needs",
            missing.join(", "),
            self.spec.name
        )))
    }
}

/// A fact of the table, or a component of any of the project's systems.
fn known(name: &str) -> bool {
    let component = name.split_once('.').map(|(c, _)| c);
    FACTS.iter().any(|f| f.name == name)
        || SYSTEMS
            .iter()
            .any(|s| s.components.iter().any(|(i, _)| Some(*i) == component))
}

impl Expanded {
    /// Gives `component.variable` its `value`, typed as the variable.
    fn assign(&mut self, scope: &Scope, name: &str, value: &Value) -> Result<(), Error> {
        let value = retype(value, scope.type_of(name)?)
            .map_err(|e| Error::Parameter(format!("{name}: {e}")))?;
        let (component, variable) = name.split_once('.').expect("checked by type_of");
        self.components
            .get_mut(component)
            .expect("a component of the system")
            .push((variable.to_owned(), value));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fact_names_are_no_components_and_targets_name_components() {
        let components: Vec<&str> = SYSTEMS
            .iter()
            .flat_map(|s| s.components.iter().map(|(i, _)| *i))
            .collect();
        for (k, f) in FACTS.iter().enumerate() {
            // a fact reads as a component's variable only where it is that variable, the
            // first of its targets (the unit that owns the choice: `wings.model`)
            let first = f.name.split('.').next().unwrap();
            assert!(
                !components.contains(&first) || f.targets.first() == Some(&f.name),
                "{} reads as a component",
                f.name
            );
            assert!(
                FACTS[..k].iter().all(|g| g.name != f.name),
                "{} twice",
                f.name
            );
            for t in f.targets {
                let c = t.split_once('.').map(|(c, _)| c);
                assert!(components.iter().any(|i| Some(*i) == c), "{t}");
                assert!(
                    FACTS.iter().filter(|g| g.targets.contains(t)).count() == 1,
                    "{t} is the target of two facts"
                );
            }
            for s in f.systems {
                assert!(SYSTEMS.iter().any(|spec| spec.name == *s), "{s}");
            }
        }
    }

    #[test]
    fn a_mapping_reads_back_and_a_transformation_is_refused() {
        let mapping = Mapping {
            entries: vec![
                ("insect.mass".into(), "body.mass".into()),
                ("insect.mass".into(), "controller.model.mass".into()),
            ],
        };
        assert_eq!(parse_ssm(&ssm(&mapping)).unwrap(), mapping);
        assert_eq!(
            mapping.targets("insect.mass").collect::<Vec<_>>(),
            ["body.mass", "controller.model.mass"]
        );
        assert_eq!(mapping.sources(), ["insect.mass"]);
        let scaled = ssm(&mapping).replace(
            "target=\"body.mass\"/>",
            "target=\"body.mass\"><ssc:LinearTransformation factor=\"2\"/></ssm:MappingEntry>",
        );
        for (xml, why) in [
            (scaled.as_str(), "LinearTransformation"),
            ("<ssv:ParameterSet/>", "root"),
        ] {
            let e = parse_ssm(xml).unwrap_err();
            assert_eq!(e.kind(), crate::error::Kind::Package, "{e}");
            assert!(e.to_string().contains(why), "{why}: {e}");
        }
    }

    #[test]
    fn constructs_the_master_would_drop_are_refused() {
        let ssd = |system: &str, component: &str| {
            format!(
                "<ssd:SystemStructureDescription><ssd:System name=\"s\">{system}<ssd:Elements><ssd:Component name=\"c\" source=\"c.fmu\">{component}</ssd:Component></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"
            )
        };
        let bound = "<ssd:ParameterBindings><ssd:ParameterBinding source=\"f.ssv\"><ssd:ParameterMapping source=\"f.ssm\"/></ssd:ParameterBinding></ssd:ParameterBindings>";
        assert_eq!(
            system_bindings(&ssd(bound, "")).unwrap(),
            [SystemBinding {
                source: "f.ssv".into(),
                mapping: Some("f.ssm".into())
            }]
        );
        for (system, component, why) in [
            (bound.replace("source=\"f.ssv\"", "source=\"f.ssv\" prefix=\"c.\""), String::new(), "prefix"),
            (String::new(), bound.to_owned(), "component's ssd:ParameterMapping"),
            (bound.replace(" source=\"f.ssm\"", ""), String::new(), "inline ssd:ParameterMapping"),
            (
                "<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues/></ssd:ParameterBinding></ssd:ParameterBindings>".into(),
                String::new(),
                "without a source",
            ),
            ("<ssd:Connectors><ssd:Connector name=\"m\" kind=\"parameter\"/></ssd:Connectors>".into(), String::new(), "system-level connectors"),
            (String::new(), "<ssd:Connectors><ssd:Connector name=\"x\" kind=\"outptu\"/></ssd:Connectors>".into(), "kind \"outptu\""),
        ] {
            let e = system_bindings(&ssd(&system, &component)).unwrap_err();
            assert_eq!(e.kind(), crate::error::Kind::Package, "{e}");
            assert!(e.to_string().contains(why), "{why}: {e}");
        }
    }
}
