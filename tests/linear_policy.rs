//! The FlightController's linear-policy law (law 3) in the project's master: once per wingbeat the
//! commands are the trim plus bias plus the gains times the observation's departure from its
//! offsets, the observation the wingbeat's means of the unit's estimate, and with no gain and no
//! bias the open-loop trim.

mod common;

use common::*;

/// Rows of `columns` at t = 0, h, 2h, ... of a 0.3 s MFI hover (no gust) under law 3 with
/// `policy` (controller parameters).
fn hover(test: &str, policy: &[(&str, f64)], columns: &[&str]) -> Vec<Vec<f64>> {
    let csv = root().join(format!("target/test-output/linear-policy-{test}.csv"));
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    let mut assignments = vec!["controller.law=3".to_owned(), "wind.gust.peak=0".to_owned()];
    assignments.extend(policy.iter().map(|(n, v)| format!("controller.{n}={v}")));
    let options = vifs_master::run::Options {
        stop_time: Some(0.3),
        output: Some(csv.clone()),
        assignments,
        ..Default::default()
    };
    vifs_master::run::simulate(&root().join("target/ssp/hover.ssp"), &options).unwrap();
    picked(&csv, columns)
}

/// The rows of `columns` in the results `csv`.
fn picked(csv: &std::path::Path, columns: &[&str]) -> Vec<Vec<f64>> {
    let (header, data) = read_csv(csv);
    let index: Vec<usize> = columns
        .iter()
        .map(|c| header.iter().position(|h| h == c).unwrap())
        .collect();
    data.iter()
        .map(|row| index.iter().map(|&i| row[i]).collect())
        .collect()
}

const COMMANDS: [&str; 3] = [
    "controller.cmd.left.stroke_amplitude",
    "controller.cmd.left.stroke_offset",
    "controller.cmd.left.split_cycle",
];

#[test]
fn without_gains_the_policy_flies_the_trim() {
    let rows = hover("trim", &[], &COMMANDS);
    let trim = rows[0][0];
    // the MFI's trim, sqrt(m g / k_T): 104 deg peak to peak
    assert!((trim.to_degrees() - 103.6).abs() < 0.5, "{trim}");
    assert!(rows.iter().all(|r| r == &[trim, 0.0, 0.0]));
}

#[test]
fn the_commands_are_the_trim_plus_the_gains_times_the_wingbeats_mean_estimate() {
    // gains on the estimated pitch and height, an offset on the pitch, a bias on the split cycle:
    // each wingbeat's commands follow from the means, over the wingbeat's steps, of the estimate
    // the unit outputs (one row after each step)
    let (pitch_gain, pitch_offset, height_gain, split_bias) = (0.8, 0.01, 2.0, 0.02);
    let policy = [
        ("policy.gain.offset.attitude.pitch", pitch_gain),
        ("policy.offset.attitude.pitch", pitch_offset),
        ("policy.gain.amplitude.position.z", height_gain),
        ("policy.bias.split_cycle", split_bias),
    ];
    let columns = [
        COMMANDS.as_slice(),
        &[
            "controller.estimate.pitch",
            "controller.estimate.position.z",
        ],
    ]
    .concat();
    let rows = hover("gains", &policy, &columns);
    let trim = hover("gains-trim", &[], &COMMANDS)[0][0];
    let (mut updates, mut start, mut worst) = (0, 1, 0.0f64);
    for k in 1..rows.len() {
        if rows[k][..3] == rows[k - 1][..3] {
            continue;
        }
        updates += 1;
        // the update in the step to t_k: the wingbeat's steps end at rows start..=k
        let n = (k + 1 - start) as f64;
        let mean = |c: usize| rows[start..=k].iter().map(|r| r[c]).sum::<f64>() / n;
        let (pitch, height) = (mean(3), mean(4));
        start = k + 1;
        let expected = [
            trim + height_gain * height,
            // within the kinematic wings' offset limit, 30 deg
            (pitch_gain * (pitch - pitch_offset)).clamp(-0.5f64.asin(), 0.5f64.asin()),
            split_bias,
        ];
        // over the first 0.1 s (15 wingbeats), before the pitch gain (no damping) tumbles it
        if k <= 1000 {
            for (got, want) in rows[k][..3].iter().zip(expected) {
                worst = worst.max((got - want).abs());
            }
        }
    }
    // the law's mean attitude is the mean rotation (the quaternions'), whose pitch is the mean
    // pitch to second order in the wingbeat's ripple and the other angles (a few 1e-6 rad here)
    assert!(worst < 3e-5, "commands {worst} rad from the means' policy");
    // once per wingbeat of 150 Hz over 0.3 s: 45 wingbeats, the first update in the first
    assert!((44..=45).contains(&updates), "{updates} updates");
}

/// How long the hosts fly the learned policy [s].
const STOP: f64 = 0.1;

/// The largest distance from the start over rows of (x, y, z).
fn largest_distance(rows: &[Vec<f64>]) -> f64 {
    rows.iter()
        .map(|r| (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt())
        .fold(0.0, f64::max)
}

#[test]
fn the_learned_policy_flies_as_law_3_in_libcosim_and_fmpy() {
    // the hover package with the policy validation/ars_hover.py learned (MFI) bound in, flown
    // 0.1 s by each host
    let dir = root().join("target/test-output/linear-policy-hosts");
    std::fs::create_dir_all(&dir).unwrap();
    let package = dir.join("hover_policy.ssp");
    let script = root().join("validation/policy_package.py");
    let policy = root().join("validation/ars_hover_MFI.ssv");
    run_python(&[&script, &policy, &package]);
    let columns = ["body.position.x", "body.position.y", "body.position.z"];
    let csv = dir.join("ours.csv");
    let options = vifs_master::run::Options {
        stop_time: Some(STOP),
        output: Some(csv.clone()),
        hold_inputs: true,
        ..Default::default()
    };
    vifs_master::run::simulate(&package, &options).unwrap();
    let ours = picked(&csv, &columns);
    // the package flies the policy it binds: row for row the hover with the policy's parameters
    // given as assignments (the system's fact `control.law`, bound over the controller's own
    // set, carries the policy's law too)
    let ssv = std::fs::read_to_string(&policy).unwrap();
    let mut assignments = vec!["wind.gust.peak=0".to_owned()];
    for (name, value) in vifs_master::ssp::parse_ssv(&ssv).unwrap() {
        let text = match value {
            vifs_master::ssp::Value::Real(x) => format!("{x:?}"),
            vifs_master::ssp::Value::Integer(n) => n.to_string(),
            other => panic!("{name}: {other:?}"),
        };
        assignments.push(format!("controller.{name}={text}"));
    }
    let given = dir.join("given.csv");
    let options = vifs_master::run::Options {
        output: Some(given.clone()),
        assignments,
        ..options
    };
    vifs_master::run::simulate(&root().join("target/ssp/hover.ssp"), &options).unwrap();
    assert!(
        ours == picked(&given, &columns),
        "the package does not fly the policy it binds"
    );
    let (stop, names) = (STOP.to_string(), columns.join(","));
    let host = |script: &str, extra: &[&str]| {
        let path = root().join("tests/masters").join(script);
        let mut args = vec![
            path.to_str().unwrap(),
            package.to_str().unwrap(),
            stop.as_str(),
            names.as_str(),
        ];
        args.extend_from_slice(extra);
        rows(&run_python(&args))
    };
    // the policy's commands differ from the trim's: law 3 is in force
    let trim = hover("hosts-trim", &[], &["body.position.x"]);
    assert!((ours[900][0] - trim[900][0]).abs() > 1e-6);
    let apart = |a: &[Vec<f64>], b: &[Vec<f64>]| {
        assert!(
            a.len().abs_diff(b.len()) <= 2,
            "{} and {} rows",
            a.len(),
            b.len()
        );
        a.iter()
            .zip(b)
            .map(|(a, b)| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max)
    };
    let fmpy = |extra: &[&str]| -> Vec<Vec<f64>> {
        let rows = host("fmpy_ssp.py", &[&["--bound"], extra].concat());
        rows.into_iter().map(|row| row[1..].to_vec()).collect()
    };
    let libcosim = host("libcosim_run.py", &[]);
    let fmpy_connected = fmpy(&["--initialise-connected"]);
    let fmpy_alone = fmpy(&[]);
    // libcosim and fmpy are both Jacobi hosts (every unit steps on the outputs of the step
    // before, its rows from t = h): initialised with the connections exchanged, as libcosim is,
    // fmpy flies the policy as libcosim does, to rounding
    let connected_apart = apart(&fmpy_connected, &libcosim);
    // fmpy's own SSP runner initialises each unit alone on its inputs' start values (the wing
    // drive's first wingbeat on its own start commands, not the controller's) and starts every
    // connection at 0 (over the first step the body feels gravity alone, the controller reads no
    // specific force): that, and nothing else, moves it from libcosim
    let alone_apart = apart(&fmpy_alone, &libcosim);
    // ours orders the connections along direct feedthrough, so each unit reads outputs of the
    // same instant (the aerodynamic torque of the wings' pose and the body's motion at t, not at
    // t - h): the body's pitch rate within a wingbeat differs from the Jacobi hosts' by up to a
    // radian a second, the wingbeat's mean pitch estimate by a milliradian or two, which the
    // policy's gains answer: the hosts' flights part by about 0.1 mm in 0.1 s
    let libcosim_apart = apart(&ours[1..], &libcosim);
    println!(
        "the learned policy over {STOP} s: {:.2} mm from the start at most (ours); libcosim {:.3} mm \
         from ours; fmpy {:.3} mm from libcosim, initialised connected {:.1e} mm",
        1e3 * largest_distance(&ours),
        1e3 * libcosim_apart,
        1e3 * alone_apart,
        1e3 * connected_apart,
    );
    assert!(connected_apart < 1e-9, "{connected_apart} m");
    assert!(alone_apart > 1e-6 && alone_apart < 0.002, "{alone_apart} m");
    assert!(libcosim_apart < 3e-4, "{libcosim_apart} m");
}

#[test]
fn augmented_random_search_improves_the_hover_in_a_few_iterations() {
    // validation/ars_hover.py's search, twelve iterations from the open-loop trim (seeded: the
    // same run every time; 17 to 23 of 150): the mean return of the policies it flies rises
    let script = r#"
import sys, tempfile
sys.path.insert(0, sys.argv[1] + "/validation")
import ars_hover
with tempfile.TemporaryDirectory() as work:
    hover = ars_hover.Hover(sys.argv[1] + "/target/release/vifs", sys.argv[1] + "/target/ssp/hover.ssp", "MFI", work)
    *_, curve = ars_hover.train(hover, 12, log=lambda *_: None)
print(*curve)
"#;
    let curve: Vec<f64> = run_python(&["-c", script, root().to_str().unwrap()])
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    println!("mean returns by iteration: {curve:?}");
    let last = curve[9..].iter().sum::<f64>() / 3.0;
    assert!(last > 1.2 * curve[0], "{curve:?}");
}
