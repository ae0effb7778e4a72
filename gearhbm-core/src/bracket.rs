//! Bracketed root finding: the Illinois variant of regula falsi (Dowell & Jarratt, BIT 11,
//! 1971), superlinear and never leaving the bracket.

/// A root of `f` on `[a, b]` given `fa = f(a)`, `fb = f(b)` of opposite signs: Illinois
/// iterations until the bracket is below `tol` (absolute) or `max_iter` evaluations.
/// `f` may fail (`None`), which ends the search with `None`. Returns the last point
/// evaluated (a root to the bracket's width), or an end where `f` is exactly zero.
pub(crate) fn illinois(
    mut f: impl FnMut(f64) -> Option<f64>,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    tol: f64,
    max_iter: usize,
) -> Option<f64> {
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    let (mut s, mut fs, mut t, mut ft) = (a, fa, b, fb);
    let mut side = 0i8;
    let mut c = 0.5 * (s + t);
    for _ in 0..max_iter {
        c = (fs * t - ft * s) / (fs - ft);
        if !(c > s.min(t) && c < s.max(t)) {
            c = 0.5 * (s + t);
        }
        let fc = f(c)?;
        if fc == 0.0 {
            return Some(c);
        }
        if fc * ft > 0.0 {
            t = c;
            ft = fc;
            if side == -1 {
                fs *= 0.5;
            }
            side = -1;
        } else {
            s = c;
            fs = fc;
            if side == 1 {
                ft *= 0.5;
            }
            side = 1;
        }
        if (t - s).abs() <= tol {
            break;
        }
    }
    Some(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots_to_the_tolerance() {
        let mut calls = 0;
        let r = illinois(
            |x| {
                calls += 1;
                Some(x * x * x - 2.0)
            },
            (0.0, -2.0),
            (2.0, 6.0),
            1e-15,
            100,
        )
        .unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-15, "{r}");
        // superlinear: far fewer than the ~50 of bisection
        assert!(calls < 20, "{calls}");
        assert_eq!(illinois(|_| None, (0.0, -1.0), (1.0, 1.0), 1e-12, 10), None);
        assert_eq!(illinois(Some, (0.0, 0.0), (1.0, 1.0), 1e-12, 10), Some(0.0));
    }
}
