//! Adhesive contact of a sphere on a flat beyond DMT: the JKR curve (Johnson, Kendall &
//! Roberts 1971), its pull-off under load and under displacement control found on the curve
//! itself, the multi-asperity inversion of an AFM pull-off, and Tabor's parameter that tells
//! which model applies (docs/VALIDATION.md §3.8, AD-2 … AD-5).

use std::f64::consts::PI;

/// JKR load P(a) = 4E*a³/(3R) − √(8πW E* a³) (N) at contact radius a (m).
pub fn jkr_load(a: f64, radius: f64, modulus: f64, work: f64) -> f64 {
    4.0 * modulus * a.powi(3) / (3.0 * radius) - (8.0 * PI * work * modulus * a.powi(3)).sqrt()
}

/// JKR approach δ(a) = a²/R − √(2πW a / E*) (m) at contact radius a (m).
pub fn jkr_approach(a: f64, radius: f64, modulus: f64, work: f64) -> f64 {
    a * a / radius - (2.0 * PI * work * a / modulus).sqrt()
}

/// Contact radius at zero load, a₀ = (9πW R²/(2E*))^{1/3} (m).
pub fn jkr_zero_load_radius(radius: f64, modulus: f64, work: f64) -> f64 {
    (9.0 * PI * work * radius * radius / (2.0 * modulus)).cbrt()
}

/// A point of the JKR curve where a pull-off happens.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PullOff {
    /// Force at pull-off (N, negative: tensile).
    pub force: f64,
    /// Contact radius there (m).
    pub contact_radius: f64,
    /// Approach there (m, negative: the surfaces apart).
    pub approach: f64,
}

/// The root of an increasing function on (0, hi] by bisection, to the last bit.
fn increasing_root(f: impl Fn(f64) -> f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, hi);
    while hi - lo > f64::EPSILON * hi {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Pull-off under load control: the most tensile load on the JKR curve (the contact
/// jumps apart there), where dP/da = 0. Closed form: −(3/2)πW R at a₀/4^{1/3}.
pub fn jkr_pull_off_load_control(radius: f64, modulus: f64, work: f64) -> PullOff {
    let a0 = jkr_zero_load_radius(radius, modulus, work);
    // dP/da = 4E*a²/R − (3/2)√(8πW E* a): negative, then positive, on (0, a₀]
    let slope =
        |a: f64| 4.0 * modulus * a * a / radius - 1.5 * (8.0 * PI * work * modulus * a).sqrt();
    let a = increasing_root(slope, a0);
    PullOff {
        force: jkr_load(a, radius, modulus, work),
        contact_radius: a,
        approach: jkr_approach(a, radius, modulus, work),
    }
}

/// Pull-off under displacement (fixed-grip) control: the most negative approach on the JKR
/// curve, where dδ/da = 0. Closed form: −(5/6)πW R at δ = −(3/4)(π²W²R/E*²)^{1/3}.
pub fn jkr_pull_off_fixed_grip(radius: f64, modulus: f64, work: f64) -> PullOff {
    let a0 = jkr_zero_load_radius(radius, modulus, work);
    // dδ/da = 2a/R − ½√(2πW/(E* a)): negative, then positive, on (0, a₀]
    let slope = |a: f64| 2.0 * a / radius - 0.5 * (2.0 * PI * work / (modulus * a)).sqrt();
    let a = increasing_root(slope, a0);
    PullOff {
        force: jkr_load(a, radius, modulus, work),
        contact_radius: a,
        approach: jkr_approach(a, radius, modulus, work),
    }
}

/// Work of adhesion from a pull-off shared by several asperity contacts in parallel
/// (Derjaguin): W = F_ad / (2π Σ R*_i) (J/m²).
pub fn work_of_adhesion_asperities(pull_off_force: f64, radii: &[f64]) -> f64 {
    pull_off_force / (2.0 * PI * radii.iter().sum::<f64>())
}

/// Tabor's parameter μ_T = (R W² / (E*² z₀³))^{1/3} (dimensionless), z₀ the equilibrium
/// separation (m, ≈ 0.3 nm).
pub fn tabor_parameter(radius: f64, work: f64, modulus: f64, z0: f64) -> f64 {
    (radius * work * work / (modulus * modulus * z0.powi(3))).cbrt()
}

/// The adhesion model a Tabor parameter calls for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdhesionRegime {
    /// μ_T < 0.1: stiff, small, weakly adhesive (DMT).
    Dmt,
    /// 0.1 ≤ μ_T ≤ 5: between (Maugis–Dugdale).
    MaugisDugdale,
    /// μ_T > 5: compliant, large, strongly adhesive (JKR).
    Jkr,
}

/// Johnson & Greenwood (1997): DMT below 0.1, JKR above 5.
pub fn adhesion_regime(tabor: f64) -> AdhesionRegime {
    if tabor < 0.1 {
        AdhesionRegime::Dmt
    } else if tabor > 5.0 {
        AdhesionRegime::Jkr
    } else {
        AdhesionRegime::MaugisDugdale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jkr_pull_offs_match_their_closed_forms() {
        let (r, e, w) = (1e-5, 1e9, 0.1);
        let p = jkr_pull_off_load_control(r, e, w);
        assert!((p.force / (-1.5 * PI * w * r) - 1.0).abs() < 1e-9);
        let a0 = jkr_zero_load_radius(r, e, w);
        assert!((p.contact_radius / (a0 / 4f64.cbrt()) - 1.0).abs() < 1e-6);
        let g = jkr_pull_off_fixed_grip(r, e, w);
        assert!((g.force / (-5.0 / 6.0 * PI * w * r) - 1.0).abs() < 1e-9);
        let dc = -0.75 * (PI * PI * w * w * r / (e * e)).cbrt();
        assert!((g.approach / dc - 1.0).abs() < 1e-9);
    }

    #[test]
    fn tabor_regimes() {
        assert_eq!(
            adhesion_regime(tabor_parameter(20e-9, 0.1, 100e9, 0.3e-9)),
            AdhesionRegime::Dmt
        );
        assert_eq!(
            adhesion_regime(tabor_parameter(10e-6, 0.1, 1e9, 0.3e-9)),
            AdhesionRegime::Jkr
        );
    }
}
