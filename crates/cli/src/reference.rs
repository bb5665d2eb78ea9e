//! Reference results of every unit in the FMI cross-check layout (FMI-CROSS-CHECK-RULES: per
//! model `<Model>_ref.csv`, `<Model>_in.csv` for a model with inputs, `<Model>_ref.opt` and a
//! README; CSV with double-quoted names, time first), from a run of the unit's own FMU.
//!
//! A unit with inputs is given those it receives in one of the systems (the `INPUTS_FROM`
//! table): the system runs in the project's master and its outputs of the names of the unit's
//! inputs, at each communication point of the unit's default experiment, become `_in.csv`. The
//! FMU then runs alone from its start values, as fmpy runs it with `--input-file`: at each
//! point the inputs of that point are set (the file holds a row at every point, so fmpy's
//! linear interpolation gives the same values), one step is taken with them held, and every
//! Real output is recorded.

use std::path::{Path, PathBuf};

use vifs_master::slave::Slave;
use vifs_master::ssp::{SYSTEMS, SystemSpec};
use vifs_master::table::{Column, Table};
use vifs_modeldescription::{Causality, ModelDescription, VarType};

/// The tool folder of the layout, `<platform>/<tool>/<version>`.
pub const TOOL: &str = "VIFS-FMI";

/// The system whose run gives each unit with inputs what it receives.
const INPUTS_FROM: &[(&str, &str)] = &[
    ("Aerodynamics", "tethered"),
    ("BodyDynamics", "free_flight"),
    ("FlightController", "hover"),
    ("PowerSupply", "solar_hover"),
    ("InertialSensors", "hover"),
    ("OpticFlow", "tunnel"),
    ("WingActuator", "hover"),
];

/// A unit's reference files, by name (`Aerodynamics_ref.csv`, ...), and the page section that
/// names them.
pub struct Reference {
    pub files: Vec<(String, Vec<u8>)>,
    pub section: String,
}

/// The default experiment's start, stop and step.
fn experiment(md: &ModelDescription) -> Result<(f64, f64, f64), String> {
    let de = md.default_experiment.as_ref();
    match de.map(|d| (d.start_time.unwrap_or(0.0), d.stop_time, d.step_size)) {
        Some((start, Some(stop), Some(step))) if stop > start && step > 0.0 => {
            Ok((start, stop, step))
        }
        _ => Err(format!(
            "{}: a reference needs a DefaultExperiment with stopTime and stepSize",
            md.model_name
        )),
    }
}

/// CSV in the cross-check form: double-quoted names, numbers in their shortest exact form.
fn csv(names: &[String], rows: &[Vec<f64>]) -> Vec<u8> {
    let mut out = names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for row in rows {
        let fields: Vec<String> = row.iter().map(|x| format!("{x:?}")).collect();
        out += &fields.join(",");
        out.push('\n');
    }
    out.into_bytes()
}

/// A unit's inputs along its default experiment.
#[derive(Default)]
struct Inputs {
    /// The system they were taken from.
    system: String,
    names: Vec<String>,
    /// A row per communication point, time first.
    rows: Vec<Vec<f64>>,
}

/// The run of the system `spec` (its package `ssp`) that feeds `unit`, recorded at the unit's
/// communication points `times`.
fn run_for(
    unit: &str,
    spec: &SystemSpec,
    ssp: &Path,
    work: &Path,
    times: &[f64],
) -> Result<Table, String> {
    let system = spec.name;
    let step = times[1] - times[0];
    let interval = (step / spec.step).round();
    if (interval * spec.step - step).abs() > 1e-9 * step {
        return Err(format!(
            "{unit}: its step {step} is not a multiple of {system}'s {}",
            spec.step
        ));
    }
    let output = work.join(format!("{system}-for-{unit}.csv"));
    let options = vifs_master::run::Options {
        stop_time: times.last().copied(),
        output: Some(output.clone()),
        output_interval: interval as usize,
        ..Default::default()
    };
    vifs_master::run::simulate(ssp, &options)
        .map_err(|e| format!("{unit}: the run of {system} for its inputs: {e}"))?;
    let table = Table::load(&output)?;
    if table.rows() < times.len() {
        return Err(format!("{unit}: {system} stopped before the stop time"));
    }
    Ok(table)
}

/// The unit's inputs along its default experiment, from the run of the system it is part of
/// (none for a unit without inputs).
fn inputs(
    md: &ModelDescription,
    ssp_dir: &Path,
    work: &Path,
    times: &[f64],
) -> Result<Option<Inputs>, String> {
    let unit = md.model_name.as_str();
    if !md.variables.iter().any(|v| v.causality == Causality::Input) {
        return Ok(None);
    }
    let &(_, system) = INPUTS_FROM
        .iter()
        .find(|(u, _)| *u == unit)
        .ok_or_else(|| format!("{unit} has inputs but no system to take them from"))?;
    let spec = SYSTEMS
        .iter()
        .find(|s| s.name == system)
        .expect("a shipped system");
    let (component, _) = spec
        .components
        .iter()
        .find(|c| c.1 == unit)
        .expect("a part");
    let table = run_for(
        unit,
        spec,
        &ssp_dir.join(format!("{system}.ssp")),
        work,
        times,
    )?;
    // connections are made by name: an input is fed by another component's output of its name;
    // one the system leaves unconnected keeps its start value (written too, so that fmpy finds
    // every input in the file)
    let mut names = Vec::new();
    let mut columns = Vec::new();
    for v in md
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
    {
        let source = table.names.iter().zip(&table.columns).find(|(n, _)| {
            n.split_once('.')
                .is_some_and(|(c, name)| c != *component && name == v.name)
        });
        let column = match (source, &v.start) {
            (Some((_, Column::Float(values))), _) => values.clone(),
            (_, Some(start)) => {
                let start: f64 = start
                    .parse()
                    .map_err(|_| format!("{unit}.{}: start {start} is not a number", v.name))?;
                vec![start; times.len()]
            }
            _ => {
                return Err(format!(
                    "{unit}.{}: neither fed in {system} nor started",
                    v.name
                ));
            }
        };
        names.push(v.name.clone());
        columns.push(column);
    }
    let rows = (0..times.len())
        .map(|k| {
            std::iter::once(times[k])
                .chain(columns.iter().map(|c| c[k]))
                .collect()
        })
        .collect();
    Ok(Some(Inputs {
        system: system.to_owned(),
        names,
        rows,
    }))
}

/// Runs `fmu` alone over its default experiment with `inputs` applied at each communication
/// point; returns the Real outputs' names (time first) and a row per point.
fn run_alone(
    fmu: &Path,
    md: &ModelDescription,
    work: &Path,
    times: &[f64],
    inputs: &Inputs,
) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let origin = fmu.display().to_string();
    let file = std::fs::File::open(fmu).map_err(|e| format!("{origin}: {e}"))?;
    let (import, _) = vifs_master::run::import_fmu(
        file,
        &md.model_name,
        work,
        &origin,
        &mut vifs_master::unpack::Budget::new(vifs_master::unpack::MAX_UNPACKED_BYTES),
    )?;
    let mut slave = Slave::instantiate(&import, &md.model_name)?;
    let vr = |name: &String| {
        md.variables
            .iter()
            .find(|v| v.name == *name)
            .map(|v| v.value_reference)
            .expect("an input of the unit")
    };
    let input_vrs: Vec<u32> = inputs.names.iter().map(vr).collect();
    let outputs: Vec<_> = md
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .collect();
    let output_vrs: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
    let (start, stop) = (times[0], *times.last().unwrap());
    let set = |slave: &mut Slave, k: usize| match inputs.rows.get(k) {
        Some(row) => {
            let result = slave.set_real(&input_vrs, &row[1..]);
            slave.check(result, "fmi2SetReal").map(|_| ())
        }
        None => Ok(()),
    };
    let mut rows = Vec::with_capacity(times.len());
    let mut record = |slave: &mut Slave, t: f64| -> Result<(), String> {
        let mut values = vec![0.0; output_vrs.len()];
        let result = slave.get_real(&output_vrs, &mut values);
        slave.check(result, "fmi2GetReal")?;
        rows.push(std::iter::once(t).chain(values).collect());
        Ok(())
    };
    let result = slave.enter_initialization_mode(start, stop);
    slave.check(result, "fmi2EnterInitializationMode")?;
    set(&mut slave, 0)?;
    let result = slave.exit_initialization_mode();
    slave.check(result, "fmi2ExitInitializationMode")?;
    record(&mut slave, start)?;
    for k in 0..times.len() - 1 {
        set(&mut slave, k)?;
        let result = slave.do_step(times[k], times[k + 1] - times[k]);
        slave.check(result, "fmi2DoStep")?;
        record(&mut slave, times[k + 1])?;
    }
    let names = std::iter::once("time".to_owned())
        .chain(outputs.iter().map(|v| v.name.clone()))
        .collect();
    Ok((names, rows))
}

/// The reference files of the unit whose FMU is `fmu`; the systems it takes inputs from are
/// read from `ssp_dir`, and `work` holds what the runs write on the way.
pub fn reference(fmu: &Path, ssp_dir: &Path, work: &Path) -> Result<Reference, String> {
    let md = vifs_master::unpack::read_model_description(fmu)?;
    let unit = md.model_name.clone();
    let (start, stop, step) = experiment(&md)?;
    let n = ((stop - start) / step).round() as usize;
    let times: Vec<f64> = (0..=n).map(|k| start + k as f64 * step).collect();
    let inputs = inputs(&md, ssp_dir, work, &times)?;
    let (names, rows) = run_alone(
        fmu,
        &md,
        work,
        &times,
        inputs.as_ref().unwrap_or(&Inputs::default()),
    )?;
    let mut files = vec![(format!("{unit}_ref.csv"), csv(&names, &rows))];
    let input_file = format!("{unit}_in.csv");
    if let Some(inputs) = &inputs {
        let header: Vec<String> = std::iter::once("time".to_owned())
            .chain(inputs.names.iter().cloned())
            .collect();
        files.push((input_file.clone(), csv(&header, &inputs.rows)));
    }
    // RelTol: fmpy's reader wants it; a co-simulation unit steps at StepSize and has no tolerance
    let opt =
        format!("StartTime, {start:?}\nStopTime, {stop:?}\nStepSize, {step:?}\nRelTol, 0.0001\n");
    files.push((format!("{unit}_ref.opt"), opt.into_bytes()));
    let input_argument = match inputs {
        Some(_) => format!(" --input-file {input_file}"),
        None => String::new(),
    };
    let command = format!(
        "fmpy simulate {unit}.fmu --stop-time {stop:?} --output-interval {step:?}\
         {input_argument} --output-file out.csv"
    );
    let source = match &inputs {
        Some(Inputs { system, names, .. }) => format!(
            "the {} inputs of `{input_file}` (what the unit receives in the {system} system, \
             run by the project's master, at each communication point; each point's values are \
             set before the step from it and held over it)",
            names.len()
        ),
        None => "no inputs".to_owned(),
    };
    let readme = format!(
        "# {unit}: reference results\n\n\
         Tool: {TOOL} {version} (`vifs package`), FMI 2.0 co-simulation, linux64.\n\n\
         `{unit}_ref.csv`: every Real output of `{unit}.fmu` at each communication point of its \
         default experiment (`{unit}_ref.opt`: from {start:?} s to {stop:?} s by {step:?} s), run \
         alone from its start values by the project's master with {source}.\n\n\
         The same in fmpy:\n\n    {command}\n",
        version = md.version,
    );
    files.push(("README.md".to_owned(), readme.into_bytes()));
    let listed: Vec<String> = files
        .iter()
        .filter(|(name, _)| name != "README.md")
        .map(|(name, _)| format!("<code>{name}</code>"))
        .collect();
    let section = format!(
        "<h2>Reference results</h2>\n<p>In <code>documentation/</code>, in the FMI cross-check \
         layout: {}. <code>{unit}_ref.csv</code> holds every Real output at each communication \
         point of the default experiment, run with {}. To run it in fmpy, unpack the files \
         (<code>unzip -j {unit}.fmu 'documentation/{unit}_*'</code>) and run \
         <code>{command}</code>.</p>\n",
        listed.join(", "),
        source.replace('`', "")
    );
    Ok(Reference { files, section })
}

/// Writes the unit's folder of the cross-check layout under `out`
/// (`fmus/2.0/cs/linux64/<tool>/<version>/<Unit>/`, as fmpy's `validate_vendor_repo` reads it):
/// the FMU and its reference files.
pub fn write_layout(out: &Path, fmu: &Path, reference: &Reference) -> Result<PathBuf, String> {
    let md = vifs_master::unpack::read_model_description(fmu)?;
    let dir = out
        .join("fmus/2.0/cs/linux64")
        .join(TOOL)
        .join(&md.version)
        .join(&md.model_name);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let copy = dir.join(format!("{}.fmu", md.model_name));
    std::fs::copy(fmu, &copy).map_err(|e| format!("{}: {e}", copy.display()))?;
    for (name, data) in &reference.files {
        let path = dir.join(name);
        std::fs::write(&path, data).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(dir)
}
