//! The mass-weighted comparison of mode shapes: one grid of ξ and one kinetic-energy inner
//! product on it, shared by mode tracking and the error estimate
//! (`docs/method.md` §"Comparing shapes").
//!
//! The grid is [`GRID_POINTS`] equally spaced points, the point masses' stations and every
//! station where the table steps. The wing's weights are trapezoidal with each interval's half
//! taken from that interval's side of the point ([`StationTable::at`] with [`Side::Outboard`]
//! for the interval outboard of it, [`Side::Inboard`] for the one inboard), so a step in the
//! table lies on a grid point and is integrated from both its sides, and a table written with
//! more rows on the same distributions gives the same weights.

use nalgebra::DMatrix;

use crate::model::{Model, Side, StationTable};

/// Equally spaced points of the comparison grid, root and tip included.
pub const GRID_POINTS: usize = 101;

/// The comparison grid and a model's kinetic-energy weights on it.
#[derive(Debug, Clone)]
pub struct MassGrid {
    /// ξ of the samples, ascending.
    x: Vec<f64>,
    /// Per grid point: the weights of `y²`, `2yφ`, `φ²`: the wing's `(m, me, Im)` × the
    /// trapezoidal weight × L, plus the point masses at their points.
    w: [Vec<f64>; 3],
    /// The fuselage: `(mass, mass·e, pitch inertia, roll inertia)`, acting on `(h, θ, Φ)`.
    fuselage: [f64; 4],
}

/// A shape sampled on a [`MassGrid`]: deflection and twist at its points.
pub type Sampled<'a> = (&'a [f64], &'a [f64]);

impl MassGrid {
    /// The grid and weights of a (validated) model (`docs/method.md` §"Comparing shapes").
    pub fn of(model: &Model) -> MassGrid {
        let st = &model.stations;
        let steps = st.windows(2).filter(|w| w[1].x == w[0].x).map(|w| w[0].x);
        let mut x: Vec<f64> = (0..GRID_POINTS)
            .map(|i| i as f64 / (GRID_POINTS - 1) as f64)
            .chain(model.point_masses.iter().map(|p| p.x))
            .chain(steps)
            .filter(|x| x.is_finite())
            .collect();
        x.sort_by(f64::total_cmp);
        x.dedup();
        let table = StationTable::new(st);
        let props = |xi: f64, side: Side| {
            let s = table.at(xi, side);
            [s.m, s.me, s.im]
        };
        let n = x.len();
        let mut w = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        for i in 0..n {
            let left = if i > 0 { x[i] - x[i - 1] } else { 0.0 };
            let right = if i + 1 < n { x[i + 1] - x[i] } else { 0.0 };
            let (inb, outb) = (props(x[i], Side::Inboard), props(x[i], Side::Outboard));
            for k in 0..3 {
                w[k][i] = 0.5 * (left * inb[k] + right * outb[k]) * model.semispan;
            }
        }
        for p in &model.point_masses {
            if let Ok(i) = x.binary_search_by(|v| v.total_cmp(&p.x)) {
                w[0][i] += p.mass;
                w[1][i] += p.me;
                w[2][i] += p.im;
            }
        }
        let f = &model.fuselage;
        MassGrid {
            x,
            w,
            fuselage: [f.mass, f.mass * f.e, f.pitch_inertia, f.roll_inertia],
        }
    }

    /// The ξ of the samples.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The wing's (and point masses') inner product of two shapes sampled on the grid.
    pub fn dot(&self, a: Sampled, b: Sampled) -> f64 {
        let [wm, wme, wim] = &self.w;
        (0..self.x.len())
            .map(|i| {
                wm[i] * a.0[i] * b.0[i]
                    + wme[i] * (a.0[i] * b.1[i] + a.1[i] * b.0[i])
                    + wim[i] * a.1[i] * b.1[i]
            })
            .sum()
    }

    /// The modal assurance criterion of two shapes, `(aᵀWb)² / ((aᵀWa)(bᵀWb))`, on the wing and
    /// point masses; 0 when either shape has no kinetic energy.
    pub fn mac(&self, a: Sampled, b: Sampled) -> f64 {
        mac_of(self.dot(a, b), self.dot(a, a), self.dot(b, b))
    }

    /// `W S` for samples `S` with the root motion: columns `[y; φ; h, θ, Φ]` (deflection and
    /// twist on the grid, then the fuselage's heave, pitch and roll), the whole airplane's
    /// kinetic-energy form applied to each, O(grid) per column.
    pub fn apply(&self, s: &DMatrix<f64>) -> DMatrix<f64> {
        let g = self.x.len();
        let [wm, wme, wim] = &self.w;
        let [mf, mfe, ip, ir] = self.fuselage;
        let mut out = DMatrix::zeros(s.nrows(), s.ncols());
        for k in 0..s.ncols() {
            let c = s.column(k);
            let mut o = out.column_mut(k);
            for i in 0..g {
                let (y, p) = (c[i], c[g + i]);
                o[i] = wm[i] * y + wme[i] * p;
                o[g + i] = wme[i] * y + wim[i] * p;
            }
            let (h, t, r) = (c[2 * g], c[2 * g + 1], c[2 * g + 2]);
            o[2 * g] = mf * h + mfe * t;
            o[2 * g + 1] = mfe * h + ip * t;
            o[2 * g + 2] = ir * r;
        }
        out
    }
}

/// `ab² / (aa bb)` clamped to 1, or 0 when a norm vanishes or the product overflows.
pub fn mac_of(ab: f64, aa: f64, bb: f64) -> f64 {
    if aa > 0.0 && bb > 0.0 && (ab * ab).is_finite() {
        (ab * ab / (aa * bb)).min(1.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Model, Station};

    fn model_with(stations: Vec<Station>) -> Model {
        let mut m = Model::from_yaml_str(crate::model::EMBEDDED_EXAMPLE, "example").unwrap();
        m.stations = stations;
        m.point_masses.clear();
        m
    }

    fn row(x: f64, m: f64) -> Station {
        Station {
            x,
            m,
            me: 0.1 * m,
            im: 0.5 * m,
            ei: 1.0,
            gj: 1.0,
            chord: None,
            ea: None,
        }
    }

    /// The weights integrate the mass exactly for a piecewise-linear distribution whose kinks
    /// and steps lie on grid points, from both sides of a step.
    #[test]
    fn weights_integrate_a_stepped_mass_exactly() {
        let m = model_with(vec![
            row(0.0, 4.0),
            row(0.37, 3.0),
            row(0.37, 1.0),
            row(1.0, 2.0),
        ]);
        let g = MassGrid::of(&m);
        assert!(g.x().contains(&0.37));
        let total: f64 = g.w[0].iter().sum();
        // 0.37 (4 + 3)/2 + 0.63 (1 + 2)/2, but the kink at 0.37 falls between grid points only
        // on the side of the step, where each interval is linear: exact.
        let want = (0.37 * 3.5 + 0.63 * 1.5) * m.semispan;
        assert!((total - want).abs() < 1e-12 * want, "{total} vs {want}");
    }

    /// The same wing tabulated with an extra row on a straight taper, and with a zero step,
    /// has the same grid and the same weights.
    #[test]
    fn retabulated_rows_give_the_same_weights() {
        let a = model_with(vec![row(0.0, 4.0), row(1.0, 2.0)]);
        let b = model_with(vec![row(0.0, 4.0), row(0.5, 3.0), row(1.0, 2.0)]);
        let c = model_with(vec![
            row(0.0, 4.0),
            row(0.5, 3.0),
            row(0.5, 3.0),
            row(1.0, 2.0),
        ]);
        let (ga, gb) = (MassGrid::of(&a), MassGrid::of(&b));
        let gc = MassGrid::of(&c);
        assert_eq!(ga.x(), gb.x());
        assert_eq!(ga.x(), gc.x());
        for k in 0..3 {
            for i in 0..ga.x().len() {
                assert!((ga.w[k][i] - gb.w[k][i]).abs() < 1e-14);
                assert!((ga.w[k][i] - gc.w[k][i]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn mac_is_one_for_a_shape_at_any_scale_and_zero_without_energy() {
        let g = MassGrid::of(&model_with(vec![row(0.0, 4.0), row(1.0, 2.0)]));
        let y: Vec<f64> = g.x().iter().map(|x| x * x).collect();
        let p: Vec<f64> = g.x().iter().map(|x| -0.3 * x).collect();
        let y2: Vec<f64> = y.iter().map(|v| -7.0 * v).collect();
        let p2: Vec<f64> = p.iter().map(|v| -7.0 * v).collect();
        assert!((g.mac((&y, &p), (&y2, &p2)) - 1.0).abs() < 1e-14);
        let zero = vec![0.0; y.len()];
        assert_eq!(g.mac((&y, &p), (&zero, &zero)), 0.0);
    }
}
