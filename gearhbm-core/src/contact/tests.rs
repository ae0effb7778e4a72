use super::harmonic_balance::{BacklashHbm, ForceHarmonics};
use super::*;
use crate::model::GearModel;
use crate::model::tests::nasa_input;
use nalgebra::DVector;

pub(crate) fn nasa() -> GearModel {
    GearModel::new(&nasa_input()).unwrap()
}

#[test]
#[ignore]
fn explore() {
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&m, law, 32, 1).unwrap();
    for rpm in [
        8000.0, 9000.0, 10000.0, 11000.0, 12000.0, 13000.0, 13500.0, 14000.0, 14500.0, 15000.0,
        15500.0, 16000.0, 17000.0, 18000.0, 19000.0,
    ] {
        let t_c = m.mesh_period_rpm(rpm);
        for n in [8, 16, 32] {
            let lin = hbm.linear_solution(n, t_c).unwrap();
            match hbm.solve(n, t_c) {
                Ok(s) => {
                    let d = super::harmonic_balance::to_series(&s.delta);
                    let sum = ContactSummary::of(&m, &ContactModel::Backlash(law), &d, 1).unwrap();
                    println!(
                        "{rpm} N={n} it={} |d1|={:.4e} lin|d1|={:.4e} mean={:.4e} min={:.4e} sep={:.3} back={:.3}",
                        s.iterations,
                        d.amplitude(1),
                        super::harmonic_balance::to_series(&lin).amplitude(1),
                        d.mean,
                        sum.min_deflection,
                        sum.separated_fraction,
                        sum.back_fraction
                    );
                }
                Err(e) => println!("{rpm} N={n} error {e}"),
            }
        }
    }
}

/// `∂R/∂Δ` and `∂R/∂f` against central differences, at a state with separation and
/// back contact (the linear solution at 15,500 rpm with a small backlash, so that its
/// `d` crosses both levels), for both damping laws and with a static error.
#[test]
fn jacobian_matches_finite_differences() {
    let mut input = nasa_input();
    input.static_error = Some((alloc::vec![0.0, 0.4], alloc::vec![1.0e-6, -0.5e-6]));
    for (model, damping) in [
        (nasa(), ContactDamping::Contact),
        (GearModel::new(&input).unwrap(), ContactDamping::Always),
    ] {
        let law = Backlash::new(5e-6, damping).unwrap();
        let n = 6;
        let hbm = BacklashHbm::new(&model, law, n, 1).unwrap();
        let t_c = model.mesh_period_rpm(15500.0);
        let x = hbm.linear_solution(n, t_c).unwrap();
        let lin = hbm.linearize(n, t_c, &x).unwrap();
        let corr = hbm.correction(n, &x);
        assert!(corr.jumps.len() >= 4, "{:?}", corr.jumps);
        let scale = x.amax();
        // central differences: truncation h² R‴ ~ h²/|x|² relative, round-off ε|R|/h;
        // h = 1e-5 |x| balances them near 1e-10 relative to the Jacobian's scale
        let h = 1e-5 * scale;
        let jmax = lin.jacobian.amax();
        for j in 0..x.len() {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[j] += h;
            xm[j] -= h;
            let rp = hbm.linearize(n, t_c, &xp).unwrap().residual;
            let rm = hbm.linearize(n, t_c, &xm).unwrap().residual;
            let fd = (rp - rm) / (2.0 * h);
            for i in 0..x.len() {
                let err = (fd[i] - lin.jacobian[(i, j)]).abs();
                assert!(
                    err < 1e-7 * jmax,
                    "({i},{j}) fd {} vs {} ({damping:?})",
                    fd[i],
                    lin.jacobian[(i, j)]
                );
            }
        }
        let f = 1.0 / t_c;
        let hf = 1e-6 * f;
        let rp = hbm.linearize(n, 1.0 / (f + hf), &x).unwrap().residual;
        let rm = hbm.linearize(n, 1.0 / (f - hf), &x).unwrap().residual;
        let fd = (rp - rm) / (2.0 * hf);
        let dmax = lin.d_frequency.amax();
        for i in 0..x.len() {
            assert!(
                (fd[i] - lin.d_frequency[i]).abs() < 1e-7 * dmax,
                "df {i}: {} vs {}",
                fd[i],
                lin.d_frequency[i]
            );
        }
    }
}

/// Where `d > 0` throughout, Newton returns the linear solution to round-off (the
/// correction is exactly zero and the first step is the round-off of the linear solve).
#[test]
fn no_separation_is_the_linear_solution() {
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&m, law, 16, 1).unwrap();
    for rpm in [2000.0, 12000.0, 19000.0] {
        let t_c = m.mesh_period_rpm(rpm);
        let lin = hbm.linear_solution(16, t_c).unwrap();
        let s = hbm.solve(16, t_c).unwrap();
        let diff = (&s.delta - &lin).amax();
        assert!(diff <= 1e-14 * lin.amax(), "{rpm}: {diff:e}");
        let sum = ContactSummary::of(
            &m,
            &ContactModel::Backlash(law),
            &super::harmonic_balance::to_series(&s.delta),
            1,
        )
        .unwrap();
        assert_eq!(sum.impact, Impact::None);
        assert_eq!(sum.drive_fraction, 1.0);
    }
    let _ = DVector::<f64>::zeros(1);
    let _ = ForceHarmonics::Exact;
}
