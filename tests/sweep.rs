//! A sweep keeps each combination's units loaded from run to run (every unit reset and given
//! the next run's values): its rows are those of runs loaded each anew, bit for bit, through a
//! run that ended on a wall and through a switch that changes which inputs the controller reads.

mod common;

use common::*;
use vifs_master::sweep::{Row, Spec, Status, Sweep};

fn spec() -> Spec {
    let package = root().join("target/ssp/tunnel.ssp");
    assert!(
        package.exists(),
        "run `cargo run -p vifs-cli -- package` first"
    );
    Spec {
        package,
        // a 20 m/s gust blows the MFI into the left wall at 0.38 s; flying on the true state
        // the controller reads the body's outputs in place of its sensors (other links)
        vary: vec![
            "wind.gust.peak=1.0,20.0,1.5".into(),
            "controller.use_ground_truth=0:1:2".into(),
        ],
        stop_time: Some(0.45),
        ..Spec::default()
    }
}

/// What a row says of its run, its wall time left out; NaN compared by its bits.
fn outcome(row: &Row) -> (Vec<u64>, Status, u64, String, String) {
    (
        row.metrics.iter().map(|x| x.to_bits()).collect(),
        row.status,
        row.crash_time.to_bits(),
        row.crash_surface.clone(),
        row.error.clone(),
    )
}

#[test]
fn a_sweeps_runs_on_kept_units_give_the_rows_of_runs_loaded_anew() {
    let sweep = Sweep::new(spec()).unwrap();
    assert_eq!(sweep.len(), 6);
    // one after the other on this thread: each run after the first on the units of the one before
    let kept: Vec<Row> = (0..sweep.len())
        .map(|i| sweep.run_point(i, None, None))
        .collect();
    let crashed = kept.iter().filter(|r| r.status == Status::Crashed).count();
    assert_eq!(crashed, 2, "the 20 m/s gust ends both its runs on a wall");
    assert!(kept.iter().all(|r| r.status != Status::Failed), "{kept:?}");
    for (i, row) in kept.iter().enumerate() {
        // a sweep of its own for each run: its units loaded for it
        let anew = Sweep::new(spec()).unwrap().run_point(i, None, None);
        assert_eq!(outcome(row), outcome(&anew), "run {i}");
    }
}
