//! Mappings between a restitution coefficient and the damping of a contact law.

/// Damping ratio ζ of a linear spring–dashpot that gives restitution e:
/// ζ = −ln e / √(π² + ln² e) (docs/VALIDATION.md EX-3; valid without tensile clipping).
pub fn lsd_damping_ratio(restitution: f64) -> f64 {
    if restitution <= 0.0 {
        return 1.0;
    }
    let l = restitution.ln();
    -l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

/// Restitution of a linear spring–dashpot of damping ratio ζ < 1:
/// e = exp(−π ζ / √(1 − ζ²)) (docs/VALIDATION.md EX-3).
pub fn lsd_restitution(damping_ratio: f64) -> f64 {
    (-std::f64::consts::PI * damping_ratio / (1.0 - damping_ratio * damping_ratio).sqrt()).exp()
}

/// Thornton et al. (2013) damping factor γ(e) for Hertz contact with viscous damping
/// F_d = −2 γ √(m* S_n) v_n, S_n = 2 E* √(R* δ), and the total normal force clipped ≥ 0
/// (the polynomial used by YADE's Chung & Ooi scripts; docs/VALIDATION.md §3.7, EX-4):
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

    /// docs/VALIDATION.md EX-3: ζ(0.2) = 0.45595, ζ(0.5) = 0.21545, ζ(0.8) = 0.07085, ζ(0.98) = 0.00643.
    #[test]
    fn analytic_lsd_damping_ratio() {
        for (e, z) in [
            (0.2, 0.45595),
            (0.5, 0.21545),
            (0.8, 0.07085),
            (0.98, 0.00643),
        ] {
            assert!((lsd_damping_ratio(e) - z).abs() < 1e-5, "e={e}");
            assert!((lsd_restitution(lsd_damping_ratio(e)) - e).abs() < 1e-12);
        }
    }

    /// docs/VALIDATION.md EX-4: γ(0.2)=0.66681, γ(0.4)=0.32376, γ(0.6)=0.16511, γ(0.8)=0.06790,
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
            assert!(
                (thornton_gamma(e) - g).abs() < 2e-5,
                "e={e}: {}",
                thornton_gamma(e)
            );
        }
        assert_eq!(thornton_gamma(1.0), 0.0);
    }
}

/// Restitution of a Hertz contact with dashpot F_d = −2γ√(m* S_n) v_n and the total force
/// clipped ≥ 0, from the dimensionless impact (x in units of (m*v²/K)^{2/5}, time in units
/// of that length over v, K = (4/3)E*√R*):
/// ξ'' = −max(0, ξ^{3/2} + 2√(3/2) γ ξ^{1/4} ξ'), ξ(0) = 0, ξ'(0) = 1, e = −ξ'(end).
/// It depends on γ alone, so e(γ) holds for every material, size and speed.
pub fn hertz_restitution(gamma: f64) -> f64 {
    let c = 2.0 * 1.5f64.sqrt() * gamma;
    let accel = |x: f64, v: f64| -> f64 {
        if x <= 0.0 {
            return 0.0;
        }
        -(x.powf(1.5) + c * x.powf(0.25) * v).max(0.0)
    };
    let h = 2.0e-4;
    let (mut x, mut v) = (0.0f64, 1.0f64);
    for _ in 0..1_000_000 {
        let (k1x, k1v) = (v, accel(x, v));
        let (k2x, k2v) = (
            v + 0.5 * h * k1v,
            accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v),
        );
        let (k3x, k3v) = (
            v + 0.5 * h * k2v,
            accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v),
        );
        let (k4x, k4v) = (v + h * k3v, accel(x + h * k3x, v + h * k3v));
        let nx = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let nv = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if nx <= 0.0 && nv < 0.0 {
            return -nv;
        }
        if nv >= 0.0 && nx <= 0.0 {
            return 0.0;
        }
        x = nx;
        v = nv;
        if v >= 0.0 && x > 0.0 && accel(x, v) == 0.0 && v == 0.0 {
            return 0.0; // stuck: fully damped
        }
    }
    0.0
}

/// Damping factor γ that gives restitution e exactly for Hertz with a clipped dashpot
/// (the exact mapping that Thornton et al.'s polynomial approximates; the polynomial is off
/// by ~0.008 in e at e = 0.98). Bisection on [`hertz_restitution`], monotone in γ.
pub fn hertz_gamma_for_restitution(restitution: f64) -> f64 {
    if restitution >= 1.0 {
        return 0.0;
    }
    // the solve takes ~0.1 s; scenarios reuse few values, so remember them
    static SOLVED: std::sync::Mutex<Vec<(u64, f64)>> = std::sync::Mutex::new(Vec::new());
    let key = restitution.to_bits();
    let mut solved = SOLVED.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, gamma)) = solved.iter().find(|(k, _)| *k == key) {
        return *gamma;
    }
    let gamma = solve_hertz_gamma(restitution);
    solved.push((key, gamma));
    gamma
}

/// Bisection on [`hertz_restitution`], which decreases monotonically with γ.
fn solve_hertz_gamma(restitution: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 4.0f64);
    for _ in 0..48 {
        let mid = 0.5 * (lo + hi);
        if hertz_restitution(mid) > restitution {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod exact_tests {
    use super::*;

    #[test]
    fn undamped_hertz_impact_is_elastic() {
        assert!((hertz_restitution(0.0) - 1.0).abs() < 1e-9);
    }

    /// Where docs/VALIDATION.md EX-4 confirms Thornton's polynomial (e = 0.2 … 0.8, e_out within 2e-4),
    /// the exact mapping agrees with it.
    #[test]
    fn exact_mapping_agrees_with_thornton_where_confirmed() {
        for e in [0.2, 0.4, 0.6, 0.8] {
            let exact = hertz_gamma_for_restitution(e);
            let poly = thornton_gamma(e);
            assert!(
                (exact - poly).abs() / poly < 5e-3,
                "e = {e}: exact {exact}, polynomial {poly}"
            );
            assert!((hertz_restitution(exact) - e).abs() < 1e-9);
        }
        // near e = 1 the polynomial gives too much damping
        assert!(hertz_restitution(thornton_gamma(0.98)) < 0.975);
        assert!((hertz_restitution(hertz_gamma_for_restitution(0.98)) - 0.98).abs() < 1e-9);
    }
}
