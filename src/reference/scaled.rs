//! The model in the scaled form the elements use: properties, point masses, fuselage and the
//! free root coordinates of a case (`docs/method.md` §"Finite-element reference model": Mesh,
//! Root).
//!
//! # Scaling
//!
//! With the deflection measured in semispans (`ŷ = y/L`), the station coordinate `ξ` as the
//! variable, and the energies multiplied by `L` (strain) and `1/L` (kinetic), the pencil is
//!
//! ```text
//! strain   ½∫ EI ŷ''² dξ + ½∫ GJ φ'² dξ + ½ α L³ (ŷ(0) + eα φ(0)/(L cosΛ))²
//! kinetic  ½∫ (m L² ŷ² + 2 me L ŷ φ + Im φ²) dξ + fuselage and point masses
//! ```
//!
//! (primes are `d/dξ`, so `ŷ'` is the physical slope), with eigenvalue `ω² L²`. Stiffness is
//! divided by the largest station EI or GJ and inertia by the largest inertia term, so the
//! numbers are of order one whatever the units; `ω = √λ · √(k_ref/j_ref) / L`.

use super::FemError;
use crate::error::RigidMotion;
use crate::model::{Case, Coupling, Model};

/// Breakpoints closer than this (in ξ) are one.
pub(super) const MERGE: f64 = 1e-12;
/// Sines of sweep below this are unswept where that changes which root motions exist (the
/// same rule as the Ritz solver's, so both count the same rigid modes).
const UNSWEPT: f64 = 1e-12;

/// Scaled properties per unit span at one point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Coef {
    /// `m L² / j_ref`
    pub m: f64,
    /// `me L / j_ref`
    pub me: f64,
    /// `Im / j_ref`
    pub im: f64,
    /// `EI / k_ref`
    pub ei: f64,
    /// `GJ / k_ref`
    pub gj: f64,
}

impl Coef {
    fn lerp(&self, o: &Coef, t: f64) -> Coef {
        // Weighted form: exact at both ends, and positive wherever both ends are (the
        // difference form `a + (b − a) t` gives 0 at the soft end of a 1e17 contrast).
        let l = |a: f64, b: f64| a * (1.0 - t) + b * t;
        Coef {
            m: l(self.m, o.m),
            me: l(self.me, o.me),
            im: l(self.im, o.im),
            ei: l(self.ei, o.ei),
            gj: l(self.gj, o.gj),
        }
    }
}

/// A point mass, scaled: kinetic form `[[my, myp], [myp, mp]]` over `(ŷ, φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lump {
    pub x: f64,
    pub my: f64,
    pub myp: f64,
    pub mp: f64,
}

/// The free root coordinates of a case and coupling: root motions over `(ŷ0, s0, φ0)` (heave
/// in semispans, physical slope, twist). The first `rigid` are free rigid-body motions; a
/// last one held by the suspension spring has stiffness `spring`.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    pub cols: Vec<[f64; 3]>,
    /// The rigid motion each of the first `rigid` columns is (for messages).
    pub motions: Vec<RigidMotion>,
    pub rigid: usize,
    pub spring: f64,
    /// Whether the model's spring acts in this analysis (symmetric case, and it restrains a
    /// free root motion).
    pub spring_used: bool,
}

/// The model in the scaled form used by the elements.
#[derive(Debug, Clone)]
pub struct Scaled {
    pub stations: Vec<(f64, Coef)>,
    pub lumps: Vec<Lump>,
    /// `[mF L, mF eF, IFP / L, IFR / L] / j_ref`
    pub fuselage: [f64; 4],
    pub sin: f64,
    pub cos: f64,
    pub bending: bool,
    pub torsion: bool,
    pub root: Root,
    /// `ω = √λ · omega_factor`.
    pub omega_factor: f64,
    /// Physical modal mass of a unit scaled vector: `L · j_ref`.
    pub mass_unit: f64,
    pub semispan: f64,
}

/// The model must pass the schema's rules (the algorithm relies on them: finite values, EI and
/// GJ positive, stations in order).
fn check(model: &Model) -> Result<(), FemError> {
    model.validate().map_err(FemError::InvalidModel)
}

/// The free root motions for a case and coupling (see the module docs of `fem`).
fn root_motions(
    case: Case,
    coupling: Coupling,
    sin: f64,
    cos: f64,
) -> Result<Vec<([f64; 3], RigidMotion)>, FemError> {
    let swept = sin.abs() > UNSWEPT;
    let tan = sin / cos;
    Ok(match (case, coupling) {
        (Case::Cantilever, _) => vec![],
        // Φ = s0 cosΛ + φ0 sinΛ = 0: heave free, s0 = −tanΛ φ0.
        (Case::Symmetric, Coupling::Coupled) => {
            vec![
                ([1.0, 0.0, 0.0], RigidMotion::Heave),
                ([0.0, -tan, 1.0], RigidMotion::Pitch),
            ]
        }
        // φ ≡ 0, so Φ = 0 clamps the slope.
        (Case::Symmetric, Coupling::Bending) => vec![([1.0, 0.0, 0.0], RigidMotion::Heave)],
        (Case::Symmetric, Coupling::Torsion) if swept => {
            return Err(FemError::SweptSymmetricTorsion);
        }
        (Case::Symmetric, Coupling::Torsion) => vec![([0.0, 0.0, 1.0], RigidMotion::Pitch)],
        // y(0) = 0 and θ = φ0 cosΛ − s0 sinΛ = 0: φ0 = tanΛ s0.
        (Case::Antisymmetric, Coupling::Coupled) => vec![([0.0, 1.0, tan], RigidMotion::Roll)],
        // φ ≡ 0: θ = −s0 sinΛ = 0 clamps the slope of a swept wing.
        (Case::Antisymmetric, Coupling::Bending) if swept => vec![],
        (Case::Antisymmetric, Coupling::Bending) => vec![([0.0, 1.0, 0.0], RigidMotion::Roll)],
        // y ≡ 0: θ = φ0 cosΛ = 0 clamps the twist.
        (Case::Antisymmetric, Coupling::Torsion) => vec![],
    })
}

/// A nonzero input that must stay a normal, finite number after scaling.
fn scaled(v: f64, what: &'static str) -> Result<f64, FemError> {
    if !v.is_finite() {
        return Err(FemError::OutOfRange { what });
    }
    Ok(v)
}

fn nonzero_kept(input: f64, out: f64, what: &'static str) -> Result<f64, FemError> {
    if !out.is_finite() || (input != 0.0 && !out.is_normal()) {
        return Err(FemError::OutOfRange { what });
    }
    Ok(out)
}

impl Scaled {
    pub fn new(model: &Model, case: Case, coupling: Coupling) -> Result<Scaled, FemError> {
        check(model)?;
        let l = model.semispan;
        let (sin, cos) = model.sweep_deg.to_radians().sin_cos();
        let motions = root_motions(case, coupling, sin, cos)?;
        // Reference inertia and stiffness: the largest terms of each kind.
        let mut j_ref = 0.0f64;
        let mut k_ref = 0.0f64;
        let l2 = scaled(l * l, "the semispan squared")?;
        for s in &model.stations {
            j_ref = j_ref
                .max(scaled(s.m * l2, "a station's m L²")?)
                .max(scaled(s.me.abs() * l, "a station's me L")?)
                .max(s.im);
            k_ref = k_ref.max(s.ei).max(s.gj);
        }
        for p in &model.point_masses {
            j_ref = j_ref
                .max(scaled(p.mass * l, "a point mass times the semispan")?)
                .max(p.me.abs())
                .max(p.im / l);
        }
        let f = &model.fuselage;
        j_ref = j_ref
            .max(scaled(f.mass * l, "the fuselage mass times the semispan")?)
            .max(scaled((f.mass * f.e).abs(), "the fuselage static moment")?)
            .max(f.pitch_inertia / l)
            .max(f.roll_inertia / l);
        if !(j_ref.is_normal() && k_ref.is_normal()) {
            return Err(FemError::OutOfRange {
                what: "the model's inertia scale",
            });
        }
        let stations = model
            .stations
            .iter()
            .map(|s| {
                let what = "a station property";
                Ok((
                    s.x,
                    Coef {
                        m: nonzero_kept(s.m, s.m * l2 / j_ref, what)?,
                        me: nonzero_kept(s.me, s.me * l / j_ref, what)?,
                        im: nonzero_kept(s.im, s.im / j_ref, what)?,
                        ei: nonzero_kept(s.ei, s.ei / k_ref, what)?,
                        gj: nonzero_kept(s.gj, s.gj / k_ref, what)?,
                    },
                ))
            })
            .collect::<Result<Vec<_>, FemError>>()?;
        let lumps = model
            .point_masses
            .iter()
            .map(|p| {
                let what = "a point mass";
                Ok(Lump {
                    x: p.x,
                    my: nonzero_kept(p.mass, p.mass * l / j_ref, what)?,
                    myp: nonzero_kept(p.me, p.me / j_ref, what)?,
                    mp: nonzero_kept(p.im, p.im / l / j_ref, what)?,
                })
            })
            .collect::<Result<Vec<_>, FemError>>()?;
        let what = "the fuselage";
        let fuselage = [
            nonzero_kept(f.mass, f.mass * l / j_ref, what)?,
            nonzero_kept(f.mass * f.e, f.mass * f.e / j_ref, what)?,
            nonzero_kept(f.pitch_inertia, f.pitch_inertia / l / j_ref, what)?,
            nonzero_kept(f.roll_inertia, f.roll_inertia / l / j_ref, what)?,
        ];
        // The suspension spring acts in the symmetric case only, on g = ŷ0 + (eα/(L cosΛ)) φ0
        // (times L), with scaled stiffness α L³ / k_ref.
        let sp = &model.suspension;
        let mut root = Root {
            cols: motions.iter().map(|m| m.0).collect(),
            motions: motions.iter().map(|m| m.1).collect(),
            rigid: motions.len(),
            spring: 0.0,
            spring_used: false,
        };
        if case == Case::Symmetric && sp.stiffness > 0.0 && !root.cols.is_empty() {
            let ge = nonzero_kept(sp.e, sp.e / l / cos, "the suspension offset")?;
            let kappa = nonzero_kept(
                sp.stiffness,
                sp.stiffness * l / k_ref * l2,
                "the suspension stiffness",
            )?;
            let g = [1.0, 0.0, ge];
            let w: Vec<f64> = root
                .cols
                .iter()
                .map(|c| g[0] * c[0] + g[2] * c[2])
                .collect();
            if w.iter().any(|&v| v != 0.0) {
                root.spring_used = true;
                if w.len() == 1 {
                    root.rigid = 0;
                    root.spring = kappa * w[0] * w[0];
                    root.motions = Vec::new();
                } else {
                    // Split the plane of free motions into the one the spring does not see
                    // (g·c = 0 exactly: w1 (−w0) + w0 w1 = 0 in any rounding) and the one it holds.
                    let norm = w[0].hypot(w[1]);
                    let (a, b) = (w[0] / norm, w[1] / norm);
                    let (c0, c1) = (root.cols[0], root.cols[1]);
                    let free = [
                        -b * c0[0] + a * c1[0],
                        -b * c0[1] + a * c1[1],
                        -b * c0[2] + a * c1[2],
                    ];
                    let held = [
                        a * c0[0] + b * c1[0],
                        a * c0[1] + b * c1[1],
                        a * c0[2] + b * c1[2],
                    ];
                    root.cols = vec![free, held];
                    root.motions = vec![RigidMotion::FreeOfSpring];
                    root.rigid = 1;
                    root.spring =
                        nonzero_kept(1.0, kappa * norm * norm, "the suspension stiffness")?;
                }
            }
        }
        let omega_factor = (k_ref / j_ref).sqrt() / l;
        if !omega_factor.is_normal() {
            return Err(FemError::OutOfRange {
                what: "the frequency scale √(stiffness/inertia)/L",
            });
        }
        Ok(Scaled {
            stations,
            lumps,
            fuselage,
            sin,
            cos,
            bending: coupling.has_bending(),
            torsion: coupling.has_torsion(),
            root,
            omega_factor,
            mass_unit: l * j_ref,
            semispan: l,
        })
    }

    /// An upper bound of the number of finite elastic eigenvalues when the wing carries no
    /// distributed inertia in the fields analysed (a stick model): the rank of the mass is at
    /// most the point masses' ranks plus the free root motions. `None` when unbounded.
    pub fn finite_modes(&self) -> Option<usize> {
        let distributed = self
            .stations
            .iter()
            .any(|(_, c)| (self.bending && c.m > 0.0) || (self.torsion && c.im > 0.0));
        if distributed {
            return None;
        }
        let rank = |p: &Lump| -> usize {
            match (self.bending, self.torsion) {
                (true, true) => {
                    // det/(my mp), without the product (masses of 1e±200).
                    if p.my > 0.0 && p.mp > 0.0 && 1.0 - (p.myp / p.my) * (p.myp / p.mp) > 1e-12 {
                        2
                    } else {
                        (p.my > 0.0 || p.mp > 0.0) as usize
                    }
                }
                (true, false) => (p.my > 0.0) as usize,
                _ => (p.mp > 0.0) as usize,
            }
        };
        // A point mass at the root moves with the root coordinates, as the fuselage does.
        let lumps: usize = self.lumps.iter().filter(|p| p.x > MERGE).map(rank).sum();
        let f = self.fuselage;
        let pitch_block = if f[0] > 0.0 && f[2] > 0.0 && 1.0 - (f[1] / f[0]) * (f[1] / f[2]) > 1e-12
        {
            2
        } else {
            (f[0] > 0.0 || f[2] > 0.0) as usize
        };
        let at_root = pitch_block
            + (f[3] > 0.0) as usize
            + self
                .lumps
                .iter()
                .filter(|p| p.x <= MERGE)
                .map(rank)
                .sum::<usize>();
        let root = at_root.min(self.root.cols.len());
        Some((lumps + root).saturating_sub(self.root.rigid))
    }

    /// Scaled properties at ξ: linear in the station interval holding it, the limit from
    /// inboard (`inboard`) or outboard at a station that steps.
    pub fn coef_at(&self, xi: f64, inboard: bool) -> Coef {
        let st = &self.stations;
        let n = st.len();
        let end = if inboard {
            st.partition_point(|s| s.0 < xi)
        } else {
            st.partition_point(|s| s.0 <= xi)
        };
        let mut k = end.clamp(1, n - 1) - 1;
        // The nearest interval of positive length, on the side asked for first.
        let zero = |k: usize| st[k + 1].0 <= st[k].0;
        let step = |k: &mut usize, forward: bool| {
            while zero(*k) {
                match forward {
                    true if *k + 2 < n => *k += 1,
                    false if *k > 0 => *k -= 1,
                    _ => break,
                }
            }
        };
        step(&mut k, !inboard);
        step(&mut k, inboard);
        let (x0, c0) = st[k];
        let (x1, c1) = st[k + 1];
        if x1 <= x0 {
            return if inboard { c0 } else { c1 };
        }
        let t = ((xi - x0) / (x1 - x0)).clamp(0.0, 1.0);
        c0.lerp(&c1, t)
    }
}
