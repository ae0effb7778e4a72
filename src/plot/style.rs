//! The look shared by every figure: sizes, fonts, colours, line and marker kinds, and one
//! panel renderer (axes, grid, legend, vertical marks) that every figure draws with.
//!
//! Data stay in SI units in the [`Curve`]s (they are what the CSV beside the figure
//! holds); a [`Panel`] multiplies by its display factors (`x_unit`, `y_unit`) when it draws,
//! so the axes can read µm, N/µm or ms.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Size of a one-panel figure, px.
pub const SIZE: (u32, u32) = (960, 600);
/// Size of a two-panel figure (side by side), px.
pub const SIZE_WIDE: (u32, u32) = (1400, 600);
/// Size of a 2×2 figure, px.
pub const SIZE_GRID: (u32, u32) = (1400, 1000);

/// The SVG font family; the PNG renderer maps it to the bundled DejaVu Sans.
pub const FONT: &str = "sans-serif";
pub const FIGURE_TITLE: u32 = 24;
pub const TITLE: u32 = 20;
pub const AXIS_LABEL: u32 = 17;
pub const TICKS: u32 = 14;
pub const LEGEND: u32 = 15;
pub const MARK_LABEL: u32 = 13;

pub const BLUE: RGBColor = RGBColor(0x1f, 0x5f, 0xb4);
pub const RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);
pub const GREEN: RGBColor = RGBColor(0x2c, 0x8c, 0x2c);
pub const BLACK: RGBColor = RGBColor(0x20, 0x20, 0x20);
pub const ORANGE: RGBColor = RGBColor(0xe0, 0x70, 0x0a);
pub const PURPLE: RGBColor = RGBColor(0x80, 0x4d, 0xb0);
pub const GREY: RGBColor = RGBColor(0x80, 0x80, 0x80);
pub const BROWN: RGBColor = RGBColor(0x8c, 0x56, 0x4b);

/// Colours for series `0, 1, 2, …` (mesh orders, pairs).
pub const PALETTE: [RGBColor; 6] = [BLUE, RED, GREEN, ORANGE, PURPLE, BROWN];

/// How a line is stroked. Plotters has no dash pattern for SVG polylines, so dashed
/// curves get `stroke-dasharray` afterwards ([`dash`]): the curve's colour must then be
/// unique to its stroke within the figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    Dashed,
    DashDot,
    Dotted,
}

impl Stroke {
    fn dasharray(self) -> Option<&'static str> {
        match self {
            Stroke::Solid => None,
            Stroke::Dashed => Some("9,5"),
            Stroke::DashDot => Some("10,4,2,4"),
            Stroke::Dotted => Some("2,4"),
        }
    }
}

/// Marker shapes (hollow, so coinciding markers of two series stay visible).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Triangle,
    Square,
    Cross,
}

/// Line, markers, or both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Line(Stroke),
    Markers(Marker),
}

/// One series: SI data, a colour and a kind.
#[derive(Clone, Debug)]
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub kind: Kind,
    pub width: u32,
    /// Listed in the legend (a series sharing another's style may be left out).
    pub listed: bool,
    /// Written to the CSV (false for a line that only joins another curve's markers).
    pub in_csv: bool,
    /// For a line: a marker drawn on its legend entry too (one entry for a line and the
    /// markers of the same series).
    pub legend_marker: Option<Marker>,
    /// Legend text instead of `label` (which names the series in the CSV).
    pub legend_text: Option<String>,
    /// Drawn (false for the data behind a [`Band`], which the CSV holds).
    pub drawn: bool,
}

impl Curve {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Curve {
            label: label.into(),
            points,
            color,
            kind: Kind::Line(Stroke::Solid),
            width: 2,
            listed: true,
            in_csv: true,
            legend_marker: None,
            legend_text: None,
            drawn: true,
        }
    }

    pub fn stroked(mut self, s: Stroke) -> Self {
        self.kind = Kind::Line(s);
        self
    }

    pub fn markers(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        m: Marker,
    ) -> Self {
        Curve {
            label: label.into(),
            points,
            color,
            kind: Kind::Markers(m),
            width: 2,
            listed: true,
            in_csv: true,
            legend_marker: None,
            legend_text: None,
            drawn: true,
        }
    }

    pub fn unlisted(mut self) -> Self {
        self.listed = false;
        self
    }

    /// Drawn, neither listed nor written: a line joining another curve's markers.
    pub fn joining(mut self) -> Self {
        self.listed = false;
        self.in_csv = false;
        self
    }

    /// Written to the CSV, neither drawn nor listed: the data a [`Band`] is drawn from.
    pub fn data_only(mut self) -> Self {
        self.listed = false;
        self.drawn = false;
        self
    }

    /// Shows `m` on the legend entry of this line as well, with the legend text `text`
    /// (the CSV keeps the label).
    pub fn with_legend(mut self, m: Marker, text: impl Into<String>) -> Self {
        self.legend_marker = Some(m);
        self.legend_text = Some(text.into());
        self
    }

    pub fn width(mut self, w: u32) -> Self {
        self.width = w;
        self
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegendAt {
    UpperRight,
    UpperLeft,
    LowerLeft,
    LowerRight,
    UpperMiddle,
    LowerMiddle,
}

/// A vertical line at `x` (SI) with a short label near the top; an empty label draws a
/// fainter, unlabelled line (secondary marks that would crowd the labels).
#[derive(Clone, Debug)]
pub struct Mark {
    pub x: f64,
    pub label: String,
}

/// A shaded range of x (SI) from the bottom to the top of the plotting area, under
/// everything else; a non-empty label gets a legend entry (a filled square).
#[derive(Clone, Debug)]
pub struct Band {
    pub from: f64,
    pub to: f64,
    pub color: RGBColor,
    pub label: String,
}

/// Colour of unlabelled marks.
const FAINT: RGBColor = RGBColor(215, 215, 215);

/// A second x axis on top: `top = x × factor` (e.g. mesh frequency from speed).
#[derive(Clone, Debug)]
pub struct TopAxis {
    pub factor: f64,
    pub label: String,
}

/// One chart: its curves and how to draw them.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Short id used in the CSV (`a`, `b`, …).
    pub id: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// CSV column meaning of x and y (SI), e.g. `speed_rpm`, `amplitude_m`.
    pub x_quantity: String,
    pub y_quantity: String,
    /// Display factor: axis value = SI value × unit.
    pub x_unit: f64,
    pub y_unit: f64,
    pub x_scale: Scale,
    pub y_scale: Scale,
    /// Axis ranges in display units; `None`: from the data.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub curves: Vec<Curve>,
    pub marks: Vec<Mark>,
    /// Shaded x ranges.
    pub bands: Vec<Band>,
    pub top_axis: Option<TopAxis>,
    pub legend: LegendAt,
    /// Free space above the data (linear y from the data), as a fraction of the data's
    /// span: room for the legend and the mark labels so they cover no curve.
    pub headroom: f64,
    /// Free space below the data, as a fraction of the data's span (of its decades on a
    /// log axis): room for a lower legend.
    pub footroom: f64,
    /// A colour map under the curves.
    pub heat: Option<HeatMap>,
    /// Texts at data positions (SI), drawn over everything.
    pub notes: Vec<Note>,
}

/// Cells coloured by value: cell `(i, j)` is centred at `(x[j], y[i])` (SI, ascending)
/// and spans half-way to its neighbours; `z[i · x.len() + j]` is its value, `colour`
/// maps a value to a colour.
#[derive(Clone, Debug)]
pub struct HeatMap {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub colour: fn(f64) -> RGBColor,
    /// The colour bar right of the plotting area: the value range it shows and its label.
    pub bar: Option<(f64, f64, String)>,
}

/// A text at a data position (SI units), centred there.
#[derive(Clone, Debug)]
pub struct Note {
    pub x: f64,
    pub y: f64,
    pub text: String,
}

impl Panel {
    pub fn new(id: &str, title: impl Into<String>) -> Self {
        Panel {
            id: id.into(),
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            x_quantity: "x".into(),
            y_quantity: "y".into(),
            x_unit: 1.0,
            y_unit: 1.0,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            curves: Vec::new(),
            marks: Vec::new(),
            bands: Vec::new(),
            top_axis: None,
            legend: LegendAt::UpperRight,
            headroom: 0.0,
            footroom: 0.0,
            heat: None,
            notes: Vec::new(),
        }
    }

    pub fn x(mut self, label: &str, quantity: &str, unit: f64) -> Self {
        self.x_label = label.into();
        self.x_quantity = quantity.into();
        self.x_unit = unit;
        self
    }

    pub fn y(mut self, label: &str, quantity: &str, unit: f64) -> Self {
        self.y_label = label.into();
        self.y_quantity = quantity.into();
        self.y_unit = unit;
        self
    }

    /// Displayed points of curve `c`, without those a log axis cannot show.
    fn shown(&self, c: &Curve) -> Vec<(f64, f64)> {
        c.points
            .iter()
            .map(|&(x, y)| (x * self.x_unit, y * self.y_unit))
            .filter(|&(x, y)| {
                x.is_finite()
                    && y.is_finite()
                    && (self.x_scale == Scale::Linear || x > 0.0)
                    && (self.y_scale == Scale::Linear || y > 0.0)
            })
            .collect()
    }

    /// Displayed points of a line, split into pieces at non-finite points (a curve
    /// that is several lines, like a contour, separates them with NaN).
    fn broken(&self, c: &Curve) -> Vec<Vec<(f64, f64)>> {
        let mut out = vec![Vec::new()];
        for &(x, y) in &c.points {
            let (x, y) = (x * self.x_unit, y * self.y_unit);
            let ok = x.is_finite()
                && y.is_finite()
                && (self.x_scale == Scale::Linear || x > 0.0)
                && (self.y_scale == Scale::Linear || y > 0.0);
            match out.last_mut() {
                Some(last) if ok => last.push((x, y)),
                Some(last) if !last.is_empty() => out.push(Vec::new()),
                _ => {}
            }
        }
        out.retain(|l| l.len() > 1);
        out
    }

    fn range(&self, axis: usize) -> (f64, f64) {
        let (given, scale) = if axis == 0 {
            (self.x_range, self.x_scale)
        } else {
            (self.y_range, self.y_scale)
        };
        if let Some(r) = given {
            return r;
        }
        let mut vals: Vec<f64> = self
            .curves
            .iter()
            .flat_map(|c| self.shown(c))
            .map(|p| if axis == 0 { p.0 } else { p.1 })
            .collect();
        if let Some(h) = &self.heat {
            let (c, unit) = if axis == 0 {
                (&h.x, self.x_unit)
            } else {
                (&h.y, self.y_unit)
            };
            let (lo, hi) = cell_edges(c);
            vals.extend([lo * unit, hi * unit]);
        }
        let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(lo.is_finite() && hi.is_finite()) {
            return (if scale == Scale::Log { 0.1 } else { 0.0 }, 1.0);
        }
        match scale {
            Scale::Log => {
                // whole decades, at most 7 of them below the largest value
                let decades = (hi / lo).log10().min(7.0);
                let hi = hi * 10f64.powf(self.headroom * decades);
                let lo = lo / 10f64.powf(self.footroom * decades);
                let top = 10f64.powf((hi.log10() - 1e-9).ceil());
                let bottom = 10f64.powf(lo.log10().floor()).max(top * 1e-7);
                if top > bottom {
                    (bottom, top)
                } else {
                    (bottom / 10.0, top * 10.0)
                }
            }
            Scale::Linear => {
                if axis == 0 {
                    if hi > lo {
                        (lo, hi)
                    } else {
                        (lo - 1.0, hi + 1.0)
                    }
                } else {
                    let pad = 0.06 * (hi - lo).max(hi.abs() * 1e-3).max(1e-300);
                    let lo = if lo >= 0.0 && lo < 0.25 * hi && self.footroom == 0.0 {
                        0.0
                    } else {
                        lo - pad - self.footroom * (hi - lo)
                    };
                    (lo, hi + pad + self.headroom * (hi - lo))
                }
            }
        }
    }
}

/// A number for an axis tick: short, without trailing zeros.
pub fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        let e = a.log10().floor();
        let m = v / 10f64.powf(e);
        if (m.abs() - 1.0).abs() < 1e-9 {
            return format!("{}1e{}", if v < 0.0 { "-" } else { "" }, e);
        }
        return format!("{m:.1}e{e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// 1, 2 or 5 times a power of ten, at least `raw`.
pub fn nice_step(raw: f64) -> f64 {
    if raw.is_nan() || raw <= 0.0 || raw.is_infinite() {
        return 1.0;
    }
    let e = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|k| k * e)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * e)
}

/// A log-axis tick: labelled at 1, 2 and 5 times a power of ten only, so the labels
/// of a dense decade do not run into each other.
pub fn log_tick(v: f64) -> String {
    if v.is_nan() || v <= 0.0 {
        return String::new();
    }
    let m = v / 10f64.powf(v.log10().floor());
    if [1.0, 2.0, 5.0, 10.0]
        .iter()
        .any(|k| (m - k).abs() < 1e-6 * k)
    {
        tick(v)
    } else {
        String::new()
    }
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// Draws `p` into `area`.
///
/// Returns the SVG fragments drawn in floating-point coordinates (the curves' lines and
/// the heat map: plotters rounds every coordinate to a whole pixel, which shows as steps
/// in shallow lines), each with the placeholder text it replaces ([`place`]).
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<Vec<(String, String)>, String> {
    let (x0, x1) = p.range(0);
    let (y0, y1) = p.range(1);
    match (p.x_scale, p.y_scale) {
        (Scale::Linear, Scale::Linear) => draw_in(area, p, x0..x1, y0..y1, (y0, y1)),
        (Scale::Linear, Scale::Log) => draw_in(area, p, x0..x1, (y0..y1).log_scale(), (y0, y1)),
        (Scale::Log, Scale::Linear) => draw_in(area, p, (x0..x1).log_scale(), y0..y1, (y0, y1)),
        (Scale::Log, Scale::Log) => draw_in(
            area,
            p,
            (x0..x1).log_scale(),
            (y0..y1).log_scale(),
            (y0, y1),
        ),
    }
}

fn draw_in<'d, DB, X, Y>(
    area: &'d DrawingArea<DB, Shift>,
    p: &Panel,
    x: X,
    y: Y,
    (ylo, yhi): (f64, f64),
) -> Result<Vec<(String, String)>, String>
where
    DB: DrawingBackend + 'd,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let (xr0, xr1) = p.range(0);
    let mut b = ChartBuilder::on(area);
    if p.top_axis.is_none() {
        b.caption(&p.title, (FONT, TITLE));
    } else {
        // the caption goes above the top axis, drawn below
        let (w, _) = area.dim_in_pixel();
        area.draw(&Text::new(
            p.title.clone(),
            (w as i32 / 2, 8),
            TextStyle::from((FONT, TITLE).into_font()).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            )),
        ))
        .map_err(err)?;
    }
    b.margin(14)
        .margin_right(30)
        .x_label_area_size(52)
        .y_label_area_size(78);
    if p.top_axis.is_some() {
        b.margin_top(96);
    }
    if p.heat.is_some() {
        // room for the colour bar
        b.margin_right(120);
    }
    let mut chart = b.build_cartesian_2d(x, y).map_err(err)?;
    let fmt_x = |v: &f64| match p.x_scale {
        Scale::Log => log_tick(*v),
        Scale::Linear => tick(*v),
    };
    let fmt_y = |v: &f64| match p.y_scale {
        Scale::Log => log_tick(*v),
        Scale::Linear => tick(*v),
    };
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style((FONT, TICKS))
        .axis_desc_style((FONT, AXIS_LABEL))
        .x_label_formatter(&fmt_x)
        .y_label_formatter(&fmt_y)
        .bold_line_style(RGBColor(210, 210, 210))
        .light_line_style(RGBColor(246, 246, 246))
        .draw()
        .map_err(err)?;

    let (ax, ay) = chart.backend_coord(&(xr0, ylo));
    let (bx, by) = chart.backend_coord(&(xr1, yhi));
    let frame = Frame {
        x: (xr0, xr1, p.x_scale),
        y: (ylo, yhi, p.y_scale),
        px: (f64::from(ax), f64::from(bx)),
        py: (f64::from(ay), f64::from(by)),
        clip: format!("clip-{}", p.id),
    };
    let mut fragments = Vec::new();
    let mut placeholder = |what: &str, svg: String| -> Result<(), String> {
        let key = format!("@@{}:{what}:{}@@", p.id, fragments.len());
        area.draw(&Text::new(key.clone(), (0, 0), (FONT, TICKS)))
            .map_err(err)?;
        fragments.push((key, svg));
        Ok(())
    };
    let mut first = frame.clip_def();
    if let Some(h) = &p.heat {
        first.push_str(&frame.heat(h, p.x_unit, p.y_unit));
    }
    for band in &p.bands {
        first.push_str(&frame.band(band, p.x_unit));
        if !band.label.is_empty() {
            let color = band.color;
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(err)?
                .label(band.label.as_str())
                .legend(move |(lx, ly)| {
                    Rectangle::new([(lx + 6, ly - 7), (lx + 22, ly + 7)], color.filled())
                });
        }
    }
    placeholder("frame", first)?;

    // marks first, under the data
    let span = (ylo, yhi);
    let mut i = 0;
    for m in &p.marks {
        let xm = m.x * p.x_unit;
        if !(xm >= xr0 && xm <= xr1) {
            continue;
        }
        let color = if m.label.is_empty() { FAINT } else { GREY };
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(xm, span.0), (xm, span.1)],
                color.stroke_width(1),
            )))
            .map_err(err)?;
        if m.label.is_empty() {
            continue;
        }
        i += 1;
        // labels alternate between two heights so neighbours do not collide
        let yl = match p.y_scale {
            Scale::Log => span.1 / (span.1 / span.0).powf(if i % 2 == 0 { 0.03 } else { 0.08 }),
            Scale::Linear => span.1 - (span.1 - span.0) * if i % 2 == 0 { 0.03 } else { 0.08 },
        };
        chart
            .draw_series(std::iter::once(Text::new(
                m.label.clone(),
                (xm, yl),
                (FONT, MARK_LABEL).into_font().color(&GREY),
            )))
            .map_err(err)?;
    }

    for c in p.curves.iter().filter(|c| c.drawn) {
        let pts = p.shown(c);
        let color = c.color;
        let w = c.width;
        match c.kind {
            Kind::Line(_) => {
                placeholder("line", frame.polylines(&p.broken(c), color, w))?;
                let a = chart
                    .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                    .map_err(err)?;
                if c.listed {
                    let lm = c.legend_marker;
                    a.label(c.legend_text.as_deref().unwrap_or(&c.label))
                        .legend(move |(lx, ly)| {
                            let st = color.stroke_width(w);
                            let line = EmptyElement::at((lx, ly))
                                + PathElement::new(vec![(0, 0), (28, 0)], st);
                            // the marker of the series' points (circles only), or none
                            let (r, ms) = match lm {
                                Some(_) => (6, st),
                                None => (0, WHITE.mix(0.0).stroke_width(0)),
                            };
                            line + Circle::new((14, 0), r, ms)
                        });
                }
            }
            Kind::Markers(m) => {
                let st = color.stroke_width(w);
                let listed = c.listed.then_some(c.label.as_str());
                macro_rules! markers {
                    ($shape:expr) => {{
                        let a = chart
                            .draw_series(pts.iter().map(|&pt| EmptyElement::at(pt) + $shape(st)))
                            .map_err(err)?;
                        if let Some(l) = listed {
                            a.label(l).legend(move |(lx, ly)| {
                                EmptyElement::at((lx + 14, ly)) + $shape(st)
                            });
                        }
                    }};
                }
                match m {
                    Marker::Circle => markers!(|s| Circle::new((0, 0), 7, s)),
                    Marker::Triangle => {
                        markers!(|s: ShapeStyle| TriangleMarker::new((0, 0), 9, s.filled()))
                    }
                    Marker::Square => markers!(|s| Rectangle::new([(-7, -7), (7, 7)], s)),
                    Marker::Cross => markers!(|s| Cross::new((0, 0), 6, s)),
                }
            }
        }
    }

    if !p.notes.is_empty() {
        placeholder("notes", frame.notes(&p.notes, p.x_unit, p.y_unit))?;
    }
    legend(&mut chart, p)?;
    if let Some(t) = &p.top_axis {
        // drawn by hand: a plotters secondary axis repeats the primary labels on top
        let f = t.factor / p.x_unit;
        let (a, b) = (xr0 * f, xr1 * f);
        let step = nice_step((b - a) / 8.0);
        let base = area.get_base_pixel();
        let ytop = yhi;
        let (_, py) = chart.backend_coord(&(xr0, ytop));
        let py = py - base.1;
        let font = (FONT, TICKS).into_font();
        let mut v = (a / step).ceil() * step;
        while v <= b + 1e-9 * step {
            let (px, _) = chart.backend_coord(&(v / f, ytop));
            let px = px - base.0;
            area.draw(&PathElement::new(
                vec![(px, py), (px, py - 5)],
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            area.draw(&Text::new(
                tick(v),
                (px, py - 8),
                TextStyle::from(font.clone()).pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Bottom,
                )),
            ))
            .map_err(err)?;
            v += step;
        }
        let (pl, _) = chart.backend_coord(&(xr0, ytop));
        let (pr, _) = chart.backend_coord(&(xr1, ytop));
        area.draw(&PathElement::new(
            vec![(pl - base.0, py), (pr - base.0, py)],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
        area.draw(&Text::new(
            t.label.clone(),
            ((pl + pr) / 2 - base.0, py - 30),
            TextStyle::from((FONT, AXIS_LABEL).into_font()).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Bottom,
                ),
            ),
        ))
        .map_err(err)?;
    }
    Ok(fragments)
}

fn legend<'a, DB: DrawingBackend + 'a, X: Ranged, Y: Ranged>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    p: &Panel,
) -> Result<(), String> {
    if !p.curves.iter().any(|c| c.listed) && p.bands.iter().all(|b| b.label.is_empty()) {
        // nothing to list: no empty box
        return Ok(());
    }
    let at = match p.legend {
        LegendAt::UpperRight => SeriesLabelPosition::UpperRight,
        LegendAt::UpperLeft => SeriesLabelPosition::UpperLeft,
        LegendAt::LowerLeft => SeriesLabelPosition::LowerLeft,
        LegendAt::LowerRight => SeriesLabelPosition::LowerRight,
        LegendAt::UpperMiddle => SeriesLabelPosition::UpperMiddle,
        LegendAt::LowerMiddle => SeriesLabelPosition::LowerMiddle,
    };
    // with marks, an upper legend starts below their labels
    let at = match (p.legend, p.marks.is_empty()) {
        (LegendAt::UpperRight, false) => {
            let (w, _) = chart.plotting_area().dim_in_pixel();
            let chars = p
                .curves
                .iter()
                .filter(|c| c.listed)
                .map(|c| c.legend_text.as_ref().unwrap_or(&c.label).chars().count())
                .chain(p.bands.iter().map(|b| b.label.chars().count()))
                .max()
                .unwrap_or(0);
            let width = (chars as f64 * 0.6 * f64::from(LEGEND)) as i32 + 60;
            SeriesLabelPosition::Coordinate(w as i32 - width - 12, 56)
        }
        (LegendAt::UpperLeft, false) => SeriesLabelPosition::Coordinate(12, 56),
        _ => at,
    };
    chart
        .configure_series_labels()
        .position(at)
        .margin(12)
        .label_font((FONT, LEGEND))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(170, 170, 170))
        .draw()
        .map_err(err)
}

/// Adds `stroke-dasharray` to the polylines (curves and their legend lines) drawn in the
/// colour of each dashed curve of `panels`.
pub fn dash(svg: &str, panels: &[Panel]) -> String {
    let mut out = svg.to_string();
    for p in panels {
        for c in &p.curves {
            if let Kind::Line(s) = c.kind
                && let Some(d) = s.dasharray()
            {
                let key = format!(
                    "stroke=\"#{:02X}{:02X}{:02X}\"",
                    c.color.0, c.color.1, c.color.2
                );
                out = dash_color(&out, &key, d);
            }
        }
    }
    out
}

fn dash_color(svg: &str, key: &str, pattern: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    for line in svg.split_inclusive('\n') {
        if line.starts_with("<polyline") && line.contains(key) && !line.contains("stroke-dasharray")
        {
            out.push_str(&line.replacen(key, &format!("{key} stroke-dasharray=\"{pattern}\""), 1));
        } else {
            out.push_str(line);
        }
    }
    out
}

/// `c` darkened for the `k`-th overlaid case (`k = 0`: `c` itself), so the strokes of
/// overlaid cases stay distinguishable and their colours unique.
pub fn shade(c: RGBColor, k: usize) -> RGBColor {
    let f = 0.6f64.powi(k as i32);
    let s = |v: u8| (f64::from(v) * f) as u8;
    RGBColor(s(c.0), s(c.1), s(c.2))
}

/// The outer edges of cells centred at ascending `c` (half a spacing beyond the ends).
fn cell_edges(c: &[f64]) -> (f64, f64) {
    match c {
        [] => (0.0, 1.0),
        [one] => (one - 0.5, one + 0.5),
        [a, b, ..] => {
            let n = c.len();
            (a - 0.5 * (b - a), c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]))
        }
    }
}

/// Edges between cells centred at ascending `c`: `c.len() + 1` values.
fn edges(c: &[f64]) -> Vec<f64> {
    let (lo, hi) = cell_edges(c);
    let mut e = vec![lo];
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(hi);
    e
}

/// The plotting area of one panel in backend pixels, for drawing in floating point.
struct Frame {
    x: (f64, f64, Scale),
    y: (f64, f64, Scale),
    px: (f64, f64),
    py: (f64, f64),
    clip: String,
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

impl Frame {
    fn logic(v: f64, (lo, hi, scale): (f64, f64, Scale)) -> f64 {
        match scale {
            Scale::Linear => (v - lo) / (hi - lo),
            Scale::Log => (v.ln() - lo.ln()) / (hi.ln() - lo.ln()),
        }
    }

    /// Backend pixel of a displayed point (the same affine map plotters uses, unrounded).
    fn pixel(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.px.0 + (self.px.1 - self.px.0) * Self::logic(x, self.x),
            self.py.0 + (self.py.1 - self.py.0) * Self::logic(y, self.y),
        )
    }

    fn clip_def(&self) -> String {
        let (x0, x1) = (self.px.0.min(self.px.1), self.px.0.max(self.px.1));
        let (y0, y1) = (self.py.0.min(self.py.1), self.py.0.max(self.py.1));
        format!(
            "<defs><clipPath id=\"{}\"><rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
            self.clip,
            x1 - x0 + 1.0,
            y1 - y0 + 1.0
        )
    }

    /// One `<polyline>` line per piece.
    fn polylines(&self, pieces: &[Vec<(f64, f64)>], color: RGBColor, width: u32) -> String {
        let mut out = String::new();
        for piece in pieces {
            let pts: Vec<String> = piece
                .iter()
                .map(|&(x, y)| {
                    let (a, b) = self.pixel(x, y);
                    format!("{a:.2},{b:.2}")
                })
                .collect();
            out.push_str(&format!(
                "<polyline fill=\"none\" opacity=\"1\" stroke=\"{}\" stroke-width=\"{width}\" stroke-linejoin=\"round\" clip-path=\"url(#{})\" points=\"{}\"/>\n",
                hex(color),
                self.clip,
                pts.join(" ")
            ));
        }
        out
    }

    /// The cells of `h` (runs of one colour along x merged) and its colour bar to the
    /// right of the plotting area.
    fn heat(&self, h: &HeatMap, xu: f64, yu: f64) -> String {
        let xe: Vec<f64> = edges(&h.x).iter().map(|v| v * xu).collect();
        let ye: Vec<f64> = edges(&h.y).iter().map(|v| v * yu).collect();
        let nx = h.x.len();
        let mut out = String::from("<g shape-rendering=\"crispEdges\">\n");
        for i in 0..h.y.len() {
            let mut j = 0;
            while j < nx {
                let c = (h.colour)(h.z[i * nx + j]);
                let mut k = j + 1;
                while k < nx && (h.colour)(h.z[i * nx + k]) == c {
                    k += 1;
                }
                let (x0, y0) = self.pixel(xe[j], ye[i]);
                let (x1, y1) = self.pixel(xe[k], ye[i + 1]);
                out.push_str(&format!(
                    "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\" clip-path=\"url(#{})\"/>\n",
                    x0.min(x1),
                    y0.min(y1),
                    (x1 - x0).abs(),
                    (y1 - y0).abs(),
                    hex(c),
                    self.clip
                ));
                j = k;
            }
        }
        if let Some((lo, hi, label)) = &h.bar {
            let x = self.px.0.max(self.px.1) + 22.0;
            let (top, bottom) = (self.py.0.min(self.py.1), self.py.0.max(self.py.1));
            let n = 96;
            for k in 0..n {
                let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
                let v = lo + (hi - lo) * (a + b) / 2.0;
                let y1 = bottom - (bottom - top) * a;
                let y0 = bottom - (bottom - top) * b;
                out.push_str(&format!(
                    "<rect x=\"{x:.2}\" y=\"{y0:.2}\" width=\"18\" height=\"{:.2}\" fill=\"{}\"/>\n",
                    y1 - y0,
                    hex((h.colour)(v))
                ));
            }
            out.push_str("</g>\n");
            out.push_str(&format!(
                "<rect x=\"{x:.2}\" y=\"{top:.2}\" width=\"18\" height=\"{:.2}\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n",
                bottom - top
            ));
            let step = nice_step((hi - lo) / 6.0);
            let mut v = (lo / step).ceil() * step;
            while v <= hi + 1e-9 * step {
                let y = bottom - (bottom - top) * (v - lo) / (hi - lo);
                out.push_str(&format!(
                    "<line x1=\"{:.2}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\" stroke=\"#000000\" stroke-width=\"1\"/>\n<text x=\"{:.2}\" y=\"{y:.2}\" dy=\"0.35em\" font-family=\"{FONT}\" font-size=\"{TICKS}\" fill=\"#000000\">{}</text>\n",
                    x + 18.0,
                    x + 23.0,
                    x + 26.0,
                    tick(v)
                ));
                v += step;
            }
            let (cx, cy) = (x + 80.0, 0.5 * (top + bottom));
            out.push_str(&format!(
                "<text x=\"{cx:.2}\" y=\"{cy:.2}\" text-anchor=\"middle\" font-family=\"{FONT}\" font-size=\"{AXIS_LABEL}\" fill=\"#000000\" transform=\"rotate(-90 {cx:.2} {cy:.2})\">{}</text>\n",
                escape(label)
            ));
        } else {
            out.push_str("</g>\n");
        }
        out
    }

    /// The rectangle of `b` over the plotting area's height, clipped to it.
    fn band(&self, b: &Band, xu: f64) -> String {
        let (x0, _) = self.pixel(b.from * xu, self.y.0);
        let (x1, _) = self.pixel(b.to * xu, self.y.0);
        let (y0, y1) = (self.py.0.min(self.py.1), self.py.0.max(self.py.1));
        format!(
            "<rect x=\"{:.2}\" y=\"{y0:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\" clip-path=\"url(#{})\"/>\n",
            x0.min(x1),
            (x1 - x0).abs(),
            y1 - y0,
            hex(b.color),
            self.clip
        )
    }

    fn notes(&self, notes: &[Note], xu: f64, yu: f64) -> String {
        let mut out = String::new();
        for n in notes {
            let (x, y) = self.pixel(n.x * xu, n.y * yu);
            out.push_str(&format!(
                "<text x=\"{x:.2}\" y=\"{y:.2}\" dy=\"0.35em\" text-anchor=\"middle\" font-family=\"{FONT}\" font-size=\"{LEGEND}\" fill=\"#000000\" stroke=\"#FFFFFF\" stroke-width=\"3\" paint-order=\"stroke\">{}</text>\n",
                escape(&n.text)
            ));
        }
        out
    }
}

/// `s` with the characters XML gives a meaning escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Replaces each placeholder text element of `svg` by its fragment.
pub fn place(svg: &str, fragments: &[(String, String)]) -> String {
    let mut out = svg.to_string();
    for (key, frag) in fragments {
        let Some(at) = out.find(key.as_str()) else {
            continue;
        };
        let start = out[..at].rfind("<text").unwrap_or(at);
        let end = out[at..]
            .find("</text>")
            .map_or(at + key.len(), |e| at + e + "</text>".len());
        let end = if out[end..].starts_with('\n') {
            end + 1
        } else {
            end
        };
        out.replace_range(start..end, frag);
    }
    out
}
