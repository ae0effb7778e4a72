//! `gearhbm attractors CASE --speed-rpm R`: the stable periodic orbits of the backlash
//! model at one speed and the share of a grid of initial states each one attracts
//! (docs/contact.md).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use gearhbm_case::{AttractorOptions, Case, CensusOptions, Outcome};
use gearhbm_core::contact::Impact;
use gearhbm_core::contact::shooting::{Census, MAX_CENSUS_PERIOD, MAX_SETTLE_CYCLES};
use serde_json::{Value, json};

use super::args::{DEFAULT_HARMONICS, check_harmonics};
use super::error::{CliError, Result};
use super::output::{TextOut, distinct_outputs, write_files};
use super::progress::progress;
use crate::plot;
use crate::report::{contact_json, mesh_hz, number, series_json};

/// Output format of `attractors`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum AttractorsFormat {
    /// A table of the attractors.
    #[default]
    Text,
    /// The attractors with their orbits (docs/cli.md).
    Json,
}

/// Arguments of `attractors`.
#[derive(Args, Debug)]
pub struct AttractorsArgs {
    /// Case file (TOML) with [contact] model = "backlash".
    pub case: PathBuf,
    /// Pinion speed, rpm (default: [load] speed_rpm).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    /// Starts per axis: a G × G grid of initial states (2 to 1000).
    #[arg(
        long,
        value_name = "G",
        default_value_t = 15,
        allow_negative_numbers = true
    )]
    pub grid: i64,
    /// Range of the initial mesh deflection δ(0), m, as LO:HI (default: from two
    /// static deflections beyond the back flank, or beyond ten of separation when the
    /// backlash is larger, to ten static deflections).
    #[arg(long, value_name = "LO:HI", value_parser = range_value, allow_hyphen_values = true)]
    pub delta: Option<[f64; 2]>,
    /// Range of the initial rate dδ/dt(0), m/s, as LO:HI (default: ± the rate of an
    /// oscillation of six static deflections at the mesh frequency).
    #[arg(long, value_name = "LO:HI", value_parser = range_value, allow_hyphen_values = true)]
    pub velocity: Option<[f64; 2]>,
    /// Longest period looked for, in mesh cycles (1 to 8).
    #[arg(
        long,
        value_name = "P",
        default_value_t = 4,
        allow_negative_numbers = true
    )]
    pub max_period: i64,
    /// Mesh cycles each start is followed at most before it counts as unsettled.
    #[arg(long, value_name = "C", default_value_t = MAX_SETTLE_CYCLES as i64, allow_negative_numbers = true)]
    pub max_cycles: i64,
    /// DTE harmonics of each orbit's fundamental 1/(ν t_c) in the JSON.
    #[arg(long, value_name = "H", default_value_t = DEFAULT_HARMONICS)]
    pub harmonics: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: AttractorsFormat,
    /// Write to this file instead of stdout.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Write every start and where it went as CSV to FILE
    /// (delta0_m, velocity0_m_s, attractor, cycles, outcome; attractor and cycles empty
    /// when the start settled on none; outcome settled, unsettled or failed).
    #[arg(long, value_name = "FILE.csv")]
    pub basins: Option<PathBuf>,
    /// Draw the basins (each start coloured by its attractor, the attractors' own states
    /// at τ ≡ 0 marked) to FILE (SVG, or PNG when it ends in .png), with its data in
    /// FILE's stem .csv.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `LO:HI`, two numbers.
fn range_value(s: &str) -> std::result::Result<[f64; 2], String> {
    let parse = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|_| format!("\"{t}\" is not a number (give LO:HI, e.g. -1e-4:1.2e-4)"))
    };
    match s.split_once(':') {
        Some((lo, hi)) => Ok([parse(lo)?, parse(hi)?]),
        None => Err(format!(
            "\"{s}\" is not a range: give LO:HI, e.g. -1e-4:1.2e-4"
        )),
    }
}

/// A count flag as `usize` within `lo..=hi`.
fn count(flag: &'static str, v: i64, lo: usize, hi: usize) -> Result<usize> {
    usize::try_from(v)
        .ok()
        .filter(|n| (lo..=hi).contains(n))
        .ok_or_else(|| CliError::flag(flag, format!("must be {lo} to {hi}, got {v}")))
}

/// Runs `attractors`.
pub fn run(a: &AttractorsArgs) -> Result<String> {
    let case = Case::load(&a.case)?;
    let rpm = super::args::speed(&case, a.speed_rpm)?;
    check_harmonics(a.harmonics)?;
    let points = count("--grid", a.grid, 2, 1000)?;
    let max_period = count("--max-period", a.max_period, 1, MAX_CENSUS_PERIOD)?;
    let max_cycles = usize::try_from(a.max_cycles)
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| {
            CliError::flag(
                "--max-cycles",
                format!("must be at least 1, got {}", a.max_cycles),
            )
        })?;
    for (flag, r) in [("--delta", a.delta), ("--velocity", a.velocity)] {
        if let Some([lo, hi]) = r
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(CliError::flag(
                flag,
                format!("needs two finite values, the first below the second, got {lo}:{hi}"),
            ));
        }
    }
    let plot_csv = match &a.plot {
        Some(p) => super::sweep::plot_csv_path(Some(p), a.output.as_deref())?,
        None => None,
    };
    let mut outputs: Vec<(&'static str, &Path)> = Vec::new();
    if let Some(o) = &a.output {
        outputs.push(("--output", o));
    }
    if let (Some(p), Some(csv)) = (&a.plot, &plot_csv) {
        outputs.push(("--plot", p));
        outputs.push(("--plot (its CSV)", csv));
    }
    if let Some(b) = &a.basins {
        outputs.push(("--basins", b));
    }
    distinct_outputs(&outputs)?;
    let opts = AttractorOptions {
        points,
        delta: a.delta,
        velocity: a.velocity,
        harmonics: a.harmonics,
        census: CensusOptions {
            max_period,
            max_cycles,
        },
    };
    let pb = progress((points * points) as u64, "starts", a.quiet);
    pb.set_message("attractors");
    let census = case.attractors_with(rpm, &opts, &|| {
        pb.inc(1);
        true
    })?;
    pb.finish_and_clear();
    // the bar's callback never asks to stop
    let census = census.ok_or_else(|| CliError::Refused("the census stopped early".into()))?;
    let zp = case.input().pair.pinion_teeth;
    let body = match a.format {
        AttractorsFormat::Text => text(&census, zp, &opts),
        AttractorsFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&census_json(&census, zp, &opts))?
        ),
    };
    let mut files = Vec::new();
    if let Some(path) = &a.basins {
        files.push((path.clone(), basins_csv(&census)?.into_bytes()));
    }
    if let (Some(path), Some(csv)) = (&a.plot, plot_csv) {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .ok_or_else(|| {
                CliError::flag("--plot", format!("{}: not a file name", path.display()))
            })?;
        let fig = plot::basins::figure_of(&stem, &plot::case_name(&a.case), &census)?;
        files.push((path.clone(), plot::image_at(path, &fig.svg)?));
        files.push((csv, fig.csv.into_bytes()));
    }
    let mut out = TextOut::new(a.output.as_deref())?;
    out.push(&body)?;
    write_files(&files)?;
    out.finish()
}

/// `period ν, keeps contact`, `… single-sided impacts`, `… double-sided impacts`: one
/// attractor in words.
pub fn kind(census: &Census, i: usize) -> String {
    let o = &census.attractors[i].orbit;
    let impact = match o.contact(census.law).impact {
        Impact::None => "keeps contact",
        Impact::SingleSided => "single-sided impacts",
        Impact::DoubleSided => "double-sided impacts",
    };
    format!("period {}, {impact}", o.subharmonic)
}

fn share(census: &Census, starts: usize) -> f64 {
    starts as f64 / census.starts.len() as f64
}

fn text(census: &Census, zp: u32, opts: &AttractorOptions) -> String {
    let n = census.starts.len();
    let (d, v) = grid_ranges(census);
    let mut s = format!(
        "{} stable periodic orbit(s) at {} rpm (mesh {:.1} Hz), from {n} starts: δ(0) {:.4e} to {:.4e} m, dδ/dt(0) {:.4e} to {:.4e} m/s; periods up to {}, at most {} cycles per start\n",
        census.attractors.len(),
        census.speed_rpm,
        mesh_hz(zp, census.speed_rpm),
        d[0],
        d[1],
        v[0],
        v[1],
        opts.census.max_period,
        opts.census.max_cycles,
    );
    s.push_str(&format!(
        "{:>3}  {:<30} {:>7} {:>9} {:>9} {:>12} {:>12} {:>12} {:>12}  {}\n",
        "#",
        "orbit",
        "max|μ|",
        "separated",
        "back",
        "min d (m)",
        "mean δ (m)",
        "|δ_1/ν| (m)",
        "|δ_1| (m)",
        "starts"
    ));
    for (i, a) in census.attractors.iter().enumerate() {
        let o = &a.orbit;
        // mesh order q/ν is harmonic q of the fundamental 1/(ν t_c)
        let at = |q: usize| {
            if o.dte.harmonics() >= q {
                o.dte.amplitude(q)
            } else {
                f64::NAN
            }
        };
        s.push_str(&format!(
            "{:>3}  {:<30} {:>7.4} {:>9.4} {:>9.4} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}  {} ({:.1} %)\n",
            i,
            kind(census, i),
            o.stability.max_multiplier,
            o.separated_fraction,
            o.back_fraction,
            o.min_deflection,
            o.dte.mean,
            at(1),
            at(o.subharmonic),
            a.starts,
            100.0 * share(census, a.starts)
        ));
    }
    let (unsettled, failed) = (census.unsettled(), census.failed());
    if unsettled > 0 {
        s.push_str(&format!(
            "{unsettled} start(s) settled on no orbit of period up to {} within {} cycles (a longer period, no periodic motion, or a slow transient)\n",
            opts.census.max_period, opts.census.max_cycles
        ));
    }
    if failed > 0 {
        s.push_str(&format!(
            "{failed} start(s) stopped in the integration (the first: {})\n",
            first_failure(census).unwrap_or_default()
        ));
    }
    if census.attractors.len() > 1 {
        s.push_str("several stable orbits coexist: which one the gears run on depends on where the motion started (solve reports one of them)\n");
    }
    s
}

fn first_failure(census: &Census) -> Option<String> {
    census.outcomes.iter().find_map(|o| match o {
        Outcome::Failed(r) => Some(r.clone()),
        _ => None,
    })
}

/// The grid's ranges, from its first and last start.
fn grid_ranges(census: &Census) -> ([f64; 2], [f64; 2]) {
    let (first, last) = (census.starts[0], census.starts[census.starts.len() - 1]);
    ([first[0], last[0]], [first[1], last[1]])
}

/// The JSON of a census (docs/cli.md).
pub fn census_json(census: &Census, zp: u32, opts: &AttractorOptions) -> Value {
    let mesh = mesh_hz(zp, census.speed_rpm);
    let (d, v) = grid_ranges(census);
    json!({
        "speed_rpm": census.speed_rpm,
        "mesh_frequency_hz": mesh,
        "grid": { "points": opts.points, "delta": d, "velocity": v },
        "max_period": opts.census.max_period,
        "max_cycles": opts.census.max_cycles,
        "starts": census.starts.len(),
        "unsettled": census.unsettled(),
        "failed": census.failed(),
        "attractors": census.attractors.iter().enumerate().map(|(i, a)| {
            let o = &a.orbit;
            json!({
                "index": i,
                "period": o.subharmonic,
                "fundamental_hz": mesh / o.subharmonic as f64,
                "starts": a.starts,
                "share": share(census, a.starts),
                "stable": o.stability.stable,
                "max_floquet_multiplier": o.stability.max_multiplier,
                "state": a.section.iter().map(|x| json!({
                    "delta": x[0],
                    "velocity": x[1] / census.mesh_period,
                })).collect::<Vec<_>>(),
                "dte": series_json(&o.dte),
                "contact": contact_json(&o.contact(census.law)),
            })
        }).collect::<Vec<_>>(),
    })
}

/// `delta0_m, velocity0_m_s, attractor, cycles, outcome`, one row per start.
pub fn basins_csv(census: &Census) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "delta0_m",
        "velocity0_m_s",
        "attractor",
        "cycles",
        "outcome",
    ])?;
    for (s, o) in census.starts.iter().zip(&census.outcomes) {
        let (attractor, cycles) = match o {
            Outcome::Settled { attractor, cycles } => (attractor.to_string(), cycles.to_string()),
            Outcome::Unsettled | Outcome::Failed(_) => (String::new(), String::new()),
        };
        w.write_record([
            number(s[0]),
            number(s[1]),
            attractor,
            cycles,
            o.name().to_string(),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| CliError::Plot(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| CliError::Plot(e.to_string()))
}
