//! The ECS core of tribodem: components (particles, walls, bonds are entities), resources,
//! the step timeline as ordered system sets, the recorder, and the simulation runner.
//!
//! Solvers plug their systems into the sets of [`StepSystems`]; a scenario assembles the
//! world and the schedule. Nothing here computes a force: kernels live in
//! `tribodem-contact-laws` and `tribodem-geometry`, systems in `tribodem-solvers`.

pub mod components;
pub mod health;
pub mod placement;
pub mod recorder;
pub mod resources;
pub mod schedule;
pub mod simulation;

pub use components::*;
pub use health::{Halt, HealthConfig};
pub use recorder::Recorder;
pub use resources::*;
pub use schedule::{new_step_schedule, StepSystems};
pub use simulation::{check_threads, RunOutcome, Simulation};
