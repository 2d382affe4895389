//! The sensitivity of the flutter speed to every value of the model
//! (`docs/method.md` §"Flutter sensitivities"): the logarithmic derivative `(p/V)(∂V/∂p)` of
//! the flutter point's speed, exact for the discretised model with the Ritz basis held fixed
//! and the modes' own derivatives.
//!
//! At the flutter point `F(p) x = 0`, `yᴴ F(p) = 0`, with `F = p² I + p D(ω, V) + E(ω, V)`
//! and `p = iω` (σ = 0). A change of a value `θ` moves the consistent root by
//! `a dp + c dω + b_V dV + b_θ dθ = 0` with `a = yᴴ F_p x`, `c = yᴴ F_ω x`, `b_V = yᴴ F_V x`
//! and `b_θ = yᴴ F_θ x`; holding σ = 0 (`dp = i dω`) gives two real equations for `dω` and
//! `dV`. The partial `b_θ` of an aerodynamic value (a station's chord or elastic axis) comes
//! from the strips directly; that of a structural value (mass, stiffness) from the change of
//! the modal matrices: the structure's own `Φᵀ(p² ∂M + ∂K)Φ`, the structural damping through
//! the frequencies and the in-span rotation of the modes, and the aerodynamics through the part
//! of each mode's derivative outside the retained modes (the part inside only rotates the
//! basis of the same subspace and changes nothing), found through one bordered solve per mode
//! by the adjoint, so that every value then costs only bilinear forms of the energies.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use super::FlutterError;
use super::pk::FlutterPoint;
use super::strips::{ModalAero, Strip};
use super::theodorsen::theodorsen_with_derivative;
use super::track::{C64, CMatrix, CVector, null_vector};
use crate::basis::Jet;
use crate::model::Model;
use crate::sensitivity::{Parameters, parameter_forms};
use crate::solver::Solution;

/// The sensitivities of one station's values.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StationFlutterSensitivity {
    pub m: f64,
    pub me: f64,
    #[serde(rename = "Im")]
    pub im: f64,
    #[serde(rename = "EI")]
    pub ei: f64,
    #[serde(rename = "GJ")]
    pub gj: f64,
    pub chord: f64,
    pub ea: f64,
}

/// The sensitivities of one point mass's values.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PointMassFlutterSensitivity {
    pub mass: f64,
    pub me: f64,
    #[serde(rename = "Im")]
    pub im: f64,
    pub x: f64,
}

/// The fuselage's and the spring's.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct FuselageFlutterSensitivity {
    pub mass: f64,
    pub e: f64,
    pub pitch_inertia: f64,
    pub roll_inertia: f64,
    pub suspension_stiffness: f64,
}

/// Every logarithmic sensitivity `(p/V)(∂V/∂p)` of one flutter point's speed. Serialized as
/// `sensitivities` in `wingmodes flutter --json --sensitivities`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterSensitivities {
    /// The flutter point they belong to: speed, frequency (rad/s), branch.
    pub speed: f64,
    pub omega_rad_s: f64,
    pub branch: usize,
    /// `(ω/V)(∂V/∂ω)` is not a value: this is the derivative of the frequency instead,
    /// `(V/ω)(∂ω/∂V)` along the flutter boundary, for a reader who wants both.
    pub stations: Vec<StationFlutterSensitivity>,
    pub point_masses: Vec<PointMassFlutterSensitivity>,
    pub fuselage: FuselageFlutterSensitivity,
    /// To the air density: `(ρ/V)(∂V/∂ρ)`.
    pub density: f64,
}

/// A number with one derivative (forward-mode differentiation of the strip terms).
#[derive(Debug, Clone, Copy)]
struct Dual {
    v: f64,
    d: f64,
}

impl Dual {
    fn c(v: f64) -> Dual {
        Dual { v, d: 0.0 }
    }
    fn var(v: f64) -> Dual {
        Dual { v, d: 1.0 }
    }
}

impl std::ops::Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}

impl std::ops::Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}

impl std::ops::Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}

impl std::ops::Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, o: f64) -> Dual {
        Dual {
            v: self.v * o,
            d: self.d * o,
        }
    }
}

impl std::ops::Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        Dual {
            v: self.v / o.v,
            d: (self.d * o.v - self.v * o.d) / (o.v * o.v),
        }
    }
}

/// The six products of a strip: `(YY, YF, FY, FF, YY', FY')`, each the left vector's value
/// of the first kind times the right's of the second.
const PRODUCTS: usize = 6;

/// The coefficients of a strip's contribution to `pD + E` (without K) on the six products:
/// `c_t + p d_t`, as duals in one of the inputs.
fn strip_terms(
    modal: &ModalAero,
    s: &Strip,
    (b, a, om, vv): (Dual, Dual, Dual, Dual),
    c_and_dc: (C64, C64),
) -> ([Dual; PRODUCTS], [Dual; PRODUCTS]) {
    let rho = modal.density;
    let (nu_c, tau_c) = (modal.nu_c, modal.tau_c);
    let a0 = modal.lift_slope;
    let cos = modal.sweep.cos();
    let w = vv * (1.0 / modal.b_ref);
    let k = om / w;
    // The Prandtl–Glauert factor as a function of V (held at the limit beyond it).
    let pg = match modal.speed_of_sound {
        Some(sound) => {
            let m0 = vv.v * cos.abs() / sound;
            if m0 >= crate::model::MACH_LIMIT {
                Dual::c(modal.circulatory_scale(vv.v))
            } else {
                let beta2 = 1.0 - m0 * m0;
                let f = 1.0 / beta2.sqrt();
                // d/dV (1 − V²c²/a²)^(−½) = V c²/a² (…)^(−3/2).
                Dual {
                    v: f,
                    d: vv.d * vv.v * (cos / sound).powi(2) * f * f * f,
                }
            }
        }
        None => Dual::c(1.0),
    };
    let cn = b * b * (s.w * std::f64::consts::PI);
    let ba = b * a;
    let bb = b * b * (a * a + Dual::c(0.125));
    let bh = b * (Dual::c(0.5) - a);
    let mut c = [Dual::c(0.0); PRODUCTS];
    let mut d = [Dual::c(0.0); PRODUCTS];
    // Apparent mass: −ρω² N₀ in E, −ρW N₁ in D.
    let e0 = om * om * cn * (-rho);
    c[0] = c[0] + e0;
    c[1] = c[1] + e0 * ba;
    c[2] = c[2] + e0 * ba;
    c[3] = c[3] + e0 * bb;
    let d1 = w * cn * (-rho);
    d[1] = d[1] + d1 * nu_c;
    d[3] = d[3] - d1 * bh * nu_c;
    d[4] = d[4] - d1 * (2.0 * tau_c);
    d[5] = d[5] - d1 * ba * (2.0 * tau_c);
    // Circulatory: C at the strip's reduced frequency κ = k b / (b_ref cosΛ).
    let kappa = k * b * (1.0 / (modal.b_ref * cos));
    let (cv, dc) = c_and_dc;
    let re = Dual {
        v: cv.re,
        d: dc.re * kappa.d,
    };
    let im = Dual {
        v: cv.im,
        d: dc.im * kappa.d,
    };
    let cc = b * pg * (s.w * a0 * nu_c);
    let beta = b * (a + Dual::c(0.5));
    let gamma = b * (Dual::c(0.5) - a);
    // U·G1 and U·G2 on the products.
    let ug1 = [
        Dual::c(-1.0),
        gamma,
        Dual::c(0.0) - beta,
        beta * gamma,
        Dual::c(0.0),
        Dual::c(0.0),
    ];
    let ug2 = [
        Dual::c(0.0),
        Dual::c(nu_c),
        Dual::c(0.0),
        beta * nu_c,
        Dual::c(-tau_c),
        beta * (-tau_c),
    ];
    let (dre, dim) = (w * re * cc * (-rho), (w / k) * im * cc * (-rho));
    let (ere, eim) = (w * w * re * cc * (-rho), om * w * im * cc * rho);
    for t in 0..PRODUCTS {
        d[t] = d[t] + dre * ug1[t] + dim * ug2[t];
        c[t] = c[t] + ere * ug2[t] + eim * ug1[t];
    }
    (c, d)
}

/// A strip's six products of the left vector `l` and the right vector `r` (modal).
fn products(s: &Strip, l: &CVector, r: &CVector) -> [C64; PRODUCTS] {
    let dot = |m: &DVector<f64>, v: &CVector| -> C64 {
        m.iter().zip(v.iter()).map(|(a, b)| *b * *a).sum()
    };
    let (ly, lf) = (dot(&s.y, l), dot(&s.f, l));
    let (ry, rf, rp) = (dot(&s.y, r), dot(&s.f, r), dot(&s.yp, r));
    [ly * ry, ly * rf, lf * ry, lf * rf, ly * rp, lf * rp]
}

/// The flutter-speed sensitivities of `point` (a flutter point of `model` on `solution`, not
/// unstable from rest).
pub fn flutter_sensitivities(
    model: &Model,
    solution: &Solution,
    point: &FlutterPoint,
) -> Result<FlutterSensitivities, FlutterError> {
    let modal = ModalAero::new(model, solution)?;
    let n = modal.n();
    let (v, omega) = (point.speed, point.omega);
    let p = C64::new(0.0, omega);
    let (dm, em) = modal.pk_matrices(v, omega);
    let g: Vec<f64> = (0..n)
        .map(|i| modal.structural_damping[i] * modal.omega[i] * modal.omega[i])
        .collect();
    let f = CMatrix::from_fn(n, n, |i, j| {
        let mut z = p * dm[(i, j)] + em[(i, j)];
        if i == j {
            z += p * p + C64::new(0.0, g[i]);
        }
        z
    });
    let non_finite = FlutterError::NonFinite {
        what: "a flutter eigenvector",
    };
    let x = null_vector(&f).ok_or(non_finite.clone())?;
    let y = null_vector(&f.adjoint()).ok_or(non_finite)?;
    let yc = y.map(|z| z.conj());
    // a = yᴴ (2p I + D) x.
    let dx = CMatrix::from_fn(n, n, |i, j| C64::new(dm[(i, j)], 0.0)) * &x;
    let a = yc.dot(&(&x * (p * 2.0) + dx));

    // The strips: ∂/∂ω and ∂/∂V of yᴴ(pD + E)x, and the strip-wise derivatives in b and a.
    let ns = model.stations.len();
    let (mut c_om, mut c_v) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    let mut chord = vec![0.0; ns];
    let mut ea = vec![0.0; ns];
    let mut chord_c = vec![C64::new(0.0, 0.0); ns];
    let mut ea_c = vec![C64::new(0.0, 0.0); ns];
    let mut aero_value = C64::new(0.0, 0.0);
    let w_ref = v / modal.b_ref;
    let k_ref = omega / w_ref;
    let cos = modal.sweep.cos();
    let layout = solution.layout();
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let nf = nd + nt;
    // The motion and the left vector in the full coordinates, for the aerodynamic loads.
    let to_full = |z: &CVector| -> CVector {
        let mut out = CVector::zeros(nf);
        for (b, vec) in modal.vectors.iter().enumerate() {
            for i in 0..nf {
                out[i] += C64::new(vec[i], 0.0) * z[b];
            }
        }
        out
    };
    let (xf, yf) = (to_full(&x), to_full(&yc));
    let mut ax = CVector::zeros(nf);
    let mut aty = CVector::zeros(nf);
    let mut yr = vec![Jet::default(); nd];
    let mut pr = vec![Jet::default(); nt];
    let l = model.semispan;
    for s in modal.strips.iter() {
        let kappa = k_ref * s.b / (modal.b_ref * cos);
        let cdc = theodorsen_with_derivative(kappa);
        let prod = products(s, &yc, &x);
        let sum = |terms: &([Dual; PRODUCTS], [Dual; PRODUCTS]), deriv: bool| -> C64 {
            (0..PRODUCTS)
                .map(|t| {
                    let (c, d) = (terms.0[t], terms.1[t]);
                    let (cv, dv) = if deriv { (c.d, d.d) } else { (c.v, d.v) };
                    (C64::new(cv, 0.0) + p * dv) * prod[t]
                })
                .sum()
        };
        let (bc, ac, omc, vc) = (Dual::c(s.b), Dual::c(s.a), Dual::c(omega), Dual::c(v));
        let base = strip_terms(&modal, s, (bc, ac, omc, vc), cdc);
        aero_value += sum(&base, false);
        c_om += sum(
            &strip_terms(&modal, s, (bc, ac, Dual::var(omega), vc), cdc),
            true,
        );
        c_v += sum(
            &strip_terms(&modal, s, (bc, ac, omc, Dual::var(v)), cdc),
            true,
        );
        let db = sum(
            &strip_terms(&modal, s, (Dual::var(s.b), ac, omc, vc), cdc),
            true,
        );
        let da = sum(
            &strip_terms(&modal, s, (bc, Dual::var(s.a), omc, vc), cdc),
            true,
        );
        // b = c/2 and a = 2 ea − 1, each linear between the interval's two stations.
        let (k0, t) = (s.interval, s.t);
        chord_c[k0] += db * (0.5 * (1.0 - t));
        chord_c[k0 + 1] += db * (0.5 * t);
        ea_c[k0] += da * (2.0 * (1.0 - t));
        ea_c[k0 + 1] += da * (2.0 * t);
        // The loads on the full coordinates of the motion (A X) and of the left vector (Aᵀ Y).
        solution.basis().deflection_row(s.xi, &mut yr);
        solution.basis().twist_row(s.xi, &mut pr);
        let coef: Vec<C64> = (0..PRODUCTS)
            .map(|t| C64::new(base.0[t].v, 0.0) + p * base.1[t].v)
            .collect();
        let (mut ry, mut rf, mut rp) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        let (mut ly, mut lf) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        for (i, j) in yr.iter().enumerate() {
            ry += xf[i] * j.v;
            rp += xf[i] * (j.d1 / l);
            ly += yf[i] * j.v;
        }
        for (i, j) in pr.iter().enumerate() {
            rf += xf[nd + i] * j.v;
            lf += yf[nd + i] * j.v;
        }
        let load_y = coef[0] * ry + coef[1] * rf + coef[4] * rp;
        let load_f = coef[2] * ry + coef[3] * rf + coef[5] * rp;
        let back_y = coef[0] * ly + coef[2] * lf;
        let back_f = coef[1] * ly + coef[3] * lf;
        let back_p = coef[4] * ly + coef[5] * lf;
        for (i, j) in yr.iter().enumerate() {
            ax[i] += load_y * j.v;
            aty[i] += back_y * j.v + back_p * (j.d1 / l);
        }
        for (i, j) in pr.iter().enumerate() {
            ax[nd + i] += load_f * j.v;
            aty[nd + i] += back_f * j.v;
        }
    }
    // The strips sum to what the p-k matrices give (a self-check of the derivatives' base).
    let kx = CVector::from_fn(n, |i, _| x[i] * (modal.omega[i] * modal.omega[i]));
    let pk_value =
        yc.dot(&(CMatrix::from_fn(n, n, |i, j| p * dm[(i, j)] + em[(i, j)]) * &x)) - yc.dot(&kx);
    debug_assert!(
        (pk_value - aero_value).norm() <= 1e-6 * pk_value.norm().max(aero_value.norm()),
        "strip sum {aero_value} vs p-k matrices {pk_value}"
    );

    // dV/dθ from b_θ: [Re(ia + c), Re b_V; Im(ia + c), Im b_V] [dω; dV] = −[Re b_θ; Im b_θ].
    let col = C64::new(0.0, 1.0) * a + c_om;
    let det = col.re * c_v.im - c_v.re * col.im;
    let dv = |b: C64| -> f64 { -(col.re * b.im - col.im * b.re) / det };
    for k in 0..ns {
        chord[k] = dv(chord_c[k]);
        ea[k] = dv(ea_c[k]);
    }
    // The density enters the aerodynamics in proportion.
    let density = if modal.density > 0.0 {
        dv(aero_value / modal.density) * modal.density / v
    } else {
        0.0
    };

    // The structural values.
    let pars = Parameters::of(model);
    let mut b_struct = vec![C64::new(0.0, 0.0); pars.len()];
    let add = |acc: &mut Vec<C64>, forms: &[C64], mass: C64, stiffness: C64| {
        for (i, f) in forms.iter().enumerate() {
            acc[i] += *f
                * if pars.is_stiffness(i) {
                    stiffness
                } else {
                    mass
                };
        }
    };
    let one = C64::new(1.0, 0.0);
    // The structure's own: (Φȳ)ᵀ (p² ∂M + ∂K) (Φx).
    add(
        &mut b_struct,
        &parameter_forms(model, solution, &yf, &xf),
        p * p,
        one,
    );
    let phi: Vec<CVector> = modal
        .vectors
        .iter()
        .map(|q| q.map(|z| C64::new(z, 0.0)))
        .collect();
    let lambda: Vec<f64> = modal.omega.iter().map(|w| w * w).collect();
    let elastic: Vec<usize> = (0..n).filter(|&b| !modal.rigid[b]).collect();
    // Structural damping: i g_b ȳ_b x_b ∂λ_b, and the in-span rotation of the modes.
    if g.iter().any(|&x| x != 0.0) {
        for &bb in &elastic {
            let forms = parameter_forms(model, solution, &phi[bb], &phi[bb]);
            let w = C64::new(0.0, modal.structural_damping[bb]) * y[bb].conj() * x[bb];
            add(&mut b_struct, &forms, w * (-lambda[bb]), w);
            for &j in &elastic {
                if g[j] == 0.0 {
                    continue;
                }
                let pair = y[j].conj() * x[bb] + y[bb].conj() * x[j];
                let wj = C64::new(0.0, -g[j]) * pair;
                if j == bb {
                    // C_bb = −½ φ_bᵀ ∂M φ_b.
                    add(&mut b_struct, &forms, wj * -0.5, C64::new(0.0, 0.0));
                } else {
                    let cross = parameter_forms(model, solution, &phi[j], &phi[bb]);
                    let s = 1.0 / (lambda[bb] - lambda[j]);
                    add(&mut b_struct, &cross, wj * (-lambda[bb] * s), wj * s);
                }
            }
        }
    }
    // The aerodynamics through the modes' derivatives outside the retained ones.
    let t = solution.reduction().t();
    let (mf, kf) = (solution.system().m(), solution.system().k());
    let (mr, kr) = (t.transpose() * mf * t, t.transpose() * kf * t);
    let nr = mr.nrows();
    let mr_inv = mr.clone().cholesky().ok_or(FlutterError::NonFinite {
        what: "the reduced mass matrix's factor",
    })?;
    let phi_r: Vec<DVector<f64>> = modal
        .vectors
        .iter()
        .map(|q| mr_inv.solve(&(t.transpose() * (mf * q))))
        .collect();
    let mphi = DMatrix::from_fn(nr, n, |i, j| (&mr * &phi_r[j])[i]);
    for &bb in &elastic {
        let z: CVector = &ax * y[bb].conj() + &aty * x[bb];
        let zeta = t.transpose().map(|v| C64::new(v, 0.0)) * z;
        let m = nr + n;
        let mut bmat = DMatrix::zeros(m, m);
        for i in 0..nr {
            for j in 0..nr {
                bmat[(i, j)] = kr[(i, j)] - lambda[bb] * mr[(i, j)];
            }
            for j in 0..n {
                bmat[(i, nr + j)] = mphi[(i, j)];
                bmat[(nr + j, i)] = mphi[(i, j)];
            }
        }
        let lu = bmat.lu();
        let solve_part = |rhs: DVector<f64>| lu.solve(&rhs);
        let mut re = DVector::zeros(m);
        let mut im = DVector::zeros(m);
        for i in 0..nr {
            re[i] = zeta[i].re;
            im[i] = zeta[i].im;
        }
        let (Some(mu_re), Some(mu_im)) = (solve_part(re), solve_part(im)) else {
            return Err(FlutterError::NonFinite {
                what: "a modal derivative",
            });
        };
        let mu = CVector::from_fn(nr, |i, _| C64::new(mu_re[i], mu_im[i]));
        // ν = μ − Φ_r (Φ_rᵀ M_r μ), then N = T ν in the full coordinates.
        let mut nu = mu.clone();
        for j in 0..n {
            let c: C64 = (0..nr).map(|i| mu[i] * mphi[(i, j)]).sum();
            for i in 0..nr {
                nu[i] -= c * phi_r[j][i];
            }
        }
        let nf_vec = t.map(|v| C64::new(v, 0.0)) * nu;
        let forms = parameter_forms(model, solution, &nf_vec, &phi[bb]);
        add(
            &mut b_struct,
            &forms,
            C64::new(lambda[bb], 0.0),
            C64::new(-1.0, 0.0),
        );
    }
    let log = |idx: usize| -> f64 {
        let value = pars.value(model, idx);
        let s = dv(b_struct[idx]) * value / v;
        s + 0.0
    };
    let stations: Vec<StationFlutterSensitivity> = (0..ns)
        .map(|k| {
            let st = &model.stations[k];
            StationFlutterSensitivity {
                m: log(pars.station(k, 0)),
                me: log(pars.station(k, 1)),
                im: log(pars.station(k, 2)),
                ei: log(pars.station(k, 3)),
                gj: log(pars.station(k, 4)),
                chord: chord[k] * st.chord.unwrap_or(0.0) / v + 0.0,
                ea: ea[k] * st.ea.unwrap_or(0.0) / v + 0.0,
            }
        })
        .collect();
    let point_masses = (0..model.point_masses.len())
        .map(|i| PointMassFlutterSensitivity {
            mass: log(pars.point_mass(i, 0)),
            me: log(pars.point_mass(i, 1)),
            im: log(pars.point_mass(i, 2)),
            x: log(pars.point_mass(i, 3)),
        })
        .collect();
    let fuselage = FuselageFlutterSensitivity {
        mass: log(pars.fuselage(0)),
        e: log(pars.fuselage(1)),
        pitch_inertia: log(pars.fuselage(2)),
        roll_inertia: log(pars.fuselage(3)),
        suspension_stiffness: log(pars.spring()),
    };
    let _ = Complex::new(0.0, 0.0);
    Ok(FlutterSensitivities {
        speed: v,
        omega_rad_s: omega,
        branch: point.branch,
        stations,
        point_masses,
        fuselage,
        density,
    })
}
