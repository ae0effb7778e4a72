//! Tabulated cumulative Fourier integrals of the square-root pieces of a periodic
//! function, so that its restricted Fourier coefficients (see
//! [`PeriodicFn::accumulate_restricted`]) cost one partial quadrature panel per interval
//! end instead of a quadrature of the whole interval: the harmonic balance of the backlash
//! model evaluates them at every Newton iterate (docs/model.md §11).
//!
//! On a segment `[τ_j, τ_{j+1})` a term `q(x) sqrt(l0 + l1 x)` (`x = τ − τ_j`) is
//! integrated in `u = sqrt(l0 + l1 x)` (through the parameter of `fourier::RootMap`) on
//! panels uniform in `u`, as [`PeriodicFn::fourier`] does; the table stores
//! `I_n(x_p) = ∫_0^{x_p} … e^{−iω_n τ} dx` at every panel edge, and `I_n(x)` at any `x`
//! adds the partial panel from the edge below. Polynomial parts keep their closed form.

use alloc::vec::Vec;
use num_complex::Complex64;

use super::cycles::cycle_pieces;
use super::fourier::{self, RootMap, root_panel};
use super::{PeriodicFn, RootTerm, Segment, poly};
use crate::series::Series;

struct RootTable {
    term: RootTerm,
    map: RootMap,
    panels: usize,
    /// `(panels + 1) × (h + 1)` cumulative integrals, row `p` at the panel edge
    /// `t_p = p / panels`.
    cum: Vec<Complex64>,
}

struct SegmentTable {
    /// The polynomial part, with constant-radicand square roots folded in.
    poly: Vec<f64>,
    roots: Vec<RootTable>,
}

/// Restricted Fourier coefficients of one [`PeriodicFn`] for a period of `ν` mesh cycles,
/// up to harmonic `h`, with the square-root pieces tabulated.
pub struct FourierTable {
    knots: Vec<f64>,
    segs: Vec<SegmentTable>,
    nu: usize,
    h: usize,
    omega1: f64,
}

impl RootTable {
    /// `I_n(x)`, `n < out.len()`, into `out`.
    fn integral(&self, x: f64, len: f64, start: f64, omega1: f64, h: usize, out: &mut [Complex64]) {
        let m = out.len();
        if x <= 0.0 {
            out.fill(Complex64::new(0.0, 0.0));
            return;
        }
        if x >= len {
            let row = self.panels * (h + 1);
            out.copy_from_slice(&self.cum[row..row + m]);
            return;
        }
        let n = self.panels as f64;
        let t = self.map.t_of(x, self.term.lin).clamp(0.0, 1.0);
        let p = (libm::floor(t * n).max(0.0) as usize).min(self.panels - 1);
        let row = p * (h + 1);
        out.copy_from_slice(&self.cum[row..row + m]);
        root_panel(&self.term, &self.map, start, omega1, p as f64 / n, t, out);
    }
}

/// The panels of a square-root term `r` on a segment of length `len` for harmonics up to
/// `ω_h = wmax`: the substitution and the number of panels uniform in its parameter
/// ([`RootMap::panels`]).
fn panels_of(r: &RootTerm, len: f64, wmax: f64) -> (RootMap, usize) {
    let map = RootMap::new(r.lin, len);
    (map, map.panels(wmax))
}

impl FourierTable {
    /// The bytes [`FourierTable::new`] would store for `f`, `nu` and `h`: 16 per harmonic
    /// and panel edge of every square-root term (the rest is small beside it).
    pub fn bytes(f: &PeriodicFn, nu: usize, h: usize) -> usize {
        let wmax = core::f64::consts::TAU / nu.max(1) as f64 * (h.max(1)) as f64;
        let mut edges = 0usize;
        for (j, s) in f.segs.iter().enumerate() {
            let len = f.knots[j + 1] - f.knots[j];
            for r in s
                .roots
                .iter()
                .filter(|r| !fourier::radicand_is_constant(r.lin, len))
            {
                edges = edges.saturating_add(panels_of(r, len, wmax).1 + 1);
            }
        }
        edges.saturating_mul((h + 1) * core::mem::size_of::<Complex64>())
    }

    /// Tables of `f` for harmonics `0..=h` of the period of `nu` mesh cycles.
    pub fn new(f: &PeriodicFn, nu: usize, h: usize) -> Self {
        let nu = nu.max(1);
        let omega1 = core::f64::consts::TAU / nu as f64;
        let wmax = omega1 * (h.max(1)) as f64;
        let mut segs = Vec::with_capacity(f.segs.len());
        for (j, s) in f.segs.iter().enumerate() {
            let start = f.knots[j];
            let len = f.knots[j + 1] - start;
            let mut p = s.poly.clone();
            let mut roots = Vec::new();
            for r in &s.roots {
                // constant to round-off: folded into the polynomial part, not tabulated
                if fourier::radicand_is_constant(r.lin, len) {
                    p = poly::add(&p, &poly::scale(&r.poly, libm::sqrt(r.lin[0].max(0.0))));
                    continue;
                }
                let (map, panels) = panels_of(r, len, wmax);
                let mut cum = alloc::vec![Complex64::new(0.0, 0.0); (panels + 1) * (h + 1)];
                let n = panels as f64;
                for k in 0..panels {
                    let (lo, hi) = cum.split_at_mut((k + 1) * (h + 1));
                    let next = &mut hi[..h + 1];
                    next.copy_from_slice(&lo[k * (h + 1)..]);
                    root_panel(
                        r,
                        &map,
                        start,
                        omega1,
                        k as f64 / n,
                        (k + 1) as f64 / n,
                        next,
                    );
                }
                roots.push(RootTable {
                    term: r.clone(),
                    map,
                    panels,
                    cum,
                });
            }
            segs.push(SegmentTable { poly: p, roots });
        }
        FourierTable {
            knots: f.knots.clone(),
            segs,
            nu,
            h,
            omega1,
        }
    }

    /// Highest harmonic tabulated.
    pub fn harmonics(&self) -> usize {
        self.h
    }

    /// Subharmonic index `ν` of the period.
    pub fn subharmonic(&self) -> usize {
        self.nu
    }

    /// The same as [`PeriodicFn::accumulate_restricted`] for `acc.len() ≤ h + 1`.
    pub fn accumulate(&self, intervals: &[(f64, f64)], acc: &mut [Complex64]) {
        let m = acc.len().min(self.h + 1);
        let nu = self.nu;
        let scale = 1.0 / nu as f64;
        let zero = Complex64::new(0.0, 0.0);
        let mut part = alloc::vec![zero; m];
        let mut cycle = alloc::vec![zero; m];
        let (mut i0, mut i1) = (alloc::vec![zero; m], alloc::vec![zero; m]);
        for (r, t0, t1) in cycle_pieces(intervals, nu) {
            let rf = r as f64;
            cycle.fill(zero);
            let mut j = self.knots.partition_point(|k| *k <= t0).saturating_sub(1);
            while j < self.segs.len() && self.knots[j] < t1 {
                let k0 = self.knots[j];
                let len = self.knots[j + 1] - k0;
                let p0 = t0.max(k0);
                let p1 = t1.min(self.knots[j + 1]);
                if p1 > p0 {
                    let st = &self.segs[j];
                    if st.poly.iter().any(|c| *c != 0.0) {
                        let seg = Segment {
                            poly: poly::shift(&st.poly, p0 - k0),
                            roots: Vec::new(),
                        };
                        // cycle offset r enters through the phase below
                        fourier::accumulate(&seg, p0, p1 - p0, self.omega1, &mut cycle);
                    }
                    for rt in &st.roots {
                        rt.integral(p1 - k0, len, k0, self.omega1, self.h, &mut i1);
                        rt.integral(p0 - k0, len, k0, self.omega1, self.h, &mut i0);
                        for ((c, x1), x0) in cycle.iter_mut().zip(&i1).zip(&i0) {
                            *c += x1 - x0;
                        }
                    }
                }
                j += 1;
            }
            // e^{−iω_n r}: the table integrates in the base cycle's τ
            let step = Complex64::from_polar(1.0, -self.omega1 * rf);
            let mut z = Complex64::new(scale, 0.0);
            for (pq, c) in part.iter_mut().zip(&cycle) {
                *pq += c * z;
                z *= step;
            }
        }
        for (a, p) in acc.iter_mut().zip(&part) {
            *a += p;
        }
    }

    /// The series of the restricted function to harmonic `n ≤ h`.
    pub fn series(&self, intervals: &[(f64, f64)], n: usize) -> Series {
        let mut acc = alloc::vec![Complex64::new(0.0, 0.0); n.min(self.h) + 1];
        self.accumulate(intervals, &mut acc);
        Series::from_complex(&acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`FourierTable::bytes`] is what [`FourierTable::new`] stores, for square-root
    /// terms with few panels (the minimum of two), many, and constant radicands.
    #[test]
    fn bytes_counts_what_the_table_stores() {
        let k = PeriodicFn::from_table("k", &[0.0, 0.3, 0.3, 0.7], &[1.0, 3.0, 2.0, 5.0]).unwrap();
        let flat = PeriodicFn::from_table("k", &[0.0, 0.5], &[2.0, 2.0]).unwrap();
        let f = k
            .sqrt_scaled(0.7)
            .unwrap()
            .add(&flat.sqrt_scaled(0.2).unwrap());
        for (nu, h) in [(1, 2), (1, 24), (2, 24), (1, 300)] {
            let t = FourierTable::new(&f, nu, h);
            let stored: usize = t
                .segs
                .iter()
                .flat_map(|s| &s.roots)
                .map(|r| r.cum.len() * core::mem::size_of::<Complex64>())
                .sum();
            assert!(stored > 0);
            assert_eq!(FourierTable::bytes(&f, nu, h), stored, "ν {nu} h {h}");
        }
    }

    /// The table gives the direct restricted quadrature's coefficients, for ν = 1, 2 and
    /// intervals that start and end inside panels, on knots, and span cycles.
    #[test]
    fn table_matches_direct_restriction() {
        let k = PeriodicFn::from_table("k", &[0.0, 0.3, 0.3, 0.7], &[1.0, 3.0, 2.0, 5.0]).unwrap();
        // sqrt with a radicand that vanishes at an end (k falls to 0 at τ = 1)
        let k0 = PeriodicFn::from_table("k", &[0.0, 0.5], &[0.0, 4.0]).unwrap();
        let f = k
            .sqrt_scaled(0.7)
            .unwrap()
            .add(&k0.sqrt_scaled(0.3).unwrap())
            .add(&k.mul(&PeriodicFn::sawtooth()).unwrap());
        for nu in [1, 2] {
            let t = FourierTable::new(&f, nu, 24);
            for iv in [
                alloc::vec![(0.0, 1.0)],
                alloc::vec![(0.05, 0.21), (0.4, 0.93)],
                alloc::vec![(0.15, 0.15 + 1e-7), (0.3 / nu as f64, 0.65)],
            ] {
                let a = t.series(&iv, 24);
                let b = f.fourier_restricted(nu, &iv, 24);
                for n in 0..=24 {
                    let (za, zb) = (a.complex(n as i64), b.complex(n as i64));
                    assert!(
                        (za - zb).norm() < 1e-14,
                        "ν {nu} {iv:?} n {n}: {za} vs {zb}"
                    );
                }
            }
        }
    }
}
