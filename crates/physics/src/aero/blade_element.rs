//! The blade-element sum over one wing.

#[cfg(target_arch = "x86_64")]
use std::any::Any;
use std::f64::consts::{FRAC_PI_4, PI};
use std::mem::MaybeUninit;

use nalgebra::{Matrix3, RealField, Vector3};

use super::{CoefficientModel, Planform, Strip, strips};
use crate::angles::{atan2, first_quadrant_angle, sin_cos};
use crate::wing::{Side, WingFrame, WingKinematics, body_from_stroke_plane};

/// Force of one wing split by physical origin, body frame [N].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceTerms<T: RealField + Copy = f64> {
    pub translational: Vector3<T>,
    pub rotational: Vector3<T>,
    pub added_mass: Vector3<T>,
}

/// What one wing does to the body at one instant, in scalar `T` (`f64`, or a dual number whose
/// derivative parts are the directional derivatives).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WingForce<T: RealField + Copy = f64> {
    pub force_body: Vector3<T>,
    /// About the centre of mass, summed strip by strip.
    pub torque_body: Vector3<T>,
    pub terms: ForceTerms<T>,
    /// Force along the stroke-plane normal (dorsal positive) [N].
    pub lift: T,
    /// Force against the direction of the stroke motion [N].
    pub drag: T,
    /// Angle between chord line and motion through the air at the radius R r2, in [0, pi] [rad].
    pub angle_of_attack: T,
    /// Centre of pressure on the span axis, relative to the centre of mass, body frame [m].
    pub center_of_pressure_body: Vector3<T>,
    /// Moment about the stroke axis through the hinge, positive along a positive stroke rate,
    /// without the added-mass part `-stroke_added_inertia * stroke_acceleration` [N m].
    pub stroke_moment: T,
    /// Moment about the span (rotation) axis, positive along a positive rotation rate [N m].
    pub rotation_moment: T,
    /// Added-mass inertia about the stroke axis, `sum m_a r^2 sin^2 psi` [kg m^2].
    pub stroke_added_inertia: T,
}

/// `x` in scalar `T`.
fn c<T: RealField>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Chordwise centre of pressure of the translational force behind the edge that leads, in
/// chords, at angle of attack `alpha` in [0, pi/2]: `0.05 + 0.82 alpha / pi`, the fit Whitney &
/// Wood 2010 (J Fluid Mech 660:197) give of Dickinson et al. 1999's measurements.
fn translational_center_of_pressure<T: RealField + Copy>(alpha: T) -> T {
    c::<T>(0.05) + alpha * c(0.82 / PI)
}

/// Which edge the rotational circulation takes as trailing (parameter `rotational_model`).
///
/// Thin-airfoil theory (Fung 1969, An Introduction to the Theory of Aeroelasticity; Sane &
/// Dickinson 2002, J Exp Biol 205:1087, eq. 8) gives a plate pitching at omega about an axis x0
/// chords behind the edge that leads the circulation `Gamma_rot = pi (3/4 - x0) c^2 omega`: by
/// Pistolesi's theorem the circulation follows the normal velocity of the three-quarter-chord
/// point, counted from the edge that leads, with the Kutta condition at the edge that trails.
/// Sane & Dickinson measured and used the formula with the geometric x0 (the leading edge leads
/// through their translations) and do not treat reversed chordwise flow; insect codes that
/// follow them (Whitney & Wood 2010, J Fluid Mech 660:197) keep it. The two disagree only while
/// the trailing edge leads.
///
/// Every model is `C_rot = C_mean + C_half s`, s in [-1, 1] telling which edge trails: with the
/// Kutta condition at the edge that trails `C_mean = pi (1/2 - x0)`, `C_half = pi/4`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RotationalModel {
    /// Kutta condition at the edge that trails in the flow, switched where the chordwise flow
    /// changes sign: while the trailing edge leads (u_chord < 0) x0 becomes 1 - x0 and, the flow
    /// being reversed along the chord, the force changes sign: `C_rot = pi (3/4 - x0)` for
    /// u_chord >= 0, `-pi (3/4 - (1 - x0)) = pi (1/4 - x0)` for u_chord < 0 (s = sign u_chord).
    /// The force jumps by `pi/2 rho c^2 U omega` (for any x0) where the chordwise flow changes
    /// sign while the plate pitches; it is unchanged when the plate is relabelled end for end, as
    /// a plate pitching about its mid-chord must be.
    KuttaAtTrailingEdge,
    /// Sane & Dickinson 2002 as published: `C_rot = pi (3/4 - x0)` whichever edge leads;
    /// continuous through u_chord = 0.
    SaneDickinson2002,
    /// The Kutta condition at the edge that trails, taken over from one edge to the other
    /// continuously as the chordwise flow reverses: `s = u_chord / sqrt(u_chord^2 + (omega c/2)^2)`.
    /// Where the chordwise flow is slower than the edges' own pitching velocity about the
    /// mid-chord, |u_chord| < |omega| c/2 (a chord-based reduced frequency above one), the flow
    /// does not leave either edge smoothly and neither carries the Kutta condition; at
    /// u_chord = 0 the plate is broadside to the flow and, by its symmetry, s = 0 (a plate
    /// pitching about its mid-chord then has no rotational circulation). The chord turning at
    /// omega through a flow of speed U changes u_chord at about U omega, so the take-over lasts
    /// about c/U: the convective time over which a bound circulation is built up or shed
    /// (Wagner 1925; after a step the circulation has half its final value at once and most of
    /// it within a few chords of travel). Where |u_chord| >> |omega| c/2, through the
    /// translations, it is the Kutta form; through a fast flip near a reversal it gives less
    /// than the switched form (the MFI's mean lift changes by +3.6% and -7.5% with rotations a
    /// twentieth of a cycle early and late, against +5.6% and -9.5%). Continuous in the flow:
    /// `omega s` is continuous at u_chord = omega = 0 too.
    KuttaContinuous,
}

impl RotationalModel {
    /// The model selected by the FMU parameter `rotational_model` (1..3).
    pub fn from_index(index: i32) -> Option<RotationalModel> {
        match index {
            1 => Some(RotationalModel::KuttaAtTrailingEdge),
            2 => Some(RotationalModel::SaneDickinson2002),
            3 => Some(RotationalModel::KuttaContinuous),
            _ => None,
        }
    }

    /// `(C_mean, C_half, k)`: `C_rot = C_mean + C_half s`, and s taken over across
    /// |u_chord| < k |omega| c/2 (k = 0: s = sign u_chord, leading at u_chord = 0).
    pub fn coefficients(self, x0: f64) -> (f64, f64, f64) {
        let (leading, trailing) = (PI * (0.75 - x0), -PI * (0.75 - (1.0 - x0)));
        let (mean, half) = (0.5 * (leading + trailing), 0.5 * (leading - trailing));
        match self {
            RotationalModel::KuttaAtTrailingEdge => (mean, half, 0.0),
            RotationalModel::SaneDickinson2002 => (leading, 0.0, 0.0),
            RotationalModel::KuttaContinuous => (mean, half, 1.0),
        }
    }
}

/// Form of the added-mass force (parameter `added_mass_model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AddedMassModel {
    /// Potential flow: the force is minus the rate of change of the added-mass impulse of each
    /// strip, `dF = -d/dt (m_a u_n n) = -m_a (u_n_dot n + u_n n_dot)` (Lamb 1932, Hydrodynamics
    /// §124; for a plate only the normal motion carries added mass, `m_a = rho pi c^2/4 dr`).
    /// Its torque about the centre of mass is minus the rate of change of the impulse's moment,
    /// `-d/dt (x p) = -(x x p_dot) - (x_dot x p)`, the impulse placed where every force of the
    /// model acts, on the span axis at `x = hinge + r span`: the second term, the moment of the
    /// moving point of application (Munk's moment of a plate moving along its chord while it
    /// carries normal impulse), is what `x x dF` alone leaves out. Force and torque both have
    /// zero mean over a periodic wingbeat.
    Impulse,
    /// Sane & Dickinson 2001 (J Exp Biol 204:2607) as blade elements: `-m_a u_n_dot n`, the
    /// normal acceleration along the present normal. It drops `-m_a u_n n_dot` and so has a
    /// mean over a wingbeat; for comparison with papers that use it.
    SaneDickinson2001,
}

impl AddedMassModel {
    /// The model selected by the FMU parameter `added_mass_model` (1..2).
    pub fn from_index(index: i32) -> Option<AddedMassModel> {
        match index {
            1 => Some(AddedMassModel::Impulse),
            2 => Some(AddedMassModel::SaneDickinson2001),
            _ => None,
        }
    }
}

/// The shape of a wing and where it is mounted: the left wing; the right one mirrors it in y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingGeometry {
    /// Wing length R, hinge to tip [m].
    pub length: f64,
    /// Mean chord c = S/R [m].
    pub mean_chord: f64,
    pub planform: Planform,
    /// Non-dimensional distance x0 of the rotation (span) axis behind the leading edge.
    pub rotation_axis: f64,
    /// Left hinge relative to the centre of mass, body frame [m]; the right one mirrors y.
    pub hinge_left_body: Vector3<f64>,
    /// Tilt of the stroke plane about +y_B [rad], positive tipping its forward edge down.
    pub stroke_plane_angle: f64,
}

/// Which forces the model includes, in which form, and how finely it divides the span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AeroOptions {
    pub coefficients: CoefficientModel,
    /// Spanwise strips (blade elements) per wing.
    pub strips: usize,
    pub rotational_force: bool,
    pub rotational_model: RotationalModel,
    pub added_mass: bool,
    pub added_mass_model: AddedMassModel,
}

impl AeroOptions {
    /// All three forces, the rotational one with the Kutta condition taken over continuously
    /// ([`RotationalModel::KuttaContinuous`]), the added mass as the impulse; change the others
    /// with struct-update syntax.
    pub fn new(coefficients: CoefficientModel, strips: usize) -> AeroOptions {
        AeroOptions {
            coefficients,
            strips,
            rotational_force: true,
            rotational_model: RotationalModel::KuttaContinuous,
            added_mass: true,
            added_mass_model: AddedMassModel::Impulse,
        }
    }

    /// The Aerodynamics unit's default options (its start values, [`crate::defaults`]) with
    /// `strips` per wing.
    pub fn unit_defaults(strips: usize) -> AeroOptions {
        use crate::defaults::aerodynamics::*;
        AeroOptions {
            coefficients: CoefficientModel::from_index(COEFFICIENT_MODEL)
                .expect("the unit's coefficient model"),
            strips,
            rotational_force: ROTATIONAL_FORCE,
            rotational_model: RotationalModel::from_index(ROTATIONAL_MODEL)
                .expect("the unit's rotational model"),
            added_mass: ADDED_MASS,
            added_mass_model: AddedMassModel::from_index(ADDED_MASS_MODEL)
                .expect("the unit's added-mass model"),
        }
    }
}

/// Quasi-steady blade-element model of a pair of mirror-image wings.
#[derive(Clone, Debug)]
pub struct BladeElementModel {
    air_density: f64,
    geometry: WingGeometry,
    options: AeroOptions,
    /// [`body_from_stroke_plane`] of the stroke-plane angle.
    tilt: Matrix3<f64>,
    /// The strips, [`BLOCK`] at a time (the last block filled in part).
    strips: Vec<StripBlock>,
    added_mass: AddedMassMoments,
    /// The radius of gyration R r2 [m].
    gyration_radius: f64,
}

/// What the sum over the strips needs of each of up to [`BLOCK`] strips, one array per quantity
/// (the strips side by side, as SIMD lanes take them).
#[derive(Clone, Debug)]
struct StripBlock {
    /// The strips in the block, at most [`BLOCK`]; the arrays' entries beyond are unused.
    len: usize,
    /// r [m]
    radius: [f64; BLOCK],
    /// c [m]
    chord: [f64; BLOCK],
    /// `1/2 rho c dr`, the translational force per U^2 and unit coefficient [kg/m].
    translational: [f64; BLOCK],
    /// `C_mean rho c^2 dr` and `C_half rho c^2 dr`, the rotational force per U omega [kg] is
    /// their sum with the second times s ([`RotationalModel`]).
    rotational_mean: [f64; BLOCK],
    rotational_half: [f64; BLOCK],
    /// `k c/2` [m]: s is taken over across |u_chord| < |omega| times this.
    reversal_width: [f64; BLOCK],
}

/// Sums over the strips of the added mass `m_a = rho pi/4 c^2 dr` times r and c: the added-mass
/// force is linear in them, so the strips' sum is taken once, here.
#[derive(Clone, Copy, Debug)]
struct AddedMassMoments {
    /// `sum m_a r` [kg m]
    r: f64,
    /// `sum m_a r^2` [kg m^2]
    r2: f64,
    /// `sum m_a c` [kg m]
    c: f64,
    /// `sum m_a c r` [kg m^2]
    cr: f64,
    /// `sum m_a c^2` [kg m^2]
    c2: f64,
}

/// The arguments of [`BladeElementModel::wing_force`].
#[derive(Clone, Copy)]
struct WingMotion<'a, T> {
    side: Side,
    kinematics: &'a WingKinematics<T>,
    air_velocity_body: &'a Vector3<T>,
    angular_velocity_body: &'a Vector3<T>,
}

#[cfg(target_arch = "x86_64")]
impl<'a, T: 'static> WingMotion<'a, T> {
    /// The motion in f64 where `T` is f64.
    fn in_f64(self) -> Option<WingMotion<'a, f64>> {
        Some(WingMotion {
            side: self.side,
            kinematics: as_f64(self.kinematics)?,
            air_velocity_body: as_f64(self.air_velocity_body)?,
            angular_velocity_body: as_f64(self.angular_velocity_body)?,
        })
    }
}

/// `x` as a `Y` where `X` is `Y` (the f64 case of a function generic over the scalar).
#[cfg(target_arch = "x86_64")]
fn as_f64<X: Any, Y: Any>(x: &X) -> Option<&Y> {
    (x as &dyn Any).downcast_ref::<Y>()
}

/// Velocities below this [m/s] carry no translational or rotational force (avoids 0/0).
const STILL_AIR: f64 = 1e-12;

/// The velocity through the air of the span axis at radius r, `v0 + r v1`, as its components
/// along the chord and the normal (along the span it carries no force).
struct SpanVelocity<T> {
    chord: (T, T),
    normal: (T, T),
}

impl<T: RealField + Copy> SpanVelocity<T> {
    /// `(u_chord, u_normal)` at radius `r`.
    fn at(&self, r: f64) -> (T, T) {
        let r: T = c(r);
        (
            self.chord.0 + self.chord.1 * r,
            self.normal.0 + self.normal.1 * r,
        )
    }
}

/// The velocity through the air of the span axis of a wing in `frame` hinged at `hinge` (body
/// frame), and the chord's pitch rate omega (psi_dot plus the body rate about the rotation axis).
#[inline(always)]
fn span_velocity<T: RealField + Copy>(
    frame: &WingFrame<T>,
    hinge: &Vector3<T>,
    k: &WingKinematics<T>,
    air_velocity_body: &Vector3<T>,
    omega: &Vector3<T>,
) -> (SpanVelocity<T>, T) {
    // at radius r: v0 + r v1
    let v0 = air_velocity_body + omega.cross(hinge);
    let v1 = omega.cross(&frame.span) + frame.stroke * k.stroke_rate;
    let velocity = SpanVelocity {
        chord: (v0.dot(&frame.chord), v1.dot(&frame.chord)),
        normal: (v0.dot(&frame.normal), v1.dot(&frame.normal)),
    };
    (velocity, k.rotation_rate + omega.dot(&frame.rotation_axis))
}

/// The translational and rotational forces of a strip, or summed over the strips, as components
/// along the wing's chord and normal, with their first moments about the hinge.
#[derive(Clone, Copy)]
struct StripSums<T> {
    /// translational force along chord and normal [N]
    chord: T,
    normal: T,
    /// rotational force, along the normal [N]
    rotational: T,
    /// `sum r dF` along chord and normal [N m]
    chord_moment: T,
    normal_moment: T,
    /// moment about the span axis [N m]
    rotation_moment: T,
}

impl<T: RealField + Copy> StripSums<T> {
    fn zero() -> StripSums<T> {
        let zero = T::zero();
        StripSums {
            chord: zero,
            normal: zero,
            rotational: zero,
            chord_moment: zero,
            normal_moment: zero,
            rotation_moment: zero,
        }
    }
}

impl<T: RealField + Copy> std::ops::AddAssign for StripSums<T> {
    #[inline(always)]
    fn add_assign(&mut self, strip: StripSums<T>) {
        self.chord += strip.chord;
        self.normal += strip.normal;
        self.rotational += strip.rotational;
        self.chord_moment += strip.chord_moment;
        self.normal_moment += strip.normal_moment;
        self.rotation_moment += strip.rotation_moment;
    }
}

/// Strips whose forces are computed in one pass before they are added (see
/// [`BladeElementModel::sum_strips`]); a block lives on the stack, so nothing is allocated per call.
const BLOCK: usize = 32;

/// What every strip of a wing shares.
struct WingConstants<T> {
    velocity: SpanVelocity<T>,
    pitch_rate: T,
    /// rotation axis behind the leading edge [chords]
    x0: T,
    rotational_force: bool,
    /// +1 for the left wing, -1 for the right
    side: f64,
}

impl<T: RealField + Copy> WingConstants<T> {
    /// The forces of the strip at radius `r` [m] of chord `chord` [m], with `translational` and
    /// the rotational `(mean, half, reversal_width)` its entries of [`StripBlock`].
    /// Every choice is a select between values computed either way, so that strips run side by
    /// side in SIMD lanes; a strip in still air computes an angle it does not use and gives zero.
    #[inline(always)]
    fn strip_force(
        &self,
        lift_drag: impl Fn(T) -> (T, T),
        r: f64,
        chord: f64,
        translational: f64,
        (rotational_mean, rotational_half, reversal_width): (f64, f64, f64),
    ) -> StripSums<T> {
        let (u_chord, u_normal) = self.velocity.at(r);
        let speed = (u_chord * u_chord + u_normal * u_normal).sqrt();
        let alpha = first_quadrant_angle(u_normal.abs(), u_chord.abs());
        let (c_l, c_d) = lift_drag(alpha);
        // Lift is normal to the motion, on the side the plate's normal force pushes (against
        // the normal component of its motion): e_U x span = s (u_chord n - u_normal chord)/U,
        // turned round where that is the side the plate moves to.
        let s = self.side;
        let lift_side: T = c(if c::<T>(s) * u_chord * u_normal > T::zero() {
            -s
        } else {
            s
        });
        // 1/2 rho c U^2 dr (C_L e_lift - C_D e_U), e_U = (u_chord, u_normal) / U
        let q = c::<T>(translational) * speed;
        let f_chord = q * (-c_l * lift_side * u_normal - c_d * u_chord);
        let f_normal = q * (c_l * lift_side * u_chord - c_d * u_normal);
        // chordwise points behind the leading edge, in chords, of the translational centre
        // of pressure and of the quarter chord of the edge that leads
        let x_cp = translational_center_of_pressure(alpha);
        let leading = u_chord >= T::zero();
        let x_cp = if leading { x_cp } else { T::one() - x_cp };
        // s: which edge trails, +1 the trailing edge ([`RotationalModel`]); 0/0 (no width, no
        // chordwise flow) counts as leading
        let width = c::<T>(reversal_width) * self.pitch_rate.abs();
        let hypot = (u_chord * u_chord + width * width).sqrt();
        let s = if hypot > T::zero() {
            u_chord / hypot
        } else {
            T::one()
        };
        let x_quarter = c::<T>(0.5) - c::<T>(0.25) * s;
        let rotational = c::<T>(rotational_mean) + c::<T>(rotational_half) * s;
        let chord: T = c(chord);
        let f_rotational = rotational * speed * self.pitch_rate;
        let f_rotational = if self.rotational_force {
            f_rotational
        } else {
            T::zero()
        };
        let rotation_moment =
            (self.x0 - x_cp) * chord * f_normal + (self.x0 - x_quarter) * chord * f_rotational;
        // velocities below STILL_AIR carry no force (the angle above is 0/0 at rest)
        let moving = speed > c(STILL_AIR);
        let or_zero = |x: T| if moving { x } else { T::zero() };
        let (f_chord, f_normal, f_rotational) =
            (or_zero(f_chord), or_zero(f_normal), or_zero(f_rotational));
        let r: T = c(r);
        StripSums {
            chord: f_chord,
            normal: f_normal,
            rotational: f_rotational,
            chord_moment: f_chord * r,
            normal_moment: (f_normal + f_rotational) * r,
            rotation_moment: or_zero(rotation_moment),
        }
    }
}

/// The added-mass force of the strips (see [`AddedMassModel`]), summed through
/// [`AddedMassMoments`].
struct AddedMassSum<T: RealField + Copy> {
    /// The part in the stroke acceleration, `m_a r sin psi phi_dd n`, and its `sum r dF`.
    from_stroke_acceleration: (Vector3<T>, Vector3<T>),
    /// The rest, and its `sum r dF`.
    rest: (Vector3<T>, Vector3<T>),
    /// `-sum r_dot x p`, the torque of the strips' moving points of application (see
    /// [`AddedMassModel::Impulse`]).
    moving_point_torque: Vector3<T>,
    rotation_moment: T,
    stroke_added_inertia: T,
}

impl BladeElementModel {
    pub fn new(
        air_density: f64,
        geometry: WingGeometry,
        options: AeroOptions,
    ) -> Result<BladeElementModel, String> {
        geometry.planform.validate()?;
        if options.strips == 0 {
            return Err("a wing needs at least one strip".into());
        }
        if geometry.hinge_left_body.y < 0.0 {
            return Err(format!(
                "the left hinge must lie on the left (y >= 0), got y = {}",
                geometry.hinge_left_body.y
            ));
        }
        let strips = strips(
            &geometry.planform,
            geometry.length,
            geometry.mean_chord,
            options.strips,
        );
        let added_mass = |f: &dyn Fn(f64, f64) -> f64| -> f64 {
            strips
                .iter()
                .map(|s| {
                    air_density * FRAC_PI_4 * s.chord * s.chord * s.width * f(s.radius, s.chord)
                })
                .sum()
        };
        let (c_rot_mean, c_rot_half, width) = options
            .rotational_model
            .coefficients(geometry.rotation_axis);
        let rotational =
            |c_rot: f64| move |s: &Strip| c_rot * (air_density * s.chord * s.chord * s.width);
        let block = |block: &[Strip]| {
            let entries =
                |f: &dyn Fn(&Strip) -> f64| std::array::from_fn(|j| block.get(j).map_or(0.0, f));
            StripBlock {
                len: block.len(),
                radius: entries(&|s| s.radius),
                chord: entries(&|s| s.chord),
                translational: entries(&|s| 0.5 * air_density * s.chord * s.width),
                rotational_mean: entries(&rotational(c_rot_mean)),
                rotational_half: entries(&rotational(c_rot_half)),
                reversal_width: entries(&|s| width * 0.5 * s.chord),
            }
        };
        Ok(BladeElementModel {
            air_density,
            geometry,
            options,
            tilt: body_from_stroke_plane(geometry.stroke_plane_angle),
            added_mass: AddedMassMoments {
                r: added_mass(&|r, _| r),
                r2: added_mass(&|r, _| r * r),
                c: added_mass(&|_, c| c),
                cr: added_mass(&|r, c| c * r),
                c2: added_mass(&|_, c| c * c),
            },
            strips: strips.chunks(BLOCK).map(block).collect(),
            gyration_radius: geometry.planform.moment(2).sqrt() * geometry.length,
        })
    }

    pub fn air_density(&self) -> f64 {
        self.air_density
    }

    pub fn geometry(&self) -> &WingGeometry {
        &self.geometry
    }

    pub fn options(&self) -> &AeroOptions {
        &self.options
    }

    pub fn hinge_body(&self, side: Side) -> Vector3<f64> {
        let h = self.geometry.hinge_left_body;
        Vector3::new(h.x, side.sign() * h.y, h.z)
    }

    /// Force and torque of one wing (docs/physics.md, Aerodynamics), in scalar `T` (`f64`, or a
    /// dual number for directional derivatives). Per strip of chord c, width dr at radius r:
    ///
    /// - translational (delayed stall): `dF = 1/2 rho c U^2 dr (C_L e_lift - C_D e_U)`, with U the
    ///   strip's velocity through the air normal to the span (body motion and rotation included)
    ///   and alpha its angle to the chord;
    /// - rotational circulation (see [`RotationalModel`]): `dF = C_rot rho c^2 U omega dr n`,
    ///   omega the chord's pitch rate (psi_dot plus the body rate about the rotation axis),
    ///   signed so that pitching up while the leading edge leads raises the force;
    /// - added mass (see [`AddedMassModel`]), from the wing's motion relative to the body (body
    ///   accelerations are not inputs): the mid-chord point moves along the normal at
    ///   `u_n = -(r phi_d sin psi + (1/2 - x0) c psi_d)`, so
    ///   `u_n_dot = -[r (phi_dd sin psi + phi_d psi_d cos psi) + (1/2 - x0) c psi_dd]`, and the
    ///   normal turns at `n_dot = -psi_d chord + phi_d sin psi span`; with
    ///   `m_a = rho pi/4 c^2 dr`, `dF = -m_a (u_n_dot n + u_n n_dot)` (impulse) or
    ///   `dF = -m_a u_n_dot n` (Sane & Dickinson 2001, whose sum over the span is the paper's
    ///   `rho pi/4 R^2 c^2 (phi_dd sin a + phi_d a_d cos a) int(r c^2) + rho pi/16 c^3 R a_dd int(c^3)`
    ///   for x0 = 1/4).
    ///
    /// Forces act on the span axis (the rotation axis); torques about the centre of mass are the
    /// sum of `r_strip x dF`, not the total force applied at R r2, and for the added mass as
    /// the impulse also the moment of the moving points of application (see
    /// [`AddedMassModel::Impulse`]).
    ///
    /// The moments that drive the wing's own motion, strip by strip: about the stroke axis
    /// `r dF . e_stroke` (where along the chord a force acts does not change it), the added-mass
    /// term in the stroke acceleration, `-m_a r^2 sin^2 psi phi_dd`, left out and summed as the
    /// added inertia instead; about the span axis, each force's normal component at its chordwise
    /// point, `d dF . n` with `d` its distance ahead of the rotation axis: the translational force
    /// at its centre of pressure ([`translational_center_of_pressure`]), the rotational
    /// circulation at the quarter chord behind the edge that leads (thin-airfoil theory's
    /// circulatory lift; `1/2 - s/4` chords behind the leading edge, s of [`RotationalModel`],
    /// so that it moves with the Kutta condition), the added-mass force at the mid-chord, plus the plate's added inertia
    /// about its mid-chord, `-rho pi c^4 / 128 psi_dd dr` (Lamb 1932 §124: `pi rho b^4 / 8`).
    ///
    /// The strip velocities are affine in r, so the per-wing quantities are taken once; the
    /// added-mass force is linear in the strips' masses and is summed in closed form.
    ///
    /// In f64 on x86-64 with AVX2 the whole computation is compiled a second time for AVX2 (its
    /// 4 lanes in the strip loop, its three-operand instructions everywhere; SSE2 is the baseline
    /// the FMUs are built for) and chosen at run time; the results are the same to the bit, since
    /// Rust never fuses a multiply and an add into an FMA.
    pub fn wing_force<T: RealField + Copy>(
        &self,
        side: Side,
        kinematics: &WingKinematics<T>,
        air_velocity_body: &Vector3<T>,
        angular_velocity_body: &Vector3<T>,
    ) -> WingForce<T> {
        let motion = WingMotion {
            side,
            kinematics,
            air_velocity_body,
            angular_velocity_body,
        };
        #[cfg(target_arch = "x86_64")]
        if let Some(motion) = motion.in_f64()
            && std::arch::is_x86_feature_detected!("avx2")
        {
            // SAFETY: the processor has AVX2, just checked
            let force = unsafe { self.wing_force_avx2(motion) };
            return *as_f64::<_, WingForce<T>>(&force).expect("T is f64");
        }
        self.wing_force_baseline(motion)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn wing_force_avx2(&self, motion: WingMotion<f64>) -> WingForce<f64> {
        self.wing_force_of(motion)
    }

    /// The build for any processor; not inlined into its callers, where the compiler would
    /// otherwise take parts of it out of their loops and compute them whichever build runs.
    #[inline(never)]
    fn wing_force_baseline<T: RealField + Copy>(&self, motion: WingMotion<T>) -> WingForce<T> {
        self.wing_force_of(motion)
    }

    /// [`BladeElementModel::wing_force`], inlined into each build.
    #[inline(always)]
    fn wing_force_of<T: RealField + Copy>(&self, motion: WingMotion<T>) -> WingForce<T> {
        let (side, k) = (motion.side, motion.kinematics);
        let rotation = sin_cos(k.rotation);
        let frame = WingFrame::from_sin_cos(side, sin_cos(k.stroke), rotation, &self.tilt);
        let hinge: Vector3<T> = self.hinge_body(side).cast();
        let (velocity, pitch_rate) = span_velocity(
            &frame,
            &hinge,
            k,
            motion.air_velocity_body,
            motion.angular_velocity_body,
        );
        let sums = self.sum_strips_of_fit(&self.wing_constants(side, &velocity, pitch_rate));
        let added = self.added_mass_sum(&frame, k, rotation);

        let terms = ForceTerms {
            translational: frame.chord * sums.chord + frame.normal * sums.normal,
            rotational: frame.normal * sums.rotational,
            added_mass: added.from_stroke_acceleration.0 + added.rest.0,
        };
        let force = terms.translational + terms.rotational + terms.added_mass;
        // sum of r dF, without the stroke-acceleration term and with it
        let moment_rest =
            frame.chord * sums.chord_moment + frame.normal * sums.normal_moment + added.rest.1;
        let first_moment = moment_rest + added.from_stroke_acceleration.1;
        // sum (hinge + r span) x dF, and the added mass's moving points
        let torque =
            hinge.cross(&force) + frame.span.cross(&first_moment) + added.moving_point_torque;

        // Centre of pressure: the radius at which the total force gives the strips' moment
        // about the hinge (force-weighted along the force direction).
        let magnitude_squared = force.norm_squared();
        let cop_radius = if magnitude_squared > T::zero() {
            first_moment.dot(&force) / magnitude_squared
        } else {
            c(self.gyration_radius)
        };

        let stroke_sense: T = c(if k.stroke_rate >= T::zero() {
            1.0
        } else {
            -1.0
        });
        WingForce {
            force_body: force,
            torque_body: torque,
            terms,
            lift: force.dot(&frame.stroke_plane_normal),
            drag: -stroke_sense * force.dot(&frame.stroke),
            angle_of_attack: self.angle_of_attack(&velocity, k.rotation),
            center_of_pressure_body: hinge + frame.span * cop_radius,
            stroke_moment: moment_rest.dot(&frame.stroke),
            rotation_moment: sums.rotation_moment + added.rotation_moment,
            stroke_added_inertia: added.stroke_added_inertia,
        }
    }

    /// The angle between the chord and the motion through the air at R r2, in [0, pi]; in still
    /// air the rotation angle modulo pi.
    #[inline(always)]
    fn angle_of_attack<T: RealField + Copy>(&self, velocity: &SpanVelocity<T>, rotation: T) -> T {
        let (u_chord, u_normal) = velocity.at(self.gyration_radius);
        if (u_chord * u_chord + u_normal * u_normal).sqrt() > c(STILL_AIR) {
            atan2(u_normal.abs(), u_chord)
        } else {
            // whole half-turns from the real part: a dual number has no floor, and the count is
            // constant where the angle is differentiable
            let turns = (nalgebra::try_convert::<T, f64>(rotation).unwrap_or(0.0) / PI).floor();
            rotation - c::<T>(turns * PI)
        }
    }

    /// One loop per coefficient fit, so that the fit's choice is made once, outside the loop.
    #[inline(always)]
    fn sum_strips_of_fit<T: RealField + Copy>(&self, wing: &WingConstants<T>) -> StripSums<T> {
        use CoefficientModel::*;
        match self.options.coefficients {
            Dickinson1999 => self.sum_strips(wing, |a| Dickinson1999.lift_drag(a)),
            Deng2006 => self.sum_strips(wing, |a| Deng2006.lift_drag(a)),
            WhitneyWood2010 => self.sum_strips(wing, |a| WhitneyWood2010.lift_drag(a)),
            Wang2004 => self.sum_strips(wing, |a| Wang2004.lift_drag(a)),
        }
    }

    #[inline(always)]
    fn wing_constants<T: RealField + Copy>(
        &self,
        side: Side,
        velocity: &SpanVelocity<T>,
        pitch_rate: T,
    ) -> WingConstants<T> {
        WingConstants {
            velocity: SpanVelocity {
                chord: velocity.chord,
                normal: velocity.normal,
            },
            pitch_rate,
            x0: c(self.geometry.rotation_axis),
            rotational_force: self.options.rotational_force,
            side: side.sign(),
        }
    }

    /// The strips' forces a block at a time: first every strip's force into the block (no strip
    /// depends on another and there is no branch, so the compiler computes them in SIMD lanes),
    /// then their sum in the strips' order, as the strips would be summed one by one.
    #[inline(always)]
    fn sum_strips<T: RealField + Copy>(
        &self,
        wing: &WingConstants<T>,
        lift_drag: impl Fn(T) -> (T, T) + Copy,
    ) -> StripSums<T> {
        let mut sums = StripSums::zero();
        // not initialised: each block's strips are written before they are read
        let mut forces = [MaybeUninit::<StripSums<T>>::uninit(); BLOCK];
        for b in &self.strips {
            // (len is at most BLOCK; the min says so to the compiler, which then checks no index)
            let forces = &mut forces[..b.len.min(BLOCK)];
            for (j, force) in forces.iter_mut().enumerate() {
                force.write(wing.strip_force(
                    lift_drag,
                    b.radius[j],
                    b.chord[j],
                    b.translational[j],
                    (
                        b.rotational_mean[j],
                        b.rotational_half[j],
                        b.reversal_width[j],
                    ),
                ));
            }
            for force in forces.iter() {
                // SAFETY: the loop above wrote each of the block's first len forces
                sums += unsafe { force.assume_init() };
            }
        }
        sums
    }

    /// The added-mass force summed over the strips through the moments of their masses: each
    /// strip's `dF` (see [`BladeElementModel::wing_force`]) is `m_a` times terms in r and c;
    /// `(sin psi, cos psi)` of the rotation angle, as the frame took them.
    #[inline(always)]
    fn added_mass_sum<T: RealField + Copy>(
        &self,
        frame: &WingFrame<T>,
        k: &WingKinematics<T>,
        (sin_psi, cos_psi): (T, T),
    ) -> AddedMassSum<T> {
        let zero = Vector3::zeros();
        if !self.options.added_mass {
            return AddedMassSum {
                from_stroke_acceleration: (zero, zero),
                rest: (zero, zero),
                moving_point_torque: zero,
                rotation_moment: T::zero(),
                stroke_added_inertia: T::zero(),
            };
        }
        // The wing is rigid: every strip's normal turns at the same rate.
        let impulse = self.options.added_mass_model == AddedMassModel::Impulse;
        let normal_rate = if impulse {
            frame.span * (k.stroke_rate * sin_psi) - frame.chord * k.rotation_rate
        } else {
            zero
        };
        let mid_chord = c::<T>(0.5 - self.geometry.rotation_axis);
        // sum m_a w (r sin psi phi_dd), and of -u_n_dot's rest and of -u_n, from the sums
        // `mr = sum m_a w r` and `mc = sum m_a w c` for a weight w
        let parts = |mr: f64, mc: f64| {
            let (mr, mc): (T, T) = (c(mr), c(mc));
            (
                mr * sin_psi * k.stroke_acceleration,
                mr * k.stroke_rate * k.rotation_rate * cos_psi
                    + mc * mid_chord * k.rotation_acceleration,
                mr * k.stroke_rate * sin_psi + mc * mid_chord * k.rotation_rate,
            )
        };
        let m = &self.added_mass;
        let vectors = |(stroke_acceleration, rest_normal, rest_rate): (T, T, T)| {
            (
                frame.normal * stroke_acceleration,
                frame.normal * rest_normal + normal_rate * rest_rate,
            )
        };
        let (force_stroke, force_rest) = vectors(parts(m.r, m.c));
        let moment_parts = parts(m.r2, m.cr);
        let (moment_stroke, moment_rest) = vectors(moment_parts);
        // The point r span moves at r phi_d e_stroke and carries the impulse m_a u_n n:
        // -sum r_dot x p = phi_d (e_stroke x n) sum m_a r (-u_n), e_stroke x n = cos psi times
        // the rotation axis.
        let moving_point_torque = if impulse {
            frame.rotation_axis * (k.stroke_rate * cos_psi * moment_parts.2)
        } else {
            zero
        };
        // along the normal at the mid-chord (n_dot is normal to n), weighted by c; and the
        // plate's pitching added inertia, rho pi c^4/128 dr = m_a c^2 / 32
        let (stroke_acceleration, rest_normal, _) = parts(m.cr, m.c2);
        let rotation_moment = -mid_chord * (stroke_acceleration + rest_normal)
            - c::<T>(m.c2 / 32.0) * k.rotation_acceleration;
        AddedMassSum {
            from_stroke_acceleration: (force_stroke, moment_stroke),
            rest: (force_rest, moment_rest),
            moving_point_torque,
            rotation_moment,
            stroke_added_inertia: c::<T>(m.r2) * sin_psi * sin_psi,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mfi;

    /// The AVX2 build of the wing force gives the baseline's results to the bit, for every fit,
    /// every rotational and both added-mass models, each wing, with the chordwise flow of one sign
    /// along the span and with it reversing part way along (both are among the cases).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_build_equals_the_baseline_build() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        use CoefficientModel::*;
        let bits = |f: &WingForce<f64>| {
            let vectors = [
                f.force_body,
                f.torque_body,
                f.terms.translational,
                f.terms.rotational,
                f.terms.added_mass,
                f.center_of_pressure_body,
            ];
            let scalars = [
                f.lift,
                f.drag,
                f.angle_of_attack,
                f.stroke_moment,
                f.rotation_moment,
                f.stroke_added_inertia,
            ];
            let vectors = vectors.iter().flat_map(|v| v.iter().copied());
            vectors.chain(scalars).map(f64::to_bits).collect::<Vec<_>>()
        };
        // (stroke, stroke rate, rotation), air velocity, angular velocity
        let cases = [
            ((0.3, 900.0, 0.8), [0.3, 0.05, -0.1], [2.0, -3.0, 1.0]),
            ((-0.5, -700.0, 2.3), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            ((0.1, -60.0, 1.45), [0.1, 0.0, 0.6], [0.0, 4.0, 0.0]),
            ((1.0, 40.0, 1.65), [-0.2, 0.1, -0.5], [-5.0, 0.0, 2.0]),
            // chord nearly dorsal, rolling: on the right wing the flow reverses along the span
            ((0.0, 100.0, 1.55), [0.0, 0.0, 0.2], [50.0, 0.0, 0.0]),
        ];
        let (mut one_sign, mut reversing) = (0, 0);
        for coefficients in [Dickinson1999, Deng2006, WhitneyWood2010, Wang2004] {
            for rotational_model in [
                RotationalModel::KuttaAtTrailingEdge,
                RotationalModel::SaneDickinson2002,
                RotationalModel::KuttaContinuous,
            ] {
                for added_mass_model in [AddedMassModel::Impulse, AddedMassModel::SaneDickinson2001]
                {
                    let options = AeroOptions {
                        rotational_model,
                        added_mass_model,
                        ..AeroOptions::new(coefficients, 37)
                    };
                    let model =
                        BladeElementModel::new(mfi::AIR_DENSITY, mfi::wing_geometry(), options)
                            .unwrap();
                    for ((stroke, stroke_rate, rotation), air, omega) in cases {
                        let k = WingKinematics {
                            stroke,
                            stroke_rate,
                            stroke_acceleration: 3e5,
                            rotation,
                            rotation_rate: 900.0,
                            rotation_acceleration: -2e6,
                        };
                        let (air, omega) = (Vector3::from(air), Vector3::from(omega));
                        for side in [Side::Left, Side::Right] {
                            let motion = WingMotion {
                                side,
                                kinematics: &k,
                                air_velocity_body: &air,
                                angular_velocity_body: &omega,
                            };
                            let baseline = model.wing_force_baseline(motion);
                            // SAFETY: the processor has AVX2, checked above
                            let avx2 = unsafe { model.wing_force_avx2(motion) };
                            assert_eq!(bits(&baseline), bits(&avx2), "{coefficients:?}");
                            assert_ne!(baseline.terms.translational, Vector3::zeros());
                            // where along the span the chordwise flow has each sign
                            let frame = WingFrame::tilted(side, stroke, rotation, &model.tilt);
                            let hinge = model.hinge_body(side);
                            let (velocity, _) = span_velocity(&frame, &hinge, &k, &air, &omega);
                            let last = model.strips.last().unwrap();
                            let (hinge_end, tip_end) =
                                (model.strips[0].radius[0], last.radius[last.len - 1]);
                            let u_chord = |r: f64| velocity.at(r).0;
                            if u_chord(hinge_end) * u_chord(tip_end) > 0.0 {
                                one_sign += 1;
                            } else {
                                reversing += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(one_sign > 0 && reversing > 0, "{one_sign} {reversing}");
    }
}
