//! The WingActuator FMU through the `fmi` importer: the kinematic model's commanded wingbeat, and
//! the electromechanical model reaching it through drive voltages on the resonant thorax.

mod common;

use common::*;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiInstance;

const STEP: f64 = 1e-4;

fn actuator(name: &str, model: i32, amplitude: f64, offset: f64) -> (Unit, InstanceCS) {
    actuator_with(
        name,
        model,
        &[
            ("cmd.left.stroke_amplitude", amplitude),
            ("cmd.right.stroke_amplitude", amplitude),
            ("cmd.left.stroke_offset", offset),
            ("cmd.right.stroke_offset", offset),
        ],
    )
}

/// A WingActuator of `model` with the real start values `reals`, initialised.
fn actuator_with(name: &str, model: i32, reals: &[(&str, f64)]) -> (Unit, InstanceCS) {
    let unit = Unit::load("WingActuator");
    let mut i = unit.instantiate(name);
    i.set_integer(&[unit.vr("model")], &[model]).unwrap();
    let names: Vec<&str> = reals.iter().map(|r| r.0).collect();
    let values: Vec<f64> = reals.iter().map(|r| r.1).collect();
    i.set_real(&unit.vrs(&names), &values).unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
    (unit, i)
}

/// Samples `names` at every step for `beats` wingbeats of 150 Hz (1 wingbeat = 200/3 steps).
fn run(unit: &Unit, i: &mut InstanceCS, beats: usize, names: &[&str]) -> Vec<Vec<f64>> {
    let vrs = unit.vrs(names);
    (0..beats * 200 / 3)
        .map(|k| {
            let mut y = vec![0.0; names.len()];
            i.get_real(&vrs, &mut y).unwrap();
            i.do_step(k as f64 * STEP, STEP, true).unwrap();
            y
        })
        .collect()
}

fn range(rows: &[Vec<f64>], column: usize) -> (f64, f64, f64) {
    let values = rows.iter().map(|r| r[column]);
    let (min, max) = values
        .clone()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    (min, max, values.sum::<f64>() / rows.len() as f64)
}

#[test]
fn kinematic_model_flies_the_commanded_wingbeat() {
    let (unit, mut i) = actuator("kinematic", 1, 1.8, 0.2);
    let rows = run(
        &unit,
        &mut i,
        9,
        &["left.stroke", "right.stroke", "left.voltage", "power"],
    );
    let (min, max, mean) = range(&rows[rows.len() - 400..], 0);
    // sampled at 10 kHz: the extremes are within (pi f Phi/2 h)^2/2 of the true ones
    assert!(
        (max - min - 1.8).abs() < 2e-3 && (mean - 0.2).abs() < 1e-2,
        "{min} {max} {mean}"
    );
    assert!(
        rows.iter()
            .all(|r| r[0] == r[1] && r[2] == 0.0 && r[3] == 0.0)
    );
}

#[test]
fn electromechanical_model_reaches_the_commanded_stroke_through_its_drive() {
    let amplitude = 2.0 * std::f64::consts::PI / 3.0;
    let (unit, mut i) = actuator("electromechanical", 2, amplitude, 0.1);
    let names = [
        "left.stroke",
        "left.voltage",
        "power",
        "mechanical_power",
        "left.rotation",
        "left.stroke_rate",
    ];
    let rows = run(&unit, &mut i, 60, &names);
    let steady = &rows[rows.len() - 400..]; // the last 6 wingbeats
    let (min, max, mean) = range(steady, 0);
    println!(
        "electromechanical: stroke {:.1} deg peak to peak (commanded {:.1}), mean {:.2} deg",
        (max - min).to_degrees(),
        amplitude.to_degrees(),
        mean.to_degrees()
    );
    assert!(
        ((max - min) / amplitude - 1.0).abs() < 0.05,
        "peak to peak {}",
        max - min
    );
    assert!((mean - 0.1).abs() < 0.02, "mean {mean}");
    let (v_min, v_max, _) = range(steady, 1);
    assert!(
        v_max <= 150.0 && v_min >= -150.0 && v_max > 10.0,
        "{v_min} {v_max}"
    );
    // the transducer is lossless on average: mean electrical power = mean mechanical power
    let (_, _, electrical) = range(steady, 2);
    let (_, _, mechanical) = range(steady, 3);
    println!(
        "electromechanical: mean electrical power {:.2} mW, mechanical {:.2} mW",
        electrical * 1e3,
        mechanical * 1e3
    );
    assert!(mechanical > 0.0 && (electrical / mechanical - 1.0).abs() < 0.05);
    // the rotation servo follows the flip between 45 and 135 deg
    let (r_min, r_max, _) = range(steady, 4);
    assert!(
        r_min > 0.5 && r_min < 0.9 && r_max > 2.2 && r_max < 2.6,
        "{r_min} {r_max}"
    );
}

#[test]
fn the_electromechanical_state_serialises() {
    let (unit, mut a) = actuator("em-a", 2, 2.0, 0.0);
    run(&unit, &mut a, 3, &["left.stroke"]);
    let state = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&state).unwrap();
    let names = ["left.stroke", "left.stroke_rate", "left.rotation", "power"];
    let vrs = unit.vrs(&names);
    let continue_run = |i: &mut InstanceCS| {
        (200..260)
            .map(|k| {
                let mut y = vec![0.0; 4];
                i.do_step(k as f64 * STEP, STEP, true).unwrap();
                i.get_real(&vrs, &mut y).unwrap();
                y
            })
            .collect::<Vec<_>>()
    };
    let first = continue_run(&mut a);
    let (_, mut b) = actuator("em-b", 2, 1.0, 0.3);
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    fmi::traits::FmiStatus::ok(b.set_fmu_state(&restored)).unwrap();
    assert_eq!(first, continue_run(&mut b));
}

/// Times at which `column` crosses `level` upward (`up`) or downward, linearly interpolated
/// between samples `STEP` apart.
fn crossings(rows: &[Vec<f64>], column: usize, level: f64, up: bool) -> Vec<f64> {
    rows.windows(2)
        .enumerate()
        .filter(|(_, w)| {
            let (a, b) = (w[0][column] - level, w[1][column] - level);
            if up {
                a < 0.0 && b >= 0.0
            } else {
                a > 0.0 && b <= 0.0
            }
        })
        .map(|(k, w)| {
            let (a, b) = (w[0][column] - level, w[1][column] - level);
            (k as f64 + a / (a - b)) * STEP
        })
        .collect()
}

#[test]
fn the_electromechanical_wing_flips_the_commanded_timing_before_its_real_stroke_reverses() {
    // at resonance the stroke lags the voltage by 90 deg; the drive leads, so the real stroke
    // reverses when the command does, and the servo's inverse keeps the flip in step: delay
    // from mid-flip (psi = 90 deg) to the real stroke reversal = the commanded timing
    let f = 150.0;
    for timing in [0.0, 0.05, -0.05] {
        let (unit, mut i) = actuator_with(
            &format!("flip-{timing}"),
            2,
            &[
                ("cmd.left.rotation_timing", timing),
                ("cmd.right.rotation_timing", timing),
            ],
        );
        let rows = run(&unit, &mut i, 12, &["left.stroke_rate", "left.rotation"]);
        let late = |t: &f64| *t > 6.0 / f;
        // supination: the flip toward 135 deg before the front reversal
        let flips: Vec<f64> = crossings(&rows, 1, std::f64::consts::FRAC_PI_2, true)
            .into_iter()
            .filter(late)
            .collect();
        let reversals: Vec<f64> = crossings(&rows, 0, 0.0, false)
            .into_iter()
            .filter(late)
            .collect();
        assert!(flips.len() >= 4 && reversals.len() >= 4);
        for (flip, reversal) in flips.iter().zip(&reversals) {
            let delay = (reversal - flip) * f;
            println!(
                "timing {timing}: flip {:.4} cycle before the reversal",
                delay
            );
            assert!(
                (delay - timing).abs() < 0.02,
                "timing {timing}: delay {delay}"
            );
        }
    }
}

/// Fraction of the samples with a positive stroke rate.
fn forward_fraction(rows: &[Vec<f64>], column: usize) -> f64 {
    rows.iter().filter(|r| r[column] > 0.0).count() as f64 / rows.len() as f64
}

#[test]
fn a_split_cycle_beyond_the_voltage_keeps_its_side_and_is_reported_once() {
    let names = [
        "left.stroke_rate",
        "left.voltage",
        "left.required_voltage",
        "asymmetry_scale",
        "amplitude_scale",
    ];
    let split = |name: &str, amplitude_deg: f64, split_cycle: f64| {
        let amplitude = f64::to_radians(amplitude_deg);
        let (unit, mut i) = actuator_with(
            name,
            2,
            &[
                ("cmd.left.split_cycle", split_cycle),
                ("cmd.left.stroke_amplitude", amplitude),
            ],
        );
        let rows = run(&unit, &mut i, 15, &names);
        rows[rows.len() - 600..].to_vec() // the last 9 wingbeats
    };
    // 60 deg needs 144 V: the forward stroke takes the commanded 0.40 of the cycle
    let rows = split("split-60", 60.0, 0.2);
    let fraction = forward_fraction(&rows, 0);
    let (_, required, _) = range(&rows, 2);
    println!("split cycle 0.2 at 60 deg: forward fraction {fraction:.3}, up to {required:.0} V");
    assert!((fraction - 0.40).abs() < 0.02, "{fraction}");
    assert_eq!((range(&rows, 3).0, range(&rows, 4).0), (1.0, 1.0));
    assert!(
        messages("split-60")
            .iter()
            .all(|m| m.level != log::Level::Warn)
    );
    // 120 deg needs 297 V (and 519 V at 0.3): the drive flies the largest split cycle the
    // 150 V allow, 0.104, on the commanded side (clipped, it gave 0.576 for 0.40 commanded)
    for (name, s, scale) in [("split-120", 0.2, 0.521), ("split-120-back", -0.3, 0.347)] {
        let rows = split(name, 120.0, s);
        let (_, required, _) = range(&rows, 2);
        let (_, applied, _) = range(&rows, 1);
        let fraction = forward_fraction(&rows, 0);
        let (asymmetry, amplitude) = (range(&rows, 3).2, range(&rows, 4).2);
        println!(
            "split cycle {s} at 120 deg: up to {required:.0} V, forward fraction {fraction:.3}, \
             asymmetry scale {asymmetry:.3}"
        );
        assert!(required < 152.0 && applied <= 150.0, "{required} {applied}");
        assert!(
            (fraction - (1.0 - 0.104 * s.signum()) / 2.0).abs() < 0.01,
            "{fraction}"
        );
        assert!(
            (asymmetry - scale).abs() < 0.005 && amplitude == 1.0,
            "{asymmetry}"
        );
        // one warning for the episode, not one per wingbeat
        let warnings: Vec<_> = messages(name)
            .into_iter()
            .filter(|m| m.level == log::Level::Warn)
            .collect();
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0]
                .message
                .contains("more than actuator.max_voltage = 150 V"),
            "{}",
            warnings[0].message
        );
    }
}

#[test]
fn a_new_saturation_episode_warns_again() {
    let (unit, mut i) = actuator("episodes", 2, 2.0 * std::f64::consts::PI / 3.0, 0.0);
    let split = unit.vr("cmd.left.split_cycle");
    let warnings = || {
        messages("episodes")
            .iter()
            .filter(|m| m.level == log::Level::Warn)
            .count()
    };
    let mut t = 0.0;
    for (s, expected) in [(0.2, 1), (0.25, 1), (0.0, 1), (-0.2, 2)] {
        i.set_real(&[split], &[s]).unwrap();
        for _ in 0..200 {
            i.do_step(t, STEP, true).unwrap();
            t += STEP;
        }
        assert_eq!(warnings(), expected, "after split cycle {s}");
    }
}

#[test]
fn a_set_without_a_drive_refuses_the_electromechanical_model_with_the_reason() {
    let unit = Unit::load("WingActuator");
    let mut i = unit.instantiate("no-drive");
    i.set_integer(&[unit.vr("model")], &[2]).unwrap();
    i.set_boolean(&[unit.vr("actuator.available")], &[0])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    assert!(Common::exit_initialization_mode(&mut i).is_err());
    let message = last_message("no-drive");
    assert!(
        message.contains("actuator.available = false") && message.contains("model = 1"),
        "{message}"
    );
    // the kinematic wings fly without one
    let mut i = unit.instantiate("no-drive-kinematic");
    i.set_boolean(&[unit.vr("actuator.available")], &[0])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
}

#[test]
fn the_drive_voltage_is_continuous_when_the_command_changes() {
    // an offset change of 10 deg and 150 -> 160 Hz taken up at a wingbeat boundary: the largest
    // change of the voltage between communication points shrinks with the step, as it does for a
    // continuous voltage (it jumped 65.9 V and 32.6 V when the volts per radian and the bias
    // switched at the boundary, whatever the step)
    let largest_change = |step: f64| {
        let (unit, mut i) = actuator(
            &format!("continuous-{step}"),
            2,
            2.0 * std::f64::consts::PI / 3.0,
            0.0,
        );
        let vrs = unit.vrs(&["left.voltage", "cmd.left.stroke_offset", "cmd.frequency"]);
        let (change_at, end) = ((0.07 / step) as usize, (0.1 / step) as usize);
        let mut voltages = Vec::new();
        for k in 0..end {
            if k == change_at {
                i.set_real(&vrs[1..], &[10f64.to_radians(), 160.0]).unwrap();
            }
            let mut y = [0.0];
            i.get_real(&vrs[..1], &mut y).unwrap();
            voltages.push(y[0]);
            i.do_step(k as f64 * step, step, true).unwrap();
        }
        voltages[change_at..]
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (largest_change(STEP), largest_change(STEP / 10.0));
    println!(
        "largest voltage change in one step across the change: {coarse:.2} V at 0.1 ms, {fine:.2} V at 0.01 ms"
    );
    assert!(fine < 0.15 * coarse, "{fine} V against {coarse} V");
}

#[test]
fn power_counts_the_charge_of_every_voltage_change() {
    // +15 deg offset at 120 deg needs 167 V: the drive flies 12.8 deg within the 150 V
    let (unit, mut i) = actuator(
        "at-the-limit",
        2,
        2.0 * std::f64::consts::PI / 3.0,
        15f64.to_radians(),
    );
    let rows = run(
        &unit,
        &mut i,
        30,
        &[
            "left.voltage",
            "right.voltage",
            "power",
            "mechanical_power",
            "left.required_voltage",
            "asymmetry_scale",
        ],
    );
    let (_, v_max, _) = range(&rows, 0);
    let (_, required, _) = range(&rows, 4);
    let (scale, _, _) = range(&rows, 5);
    assert!(
        v_max > 140.0 && v_max <= 150.0 && required <= 151.0 && scale < 0.9,
        "{v_max} {required} {scale}"
    );
    // each step's electrical energy is the charge C (V1^2 - V0^2)/2 of both actuators plus the
    // work on the wings
    let capacitance = 1e-8;
    // (row k holds the outputs after step k - 1, which took the voltages of row k - 1 to row k)
    for w in rows.windows(2) {
        let (before, after) = (&w[0], &w[1]);
        let charge: f64 = (0..2)
            .map(|s| 0.5 * capacitance * (after[s].powi(2) - before[s].powi(2)))
            .sum();
        let drawn = (after[2] - after[3]) * STEP;
        assert!(
            (drawn - charge).abs() < 1e-12,
            "{drawn} J against {charge} J"
        );
    }
    // over whole wingbeats the charge cancels: mean electrical = mean mechanical power
    let last = &rows[rows.len() - 600..];
    let (_, _, electrical) = range(last, 2);
    let (_, _, mechanical) = range(last, 3);
    println!(
        "at the limit: mean electrical {:.3} mW, mechanical {:.3} mW",
        electrical * 1e3,
        mechanical * 1e3
    );
    assert!(
        (electrical / mechanical - 1.0).abs() < 0.005,
        "{electrical} {mechanical}"
    );
}

/// Mean yaw torque [N m] of the Aerodynamics unit on the wings of a WingActuator of `model`
/// (air-coupled) flying a differential split cycle (left +s, right -s) at the 120 deg default,
/// over wingbeats 4-12 (the body held still).
fn yaw_torque(name: &str, model: i32, s: f64) -> f64 {
    let per_side = |names: &[String]| -> Vec<String> {
        ["left", "right"]
            .iter()
            .flat_map(|s| names.iter().map(move |v| format!("{s}.{v}")))
            .collect()
    };
    // each angle, its rate and its acceleration; the air's moments and added inertia
    let kinematics: Vec<String> = ["stroke", "rotation"]
        .iter()
        .flat_map(|q| ["", "_rate", "_acceleration"].map(|d| format!("{q}{d}")))
        .collect();
    let air = ["stroke_moment", "rotation_moment", "stroke_added_inertia"].map(String::from);
    let (wing_names, air_names) = (per_side(&kinematics), per_side(&air));
    let refs = |u: &Unit, n: &[String]| u.vrs(&n.iter().map(String::as_str).collect::<Vec<_>>());
    let (wings, mut w) = actuator_with(
        name,
        model,
        &[("cmd.left.split_cycle", s), ("cmd.right.split_cycle", -s)],
    );
    let aero = Unit::load("Aerodynamics");
    let mut a = aero.ready(&format!("{name}-aero"), None);
    let (wing_out, wing_in) = (refs(&wings, &wing_names), refs(&aero, &wing_names));
    let (air_out, air_in) = (refs(&aero, &air_names), refs(&wings, &air_names));
    let torque = aero.vr("torque.z");
    let mut yaw = Vec::new();
    let (mut kin, mut load) = (vec![0.0; 12], vec![0.0; 6]);
    for k in 0..12 * 200 / 3 {
        w.get_real(&wing_out, &mut kin).unwrap();
        a.set_real(&wing_in, &kin).unwrap();
        a.get_real(&air_out, &mut load).unwrap();
        w.set_real(&air_in, &load).unwrap();
        let mut z = [0.0];
        a.get_real(&[torque], &mut z).unwrap();
        if k >= 4 * 200 / 3 {
            yaw.push(z[0]);
        }
        let t = k as f64 * STEP;
        w.do_step(t, STEP, true).unwrap();
        a.do_step(t, STEP, true).unwrap();
    }
    yaw.iter().sum::<f64>() / yaw.len() as f64
}

#[test]
fn the_yaw_torque_grows_with_the_split_cycle_through_the_voltage_limit() {
    // the electromechanical drive, coupled to the air, at the 120 deg default: the split cycle
    // saturates the 150 V beyond about 0.1, where the clipped drive reversed the torque; flown
    // within the limit the torque levels off at the largest split cycle the voltage allows
    let splits: Vec<f64> = (-6..=6).map(|i| 0.05 * i as f64).collect();
    let torques: Vec<f64> = splits
        .iter()
        .map(|&s| yaw_torque(&format!("yaw-{s:+.2}"), 2, s))
        .collect();
    let largest = torques.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    for (s, t) in splits.iter().zip(&torques) {
        println!("split cycle {s:+.2}: yaw torque {:+.3} nN m", t * 1e9);
    }
    // the sign of the kinematic wings' torque at +0.1
    let kinematic = yaw_torque("yaw-kinematic", 1, 0.1);
    println!("kinematic wings at +0.10: {:+.3} nN m", kinematic * 1e9);
    for (i, pair) in torques.windows(2).enumerate() {
        let rise = (pair[1] - pair[0]) * kinematic.signum();
        assert!(
            rise > -0.01 * largest,
            "the torque falls between split cycles {} and {}: {pair:?}",
            splits[i],
            splits[i + 1]
        );
    }
    // strictly growing where the command fits, the same sign as the kinematic wings'
    let at = |s: f64| torques[splits.iter().position(|x| (x - s).abs() < 1e-9).unwrap()];
    let sign = kinematic.signum();
    assert!(at(0.1) * sign > 0.0 && (at(0.1) - at(0.05)) * sign > 0.1 * largest);
    assert!(at(0.3) * at(0.1) > 0.0 && at(-0.3) * at(0.1) < 0.0);
}

/// The mean over the last 0.1 s of a 0.3 s hover of `set` under the electromechanical wings
/// (air-coupled) of each of `columns`.
fn hover_on_the_drive(set: &str, columns: &[&str]) -> Result<Vec<f64>, String> {
    let csv = root().join(format!("target/test-output/wing-actuator-power-{set}.csv"));
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    let options = vifs_master::run::Options {
        stop_time: Some(0.3),
        parameter_set: Some(set.into()),
        assignments: vec!["wings.model=2".into()],
        output: Some(csv.clone()),
        variables: columns.iter().map(|c| c.to_string()).collect(),
        ..Default::default()
    };
    vifs_master::run::simulate(&root().join("target/ssp/hover.ssp"), &options)
        .map_err(|e| e.to_string())?;
    let table = vifs_master::table::Table::load(&csv)?;
    let column = |name: &str| -> Vec<f64> {
        let i = table.names.iter().position(|n| n == name).unwrap();
        match &table.columns[i] {
            vifs_master::table::Column::Float(v) => v.clone(),
            other => panic!("{name}: {other:?}"),
        }
    };
    let time = column("time");
    Ok(columns
        .iter()
        .map(|c| {
            let late: Vec<f64> = column(c)
                .into_iter()
                .zip(&time)
                .filter(|(_, t)| **t >= 0.2)
                .map(|(x, _)| x)
                .collect();
            late.iter().sum::<f64>() / late.len() as f64
        })
        .collect())
}

#[test]
fn at_hover_trim_the_drive_draws_what_the_air_and_the_wings_need() {
    // electrical power within 3x of the aerodynamic plus inertial power: at least the air's,
    // at most three times the air's and the inertia's together (below their sum the thorax's
    // elasticity returns the inertial power, as a resonant drive should; the MFI thorax on
    // Drosophila drew 500 times the air's). The hover flown through the FMUs draws what
    // `vifs info` gives for the trim, within 15% (the coupled air against the drive's model)
    let package = root().join("target/ssp/hover.ssp");
    for set in ["MFI", "RoboBee"] {
        let (trim, balance) = vifs_cli::info::power_balance(&package, set).unwrap();
        let flown = hover_on_the_drive(
            set,
            &["wings.power", "controller.cmd.left.stroke_amplitude"],
        )
        .unwrap();
        let electrical = flown[0] / 2.0;
        println!(
            "{set} at {:.1} deg: {:.3} mW a wing drawn in hover, {balance:?} at the trim",
            trim.stroke_amplitude.to_degrees(),
            electrical * 1e3
        );
        assert!(
            (flown[1] / trim.stroke_amplitude - 1.0).abs() < 0.02,
            "{flown:?} {trim:?}"
        );
        assert!(
            (electrical / balance.electrical - 1.0).abs() < 0.15,
            "{electrical} {balance:?}"
        );
        let needed = balance.aerodynamic + balance.inertial;
        assert!(
            electrical >= balance.aerodynamic && electrical <= 3.0 * needed,
            "{set}: {electrical} W against {balance:?}"
        );
        assert!(balance.peak_voltage < 0.5 * 150.0, "{set}: room to control");
    }
    // Drosophila has no drive: refused, with the reason
    let refusal = hover_on_the_drive("Drosophila", &["wings.power"]).unwrap_err();
    assert!(refusal.contains("actuator.available = false"), "{refusal}");
    let reason = vifs_cli::info::power_balance(&package, "Drosophila").unwrap_err();
    assert!(reason.contains("flight muscles"), "{reason}");
}
