//! The contact correction of the harmonic balance residual (docs/model.md §11).
//!
//! The mesh force of the backlash model, `Σ_i G_i [k_i h(d) + c_i w ḋ]` (`ḋ = dd/dt`),
//! is the linear force `K d + C ḋ` of docs/model.md §3 on the drive flank; elsewhere it
//! differs from it by
//!
//! ```text
//! separated   σ_k d + σ_c ḋ               σ_k = −K,        σ_c = a C₁ − C
//! back        β_k d + β_c ḋ + K₁ b_l       β_k = K₁ − K,    β_c = C₁ − C
//! ```
//!
//! with the frictionless sums `K₁ = Σ k_i`, `C₁ = Σ c_i` (`G_i = 1` off the drive flank)
//! and `a = 1` for damping `"always"`, `0` for `"contact"`. With the indicators `χ_S`,
//! `χ_B` of the separated and back intervals, `κ = χ_S σ_k + χ_B β_k` and
//! `γ = χ_S σ_c + χ_B β_c`, the correction is
//!
//! ```text
//! κ δ + γ δ̇ − κ ε − γ ε̇ + χ_B K₁ b_l
//! ```
//!
//! so its Galerkin projection is `P[κ] Δ + Ω_f P[γ] D Δ` plus a forcing — the linear
//! operator of `hbm/` with two more Toeplitz-plus-Hankel matrices, whose coefficients
//! are the harmonics of `κ` and `γ` up to `2N`. [`CorrectionFunctions::exact`] computes them
//! exactly: `σ`, `β` are the piecewise-smooth functions of docs/model.md §4, restricted to
//! the intervals between the switching instants (the roots of `d = 0`, `d = −b_l`).
//! [`CorrectionFunctions::aft`] samples them instead (alternating frequency/time), which
//! converges only as `1/M` because `κ` and `γ` jump at the switching instants.

use alloc::vec::Vec;
use num_complex::Complex64;

use super::deflection::{ContactInterval, Deflection};
use super::{Backlash, ContactDamping, ContactState};
use crate::error::Result;
use crate::model::GearModel;
use crate::periodic::PeriodicFn;
use crate::periodic::table::FourierTable;
use crate::series::Series;

/// `σ`, `β` and their products with `ε`: the speed-independent functions of the
/// correction.
pub struct CorrectionFunctions {
    backlash: f64,
    /// Tabulated square-root pieces for one `ν` and harmonic range (see
    /// [`CorrectionFunctions::tabulate`]).
    tables: Option<Tables>,
    sep_k: PeriodicFn,
    sep_c: PeriodicFn,
    back_k: PeriodicFn,
    back_c: PeriodicFn,
    /// `K₁ b_l` (zero for `b_l = ∞`, where there is no back contact).
    back_force: PeriodicFn,
    eps: Option<EpsTerms>,
}

/// [`FourierTable`]s of the functions, in the order of [`CorrectionFunctions::all`].
struct Tables {
    nu: usize,
    h: usize,
    of: Vec<FourierTable>,
}

/// `σ_k ε`, `σ_c ε′`, `β_k ε`, `β_c ε′` (`ε′ = dε/dτ`).
#[derive(Clone, Debug, PartialEq)]
struct EpsTerms {
    sep_k: PeriodicFn,
    sep_c: PeriodicFn,
    back_k: PeriodicFn,
    back_c: PeriodicFn,
}

/// The harmonics of the correction for one solution's contact intervals.
#[derive(Clone, Debug, PartialEq)]
pub struct Correction {
    /// `κ` up to `2N`, N/m.
    pub stiffness: Series,
    /// `γ` up to `2N`, N s/m.
    pub damping: Series,
    /// `χ_B K₁ b_l − κ ε` up to `N`, N.
    pub force: Series,
    /// `−γ ε′` up to `N` (`ε′ = dε/dτ`; times `1/t_c` in the residual), N s.
    pub force_rate: Series,
    /// The switching instants `s_j` (in periods) with the jump `γ(s_j⁺) − γ(s_j⁻)`, N s/m
    /// (empty for AFT, whose residual does not move switching instants continuously).
    pub jumps: Vec<(f64, f64)>,
    /// Whether the solution leaves the drive flank at all (else the correction is zero).
    pub active: bool,
}

impl CorrectionFunctions {
    /// The functions of `model` under contact law `law`.
    pub fn new(model: &GearModel, law: &Backlash) -> Result<Self> {
        let mut k1 = PeriodicFn::constant(0.0);
        let mut c1 = PeriodicFn::constant(0.0);
        for p in &model.pairs {
            k1 = k1.add(&p.k);
            c1 = c1.add(&p.c);
        }
        let (k, c) = (&model.k_total, &model.c_total);
        let a = match law.damping {
            ContactDamping::Always => 1.0,
            ContactDamping::Contact => 0.0,
        };
        let sep_k = k.scaled(-1.0);
        let sep_c = c1.scaled(a).add(&c.scaled(-1.0));
        let back_k = k1.add(&sep_k);
        let back_c = c1.add(&c.scaled(-1.0));
        let back_force = if law.backlash.is_finite() {
            k1.scaled(law.backlash)
        } else {
            PeriodicFn::constant(0.0)
        };
        let eps = match &model.static_error {
            None => None,
            Some((e, de)) => Some(EpsTerms {
                sep_k: sep_k.mul(e)?,
                sep_c: sep_c.mul(de)?,
                back_k: back_k.mul(e)?,
                back_c: back_c.mul(de)?,
            }),
        };
        Ok(CorrectionFunctions {
            backlash: law.backlash,
            tables: None,
            sep_k,
            sep_c,
            back_k,
            back_c,
            back_force,
            eps,
        })
    }

    /// The functions, in a fixed order (the ε products last when present).
    fn all(&self) -> Vec<&PeriodicFn> {
        let mut v = alloc::vec![
            &self.sep_k,
            &self.sep_c,
            &self.back_k,
            &self.back_c,
            &self.back_force
        ];
        if let Some(e) = &self.eps {
            v.extend([&e.sep_k, &e.sep_c, &e.back_k, &e.back_c]);
        }
        v
    }

    /// Tabulates the functions' square-root pieces for the period of `nu` mesh cycles and
    /// harmonics `0..=h` (see [`FourierTable`]); [`CorrectionFunctions::exact`] then
    /// uses the tables when they cover its order. Memory: about `16 (h + 1)` bytes per
    /// quadrature panel, `ω_h/8` panels per unit of `τ` and square-root term.
    pub fn tabulate(&mut self, nu: usize, h: usize) {
        let all = self.all();
        // one table per function, each the same whichever thread builds it
        #[cfg(feature = "std")]
        let of = {
            use rayon::prelude::*;
            all.into_par_iter()
                .map(|f| FourierTable::new(f, nu, h))
                .collect()
        };
        #[cfg(not(feature = "std"))]
        let of = all
            .into_iter()
            .map(|f| FourierTable::new(f, nu, h))
            .collect();
        self.tables = Some(Tables { nu, h, of });
    }

    /// The bytes [`CorrectionFunctions::tabulate`] would take for `nu` and `h`.
    pub fn table_bytes(&self, nu: usize, h: usize) -> usize {
        self.all()
            .into_iter()
            .map(|f| FourierTable::bytes(f, nu, h))
            .fold(0, usize::saturating_add)
    }

    /// [`CorrectionFunctions::tabulate`] for the harmonics of order `N = max_order`
    /// (`h = 2N`), `N` halved until the tables take at most `budget` bytes; returns the
    /// `h` tabulated (0: none; every order is then integrated afresh, as are the orders
    /// above the tables).
    pub fn tabulate_within(&mut self, nu: usize, max_order: usize, budget: usize) -> usize {
        let mut n = max_order;
        while n > 0 && self.table_bytes(nu, 2 * n) > budget {
            n /= 2;
        }
        if n > 0 {
            self.tabulate(nu, 2 * n);
        }
        2 * n
    }

    /// The highest harmonic of the tables, if tabulated.
    pub fn tabulated_harmonics(&self) -> Option<usize> {
        self.tables.as_ref().map(|t| t.h)
    }

    /// Adds the restricted coefficients of function `index` of [`CorrectionFunctions::all`].
    fn restricted(&self, index: usize, nu: usize, intervals: &[(f64, f64)], acc: &mut [Complex64]) {
        match &self.tables {
            Some(t) if t.nu == nu && acc.len() <= t.h + 1 => t.of[index].accumulate(intervals, acc),
            _ => self.all()[index].accumulate_restricted(nu, intervals, acc),
        }
    }

    /// Total backlash `b_l`, m.
    pub fn backlash(&self) -> f64 {
        self.backlash
    }

    /// `γ` of a state at mesh time `τ` (the mean of the one-sided limits at a knot).
    fn damping_of(&self, state: ContactState, tau: f64) -> f64 {
        match state {
            ContactState::Drive => 0.0,
            ContactState::Separated => self.sep_c.eval_mid(tau),
            ContactState::Back => self.back_c.eval_mid(tau),
        }
    }

    /// Exact harmonics (order `n`, period of `ν` mesh cycles) for the contact
    /// `intervals` of a solution (closed form on polynomial pieces, Gauss–Legendre on
    /// the square-root pieces of the damping, as docs/model.md §4).
    pub fn exact(&self, intervals: &[ContactInterval], nu: usize, n: usize) -> Correction {
        let pick = |state: ContactState| -> Vec<(f64, f64)> {
            intervals
                .iter()
                .filter(|i| i.state == state)
                .map(|i| (i.start, i.end))
                .collect()
        };
        let sep = pick(ContactState::Separated);
        let back = pick(ContactState::Back);
        let active = !(sep.is_empty() && back.is_empty());
        let zero2 = || alloc::vec![Complex64::new(0.0, 0.0); 2 * n + 1];
        let zero1 = || alloc::vec![Complex64::new(0.0, 0.0); n + 1];
        let (mut k, mut c, mut f, mut fr) = (zero2(), zero2(), zero1(), zero1());
        if !sep.is_empty() {
            self.restricted(0, nu, &sep, &mut k);
            self.restricted(1, nu, &sep, &mut c);
        }
        if !back.is_empty() {
            self.restricted(2, nu, &back, &mut k);
            self.restricted(3, nu, &back, &mut c);
            self.restricted(4, nu, &back, &mut f);
        }
        if self.eps.is_some() {
            let mut ke = zero1();
            let mut ce = zero1();
            if !sep.is_empty() {
                self.restricted(5, nu, &sep, &mut ke);
                self.restricted(6, nu, &sep, &mut ce);
            }
            if !back.is_empty() {
                self.restricted(7, nu, &back, &mut ke);
                self.restricted(8, nu, &back, &mut ce);
            }
            for (fi, x) in f.iter_mut().zip(&ke) {
                *fi -= x;
            }
            for (fi, x) in fr.iter_mut().zip(&ce) {
                *fi -= x;
            }
        }
        let mut jumps = Vec::new();
        let m = intervals.len();
        for j in 0..m {
            let (prev, next) = (intervals[(j + m - 1) % m], intervals[j]);
            if prev.state == next.state {
                continue;
            }
            let tau = crate::periodic::wrap(nu as f64 * next.start);
            let jump = self.damping_of(next.state, tau) - self.damping_of(prev.state, tau);
            jumps.push((next.start, jump));
        }
        Correction {
            stiffness: Series::from_complex(&k),
            damping: Series::from_complex(&c),
            force: Series::from_complex(&f),
            force_rate: Series::from_complex(&fr),
            jumps,
            active,
        }
    }

    /// Harmonics by alternating frequency/time: the states and the functions sampled at
    /// `s_j = j/m`, `j = 0..m` (functions at the mean of their one-sided limits on a
    /// knot), then the discrete Fourier transform (aliasing included, as collocation).
    pub fn aft(&self, deflection: &Deflection<'_>, nu: usize, n: usize, m: usize) -> Correction {
        let law = Backlash {
            backlash: self.backlash,
            damping: ContactDamping::Contact,
        };
        let zero2 = || alloc::vec![Complex64::new(0.0, 0.0); 2 * n + 1];
        let zero1 = || alloc::vec![Complex64::new(0.0, 0.0); n + 1];
        let (mut k, mut c, mut f, mut fr) = (zero2(), zero2(), zero1(), zero1());
        let mut active = false;
        let inv_m = 1.0 / m as f64;
        for j in 0..m {
            let s = j as f64 * inv_m;
            let state = law.state(deflection.eval(s));
            let tau = ((nu * j) % m) as f64 * inv_m;
            let (kv, cv, fv, frv) = match state {
                ContactState::Drive => continue,
                ContactState::Separated => {
                    let (ke, ce) = self.eps.as_ref().map_or((0.0, 0.0), |e| {
                        (e.sep_k.eval_mid(tau), e.sep_c.eval_mid(tau))
                    });
                    (self.sep_k.eval_mid(tau), self.sep_c.eval_mid(tau), -ke, -ce)
                }
                ContactState::Back => {
                    let (ke, ce) = self.eps.as_ref().map_or((0.0, 0.0), |e| {
                        (e.back_k.eval_mid(tau), e.back_c.eval_mid(tau))
                    });
                    (
                        self.back_k.eval_mid(tau),
                        self.back_c.eval_mid(tau),
                        self.back_force.eval_mid(tau) - ke,
                        -ce,
                    )
                }
            };
            active = true;
            // e^{−2πi q s_j}, q = 0..=2n, by repeated multiplication
            let step = Complex64::from_polar(1.0, -core::f64::consts::TAU * s);
            let mut z = Complex64::new(inv_m, 0.0);
            for q in 0..=2 * n {
                k[q] += z * kv;
                c[q] += z * cv;
                if q <= n {
                    f[q] += z * fv;
                    fr[q] += z * frv;
                }
                z *= step;
            }
        }
        Correction {
            stiffness: Series::from_complex(&k),
            damping: Series::from_complex(&c),
            force: Series::from_complex(&f),
            force_rate: Series::from_complex(&fr),
            jumps: Vec::new(),
            active,
        }
    }
}
