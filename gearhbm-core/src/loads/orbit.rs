//! Mesh loads and friction forces integrated over a shooting orbit (Eq. 18–19 on the
//! integrator's nodes), for the time-domain reference.

use alloc::vec;
use alloc::vec::Vec;
use num_complex::Complex64;

use crate::contact::{Backlash, ContactState};
use crate::model::GearModel;
use crate::periodic::Cursor;
use crate::series::Series;
use crate::time::OrbitNodes;

/// Mesh load `N_i` (N) and friction force `F_fi` (N) of every pair, by quadrature over
/// the orbit's nodes ([`OrbitNodes`], recorded outputs `δ` and `δ′ = dδ/dτ`, over its
/// `P` mesh periods):
///
/// ```text
/// c_q = Σ_j w_j N_i(τ_j) e^{−2πi q τ_j/P},   A_0 = Re c_0,  A_q = 2 Re c_q,  B_q = −2 Im c_q
/// ```
///
/// with the exact `k_i`, `c_i`, `s_i`, `ε`, `ε′` at each node. Under the linear law
/// (`law = None`) `N_i = k_i d + (c_i/t_c) d′` and `F_fi = μ s_i N_i`, `d = δ − ε`; under
/// a backlash law, by the contact state at the node (docs/model.md §11):
///
/// ```text
/// drive      N_i = k_i d + c_i d′/t_c           F_fi = μ s_i N_i     d > 0
/// separated  N_i = a c_i d′/t_c                 F_fi = 0             −b_l < d ≤ 0
/// back       N_i = k_i (d + b_l) + c_i d′/t_c   F_fi = 0             d ≤ −b_l
/// ```
///
/// (`a = 1` for damping "always", else 0). The nodes lie inside the integrator's steps,
/// which end at every breakpoint of these functions and at every contact switch, so each
/// integrand is smooth on a step and the Gauss–Legendre rule integrates it to the
/// integrator's order, whatever the number of harmonics of `δ` the solution reports.
/// Harmonic `q` is of the fundamental `1/(ν t_c)` of a solution with subharmonic index
/// `ν`: nodes over one mesh period (`P = 1`, the linear orbit) give the mesh harmonics
/// `q = ν r` only, nodes over `P = ν` periods every `q`. The loads are returned to
/// harmonic `h_mesh`, the friction forces to `h_friction`.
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
    law: Option<Backlash>,
) -> (Vec<Series>, Vec<Series>) {
    let nu = subharmonic.max(1);
    let periods = nodes.periods.max(1);
    // ϑ-harmonics per Fourier row of the nodes: ν for one mesh period, 1 for ν of them
    let step = (nu / periods).max(1);
    let pairs = model.pairs.len();
    let (rm, rf) = (h_mesh / step, h_friction / step);
    let top = rm.max(rf);
    let mut acc = vec![Complex64::new(0.0, 0.0); 2 * pairs * (top + 1)];
    let mut load = vec![0.0; 2 * pairs];
    let mu = model.input.friction_coefficient;
    let inv_tc = 1.0 / mesh_period;
    // the nodes increase in τ within each mesh period: every function is walked once a
    // period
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
        let tau = nodes.tau[j] - libm::floor(nodes.tau[j]);
        let w = nodes.weight[j];
        let (delta, ddelta) = match nodes.at(j) {
            [d, dd, ..] => (*d, *dd),
            _ => (0.0, 0.0),
        };
        let (e, de) = eps
            .as_mut()
            .map_or((0.0, 0.0), |(e, de)| (e.eval(tau), de.eval(tau)));
        let (d, dd) = (delta - e, (ddelta - de) * inv_tc);
        // spring deflection, damping weight, friction applies
        let (spring, damper, rubs) = match law {
            None => (Some(d), 1.0, true),
            Some(l) => {
                let state = l.state(d);
                let spring = (state != ContactState::Separated).then(|| l.h(d));
                (
                    spring,
                    l.damping_weight(state),
                    Backlash::friction_applies(state),
                )
            }
        };
        for (i, [k, c, s]) in cursors.iter_mut().enumerate() {
            let mut n = 0.0;
            if let Some(h) = spring {
                n += k.eval(tau) * h;
            }
            if damper != 0.0 {
                n += damper * c.eval(tau) * dd;
            }
            load[i] = w * n;
            load[pairs + i] = if rubs { w * mu * s.eval(tau) * n } else { 0.0 };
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
                    s.cos[step * r - 1] = 2.0 * c.re;
                    s.sin[step * r - 1] = -2.0 * c.im;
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
            forces_on_orbit(&model, &nodes, sol.mesh_period, 1, 2 * n, 3 * n, None)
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
