//! The dense LU with its condition check (`gearhbm_core::lu`), side by side in one run on
//! random systems (entries uniform in ±0.5, 3 added to the diagonal: no singular draws,
//! some pivoting), at the sizes `2N + 1` of harmonic balance (docs/performance.md,
//! "Dense LU"):
//!
//! - `lu_solve_columns`: what the run-time path uses below `FAER_FROM` unknowns (the
//!   padded rows at the odd sizes up to 17, panels of four steps by columns above);
//! - `padded_rows`: the padded step-by-step elimination by rows at the same constant size
//!   (`lu_solve_padded`, the generated solvers' LU), up to 129 unknowns;
//! - `faer_copied`: faer's partial-pivoting LU and one solve on a copy of the matrix in
//!   faer's own storage (columns padded to its SIMD alignment), the copy included: what
//!   `hbm::linsolve::solve_checked` does from `FAER_FROM` unknowns (which also solves
//!   for the condition probe);
//! - `faer_in_place`: the same on the matrix's own column-major slice (unaligned
//!   columns), as `solve_checked` did before.
//!
//! `BENCH_QUICK=1` shortens the measurements.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use gearhbm::core::lu::{lu_solve_columns, lu_solve_padded, padded_width};

const SIZES: [usize; 8] = [11, 17, 33, 65, 95, 129, 257, 513];

/// The matrix (by columns) and right-hand side of size `n`, from a fixed xorshift seed.
fn system(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut s: u64 = 0x2545_F491_4F6C_DD1D;
    let mut rnd = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let a = (0..n * n)
        .map(|q| rnd() + if q % (n + 1) == 0 { 3.0 } else { 0.0 })
        .collect();
    let b = (0..n).map(|_| rnd()).collect();
    (a, b)
}

/// `lu_solve_padded::<D, W>` on the rows of the column-major `a`, for the sizes of
/// [`SIZES`] up to 129.
fn padded(n: usize, a: &[f64], b: &[f64]) -> Option<Box<dyn Fn() -> f64>> {
    macro_rules! sizes {
        ($($d:literal),*) => {
            match n {
                $($d => {
                    let mut m = Box::new([[0.0; $d]; $d]);
                    for (i, row) in m.iter_mut().enumerate() {
                        for (j, v) in row.iter_mut().enumerate() {
                            *v = a[j * $d + i];
                        }
                    }
                    let rhs: [f64; $d] = b.try_into().expect("size");
                    Some(Box::new(move || {
                        let mut x = rhs;
                        let rcond = lu_solve_padded::<$d, { padded_width($d) }>(
                            black_box(&m),
                            &mut x,
                        )
                        .expect("regular");
                        rcond + x[0]
                    }))
                })*
                _ => None,
            }
        };
    }
    sizes!(11, 17, 33, 65, 95, 129)
}

fn main() {
    let quick = std::env::var_os("BENCH_QUICK").is_some();
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(if quick { 100 } else { 500 }))
        .measurement_time(Duration::from_secs(if quick { 1 } else { 3 }))
        .sample_size(if quick { 10 } else { 30 })
        .configure_from_args();
    let mut g = c.benchmark_group("dense_lu");
    for n in SIZES {
        let (a, b) = system(n);
        g.bench_with_input(BenchmarkId::new("lu_solve_columns", n), &n, |bench, _| {
            bench.iter(|| {
                let mut x = b.clone();
                lu_solve_columns(black_box(&a), &mut x).expect("regular")
            })
        });
        if let Some(solve) = padded(n, &a, &b) {
            g.bench_with_input(BenchmarkId::new("padded_rows", n), &n, |bench, _| {
                bench.iter(&solve)
            });
        }
        let rhs = faer::Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        g.bench_with_input(BenchmarkId::new("faer_copied", n), &n, |bench, _| {
            bench.iter(|| {
                let m = faer::Mat::<f64>::from_fn(n, n, |i, j| black_box(&a)[j * n + i]);
                let lu = m.partial_piv_lu();
                faer::linalg::solvers::Solve::solve(&lu, rhs.as_ref())
            })
        });
        g.bench_with_input(BenchmarkId::new("faer_in_place", n), &n, |bench, _| {
            bench.iter(|| {
                let m = faer::MatRef::from_column_major_slice(black_box(&a), n, n);
                let lu = m.partial_piv_lu();
                faer::linalg::solvers::Solve::solve(&lu, rhs.as_ref())
            })
        });
    }
    g.finish();
    c.final_summary();
}
