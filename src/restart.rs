//! `tribodem replay FILE --from STEP`: restart a run from a recorded full-state frame (the
//! rebuild and restore are `tribodem_scenarios::restart`); the run, its progress and exit
//! status.

use anyhow::Result;
use std::path::Path;
use std::process::ExitCode;
use tribodem_core::RunOutcome;
use tribodem_io::Recording;

/// Restart the run of `rec` from its last full-state frame at or before `step`, recording
/// to `out`; the run goes to the recording's last step.
pub fn restart(rec: &Recording, step: u64, out: &Path, threads: usize) -> Result<ExitCode> {
    let restarted =
        tribodem_scenarios::restart::restart(rec, step, out, threads, env!("CARGO_PKG_VERSION"))?;
    let (from, time) = (restarted.from, restarted.time);
    let mut experiment = restarted.experiment;
    // the run goes on to its end, also past the last frame of a truncated recording
    let last = experiment.info.total_steps;
    let sim = &mut experiment.simulation;
    sim.interrupt = crate::interrupt::flag();
    let outcome = sim.run(last - from, |_| {});
    sim.finish_recording().map_err(anyhow::Error::msg)?;
    crate::outln!(
        "restarted at step {from} (t = {time:.6e} s), ran to step {}: {}",
        sim.clock().step,
        out.display()
    );
    Ok(match outcome {
        RunOutcome::Completed { .. } => ExitCode::SUCCESS,
        RunOutcome::Interrupted { steps } => {
            eprintln!(
                "interrupted by {} after {steps} step(s); the recording {} is complete to there",
                crate::interrupt::received().unwrap_or("a signal"),
                out.display()
            );
            crate::interrupt::exit_code()
        }
        RunOutcome::Halted { diagnosis, .. } => {
            eprintln!("error: the run stopped: {diagnosis}");
            ExitCode::from(3)
        }
    })
}
