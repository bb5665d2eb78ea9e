//! A sweep keeps each combination's units loaded from run to run (every unit reset and given
//! the next run's values): its rows are those of runs loaded each anew, bit for bit, through a
//! run that ended on a wall and through a switch that changes which inputs the controller reads.

mod common;

use common::*;
use vifs_master::metrics::{Accumulator, Metric};
use vifs_master::run::{Options, simulate_observed};
use vifs_master::sweep::{Row, Spec, Status, Sweep};

const METRICS: [&str; 3] = [
    "peak=max:body.position.y",
    "x=final:body.position.x",
    "speed=mean:body.velocity.x",
];

fn spec() -> Spec {
    let package = root().join("target/ssp/tunnel.ssp");
    assert!(
        package.exists(),
        "run `cargo run -p vifs-cli -- package` first"
    );
    Spec {
        package,
        // the first factor varies slowest: three runs on the sensors, then three on the true
        // state (the controller reads the body's outputs in place of its sensors: other links);
        // a 20 m/s gust blows the MFI into the left wall at 0.38 s, and the run after it is
        // flown on the same units, reset
        vary: vec![
            "controller.use_ground_truth=0:1:2".into(),
            "wind.gust.peak=1.0,20.0,1.5".into(),
        ],
        metrics: METRICS.map(String::from).to_vec(),
        stop_time: Some(0.45),
        ..Spec::default()
    }
}

/// What a row says of its run, its wall time left out; NaN compared by its bits.
fn outcome(row: &Row) -> (Vec<u64>, Status, u64) {
    (
        row.metrics.iter().map(|x| x.to_bits()).collect(),
        row.status,
        row.crash_time.to_bits(),
    )
}

/// The run of `row` loaded anew, as `vifs simulate --set` flies it: its metrics and where it
/// ended.
fn anew(spec: &Spec, row: &Row) -> (Vec<u64>, Status, u64) {
    let [truth, peak] = row.parameters[..] else {
        panic!("{:?}", row.parameters)
    };
    let options = Options {
        stop_time: spec.stop_time,
        assignments: vec![
            format!("controller.use_ground_truth={}", truth != 0.0),
            format!("wind.gust.peak={peak:?}"),
        ],
        ..Options::default()
    };
    let metrics = METRICS.map(|m| Metric::parse(m).unwrap()).to_vec();
    let mut accumulator = Accumulator::new(metrics);
    let summary = simulate_observed(&spec.package, &options, &mut [&mut accumulator]).unwrap();
    let (status, time) = match summary.ended {
        Some(ended) => (Status::Crashed, ended.time),
        None => (Status::Ok, f64::NAN),
    };
    let values = accumulator.values().iter().map(|x| x.to_bits()).collect();
    (values, status, time.to_bits())
}

#[test]
fn a_sweeps_runs_on_kept_units_give_the_rows_of_runs_loaded_anew() {
    let spec = spec();
    let sweep = Sweep::new(spec.clone()).unwrap();
    assert_eq!(sweep.len(), 6);
    // one after the other on this thread: each run after the first of each wiring on the units
    // of the one before
    let kept: Vec<Row> = (0..sweep.len())
        .map(|i| sweep.run_point(i, None, None))
        .collect();
    let statuses: Vec<Status> = kept.iter().map(|r| r.status).collect();
    use Status::{Crashed, Ok};
    assert_eq!(statuses, [Ok, Crashed, Ok, Ok, Crashed, Ok], "{kept:?}");
    for (i, row) in kept.iter().enumerate() {
        assert_eq!(outcome(row), anew(&spec, row), "run {i}");
    }
    // and again, the wirings alternating: each run's units reset from the run of the other
    let alternating = [0, 3, 1, 4, 2, 5].map(|i| sweep.run_point(i, None, None));
    for row in &alternating {
        assert_eq!(outcome(row), outcome(&kept[row.run]), "run {}", row.run);
    }
}
