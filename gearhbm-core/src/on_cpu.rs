//! Runs a numeric kernel in the copy of it compiled for the CPU's vector instructions.
//!
//! With `std` on x86-64 a [`Kernel`] runs inside a function compiled for AVX2 when the
//! CPU has it ([`pulp::Arch`], detected once per process), else in the portable copy;
//! without `std` it always runs portably. Rust does not contract `a * b + c` into a fused
//! multiply–add, so both copies round alike and give bit-identical results.

/// A piece of work that [`dispatch`] runs in the best copy for this CPU.
pub(crate) trait Kernel {
    type Output;
    /// Must be `#[inline(always)]`: under [`pulp::Arch::dispatch`] the work has to land
    /// inside the function compiled for the CPU's features. (A closure would not do: it
    /// is compiled on its own, without them, once it is too large to inline.)
    fn run(self) -> Self::Output;
}

/// Runs `kernel` in the copy compiled for AVX2 when the CPU has it (std on x86-64), else
/// in the portable copy.
#[inline]
pub(crate) fn dispatch<K: Kernel>(kernel: K) -> K::Output {
    #[cfg(feature = "std")]
    {
        static ARCH: std::sync::OnceLock<pulp::Arch> = std::sync::OnceLock::new();
        ARCH.get_or_init(pulp::Arch::new).dispatch(OnCpu(kernel))
    }
    #[cfg(not(feature = "std"))]
    {
        kernel.run()
    }
}

/// A [`Kernel`] as pulp's operation.
#[cfg(feature = "std")]
struct OnCpu<K>(K);

#[cfg(feature = "std")]
impl<K: Kernel> pulp::WithSimd for OnCpu<K> {
    type Output = K::Output;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        self.0.run()
    }
}
