//! A tribodem simulation as the diagnosis's baseline, and as its lab recording:
//! `tribodem make-case RUN.mcap` turns a simulated bead's force–displacement into a lab case
//! (noise, drift, offset), and `tribodem diagnose CASE --simulation RUN.mcap` compares a
//! recording with a simulation of the test, then runs that simulation's scenario again with
//! the mechanism it found added as the bead–coating contact law.

use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tribodem_contact_laws::{LawSpec, NormalSpec};
use tribodem_diagnose::simulated::{LabArtefacts, LabSetup, SimulatedIndentation, SimulationInfo};
use tribodem_diagnose::{Case, Diagnosis};
use tribodem_scenarios::{MeasurementSpec, PairGroups, Scenario};

/// Arguments of `tribodem make-case`.
#[derive(Args, Debug)]
pub struct MakeCaseArgs {
    /// A tribodem recording with an `indentation` measurement.
    pub recording: PathBuf,
    /// Write `case.ron`, `recording.csv` and `truth.json` into this folder.
    #[arg(long)]
    pub out: PathBuf,
    /// The probed body, when the run has several.
    #[arg(long)]
    pub body: Option<String>,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Force noise, standard deviation (N).
    #[arg(long, default_value_t = 1.0e-6)]
    pub force_noise: f64,
    /// Lag-1 correlation of the force noise (AR(1)).
    #[arg(long, default_value_t = 0.6)]
    pub correlation: f64,
    /// Depth sensor noise, standard deviation (m).
    #[arg(long, default_value_t = 5.0e-11)]
    pub depth_noise: f64,
    /// Load-cell offset (N).
    #[arg(long, default_value_t = 2.0e-5, allow_hyphen_values = true)]
    pub offset: f64,
    /// Load-cell drift (N/s).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    pub drift: f64,
    /// One lab sample every this many simulated steps.
    #[arg(long, default_value_t = 5)]
    pub every: usize,
}

/// The body's and the coating's materials, from the scenario the recording embeds.
struct ProbeSetup {
    scenario: Scenario,
    body_material: String,
    coating: String,
    radius: f64,
}

fn probe_setup(info: &SimulationInfo) -> Result<ProbeSetup> {
    let scenario = tribodem_scenarios::parse(&info.scenario, &info.scenario_source)
        .context("the scenario embedded in the simulation recording")?;
    let Some(body) = scenario.bodies.iter().find(|b| b.name == info.body) else {
        bail!("the embedded scenario has no body `{}`", info.body);
    };
    let coating = scenario
        .measurements
        .iter()
        .find_map(|m| match m {
            MeasurementSpec::Indentation { body, coating } if *body == info.body => {
                Some(coating.clone())
            }
            _ => None,
        })
        .with_context(|| format!("no `indentation` measurement of `{}`", info.body))?;
    Ok(ProbeSetup {
        body_material: body.material.clone(),
        radius: body.radius,
        coating,
        scenario,
    })
}

fn material(s: &Scenario, name: &str) -> Result<(String, f64, f64)> {
    let m = s
        .materials
        .iter()
        .find(|m| m.name == name)
        .with_context(|| format!("no material `{name}` in the embedded scenario"))?;
    Ok((m.name.clone(), m.youngs_modulus, m.poisson_ratio))
}

/// The work of adhesion of the body–coating law (J/m²; 0 for Hertz), when it is `dmt`.
fn pair_work_of_adhesion(p: &ProbeSetup) -> Option<f64> {
    let k = p
        .scenario
        .law_index((&p.body_material, &p.coating), PairGroups::Any)?;
    match &p.scenario.laws[k].law {
        LawSpec::Composed {
            normal: NormalSpec::Dmt { work_of_adhesion },
            ..
        } => Some(*work_of_adhesion),
        LawSpec::Composed {
            normal: NormalSpec::Hertz,
            ..
        } => Some(0.0),
        _ => None,
    }
}

/// Run `tribodem make-case`.
pub fn make_case(args: MakeCaseArgs) -> Result<ExitCode> {
    // checked before the recording is read; a NaN is refused too
    let non_negative = |x: f64| x.is_finite() && x >= 0.0;
    if !(0.0..1.0).contains(&args.correlation)
        || !non_negative(args.force_noise)
        || !non_negative(args.depth_noise)
    {
        bail!("--correlation must be in [0, 1) and the noise levels finite and >= 0");
    }
    let (sim, info) = SimulatedIndentation::read(&args.recording, args.body.as_deref())
        .map_err(anyhow::Error::msg)?;
    if let Some(w) = &info.warning {
        eprintln!("warning: {w}");
    }
    let setup = probe_setup(&info)?;
    let mut truth = tribodem_diagnose::synth::Truth::default();
    if let Some(w) = pair_work_of_adhesion(&setup).filter(|w| *w > 0.0) {
        truth.mechanisms.push("adhesion".into());
        truth.parameters.insert("work_of_adhesion".into(), w);
    }
    let name: String = args
        .out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "simulated-case".into())
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || "-_.".contains(*c))
        .collect();
    let lab = LabSetup {
        name,
        indenter_radius: setup.radius,
        probe: material(&setup.scenario, &setup.body_material)?,
        sample: material(&setup.scenario, &setup.coating)?,
    };
    let artefacts = LabArtefacts {
        seed: args.seed,
        force_noise: args.force_noise,
        correlation: args.correlation,
        depth_noise: args.depth_noise,
        force_offset: args.offset,
        force_drift: args.drift,
        every: args.every,
    };
    let case = tribodem_diagnose::simulated::lab_case(&sim, &lab, &artefacts, truth)
        .map_err(anyhow::Error::msg)?;
    tribodem_diagnose::synth::write(&case, &args.out)
        .with_context(|| args.out.display().to_string())?;
    crate::outln!(
        "wrote {} ({} samples; truth: {:?} {:?})",
        args.out.join("case.ron").display(),
        case.samples.len(),
        case.truth.mechanisms,
        case.truth.parameters
    );
    Ok(ExitCode::SUCCESS)
}

/// Diagnose `case` against the simulation `recording`, then run its scenario again with the
/// fitted work of adhesion on the bead–coating pair when `adhesion` was found.
pub fn diagnose_against(
    case_path: &Path,
    recording: &Path,
    body: Option<&str>,
) -> Result<Diagnosis> {
    let (case, samples) =
        tribodem_diagnose::diagnosis::load(case_path).map_err(anyhow::Error::msg)?;
    let (sim, info) = SimulatedIndentation::read(recording, body).map_err(anyhow::Error::msg)?;
    if let Some(w) = &info.warning {
        eprintln!("warning: {w}");
    }
    let mut d = tribodem_diagnose::diagnose_against_simulation(&case, &samples, &sim)
        .map_err(anyhow::Error::msg)?;
    if let Some(w) = d.parameters.get("work_of_adhesion").copied() {
        match resimulate(&case, &samples, &info, w) {
            Ok(r) => d.resimulation = Some(r),
            Err(e) => eprintln!("note: the scenario was not run again with W = {w:.4}: {e:#}"),
        }
    }
    Ok(d)
}

fn resimulate(
    case: &Case,
    samples: &tribodem_diagnose::samples::Samples,
    info: &SimulationInfo,
    work_of_adhesion: f64,
) -> Result<tribodem_diagnose::diagnosis::Resimulation> {
    let setup = probe_setup(info)?;
    if pair_work_of_adhesion(&setup).is_none() {
        bail!(
            "the ({}, {}) law is not `hertz` or `dmt`",
            setup.body_material,
            setup.coating
        );
    }
    let change = format!(
        "{},{},work_of_adhesion={work_of_adhesion}",
        setup.body_material, setup.coating
    );
    let curve = run_with_work_of_adhesion(info, &setup, work_of_adhesion)?;
    let (rms, prediction) =
        tribodem_diagnose::diagnosis::calibrated_against_simulation(case, samples, &curve)
            .map_err(anyhow::Error::msg)?;
    Ok(tribodem_diagnose::diagnosis::Resimulation {
        law: change,
        rms,
        prediction,
    })
}

/// The recording's scenario with the bead–coating pair's work of adhesion set to `w`
/// (J/m²), edited and run in memory (no recording), and the bead's indentation curve.
fn run_with_work_of_adhesion(
    info: &SimulationInfo,
    setup: &ProbeSetup,
    w: f64,
) -> Result<SimulatedIndentation> {
    let source = &info.scenario_source;
    let mut scenario = tribodem_scenarios::parse(&info.scenario, source)?;
    let pair = (setup.body_material.as_str(), setup.coating.as_str());
    scenario
        .set_law_parameter(pair, PairGroups::Any, "work_of_adhesion", w)
        .map_err(anyhow::Error::msg)?;
    let options = tribodem_scenarios::BuildOptions {
        file: source.clone(),
        ..Default::default()
    };
    let mut experiment = tribodem_scenarios::build(&scenario, options)?;
    let steps = experiment.info.total_steps;
    let sim = &mut experiment.simulation;
    if let tribodem_core::RunOutcome::Halted { diagnosis, .. } = sim.run(steps, |_| {}) {
        bail!("the run stopped: {diagnosis}");
    }
    let probe = sim
        .world
        .get_resource::<tribodem_solvers::measure::indentation::IndentationProbe>()
        .filter(|p| p.body == info.body)
        .context("the scenario run again has no indentation probe on the bead")?;
    Ok(SimulatedIndentation {
        source: format!("{source} with W = {w} J/m²"),
        time: probe.time.clone(),
        displacement: probe.curve.iter().map(|c| c.0).collect(),
        force: probe.curve.iter().map(|c| c.1).collect(),
        reduced_radius_sum: probe.reduced_radius_sum.clone(),
    })
}
