//! Size limits and physical ranges checked before any work starts (docs/case-file.md
//! "Limits and ranges").
//!
//! Two kinds of bound live here:
//!
//! - **Sizes** (harmonic order, collocation points, table nodes, subharmonic index): what
//!   a solve can do in bounded memory and time. The estimates are measured on the
//!   reference machine (2 cores, 24 GB): one Galerkin solve at `N = 1000` (an LU of a
//!   2001 × 2001 matrix, the loads and the Floquet check) takes 5.2 s and peaks at 100 MB,
//!   and both grow as the LU does, time as `N³`, memory as `N²`.
//! - **Physical ranges**: magnitudes no gear pair has (a pitch-line velocity at which a
//!   steel rim bursts, a friction coefficient above 1, …). They are generous by orders of
//!   magnitude around real gears, and keep every intermediate product far from overflow.

use alloc::format;
use alloc::string::String;

use crate::error::{Error, Result};

/// Largest harmonic order `N` (given, or the automatic order's `max_order`): a solve
/// there takes about 40 s and 0.4 GB (see [`order_cost`]).
pub const MAX_ORDER: usize = 2000;

/// Largest collocation point count `M` (the default `8 (2N+1)` at [`MAX_ORDER`] is
/// 32 008): `M` samples of the coefficients and an FFT of that length per coefficient.
pub const MAX_POINTS: usize = 1_000_000;

/// Largest subharmonic index `ν`. Subharmonic responses of gear pairs are of order 2 or
/// 3; 64 leaves room for studies while `ν N` stays small.
pub const MAX_SUBHARMONIC: usize = 64;

/// Largest number of nodes of a stiffness or static-error table (and of the
/// `kind = "geometry"` grid). The exact Fourier series costs `O(nodes · N)` and a 10⁵-node
/// table solves in about a second; the time-domain stability check steps at least twice
/// between nodes and allows 10⁶ steps per period, hence 2 × 10⁵.
pub const MAX_TABLE_NODES: usize = 200_000;

/// Measured time of one Galerkin solve at `N = 1000` (LU, loads, Floquet check), s.
const SOLVE_SECONDS_AT_1000: f64 = 5.2;
/// Measured peak memory of that solve, bytes.
const SOLVE_BYTES_AT_1000: f64 = 1.0e8;

/// Estimated `(bytes, seconds)` of one solve at harmonic order `n`: the dense
/// `(2N+1)²` matrices dominate memory, their LU the time.
pub fn order_cost(n: usize) -> (f64, f64) {
    let r = n as f64 / 1000.0;
    (
        SOLVE_BYTES_AT_1000 * r * r,
        SOLVE_SECONDS_AT_1000 * r * r * r,
    )
}

/// `1.2 GB`, `350 MB`, `12 kB`.
pub fn bytes(b: f64) -> String {
    if b >= 1e12 {
        format!("{:.1e} GB", b / 1e9)
    } else if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", (b / 1e3).max(1.0))
    }
}

/// `40 s`, `12 min`, `3.5 h`, `9 days`.
pub fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s < 3.2e7 {
        format!("{:.0} days", s / 86_400.0)
    } else {
        format!("{:.1e} years", s / 3.156e7)
    }
}

/// Refuses a harmonic order above [`MAX_ORDER`], with the estimate; `key` names it.
pub fn check_order(key: &str, n: usize) -> Result<()> {
    if n <= MAX_ORDER {
        return Ok(());
    }
    let (mem, time) = order_cost(n);
    let (mem_max, time_max) = order_cost(MAX_ORDER);
    Err(Error::invalid(
        key,
        format!(
            "N = {n}: K_h ({d} × {d}) needs about {} and one solve about {} (time grows as N³, memory as N²); the limit is N = {MAX_ORDER} ({}, {})",
            bytes(mem),
            duration(time),
            bytes(mem_max),
            duration(time_max),
            d = 2u128 * n as u128 + 1,
        ),
    ))
}

/// Refuses a table of more than [`MAX_TABLE_NODES`] nodes; `key` names it.
pub fn check_nodes(key: &str, nodes: usize) -> Result<()> {
    if nodes <= MAX_TABLE_NODES {
        return Ok(());
    }
    Err(Error::invalid(
        key,
        format!(
            "{nodes} nodes: the limit is {MAX_TABLE_NODES} (the exact Fourier series cost grows with nodes × N, and the time-domain stability check needs at least two steps between nodes, 10⁶ per period at most); resample the table"
        ),
    ))
}

/// A physical range `[lo, hi]` of one input, with the reason a user reads when a value
/// falls outside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Smallest accepted value.
    pub lo: f64,
    /// Largest accepted value.
    pub hi: f64,
    /// Unit as the message prints it (`"N m"`, `""`).
    pub unit: &'static str,
    /// Why these bounds.
    pub why: &'static str,
}

impl Range {
    /// Refuses `v` outside `[lo, hi]` (and any non-finite `v`), naming `key`.
    pub fn check(&self, key: &str, v: f64) -> Result<()> {
        if v.is_finite() && v >= self.lo && v <= self.hi {
            return Ok(());
        }
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        Err(Error::invalid(
            key,
            format!(
                "{v:?}{unit} is outside the accepted range [{:e}, {:e}]{unit}: {}",
                self.lo, self.hi, self.why
            ),
        ))
    }
}

/// Teeth of a gear: 1 … 10 000 (the largest girth gears have a few hundred).
pub const TEETH_MAX: u32 = 10_000;

/// Radii and centre distance, m: a 10 µm micro-gear to a 100 m wheel.
pub const LENGTH: Range = Range {
    lo: 1e-5,
    hi: 100.0,
    unit: "m",
    why: "gears range from micro-gears of 0.1 mm to girth gears of 15 m diameter",
};

/// Polar inertias, kg m².
pub const INERTIA: Range = Range {
    lo: 1e-15,
    hi: 1e9,
    unit: "kg m^2",
    why: "a watch wheel has about 1e-11 kg m^2, a 100 t wheel of 5 m radius 2.5e6 kg m^2",
};

/// Masses, kg.
pub const MASS: Range = Range {
    lo: 1e-9,
    hi: 1e7,
    unit: "kg",
    why: "from a micro-gear of a microgram to a 10,000 t rotor",
};

/// Torques, N m.
pub const TORQUE: Range = Range {
    lo: 1e-9,
    hi: 1e9,
    unit: "N m",
    why: "watch movements carry about 1e-7 N m, the largest ship and wind-turbine drives about 1e7 N m",
};

/// Mesh friction coefficient `μ`.
pub const FRICTION: Range = Range {
    lo: 0.0,
    hi: 1.0,
    unit: "",
    why: "lubricated gear teeth have 0.01-0.1 and dry steel about 0.6; above 1 no gear contact slides",
};

/// Damping ratios `ζ`, `ζ_B`.
pub const DAMPING_RATIO: Range = Range {
    lo: 0.0,
    hi: 1.0,
    unit: "",
    why: "measured mesh and bearing damping ratios are 0.01-0.2; 1 is critical damping",
};

/// Stiffnesses (mesh table values, the rectangular `k`, bearings), N/m.
pub const STIFFNESS: Range = Range {
    lo: 0.0,
    hi: 1e13,
    unit: "N/m",
    why: "a steel tooth pair has about 1.4e10 N/m per metre of face width; 1e13 N/m would need a face width of hundreds of metres",
};

/// Bearing stiffnesses, N/m (positive).
pub const BEARING_STIFFNESS: Range = Range {
    lo: 1e2,
    hi: 1e13,
    unit: "N/m",
    why: "rolling and journal bearings have 1e6-1e10 N/m, elastic mounts down to 1e3 N/m",
};

/// The largest static transmission error relative to the base pitch: a profile error of a
/// tenth of a base pitch is no longer a gear tooth.
pub const STATIC_ERROR_PER_PITCH: f64 = 0.1;

/// The largest pitch-line velocity, m/s. The hoop stress of a spinning rim is `ρ v²`:
/// 7.8 GPa for steel at 1000 m/s, four times the strength of the strongest gear steels
/// (turbo gears run at up to about 200 m/s).
pub const MAX_PITCH_LINE_VELOCITY: f64 = 1000.0;

/// The lowest mesh frequency relative to the natural frequency `sqrt(k_m/m_e)/2π`:
/// below it the response is quasi-static (the static transmission error under load),
/// and resolving it would take more than 10⁴ harmonics or time steps per period.
pub const MIN_MESH_TO_NATURAL: f64 = 1e-4;
