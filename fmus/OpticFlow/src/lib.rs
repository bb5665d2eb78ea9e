#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The OpticFlow unit: binds `vifs_physics::vision` (a striped tunnel, two lateral Reichardt eyes
//! and a ventral one) to `modeldescriptions/OpticFlow.xml`. Inside each communication step the filters advance in
//! substeps of at most 1 ms, the luminance sampled at each substep's midpoint with the pose held.

use vifs_physics::environment::Environment;
use vifs_physics::nalgebra::UnitQuaternion;
use vifs_physics::vision::{Eye, EyeGeometry, Filters, Grating, Row, Tunnel, Waveform, gaze};
use vifs_units::fmi2::{Interface, Model, StateCursor, StateVisitor, Values};
use vifs_units::interfaces::optic_flow::{INTERFACE, boolean, integer, real};

const MAX_SUBSTEP: f64 = 1e-3;
/// Work budget of one communication step, in receptor samples (substeps times receptors of
/// both eyes): about 0.2 s. A longer step is refused with the reason before anything changes.
const MAX_RECEPTOR_SAMPLES: f64 = 2e6;

#[derive(Clone)]
pub struct OpticFlow {
    scene: Tunnel,
    filters: Filters,
    /// Left, right and (if enabled) ventral, then (if enabled) the ventral across row.
    eyes: Vec<Eye>,
    /// The head's attitude in the body (a pitch about the body's y axis): the eyes look from it.
    head: UnitQuaternion<f64>,
    /// Gaze stabilisation: the time constant [s] of the low-pass through which the head follows
    /// the body's attitude (0: fixed to the body), and that filtered attitude, once started.
    stabilization: f64,
    gaze: Option<UnitQuaternion<f64>>,
    /// Left, right, ventral, ventral across, and the ventral rows' contraction.
    responses: [f64; 5],
}

impl Model for OpticFlow {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 3;

    fn new(v: &Values, _: f64) -> Result<Self, String> {
        let r = v.reals();
        let scene = scene(v)?;
        let corner = |f: f64| 1.0 / (std::f64::consts::TAU * f);
        let filters = Filters {
            photoreceptor: v.boolean[boolean::PHOTORECEPTOR_ENABLED].then(|| {
                (
                    corner(r(real::PHOTORECEPTOR_HIGH_PASS_CORNER)),
                    corner(r(real::PHOTORECEPTOR_LOW_PASS_CORNER)),
                )
            }),
            delay: r(real::DELAY_TIME_CONSTANT),
        };
        let eye = |azimuth: f64, elevation: f64, row: Row| {
            Eye::new(EyeGeometry {
                azimuth,
                elevation,
                row,
                detectors: v.integer[integer::EYE_DETECTORS] as usize,
                spacing: r(real::EYE_SPACING),
                acceptance: r(real::EYE_ACCEPTANCE),
            })
        };
        let mut eyes = vec![
            eye(
                r(real::LEFT_EYE_AZIMUTH),
                r(real::LEFT_EYE_ELEVATION),
                Row::Azimuth,
            ),
            eye(
                r(real::RIGHT_EYE_AZIMUTH),
                r(real::RIGHT_EYE_ELEVATION),
                Row::Azimuth,
            ),
        ];
        // straight down, the rows in the body's x-z plane and y-z plane: facing backward
        // (azimuth pi) the smaller elevations look forward, so front-to-back image motion reads
        // positive; facing right (azimuth -pi/2) they look left, so left-to-right motion does
        let down = -std::f64::consts::FRAC_PI_2;
        if v.boolean[boolean::VENTRAL_EYE_ENABLED] {
            eyes.push(eye(std::f64::consts::PI, down, Row::Elevation));
        }
        if v.boolean[boolean::VENTRAL_EYE_ACROSS_ENABLED] {
            if !v.boolean[boolean::VENTRAL_EYE_ENABLED] {
                return Err("ventral_eye.across.enabled needs ventral_eye.enabled".into());
            }
            eyes.push(eye(-std::f64::consts::FRAC_PI_2, down, Row::Elevation));
        }
        Ok(OpticFlow {
            scene,
            filters,
            eyes,
            head: UnitQuaternion::from_axis_angle(
                &vifs_physics::nalgebra::Vector3::y_axis(),
                r(real::HEAD_PITCH),
            ),
            stabilization: r(real::HEAD_STABILIZATION_TIME),
            gaze: None,
            responses: [0.0; 5],
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        v.real[real::LEFT_EYE_RESPONSE] = self.responses[0];
        v.real[real::RIGHT_EYE_RESPONSE] = self.responses[1];
        v.real[real::VENTRAL_EYE_RESPONSE] = self.responses[2];
        v.real[real::VENTRAL_EYE_ACROSS_RESPONSE] = self.responses[3];
        v.real[real::VENTRAL_EYE_CONTRACTION] = self.responses[4];
        Ok(())
    }

    fn do_step(&mut self, v: &Values, time: f64, step: f64) -> Result<(), String> {
        let position = v.vec3(real::POSITION);
        let body = v.attitude(real::QUATERNION);
        let gaze = gaze(self.gaze, &body, self.stabilization, step);
        self.gaze = Some(gaze);
        let attitude = gaze * self.head;
        let n = (step / MAX_SUBSTEP).ceil().max(1.0);
        let receptors: usize = self.eyes.iter().map(|e| e.geometry.detectors + 1).sum();
        if n * receptors as f64 > MAX_RECEPTOR_SAMPLES {
            return Err(format!(
                "a step of {step:.3e} s is {n:.3e} substeps of {MAX_SUBSTEP} s for {receptors} \
                 receptors, more than the {MAX_RECEPTOR_SAMPLES:.0e} receptor samples one step may take"
            ));
        }
        let n = n as usize;
        let dt = step / n as f64;
        for i in 0..n {
            let t = time + (i as f64 + 0.5) * dt;
            for (eye, response) in self.eyes.iter_mut().zip(&mut self.responses) {
                *response = eye.update(&self.scene, &position, &attitude, t, dt, &self.filters);
            }
            self.responses[4] = self.eyes[2..].iter().map(Eye::contraction).sum();
        }
        Ok(())
    }

    /// The responses and each eye's filters (the eyes themselves follow from the parameters).
    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.fields(&mut self.responses)?;
        c.option(&mut self.gaze, UnitQuaternion::identity, |c, q| {
            c.unit_quaternion(q)
        })?;
        self.eyes.iter_mut().try_for_each(|eye| eye.state(c))
    }
}

/// The tunnel the eyes see: its walls, floor and ceiling (the environment BodyDynamics touches)
/// and their gratings.
fn scene(v: &Values) -> Result<Tunnel, String> {
    let r = v.reals();
    let grating = |drift_speed: f64| Grating {
        period: r(real::GRATING_PERIOD),
        contrast: r(real::GRATING_CONTRAST),
        mean_luminance: r(real::GRATING_MEAN_LUMINANCE),
        waveform: if v.integer[integer::GRATING_WAVEFORM] == 2 {
            Waveform::Square
        } else {
            Waveform::Sine
        },
        drift_speed,
    };
    Ok(Tunnel {
        geometry: Environment::new(
            v.real_if(boolean::TUNNEL_ENABLED, real::TUNNEL_WIDTH),
            v.real_if(boolean::FLOOR_ENABLED, real::FLOOR_HEIGHT),
            v.real_if(boolean::CEILING_ENABLED, real::CEILING_HEIGHT),
        )?,
        left_wall: grating(r(real::LEFT_WALL_DRIFT_SPEED)),
        right_wall: grating(r(real::RIGHT_WALL_DRIFT_SPEED)),
        floor: grating(0.0),
        ceiling: grating(0.0),
        floor_plaid: v.boolean[boolean::FLOOR_PLAID],
        background: r(real::BACKGROUND_LUMINANCE),
    })
}

vifs_units::export_fmi2!(OpticFlow);
