//! `tribodem sweep`: a wear scenario over loads × sliding speeds, in parallel, with the mean
//! friction coefficient per run as a table, JSON and an SVG plot beside the TBC study's trend.

use anyhow::{bail, Context, Result};
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;
use tribodem_core::Drive;
use tribodem_solvers::measure::wear::{CycleRecord, WearProbe};

/// Arguments of `tribodem sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// A scenario with a `wear` measurement and a ball on a `reciprocating` drive.
    pub scenario: String,
    /// Normal loads (N), comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "5,10,15,20,25")]
    pub loads: Vec<f64>,
    /// Sliding speeds (m/s), comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.10,0.13,0.16")]
    pub speeds: Vec<f64>,
    /// Cycles per run (the stage is lengthened or shortened to fit them).
    #[arg(long, default_value_t = 2)]
    pub cycles: u32,
    /// Write the table as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write the COF-vs-load plot (SVG) here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// One run of the sweep.
#[derive(Serialize, Debug, Clone)]
pub struct SweepRun {
    /// Normal load (N).
    pub load: f64,
    /// Sliding speed (m/s).
    pub speed: f64,
    /// Mean normal force the ball held over the cycles (N): below `load` where the coating
    /// gives way under the sliding ball faster than the servo follows.
    pub normal_force: f64,
    /// Mean over the cycles of the force-ratio COF.
    pub cof_force_ratio: f64,
    /// Mean over the cycles of the energy COF.
    pub cof_energy: f64,
    /// Cracks at the end.
    pub cracks: u64,
    /// Wear depth at the end (m).
    pub wear_depth_max: f64,
    /// Largest inertial number of the ball.
    pub inertial_number_max: f64,
    /// The cycles.
    pub cycles: Vec<CycleRecord>,
    /// Why the run stopped early, if it did.
    pub diagnosis: Option<String>,
}

/// The TBC study's Fig. 11 trend at 0.10 m/s: (load N, COF), as its text gives it.
pub const PAPER_TREND: [(f64, f64); 2] = [(5.0, 0.58), (25.0, 0.51)];

fn run_one(text: &str, source: &str, load: f64, speed: f64, cycles: u32) -> Result<SweepRun> {
    let mut s = tribodem_scenarios::parse(text, source).map_err(|e| anyhow::anyhow!("{e}"))?;
    let steps = set_cycles(&mut s, source, Some(load), Some(speed), cycles)?;
    let (probe, diagnosis) = run_wear(&s, source, steps)?;
    let c = &probe.cycles;
    let mean = |f: fn(&CycleRecord) -> f64| {
        if c.is_empty() {
            f64::NAN
        } else {
            c.iter().map(f).sum::<f64>() / c.len() as f64
        }
    };
    Ok(SweepRun {
        load,
        speed,
        normal_force: mean(|r| r.normal_force),
        cof_force_ratio: mean(|r| r.cof_force_ratio),
        cof_energy: mean(|r| r.cof_energy),
        cracks: c.last().map_or(0, |r| r.cracks),
        wear_depth_max: c.last().map_or(f64::NAN, |r| r.wear_depth_max),
        inertial_number_max: c.iter().map(|r| r.inertial_number).fold(0.0, f64::max),
        cycles: probe.cycles,
        diagnosis,
    })
}

/// Set the ball's load and speed (where given) and make the first stage exactly long enough
/// for the dwell and `cycles` cycles; the later stages are dropped. Returns the steps.
pub(crate) fn set_cycles(
    s: &mut tribodem_scenarios::Scenario,
    source: &str,
    load: Option<f64>,
    speed: Option<f64>,
    cycles: u32,
) -> Result<u64> {
    let mut duration = None;
    for b in &mut s.bodies {
        if let Drive::Reciprocating {
            target_force,
            sliding_speed,
            stroke,
            dwell,
            ..
        } = &mut b.drive
        {
            if let Some(p) = load {
                *target_force = p;
            }
            if let Some(v) = speed {
                *sliding_speed = v;
            }
            duration = Some(*dwell + cycles as f64 * 2.0 * *stroke / *sliding_speed);
        }
    }
    let Some(duration) = duration else {
        bail!("{source}: no rigid body with a `reciprocating` drive");
    };
    let steps = (duration / s.time_step).ceil() as u64 + 10;
    s.stages.truncate(1);
    s.stages[0].steps = steps;
    Ok(steps)
}

/// Build and run a wear scenario on one thread without recording; its wear probe and why
/// it stopped early, if it did.
pub(crate) fn run_wear(
    s: &tribodem_scenarios::Scenario,
    source: &str,
    steps: u64,
) -> Result<(WearProbe, Option<String>)> {
    let mut e = tribodem_scenarios::build(
        s,
        tribodem_scenarios::BuildOptions {
            file: source.into(),
            threads: 1,
            ..Default::default()
        },
    )
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    let outcome = e.simulation.run(steps, |_| {});
    let diagnosis = match outcome {
        tribodem_core::RunOutcome::Halted { diagnosis, .. } => Some(diagnosis),
        _ => None,
    };
    let probe = e
        .simulation
        .world
        .get_resource::<WearProbe>()
        .cloned()
        .with_context(|| format!("{source}: the scenario has no `wear` measurement"))?;
    Ok((probe, diagnosis))
}

pub fn sweep(args: SweepArgs) -> Result<ExitCode> {
    if args.cycles == 0 {
        anyhow::bail!("--cycles 0: a sweep needs at least one cycle per run");
    }
    if let Some(bad) = args.loads.iter().find(|p| !(p.is_finite() && **p > 0.0)) {
        anyhow::bail!("--loads: {bad} N is not a load; give finite loads > 0");
    }
    if let Some(bad) = args.speeds.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        anyhow::bail!("--speeds: {bad} m/s is not a sliding speed; give finite speeds > 0");
    }
    let (text, source) = crate::run::load_scenario(Some(&args.scenario))?;
    let combos: Vec<(f64, f64)> = args
        .speeds
        .iter()
        .flat_map(|&v| args.loads.iter().map(move |&p| (p, v)))
        .collect();
    eprintln!(
        "sweep: {} runs ({} loads × {} speeds), {} cycles each, in parallel",
        combos.len(),
        args.loads.len(),
        args.speeds.len(),
        args.cycles
    );
    let start = std::time::Instant::now();
    let runs: Vec<SweepRun> = combos
        .par_iter()
        .map(|&(p, v)| {
            let r = run_one(&text, &source, p, v, args.cycles);
            eprintln!(
                "  [{:6.1} s] P = {p} N, V = {v} m/s done",
                start.elapsed().as_secs_f64()
            );
            r
        })
        .collect::<Result<_>>()?;
    crate::outln!(
        "{:>8} {:>8} {:>8} {:>10} {:>10} {:>8} {:>12} {:>10}",
        "load_N",
        "held_N",
        "speed",
        "cof_force",
        "cof_energy",
        "cracks",
        "wear_depth_m",
        "I_max"
    );
    for r in &runs {
        crate::outln!(
            "{:>8.2} {:>8.2} {:>8.3} {:>10.3} {:>10.3} {:>8} {:>12.3e} {:>10.2e}{}",
            r.load,
            r.normal_force,
            r.speed,
            r.cof_force_ratio,
            r.cof_energy,
            r.cracks,
            r.wear_depth_max,
            r.inertial_number_max,
            r.diagnosis
                .as_ref()
                .map_or(String::new(), |d| format!("  stopped: {d}"))
        );
    }
    crate::outln!(
        "the TBC study (Fig. 11, 0.10 m/s): COF ≈ {} at {} N falling to {} at {} N",
        PAPER_TREND[0].1,
        PAPER_TREND[0].0,
        PAPER_TREND[1].1,
        PAPER_TREND[1].0
    );
    crate::outln!("sweep time {:.1} s", start.elapsed().as_secs_f64());
    if let Some(path) = &args.json {
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&runs)?)?;
    }
    if let Some(path) = &args.plot {
        let mut series: Vec<(String, Vec<(f64, f64)>)> = args
            .speeds
            .iter()
            .map(|&v| {
                let pts = runs
                    .iter()
                    .filter(|r| r.speed == v)
                    .map(|r| (r.normal_force, r.cof_force_ratio))
                    .collect();
                (format!("tribodem, V = {v} m/s (force ratio)"), pts)
            })
            .collect();
        series.push((
            "TBC study, V = 0.10 m/s (Fig. 11 as stated)".into(),
            PAPER_TREND.to_vec(),
        ));
        let list: Vec<tribodem_io::svg::Series> = series
            .iter()
            .map(|(n, p)| tribodem_io::svg::Series { name: n, points: p })
            .collect();
        let svg = tribodem_io::svg::line_plot(
            "mean coefficient of friction vs normal load",
            "mean normal force held (N)",
            "COF",
            &list,
        );
        tribodem_io::write_atomic(path, svg)?;
        crate::outln!("plot: {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
