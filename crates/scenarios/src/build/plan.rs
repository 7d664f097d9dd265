//! The plan of a run: everything a scenario implies that can be checked or computed before a
//! world exists (materials, seeds, masses, law tables, bonds, the time step, the stages), in
//! the order in which the refusals are reported.

use super::bond_network::{plan_bonds, Bonds};
use super::context::Ctx;
use super::laws::{pair_table, used_pairs};
use super::nscd::nscd_law_table;
use super::seeds::{all_seeds, material_index, materials, sort_in_space, Seed};
use super::stages::stage_plan;
use super::time_step::{masses, CriticalStep, Masses};
use crate::error::ScenarioError;
use crate::spec::*;
use tribodem_contact_laws::LawRegistry;
use tribodem_core::{MaterialTable, PairTable, ParticleShape};
use tribodem_geometry::Vector;
use tribodem_solvers::nscd::NscdLawTable;
use tribodem_solvers::shared::StagePlan;

/// A checked scenario's run, before a world exists.
pub(crate) struct Plan {
    pub(crate) shape: ParticleShape,
    pub(crate) table: MaterialTable,
    /// The grains, then the rigid bodies from `first_body` on.
    pub(crate) seeds: Vec<Seed>,
    pub(crate) first_body: usize,
    pub(crate) masses: Masses,
    /// The material of each wall, in wall order.
    pub(crate) wall_materials: Vec<u16>,
    /// The explicit solver's force laws (empty for NSCD).
    pub(crate) pairs: PairTable,
    /// The NSCD solver's impulse laws (`None` for the explicit solver).
    pub(crate) nscd: Option<NscdLawTable>,
    pub(crate) bonds: Bonds,
    pub(crate) critical: CriticalStep,
    pub(crate) stages: StagePlan,
    pub(crate) total_steps: u64,
    /// The longest reach of a law beyond contact (m), searched on top of the skin.
    pub(crate) range: f64,
}

impl Plan {
    /// The mean grain diameter (m); 0 without grains.
    pub(crate) fn mean_diameter(&self) -> f64 {
        let grains = self.grains();
        if grains.is_empty() {
            return 0.0;
        }
        2.0 * grains.iter().map(|g| g.radius).sum::<f64>() / grains.len() as f64
    }

    /// The grains: every seed but the rigid bodies.
    pub(crate) fn grains(&self) -> &[Seed] {
        &self.seeds[..self.first_body]
    }
}

/// Check the scenario and plan its run; `steps` overrides the stages' total.
pub(crate) fn plan(
    s: &Scenario,
    registry: &LawRegistry,
    steps: Option<u64>,
    ctx: &Ctx,
) -> Result<Plan, ScenarioError> {
    let shape = crate::checks::settings(s, ctx)?;
    let table = materials(s, ctx)?;
    crate::checks::generator_origins(s, ctx)?;
    crate::limits::check_particle_count(s, crate::limits::available_memory())
        .map_err(|m| ctx.inconsistent(m))?;
    let (mut seeds, first_body) = all_seeds(s, &table, ctx)?;
    check_placement(s, &seeds, ctx)?;
    // after the checks, whose messages name particles in the listed order
    if s.particle_order == ParticleOrder::Spatial {
        sort_in_space(&mut seeds[..first_body]);
    }
    let wall_materials: Vec<u16> = s
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| material_index(&table, &w.material, &format!("walls[{k}]"), ctx))
        .collect::<Result<_, _>>()?;
    let mut particle_materials: Vec<u16> = seeds.iter().map(|s| s.material).collect();
    particle_materials.sort_unstable();
    particle_materials.dedup();
    let used = used_pairs(&particle_materials, &wall_materials);
    let (pairs, nscd) = law_tables(s, &table, &used, &seeds, registry, ctx)?;
    let masses = masses(s, shape, &table, &seeds);
    let critical = match nscd {
        None => CriticalStep::of_pairs(
            &used,
            &particle_materials,
            &wall_materials,
            &seeds,
            &masses,
            &table,
            &pairs,
        ),
        Some(_) if !s.bonds.is_empty() => return Err(ctx.inconsistent(
            "`bonds` need solver `explicit`: solver `nscd` treats particles as rigid and has no bond model; use a cohesive law (`nscd(iqs_wet_ds_clb(...))`) instead",
        )),
        Some(_) => CriticalStep::none_for_nscd(),
    };
    let bonds = plan_bonds(s, &table, &pairs, &seeds, &masses, shape, ctx)?;
    let critical = critical.with_bonds(&bonds);
    critical.check(s.time_step, ctx)?;
    let (stages, all_steps) = stage_plan(s, ctx)?;
    let range = pairs.max_range() + nscd.as_ref().map_or(0.0, |t| t.max_range());
    Ok(Plan {
        shape,
        table,
        seeds,
        first_body,
        masses,
        wall_materials,
        pairs,
        nscd,
        bonds,
        critical,
        stages,
        total_steps: steps.unwrap_or(all_steps),
        range,
    })
}

/// The walls, the domain, the recording, the names and the drives well formed, and no
/// particle starting deep in another or in a wall.
fn check_placement(s: &Scenario, seeds: &[Seed], ctx: &Ctx) -> Result<(), ScenarioError> {
    crate::checks::walls(s, ctx)?;
    crate::checks::domain(s, ctx)?;
    crate::checks::recording(s, ctx)?;
    crate::checks::unique_body_names(s, ctx)?;
    crate::checks::drives(s, ctx)?;
    let positions: Vec<Vector> = seeds.iter().map(|s| s.position).collect();
    let radii: Vec<f64> = seeds.iter().map(|s| s.radius).collect();
    crate::checks::initial_overlaps(&positions, &radii, ctx)?;
    crate::checks::wall_overlaps(s, &positions, &radii, ctx)
}

/// The law tables of the scenario's solver: the explicit solver's force laws, or the NSCD
/// solver's impulse laws beside an empty force table; then one law per pair checked.
fn law_tables(
    s: &Scenario,
    table: &MaterialTable,
    used: &[(u16, u16)],
    seeds: &[Seed],
    registry: &LawRegistry,
    ctx: &Ctx,
) -> Result<(PairTable, Option<NscdLawTable>), ScenarioError> {
    let out = match s.solver {
        SolverSpec::Explicit => (pair_table(s, table, used, registry, ctx)?, None),
        SolverSpec::Nscd { .. } => {
            let laws = nscd_law_table(s, table, used, seeds, ctx)?;
            let empty = PairTable {
                count: table.materials.len(),
                ..Default::default()
            };
            (empty, Some(laws))
        }
    };
    // after the tables, whose messages name a missing law first
    crate::checks::unique_laws(s, ctx)?;
    Ok(out)
}
