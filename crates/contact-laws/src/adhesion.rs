//! Adhesive contact of a sphere on a flat beyond DMT: the JKR curve (Johnson, Kendall &
//! Roberts 1971), its pull-off under load and under displacement control found on the curve
//! itself, the multi-asperity inversion of an AFM pull-off, and Tabor's parameter that tells
//! which model applies (SPEC.md §3.8, AD-2 … AD-5).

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

/// The minimum of f on (0, hi] by golden sections (f unimodal there).
fn golden_minimum(f: impl Fn(f64) -> f64, hi: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (0.0, hi);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    for _ in 0..200 {
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - g * (b - a);
        d = a + g * (b - a);
    }
    0.5 * (a + b)
}

/// Pull-off under load control: the most tensile load on the JKR curve (the contact
/// jumps apart there). Closed form: −(3/2)πW R at a₀/4^{1/3}.
pub fn jkr_pull_off_load_control(radius: f64, modulus: f64, work: f64) -> PullOff {
    let a0 = jkr_zero_load_radius(radius, modulus, work);
    let a = golden_minimum(|a| jkr_load(a, radius, modulus, work), a0);
    PullOff {
        force: jkr_load(a, radius, modulus, work),
        contact_radius: a,
        approach: jkr_approach(a, radius, modulus, work),
    }
}

/// Pull-off under displacement (fixed-grip) control: the most negative approach on the JKR
/// curve (dδ/da = 0). Closed form: −(5/6)πW R at δ = −(3/4)(π²W²R/E*²)^{1/3}.
pub fn jkr_pull_off_fixed_grip(radius: f64, modulus: f64, work: f64) -> PullOff {
    let a0 = jkr_zero_load_radius(radius, modulus, work);
    let a = golden_minimum(|a| jkr_approach(a, radius, modulus, work), a0);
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
