//! The gear equation through `hbm_system!`, per order and variant (see the parent module).

use super::{GearInputs, head};

macro_rules! gear_t {
    ($name:ident, $n:tt) => {
        crate::hbm_system! {
            /// Variant T (truncated factors, the paper's direct method) of the gear
            /// equation for up to three tooth pairs:
            /// `(m_e/t_c²) δ″ + (1/t_c) C δ′ + K δ = F_e + K ε + C ε′/t_c` with
            /// `K = Σ_i k_i (1 + a_i s_i + b f0s_i)`, `C = Σ_i c_i (1 + a_i s_i + b f0s_i)`.
            pub struct $name;
            N = $n;
            unknown delta;
            input k0[N], k1[N], k2[N], c0[N], c1[N], c2[N];
            input s0[N], s1[N], s2[N], fs0[N], fs1[N], fs2[N];
            input eps[N], deps[N];
            constant a0, a1, a2, b, m_e, F_e;
            parameter t_c;
            let K = k0 * (1.0 + a0 * s0 + b * fs0) + k1 * (1.0 + a1 * s1 + b * fs1)
                + k2 * (1.0 + a2 * s2 + b * fs2);
            let C = c0 * (1.0 + a0 * s0 + b * fs0) + c1 * (1.0 + a1 * s1 + b * fs1)
                + c2 * (1.0 + a2 * s2 + b * fs2);
            equation m_e / (t_c * t_c) * d2(delta) + C / t_c * d(delta) + K * delta
                = F_e + K * eps + C * deps / t_c;
        }

        impl $name {
            /// Truncate [`GearInputs`] to this order (variant T).
            pub fn from_inputs(i: &GearInputs) -> Self {
                Self {
                    k0: head(&i.k[0]),
                    k1: head(&i.k[1]),
                    k2: head(&i.k[2]),
                    c0: head(&i.c[0]),
                    c1: head(&i.c[1]),
                    c2: head(&i.c[2]),
                    s0: head(&i.s[0]),
                    s1: head(&i.s[1]),
                    s2: head(&i.s[2]),
                    fs0: head(&i.fs[0]),
                    fs1: head(&i.fs[1]),
                    fs2: head(&i.fs[2]),
                    eps: head(&i.eps),
                    deps: head(&i.deps),
                    a0: i.a[0],
                    a1: i.a[1],
                    a2: i.a[2],
                    b: i.b,
                    m_e: i.m_e,
                    t_c: i.t_c,
                    F_e: i.f_e,
                }
            }
        }
    };
}

macro_rules! gear_e {
    ($name:ident, $n:tt) => {
        crate::hbm_system! {
            /// Variant E (exact grouping, docs/model.md §5) of the gear equation for up to three
            /// tooth pairs: `(m_e/t_c²) δ″ + (1/t_c) C δ′ + K δ = F_e + q` with
            /// `K = Σ_i [k_i + a_i (s_i k_i) + b (f0 s_i k_i)]`, `C` alike, each product an
            /// input with its exact coefficients up to `2N`, and `K ε`, `C ε′` exact
            /// (`qk`, `qc`; the forcing is `qk + qc/t_c`).
            pub struct $name;
            N = $n;
            unknown delta;
            input k0[2*N], k1[2*N], k2[2*N], sk0[2*N], sk1[2*N], sk2[2*N];
            input fsk0[2*N], fsk1[2*N], fsk2[2*N];
            input c0[2*N], c1[2*N], c2[2*N], sc0[2*N], sc1[2*N], sc2[2*N];
            input fsc0[2*N], fsc1[2*N], fsc2[2*N];
            input qk[N], qc[N];
            constant a0, a1, a2, b, m_e, F_e;
            parameter t_c;
            let K = k0 + a0 * sk0 + b * fsk0 + k1 + a1 * sk1 + b * fsk1 + k2 + a2 * sk2 + b * fsk2;
            let C = c0 + a0 * sc0 + b * fsc0 + c1 + a1 * sc1 + b * fsc1 + c2 + a2 * sc2 + b * fsc2;
            equation m_e / (t_c * t_c) * d2(delta) + C / t_c * d(delta) + K * delta = F_e + qk + qc / t_c;
        }

        impl $name {
            /// Take the exact products of [`GearInputs`] up to `2N` (variant E).
            pub fn from_inputs(i: &GearInputs) -> Self {
                Self {
                    k0: head(&i.k[0]),
                    k1: head(&i.k[1]),
                    k2: head(&i.k[2]),
                    sk0: head(&i.sk[0]),
                    sk1: head(&i.sk[1]),
                    sk2: head(&i.sk[2]),
                    fsk0: head(&i.fsk[0]),
                    fsk1: head(&i.fsk[1]),
                    fsk2: head(&i.fsk[2]),
                    c0: head(&i.c[0]),
                    c1: head(&i.c[1]),
                    c2: head(&i.c[2]),
                    sc0: head(&i.sc[0]),
                    sc1: head(&i.sc[1]),
                    sc2: head(&i.sc[2]),
                    fsc0: head(&i.fsc[0]),
                    fsc1: head(&i.fsc[1]),
                    fsc2: head(&i.fsc[2]),
                    qk: head(&i.qk),
                    qc: head(&i.qc),
                    a0: i.a[0],
                    a1: i.a[1],
                    a2: i.a[2],
                    b: i.b,
                    m_e: i.m_e,
                    t_c: i.t_c,
                    F_e: i.f_e,
                }
            }
        }
    };
}

gear_t!(GearT1, 1);
gear_t!(GearT2, 2);
gear_t!(GearT3, 3);
gear_t!(GearT4, 4);
gear_t!(GearT5, 5);
gear_t!(GearT6, 6);
gear_t!(GearT7, 7);
gear_t!(GearT8, 8);
gear_e!(GearE1, 1);
gear_e!(GearE2, 2);
gear_e!(GearE3, 3);
gear_e!(GearE4, 4);
gear_e!(GearE5, 5);
gear_e!(GearE6, 6);
gear_e!(GearE7, 7);
gear_e!(GearE8, 8);
