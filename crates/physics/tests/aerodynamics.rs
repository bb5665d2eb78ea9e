//! The blade-element model against closed forms and geometry (REFERENCE §2), with no FMI.

use std::f64::consts::{FRAC_PI_4, PI};

use vifs_physics::Vector3;
use vifs_physics::aero::{BladeElementModel, CoefficientModel, Planform};
use vifs_physics::wing::{Side, WingKinematics};

/// The MFI defaults of the Aerodynamics unit: R 11 mm, c 3 mm, r1 0.5, r2 0.559, 20 strips.
const LENGTH: f64 = 0.011;
const CHORD: f64 = 0.003;
const RHO: f64 = 1.2;
const R1: f64 = 0.5;
const R2: f64 = 0.559;

fn mfi(planform: Planform, strips: usize) -> BladeElementModel {
    BladeElementModel::new(
        RHO,
        LENGTH,
        CHORD,
        planform,
        0.25,
        Vector3::new(0.0, 0.002, 0.001),
        0.0,
        CoefficientModel::Dickinson1999,
        strips,
    )
    .unwrap()
}

/// phi = Phi/2 cos(2 pi f t), psi = 45 deg on the forward and 135 deg on the backward stroke.
fn hover_kinematics(t: f64, f: f64, amplitude: f64) -> WingKinematics {
    let w = 2.0 * PI * f;
    let stroke_rate = -0.5 * amplitude * w * (w * t).sin();
    WingKinematics {
        stroke: 0.5 * amplitude * (w * t).cos(),
        stroke_rate,
        stroke_acceleration: -0.5 * amplitude * w * w * (w * t).cos(),
        rotation: if stroke_rate >= 0.0 {
            FRAC_PI_4
        } else {
            3.0 * FRAC_PI_4
        },
        ..Default::default()
    }
}

fn still() -> Vector3<f64> {
    Vector3::zeros()
}

#[test]
fn hovering_stroke_matches_the_closed_form_within_one_percent() {
    // F = 1/2 rho C_L S R^2 r2^2 <phi_dot^2>, <phi_dot^2> = (pi f Phi)^2 / 2, per wing.
    let (f, amplitude) = (150.0, 120f64.to_radians());
    let c_l = 0.225 + 1.58 * (2.13 * 45.0 - 7.20f64).to_radians().sin();
    let closed_form = 0.5
        * RHO
        * c_l
        * (LENGTH * CHORD)
        * LENGTH
        * LENGTH
        * R2
        * R2
        * (PI * f * amplitude).powi(2)
        / 2.0;
    let model = mfi(Planform::Beta { r1: R1, r2: R2 }, 20);
    let n = 2000;
    let (mut translational, mut total) = (0.0, 0.0);
    for i in 0..n {
        let t = (i as f64 + 0.5) / (n as f64 * f);
        let w = model.wing_force(
            Side::Left,
            &hover_kinematics(t, f, amplitude),
            &still(),
            &still(),
        );
        translational += w.terms.translational.z / n as f64;
        total += w.lift / n as f64;
    }
    assert!(
        (translational / closed_form - 1.0).abs() < 0.01,
        "{translational} vs {closed_form}"
    );
    // Added mass averages out over a symmetric stroke; with psi held there is no rotational force.
    assert!(
        (total / closed_form - 1.0).abs() < 0.01,
        "{total} vs {closed_form}"
    );
    // Both wings lift about 1.3 times the MFI's 100 mg weight (REFERENCE §3: about 1.1-1.3).
    let ratio = 2.0 * total / (100e-6 * 9.81);
    assert!((1.1..1.5).contains(&ratio), "lift/weight {ratio}");
}

#[test]
fn rotational_force_follows_its_formula() {
    // A rectangular wing at phi = 0 translating at phi_dot and pitching at psi_dot:
    // F = C_rot rho c^2 phi_dot psi_dot integral(r dr) = pi (3/4 - x0) rho c^2 phi_dot psi_dot R^2 / 2.
    let mut model = mfi(Planform::Uniform, 20);
    model.added_mass = false;
    let (phi_dot, psi_dot) = (400.0, 3000.0);
    let kinematics = WingKinematics {
        stroke_rate: phi_dot,
        rotation: FRAC_PI_4,
        rotation_rate: psi_dot,
        ..Default::default()
    };
    let w = model.wing_force(Side::Left, &kinematics, &still(), &still());
    let expected =
        PI * (0.75 - 0.25) * RHO * CHORD * CHORD * phi_dot * psi_dot * LENGTH * LENGTH / 2.0;
    assert!((w.terms.rotational.norm() / expected - 1.0).abs() < 1e-12);
    // Normal to the wing, and pitching up (advanced rotation) adds lift.
    let normal = Vector3::new(-1.0, 0.0, 1.0) / 2f64.sqrt();
    assert!((w.terms.rotational.normalize() - normal).norm() < 1e-12);
    assert!(w.terms.rotational.z > 0.0);
    // Reversed pitch rate reverses it; x0 = 3/4 cancels it.
    let k2 = WingKinematics {
        rotation_rate: -psi_dot,
        ..kinematics
    };
    assert!(
        model
            .wing_force(Side::Left, &k2, &still(), &still())
            .terms
            .rotational
            .z
            < 0.0
    );
    model.rotation_axis = 0.75;
    assert!(
        model
            .wing_force(Side::Left, &kinematics, &still(), &still())
            .terms
            .rotational
            .norm()
            < 1e-15
    );
}

#[test]
fn added_mass_matches_sane_and_dickinson() {
    // Sane & Dickinson 2001 for a wing with x0 = 1/4 (rectangular, so integral(r c^2) = c^2 R^2/2
    // and integral(c^3) = c^3 R): F = rho pi/4 c^2 R^2/2 (phi_dd sin psi + phi_d psi_d cos psi)
    //                                + rho pi/16 c^3 R psi_dd.
    let model = mfi(Planform::Uniform, 20);
    let k = WingKinematics {
        stroke_rate: 300.0,
        stroke_acceleration: 4e5,
        rotation: 1.0,
        rotation_rate: 2000.0,
        rotation_acceleration: 3e6,
        ..Default::default()
    };
    let w = model.wing_force(Side::Right, &k, &still(), &still());
    let expected = RHO * PI / 4.0 * CHORD * CHORD * LENGTH * LENGTH / 2.0
        * (k.stroke_acceleration * k.rotation.sin()
            + k.stroke_rate * k.rotation_rate * k.rotation.cos())
        + RHO * PI / 16.0 * CHORD.powi(3) * LENGTH * k.rotation_acceleration;
    assert!(
        (w.terms.added_mass.norm() / expected.abs() - 1.0).abs() < 1e-12,
        "{} {expected}",
        w.terms.added_mass.norm()
    );
}

#[test]
fn mirror_symmetric_kinematics_give_no_side_force_roll_or_yaw() {
    let model = mfi(Planform::Beta { r1: R1, r2: R2 }, 20);
    let air = Vector3::new(0.4, 0.0, -0.2);
    let pitch_rate = Vector3::new(0.0, 3.0, 0.0);
    for i in 0..50 {
        let k = hover_kinematics(i as f64 / (50.0 * 150.0), 150.0, 2.0);
        let l = model.wing_force(Side::Left, &k, &air, &pitch_rate);
        let r = model.wing_force(Side::Right, &k, &air, &pitch_rate);
        let (force, torque) = (l.force_body + r.force_body, l.torque_body + r.torque_body);
        let scale = force.norm().max(1e-9);
        assert!(force.y.abs() < 1e-12 * scale, "side force {}", force.y);
        assert!(
            torque.x.abs() < 1e-12 * scale * LENGTH && torque.z.abs() < 1e-12 * scale * LENGTH,
            "{torque:?}"
        );
    }
}

#[test]
fn body_motion_changes_the_local_angle_of_attack_as_geometry_says() {
    let beta = 0.5; // stroke plane tipped forward-down
    let mut model = mfi(Planform::Beta { r1: R1, r2: R2 }, 20);
    model.stroke_plane_angle = beta;
    let radius = R2 * LENGTH;
    let phi_dot = 300.0;
    let k = WingKinematics {
        stroke_rate: phi_dot,
        rotation: FRAC_PI_4,
        ..Default::default()
    };
    // At phi = 0 the span is lateral, so chord and motion both lie in the body x-z plane: the
    // angle of attack is the difference of their elevation angles.
    let elevation = |v: Vector3<f64>| v.z.atan2(v.x);
    let stroke_dir = Vector3::new(beta.cos(), 0.0, -beta.sin());
    let normal = Vector3::new(beta.sin(), 0.0, beta.cos());
    let chord = stroke_dir * FRAC_PI_4.cos() + normal * FRAC_PI_4.sin();
    for air in [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.5, 0.0, 0.0),
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(-0.8, 0.0, -0.6),
    ] {
        let motion = air + stroke_dir * (phi_dot * radius);
        let expected = (elevation(chord) - elevation(motion)).abs();
        let got = model
            .wing_force(Side::Left, &k, &air, &still())
            .angle_of_attack;
        assert!(
            (got - expected).abs() < 1e-12,
            "air {air:?}: {got} vs {expected}"
        );
    }
    // Climbing (air from above) lowers the angle of attack on the forward stroke.
    let climb = model
        .wing_force(Side::Left, &k, &Vector3::new(0.0, 0.0, 1.0), &still())
        .angle_of_attack;
    let hover = model
        .wing_force(Side::Left, &k, &still(), &still())
        .angle_of_attack;
    assert!(climb < hover);
    // A body rate is felt the same way: rolling right-wing-down (+x) lifts the left wing.
    let roll = model
        .wing_force(Side::Left, &k, &still(), &Vector3::new(20.0, 0.0, 0.0))
        .angle_of_attack;
    assert!(roll < hover);
}

#[test]
fn torques_use_the_spanwise_centre_of_pressure_not_r2() {
    // For constant alpha the translational force's centre of pressure is at R r3^3 / r2^2.
    let planform = Planform::Beta { r1: R1, r2: R2 };
    let mut model = mfi(planform, 20);
    model.added_mass = false;
    model.hinge_left_body = Vector3::zeros();
    let k = WingKinematics {
        stroke_rate: 500.0,
        rotation: FRAC_PI_4,
        ..Default::default()
    };
    let w = model.wing_force(Side::Left, &k, &still(), &still());
    let expected = LENGTH * planform.moment(3) / planform.moment(2);
    assert!(
        (w.center_of_pressure_body.y / expected - 1.0).abs() < 0.01,
        "{} vs {expected}",
        w.center_of_pressure_body.y
    );
    // The roll torque of the lift is the lift times that arm: about a quarter more than the
    // seed's force applied at R r2 (r3^3 / r2^3 = 1.24 here).
    let roll = w.torque_body.x;
    assert!((roll / (w.force_body.z * expected) - 1.0).abs() < 0.01);
    assert!(roll / (w.force_body.z * R2 * LENGTH) > 1.2);
}
