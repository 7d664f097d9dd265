//! Local laws of non-smooth contact dynamics (Moreau–Jean time stepping), on the impulses of
//! one step, with LMGC90's names (docs/VALIDATION.md §3.6; Jean 1999, "The non-smooth contact dynamics
//! method", Comput. Methods Appl. Mech. Engrg. 177).
//!
//! Every quantity is in the local frame of the contact, ordered (t, n) as in LMGC90: n points
//! from the antagonist to the candidate (U_n > 0 separates), t is n turned by +90°. A law
//! turns the gap and velocities of the step into a Signorini–Coulomb problem on shifted
//! variables ([`LocalProblem`]), which [`solve_signorini_coulomb`] solves exactly for one
//! contact given the others (the 2×2 solve of LMGC90's `mu_clb_solver_2d`).

use serde::{Deserialize, Serialize};

/// A pair (t, n) of local components: velocities (m/s) or impulses (N·s).
pub type Local = [f64; 2];

/// The Delassus block W = Hᵀ M⁻¹ H of one contact in (t, n) order (1/kg): the local velocity
/// change per unit local impulse.
pub type Delassus = [[f64; 2]; 2];

/// The outcome of a local solve (LMGC90's contact status names in brackets).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LocalStatus {
    /// No reaction: the contact opens (`noctc`).
    #[default]
    Open,
    /// Sticking, |r_t| < μ r_n (`stick`).
    Stick,
    /// Sliding forward, r_t = −μ r_n, U_t > 0 (`slifw`).
    SlideForward,
    /// Sliding backward, r_t = +μ r_n, U_t < 0 (`slibw`).
    SlideBackward,
}

/// An interaction law of LMGC90 (2D), with its parameters in SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ImpulseLaw {
    /// `IQS_CLB`: inelastic quasi-shock (Signorini on ḡ = max(0, g)/(θh) + U_n) with Coulomb
    /// friction μ.
    IqsClb {
        /// Coulomb coefficient μ (dimensionless).
        friction: f64,
    },
    /// `IQS_DS_CLB`: as `IQS_CLB`, with μ_s while the contact stuck at the end of the last
    /// step and μ_d otherwise.
    IqsDsClb {
        /// Static coefficient μ_s (dimensionless).
        static_friction: f64,
        /// Dynamic coefficient μ_d (dimensionless).
        dynamic_friction: f64,
    },
    /// `RST_CLB`: Newton–Moreau restitution. While the gap is closed (g ≤ 0), Signorini on
    /// U_n + e_n U_n⁻ and Coulomb on U_t + e_t U_t⁻ (U⁻: local velocity at the step start);
    /// no reaction across a gap.
    RstClb {
        /// Normal restitution e_n (0…1).
        normal_restitution: f64,
        /// Tangential restitution e_t (−1…1), usually 0.
        #[serde(default)]
        tangential_restitution: f64,
        /// Coulomb coefficient μ (dimensionless).
        friction: f64,
    },
    /// `IQS_WET_DS_CLB`, the unilateral cohesive law of the MoS2 study (a simplified
    /// Lennard-Jones potential): while the gap is below the attraction distance d_w, a
    /// cohesive force F_c pulls the particles together (r_n ≥ −F_c h), and Coulomb acts on
    /// R̄_n = r_n + F_c h; beyond d_w it is `IQS_DS_CLB`. A pair held at rest resists a pull
    /// up to F_c; the work to separate it is F_c d_w.
    IqsWetDsClb {
        /// Cohesive force F_c (N) [LMGC90 `cohn`, for the out-of-plane thickness of the discs].
        cohesion: f64,
        /// Attraction distance d_w (m) [LMGC90 `Wthk`].
        attraction_distance: f64,
        /// Static coefficient μ_s, the tangential threshold (dimensionless).
        static_friction: f64,
        /// Dynamic coefficient μ_d (dimensionless).
        dynamic_friction: f64,
    },
}

/// The Signorini–Coulomb problem of one contact for one step, on shifted variables: find
/// R̄ = r + (0, c) and U = U_loc + shift + W r with R̄_n ≥ 0, U_n ≥ 0, R̄_n U_n = 0 and Coulomb
/// with μ on (R̄, U_t).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LocalProblem {
    /// Coulomb coefficient of this step.
    pub friction: f64,
    /// Shift added to the local velocity (m/s): the gap term max(0, g)/(θh) in n, the
    /// restitution terms e U⁻.
    pub shift: Local,
    /// Cohesive impulse c = F_c h (N·s): r_n may go down to −c.
    pub cohesion: f64,
}

/// Why a law's parameters are not physical.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {reason}")]
pub struct ImpulseLawError {
    /// The parameter.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What would be valid.
    pub reason: &'static str,
}

impl ImpulseLaw {
    /// LMGC90's name of the law.
    pub fn name(&self) -> &'static str {
        match self {
            ImpulseLaw::IqsClb { .. } => "iqs_clb",
            ImpulseLaw::IqsDsClb { .. } => "iqs_ds_clb",
            ImpulseLaw::RstClb { .. } => "rst_clb",
            ImpulseLaw::IqsWetDsClb { .. } => "iqs_wet_ds_clb",
        }
    }

    /// Refuse non-physical parameters.
    pub fn check(&self) -> Result<(), ImpulseLawError> {
        let err = |field, value, reason| {
            Err(ImpulseLawError {
                field,
                value,
                reason,
            })
        };
        let friction = |field, mu: f64| {
            if mu.is_finite() && mu >= 0.0 {
                Ok(())
            } else {
                err(field, mu, "a friction coefficient must be finite and ≥ 0")
            }
        };
        match *self {
            ImpulseLaw::IqsClb { friction: mu } => friction("friction", mu),
            ImpulseLaw::IqsDsClb {
                static_friction,
                dynamic_friction,
            } => {
                friction("static_friction", static_friction)?;
                friction("dynamic_friction", dynamic_friction)
            }
            ImpulseLaw::RstClb {
                normal_restitution,
                tangential_restitution,
                friction: mu,
            } => {
                if !(0.0..=1.0).contains(&normal_restitution) {
                    return err(
                        "normal_restitution",
                        normal_restitution,
                        "e_n must lie in [0, 1]",
                    );
                }
                if !(-1.0..=1.0).contains(&tangential_restitution) {
                    return err(
                        "tangential_restitution",
                        tangential_restitution,
                        "e_t must lie in [−1, 1]",
                    );
                }
                friction("friction", mu)
            }
            ImpulseLaw::IqsWetDsClb {
                cohesion,
                attraction_distance,
                static_friction,
                dynamic_friction,
            } => {
                if !(cohesion.is_finite() && cohesion >= 0.0) {
                    return err(
                        "cohesion",
                        cohesion,
                        "the cohesive force must be finite and ≥ 0 (N)",
                    );
                }
                if !(attraction_distance.is_finite() && attraction_distance >= 0.0) {
                    return err(
                        "attraction_distance",
                        attraction_distance,
                        "the attraction distance must be finite and ≥ 0 (m)",
                    );
                }
                friction("static_friction", static_friction)?;
                friction("dynamic_friction", dynamic_friction)
            }
        }
    }

    /// Set a parameter by its scenario name (e.g. `cohesion`, `static_friction`); the error
    /// lists the law's parameters.
    /// `friction` on a law with static and dynamic coefficients sets both (the tangential
    /// threshold of the MoS2 study).
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String> {
        if name == "friction"
            && matches!(
                self,
                ImpulseLaw::IqsDsClb { .. } | ImpulseLaw::IqsWetDsClb { .. }
            )
        {
            self.set_parameter("static_friction", value)?;
            return self.set_parameter("dynamic_friction", value);
        }
        let slot = match (self, name) {
            (ImpulseLaw::IqsClb { friction }, "friction") => friction,
            (
                ImpulseLaw::IqsDsClb {
                    static_friction, ..
                }
                | ImpulseLaw::IqsWetDsClb {
                    static_friction, ..
                },
                "static_friction",
            ) => static_friction,
            (
                ImpulseLaw::IqsDsClb {
                    dynamic_friction, ..
                }
                | ImpulseLaw::IqsWetDsClb {
                    dynamic_friction, ..
                },
                "dynamic_friction",
            ) => dynamic_friction,
            (
                ImpulseLaw::RstClb {
                    normal_restitution, ..
                },
                "normal_restitution",
            ) => normal_restitution,
            (
                ImpulseLaw::RstClb {
                    tangential_restitution,
                    ..
                },
                "tangential_restitution",
            ) => tangential_restitution,
            (ImpulseLaw::RstClb { friction, .. }, "friction") => friction,
            (ImpulseLaw::IqsWetDsClb { cohesion, .. }, "cohesion") => cohesion,
            (
                ImpulseLaw::IqsWetDsClb {
                    attraction_distance,
                    ..
                },
                "attraction_distance",
            ) => attraction_distance,
            (law, _) => {
                let names = match law {
                    ImpulseLaw::IqsClb { .. } => "friction",
                    ImpulseLaw::IqsDsClb { .. } => "static_friction, dynamic_friction (friction: both)",
                    ImpulseLaw::RstClb { .. } => {
                        "normal_restitution, tangential_restitution, friction"
                    }
                    ImpulseLaw::IqsWetDsClb { .. } => {
                        "cohesion, attraction_distance, static_friction, dynamic_friction (friction: both)"
                    }
                };
                return Err(format!(
                    "law `{}` has no parameter `{name}`; its parameters: {names}",
                    law.name()
                ));
            }
        };
        *slot = value;
        Ok(())
    }

    /// Largest gap (m) across which the law can act this step without the contact closing:
    /// the attraction distance of a cohesive law, 0 otherwise.
    pub fn range(&self) -> f64 {
        match self {
            ImpulseLaw::IqsWetDsClb {
                attraction_distance,
                ..
            } => *attraction_distance,
            _ => 0.0,
        }
    }

    /// The local problem of this step, from the gap g (m) at the predicted configuration
    /// q_m = q + (1 − θ)h v, the local velocity at the step start U⁻ (m/s), the time step h (s),
    /// θ, and whether the contact stuck at the end of the last step. `None`: no reaction this
    /// step (a restitution contact across a gap).
    pub fn problem(
        &self,
        gap: f64,
        velocity_before: Local,
        h: f64,
        theta: f64,
        stuck_before: bool,
    ) -> Option<LocalProblem> {
        let quasi_shock = [0.0, gap.max(0.0) / (theta * h)];
        let ds = |mu_s: f64, mu_d: f64| if stuck_before { mu_s } else { mu_d };
        match *self {
            ImpulseLaw::IqsClb { friction } => Some(LocalProblem {
                friction,
                shift: quasi_shock,
                cohesion: 0.0,
            }),
            ImpulseLaw::IqsDsClb {
                static_friction,
                dynamic_friction,
            } => Some(LocalProblem {
                friction: ds(static_friction, dynamic_friction),
                shift: quasi_shock,
                cohesion: 0.0,
            }),
            ImpulseLaw::RstClb {
                normal_restitution,
                tangential_restitution,
                friction,
            } => (gap <= 0.0).then_some(LocalProblem {
                friction,
                shift: [
                    tangential_restitution * velocity_before[0],
                    normal_restitution * velocity_before[1],
                ],
                cohesion: 0.0,
            }),
            ImpulseLaw::IqsWetDsClb {
                cohesion,
                attraction_distance,
                static_friction,
                dynamic_friction,
            } => Some(LocalProblem {
                friction: ds(static_friction, dynamic_friction),
                shift: quasi_shock,
                cohesion: if gap <= attraction_distance {
                    cohesion * h
                } else {
                    0.0
                },
            }),
        }
    }
}

/// Solve one contact's Signorini–Coulomb problem exactly (LMGC90 `mu_clb_solver_2d`): given
/// the Delassus block W and the local velocity without this contact's own reaction, U_loc
/// (already shifted), find r with U = U_loc + W r, r_n ≥ 0, U_n ≥ 0, r_n U_n = 0 and Coulomb:
/// stick (U_t = 0, |r_t| ≤ μ r_n) or slide (r_t = −μ r_n sign U_t).
pub fn solve_signorini_coulomb(w: &Delassus, u_loc: Local, mu: f64) -> (Local, LocalStatus) {
    let [ut, un] = u_loc;
    if un >= 0.0 {
        return ([0.0, 0.0], LocalStatus::Open);
    }
    let (wtt, wtn, wnt, wnn) = (w[0][0], w[0][1], w[1][0], w[1][1]);
    // adj(W) U: the stick solution is r = −adj(W) U / det W
    let df_t = wnn * ut - wtn * un;
    let df_n = -wnt * ut + wtt * un;
    if df_t + mu * df_n > 0.0 {
        let rn = (-un / wnn) / (1.0 - mu * wnt / wnn);
        ([-mu * rn, rn], LocalStatus::SlideForward)
    } else if df_t - mu * df_n < 0.0 {
        let rn = (-un / wnn) / (1.0 + mu * wnt / wnn);
        ([mu * rn, rn], LocalStatus::SlideBackward)
    } else {
        let det = wtt * wnn - wtn * wnt;
        ([-df_t / det, -df_n / det], LocalStatus::Stick)
    }
}

/// Solve a law's local problem: shift U_loc, solve for R̄ = r + (0, c), return r.
pub fn solve_local(w: &Delassus, u_loc: Local, problem: &LocalProblem) -> (Local, LocalStatus) {
    let c = problem.cohesion;
    // U = U_loc + W r = (U_loc − W (0, c)) + W R̄
    let shifted = [
        u_loc[0] + problem.shift[0] - w[0][1] * c,
        u_loc[1] + problem.shift[1] - w[1][1] * c,
    ];
    let (r_bar, status) = solve_signorini_coulomb(w, shifted, problem.friction);
    ([r_bar[0], r_bar[1] - c], status)
}

/// The number of surface discs within the attraction distance d_w (m) of a rigid bead of
/// radius R (m) resting on a flat coating of touching discs of diameter d (m): a disc whose
/// top lies at lateral distance x from the bead's lowest point is at the gap
/// g ≈ x² / (2 (R + d/2)), so the discs with g ≤ d_w span 2 √(2 (R + d/2) d_w), one per d:
/// N_c = 2 √(2 (R + d/2) d_w) / d (the continuum count; the discrete one differs by at most 1).
pub fn contacts_within_attraction(
    bead_radius: f64,
    diameter: f64,
    attraction_distance: f64,
) -> f64 {
    2.0 * (2.0 * (bead_radius + 0.5 * diameter) * attraction_distance).sqrt() / diameter
}

/// Work of adhesion W (J/m²) that a unilateral cohesive law (F_c (N), d_w (m)) between a
/// bead of radius R (m) and a coating of discs of diameter d (m) implies, by the Derjaguin
/// approximation the MoS2 study measures W with (its Eq. 1, W = F_ad / (2π R*), with R* = R
/// on a flat sample): at pull-off every disc within d_w pulls F_c, F_ad = N_c F_c
/// ([`contacts_within_attraction`]), so W = N_c F_c / (2π R). The 2D bead's pull-off is read
/// as the sphere's.
pub fn cohesive_work_of_adhesion(
    cohesion: f64,
    attraction_distance: f64,
    diameter: f64,
    bead_radius: f64,
) -> f64 {
    contacts_within_attraction(bead_radius, diameter, attraction_distance) * cohesion
        / (2.0 * std::f64::consts::PI * bead_radius)
}

/// The cohesive force F_c (N) that gives the work of adhesion W (J/m²), the inverse of
/// [`cohesive_work_of_adhesion`]: F_c = 2π R W / N_c.
pub fn cohesion_for_work_of_adhesion(
    work_of_adhesion: f64,
    attraction_distance: f64,
    diameter: f64,
    bead_radius: f64,
) -> f64 {
    2.0 * std::f64::consts::PI * bead_radius * work_of_adhesion
        / contacts_within_attraction(bead_radius, diameter, attraction_distance)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/VALIDATION.md NS-9: W = [[3, 0.5], [0.5, 2]] in (t, n) order, μ = 0.3 (LMGC90
    /// `mu_clb_solver_2d`), tolerance 1e-9... 1e-6 on the printed digits.
    const W: Delassus = [[3.0, 0.5], [0.5, 2.0]];

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-6
    }

    #[test]
    fn ns9_open() {
        let (r, s) = solve_signorini_coulomb(&W, [0.1, 0.2], 0.3);
        assert_eq!((r, s), ([0.0, 0.0], LocalStatus::Open));
    }

    #[test]
    fn ns9_stick() {
        let (r, s) = solve_signorini_coulomb(&W, [0.05, -1.0], 0.3);
        assert_eq!(s, LocalStatus::Stick);
        assert!(close(r[0], -0.104348) && close(r[1], 0.526087), "{r:?}");
        let u = [
            0.05 + 3.0 * r[0] + 0.5 * r[1],
            -1.0 + 0.5 * r[0] + 2.0 * r[1],
        ];
        assert!(u[0].abs() < 1e-12 && u[1].abs() < 1e-12);
    }

    #[test]
    fn ns9_slide_forward_and_backward() {
        let (r, s) = solve_signorini_coulomb(&W, [2.0, -1.0], 0.3);
        assert_eq!(s, LocalStatus::SlideForward);
        assert!(close(r[0], -0.162162) && close(r[1], 0.540541), "{r:?}");
        let ut = 2.0 + 3.0 * r[0] + 0.5 * r[1];
        let un = -1.0 + 0.5 * r[0] + 2.0 * r[1];
        assert!(close(ut, 1.783784) && un.abs() < 1e-12);
        let (r, s) = solve_signorini_coulomb(&W, [-2.0, -1.0], 0.3);
        assert_eq!(s, LocalStatus::SlideBackward);
        assert!(close(r[0], 0.139535) && close(r[1], 0.465116), "{r:?}");
        assert!(close(-2.0 + 3.0 * r[0] + 0.5 * r[1], -1.348837));
    }

    #[test]
    fn cohesion_lets_the_normal_impulse_go_down_to_minus_c() {
        let law = ImpulseLaw::IqsWetDsClb {
            cohesion: 5.0,
            attraction_distance: 1e-4,
            static_friction: 0.3,
            dynamic_friction: 0.3,
        };
        let w: Delassus = [[1.0, 0.0], [0.0, 1.0]];
        let p = law.problem(0.0, [0.0, 0.0], 1e-3, 0.5, false).unwrap();
        // separating fast: the cohesive impulse alone acts
        let (r, s) = solve_local(&w, [0.0, 1.0], &p);
        assert_eq!(s, LocalStatus::Open);
        assert!(close(r[1], -5e-3));
        // a slow pull is held: U_n = 0, r_n tensile
        let (r, s) = solve_local(&w, [0.0, 2e-3], &p);
        assert_eq!(s, LocalStatus::Stick);
        assert!(close(r[1], -2e-3));
        // beyond the attraction distance no cohesion
        let p = law.problem(2e-4, [0.0, 0.0], 1e-3, 0.5, false).unwrap();
        assert_eq!(p.cohesion, 0.0);
    }

    /// One step of LMGC90's IQS_WET_DS_CLB by hand (`iqs_wet_ds_clb_prep`): within W_thk the
    /// free velocity is shifted by covfree = −cohn W(:, n) H (plus max(0, g)/H in n) and the
    /// reaction by corl = (0, −cohn H); the Signorini–Coulomb solve on the shifted problem,
    /// plus corl, is the step's impulse. Our local solve gives the same impulse for any θ: the
    /// cohesive impulse is F_c h, not weighted by θ, so LMGC90's `cohn` ports unchanged.
    #[test]
    fn the_cohesive_impulse_is_lmgc90s_for_any_theta() {
        let (fc, h, mu) = (5.0, 1e-3, 0.3);
        let law = ImpulseLaw::IqsWetDsClb {
            cohesion: fc,
            attraction_distance: 1e-4,
            static_friction: mu,
            dynamic_friction: mu,
        };
        let w: Delassus = [[3.0, 0.5], [0.5, 2.0]];
        for u_free in [[0.004, 0.003], [0.05, 0.02], [-0.01, 0.001], [0.0, -0.02]] {
            // LMGC90 by hand, in contact (g = 0)
            let covfree = [-fc * w[0][1] * h, -fc * w[1][1] * h];
            let shifted = [u_free[0] + covfree[0], u_free[1] + covfree[1]];
            let (rbar, _) = solve_signorini_coulomb(&w, shifted, mu);
            let lmgc90 = [rbar[0], rbar[1] - fc * h];
            for theta in [0.5, 0.75, 1.0] {
                let p = law.problem(0.0, [0.0, 0.0], h, theta, false).unwrap();
                let (r, _) = solve_local(&w, u_free, &p);
                for (a, b) in r.iter().zip(lmgc90) {
                    assert!(
                        (a - b).abs() < 1e-15,
                        "{u_free:?} θ = {theta}: {r:?} vs {lmgc90:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn work_of_adhesion_round_trip() {
        // R = 5 µm, d = 10 nm, d_w = 1 nm: N_c = 2 √(2 · 5.005e-6 · 1e-9) / 1e-8 = 20.01
        let n = contacts_within_attraction(5e-6, 10e-9, 1e-9);
        assert!((n - 20.0100).abs() < 1e-4, "{n}");
        let f = cohesion_for_work_of_adhesion(0.1, 1e-9, 10e-9, 5e-6);
        // F_c = 2π · 5e-6 · 0.1 / 20.01 = 157.0 nN
        assert!(
            (f - 2.0 * std::f64::consts::PI * 5e-7 / n).abs() < 1e-18,
            "{f:e}"
        );
        assert!(close(cohesive_work_of_adhesion(f, 1e-9, 10e-9, 5e-6), 0.1));
    }

    #[test]
    fn parameters_are_set_by_name() {
        let mut law = ImpulseLaw::IqsWetDsClb {
            cohesion: 5.0,
            attraction_distance: 1e-4,
            static_friction: 0.3,
            dynamic_friction: 0.3,
        };
        law.set_parameter("cohesion", 7.0).unwrap();
        law.set_parameter("static_friction", 0.5).unwrap();
        assert_eq!(
            law,
            ImpulseLaw::IqsWetDsClb {
                cohesion: 7.0,
                attraction_distance: 1e-4,
                static_friction: 0.5,
                dynamic_friction: 0.3
            }
        );
        law.set_parameter("friction", 0.9).unwrap();
        assert!(matches!(
            law,
            ImpulseLaw::IqsWetDsClb {
                static_friction: 0.9,
                dynamic_friction: 0.9,
                ..
            }
        ));
        let e = law.set_parameter("stiffness", 1.0).unwrap_err();
        assert!(e.contains("cohesion, attraction_distance"), "{e}");
    }

    #[test]
    fn bad_parameters_are_refused() {
        let bad = ImpulseLaw::RstClb {
            normal_restitution: 1.5,
            tangential_restitution: 0.0,
            friction: 0.3,
        };
        assert_eq!(bad.check().unwrap_err().field, "normal_restitution");
        let bad = ImpulseLaw::IqsClb { friction: -0.1 };
        assert!(bad.check().is_err());
    }
}
