//! Fourier coefficients of one segment of a periodic function: closed form for
//! polynomials, Gauss–Legendre quadrature for `poly · sqrt(linear)` (MODEL.md section 4).

use alloc::vec::Vec;
use num_complex::Complex64;

use super::Segment;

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

/// `∫₀ʰ x^k e^{−iωx} dx` for `k = 0..=deg`.
///
/// Taylor series of the exponential for `|ωh| < 2` (where integration by parts would
/// cancel catastrophically), otherwise the forward recurrence
/// `M_k = −h^k e^{−iωh}/(iω) + (k/(iω)) M_{k−1}`, which is stable for `k < |ωh|`-ish and
/// the low degrees used here.
pub(crate) fn monomial_moments(omega: f64, h: f64, deg: usize, out: &mut Vec<Complex64>) {
    out.clear();
    let wh = omega * h;
    if wh.abs() < 2.0 {
        let mut hk1 = 1.0;
        for k in 0..=deg {
            hk1 *= h;
            // Σ_m (−iω)^m h^{m+k+1} / (m! (m+k+1))
            let mut term = Complex64::new(hk1, 0.0); // (−iωh)^m/m! · h^{k+1}
            let mut sum = term / (k as f64 + 1.0);
            for m in 1..60 {
                term *= Complex64::new(0.0, -wh) / m as f64;
                let add = term / (m + k + 1) as f64;
                sum += add;
                if add.norm_sqr() <= 1e-36 * sum.norm_sqr() {
                    break;
                }
            }
            out.push(sum);
        }
    } else {
        let e = Complex64::from_polar(1.0, -wh);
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

/// Adds `∫_seg v(τ) e^{−iω_n τ} dτ`, `ω_n = n ω_1`, for `n = 0..=h` to `acc[n]`, for
/// segment `[start, start + len)` (`ω_1 = 2π` for the mesh harmonics; `2π/ν` for the
/// harmonics of a period of `ν` mesh cycles).
pub(crate) fn accumulate(seg: &Segment, start: f64, len: f64, omega1: f64, acc: &mut [Complex64]) {
    let mut moments = Vec::new();
    // trailing zero coefficients (products of pieces keep them) cost moments for nothing
    let used = seg
        .poly
        .iter()
        .rposition(|c| *c != 0.0)
        .map_or(0, |i| i + 1);
    let poly = &seg.poly[..used];
    let deg = used.saturating_sub(1);
    if !poly.is_empty() {
        for (n, a) in acc.iter_mut().enumerate() {
            let w = omega1 * n as f64;
            monomial_moments(w, len, deg, &mut moments);
            let mut s = Complex64::new(0.0, 0.0);
            for (c, m) in poly.iter().zip(&moments) {
                s += m * *c;
            }
            *a += s * Complex64::from_polar(1.0, -w * start);
        }
    }
    for root in &seg.roots {
        accumulate_root(root, start, len, omega1, acc);
    }
}

/// Quadrature for `q(x) sqrt(l0 + l1 x)` on `[0, len)`.
///
/// With `l1 ≠ 0` the substitution `u = sqrt(l0 + l1 x)` makes the integrand
/// `q(x(u)) u · (2u/l1) e^{−iω x(u)}` smooth even where the radicand vanishes at an end
/// (a stiffness falling linearly to zero), where plain quadrature in `x` would converge
/// only algebraically.
fn accumulate_root(
    root: &super::RootTerm,
    start: f64,
    len: f64,
    omega1: f64,
    acc: &mut [Complex64],
) {
    let [l0, l1] = root.lin;
    let hmax = acc.len().saturating_sub(1) as f64;
    let wmax = omega1 * hmax.max(1.0);
    if l1 == 0.0 || (l1 * len).abs() <= 1e-14 * l0.abs() {
        let c = libm::sqrt(l0.max(0.0));
        let seg = Segment {
            poly: super::poly::scale(&root.poly, c),
            roots: Vec::new(),
        };
        accumulate(&seg, start, len, omega1, acc);
        return;
    }
    let ua = libm::sqrt(l0.max(0.0));
    let ub = libm::sqrt((l0 + l1 * len).max(0.0));
    // Panels uniform in u; the phase per panel is bounded by max |dx/du| Δu ω.
    let dxdu_max = 2.0 * ua.max(ub) / l1.abs();
    let span = (ub - ua).abs();
    let panels = (libm::ceil(wmax * dxdu_max * span / PANEL_PHASE) as usize).max(2);
    let du = (ub - ua) / panels as f64;
    for p in 0..panels {
        let u0 = ua + du * p as f64;
        root_panel(root, start, omega1, u0, u0 + du, acc);
    }
}

/// Adds `∫_{u0}^{u1} q(x(u)) u (2u/l1) e^{−iω_n (start + x(u))} du` with `x = (u² − l0)/l1`
/// — the piece `x(u0)..x(u1)` of `∫ q(x) sqrt(l0 + l1 x) e^{−iω_n (start + x)} dx` — by one
/// 16-point Gauss–Legendre panel in `u`, for `n = 0..acc.len()`.
pub(super) fn root_panel(
    root: &super::RootTerm,
    start: f64,
    omega1: f64,
    u0: f64,
    u1: f64,
    acc: &mut [Complex64],
) {
    let [l0, l1] = root.lin;
    let du = u1 - u0;
    for (x01, w01) in GL16_X.iter().zip(&GL16_W) {
        let u = u0 + du * x01;
        let x = (u * u - l0) / l1;
        let weight = w01 * du * super::poly::eval(&root.poly, x) * u * 2.0 * u / l1;
        let step = Complex64::from_polar(1.0, -omega1 * (start + x));
        let mut z = Complex64::new(weight, 0.0);
        for a in acc.iter_mut() {
            *a += z;
            z *= step;
        }
    }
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

    #[test]
    fn moments_agree_across_the_switch() {
        // Both branches at |ωh| = 2 must agree.
        let mut a = Vec::new();
        let mut b = Vec::new();
        monomial_moments(2.0 - 1e-12, 1.0, 4, &mut a);
        monomial_moments(2.0 + 1e-12, 1.0, 4, &mut b);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() < 1e-11, "{x} vs {y}");
        }
    }
}
