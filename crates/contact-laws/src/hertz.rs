//! Hertz contact analytics (Johnson, *Contact Mechanics*, 1985, ch. 3–4; SPEC.md §3.1–3.2).
//!
//! * Point contact (sphere on flat), load P (N):
//!   a = (3PR*/(4E*))^{1/3}, p0 = 3P/(2πa²), δ = a²/R*, edge tension σ_r = (1 − 2ν)p0/3,
//!   maximum subsurface shear τ1 on the axis from σ_z/p0 = −1/(1+ζ²),
//!   σ_r/p0 = −(1+ν)[1 − ζ atan(1/ζ)] + 1/(2(1+ζ²)), ζ = z/a (Johnson eq. 3.45).
//! * Line contact (cylinder on flat, 2D discs), load P' per unit length (N/m):
//!   b = √(4P'R*/(πE*)), p0 = 2P'/(πb), τ1 from σ_x/p0 = −[(1+2ζ²)/√(1+ζ²) − 2ζ],
//!   σ_z/p0 = −1/√(1+ζ²), ζ = z/b: 0.3003 p0 at 0.7862 b, independent of ν. A frictionless
//!   line contact has no tensile surface stress, and no unique P'–δ relation (Johnson §5.6).
//! * Cone crack (Lawn's relation for a well-developed cone crack, the form of the TBC study's
//!   eq. 18, whose exact typography is not in our copy): P / c^{3/2} = K_IC / χ, so
//!   c = (χ P / K_IC)^{2/3}.
//!
//! E* is the standard 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2: for WC on LZO it gives 144.49 GPa, not
//! the study's 133.43 GPa, which no standard variant reproduces (SPEC.md HZ-1, §2.5).

use serde::Serialize;

/// Contact geometry of the analytics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HertzGeometry {
    /// Sphere on flat (3D point contact); load in N.
    Point,
    /// Cylinder on flat (2D line contact); load per unit length in N/m.
    Line,
}

/// Results of a Hertz analysis, SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HertzResult {
    /// Effective modulus E* (Pa).
    pub effective_modulus: f64,
    /// Contact radius a (point) or half-width b (line) (m).
    pub contact_radius: f64,
    /// Maximum pressure p0 (Pa).
    pub max_pressure: f64,
    /// Mean pressure (Pa).
    pub mean_pressure: f64,
    /// Maximum tensile stress, at the contact edge (Pa); 0 for a line contact.
    pub max_tensile_stress: f64,
    /// Maximum subsurface shear stress τ1 (Pa).
    pub max_shear_stress: f64,
    /// Depth of τ1 below the surface (m).
    pub max_shear_depth: f64,
    /// Indentation δ = a²/R* (m); none for a line contact.
    pub indentation: Option<f64>,
    /// Cone-crack length c (m) when K_IC and χ are given.
    pub cone_crack_length: Option<f64>,
}

/// Maximise f on [lo, hi] by golden-section search (f unimodal there).
fn maximise(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    for _ in 0..200 {
        if f(x1) > f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
        x1 = hi - g * (hi - lo);
        x2 = lo + g * (hi - lo);
    }
    let x = 0.5 * (lo + hi);
    (f(x), x)
}

/// Maximum of τ1/p0 on the axis of a point contact and its depth z/a, for Poisson ratio ν.
pub fn point_max_shear(nu: f64) -> (f64, f64) {
    let tau = |z: f64| {
        let sz = -1.0 / (1.0 + z * z);
        let sr = -(1.0 + nu) * (1.0 - z * (1.0 / z).atan()) + 0.5 / (1.0 + z * z);
        0.5 * (sz - sr).abs()
    };
    maximise(tau, 0.05, 2.0)
}

/// Maximum of τ1/p0 under a line contact and its depth z/b (independent of ν).
pub fn line_max_shear() -> (f64, f64) {
    let tau = |z: f64| {
        let root = (1.0 + z * z).sqrt();
        let sx = -((1.0 + 2.0 * z * z) / root - 2.0 * z);
        let sz = -1.0 / root;
        0.5 * (sx - sz).abs()
    };
    maximise(tau, 0.05, 3.0)
}

/// Cone-crack length c = (χ P / K_IC)^{2/3} (m) for load P (N), K_IC (Pa·√m), χ (–).
pub fn cone_crack_length(load: f64, fracture_toughness: f64, chi: f64) -> f64 {
    (chi * load / fracture_toughness).powf(2.0 / 3.0)
}

/// Hertz analysis of a contact of effective radius R* (m) and modulus E* (Pa) under `load`
/// (N for a point, N/m for a line); `nu` is the Poisson ratio of the body whose stresses are
/// reported (the sample); `crack` = (K_IC, χ).
pub fn analyse(
    geometry: HertzGeometry,
    load: f64,
    effective_radius: f64,
    effective_modulus: f64,
    nu: f64,
    crack: Option<(f64, f64)>,
) -> HertzResult {
    let (r, e) = (effective_radius, effective_modulus);
    let p = load.max(0.0);
    let cone_crack_length = crack.map(|(k, chi)| cone_crack_length(p, k, chi));
    match geometry {
        HertzGeometry::Point => {
            let a = (3.0 * p * r / (4.0 * e)).cbrt();
            let p0 = if a > 0.0 {
                3.0 * p / (2.0 * std::f64::consts::PI * a * a)
            } else {
                0.0
            };
            let (tau, depth) = point_max_shear(nu);
            HertzResult {
                effective_modulus: e,
                contact_radius: a,
                max_pressure: p0,
                mean_pressure: 2.0 * p0 / 3.0,
                max_tensile_stress: (1.0 - 2.0 * nu) * p0 / 3.0,
                max_shear_stress: tau * p0,
                max_shear_depth: depth * a,
                indentation: Some(a * a / r),
                cone_crack_length,
            }
        }
        HertzGeometry::Line => {
            let b = (4.0 * p * r / (std::f64::consts::PI * e)).sqrt();
            let p0 = if b > 0.0 {
                2.0 * p / (std::f64::consts::PI * b)
            } else {
                0.0
            };
            let (tau, depth) = line_max_shear();
            HertzResult {
                effective_modulus: e,
                contact_radius: b,
                max_pressure: p0,
                mean_pressure: std::f64::consts::PI * p0 / 4.0,
                max_tensile_stress: 0.0,
                max_shear_stress: tau * p0,
                max_shear_depth: depth * b,
                indentation: None,
                cone_crack_length,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SPEC.md HZ-3 and HZ-5: τ1 = 0.3146 p0 at 0.4742a (ν = 0.28), 0.3100 p0 at 0.4809a
    /// (ν = 0.30); line: 0.3003 p0 at 0.7862b. Tolerance 1e-3 relative.
    #[test]
    fn analytic_subsurface_shear_maxima() {
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let (t, z) = point_max_shear(0.28);
        assert!(rel(t, 0.3146) < 1e-3 && rel(z, 0.4742) < 1e-3, "{t} {z}");
        let (t, z) = point_max_shear(0.30);
        assert!(rel(t, 0.3100) < 1e-3 && rel(z, 0.4809) < 1e-3, "{t} {z}");
        let (t, z) = line_max_shear();
        assert!(rel(t, 0.3003) < 1e-3 && rel(z, 0.7862) < 1e-3, "{t} {z}");
    }
}
