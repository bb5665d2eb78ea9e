//! Every parameter set in the closed-loop systems: the tunnel and hover for MFI, Drosophila and
//! RoboBee, from the sensors alone with their noise on (`sensors.seed` 1-5), under both wing
//! models where the set has a drive for them, each set with its own scenario values (its SSV's
//! `tunnel.*`, `gust.peak`, `control.law`). Targets (issue 24): in the tunnel over 3 s the largest offset at most 30% of
//! the half-width, back within 10% of it within 0.5 s of the gust's end, the altitude within
//! 3 mm of the start after 0.2 s; in hover at most 4 mm from the start at 3 s and 6 mm at 10 s,
//! and the PD law stable for every set.

mod common;

use common::*;

/// What the tests need of each set's scenario, which the set's SSV carries (`tunnel.width`,
/// `tunnel.speed`, `gust.peak`, `control.law`, `insect.head.*`, each with its source there).
struct Scenario {
    set: &'static str,
    /// [m] The tunnel's width in the set.
    width: f64,
    /// The wing models the set has a drive for (the fact `wings.model` gives the controller's
    /// model of the drive with it).
    wing_models: &'static [i32],
}

const SCENARIOS: [Scenario; 3] = [
    Scenario {
        set: "MFI",
        width: 0.1,
        wing_models: &[1, 2],
    },
    // the electromechanical drive is refused for an insect without a sourced thorax
    Scenario {
        set: "Drosophila",
        width: 0.1,
        wing_models: &[1],
    },
    Scenario {
        set: "RoboBee",
        width: 0.1,
        wing_models: &[1, 2],
    },
];

const GUST_END: f64 = 0.3 + 0.2;

/// Time and position rows of a run of `package` with `assignments` over `seconds`.
fn flight(
    package: &str,
    name: &str,
    set: &str,
    assignments: Vec<String>,
    seconds: f64,
) -> Vec<[f64; 4]> {
    let csv = root().join(format!("target/test-output/every-set-{name}.csv"));
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    let options = vifs_master::run::Options {
        parameter_set: Some(set.into()),
        assignments,
        stop_time: Some(seconds),
        variables: vec!["body.position.*".into()],
        output: Some(csv.clone()),
        ..Default::default()
    };
    vifs_master::run::simulate(&root().join(format!("target/ssp/{package}.ssp")), &options)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |n: &str| {
        header
            .iter()
            .position(|h| h.trim_matches('"') == n)
            .unwrap_or_else(|| panic!("no column {n}"))
    };
    let index = [
        "time",
        "body.position.x",
        "body.position.y",
        "body.position.z",
    ]
    .map(column);
    let rows: Vec<[f64; 4]> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            index.map(|i| f[i].parse().unwrap())
        })
        .collect();
    // Read back whole: the CSV (a few MB, a hundred flights) is not kept.
    std::fs::remove_file(&csv).unwrap();
    assert!(
        (rows.last().unwrap()[0] - seconds).abs() < 1e-9,
        "{name}: the whole flight flown"
    );
    rows
}

/// The tunnel's figures: largest offset over the half-width, the time after the gust's end
/// from which the insect stays within 10% of the half-width, the largest altitude change from
/// the start after 0.2 s [m].
fn tunnel_figures(rows: &[[f64; 4]], half_width: f64) -> (f64, f64, f64) {
    let peak = rows.iter().map(|r| r[2].abs()).fold(0.0, f64::max) / half_width;
    let last_out = rows
        .iter()
        .rev()
        .find(|r| r[2].abs() >= 0.1 * half_width)
        .map_or(0.0, |r| r[0]);
    let altitude = rows
        .iter()
        .filter(|r| r[0] >= 0.2)
        .map(|r| (r[3] - rows[0][3]).abs())
        .fold(0.0, f64::max);
    (peak, (last_out - GUST_END).max(0.0), altitude)
}

/// Flies `scenario` down the tunnel for 3 s under each of its wing models and seeds 1-5;
/// asserts the lateral targets and the altitude within `altitude_bound` [m].
fn tunnel(scenario: &Scenario, altitude_bound: f64) {
    let half_width = 0.5 * scenario.width;
    for &model in scenario.wing_models {
        for seed in 1..=5 {
            let a = vec![
                format!("wings.model={model}"),
                format!("sensors.seed={seed}"),
            ];
            let name = format!("tunnel-{}-model{model}-seed{seed}", scenario.set);
            let rows = flight("tunnel", &name, scenario.set, a, 3.0);
            let (peak, back, altitude) = tunnel_figures(&rows, half_width);
            println!(
                "{name}: largest offset {:.1}% of the half-width, back within 10% {back:.3} s \
                 after the gust, altitude within {:.2} mm",
                peak * 100.0,
                altitude * 1e3
            );
            // RoboBee, its centring estimate following the walls below a tenth of the position
            // loop's frequency, is pushed 1.7% of the half-width off (seed 2)
            assert!(peak > 0.01, "{name}: the gust pushes the insect: {peak}");
            assert!(peak <= 0.3, "{name}: largest offset {peak} half-widths");
            assert!(
                back <= 0.5,
                "{name}: back within 10% {back} s after the gust"
            );
            assert!(altitude <= altitude_bound, "{name}: altitude {altitude} m");
        }
    }
}

#[test]
fn the_mfi_flies_its_tunnel_to_every_target() {
    // seeds 1-5 under either wing model (the drive inverts the MFI's thorax exactly): at most
    // 6.2-6.4% of the half-width, never 10% off, altitude within 0.19-1.60 mm
    tunnel(&SCENARIOS[0], 0.003);
}

#[test]
fn drosophila_flies_its_tunnel_to_every_target() {
    // 14.1-14.3% of the half-width, back within 10% 0.24 s after the gust, altitude within
    // 0.31-1.03 mm (the ventral eye's reading needs the stabilised head: without it the floor's
    // response read 0.4-0.7 of the walls' at the reference clearance)
    tunnel(&SCENARIOS[1], 0.003);
}

#[test]
fn drosophila_with_longer_wings_holds_its_tunnel_altitude() {
    // wings 10% longer than the set's, at 0.8, 1 and 1.2 times its mass, seeds 1-3: the gust
    // swings these designs by up to 0.3 rad, and while the ventral eye's scale was learned
    // against an estimate already pulled toward its reading (and the reading left the eyes'
    // yaw out), the envelope's designs with wings 5-10% longer ended 3.2-4.5 mm off their start
    // height from the sensors (0.2 mm on ground truth); within 0.52-1.55 mm
    let half_width = 0.05;
    for mass in [0.88e-6, 1.1e-6, 1.32e-6] {
        for seed in 1..=3 {
            let a = vec![
                "insect.wing.length=0.002651".to_string(),
                format!("insect.mass={mass:?}"),
                format!("sensors.seed={seed}"),
            ];
            let name = format!("tunnel-Drosophila-long-wings-{mass:?}-seed{seed}");
            let rows = flight("tunnel", &name, "Drosophila", a, 3.0);
            let (_, _, altitude) = tunnel_figures(&rows, half_width);
            println!("{name}: altitude within {:.2} mm", altitude * 1e3);
            assert!(altitude <= 0.003, "{name}: altitude {altitude} m");
        }
    }
}

#[test]
fn robobee_flies_its_tunnel_to_every_target() {
    // its set's LQR law (the PD's loops take it to the wall): 1.7-2.1% of the half-width, never
    // 10% off, altitude within 0.34-1.74 mm under either wing model (7.3-8.0% and 2.48-2.59 mm
    // while the LQR's sampled model had the previous commands act over half a wingbeat; 9.7-13.3
    // mm before the ventral eye's scale was learned in flight and the LQR held its height by an
    // integral)
    tunnel(&SCENARIOS[2], 0.003);
}

/// The largest distance [m] from the start at 3 s and at 10 s of a 10 s hover, each set's own
/// law (`control.law`) or the one `law` names, for every set, wing model and seed 1-5, the runs
/// on threads (25 runs; about 30 s on two cores).
fn hover_distances(law: Option<i32>) -> Vec<(String, f64, f64)> {
    let runs: Vec<(&Scenario, i32, i32)> = SCENARIOS
        .iter()
        .flat_map(|s| s.wing_models.iter().map(move |&m| (s, m)))
        .flat_map(|(s, m)| (1..=5).map(move |seed| (s, m, seed)))
        .collect();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let chunk = runs.len().div_ceil(threads);
    std::thread::scope(|scope| {
        let workers: Vec<_> = runs
            .chunks(chunk)
            .map(|part| {
                scope.spawn(move || {
                    part.iter()
                        .map(|&(scenario, model, seed)| hover(scenario, model, seed, law))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap())
            .collect()
    })
}

fn hover(scenario: &Scenario, model: i32, seed: i32, law: Option<i32>) -> (String, f64, f64) {
    let suffix = law.map_or(String::new(), |l| format!("-law{l}"));
    let name = format!("hover-{}-model{model}-seed{seed}{suffix}", scenario.set);
    let mut a = vec![
        format!("wings.model={model}"),
        format!("sensors.seed={seed}"),
    ];
    a.extend(law.map(|l| format!("controller.law={l}")));
    let rows = flight("hover", &name, scenario.set, a, 10.0);
    let distance_at = |t: f64| {
        let r = rows
            .iter()
            .min_by(|a, b| (a[0] - t).abs().total_cmp(&(b[0] - t).abs()))
            .unwrap();
        (1..4)
            .map(|i| (r[i] - rows[0][i]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let (at_3, at_10) = (distance_at(3.0), distance_at(10.0));
    println!(
        "{name}: {:.2} mm from the start at 3 s, {:.2} mm at 10 s",
        at_3 * 1e3,
        at_10 * 1e3
    );
    (name, at_3, at_10)
}

#[test]
fn every_set_holds_its_hover_position_on_the_ventral_eye() {
    // the position held on the ground's image motion under the ventral eye (10 s, the gust at
    // 0.3 s, sensors only), the reading compared with the image motion the estimate predicts
    // through the detectors' delay: at most 2.25 mm at 3 s and 2.41 mm at 10 s for the MFI
    // (dead reckoning alone: 5.7 and 25 mm), 0.80 and 0.91 mm for RoboBee (5.1 and 25 mm),
    // either wing model, and 3.34 and 3.06 mm for Drosophila (9.3 and 31 mm dead reckoned; 5.6
    // and 7.6 mm while its body's rocking at 25 Hz, seen late and small by the detectors, was
    // taken out at full size and read as ground speed, and 4.3 mm forward of the start before
    // its loops started from the hover trim's pitching moment)
    for (name, at_3, at_10) in hover_distances(None) {
        assert!(at_3 <= 0.004, "{name}: {at_3} m from the start at 3 s");
        assert!(at_10 <= 0.006, "{name}: {at_10} m from the start at 10 s");
    }
}

#[test]
fn the_pd_law_hovers_every_set() {
    // 10 s of hover with the gust at 0.3 s, sensors only, the PD law for every set (RoboBee's
    // PD diverged at 1.2 s before its loops cancelled the air's moment on the moving body):
    // stable, the position held on the ventral eye (RoboBee, which flies the LQR law, at most
    // 5.9 mm at 3 s and 5.1 mm at 10 s under the PD's; the MFI and Drosophila fly the PD law)
    for (name, at_3, at_10) in hover_distances(Some(1)) {
        assert!(at_3 <= 0.008, "{name}: {at_3} m from the start at 3 s");
        assert!(at_10 <= 0.008, "{name}: {at_10} m from the start at 10 s");
    }
}
