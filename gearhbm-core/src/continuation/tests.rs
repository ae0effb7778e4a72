use super::*;
use alloc::string::ToString;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

/// `R(u, λ) = u³ − u − λ`: an S-curve with folds at `u = ±1/√3`, `λ = ∓2/(3√3)`.
struct Cubic;

impl ContinuationProblem for Cubic {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&mut self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>> {
        Ok(DVector::from_element(1, u[0].powi(3) - u[0] - lambda))
    }
    fn linearize(&mut self, u: &DVector<f64>, lambda: f64) -> Result<Linearization> {
        Ok(Linearization {
            residual: self.residual(u, lambda)?,
            du: DMatrix::from_element(1, 1, 3.0 * u[0] * u[0] - 1.0),
            dlambda: DVector::from_element(1, -1.0),
        })
    }
}

#[test]
fn cubic_s_curve_has_both_folds() {
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        step: 0.05,
        max_step: 0.1,
        ..Default::default()
    };
    let mut seen = 0;
    let b = continue_branch(
        &mut Cubic,
        &DVector::from_element(1, -1.3),
        -1.0,
        &opts,
        &mut |_| {
            seen += 1;
            true
        },
    )
    .unwrap();
    assert_eq!(b.stop, StopReason::Bound { lambda: 1.0 });
    assert_eq!(seen, b.points.len());
    let folds = b.folds();
    assert_eq!(folds.len(), 2, "{folds:?}");
    let exact = 2.0 / (3.0 * 3f64.sqrt());
    let (f1, f2) = (&b.points[folds[0]], &b.points[folds[1]]);
    // the Illinois search stops at |dλ/ds| ≤ 1e-10; at a quadratic fold the error in λ
    // is of the order of its square, in u of its first power
    assert!((f1.lambda - exact).abs() < 1e-12, "{}", f1.lambda);
    assert!((f1.u[0] + 1.0 / 3f64.sqrt()).abs() < 1e-9, "{}", f1.u[0]);
    assert!((f2.lambda + exact).abs() < 1e-12, "{}", f2.lambda);
    assert!((f2.u[0] - 1.0 / 3f64.sqrt()).abs() < 1e-9);
    // every point on the curve, the end on the bound
    for p in &b.points {
        assert!((p.u[0].powi(3) - p.u[0] - p.lambda).abs() < 1e-12);
    }
    let end = b.points.last().unwrap();
    assert_eq!(end.lambda, 1.0);
    assert!(end.u[0] > 1.3);
    // the arclength increases
    assert!(b.points.windows(2).all(|w| w[1].arclength > w[0].arclength));
}

#[test]
fn cancel_and_max_points() {
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        max_points: 5,
        ..Default::default()
    };
    let u0 = DVector::from_element(1, -1.3);
    let b = continue_branch(&mut Cubic, &u0, -1.0, &opts, &mut |_| true).unwrap();
    assert_eq!(b.stop, StopReason::MaxPoints);
    assert_eq!(b.points.len(), 5);
    let mut count = 0;
    let b = continue_branch(&mut Cubic, &u0, -1.0, &opts, &mut |_| {
        count += 1;
        count < 3
    })
    .unwrap();
    assert_eq!(b.stop, StopReason::Cancelled);
    assert_eq!(b.points.len(), 3);
}

#[test]
fn refuses_bad_options_and_start() {
    let u0 = DVector::from_element(1, 0.0);
    let bad = ContinuationOptions {
        lambda_min: 1.0,
        lambda_max: 0.0,
        ..Default::default()
    };
    let e = continue_branch(&mut Cubic, &u0, 0.5, &bad, &mut |_| true).unwrap_err();
    assert!(e.to_string().starts_with("continuation.lambda"), "{e}");
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        ..Default::default()
    };
    let e = continue_branch(&mut Cubic, &u0, 2.0, &opts, &mut |_| true).unwrap_err();
    assert!(matches!(e, crate::error::Error::Invalid { .. }), "{e}");
}

/// One-harmonic balance of the Duffing oscillator `x″ + 2ζ x′ + x + γ x³ = F cos Ωt`
/// with `x = a cos Ωt + b sin Ωt`.
struct Duffing {
    zeta: f64,
    gamma: f64,
    force: f64,
}

impl Duffing {
    fn eval(&self, u: &DVector<f64>, w: f64) -> (DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let (a, b) = (u[0], u[1]);
        let r2 = a * a + b * b;
        let k = 1.0 - w * w + 0.75 * self.gamma * r2;
        let c = 2.0 * self.zeta * w;
        let r = DVector::from_vec(alloc::vec![k * a + c * b - self.force, k * b - c * a]);
        let g = 1.5 * self.gamma;
        let j = DMatrix::from_row_slice(
            2,
            2,
            &[k + g * a * a, c + g * a * b, -c + g * a * b, k + g * b * b],
        );
        let dl = DVector::from_vec(alloc::vec![
            -2.0 * w * a + 2.0 * self.zeta * b,
            -2.0 * w * b - 2.0 * self.zeta * a
        ]);
        (r, j, dl)
    }
}

impl ContinuationProblem for Duffing {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&mut self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>> {
        Ok(self.eval(u, lambda).0)
    }
    fn linearize(&mut self, u: &DVector<f64>, lambda: f64) -> Result<Linearization> {
        let (residual, du, dlambda) = self.eval(u, lambda);
        Ok(Linearization {
            residual,
            du,
            dlambda,
        })
    }
}

/// The folds of the amplitude equation `G(r², Ω) = r²[(1 − Ω² + ¾γr²)² + 4ζ²Ω²] − F² = 0`
/// where also `∂G/∂(r²) = 0`, by Newton in `(r², Ω)` from a guess: an independent route
/// to the fold speeds.
fn amplitude_fold(d: &Duffing, mut p: f64, mut w: f64) -> (f64, f64) {
    let kappa = 0.75 * d.gamma;
    for _ in 0..100 {
        let k = 1.0 - w * w + kappa * p;
        let c2 = 4.0 * d.zeta * d.zeta * w * w;
        let g = p * (k * k + c2) - d.force * d.force;
        let gp = k * k + c2 + 2.0 * p * k * kappa;
        // derivatives of g and gp in p and w
        let g_p = gp;
        let g_w = p * (2.0 * k * (-2.0 * w) + 8.0 * d.zeta * d.zeta * w);
        let gp_p = 2.0 * k * kappa + 2.0 * k * kappa + 2.0 * p * kappa * kappa;
        let gp_w = 2.0 * k * (-2.0 * w) + 8.0 * d.zeta * d.zeta * w + 2.0 * p * kappa * (-2.0 * w);
        let det = g_p * gp_w - g_w * gp_p;
        let dp = (-g * gp_w + gp * g_w) / det;
        let dw = (-gp * g_p + g * gp_p) / det;
        p += dp;
        w += dw;
        if dp.abs() + dw.abs() < 1e-15 {
            break;
        }
    }
    (p, w)
}

#[test]
fn duffing_response_folds_match_the_amplitude_equation() {
    let mut d = Duffing {
        zeta: 0.05,
        gamma: 0.5,
        force: 0.2,
    };
    let opts = ContinuationOptions {
        lambda_min: 0.5,
        lambda_max: 2.5,
        step: 0.05,
        max_step: 0.2,
        ..Default::default()
    };
    // static response at Ω = 0.5 as the start guess
    let b = continue_branch(
        &mut d,
        &DVector::from_vec(alloc::vec![0.25, 0.0]),
        0.5,
        &opts,
        &mut |_| true,
    )
    .unwrap();
    assert_eq!(b.stop, StopReason::Bound { lambda: 2.5 });
    let folds: Vec<&BranchPoint> = b.folds().iter().map(|&i| &b.points[i]).collect();
    assert_eq!(folds.len(), 2);
    // hardening: the upper fold (jump down) comes first along the branch
    let (hi, lo) = (folds[0], folds[1]);
    assert!(hi.lambda > lo.lambda);
    for f in [hi, lo] {
        let r2 = f.u[0] * f.u[0] + f.u[1] * f.u[1];
        let (p, w) = amplitude_fold(&d, r2, f.lambda);
        assert!((w - f.lambda).abs() < 1e-9 * w, "{} vs {w}", f.lambda);
        assert!((p - r2).abs() < 1e-7 * p, "{r2} vs {p}");
    }
    // every point satisfies the balance
    for p in &b.points {
        assert!(d.eval(&p.u, p.lambda).0.norm() < 1e-10);
    }
}
