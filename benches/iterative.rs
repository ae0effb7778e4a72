//! `K_h Δ = rhs` by BiCGStab with FFT products and the banded preconditioner
//! (`gearhbm_core::hbm::iterative`) against the dense LU (assembly + checked solve), on
//! nasa-like at 150, 300 and 500 rpm (where the automatic order needs N = 64–256), N = 32 …
//! 1024 (the dense LU only up to 512: at 1024 one solve takes seconds).
//!
//! A pre-pass prints, per N, the iterations, the relative residual and the difference
//! from the dense solution (relative to `|δ_1|`).

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use gearhbm::case::Case;
use gearhbm::core::hbm::exact::ExactSeries;
use gearhbm::core::hbm::galerkin::theta_coef;
use gearhbm::core::hbm::iterative::FftOperator;

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");
const ORDERS: [usize; 6] = [32, 64, 128, 256, 512, 1024];
const DENSE_UP_TO: usize = 512;

fn main() {
    let case = Case::load(Path::new(CASE)).expect("nasa-like case");
    let model = case.model();
    let series = ExactSeries::new(model).expect("series");
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(10)
        .configure_from_args();
    for rpm in [500.0, 300.0, 150.0] {
        let t_c = model.mesh_period_rpm(rpm);
        let w = std::f64::consts::TAU / t_c;
        println!("\n== {rpm} rpm: N, iterations, relative residual, |Δ_iter − Δ_LU| / |δ_1| ==");
        let mut g = c.benchmark_group(format!("solve_{rpm}rpm"));
        for n in ORDERS {
            let s = series.to_harmonic(n).expect("series");
            let sys = series.system(n, 1, t_c).expect("system");
            let rhs: Vec<f64> = sys.rhs.iter().copied().collect();
            let iterative = || {
                let op = FftOperator::new(
                    n,
                    &|q| theta_coef(&s.k, q, 1),
                    &|q| theta_coef(&s.c, q, 1),
                    w,
                    model.m_e,
                );
                op.solve(&rhs)
            };
            let it = iterative().expect("converges");
            if n <= DENSE_UP_TO {
                let lu = sys.clone().solve().expect("regular").to_vec();
                let d1 = lu[1].hypot(lu[2]);
                let diff = it
                    .delta
                    .iter()
                    .zip(&lu)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                println!(
                    "{n:>5} {:>4} {:.1e} {:.1e}",
                    it.iterations,
                    it.relative_residual,
                    diff / d1
                );
                g.bench_with_input(BenchmarkId::new("dense_lu", n), &n, |b, &n| {
                    b.iter(|| {
                        series
                            .system(black_box(n), 1, t_c)
                            .unwrap()
                            .solve()
                            .unwrap()
                    })
                });
            } else {
                println!("{n:>5} {:>4} {:.1e}", it.iterations, it.relative_residual);
            }
            g.bench_with_input(BenchmarkId::new("bicgstab_fft", n), &n, |b, _| {
                b.iter(|| iterative().unwrap())
            });
        }
        g.finish();
    }
    c.final_summary();
}
