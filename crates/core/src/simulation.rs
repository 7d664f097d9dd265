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
    /// When set (by a signal handler, say), [`Simulation::run`] stops after the step in
    /// progress and returns [`RunOutcome::Interrupted`].
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// Most worker threads a simulation starts per core of the machine: past the core count a
/// thread only waits its turn, and thousands of them exhaust the process's resources.
pub const MAX_THREADS_PER_CORE: usize = 4;

/// Refuse a thread count far above the machine's cores (0 means all cores).
pub fn check_threads(threads: usize) -> Result<(), String> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let limit = MAX_THREADS_PER_CORE * cores;
    if threads > limit {
        return Err(format!(
            "--threads {threads}: this machine has {cores} core(s); at most {limit} threads ({MAX_THREADS_PER_CORE} per core) are started (results are the same for any count)"
        ));
    }
    Ok(())
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunOutcome {
    /// All steps done.
    Completed {
        /// Steps run.
        steps: u64,
    },
    /// Stopped on request ([`Simulation::interrupt`]) after a whole step.
    Interrupted {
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
        check_threads(threads)?;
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
            interrupt: None,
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
        let awake = KeepAwake::new(&self.pool);
        let outcome = self.steps_in_pool(steps, progress, &awake);
        awake.stop();
        outcome
    }

    fn steps_in_pool(
        &mut self,
        steps: u64,
        progress: &mut impl FnMut(&SimulationClock),
        awake: &KeepAwake,
    ) -> RunOutcome {
        for k in 0..steps {
            awake.arm(&self.pool);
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
            let stop = self.interrupt.as_ref();
            if stop.is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed)) {
                return RunOutcome::Interrupted { steps: k + 1 };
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

/// Keeps the pool's other workers looking for work through a run, so that each parallel loop
/// of a step finds them awake. A step runs several short parallel loops with serial work in
/// between; left alone, rayon puts an idle worker to sleep within microseconds, and waking it
/// for the next loop took about a quarter of a 20,000-disc step on two threads (BENCHMARKS.md,
/// "Where the second thread's time goes"). Only the timing changes: the work items, and so
/// the results, stay the same.
///
/// Each other worker runs a spinner that executes whatever parallel work appears
/// (`rayon::yield_now`). A spinner gives up after [`KeepAwake::IDLE`] without work (a long
/// serial stretch, such as writing a recording chunk, or a spinner that a busy worker picked
/// up while it waited inside a loop: there it would hold up that loop), and the next step
/// starts new ones.
struct KeepAwake {
    state: std::sync::Arc<AwakeState>,
    others: usize,
}

#[derive(Default)]
struct AwakeState {
    stop: std::sync::atomic::AtomicBool,
    /// Spinners started (or about to start) and not yet finished.
    live: std::sync::atomic::AtomicUsize,
}

impl KeepAwake {
    /// How long a spinner waits for work before it lets its worker sleep.
    const IDLE: std::time::Duration = std::time::Duration::from_micros(500);

    fn new(pool: &rayon::ThreadPool) -> Self {
        Self {
            state: Default::default(),
            others: pool.current_num_threads().saturating_sub(1),
        }
    }

    /// Start a spinner on every other worker, unless they still have theirs. New ones start
    /// only once every earlier one has ended, so a worker never runs one inside another
    /// (its spinner could otherwise pick up the next broadcast while it looks for work).
    fn arm(&self, pool: &rayon::ThreadPool) {
        use std::sync::atomic::Ordering::SeqCst;
        // only from inside the pool: the caller's worker must be the one without a spinner
        let Some(caller) = rayon::current_thread_index() else {
            return;
        };
        if self.others == 0 || self.state.live.load(SeqCst) != 0 {
            return;
        }
        self.state.live.store(self.others, SeqCst);
        let state = std::sync::Arc::clone(&self.state);
        pool.spawn_broadcast(move |ctx| {
            if ctx.index() != caller {
                spin(&state);
                state.live.fetch_sub(1, SeqCst);
            }
        });
    }

    /// End the spinners and wait until they have.
    fn stop(&self) {
        use std::sync::atomic::Ordering::SeqCst;
        self.state.stop.store(true, SeqCst);
        while self.state.live.load(SeqCst) != 0 {
            std::thread::yield_now();
        }
    }
}

/// Execute the pool's work as it appears, until told to stop or idle for [`KeepAwake::IDLE`].
fn spin(state: &AwakeState) {
    use std::sync::atomic::Ordering::Relaxed;
    let mut idle_since = std::time::Instant::now();
    while !state.stop.load(Relaxed) {
        match rayon::yield_now() {
            Some(rayon::Yield::Executed) => idle_since = std::time::Instant::now(),
            _ if idle_since.elapsed() > KeepAwake::IDLE => break,
            _ => std::hint::spin_loop(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    /// Run `f` inside a pool of `threads` with its `KeepAwake`, stop the spinners, and
    /// return how many are still live (0 expected).
    fn in_pool(threads: usize, f: impl Fn(&rayon::ThreadPool, &KeepAwake) + Send + Sync) -> usize {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let awake = KeepAwake::new(&pool);
            f(&pool, &awake);
            awake.stop();
            awake.state.live.load(std::sync::atomic::Ordering::SeqCst)
        })
    }

    #[test]
    fn spinners_do_the_pools_work_and_end_when_stopped() {
        let live = in_pool(2, |pool, awake| {
            for _ in 0..200 {
                awake.arm(pool);
                let sum: usize = (0..10_000usize).into_par_iter().with_min_len(100).sum();
                assert_eq!(sum, 10_000 * 9_999 / 2);
            }
        });
        assert_eq!(live, 0);
    }

    #[test]
    fn a_one_thread_pool_starts_no_spinner() {
        in_pool(1, |pool, awake| {
            awake.arm(pool);
            assert_eq!(
                awake.state.live.load(std::sync::atomic::Ordering::SeqCst),
                0
            );
        });
    }
}
