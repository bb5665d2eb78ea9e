//! `vifs docs`: the book's committed generated pages are what the command writes today from the
//! model descriptions, the parameter sets and the clap definitions, and they say what those say.

mod common;

use std::path::{Path, PathBuf};

use common::{root, vifs};

/// The pages `vifs docs` writes into a fresh folder, by their path inside it.
fn generated() -> (tempfile::TempDir, Vec<PathBuf>) {
    let out = tempfile::Builder::new()
        .prefix("vifs-docs-")
        .tempdir()
        .unwrap();
    let (ok, stdout, stderr) = vifs(&["docs", "--out", out.path().to_str().unwrap()]);
    assert!(ok, "vifs docs failed: {stderr}");
    let pages = stdout
        .lines()
        .map(|line| Path::new(line).strip_prefix(out.path()).unwrap().to_owned())
        .collect();
    (out, pages)
}

#[test]
fn the_committed_generated_pages_are_current() {
    let (out, pages) = generated();
    let docs = root().join("docs");
    assert!(pages.len() >= 8, "{pages:?}");
    let mut stale = Vec::new();
    for page in &pages {
        let fresh = std::fs::read_to_string(out.path().join(page)).unwrap();
        if std::fs::read_to_string(docs.join(page)).ok().as_deref() != Some(fresh.as_str()) {
            stale.push(format!("docs/{}", page.display()));
        }
    }
    // a unit page whose unit is gone is stale too
    for entry in std::fs::read_dir(docs.join(vifs_cli::docs::UNITS_FOLDER)).unwrap() {
        let name = Path::new(vifs_cli::docs::UNITS_FOLDER).join(entry.unwrap().file_name());
        if !pages.contains(&name) {
            stale.push(format!("docs/{} (no such unit)", name.display()));
        }
    }
    assert!(
        stale.is_empty(),
        "generated pages differ from what `vifs docs` writes today; run `target/release/vifs docs` \
         (after `cargo build --release -p vifs-cli`) and commit them:\n{}",
        stale.join("\n")
    );
}

#[test]
fn a_unit_page_states_the_model_description_and_the_sets() {
    let (out, _) = generated();
    let page = std::fs::read_to_string(out.path().join("units/BodyDynamics.md")).unwrap();
    // a parameter with its unit, start value and range, as BodyDynamics.xml states them
    let md = vifs_modeldescription::parse(
        &std::fs::read_to_string(root().join("modeldescriptions/BodyDynamics.xml")).unwrap(),
    )
    .unwrap();
    let mass = md.variable("mass").unwrap();
    assert_eq!(
        (mass.min, mass.max),
        (Some(1e-8), Some(10.0)),
        "BodyDynamics.xml changed"
    );
    let row = format!(
        "| `mass` | Real | kg | {} | 1e-8 to 10 |",
        mass.start.as_deref().unwrap()
    );
    assert!(page.contains(&row), "no row {row} in\n{page}");
    // the MFI's mass through the fact insect.mass, with the source written beside it in MFI.ssv
    assert!(
        page.contains(
            "| `mass` | MFI | 1e-4 kg | `insect.mass` | 100 mg, the MFI target (Deng et al. 2006) |"
        ),
        "{page}"
    );
    // what a system fixes
    assert!(page.contains("| tethered | `tethered` | true |"), "{page}");
}

#[test]
fn the_cli_page_lists_every_command_and_option() {
    let (out, _) = generated();
    let page = std::fs::read_to_string(out.path().join(vifs_cli::docs::CLI_PAGE)).unwrap();
    for command in [
        "package",
        "simulate",
        "sweep",
        "animate",
        "plot",
        "linearize",
        "info",
        "docs",
    ] {
        assert!(
            page.contains(&format!("\n## vifs {command}\n")),
            "vifs {command}"
        );
    }
    for option in [
        "`--parameter-set <PARAMETER_SET>`",
        "`--hold-inputs`",
        "`--output-interval <N>`",
    ] {
        assert!(page.contains(option), "{option} in\n{page}");
    }
    // a default value, and a flag without a value or a default
    assert!(
        page.contains("| `--max-steps <MAX_STEPS>` | `100000000` |"),
        "{page}"
    );
    assert!(page.contains("| `--native` |  |"), "{page}");
}
