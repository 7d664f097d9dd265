//! The simulation runner: a world, its step schedule and a thread pool.

use crate::health::Halt;
use crate::recorder::Recorder;
use crate::resources::{ComponentSync, SimulationClock};
use bevy_ecs::prelude::*;

/// A world and the schedule that advances it by one step.
pub struct Simulation {
    /// The ECS world: particles, walls, bodies, bonds and the resources.
    pub world: World,
    /// One step of the experiment.
    pub schedule: Schedule,
    /// The thread pool every parallel loop runs in (its size never changes the results).
    pub pool: std::sync::Arc<rayon::ThreadPool>,
    /// Total steps of the experiment (sum of its stages).
    pub total_steps: u64,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunOutcome {
    /// All steps done.
    Completed {
        /// Steps run.
        steps: u64,
    },
    /// Stopped by a health check or a recording error.
    Halted {
        /// Step of the last good state.
        last_good_step: u64,
        /// What went wrong.
        diagnosis: String,
    },
}

impl Simulation {
    /// A simulation over `world` with `schedule`, using `threads` threads (0 = all cores).
    pub fn new(
        world: World,
        schedule: Schedule,
        threads: usize,
        total_steps: u64,
    ) -> Result<Self, String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| format!("cannot start {threads} threads: {e}"))?;
        // bevy's `par_iter_mut` runs on its own compute pool (one per process): size it alike.
        let n = pool.current_num_threads();
        bevy_tasks::ComputeTaskPool::get_or_init(|| {
            bevy_tasks::TaskPoolBuilder::new().num_threads(n).build()
        });
        Ok(Self {
            world,
            schedule,
            pool: std::sync::Arc::new(pool),
            total_steps,
        })
    }

    /// Advance one step. The particle components are in step with the solver afterwards, and
    /// edits made to them before the call are taken in.
    pub fn step(&mut self) {
        self.mirror_this_step(true);
        self.run_schedule();
    }

    /// Whether the step about to run mirrors the solver's arrays into the particle
    /// components (see [`ComponentSync`]); without that resource every step does.
    fn mirror_this_step(&mut self, mirror: bool) {
        let systems = self.schedule.systems_len();
        if let Some(mut sync) = self.world.get_resource_mut::<ComponentSync>() {
            sync.this_step = mirror || systems > sync.builtin_systems;
        }
    }

    fn run_schedule(&mut self) {
        let Self {
            world,
            schedule,
            pool,
            ..
        } = self;
        pool.install(|| schedule.run(world));
    }

    /// The clock.
    pub fn clock(&self) -> SimulationClock {
        self.world
            .get_resource::<SimulationClock>()
            .copied()
            .unwrap_or_default()
    }

    /// Run `steps` steps (or until a halt), calling `progress` after each step.
    ///
    /// Under [`ComponentSync`] the particle components are mirrored on the first and last
    /// step of the run (and where a frame is recorded), not in between: nothing outside the
    /// schedule can look at them meanwhile, and the built-in systems read the solver's
    /// arrays. A schedule with systems added after it was built mirrors every step.
    ///
    /// The whole run executes inside the thread pool, so the calling thread is one of its
    /// workers: a parallel loop hands no work to another thread unless there is another
    /// thread to share it with (handing every step to a worker cost 6 % of the run of a
    /// 1,000-disc coating).
    pub fn run(
        &mut self,
        steps: u64,
        mut progress: impl FnMut(&SimulationClock) + Send,
    ) -> RunOutcome {
        let pool = std::sync::Arc::clone(&self.pool);
        pool.install(|| self.run_in_pool(steps, &mut progress))
    }

    fn run_in_pool(
        &mut self,
        steps: u64,
        progress: &mut impl FnMut(&SimulationClock),
    ) -> RunOutcome {
        for k in 0..steps {
            self.mirror_this_step(k == 0 || k + 1 == steps);
            self.run_schedule();
            let clock = self.clock();
            progress(&clock);
            if let Some(diagnosis) = self.halt_reason() {
                let last_good_step = self
                    .world
                    .get_resource::<Halt>()
                    .map(|h| h.last_good_step)
                    .unwrap_or(clock.step);
                return RunOutcome::Halted {
                    last_good_step,
                    diagnosis,
                };
            }
        }
        RunOutcome::Completed { steps }
    }

    fn halt_reason(&self) -> Option<String> {
        if let Some(d) = self
            .world
            .get_resource::<Halt>()
            .and_then(|h| h.diagnosis.clone())
        {
            return Some(d);
        }
        self.world
            .get_resource::<Recorder>()
            .and_then(|r| r.error.clone())
            .map(|e| format!("recording failed: {e}"))
    }

    /// Close the recording (summary and footer).
    pub fn finish_recording(&mut self) -> Result<(), String> {
        match self.world.get_resource_mut::<Recorder>() {
            Some(mut r) => r.finish(),
            None => Ok(()),
        }
    }
}
