//! The one number format of every CSV the program writes.

use std::fmt::Write as _;

/// `x` in Rust's shortest round-trip form (`233.33333333333334`, `1.2578e-5`, `500.0`):
/// exactly the value computed, read back to the same `f64`. A non-finite value (which
/// the library does not return) is written as an empty cell, never as `NaN`.
pub fn number(x: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, x);
    s
}

/// [`number`] appended to `out`: the text of `format!("{x:?}")` — the shortest digits
/// that read back to `x`, in plain decimal with at least one fractional digit for `x = 0`
/// and `1e-4 ≤ |x| < 1e16`, else as `d.ddde−n` — written by `ryu`, several times faster
/// than `core::fmt` and without allocating. The two find the same shortest digits (each
/// the candidate nearest to `x`) except where two candidates are equally near, which
/// needs an exact decimal value of few digits (`is_short`: those go to `core::fmt`),
/// and lay them out alike except on `1e-5 ≤ |x| < 1e-4`, where `ryu` writes `0.0000ddd`
/// and `core::fmt` `d.dde-5`. Checked against `format!("{x:?}")` on 10⁵ random bit
/// patterns and the edge values (tests below).
pub fn push_number(out: &mut String, x: f64) {
    if !x.is_finite() {
        return;
    }
    if is_short(x) {
        let _ = write!(out, "{x:?}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let text = buf.format_finite(x);
    let abs = x.abs();
    if !(1e-5..1e-4).contains(&abs) {
        out.push_str(text);
        return;
    }
    let (sign, digits) = match text.strip_prefix('-') {
        Some(body) => ("-", &body[6..]),
        None => ("", &text[6..]),
    };
    out.push_str(sign);
    out.push_str(&digits[..1]);
    if digits.len() > 1 {
        out.push('.');
        out.push_str(&digits[1..]);
    }
    out.push_str("e-5");
}

/// Whether the exact decimal value of `x` has at most 18 significant digits: only then
/// can two shortest candidates (of 17 digits at most) be equally near it. `x = m 2^e`
/// with `m` odd is the integer `m 2^e` for `e ≥ 0` and `m 5^(−e) / 10^(−e)` for `e < 0`;
/// computed values have `e` far below `−27` (`5^27 > 10^18`), so this is a few integer
/// operations for them.
fn is_short(x: f64) -> bool {
    let bits = x.abs().to_bits();
    let (biased, fraction) = ((bits >> 52) as i64, bits & ((1u64 << 52) - 1));
    let (mut m, mut e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    if m == 0 {
        return true;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += i64::from(zeros);
    const LIMIT: u128 = 1_000_000_000_000_000_000;
    if e >= 0 {
        // m < 2^53 < 10^16: with 2^e of 7 bits or less the product stays below 2^60
        e < 7 && (u128::from(m) << e) < LIMIT
    } else if e >= -27 {
        u128::from(m) * 5u128.pow((-e) as u32) < LIMIT
    } else {
        false
    }
}

/// An optional number: an empty cell when absent (e.g. a ratio of zero amplitudes).
pub fn optional(x: Option<f64>) -> String {
    x.map(number).unwrap_or_default()
}

/// Mesh frequency `z_p n / 60` (Hz) at pinion speed `rpm`: computed from the speed
/// directly, so a speed given in decimal prints a frequency without the noise of
/// `1/t_c`.
pub fn mesh_hz(pinion_teeth: u32, rpm: f64) -> f64 {
    f64::from(pinion_teeth) * rpm / 60.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: f64) {
        if !x.is_finite() {
            return; // f64::MAX.next_up(): tested below
        }
        assert_eq!(number(x), format!("{x:?}"), "bits {:#x}", x.to_bits());
    }

    #[test]
    fn the_text_of_debug_formatting() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            500.0,
            233.33333333333334,
            1.2578e-5,
            1e-4,
            1e16,
            1e15,
            123456789012345680.0,
            0.1,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -2.5e-310,
            // exact ties between two shortest candidates (ryu and core::fmt differ)
            f64::from_bits(0x4317_9085_685d_83c9), // 1658206780088562.25
            0.000244140625 * 3.0,
        ] {
            check(x);
            check(x.next_up());
            check(x.next_down());
        }
        // random bit patterns (a fixed xorshift sequence), every exponent
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut tried = 0;
        while tried < 100_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = f64::from_bits(s);
            if x.is_finite() {
                check(x);
                tried += 1;
            }
        }
        // and 10⁴ random values in 1e-6..1e-3, around the one range that is laid out
        // anew (1e-5..1e-4: deflections and amplitudes in m)
        for _ in 0..10_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            check(1e-6 * 10f64.powf(3.0 * u));
            check(-1e-6 * 10f64.powf(3.0 * u));
        }
        // and values of the magnitudes a sweep prints
        for k in -30..30 {
            for m in [1.0, 1.5, 2.0 / 3.0, 9.87654321, 1.0 / 7.0] {
                check(m * 10f64.powi(k));
            }
        }
    }

    #[test]
    fn non_finite_is_an_empty_cell() {
        assert_eq!(number(f64::NAN), "");
        assert_eq!(number(f64::INFINITY), "");
    }
}
