//! Non-smooth contact dynamics (NSCD) of rigid discs: Moreau–Jean θ time stepping with a
//! non-linear Gauss–Seidel (NLGS) solve of the contact impulses, as LMGC90 (Jean 1999; Moreau
//! 1988; docs/VALIDATION.md §3.6).
//!
//! Per step (h = time step, θ ∈ [½, 1]):
//! 1. `IntegrateFirstHalf`: driven bodies and walls take their drive's velocity and move to
//!    the end of the step;
//! 2. `NeighbourSearch`: the Verlet list of candidate pairs (shared with the explicit solver);
//! 3. `ContactForces` ([`step::nscd_step`]): free velocity v_free = v + h M⁻¹ F_ext;
//!    detection at q_m = q + (1 − θ) h v (gap, frame, Delassus block, the law's local
//!    problem); NLGS ([`nlgs::solve`]) warm-started from the last step's impulses;
//!    v⁺ = v_free + M⁻¹ Σ H r, q⁺ = q + h((1 − θ) v + θ v⁺); the mean contact forces r/h
//!    go where the explicit solver puts its forces, so reactions, recordings and pictures
//!    read the same arrays;
//! 4. `ExternalForces`: reactions on bodies and walls; `EndOfStep`, `Record` as the explicit
//!    solver, plus `/nscd` (sweeps, norms, convergence) every step.
//!
//! Energy: the kinetic energy change of a step is exactly the work of the external forces
//! over the free flight, F·(v + v_free)h/2, plus the work of the impulses, Σ r·(U_free + U⁺)/2;
//! the impulse work at the relative velocity is booked as dissipation (normal part: impacts
//! and cohesion, `damping`; tangential part: `friction`), that at a driven body's velocity as
//! external work. The budget therefore balances to round-off, and a NaN or an escape stops
//! the run as in the explicit solver.

pub mod anderson;
pub mod contact;
pub mod dump;
mod groups;
pub mod nlgs;
mod step;

pub use dump::NscdDump;
pub use nlgs::{Acceleration, ContactOrder, ConvergenceNorm, NlgsReport, NlgsSettings};
pub use step::{
    advance_prescribed, nscd_reactions, nscd_step, record_nscd, NscdStats, NscdWorkspace,
};

use bevy_ecs::prelude::*;
use tribodem_contact_laws::ImpulseLaw;
use tribodem_core::StepSystems;

/// Settings of the NSCD solver.
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct NscdConfig {
    /// θ of the Moreau–Jean scheme (½ … 1; LMGC90's examples use ½).
    pub theta: f64,
    /// NLGS settings.
    pub nlgs: NlgsSettings,
    /// Pairs whose gap at q_m is at most this (m) enter the contact problem (LMGC90's alert
    /// distance), in addition to each law's attraction distance.
    pub alert_distance: f64,
    /// Seed of the random contact order.
    pub seed: u64,
}

/// Which pair law of the scenario applies to a pair of particles (by group relation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GroupRelation {
    /// Any two particles of the materials.
    #[default]
    Any,
    /// Two particles of the same group (e.g. the same column).
    Same,
    /// Two particles of different groups.
    Different,
}

/// The impulse laws of the material pairs: M×M tables of indices into `laws` for pairs of
/// the same group and of different groups (`u16::MAX`: no law).
#[derive(Resource, Clone, Debug, Default)]
pub struct NscdLawTable {
    /// Number of materials M.
    pub count: usize,
    /// The laws.
    pub laws: Vec<ImpulseLaw>,
    /// Law of each material pair for two particles of the same group.
    pub same_group: Vec<u16>,
    /// Law of each material pair for particles of different groups (and walls).
    pub different_groups: Vec<u16>,
}

impl NscdLawTable {
    /// An empty table for `count` materials.
    pub fn new(count: usize) -> Self {
        Self {
            count,
            laws: Vec::new(),
            same_group: vec![u16::MAX; count * count],
            different_groups: vec![u16::MAX; count * count],
        }
    }

    /// Set the law of (a, b) for the given relation (both orders).
    pub fn set(&mut self, a: u16, b: u16, relation: GroupRelation, law: ImpulseLaw) {
        let k = self.laws.len() as u16;
        self.laws.push(law);
        let n = self.count;
        for (x, y) in [(a, b), (b, a)] {
            let i = x as usize * n + y as usize;
            if relation != GroupRelation::Different {
                self.same_group[i] = k;
            }
            if relation != GroupRelation::Same {
                self.different_groups[i] = k;
            }
        }
    }

    /// The law between materials a and b for particles in the same group or not.
    #[inline]
    pub fn law(&self, a: u16, b: u16, same_group: bool) -> Option<&ImpulseLaw> {
        let i = a as usize * self.count + b as usize;
        let k = if same_group {
            self.same_group[i]
        } else {
            self.different_groups[i]
        };
        self.laws.get(k as usize)
    }

    /// Largest attraction distance of any law (m).
    pub fn max_range(&self) -> f64 {
        self.laws.iter().map(|l| l.range()).fold(0.0, f64::max)
    }
}

/// Add the NSCD solver's systems to a step schedule (in place of the explicit solver's).
pub fn add_nscd_solver(schedule: &mut Schedule) {
    use crate::shared;
    schedule.add_systems(
        (shared::apply_stage_changes, shared::sync_into_store)
            .chain()
            .in_set(StepSystems::StageChanges),
    );
    schedule.add_systems(
        (
            advance_prescribed,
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
    schedule.add_systems(shared::clear_forces.in_set(StepSystems::ClearForces));
    schedule.add_systems(nscd_step.in_set(StepSystems::ContactForces));
    schedule.add_systems(nscd_reactions.in_set(StepSystems::ExternalForces));
    schedule.add_systems(shared::write_back_components.in_set(StepSystems::IntegrateSecondHalf));
    schedule.add_systems(
        (shared::advance_clock, shared::check_health)
            .chain()
            .in_set(StepSystems::EndOfStep),
    );
    schedule.add_systems(
        // each step's NSCD norms are written before its scalars (the recordings' byte order)
        (record_nscd, shared::record_step)
            .chain()
            .in_set(StepSystems::Record),
    );
}
