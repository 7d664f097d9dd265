//! Levenberg–Marquardt on a few nonlinear parameters, with the linear (instrument) terms
//! projected out at every evaluation (variable projection, Golub & Pereyra 1973), box bounds,
//! log-scaled positive parameters and a forward-difference Jacobian evaluated in parallel.
//!
//! Written here rather than taken from `levenberg-marquardt` (nalgebra): the problems have
//! at most eight nonlinear parameters and need bounds and a projected residual, which that
//! crate does not offer; the whole solver is the 80 lines below.

use crate::stats::{inverse, solve};
use rayon::prelude::*;

/// A nonlinear parameter.
#[derive(Clone, Debug)]
pub struct Param {
    /// Name (a vocabulary name for mechanism parameters).
    pub name: &'static str,
    /// Starting value (SI).
    pub initial: f64,
    /// Lower bound (SI).
    pub lower: f64,
    /// Upper bound (SI).
    pub upper: f64,
    /// Fit ln(value) instead of the value (positive parameters spanning decades).
    pub log: bool,
    /// Typical change (SI) for the finite differences of a linear-scale parameter.
    pub scale: f64,
    /// The value at which the mechanism it belongs to does nothing, if there is one.
    pub neutral: Option<f64>,
}

impl Param {
    /// The contact point of a load–unload test: a depth shift within ±`max_depth` (m).
    pub fn contact_point(max_depth: f64) -> Param {
        Param {
            name: "contact_point",
            initial: 0.0,
            lower: -max_depth,
            upper: max_depth,
            log: false,
            scale: max_depth * 1e-2,
            neutral: None,
        }
    }

    /// A positive parameter fitted on a log scale, with no neutral value.
    pub fn positive(name: &'static str, initial: f64, lower: f64, upper: f64) -> Param {
        Param {
            name,
            initial,
            lower,
            upper,
            log: true,
            scale: 1.0,
            neutral: None,
        }
    }

    /// The same parameter with the value at which its mechanism does nothing.
    pub fn neutral_at(self, value: f64) -> Param {
        Param {
            neutral: Some(value),
            ..self
        }
    }

    fn to_internal(&self, v: f64) -> f64 {
        if self.log {
            v.max(1e-300).ln()
        } else {
            v / self.scale
        }
    }
    fn to_value(&self, u: f64) -> f64 {
        let v = if self.log { u.exp() } else { u * self.scale };
        v.clamp(self.lower, self.upper)
    }
}

/// Result of a fit.
#[derive(Clone, Debug)]
pub struct FitResult {
    /// Fitted values (SI).
    pub values: Vec<f64>,
    /// One-sigma uncertainties (SI), from the Jacobian, not yet inflated for correlation.
    pub sigmas: Vec<f64>,
    /// Weighted residual sum of squares.
    pub rss: f64,
    /// Iterations taken.
    pub iterations: usize,
}

/// Minimise Σ r_i² over `params` from `start` (SI values); `residual` returns the weighted
/// residual vector for SI values.
pub fn levenberg_marquardt<F>(
    params: &[Param],
    start: &[f64],
    residual: F,
    max_iter: usize,
) -> FitResult
where
    F: Fn(&[f64]) -> Vec<f64> + Sync,
{
    let p = params.len();
    let values =
        |u: &[f64]| -> Vec<f64> { params.iter().zip(u).map(|(q, x)| q.to_value(*x)).collect() };
    let mut u: Vec<f64> = params
        .iter()
        .zip(start)
        .map(|(q, v)| q.to_internal(v.clamp(q.lower, q.upper)))
        .collect();
    let mut r = residual(&values(&u));
    let mut rss = sum_sq(&r);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut jac: Vec<Vec<f64>> = Vec::new();
    for it in 0..max_iter {
        iterations = it + 1;
        jac = jacobian(params, &u, &r, &values, &residual);
        let (jtj, jtr) = normal_equations(&jac, &r);
        let mut improved = false;
        for _ in 0..12 {
            let mut a = jtj.clone();
            for j in 0..p {
                a[j][j] += lambda * jtj[j][j].max(1e-12);
            }
            let Some(step) = solve(a, jtr.iter().map(|g| -g).collect()) else {
                break;
            };
            let trial: Vec<f64> = u.iter().zip(&step).map(|(x, s)| x + s).collect();
            let trial: Vec<f64> = params
                .iter()
                .zip(&trial)
                .map(|(q, x)| q.to_internal(q.to_value(*x)))
                .collect();
            let rt = residual(&values(&trial));
            let rss_t = sum_sq(&rt);
            if rss_t.is_finite() && rss_t < rss {
                let gain = (rss - rss_t) / rss.max(1e-300);
                u = trial;
                r = rt;
                rss = rss_t;
                lambda = (lambda / 3.0).max(1e-9);
                improved = gain > 1e-10;
                break;
            }
            lambda *= 8.0;
        }
        if !improved {
            break;
        }
    }
    if jac.is_empty() && p > 0 {
        jac = jacobian(params, &u, &r, &values, &residual);
    }
    let (mut jtj, _) = normal_equations(&jac, &r);
    // a parameter the data does not constrain leaves JᵀJ singular: a tiny ridge keeps the
    // others' uncertainties finite (its own comes out huge, as it should)
    let largest = (0..p).map(|j| jtj[j][j]).fold(0.0f64, f64::max);
    for (j, row) in jtj.iter_mut().enumerate() {
        row[j] += 1e-12 * largest.max(1e-300);
    }
    let n = r.len().max(p + 1);
    let s2 = rss / (n - p) as f64;
    let cov = inverse(&jtj);
    let v = values(&u);
    let sigmas = (0..p)
        .map(|j| {
            let var_u = cov
                .as_ref()
                .map_or(f64::INFINITY, |c| (c[j][j] * s2).max(0.0));
            // back to SI: d value / d u
            let dv = if params[j].log { v[j] } else { params[j].scale };
            var_u.sqrt() * dv
        })
        .collect();
    FitResult {
        values: v,
        sigmas,
        rss,
        iterations,
    }
}

fn sum_sq(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

fn jacobian<F, V>(
    params: &[Param],
    u: &[f64],
    r0: &[f64],
    values: &V,
    residual: &F,
) -> Vec<Vec<f64>>
where
    F: Fn(&[f64]) -> Vec<f64> + Sync,
    V: Fn(&[f64]) -> Vec<f64> + Sync,
{
    (0..params.len())
        .into_par_iter()
        .map(|j| {
            let mut h = 1e-6 * u[j].abs().max(1.0);
            let mut up = u.to_vec();
            up[j] += h;
            // at an upper bound, difference backwards
            if params[j].to_value(up[j]) == params[j].to_value(u[j]) {
                h = -h;
                up[j] = u[j] + h;
            }
            let r = residual(&values(&up));
            r.iter().zip(r0).map(|(a, b)| (a - b) / h).collect()
        })
        .collect()
}

fn normal_equations(jac: &[Vec<f64>], r: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let p = jac.len();
    let mut jtj = vec![vec![0.0; p]; p];
    let mut jtr = vec![0.0; p];
    for a in 0..p {
        jtr[a] = jac[a].iter().zip(r).map(|(x, y)| x * y).sum();
        for b in 0..=a {
            let s: f64 = jac[a].iter().zip(&jac[b]).map(|(x, y)| x * y).sum();
            jtj[a][b] = s;
            jtj[b][a] = s;
        }
    }
    (jtj, jtr)
}

/// Golden-section refinement of parameter `j` between `lo` and `hi` (SI) with the others
/// fixed: for a parameter whose effect is a discontinuity (where a probe snaps off), which a
/// gradient does not see.
pub fn golden_refine<F>(values: &mut [f64], j: usize, lo: f64, hi: f64, log: bool, objective: F)
where
    F: Fn(&[f64]) -> f64,
{
    type Map = fn(f64) -> f64;
    let (to, from): (Map, Map) = if log {
        (f64::ln, f64::exp)
    } else {
        (|x| x, |x| x)
    };
    let (mut a, mut b) = (to(lo), to(hi));
    let g = 0.618_033_988_75;
    let eval = |x: f64, v: &mut [f64]| {
        v[j] = from(x);
        objective(v)
    };
    let mut v = values.to_vec();
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (eval(c, &mut v), eval(d, &mut v));
    for _ in 0..40 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = eval(c, &mut v);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = eval(d, &mut v);
        }
    }
    let best = if fc < fd { c } else { d };
    let current = objective(values);
    let candidate = eval(best, &mut v);
    if candidate < current {
        values[j] = from(best);
    }
}

/// Nelder–Mead simplex polish (derivative-free) from `start` (SI), for objectives with
/// discontinuities (a snap-in or snap-off that moves with the parameters) where the
/// finite-difference Jacobian of Levenberg–Marquardt is unreliable. Returns SI values.
pub fn nelder_mead<F>(params: &[Param], start: &[f64], objective: F, evaluations: usize) -> Vec<f64>
where
    F: Fn(&[f64]) -> f64,
{
    let p = params.len();
    let values =
        |u: &[f64]| -> Vec<f64> { params.iter().zip(u).map(|(q, x)| q.to_value(*x)).collect() };
    let f = |u: &[f64]| objective(&values(u));
    let u0: Vec<f64> = params
        .iter()
        .zip(start)
        .map(|(q, v)| q.to_internal(*v))
        .collect();
    let mut simplex: Vec<(Vec<f64>, f64)> = vec![(u0.clone(), f(&u0))];
    for j in 0..p {
        let mut u = u0.clone();
        u[j] += if params[j].log { 0.05 } else { 1.0 };
        let fu = f(&u);
        simplex.push((u, fu));
    }
    let mut used = p + 1;
    while used < evaluations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let centroid: Vec<f64> = (0..p)
            .map(|j| simplex[..p].iter().map(|s| s.0[j]).sum::<f64>() / p as f64)
            .collect();
        let worst = simplex[p].clone();
        let along = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&worst.0)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        let reflected = along(1.0);
        let fr = f(&reflected);
        used += 1;
        if fr < simplex[0].1 {
            let expanded = along(2.0);
            let fe = f(&expanded);
            used += 1;
            simplex[p] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[p - 1].1 {
            simplex[p] = (reflected, fr);
        } else {
            let contracted = along(-0.5);
            let fc = f(&contracted);
            used += 1;
            if fc < worst.1 {
                simplex[p] = (contracted, fc);
            } else {
                let best = simplex[0].0.clone();
                for s in simplex.iter_mut().skip(1) {
                    s.0 = best
                        .iter()
                        .zip(&s.0)
                        .map(|(b, x)| b + 0.5 * (x - b))
                        .collect();
                    s.1 = f(&s.0);
                    used += 1;
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    values(&simplex[0].0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_an_exponential_decay() {
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
        let y: Vec<f64> = t.iter().map(|x| 3.0 * (-x / 2.5).exp()).collect();
        let params = [
            Param {
                name: "a",
                initial: 1.0,
                lower: 0.0,
                upper: 10.0,
                log: false,
                scale: 1.0,
                neutral: None,
            },
            Param {
                name: "tau",
                initial: 0.5,
                lower: 1e-3,
                upper: 100.0,
                log: true,
                scale: 1.0,
                neutral: None,
            },
        ];
        let fit = levenberg_marquardt(
            &params,
            &[1.0, 0.5],
            |v| {
                t.iter()
                    .zip(&y)
                    .map(|(x, yy)| v[0] * (-x / v[1]).exp() - yy)
                    .collect()
            },
            100,
        );
        assert!(
            (fit.values[0] - 3.0).abs() < 1e-6 && (fit.values[1] - 2.5).abs() < 1e-6,
            "{:?}",
            fit.values
        );
    }
}
