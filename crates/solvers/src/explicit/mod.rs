//! The explicit (soft-contact) solver: velocity Verlet over the step timeline.
//!
//! Per step (h = time step):
//! 1. `IntegrateFirstHalf`: v ← v + F/m·h/2, x ← x + v·h (free particles), testing in the
//!    same pass whether a particle moved more than skin/2 since the list's build; kinematic
//!    bodies and walls move with their drive's velocity;
//! 2. `NeighbourSearch`: gather the solver arrays, rebuild the Verlet list when a particle
//!    moved more than skin/2 (history carried over);
//! 3. `ContactForces`: per candidate pair, geometry + law (fused: one pass over memory),
//!    computed in parallel by owner, then gathered per particle in a fixed order;
//!    `Bonds`: parallel and contact bonds add their forces and break (events recorded);
//! 4. `ExternalForces`: reactions on bodies and walls (servo input);
//! 5. `IntegrateSecondHalf`: F ← F_contact + m g + F_applied − local/viscous damping,
//!    v ← v + F/m·h/2;
//! 6. `EndOfStep`, `Record`: clock, energy budget, health checks, recording.

mod bonds;
mod contacts;
mod drives;
mod integrate;
mod record;
mod step_end;

pub use contacts::rebuild_wall_candidates;
pub use drives::{drive_velocity, StageChange, StagePlan};
pub use integrate::{outside_domain, StepFlags};
pub use record::{particle_frame, record_initial_state, RunPlan};

use bevy_ecs::prelude::*;
use tribodem_core::StepSystems;

/// Below this many particles the passes over the particle components run on one thread:
/// bevy's task pool wakes up at a cost that a few thousand particles do not repay (a 1,022-disc
/// settling run was 20 % slower on two threads than on one).
pub(crate) const SERIAL_BELOW: usize = 8192;

/// Below this many particles (or bonds, or wall candidates) a per-step loop of the solver runs
/// on one thread: waking a second one costs more than it saves (the 1,022-disc, 2,864-bond
/// reduced wear case was 10 % slower on two threads than on one), while from a few thousand
/// on it pays (5,000 settling discs: 15.7 M particle-steps/s on two threads, 11.8 M on one).
const PARALLEL_FROM: usize = 4096;

/// Whether a per-step loop over `count` elements runs on more than one thread (see
/// [`PARALLEL_FROM`]). The hot loops (the half-kicks and the contact kernel) share their work
/// items out with [`tribodem_geometry::parallel::run_items`], where no helper thread waits
/// inside a loop; the others are rayon iterators, with [`min_split`].
pub(crate) fn parallel(count: usize) -> bool {
    count >= PARALLEL_FROM
}

/// The `with_min_len` of a parallel loop over `count` elements: no split below
/// [`PARALLEL_FROM`]. The work items stay the same, so the results do not change.
///
/// The loops also set `with_max_len(1)`, so that rayon splits them down to single work items:
/// otherwise the thread that starts a loop keeps its last quarter of the items as one job,
/// which the other thread cannot take a piece of when it runs out (on two threads, 20,000
/// settling discs, the second thread was idle in 44 % of its samples over the first 8,000
/// steps; with single items, 24 %).
pub(crate) fn min_split(count: usize) -> usize {
    if count < PARALLEL_FROM {
        usize::MAX
    } else {
        1
    }
}

/// The systems other solvers share with the explicit one: stage changes, drives, the
/// neighbour list, the write-back to components, the clock, health checks and recording.
pub mod systems {
    pub use super::contacts::{
        clear_forces, gather_walls, incoming_contact_force, update_neighbours,
    };
    pub use super::drives::apply_stage_changes;
    pub use super::integrate::{
        move_kinematic_bodies, move_walls, sync_into_store, write_back_components,
    };
    pub use super::record::record_step;
    pub use super::step_end::{advance_clock, check_health};
}

/// Add the explicit solver's systems to a step schedule.
pub fn add_explicit_solver(schedule: &mut Schedule) {
    schedule.add_systems(
        (drives::apply_stage_changes, integrate::sync_into_store)
            .chain()
            .in_set(StepSystems::StageChanges),
    );
    schedule.add_systems(
        (
            integrate::integrate_first_half,
            integrate::move_kinematic_bodies,
            integrate::move_walls,
        )
            .chain()
            .in_set(StepSystems::IntegrateFirstHalf),
    );
    schedule.add_systems(
        (contacts::gather_walls, contacts::update_neighbours)
            .chain()
            .in_set(StepSystems::NeighbourSearch),
    );
    // the first half-kick zeroes the force accumulators (no `clear_forces` pass)
    schedule.add_systems(contacts::particle_contact_forces.in_set(StepSystems::ContactForces));
    schedule.add_systems(bonds::bond_forces.in_set(StepSystems::Bonds));
    schedule.add_systems(contacts::measure_reactions.in_set(StepSystems::ExternalForces));
    schedule.add_systems(
        (
            integrate::integrate_second_half,
            integrate::write_back_components,
        )
            .chain()
            .in_set(StepSystems::IntegrateSecondHalf),
    );
    schedule.add_systems(
        (step_end::advance_clock, step_end::check_health)
            .chain()
            .in_set(StepSystems::EndOfStep),
    );
    schedule.add_systems(record::record_step.in_set(StepSystems::Record));
}
