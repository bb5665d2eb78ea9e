//! The visual world and the insect's motion-detecting eyes (REFERENCE §5).
//!
//! Scene: a tunnel along +x with walls at y = +w/2 (left) and y = -w/2 (right), optionally a floor
//! and a ceiling, each covered with a grating whose stripes vary along x (sine or square; period,
//! contrast, mean luminance) and may drift along x. Eyes: per side a row of receptors spaced
//! `spacing` in azimuth; each receptor's luminance is traced along its viewing ray (blurred over
//! its acceptance angle), passed through the photoreceptor's band-pass, and neighbouring
//! receptors feed Hassenstein-Reichardt detectors: `EMD = LP(A) B - A LP(B)`, with A the receptor
//! at the smaller azimuth, so image motion toward larger azimuth (leftward, counterclockwise seen
//! from above) is positive.

use nalgebra::{UnitQuaternion, Vector3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Waveform {
    Sine,
    Square,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grating {
    /// Spatial period along x [m].
    pub period: f64,
    /// Michelson contrast: the luminance swings by `contrast * mean_luminance` [1].
    pub contrast: f64,
    pub mean_luminance: f64,
    pub waveform: Waveform,
    /// Speed of the pattern along +x [m/s].
    pub drift_speed: f64,
}

impl Grating {
    /// Luminance at position x along the surface at time t.
    pub fn luminance(&self, x: f64, t: f64) -> f64 {
        let phase = std::f64::consts::TAU * (x - self.drift_speed * t) / self.period;
        let w = match self.waveform {
            Waveform::Sine => phase.sin(),
            Waveform::Square => phase.sin().signum(),
        };
        self.mean_luminance * (1.0 + self.contrast * w)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tunnel {
    pub width: f64,
    pub left_wall: Grating,
    pub right_wall: Grating,
    /// Floor and ceiling heights with their gratings, if present.
    pub floor: Option<(f64, Grating)>,
    pub ceiling: Option<(f64, Grating)>,
    /// What a ray that meets nothing sees.
    pub background: f64,
}

impl Tunnel {
    /// Luminance seen along the ray from `origin_world` in direction `direction_world` at time t.
    pub fn trace(
        &self,
        origin_world: &Vector3<f64>,
        direction_world: &Vector3<f64>,
        t: f64,
    ) -> f64 {
        let (o, d) = (origin_world, direction_world);
        let walls = [
            (d.y > 0.0).then(|| ((0.5 * self.width - o.y) / d.y, &self.left_wall)),
            (d.y < 0.0).then(|| ((-0.5 * self.width - o.y) / d.y, &self.right_wall)),
            self.floor
                .as_ref()
                .filter(|_| d.z < 0.0)
                .map(|(h, g)| ((h - o.z) / d.z, g)),
            self.ceiling
                .as_ref()
                .filter(|_| d.z > 0.0)
                .map(|(h, g)| ((h - o.z) / d.z, g)),
        ];
        walls
            .into_iter()
            .flatten()
            .filter(|(distance, _)| *distance > 0.0)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(self.background, |(distance, g)| {
                g.luminance(o.x + distance * d.x, t)
            })
    }
}

/// A first-order low-pass `tau y' = u - y`, discretised exactly for an input held over each step
/// (stable for any step).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LowPass {
    pub y: f64,
}

impl LowPass {
    pub fn step(&mut self, u: f64, dt: f64, tau: f64) -> f64 {
        self.y += (1.0 - (-dt / tau).exp()) * (u - self.y);
        self.y
    }
}

/// Time constants of the filters [s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filters {
    /// The photoreceptor band-pass: high-pass corner (tau = 1/(2 pi f)) then low-pass corner; `None`
    /// passes the luminance unfiltered.
    pub photoreceptor: Option<(f64, f64)>,
    /// The detector's delay: a first-order low-pass.
    pub delay: f64,
}

impl Filters {
    /// |H(j w)|^2 of the photoreceptor: `(w t1)^2 / (1 + (w t1)^2) / (1 + (w t2)^2)`.
    pub fn photoreceptor_gain_squared(&self, omega: f64) -> f64 {
        match self.photoreceptor {
            Some((t1, t2)) => {
                (omega * t1).powi(2) / (1.0 + (omega * t1).powi(2)) / (1.0 + (omega * t2).powi(2))
            }
            None => 1.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EyeGeometry {
    /// Viewing direction of the middle of the array, body frame [rad] (azimuth about +z from +x).
    pub azimuth: f64,
    pub elevation: f64,
    pub detectors: usize,
    /// Angle between neighbouring receptors [rad].
    pub spacing: f64,
    /// Full width at half maximum of each receptor's Gaussian acceptance [rad]; 0 is a single ray.
    pub acceptance: f64,
}

/// One eye: its receptors' filter states and its detectors' delay states.
#[derive(Clone, Debug, PartialEq)]
pub struct Eye {
    pub geometry: EyeGeometry,
    /// Per receptor: the band-pass's two low-pass states.
    receptors: Vec<(LowPass, LowPass)>,
    /// Per receptor: the detector delay of its signal.
    delayed: Vec<LowPass>,
    /// Latest filtered receptor signals and detector outputs.
    signals: Vec<f64>,
    pub detector_outputs: Vec<f64>,
    started: bool,
}

/// Offsets (azimuth, elevation, weight) sampling a Gaussian acceptance of FWHM `acceptance`.
fn acceptance_samples(acceptance: f64) -> Vec<(f64, f64, f64)> {
    if acceptance <= 0.0 {
        return vec![(0.0, 0.0, 1.0)];
    }
    let sigma = acceptance / 2.354_820_045;
    let offsets = [-1.5, -0.75, 0.0, 0.75, 1.5];
    let mut samples = Vec::new();
    for a in offsets {
        for e in offsets {
            samples.push((a * sigma, e * sigma, (-(a * a + e * e) / 2.0).exp()));
        }
    }
    let total: f64 = samples.iter().map(|s| s.2).sum();
    samples
        .into_iter()
        .map(|(a, e, w)| (a, e, w / total))
        .collect()
}

impl Eye {
    pub fn new(geometry: EyeGeometry) -> Eye {
        let n = geometry.detectors + 1;
        Eye {
            geometry,
            receptors: vec![Default::default(); n],
            delayed: vec![Default::default(); n],
            signals: vec![0.0; n],
            detector_outputs: vec![0.0; geometry.detectors],
            started: false,
        }
    }

    /// Viewing directions of the receptors, body frame, from smallest to largest azimuth.
    pub fn receptor_azimuths(&self) -> Vec<f64> {
        let g = &self.geometry;
        let n = g.detectors + 1;
        (0..n)
            .map(|i| g.azimuth + (i as f64 - 0.5 * (n - 1) as f64) * g.spacing)
            .collect()
    }

    /// Luminances the receptors see from `position_world` with attitude `attitude` at time t.
    pub fn sample(
        &self,
        scene: &Tunnel,
        position_world: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        t: f64,
    ) -> Vec<f64> {
        let samples = acceptance_samples(self.geometry.acceptance);
        self.receptor_azimuths()
            .iter()
            .map(|&azimuth| {
                samples
                    .iter()
                    .map(|&(da, de, w)| {
                        let (a, e) = (azimuth + da, self.geometry.elevation + de);
                        let direction_body =
                            Vector3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin());
                        w * scene.trace(position_world, &(attitude * direction_body), t)
                    })
                    .sum()
            })
            .collect()
    }

    /// Advances the filters by `dt` with the receptors seeing `luminance`; returns the summed
    /// detector output. On the first call the filters start in their steady state for that input
    /// (no artificial switch-on transient of the photoreceptors).
    pub fn step(&mut self, luminance: &[f64], dt: f64, filters: &Filters) -> f64 {
        if !self.started {
            for (i, &l) in luminance.iter().enumerate() {
                self.receptors[i] = (LowPass { y: l }, LowPass { y: 0.0 });
                let s = if filters.photoreceptor.is_some() {
                    0.0
                } else {
                    l
                };
                self.delayed[i] = LowPass { y: s };
                self.signals[i] = s;
            }
            self.started = true;
        }
        for (i, &l) in luminance.iter().enumerate() {
            let signal = match filters.photoreceptor {
                Some((t1, t2)) => {
                    let (slow, fast) = &mut self.receptors[i];
                    let high_passed = l - slow.step(l, dt, t1);
                    fast.step(high_passed, dt, t2)
                }
                None => l,
            };
            self.signals[i] = signal;
            self.delayed[i].step(signal, dt, filters.delay);
        }
        for k in 0..self.geometry.detectors {
            self.detector_outputs[k] =
                self.delayed[k].y * self.signals[k + 1] - self.signals[k] * self.delayed[k + 1].y;
        }
        self.detector_outputs.iter().sum()
    }
}

impl Eye {
    /// The filters' state as numbers (for FMU state serialisation); the geometry is a parameter.
    pub fn to_state(&self) -> Vec<f64> {
        let mut x = vec![if self.started { 1.0 } else { 0.0 }];
        for ((slow, fast), delayed) in self.receptors.iter().zip(&self.delayed) {
            x.extend([slow.y, fast.y, delayed.y]);
        }
        x.extend(&self.signals);
        x.extend(&self.detector_outputs);
        x
    }

    /// Restores what [`Eye::to_state`] gave, on an eye of the same geometry.
    pub fn set_state(&mut self, x: &[f64]) -> Result<(), String> {
        let n = self.receptors.len();
        if x.len() != 1 + 4 * n + self.detector_outputs.len() {
            return Err(format!(
                "eye state has {} values, expected {}",
                x.len(),
                1 + 4 * n + self.detector_outputs.len()
            ));
        }
        self.started = x[0] != 0.0;
        for i in 0..n {
            self.receptors[i] = (LowPass { y: x[1 + 3 * i] }, LowPass { y: x[2 + 3 * i] });
            self.delayed[i] = LowPass { y: x[3 + 3 * i] };
        }
        self.signals.copy_from_slice(&x[1 + 3 * n..1 + 4 * n]);
        self.detector_outputs.copy_from_slice(&x[1 + 4 * n..]);
        Ok(())
    }
}
