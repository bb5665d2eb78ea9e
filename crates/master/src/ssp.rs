//! SSP 1.0 packages: the systems VIFS ships (written by `vifs package`), and reading an SSD and
//! its parameter sets back (for `vifs simulate` and `vifs info`).
//!
//! What the hosts accept, found by trying them, shapes the files: an input connector is declared
//! only where a connection feeds it (fmpy's SSP reader fails on an unconnected input), every
//! output is (fmpy's records only the declared connectors); parameter sets are bound per
//! component, one `.ssv` per component under
//! `resources/<set>/`, since libcosim maps parameter names to one component's variables; the
//! system-specific values (such as `body.tethered`) are added to every set's files, since
//! libcosim applied only the first of two bindings of a component when tried. A value several
//! components state is one fact ([`FACTS`], [`crate::facts`]), written into each of their files
//! and, by name, into a system-level set with its parameter mapping. The step size is in the
//! OSP annotation libcosim reads and the OpenModelica annotation OMSimulator reads.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use vifs_modeldescription::{Causality, ModelDescription, VarType, walk};
use zip::write::SimpleFileOptions;

use crate::error::Error;

/// A system VIFS ships as `target/ssp/<name>.ssp`.
pub struct SystemSpec {
    pub name: &'static str,
    pub description: &'static str,
    /// (instance name, unit), in data-flow order: the order a Gauss-Seidel master steps them.
    pub components: &'static [(&'static str, &'static str)],
    /// Values this system fixes on top of the parameter set.
    pub fixed: &'static [(&'static str, &'static str)],
    pub stop_time: f64,
    pub step: f64,
    /// Components that step every n-th base step (the master holds their outputs in between),
    /// as the annotation `org.vifs-fmi` of the system, which other masters ignore.
    pub rates: &'static [(&'static str, usize)],
}

const OPEN_LOOP: &[(&str, &str)] = &[
    ("wings", "WingActuator"),
    ("aero", "Aerodynamics"),
    ("body", "BodyDynamics"),
];

/// The closed loop and, last, the eyes.
const TUNNEL: &[(&str, &str)] = &[
    ("wind", "Wind"),
    ("controller", "FlightController"),
    ("wings", "WingActuator"),
    ("aero", "Aerodynamics"),
    ("body", "BodyDynamics"),
    ("sensors", "InertialSensors"),
    ("eyes", "OpticFlow"),
];

/// Hover in still air with the power supply after the drive it feeds (the bus voltage reaches
/// the drive at the next step; the drive's power reaches the supply within the step).
const SOLAR_HOVER: &[(&str, &str)] = &[
    ("controller", "FlightController"),
    ("wings", "WingActuator"),
    ("power", "PowerSupply"),
    ("aero", "Aerodynamics"),
    ("body", "BodyDynamics"),
    ("sensors", "InertialSensors"),
];

/// The eyes step every 1 ms: against every unit at 0.1 ms, the tunnel's peak offset moves by
/// +0.09% and its time back within 1 mm of the midline by +0.10% (at 2 ms, +0.19% and +0.19%),
/// its altitude over 3 s stays within 0.468 mm of the start (0.461 mm). The sensors and
/// the controller stay at the base step: the sensors at 0.2 ms move the peak offset by only +1.1%
/// but let the altitude climb to 15.0 mm (the accelerometer's wingbeat swing, sampled, feeds the
/// controller's vertical estimate), at 0.5 ms the peak by +1.4%; the controller at 0.2 ms moves
/// the peak by +2.8%.
const TUNNEL_RATES: &[(&str, usize)] = &[("eyes", 10)];

/// Where Aerodynamics feeds the wings' moments back (connected by name), the electromechanical
/// wings take them instead of their internal damping (the kinematic model ignores them).
const AIR_COUPLING: (&str, &str) = ("wings.air_coupling", "true");

pub const SYSTEMS: &[SystemSpec] = &[
    SystemSpec {
        name: "grating",
        description: "A fixed insect watching a grating drift leftward along the left wall (the seed's Fig. 13)",
        components: &[("body", "BodyDynamics"), ("eyes", "OpticFlow")],
        fixed: &[
            ("body.tethered", "true"),
            ("eyes.left_wall.drift_speed", "-0.16"),
        ],
        stop_time: 1.0,
        step: 1e-3,
        rates: &[],
    },
    SystemSpec {
        name: "tethered",
        description: "Tethered insect: wing actuator, aerodynamics and a body held in place (the seed's Fig. 7)",
        components: OPEN_LOOP,
        fixed: &[("body.tethered", "true"), AIR_COUPLING],
        stop_time: 0.02,
        step: 1e-4,
        rates: &[],
    },
    SystemSpec {
        name: "hover",
        description: "Closed-loop hover from the sensors (with their noise) through a side gust, holding position on the ventral eye's view of the ground",
        components: TUNNEL,
        fixed: &[
            AIR_COUPLING,
            // the estimator inverts the gyro's lag (InertialSensors' 100 Hz): left in, the lag's
            // rectified attitude error biases the dead-reckoned climb (+7 mm in 1 s for the MFI)
            ("controller.estimator.gyro_bandwidth", "100"),
            ("wind.gust.shape", "1"),
            ("wind.gust.start", "0.3"),
            ("wind.gust.duration", "0.1"),
            ("wind.gust.peak", "0.3"),
            // hovering 100 mm over the ground: a fall or a dive ends on it, not through it
            ("body.environment.floor.enabled", "true"),
            ("floor.height", "-0.1"),
            // the position held on the ground's image motion under the ventral eye's two rows,
            // over a plaid floor and no walls; without the photoreceptors' band-pass, whose
            // high-pass hides image motion slower than its corner times the period (20 mm/s)
            ("controller.ground.enabled", "true"),
            ("eyes.tunnel.enabled", "false"),
            ("eyes.floor.enabled", "true"),
            ("eyes.floor.plaid", "true"),
            ("eyes.ventral_eye.across.enabled", "true"),
            ("eyes.photoreceptor.enabled", "false"),
        ],
        stop_time: 1.0,
        step: 1e-4,
        rates: TUNNEL_RATES,
    },
    SystemSpec {
        name: "tunnel",
        description: "Flight down a striped tunnel, pushed off the midline by a side gust, centring on the eyes' motion detectors (the seed's Fig. 14)",
        components: TUNNEL,
        fixed: &[
            AIR_COUPLING,
            // the estimator inverts the gyro's lag, as in hover: the ventral eye then holds the
            // MFI's altitude within 0.50 mm after 0.2 s over 3 s
            ("controller.estimator.gyro_bandwidth", "100"),
            ("controller.mode", "2"),
            ("eyes.left_wall.drift_speed", "0.0"),
            ("eyes.grating.period", "0.05"),
            ("eyes.grating.waveform", "2"),
            ("eyes.floor.enabled", "true"),
            // the body touches the tunnel the eyes see: a contact ends the flight
            ("body.environment.tunnel.enabled", "true"),
            ("body.environment.floor.enabled", "true"),
            // the floor as far below as the walls are to the side: the ventral eye reads the
            // walls' mean response at the reference height
            ("controller.ventral.enabled", "true"),
            ("wind.gust.shape", "1"),
            ("wind.gust.start", "0.3"),
            ("wind.gust.duration", "0.2"),
        ],
        stop_time: 1.5,
        step: 1e-4,
        rates: TUNNEL_RATES,
    },
    SystemSpec {
        name: "solar_hover",
        description: "Closed-loop hover under the electromechanical drive, powered by the solar sheet and its store (the seed's power-supply unit): how long the store lets the insect hover",
        components: SOLAR_HOVER,
        fixed: &[
            AIR_COUPLING,
            ("controller.estimator.gyro_bandwidth", "100"),
            ("wings.model", "2"),
            ("body.environment.floor.enabled", "true"),
            ("body.environment.floor.height", "-0.1"),
        ],
        stop_time: 20.0,
        step: 1e-4,
        rates: &[],
    },
    SystemSpec {
        name: "free_flight",
        description: "Free flight from rest, open loop: wing actuator, aerodynamics and body dynamics (the seed's Fig. 11)",
        components: OPEN_LOOP,
        fixed: &[AIR_COUPLING],
        stop_time: 0.1,
        step: 1e-4,
        rates: &[],
    },
];

/// A quantity several components state, as one system-level parameter of the package (see
/// [`crate::facts`]): the parameter sets, `--set` and a sweep name it once and every target gets
/// its value.
pub struct Fact {
    pub name: &'static str,
    /// The component parameters (`component.variable`) that state it; a system takes those of
    /// its components.
    pub targets: &'static [&'static str],
    /// The systems that carry it (a scenario's values); empty: every system with a target.
    pub systems: &'static [&'static str],
    /// The value where neither the set nor the system gives one; None: every set must.
    pub default: Option<&'static str>,
}

const fn fact(name: &'static str, targets: &'static [&'static str]) -> Fact {
    Fact {
        name,
        targets,
        systems: &[],
        default: None,
    }
}

/// The facts and where each goes. A new target is one more name in its list.
pub const FACTS: &[Fact] = &[
    fact("insect.mass", &["body.mass", "controller.model.mass"]),
    fact(
        "insect.inertia.xx",
        &["body.inertia.xx", "controller.model.inertia.xx"],
    ),
    fact(
        "insect.inertia.yy",
        &["body.inertia.yy", "controller.model.inertia.yy"],
    ),
    fact(
        "insect.inertia.zz",
        &["body.inertia.zz", "controller.model.inertia.zz"],
    ),
    fact(
        "insect.wing.length",
        &["aero.wing.length", "controller.model.wing.length"],
    ),
    fact(
        "insect.wing.mean_chord",
        &["aero.wing.mean_chord", "controller.model.wing.mean_chord"],
    ),
    fact(
        "insect.wing.r1",
        &["aero.wing.r1", "controller.model.wing.r1"],
    ),
    fact(
        "insect.wing.r2",
        &["aero.wing.r2", "controller.model.wing.r2"],
    ),
    Fact {
        default: Some("0.25"),
        ..fact(
            "insect.wing.rotation_axis",
            &[
                "aero.wing.rotation_axis",
                "controller.model.wing.rotation_axis",
            ],
        )
    },
    fact(
        "insect.hinge.y",
        &["aero.hinge.y", "controller.model.hinge.y"],
    ),
    fact(
        "insect.hinge.z",
        &["aero.hinge.z", "controller.model.hinge.z"],
    ),
    fact(
        "insect.stroke_plane_angle",
        &[
            "aero.stroke_plane_angle",
            "controller.model.stroke_plane_angle",
        ],
    ),
    fact(
        "insect.wingbeat.frequency",
        &["wings.cmd.frequency", "controller.wingbeat.frequency"],
    ),
    // the open-loop systems' stroke (the controller trims its own from the model)
    fact(
        "insect.wingbeat.stroke_amplitude",
        &[
            "wings.cmd.left.stroke_amplitude",
            "wings.cmd.right.stroke_amplitude",
        ],
    ),
    Fact {
        default: Some("0.2"),
        ..fact(
            "insect.wingbeat.rotation_duration",
            &[
                "wings.rotation_duration",
                "controller.model.rotation_duration",
            ],
        )
    },
    Fact {
        default: Some("1"),
        ..fact(
            "aerodynamics.coefficient_model",
            &[
                "aero.coefficient_model",
                "controller.model.coefficient_model",
            ],
        )
    },
    Fact {
        default: Some("1.2"),
        ..fact(
            "air.density",
            &[
                "aero.air_density",
                "body.air_density",
                "controller.model.air_density",
            ],
        )
    },
    Fact {
        default: Some("9.81"),
        ..fact("gravity", &["body.gravity", "controller.model.gravity"])
    },
    // the head: its pitch on the body (eyes level on a body-up hoverer) and how slowly it
    // follows the body's attitude (gaze stabilisation)
    Fact {
        default: Some("0.0"),
        ..fact(
            "insect.head.pitch",
            &["eyes.head.pitch", "controller.model.head_pitch"],
        )
    },
    Fact {
        default: Some("0.1"),
        ..fact(
            "insect.head.stabilization_time",
            &[
                "eyes.head.stabilization_time",
                "controller.model.head_stabilization_time",
            ],
        )
    },
    // the control law a set flies (1 PD, 2 LQR, 3 linear policy)
    Fact {
        default: Some("1"),
        ..fact("control.law", &["controller.law"])
    },
    // the wing model (1 kinematic, 2 the electromechanical drive) and the controller's model of
    // the drive, which bounds its commands by the drive's voltage: one choice. The fact is named
    // after the unit that owns it, so `--set wings.model=2` flies the drive under a controller
    // that knows it.
    Fact {
        default: Some("1"),
        ..fact("wings.model", &["wings.model", "controller.model.drive"])
    },
    // the electromechanical drive (wings.model = 2) and the controller's model of it
    Fact {
        default: Some("150.0"),
        ..fact(
            "insect.thorax.resonance",
            &[
                "wings.thorax.resonance",
                "controller.model.thorax.resonance",
            ],
        )
    },
    Fact {
        default: Some("20.0"),
        ..fact(
            "insect.thorax.quality_factor",
            &[
                "wings.thorax.quality_factor",
                "controller.model.thorax.quality_factor",
            ],
        )
    },
    Fact {
        default: Some("9.677115360000001e-12"),
        ..fact(
            "insect.thorax.aero_damping",
            &[
                "wings.thorax.aero_damping",
                "controller.model.thorax.aero_damping",
            ],
        )
    },
    Fact {
        default: Some("0.043"),
        ..fact(
            "insect.actuator.blocking_force",
            &[
                "wings.actuator.blocking_force",
                "controller.model.actuator.blocking_force",
            ],
        )
    },
    Fact {
        default: Some("122.0"),
        ..fact(
            "insect.actuator.stiffness",
            &[
                "wings.actuator.stiffness",
                "controller.model.actuator.stiffness",
            ],
        )
    },
    Fact {
        default: Some("150.0"),
        ..fact(
            "insect.actuator.max_voltage",
            &[
                "wings.actuator.max_voltage",
                "controller.model.actuator.max_voltage",
            ],
        )
    },
    Fact {
        default: Some("1e-08"),
        ..fact(
            "insect.actuator.capacitance",
            &[
                "wings.actuator.capacitance",
                "controller.model.actuator.capacitance",
            ],
        )
    },
    Fact {
        default: Some("true"),
        ..fact(
            "insect.actuator.available",
            &[
                "wings.actuator.available",
                "controller.model.actuator.available",
            ],
        )
    },
    Fact {
        default: Some("1000.0"),
        ..fact(
            "insect.transmission.ratio",
            &[
                "wings.transmission.ratio",
                "controller.model.transmission.ratio",
            ],
        )
    },
    // the tunnel flight's scenario: each set its own, fit for the animal or robot
    Fact {
        systems: &["tunnel"],
        ..fact(
            "tunnel.width",
            &[
                "eyes.tunnel.width",
                "controller.tunnel.width",
                "body.environment.tunnel.width",
            ],
        )
    },
    Fact {
        systems: &["tunnel"],
        ..fact(
            "tunnel.speed",
            &["controller.reference.speed", "body.initial.velocity.x"],
        )
    },
    Fact {
        systems: &["tunnel"],
        ..fact("gust.peak", &["wind.gust.peak"])
    },
    // the floor: the tunnel's as far below as the walls are to the side of the 0.1 m tunnel,
    // the ground the hover's controller reads its ground speed from
    Fact {
        systems: &["tunnel", "hover"],
        default: Some("-0.05"),
        ..fact(
            "floor.height",
            &[
                "eyes.floor.height",
                "body.environment.floor.height",
                "controller.floor.height",
            ],
        )
    },
    // the hover's floor and ventral eye, which the controller's model of them restates
    hover_fact(
        "floor.grating.period",
        "0.02",
        &["eyes.grating.period", "controller.floor.grating.period"],
    ),
    hover_fact(
        "floor.grating.contrast",
        "1.0",
        &["eyes.grating.contrast", "controller.floor.grating.contrast"],
    ),
    hover_fact(
        "floor.grating.mean_luminance",
        "1.0",
        &[
            "eyes.grating.mean_luminance",
            "controller.floor.grating.mean_luminance",
        ],
    ),
    hover_fact(
        "eye.detectors",
        "20",
        &["eyes.eye.detectors", "controller.eye.detectors"],
    ),
    hover_fact(
        "eye.spacing",
        "0.026179938779914945",
        &["eyes.eye.spacing", "controller.eye.spacing"],
    ),
    hover_fact(
        "eye.acceptance",
        "0.026179938779914945",
        &["eyes.eye.acceptance", "controller.eye.acceptance"],
    ),
    hover_fact(
        "eye.delay",
        "0.035",
        &["eyes.delay.time_constant", "controller.eye.delay"],
    ),
];

const fn hover_fact(
    name: &'static str,
    default: &'static str,
    targets: &'static [&'static str],
) -> Fact {
    Fact {
        systems: &["hover"],
        default: Some(default),
        ..fact(name, targets)
    }
}

/// The parameter sets shipped in every package; `ssp/<name>.ssv` in the sources.
pub const PARAMETER_SETS: &[&str] = &["MFI", "Drosophila", "RoboBee"];
pub const DEFAULT_PARAMETER_SET: &str = "MFI";

#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    /// Parses `text` as a value of the FMI type `ty`.
    pub fn parse(ty: VarType, text: &str) -> Result<Value, String> {
        let bad = || format!("\"{text}\" is not {}", crate::format::a(ty));
        Ok(match ty {
            VarType::Real => match text.trim().parse::<f64>().map_err(|_| bad())? {
                x if x.is_finite() => Value::Real(x),
                _ => return Err(format!("\"{text}\" is not a finite Real")),
            },
            VarType::Integer => Value::Integer(text.trim().parse().map_err(|_| bad())?),
            VarType::Boolean => Value::Boolean(match text.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad()),
            }),
            VarType::String => Value::String(text.to_owned()),
        })
    }

    fn ssv_element(&self) -> String {
        match self {
            Value::Real(x) => format!("<ssv:Real value=\"{x:?}\"/>"),
            Value::Integer(x) => format!("<ssv:Integer value=\"{x}\"/>"),
            Value::Boolean(x) => format!("<ssv:Boolean value=\"{x}\"/>"),
            Value::String(x) => format!("<ssv:String value=\"{}\"/>", escape(x)),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Component {
    pub name: String,
    /// Path of the FMU inside the package.
    pub source: String,
    /// Parameter-set files bound to the component, paths inside the package.
    pub parameter_files: Vec<String>,
    /// Inline parameter values.
    pub parameters: Vec<(String, Value)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ssd {
    pub name: String,
    pub description: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub step: Option<f64>,
    /// (component, n): the component steps every n-th base step, by n base steps. This project's
    /// own annotation (`org.vifs-fmi`, see [`SystemSpec::rates`]); other masters ignore it.
    pub rates: Vec<(String, usize)>,
}

pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Refuses a document that is not one element `root` (its schema's root element, namespace
/// aside): garbage, an empty file, a truncated one or another kind of document would otherwise
/// read as no parameters at all. A NUL character, which XML forbids anywhere, is refused too.
/// Every SSP file read goes through it (SSD, SSV, SSM); what is wrong is an [`Error::Package`].
pub fn check_root(xml: &str, root: &str) -> Result<(), Error> {
    malformed(xml, root).map_or(Ok(()), |e| Err(Error::Package(e)))
}

/// What keeps `xml` from being one element `root` ([`check_root`]), if anything.
fn malformed(xml: &str, root: &str) -> Option<String> {
    if xml.trim().is_empty() {
        return Some(format!("empty, not an XML document with a {root}"));
    }
    if let Some(at) = xml.find('\0') {
        return Some(format!(
            "a NUL character at byte {at}, which XML forbids; refused"
        ));
    }
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut roots, mut depth) = (Vec::new(), 0usize);
    loop {
        let event = match reader.read_event() {
            Ok(event) => event,
            Err(e) => {
                return Some(format!(
                    "not XML (at byte {}: {e})",
                    reader.buffer_position()
                ));
            }
        };
        match &event {
            Event::Start(e) | Event::Empty(e) => {
                if depth == 0 {
                    roots.push(
                        String::from_utf8_lossy(e.local_name().as_ref().as_bytes()).into_owned(),
                    );
                }
                depth += usize::from(matches!(event, Event::Start(_)));
            }
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::Eof => break,
            _ => {}
        }
    }
    match roots.as_slice() {
        [one] if one == root && depth == 0 => None,
        [one] if one == root => Some(format!(
            "the {root} ends before its elements are closed (a truncated file?)"
        )),
        [] => Some(format!(
            "no XML element in it (not an XML document); expected a {root}"
        )),
        [one] => Some(format!("its root element is {one}, not {root}")),
        _ => Some(format!(
            "{} root elements ({}); XML allows one, a {root}",
            roots.len(),
            roots.join(", ")
        )),
    }
}

/// The parameters of an SSV file, in order; a file that is not an SSV, or a value not of its
/// type, is an [`Error::Parameter`] (a parameter set refused).
pub fn parse_ssv(xml: &str) -> Result<Vec<(String, Value)>, Error> {
    if let Some(e) = malformed(xml, "ParameterSet") {
        return Err(Error::Parameter(e));
    }
    let mut parameters = Vec::new();
    let mut current: Option<String> = None;
    walk(xml, |name, parent, a| {
        match (parent, name) {
            ("Parameters", "Parameter") => {
                current = Some(
                    a.get("name")
                        .cloned()
                        .ok_or("ssv:Parameter without a name")?,
                )
            }
            ("Parameter", kind @ ("Real" | "Integer" | "Boolean" | "String")) => {
                let parameter = current.take().ok_or("a value outside ssv:Parameter")?;
                let text = a
                    .get("value")
                    .ok_or_else(|| format!("parameter {parameter} has no value"))?;
                parameters.push((
                    parameter.clone(),
                    Value::parse(kind.parse()?, text)
                        .map_err(|e| format!("parameter {parameter}: {e}"))?,
                ));
            }
            _ => {}
        }
        Ok(())
    })
    .map_err(Error::Parameter)?;
    Ok(parameters)
}

/// The system an SSD describes; one that cannot be read as this project reads SSDs is an
/// [`Error::Package`].
pub fn parse_ssd(xml: &str) -> Result<Ssd, Error> {
    check_root(xml, "SystemStructureDescription")?;
    let mut ssd = Ssd::default();
    let mut inline: Option<String> = None;
    walk(xml, |name, parent, a| {
        let get = |k: &str| {
            a.get(k)
                .cloned()
                .ok_or_else(|| format!("ssd:{name} without {k}"))
        };
        match (parent, name) {
            ("", "SystemStructureDescription") => {
                ssd.name = a.get("name").cloned().unwrap_or_default();
                ssd.description = a.get("description").cloned().unwrap_or_default();
            }
            ("Elements", "Component") => ssd.components.push(Component {
                name: get("name")?,
                source: get("source")?,
                ..Default::default()
            }),
            ("ParameterBindings", "ParameterBinding") => {
                if let (Some(c), Some(source)) = (ssd.components.last_mut(), a.get("source")) {
                    c.parameter_files.push(source.clone());
                }
            }
            ("Parameters", "Parameter") => inline = Some(get("name")?),
            ("Parameter", kind @ ("Real" | "Integer" | "Boolean" | "String")) => {
                if let (Some(c), Some(parameter)) = (ssd.components.last_mut(), inline.take()) {
                    let value = Value::parse(
                        kind.parse()?,
                        a.get("value").ok_or("inline parameter without a value")?,
                    )?;
                    c.parameters.push((parameter, value));
                }
            }
            ("Connections", "Connection") => ssd.connections.push(Connection {
                start_element: get("startElement")?,
                start_connector: get("startConnector")?,
                end_element: get("endElement")?,
                end_connector: get("endConnector")?,
            }),
            ("SystemStructureDescription", "DefaultExperiment") => {
                let number = |k: &str| {
                    a.get(k).map(|v| {
                        v.parse::<f64>()
                            .map_err(|_| format!("DefaultExperiment {k}=\"{v}\""))
                    })
                };
                ssd.start_time = number("startTime").transpose()?.unwrap_or(0.0);
                ssd.stop_time = number("stopTime").transpose()?;
            }
            ("Rates", "Rate") => {
                let n = get("multiple")?;
                let n = n.parse::<usize>().ok().filter(|&n| n >= 1).ok_or_else(|| {
                    format!("vifs:Rate multiple=\"{n}\" is not a whole number >= 1")
                })?;
                ssd.rates.push((get("component")?, n));
            }
            ("FixedStepAlgorithm", _) | (_, "FixedStepAlgorithm") => {
                if let Some(step) = a.get("baseStepSize") {
                    ssd.step = Some(
                        step.parse()
                            .map_err(|_| format!("baseStepSize \"{step}\""))?,
                    );
                }
            }
            _ => {}
        }
        Ok(())
    })
    .map_err(Error::Package)?;
    if ssd.components.is_empty() {
        return Err(Error::Package("the SSD has no components".into()));
    }
    Ok(ssd)
}

/// Connections by name (docs/conventions.md, Wiring): every input of a component is fed by the one
/// other component that has an output of the same name; an input no one provides keeps its start
/// value.
pub fn connections_by_name(
    components: &[(&str, &ModelDescription)],
) -> Result<Vec<Connection>, Error> {
    let mut connections = Vec::new();
    for (end, md) in components {
        for input in md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
        {
            let sources: Vec<&str> = components
                .iter()
                .filter(|(start, other)| {
                    start != end
                        && other
                            .variables
                            .iter()
                            .any(|v| v.causality == Causality::Output && v.name == input.name)
                })
                .map(|(start, _)| *start)
                .collect();
            match sources.as_slice() {
                [] => {}
                [start] => connections.push(Connection {
                    start_element: start.to_string(),
                    start_connector: input.name.clone(),
                    end_element: end.to_string(),
                    end_connector: input.name.clone(),
                }),
                _ => {
                    return Err(Error::Package(format!(
                        "{end}.{} has several sources: {}",
                        input.name,
                        sources.join(", ")
                    )));
                }
            }
        }
    }
    Ok(connections)
}

/// Refuses a parameter whose name starts with its component's name (`body.radius` in `body`):
/// OMSimulator (v3.0, `ComponentFMUCS::getValidCref`) reads a component-level SSV name `c.x` in
/// component `c` as `x`, so it would look for `radius`, fail, and skip the rest of the set.
pub fn unambiguous_for_omsimulator(components: &[(&str, &ModelDescription)]) -> Result<(), Error> {
    for (instance, md) in components {
        let prefix = format!("{instance}.");
        if let Some(v) = md
            .variables
            .iter()
            .find(|v| v.causality == Causality::Parameter && v.name.starts_with(&prefix))
        {
            return Err(Error::Package(format!(
                "the parameter {} of {instance} starts with the component's name, which OMSimulator strips from parameter names: rename the parameter or the component",
                v.name
            )));
        }
    }
    Ok(())
}

pub(crate) fn ssv(name: &str, parameters: &[(String, Value)]) -> String {
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{}\">\n  <ssv:Parameters>\n",
        escape(name)
    );
    for (p, v) in parameters {
        out += &format!(
            "    <ssv:Parameter name=\"{}\">{}</ssv:Parameter>\n",
            escape(p),
            v.ssv_element()
        );
    }
    out + "  </ssv:Parameters>\n</ssv:ParameterSet>\n"
}

/// The project's own annotation of the components' rates (read by [`parse_ssd`]), or nothing.
fn rates_annotation(rates: &[(&str, usize)]) -> String {
    if rates.is_empty() {
        return String::new();
    }
    let mut out = String::from(
        "\n      <ssc:Annotation type=\"org.vifs-fmi\">\n        <vifs:Rates xmlns:vifs=\"https://github.com/vifs-fmi/vifs/ssp-rates\">\n",
    );
    for (component, n) in rates {
        out += &format!("          <vifs:Rate component=\"{component}\" multiple=\"{n}\"/>\n");
    }
    out + "        </vifs:Rates>\n      </ssc:Annotation>"
}

/// The system-level binding of the facts' values under `set` and their mapping (which
/// OMSimulator applies; libcosim and fmpy take the components' own files), or nothing.
fn system_binding(spec: &SystemSpec, set: &str) -> String {
    if crate::facts::facts_of(spec).is_empty() {
        return String::new();
    }
    format!(
        "\n    <ssd:ParameterBindings>\n      <ssd:ParameterBinding source=\"resources/{set}/{}\">\n        <ssd:ParameterMapping source=\"{}\"/>\n      </ssd:ParameterBinding>\n    </ssd:ParameterBindings>",
        crate::facts::FACTS_FILE,
        crate::facts::MAPPING_FILE
    )
}

/// The SSD of `spec`, bound to the parameter set `set`.
fn ssd(
    spec: &SystemSpec,
    units: &BTreeMap<&str, ModelDescription>,
    connections: &[Connection],
    set: &str,
) -> String {
    let mut out = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:osp="https://opensimulationplatform.com/xsd/OspModelDescription-1.0.0" version="1.0" name="{name}" description="{description}" generationTool="vifs package">
  <ssd:System name="{name}">{bindings}
    <ssd:Elements>
"#,
        name = spec.name,
        description = escape(spec.description),
        bindings = system_binding(spec, set)
    );
    for (instance, unit) in spec.components {
        let md = &units[unit];
        out += &format!(
            "      <ssd:Component name=\"{instance}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{unit}.fmu\">\n        <ssd:Connectors>\n"
        );
        for v in &md.variables {
            // every output, so that a master recording connectors (fmpy) records them all
            let used = v.causality == Causality::Output
                || connections
                    .iter()
                    .any(|c| c.end_element == *instance && c.end_connector == v.name);
            if used {
                // no unit attribute: SSP wants units declared in the SSD; the FMUs declare them
                out += &format!(
                    "          <ssd:Connector name=\"{}\" kind=\"{}\"><ssc:{}/></ssd:Connector>\n",
                    v.name, v.causality, v.ty
                );
            }
        }
        out += &format!(
            "        </ssd:Connectors>\n        <ssd:ParameterBindings>\n          <ssd:ParameterBinding source=\"resources/{set}/{instance}.ssv\"/>\n"
        );
        out += "        </ssd:ParameterBindings>\n      </ssd:Component>\n";
    }
    out += "    </ssd:Elements>\n    <ssd:Connections>\n";
    for c in connections {
        out += &format!(
            "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
            c.start_element, c.start_connector, c.end_element, c.end_connector
        );
    }
    out += &format!(
        r#"    </ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd">
          <oms:SimulationInformation>
            <oms:FixedStepMaster description="oms-ma" stepSize="{step:?}" absoluteTolerance="0.0001" relativeTolerance="0.0001"/>
          </oms:SimulationInformation>
        </oms:Annotations>
      </ssc:Annotation>{rates}
    </ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="{stop:?}">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm>
          <osp:FixedStepAlgorithm baseStepSize="{step:?}"/>
        </osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#,
        step = spec.step,
        stop = spec.stop_time,
        rates = rates_annotation(spec.rates)
    );
    out
}

/// Writes `<out>/<system>.ssp` for `spec` from the FMUs in `fmu_dir` and the parameter sets in
/// `sets_dir` (`<set>.ssv` with fact and component.variable names), its SSD bound to the set
/// `bound`. The system's fixed values are added to every set; each fact goes to each of its
/// targets ([`crate::facts::expand`]). Reproducible like the FMUs.
pub fn write_ssp(
    spec: &SystemSpec,
    fmu_dir: &Path,
    sets_dir: &Path,
    bound: &str,
    out: &Path,
) -> Result<std::path::PathBuf, Error> {
    let mut units = BTreeMap::new();
    let mut fmus = BTreeMap::new();
    for (_, unit) in spec.components {
        let path = fmu_dir.join(format!("{unit}.fmu"));
        units.insert(*unit, crate::unpack::read_model_description(&path)?);
        fmus.insert(
            *unit,
            std::fs::read(&path).map_err(crate::error::io_at(&path))?,
        );
    }
    let instances: Vec<(&str, &ModelDescription)> = spec
        .components
        .iter()
        .map(|(i, u)| (*i, &units[u]))
        .collect();
    let connections = connections_by_name(&instances)?;
    unambiguous_for_omsimulator(&instances)?;

    let mut entries: Vec<(String, Vec<u8>)> = vec![(
        "SystemStructure.ssd".into(),
        ssd(spec, &units, &connections, bound).into_bytes(),
    )];
    for (unit, bytes) in fmus {
        entries.push((format!("resources/{unit}.fmu"), bytes));
    }
    let mut mapping = None;
    for set in PARAMETER_SETS {
        let path = sets_dir.join(format!("{set}.ssv"));
        let text = std::fs::read_to_string(&path).map_err(crate::error::io_at(&path))?;
        let parameters = parse_ssv(&text).map_err(|e| e.context(path.display().to_string()))?;
        let expanded = crate::facts::expand(spec, &units, &parameters)
            .map_err(|e| e.context(path.display().to_string()))?;
        for (instance, values) in &expanded.components {
            entries.push((
                format!("resources/{set}/{instance}.ssv"),
                ssv(set, values).into_bytes(),
            ));
        }
        entries.push((
            format!("resources/{set}/{}", crate::facts::FACTS_FILE),
            ssv(set, &expanded.facts).into_bytes(),
        ));
        mapping.get_or_insert(expanded.mapping);
    }
    if let Some(mapping) = mapping.filter(|m| !m.entries.is_empty()) {
        entries.push((
            crate::facts::MAPPING_FILE.into(),
            crate::facts::ssm(&mapping).into_bytes(),
        ));
    }

    std::fs::create_dir_all(out).map_err(crate::error::io_at(out))?;
    let path = out.join(format!("{}.ssp", spec.name));
    write_zip(&path, entries)?;
    Ok(path)
}

/// Writes the archive `path` of `entries` (name, bytes), files readable by all
/// ([`write_archive`]).
pub fn write_zip(path: &Path, entries: Vec<(String, Vec<u8>)>) -> Result<(), Error> {
    let files = entries.into_iter().map(|(name, data)| (name, data, 0o644));
    write_archive(path, files.collect())
}

/// Writes the archive `path` of `entries` (name, bytes, Unix permissions), reproducibly: no
/// times. An FMU in it is stored as it is, not deflated: it is an archive already (deflating it
/// again gains nothing), and every run reads it without inflating it.
pub fn write_archive(path: &Path, entries: Vec<(String, Vec<u8>, u32)>) -> Result<(), Error> {
    let file = std::fs::File::create(path).map_err(crate::error::io_at(path))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().last_modified_time(zip::DateTime::default());
    for (name, data, mode) in entries {
        let method = if name.ends_with(".fmu") {
            zip::CompressionMethod::Stored
        } else {
            zip::CompressionMethod::Deflated
        };
        let options = options.compression_method(method).unix_permissions(mode);
        zip.start_file(name.as_str(), options)
            .map_err(|e| Error::Package(e.to_string()))?;
        zip.write_all(&data)
            .map_err(|e| Error::Package(e.to_string()))?;
    }
    zip.finish().map_err(|e| Error::Package(e.to_string()))?;
    Ok(())
}

/// The package `text` names: a system's name (no path separator and no `.ssp`, e.g. `tunnel`,
/// the rule of the Python module's `ssp_path`) is the `<name>.ssp` that `shipped` holds (the
/// systems `vifs package` writes, or those installed with the Python package); anything else is
/// a path, as it is.
pub fn package_path(text: &str, shipped: &Path) -> Result<std::path::PathBuf, Error> {
    if text.contains(std::path::MAIN_SEPARATOR) || text.contains('/') || text.ends_with(".ssp") {
        return Ok(text.into());
    }
    let path = shipped.join(format!("{text}.ssp"));
    if path.is_file() {
        return Ok(path);
    }
    let names: Vec<String> = std::fs::read_dir(shipped)
        .into_iter()
        .flatten()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".ssp").map(str::to_owned)
        })
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    Err(Error::Package(if names.is_empty() {
        format!(
            "{text}: no such system ({} holds none: `vifs package` writes them), nor a path to an .ssp file",
            shipped.display()
        )
    } else {
        format!(
            "{text}: no such system{} (the systems in {}: {}), nor a path to an .ssp file",
            crate::names::did_you_mean(text, names.iter().map(String::as_str)),
            shipped.display(),
            names.join(", ")
        )
    }))
}

/// An SSP package opened for reading.
pub struct Package {
    archive: zip::ZipArchive<std::fs::File>,
    pub ssd: Ssd,
    /// The package's file, for messages.
    pub path: std::path::PathBuf,
    /// The system-level parameter bindings (see [`crate::facts`]).
    pub system_bindings: Vec<crate::facts::SystemBinding>,
    /// A single FMU opened as a system of one component: the archive is the FMU's, and the
    /// component's source is the file itself.
    single: bool,
    /// The components replaced by FMUs of one's own ([`Package::replace`]), in order.
    pub replaced: Vec<crate::replace::Replacement>,
    /// The sources the replaced components had in the package, by component.
    pub originals: BTreeMap<String, String>,
}

impl Package {
    /// The SSP package at `path`, or a single FMU (a `.fmu` name) as a system of one
    /// component named after its model identifier, with its own default experiment and no
    /// parameter sets. A file that cannot be opened is an [`Error::Io`], one that is not a
    /// package this master can run an [`Error::Package`].
    pub fn open(path: &Path) -> Result<Package, Error> {
        if path.extension().is_some_and(|e| e == "fmu") {
            return Self::single(path);
        }
        let origin = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })?;
        let mut archive = zip::ZipArchive::new(file)
            .map_err(|e| Error::Package(format!("{origin}: not an SSP package ({e})")))?;
        crate::unpack::check_declared(&archive, &origin, crate::unpack::MAX_UNPACKED_BYTES)?;
        let xml = crate::unpack::zip_text(&mut archive, "SystemStructure.ssd", &origin)?;
        let ssd =
            parse_ssd(&xml).map_err(|e| e.context(format!("{origin}: SystemStructure.ssd")))?;
        let system_bindings =
            crate::facts::system_bindings(&xml).map_err(|e| e.context(origin.as_str()))?;
        Ok(Package {
            archive,
            ssd,
            path: path.to_owned(),
            system_bindings,
            single: false,
            replaced: Vec::new(),
            originals: BTreeMap::new(),
        })
    }

    /// [`Package::open`] with the components of `replacements` replaced.
    pub fn open_replaced(
        path: &Path,
        replacements: &[crate::replace::Replacement],
    ) -> Result<Package, Error> {
        let mut package = Package::open(path)?;
        for (i, r) in replacements.iter().enumerate() {
            if let Some(first) = replacements[..i]
                .iter()
                .find(|f| f.component == r.component)
            {
                return Err(Error::Parameter(format!(
                    "{} is replaced twice ({} and {}): give one",
                    r.component,
                    first.fmu.display(),
                    r.fmu.display()
                )));
            }
            package.replace(r)?;
        }
        Ok(package)
    }

    /// Replaces a component's FMU by the file `r.fmu` (read from there, under the source name
    /// [`crate::replace::Replacement::source`]); its interface is checked when the system is
    /// resolved ([`crate::system::System::resolve`]).
    pub fn replace(&mut self, r: &crate::replace::Replacement) -> Result<(), Error> {
        r.check(&self.ssd)?;
        for c in self
            .ssd
            .components
            .iter_mut()
            .filter(|c| c.name == r.component)
        {
            let original = std::mem::replace(&mut c.source, r.source());
            self.originals.entry(c.name.clone()).or_insert(original);
        }
        self.replaced.retain(|old| old.component != r.component);
        self.replaced.push(r.clone());
        Ok(())
    }

    fn single(path: &Path) -> Result<Package, Error> {
        let file = std::fs::File::open(path).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })?;
        let md = crate::unpack::model_description_of(&file, &path.display().to_string())?;
        let archive = zip::ZipArchive::new(file)
            .map_err(|e| Error::Package(format!("{}: not an FMU archive ({e})", path.display())))?;
        let experiment = md.default_experiment.clone().unwrap_or_default();
        let ssd = Ssd {
            name: md.model_identifier.clone(),
            description: md.description.clone(),
            components: vec![Component {
                name: md.model_identifier.clone(),
                source: path.display().to_string(),
                ..Component::default()
            }],
            start_time: experiment.start_time.unwrap_or(0.0),
            stop_time: experiment.stop_time,
            step: experiment.step_size,
            ..Ssd::default()
        };
        Ok(Package {
            archive,
            ssd,
            path: path.to_owned(),
            system_bindings: Vec::new(),
            single: true,
            replaced: Vec::new(),
            originals: BTreeMap::new(),
        })
    }

    /// The mapping of the facts to the components' parameters (empty if the package has none).
    pub fn mapping(&mut self) -> Result<crate::facts::Mapping, Error> {
        let bindings = self.system_bindings.clone();
        crate::facts::mapping_of(&bindings, |file| {
            String::from_utf8(self.read(file)?).map_err(|e| Error::Package(format!("{file}: {e}")))
        })
    }

    /// The package's file `name` (a path inside it; a replaced component's FMU from its own
    /// file): one missing or over the size limit is an [`Error::Package`], a file that cannot
    /// be read an [`Error::Io`].
    pub fn read(&mut self, name: &str) -> Result<Vec<u8>, Error> {
        let file = |path: &Path| {
            std::fs::read(path).map_err(|source| Error::Io {
                path: path.to_owned(),
                source,
            })
        };
        if let Some(r) = self.replaced.iter().find(|r| r.source() == name) {
            return file(&r.fmu);
        }
        if self.single {
            // a single FMU has no other files: its one source is read whole
            return match self.ssd.components.first() {
                Some(c) if c.source == name => file(&self.path),
                _ => Err(Error::Package(format!(
                    "{}: a single FMU has no {name}",
                    self.path.display()
                ))),
            };
        }
        crate::unpack::read_entry(
            &mut self.archive,
            name,
            &self.path.display().to_string(),
            crate::unpack::MAX_UNPACKED_BYTES,
        )
    }

    /// Each component's name and model description, read from its FMU in the package, in the
    /// SSD's order.
    pub fn model_descriptions(&mut self) -> Result<Vec<(String, ModelDescription)>, Error> {
        let mut out = Vec::new();
        for c in self.ssd.components.clone() {
            let fmu = std::io::Cursor::new(self.read(&c.source)?);
            let origin = self.origin(&c);
            let md = crate::unpack::model_description_of(fmu, &origin)?;
            out.push((c.name, md));
        }
        Ok(out)
    }

    /// What an error names a component's FMU by: `component: source` in the package, or the
    /// user's file that replaces it.
    pub fn origin(&self, c: &Component) -> String {
        match self.replaced.iter().find(|r| r.component == c.name) {
            Some(r) => format!("{}: {}", c.name, r.fmu.display()),
            None => format!("{}: {}", c.name, c.source),
        }
    }

    /// The names of the package's files, in the archive's order.
    pub fn entry_names(&self) -> Vec<String> {
        self.archive
            .file_names()
            .filter_map(|n| Some(n.ok()?.to_string()))
            .collect()
    }

    /// Names of the parameter sets the package carries (`resources/<set>/`).
    pub fn parameter_sets(&self) -> Vec<String> {
        if self.single {
            return Vec::new();
        }
        let mut sets: Vec<String> = self
            .archive
            .file_names()
            .filter_map(|n| {
                n.ok()?
                    .strip_prefix("resources/")?
                    .split_once('/')
                    .map(|(set, _)| set.to_owned())
            })
            .collect();
        sets.sort();
        sets.dedup();
        sets
    }

    /// Refuses a parameter set the package does not carry ([`Error::Parameter`]), with the
    /// nearest names and the sets it has.
    pub fn check_parameter_set(&self, set: &str) -> Result<(), Error> {
        let sets = self.parameter_sets();
        if sets.iter().any(|s| s == set) {
            return Ok(());
        }
        Err(Error::Parameter(format!(
            "the package has no parameter set {set}{} (it has: {})",
            crate::names::did_you_mean(set, sets.iter().map(String::as_str)),
            sets.join(", ")
        )))
    }

    /// The set the components' parameter files are bound to (`resources/<set>/...`), if they
    /// are all of one.
    pub fn bound_parameter_set(&self) -> Option<String> {
        let mut sets = self.ssd.components.iter().flat_map(|c| {
            c.parameter_files.iter().map(|f| {
                f.strip_prefix("resources/")
                    .and_then(|f| f.split_once('/'))
                    .map(|(set, _)| set)
            })
        });
        let first = sets.next()??;
        sets.all(|s| s == Some(first)).then(|| first.to_owned())
    }
}
