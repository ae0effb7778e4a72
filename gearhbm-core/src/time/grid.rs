//! The step grid over one period: segments between breakpoints, equal steps per segment
//! from the step rule of [`ShootingOptions`], and `u²`-graded zones at `sqrt` ends.

use super::floquet::spectral_radius;
use super::{PeriodicLinearSystem, ShootingOptions, TimeError};
use alloc::vec::Vec;
use core::f64::consts::PI;
use nalgebra::{DMatrix, DVector};

/// Steps of a sqrt zone, measured in uniform steps of the segment.
const SQRT_ZONE_STEPS: f64 = 4.0;

/// Map from the integration variable `u ∈ [0, 1]` of a piece to τ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Map {
    /// `τ = a + len·u`.
    Linear { a: f64, len: f64 },
    /// `τ = a + len·u²`: smooths `sqrt(τ − a)` to `sqrt(len)·u`.
    SqrtLeft { a: f64, len: f64 },
    /// `τ = b − len·(1 − u)²`: smooths `sqrt(b − τ)`.
    SqrtRight { b: f64, len: f64 },
}

impl Map {
    pub(crate) fn tau(&self, u: f64) -> f64 {
        match *self {
            Map::Linear { a, len } => a + len * u,
            Map::SqrtLeft { a, len } => a + len * u * u,
            Map::SqrtRight { b, len } => b - len * (1.0 - u) * (1.0 - u),
        }
    }

    /// `dτ/du`.
    pub(crate) fn dtau(&self, u: f64) -> f64 {
        match *self {
            Map::Linear { len, .. } => len,
            Map::SqrtLeft { len, .. } => 2.0 * len * u,
            Map::SqrtRight { len, .. } => 2.0 * len * (1.0 - u),
        }
    }

    /// Inverse map, clamped to [0, 1].
    pub(crate) fn u_of(&self, tau: f64) -> f64 {
        let u = match *self {
            Map::Linear { a, len } => (tau - a) / len,
            Map::SqrtLeft { a, len } => libm::sqrt(((tau - a) / len).max(0.0)),
            Map::SqrtRight { b, len } => 1.0 - libm::sqrt(((b - tau) / len).max(0.0)),
        };
        u.clamp(0.0, 1.0)
    }
}

/// One Runge–Kutta step: the piece's map, the `u` interval, and the step rule's rate
/// `max(ρ_seg, π·H, 1/max_step)` of its segment (so `τ`-length × rate is the step's
/// `hρ` of the error bound of [`ShootingOptions`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Step {
    pub map: Map,
    pub u0: f64,
    pub u1: f64,
    pub rate: f64,
}

impl Step {
    pub(crate) fn tau0(&self) -> f64 {
        self.map.tau(self.u0)
    }
    pub(crate) fn tau1(&self) -> f64 {
        self.map.tau(self.u1)
    }
}

/// The steps covering [0, 1] in order, and for each extra point the index of the step
/// that ends there.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub steps: Vec<Step>,
    pub marks: Vec<usize>,
}

/// Validated breakpoints with 0 and 1 added.
pub(crate) fn boundaries<S: PeriodicLinearSystem + ?Sized>(sys: &S) -> Result<Vec<f64>, TimeError> {
    let bp = sys.breakpoints();
    let mut out = Vec::with_capacity(bp.len() + 2);
    out.push(0.0);
    for (index, &value) in bp.iter().enumerate() {
        let last = out[out.len() - 1];
        if !(value.is_finite() && value > last && value < 1.0) {
            return Err(TimeError::Breakpoints { index, value });
        }
        out.push(value);
    }
    out.push(1.0);
    Ok(out)
}

/// Evaluates `A`, `f` at τ into preallocated storage, checking sizes and finiteness.
pub(crate) fn eval_checked<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    tau: f64,
    a: &mut DMatrix<f64>,
    f: &mut DVector<f64>,
    n: usize,
) -> Result<(), TimeError> {
    sys.eval(tau, a, f);
    if a.nrows() != n || a.ncols() != n {
        return Err(TimeError::Dimension {
            what: "A(τ) written by eval",
            expected: n,
            got: if a.nrows() != n { a.nrows() } else { a.ncols() },
        });
    }
    if f.len() != n {
        return Err(TimeError::Dimension {
            what: "f(τ) written by eval",
            expected: n,
            got: f.len(),
        });
    }
    if a.iter().chain(f.iter()).any(|v| !v.is_finite()) {
        return Err(TimeError::NonFinite { tau });
    }
    Ok(())
}

/// Builds the grid. `extra` (ascending, strictly inside (0, 1)) are additional step ends,
/// e.g. sample points, at least 1e-12 away from 0 and 1; a point within 1e-12 of a
/// breakpoint uses the breakpoint.
pub(crate) fn build<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    extra: &[f64],
) -> Result<Grid, TimeError> {
    opts.validate()?;
    let n = sys.dim();
    if n == 0 {
        return Err(TimeError::Dimension {
            what: "system dimension",
            expected: 1,
            got: 0,
        });
    }
    let bounds = boundaries(sys)?;
    for (i, &p) in extra.iter().enumerate() {
        let prev = if i == 0 { 0.0 } else { extra[i - 1] };
        if !(p.is_finite() && p > prev && p > 1e-12 && p < 1.0 - 1e-12) {
            return Err(TimeError::SampleTime { tau: p });
        }
    }
    let mut a = DMatrix::zeros(n, n);
    let mut f = DVector::zeros(n);
    let harmonic_rate = PI * opts.harmonics as f64;
    let floor_rate = 1.0 / opts.max_step;

    // Plan: per sub-segment (a, b, left sqrt, right sqrt, rate); its step is
    // h = step_scale / rate.
    let mut plan: Vec<(f64, f64, bool, bool, f64)> = Vec::new();
    let mut marks_at: Vec<usize> = Vec::new(); // plan index whose end is each extra point
    let mut next_extra = 0;
    for seg in 0..bounds.len() - 1 {
        let (lo, hi) = (bounds[seg], bounds[seg + 1]);
        let len = hi - lo;
        let mut rho: f64 = 0.0;
        for i in 0..5 {
            let x = 0.5 * (1.0 - libm::cos(PI * (i as f64 + 0.5) / 5.0));
            let tau = lo + len * x;
            eval_checked(sys, tau, &mut a, &mut f, n)?;
            rho = rho.max(spectral_radius(&a));
        }
        let rate = rho.max(harmonic_rate).max(floor_rate);
        let (sl, sr) = sys.sqrt_ends(seg);
        let mut start = lo;
        let mut first = true;
        loop {
            // Next cut: an extra point strictly inside (start, hi), else hi.
            while next_extra < extra.len() && extra[next_extra] <= start + 1e-12 {
                // Coincides with the boundary just placed (start > 0 here, so `plan` is
                // not empty).
                marks_at.push(plan.len().saturating_sub(1));
                next_extra += 1;
            }
            let cut = if next_extra < extra.len() && extra[next_extra] < hi - 1e-12 {
                Some(extra[next_extra])
            } else {
                None
            };
            let end = cut.unwrap_or(hi);
            plan.push((start, end, sl && first, sr && cut.is_none(), rate));
            first = false;
            if let Some(c) = cut {
                marks_at.push(plan.len() - 1);
                next_extra += 1;
                start = c;
            } else {
                break;
            }
        }
    }

    // Count before allocating.
    let min = opts.min_steps_per_segment as f64;
    let mut total = 0.0;
    for &(lo, hi, sl, sr, rate) in &plan {
        let h = opts.step_scale / rate;
        total += (libm::ceil((hi - lo) / h)).max(min)
            + if sl || sr {
                2.0 * SQRT_ZONE_STEPS + min
            } else {
                0.0
            };
    }
    if total.is_nan() || total > opts.max_steps as f64 {
        return Err(TimeError::TooManySteps {
            needed: if total.is_finite() {
                total as usize
            } else {
                usize::MAX
            },
            max: opts.max_steps,
        });
    }

    let mut steps = Vec::with_capacity(total as usize + 1);
    let mut plan_end = Vec::with_capacity(plan.len());
    for &(lo, hi, sl, sr, rate) in &plan {
        let h = opts.step_scale / rate;
        let len = hi - lo;
        let zmax = if sl && sr { 0.5 * len } else { len };
        let zl = if sl {
            (SQRT_ZONE_STEPS * h).min(zmax)
        } else {
            0.0
        };
        let zr = if sr {
            (SQRT_ZONE_STEPS * h).min(zmax)
        } else {
            0.0
        };
        let zone_steps = |z: f64| (libm::ceil(2.0 * z / h).max(min).max(2.0)) as usize;
        if sl {
            push_uniform(
                &mut steps,
                Map::SqrtLeft { a: lo, len: zl },
                zone_steps(zl),
                rate,
            );
        }
        let mid = len - zl - zr;
        if mid > 1e-12 * len {
            let min_mid = if sl || sr { 1.0 } else { min };
            let m = libm::ceil(mid / h).max(min_mid) as usize;
            push_uniform(
                &mut steps,
                Map::Linear {
                    a: lo + zl,
                    len: mid,
                },
                m,
                rate,
            );
        }
        if sr {
            push_uniform(
                &mut steps,
                Map::SqrtRight { b: hi, len: zr },
                zone_steps(zr),
                rate,
            );
        }
        plan_end.push(steps.len() - 1);
    }
    let marks = marks_at.iter().map(|&p| plan_end[p]).collect();
    Ok(Grid { steps, marks })
}

fn push_uniform(steps: &mut Vec<Step>, map: Map, m: usize, rate: f64) {
    let du = 1.0 / m as f64;
    for k in 0..m {
        let u1 = if k + 1 == m { 1.0 } else { (k + 1) as f64 * du };
        steps.push(Step {
            map,
            u0: k as f64 * du,
            u1,
            rate,
        });
    }
}
