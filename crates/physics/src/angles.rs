//! atan2, sin and cos as polynomials in the scalar's own arithmetic: no library call, so the
//! aerodynamics' strip loop stays in registers and the frames and angles of each step cost a
//! few dozen operations, and a dual number differentiates them as it does any other arithmetic.
//! Each is good to within a few units in the last place of f64 on the range it is used on
//! (tested against the library's).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use nalgebra::RealField;

/// `atan(x) = x P(x^2)` for `|x| <= tan(pi/8)`: the coefficients of P, lowest first, the
/// Chebyshev interpolant of `atan(x)/x` in `x^2` of degree 10, largest error 2.2e-16 relative
/// (scripts/atan_polynomial.py computes and checks them).
const ATAN: [f64; 11] = [
    1.0,
    -0.3333333333332844,
    0.1999999999885511,
    -0.14285714180976467,
    0.11111106180455946,
    -0.09090773074808414,
    0.07689953496306857,
    -0.06640233930429408,
    0.056883492268090106,
    -0.04348052215716462,
    0.021135373157693246,
];

/// `tan(pi/8) = sqrt(2) - 1`.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// `cos y = C(y^2)` and `sin y = y S(y^2)` for `|y| <= 1.9`: the coefficients of C and S, the
/// Chebyshev interpolants of degree 8 (largest errors 3.9e-16 and 3.1e-16 absolute; same script).
const COS: [f64; 9] = [
    0.9999999999999999,
    -0.49999999999999467,
    0.041666666666627244,
    -0.0013888888887767057,
    2.4801587141620888e-05,
    -2.75573064041313e-07,
    2.087615295482412e-09,
    -1.1454130318907392e-11,
    4.53197262802266e-14,
];
const SIN: [f64; 9] = [
    1.0,
    -0.16666666666666638,
    0.00833333333333125,
    -0.0001984126984067704,
    2.7557319139463554e-06,
    -2.5052101612690093e-08,
    1.6058724796484007e-10,
    -7.638391216918484e-13,
    2.6808834017087852e-15,
];

/// `sum c_k z^k`: neighbours paired as `c_2k + c_2k+1 z` (independent of each other), the pairs
/// summed by Horner's rule in `z^2`, a chain of dependent operations N/2 long, from the highest
/// pair (for odd N the last coefficient alone). The loop's count is a constant, so the compiler
/// unrolls it and the strip loop around it stays a loop without loops inside, which it can
/// vectorise.
#[inline(always)]
fn polynomial<T: RealField + Copy, const N: usize>(z: T, coefficients: &[f64; N]) -> T {
    let c = |k: usize| nalgebra::convert::<f64, T>(coefficients[k]);
    let pair = |k: usize| c(2 * k) + c(2 * k + 1) * z;
    let square = z * z;
    let highest = N.div_ceil(2) - 1;
    let mut sum = if N.is_multiple_of(2) {
        pair(highest)
    } else {
        c(N - 1)
    };
    for k in (0..highest).rev() {
        sum = sum * square + pair(k);
    }
    sum
}

/// `atan2(y, x)` for `x, y >= 0`, not both zero: the angle in [0, pi/2]. The ratio t of the
/// smaller to the larger is within [0, 1], and above tan(pi/8) `atan t = pi/4 + atan((t - 1)/(t + 1))`
/// brings it within `|t| <= tan(pi/8)` (one division either way). Written as selects, not
/// branches, so that the strips' angles vectorise (see [`super::blade_element`]).
#[inline(always)]
pub fn first_quadrant_angle<T: RealField + Copy>(y: T, x: T) -> T {
    let steep = y > x;
    let small = if steep { x } else { y };
    let large = if steep { y } else { x };
    let wide = small > large * nalgebra::convert(TAN_PI_8);
    let t = (if wide { small - large } else { small }) / (if wide { small + large } else { large });
    let base = nalgebra::convert::<f64, T>(if wide { FRAC_PI_4 } else { 0.0 });
    let angle = base + t * polynomial(t * t, &ATAN);
    let right_angle = nalgebra::convert::<f64, T>(FRAC_PI_2);
    if steep { right_angle - angle } else { angle }
}

/// `atan2(y, x)` for any `x, y` not both zero, in [-pi, pi]: the [`first_quadrant_angle`] of
/// `|y|, |x|`, reflected into the quadrant of `(x, y)`, a zero's sign taken as the library
/// takes it (`atan2(-0, -1) = -pi`).
#[inline(always)]
pub fn atan2<T: RealField + Copy>(y: T, x: T) -> T {
    let angle = first_quadrant_angle(y.abs(), x.abs());
    let angle = if x.is_sign_negative() {
        nalgebra::convert::<f64, T>(PI) - angle
    } else {
        angle
    };
    if y.is_sign_negative() { -angle } else { angle }
}

/// pi as `PI_HEAD + PI_TAIL`: the head has pi's leading 33 bits, so that its product with an
/// integer below 2^20 is exact (Cody & Waite 1980, Software Manual for the Elementary
/// Functions, ch. 8), and the tail is the rest rounded.
const PI_HEAD: f64 = 3.1415926534682512;
const PI_TAIL: f64 = 1.2154201013012384e-10;

/// Beyond this [rad] the reduction by multiples of pi below is no longer exact: the library's.
const REDUCIBLE: f64 = 1e5;

/// `(sin x, cos x)` for any x: `x = n pi + y` with `|y| <= pi/2`, where `sin x = (-1)^n sin y`
/// and `cos x = (-1)^n cos y`; beyond 1e5 rad (and for NaN or infinity) the library's. The
/// half-turn count n is taken from the real part (constant where the result is differentiable).
#[inline(always)]
pub fn sin_cos<T: RealField + Copy>(x: T) -> (T, T) {
    let real = nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN);
    // also NaN and infinity
    if real.is_nan() || real.abs() >= REDUCIBLE {
        return x.sin_cos();
    }
    let q = real / PI;
    // rounded to the nearest integer; |q| < 2^16, so it fits
    let n = (q + 0.5f64.copysign(q)) as i32;
    let y = x
        - nalgebra::convert::<f64, T>(n as f64 * PI_HEAD)
        - nalgebra::convert::<f64, T>(n as f64 * PI_TAIL);
    let (cos_y, sin_y) = cos_sin_near_zero(y);
    let sign: T = nalgebra::convert(if n % 2 == 0 { 1.0 } else { -1.0 });
    (sign * sin_y, sign * cos_y)
}

/// `(cos y, sin y)` for `|y| <= 1.9`.
#[inline(always)]
fn cos_sin_near_zero<T: RealField + Copy>(y: T) -> (T, T) {
    let square = y * y;
    (polynomial(square, &COS), y * polynomial(square, &SIN))
}

/// `y = x - pi/2` for x within [-0.3, pi + 0.3] (the coefficient fits' arguments at angles of
/// attack in [0, pi/2]), where `sin x = cos y` and `cos x = -sin y`.
fn from_right_angle<T: RealField + Copy>(x: T) -> T {
    let y = x - nalgebra::convert(FRAC_PI_2);
    debug_assert!(y.abs() < nalgebra::convert(1.9), "{x} outside the range");
    y
}

/// `sin x` for x within [-0.3, pi + 0.3].
#[inline(always)]
pub fn sin_within_half_turn<T: RealField + Copy>(x: T) -> T {
    cos_sin_near_zero(from_right_angle(x)).0
}

/// `cos x` for x within [-0.3, pi + 0.3].
#[inline(always)]
pub fn cos_within_half_turn<T: RealField + Copy>(x: T) -> T {
    -cos_sin_near_zero(from_right_angle(x)).1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_polynomials_agree_with_the_library_functions() {
        let n = 100_000;
        let (mut angle, mut sine) = (0.0f64, 0.0f64);
        for i in 0..=n {
            let a = FRAC_PI_2 * i as f64 / n as f64;
            let (y, x) = a.sin_cos();
            for (y, x) in [(y, x), (3.0 * y, 3.0 * x), (y * 1e-9, x * 1e-9)] {
                let want = y.atan2(x);
                angle = angle.max((first_quadrant_angle(y, x) - want).abs() / want.max(1e-300));
            }
            let x = -0.3 + (std::f64::consts::PI + 0.6) * i as f64 / n as f64;
            let (s, c) = (sin_within_half_turn(x), cos_within_half_turn(x));
            sine = sine.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        // a few units in the last place: relative for the angle, absolute for sin and cos
        assert!(angle < 1e-15, "atan2: {angle:e}");
        assert!(sine < 1e-15, "sin, cos: {sine:e}");
        println!("largest error: angle {angle:e} relative, sin and cos {sine:e}");
        assert_eq!(first_quadrant_angle(0.0, 2.0), 0.0);
        assert_eq!(first_quadrant_angle(2.0, 0.0), FRAC_PI_2);
    }

    #[test]
    fn atan2_sin_and_cos_of_any_angle_agree_with_the_library_functions() {
        let n = 200_000;
        let (mut angle, mut sine, mut far) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..=n {
            // every quadrant, the axes included
            let a = -PI + 2.0 * PI * i as f64 / n as f64;
            let (y, x) = a.sin_cos();
            angle = angle.max((atan2(y, x) - y.atan2(x)).abs());
            // a few turns either way, and far out where the reduction is still exact
            for x in [4.0 * a, 1e3 * a + 0.1, 3e4 * a] {
                let (s, c) = sin_cos(x);
                let error = (s - x.sin()).abs().max((c - x.cos()).abs());
                if x.abs() < 20.0 {
                    sine = sine.max(error);
                } else {
                    far = far.max(error);
                }
            }
        }
        assert!(angle < 1e-15, "atan2: {angle:e}");
        assert!(sine < 1e-15, "sin, cos: {sine:e}");
        // the library rounds x's own ulp (up to 1.5e-11 at 1e5) the same way: only y's error
        assert!(far < 1e-15, "sin, cos far out: {far:e}");
        println!("largest error: atan2 {angle:e}, sin and cos {sine:e} (far out {far:e})");
        assert_eq!(atan2(0.0, -1.0), PI);
        assert_eq!(atan2(-1.0, 0.0), -FRAC_PI_2);
        for (y, x) in [(0.0f64, -1.0f64), (-0.0, -1.0), (-0.0, 1.0), (1.0, -0.0)] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "{y} {x}");
        }
        assert_eq!(sin_cos(0.0).0, 0.0);
        assert!((sin_cos(0.0f64).1 - 1.0).abs() <= f64::EPSILON);
        let (s, c) = sin_cos(1e9);
        assert_eq!((s, c), 1e9f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
    }
}
