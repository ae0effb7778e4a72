//! Two independent computations side by side: on the rayon pool with `std`, one after
//! the other without it (the `no_std` build has no threads). Each gives the same result
//! either way, so callers stay deterministic.

/// `(a(), b())`, run in parallel with `std` ([`rayon::join`]).
pub(crate) fn both<A: Send, B: Send>(
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    #[cfg(feature = "std")]
    {
        rayon::join(a, b)
    }
    #[cfg(not(feature = "std"))]
    {
        (a(), b())
    }
}
