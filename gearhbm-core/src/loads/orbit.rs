//! Mesh loads and friction forces integrated over a shooting orbit (Eq. 18–19 on the
//! integrator's nodes), for the time-domain reference.

use alloc::vec;
use alloc::vec::Vec;
use num_complex::Complex64;

use crate::model::GearModel;
use crate::periodic::Cursor;
use crate::series::Series;
use crate::time::OrbitNodes;

/// Mesh load `N_i = k_i (δ − ε) + (c_i/t_c)(δ′ − ε′)` (N) and friction force
/// `F_fi = μ s_i N_i` (N) of every pair, by quadrature over the orbit's nodes
/// ([`OrbitNodes`], recorded outputs `δ` and `δ′ = dδ/dτ`, over one mesh period):
///
/// ```text
/// c_r = Σ_j w_j N_i(τ_j) e^{−2πi r τ_j},   A_0 = Re c_0,  A_r = 2 Re c_r,  B_r = −2 Im c_r
/// ```
///
/// with the exact `k_i`, `c_i`, `s_i`, `ε`, `ε′` at each node. The nodes lie inside the
/// grid's steps, which end at every breakpoint of these functions, so each integrand is
/// smooth on a step and the Gauss–Legendre rule integrates it to the integrator's order,
/// whatever the number of harmonics of `δ` the solution reports. Mesh harmonic `r` is
/// harmonic `q = ν r` of a solution with subharmonic index `ν`; the loads are returned
/// to harmonic `h_mesh`, the friction forces to `h_friction`, in those harmonics.
///
/// The integrator's steps resolve the harmonics of `δ` reported, `N`, at about 2 rad of
/// phase per step (more where the natural frequency asks for shorter steps); friction
/// to `3N` spans about 6 rad per step, which the default 8-stage rule still integrates
/// to about 1e-10 of the integrand (the rule's error term for a half-step phase of
/// 3 rad). Measured against steps four times shorter on nasa-like at 6,000 rpm, `N = 16`:
/// every harmonic within 2.1e-11 of the largest.
pub fn forces_on_orbit(
    model: &GearModel,
    nodes: &OrbitNodes,
    mesh_period: f64,
    subharmonic: usize,
    h_mesh: usize,
    h_friction: usize,
) -> (Vec<Series>, Vec<Series>) {
    let nu = subharmonic.max(1);
    let pairs = model.pairs.len();
    let (rm, rf) = (h_mesh / nu, h_friction / nu);
    let top = rm.max(rf);
    let mut acc = vec![Complex64::new(0.0, 0.0); 2 * pairs * (top + 1)];
    let mut load = vec![0.0; 2 * pairs];
    let mu = model.input.friction_coefficient;
    let inv_tc = 1.0 / mesh_period;
    // the nodes increase in τ: every function is walked once
    let mut cursors: Vec<[Cursor<'_>; 3]> = model
        .pairs
        .iter()
        .map(|p| [p.k.cursor(), p.c.cursor(), p.s.cursor()])
        .collect();
    let mut eps = model
        .static_error
        .as_ref()
        .map(|(e, de)| (e.cursor(), de.cursor()));
    for j in 0..nodes.len() {
        let tau = nodes.tau[j];
        let w = nodes.weight[j];
        let (d, dd) = match nodes.at(j) {
            [d, dd, ..] => (*d, *dd),
            _ => (0.0, 0.0),
        };
        let (e, de) = eps
            .as_mut()
            .map_or((0.0, 0.0), |(e, de)| (e.eval(tau), de.eval(tau)));
        for (i, [k, c, s]) in cursors.iter_mut().enumerate() {
            let n = k.eval(tau) * (d - e) + c.eval(tau) * (dd - de) * inv_tc;
            load[i] = w * n;
            load[pairs + i] = w * mu * s.eval(tau) * n;
        }
        let z = nodes.phase[j];
        let mut zq = Complex64::new(1.0, 0.0);
        for (r, row) in acc.chunks_exact_mut(2 * pairs).enumerate() {
            // a row holds the loads' harmonic r, then the friction forces'
            let (lo, hi) = (
                if r <= rm { 0 } else { pairs },
                if r <= rf { 2 * pairs } else { pairs },
            );
            for (a, v) in row[lo..hi].iter_mut().zip(&load[lo..hi]) {
                *a += zq * *v;
            }
            zq *= z;
        }
    }
    let series = |offset: usize, r_top: usize, h: usize| -> Vec<Series> {
        (0..pairs)
            .map(|i| {
                let mut s = Series::zeros(h);
                s.mean = acc[offset + i].re;
                for r in 1..=r_top {
                    let c = acc[r * 2 * pairs + offset + i];
                    s.cos[nu * r - 1] = 2.0 * c.re;
                    s.sin[nu * r - 1] = -2.0 * c.im;
                }
                s
            })
            .collect()
    };
    (series(0, rm, h_mesh), series(pairs, rf, h_friction))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hbm::{Method, SolverOptions, Variant};
    use crate::solver::Solver;
    use crate::time::ShootingOptions;

    /// The loads (to `2N`) and friction forces (to `3N`) on the reference's own grid equal
    /// those on a grid of steps four times shorter to 1e-10 of the largest harmonic, at a
    /// speed where the steps are set by the harmonics reported (6,000 rpm: the natural
    /// frequency is 2.6 mesh harmonics up, `N = 16` asks for more), so friction to 48
    /// harmonics spans about 6 rad per step on the coarse grid.
    #[test]
    fn loads_on_the_orbit_do_not_depend_on_the_step() {
        let model = GearModel::new(&crate::model::tests::nasa_input()).unwrap();
        let n = 16;
        let forces = |scale: f64| {
            let mut s = Solver::new(
                &model,
                SolverOptions::given(Method::Time, n, Variant::Exact),
            )
            .unwrap();
            s.shooting = ShootingOptions {
                step_scale: scale,
                ..s.shooting.clone()
            };
            let (sol, _) = s.solve_with_contact(6000.0, false).unwrap();
            let nodes = sol.orbit.clone().unwrap();
            forces_on_orbit(&model, &nodes, sol.mesh_period, 1, 2 * n, 3 * n)
        };
        let (coarse, fine) = (forces(1.0), forces(0.25));
        let mut worst = 0.0f64;
        for (a, b) in coarse
            .0
            .iter()
            .chain(&coarse.1)
            .zip(fine.0.iter().chain(&fine.1))
        {
            let scale = b.max_abs();
            for q in 0..=b.harmonics() {
                let d = (a.complex(q as i64) - b.complex(q as i64)).norm();
                worst = worst.max(d / scale);
            }
        }
        // measured 2.1e-11
        assert!(worst < 1e-10, "{worst:e}");
    }
}
