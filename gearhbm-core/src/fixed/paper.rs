//! The paper's literal `S = 1` form of Eq. 4a (docs/model.md §3):
//! `K = k0 (1 + E1 + t_c E3 f0) + k1 (1 + E2 f1 + t_c E3 f2)`, `C` alike with `c0`, `c1`,
//! every input truncated to `N` harmonics. At `N = 1` column 0 of `K_h` is Eq. 10a–10c
//! (see `PaperT1::FORMULAS`).

macro_rules! paper {
    ($name:ident, $n:tt) => {
        crate::hbm_system! {
            /// Eq. 4a of He, Rook & Singh (2008) for `S = 1`, variant T, inputs `k0, k1, c0,
            /// c1, f0, f1, f2` truncated to `N`, constants `E1, E2, E3, t_c, m_e, F_e`.
            pub struct $name;
            N = $n;
            unknown delta;
            input k0[N], k1[N], c0[N], c1[N], f0[N], f1[N], f2[N];
            constant E1, E2, E3, t_c, m_e, F_e;
            let K = k0 * (1.0 + E1 + t_c * E3 * f0) + k1 * (1.0 + E2 * f1 + t_c * E3 * f2);
            let C = c0 * (1.0 + E1 + t_c * E3 * f0) + c1 * (1.0 + E2 * f1 + t_c * E3 * f2);
            equation m_e / (t_c * t_c) * d2(delta) + C / t_c * d(delta) + K * delta = F_e;
            text expanded;
        }
    };
}

paper!(PaperT1, 1);
paper!(PaperT2, 2);
