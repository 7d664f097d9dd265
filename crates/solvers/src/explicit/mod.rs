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
mod integrate;

pub(crate) use crate::shared::{min_split, parallel};

use crate::shared;
use bevy_ecs::prelude::*;
use tribodem_core::StepSystems;

/// Add the explicit solver's systems to a step schedule.
pub fn add_explicit_solver(schedule: &mut Schedule) {
    schedule.add_systems(
        (shared::apply_stage_changes, shared::sync_into_store)
            .chain()
            .in_set(StepSystems::StageChanges),
    );
    schedule.add_systems(
        (
            integrate::integrate_first_half,
            shared::move_kinematic_bodies,
            shared::move_walls,
        )
            .chain()
            .in_set(StepSystems::IntegrateFirstHalf),
    );
    schedule.add_systems(
        (shared::gather_walls, shared::update_neighbours)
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
            shared::write_back_components,
        )
            .chain()
            .in_set(StepSystems::IntegrateSecondHalf),
    );
    schedule.add_systems(
        (shared::advance_clock, shared::check_health)
            .chain()
            .in_set(StepSystems::EndOfStep),
    );
    schedule.add_systems(shared::record_step.in_set(StepSystems::Record));
}
