//! The Airplane panel: semispan, sweep, fuselage, spring, then each point mass's x/L, mass,
//! me and Im, every value editable; units beside the values when the panel is wide enough and
//! the model's system is known. `i` adds a point mass and `d` deletes the one under the
//! cursor while this panel has the focus.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::widgets::{Cell, Paragraph, Row, Table, TableState};

use super::Theme;
use super::units::{System, spelled};
use crate::tui::action::Action;
use crate::tui::app::{App, Panel, fields};
use crate::tui::format::eng_fit;
use crate::tui::keymap::{self, Mode};

/// Width of the panel in the wide layout (borders included).
pub const WIDTH: u16 = 26;
const LABEL_W: u16 = 13;
const VALUE_W: u16 = 9;

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let focused = app.focus() == Panel::Airplane;
    let model = app.model();
    let n_pm = model.point_masses.len();
    let title = match n_pm {
        0 => "Airplane".to_string(),
        1 => "Airplane (1 mass)".to_string(),
        n => format!("Airplane ({n} masses)"),
    };
    let block = theme.block(title, focused);
    let inner = block.inner(area);
    f.render_widget(block, area);
    let system = System::of(&model.units);
    let fields = fields::airplane_fields(model);
    let units: Vec<String> = fields
        .iter()
        .map(|&fl| {
            system
                .and_then(|s| s.field(fl))
                .map(|u| spelled(u, theme.ascii()))
                .unwrap_or_default()
        })
        .collect();
    let unit_w = units.iter().map(|u| u.chars().count()).max().unwrap_or(0) as u16;
    let with_units = unit_w > 0 && inner.width >= LABEL_W + 1 + VALUE_W + 1 + unit_w;
    let rows = fields.iter().enumerate().map(|(i, &field)| {
        let value = Cell::from(format!("{:>9}", eng_fit(app.value_of(field), 9)));
        let value = if focused && i == app.air_row() {
            value.style(theme.cursor())
        } else {
            value
        };
        let mut cells = vec![Cell::from(fields::label(field, model)), value];
        if with_units {
            cells.push(Cell::from(units[i].clone()).style(theme.dim()));
        }
        Row::new(cells)
    });
    let mut widths = vec![Constraint::Length(LABEL_W), Constraint::Length(VALUE_W)];
    if with_units {
        widths.push(Constraint::Length(unit_w));
    }
    let table = Table::new(rows, widths).column_spacing(1);
    let mut state = TableState::default().with_selected(Some(app.air_row()));
    f.render_stateful_widget(table, inner, &mut state);
    // Below the rows, while there is room and the panel has the focus: how to add one.
    if focused && (fields.len() as u16) < inner.height {
        let y = inner.y + fields.len() as u16;
        let key = |a| keymap::key_for(Mode::Normal, a).unwrap_or_default();
        let (add, del) = (key(Action::Insert), key(Action::Delete));
        let choices = if n_pm == 0 {
            vec![
                format!("{add} adds a point mass"),
                format!("{add} adds a mass"),
            ]
        } else {
            vec![
                format!("{add} adds a point mass, {del} deletes"),
                format!("{add} adds a mass, {del} deletes"),
                format!("{add} add / {del} delete mass"),
                format!("{add} add, {del} delete"),
            ]
        };
        let w = inner.width as usize;
        let text = choices
            .iter()
            .find(|t| t.chars().count() <= w)
            .unwrap_or(&choices[choices.len() - 1])
            .clone();
        f.render_widget(
            Paragraph::new(text).style(theme.dim()),
            Rect::new(inner.x, y, inner.width, 1),
        );
    }
}
