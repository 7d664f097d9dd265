//! Small statistics: robust scale, autocorrelation and effective sample size, weighted
//! linear least squares.

/// Median (reorders `v`); 0 for an empty slice.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    *m
}

/// Robust standard deviation 1.4826 × MAD (the normal-consistent median absolute deviation).
pub fn robust_sigma(v: &[f64]) -> f64 {
    let mut w = v.to_vec();
    let m = median(&mut w);
    let mut dev: Vec<f64> = v.iter().map(|x| (x - m).abs()).collect();
    1.4826 * median(&mut dev)
}

/// Autocorrelation of `r` at lags 0..=max_lag (mean removed; weights 0 skip a sample).
pub fn autocorrelation(r: &[f64], max_lag: usize) -> Vec<f64> {
    let n = r.len();
    let mean = r.iter().sum::<f64>() / n.max(1) as f64;
    let c: Vec<f64> = r.iter().map(|x| x - mean).collect();
    let c0: f64 = c.iter().map(|x| x * x).sum();
    (0..=max_lag.min(n.saturating_sub(1)))
        .map(|k| {
            if c0 == 0.0 {
                return if k == 0 { 1.0 } else { 0.0 };
            }
            c[..n - k]
                .iter()
                .zip(&c[k..])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / c0
        })
        .collect()
}

/// Integrated autocorrelation time τ = 1 + 2 Σ ρ_k, summed over Geyer's initial positive
/// sequence (pairs ρ_{2m} + ρ_{2m+1} while positive); 1 for white noise.
pub fn integrated_time(r: &[f64]) -> f64 {
    let max_lag = (r.len() / 4).clamp(1, 2000);
    let rho = autocorrelation(r, max_lag);
    let mut tau = -1.0;
    let mut m = 0;
    while 2 * m + 1 < rho.len() {
        let pair = rho[2 * m] + rho[2 * m + 1];
        if pair <= 0.0 {
            break;
        }
        tau += 2.0 * pair;
        m += 1;
    }
    tau.max(1.0)
}

/// Weighted linear least squares: β minimising Σ w_i (y_i − Σ_j β_j A_j,i)². Columns are
/// scaled to unit RMS and a tiny ridge keeps collinear instrument terms (an offset and a
/// crosstalk of a near-constant load) from blowing up.
pub fn least_squares(columns: &[Vec<f64>], y: &[f64], w: &[f64]) -> Vec<f64> {
    let m = columns.len();
    if m == 0 {
        return Vec::new();
    }
    let scale: Vec<f64> = columns
        .iter()
        .map(|c| {
            let s = (c.iter().zip(w).map(|(v, wi)| wi * v * v).sum::<f64>()
                / w.iter().sum::<f64>().max(1e-300))
            .sqrt();
            if s > 0.0 {
                s
            } else {
                1.0
            }
        })
        .collect();
    let mut ata = vec![vec![0.0; m]; m];
    let mut aty = vec![0.0; m];
    for i in 0..y.len() {
        if w[i] == 0.0 {
            continue;
        }
        for j in 0..m {
            let aj = columns[j][i] / scale[j] * w[i];
            aty[j] += aj * y[i];
            for k in 0..m {
                ata[j][k] += aj * columns[k][i] / scale[k];
            }
        }
    }
    let trace: f64 = (0..m).map(|j| ata[j][j]).sum::<f64>() / m as f64;
    for (j, row) in ata.iter_mut().enumerate() {
        row[j] += 1e-10 * trace.max(1e-300);
    }
    let beta = solve(ata, aty).unwrap_or_else(|| vec![0.0; m]);
    beta.iter().zip(&scale).map(|(b, s)| b / s).collect()
}

/// Solve a small dense system by Gaussian elimination with partial pivoting.
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c].clone();
        for r in c + 1..n {
            let f = a[r][c] / pivot[c];
            for (x, p) in a[r].iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
}

/// Inverse of a small symmetric positive matrix (None when singular).
pub fn inverse(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let mut cols = Vec::with_capacity(n);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        cols.push(solve(a.to_vec(), e)?);
    }
    Some(
        (0..n)
            .map(|i| (0..n).map(|j| cols[j][i]).collect())
            .collect(),
    )
}

/// An orthonormal basis of `columns` under the inner product Σ wᵢ aᵢ bᵢ (modified
/// Gram–Schmidt, each column orthogonalised twice); a column that keeps less than 1e-9 of
/// its norm is dependent on the others and dropped.
pub fn orthonormal_basis(columns: &[Vec<f64>], w: &[f64]) -> Vec<Vec<f64>> {
    let dot = |a: &[f64], b: &[f64]| -> f64 {
        a.iter().zip(b).zip(w).map(|((x, y), wi)| wi * x * y).sum()
    };
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for c in columns {
        let norm = dot(c, c).sqrt();
        if norm == 0.0 || !norm.is_finite() {
            continue;
        }
        let mut v = c.clone();
        for _ in 0..2 {
            for q in &basis {
                let k = dot(q, &v);
                for (x, y) in v.iter_mut().zip(q) {
                    *x -= k * y;
                }
            }
        }
        let left = dot(&v, &v).sqrt();
        if left > 1e-9 * norm {
            v.iter_mut().for_each(|x| *x /= left);
            basis.push(v);
        }
    }
    basis
}

/// `y` less its weighted projection on the orthonormal `basis` (of [`orthonormal_basis`]).
pub fn project_out(basis: &[Vec<f64>], w: &[f64], mut y: Vec<f64>) -> Vec<f64> {
    for q in basis {
        let c: f64 = q.iter().zip(&y).zip(w).map(|((a, b), wi)| wi * a * b).sum();
        y.iter_mut().zip(q).for_each(|(v, a)| *v -= c * a);
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_recovers_a_line() {
        let x: Vec<f64> = (0..100).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 2.0 + 0.5 * v).collect();
        let beta = least_squares(&[vec![1.0; 100], x], &y, &[1.0; 100]);
        assert!(
            (beta[0] - 2.0).abs() < 1e-6 && (beta[1] - 0.5).abs() < 1e-8,
            "{beta:?}"
        );
    }

    #[test]
    fn projection_on_the_orthonormal_basis_is_the_least_squares_residual() {
        // three columns, one of them dependent (dropped); a spike weighted out
        let n = 200;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let columns = vec![
            vec![1.0; n],
            t.clone(),
            t.iter().map(|x| 3.0 - 2.0 * x).collect(),
            t.iter().map(|x| (7.0 * x).sin()).collect(),
        ];
        let mut w = vec![1.0; n];
        w[17] = 0.0;
        let y: Vec<f64> = t.iter().map(|x| x * x + 0.1 * (3.0 * x).cos()).collect();
        let basis = orthonormal_basis(&columns, &w);
        assert_eq!(basis.len(), 3, "the dependent column is dropped");
        let projected = project_out(&basis, &w, y.clone());
        let beta = least_squares(&columns, &y, &w);
        for i in 0..n {
            let fit: f64 = columns.iter().zip(&beta).map(|(c, b)| c[i] * b).sum();
            assert!((projected[i] - (y[i] - fit)).abs() < 1e-8, "sample {i}");
        }
    }

    #[test]
    fn integrated_time_of_ar1_noise_is_one_plus_rho_over_one_minus_rho() {
        // AR(1) with ρ = 0.8 from a fixed LCG: τ = 1.8/0.2 = 9 (±20 % for 20,000 samples)
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut x = 0.0;
        let r: Vec<f64> = (0..20000)
            .map(|_| {
                x = 0.8 * x + next();
                x
            })
            .collect();
        let tau = integrated_time(&r);
        assert!((tau - 9.0).abs() < 1.8, "{tau}");
        let white: Vec<f64> = (0..20000).map(|_| next()).collect();
        assert!((integrated_time(&white) - 1.0).abs() < 0.2);
    }
}
