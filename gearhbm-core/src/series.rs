//! Truncated real Fourier series over one period of the dimensionless time `τ`.

use alloc::vec::Vec;
use num_complex::Complex64;

/// A truncated Fourier series `x(τ) = A_0 + Σ_{n=1..H} (A_n cos ω_n τ + B_n sin ω_n τ)`,
/// `ω_n = 2πn` (docs/model.md §4, Eq. 5).
///
/// `cos[n-1] = A_n`, `sin[n-1] = B_n`. The complex coefficients of
/// `x = Σ x_n e^{iω_n τ}` are `x_0 = A_0`, `x_n = (A_n − iB_n)/2`, `x_{−n} = conj(x_n)`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Series {
    /// `A_0`, the mean.
    pub mean: f64,
    /// `A_1 … A_H`.
    pub cos: Vec<f64>,
    /// `B_1 … B_H`.
    pub sin: Vec<f64>,
}

impl Series {
    /// The zero series with `h` harmonics.
    pub fn zeros(h: usize) -> Self {
        Series {
            mean: 0.0,
            cos: alloc::vec![0.0; h],
            sin: alloc::vec![0.0; h],
        }
    }

    /// A constant.
    pub fn constant(value: f64, h: usize) -> Self {
        let mut s = Self::zeros(h);
        s.mean = value;
        s
    }

    /// Whether every coefficient (`A_0`, the `A_n` and `B_n`) is finite.
    pub fn is_finite(&self) -> bool {
        self.mean.is_finite() && self.cos.iter().chain(&self.sin).all(|v| v.is_finite())
    }

    /// Number of harmonics `H`.
    pub fn harmonics(&self) -> usize {
        self.cos.len()
    }

    /// `(A_n, B_n)`; `(A_0, 0)` for `n = 0`; zero beyond `H`.
    pub fn coef(&self, n: usize) -> (f64, f64) {
        if n == 0 {
            (self.mean, 0.0)
        } else if n <= self.cos.len() {
            (self.cos[n - 1], self.sin[n - 1])
        } else {
            (0.0, 0.0)
        }
    }

    /// Complex coefficient `x_n` for any integer `n` (zero beyond `H`).
    pub fn complex(&self, n: i64) -> Complex64 {
        let (a, b) = self.coef(n.unsigned_abs() as usize);
        match n.cmp(&0) {
            core::cmp::Ordering::Equal => Complex64::new(a, 0.0),
            core::cmp::Ordering::Greater => Complex64::new(0.5 * a, -0.5 * b),
            core::cmp::Ordering::Less => Complex64::new(0.5 * a, 0.5 * b),
        }
    }

    /// Builds a series from complex coefficients `x_0 … x_H` of a real function.
    pub fn from_complex(z: &[Complex64]) -> Self {
        let h = z.len().saturating_sub(1);
        let mut s = Self::zeros(h);
        if let Some(z0) = z.first() {
            s.mean = z0.re;
        }
        for (n, zn) in z.iter().enumerate().skip(1) {
            s.cos[n - 1] = 2.0 * zn.re;
            s.sin[n - 1] = -2.0 * zn.im;
        }
        s
    }

    /// The first `h` harmonics (zero-padded when `h > H`).
    pub fn truncated(&self, h: usize) -> Self {
        let mut s = Self::zeros(h);
        s.mean = self.mean;
        for n in 1..=h.min(self.harmonics()) {
            s.cos[n - 1] = self.cos[n - 1];
            s.sin[n - 1] = self.sin[n - 1];
        }
        s
    }

    /// The product series, exact up to harmonic `h` for the truncated factors
    /// (`(xy)_q = Σ_n x_{q−n} y_n`).
    pub fn product(&self, other: &Series, h: usize) -> Self {
        // both factors two-sided once (`x[k + H_x] = x_k`), so that each harmonic is a
        // plain dot product of slices, summed in the same order as term by term
        let two_sided = |s: &Series| -> alloc::vec::Vec<Complex64> {
            let hs = s.harmonics() as i64;
            (-hs..=hs).map(|k| s.complex(k)).collect()
        };
        let (x, y) = (two_sided(self), two_sided(other));
        let hx = self.harmonics() as i64;
        let hy = other.harmonics() as i64;
        let mut z = alloc::vec![Complex64::new(0.0, 0.0); h + 1];
        for (q, zq) in z.iter_mut().enumerate() {
            let q = q as i64;
            let lo = (-hy).max(q - hx);
            let hi = hy.min(q + hx);
            if lo > hi {
                continue;
            }
            // n = lo..=hi pairs y_n with x_{q−n}, whose index falls as n rises
            let ys = &y[(lo + hy) as usize..=(hi + hy) as usize];
            let xs = &x[(q - hi + hx) as usize..=(q - lo + hx) as usize];
            for (yn, xm) in ys.iter().zip(xs.iter().rev()) {
                *zq += xm * yn;
            }
        }
        Self::from_complex(&z)
    }

    /// `self + c · other`, harmonic by harmonic (length of the longer).
    pub fn add_scaled(&self, c: f64, other: &Series) -> Self {
        let h = self.harmonics().max(other.harmonics());
        let mut s = self.truncated(h);
        s.mean += c * other.mean;
        for n in 0..other.harmonics() {
            s.cos[n] += c * other.cos[n];
            s.sin[n] += c * other.sin[n];
        }
        s
    }

    /// Every coefficient multiplied by `c`.
    pub fn scaled(&self, c: f64) -> Self {
        Series {
            mean: c * self.mean,
            cos: self.cos.iter().map(|v| c * v).collect(),
            sin: self.sin.iter().map(|v| c * v).collect(),
        }
    }

    /// The derivative d/dτ: `A cos + B sin → ω B cos − ω A sin`.
    pub fn derivative(&self) -> Self {
        let mut s = Self::zeros(self.harmonics());
        for n in 1..=self.harmonics() {
            let w = core::f64::consts::TAU * n as f64;
            s.cos[n - 1] = w * self.sin[n - 1];
            s.sin[n - 1] = -w * self.cos[n - 1];
        }
        s
    }

    /// Value at `τ`.
    pub fn eval(&self, tau: f64) -> f64 {
        let mut v = self.mean;
        for n in 1..=self.harmonics() {
            let x = core::f64::consts::TAU * n as f64 * tau;
            v += self.cos[n - 1] * libm::cos(x) + self.sin[n - 1] * libm::sin(x);
        }
        v
    }

    /// Amplitude `|x_n| = sqrt(A_n² + B_n²)` of harmonic `n ≥ 1`.
    pub fn amplitude(&self, n: usize) -> f64 {
        let (a, b) = self.coef(n);
        libm::hypot(a, b)
    }

    /// Phase `φ_n = arg(A_n − iB_n)`, so the term is `|x_n| cos(ω_n τ + φ_n)`.
    pub fn phase(&self, n: usize) -> f64 {
        let (a, b) = self.coef(n);
        libm::atan2(-b, a)
    }

    /// Coefficients as one vector `[A_0, A_1, B_1, …, A_H, B_H]`.
    pub fn to_vec(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(2 * self.harmonics() + 1);
        v.push(self.mean);
        for n in 0..self.harmonics() {
            v.push(self.cos[n]);
            v.push(self.sin[n]);
        }
        v
    }

    /// The inverse of [`Series::to_vec`]; `v.len()` must be odd.
    pub fn from_slice(v: &[f64]) -> Self {
        let h = v.len().saturating_sub(1) / 2;
        let mut s = Self::zeros(h);
        s.mean = v.first().copied().unwrap_or(0.0);
        for n in 0..h {
            s.cos[n] = v[2 * n + 1];
            s.sin[n] = v[2 * n + 2];
        }
        s
    }

    /// Largest `|x_n|` over `n = 0..H` (with `|x_0| = |A_0|`), a scale for tolerances.
    pub fn max_abs(&self) -> f64 {
        (0..=self.harmonics())
            .map(|n| self.complex(n as i64).norm())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_matches_pointwise() {
        let x = Series::from_slice(&[0.3, 1.0, -0.5, 0.2, 0.7]);
        let y = Series::from_slice(&[-1.0, 0.4, 0.1, -0.3, 0.9, 0.05, 0.2]);
        let p = x.product(&y, 5);
        for j in 0..37 {
            let t = j as f64 / 37.0;
            let diff = p.eval(t) - x.eval(t) * y.eval(t);
            assert!(diff.abs() < 1e-13, "{t}: {diff}");
        }
    }

    #[test]
    fn derivative_and_phase() {
        let x = Series::from_slice(&[0.0, 1.0, 2.0]);
        let d = x.derivative();
        let t = 0.123;
        let h = 1e-6;
        let fd = (x.eval(t + h) - x.eval(t - h)) / (2.0 * h);
        assert!((d.eval(t) - fd).abs() < 1e-6);
        let amp = x.amplitude(1);
        let ph = x.phase(1);
        let v = amp * libm::cos(core::f64::consts::TAU * t + ph);
        assert!((v - x.eval(t)).abs() < 1e-14);
    }
}
