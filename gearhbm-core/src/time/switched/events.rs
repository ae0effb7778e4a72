//! Events on one integration step: the switching variable along the collocation
//! polynomial ([`StepPoly`]), the first exit from a mode's interval ([`first_exit`]), its
//! root and minimum on the polynomial, and the saltation matrix ([`saltation`]).

use super::super::GaussLegendre;
use super::super::gauss::MAX_STAGES;
use super::super::grid::Map;
use nalgebra::DMatrix;

/// The saltation matrix of a switching event: with the vector field `f⁻` before and `f⁺`
/// after the event at the same state, the surface `g(x, τ) = 0` with normal `n = ∂g/∂x`
/// and `∂g/∂τ`,
///
/// ```text
/// S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻ + ∂g/∂τ)
/// ```
///
/// maps a perturbation of the state just before the event to one just after it (Aizerman
/// & Gantmacher; Leine & Nijmeijer, *Dynamics and Bifurcations of Non-Smooth Mechanical
/// Systems*, 2004, §7.2). `None` when the denominator (the rate `dg/dτ` at which the
/// trajectory crosses the surface) is zero or not finite: a tangential touch.
pub fn saltation(
    f_minus: &[f64],
    f_plus: &[f64],
    normal: &[f64],
    dg_dtau: f64,
) -> Option<DMatrix<f64>> {
    let n = f_minus.len();
    if f_plus.len() != n || normal.len() != n {
        return None;
    }
    let rate: f64 = normal.iter().zip(f_minus).map(|(a, b)| a * b).sum::<f64>() + dg_dtau;
    if rate == 0.0 || !rate.is_finite() {
        return None;
    }
    let mut s: DMatrix<f64> = DMatrix::identity(n, n);
    for p in 0..n {
        let jump = (f_plus[p] - f_minus[p]) / rate;
        for q in 0..n {
            s[(p, q)] += jump * normal[q];
        }
    }
    if s.iter().all(|v| v.is_finite()) {
        Some(s)
    } else {
        None
    }
}

/// The switching variable along the collocation polynomial of one solved step, as a
/// function of the step fraction `θ ∈ [0, 1]`:
/// `v(θ) = wᵀx_0 + Σ_j (wᵀK̃_j) L_j(θ) − e(τ(θ))`.
pub(crate) struct StepPoly {
    /// `wᵀx_0`.
    pub wx: f64,
    /// `wᵀK̃_j`, `j < s`.
    pub wk: [f64; MAX_STAGES],
    pub s: usize,
    pub map: Map,
    pub u0: f64,
    pub du: f64,
}

impl StepPoly {
    pub(crate) fn tau(&self, theta: f64) -> f64 {
        self.map.tau(self.u0 + theta * self.du)
    }

    /// `v(θ)`.
    pub(crate) fn value(
        &self,
        gl: &GaussLegendre,
        offset: &dyn Fn(f64) -> (f64, f64),
        theta: f64,
    ) -> f64 {
        let mut l = [0.0; MAX_STAGES];
        gl.dense_weights(theta, &mut l[..self.s]);
        let sum: f64 = (0..self.s).map(|j| self.wk[j] * l[j]).sum();
        self.wx + sum - offset(self.tau(theta)).0
    }

    /// `dv/dθ`.
    pub(crate) fn slope(
        &self,
        gl: &GaussLegendre,
        offset: &dyn Fn(f64) -> (f64, f64),
        theta: f64,
    ) -> f64 {
        let mut l = [0.0; MAX_STAGES];
        gl.lagrange(theta, &mut l[..self.s]);
        let sum: f64 = (0..self.s).map(|j| self.wk[j] * l[j]).sum();
        let u = self.u0 + theta * self.du;
        sum - offset(self.map.tau(u)).1 * self.map.dtau(u) * self.du
    }
}

/// An exit from the interval `(lo, hi]` on `[a, b]` (step fractions): at `a` the
/// polynomial is inside, at `b` outside, through the upper threshold when `up`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Exit {
    pub a: f64,
    pub b: f64,
    pub up: bool,
}

/// The first exit of the sampled polynomial (`v[i]`, `dv[i]` at `theta[i]`, `theta[0] = 0`,
/// last = 1) from `(lo, hi]`. Sample 0 is the start of the step, inside by construction
/// (or on the threshold just crossed), so only later samples and the extrema between
/// samples (where `dv` changes sign: an excursion beyond a threshold and back within one
/// sample interval) are tested.
pub(crate) fn first_exit(
    v: &[f64],
    dv: &[f64],
    theta: &[f64],
    lo: f64,
    hi: f64,
    value: &dyn Fn(f64) -> f64,
    slope: &dyn Fn(f64) -> f64,
) -> Option<Exit> {
    let outside = |x: f64| x > hi || x <= lo;
    let gap = |x: f64| (x - lo).min(hi - x);
    for i in 1..v.len() {
        let (a, b) = (theta[i - 1], theta[i]);
        // Between two samples a polynomial whose slope changes sign moves beyond the
        // nearer end by at most about (b − a) max|dv|/2 (exactly that for a parabola);
        // twice that is far from every threshold, so the extremum need not be located.
        let reach = 2.0 * (b - a) * dv[i - 1].abs().max(dv[i].abs());
        if dv[i - 1] * dv[i] < 0.0 && gap(v[i - 1]).min(gap(v[i])) <= reach {
            let e = slope_root(slope, a, b, dv[i - 1]);
            let ve = value(e);
            if outside(ve) {
                return Some(Exit {
                    a,
                    b: e,
                    up: ve > hi,
                });
            }
            if outside(v[i]) {
                return Some(Exit {
                    a: e,
                    b,
                    up: v[i] > hi,
                });
            }
        } else if outside(v[i]) {
            return Some(Exit {
                a,
                b,
                up: v[i] > hi,
            });
        }
    }
    None
}

/// Bisection for the sign change of `slope` on `[a, b]` (`s_a` = slope at `a`), to the
/// resolution of f64.
pub(crate) fn slope_root(slope: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, s_a: f64) -> f64 {
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if slope(m) * s_a > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Root of `value(θ) − level` on `[a, b]` by [`crate::bracket::illinois`], to the
/// resolution of f64 (`a` when the bracket holds no sign change, which happens only for a
/// tangential touch at `a`).
pub(crate) fn poly_root(value: &dyn Fn(f64) -> f64, a: f64, b: f64, level: f64) -> f64 {
    let (fa, fb) = (value(a) - level, value(b) - level);
    if fa * fb > 0.0 {
        return a;
    }
    crate::bracket::illinois(
        |t| Some(value(t) - level),
        (a, fa),
        (b, fb),
        4.0 * f64::EPSILON,
        200,
    )
    .unwrap_or(a)
}

/// The minimiser of `value` on `[a, b]`: an end where the slope points outward, else the
/// root of the slope.
pub(crate) fn poly_min(
    slope: &dyn Fn(f64) -> f64,
    value: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
) -> f64 {
    let (sa, sb) = (slope(a), slope(b));
    if sa < 0.0 && sb > 0.0 {
        slope_root(slope, a, b, sa)
    } else if value(a) <= value(b) {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saltation_of_a_jump_in_the_velocity_field() {
        // x′ = 1 before, 2 after, surface x = 0.3: S = 1 + (2 − 1)/1 = 2.
        let s = saltation(&[1.0], &[2.0], &[1.0], 0.0).unwrap();
        assert_eq!(s[(0, 0)], 2.0);
        // A moving surface x − 0.5 τ = 0: the crossing rate is 1 − 0.5.
        let s = saltation(&[1.0], &[2.0], &[1.0], -0.5).unwrap();
        assert!((s[(0, 0)] - 3.0).abs() < 1e-15);
        assert!(saltation(&[0.0, 1.0], &[0.0, 2.0], &[1.0, 0.0], 0.0).is_none());
        assert!(saltation(&[1.0], &[2.0, 0.0], &[1.0], 0.0).is_none());
    }

    #[test]
    fn exits_and_excursions() {
        // v(θ) = (θ − 0.5)² − 0.01: inside (0, ∞) except on (0.4, 0.6).
        let value = |t: f64| (t - 0.5) * (t - 0.5) - 0.01;
        let slope = |t: f64| 2.0 * (t - 0.5);
        let theta: alloc::vec::Vec<f64> = (0..=4).map(|i| i as f64 / 4.0).collect();
        let v: alloc::vec::Vec<f64> = theta.iter().map(|&t| value(t)).collect();
        let dv: alloc::vec::Vec<f64> = theta.iter().map(|&t| slope(t)).collect();
        // No sample is outside: the excursion is found from the extremum at 0.5.
        let e = first_exit(&v, &dv, &theta, 0.0, f64::INFINITY, &value, &slope).unwrap();
        assert!(!e.up && e.a <= 0.4 && e.b >= 0.4 && e.b <= 0.6, "{e:?}");
        let r = poly_root(&value, e.a, e.b, 0.0);
        assert!((r - 0.4).abs() < 1e-15, "{r}");
        let m = poly_min(&slope, &value, 0.0, 1.0);
        assert!((m - 0.5).abs() < 1e-15);
        // Leaving through the top of (−1, 0.2]: v(1) = 0.24.
        let e = first_exit(&v, &dv, &theta, -1.0, 0.2, &value, &slope).unwrap();
        assert!(e.up && e.b == 1.0);
    }
}
