//! Static divergence of the restrained (cantilever) wing (`docs/method.md` §"Divergence").
//!
//! In steady flow the aerodynamic forces are the k → 0 limit of the circulatory terms
//! (C = 1), proportional to the dynamic pressure `q = ½ρV²`: `lim ω² A(k) = q A₀`. The wing
//! diverges at the lowest positive `q` with `det(K − q A₀) = 0`, i.e. the largest positive real
//! eigenvalue `μ = 1/q` of `K^{-1/2} A₀ K^{-1/2}`. A complex or negative `μ` is no divergence
//! (a swept-back wing often has none). In the free cases `K` is singular and rigid branches
//! reach zero frequency for reasons that have nothing to do with divergence, so only the
//! cantilever case is treated.
//!
//! For a uniform unswept wing the torsion block decouples statically (bending deflection
//! produces no steady lift), and with the exact first torsion mode the result is the classical
//! `q_D = (π/2L)² GJ / (a₀ c e)`, `e` the distance from the quarter chord aft to the elastic
//! axis; a coupled modal basis converges to it as modes are added.

use serde::Serialize;

use super::FlutterError;
use super::strips::ModalAero;
use super::track::eigenvalues_real;

/// A divergence point. Serialized as in `wingmodes flutter --json`: `speed`,
/// `dynamic_pressure`, and `mach` in a compressible analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Divergence {
    pub speed: f64,
    /// `q = ½ρV²`.
    pub dynamic_pressure: f64,
    /// The free-stream Mach number there (`None`: incompressible analysis).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mach: Option<f64>,
}

/// The lowest positive divergence dynamic pressure, whatever the density (`None`: no
/// divergence at any speed). Cantilever case only.
pub fn divergence_pressure(modal: &ModalAero) -> Result<Option<f64>, FlutterError> {
    let rigid = modal.rigid_count();
    if rigid > 0 {
        return Err(FlutterError::NeedsCantilever {
            what: "divergence",
            case: modal.case,
            rigid,
        });
    }
    let n = modal.n();
    let a0 = modal.static_stiffness();
    let s: Vec<f64> = modal.omega.iter().map(|w| 1.0 / w).collect();
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| s[i] * a0[(i, j)] * s[j]);
    let mu = eigenvalues_real(m, "divergence eigenproblem")?;
    let largest = mu.iter().map(|z| z.norm()).fold(0.0, f64::max);
    if largest == 0.0 {
        return Ok(None);
    }
    let best = mu
        .iter()
        .filter(|z| z.im.abs() <= 1e-9 * largest && z.re > 1e-12 * largest)
        .map(|z| z.re)
        .fold(0.0, f64::max);
    Ok((best > 0.0).then(|| 1.0 / best))
}

/// The divergence speed if it lies at or below `speed_max` (and the density is positive). With
/// compressibility the static aerodynamic stiffness scales with `β⁻¹ = 1/√(1 − M_n²)`, so the
/// divergence pressure of incompressible flow `q₀` becomes `q₀ β`, and the speed solves
/// `½ρV² = q₀ √(1 − V² cos²Λ / a²)`: with `x = V²`, `(ρ/2)² x² + q₀² (cos²Λ/a²) x − q₀² = 0`
/// (`docs/method.md` §"Compressibility").
pub fn divergence(modal: &ModalAero, speed_max: f64) -> Result<Option<Divergence>, FlutterError> {
    let Some(q0) = divergence_pressure(modal)? else {
        return Ok(None);
    };
    if modal.density <= 0.0 {
        return Ok(None);
    }
    let rho = modal.density;
    let speed = match modal.speed_of_sound {
        None => (2.0 * q0 / rho).sqrt(),
        Some(a) => {
            let c2 = modal.sweep.cos().powi(2) / (a * a);
            let (qa, qb, qc) = (0.25 * rho * rho, q0 * q0 * c2, -q0 * q0);
            // The positive root, in the form that does not cancel.
            let x = 2.0 * (-qc) / (qb + (qb * qb - 4.0 * qa * qc).sqrt());
            x.sqrt()
        }
    };
    // The static correction is held at the Mach limit (as the p-k march's is).
    if modal
        .normal_mach(speed)
        .is_some_and(|m| m > crate::model::MACH_LIMIT)
    {
        return Ok(None);
    }
    let q = 0.5 * rho * speed * speed;
    Ok(
        (speed.is_finite() && speed <= speed_max).then_some(Divergence {
            speed,
            dynamic_pressure: q,
            mach: modal.mach(speed),
        }),
    )
}
