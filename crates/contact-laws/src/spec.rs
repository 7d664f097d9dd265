//! The catalogue of built-in laws as scenario keywords (typed serde enums, SI units).

use serde::{Deserialize, Serialize};

/// Normal force model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum NormalSpec {
    /// Linear spring F_n = k_n δ (LAMMPS `hooke`, PFC `linear`).
    Hooke {
        /// Normal stiffness k_n (N/m).
        stiffness: f64,
    },
    /// Hertz F_n = (4/3) E* √R* δ^{3/2}, E* and R* from the materials and radii
    /// (LAMMPS `hertz/material`; Johnson 1985 eq. 4.22).
    Hertz,
    /// Hertz with Derjaguin–Muller–Toporov cohesion (LAMMPS GRANULAR `dmt`): while the
    /// particles touch, F_n = (4/3) E* √R* δ^{3/2} − 2π R* W, so a contact pulls apart at
    /// F_ad = 2π R* W (Derjaguin convention, W = 2γ).
    Dmt {
        /// Work of adhesion W (J/m²).
        work_of_adhesion: f64,
    },
    /// The unilateral cohesive law of the MoS2 study as a force law (the explicit
    /// counterpart of `nscd(iqs_wet_ds_clb(...))`): a linear spring F_n = k_n δ in contact,
    /// and a constant pull F_c while the gap is below d_w, in contact too; the Coulomb limit
    /// of the tangential model acts on F_n + F_c, as LMGC90 applies it to r_n + F_c h.
    Cohesive {
        /// Normal stiffness k_n (N/m).
        stiffness: f64,
        /// Cohesive force F_c (N).
        cohesion: f64,
        /// Attraction distance d_w (m).
        attraction_distance: f64,
    },
}

/// Normal damping model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum DampingSpec {
    /// No damping.
    None,
    /// F_d = −m* γ_n v_n (LAMMPS `gran/hooke` damping, `mass_velocity`).
    MassVelocity {
        /// Damping rate γ_n (1/s).
        gamma_n: f64,
    },
    /// Damping chosen to give the restitution coefficient e: for Hooke the linear
    /// spring–dashpot c = 2ζ√(m* k_n), ζ(e) of docs/VALIDATION.md EX-3 (no tensile clipping); for Hertz
    /// c = 2γ√(m* S_n) with the total force clipped ≥ 0 (the model of Thornton et al. 2013,
    /// docs/VALIDATION.md EX-4), γ(e) solved exactly from the dimensionless impact rather than from
    /// their polynomial fit, which overdamps near e = 1 (see `hertz_gamma_for_restitution`).
    Restitution {
        /// Normal restitution coefficient e (0 < e ≤ 1).
        coefficient: f64,
    },
}

/// Tangential (friction) model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TangentialSpec {
    /// Frictionless.
    None,
    /// History spring ξ with Coulomb limit (LAMMPS `gran/hooke/history`, PFC `linear`):
    /// F_t = −(k_t ξ + m* γ_t v_t), |F_t| ≤ μ|F_n|, ξ rescaled to the limit when sliding.
    LinearHistory {
        /// Tangential stiffness k_t (N/m); LAMMPS's default is 2/7 k_n.
        stiffness: f64,
        /// Tangential damping rate γ_t (1/s); LAMMPS's default is γ_n / 2.
        gamma_t: f64,
        /// Coulomb friction coefficient μ (dimensionless).
        friction: f64,
    },
    /// Incremental Mindlin (no-slip) stiffness k_t = 8 G* a, a = √(R* δ), with Coulomb limit
    /// (Mindlin 1949; as YADE's `Law2_ScGeom_MindlinPhys_Mindlin`, docs/VALIDATION.md §2.3).
    Mindlin {
        /// Coulomb friction coefficient μ (dimensionless).
        friction: f64,
    },
}

/// Rolling resistance model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RollingSpec {
    /// No rolling resistance.
    None,
    /// Elastic–plastic rolling moment (PFC `rrlinear`; Ai et al. 2011 type A):
    /// ΔM_r = −k_r Δθ, k_r = k_t R*², |M_r| ≤ μ_r R* |F_n|.
    Elastic {
        /// Rolling friction coefficient μ_r (dimensionless).
        coefficient: f64,
    },
}

/// A contact law, as the scenario's pair table names it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum LawSpec {
    /// A built-in law composed by role.
    Composed {
        /// Normal force.
        normal: NormalSpec,
        /// Normal damping.
        damping: DampingSpec,
        /// Tangential force.
        tangential: TangentialSpec,
        /// Rolling resistance.
        rolling: RollingSpec,
    },
    /// A law registered from outside the core crates, by name, with named parameters.
    Custom(crate::registry::CustomLawSpec),
    /// A law of non-smooth contact dynamics on impulses (solver `nscd` only), e.g.
    /// `nscd(iqs_clb(friction: 0.3))`.
    Nscd(crate::impulse::ImpulseLaw),
}

impl LawSpec {
    /// A short name for messages: `composed`, `custom(NAME)` or the LMGC90 law name.
    pub fn kind(&self) -> String {
        match self {
            LawSpec::Composed { .. } => "composed".into(),
            LawSpec::Custom(c) => format!("custom({})", c.name),
            LawSpec::Nscd(l) => format!("nscd({})", l.name()),
        }
    }
}

impl LawSpec {
    /// Set one parameter by name, for parametric studies and `tribodem run --law`.
    ///
    /// Composed laws: `work_of_adhesion` (turns `hertz` into `dmt`, and `dmt` with 0 back
    /// into `hertz`), `stiffness` (of a `hooke` or `cohesive` normal), `cohesion`,
    /// `attraction_distance` (of `cohesive`), `friction` (of the tangential model). NSCD laws:
    /// see [`crate::impulse::ImpulseLaw::set_parameter`]. The error names what the law has.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String> {
        match self {
            LawSpec::Nscd(law) => law.set_parameter(name, value),
            LawSpec::Custom(c) => Err(format!(
                "custom({}) laws take their parameters from the registry; `{name}` cannot be set here",
                c.name
            )),
            LawSpec::Composed {
                normal, tangential, ..
            } => set_composed(normal, tangential, name, value),
        }
    }
}

fn set_composed(
    normal: &mut NormalSpec,
    tangential: &mut TangentialSpec,
    name: &str,
    value: f64,
) -> Result<(), String> {
    let slot = match (name, &mut *normal, &mut *tangential) {
        ("work_of_adhesion", NormalSpec::Hertz | NormalSpec::Dmt { .. }, _) => {
            *normal = if value == 0.0 {
                NormalSpec::Hertz
            } else {
                NormalSpec::Dmt {
                    work_of_adhesion: value,
                }
            };
            return Ok(());
        }
        (
            "stiffness",
            NormalSpec::Hooke { stiffness } | NormalSpec::Cohesive { stiffness, .. },
            _,
        ) => stiffness,
        ("cohesion", NormalSpec::Cohesive { cohesion, .. }, _) => cohesion,
        (
            "attraction_distance",
            NormalSpec::Cohesive {
                attraction_distance,
                ..
            },
            _,
        ) => attraction_distance,
        (
            "friction",
            _,
            TangentialSpec::LinearHistory { friction, .. } | TangentialSpec::Mindlin { friction },
        ) => friction,
        _ => {
            return Err(format!(
                "this composed law has no parameter `{name}`; it can set: {}",
                composed_parameters(normal, tangential).join(", ")
            ))
        }
    };
    *slot = value;
    Ok(())
}

fn composed_parameters(normal: &NormalSpec, tangential: &TangentialSpec) -> Vec<&'static str> {
    let mut names = match normal {
        NormalSpec::Hooke { .. } => vec!["stiffness"],
        NormalSpec::Hertz | NormalSpec::Dmt { .. } => vec!["work_of_adhesion"],
        NormalSpec::Cohesive { .. } => vec!["stiffness", "cohesion", "attraction_distance"],
    };
    if !matches!(tangential, TangentialSpec::None) {
        names.push("friction");
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hertz_law() -> LawSpec {
        LawSpec::Composed {
            normal: NormalSpec::Hertz,
            damping: DampingSpec::None,
            tangential: TangentialSpec::Mindlin { friction: 0.5 },
            rolling: RollingSpec::None,
        }
    }

    #[test]
    fn work_of_adhesion_turns_hertz_into_dmt_and_back() {
        let mut law = hertz_law();
        law.set_parameter("work_of_adhesion", 0.3).unwrap();
        let LawSpec::Composed { normal, .. } = &law else {
            unreachable!()
        };
        assert_eq!(
            *normal,
            NormalSpec::Dmt {
                work_of_adhesion: 0.3
            }
        );
        law.set_parameter("work_of_adhesion", 0.0).unwrap();
        assert_eq!(law, hertz_law());
    }

    #[test]
    fn an_unknown_parameter_names_the_ones_the_law_has() {
        let mut law = hertz_law();
        law.set_parameter("friction", 0.2).unwrap();
        let err = law.set_parameter("stiffness", 1e6).unwrap_err();
        assert!(err.contains("work_of_adhesion, friction"), "{err}");
    }
}
