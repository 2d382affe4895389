//! The mode shape chart of the selected mode: bending y(x/L) as a line and twist φ(x/L) as
//! dots, each scaled to its own maximum (the maxima and their ratio are printed), nodes of both
//! curves marked on the axis with their own glyphs, and below the plot the axis of x/L with
//! ticks and a marker at each point mass's station. The legend and the title shorten to fit.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::Paragraph;
use ratatui::widgets::canvas::{Canvas, Context, Line as CLine};

use super::Theme;
use super::theme::Element;
use crate::shapes::{self, Shape};
use crate::tui::app::App;
use crate::tui::format::{eng, freq};

/// Samples along the span.
const POINTS: usize = 121;

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let Some(sol) = app.solution() else {
        f.render_widget(theme.block("Mode shape", false), area);
        return;
    };
    let Some(mode) = sol.modes().get(app.selected()) else {
        f.render_widget(theme.block("Mode shape", false), area);
        return;
    };
    let titles = if mode.rigid {
        vec![
            format!("Mode {} rigid body", mode.n),
            format!("Mode {} rigid", mode.n),
        ]
    } else {
        vec![
            format!(
                "Mode {}: {} Hz, {}",
                mode.n,
                freq(mode.hz()),
                mode.content()
            ),
            format!("Mode {}: {} Hz", mode.n, freq(mode.hz())),
            format!("{} Hz", freq(mode.hz())),
        ]
    };
    let block = theme.block_fit(&titles, area.width, false);
    let inner = block.inner(area);
    f.render_widget(block, area);
    if inner.width < 10 || inner.height < 5 {
        return;
    }
    let s = sol.shape(app.selected(), POINTS);
    let [legend, plot, axis] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(1),
        Constraint::Length(1),
    ])
    .areas(inner);
    let (ymax, pmax) = (max_abs(&s.y), max_abs(&s.phi));
    let masses: Vec<f64> = app.model().point_masses.iter().map(|p| p.x).collect();
    f.render_widget(
        Paragraph::new(legend_text(
            ymax,
            pmax,
            !masses.is_empty(),
            inner.width,
            theme,
        ))
        .style(theme.dim()),
        legend,
    );
    draw_curves(f, plot, &s, ymax, pmax, theme);
    x_axis(f, axis, &masses, theme);
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Both maxima, their ratio, and the glyphs of the twist, the nodes and the point masses: the
/// longest form that fits `width` (the ratio, the unit, the words go first).
fn legend_text(ymax: f64, pmax: f64, masses: bool, width: u16, theme: &Theme) -> String {
    let ratio = if ymax > 0.0 {
        format!("  {}/y {}", theme.phi(), eng(pmax / ymax))
    } else {
        String::new()
    };
    let y = format!("{}y {}", theme.curve_glyph(), eng(ymax));
    let phi = |unit: &str| format!("{}{} {}{unit}", theme.twist_glyph(), theme.phi(), eng(pmax));
    let nodes = |word: &str| format!("{}{}{word}", theme.node_glyph(), theme.twist_node_glyph());
    let mass = |word: &str| {
        if masses {
            format!("  {}{word}", theme.mass_glyph())
        } else {
            String::new()
        }
    };
    let candidates = [
        format!(
            "{y}  {} rad{ratio}  {} nodes{}",
            phi(""),
            nodes(""),
            mass(" mass")
        ),
        format!(
            "{y}  {}{ratio}  {} nodes{}",
            phi(""),
            nodes(""),
            mass(" mass")
        ),
        format!("{y}  {}  {} nodes{}", phi(""), nodes(""), mass(" mass")),
        format!("{y}  {}  {}{}", phi(""), nodes(" node"), mass(" pm")),
        format!("{y} {} {}{}", phi(""), nodes(""), mass("")),
        format!("{y} {}", phi("")),
    ];
    let room = width as usize;
    candidates
        .iter()
        .find(|c| c.chars().count() <= room)
        .unwrap_or(&candidates[candidates.len() - 1])
        .clone()
}

/// The axis of x/L under the plot: ticks at 0, 0.5 and 1 (and 0.25, 0.75 where there is
/// room), and a marker at each point mass's station; a label of 0, 0.5 or 1 that a marker
/// would touch moves beside it (up to 3 columns), one of 0.25 or 0.75 is left out.
fn x_axis(f: &mut Frame, axis: Rect, masses: &[f64], theme: &Theme) {
    let w = axis.width;
    if w < 3 {
        return;
    }
    let col = |x: f64| (x.clamp(0.0, 1.0) * (w - 1) as f64).round() as u16;
    let mut line: Vec<char> = vec![' '; w as usize];
    let mut taken = vec![false; w as usize];
    let glyph: char = theme.mass_glyph().chars().next().unwrap_or('^');
    for &x in masses {
        let c = col(x) as usize;
        line[c] = glyph;
        taken[c] = true;
    }
    // 0, 1 and 0.5 always (moved beside a marker that stands on their place); 0.25 and 0.75
    // where there is room and no marker.
    let mut ticks: Vec<(f64, &str, bool)> =
        vec![(0.0, "0", true), (1.0, "1", true), (0.5, "0.5", true)];
    if w >= 30 {
        ticks.extend([(0.25, "0.25", false), (0.75, "0.75", false)]);
    }
    for (x, label, always) in ticks {
        let n = label.len() as u16;
        let c = col(x);
        // Centred on its tick, inside the axis; else the nearest free place within 3 columns.
        let centred = c.saturating_sub(n / 2).min(w - n) as i32;
        let shifts: &[i32] = if always {
            &[0, 1, -1, 2, -2, 3, -3]
        } else {
            &[0]
        };
        let free = |start: i32| {
            if start < 0 || start + n as i32 > w as i32 {
                return false;
            }
            let (a, b) = (start as usize, start as usize + n as usize);
            let lo = a.saturating_sub(1);
            let hi = (b + 1).min(w as usize);
            !taken[lo..hi].iter().any(|&t| t)
        };
        let Some(start) = shifts.iter().map(|d| centred + d).find(|&s| free(s)) else {
            continue;
        };
        let a = start as usize;
        for (k, ch) in label.chars().enumerate() {
            line[a + k] = ch;
            taken[a + k] = true;
        }
    }
    let text: String = line.into_iter().collect();
    f.render_widget(Paragraph::new(text).style(theme.dim()), axis);
    // The markers stand out of the dim labels.
    for &x in masses {
        f.buffer_mut().set_string(
            axis.x + col(x),
            axis.y,
            theme.mass_glyph(),
            Style::default(),
        );
    }
}

/// The zero line, y as a line and φ as dots (each scaled to its own maximum), and the nodes.
fn draw_curves(f: &mut Frame, plot: Rect, s: &Shape, ymax: f64, pmax: f64, theme: &Theme) {
    let norm = |v: f64, max: f64| if max > 0.0 { v / max } else { 0.0 };
    let nodes = shapes::nodes(&s.x, &s.y);
    let twist_nodes = shapes::nodes(&s.x, &s.phi);
    f.render_widget(
        canvas(
            theme.marker_of(Element::Axis),
            [0.0, 1.0],
            [-1.1, 1.1],
            |ctx: &mut Context| {
                ctx.draw(&CLine::new(0.0, 0.0, 1.0, 0.0, theme.marker_color(false)));
            },
        ),
        plot,
    );
    f.render_widget(
        canvas(
            theme.marker_of(Element::Curve),
            [0.0, 1.0],
            [-1.1, 1.1],
            |ctx: &mut Context| {
                for i in 1..s.x.len() {
                    ctx.draw(&CLine::new(
                        s.x[i - 1],
                        norm(s.y[i - 1], ymax),
                        s.x[i],
                        norm(s.y[i], ymax),
                        theme.curve(),
                    ));
                }
                for i in (0..s.x.len()).step_by(4) {
                    ctx.print(
                        s.x[i],
                        norm(s.phi[i], pmax),
                        Span::styled(
                            theme.twist_glyph(),
                            Style::default().fg(theme.second_curve()),
                        ),
                    );
                }
                for &n in &twist_nodes {
                    ctx.print(n, 0.0, theme.twist_node_glyph());
                }
                for &n in &nodes {
                    ctx.print(n, 0.0, theme.node_glyph());
                }
            },
        ),
        plot,
    );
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
