//! Stability boundaries: the speeds where the largest Floquet multiplier crosses 1,
//! bracketed on a grid and located by Brent's method.

use alloc::vec::Vec;

use crate::error::{Error, Result};

/// One crossing of the largest multiplier through 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// The speed, rpm.
    pub rpm: f64,
    /// `true` where the pair becomes unstable as the speed rises (the lower edge of a
    /// tongue), `false` where it becomes stable again.
    pub entering: bool,
}

/// A root of `f` in `[a, b]`, where `f(a)` and `f(b)` have opposite signs (or one is
/// zero), to `|x − x*| ≤ tol` (absolute): Brent's method (inverse quadratic
/// interpolation, secant and bisection; R. P. Brent, *Algorithms for Minimization without
/// Derivatives*, 1973, ch. 4), which never takes more than about `log2((b − a)/tol)²`
/// evaluations and usually far fewer.
pub fn brent(mut f: impl FnMut(f64) -> Result<f64>, a: f64, b: f64, tol: f64) -> Result<f64> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a)?, f(b)?);
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        return Err(Error::invalid(
            "bracket",
            alloc::format!("no sign change between {a} ({fa}) and {b} ({fb})"),
        ));
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(m) };
        fb = f(b)?;
        if !fb.is_finite() {
            return Err(Error::invalid("bracket", alloc::format!("f({b}) = {fb}")));
        }
    }
    Ok(b)
}

/// The speeds where `max_multiplier(rpm) = 1`: every sign change of
/// `max_multiplier − 1` between neighbours of the ascending `speeds` (with the values
/// `at_speeds` already computed there) refined by [`brent`] to `rtol` relative. A tongue
/// narrower than the grid spacing, entered and left between two neighbours, is not seen.
pub fn crossings(
    mut max_multiplier: impl FnMut(f64) -> Result<f64>,
    speeds: &[f64],
    at_speeds: &[f64],
    rtol: f64,
) -> Result<Vec<Crossing>> {
    let mut out = Vec::new();
    for (s, m) in speeds.windows(2).zip(at_speeds.windows(2)) {
        let (u0, u1) = (m[0] >= 1.0, m[1] >= 1.0);
        if u0 == u1 {
            continue;
        }
        let tol = rtol * s[0].abs().max(s[1].abs());
        let rpm = brent(|r| Ok(max_multiplier(r)? - 1.0), s[0], s[1], tol)?;
        out.push(Crossing { rpm, entering: u1 });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_roots_to_tolerance() {
        let mut calls = 0;
        let r = brent(
            |x| {
                calls += 1;
                Ok(libm::cos(x) - x)
            },
            0.0,
            1.0,
            1e-14,
        )
        .unwrap();
        assert!((r - 0.739_085_133_215_160_6).abs() < 2e-14, "{r}");
        assert!(calls < 15, "{calls}");
        // a flat-then-steep function that defeats interpolation falls back to bisection
        let r = brent(|x| Ok((x - 0.3).powi(9)), -1.0, 2.0, 1e-12).unwrap();
        assert!((r - 0.3).abs() < 1e-3, "{r}");
        assert!(brent(|x| Ok(x * x + 1.0), -1.0, 1.0, 1e-9).is_err());
    }

    #[test]
    fn crossings_of_a_bump() {
        // unstable for 2 < x < 3
        let f = |x: f64| Ok(1.0 + 0.5 - (x - 2.5).abs());
        let xs: Vec<f64> = (0..=10).map(|i| i as f64 * 0.5 + 0.25).collect();
        let vs: Vec<f64> = xs.iter().map(|&x| f(x).unwrap()).collect();
        let c = crossings(f, &xs, &vs, 1e-13).unwrap();
        assert_eq!(c.len(), 2);
        assert!((c[0].rpm - 2.0).abs() < 1e-12 && c[0].entering);
        assert!((c[1].rpm - 3.0).abs() < 1e-12 && !c[1].entering);
    }
}
