//! What a solver returns for one speed.

use alloc::vec::Vec;
use num_complex::Complex64;

use crate::error::{Error, Result};
use crate::hbm::{Method, Variant};
use crate::series::Series;
use crate::time::OrbitNodes;
use alloc::sync::Arc;

/// How far above 1 the largest Floquet multiplier of the linear model may lie and still
/// count as stable: an undamped equation's multipliers lie on the unit circle (the
/// response stays bounded), which round-off puts a few 1e-15 on either side of it.
pub const NEUTRAL: f64 = 1e-9;

/// Floquet stability of the periodic response (docs/model.md §7).
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// Eigenvalues of the monodromy matrix over one mesh period.
    pub multipliers: Vec<Complex64>,
    /// Largest modulus.
    pub max_multiplier: f64,
    /// Linear model: `max_multiplier ≤ 1 + NEUTRAL` ([`Stability::linear`]); backlash
    /// model: `max_multiplier < 1`. A disturbance does not grow (decays where the
    /// largest multiplier is below 1) and the periodic response is the one observed.
    pub stable: bool,
}

impl Stability {
    /// The linear model's verdict from its multipliers: stable where
    /// `max_multiplier ≤ 1 + NEUTRAL`, so that an undamped equation outside its
    /// instability tongues is stable (neutrally, its multipliers on the unit circle)
    /// whichever side of 1 round-off puts them, by every method alike.
    pub fn linear(multipliers: Vec<Complex64>, max_multiplier: f64) -> Self {
        Stability {
            stable: max_multiplier <= 1.0 + NEUTRAL,
            multipliers,
            max_multiplier,
        }
    }
}

/// The periodic response at one pinion speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Mesh period `t_c`, s.
    pub mesh_period: f64,
    /// Method used.
    pub method: Method,
    /// Coefficient variant (fixed, galerkin), else `None`.
    pub variant: Option<Variant>,
    /// Harmonic order `N` (number of harmonics reported).
    pub order: usize,
    /// Subharmonic index `ν`: harmonic `q` has frequency `q / (ν t_c)`.
    pub subharmonic: usize,
    /// Dynamic transmission error `δ` in m: mean and harmonics of `1/(ν t_c)`.
    pub dte: Series,
    /// Automatic order: the error estimate (else `None`).
    pub error_estimate: Option<f64>,
    /// Automatic order: whether it converged (else `None`).
    pub converged: Option<bool>,
    /// Floquet stability, when computed.
    pub stability: Option<Stability>,
    /// Method `time` (from [`crate::solver::Solver::solve_with_contact`], or
    /// [`crate::contact::shooting::BacklashReference::orbit_nodes`] under the backlash
    /// law): the orbit at the integrator's quadrature nodes, `δ` (m) and `δ′ = dδ/dτ` (m)
    /// at each, over one mesh period (the linear orbit) or the orbit's `ν` periods
    /// ([`OrbitNodes::periods`]). The loads are integrated on it
    /// ([`crate::loads::forces_on_orbit`]): products with `dte`, which holds only `N`
    /// harmonics of `δ`, would miss those above `N`, and at low speed the sum of the
    /// pairs' loads is a small difference of large ones (its harmonics were off by 50 %
    /// at `N = 32` on a generated pair at 484 rpm). `None` for the other methods, and
    /// once a [`crate::response::Responder`] has used it.
    pub orbit: Option<Arc<OrbitNodes>>,
}

impl Solution {
    /// Mesh frequency `1/t_c`, Hz.
    pub fn mesh_frequency(&self) -> f64 {
        1.0 / self.mesh_period
    }

    /// Fundamental frequency `1/(ν t_c)`, Hz.
    pub fn fundamental(&self) -> f64 {
        1.0 / (self.subharmonic as f64 * self.mesh_period)
    }
}

/// `Err(Error::Overflow)` naming `quantity` when a series has a non-finite coefficient.
pub(crate) fn check_series(quantity: &str, s: &Series, reason: &str) -> Result<()> {
    check_series_named(|| quantity.into(), s, reason)
}

/// [`check_series`] with the quantity's name made only when it is reported (a sweep
/// checks every series of every response, and formatting the per-pair names up front was
/// a tenth of its allocations).
pub(crate) fn check_series_named(
    quantity: impl FnOnce() -> alloc::string::String,
    s: &Series,
    reason: &str,
) -> Result<()> {
    if s.is_finite() {
        Ok(())
    } else {
        Err(Error::Overflow {
            quantity: quantity(),
            reason: reason.into(),
        })
    }
}

impl Solution {
    /// `Err(Error::Overflow)` when the DTE, the error estimate or the Floquet multipliers
    /// are not finite. With every input inside the ranges of [`crate::limits`] this
    /// happens only where a method without a condition check (the fixed formulas) meets
    /// a (nearly) singular `K_h`.
    pub fn check_finite(&self) -> Result<()> {
        check_series(
            "dte",
            &self.dte,
            "the harmonic balance solution overflowed: K_h is singular or nearly so at this speed (an undamped resonance, or friction and stiffness that make K(τ) vanish); method = \"galerkin\" checks the condition number and says so",
        )?;
        if self.error_estimate.is_some_and(|e| !e.is_finite()) {
            return Err(Error::Overflow {
                quantity: "error_estimate".into(),
                reason: "the automatic order's estimate overflowed (the DTE of the highest order is zero or not finite); give an explicit order".into(),
            });
        }
        if let Some(st) = &self.stability
            && (!st.max_multiplier.is_finite()
                || st
                    .multipliers
                    .iter()
                    .any(|z| !(z.re.is_finite() && z.im.is_finite())))
        {
            return Err(Error::Overflow {
                quantity: "max_floquet_multiplier".into(),
                reason: "the monodromy matrix overflowed over one mesh period (a violently unstable system: friction or stiffness far outside what gear pairs have)".into(),
            });
        }
        Ok(())
    }
}
