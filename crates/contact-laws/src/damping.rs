//! Mappings between a restitution coefficient and the damping of a contact law.

/// Damping ratio ζ of a linear spring–dashpot that gives restitution e:
/// ζ = −ln e / √(π² + ln² e) (SPEC.md EX-3; valid without tensile clipping).
pub fn lsd_damping_ratio(restitution: f64) -> f64 {
    if restitution <= 0.0 {
        return 1.0;
    }
    let l = restitution.ln();
    -l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

/// Restitution of a linear spring–dashpot of damping ratio ζ < 1:
/// e = exp(−π ζ / √(1 − ζ²)) (SPEC.md EX-3).
pub fn lsd_restitution(damping_ratio: f64) -> f64 {
    (-std::f64::consts::PI * damping_ratio / (1.0 - damping_ratio * damping_ratio).sqrt()).exp()
}

/// Thornton et al. (2013) damping factor γ(e) for Hertz contact with viscous damping
/// F_d = −2 γ √(m* S_n) v_n, S_n = 2 E* √(R* δ), and the total normal force clipped ≥ 0
/// (the polynomial used by YADE's Chung & Ooi scripts; SPEC.md §3.7, EX-4):
/// α = Σ_{i=1}^{10} h_i eⁱ, γ = √(1 / (1 − (1 + e)² exp(α)) − 1).
pub fn thornton_gamma(restitution: f64) -> f64 {
    const H: [f64; 10] = [
        -6.918798, -16.41105, 146.8049, -796.4559, 2928.711, -7206.864, 11494.29, -11342.18,
        6276.757, -1489.915,
    ];
    let e = restitution;
    if e >= 1.0 {
        return 0.0;
    }
    let alpha: f64 = H
        .iter()
        .enumerate()
        .map(|(i, h)| h * e.powi(i as i32 + 1))
        .sum();
    (1.0 / (1.0 - (1.0 + e).powi(2) * alpha.exp()) - 1.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SPEC.md EX-3: ζ(0.2) = 0.45595, ζ(0.5) = 0.21545, ζ(0.8) = 0.07085, ζ(0.98) = 0.00643.
    #[test]
    fn analytic_lsd_damping_ratio() {
        for (e, z) in [(0.2, 0.45595), (0.5, 0.21545), (0.8, 0.07085), (0.98, 0.00643)] {
            assert!((lsd_damping_ratio(e) - z).abs() < 1e-5, "e={e}");
            assert!((lsd_restitution(lsd_damping_ratio(e)) - e).abs() < 1e-12);
        }
    }

    /// SPEC.md EX-4: γ(0.2)=0.66681, γ(0.4)=0.32376, γ(0.6)=0.16511, γ(0.8)=0.06790,
    /// γ(0.98)=0.00819.
    #[test]
    fn analytic_thornton_gamma() {
        for (e, g) in [
            (0.2, 0.66681),
            (0.4, 0.32376),
            (0.6, 0.16511),
            (0.8, 0.06790),
            (0.98, 0.00819),
        ] {
            assert!((thornton_gamma(e) - g).abs() < 2e-5, "e={e}: {}", thornton_gamma(e));
        }
        assert_eq!(thornton_gamma(1.0), 0.0);
    }
}
