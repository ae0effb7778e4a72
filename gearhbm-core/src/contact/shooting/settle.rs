//! The stable periodic orbit a transient settles on: what a gear pair does when the
//! orbit it was on ceases to exist (past a fold, on run-up or run-down) or is unstable.

use super::{BacklashReference, ContactOrbit, OrbitGuess};
use crate::error::{Error, Result};
use crate::time::switched::Engine;

/// Mesh cycles a transient is followed at most before [`BacklashReference::settle`] is
/// given up: the callers' limit (run-up/run-down after a jump, the shooting reference
/// and the harmonic balance where Newton from the linear state fails).
pub const MAX_SETTLE_CYCLES: usize = 4000;

/// Periods `ν t_c` integrated between two attempts to close the orbit by Newton.
const CHUNK: usize = 8;
/// The transient's state must be this close to the stable orbit Newton reaches from it
/// (in the scaled state `(δ/x_s, δ′/(2π x_s))`, `x_s = F_e/k_m`), so that the orbit is
/// the one the motion tends to and not one Newton found elsewhere. At the multipliers of
/// the cases in docs/contact.md (|μ| ≤ 0.8) this costs a few more chunks at most.
const NEAR: f64 = 1e-2;
/// Newton is tried only when the state has come back to within this much (scaled as
/// [`NEAR`]) of itself over the orbit's period: far above `NEAR`, so that a state within
/// `NEAR` of a stable orbit passes it wherever the largest multiplier exceeds 0.05 (the
/// state a period before is within about `NEAR/|μ|` of the orbit); a faster contraction
/// passes it a chunk later.
const NEAR_RETURN: f64 = 0.25;

impl BacklashReference<'_> {
    /// The stable orbit of period `periods` (`ν`) mesh cycles that the motion from
    /// `from` settles on at `rpm`: the flow is integrated `8ν` mesh cycles at a time
    /// (contact switches as events, docs/contact-reference.md); after each chunk Newton
    /// closes an orbit from the current state, which is accepted when it is stable and
    /// within 1e-2 of that state (scaled by the mean static deflection). An
    /// [`Error::Convergence`] after `max_cycles` mesh cycles without one: the motion is
    /// of another period, not periodic, or still far from settled.
    pub fn settle(
        &self,
        rpm: f64,
        from: &OrbitGuess,
        periods: usize,
        max_cycles: usize,
    ) -> Result<ContactOrbit> {
        if periods == 0 {
            return Err(Error::invalid("solver.subharmonic", "must be at least 1"));
        }
        let mut x = self.guess_state(rpm, from, periods)?;
        let sys = self.system(rpm)?;
        // one engine for the whole transient and its Newton attempts: every chunk
        // meets the same grid steps
        let mut engine = Engine::new(&sys, &self.shooting)?;
        let mut cycles = 0;
        while cycles < max_cycles {
            let end = engine.advance(&x, (CHUNK - 1) * periods)?;
            let before = [end[0], end[1]];
            let end = engine.advance(&before, periods)?;
            x = [end[0], end[1]];
            cycles += CHUNK * periods;
            // Newton only where the motion nearly repeats over a period: one that does
            // not settle (undamped, quasi-periodic, of another period) cost a Newton
            // attempt per chunk, 500 in all, minutes on an undamped pair
            if self.distance(x, before) <= NEAR_RETURN
                && let Ok(o) = self.orbit_on(rpm, &sys, &mut engine, x, periods)
                && o.stability.stable
                && self.distance(o.x0, x) <= NEAR
            {
                return Ok(o);
            }
        }
        Err(Error::convergence(
            "transient",
            alloc::format!(
                "no stable orbit of period {periods} mesh cycles reached at {rpm} rpm within {max_cycles} cycles (the motion may be of another period, or not periodic)"
            ),
        ))
    }
}
