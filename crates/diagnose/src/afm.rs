//! The AFM colloidal-probe force curve: a cantilever spring (k) in series with a sphere–flat
//! contact, solved quasi-statically at each piezo position.
//!
//! Instrument model: measured deflection = true deflection + offset + virtual deflection ×
//! z + drift × t (linear terms), and piezo hysteresis: the real travel is z − H·4u(1−u) on
//! approach and z + H·4u(1−u) on retract, u = (z_max − z)/(z_max − z_min) (a symmetric loop
//! about the mean line that closes at both ends of the travel). The loop is kept symmetric
//! on purpose: a retract-only shift is what a plastic residual depth does, and a free loop
//! on each branch would absorb it. Physics: k d = F(δ), δ = z − z_c − d, F the [`SphereContact`] law (Hertz; with
//! DMT adhesion and plastic yield as mechanisms).

use crate::case::{Case, Experiment};
use crate::fit::Param;
use crate::model::{
    phase_labels, readings_by_name, CandidateFit, ExperimentModel, Fitted, Mechanism, Readings,
};
use crate::samples::Samples;
use crate::stats::{least_squares, robust_sigma};
use std::f64::consts::PI;
use tribodem_contact_laws::{
    work_of_adhesion_dmt, work_of_adhesion_jkr, SphereContact, SphereHistory,
};

/// An AFM force curve ready to fit.
pub struct AfmModel {
    data: Fitted,
    turn: usize,
    z_range: (f64, f64),
    /// Cantilever stiffness (N/m).
    pub stiffness: f64,
    /// ΣR* (m).
    pub radius: f64,
    probe_compliance: f64,
    sample_poisson: f64,
    nominal_modulus: f64,
    /// Contact point first guess (m) and noise of the free part (m).
    guess: (f64, f64),
    /// Largest adhesive pull seen on retract, as a first guess (N).
    pull_guess: f64,
}

pub(crate) const LIBRARY: &[Mechanism] = &[Mechanism::Adhesion, Mechanism::Plasticity];

impl AfmModel {
    /// Hertz mean contact pressure at the largest force of the curve, for the nominal
    /// modulus (Pa): where a yield pressure is first looked for.
    fn peak_mean_pressure(&self) -> f64 {
        let lo = self
            .data
            .observed
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
            .min(self.data.observed[0]);
        let hi = self
            .data
            .observed
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
        let force = (self.stiffness * (hi - self.data.observed[0].max(lo))).max(1e-15);
        let e_star = self.effective_modulus(self.nominal_modulus);
        let a = (3.0 * force * self.radius / (4.0 * e_star)).cbrt();
        force / (std::f64::consts::PI * a * a)
    }

    /// Build from a case and its samples; `spikes` get weight 0.
    pub fn new(case: &Case, samples: &Samples, spikes: &[usize]) -> AfmModel {
        let Experiment::AfmForceCurve {
            effective_radius,
            cantilever_stiffness,
            ..
        } = case.experiment
        else {
            unreachable!("an AFM model is built for an AFM case")
        };
        let time = samples.column("time_s").unwrap_or_default().to_vec();
        let z = samples.column("z_m").unwrap_or_default().to_vec();
        let deflection = samples.column("deflection_m").unwrap_or_default().to_vec();
        let n = z.len();
        let turn = (0..n).max_by(|&a, &b| z[a].total_cmp(&z[b])).unwrap_or(0);
        let mut weights = vec![1.0; n];
        for &i in spikes {
            weights[i] = 0.0;
        }
        let regressors = vec![vec![1.0; n], z.clone(), time.clone()];
        let zmin = z.iter().cloned().fold(f64::INFINITY, f64::min);
        let probe = case.probe.as_ref();
        let e1 = probe
            .and_then(|p| p.youngs_modulus)
            .unwrap_or(f64::INFINITY);
        let nu1 = probe.and_then(|p| p.poisson_ratio).unwrap_or(0.0);
        let mut model = AfmModel {
            data: Fitted {
                time,
                axis: z,
                observed: deflection,
                weights,
                regressors,
                ..Default::default()
            },
            turn,
            z_range: (zmin, 0.0),
            stiffness: cantilever_stiffness,
            radius: effective_radius,
            probe_compliance: (1.0 - nu1 * nu1) / e1,
            sample_poisson: case.sample.poisson_ratio.unwrap_or(0.5),
            nominal_modulus: case.sample.youngs_modulus.unwrap_or(1e9),
            guess: (0.0, 0.0),
            pull_guess: 0.0,
        };
        model.z_range.1 = model.data.axis[turn];
        model.guess = model.contact_guess();
        model.pull_guess = model.pull_off_guess();
        model
    }

    /// E* from the sample's modulus.
    fn effective_modulus(&self, sample_e: f64) -> f64 {
        let nu = self.sample_poisson;
        1.0 / (self.probe_compliance + (1.0 - nu * nu) / sample_e)
    }

    /// The free-branch line (offset + slope in z) from the first 30 % of the approach, and
    /// where the deflection first leaves it for good: (contact-point guess, noise).
    fn contact_guess(&self) -> (f64, f64) {
        let m = (self.turn * 3 / 10).max(10).min(self.turn.max(1));
        let cols = vec![vec![1.0; m], self.data.axis[..m].to_vec()];
        let w: Vec<f64> = self.data.weights[..m].to_vec();
        let beta = least_squares(&cols, &self.data.observed[..m], &w);
        let line = |i: usize| beta[0] + beta[1] * self.data.axis[i];
        let e: Vec<f64> = (0..=self.turn)
            .map(|i| self.data.observed[i] - line(i))
            .collect();
        let sigma = robust_sigma(&e[..m]).max(1e-300);
        // the last approach sample still within 4σ of the free line, looking back from the top
        let mut i = self.turn;
        while i > 0 && e[i].abs() > 4.0 * sigma {
            i -= 1;
        }
        (self.data.axis[i], sigma)
    }

    fn pull_off_guess(&self) -> f64 {
        let (_, sigma) = self.guess;
        let m = (self.turn * 3 / 10).max(10).min(self.turn.max(1));
        let cols = vec![vec![1.0; m], self.data.axis[..m].to_vec()];
        let beta = least_squares(&cols, &self.data.observed[..m], &self.data.weights[..m]);
        let lowest = (self.turn..self.data.axis.len())
            .map(|i| self.data.observed[i] - beta[0] - beta[1] * self.data.axis[i])
            .fold(0.0f64, f64::min);
        (-lowest - 3.0 * sigma).max(0.0) * self.stiffness
    }

    fn law(&self, set: &[Mechanism], params: &[Param], v: &[f64]) -> SphereContact {
        let get = |name: &str| params.iter().position(|p| p.name == name).map(|k| v[k]);
        SphereContact {
            effective_modulus: self
                .effective_modulus(get("sample_youngs_modulus").unwrap_or(self.nominal_modulus)),
            radius: self.radius,
            yield_pressure: set
                .contains(&Mechanism::Plasticity)
                .then(|| get("yield_pressure"))
                .flatten(),
            residual_depth: set
                .contains(&Mechanism::Plasticity)
                .then(|| get("residual_depth"))
                .flatten(),
            work_of_adhesion: if set.contains(&Mechanism::Adhesion) {
                get("work_of_adhesion").unwrap_or(0.0)
            } else {
                0.0
            },
            attraction_range: get("attraction_range").unwrap_or(0.0),
        }
    }

    /// The yield pressure whose contact, loaded to the turn (quasi-static, k d = F(δ) with
    /// the lever's deflection d and the travel past the contact point split between them),
    /// unloads to residual depth `s` by Thornton–Ning, δ_r = δ_max − 3 F_max / (4 E* a_max):
    /// a yielding contact is softer, so the tip goes deeper than the elastic one would.
    /// Returns (p_y, δ_r); δ_r is the largest reachable where `s` is not.
    fn yield_for_residual_depth(&self, s: f64, params: &[Param], values: &[f64]) -> (f64, f64) {
        let get = |name: &str| {
            params
                .iter()
                .position(|p| p.name == name)
                .map(|k| values[k])
        };
        let travel = self.data.axis[self.turn] - values[0];
        let e_star =
            self.effective_modulus(get("sample_youngs_modulus").unwrap_or(self.nominal_modulus));
        let r = self.radius;
        let pull =
            tribodem_contact_laws::dmt_pull_off_force(r, get("work_of_adhesion").unwrap_or(0.0));
        let loading = |py: f64, d: f64| {
            tribodem_contact_laws::hertz_sphere_force(e_star, r, d).min(PI * py * r * d)
        };
        // the depth at the turn: F(δ) − pull = k (travel − δ), F increasing
        let deepest = |py: f64| {
            let g = |d: f64| loading(py, d) - pull - self.stiffness * (travel - d);
            root_increasing(g, 0.0, travel.max(1e-15) + pull / self.stiffness)
        };
        let residual = |py: f64| {
            let d = deepest(py).max(1e-15);
            let f = loading(py, d);
            if f >= tribodem_contact_laws::hertz_sphere_force(e_star, r, d) {
                return 0.0;
            }
            (d - 3.0 * f / (4.0 * e_star * (r * d).sqrt())).max(0.0)
        };
        let elastic = deepest(f64::INFINITY).max(1e-15);
        let hertz_mean = 4.0 * e_star / (3.0 * PI) * (elastic / r).sqrt();
        // δ_r falls as p_y rises: bisection on ln p_y
        let (mut lo, mut hi) = (1e3f64.ln(), hertz_mean.max(1e3).ln());
        if residual(lo.exp()) <= s {
            return (lo.exp(), residual(lo.exp()));
        }
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if residual(mid.exp()) > s {
                lo = mid
            } else {
                hi = mid
            }
        }
        (hi.exp(), s)
    }

    /// Deflection (m) and contact flag at every sample.
    fn solve(&self, set: &[Mechanism], v: &[f64]) -> (Vec<f64>, Vec<bool>) {
        let params = self.params(set);
        let law = self.law(set, &params, v);
        let zc = v[0];
        let hysteresis = v[2];
        // the loop spans the approach, from its start to the turn: a retract that goes back
        // past the start (a long pull-off travel) leaves the loop there
        let (zmin, zmax) = (self.data.axis[0].max(self.z_range.0), self.z_range.1);
        let mut history = SphereHistory::default();
        let mut d = vec![0.0; self.data.axis.len()];
        let mut touching = vec![false; self.data.axis.len()];
        // (depth, s) of the last sample in contact: the next depth lies within |Δs| of it
        let mut last: Option<(f64, f64)> = None;
        for i in 0..self.data.axis.len() {
            let u = ((zmax - self.data.axis[i]) / (zmax - zmin).max(1e-300)).clamp(0.0, 1.0);
            let bow = 4.0 * u * (1.0 - u);
            // a symmetric loop: the retract bows one way, the approach the other
            let z = self.data.axis[i]
                + if i > self.turn {
                    hysteresis * bow
                } else {
                    -hysteresis * bow
                };
            let s = z - zc;
            let free = if history.in_contact {
                None
            } else {
                self.free_equilibrium(&law, &history, s)
            };
            let near = last.map(|(delta, s_last)| (delta, (s - s_last).abs()));
            match free.or_else(|| self.contact_equilibrium(&law, &history, s, near)) {
                Some((deflection, delta, contact)) => {
                    if contact {
                        law.force(delta, &mut history);
                        last = Some((delta, s));
                    } else {
                        history.in_contact = false;
                        last = None;
                    }
                    d[i] = deflection;
                    touching[i] = contact;
                }
                None => {
                    // contact lost: the tip springs back onto the attraction tail
                    history.in_contact = false;
                    last = None;
                    let (deflection, _, _) = self
                        .free_equilibrium(&law, &history, s)
                        .unwrap_or((0.0, s, false));
                    d[i] = deflection;
                }
            }
        }
        (d, touching)
    }

    /// Equilibrium in contact, k d = F(δ), δ = s − d: (deflection, depth, true), or None
    /// when the contact cannot hold (the adhesion is exceeded). `near` = (the last sample's
    /// depth, |Δs| since): with springs in series the depth moves by at most |Δs|, so the
    /// root is first sought in that bracket.
    fn contact_equilibrium(
        &self,
        law: &SphereContact,
        history: &SphereHistory,
        s: f64,
        near: Option<(f64, f64)>,
    ) -> Option<(f64, f64, bool)> {
        let k = self.stiffness;
        let residual = law.residual_depth(history);
        let surface = residual.max(0.0);
        let g = |delta: f64| {
            let mut h = *history;
            law.force_on(delta, &mut h, residual) - k * (s - delta)
        };
        let inside = surface + 1e-18_f64.max(surface * 1e-12);
        if g(inside) >= 0.0 {
            return None;
        }
        let pull = tribodem_contact_laws::dmt_pull_off_force(law.radius, law.work_of_adhesion);
        let hi = s + pull / k + 1e-15;
        let bracket = near.and_then(|(delta, ds)| {
            let width = 1.01 * ds + 1e-15;
            let (a, b) = ((delta - width).max(inside), (delta + width).min(hi));
            (a < b && g(a) <= 0.0 && g(b) >= 0.0).then_some((a, b))
        });
        let (a, b) = bracket.unwrap_or((inside, hi));
        let delta = root_increasing(g, a, b);
        Some((s - delta, delta, true))
    }

    /// The stable equilibrium out of contact, on the attraction tail: k d = A(g), gap
    /// g = surface − (s − d); None when there is none (the tip jumps into contact).
    fn free_equilibrium(
        &self,
        law: &SphereContact,
        history: &SphereHistory,
        s: f64,
    ) -> Option<(f64, f64, bool)> {
        let k = self.stiffness;
        let q = s - law.residual_depth(history).max(0.0);
        let pull = tribodem_contact_laws::dmt_pull_off_force(law.radius, law.work_of_adhesion);
        let d0 = law.attraction_range;
        if pull == 0.0 || d0 <= 0.0 {
            return (q <= 0.0).then_some((0.0, s, false));
        }
        let h = |g: f64| k * (g + q) - law.attraction(g);
        // h is smallest where k = 2 F_ad D₀² / (D₀ + g)³; beyond it the root is stable
        let g_min = ((2.0 * pull * d0 * d0 / k).cbrt() - d0).max(0.0);
        let far = (-q).max(g_min);
        if h(g_min) > 0.0 || far <= g_min {
            return None;
        }
        // h is increasing and convex (A'' < 0): Newton from the right end, where h ≥ 0, comes
        // down monotonically onto the root without overshoot — one or two steps away from the
        // surface, where the attraction is small
        let slope = |g: f64| k - 2.0 * pull * d0 * d0 / (d0 + g).powi(3);
        let mut gap = far;
        for _ in 0..100 {
            let step = h(gap) / slope(gap);
            let next = (gap - step).max(g_min);
            let done = (gap - next).abs() <= 1e-13 * gap.abs().max(d0);
            gap = next;
            if done {
                break;
            }
        }
        Some((gap + q, s - (gap + q), false))
    }
}

/// The root of an increasing function `f` with f(lo) ≤ 0 ≤ f(hi), by regula falsi with the
/// Illinois modification (a dozen evaluations where bisection takes fifty).
fn root_increasing(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let (mut flo, mut fhi) = (f(lo), f(hi));
    if flo >= 0.0 {
        return lo;
    }
    if fhi <= 0.0 {
        return hi;
    }
    let mut side = 0;
    for _ in 0..60 {
        let x = (lo * fhi - hi * flo) / (fhi - flo);
        let x = if x > lo && x < hi { x } else { 0.5 * (lo + hi) };
        let fx = f(x);
        if fx > 0.0 {
            hi = x;
            fhi = fx;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        } else {
            lo = x;
            flo = fx;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        }
        if hi - lo <= 1e-13 * hi.abs().max(lo.abs()).max(1e-30) {
            break;
        }
    }
    0.5 * (lo + hi)
}

impl ExperimentModel for AfmModel {
    fn channel(&self) -> &'static str {
        "deflection_m"
    }
    fn axis(&self) -> &'static str {
        "z_m"
    }
    fn data(&self) -> &Fitted {
        &self.data
    }
    fn regressor_names(&self) -> Vec<&'static str> {
        vec![
            "deflection_offset",
            "virtual_deflection",
            "deflection_drift",
        ]
    }
    fn library(&self) -> &'static [Mechanism] {
        LIBRARY
    }

    fn params(&self, set: &[Mechanism]) -> Vec<Param> {
        let span = (self.z_range.1 - self.z_range.0).max(1e-12);
        let mut p = vec![
            Param {
                name: "contact_point",
                initial: self.guess.0,
                lower: self.z_range.0 - span,
                upper: self.z_range.1,
                log: false,
                scale: span * 1e-2,
                neutral: None,
            },
            Param {
                name: "sample_youngs_modulus",
                initial: self.nominal_modulus,
                lower: 1.0,
                upper: 1e13,
                log: true,
                scale: 1.0,
                neutral: None,
            },
            Param {
                name: "piezo_hysteresis",
                initial: 0.0,
                lower: -0.2 * span,
                upper: 0.2 * span,
                log: false,
                scale: span * 1e-2,
                neutral: None,
            },
        ];
        if set.contains(&Mechanism::Adhesion) {
            let w0 = work_of_adhesion_dmt(self.pull_guess, self.radius).max(1e-4);
            p.push(Param {
                name: "work_of_adhesion",
                initial: w0,
                lower: 1e-6,
                upper: 100.0,
                log: true,
                scale: 1.0,
                neutral: None,
            });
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
            p.push(Param {
                name: "yield_pressure",
                initial: 0.2 * self.peak_mean_pressure(),
                lower: 1e3,
                upper: 1e12,
                log: true,
                scale: 1.0,
                neutral: Some(1e12),
            });
            p.push(Param {
                name: "residual_depth",
                initial: 1e-9,
                lower: 0.0,
                upper: span,
                log: false,
                scale: span * 1e-2,
                neutral: None,
            });
        }
        p
    }

    fn starts(&self, set: &[Mechanism], params: &[Param]) -> Vec<Vec<f64>> {
        let base: Vec<f64> = params.iter().map(|p| p.initial).collect();
        let mut starts = vec![base.clone()];
        // the modulus is often far from its datasheet value: try a decade either side
        for factor in [0.1, 10.0] {
            let mut s = base.clone();
            s[1] *= factor;
            starts.push(s);
        }
        if set.contains(&Mechanism::Plasticity) {
            let j = params
                .iter()
                .position(|p| p.name == "residual_depth")
                .unwrap_or(0);
            let k = params
                .iter()
                .position(|p| p.name == "yield_pressure")
                .unwrap_or(0);
            for depth in [0.5e-9f64, 2e-9, 5e-9] {
                for factor in [0.25, 1.0] {
                    let mut s = base.clone();
                    s[j] = depth.min(params[j].upper);
                    s[k] *= factor;
                    starts.push(s);
                }
            }
        }
        starts
    }

    fn scanned(&self, set: &[Mechanism], params: &[Param]) -> Vec<usize> {
        if set.contains(&Mechanism::Adhesion) {
            params
                .iter()
                .position(|p| p.name == "work_of_adhesion")
                .into_iter()
                .collect()
        } else {
            Vec::new()
        }
    }

    fn physics(&self, set: &[Mechanism], values: &[f64]) -> Vec<f64> {
        self.solve(set, values).0
    }

    fn probe(&self, m: Mechanism, s: f64, set: &[Mechanism], values: &mut [f64]) -> bool {
        let params = self.params(set);
        match m {
            Mechanism::Adhesion => crate::limits::set(&params, values, "work_of_adhesion", s),
            Mechanism::Plasticity => {
                let (py, residual) = self.yield_for_residual_depth(s, &params, values);
                crate::limits::set(&params, values, "yield_pressure", py);
                crate::limits::set(&params, values, "residual_depth", residual);
            }
            _ => return false,
        }
        true
    }

    fn phases(&self, set: &[Mechanism], values: &[f64]) -> Vec<&'static str> {
        let (_, touching) = self.solve(set, values);
        phase_labels(
            &touching,
            self.turn,
            ["approach", "contact", "retract", "pull-off"],
        )
    }

    fn baseline_readings(&self, params: &[Param], values: &[f64]) -> Readings {
        let mut r = Readings::new();
        for (p, v) in params.iter().zip(values).take(2) {
            r.insert(p.name.to_string(), *v);
        }
        r
    }

    fn mechanism_readings(&self, set: &[Mechanism], fit: &CandidateFit) -> (Readings, Readings) {
        let (mut values, sigmas) = readings_by_name(
            fit,
            &[
                "work_of_adhesion",
                "attraction_range",
                "yield_pressure",
                "residual_depth",
            ],
        );
        if set.contains(&Mechanism::Adhesion) {
            if let Some(w) = fit.value("work_of_adhesion") {
                let pull = tribodem_contact_laws::dmt_pull_off_force(self.radius, w);
                values.insert("pull_off_force".into(), pull);
                values.insert(
                    "work_of_adhesion_jkr".into(),
                    work_of_adhesion_jkr(pull, self.radius),
                );
            }
        }
        (values, sigmas)
    }
}

/// The sample's Young's modulus as AFM analysis software reads it from the approach segment
/// (nanite's `hertz_para`, JPK's and Asylum's Hertz fits): the indentation is the measured
/// tip–sample separation δ = (z − z_c) − (d − d₀), the force k (d − d₀) = (4/3) E* √R δ^{3/2}
/// for δ > 0, with the contact point z_c, the force offset d₀ and E fitted. The contact
/// point is searched over a grid of the approach travel (a local fit from a poor guess
/// lands on the wrong branch).
pub fn approach_hertz_modulus(case: &Case, samples: &Samples, spikes: &[usize]) -> ApproachFit {
    let model = AfmModel::new(case, samples, spikes);
    let turn = model.turn;
    let z = &model.data.axis[..=turn];
    let d = &model.data.observed[..=turn];
    let w = &model.data.weights[..=turn];
    let (k, r) = (model.stiffness, model.radius);
    let e_star = |e: f64| model.effective_modulus(e);
    let residual = |v: &[f64]| -> Vec<f64> {
        let (zc, e, d0, tilt) = (v[0], v[1], v[2], v[3]);
        let c = 4.0 / 3.0 * e_star(e) * r.sqrt();
        (0..z.len())
            .map(|i| {
                let base = d0 + tilt * (z[i] - z[0]);
                let delta = ((z[i] - zc) - (d[i] - base)).max(0.0);
                (base + c * delta * delta.sqrt() / k - d[i]) * w[i].sqrt()
            })
            .collect()
    };
    let span = (z[turn] - z[0]).abs().max(1e-12);
    let sigma = model.guess.1.max(1e-15);
    let params = [
        Param {
            name: "contact_point",
            initial: 0.0,
            lower: z[0] - span,
            upper: z[turn],
            log: false,
            scale: span * 1e-3,
            neutral: None,
        },
        Param {
            name: "sample_youngs_modulus",
            initial: 1.0,
            lower: 1e-3,
            upper: 1e13,
            log: true,
            scale: 1.0,
            neutral: None,
        },
        Param {
            name: "deflection_offset",
            initial: 0.0,
            lower: -1.0,
            upper: 1.0,
            log: false,
            scale: sigma,
            neutral: None,
        },
        Param {
            name: "virtual_deflection",
            initial: 0.0,
            lower: -1.0,
            upper: 1.0,
            log: false,
            scale: 1e-3,
            neutral: None,
        },
    ];
    let offset = crate::stats::median(&mut d[..(turn / 5).max(1)].to_vec());
    let mut best: Option<crate::fit::FitResult> = None;
    for g in 0..24 {
        let zc = z[0] + span * (g as f64 + 0.5) / 24.0;
        for e in [1e2, 1e4, 1e6, 1e8, 1e10] {
            let fit = crate::fit::levenberg_marquardt(&params, &[zc, e, offset, 0.0], residual, 40);
            if best.as_ref().is_none_or(|b| fit.rss < b.rss) {
                best = Some(fit);
            }
        }
    }
    let best = best.expect("the grid is not empty");
    let polished = crate::fit::levenberg_marquardt(&params, &best.values, residual, 100);
    let (zc, d0, tilt) = (polished.values[0], polished.values[2], polished.values[3]);
    let base = |i: usize| d0 + tilt * (z[i] - z[0]);
    let depth = (0..z.len())
        .map(|i| (z[i] - zc) - (d[i] - base(i)))
        .fold(0.0f64, f64::max);
    let lever = (0..z.len()).map(|i| d[i] - base(i)).fold(0.0f64, f64::max);
    ApproachFit {
        indentation_ratio: depth / lever.max(1e-300),
        modulus: polished.values[1],
        modulus_sigma: polished.sigmas[1],
        contact_point: polished.values[0],
        offset: polished.values[2],
    }
}

/// The standard approach-segment Hertz fit of an AFM curve, SI units.
#[derive(Clone, Copy, Debug)]
pub struct ApproachFit {
    /// Sample's Young's modulus (Pa).
    pub modulus: f64,
    /// Its one-sigma uncertainty for white noise (Pa); comparable to the modulus itself when
    /// the contact is far stiffer than the cantilever and the curve cannot tell.
    pub modulus_sigma: f64,
    /// Contact point along z (m).
    pub contact_point: f64,
    /// Deflection offset (m).
    pub offset: f64,
    /// Deepest indentation over the largest deflection: below a few percent the contact is
    /// far stiffer than the lever and the modulus cannot be read from the approach.
    pub indentation_ratio: f64,
}
