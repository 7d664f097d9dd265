//! The calibration procedure of the TBC study (section 2.2), run as one job:
//!
//! 1. the 27 groups of an orthogonal L27 design over the eleven micro-parameters (three
//!    levels each), every group through the virtual tests its targets need, groups in
//!    parallel;
//! 2. the Pearson correlation of every micro- with every macro-parameter (Table 2);
//! 3. a multiple linear regression of each macro on its correlated micros (|r| ≥ 0.3);
//! 4. the inverse solve: from the best group, the smallest change of the correlated micros
//!    that makes the regressions hit the targets;
//! 5. re-running and fine-tuning (Newton steps on the regression's slopes from the best
//!    re-run, halved after a re-run that did not improve) until every macro is within
//!    tolerance or the re-runs are spent.
//!
//! Every finished group is appended to `groups.jsonl` in the work folder, so an interrupted
//! calibration resumes from the groups already run.

use crate::design::{l27, minimum_change, pearson, regress, Regression};
use crate::spec::{Calibration, MicroParameters, MICRO_NAMES};
use crate::virtual_tests::{run_test, TestKind};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The macroscopic properties, in this order everywhere.
pub const MACRO_NAMES: [&str; 5] = [
    "youngs_modulus",
    "poisson_ratio",
    "compressive_strength",
    "flexural_strength",
    "fracture_toughness",
];

/// The test each macro comes from.
const MACRO_TEST: [TestKind; 5] = [
    TestKind::Compression,
    TestKind::Compression,
    TestKind::Compression,
    TestKind::Bending,
    TestKind::NotchedBending,
];

/// Units of the macros.
pub const MACRO_UNITS: [&str; 5] = ["Pa", "1", "Pa", "Pa", "Pa·√m"];

/// One evaluated parameter set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Micro-parameters, in [`MICRO_NAMES`] order.
    pub micro: [f64; 11],
    /// Macros, in [`MACRO_NAMES`] order (NaN where not aimed at).
    pub macros: [f64; 5],
}

/// Target, simulated value and relative error of one macro.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MacroResult {
    /// Target (SI).
    pub target: f64,
    /// Simulated (SI).
    pub simulated: f64,
    /// (simulated − target) / target.
    pub error: f64,
    /// Unit.
    pub unit: &'static str,
}

/// One regression, for the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RegressionReport {
    /// The macro.
    pub r#macro: &'static str,
    /// Intercept.
    pub intercept: f64,
    /// Micro name → coefficient.
    pub coefficients: Vec<(&'static str, f64)>,
    /// R².
    pub r_squared: f64,
}

/// The calibration's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CalibrationReport {
    /// The material.
    pub name: String,
    /// Whether every target is within tolerance.
    pub converged: bool,
    /// Relative tolerance.
    pub tolerance: f64,
    /// Final macros: name → target, simulated, error.
    pub r#macro: std::collections::BTreeMap<&'static str, MacroResult>,
    /// Final micro-parameters.
    pub micro: MicroParameters,
    /// Pearson coefficients: micro name → the five macros' r.
    pub pearson: Vec<(&'static str, [f64; 5])>,
    /// The regressions of the inverse step.
    pub regressions: Vec<RegressionReport>,
    /// The 27 groups of the design.
    pub groups: Vec<Evaluation>,
    /// The inverse solve and every fine-tuning re-run, in order.
    pub iterations: Vec<Evaluation>,
    /// How 2D results were read, and the model's thickness (m).
    pub reading: crate::spec::PlaneReading,
    /// Out-of-plane thickness (m).
    pub thickness: f64,
    /// The final micro-parameters outside the design's levels (extrapolated regressions),
    /// one line each; empty when every one lies within its levels.
    pub outside_levels: Vec<String>,
}

/// The micro-parameters outside their levels [lo, hi], as readable lines.
fn outside_levels(micro: &[f64; 11], lo: &[f64; 11], hi: &[f64; 11]) -> Vec<String> {
    (0..11)
        .filter(|&k| micro[k] < lo[k] || micro[k] > hi[k])
        .map(|k| {
            format!(
                "{} = {:.4e} lies outside its levels [{:.4e}, {:.4e}]: the regressions are extrapolated there",
                MICRO_NAMES[k], micro[k], lo[k], hi[k]
            )
        })
        .collect()
}

fn targets(c: &Calibration) -> [Option<f64>; 5] {
    let t = &c.targets;
    [
        t.youngs_modulus,
        t.poisson_ratio,
        t.compressive_strength,
        t.flexural_strength,
        t.fracture_toughness,
    ]
}

/// Run the tests the targets need on one parameter set (tests in parallel).
pub fn evaluate(c: &Calibration, micro: &[f64; 11]) -> Result<Evaluation, String> {
    let wanted = targets(c);
    let mut kinds: Vec<TestKind> = (0..5)
        .filter(|&m| wanted[m].is_some())
        .map(|m| MACRO_TEST[m])
        .collect();
    kinds.dedup();
    let params = MicroParameters::from_array(*micro);
    let reports: Vec<_> = kinds
        .par_iter()
        .map(|&k| run_test(k, &c.specimen, &params, c.seed))
        .collect::<Result<_, _>>()?;
    let mut macros = [f64::NAN; 5];
    for (m, name) in MACRO_NAMES.iter().enumerate() {
        if wanted[m].is_none() {
            continue;
        }
        let report = reports.iter().find(|r| r.test == MACRO_TEST[m]);
        macros[m] = report.and_then(|r| r.get(name)).unwrap_or(f64::NAN);
    }
    Ok(Evaluation {
        micro: *micro,
        macros,
    })
}

/// The 27 parameter sets of the design.
pub fn design_groups(c: &Calibration) -> Vec<[f64; 11]> {
    let levels = c.levels.as_rows();
    l27()
        .into_iter()
        .map(|row| std::array::from_fn(|k| levels[k][row[k]]))
        .collect()
}

/// A line of `groups.jsonl` (JSON has no NaN: a macro not aimed at is `null`).
#[derive(Serialize, Deserialize)]
struct CachedEvaluation {
    micro: [f64; 11],
    macros: [Option<f64>; 5],
}

impl From<&Evaluation> for CachedEvaluation {
    fn from(e: &Evaluation) -> Self {
        Self {
            micro: e.micro,
            macros: e.macros.map(|m| m.is_finite().then_some(m)),
        }
    }
}

fn load_cache(path: &Path) -> Vec<Evaluation> {
    std::fs::read_to_string(path)
        .map(|text| {
            text.lines()
                .filter_map(|l| serde_json::from_str::<CachedEvaluation>(l).ok())
                .map(|c| Evaluation {
                    micro: c.micro,
                    macros: c.macros.map(|m| m.unwrap_or(f64::NAN)),
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Sum of squared relative errors over the targets.
fn misfit(e: &Evaluation, t: &[Option<f64>; 5]) -> f64 {
    (0..5)
        .filter_map(|m| t[m].map(|x| ((e.macros[m] - x) / x).powi(2)))
        .sum()
}

/// Keep micro-parameters within the design's levels (or, extrapolating, within one level
/// range of them) and physical: ratios and fractions in their ranges, everything > 0.
fn clamp(micro: &mut [f64; 11], lo: &[f64; 11], hi: &[f64; 11], extrapolate: bool) {
    for k in 0..11 {
        let range = if extrapolate { hi[k] - lo[k] } else { 0.0 };
        micro[k] = micro[k].clamp((lo[k] - range).max(0.05 * lo[k]), hi[k] + range);
    }
    micro[7] = micro[7].clamp(0.0, 1.0); // β̄
    micro[8] = micro[8].clamp(0.0, 0.95); // R_f
    micro[6] = micro[6].clamp(0.0, 80.0); // φ̄
}

/// Progress messages.
pub type Progress<'a> = &'a (dyn Fn(&str) + Sync);

/// Run the calibration; `work` holds the resumable group results.
pub fn calibrate(
    c: &Calibration,
    work: Option<&Path>,
    progress: Progress,
) -> Result<CalibrationReport, String> {
    let wanted = targets(c);
    let cache_path: Option<PathBuf> = work.map(|w| w.join("groups.jsonl"));
    if let Some(w) = work {
        std::fs::create_dir_all(w).map_err(|e| format!("{}: {e}", w.display()))?;
    }
    let cached = cache_path.as_deref().map(load_cache).unwrap_or_default();
    let groups = design_groups(c);
    let cache = Mutex::new(cache_path.as_ref().map(|p| {
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(p)
    }));
    let done = Mutex::new(0usize);
    let results: Vec<Evaluation> = groups
        .par_iter()
        .enumerate()
        .map(|(g, micro)| -> Result<Evaluation, String> {
            if let Some(e) = cached.iter().find(|e| e.micro == *micro) {
                progress(&format!("group {:2}/27: from the work folder", g + 1));
                return Ok(e.clone());
            }
            let e = evaluate(c, micro)?;
            if let Ok(mut guard) = cache.lock() {
                if let Some(Ok(f)) = guard.as_mut() {
                    let line =
                        serde_json::to_string(&CachedEvaluation::from(&e)).unwrap_or_default();
                    let _ = writeln!(f, "{line}");
                }
            }
            let n = done.lock().map(|mut d| {
                *d += 1;
                *d
            });
            progress(&format!(
                "group {:2}/27 run ({} new so far): {}",
                g + 1,
                n.unwrap_or(0),
                format_macros(&e.macros)
            ));
            Ok(e)
        })
        .collect::<Result<_, _>>()?;

    // Pearson table and regressions
    let x: Vec<Vec<f64>> = results.iter().map(|e| e.micro.to_vec()).collect();
    let mut table = Vec::new();
    for (k, name) in MICRO_NAMES.iter().enumerate() {
        let col: Vec<f64> = results.iter().map(|e| e.micro[k]).collect();
        let r: [f64; 5] = std::array::from_fn(|m| {
            let y: Vec<f64> = results.iter().map(|e| e.macros[m]).collect();
            if y.iter().all(|v| v.is_finite()) {
                pearson(&col, &y)
            } else {
                f64::NAN
            }
        });
        table.push((*name, r));
    }
    let mut regressions: Vec<Option<Regression>> = vec![None; 5];
    for m in (0..5).filter(|&m| wanted[m].is_some()) {
        let y: Vec<f64> = results.iter().map(|e| e.macros[m]).collect();
        if y.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "a design group gave no {} (a test failed to load its specimen)",
                MACRO_NAMES[m]
            ));
        }
        let mut chosen: Vec<usize> = (0..11).filter(|&k| table[k].1[m].abs() >= 0.3).collect();
        if chosen.is_empty() {
            let best = (0..11)
                .max_by(|&a, &b| table[a].1[m].abs().total_cmp(&table[b].1[m].abs()))
                .unwrap_or(0);
            chosen.push(best);
        }
        regressions[m] = regress(&x, &y, &chosen);
    }

    // inverse solve from the best group
    let lo: [f64; 11] = std::array::from_fn(|k| c.levels.as_rows()[k][0]);
    let hi: [f64; 11] = std::array::from_fn(|k| c.levels.as_rows()[k][2]);
    let scale: Vec<f64> = (0..11).map(|k| (hi[k] - lo[k]).max(1e-300)).collect();
    let best = results
        .iter()
        .min_by(|a, b| misfit(a, &wanted).total_cmp(&misfit(b, &wanted)))
        .cloned()
        .ok_or("no design groups")?;
    let rows: Vec<usize> = (0..5).filter(|&m| wanted[m].is_some()).collect();
    let jacobian: Vec<Vec<f64>> = rows
        .iter()
        .map(|&m| {
            let mut row = vec![0.0; 11];
            if let Some(r) = &regressions[m] {
                for (&k, b) in r.regressors.iter().zip(&r.coefficients) {
                    row[k] = *b;
                }
            }
            row
        })
        .collect();
    let predicted = |m: usize, micro: &[f64; 11]| {
        regressions[m]
            .as_ref()
            .map_or(f64::NAN, |r| r.predict(micro))
    };
    let residual: Vec<f64> = rows
        .iter()
        .map(|&m| wanted[m].unwrap_or(0.0) - predicted(m, &best.micro))
        .collect();
    let step = minimum_change(&jacobian, &residual, &scale).ok_or("the regression is singular")?;
    let mut micro = best.micro;
    for k in 0..11 {
        micro[k] += step[k];
    }
    clamp(&mut micro, &lo, &hi, c.extrapolate);
    progress("inverse solve done; re-running the tests at the solved micro-parameters");
    let mut current = evaluate(c, &micro)?;
    let mut iterations = vec![current.clone()];
    progress(&format!("re-run 0: {}", format_macros(&current.macros)));
    let within = |e: &Evaluation| {
        rows.iter().all(|&m| {
            let t = wanted[m].unwrap_or(0.0);
            ((e.macros[m] - t) / t).abs() <= c.tolerance
        })
    };
    // fine-tuning: Newton steps on the regression's slopes from the best point so far,
    // halving the step after a re-run that did not improve the misfit (the macros of a
    // bonded lattice are noisy functions of the micros, so full steps can overshoot)
    let mut best_so_far = if misfit(&current, &wanted) <= misfit(&best, &wanted) {
        current.clone()
    } else {
        best.clone()
    };
    let mut lambda = 1.0;
    for k in 1..=c.refinements {
        if within(&best_so_far) {
            break;
        }
        let residual: Vec<f64> = rows
            .iter()
            .map(|&m| wanted[m].unwrap_or(0.0) - best_so_far.macros[m])
            .collect();
        let Some(step) = minimum_change(&jacobian, &residual, &scale) else {
            break;
        };
        let mut next = best_so_far.micro;
        for i in 0..11 {
            // at most one level range per re-run
            next[i] += (lambda * step[i]).clamp(-scale[i], scale[i]);
        }
        clamp(&mut next, &lo, &hi, c.extrapolate);
        current = evaluate(c, &next)?;
        progress(&format!(
            "re-run {k} (step × {lambda}): {}",
            format_macros(&current.macros)
        ));
        iterations.push(current.clone());
        if misfit(&current, &wanted) < misfit(&best_so_far, &wanted) {
            best_so_far = current.clone();
            lambda = (1.5 * lambda).min(1.0);
        } else {
            lambda *= 0.5;
        }
    }
    // report the best evaluation: a re-run, or a design group if one was already closer
    let final_eval = best_so_far;
    let mut macros = std::collections::BTreeMap::new();
    for &m in &rows {
        let t = wanted[m].unwrap_or(0.0);
        macros.insert(
            MACRO_NAMES[m],
            MacroResult {
                target: t,
                simulated: final_eval.macros[m],
                error: (final_eval.macros[m] - t) / t,
                unit: MACRO_UNITS[m],
            },
        );
    }
    let regression_reports = rows
        .iter()
        .filter_map(|&m| {
            regressions[m].as_ref().map(|r| RegressionReport {
                r#macro: MACRO_NAMES[m],
                intercept: r.intercept,
                coefficients: r
                    .regressors
                    .iter()
                    .zip(&r.coefficients)
                    .map(|(&k, &b)| (MICRO_NAMES[k], b))
                    .collect(),
                r_squared: r.r_squared,
            })
        })
        .collect();
    Ok(CalibrationReport {
        name: c.name.clone(),
        converged: within(&final_eval),
        tolerance: c.tolerance,
        r#macro: macros,
        micro: MicroParameters::from_array(final_eval.micro),
        pearson: table,
        regressions: regression_reports,
        groups: results,
        iterations,
        reading: c.specimen.reading,
        thickness: c.specimen.thickness,
        outside_levels: outside_levels(&final_eval.micro, &lo, &hi),
    })
}

/// One line: the five macros in engineering units.
pub fn format_macros(m: &[f64; 5]) -> String {
    format!(
        "E = {:.1} GPa, ν = {:.3}, σbc = {:.1} MPa, σbb = {:.1} MPa, K_IC = {:.3} MPa√m",
        m[0] / 1e9,
        m[1],
        m[2] / 1e6,
        m[3] / 1e6,
        m[4] / 1e6
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_solve_stays_within_the_levels_unless_told_to_extrapolate() {
        let lo = [0.1; 11];
        let hi = [0.5; 11];
        let mut micro = [3.5; 11];
        micro[6] = 0.05; // below the friction angle's low level
        let mut kept = micro;
        clamp(&mut kept, &lo, &hi, false);
        assert_eq!(kept[0], 0.5);
        assert_eq!(kept[6], 0.1);
        assert!(outside_levels(&kept, &lo, &hi).is_empty());
        let mut extrapolated = micro;
        clamp(&mut extrapolated, &lo, &hi, true);
        // at most one level range beyond the levels
        assert_eq!(extrapolated[0], 0.9);
        assert_eq!(extrapolated[6], 0.05);
        let warnings = outside_levels(&extrapolated, &lo, &hi);
        assert_eq!(warnings.len(), 11);
        assert!(warnings[0].starts_with("bond_modulus = 9.0000e-1 lies outside"));
        assert!(warnings[6].starts_with("friction_angle = 5.0000e-2"));
    }
}
