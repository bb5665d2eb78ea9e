//! `vifs animate`: a run as a glTF animation, and as one offline page that plays it.

use std::io::Write;
use std::path::PathBuf;

use vifs_master::format::quantity;
use vifs_master::system::{Choice, System};

use super::{positive, system};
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
    /// The parameter set the run used (default: the package's).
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
        Some(package) => animate::geometry(&System::open(
            package,
            &Choice::set(args.parameter_set.clone()),
        )?)?,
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
