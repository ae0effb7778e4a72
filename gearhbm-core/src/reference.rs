//! The SDOF gear equation as a periodic linear system for the time-domain reference
//! (docs/model.md §7).

use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use crate::model::GearModel;
use crate::time::PeriodicLinearSystem;

/// State `x = (δ, δ′)` in `τ = t/t_c`:
///
/// `δ″ = (t_c²/m_e) [F_e + K ε + C ε′/t_c − K δ − C δ′/t_c]`,
///
/// i.e. `A = [[0, 1], [−t_c² K/m_e, −t_c C/m_e]]`, `f = [0, (t_c²/m_e)(F_e + K ε + C ε′/t_c)]`.
pub struct SdofSystem<'a> {
    model: &'a GearModel,
    t_c: f64,
    knots: Vec<f64>,
}

impl<'a> SdofSystem<'a> {
    /// The system at mesh period `t_c` (s).
    pub fn new(model: &'a GearModel, t_c: f64) -> Self {
        SdofSystem {
            model,
            t_c,
            knots: model.knots(),
        }
    }
}

impl PeriodicLinearSystem for SdofSystem<'_> {
    fn dim(&self) -> usize {
        2
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.knots[1..self.knots.len() - 1].to_vec()
    }

    fn eval(&self, tau: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>) {
        let m = self.model;
        let k = m.k_total.eval(tau);
        let c = m.c_total.eval(tau);
        let s = self.t_c * self.t_c / m.m_e;
        let mut force = m.f_e;
        if let Some((e, de)) = &m.static_error {
            force += k * e.eval(tau) + c * de.eval(tau) / self.t_c;
        }
        a[(0, 0)] = 0.0;
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -s * k;
        a[(1, 1)] = -s * c / self.t_c;
        f[0] = 0.0;
        f[1] = s * force;
    }

    fn sqrt_ends(&self, segment: usize) -> (bool, bool) {
        let (t0, t1) = (self.knots[segment], self.knots[segment + 1]);
        self.model.c_total.sqrt_zero_ends(t0, t1)
    }
}

/// The paper's way to the periodic response, kept as a cross-check of the shooting
/// reference: integrate from rest (`δ = δ′ = 0`) period after period until the period-end
/// state changes by less than `tol` (relative), then take the DFT of `points` uniform
/// samples of the last mesh period. Returns `δ` to harmonic `order` and the number of
/// periods integrated. Slower than shooting by about the number of periods the transient
/// takes to decay (`≈ ln(1/tol)/(2π ζ f_n t_c)`).
#[cfg(feature = "alloc")]
pub fn transient_dte(
    model: &GearModel,
    rpm: f64,
    order: usize,
    tol: f64,
    max_periods: usize,
    points: usize,
) -> crate::error::Result<(crate::series::Series, usize)> {
    model.check_speed("speed_rpm", rpm)?;
    let sys = SdofSystem::new(model, model.mesh_period_rpm(rpm));
    let opts = crate::time::ShootingOptions {
        harmonics: order,
        ..Default::default()
    };
    let sol = crate::time::transient_fft(
        &sys,
        &opts,
        &[crate::time::Output::State(0)],
        tol,
        max_periods,
        points,
    )?;
    let h = &sol.harmonics[0];
    let mut dte = crate::series::Series::zeros(order);
    dte.mean = h.mean();
    for q in 1..=order {
        dte.cos[q - 1] = h.a[q];
        dte.sin[q - 1] = h.b[q];
    }
    Ok((dte, sol.periods))
}
