//! What a diagnosis may claim: the refusals and warnings its fits support, and the verdict
//! sentence.

use crate::model::{CandidateFit, ExperimentModel, Readings};

/// What the fits cannot support: (a refusal, warnings). A verdict of "the baseline explains
/// it" is refused from too few effective samples or from a baseline fitted onto its bounds
/// (it does not describe the data). A mechanism found despite them has passed the criterion
/// on the effective sample size, and the same doubts come as warnings instead.
pub(crate) fn doubts(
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
pub(crate) fn loading_form(
    model: &dyn ExperimentModel,
    fit: &CandidateFit,
) -> Option<crate::form::ModelForm> {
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

/// The verdict sentence: the mechanisms the baseline lacks with their parameters, or that it
/// explains the recording.
pub(crate) fn verdict(
    mechanisms: &[String],
    parameters: &Readings,
    before: f64,
    after: f64,
) -> String {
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
