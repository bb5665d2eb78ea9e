//! `vifs linearize` on the hover package, for each parameter set: the trim, the files it writes,
//! and the averaged model's eigenvalues against full flapping flight.

mod common;

use common::*;
use vifs_physics::linearize::disagreements;

#[test]
fn each_parameter_set_linearises_and_its_modes_match_full_flapping() {
    // (set, trim stroke amplitude [deg] expected, the modes checked)
    for (set, amplitude, fast) in [
        // docs/accuracy.md: the open-loop trim is a 104.2 deg stroke
        ("MFI", 104.2, f64::INFINITY),
        // ssp/Drosophila.ssv: the hover trim needs 134 deg at 218 Hz
        ("Drosophila", 134.0, f64::INFINITY),
        // RoboBee's yaw-rate mode (|lambda| T = 0.50) was 10% faster in full flapping than in the
        // second-order average (why: the test below); with issue 25's aerodynamics (the Kutta
        // condition taken over continuously, the added mass's torque complete) it is within 0.6%
        // (-61.0 against -61.3 /s) and every mode is held to 5%
        ("RoboBee", 67.4, f64::INFINITY),
    ] {
        let package = root().join("target/ssp/hover.ssp");
        let (insect, model) = vifs_cli::linearize::linearize(&package, Some(set)).unwrap();
        let trim = model.trim.commands.amplitude.to_degrees();
        assert!((trim - amplitude).abs() < 0.5, "{set}: trim {trim} deg");
        let pairs = vifs_physics::linearize::against_flapping(&insect, &model, 1).unwrap();
        let wrong = disagreements(&pairs, model.period, fast);
        assert!(
            wrong.is_empty(),
            "{set}: averaged against flapping {wrong:?}"
        );
        // the hover of each is unstable (an oscillatory pitch-surge pair, a roll-sway divergence)
        let unstable = model
            .modes()
            .iter()
            .filter(|m| m.eigenvalue.re > 0.1)
            .count();
        assert_eq!(unstable, 3, "{set}");

        let folder = root().join(format!("target/test-output/linearize-{set}"));
        vifs_cli::linearize::write(&model, set, &folder).unwrap();
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(folder.join("linear_model.json")).unwrap(),
        )
        .unwrap();
        // g through the tilt: the entry d(velocity.x)/d(tilt.y); JSON keeps 16 digits
        let entry = json["A"][3][7].as_f64().unwrap();
        assert!(
            (entry - model.a[(3, 7)]).abs() <= 1e-15 * entry.abs(),
            "{entry}"
        );
        assert_eq!(json["modes"].as_array().unwrap().len(), 12);
        let a = std::fs::read_to_string(folder.join("A.csv")).unwrap();
        assert_eq!(a.lines().count(), 13, "a header and 12 rows");
    }
}

#[test]
fn the_robobee_yaw_mode_parts_from_flapping_through_its_slender_bodys_roll() {
    // The body's inertia couples yaw and roll through the pitch rate, I_zz w_z' =
    // (I_xx - I_yy) w_x w_y + tau_z, and the pitch rate ripples at the wingbeat (the wing
    // rotations' torques at each reversal); the wings couple them back (a yaw rate changes the
    // roll torque). The second-order average keeps products of two periodic terms only to first
    // order in the ripple, and RoboBee's slender body (I_xx = 0.13 I_yy) with its large ripple
    // needs more. Measured: with I_xx = I_yy the loop is cut and the yaw mode agrees within
    // 0.6% (every mode within 5%); without the rotational force (most of the pitch ripple)
    // within 2%; with the hinges at the centre of mass' height 25% off. (That was before issue
    // 25's aerodynamics; with them the real body's yaw mode agrees within 0.6% too: the first
    // test.)
    let package = root().join("target/ssp/hover.ssp");
    let (mut insect, _) = vifs_cli::linearize::linearize(&package, Some("RoboBee")).unwrap();
    let mut inertia = insect.body.inertia();
    inertia[(0, 0)] = inertia[(1, 1)];
    let b = &insect.body;
    insect.body =
        vifs_physics::body::RigidBody::new(b.mass(), inertia, b.gravity(), b.damping()).unwrap();
    let start = vifs_physics::control::Commands {
        amplitude: insect.nominal.wings[0].stroke_amplitude,
        differential_amplitude: 0.0,
        offset: 0.0,
        split_cycle: 0.0,
    };
    let model = insect.linearize(&insect.trim(start, 0.0).unwrap()).unwrap();
    let pairs = vifs_physics::linearize::against_flapping(&insect, &model, 1).unwrap();
    let yaw = pairs
        .iter()
        .find(|(l, _)| (l.re + 58.3).abs() < 1.0)
        .expect("a yaw-rate mode near -58/s");
    println!(
        "RoboBee with I_xx = I_yy: yaw {:.2} against {:.2} /s",
        yaw.0.re, yaw.1.re
    );
    assert_eq!(disagreements(&pairs, model.period, f64::INFINITY), vec![]);
}
