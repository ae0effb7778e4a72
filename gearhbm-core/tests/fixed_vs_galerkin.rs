// Matrix comparisons read clearest with explicit row/column indices.
#![allow(clippy::needless_range_loop)]

//! `method = "fixed"` against two references, at every built-in order and both variants:
//!
//! 1. an independent, obviously-correct projection in this file: `K_h[r][c]` is the
//!    `r`-th Fourier coefficient of `(m_e/t_c²) φ_c″ + (C/t_c) φ_c′ + K φ_c` for the basis
//!    function `φ_c`, computed by a trapezoid DFT on enough points to be exact for the
//!    trigonometric polynomials involved;
//! 2. the run-time Galerkin assembly of `gearhbm_core::hbm` (`multiplication_matrix`,
//!    `times_derivative`, `HarmonicOperator::at`).

use std::f64::consts::{PI, TAU};

use gearhbm_core::fixed::{
    BUILT_IN_ORDERS, FixedError, GearInputs, MAX_PAIRS, SERIES_LEN, Variant, solve_gear,
};

#[path = "common/runtime_galerkin.rs"]
mod runtime_galerkin;
use runtime_galerkin::runtime_galerkin;

/// Deterministic uniform numbers in `[-1, 1)` (SplitMix64).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn series(&mut self) -> [f64; SERIES_LEN] {
        let mut s = [0.0; SERIES_LEN];
        s.iter_mut().for_each(|v| *v = self.next());
        s
    }
}

fn random_inputs(seed: u64) -> GearInputs {
    let mut r = Rng(seed);
    let mut g = GearInputs::ZERO;
    for i in 0..MAX_PAIRS {
        g.k[i] = r.series();
        g.k[i][0] += 3.0;
        g.c[i] = r.series();
        g.s[i] = r.series();
        g.fs[i] = r.series();
        g.sk[i] = r.series();
        g.fsk[i] = r.series();
        g.sc[i] = r.series();
        g.fsc[i] = r.series();
        g.a[i] = 0.3 * r.next();
    }
    g.eps = r.series();
    g.deps = r.series();
    g.qk = r.series();
    g.qc = r.series();
    g.b = 0.2 * r.next();
    g.m_e = 1.0 + 0.5 * r.next();
    g.t_c = 1.0 + 0.5 * r.next();
    g.f_e = 2.0 + r.next();
    g
}

/// Value of the series `s` truncated to `h` harmonics at `τ`.
fn eval(s: &[f64], h: usize, tau: f64) -> f64 {
    let mut v = s[0];
    for n in 1..=h {
        let w = TAU * n as f64 * tau;
        v += s[2 * n - 1] * w.cos() + s[2 * n] * w.sin();
    }
    v
}

/// Basis function `c` of `[1, cos ωτ, sin ωτ, …]` and its first two derivatives.
fn basis(c: usize, tau: f64) -> (f64, f64, f64) {
    if c == 0 {
        return (1.0, 0.0, 0.0);
    }
    let n = c.div_ceil(2) as f64;
    let w = TAU * n;
    let (s, co) = (w * tau).sin_cos();
    if c % 2 == 1 {
        (co, -w * s, -w * w * co)
    } else {
        (s, w * co, -w * w * s)
    }
}

/// Reference `K_h` and rhs by exact trapezoid projection of sampled functions.
fn reference(order: usize, variant: Variant, g: &GearInputs) -> (Vec<Vec<f64>>, Vec<f64>) {
    let dim = 2 * order + 1;
    let m = 16 * order + 16; // exact for trigonometric polynomials of degree < m
    let (hf, hp) = (order, 2 * order);
    let mut mat = vec![vec![0.0; dim]; dim];
    let mut rhs = vec![0.0; dim];
    for j in 0..m {
        let tau = j as f64 / m as f64;
        let (mut k, mut c, mut forcing) = (0.0, 0.0, g.f_e);
        for i in 0..MAX_PAIRS {
            match variant {
                Variant::Truncated => {
                    let gi = 1.0 + g.a[i] * eval(&g.s[i], hf, tau) + g.b * eval(&g.fs[i], hf, tau);
                    k += eval(&g.k[i], hf, tau) * gi;
                    c += eval(&g.c[i], hf, tau) * gi;
                }
                Variant::Exact => {
                    k += eval(&g.k[i], hp, tau)
                        + g.a[i] * eval(&g.sk[i], hp, tau)
                        + g.b * eval(&g.fsk[i], hp, tau);
                    c += eval(&g.c[i], hp, tau)
                        + g.a[i] * eval(&g.sc[i], hp, tau)
                        + g.b * eval(&g.fsc[i], hp, tau);
                }
            }
        }
        forcing += match variant {
            Variant::Truncated => k * eval(&g.eps, hf, tau) + c * eval(&g.deps, hf, tau) / g.t_c,
            Variant::Exact => eval(&g.qk, hf, tau) + eval(&g.qc, hf, tau) / g.t_c,
        };
        for r in 0..dim {
            // row r: mean (weight 1) or cos/sin coefficient (weight 2)
            let (br, _, _) = basis(r, tau);
            let wr = if r == 0 { 1.0 } else { 2.0 } / m as f64;
            rhs[r] += wr * br * forcing;
            for (col, e) in mat[r].iter_mut().enumerate() {
                let (p, dp, ddp) = basis(col, tau);
                *e += wr * br * (g.m_e / (g.t_c * g.t_c) * ddp + c / g.t_c * dp + k * p);
            }
        }
    }
    (mat, rhs)
}

/// The run-time Galerkin assembly of `gearhbm_core::hbm` for the same inputs.
fn galerkin(order: usize, variant: Variant, g: &GearInputs) -> (Vec<Vec<f64>>, Vec<f64>) {
    let op = runtime_galerkin(order, variant, g);
    let sys = op.at(g.t_c);
    let dim = 2 * order + 1;
    let mat = (0..dim)
        .map(|r| (0..dim).map(|col| sys.matrix[(r, col)]).collect())
        .collect();
    (mat, sys.rhs.iter().copied().collect())
}

fn max_abs(m: &[Vec<f64>]) -> f64 {
    m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()))
}

fn compare(
    what: &str,
    order: usize,
    variant: Variant,
    g: &GearInputs,
    reference: (Vec<Vec<f64>>, Vec<f64>),
) {
    let sol = solve_gear(order, variant, g).expect("fixed solve");
    let (mat, rhs) = reference;
    let dim = 2 * order + 1;
    assert_eq!(sol.dim, dim);
    let scale = max_abs(&mat);
    for r in 0..dim {
        for c in 0..dim {
            let d = (sol.matrix[r][c] - mat[r][c]).abs();
            assert!(
                d <= 1e-12 * scale,
                "{what} N={order} {variant:?} K_h[{r}][{c}]: fixed {} vs {}",
                sol.matrix[r][c],
                mat[r][c]
            );
        }
    }
    let rscale = rhs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for r in 0..dim {
        assert!(
            (sol.rhs[r] - rhs[r]).abs() <= 1e-12 * rscale,
            "{what} N={order} {variant:?} rhs[{r}]"
        );
    }
    // the fixed solution satisfies the reference system to round-off
    let xs = sol.delta();
    let xn = xs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for r in 0..dim {
        let res: f64 = (0..dim).map(|c| mat[r][c] * xs[c]).sum::<f64>() - rhs[r];
        assert!(
            res.abs() <= 1e-11 * (scale * xn * dim as f64 + rscale),
            "{what} N={order} {variant:?} residual {r}: {res}"
        );
    }
}

#[test]
fn fixed_equals_independent_projection() {
    for &order in BUILT_IN_ORDERS {
        for variant in [Variant::Truncated, Variant::Exact] {
            for seed in 0..3 {
                let g = random_inputs(1000 * order as u64 + seed);
                compare(
                    "reference",
                    order,
                    variant,
                    &g,
                    reference(order, variant, &g),
                );
            }
        }
    }
}

#[test]
fn fixed_equals_runtime_galerkin() {
    for &order in BUILT_IN_ORDERS {
        for variant in [Variant::Truncated, Variant::Exact] {
            for seed in 0..3 {
                let g = random_inputs(7 + 1000 * order as u64 + seed);
                compare("galerkin", order, variant, &g, galerkin(order, variant, &g));
            }
        }
    }
}

#[test]
fn unsupported_order_lists_the_built_in_ones() {
    let g = random_inputs(1);
    let err = solve_gear(99, Variant::Exact, &g).unwrap_err();
    assert_eq!(err, FixedError::UnsupportedOrder { order: 99 });
    let msg = err.to_string();
    assert!(
        msg.contains("N = 99") && msg.contains("1, 2, 3, 4, 5, 6, 7, 8"),
        "{msg}"
    );
}

#[test]
fn singular_matrix_is_an_error() {
    let g = GearInputs::ZERO; // K_h = 0
    assert!(matches!(
        solve_gear(2, Variant::Truncated, &g),
        Err(FixedError::Singular(_))
    ));
}

#[test]
fn pi_is_pi() {
    // guard for the reference: the derivative factor is 2πn
    assert!((TAU - 2.0 * PI).abs() < 1e-15);
}

/// The prepared form (`K_h`'s parts per power of `t_c`, computed once) gives the same
/// system and solution as the direct assembly at that `t_c`: the same polynomials,
/// summed in another order, so equal to round-off.
#[test]
fn prepared_equals_direct_assembly() {
    for seed in 0..4 {
        let g = random_inputs(seed);
        for &order in BUILT_IN_ORDERS {
            for variant in [Variant::Exact, Variant::Truncated] {
                let direct = solve_gear(order, variant, &g).unwrap();
                let prepared = gearhbm_core::fixed::prepare_gear(order, variant, &g)
                    .unwrap()
                    .solve(g.t_c)
                    .unwrap();
                let scale = direct.delta().iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (a, b) in prepared.delta().iter().zip(direct.delta()) {
                    assert!(
                        (a - b).abs() <= 1e-11 * scale,
                        "N = {order} {variant:?}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
