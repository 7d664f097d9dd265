//! `tribodem inspect` and `tribodem replay`.

use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tribodem_io::{ParticleFrame, ReadStatus, Recording};

/// Arguments of `tribodem replay`.
#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// The recording (.mcap).
    pub file: PathBuf,
    /// Export every JSON channel as CSV into this directory.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Re-run the embedded scenario and check every particle frame bit for bit.
    #[arg(long)]
    pub verify: bool,
    /// Threads for --verify and --from (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Restart the run from the last full-state frame at or before this step and run it to
    /// the recording's last step (a restart file is just a recording).
    #[arg(long)]
    pub from: Option<u64>,
    /// Where --from records the continued run (default: FILE without extension, plus
    /// `-from-STEP.mcap`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// A path next to `file`: its name without the extension, plus `suffix`.
pub fn beside(file: &Path, suffix: &str) -> PathBuf {
    let stem = file
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("recording");
    file.with_file_name(format!("{stem}{suffix}"))
}

/// Read a recording, warning when it is incomplete.
pub fn open(file: &Path) -> Result<Recording> {
    let rec = tribodem_io::read(file)?;
    if let Some(ReadStatus::Truncated { chunks, reason, .. }) = &rec.status {
        eprintln!(
            "warning: {} is incomplete ({reason}); read {} messages from {chunks} complete chunk(s)",
            file.display(),
            rec.messages.len()
        );
        for s in rec.skipped() {
            eprintln!(
                "warning: skipped {} damaged byte(s) at offset {}: {}",
                s.length, s.offset, s.reason
            );
        }
    }
    Ok(rec)
}

fn print_summary(file: &Path, rec: &Recording) {
    crate::outln!("recording: {}", file.display());
    match &rec.status {
        Some(ReadStatus::Complete) => crate::outln!("status: complete"),
        Some(ReadStatus::Truncated {
            chunks,
            reason,
            skipped,
            ..
        }) if !skipped.is_empty() => {
            crate::outln!("status: damaged: {chunks} complete chunk(s) read; {reason}");
            for s in skipped {
                crate::outln!(
                    "  skipped {} byte(s) at offset {}: {}",
                    s.length,
                    s.offset,
                    s.reason
                );
            }
        }
        Some(ReadStatus::Truncated { chunks, reason, .. }) => {
            crate::outln!("status: truncated after {chunks} complete chunk(s): {reason}")
        }
        None => {}
    }
    for key in ["scenario_source", "tool_version", "seed", "steps"] {
        if let Some(v) = rec.metadata.get(key) {
            crate::outln!("{key}: {v}");
        }
    }
    let counts = rec.counts();
    crate::outln!("channels:");
    for (topic, schema) in &rec.channels {
        crate::outln!(
            "  {topic:<28} {schema:<22} {:>8} messages",
            counts.get(topic).copied().unwrap_or(0)
        );
    }
    let frames: Vec<&tribodem_io::RecordedMessage> = rec.topic("/particles").collect();
    let undecodable = frames
        .iter()
        .filter(|m| ParticleFrame::from_json(&m.data).is_err())
        .count();
    if undecodable > 0 {
        crate::outln!(
            "warning: {undecodable} of {} particle frames do not decode (render and replay leave them out)",
            frames.len()
        );
    }
    if let (Some(first), Some(last)) = (frames.first(), frames.last()) {
        if let (Ok(a), Ok(b)) = (
            ParticleFrame::from_json(&first.data),
            ParticleFrame::from_json(&last.data),
        ) {
            crate::outln!(
                "particle frames: {} from step {} (t = {:.6e} s) to step {} (t = {:.6e} s), {} particles",
                frames.len(),
                a.step,
                a.time,
                b.step,
                b.time,
                b.rows.len()
            );
        }
    }
}

pub fn inspect(file: &Path) -> Result<ExitCode> {
    let rec = open(file)?;
    print_summary(file, &rec);
    Ok(ExitCode::SUCCESS)
}

pub fn replay(args: ReplayArgs) -> Result<ExitCode> {
    let rec = open(&args.file)?;
    print_summary(&args.file, &rec);
    if let Some(dir) = &args.csv {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        for topic in rec.channels.keys().filter(|t| *t != "/particles") {
            let name = topic.trim_start_matches('/').replace('/', "_");
            let path = dir.join(format!("{name}.csv"));
            tribodem_io::write_atomic(&path, tribodem_io::csv::channel_to_csv(rec.topic(topic)))?;
            crate::outln!("wrote {}", path.display());
        }
    }
    if args.verify {
        return verify(&rec, args.threads);
    }
    if let Some(step) = args.from {
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| beside(&args.file, &format!("-from-{step}.mcap")));
        crate::run::check_outputs(
            &[("--out", Some(&out))],
            &[("the recording", Some(&args.file))],
        )?;
        return crate::restart::restart(&rec, step, &out, args.threads);
    }
    Ok(ExitCode::SUCCESS)
}

/// The first difference between two frames: (particle, field).
pub fn first_difference(a: &ParticleFrame, b: &ParticleFrame) -> Option<(usize, &'static str)> {
    if a.rows.len() != b.rows.len() {
        return Some((a.rows.len().min(b.rows.len()), "particle count"));
    }
    for (p, (ra, rb)) in a.rows.iter().zip(&b.rows).enumerate() {
        for (k, (x, y)) in ra.iter().zip(rb).enumerate() {
            if x.to_bits() != y.to_bits() {
                return Some((p, tribodem_io::PARTICLE_FIELDS[k]));
            }
        }
    }
    None
}

/// The first difference between the messages of every channel of `recorded` and of
/// `rerun` up to log time `until` (ns), in each channel's order: a channel missing from the
/// re-run, a different count, or different bytes.
pub fn first_channel_difference(
    recorded: &Recording,
    rerun: &Recording,
    until: u64,
) -> Option<String> {
    for topic in recorded.channels.keys() {
        let a: Vec<_> = recorded
            .topic(topic)
            .filter(|m| m.log_time <= until)
            .collect();
        let b: Vec<_> = rerun.topic(topic).filter(|m| m.log_time <= until).collect();
        if let Some(k) = a
            .iter()
            .zip(&b)
            .position(|(x, y)| x.log_time != y.log_time || x.data != y.data)
        {
            return Some(format!(
                "channel {topic}: message {k} (t = {:.6e} s) differs from the re-run",
                a[k].log_time as f64 * 1e-9
            ));
        }
        if a.len() != b.len() {
            return Some(format!(
                "channel {topic}: {} messages recorded, {} in the re-run, up to the last frame",
                a.len(),
                b.len()
            ));
        }
    }
    None
}

fn verify(rec: &Recording, threads: usize) -> Result<ExitCode> {
    let (text, source, steps) = tribodem_scenarios::restart::embedded_scenario(rec)?;
    let recorded: Vec<ParticleFrame> = rec
        .topic("/particles")
        .map(|m| ParticleFrame::from_json(&m.data))
        .collect::<Result<_, _>>()?;
    let Some(last_step) = recorded.last().map(|f| f.step) else {
        bail!("the recording has no particle frame to verify");
    };
    let tmp = std::env::temp_dir().join(format!("tribodem-verify-{}.mcap", std::process::id()));
    let (_, mut experiment) = crate::run::prepare(text, &source, threads, steps, Some(&tmp))?;
    let sim = &mut experiment.simulation;
    tribodem_solvers::shared::record_initial_state(&mut sim.world);
    let _ = sim.run(last_step, |_| {});
    sim.finish_recording().map_err(anyhow::Error::msg)?;
    let rerun = tribodem_io::read(&tmp)?;
    let _ = std::fs::remove_file(&tmp);
    let fresh: Vec<ParticleFrame> = rerun
        .topic("/particles")
        .map(|m| ParticleFrame::from_json(&m.data))
        .collect::<Result<_, _>>()?;
    for (a, b) in recorded.iter().zip(&fresh) {
        if a.step != b.step {
            crate::outln!(
                "verify: FAILED: frame steps differ ({} recorded, {} re-run)",
                a.step,
                b.step
            );
            return Ok(ExitCode::from(1));
        }
        if let Some((particle, field)) = first_difference(a, b) {
            crate::outln!("verify: FAILED: first difference at step {} (t = {:.6e} s), particle {particle}, field `{field}`", a.step, a.time);
            return Ok(ExitCode::from(1));
        }
    }
    if fresh.len() < recorded.len() {
        crate::outln!(
            "verify: FAILED: the re-run produced {} frames, the recording {}",
            fresh.len(),
            recorded.len()
        );
        return Ok(ExitCode::from(1));
    }
    let last_time = recorded
        .last()
        .map_or(0, |f| tribodem_io::frame::log_time_ns(f.time));
    if let Some(difference) = first_channel_difference(rec, &rerun, last_time) {
        crate::outln!("verify: FAILED: {difference}");
        return Ok(ExitCode::from(1));
    }
    crate::outln!(
        "verify: OK: all {} particle frames (steps 0..={last_step}) and every other channel's {} messages up to that step are bit-identical",
        recorded.len(),
        rec.messages
            .iter()
            .filter(|m| m.topic != "/particles" && m.log_time <= last_time)
            .count()
    );
    Ok(ExitCode::SUCCESS)
}
