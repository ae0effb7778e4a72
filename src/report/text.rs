//! The human-readable output of `solve`.

use std::fmt::Write;

use gearhbm_core::contact::ContactModel;
use gearhbm_core::model::GearModel;
use gearhbm_core::response::{ModelKind, Response};

use super::number::mesh_hz;

/// Harmonics listed by `solve --format text`.
pub const TEXT_HARMONICS: usize = 12;

/// The summary `solve --format text` prints.
pub fn solve_text(model: &GearModel, r: &Response) -> String {
    let s = &r.solution;
    let g = &model.geometry;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "speed {:.3} rpm, mesh frequency {:.4} Hz, method {}{}, order N = {}{}",
        s.speed_rpm,
        mesh_hz(g.input.pinion_teeth, s.speed_rpm),
        s.method.name(),
        s.variant
            .map(|v| format!(" ({})", v.name()))
            .unwrap_or_default(),
        s.order,
        if s.subharmonic > 1 {
            format!(", subharmonic ν = {}", s.subharmonic)
        } else {
            String::new()
        }
    );
    if r.model == ModelKind::SixDof {
        let _ = writeln!(
            t,
            "6DOF model by shooting: DTE is the composite delta_c = delta_t + x_p - x_g; bearings from the 6DOF model"
        );
    }
    if let (Some(e), Some(c)) = (s.error_estimate, s.converged) {
        let _ = writeln!(
            t,
            "automatic order: error estimate {e:.3e} ({})",
            if c {
                "converged"
            } else {
                // the usual cause: a stiff pair at low speed, whose natural frequency
                // lies beyond the orders tried; the shooting reference is cheap there
                "NOT converged at the maximum order: raise --max-order, or use --method time"
            }
        );
    }
    let _ = writeln!(
        t,
        "contact ratio {:.6}, pitch point {:.6} base pitches, m_e = {:.6e} kg, F_e = {:.6e} N",
        g.contact_ratio, g.pitch_point, model.m_e, model.f_e
    );
    if let Some(st) = &s.stability {
        let _ = writeln!(
            t,
            "Floquet: max |multiplier| = {:.6e} ({})",
            st.max_multiplier,
            if st.stable {
                "stable"
            } else {
                "UNSTABLE: parametric instability, the periodic response is not observed"
            }
        );
    }
    let c = &r.contact;
    match c.model {
        ContactModel::Linear if c.contact_loss => {
            let _ = writeln!(
                t,
                "CONTACT LOSS: the linear model does not hold at this speed: its mesh deflection falls to {:.6e} m (the teeth would pull on each other for {:.1} % of the period); use [contact] model = \"backlash\"",
                c.min_deflection,
                100.0 * c.separated_fraction
            );
        }
        ContactModel::Linear => {
            let _ = writeln!(
                t,
                "contact: kept (minimum mesh deflection {:.6e} m)",
                c.min_deflection
            );
        }
        ContactModel::Backlash(_) => {
            let _ = writeln!(
                t,
                "contact (backlash model): minimum mesh deflection {:.6e} m, drive flank {:.1} %, separated {:.1} %, back flank {:.1} % of the period, impacts {}",
                c.min_deflection,
                100.0 * c.drive_fraction,
                100.0 * c.separated_fraction,
                100.0 * c.back_fraction,
                c.impact.name()
            );
        }
    }
    let _ = writeln!(t, "DTE mean {:.6e} m", s.dte.mean);
    let _ = writeln!(t, "{:>4} {:>14} {:>10}", "n", "|delta_n| m", "phase rad");
    let shown = s.dte.harmonics().min(TEXT_HARMONICS);
    for n in 1..=shown {
        let _ = writeln!(
            t,
            "{:>4} {:>14.6e} {:>10.5}",
            n,
            s.dte.amplitude(n),
            s.dte.phase(n)
        );
    }
    if shown < s.dte.harmonics() {
        let _ = writeln!(
            t,
            "   … harmonics {}..{} omitted (use --format json for all)",
            shown + 1,
            s.dte.harmonics()
        );
    }
    for (i, l) in r.loads.iter().enumerate() {
        let _ = writeln!(
            t,
            "pair {i}: mean load {:.6e} N, |N_1| = {:.6e} N, mean friction {:.6e} N",
            l.mean,
            l.amplitude(1),
            // + 0.0: a friction force of μ = 0 is −0.0 times a load, printed as 0
            r.friction.get(i).map_or(0.0, |f| f.mean) + 0.0
        );
    }
    if let Some(b) = &r.bearings {
        let _ = writeln!(
            t,
            "bearings: |x_p,1| = {:.6e} m, |y_p,1| = {:.6e} m, |x_g,1| = {:.6e} m, |y_g,1| = {:.6e} m",
            b.xp.amplitude(1),
            b.yp.amplitude(1),
            b.xg.amplitude(1),
            b.yg.amplitude(1)
        );
    }
    t
}
