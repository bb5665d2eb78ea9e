//! `vifs animate`: a run as a glTF animation, and as one offline page that plays it.

use std::io::Write;
use std::path::PathBuf;

use vifs_master::format::quantity;
use vifs_master::system::{Choice, System};
use vifs_master::table::Results;

use super::{eprintln_quietly, positive, system};
use crate::animate::{self, MAX_ARROW_SCALE};
use crate::exit::Failure;

/// Write a glTF 2.0 animation (.glb) of a run: the insect, its flapping wings, force arrows,
/// walls.
#[derive(clap::Args)]
pub struct Args {
    /// Results of `vifs simulate` (CSV).
    csv: PathBuf,
    /// The package that made them (a system's name or an .ssp file), for the insect's geometry
    /// and the tunnel (default: the MFI with the units' defaults, no walls).
    #[arg(long, value_parser = system)]
    package: Option<PathBuf>,
    /// The parameter set the run used (default: the package's); a run whose controller flapped
    /// at another frequency than this set's is warned of, as another insect's.
    #[arg(long)]
    parameter_set: Option<String>,
    /// Force arrow length per newton [m/N] (default 10: 1 mN is 10 mm), at most 1e4.
    #[arg(long, default_value_t = 10.0, value_parser = arrow_scale)]
    arrow_scale: f64,
    /// The animation, binary glTF 2.0 (a .glb name).
    #[arg(long, default_value = "flight.glb", value_parser = glb_name)]
    output: PathBuf,
    /// Also write one offline HTML page that plays the flight (the viewer with the .glb
    /// inside it: open it in a browser, nothing is fetched).
    #[arg(long, value_name = "PAGE")]
    html: Option<PathBuf>,
    /// The viewer page to put the flight in (default: the wheel's, or target/viewer/viewer.html
    /// of this workspace, from `node viewer/build.mjs`).
    #[arg(long, requires = "html")]
    viewer: Option<PathBuf>,
}

/// A warning where the results flap at another frequency than the system's FlightController
/// commands with the set drawn: the run flew another insect (parameter set) than the one drawn,
/// whose wings and body would be drawn on its motion. Runs without the controller's commands
/// in their results are not checked.
fn another_insect(system: &System, results: &Results, set: Option<&str>) -> Option<String> {
    let controller = system.unit("FlightController")?;
    let flown = *results
        .get(&format!("{}.cmd.frequency", controller.name))?
        .first()?;
    let drawn = controller.number("wingbeat.frequency").ok()?;
    ((flown - drawn).abs() > 1e-9 * drawn.abs()).then(|| {
        format!(
            "warning: the run flapped at {}, the insect drawn ({}) at {}: it flew another \
             insect; give the run's --parameter-set to draw it",
            quantity(flown, "Hz"),
            set.map_or("the package's default set".into(), |s| format!(
                "the set {s}"
            )),
            quantity(drawn, "Hz"),
        )
    })
}

/// A .glb name: the animation is binary glTF, which a .gltf name (JSON glTF) would misname.
fn glb_name(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    match path.extension() {
        Some(e) if e.eq_ignore_ascii_case("glb") => Ok(path),
        _ => Err("the animation is binary glTF 2.0: give a name ending in .glb".into()),
    }
}

fn arrow_scale(text: &str) -> Result<f64, String> {
    let x = positive(text)?;
    if x > MAX_ARROW_SCALE {
        return Err(format!("more than {MAX_ARROW_SCALE} m/N"));
    }
    Ok(x)
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let results = vifs_master::table::read_results(&args.csv)?;
    let geometry = match &args.package {
        Some(package) => {
            let system = System::open(package, &Choice::set(args.parameter_set.clone()))?;
            if let Some(warning) = another_insect(&system, &results, args.parameter_set.as_deref())
            {
                eprintln_quietly(&warning);
            }
            animate::geometry(&system)?
        }
        None => animate::default_geometry(&results)?,
    };
    let output = &args.output;
    let a = animate::write_glb(&results, &geometry, args.arrow_scale, output)?;
    writeln!(
        out,
        "{}: {} frames over {}, {} kB",
        output.display(),
        a.frames,
        quantity(a.duration, "s"),
        a.bytes / 1000
    )?;
    if let Some(page) = args.html {
        let glb = std::fs::read(output).map_err(|e| format!("{}: {e}", output.display()))?;
        let viewer = args.viewer.unwrap_or_else(animate::default_viewer);
        let bytes = animate::write_html(&viewer, &glb, &page)?;
        writeln!(
            out,
            "{}: the flight in one offline page, {} kB",
            page.display(),
            bytes / 1000
        )?;
    }
    Ok(())
}
