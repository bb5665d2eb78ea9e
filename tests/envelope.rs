//! The design envelope (issue 24): for each set, 50 Latin-hypercube designs of the insect's
//! mass (±20%) and wing length (±10%) about the set's values (the facts `insect.mass`,
//! `insect.wing.length`, which reach the body, the aerodynamics and the controller's model
//! alike), each flown down the set's tunnel for 3 s from the sensors alone with their noise on,
//! through the sweep on two workers. A design meets the tunnel's targets when it flies the
//! whole 3 s, its largest offset is at most 30% of the half-width, it is back within 10% of
//! the half-width within 0.5 s of the gust's end, and its altitude stays within 3 mm of the
//! start after the launch's first 0.2 s (`@0.2`, the window). A design the controller refuses at
//! initialisation because its hover trim needs more stroke than its wings can fly is infeasible
//! (no controller flies it) and left out of the fractions; any other failure counts against them.

mod common;

use common::*;
use vifs_master::sweep::{Settings, Spec, Sweep, run};
use vifs_master::table::{Column, Table};

/// The gust ends at 0.3 + 0.2 s (the tunnel system's wind.gust.*).
const GUST_END: f64 = 0.5;

/// The fractions of the feasible designs among the 50 of `set` that meet each target and all of
/// them: (offset, recovery, altitude, all).
fn envelope(set: &str, half_width: f64) -> [f64; 4] {
    let package = root().join("target/ssp/tunnel.ssp");
    let value = |name: &str| {
        let mut p = vifs_master::ssp::Package::open(&package).unwrap();
        let text =
            String::from_utf8(p.read(&format!("resources/{set}/facts.ssv")).unwrap()).unwrap();
        match vifs_master::ssp::parse_ssv(&text)
            .unwrap()
            .into_iter()
            .find(|(n, _)| n == name)
        {
            Some((_, vifs_master::ssp::Value::Real(x))) => x,
            other => panic!("{set}: {name} is {other:?}"),
        }
    };
    let (m, r) = (value("insect.mass"), value("insect.wing.length"));
    let sweep = Sweep::new(Spec {
        package,
        vary: vec![
            format!("insect.mass={:?}:{:?}", 0.8 * m, 1.2 * m),
            format!("insect.wing.length={:?}:{:?}", 0.9 * r, 1.1 * r),
        ],
        metrics: vec![
            "offset=absmax:body.position.y".into(),
            format!("back=settle:body.position.y<{:?}", 0.1 * half_width),
            "altitude=absmax:body.position.z@0.2".into(),
        ],
        samples: Some(50),
        seed: 24,
        parameter_set: Some(set.into()),
        stop_time: Some(3.0),
        ..Spec::default()
    })
    .unwrap();
    let dir = root().join("target/test-output/envelope");
    std::fs::create_dir_all(&dir).unwrap();
    let stem = dir.join(set);
    for ext in ["csv", "parquet"] {
        let _ = std::fs::remove_file(stem.with_extension(ext));
    }
    let settings = Settings {
        jobs: Some(2),
        ..Settings::default()
    };
    let report = run(&sweep, &stem, &settings).unwrap();
    let table = Table::load(&report.csv).unwrap();
    let column = |name: &str| &table.columns[table.names.iter().position(|n| n == name).unwrap()];
    let real = |name: &str| match column(name) {
        Column::Float(v) => v.clone(),
        other => panic!("{name}: {other:?}"),
    };
    let text = |name: &str| match column(name) {
        Column::Text(v) => v.clone(),
        other => panic!("{name}: {other:?}"),
    };
    let (status, error) = (text("status"), text("error"));
    let (offset, back, altitude) = (real("offset"), real("back"), real("altitude"));
    assert_eq!(status.len(), 50);
    let infeasible: Vec<usize> = (0..status.len())
        .filter(|&i| status[i] == "failed" && error[i].contains("cannot hover"))
        .collect();
    assert_eq!(report.failed, infeasible.len(), "{set}: {report:?}");
    let feasible: Vec<usize> = (0..status.len())
        .filter(|i| !infeasible.contains(i))
        .collect();
    let n = feasible.len();
    assert!(n >= 45, "{set}: {} designs refused as infeasible", 50 - n);
    let mut met = [0usize; 4];
    for &i in &feasible {
        let flown = status[i] == "ok";
        let each = [
            flown && offset[i] <= 0.3 * half_width,
            flown && back[i] <= GUST_END + 0.5,
            flown && altitude[i] <= 0.003,
        ];
        for (k, ok) in each.iter().enumerate() {
            met[k] += *ok as usize;
        }
        met[3] += each.iter().all(|x| *x) as usize;
    }
    let fractions = met.map(|k| k as f64 / n as f64);
    println!(
        "{set}: {} of 50 designs infeasible; of the {n} others, {:.0}% within 30% of the half-width, {:.0}% back in time, \
         {:.0}% within 3 mm of the start height, {:.0}% all; largest offset {:.1}% of the \
         half-width, altitude {:.2} mm",
        50 - n,
        fractions[0] * 100.0,
        fractions[1] * 100.0,
        fractions[2] * 100.0,
        fractions[3] * 100.0,
        offset.iter().copied().fold(0.0, f64::max) / half_width * 100.0,
        altitude.iter().copied().fold(0.0, f64::max) * 1e3
    );
    fractions
}

#[test]
fn the_designs_about_each_set_meet_the_tunnel_targets() {
    // the target: 95% of the feasible designs of every set. Measured (seed 24's designs,
    // altitude after 0.2 s): every one of the MFI's (largest offset 12.4% of the half-width,
    // altitude 0.31-0.48 mm), of Drosophila's 49 feasible (its heaviest short-winged design,
    // mass +17%, wings -9%, needs 166 deg of stroke against the 162 deg its wings fly and is
    // refused as infeasible; largest offset 24.0%, altitude 0.35-1.33 mm) and of RoboBee's
    // (offsets 0.72-1.29 mm, 2.6%; altitude 0.70-0.82 mm). Before the ventral eye's scale was
    // learned against dead reckoning (pilot.rs), Drosophila's designs with wings 5-10% longer
    // ended 3.2-4.5 mm off their start height (82%); before the LQR's sampled model gave the
    // previous commands the quarter wingbeat the generator's blend gives them (control.rs),
    // RoboBee's stroke offset alternated at its limit (74%).
    for set in ["MFI", "Drosophila", "RoboBee"] {
        let fractions = envelope(set, 0.05);
        assert!(fractions[3] >= 0.95, "{set}: {fractions:?}");
    }
}
