//! Figures: the paper's results as pictures (SVG, optionally PNG), each with the data it
//! draws as CSV beside it.
//!
//! One figure per file; every figure function returns a [`Figure`] (SVG text and CSV
//! text) and writes nothing, so a command can compute all of them first and write only
//! when everything succeeded. [`style`] holds the shared look and the panel renderer,
//! [`critical`] the critical speeds marked on speed axes, [`png`] the SVG → PNG
//! conversion with a bundled font.

pub mod accuracy;
pub mod backlash;
pub mod basins;
pub mod branch;
pub mod contour;
pub mod critical;
pub mod fig1;
pub mod fig11;
pub mod fig3;
pub mod fig4;
pub mod fig5b;
pub mod fig6;
pub mod fig7_10;
pub mod png;
pub mod run_up_down;
pub mod section4;
pub mod stability_map;
pub mod style;
pub mod sweep;

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use style::Panel;

/// A drawn figure: file stem, SVG, and the CSV of every series in it.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem, e.g. `fig4_mesh_orders`.
    pub stem: String,
    /// One-line description (for listings).
    pub title: String,
    pub svg: String,
    pub csv: String,
}

/// A figure not drawn, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    pub figure: &'static str,
    pub reason: String,
}

/// Lays `panels` out in a `rows × cols` grid under an overall `title` and renders SVG.
pub fn render(
    title: &str,
    size: (u32, u32),
    (rows, cols): (usize, usize),
    panels: &[Panel],
) -> Result<String, String> {
    let mut svg = String::new();
    let mut fragments = Vec::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| format!("drawing failed: {e:?}"))?;
        let body: DrawingArea<_, Shift> = root
            .titled(title, (style::FONT, style::FIGURE_TITLE))
            .map_err(|e| format!("drawing failed: {e:?}"))?;
        let areas = body.split_evenly((rows, cols));
        for (a, p) in areas.iter().zip(panels) {
            fragments.extend(style::draw(a, p)?);
        }
        root.present()
            .map_err(|e| format!("drawing failed: {e:?}"))?;
    }
    Ok(style::dash(&style::place(&svg, &fragments), panels))
}

/// The CSV of `panels`, one row per point:
/// `panel,series,x_quantity,x,y_quantity,y` in SI units (the values drawn, before the
/// display factors), numbers in Rust's shortest round-trip form.
pub fn csv(panels: &[Panel]) -> Result<String, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let e = |e: csv::Error| e.to_string();
    w.write_record(["panel", "series", "x_quantity", "x", "y_quantity", "y"])
        .map_err(e)?;
    for p in panels {
        for c in p.curves.iter().filter(|c| c.in_csv) {
            for &(x, y) in &c.points {
                w.write_record([
                    p.id.as_str(),
                    c.label.as_str(),
                    p.x_quantity.as_str(),
                    &format!("{x:?}"),
                    p.y_quantity.as_str(),
                    &format!("{y:?}"),
                ])
                .map_err(e)?;
            }
        }
    }
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

/// A figure from its panels.
pub fn figure(
    stem: &str,
    title: &str,
    size: (u32, u32),
    grid: (usize, usize),
    panels: &[Panel],
) -> Result<Figure, String> {
    Ok(Figure {
        stem: stem.into(),
        title: title.into(),
        svg: render(title, size, grid, panels)?,
        csv: csv(panels)?,
    })
}

/// The files of `fig` in `dir` (SVG, CSV, and PNG when asked), rendered in memory:
/// nothing is written here.
pub fn files(fig: &Figure, dir: &Path, with_png: bool) -> Result<Vec<(PathBuf, Vec<u8>)>, String> {
    let mut out = vec![
        (
            dir.join(format!("{}.svg", fig.stem)),
            fig.svg.clone().into_bytes(),
        ),
        (
            dir.join(format!("{}.csv", fig.stem)),
            fig.csv.clone().into_bytes(),
        ),
    ];
    if with_png {
        out.push((
            dir.join(format!("{}.png", fig.stem)),
            png::render(&fig.svg)?,
        ));
    }
    Ok(out)
}

/// The bytes of a `--plot` file at `path`: `svg` rendered to PNG where the file name ends
/// in `.png` (any case), else the SVG itself.
pub fn image_at(path: &Path, svg: &str) -> Result<Vec<u8>, String> {
    if is_png(path) {
        png::render(svg)
    } else {
        Ok(svg.as_bytes().to_vec())
    }
}

/// Whether `path` names a PNG file (its extension, any case).
pub fn is_png(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
}

/// A short name for a case: its file stem.
pub fn case_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into())
}

/// A short description of solver options for titles and legends, e.g.
/// `galerkin E, N auto` or `fixed T, N = 5`.
pub fn method_label(o: &gearhbm_core::hbm::SolverOptions) -> String {
    use gearhbm_core::hbm::{Method, Order, Variant};
    let n = match o.order {
        Order::Given(n) => format!("N = {n}"),
        Order::Auto { .. } => "N auto".into(),
    };
    let v = match o.variant {
        Variant::Exact => "E",
        Variant::Truncated => "T",
    };
    match o.method {
        Method::Fixed | Method::Galerkin => format!("{} {v}, {n}", o.method.name()),
        Method::Collocation => format!("collocation, {n}"),
        Method::Time => "time reference".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_file_is_png_by_its_extension_in_any_case() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4"><rect width="4" height="4"/></svg>"#;
        for name in ["a.png", "a.PNG", "dir.svg/a.Png"] {
            let bytes = image_at(Path::new(name), svg).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        }
        for name in ["a.svg", "a.png.svg", "a"] {
            assert_eq!(
                image_at(Path::new(name), svg).unwrap(),
                svg.as_bytes(),
                "{name}"
            );
        }
    }
}
