//! Masses and the time step: the masses and moments of inertia under mass scaling, the
//! critical time step of velocity Verlet over the pairs that can touch and the bond network,
//! and the refusal of a time step above it.

use super::bond_network::Bonds;
use super::context::Ctx;
use super::seeds::Seed;
use crate::error::ScenarioError;
use crate::spec::Scenario;
use tribodem_core::{MaterialTable, PairTable, ParticleShape};
use tribodem_materials::rayleigh_time_step;
use tribodem_solvers::timestep::{pair_critical_time_step, Lightest};

/// Mass (kg, scaled) and moment of inertia (kg m²) of every seed, in seed order.
pub(crate) struct Masses {
    pub(crate) mass: Vec<f64>,
    pub(crate) inertia: Vec<f64>,
}

/// The masses of the seeds of shape `shape` under the scenario's mass scaling.
pub(crate) fn masses(
    s: &Scenario,
    shape: ParticleShape,
    table: &MaterialTable,
    seeds: &[Seed],
) -> Masses {
    let mass: Vec<f64> = seeds
        .iter()
        .map(|sd| {
            shape.mass(sd.radius, table.materials[sd.material as usize].density) * s.mass_scaling
        })
        .collect();
    let inertia = seeds
        .iter()
        .zip(&mass)
        .map(|(sd, m)| shape.inertia(*m, sd.radius))
        .collect();
    Masses { mass, inertia }
}

/// The critical time step (s) and what sets it.
pub(crate) struct CriticalStep {
    /// h_c (s); infinite when nothing limits it.
    pub(crate) time_step: f64,
    /// The mode and pair, or the bond network, that set it.
    pub(crate) mode: String,
    /// Smallest Rayleigh time step over materials with Hertz/Mindlin laws (s).
    pub(crate) rayleigh: Option<f64>,
}

impl CriticalStep {
    /// The implicit NSCD scheme has no stability limit.
    pub(crate) fn none_for_nscd() -> Self {
        Self {
            time_step: f64::INFINITY,
            mode: "none: Moreau–Jean NSCD is implicit in velocity, without a stability limit"
                .into(),
            rayleigh: None,
        }
    }

    /// The smallest critical step over the material pairs that can touch (`used`; a pair
    /// whose second material is a wall's only is a particle–wall pair), from the lightest
    /// free particle of each material.
    pub(crate) fn of_pairs(
        used: &[(u16, u16)],
        particle_materials: &[u16],
        wall_materials: &[u16],
        seeds: &[Seed],
        masses: &Masses,
        table: &MaterialTable,
        pairs: &PairTable,
    ) -> Self {
        let mut out = Self {
            time_step: f64::INFINITY,
            mode: String::from("none"),
            rayleigh: None,
        };
        for &(a, b) in used {
            let la = lightest(seeds, masses, a);
            let is_wall_pair = wall_materials.contains(&b) && !particle_materials.contains(&b);
            let lb = if is_wall_pair {
                Some(WALL)
            } else {
                lightest(seeds, masses, b)
            };
            let (Some(la), Some(lb)) = (la, lb) else {
                continue;
            };
            let law = pairs.law(a, b);
            let (h, mode) = pair_critical_time_step(law, la, lb);
            if h < out.time_step {
                out.time_step = h;
                out.mode = format!(
                    "{mode} mode of the ({}, {}) law `{}`",
                    table.materials[a as usize].name,
                    table.materials[b as usize].name,
                    law.name()
                );
            }
            if law.uses_material_moduli() {
                let r = rayleigh_time_step(&table.materials[a as usize], la.radius);
                out.rayleigh = Some(out.rayleigh.map_or(r, |x: f64| x.min(r)));
            }
        }
        out
    }

    /// The bond network's limit, where it is lower.
    pub(crate) fn with_bonds(mut self, bonds: &Bonds) -> Self {
        if let Some((h, i)) = bonds.critical {
            if h < self.time_step {
                self.time_step = h;
                self.mode = format!(
                    "bond network (Gershgorin bound over the {} bonds of particle {i})",
                    bonds.list.len()
                );
            }
        }
        self
    }

    /// Refuse a time step above the limit, with the limit, its cause and a safe step.
    pub(crate) fn check(&self, time_step: f64, ctx: &Ctx) -> Result<(), ScenarioError> {
        if time_step <= self.time_step {
            return Ok(());
        }
        Err(ctx.invalid(
            "time_step",
            time_step,
            format!(
                "above the stability limit of velocity Verlet: the critical time step is {:.4e} s, set by the {} \
                 (h_c = (2/ω)(√(1+ζ²) − ζ), ω = √(k/m*), lightest particles); use at most {:.4e} s (0.2 h_c)",
                self.time_step,
                self.mode,
                0.2 * self.time_step
            ),
        ))
    }
}

/// The lightest free particle of a material.
fn lightest(seeds: &[Seed], masses: &Masses, material: u16) -> Option<Lightest> {
    seeds
        .iter()
        .zip(masses.mass.iter().zip(&masses.inertia))
        .filter(|(s, _)| s.material == material && !s.fixed)
        .map(|(s, (m, i))| Lightest {
            mass: *m,
            radius: s.radius,
            inertia: *i,
        })
        .min_by(|a, b| a.mass.total_cmp(&b.mass))
}

/// A wall: immovable.
const WALL: Lightest = Lightest {
    mass: f64::INFINITY,
    radius: f64::INFINITY,
    inertia: f64::INFINITY,
};
