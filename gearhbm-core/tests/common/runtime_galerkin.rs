//! The run-time Galerkin assembly of `gearhbm_core::hbm` from the fixed solvers' inputs:
//! the reference `method = "fixed"` is checked against (tests/fixed_vs_galerkin.rs) and
//! benched beside (benches/fixed_vs_galerkin.rs).

use gearhbm_core::fixed::{GearInputs, MAX_PAIRS, Variant};
use gearhbm_core::hbm::HarmonicOperator;
use gearhbm_core::hbm::projection::{multiplication_matrix, projection_vector, times_derivative};
use gearhbm_core::series::Series;

fn series(s: &[f64], h: usize) -> Series {
    Series::from_slice(&s[..2 * h + 1])
}

/// Sums the per-pair series into `K` and `C` (variant T: the truncated products with
/// `g_i = 1 + a_i s_i + b f0 s_i`; E: the exact products as given), forms the static-error
/// terms as the fixed solvers do (T: the products `K ε`, `C ε′`; E: `qk`, `qc`), and
/// projects: `P[K]`, `P[C] D` and the right-hand side.
pub fn runtime_galerkin(order: usize, variant: Variant, g: &GearInputs) -> HarmonicOperator {
    let (hf, hp) = (order, 2 * order);
    let mut k = Series::zeros(hp);
    let mut c = Series::zeros(hp);
    for i in 0..MAX_PAIRS {
        match variant {
            Variant::Truncated => {
                let gi = Series::constant(1.0, hf)
                    .add_scaled(g.a[i], &series(&g.s[i], hf))
                    .add_scaled(g.b, &series(&g.fs[i], hf));
                k = k.add_scaled(1.0, &series(&g.k[i], hf).product(&gi, hp));
                c = c.add_scaled(1.0, &series(&g.c[i], hf).product(&gi, hp));
            }
            Variant::Exact => {
                k = k
                    .add_scaled(1.0, &series(&g.k[i], hp))
                    .add_scaled(g.a[i], &series(&g.sk[i], hp))
                    .add_scaled(g.b, &series(&g.fsk[i], hp));
                c = c
                    .add_scaled(1.0, &series(&g.c[i], hp))
                    .add_scaled(g.a[i], &series(&g.sc[i], hp))
                    .add_scaled(g.b, &series(&g.fsc[i], hp));
            }
        }
    }
    let (k_eps, c_deps) = match variant {
        Variant::Truncated => (
            k.product(&series(&g.eps, hf), hf),
            c.product(&series(&g.deps, hf), hf),
        ),
        Variant::Exact => (series(&g.qk, hf), series(&g.qc, hf)),
    };
    let mut rhs_static = projection_vector(order, &|q| k_eps.coef(q));
    rhs_static[0] += g.f_e;
    HarmonicOperator {
        order,
        subharmonic: 1,
        m_e: g.m_e,
        stiffness: multiplication_matrix(order, &|q| k.coef(q)),
        damping: times_derivative(&multiplication_matrix(order, &|q| c.coef(q))),
        rhs_static,
        rhs_rate: projection_vector(order, &|q| c_deps.coef(q)),
    }
}
