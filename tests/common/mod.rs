//! Shared helpers of the FMU tests: where the packaged FMUs are, loading them through the `fmi`
//! crate, value references by name, a log capture, and the Python of the project's venv.
#![allow(dead_code)] // each test binary uses a part of this module

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Mutex, Once};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};
use vifs_units::fmi2::{BooleanSlot, IntegerSlot, RealSlot};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The packaged FMUs; the README's test command packages them before the tests run.
pub fn fmu_dir() -> PathBuf {
    let dir = root().join("target/fmu");
    assert!(
        dir.join("Aerodynamics.fmu").exists(),
        "no FMUs in {}: run `cargo run -p vifs-cli -- package` first (scripts/test does)",
        dir.display()
    );
    dir
}

pub fn fmu(unit: &str) -> PathBuf {
    fmu_dir().join(format!("{unit}.fmu"))
}

pub fn all_fmus() -> Vec<PathBuf> {
    let mut fmus: Vec<PathBuf> = std::fs::read_dir(fmu_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "fmu"))
        .collect();
    fmus.sort();
    fmus
}

pub struct Unit {
    pub import: Fmi2Import,
    vrs: HashMap<String, u32>,
}

impl Unit {
    pub fn load(unit: &str) -> Unit {
        Self::from_path(fmu(unit))
    }

    pub fn from_path(path: PathBuf) -> Unit {
        install_logger();
        let import: Fmi2Import =
            fmi::import::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let vrs = import
            .model_description()
            .model_variables
            .variables
            .iter()
            .map(|v| (v.name.clone(), v.value_reference))
            .collect();
        Unit { import, vrs }
    }

    pub fn vr(&self, name: &str) -> u32 {
        *self
            .vrs
            .get(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    pub fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    /// Value references of every output.
    pub fn outputs(&self) -> Vec<u32> {
        self.import
            .model_description()
            .model_variables
            .variables
            .iter()
            .filter(|v| v.causality == fmi::schema::fmi2::Causality::Output)
            .map(|v| v.value_reference)
            .collect()
    }

    pub fn instantiate(&self, name: &str) -> InstanceCS {
        self.import
            .instantiate_cs(name, false, true)
            .expect("instantiate")
    }

    /// Instantiated, set up from 0 to `stop` and initialised.
    pub fn ready(&self, name: &str, stop: Option<f64>) -> InstanceCS {
        let mut i = self.instantiate(name);
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, stop)
            .expect("enter initialization");
        Common::exit_initialization_mode(&mut i).expect("exit initialization");
        i
    }
}

/// The wing inputs of a flapping pair at time t: phi = Phi/2 cos(wt), psi = pi/2 + pi/4 sin(wt)
/// (45 deg on the forward stroke, 135 deg on the backward), with analytic rates.
pub fn wingbeat(t: f64, frequency: f64, amplitude: f64) -> [f64; 6] {
    let w = 2.0 * std::f64::consts::PI * frequency;
    let (s, c) = (w * t).sin_cos();
    let q = std::f64::consts::FRAC_PI_4;
    [
        0.5 * amplitude * c,
        -0.5 * amplitude * w * s,
        -0.5 * amplitude * w * w * c,
        2.0 * q + q * s,
        q * w * c,
        -q * w * w * s,
    ]
}

pub const WING_INPUTS: [&str; 12] = [
    "left.stroke",
    "left.stroke_rate",
    "left.stroke_acceleration",
    "left.rotation",
    "left.rotation_rate",
    "left.rotation_acceleration",
    "right.stroke",
    "right.stroke_rate",
    "right.stroke_acceleration",
    "right.rotation",
    "right.rotation_rate",
    "right.rotation_acceleration",
];

/// Both wings' inputs at time t, in the order of [`WING_INPUTS`].
pub fn both_wings(t: f64) -> Vec<f64> {
    let w = wingbeat(t, 150.0, 2.0);
    w.iter().chain(w.iter()).copied().collect()
}

#[derive(Clone, Debug)]
pub struct LogRecord {
    pub instance: String,
    pub level: log::Level,
    pub message: String,
}

static LOG: Mutex<Vec<LogRecord>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        // The fmi crate logs FMU messages with the instance name as target.
        LOG.lock().unwrap().push(LogRecord {
            instance: record.target().to_owned(),
            level: record.level(),
            message: record.args().to_string(),
        });
    }
    fn flush(&self) {}
}

/// Captures the FMUs' messages for `messages`. A test binary that also runs the project's master
/// may find the master's logger installed first; its tests do not read messages.
pub fn install_logger() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if log::set_boxed_logger(Box::new(Capture)).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

/// What the FMU logged for the instance named `instance` (names are unique per test).
pub fn messages(instance: &str) -> Vec<LogRecord> {
    LOG.lock()
        .unwrap()
        .iter()
        .filter(|r| r.instance == instance)
        .cloned()
        .collect()
}

pub fn last_message(instance: &str) -> String {
    messages(instance)
        .last()
        .map(|r| r.message.clone())
        .unwrap_or_default()
}

/// The Python with fmpy and libcosimpy: $VIFS_PYTHON, else the project's .venv.
pub fn python() -> PathBuf {
    let python = std::env::var_os("VIFS_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join(".venv/bin/python"));
    assert!(
        python.exists(),
        "{} is missing: scripts/test creates the venv with fmpy and libcosimpy",
        python.display()
    );
    python
}

/// Runs the project's Python with `args`; returns its standard output, or fails with its errors.
pub fn run_python<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> String {
    let out = std::process::Command::new(python())
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "python {:?}:\n{}{}",
        args.iter()
            .map(|a| a.as_ref().to_string_lossy().into_owned())
            .collect::<Vec<_>>(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// A CSV of numbers with a header line (quoted names, as the master and the cross-check layout
/// write them): the names and the rows.
pub fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let names = lines
        .next()
        .unwrap()
        .split(',')
        .map(|n| n.trim_matches('"').to_owned())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (names, rows)
}

/// Whitespace-separated numbers, one row per line.
pub fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// FNV-1a, 64 bits: the checksum that ends a serialised FMU state, written again here so the
/// tests check the documented format rather than reuse the FMU's code.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    hash
}

/// A serialised FMU state opened for crafting, by the layout documented in
/// src/fmi2/serialize.rs; [`Blob::sealed`] gives it a good checksum again, so what a test
/// changes reaches the checks of content behind the checksum.
pub struct Blob(pub Vec<u8>);

impl Blob {
    fn u32_at(&self, at: usize) -> usize {
        u32::from_le_bytes(self.0[at..at + 4].try_into().unwrap()) as usize
    }
    /// Where the GUID is (after magic, format version and the modelIdentifier).
    fn guid_at(&self) -> usize {
        16 + self.u32_at(12)
    }
    /// Where the unit's state layout version is.
    pub fn state_layout_at(&self) -> usize {
        self.guid_at() + 4 + self.u32_at(self.guid_at())
    }
    pub fn machine_state_at(&self) -> usize {
        self.state_layout_at() + 4
    }
    pub fn time_at(&self) -> usize {
        self.machine_state_at() + 4
    }
    fn reals_at(&self) -> usize {
        // machine state, time, start time, stop flag and time, step status, ended flag
        self.machine_state_at() + 4 + 8 + 8 + 1 + 8 + 4 + 1
    }
    pub fn real_at(&self, slot: RealSlot) -> usize {
        self.reals_at() + 4 + 8 * slot.index()
    }
    fn integers_at(&self) -> usize {
        self.reals_at() + 4 + 8 * self.u32_at(self.reals_at())
    }
    pub fn integer_at(&self, slot: IntegerSlot) -> usize {
        self.integers_at() + 4 + 4 * slot.index()
    }
    fn booleans_at(&self) -> usize {
        self.integers_at() + 4 + 4 * self.u32_at(self.integers_at())
    }
    pub fn boolean_at(&self, slot: BooleanSlot) -> usize {
        self.booleans_at() + 4 + slot.index()
    }
    /// Where the model flag is (then the model state's count and values).
    pub fn model_at(&self) -> usize {
        let strings = self.booleans_at() + 4 + self.u32_at(self.booleans_at());
        let mut at = strings + 4;
        for _ in 0..self.u32_at(strings) {
            at += 4 + self.u32_at(at);
        }
        at
    }
    /// Offset of the model state's value k.
    pub fn model_value_at(&self, k: usize) -> usize {
        self.model_at() + 1 + 4 + 8 * k
    }
    pub fn put(&mut self, at: usize, bytes: &[u8]) -> &mut Self {
        self.0[at..at + bytes.len()].copy_from_slice(bytes);
        self
    }
    /// The bytes with `bytes` put at `at`, sealed.
    pub fn sealed_with(&self, at: usize, bytes: &[u8]) -> Vec<u8> {
        let mut changed = Blob(self.0.clone());
        changed.put(at, bytes);
        changed.sealed()
    }
    /// The bytes with the checksum of what precedes it.
    pub fn sealed(&self) -> Vec<u8> {
        let mut bytes = self.0.clone();
        let n = bytes.len() - 8;
        let checksum = fnv1a64(&bytes[..n]);
        bytes[n..].copy_from_slice(&checksum.to_le_bytes());
        bytes
    }
}
