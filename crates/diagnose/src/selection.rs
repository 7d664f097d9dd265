//! The choice among the candidate sets of mechanisms: every set of at most two fitted
//! (warm-started from its subsets, then reseeded from its supersets), ranked by an
//! information criterion on the effective sample size, pruned to the mechanisms that act
//! above the noise, are significant and lie above their detection limits.

use crate::diagnosis::CandidateSummary;
use crate::limits::{detection_limit, Limit, Noise};
use crate::model::{fit_candidate, CandidateFit, ExperimentModel, Mechanism, Readings};
use crate::stats::integrated_time;
use rayon::prelude::*;

/// How much better (in criterion units, ≈ 2 ln of a likelihood ratio) a mechanism must make
/// the fit to be kept: "very strong" evidence on Kass & Raftery's scale.
pub const MIN_EVIDENCE: f64 = 10.0;
/// How many (correlation-inflated) standard deviations a named mechanism's strength must be
/// from zero.
pub const MIN_SIGNIFICANCE: f64 = 3.0;

/// The smallest effect (in σ) a kept mechanism must have somewhere in the recording.
pub const MIN_EFFECT: f64 = 2.0;

/// The fitted candidates and the one chosen, with the noise they were judged against.
pub(crate) struct Selection {
    /// Every candidate's fit, the baseline (no mechanism) first.
    pub(crate) fits: Vec<CandidateFit>,
    /// The chosen candidate.
    pub(crate) chosen: usize,
    /// The noise the most flexible candidate leaves.
    pub(crate) noise: Noise,
    /// The weighted sample count.
    pub(crate) samples: f64,
}

impl Selection {
    /// The Bayesian information criterion of a fit on the effective sample size (lower is
    /// better): n_eff ln(RSS/n) + k ln n_eff.
    pub(crate) fn criterion(&self, f: &CandidateFit) -> f64 {
        let (n, n_eff) = (self.samples, self.noise.n_eff);
        n_eff * (f.rss / n).max(1e-300).ln() + f.parameter_count as f64 * n_eff.ln()
    }

    /// Every candidate, best first by the criterion.
    pub(crate) fn summaries(&self, model: &dyn ExperimentModel) -> Vec<CandidateSummary> {
        let fits = &self.fits;
        let mut order: Vec<usize> = (0..fits.len()).collect();
        order.sort_by(|&a, &b| {
            self.criterion(&fits[a])
                .total_cmp(&self.criterion(&fits[b]))
        });
        order
            .iter()
            .map(|&k| CandidateSummary {
                mechanisms: fits[k].set.iter().map(|m| m.name().to_string()).collect(),
                rms: fits[k].rms(model.weights()),
                criterion: self.criterion(&fits[k]),
                parameters: model.mechanism_readings(&fits[k].set, &fits[k]).0,
            })
            .collect()
    }
}

/// Fit every candidate of `model`, estimate the noise and choose.
pub(crate) fn select_mechanisms(model: &dyn ExperimentModel) -> Selection {
    let fits = fit_candidates(model);
    let w = model.weights();
    let samples = w.iter().sum::<f64>();
    // the noise is what the most flexible candidate leaves
    let flexible = fits
        .iter()
        .min_by(|a, b| a.rss.total_cmp(&b.rss))
        .expect("the baseline is a candidate");
    let tau = integrated_time(&weighted(&flexible.residual, w));
    let noise = Noise {
        sigma: flexible.rms(w),
        tau,
        n_eff: (samples / tau).max(2.0),
    };
    let mut selection = Selection {
        fits,
        chosen: 0,
        noise,
        samples,
    };
    let active = |f: &CandidateFit| {
        f.set
            .iter()
            .all(|m| effect(model, f, *m, noise.sigma) >= MIN_EFFECT)
    };
    let mut chosen = select(&selection.fits, &|f| selection.criterion(f), &active);
    // a mechanism below its detection limit, or not significant, is not named: the set
    // without it is taken instead
    while let Some(k) = weakest_below_limit(model, &selection.fits, chosen, noise) {
        chosen = k;
    }
    selection.chosen = chosen;
    selection
}

/// Every candidate set fitted: level by level, each set warm-started from the fits of its
/// subsets; then a second pass seeds every candidate from the larger sets' values.
fn fit_candidates(model: &dyn ExperimentModel) -> Vec<CandidateFit> {
    let sets = candidate_sets(model.library());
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
    fits.par_iter()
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
        .collect()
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
pub(crate) fn limits_beside(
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
pub(crate) fn not_detected(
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

/// The samples of `r` with a positive weight.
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
