//! Why a continued branch ended, as the command line and Python report it.

use gearhbm_core::continuation::StopReason;

/// Points a branch may have unless told otherwise (`gearhbm continue --max-points`).
pub const DEFAULT_MAX_POINTS: usize = 2000;

/// Why a branch of [`crate::Case::continue_branch_with`] ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BranchEnd {
    /// The speed reached the end speed.
    Reached,
    /// The speed reached the other bound the branch may visit (past a fold, beyond the
    /// start: the start speed divided or multiplied by 2–4) at this speed, rpm.
    SpeedBound(f64),
    /// The branch has the most points allowed; the last at this speed, rpm.
    PointLimit(f64),
    /// The corrector failed at the smallest step beyond the point at this speed, rpm (a
    /// branch point, or a solution the method cannot follow further).
    CorrectorFailed(f64),
    /// The branch met another one at this speed, rpm ([`crate::Branch::branch_point`]).
    BranchPoint(f64),
    /// The progress callback stopped it.
    Cancelled,
}

impl BranchEnd {
    /// The end of a branch whose continuation stopped for `stop` at its last point's
    /// speed `last_rpm`, having reached the end speed or not, and met another branch at
    /// `branch_point` or not.
    pub fn of(stop: &StopReason, reached: bool, last_rpm: f64, branch_point: Option<f64>) -> Self {
        if reached {
            return BranchEnd::Reached;
        }
        if let Some(rpm) = branch_point {
            return BranchEnd::BranchPoint(rpm);
        }
        match stop {
            StopReason::Bound { .. } => BranchEnd::SpeedBound(last_rpm),
            StopReason::MaxPoints => BranchEnd::PointLimit(last_rpm),
            StopReason::StepTooSmall { .. } => BranchEnd::CorrectorFailed(last_rpm),
            StopReason::Cancelled => BranchEnd::Cancelled,
        }
    }

    /// The name in the JSON output and in Python (`"reached"`, `"speed_bound"`,
    /// `"point_limit"`, `"corrector_failed"`, `"branch_point"`, `"cancelled"`).
    pub fn name(&self) -> &'static str {
        match self {
            BranchEnd::Reached => "reached",
            BranchEnd::SpeedBound(_) => "speed_bound",
            BranchEnd::PointLimit(_) => "point_limit",
            BranchEnd::CorrectorFailed(_) => "corrector_failed",
            BranchEnd::BranchPoint(_) => "branch_point",
            BranchEnd::Cancelled => "cancelled",
        }
    }

    /// Why a branch that did not reach `to_rpm` stopped, in a sentence for a user; `None`
    /// when it reached it.
    pub fn warning(&self, to_rpm: f64, points: usize) -> Option<String> {
        let why = match self {
            BranchEnd::Reached => return None,
            BranchEnd::SpeedBound(rpm) => format!(
                "it turned back past its start and left the speeds it may visit at {rpm:.1} rpm"
            ),
            BranchEnd::PointLimit(rpm) => format!(
                "it has the most points allowed ({points}) at {rpm:.1} rpm; give --max-points (max_points in Python) to go on"
            ),
            BranchEnd::CorrectorFailed(rpm) => format!(
                "the corrector failed at the smallest step beyond {rpm:.1} rpm (a branch point, or a solution this method cannot follow further: try the other method)"
            ),
            BranchEnd::BranchPoint(rpm) => {
                format!(
                    "it met another branch at {rpm:.1} rpm (the linear model's segment of orbits)"
                )
            }
            BranchEnd::Cancelled => "it was stopped".to_string(),
        };
        Some(format!("the branch did not reach {to_rpm} rpm: {why}"))
    }
}
