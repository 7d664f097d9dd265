//! Displacement-controlled spherical indentation: the force of the [`SphereContact`] law at
//! the commanded depth.
//!
//! Instrument model: the depth sensor's noise is removed by fitting the commanded motion (a
//! continuous two-segment ramp in time, load then unload); the contact point (depth offset)
//! and the apex time of the ramp are fitted; the thermal drift of the depth signal (a constant rate v_d through the test,
//! as ISO 14577-1 corrects it: true depth = measured depth − v_d t) is measured from the
//! ramp, whose true loading and unloading speeds are equal: v_d = (s_load + s_unload)/2 of
//! the two fitted slopes. Measured force = contact force + offset + drift × t.
//!
//! Without a hold segment, a drift that the depth channel does not show (a controller that
//! follows the drifting sensor) moves the unloading curve as a residual depth does, and
//! cannot be told from it; the model assumes the depth channel shows the drift.

use crate::case::{Case, Experiment};
use crate::fit::Param;
use crate::model::{
    phase_labels, readings_by_name, CandidateFit, ExperimentModel, Fitted, Mechanism, Readings,
};
use crate::samples::Samples;
use crate::stats::least_squares;
use tribodem_contact_laws::{SphereContact, SphereHistory};

/// An indentation recording ready to fit.
pub struct IndentationModel {
    data: Fitted,
    commanded: Vec<f64>,
    turn: usize,
    /// Indenter radius (m).
    pub radius: f64,
    probe_compliance: f64,
    sample_poisson: f64,
    nominal_modulus: f64,
    max_depth: f64,
    /// (largest force, depth where the unloading force first falls to zero)
    guess: (f64, f64),
    /// Thermal drift rate of the depth signal, from the ramp's two slopes (m/s).
    pub depth_drift: f64,
    /// RMS of the depth signal about the fitted ramp: the depth sensor's noise (m).
    pub depth_noise: f64,
    ramp: Ramp,
    /// What the model was built from, to build it again with another depth channel.
    source: (Case, Samples, Vec<usize>),
}

/// The fitted ramp's apex and slopes, to move its apex in time.
#[derive(Clone, Copy, Debug)]
struct Ramp {
    /// Apex time (s).
    apex: f64,
    /// Loading and unloading slopes (m/s).
    up: f64,
    down: f64,
    /// Sample interval (s).
    sample_time: f64,
}

impl Ramp {
    fn kink(&self, x: f64) -> f64 {
        self.up * x.min(0.0) + self.down * x.max(0.0)
    }
    /// The change of the ramp at time t when its apex moves by `shift` (s) at the same depth.
    fn moved(&self, t: f64, shift: f64) -> f64 {
        self.kink(t - self.apex - shift) - self.kink(t - self.apex)
    }
}

pub(crate) const LIBRARY: &[Mechanism] = &[Mechanism::Adhesion, Mechanism::Plasticity];

/// The continuous two-segment ramp (load, unload) that best fits `depth(t)`, with its apex
/// time searched to a tenth of a sample around the sample `turn`: an apex placed a few
/// samples late would pass for a faster unloading. Returns the ramp and its (loading,
/// unloading) slopes (m/s) and its apex time (s).
fn commanded_motion(time: &[f64], depth: &[f64], turn: usize) -> (Vec<f64>, f64, f64, f64) {
    let n = time.len();
    let ramp = |t0: f64| -> (f64, Vec<f64>, f64, f64, f64) {
        let up: Vec<f64> = time.iter().map(|t| (t - t0).min(0.0)).collect();
        let down: Vec<f64> = time.iter().map(|t| (t - t0).max(0.0)).collect();
        let beta = least_squares(
            &[vec![1.0; n], up.clone(), down.clone()],
            depth,
            &vec![1.0; n],
        );
        let fit: Vec<f64> = (0..n)
            .map(|i| beta[0] + beta[1] * up[i] + beta[2] * down[i])
            .collect();
        let rss = fit.iter().zip(depth).map(|(f, d)| (f - d) * (f - d)).sum();
        (rss, fit, beta[1], beta[2], t0)
    };
    let dt = (time[n - 1] - time[0]) / (n - 1).max(1) as f64;
    let mut best = ramp(time[turn]);
    for k in -300..=300 {
        let candidate = ramp(time[turn] + k as f64 * 0.1 * dt);
        if candidate.0 < best.0 {
            best = candidate;
        }
    }
    (best.1, best.2, best.3, best.4)
}

impl IndentationModel {
    /// Build from a case and its samples; `spikes` get weight 0.
    pub fn new(case: &Case, samples: &Samples, spikes: &[usize]) -> IndentationModel {
        let Experiment::Indentation {
            indenter_radius,
            max_depth,
            ..
        } = case.experiment
        else {
            unreachable!("an indentation model is built for an indentation case")
        };
        let time = samples.column("time_s").unwrap_or_default().to_vec();
        let depth = samples.column("depth_m").unwrap_or_default().to_vec();
        let force = samples.column("force_N").unwrap_or_default().to_vec();
        let n = time.len();
        // the apex of a lightly smoothed depth
        let smooth: Vec<f64> = (0..n)
            .map(|i| {
                let (lo, hi) = (i.saturating_sub(5), (i + 6).min(n));
                depth[lo..hi].iter().sum::<f64>() / (hi - lo) as f64
            })
            .collect();
        let turn = (0..n)
            .max_by(|&a, &b| smooth[a].total_cmp(&smooth[b]))
            .unwrap_or(0);
        let (commanded, up, down, apex) = commanded_motion(&time, &depth, turn);
        let sample_time = (time[n - 1] - time[0]) / (n - 1).max(1) as f64;
        let depth_noise = (depth
            .iter()
            .zip(&commanded)
            .map(|(d, c)| (d - c) * (d - c))
            .sum::<f64>()
            / n.max(1) as f64)
            .sqrt();
        let mut weights = vec![1.0; n];
        for &i in spikes {
            weights[i] = 0.0;
        }
        let probe = case.probe.as_ref();
        let e1 = probe
            .and_then(|p| p.youngs_modulus)
            .unwrap_or(f64::INFINITY);
        let nu1 = probe.and_then(|p| p.poisson_ratio).unwrap_or(0.0);
        let fmax = force.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let zero = (turn..n)
            .find(|&i| force[i] < 0.02 * fmax)
            .map_or(0.0, |i| commanded[i]);
        IndentationModel {
            data: Fitted {
                regressors: vec![vec![1.0; n], time.clone()],
                time,
                axis: depth,
                observed: force,
                weights,
                ..Default::default()
            },
            commanded,
            turn,
            radius: indenter_radius,
            probe_compliance: (1.0 - nu1 * nu1) / e1,
            sample_poisson: case.sample.poisson_ratio.unwrap_or(0.3),
            nominal_modulus: case.sample.youngs_modulus.unwrap_or(1e9),
            max_depth,
            guess: (fmax, zero),
            depth_drift: 0.5 * (up + down),
            depth_noise,
            ramp: Ramp {
                apex,
                up,
                down,
                sample_time,
            },
            source: (case.clone(), samples.clone(), spikes.to_vec()),
        }
    }

    fn effective_modulus(&self, sample_e: f64) -> f64 {
        let nu = self.sample_poisson;
        1.0 / (self.probe_compliance + (1.0 - nu * nu) / sample_e)
    }

    fn law(&self, set: &[Mechanism], params: &[Param], v: &[f64]) -> SphereContact {
        let get = |name: &str| params.iter().position(|p| p.name == name).map(|k| v[k]);
        SphereContact {
            effective_modulus: self.effective_modulus(v[1]),
            radius: self.radius,
            yield_pressure: set
                .contains(&Mechanism::Plasticity)
                .then(|| get("yield_pressure"))
                .flatten(),
            residual_depth: set
                .contains(&Mechanism::Plasticity)
                .then(|| get("residual_depth"))
                .flatten(),
            work_of_adhesion: get("work_of_adhesion").unwrap_or(0.0),
            attraction_range: get("attraction_range").unwrap_or(0.0),
        }
    }

    fn solve(&self, set: &[Mechanism], v: &[f64]) -> (Vec<f64>, Vec<bool>) {
        let params = self.params(set);
        let law = self.law(set, &params, v);
        let mut history = SphereHistory::default();
        let mut f = Vec::with_capacity(self.data.time.len());
        let mut touching = Vec::with_capacity(self.data.time.len());
        let t0 = self.data.time[0];
        for (&c, &t) in self.commanded.iter().zip(&self.data.time) {
            let depth = c + self.ramp.moved(t, v[2]) - v[0] - self.depth_drift * (t - t0);
            f.push(law.force(depth, &mut history));
            touching.push(history.in_contact);
        }
        (f, touching)
    }
}

impl ExperimentModel for IndentationModel {
    fn channel(&self) -> &'static str {
        "force_N"
    }
    fn baseline_name(&self) -> &'static str {
        "Hertz baseline"
    }
    fn axis(&self) -> &'static str {
        "depth_m"
    }
    fn data(&self) -> &Fitted {
        &self.data
    }
    fn regressor_names(&self) -> Vec<&'static str> {
        vec!["force_offset", "force_drift"]
    }
    fn library(&self) -> &'static [Mechanism] {
        LIBRARY
    }

    fn params(&self, set: &[Mechanism]) -> Vec<Param> {
        let d = self.max_depth;
        let mut p = vec![
            Param::contact_point(d),
            Param::positive("sample_youngs_modulus", self.nominal_modulus, 1.0, 1e13),
            // the apex placed by the force, whose unloading is far stiffer than the depth
            // sensor's noise over a sample
            Param {
                name: "apex_shift",
                initial: 0.0,
                lower: -3.0 * self.ramp.sample_time,
                upper: 3.0 * self.ramp.sample_time,
                log: false,
                scale: 1e-2 * self.ramp.sample_time,
                neutral: None,
            },
        ];
        if set.contains(&Mechanism::Adhesion) {
            p.push(Param::positive("work_of_adhesion", 0.1, 1e-6, 100.0).neutral_at(1e-6));
            p.push(Param {
                name: "attraction_range",
                initial: 1e-9,
                lower: 1e-11,
                upper: 1e-7,
                log: true,
                scale: 1.0,
                neutral: None,
            });
        }
        if set.contains(&Mechanism::Plasticity) {
            let (fmax, zero) = self.guess;
            // fully plastic loading F = π p_y R δ at the deepest point
            let py = (fmax / (std::f64::consts::PI * self.radius * d)).max(1e4);
            p.push(Param {
                name: "yield_pressure",
                initial: py,
                lower: 1e3,
                upper: 1e12,
                log: true,
                scale: 1.0,
                neutral: Some(1e12),
            });
            p.push(Param {
                name: "residual_depth",
                initial: zero.clamp(0.0, d),
                lower: 0.0,
                upper: 1.5 * d,
                log: false,
                scale: d * 1e-2,
                neutral: None,
            });
        }
        p
    }

    fn starts(&self, _set: &[Mechanism], params: &[Param]) -> Vec<Vec<f64>> {
        let base: Vec<f64> = params.iter().map(|p| p.initial).collect();
        let mut starts = vec![base.clone()];
        for factor in [0.3, 3.0] {
            let mut s = base.clone();
            s[1] *= factor;
            starts.push(s);
        }
        starts
    }

    fn physics(&self, set: &[Mechanism], values: &[f64]) -> Vec<f64> {
        self.solve(set, values).0
    }

    fn phases(&self, set: &[Mechanism], values: &[f64]) -> Vec<&'static str> {
        let (_, touching) = self.solve(set, values);
        phase_labels(
            &touching,
            self.turn,
            ["approach", "loading", "unloading", "retract"],
        )
    }

    fn baseline_readings(&self, params: &[Param], values: &[f64]) -> Readings {
        params
            .iter()
            .zip(values)
            .take(2)
            .map(|(p, v)| (p.name.to_string(), *v))
            .collect()
    }

    fn probe(&self, m: Mechanism, s: f64, set: &[Mechanism], values: &mut [f64]) -> bool {
        let params = self.params(set);
        match m {
            Mechanism::Adhesion => crate::limits::set(&params, values, "work_of_adhesion", s),
            Mechanism::Plasticity => {
                let t0 = self.data.time[0];
                let deepest = self
                    .commanded
                    .iter()
                    .zip(&self.data.time)
                    .map(|(c, t)| {
                        c + self.ramp.moved(*t, values[2]) - values[0] - self.depth_drift * (t - t0)
                    })
                    .fold(0.0f64, f64::max);
                let e_star = self.effective_modulus(values[1]);
                crate::limits::plastic_probe(&params, values, s, deepest, e_star, self.radius);
            }
            _ => return false,
        }
        true
    }

    fn with_input(&self, input: &[f64]) -> Option<Box<dyn ExperimentModel>> {
        let (case, samples, spikes) = &self.source;
        let resampled = samples.with_column("depth_m", input)?;
        Some(Box::new(IndentationModel::new(case, &resampled, spikes)))
    }

    fn input(&self) -> Option<(&[f64], &[f64])> {
        Some((&self.data.axis, &self.commanded))
    }

    fn instrument_readings(&self) -> Readings {
        [
            ("depth_drift".to_string(), self.depth_drift),
            ("depth_noise".to_string(), self.depth_noise),
        ]
        .into_iter()
        .collect()
    }

    fn limit_floor(&self, m: Mechanism, sigma: f64) -> f64 {
        match m {
            // a residual depth a few times the depth sensor's noise
            Mechanism::Plasticity => crate::limits::MIN_FEATURE_SIGMA * self.depth_noise,
            // a pull-off a few times the force noise
            Mechanism::Adhesion => tribodem_contact_laws::work_of_adhesion_dmt(
                crate::limits::MIN_FEATURE_SIGMA * sigma,
                self.radius,
            ),
            _ => 0.0,
        }
    }

    fn mechanism_readings(&self, _set: &[Mechanism], fit: &CandidateFit) -> (Readings, Readings) {
        readings_by_name(
            fit,
            &[
                "work_of_adhesion",
                "attraction_range",
                "yield_pressure",
                "residual_depth",
            ],
        )
    }
}
