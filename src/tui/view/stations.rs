//! The Stations table: one column per station quantity of the schema, with a cell cursor. With
//! `S` it shows instead, for the column under the cursor, each station's value and the
//! logarithmic sensitivity `(p/f)(∂f/∂p)` of the selected mode's frequency to it, as a number and
//! a signed bar (left of the axis: more of it lowers the frequency; right: raises it), drawn
//! with glyphs so that it reads without colour and in ASCII.
//!
//! With the flutter panel shown, `S` shows the logarithmic sensitivities `(p/V)(∂V/∂p)` of the
//! flutter speed instead, and the cursor reaches the chord and ea columns as well.
//!
//! The units are under the names when the model's `units` label is a known system, and the
//! selected rows (`V`) are marked in the cursor's column.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Modifier;
use ratatui::widgets::{Block, Cell, Paragraph, Row, Table, TableState};

use super::Theme;
use super::units::{System, spelled};
use crate::flutter::sensitivity::FlutterSensitivities;
use crate::model::StationField;
use crate::sensitivity::Sensitivities;
use crate::tui::app::fields::{self, STATION_COLUMNS};
use crate::tui::app::{App, Panel};
use crate::tui::format::eng_fit;

/// Width of the x/L column.
const X_WIDTH: u16 = 6;
/// Width of every property column, and the narrower one of terminals below the wide layout.
const VALUE_WIDTH: u16 = 9;
const NARROW_VALUE_WIDTH: u16 = 8;

/// Width of the panel with property columns `value_w` wide: x/L, then each property column
/// after a one-space gap, and two borders.
const fn width_with(value_w: u16) -> u16 {
    X_WIDTH + (STATION_COLUMNS.len() as u16 - 1) * (1 + value_w) + 2
}

/// Width of the panel (58).
pub const WIDTH: u16 = width_with(VALUE_WIDTH);
/// Width of the narrow panel (53), which leaves an 80-column terminal 27 for the Modes list.
pub const NARROW_WIDTH: u16 = width_with(NARROW_VALUE_WIDTH);

/// Header lines: the names, and the units when the model's system is known.
pub fn header_lines(app: &App) -> u16 {
    if System::of(&app.model().units).is_some() {
        2
    } else {
        1
    }
}

/// The x at which each column ends (exclusive), from the left of the inner area.
fn column_ends(value_w: u16) -> Vec<u16> {
    let mut ends = vec![X_WIDTH];
    for _ in 1..STATION_COLUMNS.len() {
        let last = *ends.last().unwrap_or(&0);
        ends.push(last + 1 + value_w);
    }
    ends
}

/// A header line: each text right-aligned to its column's end; a text longer than its column
/// reaches into the gap and the columns to its left while they are blank.
fn header_line(texts: &[String], value_w: u16) -> String {
    let ends = column_ends(value_w);
    let total = *ends.last().unwrap_or(&0) as usize;
    let mut line = vec![' '; total];
    let mut used_until = 0usize;
    for (t, &end) in texts.iter().zip(&ends) {
        let chars: Vec<char> = t.chars().collect();
        let end = end as usize;
        let start = end.saturating_sub(chars.len()).max(used_until);
        for (k, c) in chars.iter().take(end - start).enumerate() {
            line[start + k] = *c;
        }
        if !chars.is_empty() {
            used_until = end + 1;
        }
    }
    line.into_iter().collect()
}

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    if app.flutter_sensitivity_shown() {
        return draw_flutter_sensitivity(f, area, app, theme);
    }
    if app.show_sensitivity() {
        return draw_sensitivity(f, area, app, theme);
    }
    let focused = app.focus() == Panel::Stations;
    let stations = &app.model().stations;
    let selection = app.selection().filter(|_| focused);
    let n = stations.len();
    let titles = match selection {
        Some((a, b)) => {
            // How to end it, from the key table (`V`, `Esc`).
            let key = |a| {
                crate::tui::keymap::key_for(crate::tui::keymap::Mode::Normal, a).unwrap_or_default()
            };
            let end = key(crate::tui::action::Action::Visual);
            let esc = key(crate::tui::action::Action::Cancel);
            vec![
                format!("Stations ({n}): rows {a}-{b} selected, {end} or {esc} ends"),
                format!("Stations ({n}): rows {a}-{b} selected, {end} ends"),
                format!("Stations ({n}): rows {a}-{b} selected"),
                format!("Stations: rows {a}-{b}"),
            ]
        }
        None => vec![format!("Stations ({n})")],
    };
    let block = theme.block_fit(&titles, area.width, focused);
    let inner = block.inner(area);
    f.render_widget(block, area);
    let value_w = if area.width >= WIDTH {
        VALUE_WIDTH
    } else {
        NARROW_VALUE_WIDTH
    };
    let names: Vec<String> = STATION_COLUMNS
        .iter()
        .map(|&q| {
            if q == StationField::X {
                "x/L".to_string()
            } else {
                q.name().to_string()
            }
        })
        .collect();
    let head_n = header_lines(app).min(inner.height);
    let mut lines = vec![header_line(&names, value_w)];
    if let Some(sys) = System::of(&app.model().units) {
        let units: Vec<String> = STATION_COLUMNS
            .iter()
            .map(|&q| {
                sys.station(q)
                    .map(|u| spelled(u, theme.ascii()))
                    .unwrap_or_default()
            })
            .collect();
        lines.push(header_line(&units, value_w));
    }
    lines.truncate(head_n as usize);
    f.render_widget(
        Paragraph::new(lines.join("\n")).style(theme.header()),
        Rect::new(inner.x, inner.y, inner.width, head_n),
    );
    let body = Rect::new(
        inner.x,
        inner.y + head_n,
        inner.width,
        inner.height - head_n,
    );
    if body.height == 0 {
        return;
    }
    // Only the rows that fit are formatted (a model may have 100,000 stations): the window
    // that ratatui would scroll to, with the cursor row at its bottom once it is past the first
    // screenful.
    let visible = (body.height as usize).max(1);
    let first = (app.row() + 1).saturating_sub(visible);
    let in_selection = |r: usize| selection.is_some_and(|(a, b)| (a..=b).contains(&r));
    let rows = stations
        .iter()
        .enumerate()
        .skip(first)
        .take(visible)
        .map(|(r, s)| {
            Row::new(STATION_COLUMNS.iter().enumerate().map(|(c, &q)| {
                let w = if q == StationField::X {
                    X_WIDTH
                } else {
                    value_w
                } as usize;
                let cell = Cell::from(match s.get(q) {
                    Some(v) if q == StationField::X => format!("{v:>6.4}"),
                    Some(v) => format!("{:>w$}", eng_fit(v, w)),
                    None => format!("{:>w$}", ""),
                });
                let cursor = focused && r == app.row() && c == app.col();
                let marked = in_selection(r) && (c == app.col() || q == StationField::X);
                match (cursor, marked) {
                    (true, true) => cell.style(theme.cursor().add_modifier(Modifier::UNDERLINED)),
                    (true, false) | (false, true) => cell.style(theme.cursor()),
                    _ => cell,
                }
            }))
        });
    let widths = STATION_COLUMNS.map(|q| {
        Constraint::Length(if q == StationField::X {
            X_WIDTH
        } else {
            value_w
        })
    });
    let table = Table::new(rows, widths).column_spacing(1);
    let mut state = TableState::default().with_selected(Some(app.row() - first));
    f.render_stateful_widget(table, body, &mut state);
}

/// The sensitivity of station `i` to the quantity `q` (None for x, which is not a mass or a
/// stiffness).
fn station_sensitivity(s: &Sensitivities, i: usize, q: StationField) -> Option<f64> {
    let x = s.stations.get(i)?;
    match q {
        StationField::M => Some(x.m),
        StationField::Me => Some(x.me),
        StationField::Im => Some(x.im),
        StationField::Ei => Some(x.ei),
        StationField::Gj => Some(x.gj),
        _ => None,
    }
}

/// A signed bar of `width` cells (odd: an axis in the middle) for `v` on the scale `max`:
/// filled to the left of the axis for a negative value, to the right for a positive one.
pub fn signed_bar(v: f64, max: f64, width: usize, ascii: bool) -> String {
    let half = width.saturating_sub(1) / 2;
    let (fill, axis) = if ascii { ('#', '|') } else { ('█', '│') };
    let n = if max > 0.0 && v.is_finite() {
        ((v.abs() / max) * half as f64).round().min(half as f64) as usize
    } else {
        0
    };
    let n = if n == 0 && v != 0.0 && max > 0.0 {
        usize::from(v.abs() > 1e-3 * max)
    } else {
        n
    };
    let mut out = String::with_capacity(width * 3);
    for k in 0..half {
        out.push(if v < 0.0 && k >= half - n { fill } else { ' ' });
    }
    out.push(axis);
    for k in 0..half {
        out.push(if v > 0.0 && k < n { fill } else { ' ' });
    }
    out
}

/// The flutter-speed sensitivity of station `i` to the quantity `q` (None for x).
fn station_flutter_sensitivity(s: &FlutterSensitivities, i: usize, q: StationField) -> Option<f64> {
    let x = s.stations.get(i)?;
    match q {
        StationField::M => Some(x.m),
        StationField::Me => Some(x.me),
        StationField::Im => Some(x.im),
        StationField::Ei => Some(x.ei),
        StationField::Gj => Some(x.gj),
        StationField::Chord => Some(x.chord),
        StationField::Ea => Some(x.ea),
        StationField::X => None,
    }
}

/// The flutter-speed sensitivity view of the Stations panel (`S` with the flutter panel shown):
/// `(p/V)(∂V/∂p)` of each station's value in the column under the cursor, which here reaches
/// chord and ea too; from the background worker, the previous one marked until the current
/// arrives.
fn draw_flutter_sensitivity(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let focused = app.focus() == Panel::Stations;
    let q = fields::station_column(app.col());
    let sens = app.flutter_sensitivities();
    let (s, title) = match sens {
        Some((Ok(s), current)) => (
            Some(s.as_ref()),
            format!(
                "Stations: (p/V)(dV/dp) of flutter, {}{}",
                q.name(),
                if current { "" } else { " ~" }
            ),
        ),
        Some((Err(e), _)) => (None, format!("Stations: no flutter sensitivity: {e}")),
        None => (
            None,
            "Stations: flutter sensitivities (computing)".to_string(),
        ),
    };
    let block = theme.block_fit(
        &[title, format!("dV/dp, {}", q.name())],
        area.width,
        focused,
    );
    bar_table(
        f,
        area,
        app,
        theme,
        block,
        q,
        [
            "p/V dV/dp",
            "x: a position (h/l: m ... GJ, chord, ea)",
            "lowers V ",
            " raises V",
        ],
        &|i| s.and_then(|s| station_flutter_sensitivity(s, i, q)),
    );
}

/// The sensitivity view of the Stations panel (`S`).
fn draw_sensitivity(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let focused = app.focus() == Panel::Stations;
    let q = STATION_COLUMNS[app.col().min(STATION_COLUMNS.len() - 1)];
    let mode = app.solution().and_then(|s| s.modes().get(app.selected()));
    let sens = app.sensitivities();
    let title = match (mode, sens) {
        (Some(m), Some(_)) => format!("Stations: (p/f)(df/dp) of mode {}, {}", m.n, q.name()),
        (Some(m), None) => format!("Stations: mode {} is rigid, no sensitivity", m.n),
        _ => "Stations: no solution".to_string(),
    };
    let block = theme.block(title, focused);
    bar_table(
        f,
        area,
        app,
        theme,
        block,
        q,
        [
            "p/f df/dp",
            "x: a position, not a mass or a stiffness (h/l: another column)",
            "lowers f ",
            " raises f",
        ],
        &|i| sens.and_then(|s| station_sensitivity(s, i, q)),
    );
}

/// The table of a sensitivity view: each station's x, its value in column `q`, the logarithmic
/// sensitivity `value(i)` of station `i` and its signed bar, the bars scaled to the largest.
/// `labels`: the sensitivity's column heading, the note shown for the x column (a position has
/// no bar), and the words either side of the bars' axis.
#[allow(clippy::too_many_arguments)]
fn bar_table(
    f: &mut Frame,
    area: Rect,
    app: &App,
    theme: &Theme,
    block: Block<'_>,
    q: StationField,
    labels: [&str; 4],
    value: &dyn Fn(usize) -> Option<f64>,
) {
    let [heading, x_note, lowers, raises] = labels;
    let focused = app.focus() == Panel::Stations;
    let stations = &app.model().stations;
    let inner = area.width.saturating_sub(2) as usize;
    let bar_w = inner.saturating_sub(X_WIDTH as usize + 2 * (VALUE_WIDTH as usize + 1) + 1) | 1;
    let header = Row::new(vec![
        Cell::from("   x/L"),
        Cell::from(format!("{:>9}", q.name())),
        Cell::from(format!("{heading:>9}")),
        Cell::from(if q == StationField::X {
            x_note.to_string()
        } else {
            let half = bar_w / 2;
            let axis = if app.ascii() { '|' } else { '│' };
            format!("{lowers:>half$}{axis}{raises:<half$}")
        }),
    ])
    .style(theme.header());
    let max = (0..stations.len())
        .filter_map(value)
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let visible = (area.height.saturating_sub(3) as usize).max(1);
    let first = (app.row() + 1).saturating_sub(visible);
    let rows = stations
        .iter()
        .enumerate()
        .skip(first)
        .take(visible)
        .map(|(r, st)| {
            let v = value(r);
            let value = match st.get(q) {
                Some(v) if q == StationField::X => format!("{v:>6.4}"),
                Some(v) => format!("{:>9}", eng_fit(v, 9)),
                None => format!("{:>9}", ""),
            };
            let cell = Cell::from(value);
            let cell = if focused && r == app.row() {
                cell.style(theme.cursor())
            } else {
                cell
            };
            Row::new(vec![
                Cell::from(format!("{:>6.4}", st.x)),
                cell,
                Cell::from(v.map_or(String::new(), |v| format!("{:>9}", eng_fit(v, 9)))),
                Cell::from(v.map_or(String::new(), |v| signed_bar(v, max, bar_w, app.ascii()))),
            ])
        });
    let widths = [
        Constraint::Length(X_WIDTH),
        Constraint::Length(VALUE_WIDTH),
        Constraint::Length(VALUE_WIDTH),
        Constraint::Min(0),
    ];
    let table = Table::new(rows, widths)
        .header(header)
        .block(block)
        .column_spacing(1);
    let mut state = TableState::default().with_selected(Some(app.row() - first));
    f.render_stateful_widget(table, area, &mut state);
}
