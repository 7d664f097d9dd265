//! The installation of a planned run: walls, the run's resources, each feature's resources
//! and systems, then the particles and bonds, and the schedule initialised.

use super::bond_network::spawn_bonds;
use super::measurements::Measurements;
use super::plan::Plan;
use super::seeds::Seed;
use super::solver::Solver;
use super::time_step::Masses;
use crate::spec::*;
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::LogLevel;
use tribodem_core::health::EnergyWatch;
use tribodem_core::*;
use tribodem_geometry::{NeighbourList, NeighbourSettings, Vector};
use tribodem_solvers::shared::RunPlan;

/// A world holding the planned run, and its step schedule with the solver's and the
/// measurements' systems (not yet initialised).
pub(crate) fn install(
    s: &Scenario,
    plan: Plan,
    solver: Solver,
    measurements: Measurements,
    recorder: Option<Recorder>,
    ambiguity: LogLevel,
) -> (World, Schedule) {
    let mut world = World::new();
    let mut schedule = new_step_schedule(ambiguity);
    spawn_walls(&mut world, s, &plan.wall_materials);
    let health = health_config(s, &plan);
    let inertial = inertial_number_inputs(s, &plan);
    let Plan {
        shape,
        table,
        seeds,
        first_body,
        masses,
        pairs,
        bonds,
        stages,
        total_steps,
        range,
        ..
    } = plan;
    world.insert_resource(IntegratorConfig {
        dt: s.time_step,
        gravity: s.gravity,
        local_damping: s.damping.local,
        viscous_damping: s.damping.viscous,
        mass_scaling: s.mass_scaling,
        shape,
    });
    world.insert_resource(SimulationClock::default());
    world.insert_resource(table);
    world.insert_resource(pairs);
    world.insert_resource(ParticleStore::default());
    world.insert_resource(contact_store(s, range));
    world.insert_resource(WallStore::default());
    world.insert_resource(EnergyLedger::default());
    world.insert_resource(health);
    world.insert_resource(EnergyWatch::default());
    world.insert_resource(tribodem_solvers::shared::StepFlags::default());
    world.insert_resource(Halt::default());
    world.insert_resource(stages);
    world.insert_resource(RunPlan { total_steps });
    world.insert_resource(inertial);
    world.insert_resource(recorder.unwrap_or_default());
    measurements.install(&mut world, &mut schedule);
    world.insert_resource(particle_groups(&seeds));
    solver.install(&mut world, &mut schedule);
    // counted as the executor will run it (with its sync points), so that a system added
    // later shows as a larger count
    world.insert_resource(ComponentSync::new(usize::MAX));
    world.insert_resource(BondBreaks::default());
    world.init_resource::<Schedules>();
    // Particles and bonds are spawned after the resources (the bond store is filled in
    // place, and the schedule's resource exists before it is initialised): every resource
    // is an entity with a sparse set indexed by entity, so a resource spawned after N
    // particles costs 4 N bytes.
    world.insert_resource(BondStore::default());
    spawn_particles(&mut world, s, &seeds, &masses, first_body);
    *world.resource_mut::<BondStore>() = spawn_bonds(&mut world, bonds.list, seeds.len());
    (world, schedule)
}

/// One entity per wall, with its drive, in wall order.
fn spawn_walls(world: &mut World, s: &Scenario, wall_materials: &[u16]) {
    for (k, (w, &m)) in s.walls.iter().zip(wall_materials).enumerate() {
        world.spawn((
            Wall {
                name: w.name.clone(),
                index: k as u32,
                shape: w.shape,
                material: m,
                displacement: Vector::ZERO,
                velocity: Vector::ZERO,
            },
            w.drive.clone(),
            DriveStart::default(),
            Reaction::default(),
        ));
    }
}

/// The contact store over a Verlet list of the scenario's skin and the laws' `range` (m).
fn contact_store(s: &Scenario, range: f64) -> ContactStore {
    let mut neighbours = NeighbourList::new(NeighbourSettings {
        skin: s.skin,
        range,
    });
    // the non-smooth solver gathers every contact through the reverse index
    neighbours.keep_incoming = matches!(s.solver, SolverSpec::Nscd { .. });
    ContactStore {
        neighbours,
        ..Default::default()
    }
}

/// The health checks: the domain particles must stay in, and the energy floor below which
/// the budget's balance is not judged (a micro-overlap of every particle at the stiffness
/// the critical time step implies).
fn health_config(s: &Scenario, plan: &Plan) -> HealthConfig {
    let (domain_min, domain_max) = domain(s, &plan.seeds);
    let r_min = plan
        .seeds
        .iter()
        .map(|s| s.radius)
        .fold(f64::INFINITY, f64::min);
    let m_min = plan
        .masses
        .mass
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let critical = plan.critical.time_step;
    let k_critical = if critical.is_finite() {
        m_min * (2.0 / critical).powi(2)
    } else {
        0.0
    };
    HealthConfig {
        domain_min,
        domain_max,
        energy_tolerance: 0.1,
        energy_floor: plan.seeds.len() as f64 * 0.5 * k_critical * (1e-6 * r_min).powi(2),
    }
}

/// The domain box: the scenario's, or ten times the box around the particles and walls.
fn domain(s: &Scenario, seeds: &[Seed]) -> (Vector, Vector) {
    if let DomainSpec::Box { min, max } = s.domain {
        return (min, max);
    }
    let mut lo = Vector::splat(f64::INFINITY);
    let mut hi = Vector::splat(f64::NEG_INFINITY);
    for sd in seeds {
        lo = lo.min(sd.position - Vector::splat(sd.radius));
        hi = hi.max(sd.position + Vector::splat(sd.radius));
    }
    for w in &s.walls {
        let pts = match w.shape {
            WallShape::HalfPlane { point, .. } => [point, point],
            WallShape::Segment { start, end } => [start, end],
        };
        for p in pts {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    let centre = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo).max(Vector::splat((hi - lo).max_element()));
    (centre - half * 10.0, centre + half * 10.0)
}

/// The grain size, density and thickness of the inertial number I = γ̇ d √(ρ/p).
fn inertial_number_inputs(s: &Scenario, plan: &Plan) -> InertialNumberInputs {
    let mean_diameter = plan.mean_diameter();
    let density = plan.grains().first().map_or(0.0, |g| {
        s.materials[g.material as usize].density * s.mass_scaling
    });
    InertialNumberInputs {
        mean_diameter,
        density,
        thickness: plan.shape.thickness().unwrap_or(2.0 * mean_diameter),
    }
}

/// The group (column) of every particle; no array when no particle has a group (4 B per
/// particle saved).
fn particle_groups(seeds: &[Seed]) -> ParticleGroups {
    let grouped = seeds.iter().any(|sd| sd.group != 0);
    ParticleGroups(if grouped {
        seeds.iter().map(|sd| sd.group).collect()
    } else {
        Vec::new()
    })
}

/// Spawn the particles (in one batch, so the ECS tables are sized once) and the rigid bodies.
fn spawn_particles(
    world: &mut World,
    s: &Scenario,
    seeds: &[Seed],
    masses: &Masses,
    first_body: usize,
) {
    let components = |k: usize, sd: &Seed| {
        (
            ParticleId(k as u32),
            Position(sd.position),
            Velocity(sd.velocity),
            Angle(0.0),
            AngularVelocity(sd.angular_velocity),
            Radius(sd.radius),
            Mass(masses.mass[k]),
            MomentOfInertia(masses.inertia[k]),
            MaterialIndex(sd.material),
            if sd.fixed {
                Motion::Fixed
            } else {
                Motion::Free
            },
        )
    };
    world
        .spawn_batch(
            seeds[..first_body]
                .iter()
                .enumerate()
                .map(|(k, sd)| components(k, sd)),
        )
        .for_each(drop);
    for (k, sd) in seeds.iter().enumerate().skip(first_body) {
        let spec = &s.bodies[k - first_body];
        world.spawn((
            components(k, sd),
            RigidBody {
                name: spec.name.clone(),
            },
            spec.drive.clone(),
            DriveStart {
                time: 0.0,
                position: sd.position,
                ..Default::default()
            },
            SpringAnchor {
                position: sd.position,
                drive: spec.drive.clone(),
            },
            Reaction::default(),
        ));
    }
}
