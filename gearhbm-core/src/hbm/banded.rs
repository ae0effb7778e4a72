//! A banded LU with partial pivoting (the elimination of LINPACK's `dgbfa`/`dgbsl`), for
//! the preconditioner of the iterative solve: `K_h` restricted to the couplings of
//! harmonics at most a few apart, factored in `O(n b²)` for bandwidth `b`.

use alloc::vec::Vec;

/// An `n × n` matrix with `kl` sub- and `ku` superdiagonals, factored in place.
///
/// Storage is by rows, each row holding columns `i − kl ..= i + kl + ku`: partial
/// pivoting swaps rows at most `kl` apart, which widens the upper band to `kl + ku`.
#[derive(Clone, Debug)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    /// Upper bandwidth of the factor, `kl + ku`.
    upper: usize,
    width: usize,
    a: Vec<f64>,
    pivots: Vec<usize>,
}

impl BandedLu {
    /// A zero matrix of the given size and bandwidths, to be filled by [`BandedLu::set`].
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let upper = kl + ku;
        let width = kl + upper + 1;
        BandedLu {
            n,
            kl,
            upper,
            width,
            a: alloc::vec![0.0; n * width],
            pivots: Vec::new(),
        }
    }

    fn at(&self, i: usize, j: usize) -> usize {
        i * self.width + j + self.kl - i
    }

    /// Sets entry `(i, j)`, which must lie within the bands given to [`BandedLu::zeros`]
    /// (`j + kl ≥ i`, `j ≤ i + ku`).
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(j + self.kl >= i && j + self.kl <= i + self.upper);
        let k = self.at(i, j);
        self.a[k] = v;
    }

    /// Factors in place; `false` on an exactly zero (or non-finite) pivot.
    pub fn factor(&mut self) -> bool {
        let n = self.n;
        self.pivots.clear();
        for k in 0..n {
            let last_row = (k + self.kl).min(n - 1);
            let last_col = (k + self.upper).min(n - 1);
            let mut p = k;
            for i in k + 1..=last_row {
                if self.a[self.at(i, k)].abs() > self.a[self.at(p, k)].abs() {
                    p = i;
                }
            }
            let pivot = self.a[self.at(p, k)];
            if pivot == 0.0 || !pivot.is_finite() {
                return false;
            }
            self.pivots.push(p);
            if p != k {
                for j in k..=last_col {
                    let (x, y) = (self.at(k, j), self.at(p, j));
                    self.a.swap(x, y);
                }
            }
            for i in k + 1..=last_row {
                let ik = self.at(i, k);
                let f = self.a[ik] / pivot;
                self.a[ik] = f;
                if f != 0.0 {
                    let (row_i, row_k) = (self.at(i, k + 1), self.at(k, k + 1));
                    for j in 0..last_col - k {
                        self.a[row_i + j] -= f * self.a[row_k + j];
                    }
                }
            }
        }
        true
    }

    /// Solves `A x = b` in place with the factors of [`BandedLu::factor`].
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.pivots[k]);
            let bk = b[k];
            let last = (k + self.kl).min(n - 1);
            for (i, bi) in b.iter_mut().enumerate().take(last + 1).skip(k + 1) {
                *bi -= self.a[self.at(i, k)] * bk;
            }
        }
        for k in (0..n).rev() {
            let row = self.at(k, k);
            let last = (k + self.upper).min(n - 1);
            let upper = &self.a[row + 1..=row + last - k];
            let s: f64 = upper.iter().zip(&b[k + 1..=last]).map(|(u, x)| u * x).sum();
            b[k] = (b[k] - s) / self.a[row];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A banded matrix that needs pivoting (small diagonal) solved to round-off, checked
    /// by its residual against the dense product.
    #[test]
    fn solves_a_banded_system_with_pivoting() {
        let (n, kl, ku) = (40, 3, 2);
        let mut random = crate::test_random::TestRandom::new(3);
        let mut rnd = || random.next_centered();
        let mut dense = alloc::vec![alloc::vec![0.0; n]; n];
        let mut lu = BandedLu::zeros(n, kl, ku);
        for (i, row) in dense.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                if j + kl >= i && j <= i + ku {
                    *v = rnd() + if i == j { 0.01 } else { 0.0 };
                    lu.set(i, j, *v);
                }
            }
        }
        assert!(lu.factor());
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let mut x = b.clone();
        lu.solve(&mut x);
        let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (row, bi) in dense.iter().zip(&b) {
            let r: f64 = row.iter().zip(&x).map(|(a, x)| a * x).sum::<f64>() - bi;
            assert!(r.abs() < 1e-12 * scale.max(1.0), "residual {r:e}");
        }
        let mut z = BandedLu::zeros(3, 1, 1);
        z.set(0, 0, 1.0);
        assert!(!z.factor());
    }
}
