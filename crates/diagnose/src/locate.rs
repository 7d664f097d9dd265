//! Where the model and the recording disagree: windows of the residual whose mean is
//! significant given the noise level σ and its integrated correlation time τ (samples), so
//! that correlated noise does not pass for an effect (a window of L samples holds L/τ
//! independent ones).

use serde::Serialize;

/// A located mismatch.
#[derive(Clone, Debug, Serialize)]
pub struct Window {
    /// The channel (column) the residual is in.
    pub channel: String,
    /// The column the window is measured along.
    pub axis: String,
    /// Start along the axis.
    pub start: f64,
    /// End along the axis.
    pub end: f64,
    /// Phase of the test.
    pub phase: String,
    /// |mean residual| / its standard error (a z-score that accounts for correlation).
    pub significance: f64,
    /// Mean residual in the window (channel units).
    pub mean_residual: f64,
    /// Sample-time span (s).
    pub time: (f64, f64),
}

/// The smallest significance a window is reported with.
pub const Z_LOCATE: f64 = 5.0;

/// Samples either side of a phase boundary left out of the running means: where the model
/// jumps (an AFM tip snapping into or off contact), a jump placed a few samples early or
/// late (thermal noise triggers a snap before the instability; a sampled record places it
/// to a sample) leaves a residual of the jump's size that is not a finding.
pub const BOUNDARY_SAMPLES: usize = 8;

/// Windows along the sample order: within each run of one phase, a running mean over L
/// samples whose z-score exceeds `Z_LOCATE`; consecutive marked samples form a window.
#[expect(
    clippy::too_many_arguments,
    reason = "the channel, its samples, the residuals and the window settings"
)]
pub fn windows_in_order(
    channel: &str,
    axis_name: &str,
    axis: &[f64],
    time: &[f64],
    residual: &[f64],
    weights: &[f64],
    phases: &[&'static str],
    sigma: f64,
    tau: f64,
) -> Vec<Window> {
    let n = residual.len();
    let len = (n / 100).clamp(8, 400);
    let mut out = Vec::new();
    let mut start = 0;
    while start < n {
        let mut end = start;
        while end < n && phases[end] == phases[start] {
            end += 1;
        }
        let mut w = weights[start..end].to_vec();
        let edge = BOUNDARY_SAMPLES.min(w.len() / 4);
        if start > 0 {
            w[..edge].iter_mut().for_each(|x| *x = 0.0);
        }
        if end < n {
            let k = w.len();
            w[k - edge..].iter_mut().for_each(|x| *x = 0.0);
        }
        let z = running_z(&residual[start..end], &w, len, sigma, tau);
        let mut i = 0;
        while i < z.len() {
            if z[i].abs() < Z_LOCATE {
                i += 1;
                continue;
            }
            let mut j = i;
            while j < z.len() && z[j].abs() >= Z_LOCATE && z[j].signum() == z[i].signum() {
                j += 1;
            }
            let (a, b) = (start + i, start + j);
            let seg = &axis[a..b];
            let mean = residual[a..b].iter().sum::<f64>() / (b - a) as f64;
            out.push(Window {
                channel: channel.to_string(),
                axis: axis_name.to_string(),
                start: seg.iter().cloned().fold(f64::INFINITY, f64::min),
                end: seg.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                phase: phases[start].to_string(),
                significance: z[i..j].iter().fold(0.0f64, |m, v| m.max(v.abs())),
                mean_residual: mean,
                time: (time[a], time[b - 1]),
            });
            i = j;
        }
        start = end;
    }
    out
}

/// A z-score that is not a number (a zero noise level, a zero weight) marks nothing: a
/// window is only ever opened on a finite z beyond the threshold.
fn finite_or_zero(z: f64) -> f64 {
    if z.is_finite() {
        z
    } else {
        0.0
    }
}

/// z-score of the running mean (centred, `len` samples) at each sample.
fn running_z(r: &[f64], w: &[f64], len: usize, sigma: f64, tau: f64) -> Vec<f64> {
    let n = r.len();
    let half = len / 2;
    let mut prefix = vec![0.0; n + 1];
    let mut count = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + w[i] * r[i];
        count[i + 1] = count[i] + w[i];
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            let m = count[b] - count[a];
            if m < 4.0 {
                return 0.0;
            }
            let mean = (prefix[b] - prefix[a]) / m;
            let independent = (m / tau).max(1.0);
            finite_or_zero(mean / (sigma / independent.sqrt()))
        })
        .collect()
}

/// Windows of a reciprocating test, folded over the cycles: the residual binned by stroke
/// direction and position (forward, backward strokes and reversals), and the cycle-by-cycle
/// mean of residual × slip direction (an evolution over the test), each against its
/// standard error. `input_variance` is the prediction's variance per sample from the
/// smoothed input (the load read at each position), the same in every cycle, so it adds to
/// a bin mean's variance undiminished by the cycles.
#[expect(
    clippy::too_many_arguments,
    reason = "the channel, its samples, the residuals and the window settings"
)]
pub fn windows_folded(
    channel: &str,
    position: &[f64],
    time: &[f64],
    residual: &[f64],
    weights: &[f64],
    input_variance: Option<&[f64]>,
    amplitude: f64,
    frequency: f64,
    sigma: f64,
    tau: f64,
) -> Vec<Window> {
    let bins = 40usize;
    let n = residual.len();
    let mut sum = vec![[0.0f64; 2]; bins];
    let mut cnt = vec![[0.0f64; 2]; bins];
    let mut times = vec![[(f64::INFINITY, f64::NEG_INFINITY); 2]; bins];
    let mut systematic = vec![[0.0f64; 2]; bins];
    for i in 1..n {
        let dir = usize::from(position[i] < position[i - 1]);
        let b = (((position[i] / amplitude + 1.0) / 2.0 * bins as f64) as usize).min(bins - 1);
        sum[b][dir] += weights[i] * residual[i];
        cnt[b][dir] += weights[i];
        systematic[b][dir] += weights[i] * input_variance.map_or(0.0, |v| v[i]);
        times[b][dir].0 = times[b][dir].0.min(time[i]);
        times[b][dir].1 = times[b][dir].1.max(time[i]);
    }
    let mut out = Vec::new();
    for dir in 0..2 {
        let z: Vec<f64> = (0..bins)
            .map(|b| {
                if cnt[b][dir] < 4.0 {
                    return 0.0;
                }
                let mean = sum[b][dir] / cnt[b][dir];
                let variance =
                    sigma * sigma / (cnt[b][dir] / tau).max(1.0) + systematic[b][dir] / cnt[b][dir];
                finite_or_zero(mean / variance.sqrt())
            })
            .collect();
        let mut b = 0;
        while b < bins {
            if z[b].abs() < Z_LOCATE {
                b += 1;
                continue;
            }
            let mut e = b;
            while e < bins && z[e].abs() >= Z_LOCATE && z[e].signum() == z[b].signum() {
                e += 1;
            }
            let x0 = -amplitude + 2.0 * amplitude * b as f64 / bins as f64;
            let x1 = -amplitude + 2.0 * amplitude * e as f64 / bins as f64;
            let end_zone = x0 < -0.9 * amplitude || x1 > 0.9 * amplitude;
            let phase = match (end_zone && e - b <= 4, dir) {
                (true, _) => "reversal",
                (false, 0) => "forward stroke",
                _ => "backward stroke",
            };
            let (s, c): (f64, f64) = (b..e).fold((0.0, 0.0), |acc, k| {
                (acc.0 + sum[k][dir], acc.1 + cnt[k][dir])
            });
            out.push(Window {
                channel: channel.to_string(),
                axis: "position_m".into(),
                start: x0,
                end: x1,
                phase: phase.into(),
                significance: z[b..e].iter().fold(0.0f64, |m, v| m.max(v.abs())),
                mean_residual: s / c.max(1.0),
                time: (times[b][dir].0, times[e - 1][dir].1),
            });
            b = e;
        }
    }
    // cycle by cycle: residual × direction of slip
    if n < 2 {
        return out;
    }
    // at most one cycle per sample: a cycle count from an implausible frequency must not
    // size an allocation
    let cycles = (((time[n - 1] - time[0]) * frequency).floor().max(1.0) as usize).min(n);
    let mut csum = vec![0.0; cycles];
    let mut ccnt = vec![0.0; cycles];
    for i in 1..n {
        let c = (((time[i] - time[0]) * frequency) as usize).min(cycles - 1);
        let dir = (position[i] - position[i - 1]).signum();
        csum[c] += weights[i] * residual[i] * dir;
        ccnt[c] += weights[i] * dir.abs();
    }
    let z: Vec<f64> = (0..cycles)
        .map(|c| {
            if ccnt[c] < 4.0 {
                0.0
            } else {
                finite_or_zero(csum[c] / ccnt[c] / (sigma / (ccnt[c] / tau).max(1.0).sqrt()))
            }
        })
        .collect();
    let mut c = 0;
    while c < cycles {
        if z[c].abs() < Z_LOCATE {
            c += 1;
            continue;
        }
        let mut e = c;
        while e < cycles && z[e].abs() >= Z_LOCATE && z[e].signum() == z[c].signum() {
            e += 1;
        }
        let t0 = time[0] + c as f64 / frequency;
        let t1 = time[0] + e as f64 / frequency;
        let (s, k): (f64, f64) =
            (c..e).fold((0.0, 0.0), |acc, q| (acc.0 + csum[q], acc.1 + ccnt[q]));
        out.push(Window {
            channel: channel.to_string(),
            axis: "time_s".into(),
            start: t0,
            end: t1,
            phase: format!("cycles {}–{}", c + 1, e),
            significance: z[c..e].iter().fold(0.0f64, |m, v| m.max(v.abs())),
            mean_residual: s / k.max(1.0),
            time: (t0, t1),
        });
        c = e;
    }
    out.sort_by(|a, b| b.significance.total_cmp(&a.significance));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 29: an all-zero residual with a zero noise level panicked (an empty window,
    /// `b - 1` below zero); it now marks nothing.
    #[test]
    fn zero_noise_marks_no_window() {
        let n = 500;
        let x: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let zero = vec![0.0; n];
        let w = vec![1.0; n];
        let phases = vec!["load"; n];
        assert!(windows_in_order("f", "d", &x, &x, &zero, &w, &phases, 0.0, 1.0).is_empty());
        let pos: Vec<f64> = x.iter().map(|t| (t * 0.1).sin()).collect();
        let folded = windows_folded("f", &pos, &x, &zero, &w, None, 1.0, 1e12, 0.0, 1.0);
        assert!(folded.is_empty());
    }
}
