//! The packaging pipeline: what an FMU archive holds, that the same sources give the same
//! bytes, and that prebuilt libraries of other platforms are merged in (and checked).

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};

use common::*;
use vifs_cli::package::{Binaries, Build};

fn entry_names(fmu: &Path) -> Vec<String> {
    let archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    archive
        .file_names()
        .map(|n| n.unwrap().into_owned())
        .collect()
}

fn entry_text(fmu: &Path, name: &str) -> String {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut text = String::new();
    archive
        .by_name(name)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    text
}

/// Where `vifs package` (the portable build, which scripts/test runs) left the libraries.
fn packaged_libraries(root: &Path) -> Binaries {
    Build::Portable
        .binaries(&vifs_cli::package::target_dir(root).unwrap())
        .unwrap()
}

#[test]
fn packaging_is_reproducible_and_complete() {
    let root = vifs_cli::package::workspace_root().unwrap();
    let units = vifs_cli::package::units(&root).unwrap();
    assert!(units.iter().any(|u| u.name == "Aerodynamics"));
    let libraries = [packaged_libraries(&root)];
    let out = root.join("target/test-output/packaging");
    let work = out.join("references");
    std::fs::create_dir_all(&work).unwrap();
    for unit in &units {
        // the references run the packaged systems and the FMU: the same results again
        let reference =
            vifs_cli::reference::reference(&fmu(&unit.name), &root.join("target/ssp"), &work)
                .unwrap();
        let write = |dir: &str| {
            vifs_cli::package::write_fmu_with(unit, &libraries, &out.join(dir), Some(&reference))
                .unwrap()
        };
        let a = write("a");
        std::thread::sleep(std::time::Duration::from_millis(1100)); // a clock in the archive would show
        let b = write("b");
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{}",
            unit.name
        );
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(fmu(&unit.name)).unwrap(),
            "target/fmu is up to date"
        );
        let mut names = vec![
            "modelDescription.xml".to_owned(),
            format!("binaries/linux64/{}.so", unit.name),
            "documentation/index.html".to_owned(),
            format!("documentation/{}_ref.csv", unit.name),
        ];
        if unit.name != "Wind" {
            names.push(format!("documentation/{}_in.csv", unit.name));
        }
        names.push(format!("documentation/{}_ref.opt", unit.name));
        assert_eq!(entry_names(&a), names);
        let html = entry_text(&a, "documentation/index.html");
        let md = vifs_master::unpack::read_model_description(&a).unwrap();
        for v in &md.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", v.name)),
                "{} undocumented",
                v.name
            );
        }
        assert!(html.contains("positive pitch is nose down"));
        assert!(
            html.contains("Binaries for: linux64 (glibc 2."),
            "{}",
            unit.name
        );
    }
}

/// A folder of fake darwin64 libraries, as cargo names them on macOS (`lib<Unit>.dylib`): the
/// 64-bit Mach-O magic and nothing else. Real ones come from the release workflow.
fn fake_darwin_libraries(dir: &Path, identifiers: &[&str]) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    for id in identifiers {
        let mut mach_o = vec![0xcf, 0xfa, 0xed, 0xfe, 0x07, 0x00, 0x00, 0x01];
        mach_o.extend(id.bytes());
        mach_o.resize(64, 0);
        std::fs::write(dir.join(format!("lib{id}.dylib")), mach_o).unwrap();
    }
    dir.to_owned()
}

/// The workspace and its Wind unit, the smallest.
fn wind() -> (PathBuf, vifs_cli::package::Unit) {
    let root = vifs_cli::package::workspace_root().unwrap();
    let units = vifs_cli::package::units(&root).unwrap();
    let wind = units.into_iter().find(|u| u.name == "Wind").unwrap();
    (root, wind)
}

#[test]
fn prebuilt_libraries_of_another_platform_are_merged() {
    let (root, wind) = wind();
    let out = root.join("target/test-output/packaging-merge");
    let darwin = fake_darwin_libraries(&out.join("darwin"), &["Wind"]);
    let binaries = [
        Binaries::parse(&format!("darwin64={}", darwin.display())).unwrap(),
        packaged_libraries(&root),
    ];
    let path = vifs_cli::package::write_fmu(&wind, &binaries, &out.join("fmu")).unwrap();
    assert_eq!(
        entry_names(&path),
        [
            "modelDescription.xml",
            "binaries/darwin64/Wind.dylib",
            "binaries/linux64/Wind.so",
            "documentation/index.html"
        ]
    );
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let mut merged = Vec::new();
    archive
        .by_name("binaries/darwin64/Wind.dylib")
        .unwrap()
        .read_to_end(&mut merged)
        .unwrap();
    assert_eq!(merged, std::fs::read(darwin.join("libWind.dylib")).unwrap());

    let html = entry_text(&path, "documentation/index.html");
    assert!(
        html.contains("Binaries for: darwin64, linux64 (glibc 2."),
        "{html}"
    );
    let md = vifs_master::unpack::read_model_description(&path).unwrap();
    let platforms = vifs_cli::info::platforms(&path, &md).unwrap();
    assert_eq!(platforms.len(), 2);
    assert_eq!(platforms[0], "darwin64");
    assert!(
        platforms[1].starts_with("linux64 (glibc 2."),
        "{platforms:?}"
    );
    assert!(vifs_cli::info::describe(&md, &platforms).contains("binaries: darwin64, linux64"));
    // The merged FMU still runs: the host picks its own platform's library.
    let instance = Unit::from_path(path).ready("merged", Some(0.01));
    fmi::fmi2::instance::CoSimulation::do_step(&instance, 0.0, 0.01, true).unwrap();
}

#[test]
fn prebuilt_libraries_are_checked() {
    let (root, wind) = wind();
    let out = root.join("target/test-output/packaging-refused");
    let linux = packaged_libraries(&root);
    let write = |binaries: &[Binaries]| {
        vifs_cli::package::write_fmu(&wind, binaries, &out.join("fmu")).unwrap_err()
    };
    // Linux libraries passed off as macOS ones: the format gives them away.
    let as_darwin = Binaries {
        platform: vifs_cli::binaries::Platform::named("darwin64").unwrap(),
        dir: out.join("elf"),
    };
    std::fs::create_dir_all(&as_darwin.dir).unwrap();
    std::fs::copy(
        linux.dir.join("libWind.so"),
        as_darwin.dir.join("Wind.dylib"),
    )
    .unwrap();
    let e = write(&[linux.clone(), as_darwin]);
    assert!(e.contains("is not a darwin64 library"), "{e}");
    // A folder without the unit's library, and a platform given twice.
    let empty = Binaries::parse(&format!("win64={}", out.join("none").display())).unwrap();
    let e = write(&[linux.clone(), empty]);
    assert!(e.contains("no win64 library Wind.dll"), "{e}");
    let e = write(&[linux.clone(), linux]);
    assert!(e.contains("two sets of linux64 binaries"), "{e}");
    for spec in ["win64", "amiga=dir", "darwin128=dir"] {
        assert!(Binaries::parse(spec).is_err(), "{spec}");
    }
}

/// An FMU's documentation is all its user has: it cites no document of this repository, and names
/// the sources of the works it cites.
#[test]
fn each_fmu_documentation_stands_on_its_own() {
    let root = vifs_cli::package::workspace_root().unwrap();
    for unit in vifs_cli::package::units(&root).unwrap() {
        let path = unit.dir.join("documentation.html");
        let html = std::fs::read_to_string(&path).unwrap();
        for project_document in ["REFERENCE", "INTERFACES", "README", "STYLE.md", "§"] {
            assert!(
                !html.contains(project_document),
                "{}: cites {project_document}",
                path.display()
            );
        }
        let cites = html.contains(" et al.") || html.contains(" &amp; ");
        assert!(
            !cites || html.contains("<h2>Sources</h2>"),
            "{}: cites works without a list of sources",
            path.display()
        );
    }
}

#[test]
fn the_units_are_the_workspace_libraries_under_fmus() {
    let root = vifs_cli::package::workspace_root().unwrap();
    let units = vifs_cli::package::units(&root).unwrap();
    let names: Vec<&str> = units.iter().map(|u| u.name.as_str()).collect();
    let mut xmls: Vec<String> = std::fs::read_dir(root.join("modeldescriptions"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    xmls.sort();
    assert_eq!(names, xmls, "one unit per modelDescription");
    for unit in &units {
        assert!(unit.model_description.is_file(), "{}", unit.name);
        assert_eq!(unit.dir.file_name().unwrap(), unit.name.as_str());
        // the package cargo builds with `-p`, as its manifest names it
        let manifest = std::fs::read_to_string(unit.dir.join("Cargo.toml")).unwrap();
        assert!(
            manifest.contains(&format!("name = \"{}\"", unit.package)),
            "{}: {}",
            unit.name,
            unit.package
        );
    }
}
