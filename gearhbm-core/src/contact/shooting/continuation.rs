//! Shooting continuation in speed ([`BacklashReference::continuation`]): the branch of
//! periodic orbits of the backlash model followed through its folds by the generic
//! pseudo-arclength solver of [`crate::continuation`], with the stability of every
//! point, the folds and the period doublings.
//!
//! Unknowns `u = (δ(0)/x_s, δ′(0)/(2π x_s))` (`x_s = F_e/k_m` the mean static
//! deflection; `δ′ = dδ/dτ` of a mesh-order-one motion is `2π` times its amplitude) and
//! `λ = n/n_0` (speed over the start speed), so all are of order one. Residual
//! `R(u, λ) = D⁻¹(x(ν; x(0), n) − x(0))`, `D = diag(x_s, 2π x_s)`; `∂R/∂u = D⁻¹ Φ D − I` with `Φ` the monodromy with
//! saltation matrices, `∂R/∂λ` by a forward difference in speed (relative step 1e-7:
//! truncation ≈ 1e-7 and round-off ≈ 1e-16/1e-7 of the derivative; it enters only the
//! corrector's convergence rate and the predictor, not the located folds, where the
//! tangent is the null vector of `Φ − I` whatever `∂R/∂λ` is).
//!
//! A period doubling is where a Floquet multiplier passes through −1:
//! `det(Φ + I) = (1 + μ_1)(1 + μ_2)` changes sign between two points; it is located by
//! an Illinois search in speed with the orbit corrected at fixed speed.

use alloc::vec::Vec;
use nalgebra::DVector;

use super::orbit::to_vector;
use super::{BacklashReference, ContactOrbit, OrbitGuess};
use crate::continuation::{
    ContinuationOptions, ContinuationProblem, Linearization, StopReason, continue_branch,
    correct_fixed,
};
use crate::error::{Error, Result};
use crate::time::Floquet;
use crate::time::switched::{Engine, SwitchedFlow, SwitchedOrbit};

/// Relative speed step of the forward difference `∂R/∂λ`.
const SPEED_STEP: f64 = 1e-7;
/// Illinois iterations locating a period doubling.
const PD_ITERATIONS: usize = 40;

/// Settings of the shooting continuation.
#[derive(Clone, Debug, PartialEq)]
pub struct ShootingContinuationOptions {
    /// Period `ν` of the orbits in mesh cycles.
    pub periods: usize,
    /// Lowest speed the branch may visit, rpm; default `min(from, to)/2`. The branch
    /// ends at `to`; it may go beyond `from` on the other side (through a fold) down to
    /// this bound.
    pub min_rpm: Option<f64>,
    /// Highest speed the branch may visit, rpm; default `2 max(from, to)`.
    pub max_rpm: Option<f64>,
    /// Step control in the scaled units (see the module documentation); its `lambda_*`
    /// and `direction` are set from the speeds.
    pub arclength: ContinuationOptions,
}

impl Default for ShootingContinuationOptions {
    fn default() -> Self {
        ShootingContinuationOptions {
            periods: 1,
            min_rpm: None,
            max_rpm: None,
            arclength: ContinuationOptions {
                step: 0.02,
                max_step: 0.05,
                min_step: 1e-7,
                max_points: 2000,
                ..ContinuationOptions::default()
            },
        }
    }
}

/// One point of a shooting branch.
#[derive(Clone, Debug, PartialEq)]
pub struct ShootingPoint {
    /// The periodic orbit there, with its multipliers.
    pub orbit: ContactOrbit,
    /// Arclength from the start in the scaled units.
    pub arclength: f64,
    /// `dn/ds` (speed over start speed per unit arclength): its sign says whether the
    /// branch runs up or down in speed.
    pub dspeed_ds: f64,
    /// Whether this is a located fold (turning point in speed).
    pub fold: bool,
}

/// What happens at a special point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecialPointKind {
    /// Turning point in speed (a multiplier through +1): the jump speeds of run-up and
    /// run-down.
    Fold,
    /// A multiplier through −1: an orbit of twice the period branches off.
    PeriodDoubling,
    /// The branch meets another one here: the continuation located two folds in a row
    /// at the same speed, so the branch is a vertical segment. That is what a period-`ν`
    /// branch does where it grows out of a period doubling of the period-`ν/2` orbit
    /// while that orbit keeps contact: the system is linear near it, so at the doubling
    /// speed a whole segment of period-`ν` orbits (the shorter orbit plus any multiple of
    /// the eigenvector of `μ = −1`) exists until contact is lost. The continuation stops
    /// here.
    BranchPoint,
}

/// A fold or period doubling on the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecialPoint {
    /// What it is.
    pub kind: SpecialPointKind,
    /// Speed, rpm.
    pub speed_rpm: f64,
    /// Index in [`ShootingBranch::points`]: the fold point itself, or the point before
    /// the period doubling.
    pub index: usize,
    /// The orbit at the special point.
    pub orbit: ContactOrbit,
}

/// A branch of periodic orbits from the shooting continuation.
#[derive(Clone, Debug, PartialEq)]
pub struct ShootingBranch {
    /// Points in arclength order (the speed need not increase).
    pub points: Vec<ShootingPoint>,
    /// Folds and period doublings in arclength order.
    pub special: Vec<SpecialPoint>,
    /// Why the continuation ended.
    pub stop: StopReason,
}

impl ShootingBranch {
    /// Every periodic orbit of the branch at `rpm`: Newton at `rpm` from the state of
    /// each branch point that, with the next one, brackets `rpm`; duplicates (states
    /// within 1e-9 relative) dropped. Stable and unstable, in branch order: in the
    /// hysteresis range of a resonance, the coexisting orbits.
    pub fn orbits_at(&self, r: &BacklashReference<'_>, rpm: f64) -> Result<Vec<ContactOrbit>> {
        let mut out: Vec<ContactOrbit> = Vec::new();
        for w in self.points.windows(2) {
            let (a, b) = (&w[0].orbit, &w[1].orbit);
            if (a.speed_rpm - rpm) * (b.speed_rpm - rpm) > 0.0 {
                continue;
            }
            let o = r.orbit(rpm, &OrbitGuess::State(a.x0), a.subharmonic)?;
            let scale = o.x0[0].abs().max(o.x0[1].abs());
            let new = out
                .iter()
                .all(|p| (p.x0[0] - o.x0[0]).abs().max((p.x0[1] - o.x0[1]).abs()) > 1e-9 * scale);
            if new {
                out.push(o);
            }
        }
        Ok(out)
    }
}

/// `R(u, λ)` of the module documentation.
#[derive(Clone)]
struct ShootingProblem<'a, 'm> {
    r: &'a BacklashReference<'m>,
    periods: usize,
    /// `D = diag(scale[0], scale[1])`.
    scale: [f64; 2],
    rpm_scale: f64,
}

impl ShootingProblem<'_, '_> {
    fn flow(&self, u: &DVector<f64>, lambda: f64, outputs: bool) -> Result<SwitchedFlow> {
        let rpm = lambda * self.rpm_scale;
        let sys = self.r.system(rpm)?;
        let mut engine = Engine::new(&sys, self.r.shooting_options())?;
        let x0 = self.state(u);
        // δ = x_0, the only output
        let weights = if outputs {
            alloc::vec![alloc::vec![1.0, 0.0]]
        } else {
            Vec::new()
        };
        let h = if outputs {
            self.r.shooting_options().harmonics
        } else {
            0
        };
        Ok(engine.run(&x0, self.periods, &weights, h)?)
    }

    fn state(&self, u: &DVector<f64>) -> [f64; 2] {
        [u[0] * self.scale[0], u[1] * self.scale[1]]
    }

    fn residual_of(&self, u: &DVector<f64>, flow: &SwitchedFlow) -> DVector<f64> {
        DVector::from_fn(2, |i, _| flow.x_end[i] / self.scale[i] - u[i])
    }

    /// The orbit at a corrected point, with harmonics and multipliers.
    fn orbit(&self, u: &DVector<f64>, lambda: f64, iterations: usize) -> Result<ContactOrbit> {
        let rpm = lambda * self.rpm_scale;
        let flow = self.flow(u, lambda, true)?;
        let floquet = Floquet::of(&flow.phi)?;
        let x0 = to_vector(self.state(u));
        let scale = x0.amax().max(flow.x_end.amax()).max(f64::MIN_POSITIVE);
        let residual = (&flow.x_end - &x0).amax() / scale;
        let sys = self.r.system(rpm)?;
        let orbit = SwitchedOrbit {
            x0,
            flow,
            floquet,
            iterations,
            residual,
        };
        Ok(self
            .r
            .orbit_result(rpm, self.r.model.mesh_period_rpm(rpm), &sys, orbit))
    }
}

impl ContinuationProblem for ShootingProblem<'_, '_> {
    fn dim(&self) -> usize {
        2
    }

    fn residual(&mut self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>> {
        let flow = self.flow(u, lambda, false)?;
        Ok(self.residual_of(u, &flow))
    }

    fn linearize(&mut self, u: &DVector<f64>, lambda: f64) -> Result<Linearization> {
        let flow = self.flow(u, lambda, false)?;
        let dl = SPEED_STEP * lambda.abs().max(1e-3);
        let shifted = self.flow(u, lambda + dl, false)?;
        let sc = self.scale;
        let du = nalgebra::DMatrix::from_fn(2, 2, |i, j| {
            flow.phi[(i, j)] * sc[j] / sc[i] - if i == j { 1.0 } else { 0.0 }
        });
        let dlambda = DVector::from_fn(2, |i, _| (shifted.x_end[i] - flow.x_end[i]) / (sc[i] * dl));
        Ok(Linearization {
            residual: self.residual_of(u, &flow),
            du,
            dlambda,
        })
    }
}

/// `det(Φ + I)` of an orbit: negative iff one real multiplier is below −1.
fn pd_indicator(o: &ContactOrbit) -> f64 {
    let m = &o.monodromy;
    (m[0][0] + 1.0) * (m[1][1] + 1.0) - m[0][1] * m[1][0]
}

impl BacklashReference<'_> {
    /// The branch of periodic orbits (period `opts.periods` mesh cycles) from the one
    /// Newton reaches from `guess` at `from_rpm`, followed in speed through its folds by
    /// pseudo-arclength continuation until it reaches `to_rpm` (or leaves
    /// `[min_rpm, max_rpm]`, or the corrector fails at the smallest step). Every point
    /// carries its orbit and Floquet multipliers; folds are located (to `|dn/ds| ≤
    /// 1e-10`) and inserted as points, period doublings located between points.
    /// `progress` is called with the speed of every accepted point; returning `false`
    /// stops the continuation.
    pub fn continuation(
        &self,
        from_rpm: f64,
        to_rpm: f64,
        guess: &OrbitGuess,
        opts: &ShootingContinuationOptions,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<ShootingBranch> {
        crate::model::check_speed("continue.from", from_rpm)?;
        crate::model::check_speed("continue.to", to_rpm)?;
        if from_rpm == to_rpm {
            return Err(Error::invalid(
                "continue.to",
                "the end speed must differ from the start speed",
            ));
        }
        let up = to_rpm > from_rpm;
        let lo = opts.min_rpm.unwrap_or(0.5 * from_rpm.min(to_rpm));
        let hi = opts.max_rpm.unwrap_or(2.0 * from_rpm.max(to_rpm));
        let (lo, hi) = if up { (lo, to_rpm) } else { (to_rpm, hi) };
        if !(lo > 0.0 && lo <= from_rpm.min(to_rpm) && hi >= from_rpm.max(to_rpm)) {
            return Err(Error::invalid(
                "continue",
                alloc::format!(
                    "the speed bounds [{lo}, {hi}] rpm must contain both ends {from_rpm} and {to_rpm}"
                ),
            ));
        }
        let start = self.orbit(from_rpm, guess, opts.periods)?;
        let model = self.model;
        let x_scale = model.f_e / model.mean_mesh_stiffness();
        let mut problem = ShootingProblem {
            r: self,
            periods: opts.periods,
            scale: [x_scale, core::f64::consts::TAU * x_scale],
            rpm_scale: from_rpm,
        };
        let mut arc = opts.arclength.clone();
        arc.lambda_min = lo / from_rpm;
        arc.lambda_max = hi / from_rpm;
        arc.direction = if up { 1.0 } else { -1.0 };
        let u0 = DVector::from_fn(2, |i, _| start.x0[i] / problem.scale[i]);
        // Each accepted point's orbit is computed as it comes (one more flow, with the
        // harmonics), so that two folds in a row at the same speed, the signature of a
        // vertical branch segment at a branch point, end the branch there.
        let mut points: Vec<ShootingPoint> = Vec::new();
        let mut special: Vec<SpecialPoint> = Vec::new();
        let mut failure: Option<Error> = None;
        let mut last_fold: Option<f64> = None;
        let problem_ref = &problem;
        let branch = {
            let mut accept = |p: &crate::continuation::BranchPoint| -> bool {
                let orbit = match problem_ref.orbit(&p.u, p.lambda, p.iterations) {
                    Ok(o) => o,
                    Err(e) => {
                        failure = Some(e);
                        return false;
                    }
                };
                let mut go = progress(orbit.speed_rpm);
                if p.fold {
                    // Two folds in a row at the same speed (1e-9 relative, far below any
                    // step) mean a vertical segment of the branch.
                    let again = last_fold
                        .as_ref()
                        .is_some_and(|l| (l - p.lambda).abs() <= 1e-9 * p.lambda.abs());
                    let first = special
                        .iter_mut()
                        .rev()
                        .find(|s| s.kind == SpecialPointKind::Fold);
                    match (again, first) {
                        (true, Some(s)) => {
                            s.kind = SpecialPointKind::BranchPoint;
                            go = false;
                        }
                        _ => special.push(SpecialPoint {
                            kind: SpecialPointKind::Fold,
                            speed_rpm: orbit.speed_rpm,
                            index: points.len(),
                            orbit: orbit.clone(),
                        }),
                    }
                    last_fold = Some(p.lambda);
                }
                points.push(ShootingPoint {
                    orbit,
                    arclength: p.arclength,
                    dspeed_ds: p.dlambda_ds(),
                    fold: p.fold,
                });
                go
            };
            let mut probe = ShootingProblem { ..problem.clone() };
            continue_branch(&mut probe, &u0, 1.0, &arc, &mut accept)?
        };
        if let Some(e) = failure {
            return Err(e);
        }
        let mut doublings = Vec::new();
        for i in 1..points.len() {
            let (ga, gb) = (
                pd_indicator(&points[i - 1].orbit),
                pd_indicator(&points[i].orbit),
            );
            if ga * gb < 0.0 {
                let (a, b) = (&branch.points[i - 1], &branch.points[i]);
                let orbit = locate_doubling(
                    &mut problem,
                    &arc,
                    (a.lambda, &a.u, ga),
                    (b.lambda, &b.u, gb),
                )
                .unwrap_or_else(|| points[i - 1].orbit.clone());
                doublings.push(SpecialPoint {
                    kind: SpecialPointKind::PeriodDoubling,
                    speed_rpm: orbit.speed_rpm,
                    index: i - 1,
                    orbit,
                });
            }
        }
        special.extend(doublings);
        special.sort_by_key(|s| s.index);
        Ok(ShootingBranch {
            points,
            special,
            stop: branch.stop,
        })
    }
}

/// Illinois on `λ ∈ [λ_a, λ_b]` for `det(Φ + I) = 0`, the orbit corrected at fixed `λ`
/// from the chord between the two points. `None` when a correction fails (the caller
/// then reports the point before).
fn locate_doubling(
    problem: &mut ShootingProblem<'_, '_>,
    arc: &ContinuationOptions,
    a: (f64, &DVector<f64>, f64),
    b: (f64, &DVector<f64>, f64),
) -> Option<ContactOrbit> {
    let (la, ua, ga) = a;
    let (lb, ub, gb) = b;
    let mut last: Option<ContactOrbit> = None;
    // in the chord fraction c ∈ [0, 1]; stop at 1e-12 relative in speed
    let tol = 1e-12 * la.abs() / (lb - la).abs().max(f64::MIN_POSITIVE);
    crate::bracket::illinois(
        |c| {
            let lambda = la + c * (lb - la);
            let guess = ua + (ub - ua) * c;
            let (u, it) = correct_fixed(problem, &guess, lambda, arc).ok()?;
            let orbit = problem.orbit(&u, lambda, it).ok()?;
            let g = pd_indicator(&orbit);
            last = Some(orbit);
            Some(g)
        },
        (0.0, ga),
        (1.0, gb),
        tol,
        PD_ITERATIONS,
    )?;
    last
}
