//! The flutter panel, drawn in place of the determinant chart (`f`): the p-k branches of the
//! current model against speed, damping g above (V-g, with the zero-damping line) and
//! frequency below (V-f), the flutter point marked `F` with its speed and the divergence
//! speed `D` where it is computed (cantilever case). Every branch carries its number along
//! its curve, so the branches are told apart without colour and in `--ascii`. The analysis
//! comes from the background worker: until the current one arrives the previous one is
//! drawn, its title marked "updating". Also the status bar's flutter text ([`status_text`]).

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::Span;
use ratatui::widgets::canvas::{Canvas, Context, Line as CLine};
use ratatui::widgets::{Paragraph, Wrap};

use super::Theme;
use crate::flutter::{Branch, FlutterAnalysis, InstabilityKind};
use crate::tui::app::App;
use crate::tui::format::freq;
use crate::units::hz;

/// Elastic branches drawn (after the rigid ones), more when the flutter branch is higher: the
/// higher branches are far above in frequency and would flatten the V-f chart.
const ELASTIC_SHOWN: usize = 4;
/// The damping axis is cut at ±this (a heavily damped branch leaves the chart at the edge).
const G_CLIP: f64 = 1.0;
/// Width of the y-axis labels.
const YLAB: u16 = 6;

/// The speed unit of a model's `units` label, when it names one: `SI (m, kg, s)` → `m/s`,
/// `in-lb-s` → `in/s`, `ft-slug-s` → `ft/s`, `mm-t-s` → `mm/s`; `None` otherwise (e.g.
/// `nondimensional`).
pub fn speed_unit(units: &str) -> Option<&'static str> {
    let u = units.to_ascii_lowercase();
    let words: Vec<&str> = u
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .collect();
    let has = |w: &str| words.contains(&w);
    if has("mm") {
        Some("mm/s")
    } else if has("si") || has("m") {
        Some("m/s")
    } else if has("in") || has("inch") {
        Some("in/s")
    } else if has("ft") || has("feet") {
        Some("ft/s")
    } else {
        None
    }
}

/// A speed with 4 significant figures where it has them ("137.3", "12340").
fn speed(v: f64) -> String {
    let decimals = match v.abs() {
        a if a >= 1000.0 => 0,
        a if a >= 100.0 => 1,
        a if a >= 10.0 => 2,
        _ => 3,
    };
    format!("{v:.decimals$}")
}

/// `137.3 m/s`, or just the number when the units are not known.
fn with_unit(v: f64, unit: Option<&str>) -> String {
    match unit {
        Some(u) => format!("{} {u}", speed(v)),
        None => speed(v),
    }
}

/// The status bar's flutter text for a model with aero data: `flutter 137.3 m/s (+2.1%)`
/// against the baseline's, `no flutter below 300 m/s`, or why there is no analysis; ` ~` at
/// the end while the current analysis is being computed (the previous one's text is shown).
/// `None` without aero data or before the first analysis has arrived.
pub fn status_text(app: &App) -> Option<String> {
    let (result, current) = app.flutter()?;
    let stale = if current { "" } else { " ~" };
    let text = match result {
        Err(_) => "flutter: no analysis".to_string(),
        Ok(a) => {
            let unit = speed_unit(&a.units);
            let first = a.instabilities.first();
            match (first, a.flutter) {
                // The first instability is not flutter (a static one, or divergence first):
                // it is what the status says.
                (Some(i), _) if i.kind != InstabilityKind::Flutter || i.unstable_from_rest => {
                    if i.unstable_from_rest {
                        format!("{} unstable from rest ({})", i.kind.as_str(), i.branch_name)
                    } else {
                        format!("{} {}", i.kind.as_str(), with_unit(i.speed, unit))
                    }
                }
                (_, Some(p)) => {
                    let delta = match app.baseline_flutter() {
                        Some(Some(b)) if b > 0.0 => {
                            // A change that rounds to zero is +0.0 %, whatever its sign.
                            let d = (p.speed - b) / b * 100.0;
                            let d = if d.abs() < 0.05 { 0.0 } else { d };
                            format!(" ({d:+.1}%)")
                        }
                        Some(None) => " (baseline: none)".to_string(),
                        _ => String::new(),
                    };
                    format!("flutter {}{delta}", with_unit(p.speed, unit))
                }
                _ => {
                    let vmax = a.speeds.last().copied().unwrap_or(0.0);
                    format!("no flutter below {}", with_unit(vmax, unit))
                }
            }
        }
    };
    Some(format!("{text}{stale}"))
}

/// The colour of branch `i` (every branch also carries its number).
fn branch_color(color: bool, i: usize) -> Color {
    const PALETTE: [Color; 6] = [
        Color::Cyan,
        Color::Magenta,
        Color::Green,
        Color::Yellow,
        Color::Blue,
        Color::Red,
    ];
    if color {
        PALETTE[i % PALETTE.len()]
    } else {
        Color::Reset
    }
}

/// The branches drawn: the rigid ones, then [`ELASTIC_SHOWN`] elastic ones, or up to the
/// flutter branch.
fn shown(a: &FlutterAnalysis) -> usize {
    let rigid = a.branches.iter().filter(|b| b.rigid).count();
    let upto = a.flutter.map_or(0, |p| p.index + 1);
    (rigid + ELASTIC_SHOWN).max(upto).min(a.branches.len())
}

/// One curve of a chart: (speed, value) pieces, broken where the value is undefined or not
/// finite.
type Pieces = Vec<Vec<(f64, f64)>>;

fn pieces(speeds: &[f64], values: impl Iterator<Item = Option<f64>>) -> Pieces {
    let mut out: Pieces = Vec::new();
    let mut cur = Vec::new();
    for (&v, y) in speeds.iter().zip(values) {
        match y {
            Some(y) if y.is_finite() && v.is_finite() => cur.push((v, y)),
            _ => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The part of the segment inside `lo ≤ y ≤ hi`, if any.
fn clip(a: (f64, f64), b: (f64, f64), lo: f64, hi: f64) -> Option<((f64, f64), (f64, f64))> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let dy = b.1 - a.1;
    for (p, q) in [(-dy, a.1 - lo), (dy, hi - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * dy);
    Some((at(t0), at(t1)))
}

/// `value` rounded up to a multiple of a round step (0.05, 0.1, 0.5, 1, 5, 10, ...).
fn nice_up(value: f64) -> f64 {
    if !(value.is_finite() && value > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(value.log10().floor());
    let step = if value / p > 5.0 { p } else { p / 2.0 };
    ((value / step) - 1e-9).ceil() * step
}

/// One chart: its curves (one per branch drawn), its y range, and its y-axis labels.
struct Chart {
    curves: Vec<(usize, Pieces)>,
    lo: f64,
    hi: f64,
    /// The value drawn as a horizontal line (g = 0), if any.
    zero_line: bool,
    /// The structural damping lines `g = g_s` (none without structural damping).
    required: Vec<f64>,
    /// The flutter point on this chart, marked with a glyph.
    point: Option<(f64, f64)>,
    /// The marker labels (`F 137.3`, `D 252.7`) go on this chart's top row.
    labels: bool,
}

impl Chart {
    /// V-g: each branch's `g + g_s`, its damping without the structure's share (just `g`
    /// without structural damping), against the lines `g = g_s` of the branches drawn (zero
    /// without it): the flutter point is where a branch crosses its line.
    fn damping(a: &FlutterAnalysis, n: usize) -> Chart {
        let curves: Vec<(usize, Pieces)> = a.branches[..n]
            .iter()
            .map(|b| {
                let gs = b.structural_damping;
                (
                    b.branch,
                    pieces(&a.speeds, b.damping.iter().map(|g| g.map(|g| g + gs))),
                )
            })
            .collect();
        let mut required: Vec<f64> = a.branches[..n]
            .iter()
            .filter(|b| !b.rigid)
            .map(|b| b.structural_damping)
            .filter(|&g| g != 0.0)
            .collect();
        required.sort_by(f64::total_cmp);
        required.dedup();
        let values = curves.iter().flat_map(|(_, p)| p.iter().flatten());
        let (mut lo, mut hi) = (0.0f64, required.last().copied().unwrap_or(0.0));
        for &(_, g) in values {
            lo = lo.min(g);
            hi = hi.max(g);
        }
        let lo = -nice_up((-lo).clamp(0.05, G_CLIP));
        let hi = nice_up(hi.clamp(0.05, G_CLIP));
        let at = a.flutter.map(|p| {
            a.branches
                .get(p.index)
                .map_or(0.0, |b| b.structural_damping)
        });
        Chart {
            curves,
            lo,
            hi,
            zero_line: true,
            required,
            point: a.flutter.zip(at).map(|(p, g)| (p.speed, g)),
            labels: true,
        }
    }

    fn frequency(a: &FlutterAnalysis, n: usize, rad: bool) -> Chart {
        let to = |f: f64| if rad { f * std::f64::consts::TAU } else { f };
        let curves: Vec<(usize, Pieces)> = a.branches[..n]
            .iter()
            .map(|b: &Branch| {
                (
                    b.branch,
                    pieces(&a.speeds, b.frequency_hz.iter().map(|&f| Some(to(f)))),
                )
            })
            .collect();
        let top = curves
            .iter()
            .flat_map(|(_, p)| p.iter().flatten())
            .fold(0.0f64, |m, &(_, f)| m.max(f));
        Chart {
            curves,
            lo: 0.0,
            hi: nice_up(top * 1.05),
            zero_line: false,
            required: Vec::new(),
            point: a
                .flutter
                .map(|p| (p.speed, if rad { p.omega } else { hz(p.omega) })),
            labels: false,
        }
    }
}

/// Speeds of the vertical markers: the flutter point and divergence.
struct Marks {
    vmax: f64,
    flutter: Option<(f64, String)>,
    divergence: Option<(f64, String)>,
}

/// Where a label must be printed on the canvas to land in the cell the curve's dot at
/// `(x, y)` is drawn in: the canvas rounds dots on its dot grid (`dots` per cell) but floors
/// labels on the cell grid, so the two disagree by a row without this.
struct Snap {
    plot: Rect,
    dots: (f64, f64),
    xmax: f64,
    lo: f64,
    hi: f64,
}

impl Snap {
    fn at(&self, x: f64, y: f64) -> (f64, f64) {
        let (w, h) = (self.plot.width as f64, self.plot.height as f64);
        let range = self.hi - self.lo;
        let dot_x = (x / self.xmax * (w * self.dots.0 - 1.0)).round();
        let dot_y = ((self.hi - y) / range * (h * self.dots.1 - 1.0)).round();
        let (col, row) = ((dot_x / self.dots.0).floor(), (dot_y / self.dots.1).floor());
        let lx = if w > 1.0 {
            (col + 0.5) / (w - 1.0) * self.xmax
        } else {
            x
        };
        let ly = if h > 1.0 {
            self.hi - (row + 0.5) / (h - 1.0) * range
        } else {
            y
        };
        (lx, ly)
    }
}

/// Draw one chart into `plot`, with its branch numbers along the curves and the markers; the
/// marker labels on its top row when the chart has them.
fn draw_chart(f: &mut Frame, plot: Rect, chart: &Chart, marks: &Marks, app: &App, theme: &Theme) {
    let (lo, hi, vmax) = (chart.lo, chart.hi, marks.vmax);
    let cell = vmax / plot.width.max(1) as f64;
    // Branch numbers at staggered columns, a few per curve.
    let spacing = (plot.width as f64 / 3.0).max(8.0) * cell;
    let snap = Snap {
        plot,
        dots: if app.ascii() { (1.0, 1.0) } else { (2.0, 4.0) },
        xmax: vmax,
        lo,
        hi,
    };
    let canvas = Canvas::default()
        .marker(theme.marker())
        .x_bounds([0.0, vmax])
        .y_bounds([lo, hi])
        .paint(|ctx: &mut Context| {
            // In ASCII the lines are drawn afterwards with their own glyphs (`-`, `|`), so that
            // they are not taken for a curve's `*`.
            if !app.ascii() {
                if chart.zero_line {
                    ctx.draw(&CLine::new(0.0, 0.0, vmax, 0.0, theme.marker_color(false)));
                }
                for &g in &chart.required {
                    ctx.draw(&CLine::new(0.0, g, vmax, g, theme.marker_color(true)));
                }
                if let Some((v, _)) = &marks.divergence {
                    ctx.draw(&CLine::new(*v, lo, *v, hi, theme.marker_color(false)));
                }
                if let Some((v, _)) = &marks.flutter {
                    ctx.draw(&CLine::new(*v, lo, *v, hi, theme.marker_color(true)));
                }
                ctx.layer();
            }
            for (i, (_, curve)) in chart.curves.iter().enumerate() {
                let color = branch_color(app.color(), i);
                for piece in curve {
                    for w in piece.windows(2) {
                        if let Some((a, b)) = clip(w[0], w[1], lo, hi) {
                            ctx.draw(&CLine::new(a.0, a.1, b.0, b.1, color));
                        }
                    }
                }
            }
            ctx.layer();
            let n = chart.curves.len().max(1) as f64;
            for (i, (name, curve)) in chart.curves.iter().enumerate() {
                let style = Style::default().fg(branch_color(app.color(), i));
                let label = name.to_string();
                let mut at = spacing * (0.35 + i as f64 / n);
                for piece in curve {
                    for &(v, y) in piece {
                        if v >= at && (lo..=hi).contains(&y) && v < vmax - cell * 2.0 {
                            let (x, y) = snap.at(v, y);
                            ctx.print(x, y, Span::styled(label.clone(), style));
                            at = v + spacing;
                        }
                    }
                }
            }
            if let Some((v, y)) = chart.point
                && (lo..=hi).contains(&y)
            {
                let (x, y) = snap.at(v, y);
                ctx.print(x, y, theme.node_glyph());
            }
            if chart.labels {
                let mut taken_until = 0.0;
                for (v, text) in [&marks.flutter, &marks.divergence].into_iter().flatten() {
                    let w = (text.chars().count() as f64 + 1.0) * cell;
                    // Right of the line where it fits, else left of it.
                    let x = if v + w + cell <= vmax {
                        v + cell
                    } else {
                        v - w
                    };
                    // Where the full label does not fit, its letter alone, right of the line.
                    let (x, text, w) = if x >= taken_until {
                        (x, text.as_str(), w)
                    } else {
                        (v + cell, &text[..1], 2.0 * cell)
                    };
                    if x >= taken_until && x + w <= vmax + cell {
                        let (lx, ly) = snap.at(x.max(0.0), hi);
                        ctx.print(lx, ly, Span::styled(text.to_string(), theme.header()));
                        taken_until = x + w;
                    }
                }
            }
        });
    f.render_widget(canvas, plot);
    if app.ascii() {
        ascii_lines(f, &snap, chart, marks);
    }
}

/// The zero line and the vertical markers in ASCII: `-` and `|` in the cells no curve or label
/// took.
fn ascii_lines(f: &mut Frame, snap: &Snap, chart: &Chart, marks: &Marks) {
    let plot = snap.plot;
    let buf = f.buffer_mut();
    let cell_of = |x: f64, y: f64| {
        let (w, h) = (plot.width as f64, plot.height as f64);
        let col = (x / snap.xmax * (w - 1.0)).round().clamp(0.0, w - 1.0) as u16;
        let row = ((snap.hi - y) / (snap.hi - snap.lo) * (h - 1.0))
            .round()
            .clamp(0.0, h - 1.0) as u16;
        (plot.x + col, plot.y + row)
    };
    let mut put = |x: u16, y: u16, glyph: &str| {
        let c = &mut buf[(x, y)];
        if c.symbol() == " " {
            c.set_symbol(glyph);
        }
    };
    if chart.zero_line {
        let (_, row) = cell_of(0.0, 0.0);
        for x in plot.x..plot.x + plot.width {
            put(x, row, "-");
        }
    }
    for &g in &chart.required {
        let (_, row) = cell_of(0.0, g);
        for x in plot.x..plot.x + plot.width {
            put(x, row, "=");
        }
    }
    for (v, _) in [&marks.flutter, &marks.divergence].into_iter().flatten() {
        let (col, _) = cell_of(*v, 0.0);
        for y in plot.y..plot.y + plot.height {
            put(col, y, "|");
        }
    }
}

/// The y labels of a chart: top, the zero line (or bottom) and bottom.
fn y_labels(f: &mut Frame, ylab: Rect, chart: &Chart, top: &str, unit: &str, theme: &Theme) {
    if ylab.height == 0 {
        return;
    }
    let buf = f.buffer_mut();
    let w = YLAB as usize - 1;
    buf.set_string(ylab.x, ylab.y, format!("{top:>w$}"), theme.dim());
    let last = ylab.y + ylab.height - 1;
    if ylab.height >= 3 {
        buf.set_string(ylab.x, ylab.y + 1, format!("{unit:>w$}"), theme.dim());
    }
    if chart.zero_line {
        let frac = chart.hi / (chart.hi - chart.lo);
        let row = ylab.y + ((ylab.height - 1) as f64 * frac).round() as u16;
        if row > ylab.y + 1 && row < last {
            buf.set_string(ylab.x, row, format!("{:>w$}", "0"), theme.dim());
        }
        if last > ylab.y + 1 {
            let bottom = format!("{:+.2}", chart.lo);
            buf.set_string(ylab.x, last, format!("{bottom:>w$}"), theme.dim());
        }
    } else if last > ylab.y + 1 {
        buf.set_string(ylab.x, last, format!("{:>w$}", "0"), theme.dim());
    }
}

/// The summary line: as much of flutter speed, frequency, reduced frequency, branch and
/// divergence as fits `width`, the most important first.
fn summary(a: &FlutterAnalysis, unit: Option<&str>, rad: bool, width: usize) -> String {
    let vmax = a.speeds.last().copied().unwrap_or(0.0);
    // (priority, text), in display order.
    let mut parts: Vec<(u8, String)> = Vec::new();
    if let Some(i) = a
        .instabilities
        .iter()
        .find(|i| i.kind == InstabilityKind::Static)
    {
        let at = if i.unstable_from_rest {
            "from rest".to_string()
        } else {
            with_unit(i.speed, unit)
        };
        parts.push((0, format!("static {at} ({})", i.branch_name)));
    }
    match a.flutter {
        Some(p) if p.unstable_from_rest => {
            parts.push((0, format!("flutter from rest (branch {})", p.branch)))
        }
        Some(p) => {
            parts.push((0, format!("flutter {}", with_unit(p.speed, unit))));
            let fr = if rad {
                format!("{} rad/s", freq(p.omega))
            } else {
                format!("{} Hz", freq(hz(p.omega)))
            };
            parts.push((1, fr));
            parts.push((3, format!("k {:.3}", p.reduced_frequency)));
            parts.push((4, format!("branch {}", p.branch)));
        }
        None => parts.push((0, format!("no flutter below {}", with_unit(vmax, unit)))),
    }
    if a.branches.iter().all(|b| !b.rigid) {
        parts.push((
            2,
            match a.divergence {
                Some(d) => format!("divergence {}", with_unit(d.speed, unit)),
                None => "no divergence".to_string(),
            },
        ));
    }
    let mut keep = vec![false; parts.len()];
    let mut used = 0usize;
    for prio in 0..=4u8 {
        for (i, (p, t)) in parts.iter().enumerate() {
            let w = t.chars().count() + if used == 0 { 0 } else { 2 };
            if *p == prio && used + w <= width {
                keep[i] = true;
                used += w;
            }
        }
    }
    parts
        .iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|((_, t), _)| t.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The flutter boundary (`F`): the flutter speed `F` and the divergence speed `D` of the model
/// as edited against altitude (km) or, for a model without a known unit system, against the
/// density; a gap where there is none up to `speed_max`.
fn draw_boundary(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let unit = app
        .flutter()
        .and_then(|(r, _)| r.as_ref().ok())
        .and_then(|a| speed_unit(&a.units));
    let Some((result, current)) = app.boundary() else {
        let block = theme.block("Flutter boundary (computing)", false);
        let inner = block.inner(area);
        f.render_widget(block, area);
        f.render_widget(
            Paragraph::new("computing the flutter boundary...").style(theme.dim()),
            inner,
        );
        return;
    };
    let updating = if current { "" } else { " (updating)" };
    let rows = match result {
        Ok(r) => r,
        Err(e) => {
            let block = theme.block(format!("Flutter boundary{updating}"), false);
            let inner = block.inner(area);
            f.render_widget(block, area);
            f.render_widget(
                Paragraph::new(format!("no flutter boundary: {e}"))
                    .style(theme.error())
                    .wrap(Wrap { trim: true }),
                inner,
            );
            return;
        }
    };
    let by_altitude = rows.iter().all(|r| r.altitude_m.is_some());
    let xs: Vec<f64> = rows
        .iter()
        .map(|r| r.altitude_m.map_or(r.density, |h| h / 1000.0))
        .collect();
    let title = if by_altitude {
        format!("Flutter boundary vs altitude{updating}")
    } else {
        format!("Flutter boundary vs density{updating}")
    };
    let block = theme.block(title, false);
    let inner = block.inner(area);
    f.render_widget(block, area);
    if inner.width < 20 || inner.height < 6 || rows.is_empty() {
        return;
    }
    let flutter: Vec<Option<f64>> = rows
        .iter()
        .map(|r| r.flutter.filter(|p| !p.unstable_from_rest).map(|p| p.speed))
        .collect();
    let divergence: Vec<Option<f64>> = rows.iter().map(|r| r.divergence.map(|d| d.speed)).collect();
    let vmax = app
        .model()
        .aero
        .as_ref()
        .map_or(1.0, |a| a.speed_max)
        .max(f64::MIN_POSITIVE);
    let (x0, x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let (x0, x1) = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 0.5, x0 + 0.5)
    };
    let [sum, plotrow, axis] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(2),
        Constraint::Length(1),
    ])
    .areas(inner);
    let first_last = |v: &[Option<f64>]| {
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .zip(v)
            .filter_map(|(&x, s)| s.map(|s| (x, s)))
            .collect();
        pts.first().copied().zip(pts.last().copied())
    };
    let xunit = if by_altitude { "km" } else { "" };
    let text = match first_last(&flutter) {
        Some(((xa, va), (xb, vb))) => format!(
            "F {} at {} {xunit}, {} at {} {xunit}",
            with_unit(va, unit),
            short_x(xa),
            with_unit(vb, unit),
            short_x(xb)
        ),
        None => format!("no flutter below {}", with_unit(vmax, unit)),
    };
    f.render_widget(Paragraph::new(text), sum);
    let [ylab, plot] =
        Layout::horizontal([Constraint::Length(YLAB), Constraint::Min(1)]).areas(plotrow);
    let ascii = app.ascii();
    let canvas = Canvas::default()
        .marker(theme.marker())
        .x_bounds([x0, x1])
        .y_bounds([0.0, vmax])
        .paint(|ctx: &mut Context| {
            for (series, colour) in [
                (&flutter, theme.marker_color(true)),
                (&divergence, theme.marker_color(false)),
            ] {
                for (w, v) in xs.windows(2).zip(series.windows(2)) {
                    if let (Some(a), Some(b)) = (v[0], v[1]) {
                        ctx.draw(&CLine::new(w[0], a, w[1], b, colour));
                    }
                }
            }
            ctx.layer();
            for (series, glyph) in [(&flutter, "F"), (&divergence, "D")] {
                for (&x, v) in xs.iter().zip(series.iter()) {
                    if let Some(v) = v
                        && *v <= vmax
                    {
                        ctx.print(x, *v, Span::styled(glyph, theme.header()));
                    }
                }
            }
        });
    f.render_widget(canvas, plot);
    let buf = f.buffer_mut();
    let w = YLAB as usize - 1;
    buf.set_string(ylab.x, ylab.y, format!("{:>w$}", speed(vmax)), theme.dim());
    if ylab.height >= 3 {
        let u = unit.unwrap_or("V");
        buf.set_string(ylab.x, ylab.y + 1, format!("{u:>w$}"), theme.dim());
    }
    if ylab.height >= 2 {
        buf.set_string(
            ylab.x,
            ylab.y + ylab.height - 1,
            format!("{:>w$}", "0"),
            theme.dim(),
        );
    }
    let axis = Rect::new(plot.x, axis.y, plot.width, 1);
    let left = short_x(x0);
    let right = if by_altitude {
        format!("{} km altitude", short_x(x1))
    } else {
        format!("{} density", short_x(x1))
    };
    buf.set_string(axis.x, axis.y, &left, theme.dim());
    let rx = (axis.x + axis.width).saturating_sub(right.chars().count() as u16);
    buf.set_string(rx, axis.y, &right, theme.dim());
    let legend = if ascii {
        "F flutter D divergence"
    } else {
        "F flutter  D divergence"
    };
    let lx = axis.x + (axis.width.saturating_sub(legend.len() as u16)) / 2;
    if lx >= axis.x + left.len() as u16 + 2 && lx + legend.len() as u16 + 2 <= rx {
        buf.set_string(lx, axis.y, legend, theme.dim());
    }
}

/// An abscissa of the boundary: an altitude in km or a density, to 3 figures.
fn short_x(x: f64) -> String {
    let s = crate::report::sig(x, 3);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    if app.boundary_shown() {
        return draw_boundary(f, area, app, theme);
    }
    let Some((result, current)) = app.flutter() else {
        let block = theme.block("Flutter (computing)", false);
        let inner = block.inner(area);
        f.render_widget(block, area);
        f.render_widget(
            Paragraph::new("computing the flutter analysis...").style(theme.dim()),
            inner,
        );
        return;
    };
    let updating = if current { "" } else { " (updating)" };
    let a = match result {
        Ok(a) => a,
        Err(e) => {
            let block = theme.block(format!("Flutter{updating}"), false);
            let inner = block.inner(area);
            f.render_widget(block, area);
            f.render_widget(
                Paragraph::new(format!("no flutter analysis: {e}"))
                    .style(theme.error())
                    .wrap(Wrap { trim: true }),
                inner,
            );
            return;
        }
    };
    let unit = speed_unit(&a.units);
    let n = shown(a);
    let title = format!("Flutter V-g V-f, br. 1-{n}/{}{updating}", a.branches.len());
    let block = theme.block(title, false);
    let inner = block.inner(area);
    f.render_widget(block, area);
    if inner.width < 20 || inner.height < 7 || n == 0 || a.speeds.is_empty() {
        return;
    }
    let rad = app.show_rad();
    let [sum, charts, axis] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(2),
        Constraint::Length(1),
    ])
    .areas(inner);
    f.render_widget(
        Paragraph::new(summary(a, unit, rad, sum.width as usize)),
        sum,
    );
    let vg_h = charts.height.div_ceil(2);
    let [vg, vf] = Layout::vertical([Constraint::Length(vg_h), Constraint::Min(1)]).areas(charts);
    let vmax = a
        .speeds
        .last()
        .copied()
        .unwrap_or(1.0)
        .max(f64::MIN_POSITIVE);
    let marks = Marks {
        vmax,
        flutter: a
            .flutter
            .filter(|p| p.speed.is_finite() && !p.unstable_from_rest)
            .map(|p| (p.speed, format!("F {}", speed(p.speed)))),
        divergence: a
            .divergence
            .filter(|d| d.speed.is_finite() && d.speed <= vmax)
            .map(|d| (d.speed, format!("D {}", speed(d.speed)))),
    };
    let damping = Chart::damping(a, n);
    let frequency = Chart::frequency(a, n, rad);
    let [gl, gp] = Layout::horizontal([Constraint::Length(YLAB), Constraint::Min(1)]).areas(vg);
    let [fl, fp] = Layout::horizontal([Constraint::Length(YLAB), Constraint::Min(1)]).areas(vf);
    draw_chart(f, gp, &damping, &marks, app, theme);
    draw_chart(f, fp, &frequency, &marks, app, theme);
    let g_label = if damping.required.is_empty() {
        "g"
    } else {
        "g+gs"
    };
    y_labels(
        f,
        gl,
        &damping,
        &format!("{:+.2}", damping.hi),
        g_label,
        theme,
    );
    y_labels(
        f,
        fl,
        &frequency,
        &freq(frequency.hi),
        if rad { "rad/s" } else { "Hz" },
        theme,
    );
    // The speed axis: 0, the middle, the end with the unit.
    let axis = Rect::new(gp.x, axis.y, gp.width, 1);
    let right = format!("{} V", with_unit(vmax, unit));
    let mid = speed(vmax / 2.0);
    let buf = f.buffer_mut();
    buf.set_string(axis.x, axis.y, "0", theme.dim());
    let mx = axis.x + axis.width / 2 - (mid.len() as u16) / 2;
    buf.set_string(mx, axis.y, &mid, theme.dim());
    let rx = (axis.x + axis.width).saturating_sub(right.len() as u16);
    buf.set_string(rx, axis.y, &right, theme.dim());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_units_from_the_label() {
        assert_eq!(speed_unit("SI (m, kg, s)"), Some("m/s"));
        assert_eq!(speed_unit("in-lb-s"), Some("in/s"));
        assert_eq!(speed_unit("ft-slug-s"), Some("ft/s"));
        assert_eq!(speed_unit("mm-t-s"), Some("mm/s"));
        assert_eq!(speed_unit("nondimensional"), None);
        assert_eq!(speed_unit(""), None);
    }

    #[test]
    fn clipping_keeps_the_part_inside() {
        assert_eq!(
            clip((0.0, 0.0), (1.0, 2.0), -1.0, 1.0),
            Some(((0.0, 0.0), (0.5, 1.0)))
        );
        assert_eq!(clip((0.0, 2.0), (1.0, 3.0), -1.0, 1.0), None);
        assert_eq!(
            clip((0.0, 0.5), (1.0, 0.5), -1.0, 1.0),
            Some(((0.0, 0.5), (1.0, 0.5)))
        );
    }

    #[test]
    fn round_axis_ends() {
        assert_eq!(nice_up(0.73), 0.8);
        assert_eq!(nice_up(0.05), 0.05);
        assert_eq!(nice_up(57.0), 60.0);
        assert_eq!(nice_up(f64::NAN), 1.0);
        assert_eq!(speed(137.2573), "137.3");
        assert_eq!(speed(12345.6), "12346");
    }
}
