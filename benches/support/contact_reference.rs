//! Shared by the backlash benches (`contact_time`, `continuation`): the error measure
//! against a shooting reference and the reference file of the scipy peer.

use std::path::Path;

use gearhbm::core::contact::shooting::{BacklashReference, ContactOrbit, ShootingBranch};
use gearhbm::core::series::Series;

/// `max_{n=1..4} |δ_n − δ_n^ref| / |δ_1^ref|`, `δ_n = A_n − i B_n`.
pub fn error(dte: &Series, reference: &ContactOrbit) -> f64 {
    let scale = reference.dte.amplitude(1);
    (1..=4)
        .map(|n| {
            let (a, b) = dte.coef(n);
            let (ar, br) = reference.dte.coef(n);
            (a - ar).hypot(b - br)
        })
        .fold(0.0, f64::max)
        / scale
}

/// The reference of the scipy peer: `{"speeds": [{"speed_rpm", "orbits": [{"dte_mean",
/// "cos": [A_1..A_4], "sin": [B_1..B_4], "separated_fraction", "max_multiplier"}]}]}`,
/// every stable period-1 orbit of `branch` at `from, from + 500, …, to` rpm, written to
/// `$CARGO_TARGET_DIR/contact_reference.json`. `how` says which settings made it.
pub fn write_peer_reference(
    r: &BacklashReference<'_>,
    b: &ShootingBranch,
    from: f64,
    to: f64,
    how: &str,
) {
    let count = ((to - from) / 500.0).round() as usize;
    let speeds: Vec<serde_json::Value> = (0..=count)
        .map(|k| {
            let rpm = from + 500.0 * k as f64;
            let orbits: Vec<serde_json::Value> = b
                .orbits_at(r, rpm)
                .expect("orbits")
                .iter()
                .filter(|o| o.stability.stable)
                .map(|o| {
                    serde_json::json!({
                        "dte_mean": o.dte.mean,
                        "cos": (1..=4).map(|n| o.dte.coef(n).0).collect::<Vec<_>>(),
                        "sin": (1..=4).map(|n| o.dte.coef(n).1).collect::<Vec<_>>(),
                        "separated_fraction": o.separated_fraction,
                        "max_multiplier": o.stability.max_multiplier,
                    })
                })
                .collect();
            serde_json::json!({ "speed_rpm": rpm, "orbits": orbits })
        })
        .collect();
    let json = serde_json::json!({
        "case": "examples/cases/nasa-like.toml",
        "backlash": r.law().backlash,
        "damping": r.law().damping.name(),
        "how": how,
        "speeds": speeds,
    });
    let dir = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into());
    let path = Path::new(&dir).join("contact_reference.json");
    match std::fs::write(&path, format!("{json:#}\n")) {
        Ok(()) => println!("peer reference written to {}", path.display()),
        Err(e) => println!("could not write {}: {e}", path.display()),
    }
}
