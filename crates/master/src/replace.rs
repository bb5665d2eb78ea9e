//! A component of a package replaced by a unit of one's own (`--replace component=path.fmu`,
//! Python's `replace={...}`, `vifs replace`): the new unit is checked against every connection of
//! the component before anything runs, and its units are converted where they differ by a factor
//! or an offset.
//!
//! A connection fits when the new unit has the port, with the causality the connection needs (an
//! input where the connection ends, an output where it starts), the type of the port at the
//! other end, and a unit of the same dimension as that port's. Units compare through the model
//! descriptions' unit definitions (FMI 2.0, section 2.2.2): a value v in a unit is
//! `factor * v + offset` in the SI base units, so a port in deg/s fed from one in rad/s gets
//! each value times 180/pi. A port without a unit, as exporters that declare none write them,
//! takes the other end's.

use std::path::{Path, PathBuf};

use vifs_modeldescription::{Causality, ModelDescription, ScalarVariable};

use crate::error::Error;
use crate::format::a;
use crate::names::{did_you_mean, no_component};
use crate::ssp::Ssd;

/// One component replaced by the FMU at `fmu`.
#[derive(Clone, Debug, PartialEq)]
pub struct Replacement {
    pub component: String,
    pub fmu: PathBuf,
}

impl Replacement {
    /// `component=path.fmu`; another text is an [`Error::Experiment`].
    pub fn parse(text: &str) -> Result<Replacement, Error> {
        match text.split_once('=') {
            Some((component, fmu)) if !component.is_empty() && !fmu.is_empty() => Ok(Replacement {
                component: component.trim().to_owned(),
                fmu: fmu.trim().into(),
            }),
            _ => Err(Error::Experiment(format!(
                "{text}: expected component=path.fmu"
            ))),
        }
    }

    /// The name the package gives the new FMU's file: `resources/replaced/<component>.fmu`,
    /// one per component, so two replacements from files of the same name stay apart.
    pub fn source(&self) -> String {
        format!("resources/replaced/{}.fmu", self.component)
    }

    /// Refuses a component the system lacks (an [`Error::UnknownName`], with the nearest names)
    /// or an FMU that is not a file (an [`Error::Package`]).
    pub fn check(&self, ssd: &Ssd) -> Result<(), Error> {
        if !ssd.components.iter().any(|c| c.name == self.component) {
            let names = ssd.components.iter().map(|c| c.name.as_str());
            return Err(Error::UnknownName(format!(
                "cannot replace {}: {}",
                self.component,
                no_component(&self.component, names)
            )));
        }
        if !self.fmu.is_file() {
            return Err(Error::Package(format!(
                "cannot replace {} by {}: no such FMU",
                self.component,
                self.fmu.display()
            )));
        }
        Ok(())
    }
}

/// The linear map from a value in `from`'s unit to one in `to`'s, `(a, b)` for `a * x + b`, or
/// None where they are the same; refused where the dimensions differ or a unit differing by name
/// has no definition to compare.
pub fn conversion(
    from_md: &ModelDescription,
    from: &ScalarVariable,
    to_md: &ModelDescription,
    to: &ScalarVariable,
) -> Result<Option<(f64, f64)>, String> {
    let (Some(a), Some(b)) = (&from.unit, &to.unit) else {
        return Ok(None);
    };
    let dimension = |md: &ModelDescription, unit: &str| {
        let mut exponents: Vec<(String, f64)> = md
            .base_units
            .get(unit)?
            .iter()
            .filter(|(_, e)| *e != 0.0)
            .cloned()
            .collect();
        exponents.sort_by(|x, y| x.0.cmp(&y.0));
        Some(exponents)
    };
    let scale =
        |md: &ModelDescription, unit: &str| md.unit_scales.get(unit).copied().unwrap_or((1.0, 0.0));
    match (dimension(from_md, a), dimension(to_md, b)) {
        (Some(da), Some(db)) if da != db => Err(format!(
            "{a} and {b} are of different dimensions ({} against {})",
            show(&da),
            show(&db)
        )),
        (Some(_), Some(_)) => {
            let ((fa, oa), (fb, ob)) = (scale(from_md, a), scale(to_md, b));
            // SI = fa x + oa = fb y + ob
            let (factor, offset) = (fa / fb, (oa - ob) / fb);
            Ok((factor != 1.0 || offset != 0.0).then_some((factor, offset)))
        }
        _ if a == b => Ok(None),
        _ => Err(format!(
            "{a} and {b} differ and {} no unit definition to compare them by",
            if dimension(from_md, a).is_none() {
                format!("{a} has")
            } else {
                format!("{b} has")
            }
        )),
    }
}

fn show(exponents: &[(String, f64)]) -> String {
    if exponents.is_empty() {
        return "1".into();
    }
    let terms: Vec<String> = exponents
        .iter()
        .map(|(base, e)| match e {
            1.0 => base.clone(),
            e => format!("{base}^{e}"),
        })
        .collect();
    terms.join(" ")
}

/// What the check found.
#[derive(Clone, Debug, Default)]
pub struct Fit {
    /// To show the user: conversions, ports the unit replaced lacks, and as warnings (`warning:
    /// ...`) the inputs the new unit lacks.
    pub notes: Vec<String>,
    /// The connections to inputs the new unit lacks, which the system drops.
    pub dropped: Vec<crate::ssp::Connection>,
}

/// Checks the unit `md` replacing component `component` (of unit `original`) of `ssd` against
/// each of its connections, the other ends' units being `mds` (by component, in the SSD's
/// order); every misfit in one message, each missing port with the nearest names the new unit
/// has. A connection from an output the new unit lacks is refused (the unit it feeds would lose
/// its input); one to an input it lacks is dropped with a warning (a unit of one's own need not
/// read every sensor). The notes name the conversions and the ports the original unit lacks.
pub fn check_interface(
    ssd: &Ssd,
    component: &str,
    md: &ModelDescription,
    original: &ModelDescription,
    mds: &[&ModelDescription],
    fmu: &Path,
) -> Result<Fit, Error> {
    let index = |name: &str| ssd.components.iter().position(|c| c.name == name);
    let mut problems = Vec::new();
    let mut unread = Vec::new();
    let mut fit = Fit::default();
    for k in &ssd.connections {
        let Some((own, peer, peer_port, needs)) = side(k, component) else {
            continue;
        };
        let Some(peer_md) = index(peer).map(|i| mds[i]) else {
            continue;
        };
        let Some(theirs) = peer_md.variable(peer_port) else {
            continue;
        };
        let connection = format!(
            "{}.{} -> {}.{}",
            k.start_element, k.start_connector, k.end_element, k.end_connector
        );
        let Some(ours) = md.variable(own) else {
            let candidates = md
                .variables
                .iter()
                .filter(|v| v.causality == needs)
                .map(|v| v.name.as_str());
            let missing = format!("no {needs} {own}{}", did_you_mean(own, candidates));
            if needs == Causality::Input {
                // a unit of one's own need not read every sensor: what it lacks goes nowhere
                unread.push(missing);
                fit.dropped.push(k.clone());
            } else {
                problems.push(format!("{missing} for {connection}"));
            }
            continue;
        };
        if ours.causality != needs {
            problems.push(format!(
                "{own} is {}, and {connection} needs {}",
                a(ours.causality),
                a(needs)
            ));
        }
        if ours.ty != theirs.ty {
            problems.push(format!(
                "{own} is {}, and {peer}.{peer_port} {} ({connection})",
                a(ours.ty),
                a(theirs.ty)
            ));
            continue;
        }
        let ((from_md, from), (to_md, to)) = match needs {
            Causality::Input => ((peer_md, theirs), (md, ours)),
            _ => ((md, ours), (peer_md, theirs)),
        };
        match conversion(from_md, from, to_md, to) {
            Err(e) => problems.push(format!("{connection}: {e}")),
            Ok(Some(map)) => fit.notes.push(conversion_note(&connection, from, to, map)),
            Ok(None) => {}
        }
    }
    fit.notes
        .extend(port_notes(component, md, original, fmu, &unread));
    if problems.is_empty() {
        Ok(fit)
    } else {
        Err(Error::Package(format!(
            "{} does not fit {component}: {}",
            fmu.display(),
            problems.join("; ")
        )))
    }
}

/// `connection: converted from <from's unit> to <to's unit> (x a + b)`, for the map `(a, b)`.
fn conversion_note(
    connection: &str,
    from: &ScalarVariable,
    to: &ScalarVariable,
    (factor, offset): (f64, f64),
) -> String {
    format!(
        "{connection}: converted from {} to {} (x {}{})",
        from.unit.as_deref().unwrap_or_default(),
        to.unit.as_deref().unwrap_or_default(),
        crate::format::number(factor),
        if offset == 0.0 {
            String::new()
        } else {
            format!(" + {}", crate::format::number(offset))
        }
    )
}

/// The notes on the ports of `md` (replacing `component`, of unit `original`) that no connection
/// can reach, and a warning naming the inputs `unread` it lacks, whose connections are dropped.
fn port_notes(
    component: &str,
    md: &ModelDescription,
    original: &ModelDescription,
    fmu: &Path,
    unread: &[String],
) -> Vec<String> {
    let port = |v: &&ScalarVariable| matches!(v.causality, Causality::Input | Causality::Output);
    let extra: Vec<&str> = md
        .variables
        .iter()
        .filter(port)
        .filter(|v| original.variable(&v.name).is_none())
        .map(|v| v.name.as_str())
        .collect();
    let mut notes = Vec::new();
    if !extra.is_empty() {
        notes.push(format!(
            "{component}: ports of {} that the unit it replaces lacks (no connection reaches them; an input keeps its start value): {}",
            fmu.display(),
            extra.join(", ")
        ));
    }
    if !unread.is_empty() {
        notes.push(format!(
            "warning: {component}: {} has {}; the connections to them are dropped",
            fmu.display(),
            unread.join(", ")
        ));
    }
    notes
}

/// `component`'s side of the connection `k`: its port, the other end's component and port, and
/// the causality its port needs; None where `k` does not reach it.
fn side<'a>(
    k: &'a crate::ssp::Connection,
    component: &str,
) -> Option<(&'a str, &'a str, &'a str, Causality)> {
    if k.end_element == component {
        Some((
            &k.end_connector,
            &k.start_element,
            &k.start_connector,
            Causality::Input,
        ))
    } else if k.start_element == component {
        Some((
            &k.start_connector,
            &k.end_element,
            &k.end_connector,
            Causality::Output,
        ))
    } else {
        None
    }
}

/// Writes the package at `path` with the components of `replacements` replaced as a new `.ssp`
/// at `out`, for any SSP master: each new FMU inside (at [`Replacement::source`]), the SSD's
/// component pointing at it with the connectors of its unit, a connection whose units differ by
/// a factor or an offset carrying its `ssc:LinearTransformation`, and the parameters and facts'
/// targets the new unit lacks left out of every set (other masters refuse a parameter a unit
/// does not have). Returns the notes of the check ([`crate::system::System::notes`]).
pub fn write_replaced(
    path: &Path,
    replacements: &[Replacement],
    out: &Path,
) -> Result<Vec<String>, Error> {
    let refused = |why: &str| Err(Error::Package(format!("{}: {why}", out.display())));
    if out.extension().is_none_or(|e| e != "ssp") {
        return refused("the new package's name must end in .ssp");
    }
    if let (Ok(a), Ok(b)) = (path.canonicalize(), out.canonicalize())
        && a == b
    {
        return refused("this is the package the new one is made from: give another name");
    }
    let choice = crate::system::Choice {
        replacements: replacements.to_vec(),
        ..Default::default()
    };
    let mut system = crate::system::System::open(path, &choice)?;
    let mut ssd_xml = String::from_utf8(system.package.read("SystemStructure.ssd")?)
        .map_err(|_| Error::Package(format!("{}: the SSD is not UTF-8", path.display())))?;
    let new_units: Vec<(String, ModelDescription)> = replacements
        .iter()
        .filter_map(|r| {
            Some((
                r.component.clone(),
                system.component(&r.component)?.md.clone(),
            ))
        })
        .collect();
    for r in replacements {
        let c = system.component(&r.component).expect("checked");
        ssd_xml = rewrite_component(&ssd_xml, &r.component, &r.source(), &c.md, system.ssd())
            .map_err(|e| Error::Package(format!("{}: {e}", path.display())))?;
    }
    let original = crate::ssp::parse_ssd(&ssd_xml)?;
    let (ssd_xml, converted) = rewrite_connections(ssd_xml, &original, &system);
    if !converted.is_empty() {
        // OMSimulator 3.0 accepts a connection's transformation and ignores it (it converts
        // only between units declared on the package's connectors); libcosim and this master
        // apply it
        system.notes.push(format!(
            "warning: {} converts its units on the connection (ssc:LinearTransformation), which OMSimulator ignores: there the link carries the value unconverted",
            converted.join(", ")
        ));
    }
    let mapping = system.mapping.clone();
    let kept = crate::facts::Mapping {
        entries: mapping
            .entries
            .iter()
            .filter(|(_, target)| !lacks(&new_units, target))
            .cloned()
            .collect(),
    };
    let mut entries: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), ssd_xml.into())];
    for name in system.package.entry_names() {
        let used = |c: &crate::ssp::Component| c.source == name;
        let fmu_left = name.ends_with(".fmu") && !system.ssd().components.iter().any(used);
        if name == "SystemStructure.ssd" || fmu_left || name.ends_with('/') {
            continue;
        }
        let bytes = system.package.read(&name)?;
        let file = name.rsplit('/').next().unwrap_or_default();
        let bytes = if name == crate::facts::MAPPING_FILE {
            crate::facts::ssm(&kept).into_bytes()
        } else if let Some(stem) = file.strip_suffix(".ssv") {
            let text = String::from_utf8(bytes)
                .map_err(|_| Error::Package(format!("{name}: not UTF-8")))?;
            let parameters = crate::ssp::parse_ssv(&text).map_err(|e| e.context(name.as_str()))?;
            let keep = |p: &str| {
                if file == crate::facts::FACTS_FILE {
                    !mapping.is_fact(p) || kept.is_fact(p)
                } else {
                    !lacks(&new_units, &format!("{stem}.{p}"))
                }
            };
            let parameters: Vec<_> = parameters.into_iter().filter(|(p, _)| keep(p)).collect();
            let set = name.split('/').nth(1).unwrap_or_default();
            crate::ssp::ssv(set, &parameters).into_bytes()
        } else {
            bytes
        };
        entries.push((name, bytes));
    }
    for r in replacements {
        let bytes = std::fs::read(&r.fmu).map_err(|source| Error::Io {
            path: r.fmu.clone(),
            source,
        })?;
        entries.push((r.source(), bytes));
    }
    crate::ssp::write_zip(out, entries)?;
    Ok(system.notes)
}

/// Whether `target` (`component.variable`) is a parameter one of the `new_units` (by component)
/// lacks.
fn lacks(new_units: &[(String, ModelDescription)], target: &str) -> bool {
    target.split_once('.').is_some_and(|(c, v)| {
        new_units
            .iter()
            .any(|(name, md)| name == c && md.variable(v).is_none())
    })
}

/// The SSD `xml` (whose connections are `original`'s) with the connections `system` dropped
/// left out, and each connection whose ends' units differ by a factor or an offset carrying its
/// `ssc:LinearTransformation`.
fn rewrite_connections(
    mut xml: String,
    original: &Ssd,
    system: &crate::system::System,
) -> (String, Vec<String>) {
    let mut converted = Vec::new();
    for k in original
        .connections
        .iter()
        .filter(|k| !system.ssd().connections.contains(k))
    {
        let element = format!(
            "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
            k.start_element, k.start_connector, k.end_element, k.end_connector
        );
        xml = xml.replace(&element, "");
    }
    for k in &system.ssd().connections {
        let ends = |name: &str, port: &str| {
            let md = &system.component(name)?.md;
            Some((md, md.variable(port)?))
        };
        let (Some((a, from)), Some((b, to))) = (
            ends(&k.start_element, &k.start_connector),
            ends(&k.end_element, &k.end_connector),
        ) else {
            continue;
        };
        if let Ok(Some((factor, offset))) = conversion(a, from, b, to) {
            let element = format!(
                "<ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"",
                k.start_element, k.start_connector, k.end_element, k.end_connector
            );
            xml = xml.replace(
                &format!("{element}/>"),
                &format!(
                    "{element}><ssc:LinearTransformation factor=\"{factor:?}\" offset=\"{offset:?}\"/></ssd:Connection>"
                ),
            );
            converted.push(format!(
                "{}.{} -> {}.{}",
                k.start_element, k.start_connector, k.end_element, k.end_connector
            ));
        }
    }
    (xml, converted)
}

/// The SSD `xml` with component `name`'s source set to `source` and its connectors those of
/// `md` that `ssd`'s connections use, and every output.
fn rewrite_component(
    xml: &str,
    name: &str,
    source: &str,
    md: &ModelDescription,
    ssd: &Ssd,
) -> Result<String, String> {
    let open = format!("<ssd:Component name=\"{name}\"");
    let start = xml
        .find(&open)
        .ok_or_else(|| format!("the SSD has no ssd:Component {name} written as vifs writes it"))?;
    let end = start
        + xml[start..]
            .find("</ssd:Component>")
            .ok_or_else(|| format!("ssd:Component {name} is not closed"))?;
    let element = &xml[start..end];
    let head_end = element.find('>').ok_or("an unclosed tag")?;
    let head = &element[..head_end];
    let at = head
        .find("source=\"")
        .ok_or("a component without a source")?
        + "source=\"".len();
    let close = at + head[at..].find('"').ok_or("an unclosed source")?;
    let mut connectors = String::from("<ssd:Connectors>\n");
    for v in &md.variables {
        let fed = ssd
            .connections
            .iter()
            .any(|k| k.end_element == name && k.end_connector == v.name);
        if v.causality == Causality::Output || (v.causality == Causality::Input && fed) {
            connectors += &format!(
                "          <ssd:Connector name=\"{}\" kind=\"{}\"><ssc:{}/></ssd:Connector>\n",
                crate::ssp::escape(&v.name),
                v.causality,
                v.ty
            );
        }
    }
    connectors += "        </ssd:Connectors>";
    let body = &element[head_end..];
    let body = match (
        body.find("<ssd:Connectors>"),
        body.find("</ssd:Connectors>"),
    ) {
        (Some(a), Some(b)) => format!(
            "{}{connectors}{}",
            &body[..a],
            &body[b + "</ssd:Connectors>".len()..]
        ),
        _ => body.to_owned(),
    };
    Ok(format!(
        "{}{}{}{}{body}{}",
        &xml[..start],
        &head[..at],
        source,
        &head[close..],
        &xml[end..]
    ))
}
