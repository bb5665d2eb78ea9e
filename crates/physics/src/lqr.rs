//! Linear-quadratic regulators for a law that acts once per sampling period: the continuous model
//! sampled with a zero-order hold, the discrete algebraic Riccati equation solved by the
//! structured doubling algorithm, and the optimal gain.
//!
//! **DARE** (the regulator minimising `sum x'Qx + u'Ru` of `x+ = A x + B u`, Anderson & Moore,
//! Optimal Control: Linear Quadratic Methods, 1990, section 2.4):
//! `P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q`, gain `K = (R + B'PB)^-1 B'PA`, law `u = -K x`.
//!
//! **Doubling** (Chu, Fan, Lin & Wang 2004, "Structure-preserving algorithms for periodic
//! discrete-time algebraic Riccati equations", Int. J. Control 77(8), algorithm SDA): from
//! `A_0 = A`, `G_0 = B R^-1 B'`, `H_0 = Q`, with `W = I + G_k H_k`,
//! `A_k+1 = A_k W^-1 A_k`, `G_k+1 = G_k + A_k W^-1 G_k A_k'`, `H_k+1 = H_k + A_k' H_k W^-1 A_k`;
//! `H_k` converges quadratically to the stabilising `P` when `(A, B)` is stabilisable and
//! `(Q^1/2, A)` detectable (each step doubles the horizon of the finite-horizon problem).

use nalgebra::DMatrix;

/// The most doubling steps: each doubles the horizon, so 60 reach 2^60 periods; a stabilisable
/// problem converges within a few tens.
const MAX_DOUBLINGS: usize = 60;

/// `(A_d, B_d)` of `x_dot = A x + B u` sampled every `period` with `u` held in between:
/// `exp([[A, B], [0, 0]] period) = [[A_d, B_d], [0, I]]` (Van Loan 1978, "Computing integrals
/// involving the matrix exponential", IEEE T-AC 23(3)).
pub fn zero_order_hold(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    period: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut block = DMatrix::zeros(n + m, n + m);
    block.view_mut((0, 0), (n, n)).copy_from(&(a * period));
    block.view_mut((0, n), (n, m)).copy_from(&(b * period));
    let e = block.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// The stabilising solution `P` of the DARE by doubling; an error when it does not converge
/// (an unstable mode that `B` cannot reach or `Q` does not see) or `R` is not invertible.
pub fn solve_dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, String> {
    let n = a.nrows();
    let r_inv = r
        .clone()
        .try_inverse()
        .ok_or("the input weight R is singular")?;
    let (mut a_k, mut g, mut h) = (a.clone(), b * r_inv * b.transpose(), q.clone());
    let identity = DMatrix::<f64>::identity(n, n);
    for _ in 0..MAX_DOUBLINGS {
        let w = (&identity + &g * &h)
            .lu()
            .try_inverse()
            .ok_or("the doubling met a singular I + G H")?;
        let w_a = &w * &a_k;
        let h_next = &h + a_k.transpose() * &h * &w_a;
        g = &g + &a_k * &w * &g * a_k.transpose();
        a_k = &a_k * w_a;
        let change = (&h_next - &h).amax();
        h = h_next;
        if !h.iter().all(|x| x.is_finite()) {
            break;
        }
        if change <= 1e-13 * h.amax() {
            // symmetric up to rounding; make it exactly so
            return Ok((&h + h.transpose()) * 0.5);
        }
    }
    Err(
        "the Riccati equation has no stabilising solution: an unstable mode the inputs cannot \
         move or the weights do not see"
            .into(),
    )
}

/// Largest DARE residual accepted, relative to `P`: a converged doubling leaves rounding
/// (1e-13 on the tests' problems); a badly conditioned problem can converge to a `P` that does
/// not solve the equation, and its gain must not fly.
const RESIDUAL: f64 = 1e-8;

/// `K = (R + B'PB)^-1 B'PA` for the DARE's `P`: the law `u = -K x` minimises
/// `sum x'Qx + u'Ru`. Refused unless `P` solves the equation (its residual within [`RESIDUAL`]
/// of `P`) and the gain stabilises the sampled model.
pub fn dlqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, String> {
    gain(a, b, q, r, &solve_dare(a, b, q, r)?)
}

/// The gain of `P`, checked as [`dlqr`] says.
fn gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Result<DMatrix<f64>, String> {
    let bt_p = b.transpose() * p;
    let k = (r + &bt_p * b)
        .lu()
        .solve(&(bt_p * a))
        .ok_or("R + B'PB is singular")?;
    let residual = (a.transpose() * p * (a - b * &k) + q - p).amax();
    if !residual.is_finite() || residual > RESIDUAL * p.amax() {
        return Err(format!(
            "the Riccati equation is badly conditioned: its solution leaves a residual of \
             {residual:.1e} against {:.1e}",
            p.amax()
        ));
    }
    let radius = spectral_radius(&(a - b * &k));
    if !radius.is_finite() || radius >= 1.0 {
        return Err(format!(
            "the LQR gain does not stabilise the sampled model (closed-loop spectral radius \
             {radius:.3})"
        ));
    }
    Ok(k)
}

/// The largest modulus among the eigenvalues of `m`: below 1 when `x+ = m x` is stable.
pub fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scalar(x: f64) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, x)
    }

    #[test]
    fn the_scalar_riccati_equation_has_its_closed_form() {
        // P = q + a^2 P - a^2 b^2 P^2 / (r + b^2 P) is b^2 P^2 + (r (1 - a^2) - q b^2) P - q r = 0
        for (a, b, q, r) in [
            (1.2f64, 0.5, 1.0, 2.0),
            (0.5, 1.0, 3.0, 0.1),
            (-2.0, 0.3, 1.0, 1.0),
        ] {
            let c = r * (1.0 - a * a) - q * b * b;
            let exact = (-c + (c * c + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
            let p = solve_dare(&scalar(a), &scalar(b), &scalar(q), &scalar(r)).unwrap()[(0, 0)];
            assert!((p - exact).abs() < 1e-12 * exact, "{p} against {exact}");
            let k = dlqr(&scalar(a), &scalar(b), &scalar(q), &scalar(r)).unwrap()[(0, 0)];
            assert!((k - a * b * exact / (r + b * b * exact)).abs() < 1e-12 * k.abs());
            assert!((a - b * k).abs() < 1.0, "the closed loop is stable");
        }
    }

    #[test]
    fn the_sampled_double_integrator_tends_to_its_continuous_lqr_gains() {
        // x'' = u, cost x^2 + x'^2 + u^2 over time: the continuous Riccati equation gives
        // P = [[sqrt 3, 1], [1, sqrt 3]] and the law u = -x - sqrt(3) x'; sampled at T the discrete law with weights
        // Q T, R T tends to it as T -> 0, the difference first order in T
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let errors: Vec<f64> = [1e-2, 1e-3]
            .iter()
            .map(|&t| {
                let (ad, bd) = zero_order_hold(&a, &b, t);
                assert!((ad[(0, 1)] - t).abs() < 1e-15 && (bd[(0, 0)] - t * t / 2.0).abs() < 1e-15);
                let q = DMatrix::from_diagonal_element(2, 2, t);
                let k = dlqr(&ad, &bd, &q, &scalar(t)).unwrap();
                ((k[(0, 0)] - 1.0).powi(2) + (k[(0, 1)] - 3f64.sqrt()).powi(2)).sqrt()
            })
            .collect();
        assert!(errors[1] < 2e-3, "{errors:?}");
        assert!(errors[0] / errors[1] > 8.0, "first order in T: {errors:?}");
    }

    #[test]
    fn the_doubling_solves_a_coupled_unstable_system() {
        // four states, two of them unstable, two inputs: P satisfies the equation and stabilises
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.1, 0.2, 0.0, 0.05, 0.0, 0.9, 0.3, 0.0, 0.1, 0.0, 1.05, 0.2, 0.0, 0.0, 0.0, 1.0,
            ],
        );
        let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.1, 1.0, 0.0, 0.0, 0.5, 0.2, 0.3]);
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[1.0, 2.0, 0.5, 1.0]));
        let r = DMatrix::from_diagonal_element(2, 2, 0.3);
        let p = solve_dare(&a, &b, &q, &r).unwrap();
        let bt_p = b.transpose() * &p;
        let gain = (&r + &bt_p * &b).try_inverse().unwrap() * &bt_p * &a;
        let residual = a.transpose() * &p * &a - a.transpose() * &p * &b * &gain + &q - &p;
        assert!(residual.norm() < 1e-12 * p.norm(), "{}", residual.norm());
        let k = dlqr(&a, &b, &q, &r).unwrap();
        assert!(spectral_radius(&a) > 1.0 && spectral_radius(&(&a - &b * &k)) < 1.0);
    }

    #[test]
    fn a_solution_that_does_not_solve_the_equation_is_refused() {
        // the scalar DARE's P (closed form below) solves it; 1% off leaves a residual of 1%
        let (a, b, q, r) = (scalar(1.2), scalar(1.0), scalar(1.0), scalar(1.0));
        let p = solve_dare(&a, &b, &q, &r).unwrap();
        assert!(gain(&a, &b, &q, &r, &p).is_ok());
        let error = gain(&a, &b, &q, &r, &(&p * 1.01)).unwrap_err();
        assert!(error.contains("badly conditioned"), "{error}");
        // a P whose gain leaves the unstable mode unstable (P = 0: no feedback)
        let zero = scalar(0.0);
        let error = gain(&a, &b, &zero, &r, &zero).unwrap_err();
        assert!(error.contains("does not stabilise"), "{error}");
    }

    #[test]
    fn an_unreachable_unstable_mode_is_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[1.5, 0.0, 0.0, 0.5]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let error = solve_dare(&a, &b, &q, &scalar(1.0)).unwrap_err();
        assert!(error.contains("no stabilising solution"), "{error}");
    }
}
