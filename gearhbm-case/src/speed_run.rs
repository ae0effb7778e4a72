//! Runs in speed: the periodic response at each speed of a slow run-up or run-down,
//! started from the response at the previous speed, so that where several stable
//! responses coexist (between the folds of a backlash resonance, docs/contact.md) the run
//! stays on the one it is on and jumps only where that one ends.

use gearhbm_core::contact::shooting::{
    BacklashReference, ContactOrbit, MAX_SETTLE_CYCLES, OrbitGuess,
};
use gearhbm_core::contact::{BacklashSolution, BacklashSolver};
use gearhbm_core::error::{Error, Result as CoreResult};
use gearhbm_core::response::{Responder, Response};
use gearhbm_core::solution::Solution;

use crate::case::Case;
use crate::engine::{Engine, orbit_solution, reference, with_orbit_nodes};
use crate::error::{CaseError, Result};

/// Harmonics of the shooting orbits that seed the harmonic balance after a jump (Newton
/// then converges at the solver's own order).
const SEED_HARMONICS: usize = 16;

/// The state a run carries from one speed to the next.
enum Carried {
    Hbm(Solution),
    Orbit(Box<ContactOrbit>),
}

impl Case {
    /// A slow run through `speeds` (rpm, in the order given): at each speed the stable
    /// periodic response the gear pair is on when it comes from the previous speed. For
    /// `[contact] model = "backlash"`, Newton starts from the previous speed's solution
    /// (harmonic balance: its harmonics; method time: its state `x(0)`); where it fails,
    /// or reaches an unstable solution — past a fold, where the branch the run was on
    /// ends — the motion from the previous state is integrated as a transient (the
    /// event-located shooting reference, [`BacklashReference::settle`]) until it settles
    /// on a stable orbit, and the solution is Newton's from that orbit. The first speed
    /// starts as [`Case::solve`] does. For the linear model (one periodic solution per
    /// speed) every speed is solved on its own. Every response has its stability; an error
    /// where no stable periodic response is reached (e.g. quasi-periodic motion).
    pub fn run(&self, speeds: &[f64]) -> Result<Vec<Response>> {
        for &rpm in speeds {
            self.model()
                .check_speed("speed_rpm", rpm)
                .map_err(|source| CaseError::Solve { rpm, source })?;
        }
        let engine = self.engine()?;
        let nu = self.options().subharmonic;
        let mut out = Vec::with_capacity(speeds.len());
        let mut carried: Option<Carried> = None;
        let mut responder: Option<Responder<'_>> = None;
        // the transients of the harmonic balance, prepared on first use
        let mut transient: Option<BacklashReference<'_>> = None;
        for &rpm in speeds {
            let err = |source| CaseError::Solve { rpm, source };
            let (sol, contact) = match &engine {
                Engine::Linear(_) => engine.solve(rpm, true, true).map_err(err)?,
                Engine::Backlash(solver) => {
                    let r = match &transient {
                        Some(r) => r,
                        None => transient.insert(
                            reference(self.model(), *solver.hbm().law(), SEED_HARMONICS)
                                .map_err(err)?,
                        ),
                    };
                    let prev = match &carried {
                        Some(Carried::Hbm(s)) => Some(s),
                        _ => None,
                    };
                    let s = hbm_step(solver, r, rpm, nu, prev).map_err(err)?;
                    carried = Some(Carried::Hbm(s.solution.clone()));
                    (s.solution, Some(s.contact))
                }
                Engine::BacklashTime {
                    reference, order, ..
                } => {
                    let prev = match &carried {
                        Some(Carried::Orbit(o)) => Some(o.as_ref()),
                        _ => None,
                    };
                    let o = time_step(reference, rpm, nu, prev).map_err(err)?;
                    let (mut s, c) = orbit_solution(&o, reference.law(), *order);
                    with_orbit_nodes(reference, &o, &mut s).map_err(err)?;
                    carried = Some(Carried::Orbit(Box::new(o)));
                    (s, Some(c))
                }
            };
            if responder.as_ref().is_none_or(|r| r.max_order() < sol.order) {
                responder = Some(
                    Responder::new(self.model(), self.bearings(), self.contact(), sol.order)
                        .map_err(|e| self.model_error(e))?,
                );
            }
            let Some(responder) = &responder else {
                continue;
            };
            let r = responder.respond(sol, contact).map_err(err)?;
            r.check_finite().map_err(err)?;
            out.push(r);
        }
        Ok(out)
    }

    /// A run-up through the ascending `speeds` (rpm) and then a run-down back through
    /// them ([`Case::run`]), each in the order it was run: the run-down's first response
    /// is at the highest speed. Where two stable responses coexist the runs differ: the
    /// run-up stays on the lower branch up to its fold and jumps there, the run-down
    /// stays on the resonant branch down to the other fold.
    pub fn run_up_down(&self, speeds: &[f64]) -> Result<(Vec<Response>, Vec<Response>)> {
        if let Some(w) = speeds
            .windows(2)
            .find(|w| w[1].partial_cmp(&w[0]) != Some(core::cmp::Ordering::Greater))
        {
            return Err(self.model_error(Error::invalid(
                "speeds",
                format!(
                    "a run-up needs ascending speeds, got {} after {} rpm",
                    w[1], w[0]
                ),
            )));
        }
        let up = self.run(speeds)?;
        let down: Vec<f64> = speeds.iter().rev().copied().collect();
        Ok((up, self.run(&down)?))
    }
}

fn stable(s: &Solution) -> bool {
    s.stability.as_ref().is_some_and(|st| st.stable)
}

/// One speed of a harmonic balance run.
fn hbm_step(
    solver: &BacklashSolver<'_>,
    transient: &BacklashReference<'_>,
    rpm: f64,
    nu: usize,
    prev: Option<&Solution>,
) -> CoreResult<BacklashSolution> {
    let tried = match prev {
        None => solver.solve_with_stability(rpm),
        Some(p) => solver.solve_from_with_stability(rpm, &p.dte),
    };
    if let Ok(s) = &tried
        && stable(&s.solution)
    {
        return tried;
    }
    let from = match (prev, &tried) {
        (Some(p), _) => OrbitGuess::Series(p.dte.clone()),
        (None, Ok(s)) => OrbitGuess::Series(s.solution.dte.clone()),
        (None, Err(_)) => OrbitGuess::Linear,
    };
    let orbit = transient.settle(rpm, &from, nu, MAX_SETTLE_CYCLES)?;
    let s = solver.solve_from_with_stability(rpm, &orbit.dte)?;
    if stable(&s.solution) {
        Ok(s)
    } else {
        Err(Error::convergence(
            "run",
            "the harmonic balance from the stable orbit the transient settled on is unstable (its order may be too low near a fold)",
        ))
    }
}

/// One speed of a shooting run.
fn time_step(
    reference: &BacklashReference<'_>,
    rpm: f64,
    nu: usize,
    prev: Option<&ContactOrbit>,
) -> CoreResult<ContactOrbit> {
    let guess = prev.map_or(OrbitGuess::Linear, |p| OrbitGuess::State(p.x0));
    let tried = reference.orbit(rpm, &guess, nu);
    if let Ok(o) = &tried
        && o.stability.stable
    {
        return tried;
    }
    let from = match (prev, &tried) {
        (Some(p), _) => OrbitGuess::State(p.x0),
        (None, Ok(o)) => OrbitGuess::State(o.x0),
        (None, Err(_)) => OrbitGuess::Linear,
    };
    reference.settle(rpm, &from, nu, MAX_SETTLE_CYCLES)
}
