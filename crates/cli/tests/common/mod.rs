//! What the CLI tests share: the workspace, its packages and running the `vifs` binary.

use std::path::PathBuf;
use std::process::Command;

pub fn root() -> PathBuf {
    vifs_cli::package::workspace_root().unwrap()
}

/// `target/ssp/<name>.ssp`, which `vifs package` writes.
#[allow(dead_code)] // not every test file runs packages
pub fn package(name: &str) -> PathBuf {
    let path = root().join("target/ssp").join(format!("{name}.ssp"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo run -p vifs-cli -- package` first",
        path.display()
    );
    path
}

/// Runs vifs; returns (success, stdout, stderr).
#[allow(dead_code)] // a test file that needs the exit status runs vifs itself
pub fn vifs(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vifs"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Copies the package `source` to `path`, every entry as it is but `entry`, which `edit` writes
/// (given its bytes) into the new archive: replaced, changed, made a link or left out.
#[allow(dead_code)] // not every test file edits packages
pub fn copy_editing(
    source: &std::path::Path,
    path: &std::path::Path,
    entry: &str,
    edit: impl Fn(&mut zip::ZipWriter<std::fs::File>, Vec<u8>),
) {
    use std::io::{Read, Write};
    let mut source = zip::ZipArchive::new(std::fs::File::open(source).unwrap()).unwrap();
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for i in 0..source.len() {
        let mut file = source.by_index(i).unwrap();
        let file_name = file.name().unwrap().into_owned();
        let mut data = Vec::new();
        file.read_to_end(&mut data).unwrap();
        if file_name == entry {
            edit(&mut zip, data);
        } else {
            zip.start_file(file_name.as_str(), zip::write::SimpleFileOptions::default())
                .unwrap();
            zip.write_all(&data).unwrap();
        }
    }
    zip.finish().unwrap();
}
