//! One sphere–flat contact under a probe (AFM colloidal probe, spherical indenter): Hertz
//! elasticity, optional elastic–perfectly-plastic yield and optional DMT adhesion. The
//! single-contact law of the diagnosis (`tribodem diagnose`), a pure function of the depth
//! and a small history.
//!
//! * Elastic (Hertz; Johnson 1985 eq. 4.23): P = (4/3) E* √R δ^{3/2}.
//! * Yield (elastic–perfectly plastic loading, a mean contact pressure capped at the yield
//!   pressure p_y over the area π a², a² = R δ): P = min(Hertz, π p_y R δ).
//! * Unloading from (δ_max, P_max) is Hertzian about the residual depth δ_r (Thornton & Ning
//!   1998, Powder Technol. 99, 154): P = P_max ((δ − δ_r)/(δ_max − δ_r))^{3/2}, with
//!   δ_max − δ_r = 3 P_max / (4 E* a_max) unless the residual depth is given (measured).
//! * Adhesion (Derjaguin–Muller–Toporov): a constant attraction 2π R W acts while the surfaces
//!   touch (δ > δ_r), so the pull-off force is F_ad = 2π R W (the Derjaguin convention of the
//!   MoS2 study: W = F_ad / (2π ΣR*)). The JKR reading of the same pull-off is
//!   W = F_ad / (1.5 π R).
//! * Out of contact, at a gap g, the attraction decays as a van der Waals sphere–flat force
//!   matched to DMT at contact: F = −2π R W (D₀ / (D₀ + g))² (Israelachvili 2011 eq. 13.7
//!   with W = H / (12 π D₀²)); D₀ = 0 switches the tail off.

use std::f64::consts::PI;

/// Parameters of a sphere–flat contact, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereContact {
    /// Effective modulus E* (Pa).
    pub effective_modulus: f64,
    /// Effective radius R (m) (ΣR* for several asperities).
    pub radius: f64,
    /// Yield pressure p_y (Pa); `None`: elastic.
    pub yield_pressure: Option<f64>,
    /// Residual depth after unloading from the deepest point (m), when it is measured
    /// rather than predicted; `None`: Thornton–Ning.
    pub residual_depth: Option<f64>,
    /// Work of adhesion W (J/m²); 0: none.
    pub work_of_adhesion: f64,
    /// Range D₀ of the attraction outside contact (m); 0: none (pure DMT).
    pub attraction_range: f64,
}

/// What a contact remembers between depths.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SphereHistory {
    /// Deepest depth reached (m).
    pub max_depth: f64,
    /// Repulsive force at the deepest depth (N).
    pub max_force: f64,
    /// Whether the surfaces touch.
    pub in_contact: bool,
}

/// Hertz force of a sphere pressed δ into a flat (N).
pub fn hertz_sphere_force(effective_modulus: f64, radius: f64, depth: f64) -> f64 {
    if depth <= 0.0 {
        return 0.0;
    }
    4.0 / 3.0 * effective_modulus * radius.sqrt() * depth * depth.sqrt()
}

/// DMT pull-off force 2π R W (N).
pub fn dmt_pull_off_force(radius: f64, work_of_adhesion: f64) -> f64 {
    2.0 * PI * radius * work_of_adhesion
}

/// Work of adhesion from a pull-off force, Derjaguin (DMT) convention W = F_ad / (2π R).
pub fn work_of_adhesion_dmt(pull_off_force: f64, radius: f64) -> f64 {
    pull_off_force / (2.0 * PI * radius)
}

/// Work of adhesion from a pull-off force, JKR convention W = F_ad / (1.5 π R).
pub fn work_of_adhesion_jkr(pull_off_force: f64, radius: f64) -> f64 {
    pull_off_force / (1.5 * PI * radius)
}

impl SphereContact {
    /// Repulsive force on first loading to depth δ (N).
    pub fn loading_force(&self, depth: f64) -> f64 {
        let elastic = hertz_sphere_force(self.effective_modulus, self.radius, depth);
        match self.yield_pressure {
            Some(py) if depth > 0.0 => elastic.min(PI * py * self.radius * depth),
            _ => elastic,
        }
    }

    /// Residual depth after unloading from `history`'s deepest point (m).
    pub fn residual_depth(&self, history: &SphereHistory) -> f64 {
        let elastic = hertz_sphere_force(self.effective_modulus, self.radius, history.max_depth);
        if self.yield_pressure.is_none() || history.max_depth <= 0.0 || history.max_force >= elastic
        {
            // never yielded
            return 0.0;
        }
        if let Some(r) = self.residual_depth {
            return r.clamp(0.0, history.max_depth);
        }
        let a_max = (self.radius * history.max_depth).sqrt();
        let recovery = 3.0 * history.max_force / (4.0 * self.effective_modulus * a_max);
        (history.max_depth - recovery).max(0.0)
    }

    /// Repulsive force at depth δ given the history, without adhesion (N).
    fn repulsive(&self, depth: f64, history: &SphereHistory) -> f64 {
        if depth >= history.max_depth || self.yield_pressure.is_none() {
            return self.loading_force(depth);
        }
        let dr = self.residual_depth(history);
        if depth <= dr || history.max_depth <= dr {
            return 0.0;
        }
        let x = (depth - dr) / (history.max_depth - dr);
        // x^(3/2) as x√x: the diagnosis evaluates this millions of times, and powf is slow
        history.max_force * x * x.sqrt()
    }

    /// Attraction at a gap g ≥ 0 outside contact (N, negative).
    pub fn attraction(&self, gap: f64) -> f64 {
        if self.attraction_range <= 0.0 || self.work_of_adhesion == 0.0 {
            return 0.0;
        }
        let d0 = self.attraction_range;
        -dmt_pull_off_force(self.radius, self.work_of_adhesion) * (d0 / (d0 + gap.max(0.0))).powi(2)
    }

    /// Force on the probe at depth δ (positive repulsive, N), updating the history.
    pub fn force(&self, depth: f64, history: &mut SphereHistory) -> f64 {
        let surface = self.residual_depth(history);
        self.force_on(depth, history, surface)
    }

    /// [`SphereContact::force`] with the history's residual depth already known (a solver
    /// evaluating many depths against one history computes it once).
    pub fn force_on(&self, depth: f64, history: &mut SphereHistory, surface: f64) -> f64 {
        history.in_contact = depth > surface;
        if !history.in_contact {
            return self.attraction(surface - depth);
        }
        let f = self.repulsive(depth, history);
        if depth > history.max_depth {
            history.max_depth = depth;
            history.max_force = f;
        }
        f - dmt_pull_off_force(self.radius, self.work_of_adhesion)
    }

    /// The force at depth δ without changing the history (N).
    pub fn force_at(&self, depth: f64, history: &SphereHistory) -> f64 {
        let mut h = *history;
        self.force(depth, &mut h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact() -> SphereContact {
        SphereContact {
            effective_modulus: 60e9,
            radius: 2e-6,
            yield_pressure: None,
            residual_depth: None,
            work_of_adhesion: 0.0,
            attraction_range: 0.0,
        }
    }

    #[test]
    fn hertz_force_is_johnson_4_23() {
        // (4/3)·60e9·√2e-6·(1e-8)^1.5 = 1.1314e-4 N
        let f = hertz_sphere_force(60e9, 2e-6, 1e-8);
        assert!((f - 1.1314e-4).abs() / 1.1314e-4 < 1e-4, "{f}");
    }

    #[test]
    fn elastic_contact_is_reversible() {
        let c = contact();
        let mut h = SphereHistory::default();
        let up = c.force(2e-8, &mut h);
        let down = c.force(1e-8, &mut h);
        assert!((down - hertz_sphere_force(60e9, 2e-6, 1e-8)).abs() < 1e-12);
        assert!(up > down);
        assert_eq!(c.force(-1e-9, &mut h), 0.0);
    }

    #[test]
    fn yield_caps_the_mean_pressure_and_leaves_a_residual_depth() {
        let c = SphereContact {
            yield_pressure: Some(1.5e9),
            ..contact()
        };
        let mut h = SphereHistory::default();
        let fmax = c.force(4e-8, &mut h);
        // fully plastic: π p_y R δ = π·1.5e9·2e-6·4e-8 = 3.770e-4 N
        assert!((fmax - 3.770e-4).abs() / 3.770e-4 < 1e-3, "{fmax}");
        let dr = c.residual_depth(&h);
        // Thornton–Ning: δ_max − δ_r = 3 P / (4 E* a), a = √(R δ_max) = 2.828e-7 m → 1.666e-8 m
        assert!((4e-8 - dr - 1.666e-8).abs() < 1e-10, "{dr}");
        assert_eq!(c.force(dr - 1e-10, &mut h), 0.0);
        let mid = c.force(0.5 * (dr + 4e-8), &mut h);
        assert!((mid - fmax * 0.5f64.powf(1.5)).abs() < 1e-12);
    }

    #[test]
    fn dmt_pull_off_is_two_pi_r_w() {
        let c = SphereContact {
            work_of_adhesion: 0.12,
            ..contact()
        };
        let mut h = SphereHistory::default();
        let f = c.force(1e-15, &mut h);
        assert!((f + 2.0 * PI * 2e-6 * 0.12).abs() < 1e-9);
        assert!((work_of_adhesion_dmt(-f, 2e-6) - 0.12).abs() < 1e-3);
        assert!((work_of_adhesion_jkr(-f, 2e-6) - 0.16).abs() < 1e-3);
        // with a van der Waals tail of range D₀, a quarter of the pull at a gap D₀
        let tail = SphereContact {
            attraction_range: 3e-10,
            ..c
        };
        let mut h = SphereHistory::default();
        assert!((tail.force(-3e-10, &mut h) - f / 4.0).abs() < 1e-12);
    }
}
