//! Each packaged FMU's GUID is the fingerprint of its modelDescription (build.rs refuses any
//! other), checked here by an independent implementation of the rule (tests/masters/guid.py:
//! Python's XML parser and hashlib); each library instantiates under it (and under no other:
//! tests/robustness.rs).

mod common;

use std::process::Command;

use common::*;
use fmi::traits::FmiImport;

#[test]
fn each_guid_is_its_model_descriptions_fingerprint() {
    let fmus = all_fmus();
    assert_eq!(fmus.len(), 8, "{fmus:?}");
    let out = Command::new(python())
        .arg(root().join("tests/masters/guid.py"))
        .args(&fmus)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let derived = String::from_utf8(out.stdout).unwrap();
    let derived: Vec<&str> = derived.lines().collect();
    assert_eq!(derived.len(), fmus.len());
    let mut guids = Vec::new();
    for (path, derived) in fmus.iter().zip(derived) {
        let unit = Unit::from_path(path.clone());
        let guid = unit.import.model_description().guid.clone();
        assert_eq!(guid, derived, "{}", path.display());
        unit.instantiate(&format!(
            "guid-{}",
            unit.import.model_description().model_name
        ));
        guids.push(guid);
    }
    guids.sort();
    guids.dedup();
    assert_eq!(guids.len(), fmus.len(), "two units share a GUID");
}
