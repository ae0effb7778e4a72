//! Galerkin harmonic balance (docs/model.md §5): `K_h` from the Fourier series of the
//! coefficients, in variant E (exact) or T (truncated factors).

use super::operator::{Coefficients, HarmonicOperator};
use super::options::Variant;
use crate::error::Result;
use crate::model::GearModel;
use crate::series::Series;

/// The coefficient series that define a Galerkin system, in mesh harmonics.
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientSeries {
    /// `K(τ)` up to `2N`.
    pub k: Series,
    /// `C(τ)` up to `2N`.
    pub c: Series,
    /// `K ε` up to `N` (zero without a static error).
    pub k_eps: Series,
    /// `C ε′` up to `N` (zero without a static error).
    pub c_deps: Series,
}

impl CoefficientSeries {
    /// The series to mesh harmonic `h` (for order `N` and subharmonic `ν` the caller passes
    /// `h = ⌊N/ν⌋`) in the given variant.
    ///
    /// - E: exact coefficients of `K`, `C`, `K ε`, `C ε′` (closed form and quadrature).
    /// - T: `K_T = Σ_i k_i^{(h)} (1 + a_i s_i^{(h)} + b (f0 s_i)^{(h)})` with every factor
    ///   truncated to `h` harmonics and the product kept to `2h`; `C_T` alike; `K_T ε^{(h)}`
    ///   and `C_T (ε^{(h)})′`.
    pub fn new(model: &GearModel, variant: Variant, h: usize) -> Result<Self> {
        match variant {
            Variant::Exact => {
                let (k_eps, c_deps) = match &model.static_forcing {
                    None => (Series::zeros(h), Series::zeros(h)),
                    Some((ke, cde)) => (ke.fourier(h), cde.fourier(h)),
                };
                Ok(CoefficientSeries {
                    k: model.k_total.fourier(2 * h),
                    c: model.c_total.fourier(2 * h),
                    k_eps,
                    c_deps,
                })
            }
            Variant::Truncated => {
                let mut k = Series::zeros(2 * h);
                let mut c = Series::zeros(2 * h);
                for p in &model.pairs {
                    let g = Series::constant(1.0, h)
                        .add_scaled(p.a, &p.s.fourier(h))
                        .add_scaled(model.b, &p.f0s.fourier(h));
                    k = k.add_scaled(1.0, &p.k.fourier(h).product(&g, 2 * h));
                    c = c.add_scaled(1.0, &p.c.fourier(h).product(&g, 2 * h));
                }
                let (k_eps, c_deps) = match &model.static_error {
                    None => (Series::zeros(h), Series::zeros(h)),
                    Some((e, _)) => {
                        let eh = e.fourier(h);
                        (k.product(&eh, h), c.product(&eh.derivative(), h))
                    }
                };
                Ok(CoefficientSeries {
                    k,
                    c,
                    k_eps,
                    c_deps,
                })
            }
        }
    }

    /// The Galerkin operator of order `order` (ϑ-harmonics) with subharmonic index `nu`:
    /// ϑ-harmonic `q` of a coefficient is its mesh harmonic `q/ν` when `ν | q`, else 0.
    pub fn operator(&self, model: &GearModel, order: usize, nu: usize) -> HarmonicOperator {
        let sub = |s: &Series| {
            let s = s.clone();
            move |q: usize| theta_coef(&s, q, nu)
        };
        HarmonicOperator::new(
            order,
            nu,
            model.m_e,
            model.f_e,
            &Coefficients {
                k: &sub(&self.k),
                c: &sub(&self.c),
                k_eps: &sub(&self.k_eps),
                c_deps: &sub(&self.c_deps),
            },
        )
    }
}

/// ϑ-harmonic `q` of a series given in mesh harmonics, for subharmonic index `nu`: its
/// mesh harmonic `q/ν` when `ν | q`, else zero.
pub fn theta_coef(s: &Series, q: usize, nu: usize) -> (f64, f64) {
    if q.is_multiple_of(nu) {
        s.coef(q / nu)
    } else {
        (0.0, 0.0)
    }
}

/// The Galerkin operator of order `order` with subharmonic index `nu`.
pub fn galerkin_operator(
    model: &GearModel,
    variant: Variant,
    order: usize,
    nu: usize,
) -> Result<HarmonicOperator> {
    let h = order / nu;
    Ok(CoefficientSeries::new(model, variant, h)?.operator(model, order, nu))
}
