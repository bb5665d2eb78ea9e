//! The cache of unpacked FMUs (`vifs_master::cache`): an entry is filled once and reused by
//! later runs, a damaged one is unpacked again (one changed in content alone found by its
//! hash, with a message), processes racing to fill one agree, `vifs cache
//! clean` removes what no run holds, and the package's unpack budget holds for cached FMUs.
//! Needs the packages (`vifs package`). Each test has its own cache folder ($VIFS_CACHE).

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{package, root};
use vifs_master::cache::Cache;
use vifs_master::unpack::Budget;

/// A fresh folder for one test.
fn out(name: &str) -> PathBuf {
    let dir = root().join("target/test-output/cache").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `vifs <args>` in `dir` with the cache `dir/cache`.
fn vifs(dir: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_vifs"));
    command
        .args(args)
        .env("VIFS_CACHE", dir.join("cache"))
        .current_dir(dir);
    command
}

fn ok(command: &mut Command) -> String {
    let Output {
        status,
        stdout,
        stderr,
    } = command.output().unwrap();
    assert!(status.success(), "{}", String::from_utf8_lossy(&stderr));
    String::from_utf8(stdout).unwrap()
}

/// A short tunnel flight recorded to `output`.
fn flight(dir: &Path, output: &str) -> Command {
    let tunnel = package("tunnel");
    vifs(
        dir,
        &[
            "simulate",
            tunnel.to_str().unwrap(),
            "--stop-time",
            "0.002",
            "--output",
            output,
        ],
    )
}

/// Each file of the cache (path relative to it) with its inode and modification time.
fn files(dir: &Path) -> Vec<(String, u64, std::time::SystemTime)> {
    use std::os::unix::fs::MetadataExt;
    fn visit(dir: &Path, base: &Path, out: &mut Vec<(String, u64, std::time::SystemTime)>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let e = e.unwrap();
            let meta = e.metadata().unwrap();
            if meta.is_dir() {
                visit(&e.path(), base, out);
            } else if !e.file_name().to_string_lossy().ends_with(".lock") {
                let name = e.path().strip_prefix(base).unwrap().display().to_string();
                out.push((name, meta.ino(), meta.modified().unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    visit(dir, dir, &mut out);
    out.sort();
    out
}

/// The entries' folders (one per FMU archive) of the cache: every folder but `runs/`, where
/// runs make their run folders.
fn entries(cache: &Path) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir() && !p.ends_with("runs"))
        .collect();
    found.sort();
    found
}

/// The entry of the FlightController's FMU.
fn controller_entry(cache: &Path) -> PathBuf {
    entries(cache)
        .into_iter()
        .find(|e| {
            std::fs::read_to_string(e.join("manifest"))
                .unwrap()
                .contains("\nmodel FlightController\n")
        })
        .unwrap()
}

fn components(package: &Path) -> usize {
    vifs_master::ssp::Package::open(package)
        .unwrap()
        .ssd
        .components
        .len()
}

#[test]
fn an_entry_is_filled_once_and_reused_by_the_next_run() {
    let dir = out("reused");
    ok(&mut flight(&dir, "a.csv"));
    let cache = dir.join("cache");
    let filled = files(&cache);
    assert_eq!(entries(&cache).len(), components(&package("tunnel")));
    assert!(
        filled
            .iter()
            .any(|(f, ..)| f.ends_with("FlightController.so"))
    );
    // what a run loads, not the units' documentation (their reference results)
    assert!(
        !filled.iter().any(|(f, ..)| f.contains("/documentation/")),
        "{filled:?}"
    );
    ok(&mut flight(&dir, "b.csv"));
    // the same files, not one written again (same inodes, same times)
    assert_eq!(files(&cache), filled);
    assert_eq!(
        std::fs::read(dir.join("a.csv")).unwrap(),
        std::fs::read(dir.join("b.csv")).unwrap()
    );
    // and without the cache the same flight, the cache untouched
    let tunnel = package("tunnel");
    ok(&mut vifs(
        &dir,
        &[
            "simulate",
            tunnel.to_str().unwrap(),
            "--stop-time",
            "0.002",
            "--output",
            "c.csv",
            "--no-cache",
        ],
    ));
    assert_eq!(files(&cache), filled);
    assert_eq!(
        std::fs::read(dir.join("a.csv")).unwrap(),
        std::fs::read(dir.join("c.csv")).unwrap()
    );
    let listed = ok(&mut vifs(&dir, &["cache", "list"]));
    assert!(
        listed.contains("  FlightController  ") && listed.contains("7 entries"),
        "{listed}"
    );
}

#[test]
fn a_damaged_entry_is_unpacked_again() {
    let dir = out("repair");
    ok(&mut flight(&dir, "a.csv"));
    let cache = dir.join("cache");
    let entry = controller_entry(&cache);
    let library = entry.join("files/binaries/linux64/FlightController.so");
    let xml = entry.join("files/modelDescription.xml");
    let original = std::fs::read(&library).unwrap();
    let listed = |dir: &Path| ok(&mut vifs(dir, &["cache", "list"]));
    // each damage: a library cut short, a file changed in place, a file added, one removed,
    // a manifest gone (a folder no filler finished)
    let damages: [(&str, &dyn Fn()); 5] = [
        ("truncated", &|| {
            std::fs::write(&library, &original[..original.len() / 2]).unwrap()
        }),
        ("changed", &|| {
            let mut text = std::fs::read(&xml).unwrap();
            text[0] = b' ';
            std::fs::write(&xml, text).unwrap()
        }),
        ("added", &|| {
            std::fs::write(entry.join("files/binaries/extra"), b"x").unwrap()
        }),
        ("removed", &|| std::fs::remove_file(&xml).unwrap()),
        ("unfinished", &|| {
            std::fs::remove_file(entry.join("manifest")).unwrap()
        }),
    ];
    for (what, damage) in damages {
        damage();
        assert!(listed(&dir).contains(", damaged"), "{what}");
        ok(&mut flight(&dir, &format!("{what}.csv")));
        assert_eq!(
            std::fs::read(&library).unwrap(),
            original,
            "{what}: the library unpacked again"
        );
        assert!(!listed(&dir).contains(", damaged"), "{what}");
        assert_eq!(
            std::fs::read(dir.join("a.csv")).unwrap(),
            std::fs::read(dir.join(format!("{what}.csv"))).unwrap(),
            "{what}"
        );
    }
    // nothing left beside the entries and their locks
    let names: Vec<String> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(names.is_empty(), "{names:?}");
}

#[test]
fn a_file_changed_in_size_and_time_alike_is_found_by_its_hash() {
    let dir = out("tampered");
    ok(&mut flight(&dir, "a.csv"));
    let entry = controller_entry(&dir.join("cache"));
    let library = entry.join("files/binaries/linux64/FlightController.so");
    let original = std::fs::read(&library).unwrap();
    let modified = std::fs::metadata(&library).unwrap().modified().unwrap();
    // one byte changed in the middle, the size and the modification time as they were
    let mut tampered = original.clone();
    tampered[original.len() / 2] ^= 0x01;
    std::fs::write(&library, &tampered).unwrap();
    File::options()
        .write(true)
        .open(&library)
        .unwrap()
        .set_modified(modified)
        .unwrap();
    let listed = ok(&mut vifs(&dir, &["cache", "list"]));
    assert!(listed.contains(", damaged"), "{listed}");
    let run = flight(&dir, "b.csv").output().unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // the master's warning, through the command's logger
    let stderr = String::from_utf8_lossy(&run.stderr);
    let warning = format!(
        "{} in the cache of unpacked FMUs was damaged (binaries/linux64/FlightController.so changed); unpacked again",
        entry.display()
    );
    assert!(
        stderr
            .lines()
            .any(|line| line.starts_with("vifs: warning: ") && line.ends_with(&warning)),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&library).unwrap(), original);
    assert_eq!(
        std::fs::read(dir.join("a.csv")).unwrap(),
        std::fs::read(dir.join("b.csv")).unwrap()
    );
    // repaired: the next run finds it intact and says nothing of it
    let run = flight(&dir, "c.csv").output().unwrap();
    assert!(run.status.success());
    assert!(!String::from_utf8_lossy(&run.stderr).contains("damaged"));
}

#[test]
fn processes_racing_to_fill_the_cache_agree() {
    let dir = out("race");
    let children: Vec<_> = (0..4)
        .map(|i| flight(&dir, &format!("run-{i}.csv")).spawn().unwrap())
        .collect();
    for child in children {
        let done = child.wait_with_output().unwrap();
        assert!(
            done.status.success(),
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
    }
    let first = std::fs::read(dir.join("run-0.csv")).unwrap();
    for i in 1..4 {
        assert_eq!(
            std::fs::read(dir.join(format!("run-{i}.csv"))).unwrap(),
            first
        );
    }
    let cache = dir.join("cache");
    assert_eq!(entries(&cache).len(), components(&package("tunnel")));
    let listed = ok(&mut vifs(&dir, &["cache", "list"]));
    assert!(!listed.contains(", damaged"), "{listed}");
    // and a fresh run agrees with them
    ok(&mut flight(&dir, "after.csv"));
    assert_eq!(std::fs::read(dir.join("after.csv")).unwrap(), first);
}

#[test]
fn clean_removes_the_entries_no_run_holds() {
    let dir = out("clean");
    ok(&mut flight(&dir, "a.csv"));
    let cache = dir.join("cache");
    let all = entries(&cache).len();
    // recently used: kept by --older-than
    let kept = ok(&mut vifs(&dir, &["cache", "clean", "--older-than", "1"]));
    assert!(kept.starts_with("0 entries removed"), "{kept}");
    // one held by this process as a run holds it
    let fmu = std::fs::read(root().join("target/fmu/Wind.fmu")).unwrap();
    let held = Cache::new(&cache)
        .fmu(&fmu, "Wind.fmu", &mut Budget::new(1 << 30))
        .unwrap();
    let cleaned = ok(&mut vifs(&dir, &["cache", "clean"]));
    assert!(
        cleaned.contains(&format!("\n{} entries removed", all - 1)),
        "{cleaned}"
    );
    assert_eq!(entries(&cache), [held.files().parent().unwrap()]);
    assert!(held.files().join("modelDescription.xml").exists());
    drop(held);
    let cleaned = ok(&mut vifs(&dir, &["cache", "clean"]));
    assert!(cleaned.contains("\n1 entries removed"), "{cleaned}");
    assert!(entries(&cache).is_empty());
    // nothing left but the empty folder of the runs' folders
    let left: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(left, [cache.join("runs")]);
    assert!(
        std::fs::read_dir(cache.join("runs"))
            .unwrap()
            .next()
            .is_none()
    );
}

#[test]
fn the_budget_holds_for_cached_fmus() {
    let dir = out("budget");
    let cache = Cache::new(dir.join("cache"));
    let fmu = std::fs::read(root().join("target/fmu/Wind.fmu")).unwrap();
    let size = zip::ZipArchive::new(std::io::Cursor::new(&fmu))
        .unwrap()
        .decompressed_size()
        .unwrap() as u64;
    // too little to unpack it: refused, nothing cached
    let e = cache
        .fmu(&fmu, "Wind.fmu", &mut Budget::new(size / 2))
        .unwrap_err()
        .chain();
    assert!(e.contains("refused"), "{e}");
    assert!(entries(cache.root()).is_empty());
    // unpacked within a budget that holds it, which it spends
    let mut budget = Budget::new(size + size / 2);
    let entry = cache.fmu(&fmu, "Wind.fmu", &mut budget).unwrap();
    assert_eq!(budget.left(), size + size / 2 - entry.bytes());
    // found in the cache, it spends the same: a second use overdraws this budget
    let e = cache
        .fmu(&fmu, "Wind.fmu", &mut budget)
        .unwrap_err()
        .chain();
    assert!(
        e.contains("all of the package's FMUs may unpack to; refused"),
        "{e}"
    );
}
