//! Intervals of a period of `ν` mesh cycles, cut into the parts on each mesh cycle: the
//! restricted Fourier integrals integrate a function of the mesh cycle's own `τ`.

/// The parts of `intervals` (`[a, b] ⊂ [0, 1]`, in periods of `ν` mesh cycles) on each
/// mesh cycle, in order: `(r, t0, t1)` with `0 ≤ t0 < t1 ≤ 1` the part on cycle `r` in
/// that cycle's `τ`. Empty or reversed intervals give nothing; the ends are clamped to
/// `[0, 1]` (a NaN end clamps to that bound, as `f64::max`/`min` do).
pub(super) fn cycle_pieces(
    intervals: &[(f64, f64)],
    nu: usize,
) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
    let n = nu as f64;
    intervals.iter().flat_map(move |&(a, b)| {
        let (ta, tb) = (a.max(0.0) * n, b.min(1.0) * n);
        let first = if tb > ta {
            libm::floor(ta) as usize
        } else {
            nu
        };
        (first..nu)
            .take_while(move |&r| (r as f64) < tb)
            .filter_map(move |r| {
                let rf = r as f64;
                let (t0, t1) = ((ta - rf).max(0.0), (tb - rf).min(1.0));
                (t1 > t0).then_some((r, t0, t1))
            })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_per_cycle() {
        let v: alloc::vec::Vec<_> =
            cycle_pieces(&[(0.25, 0.75), (0.9, 0.8), (0.6, 0.6)], 2).collect();
        // [0.25, 0.75] of two cycles is [0.5, 1] on cycle 0 and [0, 0.5] on cycle 1
        assert_eq!(v, [(0, 0.5, 1.0), (1, 0.0, 0.5)]);
        let w: alloc::vec::Vec<_> = cycle_pieces(&[(-0.5, 1.5), (f64::NAN, 0.5)], 1).collect();
        assert_eq!(w, [(0, 0.0, 1.0), (0, 0.0, 0.5)]);
    }
}
