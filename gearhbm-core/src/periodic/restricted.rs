//! Fourier coefficients of a periodic function restricted to parts of a period of `ν`
//! mesh cycles: the contact force of docs/model.md §11 is one piecewise-smooth product
//! on each interval of one contact state, whose ends are the switching instants.

use num_complex::Complex64;

use super::cycles::cycle_pieces;
use super::{PeriodicFn, fourier};
use crate::series::Series;

impl PeriodicFn {
    /// Adds `z_q = ∫_I f(ν s mod 1) e^{−2πi q s} ds`, `q = 0..acc.len()`, to `acc`, where
    /// `s ∈ [0, 1)` is the time in periods of `ν` mesh cycles and `I` the union of the
    /// `intervals` `[a, b] ⊂ [0, 1]` (disjoint, each `a ≤ b`). Exact closed-form integrals
    /// on polynomial pieces and Gauss–Legendre quadrature on square-root pieces, as
    /// [`PeriodicFn::fourier`]; with `ν = 1` and `I = [0, 1]` the same coefficients.
    pub fn accumulate_restricted(
        &self,
        nu: usize,
        intervals: &[(f64, f64)],
        acc: &mut [Complex64],
    ) {
        let nu = nu.max(1);
        let omega1 = core::f64::consts::TAU / nu as f64;
        let scale = 1.0 / nu as f64;
        let mut part = alloc::vec![Complex64::new(0.0, 0.0); acc.len()];
        for (r, t0, t1) in cycle_pieces(intervals, nu) {
            let rf = r as f64;
            let mut j = self.locate(t0);
            while j < self.segs.len() && self.knots[j] < t1 {
                let p0 = t0.max(self.knots[j]);
                let p1 = t1.min(self.knots[j + 1]);
                if p1 > p0 {
                    let shift = p0 - self.knots[j];
                    if shift == 0.0 {
                        fourier::accumulate(&self.segs[j], rf + p0, p1 - p0, omega1, &mut part);
                    } else {
                        let seg = self.segs[j].shifted(shift);
                        fourier::accumulate(&seg, rf + p0, p1 - p0, omega1, &mut part);
                    }
                }
                j += 1;
            }
        }
        for (a, p) in acc.iter_mut().zip(&part) {
            *a += p * scale;
        }
    }

    /// The series (harmonics `0..=h` of the period of `ν` mesh cycles) of `f` times the
    /// indicator of `intervals`; see [`PeriodicFn::accumulate_restricted`].
    pub fn fourier_restricted(&self, nu: usize, intervals: &[(f64, f64)], h: usize) -> Series {
        let mut acc = alloc::vec![Complex64::new(0.0, 0.0); h + 1];
        self.accumulate_restricted(nu, intervals, &mut acc);
        Series::from_complex(&acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> PeriodicFn {
        let k = PeriodicFn::from_table("k", &[0.0, 0.3, 0.3, 0.7], &[1.0, 3.0, 2.0, 5.0]).unwrap();
        let c = k.sqrt_scaled(0.7).unwrap();
        k.add(&c).mul(&PeriodicFn::sawtooth()).unwrap()
    }

    /// The whole period gives the ordinary series; the restriction equals a direct
    /// midpoint-free Gauss–Legendre quadrature of the restricted integrand, for ν = 1, 2, 3.
    #[test]
    fn restricted_matches_quadrature() {
        let f = sample();
        let full = f.fourier_restricted(1, &[(0.0, 1.0)], 9);
        let direct = f.fourier(9);
        for n in 0..=9 {
            let (a, b) = (full.coef(n), direct.coef(n));
            assert!((a.0 - b.0).abs() < 1e-14 && (a.1 - b.1).abs() < 1e-14);
        }
        let (gx, gw) = crate::quadrature::gauss_legendre(24);
        for nu in 1..=3 {
            let intervals = [(0.05, 0.21), (0.4, 0.93)];
            let s = f.fourier_restricted(nu, &intervals, 7);
            // reference: split each interval at every mesh-cycle copy of every knot, then
            // 24-point Gauss–Legendre on each smooth piece (the sqrt radicand stays
            // positive here, so the rule converges geometrically)
            let mut cuts: alloc::vec::Vec<f64> = alloc::vec::Vec::new();
            for r in 0..nu {
                for k in f.knots() {
                    cuts.push((r as f64 + k) / nu as f64);
                }
            }
            for q in 0..=7 {
                let mut z = Complex64::new(0.0, 0.0);
                for &(a, b) in &intervals {
                    let mut pts: alloc::vec::Vec<f64> =
                        cuts.iter().copied().filter(|c| *c > a && *c < b).collect();
                    pts.insert(0, a);
                    pts.push(b);
                    for w in pts.windows(2) {
                        let h = w[1] - w[0];
                        for (x, wt) in gx.iter().zip(&gw) {
                            let s = w[0] + h * x;
                            let tau = crate::periodic::wrap(nu as f64 * s);
                            let v = f.eval(tau);
                            let ang = -core::f64::consts::TAU * q as f64 * s;
                            z += Complex64::from_polar(v * wt * h, ang);
                        }
                    }
                }
                let zq = s.complex(q as i64);
                assert!((z - zq).norm() < 1e-13, "nu {nu} q {q}: {z} vs {zq}");
            }
        }
    }
}
