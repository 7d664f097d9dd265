//! Ball-on-flat reciprocating friction: the [`SlidingFriction`] law driven by the recorded
//! stage position under the recorded normal load.
//!
//! Instrument model: the normal-load channel is replaced by its periodic part (mean, drift
//! and the first three stroke harmonics: load runout), which removes its noise and hum; the
//! friction channel = law + offset + offset drift × t + crosstalk × load + 50 Hz and 60 Hz
//! mains hum (sine and cosine), all linear.

use crate::case::{Case, Experiment};
use crate::fit::Param;
use crate::model::{readings_by_name, CandidateFit, ExperimentModel, Fitted, Mechanism, Readings};
use crate::samples::Samples;
use crate::stats::least_squares;
use std::f64::consts::PI;
use tribodem_contact_laws::{SlidingFriction, SlidingState};

/// A tribometer recording ready to fit.
pub struct TribometerModel {
    data: Fitted,
    load: Vec<f64>,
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
        let load = periodic_load(&time, &normal, frequency, &weights);
        let [s50, c50] = hum(&time, 50.0);
        let [s60, c60] = hum(&time, 60.0);
        let regressors = vec![vec![1.0; n], time.clone(), load.clone(), s50, c50, s60, c60];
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
        TribometerModel {
            data: Fitted {
                time,
                axis: position,
                observed: friction,
                weights,
                regressors,
            },
            load,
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

/// The periodic part of the load channel: mean, drift, three stroke harmonics.
fn periodic_load(time: &[f64], normal: &[f64], frequency: f64, w: &[f64]) -> Vec<f64> {
    let n = time.len();
    let mut cols = vec![vec![1.0; n], time.to_vec()];
    for h in 1..=3 {
        let [s, c] = hum(time, h as f64 * frequency);
        cols.push(s);
        cols.push(c);
    }
    let beta = least_squares(&cols, normal, w);
    (0..n)
        .map(|i| cols.iter().zip(&beta).map(|(c, b)| c[i] * b).sum())
        .collect()
}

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

    fn mechanism_readings(&self, _set: &[Mechanism], fit: &CandidateFit) -> (Readings, Readings) {
        let (mut values, sigmas) = readings_by_name(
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
        }
        (values, sigmas)
    }
}
