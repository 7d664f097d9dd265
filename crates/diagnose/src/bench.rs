//! Scoring of diagnoses on generated cases (`tribodem diagnose-bench`): per case, whether the
//! exact mechanism set was named, the parameter errors, whether the 90 % intervals hold the
//! truth and whether the effect was above the detection limit the diagnosis stated; over a
//! suite, the confusion of true and reported sets and the rates of the criteria.

use crate::model::Mechanism;
use crate::synth::SynthCase;
use crate::Diagnosis;
use serde::Serialize;
use std::collections::BTreeMap;

/// Relative tolerance on a parameter where the effect is above its limit.
pub const PARAMETER_TOLERANCE: f64 = 0.2;
/// Absolute tolerance on `steady_friction` (a friction coefficient).
pub const STEADY_FRICTION_TOLERANCE: f64 = 0.06;

/// How a diagnosis scored against the truth.
#[derive(Clone, Debug, Serialize)]
pub struct Score {
    /// Case name.
    pub case: String,
    /// Experiment (`afm`, `indentation`, `tribometer`).
    pub kind: String,
    /// Artefact level of the case (0 none, 1 the public cases').
    pub artefact_level: f64,
    /// What was put in.
    pub truth: Vec<String>,
    /// What the diagnosis named.
    pub found: Vec<String>,
    /// Exact set named.
    pub attributed: bool,
    /// Every true mechanism's strength is at or above the detection limit the diagnosis
    /// stated for it (controls: true).
    pub above_limit: bool,
    /// Every true parameter within tolerance ([`PARAMETER_TOLERANCE`] relative,
    /// `steady_friction` [`STEADY_FRICTION_TOLERANCE`] absolute), given the set is right.
    pub parameters_ok: bool,
    /// Relative error of each true parameter found ((found − true)/true).
    pub errors: BTreeMap<String, f64>,
    /// Whether each true parameter with a 90 % interval lies inside it (where the exact set
    /// was named).
    pub covered: BTreeMap<String, bool>,
    /// Where each true parameter lies in its 90 % interval: (true − found) over the
    /// interval's half-width on that side (|x| ≤ 1 inside).
    pub interval_position: BTreeMap<String, f64>,
    /// Seconds the diagnosis took.
    pub seconds: f64,
}

/// The strength of mechanism `name` in a truth's parameters (see [`crate::limits::strength`]).
fn true_strength(name: &str, p: &BTreeMap<String, f64>) -> Option<f64> {
    let m = Mechanism::from_name(name)?;
    if m == Mechanism::ThirdBody {
        // the generator states the two frictions, the strength is their difference
        return Some((p.get("initial_friction")? - p.get("steady_friction")?).abs());
    }
    let strength = crate::limits::strength(m);
    let value = *p.get(strength.name)?;
    Some(if strength.inverse { 1.0 / value } else { value })
}

/// The limit stated for mechanism `name`, in strength units.
fn stated_limit(name: &str, d: &Diagnosis) -> Option<f64> {
    let readings = d.detection_limits.get(name)?;
    let strength = crate::limits::strength(Mechanism::from_name(name)?);
    // an absent value: undetectable at any strength
    let value = readings
        .get(strength.name)
        .copied()
        .unwrap_or(f64::INFINITY);
    Some(if strength.inverse { 1.0 / value } else { value })
}

/// Score a diagnosis that took `seconds`.
pub fn score(case: &SynthCase, d: &Diagnosis, seconds: f64) -> Score {
    let mut found = d.mechanisms.clone();
    found.sort();
    let truth = &case.truth;
    let attributed = found == truth.mechanisms;
    let above_limit = truth.mechanisms.iter().all(|m| {
        match (true_strength(m, &truth.parameters), stated_limit(m, d)) {
            (Some(s), Some(limit)) => s >= limit,
            _ => true,
        }
    });
    let mut errors = BTreeMap::new();
    let mut covered = BTreeMap::new();
    let mut interval_position = BTreeMap::new();
    let mut parameters_ok = attributed;
    for (k, v) in &truth.parameters {
        let Some(got) = d.parameters.get(k) else {
            parameters_ok = false;
            continue;
        };
        errors.insert(k.clone(), (got - v) / v.abs().max(1e-300));
        let ok = match k.as_str() {
            "steady_friction" => (got - v).abs() <= STEADY_FRICTION_TOLERANCE,
            _ => (got - v).abs() <= PARAMETER_TOLERANCE * v.abs(),
        };
        parameters_ok &= ok;
        // an interval is judged where the set is right: beside a missed mechanism the
        // others' parameters carry its effect
        if let Some([lo, hi]) = d.intervals_90.get(k).filter(|_| attributed) {
            covered.insert(k.clone(), *lo <= *v && *v <= *hi);
            let half = if *v >= *got { hi - got } else { got - lo };
            interval_position.insert(k.clone(), (v - got) / half.max(1e-300));
        }
    }
    let kind = ["afm", "indentation", "tribometer"]
        .into_iter()
        .find(|k| case.case.name.contains(k))
        .unwrap_or("other");
    Score {
        case: case.case.name.clone(),
        kind: kind.into(),
        artefact_level: truth.artefact_level,
        truth: truth.mechanisms.clone(),
        found,
        attributed,
        above_limit,
        parameters_ok: parameters_ok && attributed,
        errors,
        covered,
        interval_position,
        seconds,
    }
}

/// A rate as (count, of).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Rate {
    /// Cases that meet the criterion.
    pub count: usize,
    /// Cases it applies to.
    pub of: usize,
}

impl Rate {
    fn of<'a>(cases: impl Iterator<Item = &'a Score>, test: impl Fn(&Score) -> bool) -> Rate {
        let mut r = Rate::default();
        for s in cases {
            r.of += 1;
            r.count += usize::from(test(s));
        }
        r
    }
    /// The fraction (NaN when it applies to no case).
    pub fn fraction(&self) -> f64 {
        if self.of == 0 {
            f64::NAN
        } else {
            self.count as f64 / self.of as f64
        }
    }
}

impl std::fmt::Display for Rate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{} = {:.3}", self.count, self.of, self.fraction())
    }
}

/// The summary of a suite.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Summary {
    /// Cases.
    pub cases: usize,
    /// Controls with nothing named.
    pub controls_clean: Rate,
    /// Cases with effects above their limits whose exact set was named.
    pub attributed_above_limit: Rate,
    /// Of those, every parameter within tolerance.
    pub parameters_above_limit: Rate,
    /// Cases with effects (any strength) whose exact set was named.
    pub attributed_all: Rate,
    /// True parameters inside their 90 % intervals.
    pub coverage_90: Rate,
    /// (truth set, reported set) → cases.
    pub confusion: BTreeMap<String, BTreeMap<String, usize>>,
    /// Per parameter: median and 90th percentile of |relative error| where the set was right.
    pub parameter_errors: BTreeMap<String, [f64; 2]>,
    /// Median and largest time per case (s).
    pub seconds: [f64; 2],
}

fn set_name(set: &[String]) -> String {
    if set.is_empty() {
        "control".into()
    } else {
        set.join("+")
    }
}

fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Summarise a suite's scores.
pub fn summarise(scores: &[Score]) -> Summary {
    let controls = || scores.iter().filter(|s| s.truth.is_empty());
    let effects = || scores.iter().filter(|s| !s.truth.is_empty());
    let mut confusion: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    for s in scores {
        *confusion
            .entry(set_name(&s.truth))
            .or_default()
            .entry(set_name(&s.found))
            .or_default() += 1;
    }
    let mut errors: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for s in scores.iter().filter(|s| s.attributed) {
        for (k, e) in &s.errors {
            errors.entry(k.clone()).or_default().push(e.abs());
        }
    }
    let mut coverage = Rate::default();
    for s in scores {
        for c in s.covered.values() {
            coverage.of += 1;
            coverage.count += usize::from(*c);
        }
    }
    let times: Vec<f64> = scores.iter().map(|s| s.seconds).collect();
    Summary {
        cases: scores.len(),
        controls_clean: Rate::of(controls(), |s| s.found.is_empty()),
        attributed_above_limit: Rate::of(effects().filter(|s| s.above_limit), |s| s.attributed),
        parameters_above_limit: Rate::of(effects().filter(|s| s.above_limit), |s| s.parameters_ok),
        attributed_all: Rate::of(effects(), |s| s.attributed),
        coverage_90: coverage,
        confusion,
        parameter_errors: errors
            .into_iter()
            .map(|(k, v)| (k, [quantile(v.clone(), 0.5), quantile(v, 0.9)]))
            .collect(),
        seconds: [quantile(times.clone(), 0.5), quantile(times, 1.0)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(truth: &[&str], found: &[&str], covered: bool) -> Score {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        Score {
            case: "c".into(),
            kind: "indentation".into(),
            artefact_level: 1.0,
            truth: names(truth),
            found: names(found),
            attributed: truth == found,
            above_limit: true,
            parameters_ok: truth == found,
            errors: BTreeMap::new(),
            covered: [("x".to_string(), covered)].into_iter().collect(),
            interval_position: BTreeMap::new(),
            seconds: 1.0,
        }
    }

    #[test]
    fn the_summary_counts_the_confusion_and_the_rates() {
        let scores = [
            score(&[], &[], true),
            score(&[], &["plasticity"], true),
            score(&["adhesion"], &["adhesion"], false),
            score(&["adhesion"], &[], true),
        ];
        let s = summarise(&scores);
        assert_eq!((s.controls_clean.count, s.controls_clean.of), (1, 2));
        assert_eq!((s.attributed_all.count, s.attributed_all.of), (1, 2));
        assert_eq!((s.coverage_90.count, s.coverage_90.of), (3, 4));
        assert_eq!(s.confusion["control"]["plasticity"], 1);
        assert_eq!(s.confusion["adhesion"]["control"], 1);
    }
}
