//! Friction of one sliding contact (a tribometer's ball on a flat), as a pure step function:
//! Coulomb's law, optionally with a rate-dependent coefficient, a coefficient that evolves with
//! the third body accumulated over the cycles, and the tangential compliance of the holder.
//!
//! * Coulomb: |F| ≤ μ N, F = μ N sign(v) while sliding.
//! * Viscous (rate-dependent) friction: μ(v) = μ + c |v|, c in friction coefficient per m/s.
//! * Third body: μ(n) = μ_ss + (μ₀ − μ_ss) exp(−n / n_d), n = sliding distance / (4 × stroke
//!   amplitude) the cycles run, n_d the cycles to 1/e (a film of wear debris that builds up
//!   and carries the load; Godet's third-body concept, Wear 100 (1984) 437).
//! * Machine compliance: the ball is held by a tangential spring k_t (N/m) to the stage, so
//!   the force follows F ← clamp(F + k_t Δx, −μN, μN) (a Jenkins spring–slider: stick, then
//!   gross slip), and a reversal takes Δx = 2 μ N / k_t of stage travel. Without it the
//!   holder is rigid and the force reverses at once.

/// Friction law parameters, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingFriction {
    /// Coulomb coefficient μ (at the start for a third body).
    pub friction_coefficient: f64,
    /// Viscous coefficient c (friction coefficient per m/s); 0: none.
    pub viscous_coefficient: f64,
    /// Third body: (steady-state coefficient μ_ss, decay in cycles n_d).
    pub third_body: Option<(f64, f64)>,
    /// Tangential stiffness of the holder k_t (N/m); `None`: rigid.
    pub tangential_stiffness: Option<f64>,
}

/// What the contact remembers between samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlidingState {
    /// Friction force (N).
    pub force: f64,
    /// Stage travel accumulated (m).
    pub distance: f64,
}

impl SlidingFriction {
    /// Friction coefficient at sliding speed |v| (m/s) after `cycles` cycles.
    pub fn coefficient(&self, speed: f64, cycles: f64) -> f64 {
        let base = match self.third_body {
            Some((steady, decay)) if decay > 0.0 => {
                steady + (self.friction_coefficient - steady) * (-cycles / decay).exp()
            }
            _ => self.friction_coefficient,
        };
        base + self.viscous_coefficient * speed.abs()
    }

    /// Advance by a stage displacement `dx` (m) over `dt` (s) under normal force `normal` (N);
    /// `cycle_length` is the travel of one cycle (4 × amplitude, m). Returns the force (N).
    pub fn step(
        &self,
        state: &mut SlidingState,
        dx: f64,
        dt: f64,
        normal: f64,
        cycle_length: f64,
    ) -> f64 {
        state.distance += dx.abs();
        let speed = if dt > 0.0 { dx.abs() / dt } else { 0.0 };
        let limit = self.coefficient(speed, state.distance / cycle_length) * normal.max(0.0);
        // a negative coefficient (a fit exploring velocity weakening) or a NaN holds no force
        let limit = if limit.is_finite() {
            limit.max(0.0)
        } else {
            0.0
        };
        state.force = match self.tangential_stiffness {
            Some(k) => (state.force + k * dx).clamp(-limit, limit),
            None if dx > 0.0 => limit,
            None if dx < 0.0 => -limit,
            None => state.force.clamp(-limit, limit),
        };
        state.force
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coulomb() -> SlidingFriction {
        SlidingFriction {
            friction_coefficient: 0.5,
            viscous_coefficient: 0.0,
            third_body: None,
            tangential_stiffness: None,
        }
    }

    #[test]
    fn rigid_coulomb_reverses_at_once() {
        let law = coulomb();
        let mut s = SlidingState::default();
        assert_eq!(law.step(&mut s, 1e-6, 1e-4, 10.0, 4e-3), 5.0);
        assert_eq!(law.step(&mut s, -1e-6, 1e-4, 10.0, 4e-3), -5.0);
    }

    #[test]
    fn compliant_holder_takes_two_mu_n_over_k_to_reverse() {
        let law = SlidingFriction {
            tangential_stiffness: Some(1e5),
            ..coulomb()
        };
        let mut s = SlidingState {
            force: 5.0,
            distance: 0.0,
        };
        // 2 μ N / k = 1e-4 m of travel: half of it brings the force to zero
        let mut f = 0.0;
        for _ in 0..50 {
            f = law.step(&mut s, -1e-6, 1e-4, 10.0, 4e-3);
        }
        assert!(f.abs() < 1e-9, "{f}");
        for _ in 0..60 {
            f = law.step(&mut s, -1e-6, 1e-4, 10.0, 4e-3);
        }
        assert_eq!(f, -5.0);
    }

    #[test]
    fn viscous_and_third_body_coefficients() {
        let law = SlidingFriction {
            viscous_coefficient: 3.0,
            third_body: Some((0.3, 10.0)),
            ..coulomb()
        };
        assert!((law.coefficient(0.0, 0.0) - 0.5).abs() < 1e-12);
        assert!((law.coefficient(0.01, 0.0) - 0.53).abs() < 1e-12);
        let e = 0.3 + 0.2 * (-1.0f64).exp();
        assert!((law.coefficient(0.0, 10.0) - e).abs() < 1e-12);
    }
}
