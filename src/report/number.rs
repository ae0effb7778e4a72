//! The one number format of every CSV the program writes.

/// `x` in Rust's shortest round-trip form (`233.33333333333334`, `1.2578e-5`, `500.0`):
/// exactly the value computed, read back to the same `f64`. A non-finite value (which
/// the library does not return) is written as an empty cell, never as `NaN`.
pub fn number(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        String::new()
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
