//! The systems both solvers run (the explicit one and NSCD): stage changes and drives, the
//! solver arrays gathered from and written back to the components, the kinematic motion of
//! driven bodies and walls, the neighbour list, the clock, the health checks and the
//! recording. Each solver adds its own integration and contact systems around them.

mod drives;
mod kinematics;
mod neighbours;
mod record;
mod step_end;
mod store;

pub use drives::{apply_stage_changes, drive_velocity, StageChange, StagePlan};
pub use kinematics::{move_kinematic_bodies, move_walls};
pub(crate) use neighbours::sum_reactions;
pub use neighbours::{
    clear_forces, gather_walls, incoming_contact_force, rebuild_wall_candidates, update_neighbours,
};
pub use record::{particle_frame, record_initial_state, record_step, RunPlan};
pub use step_end::{advance_clock, check_health, outside_domain, StepFlags};
pub use store::{sync_into_store, write_back_components};

/// Below this many particles the passes over the particle components run on one thread:
/// bevy's task pool wakes up at a cost that a few thousand particles do not repay
/// (BENCHMARKS.md, "Thresholds").
pub(crate) const SERIAL_BELOW: usize = 8192;

/// Below this many particles (or bonds, or wall candidates) a per-step loop of the solver runs
/// on one thread: waking a second one costs more than it saves, while from a few thousand on
/// it pays (BENCHMARKS.md, "Thresholds").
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
/// which the other thread cannot take a piece of when it runs out.
pub(crate) fn min_split(count: usize) -> usize {
    if count < PARALLEL_FROM {
        usize::MAX
    } else {
        1
    }
}
