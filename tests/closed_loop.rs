//! Closed-loop flight through the FMUs and the project's master: hover for each parameter set,
//! the tunnel flight of the seed's Fig. 14, and the coefficients of Fig. 6 measured through the
//! Aerodynamics FMU.

mod common;

use common::*;
use fmi::fmi2::instance::Common;
use fmi::traits::FmiInstance;

/// Runs a package with the master and returns the named columns.
fn run(
    package: &str,
    name: &str,
    options: vifs_master::run::Options,
    columns: &[&str],
) -> Vec<Vec<f64>> {
    let csv = root().join(format!("target/test-output/closed-loop-{name}.csv"));
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    // Only the columns read: a flight's every output is tens of MB.
    let options = vifs_master::run::Options {
        output: Some(csv.clone()),
        variables: columns
            .iter()
            .filter(|&&c| c != "time")
            .map(|&c| c.to_owned())
            .collect(),
        ..options
    };
    vifs_master::run::simulate(
        &root().join("target/ssp").join(format!("{package}.ssp")),
        &options,
    )
    .unwrap();
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| h.trim_matches('"').to_owned())
        .collect();
    let index: Vec<usize> = columns
        .iter()
        .map(|c| {
            header
                .iter()
                .position(|h| h == c)
                .unwrap_or_else(|| panic!("no column {c}"))
        })
        .collect();
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .map(|f| index.iter().map(|&i| f[i].parse().unwrap()).collect())
        .collect()
}

/// The largest excursion from the start over a 1 s hover of `set` under `law` (1 PD, 2 LQR),
/// and the gust's: the largest sideways (y, along the gust) distance from where the insect was
/// at the gust's onset (0.3 s).
fn hover_excursions(set: &str, law: i32) -> (f64, f64) {
    let options = vifs_master::run::Options {
        parameter_set: Some(set.into()),
        assignments: vec![format!("controller.law={law}")],
        ..Default::default()
    };
    let rows = run(
        "hover",
        &format!("{set}-law{law}"),
        options,
        &[
            "time",
            "body.position.x",
            "body.position.y",
            "body.position.z",
        ],
    );
    assert!(
        (rows.last().unwrap()[0] - 1.0).abs() < 1e-9,
        "{set}: the whole second flown"
    );
    let largest = |rows: &[Vec<f64>], axes: std::ops::Range<usize>, from: &[f64]| {
        rows.iter()
            .flat_map(|r| axes.clone().map(move |i| (r[i] - from[i]).abs()))
            .fold(0.0, f64::max)
    };
    let onset = rows.iter().position(|r| r[0] >= 0.3 - 1e-9).unwrap();
    (
        largest(&rows, 1..4, &[0.0; 4]),
        largest(&rows[onset..], 2..3, &rows[onset]),
    )
}

#[test]
fn each_insect_hovers_through_sensor_noise_and_a_gust() {
    // 1 s with the sensors' default noise and a 0.3 m/s side gust at 0.3-0.4 s; gains, trim
    // and the LQR's linear model come from each parameter set, nothing is tuned per insect.
    // The PD law cancels the air's moment on the moving body (the linear model's d omega_dot /
    // d v): without it RoboBee's sideslip rolled it away (42 mm in 1 s, diverging at 1.2 s), with
    // it 7.3 mm. The position is held on the ventral eye's ground speed (tests/every_set.rs:
    // within 0.7-3.3 mm over 10 s); over this first second the velocity's correction from the
    // ventral eye sets in, and from the gust's onset the LQR strays a third to an eighth of the
    // PD's distance (MFI 0.10 against 0.83 mm). The MFI's and RoboBee's LQR stays below their
    // PD's; Drosophila's does not: its LQR strays 8.8 mm in this second against the PD's 5.5 mm
    // (the estimate misses the climb after the gust's roll; its set flies the PD law), and from
    // the gust's onset 0.93 against 1.63 mm. The noise is seeded, so the runs repeat exactly.
    for (set, pd_bound, lqr_bound, ratio, gust_ratio) in [
        ("MFI", 0.015, 0.0045, 0.8, 2.5),
        ("Drosophila", 0.04, 0.009, 0.6, 1.4),
        ("RoboBee", 0.015, 0.0045, 1.8, 3.0),
    ] {
        let (pd, pd_gust) = hover_excursions(set, 1);
        let (lqr, lqr_gust) = hover_excursions(set, 2);
        println!(
            "{set}: hover 1 s, largest excursion PD {:.2} mm, LQR {:.2} mm; from the gust's \
             onset PD {:.2} mm, LQR {:.2} mm",
            pd * 1e3,
            lqr * 1e3,
            pd_gust * 1e3,
            lqr_gust * 1e3
        );
        assert!(pd < pd_bound, "{set} PD: {pd} m");
        assert!(lqr < lqr_bound, "{set} LQR: {lqr} m");
        assert!(
            ratio * lqr <= pd,
            "{set}: LQR {lqr} m against the PD's {pd} m"
        );
        assert!(
            lqr_gust * gust_ratio < pd_gust,
            "{set}: {lqr_gust} against {pd_gust} m"
        );
    }
}

#[test]
fn the_tunnel_flight_returns_to_the_midline_after_the_gust() {
    let half_width = 0.05;
    let rows = run(
        "tunnel",
        "tunnel",
        Default::default(),
        &["time", "body.position.x", "body.position.y"],
    );
    let largest = rows
        .iter()
        .filter(|r| r[0] >= 0.3)
        .map(|r| r[2].abs())
        .fold(0.0, f64::max);
    // 5.5 mm before issue 25's continuous Kutta condition, 3.5 mm with it
    assert!(
        largest > 0.05 * half_width,
        "the gust pushes the insect off the midline: {largest} m"
    );
    // within 10% of the half-width from 0.5 s after the gust began to the end
    let late: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] >= 0.8).collect();
    let off = late.iter().map(|r| r[2].abs()).fold(0.0, f64::max);
    println!(
        "tunnel: largest offset {:.1} mm, after 0.8 s within {:.2} mm",
        largest * 1e3,
        off * 1e3
    );
    assert!(off < 0.1 * half_width, "{off} m");
    let speed = rows.last().unwrap()[1] / 1.5;
    assert!(
        (speed - 0.2).abs() < 0.04,
        "it flew down the tunnel at about the reference 0.2 m/s: {speed}"
    );
}

#[test]
fn the_lqr_law_flies_the_tunnel_closer_to_the_midline() {
    // the same flight and eyes, the along-track deviation the integral of the speed error:
    // the gust's peak offset 1.36 mm against the PD's 5.5 mm, the cruise at 0.198 m/s
    let options = vifs_master::run::Options {
        assignments: vec!["controller.law=2".into()],
        ..Default::default()
    };
    let rows = run(
        "tunnel",
        "tunnel-lqr",
        options,
        &["time", "body.position.x", "body.position.y"],
    );
    let peak = rows.iter().map(|r| r[2].abs()).fold(0.0, f64::max);
    let speed = rows.last().unwrap()[1] / 1.5;
    println!(
        "tunnel, LQR: largest offset {:.2} mm, {speed:.3} m/s",
        peak * 1e3
    );
    assert!(peak < 0.0015, "{peak} m");
    assert!((speed - 0.2).abs() < 0.04, "{speed} m/s");
}

/// Time, y and z of a 3 s tunnel flight with `assignments`.
fn tunnel_flight(name: &str, assignments: &[&str]) -> Vec<Vec<f64>> {
    let options = vifs_master::run::Options {
        stop_time: Some(3.0),
        assignments: assignments.iter().map(|a| a.to_string()).collect(),
        ..Default::default()
    };
    run(
        "tunnel",
        name,
        options,
        &["time", "body.position.y", "body.position.z"],
    )
}

#[test]
fn the_ventral_eye_holds_the_tunnel_flights_altitude_from_the_sensors_alone() {
    // issue 11: dead reckoning alone, the gyro's lag not inverted, drifts (+67 mm in 3 s); pulled
    // toward the ventral eye's clearance, the estimate holds it within 3 mm of the start after
    // the first 0.2 s (0.47 mm)
    let rows = tunnel_flight("tunnel-3s", &[]);
    let z0 = rows[0][2];
    let held = rows
        .iter()
        .filter(|r| r[0] >= 0.2)
        .map(|r| (r[2] - z0).abs())
        .fold(0.0, f64::max);
    println!(
        "tunnel 3 s: altitude within {:.2} mm of its start after 0.2 s",
        held * 1e3
    );
    assert!(held < 0.0045, "{held} m");
    let dead_reckoned = tunnel_flight(
        "tunnel-3s-no-ventral",
        &[
            "controller.ventral.enabled=false",
            "controller.estimator.gyro_bandwidth=0",
        ],
    );
    let drift = dead_reckoned.last().unwrap()[2] - z0;
    assert!(
        drift > 0.02,
        "without the ventral eye the altitude drifts: {drift} m"
    );
    // the lateral recovery no worse than before the ventral loop (7.2 mm peak), and back within
    // 2% of the half-width (1 mm; the peak, 3.2 mm, stays within 10%) 0.35 s after the gust
    // began (0.315 s)
    let half_width = 0.05;
    let peak = rows
        .iter()
        .filter(|r| r[0] >= 0.3)
        .map(|r| r[1].abs())
        .fold(0.0, f64::max);
    let recovered = rows
        .iter()
        .rev()
        .take_while(|r| r[1].abs() < 0.02 * half_width)
        .last()
        .unwrap()[0];
    println!(
        "tunnel 3 s: lateral peak {:.2} mm, back within 2% of the half-width {:.3} s after the gust",
        peak * 1e3,
        recovered - 0.3
    );
    assert!(0.02 * half_width < peak && peak < 0.0072, "{peak} m");
    assert!(recovered - 0.3 < 0.35, "{recovered} s");
}

#[test]
fn the_aerodynamics_fmu_reproduces_the_published_coefficients() {
    // Fig. 6: a wing translating at a fixed angle of attack, forces over 1/2 rho S R^2 r2^2 phi_dot^2
    let unit = Unit::load("Aerodynamics");
    for (model, alpha, c_l, c_d) in [
        (1, 45.0, 1.805, 1.704),
        (1, 90.0, 0.101, 3.461),
        (3, 45.0, 1.8, 1.9),
        (4, 45.0, 1.2, 1.4),
    ] {
        let mut i = unit.instantiate(&format!("coefficients-{model}-{alpha}"));
        i.set_integer(&[unit.vr("coefficient_model")], &[model])
            .unwrap();
        i.set_boolean(&unit.vrs(&["rotational_force", "added_mass"]), &[0, 0])
            .unwrap();
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
        Common::exit_initialization_mode(&mut i).unwrap();
        let rate = 500.0;
        i.set_real(
            &unit.vrs(&["left.stroke_rate", "left.rotation"]),
            &[rate, f64::to_radians(alpha)],
        )
        .unwrap();
        let mut y = [0.0; 2];
        i.get_real(&unit.vrs(&["left.lift", "left.drag"]), &mut y)
            .unwrap();
        let q = 0.5 * 1.2 * 0.011f64.powi(3) * 0.003 * 0.559f64.powi(2) * rate * rate;
        // 0.5%: the 20 strips' second moment of area against r2
        assert!(
            (y[0] / q - c_l).abs() < 0.005 * c_l.max(1.0) && (y[1] / q / c_d - 1.0).abs() < 0.005,
            "model {model} at {alpha}: {} {}",
            y[0] / q,
            y[1] / q
        );
    }
}

/// Largest distance from the start along any axis (hover) or off the midline (tunnel) [m].
fn excursion(package: &str, set: &str, model: i32) -> f64 {
    let options = vifs_master::run::Options {
        parameter_set: Some(set.into()),
        assignments: vec![format!("wings.model={model}")],
        ..Default::default()
    };
    let name = format!("{package}-{set}-model{model}");
    let rows = run(
        package,
        &name,
        options,
        &["body.position.x", "body.position.y", "body.position.z"],
    );
    let start = rows[0].clone();
    rows.iter()
        .map(|r| match package {
            "tunnel" => r[1].abs(),
            _ => (0..3).map(|i| (r[i] - start[i]).abs()).fold(0.0, f64::max),
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_electromechanical_wings_fly_every_closed_loop_system() {
    // model 2: the controller commands the same wingbeat parameters; the drive voltages invert
    // the resonant thorax loaded by the Aerodynamics unit's moments (air_coupling in every
    // system). Drosophila has no drive (its set refuses model 2: tests/wing_actuator.rs)
    for package in ["hover", "tunnel"] {
        for set in ["MFI", "RoboBee"] {
            let kinematic = excursion(package, set, 1);
            let electromechanical = excursion(package, set, 2);
            println!(
                "{package} {set}: largest excursion {:.2} mm kinematic, {:.2} mm electromechanical",
                kinematic * 1e3,
                electromechanical * 1e3
            );
            // compared where the kinematic flight meets the tunnel's offset target (30% of the
            // 50 mm half-width): with the controller's settings tuned on the MFI, RoboBee's and
            // Drosophila's tunnel flights stray beyond it
            let controlled = package == "hover" || kinematic < 0.3 * 0.05;
            assert!(
                !controlled || electromechanical < 2.0 * kinematic,
                "{package} {set}: {electromechanical} m against {kinematic} m"
            );
        }
    }
}

#[test]
fn the_coupled_wing_thorax_balances_its_energy() {
    // tethered, model 2, the wings loaded by the Aerodynamics unit: over whole wingbeats the
    // electrical drive power equals the structure's dissipation c phi_d^2 plus the work the air
    // takes. The air's moment M (without its added-mass term) and added inertia J_a are held over
    // each step, so the air takes -M (phi_1 - phi_0) + J_a (phi_d1^2 - phi_d0^2)/2 in a step, from
    // Aerodynamics' outputs and the stroke; sampling -(M - J_a phi_dd) phi_d instead at the
    // communication points is reported beside it
    let options = vifs_master::run::Options {
        stop_time: Some(0.1),
        assignments: vec!["wings.model=2".into()],
        ..Default::default()
    };
    let mut columns = vec!["time", "wings.power"];
    let per_wing = [
        "wings.{}.stroke",
        "wings.{}.stroke_rate",
        "wings.{}.stroke_acceleration",
        "aero.{}.stroke_moment",
        "aero.{}.stroke_added_inertia",
    ];
    let names: Vec<String> = ["left", "right"]
        .iter()
        .flat_map(|side| per_wing.iter().map(move |n| n.replace("{}", side)))
        .collect();
    columns.extend(names.iter().map(|s| s.as_str()));
    let rows = run("tethered", "energy", options, &columns);
    // the MFI thorax: c = J w0 / Q with J = k_p / n^2 / w0^2
    let w0 = 2.0 * std::f64::consts::PI * 150.0;
    let c = 122.0 / 1000f64.powi(2) / w0 / 20.0;
    // 9 wingbeats (600 steps of 0.1 ms) after the first 3; row k + 1 holds the power of the
    // step from row k
    let first = rows.iter().position(|r| r[0] > 0.02 - 1e-9).unwrap();
    let steps = &rows[first..=first + 600];
    let mean = |f: &dyn Fn(&Vec<f64>, &Vec<f64>) -> f64| {
        steps.windows(2).map(|w| f(&w[0], &w[1])).sum::<f64>() / 600.0
    };
    let h = 1e-4;
    let drive = mean(&|_, after| after[1]);
    let (mut structural, mut air, mut air_sampled) = (0.0, 0.0, 0.0);
    for w in 0..2 {
        let [angle, rate, acc, moment, inertia] = [2, 3, 4, 5, 6].map(|i| i + 5 * w);
        structural += mean(&|a, b| 0.5 * c * (a[rate].powi(2) + b[rate].powi(2)));
        air += mean(&|a, b| {
            (-a[moment] * (b[angle] - a[angle])
                + 0.5 * a[inertia] * (b[rate].powi(2) - a[rate].powi(2)))
                / h
        });
        air_sampled += mean(&|a, _| -(a[moment] - a[inertia] * a[acc]) * a[rate]);
    }
    println!(
        "coupled energy balance: drive {:.3} mW = structure {:.3} mW + air {:.3} mW ({:+.3}%); \
         the air sampled at the communication points {:.3} mW",
        drive * 1e3,
        structural * 1e3,
        air * 1e3,
        ((structural + air) / drive - 1.0) * 100.0,
        air_sampled * 1e3
    );
    assert!(air > structural, "the air takes most: {air} {structural}");
    assert!(
        ((structural + air) / drive - 1.0).abs() < 0.005,
        "{drive} {structural} {air}"
    );
}

#[test]
fn the_tunnels_eyes_at_one_millisecond_keep_the_recovery_of_the_single_rate_run() {
    // tunnel.ssp steps the eyes every 10th point (its org.vifs-fmi annotation); `--rate eyes=1`
    // runs them at every point. The peak offset and the time back within 1 mm of the midline
    // (2% of the half-width, which the gust's 3.2 mm peak leaves) agree within 2%.
    let recovery = |name: &str, rates: &[&str]| {
        let options = vifs_master::run::Options {
            rates: rates.iter().map(|r| r.to_string()).collect(),
            ..Default::default()
        };
        let rows = run("tunnel", name, options, &["time", "body.position.y"]);
        let peak = rows
            .iter()
            .filter(|r| r[0] >= 0.3)
            .map(|r| r[1].abs())
            .fold(0.0, f64::max);
        let back = rows
            .iter()
            .rev()
            .take_while(|r| r[1].abs() < 0.001)
            .last()
            .unwrap()[0];
        assert!(
            peak > 0.001 && back > 0.3,
            "the gust takes it beyond 1 mm: {peak} m"
        );
        (peak, back - 0.3)
    };
    let (peak_1, back_1) = recovery("tunnel-single-rate", &["eyes=1"]);
    let (peak_10, back_10) = recovery("tunnel-multi-rate", &[]);
    println!(
        "tunnel: peak {:.3} mm single-rate, {:.3} mm eyes at 1 ms ({:+.2}%); back after {:.4} s, {:.4} s ({:+.2}%)",
        peak_1 * 1e3,
        peak_10 * 1e3,
        (peak_10 / peak_1 - 1.0) * 100.0,
        back_1,
        back_10,
        (back_10 / back_1 - 1.0) * 100.0
    );
    assert!(
        peak_10 != peak_1,
        "the package's rate applies: the runs differ"
    );
    assert!(
        (peak_10 / peak_1 - 1.0).abs() < 0.02,
        "{peak_10} vs {peak_1}"
    );
    assert!(
        (back_10 / back_1 - 1.0).abs() < 0.02,
        "{back_10} vs {back_1}"
    );
}

#[test]
fn a_controller_on_ground_truth_is_sent_the_true_state() {
    // The master leaves the controller's true-state inputs unset while use_ground_truth is false
    // (its XML says it reads them only while true); set true, they flow: each step's estimate is
    // the true state at the step's start, so the estimate at one point is the body's position
    // at the point before, bit for bit.
    let options = vifs_master::run::Options {
        stop_time: Some(0.05),
        assignments: vec!["controller.use_ground_truth=true".into()],
        ..Default::default()
    };
    let columns = [
        "body.position.x",
        "body.position.z",
        "controller.estimate.position.x",
        "controller.estimate.position.z",
    ];
    let rows = run("hover", "ground-truth", options, &columns);
    assert!(rows.len() > 400);
    for pair in rows.windows(2) {
        assert_eq!(pair[1][2].to_bits(), pair[0][0].to_bits(), "{pair:?}");
        assert_eq!(pair[1][3].to_bits(), pair[0][1].to_bits(), "{pair:?}");
    }
    // the insect has moved (the test is not of a body at rest): it drops while the loop settles
    assert!(rows.iter().any(|r| r[1] != rows[0][1]));
}
