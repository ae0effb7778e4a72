//! A sweep's speeds in chunks, handed on in the order given; while a plan's deferred
//! decomposition is built on one thread, the other threads solve and answer the chunks
//! ahead that do not need it.

use gearhbm_core::response::Responder;
use gearhbm_core::sweep::SweepPlan;
use rayon::prelude::*;

use crate::case::Case;
use crate::error::{CaseError, Result};
use crate::responders::Responders;
use crate::run::Solved;

/// Speeds solved together before their responses are handed on: enough for both cores,
/// few enough that a long sweep holds little in memory.
const CHUNK: usize = 256;

/// Chunks answered ahead of the sink while the deferred decomposition is built: the
/// largest (`N = 64`, about 40 ms on one core) takes as long as some four to five chunks
/// of the other speeds on one core (8-10 ms each, nasa-like at 500–6,000 rpm); twice
/// that for a margin. It bounds the responses held.
const LOOKAHEAD: usize = 10;

/// Chunks taken ahead at most, answered or left for later (a chunk left whole holds
/// nothing but its slots): bounds what a long wait for the decomposition holds.
const AHEAD_MAX: usize = 4 * LOOKAHEAD;

/// One speed (rpm) and whether to wait for the deferred decomposition.
type SolveFn<'p> = &'p (dyn Fn(f64, bool) -> Result<Option<Solved>> + Sync);
/// The responses of a chunk's solutions by one responder.
type RespondFn<'p, T> = &'p (dyn Fn(Vec<Solved>, &Responder<'_>) -> Result<Vec<T>> + Sync);

/// The stages of one speed and one chunk.
pub(crate) struct Stages<'p, 's, T> {
    pub case: &'s Case,
    pub plan: Option<&'p SweepPlan<'s>>,
    /// One speed (rpm); `wait = false` gives `None` for a speed that needs the deferred
    /// decomposition before it is built ([`SweepPlan::try_point`]).
    pub solve: SolveFn<'p>,
    /// The responses of a chunk's solutions, by a responder prepared for their highest
    /// order; an error is that of the first response in order that fails.
    pub respond: RespondFn<'p, T>,
}

/// A chunk taken ahead of the sink.
enum Ahead<T> {
    /// Answered.
    Done(Vec<T>),
    /// Some speeds wait for the deferred decomposition, or failed and are solved again
    /// in order, so that the error returned is the one a serial run returns.
    Pending(Vec<Option<Solved>>),
    /// The error of its responses, returned when the sink reaches it.
    Failed(CaseError),
}

/// The values in order, or the error of the first that failed (a parallel `collect`
/// into a `Result` returns whichever failed first in time).
pub(crate) fn in_order<V>(each: Vec<Result<V>>) -> Result<Vec<V>> {
    each.into_iter().collect()
}

impl<T: Send> Stages<'_, '_, T> {
    /// Solves and answers every speed, handing the responses to `sink` in the order of
    /// `speeds`; the first error in that order stops it (those of the plan's other
    /// decompositions and then of its deferred one, if they fail, before any).
    pub(crate) fn run(
        &self,
        speeds: &[f64],
        responders: &mut Responders<'_>,
        mut sink: impl FnMut(T) -> Result<()>,
    ) -> Result<()> {
        let chunks: Vec<&[f64]> = speeds.chunks(CHUNK).collect();
        let ahead = match self.plan.filter(|p| p.is_deferred()) {
            Some(plan) => {
                let (built, ahead) = rayon::join(
                    || plan.build_deferred(),
                    || {
                        plan.build_others()
                            .map(|()| self.ahead(plan, &chunks, responders))
                    },
                );
                // a serial plan builds the others before the deferred one
                let ahead = ahead.map_err(|e| self.case.model_error(e))?;
                built.map_err(|e| self.case.model_error(e))?;
                ahead
            }
            None => Vec::new(),
        };
        let taken = ahead.len();
        for (a, chunk) in ahead.into_iter().zip(&chunks) {
            let answered = match a {
                Ahead::Done(v) => v,
                Ahead::Failed(e) => return Err(e),
                Ahead::Pending(solved) => {
                    let solved = solved
                        .into_par_iter()
                        .zip(chunk.par_iter())
                        .map(|(s, &rpm)| match s {
                            Some(s) => Ok(s),
                            None => self.solved(rpm),
                        })
                        .collect();
                    self.answer(in_order(solved)?, responders)?
                }
            };
            answered.into_iter().try_for_each(&mut sink)?;
        }
        for chunk in &chunks[taken..] {
            let solved = chunk.par_iter().map(|&rpm| self.solved(rpm)).collect();
            self.answer(in_order(solved)?, responders)?
                .into_iter()
                .try_for_each(&mut sink)?;
        }
        Ok(())
    }

    /// Chunks from the first, while `plan`'s deferred decomposition is being built, up
    /// to [`LOOKAHEAD`] answered ones, [`AHEAD_MAX`] in all, or a failed one.
    fn ahead(
        &self,
        plan: &SweepPlan<'_>,
        chunks: &[&[f64]],
        responders: &mut Responders<'_>,
    ) -> Vec<Ahead<T>> {
        let mut out = Vec::new();
        let mut answered = 0;
        for chunk in chunks.iter().take(AHEAD_MAX) {
            if answered == LOOKAHEAD || !plan.is_deferred() {
                break;
            }
            let a = self.take(chunk, responders);
            answered += usize::from(matches!(a, Ahead::Done(_)));
            let failed = matches!(a, Ahead::Failed(_));
            out.push(a);
            if failed {
                break;
            }
        }
        out
    }

    /// One chunk ahead of the sink. Its first and last speed are tried first: where one
    /// of them waits for the deferred decomposition, most of the chunk would (the order
    /// a speed needs changes monotonically along most sweeps), so the rest is left for
    /// later rather than half-solved now. A speed that fails is left for later too.
    fn take(&self, chunk: &[f64], responders: &mut Responders<'_>) -> Ahead<T> {
        let last = chunk.len() - 1;
        let try_at = |rpm: f64| (self.solve)(rpm, false).ok().flatten();
        let (first, end) = rayon::join(
            || try_at(chunk[0]),
            || if last > 0 { try_at(chunk[last]) } else { None },
        );
        let waits = first.is_none() || (last > 0 && end.is_none());
        let mut solved: Vec<Option<Solved>> = Vec::with_capacity(chunk.len());
        solved.push(first);
        if waits {
            solved.extend((1..last).map(|_| None));
        } else {
            let inner: Vec<Option<Solved>> = chunk[1..last.max(1)]
                .par_iter()
                .map(|&rpm| try_at(rpm))
                .collect();
            solved.extend(inner);
        }
        if last > 0 {
            solved.push(end);
        }
        if solved.iter().any(Option::is_none) {
            return Ahead::Pending(solved);
        }
        match self.answer(solved.into_iter().flatten().collect(), responders) {
            Ok(v) => Ahead::Done(v),
            Err(e) => Ahead::Failed(e),
        }
    }

    /// One speed, waiting for the deferred decomposition where it needs it.
    fn solved(&self, rpm: f64) -> Result<Solved> {
        (self.solve)(rpm, true)?.ok_or_else(|| CaseError::Solve {
            rpm,
            source: gearhbm_core::error::Error::invalid(
                "sweep",
                "the speed waited for a decomposition that was not built",
            ),
        })
    }

    /// The responses of one chunk.
    fn answer(&self, solved: Vec<Solved>, responders: &mut Responders<'_>) -> Result<Vec<T>> {
        let order = solved.iter().map(Solved::order).max().unwrap_or(1);
        let responder = responders.for_order(order)?;
        (self.respond)(solved, responder)
    }
}
