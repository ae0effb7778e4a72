//! The dense LU of every harmonic-balance solve, with its one singularity criterion,
//! `no_std`. The generated fixed-order solvers call [`lu_solve_padded`] on stack arrays,
//! the run-time harmonic balance [`lu_solve_columns`] on its `K_h` and Jacobians (through
//! [`crate::hbm::linsolve::solve_checked`], below its faer threshold), so a speed is
//! refused as singular by the same rule whichever path solves it. [`lu_solve`] /
//! [`lu_solve_rows`] are the plain row-by-row elimination, in place: the reference the
//! padded copies are tested against. (The time-domain integrator's stage systems, a few
//! unknowns factored once for several right-hand sides, keep their own small LU in
//! `time`.)
//!
//! Two eliminations, one arithmetic: at the fixed sizes (`D` of [`lu_solve_padded`], and
//! the odd sizes up to 17 of [`lu_solve_columns`], `2N + 1` for the orders `N ≤ 8`) the
//! matrix is stored by rows padded to blocks of four columns, one step at a time, whose
//! loops unroll on the constant size; at every other size by columns, in panels of four steps
//! (`columns`), whose inner loops run down contiguous columns. Both do the same
//! operations on every entry in the same order, so they give the same solution to the
//! bit (tested against plain step-by-step elimination).
//!
//! Written here rather than taken from nalgebra so that the generated solvers need
//! nothing but `core` (no `libm` feature wiring, no `SMatrix` in the generated API) and
//! their stack use is one padded `D×W` array; and because at the sizes harmonic balance
//! has up to 65 unknowns it is faster than the libraries' LUs. Measured on random systems
//! (`cargo bench --bench dense_lu`, 2026-12-24, a 2-core x86-64 machine): the padded rows
//! 1.2–1.4× faster than nalgebra's LU at 17 and 33 unknowns (an earlier round); the
//! panels by columns as fast as the padded rows of constant size at 33 (2.37 against 2.22
//! µs) and 1.2× faster at 65 (10.0 against 11.8 µs), but 1.1× slower at 11 and 17 (where
//! the rows stay); faer's LU 1.2× slower than the columns at 65 and faster from about 95
//! on. Against the padded rows at a run-time size (what this path was before) the
//! automatic order's single speed at 1,500–6,000 rpm, whose last solve has 65 unknowns,
//! went from 22–24 to 15–16 µs (docs/performance.md, "Dense LU").

use crate::on_cpu::{Kernel, dispatch};

#[cfg(feature = "alloc")]
mod columns;
mod rows;

/// Below this estimated reciprocal condition number a solve is refused: the solution
/// would have lost more than 12 of its 16 significant digits. In harmonic balance that
/// happens only at (or within round-off of) an undamped resonance.
pub const MIN_RCOND: f64 = 1e-12;

/// The matrix is singular, nearly so (estimated reciprocal 1-norm condition number below
/// [`MIN_RCOND`]), or has non-finite entries (`rcond = 0`).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "singular or nearly singular harmonic matrix (estimated reciprocal condition number {rcond:.3e} < {MIN_RCOND:e})"
)]
pub struct SingularMatrix {
    /// The estimated reciprocal 1-norm condition number (0 for an exactly singular or
    /// non-finite matrix).
    pub rcond: f64,
}

fn abs(x: f64) -> f64 {
    if x < 0.0 { -x } else { x }
}

/// The partial pivot of step `k`: the row of the first largest `|a_ik|` among the
/// entries `column` of rows `k, k + 1, …` (in that order), `None` if all are zero. Both
/// eliminations choose by it, so they pivot alike.
#[inline(always)]
fn pivot(k: usize, column: impl Iterator<Item = f64>) -> Option<usize> {
    let (mut p, mut best) = (k, 0.0);
    // selects instead of a branch: which row wins is data, unpredictable
    for (i, v) in (k..).zip(column) {
        let v = abs(v);
        let better = v > best;
        p = if better { i } else { p };
        best = if better { v } else { best };
    }
    (best != 0.0).then_some(p)
}

/// Solves `a x = b` in place for a fixed size `D`: on return `b` holds `x` and `a` its LU
/// factors. The criterion is that of [`lu_solve_rows`].
pub fn lu_solve<const D: usize>(
    a: &mut [[f64; D]; D],
    b: &mut [f64; D],
) -> Result<f64, SingularMatrix> {
    let mut probe = [0.0; D];
    lu_solve_rows(a.as_flattened_mut(), b, &mut probe)
}

/// Solves `A x = b` in place, `A` the `n × n` matrix stored row by row in `a` (`n =
/// b.len()`), by Gaussian elimination with partial pivoting; on return `b` holds `x`, `a`
/// the LU factors and `probe` (length `n`, any contents) scratch. Returns the estimated
/// reciprocal 1-norm condition number
///
/// `rcond = 1 / (‖A‖₁ · max_{v ∈ {b, r}} ‖A⁻¹v‖₁ / ‖v‖₁)`
///
/// with `r` a fixed pseudo-random sign vector: `max …` is a lower bound of `‖A⁻¹‖₁` that
/// is large whenever `A` is nearly singular, since `r` has a component along the smallest
/// singular direction. Refuses ([`SingularMatrix`]) an exactly zero pivot, non-finite
/// entries or results, and `rcond < MIN_RCOND`. The estimate costs two extra triangular
/// solves, `O(n²)` beside the `O(n³)` elimination.
///
/// # Panics
/// If `a.len() != n²` or `probe.len() != n` (a programming error, not user data).
// always inlined so that in `lu_solve::<D>` the size is a constant the loops unroll on
#[inline(always)]
pub fn lu_solve_rows(
    a: &mut [f64],
    b: &mut [f64],
    probe: &mut [f64],
) -> Result<f64, SingularMatrix> {
    let n = b.len();
    assert!(a.len() == n * n && probe.len() == n, "lu_solve_rows: sizes");
    let singular = SingularMatrix { rcond: 0.0 };
    let mut norm1 = 0.0f64;
    for j in 0..n {
        let mut s = 0.0;
        for i in 0..n {
            s += abs(a[i * n + j]);
        }
        norm1 = norm1.max(s);
    }
    if !norm1.is_finite() || norm1 == 0.0 {
        return Err(singular);
    }
    fill_probe(probe);
    let norm_b: f64 = b.iter().map(|v| abs(*v)).sum();
    let norm_r = n as f64;
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if abs(a[i * n + k]) > abs(a[p * n + k]) {
                p = i;
            }
        }
        if a[p * n + k] == 0.0 {
            return Err(singular);
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
            probe.swap(k, p);
        }
        let (upper, lower) = a.split_at_mut((k + 1) * n);
        let row_k = &upper[k * n..];
        let pivot = row_k[k];
        for (i, row_i) in lower.chunks_exact_mut(n).enumerate() {
            let f = row_i[k] / pivot;
            if f != 0.0 {
                row_i[k] = f;
                for (x, y) in row_i[k + 1..].iter_mut().zip(&row_k[k + 1..]) {
                    *x -= f * y;
                }
                b[k + 1 + i] -= f * b[k];
                probe[k + 1 + i] -= f * probe[k];
            }
        }
    }
    for k in (0..n).rev() {
        let row = &a[k * n..(k + 1) * n];
        let (mut sb, mut sr) = (0.0, 0.0);
        for j in k + 1..n {
            sb += row[j] * b[j];
            sr += row[j] * probe[j];
        }
        b[k] = (b[k] - sb) / row[k];
        probe[k] = (probe[k] - sr) / row[k];
    }
    let norm_x: f64 = b.iter().map(|v| abs(*v)).sum();
    let norm_y: f64 = probe.iter().map(|v| abs(*v)).sum();
    checked_rcond(norm1, norm_b, norm_r, norm_x, norm_y)
}

/// Solves `a x = b` for a fixed size `D` by the same elimination and singularity
/// criterion as [`lu_solve_rows`], on a padded copy: `a` is left as it is, on return `b`
/// holds `x`. `W` is the padded row width, `D + 2` (the right-hand side and the probe
/// ride along as two extra columns) rounded up to a multiple of 4.
///
/// The fixed-order solvers call this one. Each step updates its rows in whole blocks
/// of 4 columns starting at the block that holds the column after the pivot, so the
/// inner loops have no remainder and vectorise to full SIMD registers. Columns before
/// that are never read again, and the update overwrites them with rounding residue.
/// The multiplier is `a_ik · (1/a_kk)`, one division per step instead of one per row.
/// With `std` on x86-64 the elimination runs in a copy compiled for AVX2 when the CPU
/// has it ([`pulp::Arch`]). No fused multiply–add is formed (Rust does not contract
/// floating-point expressions), so both copies give bit-identical results.
///
/// Measured against [`lu_solve`] at `D = 9…17` (random systems and nasa-like's `K_h`,
/// one run each on a 2-core x86-64 machine): 1.2–1.5× faster with SSE2 only, 1.6–1.9×
/// with AVX2.
///
/// # Panics
/// At compile time, if `W < D + 2` or `W` is not a multiple of 4.
#[inline]
pub fn lu_solve_padded<const D: usize, const W: usize>(
    a: &[[f64; D]; D],
    b: &mut [f64; D],
) -> Result<f64, SingularMatrix> {
    const {
        assert!(
            W >= D + 2 && W.is_multiple_of(4),
            "lu_solve_padded: W must be D + 2 rounded up to a multiple of 4"
        )
    };
    dispatch(Padded::<D, W, _> {
        entry: |i: usize, j: usize| a[i][j],
        b,
    })
}

/// [`lu_solve_padded`] for a size known only at run time, `n = b.len()`: `a` is the
/// `n × n` matrix stored column by column (nalgebra's layout), left as it is; on return
/// `b` holds `x`. The same criterion and SIMD dispatch, and the same solution to the bit;
/// at the odd sizes up to 17 the same padded rows on the stack, at every other size a
/// copy by columns on the heap eliminated in panels of four steps (module docs).
///
/// # Panics
/// If `a.len() != n²` (a programming error, not user data).
#[cfg(feature = "alloc")]
pub fn lu_solve_columns(a: &[f64], b: &mut [f64]) -> Result<f64, SingularMatrix> {
    let n = b.len();
    assert!(a.len() == n * n, "lu_solve_columns: sizes");
    // the orders of the fixed solvers (2N + 1 unknowns, N ≤ 8) through their unrolled
    // copies: at these sizes the loop overheads of a run-time size outweigh the work
    macro_rules! fixed_sizes {
        ($($d:literal),*) => {
            match n {
                $($d => {
                    let b: &mut [f64; $d] = b.try_into().expect("length checked by the match");
                    return dispatch(Padded::<$d, { padded_width($d) }, _> {
                        entry: |i: usize, j: usize| a[j * $d + i],
                        b,
                    });
                })*
                _ => {}
            }
        };
    }
    fixed_sizes!(3, 5, 7, 9, 11, 13, 15, 17);
    dispatch(OnHeap { a, b })
}

/// `‖A‖₁ = max_j Σ_i |a_ij|` of the `n × n` matrix stored column by column in `a`, each
/// column summed in four interleaved partial sums (vectorised, and four independent
/// chains of additions instead of one). NaN entries are lost by the maximum: callers
/// check them separately.
pub fn column_norm1(a: &[f64], n: usize) -> f64 {
    norm1(n, |i, j| a[j * n + i])
}

/// `‖A‖₁` of the `n × n` matrix with entries `entry(i, j)`, every column summed as
/// [`column_norm1`] does, so that every path of the criterion has the same `‖A‖₁` to
/// the bit.
#[inline(always)]
fn norm1(n: usize, entry: impl Fn(usize, usize) -> f64) -> f64 {
    let whole = n / 4 * 4;
    let mut norm = 0.0f64;
    for j in 0..n {
        let mut lanes = [0.0f64; 4];
        for i in (0..whole).step_by(4) {
            for (l, lane) in lanes.iter_mut().enumerate() {
                *lane += abs(entry(i + l, j));
            }
        }
        let tail: f64 = (whole..n).map(|i| abs(entry(i, j))).sum();
        norm = norm.max((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail);
    }
    norm
}

/// The row width `W` of [`lu_solve_padded`] for `D` unknowns: `D + 2` rounded up to a
/// multiple of 4.
pub const fn padded_width(d: usize) -> usize {
    (d + 2).div_ceil(4) * 4
}

/// A solve of fixed size `D` (padded width `W`) of the matrix with entries `entry(i, j)`,
/// on the stack.
struct Padded<'a, const D: usize, const W: usize, E> {
    entry: E,
    b: &'a mut [f64; D],
}

impl<const D: usize, const W: usize, E: Fn(usize, usize) -> f64> Kernel for Padded<'_, D, W, E> {
    type Output = Result<f64, SingularMatrix>;

    #[inline(always)]
    fn run(self) -> Self::Output {
        let mut m = [[0.0; W]; D];
        let mut probe = [0.0; D];
        let scratch = Scratch::Rows {
            m: m.as_flattened_mut(),
            width: W,
        };
        solve_in(scratch, self.entry, self.b, &mut probe)
    }
}

/// A solve of the column-major matrix `a` of a size known only at run time, on the heap.
#[cfg(feature = "alloc")]
struct OnHeap<'a> {
    a: &'a [f64],
    b: &'a mut [f64],
}

#[cfg(feature = "alloc")]
impl Kernel for OnHeap<'_> {
    type Output = Result<f64, SingularMatrix>;

    #[inline(always)]
    fn run(self) -> Self::Output {
        let (a, n) = (self.a, self.b.len());
        let mut m = alloc::vec![0.0; n * (n + 2)];
        let mut probe = alloc::vec![0.0; n];
        solve_in(
            Scratch::Columns(&mut m),
            |i, j| a[j * n + i],
            self.b,
            &mut probe,
        )
    }
}

/// The scratch of an elimination (zero on entry), which also says which elimination.
enum Scratch<'a> {
    /// `n` rows of `width` (a multiple of 4, at least `n + 2`): [`rows::eliminate`].
    Rows { m: &'a mut [f64], width: usize },
    /// `n + 2` columns of `n`: [`columns::eliminate`].
    #[cfg(feature = "alloc")]
    Columns(&'a mut [f64]),
}

/// The solve of `A x = b` (`n = b.len()`, `A` given by `entry(i, j)`) in `scratch` and
/// `probe` (length `n`): the criterion of [`lu_solve_rows`] around the elimination that
/// the scratch's layout says. On return `b` holds `x`.
// always inlined: with constant sizes (the fixed solvers) the loops unroll
#[inline(always)]
fn solve_in(
    scratch: Scratch<'_>,
    entry: impl Fn(usize, usize) -> f64,
    b: &mut [f64],
    probe: &mut [f64],
) -> Result<f64, SingularMatrix> {
    let n = b.len();
    let singular = SingularMatrix { rcond: 0.0 };
    let norm_a = norm1(n, &entry);
    if !norm_a.is_finite() || norm_a == 0.0 {
        return Err(singular);
    }
    fill_probe(probe);
    let norm_b: f64 = b.iter().map(|v| abs(*v)).sum();
    let regular = match scratch {
        Scratch::Rows { m, width } => {
            for (i, row) in m.chunks_exact_mut(width).enumerate() {
                for (j, v) in row[..n].iter_mut().enumerate() {
                    *v = entry(i, j);
                }
                row[n] = b[i];
                row[n + 1] = probe[i];
            }
            rows::eliminate(m, width, b, probe)
        }
        #[cfg(feature = "alloc")]
        Scratch::Columns(m) => {
            for (j, col) in m.chunks_exact_mut(n).take(n).enumerate() {
                for (i, v) in col.iter_mut().enumerate() {
                    *v = entry(i, j);
                }
            }
            m[n * n..n * (n + 1)].copy_from_slice(b);
            m[n * (n + 1)..n * (n + 2)].copy_from_slice(probe);
            columns::eliminate(m, b, probe)
        }
    };
    if !regular {
        return Err(singular);
    }
    let norm_x: f64 = b.iter().map(|v| abs(*v)).sum();
    let norm_y: f64 = probe.iter().map(|v| abs(*v)).sum();
    checked_rcond(norm_a, norm_b, n as f64, norm_x, norm_y)
}

/// The probe `r` of [`lu_solve_rows`]: a fixed pseudo-random sequence of signs (xorshift),
/// the same for every solver that applies the criterion.
#[inline(always)]
pub fn fill_probe(probe: &mut [f64]) {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    for p in probe.iter_mut() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        *p = if state & 1 == 0 { 1.0 } else { -1.0 };
    }
}

/// The criterion of [`lu_solve_rows`] from the 1-norms of `A`, `b`, `r`, `x = A⁻¹b` and
/// `y = A⁻¹r`.
#[inline(always)]
pub fn checked_rcond(
    norm1: f64,
    norm_b: f64,
    norm_r: f64,
    norm_x: f64,
    norm_y: f64,
) -> Result<f64, SingularMatrix> {
    let mut inv_norm = norm_y / norm_r;
    if norm_b > 0.0 {
        inv_norm = inv_norm.max(norm_x / norm_b);
    }
    let rcond = if inv_norm.is_finite() && inv_norm > 0.0 {
        1.0 / (norm1 * inv_norm)
    } else {
        0.0
    };
    if !norm_x.is_finite() || rcond.is_nan() || rcond < MIN_RCOND {
        return Err(SingularMatrix { rcond });
    }
    Ok(rcond)
}

/// Copy an `R×C` block into `m` at row `r0`, column `c0` (used by generated `assemble`).
#[inline]
pub fn place_block<const D: usize, const R: usize, const C: usize>(
    m: &mut [[f64; D]; D],
    r0: usize,
    c0: usize,
    block: &[[f64; C]; R],
) {
    for (i, row) in block.iter().enumerate() {
        m[r0 + i][c0..c0 + C].copy_from_slice(row);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(feature = "alloc")]
    use alloc::vec::Vec;

    #[test]
    fn solves_a_regular_system_and_estimates_its_condition() {
        // [[2, 1], [1, 3]] x = [3, 5] → x = [0.8, 1.4]; ‖A‖₁ = 4, ‖A⁻¹‖₁ = 4/5, so the
        // exact rcond is 5/16 and the estimate (a lower bound of ‖A⁻¹‖₁) is at or above it
        let mut a = [[2.0, 1.0], [1.0, 3.0]];
        let mut b = [3.0, 5.0];
        let rcond = lu_solve(&mut a, &mut b).unwrap();
        assert!((b[0] - 0.8).abs() < 1e-15 && (b[1] - 1.4).abs() < 1e-15);
        assert!((5.0 / 16.0 - 1e-15..=1.0).contains(&rcond), "{rcond}");
    }

    /// A random `D×D` system, with `dominance` added to the diagonal.
    fn random_system<const D: usize>(seed: u64, dominance: f64) -> ([[f64; D]; D], [f64; D]) {
        let mut rng = crate::test_random::TestRandom::new(seed);
        let mut a = [[0.0; D]; D];
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = rng.next_centered() + if i == j { dominance } else { 0.0 };
            }
        }
        let b = core::array::from_fn(|_| rng.next_centered());
        (a, b)
    }

    fn padded_against_rows<const D: usize, const W: usize>() {
        // dominance 0 makes pivoting happen at almost every step
        for (seed, dominance) in [(1, 0.0), (2, 0.0), (3, 2.0)] {
            let (a, b) = random_system::<D>(seed, dominance);
            let (mut lu, mut x) = (a, b);
            let rcond = lu_solve(&mut lu, &mut x).unwrap();
            let mut y = b;
            let rcond_padded = lu_solve_padded::<D, W>(&a, &mut y).unwrap();
            // the same elimination up to the rounding of `a_ik/a_kk` against
            // `a_ik·(1/a_kk)`: differences of a few ulps times the condition number
            let scale = x.iter().map(|v| v.abs()).fold(0.0, f64::max);
            for (u, v) in x.iter().zip(&y) {
                assert!(
                    (u - v).abs() <= 1e3 * f64::EPSILON * scale / rcond,
                    "D = {D}: {u} {v}"
                );
            }
            // (the estimate: the same norms of solutions that agree as above)
            assert!(
                (rcond / rcond_padded - 1.0).abs() <= 1e3 * f64::EPSILON / rcond,
                "{rcond} {rcond_padded}"
            );
            // the dispatched (SIMD) copy and the portable one agree bit for bit
            let mut z = b;
            let portable = Padded::<D, W, _> {
                entry: |i: usize, j: usize| a[i][j],
                b: &mut z,
            };
            assert_eq!(portable.run(), Ok(rcond_padded));
            assert_eq!(z, y);
            // and so does the run-time size, from the columns
            #[cfg(feature = "alloc")]
            {
                let columns: alloc::vec::Vec<f64> = (0..D * D).map(|q| a[q % D][q / D]).collect();
                let mut z = b;
                assert_eq!(lu_solve_columns(&columns, &mut z), Ok(rcond_padded));
                assert_eq!(z, y);
            }
        }
    }

    #[test]
    fn padded_solve_matches_the_row_solve_at_every_block_alignment() {
        padded_against_rows::<1, 4>();
        padded_against_rows::<2, 4>();
        padded_against_rows::<3, 8>();
        padded_against_rows::<6, 8>();
        padded_against_rows::<9, 12>();
        padded_against_rows::<17, 20>();
        padded_against_rows::<18, 20>();
        padded_against_rows::<33, 36>();
        assert_eq!(padded_width(17), 20);
        assert_eq!(padded_width(18), 20);
        assert_eq!(padded_width(19), 24);
    }

    /// Step-by-step elimination row by row, written plainly: `m` holds `n` rows
    /// `[A | b | r]` of width `n + 2`, each step updates every row below it with the
    /// multiplier `a_ik · (1/a_kk)`.
    #[cfg(feature = "alloc")]
    fn eliminate_by_steps(m: &mut [f64], x: &mut [f64], y: &mut [f64]) -> bool {
        let n = x.len();
        let w = n + 2;
        for k in 0..n {
            let (mut p, mut best) = (k, abs(m[k * w + k]));
            for i in k + 1..n {
                if abs(m[i * w + k]) > best {
                    (p, best) = (i, abs(m[i * w + k]));
                }
            }
            if best == 0.0 {
                return false;
            }
            for j in 0..w {
                m.swap(k * w + j, p * w + j);
            }
            let inv = 1.0 / m[k * w + k];
            for i in k + 1..n {
                let f = m[i * w + k] * inv;
                if f != 0.0 {
                    for j in k + 1..w {
                        m[i * w + j] -= f * m[k * w + j];
                    }
                }
            }
        }
        for k in (0..n).rev() {
            (x[k], y[k]) = (m[k * w + n] / m[k * w + k], m[k * w + n + 1] / m[k * w + k]);
            for i in 0..k {
                let u = m[i * w + k];
                m[i * w + n] -= u * x[k];
                m[i * w + n + 1] -= u * y[k];
            }
        }
        true
    }

    /// The padded rows (blocks of four columns, rounding residue in dead columns) and the
    /// panels by columns change where the work is done, not what is computed: both give
    /// the solutions of plain step-by-step elimination to the bit, at every size modulo
    /// the block and panel width, with pivoting at almost every step (no diagonal
    /// dominance) or at none.
    #[cfg(feature = "alloc")]
    #[test]
    fn both_eliminations_give_the_step_by_step_solution_to_the_bit() {
        let bits = |v: &[f64]| v.iter().map(|u| u.to_bits()).collect::<Vec<_>>();
        for n in [1, 2, 3, 4, 5, 7, 8, 9, 16, 17, 33, 64, 65, 66, 67] {
            for (seed, dominance) in [(11, 0.0), (12, 0.0), (13, 50.0)] {
                let w = n + 2;
                let mut rng = crate::test_random::TestRandom::new(seed + n as u64);
                let plain: Vec<f64> = (0..n * w)
                    .map(|q| rng.next_centered() + if q / w == q % w { dominance } else { 0.0 })
                    .collect();
                let (mut xr, mut yr) = (alloc::vec![0.0; n], alloc::vec![0.0; n]);
                assert!(eliminate_by_steps(&mut plain.clone(), &mut xr, &mut yr));
                let mut by_columns: Vec<f64> =
                    (0..n * w).map(|q| plain[(q % n) * w + q / n]).collect();
                let (mut x, mut y) = (alloc::vec![0.0; n], alloc::vec![0.0; n]);
                assert!(columns::eliminate(&mut by_columns, &mut x, &mut y));
                assert_eq!(bits(&x), bits(&xr), "columns, n = {n}, seed {seed}");
                assert_eq!(bits(&y), bits(&yr), "columns, n = {n}, seed {seed}");
                let width = padded_width(n);
                let mut by_rows = alloc::vec![0.0; n * width];
                for (row, from) in by_rows.chunks_exact_mut(width).zip(plain.chunks_exact(w)) {
                    row[..w].copy_from_slice(from);
                }
                assert!(rows::eliminate(&mut by_rows, width, &mut x, &mut y));
                assert_eq!(bits(&x), bits(&xr), "rows, n = {n}, seed {seed}");
                assert_eq!(bits(&y), bits(&yr), "rows, n = {n}, seed {seed}");
            }
        }
    }

    #[test]
    fn padded_solve_refuses_what_the_row_solve_refuses() {
        let a = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0 + 1e-15], [0.0, 1.0, 1.0]];
        assert!(lu_solve_padded::<3, 8>(&a, &mut [1.0, 2.0, 3.0]).is_err());
        assert_eq!(
            lu_solve_padded::<2, 4>(&[[0.0; 2]; 2], &mut [1.0, 1.0]),
            Err(SingularMatrix { rcond: 0.0 })
        );
        // a zero pivot after elimination (rank 1, no round-off)
        assert_eq!(
            lu_solve_padded::<2, 4>(&[[1.0, 2.0], [2.0, 4.0]], &mut [1.0, 1.0]),
            Err(SingularMatrix { rcond: 0.0 })
        );
        let a = [[1.0, f64::NAN], [0.0, 1.0]];
        assert!(lu_solve_padded::<2, 4>(&a, &mut [1.0, 1.0]).is_err());
    }

    #[test]
    fn refuses_singular_nearly_singular_and_non_finite() {
        let mut a = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0 + 1e-15], [0.0, 1.0, 1.0]];
        let mut b = [1.0, 2.0, 3.0];
        assert!(lu_solve(&mut a, &mut b).is_err());
        let mut a = [[0.0; 2]; 2];
        let mut b = [1.0, 1.0];
        assert_eq!(lu_solve(&mut a, &mut b), Err(SingularMatrix { rcond: 0.0 }));
        let mut a = [[1.0, f64::NAN], [0.0, 1.0]];
        let mut b = [1.0, 1.0];
        assert!(lu_solve(&mut a, &mut b).is_err());
    }
}
