//! The diagnosis of one case: read and check, calibrate the baseline with its instrument
//! model, fit every candidate set of mechanisms, estimate the noise (level and correlation),
//! compare the candidates by an information criterion on the effective sample size, locate
//! the mismatch and report.

use crate::afm::AfmModel;
use crate::case::{Case, Experiment};
use crate::indentation::IndentationModel;
use crate::locate::{windows_folded, windows_in_order, Window};
use crate::model::{fit_candidate, CandidateFit, ExperimentModel, Mechanism, Readings};
use crate::samples::{read_samples, spikes, Samples};
use crate::selection::{limits_beside, not_detected, select_mechanisms};
pub use crate::selection::{MIN_EFFECT, MIN_EVIDENCE, MIN_SIGNIFICANCE};
use crate::tribometer::TribometerModel;
use crate::verdict::{doubts, loading_form, verdict};
use serde::Serialize;
use std::path::Path;

/// Significance of a residual window, under the chosen model, above which the mismatch is
/// reported as `unexplained`.
pub const Z_UNEXPLAINED: f64 = 8.0;

/// One candidate in the ranking.
#[derive(Clone, Debug, Serialize)]
pub struct CandidateSummary {
    /// Mechanisms added to the baseline.
    pub mechanisms: Vec<String>,
    /// Residual RMS (channel units).
    pub rms: f64,
    /// Bayesian information criterion on the effective sample size (lower is better).
    pub criterion: f64,
    /// Fitted mechanism parameters.
    pub parameters: Readings,
}

/// The result of a diagnosis (the `--json` report).
#[derive(Clone, Debug, Serialize)]
pub struct Diagnosis {
    /// Case name.
    pub case: String,
    /// Experiment kind.
    pub experiment: String,
    /// Mechanisms the baseline lacks (vocabulary names; empty: none).
    pub mechanisms: Vec<String>,
    /// Their parameters (SI).
    pub parameters: Readings,
    /// One-sigma uncertainties, inflated for correlated noise.
    pub uncertainties: Readings,
    /// 90 % intervals [low, high] of the mechanism parameters, from the profile likelihood
    /// on the effective samples (see [`crate::profile`]).
    pub intervals_90: std::collections::BTreeMap<String, [f64; 2]>,
    /// The calibrated baseline's own parameters.
    pub baseline_parameters: Readings,
    /// One-sigma uncertainties of baseline parameters where one is claimed, inflated for
    /// correlated noise (the AFM approach segment's modulus).
    #[serde(skip_serializing_if = "Readings::is_empty")]
    pub baseline_uncertainties: Readings,
    /// What a reader must know about reported values beside them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub flags: Vec<Flag>,
    /// The instrument model as calibrated (offsets, drifts, hum, hysteresis, crosstalk).
    pub instrument: Readings,
    /// Where the calibrated baseline misses the recording.
    pub mismatch: Vec<Window>,
    /// Residual RMS of the calibrated baseline.
    pub rms_before: f64,
    /// Residual RMS of the final model.
    pub rms_after: f64,
    /// Noise level (standard deviation of the final residual, channel units).
    pub noise: f64,
    /// Integrated correlation time of the noise (samples).
    pub noise_correlation_samples: f64,
    /// Effective independent samples.
    pub effective_samples: f64,
    /// Samples left out of the fits as spikes (kept in the data).
    pub spikes_excluded: usize,
    /// Every candidate, best first.
    pub candidates: Vec<CandidateSummary>,
    /// One sentence.
    pub verdict: String,
    /// The channel fitted and the axis used.
    pub channel: String,
    /// Column the mismatch is measured along.
    pub axis: String,
    /// Why no verdict can be drawn from this recording, when none can (too few effective
    /// samples, a baseline fitted onto its bounds); the rest of the report is then only
    /// for inspection.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refused: Option<String>,
    /// What a reader of the verdict should know (a parameter poorly constrained, ...).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// Per mechanism of the experiment, the smallest strength this recording would let the
    /// diagnosis name (SI; `tangential_stiffness`: the stiffest holder whose compliance
    /// shows; `friction_change`: initial minus steady friction), beside the mechanisms named;
    /// a mechanism whose limit is absent could not be detected at any strength.
    pub detection_limits: std::collections::BTreeMap<String, Readings>,
    /// Indentation: the loading-branch shape of the recording against the final model's
    /// ([`crate::form`]); a mismatch refuses the verdict.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_form: Option<crate::form::ModelForm>,
    /// The simulation run again with the fitted mechanism (`--simulation` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resimulation: Option<Resimulation>,
    /// Curves for plots (not serialised).
    #[serde(skip)]
    pub curves: Curves,
}

/// What a reader must know about a reported value, beside the value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Flag {
    /// The AFM probe was still in contact at the end of the retract: the pull-off force and
    /// the work of adhesion reported are lower bounds, the largest pull the recording shows.
    WorkOfAdhesionIsLowerBound,
    /// The AFM contact is far stiffer than the lever, so the approach segment cannot give the
    /// sample's modulus: the full instrument model's value is reported, poorly constrained.
    SampleYoungsModulusPoorlyConstrained,
}

impl Flag {
    /// The flag as a sentence.
    pub fn sentence(self) -> &'static str {
        match self {
            Self::WorkOfAdhesionIsLowerBound => "the probe was still in contact at the end of the retract: the pull-off force and the work of adhesion are lower bounds",
            Self::SampleYoungsModulusPoorlyConstrained => "the contact is far stiffer than the lever: the approach segment cannot give the sample's modulus; the full model's value is poorly constrained",
        }
    }
}

/// The scenario of a `--simulation` baseline run again with the fitted mechanism added as
/// its contact law, calibrated like the baseline.
#[derive(Clone, Debug, Serialize)]
pub struct Resimulation {
    /// The change made to the scenario, e.g. `WC,LZO,work_of_adhesion=0.3`.
    pub law: String,
    /// Residual RMS of that simulation against the recording (channel units).
    pub rms: f64,
    /// Its prediction of the channel at each sample, instrument terms included (not
    /// serialised).
    #[serde(skip)]
    pub prediction: Vec<f64>,
}

/// Curves behind the report's plots.
#[derive(Clone, Debug, Default)]
pub struct Curves {
    /// Time (s).
    pub time: Vec<f64>,
    /// The axis column.
    pub axis: Vec<f64>,
    /// Observed channel.
    pub observed: Vec<f64>,
    /// Calibrated baseline.
    pub baseline: Vec<f64>,
    /// Final model.
    pub fitted: Vec<f64>,
    /// Period of one cycle (s; 0 when the test has none).
    pub cycle_time: f64,
}

fn required(case: &Case) -> (Vec<&'static str>, Vec<(&'static str, f64)>) {
    match case.experiment {
        Experiment::AfmForceCurve { .. } => (
            vec!["time_s", "z_m", "deflection_m"],
            vec![("z_m", 1e-3), ("deflection_m", 1e-3)],
        ),
        Experiment::Indentation { .. } => (
            vec!["time_s", "depth_m", "force_N"],
            vec![("depth_m", 1e-2), ("force_N", 1e3)],
        ),
        Experiment::ReciprocatingFriction { .. } => (
            vec!["time_s", "position_m", "normal_force_N", "friction_force_N"],
            vec![
                ("position_m", 1.0),
                ("normal_force_N", 1e5),
                ("friction_force_N", 1e5),
            ],
        ),
    }
}

/// Read the case's samples and check them.
pub fn load(case_path: &Path) -> Result<(Case, Samples), String> {
    let case = Case::load(case_path).map_err(|e| e.to_string())?;
    let data = case.data_path(case_path);
    let samples = read_samples(&data)?;
    let (columns, limits) = required(&case);
    samples.check(&data, &columns, &limits)?;
    crate::degenerate::check_samples(&case, &samples)
        .map_err(|e| format!("{}: no diagnosis: {e}", data.display()))?;
    Ok((case, samples))
}

/// Diagnose a case file; a recording the models cannot be fitted to is an error that says
/// why ([`crate::degenerate`]).
pub fn diagnose_file(case_path: &Path) -> Result<Diagnosis, String> {
    let (case, samples) = load(case_path)?;
    let d = diagnose(&case, &samples);
    match &d.refused {
        Some(why) => Err(format!("{}: no diagnosis: {why}", case_path.display())),
        None => Ok(d),
    }
}

/// Diagnose loaded samples.
pub fn diagnose(case: &Case, samples: &Samples) -> Diagnosis {
    let (model, spikes_excluded, afm_spikes): (
        Box<dyn ExperimentModel>,
        usize,
        Option<Vec<usize>>,
    ) = match case.experiment {
        Experiment::AfmForceCurve { .. } => {
            let s = spikes(samples.column("deflection_m").unwrap_or_default(), 8.0);
            (
                Box::new(AfmModel::new(case, samples, &s)),
                s.len(),
                Some(s.clone()),
            )
        }
        Experiment::Indentation { .. } => {
            let s = spikes(samples.column("force_N").unwrap_or_default(), 8.0);
            (
                Box::new(IndentationModel::new(case, samples, &s)),
                s.len(),
                None,
            )
        }
        Experiment::ReciprocatingFriction { .. } => {
            let mut s = spikes(samples.column("friction_force_N").unwrap_or_default(), 8.0);
            s.extend(spikes(
                samples.column("normal_force_N").unwrap_or_default(),
                8.0,
            ));
            s.sort_unstable();
            s.dedup();
            (
                Box::new(TribometerModel::new(case, samples, &s)),
                s.len(),
                None,
            )
        }
    };
    diagnose_model(
        case,
        samples,
        model.as_ref(),
        spikes_excluded,
        afm_spikes.as_deref(),
    )
}

/// Widen the one-sigma uncertainties and the 90 % intervals of the `parameters` by a spread
/// from outside the fit's likelihood (added in quadrature).
fn widen(
    parameters: &Readings,
    uncertainties: &mut Readings,
    intervals: &mut std::collections::BTreeMap<String, [f64; 2]>,
    spread: &Readings,
) {
    for (reading, &value) in parameters {
        let Some(s) = spread.get(crate::profile::fitted_name(reading)) else {
            continue;
        };
        if let Some(u) = uncertainties.get_mut(reading) {
            *u = u.hypot(*s);
        }
        if let Some([lo, hi]) = intervals.get_mut(reading) {
            let z = 1.645 * s;
            *lo = value - (value - *lo).hypot(z);
            *hi = value + (*hi - value).hypot(z);
        }
    }
}

/// Diagnose an indentation recording against a tribodem simulation of the test (see
/// [`crate::simulated`]); the error says why the two cannot be compared.
pub fn diagnose_against_simulation(
    case: &Case,
    samples: &Samples,
    simulation: &crate::simulated::SimulatedIndentation,
) -> Result<Diagnosis, String> {
    let (model, spikes_excluded) = simulated_model(case, samples, simulation)?;
    let mut d = diagnose_model(case, samples, &model, spikes_excluded, None);
    d.instrument
        .insert("simulation_time_shift".into(), model.time_shift);
    d.instrument
        .insert("depth_rms_about_simulated_path".into(), model.depth_rms);
    Ok(d)
}

/// The calibrated baseline fit of a recording against a simulation (contact point, modulus
/// scale, offset and drift): its RMS and prediction. For a simulation run with the fitted
/// mechanism, to check the first-order model the diagnosis fitted.
pub fn calibrated_against_simulation(
    case: &Case,
    samples: &Samples,
    simulation: &crate::simulated::SimulatedIndentation,
) -> Result<(f64, Vec<f64>), String> {
    let (model, _) = simulated_model(case, samples, simulation)?;
    let fit = fit_candidate(&model, &[], &[]);
    Ok((fit.rms(model.weights()), fit.prediction))
}

/// The simulated-baseline model of an indentation recording, its force spikes left out of
/// the fit: (model, spikes left out).
fn simulated_model(
    case: &Case,
    samples: &Samples,
    simulation: &crate::simulated::SimulatedIndentation,
) -> Result<(crate::simulated::SimulatedIndentationModel, usize), String> {
    let s = spikes(samples.column("force_N").unwrap_or_default(), 8.0);
    let model = crate::simulated::SimulatedIndentationModel::new(case, samples, &s, simulation)?;
    Ok((model, s.len()))
}

/// Fit every candidate of `model`, select, locate and report.
fn diagnose_model(
    case: &Case,
    samples: &Samples,
    model: &dyn ExperimentModel,
    spikes_excluded: usize,
    afm_spikes: Option<&[usize]>,
) -> Diagnosis {
    let selection = select_mechanisms(model);
    let (fits, noise) = (&selection.fits, selection.noise);
    let (w, tau, n_eff) = (model.weights(), noise.tau, noise.n_eff);
    let detection_limits = limits_beside(model, fits, selection.chosen, noise);
    let baseline = &fits[0];
    let final_fit = &fits[selection.chosen];
    let sigma = final_fit.rms(w);
    let phases = model.phases(&[], &baseline.values);
    let mismatch = locate(model, case, &baseline.residual, &phases, sigma, tau);
    let final_phases = model.phases(&final_fit.set, &final_fit.values);
    let remaining_windows = locate(model, case, &final_fit.residual, &final_phases, sigma, tau);
    let mut mechanisms: Vec<String> = final_fit.set.iter().map(|m| m.name().to_string()).collect();
    let (mut parameters, sigmas) = model.mechanism_readings(&final_fit.set, final_fit);
    let mut uncertainties: Readings = sigmas
        .into_iter()
        .map(|(k, v)| (k, v * tau.sqrt()))
        .collect();
    if let Some(worst) = remaining_windows
        .iter()
        .find(|w| w.significance > Z_UNEXPLAINED)
    {
        mechanisms.push("unexplained".into());
        let centre = 0.5 * (worst.start + worst.end);
        match (worst.axis.as_str(), &case.experiment) {
            ("position_m", _) => parameters.insert("position".into(), centre),
            _ => parameters.insert("time".into(), 0.5 * (worst.time.0 + worst.time.1)),
        };
    }
    // in an AFM curve "retract" is the probe still touching on the way back
    let held_to_the_end = matches!(case.experiment, Experiment::AfmForceCurve { .. })
        && final_phases.last() == Some(&"retract");
    let mut flags = Vec::new();
    if held_to_the_end && final_fit.set.contains(&Mechanism::Adhesion) {
        adhesion_lower_bound(case, model, final_fit, &mut parameters);
        flags.push(Flag::WorkOfAdhesionIsLowerBound);
    }
    let mut intervals_90 = crate::profile::intervals(model, final_fit, &parameters, noise, 0.90);
    if flags.contains(&Flag::WorkOfAdhesionIsLowerBound) {
        // the fit's W is not the reported lower bound
        intervals_90.remove("work_of_adhesion");
    }
    if !final_fit.set.is_empty() {
        let spread = crate::profile::input_spread(model, final_fit);
        widen(&parameters, &mut uncertainties, &mut intervals_90, &spread);
    }
    let mut baseline_parameters = model.baseline_readings(&baseline.params, &baseline.values);
    let mut baseline_uncertainties = Readings::new();
    if let Some(spikes_afm) = afm_spikes {
        let approach = (samples, spikes_afm);
        let readings = (&mut baseline_parameters, &mut baseline_uncertainties);
        if let Some(flag) =
            afm_approach_readings(case, approach, fits, selection.chosen, tau, readings)
        {
            flags.push(flag);
        }
    }
    let (mut refused, warnings) = doubts(baseline, final_fit, n_eff, selection.samples, tau);
    let model_form = matches!(case.experiment, Experiment::Indentation { .. })
        .then(|| loading_form(model, final_fit))
        .flatten();
    if let Some(form) = model_form.filter(|f| f.mismatch) {
        let why = form.reason(model.baseline_name());
        refused = Some(match refused {
            Some(other) => format!("{why}; {other}"),
            None => why,
        });
    }
    let mut verdict = verdict(&mechanisms, &parameters, baseline.rms(w), final_fit.rms(w));
    let missing = not_detected(model.library(), &final_fit.set, &detection_limits);
    if !missing.is_empty() {
        verdict.push_str(&format!("; not detected: {}", missing.join(", ")));
    }
    if let Some(why) = &refused {
        // no mechanism is claimed from data that cannot support a claim
        verdict = format!("no verdict: {why}");
        mechanisms.clear();
    }
    if flags.contains(&Flag::WorkOfAdhesionIsLowerBound) {
        verdict.push_str(" (the probe was still in contact at the end of the retract: the work of adhesion is a lower bound)");
    }
    Diagnosis {
        case: case.name.clone(),
        experiment: experiment_name(case).into(),
        mechanisms,
        parameters,
        uncertainties,
        intervals_90,
        baseline_parameters,
        baseline_uncertainties,
        flags,
        instrument: instrument_readings(model, final_fit),
        mismatch,
        rms_before: baseline.rms(w),
        rms_after: final_fit.rms(w),
        noise: sigma,
        noise_correlation_samples: tau,
        effective_samples: n_eff,
        spikes_excluded,
        candidates: selection.summaries(model),
        verdict,
        channel: model.channel().into(),
        axis: model.axis().into(),
        refused,
        warnings,
        detection_limits,
        model_form,
        resimulation: None,
        curves: Curves {
            time: model.time().to_vec(),
            axis: model.axis_values().to_vec(),
            observed: model.observed().to_vec(),
            baseline: baseline.prediction.clone(),
            fitted: final_fit.prediction.clone(),
            cycle_time: match case.experiment {
                Experiment::ReciprocatingFriction { frequency, .. } => 1.0 / frequency,
                _ => 0.0,
            },
        },
    }
}

/// An AFM probe that never came off: the pull-off force, and W, are only lower bounds, the
/// largest pull the recording shows.
fn adhesion_lower_bound(
    case: &Case,
    model: &dyn ExperimentModel,
    final_fit: &CandidateFit,
    parameters: &mut Readings,
) {
    if let Experiment::AfmForceCurve {
        effective_radius,
        cantilever_stiffness,
        ..
    } = case.experiment
    {
        let deflection = model.physics(&final_fit.set, &final_fit.values);
        let pull = -cantilever_stiffness * deflection.iter().cloned().fold(0.0f64, f64::min);
        parameters.insert("pull_off_force".into(), pull);
        parameters.insert(
            "work_of_adhesion".into(),
            tribodem_contact_laws::work_of_adhesion_dmt(pull, effective_radius),
        );
        parameters.remove("work_of_adhesion_jkr");
    }
}

/// The sample's modulus as AFM analysis software reads it: the approach segment after the
/// contact point, force offset and contact point fitted (Hertz, rigid probe), beside the
/// full instrument model's value, into the baseline readings and their uncertainties.
/// `fits[0]` is the baseline, `fits[chosen]` the final fit. The flag of a poorly constrained
/// modulus, when the approach cannot give it.
fn afm_approach_readings(
    case: &Case,
    (samples, spikes): (&Samples, &[usize]),
    fits: &[CandidateFit],
    chosen: usize,
    tau: f64,
    (readings, uncertainties): (&mut Readings, &mut Readings),
) -> Option<Flag> {
    let (baseline, final_fit) = (&fits[0], &fits[chosen]);
    let fit = crate::afm::approach_hertz_modulus(case, samples, spikes);
    readings.insert("sample_youngs_modulus_approach".into(), fit.modulus);
    readings.insert("contact_point_approach".into(), fit.contact_point);
    readings.insert("indentation_ratio".into(), fit.indentation_ratio);
    readings.insert(
        "sample_youngs_modulus_both_branches".into(),
        baseline.values[1],
    );
    if fit.indentation_ratio >= MIN_INDENTATION_RATIO {
        // √τ: the approach residual is as correlated as the whole curve's
        readings.insert("sample_youngs_modulus".into(), fit.modulus);
        uncertainties.insert(
            "sample_youngs_modulus".into(),
            fit.modulus_sigma * tau.sqrt(),
        );
        None
    } else {
        // a contact far stiffer than the lever: the approach reading is an artefact of the
        // piezo and the virtual deflection; the full instrument model's value stands, and
        // is flagged as poorly constrained
        let e = final_fit
            .value("sample_youngs_modulus")
            .unwrap_or(baseline.values[1]);
        readings.insert("sample_youngs_modulus".into(), e);
        Some(Flag::SampleYoungsModulusPoorlyConstrained)
    }
}

/// The instrument terms of the final fit: the linear regressors' values, the model's own
/// instrument readings and the piezo hysteresis.
fn instrument_readings(model: &dyn ExperimentModel, final_fit: &CandidateFit) -> Readings {
    let mut instrument = Readings::new();
    for (name, value) in model.regressor_names().iter().zip(&final_fit.linear) {
        instrument.insert(name.to_string(), *value);
    }
    instrument.extend(model.instrument_readings());
    for name in ["piezo_hysteresis"] {
        if let Some(h) = final_fit.value(name) {
            instrument.insert(name.into(), h);
        }
    }
    instrument
}

/// The smallest indentation / deflection ratio at which an AFM curve's approach segment
/// gives the sample's modulus: below it the contact is far stiffer than the lever, and the
/// piezo hysteresis and virtual deflection (a few nm) pass for an indentation.
pub const MIN_INDENTATION_RATIO: f64 = 0.25;

fn locate(
    model: &dyn ExperimentModel,
    case: &Case,
    residual: &[f64],
    phases: &[&'static str],
    sigma: f64,
    tau: f64,
) -> Vec<Window> {
    let mut w = match case.experiment {
        Experiment::ReciprocatingFriction {
            amplitude,
            frequency,
            ..
        } => windows_folded(
            model.channel(),
            model.axis_values(),
            model.time(),
            residual,
            model.weights(),
            model.input_variance(),
            amplitude,
            frequency,
            sigma,
            tau,
        ),
        _ => windows_in_order(
            model.channel(),
            model.axis(),
            model.axis_values(),
            model.time(),
            residual,
            model.weights(),
            phases,
            sigma,
            tau,
        ),
    };
    w.sort_by(|a, b| b.significance.total_cmp(&a.significance));
    w.truncate(20);
    w
}

fn experiment_name(case: &Case) -> &'static str {
    match case.experiment {
        Experiment::AfmForceCurve { .. } => "AfmForceCurve",
        Experiment::Indentation { .. } => "Indentation",
        Experiment::ReciprocatingFriction { .. } => "ReciprocatingFriction",
    }
}
