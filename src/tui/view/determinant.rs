//! The determinant chart: D(ω)/det(M_r) over the sweep on a signed logarithmic scale,
//! `sign(D) · log10(1 + |D|)`, so every zero is visible however large D is elsewhere. Each
//! zero gets a vertical marker and its mode number above it; the selected mode's number is
//! bracketed (and coloured where colour is on).

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::widgets::Paragraph;
use ratatui::widgets::canvas::{Canvas, Line as CLine};

use super::Theme;
use crate::tui::app::App;
use crate::tui::format::freq;

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let unit = if app.show_rad { "rad/s" } else { "Hz" };
    let block = theme.block(
        format!("Determinant D/det(M_r), signed log, vs {unit}"),
        false,
    );
    let inner = block.inner(area);
    f.render_widget(block, area);
    let (Some(sweep), Some(sol)) = (&app.sweep, &app.solution) else {
        return;
    };
    if inner.width < 12 || inner.height < 5 {
        return;
    }
    let scale = if app.show_rad {
        1.0
    } else {
        0.5 / std::f64::consts::PI
    };
    let [top, mid, axis] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(1),
        Constraint::Length(1),
    ])
    .areas(inner);
    let [ylab, plot] = Layout::horizontal([Constraint::Length(6), Constraint::Min(1)]).areas(mid);
    let pts: Vec<(f64, f64)> = sweep
        .omega
        .iter()
        .zip(&sweep.det)
        .map(|(w, d)| (w * scale, d.chart(0.0)))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let xmax = pts.last().map_or(1.0, |p| p.0).max(f64::MIN_POSITIVE);
    let ymax = pts.iter().fold(1.0f64, |m, p| m.max(p.1.abs())).ceil();
    // The k-th zero is the k-th elastic mode.
    let elastic: Vec<usize> = sol
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.rigid)
        .map(|(i, _)| i)
        .collect();
    let zeros: Vec<(f64, usize)> = sweep
        .roots
        .iter()
        .enumerate()
        .map(|(k, w)| (w * scale, elastic.get(k).copied().unwrap_or(usize::MAX)))
        .collect();
    let canvas = Canvas::default()
        .marker(theme.marker())
        .x_bounds([0.0, xmax])
        .y_bounds([-ymax, ymax])
        .paint(|ctx| {
            ctx.draw(&CLine::new(0.0, 0.0, xmax, 0.0, theme.marker_color(false)));
            for &(x, i) in &zeros {
                if i != app.selected {
                    ctx.draw(&CLine::new(x, -ymax, x, ymax, theme.marker_color(false)));
                }
            }
            ctx.layer();
            for w in pts.windows(2) {
                ctx.draw(&CLine::new(w[0].0, w[0].1, w[1].0, w[1].1, theme.curve()));
            }
            ctx.layer();
            for &(x, i) in &zeros {
                if i == app.selected {
                    ctx.draw(&CLine::new(x, -ymax, x, ymax, theme.marker_color(true)));
                }
            }
        });
    f.render_widget(canvas, plot);

    // Mode numbers above their zeros.
    let buf = f.buffer_mut();
    let col_of =
        |x: f64| plot.x + ((x / xmax) * (plot.width.saturating_sub(1)) as f64).round() as u16;
    let mut taken_until = 0u16;
    for &(x, i) in &zeros {
        let Some(m) = sol.modes.get(i) else { continue };
        let label = if i == app.selected {
            format!("[{}]", m.n)
        } else {
            m.n.to_string()
        };
        let w = label.len() as u16;
        let c = col_of(x).saturating_sub(w / 2).max(top.x);
        if c < taken_until || c + w > top.x + top.width {
            continue;
        }
        let style = if i == app.selected {
            theme.header().fg(theme.marker_color(true))
        } else {
            Style::default()
        };
        buf.set_string(c, top.y, &label, style);
        taken_until = c + w + 1;
    }
    // Axis labels: three on each axis.
    let e = ymax as i32;
    let ylabels = [
        (ylab.y, format!("+1e{e}")),
        (ylab.y + ylab.height / 2, "0".to_string()),
        (ylab.y + ylab.height.saturating_sub(1), format!("-1e{e}")),
    ];
    for (y, t) in ylabels {
        buf.set_string(ylab.x, y, format!("{t:>5}"), theme.dim());
    }
    let right = format!("{} {unit}", freq(xmax));
    let mid_label = freq(xmax / 2.0);
    let axis_line = Rect::new(plot.x, axis.y, plot.width, 1);
    f.render_widget(Paragraph::new("0").style(theme.dim()), axis_line);
    let mx = axis_line.x + axis_line.width / 2 - (mid_label.len() as u16) / 2;
    f.buffer_mut()
        .set_string(mx, axis.y, &mid_label, theme.dim());
    let rx = (axis_line.x + axis_line.width).saturating_sub(right.len() as u16);
    f.buffer_mut().set_string(rx, axis.y, &right, theme.dim());
}
