//! Everything reported for one speed: the solved DTE with the mesh loads, friction
//! forces and bearing motion derived from it (docs/model.md §8).

use alloc::vec::Vec;

use crate::bearings::{BearingMotion, Bearings};
use crate::contact::summary::upper_half_envelope_at;
use crate::contact::{ContactModel, ContactSummary};
use crate::error::Result;
use crate::hbm::{Method, SolverOptions, Variant};
use crate::loads::{ContactLoads, LoadSeries, forces_on_orbit};
use crate::model::GearModel;
use crate::series::Series;
use crate::sixdof::SixDofResponse;
use crate::solution::Solution;
use crate::solution::{check_series, check_series_named};
use crate::solver::Solver;
use crate::time::ShootingOptions;

/// Which equations produced a [`Response`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// The SDOF equation in the DTE; bearing motion by one-way coupling.
    Sdof,
    /// The 6DOF model (docs/model.md §9) by shooting; the DTE is the composite
    /// `δ_c = δ_t + x_p − x_g` and the bearing motion is the model's own.
    SixDof,
}

impl ModelKind {
    /// `"sdof"` or `"6dof"`.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Sdof => "sdof",
            ModelKind::SixDof => "6dof",
        }
    }
}

/// The periodic response at one speed with its derived outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// The solved DTE `δ` (m) and how it was found.
    pub solution: Solution,
    /// Dynamic normal load of each pair `N_i = k_i (δ − ε) + (c_i/t_c)(δ′ − ε′)`
    /// (Eq. 18), N, `2N` harmonics; empty when not requested.
    pub loads: Vec<Series>,
    /// Friction force of each pair `F_fi = μ s_i N_i` (Eq. 19), N, `3N` harmonics;
    /// empty when not requested.
    pub friction: Vec<Series>,
    /// Bearing displacements `x_p, y_p, x_g, y_g` (m), with bearings.
    pub bearings: Option<BearingMotion>,
    /// Which equations were solved.
    pub model: ModelKind,
    /// Contact metrics of the solution (docs/model.md §11): the minimum mesh deflection,
    /// the fractions of the period on each flank, and for the linear model whether it
    /// loses contact (then the linear answer does not hold at this speed).
    pub contact: ContactSummary,
}

impl Response {
    /// `Err(Error::Overflow)` naming the first quantity (DTE, a pair's mesh load or
    /// friction force, a bearing displacement) that is not finite, with the inputs that
    /// scale it.
    ///
    /// [`Error::Overflow`]: crate::error::Error::Overflow
    pub fn check_finite(&self) -> Result<()> {
        self.solution.check_finite()?;
        for (i, s) in self.loads.iter().enumerate() {
            check_series_named(
                || alloc::format!("mesh_load[{i}]"),
                s,
                "the dynamic mesh load k_i (δ - ε) + c_i (δ' - ε')/t_c overflowed; it scales with mesh.stiffness and the DTE",
            )?;
        }
        for (i, s) in self.friction.iter().enumerate() {
            check_series_named(
                || alloc::format!("friction_force[{i}]"),
                s,
                "the friction force μ s_i N_i overflowed; it scales with mesh.friction_coefficient and the mesh load",
            )?;
        }
        if let Some(b) = &self.bearings {
            for (name, s) in [("xp", &b.xp), ("yp", &b.yp), ("xg", &b.xg), ("yg", &b.yg)] {
                check_series(
                    name,
                    s,
                    "the bearing displacement (force / (K_B - m Ω² + i c Ω)) overflowed; check bearings.stiffness_* and pair.mass_*",
                )?;
            }
        }
        Ok(())
    }
}

/// Derives loads, friction, bearing motion and contact metrics from solutions of one
/// model: the exact coefficient series the products need are computed once, for orders
/// up to `max_order`.
pub struct Responder<'a> {
    model: &'a GearModel,
    bearings: Option<&'a Bearings>,
    contact: ContactModel,
    series: LoadSeries,
    contact_loads: Option<ContactLoads>,
    /// The linear model's shooting reference, for the metrics of a series whose tail
    /// may move its minimum ([`Responder::contact_summary`]).
    orbit: Solver<'a>,
}

/// A harmonic balance series of the linear model whose upper half of harmonics has an
/// envelope of more than this fraction of the mean deflection at its minimum
/// ([`crate::contact::summary::upper_half_envelope_at`]) has its contact metrics taken on
/// the orbit instead (1e-3 of the mean is the accuracy promised for `min_deflection`).
pub const TAIL_LIMIT: f64 = 1e-3;
/// Gauss–Legendre stages of the orbit those metrics are taken on.
const ORBIT_STAGES: usize = 4;
/// Its step scale (the reference's default is 1).
const ORBIT_STEP_SCALE: f64 = 2.0;

impl<'a> Responder<'a> {
    /// Prepares the exact series of `k_i`, `c_i`, `s_i k_i`, `s_i c_i` (and their
    /// products with `ε`) for solutions of order up to `max_order` under the contact law
    /// `contact`.
    pub fn new(
        model: &'a GearModel,
        bearings: Option<&'a Bearings>,
        contact: &ContactModel,
        max_order: usize,
    ) -> Result<Self> {
        Self::new_to(model, bearings, contact, max_order, max_order)
    }

    /// [`Responder::new`] for [`Responder::respond_to`] with at most `harmonics`
    /// (`H`) only: the linear model's loads and `x` to `2H`, friction and `y` to `3H`
    /// ([`LoadSeries::new_to`], which computes the series the products need, `2H + N`
    /// and `3H + N` harmonics, instead of `3N` and `4N`). Asked for more, it refuses.
    pub fn new_to(
        model: &'a GearModel,
        bearings: Option<&'a Bearings>,
        contact: &ContactModel,
        max_order: usize,
        harmonics: usize,
    ) -> Result<Self> {
        let contact_loads = match contact {
            ContactModel::Linear => None,
            ContactModel::Backlash(law) => Some(ContactLoads::new(model, *law)?),
        };
        let mut orbit = Solver::new(model, SolverOptions::given(Method::Time, 1, Variant::Exact))?;
        // the metrics need 1e-3 of the mean deflection, not the reference's 1e-10
        orbit.shooting = ShootingOptions {
            stages: ORBIT_STAGES,
            step_scale: ORBIT_STEP_SCALE,
            ..ShootingOptions::default()
        };
        Ok(Responder {
            model,
            bearings,
            contact: *contact,
            series: LoadSeries::new_to(model, max_order.max(1), harmonics.max(1))?,
            contact_loads,
            orbit,
        })
    }

    /// The model.
    pub fn model(&self) -> &GearModel {
        self.model
    }

    /// The largest solution order whose loads it forms (a higher one is refused).
    pub fn max_order(&self) -> usize {
        self.series.max_order()
    }

    /// The contact metrics of `solution` under the responder's contact law: those of its
    /// series ([`ContactSummary::of`]), except where the linear model's series (of a
    /// method other than `time`, `ν = 1`) is too short for them. Its minimum carries the
    /// truncated tail, which a mesh stiffness with jumps makes slow to fall off: at low
    /// speed 1.1e-3 to 2.8e-3 of the mean deflection at `N = 64–256` on generated
    /// pairs. Where the envelope of its upper half of harmonics is more than
    /// [`TAIL_LIMIT`] of the mean at the minimum, the metrics are taken on the orbit of
    /// the shooting reference ([`Solver::solve_with_contact`]), as `--method time`
    /// reports them. The same for a backlash solution that keeps contact (it is the
    /// linear solution) where the linear orbit keeps contact too.
    pub fn contact_summary(&self, solution: &Solution) -> Result<ContactSummary> {
        let dte = &solution.dte;
        let (summary, at) =
            ContactSummary::located(self.model, &self.contact, dte, solution.subharmonic)?;
        // a backlash solution that keeps contact is the linear one, and its orbit the
        // linear orbit where that keeps contact too
        let linear = self.contact == ContactModel::Linear;
        if solution.method == Method::Time
            || solution.subharmonic != 1
            || !(linear || summary.min_deflection > 0.0)
            || upper_half_envelope_at(dte, at) <= TAIL_LIMIT * dte.mean.abs()
        {
            return Ok(summary);
        }
        // the orbit refines the series' metrics; where it cannot be had (a grid over the
        // integrator's step limit at a very low speed) the series' metrics stand rather
        // than the whole answer failing
        match self.orbit.solve_with_contact(solution.speed_rpm, false) {
            Ok((_, Some(on_orbit))) if linear => Ok(on_orbit),
            Ok((_, Some(on_orbit))) if on_orbit.min_deflection > 0.0 => Ok(ContactSummary {
                model: self.contact,
                ..on_orbit
            }),
            _ => Ok(summary),
        }
    }

    /// Loads, friction and (with bearings) the one-way bearing motion of an SDOF
    /// solution, and its contact metrics (`contact`, or computed from the solution when
    /// `None`). Under the backlash law the loads are the contact forces of each state
    /// ([`ContactLoads`]). Under the linear law a solution of an order above the
    /// prepared `max_order`, or from a responder of [`Responder::new_to`], is refused: its
    /// loads would miss terms of the coefficient series that were not computed. For a
    /// solution of method `time` pass the orbit's metrics
    /// ([`crate::solver::Solver::solve_with_contact`]): `None` takes them from its `N`
    /// harmonics, which carry the truncated tail.
    pub fn respond(&self, solution: Solution, contact: Option<ContactSummary>) -> Result<Response> {
        self.respond_to(solution, contact, usize::MAX)
    }

    /// [`Responder::respond`] with the linear model's loads and the bearing motion only to
    /// harmonic `2H` (loads, `x`) and `3H` (friction, `y`), `H = min(harmonics, N)`: what
    /// a table of `H` DTE harmonics prints, at `O(H N)` (or an FFT of `2H + 2N` points)
    /// per speed instead of `O(N²)`. The harmonics kept equal those of
    /// [`Responder::respond`] to round-off. The backlash model's contact forces are always
    /// whole.
    pub fn respond_to(
        &self,
        mut solution: Solution,
        contact: Option<ContactSummary>,
        harmonics: usize,
    ) -> Result<Response> {
        let contact = match contact {
            Some(c) => c,
            None => self.contact_summary(&solution)?,
        };
        let h = harmonics.min(solution.order);
        // the shooting reference's loads come from its orbit, not from its N harmonics
        let orbit = solution.orbit.take();
        let (loads, friction) = match (&self.contact_loads, orbit) {
            (cl, Some(nodes)) => forces_on_orbit(
                self.model,
                &nodes,
                solution.mesh_period,
                solution.subharmonic,
                2 * h,
                3 * h,
                cl.as_ref().map(|cl| cl.law()),
            ),
            (Some(cl), None) => cl.forces(self.model, &solution),
            (None, None) => {
                self.series.serves(solution.order, h)?;
                self.series.forces_to(&solution, 2 * h, 3 * h)
            }
        };
        let bearings = self.bearings.map(|b| {
            b.respond(
                &loads,
                &friction,
                core::f64::consts::TAU * solution.fundamental(),
            )
        });
        Ok(Response {
            solution,
            loads,
            friction,
            bearings,
            model: ModelKind::Sdof,
            contact,
        })
    }

    /// The DTE and its contact metrics alone, no loads, friction or bearing motion (what
    /// a CSV sweep without bearings prints).
    pub fn dte_only(
        &self,
        mut solution: Solution,
        contact: Option<ContactSummary>,
    ) -> Result<Response> {
        let contact = match contact {
            Some(c) => c,
            None => self.contact_summary(&solution)?,
        };
        solution.orbit = None;
        Ok(Response {
            solution,
            loads: Vec::new(),
            friction: Vec::new(),
            bearings: None,
            model: ModelKind::Sdof,
            contact,
        })
    }

    /// A 6DOF response: the loads and friction are integrated on the orbit of the
    /// composite `δ_c` ([`forces_on_orbit`]), the bearing motion is the 6DOF model's own,
    /// the contact metrics those of `δ_c` under the linear law (the 6DOF model is linear).
    pub fn respond_sixdof(&self, r: SixDofResponse) -> Result<Response> {
        let mut solution = r.solution();
        solution.orbit = None;
        let contact = r.contact;
        let n = solution.order;
        let (loads, friction) = forces_on_orbit(
            self.model,
            &r.orbit,
            solution.mesh_period,
            solution.subharmonic,
            2 * n,
            3 * n,
            None,
        );
        Ok(Response {
            loads,
            friction,
            solution,
            bearings: Some(r.motion),
            model: ModelKind::SixDof,
            contact,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hbm::{Method, SolverOptions, Variant};

    /// A responder prepared for `H` harmonics answers tables of up to `H` and refuses
    /// more, and one prepared for order `N` refuses a solution of a higher order, rather
    /// than returning loads that lack terms of the coefficient series.
    #[test]
    fn a_responder_for_h_harmonics_refuses_more() {
        let model = GearModel::new(&crate::model::tests::nasa_input()).unwrap();
        let opts = SolverOptions::given(Method::Galerkin, 16, Variant::Exact);
        let sol = crate::solver::Solver::new(&model, opts)
            .unwrap()
            .solve(3000.0)
            .unwrap();
        let r = Responder::new_to(&model, None, &ContactModel::Linear, 32, 8).unwrap();
        let ok = r.respond_to(sol.clone(), None, 8).unwrap();
        assert_eq!(ok.loads[0].harmonics(), 16);
        assert!(r.respond_to(sol.clone(), None, 9).is_err());
        assert!(r.respond(sol.clone(), None).is_err());
        // and a solution of an order above the prepared one, whatever the harmonics
        let small = Responder::new(&model, None, &ContactModel::Linear, 8).unwrap();
        assert!(small.respond_to(sol, None, 4).is_err());
    }
}
