//! A generator of lab-like recordings with known contents, to measure how often the
//! diagnosis names the right mechanisms (and how often it invents one) on cases it was not
//! tuned on: random experiment settings, random instrument artefacts — correlated (AR(1))
//! noise, offsets and drifts, spikes, virtual deflection and a piezo hysteresis whose shape
//! (a half sine) is not the diagnosis's parabola, mains hum at 50 or 60 Hz with two
//! harmonics, depth-sensor noise and thermal drift, load runout at the stroke frequency or
//! at its own, a tilted or wavy sample, crosstalk — and zero, one or two effects of random
//! strength.
//!
//! Every case draws an artefact level `a` uniformly in [0, 3]: each artefact's amplitude is
//! `a` times a draw at the public cases' level (noise at least a fifth of it), so that the
//! suite runs from clean recordings to three times the public cases' artefacts. The
//! mechanism set is drawn among the controls (30 %), every mechanism alone and every pair.
//!
//! The effects are produced with the toolkit's own contact and friction laws, so these cases
//! test the instrument model, the noise handling and the model selection, not a mismatch of
//! model form; the public cases (made by someone else) are the test of that.

use crate::case::Case;
use crate::samples::Samples;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write;
use tribodem_contact_laws::{SlidingFriction, SlidingState, SphereContact, SphereHistory};
use tribodem_geometry::random::SplitMix64;

/// What a synthetic case holds.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Truth {
    /// Mechanisms put in (vocabulary names).
    pub mechanisms: Vec<String>,
    /// Their parameters (SI).
    pub parameters: BTreeMap<String, f64>,
    /// The baseline's own true parameters (`sample_youngs_modulus`, `friction_coefficient`).
    pub baseline_parameters: BTreeMap<String, f64>,
    /// The artefact level: 0 none, 1 the public cases', 3 three times theirs.
    pub artefact_level: f64,
    /// The instrument artefacts put in (SI), for inspection.
    pub artefacts: BTreeMap<String, f64>,
}

/// Share of the generated cases that are controls (no mechanism).
pub const CONTROL_SHARE: f64 = 0.3;

/// The highest artefact level, in multiples of the public cases'.
pub const MAX_ARTEFACT_LEVEL: f64 = 3.0;

/// A control with probability [`CONTROL_SHARE`], else one of `sets` (every mechanism alone and
/// every compatible pair) with equal chance.
fn pick_set(rng: &mut Rng, sets: &[&[&'static str]]) -> Vec<&'static str> {
    if rng.chance(CONTROL_SHARE) || sets.is_empty() {
        return Vec::new();
    }
    let k = ((rng.uniform() * sets.len() as f64) as usize).min(sets.len() - 1);
    sets[k].to_vec()
}

/// The level of noise artefacts: never quite zero, as no sensor is noiseless.
fn noise_level(a: f64) -> f64 {
    a.max(0.2)
}

/// A draw in ±`x`.
fn signed(rng: &mut Rng, x: f64) -> f64 {
    rng.range(-x, x)
}

/// A generated case: its file text, its samples and what is in it.
pub struct SynthCase {
    /// `case.ron` text (data: `recording.csv`).
    pub case_ron: String,
    /// The parsed case.
    pub case: Case,
    /// The samples.
    pub samples: Samples,
    /// The truth.
    pub truth: Truth,
}

/// Uniform, log-uniform and normal (Box–Muller) draws from a splitmix64 stream.
pub struct Rng(SplitMix64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(SplitMix64::new(seed ^ 0x9E37_79B9_7F4A_7C15))
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0.uniform()
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    /// Log-uniform in [a, b).
    pub fn log_range(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.uniform()).exp()
    }
    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
    /// True with probability p.
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }
}

/// AR(1) noise of standard deviation `sigma` and lag-1 correlation `rho`, plus `spikes`.
pub(crate) fn noise(rng: &mut Rng, n: usize, sigma: f64, rho: f64, spikes: usize) -> Vec<f64> {
    let innovation = sigma * (1.0 - rho * rho).sqrt();
    let mut x = sigma * rng.normal();
    let mut out: Vec<f64> = (0..n)
        .map(|_| {
            x = rho * x + innovation * rng.normal();
            x
        })
        .collect();
    for _ in 0..spikes {
        let i = (rng.uniform() * n as f64) as usize % n;
        out[i] += sigma * rng.range(12.0, 25.0) * if rng.chance(0.5) { 1.0 } else { -1.0 };
    }
    out
}

fn csv(names: &[&str], columns: &[Vec<f64>]) -> Samples {
    Samples {
        names: names.iter().map(|s| s.to_string()).collect(),
        columns: columns.to_vec(),
    }
}

fn effective_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2)
}

/// An AFM force curve.
pub fn afm(seed: u64) -> SynthCase {
    let mut rng = Rng::new(seed);
    let radius = rng.log_range(1e-7, 1e-6);
    let k = rng.log_range(1.0, 10.0);
    let nominal = 60e9;
    let e_true = nominal * rng.range(0.7, 1.4);
    let e_star = effective_modulus(200e9, 0.28, e_true, 0.25);
    let trigger = k * rng.range(40e-9, 70e-9);
    let mut truth = Truth::default();
    truth
        .baseline_parameters
        .insert("sample_youngs_modulus".into(), e_true);
    let mut law = SphereContact {
        effective_modulus: e_star,
        radius,
        yield_pressure: None,
        residual_depth: None,
        work_of_adhesion: 0.0,
        attraction_range: 0.0,
    };
    let a = rng.range(0.0, MAX_ARTEFACT_LEVEL);
    truth.artefact_level = a;
    let set = pick_set(
        &mut rng,
        &[&["adhesion"], &["plasticity"], &["adhesion", "plasticity"]],
    );
    if set.contains(&"adhesion") {
        let w = rng.log_range(0.03, 0.3);
        law.work_of_adhesion = w;
        law.attraction_range = rng.range(2e-10, 1e-9);
        truth.mechanisms.push("adhesion".into());
        truth.parameters.insert("work_of_adhesion".into(), w);
    }
    if set.contains(&"plasticity") {
        // yield below the Hertz mean pressure at the trigger force
        let a = (3.0 * trigger * radius / (4.0 * e_star)).cbrt();
        let mean = trigger / (PI * a * a);
        let py = mean * rng.range(0.1, 0.3);
        law.yield_pressure = Some(py);
        truth.mechanisms.push("plasticity".into());
        truth.parameters.insert("yield_pressure".into(), py);
    }
    // the approach: z from 0 to the trigger, retract to where it began
    let dz = 1e-10;
    let z_contact = rng.range(40e-9, 70e-9);
    let z_max = z_contact + trigger / k + 2e-9;
    let up = (z_max / dz) as usize;
    // the retract goes back past the start by the pull-off travel, as an instrument's does
    let pull_travel = 2.0 * PI * radius * law.work_of_adhesion / k;
    let down = up + ((pull_travel + 10e-9) / dz) as usize;
    let z: Vec<f64> = (0..=up)
        .map(|i| i as f64 * dz)
        .chain((1..=down).map(|i| z_max - i as f64 * dz))
        .collect();
    let n = z.len();
    let dt = dz / 2e-7;
    let time: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let hysteresis = a * rng.range(0.0, 5e-9);
    let mut history = SphereHistory::default();
    let mut deflection = Vec::with_capacity(n);
    let mut in_contact = false;
    for (i, &zi) in z.iter().enumerate() {
        let retract = i > up;
        let u = (zi / z_max).clamp(0.0, 1.0);
        let bow = hysteresis * (PI * u).sin() * if retract { 1.0 } else { -1.0 };
        let s = zi + bow - z_contact;
        // quasi-static k d = F(s − d) by bisection on the depth, the contact held while it can
        let f = |delta: f64, h: &SphereHistory| law.force_at(delta, h) - k * (s - delta);
        let pull = 2.0 * PI * radius * law.work_of_adhesion;
        let surface = law.residual_depth(&history);
        let can_touch = f(surface + 1e-18, &history) < 0.0;
        // out of contact the tip stays on the tail while a stable equilibrium exists there
        let tail_holds = {
            let q = s - surface;
            let h = |g: f64| k * (g + q) - law.attraction(g);
            q <= 0.0
                && (0..200).any(|j| {
                    h(-q * j as f64 / 200.0) <= 0.0
                        && h(-q * (j as f64 + 1.0) / 200.0) > h(-q * j as f64 / 200.0)
                })
        };
        in_contact = if in_contact {
            can_touch
        } else {
            can_touch && !tail_holds
        };
        if in_contact {
            let (mut lo, mut hi) = (surface + 1e-18, s + pull / k + 1e-15);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if f(mid, &history) > 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            law.force(lo, &mut history);
            deflection.push(s - lo);
        } else {
            // on the attraction tail: the far (stable) root of k (g + q) = A(g), q = s − surface
            let q = s - surface;
            let h = |g: f64| k * (g + q) - law.attraction(g);
            let (mut lo, mut hi) = (0.0, (-q).max(0.0));
            if h(lo) > 0.0 || hi <= 0.0 {
                deflection.push(0.0);
                continue;
            }
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if h(mid) > 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            deflection.push(hi + q);
        }
    }
    if law.yield_pressure.is_some() {
        truth
            .parameters
            .insert("residual_depth".into(), law.residual_depth(&history));
    }
    let sigma = noise_level(a) * rng.range(1e-10, 3e-10);
    let (rho, count) = (rng.range(0.0, 0.6), (rng.uniform() * 5.0 * a) as usize);
    let e = noise(&mut rng, n, sigma, rho, count);
    let (offset, virtual_d, drift) = (
        a * signed(&mut rng, 3e-9),
        a * signed(&mut rng, 1e-2),
        a * signed(&mut rng, 2e-9),
    );
    for (name, value) in [
        ("deflection_noise", sigma),
        ("noise_correlation", rho),
        ("spikes", count as f64),
        ("deflection_offset", offset),
        ("virtual_deflection", virtual_d),
        ("deflection_drift_per_s", drift),
        ("piezo_hysteresis", hysteresis),
    ] {
        truth.artefacts.insert(name.into(), value);
    }
    let measured: Vec<f64> = (0..n)
        .map(|i| deflection[i] + offset + virtual_d * z[i] + drift * time[i] + e[i])
        .collect();
    let case_ron = format!(
        "(\n    name: \"synthetic-afm-{seed}\",\n    experiment: AfmForceCurve(effective_radius: {radius:e}, cantilever_stiffness: {k:e}, approach_speed: 2e-7, trigger_force: {trigger:e}),\n    probe: (material: \"AISI440C\", youngs_modulus: 2e11, poisson_ratio: 0.28),\n    sample: (material: \"coating\", youngs_modulus: {nominal:e}, poisson_ratio: 0.25),\n    baseline: \"hertz\",\n    data: \"recording.csv\",\n)\n"
    );
    finish(
        case_ron,
        csv(&["time_s", "z_m", "deflection_m"], &[time, z, measured]),
        truth,
    )
}

/// A spherical indentation. The depth signal creeps (thermal drift, a constant rate through
/// the test as ISO 14577 assumes): the stage follows a symmetric ramp and the sensor reads it
/// with the drift.
pub fn indentation(seed: u64) -> SynthCase {
    let mut rng = Rng::new(seed);
    let radius = rng.log_range(1e-6, 5e-6);
    let max_depth = rng.range(2e-8, 6e-8);
    let speed = 1e-8;
    let e_true = 60e9 * rng.range(0.5, 1.5);
    let e_star = effective_modulus(1.14e12, 0.07, e_true, 0.25);
    let mut truth = Truth::default();
    truth
        .baseline_parameters
        .insert("sample_youngs_modulus".into(), e_true);
    let mut law = SphereContact {
        effective_modulus: e_star,
        radius,
        yield_pressure: None,
        residual_depth: None,
        work_of_adhesion: 0.0,
        attraction_range: 0.0,
    };
    let a = rng.range(0.0, MAX_ARTEFACT_LEVEL);
    truth.artefact_level = a;
    let set = pick_set(
        &mut rng,
        &[&["adhesion"], &["plasticity"], &["adhesion", "plasticity"]],
    );
    if set.contains(&"plasticity") {
        // yield well inside the test: below the Hertz mean pressure at the deepest point
        let hertz_mean = 4.0 * e_star / (3.0 * PI) * (max_depth / radius).sqrt();
        let py = hertz_mean * rng.range(0.15, 0.6);
        law.yield_pressure = Some(py);
        truth.mechanisms.push("plasticity".into());
        truth.parameters.insert("yield_pressure".into(), py);
    }
    if set.contains(&"adhesion") {
        let w = rng.log_range(0.1, 0.5);
        law.work_of_adhesion = w;
        law.attraction_range = rng.range(3e-10, 2e-9);
        truth.mechanisms.push("adhesion".into());
        truth.parameters.insert("work_of_adhesion".into(), w);
    }
    truth.mechanisms.sort();
    let dt = 5e-3;
    let start = -rng.range(5e-9, 1.5e-8);
    let t_up = (max_depth - start) / speed;
    let n = (2.0 * t_up / dt) as usize;
    let time: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let ramp: Vec<f64> = time
        .iter()
        .map(|t| {
            if *t <= t_up {
                start + speed * t
            } else {
                max_depth - speed * (t - t_up)
            }
        })
        .collect();
    let depth_drift = a * signed(&mut rng, 5e-11);
    let depth = ramp;
    let sensor: Vec<f64> = depth
        .iter()
        .zip(&time)
        .map(|(d, t)| d + depth_drift * t)
        .collect();
    let mut history = SphereHistory::default();
    let force: Vec<f64> = depth.iter().map(|d| law.force(*d, &mut history)).collect();
    if law.yield_pressure.is_some() {
        truth
            .parameters
            .insert("residual_depth".into(), law.residual_depth(&history));
    }
    let sigma = noise_level(a) * rng.range(0.5e-6, 2e-6);
    let (rho, count) = (rng.range(0.0, 0.5), (rng.uniform() * 4.0 * a) as usize);
    let e = noise(&mut rng, n, sigma, rho, count);
    let (offset, drift) = (a * signed(&mut rng, 3e-6), a * signed(&mut rng, 5e-8));
    let measured: Vec<f64> = (0..n)
        .map(|i| force[i] + offset + drift * time[i] + e[i])
        .collect();
    let depth_sigma = noise_level(a) * rng.range(1e-10, 3e-10);
    let depth_rho = rng.range(0.0, 0.3);
    let depth_noise = noise(&mut rng, n, depth_sigma, depth_rho, 0);
    let depth_m: Vec<f64> = sensor
        .iter()
        .zip(&depth_noise)
        .map(|(d, e)| d + e)
        .collect();
    for (name, value) in [
        ("force_noise", sigma),
        ("noise_correlation", rho),
        ("spikes", count as f64),
        ("force_offset", offset),
        ("force_drift_per_s", drift),
        ("depth_noise", depth_sigma),
        ("depth_drift_per_s", depth_drift),
    ] {
        truth.artefacts.insert(name.into(), value);
    }
    let case_ron = format!(
        "(\n    name: \"synthetic-indentation-{seed}\",\n    experiment: Indentation(indenter_radius: {radius:e}, max_depth: {max_depth:e}, speed: {speed:e}),\n    probe: (material: \"diamond\", youngs_modulus: 1.14e12, poisson_ratio: 0.07),\n    sample: (material: \"coating\", youngs_modulus: 6e10, poisson_ratio: 0.25),\n    baseline: \"hertz\",\n    data: \"recording.csv\",\n)\n"
    );
    finish(
        case_ron,
        csv(
            &["time_s", "depth_m", "force_N"],
            &[time, depth_m, measured],
        ),
        truth,
    )
}

/// A reciprocating friction test.
pub fn tribometer(seed: u64) -> SynthCase {
    let mut rng = Rng::new(seed);
    let amplitude = rng.range(3e-4, 1e-3);
    let frequency = rng.range(2.0, 8.0);
    let sine = rng.chance(0.5);
    let load = rng.range(2.0, 20.0);
    let mu = rng.range(0.2, 0.7);
    let cycles = 30.0;
    let fs = 5000.0;
    let n = (cycles / frequency * fs) as usize;
    let time: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let wave = |t: f64| {
        let p = (frequency * t).fract();
        if sine {
            (2.0 * PI * p).sin()
        } else {
            1.0 - 4.0 * (p - 0.5).abs()
        }
    };
    let position: Vec<f64> = time.iter().map(|t| amplitude * wave(*t)).collect();
    let mut truth = Truth::default();
    truth
        .baseline_parameters
        .insert("friction_coefficient".into(), mu);
    let mut law = SlidingFriction {
        friction_coefficient: mu,
        viscous_coefficient: 0.0,
        third_body: None,
        tangential_stiffness: None,
    };
    let a = rng.range(0.0, MAX_ARTEFACT_LEVEL);
    truth.artefact_level = a;
    let set = if sine {
        pick_set(
            &mut rng,
            &[
                &["machine_compliance"],
                &["viscous_friction"],
                &["third_body"],
                &["machine_compliance", "viscous_friction"],
                &["machine_compliance", "third_body"],
                &["third_body", "viscous_friction"],
            ],
        )
    } else {
        // at one sliding speed a viscous term is a larger Coulomb coefficient
        pick_set(
            &mut rng,
            &[
                &["machine_compliance"],
                &["third_body"],
                &["machine_compliance", "third_body"],
            ],
        )
    };
    for m in set {
        truth.mechanisms.push(m.to_string());
        match m {
            "machine_compliance" => {
                let k = 2.0 * mu * load / (amplitude * rng.range(0.03, 0.2));
                law.tangential_stiffness = Some(k);
                truth.parameters.insert("tangential_stiffness".into(), k);
            }
            "viscous_friction" => {
                let c = rng.range(0.05, 0.2) * mu / (2.0 * PI * frequency * amplitude);
                law.viscous_coefficient = c;
                truth.parameters.insert("viscous_coefficient".into(), c);
            }
            _ => {
                let steady = mu * rng.range(0.6, 0.85);
                let decay = rng.range(3.0, 12.0);
                law.third_body = Some((steady, decay));
                truth.parameters.insert("initial_friction".into(), mu);
                truth.parameters.insert("steady_friction".into(), steady);
                truth.parameters.insert("decay_cycles".into(), decay);
            }
        }
    }
    truth.mechanisms.sort();
    // the load: runout periodic in time (at the stroke frequency or at a spindle's own),
    // a tilted sample (linear in position) and a wavy one
    let runout = a * rng.range(0.0, 0.02);
    let runout_frequency = if rng.chance(0.5) {
        frequency
    } else {
        frequency * rng.range(0.3, 3.0)
    };
    let phase = rng.range(0.0, 2.0 * PI);
    let tilt = a * signed(&mut rng, 0.05);
    let waviness = if rng.chance(0.5) {
        a * rng.range(0.0, 0.02)
    } else {
        0.0
    };
    let wavelength = amplitude * rng.range(0.5, 2.0);
    let wave_phase = rng.range(0.0, 2.0 * PI);
    let normal_true: Vec<f64> = time
        .iter()
        .zip(&position)
        .map(|(t, x)| {
            load * (1.0
                + runout * (2.0 * PI * runout_frequency * t + phase).sin()
                + tilt * x / amplitude
                + waviness * (2.0 * PI * x / wavelength + wave_phase).sin())
        })
        .collect();
    let mut state = SlidingState::default();
    let mut friction = vec![0.0; n];
    for i in 1..n {
        friction[i] = law.step(
            &mut state,
            position[i] - position[i - 1],
            1.0 / fs,
            normal_true[i],
            4.0 * amplitude,
        );
    }
    let sigma_f = noise_level(a) * rng.range(0.01, 0.05);
    let (rho, count) = (rng.range(0.0, 0.5), (rng.uniform() * 4.0 * a) as usize);
    let ef = noise(&mut rng, n, sigma_f, rho, count);
    let sigma_n = noise_level(a) * load * rng.range(0.005, 0.03);
    let en = noise(&mut rng, n, sigma_n, 0.0, 0);
    let (offset, offset_drift, crosstalk, hum) = (
        a * signed(&mut rng, 0.5),
        a * signed(&mut rng, 0.01),
        a * signed(&mut rng, 0.03),
        a * rng.range(0.0, 0.03),
    );
    let mains_frequency = if rng.chance(0.5) { 50.0 } else { 60.0 };
    let measured_f: Vec<f64> = (0..n)
        .map(|i| {
            let t = time[i];
            let w = 2.0 * PI * mains_frequency * t;
            let mains = hum * (w.sin() + 0.3 * (2.0 * w + 0.4).sin() + 0.1 * (3.0 * w + 1.1).sin());
            friction[i] + offset + offset_drift * t + crosstalk * normal_true[i] + mains + ef[i]
        })
        .collect();
    for (name, value) in [
        ("friction_noise", sigma_f),
        ("noise_correlation", rho),
        ("spikes", count as f64),
        ("load_noise", sigma_n),
        ("friction_offset", offset),
        ("friction_offset_drift_per_s", offset_drift),
        ("load_crosstalk", crosstalk),
        ("mains_hum", hum),
        ("mains_frequency", mains_frequency),
        ("load_runout", runout),
        ("runout_frequency", runout_frequency),
        ("load_tilt", tilt),
        ("load_waviness", waviness),
        ("waviness_wavelength", wavelength),
    ] {
        truth.artefacts.insert(name.into(), value);
    }
    let measured_n: Vec<f64> = (0..n).map(|i| normal_true[i] + en[i]).collect();
    let motion = if sine { "sine" } else { "triangle" };
    let case_ron = format!(
        "(\n    name: \"synthetic-tribometer-{seed}\",\n    experiment: ReciprocatingFriction(ball_radius: 3e-3, amplitude: {amplitude:e}, frequency: {frequency:e}, motion: \"{motion}\", normal_load: {load:e}),\n    ball: (material: \"WC\"),\n    sample: (material: \"coating\"),\n    baseline: \"coulomb\",\n    data: \"recording.csv\",\n)\n"
    );
    finish(
        case_ron,
        csv(
            &["time_s", "position_m", "normal_force_N", "friction_force_N"],
            &[time, position, measured_n, measured_f],
        ),
        truth,
    )
}

fn finish(case_ron: String, samples: Samples, truth: Truth) -> SynthCase {
    let case = Case::parse(&case_ron, std::path::Path::new("synthetic/case.ron"))
        .expect("the generator writes valid cases");
    SynthCase {
        case_ron,
        case,
        samples,
        truth,
    }
}

/// Case `index` of a mixed suite from `seed`: AFM, indentation and tribometer in turn.
pub fn case(seed: u64, index: usize) -> SynthCase {
    let s = seed.wrapping_mul(1000).wrapping_add(index as u64);
    match index % 3 {
        0 => afm(s),
        1 => indentation(s),
        _ => tribometer(s),
    }
}

/// Write a case into `dir` as `case.ron`, `recording.csv` and `truth.json`.
pub fn write(case: &SynthCase, dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    tribodem_io::write_atomic(dir.join("case.ron"), &case.case_ron)?;
    let mut text = case.samples.names.join(",");
    text.push('\n');
    for i in 0..case.samples.len() {
        let row: Vec<String> = case
            .samples
            .columns
            .iter()
            .map(|c| format!("{:.10e}", c[i]))
            .collect();
        let _ = writeln!(text, "{}", row.join(","));
    }
    tribodem_io::write_atomic(dir.join("recording.csv"), text)?;
    tribodem_io::write_atomic(
        dir.join("truth.json"),
        serde_json::to_string_pretty(&case.truth).unwrap_or_default(),
    )
}

/// Write a case's samples as an MCAP lab recording: one JSON channel `/lab/samples` with a
/// JSON Schema, one message a sample, `log_time` = `time_s` (the format of `cases/README.md`).
pub fn write_mcap(case: &SynthCase, path: &std::path::Path) -> Result<(), String> {
    use tribodem_io::{RecordingMetadata, RecordingWriter, WriterOptions};
    let metadata = RecordingMetadata {
        scenario: case.case_ron.clone(),
        scenario_source: "tribodem diagnose-bench".into(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        seed: 0,
        ..Default::default()
    };
    let mut writer = RecordingWriter::create(path, &metadata, WriterOptions::default())
        .map_err(|e| e.to_string())?;
    let properties: Vec<String> = case
        .samples
        .names
        .iter()
        .map(|n| format!("\"{n}\":{{\"type\":\"number\"}}"))
        .collect();
    let schema = format!(
        "{{\"type\":\"object\",\"properties\":{{{}}}}}",
        properties.join(",")
    );
    writer
        .add_channel("/lab/samples", "lab.Sample", &schema)
        .map_err(|e| e.to_string())?;
    let time = case.samples.column("time_s").unwrap_or_default();
    for i in 0..case.samples.len() {
        let fields: Vec<String> = case
            .samples
            .names
            .iter()
            .zip(&case.samples.columns)
            .map(|(n, c)| format!("\"{n}\":{:e}", c[i]))
            .collect();
        writer
            .write(
                "/lab/samples",
                time[i],
                format!("{{{}}}", fields.join(",")).as_bytes(),
            )
            .map_err(|e| e.to_string())?;
    }
    writer.finish().map_err(|e| e.to_string())
}
