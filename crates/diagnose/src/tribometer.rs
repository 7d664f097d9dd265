//! Ball-on-flat reciprocating friction: the [`SlidingFriction`] law driven by the recorded
//! stage position under the recorded normal load.
//!
//! Instrument model: the normal-load channel is replaced by its smooth part ([`load_model`]:
//! a function of position for a tilted or wavy sample, plus mean, drift, stroke harmonics
//! and the strongest other periodic term in time for load runout), which removes its noise
//! and hum; the friction channel = law + offset + offset drift × t + crosstalk × load +
//! mains hum at 50 and 60 Hz with two harmonics each (sine and cosine), all linear.

use crate::case::{Case, Experiment};
use crate::fit::Param;
use crate::model::{readings_by_name, CandidateFit, ExperimentModel, Fitted, Mechanism, Readings};
use crate::samples::Samples;
use std::f64::consts::PI;
use tribodem_contact_laws::{SlidingFriction, SlidingState};

/// A tribometer recording ready to fit.
pub struct TribometerModel {
    data: Fitted,
    load: Vec<f64>,
    /// Frequency of a load runout found apart from the stroke's (Hz; 0: none).
    pub runout_frequency: f64,
    /// The load channel as recorded (N).
    measured_load: Vec<f64>,
    /// Per sample, the friction variance the fitted load's noise leaves (N²).
    load_variance: Vec<f64>,
    /// What the model was built from, to build it again with another load channel.
    source: (Case, Samples, Vec<usize>),
    /// Stroke amplitude (m).
    pub amplitude: f64,
    /// Stroke frequency (Hz).
    pub frequency: f64,
    /// First guess of μ: mean |F| / N.
    mu_guess: f64,
    cycles: f64,
    /// Coefficient of variation of the sliding speed (0 for triangle motion).
    speed_spread: f64,
}

pub(crate) const LIBRARY: &[Mechanism] = &[
    Mechanism::MachineCompliance,
    Mechanism::ThirdBody,
    Mechanism::ViscousFriction,
];

fn hum(time: &[f64], hz: f64) -> [Vec<f64>; 2] {
    [
        time.iter().map(|t| (2.0 * PI * hz * t).sin()).collect(),
        time.iter().map(|t| (2.0 * PI * hz * t).cos()).collect(),
    ]
}

impl TribometerModel {
    /// Build from a case and its samples; `spikes` (of either force channel) get weight 0.
    pub fn new(case: &Case, samples: &Samples, spikes: &[usize]) -> TribometerModel {
        let Experiment::ReciprocatingFriction {
            amplitude,
            frequency,
            ..
        } = case.experiment
        else {
            unreachable!("a tribometer model is built for a friction case")
        };
        let time = samples.column("time_s").unwrap_or_default().to_vec();
        let position = samples.column("position_m").unwrap_or_default().to_vec();
        let normal = samples
            .column("normal_force_N")
            .unwrap_or_default()
            .to_vec();
        let friction = samples
            .column("friction_force_N")
            .unwrap_or_default()
            .to_vec();
        let n = time.len();
        let mut weights = vec![1.0; n];
        for &i in spikes {
            weights[i] = 0.0;
        }
        let (load, runout_frequency, leverage) =
            load_model(&time, &position, &normal, frequency, amplitude, &weights);
        let mut regressors = vec![vec![1.0; n], time.clone(), load.clone()];
        for hz in MAINS_HUM {
            regressors.extend(hum(&time, hz));
        }
        let mu_guess =
            friction.iter().map(|f| f.abs()).sum::<f64>() / load.iter().sum::<f64>().max(1e-300);
        let cycles = (time[n - 1] - time[0]) * frequency;
        let speeds: Vec<f64> = (1..n)
            .map(|i| ((position[i] - position[i - 1]) / (time[i] - time[i - 1])).abs())
            .collect();
        let mean = speeds.iter().sum::<f64>() / speeds.len().max(1) as f64;
        let var =
            speeds.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / speeds.len().max(1) as f64;
        let speed_spread = var.sqrt() / mean.max(1e-300);
        // the fitted load's error at a sample has the variance σ_N² h_ii (h: leverage), and
        // enters the friction as μ times it
        let load_noise2 = normal
            .iter()
            .zip(&load)
            .zip(&weights)
            .map(|((a, b), w)| w * (a - b) * (a - b))
            .sum::<f64>()
            / weights.iter().sum::<f64>().max(1.0);
        let mu2 = mu_guess.clamp(0.0, 5.0).powi(2);
        let load_variance = leverage.iter().map(|h| mu2 * load_noise2 * h).collect();
        TribometerModel {
            data: Fitted {
                time,
                axis: position,
                observed: friction,
                weights,
                regressors,
                ..Default::default()
            },
            load,
            runout_frequency,
            measured_load: normal,
            load_variance,
            source: (case.clone(), samples.clone(), spikes.to_vec()),
            amplitude,
            frequency,
            mu_guess,
            cycles,
            speed_spread,
        }
    }

    fn law(&self, set: &[Mechanism], params: &[Param], v: &[f64]) -> SlidingFriction {
        let get = |name: &str| params.iter().position(|p| p.name == name).map(|k| v[k]);
        SlidingFriction {
            friction_coefficient: v[0],
            viscous_coefficient: if set.contains(&Mechanism::ViscousFriction) {
                get("viscous_coefficient").unwrap_or(0.0)
            } else {
                0.0
            },
            third_body: if set.contains(&Mechanism::ThirdBody) {
                Some((
                    get("steady_friction").unwrap_or(v[0]),
                    get("decay_cycles").unwrap_or(1.0),
                ))
            } else {
                None
            },
            tangential_stiffness: if set.contains(&Mechanism::MachineCompliance) {
                get("tangential_stiffness")
            } else {
                None
            },
        }
    }

    /// Friction force (N) at every sample.
    fn forces(&self, set: &[Mechanism], v: &[f64]) -> Vec<f64> {
        let params = self.params(set);
        let law = self.law(set, &params, v);
        let cycle = 4.0 * self.amplitude;
        let n = self.data.time.len();
        let mut out = Vec::with_capacity(n);
        // the test starts from rest: the holder's spring unloaded
        let mut state = SlidingState::default();
        out.push(state.force);
        for i in 1..n {
            let dx = self.data.axis[i] - self.data.axis[i - 1];
            let dt = self.data.time[i] - self.data.time[i - 1];
            out.push(law.step(&mut state, dx, dt, self.load[i], cycle));
        }
        out
    }
}

/// Mains hum frequencies fitted on the friction channel: 50 and 60 Hz and two harmonics (Hz).
const MAINS_HUM: [f64; 6] = [50.0, 100.0, 150.0, 60.0, 120.0, 180.0];

/// Bins of the stroke over which the load may vary with position.
const LOAD_BINS: usize = 48;

/// The normal load as the sample presents it to the ball, its noise removed: a
/// piecewise-linear function of position over [`LOAD_BINS`] bins of the stroke (a tilted or
/// wavy sample), plus mean, drift and three stroke harmonics in time (runout at the stroke
/// frequency, a load that differs between strokes), plus the strongest other periodic term
/// in time when it stands out of the spectrum (a spindle's runout): (load, its frequency or
/// 0, the leverage of each sample in that fit).
fn load_model(
    time: &[f64],
    position: &[f64],
    normal: &[f64],
    frequency: f64,
    amplitude: f64,
    w: &[f64],
) -> (Vec<f64>, f64, Vec<f64>) {
    let n = time.len();
    let mut cols = vec![vec![1.0; n], time.to_vec()];
    for h in 1..=3 {
        cols.extend(hum(time, h as f64 * frequency));
    }
    let mut hats = vec![vec![0.0; n]; LOAD_BINS + 1];
    for (i, x) in position.iter().enumerate() {
        let u = ((x / amplitude.max(1e-300) + 1.0) * 0.5).clamp(0.0, 1.0) * LOAD_BINS as f64;
        let j = (u as usize).min(LOAD_BINS - 1);
        let frac = u - j as f64;
        hats[j][i] = 1.0 - frac;
        hats[j + 1][i] = frac;
    }
    cols.extend(hats);
    let smooth = |cols: &[Vec<f64>]| -> (Vec<f64>, Vec<f64>) {
        let basis = crate::stats::orthonormal_basis(cols, w);
        let mut fit = vec![0.0; n];
        let mut leverage = vec![0.0; n];
        for q in &basis {
            let c: f64 = q
                .iter()
                .zip(normal)
                .zip(w)
                .map(|((a, b), wi)| wi * a * b)
                .sum();
            fit.iter_mut().zip(q).for_each(|(f, a)| *f += c * a);
            leverage.iter_mut().zip(q).for_each(|(h, a)| *h += a * a);
        }
        (fit, leverage)
    };
    let first = smooth(&cols);
    let residual: Vec<f64> = normal.iter().zip(&first.0).map(|(a, b)| a - b).collect();
    match runout_peak(time, &residual, w, frequency) {
        Some(hz) => {
            cols.extend(hum(time, hz));
            let (fit, leverage) = smooth(&cols);
            (fit, hz, leverage)
        }
        None => (first.0, 0.0, first.1),
    }
}

/// The frequency of the strongest periodic term in `residual` between a tenth of the stroke
/// frequency and twenty times it, if its power is at least [`RUNOUT_PEAK`] times the
/// spectrum's median (a periodogram of 8-sample block means on a grid of a quarter of the
/// record's frequency resolution, refined by a parabola through the peak).
fn runout_peak(time: &[f64], residual: &[f64], w: &[f64], frequency: f64) -> Option<f64> {
    const BLOCK: usize = 8;
    let blocks: Vec<(f64, f64)> = (0..residual.len() / BLOCK)
        .map(|b| {
            let range = b * BLOCK..(b + 1) * BLOCK;
            let weight: f64 = w[range.clone()].iter().sum();
            let mean = residual[range.clone()]
                .iter()
                .zip(&w[range.clone()])
                .map(|(r, wi)| r * wi)
                .sum::<f64>()
                / weight.max(1e-300);
            let t = time[range].iter().sum::<f64>() / BLOCK as f64;
            (t, if weight > 0.0 { mean } else { 0.0 })
        })
        .collect();
    if blocks.len() < 16 {
        return None;
    }
    let duration = blocks[blocks.len() - 1].0 - blocks[0].0;
    let nyquist = 0.5 * (blocks.len() - 1) as f64 / duration.max(1e-300);
    let (low, high) = (0.1 * frequency, (20.0 * frequency).min(0.8 * nyquist));
    let step = 0.25 / duration.max(1e-300);
    let grid: Vec<f64> = (0..)
        .map(|k| low + k as f64 * step)
        .take_while(|f| *f <= high)
        .collect();
    if grid.len() < 8 {
        return None;
    }
    let power: Vec<f64> = grid
        .iter()
        .map(|f| {
            let (mut s, mut c) = (0.0, 0.0);
            for (t, r) in &blocks {
                let phase = 2.0 * PI * f * t;
                s += r * phase.sin();
                c += r * phase.cos();
            }
            s * s + c * c
        })
        .collect();
    let k = (0..power.len()).max_by(|&a, &b| power[a].total_cmp(&power[b]))?;
    let mut sorted = power.clone();
    let median = crate::stats::median(&mut sorted);
    if power[k] < RUNOUT_PEAK * median.max(1e-300) {
        return None;
    }
    let refined = if k > 0 && k + 1 < power.len() {
        let (a, b, c) = (power[k - 1], power[k], power[k + 1]);
        let denom = a - 2.0 * b + c;
        let shift = if denom < 0.0 {
            0.5 * (a - c) / denom
        } else {
            0.0
        };
        grid[k] + shift.clamp(-0.5, 0.5) * step
    } else {
        grid[k]
    };
    Some(refined)
}

/// How many times the periodogram's median a runout's power must be to be fitted (a white
/// residual's power is exponential, so it exceeds 30× its median (e^{−30 ln 2} ≈ 1e-9) at one
/// of a few thousand frequencies with a chance of a few in a million).
const RUNOUT_PEAK: f64 = 30.0;

impl ExperimentModel for TribometerModel {
    fn channel(&self) -> &'static str {
        "friction_force_N"
    }
    fn axis(&self) -> &'static str {
        "position_m"
    }
    fn data(&self) -> &Fitted {
        &self.data
    }
    fn regressor_names(&self) -> Vec<&'static str> {
        vec![
            "friction_offset",
            "friction_offset_drift",
            "load_crosstalk",
            "hum_50hz_sin",
            "hum_50hz_cos",
            "hum_60hz_sin",
            "hum_60hz_cos",
        ]
    }
    fn library(&self) -> &'static [Mechanism] {
        // at one sliding speed (triangle motion) a rate-dependent friction is the same as a
        // larger Coulomb coefficient: it cannot be told apart, so it is not a candidate
        if self.speed_spread < 0.05 {
            &LIBRARY[..2]
        } else {
            LIBRARY
        }
    }

    fn params(&self, set: &[Mechanism]) -> Vec<Param> {
        let mu = self.mu_guess.clamp(0.01, 2.0);
        let mut p = vec![Param {
            name: "friction_coefficient",
            initial: mu,
            lower: 0.0,
            upper: 5.0,
            log: false,
            scale: 0.01,
            neutral: None,
        }];
        if set.contains(&Mechanism::MachineCompliance) {
            // a reversal over a tenth of the stroke
            let load = self.load.iter().sum::<f64>() / self.load.len() as f64;
            let k = 2.0 * mu * load / (0.1 * self.amplitude);
            p.push(Param {
                name: "tangential_stiffness",
                initial: k,
                lower: 1.0,
                upper: 1e12,
                log: true,
                scale: 1.0,
                neutral: Some(1e12),
            });
        }
        if set.contains(&Mechanism::ViscousFriction) {
            let vmax = 2.0 * PI * self.frequency * self.amplitude;
            p.push(Param {
                name: "viscous_coefficient",
                initial: 0.05 * mu / vmax,
                lower: -10.0 * mu / vmax,
                upper: 1e4,
                log: false,
                scale: 0.01 * mu / vmax,
                neutral: Some(0.0),
            });
        }
        if set.contains(&Mechanism::ThirdBody) {
            p.push(Param {
                name: "steady_friction",
                initial: mu,
                lower: 0.0,
                upper: 5.0,
                log: false,
                scale: 0.01,
                neutral: None,
            });
            p.push(Param {
                name: "decay_cycles",
                initial: (self.cycles / 4.0).max(0.5),
                lower: 0.05,
                upper: 100.0 * self.cycles,
                log: true,
                scale: 1.0,
                neutral: None,
            });
        }
        p
    }

    fn starts(&self, set: &[Mechanism], params: &[Param]) -> Vec<Vec<f64>> {
        let base: Vec<f64> = params.iter().map(|p| p.initial).collect();
        let mut starts = vec![base.clone()];
        if let Some(j) = params.iter().position(|p| p.name == "tangential_stiffness") {
            for f in [0.1, 10.0] {
                let mut s = base.clone();
                s[j] *= f;
                starts.push(s);
            }
        }
        if set.contains(&Mechanism::ThirdBody) {
            let j = params
                .iter()
                .position(|p| p.name == "decay_cycles")
                .unwrap_or(0);
            for f in [0.1, 1.0] {
                let mut s = base.clone();
                s[j] = (self.cycles * f).max(0.5);
                starts.push(s);
            }
        }
        starts
    }

    fn physics(&self, set: &[Mechanism], values: &[f64]) -> Vec<f64> {
        self.forces(set, values)
    }

    fn phases(&self, _set: &[Mechanism], _values: &[f64]) -> Vec<&'static str> {
        self.data
            .axis
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let next = self.data.axis.get(i + 1).copied().unwrap_or(*x);
                let prev = if i > 0 { self.data.axis[i - 1] } else { *x };
                let v = next - prev;
                if x.abs() > 0.9 * self.amplitude {
                    "reversal"
                } else if v >= 0.0 {
                    "forward stroke"
                } else {
                    "backward stroke"
                }
            })
            .collect()
    }

    fn baseline_readings(&self, _params: &[Param], values: &[f64]) -> Readings {
        [("friction_coefficient".to_string(), values[0])]
            .into_iter()
            .collect()
    }

    fn probe(&self, m: Mechanism, s: f64, set: &[Mechanism], values: &mut [f64]) -> bool {
        let params = self.params(set);
        match m {
            Mechanism::MachineCompliance => {
                crate::limits::set(&params, values, "tangential_stiffness", 1.0 / s)
            }
            Mechanism::ViscousFriction => {
                crate::limits::set(&params, values, "viscous_coefficient", s)
            }
            Mechanism::ThirdBody => {
                let initial = values[0];
                crate::limits::set(&params, values, "steady_friction", initial - s);
                crate::limits::set(
                    &params,
                    values,
                    "decay_cycles",
                    (self.cycles / 4.0).max(0.5),
                );
            }
            _ => return false,
        }
        true
    }

    fn with_input(&self, input: &[f64]) -> Option<Box<dyn ExperimentModel>> {
        let (case, samples, spikes) = &self.source;
        let resampled = samples.with_column("normal_force_N", input)?;
        Some(Box::new(TribometerModel::new(case, &resampled, spikes)))
    }

    fn input(&self) -> Option<(&[f64], &[f64])> {
        Some((&self.measured_load, &self.load))
    }

    fn input_variance(&self) -> Option<&[f64]> {
        Some(&self.load_variance)
    }

    fn mechanism_readings(&self, _set: &[Mechanism], fit: &CandidateFit) -> (Readings, Readings) {
        let (mut values, mut sigmas) = readings_by_name(
            fit,
            &[
                "tangential_stiffness",
                "viscous_coefficient",
                "steady_friction",
                "decay_cycles",
            ],
        );
        if fit.set.contains(&Mechanism::ThirdBody) {
            values.insert("initial_friction".into(), fit.values[0]);
            sigmas.insert("initial_friction".into(), fit.sigmas[0]);
        }
        (values, sigmas)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_wavy_sample_and_a_spindle_runout_are_taken_out_of_the_load() {
        // a 5 Hz stroke of ±0.5 mm sampled at 5 kHz for 20 cycles under 10 N: 3 % tilt over
        // the half stroke, 2 % waviness of 0.7 mm wavelength, 2 % runout at 7.3 Hz, and
        // 0.3 N of white noise (a splitmix64 stream)
        let (fs, f, a, load) = (5000.0, 5.0, 5e-4, 10.0);
        let n = (20.0 / f * fs) as usize;
        let time: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
        let position: Vec<f64> = time.iter().map(|t| a * (2.0 * PI * f * t).sin()).collect();
        let truth: Vec<f64> = time
            .iter()
            .zip(&position)
            .map(|(t, x)| {
                load * (1.0
                    + 0.03 * x / a
                    + 0.02 * (2.0 * PI * x / 7e-4).sin()
                    + 0.02 * (2.0 * PI * 7.3 * t + 0.4).sin())
            })
            .collect();
        let mut rng = crate::synth::Rng::new(3);
        let measured: Vec<f64> = truth.iter().map(|v| v + 0.3 * rng.normal()).collect();
        let (fitted, hz, _) = load_model(&time, &position, &measured, f, a, &vec![1.0; n]);
        assert!((hz - 7.3).abs() < 0.02, "runout found at {hz} Hz");
        let rms = (fitted
            .iter()
            .zip(&truth)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            / n as f64)
            .sqrt();
        // 60 terms fitted to 20,000 samples of 0.3 N noise leave about 0.3 √(60/20000)
        assert!(rms < 0.03, "load recovered to {rms} N");
    }

    #[test]
    fn no_runout_is_invented_in_white_noise() {
        let (fs, f) = (5000.0, 4.0);
        let n = 30_000;
        let time: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
        let mut rng = crate::synth::Rng::new(5);
        let noise: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        assert_eq!(runout_peak(&time, &noise, &vec![1.0; n], f), None);
    }
}
