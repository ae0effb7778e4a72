//! Mesh loads and friction forces (Eq. 18–19) against an independent pointwise
//! computation: `N_i(τ) = k_i(τ) δ(τ) + c_i(τ) δ′(τ)/t_c` and `F_fi = μ s_i N_i` evaluated
//! from the solved `δ` series and integrated by Gauss–Legendre quadrature on each smooth
//! segment (between the knots of `k_i` and `s_i`), not by the library's series products.

use std::path::Path;

use gearhbm::case::Case;
use gearhbm::core::hbm::{Method, Order, SolverOptions, Variant};
use gearhbm::core::loads::LoadSeries;
use gearhbm::core::model::GearModel;
use gearhbm::core::periodic::merge_knots;
use gearhbm::core::quadrature::gauss_legendre;
use gearhbm::core::response::Response;
use gearhbm::core::series::Series;
use gearhbm::core::solver::Solver;
use num_complex::Complex64;

/// `(A_q, B_q)` of `f` for `q = 0..=h` by 24-point Gauss–Legendre on 64 panels per
/// smooth segment: the integrand is smooth there (k_i > 0 on nasa-like, so c_i is too),
/// and a panel spans at most 1/64 of a segment, phase ≤ 2π·h/64 < 2 at h = 16: the rule's
/// error is far below round-off.
fn quadrature(f: &dyn Fn(f64) -> f64, knots: &[f64], h: usize) -> Vec<(f64, f64)> {
    let (x, w) = gauss_legendre(24);
    let mut out = vec![(0.0, 0.0); h + 1];
    for seg in knots.windows(2) {
        let d = (seg[1] - seg[0]) / 64.0;
        for p in 0..64 {
            let a = seg[0] + d * p as f64;
            for (xi, wi) in x.iter().zip(&w) {
                let t = a + d * xi;
                let v = f(t) * wi * d;
                out[0].0 += v;
                for (q, o) in out.iter_mut().enumerate().skip(1) {
                    let arg = std::f64::consts::TAU * q as f64 * t;
                    o.0 += 2.0 * v * arg.cos();
                    o.1 += 2.0 * v * arg.sin();
                }
            }
        }
    }
    out
}

#[test]
fn loads_and_friction_match_pointwise_quadrature() {
    let c = Case::load(Path::new("examples/cases/nasa-like.toml")).unwrap();
    let m = c.model();
    let n = 8;
    let solver = Solver::new(
        m,
        SolverOptions {
            method: Method::Galerkin,
            order: Order::Given(n),
            variant: Variant::Exact,
            points: 0,
            subharmonic: 1,
        },
    )
    .unwrap();
    let rpm = 2000.0;
    let sol = solver.solve(rpm).unwrap();
    let tc = sol.mesh_period;
    let ls = LoadSeries::new(m, n).unwrap();
    let loads = ls.mesh_loads(&sol);
    let friction = ls.friction_forces(&sol);
    let d = sol.dte.clone();
    let dd = d.derivative();
    let mu = c.input().friction_coefficient;
    for (i, p) in m.pairs.iter().enumerate() {
        let knots = merge_knots(p.k.knots(), p.s.knots());
        let load = |t: f64| p.k.eval(t) * d.eval(t) + p.c.eval(t) * dd.eval(t) / tc;
        let fric = |t: f64| mu * p.s.eval(t) * load(t);
        for (series, f, h, what) in [
            (&loads[i], &load as &dyn Fn(f64) -> f64, 2 * n, "N"),
            (&friction[i], &fric as &dyn Fn(f64) -> f64, 3 * n, "F_f"),
        ] {
            assert_eq!(series.harmonics(), h);
            let q = quadrature(f, &knots, h);
            let scale = series.max_abs();
            for (k, (a, b)) in q.iter().enumerate() {
                let (sa, sb) = series.coef(k);
                assert!(
                    (a - sa).abs() < 1e-10 * scale && (b - sb).abs() < 1e-10 * scale,
                    "{what}_{i} harmonic {k}: series ({sa:e}, {sb:e}) vs quadrature ({a:e}, {b:e})"
                );
            }
        }
    }
    // The mean of the equation of motion: Σ_i mean(g_i N_i) = F_e. Variant E's row 0 is
    // the exact mean for the truncated δ, so this holds to round-off.
    let mean_force: f64 = m
        .pairs
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let g = m.friction_factor(i);
            let knots = merge_knots(p.k.knots(), p.s.knots());
            let f = |t: f64| g.eval(t) * (p.k.eval(t) * d.eval(t) + p.c.eval(t) * dd.eval(t) / tc);
            quadrature(&f, &knots, 0)[0].0
        })
        .sum();
    assert!(
        (mean_force / m.f_e - 1.0).abs() < 1e-10,
        "{mean_force} vs F_e = {}",
        m.f_e
    );
    // S = 1: F_f0 = μ N_0, pair 0 being past the pitch point all its contact.
    for k in 0..=2 * n {
        let (a, b) = loads[0].coef(k);
        let (fa, fb) = friction[0].coef(k);
        assert!(
            (fa - mu * a).abs() < 1e-9 * loads[0].max_abs()
                && (fb - mu * b).abs() < 1e-9 * loads[0].max_abs()
        );
    }
}

/// The time reference (`--method time`) of `base` at `rpm`, at orders 8 and 32.
fn time_at_8_and_32(base: &Case, rpm: f64) -> (Response, Response) {
    let at = |n: i64| {
        base.with_all([("solver.method", "time".into()), ("solver.order", n.into())])
            .unwrap()
            .solve(rpm)
            .unwrap()
    };
    (at(8), at(32))
}

/// Harmonic `n` of the pairs' summed load, complex.
fn summed(loads: &[Series], n: i64) -> Complex64 {
    loads.iter().map(|l| l.complex(n)).sum()
}

/// `m_e Ω_n² δ_n` (`Ω_n = 2πn/t_c`) of the solution of `r`: harmonic `n` of the summed
/// load that balances the inertia where `μ = 0`.
fn inertia(m: &GearModel, r: &Response, n: i64) -> Complex64 {
    let w = std::f64::consts::TAU * n as f64 / r.solution.mesh_period;
    r.solution.dte.complex(n) * (m.m_e * w * w)
}

/// Asserts that the loads of `r8` balance the inertia of `r32`'s solution (`F_e` at the
/// mean, [`inertia`] at harmonics `1..=top`) and equal those of `r32` to harmonic 16,
/// each to 1e-9 of the largest load (the integrator's accuracy); returns that load.
fn assert_balanced(m: &GearModel, r8: &Response, r32: &Response, top: i64, what: &str) -> f64 {
    let scale = r8.loads.iter().map(|l| l.max_abs()).fold(0.0, f64::max);
    assert!(
        (summed(&r8.loads, 0).re - m.f_e).abs() < 1e-9 * scale,
        "{what}"
    );
    for n in 1..=top {
        let err = (summed(&r8.loads, n) - inertia(m, r32, n)).norm();
        assert!(
            err < 1e-9 * scale,
            "{what}, harmonic {n}: {err:e} N of {scale:e}"
        );
    }
    for (a, b) in r8.loads.iter().zip(&r32.loads) {
        for n in 0..=16 {
            assert!(
                (a.complex(n) - b.complex(n)).norm() < 1e-9 * scale,
                "{what}: {n}"
            );
        }
    }
    scale
}

/// The shooting reference's loads come from its orbit, not from its `N` harmonics of
/// `δ`: with `μ = 0` the equation of motion, `m_e δ̈ + Σ_i N_i = F_e`, fixes every
/// harmonic of the pairs' summed load, `(Σ N)_n = m_e Ω_n² δ_n` (`Ω_n = 2πn/t_c`) and a
/// mean of `F_e`, a closed form independent of how the loads are formed. At 500 rpm
/// that sum is a small difference of large loads (0.4 N of 1,000 N at `n = 1`), so
/// products with a truncated `δ` break it: at `--order 8` by 0.18 N, 45 % of the sum
/// (the harmonics of `δ` above 8 are missing from them; asserted above 10 %). On the orbit it
/// holds to 1e-9 of the largest load: the integrator's accuracy (about 1e-10 relative,
/// docs/model.md "Accuracy to expect") amplified by nothing, and the loads are the same
/// at orders 8 and 32 to that level.
#[test]
fn the_references_loads_balance_the_inertia_at_any_order() {
    let base = Case::load(Path::new("examples/cases/nasa-like.toml"))
        .unwrap()
        .with("mesh.friction_coefficient", 0.0)
        .unwrap();
    let (r8, r32) = time_at_8_and_32(&base, 500.0);
    let m = base.model();
    assert_balanced(m, &r8, &r32, 8, "nasa-like");
    let inertia = |n: i64| inertia(m, &r32, n);
    // the same solution's loads as products with its 8 harmonics of δ
    let truncated = LoadSeries::new(m, 8).unwrap().mesh_loads(&r8.solution);
    let err = (summed(&truncated, 1) - inertia(1)).norm();
    assert!(
        err > 0.1 * inertia(1).norm(),
        "{err:e} N of {:e}",
        inertia(1).norm()
    );
}

/// The backlash reference's loads come from its orbit too, under the contact law: with
/// `μ = 0` the equation of motion on every flank and in free flight,
/// `m_e δ̈ + Σ_i N_i = F_e` (`N_i = k_i h(d) + w c_i ḋ`, docs/model.md §11), fixes the
/// summed load's harmonics, `(Σ N)_n = m_e Ω_n² δ_n` and a mean of `F_e`. On an orbit
/// that strikes the back flank (nasa-like-backlash with 5 µm of backlash at 15,500 rpm:
/// about 28 % of the period on the back flank and 10 % separated with contact damping)
/// it holds to 1e-13 of the largest load (asserted to 1e-9, as on the linear orbit: the
/// integrator's accuracy), for both damping laws and at orders 8 and 32 alike. Products
/// of the restricted coefficient series with the 8 harmonics of `δ` (`ContactLoads`,
/// what the reference reported before) miss it by 6.4e-5 (contact damping) and 2.3e-5
/// (always) of the largest load; asserted above 1e-6.
#[test]
fn the_backlash_references_loads_balance_the_inertia_on_every_flank() {
    use gearhbm::core::contact::{Backlash, ContactDamping};
    use gearhbm::core::loads::ContactLoads;
    for (damping, law) in [
        ("contact", ContactDamping::Contact),
        ("always", ContactDamping::Always),
    ] {
        let base = Case::load(Path::new("examples/cases/nasa-like-backlash.toml"))
            .unwrap()
            .with_all([
                ("mesh.friction_coefficient", 0.0.into()),
                ("contact.backlash", 5e-6.into()),
                ("contact.damping", damping.into()),
            ])
            .unwrap();
        let (r8, r32) = time_at_8_and_32(&base, 15_500.0);
        let contact = &r8.contact;
        assert!(
            contact.back_fraction > 0.1 && contact.separated_fraction > 0.02,
            "{damping}: {contact:?}"
        );
        let m = base.model();
        let scale = assert_balanced(m, &r8, &r32, 16, damping);
        let inertia = |n: i64| inertia(m, &r32, n);
        let series = ContactLoads::new(m, Backlash::new(5e-6, law).unwrap())
            .unwrap()
            .forces(m, &r8.solution)
            .0;
        let worst = (1..=8)
            .map(|n| (summed(&series, n) - inertia(n)).norm())
            .fold(0.0, f64::max);
        assert!(worst > 1e-6 * scale, "{damping}: {worst:e} N of {scale:e}");
    }
}
