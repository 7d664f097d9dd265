//! Anderson acceleration of the NLGS fixed point (Anderson 1965; Walker & Ni 2011, "Anderson
//! acceleration for fixed-point iterations", SIAM J. Numer. Anal. 49, type II).
//!
//! One NLGS sweep is a map g: r ↦ r' of all impulses. Near the solution the active set
//! settles and g is affine, with a spectral radius close to 1 on dense hyperstatic packings:
//! that slow linear tail is what costs thousands of sweeps. Anderson's method keeps the last
//! `depth` sweeps (x_i, g_i = g(x_i)), with the residuals f_i = D (g_i − x_i) weighted by the
//! contacts' Delassus diagonals D (so every component is a velocity, m/s), and starts the next
//! sweep from
//!   x⁺ = g_k − ΔG γ,  γ = argmin |f_k − ΔF γ|₂,
//! ΔF, ΔG the differences of consecutive f and g. On an affine map this is GMRES on the
//! residual; on a non-smooth one it is safeguarded: the mixed impulses are projected back onto
//! each law's admissible set (r + (0, c) in the Coulomb cone), and the history restarts when
//! |f| grows, as when the active set changes.

/// Keeps the history and mixes the impulses.
#[derive(Clone, Debug, Default)]
pub struct Anderson {
    depth: usize,
    /// D (g − x) of the last sweep.
    f_last: Vec<f64>,
    /// g of the last sweep.
    g_last: Vec<f64>,
    /// |f| of the last sweep.
    norm_last: f64,
    /// ΔF and ΔG columns, oldest first.
    df: Vec<Vec<f64>>,
    dg: Vec<Vec<f64>>,
    /// Gram matrix ΔFᵀΔF of the columns (depth × depth, row-major).
    gram: Vec<f64>,
    /// Spare columns, kept to reuse their allocations.
    spare: Vec<Vec<f64>>,
}

impl Anderson {
    /// Forget the history (a new problem) and keep `depth` sweeps.
    pub fn reset(&mut self, depth: usize) {
        self.depth = depth;
        self.f_last.clear();
        self.g_last.clear();
        self.norm_last = f64::INFINITY;
        self.restart();
    }

    fn restart(&mut self) {
        self.spare.append(&mut self.df);
        self.spare.append(&mut self.dg);
        self.gram.clear();
    }

    /// Remove the first row and column of the Gram matrix.
    fn drop_oldest_gram(&mut self) {
        let m = self.df.len() + 1;
        let mut kept = Vec::with_capacity(m * m);
        for i in 1..m {
            kept.extend_from_slice(&self.gram[i * m + 1..(i + 1) * m]);
        }
        self.gram = kept;
    }

    /// Border the Gram matrix with the dot products of a new last column.
    fn push_gram(&mut self, col: &[f64]) {
        let m = self.df.len();
        let new: Vec<f64> = self.df.iter().map(|c| dot(c, col)).collect();
        let mut g = Vec::with_capacity((m + 1) * (m + 1));
        for (row, &v) in self.gram.chunks_exact(m.max(1)).zip(&new) {
            g.extend_from_slice(row);
            g.push(v);
        }
        g.extend_from_slice(&new);
        g.push(dot(col, col));
        self.gram = g;
    }

    fn column(&mut self, n: usize) -> Vec<f64> {
        let mut c = self.spare.pop().unwrap_or_default();
        c.clear();
        c.resize(n, 0.0);
        c
    }

    /// After a sweep from `x` to `g` (weights `weight`, all of length n): the start of the
    /// next sweep, written into `g`. Returns whether it mixed (false: `g` is unchanged).
    pub fn mix(&mut self, x: &[f64], g: &mut [f64], weight: &[f64]) -> bool {
        let n = x.len();
        let mut f = self.column(n);
        for i in 0..n {
            f[i] = weight[i] * (g[i] - x[i]);
        }
        let norm = dot(&f, &f).sqrt();
        let first = self.f_last.len() != n;
        if !first {
            if norm > self.norm_last {
                // the map changed (active set) or the mixing overshot: start over from here
                self.restart();
            } else {
                let mut dfc = self.column(n);
                let mut dgc = self.column(n);
                for i in 0..n {
                    dfc[i] = f[i] - self.f_last[i];
                    dgc[i] = g[i] - self.g_last[i];
                }
                if self.df.len() == self.depth {
                    let (a, b) = (self.df.remove(0), self.dg.remove(0));
                    self.spare.push(a);
                    self.spare.push(b);
                    self.drop_oldest_gram();
                }
                self.push_gram(&dfc);
                self.df.push(dfc);
                self.dg.push(dgc);
            }
        }
        self.norm_last = norm;
        self.g_last.clear();
        self.g_last.extend_from_slice(g);
        self.f_last.clear();
        self.f_last.extend_from_slice(&f);
        self.spare.push(f);
        if self.df.is_empty() {
            return false;
        }
        let Some(gamma) = least_squares(&self.gram, &self.df, &self.f_last) else {
            self.restart();
            return false;
        };
        for (col, &gm) in self.dg.iter().zip(&gamma) {
            for i in 0..n {
                g[i] -= gm * col[i];
            }
        }
        true
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// γ minimising |f − Σ γ_j c_j| by the normal equations with the Gram matrix `gram` of the
/// columns (m ≤ a few tens), with a relative Tikhonov term for nearly dependent columns; None
/// when they are degenerate.
fn least_squares(gram: &[f64], cols: &[Vec<f64>], f: &[f64]) -> Option<Vec<f64>> {
    let m = cols.len();
    let mut a = gram.to_vec();
    let mut b: Vec<f64> = cols.iter().map(|c| dot(c, f)).collect();
    let trace: f64 = (0..m).map(|i| a[i * m + i]).sum();
    if !(trace > 0.0 && trace.is_finite()) {
        return None;
    }
    for i in 0..m {
        a[i * m + i] += 1e-10 * trace / m as f64;
    }
    cholesky_solve(&mut a, &mut b, m)?;
    Some(b)
}

/// Solve A x = b in place (A symmetric positive definite, row-major m × m).
fn cholesky_solve(a: &mut [f64], b: &mut [f64], m: usize) -> Option<()> {
    for j in 0..m {
        let mut d = a[j * m + j];
        for k in 0..j {
            d -= a[j * m + k] * a[j * m + k];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let d = d.sqrt();
        a[j * m + j] = d;
        for i in j + 1..m {
            let mut s = a[i * m + j];
            for k in 0..j {
                s -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = s / d;
        }
    }
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * m + k] * b[k];
        }
        b[i] = s / a[i * m + i];
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= a[k * m + i] * b[k];
        }
        b[i] = s / a[i * m + i];
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Jacobi on a 1D Laplacian, a slow linear fixed point (spectral radius cos(π/(n+1))).
    fn jacobi(x: &[f64], rhs: &[f64]) -> Vec<f64> {
        let n = x.len();
        (0..n)
            .map(|i| {
                let l = if i > 0 { x[i - 1] } else { 0.0 };
                let r = if i + 1 < n { x[i + 1] } else { 0.0 };
                0.5 * (rhs[i] + l + r)
            })
            .collect()
    }

    fn iterations(depth: usize, tol: f64) -> usize {
        let n = 40;
        let rhs = vec![1.0; n];
        let weight = vec![1.0; n];
        let mut x = vec![0.0; n];
        let mut aa = Anderson::default();
        aa.reset(depth);
        for k in 1..=100_000 {
            let mut g = jacobi(&x, &rhs);
            let change: f64 = g
                .iter()
                .zip(&x)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            if change < tol {
                return k;
            }
            if depth > 0 {
                aa.mix(&x, &mut g, &weight);
            }
            x = g;
        }
        usize::MAX
    }

    #[test]
    fn anderson_accelerates_a_slow_linear_fixed_point() {
        let plain = iterations(0, 1e-10);
        let mixed = iterations(10, 1e-10);
        // Jacobi on 40 unknowns needs ~ (41/π)² · 2 ln(1e10 · …) ≈ 8,000 iterations; AA(10)
        // is restarted GMRES on the same operator: well under a tenth of that
        assert!(plain > 5_000, "plain Jacobi took {plain}");
        assert!(mixed * 10 < plain, "AA(10) took {mixed} against {plain}");
    }

    #[test]
    fn least_squares_solves_a_small_system() {
        let cols = vec![vec![1.0, 0.0, 0.0], vec![0.0, 2.0, 0.0]];
        let gram = vec![1.0, 0.0, 0.0, 4.0];
        let g = least_squares(&gram, &cols, &[3.0, 4.0, 5.0]).unwrap();
        assert!(
            (g[0] - 3.0).abs() < 1e-8 && (g[1] - 2.0).abs() < 1e-8,
            "{g:?}"
        );
    }
}
