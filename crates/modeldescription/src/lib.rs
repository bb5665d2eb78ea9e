//! An FMI 2.0 modelDescription.xml as plain data, read with quick-xml, and the project's checks
//! on it. `build.rs` uses it to generate each unit's Rust interface and to refuse an XML that
//! breaks the rules below; the `vifs` command uses it to document and inspect units.

use std::collections::{BTreeMap, HashMap, HashSet};

use quick_xml::events::{BytesStart, Event};

mod kinds;
pub use kinds::{Causality, Initial, VarType, Variability};

#[derive(Clone, Debug, Default)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: String,
    pub version: String,
    pub model_identifier: String,
    /// Attributes of `<CoSimulation>`.
    pub co_simulation: HashMap<String, String>,
    /// Attributes of `<ModelExchange>`, if the unit offers that interface too.
    pub model_exchange: Option<HashMap<String, String>>,
    /// `<ModelExchange>` came after `<CoSimulation>`, against the schema's order.
    model_exchange_late: bool,
    /// Unit names with their display units (name, factor).
    pub units: Vec<(String, Vec<(String, f64)>)>,
    /// Each unit's exponents of the SI base units (and rad) from its `<BaseUnit>`, by unit name.
    pub base_units: BTreeMap<String, Vec<(String, f64)>>,
    /// Each unit's `factor` and `offset` from its `<BaseUnit>`, by unit name: a value v in the
    /// unit is `factor * v + offset` in the SI base units (FMI 2.0, section 2.2.2).
    pub unit_scales: BTreeMap<String, (f64, f64)>,
    pub log_categories: Vec<(String, String)>,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<ScalarVariable>,
    pub outputs: Vec<Unknown>,
    /// `ModelStructure/Derivatives`: the state derivatives, in the order of the state vector.
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
    /// The project's annotation `<VendorAnnotations><Tool name="org.vifs-fmi">
    /// <InputsReadOnlyWhile parameter="p" inputs="a b ..."/>`: inputs the unit reads only while
    /// its Boolean parameter `p` is true, as (parameter, inputs). The project's master leaves them
    /// unset while it is false (FMI 2.0 has no way to say an input is unused; other masters set
    /// them, to no effect).
    pub read_only_while: Vec<(String, Vec<String>)>,
    /// Attributes on the root element, for the checks.
    root_attributes: Vec<String>,
    /// Elements found where the `fmi` crate's strict parser refuses them.
    misplaced: Vec<String>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
    pub tolerance: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    /// As written; see [`ScalarVariable::initial_or_default`].
    pub initial: Option<Initial>,
    /// The type element.
    pub ty: VarType,
    pub start: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
    pub nominal: Option<f64>,
    /// `derivative`: 1-based index of the state this variable is the derivative of.
    pub derivative: Option<usize>,
    attributes: Vec<String>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Unknown {
    /// 1-based index into the variables.
    pub index: usize,
    pub dependencies: Option<Vec<usize>>,
}

impl ScalarVariable {
    /// `initial` with the FMI 2.0 defaults of table 2.2.7; None where it has none (an input,
    /// the independent variable).
    pub fn initial_or_default(&self) -> Option<Initial> {
        use Causality::*;
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (Parameter, _) => Some(Initial::Exact),
            (CalculatedParameter | Output | Local, variability)
                if variability != Variability::Constant =>
            {
                Some(Initial::Calculated)
            }
            (_, Variability::Constant) => Some(Initial::Exact),
            _ => None,
        }
    }

    /// A Real of continuous variability: what a continuous state and its derivative are.
    pub fn is_continuous_real(&self) -> bool {
        self.ty == VarType::Real && self.variability == Variability::Continuous
    }

    /// Whether the initial is `exact` or `approx` (with its default).
    pub fn has_start(&self) -> bool {
        self.initial_or_default().is_some_and(Initial::has_start)
    }

    /// Whether the initial is `approx` or `calculated` (with its default).
    pub fn is_computed(&self) -> bool {
        self.initial_or_default().is_some_and(Initial::is_computed)
    }
}

type Attributes = BTreeMap<String, String>;

fn attributes(e: &BytesStart) -> Result<Attributes, String> {
    e.attributes()
        .map(|a| {
            let a = a.map_err(|err| err.to_string())?;
            let key = String::from_utf8_lossy(a.key.as_ref().as_bytes()).into_owned();
            let value = a
                .normalized_value(quick_xml::XmlVersion::Explicit1_0)
                .map_err(|err| err.to_string())?
                .into_owned();
            Ok((key, value))
        })
        .collect()
}

/// The `*.xml` files of `dir` (the units' modelDescriptions), sorted by name: what the build
/// scripts generate from.
pub fn xml_files(dir: &std::path::Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut files = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<std::io::Result<Vec<_>>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "xml"));
    files.sort();
    Ok(files)
}

/// The Rust constant of a variable's name: `der(position.x)` is `DER_POSITION_X`. The name the
/// generated tables (build.rs) and the physics' defaults give a variable's slot or start value.
pub fn constant_name(variable: &str) -> String {
    variable
        .replace(['.', '[', ']', '('], "_")
        .replace(')', "")
        .to_uppercase()
}

/// The Rust module of a unit: `BodyDynamics` is `body_dynamics`.
pub fn module_name(unit: &str) -> String {
    let mut out = String::new();
    for (i, ch) in unit.chars().enumerate() {
        if ch.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(ch.to_ascii_lowercase());
    }
    out
}

/// An `xs:boolean` attribute: `true` or `1` (`false`, `0` or none: false).
fn xs_boolean(value: Option<&String>) -> bool {
    matches!(value.map(String::as_str), Some("true" | "1"))
}

/// Walks the elements of `xml`, giving each its local name (namespace prefix dropped), its
/// parent's local name and its attributes. Shared by this crate and the SSD/SSV readers.
pub fn walk(
    xml: &str,
    mut visit: impl FnMut(&str, &str, &Attributes) -> Result<(), String>,
) -> Result<(), String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut path: Vec<String> = Vec::new();
    loop {
        let (e, empty) = match reader
            .read_event()
            .map_err(|e| format!("XML error at byte {}: {e}", reader.buffer_position()))?
        {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                path.pop();
                continue;
            }
            Event::Eof => return Ok(()),
            _ => continue,
        };
        let name = String::from_utf8_lossy(e.local_name().as_ref().as_bytes()).into_owned();
        visit(
            &name,
            path.last().map(String::as_str).unwrap_or(""),
            &attributes(&e)?,
        )?;
        if !empty {
            path.push(name);
        }
    }
}

/// The GUID this modelDescription's content gives (FMI 2.0 section 2.2.1: the guid is "a
/// fingerprint of the relevant information stored in the XML file", checking that XML and
/// binary belong together): the SHA-256 of its elements, their attributes (sorted, values
/// normalised as XML reads them) and their text, with the root's `guid` left out, as an RFC 9562
/// version 8 UUID (the first 128 bits, the version and variant bits set) in braces. Comments,
/// the declaration, layout between elements and line endings are not content: reformatting
/// keeps the GUID, any change of a name, description, range, start value or structure changes
/// it. Each item goes into the hash tagged and length-prefixed, so no two documents share a
/// stream.
pub fn derived_guid(xml: &str) -> Result<String, String> {
    use sha2::{Digest, Sha256};
    let mut hash = Sha256::new();
    let mut put = |tag: u8, text: &str| {
        let bytes = text.as_bytes();
        hash.update([tag]);
        hash.update((bytes.len() as u64).to_le_bytes());
        hash.update(bytes);
    };
    let xml = xml.replace("\r\n", "\n");
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut depth = 0usize;
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("XML error at byte {}: {e}", reader.buffer_position()))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                put(b'<', e.name().as_ref());
                for (key, value) in attributes(e)? {
                    if !(depth == 0 && key == "guid") {
                        put(b'k', &key);
                        put(b'v', &value);
                    }
                }
                if matches!(event, Event::Empty(_)) {
                    put(b'>', "");
                } else {
                    depth += 1;
                }
            }
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                put(b'>', "");
            }
            Event::Text(t) => {
                let text = t.as_ref().trim();
                if !text.is_empty() {
                    put(b't', text);
                }
            }
            Event::CData(t) => put(b'c', t.as_ref()),
            Event::GeneralRef(r) => put(b'&', r.as_ref()),
            Event::Eof => break,
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
        }
    }
    let digest = hash.finalize();
    let mut b: [u8; 16] = digest[..16].try_into().expect("SHA-256 has 32 bytes");
    b[6] = (b[6] & 0x0f) | 0x80; // version 8: custom, here name-based on SHA-256
    b[8] = (b[8] & 0x3f) | 0x80; // the RFC 4122/9562 variant
    let hex = |bytes: &[u8]| bytes.iter().map(|x| format!("{x:02x}")).collect::<String>();
    Ok(format!(
        "{{{}-{}-{}-{}-{}}}",
        hex(&b[..4]),
        hex(&b[4..6]),
        hex(&b[6..8]),
        hex(&b[8..10]),
        hex(&b[10..])
    ))
}

fn get<'a>(attrs: &'a Attributes, key: &str) -> Option<&'a str> {
    attrs.get(key).map(String::as_str)
}

fn number(attrs: &Attributes, key: &str) -> Result<Option<f64>, String> {
    get(attrs, key)
        .map(|v| {
            v.parse::<f64>()
                .map_err(|_| format!("attribute {key}=\"{v}\" is not a number"))
        })
        .transpose()
}

/// The `name` of the project's own `<Tool>` in `<VendorAnnotations>`.
pub const VIFS_TOOL: &str = "org.vifs-fmi";

/// Reads a modelDescription. A malformed XML, a number that is not one, or an enumerated
/// attribute (causality, variability, initial, the type element) of a value FMI 2.0 does not
/// know is an error naming the variable; the rules of a valid interface are
/// [`ModelDescription::problems`].
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let mut reader = Reader::default();
    walk(xml, |name, parent, attrs| {
        reader.element(name, parent, attrs)
    })?;
    reader.finish()
}

/// The state of [`parse`] between elements.
#[derive(Default)]
struct Reader {
    md: ModelDescription,
    /// In the project's own `<Tool>` of the unit's `<VendorAnnotations>` (not a variable's).
    in_own_tool: bool,
    /// The last variable has its type element.
    typed: bool,
}

impl Reader {
    fn element(&mut self, name: &str, parent: &str, attrs: &Attributes) -> Result<(), String> {
        let md = &mut self.md;
        match (parent, name) {
            ("", "fmiModelDescription") => {
                let text = |key| get(attrs, key).unwrap_or_default().to_owned();
                md.fmi_version = text("fmiVersion");
                md.model_name = text("modelName");
                md.guid = text("guid");
                md.description = text("description");
                md.version = text("version");
                md.root_attributes = attrs.keys().cloned().collect();
            }
            ("fmiModelDescription", "CoSimulation") => {
                md.model_identifier = get(attrs, "modelIdentifier").unwrap_or_default().to_owned();
                md.co_simulation = attrs.clone().into_iter().collect();
            }
            ("fmiModelDescription", "ModelExchange") => {
                md.model_exchange_late = !md.model_identifier.is_empty();
                md.model_exchange = Some(attrs.clone().into_iter().collect());
            }
            ("UnitDefinitions" | "Unit", _) => md.unit_element(name, attrs)?,
            ("LogCategories", "Category") => md.log_categories.push((
                get(attrs, "name").unwrap_or_default().to_owned(),
                get(attrs, "description").unwrap_or_default().to_owned(),
            )),
            ("fmiModelDescription", "DefaultExperiment") => {
                md.default_experiment = Some(DefaultExperiment {
                    start_time: number(attrs, "startTime")?,
                    stop_time: number(attrs, "stopTime")?,
                    step_size: number(attrs, "stepSize")?,
                    tolerance: number(attrs, "tolerance")?,
                })
            }
            ("VendorAnnotations" | "Annotations", "Tool") => {
                self.in_own_tool =
                    parent == "VendorAnnotations" && get(attrs, "name") == Some(VIFS_TOOL);
            }
            ("Tool", "InputsReadOnlyWhile") if self.in_own_tool => {
                md.read_only_while.push((
                    get(attrs, "parameter").unwrap_or_default().to_owned(),
                    get(attrs, "inputs")
                        .unwrap_or_default()
                        .split_whitespace()
                        .map(str::to_owned)
                        .collect(),
                ));
            }
            ("ModelVariables", "ScalarVariable") => {
                self.check_typed()?;
                self.md.variables.push(ScalarVariable::read(attrs)?);
                self.typed = false;
            }
            ("ScalarVariable", _) => self.type_element(name, attrs)?,
            ("Outputs" | "Derivatives" | "InitialUnknowns", "Unknown") => {
                let unknown = Unknown::read(attrs)?;
                match parent {
                    "Outputs" => md.outputs.push(unknown),
                    "Derivatives" => md.derivatives.push(unknown),
                    _ => md.initial_unknowns.push(unknown),
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The element inside a `ScalarVariable`: its type, or one the strict importer refuses.
    fn type_element(&mut self, name: &str, attrs: &Attributes) -> Result<(), String> {
        let Ok(ty) = name.parse::<VarType>() else {
            self.md
                .misplaced
                .push(format!("<{name}> inside ScalarVariable"));
            return Ok(());
        };
        let v = self
            .md
            .variables
            .last_mut()
            .ok_or("type element outside a ScalarVariable")?;
        v.ty = ty;
        v.start = get(attrs, "start").map(str::to_owned);
        v.min = number(attrs, "min")?;
        v.max = number(attrs, "max")?;
        v.unit = get(attrs, "unit").map(str::to_owned);
        v.nominal = number(attrs, "nominal")?;
        v.derivative = get(attrs, "derivative")
            .map(|d| {
                d.parse()
                    .map_err(|_| format!("derivative {d} is not an integer"))
            })
            .transpose()?;
        self.typed = true;
        Ok(())
    }

    /// The last variable read has its type element.
    fn check_typed(&self) -> Result<(), String> {
        match self.md.variables.last() {
            Some(v) if !self.typed => Err(format!(
                "variable {} ({}) has no type element (Real, Integer, Boolean or String)",
                self.md.variables.len(),
                v.name
            )),
            _ => Ok(()),
        }
    }

    fn finish(self) -> Result<ModelDescription, String> {
        self.check_typed()?;
        Ok(self.md)
    }
}

impl ModelDescription {
    /// An element of `<UnitDefinitions>`.
    fn unit_element(&mut self, name: &str, attrs: &Attributes) -> Result<(), String> {
        match name {
            "Unit" => self.units.push((
                get(attrs, "name").unwrap_or_default().to_owned(),
                Vec::new(),
            )),
            "BaseUnit" => {
                let unit = self
                    .units
                    .last()
                    .ok_or("BaseUnit outside a Unit")?
                    .0
                    .clone();
                let mut exponents = Vec::new();
                for (name, _) in attrs
                    .iter()
                    .filter(|(n, _)| !["factor", "offset"].contains(&n.as_str()))
                {
                    exponents.push((name.clone(), number(attrs, name)?.unwrap_or(0.0)));
                }
                let scale = (
                    number(attrs, "factor")?.unwrap_or(1.0),
                    number(attrs, "offset")?.unwrap_or(0.0),
                );
                self.unit_scales.insert(unit.clone(), scale);
                self.base_units.insert(unit, exponents);
            }
            "DisplayUnit" => {
                let display = (
                    get(attrs, "name").unwrap_or_default().to_owned(),
                    number(attrs, "factor")?.unwrap_or(1.0),
                );
                self.units
                    .last_mut()
                    .ok_or("DisplayUnit outside a Unit")?
                    .1
                    .push(display);
            }
            _ => {}
        }
        Ok(())
    }
}

impl ScalarVariable {
    /// A variable from its `ScalarVariable` element's attributes (its type element follows).
    fn read(attrs: &Attributes) -> Result<ScalarVariable, String> {
        let name = get(attrs, "name").unwrap_or_default().to_owned();
        let at = |e: String| format!("variable {name}: {e}");
        let vr = get(attrs, "valueReference").ok_or_else(|| at("no valueReference".into()))?;
        Ok(ScalarVariable {
            value_reference: vr
                .parse()
                .map_err(|_| at(format!("valueReference {vr} is not an integer")))?,
            description: get(attrs, "description").unwrap_or_default().to_owned(),
            causality: get(attrs, "causality")
                .map_or(Ok(Causality::Local), str::parse)
                .map_err(at)?,
            variability: get(attrs, "variability")
                .map_or(Ok(Variability::Continuous), str::parse)
                .map_err(at)?,
            initial: get(attrs, "initial")
                .map(str::parse)
                .transpose()
                .map_err(at)?,
            ty: VarType::Real,
            start: None,
            min: None,
            max: None,
            unit: None,
            nominal: None,
            derivative: None,
            attributes: attrs.keys().cloned().collect(),
            name,
        })
    }
}

impl Unknown {
    /// An `<Unknown>` of the ModelStructure.
    fn read(attrs: &Attributes) -> Result<Unknown, String> {
        let index = get(attrs, "index").ok_or("Unknown without index")?;
        Ok(Unknown {
            index: index
                .parse()
                .map_err(|_| format!("Unknown index {index} is not an integer"))?,
            dependencies: get(attrs, "dependencies")
                .map(|d| {
                    d.split_whitespace()
                        .map(|i| {
                            i.parse()
                                .map_err(|_| format!("dependency {i} is not an integer"))
                        })
                        .collect::<Result<Vec<usize>, String>>()
                })
                .transpose()?,
        })
    }
}

impl ModelDescription {
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The continuous states as 1-based `(state, derivative)` variable indices, in the order of
    /// `ModelStructure/Derivatives` (the order of the state vector in Model Exchange).
    pub fn continuous_states(&self) -> Vec<(usize, usize)> {
        self.derivatives
            .iter()
            .filter_map(|u| {
                let state = self.variables.get(u.index.wrapping_sub(1))?.derivative?;
                Some((state, u.index))
            })
            .collect()
    }

    /// A capability flag of `<CoSimulation>` (`false` where not written).
    fn flag(&self, attribute: &str) -> bool {
        xs_boolean(self.co_simulation.get(attribute))
    }

    /// `canInterpolateInputs`: the unit takes `fmi2SetRealInputDerivatives`.
    pub fn can_interpolate_inputs(&self) -> bool {
        self.flag("canInterpolateInputs")
    }

    /// `providesDirectionalDerivative` (of `<CoSimulation>`, which
    /// [`ModelDescription::problems`] requires `<ModelExchange>` to repeat).
    pub fn provides_directional_derivative(&self) -> bool {
        self.flag("providesDirectionalDerivative")
    }

    /// Everything that keeps this XML from being a valid, complete interface of a VIFS unit:
    /// FMI 2.0 rules (causality/variability/initial, start values, ranges, ModelStructure), what
    /// the `fmi` crate's strict parser refuses (docs/hosts.md), and the project's conventions
    /// (description and unit on every variable, value references 0..n in order).
    pub fn problems(&self) -> Vec<String> {
        let mut p = Vec::new();
        if self.fmi_version != "2.0" {
            p.push(format!("fmiVersion is \"{}\", not 2.0", self.fmi_version));
        }
        if self.guid.is_empty() {
            p.push("no guid".into());
        }
        if self.model_identifier.is_empty() {
            p.push("no CoSimulation modelIdentifier".into());
        }
        self.model_exchange_problems(&mut p);
        for a in &self.root_attributes {
            if a.starts_with("xmlns") {
                p.push(format!("root attribute {a} (the fmi crate refuses it)"));
            }
        }
        p.extend(self.misplaced.iter().cloned());
        for required in [
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logAll",
        ] {
            if !self.log_categories.iter().any(|(c, _)| c == required) {
                p.push(format!("log category {required} is missing"));
            }
        }
        if self.default_experiment.is_none() {
            p.push("no DefaultExperiment".into());
        }
        let units: HashSet<&str> = self.units.iter().map(|(u, _)| u.as_str()).collect();
        let mut names = HashSet::new();
        for (i, v) in self.variables.iter().enumerate() {
            let at = format!("variable {} ({})", i + 1, v.name);
            if v.value_reference as usize != i {
                p.push(format!(
                    "{at}: valueReference {} should be {i}",
                    v.value_reference
                ));
            }
            if !names.insert(v.name.as_str()) {
                p.push(format!("{at}: duplicate name"));
            }
            if v.description.trim().is_empty() {
                p.push(format!("{at}: no description"));
            }
            if v.attributes
                .iter()
                .any(|a| a == "canHandleMultipleSetPerTimeInstant")
            {
                p.push(format!(
                    "{at}: canHandleMultipleSetPerTimeInstant (the fmi crate refuses it)"
                ));
            }
            if v.ty == VarType::Real {
                match &v.unit {
                    Some(u) if units.contains(u.as_str()) => {}
                    Some(u) => p.push(format!("{at}: unit {u} is not in UnitDefinitions")),
                    None => p.push(format!("{at}: no unit")),
                }
            }
            p.extend(
                self.causality_problems(v)
                    .into_iter()
                    .map(|e| format!("{at}: {e}")),
            );
        }
        self.structure_problems(&mut p);
        self.read_only_while_problems(&mut p);
        p
    }

    /// Each [`ModelDescription::read_only_while`] names a fixed Boolean parameter and inputs.
    fn read_only_while_problems(&self, p: &mut Vec<String>) {
        for (parameter, inputs) in &self.read_only_while {
            let at = format!("InputsReadOnlyWhile parameter=\"{parameter}\"");
            // fixed: the master reads it once, as the run starts, to leave the inputs unset
            if self.fixed_switch(parameter).is_none() {
                p.push(format!("{at}: not a fixed Boolean parameter"));
            }
            if inputs.is_empty() {
                p.push(format!("{at}: no inputs"));
            }
            for input in inputs {
                if self
                    .variable(input)
                    .is_none_or(|v| v.causality != Causality::Input)
                {
                    p.push(format!("{at}: {input} is not an input"));
                }
            }
        }
    }

    /// The variable `name` if it is a fixed Boolean parameter, as an [`InputsReadOnlyWhile`
    /// annotation](ModelDescription::read_only_while) must name.
    fn fixed_switch(&self, name: &str) -> Option<&ScalarVariable> {
        self.variable(name).filter(|v| {
            v.causality == Causality::Parameter
                && v.variability == Variability::Fixed
                && v.ty == VarType::Boolean
        })
    }

    /// The inputs the unit does not read with its Boolean parameters as `value` gives them (the
    /// value set, else None for the start value): those of every
    /// [`ModelDescription::read_only_while`] whose parameter is false. An annotation whose
    /// parameter is not a fixed Boolean parameter (an FMU from elsewhere, which build.rs has not
    /// checked) is ignored: its inputs are read.
    pub fn unread_inputs(&self, value: impl Fn(&str) -> Option<bool>) -> Vec<&ScalarVariable> {
        self.read_only_while
            .iter()
            .filter(|(parameter, _)| {
                let Some(p) = self.fixed_switch(parameter) else {
                    return false;
                };
                let start = || {
                    p.start
                        .as_deref()
                        .is_some_and(|s| matches!(s, "true" | "1"))
                };
                !value(parameter).unwrap_or_else(start)
            })
            .flat_map(|(_, inputs)| inputs.iter().filter_map(|i| self.variable(i)))
            .collect()
    }

    fn causality_problems(&self, v: &ScalarVariable) -> Vec<String> {
        let mut p = Vec::new();
        use Variability::*;
        let allowed_variability: &[Variability] = match v.causality {
            Causality::Parameter | Causality::CalculatedParameter => &[Fixed, Tunable],
            Causality::Input => &[Discrete, Continuous],
            Causality::Output | Causality::Local => &[Constant, Discrete, Continuous],
            Causality::Independent => &[Continuous],
        };
        if !allowed_variability.contains(&v.variability) {
            p.push(format!(
                "variability {} with causality {}",
                v.variability, v.causality
            ));
        }
        if v.ty != VarType::Real && v.variability == Continuous {
            p.push(format!("a {} cannot be continuous", v.ty));
        }
        let initial = v.initial_or_default();
        let initial_text = initial.map_or("", Initial::as_str);
        let needs_start = v.causality == Causality::Input || v.has_start();
        match (&v.start, needs_start) {
            (None, true) => p.push("no start value".into()),
            (Some(_), false) => p.push(format!("a start value with initial={initial_text}")),
            _ => {}
        }
        if v.causality == Causality::Input && v.initial.is_some() {
            p.push("an input may not have initial".into());
        }
        if v.causality == Causality::Parameter && initial != Some(Initial::Exact) {
            p.push(format!(
                "a parameter must have initial=exact, not {initial_text}"
            ));
        }
        if let (Some(start), Some(min)) = (
            v.start.as_deref().and_then(|s| s.parse::<f64>().ok()),
            v.min,
        ) && start < min
        {
            p.push(format!("start {start} below min {min}"));
        }
        if let (Some(start), Some(max)) = (
            v.start.as_deref().and_then(|s| s.parse::<f64>().ok()),
            v.max,
        ) && start > max
        {
            p.push(format!("start {start} above max {max}"));
        }
        p
    }

    /// A unit that is also Model Exchange is the same library (one modelIdentifier) with the
    /// same capabilities; its states are what `ModelStructure/Derivatives` names.
    fn model_exchange_problems(&self, p: &mut Vec<String>) {
        match &self.model_exchange {
            None if !self.derivatives.is_empty() => {
                p.push("ModelStructure/Derivatives without <ModelExchange>".into())
            }
            None => {}
            Some(me) => {
                if self.model_exchange_late {
                    p.push(
                        "<ModelExchange> after <CoSimulation>: the schema puts it first, and FMI Library skips it otherwise"
                            .into(),
                    );
                }
                if me.get("modelIdentifier") != Some(&self.model_identifier) {
                    p.push(format!(
                        "ModelExchange modelIdentifier {:?} differs from CoSimulation's {}",
                        me.get("modelIdentifier"),
                        self.model_identifier
                    ));
                }
                let flag = |a: &str| xs_boolean(me.get(a));
                if flag("providesDirectionalDerivative")
                    != self.flag("providesDirectionalDerivative")
                {
                    p.push("providesDirectionalDerivative differs between CoSimulation and ModelExchange".into());
                }
            }
        }
        for u in &self.derivatives {
            let at = format!("derivative {}", u.index);
            let Some(v) = self.variables.get(u.index.wrapping_sub(1)) else {
                p.push(format!("{at}: no such variable"));
                continue;
            };
            let state = v
                .derivative
                .and_then(|s| self.variables.get(s.wrapping_sub(1)));
            match state {
                None => p.push(format!(
                    "{at} ({}): no derivative attribute naming a variable",
                    v.name
                )),
                Some(s) if !s.is_continuous_real() => p.push(format!(
                    "{at} ({}): state {} is not a continuous Real",
                    v.name, s.name
                )),
                Some(_) if !v.is_continuous_real() => {
                    p.push(format!("{at} ({}): not a continuous Real", v.name))
                }
                Some(_) => {}
            }
        }
    }

    /// Whether variable `index` (1-based) is a known of the ModelStructure: an input, or in Model
    /// Exchange a continuous state.
    fn is_known(&self, index: usize, states: &HashSet<usize>) -> bool {
        states.contains(&index)
            || self
                .variables
                .get(index.wrapping_sub(1))
                .is_some_and(|v| v.causality == Causality::Input)
    }

    fn structure_problems(&self, p: &mut Vec<String>) {
        let outputs: Vec<usize> = (1..=self.variables.len())
            .filter(|&i| self.variables[i - 1].causality == Causality::Output)
            .collect();
        let listed: Vec<usize> = self.outputs.iter().map(|u| u.index).collect();
        if listed != outputs {
            p.push(format!(
                "ModelStructure/Outputs lists {listed:?}, the outputs are {outputs:?}"
            ));
        }
        let states: HashSet<usize> = self.continuous_states().iter().map(|s| s.0).collect();
        let state_or_derivative: HashSet<usize> = self
            .continuous_states()
            .iter()
            .flat_map(|&(s, d)| [s, d])
            .collect();
        // FMI 2.0.4 section 2.2.8: outputs, calculated parameters, and states and derivatives,
        // each when its initial is approx or calculated
        let initial_unknowns: Vec<usize> = (1..=self.variables.len())
            .filter(|&i| {
                let v = &self.variables[i - 1];
                let computed = v.is_computed();
                (v.causality == Causality::Output && computed)
                    || v.causality == Causality::CalculatedParameter
                    || (state_or_derivative.contains(&i) && computed)
            })
            .collect();
        let listed: Vec<usize> = self.initial_unknowns.iter().map(|u| u.index).collect();
        if listed != initial_unknowns {
            p.push(format!(
                "ModelStructure/InitialUnknowns lists {listed:?}, expected {initial_unknowns:?}"
            ));
        }
        for (what, unknowns) in [("output", &self.outputs), ("derivative", &self.derivatives)] {
            for u in unknowns {
                for &d in u.dependencies.iter().flatten() {
                    if !self.is_known(d, &states) {
                        p.push(format!(
                            "{what} {} depends on {d}, which is neither an input nor a state",
                            u.index
                        ));
                    }
                }
            }
        }
        for u in &self.initial_unknowns {
            if u.dependencies.is_none() {
                p.push(format!(
                    "initial unknown {} has no dependencies attribute",
                    u.index
                ));
            }
            for &d in u.dependencies.iter().flatten() {
                let ok = self.variables.get(d.wrapping_sub(1)).is_some_and(|v| {
                    v.causality == Causality::Input
                        || v.initial_or_default() == Some(Initial::Exact)
                });
                if !ok {
                    p.push(format!(
                        "initial unknown {} depends on {d}, neither an input nor exact",
                        u.index
                    ));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{derived_guid, parse};

    const GOOD: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit></UnitDefinitions>
  <LogCategories><Category name="logEvents"/><Category name="logStatusWarning"/><Category name="logStatusDiscard"/>
    <Category name="logStatusError"/><Category name="logStatusFatal"/><Category name="logAll"/></LogCategories>
  <DefaultExperiment stopTime="1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" description="in" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" description="out" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="p" valueReference="2" description="par" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="2" min="0" max="3"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1 3"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn a_capability_flag_is_an_xs_boolean() {
        let flagged = |value: &str| {
            let co_simulation =
                format!(r#"<CoSimulation modelIdentifier="M" canInterpolateInputs="{value}"/>"#);
            let xml = GOOD.replace(r#"<CoSimulation modelIdentifier="M"/>"#, &co_simulation);
            parse(&xml).unwrap().can_interpolate_inputs()
        };
        assert!(flagged("true") && flagged("1"));
        assert!(!flagged("false") && !flagged("0"));
        assert!(!parse(GOOD).unwrap().can_interpolate_inputs());
    }

    #[test]
    fn inputs_read_only_while_a_parameter_is_true_are_unread_while_it_is_false() {
        let with = |annotation: &str| {
            let xml = GOOD
                .replace(
                    "<ModelVariables>",
                    &format!(
                        "<VendorAnnotations>{annotation}</VendorAnnotations><ModelVariables>"
                    ),
                )
                .replace(
                    "</ModelVariables>",
                    r#"<ScalarVariable name="b" valueReference="3" description="switch" causality="parameter" variability="fixed" initial="exact"><Boolean start="false"/></ScalarVariable>
<ScalarVariable name="t" valueReference="4" description="tunable switch" causality="parameter" variability="tunable" initial="exact"><Boolean start="false"/></ScalarVariable></ModelVariables>"#,
                );
            parse(&xml).unwrap()
        };
        let tool = |element: &str| format!(r#"<Tool name="org.vifs-fmi">{element}</Tool>"#);
        let md = with(&tool(r#"<InputsReadOnlyWhile parameter="b" inputs="u"/>"#));
        assert!(md.problems().is_empty(), "{:?}", md.problems());
        let unread = |value: Option<bool>| -> Vec<String> {
            let inputs = md.unread_inputs(|p| value.filter(|_| p == "b"));
            inputs.iter().map(|v| v.name.clone()).collect()
        };
        // the start value (false) leaves u unread, so does false set; true reads it
        assert_eq!(unread(None), ["u"]);
        assert_eq!(unread(Some(false)), ["u"]);
        assert!(unread(Some(true)).is_empty());
        // another tool's annotation is not the project's
        let other =
            with(r#"<Tool name="other"><InputsReadOnlyWhile parameter="b" inputs="u"/></Tool>"#);
        assert!(other.read_only_while.is_empty());
        // nor is one in a variable's annotations, though the unit's own come first
        let own = tool(r#"<InputsReadOnlyWhile parameter="b" inputs="u"/>"#);
        let xml = GOOD
            .replace(
                "<ModelVariables>",
                &format!("<VendorAnnotations>{own}</VendorAnnotations><ModelVariables>"),
            )
            .replace(
                r#"<Real unit="m"/>"#,
                &format!(r#"<Real unit="m"/><Annotations>{own}</Annotations>"#),
            );
        assert_eq!(parse(&xml).unwrap().read_only_while.len(), 1);
        // one that names a tunable parameter (an FMU build.rs has not checked) reads its inputs
        let tunable = with(&tool(r#"<InputsReadOnlyWhile parameter="t" inputs="u"/>"#));
        assert!(tunable.unread_inputs(|_| Some(false)).is_empty());
        // it must name a fixed Boolean parameter and inputs
        for (element, problem) in [
            (
                r#"<InputsReadOnlyWhile parameter="p" inputs="u"/>"#,
                "not a fixed Boolean parameter",
            ),
            (
                r#"<InputsReadOnlyWhile parameter="t" inputs="u"/>"#,
                "not a fixed Boolean parameter",
            ),
            (
                r#"<InputsReadOnlyWhile parameter="b" inputs="y"/>"#,
                "y is not an input",
            ),
            (
                r#"<InputsReadOnlyWhile parameter="b" inputs=""/>"#,
                "no inputs",
            ),
        ] {
            let problems = with(&tool(element)).problems();
            assert!(problems.iter().any(|p| p.contains(problem)), "{problems:?}");
        }
    }

    /// An enumerated attribute of a value FMI 2.0 does not know, or a variable without a type,
    /// is no model description: it is refused by name, not read as a default.
    #[test]
    fn an_unknown_causality_variability_initial_or_type_is_refused() {
        for (edit, needle) in [
            (
                ("causality=\"output\"", "causality=\"outptu\""),
                "variable y: unknown causality \"outptu\"",
            ),
            (
                ("variability=\"fixed\"", "variability=\"fix\""),
                "variable p: unknown variability \"fix\"",
            ),
            (
                ("initial=\"exact\"", "initial=\"exactly\""),
                "variable p: unknown initial \"exactly\"",
            ),
            (
                ("<Real unit=\"m\"/>", "<Float64 unit=\"m\"/>"),
                "variable 2 (y) has no type element",
            ),
        ] {
            let xml = GOOD.replacen(edit.0, edit.1, 1);
            assert_ne!(xml, GOOD);
            let refused = parse(&xml).unwrap_err();
            assert!(refused.contains(needle), "{needle}: {refused}");
        }
    }

    #[test]
    fn a_complete_description_has_no_problems() {
        assert_eq!(parse(GOOD).unwrap().problems(), Vec::<String>::new());
    }

    #[test]
    fn what_the_strict_importer_or_fmi_refuses_is_named() {
        for (edit, needle) in [
            (
                ("fmiVersion=\"2.0\"", "xmlns:xsi=\"x\" fmiVersion=\"2.0\""),
                "xmlns:xsi",
            ),
            (("description=\"out\" ", ""), "no description"),
            (("<Real unit=\"m\"/>", "<Real/>"), "no unit"),
            (("start=\"2\" min", "start=\"5\" min"), "above max"),
            (
                ("valueReference=\"2\"", "valueReference=\"7\""),
                "should be 2",
            ),
            (
                ("dependencies=\"1\"", "dependencies=\"3\""),
                "neither an input nor a state",
            ),
            (("<Category name=\"logAll\"/>", ""), "logAll"),
            (
                (
                    "causality=\"input\" variability=\"continuous\"><Real unit=\"m\" start=\"0\"/>",
                    "causality=\"input\" variability=\"continuous\"><Real unit=\"m\"/>",
                ),
                "no start value",
            ),
        ] {
            let xml = GOOD.replacen(edit.0, edit.1, 1);
            let problems = parse(&xml).unwrap().problems();
            assert!(
                problems.iter().any(|p| p.contains(needle)),
                "{needle}: {problems:?}"
            );
        }
    }

    #[test]
    fn the_guid_follows_the_content_and_not_the_layout() {
        let guid = derived_guid(GOOD).unwrap();
        // pinned: the same content gives this GUID on every platform and Rust version
        assert_eq!(guid, "{ddbcd8c6-eab4-8d7a-bfaf-5c6ca65d297b}");
        let same = [
            GOOD.replace("guid=\"{1}\"", "guid=\"{anything}\""),
            GOOD.replace('\n', "\r\n"),
            GOOD.replace("<ModelVariables>", "<ModelVariables>\n    <!-- 1 -->\n"),
            GOOD.replace(
                "causality=\"input\" variability",
                "variability=\"continuous\" causality=\"input\" x",
            )
            .replace("x=\"continuous\"", ""),
            GOOD.replace(
                "<Unit name=\"m\"><BaseUnit m=\"1\"/></Unit>",
                "<Unit name=\"m\">\n  <BaseUnit m=\"1\"></BaseUnit>\n</Unit>",
            ),
        ];
        for xml in &same {
            assert_eq!(derived_guid(xml).unwrap(), guid, "{xml}");
        }
        let changed = [
            GOOD.replace("description=\"par\"", "description=\"parameter\""),
            GOOD.replace("max=\"3\"", "max=\"4\""),
            GOOD.replace("start=\"2\"", "start=\"2.5\""),
            GOOD.replace("dependencies=\"1 3\"", "dependencies=\"1\""),
            GOOD.replace("<Real unit=\"m\"/>", "<Real unit=\"m\"></Real><Real/>"),
            GOOD.replace("modelName=\"M\"", "modelName=\"N\""),
        ];
        for xml in &changed {
            assert_ne!(derived_guid(xml).unwrap(), guid, "{xml}");
        }
    }

    #[test]
    fn each_units_guid_is_its_derived_one() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescriptions");
        let mut units = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let xml = std::fs::read_to_string(&path).unwrap();
            let guid = derived_guid(&xml).unwrap();
            assert_eq!(parse(&xml).unwrap().guid, guid, "{}", path.display());
            // a version 8 UUID of the RFC variant, in braces
            let b = guid.as_bytes();
            assert!(
                guid.len() == 38 && b[15] == b'8' && b"89ab".contains(&b[20]),
                "{guid}"
            );
            // one variable's description or range changed in a copy: another GUID
            for (from, to) in [
                ("description=\"", "description=\"Changed: "),
                (" max=\"", " max=\"1"),
            ] {
                let copy = xml.replacen(from, to, 1);
                assert_ne!(copy, xml);
                assert_ne!(
                    derived_guid(&copy).unwrap(),
                    guid,
                    "{}: {to}",
                    path.display()
                );
            }
            units += 1;
        }
        assert_eq!(units, 8);
    }
}
