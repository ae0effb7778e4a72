//! The products of the loads: harmonics `0..=h` of `f(τ) δ(ϑ) + g(τ) δ̇(ϑ)` for periodic
//! coefficient functions `f`, `g` known by their Fourier series and a solved `δ`.
//!
//! Each harmonic is a finite sum, `z_q = Σ_{|n|≤N} (f_{q−n} δ_n + g_{q−n} δ̇_n)`, exact when
//! `f` and `g` are known to harmonic `h + N`. Two ways to the same sums: directly, `O(h N)`
//! per product, and (with `std`) by FFT on `L ≥ 2h + 2N + 1` points, `O(L log L)`, which
//! is exact too (to round-off) because `L` keeps the product's harmonics from aliasing
//! onto `0..=h`. The FFT route is taken where its operation count is the smaller and
//! `ν = 1`.

#[cfg(feature = "std")]
use alloc::sync::Arc;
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
    samples: RefCell<Vec<(usize, alloc::rc::Rc<Vec<Complex64>>)>>,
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
    fn samples(&self, l: usize) -> alloc::rc::Rc<Vec<Complex64>> {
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
        crate::fft_plans::inverse_in_place(&mut z);
        let x = alloc::rc::Rc::new(z);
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
    let mut out = modulate_all(&[Product { f, g, key: None }], sp, nu, h, None);
    out.pop().unwrap_or_default()
}

/// One product of [`modulate_all`]: the coefficients `f`, `g` and, where they belong to
/// a [`SampleCache`], their place in it (an index fixed per coefficient pair).
pub(super) struct Product<'a> {
    pub f: &'a Series,
    pub g: &'a Series,
    /// Without `std` there is no FFT route, so no samples to look up.
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    pub key: Option<usize>,
}

/// [`modulate`] of several coefficient pairs with the same `δ` and `h` (the pairs of one
/// force: products of one size). On the FFT route the samples of each `(f, g)` come
/// from `cache` where the product has a key (they do not depend on the speed), and the
/// products go through the forward transforms two at a time, as the real and the
/// imaginary part of one signal.
pub(super) fn modulate_all(
    products: &[Product<'_>],
    sp: &Spectrum,
    nu: usize,
    h: usize,
    #[allow(unused_variables)] cache: Option<&SampleCache>,
) -> Vec<Vec<Complex64>> {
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
            return modulate_fft(products, sp, h, l, cache);
        }
    }
    products
        .iter()
        .map(|p| modulate_direct(p.f, p.g, sp, nu, h))
        .collect()
}

/// The samples `f(t_j)` and `g(t_j)` on `L` uniform points of `f` and `g` truncated to
/// harmonic `top` (the ones the products' sums use, so that the products do not alias
/// onto `0..=h`), from one inverse FFT of `f_p + i s g_p`: `s` balances the two real
/// signals (`s = max |f_p| / max |g_p|`), so neither's round-off is set by the other's
/// size.
#[cfg(feature = "std")]
struct CoefficientSamples {
    /// `f(t_j) + i s g(t_j)`.
    fg: Vec<Complex64>,
    /// `1/s`.
    unscale: f64,
}

#[cfg(feature = "std")]
impl CoefficientSamples {
    fn new(f: &Series, g: &Series, top: usize, l: usize) -> Self {
        let top = top as i64;
        let largest = |s: &Series| {
            (-top..=top)
                .map(|p| s.complex(p).norm())
                .fold(0.0, f64::max)
        };
        let (fmax, gmax) = (largest(f), largest(g));
        let s = if fmax > 0.0 && gmax > 0.0 {
            fmax / gmax
        } else {
            1.0
        };
        let mut z = alloc::vec![Complex64::new(0.0, 0.0); l];
        for p in -top..=top {
            let (a, b) = (f.complex(p), g.complex(p) * s);
            z[p.rem_euclid(l as i64) as usize] = Complex64::new(a.re - b.im, a.im + b.re);
        }
        crate::fft_plans::inverse_in_place(&mut z);
        CoefficientSamples {
            fg: z,
            unscale: 1.0 / s,
        }
    }
}

/// A product's key, the highest harmonic `top` of its coefficients and the length `L`.
#[cfg(feature = "std")]
type SampleKey = (usize, usize, usize);

/// The coefficient samples of a [`super::LoadSeries`] by (product key, `top`, `L`):
/// the same for every speed, so a sweep computes each once. A copy starts empty, and the
/// cache is no part of the value it belongs to (equal whatever it holds).
#[cfg(feature = "std")]
pub(super) struct SampleCache {
    entries: std::sync::RwLock<Vec<(SampleKey, Arc<CoefficientSamples>)>>,
}

/// Without `std` there is no FFT route and nothing to keep.
#[cfg(not(feature = "std"))]
pub(super) struct SampleCache;

impl SampleCache {
    /// A cache that holds nothing yet.
    pub(super) const fn empty() -> Self {
        #[cfg(feature = "std")]
        {
            SampleCache {
                entries: std::sync::RwLock::new(Vec::new()),
            }
        }
        #[cfg(not(feature = "std"))]
        {
            SampleCache
        }
    }
}

#[cfg(feature = "std")]
impl SampleCache {
    fn get(
        &self,
        key: (usize, usize, usize),
        make: impl FnOnce() -> CoefficientSamples,
    ) -> Arc<CoefficientSamples> {
        let found = self.entries.read().ok().and_then(|e| {
            e.iter()
                .find(|(k, _)| *k == key)
                .map(|(_, v)| Arc::clone(v))
        });
        if let Some(v) = found {
            return v;
        }
        let v = Arc::new(make());
        if let Ok(mut e) = self.entries.write()
            && !e.iter().any(|(k, _)| *k == key)
        {
            e.push((key, Arc::clone(&v)));
        }
        v
    }
}

impl Clone for SampleCache {
    fn clone(&self) -> Self {
        SampleCache::empty()
    }
}

impl PartialEq for SampleCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl core::fmt::Debug for SampleCache {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("SampleCache")
    }
}

/// [`modulate_all`] by FFT on `l ≥ 2h + 2N + 1` points: with the samples `x_j` of
/// `δ + i δ̇/ω` and those of each product's coefficients, the real products
/// `f δ + g δ̇ = f Re x + ω g Im x` pointwise, two of them packed as `r_a + i r_b` into one
/// forward FFT, whose conjugate-symmetric parts are their transforms:
/// `A_q = (Z_q + Z̄_{L−q})/2`, `B_q = (Z_q − Z̄_{L−q})/(2i)`.
#[cfg(feature = "std")]
fn modulate_fft(
    products: &[Product<'_>],
    sp: &Spectrum,
    h: usize,
    l: usize,
    cache: Option<&SampleCache>,
) -> Vec<Vec<Complex64>> {
    let x = sp.samples(l);
    let top = h + sp.nd;
    let samples = |p: &Product<'_>| match (cache, p.key) {
        (Some(c), Some(k)) => c.get((k, top, l), || CoefficientSamples::new(p.f, p.g, top, l)),
        _ => Arc::new(CoefficientSamples::new(p.f, p.g, top, l)),
    };
    // `f δ + g δ̇` at one point from `f + i s g` and `δ + i δ̇/ω` (`w = ω/s`)
    let real_product = |fg: &Complex64, x: &Complex64, w: f64| fg.re * x.re + w * fg.im * x.im;
    let scale = 1.0 / l as f64;
    let forward = crate::fft_plans::forward(l);
    let mut out = Vec::with_capacity(products.len());
    let mut z = alloc::vec![Complex64::new(0.0, 0.0); l];
    for two in products.chunks(2) {
        let a = samples(&two[0]);
        let b = two.get(1).map(samples);
        // zipped slices rather than indices: no bounds checks, one branch per product
        let wa = sp.w * a.unscale;
        match &b {
            Some(b) => {
                let wb = sp.w * b.unscale;
                for (((zj, xj), fa), fb) in z.iter_mut().zip(x.iter()).zip(&a.fg).zip(&b.fg) {
                    *zj = Complex64::new(real_product(fa, xj, wa), real_product(fb, xj, wb));
                }
            }
            None => {
                for ((zj, xj), fa) in z.iter_mut().zip(x.iter()).zip(&a.fg) {
                    *zj = Complex64::new(real_product(fa, xj, wa), 0.0);
                }
            }
        }
        crate::fft_plans::run(&*forward, &mut z);
        let mirror = |q: usize| z[(l - q) % l].conj();
        out.push(
            (0..=h)
                .map(|q| (z[q] + mirror(q)) * (0.5 * scale))
                .collect(),
        );
        if b.is_some() {
            let half_i = Complex64::new(0.0, -0.5 * scale); // 1/(2i) = −i/2
            out.push((0..=h).map(|q| (z[q] - mirror(q)) * half_i).collect());
        }
    }
    out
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

// both tests compare the FFT route (std) with the direct sums
#[cfg(all(test, feature = "std"))]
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
    /// steps deep in the transforms. Three products (two packed into one transform, one
    /// alone) whose `g` is 10⁻⁵ of `f` (a damping beside a stiffness: the samples are
    /// balanced), with and without the cache (the cached samples give the same bits).
    #[test]
    fn fft_route_equals_the_direct_sums() {
        for (n, h) in [(8, 24), (64, 192), (40, 17), (33, 99)] {
            let d = series(n, 0.7);
            let fs: Vec<Series> = (0..3).map(|i| series(h + n, 1.3 + i as f64)).collect();
            let gs: Vec<Series> = (0..3)
                .map(|i| series(h + n, 2.1 + i as f64).scaled(1e-5))
                .collect();
            let sp = Spectrum::of(&d, 3.7e4);
            let l = fft_length(2 * h + 2 * n + 1);
            assert!(l > 2 * h + 2 * n);
            let products: Vec<Product<'_>> = (0..3)
                .map(|i| Product {
                    f: &fs[i],
                    g: &gs[i],
                    key: Some(i),
                })
                .collect();
            let cache = SampleCache::empty();
            let a = modulate_fft(&products, &sp, h, l, None);
            let cached = modulate_fft(&products, &sp, h, l, Some(&cache));
            let again = modulate_fft(&products, &sp, h, l, Some(&cache));
            assert_eq!(a, cached);
            assert_eq!(a, again);
            for (i, p) in products.iter().enumerate() {
                let b = modulate_direct(p.f, p.g, &sp, 1, h);
                let scale: f64 = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for (q, (x, y)) in a[i].iter().zip(&b).enumerate() {
                    assert!(
                        (x - y).norm() <= 1e-13 * scale,
                        "N {n} h {h} product {i} q {q}: {x} vs {y}"
                    );
                }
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
