//! The Stations table: x/L, m, me, Im, EI, GJ with a cell cursor.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::widgets::{Cell, Row, Table, TableState};

use super::Theme;
use crate::model::Station;
use crate::tui::app::{App, Panel};
use crate::tui::format::eng;

/// Width of the panel (borders included).
pub const WIDTH: u16 = 58;

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let focused = app.focus == Panel::Stations;
    let block = theme.block(format!("Stations ({})", app.model.stations.len()), focused);
    let header = Row::new(
        Station::FIELDS
            .iter()
            .map(|h| Cell::from(if *h == "x" { "x/L" } else { h })),
    )
    .style(theme.header());
    let rows = app.model.stations.iter().enumerate().map(|(r, s)| {
        Row::new((0..6).map(|c| {
            let v = s.get(c);
            let text = if c == 0 { format!("{v:.4}") } else { eng(v) };
            let cell = Cell::from(format!("{text:>8}"));
            if focused && r == app.row && c == app.col {
                cell.style(theme.cursor())
            } else {
                cell
            }
        }))
    });
    let widths = [Constraint::Length(8); 6];
    let table = Table::new(rows, widths)
        .header(header)
        .block(block)
        .column_spacing(1);
    let mut state = TableState::default().with_selected(Some(app.row));
    f.render_stateful_widget(table, area, &mut state);
}
