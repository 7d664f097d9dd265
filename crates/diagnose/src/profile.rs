//! Confidence intervals of the mechanism parameters from the profile likelihood: for a
//! parameter θ, the residual sum of squares minimised over every other parameter (the
//! instrument terms projected out) at fixed θ, over the effective samples,
//! χ²(θ) = (RSS(θ) − RSS(θ̂)) / (σ² τ); the interval at level 1 − α is where χ²(θ) stays
//! below the χ²₁ quantile (2.706 for 90 %; Venzon & Moolgavkar 1988). It follows the
//! likelihood where it is not a parabola (a bounded or log-scaled parameter, a mechanism near
//! its detection limit), which the one-sigma values of `uncertainties` do not.

use crate::fit::{levenberg_marquardt, Param};
use crate::limits::Noise;
use crate::model::{scaled_residual, CandidateFit, ExperimentModel, Readings};
use std::collections::BTreeMap;

/// The χ²₁ quantile of a level (0.68, 0.90, 0.95; 0.90 otherwise).
fn chi2_quantile(level: f64) -> f64 {
    if (level - 0.68).abs() < 0.01 {
        0.989
    } else if (level - 0.95).abs() < 0.01 {
        3.841
    } else {
        2.706
    }
}

/// The fit parameter a reported reading is the value of.
pub(crate) fn fitted_name(reading: &str) -> &str {
    match reading {
        "initial_friction" => "friction_coefficient",
        other => other,
    }
}

/// Intervals at `level` of the readings in `reported` that are parameters of `fit`.
pub fn intervals(
    model: &dyn ExperimentModel,
    fit: &CandidateFit,
    reported: &Readings,
    noise: Noise,
    level: f64,
) -> BTreeMap<String, [f64; 2]> {
    use rayon::prelude::*;
    let names: Vec<(&String, usize)> = reported
        .keys()
        .filter_map(|r| {
            let k = fit.params.iter().position(|p| p.name == fitted_name(r))?;
            (fit.params[k].name != "attraction_range").then_some((r, k))
        })
        .collect();
    names
        .par_iter()
        .map(|(reading, k)| {
            let interval = profile_interval(model, fit, *k, noise, chi2_quantile(level));
            ((*reading).clone(), interval)
        })
        .collect()
}

/// The profile interval of parameter `k` of `fit`.
fn profile_interval(
    model: &dyn ExperimentModel,
    fit: &CandidateFit,
    k: usize,
    noise: Noise,
    threshold: f64,
) -> [f64; 2] {
    let param = &fit.params[k];
    let sigma = noise.sigma.max(1e-300);
    let tau = noise.tau.max(1.0);
    let full = |v: &[f64]| scaled_residual(model, &fit.set, v, sigma);
    let rss0: f64 = full(&fit.values).iter().map(|x| x * x).sum();
    let others: Vec<Param> = fit
        .params
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != k)
        .map(|(_, p)| p.clone())
        .collect();
    // χ² at θ, the other parameters refitted from `start`; returns (χ², their values)
    let chi2 = |theta: f64, start: &[f64]| -> (f64, Vec<f64>) {
        let with = |v: &[f64]| -> Vec<f64> {
            let mut all = v.to_vec();
            all.insert(k, theta);
            all
        };
        let r = levenberg_marquardt(&others, start, |v| full(&with(v)), 60);
        let rss: f64 = full(&with(&r.values)).iter().map(|x| x * x).sum();
        (((rss - rss0) / tau).max(0.0), r.values)
    };
    let start: Vec<f64> = fit
        .values
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != k)
        .map(|(_, v)| *v)
        .collect();
    let theta = fit.values[k];
    // internal coordinate: ln θ for a log parameter
    let log = param.log;
    let to_u = |x: f64| if log { x.max(1e-300).ln() } else { x };
    let to_theta = |u: f64| if log { u.exp() } else { u };
    let u0 = to_u(theta);
    // first step: the Fisher estimate of the half-width, inflated for correlation
    let fisher = 1.645 * fit.sigmas[k] * tau.sqrt();
    let first = if param.log {
        (fisher / theta.abs().max(1e-300)).clamp(1e-3, 2.0)
    } else {
        fisher.max(param.scale * 1e-3)
    };
    let side = |direction: f64| -> f64 {
        let bound = if direction > 0.0 {
            to_u(param.upper)
        } else {
            to_u(param.lower.max(if param.log { 1e-300 } else { f64::MIN }))
        };
        let mut warm = start.clone();
        let (mut inside, mut step) = (u0, first);
        // expand until χ² passes the threshold or the bound is reached
        let mut outside = None;
        for _ in 0..12 {
            let u = u0 + direction * step;
            let at_bound = (u - bound) * direction >= 0.0;
            let u = if at_bound { bound } else { u };
            let (c, v) = chi2(to_theta(u), &warm);
            if c >= threshold {
                outside = Some((u, c));
                break;
            }
            inside = u;
            warm = v;
            if at_bound {
                return u;
            }
            step *= 2.0;
        }
        let Some((mut out, _)) = outside else {
            return inside;
        };
        // bisection between the last point inside and the first outside
        for _ in 0..10 {
            let mid = 0.5 * (inside + out);
            let (c, v) = chi2(to_theta(mid), &warm);
            if c >= threshold {
                out = mid;
            } else {
                inside = mid;
                warm = v;
            }
        }
        0.5 * (inside + out)
    };
    let (lo, hi) = (to_theta(side(-1.0)), to_theta(side(1.0)));
    [lo.min(theta), hi.max(theta)]
}

/// Resamples of the input channel behind [`input_spread`].
pub const INPUT_RESAMPLES: usize = 24;

/// The spread (one sigma) of the nonlinear parameters of `fit` over input channels (the
/// measured depth or load) resampled by a circular block bootstrap of their noise about the
/// model's smooth reading of them (blocks of twice the noise's correlation time, at least 8
/// samples; Politis & Romano 1992), each refitted: what the input's noise leaves uncertain
/// through the ramp, the drift or the load the model reads from it, which the fit's
/// likelihood of the output channel does not see. Empty where the model has no measured
/// input. Deterministic: the resamples are seeded by their index.
pub fn input_spread(model: &dyn ExperimentModel, fit: &CandidateFit) -> Readings {
    use rayon::prelude::*;
    let Some((measured, smooth)) = model.input() else {
        return Readings::new();
    };
    let noise: Vec<f64> = measured.iter().zip(smooth).map(|(a, b)| a - b).collect();
    let n = noise.len();
    if n < 16 {
        return Readings::new();
    }
    let block = ((2.0 * crate::stats::integrated_time(&noise)).ceil() as usize).clamp(8, n);
    let refits: Vec<Vec<f64>> = (0..INPUT_RESAMPLES)
        .into_par_iter()
        .filter_map(|r| {
            let mut rng = crate::synth::Rng::new(0xB00 + r as u64);
            let mut input = Vec::with_capacity(n);
            while input.len() < n {
                let start = (rng.uniform() * n as f64) as usize % n;
                for j in 0..block {
                    let i = input.len();
                    if i == n {
                        break;
                    }
                    input.push(smooth[i] + noise[(start + j) % n]);
                }
            }
            let again = model.with_input(&input)?;
            let scale = fit.rms(again.weights()).max(1e-300);
            let residual = |v: &[f64]| scaled_residual(again.as_ref(), &fit.set, v, scale);
            Some(levenberg_marquardt(&fit.params, &fit.values, residual, 30).values)
        })
        .collect();
    if refits.len() < 2 {
        return Readings::new();
    }
    fit.params
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let values: Vec<f64> = refits.iter().map(|v| v[j]).collect();
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            let var =
                values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (values.len() - 1) as f64;
            (p.name.to_string(), var.sqrt())
        })
        .collect()
}
