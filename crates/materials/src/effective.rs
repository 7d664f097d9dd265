//! Effective contact properties (Johnson 1985; docs/VALIDATION.md "Conventions").
//!
//! * 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2 (a rigid counter-face drops its term)
//! * 1/G* = (2 − ν1)/G1 + (2 − ν2)/G2 (Mindlin)
//! * 1/R* = 1/R1 + 1/R2, m* = m1 m2 / (m1 + m2) (an infinite mass or radius drops out)

use crate::Material;

/// Effective (contact) modulus E* (Pa). Pass `None` for a rigid counter-face.
pub fn effective_modulus(a: &Material, b: Option<&Material>) -> f64 {
    let term = |m: &Material| (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
    1.0 / (term(a) + b.map_or(0.0, term))
}

/// Effective shear modulus G* of Mindlin's tangential stiffness (Pa); `None` = rigid.
pub fn effective_shear_modulus(a: &Material, b: Option<&Material>) -> f64 {
    let term = |m: &Material| (2.0 - m.poisson_ratio) / m.shear_modulus();
    1.0 / (term(a) + b.map_or(0.0, term))
}

/// Effective radius R* (m); an infinite radius (a flat) gives R* = the other radius.
pub fn effective_radius(r1: f64, r2: f64) -> f64 {
    if r2.is_infinite() {
        return r1;
    }
    if r1.is_infinite() {
        return r2;
    }
    r1 * r2 / (r1 + r2)
}

/// Effective mass m* (kg); an infinite mass (a wall, a fixed body) gives the other mass.
pub fn effective_mass(m1: f64, m2: f64) -> f64 {
    if m2.is_infinite() {
        return m1;
    }
    if m1.is_infinite() {
        return m2;
    }
    m1 * m2 / (m1 + m2)
}

/// Rayleigh time step dt_R = π R √(ρ/G) / (0.1631 ν + 0.8766) (s), for a particle of radius
/// R (m) of this material (LIGGGHTS `fix check/timestep/gran`; docs/VALIDATION.md EX-5).
pub fn rayleigh_time_step(material: &Material, radius: f64) -> f64 {
    std::f64::consts::PI * radius * (material.density / material.shear_modulus()).sqrt()
        / (0.1631 * material.poisson_ratio + 0.8766)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalogue;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// docs/VALIDATION.md HZ-1: WC on LZO, standard formula, E* = 144.491 GPa (ν1 = 0.30), tol 1e-6
    /// on the quoted digits.
    #[test]
    fn analytic_effective_modulus_wc_on_lzo() {
        let wc = Material::new("WC", 550e9, 0.30, 15600.0);
        let lzo = Material::new("LZO", 175e9, 0.28, 6050.0);
        assert!(rel(effective_modulus(&wc, Some(&lzo)), 144.491e9) < 5e-6);
        let wc23 = Material::new("WC", 550e9, 0.23, 15600.0);
        assert!(rel(effective_modulus(&wc23, Some(&lzo)), 143.097e9) < 5e-6);
    }

    /// docs/VALIDATION.md EX-5, glass R = 10 mm: dt_R = 1.2928e-5 s (all six materials are the EX-5
    /// validation case, crates/validation).
    #[test]
    fn analytic_rayleigh_time_step_glass() {
        let got = rayleigh_time_step(&catalogue::co_glass(), 0.010);
        assert!(rel(got, 1.2928e-5) < 5e-5, "{got}");
    }

    #[test]
    fn rigid_counterface_drops_its_term() {
        let al = catalogue::co_aluminium_alloy_t2();
        // SPEC CO-2a: E* = 76.923 GPa
        assert!(rel(effective_modulus(&al, None), 76.923e9) < 1e-5);
        assert_eq!(effective_mass(2.0, f64::INFINITY), 2.0);
        assert_eq!(effective_radius(0.1, f64::INFINITY), 0.1);
    }
}
