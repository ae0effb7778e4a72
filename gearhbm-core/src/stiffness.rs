//! Per-pair mesh stiffness `k_i(τ)` from the three kinds of input (docs/model.md §4).

use alloc::format;
use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::geometry::Geometry;
use crate::periodic::{PeriodicFn, check_table};

/// A profile may end short of the contact ratio by this much (in base pitches) and then
/// holds its last value.
pub const PROFILE_SHORTFALL: f64 = 1e-6;

/// How the per-pair stiffness is given.
#[derive(Clone, Debug, PartialEq)]
pub enum StiffnessInput {
    /// Mesh table: `k_0(τ) … k_S(τ)` over one mesh cycle, one column per pair, N/m.
    Table {
        /// `τ` nodes from 0 to at most 1 (repeated = jump).
        tau: Vec<f64>,
        /// One column per pair, `k[i][j] = k_i(τ_j)`.
        k: Vec<Vec<f64>>,
    },
    /// Single-pair profile `k_pair(ρ)` over the roll position `ρ = p/λ` in base pitches.
    Profile {
        /// `ρ` nodes from 0 to (at least) the contact ratio.
        rho: Vec<f64>,
        /// Stiffness at each node, N/m.
        k: Vec<f64>,
    },
    /// Rectangular wave (Vaishya & Singh): `k_i = k` while pair `i` is in contact, N/m.
    Rectangular {
        /// Single-pair stiffness, N/m.
        k: f64,
    },
}

/// Builds `k_i(τ)` for `i = 0..=S`. Refuses tables with the wrong number of columns,
/// profiles that do not start at 0 or end short of `σ`, negative stiffness, and a pair
/// whose stiffness is nowhere positive in its contact window.
pub fn pair_stiffness(g: &Geometry, input: &StiffnessInput) -> Result<Vec<PeriodicFn>> {
    let pairs = g.pairs();
    let ks = match input {
        StiffnessInput::Table { tau, k } => {
            if k.len() != pairs {
                return Err(Error::invalid(
                    "mesh.stiffness",
                    format!(
                        "a mesh table needs one column per tooth pair, k0..k{} ({} columns for contact ratio {:.6}); got {}",
                        g.s,
                        pairs,
                        g.contact_ratio,
                        k.len()
                    ),
                ));
            }
            k.iter()
                .enumerate()
                .map(|(i, col)| {
                    let key = format!("mesh.stiffness.k{i}");
                    check_table("mesh.stiffness.tau", tau, &key, col)?;
                    non_negative_values(&key, col)?;
                    PeriodicFn::from_table(&key, tau, col).map_err(|e| match e {
                        Error::Invalid { reason, .. } => {
                            Error::invalid("mesh.stiffness.tau", reason)
                        }
                        other => other,
                    })
                })
                .collect::<Result<Vec<_>>>()?
        }
        StiffnessInput::Profile { rho, k } => {
            check_table("mesh.stiffness.rho", rho, "mesh.stiffness.k", k)?;
            non_negative_values("mesh.stiffness.k", k)?;
            let profile = Profile::new(g, rho, k)?;
            (0..pairs)
                .map(|i| profile.pair(g, i))
                .collect::<Result<Vec<_>>>()?
        }
        StiffnessInput::Rectangular { k } => {
            crate::geometry::positive("mesh.stiffness.k", *k)?;
            crate::limits::STIFFNESS.check("mesh.stiffness.k", *k)?;
            (0..pairs)
                .map(|i| window(g, i, &[(0.0, *k), (1.0, *k)]))
                .collect::<Result<Vec<_>>>()?
        }
    };
    for (i, ki) in ks.iter().enumerate() {
        let end = g.contact_end(i);
        let positive = ki
            .refined(&[end])
            .knots()
            .windows(2)
            .filter(|w| w[0] < end - 1e-12)
            .any(|w| {
                ki.eval(w[0]) > 0.0
                    || ki.eval_left(w[1]) > 0.0
                    || ki.eval(0.5 * (w[0] + w[1])) > 0.0
            });
        if !positive {
            return Err(Error::invalid(
                "mesh.stiffness",
                format!(
                    "pair {i} has no positive stiffness anywhere in its contact window (τ in [0, {end:.6}))"
                ),
            ));
        }
    }
    Ok(ks)
}

fn non_negative_values(key: &str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
        Some(j) => Err(Error::invalid(
            key,
            format!(
                "stiffness must be non-negative and finite; entry {j} is {:?}",
                v[j]
            ),
        )),
        None => match v.iter().position(|x| *x > crate::limits::STIFFNESS.hi) {
            Some(j) => crate::limits::STIFFNESS.check(&format!("{key}[{j}]"), v[j]),
            None => Ok(()),
        },
    }
}

/// A checked single-pair profile, cut or extended to end exactly at `σ`.
struct Profile {
    nodes: Vec<(f64, f64)>,
}

impl Profile {
    fn new(g: &Geometry, rho: &[f64], k: &[f64]) -> Result<Self> {
        let sigma = g.contact_ratio;
        if rho[0] != 0.0 {
            return Err(Error::invalid(
                "mesh.stiffness.rho",
                format!("a profile must start at rho = 0, got {}", rho[0]),
            ));
        }
        let last = rho[rho.len() - 1];
        if last < sigma - PROFILE_SHORTFALL {
            return Err(Error::invalid(
                "mesh.stiffness.rho",
                format!(
                    "the profile ends at rho = {last} but must cover the path of contact up to the contact ratio {sigma:.9}"
                ),
            ));
        }
        let mut nodes: Vec<(f64, f64)> = Vec::new();
        for (j, (&r, &v)) in rho.iter().zip(k).enumerate() {
            if r < sigma {
                nodes.push((r, v));
            } else {
                // value at σ, interpolated from the previous node (or this one's if it is
                // the first node at or beyond σ with a jump right at σ)
                let prev = nodes.last().copied();
                let at = match prev {
                    Some((r0, v0)) if r > r0 => v0 + (v - v0) * (sigma - r0) / (r - r0),
                    _ => v,
                };
                nodes.push((sigma, at));
                let _ = j;
                break;
            }
        }
        if last < sigma {
            // within the allowed shortfall: hold the last value to σ
            let v = k[k.len() - 1];
            nodes.push((sigma, v));
        }
        Ok(Profile { nodes })
    }

    /// Value from the right (`left = false`) or the left at `ρ`.
    fn eval(&self, rho: f64, left: bool) -> f64 {
        let n = &self.nodes;
        let idx = if left {
            n.partition_point(|(r, _)| *r < rho)
        } else {
            n.partition_point(|(r, _)| *r <= rho)
        };
        if idx == 0 {
            return n[0].1;
        }
        if idx >= n.len() {
            return n[n.len() - 1].1;
        }
        let (r0, v0) = n[idx - 1];
        let (r1, v1) = n[idx];
        if r1 == r0 {
            return if left { v0 } else { v1 };
        }
        v0 + (v1 - v0) * (rho - r0) / (r1 - r0)
    }

    /// `k_i(τ) = k_pair(τ + S − i)` while in contact, else 0.
    fn pair(&self, g: &Geometry, i: usize) -> Result<PeriodicFn> {
        let off = (g.s - i) as f64;
        let end = g.contact_end(i);
        let mut nodes = alloc::vec![(0.0, self.eval(off, false))];
        for &(r, v) in &self.nodes {
            let t = r - off;
            if t > 0.0 && t < end {
                nodes.push((t, v));
            }
        }
        nodes.push((end, self.eval(off + end, true)));
        Ok(close_window(nodes, end))
    }
}

/// `k` on the contact window of pair `i` from nodes over `[0, 1]` in `τ`, zero outside.
fn window(g: &Geometry, i: usize, nodes: &[(f64, f64)]) -> Result<PeriodicFn> {
    let end = g.contact_end(i);
    let mut v: Vec<(f64, f64)> = nodes.iter().copied().filter(|(t, _)| *t < end).collect();
    let last = nodes
        .iter()
        .rev()
        .find(|(t, _)| *t <= end)
        .map(|p| p.1)
        .unwrap_or(0.0);
    v.push((end, last));
    Ok(close_window(v, end))
}

/// Appends the zero stretch after `end` (a jump to 0 at the end of contact).
fn close_window(mut nodes: Vec<(f64, f64)>, end: f64) -> PeriodicFn {
    if end < 1.0 {
        nodes.push((end, 0.0));
        nodes.push((1.0, 0.0));
    }
    PeriodicFn::from_nodes(&nodes)
}
