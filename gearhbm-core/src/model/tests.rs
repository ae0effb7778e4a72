use super::*;
use crate::geometry::PairInput;
use alloc::string::ToString;

pub(crate) fn nasa_input() -> GearInput {
    GearInput {
        pair: crate::geometry::tests::nasa(),
        inertia_pinion: 2.0e-4,
        inertia_gear: 2.0e-4,
        torque_pinion: 62.14,
        torque_gear: None,
        friction_coefficient: 0.04,
        damping_ratio: 0.05,
        stiffness: StiffnessInput::Profile {
            rho: alloc::vec![0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64],
            k: alloc::vec![1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7],
        },
        static_error: None,
    }
}

/// An unequal pair (z 25/40, unequal inertias) so that `b ≠ 0`.
pub(crate) fn unequal_input() -> GearInput {
    let m = 0.003;
    let alpha = 20f64.to_radians();
    let (zp, zg) = (25.0, 40.0);
    let (rp, rg) = (m * zp / 2.0, m * zg / 2.0);
    GearInput {
        pair: PairInput {
            pinion_teeth: 25,
            gear_teeth: 40,
            base_radius_pinion: rp * alpha.cos(),
            base_radius_gear: rg * alpha.cos(),
            outside_radius_pinion: rp + m,
            outside_radius_gear: rg + m,
            center_distance: rp + rg,
            pressure_angle: alpha,
        },
        inertia_pinion: 1.0e-4,
        inertia_gear: 6.0e-4,
        torque_pinion: 50.0,
        torque_gear: None,
        friction_coefficient: 0.06,
        damping_ratio: 0.04,
        stiffness: StiffnessInput::Profile {
            rho: alloc::vec![0.0, 0.2, 0.6, 1.0, 1.4, 1.7],
            k: alloc::vec![2.0e7, 6.0e7, 9.0e7, 9.0e7, 6.0e7, 2.0e7],
        },
        static_error: None,
    }
}

#[test]
fn nasa_like_constants() {
    let m = GearModel::new(&nasa_input()).unwrap();
    // shared/cases/nasa-like.expected.json, 10 significant digits
    assert!((m.m_e / 0.05731717459 - 1.0).abs() < 1e-9);
    assert!((m.f_e / 1487.694084 - 1.0).abs() < 1e-9);
    assert_eq!(m.b, 0.0);
    assert_eq!(m.pairs.len(), 2);
    // mean mesh stiffness, independent value of the same file
    assert!((m.mean_mesh_stiffness() / 123169545.2 - 1.0).abs() < 1e-9);
}

/// Eq. 7a–7c (closed-form series of f0, f1, f2) against the exact coefficients of
/// `f0`, `s_1` and `f0 s_1` for the S = 1 pair.
#[test]
fn friction_shape_functions_match_eq7() {
    let m = GearModel::new(&unequal_input()).unwrap();
    let g = &m.geometry;
    assert_eq!(g.s, 1);
    let tp = g.pitch_point;
    assert!(tp > 0.0 && tp < 1.0);
    let f0 = PeriodicFn::sawtooth().fourier(20);
    let f1 = m.pairs[1].s.fourier(20);
    let f2 = m.pairs[1].f0s.fourier(20);
    assert!((f0.mean - 0.5).abs() < 1e-15);
    assert!((f1.mean - (1.0 - 2.0 * tp)).abs() < 1e-14);
    assert!((f2.mean - (0.5 - tp * tp)).abs() < 1e-14);
    for n in 1..=20 {
        let w = core::f64::consts::TAU * n as f64;
        let (s, c) = (libm::sin(w * tp), libm::cos(w * tp));
        let e = [
            (f0.coef(n), (0.0, -1.0 / (n as f64 * core::f64::consts::PI))),
            (f1.coef(n), (-4.0 * s / w, 4.0 * (c - 1.0) / w)),
            (
                f2.coef(n),
                (
                    4.0 / (w * w) * (1.0 - w * tp * s - c),
                    4.0 / (w * w) * (w * tp * c - s - w / 2.0),
                ),
            ),
        ];
        for ((a, b), (ea, eb)) in e {
            assert!((a - ea).abs() < 1e-14 && (b - eb).abs() < 1e-14, "n={n}");
        }
    }
    // s_0 = +1: pair 0 is past the pitch point for all of its contact
    assert_eq!(m.pairs[0].s.fourier(3).mean, 1.0);
}

/// For S = 1 the friction constants are the paper's E1, E2, E3 (Eq. 3b–3d) and K is
/// Eq. 4a pointwise.
#[test]
fn s1_constants_are_eq3() {
    let inp = unequal_input();
    let m = GearModel::new(&inp).unwrap();
    let g = &m.geometry;
    let (jp, jg) = (inp.inertia_pinion, inp.inertia_gear);
    let (rbp, rbg) = (inp.pair.base_radius_pinion, inp.pair.base_radius_gear);
    let mu = inp.friction_coefficient;
    // E1, E2 from the moment arms at the start of each pair's travel
    let e1 = mu * ((g.l_xa + g.base_pitch) * jg * rbp + (g.l_ya - g.base_pitch) * jp * rbg) / m.j_b;
    let e2 = mu * (g.l_xa * jg * rbp + g.l_ya * jp * rbg) / m.j_b;
    assert!((m.pairs[0].a - e1).abs() < 1e-15);
    assert!((m.pairs[1].a - e2).abs() < 1e-15);
    assert!(m.b != 0.0);
    let omega = rpm_to_rad(1000.0);
    let tc = g.mesh_period(omega);
    let e3 = mu * omega * rbp * (jg * rbp - jp * rbg) / m.j_b;
    assert!((m.b - tc * e3).abs() < 1e-15 * m.b.abs().max(1.0));
    for j in 0..50 {
        let t = (j as f64 + 0.37) / 50.0;
        let f0 = t;
        let f1 = if t < g.pitch_point { -1.0 } else { 1.0 };
        let k0 = m.pairs[0].k.eval(t);
        let k1 = m.pairs[1].k.eval(t);
        let eq4a = k0 * (1.0 + e1 + tc * e3 * f0) + k1 * (1.0 + e2 * f1 + tc * e3 * f0 * f1);
        assert!((m.k_total.eval(t) - eq4a).abs() < 1e-6, "τ = {t}");
        // moment-arm definition of g_i (docs/model.md §3)
        for i in 0..2 {
            let s = m.pairs[i].s.eval(t);
            let gi = 1.0
                + mu * s * (g.arm_pinion(i, t) * jg * rbp + g.arm_gear(i, t) * jp * rbg) / m.j_b;
            assert!((m.friction_factor(i).eval(t) - gi).abs() < 1e-13);
        }
    }
}

#[test]
fn profile_windows_and_rectangular() {
    let m = GearModel::new(&nasa_input()).unwrap();
    let sigma = m.geometry.contact_ratio;
    let k0 = &m.pairs[0].k;
    let k1 = &m.pairs[1].k;
    // pair 1 rolls along AC: k_pair(τ); pair 0 along CD: k_pair(τ + 1) until σ − 1
    assert!((k1.eval(0.05) - 2.75e7).abs() < 1e-6);
    assert!(
        (k0.eval(0.2)
            - (9.5e7
                - 1.5e7 * (0.2 - 0.0) / 0.34 * 0.0
                - 1.5e7 * 0.2 / 0.34 * 0.0
                - (9.5e7 - 8.0e7) * 0.2 / 0.34))
            .abs()
            < 1e-6
    );
    assert_eq!(k0.eval(sigma - 1.0 + 1e-9), 0.0);
    assert!(k0.eval_left(sigma - 1.0) > 1.4e7);
    let mut inp = nasa_input();
    inp.stiffness = StiffnessInput::Rectangular { k: 9.0e7 };
    let r = GearModel::new(&inp).unwrap();
    assert!((r.mean_mesh_stiffness() - 9.0e7 * sigma).abs() < 1e-3);
}

#[test]
fn refusals() {
    let mut inp = nasa_input();
    inp.stiffness = StiffnessInput::Profile {
        rho: alloc::vec![0.0, 1.6],
        k: alloc::vec![1.0e8, 1.0e8],
    };
    let e = GearModel::new(&inp).unwrap_err().to_string();
    assert!(
        e.contains("mesh.stiffness.rho") && e.contains("1.638"),
        "{e}"
    );
    inp.stiffness = StiffnessInput::Table {
        tau: alloc::vec![0.0, 0.5],
        k: alloc::vec![alloc::vec![1.0e8, 1.0e8]],
    };
    let e = GearModel::new(&inp).unwrap_err().to_string();
    assert!(e.contains("one column per tooth pair"), "{e}");
    inp.stiffness = StiffnessInput::Table {
        tau: alloc::vec![0.0, 0.5],
        k: alloc::vec![alloc::vec![0.0, 0.0], alloc::vec![1.0e8, 1.0e8]],
    };
    let e = GearModel::new(&inp).unwrap_err().to_string();
    assert!(e.contains("pair 0 has no positive stiffness"), "{e}");
    let mut inp = nasa_input();
    inp.torque_pinion = -1.0;
    assert!(
        GearModel::new(&inp)
            .unwrap_err()
            .to_string()
            .contains("torque_pinion")
    );
    let mut inp = nasa_input();
    inp.static_error = Some((alloc::vec![0.0, 0.5, 0.5], alloc::vec![0.0, 1e-6, 0.0]));
    assert!(
        GearModel::new(&inp)
            .unwrap_err()
            .to_string()
            .contains("continuous")
    );
}

/// The S = 2 pair of `examples/cases/high-contact.toml`: three pairs, pair 0 leaves at
/// `σ − 2`, pair 1 switches sliding direction at `τ_P − 1` inside the cycle, pair 2 is
/// before the pitch point all cycle, and `k_i(τ) = k_pair(τ + S − i)`.
#[test]
fn high_contact_ratio_pairs() {
    let m = 0.002;
    let alpha = 20f64.to_radians();
    let (rp, rg) = (m * 40.0 / 2.0, m * 60.0 / 2.0);
    let mut inp = nasa_input();
    inp.pair = PairInput {
        pinion_teeth: 40,
        gear_teeth: 60,
        base_radius_pinion: rp * alpha.cos(),
        base_radius_gear: rg * alpha.cos(),
        outside_radius_pinion: rp + 1.35 * m,
        outside_radius_gear: rg + 1.35 * m,
        center_distance: rp + rg,
        pressure_angle: alpha,
    };
    let rho = alloc::vec![0.0, 0.2, 0.6, 1.14, 1.7, 2.1, 2.3];
    let kp = alloc::vec![2.0e7, 5.0e7, 8.0e7, 8.5e7, 8.0e7, 5.0e7, 2.0e7];
    inp.stiffness = StiffnessInput::Profile {
        rho: rho.clone(),
        k: kp.clone(),
    };
    let model = GearModel::new(&inp).unwrap();
    let g = &model.geometry;
    assert_eq!(g.s, 2);
    assert_eq!(model.pairs.len(), 3);
    let sigma = g.contact_ratio;
    let profile = |r: f64| {
        let j = rho.partition_point(|x| *x <= r).min(rho.len() - 1).max(1);
        kp[j - 1] + (kp[j] - kp[j - 1]) * (r - rho[j - 1]) / (rho[j] - rho[j - 1])
    };
    for j in 0..40 {
        let t = (j as f64 + 0.5) / 40.0;
        for i in 0..3 {
            let r = t + (2 - i) as f64;
            let expect = if r <= sigma { profile(r) } else { 0.0 };
            assert!(
                (model.pairs[i].k.eval(t) - expect).abs() < 1e-6,
                "pair {i} τ {t}"
            );
            let s = if r < g.pitch_point { -1.0 } else { 1.0 };
            assert_eq!(model.pairs[i].s.eval(t), s, "pair {i} τ {t}");
        }
    }
    assert!((g.contact_end(0) - (sigma - 2.0)).abs() < 1e-15);
    let tp1 = g.pitch_crossing(1);
    assert!(tp1 > 0.0 && tp1 < 1.0);
    assert_eq!(model.pairs[0].s.fourier(2).mean, 1.0);
    assert_eq!(model.pairs[2].s.fourier(2).mean, -1.0);
}

/// A mesh table that restates the profile's per-pair functions gives the same `K(τ)`.
#[test]
fn table_equals_profile() {
    let p = GearModel::new(&nasa_input()).unwrap();
    let mut knots = crate::periodic::merge_knots(p.pairs[0].k.knots(), p.pairs[1].k.knots());
    knots.pop();
    // each knot twice (left and right limits) so jumps are kept
    let mut tau = alloc::vec::Vec::new();
    let mut cols = alloc::vec![alloc::vec::Vec::new(), alloc::vec::Vec::new()];
    for &t in &knots {
        for (side, left) in [(0, true), (1, false)] {
            if t == 0.0 && side == 0 {
                continue;
            }
            tau.push(t);
            for (col, pair) in cols.iter_mut().zip(&p.pairs) {
                let f = &pair.k;
                col.push(if left { f.eval_left(t) } else { f.eval(t) });
            }
        }
    }
    // the left limit at τ = 1 (a table may end at 1 once)
    tau.push(1.0);
    for (col, pair) in cols.iter_mut().zip(&p.pairs) {
        col.push(pair.k.eval_left(1.0));
    }
    let mut inp = nasa_input();
    inp.stiffness = StiffnessInput::Table { tau, k: cols };
    let t = GearModel::new(&inp).unwrap();
    let (a, b) = (p.k_total.fourier(32), t.k_total.fourier(32));
    for (x, y) in a.to_vec().iter().zip(b.to_vec()) {
        assert!((x - y).abs() < 1e-6, "{x} vs {y}");
    }
}

/// The kept mean stiffness and static-error forcing are what the model's functions give
/// when recomputed (they are formed once at build, not per speed or per order).
#[test]
fn kept_mean_stiffness_and_static_forcing() {
    let mut inp = nasa_input();
    inp.static_error = Some((
        alloc::vec![0.0, 0.3, 0.7],
        alloc::vec![0.5e-6, -0.5e-6, 0.2e-6],
    ));
    let m = GearModel::new(&inp).unwrap();
    let recomputed: f64 = m.pairs.iter().map(|p| p.k.mean()).sum();
    assert_eq!(m.k_m, recomputed);
    assert_eq!(m.mean_mesh_stiffness(), recomputed);
    // nasa-like: k_m = 1.23170e8 N/m (docs/model.md §8, its six digits)
    assert!((m.k_m / 1.23170e8 - 1.0).abs() < 1e-5, "{}", m.k_m);
    let (e, de) = m.static_error.as_ref().unwrap();
    let (ke, cde) = m.static_forcing.as_ref().unwrap();
    assert_eq!(*ke, m.k_total.mul(e).unwrap());
    assert_eq!(*cde, m.c_total.mul(de).unwrap());
    assert!(
        GearModel::new(&nasa_input())
            .unwrap()
            .static_forcing
            .is_none()
    );
}
