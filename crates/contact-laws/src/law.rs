//! The contact-law trait and the built-in law composed by role.

use crate::damping::{hertz_gamma_for_restitution, lsd_damping_ratio};
use crate::registry::{LawError, PairContext};
use crate::spec::{DampingSpec, LawSpec, NormalSpec, RollingSpec, TangentialSpec};
use std::fmt::Debug;
use tribodem_geometry::Vector;
use tribodem_materials::{effective_modulus, effective_shear_modulus};

/// Kinematics of one contact, seen from body i against body j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactState {
    /// Unit normal from j towards i.
    pub normal: Vector,
    /// Overlap δ (m), positive in contact.
    pub overlap: f64,
    /// Velocity of i's contact point relative to j's (m/s).
    pub relative_velocity: Vector,
    /// Relative angular velocity ω_i − ω_j (rad/s).
    pub relative_angular_velocity: f64,
    /// Effective radius R* (m).
    pub effective_radius: f64,
    /// Effective mass m* (kg).
    pub effective_mass: f64,
    /// Time step h (s).
    pub dt: f64,
}

/// Per-contact history, carried over neighbour-list rebuilds. One fixed layout for every law
/// so the contact store needs no hashing or boxing; each law documents what it keeps. A new
/// contact starts from all zeros (`Default`), which is also its bit pattern (`Zeroable`): the
/// list's rebuilds allocate the histories zeroed, and the pages of the new contacts are
/// written only where a contact starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Zeroable)]
pub struct ContactHistory {
    /// Tangential history: spring elongation ξ (m) for `linear_history`, tangential force
    /// (N) for `mindlin`.
    pub tangential: Vector,
    /// Rolling resistance moment (N·m).
    pub rolling: f64,
    /// A free slot for a user law (its meaning is the law's own); the non-smooth solver keeps
    /// its stick flag here. One slot, not more: the history is the bulk of the contact list,
    /// and each 8 B here is about 33 B per particle in a settled 2D pile.
    pub extra: f64,
}

/// Energies of one contact for the energy budget (J).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactEnergy {
    /// Elastic energy stored in the contact now (normal, tangential and rolling springs).
    pub stored: f64,
    /// Energy dissipated by Coulomb sliding (and rolling slip) during this step.
    pub friction: f64,
    /// Energy dissipated by viscous damping during this step.
    pub damping: f64,
}

/// Force and torque that j exerts on i, and the energy bookkeeping.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactResponse {
    /// Force on i (N); j receives the opposite.
    pub force: Vector,
    /// Normal force magnitude, compressive positive (N).
    pub normal_force: f64,
    /// Rolling-resistance torque on i (N·m); j receives the opposite.
    pub rolling_torque: f64,
    /// Energies.
    pub energy: ContactEnergy,
}

/// Stiffness of a law at a reference state, for the critical time step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StiffnessEstimate {
    /// Normal stiffness (N/m).
    pub normal: f64,
    /// Tangential stiffness (N/m).
    pub tangential: f64,
    /// Normal damping ratio ζ (dimensionless).
    pub damping_ratio: f64,
}

/// A contact law: a pure function of the contact state and its history.
pub trait ContactLaw: Send + Sync + Debug {
    /// The law's name, as the scenario writes it.
    fn name(&self) -> &str;
    /// Force on i and the updated history.
    fn response(&self, state: &ContactState, history: &mut ContactHistory) -> ContactResponse;
    /// Stiffness for the time-step check, at a contact of effective radius R* (m) and mass
    /// m* (kg) loaded to overlap δ (m).
    fn stiffness(
        &self,
        effective_radius: f64,
        effective_mass: f64,
        overlap: f64,
    ) -> StiffnessEstimate;
    /// Distance (m) up to which the law acts across a gap (0 for purely repulsive laws).
    fn range(&self) -> f64 {
        0.0
    }
    /// Whether the law's stiffness depends on the materials' elastic moduli (Hertz): then the
    /// Rayleigh time step also limits the time step.
    fn uses_material_moduli(&self) -> bool {
        false
    }
    /// The built-in law behind this one, if it is one (lets solvers call it statically).
    fn as_composed(&self) -> Option<&ComposedLaw> {
        None
    }
}

/// Build a law for one pair from its spec.
pub fn build_law(
    spec: &LawSpec,
    context: &PairContext,
    registry: &crate::LawRegistry,
) -> Result<std::sync::Arc<dyn ContactLaw>, LawError> {
    match spec {
        LawSpec::Composed {
            normal,
            damping,
            tangential,
            rolling,
        } => Ok(std::sync::Arc::new(ComposedLaw::new(
            normal, damping, tangential, rolling, context,
        )?)),
        LawSpec::Custom(custom) => registry.build(custom, context),
        LawSpec::Nscd(law) => Err(LawError::Invalid {
            law: law.name().to_owned(),
            message: format!(
                "this law acts on impulses and needs solver `nscd`, but the pair ({}, {}) is run by solver `explicit`, which takes force laws (`composed(...)` or `custom(...)`)",
                context.name_i, context.name_j
            ),
        }),
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Normal {
    Hooke { stiffness: f64 },
    Hertz { effective_modulus: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Damping {
    None,
    MassVelocity { gamma_n: f64 },
    LinearRestitution { zeta: f64 },
    HertzRestitution { gamma: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Tangential {
    None,
    LinearHistory {
        stiffness: f64,
        gamma_t: f64,
        friction: f64,
    },
    Mindlin {
        shear_modulus: f64,
        friction: f64,
    },
}

/// The built-in law: normal + damping + tangential + rolling, chosen by keyword.
#[derive(Clone, Debug, PartialEq)]
pub struct ComposedLaw {
    name: String,
    normal: Normal,
    damping: Damping,
    tangential: Tangential,
    rolling_coefficient: Option<f64>,
    /// 2π W of a DMT cohesion (N/m): the pull is this × R* while in contact; 0: none.
    cohesion: f64,
    /// Constant pull F_c (N) of the unilateral cohesive law; 0: none.
    constant_pull: f64,
    /// Gap (m) up to which `constant_pull` acts.
    attraction_distance: f64,
}

fn checked(
    field: &'static str,
    value: f64,
    ctx: &PairContext,
    valid: fn(f64) -> bool,
    reason: &'static str,
) -> Result<f64, LawError> {
    if value.is_finite() && valid(value) {
        Ok(value)
    } else {
        Err(LawError::Parameter {
            pair: ctx.pair_name(),
            field,
            value,
            reason,
        })
    }
}

fn positive(field: &'static str, value: f64, ctx: &PairContext) -> Result<f64, LawError> {
    checked(field, value, ctx, |v| v > 0.0, "must be finite and > 0")
}

fn non_negative(field: &'static str, value: f64, ctx: &PairContext) -> Result<f64, LawError> {
    checked(field, value, ctx, |v| v >= 0.0, "must be finite and >= 0")
}

impl ComposedLaw {
    /// Check the parameters and bake the material constants of the pair.
    pub fn new(
        normal: &NormalSpec,
        damping: &DampingSpec,
        tangential: &TangentialSpec,
        rolling: &RollingSpec,
        ctx: &PairContext,
    ) -> Result<Self, LawError> {
        let normal_model = match normal {
            NormalSpec::Hooke { stiffness } => Normal::Hooke {
                stiffness: positive("stiffness", *stiffness, ctx)?,
            },
            NormalSpec::Cohesive { stiffness, .. } => Normal::Hooke {
                stiffness: positive("stiffness", *stiffness, ctx)?,
            },
            NormalSpec::Hertz | NormalSpec::Dmt { .. } => Normal::Hertz {
                effective_modulus: effective_modulus(ctx.material_i, ctx.material_j),
            },
        };
        let cohesion = match normal {
            NormalSpec::Dmt { work_of_adhesion } => {
                2.0 * std::f64::consts::PI
                    * non_negative("work_of_adhesion", *work_of_adhesion, ctx)?
            }
            _ => 0.0,
        };
        let (constant_pull, attraction_distance) = match normal {
            NormalSpec::Cohesive {
                cohesion,
                attraction_distance,
                ..
            } => (
                non_negative("cohesion", *cohesion, ctx)?,
                non_negative("attraction_distance", *attraction_distance, ctx)?,
            ),
            _ => (0.0, 0.0),
        };
        let damping_model = match (damping, normal_model) {
            (DampingSpec::None, _) => Damping::None,
            (DampingSpec::MassVelocity { gamma_n }, _) => Damping::MassVelocity {
                gamma_n: non_negative("gamma_n", *gamma_n, ctx)?,
            },
            (DampingSpec::Restitution { coefficient }, n) => {
                if !(*coefficient > 0.0 && *coefficient <= 1.0) {
                    return Err(LawError::Parameter {
                        pair: ctx.pair_name(),
                        field: "coefficient",
                        value: *coefficient,
                        reason: "a restitution coefficient must be in (0, 1]",
                    });
                }
                match n {
                    Normal::Hooke { .. } => Damping::LinearRestitution {
                        zeta: lsd_damping_ratio(*coefficient),
                    },
                    Normal::Hertz { .. } => Damping::HertzRestitution {
                        gamma: hertz_gamma_for_restitution(*coefficient),
                    },
                }
            }
        };
        let tangential_model = match tangential {
            TangentialSpec::None => Tangential::None,
            TangentialSpec::LinearHistory {
                stiffness,
                gamma_t,
                friction,
            } => Tangential::LinearHistory {
                stiffness: positive("stiffness", *stiffness, ctx)?,
                gamma_t: non_negative("gamma_t", *gamma_t, ctx)?,
                friction: non_negative("friction", *friction, ctx)?,
            },
            TangentialSpec::Mindlin { friction } => Tangential::Mindlin {
                shear_modulus: effective_shear_modulus(ctx.material_i, ctx.material_j),
                friction: non_negative("friction", *friction, ctx)?,
            },
        };
        let rolling_coefficient = match rolling {
            RollingSpec::None => None,
            RollingSpec::Elastic { coefficient } => {
                Some(non_negative("coefficient", *coefficient, ctx)?)
            }
        };
        let name = format!(
            "{}+{}+{}+{}",
            match normal {
                NormalSpec::Hooke { .. } => "hooke",
                NormalSpec::Hertz => "hertz",
                NormalSpec::Dmt { .. } => "dmt",
                NormalSpec::Cohesive { .. } => "cohesive",
            },
            match damping {
                DampingSpec::None => "none",
                DampingSpec::MassVelocity { .. } => "mass_velocity",
                DampingSpec::Restitution { .. } => "restitution",
            },
            match tangential {
                TangentialSpec::None => "none",
                TangentialSpec::LinearHistory { .. } => "linear_history",
                TangentialSpec::Mindlin { .. } => "mindlin",
            },
            match rolling {
                RollingSpec::None => "none",
                RollingSpec::Elastic { .. } => "elastic",
            }
        );
        Ok(Self {
            name,
            normal: normal_model,
            damping: damping_model,
            tangential: tangential_model,
            rolling_coefficient,
            cohesion,
            constant_pull,
            attraction_distance,
        })
    }

    /// Elastic normal force (N), tangent stiffness (N/m) and stored energy (J) at overlap δ.
    #[inline]
    fn elastic_normal(&self, overlap: f64, effective_radius: f64) -> (f64, f64, f64) {
        match self.normal {
            Normal::Hooke { stiffness } => (
                stiffness * overlap,
                stiffness,
                0.5 * stiffness * overlap * overlap,
            ),
            Normal::Hertz { effective_modulus } => {
                let a = (effective_radius * overlap).sqrt();
                let force = 4.0 / 3.0 * effective_modulus * a * overlap;
                (force, 2.0 * effective_modulus * a, 0.4 * force * overlap)
            }
        }
    }
}

impl ContactLaw for ComposedLaw {
    fn range(&self) -> f64 {
        if self.constant_pull > 0.0 {
            self.attraction_distance
        } else {
            0.0
        }
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn response(&self, s: &ContactState, h: &mut ContactHistory) -> ContactResponse {
        self.respond(s, h)
    }

    fn stiffness(
        &self,
        effective_radius: f64,
        effective_mass: f64,
        overlap: f64,
    ) -> StiffnessEstimate {
        self.stiffness_at(effective_radius, effective_mass, overlap)
    }

    fn uses_material_moduli(&self) -> bool {
        matches!(self.normal, Normal::Hertz { .. })
            || matches!(self.tangential, Tangential::Mindlin { .. })
    }

    fn as_composed(&self) -> Option<&ComposedLaw> {
        Some(self)
    }
}

impl ComposedLaw {
    /// The force law; `ContactLaw::response` calls this, and solvers call it directly so
    /// that it inlines into their loop.
    #[inline(always)]
    pub fn respond(&self, s: &ContactState, h: &mut ContactHistory) -> ContactResponse {
        let n = s.normal;
        let overlap = s.overlap;
        if overlap <= 0.0 {
            *h = ContactHistory::default();
            if self.constant_pull > 0.0 && overlap > -self.attraction_distance {
                // inside the attraction distance: the pull alone; its potential
                // −F_c (d_w + δ) is zero at the edge of the range
                let pull = self.constant_pull;
                return ContactResponse {
                    force: n * -pull,
                    normal_force: -pull,
                    rolling_torque: 0.0,
                    energy: ContactEnergy {
                        stored: -pull * (self.attraction_distance + overlap),
                        ..Default::default()
                    },
                };
            }
            return ContactResponse::default();
        }
        let vn = s.relative_velocity.dot(n);
        let vt = s.relative_velocity - n * vn;
        let (elastic, kn_tangent, mut stored) = self.elastic_normal(overlap, s.effective_radius);
        let damping_force = match self.damping {
            Damping::None => 0.0,
            Damping::MassVelocity { gamma_n } => -s.effective_mass * gamma_n * vn,
            Damping::LinearRestitution { zeta } => {
                -2.0 * zeta * (s.effective_mass * kn_tangent).sqrt() * vn
            }
            Damping::HertzRestitution { gamma } => {
                -2.0 * gamma * (s.effective_mass * kn_tangent).sqrt() * vn
            }
        };
        let mut normal_force = elastic + damping_force;
        if matches!(self.damping, Damping::HertzRestitution { .. }) && normal_force < 0.0 {
            normal_force = 0.0; // Thornton et al. (2013) clip: no tensile force
        }
        let applied_damping = normal_force - elastic;
        let mut damping_energy = -applied_damping * vn * s.dt;
        let mut friction_energy = 0.0;

        // Keep the tangential history in the current tangent plane by removing its normal
        // component, as LAMMPS `gran/hooke/history` does ("rotate shear displacements").
        let project = |v: Vector| -> Vector { v - n * v.dot(n) };
        let limit = |mu: f64| mu * (normal_force.abs() + self.constant_pull);
        let mut kt_current = 0.0;
        let tangential_force = match self.tangential {
            Tangential::None => {
                h.tangential = Vector::ZERO;
                Vector::ZERO
            }
            Tangential::LinearHistory {
                stiffness,
                gamma_t,
                friction,
            } => {
                kt_current = stiffness;
                let xi = project(h.tangential) + vt * s.dt;
                let damp = vt * (s.effective_mass * gamma_t);
                let (ft, xi_new, slip) = capped_spring(xi, damp, stiffness, limit(friction));
                match slip {
                    Some(e) => friction_energy += e,
                    None => damping_energy += damp.dot(vt) * s.dt,
                }
                h.tangential = xi_new;
                stored += 0.5 * stiffness * xi_new.length_squared();
                ft
            }
            Tangential::Mindlin {
                shear_modulus,
                friction,
            } => {
                let kt = 8.0 * shear_modulus * (s.effective_radius * overlap).sqrt();
                kt_current = kt;
                let trial = project(h.tangential) - vt * (kt * s.dt);
                let cap = limit(friction);
                let mag2 = trial.length_squared();
                let ft = if mag2 > cap * cap {
                    trial * (cap / mag2.sqrt())
                } else {
                    trial
                };
                if kt > 0.0 {
                    // slip energy = F_cap · (F_trial − F_cap) / k_t
                    friction_energy += ft.dot(trial - ft) / kt;
                    stored += ft.length_squared() / (2.0 * kt);
                }
                h.tangential = ft;
                ft
            }
        };
        let rolling_torque = match self.rolling_coefficient {
            None => 0.0,
            Some(mu_r) => {
                let r2 = s.effective_radius * s.effective_radius;
                let kr = kt_current.max(kn_tangent * 2.0 / 7.0) * r2;
                let trial = h.rolling - kr * s.relative_angular_velocity * s.dt;
                let cap = mu_r * s.effective_radius * normal_force.abs();
                let m = trial.clamp(-cap, cap);
                if kr > 0.0 {
                    friction_energy += m * (trial - m) / kr;
                    stored += m * m / (2.0 * kr);
                }
                h.rolling = m;
                m
            }
        };
        // DMT cohesion: a constant pull while touching, after the friction and rolling limits
        // (which take the repulsive part); its potential −F_ad δ goes to zero at separation
        let pull = self.cohesion * s.effective_radius;
        stored -= pull * overlap + self.constant_pull * (self.attraction_distance + overlap);
        let normal_force = normal_force - pull - self.constant_pull;
        ContactResponse {
            force: n * normal_force + tangential_force,
            normal_force,
            rolling_torque,
            energy: ContactEnergy {
                stored,
                friction: friction_energy,
                damping: damping_energy,
            },
        }
    }

    /// Stiffness at a reference state (see `ContactLaw::stiffness`).
    pub fn stiffness_at(
        &self,
        effective_radius: f64,
        effective_mass: f64,
        overlap: f64,
    ) -> StiffnessEstimate {
        let (_, kn, _) = self.elastic_normal(overlap.max(0.0), effective_radius);
        let damping_ratio = match self.damping {
            Damping::None => 0.0,
            Damping::MassVelocity { gamma_n } => {
                effective_mass * gamma_n / (2.0 * (effective_mass * kn).sqrt())
            }
            Damping::LinearRestitution { zeta } => zeta,
            Damping::HertzRestitution { gamma } => gamma,
        };
        let tangential = match self.tangential {
            Tangential::None => 0.0,
            Tangential::LinearHistory { stiffness, .. } => stiffness,
            Tangential::Mindlin { shear_modulus, .. } => {
                8.0 * shear_modulus * (effective_radius * overlap.max(0.0)).sqrt()
            }
        };
        StiffnessEstimate {
            normal: kn,
            tangential,
            damping_ratio,
        }
    }
}

/// The linear tangential spring with Coulomb's cap (LAMMPS `gran/hooke/history`, PFC
/// `linear`): from the trial elongation ξ (m, in the tangent plane) and the tangential
/// damping force (N), the force F_t = −k_t ξ − damping, capped at `cap` (N); the elongation
/// kept; and, when the cap was reached, the slip energy (J).
#[inline(always)]
fn capped_spring(
    xi: Vector,
    damp: Vector,
    stiffness: f64,
    cap: f64,
) -> (Vector, Vector, Option<f64>) {
    let ft = -(xi * stiffness) - damp;
    let ft2 = ft.length_squared();
    if ft2 > cap * cap {
        let ft = ft * (cap / ft2.sqrt());
        let xi_new = -(ft + damp) / stiffness;
        // slip energy = spring force · slip (PFC): k ξ_new · (ξ_trial − ξ_new)
        (ft, xi_new, Some(stiffness * xi_new.dot(xi - xi_new)))
    } else {
        (ft, xi, None)
    }
}

/// `hooke + mass_velocity + linear_history + none` without cohesion or a constant pull:
/// LAMMPS `gran/hooke/history`, the law of most granular benchmarks, in a response of its
/// own. It is [`ComposedLaw::respond`] with the other models' terms left out (each of them
/// zero for this law), operation for operation, so it gives the same bits; without the
/// matches on the models and the unused terms, the contact kernel keeps more of a contact in
/// registers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HookeHistory {
    /// Normal stiffness k_n (N/m).
    pub normal_stiffness: f64,
    /// Normal damping γ_n (1/s): F_d = −m* γ_n v_n.
    pub gamma_n: f64,
    /// Tangential stiffness k_t (N/m).
    pub tangential_stiffness: f64,
    /// Tangential damping γ_t (1/s).
    pub gamma_t: f64,
    /// Coulomb friction coefficient μ.
    pub friction: f64,
}

impl ComposedLaw {
    /// This law as a [`HookeHistory`], if it is one.
    pub fn as_hooke_history(&self) -> Option<HookeHistory> {
        match (self.normal, self.damping, self.tangential) {
            (
                Normal::Hooke { stiffness },
                Damping::MassVelocity { gamma_n },
                Tangential::LinearHistory {
                    stiffness: kt,
                    gamma_t,
                    friction,
                },
            ) if self.rolling_coefficient.is_none()
                && self.cohesion == 0.0
                && self.constant_pull == 0.0 =>
            {
                Some(HookeHistory {
                    normal_stiffness: stiffness,
                    gamma_n,
                    tangential_stiffness: kt,
                    gamma_t,
                    friction,
                })
            }
            _ => None,
        }
    }
}

impl HookeHistory {
    /// The response, as [`ComposedLaw::respond`] gives it for this law (the same bits).
    #[inline(always)]
    pub fn respond(&self, s: &ContactState, h: &mut ContactHistory) -> ContactResponse {
        let n = s.normal;
        let overlap = s.overlap;
        if overlap <= 0.0 {
            *h = ContactHistory::default();
            return ContactResponse::default();
        }
        let vn = s.relative_velocity.dot(n);
        let vt = s.relative_velocity - n * vn;
        let k = self.normal_stiffness;
        let elastic = k * overlap;
        let mut stored = 0.5 * k * overlap * overlap;
        let normal_force = elastic + -s.effective_mass * self.gamma_n * vn;
        let applied_damping = normal_force - elastic;
        let mut damping_energy = -applied_damping * vn * s.dt;
        let mut friction_energy = 0.0;
        // the history kept in the tangent plane, as in `ComposedLaw::respond`
        let kt = self.tangential_stiffness;
        let xi = h.tangential - n * h.tangential.dot(n) + vt * s.dt;
        let damp = vt * (s.effective_mass * self.gamma_t);
        let cap = self.friction * normal_force.abs();
        let (ft, xi_new, slip) = capped_spring(xi, damp, kt, cap);
        match slip {
            Some(e) => friction_energy += e,
            None => damping_energy += damp.dot(vt) * s.dt,
        }
        h.tangential = xi_new;
        stored += 0.5 * kt * xi_new.length_squared();
        ContactResponse {
            force: n * normal_force + ft,
            normal_force,
            rolling_torque: 0.0,
            energy: ContactEnergy {
                stored,
                friction: friction_energy,
                damping: damping_energy,
            },
        }
    }
}

#[cfg(test)]
mod tests;
