//! The products of the loads: harmonics `0..=h` of `f(τ) δ(ϑ) + g(τ) δ̇(ϑ)` for periodic
//! coefficient functions `f`, `g` known by their Fourier series and a solved `δ`.
//!
//! Each harmonic is a finite sum, `z_q = Σ_{|n|≤N} (f_{q−n} δ_n + g_{q−n} δ̇_n)`, exact when
//! `f` and `g` are known to harmonic `h + N`. Two ways to the same sums: directly, `O(h N)`
//! per product, and (with `std`) by FFT on `L ≥ 2h + 2N + 1` points, `O(L log L)`, which
//! is exact too (to round-off) because `L` keeps the product's harmonics from aliasing
//! onto `0..=h`. The FFT route is taken where its operation count is the smaller and
//! `ν = 1`.

use alloc::vec::Vec;
#[cfg(feature = "std")]
use core::cell::RefCell;
use num_complex::Complex64;

use crate::series::Series;

/// Complex ϑ-harmonic `p` of a series given in mesh harmonics, for subharmonic `ν`.
pub(super) fn sub(s: &Series, p: i64, nu: usize) -> Complex64 {
    let nu = nu as i64;
    if p % nu == 0 {
        s.complex(p / nu)
    } else {
        Complex64::new(0.0, 0.0)
    }
}

/// The complex ϑ-harmonics `n = −N..N` of `δ` and of `δ̇ = dδ/dt` (`δ̇_n = i n ω δ_n`,
/// `ω` the fundamental in rad/s), real and imaginary parts apart: taken once per
/// solution and shared by every pair's loads and friction.
pub(super) struct Spectrum {
    nd: usize,
    dr: Vec<f64>,
    di: Vec<f64>,
    ddr: Vec<f64>,
    ddi: Vec<f64>,
    /// The fundamental `ω`, rad/s: the FFT route packs `δ + i δ̇/ω` and `f + i ω g`, two
    /// signals of comparable size each, so neither's round-off is set by the other.
    #[cfg(feature = "std")]
    w: f64,
    /// `δ(t_j) + i δ̇(t_j)/ω` on `L` uniform points, per `L` the FFT route has used.
    #[cfg(feature = "std")]
    samples: RefCell<Vec<(usize, alloc::rc::Rc<[Complex64]>)>>,
}

impl Spectrum {
    pub(super) fn of(d: &Series, w: f64) -> Self {
        let nd = d.harmonics();
        let len = 2 * nd + 1;
        let mut sp = Spectrum {
            nd,
            dr: Vec::with_capacity(len),
            di: Vec::with_capacity(len),
            ddr: Vec::with_capacity(len),
            ddi: Vec::with_capacity(len),
            #[cfg(feature = "std")]
            w,
            #[cfg(feature = "std")]
            samples: RefCell::new(Vec::new()),
        };
        for n in -(nd as i64)..=nd as i64 {
            let z = d.complex(n);
            let dz = Complex64::new(0.0, n as f64 * w) * z;
            sp.dr.push(z.re);
            sp.di.push(z.im);
            sp.ddr.push(dz.re);
            sp.ddi.push(dz.im);
        }
        sp
    }

    /// `δ(t_j) + i δ̇(t_j)/ω`, `t_j = j/L`: one inverse FFT of `δ_n + i δ̇_n/ω` (both real
    /// signals, so the packed spectrum's transform has them as its real and imaginary
    /// parts), taken once per `L`.
    #[cfg(feature = "std")]
    fn samples(&self, l: usize) -> alloc::rc::Rc<[Complex64]> {
        if let Some((_, x)) = self.samples.borrow().iter().find(|(m, _)| *m == l) {
            return x.clone();
        }
        let nd = self.nd as i64;
        let r = 1.0 / self.w;
        let mut z = alloc::vec![Complex64::new(0.0, 0.0); l];
        for n in -nd..=nd {
            let j = (n + nd) as usize;
            let idx = n.rem_euclid(l as i64) as usize;
            z[idx] = Complex64::new(self.dr[j] - r * self.ddi[j], self.di[j] + r * self.ddr[j]);
        }
        crate::fft_plans::inverse(l).process(&mut z);
        let x: alloc::rc::Rc<[Complex64]> = z.into();
        self.samples.borrow_mut().push((l, x.clone()));
        x
    }
}

/// `Σ_j (f_j x_j)` over complex vectors given as real and imaginary parts, in four
/// independent partial sums: the product sums of the loads are the largest part of a
/// sweep's responses, and one running sum is a chain of dependent additions.
fn dot(fr: &[f64], fi: &[f64], xr: &[f64], xi: &[f64]) -> Complex64 {
    let (mut re, mut im) = ([0.0f64; 4], [0.0f64; 4]);
    let chunks = fr
        .chunks_exact(4)
        .zip(fi.chunks_exact(4))
        .zip(xr.chunks_exact(4).zip(xi.chunks_exact(4)));
    for ((a, b), (c, d)) in chunks {
        for l in 0..4 {
            re[l] += a[l] * c[l] - b[l] * d[l];
            im[l] += a[l] * d[l] + b[l] * c[l];
        }
    }
    let tail = fr.len() / 4 * 4;
    let mut z = Complex64::new(
        (re[0] + re[1]) + (re[2] + re[3]),
        (im[0] + im[1]) + (im[2] + im[3]),
    );
    for k in tail..fr.len() {
        z += Complex64::new(fr[k], fi[k]) * Complex64::new(xr[k], xi[k]);
    }
    z
}

/// Harmonics `0..=h` of `f(τ) δ(ϑ) + g(τ) δ̇(ϑ)`, `f`, `g` in mesh harmonics, `δ` in
/// ϑ-harmonics: `z_q = Σ_n (f_{q−n} δ_n + g_{q−n} δ̇_n)`, exact when `f`, `g` are known to
/// harmonic `(h + N)/ν`.
pub(super) fn modulate(
    f: &Series,
    g: &Series,
    sp: &Spectrum,
    nu: usize,
    h: usize,
) -> Vec<Complex64> {
    #[cfg(feature = "std")]
    {
        let l = fft_length(2 * h + 2 * sp.nd + 1);
        // operation counts: 2 (h+1)(2N+1) complex products directly, two transforms of
        // L points (about 5 L log₂ L each) by FFT. Measured on nasa-like sweeps, taking
        // the FFT from half or from twice or four times this ratio on changes little.
        let direct = 2.0 * (h + 1) as f64 * (2 * sp.nd + 1) as f64 * 8.0;
        let fft = 2.0 * 5.0 * l as f64 * libm::log2(l as f64);
        // with ν > 1 the harmonics of the coefficients are every ν-th only, and the
        // output's exact zeros (odd harmonics of a response with no subharmonic part)
        // must stay zeros rather than round-off: the direct sums keep them
        if nu == 1 && direct > fft {
            return modulate_fft(f, g, sp, nu, h, l);
        }
    }
    modulate_direct(f, g, sp, nu, h)
}

/// The smallest `2^a 3^b ≥ n` (lengths whose FFTs are fastest).
#[cfg(feature = "std")]
fn fft_length(n: usize) -> usize {
    let mut best = n.next_power_of_two();
    let mut p3 = 1;
    while p3 < best {
        let mut m = p3;
        while m < n {
            m *= 2;
        }
        best = best.min(m);
        p3 *= 3;
    }
    best
}

/// [`modulate`] by FFT on `l ≥ 2h + 2N + 1` points: `f + i ω g` from one inverse FFT of
/// their harmonics `|p| ≤ h + N` (the ones the sums use), the pointwise product
/// `f δ + (ω g)(δ̇/ω)` with the samples of `δ + i δ̇/ω`, one forward FFT.
#[cfg(feature = "std")]
fn modulate_fft(
    f: &Series,
    g: &Series,
    sp: &Spectrum,
    nu: usize,
    h: usize,
    l: usize,
) -> Vec<Complex64> {
    let x = sp.samples(l);
    let top = (h + sp.nd) as i64;
    let mut z = alloc::vec![Complex64::new(0.0, 0.0); l];
    for p in -top..=top {
        let (a, b) = (sub(f, p, nu), sub(g, p, nu) * sp.w);
        z[p.rem_euclid(l as i64) as usize] = Complex64::new(a.re - b.im, a.im + b.re);
    }
    crate::fft_plans::inverse(l).process(&mut z);
    for (zj, xj) in z.iter_mut().zip(x.iter()) {
        *zj = Complex64::new(zj.re * xj.re + zj.im * xj.im, 0.0);
    }
    crate::fft_plans::forward(l).process(&mut z);
    let scale = 1.0 / l as f64;
    z.truncate(h + 1);
    for zq in &mut z {
        *zq *= scale;
    }
    z
}

/// [`modulate`] by the direct sums.
fn modulate_direct(f: &Series, g: &Series, sp: &Spectrum, nu: usize, h: usize) -> Vec<Complex64> {
    let nd = sp.nd;
    // f_{q−n} for n = −N..N is entry h − q + n + N of the coefficients listed from
    // p = h + N down to p = −N, so each harmonic's sum runs over one contiguous window
    let listed = |s: &Series| -> (Vec<f64>, Vec<f64>) {
        (-(nd as i64)..=(h + nd) as i64)
            .rev()
            .map(|p| {
                let z = sub(s, p, nu);
                (z.re, z.im)
            })
            .unzip()
    };
    let (fr, fi) = listed(f);
    let (gr, gi) = listed(g);
    let len = 2 * nd + 1;
    (0..=h)
        .map(|q| {
            let w = h - q..h - q + len;
            dot(&fr[w.clone()], &fi[w.clone()], &sp.dr, &sp.di)
                + dot(&gr[w.clone()], &gi[w], &sp.ddr, &sp.ddi)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(h: usize, seed: f64) -> Series {
        let v: Vec<f64> = (0..2 * h + 1)
            .map(|i| libm::sin(seed * (i + 1) as f64 + 0.3 * (i * i) as f64) / (1 + i / 2) as f64)
            .collect();
        Series::from_slice(&v)
    }

    /// The FFT route gives the direct sums to round-off: the products' terms are of
    /// order one and there are `2N + 1` of them per harmonic, `log₂ L ≈ 10` rounding
    /// steps deep in the transforms.
    #[test]
    fn fft_route_equals_the_direct_sums() {
        for (n, h, nu) in [(8, 24, 1), (64, 192, 1), (40, 17, 2), (33, 99, 3)] {
            let d = series(n, 0.7);
            let f = series(h + n, 1.3);
            let g = series(h + n, 2.1);
            let sp = Spectrum::of(&d, 3.7);
            let l = fft_length(2 * h + 2 * n + 1);
            assert!(l > 2 * h + 2 * n);
            let a = modulate_fft(&f, &g, &sp, nu, h, l);
            let b = modulate_direct(&f, &g, &sp, nu, h);
            let scale: f64 = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for (q, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!(
                    (x - y).norm() <= 1e-13 * scale,
                    "N {n} h {h} ν {nu} q {q}: {x} vs {y}"
                );
            }
        }
    }

    #[test]
    fn fft_lengths_are_smooth_and_minimal() {
        assert_eq!(fft_length(1), 1);
        assert_eq!(fft_length(113), 128);
        assert_eq!(fft_length(177), 192);
        assert_eq!(fft_length(513), 576);
        assert_eq!(fft_length(1025), 1152);
    }
}
