//! The responders of a sweep, one per prepared order.

use gearhbm_core::bearings::Bearings;
use gearhbm_core::response::Responder;

use crate::case::Case;
use crate::error::Result;

/// [`Responder`]s prepared for solutions up to powers of two of the order, built on
/// first use and kept. A chunk of a sweep is answered by the one of its own highest
/// order, so its responses do not depend on which chunks came before it (the exact
/// series a responder holds are computed to its own highest harmonic, and their
/// quadrature, hence their round-off, depends on it).
pub(crate) struct Responders<'a> {
    case: &'a Case,
    bearings: Option<&'a Bearings>,
    /// Whether the responses have loads (else one responder of order 1 does).
    loads: bool,
    /// The highest order the engine returns.
    cap: usize,
    /// `H` of [`Responder::new_to`] (`usize::MAX`: whole responses).
    harmonics: usize,
    built: Vec<(usize, Responder<'a>)>,
}

impl<'a> Responders<'a> {
    pub(crate) fn new(
        case: &'a Case,
        bearings: Option<&'a Bearings>,
        loads: bool,
        cap: usize,
        harmonics: usize,
    ) -> Self {
        Responders {
            case,
            bearings,
            loads,
            cap,
            harmonics,
            built: Vec::new(),
        }
    }

    /// The responder for solutions of order up to `order`: prepared to the power of two
    /// at or above it (at most the engine's highest order), so a sweep builds few.
    pub(crate) fn for_order(&mut self, order: usize) -> Result<&Responder<'a>> {
        let key = if self.loads {
            order.next_power_of_two().min(self.cap.max(order))
        } else {
            1
        };
        let i = match self.built.iter().position(|(k, _)| *k == key) {
            Some(i) => i,
            None => {
                let c = self.case;
                let h = self.harmonics.min(key);
                let r = Responder::new_to(c.model(), self.bearings, c.contact(), key, h)
                    .map_err(|e| c.model_error(e))?;
                self.built.push((key, r));
                self.built.len() - 1
            }
        };
        Ok(&self.built[i].1)
    }
}
