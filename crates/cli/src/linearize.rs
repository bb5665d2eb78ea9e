//! `vifs linearize`: the hover trim and the linear model of the wingbeat-averaged insect of a
//! package's parameter set. The math is `vifs_physics::linearize`; here the package's values, as
//! `vifs_master::system` resolves them for a run, become its physics: the `aero`
//! component's wings, the `body` component's rigid body, the `wings` component's wingbeat (the
//! kinematic actuator: the wings follow the commands).

use std::path::Path;

use vifs_physics::aero::BladeElementModel;
use vifs_physics::body::RigidBody;
use vifs_physics::control::Commands;
use vifs_physics::linearize::{
    FlappingInsect, INPUT_NAMES, INPUT_UNITS, LinearModel, STATE_NAMES, STATE_UNITS, StateVector,
    Trim, against_flapping,
};
use vifs_physics::thorax::Thorax;
use vifs_physics::wingbeat::{WingCommand, WingbeatCommand};

use vifs_master::format::significant;
use vifs_master::system::{Choice, Component, System};
use vifs_physics::parameters::Parameters;

/// The component `name` of a flight system, or why linearize cannot go on without it.
fn component<'a>(system: &'a System, name: &str) -> Result<&'a Component, String> {
    system.component(name).ok_or_else(|| {
        format!(
            "the package has no component {name}: linearize needs the aero, body and wings \
             components of a flight system (free_flight, hover, solar_hover, tethered, tunnel)"
        )
    })
}

/// The nominal wingbeat the `wings` component is given.
fn wingbeat(wings: &Component) -> Result<WingbeatCommand, String> {
    let wing = |side: &str| -> Result<WingCommand, String> {
        let r = |n: &str| wings.real(&format!("cmd.{side}.{n}"));
        Ok(WingCommand {
            stroke_amplitude: r("stroke_amplitude")?,
            stroke_offset: r("stroke_offset")?,
            split_cycle: r("split_cycle")?,
            angle_of_attack: r("angle_of_attack")?,
            rotation_timing: r("rotation_timing")?,
        })
    };
    Ok(WingbeatCommand {
        frequency: wings.real("cmd.frequency")?,
        wings: [wing("left")?, wing("right")?],
    })
}

/// The electromechanical drive of the `wings` component, or why it has none.
pub fn thorax(system: &System) -> Result<Thorax, String> {
    Thorax::from_parameters(component(system, "wings")?)
}

/// The hover trim of the system's wingbeat-averaged insect from its wingbeat and the body's
/// initial pitch.
pub fn trim(system: &System) -> Result<(FlappingInsect, Trim), String> {
    let insect = insect(system)?;
    let start = Commands {
        amplitude: insect.nominal.wings[0].stroke_amplitude,
        differential_amplitude: 0.0,
        offset: 0.0,
        split_cycle: 0.0,
    };
    let trim = insect.trim(start, component(system, "body")?.real("initial.pitch")?)?;
    Ok((insect, trim))
}

/// The wingbeat-averaged insect of the `aero`, `body` and `wings` components, built by the
/// constructors the units build theirs with.
pub fn insect(system: &System) -> Result<FlappingInsect, String> {
    let wings = component(system, "wings")?;
    Ok(FlappingInsect {
        wings: BladeElementModel::from_parameters(component(system, "aero")?)?,
        body: RigidBody::from_parameters(component(system, "body")?)?,
        nominal: wingbeat(wings)?,
        rotation_duration: wings.real("rotation_duration")?,
    })
}

/// The trim from the package's wingbeat and the body's initial pitch, and the linear model there.
pub fn linearize(
    package: &Path,
    set: Option<&str>,
) -> Result<(FlappingInsect, LinearModel), String> {
    let system = System::open(package, &Choice::set(set.map(str::to_owned)))?;
    let (insect, trim) = trim(&system)?;
    let model = insect.linearize(&trim)?;
    Ok((insect, model))
}

/// The size of a typical deviation of each state, to say which states carry a mode: a body
/// length of position, a tenth of it per wingbeat period... kept simple: 1 mm, 0.1 m/s, 0.1 rad,
/// 10 rad/s.
fn typical() -> StateVector {
    StateVector::from_column_slice(&[
        1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 10.0, 10.0, 10.0,
    ])
}

/// The printed report: trim, A, B, and the modes.
pub fn report(model: &LinearModel, flapping: Option<&[(f64, f64)]>) -> String {
    let t = &model.trim;
    let (roll, pitch, yaw) = t.attitude.euler_angles();
    let mut out = format!(
        "hover trim (wingbeat-averaged, second order): stroke amplitude {} deg, offset {} deg, \
         body roll {} pitch {} yaw {} deg; wingbeat period {} ms\n",
        significant(t.commands.amplitude.to_degrees(), 4),
        significant(t.commands.offset.to_degrees(), 3),
        significant(roll.to_degrees(), 3),
        significant(pitch.to_degrees(), 4),
        significant(yaw.to_degrees(), 3),
        significant(model.period * 1e3, 4),
    );
    out += "\nx_dot = A x + B u; x, u deviations from the trim\n";
    out += &matrix_text("A", model.a.as_slice(), STATE_NAMES.len(), &STATE_NAMES);
    out += &matrix_text("B", model.b.as_slice(), INPUT_NAMES.len(), &INPUT_NAMES);
    out += "\nmodes (eigenvalues of A):\n";
    for (i, mode) in model.modes().iter().enumerate() {
        let l = mode.eigenvalue;
        let mut line = format!("  {:>10} {:+.4}i /s", significant(l.re, 4), l.im);
        if l.norm() < 1e-6 {
            line += "  neutral";
        } else {
            line += &format!(
                "  {} time constant {} s",
                if mode.unstable() {
                    "UNSTABLE"
                } else {
                    "stable  "
                },
                significant(mode.time_constant(), 3)
            );
            if let Some(p) = mode.period() {
                line += &format!(", period {} s", significant(p, 3));
            }
        }
        line += &format!("; carried by {}", mode.carried_by(&typical()).join(", "));
        if let Some(f) = flapping {
            line += &format!("; full flapping {:.4}{:+.4}i", f[i].0, f[i].1);
        }
        out += &line;
        out += "\n";
    }
    out
}

/// Column-major `data` of a matrix with `rows` rows, rows labelled by the states; each column
/// as wide as its full name or its numbers.
fn matrix_text(name: &str, data: &[f64], _rows: usize, columns: &[&str]) -> String {
    let rows = STATE_NAMES.len();
    let label = STATE_NAMES.iter().map(|s| s.len()).max().unwrap_or(0);
    let widths: Vec<usize> = columns.iter().map(|c| c.len().max(12)).collect();
    let mut out = format!("{name} (rows: d/dt of {}):\n", STATE_NAMES.join(", "));
    out += &format!("{:>label$}", "");
    for (c, w) in columns.iter().zip(&widths) {
        out += &format!(" {c:>w$}");
    }
    out += "\n";
    for i in 0..rows {
        out += &format!("{:>label$}", STATE_NAMES[i]);
        for (j, w) in widths.iter().enumerate() {
            out += &format!(" {:>w$.5e}", data[i + j * rows]);
        }
        out += "\n";
    }
    out
}

fn csv(data: &[f64], columns: &[&str], units: &[&str]) -> String {
    let rows = STATE_NAMES.len();
    let mut out = String::from("\"\"");
    for (c, u) in columns.iter().zip(units) {
        out += &format!(",\"{c} [{u}]\"");
    }
    out += "\n";
    for i in 0..rows {
        out += &format!("\"d/dt {} [{}/s]\"", STATE_NAMES[i], STATE_UNITS[i]);
        for j in 0..columns.len() {
            out += &format!(",{:e}", data[i + j * rows]);
        }
        out += "\n";
    }
    out
}

/// Writes `A.csv`, `B.csv` and `linear_model.json` into `folder`.
pub fn write(model: &LinearModel, set: &str, folder: &Path) -> Result<(), String> {
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let put = |name: &str, text: String| {
        let path = folder.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    put("A.csv", csv(model.a.as_slice(), &STATE_NAMES, &STATE_UNITS))?;
    put("B.csv", csv(model.b.as_slice(), &INPUT_NAMES, &INPUT_UNITS))?;
    let rows = |data: &[f64], columns: usize| -> Vec<Vec<f64>> {
        (0..STATE_NAMES.len())
            .map(|i| {
                (0..columns)
                    .map(|j| data[i + j * STATE_NAMES.len()])
                    .collect()
            })
            .collect()
    };
    let t = &model.trim;
    let (roll, pitch, yaw) = t.attitude.euler_angles();
    let modes: Vec<serde_json::Value> = model
        .modes()
        .iter()
        .map(|m| {
            serde_json::json!({
                "eigenvalue": [m.eigenvalue.re, m.eigenvalue.im],
                "unstable": m.unstable(),
                "time_constant": (m.eigenvalue.norm() > 1e-6).then(|| m.time_constant()),
                "period": m.period(),
                "carried_by": m.carried_by(&typical()),
            })
        })
        .collect();
    let json = serde_json::json!({
        "parameter_set": set,
        "wingbeat_period": model.period,
        "trim": {
            "amplitude": t.commands.amplitude,
            "differential_amplitude": t.commands.differential_amplitude,
            "offset": t.commands.offset,
            "split_cycle": t.commands.split_cycle,
            "roll": roll, "pitch": pitch, "yaw": yaw,
        },
        "states": STATE_NAMES, "state_units": STATE_UNITS,
        "inputs": INPUT_NAMES, "input_units": INPUT_UNITS,
        "A": rows(model.a.as_slice(), STATE_NAMES.len()),
        "B": rows(model.b.as_slice(), INPUT_NAMES.len()),
        "modes": modes,
    });
    put(
        "linear_model.json",
        serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?,
    )
}

/// The eigenvalues of full flapping paired with A's (see `against_flapping`), in the order of
/// `model.modes()`.
pub fn check(insect: &FlappingInsect, model: &LinearModel) -> Result<Vec<(f64, f64)>, String> {
    Ok(against_flapping(insect, model, 1)?
        .into_iter()
        .map(|(_, f)| (f.re, f.im))
        .collect())
}
