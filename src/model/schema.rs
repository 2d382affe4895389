//! The schema types: what a model file says, field by field (a public contract; see
//! `docs/method.md` §"Physical model" for what every quantity means).

use std::fmt;

use serde::{Deserialize, Serialize};

use thiserror::Error;

/// A name that is not one of an enum's (`--case sideways`).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown {what} '{got}' (expected {expected})")]
pub struct ParseNameError {
    pub what: &'static str,
    pub got: String,
    pub expected: &'static str,
}

/// The three root conditions of `docs/method.md` §"Root conditions".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Case {
    /// The fuselage heaves and pitches but does not roll.
    #[default]
    Symmetric,
    /// The fuselage rolls but does not heave or pitch.
    Antisymmetric,
    /// The root is clamped.
    Cantilever,
}

impl Case {
    pub const ALL: [Case; 3] = [Case::Symmetric, Case::Antisymmetric, Case::Cantilever];

    pub const fn as_str(self) -> &'static str {
        match self {
            Case::Symmetric => "symmetric",
            Case::Antisymmetric => "antisymmetric",
            Case::Cantilever => "cantilever",
        }
    }

    /// The next case in the cycle symmetric → antisymmetric → cantilever → symmetric.
    pub fn next(self) -> Case {
        match self {
            Case::Symmetric => Case::Antisymmetric,
            Case::Antisymmetric => Case::Cantilever,
            Case::Cantilever => Case::Symmetric,
        }
    }
}

impl std::str::FromStr for Case {
    type Err = ParseNameError;
    fn from_str(s: &str) -> Result<Case, ParseNameError> {
        Case::ALL
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| ParseNameError {
                what: "case",
                got: s.to_string(),
                expected: "symmetric, antisymmetric or cantilever",
            })
    }
}

impl fmt::Display for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which fields are kept: the paper's "crossing out rows and columns"
/// (`docs/method.md` §"Root conditions").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// Deflection and twist together.
    #[default]
    Coupled,
    /// Deflection only (all b = 0).
    Bending,
    /// Twist only (all a = 0).
    Torsion,
}

impl Coupling {
    pub const ALL: [Coupling; 3] = [Coupling::Coupled, Coupling::Bending, Coupling::Torsion];

    pub const fn as_str(self) -> &'static str {
        match self {
            Coupling::Coupled => "coupled",
            Coupling::Bending => "bending",
            Coupling::Torsion => "torsion",
        }
    }

    /// The next variant in the cycle coupled → bending → torsion → coupled.
    pub fn next(self) -> Coupling {
        match self {
            Coupling::Coupled => Coupling::Bending,
            Coupling::Bending => Coupling::Torsion,
            Coupling::Torsion => Coupling::Coupled,
        }
    }

    pub fn has_bending(self) -> bool {
        self != Coupling::Torsion
    }

    pub fn has_torsion(self) -> bool {
        self != Coupling::Bending
    }
}

impl std::str::FromStr for Coupling {
    type Err = ParseNameError;
    fn from_str(s: &str) -> Result<Coupling, ParseNameError> {
        Coupling::ALL
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| ParseNameError {
                what: "coupling",
                got: s.to_string(),
                expected: "coupled, bending or torsion",
            })
    }
}

impl fmt::Display for Coupling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which functions expand the wing: the paper's cantilever modes alone, or those plus the
/// static responses of the clamped beam at every point mass, stiffness step and kink
/// (`docs/method.md` §"Enrichment for concentrated masses and steps").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum BasisKind {
    /// The cantilever modes of the note (and the rigid terms).
    #[default]
    Cantilever,
    /// The cantilever modes plus the static deflection and twist under unit loads at the point
    /// masses and under unit moments and torques at the steps.
    Enriched,
}

impl BasisKind {
    pub const ALL: [BasisKind; 2] = [BasisKind::Cantilever, BasisKind::Enriched];

    pub const fn as_str(self) -> &'static str {
        match self {
            BasisKind::Cantilever => "cantilever",
            BasisKind::Enriched => "enriched",
        }
    }

    /// The other kind (the workbench toggles between the two).
    pub fn next(self) -> BasisKind {
        match self {
            BasisKind::Cantilever => BasisKind::Enriched,
            BasisKind::Enriched => BasisKind::Cantilever,
        }
    }
}

impl std::str::FromStr for BasisKind {
    type Err = ParseNameError;
    fn from_str(s: &str) -> Result<BasisKind, ParseNameError> {
        BasisKind::ALL
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| ParseNameError {
                what: "basis",
                got: s.to_string(),
                expected: "cantilever or enriched",
            })
    }
}

impl fmt::Display for BasisKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Properties per unit span at one station `x = ξ = x/L`. The quantities by name are
/// [`super::StationField`]; [`Station::get`] and [`Station::set`] reach them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Station coordinate ξ = x/L, 0 at the centre line, 1 at the tip.
    pub x: f64,
    /// Mass per unit span.
    pub m: f64,
    /// Static unbalance per unit span (m·e, e positive when the mass centre is forward of the EA).
    pub me: f64,
    /// Polar mass moment of inertia per unit span about the EA (contains m·e²).
    #[serde(rename = "Im")]
    pub im: f64,
    /// Bending stiffness.
    #[serde(rename = "EI")]
    pub ei: f64,
    /// Torsion stiffness.
    #[serde(rename = "GJ")]
    pub gj: f64,
    /// Chord length, measured normal to the elastic axis like the section properties
    /// (aerodynamic data: required on every station once the model has an [`Aero`] block,
    /// allowed and unused without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chord: Option<f64>,
    /// Elastic-axis position as a fraction of that chord from the leading edge, 0 < ea < 1
    /// (Theodorsen's `a = 2·ea − 1`); aerodynamic data like `chord`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ea: Option<f64>,
}

impl Station {
    /// Linear interpolation between two stations at parameter `t ∈ [0, 1]`. The aerodynamic
    /// data is interpolated where both stations have it, and absent otherwise.
    pub fn lerp(&self, other: &Station, t: f64) -> Station {
        // Weighted form: exact at both ends, and positive wherever both ends are (the
        // difference form `a + (b − a) t` loses the small end of a large contrast).
        let l = |a: f64, b: f64| a * (1.0 - t) + b * t;
        let lo = |a: Option<f64>, b: Option<f64>| Some(l(a?, b?));
        Station {
            x: l(self.x, other.x),
            m: l(self.m, other.m),
            me: l(self.me, other.me),
            im: l(self.im, other.im),
            ei: l(self.ei, other.ei),
            gj: l(self.gj, other.gj),
            chord: lo(self.chord, other.chord),
            ea: lo(self.ea, other.ea),
        }
    }
}

/// Half of a rigid fuselage (`docs/method.md` §"Physical model").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Fuselage {
    /// mF, half the fuselage mass.
    pub mass: f64,
    /// eF, distance of its mass centre from the root point, positive forward.
    pub e: f64,
    /// IFP, half its pitching inertia about the lateral axis through the root point.
    pub pitch_inertia: f64,
    /// IFR, half its rolling inertia about the longitudinal axis.
    pub roll_inertia: f64,
}

impl Fuselage {
    pub fn is_zero(&self) -> bool {
        *self == Fuselage::default()
    }
}

/// A concentrated mass on the wing (engine, tip tank).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMass {
    #[serde(default)]
    pub name: String,
    /// Station ξc.
    pub x: f64,
    /// mc.
    pub mass: f64,
    /// Static moment mc·ec about the EA, positive forward.
    #[serde(default)]
    pub me: f64,
    /// Polar inertia Jc about the EA (contains mc·ec²).
    #[serde(rename = "Im", default)]
    pub im: f64,
}

/// A suspension spring at the root (ground vibration test, paper appendix D). Symmetric case only.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Suspension {
    /// α.
    pub stiffness: f64,
    /// eα, distance forward of the EA at the root.
    pub e: f64,
}

impl Suspension {
    pub fn is_zero(&self) -> bool {
        *self == Suspension::default()
    }
}

/// Optional analysis defaults stored with a model; each is overridable on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AnalysisDefaults {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<Case>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling: Option<Coupling>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub basis: Option<BasisKind>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bending_modes: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torsion_modes: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_points: Option<usize>,
}

impl AnalysisDefaults {
    pub fn is_empty(&self) -> bool {
        *self == AnalysisDefaults::default()
    }
}

/// Default number of speeds of the flutter sweep.
pub const DEFAULT_SPEED_POINTS: usize = 200;
/// Default section lift-curve slope, per radian: thin-aerofoil theory, 2π.
pub const DEFAULT_LIFT_SLOPE: f64 = 2.0 * std::f64::consts::PI;
/// Default number of elastic modes retained in the flutter basis (all, when the analysis has
/// fewer).
pub const DEFAULT_FLUTTER_MODES: usize = 8;

/// The structural damping `g` of the flutter modes (`docs/method.md` §"Structural damping"):
/// one value for every elastic mode, or one per retained elastic mode in order (the modes
/// beyond the list take its last value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum StructuralDamping {
    /// One `g` for every elastic mode.
    All(f64),
    /// `g` of elastic modes 1, 2, … (the last value for the modes beyond).
    PerMode(Vec<f64>),
}

impl StructuralDamping {
    /// `g` of elastic mode `i` (0-based, among the retained elastic modes).
    pub fn of_mode(&self, i: usize) -> f64 {
        match self {
            StructuralDamping::All(g) => *g,
            StructuralDamping::PerMode(v) => v.get(i).or(v.last()).copied().unwrap_or(0.0),
        }
    }
}

/// One flight condition of a flutter analysis (`docs/method.md` §"Flight conditions"): an
/// altitude of the standard atmosphere (ISA 1976, metres, 0 to 20 km; it gives the density and,
/// where the model is compressible, the speed of sound, in the model's units), or a density (in
/// the model's units) with, optionally, its speed of sound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// Geopotential altitude, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// Air density, in the model's consistent units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// The speed of sound with `density` (model units); without it, the model's
    /// `speed_of_sound` (if any).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_of_sound: Option<f64>,
}

/// The air and the speed sweep of a flutter analysis (`docs/method.md` §"Aerodynamic model").
/// With this block present every station needs `chord` and `ea`. The optional settings keep
/// whether they were written (so a saved model says only what its author said); the methods
/// give them with their defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aero {
    /// Air density ρ, in the model's consistent units (≥ 0; 0 is vacuum).
    pub density: f64,
    /// The sweep runs up to this speed (length units per second).
    pub speed_max: f64,
    /// Number of equally spaced speeds in `0 < V ≤ speed_max` (default 200).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_points: Option<usize>,
    /// Section lift-curve slope a₀ per radian (default 2π); it scales the circulatory terms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lift_slope: Option<f64>,
    /// Elastic modes retained in the flutter basis (default 8; fewer when the analysis has
    /// fewer). Rigid-body modes of the free cases always take part in addition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
    /// Structural damping `g` (default 0): the stiffness of each elastic mode is
    /// `K(1 + ig)` on an oscillating root.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub structural_damping: Option<StructuralDamping>,
    /// The speed of sound of `density`'s air (model units): the circulatory lift is corrected
    /// for compressibility (Prandtl–Glauert) at each speed's Mach number. Without it the flow
    /// is incompressible.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_of_sound: Option<f64>,
    /// Flight conditions to analyse besides `density`'s (`flutter --density`, `--altitude`
    /// give them on the command line).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub conditions: Vec<Condition>,
}

impl Aero {
    /// The number of speeds, with its default.
    pub fn speed_points(&self) -> usize {
        self.speed_points.unwrap_or(DEFAULT_SPEED_POINTS)
    }

    /// The lift-curve slope, with its default.
    pub fn lift_slope(&self) -> f64 {
        self.lift_slope.unwrap_or(DEFAULT_LIFT_SLOPE)
    }

    /// The elastic modes asked for, with the default.
    pub fn modes(&self) -> usize {
        self.modes.unwrap_or(DEFAULT_FLUTTER_MODES)
    }

    /// The structural damping of elastic mode `i` (0-based), with its default 0.
    pub fn damping_of_mode(&self, i: usize) -> f64 {
        self.structural_damping
            .as_ref()
            .map_or(0.0, |d| d.of_mode(i))
    }

    /// An `aero` block with only the two required settings.
    pub fn new(density: f64, speed_max: f64) -> Aero {
        Aero {
            density,
            speed_max,
            speed_points: None,
            lift_slope: None,
            modes: None,
            structural_damping: None,
            speed_of_sound: None,
            conditions: Vec::new(),
        }
    }

    /// The speeds of the sweep: `speed_max · i / speed_points` for i = 1..=speed_points.
    pub fn speeds(&self) -> Vec<f64> {
        let n = self.speed_points().max(1);
        (1..=n)
            .map(|i| self.speed_max * i as f64 / n as f64)
            .collect()
    }
}

/// A wing on a half fuselage, as read from a model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    pub name: String,
    /// A label for outputs; the inputs must be in one consistent system.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub units: String,
    /// L, elastic-axis length from the centre line to the tip.
    pub semispan: f64,
    /// Λ in degrees, positive or negative.
    #[serde(default)]
    pub sweep_deg: f64,
    pub stations: Vec<Station>,
    #[serde(default, skip_serializing_if = "Fuselage::is_zero")]
    pub fuselage: Fuselage,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point_masses: Vec<PointMass>,
    #[serde(default, skip_serializing_if = "Suspension::is_zero")]
    pub suspension: Suspension,
    #[serde(default, skip_serializing_if = "AnalysisDefaults::is_empty")]
    pub analysis: AnalysisDefaults,
    /// Aerodynamic data for flutter; without it the model is purely structural.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero: Option<Aero>,
}

impl Model {
    /// The station table, for properties at any point of the span.
    pub fn table(&self) -> super::StationTable<'_> {
        super::StationTable::new(&self.stations)
    }

    /// Sweep angle Λ in radians.
    pub fn sweep(&self) -> f64 {
        self.sweep_deg.to_radians()
    }

    /// Total half-airplane mass: wing (trapezoidal in the linear stations), point masses, fuselage.
    pub fn total_mass(&self) -> f64 {
        let wing: f64 = self
            .stations
            .windows(2)
            .map(|w| 0.5 * (w[0].m + w[1].m) * (w[1].x - w[0].x))
            .sum::<f64>()
            * self.semispan;
        wing + self.point_masses.iter().map(|p| p.mass).sum::<f64>() + self.fuselage.mass
    }
}
