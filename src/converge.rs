//! `tribodem converge`: the numerical error of a wear scenario's results. The scenario is
//! run once per value of one numerical parameter (mass scaling, time step, 2D thickness,
//! packing seed), the runs in parallel, and every per-cycle summary quantity is reported per
//! value with its change against the reference run (the last value: list coarse to fine);
//! over seeds, as mean ± standard deviation.

use crate::sweep::{run_wear, set_cycles};
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;
use tribodem_contact_laws::{LawSpec, NormalSpec, TangentialSpec};
use tribodem_core::Drive;
use tribodem_scenarios::{Scenario, ShapeSpec};
use tribodem_solvers::measure::wear::CycleRecord;

/// The numerical parameter a study varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum Parameter {
    /// Mass scaling factor; the time step follows as √(factor) so that it stays the same
    /// fraction of the critical one.
    MassScaling,
    /// Time step (s).
    TimeStep,
    /// The 2D model's thickness (m): explicit contact stiffnesses (`hooke`,
    /// `linear_history`) scale with it and the servo gain (m/s per N) inversely, as k = E t
    /// makes them; the load stays, so the line load changes.
    Thickness,
    /// The scenario seed (packings, weak bonds): statistics, not convergence.
    Seed,
}

/// Arguments of `tribodem converge`.
#[derive(Args, Debug)]
pub struct ConvergeArgs {
    /// A scenario with a `wear` measurement and a ball on a `reciprocating` drive.
    pub scenario: String,
    /// The parameter to vary.
    #[arg(long, value_enum)]
    pub parameter: Parameter,
    /// Its values, comma-separated, coarse to fine: the last is the reference.
    #[arg(long, value_delimiter = ',', required = true)]
    pub values: Vec<f64>,
    /// Cycles per run.
    #[arg(long, default_value_t = 1)]
    pub cycles: u32,
    /// The ball's target load (N); the scenario's when absent.
    #[arg(long)]
    pub load: Option<f64>,
    /// Write the study as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// A per-cycle quantity: its name and how to read it from a cycle.
type Quantity = (&'static str, fn(&CycleRecord) -> f64);

/// The quantities compared.
const QUANTITIES: [Quantity; 9] = [
    ("cof_force_ratio", |c| c.cof_force_ratio),
    ("cof_energy", |c| c.cof_energy),
    ("numerical_share", |c| c.numerical_share),
    ("new_cracks_tensile", |c| c.new_cracks_tensile as f64),
    ("new_cracks_shear", |c| c.new_cracks_shear as f64),
    ("bond_failure_energy", |c| c.bond_failure_energy),
    ("wear_depth_max", |c| c.wear_depth_max),
    ("debris_particles", |c| c.debris_particles as f64),
    ("normal_force", |c| c.normal_force),
];

/// One run of the study.
#[derive(Serialize, Debug, Clone)]
pub struct ConvergeRun {
    /// The parameter's value.
    pub value: f64,
    /// The cycles.
    pub cycles: Vec<CycleRecord>,
    /// Why the run stopped early, if it did.
    pub diagnosis: Option<String>,
}

/// One quantity of one cycle over the runs.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct QuantityStudy {
    /// Cycle, from 1.
    pub cycle: u64,
    /// The quantity.
    pub quantity: &'static str,
    /// Its value per run, in the order of `--values`.
    pub values: Vec<f64>,
    /// (value − reference) / |reference| per run, the reference being the last run (NaN
    /// where the reference is 0).
    pub relative_change: Vec<f64>,
    /// Mean and sample standard deviation over the runs.
    pub mean: f64,
    /// Sample standard deviation (n − 1).
    pub standard_deviation: f64,
}

/// The whole study.
#[derive(Serialize, Debug, Clone)]
pub struct ConvergeReport {
    /// The scenario.
    pub scenario: String,
    /// The parameter varied.
    pub parameter: Parameter,
    /// The runs.
    pub runs: Vec<ConvergeRun>,
    /// Each quantity of each cycle that every run reached.
    pub quantities: Vec<QuantityStudy>,
}

/// Apply one value of the parameter to a scenario.
pub fn apply(s: &mut Scenario, parameter: Parameter, value: f64) -> Result<()> {
    if !(value.is_finite() && value > 0.0) && parameter != Parameter::Seed {
        bail!("--values: {value} is not a positive finite {parameter:?}");
    }
    match parameter {
        Parameter::MassScaling => {
            s.time_step *= (value / s.mass_scaling).sqrt();
            s.mass_scaling = value;
        }
        Parameter::TimeStep => s.time_step = value,
        Parameter::Seed => {
            if !(value >= 0.0 && value.fract() == 0.0 && value < 2f64.powi(53)) {
                bail!("--values: {value} is not a seed (a whole number ≥ 0)");
            }
            s.seed = value as u64;
        }
        Parameter::Thickness => {
            let ShapeSpec::Disc { thickness } = &mut s.shape else {
                bail!("--parameter thickness needs discs (`shape: disc(thickness: …)`)");
            };
            let factor = value / *thickness;
            *thickness = value;
            for law in &mut s.laws {
                scale_stiffness(&mut law.law, factor);
            }
            for b in &mut s.bodies {
                if let Drive::Reciprocating { gain, .. } = &mut b.drive {
                    *gain /= factor;
                }
            }
        }
    }
    Ok(())
}

/// Scale a law's explicit stiffnesses (N/m) by `factor`.
fn scale_stiffness(law: &mut LawSpec, factor: f64) {
    if let LawSpec::Composed {
        normal, tangential, ..
    } = law
    {
        if let NormalSpec::Hooke { stiffness } = normal {
            *stiffness *= factor;
        }
        if let TangentialSpec::LinearHistory { stiffness, .. } = tangential {
            *stiffness *= factor;
        }
    }
}

/// Mean and sample standard deviation.
fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let sd = if x.len() > 1 {
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (mean, sd)
}

/// The per-cycle comparison of the runs.
pub fn compare(runs: &[ConvergeRun]) -> Vec<QuantityStudy> {
    let cycles = runs.iter().map(|r| r.cycles.len()).min().unwrap_or(0);
    let mut out = Vec::new();
    for k in 0..cycles {
        for (name, get) in QUANTITIES {
            let values: Vec<f64> = runs.iter().map(|r| get(&r.cycles[k])).collect();
            let reference = *values.last().unwrap_or(&f64::NAN);
            let relative_change = values
                .iter()
                .map(|v| {
                    if reference != 0.0 {
                        (v - reference) / reference.abs()
                    } else if *v == 0.0 {
                        0.0
                    } else {
                        f64::NAN
                    }
                })
                .collect();
            let (mean, standard_deviation) = mean_sd(&values);
            out.push(QuantityStudy {
                cycle: k as u64 + 1,
                quantity: name,
                values,
                relative_change,
                mean,
                standard_deviation,
            });
        }
    }
    out
}

pub fn converge(args: ConvergeArgs) -> Result<ExitCode> {
    if args.cycles == 0 {
        bail!("--cycles 0: a study needs at least one cycle per run");
    }
    if let Some(p) = args.load {
        if !(p.is_finite() && p > 0.0) {
            bail!("--load: {p} N is not a load; give a finite load > 0");
        }
    }
    let (text, source) = crate::run::load_scenario(Some(&args.scenario))?;
    let base = tribodem_scenarios::parse(&text, &source).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut scenarios = Vec::new();
    for &v in &args.values {
        let mut s = base.clone();
        apply(&mut s, args.parameter, v)?;
        let steps = set_cycles(&mut s, &source, args.load, None, args.cycles)?;
        scenarios.push((v, s, steps));
    }
    eprintln!(
        "converge: {} runs over {:?}, {} cycle(s) each, in parallel",
        scenarios.len(),
        args.parameter,
        args.cycles
    );
    let start = std::time::Instant::now();
    let runs: Vec<ConvergeRun> = scenarios
        .par_iter()
        .map(|(v, s, steps)| -> Result<ConvergeRun> {
            let (probe, diagnosis) = run_wear(s, &source, *steps)?;
            eprintln!(
                "  [{:6.1} s] {v} done ({steps} steps)",
                start.elapsed().as_secs_f64()
            );
            Ok(ConvergeRun {
                value: *v,
                cycles: probe.cycles,
                diagnosis,
            })
        })
        .collect::<Result<_>>()?;
    let quantities = compare(&runs);
    print_table(&args, &runs, &quantities);
    crate::outln!("study time {:.1} s", start.elapsed().as_secs_f64());
    if let Some(path) = &args.json {
        let report = ConvergeReport {
            scenario: source.clone(),
            parameter: args.parameter,
            runs,
            quantities,
        };
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&report)?)?;
        crate::outln!("report: {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn print_table(args: &ConvergeArgs, runs: &[ConvergeRun], quantities: &[QuantityStudy]) {
    for r in runs.iter().filter(|r| r.diagnosis.is_some()) {
        crate::outln!(
            "run {} stopped early: {}",
            r.value,
            r.diagnosis.as_deref().unwrap_or_default()
        );
    }
    let heads: Vec<String> = args
        .values
        .iter()
        .map(|v| {
            if args.parameter == Parameter::Seed {
                format!("seed {v}")
            } else {
                format!("{v:e}")
            }
        })
        .collect();
    crate::out!("{:>5} {:<20}", "cycle", "quantity");
    for h in &heads {
        crate::out!(" {h:>12}");
    }
    if args.parameter == Parameter::Seed {
        crate::outln!(" {:>24}", "mean ± sd");
    } else {
        crate::outln!(" {:>16}", "largest change");
    }
    for q in quantities {
        crate::out!("{:>5} {:<20}", q.cycle, q.quantity);
        for v in &q.values {
            crate::out!(" {v:>12.4e}");
        }
        if args.parameter == Parameter::Seed {
            crate::outln!(" {:>11.4e} ± {:<10.3e}", q.mean, q.standard_deviation);
        } else {
            let worst = q
                .relative_change
                .iter()
                .take(q.relative_change.len().saturating_sub(1))
                .fold(
                    0.0f64,
                    |m, c| if c.is_nan() { f64::NAN } else { m.max(c.abs()) },
                );
            crate::outln!(" {:>15.1} %", 100.0 * worst);
        }
    }
    if args.parameter != Parameter::Seed {
        crate::outln!(
            "(largest change: of any run against the last, {:e}; NaN where the last is 0)",
            args.values.last().copied().unwrap_or(f64::NAN)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle(cof: f64, cracks: u64) -> CycleRecord {
        CycleRecord {
            cycle: 1,
            cof_force_ratio: cof,
            new_cracks_tensile: cracks,
            ..Default::default()
        }
    }

    #[test]
    fn changes_are_against_the_last_run_and_statistics_over_all() {
        let runs: Vec<ConvergeRun> = [(1e3, 0.55, 4), (1e2, 0.5, 5)]
            .iter()
            .map(|&(v, cof, n)| ConvergeRun {
                value: v,
                cycles: vec![cycle(cof, n)],
                diagnosis: None,
            })
            .collect();
        let q = compare(&runs);
        let cof = q.iter().find(|q| q.quantity == "cof_force_ratio").unwrap();
        assert!((cof.relative_change[0] - 0.1).abs() < 1e-12);
        assert_eq!(cof.relative_change[1], 0.0);
        assert!((cof.mean - 0.525).abs() < 1e-12);
        assert!((cof.standard_deviation - 0.05 / 2f64.sqrt()).abs() < 1e-12);
        let cracks = q
            .iter()
            .find(|q| q.quantity == "new_cracks_tensile")
            .unwrap();
        assert!((cracks.relative_change[0] + 0.2).abs() < 1e-12);
        // 0 against 0 is no change; anything against 0 has no relative change
        let shear = q.iter().find(|q| q.quantity == "new_cracks_shear").unwrap();
        assert_eq!(shear.relative_change, vec![0.0, 0.0]);
    }

    #[test]
    fn a_value_is_applied_as_its_parameter_asks() {
        let text = tribodem_scenarios::bundled("tbc-wear-reduced").unwrap();
        let base = tribodem_scenarios::parse(text, "wear").unwrap();
        let mut s = base.clone();
        apply(&mut s, Parameter::MassScaling, 1e1).unwrap();
        assert_eq!(s.mass_scaling, 1e1);
        assert!((s.time_step / base.time_step - 0.1).abs() < 1e-12);
        let mut s = base.clone();
        apply(&mut s, Parameter::Thickness, 0.0025).unwrap();
        let stiffness = |s: &Scenario| match &s.laws[0].law {
            LawSpec::Composed {
                normal: NormalSpec::Hooke { stiffness },
                ..
            } => *stiffness,
            _ => f64::NAN,
        };
        assert!((stiffness(&s) / stiffness(&base) - 0.5).abs() < 1e-12);
        let mut s = base.clone();
        apply(&mut s, Parameter::Seed, 18.0).unwrap();
        assert_eq!(s.seed, 18);
        assert!(apply(&mut s.clone(), Parameter::Seed, 1.5).is_err());
        assert!(apply(&mut s, Parameter::TimeStep, -1.0).is_err());
    }
}
