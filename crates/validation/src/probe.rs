//! Running a bundled scenario with modifications and watching it step by step.

use tribodem_core::*;
use tribodem_geometry::Vector;
use tribodem_scenarios::{BuildOptions, Scenario};

/// A bundled scenario, parsed.
pub fn bundled(name: &str) -> Scenario {
    let text = tribodem_scenarios::bundled(name).expect("bundled scenario");
    tribodem_scenarios::parse(text, name).expect("bundled scenarios parse")
}

/// Build without recording, on one thread.
pub fn build(s: &Scenario) -> Simulation {
    tribodem_scenarios::build(
        s,
        BuildOptions {
            file: s.name.clone(),
            threads: 1,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", s.name))
    .simulation
}

/// State of one particle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ParticleState {
    /// Position (m).
    pub position: Vector,
    /// Velocity (m/s).
    pub velocity: Vector,
    /// Angular velocity (rad/s).
    pub angular_velocity: f64,
    /// Total force (N).
    pub force: Vector,
}

/// State of particle `id`.
pub fn particle(sim: &mut Simulation, id: u32) -> ParticleState {
    let mut q = sim
        .world
        .query::<(&ParticleId, &Position, &Velocity, &AngularVelocity)>();
    let force = sim
        .world
        .resource::<ParticleStore>()
        .force
        .get(id as usize)
        .copied()
        .unwrap_or_default();
    q.iter(&sim.world)
        .find(|(p, ..)| p.0 == id)
        .map(|(_, x, v, w)| ParticleState {
            position: x.0,
            velocity: v.0,
            angular_velocity: w.0,
            force,
        })
        .unwrap_or_default()
}

/// Force the particles exert on wall `index` (N).
pub fn wall_reaction(sim: &Simulation, index: usize) -> Vector {
    sim.world
        .resource::<WallStore>()
        .reaction
        .get(index)
        .copied()
        .unwrap_or(Vector::ZERO)
}

/// Whether the run halted.
pub fn halted(sim: &Simulation) -> Option<String> {
    sim.world.resource::<Halt>().diagnosis.clone()
}

/// The energy ledger.
pub fn ledger(sim: &Simulation) -> EnergyLedger {
    *sim.world.resource::<EnergyLedger>()
}

/// Linear interpolation of the time at which `a → b` crosses zero between t0 and t0 + dt.
pub fn crossing(t0: f64, dt: f64, a: f64, b: f64) -> f64 {
    if a == b {
        t0
    } else {
        t0 + dt * a / (a - b)
    }
}
