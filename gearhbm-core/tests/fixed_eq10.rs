// Matrix comparisons read clearest with explicit row/column indices.
#![allow(clippy::needless_range_loop)]

//! `N = 1`, variant T, `S = 1`: column 0 of `K_h` is the paper's Eq. 10a–10c (with
//! `A01E1` read as `A_k01 E1`, docs/model.md §10) evaluated independently, with `f0`'s
//! coefficients `A_f00 = 1/2, A_f01 = 0, B_f01 = −1/π`; and the literal Eq. 4a form
//! equals the general three-pair gear system with `s_0 = 1, f0s_0 = f0, s_1 = f1,
//! f0s_1 = f2, a_0 = E1, a_1 = E2, b = t_c E3`.

use std::f64::consts::PI;

use gearhbm_core::fixed::paper::{PaperT1, PaperT2};
use gearhbm_core::fixed::{GearInputs, Variant, solve_gear};

fn paper_case() -> PaperT1 {
    let mut p = PaperT1::ZERO;
    p.k0 = [0.6e8, 0.13e8, -0.21e8];
    p.k1 = [1.1e8, -0.17e8, 0.07e8];
    p.c0 = [310.0, 20.0, -45.0];
    p.c1 = [520.0, -33.0, 12.0];
    p.f0 = [0.5, 0.0, -1.0 / PI];
    p.f1 = [-0.24, 0.31, -0.77];
    p.f2 = [0.11, -0.29, 0.05];
    p.E1 = 0.021;
    p.E2 = -0.013;
    p.E3 = 1.7;
    p.t_c = 4.3e-3;
    p.m_e = 0.057;
    p.F_e = 1487.8;
    p
}

#[test]
fn column_0_is_eq_10a_10c() {
    let p = paper_case();
    let (ak00, ak01, bk01) = (p.k0[0], p.k0[1], p.k0[2]);
    let (ak10, ak11, bk11) = (p.k1[0], p.k1[1], p.k1[2]);
    let (af10, af11, bf11) = (p.f1[0], p.f1[1], p.f1[2]);
    let (af20, af21, bf21) = (p.f2[0], p.f2[1], p.f2[2]);
    let (e1, e2, e3, tc) = (p.E1, p.E2, p.E3, p.t_c);
    // Eq. 10a
    let kh11 = 0.5
        * (tc * ak11 * af21 * e3 + bk11 * bf11 * e2 - tc * bk01 * e3 / PI
            + 2.0 * ak00
            + 2.0 * ak10
            + ak11 * af11 * e2
            + 2.0 * ak00 * e1
            + tc * ak00 * e3
            + 2.0 * ak10 * af10 * e2
            + 2.0 * tc * ak10 * af20 * e3
            + tc * bk11 * bf21 * e3);
    // Eq. 10b (A01E1 = A_k01 E1)
    let kh21 = ak01
        + ak11
        + ak01 * e1
        + ak10 * af11 * e2
        + tc * ak10 * af21 * e3
        + ak11 * af10 * e2
        + tc * ak11 * af20 * e3
        + tc * ak01 * e3 / 2.0;
    // Eq. 10c
    let kh31 = bk11 * af10 * e2
        + bk11
        + tc * bk11 * af20 * e3
        + ak10 * bf11 * e2
        + tc * ak10 * bf21 * e3
        + bk01 * e1
        + bk01
        - tc * ak00 * e3 / PI
        + tc * bk01 * e3 / 2.0;
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    p.assemble(&mut m, &mut r);
    for (got, want) in [(m[0][0], kh11), (m[1][0], kh21), (m[2][0], kh31)] {
        assert!(
            (got - want).abs() <= 1e-13 * want.abs().max(1e8),
            "{got} vs {want}"
        );
    }
    assert_eq!(r, [p.F_e, 0.0, 0.0]);
}

#[test]
fn literal_form_equals_general_gear_system() {
    let p = paper_case();
    let mut g = GearInputs::ZERO;
    g.k[0][..3].copy_from_slice(&p.k0);
    g.k[1][..3].copy_from_slice(&p.k1);
    g.c[0][..3].copy_from_slice(&p.c0);
    g.c[1][..3].copy_from_slice(&p.c1);
    g.s[0][0] = 1.0;
    g.fs[0][..3].copy_from_slice(&p.f0);
    g.s[1][..3].copy_from_slice(&p.f1);
    g.fs[1][..3].copy_from_slice(&p.f2);
    g.a = [p.E1, p.E2, 0.0];
    g.b = p.t_c * p.E3;
    g.m_e = p.m_e;
    g.t_c = p.t_c;
    g.f_e = p.F_e;
    let sol = solve_gear(1, Variant::Truncated, &g).unwrap();
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    p.assemble(&mut m, &mut r);
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (sol.matrix[i][j] - m[i][j]).abs() <= 1e-12 * 2e8,
                "[{i}][{j}]"
            );
        }
    }
    let x = p.solve().unwrap();
    for i in 0..3 {
        assert!((x[i] - sol.delta[i]).abs() <= 1e-10 * x[0].abs());
    }
    // the N = 2 literal form builds and solves too
    let mut p2 = PaperT2::ZERO;
    p2.k0[0] = 1e8;
    p2.m_e = 0.05;
    p2.t_c = 1e-3;
    p2.F_e = 1.0;
    assert!((p2.solve().unwrap()[0] - 1e-8).abs() < 1e-20);
}
