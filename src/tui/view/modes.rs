//! The Modes list: n, Hz, rad/s, bending/torsion content, the estimated error against the
//! finite-element reference and the change from the baseline. Columns drop out, least
//! important first (rad/s, then content, then the estimate), when the panel is narrow. The estimates arrive from
//! the background worker: until the current ones do, the previous ones are shown marked `~`.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Modifier;
use ratatui::widgets::{Cell, Row, Table, TableState};

use super::Theme;
use crate::estimate::Pairing;
use crate::tui::app::{App, Panel};
use crate::tui::format::freq;

/// Width of the estimate column: `~2.1e-10`, `<3e-1`.
const ERR_WIDTH: u16 = 8;

/// The estimate of mode `i` as the panel shows it.
fn err_cell(app: &App, i: usize) -> String {
    let Some((est, current)) = app.estimates() else {
        return "…".into();
    };
    let mark = if current { "" } else { "~" };
    let Ok(e) = est else {
        return format!("{mark}-");
    };
    match e.modes.get(i).copied().flatten() {
        Some(m) => match (m.error, m.pairing) {
            (Some(v), Pairing::AboveReference) => format!("{mark}<{v:.0e}"),
            (Some(v), Pairing::ShapeMismatch { .. }) => format!("{mark}{v:.0e}!"),
            (Some(v), _) => format!("{mark}{v:.1e}"),
            (None, _) => format!("{mark}-"),
        },
        None if !current => "~".into(),
        None => "-".into(),
    }
}

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let focused = app.focus() == Panel::Modes;
    let title = if app.baseline().is_some() {
        "Modes (vs baseline)"
    } else {
        "Modes"
    };
    let block = theme.block(title, focused);
    let Some(sol) = app.solution() else {
        f.render_widget(block, area);
        return;
    };
    let inner = area.width.saturating_sub(2);
    // n, Hz and Δ% always; the estimate from 27 columns, content from 34, rad/s from 43.
    let with_err = inner >= 27;
    let with_content = inner >= 34;
    let with_rad = inner >= 43;
    let mut widths = vec![Constraint::Length(3), Constraint::Length(7)];
    let mut head = vec![" n".to_string(), "     Hz".to_string()];
    if with_rad {
        widths.push(Constraint::Length(8));
        head.push("   rad/s".into());
    }
    if with_content {
        widths.push(Constraint::Length(5));
        head.push("kind".into());
    }
    if with_err {
        widths.push(Constraint::Length(ERR_WIDTH));
        head.push(format!("{:>8}", "err"));
    }
    widths.push(Constraint::Length(7));
    head.push(format!("{:>7}", theme.delta()));
    let rows = sol.modes().iter().enumerate().map(|(i, m)| {
        let sel = i == app.selected();
        let mut cells = vec![
            Cell::from(format!("{}{:>2}", if sel { ">" } else { " " }, m.n)),
            Cell::from(format!("{:>7}", freq(m.hz()))),
        ];
        if with_rad {
            cells.push(Cell::from(format!("{:>8}", freq(m.omega))));
        }
        if with_content {
            let c = if m.rigid {
                "rigid".to_string()
            } else {
                let (tag, share) = if m.bending_fraction >= 0.5 {
                    ("B", m.bending_fraction)
                } else {
                    ("T", 1.0 - m.bending_fraction)
                };
                format!("{tag}{:>3.0}%", 100.0 * share)
            };
            cells.push(Cell::from(c));
        }
        if with_err {
            let err = if m.rigid {
                "-".to_string()
            } else {
                err_cell(app, i)
            };
            cells.push(Cell::from(format!("{err:>8}")));
        }
        let delta = match app.baseline().and_then(|b| b.get(i)) {
            Some(&b0) if b0 > 0.0 && !m.rigid => format!("{:>+6.2}%", 100.0 * (m.hz() - b0) / b0),
            Some(_) if m.rigid => "      -".into(),
            _ => String::new(),
        };
        cells.push(Cell::from(format!("{delta:>7}")));
        let row = Row::new(cells);
        if sel && focused {
            row.style(theme.cursor())
        } else if sel {
            row.style(ratatui::style::Style::default().add_modifier(Modifier::BOLD))
        } else {
            row
        }
    });
    let table = Table::new(rows, widths)
        .header(Row::new(head).style(theme.header()))
        .block(block)
        .column_spacing(1);
    let mut state = TableState::default().with_selected(Some(app.selected()));
    f.render_stateful_widget(table, area, &mut state);
}
