//! Displacement-controlled spherical indentation: the force of the [`SphereContact`] law at
//! the commanded depth.
//!
//! Instrument model: the depth sensor's noise is removed by fitting the commanded motion (a
//! continuous two-segment ramp in time, load then unload); the contact point (depth offset)
//! is fitted; measured force = contact force + offset + drift × t.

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
}

pub(crate) const LIBRARY: &[Mechanism] = &[Mechanism::Adhesion, Mechanism::Plasticity];

/// The continuous two-segment ramp (load, unload) that best fits `depth(t)`, with its apex
/// time searched to a tenth of a sample around the sample `turn`: an apex placed a few
/// samples late would pass for a faster unloading.
fn commanded_motion(time: &[f64], depth: &[f64], turn: usize) -> Vec<f64> {
    let n = time.len();
    let ramp = |t0: f64| -> (f64, Vec<f64>) {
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
        (rss, fit)
    };
    let dt = (time[n - 1] - time[0]) / (n - 1).max(1) as f64;
    let mut best = ramp(time[turn]);
    for k in -300..=300 {
        let candidate = ramp(time[turn] + k as f64 * 0.1 * dt);
        if candidate.0 < best.0 {
            best = candidate;
        }
    }
    best.1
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
        let commanded = commanded_motion(&time, &depth, turn);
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
            },
            commanded,
            turn,
            radius: indenter_radius,
            probe_compliance: (1.0 - nu1 * nu1) / e1,
            sample_poisson: case.sample.poisson_ratio.unwrap_or(0.3),
            nominal_modulus: case.sample.youngs_modulus.unwrap_or(1e9),
            max_depth,
            guess: (fmax, zero),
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
        for &c in &self.commanded {
            f.push(law.force(c - v[0], &mut history));
            touching.push(history.in_contact);
        }
        (f, touching)
    }
}

impl ExperimentModel for IndentationModel {
    fn channel(&self) -> &'static str {
        "force_N"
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
