//! The mesh deflection `d(s) = δ(s) − ε(ν s mod 1)` of a periodic solution over its period
//! (`s ∈ [0, 1)` spans `ν` mesh cycles; docs/model.md §11), its switching instants (the
//! roots of `d = 0` and `d = −b_l`), the contact state in between and its minimum.
//!
//! `δ` is a truncated Fourier series in `s` and `ε` piecewise linear, so `d` is smooth
//! between the nodes of `ε`. Roots and extrema are bracketed on a grid that contains those
//! nodes and samples the highest harmonic 4 times per period (fine enough that a pair
//! of roots between two grid points would also need an extremum of `d′` there: each
//! grid interval is checked for an interior extremum of `d` by the sign of `d′` at its
//! ends), then refined to round-off by Newton's method kept inside the bracket (on `d′`
//! with `d″` for an extremum, on `d` with `d′` for a root).

use alloc::vec::Vec;

use super::ContactState;
use crate::periodic::PeriodicFn;
use crate::series::Series;

/// Grid points per period of the highest harmonic.
const POINTS_PER_WAVE: usize = 4;
/// Fewest grid points per period.
const MIN_POINTS: usize = 64;
/// Newton iterations at most (a secant step of the bracket where Newton's would leave it).
const ROOT_ITERATIONS: usize = 100;
/// Bracket width (in periods) at which a root counts as found: a few ulps of `s ≈ 1`.
const ROOT_BRACKET: f64 = 1e-15;

/// One stretch of constant contact state, `[start, end)` in `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInterval {
    /// Start in `s` (periods of `ν` mesh cycles).
    pub start: f64,
    /// End in `s`.
    pub end: f64,
    /// The state inside.
    pub state: ContactState,
}

/// The mesh deflection of one periodic solution.
#[derive(Clone, Debug)]
pub struct Deflection<'a> {
    dte: &'a Series,
    nu: usize,
    eps: Option<&'a (PeriodicFn, PeriodicFn)>,
    /// Nodes of `ε` in `s`, sorted, in `[0, 1)`.
    eps_knots: Vec<f64>,
}

impl<'a> Deflection<'a> {
    /// `d = δ − ε` for `δ` (harmonics of the period `ν t_c`) and the static error
    /// `(ε(τ), dε/dτ)` of [`crate::model::GearModel::static_error`].
    pub fn new(dte: &'a Series, nu: usize, eps: Option<&'a (PeriodicFn, PeriodicFn)>) -> Self {
        let nu = nu.max(1);
        let mut eps_knots = Vec::new();
        if let Some((e, _)) = eps {
            for r in 0..nu {
                for &k in e.knots() {
                    if k < 1.0 {
                        eps_knots.push((r as f64 + k) / nu as f64);
                    }
                }
            }
            eps_knots.sort_by(f64::total_cmp);
            eps_knots.dedup();
        }
        Deflection {
            dte,
            nu,
            eps,
            eps_knots,
        }
    }

    /// `ε` at `s` (right limit at a node).
    fn eps_at(&self, s: f64) -> f64 {
        self.eps.map_or(0.0, |(e, _)| e.eval(self.nu as f64 * s))
    }

    /// `dε/ds` on the smooth piece that contains `(s, s + 0)`; `mid` is any point of that
    /// piece (the slope is constant between nodes).
    fn eps_slope(&self, mid: f64) -> f64 {
        self.eps.map_or(0.0, |(_, de)| {
            de.eval(self.nu as f64 * mid) * self.nu as f64
        })
    }

    /// `(δ(s), dδ/ds)` by the angle-addition recurrence (one `sin`/`cos` pair per call).
    pub fn dte_and_slope(&self, s: f64) -> (f64, f64) {
        let (v, dv, _) = self.dte_slope_curvature(s);
        (v, dv)
    }

    /// `(δ(s), dδ/ds, d²δ/ds²)` in one pass of the recurrence.
    fn dte_slope_curvature(&self, s: f64) -> (f64, f64, f64) {
        let x = core::f64::consts::TAU * s;
        let (s1, c1) = (libm::sin(x), libm::cos(x));
        let (mut sn, mut cn) = (0.0, 1.0);
        let mut v = self.dte.mean;
        let (mut dv, mut ddv) = (0.0, 0.0);
        for n in 0..self.dte.harmonics() {
            let (s2, c2) = (sn * c1 + cn * s1, cn * c1 - sn * s1);
            sn = s2;
            cn = c2;
            let (a, b) = (self.dte.cos[n], self.dte.sin[n]);
            let w = core::f64::consts::TAU * (n + 1) as f64;
            let (even, odd) = (a * cn + b * sn, b * cn - a * sn);
            v += even;
            dv += w * odd;
            ddv -= w * w * even;
        }
        (v, dv, ddv)
    }

    /// `d(s)`.
    pub fn eval(&self, s: f64) -> f64 {
        self.dte_and_slope(s).0 - self.eps_at(s)
    }

    /// Points of the uniform grid, `max(4H, 64)`.
    fn grid_points(&self) -> usize {
        (POINTS_PER_WAVE * self.dte.harmonics()).max(MIN_POINTS)
    }

    /// `(s, δ(s), dδ/ds)` on the uniform grid `s_j = j/m`, `m = max(4H, 64)`, closed by
    /// `s = 1` (which is `s = 0` again).
    fn uniform_samples(&self) -> Vec<(f64, f64, f64)> {
        let m = self.grid_points();
        let g = uniform_values(self.dte, m);
        let mut out: Vec<(f64, f64, f64)> = g
            .iter()
            .enumerate()
            .map(|(j, &(v, dv))| (j as f64 / m as f64, v, dv))
            .collect();
        out.push((1.0, g[0].0, g[0].1));
        out
    }

    /// Every grid interval with `d` at both ends and `d′` just inside both ends. The grid
    /// is the uniform one of [`Deflection::uniform_samples`] merged with the nodes of `ε`
    /// (a uniform point within 1e-14 of a node gives way to it).
    fn scan(&self) -> Vec<Scan> {
        if self.eps_knots.is_empty() {
            // the grid is the uniform one alone and `ε′ = 0`: the intervals straight from
            // the samples (a sweep's contact metrics are a sixth of its time, and the
            // intermediate list of points was a third of that)
            let m = self.grid_points();
            let g = uniform_values(self.dte, m);
            return (0..m)
                .map(|j| {
                    let k = (j + 1) % m;
                    Scan {
                        a: j as f64 / m as f64,
                        b: (j + 1) as f64 / m as f64,
                        da: g[j].0,
                        db: g[k].0,
                        sa: g[j].1,
                        sb: g[k].1,
                    }
                })
                .collect();
        }
        let mut pts: Vec<(f64, f64, f64)> = self
            .eps_knots
            .iter()
            .map(|&s| {
                let (v, dv) = self.dte_and_slope(s);
                (s, v, dv)
            })
            .collect();
        pts.extend(self.uniform_samples());
        // stable: at equal s the node (first) stays
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts.dedup_by(|a, b| (a.0 - b.0).abs() <= 1e-14);
        for p in &mut pts {
            p.1 -= self.eps_at(p.0);
        }
        pts.windows(2)
            .map(|w| {
                let ((a, da, va), (b, db, vb)) = (w[0], w[1]);
                let e = self.eps_slope(0.5 * (a + b));
                Scan {
                    a,
                    b,
                    da,
                    db,
                    sa: va - e,
                    sb: vb - e,
                }
            })
            .collect()
    }

    /// The interior extremum of a grid interval where `d′` changes sign: the root of
    /// `d′` by Newton's method with `d″` (`ε` is linear on the piece, so `d″ = δ″`), kept
    /// inside the shrinking bracket ([`safeguarded_newton`]).
    fn extremum(&self, sc: &Scan) -> Option<(f64, f64)> {
        if (sc.sa < 0.0 && sc.sb > 0.0) || (sc.sa > 0.0 && sc.sb < 0.0) {
            let e_slope = self.eps_slope(0.5 * (sc.a + sc.b));
            let e = safeguarded_newton(
                |s| {
                    let (_, dv, ddv) = self.dte_slope_curvature(s);
                    (dv - e_slope, ddv)
                },
                (sc.a, sc.sa),
                (sc.b, sc.sb),
            );
            Some((e, self.eval(e)))
        } else {
            None
        }
    }

    /// `min_s d(s)` and where it is: over the grid and the interior minima of the grid
    /// intervals that could go below the smallest grid value.
    pub fn minimum(&self) -> (f64, f64) {
        self.minimum_on(&self.scanned())
    }

    /// The grid scan that [`Deflection::minimum_on`] and [`Deflection::intervals_on`]
    /// start from: taken once where both are wanted.
    pub fn scanned(&self) -> Scanned {
        Scanned(self.scan())
    }

    /// [`Deflection::minimum`] from a scan of this deflection.
    pub fn minimum_on(&self, scanned: &Scanned) -> (f64, f64) {
        let scans = &scanned.0;
        let mut best = (0.0, f64::INFINITY);
        for sc in scans {
            for (s, v) in [(sc.a, sc.da), (sc.b, sc.db)] {
                if v < best.1 {
                    best = (s, v);
                }
            }
        }
        // the intervals that could hold an interior minimum below the grid's, lowest
        // bound first: once the lowest is refined, most others no longer could
        let mut candidates: Vec<(f64, &Scan)> = scans
            .iter()
            .filter(|sc| sc.sa < 0.0 && sc.sb > 0.0)
            .map(|sc| (sc.da.min(sc.db) - sc.dip(), sc))
            .filter(|(bound, _)| *bound < best.1)
            .collect();
        candidates.sort_by(|x, y| x.0.total_cmp(&y.0));
        for (bound, sc) in candidates {
            if bound < best.1
                && let Some((s, v)) = self.extremum(sc)
                && v < best.1
            {
                best = (s, v);
            }
        }
        best
    }

    /// The roots of `d(s) = level` in `[0, 1)`, sorted.
    fn roots(&self, scans: &[Scan], level: f64) -> Vec<f64> {
        let mut r = Vec::new();
        for sc in scans {
            let (ga, gb) = (sc.da - level, sc.db - level);
            // a pair of roots hidden between same-sign ends needs an interior extremum
            // that reaches the level: refine it only where the ends are within the
            // largest possible excursion of the level
            let hidden = ga * gb > 0.0
                && ga.abs().min(gb.abs()) < sc.dip()
                && ((ga > 0.0 && sc.sa < 0.0 && sc.sb > 0.0)
                    || (ga < 0.0 && sc.sa > 0.0 && sc.sb < 0.0));
            let ext = if hidden { self.extremum(sc) } else { None };
            let pieces = match ext {
                Some((e, de)) => [(sc.a, ga, e, de - level), (e, de - level, sc.b, gb)],
                None => [(sc.a, ga, sc.b, gb), (0.0, 0.0, 0.0, 0.0)],
            };
            let count = if ext.is_some() { 2 } else { 1 };
            for &(a, fa, b, fb) in &pieces[..count] {
                if fa == 0.0 {
                    r.push(a);
                } else if fa * fb < 0.0 {
                    r.push(self.root(level, a, fa, b, fb));
                }
            }
        }
        r.retain(|s| *s < 1.0);
        r.sort_by(f64::total_cmp);
        r.dedup_by(|a, b| (*a - *b).abs() <= 1e-15);
        r
    }

    /// The root of `d = level` in `[a, b]` (`d − level` of opposite signs `fa`, `fb` at the
    /// ends, no interior extremum): Newton from the secant point, kept inside the
    /// shrinking bracket ([`safeguarded_newton`]).
    fn root(&self, level: f64, a: f64, fa: f64, b: f64, fb: f64) -> f64 {
        let e_slope = self.eps_slope(0.5 * (a + b));
        safeguarded_newton(
            |s| {
                let (v, dv) = self.dte_and_slope(s);
                (v - self.eps_at(s) - level, dv - e_slope)
            },
            (a, fa),
            (b, fb),
        )
    }

    /// The contact states over the period for backlash `b_l` (`∞`: no back flank), as
    /// consecutive intervals covering `[0, 1)`; neighbours have different states except
    /// possibly the first and the last (the period wraps).
    pub fn intervals(&self, backlash: f64) -> Vec<ContactInterval> {
        self.intervals_on(&self.scanned(), backlash)
    }

    /// [`Deflection::intervals`] from a scan of this deflection.
    pub fn intervals_on(&self, scanned: &Scanned, backlash: f64) -> Vec<ContactInterval> {
        let scans = &scanned.0;
        let mut cuts = self.roots(scans, 0.0);
        if backlash.is_finite() {
            cuts.extend(self.roots(scans, -backlash));
            cuts.sort_by(f64::total_cmp);
        }
        cuts.insert(0, 0.0);
        cuts.push(1.0);
        let law = super::Backlash {
            backlash,
            damping: super::ContactDamping::Contact,
        };
        let mut out: Vec<ContactInterval> = Vec::with_capacity(cuts.len());
        for w in cuts.windows(2) {
            if w[1] <= w[0] {
                continue;
            }
            let state = law.state(self.eval(0.5 * (w[0] + w[1])));
            match out.last_mut() {
                Some(last) if last.state == state => last.end = w[1],
                _ => out.push(ContactInterval {
                    start: w[0],
                    end: w[1],
                    state,
                }),
            }
        }
        out
    }
}

/// `(δ(s_j), dδ/ds(s_j))` at `s_j = j/m`, `j = 0..m`, for `m ≥ 4H` a multiple of 4.
///
/// With `δ(s) = Σ_{|q|≤H} Z_q e^{2πiqs}` (`Z_q = (a_q − i b_q)/2`), the two real signals
/// are the real and imaginary parts of one inverse FFT of `Z_q (1 − 2πq)` (`q = −H..H`;
/// `m > 2H`, so the negative harmonics do not overlap the positive ones): `m log m`
/// operations where the direct sums take `2 m H`, the largest part of a sweep's contact
/// summaries before. The pairs are collected in the transform's own buffer (same size and
/// alignment), so the grid costs one allocation where it took three.
#[cfg(feature = "std")]
fn uniform_values(dte: &Series, m: usize) -> Vec<(f64, f64)> {
    use num_complex::Complex64;
    let mut z = alloc::vec![Complex64::new(0.0, 0.0); m];
    z[0] = Complex64::new(dte.mean, 0.0);
    for (i, (&a, &b)) in dte.cos.iter().zip(&dte.sin).enumerate() {
        let q = i + 1;
        let w = core::f64::consts::TAU * q as f64;
        let zq = Complex64::new(0.5 * a, -0.5 * b);
        z[q] = zq * (1.0 - w);
        z[m - q] = zq.conj() * (1.0 + w);
    }
    crate::fft_plans::inverse_in_place(&mut z);
    z.into_iter().map(|c| (c.re, c.im)).collect()
}

/// [`uniform_values`] without an FFT library (`no_std`): `cos 2πq s_j` and `sin 2πq s_j`
/// are entry `q j mod m` of one table of the `m`-th roots of unity, so the sums over
/// harmonics need no trigonometric recurrence and `m` sine–cosine pairs in all.
#[cfg(not(feature = "std"))]
fn uniform_values(dte: &Series, m: usize) -> Vec<(f64, f64)> {
    let (v, dv) = uniform_values_direct(dte, m);
    v.into_iter().zip(dv).collect()
}

/// The direct sums behind [`uniform_values`] without `std` (also the check of the FFT
/// route in the tests).
#[cfg(any(not(feature = "std"), test))]
fn uniform_values_direct(dte: &Series, m: usize) -> (Vec<f64>, Vec<f64>) {
    let (cos, sin) = roots_of_unity(m);
    let mut v = alloc::vec![dte.mean; m];
    let mut dv = alloc::vec![0.0; m];
    for (i, (&a, &b)) in dte.cos.iter().zip(&dte.sin).enumerate() {
        // q < m, so one subtraction keeps the index in range
        let q = i + 1;
        let w = core::f64::consts::TAU * q as f64;
        let mut k = 0;
        for (vj, dvj) in v.iter_mut().zip(dv.iter_mut()) {
            let (c, sn) = (cos[k], sin[k]);
            *vj += a * c + b * sn;
            *dvj += w * (b * c - a * sn);
            k += q;
            if k >= m {
                k -= m;
            }
        }
    }
    (v, dv)
}

/// `cos 2πj/m` and `sin 2πj/m` for `j = 0..m`, `m` a multiple of 4 (the grid's
/// `max(4H, 64)`): `m/4 + 1` cosines by `libm`, the rest by the quarter-wave symmetries
/// `sin x = cos(π/2 − x)`, `cos(π − x) = −cos x`, `cos(2π − x) = cos x`.
#[cfg(any(not(feature = "std"), test))]
fn roots_of_unity(m: usize) -> (Vec<f64>, Vec<f64>) {
    debug_assert!(
        m >= 4 && m.is_multiple_of(4),
        "the grid has max(4H, 64) points"
    );
    let quarter = m / 4;
    let c: Vec<f64> = (0..=quarter)
        .map(|j| libm::cos(core::f64::consts::TAU * j as f64 / m as f64))
        .collect();
    // cos 2πj/m for any j from the first quadrant's table
    let cos_at = |j: usize| {
        let j = j % m;
        match j / quarter {
            0 => c[j],
            1 => -c[2 * quarter - j],
            2 => -c[j - 2 * quarter],
            _ => c[m - j],
        }
    };
    let cos = (0..m).map(cos_at).collect();
    // sin 2πj/m = cos 2π(j − m/4)/m
    let sin = (0..m).map(|j| cos_at(j + 3 * quarter)).collect();
    (cos, sin)
}

/// The grid intervals of one deflection ([`Deflection::scanned`]).
pub struct Scanned(Vec<Scan>);

/// One grid interval: ends, `d` at the ends, `d′` just inside the ends.
struct Scan {
    a: f64,
    b: f64,
    da: f64,
    db: f64,
    sa: f64,
    sb: f64,
}

impl Scan {
    /// Twice the largest excursion of `d` beyond its end values inside the interval when
    /// `|d′|` varies monotonically between the ends: `2 (b − a) max(|d′_a|, |d′_b|)`.
    fn dip(&self) -> f64 {
        2.0 * (self.b - self.a) * self.sa.abs().max(self.sb.abs())
    }
}

/// The root of `g` in `[a, b]` (`g(a)`, `g(b)` given, of opposite signs, no other root
/// inside): Newton's method from the secant point with `eval(s) = (g(s), g′(s))`, each
/// step kept inside the bracket that the signs shrink, until a step or the bracket is a
/// few ulps of `s ≈ 1`. A Newton step that would leave the bracket is replaced by the
/// secant point of the bracket's ends; where that rounds onto an end too, the root is
/// within round-off of that end, which is returned (bisecting toward it instead took
/// some forty halvings, for 30 % of a sweep's extrema, measured).
fn safeguarded_newton(
    eval: impl Fn(f64) -> (f64, f64),
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
) -> f64 {
    let up = fb > fa;
    let mut s = a - fa * (b - a) / (fb - fa);
    for _ in 0..ROOT_ITERATIONS {
        let (g, slope) = eval(s);
        if g == 0.0 {
            return s;
        }
        if (g > 0.0) == up {
            (b, fb) = (s, g);
        } else {
            (a, fa) = (s, g);
        }
        let mut next = s - g / slope;
        if !(next > a && next < b) {
            next = a - fa * (b - a) / (fb - fa);
            if next <= a || next >= b {
                // the secant point rounds onto an end: the root is within round-off of it
                return next.clamp(a, b);
            }
            if next.is_nan() {
                next = 0.5 * (a + b);
            }
        }
        if (next - s).abs() <= ROOT_BRACKET || b - a <= ROOT_BRACKET {
            return next;
        }
        s = next;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_unity_by_symmetry() {
        // libm's values at x = fl(fl(2π j)/m) carry the rounding of 2π (2.4e-16), of the
        // product and of the quotient (half an ulp of numbers below 2π each, 4.4e-16),
        // the table's that of arguments below π/2 (2e-16): 1.5e-15 apart at most
        for m in [4, 64, 128, 132, 200] {
            let (c, s) = roots_of_unity(m);
            for j in 0..m {
                let x = core::f64::consts::TAU * j as f64 / m as f64;
                assert!((c[j] - libm::cos(x)).abs() <= 1.5e-15, "m {m} j {j}");
                assert!((s[j] - libm::sin(x)).abs() <= 1.5e-15, "m {m} j {j}");
            }
        }
    }

    /// The uniform grid (FFT route with `std`) equals the direct sums over the table of
    /// roots of unity and the pointwise recurrence.
    #[test]
    fn uniform_samples_match_pointwise() {
        let h = 37;
        let coef: Vec<f64> = (0..2 * h + 1)
            .map(|i| libm::sin(0.9 * i as f64 + 0.2 * (i * i) as f64) / (1 + i) as f64)
            .collect();
        let dte = Series::from_slice(&coef);
        let d = Deflection::new(&dte, 1, None);
        let pts = d.uniform_samples();
        let m = 4 * h;
        assert_eq!(pts.len(), m + 1);
        let (v1, dv1) = uniform_values_direct(&dte, m);
        for (j, &(s, v, dv)) in pts.iter().enumerate() {
            assert_eq!(s, j as f64 / m as f64);
            let (v0, dv0) = d.dte_and_slope(s);
            // round-off of sums of 2H+1 terms of order one (the slope's times 2πH), and
            // of an FFT of 4H points (log₂ 4H ≈ 7 rounding steps of the same sums)
            assert!((v - v0).abs() < 1e-13, "{s}: {v} vs {v0}");
            assert!(
                (dv - dv0).abs() < 1e-13 * 6.3 * h as f64,
                "{s}: {dv} vs {dv0}"
            );
            let k = j % m;
            assert!((v - v1[k]).abs() < 1e-13, "{s}: {v} vs {}", v1[k]);
            assert!((dv - dv1[k]).abs() < 1e-13 * 6.3 * h as f64);
        }
    }

    #[test]
    fn cosine_roots_states_and_minimum() {
        let mut dte = Series::zeros(3);
        dte.mean = 0.3;
        dte.cos[0] = 1.0;
        let d = Deflection::new(&dte, 1, None);
        let (s, m) = d.minimum();
        assert!((m + 0.7).abs() < 1e-15 && (s - 0.5).abs() < 1e-8, "{s} {m}");
        let x = libm::acos(-0.3) / core::f64::consts::TAU;
        let iv = d.intervals(f64::INFINITY);
        assert_eq!(iv.len(), 3);
        assert_eq!(iv[1].state, ContactState::Separated);
        assert!((iv[1].start - x).abs() < 1e-14 && (iv[1].end - (1.0 - x)).abs() < 1e-14);
        // back flank below −0.5: cos 2πs = −0.8
        let y = libm::acos(-0.8) / core::f64::consts::TAU;
        let iv = d.intervals(0.5);
        let states: Vec<_> = iv.iter().map(|i| i.state).collect();
        use ContactState::*;
        assert_eq!(states, [Drive, Separated, Back, Separated, Drive]);
        assert!((iv[2].start - y).abs() < 1e-13 && (iv[2].end - (1.0 - y)).abs() < 1e-13);
    }

    /// A grazing minimum between grid points is found (two roots 1e-4 apart).
    #[test]
    fn narrow_dip_between_grid_points() {
        // d = 1 − cos(2π·8(s − s0)) shifted so its minimum −1e-8 sits off the grid
        let n = 8;
        let mut dte = Series::zeros(n);
        let s0 = 0.3217;
        let w = core::f64::consts::TAU * n as f64;
        dte.mean = 1.0 - 1e-8;
        dte.cos[n - 1] = -libm::cos(w * s0);
        dte.sin[n - 1] = -libm::sin(w * s0);
        let d = Deflection::new(&dte, 1, None);
        let (s, m) = d.minimum();
        assert!((m + 1e-8).abs() < 1e-15, "{m}");
        let period = 1.0 / n as f64;
        let k = libm::round((s - s0) / period);
        assert!((s - s0 - k * period).abs() < 1e-7);
        let iv = d.intervals(f64::INFINITY);
        // eight dips, each separated
        assert_eq!(
            iv.iter()
                .filter(|i| i.state == ContactState::Separated)
                .count(),
            8
        );
    }

    /// With a static error, `d = δ − ε` and its minimum may sit at a node of `ε`.
    #[test]
    fn static_error_node_minimum() {
        let e = PeriodicFn::from_table("e", &[0.0, 0.37], &[0.0, 2.0]).unwrap();
        let eps = (e.clone(), e.derivative().unwrap());
        let dte = Series::constant(1.5, 4);
        let d = Deflection::new(&dte, 2, Some(&eps));
        // ε peaks at τ = 0.37, i.e. s = 0.185 and 0.685 for ν = 2
        let (s, m) = d.minimum();
        assert!((m + 0.5).abs() < 1e-14, "{m}");
        assert!(
            (s - 0.185).abs() < 1e-14 || (s - 0.685).abs() < 1e-14,
            "{s}"
        );
        let iv = d.intervals(f64::INFINITY);
        let sep: f64 = iv
            .iter()
            .filter(|i| i.state == ContactState::Separated)
            .map(|i| i.end - i.start)
            .sum();
        // ε ≥ 1.5 on τ ∈ [0.2775, 0.49625] (rise 2/0.37, fall 2/0.63): fraction 0.21875
        let exact = (0.37 - 1.5 / 2.0 * 0.37) + (0.63 * (1.0 - 1.5 / 2.0));
        assert!((sep - exact).abs() < 1e-13, "{sep} vs {exact}");
    }
}
