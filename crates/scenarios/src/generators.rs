//! Deterministic particle generators.

use tribodem_geometry::Vector;

pub use tribodem_geometry::random::SplitMix64;

/// Centres (m) and radii (m) of a jittered square lattice (see `ParticleSpec::JitteredLattice`).
pub fn jittered_lattice(
    origin: Vector,
    columns: u32,
    rows: u32,
    spacing: f64,
    diameter: (f64, f64),
    seed: u64,
) -> Vec<(Vector, f64)> {
    let mut rng = SplitMix64::new(seed);
    let mut out = Vec::with_capacity((columns * rows) as usize);
    for j in 0..rows {
        for i in 0..columns {
            let d = diameter.0 + (diameter.1 - diameter.0) * rng.uniform();
            let gap = spacing - d;
            let x = (i as f64 + 0.5) * spacing + (rng.uniform() - 0.5) * gap;
            let y = (j as f64 + 0.5) * spacing + (rng.uniform() - 0.5) * gap;
            out.push((origin + Vector::new(x, y), 0.5 * d));
        }
    }
    out
}

/// Centres (m) and radii (m) of a hexagonal (triangular) lattice (see
/// `ParticleSpec::HexagonalLattice`): row j at y = origin.y + r_max + j·A√3/2, odd rows
/// shifted by A/2; one uniform draw per site for the radius, in order i fastest; sites whose
/// centre lies in a cut-out box are left out (after the draw, so a cut-out does not change
/// the other radii).
pub fn hexagonal_lattice(
    origin: Vector,
    columns: u32,
    rows: u32,
    spacing: f64,
    radius: (f64, f64),
    seed: u64,
    cutouts: &[(Vector, Vector)],
) -> Vec<(Vector, f64)> {
    let mut rng = SplitMix64::new(seed);
    let mut out = Vec::with_capacity((columns * rows) as usize);
    let row_height = spacing * 3f64.sqrt() / 2.0;
    for j in 0..rows {
        let shift = if j % 2 == 1 { 0.5 * spacing } else { 0.0 };
        for i in 0..columns {
            let r = radius.0 + (radius.1 - radius.0) * rng.uniform();
            let x = origin
                + Vector::new(
                    radius.1 + shift + i as f64 * spacing,
                    radius.1 + j as f64 * row_height,
                );
            let cut = cutouts
                .iter()
                .any(|(lo, hi)| x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y);
            if !cut {
                out.push((x, r));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first particles of the shared benchmark's data file (gen_data.py, seed 20240607,
    /// A = 1.25, d ∈ [0.8, 1.2]; columns id, type, diameter, density, x, y, z): particle 1
    /// has d = 0.95707098266240931 at (0.48898074537036956, 0.769396454813432).
    #[test]
    #[allow(
        clippy::excessive_precision,
        reason = "digits as printed in the data file"
    )]
    fn reproduces_the_benchmark_generator() {
        let p = jittered_lattice(Vector::ZERO, 400, 50, 1.25, (0.8, 1.2), 20240607);
        assert_eq!(p.len(), 20_000);
        assert_eq!(2.0 * p[0].1, 0.95707098266240931);
        assert_eq!(p[0].0, Vector::new(0.48898074537036956, 0.769396454813432));
        assert_eq!(2.0 * p[1].1, 0.86831055566964155);
        assert_eq!(p[1].0, Vector::new(1.799115587488628, 0.68609395272333995));
        // total mass with areal density 1: 15862.12285 (data file header)
        let mass: f64 = p.iter().map(|(_, r)| std::f64::consts::PI * r * r).sum();
        assert!((mass - 15862.12285).abs() < 1e-4, "{mass}");
    }

    #[test]
    fn hexagonal_lattice_has_six_touching_neighbours_inside() {
        let p = hexagonal_lattice(Vector::ZERO, 5, 5, 2.0, (1.0, 1.0), 1, &[]);
        let centre = p[12].0; // row 2, column 2
        let touching = p
            .iter()
            .filter(|(x, _)| ((*x - centre).length() - 2.0).abs() < 1e-12)
            .count();
        assert_eq!(touching, 6);
        let cut = hexagonal_lattice(Vector::ZERO, 5, 5, 2.0, (1.0, 1.0), 1, &[(centre, centre)]);
        assert_eq!(cut.len(), 24);
    }
}
