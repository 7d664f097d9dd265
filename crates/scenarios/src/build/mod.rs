//! Assemble a world and a step schedule from a scenario, refusing what is not physical.
//!
//! The path is **validate → plan → install**: [`plan::plan`] checks the scenario and computes
//! what needs no world (materials, seeds, masses, law tables, bonds, the time step, the
//! stages; `checks.rs` holds the load-time checks), then each feature checks its own inputs
//! ([`measurements::Measurements`], [`solver::Solver`]), and [`install::install`] spawns the
//! world, where each feature installs its own resources and systems.

mod bond_network;
mod context;
mod install;
mod laws;
mod measurements;
mod nscd;
mod plan;
mod seeds;
mod solver;
mod stages;
mod time_step;

pub(crate) use context::{finite_positive, Ctx};

use crate::error::ScenarioError;
use crate::spec::Scenario;
use bevy_ecs::schedule::LogLevel;
use tribodem_contact_laws::LawRegistry;
use tribodem_core::{ComponentSync, Recorder, Simulation};

/// Options of a build.
#[derive(Default)]
pub struct BuildOptions<'a> {
    /// File name for messages.
    pub file: String,
    /// Laws registered from outside the core crates.
    pub registry: Option<&'a LawRegistry>,
    /// Threads (0 = all cores).
    pub threads: usize,
    /// Where to record; `None` = no recording.
    pub recorder: Option<Recorder>,
    /// Override the total number of steps.
    pub steps: Option<u64>,
    /// Refuse a schedule with systems whose order is ambiguous (two systems of one set
    /// that touch the same data, one of them writing); for tests, as the schedule's order is
    /// fixed by bevy's executor whatever this says.
    pub refuse_ambiguities: bool,
}

/// Numbers found while building, for the run summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BuildInfo {
    /// Particles, bodies included.
    pub particles: usize,
    /// Walls.
    pub walls: usize,
    /// Critical time step of the explicit scheme (s).
    pub critical_time_step: f64,
    /// The mode and pair that set it.
    pub critical_mode: String,
    /// Smallest Rayleigh time step over materials with Hertz/Mindlin laws (s).
    pub rayleigh_time_step: Option<f64>,
    /// Time step / critical time step.
    pub time_step_ratio: f64,
    /// Steps to run.
    pub total_steps: u64,
}

/// A built experiment: the simulation and what was learned building it.
pub struct Experiment {
    /// The simulation.
    pub simulation: Simulation,
    /// Build numbers.
    pub info: BuildInfo,
}

/// Build the experiment a scenario describes.
pub fn build(s: &Scenario, options: BuildOptions) -> Result<Experiment, ScenarioError> {
    let default_registry = LawRegistry::default();
    let registry = options.registry.unwrap_or(&default_registry);
    let ctx = Ctx {
        file: &options.file,
    };
    let mut plan = plan::plan(s, registry, options.steps, &ctx)?;
    let measurements = measurements::Measurements::plan(s, &plan, &ctx)?;
    let solver = solver::Solver::plan(s, plan.nscd.take(), &ctx)?;
    let info = BuildInfo {
        particles: plan.seeds.len(),
        walls: s.walls.len(),
        critical_time_step: plan.critical.time_step,
        critical_mode: plan.critical.mode.clone(),
        rayleigh_time_step: plan.critical.rayleigh,
        time_step_ratio: s.time_step / plan.critical.time_step,
        total_steps: plan.total_steps,
    };
    let ambiguity = if options.refuse_ambiguities {
        LogLevel::Error
    } else {
        LogLevel::Ignore
    };
    let (mut world, mut schedule) =
        install::install(s, plan, solver, measurements, options.recorder, ambiguity);
    schedule
        .initialize(&mut world)
        .map_err(|e| ctx.inconsistent(format!("the step schedule: {e}")))?;
    world.resource_mut::<ComponentSync>().builtin_systems = schedule.systems_len();
    let simulation = Simulation::new(world, schedule, options.threads, info.total_steps)
        .map_err(|e| ctx.inconsistent(e))?;
    Ok(Experiment { simulation, info })
}

#[cfg(test)]
mod tests {
    use super::*;
    use tribodem_core::{ParticleId, Position, Radius};
    use tribodem_geometry::Vector;

    /// A 40 × 5 lattice (spacing 1.25 m, d ∈ [0.8, 1.2] m) and a body above it, in the
    /// given particle order; the spawned (id, position, radius) in id order.
    fn spawned(order: &str) -> Vec<(u32, Vector, f64)> {
        let text = format!(
            r#"Scenario(
    name: "order", shape: disc(thickness: 1.0), time_step: 1e-4, skin: 0.1,
    materials: [(name: "g", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1.0)],
    laws: [(pair: ("g", "g"), law: composed(normal: hooke(stiffness: 2e5),
            damping: none, tangential: none, rolling: none))],
    particles: [jittered_lattice(origin: (0.0, 0.0), columns: 40, rows: 5, spacing: 1.25,
                                 diameter: (0.8, 1.2), material: "g")],
    particle_order: {order},
    bodies: [(name: "ball", position: (25.0, 20.0), radius: 3.0, material: "g")],
    stages: [(name: "s", steps: 1)],
)"#
        );
        let s = crate::parse(&text, "order.ron").unwrap();
        let mut e = build(&s, BuildOptions::default()).unwrap();
        let world = &mut e.simulation.world;
        let mut q = world.query::<(&ParticleId, &Position, &Radius)>();
        let mut out: Vec<_> = q.iter(world).map(|(i, x, r)| (i.0, x.0, r.0)).collect();
        out.sort_by_key(|p| p.0);
        out
    }

    /// The largest id difference between lattice neighbours (centres within 1.5 spacings).
    fn farthest_neighbours(p: &[(u32, Vector, f64)]) -> u32 {
        let grains = &p[..p.len() - 1];
        let mut far = 0;
        for a in grains {
            for b in grains {
                if (a.1 - b.1).length() < 1.5 * 1.25 {
                    far = far.max(a.0.abs_diff(b.0));
                }
            }
        }
        far
    }

    #[test]
    fn no_bundled_scenario_has_systems_of_ambiguous_order() {
        for (name, text) in crate::BUNDLED {
            let s = crate::parse(text, name).unwrap();
            let options = BuildOptions {
                file: name.to_string(),
                steps: Some(1),
                refuse_ambiguities: true,
                ..Default::default()
            };
            if let Err(e) = build(&s, options) {
                panic!("{name}: {e}");
            }
        }
    }

    #[test]
    fn an_unknown_particle_order_is_refused_with_the_valid_names() {
        let text = "Scenario(name: \"o\", shape: sphere, time_step: 1e-4, skin: 0.1,\n\
                    materials: [], laws: [], particles: [],\n\
                    particle_order: hilbert, stages: [])";
        let e = crate::parse(text, "o.ron").unwrap_err().to_string();
        assert!(e.contains("o.ron:3:"), "{e}");
        assert!(
            e.contains("hilbert") && e.contains("as_listed") && e.contains("spatial"),
            "{e}"
        );
    }

    #[test]
    fn spatial_order_renumbers_the_same_grains_and_keeps_the_bodies_last() {
        let listed = spawned("as_listed");
        let spatial = spawned("spatial");
        assert_eq!(listed.len(), 201);
        // the same grains, renumbered
        let key = |p: &(u32, Vector, f64)| (p.1.x.to_bits(), p.1.y.to_bits(), p.2.to_bits());
        let mut a: Vec<_> = listed.iter().map(key).collect();
        let mut b: Vec<_> = spatial.iter().map(key).collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b);
        assert_ne!(listed, spatial);
        // the body keeps the id after the grains
        assert_eq!(spatial[200].1, Vector::new(25.0, 20.0));
        assert_eq!(listed[200], spatial[200]);
        // as listed (row by row), a disc and the one above it are a row, 40 ids, apart; in
        // strips 4 × 0.6 m = 2.4 m wide (about two columns, ten discs), at most two strips
        assert_eq!(farthest_neighbours(&listed), 41);
        let far = farthest_neighbours(&spatial);
        assert!(far <= 20, "{far}");
    }
}
