//! Stability maps: the largest Floquet multiplier of the SDOF equation over pinion speed
//! × one case key (docs/stability.md), its boundaries and its tongues.

use gearhbm_core::error::Error;
use gearhbm_core::model::check_speed;
use gearhbm_core::periodic::PeriodicFn;
use gearhbm_core::stability::boundary::{Crossing, crossings};
use gearhbm_core::stability::resonances::{Resonance, parametric_resonances, sdof_natural_hz};
use gearhbm_core::stability::{max_multiplier, multipliers};
use gearhbm_core::time::ShootingOptions;
use rayon::prelude::*;

use crate::case::Case;
use crate::error::{CaseError, Result};
use crate::keys;

// how far outside the unit circle a multiplier must lie to count as unstable: the
// band of the solvers' own `stable`
pub use gearhbm_core::solution::NEUTRAL;

/// Highest order `p` of the resonances `2 f_n / p` a tongue is labelled with.
pub const MAX_RESONANCE_ORDER: u32 = 8;

/// The largest Floquet multiplier on a grid of pinion speeds × values of one case key.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityMap {
    /// The key, by its dotted name (e.g. `mesh.friction_coefficient`).
    pub key: String,
    /// Pinion speeds, rpm, ascending as given.
    pub speeds_rpm: Vec<f64>,
    /// Values of the key, as given.
    pub values: Vec<f64>,
    /// `max_k |μ_k|` at `(value i, speed j)`, stored at `i · speeds + j` (the speeds of
    /// the first value, then of the next, …: the row order of the CSV).
    pub max_multiplier: Vec<f64>,
    /// Sign of the multiplier of largest modulus at each point where it is real (`+1`,
    /// `−1`), `0` where the two multipliers are a complex pair (always the case below
    /// `|μ| = 1` at the edge of a tongue and beyond).
    pub sign: Vec<i8>,
    /// SDOF natural frequency `sqrt(mean(K)/m_e)/(2π)` per value, Hz.
    pub natural_hz: Vec<f64>,
    /// Pinion teeth per value (the mesh frequency is `z_p n/60` at `n` rpm).
    pub pinion_teeth: Vec<u32>,
}

/// One instability tongue: a connected set of grid points with `max |μ| > 1 + NEUTRAL`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tongue {
    /// Grid points `(value index, speed index)`.
    pub points: Vec<(usize, usize)>,
    /// Speed range covered on the grid, rpm.
    pub rpm_range: (f64, f64),
    /// Value range covered on the grid.
    pub value_range: (f64, f64),
    /// Largest multiplier modulus in it.
    pub peak: f64,
    /// The grid point of `peak` as (value, rpm).
    pub peak_at: (f64, f64),
    /// The parametric resonance `2 f_n / p` nearest to it (in log speed, at the value of
    /// the peak), among those whose order fits the sign of the multiplier there.
    pub resonance: Option<Resonance>,
}

impl StabilityMap {
    /// `max |μ|` at value `i`, speed `j`.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.max_multiplier[i * self.speeds_rpm.len() + j]
    }

    /// The multipliers at value `i` over all speeds.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.speeds_rpm.len();
        &self.max_multiplier[i * n..(i + 1) * n]
    }

    /// The predicted resonances `2 f_n / p`, `p = 1..=max_p`, at value `i`.
    pub fn resonances(&self, i: usize, max_p: u32) -> Vec<Resonance> {
        parametric_resonances(&[self.natural_hz[i]], self.pinion_teeth[i], max_p)
    }

    /// The instability tongues: connected sets (through the four neighbours on the
    /// grid) of points with `max |μ| > 1 + NEUTRAL`, each labelled by its resonance.
    pub fn tongues(&self) -> Vec<Tongue> {
        let (nv, ns) = (self.values.len(), self.speeds_rpm.len());
        let mut seen = vec![false; nv * ns];
        let mut out = Vec::new();
        for start in 0..nv * ns {
            if seen[start] || self.max_multiplier[start] <= 1.0 + NEUTRAL {
                continue;
            }
            seen[start] = true;
            let mut stack = vec![start];
            let mut points = Vec::new();
            while let Some(k) = stack.pop() {
                let (i, j) = (k / ns, k % ns);
                points.push((i, j));
                let mut push = |i2: usize, j2: usize| {
                    let k2 = i2 * ns + j2;
                    if !seen[k2] && self.max_multiplier[k2] > 1.0 + NEUTRAL {
                        seen[k2] = true;
                        stack.push(k2);
                    }
                };
                if i > 0 {
                    push(i - 1, j);
                }
                if i + 1 < nv {
                    push(i + 1, j);
                }
                if j > 0 {
                    push(i, j - 1);
                }
                if j + 1 < ns {
                    push(i, j + 1);
                }
            }
            points.sort_unstable();
            out.push(self.tongue(points));
        }
        out
    }

    fn tongue(&self, points: Vec<(usize, usize)>) -> Tongue {
        let ns = self.speeds_rpm.len();
        let range = |f: &dyn Fn(&(usize, usize)) -> f64| {
            points
                .iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
        };
        let rpm_range = range(&|&(_, j)| self.speeds_rpm[j]);
        let value_range = range(&|&(i, _)| self.values[i]);
        let &(pi, pj) = points
            .iter()
            .max_by(|a, b| self.at(a.0, a.1).total_cmp(&self.at(b.0, b.1)))
            .unwrap_or(&points[0]);
        let rpm = self.speeds_rpm[pj];
        let sign = self.sign[pi * ns + pj];
        let resonance = self
            .resonances(pi, MAX_RESONANCE_ORDER)
            .into_iter()
            .filter(|r| sign == 0 || (if r.p % 2 == 1 { -1 } else { 1 }) == sign)
            .min_by(|a, b| {
                (a.rpm / rpm)
                    .ln()
                    .abs()
                    .total_cmp(&(b.rpm / rpm).ln().abs())
            });
        Tongue {
            peak: self.at(pi, pj),
            peak_at: (self.values[pi], rpm),
            points,
            rpm_range,
            value_range,
            resonance,
        }
    }
}

/// Why a key cannot change the SDOF stability, for the keys that never can.
fn never_changes(key: &str) -> Option<&'static str> {
    if key.starts_with("bearings.") || key == "pair.mass_pinion" || key == "pair.mass_gear" {
        Some(
            "the SDOF equation has no bearings (the one-way coupling of docs/model.md §8 does not act back on the mesh), so this key cannot change its Floquet multipliers; the stability of the 6DOF model is not mapped (use sweep --model 6dof --stability at single speeds)",
        )
    } else if key == "load.speed_rpm" {
        Some("the speed is the map's other axis (--from, --to, --steps)")
    } else if key == "load.torque_gear" {
        Some(
            "the gear torque changes only the static force F_e, which does not enter the Floquet multipliers",
        )
    } else if key.starts_with("solver.") {
        Some(
            "a setting of the harmonic balance solver: the multipliers come from the time-domain monodromy, which it does not change",
        )
    } else if key.starts_with("contact.") {
        Some(
            "the map is of the linear equation of docs/model.md §3; with backlash the stability belongs to a periodic orbit (see the continue command)",
        )
    } else {
        None
    }
}

impl Case {
    /// The dotted name of `key` for a stability map, refused (naming the key) when it can
    /// never change the SDOF Floquet multipliers. A last component that names several
    /// keys resolves to the one that can (`damping_ratio` → `mesh.damping_ratio`, since
    /// `bearings.damping_ratio` cannot).
    pub fn stability_key(&self, key: &str) -> Result<String> {
        let refuse = |k: &str, why: &str| {
            self.model_error(Error::invalid(
                k,
                format!("not a stability-map parameter: {why}"),
            ))
        };
        let dotted = match keys::resolve(key) {
            Ok(k) => k,
            Err(e) => {
                let useful: Vec<&str> = keys::candidates(key)
                    .into_iter()
                    .filter(|k| never_changes(k).is_none())
                    .collect();
                match useful.as_slice() {
                    [one] => (*one).to_string(),
                    _ => return Err(self.model_error(e)),
                }
            }
        };
        if let Some(why) = never_changes(&dotted) {
            return Err(refuse(&dotted, why));
        }
        Ok(dotted)
    }

    /// `max |μ|` of the SDOF equation at `rpm` (one 2×2 monodromy by shooting, the same
    /// numbers as [`Case::solve`]'s stability).
    pub fn max_multiplier(&self, rpm: f64) -> Result<f64> {
        max_multiplier(self.model(), rpm, &ShootingOptions::default())
            .map_err(|source| CaseError::Solve { rpm, source })
    }

    /// The speeds where `max |μ| = 1`: the sign changes of `max |μ| − 1` on the ascending
    /// `speeds`, each located by Brent's method to `rtol` relative in speed.
    pub fn stability_crossings(&self, speeds: &[f64], rtol: f64) -> Result<Vec<Crossing>> {
        let at: Vec<f64> = speeds
            .par_iter()
            .map(|&r| self.max_multiplier(r))
            .collect::<Result<_>>()?;
        crossings(
            |r| max_multiplier(self.model(), r, &ShootingOptions::default()),
            speeds,
            &at,
            rtol,
        )
        .map_err(|e| self.model_error(e))
    }

    /// The stability map over `speeds` (rpm) × `values` of `key` (a dotted case-file name
    /// or its unambiguous last component, see [`Case::stability_key`]). The case is
    /// rebuilt once per value; every grid point is one 2×2 monodromy, all in parallel.
    /// Refused when the key cannot change the multipliers, or when the values given leave
    /// `m_e`, `K(τ)` and `C(τ)` unchanged (e.g. `load.torque_pinion` with a stiffness that
    /// is not computed from the gear geometry).
    pub fn stability_map(&self, speeds: &[f64], key: &str, values: &[f64]) -> Result<StabilityMap> {
        let key = self.stability_key(key)?;
        for &rpm in speeds {
            check_speed("speed_rpm", rpm).map_err(|source| CaseError::Solve { rpm, source })?;
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(self.model_error(Error::invalid(
                &key,
                format!("values must be finite, got {v}"),
            )));
        }
        let cases: Vec<Case> = values
            .par_iter()
            .map(|&v| self.with(&key, v))
            .collect::<Result<_>>()?;
        if let [first, rest @ ..] = cases.as_slice()
            && !rest.is_empty()
            && rest.iter().all(|c| same_homogeneous_part(first, c))
        {
            return Err(self.model_error(Error::invalid(
                &key,
                "not a stability-map parameter here: these values leave m_e, K(τ) and C(τ) unchanged, so every row of the map would be the same (a torque changes the stiffness only with kind = \"geometry\" and a tip relief that the load closes: a perfect involute's stiffness is the same at every torque)",
            )));
        }
        let ns = speeds.len();
        let opts = ShootingOptions::default();
        let points: Vec<(f64, i8)> = (0..cases.len() * ns)
            .into_par_iter()
            .map(|k| {
                let rpm = speeds[k % ns];
                let s = multipliers(cases[k / ns].model(), rpm, &opts)
                    .map_err(|source| CaseError::Solve { rpm, source })?;
                let dominant = s
                    .multipliers
                    .iter()
                    .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                    .copied()
                    .unwrap_or_default();
                let sign = if dominant.im != 0.0 {
                    0
                } else if dominant.re < 0.0 {
                    -1
                } else {
                    1
                };
                Ok((s.max_multiplier, sign))
            })
            .collect::<Result<_>>()?;
        Ok(StabilityMap {
            key,
            speeds_rpm: speeds.to_vec(),
            values: values.to_vec(),
            max_multiplier: points.iter().map(|p| p.0).collect(),
            sign: points.iter().map(|p| p.1).collect(),
            natural_hz: cases.iter().map(|c| sdof_natural_hz(c.model())).collect(),
            pinion_teeth: cases.iter().map(|c| c.input().pair.pinion_teeth).collect(),
        })
    }
}

/// Whether two cases have the same `m_e`, `K(τ)`, `C(τ)` and tooth count (so the same
/// multipliers at every speed).
fn same_homogeneous_part(a: &Case, b: &Case) -> bool {
    let (ma, mb) = (a.model(), b.model());
    close(ma.m_e, mb.m_e, ma.m_e.abs())
        && same_function(&ma.k_total, &mb.k_total)
        && same_function(&ma.c_total, &mb.c_total)
        && ma.input.pair.pinion_teeth == mb.input.pair.pinion_teeth
}

/// Relative difference that counts as none: a stiffness recomputed from the geometry at
/// another torque differs by round-off (1e-16 relative) where the load does not change
/// it, and rows of the map would then be equal to 1e-16.
const UNCHANGED: f64 = 1e-12;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= UNCHANGED * scale
}

/// `f` and `g` equal to [`UNCHANGED`] of `max |f|` at both functions' knots (from each
/// side) and at 1,024 points between.
fn same_function(f: &PeriodicFn, g: &PeriodicFn) -> bool {
    let mut taus: Vec<f64> = f.knots().iter().chain(g.knots()).copied().collect();
    taus.extend((0..1024).map(|i| (i as f64 + 0.5) / 1024.0));
    let scale = taus
        .iter()
        .map(|&t| f.eval(t).abs().max(f.eval_left(t).abs()))
        .fold(0.0, f64::max);
    taus.iter().all(|&t| {
        close(f.eval(t), g.eval(t), scale) && close(f.eval_left(t), g.eval_left(t), scale)
    })
}
