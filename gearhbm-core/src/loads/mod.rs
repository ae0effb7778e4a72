//! Dynamic mesh loads and friction forces from a solved `δ` (docs/model.md §8,
//! Eq. 18–19), with the exact `k_i`, `c_i`, `s_i` whatever method found `δ`.

use alloc::borrow::Cow;
use alloc::vec::Vec;
use num_complex::Complex64;

use crate::error::Result;
use crate::model::GearModel;
use crate::periodic::PeriodicFn;
use crate::series::Series;
use crate::solution::Solution;

/// Exact Fourier series of the per-pair functions that multiply `δ` in the loads,
/// computed once per case up to the harmonics that solutions of order up to `max_order`
/// need for their loads to harmonic `2H` and friction forces to `3H` (`H = max_order`
/// from [`LoadSeries::new`], smaller from [`LoadSeries::new_to`]). Asked for a higher
/// order or more harmonics, the products miss terms: [`LoadSeries::serves`] says whether
/// a request is within them.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadSeries {
    mu: f64,
    max_order: usize,
    /// `H`: the loads are served to harmonic `2H`, the friction forces to `3H`.
    harmonics: usize,
    k: Vec<Series>,
    c: Vec<Series>,
    sk: Vec<Series>,
    sc: Vec<Series>,
    /// `k_i ε + c_i ε′/t_c` needs `t_c`: kept as the two parts, and alike times `s_i`.
    k_eps: Vec<Series>,
    c_deps: Vec<Series>,
    sk_eps: Vec<Series>,
    sc_deps: Vec<Series>,
    /// The coefficients' samples of the FFT route, kept between solutions.
    samples: SampleCache,
}

mod orbit;
mod product;

pub use orbit::forces_on_orbit;

use product::{Product, SampleCache, Spectrum, modulate, modulate_all, sub};

impl LoadSeries {
    /// Series for solutions of order up to `max_order` (ϑ-harmonics; with `ν > 1` fewer
    /// mesh harmonics are needed, and these suffice), for their whole loads (harmonics to
    /// `2N`) and friction forces (to `3N`).
    pub fn new(model: &GearModel, max_order: usize) -> Result<Self> {
        Self::new_to(model, max_order, max_order)
    }

    /// [`LoadSeries::new`] for the loads only to harmonic `2H` and the friction forces to
    /// `3H`, `H = min(harmonics, max_order)` ([`LoadSeries::forces_to`]): harmonic `q` of
    /// `k_i δ` needs the harmonics of `k_i` up to `q + N`, so `k_i`, `c_i` are computed to
    /// `2H + N` and `s_i k_i`, `s_i c_i` to `3H + N` instead of `3N` and `4N`. The series
    /// of the square-root terms (the damping `c_i ∝ sqrt(k_i)`) cost as the square of
    /// their harmonics, so a table of 8 harmonics of a solution of order 256 is served
    /// 10–12 times cheaper (measured on nasa-like at `N = 256`, `H = 8`, one core: 5.7 ms
    /// against 60–71 ms).
    pub fn new_to(model: &GearModel, max_order: usize, harmonics: usize) -> Result<Self> {
        let n = max_order;
        let h = harmonics.min(max_order);
        let mut ls = LoadSeries {
            mu: model.input.friction_coefficient,
            max_order: n,
            harmonics: h,
            k: Vec::new(),
            c: Vec::new(),
            sk: Vec::new(),
            sc: Vec::new(),
            k_eps: Vec::new(),
            c_deps: Vec::new(),
            sk_eps: Vec::new(),
            sc_deps: Vec::new(),
            samples: SampleCache::empty(),
        };
        // every series is an exact transform of its own (O(knots · harmonics), the
        // whole cost of a large order's set-up): taken side by side, each the same on
        // any thread
        let mut jobs: Vec<(Cow<'_, PeriodicFn>, usize)> = Vec::new();
        for p in &model.pairs {
            let sk = p.s.mul(&p.k)?;
            let sc = p.s.mul(&p.c)?;
            if let Some((e, de)) = &model.static_error {
                jobs.push((Cow::Owned(p.k.mul(e)?), 2 * h));
                jobs.push((Cow::Owned(p.c.mul(de)?), 2 * h));
                jobs.push((Cow::Owned(sk.mul(e)?), 3 * h));
                jobs.push((Cow::Owned(sc.mul(de)?), 3 * h));
            }
            jobs.push((Cow::Borrowed(&p.k), 2 * h + n));
            jobs.push((Cow::Borrowed(&p.c), 2 * h + n));
            jobs.push((Cow::Owned(sk), 3 * h + n));
            jobs.push((Cow::Owned(sc), 3 * h + n));
        }
        let transform = |(f, h): &(Cow<'_, PeriodicFn>, usize)| f.fourier(*h);
        #[cfg(feature = "std")]
        let mut series: Vec<Series> = {
            use rayon::prelude::*;
            jobs.par_iter().with_max_len(1).map(transform).collect()
        };
        #[cfg(not(feature = "std"))]
        let mut series: Vec<Series> = jobs.iter().map(transform).collect();
        // the jobs of a pair, in the order they were pushed: [ε terms,] k, c, sk, sc
        let per_pair = if model.static_error.is_some() { 8 } else { 4 };
        for pair in series.chunks_exact_mut(per_pair) {
            let (eps, own) = pair.split_at_mut(per_pair - 4);
            if let [k_eps, c_deps, sk_eps, sc_deps] = eps {
                ls.k_eps.push(core::mem::take(k_eps));
                ls.c_deps.push(core::mem::take(c_deps));
                ls.sk_eps.push(core::mem::take(sk_eps));
                ls.sc_deps.push(core::mem::take(sc_deps));
            }
            if let [k, c, sk, sc] = own {
                ls.k.push(core::mem::take(k));
                ls.c.push(core::mem::take(c));
                ls.sk.push(core::mem::take(sk));
                ls.sc.push(core::mem::take(sc));
            }
        }
        Ok(ls)
    }

    /// The largest solution order these series serve.
    pub fn max_order(&self) -> usize {
        self.max_order
    }

    /// Refuses a solution of order `order` whose loads are asked to harmonic `2h` and
    /// friction to `3h` when these series were not computed far enough for it.
    pub fn serves(&self, order: usize, h: usize) -> Result<()> {
        if order <= self.max_order && h <= self.harmonics {
            return Ok(());
        }
        Err(crate::error::Error::invalid(
            "harmonics",
            alloc::format!(
                "loads of a solution of order {order} to {h} harmonics asked of series prepared for order {} and {} harmonics",
                self.max_order,
                self.harmonics
            ),
        ))
    }

    /// `H` of [`LoadSeries::new_to`]: the loads are exact to harmonic `2H`, the friction
    /// forces to `3H` (`H = max_order` from [`LoadSeries::new`]).
    pub fn harmonics(&self) -> usize {
        self.harmonics
    }

    /// `z − (f ε + g ε̇)` to harmonic `h`, times `scale`, for `z` the harmonics of
    /// `f δ + g δ̇` ([`modulate_all`]), with `δ̇ = Ω_f dδ/dϑ`.
    fn force(
        mut z: Vec<Complex64>,
        f_eps: Option<&Series>,
        g_deps: Option<&Series>,
        sol: &Solution,
        scale: f64,
    ) -> Series {
        let nu = sol.subharmonic;
        if let (Some(fe), Some(gd)) = (f_eps, g_deps) {
            let inv_tc = 1.0 / sol.mesh_period;
            for (q, zq) in z.iter_mut().enumerate() {
                *zq -= sub(fe, q as i64, nu) + sub(gd, q as i64, nu) * inv_tc;
            }
        }
        for zq in &mut z {
            *zq *= scale;
        }
        Series::from_complex(&z)
    }

    /// The spectrum of `δ` and `δ̇` the products of `sol` start from.
    fn spectrum(sol: &Solution) -> Spectrum {
        Spectrum::of(&sol.dte, core::f64::consts::TAU * sol.fundamental())
    }

    /// Dynamic normal load of each pair, `N_i = k_i (δ − ε) + (c_i/t_c)(δ′ − ε′)` (Eq. 18),
    /// N, to harmonic `2N` of the solution's fundamental.
    pub fn mesh_loads(&self, sol: &Solution) -> Vec<Series> {
        self.mesh_loads_to(sol, 2 * sol.order)
    }

    /// [`LoadSeries::mesh_loads`] to harmonic `min(h, 2N)` only: each harmonic is its own
    /// finite sum, so these equal the first harmonics of the whole series to round-off,
    /// at `O(h N)` or an FFT of `2h + 2N` points instead of `O(N²)`.
    pub fn mesh_loads_to(&self, sol: &Solution, h: usize) -> Vec<Series> {
        self.pair_forces(sol, &Self::spectrum(sol), h, Force::Mesh)
    }

    /// Friction force of each pair, `F_fi = μ s_i N_i` (Eq. 19), N, to harmonic `3N`,
    /// with the exact products `s_i k_i`, `s_i c_i`.
    pub fn friction_forces(&self, sol: &Solution) -> Vec<Series> {
        self.friction_forces_to(sol, 3 * sol.order)
    }

    /// [`LoadSeries::friction_forces`] to harmonic `min(h, 3N)` only (the first harmonics
    /// of the whole series, to round-off).
    pub fn friction_forces_to(&self, sol: &Solution, h: usize) -> Vec<Series> {
        self.pair_forces(sol, &Self::spectrum(sol), h, Force::Friction)
    }

    /// [`LoadSeries::mesh_loads_to`] (to `h_mesh`) and [`LoadSeries::friction_forces_to`]
    /// (to `h_friction`) together, from one spectrum of `δ` and `δ̇`.
    pub fn forces_to(
        &self,
        sol: &Solution,
        h_mesh: usize,
        h_friction: usize,
    ) -> (Vec<Series>, Vec<Series>) {
        let sp = Self::spectrum(sol);
        (
            self.pair_forces(sol, &sp, h_mesh, Force::Mesh),
            self.pair_forces(sol, &sp, h_friction, Force::Friction),
        )
    }

    /// Every pair's mesh load (to `min(h, 2N)`) or friction force (to `min(h, 3N)`).
    fn pair_forces(&self, sol: &Solution, sp: &Spectrum, h: usize, which: Force) -> Vec<Series> {
        let (f, g, f_eps, g_deps, scale, top) = match which {
            Force::Mesh => (&self.k, &self.c, &self.k_eps, &self.c_deps, 1.0, 2),
            Force::Friction => (&self.sk, &self.sc, &self.sk_eps, &self.sc_deps, self.mu, 3),
        };
        let h = h.min(top * sol.order);
        let first_key = match which {
            Force::Mesh => 0,
            Force::Friction => f.len(),
        };
        let products: Vec<Product<'_>> = f
            .iter()
            .zip(g)
            .enumerate()
            .map(|(i, (f, g))| Product {
                f,
                g,
                key: Some(first_key + i),
            })
            .collect();
        modulate_all(&products, sp, sol.subharmonic, h, Some(&self.samples))
            .into_iter()
            .enumerate()
            .map(|(i, z)| Self::force(z, f_eps.get(i), g_deps.get(i), sol, scale))
            .collect()
    }
}

/// Which of a pair's forces [`LoadSeries::pair_forces`] forms.
#[derive(Clone, Copy)]
enum Force {
    /// `N_i` from `k_i`, `c_i`.
    Mesh,
    /// `F_fi` from `μ s_i k_i`, `μ s_i c_i`.
    Friction,
}

/// Mesh loads and friction forces of a solution of the backlash model (docs/model.md
/// §11): on each stretch of one contact state the pair's force is a piecewise-smooth
/// product, so its harmonics are the exact restricted Fourier integrals of the
/// coefficient functions between the switching instants, modulated by `δ`:
///
/// ```text
/// drive      N_i = k_i d + c_i ḋ            F_fi = μ s_i N_i
/// separated  N_i = a c_i ḋ                  F_fi = 0          (a = 1 for damping "always", else 0)
/// back       N_i = k_i (d + b_l) + c_i ḋ    F_fi = 0          (frictionless back flank)
/// ```
///
/// with `d = δ − ε`, `ḋ = dd/dt`. Where the solution stays on the drive flank these are
/// the loads of [`LoadSeries`].
#[derive(Clone, Debug, PartialEq)]
pub struct ContactLoads {
    law: crate::contact::Backlash,
    mu: f64,
    pairs: Vec<ContactPairFunctions>,
}

/// The functions one pair's forces restrict: `k_i`, `c_i`, `s_i k_i`, `s_i c_i`, and with
/// a static error `k_i ε`, `c_i ε′`, `s_i k_i ε`, `s_i c_i ε′`.
#[derive(Clone, Debug, PartialEq)]
struct ContactPairFunctions {
    k: PeriodicFn,
    c: PeriodicFn,
    sk: PeriodicFn,
    sc: PeriodicFn,
    eps: Option<[PeriodicFn; 4]>,
}

impl ContactLoads {
    /// The products each load needs, once per model and contact law.
    pub fn new(model: &GearModel, law: crate::contact::Backlash) -> Result<Self> {
        let mut pairs = Vec::with_capacity(model.pairs.len());
        for p in &model.pairs {
            let sk = p.s.mul(&p.k)?;
            let sc = p.s.mul(&p.c)?;
            let eps = match &model.static_error {
                None => None,
                Some((e, de)) => Some([p.k.mul(e)?, p.c.mul(de)?, sk.mul(e)?, sc.mul(de)?]),
            };
            pairs.push(ContactPairFunctions {
                k: p.k.clone(),
                c: p.c.clone(),
                sk,
                sc,
                eps,
            });
        }
        Ok(ContactLoads {
            law,
            mu: model.input.friction_coefficient,
            pairs,
        })
    }

    /// The contact law.
    pub fn law(&self) -> crate::contact::Backlash {
        self.law
    }

    /// `N_i` (`2N` harmonics) and `F_fi` (`3N`) of every pair for the solution `sol` of
    /// `model` (harmonics of its fundamental `1/(ν t_c)`), N.
    pub fn forces(&self, model: &GearModel, sol: &Solution) -> (Vec<Series>, Vec<Series>) {
        use crate::contact::ContactState;
        use crate::contact::deflection::Deflection;
        let nu = sol.subharmonic.max(1);
        let n = sol.order;
        let intervals =
            Deflection::new(&sol.dte, nu, model.static_error.as_ref()).intervals(self.law.backlash);
        let select = |keep: &dyn Fn(ContactState) -> bool| -> Vec<(f64, f64)> {
            intervals
                .iter()
                .filter(|i| keep(i.state))
                .map(|i| (i.start, i.end))
                .collect()
        };
        let always = self.law.damping == crate::contact::ContactDamping::Always;
        let drive = select(&|s| s == ContactState::Drive);
        let touching = select(&|s| s != ContactState::Separated);
        let damped = if always {
            alloc::vec![(0.0, 1.0)]
        } else {
            touching.clone()
        };
        let back = select(&|s| s == ContactState::Back);
        let sp = LoadSeries::spectrum(sol);
        // a restricted function's series in ϑ-harmonics, to harmonic h + N so that its
        // product with the N harmonics of δ is exact to harmonic h
        let restricted =
            |f: &PeriodicFn, set: &[(f64, f64)], h: usize| f.fourier_restricted(nu, set, h + n);
        let force = |k: &PeriodicFn,
                     c: &PeriodicFn,
                     eps: Option<(&PeriodicFn, &PeriodicFn)>,
                     k_set: &[(f64, f64)],
                     c_set: &[(f64, f64)],
                     h: usize| {
            let mut out = Series::from_complex(&modulate(
                &restricted(k, k_set, h),
                &restricted(c, c_set, h),
                &sp,
                1,
                h,
            ));
            if let Some((ke, cde)) = eps {
                out = out
                    .add_scaled(-1.0, &ke.fourier_restricted(nu, k_set, h))
                    .add_scaled(
                        -1.0 / sol.mesh_period,
                        &cde.fourier_restricted(nu, c_set, h),
                    );
            }
            out
        };
        let mut loads = Vec::with_capacity(self.pairs.len());
        let mut friction = Vec::with_capacity(self.pairs.len());
        for p in &self.pairs {
            let e = p.eps.as_ref();
            let mut load = force(
                &p.k,
                &p.c,
                e.map(|e| (&e[0], &e[1])),
                &touching,
                &damped,
                2 * n,
            );
            if self.law.backlash.is_finite() && !back.is_empty() {
                load =
                    load.add_scaled(self.law.backlash, &p.k.fourier_restricted(nu, &back, 2 * n));
            }
            loads.push(load);
            friction.push(
                force(
                    &p.sk,
                    &p.sc,
                    e.map(|e| (&e[2], &e[3])),
                    &drive,
                    &drive,
                    3 * n,
                )
                .scaled(self.mu),
            );
        }
        (loads, friction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Backlash, BacklashSolver, ContactDamping, ContactState};
    use crate::hbm::{Method, SolverOptions, Variant};
    use num_complex::Complex64;

    /// `N_i`, `F_fi` of a backlash solution against quadrature of the pointwise force
    /// law, split at every coefficient knot and switching instant (so the integrand is
    /// smooth on each piece and 32-point Gauss–Legendre on pieces of ≤ 1/512 of the
    /// period is exact to round-off for the 96 harmonics compared).
    fn check(rpm: f64, torque: f64, backlash: f64, damping: ContactDamping) -> (usize, usize) {
        let mut input = crate::model::tests::nasa_input();
        input.torque_pinion = torque;
        let model = GearModel::new(&input).unwrap();
        let law = Backlash::new(backlash, damping).unwrap();
        let opts = SolverOptions::given(Method::Galerkin, 32, Variant::Exact);
        let sol = BacklashSolver::new(&model, law, &opts)
            .unwrap()
            .solve(rpm)
            .unwrap()
            .solution;
        let (loads, friction) = ContactLoads::new(&model, law).unwrap().forces(&model, &sol);
        let t_c = sol.mesh_period;
        let dd = sol.dte.derivative();
        let intervals =
            crate::contact::deflection::Deflection::new(&sol.dte, 1, None).intervals(backlash);
        let mut cuts = model.knots();
        cuts.extend(intervals.iter().map(|i| i.start));
        cuts.sort_by(f64::total_cmp);
        let (gx, gw) = crate::quadrature::gauss_legendre(32);
        let mu = model.input.friction_coefficient;
        let mut seen = (0, 0);
        for (i, p) in model.pairs.iter().enumerate() {
            let (h_n, h_f) = (loads[i].harmonics(), friction[i].harmonics());
            let mut zn = alloc::vec![Complex64::new(0.0, 0.0); h_n + 1];
            let mut zf = alloc::vec![Complex64::new(0.0, 0.0); h_f + 1];
            for w in cuts.windows(2) {
                let pieces = (((w[1] - w[0]) * 512.0).ceil() as usize).max(1);
                let len = (w[1] - w[0]) / pieces as f64;
                for j in 0..pieces {
                    let a = w[0] + j as f64 * len;
                    for (x, wt) in gx.iter().zip(&gw) {
                        let tau = a + x * len;
                        let d = sol.dte.eval(tau);
                        let ddot = dd.eval(tau) / t_c;
                        let state = law.state(d);
                        let (k, c) = (p.k.eval(tau), p.c.eval(tau));
                        let damp = law.damping_weight(state) * c * ddot;
                        let n = damp + k * law.h(d);
                        let f = if state == ContactState::Drive {
                            mu * p.s.eval(tau) * n
                        } else {
                            0.0
                        };
                        if state != ContactState::Drive {
                            seen.0 += 1;
                        }
                        if state == ContactState::Back {
                            seen.1 += 1;
                        }
                        let e = Complex64::from_polar(1.0, -core::f64::consts::TAU * tau);
                        let mut z = Complex64::new(wt * len, 0.0);
                        for q in 0..=h_f {
                            if q <= h_n {
                                zn[q] += z * n;
                            }
                            zf[q] += z * f;
                            z *= e;
                        }
                    }
                }
            }
            for (s, z) in [(&loads[i], zn), (&friction[i], zf)] {
                let want = Series::from_complex(&z);
                let scale = want.max_abs();
                let err = s.add_scaled(-1.0, &want).max_abs();
                assert!(err <= 1e-10 * scale, "pair {i}: error {err:e} of {scale:e}");
            }
        }
        seen
    }

    /// Series computed only to the harmonics the first `2H` (`3H`) harmonics of the
    /// products need (`new_to`) give the loads and friction forces of the whole series
    /// (`new`) to the round-off of the coefficients' quadrature, whose point count
    /// follows the highest harmonic computed: 1e-13 of each force's largest harmonic
    /// leaves a wide margin over the 4e-16 seen. With a static error (its `ε` products)
    /// and without, for solutions of order 16 and 32 with `H = 8`, and a solution of an
    /// order below `H` (`H` is then the order).
    #[test]
    fn series_to_the_needed_harmonics_give_the_whole_ones() {
        let mut with_error = crate::model::tests::nasa_input();
        with_error.static_error = Some((alloc::vec![0.0, 0.4], alloc::vec![1.0e-6, -0.5e-6]));
        for input in [crate::model::tests::nasa_input(), with_error] {
            let model = GearModel::new(&input).unwrap();
            let whole = LoadSeries::new(&model, 32).unwrap();
            let cut = LoadSeries::new_to(&model, 32, 8).unwrap();
            assert_eq!(cut.harmonics(), 8);
            for (n, h) in [(16, 8), (32, 8), (4, 4)] {
                let opts = SolverOptions::given(Method::Galerkin, n, Variant::Exact);
                let sol = crate::solver::Solver::new(&model, opts)
                    .unwrap()
                    .solve(3000.0)
                    .unwrap();
                let (l, f) = cut.forces_to(&sol, 2 * h, 3 * h);
                let (lw, fw) = (whole.mesh_loads(&sol), whole.friction_forces(&sol));
                for (a, b) in l.iter().zip(&lw).chain(f.iter().zip(&fw)) {
                    assert_eq!(a.harmonics(), b.harmonics().min(a.harmonics()));
                    let b = b.truncated(a.harmonics());
                    let err = a.add_scaled(-1.0, &b).max_abs();
                    assert!(
                        err <= 1e-13 * b.max_abs(),
                        "N = {n}: {err:e} of {:e}",
                        b.max_abs()
                    );
                }
            }
        }
    }

    #[test]
    fn separated_orbit_loads_match_quadrature() {
        // 15,500 rpm: the resonant branch separates (single-sided impacts)
        let (sep, _) = check(15500.0, 62.14, 1.0e-4, ContactDamping::Contact);
        assert!(sep > 0, "the test orbit must leave the drive flank");
        check(15500.0, 62.14, 1.0e-4, ContactDamping::Always);
        // a fifth of the torque and 2 µm of backlash: back-flank impacts (30 % of the
        // period at 14,000 rpm)
        let (_, back) = check(14000.0, 12.0, 2.0e-6, ContactDamping::Contact);
        assert!(back > 0, "the test orbit must strike the back flank");
    }

    #[test]
    fn drive_only_orbit_equals_linear_loads() {
        let model = GearModel::new(&crate::model::tests::nasa_input()).unwrap();
        let law = Backlash::new(1.0e-4, ContactDamping::Contact).unwrap();
        let opts = SolverOptions::given(Method::Galerkin, 16, Variant::Exact);
        let sol = BacklashSolver::new(&model, law, &opts)
            .unwrap()
            .solve(3000.0)
            .unwrap()
            .solution;
        let (a, b) = ContactLoads::new(&model, law).unwrap().forces(&model, &sol);
        let ls = LoadSeries::new(&model, 16).unwrap();
        for (x, y) in a
            .iter()
            .zip(ls.mesh_loads(&sol))
            .chain(b.iter().zip(ls.friction_forces(&sol)))
        {
            // the same integrals, summed per segment instead of by the knot sum
            assert!(x.add_scaled(-1.0, &y).max_abs() <= 1e-12 * y.max_abs());
        }
    }
}
