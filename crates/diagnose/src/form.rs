//! Model-form check of an indentation diagnosis: does the baseline's force–depth law have the
//! recording's form at all?
//!
//! A mechanism is read from what the baseline misses, so it is only as good as the baseline's
//! form. A 2D DEM bead is a line contact on discs whose force jumps as they touch and slip,
//! a sphere on a homogeneous half-space is Hertzian (Johnson 1985, eq. 4.22); fitted to each
//! other, the difference of form is taken up by mechanisms and instrument terms, and a work
//! of adhesion read through the wrong contact geometry can come out ten times off with a
//! narrow interval.
//!
//! Out of contact the recording is only the instrument: offset and drift, a straight line in
//! time, whose residual is the load cell's noise, measured there without any contact model
//! (a fit of the wrong form also bends its offset and drift, so its own residual out of
//! contact is no measure of the noise). Both baselines follow a noise-free depth path (the
//! fitted ramp, the simulated path), so in contact a model of the right form leaves the same
//! noise. The check is the ratio of the fit's residual RMS in contact to that noise: above
//! [`FORM_RATIO`] the model does not describe the contact, and no mechanism can be read from
//! what it misses.

use serde::Serialize;

/// In-contact over out-of-contact residual RMS beyond which the model's form is not the
/// recording's: with the 20 effective samples a verdict needs on each side, a ratio of 3 of
/// two estimates of one noise has a probability far below 10⁻⁶.
pub const FORM_RATIO: f64 = 3.0;

/// Samples needed on each side.
const MIN_SAMPLES: usize = 20;

/// The residual in contact against the residual out of contact.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct ModelForm {
    /// Residual RMS over the samples in contact (channel units).
    pub contact_rms: f64,
    /// RMS about a straight line in time of the recording out of contact: the load cell's
    /// noise.
    pub free_rms: f64,
    /// contact_rms / free_rms.
    pub ratio: f64,
    /// Whether the ratio exceeds [`FORM_RATIO`].
    pub mismatch: bool,
}

/// The check of a fit's `residual` with its `phases` (`loading`/`unloading`: in contact) and
/// weights, against the noise of the `observed` channel about a straight line in `time` out
/// of contact; None with fewer than [`MIN_SAMPLES`] weighted samples on either side.
pub fn contact_form(
    time: &[f64],
    observed: &[f64],
    residual: &[f64],
    phases: &[&str],
    weights: &[f64],
) -> Option<ModelForm> {
    let n = time
        .len()
        .min(observed.len())
        .min(residual.len())
        .min(phases.len());
    let used = |i: usize| weights[i] > 0.0;
    let touching = |i: usize| matches!(phases[i], "loading" | "unloading");
    let contact: Vec<f64> = (0..n)
        .filter(|&i| used(i) && touching(i))
        .map(|i| residual[i])
        .collect();
    let (t, y): (Vec<f64>, Vec<f64>) = (0..n)
        .filter(|&i| used(i) && !touching(i))
        .map(|i| (time[i], observed[i]))
        .unzip();
    if contact.len() < MIN_SAMPLES || t.len() < MIN_SAMPLES {
        return None;
    }
    let contact_rms = rms(&contact);
    let free_rms = rms(&about_line(&t, &y)?);
    let ratio = contact_rms / free_rms.max(f64::MIN_POSITIVE);
    Some(ModelForm {
        contact_rms,
        free_rms,
        ratio,
        mismatch: ratio > FORM_RATIO,
    })
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// The residuals of y about its least-squares line in t; None for a degenerate t.
fn about_line(t: &[f64], y: &[f64]) -> Option<Vec<f64>> {
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let stt: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    if stt.is_nan() || stt <= 0.0 {
        return None;
    }
    let b = t
        .iter()
        .zip(y)
        .map(|(a, v)| (a - mt) * (v - my))
        .sum::<f64>()
        / stt;
    Some(
        t.iter()
            .zip(y)
            .map(|(a, v)| v - my - b * (a - mt))
            .collect(),
    )
}

impl ModelForm {
    /// The sentence of a refusal: what differs and what to do.
    pub fn reason(&self, baseline: &str) -> String {
        format!(
            "model-form mismatch: in contact the {baseline} leaves a residual of {:.3e}, {:.1} times the load cell's noise out of contact ({:.3e}), so it does not have the recording's force–depth form (a 2D line contact of discs against a sphere, a layered or rough sample, a protocol other than the baseline's, such as a hold) and what it misses is not a mechanism; diagnose the recording against a model of its own form",
            self.contact_rms, self.ratio, self.free_rms
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_residual_as_large_in_contact_as_the_noise_out_of_it_is_the_right_form() {
        let time: Vec<f64> = (0..100).map(|i| i as f64 * 0.1).collect();
        let phases: Vec<&str> = (0..100)
            .map(|i| {
                if (30..70).contains(&i) {
                    "loading"
                } else {
                    "approach"
                }
            })
            .collect();
        let w = vec![1.0; 100];
        let noise: Vec<f64> = (0..100)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        // offset and drift out of contact, whatever the fit made of them
        let observed: Vec<f64> = time
            .iter()
            .zip(&noise)
            .map(|(t, n)| 5.0 + 0.3 * t + n)
            .collect();
        let f = contact_form(&time, &observed, &noise, &phases, &w).unwrap();
        assert!((f.ratio - 1.0).abs() < 0.05 && !f.mismatch, "{f:?}");
        let misfit: Vec<f64> = noise
            .iter()
            .zip(&phases)
            .map(|(n, p)| if *p == "loading" { 5.0 * n } else { 20.0 * n })
            .collect();
        let f = contact_form(&time, &observed, &misfit, &phases, &w).unwrap();
        assert!((f.ratio - 5.0).abs() < 0.25 && f.mismatch, "{f:?}");
        assert!(contact_form(
            &time[..40],
            &observed[..40],
            &noise[..40],
            &phases[..40],
            &w[..40]
        )
        .is_none());
    }
}
