//! The `vifs` wheel (scripts/wheel) installed into a fresh venv: the README's fmpy example on its
//! packaged FMUs, and sweeps through a Dask scheduler and two worker processes started here on
//! 127.0.0.1, equal bit for bit to the in-process sweep, also when a worker is killed mid-sweep.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use common::*;
use vifs_master::sweep::{Settings, Spec, Sweep};

fn out(name: &str) -> PathBuf {
    let dir = root().join("target/test-output/python").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The newest wheel scripts/wheel built.
fn wheel() -> PathBuf {
    let dir = root().join("target/wheels");
    std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "whl"))
        .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
        .unwrap_or_else(|| {
            panic!(
                "no wheel in {}: run scripts/wheel (scripts/test does)",
                dir.display()
            )
        })
}

fn succeed(command: &mut Command) -> String {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{command:?}:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// A venv's python; the venv (about 50 MB) is removed when its test passes and kept when it
/// fails, to look into.
struct Venv {
    dir: PathBuf,
    python: PathBuf,
}

impl std::ops::Deref for Venv {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.python
    }
}

impl AsRef<std::ffi::OsStr> for Venv {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.python.as_os_str()
    }
}

impl Drop for Venv {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// A new venv with the wheel installed from its file and nothing else from an index; the
/// project venv's packages (fmpy, pandas, dask) are visible through a .pth file, so no network is
/// needed, and `pip check` confirms they meet the wheel's requirements.
fn fresh_venv(dir: &Path) -> Venv {
    let venv = dir.join("venv");
    let base = succeed(
        Command::new(python()).args(["-c", "import sys; print(sys.base_prefix + '/bin/python3')"]),
    );
    succeed(Command::new(base.trim()).args(["-m", "venv"]).arg(&venv));
    let py = venv.join("bin/python");
    succeed(
        Command::new(&py)
            .args(["-m", "pip", "install", "--quiet", "--no-index", "--no-deps"])
            .arg(wheel()),
    );
    let shared = succeed(
        Command::new(python()).args(["-c", "import site; print(site.getsitepackages()[0])"]),
    );
    let site =
        succeed(Command::new(&py).args(["-c", "import site; print(site.getsitepackages()[0])"]));
    std::fs::write(Path::new(site.trim()).join("project-venv.pth"), shared).unwrap();
    succeed(Command::new(&py).args(["-m", "pip", "check"]));
    Venv {
        dir: venv,
        python: py,
    }
}

/// The ```python block after `<!-- python-example -->` in the README.
fn readme_example() -> String {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let (_, after) = readme
        .split_once("<!-- python-example -->")
        .expect("the README's python example");
    let block = after.split_once("```python\n").unwrap().1;
    block.split_once("```").unwrap().0.to_owned()
}

#[test]
fn the_wheel_in_a_fresh_venv_runs_the_readme_example() {
    let dir = out("readme");
    let py = fresh_venv(&dir);
    let script = dir.join("example.py");
    std::fs::write(&script, readme_example()).unwrap();
    // run outside the source tree, so `import vifs` is the installed wheel
    let printed = succeed(Command::new(&py).arg(&script).current_dir(&dir));
    println!("{printed}");
    let installed = succeed(
        Command::new(&py)
            .current_dir(&dir)
            .args(["-c", "import vifs; print(vifs.__file__)"]),
    );
    assert!(installed.contains("venv/lib"), "{installed}");
}

/// `vifs.simulate` of a flight that ends on a wall raises `vifs.RunEnded` with the instant, the
/// reason and the results up to it.
#[test]
fn the_wheels_simulate_raises_run_ended_at_a_contact() {
    let dir = out("run-ended");
    let py = fresh_venv(&dir);
    let script = r#"
import vifs
try:
    vifs.simulate("tunnel", parameters={"controller.tunnel.width": 1.0}, stop_time=3.0,
                  variables=["body.contact.surface"])
    raise SystemExit("no contact")
except vifs.RunEnded as ended:
    last = ended.results.iloc[-1]
    assert ended.component == "body" and "the body touched the" in ended.reason, ended
    assert last["time"] == ended.time and 0.3 < ended.time < 3.0, (last, ended.time)
    assert last["body.contact.surface"] in (1.0, 2.0, 3.0), last
    print(ended)
"#;
    let printed = succeed(Command::new(&py).args(["-c", script]).current_dir(&dir));
    assert!(
        printed.contains("body ended the run: the body touched the"),
        "{printed}"
    );
}

/// The wheel installs on every x86_64 Linux since glibc 2.17: tagged manylinux2014 (PEP 599),
/// and auditwheel (from .venv) finds every versioned symbol its libraries need within that
/// policy, so the most compatible tag it reports is manylinux_2_17 (PEP 600's name for it) or
/// an older one.
#[test]
fn the_wheel_is_manylinux2014() {
    let wheel = wheel();
    let name = wheel.file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.contains("manylinux2014_x86_64"), "{name}");
    let report = succeed(
        Command::new(root().join(".venv/bin/auditwheel"))
            .arg("show")
            .arg(&wheel),
    );
    // auditwheel wraps its lines
    let report = report.split_whitespace().collect::<Vec<_>>().join(" ");
    let tag = report
        .split_once("consistent with the following platform tag: \"manylinux_2_")
        .and_then(|(_, rest)| rest.split_once('_'))
        .and_then(|(minor, _)| minor.parse::<u32>().ok())
        .unwrap_or_else(|| panic!("no manylinux tag in: {report}"));
    assert!(tag <= 17, "the wheel needs glibc 2.{tag}: {report}");
}

/// The design dask_sweep.py sends through Dask, its runs `stop_time` long.
fn design(stop_time: f64) -> Spec {
    Spec {
        package: root().join("target/ssp/tethered.ssp"),
        vary: vec![
            "aero.wing.length=0.009:0.013:3".into(),
            "wings.cmd.frequency=120.0:160.0".into(),
        ],
        samples: Some(4),
        seed: 5,
        stop_time: Some(stop_time),
        ..Spec::default()
    }
}

/// A Dask scheduler and two single-threaded workers (no nanny, so each is one process), stopped
/// when dropped.
struct Cluster {
    address: String,
    scheduler: Child,
    workers: Vec<Child>,
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for child in self.workers.iter_mut().chain([&mut self.scheduler]) {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn cluster(py: &Path, dir: &Path) -> Cluster {
    let port = free_port();
    let address = format!("tcp://127.0.0.1:{port}");
    let log = |name: &str| Stdio::from(std::fs::File::create(dir.join(name)).unwrap());
    // the workers unpack the FMUs once each, into a folder of this test's: the Drop's kill
    // gives them no chance to remove them
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let dask = |args: &[&str], name: &str| {
        Command::new(py)
            .args(["-m", "dask"])
            .args(args)
            .current_dir(dir)
            .env("TMPDIR", &tmp)
            .stdout(log(&format!("{name}.out")))
            .stderr(log(&format!("{name}.err")))
            .spawn()
            .unwrap()
    };
    let port_text = port.to_string();
    let scheduler = dask(
        &[
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            &port_text,
            "--no-dashboard",
        ],
        "scheduler",
    );
    let workers = (0..2)
        .map(|i| {
            dask(
                &[
                    "worker",
                    &address,
                    "--nthreads",
                    "1",
                    "--no-nanny",
                    "--no-dashboard",
                    "--host",
                    "127.0.0.1",
                ],
                &format!("worker{i}"),
            )
        })
        .collect();
    Cluster {
        address,
        scheduler,
        workers,
    }
}

/// The in-process sweep's Parquet table, the reference.
fn reference(dir: &Path, stop_time: f64) -> PathBuf {
    let sweep = Sweep::new(design(stop_time)).unwrap();
    let settings = Settings {
        jobs: Some(2),
        ..Settings::default()
    };
    let report = vifs_master::sweep::run(&sweep, &dir.join("reference"), &settings).unwrap();
    assert_eq!(report.failed, 0);
    report.parquet
}

fn dask_sweep(kill: bool) {
    let dir = out(if kill { "dask-kill" } else { "dask" });
    let py = fresh_venv(&dir);
    // long enough runs for the kill to land mid-sweep, with the other tests sharing the cores
    // (at 0.3 s the 12 runs could all end between two of the script's looks at the scheduler)
    let stop_time = if kill { 1.5 } else { 0.05 };
    let reference = reference(&dir, stop_time);
    let cluster = cluster(&py, &dir);
    let mut command = Command::new(&py);
    command
        .arg(root().join("python/tests/dask_sweep.py"))
        .arg(&cluster.address)
        .arg(&reference)
        .arg(&design(stop_time).package)
        .arg(stop_time.to_string())
        .current_dir(&dir);
    if kill {
        command.args(["--kill", &cluster.workers[0].id().to_string()]);
    }
    println!("{}", succeed(&mut command));
}

#[test]
fn a_sweep_through_dask_workers_equals_the_in_process_sweep() {
    dask_sweep(false);
}

#[test]
fn a_worker_killed_mid_sweep_loses_no_run() {
    dask_sweep(true);
}

/// python/tests/api.py in a fresh venv from the wheel: the Python face as a user tries it.
#[test]
fn the_python_api_takes_numpy_and_python_types_and_ships_the_command() {
    script_in_a_fresh_venv("api");
}

/// python/tests/<name>.py in a fresh venv from the wheel, run from a folder of its own, which
/// prints `python <name>: ok` at its end.
fn script_in_a_fresh_venv(name: &str) {
    let dir = out(name);
    let py = fresh_venv(&dir);
    let printed = succeed(
        Command::new(&py)
            .arg(root().join(format!("python/tests/{name}.py")))
            .current_dir(&dir),
    );
    assert!(printed.contains(&format!("python {name}: ok")), "{printed}");
}

/// python/tests/flight.py in a fresh venv from the wheel: `vifs.Flight` stepped from Python.
#[test]
fn the_wheels_flight_steps_resets_and_restores_from_python() {
    script_in_a_fresh_venv("flight");
}

/// python/tests/gym.py in a fresh venv from the wheel: the Gymnasium environments, checked by
/// Gymnasium's env_checker with warnings as errors, and the vector environment.
#[test]
fn the_wheels_gymnasium_environments_pass_the_env_checker() {
    let dir = out("gym");
    let py = fresh_venv(&dir);
    let printed = succeed(
        Command::new(&py)
            .arg(root().join("python/tests/gym.py"))
            .current_dir(&dir),
    );
    assert!(printed.contains("vifs.gym: ok"), "{printed}");
    // the bench runs (its figures are no test's business): against this build's own stepping
    let printed = succeed(
        Command::new(&py)
            .arg(root().join("validation/gym_bench.py"))
            .args(["--envs", "2", "--seconds", "0.2", "--against"])
            .arg(root().join("target/release/vifs"))
            .arg(root().join("target/ssp"))
            .current_dir(&dir),
    );
    assert!(
        printed.contains("wingbeats/s") && printed.contains("per CPU second); ratio"),
        "{printed}"
    );
}
