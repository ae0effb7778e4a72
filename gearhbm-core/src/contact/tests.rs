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

#[test]
#[ignore]
fn timing() {
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    for force in [
        ForceHarmonics::Exact,
        ForceHarmonics::Aft { oversampling: 4 },
    ] {
        for n in [8usize, 16, 32, 64] {
            let mut hbm = BacklashHbm::new(&m, law, n, 1).unwrap();
            hbm.force = force;
            let t_c = m.mesh_period_rpm(15500.0);
            let s = hbm.solve(n, t_c).unwrap();
            let t0 = std::time::Instant::now();
            let reps = 200;
            for _ in 0..reps {
                std::hint::black_box(hbm.linearize(n, t_c, &s.delta).unwrap());
            }
            let dt = t0.elapsed().as_secs_f64() / reps as f64;
            let t0 = std::time::Instant::now();
            for _ in 0..reps {
                std::hint::black_box(hbm.correction(n, &s.delta));
            }
            let dc = t0.elapsed().as_secs_f64() / reps as f64;
            let dte = super::harmonic_balance::to_series(&s.delta);
            let t0 = std::time::Instant::now();
            for _ in 0..reps {
                let d = super::deflection::Deflection::new(&dte, 1, None);
                std::hint::black_box(d.intervals(1e-4));
            }
            let di = t0.elapsed().as_secs_f64() / reps as f64;
            println!(
                "{force:?} N={n}: linearize {:.1} us, correction {:.1} us, intervals {:.1} us, newton its {}",
                dt * 1e6,
                dc * 1e6,
                di * 1e6,
                s.iterations
            );
        }
    }
}

#[test]
#[ignore]
fn timing_parts() {
    let m = nasa();
    let n = 8;
    let iv = [(0.2, 0.55)];
    let t0 = std::time::Instant::now();
    for _ in 0..200 {
        std::hint::black_box(m.k_total.fourier_restricted(1, &iv, 2 * n));
    }
    println!(
        "K restricted {:.1} us",
        t0.elapsed().as_secs_f64() / 200.0 * 1e6
    );
    let t0 = std::time::Instant::now();
    for _ in 0..200 {
        std::hint::black_box(m.c_total.fourier_restricted(1, &iv, 2 * n));
    }
    println!(
        "C restricted {:.1} us",
        t0.elapsed().as_secs_f64() / 200.0 * 1e6
    );
    println!(
        "K segs {} C segs {} roots per C seg {:?}",
        m.k_total.segments().len(),
        m.c_total.segments().len(),
        m.c_total
            .segments()
            .iter()
            .map(|s| s.roots.len())
            .collect::<Vec<_>>()
    );
}

#[test]
#[ignore]
fn gl_phase() {
    let (x, w) = crate::quadrature::gauss_legendre(16);
    for th in [4.0f64, 6.0, 8.0, 10.0, 12.0, 14.0] {
        let mut q = num_complex::Complex64::new(0.0, 0.0);
        for (a, b) in x.iter().zip(&w) {
            q += num_complex::Complex64::from_polar(*b, -th * a);
        }
        let ex = (num_complex::Complex64::new(1.0, 0.0)
            - num_complex::Complex64::from_polar(1.0, -th))
            / num_complex::Complex64::new(0.0, th);
        println!("{th} {:e}", (q - ex).norm());
    }
    println!("{:?}", x);
    println!("{:?}", w);
}

#[test]
#[ignore]
fn perf_correction() {
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let n = 16;
    let hbm = BacklashHbm::new(&m, law, n, 1).unwrap();
    let t_c = m.mesh_period_rpm(15500.0);
    let s = hbm.solve(n, t_c).unwrap();
    let t0 = std::time::Instant::now();
    for _ in 0..5000 {
        std::hint::black_box(hbm.correction(n, &s.delta));
    }
    println!(
        "correction {:.1} us",
        t0.elapsed().as_secs_f64() / 5000.0 * 1e6
    );
    let c = hbm.correction(n, &s.delta);
    println!("{:?}", c.jumps);
}

#[test]
#[ignore]
fn perf_parts2() {
    let m = nasa();
    let iv = [(0.5158383990912361, 0.8678586980618255)];
    let reps = 5000;
    for h in [16usize, 32, 64] {
        let t0 = std::time::Instant::now();
        for _ in 0..reps {
            std::hint::black_box(m.k_total.fourier_restricted(1, &iv, h));
        }
        let a = t0.elapsed().as_secs_f64() / reps as f64 * 1e6;
        let t0 = std::time::Instant::now();
        for _ in 0..reps {
            std::hint::black_box(m.c_total.fourier_restricted(1, &iv, h));
        }
        let b = t0.elapsed().as_secs_f64() / reps as f64 * 1e6;
        println!("h={h}: K {a:.1} us, C {b:.1} us");
    }
    println!("K knots {:?}", m.k_total.knots());
    for s in m.c_total.segments() {
        println!("{:?}", s);
    }
}

#[test]
#[ignore]
fn explore_branch() {
    use super::branch::*;
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let n: usize = std::env::var("N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(16);
    let hbm = BacklashHbm::new(&m, law, n, 1).unwrap();
    let mut oracle = OrbitStability::new(&hbm);
    let opts = SpeedBranchOptions {
        order: n,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let b = continue_speed(
        &hbm,
        12000.0,
        19000.0,
        &opts,
        Some(&mut oracle),
        &mut |_| true,
    )
    .unwrap();
    let dt = t0.elapsed().as_secs_f64();
    let t0 = std::time::Instant::now();
    let b2 = continue_speed(&hbm, 12000.0, 19000.0, &opts, None, &mut |_| true).unwrap();
    let dt2 = t0.elapsed().as_secs_f64();
    println!(
        "points {} ({}) time {dt:.3} s, without stability {dt2:.3} s, stop {:?}",
        b.points.len(),
        b2.points.len(),
        b.stop
    );
    for (i, p) in b.points.iter().enumerate() {
        if i % 5 == 0
            || p.fold
            || b.period_doublings
                .iter()
                .any(|d| d.after_point == i || d.after_point + 1 == i)
        {
            let st = p
                .stability
                .as_ref()
                .map(|s| (s.max_multiplier, s.stable, s.multipliers.clone()));
            println!(
                "{i} {:.2} |d1|={:.4e} mean={:.4e} min={:.4e} sep={:.3} back={:.3} fold={} st={:?}",
                p.speed_rpm,
                p.dte.amplitude(1),
                p.dte.mean,
                p.contact.min_deflection,
                p.contact.separated_fraction,
                p.contact.back_fraction,
                p.fold,
                st
            );
        }
    }
    for f in b.folds() {
        println!("fold at {:.3} rpm", b.points[f].speed_rpm);
    }
    for d in &b.period_doublings {
        println!("PD at {:.3} rpm after {}", d.speed_rpm, d.after_point);
    }
}
