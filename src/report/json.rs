//! The JSON objects of `solve`, `kh` and `modes` (docs/cli.md).

use gearhbm_core::contact::ContactSummary;
use gearhbm_core::hbm::HarmonicSystem;
use gearhbm_core::model::GearModel;
use gearhbm_core::modes::{CriticalSpeed, Modes};
use gearhbm_core::response::Response;
use gearhbm_core::series::Series;
use serde_json::{Value, json};

use super::number::mesh_hz;

/// `{ mean, cos, sin, amplitude, phase }` of a series (harmonics 1..H).
pub fn series_json(s: &Series) -> Value {
    let h = s.harmonics();
    json!({
        "mean": s.mean,
        "cos": s.cos,
        "sin": s.sin,
        "amplitude": (1..=h).map(|n| s.amplitude(n)).collect::<Vec<_>>(),
        "phase": (1..=h).map(|n| s.phase(n)).collect::<Vec<_>>(),
    })
}

fn pairs_json(v: &[Series]) -> Value {
    Value::Array(
        v.iter()
            .enumerate()
            .map(|(i, s)| {
                let mut o = series_json(s);
                if let Value::Object(m) = &mut o {
                    m.insert("pair".into(), json!(i));
                }
                o
            })
            .collect(),
    )
}

/// The `solve --format json` object of one response.
pub fn solve_json(model: &GearModel, r: &Response) -> Value {
    let s = &r.solution;
    let g = &model.geometry;
    let mesh = mesh_hz(g.input.pinion_teeth, s.speed_rpm);
    let mut o = json!({
        "speed_rpm": s.speed_rpm,
        "model": r.model.name(),
        "mesh_frequency_hz": mesh,
        "fundamental_hz": mesh / s.subharmonic.max(1) as f64,
        "order": s.order,
        "method": s.method.name(),
        "coefficients": s.variant.map(|v| v.name()),
        "subharmonic": s.subharmonic,
        "error_estimate": s.error_estimate,
        "converged": s.converged,
        "contact_ratio": g.contact_ratio,
        "pitch_point": g.pitch_point,
        "m_e": model.m_e,
        "f_e": model.f_e,
        "stable": s.stability.as_ref().map(|x| x.stable),
        "max_floquet_multiplier": s.stability.as_ref().map(|x| x.max_multiplier),
        "dte": series_json(&s.dte),
        "mesh_load": pairs_json(&r.loads),
        "friction_force": pairs_json(&r.friction),
        "contact": contact_json(&r.contact),
    });
    if let (Some(b), Value::Object(m)) = (&r.bearings, &mut o) {
        m.insert("xp".into(), series_json(&b.xp));
        m.insert("yp".into(), series_json(&b.yp));
        m.insert("xg".into(), series_json(&b.xg));
        m.insert("yg".into(), series_json(&b.yg));
        let nu = s.subharmonic.max(1);
        m.insert("yp_over_xp".into(), json!(b.yp_over_xp(s.order / nu, nu)));
    }
    o
}

/// The `contact` object: the contact law, `min_deflection` (m), whether the teeth
/// separate, the fractions of the period on each flank and the impact class.
pub fn contact_json(c: &ContactSummary) -> Value {
    json!({
        "model": c.model.name(),
        "min_deflection": c.min_deflection,
        "contact_loss": c.contact_loss,
        "drive_fraction": c.drive_fraction,
        "separated_fraction": c.separated_fraction,
        "back_fraction": c.back_fraction,
        "impact": c.impact.name(),
    })
}

/// The `modes` JSON: frequencies in Hz, speeds in rpm.
pub fn modes_json(m: &Modes, cs: &[CriticalSpeed]) -> Value {
    json!({
        "mean_mesh_stiffness": m.mean_mesh_stiffness,
        "sdof_hz": m.sdof_hz,
        "modes_hz": m.modes_hz,
        "critical_speeds_rpm": cs
            .iter()
            .map(|c| json!({
                "order": c.order,
                "mode": c.mode,
                "speed_rpm": c.speed_rpm,
                "band_rpm": c.band_rpm,
            }))
            .collect::<Vec<_>>(),
    })
}

/// The `kh` JSON: `K_h` (N/m) with rows and columns `[A_0, A_1, B_1, …]`, and its
/// right-hand side (N).
pub fn kh_json(sys: &HarmonicSystem, rpm: f64, method: &str) -> Value {
    let mut basis = vec!["A0".to_string()];
    for n in 1..=sys.order {
        basis.push(format!("A{n}"));
        basis.push(format!("B{n}"));
    }
    let matrix: Vec<Vec<f64>> = (0..sys.matrix.nrows())
        .map(|r| sys.matrix.row(r).iter().copied().collect())
        .collect();
    json!({
        "order": sys.order,
        "subharmonic": sys.subharmonic,
        "speed_rpm": rpm,
        "method": method,
        "basis": basis.join(","),
        "matrix": matrix,
        "rhs": sys.rhs.iter().copied().collect::<Vec<_>>(),
    })
}
