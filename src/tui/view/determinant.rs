//! The determinant chart: D(ω)/det(M_r) over the sweep on a signed logarithmic scale,
//! `sign(D) · log10(1 + |D|)`, so every zero is visible however large D is elsewhere. Each
//! zero gets a vertical marker and its mode number above it; the selected mode's number is
//! bracketed (and coloured where colour is on).

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::widgets::Paragraph;
use ratatui::widgets::canvas::{Canvas, Context, Line as CLine};

use super::Theme;
use super::theme::Element;
use crate::determinant::Sweep;
use crate::solver::Solution;
use crate::tui::app::App;
use crate::tui::format::freq;
use crate::units::hz;

/// The chart in plot coordinates: frequency (Hz or rad/s) against the signed log of D.
struct Chart {
    /// The curve, non-finite points dropped.
    points: Vec<(f64, f64)>,
    xmax: f64,
    /// Symmetric y range, a whole number of decades.
    ymax: f64,
    /// Each zero of D: its x and the index of its mode in the solution (the k-th zero is the
    /// k-th elastic mode; `usize::MAX` for a zero without one).
    zeros: Vec<(f64, usize)>,
}

impl Chart {
    fn new(sweep: &Sweep, sol: &Solution, to_x: impl Fn(f64) -> f64) -> Chart {
        let points: Vec<(f64, f64)> = sweep
            .omega
            .iter()
            .zip(&sweep.det)
            .map(|(&w, d)| (to_x(w), d.chart(0.0)))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let xmax = points.last().map_or(1.0, |p| p.0).max(f64::MIN_POSITIVE);
        let ymax = points.iter().fold(1.0f64, |m, p| m.max(p.1.abs())).ceil();
        let elastic: Vec<usize> = sol
            .modes()
            .iter()
            .enumerate()
            .filter(|(_, m)| !m.rigid)
            .map(|(i, _)| i)
            .collect();
        let zeros = sweep
            .roots
            .iter()
            .enumerate()
            .map(|(k, &w)| (to_x(w), elastic.get(k).copied().unwrap_or(usize::MAX)))
            .collect();
        Chart {
            points,
            xmax,
            ymax,
            zeros,
        }
    }

    /// The zero line, the zero markers, the curve and the selected zero's marker on top, each
    /// a canvas of its own so that each can have its own glyph (`--ascii`).
    fn render(&self, f: &mut Frame, plot: Rect, selected: usize, theme: &Theme) {
        let (xmax, ymax) = (self.xmax, self.ymax);
        f.render_widget(
            canvas(
                theme.marker_of(Element::Axis),
                [0.0, xmax],
                [-ymax, ymax],
                |ctx: &mut Context| {
                    ctx.draw(&CLine::new(0.0, 0.0, xmax, 0.0, theme.marker_color(false)));
                },
            ),
            plot,
        );
        f.render_widget(
            canvas(
                theme.marker_of(Element::Marker),
                [0.0, xmax],
                [-ymax, ymax],
                |ctx: &mut Context| {
                    for &(x, i) in &self.zeros {
                        if i != selected {
                            ctx.draw(&CLine::new(x, -ymax, x, ymax, theme.marker_color(false)));
                        }
                    }
                },
            ),
            plot,
        );
        f.render_widget(
            canvas(
                theme.marker_of(Element::Curve),
                [0.0, xmax],
                [-ymax, ymax],
                |ctx: &mut Context| {
                    for w in self.points.windows(2) {
                        ctx.draw(&CLine::new(w[0].0, w[0].1, w[1].0, w[1].1, theme.curve()));
                    }
                },
            ),
            plot,
        );
        f.render_widget(
            canvas(
                theme.marker_of(Element::Selected),
                [0.0, xmax],
                [-ymax, ymax],
                |ctx: &mut Context| {
                    for &(x, i) in &self.zeros {
                        if i == selected {
                            ctx.draw(&CLine::new(x, -ymax, x, ymax, theme.marker_color(true)));
                        }
                    }
                },
            ),
            plot,
        );
    }
}

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let unit = if app.show_rad() { "rad/s" } else { "Hz" };
    let titles = [
        format!("Determinant D/det(M_r), signed log, vs {unit}"),
        format!("D/det(M_r), signed log, vs {unit}"),
        format!("D/det(M_r) vs {unit}"),
        format!("D vs {unit}"),
    ];
    let block = theme.block_fit(&titles, area.width, false);
    let inner = block.inner(area);
    f.render_widget(block, area);
    let (Some(sweep), Some(sol)) = (app.sweep(), app.solution()) else {
        return;
    };
    if inner.width < 12 || inner.height < 5 {
        return;
    }
    let show_rad = app.show_rad();
    let chart = Chart::new(sweep, sol, |w| if show_rad { w } else { hz(w) });
    let [top, mid, axis] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(1),
        Constraint::Length(1),
    ])
    .areas(inner);
    let [ylab, plot] = Layout::horizontal([Constraint::Length(6), Constraint::Min(1)]).areas(mid);
    chart.render(f, plot, app.selected(), theme);
    mode_numbers(
        f.buffer_mut(),
        &chart,
        sol,
        app.selected(),
        top,
        plot,
        theme,
    );
    y_labels(f.buffer_mut(), ylab, chart.ymax, theme);
    x_labels(
        f,
        Rect::new(plot.x, axis.y, plot.width, 1),
        chart.xmax,
        unit,
        theme,
    );
}

/// Mode numbers above their zeros, left to right, skipping any that would overlap.
fn mode_numbers(
    buf: &mut Buffer,
    chart: &Chart,
    sol: &Solution,
    selected: usize,
    top: Rect,
    plot: Rect,
    theme: &Theme,
) {
    let col_of =
        |x: f64| plot.x + ((x / chart.xmax) * (plot.width.saturating_sub(1)) as f64).round() as u16;
    let mut taken_until = 0u16;
    for &(x, i) in &chart.zeros {
        let Some(m) = sol.modes().get(i) else {
            continue;
        };
        let label = if i == selected {
            format!("[{}]", m.n)
        } else {
            m.n.to_string()
        };
        let w = label.len() as u16;
        let c = col_of(x).saturating_sub(w / 2).max(top.x);
        if c < taken_until || c + w > top.x + top.width {
            continue;
        }
        let style = if i == selected {
            theme.header().fg(theme.marker_color(true))
        } else {
            Style::default()
        };
        buf.set_string(c, top.y, &label, style);
        taken_until = c + w + 1;
    }
}

/// Three labels on the y axis: the top decade, zero, the bottom decade.
fn y_labels(buf: &mut Buffer, ylab: Rect, ymax: f64, theme: &Theme) {
    let e = ymax as i32;
    let labels = [
        (ylab.y, format!("+1e{e}")),
        (ylab.y + ylab.height / 2, "0".to_string()),
        (ylab.y + ylab.height.saturating_sub(1), format!("-1e{e}")),
    ];
    for (y, t) in labels {
        buf.set_string(ylab.x, y, format!("{t:>5}"), theme.dim());
    }
}

/// Three labels on the frequency axis: 0, the middle, the end with its unit.
fn x_labels(f: &mut Frame, axis: Rect, xmax: f64, unit: &str, theme: &Theme) {
    let right = format!("{} {unit}", freq(xmax));
    let mid = freq(xmax / 2.0);
    f.render_widget(Paragraph::new("0").style(theme.dim()), axis);
    let mx = axis.x + axis.width / 2 - (mid.len() as u16) / 2;
    f.buffer_mut().set_string(mx, axis.y, &mid, theme.dim());
    let rx = (axis.x + axis.width).saturating_sub(right.len() as u16);
    f.buffer_mut().set_string(rx, axis.y, &right, theme.dim());
}

/// A canvas over `x × y` drawn with `marker`.
fn canvas<F: Fn(&mut Context)>(
    marker: Marker,
    x: [f64; 2],
    y: [f64; 2],
    paint: F,
) -> Canvas<'static, F> {
    Canvas::default()
        .marker(marker)
        .x_bounds(x)
        .y_bounds(y)
        .paint(paint)
}
