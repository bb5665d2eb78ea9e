//! The visual world and the insect's motion-detecting eyes (docs/physics.md, Sensors).
//!
//! Scene: the surfaces of [`crate::environment`] (a tunnel along +x with walls at y = +w/2 (left)
//! and y = -w/2 (right), optionally a floor and a ceiling), each covered with a grating whose
//! stripes vary along x (sine or square; period, contrast, mean luminance) and may drift along x. Eyes: per side a row of receptors spaced
//! `spacing` in azimuth; each receptor's luminance is traced along its viewing ray (blurred over
//! its acceptance angle), passed through the photoreceptor's band-pass, and neighbouring
//! receptors feed Hassenstein-Reichardt detectors: `EMD = LP(A) B - A LP(B)`, with A the receptor
//! at the smaller azimuth, so image motion toward larger azimuth (leftward, counterclockwise seen
//! from above) is positive.

use std::f64::consts::{FRAC_1_PI, PI, SQRT_2, TAU};

use nalgebra::{UnitQuaternion, Vector3};

use crate::environment::{Environment, Surface};
use crate::state::StateVisitor;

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
        self.blurred_luminance(x, 0.0, t)
    }

    /// Luminance at x averaged over a Gaussian of standard deviation `sigma` along x: the stripes
    /// vary along x only, so a receptor's blur is this 1-D convolution, in closed form (a sine
    /// keeps its phase and loses contrast by `exp(-(k sigma)^2 / 2)`; a square wave's edges
    /// become error functions).
    pub fn blurred_luminance(&self, x: f64, sigma: f64, t: f64) -> f64 {
        let k = TAU / self.period;
        let phase = k * (x - self.drift_speed * t);
        let w = match self.waveform {
            Waveform::Sine => {
                let exponent = -0.5 * (k * sigma).powi(2);
                // where the attenuation underflows to 0 (a receptor's footprint on a far or grazed
                // surface spans many stripes), neither it (libm's slow path) nor the sine is needed
                if exponent < EXP_UNDERFLOWS {
                    0.0
                } else {
                    exponent.exp() * phase.sin()
                }
            }
            Waveform::Square => blurred_square_wave(phase, k * sigma),
        };
        self.mean_luminance * (1.0 + self.contrast * w)
    }
}

/// Below this, `exp` is 0 in double precision (its least subnormal is `exp(-744.4)`).
const EXP_UNDERFLOWS: f64 = -746.0;

/// The Gaussian's reach in standard deviations: an edge farther away changes a blurred square
/// wave by `erfc(8.5 / sqrt 2)`, below 1e-16.
const REACH: f64 = 8.5;

/// Up to this blur (in phase) a square wave's blur is summed over its edges, beyond it over its
/// harmonics: about where the two cost the same (two error functions against some 12 terms).
/// Below `pi / REACH`, only the two edges nearest a point count.
const EDGES_UP_TO: f64 = 0.35;
const _: () = assert!(EDGES_UP_TO < PI / REACH);

/// `sign(sin(phase))` convolved with a Gaussian of standard deviation `s` (in phase). Write
/// `phase = m pi + r` with `|r| <= pi/2`: the sharp wave there is `(-1)^m sign(r)`, and pairing
/// the edges at `+-n pi` about the nearest one gives, for `a = |r|` and `c = s sqrt 2`,
/// `erf(a / c) + sum_{n >= 1} (-1)^n [erfc((n pi - a) / c) - erfc((n pi + a) / c)]`; up to
/// [`EDGES_UP_TO`] only `erf(a / c) - erfc((pi - a) / c)` is within [`REACH`] s, and the second
/// term only if `a > pi - REACH s` (never below s = 0.18). For a wider blur, the Fourier series
/// `4/pi sum_{j odd} sin(j phase) exp(-(j s)^2 / 2) / j` converges in a few terms.
fn blurred_square_wave(phase: f64, s: f64) -> f64 {
    if s <= 0.0 {
        return phase.sin().signum();
    }
    if s > EDGES_UP_TO {
        return blurred_square_wave_by_harmonics(phase, s);
    }
    let q = phase * FRAC_1_PI;
    // the nearest multiple of pi (rounding half away from zero; cheaper than f64::round)
    let m = (q + 0.5f64.copysign(q)) as i64;
    let r = phase - m as f64 * PI;
    let (a, c) = (r.abs(), s * SQRT_2);
    let mut blurred = erf(a / c);
    if PI - a < REACH * s {
        blurred -= erfc((PI - a) / c);
    }
    if (m % 2 == 0) == (r >= 0.0) {
        blurred
    } else {
        -blurred
    }
}

/// Evaluates the polynomial with coefficients `c`, highest power first, at `x` (Horner).
fn polynomial(c: &[f64], x: f64) -> f64 {
    c.iter().fold(0.0, |sum, &c| sum * x + c)
}

/// The error function of `x >= 0` to 4e-16 (absolute), by W. J. Cody's rational Chebyshev
/// approximations (Math. Comp. 23 (1969) 631-637, the coefficients of SPECFUN's CALERF): on
/// [0, 0.5] erf itself, beyond it `1 - erfc` ([`erfc`]). A few times faster than `libm::erf`.
/// The coefficients are CALERF's digits as published.
#[allow(clippy::excessive_precision)]
fn erf(x: f64) -> f64 {
    if x < 0.5 {
        const P: [f64; 5] = [
            1.857_777_061_846_031_53e-1,
            3.161_123_743_870_565_60,
            1.138_641_541_510_501_56e2,
            3.774_852_376_853_020_21e2,
            3.209_377_589_138_469_47e3,
        ];
        const Q: [f64; 5] = [
            1.0,
            2.360_129_095_234_412_09e1,
            2.440_246_379_344_441_73e2,
            1.282_616_526_077_372_28e3,
            2.844_236_833_439_170_62e3,
        ];
        let t = x * x;
        return x * polynomial(&P, t) / polynomial(&Q, t);
    }
    if x >= 6.0 {
        // 1 - erfc(x) rounds to 1 from x = 5.93 on (erfc below half an ulp of 1): the same
        // number, without the exponential (most receptors see no edge within 6 blur widths)
        return 1.0;
    }
    1.0 - erfc(x)
}

/// The complementary error function of `x >= 0.5` (its cancellation-free range, where [`erf`]
/// takes it), Cody's: up to 4 `exp(-x^2) P(x) / Q(x)`, beyond
/// `exp(-x^2) / x (1/sqrt(pi) - P(1/x^2) / (x^2 Q(1/x^2)))`. One exponential (CALERF splits it in
/// two for erfc's relative accuracy in the far tail, which the blur, adding it to values of order
/// one, does not need).
#[allow(clippy::excessive_precision)]
fn erfc(x: f64) -> f64 {
    debug_assert!(x >= 0.5 || x.is_nan(), "erfc({x}) is taken from 0.5 on");
    if x < 4.0 {
        const P: [f64; 9] = [
            2.153_115_354_744_038_46e-8,
            5.641_884_969_886_700_89e-1,
            8.883_149_794_388_375_94,
            6.611_919_063_714_162_95e1,
            2.986_351_381_974_001_31e2,
            8.819_522_212_417_690_90e2,
            1.712_047_612_634_070_58e3,
            2.051_078_377_826_071_47e3,
            1.230_339_354_797_997_25e3,
        ];
        const Q: [f64; 9] = [
            1.0,
            1.574_492_611_070_983_47e1,
            1.176_939_508_913_124_99e2,
            5.371_811_018_620_098_58e2,
            1.621_389_574_566_690_19e3,
            3.290_799_235_733_459_63e3,
            4.362_619_090_143_247_16e3,
            3.439_367_674_143_721_64e3,
            1.230_339_354_803_749_42e3,
        ];
        (-x * x).exp() * polynomial(&P, x) / polynomial(&Q, x)
    } else {
        const P: [f64; 6] = [
            1.631_538_713_730_209_78e-2,
            3.053_266_349_612_323_44e-1,
            3.603_448_999_498_044_39e-1,
            1.257_817_261_112_292_46e-1,
            1.608_378_514_874_227_66e-2,
            6.587_491_615_298_378_03e-4,
        ];
        const Q: [f64; 6] = [
            1.0,
            2.568_520_192_289_822_42,
            1.872_952_849_923_467_25,
            5.279_051_029_514_284_12e-1,
            6.051_834_131_244_131_91e-2,
            2.335_204_976_268_691_85e-3,
        ];
        let z = 1.0 / (x * x);
        (-x * x).exp() / x * (FRAC_1_SQRT_PI - z * polynomial(&P, z) / polynomial(&Q, z))
    }
}

/// `1 / sqrt(pi)` (halving is exact).
const FRAC_1_SQRT_PI: f64 = std::f64::consts::FRAC_2_SQRT_PI / 2.0;

/// The Fourier series of [`blurred_square_wave`] to the harmonic `REACH / s`, each term from the
/// last by recurrences (no trigonometric function or exponential per term): `sin((j + 2) phase)
/// = 2 cos(2 phase) sin(j phase) - sin((j - 2) phase)` and, with `g = exp(-s^2 / 2)`, the
/// attenuation `g^(j^2)` times `g^(4 j + 4)`, itself times `g^8` from one odd j to the next.
fn blurred_square_wave_by_harmonics(phase: f64, s: f64) -> f64 {
    // no harmonic within reach (the loop below would sum none): the stripes are washed out
    if s >= REACH {
        return 0.0;
    }
    let (sin, cos) = phase.sin_cos();
    let twice_cos_2 = 2.0 * (cos * cos - sin * sin);
    let g = (-0.5 * s * s).exp();
    let g8 = g.powi(8);
    let (mut sin_j, mut sin_before) = (sin, -sin);
    let (mut attenuation, mut ratio) = (g, g8);
    let mut sum = 0.0;
    let mut j = 1.0;
    while j * s < REACH {
        sum += sin_j * attenuation / j;
        (sin_j, sin_before) = (twice_cos_2 * sin_j - sin_before, sin_j);
        attenuation *= ratio;
        ratio *= g8;
        j += 2.0;
    }
    4.0 / PI * sum
}

/// The striped scene: the surfaces of an [`Environment`] (the same geometry the body may touch),
/// each covered with its grating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tunnel {
    pub geometry: Environment,
    pub left_wall: Grating,
    pub right_wall: Grating,
    /// The gratings of the floor and the ceiling, where the geometry has them.
    pub floor: Grating,
    pub ceiling: Grating,
    /// The floor's grating crossed with the same grating along y, each at half the contrast (a
    /// plaid: `L0 (1 + c/2 (w(k x) + w(k y)))`), so an eye looking down sees motion along y as
    /// well as along x.
    pub floor_plaid: bool,
    /// What a ray that meets nothing sees.
    pub background: f64,
}

/// Where a ray meets the scene's nearest surface.
struct Hit<'a> {
    distance: f64,
    grating: &'a Grating,
    /// The world axis of the surface's normal: 1 (a wall) or 2 (floor, ceiling).
    normal_axis: usize,
}

impl Tunnel {
    /// The nearest of the surfaces the ray faces (each plane is met only by a ray heading toward
    /// it; a tie goes to the walls).
    fn hit(&self, o: &Vector3<f64>, d: &Vector3<f64>) -> Option<Hit<'_>> {
        let wall = if d.y > 0.0 {
            Some((Surface::LeftWall, &self.left_wall))
        } else if d.y < 0.0 {
            Some((Surface::RightWall, &self.right_wall))
        } else {
            None
        };
        let plane = if d.z < 0.0 {
            Some((Surface::Floor, &self.floor))
        } else if d.z > 0.0 {
            Some((Surface::Ceiling, &self.ceiling))
        } else {
            None
        };
        let mut nearest: Option<Hit<'_>> = None;
        for (surface, grating) in [wall, plane].into_iter().flatten() {
            let Some(c) = self.geometry.coordinate(surface) else {
                continue;
            };
            let normal_axis = surface.normal_axis().0;
            let distance = (c - o[normal_axis]) / d[normal_axis];
            // a ray all but parallel to the surface (a direction component of 5e-324) meets it
            // beyond any float: nowhere
            let ahead = distance > 0.0 && distance.is_finite();
            if ahead && nearest.as_ref().is_none_or(|h| distance < h.distance) {
                nearest = Some(Hit {
                    distance,
                    grating,
                    normal_axis,
                });
            }
        }
        nearest
    }

    /// Luminance seen along the ray from `origin_world` in direction `direction_world` at time t.
    pub fn trace(
        &self,
        origin_world: &Vector3<f64>,
        direction_world: &Vector3<f64>,
        t: f64,
    ) -> f64 {
        self.trace_blurred(origin_world, direction_world, &[], 0.0, t)
    }

    /// Luminance seen by a receptor looking along `direction_world` whose acceptance is a
    /// Gaussian of standard deviation `sigma` [rad] across the unit `tangents_world` (orthogonal
    /// to the direction). The acceptance is mapped onto the surface the axis meets through the
    /// hit point's derivative: a tangent turn `t` moves the hit along x by
    /// `s (t_x - d_x t_n / d_n)` (s the distance, n the surface's normal axis), so the footprint's
    /// spread along the stripes' axis is `sigma` times the norm of those derivatives.
    pub fn trace_blurred(
        &self,
        origin_world: &Vector3<f64>,
        direction_world: &Vector3<f64>,
        tangents_world: &[Vector3<f64>],
        sigma: f64,
        t: f64,
    ) -> f64 {
        let (o, d) = (origin_world, direction_world);
        let Some(hit) = self.hit(o, d) else {
            return self.background;
        };
        let n = hit.normal_axis;
        // the footprint's spread along the world axis `a`
        let spread = |a: usize| {
            tangents_world
                .iter()
                .map(|tangent| (hit.distance * (tangent[a] - d[a] * tangent[n] / d[n])).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let along_x = hit
            .grating
            .blurred_luminance(o.x + hit.distance * d.x, sigma * spread(0), t);
        if self.floor_plaid && n == 2 && d.z < 0.0 {
            let along_y =
                hit.grating
                    .blurred_luminance(o.y + hit.distance * d.y, sigma * spread(1), t);
            0.5 * (along_x + along_y)
        } else {
            along_x
        }
    }
}

/// The head's gaze after a step `dt` [s] from `gaze` (None: not yet set) with the body at
/// `body`: the head turns with the body below `1 / (2 pi tau)` and holds still against faster
/// body rotation (the wingbeat's), a first-order low-pass on the rotation group of time
/// constant `stabilization_time` (0: the eyes fixed to the body).
pub fn gaze(
    gaze: Option<UnitQuaternion<f64>>,
    body: &UnitQuaternion<f64>,
    stabilization_time: f64,
    dt: f64,
) -> UnitQuaternion<f64> {
    match (gaze, stabilization_time) {
        (_, 0.0) | (None, _) => *body,
        (Some(gaze), tau) => gaze
            .try_slerp(body, LowPass::gain(dt, tau), 1e-12)
            .unwrap_or(*body),
    }
}

/// A first-order low-pass `tau y' = u - y`, discretised exactly for an input held over each step
/// (stable for any step).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LowPass {
    pub y: f64,
}

impl LowPass {
    /// The fraction of the way to the input covered in a step `dt`: `1 - exp(-dt / tau)`.
    pub fn gain(dt: f64, tau: f64) -> f64 {
        -(-dt / tau).exp_m1()
    }

    /// One step with the [`LowPass::gain`] of that step.
    pub fn step(&mut self, u: f64, gain: f64) -> f64 {
        self.y += gain * (u - self.y);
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

/// Which angle varies along an eye's row of receptors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Row {
    /// A horizontal row (the lateral eyes): receptors at increasing azimuth.
    Azimuth,
    /// A vertical row in the plane of the middle azimuth (a ventral eye): increasing elevation.
    Elevation,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EyeGeometry {
    /// Viewing direction of the middle of the array, body frame [rad] (azimuth about +z from +x).
    pub azimuth: f64,
    pub elevation: f64,
    pub row: Row,
    pub detectors: usize,
    /// Angle between neighbouring receptors [rad].
    pub spacing: f64,
    /// Full width at half maximum of each receptor's Gaussian acceptance [rad]; 0 is a single ray.
    pub acceptance: f64,
}

/// FWHM over the standard deviation of a Gaussian: `2 sqrt(2 ln 2)`.
const FWHM_PER_SIGMA: f64 = 2.354_820_045_030_949;

/// One eye: its receptors' body-frame optics (fixed), filter states and detector delay states.
#[derive(Clone, Debug, PartialEq)]
pub struct Eye {
    pub geometry: EyeGeometry,
    /// Per receptor, body frame: the viewing direction and two unit tangents across it (toward
    /// larger azimuth and larger elevation), along which the acceptance spreads.
    optics_body: Vec<[Vector3<f64>; 3]>,
    /// Per receptor: the band-pass's two low-pass states.
    receptors: Vec<(LowPass, LowPass)>,
    /// Per receptor: the detector delay of its signal.
    delayed: Vec<LowPass>,
    /// Scratch of each step, not state: latest luminances, filtered receptor signals and detector
    /// outputs.
    luminance: Vec<f64>,
    signals: Vec<f64>,
    pub detector_outputs: Vec<f64>,
    started: bool,
}

/// The direction at (azimuth a, elevation e) and the unit tangents toward larger a and larger e.
fn optics(a: f64, e: f64) -> [Vector3<f64>; 3] {
    let ((sa, ca), (se, ce)) = (a.sin_cos(), e.sin_cos());
    [
        Vector3::new(ce * ca, ce * sa, se),
        Vector3::new(-sa, ca, 0.0),
        Vector3::new(-se * ca, -se * sa, ce),
    ]
}

impl Eye {
    pub fn new(geometry: EyeGeometry) -> Eye {
        let n = geometry.detectors + 1;
        let mut eye = Eye {
            geometry,
            optics_body: Vec::with_capacity(n),
            receptors: vec![Default::default(); n],
            delayed: vec![Default::default(); n],
            luminance: vec![0.0; n],
            signals: vec![0.0; n],
            detector_outputs: vec![0.0; geometry.detectors],
            started: false,
        };
        let (a, e) = (geometry.azimuth, geometry.elevation);
        eye.optics_body = eye
            .receptor_angles()
            .into_iter()
            .map(|angle| match geometry.row {
                Row::Azimuth => optics(angle, e),
                Row::Elevation => optics(a, angle),
            })
            .collect();
        eye
    }

    /// The angle along the row of each receptor (azimuth or elevation, body frame), from the
    /// smallest to the largest.
    pub fn receptor_angles(&self) -> Vec<f64> {
        let g = &self.geometry;
        let n = g.detectors + 1;
        let middle = match g.row {
            Row::Azimuth => g.azimuth,
            Row::Elevation => g.elevation,
        };
        (0..n)
            .map(|i| middle + (i as f64 - 0.5 * (n - 1) as f64) * g.spacing)
            .collect()
    }

    /// Writes into `luminance` what the receptors see from `position_world` with attitude
    /// `attitude` at time t. Allocates nothing.
    pub fn sample(
        &self,
        scene: &Tunnel,
        position_world: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        t: f64,
        luminance: &mut [f64],
    ) {
        let rotation = attitude.to_rotation_matrix();
        let sigma = self.geometry.acceptance / FWHM_PER_SIGMA;
        for (l, [d, ta, te]) in luminance.iter_mut().zip(&self.optics_body) {
            let tangents = [rotation * ta, rotation * te];
            *l = scene.trace_blurred(position_world, &(rotation * d), &tangents, sigma, t);
        }
    }

    /// Samples the scene and advances the filters by `dt` (see [`Eye::step`]); returns the summed
    /// detector output.
    pub fn update(
        &mut self,
        scene: &Tunnel,
        position_world: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        t: f64,
        dt: f64,
        filters: &Filters,
    ) -> f64 {
        let mut luminance = std::mem::take(&mut self.luminance);
        self.sample(scene, position_world, attitude, t, &mut luminance);
        let response = self.step(&luminance, dt, filters);
        self.luminance = luminance;
        response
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
            }
            self.started = true;
        }
        let band_pass = filters
            .photoreceptor
            .map(|(t1, t2)| (LowPass::gain(dt, t1), LowPass::gain(dt, t2)));
        let delay = LowPass::gain(dt, filters.delay);
        for (i, &l) in luminance.iter().enumerate() {
            let signal = match band_pass {
                Some((g1, g2)) => {
                    let (slow, fast) = &mut self.receptors[i];
                    let high_passed = l - slow.step(l, g1);
                    fast.step(high_passed, g2)
                }
                None => l,
            };
            self.signals[i] = signal;
            self.delayed[i].step(signal, delay);
        }
        for k in 0..self.geometry.detectors {
            self.detector_outputs[k] =
                self.delayed[k].y * self.signals[k + 1] - self.signals[k] * self.delayed[k + 1].y;
        }
        self.detector_outputs.iter().sum()
    }
}

impl Eye {
    /// The detectors on the smaller-angle half of the row (a ventral row's front or left half)
    /// less those on the other half (a middle detector counts on neither): for a ventral row,
    /// positive when the floor's image contracts toward the nadir (the eye climbs), as the
    /// image motion outward of a descent is negative on both halves.
    pub fn contraction(&self) -> f64 {
        let half = 0.5 * self.geometry.detectors as f64;
        self.detector_outputs
            .iter()
            .enumerate()
            .map(|(k, d)| (half - (k as f64 + 0.5)).signum() * d)
            .sum()
    }

    /// The filters' state (the geometry is a parameter; signals and detector outputs are worked
    /// out afresh from it every step).
    pub fn state(&mut self, v: &mut impl StateVisitor) -> Result<(), String> {
        v.flag(&mut self.started)?;
        for ((slow, fast), delayed) in self.receptors.iter_mut().zip(&mut self.delayed) {
            [&mut slow.y, &mut fast.y, &mut delayed.y]
                .into_iter()
                .try_for_each(|y| v.field(y))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn erf_is_within_4e_16_of_libm_from_0_to_7() {
        let worst = (0..=7_000_000)
            .map(|i| i as f64 * 1e-6)
            .map(|x| (super::erf(x) - libm::erf(x)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 4e-16, "{worst:e}");
        assert!(super::erf(f64::NAN).is_nan());
        // the complementary function where the blur takes it directly, past erf's 1 - erfc
        let worst = (500_000..=7_000_000)
            .map(|i| i as f64 * 1e-6)
            .map(|x| (super::erfc(x) - libm::erfc(x)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 4e-16, "{worst:e}");
    }
}
