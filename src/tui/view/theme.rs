//! Styles and glyphs. With `NO_COLOR` (or colour off) every distinction is also carried by a
//! glyph or by reverse video; `--ascii` swaps box drawing and Braille for plain ASCII.

use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::{border, marker::Marker};
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders};

/// ASCII borders for terminals without box drawing.
const ASCII_BORDER: border::Set = border::Set {
    top_left: "+",
    top_right: "+",
    bottom_left: "+",
    bottom_right: "+",
    vertical_left: "|",
    vertical_right: "|",
    horizontal_top: "-",
    horizontal_bottom: "-",
};

/// What a chart draws, each with its own glyph in ASCII mode ([`Theme::marker_of`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element {
    /// A curve (the determinant, the bending deflection).
    Curve,
    /// The zero line.
    Axis,
    /// A vertical marker (a zero of the determinant).
    Marker,
    /// The selected mode's marker.
    Selected,
}

#[derive(Debug, Clone, Copy)]
pub struct Theme {
    color: bool,
    ascii: bool,
}

impl Theme {
    pub fn new(color: bool, ascii: bool) -> Theme {
        Theme { color, ascii }
    }

    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::default().fg(c)
        } else {
            Style::default()
        }
    }

    /// A bordered panel; the focused one has a bold title marked with `*`.
    pub fn block<'a>(&self, title: impl Into<String>, focused: bool) -> Block<'a> {
        let title: String = title.into();
        let (title, style) = if focused {
            (
                format!(" *{title}* "),
                self.fg(Color::Yellow).add_modifier(Modifier::BOLD),
            )
        } else {
            (format!(" {title} "), Style::default())
        };
        let b = Block::default()
            .borders(Borders::ALL)
            .title(Line::styled(title, style))
            .border_style(if focused {
                self.fg(Color::Yellow)
            } else {
                Style::default()
            });
        if self.ascii {
            b.border_set(ASCII_BORDER)
        } else {
            b
        }
    }

    /// The cell or row under the cursor.
    pub fn cursor(&self) -> Style {
        Style::default().add_modifier(Modifier::REVERSED)
    }

    pub fn header(&self) -> Style {
        Style::default().add_modifier(Modifier::BOLD)
    }

    pub fn error(&self) -> Style {
        self.fg(Color::Red).add_modifier(Modifier::BOLD)
    }

    pub fn dim(&self) -> Style {
        self.fg(Color::DarkGray)
    }

    pub fn curve(&self) -> Color {
        if self.color {
            Color::Cyan
        } else {
            Color::Reset
        }
    }

    pub fn second_curve(&self) -> Color {
        if self.color {
            Color::Magenta
        } else {
            Color::Reset
        }
    }

    pub fn marker_color(&self, selected: bool) -> Color {
        match (self.color, selected) {
            (false, _) => Color::Reset,
            (true, true) => Color::Yellow,
            (true, false) => Color::DarkGray,
        }
    }

    /// Drawing with ASCII only (`--ascii`).
    pub fn ascii(&self) -> bool {
        self.ascii
    }

    /// A bordered panel whose title is the first of `titles` (longest first) that fits a
    /// panel `width` wide, so a title shortens rather than being cut.
    pub fn block_fit<'a>(&self, titles: &[String], width: u16, focused: bool) -> Block<'a> {
        // Two corners, a space each side, and the focus marks.
        let room = width.saturating_sub(if focused { 6 } else { 4 }) as usize;
        let title = titles
            .iter()
            .find(|t| t.chars().count() <= room)
            .or(titles.last())
            .cloned()
            .unwrap_or_default();
        self.block(title, focused)
    }

    /// The canvas marker of a curve (the flutter panel's charts draw their lines themselves).
    pub fn marker(&self) -> Marker {
        self.marker_of(Element::Curve)
    }

    /// The canvas marker of a chart element: Braille dots for all of them, or in ASCII mode a
    /// character of its own: `*` for a curve, `-` for the zero line, `:` for a zero marker and
    /// `|` for the selected one.
    pub fn marker_of(&self, e: Element) -> Marker {
        if !self.ascii {
            return Marker::Braille;
        }
        Marker::Custom(match e {
            Element::Curve => '*',
            Element::Axis => '-',
            Element::Marker => ':',
            Element::Selected => '|',
        })
    }

    /// Glyph for a curve drawn as a line, in a legend: `-` (Braille lines), `*` with `--ascii`
    /// (what [`Theme::marker_of`] draws curves with).
    pub fn curve_glyph(&self) -> &'static str {
        if self.ascii { "*" } else { "-" }
    }

    /// Glyph for a point mass's station on the shape chart's axis of ξ.
    pub fn mass_glyph(&self) -> &'static str {
        if self.ascii { "^" } else { "▲" }
    }

    /// Glyph for samples of the second curve of the mode shape chart.
    pub fn twist_glyph(&self) -> &'static str {
        if self.ascii { "o" } else { "·" }
    }

    /// Glyph for a node of the bending curve.
    pub fn node_glyph(&self) -> &'static str {
        if self.ascii { "x" } else { "◆" }
    }

    /// Glyph for a node of the twist curve.
    pub fn twist_node_glyph(&self) -> &'static str {
        if self.ascii { "+" } else { "○" }
    }

    pub fn phi(&self) -> &'static str {
        if self.ascii { "phi" } else { "φ" }
    }

    pub fn delta(&self) -> &'static str {
        if self.ascii { "d%" } else { "Δ%" }
    }
}
