//! Critical time step of the explicit scheme (docs/VALIDATION.md EX-2, EX-5; §3.7).
//!
//! Velocity Verlet is stable for an undamped oscillator iff ω h < 2, ω = √(k/m*); with a
//! dashpot of damping ratio ζ the limit is h_c = (2/ω)(√(1+ζ²) − ζ). For each material pair
//! the lightest particles set m*; the tangential mode couples rotation, with
//! 1/m_t = 1/m_a + 1/m_b + r_a²/I_a + r_b²/I_b. Hertz stiffness grows with overlap: it is
//! taken at δ = 2 % of R*, and the Rayleigh time step is reported beside it.

use tribodem_contact_laws::ContactLaw;

/// The lightest particle of a material (kg, m, kg·m²), or a wall (infinite mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lightest {
    /// Mass (kg); infinite for a wall.
    pub mass: f64,
    /// Radius (m); infinite for a wall.
    pub radius: f64,
    /// Moment of inertia (kg·m²); infinite for a wall.
    pub inertia: f64,
}

/// Critical time step (s) of one law between two bodies, with its limiting mode.
pub fn pair_critical_time_step(
    law: &dyn ContactLaw,
    a: Lightest,
    b: Lightest,
) -> (f64, &'static str) {
    let inv = |m: f64| if m.is_finite() { 1.0 / m } else { 0.0 };
    let inv_mass = inv(a.mass) + inv(b.mass);
    if inv_mass == 0.0 {
        return (f64::INFINITY, "none");
    }
    let m_star = 1.0 / inv_mass;
    let r_star = if b.radius.is_finite() {
        a.radius * b.radius / (a.radius + b.radius)
    } else {
        a.radius
    };
    let k = law.stiffness(r_star, m_star, 0.02 * r_star);
    let omega_n = (k.normal * inv_mass).sqrt();
    let zeta = k.damping_ratio.max(0.0);
    let normal = if omega_n > 0.0 {
        (2.0 / omega_n) * ((1.0 + zeta * zeta).sqrt() - zeta)
    } else {
        f64::INFINITY
    };
    let rot = |m: Lightest| {
        if m.inertia.is_finite() {
            m.radius * m.radius / m.inertia
        } else {
            0.0
        }
    };
    let omega_t = (k.tangential * (inv_mass + rot(a) + rot(b))).sqrt();
    let tangential = if omega_t > 0.0 {
        2.0 / omega_t
    } else {
        f64::INFINITY
    };
    if tangential < normal {
        (tangential, "tangential")
    } else {
        (normal, "normal")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tribodem_contact_laws::*;
    use tribodem_materials::Material;

    /// docs/VALIDATION.md EX-2: undamped m–k oscillator: h_c = 2√(m*/k).
    #[test]
    fn analytic_critical_step_of_linear_spring() {
        let m = Material::new("a", 1e9, 0.3, 1000.0);
        let ctx = PairContext::new("a", &m, "a", Some(&m));
        let law = ComposedLaw::new(
            &NormalSpec::Hooke { stiffness: 1e4 },
            &DampingSpec::None,
            &TangentialSpec::None,
            &RollingSpec::None,
            &ctx,
        )
        .unwrap();
        let p = Lightest {
            mass: 2.0,
            radius: 0.1,
            inertia: 0.01,
        };
        let (h, mode) = pair_critical_time_step(&law, p, p);
        assert!((h - 2.0 * (1.0f64 / 1e4).sqrt()).abs() < 1e-15, "{h}");
        assert_eq!(mode, "normal");
    }
}
