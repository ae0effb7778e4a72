use super::*;
use crate::hbm::HarmonicOperator;
use crate::hbm::operator::Coefficients;
use crate::model::tests::nasa_input;

/// Poles of `m x'' + c x' + k (1 + ε cos ϑ_m) x` in harmonic-balance form with
/// subharmonic `nu` (mesh phase `ϑ_m = 2πτ`), order `n`.
fn mathieu(n: usize, nu: usize, m: f64, c: f64, k: f64, eps: f64) -> Pencil {
    let kq = move |q: usize| match q {
        0 => (k, 0.0),
        q if q == nu => (k * eps, 0.0),
        _ => (0.0, 0.0),
    };
    let cq = move |q: usize| if q == 0 { (c, 0.0) } else { (0.0, 0.0) };
    let zero = |_q: usize| (0.0, 0.0);
    let op = HarmonicOperator::new(
        n,
        nu,
        m,
        1.0,
        &Coefficients {
            k: &kq,
            c: &cq,
            k_eps: &zero,
            c_deps: &zero,
        },
    );
    Pencil::new(&op).unwrap()
}

/// Time-invariant pair: harmonic `q` resonates at `|λ| = ω/q` with `Im λ/|λ| = ζ`
/// exactly (closed form of the 2×2 block).
#[test]
fn time_invariant_poles_are_the_natural_frequency_over_q() {
    let (m, k, zeta): (f64, f64, f64) = (0.057, 1.2e8, 0.05);
    let omega = (k / m).sqrt();
    let p = mathieu(16, 1, m, 2.0 * zeta * (k * m).sqrt(), k, 0.0);
    let found = resolved_poles(&p, 0.0, f64::INFINITY, omega);
    assert_eq!(found.len(), 8, "harmonics 1..=N/2 once each");
    for (idx, q) in found {
        let l = p.poles[idx];
        assert!(
            (l.norm() * q as f64 / omega - 1.0).abs() < 1e-12,
            "{l} q {q}"
        );
        assert!((l.im / l.norm() - zeta).abs() < 1e-12, "{l}");
    }
}

/// Undamped Mathieu equation `x'' + ω²(1 + ε cos Ω_m t) x = 0`: the principal
/// instability tongue at `Ω_m ≈ 2ω` is bounded by two real poles of the `ν = 2` pencil
/// (fundamental `Ω_m/2`). In Mathieu's form `y'' + (a − 2q cos 2t) y = 0` with
/// `a = (2ω/Ω_m)²`, `q = aε/2`, the boundaries are `a = 1 ± q − q²/8 ∓ q³/64 + O(q⁴)`;
/// with `ε = 0.1` the omitted term is below 1e-7 relative.
#[test]
fn principal_parametric_tongue_of_the_mathieu_equation() {
    let (m, k, eps) = (1.0, 1.0, 0.1);
    let p = mathieu(16, 2, m, 0.0, k, eps);
    let mut edges: Vec<f64> = resolved_poles(&p, 0.5, 1.5, (k / m).sqrt())
        .into_iter()
        .filter(|&(_, q)| q == 1)
        .map(|(i, _)| {
            assert!(p.poles[i].im.abs() < 1e-9, "{}", p.poles[i]);
            p.poles[i].norm()
        })
        .collect();
    edges.sort_by(f64::total_cmp);
    assert_eq!(edges.len(), 2, "{edges:?}");
    // a(sign) solved by fixed-point iteration; the fundamental is Ω_m/2 = ω/sqrt(a)
    for (sign, w) in [(1.0, edges[0]), (-1.0, edges[1])] {
        let mut a: f64 = 1.0;
        for _ in 0..100 {
            let q = a * eps / 2.0;
            a = 1.0 + sign * q - q * q / 8.0 - sign * q * q * q / 64.0;
        }
        let want = 1.0 / a.sqrt();
        assert!((w / want - 1.0).abs() < 1e-6, "edge {w} vs {want}");
    }
}

/// nasa-like: the mesh-harmonic resonances lie near the SDOF critical speeds of
/// [`crate::modes`] (moved by the stiffness variation, by a few per cent), and the
/// half-order pair bounds the parametric instability that the Floquet multipliers of
/// the time-domain reference see.
#[test]
fn nasa_like_resonances_against_modes_and_floquet() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let modes = crate::modes::modes(&model, None).unwrap();
    let crit = crate::modes::critical_speeds(&modes, 28, 4, 0.0).unwrap();
    let r = resonances(&model, 3000.0, 40000.0, 2).unwrap();
    for x in &r {
        println!(
            "{:9.1} rpm  harmonic {:4}  ζ {:.4}",
            x.speed_rpm, x.mesh_harmonic, x.damping_ratio
        );
    }
    for c in crit.iter().filter(|c| c.speed_rpm >= 3000.0) {
        println!("modes: order {} {:.1} rpm", c.order, c.speed_rpm);
    }
    for c in &crit {
        if c.speed_rpm < 3000.0 {
            continue;
        }
        let near = r
            .iter()
            .filter(|x| x.mesh_harmonic == c.order as f64)
            .map(|x| (x.speed_rpm / c.speed_rpm - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(near < 0.05, "order {}: {near} {r:#?}", c.order);
    }
    let half: Vec<&Resonance> = r
        .iter()
        .filter(|x| x.mesh_harmonic == 0.5 && x.damping_ratio.abs() < 1e-6)
        .collect();
    assert_eq!(half.len(), 2, "{r:#?}");
    let (lo, hi) = (half[0].speed_rpm, half[1].speed_rpm);
    let solver = crate::solver::Solver::new(&model, crate::hbm::SolverOptions::default()).unwrap();
    let stable = |rpm: f64| solver.stability(rpm).unwrap().stable;
    assert!(!stable(0.5 * (lo + hi)), "unstable inside [{lo}, {hi}]");
    assert!(
        stable(lo * 0.98) && stable(hi * 1.02),
        "stable outside [{lo}, {hi}]"
    );
}

/// The lowest speed a refusal names is accepted at the largest order, and a speed just
/// below the limit is refused (the name was once rounded to the nearest rpm, 125 for a
/// limit of 124.05, and 124.5 was accepted though 124 was named as too low).
#[test]
fn the_lowest_speed_named_is_accepted() {
    let model = GearModel::new(&nasa_input()).unwrap();
    for nu in [1, 2] {
        let named = lowest_named_rpm(&model, nu);
        assert_eq!(
            resonance_order(&model, named, nu).unwrap(),
            MAX_RESONANCE_ORDER
        );
        let below = lowest_rpm(&model, nu) * (1.0 - 1e-3);
        let e = resonance_order(&model, below, nu).unwrap_err().to_string();
        assert!(
            e.contains(&alloc::format!("give at least {named} rpm")),
            "{e}"
        );
    }
}
