//! Glue from the gear model to the fixed-order generated solvers ([`crate::fixed`]):
//! the exact Fourier series of every input, computed at run time.

use alloc::format;

use crate::error::{Error, Result};
use crate::fixed::{self, FixedError, GearInputs, MAX_ORDER, MAX_PAIRS, PreparedGear, SERIES_LEN};
use crate::hbm::{HarmonicSystem, Variant};
use crate::model::GearModel;
use crate::periodic::PeriodicFn;
use crate::series::Series;

fn fill(dst: &mut [f64; SERIES_LEN], s: &Series) {
    for (d, v) in dst.iter_mut().zip(s.to_vec()) {
        *d = v;
    }
}

fn series(f: &PeriodicFn) -> Series {
    f.fourier(2 * MAX_ORDER)
}

/// The inputs of the fixed solver for `model` (every series to `2·MAX_ORDER` harmonics;
/// each generated solver reads the harmonics its variant needs). Refuses orders that are
/// not built in, more than [`MAX_PAIRS`] tooth pairs, and `ν ≠ 1`.
pub fn gear_inputs(
    model: &GearModel,
    variant: Variant,
    order: usize,
    nu: usize,
) -> Result<GearInputs> {
    if !fixed::BUILT_IN_ORDERS.contains(&order) {
        return Err(to_error(FixedError::UnsupportedOrder { order }));
    }
    if nu != 1 {
        return Err(Error::invalid(
            "solver.subharmonic",
            "method \"fixed\" is generated for subharmonic = 1 only; use galerkin or collocation",
        ));
    }
    if model.pairs.len() > MAX_PAIRS {
        return Err(Error::invalid(
            "solver.method",
            format!(
                "method \"fixed\" is generated for at most {MAX_PAIRS} tooth pairs (contact ratio below 3); this pair has {}",
                model.pairs.len()
            ),
        ));
    }
    let mut g = GearInputs::ZERO;
    for (i, p) in model.pairs.iter().enumerate() {
        fill(&mut g.k[i], &series(&p.k));
        fill(&mut g.c[i], &series(&p.c));
        match variant {
            Variant::Truncated => {
                fill(&mut g.s[i], &series(&p.s));
                fill(&mut g.fs[i], &series(&p.f0s));
            }
            Variant::Exact => {
                fill(&mut g.sk[i], &series(&p.s.mul(&p.k)?));
                fill(&mut g.fsk[i], &series(&p.f0s.mul(&p.k)?));
                fill(&mut g.sc[i], &series(&p.s.mul(&p.c)?));
                fill(&mut g.fsc[i], &series(&p.f0s.mul(&p.c)?));
            }
        }
        g.a[i] = p.a;
    }
    if let Some((e, de)) = &model.static_error {
        match variant {
            Variant::Truncated => {
                fill(&mut g.eps, &series(e));
                fill(&mut g.deps, &series(de));
            }
            Variant::Exact => {
                if let Some((ke, cde)) = &model.static_forcing {
                    fill(&mut g.qk, &ke.fourier(order));
                    fill(&mut g.qc, &cde.fourier(order));
                }
            }
        }
    }
    g.b = model.b;
    g.m_e = model.m_e;
    g.f_e = model.f_e;
    Ok(g)
}

/// [`gear_inputs`] with the speed-independent work of the generated solver done
/// ([`fixed::prepare_gear`]): per speed only the scaled sum of `K_h`'s parts and the LU
/// remain.
pub fn prepare(
    model: &GearModel,
    variant: Variant,
    order: usize,
    nu: usize,
) -> Result<PreparedGear> {
    fixed::prepare_gear(order, variant, &gear_inputs(model, variant, order, nu)?).map_err(to_error)
}

/// Solves the prepared system at mesh period `t_c` (s); returns `K_h` with its
/// right-hand side and `δ`.
pub fn solve(prepared: &PreparedGear, t_c: f64) -> Result<(HarmonicSystem, Series)> {
    let sol = prepared.solve(t_c).map_err(to_error)?;
    let d = sol.dim;
    let matrix = nalgebra::DMatrix::from_fn(d, d, |r, c| sol.matrix[r][c]);
    let rhs = nalgebra::DVector::from_column_slice(sol.rhs());
    Ok((
        HarmonicSystem {
            order: prepared.order(),
            subharmonic: 1,
            matrix,
            rhs,
        },
        Series::from_slice(sol.delta()),
    ))
}

/// `δ` alone at mesh period `t_c` (what a sweep needs): no copy of `K_h`.
pub fn solve_dte(prepared: &PreparedGear, t_c: f64) -> Result<Series> {
    let mut delta = [0.0; fixed::MAX_DIM];
    let d = prepared.solve_into(t_c, &mut delta).map_err(to_error)?;
    Ok(Series::from_slice(&delta[..d]))
}

fn to_error(e: FixedError) -> Error {
    match e {
        FixedError::UnsupportedOrder { .. } => Error::invalid("solver.order", format!("{e}")),
        FixedError::Singular(s) => Error::Singular {
            what: "K_h (fixed)".into(),
            rcond: s.rcond,
        },
    }
}
