//! `tribodem parametric`: one bead-on-coating scenario run for several values of one pair
//! law parameter, the force–displacement curves on one plot (the MoS2 study's Fig. 10), a
//! table of the maximum and adhesive forces, and JSON with every curve.

use anyhow::{bail, Context, Result};
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;
use tribodem_scenarios::{BuildOptions, PairGroups, Scenario};
use tribodem_solvers::measure::indentation::{IndentationProbe, IndentationSummary};

/// Arguments of `tribodem parametric`.
#[derive(Args, Debug)]
pub struct ParametricArgs {
    /// A scenario with an `indentation` measurement.
    pub scenario: String,
    /// The material pair of the law to vary, e.g. `mos2,mos2`.
    #[arg(long, value_delimiter = ',', required = true)]
    pub pair: Vec<String>,
    /// Which of the pair's laws: `any`, `same_group` or `different_groups`.
    #[arg(long, default_value = "any")]
    pub between: String,
    /// The law parameter, e.g. `static_friction` or `cohesion`.
    #[arg(long)]
    pub parameter: String,
    /// Its values (SI units), comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    pub values: Vec<f64>,
    /// Run only these stages (by name, comma-separated), e.g. `settle,approach-indent,retract`.
    #[arg(long, value_delimiter = ',')]
    pub stages: Vec<String>,
    /// Write the force–displacement plot (PNG) here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the table and the curves as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// One run of the study.
#[derive(Serialize, Debug, Clone)]
pub struct ParametricRun {
    /// The parameter's value.
    pub value: f64,
    /// The probe's summary.
    #[serde(flatten)]
    pub summary: IndentationSummary,
    /// (displacement (m), force (N)) per step.
    pub curve: Vec<(f64, f64)>,
    /// Why the run stopped early, if it did.
    pub diagnosis: Option<String>,
}

/// The scenario with the parameter set and only the chosen stages.
fn variant(base: &Scenario, args: &ParametricArgs, value: f64) -> Result<Scenario> {
    let mut s = base.clone();
    let between = PairGroups::parse(&args.between).map_err(|e| anyhow::anyhow!("--between {e}"))?;
    s.set_law_parameter(
        (&args.pair[0], &args.pair[1]),
        between,
        &args.parameter,
        value,
    )
    .map_err(anyhow::Error::msg)?;
    if !args.stages.is_empty() {
        for name in &args.stages {
            if !s.stages.iter().any(|st| &st.name == name) {
                let known: Vec<&str> = s.stages.iter().map(|st| st.name.as_str()).collect();
                bail!("--stages: no stage `{name}`; stages: {}", known.join(", "));
            }
        }
        s.stages.retain(|st| args.stages.contains(&st.name));
    }
    Ok(s)
}

fn run_one(s: &Scenario, source: &str, value: f64) -> Result<ParametricRun> {
    let mut experiment = tribodem_scenarios::build(
        s,
        BuildOptions {
            file: source.to_owned(),
            threads: 1,
            ..Default::default()
        },
    )?;
    let steps = experiment.info.total_steps;
    let sim = &mut experiment.simulation;
    let outcome = sim.run(steps, |_| {});
    let Some(probe) = sim.world.get_resource::<IndentationProbe>() else {
        bail!("the scenario has no `indentation` measurement");
    };
    Ok(ParametricRun {
        value,
        summary: probe.summary.clone(),
        curve: probe.curve.clone(),
        diagnosis: match outcome {
            tribodem_core::RunOutcome::Halted { diagnosis, .. } => Some(diagnosis),
            _ => None,
        },
    })
}

pub fn parametric(args: ParametricArgs) -> Result<ExitCode> {
    if args.pair.len() != 2 {
        bail!("--pair takes two material names, e.g. `--pair mos2,mos2`");
    }
    let (text, source) = crate::run::load_scenario(Some(&args.scenario))?;
    let base = tribodem_scenarios::parse(&text, &source)?;
    let variants: Vec<Scenario> = args
        .values
        .iter()
        .map(|&v| variant(&base, &args, v))
        .collect::<Result<_>>()?;
    eprintln!(
        "{}: {} runs of {} = {:?} for ({}, {}) {}, in parallel",
        base.name,
        variants.len(),
        args.parameter,
        args.values,
        args.pair[0],
        args.pair[1],
        args.between
    );
    let runs: Vec<ParametricRun> = variants
        .par_iter()
        .zip(&args.values)
        .map(|(s, &v)| run_one(s, &source, v))
        .collect::<Result<_>>()?;
    crate::outln!(
        "{:>14} {:>14} {:>16} {:>12}",
        args.parameter,
        "max force (N)",
        "adhesive (N)",
        "transferred"
    );
    for r in &runs {
        crate::outln!(
            "{:>14.4e} {:>14.4e} {:>16.4e} {:>12}{}",
            r.value,
            r.summary.max_force,
            r.summary.adhesive_force,
            r.summary.transferred_particles,
            r.diagnosis
                .as_deref()
                .map(|d| format!("  stopped: {d}"))
                .unwrap_or_default()
        );
    }
    if let Some(path) = &args.plot {
        write_plot(path, &args, &runs)?;
        eprintln!("plot: {}", path.display());
    }
    if let Some(path) = &args.json {
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&runs)?)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn write_plot(path: &PathBuf, args: &ParametricArgs, runs: &[ParametricRun]) -> Result<()> {
    let points: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|r| r.curve.iter().map(|&(d, f)| (d * 1e9, f * 1e9)).collect())
        .collect();
    let names: Vec<String> = runs
        .iter()
        .map(|r| format!("{} = {:.3e}", args.parameter, r.value))
        .collect();
    let series: Vec<tribodem_io::svg::Series> = names
        .iter()
        .zip(&points)
        .map(|(name, p)| tribodem_io::svg::Series { name, points: p })
        .collect();
    let title = format!(
        "force-displacement vs {} of ({}, {}) {}",
        args.parameter, args.pair[0], args.pair[1], args.between
    );
    let pixmap = tribodem_render::plot::line_plot_png(
        &title,
        "displacement d (nm)",
        "force F (nN)",
        &series,
    )
    .context("cannot draw the plot")?;
    pixmap
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}
