//! The FlightController's linear-policy law (law 3) in the project's master: once per wingbeat the
//! commands are the trim plus bias plus the gains times the readings' departure from their
//! offsets, the readings those the unit was given at the update, and with no gain and no bias
//! the open-loop trim.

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
    let (header, data) = read_csv(&csv);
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
fn the_commands_are_the_trim_plus_the_gains_times_the_readings_at_the_update() {
    let (pitch_gain, pitch_offset, rate_gain, split_bias) = (0.8, 0.01, 0.003, 0.02);
    let policy = [
        ("policy.gain.offset.ocelli.pitch", pitch_gain),
        ("policy.offset.ocelli.pitch", pitch_offset),
        ("policy.gain.amplitude.gyro.y", rate_gain),
        ("policy.bias.split_cycle", split_bias),
    ];
    let columns = [
        COMMANDS.as_slice(),
        &["sensors.ocelli.pitch", "sensors.gyro.y"],
    ]
    .concat();
    let rows = hover("gains", &policy, &columns);
    let trim = hover("gains-trim", &[], &COMMANDS)[0][0];
    let mut updates = 0;
    for k in 1..rows.len() {
        if rows[k][..3] == rows[k - 1][..3] {
            continue;
        }
        updates += 1;
        // the outputs after the step from t_(k-1), computed from the readings at t_(k-1)
        let (pitch, rate) = (rows[k - 1][3], rows[k - 1][4]);
        let expected = [
            trim + rate_gain * rate,
            // within the kinematic wings' offset limit, 30 deg
            (pitch_gain * (pitch - pitch_offset)).clamp(-0.5f64.asin(), 0.5f64.asin()),
            split_bias,
        ];
        for (got, want) in rows[k][..3].iter().zip(expected) {
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "row {k}: {got} vs {want}"
            );
        }
    }
    // once per wingbeat of 150 Hz over 0.3 s: 45 wingbeats, the first update in the first
    assert!((44..=45).contains(&updates), "{updates} updates");
}
