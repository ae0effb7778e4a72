//! The solver a case needs at one speed: linear harmonic balance or shooting, or for the
//! backlash model the nonlinear harmonic balance or the event-located shooting
//! reference (docs/contact.md).

use gearhbm_core::contact::shooting::{
    BacklashReference, ContactOrbit, MAX_SETTLE_CYCLES, OrbitGuess,
};
use gearhbm_core::contact::{Backlash, BacklashSolver, ContactModel, ContactSummary};
use gearhbm_core::error::{Error, Result};
use gearhbm_core::hbm::{Method, Order, SolverOptions};
use gearhbm_core::model::GearModel;
use gearhbm_core::solution::Solution;
use gearhbm_core::solver::Solver;
use gearhbm_core::time::ShootingOptions;
use gearhbm_core::time::switched::OrbitOptions;
use std::sync::Arc;

/// One prepared solver.
pub(crate) enum Engine<'a> {
    /// The linear model (every method).
    Linear(Box<Solver<'a>>),
    /// The backlash model by nonlinear harmonic balance.
    Backlash(Box<BacklashSolver<'a>>),
    /// The backlash model by shooting with events, `order` harmonics of `1/(ν t_c)`.
    BacklashTime {
        reference: Box<BacklashReference<'a>>,
        order: usize,
        subharmonic: usize,
    },
}

impl<'a> Engine<'a> {
    /// The engine of `contact` and `options`.
    pub fn new(
        model: &'a GearModel,
        options: &SolverOptions,
        contact: &ContactModel,
    ) -> Result<Self> {
        match contact {
            ContactModel::Linear => Ok(Engine::Linear(Box::new(Solver::new(model, *options)?))),
            ContactModel::Backlash(law) if options.method == Method::Time => {
                options.validate()?;
                let Order::Given(order) = options.order else {
                    return Err(Error::invalid(
                        "solver.order",
                        "method \"time\" needs an explicit order (the harmonics to report)",
                    ));
                };
                Ok(Engine::BacklashTime {
                    reference: Box::new(reference(model, *law, order)?),
                    order,
                    subharmonic: options.subharmonic,
                })
            }
            ContactModel::Backlash(law) => Ok(Engine::Backlash(Box::new(BacklashSolver::new(
                model, *law, options,
            )?))),
        }
    }

    /// The linear solver, for what only the linear model has (`K_h`, the 6DOF model).
    pub fn linear(&self) -> Result<&Solver<'a>> {
        match self {
            Engine::Linear(s) => Ok(s),
            _ => Err(Error::invalid(
                "contact.model",
                "this needs the linear model (the backlash model has no harmonic matrix K_h and no 6DOF form)",
            )),
        }
    }

    /// The periodic response at `rpm` and, for the backlash model and the linear model's
    /// shooting reference, its contact metrics from the orbit (those of the linear
    /// harmonic balance, and of a backlash one that keeps contact, are derived by the
    /// caller from the solution, `Responder::contact_summary`). With
    /// `stability` the Floquet multipliers are added where the method did not compute
    /// them. With `loads` the backlash shooting reference's solution carries its orbit's
    /// nodes for the loads ([`with_orbit_nodes`], one more flow); a caller that reports
    /// only the DTE passes false.
    pub fn solve(
        &self,
        rpm: f64,
        stability: bool,
        loads: bool,
    ) -> Result<(Solution, Option<ContactSummary>)> {
        match self {
            Engine::Linear(s) => Ok(s.solve_with_contact(rpm, stability)?),
            Engine::Backlash(s) => {
                let b = if stability {
                    s.solve_with_stability(rpm)?
                } else {
                    s.solve(rpm)?
                };
                // a solution that keeps contact is the linear one: its metrics are the
                // responder's, which takes them on the orbit where the series' tail
                // could move the minimum (Responder::contact_summary)
                let kept = b.contact.min_deflection > 0.0;
                Ok((b.solution, (!kept).then_some(b.contact)))
            }
            Engine::BacklashTime {
                reference,
                order,
                subharmonic,
            } => {
                let orbit = reference_orbit(reference, rpm, *subharmonic)?;
                let (mut s, c) = orbit_solution(&orbit, reference.law(), *order);
                if loads {
                    with_orbit_nodes(reference, &orbit, &mut s)?;
                }
                Ok((s, Some(c)))
            }
        }
    }
}

/// The periodic orbit the shooting reference reports at one speed: Newton from the linear
/// model's periodic state (stable or not); where Newton does not converge from there —
/// near a fold or inside the range where the resonance leans over, the linear state is
/// far from every orbit — the stable orbit the motion from that state settles on
/// ([`BacklashReference::settle`], at most [`MAX_SETTLE_CYCLES`] mesh cycles); where the
/// motion settles on no orbit of this period (it is chaotic or of a longer period: no
/// such orbit is stable), Newton from the harmonic balance's solution, which finds the
/// unstable orbit there as the default method does, so that every method reports the
/// periodic solution, flagged unstable.
pub(crate) fn reference_orbit(
    reference: &BacklashReference<'_>,
    rpm: f64,
    subharmonic: usize,
) -> Result<ContactOrbit> {
    use gearhbm_core::time::TimeError;
    match reference.orbit(rpm, &OrbitGuess::Linear, subharmonic) {
        // the ways a start far from every orbit makes Newton fail; input and set-up
        // errors are not among them and are returned as they are
        Err(
            Error::Convergence { .. }
            | Error::Singular { .. }
            | Error::Time(
                TimeError::NoConvergence { .. }
                | TimeError::SingularMonodromy { .. }
                | TimeError::Tangency { .. }
                | TimeError::TooManyEvents { .. }
                | TimeError::Eigenvalues,
            ),
        ) => match reference.settle(rpm, &OrbitGuess::Linear, subharmonic, MAX_SETTLE_CYCLES) {
            Err(unsettled @ Error::Convergence { .. }) => {
                from_harmonic_balance(reference, rpm, subharmonic).map_err(|_| unsettled)
            }
            settled => settled,
        },
        found => found,
    }
}

/// Newton on the orbit from the default harmonic balance's solution at `rpm`.
fn from_harmonic_balance(
    reference: &BacklashReference<'_>,
    rpm: f64,
    subharmonic: usize,
) -> Result<ContactOrbit> {
    let options = SolverOptions {
        subharmonic,
        ..SolverOptions::default()
    };
    let hbm = BacklashSolver::new(reference.model(), reference.law(), &options)?;
    let guess = OrbitGuess::Series(hbm.solve(rpm)?.solution.dte);
    reference.orbit(rpm, &guess, subharmonic)
}

/// Attaches to the solution of a backlash orbit the orbit's quadrature nodes
/// ([`Solution::orbit`], [`BacklashReference::orbit_nodes`]), so that its loads, friction
/// forces and bearing motion are integrated on the orbit under the contact law rather
/// than formed from its `N` harmonics of `δ` (at 500 rpm on nasa-like-backlash those
/// harmonics left `x_p` off by 14 % at `--order 16`; docs/model.md).
pub(crate) fn with_orbit_nodes(
    reference: &BacklashReference<'_>,
    orbit: &ContactOrbit,
    solution: &mut Solution,
) -> Result<()> {
    solution.orbit = Some(Arc::new(reference.orbit_nodes(orbit)?));
    Ok(())
}

/// The shooting reference of the backlash model reporting `order` harmonics.
pub(crate) fn reference(
    model: &GearModel,
    law: Backlash,
    order: usize,
) -> Result<BacklashReference<'_>> {
    let shooting = ShootingOptions {
        harmonics: order,
        ..ShootingOptions::default()
    };
    BacklashReference::new(model, law, shooting, OrbitOptions::default())
}

/// An orbit of the shooting reference as a solution of method `time` (`order`
/// harmonics of `1/(ν t_c)`) with its contact metrics, which the orbit knows exactly
/// (its switching instants were located as events).
pub(crate) fn orbit_solution(
    orbit: &ContactOrbit,
    law: Backlash,
    order: usize,
) -> (Solution, ContactSummary) {
    let dte = if orbit.dte.harmonics() > order {
        orbit.dte.truncated(order)
    } else {
        orbit.dte.clone()
    };
    let solution = Solution {
        speed_rpm: orbit.speed_rpm,
        mesh_period: orbit.mesh_period,
        method: Method::Time,
        variant: None,
        order,
        subharmonic: orbit.subharmonic,
        dte,
        error_estimate: None,
        converged: None,
        stability: Some(orbit.stability.clone()),
        orbit: None,
    };
    (solution, orbit.contact(law))
}
