//! The packaging pipeline: what an FMU archive holds, and that the same sources give the same
//! bytes.

mod common;

use std::io::Read;

use common::*;

#[test]
fn packaging_is_reproducible_and_complete() {
    let root = vifs_cli::package::workspace_root();
    let units = vifs_cli::package::units(&root).unwrap();
    assert!(units.iter().any(|u| u.name == "Aerodynamics"));
    let libraries = root.join("target/release");
    let out = root.join("target/test-output/packaging");
    for unit in &units {
        let a = vifs_cli::package::write_fmu(unit, &libraries, &out.join("a")).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100)); // a clock in the archive would show
        let b = vifs_cli::package::write_fmu(unit, &libraries, &out.join("b")).unwrap();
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

        let mut archive = zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
        let names: Vec<String> = (0..archive.len())
            .map(|k| archive.by_index(k).unwrap().name().unwrap().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                &format!("binaries/linux64/{}.so", unit.name),
                "documentation/index.html"
            ]
        );
        let mut html = String::new();
        archive
            .by_name("documentation/index.html")
            .unwrap()
            .read_to_string(&mut html)
            .unwrap();
        let md = vifs_cli::info::read_model_description(&a).unwrap();
        for v in &md.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", v.name)),
                "{} undocumented",
                v.name
            );
        }
        assert!(html.contains("positive pitch is nose down"));
    }
}
