//! Fourier coefficients of one segment of a periodic function: closed form for
//! polynomials, Gauss–Legendre quadrature for `poly · sqrt(linear)` (docs/model.md §4).

use alloc::vec::Vec;
use num_complex::Complex64;

use super::Segment;
use super::exponentials::add_exponentials;
use crate::quadrature::gauss_legendre;

/// Phase change `ω Δx` allowed in one quadrature panel. A 16-point Gauss–Legendre rule
/// integrates `e^{-iωx}` over a panel with `|ωΔx| ≤ 8` to round-off (measured: 9e-17
/// relative at 8, 3e-16 at 14), so 8 keeps a margin for the smooth amplitude factors.
pub(super) const PANEL_PHASE: f64 = 8.0;
/// Nodes of the 16-point Gauss–Legendre rule on `[0, 1]`, as
/// [`crate::quadrature::gauss_legendre`]`(16)` computes them (a test checks they agree);
/// kept as constants because the rule is needed for every panel of every restricted
/// Fourier integral of the contact correction.
const GL16_X: [f64; 16] = [
    0.005299532504175031,
    0.0277124884633837,
    0.06718439880608412,
    0.1222977958224985,
    0.19106187779867811,
    0.2709916111713863,
    0.35919822461037054,
    0.4524937450811813,
    0.5475062549188188,
    0.6408017753896295,
    0.7290083888286136,
    0.8089381222013219,
    0.8777022041775016,
    0.9328156011939159,
    0.9722875115366163,
    0.994700467495825,
];
/// Weights of the same rule.
const GL16_W: [f64; 16] = [
    0.013576229705877029,
    0.031126761969323888,
    0.04757925584124645,
    0.06231448562776697,
    0.07479799440828841,
    0.08457825969750128,
    0.0913017075224618,
    0.09472530522753424,
    0.09472530522753424,
    0.0913017075224618,
    0.08457825969750128,
    0.07479799440828841,
    0.06231448562776697,
    0.04757925584124645,
    0.031126761969323888,
    0.013576229705877029,
];

/// Most terms of [`monomial_moments`]' series: `2⁶⁰/60!` is far below any sum's round-off.
const SERIES_TERMS: usize = 60;

/// `1/j` for the series' denominators, a table for the usual ones: a division per term
/// was most of the series' time.
fn reciprocal(j: usize) -> f64 {
    const TABLE: [f64; 128] = {
        let mut r = [0.0; 128];
        let mut j = 1;
        while j < 128 {
            r[j] = 1.0 / j as f64;
            j += 1;
        }
        r
    };
    match TABLE.get(j) {
        Some(r) => *r,
        None => 1.0 / j as f64,
    }
}

/// `∫₀ʰ x^k e^{−iωx} dx` for `k = 0..=deg`.
///
/// Taylor series of the exponential for `|ωh| < 2` (where integration by parts would
/// cancel catastrophically), otherwise the forward recurrence
/// `M_k = −h^k e^{−iωh}/(iω) + (k/(iω)) M_{k−1}`, which is stable for `k < |ωh|`-ish and
/// the low degrees used here. `phasor` gives `e^{−iωh}` (called only where the
/// recurrence needs it), so that a caller running over the harmonics can take it from a
/// recurrence instead of a sine and cosine per harmonic.
pub(crate) fn monomial_moments(
    omega: f64,
    h: f64,
    deg: usize,
    phasor: impl FnOnce() -> Complex64,
    out: &mut Vec<Complex64>,
) {
    out.clear();
    let wh = omega * h;
    if wh.abs() < 2.0 {
        // M_k = h^{k+1} Σ_m (−iωh)^m / (m! (m+k+1)). Every degree shares the terms
        // t_m = (ωh)^m/m!, and (−i)^m is 1, −i, −1, i for m ≡ 0..3 (mod 4), so the
        // terms are taken in pairs (m even to the real part, m + 1 to the imaginary) in
        // real arithmetic: measured 2–3× faster than complex terms with a division each
        out.resize(deg + 1, Complex64::new(0.0, 0.0));
        let mut t = 1.0; // ±t_m, m even: the sign of (−i)^m
        let mut m = 0;
        while m < SERIES_TERMS {
            let t1 = t * wh * reciprocal(m + 1);
            let mut converged = true;
            for (k, o) in out.iter_mut().enumerate() {
                let odd = t1 * reciprocal(m + k + 2);
                o.re += t * reciprocal(m + k + 1);
                o.im -= odd;
                // the terms fall from here on (m + 1 ≥ |ωh| once they are this small)
                converged &= odd.abs() <= 1e-18 * (o.re.abs() + o.im.abs());
            }
            if converged {
                break;
            }
            t = -t1 * wh * reciprocal(m + 2);
            m += 2;
        }
        let mut hk1 = 1.0;
        for o in out.iter_mut() {
            hk1 *= h;
            *o *= hk1;
        }
    } else {
        let e = phasor();
        let inv_iw = Complex64::new(0.0, -1.0 / omega); // 1/(iω)
        let mut m = (Complex64::new(1.0, 0.0) - e) * inv_iw;
        out.push(m);
        let mut hk = 1.0;
        for k in 1..=deg {
            hk *= h;
            m = -e * hk * inv_iw + inv_iw * (k as f64) * m;
            out.push(m);
        }
    }
}

/// `∫₀¹ f(τ) e^{−iω_n τ} dτ`, `ω_n = 2πn`, for `n = 0..=h`, of the piecewise function
/// with `knots` and `segs`, in time `O((segments + knots) · h)` with a small constant.
///
/// Polynomial parts (docs/model.md §4): for `n ≥ 1`, integrating by parts on every
/// segment and collecting the end terms at each knot gives the exact sum over knots
/// `Σ_j e^{−iω τ_j} Σ_k [f^{(k)}]_j / (iω)^{k+1}`, where `[f^{(k)}]_j` is the jump of the
/// `k`-th derivative at `τ_j` (right limit minus left, periodically). It costs one complex
/// exponential recurrence and a Horner sum per knot and harmonic, against the per-segment
/// moment recurrences of [`monomial_moments`]. A segment whose derivatives are steep
/// compared with the function (a near-jump over a tiny interval) would make the jump sum
/// cancel catastrophically: such segments are left out of it and integrated on their own
/// with [`monomial_moments`] (exact and stable for any `ωh`). The mean is integrated in
/// closed form. Square-root terms are integrated per segment ([`accumulate_root`]).
pub(crate) fn transform(knots: &[f64], segs: &[Segment], h: usize) -> Vec<Complex64> {
    let mut acc = alloc::vec![Complex64::new(0.0, 0.0); h + 1];
    let lens: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
    // sup |p| bound of every polynomial part, and the largest: the scale of `f`
    let sup: Vec<f64> = segs
        .iter()
        .zip(&lens)
        .map(|(s, &l)| bound(&s.poly, l, 0))
        .collect();
    let scale = sup.iter().copied().fold(0.0, f64::max);
    let steep: Vec<bool> = segs
        .iter()
        .zip(&lens)
        .map(|(s, &l)| is_steep(&s.poly, l, scale))
        .collect();
    let mut moments = Vec::new();
    for (j, s) in segs.iter().enumerate() {
        if steep[j] {
            accumulate_poly(
                &s.poly,
                knots[j],
                lens[j],
                core::f64::consts::TAU,
                &mut acc,
                &mut moments,
            );
        } else {
            // closed-form mean
            let mut hk = lens[j];
            for (k, c) in s.poly.iter().enumerate() {
                acc[0] += c * hk / (k + 1) as f64;
                hk *= lens[j];
            }
        }
    }
    jumps(knots, segs, &lens, &steep, &mut acc);
    let mut rules = Rules::default();
    let mut points = Points::default();
    let omega1 = core::f64::consts::TAU;
    for (j, s) in segs.iter().enumerate() {
        for root in &s.roots {
            accumulate_root(
                root,
                knots[j],
                lens[j],
                omega1,
                &mut acc,
                &mut rules,
                &mut points,
            );
        }
        points.flush_if_full(omega1, &mut acc);
    }
    points.flush(omega1, &mut acc);
    acc
}

/// Above this ratio of `max_k sup|p^{(k)}|/(2π)^k` to the function's scale a segment is
/// integrated on its own: the jump sum would lose `log10(ratio)` digits to cancellation.
const STEEP: f64 = 1e3;

/// `Σ_{m ≥ k} |a_m| m!/(m−k)! len^{m−k}`: a bound of `|p^{(k)}|` on `[0, len]`.
fn bound(p: &[f64], len: f64, k: usize) -> f64 {
    let mut s = 0.0;
    let mut len_power = 1.0; // len^{m−k}
    for (m, a) in p.iter().enumerate().skip(k) {
        let mut f = 1.0;
        for i in (m - k + 1)..=m {
            f *= i as f64;
        }
        s += a.abs() * f * len_power;
        len_power *= len;
    }
    s
}

fn is_steep(p: &[f64], len: f64, scale: f64) -> bool {
    let mut w = 1.0;
    (1..p.len()).any(|k| {
        w *= core::f64::consts::TAU;
        bound(p, len, k) / w > STEEP * scale
    })
}

/// `p^{(k)}(x)` for `k = 0..=deg`, into `out`.
fn derivatives(p: &[f64], x: f64, out: &mut [f64]) {
    for (k, o) in out.iter_mut().enumerate() {
        let mut v = 0.0;
        for m in (k..p.len()).rev() {
            let mut f = 1.0;
            for i in (m - k + 1)..=m {
                f *= i as f64;
            }
            v = v * x + p[m] * f;
        }
        *o = v;
    }
}

/// The knot sum of [`transform`] for `n ≥ 1` (steep segments count as zero).
fn jumps(knots: &[f64], segs: &[Segment], lens: &[f64], steep: &[bool], acc: &mut [Complex64]) {
    let h = acc.len().saturating_sub(1);
    let m = segs.len();
    if h == 0 || m == 0 {
        return;
    }
    let deg = segs
        .iter()
        .map(|s| s.poly.len())
        .max()
        .unwrap_or(0)
        .saturating_sub(1);
    let d = deg + 1;
    let mut right = alloc::vec![0.0; d];
    let mut left = alloc::vec![0.0; d];
    let empty: &[f64] = &[];
    let poly = |j: usize| if steep[j] { empty } else { &segs[j].poly[..] };
    // the knots with a jump in some derivative, and the jumps [f^{(k)}]_j
    let mut taus = Vec::new();
    let mut weights = Vec::new();
    for (j, &tau) in knots.iter().enumerate().take(m) {
        let prev = if j == 0 { m - 1 } else { j - 1 };
        derivatives(poly(j), 0.0, &mut right);
        derivatives(poly(prev), lens[prev], &mut left);
        if right.iter().zip(&left).all(|(r, l)| r == l) {
            continue;
        }
        taus.push(tau);
        weights.extend(right.iter().zip(&left).map(|(r, l)| r - l));
    }
    // S_k[n] = Σ_j [f^{(k)}]_j e^{−iω_n τ_j}
    let mut sums = alloc::vec![Complex64::new(0.0, 0.0); d * (h + 1)];
    add_exponentials(&mut sums, d, core::f64::consts::TAU, &taus, &weights);
    for (n, a) in acc.iter_mut().enumerate().skip(1) {
        // Σ_k S_k z^{k+1}, z = 1/(iω_n) = −i/ω_n, by Horner
        let z = Complex64::new(0.0, -1.0 / (core::f64::consts::TAU * n as f64));
        let row = &sums[n * d..(n + 1) * d];
        let mut t = Complex64::new(0.0, 0.0);
        for sk in row.iter().rev() {
            t = (t + sk) * z;
        }
        *a += t;
    }
}

/// Adds `∫_seg p(τ − start) e^{−iω_n τ} dτ`, `ω_n = n ω_1`, for `n = 0..=h` to
/// `acc[n]`, segment `[start, start + len)`, by the moments of [`monomial_moments`].
fn accumulate_poly(
    p: &[f64],
    start: f64,
    len: f64,
    omega1: f64,
    acc: &mut [Complex64],
    moments: &mut Vec<Complex64>,
) {
    // trailing zero coefficients (products of pieces keep them) cost moments for nothing
    let used = p.iter().rposition(|c| *c != 0.0).map_or(0, |i| i + 1);
    let p = &p[..used];
    if p.is_empty() {
        return;
    }
    let deg = p.len() - 1;
    // e^{−iω_n len} and e^{−iω_n start} by recurrence in n, each restarted from its exact
    // value every PHASOR_RESYNC harmonics (round-off below PHASOR_RESYNC · ε)
    let (step_len, step_start) = (
        Complex64::from_polar(1.0, -omega1 * len),
        Complex64::from_polar(1.0, -omega1 * start),
    );
    let (mut e_len, mut e_start) = (Complex64::new(1.0, 0.0), Complex64::new(1.0, 0.0));
    for (n, a) in acc.iter_mut().enumerate() {
        let w = omega1 * n as f64;
        if n % PHASOR_RESYNC == 0 {
            e_len = Complex64::from_polar(1.0, -w * len);
            e_start = Complex64::from_polar(1.0, -w * start);
        }
        monomial_moments(w, len, deg, || e_len, moments);
        let mut s = Complex64::new(0.0, 0.0);
        for (c, m) in p.iter().zip(moments.iter()) {
            s += m * *c;
        }
        *a += s * e_start;
        e_len *= step_len;
        e_start *= step_start;
    }
}

/// Harmonics between exact restarts of [`accumulate_poly`]'s phasor recurrences.
const PHASOR_RESYNC: usize = 16;

/// Adds `∫_seg v(τ) e^{−iω_n τ} dτ`, `ω_n = n ω_1`, for `n = 0..=h` to `acc[n]`, for
/// segment `[start, start + len)`, segment by segment (`ω_1 = 2π` for the mesh harmonics;
/// `2π/ν` for the harmonics of a period of `ν` mesh cycles). The contact correction
/// integrates over parts of segments with it; the tests compare [`transform`] with it.
pub(crate) fn accumulate(seg: &Segment, start: f64, len: f64, omega1: f64, acc: &mut [Complex64]) {
    let mut moments = Vec::new();
    accumulate_poly(&seg.poly, start, len, omega1, acc, &mut moments);
    let mut rules = Rules::default();
    let mut points = Points::default();
    for root in &seg.roots {
        accumulate_root(root, start, len, omega1, acc, &mut rules, &mut points);
    }
    points.flush(omega1, acc);
}

/// Most points of the direct Gauss–Legendre rule on a short square-root segment.
const DIRECT_MAX_POINTS: usize = 16;
/// Target relative error of one segment's quadrature.
const DIRECT_TOLERANCE: f64 = 1e-17;

/// Gauss–Legendre rules on `[0, 1]` by point count, computed once per transform, and
/// the point-count dependent logarithms of [`direct_points`]'s bounds (computed at the
/// first square-root segment: a transform without one, or a short one, never pays them).
#[derive(Default)]
struct Rules {
    rules: Vec<Option<(Vec<f64>, Vec<f64>)>>,
    bounds: Option<Bounds>,
}

/// The logarithms of [`direct_points`]'s error bounds.
struct Bounds {
    /// `ln((P!)⁴ / ((2P+1) ((2P)!)³))` for `P = 0..=DIRECT_MAX_POINTS`.
    ln_osc: [f64; DIRECT_MAX_POINTS + 1],
    /// `ln DIRECT_TOLERANCE`.
    ln_tol: f64,
}

/// The rules of up to [`DIRECT_MAX_POINTS`] points, computed once per process: every
/// transform of every model needs the same few, and computing them took a quarter of
/// building a sweep's per-call inputs at `N = 5` (about 45 µs a call, measured).
#[cfg(feature = "std")]
fn shared_rule(p: usize) -> Option<&'static (Vec<f64>, Vec<f64>)> {
    static RULES: [std::sync::OnceLock<(Vec<f64>, Vec<f64>)>; DIRECT_MAX_POINTS + 1] =
        [const { std::sync::OnceLock::new() }; DIRECT_MAX_POINTS + 1];
    RULES.get(p).map(|r| r.get_or_init(|| gauss_legendre(p)))
}

impl Rules {
    fn get(&mut self, p: usize) -> &(Vec<f64>, Vec<f64>) {
        #[cfg(feature = "std")]
        if let Some(r) = shared_rule(p) {
            return r;
        }
        if self.rules.len() <= p {
            self.rules.resize(p + 1, None);
        }
        self.rules[p].get_or_insert_with(|| gauss_legendre(p))
    }

    fn bounds(&mut self) -> &Bounds {
        self.bounds.get_or_insert_with(|| {
            let mut ln_osc = [0.0; DIRECT_MAX_POINTS + 1];
            let mut lgp = 0.0; // ln P!
            let mut lg2p = 0.0; // ln (2P)!
            for (p, c) in ln_osc.iter_mut().enumerate().skip(1) {
                lgp += libm::log(p as f64);
                lg2p += libm::log((2 * p - 1) as f64) + libm::log((2 * p) as f64);
                *c = 4.0 * lgp - libm::log((2 * p + 1) as f64) - 3.0 * lg2p;
            }
            Bounds {
                ln_osc,
                ln_tol: libm::log(DIRECT_TOLERANCE),
            }
        })
    }
}

/// Points of a direct Gauss–Legendre rule in `x` that integrate `q(x) sqrt(l0 + l1 x)
/// e^{−iωx}` on `[0, len]` to [`DIRECT_TOLERANCE`] for every `ω ≤ wmax`, or `None` when
/// more than [`DIRECT_MAX_POINTS`] would be needed (a radicand vanishing near the segment,
/// or many oscillations on it). Standard bounds of the `P`-point rule: for a function
/// analytic inside the Bernstein ellipse `ρ` (the radicand's zero at distance `d` beyond
/// an end gives `ρ = t + sqrt(t² − 1)`, `t = 1 + 2d/len`) the error decays as `ρ^{−2P}`;
/// for `e^{−iωx}` it is at most `(ω len)^{2P} (P!)⁴ / ((2P+1) ((2P)!)³)` relative to
/// `len`. The polynomial `q` (degree ≤ 2) costs one more point.
fn direct_points(
    lin: [f64; 2],
    deg_q: usize,
    len: f64,
    wmax: f64,
    rules: &mut Rules,
) -> Option<usize> {
    let [l0, l1] = lin;
    let end = l0 + l1 * len;
    if !(l0 > 0.0 && end > 0.0) {
        return None;
    }
    let zero = -l0 / l1; // outside [0, len] since both ends are positive
    let d = if zero < 0.0 { -zero } else { zero - len };
    let t = 1.0 + 2.0 * d / len;
    let rho = t + libm::sqrt(t * t - 1.0);
    let ln_rho = libm::log(rho);
    let phase = wmax * len;
    let ln_phase = if phase > 0.0 { libm::log(phase) } else { 0.0 };
    let Bounds { ln_osc, ln_tol } = rules.bounds();
    let ln_tol = *ln_tol;
    for (p, osc_p) in ln_osc.iter().enumerate().skip(2 + deg_q) {
        let sqrt_ok = -2.0 * p as f64 * ln_rho <= ln_tol;
        let osc = if phase > 0.0 {
            2.0 * p as f64 * ln_phase + osc_p
        } else {
            f64::NEG_INFINITY
        };
        if sqrt_ok && osc <= ln_tol {
            return Some(p);
        }
    }
    None
}

/// Quadrature points `τ` and weights waiting to be summed for every harmonic at once by
/// [`add_exponentials`] (many points per call keep its four chains busy).
#[derive(Default)]
struct Points {
    taus: Vec<f64>,
    weights: Vec<f64>,
}

/// Points gathered before they are summed: bounds the buffer, long enough for the
/// per-call overhead not to count.
const POINTS_PER_FLUSH: usize = 4096;

impl Points {
    fn push(&mut self, tau: f64, weight: f64) {
        self.taus.push(tau);
        self.weights.push(weight);
    }

    fn flush(&mut self, omega1: f64, acc: &mut [Complex64]) {
        add_exponentials(acc, 1, omega1, &self.taus, &self.weights);
        self.taus.clear();
        self.weights.clear();
    }

    fn flush_if_full(&mut self, omega1: f64, acc: &mut [Complex64]) {
        if self.taus.len() >= POINTS_PER_FLUSH {
            self.flush(omega1, acc);
        }
    }
}

/// Quadrature for `q(x) sqrt(l0 + l1 x)` on `[0, len)`.
///
/// A short segment whose radicand stays away from zero (every segment of a finely
/// sampled table) takes a direct Gauss–Legendre rule of [`direct_points`] points. Others
/// take the substitution `u = sqrt(l0 + l1 x)` (in the cancellation-free form of
/// [`RootMap`]), which makes the integrand `q(x(u)) u (dx/du) e^{−iω x(u)}` smooth even
/// where the radicand vanishes at an end (a stiffness falling linearly to zero), where
/// plain quadrature in `x` would converge only algebraically, on panels of bounded phase.
/// The points go to `points`; the polynomial case of a constant radicand goes to `acc`
/// directly.
fn accumulate_root(
    root: &super::RootTerm,
    start: f64,
    len: f64,
    omega1: f64,
    acc: &mut [Complex64],
    rules: &mut Rules,
    points: &mut Points,
) {
    let [l0, l1] = root.lin;
    let hmax = acc.len().saturating_sub(1) as f64;
    let wmax = omega1 * hmax.max(1.0);
    if radicand_is_constant(root.lin, len) {
        let c = libm::sqrt(l0.max(0.0));
        let mut moments = Vec::new();
        accumulate_poly(
            &super::poly::scale(&root.poly, c),
            start,
            len,
            omega1,
            acc,
            &mut moments,
        );
        return;
    }
    let deg_q = root.poly.len().saturating_sub(1);
    if let Some(p) = direct_points(root.lin, deg_q, len, wmax, rules) {
        let (gx, gw) = rules.get(p);
        for (x01, w01) in gx.iter().zip(gw) {
            let x = len * x01;
            let v = super::poly::eval(&root.poly, x) * libm::sqrt(l0 + l1 * x);
            points.push(start + x, w01 * len * v);
        }
        return;
    }
    let map = RootMap::new(root.lin, len);
    let panels = map.panels(wmax);
    for p in 0..panels {
        let t0 = p as f64 / panels as f64;
        let t1 = (p + 1) as f64 / panels as f64;
        let (taus, weights) = panel_nodes(root, &map, start, t0, t1);
        for (t, w) in taus.iter().zip(&weights) {
            points.push(*t, *w);
        }
    }
}

/// Whether the radicand `l0 + l1 x` of a square-root term is constant on `[0, len]` to
/// round-off (its change below 1e-14 of `l0`): the term is then `sqrt(l0)` times its
/// polynomial.
pub(super) fn radicand_is_constant(lin: [f64; 2], len: f64) -> bool {
    let [l0, l1] = lin;
    l1 == 0.0 || (l1 * len).abs() <= 1e-14 * l0.abs()
}

/// The substitution `u = sqrt(l0 + l1 x)` of a square-root term on `[0, len]`, written
/// without cancellation. With `u_a`, `u_b` the end values, `S = u_a + u_b` and the
/// parameter `t ∈ [0, 1]`:
///
/// ```text
/// u = u_a + t D,   D = u_b − u_a = l1 len / S,
/// x = t len (u + u_a) / S,   dx/dt = 2 u len / S.
/// ```
///
/// The plain form `x = (u² − l0)/l1` loses every digit where the radicand hardly changes
/// over the segment (a stiffness plateau whose ends differ in the 14th digit, as a
/// sampled profile gives): `u² − l0` cancels and `1/l1` is huge. Measured before this
/// form: damping harmonics off by 0.1–0.3 % of their mean for a relative change of
/// 2e-14, and the harmonic matrix by 1.9e-9 at 1e-8 (docs/model.md §4, "Damping").
#[derive(Clone, Copy, Debug)]
pub(super) struct RootMap {
    ua: f64,
    d: f64,
    /// `len / S` (zero where the radicand vanishes at both ends: the term is zero).
    len_over_s: f64,
    /// `max(u_a, u_b)`.
    umax: f64,
}

impl RootMap {
    pub(super) fn new(lin: [f64; 2], len: f64) -> Self {
        let [l0, l1] = lin;
        let ua = libm::sqrt(l0.max(0.0));
        let ub = libm::sqrt((l0 + l1 * len).max(0.0));
        let s = ua + ub;
        let (d, len_over_s) = if s > 0.0 {
            (l1 * len / s, len / s)
        } else {
            (0.0, 0.0)
        };
        RootMap {
            ua,
            d,
            len_over_s,
            umax: ua.max(ub),
        }
    }

    fn u(&self, t: f64) -> f64 {
        self.ua + t * self.d
    }

    fn x(&self, t: f64) -> f64 {
        t * self.len_over_s * (self.u(t) + self.ua)
    }

    fn dxdt(&self, t: f64) -> f64 {
        2.0 * self.u(t) * self.len_over_s
    }

    /// The parameter `t` of `x`, where the radicand is `r = l0 + l1 x`:
    /// `t = x S / ((sqrt(r) + u_a) len)`.
    pub(super) fn t_of(&self, x: f64, lin: [f64; 2]) -> f64 {
        let u = libm::sqrt((lin[0] + lin[1] * x).max(0.0));
        let den = (u + self.ua) * self.len_over_s;
        if den > 0.0 { x / den } else { 0.0 }
    }

    /// Panels uniform in `t` whose phase `ω max|dx/dt| Δt` is at most [`PANEL_PHASE`] up
    /// to `ω = wmax`, at least two.
    pub(super) fn panels(&self, wmax: f64) -> usize {
        let dxdt_max = 2.0 * self.umax * self.len_over_s;
        (libm::ceil(wmax * dxdt_max / PANEL_PHASE) as usize).max(2)
    }
}

/// The points `τ = start + x(t)` and weights of one 16-point Gauss–Legendre panel in `t`
/// over `[t0, t1]` for `∫ q(x(t)) u(t) (dx/dt) e^{−iω (start + x(t))} dt` ([`RootMap`]).
fn panel_nodes(
    root: &super::RootTerm,
    map: &RootMap,
    start: f64,
    t0: f64,
    t1: f64,
) -> ([f64; 16], [f64; 16]) {
    let dt = t1 - t0;
    let mut taus = [0.0; 16];
    let mut weights = [0.0; 16];
    for (j, (x01, w01)) in GL16_X.iter().zip(&GL16_W).enumerate() {
        let t = t0 + dt * x01;
        let x = map.x(t);
        weights[j] = w01 * dt * super::poly::eval(&root.poly, x) * map.u(t) * map.dxdt(t);
        taus[j] = start + x;
    }
    (taus, weights)
}

/// Adds the piece `x(t0)..x(t1)` of `∫ q(x) sqrt(l0 + l1 x) e^{−iω_n (start + x)} dx`
/// ([`RootMap`]) by one 16-point Gauss–Legendre panel in `t`, for `n = 0..acc.len()`.
pub(super) fn root_panel(
    root: &super::RootTerm,
    map: &RootMap,
    start: f64,
    omega1: f64,
    t0: f64,
    t1: f64,
    acc: &mut [Complex64],
) {
    let (taus, weights) = panel_nodes(root, map, start, t0, t1);
    add_exponentials(acc, 1, omega1, &taus, &weights);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_constants() {
        let (x, w) = crate::quadrature::gauss_legendre(16);
        for j in 0..16 {
            assert!((x[j] - GL16_X[j]).abs() <= 1e-16 && (w[j] - GL16_W[j]).abs() <= 1e-16);
        }
    }

    /// [`transform`] against the segment-by-segment moments and quadrature it replaces,
    /// on functions with jumps, kinks, products, square roots (one vanishing at an end),
    /// a near-jump over 1e-10 and a finely sampled table.
    #[test]
    fn knot_sum_matches_segment_integrals() {
        use crate::periodic::PeriodicFn;
        let coarse = PeriodicFn::from_table(
            "k",
            &[0.0, 0.3, 0.3, 0.5, 0.7, 0.7],
            &[1.5, 4.0, 8.0, 9.5, 9.5, 2.0],
        )
        .unwrap();
        let near_jump =
            PeriodicFn::from_table("k", &[0.0, 0.4, 0.4 + 1e-10, 0.9], &[1.0, 1.0, 5.0, 5.0])
                .unwrap();
        let n = 1000;
        let tau: Vec<f64> = (0..n).map(|j| j as f64 / n as f64).collect();
        let v: Vec<f64> = tau
            .iter()
            .map(|t| 2.0 + libm::sin(core::f64::consts::TAU * t) + 0.01 * libm::sin(300.0 * t))
            .collect();
        let fine = PeriodicFn::from_table("k", &tau, &v).unwrap();
        let ramp = PeriodicFn::from_table("k", &[0.0, 0.6, 0.6], &[0.0, 3.0, 0.0]).unwrap();
        let saw = PeriodicFn::sawtooth();
        let fns = [
            coarse.clone(),
            near_jump,
            fine.clone(),
            coarse.mul(&saw).unwrap().mul(&saw).unwrap(),
            coarse.sqrt_scaled(0.7).unwrap(),
            fine.sqrt_scaled(1.3).unwrap().mul(&saw).unwrap(),
            ramp.sqrt_scaled(1.0).unwrap(),
            fine.sqrt_scaled(1.0)
                .unwrap()
                .mul(&fine.sqrt_scaled(1.0).unwrap())
                .unwrap(),
        ];
        for (i, f) in fns.iter().enumerate() {
            for h in [0, 1, 7, 120] {
                let fast = transform(f.knots(), f.segments(), h);
                let mut slow = alloc::vec![Complex64::new(0.0, 0.0); h + 1];
                for (j, s) in f.segments().iter().enumerate() {
                    let k = f.knots();
                    accumulate(s, k[j], k[j + 1] - k[j], core::f64::consts::TAU, &mut slow);
                }
                let scale = slow.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for (n, (a, b)) in fast.iter().zip(&slow).enumerate() {
                    // both are exact up to round-off; 1e-12 of the largest coefficient
                    // leaves room for the sums over 1000 segments
                    assert!(
                        (a - b).norm() <= 1e-12 * scale,
                        "function {i}, h = {h}, n = {n}: {a} vs {b}"
                    );
                }
            }
        }
    }

    /// The series branch against 24-point Gauss–Legendre of `x^k e^{−iωx}` on `[0, h]`
    /// (an entire integrand with at most one radian of phase per point there: the rule is
    /// exact to round-off), for both signs of `ω`, `ωh` down to zero and up to the switch.
    #[test]
    fn series_moments_match_quadrature() {
        let (x, w) = crate::quadrature::gauss_legendre(24);
        let mut m = Vec::new();
        for (omega, h) in [
            (0.0, 0.7),
            (3e-9, 0.5),
            (1.0, 0.3),
            (6.0, 0.33),
            (-4.0, 0.45),
            (19.0, 0.1),
        ] {
            monomial_moments(omega, h, 3, || unreachable!("series branch only"), &mut m);
            for (k, mk) in m.iter().enumerate() {
                let q: Complex64 = x
                    .iter()
                    .zip(&w)
                    .map(|(&s, &ws)| {
                        let t = s * h;
                        Complex64::from_polar(ws * h * libm::pow(t, k as f64), -omega * t)
                    })
                    .sum();
                // below the switch |M_k| stays of the size h^{k+1}/(k+1) (little
                // cancellation): 1e-14 relative is a few ulps over the rule's 24 points
                assert!(
                    (mk - q).norm() <= 1e-14 * q.norm(),
                    "ω {omega}, h {h}, k {k}: {mk} vs {q}"
                );
            }
        }
    }

    #[test]
    fn moments_agree_across_the_switch() {
        // Both branches at |ωh| = 2 must agree.
        let mut a = Vec::new();
        let mut b = Vec::new();
        monomial_moments(
            2.0 - 1e-12,
            1.0,
            4,
            || Complex64::from_polar(1.0, -(2.0 - 1e-12)),
            &mut a,
        );
        monomial_moments(
            2.0 + 1e-12,
            1.0,
            4,
            || Complex64::from_polar(1.0, -(2.0 + 1e-12)),
            &mut b,
        );
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() < 1e-11, "{x} vs {y}");
        }
    }
}
