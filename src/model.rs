//! The wing model: the YAML schema (a public contract), loading, validation and saving.
//!
//! All YAML input and output lives in this module (serde_yaml is deprecated upstream; keeping it
//! in one place makes it replaceable). See METHOD.md, "Physical model", for what every field means.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, LoadError};

/// Largest number of cantilever functions per field the basis supports (METHOD.md, "Ritz expansion").
pub const MAX_MODES: usize = 40;
/// Largest model file accepted, in bytes: a real wing model is a few kilobytes.
pub const MAX_FILE_BYTES: usize = 4 << 20;

/// The three root conditions of METHOD.md, "Boundary conditions".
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

    pub fn as_str(self) -> &'static str {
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
    type Err = String;
    fn from_str(s: &str) -> Result<Case, String> {
        Case::ALL
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| {
                format!("unknown case '{s}' (expected symmetric, antisymmetric or cantilever)")
            })
    }
}

impl fmt::Display for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which fields are kept: the paper's "crossing out rows and columns" (METHOD.md, "Boundary conditions").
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
    pub fn as_str(self) -> &'static str {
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
    type Err = String;
    fn from_str(s: &str) -> Result<Coupling, String> {
        [Coupling::Coupled, Coupling::Bending, Coupling::Torsion]
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| format!("unknown coupling '{s}' (expected coupled, bending or torsion)"))
    }
}

impl fmt::Display for Coupling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Properties per unit span at one station `x = ξ = x/L`.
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
}

impl Station {
    /// The editable quantities in table order, with their schema names.
    pub const FIELDS: [&'static str; 6] = ["x", "m", "me", "Im", "EI", "GJ"];

    pub fn get(&self, field: usize) -> f64 {
        match field {
            0 => self.x,
            1 => self.m,
            2 => self.me,
            3 => self.im,
            4 => self.ei,
            _ => self.gj,
        }
    }

    pub fn set(&mut self, field: usize, value: f64) {
        match field {
            0 => self.x = value,
            1 => self.m = value,
            2 => self.me = value,
            3 => self.im = value,
            4 => self.ei = value,
            _ => self.gj = value,
        }
    }

    /// Linear interpolation between two stations at parameter `t ∈ [0, 1]`.
    pub fn lerp(&self, other: &Station, t: f64) -> Station {
        let l = |a: f64, b: f64| a + (b - a) * t;
        Station {
            x: l(self.x, other.x),
            m: l(self.m, other.m),
            me: l(self.me, other.me),
            im: l(self.im, other.im),
            ei: l(self.ei, other.ei),
            gj: l(self.gj, other.gj),
        }
    }
}

/// Half of a rigid fuselage (METHOD.md, "Physical model").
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
}

/// The paper's airplane (REFERENCE_CASES.md §2), embedded as the default model.
pub const EMBEDDED_EXAMPLE: &str = include_str!("../models/naca_tn1747_swept.yaml");
/// The name shown for the embedded model.
pub const EMBEDDED_NAME: &str = "naca_tn1747_swept.yaml (embedded)";

impl Model {
    /// Parse and validate YAML text. `origin` names the source in error messages.
    pub fn from_yaml_str(text: &str, origin: &str) -> Result<Model, LoadError> {
        if text.len() > MAX_FILE_BYTES {
            return Err(LoadError::new(
                origin,
                format!(
                    "file is {} bytes, more than the {} a model may have",
                    text.len(),
                    MAX_FILE_BYTES
                ),
            ));
        }
        let model: Model = serde_yaml::from_str(text)
            .map_err(|e| LoadError::new(origin, one_line(&e.to_string())))?;
        model
            .validate()
            .map_err(|e| LoadError::new(origin, e.to_string()))?;
        Ok(model)
    }

    /// Read a model from a path, or from standard input when the path is `-`.
    pub fn load(path: &Path) -> Result<Model, LoadError> {
        let origin = path.display().to_string();
        let text = if path.as_os_str() == "-" {
            let mut s = String::new();
            std::io::Read::read_to_string(
                &mut std::io::Read::take(std::io::stdin(), MAX_FILE_BYTES as u64 + 1),
                &mut s,
            )
            .map_err(|e| LoadError::new("<stdin>", format!("cannot read: {e}")))?;
            s
        } else {
            let meta = std::fs::metadata(path)
                .map_err(|e| LoadError::new(&origin, format!("cannot open: {}", io_reason(&e))))?;
            if meta.is_dir() {
                return Err(LoadError::new(&origin, "is a directory, not a model file"));
            }
            if meta.len() > MAX_FILE_BYTES as u64 {
                return Err(LoadError::new(
                    &origin,
                    format!(
                        "file is {} bytes, more than the {} a model may have",
                        meta.len(),
                        MAX_FILE_BYTES
                    ),
                ));
            }
            std::fs::read_to_string(path)
                .map_err(|e| LoadError::new(&origin, format!("cannot read: {}", io_reason(&e))))?
        };
        let origin = if path.as_os_str() == "-" {
            "<stdin>".to_string()
        } else {
            origin
        };
        Model::from_yaml_str(&text, &origin)
    }

    /// The embedded paper airplane.
    pub fn embedded_example() -> Model {
        // The embedded text is part of the binary and covered by tests; it always parses.
        match Model::from_yaml_str(EMBEDDED_EXAMPLE, EMBEDDED_NAME) {
            Ok(m) => m,
            Err(e) => unreachable!("embedded example model is invalid: {e}"),
        }
    }

    /// Sweep angle Λ in radians.
    pub fn sweep(&self) -> f64 {
        self.sweep_deg.to_radians()
    }

    /// Check every rule of the schema; the first violation names its field.
    pub fn validate(&self) -> Result<(), FieldError> {
        finite("semispan", self.semispan)?;
        if self.semispan <= 0.0 {
            return Err(FieldError::new(
                "semispan",
                format!("must be > 0 (got {})", num(self.semispan)),
            ));
        }
        finite("sweep_deg", self.sweep_deg)?;
        if self.sweep_deg.abs() >= 90.0 {
            return Err(FieldError::new(
                "sweep_deg",
                format!(
                    "|sweep| must be below 90 degrees (got {})",
                    num(self.sweep_deg)
                ),
            ));
        }
        validate_stations(&self.stations)?;
        self.validate_fuselage()?;
        for (i, p) in self.point_masses.iter().enumerate() {
            validate_point_mass(i, p)?;
        }
        finite("suspension.stiffness", self.suspension.stiffness)?;
        finite("suspension.e", self.suspension.e)?;
        if self.suspension.stiffness < 0.0 {
            return Err(FieldError::new(
                "suspension.stiffness",
                format!("must be >= 0 (got {})", num(self.suspension.stiffness)),
            ));
        }
        self.validate_analysis()?;
        if self.total_mass() <= 0.0 {
            return Err(FieldError::new(
                "stations",
                "the model has no mass at all: give the stations m > 0, or add point masses or a fuselage mass",
            ));
        }
        Ok(())
    }

    fn validate_fuselage(&self) -> Result<(), FieldError> {
        let f = &self.fuselage;
        for (name, v) in [
            ("fuselage.mass", f.mass),
            ("fuselage.e", f.e),
            ("fuselage.pitch_inertia", f.pitch_inertia),
            ("fuselage.roll_inertia", f.roll_inertia),
        ] {
            finite(name, v)?;
            if name != "fuselage.e" && v < 0.0 {
                return Err(FieldError::new(
                    name,
                    format!("must be >= 0 (got {})", num(v)),
                ));
            }
        }
        let min_pitch = f.mass * f.e * f.e;
        if f.pitch_inertia < min_pitch * (1.0 - 1e-12) {
            return Err(FieldError::new(
                "fuselage.pitch_inertia",
                format!(
                    "must be at least mass*e^2 = {} (inertia about the root point contains the offset of the mass centre; got {})",
                    num(min_pitch),
                    num(f.pitch_inertia)
                ),
            ));
        }
        Ok(())
    }

    fn validate_analysis(&self) -> Result<(), FieldError> {
        let a = &self.analysis;
        for (name, v) in [
            ("analysis.bending_modes", a.bending_modes),
            ("analysis.torsion_modes", a.torsion_modes),
        ] {
            if let Some(n) = v {
                check_mode_count(name, n)?;
            }
        }
        if let Some(w) = a.omega_max {
            finite("analysis.omega_max", w)?;
            if w <= 0.0 {
                return Err(FieldError::new(
                    "analysis.omega_max",
                    format!("must be > 0 (got {w})"),
                ));
            }
        }
        if let Some(p) = a.sweep_points {
            check_sweep_points("analysis.sweep_points", p)?;
        }
        Ok(())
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

    /// The model as YAML text in the schema it was read with. Stations are written one per
    /// line as flow mappings (serde_yaml only emits block style, which makes a long table
    /// unreadable); every number is written in the shortest form that reads back exactly.
    pub fn to_yaml(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!("name: {}\n", yaml_string(&self.name)));
        if !self.units.is_empty() {
            out.push_str(&format!("units: {}\n", yaml_string(&self.units)));
        }
        out.push_str(&format!("semispan: {}\n", num(self.semispan)));
        out.push_str(&format!("sweep_deg: {}\n", num(self.sweep_deg)));
        out.push_str("stations:\n");
        for s in &self.stations {
            out.push_str(&format!(
                "  - {{ x: {}, m: {}, me: {}, Im: {}, EI: {}, GJ: {} }}\n",
                num(s.x),
                num(s.m),
                num(s.me),
                num(s.im),
                num(s.ei),
                num(s.gj)
            ));
        }
        if !self.fuselage.is_zero() {
            let f = &self.fuselage;
            out.push_str(&format!(
                "fuselage:\n  mass: {}\n  e: {}\n  pitch_inertia: {}\n  roll_inertia: {}\n",
                num(f.mass),
                num(f.e),
                num(f.pitch_inertia),
                num(f.roll_inertia)
            ));
        }
        if !self.point_masses.is_empty() {
            out.push_str("point_masses:\n");
            for p in &self.point_masses {
                out.push_str(&format!(
                    "  - {{ name: {}, x: {}, mass: {}, me: {}, Im: {} }}\n",
                    yaml_string(&p.name),
                    num(p.x),
                    num(p.mass),
                    num(p.me),
                    num(p.im)
                ));
            }
        }
        if !self.suspension.is_zero() {
            out.push_str(&format!(
                "suspension: {{ stiffness: {}, e: {} }}\n",
                num(self.suspension.stiffness),
                num(self.suspension.e)
            ));
        }
        if !self.analysis.is_empty() {
            // Block mapping of optional scalars: serde_yaml writes it faithfully.
            let body = serde_yaml::to_string(&self.analysis).unwrap_or_default();
            out.push_str("analysis:\n");
            for line in body.lines() {
                out.push_str("  ");
                out.push_str(line);
                out.push('\n');
            }
        }
        out
    }

    /// Write the model atomically: a temporary file beside the target, flushed, then renamed
    /// over it, so a failure never leaves a half-written model.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        let text = self.to_yaml();
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => std::path::PathBuf::from("."),
        };
        let file_name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "model.yaml".into());
        let tmp = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
        let result = (|| {
            use std::io::Write;
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(text.as_bytes())?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        })();
        if result.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        result
    }
}

/// Check a count of cantilever functions (0..=40).
pub fn check_mode_count(field: &str, n: usize) -> Result<(), FieldError> {
    if n > MAX_MODES {
        return Err(FieldError::new(
            field,
            format!("must be at most {MAX_MODES} (got {n})"),
        ));
    }
    Ok(())
}

/// Check a sweep point count.
pub fn check_sweep_points(field: &str, p: usize) -> Result<(), FieldError> {
    if !(2..=1_000_000).contains(&p) {
        return Err(FieldError::new(
            field,
            format!("must be between 2 and 1000000 (got {p})"),
        ));
    }
    Ok(())
}

fn validate_stations(st: &[Station]) -> Result<(), FieldError> {
    if st.len() < 2 {
        return Err(FieldError::new(
            "stations",
            format!(
                "need at least 2 rows (root x = 0 and tip x = 1), got {}",
                st.len()
            ),
        ));
    }
    for (i, s) in st.iter().enumerate() {
        for (k, name) in Station::FIELDS.iter().enumerate() {
            finite(&format!("stations[{i}].{name}"), s.get(k))?;
        }
        let f = |name: &str| format!("stations[{i}].{name}");
        if s.m < 0.0 {
            return Err(FieldError::new(
                f("m"),
                format!("must be >= 0 (got {})", num(s.m)),
            ));
        }
        if s.im < 0.0 {
            return Err(FieldError::new(
                f("Im"),
                format!("must be >= 0 (got {})", num(s.im)),
            ));
        }
        if s.ei <= 0.0 {
            return Err(FieldError::new(
                f("EI"),
                format!("must be > 0 (got {})", num(s.ei)),
            ));
        }
        if s.gj <= 0.0 {
            return Err(FieldError::new(
                f("GJ"),
                format!("must be > 0 (got {})", num(s.gj)),
            ));
        }
        if s.m == 0.0 {
            if s.me != 0.0 {
                return Err(FieldError::new(
                    f("me"),
                    format!("must be 0 where m = 0 (got {})", num(s.me)),
                ));
            }
            if s.im != 0.0 {
                return Err(FieldError::new(
                    f("Im"),
                    format!("must be 0 where m = 0 (got {})", num(s.im)),
                ));
            }
        } else {
            let min_im = s.me * s.me / s.m;
            if s.im < min_im * (1.0 - 1e-12) {
                return Err(FieldError::new(
                    f("Im"),
                    format!(
                        "must be at least me^2/m = {} (the mass centre lies outside its own inertia; got {})",
                        num(min_im),
                        num(s.im)
                    ),
                ));
            }
        }
    }
    if st[0].x != 0.0 {
        return Err(FieldError::new(
            "stations[0].x",
            format!("the first station must be at x = 0 (got {})", num(st[0].x)),
        ));
    }
    let last = st.len() - 1;
    if st[last].x != 1.0 {
        return Err(FieldError::new(
            format!("stations[{last}].x"),
            format!(
                "the last station must be at x = 1 (got {})",
                num(st[last].x)
            ),
        ));
    }
    for i in 1..st.len() {
        if st[i].x < st[i - 1].x {
            return Err(FieldError::new(
                format!("stations[{i}].x"),
                format!(
                    "x must not decrease (got {} after {})",
                    st[i].x,
                    st[i - 1].x
                ),
            ));
        }
        if i >= 2 && st[i].x == st[i - 1].x && st[i].x == st[i - 2].x {
            return Err(FieldError::new(
                format!("stations[{i}].x"),
                format!(
                    "at most two rows may share one x (a step); three are at x = {}",
                    st[i].x
                ),
            ));
        }
    }
    Ok(())
}

fn validate_point_mass(i: usize, p: &PointMass) -> Result<(), FieldError> {
    let f = |name: &str| format!("point_masses[{i}].{name}");
    for (name, v) in [("x", p.x), ("mass", p.mass), ("me", p.me), ("Im", p.im)] {
        finite(&f(name), v)?;
    }
    if !(0.0..=1.0).contains(&p.x) {
        return Err(FieldError::new(
            f("x"),
            format!("must lie in 0..1 (got {})", num(p.x)),
        ));
    }
    if p.mass < 0.0 {
        return Err(FieldError::new(
            f("mass"),
            format!("must be >= 0 (got {})", num(p.mass)),
        ));
    }
    if p.im < 0.0 {
        return Err(FieldError::new(
            f("Im"),
            format!("must be >= 0 (got {})", num(p.im)),
        ));
    }
    if p.mass == 0.0 {
        if p.me != 0.0 || p.im != 0.0 {
            return Err(FieldError::new(
                f("mass"),
                "is 0, so me and Im must be 0 too",
            ));
        }
    } else {
        let min_im = p.me * p.me / p.mass;
        if p.im < min_im * (1.0 - 1e-12) {
            return Err(FieldError::new(
                f("Im"),
                format!(
                    "must be at least me^2/mass = {} (Im is about the EA and contains mass*e^2; got {})",
                    num(min_im),
                    num(p.im)
                ),
            ));
        }
    }
    Ok(())
}

fn finite(field: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a finite number (got {v})"),
        ))
    }
}

/// Collapse a multi-line message onto one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
}

/// The shortest decimal text that parses back to exactly `v`.
pub fn num(v: f64) -> String {
    let plain = format!("{v}");
    let exp = format!("{v:e}");
    if exp.len() < plain.len() { exp } else { plain }
}

/// A YAML scalar for a string: JSON's double-quoted form is valid YAML.
fn yaml_string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}
