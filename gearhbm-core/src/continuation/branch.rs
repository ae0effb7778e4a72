//! What a continuation returns: the points of the branch and why it ended.

use alloc::vec::Vec;
use nalgebra::DVector;

/// One point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// `u`.
    pub u: DVector<f64>,
    /// `λ`.
    pub lambda: f64,
    /// Unit tangent `(du/ds, dλ/ds)` (length `n + 1`), oriented along the branch.
    pub tangent: DVector<f64>,
    /// Arclength from the start (sum of the chords between accepted points).
    pub arclength: f64,
    /// Newton iterations its corrector took.
    pub iterations: usize,
    /// Whether this point is a located fold (`dλ/ds = 0` to the search tolerance).
    pub fold: bool,
}

impl BranchPoint {
    /// `dλ/ds`, the last tangent component.
    pub fn dlambda_ds(&self) -> f64 {
        self.tangent[self.tangent.len() - 1]
    }
}

/// Why the continuation stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    /// `λ` reached a bound of the interval; the last point lies on it.
    Bound {
        /// The bound reached.
        lambda: f64,
    },
    /// The branch has [`super::ContinuationOptions::max_points`] points.
    MaxPoints,
    /// The corrector failed at the smallest step (a branch point, a singular problem, or
    /// a residual that cannot be evaluated beyond the last point).
    StepTooSmall {
        /// `λ` of the last accepted point.
        lambda: f64,
    },
    /// The progress callback asked to stop.
    Cancelled,
}

/// A continued branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// Points in the order of the arclength (the start first).
    pub points: Vec<BranchPoint>,
    /// Why it ended.
    pub stop: StopReason,
}

impl Branch {
    /// Indices of the fold points.
    pub fn folds(&self) -> Vec<usize> {
        self.points
            .iter()
            .enumerate()
            .filter(|(_, p)| p.fold)
            .map(|(i, _)| i)
            .collect()
    }
}
