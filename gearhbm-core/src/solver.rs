//! One entry point for every method: prepare once per case, solve per speed.

use alloc::format;
use alloc::string::String;
use alloc::sync::Arc;
use alloc::vec::Vec;

use crate::contact::summary::ContactSummary;
use crate::error::{Error, Result};
use crate::hbm::auto::{AutoOrder, natural_harmonic, orders, solve_auto_with};
use crate::hbm::exact::ExactSeries;
use crate::hbm::galerkin::galerkin_operator;
use crate::hbm::{HarmonicOperator, HarmonicSystem, Method, Order, SolverOptions};
use crate::model::GearModel;
use crate::reference::SdofSystem;
use crate::series::Series;
use crate::solution::{Solution, Stability};
use crate::time::{
    OrbitNodes, Output, ShootingOptions, Watch, Watched, periodic_steady_state,
    periodic_steady_state_recorded,
};

/// The shooting reference's DTE, stability, watched minimum and orbit nodes (δ, δ′).
type TimeReference = (Series, Stability, Option<Watched>, Option<Arc<OrbitNodes>>);

/// What is prepared once per case.
enum Prepared<'a> {
    /// Galerkin or collocation at a given order.
    Operator(HarmonicOperator),
    /// The automatic order: the exact series, grown to what the orders tried need.
    Auto(ExactSeries<'a>),
    /// Fixed-order generated formulas, prepared (the parts of `K_h` per power of `t_c`).
    Fixed(alloc::boxed::Box<crate::fixed::PreparedGear>),
    /// Time-domain reference: nothing to prepare.
    Time,
}

/// A solver for one gear model and one set of options: [`Solver::new`] prepares what
/// does not depend on the speed (coefficient series, projection matrices), then
/// [`Solver::solve`] returns the periodic DTE `δ` (m) at each pinion speed (rpm).
///
/// ```
/// use gearhbm_core::hbm::{Method, SolverOptions, Variant};
/// use gearhbm_core::solver::Solver;
/// # use gearhbm_core::{geometry::PairInput, model::{GearInput, GearModel}, stiffness::StiffnessInput};
/// # let input = GearInput {
/// #     pair: PairInput { pinion_teeth: 28, gear_teeth: 28, base_radius_pinion: 0.04176934,
/// #         base_radius_gear: 0.04176934, outside_radius_pinion: 0.047625,
/// #         outside_radius_gear: 0.047625, center_distance: 0.0889,
/// #         pressure_angle: 20f64.to_radians() },
/// #     inertia_pinion: 2.0e-4, inertia_gear: 2.0e-4, torque_pinion: 62.14, torque_gear: None,
/// #     friction_coefficient: 0.04, damping_ratio: 0.05,
/// #     stiffness: StiffnessInput::Rectangular { k: 9.0e7 }, static_error: None };
/// let model = GearModel::new(&input)?;
/// // the paper's direct method at N = 5, and the shooting reference to compare with
/// let hbm = Solver::new(&model, SolverOptions::given(Method::Galerkin, 5, Variant::Truncated))?;
/// let reference = Solver::new(&model, SolverOptions::given(Method::Time, 5, Variant::Exact))?;
/// for rpm in [1000.0, 3000.0] {
///     let (a, b) = (hbm.solve(rpm)?.dte, reference.solve(rpm)?.dte);
///     // a few per cent at the paper's order (docs/model.md, "Accuracy to expect")
///     assert!((a.amplitude(1) - b.amplitude(1)).abs() < 0.1 * b.amplitude(1));
/// }
/// # Ok::<(), gearhbm_core::error::Error>(())
/// ```
pub struct Solver<'a> {
    model: &'a GearModel,
    options: SolverOptions,
    prepared: Prepared<'a>,
    /// Integrator settings of the time reference and of the stability check.
    pub shooting: ShootingOptions,
}

impl<'a> Solver<'a> {
    /// Checks the options and prepares the speed-independent parts (coefficient series,
    /// projection matrices).
    pub fn new(model: &'a GearModel, options: SolverOptions) -> Result<Self> {
        options.validate()?;
        let nu = options.subharmonic;
        let prepared = match (options.method, options.order) {
            (Method::Galerkin, Order::Given(n)) => {
                Prepared::Operator(galerkin_operator(model, options.variant, n, nu)?)
            }
            (Method::Galerkin, Order::Auto { .. }) => Prepared::Auto(ExactSeries::new(model)?),
            (Method::Collocation, Order::Given(n)) => {
                #[cfg(feature = "std")]
                {
                    let m = options.collocation_points(n);
                    Prepared::Operator(crate::hbm::collocation::collocation_operator(
                        model, n, m, nu,
                    ))
                }
                #[cfg(not(feature = "std"))]
                {
                    let _ = n;
                    return Err(Error::invalid(
                        "solver.method",
                        "collocation needs the FFT of feature \"std\"",
                    ));
                }
            }
            (Method::Fixed, Order::Given(n)) => Prepared::Fixed(alloc::boxed::Box::new(
                crate::fixed_inputs::prepare(model, options.variant, n, nu)?,
            )),
            (Method::Time, Order::Given(_)) => Prepared::Time,
            (m, Order::Auto { .. }) => {
                return Err(Error::invalid(
                    "solver.order",
                    format!("method \"{}\" needs an explicit order", m.name()),
                ));
            }
        };
        Ok(Solver {
            model,
            options,
            prepared,
            shooting: ShootingOptions::default(),
        })
    }

    /// The options.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// The model.
    pub fn model(&self) -> &GearModel {
        self.model
    }

    /// The periodic response at pinion speed `rpm`, without the stability check.
    pub fn solve(&self, rpm: f64) -> Result<Solution> {
        Ok(self.solve_watched(rpm, false)?.0)
    }

    /// [`Solver::solve`] (with the Floquet multipliers when `stability`), and for the
    /// shooting reference (method `time`) the contact metrics of its periodic orbit:
    /// `min_τ d(τ)` (`d = δ − ε`) and the share of the period with `d ≤ 0`, found on the
    /// integrator's collocation polynomials ([`crate::time::Watch`]), so exact to the
    /// integrator's accuracy whatever `order` of harmonics it reports. (From the `N`
    /// reported harmonics, as [`ContactSummary::of`] would take them, the minimum is off by
    /// the truncated tail: at `N = 8` by 38 % of the mean deflection on a generated pair at
    /// 300 rpm.) `None` for the other methods: their answer is the series itself, whose
    /// metrics [`ContactSummary::of`] gives.
    pub fn solve_with_contact(
        &self,
        rpm: f64,
        stability: bool,
    ) -> Result<(Solution, Option<ContactSummary>)> {
        let (mut sol, watched) = self.solve_watched(rpm, true)?;
        if stability && sol.stability.is_none() {
            sol.stability = Some(self.stability(rpm)?);
            sol.check_finite()?;
        }
        let contact =
            watched.map(|w| ContactSummary::of_linear_orbit(w.min.value, w.nonpositive_fraction));
        Ok((sol, contact))
    }

    /// The solution and, for method `time` with `watch`, the orbit's contact metrics.
    fn solve_watched(&self, rpm: f64, watch: bool) -> Result<(Solution, Option<Watched>)> {
        self.model.check_speed("speed_rpm", rpm)?;
        let t_c = self.model.mesh_period_rpm(rpm);
        let o = &self.options;
        let variant = match o.method {
            Method::Fixed | Method::Galerkin => Some(o.variant),
            _ => None,
        };
        let mut sol = Solution {
            speed_rpm: rpm,
            mesh_period: t_c,
            method: o.method,
            variant,
            order: 0,
            subharmonic: o.subharmonic,
            dte: Series::zeros(0),
            error_estimate: None,
            converged: None,
            stability: None,
            orbit: None,
        };
        let mut watched = None;
        match (&self.prepared, o.order) {
            (Prepared::Auto(series), Order::Auto { .. }) => {
                let a = self.auto(series, t_c)?;
                sol.order = a.order;
                sol.dte = a.dte;
                sol.error_estimate = Some(a.error_estimate);
                sol.converged = Some(a.converged);
            }
            (Prepared::Operator(op), Order::Given(n)) => {
                sol.order = n;
                sol.dte = op.at(t_c).solve()?;
            }
            (Prepared::Fixed(inputs), Order::Given(n)) => {
                sol.order = n;
                sol.dte = crate::fixed_inputs::solve_dte(inputs, t_c)?;
            }
            (Prepared::Time, Order::Given(n)) => {
                sol.order = n;
                let (dte, stab, w, nodes) = self.time_reference(t_c, n, watch)?;
                sol.dte = dte;
                sol.stability = Some(stab);
                sol.orbit = nodes;
                watched = w;
            }
            (_, Order::Auto { .. }) | (Prepared::Auto(..), Order::Given(_)) => {
                unreachable!("Solver::new prepares the automatic order exactly for Order::Auto")
            }
        }
        sol.check_finite()?;
        Ok((sol, watched))
    }

    /// [`Solver::solve`] plus the Floquet multipliers (by shooting) when the method did
    /// not compute them already.
    pub fn solve_with_stability(&self, rpm: f64) -> Result<Solution> {
        let mut sol = self.solve(rpm)?;
        if sol.stability.is_none() {
            sol.stability = Some(self.stability(rpm)?);
        }
        sol.check_finite()?;
        Ok(sol)
    }

    /// Floquet multipliers of the SDOF equation at `rpm` (monodromy over one mesh period,
    /// [`crate::stability::multipliers`] with [`Solver::shooting`]).
    pub fn stability(&self, rpm: f64) -> Result<Stability> {
        crate::stability::multipliers(self.model, rpm, &self.shooting)
            .map_err(|e| self.named_time_error(e))
    }

    /// The 6DOF model's periodic steady state at `rpm` (docs/model.md §9) by shooting:
    /// needs method `time`, an explicit order `N` and `ν = 1`; uses [`Solver::shooting`].
    pub fn solve_sixdof(
        &self,
        bearings: &crate::bearings::Bearings,
        rpm: f64,
    ) -> Result<crate::sixdof::SixDofResponse> {
        let o = &self.options;
        if o.method != Method::Time {
            return Err(Error::invalid(
                "solver.method",
                format!(
                    "the 6DOF model is solved by shooting only: use method \"time\" (got \"{}\")",
                    o.method.name()
                ),
            ));
        }
        if o.subharmonic != 1 {
            return Err(Error::invalid(
                "solver.subharmonic",
                "the 6DOF model is solved at the mesh period only: subharmonic must be 1",
            ));
        }
        let Order::Given(n) = o.order else {
            return Err(Error::invalid(
                "solver.order",
                "the 6DOF model needs an explicit order",
            ));
        };
        crate::sixdof::solve_sixdof(self.model, bearings, rpm, n, &self.shooting)
    }

    /// `K_h` and its right-hand side at `rpm` (Galerkin: at the order the automatic
    /// choice settles on; fixed: the generated formulas; collocation: Eq. 16a).
    pub fn harmonic_system(&self, rpm: f64) -> Result<HarmonicSystem> {
        self.model.check_speed("speed_rpm", rpm)?;
        let t_c = self.model.mesh_period_rpm(rpm);
        match (&self.prepared, self.options.order) {
            (Prepared::Auto(series), Order::Auto { .. }) => {
                let a = self.auto(series, t_c)?;
                series.system(a.order, self.options.subharmonic, t_c)
            }
            (Prepared::Operator(op), _) => Ok(op.at(t_c)),
            (Prepared::Fixed(prepared), Order::Given(_)) => {
                Ok(crate::fixed_inputs::solve(prepared, t_c)?.0)
            }
            _ => Err(Error::invalid(
                "solver.method",
                "the time-domain reference has no harmonic matrix K_h; choose fixed, galerkin or collocation",
            )),
        }
    }

    /// A step count the time-domain machinery refuses, blamed on what causes it: the
    /// coefficient tables' nodes (every segment takes at least two steps) or the speed.
    fn named_time_error(&self, e: Error) -> Error {
        let Error::Time(crate::time::TimeError::TooManySteps { needed, max }) = e else {
            return e;
        };
        let knots = self.model.knots().len();
        let (key, cause) = if 2 * knots > max / 2 {
            (
                "mesh.stiffness",
                format!("the coefficient tables have {knots} nodes in a mesh cycle; resample them"),
            )
        } else {
            (
                "speed_rpm",
                String::from(
                    "the speed is low against the natural frequency; raise it or use method = \"galerkin\"",
                ),
            )
        };
        Error::invalid(
            key,
            format!(
                "the time-domain reference (also the Floquet stability check) would need {needed} steps per mesh period, more than its limit {max}: {cause}"
            ),
        )
    }

    /// The automatic order at mesh period `t_c`, from the first order that the natural
    /// frequency of the mean mesh stiffness `k_m` sets (docs/performance.md "Automatic
    /// order").
    fn auto(&self, series: &ExactSeries<'_>, t_c: f64) -> Result<AutoOrder> {
        let Order::Auto {
            tolerance,
            max_order,
        } = self.options.order
        else {
            return Err(Error::invalid("solver.order", "not the automatic order"));
        };
        let nu = self.options.subharmonic;
        let h = natural_harmonic(self.model.k_m, self.model.m_e, t_c) * nu as f64;
        let list = orders(h, nu, max_order);
        solve_auto_with(&list, nu, tolerance, |n, prev| {
            series.solve_from(n, nu, t_c, prev)
        })
    }

    /// Shooting: `δ` harmonics (ϑ-harmonic `q` = mesh harmonic `q/ν`) and stability.
    fn time_reference(&self, t_c: f64, n: usize, watch: bool) -> Result<TimeReference> {
        let nu = self.options.subharmonic;
        let sys = SdofSystem::new(self.model, t_c);
        let mut opts = self.shooting.clone();
        opts.harmonics = n / nu;
        // the mesh deflection d = δ − ε over the orbit (one mesh period: the linear
        // model's periodic response has the mesh period whatever ν)
        let offset = |tau: f64| self.model.static_error_at(tau);
        let outputs = [Output::State(0)];
        let (sol, watched, nodes) = if watch {
            let w = Watch {
                output: 0,
                offset: &offset,
            };
            // δ′ beside δ at the nodes, for the loads (Solution::orbit)
            let recorded = [Output::State(1)];
            let (sol, watched, nodes) =
                periodic_steady_state_recorded(&sys, &opts, &outputs, &recorded, &w)
                    .map_err(|e| self.named_time_error(e.into()))?;
            (sol, Some(watched), Some(Arc::new(nodes)))
        } else {
            let sol = periodic_steady_state(&sys, &opts, &outputs)
                .map_err(|e| self.named_time_error(e.into()))?;
            (sol, None, None)
        };
        let h = &sol.harmonics[0];
        let mut dte = Series::zeros(n);
        dte.mean = h.mean();
        for q in (nu..=n).step_by(nu) {
            dte.cos[q - 1] = h.a[q / nu];
            dte.sin[q - 1] = h.b[q / nu];
        }
        let stab = Stability::linear(sol.multipliers().to_vec(), sol.max_multiplier());
        Ok((dte, stab, watched, nodes))
    }
}

/// `steps` pinion speeds evenly spaced from `from` to `to` inclusive; `steps = 1` gives
/// `from` alone (the CLI requires `from = to` then).
pub fn speed_grid(from: f64, to: f64, steps: usize) -> Vec<f64> {
    if steps <= 1 {
        return alloc::vec![from];
    }
    (0..steps)
        .map(|j| from + (to - from) * j as f64 / (steps - 1) as f64)
        .collect()
}
