//! What every experiment model offers the diagnosis, and the fit of one candidate (a set of
//! mechanisms added to the calibrated baseline).

use crate::fit::{golden_refine, levenberg_marquardt, nelder_mead, Param};
use crate::stats::least_squares;
use serde::Serialize;
use std::collections::BTreeMap;

/// A physical mechanism the baseline may lack (the vocabulary of `cases/README.md`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mechanism {
    /// DMT adhesion of the probe–sample contact (`work_of_adhesion`, J/m²).
    Adhesion,
    /// Elastic–perfectly-plastic yield (`yield_pressure` Pa, `residual_depth` m).
    Plasticity,
    /// A compliant holder: tangential spring (`tangential_stiffness`, N/m).
    MachineCompliance,
    /// Rate-dependent friction μ + c|v| (`viscous_coefficient`, per m/s).
    ViscousFriction,
    /// Friction evolving with the third body (`steady_friction`, `decay_cycles`).
    ThirdBody,
}

impl Mechanism {
    /// Every mechanism of the vocabulary.
    pub const ALL: [Mechanism; 5] = [
        Mechanism::Adhesion,
        Mechanism::Plasticity,
        Mechanism::MachineCompliance,
        Mechanism::ViscousFriction,
        Mechanism::ThirdBody,
    ];

    /// The mechanism of a vocabulary name.
    pub fn from_name(name: &str) -> Option<Mechanism> {
        Mechanism::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Vocabulary name.
    pub fn name(self) -> &'static str {
        match self {
            Mechanism::Adhesion => "adhesion",
            Mechanism::Plasticity => "plasticity",
            Mechanism::MachineCompliance => "machine_compliance",
            Mechanism::ViscousFriction => "viscous_friction",
            Mechanism::ThirdBody => "third_body",
        }
    }
}

/// Named parameter values (SI), by name.
pub type Readings = BTreeMap<String, f64>;

/// The samples a model is fitted to.
#[derive(Clone, Debug, Default)]
pub struct Fitted {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// The axis column (z, depth or position, m).
    pub axis: Vec<f64>,
    /// The channel the model predicts.
    pub observed: Vec<f64>,
    /// Weight per sample (0: a spike, kept in the data but out of the fit).
    pub weights: Vec<f64>,
    /// Instrument terms that enter linearly, one column each.
    pub regressors: Vec<Vec<f64>>,
    /// An orthonormal basis of the regressors under the weights, made on first use.
    pub basis: std::sync::OnceLock<Vec<Vec<f64>>>,
}

impl Fitted {
    /// The regressors' orthonormal basis under the weights (modified Gram–Schmidt, twice;
    /// a column that adds less than 1e-9 of its own norm is dropped as dependent).
    pub fn basis(&self) -> &[Vec<f64>] {
        self.basis
            .get_or_init(|| crate::stats::orthonormal_basis(&self.regressors, &self.weights))
    }

    /// `y` less its weighted least-squares fit by the regressors: O(m n), for the fits'
    /// inner loop.
    pub fn project_out(&self, y: Vec<f64>) -> Vec<f64> {
        crate::stats::project_out(self.basis(), &self.weights, y)
    }
}

/// One experiment (AFM force curve, indentation, tribometer) as the diagnosis sees it.
pub trait ExperimentModel: Sync {
    /// The column the models predict.
    fn channel(&self) -> &'static str;
    /// The column windows are measured along.
    fn axis(&self) -> &'static str;
    /// The samples the model is fitted to.
    fn data(&self) -> &Fitted;
    /// Observed values of the channel.
    fn observed(&self) -> &[f64] {
        &self.data().observed
    }
    /// Values of the axis column.
    fn axis_values(&self) -> &[f64] {
        &self.data().axis
    }
    /// What the baseline is, in a sentence's words ("Hertz baseline", "simulation").
    fn baseline_name(&self) -> &'static str {
        "baseline"
    }
    /// Sample times (s).
    fn time(&self) -> &[f64] {
        &self.data().time
    }
    /// Weight per sample (0: a spike, kept in the data but out of the fit).
    fn weights(&self) -> &[f64] {
        &self.data().weights
    }
    /// Instrument terms that enter linearly (offsets, drifts, hum, crosstalk), one column each.
    fn regressors(&self) -> &[Vec<f64>] {
        &self.data().regressors
    }
    /// Names of the instrument terms.
    fn regressor_names(&self) -> Vec<&'static str>;
    /// Mechanisms that can act in this experiment.
    fn library(&self) -> &'static [Mechanism];
    /// Nonlinear parameters of the baseline plus those of `set`.
    fn params(&self, set: &[Mechanism]) -> Vec<Param>;
    /// Starting points for the fit (SI values, one per parameter).
    fn starts(&self, set: &[Mechanism], params: &[Param]) -> Vec<Vec<f64>>;
    /// Parameters whose effect is a discontinuity, refined by a 1D search (indices).
    fn scanned(&self, _set: &[Mechanism], _params: &[Param]) -> Vec<usize> {
        Vec::new()
    }
    /// The physics part of the prediction (the instrument terms are added by the fit).
    fn physics(&self, set: &[Mechanism], values: &[f64]) -> Vec<f64>;
    /// Phase of each sample under the model (`approach`, `loading`, `stroke`, ...).
    fn phases(&self, set: &[Mechanism], values: &[f64]) -> Vec<&'static str>;
    /// The baseline's own calibrated parameters (`sample_youngs_modulus`, `friction_coefficient`).
    fn baseline_readings(&self, params: &[Param], values: &[f64]) -> Readings;
    /// The mechanism parameters in vocabulary names: (values, uncertainties).
    fn mechanism_readings(&self, set: &[Mechanism], fit: &CandidateFit) -> (Readings, Readings);
    /// Set the parameters of mechanism `m` in `values` (those of `params(set)`, `set`
    /// containing `m`, the other values fitted) so that `m` acts at strength `s` (see
    /// [`crate::limits::strength`]); false where this model offers no probe of `m`.
    fn probe(&self, _m: Mechanism, _s: f64, _set: &[Mechanism], _values: &mut [f64]) -> bool {
        false
    }
    /// Instrument terms measured outside the fits (a drift read from the depth channel, a
    /// sensor's noise), in SI units.
    fn instrument_readings(&self) -> Readings {
        Readings::new()
    }
    /// The smallest strength of `m` a single feature of the recording resolves whatever the
    /// fit's averaging (a residual depth against the depth noise, a pull-off against the
    /// noise `sigma` of the channel), in strength units (see [`crate::limits::strength`]).
    fn limit_floor(&self, _m: Mechanism, _sigma: f64) -> f64 {
        0.0
    }
    /// The model built again from the recording with its measured input channel (the depth
    /// of an indentation, the load of a friction test) replaced by `input`; None where the
    /// model has no measured input (an AFM curve's piezo travel is commanded).
    fn with_input(&self, _input: &[f64]) -> Option<Box<dyn ExperimentModel>> {
        None
    }
    /// The measured input channel and the model's smooth reading of it (the fitted ramp, the
    /// fitted load), whose difference is the input's noise.
    fn input(&self) -> Option<(&[f64], &[f64])> {
        None
    }
    /// Per sample, the variance of the prediction that the noise of the smoothed input
    /// leaves (channel units²), systematic over the cycles; None: negligible.
    fn input_variance(&self) -> Option<&[f64]> {
        None
    }
}

/// The fitted values and uncertainties of the parameters `names` that `fit` has.
pub fn readings_by_name(fit: &CandidateFit, names: &[&str]) -> (Readings, Readings) {
    let mut values = Readings::new();
    let mut sigmas = Readings::new();
    for name in names {
        if let (Some(v), Some(s)) = (fit.value(name), fit.sigma(name)) {
            values.insert(name.to_string(), v);
            sigmas.insert(name.to_string(), s);
        }
    }
    (values, sigmas)
}

/// Phase labels of a load–unload test from the contact flags: `labels` are (before contact,
/// in contact) on the way in (samples up to `turn`) and (in contact, after contact) on the
/// way out.
pub fn phase_labels(
    touching: &[bool],
    turn: usize,
    labels: [&'static str; 4],
) -> Vec<&'static str> {
    touching
        .iter()
        .enumerate()
        .map(|(i, &c)| match (i <= turn, c) {
            (true, false) => labels[0],
            (true, true) => labels[1],
            (false, true) => labels[2],
            (false, false) => labels[3],
        })
        .collect()
}

/// A fitted candidate.
#[derive(Clone, Debug)]
pub struct CandidateFit {
    /// Mechanisms added to the baseline.
    pub set: Vec<Mechanism>,
    /// Nonlinear parameters.
    pub params: Vec<Param>,
    /// Their fitted values (SI).
    pub values: Vec<f64>,
    /// Their one-sigma uncertainties (SI, for white noise; scale by √τ for correlated noise).
    pub sigmas: Vec<f64>,
    /// Instrument-term coefficients.
    pub linear: Vec<f64>,
    /// Prediction of the channel.
    pub prediction: Vec<f64>,
    /// Observed minus predicted.
    pub residual: Vec<f64>,
    /// Weighted residual sum of squares.
    pub rss: f64,
    /// Parameters in all (nonlinear + instrument).
    pub parameter_count: usize,
}

impl CandidateFit {
    /// A parameter value by name.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.params
            .iter()
            .position(|p| p.name == name)
            .map(|k| self.values[k])
    }
    /// A parameter uncertainty by name.
    pub fn sigma(&self, name: &str) -> Option<f64> {
        self.params
            .iter()
            .position(|p| p.name == name)
            .map(|k| self.sigmas[k])
    }
    /// Weighted RMS of the residual.
    pub fn rms(&self, weights: &[f64]) -> f64 {
        let wsum: f64 = weights.iter().sum();
        (self
            .residual
            .iter()
            .zip(weights)
            .map(|(r, w)| w * r * r)
            .sum::<f64>()
            / wsum.max(1e-300))
        .sqrt()
    }
}

/// Grid search of parameter `j` over a factor 3 either side of its value (log spacing),
/// then a golden-section refinement in the best cell.
fn scan(param: &Param, values: &mut [f64], j: usize, objective: &dyn Fn(&[f64]) -> f64) {
    let centre = values[j].max(param.lower).max(1e-300);
    let grid: Vec<f64> = (0..=48)
        .map(|k| centre * 9f64.powf(k as f64 / 48.0) / 3.0)
        .collect();
    let mut trial = values.to_vec();
    let mut best = (objective(values), values[j]);
    for &g in &grid {
        trial[j] = g.clamp(param.lower, param.upper);
        let f = objective(&trial);
        if f < best.0 {
            best = (f, trial[j]);
        }
    }
    values[j] = best.1;
    let step = 9f64.powf(1.0 / 48.0);
    golden_refine(
        values,
        j,
        (best.1 / step).max(param.lower),
        (best.1 * step).min(param.upper),
        param.log,
        objective,
    );
}

/// The weighted residual of `set` at `values` after projecting out the instrument terms,
/// divided by `scale` (a noise level) so that the fit works on numbers of order one.
pub(crate) fn scaled_residual(
    model: &dyn ExperimentModel,
    set: &[Mechanism],
    values: &[f64],
    scale: f64,
) -> Vec<f64> {
    let y: Vec<f64> = model
        .observed()
        .iter()
        .zip(model.physics(set, values))
        .map(|(o, p)| o - p)
        .collect();
    let r = model.data().project_out(y);
    r.iter()
        .zip(model.weights())
        .map(|(x, wi)| x * wi.sqrt() / scale)
        .collect()
}

/// Project the instrument terms out of `observed − physics`.
fn project(model: &dyn ExperimentModel, physics: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let y: Vec<f64> = model
        .observed()
        .iter()
        .zip(physics)
        .map(|(o, p)| o - p)
        .collect();
    let beta = least_squares(model.regressors(), &y, model.weights());
    let r = y
        .iter()
        .enumerate()
        .map(|(i, v)| {
            v - model
                .regressors()
                .iter()
                .zip(&beta)
                .map(|(c, b)| c[i] * b)
                .sum::<f64>()
        })
        .collect();
    (beta, r)
}

/// Fit the baseline plus `set` to the recording; `warm` are fits of smaller sets whose
/// values (matched by parameter name) are extra starting points, so that a larger set starts
/// where a nested one ended and fits at least as well.
pub fn fit_candidate(
    model: &dyn ExperimentModel,
    set: &[Mechanism],
    warm: &[&CandidateFit],
) -> CandidateFit {
    let params = model.params(set);
    let mut starts = model.starts(set, &params);
    for w in warm {
        // the added mechanism starts switched off (its neutral value), the rest where the
        // nested fit ended
        starts.push(
            params
                .iter()
                .map(|p| w.value(p.name).unwrap_or(p.neutral.unwrap_or(p.initial)))
                .collect(),
        );
        starts.push(
            params
                .iter()
                .map(|p| w.value(p.name).unwrap_or(p.initial))
                .collect(),
        );
    }
    let w = model.weights();
    let scale = {
        let (_, r) = project(model, &vec![0.0; w.len()]);
        crate::stats::robust_sigma(&r).max(1e-300)
    };
    let residual = |v: &[f64]| scaled_residual(model, set, v, scale);
    let objective = |v: &[f64]| residual(v).iter().map(|x| x * x).sum::<f64>();
    let mut best: Option<crate::fit::FitResult> = None;
    let scanned = model.scanned(set, &params);
    for start in starts {
        let mut values = start.clone();
        // a discontinuous parameter first: scan it, then let the others follow, three rounds
        for _ in 0..if scanned.is_empty() { 0 } else { 3 } {
            for &j in &scanned {
                scan(&params[j], &mut values, j, &objective);
            }
            values = levenberg_marquardt(&params, &values, residual, 40).values;
        }
        let fit = levenberg_marquardt(&params, &values, residual, 60);
        if std::env::var_os("TRIBODEM_DEBUG_FIT").is_some() {
            eprintln!(
                "{set:?} start {:.3?} -> {:.3?} rss {:.4e} it {}",
                start, fit.values, fit.rss, fit.iterations
            );
        }
        if best.as_ref().is_none_or(|b| fit.rss < b.rss) {
            best = Some(fit);
        }
    }
    if !scanned.is_empty() {
        // where the snap-off moves with the parameters the Jacobian is unreliable: polish the
        // best start without derivatives, then take the uncertainties from a last LM pass
        let b = best.take().expect("a model gives at least one start");
        // restarted once: a simplex collapsed in one direction starts afresh from its best point
        let polished = nelder_mead(&params, &b.values, objective, 150 * params.len());
        let polished = nelder_mead(&params, &polished, objective, 150 * params.len());
        let fit = levenberg_marquardt(&params, &polished, residual, 60);
        best = Some(if fit.rss <= b.rss { fit } else { b });
    }
    let fit = best.expect("a model gives at least one start");
    let physics = model.physics(set, &fit.values);
    let (linear, residual) = project(model, &physics);
    let prediction = model
        .observed()
        .iter()
        .zip(&residual)
        .map(|(o, r)| o - r)
        .collect();
    let rss = residual.iter().zip(w).map(|(r, wi)| wi * r * r).sum();
    // uncertainties of the scaled problem back to channel units
    let sigmas = fit.sigmas.clone();
    CandidateFit {
        set: set.to_vec(),
        parameter_count: params.len() + linear.len(),
        params,
        values: fit.values,
        sigmas,
        linear,
        prediction,
        residual,
        rss,
    }
}

/// Refit `fit`'s set by Levenberg–Marquardt from each of `others`' values (matched by name);
/// the best result, or `fit` itself when none is better.
pub fn refit_from(
    model: &dyn ExperimentModel,
    fit: &CandidateFit,
    others: &[&CandidateFit],
) -> CandidateFit {
    let set = &fit.set;
    let params = &fit.params;
    let w = model.weights();
    let scale = fit.rms(w).max(1e-300);
    let residual = |v: &[f64]| scaled_residual(model, set, v, scale);
    let mut best = fit.clone();
    for o in others {
        let start: Vec<f64> = params
            .iter()
            .zip(&fit.values)
            .map(|(p, v)| o.value(p.name).unwrap_or(*v))
            .collect();
        let r = levenberg_marquardt(params, &start, residual, 40);
        let physics = model.physics(set, &r.values);
        let (linear, res) = project(model, &physics);
        let rss: f64 = res.iter().zip(w).map(|(x, wi)| wi * x * x).sum();
        if rss < best.rss {
            best = CandidateFit {
                values: r.values,
                sigmas: r.sigmas,
                prediction: model
                    .observed()
                    .iter()
                    .zip(&res)
                    .map(|(o, x)| o - x)
                    .collect(),
                residual: res,
                rss,
                linear,
                ..fit.clone()
            };
        }
    }
    best
}
