//! The Airplane panel: semispan, sweep, fuselage, spring, then each point mass's x/L, mass,
//! me and Im, every value editable; units beside the values when the panel is wide enough and
//! the model's system is known. `i` adds a point mass and `d` deletes the one under the
//! cursor while this panel has the focus. With the flutter speed's sensitivities shown (`S`
//! with the flutter panel), the rows that have one carry its signed bar in place of the unit.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::widgets::{Cell, Paragraph, Row, Table, TableState};

use super::Theme;
use super::units::{System, spelled};
use crate::flutter::sensitivity::FlutterSensitivities;
use crate::model::{AeroField, Field, FuselageField, PointMassField, SuspensionField};
use crate::tui::action::Action;
use crate::tui::app::{App, Panel, fields};
use crate::tui::format::eng_fit;
use crate::tui::keymap::{self, Mode};

/// Width of the panel in the wide layout (borders included), at least.
pub const WIDTH: u16 = 26;
/// The widest it grows to show point-mass names in full.
pub const MAX_WIDTH: u16 = 48;
const LABEL_W: u16 = 13;
const VALUE_W: u16 = 9;

/// The width the panel would like: its longest label in full (a point mass's name), the
/// value, the borders.
pub fn wanted_width(app: &App) -> u16 {
    let model = app.model();
    let longest = fields::airplane_fields(model)
        .iter()
        .map(|&f| fields::label(f, model).chars().count())
        .chain(SUMMARY_LABELS.iter().map(|l| l.chars().count()))
        .max()
        .unwrap_or(0) as u16;
    // With the flutter speed's sensitivities, room for their bars.
    let bars = if app.flutter_sensitivity_shown() {
        BAR_W + 1
    } else {
        0
    };
    (longest + 1 + VALUE_W + 2 + bars).clamp(WIDTH, MAX_WIDTH)
}

/// Width of the sensitivity bars (odd: an axis in the middle).
const BAR_W: u16 = 11;

/// The flutter-speed sensitivity of an Airplane row, where it has one.
fn field_sensitivity(s: &FlutterSensitivities, field: Field) -> Option<f64> {
    match field {
        Field::PointMass(i, q) => {
            let p = s.point_masses.get(i)?;
            Some(match q {
                PointMassField::Mass => p.mass,
                PointMassField::Me => p.me,
                PointMassField::Im => p.im,
                PointMassField::X => p.x,
            })
        }
        Field::Fuselage(q) => Some(match q {
            FuselageField::Mass => s.fuselage.mass,
            FuselageField::E => s.fuselage.e,
            FuselageField::PitchInertia => s.fuselage.pitch_inertia,
            FuselageField::RollInertia => s.fuselage.roll_inertia,
        }),
        Field::Suspension(SuspensionField::Stiffness) => Some(s.fuselage.suspension_stiffness),
        Field::Aero(AeroField::Density) => Some(s.density),
        _ => None,
    }
}

/// The read-only rows of the mass summary under the fields
/// (`docs/method.md` §"Mass properties").
const SUMMARY_LABELS: [&str; 6] = [
    "wing mass",
    "total mass",
    "c.g. X fwd",
    "c.g. Y out",
    "pitch inertia",
    "roll inertia",
];

fn summary_values(app: &App) -> [f64; 6] {
    let p = crate::mass::mass_properties(app.model());
    [
        p.wing,
        p.total,
        p.cg_x,
        p.cg_y,
        p.pitch_inertia,
        p.roll_inertia,
    ]
}

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let focused = app.focus() == Panel::Airplane;
    let model = app.model();
    let n_pm = model.point_masses.len();
    let title = match n_pm {
        0 => "Airplane".to_string(),
        1 => "Airplane (1 mass)".to_string(),
        n => format!("Airplane ({n} masses)"),
    };
    let summary = summary_values(app);
    let bottom = [
        format!(
            " total {}, c.g. X {} ",
            eng_fit(summary[1], 9),
            eng_fit(summary[2], 9)
        ),
        format!(" total {} ", eng_fit(summary[1], 9)),
    ];
    let room = area.width.saturating_sub(2) as usize;
    let block = theme.block(title, focused);
    let block = match bottom.iter().find(|t| t.chars().count() <= room) {
        Some(t) => block.title_bottom(ratatui::text::Line::styled(t.clone(), theme.dim())),
        None => block,
    };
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
    // Labels in full where there is room (a point mass's name), units after them.
    let longest = fields
        .iter()
        .map(|&fl| fields::label(fl, model).chars().count())
        .chain(SUMMARY_LABELS.iter().map(|l| l.chars().count()))
        .max()
        .unwrap_or(0) as u16;
    let label_room = inner.width.saturating_sub(1 + VALUE_W);
    let with_units = unit_w > 0 && label_room >= longest.max(LABEL_W) + 1 + unit_w;
    let label_w = if with_units {
        label_room - 1 - unit_w
    } else {
        label_room
    }
    .min(longest.max(LABEL_W));
    let summary_rows = SUMMARY_LABELS.iter().zip(summary).map(|(l, v)| {
        Row::new(vec![
            Cell::from(*l).style(theme.dim()),
            Cell::from(format!("{:>9}", eng_fit(v, 9))).style(theme.dim()),
        ])
    });
    // With the flutter speed's sensitivities (`S`, flutter panel): a signed bar in place of
    // the units, on the rows that have one (point masses, fuselage, spring).
    let flutter_sens = app
        .flutter_sensitivity_shown()
        .then(|| app.flutter_sensitivities())
        .flatten()
        .and_then(|(r, _)| r.as_ref().ok());
    let sens_of = |field| flutter_sens.and_then(|s| field_sensitivity(s, field));
    let bar_w = (inner
        .width
        .saturating_sub(label_w.min(LABEL_W) + VALUE_W + 2) as usize)
        | 1;
    let bar_max = fields
        .iter()
        .filter_map(|&fl| sens_of(fl))
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let with_bars = flutter_sens.is_some() && bar_w >= 3;
    let label_w = if with_bars {
        label_w.min(LABEL_W)
    } else {
        label_w
    };
    let rows = fields.iter().enumerate().map(|(i, &field)| {
        let value = Cell::from(format!("{:>9}", eng_fit(app.value_of(field), 9)));
        let value = if focused && i == app.air_row() {
            value.style(theme.cursor())
        } else {
            value
        };
        let mut cells = vec![Cell::from(fields::label(field, model)), value];
        if with_bars {
            cells.push(Cell::from(sens_of(field).map_or(String::new(), |v| {
                super::stations::signed_bar(v, bar_max, bar_w, theme.ascii())
            })));
        } else if with_units {
            cells.push(Cell::from(units[i].clone()).style(theme.dim()));
        }
        Row::new(cells)
    });
    let mut widths = vec![Constraint::Length(label_w), Constraint::Length(VALUE_W)];
    if with_bars {
        widths.push(Constraint::Length(bar_w as u16));
    } else if with_units {
        widths.push(Constraint::Length(unit_w));
    }
    // The mass summary follows the fields (after the add/delete hint's line when that shows).
    let gap =
        (focused && (fields.len() as u16) < inner.height).then(|| Row::new(vec![Cell::from("")]));
    let rows: Vec<Row> = rows.chain(gap).chain(summary_rows).collect();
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
