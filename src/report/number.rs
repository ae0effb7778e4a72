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
/// and `1e-4 ≤ |x| < 1e16`, else as `d.ddde−n` — with the digits found by `ryu`, which
/// finds the same shortest digits (both round to the nearest of the shortest candidates)
/// several times faster than `core::fmt` and writes without allocating; only the
/// layout differs, and is redone here. Checked against `format!("{x:?}")` on 10⁵ random
/// bit patterns and the edge values (tests below).
pub fn push_number(out: &mut String, x: f64) {
    if !x.is_finite() {
        return;
    }
    let mut buf = ryu::Buffer::new();
    let text = buf.format_finite(x);
    let (negative, body) = match text.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, text),
    };
    let (mantissa, exponent) = match body.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (body, 0),
    };
    let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    // the value is 0.DIGITS × 10^point, DIGITS without leading or trailing zeros
    let all = || int_part.bytes().chain(frac_part.bytes());
    let leading = all().take_while(|&c| c == b'0').count();
    let mut digits: [u8; 24] = [0; 24];
    let mut n = 0;
    for c in all().skip(leading) {
        if n < digits.len() {
            digits[n] = c;
            n += 1;
        }
    }
    while n > 0 && digits[n - 1] == b'0' {
        n -= 1;
    }
    if negative {
        out.push('-');
    }
    if n == 0 {
        out.push_str("0.0");
        return;
    }
    if is_tie(x, n) {
        // ryu breaks an exact tie to the even digit, core::fmt away from zero
        let _ = write!(out, "{:?}", x.abs());
        return;
    }
    let digits = &digits[..n];
    let point = int_part.len() as i32 - leading as i32 + exponent;
    let push = |out: &mut String, d: &[u8]| d.iter().for_each(|&c| out.push(char::from(c)));
    let abs = x.abs();
    if (1e-4..1e16).contains(&abs) {
        if point <= 0 {
            out.push_str("0.");
            (0..-point).for_each(|_| out.push('0'));
            push(out, digits);
        } else if (point as usize) < n {
            let (i, f) = digits.split_at(point as usize);
            push(out, i);
            out.push('.');
            push(out, f);
        } else {
            push(out, digits);
            (n..point as usize).for_each(|_| out.push('0'));
            out.push_str(".0");
        }
    } else {
        push(out, &digits[..1]);
        if n > 1 {
            out.push('.');
            push(out, &digits[1..]);
        }
        out.push('e');
        let _ = write!(out, "{}", point - 1);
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

/// Whether `x`'s exact decimal value has exactly `n + 1` significant digits: then two
/// `n`-digit candidates may lie at the same distance from it (its last digit is a 5),
/// and the shortest-digit algorithms may break the tie differently. `x = m 2^e` with `m`
/// odd is `m 5^(−e) / 10^(−e)` for `e < 0`; an integer (`e ≥ 0`) has no such tie (odd
/// integers below 2^53 are printed whole, larger ones are even).
fn is_tie(x: f64, n: usize) -> bool {
    let bits = x.abs().to_bits();
    let (biased, fraction) = ((bits >> 52) as i64, bits & ((1u64 << 52) - 1));
    let (mut m, mut e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    if m == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += i64::from(zeros);
    if !(-27..0).contains(&e) {
        // 5^27 > 10^18: the exact value then has more than 18 digits, n + 1 at most 18
        return false;
    }
    let exact = u128::from(m) * 5u128.pow((-e) as u32);
    let digits = exact.checked_ilog10().map_or(1, |d| d as usize + 1);
    digits == n + 1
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
