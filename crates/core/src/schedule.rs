//! The step timeline: one schedule per step, its sets in run order.

use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{LogLevel, ScheduleBuildSettings, ScheduleLabel};

/// The system sets of one step, in run order (`configure_sets` chains them).
///
/// | set | what runs | LAMMPS / LMGC90 counterpart |
/// |---|---|---|
/// | `StageChanges` | drive changes at stage boundaries | `run` blocks of an input script |
/// | `IntegrateFirstHalf` | v += F/m·h/2, x += v·h; walls and driven bodies move | `fix nve/sphere` `initial_integrate` |
/// | `NeighbourSearch` | gather the solver arrays; rebuild the Verlet list when the skin is used up | `neighbor` / `Neighbor::decide`, `build` |
/// | `ContactDetection` | contact geometry (the explicit solver fuses it into its force kernel; NSCD detects here) | LMGC90 `SelectProxTactors` |
/// | `ClearForces` | zero force accumulators | `Verlet::force_clear` |
/// | `ContactForces` | particle–particle and particle–wall contact forces | `pair_style gran/*`, `fix wall/gran` |
/// | `Bonds` | bond forces and breakage | `bond_style`, PFC `linearpbond` |
/// | `ExternalForces` | gravity, applied forces, servo control | `fix gravity`, `fix addforce` |
/// | `IntegrateSecondHalf` | v += F/m·h/2, local damping | `fix nve/sphere` `final_integrate` |
/// | `EndOfStep` | clock, energy budget, blow-up checks | `thermo`, `fix halt` |
/// | `Measure` | user measurements (their own channels) | `compute`, `fix ave/time` |
/// | `Record` | write the step to the MCAP recording | `dump` |
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepSystems {
    /// Drive changes at stage boundaries.
    StageChanges,
    /// First half of velocity Verlet.
    IntegrateFirstHalf,
    /// Verlet-list maintenance.
    NeighbourSearch,
    /// Contact detection.
    ContactDetection,
    /// Zero the accumulators.
    ClearForces,
    /// Contact forces.
    ContactForces,
    /// Bond forces.
    Bonds,
    /// Gravity, applied forces, walls and servos.
    ExternalForces,
    /// Second half of velocity Verlet.
    IntegrateSecondHalf,
    /// Clock, energy budget, health checks.
    EndOfStep,
    /// User measurements.
    Measure,
    /// Recording.
    Record,
}

/// Label of the step schedule.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct Step;

/// An empty step schedule with the sets chained in run order, single-threaded executor
/// (parallelism lives inside the systems, with rayon), ambiguities reported at `level`.
pub fn new_step_schedule(level: LogLevel) -> Schedule {
    let mut schedule = Schedule::new(Step);
    schedule.set_executor(bevy_ecs::schedule::SingleThreadedExecutor::new());
    schedule.set_build_settings(ScheduleBuildSettings {
        ambiguity_detection: level,
        ..Default::default()
    });
    schedule.configure_sets(
        (
            StepSystems::StageChanges,
            StepSystems::IntegrateFirstHalf,
            StepSystems::NeighbourSearch,
            StepSystems::ContactDetection,
            StepSystems::ClearForces,
            StepSystems::ContactForces,
            StepSystems::Bonds,
            StepSystems::ExternalForces,
            StepSystems::IntegrateSecondHalf,
            StepSystems::EndOfStep,
            StepSystems::Measure,
            StepSystems::Record,
        )
            .chain(),
    );
    schedule
}
