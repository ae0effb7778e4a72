//! The basins of attraction at one speed (`gearhbm attractors --plot`): every start of
//! the grid of initial states `(δ(0), dδ/dt(0))` coloured by the attractor the motion
//! from it settles on, and each attractor's own states at `τ ≡ 0` marked.

use gearhbm_case::{Census, Outcome};

use super::style::{self, Curve, LegendAt, Marker, Panel};
use super::{Figure, figure};

/// The figure of `census` for case `case`.
pub fn figure_of(stem: &str, case: &str, census: &Census) -> Result<Figure, String> {
    let mut p = Panel::new(
        "a",
        "initial state at τ = 0, coloured by the orbit the motion settles on",
    )
    .x("initial mesh deflection δ(0) (µm)", "delta0_m", 1e6)
    .y("initial rate dδ/dt(0) (m/s)", "velocity0_m_s", 1.0);
    p.legend = LegendAt::UpperRight;
    p.headroom = 0.35;
    let n = census.starts.len() as f64;
    for (i, a) in census.attractors.iter().enumerate() {
        let points: Vec<(f64, f64)> = census
            .starts
            .iter()
            .zip(&census.outcomes)
            .filter(|(_, o)| matches!(o, Outcome::Settled { attractor, .. } if *attractor == i))
            .map(|(s, _)| (s[0], s[1]))
            .collect();
        let label = format!(
            "{i}: {} ({:.0} % of the starts)",
            crate::cli::attractors::kind(census, i),
            100.0 * a.starts as f64 / n
        );
        let colour = style::PALETTE[i % style::PALETTE.len()];
        p.curves
            .push(Curve::markers(label, points, colour, Marker::Square));
    }
    let of = |want: fn(&Outcome) -> bool| -> Vec<(f64, f64)> {
        census
            .starts
            .iter()
            .zip(&census.outcomes)
            .filter(|(_, o)| want(o))
            .map(|(s, _)| (s[0], s[1]))
            .collect()
    };
    for (label, points, marker) in [
        (
            "settled on no orbit of the periods looked for",
            of(|o| matches!(o, Outcome::Unsettled)),
            Marker::Circle,
        ),
        (
            "the integration stopped",
            of(|o| matches!(o, Outcome::Failed(_))),
            Marker::Triangle,
        ),
    ] {
        if !points.is_empty() {
            p.curves
                .push(Curve::markers(label, points, style::GREY, marker));
        }
    }
    let states: Vec<(f64, f64)> = census
        .attractors
        .iter()
        .flat_map(|a| a.section.iter().map(|x| (x[0], x[1] / census.mesh_period)))
        .collect();
    p.curves.push(Curve::markers(
        "the orbits' own states at τ = 0, 1, … (mesh cycles)",
        states,
        style::BLACK,
        Marker::Cross,
    ));
    let title = format!(
        "{case}: basins of attraction at {} rpm ({} starts)",
        census.speed_rpm,
        census.starts.len()
    );
    figure(stem, &title, style::SIZE, (1, 1), &[p])
}
