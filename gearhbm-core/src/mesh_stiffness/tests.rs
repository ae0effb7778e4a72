use super::relief::{ReliefShape, ReliefStart, TipRelief};
use super::*;
use crate::quadrature::gauss_legendre;
use alloc::string::ToString;

/// The NASA-like pair of `examples/cases/nasa-like.toml`: 28/28, m = 3.175 mm, 20°,
/// b = 6.35 mm, steel; bore radius 17.5 mm (an assumption, inside Sainsot's range).
pub(crate) fn nasa(relief: Option<TipRelief>) -> GeometryInput {
    let blank = GearBlank {
        teeth: 28,
        shift: 0.0,
        tip_radius: None,
        root_radius: None,
        bore_radius: 0.0175,
        relief,
    };
    GeometryInput {
        module: 3.175e-3,
        pressure_angle: 20f64.to_radians(),
        addendum: 1.0,
        dedendum: 1.25,
        face_width: 6.35e-3,
        youngs_modulus: 207e9,
        poisson_ratio: 0.3,
        pinion: blank.clone(),
        gear: blank,
        nodes: DEFAULT_NODES,
    }
}

/// Linear "long" relief of 30 µm from roll angle 23° (single-pair contact of this pair
/// starts at about 24.4° of pinion roll). 30 µm exceeds the deflection of a single pair
/// at the nominal 62 N m (about 20 µm), so the tips never touch at that load.
pub(crate) fn long_relief() -> TipRelief {
    TipRelief {
        amount: 30e-6,
        start: ReliefStart::RollAngle(23f64.to_radians()),
        shape: ReliefShape::Linear,
    }
}

/// The blank geometry reproduces the `[pair]` of nasa-like.toml (base radius
/// 0.04176934 m given to 7 digits, so 1e-6 relative, the case-file tolerance).
#[test]
fn derived_pair_matches_the_nasa_case() {
    let p = nasa(None).pair_input().unwrap();
    assert!((p.base_radius_pinion / 0.04176934 - 1.0).abs() < 1e-6);
    assert!((p.outside_radius_gear / 0.047625 - 1.0).abs() < 1e-12);
    assert!((p.center_distance / 0.0889 - 1.0).abs() < 1e-12);
    assert!((p.pressure_angle - 20f64.to_radians()).abs() < 1e-12);
}

#[test]
fn inverse_involute() {
    for deg in [5.0f64, 14.5, 20.0, 25.0, 31.0] {
        let a = deg.to_radians();
        assert!((tooth::inv_inverse(inv(a)) - a).abs() < 1e-13);
    }
}

/// Tian (2004), repeated in Chen & Shao (2011), give the
/// bending, shear and axial compliance of a tooth whose root circle is the base circle in
/// the involute angle `α` from `−α_1` to `α_2`:
///
/// ```text
/// 1/k_b = ∫ 3 {1 + cos α_1 [(α_2 − α) sin α − cos α]}² (α_2 − α) cos α / (2 E L [sin α + (α_2 − α) cos α]³) dα
/// 1/k_s = ∫ 1.2 (1 + ν) (α_2 − α) cos α cos² α_1 / (E L [sin α + (α_2 − α) cos α]) dα
/// 1/k_a = ∫ (α_2 − α) cos α sin² α_1 / (2 E L [sin α + (α_2 − α) cos α]) dα
/// ```
///
/// Our integration over the radius is a change of variables of the same beam integrals,
/// so the two agree to quadrature round-off (1e-9 relative; 400 points for Tian's form).
#[test]
fn energy_terms_match_tian_closed_forms() {
    let i = nasa(None);
    let mut t = i.build().unwrap().pinion;
    t.root_radius = t.base_radius;
    let (l, e, nu) = (i.face_width, i.youngs_modulus, i.poisson_ratio);
    let rule = Rule::new(INVOLUTE_POINTS);
    let a2 = t.half_angle_base;
    let (x, w) = gauss_legendre(400);
    for rc in [0.0420, 0.0440, 0.0455, 0.0470] {
        let ours = tooth_compliance(&t, rc, l, e, nu, &rule);
        let a1 = t.force_angle(rc);
        let (ca1, sa1) = (cos(a1), libm::sin(a1));
        let (lo, hi) = (-a1, a2);
        let (mut kb, mut ks, mut ka) = (0.0, 0.0, 0.0);
        for (xj, wj) in x.iter().zip(&w) {
            let a = lo + (hi - lo) * xj;
            let (ca, sa) = (cos(a), libm::sin(a));
            let q = sa + (a2 - a) * ca;
            let wt = wj * (hi - lo);
            kb += wt * 3.0 * (1.0 + ca1 * ((a2 - a) * sa - ca)).powi(2) * (a2 - a) * ca
                / (2.0 * e * l * q * q * q);
            ks += wt * 1.2 * (1.0 + nu) * (a2 - a) * ca * ca1 * ca1 / (e * l * q);
            ka += wt * (a2 - a) * ca * sa1 * sa1 / (2.0 * e * l * q);
        }
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-30);
        assert!(
            rel(ours.bending, kb) < 1e-9,
            "bending at {rc}: {} vs {kb}",
            ours.bending
        );
        assert!(
            rel(ours.shear, ks) < 1e-9,
            "shear at {rc}: {} vs {ks}",
            ours.shear
        );
        assert!(
            (ours.axial - ka).abs() < 1e-9 * ours.total(),
            "axial at {rc}: {} vs {ka}",
            ours.axial
        );
    }
}

/// The 40-point rule is converged: 400 points change the compliance by < 1e-12.
#[test]
fn involute_quadrature_is_converged() {
    let i = nasa(None);
    let t = i.build().unwrap().pinion;
    let (l, e, nu) = (i.face_width, i.youngs_modulus, i.poisson_ratio);
    for rc in [0.0420, 0.0455, 0.0476] {
        let a = tooth_compliance(&t, rc, l, e, nu, &Rule::new(INVOLUTE_POINTS)).total();
        let b = tooth_compliance(&t, rc, l, e, nu, &Rule::new(400)).total();
        assert!((a - b).abs() < 1e-12 * b, "{a} vs {b}");
    }
}

/// Hertz: k_h = π E L / (4 (1 − ν²)) (Yang & Lin 1987); for E = 207 GPa, L = 6.35 mm,
/// ν = 0.3: 1.134469e9 N/m (π·207e9·6.35e-3 = 4.129467e9, / 3.64).
#[test]
fn hertz_value() {
    let k = 1.0 / hertz::hertz_compliance(6.35e-3, 207e9, 0.3);
    assert!((k / 1.134_469e9 - 1.0).abs() < 1e-5, "{k}");
}

/// Sainsot et al. (2004) state the ranges their fitted coefficients take on their
/// domain: L* in [6.82, 6.94], M* in [1.08, 3.29], P* in [2.56, 13.47], Q* in
/// [0.141, 0.62]. The NASA-like blank lies inside the fitted domain, and its
/// coefficients inside those ranges.
#[test]
fn foundation_coefficients_in_published_ranges() {
    let m = nasa(None).build().unwrap();
    assert!(m.foundation_in_range());
    let (_, theta, _) = m.pinion.root_section();
    let s = foundation::stars(theta, m.pinion.root_radius / m.pinion.bore_radius);
    let ranges = [(6.82, 6.94), (1.08, 3.29), (2.56, 13.47), (0.141, 0.62)];
    for (v, (lo, hi)) in s.iter().zip(ranges) {
        assert!((lo..=hi).contains(v), "{v} outside [{lo}, {hi}]");
    }
}

/// Mean mesh stiffness and maximum single-pair stiffness against ISO 6336-1 method B.
///
/// For 28/28, x = 0, h_fP = 1.25 m, 20°: q′ = 0.061995 mm µm/N, c′_th = 16.13,
/// c′ = 12.58 N/(mm µm) and, with ε_α = 1.638, c_γα = 18.60 N/(mm µm); times b = 6.35 mm:
/// c′ b = 7.99e7 N/m and c_γα b = 1.181e8 N/m. The line load 1398 N / 6.35 mm = 220 N/mm
/// is above ISO's 100 N/mm limit, so no low-load factor.
///
/// Spread: ISO's method B is itself empirical — its factor C_M = 0.8 corrects the
/// theoretical single stiffness by 20 % — and analytical (potential-energy) and FE mesh
/// stiffnesses of standard spur pairs are commonly reported 10–25 % from it, the body
/// (foundation) term alone accounting for a large part (Sainsot et al. 2004). We accept
/// ±25 %; the model gives −5 % (c′) and −8 % (c_γα).
#[test]
fn mean_stiffness_against_iso_6336() {
    let m = nasa(None).build().unwrap();
    let g = &m.geometry;
    let iso = iso::iso_6336_b(&iso::IsoInput {
        teeth: (28.0, 28.0),
        shift: (0.0, 0.0),
        dedendum: 1.25,
        pressure_angle: 20f64.to_radians(),
        contact_ratio: g.contact_ratio,
        line_load: 220.0,
    });
    assert!((iso.c_single - 12.58).abs() < 0.01, "{iso:?}");
    assert!((iso.c_mesh - 18.60).abs() < 0.02, "{iso:?}");
    let b_mm = 6.35;
    let sm = m.static_mesh(62.14).unwrap();
    let total: Vec<f64> = (0..sm.tau.len())
        .map(|j| sm.k.iter().map(|c| c[j]).sum())
        .collect();
    let mean: f64 = sm
        .tau
        .windows(2)
        .zip(total.windows(2))
        .map(|(t, v)| 0.5 * (t[1] - t[0]) * (v[0] + v[1]))
        .sum();
    let kmax = (0..=200)
        .map(|j| m.pair_stiffness(g.contact_ratio * j as f64 / 200.0))
        .fold(0.0, f64::max);
    let c_mesh = mean / (b_mm * 1e6);
    let c_single = kmax / (b_mm * 1e6);
    eprintln!(
        "c_gamma_alpha model {c_mesh:.3} vs ISO {:.3}; c' model {c_single:.3} vs ISO {:.3}",
        iso.c_mesh, iso.c_single
    );
    assert!((c_mesh / iso.c_mesh - 1.0).abs() < 0.25);
    assert!((c_single / iso.c_single - 1.0).abs() < 0.25);
}

/// A unity-ratio pair without relief meshes the same seen from either tooth: the pair
/// stiffness is symmetric about the middle of the path, k(ρ) = k(σ − ρ) (to round-off).
#[test]
fn unity_ratio_pair_is_symmetric() {
    let m = nasa(None).build().unwrap();
    let s = m.geometry.contact_ratio;
    for j in 0..=40 {
        let r = s * j as f64 / 40.0;
        let (a, b) = (m.pair_stiffness(r), m.pair_stiffness(s - r));
        assert!((a - b).abs() < 1e-12 * a, "{r}: {a} vs {b}");
    }
}

/// Without relief every pair in contact carries load in proportion to its stiffness,
/// N_i / W = k_i / Σ k, and k_i^eff is the pair stiffness itself.
#[test]
fn zero_relief_shares_by_stiffness() {
    let m = nasa(None).build().unwrap();
    let sm = m.static_mesh(62.14).unwrap();
    for j in 0..sm.tau.len() {
        let ksum: f64 = sm.k.iter().map(|c| c[j]).sum();
        for i in 0..sm.k.len() {
            assert!((sm.share[i][j] - sm.k[i][j] / ksum).abs() < 1e-12);
        }
        // and δ = W / Σ k
        assert!((sm.ste[j] - sm.load / ksum).abs() < 1e-12 * sm.ste[j]);
    }
    // load independent without relief
    let other = m.static_mesh(200.0).unwrap();
    assert_eq!(sm.tau, other.tau);
    for (a, b) in sm.k.iter().flatten().zip(other.k.iter().flatten()) {
        assert!((a - b).abs() <= 1e-12 * a.abs());
    }
}

fn single_pair_fraction(sm: &StaticMesh) -> f64 {
    // measure on the piecewise-linear table: τ where exactly one pair carries load
    let mut f = 0.0;
    for j in 0..sm.tau.len() - 1 {
        let mid: usize = (0..sm.k.len())
            .filter(|&i| sm.share[i][j] + sm.share[i][j + 1] > 0.0)
            .count();
        if mid == 1 {
            f += sm.tau[j + 1] - sm.tau[j];
        }
    }
    f
}

/// With relief the load share is continuous over the cycle (no jumps at the contact
/// limits, where a relieved tip takes up load gradually), the single-pair zone grows as
/// the torque falls, and the effective stiffness depends on the torque.
#[test]
fn relief_share_is_continuous_and_load_dependent() {
    let m = nasa(Some(long_relief())).build().unwrap();
    let hi = m.static_mesh(62.14).unwrap();
    let lo = m.static_mesh(20.0).unwrap();
    for sm in [&hi, &lo] {
        for i in 0..sm.share.len() {
            let s = &sm.share[i];
            for j in 0..s.len() - 1 {
                if sm.tau[j + 1] == sm.tau[j] {
                    assert!(
                        (s[j + 1] - s[j]).abs() < 1e-9,
                        "jump in share {i} at τ {}",
                        sm.tau[j]
                    );
                }
            }
        }
        // periodic: the share at τ = 1 of pair i+1 continues as pair i's at τ = 0
        let n = sm.tau.len() - 1;
        assert!((sm.share[1][n] - sm.share[0][0]).abs() < 1e-9);
        assert!((sm.share[0][n] - 0.0).abs() < 1e-12 && sm.share[1][0].abs() < 1e-12);
    }
    let (fh, fl) = (single_pair_fraction(&hi), single_pair_fraction(&lo));
    let nominal = 2.0 - m.geometry.contact_ratio;
    eprintln!("single-pair fraction: nominal {nominal:.4}, 62 N m {fh:.4}, 20 N m {fl:.4}");
    assert!(fh > nominal + 0.01 && fl > fh + 0.01);
    assert!(
        hi.k.iter()
            .flatten()
            .zip(lo.k.iter().flatten())
            .any(|(a, b)| (a - b).abs() > 1e-3 * a.abs())
    );
    // no pair ever carries more than the whole load or less than nothing
    for sm in [&hi, &lo] {
        for s in &sm.share {
            assert!(s.iter().all(|x| (-1e-12..=1.0 + 1e-12).contains(x)));
        }
    }
}

/// The default table density interpolates `k_pair` to 2e-5 relative: the midpoints of the
/// table intervals against the model (zero relief, where k^eff = k_pair).
#[test]
fn table_density_is_sufficient() {
    let m = nasa(None).build().unwrap();
    let sm = m.static_mesh(62.14).unwrap();
    let g = &m.geometry;
    let mut worst: f64 = 0.0;
    for i in 0..sm.k.len() {
        for j in 0..sm.tau.len() - 1 {
            let (t0, t1) = (sm.tau[j], sm.tau[j + 1]);
            let tm = 0.5 * (t0 + t1);
            let rho = tm + (g.s - i) as f64;
            if t1 <= t0 || !(0.0..=g.contact_ratio).contains(&rho) || sm.k[i][j] == 0.0 {
                continue;
            }
            let interp = 0.5 * (sm.k[i][j] + sm.k[i][j + 1]);
            let exact = m.pair_stiffness(rho);
            worst = worst.max((interp - exact).abs() / exact);
        }
    }
    eprintln!("worst midpoint interpolation error {worst:.3e}");
    assert!(worst < 2e-5);
}

/// The tables go through the existing per-pair stiffness path unchanged.
#[test]
fn tables_are_accepted_by_pair_stiffness() {
    let m = nasa(Some(long_relief())).build().unwrap();
    let sm = m.static_mesh(62.14).unwrap();
    let ks = crate::stiffness::pair_stiffness(&m.geometry, &sm.stiffness_input()).unwrap();
    assert_eq!(ks.len(), 2);
    assert!(sm.ste_mean() > 0.0);
}

#[test]
fn refusals_name_the_key() {
    let mut i = nasa(None);
    i.pinion.bore_radius = 0.05;
    assert!(
        i.build()
            .unwrap_err()
            .to_string()
            .contains("bore_radius_pinion")
    );
    let mut i = nasa(None);
    i.poisson_ratio = 0.6;
    assert!(i.build().unwrap_err().to_string().contains("poisson_ratio"));
    let mut r = long_relief();
    r.start = ReliefStart::RollAngle(40f64.to_radians());
    let i = nasa(Some(r));
    assert!(
        i.build()
            .unwrap_err()
            .to_string()
            .contains("relief_pinion.start_roll_deg")
    );
}
