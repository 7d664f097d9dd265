//! Recordings no model can be fitted to are refused with the reason instead of a verdict:
//! a signal that is constant or never rises above its noise (a probe never in contact, a
//! sign-flipped force), no normal load on a tribometer, too few effective samples, or a
//! baseline whose fitted parameters end on their bounds. A verdict from such data would be
//! a confident wrong answer.

use crate::case::{Case, Experiment};
use crate::samples::Samples;
use crate::stats::median;

/// Smallest contact signal, in units of its noise, that a diagnosis works with.
pub const MIN_SIGNAL_TO_NOISE: f64 = 10.0;

/// Fewest effective (independent) samples behind a verdict.
pub const MIN_EFFECTIVE_SAMPLES: f64 = 20.0;

/// Robust noise of a series: the median absolute first difference over 0.6745·√2 (the
/// standard deviation of white noise; steps and reversals do not move a median).
pub fn difference_noise(y: &[f64]) -> f64 {
    let mut d: Vec<f64> = y.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    median(&mut d) / (0.6745 * std::f64::consts::SQRT_2)
}

fn range(y: &[f64]) -> (f64, f64) {
    y.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        })
}

fn varies(samples: &Samples, name: &str) -> Result<(), String> {
    let y = samples.column(name).unwrap_or_default();
    let (lo, hi) = range(y);
    if hi <= lo {
        return Err(format!(
            "`{name}` is constant ({lo:e} in every sample): there is nothing to fit"
        ));
    }
    Ok(())
}

/// The signal at the turning point of the drive (the sample where `axis`, positive toward
/// the sample, is largest: the deepest push) must stand [`MIN_SIGNAL_TO_NOISE`] noise levels
/// above its free level. An adhesive pull-off does not count: it comes after the turn, and
/// with a flipped sign it would look like a push; nor does a retract that goes back past the
/// start farther than the approach went (the pull-off travel of a strong adhesion).
fn pushes_at_turn(samples: &Samples, axis: &str, name: &str, what: &str) -> Result<(), String> {
    let x = samples.column(axis).unwrap_or_default();
    let y = samples.column(name).unwrap_or_default();
    if x.is_empty() {
        return Ok(());
    }
    let turn = x
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(k, _)| k);
    let noise = difference_noise(y);
    let head = (y.len() / 10).max(1);
    let free = median(&mut y[..head].to_vec());
    let push = y[turn] - free;
    if !(push > MIN_SIGNAL_TO_NOISE * noise && push > 0.0) {
        return Err(format!(
            "`{name}` at the deepest point of the drive ({axis} = {:.4e}) is {push:.3e} from its free level (noise {noise:.3e}, {MIN_SIGNAL_TO_NOISE} × needed): {what}",
            x[turn]
        ));
    }
    Ok(())
}

/// Refuse samples that hold no contact to diagnose (see the module doc).
pub fn check_samples(case: &Case, samples: &Samples) -> Result<(), String> {
    match case.experiment {
        Experiment::Indentation { .. } => {
            varies(samples, "depth_m")?;
            varies(samples, "force_N")?;
            pushes_at_turn(
                samples,
                "depth_m",
                "force_N",
                "the probe never pressed on the sample, or the force's sign is flipped (a compressive force is positive)",
            )
        }
        Experiment::AfmForceCurve { .. } => {
            varies(samples, "z_m")?;
            varies(samples, "deflection_m")?;
            pushes_at_turn(
                samples,
                "z_m",
                "deflection_m",
                "the tip never pushed on the surface, or the deflection's sign is flipped (a repulsive contact bends the lever up, positive)",
            )
        }
        Experiment::ReciprocatingFriction { .. } => {
            varies(samples, "position_m")?;
            varies(samples, "friction_force_N")?;
            let normal = samples.column("normal_force_N").unwrap_or_default();
            let mean = normal.iter().sum::<f64>() / normal.len().max(1) as f64;
            let noise = difference_noise(normal);
            if !(mean > MIN_SIGNAL_TO_NOISE * noise && mean > 0.0) {
                return Err(format!(
                    "the normal load averages {mean:.3e} N (noise {noise:.3e} N): a friction coefficient needs a positive load well above its noise (is the sign flipped, or the load channel empty?)"
                ));
            }
            Ok(())
        }
    }
}

/// A fitted value on (within 1e-6 of the span from) a bound of its parameter.
pub fn at_bound(value: f64, lower: f64, upper: f64, log: bool) -> bool {
    let (v, a, b) = if log && lower > 0.0 && value > 0.0 {
        (value.ln(), lower.ln(), upper.ln())
    } else {
        (value, lower, upper)
    };
    let span = (b - a).abs();
    span.is_finite() && span > 0.0 && ((v - a).abs() <= 1e-6 * span || (b - v).abs() <= 1e-6 * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_of_white_noise_and_of_a_ramp() {
        // a ramp has differences all equal: no noise
        let ramp: Vec<f64> = (0..100).map(f64::from).collect();
        assert!(difference_noise(&ramp) < 1.5);
        // alternating ±1: differences of 2, σ = 1 → 2 / (0.6745 √2) ≈ 2.1 (a worst case)
        let alt: Vec<f64> = (0..100)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        assert!((difference_noise(&alt) - 2.097).abs() < 0.01);
    }

    fn with_column(
        case: &crate::synth::SynthCase,
        name: &str,
        mut f: impl FnMut(f64) -> f64,
    ) -> Samples {
        let mut s = case.samples.clone();
        let k = s.names.iter().position(|n| n == name).unwrap();
        s.columns[k] = s.columns[k].iter().map(|v| f(*v)).collect();
        s
    }

    /// Issue 29: degenerate lab data gets a refusal with the reason, never a verdict.
    #[test]
    fn degenerate_recordings_are_refused_with_the_reason() {
        let afm = crate::synth::case(5, 0);
        let indentation = crate::synth::case(5, 1);
        let tribometer = crate::synth::case(5, 2);
        for c in [&afm, &indentation, &tribometer] {
            check_samples(&c.case, &c.samples).unwrap_or_else(|e| panic!("{}: {e}", c.case.name));
        }
        let refused = |c: &crate::synth::SynthCase, s: Samples, needle: &str| {
            let e = check_samples(&c.case, &s)
                .err()
                .unwrap_or_else(|| panic!("{}: `{needle}` accepted", c.case.name));
            assert!(e.contains(needle), "{}: {e}", c.case.name);
        };
        refused(
            &indentation,
            with_column(&indentation, "force_N", |_| 0.0),
            "constant",
        );
        refused(
            &indentation,
            with_column(&indentation, "force_N", |f| -f),
            "sign",
        );
        refused(
            &afm,
            with_column(&afm, "deflection_m", |_| 1e-9),
            "constant",
        );
        refused(&afm, with_column(&afm, "deflection_m", |d| -d), "sign");
        refused(
            &tribometer,
            with_column(&tribometer, "normal_force_N", |_| 0.0),
            "normal load",
        );
        refused(
            &tribometer,
            with_column(&tribometer, "normal_force_N", |f| -f),
            "normal load",
        );
        refused(
            &tribometer,
            with_column(&tribometer, "friction_force_N", |_| 0.0),
            "constant",
        );
        // a probe that never reaches the sample: noise only
        let mut k = 0u64;
        let noise_only = with_column(&indentation, "force_N", |_| {
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((k >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e-9
        });
        refused(&indentation, noise_only, "deepest point");
        // the model fits themselves no longer panic on such data (the mismatch locator did,
        // on a zero noise level)
        let zero = with_column(&indentation, "force_N", |_| 0.0);
        let _ = crate::diagnose(&indentation.case, &zero);
    }

    #[test]
    fn bounds_in_linear_and_log_scale() {
        assert!(at_bound(1.0, 1.0, 2e11, true));
        assert!(at_bound(2.0, 0.0, 2.0, false));
        assert!(!at_bound(1.5, 0.0, 2.0, false));
        assert!(!at_bound(70e9, 1.0, 1e13, true));
    }
}
