//! The diagnosis of one case: read and check, calibrate the baseline with its instrument
//! model, fit every candidate set of mechanisms, estimate the noise (level and correlation),
//! compare the candidates by an information criterion on the effective sample size, locate
//! the mismatch and report.

use crate::afm::AfmModel;
use crate::case::{Case, Experiment};
use crate::indentation::IndentationModel;
use crate::limits::{detection_limit, Limit, Noise};
use crate::locate::{windows_folded, windows_in_order, Window};
use crate::model::{fit_candidate, CandidateFit, ExperimentModel, Mechanism, Readings};
use crate::samples::{read_samples, spikes, Samples};
use crate::stats::integrated_time;
use crate::tribometer::TribometerModel;
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// How much better (in criterion units, ≈ 2 ln of a likelihood ratio) a mechanism must make
/// the fit to be kept: "very strong" evidence on Kass & Raftery's scale.
pub const MIN_EVIDENCE: f64 = 10.0;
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

/// All sets of at most two mechanisms from `library` (the empty set first).
fn candidate_sets(library: &[Mechanism]) -> Vec<Vec<Mechanism>> {
    let mut sets = vec![Vec::new()];
    for (i, a) in library.iter().enumerate() {
        sets.push(vec![*a]);
        for b in &library[i + 1..] {
            sets.push(vec![*a, *b]);
        }
    }
    sets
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
    let sets = candidate_sets(model.library());
    // level by level, each set warm-started from the fits of its subsets
    let mut fits: Vec<CandidateFit> = Vec::new();
    for size in 0..=2 {
        let level: Vec<&Vec<Mechanism>> = sets.iter().filter(|s| s.len() == size).collect();
        let done = &fits;
        let new: Vec<CandidateFit> = level
            .par_iter()
            .map(|set| {
                let warm: Vec<&CandidateFit> = done
                    .iter()
                    .filter(|f| {
                        f.set.len() + 1 == set.len() && f.set.iter().all(|m| set.contains(m))
                    })
                    .collect();
                fit_candidate(model, set, &warm)
            })
            .collect();
        fits.extend(new);
    }
    // a second pass seeds every candidate from the larger sets' values
    let seeded: Vec<CandidateFit> = fits
        .par_iter()
        .map(|f| {
            // from the sets that contain this one (their extra mechanism may have fitted to
            // nothing while the shared parameters found a better optimum)
            let others: Vec<&CandidateFit> = fits
                .iter()
                .filter(|o| o.set != f.set && f.set.iter().all(|m| o.set.contains(m)))
                .collect();
            let better = crate::model::refit_from(model, f, &others);
            if better.rss < f.rss {
                better
            } else {
                f.clone()
            }
        })
        .collect();
    let fits = seeded;
    let w = model.weights();
    let n = w.iter().sum::<f64>();
    // the noise is what the most flexible candidate leaves
    let flexible = fits
        .iter()
        .min_by(|a, b| a.rss.total_cmp(&b.rss))
        .expect("the baseline is a candidate");
    let tau = integrated_time(&weighted(&flexible.residual, w));
    let n_eff = (n / tau).max(2.0);
    let criterion = |f: &CandidateFit| {
        n_eff * (f.rss / n).max(1e-300).ln() + f.parameter_count as f64 * n_eff.ln()
    };
    let sigma_noise = flexible.rms(w);
    let active = |f: &CandidateFit| {
        f.set
            .iter()
            .all(|m| effect(model, f, *m, sigma_noise) >= MIN_EFFECT)
    };
    let noise = Noise {
        sigma: sigma_noise,
        tau,
        n_eff,
    };
    let mut chosen = select(&fits, &criterion, &active);
    // a mechanism below its detection limit, or not significant, is not named: the set
    // without it is taken instead
    while let Some(k) = weakest_below_limit(model, &fits, chosen, noise) {
        chosen = k;
    }
    let detection_limits = limits_beside(model, &fits, chosen, noise);
    let baseline = &fits[0];
    let final_fit = &fits[chosen];
    let sigma = final_fit.rms(w);
    let phases = model.phases(&[], &baseline.values);
    let mismatch = locate(model, case, &baseline.residual, &phases, sigma, tau);
    let final_phases = model.phases(&final_fit.set, &final_fit.values);
    let remaining_windows = locate(model, case, &final_fit.residual, &final_phases, sigma, tau);
    let mut mechanisms: Vec<String> = final_fit.set.iter().map(|m| m.name().to_string()).collect();
    let (mut parameters, sigmas) = model.mechanism_readings(&final_fit.set, final_fit);
    let uncertainties: Readings = sigmas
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
    if held_to_the_end && final_fit.set.contains(&Mechanism::Adhesion) {
        // the probe never came off: the pull-off force, and W, are only lower bounds, the
        // largest pull the recording shows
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
        parameters.insert("work_of_adhesion_is_lower_bound".into(), 1.0);
    }
    let mut intervals_90 = crate::profile::intervals(model, final_fit, &parameters, noise, 0.90);
    if parameters.contains_key("work_of_adhesion_is_lower_bound") {
        // the fit's W is not the reported lower bound
        intervals_90.remove("work_of_adhesion");
    }
    let mut uncertainties = uncertainties;
    if !final_fit.set.is_empty() {
        let spread = crate::profile::input_spread(model, final_fit);
        widen(&parameters, &mut uncertainties, &mut intervals_90, &spread);
    }
    let mut baseline_parameters = model.baseline_readings(&baseline.params, &baseline.values);
    if let Some(spikes_afm) = afm_spikes {
        // the sample's modulus as AFM analysis software reads it: the approach segment after
        // the contact point, force offset and contact point fitted (Hertz, rigid probe)
        let fit = crate::afm::approach_hertz_modulus(case, samples, spikes_afm);
        baseline_parameters.insert("sample_youngs_modulus_approach".into(), fit.modulus);
        baseline_parameters.insert("contact_point_approach".into(), fit.contact_point);
        baseline_parameters.insert("indentation_ratio".into(), fit.indentation_ratio);
        baseline_parameters.insert(
            "sample_youngs_modulus_both_branches".into(),
            baseline.values[1],
        );
        if fit.indentation_ratio >= MIN_INDENTATION_RATIO {
            // √τ: the approach residual is as correlated as the whole curve's
            baseline_parameters.insert("sample_youngs_modulus".into(), fit.modulus);
            baseline_parameters.insert(
                "sample_youngs_modulus_uncertainty".into(),
                fit.modulus_sigma * tau.sqrt(),
            );
        } else {
            // a contact far stiffer than the lever: the approach reading is an artefact of the
            // piezo and the virtual deflection; the full instrument model's value stands, and
            // is flagged as poorly constrained
            let e = final_fit
                .value("sample_youngs_modulus")
                .unwrap_or(baseline.values[1]);
            baseline_parameters.insert("sample_youngs_modulus".into(), e);
            baseline_parameters.insert("sample_youngs_modulus_poorly_constrained".into(), 1.0);
        }
    }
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
    let mut order: Vec<usize> = (0..fits.len()).collect();
    order.sort_by(|&a, &b| criterion(&fits[a]).total_cmp(&criterion(&fits[b])));
    let candidates = order
        .iter()
        .map(|&k| CandidateSummary {
            mechanisms: fits[k].set.iter().map(|m| m.name().to_string()).collect(),
            rms: fits[k].rms(w),
            criterion: criterion(&fits[k]),
            parameters: model.mechanism_readings(&fits[k].set, &fits[k]).0,
        })
        .collect();
    let (mut refused, warnings) = doubts(baseline, final_fit, n_eff, n, tau);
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
    if parameters.contains_key("work_of_adhesion_is_lower_bound") {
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
        instrument,
        mismatch,
        rms_before: baseline.rms(w),
        rms_after: final_fit.rms(w),
        noise: sigma,
        noise_correlation_samples: tau,
        effective_samples: n_eff,
        spikes_excluded,
        candidates,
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

/// The baseline parameters of `fit` that ended on a bound of their range, as sentences.
fn parameters_at_bounds(baseline: &CandidateFit, fit: &CandidateFit) -> Vec<String> {
    baseline
        .params
        .iter()
        .filter_map(|p| {
            let k = fit.params.iter().position(|q| q.name == p.name)?;
            let v = fit.values[k];
            crate::degenerate::at_bound(v, p.lower, p.upper, p.log).then(|| {
                format!(
                    "the fitted {} = {v:.4e} lies on its bound [{:.3e}, {:.3e}]",
                    p.name, p.lower, p.upper
                )
            })
        })
        .collect()
}

/// The model-form check of a fit ([`crate::form::contact_form`]).
fn loading_form(model: &dyn ExperimentModel, fit: &CandidateFit) -> Option<crate::form::ModelForm> {
    let residual: Vec<f64> = model
        .observed()
        .iter()
        .zip(&fit.prediction)
        .map(|(o, p)| o - p)
        .collect();
    let phases = model.phases(&fit.set, &fit.values);
    crate::form::contact_form(
        model.time(),
        model.observed(),
        &residual,
        &phases,
        model.weights(),
    )
}

/// A residual correlation time (samples) beyond which the refusal names a model-form
/// mismatch as the likelier cause: an instrument's noise decorrelates within a few samples
/// at the sampling rates of lab recordings.
const STRUCTURED_RESIDUAL: f64 = 30.0;

/// Too few effective samples to tell a mechanism from the noise, said as a sentence.
fn few_effective_samples(n_eff: f64, n: f64, tau: f64) -> Option<String> {
    use crate::degenerate::MIN_EFFECTIVE_SAMPLES;
    (n_eff < MIN_EFFECTIVE_SAMPLES).then(|| {
        format!(
            "only {n_eff:.0} effective samples ({n:.0} samples, noise correlated over {tau:.0}); at least {MIN_EFFECTIVE_SAMPLES} are needed to tell a mechanism from the noise{}",
            if tau > STRUCTURED_RESIDUAL {
                " (a residual correlated over so many samples is more often a baseline of another form than the recording's, e.g. a simulation of a 2D line contact against a sphere's recording, than noise)"
            } else {
                ""
            }
        )
    })
}

/// What the fits cannot support: (a refusal, warnings). A verdict of "the baseline explains
/// it" is refused from too few effective samples or from a baseline fitted onto its bounds
/// (it does not describe the data). A mechanism found despite them has passed the criterion
/// on the effective sample size, and the same doubts come as warnings instead.
fn doubts(
    baseline: &CandidateFit,
    final_fit: &CandidateFit,
    n_eff: f64,
    n: f64,
    tau: f64,
) -> (Option<String>, Vec<String>) {
    let at_bounds = parameters_at_bounds(baseline, final_fit);
    let few = few_effective_samples(n_eff, n, tau);
    if final_fit.set.is_empty() {
        let refusal = few.or_else(|| {
            at_bounds
                .first()
                .map(|p| format!("{p}: the baseline model does not describe this recording"))
        });
        (refusal, Vec::new())
    } else {
        let warnings = at_bounds
            .into_iter()
            .map(|p| format!("{p}: poorly constrained beside the mechanisms found"))
            .chain(few)
            .collect();
        (None, warnings)
    }
}

/// How far (in noise σ) the prediction moves somewhere when mechanism `m` is switched off
/// with every other parameter kept: a mechanism that changes nothing above the noise is not
/// a finding, however the criterion ranks it.
fn effect(model: &dyn ExperimentModel, fit: &CandidateFit, m: Mechanism, sigma: f64) -> f64 {
    let reduced: Vec<Mechanism> = fit.set.iter().copied().filter(|x| *x != m).collect();
    let params = model.params(&reduced);
    let values: Vec<f64> = params
        .iter()
        .map(|p| fit.value(p.name).unwrap_or(p.initial))
        .collect();
    let with = model.physics(&fit.set, &fit.values);
    let without = model.physics(&reduced, &values);
    let w = model.weights();
    with.iter()
        .zip(&without)
        .zip(w)
        .filter(|(_, wi)| **wi > 0.0)
        .fold(0.0f64, |a, ((x, y), _)| a.max((x - y).abs()))
        / sigma.max(1e-300)
}

/// How many (correlation-inflated) standard deviations a named mechanism's strength must be
/// from zero.
pub const MIN_SIGNIFICANCE: f64 = 3.0;

/// The fit of `fits` whose set is `set`.
fn fit_of(fits: &[CandidateFit], set: &[Mechanism]) -> Option<usize> {
    fits.iter()
        .position(|f| f.set.len() == set.len() && set.iter().all(|m| f.set.contains(m)))
}

/// The fit without the first mechanism of `fits[chosen]` whose fitted strength is below its
/// detection limit or less than [`MIN_SIGNIFICANCE`] standard deviations.
fn weakest_below_limit(
    model: &dyn ExperimentModel,
    fits: &[CandidateFit],
    chosen: usize,
    noise: Noise,
) -> Option<usize> {
    let fit = &fits[chosen];
    fit.set.iter().find_map(|&m| {
        let reduced: Vec<Mechanism> = fit.set.iter().copied().filter(|x| *x != m).collect();
        let k = fit_of(fits, &reduced)?;
        let (value, sigma) = crate::limits::fitted_strength(m, fit)?;
        let insignificant =
            sigma.is_some_and(|s| value < MIN_SIGNIFICANCE * s * noise.tau.max(1.0).sqrt());
        let below = match detection_limit(model, &fits[k], m, noise) {
            Limit::At(limit) => value < limit,
            Limit::Undetectable => true,
            Limit::NoProbe => false,
        };
        (insignificant || below).then_some(k)
    })
}

/// The detection limit of every mechanism of the experiment beside the others of
/// `fits[chosen]`, in the mechanism's reported parameter.
fn limits_beside(
    model: &dyn ExperimentModel,
    fits: &[CandidateFit],
    chosen: usize,
    noise: Noise,
) -> std::collections::BTreeMap<String, Readings> {
    let fit = &fits[chosen];
    model
        .library()
        .par_iter()
        .filter_map(|&m| {
            let reduced: Vec<Mechanism> = fit.set.iter().copied().filter(|x| *x != m).collect();
            let reference = &fits[fit_of(fits, &reduced)?];
            let strength = crate::limits::strength(m);
            let mut readings = Readings::new();
            match detection_limit(model, reference, m, noise) {
                Limit::At(s) => {
                    let value = if strength.inverse { 1.0 / s } else { s };
                    readings.insert(strength.name.to_string(), value);
                }
                Limit::Undetectable => {}
                Limit::NoProbe => return None,
            }
            Some((m.name().to_string(), readings))
        })
        .collect()
}

/// "m (limit p = X)" for each mechanism of `library` not in `found`.
fn not_detected(
    library: &[Mechanism],
    found: &[Mechanism],
    limits: &std::collections::BTreeMap<String, Readings>,
) -> Vec<String> {
    library
        .iter()
        .filter(|m| !found.contains(m))
        .filter_map(|m| {
            let readings = limits.get(m.name())?;
            Some(match readings.iter().next() {
                Some((name, value)) => format!("{} (limit {name} = {value:.3e})", m.name()),
                None => format!("{} (undetectable in this recording)", m.name()),
            })
        })
        .collect()
}

/// The smallest indentation / deflection ratio at which an AFM curve's approach segment
/// gives the sample's modulus: below it the contact is far stiffer than the lever, and the
/// piezo hysteresis and virtual deflection (a few nm) pass for an indentation.
pub const MIN_INDENTATION_RATIO: f64 = 0.25;

/// The smallest effect (in σ) a kept mechanism must have somewhere in the recording.
pub const MIN_EFFECT: f64 = 2.0;

fn weighted(r: &[f64], w: &[f64]) -> Vec<f64> {
    r.iter()
        .zip(w)
        .filter(|(_, wi)| **wi > 0.0)
        .map(|(x, _)| *x)
        .collect()
}

/// The best candidate by criterion among those whose every mechanism acts above the noise,
/// then pruned: a mechanism stays only if removing it costs at least [`MIN_EVIDENCE`].
fn select(
    fits: &[CandidateFit],
    criterion: &dyn Fn(&CandidateFit) -> f64,
    active: &dyn Fn(&CandidateFit) -> bool,
) -> usize {
    let mut best = (0..fits.len())
        .filter(|&k| fits[k].set.is_empty() || active(&fits[k]))
        .min_by(|&a, &b| criterion(&fits[a]).total_cmp(&criterion(&fits[b])))
        .unwrap_or(0);
    loop {
        let current = criterion(&fits[best]);
        let simpler = fits[best].set.iter().filter_map(|m| {
            let reduced: Vec<Mechanism> =
                fits[best].set.iter().copied().filter(|x| x != m).collect();
            fits.iter().position(|f| f.set == reduced)
        });
        let weakest = simpler.min_by(|&a, &b| criterion(&fits[a]).total_cmp(&criterion(&fits[b])));
        match weakest {
            Some(k) if criterion(&fits[k]) - current < MIN_EVIDENCE => best = k,
            _ => return best,
        }
    }
}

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

fn verdict(mechanisms: &[String], parameters: &Readings, before: f64, after: f64) -> String {
    if mechanisms.is_empty() {
        return "the calibrated baseline explains the recording to within its noise and artefacts"
            .into();
    }
    let params: Vec<String> = parameters
        .iter()
        .map(|(k, v)| format!("{k} = {v:.4e}"))
        .collect();
    format!(
        "the baseline lacks {}: {}; residual RMS {before:.3e} → {after:.3e}",
        mechanisms.join(" + "),
        params.join(", ")
    )
}
