//! The outputs of a sweep as functionals affine in the fundamental `w` (docs/model.md §8):
//! the DTE harmonics, and per tooth pair the dynamic mesh load
//! `N_i = k_i (δ − ε) + (c_i/t_c)(δ′ − ε′)` and the friction force `F_fi = μ s_i N_i`,
//! with the exact products `k_i`, `c_i`, `s_i k_i`, `s_i c_i` as in [`crate::loads`].
//!
//! With `δ′/t_c = w dδ/dϑ` (ϑ = w t) and `1/t_c = ν w/(2π)`, harmonic `q ≤ H` of
//! `f δ + (g/t_c) δ′ − f ε − g ε′/t_c` is row `q` of
//! `P_H[f] Δ + w P_H[g] D Δ − P₀[f ε] − (ν w/2π) P₀[g ε′]`, with `P_H[X]` the first
//! `2H+1` rows of the projection of docs/model.md §5.

use alloc::vec::Vec;
use nalgebra::DVector;

use super::pencil::Functional;
use crate::error::Result;
use crate::hbm::galerkin::theta_coef;
use crate::hbm::projection::{multiplication_rows, projection_vector, times_derivative};
use crate::model::GearModel;
use crate::periodic::PeriodicFn;
use crate::series::Series;

/// Which outputs, in ϑ-harmonics `0..=harmonics`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputSpec {
    /// Harmonics `H` of every output; `δ` of order `N` gets `min(H, N)` (it has no more).
    pub harmonics: usize,
    /// Whether the mesh loads and friction forces are included.
    pub loads: bool,
}

/// The layout of the stacked output rows at order `N`: `Δ` (`2 min(H, N) + 1` rows), then
/// per pair its load, then per pair its friction force (`2H+1` rows each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// The spec.
    pub spec: OutputSpec,
    /// Tooth pairs.
    pub pairs: usize,
}

impl Layout {
    /// Rows of one load or friction series.
    pub fn block(&self) -> usize {
        2 * self.spec.harmonics + 1
    }

    /// Rows of `δ` at order `order`.
    pub fn dte_rows(&self, order: usize) -> usize {
        2 * self.spec.harmonics.min(order) + 1
    }

    /// Number of series: `Δ`, and with loads `2 × pairs` more.
    pub fn series(&self) -> usize {
        if self.spec.loads {
            1 + 2 * self.pairs
        } else {
            1
        }
    }

    /// The rows of series `j` at order `order`.
    pub fn series_rows(&self, order: usize, j: usize) -> core::ops::Range<usize> {
        let d = self.dte_rows(order);
        if j == 0 {
            0..d
        } else {
            let b = self.block();
            d + (j - 1) * b..d + j * b
        }
    }

    /// Series `j` of the stacked rows `v` of order `order`.
    pub fn series_at(&self, order: usize, v: &[f64], j: usize) -> Series {
        Series::from_slice(&v[self.series_rows(order, j)])
    }

    /// `(1 + f) top − f low` of the stacked rows of two orders (`low`'s `δ` zero-padded
    /// to `top`'s harmonics): the Richardson extrapolation of every output at once.
    pub fn extrapolate(
        &self,
        (top_order, top): (usize, &[f64]),
        (low_order, low): (usize, &[f64]),
        f: f64,
    ) -> Vec<f64> {
        let mut out: Vec<f64> = top.iter().map(|x| (1.0 + f) * x).collect();
        for j in 0..self.series() {
            let (t, l) = (
                self.series_rows(top_order, j),
                self.series_rows(low_order, j),
            );
            for (o, y) in out[t].iter_mut().zip(&low[l]) {
                *o -= f * y;
            }
        }
        out
    }
}

/// `P_H[f] + w P_H[g] D` and the constants `−P₀[f ε] − (ν w/2π) P₀[g ε′]`, times `scale`,
/// for the functions `(f, g)` that multiply `δ` and `δ′/t_c` in a force.
fn force(
    (f, g): (&PeriodicFn, &PeriodicFn),
    eps: Option<&(PeriodicFn, PeriodicFn)>,
    h: usize,
    order: usize,
    nu: usize,
    scale: f64,
) -> Result<Functional> {
    let mesh = (h + order).div_ceil(nu);
    let fk = f.fourier(mesh);
    let fc = g.fourier(mesh);
    let g0 = multiplication_rows(h, order, &|q| theta_coef(&fk, q, nu)) * scale;
    let g1 = times_derivative(&multiplication_rows(h, order, &|q| theta_coef(&fc, q, nu))) * scale;
    let (c0, c1) = match eps {
        None => (DVector::zeros(2 * h + 1), DVector::zeros(2 * h + 1)),
        Some((e, de)) => {
            let ke = f.mul(e)?.fourier(h.div_ceil(nu));
            let cd = g.mul(de)?.fourier(h.div_ceil(nu));
            let rate = nu as f64 / core::f64::consts::TAU;
            (
                projection_vector(h, &|q| theta_coef(&ke, q, nu)) * -scale,
                projection_vector(h, &|q| theta_coef(&cd, q, nu)) * (-scale * rate),
            )
        }
    };
    Ok(Functional { g0, g1, c0, c1 })
}

/// The stacked functional of `layout` for `Δ` of order `order`, subharmonic `nu`.
pub fn functional(
    model: &GearModel,
    layout: &Layout,
    order: usize,
    nu: usize,
) -> Result<Functional> {
    let h = layout.spec.harmonics;
    let mut f = Functional::unknowns(layout.dte_rows(order), order);
    if layout.spec.loads {
        let eps = model.static_error.as_ref();
        let mut friction = Vec::new();
        for p in &model.pairs {
            let load = force((&p.k, &p.c), eps, h, order, nu, 1.0)?;
            f = f.stack(&load);
            let sk = p.s.mul(&p.k)?;
            let sc = p.s.mul(&p.c)?;
            friction.push(force(
                (&sk, &sc),
                eps,
                h,
                order,
                nu,
                model.input.friction_coefficient,
            )?);
        }
        for fr in &friction {
            f = f.stack(fr);
        }
    }
    Ok(f)
}

/// The rows of `Δ` that the automatic order compares: mesh orders `0..=4`, i.e.
/// ϑ-harmonics `0..=4ν`, clipped to the order.
pub fn estimate_functional(order: usize, nu: usize) -> Functional {
    let h = (crate::hbm::auto::COMPARED_ORDERS * nu).min(order);
    Functional::unknowns(2 * h + 1, order)
}
