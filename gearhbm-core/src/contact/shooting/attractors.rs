//! The attractors at one speed ([`BacklashReference::census`]): which stable periodic
//! orbits the motion of the backlash model settles on from a grid of initial states, and
//! what share of the grid each one attracts (its basin of attraction, sampled by the
//! grid).
//!
//! Near a resonance the backlash model has several stable orbits at one speed: the
//! orbit that keeps contact, one that separates, period-2 orbits that strike the back
//! flank. Newton, from whatever start, finds one of them; which one the gears run on
//! depends on where the motion started. The census answers that by following the motion
//! from every start of the grid, in time, until it settles.
//!
//! From each start `x(0) = (δ, δ′)` the flow is integrated one mesh cycle at a time (the
//! contact switches located as events, as in every shooting). After each cycle the state
//! is compared with the states `ν = 1, 2, …, ν_max` cycles before; for each `ν` it has
//! come back to within 1e-2 (scaled by the static deflection `x_s = F_e/k_m`, and
//! `2π x_s` for `δ′`), Newton closes an orbit of period `ν` from the current state. The
//! orbit is accepted when it is stable and within 1e-2 of that state: the same rule as
//! [`BacklashReference::settle`], so that it is the orbit the motion tends to, not one
//! Newton found elsewhere; after an attempt that is not accepted the comparisons pause
//! for 8 cycles. An accepted orbit of period `ν` that is also periodic over a divisor of
//! `ν` cycles is reported with that shorter period. Two starts reached the same
//! attractor when one's period divides the other's and they share a state at `τ ≡ 0`
//! to 1e-6 (a period-`ν` orbit passes the section `τ ≡ 0 (mod 1)` at `ν` points; orbits
//! found to Newton's tolerance agree to about 1e-12 there, distinct attractors differ by
//! order one). An orbit of period 2 or more is reported from its section point of lowest
//! `δ`, whichever start found it.
//!
//! A start on a contact surface (`d(0) = 0` or `d(0) = −b_l` to within 1e-9 `x_s`, as a
//! symmetric grid can place one) is moved 2e-9 `x_s` above it: on the surface with no
//! rate the contact state the motion starts in is undefined and the integrator stops
//! (grazing). Where the integration of a start stops for another reason it is counted
//! as failed, with the reason, and the census goes on.

use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::f64::consts::TAU;

use super::{BacklashReference, ContactOrbit, OrbitGuess};
use crate::contact::Backlash;
use crate::error::{Error, Result};
use crate::model::check_speed;
use crate::time::switched::Engine;

/// The longest period, in mesh cycles, a census looks for.
pub const MAX_CENSUS_PERIOD: usize = 8;
/// A state this close (scaled) to the state `ν` cycles before starts Newton at period
/// `ν`; the orbit Newton returns must be this close to the state too (as in `settle`).
const NEAR: f64 = 1e-2;
/// Scaled distance under which two section states are one point of one orbit.
const SAME: f64 = 1e-6;
/// Cycles to wait after a Newton attempt that was not accepted.
const RETRY: usize = 8;
/// A start within this many static deflections of a contact surface is moved off it
/// ([`BacklashReference::census`]); far below what a grid resolves.
const OFF_SURFACE: f64 = 1e-9;

/// The initial states of a census: a `points × points` grid of mesh deflections
/// `δ(0)` (m) and their rates `dδ/dt(0)` (m/s), at `τ = 0` of the mesh cycle, both
/// ends included.
#[derive(Clone, Debug, PartialEq)]
pub struct StartGrid {
    /// Lowest and highest `δ(0)`, m.
    pub delta: [f64; 2],
    /// Lowest and highest `dδ/dt(0)`, m/s.
    pub velocity: [f64; 2],
    /// Points along each axis (at least 2).
    pub points: usize,
}

impl StartGrid {
    /// Checks that both ranges are finite and increasing and that there are at least 2
    /// points per axis (at most 1,000).
    pub fn validate(&self) -> Result<()> {
        for (key, [lo, hi]) in [("delta", self.delta), ("velocity", self.velocity)] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(Error::invalid(
                    key,
                    alloc::format!(
                        "needs two finite values, the first below the second, got {lo}:{hi}"
                    ),
                ));
            }
        }
        if !(2..=1000).contains(&self.points) {
            return Err(Error::invalid(
                "grid",
                alloc::format!("needs 2 to 1000 points per axis, got {}", self.points),
            ));
        }
        Ok(())
    }

    /// The starts `(δ(0), dδ/dt(0))` in SI units, `δ` the outer index: start `i·points + j`
    /// has the `i`-th deflection and the `j`-th rate, counted from the lowest.
    pub fn states(&self) -> Vec<[f64; 2]> {
        let at =
            |[lo, hi]: [f64; 2], i: usize| lo + (hi - lo) * i as f64 / (self.points - 1) as f64;
        let mut s = Vec::with_capacity(self.points * self.points);
        for i in 0..self.points {
            for j in 0..self.points {
                s.push([at(self.delta, i), at(self.velocity, j)]);
            }
        }
        s
    }
}

/// Settings of a census.
#[derive(Clone, Debug, PartialEq)]
pub struct CensusOptions {
    /// The longest period `ν` looked for, mesh cycles (1 to [`MAX_CENSUS_PERIOD`]).
    pub max_period: usize,
    /// Mesh cycles each start is followed at most.
    pub max_cycles: usize,
}

impl Default for CensusOptions {
    /// Periods up to 4, at most [`super::MAX_SETTLE_CYCLES`] cycles per start.
    fn default() -> Self {
        CensusOptions {
            max_period: 4,
            max_cycles: super::MAX_SETTLE_CYCLES,
        }
    }
}

impl CensusOptions {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_CENSUS_PERIOD).contains(&self.max_period) {
            return Err(Error::invalid(
                "max_period",
                alloc::format!(
                    "must be 1 to {MAX_CENSUS_PERIOD} mesh cycles, got {}",
                    self.max_period
                ),
            ));
        }
        if self.max_cycles == 0 {
            return Err(Error::invalid("max_cycles", "must be at least 1"));
        }
        Ok(())
    }
}

/// Where the motion from one start went.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It settled on [`Census::attractors`]`[attractor]` after `cycles` mesh cycles.
    Settled {
        /// Index into [`Census::attractors`].
        attractor: usize,
        /// Mesh cycles followed until the orbit was accepted.
        cycles: usize,
    },
    /// No stable orbit of period up to `max_period` was reached within `max_cycles`:
    /// the motion is of a longer period, not periodic (quasi-periodic, chaotic), or
    /// still settling.
    Unsettled,
    /// The integration stopped (for instance at more contact switches in one cycle than
    /// the integrator allows); the reason.
    Failed(String),
}

impl Outcome {
    /// `settled`, `unsettled` or `failed`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Settled { .. } => "settled",
            Outcome::Unsettled => "unsettled",
            Outcome::Failed(_) => "failed",
        }
    }
}

/// One attractor: a stable periodic orbit and the starts that settle on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Attractor {
    /// The orbit, with its shortest period `ν` ([`ContactOrbit::subharmonic`]).
    pub orbit: ContactOrbit,
    /// Its `ν` states `(δ, δ′)` at `τ = 0, 1, …, ν − 1` (m, m per unit `τ`).
    pub section: Vec<[f64; 2]>,
    /// How many starts settle on it.
    pub starts: usize,
}

/// The result of [`BacklashReference::census`].
#[derive(Clone, Debug, PartialEq)]
pub struct Census {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Mesh period `t_c`, s.
    pub mesh_period: f64,
    /// The contact law the orbits were computed with (their
    /// [`ContactOrbit::contact`] metrics take it).
    pub law: Backlash,
    /// The starts `(δ(0), dδ/dt(0))`, m and m/s, in the order of [`StartGrid::states`].
    pub starts: Vec<[f64; 2]>,
    /// Where each start went, in the same order.
    pub outcomes: Vec<Outcome>,
    /// The stable orbits found, by period, then by the share of the period on the drive
    /// flank (most first: the orbit that keeps contact leads), then by `δ(0)`.
    pub attractors: Vec<Attractor>,
}

impl Census {
    /// Starts that settled on no orbit of period up to `max_period`.
    pub fn unsettled(&self) -> usize {
        self.outcomes
            .iter()
            .filter(|o| matches!(o, Outcome::Unsettled))
            .count()
    }

    /// Starts whose integration stopped.
    pub fn failed(&self) -> usize {
        self.outcomes
            .iter()
            .filter(|o| matches!(o, Outcome::Failed(_)))
            .count()
    }
}

/// What following one start gave: an attractor (with `starts` 0) and the cycles it
/// took, or why not.
enum Followed {
    Orbit(alloc::boxed::Box<Attractor>, usize),
    Unsettled,
    Failed(String),
}

/// `items` in the order `order` (a permutation of their indices: `order[r]` is the item
/// that goes to place `r`), and each settled outcome's index moved with its item.
pub(super) fn reorder<T>(items: Vec<T>, order: &[usize], outcomes: &mut [Outcome]) -> Vec<T> {
    let mut rank = alloc::vec![0; order.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    for o in outcomes.iter_mut() {
        if let Outcome::Settled { attractor, .. } = o {
            *attractor = rank[*attractor];
        }
    }
    let mut slots: Vec<Option<T>> = items.into_iter().map(Some).collect();
    order.iter().filter_map(|&i| slots[i].take()).collect()
}

impl BacklashReference<'_> {
    /// The default grid of a census at `rpm`: `δ(0)` from `2 x_s` beyond the back flank
    /// (or beyond `10 x_s` of separation when the backlash is larger) to `10 x_s`,
    /// `dδ/dt(0)` within `±6 x_s ω_m` (the rate of a motion of amplitude `6 x_s` at the
    /// mesh frequency `ω_m = 2π/t_c`), both about the mean static error; `x_s = F_e/k_m`.
    /// These cover the orbits of the resonances (docs/contact.md: amplitudes up to about
    /// `5 x_s`).
    pub fn default_grid(&self, rpm: f64, points: usize) -> Result<StartGrid> {
        check_speed("speed_rpm", rpm)?;
        let x_s = self.x_s();
        let eps = self
            .model
            .static_error
            .as_ref()
            .map_or(0.0, |(e, _)| e.mean());
        let gap = self.law.backlash.min(10.0 * x_s);
        let omega = TAU / self.model.mesh_period_rpm(rpm);
        let grid = StartGrid {
            delta: [eps - gap - 2.0 * x_s, eps + 10.0 * x_s],
            velocity: [-6.0 * x_s * omega, 6.0 * x_s * omega],
            points,
        };
        grid.validate()?;
        Ok(grid)
    }

    /// The stable periodic orbits the motion at `rpm` settles on from the starts of
    /// `grid`, each with the number of starts it attracts, and where every start went
    /// (see the module documentation). The starts are followed in parallel (with `std`);
    /// the result does not depend on the number of threads.
    pub fn census(&self, rpm: f64, grid: &StartGrid, opts: &CensusOptions) -> Result<Census> {
        self.census_with(rpm, grid, opts, &|| true)?
            .ok_or_else(|| Error::invalid("census", "stopped, though nothing asked it to stop"))
    }

    /// [`BacklashReference::census`] that calls `progress` after each start it has
    /// followed (from the thread that followed it) and stops when it returns `false`:
    /// the starts not yet begun are skipped and the answer is `None`. For a progress bar,
    /// and for a caller that must be able to interrupt a long census (one start takes up
    /// to `max_cycles` mesh cycles, about 0.2 s at the default).
    pub fn census_with(
        &self,
        rpm: f64,
        grid: &StartGrid,
        opts: &CensusOptions,
        progress: &(dyn Fn() -> bool + Sync),
    ) -> Result<Option<Census>> {
        use core::sync::atomic::{AtomicBool, Ordering};
        check_speed("speed_rpm", rpm)?;
        grid.validate()?;
        opts.validate()?;
        let t_c = self.model.mesh_period_rpm(rpm);
        let starts = grid.states();
        let stop = AtomicBool::new(false);
        let follow = |s: &[f64; 2]| {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let f = self.follow(rpm, [s[0], s[1] * t_c], opts)?;
            if !progress() {
                stop.store(true, Ordering::Relaxed);
            }
            Ok(Some(f))
        };
        #[cfg(feature = "std")]
        let followed: Vec<Result<Option<Followed>>> = {
            use rayon::prelude::*;
            starts.par_iter().with_max_len(1).map(follow).collect()
        };
        #[cfg(not(feature = "std"))]
        let followed: Vec<Result<Option<Followed>>> = starts.iter().map(follow).collect();
        if stop.load(Ordering::Relaxed) {
            return Ok(None);
        }

        let mut attractors: Vec<Attractor> = Vec::new();
        let mut outcomes = Vec::with_capacity(starts.len());
        for f in followed {
            let Some(f) = f? else {
                return Ok(None);
            };
            outcomes.push(match f {
                Followed::Orbit(found, cycles) => {
                    let attractor = match attractors.iter().position(|a| self.same(a, &found)) {
                        Some(i) => i,
                        None => {
                            attractors.push(self.canonical(rpm, *found));
                            attractors.len() - 1
                        }
                    };
                    attractors[attractor].starts += 1;
                    Outcome::Settled { attractor, cycles }
                }
                Followed::Unsettled => Outcome::Unsettled,
                Followed::Failed(reason) => Outcome::Failed(reason),
            });
        }
        // a presentation order that does not depend on which start found an orbit first
        let mut order: Vec<usize> = (0..attractors.len()).collect();
        order.sort_by(|&a, &b| {
            let (a, b) = (&attractors[a].orbit, &attractors[b].orbit);
            a.subharmonic
                .cmp(&b.subharmonic)
                .then(a.drive_fraction.total_cmp(&b.drive_fraction).reverse())
                .then(a.x0[0].total_cmp(&b.x0[0]))
        });
        let attractors = reorder(attractors, &order, &mut outcomes);
        Ok(Some(Census {
            speed_rpm: rpm,
            mesh_period: t_c,
            law: self.law,
            starts,
            outcomes,
            attractors,
        }))
    }

    /// `x_s = F_e/k_m`, m: the scale of `δ` (and `2π x_s` of `δ′`).
    fn x_s(&self) -> f64 {
        self.model.f_e / self.model.mean_mesh_stiffness()
    }

    /// The scaled max-norm distance of two states: `δ` over `x_s`, `δ′` over `2π x_s`.
    pub(super) fn distance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        let x_s = self.x_s();
        ((a[0] - b[0]).abs() / x_s).max((a[1] - b[1]).abs() / (TAU * x_s))
    }

    /// Whether `found` is the attractor `a`: one's period divides the other's (an orbit
    /// whose shorter period Newton did not confirm is still the same orbit) and they
    /// share a section point.
    fn same(&self, a: &Attractor, found: &Attractor) -> bool {
        let (p, q) = (a.orbit.subharmonic, found.orbit.subharmonic);
        (p.is_multiple_of(q) || q.is_multiple_of(p))
            && a.section
                .iter()
                .any(|x| found.section.iter().any(|y| self.distance(*x, *y) <= SAME))
    }

    /// The states of `orbit` at `τ = 0, 1, …, ν − 1`.
    fn section(&self, rpm: f64, orbit: &ContactOrbit) -> Result<Vec<[f64; 2]>> {
        let mut points = alloc::vec![orbit.x0];
        let mut x = orbit.x0;
        for _ in 1..orbit.subharmonic {
            x = self.monodromy(rpm, x, 1)?.x_end;
            points.push(x);
        }
        Ok(points)
    }

    /// `a` started at its section point of lowest `δ`, so that what is reported of an
    /// orbit of period 2 or more (its state at `τ = 0`, the phases of its harmonics) does
    /// not depend on the start that found it: closed again by Newton from that point
    /// (kept as it is where Newton does not confirm it).
    fn canonical(&self, rpm: f64, a: Attractor) -> Attractor {
        let k = (0..a.section.len())
            .min_by(|&i, &j| a.section[i][0].total_cmp(&a.section[j][0]))
            .unwrap_or(0);
        if k == 0 {
            return a;
        }
        match self.orbit(rpm, &OrbitGuess::State(a.section[k]), a.orbit.subharmonic) {
            Ok(o) if o.stability.stable && self.distance(o.x0, a.section[k]) <= SAME => {
                let mut section = a.section[k..].to_vec();
                section.extend_from_slice(&a.section[..k]);
                section[0] = o.x0;
                Attractor {
                    orbit: o,
                    section,
                    starts: a.starts,
                }
            }
            _ => a,
        }
    }

    /// The motion from `x0 = (δ, δ′)` (m, m per unit `τ`) until it settles, moved off
    /// a contact surface it starts on (see the module documentation).
    fn follow(&self, rpm: f64, x0: [f64; 2], opts: &CensusOptions) -> Result<Followed> {
        let sys = self.system(rpm)?;
        let mut engine = Engine::new(&sys, &self.shooting)?;
        let x0 = self.off_surface(x0);
        let p = opts.max_period;
        let mut ring = alloc::vec![x0; p + 1];
        let mut x = x0;
        let mut next_try = 0;
        for c in 1..=opts.max_cycles {
            x = match engine.advance(&x, 1) {
                Ok(f) => [f[0], f[1]],
                Err(e) => return Ok(Followed::Failed(e.to_string())),
            };
            if !x.iter().all(|v| v.is_finite()) {
                return Ok(Followed::Failed("the state became non-finite".to_string()));
            }
            ring[c % (p + 1)] = x;
            if c < next_try {
                continue;
            }
            for nu in 1..=p.min(c) {
                if self.distance(x, ring[(c - nu) % (p + 1)]) > NEAR {
                    continue;
                }
                next_try = c + RETRY;
                let Ok(o) = self.orbit_on(rpm, &sys, &mut engine, x, nu) else {
                    continue;
                };
                if o.stability.stable && self.distance(o.x0, x) <= NEAR {
                    let orbit = self.shortest_period(rpm, o);
                    return Ok(match self.section(rpm, &orbit) {
                        Ok(section) => Followed::Orbit(
                            alloc::boxed::Box::new(Attractor {
                                orbit,
                                section,
                                starts: 0,
                            }),
                            c,
                        ),
                        Err(e) => Followed::Failed(e.to_string()),
                    });
                }
            }
        }
        Ok(Followed::Unsettled)
    }

    /// `orbit` with its shortest period: the same orbit closed over a divisor `d` of its
    /// `ν` cycles where it returns to its start after `d` cycles (as it is where that
    /// cannot be confirmed).
    fn shortest_period(&self, rpm: f64, orbit: ContactOrbit) -> ContactOrbit {
        let nu = orbit.subharmonic;
        for d in (1..nu).filter(|d| nu.is_multiple_of(*d)) {
            let Ok(flow) = self.monodromy(rpm, orbit.x0, d) else {
                continue;
            };
            if self.distance(flow.x_end, orbit.x0) > SAME {
                continue;
            }
            if let Ok(short) = self.orbit(rpm, &OrbitGuess::State(orbit.x0), d)
                && short.stability.stable
                && self.distance(short.x0, orbit.x0) <= SAME
            {
                return short;
            }
        }
        orbit
    }

    /// `x0` moved `2 OFF_SURFACE x_s` above a contact surface it lies within
    /// `OFF_SURFACE x_s` of.
    fn off_surface(&self, x0: [f64; 2]) -> [f64; 2] {
        let x_s = self.x_s();
        let (eps, _) = self.model.static_error_at(0.0);
        let d = x0[0] - eps;
        if d.abs() <= OFF_SURFACE * x_s || (d + self.law.backlash).abs() <= OFF_SURFACE * x_s {
            [x0[0] + 2.0 * OFF_SURFACE * x_s, x0[1]]
        } else {
            x0
        }
    }
}
