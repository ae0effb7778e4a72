//! The long-relief case of Fig. 11 (examples/cases/fig11-long-relief.toml) is designed for
//! its design load: the loaded static transmission error's peak-to-peak is smallest at
//! 62.14 N m, and at the figure's speed |x_p,1| is smallest and |y_p,1|/|x_p,1| largest
//! there.

use gearhbm_case::Case;

fn case(name: &str) -> Case {
    Case::load(format!(
        "{}/../examples/cases/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The torques of `figures --fig11`: a quarter to twice the design torque in eighths.
fn torques(design: f64) -> Vec<f64> {
    (0..15)
        .map(|j| design * (0.25 + 0.125 * j as f64))
        .collect()
}

fn peak_to_peak(c: &Case) -> f64 {
    let ste = &c.mesh_geometry().unwrap().1.ste;
    let hi = ste.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = ste.iter().copied().fold(f64::INFINITY, f64::min);
    hi - lo
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len()).min_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "15 mesh geometries: run with --release")]
fn static_transmission_error_is_flattest_at_the_design_load() {
    let c = case("fig11-long-relief.toml");
    let design = c.input().torque_pinion;
    assert_eq!(design, 62.14);
    let ts = torques(design);
    let p2p: Vec<f64> = ts
        .iter()
        .map(|&t| peak_to_peak(&c.at_torque(t).unwrap()))
        .collect();
    for (t, p) in ts.iter().zip(&p2p) {
        println!("{t:7.3} N m: STE peak-to-peak {:.4} µm", p * 1e6);
    }
    assert_eq!(ts[argmin(&p2p)], design, "{p2p:?}");
    // and clearly so: the neighbours an eighth of the design torque away are 25 % above
    let k = argmin(&p2p);
    assert!(p2p[k - 1] > 1.25 * p2p[k] && p2p[k + 1] > 1.25 * p2p[k]);
    // the perfect involute's peak-to-peak only grows with the torque (no relief to
    // compensate the deflection)
    let inv = case("fig11-involute.toml");
    let q: Vec<f64> = ts
        .iter()
        .map(|&t| peak_to_peak(&inv.at_torque(t).unwrap()))
        .collect();
    assert!(q.windows(2).all(|w| w[1] > w[0]), "{q:?}");
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "15 mesh geometries and solves: run with --release"
)]
fn fig11_bearing_motion_is_smallest_and_the_ratio_largest_at_the_design_load() {
    let c = case("fig11-long-relief.toml");
    let design = c.input().torque_pinion;
    let rpm = c.speed(None).unwrap();
    let ts = torques(design);
    let (mut x1, mut ratio1) = (Vec::new(), Vec::new());
    for &t in &ts {
        let r = c.at_torque(t).unwrap().solve(rpm).unwrap();
        let b = r.bearings.unwrap();
        x1.push(b.xp.amplitude(1));
        ratio1.push(b.yp.amplitude(1) / b.xp.amplitude(1));
    }
    println!(
        "|x_p,1| µm: {:?}",
        x1.iter().map(|v| v * 1e6).collect::<Vec<_>>()
    );
    println!("ratio n = 1: {ratio1:?}");
    assert_eq!(ts[argmin(&x1)], design);
    let neg: Vec<f64> = ratio1.iter().map(|v| -v).collect();
    assert_eq!(ts[argmin(&neg)], design);
    // the perfect involute: the ratio does not depend on the torque (a linear model whose
    // stiffness does not change with the load: every force scales with it)
    let inv = case("fig11-involute.toml");
    let r: Vec<f64> = [ts[0], design, ts[14]]
        .iter()
        .map(|&t| {
            let b = inv
                .at_torque(t)
                .unwrap()
                .solve(rpm)
                .unwrap()
                .bearings
                .unwrap();
            b.yp.amplitude(1) / b.xp.amplitude(1)
        })
        .collect();
    // round-off of two solves: 1e-9 relative is far above it and far below any effect
    assert!(
        (r[0] - r[1]).abs() < 1e-9 * r[1] && (r[2] - r[1]).abs() < 1e-9 * r[1],
        "{r:?}"
    );
}
