//! An indentation recording against a tribodem simulation of the same test
//! (`tribodem diagnose CASE --simulation RUN.mcap`).
//!
//! The baseline is the simulated bead's force–displacement: its loading branch up to the
//! deepest point and its unloading branch after it, each interpolated in displacement. The
//! lab's depth sensor is replaced by the simulated path, shifted in time and depth to the
//! recording (the simulation follows the lab's protocol; this removes the sensor noise that
//! the contact stiffness would otherwise turn into force noise). Fitted with it: the contact
//! point (a depth shift), the sample's modulus as a scale on the simulated force (the
//! bead–coating contact force is proportional to E*, Hertz), force offset and drift.
//!
//! Mechanism: `adhesion`, the DMT law (LAMMPS GRANULAR `dmt`, the law
//! `normal: dmt(work_of_adhesion: W)` of the scenario) on the simulated contacts: each
//! touching bead contact pulls with 2π R* W, so the force falls by 2π W ΣR*(δ), ΣR* being
//! the sum of the reduced radii of the bead's contacts that the simulation recorded. W is
//! therefore read in the Derjaguin convention of the MoS2 study, W = F_ad / (2π ΣR*). This is
//! the first-order effect of adding the law (the contacts the adhesion-free run found);
//! `tribodem diagnose` then runs the scenario again with the fitted W on the bead–coating
//! pair and reports that simulation's RMS against the recording too.

use crate::case::{Case, Experiment};
use crate::fit::Param;
use crate::model::{phase_labels, CandidateFit, ExperimentModel, Fitted, Mechanism, Readings};
use crate::samples::Samples;
use crate::stats::least_squares;
use std::f64::consts::PI;

/// The bead's force–displacement from a tribodem recording (`/indentation/BODY`).
#[derive(Clone, Debug, Default)]
pub struct SimulatedIndentation {
    /// Where it came from (for messages).
    pub source: String,
    /// Time (s).
    pub time: Vec<f64>,
    /// Displacement into the coating (m, positive down).
    pub displacement: Vec<f64>,
    /// Normal force on the bead (N).
    pub force: Vec<f64>,
    /// Sum of the reduced radii of the bead's touching contacts ΣR* (m).
    pub reduced_radius_sum: Vec<f64>,
}

impl SimulatedIndentation {
    /// Read the bead of `/indentation/BODY` from a tribodem recording (`body`: which one,
    /// when the run probed several). A truncated recording is used up to its last complete
    /// chunk; `warning` says so. Returns the curve, the embedded scenario text and the warning.
    pub fn read(
        path: &std::path::Path,
        body: Option<&str>,
    ) -> Result<(SimulatedIndentation, SimulationInfo), String> {
        let rec = tribodem_io::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let probes: Vec<&str> = rec
            .channels
            .keys()
            .filter_map(|t| t.strip_prefix("/indentation/"))
            .filter(|t| !t.contains('/'))
            .collect();
        let name = match (body, probes.as_slice()) {
            (Some(b), _) if probes.contains(&b) => b.to_owned(),
            (Some(b), _) => {
                return Err(format!(
                    "{}: no `/indentation/{b}` channel; the recording has {}",
                    path.display(),
                    list(&probes)
                ))
            }
            (None, [one]) => (*one).to_owned(),
            (None, _) => {
                return Err(format!(
                    "{}: {} indentation probes ({}); name one with --body",
                    path.display(),
                    probes.len(),
                    list(&probes)
                ))
            }
        };
        let topic = format!("/indentation/{name}");
        let mut sim = SimulatedIndentation {
            source: path.display().to_string(),
            ..Default::default()
        };
        for m in rec.topic(&topic) {
            let Ok(v) = serde_json::from_slice::<serde_json::Value>(&m.data) else {
                continue;
            };
            let get = |k: &str| v[k].as_f64();
            let (Some(t), Some(d), Some(f)) = (get("time"), get("displacement"), get("force"))
            else {
                continue;
            };
            sim.time.push(t);
            sim.displacement.push(d);
            sim.force.push(f);
            sim.reduced_radius_sum
                .push(get("reduced_radius_sum").unwrap_or(0.0));
        }
        let warning = (!rec.is_complete()).then(|| {
            format!(
                "{}: the recording is incomplete; using its {} complete steps",
                path.display(),
                sim.time.len()
            )
        });
        let info = SimulationInfo {
            body: name,
            scenario: rec.metadata.get("scenario").cloned().unwrap_or_default(),
            scenario_source: rec
                .metadata
                .get("scenario_source")
                .cloned()
                .unwrap_or_default(),
            warning,
        };
        Ok((sim, info))
    }
}

/// What else a simulation recording says about itself.
#[derive(Clone, Debug, Default)]
pub struct SimulationInfo {
    /// The probed body.
    pub body: String,
    /// The scenario text that was run.
    pub scenario: String,
    /// Where it came from.
    pub scenario_source: String,
    /// Why the recording could be read only in part.
    pub warning: Option<String>,
}

fn list(names: &[&str]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// One monotonic branch of the simulated curve: depth increasing.
#[derive(Clone, Debug, Default)]
struct Branch {
    depth: Vec<f64>,
    force: Vec<f64>,
    radii: Vec<f64>,
}

impl Branch {
    /// Keep the points of `indices` whose depth moves on strictly in the branch's direction.
    fn from(sim: &SimulatedIndentation, indices: impl Iterator<Item = usize>) -> Branch {
        let mut b = Branch::default();
        for i in indices {
            let d = sim.displacement[i];
            if b.depth.last().is_some_and(|&last| d <= last) {
                // a hold or a step back: at a repeated depth the last point visited stands
                if b.depth.last() == Some(&d) {
                    *b.force.last_mut().unwrap() = sim.force[i];
                    *b.radii.last_mut().unwrap() = sim.reduced_radius_sum[i];
                }
                continue;
            }
            b.depth.push(d);
            b.force.push(sim.force[i]);
            b.radii.push(sim.reduced_radius_sum[i]);
        }
        b
    }

    /// (force, ΣR*) at depth `d`, linear between points, the end values outside.
    fn at(&self, d: f64) -> (f64, f64) {
        let n = self.depth.len();
        if n == 0 {
            return (0.0, 0.0);
        }
        let k = self.depth.partition_point(|&x| x < d);
        if k == 0 {
            return (self.force[0], self.radii[0]);
        }
        if k == n {
            return (self.force[n - 1], self.radii[n - 1]);
        }
        let u = (d - self.depth[k - 1]) / (self.depth[k] - self.depth[k - 1]);
        let lerp = |a: &[f64]| a[k - 1] + u * (a[k] - a[k - 1]);
        // ΣR* counts contacts: the smaller side, so a contact starts where the force does
        (lerp(&self.force), self.radii[k - 1].min(self.radii[k]))
    }
}

/// Linear interpolation of (xs, ys) at x, the end values outside.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    let k = xs.partition_point(|&v| v < x);
    if k == 0 {
        return ys[0];
    }
    if k == n {
        return ys[n - 1];
    }
    let u = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
    ys[k - 1] + u * (ys[k] - ys[k - 1])
}

/// The simulated path shifted in time (searched) and depth (least squares) to the lab's
/// depth: (commanded depth per lab sample, time shift, RMS of the depth residual).
fn commanded_from_simulation(
    sim: &SimulatedIndentation,
    time: &[f64],
    depth: &[f64],
) -> (Vec<f64>, f64, f64) {
    let span = sim.time.last().copied().unwrap_or(0.0) - sim.time[0];
    let fit = |shift: f64| -> (f64, Vec<f64>) {
        let path: Vec<f64> = time
            .iter()
            .map(|t| interpolate(&sim.time, &sim.displacement, t + shift))
            .collect();
        let n = path.len();
        let offset = depth.iter().zip(&path).map(|(d, p)| d - p).sum::<f64>() / n as f64;
        let commanded: Vec<f64> = path.iter().map(|p| p + offset).collect();
        let rss = commanded
            .iter()
            .zip(depth)
            .map(|(c, d)| (c - d) * (c - d))
            .sum::<f64>();
        (rss, commanded)
    };
    // a coarse grid over ±10 % of the run, then halving steps around the best shift
    let mut best = (0.0, fit(0.0));
    for k in -100..=100 {
        let s = k as f64 * 1e-3 * span;
        let f = fit(s);
        if f.0 < best.1 .0 {
            best = (s, f);
        }
    }
    let mut step = 1e-3 * span;
    for _ in 0..30 {
        step *= 0.5;
        for s in [best.0 - step, best.0 + step] {
            let f = fit(s);
            if f.0 < best.1 .0 {
                best = (s, f);
            }
        }
    }
    let (shift, (rss, commanded)) = best;
    let rms = (rss / time.len().max(1) as f64).sqrt();
    (commanded, shift, rms)
}

/// An indentation recording with a simulated baseline.
pub struct SimulatedIndentationModel {
    data: Fitted,
    commanded: Vec<f64>,
    turn: usize,
    loading: Branch,
    unloading: Branch,
    nominal_modulus: f64,
    probe_compliance: f64,
    sample_poisson: f64,
    max_depth: f64,
    /// Time shift of the simulated path onto the recording (s).
    pub time_shift: f64,
    /// RMS of the lab depth about the shifted simulated path (m).
    pub depth_rms: f64,
}

const LIBRARY: &[Mechanism] = &[Mechanism::Adhesion];

impl SimulatedIndentationModel {
    /// Build from an indentation case, its samples (`spikes` get weight 0) and a simulation
    /// of the test. Errors: not an indentation case, or a simulation with too few steps.
    pub fn new(
        case: &Case,
        samples: &Samples,
        spikes: &[usize],
        sim: &SimulatedIndentation,
    ) -> Result<SimulatedIndentationModel, String> {
        let Experiment::Indentation { max_depth, .. } = case.experiment else {
            return Err(format!(
                "--simulation compares an `Indentation` case with a simulated bead; case `{}` is another experiment",
                case.name
            ));
        };
        let n_sim = sim.time.len();
        if n_sim < 10
            || [&sim.displacement, &sim.force, &sim.reduced_radius_sum]
                .iter()
                .any(|c| c.len() != n_sim)
        {
            return Err(format!(
                "{}: the simulated bead has {n_sim} steps with force and displacement; at least 10 are needed",
                sim.source
            ));
        }
        let time = samples.column("time_s").unwrap_or_default().to_vec();
        let depth = samples.column("depth_m").unwrap_or_default().to_vec();
        let force = samples.column("force_N").unwrap_or_default().to_vec();
        let (commanded, time_shift, depth_rms) = commanded_from_simulation(sim, &time, &depth);
        let turn = (0..commanded.len())
            .max_by(|&a, &b| commanded[a].total_cmp(&commanded[b]))
            .unwrap_or(0);
        let deepest = (0..n_sim)
            .max_by(|&a, &b| sim.displacement[a].total_cmp(&sim.displacement[b]))
            .unwrap_or(0);
        let loading = Branch::from(sim, 0..=deepest);
        let unloading = Branch::from(sim, (deepest..n_sim).rev());
        let mut weights = vec![1.0; time.len()];
        for &i in spikes {
            weights[i] = 0.0;
        }
        let probe = case.probe.as_ref();
        let e1 = probe
            .and_then(|p| p.youngs_modulus)
            .unwrap_or(f64::INFINITY);
        let nu1 = probe.and_then(|p| p.poisson_ratio).unwrap_or(0.0);
        let n = time.len();
        Ok(SimulatedIndentationModel {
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
            loading,
            unloading,
            nominal_modulus: case.sample.youngs_modulus.unwrap_or(1e9),
            probe_compliance: (1.0 - nu1 * nu1) / e1,
            sample_poisson: case.sample.poisson_ratio.unwrap_or(0.3),
            max_depth,
            time_shift,
            depth_rms,
        })
    }

    fn effective_modulus(&self, sample_e: f64) -> f64 {
        let nu = self.sample_poisson;
        1.0 / (self.probe_compliance + (1.0 - nu * nu) / sample_e)
    }

    /// (force scale, contact point, W) from a parameter vector.
    fn unpack(&self, set: &[Mechanism], v: &[f64]) -> (f64, f64, f64) {
        let scale = self.effective_modulus(v[1]) / self.effective_modulus(self.nominal_modulus);
        let w = if set.contains(&Mechanism::Adhesion) {
            v[2]
        } else {
            0.0
        };
        (scale, v[0], w)
    }

    /// (simulated force, ΣR*) at each lab sample for contact point `c`.
    fn simulated(&self, c: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.commanded.iter().enumerate().map(move |(i, d)| {
            let branch = if i <= self.turn {
                &self.loading
            } else {
                &self.unloading
            };
            branch.at(d - c)
        })
    }

    /// ΣR* of the bead's last contacts before they let go on the way out (m).
    pub fn pull_off_radius_sum(&self) -> f64 {
        self.unloading
            .radii
            .iter()
            .copied()
            .find(|r| *r > 0.0)
            .unwrap_or(0.0)
    }

    /// The commanded depth at each lab sample (m).
    pub fn commanded(&self) -> &[f64] {
        &self.commanded
    }
}

impl ExperimentModel for SimulatedIndentationModel {
    fn baseline_name(&self) -> &'static str {
        "simulation"
    }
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
            Param::positive(
                "sample_youngs_modulus",
                self.nominal_modulus,
                self.nominal_modulus * 1e-3,
                self.nominal_modulus * 1e3,
            ),
        ];
        if set.contains(&Mechanism::Adhesion) {
            p.push(Param::positive("work_of_adhesion", 0.1, 1e-6, 100.0).neutral_at(1e-6));
        }
        p
    }

    fn starts(&self, set: &[Mechanism], params: &[Param]) -> Vec<Vec<f64>> {
        let base: Vec<f64> = params.iter().map(|p| p.initial).collect();
        let mut starts = vec![base.clone()];
        if set.contains(&Mechanism::Adhesion) {
            for w in [0.01, 1.0] {
                let mut s = base.clone();
                s[2] = w;
                starts.push(s);
            }
        }
        starts
    }

    fn physics(&self, set: &[Mechanism], values: &[f64]) -> Vec<f64> {
        let (scale, c, w) = self.unpack(set, values);
        self.simulated(c)
            .map(|(f, r)| scale * f - 2.0 * PI * w * r)
            .collect()
    }

    fn phases(&self, set: &[Mechanism], values: &[f64]) -> Vec<&'static str> {
        let (_, c, _) = self.unpack(set, values);
        let touching: Vec<bool> = self.simulated(c).map(|(f, r)| r > 0.0 || f > 0.0).collect();
        phase_labels(
            &touching,
            self.turn,
            ["approach", "loading", "unloading", "retract"],
        )
    }

    fn baseline_readings(&self, params: &[Param], values: &[f64]) -> Readings {
        let mut r: Readings = params
            .iter()
            .zip(values)
            .take(2)
            .map(|(p, v)| (p.name.to_string(), *v))
            .collect();
        let (scale, _, _) = self.unpack(&[], values);
        r.insert("simulated_force_scale".into(), scale);
        r
    }

    fn mechanism_readings(&self, _set: &[Mechanism], fit: &CandidateFit) -> (Readings, Readings) {
        let mut values = Readings::new();
        let mut sigmas = Readings::new();
        if let (Some(w), Some(s)) = (fit.value("work_of_adhesion"), fit.sigma("work_of_adhesion")) {
            let sum = self.pull_off_radius_sum();
            values.insert("work_of_adhesion".into(), w);
            sigmas.insert("work_of_adhesion".into(), s);
            values.insert("pull_off_force".into(), 2.0 * PI * w * sum);
            sigmas.insert("pull_off_force".into(), 2.0 * PI * s * sum);
            values.insert("reduced_radius_sum".into(), sum);
        }
        (values, sigmas)
    }
}

/// The least-squares offset and drift of `observed − predicted` (weights `w`): for the RMS
/// of a prediction made outside the fit (the scenario run again with the fitted mechanism).
pub fn rms_with_instrument(observed: &[f64], predicted: &[f64], time: &[f64], w: &[f64]) -> f64 {
    let n = observed.len();
    let residual: Vec<f64> = (0..n).map(|i| observed[i] - predicted[i]).collect();
    let beta = least_squares(&[vec![1.0; n], time.to_vec()], &residual, w);
    let wsum: f64 = w.iter().sum();
    ((0..n)
        .map(|i| {
            let r = residual[i] - beta[0] - beta[1] * time[i];
            w[i] * r * r
        })
        .sum::<f64>()
        / wsum.max(1e-300))
    .sqrt()
}

/// The instrument a lab case made from a simulation is measured with (`tribodem make-case`).
#[derive(Clone, Debug)]
pub struct LabArtefacts {
    /// Seed of the noise.
    pub seed: u64,
    /// Force noise, standard deviation (N).
    pub force_noise: f64,
    /// Lag-1 correlation of the force noise (AR(1), 0 ≤ ρ < 1).
    pub correlation: f64,
    /// Depth sensor noise, standard deviation (m).
    pub depth_noise: f64,
    /// Load-cell offset (N).
    pub force_offset: f64,
    /// Load-cell drift (N/s).
    pub force_drift: f64,
    /// One lab sample every this many simulated steps.
    pub every: usize,
}

/// What the case file says about the test.
#[derive(Clone, Debug)]
pub struct LabSetup {
    /// Case name.
    pub name: String,
    /// Indenter (bead) radius (m).
    pub indenter_radius: f64,
    /// Probe material: (name, Young's modulus (Pa), Poisson ratio).
    pub probe: (String, f64, f64),
    /// Sample material: (name, Young's modulus (Pa), Poisson ratio).
    pub sample: (String, f64, f64),
}

/// A lab-like indentation case from a simulated bead: every `every`-th step, with
/// correlated force noise, depth noise, offset and drift; `truth` is what the simulation
/// holds (the scenario's laws).
pub fn lab_case(
    sim: &SimulatedIndentation,
    setup: &LabSetup,
    artefacts: &LabArtefacts,
    truth: crate::synth::Truth,
) -> Result<crate::synth::SynthCase, String> {
    let keep: Vec<usize> = (0..sim.time.len())
        .step_by(artefacts.every.max(1))
        .collect();
    if keep.len() < crate::samples::MIN_SAMPLES {
        return Err(format!(
            "{}: {} samples at one every {} steps; a case needs at least {} (lower --every)",
            sim.source,
            keep.len(),
            artefacts.every,
            crate::samples::MIN_SAMPLES
        ));
    }
    let mut rng = crate::synth::Rng::new(artefacts.seed);
    let n = keep.len();
    let e = crate::synth::noise(&mut rng, n, artefacts.force_noise, artefacts.correlation, 0);
    let depth_noise = crate::synth::noise(&mut rng, n, artefacts.depth_noise, 0.0, 0);
    let t0 = sim.time[keep[0]];
    let time: Vec<f64> = keep.iter().map(|&i| sim.time[i] - t0).collect();
    let depth: Vec<f64> = keep
        .iter()
        .zip(&depth_noise)
        .map(|(&i, e)| sim.displacement[i] + e)
        .collect();
    let force: Vec<f64> = keep
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            sim.force[i] + artefacts.force_offset + artefacts.force_drift * time[k] + e[k]
        })
        .collect();
    let max_depth = sim.displacement.iter().cloned().fold(0.0f64, f64::max);
    let deepest = (0..sim.time.len())
        .max_by(|&a, &b| sim.displacement[a].total_cmp(&sim.displacement[b]))
        .unwrap_or(0);
    let first = sim.displacement.iter().position(|d| *d != 0.0).unwrap_or(0);
    let speed = (max_depth - sim.displacement[first]).abs()
        / (sim.time[deepest] - sim.time[first]).max(f64::MIN_POSITIVE);
    let (p, s) = (&setup.probe, &setup.sample);
    let case_ron = format!(
        "// made by `tribodem make-case` from {source}: one sample every {every} steps, force noise {fn_:e} N (AR(1) ρ = {rho}), depth noise {dn:e} m, offset {off:e} N, drift {dr:e} N/s, seed {seed}\n(\n    name: \"{name}\",\n    experiment: Indentation(indenter_radius: {r:e}, max_depth: {max_depth:e}, speed: {speed:e}),\n    probe: (material: \"{pm}\", youngs_modulus: {pe:e}, poisson_ratio: {pn}),\n    sample: (material: \"{sm}\", youngs_modulus: {se:e}, poisson_ratio: {sn}),\n    baseline: \"hertz\",\n    data: \"recording.csv\",\n)\n",
        source = sim.source,
        every = artefacts.every,
        fn_ = artefacts.force_noise,
        rho = artefacts.correlation,
        dn = artefacts.depth_noise,
        off = artefacts.force_offset,
        dr = artefacts.force_drift,
        seed = artefacts.seed,
        name = setup.name,
        r = setup.indenter_radius,
        pm = p.0,
        pe = p.1,
        pn = p.2,
        sm = s.0,
        se = s.1,
        sn = s.2,
    );
    let samples = Samples {
        names: vec!["time_s".into(), "depth_m".into(), "force_N".into()],
        columns: vec![time, depth, force],
    };
    let case = Case::parse(&case_ron, std::path::Path::new("case.ron"))
        .map_err(|e| format!("the case made from {}: {e}", sim.source))?;
    Ok(crate::synth::SynthCase {
        case_ron,
        case,
        samples,
        truth,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Hertz-like simulated test: down to 20 nm and back, one contact of R* = 9 µm.
    fn simulation() -> SimulatedIndentation {
        let n = 400;
        let mut s = SimulatedIndentation {
            source: "test".into(),
            ..Default::default()
        };
        for i in 0..n {
            let t = i as f64 * 1e-7;
            let d = if i < n / 2 {
                -5e-9 + 25e-9 * i as f64 / (n / 2) as f64
            } else {
                20e-9 - 25e-9 * (i - n / 2) as f64 / (n / 2) as f64
            };
            s.time.push(t);
            s.displacement.push(d);
            s.force.push(1e9 * d.max(0.0).powf(1.5));
            s.reduced_radius_sum.push(if d > 0.0 { 9e-6 } else { 0.0 });
        }
        s
    }

    #[test]
    fn branches_interpolate_in_depth() {
        let sim = simulation();
        let loading = Branch::from(&sim, 0..200);
        let (f, r) = loading.at(10e-9);
        assert!((f - 1e9 * (10e-9f64).powf(1.5)).abs() < 1e-3 * f, "{f}");
        assert_eq!(r, 9e-6);
        assert_eq!(loading.at(-1e-8), (0.0, 0.0));
    }

    #[test]
    fn the_simulated_path_is_found_under_a_time_and_depth_shift() {
        let sim = simulation();
        let time: Vec<f64> = (0..300).map(|i| 5e-6 + i as f64 * 1e-7).collect();
        let depth: Vec<f64> = time
            .iter()
            .map(|t| interpolate(&sim.time, &sim.displacement, t - 3.3e-6) + 2e-9)
            .collect();
        let (commanded, shift, rms) = commanded_from_simulation(&sim, &time, &depth);
        assert!((shift + 3.3e-6).abs() < 1e-9, "{shift}");
        assert!(rms < 1e-12, "{rms}");
        assert!((commanded[100] - depth[100]).abs() < 1e-12);
    }

    #[test]
    fn instrument_terms_are_removed_from_an_outside_prediction() {
        let time: Vec<f64> = (0..100).map(|i| i as f64).collect();
        let predicted: Vec<f64> = time.iter().map(|t| t.sin()).collect();
        let observed: Vec<f64> = time.iter().map(|t| t.sin() + 3.0 + 0.1 * t).collect();
        let rms = rms_with_instrument(&observed, &predicted, &time, &vec![1.0; 100]);
        assert!(rms < 1e-9, "{rms}");
    }
}
