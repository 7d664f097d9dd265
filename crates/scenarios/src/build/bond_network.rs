//! The bond network: the bonds a scenario's `bonds` entries install between the seeds, the
//! time step they allow, and their entities and solver arrays.

use super::context::Ctx;
use super::seeds::{material_index, Seed};
use super::time_step::Masses;
use crate::error::ScenarioError;
use crate::spec::Scenario;
use bevy_ecs::prelude::*;
use tribodem_core::{Bond, BondStore, MaterialTable, PairTable, ParticleId, ParticleShape};
use tribodem_geometry::Vector;

/// The bonds to install and the time step they allow.
pub(crate) struct Bonds {
    pub(crate) list: Vec<crate::bonds::NewBond>,
    /// The bond network's critical time step (s) and the particle that sets it.
    pub(crate) critical: Option<(f64, usize)>,
}

/// The bonds of the scenario between the seeds, each entry validated; none when there are
/// no `bonds` entries.
pub(crate) fn plan_bonds(
    s: &Scenario,
    table: &MaterialTable,
    pairs: &PairTable,
    seeds: &[Seed],
    masses: &Masses,
    shape: ParticleShape,
    ctx: &Ctx,
) -> Result<Bonds, ScenarioError> {
    if s.bonds.is_empty() {
        return Ok(Bonds {
            list: Vec::new(),
            critical: None,
        });
    }
    let Some(thickness) = shape.thickness() else {
        return Err(ctx.invalid(
            "shape",
            "sphere",
            "bonds need discs of a thickness (`shape: disc(thickness: t)`): the bond area 2R̄t and Ī = (2/3)tR̄³ are 2D",
        ));
    };
    let mut spec_materials = Vec::new();
    for (k, b) in s.bonds.iter().enumerate() {
        crate::bonds::validate(b)
            .map_err(|e| ctx.invalid(format!("bonds[{k}].{}", e.field), e.value, e.reason))?;
        let path = format!("bonds[{k}].pair");
        spec_materials.push((
            material_index(table, &b.pair.0, &path, ctx)?,
            material_index(table, &b.pair.1, &path, ctx)?,
        ));
    }
    let positions: Vec<Vector> = seeds.iter().map(|sd| sd.position).collect();
    let radii: Vec<f64> = seeds.iter().map(|sd| sd.radius).collect();
    let materials: Vec<u16> = seeds.iter().map(|sd| sd.material).collect();
    let list = crate::bonds::find_bonds(
        &s.bonds,
        &spec_materials,
        &positions,
        &radii,
        &materials,
        thickness,
        s.seed,
    );
    let free: Vec<bool> = seeds.iter().map(|sd| !sd.fixed).collect();
    let contact = |a: u32, b: u32| {
        let (a, b) = (a as usize, b as usize);
        let r = radii[a] * radii[b] / (radii[a] + radii[b]);
        let m = masses.mass[a] * masses.mass[b] / (masses.mass[a] + masses.mass[b]);
        let k = pairs
            .law(materials[a], materials[b])
            .stiffness(r, m, 0.01 * r);
        (k.normal, k.tangential)
    };
    let critical = crate::bonds::bond_critical_time_step(
        &list,
        &radii,
        &masses.mass,
        &masses.inertia,
        &free,
        contact,
    );
    Ok(Bonds {
        critical: critical.0.is_finite().then_some(critical),
        list,
    })
}

/// Spawn one entity per bond and fill the solver's bond arrays.
pub(crate) fn spawn_bonds(
    world: &mut World,
    list: Vec<crate::bonds::NewBond>,
    particles: usize,
) -> BondStore {
    let mut store = BondStore::default();
    for (k, b) in list.into_iter().enumerate() {
        let entity = world
            .spawn(Bond {
                a: ParticleId(b.pair.0),
                b: ParticleId(b.pair.1),
                index: k as u32,
            })
            .id();
        store.pairs.push(b.pair);
        store.models.push(b.model);
        store.states.push(Default::default());
        store.intact.push(true);
        store.weak.push(b.weak);
        store.entities.push(entity);
    }
    store.intact_count = store.pairs.len() as u64;
    store.index_contact_bonds(particles);
    store
}
