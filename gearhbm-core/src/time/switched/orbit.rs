//! Newton on the periodic orbit of a switched system ([`switched_periodic_orbit`]).

use super::super::floquet::Floquet;
use super::super::shooting::output_weights;
use super::super::{Output, ShootingOptions, TimeError};
use super::{Engine, SwitchedFlow, SwitchedSystem};
use nalgebra::{DMatrix, DVector};

/// Settings of Newton on a periodic orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitOptions {
    /// Converged when `‖x(ν) − x(0)‖∞ ≤ tolerance · max(‖x(0)‖∞, ‖x(ν)‖∞)`, or when the
    /// Newton correction is that small. Default 1e-12 (round-off of the one-period map
    /// is about 1e-15 relative, times the growth of unstable modes).
    pub tolerance: f64,
    /// Newton iterations before giving up. Default 40.
    pub max_iterations: usize,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            tolerance: 1e-12,
            max_iterations: 40,
        }
    }
}

impl OrbitOptions {
    /// Checks ranges.
    pub fn validate(&self) -> Result<(), TimeError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(TimeError::InvalidOption {
                name: "tolerance",
                reason: "must be finite and positive",
            });
        }
        if self.max_iterations == 0 {
            return Err(TimeError::InvalidOption {
                name: "max_iterations",
                reason: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// A periodic orbit of period `ν` of a switched system.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchedOrbit {
    /// `x(0) = x(ν)`.
    pub x0: DVector<f64>,
    /// The flow over one period of the orbit from `x0`: monodromy with saltation, events,
    /// time per mode, harmonics, minimum of the switching variable.
    pub flow: SwitchedFlow,
    /// Floquet multipliers (eigenvalues of `flow.phi`), stable iff all `|μ| < 1`.
    pub floquet: Floquet,
    /// Newton iterations done (0 when the guess was already periodic).
    pub iterations: usize,
    /// `‖x(ν) − x(0)‖∞ / max(‖x(0)‖∞, ‖x(ν)‖∞)` of `flow`.
    pub residual: f64,
}

fn residual(x: &[f64], flow: &SwitchedFlow) -> f64 {
    let mut diff: f64 = 0.0;
    let mut scale: f64 = f64::MIN_POSITIVE;
    for (a, b) in x.iter().zip(flow.x_end.iter()) {
        diff = diff.max((b - a).abs());
        scale = scale.max(a.abs()).max(b.abs());
    }
    diff / scale
}

/// The periodic orbit of period `periods` (`ν` periods of the system) near `guess`, by
/// Newton on `F(x) = x(ν; x) − x`, whose Jacobian is `Φ − I` with `Φ` the monodromy
/// including the saltation matrices; each step is halved (up to 10 times) until the
/// residual decreases. The returned flow is that of the last iterate, so its harmonics
/// and events belong to an orbit closed to `residual`. Unstable orbits are found too
/// (Newton does not care), reported with `floquet.stable = false`.
pub fn switched_periodic_orbit<S: SwitchedSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    orbit: &OrbitOptions,
    guess: &DVector<f64>,
    periods: usize,
    outputs: &[Output],
) -> Result<SwitchedOrbit, TimeError> {
    let mut engine = Engine::new(sys, opts)?;
    orbit_with(&mut engine, opts, orbit, guess, periods, outputs)
}

pub(crate) fn orbit_with<S: SwitchedSystem + ?Sized>(
    engine: &mut Engine<'_, S>,
    opts: &ShootingOptions,
    orbit: &OrbitOptions,
    guess: &DVector<f64>,
    periods: usize,
    outputs: &[Output],
) -> Result<SwitchedOrbit, TimeError> {
    orbit.validate()?;
    let n = guess.len();
    let weights = output_weights(outputs, n)?;
    let h = opts.harmonics;
    let mut x: DVector<f64> = guess.clone();
    let mut flow = engine.run(x.as_slice(), periods, &weights, h)?;
    let mut res = residual(x.as_slice(), &flow);
    let mut iterations = 0;
    loop {
        if res <= orbit.tolerance {
            break;
        }
        if iterations >= orbit.max_iterations {
            return Err(TimeError::NoConvergence {
                iterations,
                residual: res,
            });
        }
        iterations += 1;
        let jac = &flow.phi - DMatrix::identity(n, n);
        let r = &flow.x_end - &x;
        let Some(dx) = jac.lu().solve(&(-r)) else {
            return Err(TimeError::SingularMonodromy {
                multiplier: num_complex::Complex::new(1.0, 0.0),
            });
        };
        let scale = x.amax().max(flow.x_end.amax()).max(f64::MIN_POSITIVE);
        let small_step = dx.amax() <= orbit.tolerance * scale;
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..=10 {
            let trial = &x + &dx * alpha;
            match engine.run(trial.as_slice(), periods, &weights, h) {
                Ok(f) => {
                    let r_new = residual(trial.as_slice(), &f);
                    if r_new < res || small_step {
                        x = trial;
                        flow = f;
                        res = r_new;
                        accepted = true;
                        break;
                    }
                }
                Err(TimeError::NonFinite { .. }) => {}
                Err(e) => return Err(e),
            }
            alpha *= 0.5;
        }
        if small_step || !accepted {
            // A correction at round-off, or no decrease possible while the residual is
            // within 1000× the tolerance (round-off amplified by an unstable multiplier):
            // as closed as the arithmetic allows; the residual is reported.
            if small_step || res <= 1e3 * orbit.tolerance {
                break;
            }
            return Err(TimeError::NoConvergence {
                iterations,
                residual: res,
            });
        }
    }
    let floquet = Floquet::of(&flow.phi)?;
    Ok(SwitchedOrbit {
        x0: x,
        flow,
        floquet,
        iterations,
        residual: res,
    })
}
