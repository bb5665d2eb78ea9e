//! The wingbeat-averaged linear model of the MFI against full flapping flight: the eigenvalues
//! of A against the Floquet exponents of the flapping map, found by central differences over
//! the initial state of flights of one wingbeat.

use vifs_physics::control::Commands;
use vifs_physics::linearize::{FlappingInsect, against_flapping, disagreements};
use vifs_physics::mfi;

#[test]
fn the_mfi_hovers_on_its_trim_and_its_modes_match_full_flapping() {
    let flight = mfi::free_flight();
    let insect = FlappingInsect {
        wings: flight.wings,
        body: flight.body,
        nominal: flight.command,
        rotation_duration: flight.rotation_duration,
    };
    let start = Commands {
        amplitude: insect.nominal.wings[0].stroke_amplitude,
        differential_amplitude: 0.0,
        offset: 0.0,
        split_cycle: 0.0,
    };
    let trim = insect.trim(start, 0.0).unwrap();
    // docs/accuracy.md: the open-loop trim is a 104.2 deg stroke; symmetric wings need no offset or pitch
    let amplitude = trim.commands.amplitude.to_degrees();
    assert!((amplitude - 104.2).abs() < 0.5, "{amplitude} deg");
    assert!(trim.commands.offset.abs() < 1e-9 && trim.attitude.angle() < 1e-9);
    let model = insect.linearize(&trim).unwrap();
    let modes = model.modes();
    // the MFI's hover is unstable: an oscillatory pitch-surge pair and a roll-sway divergence
    let unstable: Vec<_> = modes
        .iter()
        .filter(|m| m.unstable() && m.eigenvalue.re > 0.1)
        .collect();
    assert_eq!(unstable.len(), 3, "{modes:?}");
    let pairs = against_flapping(&insect, &model, 1).unwrap();
    for (lambda, flapping) in &pairs {
        println!("{lambda:.3} against {flapping:.3}");
    }
    // every mode, the fastest (roll damping, |lambda| T = 0.43) included
    assert_eq!(disagreements(&pairs, model.period, f64::INFINITY), vec![]);
}

#[test]
fn the_lqr_of_the_mfi_stabilises_its_sampled_model_and_holds_the_trim_at_rest() {
    use vifs_physics::control::{Lqr, LqrWeights};
    use vifs_physics::lqr::spectral_radius;
    let model = mfi::insect_model().linear_model().unwrap();
    let weights = LqrWeights {
        position: 5e-4,
        velocity: 0.02,
        tilt: 0.2,
        angular_velocity: 10.0,
        stroke: 0.07,
        split_cycle: 0.05,
    };
    let lqr = Lqr::design(model.clone(), &weights).unwrap();
    let (a, b) = Lqr::sampled(&model);
    let k = nalgebra::DMatrix::from_column_slice(4, a.ncols(), lqr.gain.as_slice());
    let (open, closed) = (spectral_radius(&a), spectral_radius(&(&a - &b * &k)));
    println!("MFI sampled once per wingbeat: |mu| open loop {open:.4}, closed {closed:.4}");
    // the hover's divergence (12.8/s) and pitch oscillation are unstable in the sampled model
    assert!(open > 1.05 && closed < 0.95, "{open} {closed}");
    // at the trim with the trim's commands the law asks for the trim
    let at_rest = lqr.commands(&nalgebra::SVector::zeros(), &model.trim.commands);
    assert_eq!(at_rest, model.trim.commands);
}

#[test]
fn the_pd_laws_design_is_the_full_linearisations_to_the_bit() {
    // the PD loops compute 3 of A's 12 columns: each as the full linearisation has it
    let model = mfi::insect_model();
    let controller = vifs_physics::control::Controller::with_velocity_moment(model).unwrap();
    let linear = model.linear_model().unwrap();
    let block = linear.a.fixed_view::<3, 3>(9, 3).into_owned();
    let moment = controller.velocity_moment.unwrap();
    let bits = |m: &nalgebra::Matrix3<f64>| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&moment), bits(&block), "{moment} against {block}");
    assert_eq!(controller.trim_torque, model.torque(&linear.trim.commands));
}
