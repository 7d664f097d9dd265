//! Detection limits: the smallest strength of each mechanism that this recording, with its
//! measured noise level σ and correlation time τ, would let the diagnosis name.
//!
//! A mechanism `m` of strength s changes the prediction by g(s). Of g, the part that the
//! model without `m` (its nonlinear parameters and every instrument term) cannot absorb is
//! g⊥; adding `m` lowers the criterion by Δχ² = Σ w g⊥² / (σ² τ) (the residual sum of
//! squares over the effective samples) and costs k ln n_eff for its k parameters. g⊥ is
//! found first with the model linearised at its fitted values (a fast scan over decades),
//! then by refitting the model to the prediction with `m` added (a degeneracy that only the
//! nonlinear model shows, a piezo hysteresis bending onto a residual depth, raises the
//! limit). The limit is the smallest s with
//! Δχ² ≥ [`MIN_EVIDENCE`] + k ln n_eff whose largest change of the prediction is at least
//! [`MIN_EFFECT`] σ: the two tests the selection applies. A feature read at one place of the
//! recording has a floor of its own, [`MIN_FEATURE_SIGMA`] times the noise that blurs it (a
//! residual depth against the depth sensor's noise, a pull-off against the force noise),
//! whatever the fit's averaging. Below the limit, a mechanism is reported as "not detected,
//! limit X" and never named.

use crate::diagnosis::{MIN_EFFECT, MIN_EVIDENCE};
use crate::fit::{levenberg_marquardt, Param};
use crate::model::{CandidateFit, ExperimentModel, Mechanism};
use std::f64::consts::PI;

/// How many noise levels a single feature (a residual depth, a pull-off) must measure.
pub const MIN_FEATURE_SIGMA: f64 = 3.0;

/// How the strength of a mechanism is stated.
#[derive(Clone, Copy, Debug)]
pub struct Strength {
    /// The reported parameter (vocabulary name).
    pub name: &'static str,
    /// Search range of the strength s (SI; the compliance 1/k for `machine_compliance`).
    pub range: (f64, f64),
    /// The parameter is reported as 1/s (a tangential stiffness: the stiffest holder whose
    /// compliance shows).
    pub inverse: bool,
}

/// The strength each mechanism's detection limit is stated in.
pub fn strength(m: Mechanism) -> Strength {
    let (name, range, inverse) = match m {
        Mechanism::Adhesion => ("work_of_adhesion", (1e-6, 100.0), false),
        Mechanism::Plasticity => ("residual_depth", (1e-13, 1e-4), false),
        Mechanism::MachineCompliance => ("tangential_stiffness", (1e-12, 1.0), true),
        Mechanism::ViscousFriction => ("viscous_coefficient", (1e-8, 1e3), false),
        Mechanism::ThirdBody => ("friction_change", (1e-6, 2.0), false),
    };
    Strength {
        name,
        range,
        inverse,
    }
}

/// The strength of `m` in a fit that contains it: (s, its one-sigma uncertainty before the
/// correlation inflation, where known).
pub fn fitted_strength(m: Mechanism, fit: &CandidateFit) -> Option<(f64, Option<f64>)> {
    match m {
        Mechanism::Adhesion => Some((
            fit.value("work_of_adhesion")?,
            fit.sigma("work_of_adhesion"),
        )),
        Mechanism::Plasticity => Some((fit.value("residual_depth")?, fit.sigma("residual_depth"))),
        Mechanism::MachineCompliance => {
            let k = fit.value("tangential_stiffness")?;
            Some((
                1.0 / k,
                fit.sigma("tangential_stiffness").map(|s| s / (k * k)),
            ))
        }
        Mechanism::ViscousFriction => Some((
            fit.value("viscous_coefficient")?,
            fit.sigma("viscous_coefficient"),
        )),
        Mechanism::ThirdBody => Some((
            (fit.values[0] - fit.value("steady_friction")?).abs(),
            fit.sigma("steady_friction"),
        )),
    }
}

/// Set the parameter `name` of `params` in `values`, if it is there.
pub fn set(params: &[Param], values: &mut [f64], name: &str, value: f64) {
    if let Some(k) = params.iter().position(|p| p.name == name) {
        values[k] = value.clamp(params[k].lower, params[k].upper);
    }
}

/// Plasticity of residual depth s after a test whose deepest point is `deepest` (m) on a
/// contact of effective modulus `e_star` (Pa) and radius `radius` (m): the yield pressure
/// that leaves s by Thornton–Ning's unloading, p_y = p_H (1 − s/δ_max) with p_H the Hertz mean
/// pressure at δ_max, and the residual depth s.
pub fn plastic_probe(
    params: &[Param],
    values: &mut [f64],
    s: f64,
    deepest: f64,
    e_star: f64,
    radius: f64,
) {
    let d = deepest.max(1e-15);
    let hertz_mean = 4.0 * e_star / (3.0 * PI) * (d / radius.max(1e-300)).sqrt();
    let s = s.min(0.999 * d);
    set(params, values, "yield_pressure", hertz_mean * (1.0 - s / d));
    set(params, values, "residual_depth", s);
}

/// What a detection limit is measured against: the noise and the selection's thresholds.
#[derive(Clone, Copy, Debug)]
pub struct Noise {
    /// Noise level (channel units).
    pub sigma: f64,
    /// Integrated correlation time (samples).
    pub tau: f64,
    /// Effective independent samples.
    pub n_eff: f64,
}

/// A detection limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// The model offers no probe of the mechanism.
    NoProbe,
    /// No strength in the search range would be detected.
    Undetectable,
    /// The smallest detectable strength s (SI; see [`strength`]).
    At(f64),
}

/// The detection limit of `m` beside the mechanisms of `reference` (a fit without `m`).
pub fn detection_limit(
    model: &dyn ExperimentModel,
    reference: &CandidateFit,
    m: Mechanism,
    noise: Noise,
) -> Limit {
    match search(model, reference, m, noise) {
        Some(s) => Limit::At(s.max(model.limit_floor(m, noise.sigma))),
        None if probe_exists(model, reference, m) => Limit::Undetectable,
        None => Limit::NoProbe,
    }
}

fn probe_set(
    model: &dyn ExperimentModel,
    reference: &CandidateFit,
    m: Mechanism,
) -> Vec<Mechanism> {
    model
        .library()
        .iter()
        .copied()
        .filter(|x| *x == m || reference.set.contains(x))
        .collect()
}

fn probe_exists(model: &dyn ExperimentModel, reference: &CandidateFit, m: Mechanism) -> bool {
    let set = probe_set(model, reference, m);
    let mut values: Vec<f64> = model.params(&set).iter().map(|p| p.initial).collect();
    model.probe(m, strength(m).range.1, &set, &mut values)
}

/// The smallest detectable strength of `m` in its search range, if any: first with the
/// reference linearised ([`Probe::linear_test`]), a log scan then bisection; then from that
/// strength up, with the reference refitted ([`Probe::refitted_test`]), which absorbs at
/// least as much.
fn search(
    model: &dyn ExperimentModel,
    reference: &CandidateFit,
    m: Mechanism,
    noise: Noise,
) -> Option<f64> {
    let probe = Probe::new(model, reference, m, noise);
    let (lo, hi) = strength(m).range;
    let linear = first_detectable_on_log_grid(lo, hi, 24, 12, |s| probe.linear_test(s))?;
    first_detectable_doubling(linear, hi, 6, |s| probe.refitted_test(s))
}

/// The first strength on a log grid of `steps` over [lo, hi] that `test` accepts, refined by
/// `bisections` in its cell.
fn first_detectable_on_log_grid(
    lo: f64,
    hi: f64,
    steps: usize,
    bisections: usize,
    test: impl Fn(f64) -> bool,
) -> Option<f64> {
    let at = |k: usize| (lo.ln() + (hi.ln() - lo.ln()) * k as f64 / steps as f64).exp();
    let first = (0..=steps).find(|&k| test(at(k)))?;
    if first == 0 {
        return Some(lo);
    }
    Some(bisect_log(at(first - 1), at(first), bisections, test))
}

/// The first strength from `start` up by factors of two (at most `hi`) that `test`
/// accepts, refined by `bisections` below it.
fn first_detectable_doubling(
    start: f64,
    hi: f64,
    bisections: usize,
    test: impl Fn(f64) -> bool,
) -> Option<f64> {
    let mut upper = start;
    let mut below = None;
    for _ in 0..30 {
        if upper > hi {
            return None;
        }
        if test(upper) {
            break;
        }
        below = Some(upper);
        upper *= 2.0;
    }
    Some(match below {
        None => upper,
        Some(a) => bisect_log(a, upper, bisections, test),
    })
}

/// Bisection in ln s between a rejected `a` and an accepted `b`: the accepted end.
fn bisect_log(mut a: f64, mut b: f64, bisections: usize, test: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..bisections {
        let mid = (a * b).sqrt();
        if test(mid) {
            b = mid
        } else {
            a = mid
        }
    }
    b
}

/// Mechanism `m` added at trial strengths to a reference fit without it.
struct Probe<'a> {
    model: &'a dyn ExperimentModel,
    reference: &'a CandidateFit,
    m: Mechanism,
    noise: Noise,
    set: Vec<Mechanism>,
    params: Vec<Param>,
    /// The reference's prediction.
    base: Vec<f64>,
    /// The reference linearised: what it absorbs.
    absorbed: Vec<Vec<f64>>,
    /// The criterion gain needed: [`MIN_EVIDENCE`] + k ln n_eff.
    threshold: f64,
}

impl<'a> Probe<'a> {
    fn new(
        model: &'a dyn ExperimentModel,
        reference: &'a CandidateFit,
        m: Mechanism,
        noise: Noise,
    ) -> Probe<'a> {
        let base = model.physics(&reference.set, &reference.values);
        let absorbed = absorbable(model, reference, &base);
        let set = probe_set(model, reference, m);
        let params = model.params(&set);
        let added = params.len().saturating_sub(reference.params.len());
        Probe {
            model,
            reference,
            m,
            noise: Noise {
                sigma: noise.sigma.max(1e-300),
                ..noise
            },
            threshold: MIN_EVIDENCE + added as f64 * noise.n_eff.max(2.0).ln(),
            set,
            params,
            base,
            absorbed,
        }
    }

    /// The prediction with `m` at strength s and the other parameters as fitted.
    fn prediction(&self, s: f64) -> Option<Vec<f64>> {
        let mut values: Vec<f64> = self
            .params
            .iter()
            .map(|p| {
                self.reference
                    .value(p.name)
                    .unwrap_or(p.neutral.unwrap_or(p.initial))
            })
            .collect();
        self.model
            .probe(self.m, s, &self.set, &mut values)
            .then(|| self.model.physics(&self.set, &values))
    }

    /// The largest change of the prediction, in noise levels.
    fn effect(&self, prediction: &[f64]) -> f64 {
        prediction
            .iter()
            .zip(&self.base)
            .zip(self.model.weights())
            .filter(|(_, wi)| **wi > 0.0)
            .fold(0.0f64, |a, ((x, y), _)| a.max((x - y).abs()))
            / self.noise.sigma
    }

    /// Both tests of the selection on what the reference leaves of `m` at strength s, the
    /// reference linearised.
    fn linear_test(&self, s: f64) -> bool {
        let Some(prediction) = self.prediction(s) else {
            return false;
        };
        let w = self.model.weights();
        let g: Vec<f64> = prediction
            .iter()
            .zip(&self.base)
            .map(|(a, b)| a - b)
            .collect();
        let unabsorbed = crate::stats::project_out(&self.absorbed, w, g);
        let scaled: Vec<f64> = unabsorbed.iter().map(|x| x / self.noise.sigma).collect();
        let chi2 = capped_chi2(&scaled, w) / self.noise.tau.max(1.0);
        chi2 >= self.threshold && self.effect(&prediction) >= MIN_EFFECT
    }

    /// The same tests with the reference refitted to the prediction with `m`.
    fn refitted_test(&self, s: f64) -> bool {
        let Some(target) = self.prediction(s) else {
            return false;
        };
        let (model, w, sigma) = (self.model, self.model.weights(), self.noise.sigma);
        let left = |v: &[f64]| -> Vec<f64> {
            let y: Vec<f64> = target
                .iter()
                .zip(model.physics(&self.reference.set, v))
                .map(|(t, p)| t - p)
                .collect();
            model
                .data()
                .project_out(y)
                .iter()
                .zip(w)
                .map(|(x, wi)| x * wi.sqrt() / sigma)
                .collect()
        };
        let fit = levenberg_marquardt(&self.reference.params, &self.reference.values, left, 30);
        let chi2 = capped_chi2(&left(&fit.values), &vec![1.0; w.len()]) / self.noise.tau.max(1.0);
        chi2 >= self.threshold && self.effect(&target) >= MIN_EFFECT
    }
}

/// The largest contribution one sample makes to a limit's χ², in noise levels: a
/// discontinuity (an AFM snap-off) moved by one sample changes that sample by the jump, and
/// the timing of a jump is the sampling's, not a mechanism's signature.
pub const SAMPLE_CAP: f64 = 3.0;

/// Σ w min(x², cap²) of residuals `x` in noise levels.
fn capped_chi2(x: &[f64], w: &[f64]) -> f64 {
    x.iter()
        .zip(w)
        .map(|(v, wi)| wi * (v * v).min(SAMPLE_CAP * SAMPLE_CAP))
        .sum()
}

/// An orthonormal basis (under the weights) of what the reference model can absorb: its
/// instrument terms and its nonlinear parameters linearised at the fitted values.
fn absorbable(
    model: &dyn ExperimentModel,
    reference: &CandidateFit,
    base: &[f64],
) -> Vec<Vec<f64>> {
    let mut columns: Vec<Vec<f64>> = model.regressors().to_vec();
    for (k, p) in reference.params.iter().enumerate() {
        let v = reference.values[k];
        let h = if p.log {
            v.abs().max(1e-300) * 1e-5
        } else {
            p.scale * 1e-3
        };
        let mut values = reference.values.clone();
        values[k] = if v + h <= p.upper { v + h } else { v - h };
        let step = values[k] - v;
        let moved = model.physics(&reference.set, &values);
        columns.push(
            moved
                .iter()
                .zip(base)
                .map(|(a, b)| (a - b) / step)
                .collect(),
        );
    }
    crate::stats::orthonormal_basis(&columns, model.weights())
}
