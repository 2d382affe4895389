//! Sensitivities of a natural frequency to every mass and stiffness value of the model
//! (`docs/method.md` §"Sensitivities").
//!
//! For an elastic mode with eigenvector `q` (any scale) and `λ = ω² = qᵀKq / qᵀMq`, the
//! derivative with respect to a value `p` on which `K` and `M` depend, the basis held fixed, is
//! `dλ/dp = qᵀ(∂K/∂p − λ ∂M/∂p)q / qᵀMq`; the logarithmic sensitivity reported is
//! `(p/ω)(∂ω/∂p) = (p / 2λ) dλ/dp`. A station's value enters the assembly through the linear
//! interpolation between stations, so `∂M/∂m_k` is the quadrature of the hat function of station
//! `k` over its two neighbouring intervals, and the derivative needs only the mode's values at
//! the quadrature points: O(points) once the mode is sampled.
//!
//! `K` is linear and homogeneous in the stiffness values (EI, GJ, the suspension spring) and `M`
//! in the mass values (m, me, Im, point masses' mass, me and Im, the fuselage's mass and
//! inertias), so by Euler's theorem the stiffness sensitivities sum to +½ and the mass
//! sensitivities to −½: [`Sensitivities::stiffness_sum`], [`Sensitivities::mass_sum`].

use nalgebra::DVector;

use crate::assembly::{Layout, root_functionals};
use crate::basis::Jet;
use crate::model::{Case, FuselageField, Model, PointMassField, StationField, SuspensionField};

/// The Rayleigh quotient `qᵀKq / qᵀMq` of a mode from its sensitivities' energies is ω²; it is
/// returned by [`rayleigh`] so that a test can hold it against the eigenvalue.
pub fn rayleigh(model: &Model, sol: &Solution, i: usize) -> Option<f64> {
    let q = &sol.modes().get(i)?.q;
    let _ = model;
    let sys = sol.system();
    let (m, k) = (q.dot(&(sys.m() * q)), q.dot(&(sys.k() * q)));
    (m > 0.0).then(|| k / m)
}
use crate::solver::Solution;

/// The sensitivities of one station's values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StationSensitivity {
    pub m: f64,
    pub me: f64,
    pub im: f64,
    pub ei: f64,
    pub gj: f64,
}

/// The sensitivities of one point mass's values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointMassSensitivity {
    pub mass: f64,
    pub me: f64,
    pub im: f64,
}

impl StationSensitivity {
    /// The sensitivities by the schema's names of their values: m, me, Im, EI, GJ.
    pub fn by_name(&self) -> [(&'static str, f64); 5] {
        [
            (StationField::M.name(), self.m),
            (StationField::Me.name(), self.me),
            (StationField::Im.name(), self.im),
            (StationField::Ei.name(), self.ei),
            (StationField::Gj.name(), self.gj),
        ]
    }
}

impl PointMassSensitivity {
    /// The sensitivities by the schema's names of their values: mass, me, Im.
    pub fn by_name(&self) -> [(&'static str, f64); 3] {
        [
            (PointMassField::Mass.name(), self.mass),
            (PointMassField::Me.name(), self.me),
            (PointMassField::Im.name(), self.im),
        ]
    }
}

/// Every logarithmic sensitivity `(p/ω)(∂ω/∂p)` of one mode's frequency.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sensitivities {
    /// One per station row, in the model's order.
    pub stations: Vec<StationSensitivity>,
    /// One per point mass, in the model's order.
    pub point_masses: Vec<PointMassSensitivity>,
    /// The fuselage's mass (its offset `e` held), pitch inertia and roll inertia.
    pub fuselage_mass: f64,
    pub fuselage_pitch_inertia: f64,
    pub fuselage_roll_inertia: f64,
    /// The suspension spring's stiffness (0 where it does not act: outside the symmetric case).
    pub suspension_stiffness: f64,
}

impl Sensitivities {
    /// The fuselage's sensitivities by the schema's names of its values: mass, pitch_inertia,
    /// roll_inertia.
    pub fn fuselage_by_name(&self) -> [(&'static str, f64); 3] {
        [
            (FuselageField::Mass.name(), self.fuselage_mass),
            (
                FuselageField::PitchInertia.name(),
                self.fuselage_pitch_inertia,
            ),
            (
                FuselageField::RollInertia.name(),
                self.fuselage_roll_inertia,
            ),
        ]
    }

    /// The suspension's sensitivity by the schema's name of its value: stiffness.
    pub fn suspension_by_name(&self) -> [(&'static str, f64); 1] {
        [(SuspensionField::Stiffness.name(), self.suspension_stiffness)]
    }

    /// Σ over every stiffness value (EI, GJ, spring): +½ by Euler's theorem.
    pub fn stiffness_sum(&self) -> f64 {
        self.stations.iter().map(|s| s.ei + s.gj).sum::<f64>() + self.suspension_stiffness
    }

    /// Σ over every mass value: −½ by Euler's theorem.
    pub fn mass_sum(&self) -> f64 {
        self.stations.iter().map(|s| s.m + s.me + s.im).sum::<f64>()
            + self
                .point_masses
                .iter()
                .map(|p| p.mass + p.me + p.im)
                .sum::<f64>()
            + self.fuselage_mass
            + self.fuselage_pitch_inertia
            + self.fuselage_roll_inertia
    }
}

/// The sensitivities of mode `i` (0-based) of `sol`, a solution of `model`; `None` for a rigid
/// mode (its frequency is 0) or an index out of range.
///
/// The energies `qᵀKq` and `qᵀMq` are summed from the same per-point terms as their derivatives
/// (the quadrature form the assembly evaluates, the point masses, the fuselage, the spring), so
/// that the result is the exact derivative of the Rayleigh quotient of the discrete model; the
/// eigenvector's own rounding (large in a nearly dependent enriched basis at high modes) then
/// does not spoil the Euler sums.
pub fn of_mode(model: &Model, sol: &Solution, i: usize) -> Option<Sensitivities> {
    let mode = sol.modes().get(i)?;
    if mode.rigid {
        return None;
    }
    let q = &mode.q;
    let layout = sol.layout();
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let qd = q.rows(0, nd).into_owned();
    let qt = q.rows(nd, nt).into_owned();
    let sampled = sol.sampled();
    let [y, y2, p, p1] = sampled.columns();
    let (vy, vy2, vp, vp1): (DVector<f64>, DVector<f64>, DVector<f64>, DVector<f64>) =
        (y * &qd, y2 * &qd, p * &qt, p1 * &qt);
    let rule = sampled.rule();
    let l = model.semispan;
    let st = &model.stations;
    let table = model.table();
    // ∂(qᵀMq)/∂p (m, me, Im) and ∂(qᵀKq)/∂p (EI, GJ) for each station k: Σ_c W_k,c f_c, with
    // W_k the product weights of station k's hat function (`docs/method.md` §"Sensitivities").
    let f = |c: usize| -> [f64; 5] {
        [
            l * vy[c] * vy[c],
            l * 2.0 * vy[c] * vp[c],
            l * vp[c] * vp[c],
            vy2[c] * vy2[c] / (l * l * l),
            vp1[c] * vp1[c] / l,
        ]
    };
    let acc: Vec<[f64; 5]> = (0..st.len())
        .map(|k| {
            let (start, hat) = rule.hat_weights(&table, k);
            let mut a = [0.0f64; 5];
            for (i, h) in hat.iter().enumerate() {
                for (aj, fj) in a.iter_mut().zip(f(start + i)) {
                    *aj += h * fj;
                }
            }
            a
        })
        .collect();
    // p · ∂(energy)/∂p, not yet divided by the energy.
    let stations: Vec<StationSensitivity> = st
        .iter()
        .zip(&acc)
        .map(|(s, a)| StationSensitivity {
            m: s.m * a[0],
            me: s.me * a[1],
            im: s.im * a[2],
            ei: s.ei * a[3],
            gj: s.gj * a[4],
        })
        .collect();
    let basis = sol.basis();
    let mut yr = vec![Jet::default(); nd];
    let mut pr = vec![Jet::default(); nt];
    let point_masses: Vec<PointMassSensitivity> = model
        .point_masses
        .iter()
        .map(|pm| {
            basis.deflection_row(pm.x, &mut yr);
            basis.twist_row(pm.x, &mut pr);
            let yc: f64 = yr.iter().zip(qd.iter()).map(|(j, c)| j.v * c).sum();
            let pc: f64 = pr.iter().zip(qt.iter()).map(|(j, c)| j.v * c).sum();
            PointMassSensitivity {
                mass: pm.mass * yc * yc,
                me: pm.me * 2.0 * yc * pc,
                im: pm.im * pc * pc,
            }
        })
        .collect();
    let [h, theta, roll] = root_functionals(model, layout);
    let f = |sp: &Vec<(usize, f64)>| sp.iter().map(|&(i, v)| v * q[i]).sum::<f64>();
    let (h, th, ro) = (f(&h), f(&theta), f(&roll));
    let fus = &model.fuselage;
    let sp = &model.suspension;
    let spring = if sol.analysis().case == Case::Symmetric && sp.stiffness != 0.0 {
        let g = q[Layout::A0] + sp.e / model.sweep().cos() * q[layout.b0()];
        sp.stiffness * g * g
    } else {
        0.0
    };
    let mut s = Sensitivities {
        stations,
        point_masses,
        fuselage_mass: fus.mass * (h * h + 2.0 * fus.e * h * th),
        fuselage_pitch_inertia: fus.pitch_inertia * th * th,
        fuselage_roll_inertia: fus.roll_inertia * ro * ro,
        suspension_stiffness: spring,
    };
    // By homogeneity these sums are qᵀMq and qᵀKq themselves.
    let (qmq, qkq) = (s.mass_sum(), s.stiffness_sum());
    if !(qmq > 0.0 && qkq > 0.0 && qmq.is_finite() && qkq.is_finite()) {
        return None;
    }
    // (p/2λ) dλ/dp = p ∂(qᵀKq)/∂p / (2 qᵀKq) − p ∂(qᵀMq)/∂p / (2 qᵀMq).
    let (ks, ms) = (0.5 / qkq, -0.5 / qmq);
    for x in &mut s.stations {
        x.m *= ms;
        x.me *= ms;
        x.im *= ms;
        x.ei *= ks;
        x.gj *= ks;
    }
    for x in &mut s.point_masses {
        x.mass *= ms;
        x.me *= ms;
        x.im *= ms;
    }
    s.fuselage_mass *= ms;
    s.fuselage_pitch_inertia *= ms;
    s.fuselage_roll_inertia *= ms;
    s.suspension_stiffness *= ks;
    // −0.0 (a negative scale of an exact zero) is written as 0.
    for x in &mut s.stations {
        for v in [&mut x.m, &mut x.me, &mut x.im, &mut x.ei, &mut x.gj] {
            *v += 0.0;
        }
    }
    for x in &mut s.point_masses {
        for v in [&mut x.mass, &mut x.me, &mut x.im] {
            *v += 0.0;
        }
    }
    s.fuselage_mass += 0.0;
    s.fuselage_pitch_inertia += 0.0;
    s.fuselage_roll_inertia += 0.0;
    Some(s)
}

/// The values of a model that the flutter sensitivities are taken to, in one flat order
/// ([`parameter_forms`]): for each station m, me, Im, EI, GJ; for each point mass its mass,
/// me, Im and position x; the fuselage's mass (its offset held), offset e, pitch and roll
/// inertia; the suspension spring's stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Parameters {
    pub stations: usize,
    pub point_masses: usize,
}

/// How far either side of a point mass its one-sided slopes are taken (in ξ).
const POSITION_SIDE: f64 = 1e-9;

/// Values per station and per point mass in [`Parameters`]' order.
pub const PER_STATION: usize = 5;
pub const PER_POINT_MASS: usize = 4;

impl Parameters {
    pub fn of(model: &Model) -> Parameters {
        Parameters {
            stations: model.stations.len(),
            point_masses: model.point_masses.len(),
        }
    }

    /// How many values in all.
    pub fn len(&self) -> usize {
        PER_STATION * self.stations + PER_POINT_MASS * self.point_masses + 5
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// Index of station `i`'s value `j` (0 m, 1 me, 2 Im, 3 EI, 4 GJ).
    pub fn station(&self, i: usize, j: usize) -> usize {
        PER_STATION * i + j
    }

    /// Index of point mass `i`'s value `j` (0 mass, 1 me, 2 Im, 3 x).
    pub fn point_mass(&self, i: usize, j: usize) -> usize {
        PER_STATION * self.stations + PER_POINT_MASS * i + j
    }

    /// Index of the fuselage's value `j` (0 mass, 1 e, 2 pitch inertia, 3 roll inertia).
    pub fn fuselage(&self, j: usize) -> usize {
        PER_STATION * self.stations + PER_POINT_MASS * self.point_masses + j
    }

    /// Index of the spring's stiffness.
    pub fn spring(&self) -> usize {
        self.fuselage(4)
    }

    /// Whether value `idx` is a stiffness (it enters K; the others enter M).
    pub fn is_stiffness(&self, idx: usize) -> bool {
        (idx < PER_STATION * self.stations && idx % PER_STATION >= 3) || idx == self.spring()
    }

    /// The value of parameter `idx` in `model`.
    pub fn value(&self, model: &Model, idx: usize) -> f64 {
        let ns = PER_STATION * self.stations;
        let np = ns + PER_POINT_MASS * self.point_masses;
        if idx < ns {
            let s = &model.stations[idx / PER_STATION];
            [s.m, s.me, s.im, s.ei, s.gj][idx % PER_STATION]
        } else if idx < np {
            let p = &model.point_masses[(idx - ns) / PER_POINT_MASS];
            [p.mass, p.me, p.im, p.x][(idx - ns) % PER_POINT_MASS]
        } else {
            let f = &model.fuselage;
            [
                f.mass,
                f.e,
                f.pitch_inertia,
                f.roll_inertia,
                model.suspension.stiffness,
            ][idx - np]
        }
    }
}

/// `uᵀ (∂M/∂p) v` for every mass value `p` and `uᵀ (∂K/∂p) v` for every stiffness value, in
/// [`Parameters`]' order, for complex vectors of the solution's generalized coordinates (the
/// derivative of the energies' bilinear form, the basis held fixed;
/// `docs/method.md` §"Flutter sensitivities"). The same quadrature, hat functions and terms as [`of_mode`].
pub fn parameter_forms(
    model: &Model,
    sol: &Solution,
    u: &nalgebra::DVector<nalgebra::Complex<f64>>,
    v: &nalgebra::DVector<nalgebra::Complex<f64>>,
) -> Vec<nalgebra::Complex<f64>> {
    use nalgebra::Complex;
    type C = Complex<f64>;
    let pars = Parameters::of(model);
    let mut out = vec![C::new(0.0, 0.0); pars.len()];
    let layout = sol.layout();
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let split =
        |w: &nalgebra::DVector<C>| (w.rows(0, nd).into_owned(), w.rows(nd, nt).into_owned());
    let ((ud, ut), (vd, vt)) = (split(u), split(v));
    let sampled = sol.sampled();
    let [y, y2, p, p1] = sampled.columns();
    let real = |m: &nalgebra::DMatrix<f64>| m.map(|x| C::new(x, 0.0));
    let (yc, y2c, pc, p1c) = (real(y), real(y2), real(p), real(p1));
    let (uy, uy2, up, up1) = (&yc * &ud, &y2c * &ud, &pc * &ut, &p1c * &ut);
    let (vy, vy2, vp, vp1) = (&yc * &vd, &y2c * &vd, &pc * &vt, &p1c * &vt);
    let rule = sampled.rule();
    let l = model.semispan;
    let table = model.table();
    let f = |c: usize| -> [C; 5] {
        [
            uy[c] * vy[c] * l,
            (uy[c] * vp[c] + up[c] * vy[c]) * l,
            up[c] * vp[c] * l,
            uy2[c] * vy2[c] / (l * l * l),
            up1[c] * vp1[c] / l,
        ]
    };
    for k in 0..model.stations.len() {
        // The product weights of station k's hat function, as in `of_mode`.
        let (start, hat) = rule.hat_weights(&table, k);
        for (i, h) in hat.iter().enumerate() {
            for (j, fj) in f(start + i).into_iter().enumerate() {
                out[pars.station(k, j)] += fj * *h;
            }
        }
    }
    let basis = sol.basis();
    let mut yr = vec![Jet::default(); nd];
    let mut pr = vec![Jet::default(); nt];
    let dot = |jets: &[Jet], w: &nalgebra::DVector<C>, d: bool| -> C {
        jets.iter()
            .zip(w.iter())
            .map(|(j, c)| *c * if d { j.d1 } else { j.v })
            .sum()
    };
    for (i, pm) in model.point_masses.iter().enumerate() {
        basis.deflection_row(pm.x, &mut yr);
        basis.twist_row(pm.x, &mut pr);
        let (uy, up, vy, vp) = (
            dot(&yr, &ud, false),
            dot(&pr, &ut, false),
            dot(&yr, &vd, false),
            dot(&pr, &vt, false),
        );
        out[pars.point_mass(i, 0)] = uy * vy;
        out[pars.point_mass(i, 1)] = uy * vp + up * vy;
        out[pars.point_mass(i, 2)] = up * vp;
        // The position: the enriched basis has its own break at the mass (the twist under a
        // torque there has a kink), where the slope of the energy differs on either side; the
        // derivative is the mean of the two one-sided ones (what a move either way gives on
        // average, and a central difference measures).
        let mut slope = C::new(0.0, 0.0);
        for side in [-1.0, 1.0] {
            let x = (pm.x + side * POSITION_SIDE).clamp(0.0, 1.0);
            basis.deflection_row(x, &mut yr);
            basis.twist_row(x, &mut pr);
            let (uy1, up1, vy1, vp1) = (
                dot(&yr, &ud, true),
                dot(&pr, &ut, true),
                dot(&yr, &vd, true),
                dot(&pr, &vt, true),
            );
            slope += (uy1 * vy + uy * vy1) * pm.mass
                + (uy1 * vp + uy * vp1 + up1 * vy + up * vy1) * pm.me
                + (up1 * vp + up * vp1) * pm.im;
        }
        out[pars.point_mass(i, 3)] = slope * 0.5;
    }
    let [h, theta, roll] = root_functionals(model, layout);
    let at = |sp: &Vec<(usize, f64)>, w: &nalgebra::DVector<C>| -> C {
        sp.iter().map(|&(i, c)| w[i] * c).sum()
    };
    let (uh, uth, uro) = (at(&h, u), at(&theta, u), at(&roll, u));
    let (vh, vth, vro) = (at(&h, v), at(&theta, v), at(&roll, v));
    let fus = &model.fuselage;
    out[pars.fuselage(0)] = uh * vh + (uh * vth + uth * vh) * fus.e;
    out[pars.fuselage(1)] = (uh * vth + uth * vh) * fus.mass;
    out[pars.fuselage(2)] = uth * vth;
    out[pars.fuselage(3)] = uro * vro;
    if sol.analysis().case == Case::Symmetric && sol.spring_used() {
        let sp = &model.suspension;
        let g = |w: &nalgebra::DVector<C>| {
            w[Layout::A0] + w[layout.b0()] * (sp.e / model.sweep().cos())
        };
        out[pars.spring()] = g(u) * g(v);
    }
    out
}
