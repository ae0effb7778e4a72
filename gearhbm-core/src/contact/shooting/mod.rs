//! The time-domain reference of the backlash model (docs/model.md §11, §7): periodic
//! orbits by shooting with the contact switches located as events, their monodromy with
//! saltation matrices and Floquet multipliers, and a shooting continuation in speed.
//!
//! State `x = (δ, δ′)` in `τ = t/t_c`. Within one contact state the equation is linear
//! and periodic ([`BacklashSystem`]):
//!
//! ```text
//! drive      (m_e/t_c²) δ″ + Σ g_i (k_i d + c_i d′/t_c) = F_e            d > 0
//! separated  (m_e/t_c²) δ″ + w Σ c_i d′/t_c = F_e                        −b_l < d ≤ 0
//! back       (m_e/t_c²) δ″ + Σ (k_i (d + b_l) + c_i d′/t_c) = F_e        d ≤ −b_l
//! ```
//!
//! with `d = δ − ε(τ)` and `w = 1` for `damping = "always"`, else 0. Each state is
//! integrated with the Gauss–Legendre collocation of [`crate::time`] (order 16 by
//! default) between the coefficient breakpoints; the switches `d = 0` and `d = −b_l` are
//! events of [`crate::time::switched`], located to round-off, where the step restarts.
//! Where the damping force jumps at a switch (contact damping, or friction on the drive
//! flank), the monodromy gets the saltation matrix `S = I + (f⁺ − f⁻) nᵀ/(nᵀf⁻ − ε′)`,
//! `n = (1, 0)`; with a static error the surface `δ = ε(τ)` moves, hence the `−ε′`.
//!
//! Newton on `x(ν) − x(0) = 0` with the Jacobian `Φ − I` gives orbits of period `ν`
//! mesh cycles, stable or not; their Floquet multipliers are the eigenvalues of `Φ`.
//! Where `d > 0` on the whole orbit there is no event and the result is the linear
//! shooting reference of [`crate::reference::SdofSystem`] to round-off.

mod attractors;
#[cfg(all(test, feature = "std"))]
mod census_tests;
mod continuation;
mod orbit;
mod settle;
mod system;
#[cfg(test)]
mod tests;

pub use attractors::{Attractor, Census, CensusOptions, MAX_CENSUS_PERIOD, Outcome, StartGrid};
pub use continuation::{
    ShootingBranch, ShootingContinuationOptions, ShootingPoint, SpecialPoint, SpecialPointKind,
};
pub use orbit::{ContactFlow, ContactOrbit, ContactSwitch, OrbitGuess};
pub use settle::MAX_SETTLE_CYCLES;
pub use system::BacklashSystem;

use alloc::vec::Vec;

use crate::contact::Backlash;
use crate::error::Result;
use crate::model::{GearModel, check_speed};
use crate::periodic::PeriodicFn;
use crate::reference::SdofSystem;
use crate::time::switched::{Engine, OrbitOptions};
use crate::time::{Floquet, OrbitNodes, ShootingOptions, periodic_steady_state};

/// The backlash model of one gear pair, ready to shoot at any speed: the model, the
/// contact law, `Σ k_i` and `Σ c_i` (the back flank's coefficients, `G_i = 1`), the
/// integrator settings and Newton's.
pub struct BacklashReference<'m> {
    pub(crate) model: &'m GearModel,
    pub(crate) law: Backlash,
    pub(crate) k_sum: PeriodicFn,
    pub(crate) c_sum: PeriodicFn,
    pub(crate) knots: Vec<f64>,
    shooting: ShootingOptions,
    newton: OrbitOptions,
}

impl<'m> BacklashReference<'m> {
    /// Prepares the model; `shooting.harmonics` is the number `H` of DTE harmonics of
    /// the fundamental `1/(ν t_c)` reported (and resolved by the step rule).
    pub fn new(
        model: &'m GearModel,
        law: Backlash,
        shooting: ShootingOptions,
        newton: OrbitOptions,
    ) -> Result<Self> {
        shooting.validate()?;
        newton.validate()?;
        let law = Backlash::new(law.backlash, law.damping)?;
        let k_sum = system::sum(model.pairs.iter().map(|p| p.k.clone()));
        let c_sum = system::sum(model.pairs.iter().map(|p| p.c.clone()));
        let knots = system::union_knots(&model.knots(), &[&k_sum, &c_sum]);
        Ok(BacklashReference {
            model,
            law,
            k_sum,
            c_sum,
            knots,
            shooting,
            newton,
        })
    }

    /// The model.
    pub fn model(&self) -> &GearModel {
        self.model
    }

    /// The contact law.
    pub fn law(&self) -> Backlash {
        self.law
    }

    /// The integrator settings.
    pub fn shooting_options(&self) -> &ShootingOptions {
        &self.shooting
    }

    /// The switched system at `rpm` (for [`crate::time::switched`] directly).
    pub fn system(&self, rpm: f64) -> Result<BacklashSystem<'_>> {
        check_speed("speed_rpm", rpm)?;
        Ok(BacklashSystem::new(self, self.model.mesh_period_rpm(rpm)))
    }

    /// `x(0) = (δ, δ′)` of the linear model's periodic solution at `rpm`.
    pub fn linear_state(&self, rpm: f64) -> Result<[f64; 2]> {
        check_speed("speed_rpm", rpm)?;
        let sys = SdofSystem::new(self.model, self.model.mesh_period_rpm(rpm));
        let opts = ShootingOptions {
            harmonics: 0,
            ..self.shooting.clone()
        };
        let sol = periodic_steady_state(&sys, &opts, &[])?;
        Ok([sol.x0[0], sol.x0[1]])
    }

    /// The periodic orbit of period `periods` (`ν`) mesh cycles at `rpm` that Newton
    /// reaches from `guess`, with its harmonics, Floquet multipliers and contact switches.
    pub fn orbit(&self, rpm: f64, guess: &OrbitGuess, periods: usize) -> Result<ContactOrbit> {
        let x0 = self.guess_state(rpm, guess, periods)?;
        let sys = self.system(rpm)?;
        let mut engine = Engine::new(&sys, &self.shooting)?;
        self.orbit_on(rpm, &sys, &mut engine, x0, periods)
    }

    /// [`BacklashReference::orbit`] from the state `x0` with an engine of `sys` (the
    /// system at `rpm`) that the caller keeps: a transient followed on the same engine
    /// has its grid steps solved already.
    pub(super) fn orbit_on(
        &self,
        rpm: f64,
        sys: &BacklashSystem<'_>,
        engine: &mut Engine<'_, BacklashSystem<'_>>,
        x0: [f64; 2],
        periods: usize,
    ) -> Result<ContactOrbit> {
        let t_c = self.model.mesh_period_rpm(rpm);
        let orbit = crate::time::switched::orbit_with(
            engine,
            &self.shooting,
            &self.newton,
            &orbit::to_vector(x0),
            periods,
            &orbit::dte_output(),
        )?;
        Ok(self.orbit_result(rpm, t_c, sys, orbit))
    }

    /// The quadrature nodes of `orbit` ([`OrbitNodes`] over its `ν` mesh cycles, from
    /// one more flow from its `x0`) with `δ` and `δ′ = dδ/dτ` at each: the forces of any
    /// law of the state integrate on them to the integrator's accuracy
    /// ([`crate::loads::forces_on_orbit`]), not to that of the orbit's harmonics.
    pub fn orbit_nodes(&self, orbit: &ContactOrbit) -> Result<OrbitNodes> {
        let sys = self.system(orbit.speed_rpm)?;
        let mut engine = Engine::new(&sys, &self.shooting)?;
        let outputs = [alloc::vec![1.0, 0.0], alloc::vec![0.0, 1.0]];
        let (_, nodes) = engine.run_recorded(&orbit.x0, orbit.subharmonic, &outputs)?;
        Ok(nodes)
    }

    /// The flow over `periods` mesh cycles from `x0 = (δ(0), δ′(0))` at `rpm`: its end
    /// state and the monodromy `∂x(ν)/∂x(0)` with the saltation matrices of every contact
    /// switch, and that matrix's eigenvalues. For the stability of an approximate orbit
    /// (a harmonic balance solution), `closure` says how far from periodic `x0` is; the
    /// multipliers are those of the exact orbit to about that relative accuracy times
    /// their sensitivity ([`BacklashReference::orbit`] with [`OrbitGuess::Series`] gives
    /// the exact orbit instead).
    pub fn monodromy(&self, rpm: f64, x0: [f64; 2], periods: usize) -> Result<ContactFlow> {
        let sys = self.system(rpm)?;
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(crate::error::Error::invalid(
                "initial state",
                "the state x0 = (delta, delta') must be finite",
            ));
        }
        let mut engine = Engine::new(&sys, &self.shooting)?;
        let flow = engine.run(&x0, periods, &[], 0)?;
        let floquet = Floquet::of(&flow.phi)?;
        let scale = x0.iter().fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()));
        let closure = (flow.x_end[0] - x0[0])
            .abs()
            .max((flow.x_end[1] - x0[1]).abs())
            / scale;
        Ok(ContactFlow {
            x_end: [flow.x_end[0], flow.x_end[1]],
            monodromy: orbit::matrix(&flow),
            switches: orbit::switches(&sys, &flow),
            stability: orbit::stability(floquet),
            closure,
        })
    }
}
