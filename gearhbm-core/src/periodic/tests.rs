use super::*;
use crate::quadrature::gauss_legendre;

/// Brute force `∫₀¹ f cos/sin(2πnτ)` by composite 20-point Gauss–Legendre on each
/// segment, geometrically graded towards both ends so that square-root endpoint
/// singularities converge: an integration independent of the closed forms.
fn brute(f: &PeriodicFn, n: usize) -> (f64, f64) {
    let (gx, gw) = gauss_legendre(20);
    let w = core::f64::consts::TAU * n as f64;
    let (mut a, mut b) = (0.0, 0.0);
    for j in 0..f.segments().len() {
        let (t0, t1) = (f.knots()[j], f.knots()[j + 1]);
        // 800 uniform panels, plus 40 panels graded geometrically (by halves) into
        // each end
        let h = t1 - t0;
        let mut edges: Vec<f64> = (0..=800).map(|k| t0 + h * k as f64 / 800.0).collect();
        for k in 1..=40 {
            let g = h / 800.0 * libm::pow(0.5, k as f64);
            edges.push(t0 + g);
            edges.push(t1 - g);
        }
        edges.push(t1);
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        for e in edges.windows(2) {
            let d = e[1] - e[0];
            for (x, wt) in gx.iter().zip(&gw) {
                let t = e[0] + d * x;
                let v = f.segments()[j].eval(t - t0) * wt * d;
                if n == 0 {
                    a += v;
                } else {
                    a += 2.0 * v * libm::cos(w * t);
                    b += 2.0 * v * libm::sin(w * t);
                }
            }
        }
    }
    (a, b)
}

fn check(f: &PeriodicFn, h: usize, tol: f64) {
    let s = f.fourier(h);
    let scale = s.max_abs().max(1e-300);
    for n in 0..=h {
        let (a, b) = brute(f, n);
        let (sa, sb) = s.coef(n);
        assert!(
            (a - sa).abs() <= tol * scale && (b - sb).abs() <= tol * scale,
            "n = {n}: closed form ({sa:e}, {sb:e}) vs brute force ({a:e}, {b:e})"
        );
    }
}

fn table() -> PeriodicFn {
    // a jump at 0.3 and at 0.7, a kink at 0.5
    PeriodicFn::from_table(
        "k",
        &[0.0, 0.3, 0.3, 0.5, 0.7, 0.7],
        &[1.5, 4.0, 8.0, 9.5, 9.5, 2.0],
    )
    .unwrap()
}

#[test]
fn table_evaluation_and_jumps() {
    let f = table();
    assert_eq!(f.eval(0.3), 8.0);
    assert_eq!(f.eval_left(0.3), 4.0);
    assert_eq!(f.eval_mid(0.3), 6.0);
    assert!((f.eval(0.15) - 2.75).abs() < 1e-15);
    // last node to the first value at τ = 1
    assert!((f.eval(0.85) - 1.75).abs() < 1e-14);
    assert_eq!(f.eval_left(0.0), 1.5);
    assert_eq!(f.eval(1.3), f.eval(0.3));
}

/// Closed-form Fourier coefficients equal brute-force quadrature. The brute force uses
/// 20-point rules on panels of width ≤ 1/800 (phase ≤ 0.5 at n = 64), so its own error
/// is round-off, ~1e-15 of the largest coefficient.
#[test]
fn exact_fourier_of_tables_and_products() {
    let k = table();
    check(&k, 64, 1e-13);
    let s = PeriodicFn::step(0.41, -1.0, 1.0);
    let f0 = PeriodicFn::sawtooth();
    let sk = s.mul(&k).unwrap();
    check(&sk, 64, 1e-13);
    let fsk = f0.mul(&sk).unwrap();
    check(&fsk, 64, 1e-13);
    let cubic = fsk.mul(&f0).unwrap();
    check(&cubic, 40, 1e-13);
}

/// Damping-like terms: `sqrt(k)` of a table that falls to zero at a node (a square-root
/// endpoint singularity) and its product with a step and the sawtooth.
#[test]
fn fourier_of_square_roots() {
    let k = PeriodicFn::from_table("k", &[0.0, 0.4, 0.6, 0.6], &[2.0, 0.0, 3.0, 1.0]).unwrap();
    let c = k.sqrt_scaled(0.7).unwrap();
    assert!((c.eval(0.2) - 0.7 * libm::sqrt(1.0)).abs() < 1e-14);
    check(&c, 48, 1e-12);
    let g = PeriodicFn::step(0.5, -1.0, 1.0)
        .mul(&PeriodicFn::sawtooth())
        .unwrap();
    check(&c.mul(&g).unwrap(), 48, 1e-12);
}

/// A damping plateau whose ends differ only in the last digits (a sampled profile gives
/// them: an independent check's table had 336052047.55593425 and 336052047.5559287):
/// its square root's coefficients equal brute force, as a plateau that is exactly
/// constant does, for relative changes from round-off to 1e-4. Before the substitution
/// without cancellation (`RootMap`), a change of 3e-14 put the damping harmonics off by
/// 0.1 % of the mean, 1e-11 by 1e-6.
#[test]
fn square_root_of_a_nearly_constant_segment() {
    let k0 = 336052047.55593425;
    for r in [2e-14, 3e-14, 1e-13, 1e-12, 1e-11, 1e-8, 1e-6, 1e-4] {
        let k = PeriodicFn::from_table(
            "k",
            &[0.0, 0.3, 0.3, 0.8766, 1.0],
            &[2.1e8, 3.0e8, 1.9e8, k0, k0 * (1.0 + r)],
        )
        .unwrap();
        let c = k.sqrt_scaled(2.0 * 0.05 * libm::sqrt(0.4)).unwrap();
        check(&c, 64, 1e-12);
        // the table of restricted coefficients, through the same substitution
        let t = super::table::FourierTable::new(&c, 1, 64);
        for iv in [alloc::vec![(0.0, 1.0)], alloc::vec![(0.5, 0.95)]] {
            let a = t.series(&iv, 64);
            let b = c.fourier_restricted(1, &iv, 64);
            let scale = b.max_abs();
            for n in 0..=64 {
                let d = (a.complex(n as i64) - b.complex(n as i64)).norm();
                assert!(d <= 1e-13 * scale, "r {r:e} {iv:?} n {n}: {d:e}");
            }
        }
    }
}

#[test]
fn table_refusals() {
    assert!(PeriodicFn::from_table("k", &[0.0, 0.5, 0.4], &[1.0, 1.0, 1.0]).is_err());
    assert!(PeriodicFn::from_table("k", &[0.0, 0.5, 0.5, 0.5], &[1.0; 4]).is_err());
    assert!(PeriodicFn::from_table("k", &[0.1, 0.5], &[1.0; 2]).is_err());
    assert!(PeriodicFn::from_table("k", &[0.0, 1.5], &[1.0; 2]).is_err());
    assert!(PeriodicFn::from_table("k", &[0.0, 1.0, 1.0], &[1.0; 3]).is_err());
    assert!(PeriodicFn::from_table("k", &[0.0, 0.5], &[1.0]).is_err());
    let e = PeriodicFn::from_table("mesh.stiffness.tau", &[0.0, f64::NAN], &[1.0; 2])
        .unwrap_err()
        .to_string();
    assert!(e.contains("mesh.stiffness.tau"), "{e}");
}

#[test]
fn refine_and_arithmetic() {
    let k = table();
    let r = k.refined(&[0.11, 0.62]);
    for t in [0.05, 0.11, 0.2, 0.61, 0.65, 0.95] {
        assert!((r.eval(t) - k.eval(t)).abs() < 1e-14);
    }
    let s = k.add(&PeriodicFn::sawtooth().scaled(2.0));
    assert!((s.eval(0.4) - (k.eval(0.4) + 0.8)).abs() < 1e-14);
}

/// The knot index finds what a binary search over all knots finds, for knots clustered
/// and spread (several knots in one bucket, empty buckets), at the knots themselves, at
/// the bucket edges and in between.
#[test]
fn knot_index_counts_as_a_binary_search() {
    let mut x = 0.123_f64;
    let mut knots = vec![0.0];
    for j in 1..500 {
        x = (x * 9301.0 + 0.49297).fract();
        // a cluster near 0.3 and a spread elsewhere
        let k = if j % 3 == 0 { 0.3 + 1e-4 * x } else { x };
        knots.push(k);
    }
    knots.push(1.0);
    knots.sort_by(f64::total_cmp);
    knots.dedup();
    let index = KnotIndex::of(&knots);
    assert!(
        !index.0.is_empty(),
        "more than {INDEXED_KNOTS} knots get an index"
    );
    let m = knots.len();
    let mut probes: Vec<f64> = knots.clone();
    probes.extend((0..=m).map(|b| b as f64 / m as f64));
    probes.extend(knots.iter().map(|k| k * (1.0 - 1e-15)));
    probes.extend(knots.iter().map(|k| (k + 1e-12).min(0.999_999)));
    probes.extend((0..2000).map(|i| i as f64 / 2000.0));
    for t in probes.into_iter().filter(|t| (0.0..1.0).contains(t)) {
        assert_eq!(
            index.count_at_most(&knots, t),
            knots.partition_point(|k| *k <= t),
            "t = {t}"
        );
    }
    assert!(KnotIndex::of(&knots[..10]).0.is_empty());
}

/// A cursor gives `eval`'s value, to the bit, at sorted points (on and between knots,
/// through a jump), and after a point out of order.
#[test]
fn cursor_matches_eval() {
    let k = PeriodicFn::from_table("k", &[0.0, 0.4, 0.6, 0.6, 0.9], &[2.0, 0.0, 3.0, 1.0, 5.0])
        .unwrap();
    let f = k
        .sqrt_scaled(2.0)
        .unwrap()
        .mul(&PeriodicFn::step(0.3, -1.0, 1.0))
        .unwrap();
    let mut pts: Vec<f64> = (0..200).map(|i| i as f64 / 200.0).collect();
    pts.extend([0.3, 0.4, 0.6, 0.9, 0.999_999]);
    pts.sort_by(f64::total_cmp);
    let mut c = f.cursor();
    for &t in &pts {
        assert_eq!(c.eval(t).to_bits(), f.eval(t).to_bits(), "{t}");
    }
    for t in [0.1, 0.65, 0.2] {
        assert_eq!(c.eval(t).to_bits(), f.eval(t).to_bits(), "{t}");
    }
}
