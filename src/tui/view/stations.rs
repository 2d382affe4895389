//! The Stations table: x/L, m, me, Im, EI, GJ with a cell cursor.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::widgets::{Cell, Row, Table, TableState};

use super::Theme;
use crate::model::Station;
use crate::tui::app::{App, Panel};
use crate::tui::format::eng_fit;

/// Width of the panel (borders included).
pub const WIDTH: u16 = 58;

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let focused = app.focus == Panel::Stations;
    let block = theme.block(format!("Stations ({})", app.model.stations.len()), focused);
    let header = Row::new(Station::FIELDS.iter().enumerate().map(|(i, h)| {
        Cell::from(if i == 0 {
            "   x/L".to_string()
        } else {
            format!("{h:>9}")
        })
    }))
    .style(theme.header());
    let rows = app.model.stations.iter().enumerate().map(|(r, s)| {
        Row::new((0..6).map(|c| {
            let v = s.get(c);
            let cell = Cell::from(if c == 0 {
                format!("{v:>6.4}")
            } else {
                format!("{:>9}", eng_fit(v, 9))
            });
            if focused && r == app.row && c == app.col {
                cell.style(theme.cursor())
            } else {
                cell
            }
        }))
    });
    let widths = [
        Constraint::Length(6),
        Constraint::Length(9),
        Constraint::Length(9),
        Constraint::Length(9),
        Constraint::Length(9),
        Constraint::Length(9),
    ];
    let table = Table::new(rows, widths)
        .header(header)
        .block(block)
        .column_spacing(1);
    let mut state = TableState::default().with_selected(Some(app.row));
    f.render_stateful_widget(table, area, &mut state);
}
