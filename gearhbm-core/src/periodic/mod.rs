//! Periodic, piecewise-smooth functions of the dimensionless time `τ ∈ [0, 1)`, with
//! jumps, and their exact Fourier series (docs/model.md §4).
//!
//! On each segment `[τ_j, τ_{j+1})` a function is
//! `p(x) + Σ_r q_r(x) sqrt(l_r(x))`, `x = τ − τ_j`, with polynomials `p`, `q_r` and linear
//! `l_r`. Polynomials cover the stiffness tables, sliding signs, `f0` and their products;
//! the square-root terms cover the damping `c_i = 2ζ sqrt(k_i m_e)` and its products.

mod cycles;
mod exponentials;
mod fourier;
pub(crate) mod poly;
mod restricted;
pub mod table;

use alloc::string::ToString;
use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::series::Series;

/// Knots closer than this (in `τ`) are one knot.
pub const KNOT_TOLERANCE: f64 = 1e-12;

/// `q(x) sqrt(l0 + l1 x)` on a segment.
#[derive(Clone, Debug, PartialEq)]
pub struct RootTerm {
    /// `[l0, l1]`: the radicand, non-negative on the segment.
    pub lin: [f64; 2],
    /// The polynomial factor `q`.
    pub poly: Vec<f64>,
}

/// One smooth piece: `poly(x) + Σ roots`, `x` measured from the segment start.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Segment {
    /// Polynomial part, coefficients of `x^k`.
    pub poly: Vec<f64>,
    /// Square-root terms.
    pub roots: Vec<RootTerm>,
}

impl Segment {
    fn eval(&self, x: f64) -> f64 {
        let mut v = poly::eval(&self.poly, x);
        for r in &self.roots {
            v += poly::eval(&r.poly, x) * libm::sqrt((r.lin[0] + r.lin[1] * x).max(0.0));
        }
        v
    }

    /// The same piece in a variable that starts `s` later.
    fn shifted(&self, s: f64) -> Segment {
        Segment {
            poly: poly::shift(&self.poly, s),
            roots: self
                .roots
                .iter()
                .map(|r| RootTerm {
                    lin: [r.lin[0] + r.lin[1] * s, r.lin[1]],
                    poly: poly::shift(&r.poly, s),
                })
                .collect(),
        }
    }

    fn add(&self, other: &Segment) -> Segment {
        let mut roots = self.roots.clone();
        for r in &other.roots {
            match roots.iter_mut().find(|q| q.lin == r.lin) {
                Some(q) => q.poly = poly::add(&q.poly, &r.poly),
                None => roots.push(r.clone()),
            }
        }
        Segment {
            poly: poly::add(&self.poly, &other.poly),
            roots,
        }
    }

    /// `self · other`: the polynomial product, the cross terms `p · q sqrt(l)` (merged
    /// by radicand as [`Segment::add`] merges them) and `q_a q_b l` for two roots of the
    /// same radicand, built in place (one allocation per polynomial).
    fn mul(&self, other: &Segment) -> Result<Segment> {
        let mut out_poly = poly::mul(&self.poly, &other.poly);
        let mut roots: Vec<RootTerm> = Vec::with_capacity(self.roots.len() + other.roots.len());
        for (p, rs) in [(&self.poly, &other.roots), (&other.poly, &self.roots)] {
            for r in rs {
                let q = poly::mul(p, &r.poly);
                match roots.iter_mut().find(|x| x.lin == r.lin) {
                    Some(x) => x.poly = poly::add(&x.poly, &q),
                    None => roots.push(RootTerm {
                        lin: r.lin,
                        poly: q,
                    }),
                }
            }
        }
        for a in &self.roots {
            for b in &other.roots {
                if a.lin != b.lin {
                    return Err(Error::invalid(
                        "periodic function",
                        "product of two different square roots is not representable",
                    ));
                }
                // sqrt(l) · sqrt(l) = l
                let p = poly::mul(&poly::mul(&a.poly, &b.poly), &a.lin);
                out_poly = poly::add(&out_poly, &p);
            }
        }
        Ok(Segment {
            poly: out_poly,
            roots,
        })
    }
}

/// A periodic function on `[0, 1)` made of smooth [`Segment`]s between knots
/// `0 = τ_0 < τ_1 < … < τ_m = 1`. It is right-continuous at the knots; a jump is a knot
/// where the neighbouring pieces disagree.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicFn {
    knots: Vec<f64>,
    segs: Vec<Segment>,
    /// Where to look for `τ` among the knots (derived from `knots` alone).
    index: KnotIndex,
}

/// Evaluation of a [`PeriodicFn`] at increasing `τ` ([`PeriodicFn::cursor`]).
#[derive(Clone, Debug)]
pub struct Cursor<'a> {
    f: &'a PeriodicFn,
    /// The segment of the last point.
    j: usize,
}

impl Cursor<'_> {
    /// The value at `τ ∈ [0, 1)`, the limit from the right at a knot (as
    /// [`PeriodicFn::eval`]); a `τ` below the last point's costs a search.
    pub fn eval(&mut self, tau: f64) -> f64 {
        let f = self.f;
        if tau < f.knots[self.j] {
            self.j = f.locate(tau);
        }
        while self.j + 1 < f.segs.len() && f.knots[self.j + 1] <= tau {
            self.j += 1;
        }
        f.segs[self.j].eval(tau - f.knots[self.j])
    }
}

/// Buckets of equal width over `[0, 1]` for a function of many knots (a measured table):
/// entry `b` counts the knots `≤ b/M`, so the knots `≤ τ` number between the entries of
/// the buckets around `τ` and a search among those few replaces one over all knots. The
/// time-domain reference evaluates the coefficients at every stage of every step, which
/// for a table of 10⁵ nodes made the binary search over all knots its largest cost.
/// Empty (plain binary search) for functions of few knots.
#[derive(Clone, Debug, Default, PartialEq)]
struct KnotIndex(Vec<u32>);

/// Functions with more knots than this get a [`KnotIndex`].
const INDEXED_KNOTS: usize = 64;

impl KnotIndex {
    fn of(knots: &[f64]) -> Self {
        let n = knots.len();
        if n <= INDEXED_KNOTS || u32::try_from(n).is_err() {
            return KnotIndex::default();
        }
        let m = n;
        let mut counts = Vec::with_capacity(m + 1);
        let mut c = 0usize;
        for b in 0..=m {
            let edge = b as f64 / m as f64;
            while c < n && knots[c] <= edge {
                c += 1;
            }
            // n fits in u32 (checked above)
            counts.push(c as u32);
        }
        KnotIndex(counts)
    }

    /// The number of knots `≤ t` (`t` in `[0, 1)`): `knots.partition_point(|k| k <= t)`.
    fn count_at_most(&self, knots: &[f64], t: f64) -> usize {
        let m = self.0.len().saturating_sub(1);
        if m == 0 || !(0.0..1.0).contains(&t) {
            return knots.partition_point(|k| *k <= t);
        }
        // bucket b holds t up to round-off; one bucket either side bounds the count
        let b = ((t * m as f64) as usize).min(m - 1);
        let lo = self.0[b.saturating_sub(1)] as usize;
        let hi = (self.0[(b + 2).min(m)] as usize).min(knots.len());
        lo + knots[lo..hi].partition_point(|k| *k <= t)
    }
}

impl PeriodicFn {
    /// The constant `c`.
    pub fn constant(c: f64) -> Self {
        PeriodicFn {
            index: KnotIndex::default(),
            knots: alloc::vec![0.0, 1.0],
            segs: alloc::vec![Segment {
                poly: alloc::vec![c],
                roots: Vec::new()
            }],
        }
    }

    /// `f0(τ) = mod(τ, 1)` (Eq. 4b).
    pub fn sawtooth() -> Self {
        PeriodicFn {
            index: KnotIndex::default(),
            knots: alloc::vec![0.0, 1.0],
            segs: alloc::vec![Segment {
                poly: alloc::vec![0.0, 1.0],
                roots: Vec::new()
            }],
        }
    }

    /// `before` on `[0, at)` and `after` on `[at, 1)`; `at` is clamped to `[0, 1]`.
    pub fn step(at: f64, before: f64, after: f64) -> Self {
        if at <= KNOT_TOLERANCE {
            return Self::constant(after);
        }
        if at >= 1.0 - KNOT_TOLERANCE {
            return Self::constant(before);
        }
        PeriodicFn {
            index: KnotIndex::default(),
            knots: alloc::vec![0.0, at, 1.0],
            segs: alloc::vec![
                Segment {
                    poly: alloc::vec![before],
                    roots: Vec::new()
                },
                Segment {
                    poly: alloc::vec![after],
                    roots: Vec::new()
                },
            ],
        }
    }

    /// Piecewise-linear function through nodes `(τ_j, v_j)` on `[0, 1)` (docs/model.md §4):
    /// `τ_0 = 0`, `τ` non-decreasing, last `τ ≤ 1` (and `τ = 1` at most once); from the
    /// last node it runs linearly to `v_0` at `τ = 1`. A `τ` given twice is a jump (value
    /// before, value after); three times is refused. `key` names the input in errors.
    pub fn from_table(key: &str, tau: &[f64], v: &[f64]) -> Result<Self> {
        check_table(key, tau, key, v)?;
        if tau[0] != 0.0 {
            return Err(Error::invalid(
                key,
                alloc::format!("the first tau must be 0, got {}", tau[0]),
            ));
        }
        let last = tau[tau.len() - 1];
        if last > 1.0 {
            return Err(Error::invalid(
                key,
                alloc::format!("tau must not exceed 1, got {last}"),
            ));
        }
        if tau.len() >= 2 && tau[tau.len() - 2] == 1.0 {
            return Err(Error::invalid(key, "tau = 1 may appear at most once"));
        }
        let mut nodes: Vec<(f64, f64)> = tau.iter().copied().zip(v.iter().copied()).collect();
        if last < 1.0 {
            nodes.push((1.0, v[0]));
        }
        Ok(Self::from_nodes(&nodes))
    }

    /// Piecewise-linear through checked nodes from `τ = 0` to `τ = 1` (repeated `τ` =
    /// jump), without validation.
    pub(crate) fn from_nodes(nodes: &[(f64, f64)]) -> Self {
        let mut knots = alloc::vec![0.0];
        let mut segs = Vec::new();
        for w in nodes.windows(2) {
            let ((t0, v0), (t1, v1)) = (w[0], w[1]);
            if t1 - t0 <= KNOT_TOLERANCE {
                continue;
            }
            knots.push(t1);
            segs.push(Segment {
                poly: alloc::vec![v0, (v1 - v0) / (t1 - t0)],
                roots: Vec::new(),
            });
        }
        if let Some(k) = knots.last_mut() {
            *k = 1.0;
        }
        PeriodicFn {
            index: KnotIndex::of(&knots),
            knots,
            segs,
        }
    }

    /// Knots `0 = τ_0 < … < τ_m = 1`.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Segments, one per knot interval.
    pub fn segments(&self) -> &[Segment] {
        &self.segs
    }

    /// Whether every piece is a polynomial (no square-root terms).
    pub fn is_polynomial(&self) -> bool {
        self.segs.iter().all(|s| s.roots.is_empty())
    }

    fn locate(&self, tau: f64) -> usize {
        // index j with knots[j] <= tau < knots[j+1]
        let idx = self.index.count_at_most(&self.knots, tau);
        idx.saturating_sub(1).min(self.segs.len() - 1)
    }

    /// Value at `τ` (taken modulo 1), the limit from the right at a knot.
    pub fn eval(&self, tau: f64) -> f64 {
        let t = wrap(tau);
        let j = self.locate(t);
        self.segs[j].eval(t - self.knots[j])
    }

    /// [`PeriodicFn::eval`] for points in `[0, 1)` taken in increasing order: each call
    /// walks on from the segment of the last one instead of searching the knots, so a
    /// pass over many sorted points costs one walk over the knots.
    pub fn cursor(&self) -> Cursor<'_> {
        Cursor { f: self, j: 0 }
    }

    /// Limit from the left at `τ` (taken modulo 1; at `τ = 0` the value as `τ → 1⁻`).
    pub fn eval_left(&self, tau: f64) -> f64 {
        let mut t = wrap(tau);
        if t == 0.0 {
            t = 1.0;
        }
        let idx = self.knots.partition_point(|k| *k < t);
        let j = idx.saturating_sub(1).min(self.segs.len() - 1);
        self.segs[j].eval(t - self.knots[j])
    }

    /// Mean of the two one-sided limits (`sgn(0) = 0` at a sign switch); docs/model.md §6.
    pub fn eval_mid(&self, tau: f64) -> f64 {
        0.5 * (self.eval(tau) + self.eval_left(tau))
    }

    /// The same function on a finer set of knots (the union with `extra`, sorted), in
    /// one pass over both lists.
    pub fn refined(&self, extra: &[f64]) -> Self {
        let knots = merge_knots(&self.knots, extra);
        let segs = self
            .pieces_on(&knots)
            .map(alloc::borrow::Cow::into_owned)
            .collect();
        PeriodicFn {
            index: KnotIndex::of(&knots),
            knots,
            segs,
        }
    }

    /// The pieces of `self` on the intervals of `knots` (a refinement of `self.knots`):
    /// a piece that starts at one of `self`'s knots is borrowed, one that starts inside a
    /// segment is that segment shifted.
    fn pieces_on<'a>(
        &'a self,
        knots: &'a [f64],
    ) -> impl Iterator<Item = alloc::borrow::Cow<'a, Segment>> + 'a {
        let mut j = 0;
        let last = self.segs.len() - 1;
        knots.windows(2).map(move |w| {
            let mid = 0.5 * (w[0] + w[1]);
            // the segment containing `mid` (the midpoints increase, so j only moves on)
            while j < last && self.knots[j + 1] <= mid {
                j += 1;
            }
            if w[0] == self.knots[j] {
                alloc::borrow::Cow::Borrowed(&self.segs[j])
            } else {
                alloc::borrow::Cow::Owned(self.segs[j].shifted(w[0] - self.knots[j]))
            }
        })
    }

    fn zip_with(
        &self,
        other: &Self,
        f: impl Fn(&Segment, &Segment) -> Result<Segment>,
    ) -> Result<Self> {
        // the knots of `self.refined(&other.knots)` and of `other` refined to those
        let knots = merge_knots(&self.knots, &other.knots);
        let knots_b = merge_knots(&other.knots, &knots);
        let segs = self
            .pieces_on(&knots)
            .zip(other.pieces_on(&knots_b))
            .map(|(x, y)| f(&x, &y))
            .collect::<Result<Vec<_>>>()?;
        Ok(PeriodicFn {
            index: KnotIndex::of(&knots),
            knots,
            segs,
        })
    }

    /// `self + other`.
    pub fn add(&self, other: &Self) -> Self {
        // Addition of pieces cannot fail.
        match self.zip_with(other, |x, y| Ok(x.add(y))) {
            Ok(f) => f,
            Err(_) => unreachable!("segment addition is infallible"),
        }
    }

    /// `self · other`. Fails only for a product of two different square roots.
    pub fn mul(&self, other: &Self) -> Result<Self> {
        self.zip_with(other, |x, y| x.mul(y))
    }

    /// `c · self`.
    pub fn scaled(&self, c: f64) -> Self {
        let segs = self
            .segs
            .iter()
            .map(|s| Segment {
                poly: poly::scale(&s.poly, c),
                roots: s
                    .roots
                    .iter()
                    .map(|r| RootTerm {
                        lin: r.lin,
                        poly: poly::scale(&r.poly, c),
                    })
                    .collect(),
            })
            .collect();
        PeriodicFn {
            knots: self.knots.clone(),
            segs,
            index: self.index.clone(),
        }
    }

    /// `c · sqrt(self)` for a non-negative piecewise-linear `self` (the damping law
    /// `c_i = 2ζ sqrt(m_e k_i)` of Eq. 6a).
    pub fn sqrt_scaled(&self, c: f64) -> Result<Self> {
        let mut segs = Vec::with_capacity(self.segs.len());
        for (j, s) in self.segs.iter().enumerate() {
            if !s.roots.is_empty() || s.poly.len() > 2 {
                return Err(Error::invalid(
                    "periodic function",
                    "sqrt is defined here for piecewise-linear functions only",
                ));
            }
            let l0 = s.poly.first().copied().unwrap_or(0.0);
            let l1 = s.poly.get(1).copied().unwrap_or(0.0);
            let h = self.knots[j + 1] - self.knots[j];
            if l0 < 0.0 || l0 + l1 * h < -1e-12 * l0.abs().max(1.0) {
                return Err(Error::invalid(
                    "periodic function",
                    "sqrt of a negative value".to_string(),
                ));
            }
            segs.push(if l1 == 0.0 {
                Segment {
                    poly: alloc::vec![c * libm::sqrt(l0)],
                    roots: Vec::new(),
                }
            } else {
                Segment {
                    poly: Vec::new(),
                    roots: alloc::vec![RootTerm {
                        lin: [l0, l1],
                        poly: alloc::vec![c],
                    }],
                }
            });
        }
        Ok(PeriodicFn {
            knots: self.knots.clone(),
            segs,
            index: self.index.clone(),
        })
    }

    /// `d/dτ` of a function without square-root terms (jumps contribute nothing: the
    /// caller must refuse jumps where impulses would matter).
    pub fn derivative(&self) -> Result<Self> {
        if !self.is_polynomial() {
            return Err(Error::invalid(
                "periodic function",
                "derivative of a square-root term is not supported",
            ));
        }
        let segs = self
            .segs
            .iter()
            .map(|s| Segment {
                poly: poly::derivative(&s.poly),
                roots: Vec::new(),
            })
            .collect();
        Ok(PeriodicFn {
            knots: self.knots.clone(),
            segs,
            index: self.index.clone(),
        })
    }

    /// Mean value `∫₀¹ f dτ` (exact for polynomials, quadrature for square roots).
    pub fn mean(&self) -> f64 {
        self.fourier(0).mean
    }

    /// Fourier series up to harmonic `h` (docs/model.md §4, Eq. 5): exact closed-form integrals
    /// on polynomial pieces, Gauss–Legendre quadrature (after `u = sqrt(l)`) on
    /// square-root pieces.
    pub fn fourier(&self, h: usize) -> Series {
        // ∫ v e^{-iωτ} = (A_n − iB_n)/2 for n ≥ 1, = A_0 for n = 0: exactly x_n.
        Series::from_complex(&fourier::transform(&self.knots, &self.segs, h))
    }

    /// Whether a square-root term of the piece covering `(t0, t1)` has a radicand that
    /// vanishes at `t0` (left) or `t1` (right): there the function behaves like
    /// `sqrt(distance)` and an integrator must grade its steps.
    pub fn sqrt_zero_ends(&self, t0: f64, t1: f64) -> (bool, bool) {
        let j = self.locate(0.5 * (t0 + t1));
        let start = self.knots[j];
        let (mut left, mut right) = (false, false);
        for r in &self.segs[j].roots {
            let at = |t: f64| r.lin[0] + r.lin[1] * (t - start);
            let scale = r.lin[0]
                .abs()
                .max((r.lin[0] + r.lin[1] * (self.knots[j + 1] - start)).abs());
            left |= at(t0).abs() <= 1e-12 * scale;
            right |= at(t1).abs() <= 1e-12 * scale;
        }
        (left, right)
    }

    /// Maximum of `|f|` sampled at the knots (both sides) and segment midpoints.
    pub fn max_abs_sampled(&self) -> f64 {
        let mut m: f64 = 0.0;
        for (j, s) in self.segs.iter().enumerate() {
            let h = self.knots[j + 1] - self.knots[j];
            for x in [0.0, 0.5 * h, h] {
                m = m.max(s.eval(x).abs());
            }
        }
        m
    }
}

/// `τ mod 1` in `[0, 1)`.
pub fn wrap(tau: f64) -> f64 {
    let t = tau - libm::floor(tau);
    if t >= 1.0 { 0.0 } else { t }
}

/// Union of two sorted knot lists in `[0, 1]`, merging knots closer than
/// [`KNOT_TOLERANCE`], in one pass (linear time). Values outside `[0, 1]` are dropped;
/// `0` and `1` are always knots.
pub fn merge_knots(a: &[f64], b: &[f64]) -> Vec<f64> {
    let inside = |t: &&f64| (0.0..=1.0).contains(*t);
    let mut xs = a.iter().filter(inside).peekable();
    let mut ys = b.iter().filter(inside).peekable();
    let mut out: Vec<f64> = Vec::with_capacity(a.len() + b.len() + 2);
    out.push(0.0);
    let push = |t: f64, out: &mut Vec<f64>| match out.last() {
        Some(l) if t - l <= KNOT_TOLERANCE => {}
        _ => out.push(t),
    };
    loop {
        let next = match (xs.peek(), ys.peek()) {
            (Some(x), Some(y)) => {
                if x <= y {
                    xs.next()
                } else {
                    ys.next()
                }
            }
            (Some(_), None) => xs.next(),
            (None, Some(_)) => ys.next(),
            (None, None) => break,
        };
        if let Some(&t) = next {
            push(t, &mut out);
        }
    }
    // keep the exact endpoint 1 (replacing a knot within the tolerance below it)
    let n = out.len();
    if n > 1 && 1.0 - out[n - 1] <= KNOT_TOLERANCE {
        out[n - 1] = 1.0;
    } else {
        out.push(1.0);
    }
    out
}

/// Validates a node table `(x_j, v_j)`: at least one node and at most
/// [`crate::limits::MAX_TABLE_NODES`], equal lengths, finite values, abscissae
/// non-decreasing, none repeated three times. Errors about the abscissae name `x_key`,
/// errors about the values `v_key`, each with the entry's index.
pub fn check_table(x_key: &str, x: &[f64], v_key: &str, v: &[f64]) -> Result<()> {
    if x.is_empty() {
        return Err(Error::invalid(x_key, "the table is empty"));
    }
    crate::limits::check_nodes(x_key, x.len())?;
    if x.len() != v.len() {
        return Err(Error::invalid(
            v_key,
            alloc::format!(
                "has {} values but {x_key} has {}: give one value per node",
                v.len(),
                x.len()
            ),
        ));
    }
    if let Some(j) = x.iter().position(|t| !t.is_finite()) {
        return Err(Error::invalid(
            x_key,
            alloc::format!(
                "entry {j} is {:?}: every node must be a finite number",
                x[j]
            ),
        ));
    }
    if let Some(j) = v.iter().position(|t| !t.is_finite()) {
        return Err(Error::invalid(
            v_key,
            alloc::format!(
                "entry {j} is {:?}: every value must be a finite number",
                v[j]
            ),
        ));
    }
    for (j, w) in x.windows(2).enumerate() {
        if w[1] < w[0] {
            return Err(Error::invalid(
                x_key,
                alloc::format!(
                    "abscissae must be non-decreasing: entry {} ({}) is below entry {} ({})",
                    j + 1,
                    w[1],
                    j,
                    w[0]
                ),
            ));
        }
    }
    for (j, w) in x.windows(3).enumerate() {
        if w[0] == w[1] && w[1] == w[2] {
            return Err(Error::invalid(
                x_key,
                alloc::format!(
                    "the abscissa {} is given three times (entries {}..{}); twice marks a jump, three times is not allowed",
                    w[0],
                    j,
                    j + 2
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
