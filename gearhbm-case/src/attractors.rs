//! The attractors of the backlash model at one speed (docs/contact.md): which stable
//! periodic orbits the motion settles on from a grid of initial states, each with the
//! share of the grid it attracts.

use gearhbm_core::contact::ContactModel;
use gearhbm_core::contact::shooting::{Census, CensusOptions, StartGrid};
use gearhbm_core::error::Error;

use crate::case::Case;
use crate::engine::reference;
use crate::error::{CaseError, Result};

/// Settings of [`Case::attractors`].
#[derive(Clone, Debug, PartialEq)]
pub struct AttractorOptions {
    /// Starts per axis of the grid of initial states (at least 2; `points²` starts).
    pub points: usize,
    /// Range of `δ(0)`, m; `None`: the default of
    /// [`gearhbm_core::contact::shooting::BacklashReference::default_grid`] (from beyond
    /// the back flank to ten static deflections).
    pub delta: Option<[f64; 2]>,
    /// Range of `dδ/dt(0)`, m/s; `None`: the default (the rates of a motion of six static
    /// deflections at the mesh frequency).
    pub velocity: Option<[f64; 2]>,
    /// DTE harmonics of each orbit's fundamental `1/(ν t_c)` to report.
    pub harmonics: usize,
    /// Longest period looked for and the cycles each start is followed.
    pub census: CensusOptions,
}

impl Default for AttractorOptions {
    /// 15 × 15 starts over the default ranges, 8 harmonics, periods up to 4 mesh cycles,
    /// at most 4,000 cycles per start.
    fn default() -> Self {
        AttractorOptions {
            points: 15,
            delta: None,
            velocity: None,
            harmonics: 8,
            census: CensusOptions::default(),
        }
    }
}

impl Case {
    /// The stable periodic orbits of `[contact] model = "backlash"` at `rpm` and their
    /// basins, from the motion in time (the event-located shooting reference) started at
    /// every point of a grid of initial states. Each attractor's DTE has
    /// `opts.harmonics` harmonics of its own fundamental `1/(ν t_c)`. Where several
    /// stable orbits coexist, `solve` reports one of them; this says which there are and
    /// how much of the grid each one draws.
    pub fn attractors(&self, rpm: f64, opts: &AttractorOptions) -> Result<Census> {
        let stopped = || {
            self.model_error(Error::invalid(
                "attractors",
                "stopped, though nothing asked it to stop",
            ))
        };
        self.attractors_with(rpm, opts, &|| true)?
            .ok_or_else(stopped)
    }

    /// [`Case::attractors`] that calls `progress` after each start it has followed (from
    /// the thread that followed it; `opts.points²` calls in all) and stops when it
    /// returns `false`, with `None` (`BacklashReference::census_with`).
    pub fn attractors_with(
        &self,
        rpm: f64,
        opts: &AttractorOptions,
        progress: &(dyn Fn() -> bool + Sync),
    ) -> Result<Option<Census>> {
        let model_err = |source| self.model_error(source);
        let ContactModel::Backlash(law) = *self.contact() else {
            return Err(model_err(Error::invalid(
                "contact.model",
                "attractors follows the motion of the backlash model: set [contact] model = \"backlash\" (the linear model has one periodic response per speed: use solve)",
            )));
        };
        if opts.harmonics == 0 {
            return Err(model_err(Error::invalid("harmonics", "must be at least 1")));
        }
        self.model()
            .check_speed("speed_rpm", rpm)
            .map_err(model_err)?;
        let err = |source| CaseError::Solve { rpm, source };
        let r = reference(self.model(), law, opts.harmonics).map_err(model_err)?;
        let default = r.default_grid(rpm, opts.points).map_err(model_err)?;
        let grid = StartGrid {
            delta: opts.delta.unwrap_or(default.delta),
            velocity: opts.velocity.unwrap_or(default.velocity),
            points: opts.points,
        };
        grid.validate().map_err(model_err)?;
        opts.census.validate().map_err(model_err)?;
        r.census_with(rpm, &grid, &opts.census, progress)
            .map_err(err)
    }
}
