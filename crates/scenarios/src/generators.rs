//! Deterministic particle generators.

use crate::packing::{dense_random_packing, DensePacking};
use crate::spec::ParticleSpec;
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
            if !in_any_box(x, cutouts) {
                out.push((x, r));
            }
        }
    }
    out
}

/// Centres (m) and radii (m) of the free particles a site generator makes — a jittered or
/// hexagonal lattice or a dense packing, in the order the builder spawns them; `None` for
/// the other particle specs. `scenario_seed` stands in for an absent `seed`. The spec's
/// numbers are taken as they are: the builder checks them first.
pub fn generated_sites(p: &ParticleSpec, scenario_seed: u64) -> Option<Vec<(Vector, f64)>> {
    Some(match p {
        ParticleSpec::JitteredLattice {
            origin,
            columns,
            rows,
            spacing,
            diameter,
            seed,
            ..
        } => jittered_lattice(
            *origin,
            *columns,
            *rows,
            *spacing,
            *diameter,
            seed.unwrap_or(scenario_seed),
        ),
        ParticleSpec::HexagonalLattice {
            origin,
            columns,
            rows,
            spacing,
            radius,
            seed,
            cutouts,
            ..
        } => hexagonal_lattice(
            *origin,
            *columns,
            *rows,
            *spacing,
            *radius,
            seed.unwrap_or(scenario_seed),
            cutouts,
        ),
        ParticleSpec::DensePacking { cutouts, .. } => {
            dense_random_packing(&packing_request(p, scenario_seed)?)
                .discs
                .into_iter()
                .filter(|(x, _)| !in_any_box(*x, cutouts))
                .collect()
        }
        ParticleSpec::Single { .. } | ParticleSpec::ColumnarCoating { .. } => return None,
    })
}

/// The packing a `dense_packing` spec asks for; `None` for the other specs.
pub fn packing_request(p: &ParticleSpec, scenario_seed: u64) -> Option<DensePacking> {
    match p {
        ParticleSpec::DensePacking {
            origin,
            size,
            radius,
            stress_ratio,
            seed,
            ..
        } => Some(DensePacking {
            origin: *origin,
            size: *size,
            radius: *radius,
            stress_ratio: *stress_ratio,
            seed: seed.unwrap_or(scenario_seed),
        }),
        _ => None,
    }
}

/// Whether a point lies in one of the boxes ((x_min, y_min), (x_max, y_max)), edges included.
pub fn in_any_box(x: Vector, boxes: &[(Vector, Vector)]) -> bool {
    boxes
        .iter()
        .any(|(lo, hi)| x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first particles of the shared benchmark's data file (gen_data.py, seed 20240607,
    /// A = 1.25, d ∈ [0.8, 1.2]; columns id, type, diameter, density, x, y, z): particle 1
    /// has d = 0.95707098266240931 at (0.48898074537036956, 0.769396454813432).
    #[test]
    #[expect(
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

/// One particle of a generated coating: centre (m), radius (m), group (its column, from 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoatingParticle {
    /// Centre (m).
    pub position: Vector,
    /// Radius (m).
    pub radius: f64,
    /// Column number, from 1 in x.
    pub column: u32,
}

/// The parameters of [`columnar_coating`] (see `ParticleSpec::ColumnarCoating`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColumnarCoating {
    /// Lower-left corner (m).
    pub origin: Vector,
    /// Length along x (m).
    pub length: f64,
    /// Mean height (m).
    pub height: f64,
    /// Diameter range (m).
    pub diameter: (f64, f64),
    /// Column width range (m).
    pub column_width: (f64, f64),
    /// Height variation of the column heads (m).
    pub roughness: f64,
    /// Seed.
    pub seed: u64,
}

/// A columnar coating: a dense random packing of discs, cut into columns of random width
/// with rounded heads of random height.
///
/// Recipe (deterministic for a seed): column widths drawn uniformly until they fill the
/// length (a last sliver narrower than w_min/2 joins its neighbour); discs of uniform random
/// diameter deposited in sweeps from left to right, each at the lowest resting place among
/// trial abscissae just beside its left neighbour (a greedy dense packing,
/// about 0.77 of the area, no overlaps); each column's head at height h ± roughness/2 is
/// rounded by roughness/2·(2(x − x_c)/w)², and discs above it are removed.
pub fn columnar_coating(spec: &ColumnarCoating) -> Vec<CoatingParticle> {
    let mut rng = SplitMix64::new(spec.seed);
    let columns = column_bounds(spec, &mut rng);
    let heads: Vec<f64> = columns
        .iter()
        .map(|_| spec.height + spec.roughness * (rng.uniform() - 0.5))
        .collect();
    let (x, r) = deposit(spec, &mut rng);
    let mut out = Vec::with_capacity(x.len());
    for (p, radius) in x.into_iter().zip(r) {
        // a disc centred on the far edge belongs to the last column
        let c = columns
            .iter()
            .position(|&(_, b)| p.x < b)
            .unwrap_or(columns.len() - 1);
        let (a, b) = columns[c];
        let s = 2.0 * (p.x - 0.5 * (a + b)) / (b - a);
        let head = heads[c] - 0.5 * spec.roughness * s * s;
        if p.y + radius <= head {
            out.push(CoatingParticle {
                position: spec.origin + p,
                radius,
                column: c as u32 + 1,
            });
        }
    }
    out
}

/// Column intervals [a, b) along x, relative to the origin.
fn column_bounds(spec: &ColumnarCoating, rng: &mut SplitMix64) -> Vec<(f64, f64)> {
    let (w_min, w_max) = spec.column_width;
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut a = 0.0;
    while a < spec.length {
        let w = w_min + (w_max - w_min) * rng.uniform();
        let b = (a + w).min(spec.length);
        if b - a < 0.5 * w_min {
            if let Some(last) = out.last_mut() {
                last.1 = b;
                break;
            }
        }
        out.push((a, b));
        a = b;
    }
    out
}

/// A dense packing by greedy deposition: discs of random diameter placed in sweeps from left
/// to right, each at the lowest resting height over a few trial abscissae just right of its
/// left neighbour (so it nests into a valley), until the deposit reaches the highest head.
fn deposit(spec: &ColumnarCoating, rng: &mut SplitMix64) -> (Vec<Vector>, Vec<f64>) {
    const TRIALS: usize = 48;
    let (d_min, d_max) = spec.diameter;
    let top = spec.height + 0.5 * spec.roughness;
    let buckets = (spec.length / d_max).ceil() as usize + 1;
    let mut by_bucket: Vec<Vec<usize>> = vec![Vec::new(); buckets];
    let (mut x, mut r) = (Vec::<Vector>::new(), Vec::<f64>::new());
    let bucket = |px: f64| ((px / d_max).max(0.0) as usize).min(buckets - 1);
    let mut left_edge = 0.0;
    let mut rounds_without_room = 0;
    loop {
        let ri = 0.5 * (d_min + (d_max - d_min) * rng.uniform());
        let x_min = (left_edge + ri).max(ri);
        if x_min > spec.length - ri {
            left_edge = 0.0;
            rounds_without_room += 1;
            if rounds_without_room > 2 {
                break;
            }
            continue;
        }
        let rest = |px: f64| {
            let mut y = ri;
            let near = bucket(px - ri - 0.5 * d_max)..=bucket(px + ri + 0.5 * d_max);
            for &j in by_bucket[near].iter().flatten() {
                let reach = ri + r[j];
                let dx = px - x[j].x;
                if dx.abs() < reach && x[j].y + reach > y {
                    y = y.max(x[j].y + (reach * reach - dx * dx).sqrt());
                }
            }
            y
        };
        let x_max = (x_min + d_max).min(spec.length - ri);
        let x_lo = (x_min - 0.5 * d_max).max(ri);
        let (mut best_x, mut best_y) = (x_lo, f64::INFINITY);
        for k in 0..TRIALS {
            let px = x_lo + (x_max - x_lo) * k as f64 / (TRIALS - 1) as f64;
            let y = rest(px);
            if y < best_y {
                (best_x, best_y) = (px, y);
            }
        }
        if best_y - ri > top {
            left_edge = best_x + ri;
            continue;
        }
        rounds_without_room = 0;
        by_bucket[bucket(best_x)].push(x.len());
        x.push(Vector::new(best_x, best_y));
        r.push(ri);
        left_edge = best_x + ri;
    }
    (x, r)
}

#[cfg(test)]
mod coating_tests {
    use super::*;

    fn small() -> ColumnarCoating {
        ColumnarCoating {
            origin: Vector::ZERO,
            length: 1e-6,
            height: 2e-7,
            diameter: (8e-9, 12e-9),
            column_width: (210e-9, 290e-9),
            roughness: 20e-9,
            seed: 7,
        }
    }

    #[test]
    fn coating_has_no_overlaps_and_sizes_in_range() {
        let parts = columnar_coating(&small());
        assert!(parts.len() > 1000, "{}", parts.len());
        for p in &parts {
            assert!(p.radius <= 6e-9 && p.radius > 3.9e-9, "{}", p.radius);
        }
        for (i, a) in parts.iter().enumerate() {
            for b in &parts[i + 1..] {
                let gap = (a.position - b.position).length() - a.radius - b.radius;
                assert!(gap > -1e-14, "overlap {gap}");
            }
        }
    }

    #[test]
    fn columns_have_the_asked_widths_and_the_packing_is_dense() {
        let spec = small();
        let parts = columnar_coating(&spec);
        let columns = parts.iter().map(|p| p.column).max().unwrap();
        // 1 µm of 210–290 nm columns: 3 to 5 columns
        assert!((3..=5).contains(&columns), "{columns}");
        // packing fraction of the band 20–120 nm above the substrate, away from the heads
        let (lo, hi) = (20e-9, 120e-9);
        let area: f64 = parts
            .iter()
            .filter(|p| p.position.y > lo && p.position.y < hi)
            .map(|p| std::f64::consts::PI * p.radius * p.radius)
            .sum();
        let fraction = area / (spec.length * (hi - lo));
        assert!(fraction > 0.75, "packing fraction {fraction}");
        assert_eq!(parts, columnar_coating(&spec), "same seed, same coating");
    }
}
