//! The statistics of the calibration (the TBC study, section 2.2): an orthogonal L27 array,
//! Pearson correlation coefficients (eq. 6), multiple linear regression with its R², and
//! the minimum-change solve of a linear system for the inverse step.

/// The orthogonal array L27(3^13): row r has base-3 digits (a, b, c); column k is the
/// linear form u_k · (a, b, c) mod 3 over the 13 projective directions u_k of GF(3)³, so
/// every pair of columns holds each of the nine level pairs exactly three times.
pub fn l27() -> Vec<[usize; 13]> {
    const FORMS: [[usize; 3]; 13] = [
        [1, 0, 0],
        [0, 1, 0],
        [1, 1, 0],
        [1, 2, 0],
        [0, 0, 1],
        [1, 0, 1],
        [1, 0, 2],
        [0, 1, 1],
        [1, 1, 1],
        [1, 2, 2],
        [0, 1, 2],
        [1, 1, 2],
        [1, 2, 1],
    ];
    (0..27)
        .map(|r| {
            let digits = [r / 9, (r / 3) % 3, r % 3];
            std::array::from_fn(|k| {
                FORMS[k]
                    .iter()
                    .zip(digits)
                    .map(|(u, d)| u * d)
                    .sum::<usize>()
                    % 3
            })
        })
        .collect()
}

/// Pearson correlation coefficient of x and y (eq. 6); 0 when either is constant.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// Solve the square system A x = b by Gaussian elimination with partial pivoting; `None`
/// when A is singular.
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-300 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let (upper, lower) = a.split_at_mut(col + 1);
        let pivot_row = &upper[col];
        for (offset, row) in lower.iter_mut().enumerate() {
            let f = row[col] / pivot_row[col];
            for (x, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[col + 1 + offset] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Some(x)
}

/// A fitted y = b0 + Σ b_k x_k.
#[derive(Clone, Debug, PartialEq)]
pub struct Regression {
    /// Indices of the regressors (micro-parameters) used.
    pub regressors: Vec<usize>,
    /// Intercept b0.
    pub intercept: f64,
    /// Coefficients b_k, aligned with `regressors`.
    pub coefficients: Vec<f64>,
    /// Coefficient of determination R².
    pub r_squared: f64,
}

impl Regression {
    /// Predicted y at the full parameter vector `x`.
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.intercept
            + self
                .regressors
                .iter()
                .zip(&self.coefficients)
                .map(|(&k, b)| b * x[k])
                .sum::<f64>()
    }
}

/// Least-squares fit of y on the columns `regressors` of the rows `x` (normal equations).
pub fn regress(x: &[Vec<f64>], y: &[f64], regressors: &[usize]) -> Option<Regression> {
    let p = regressors.len() + 1;
    let row = |r: &Vec<f64>| -> Vec<f64> {
        std::iter::once(1.0)
            .chain(regressors.iter().map(|&k| r[k]))
            .collect()
    };
    let mut ata = vec![vec![0.0; p]; p];
    let mut aty = vec![0.0; p];
    for (r, &yi) in x.iter().zip(y) {
        let v = row(r);
        for i in 0..p {
            aty[i] += v[i] * yi;
            for j in 0..p {
                ata[i][j] += v[i] * v[j];
            }
        }
    }
    let beta = solve(ata, aty)?;
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let (mut ss_res, mut ss_tot) = (0.0, 0.0);
    for (r, &yi) in x.iter().zip(y) {
        let v = row(r);
        let fit: f64 = v.iter().zip(&beta).map(|(a, b)| a * b).sum();
        ss_res += (yi - fit).powi(2);
        ss_tot += (yi - mean).powi(2);
    }
    Some(Regression {
        regressors: regressors.to_vec(),
        intercept: beta[0],
        coefficients: beta[1..].to_vec(),
        r_squared: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            1.0
        },
    })
}

/// The smallest change Δ (in the metric `scale`², per unknown) with J Δ = r: Δ = S² Jᵀ
/// (J S² Jᵀ)⁻¹ r, S = diag(scale). J has one row per equation.
pub fn minimum_change(j: &[Vec<f64>], r: &[f64], scale: &[f64]) -> Option<Vec<f64>> {
    let m = r.len();
    let n = scale.len();
    let mut g = vec![vec![0.0; m]; m];
    for a in 0..m {
        for b in 0..m {
            g[a][b] = (0..n)
                .map(|k| j[a][k] * scale[k] * scale[k] * j[b][k])
                .sum();
        }
        // a small ridge keeps nearly dependent equations solvable
        g[a][a] *= 1.0 + 1e-9;
    }
    let y = solve(g, r.to_vec())?;
    Some(
        (0..n)
            .map(|k| scale[k] * scale[k] * (0..m).map(|a| j[a][k] * y[a]).sum::<f64>())
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l27_is_orthogonal() {
        let a = l27();
        assert_eq!(a.len(), 27);
        for i in 0..13 {
            for j in i + 1..13 {
                let mut counts = [[0; 3]; 3];
                for row in &a {
                    counts[row[i]][row[j]] += 1;
                }
                assert!(counts.iter().flatten().all(|&c| c == 3), "columns {i}, {j}");
            }
        }
    }

    #[test]
    fn pearson_of_a_line_is_one() {
        let x = [1.0, 2.0, 3.0, 4.0];
        let y: Vec<f64> = x.iter().map(|v| 3.0 - 2.0 * v).collect();
        assert!((pearson(&x, &y) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn regression_recovers_a_plane() {
        let x: Vec<Vec<f64>> = (0..10)
            .map(|i| vec![i as f64, (i * i % 7) as f64, 1.0])
            .collect();
        let y: Vec<f64> = x.iter().map(|r| 2.0 + 0.5 * r[0] - 3.0 * r[1]).collect();
        let fit = regress(&x, &y, &[0, 1]).unwrap();
        assert!((fit.intercept - 2.0).abs() < 1e-9);
        assert!((fit.coefficients[0] - 0.5).abs() < 1e-9);
        assert!((fit.coefficients[1] + 3.0).abs() < 1e-9);
        assert!((fit.r_squared - 1.0).abs() < 1e-12);
    }

    #[test]
    fn minimum_change_meets_the_equations() {
        let j = vec![vec![1.0, 2.0, 0.0], vec![0.0, 1.0, 1.0]];
        let d = minimum_change(&j, &[1.0, 2.0], &[1.0, 1.0, 1.0]).unwrap();
        // met up to the 1e-9 ridge
        assert!((d[0] + 2.0 * d[1] - 1.0).abs() < 1e-8);
        assert!((d[1] + d[2] - 2.0).abs() < 1e-8);
        // and it is the smallest such change: orthogonal to the null space (2, −1, 1)
        assert!((2.0 * d[0] - d[1] + d[2]).abs() < 1e-8);
    }
}
