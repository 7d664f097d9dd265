//! Dense random packings without locked-in stress, for bonded specimens (PFC's "dense
//! packing" of Potyondy & Cundall 2004, §3.2, made by energy minimisation instead of their
//! radius expansion with damping).
//!
//! Recipe, in units of r_max and with frictionless unit springs (f = δ) between the discs
//! and against the four sides of the box:
//! 1. draw radii uniform in (r_min, r_max) until their area reaches a guess of the jammed
//!    fraction, and centres uniform in the box;
//! 2. scale all radii by s and minimise the overlap energy ½ Σ δ² with FIRE (Bitzek et al.
//!    2006, PRL 97 170201) at each s, growing s by 0.5 % until the isotropic stress
//!    p/E* = Σ_c δ_c l_c / (2 A) (the contact virial with f = E* δ per unit thickness) exceeds
//!    the target, then bisecting s until p lies within a factor two of it;
//! 3. redo the draw once with the count corrected by s² so that the jammed radii are close
//!    to the drawn ones, jam again, and scale the whole packing by 1/s about the origin so
//!    that the radii are exactly the drawn ones (the discs whose centres then fall outside
//!    the box are left out);
//! 4. remove the locked-in stress: shrink every disc by half its largest overlap, so that no
//!    two discs overlap and the contacts of the jammed network become gaps of at most the
//!    overlaps (≈ 2 p/E* r), which a bond gap tolerance picks up;
//! 5. leave out the rattlers (discs with fewer than two neighbours within the contact
//!    tolerance), which no bond would hold.
//!
//! Everything is deterministic for a seed: one splitmix64 stream, serial loops in a fixed
//! order.

use crate::generators::SplitMix64;
use tribodem_geometry::Vector;

/// What to pack.
#[derive(Clone, Debug, PartialEq)]
pub struct DensePacking {
    /// Lower-left corner of the box (m).
    pub origin: Vector,
    /// Box size (m).
    pub size: Vector,
    /// Radius range (r_min, r_max) (m).
    pub radius: (f64, f64),
    /// Target isotropic stress of the jammed assembly over the contact modulus, p/E*.
    pub stress_ratio: f64,
    /// Seed of the stream.
    pub seed: u64,
}

/// A packing and how well it was made.
#[derive(Clone, Debug, PartialEq)]
pub struct Packed {
    /// Centres (m) and radii (m), in order of increasing y then x cell (the draw order).
    pub discs: Vec<(Vector, f64)>,
    /// p/E* reached before the locked-in stress was removed.
    pub stress_ratio: f64,
    /// Largest net force on a disc over the mean contact force at that state.
    pub unbalanced: f64,
    /// Area fraction of the discs in the box, rattlers left out.
    pub fraction: f64,
    /// Area fraction of the jammed assembly, rattlers included.
    pub jammed_fraction: f64,
    /// Mean number of neighbours within [`CONTACT_TOLERANCE`] per disc.
    pub coordination: f64,
    /// Rattlers left out.
    pub rattlers: usize,
}

/// Surface gap (in units of r_max) below which two discs of the final packing count as
/// touching: it covers the removed overlaps (≈ 2 p/E* r) at p/E* up to 1e-3.
pub const CONTACT_TOLERANCE: f64 = 5.0e-3;

/// Area fraction the first draw aims at (random close packing of polydisperse discs, about
/// 0.84; the second draw corrects it).
const FIRST_GUESS: f64 = 0.84;

/// Area fraction the growth starts from.
const LOOSE: f64 = 0.78;

/// FIRE's stopping test: largest net force on a disc below this share of the target
/// stress (in units where f = δ / r_max, the mean contact force at the target is about
/// p/E*).
const FORCE_TOLERANCE: f64 = 1.0e-2;

/// FIRE iterations per minimisation at most.
const MAX_FIRE_STEPS: usize = 10_000;

/// A refused packing request: the field, its value and what would be valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    /// Field name (`radius`, `size`, `stress_ratio`).
    pub field: &'static str,
    /// The value given.
    pub value: String,
    /// What would be valid.
    pub reason: String,
}

/// Refusal of an impossible packing request.
pub fn check(p: &DensePacking) -> Result<(), Refusal> {
    let (lo, hi) = p.radius;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
        return Err(Refusal {
            field: "radius",
            value: format!("{:?}", p.radius),
            reason: "needs 0 < r_min ≤ r_max (m)".into(),
        });
    }
    if !(p.size.is_finite() && p.size.x >= 4.0 * hi && p.size.y >= 4.0 * hi) {
        return Err(Refusal {
            field: "size",
            value: format!("{:?}", p.size),
            reason: format!(
                "must be finite and at least 4 r_max = {:e} m on both sides",
                4.0 * hi
            ),
        });
    }
    if !(p.stress_ratio > 0.0 && p.stress_ratio <= 1.0e-3) {
        return Err(Refusal {
            field: "stress_ratio",
            value: p.stress_ratio.to_string(),
            reason: "must lie in (0, 1e-3]: the overlaps it leaves must be small".into(),
        });
    }
    Ok(())
}

/// An upper bound on the discs of a packing (the box area over the smallest disc's area).
pub fn upper_bound(size: Vector, r_min: f64) -> f64 {
    let disc = std::f64::consts::PI * r_min * r_min;
    if disc > 0.0 {
        (size.x.abs() * size.y.abs() / disc).ceil()
    } else {
        0.0
    }
}

/// Pack the box (see the module docs). Call [`check`] first. A packing is a pure function
/// of its request and costs seconds, while a calibration builds the same specimen dozens of
/// times: the last few packings of the process are kept and handed out again.
pub fn dense_random_packing(spec: &DensePacking) -> Packed {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    /// Packings kept at most (a calibration uses one per specimen shape).
    const KEPT: usize = 32;
    static CACHE: OnceLock<Mutex<HashMap<[u64; 8], Packed>>> = OnceLock::new();
    let key = [
        spec.origin.x.to_bits(),
        spec.origin.y.to_bits(),
        spec.size.x.to_bits(),
        spec.size.y.to_bits(),
        spec.radius.0.to_bits(),
        spec.radius.1.to_bits(),
        spec.stress_ratio.to_bits(),
        spec.seed,
    ];
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(p) = cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
        return p;
    }
    let packed = pack(spec);
    if let Ok(mut c) = cache.lock() {
        if c.len() >= KEPT {
            c.clear();
        }
        c.insert(key, packed.clone());
    }
    packed
}

fn pack(spec: &DensePacking) -> Packed {
    let unit = spec.radius.1;
    let size = spec.size / unit;
    let range = (spec.radius.0 / unit, 1.0);
    let mut rng = SplitMix64::new(spec.seed);
    let mean_area = mean_disc_area(range);
    let first = (FIRST_GUESS * size.x * size.y / mean_area).round() as usize;
    let mut state = jam(draw(&mut rng, first, size, range), size, spec.stress_ratio);
    let corrected = ((first as f64) * state.scale * state.scale).round() as usize;
    if corrected != first {
        state = jam(
            draw(&mut rng, corrected, size, range),
            size,
            spec.stress_ratio,
        );
    }
    finish(state, size, unit, spec.origin)
}

/// Mean disc area for radii uniform in (a, b): π (a² + ab + b²)/3.
fn mean_disc_area((a, b): (f64, f64)) -> f64 {
    std::f64::consts::PI * (a * a + a * b + b * b) / 3.0
}

/// An assembly in units of r_max: centres, drawn radii, the radius scale.
struct Assembly {
    x: Vec<Vector>,
    r: Vec<f64>,
    scale: f64,
    stress_ratio: f64,
    unbalanced: f64,
}

fn draw(rng: &mut SplitMix64, n: usize, size: Vector, range: (f64, f64)) -> Assembly {
    let mut x = Vec::with_capacity(n);
    let mut r = Vec::with_capacity(n);
    for _ in 0..n {
        r.push(range.0 + (range.1 - range.0) * rng.uniform());
        x.push(Vector::new(size.x * rng.uniform(), size.y * rng.uniform()));
    }
    let area: f64 = r.iter().map(|r| std::f64::consts::PI * r * r).sum();
    // start at a fraction of 0.78, below jamming, where the overlaps relax in a few steps
    let scale = (LOOSE * size.x * size.y / area).sqrt();
    Assembly {
        x,
        r,
        scale,
        stress_ratio: 0.0,
        unbalanced: 0.0,
    }
}

/// Grow, then bisect, the radius scale until p/E* lies within a factor two of the target.
fn jam(mut a: Assembly, size: Vector, target: f64) -> Assembly {
    let mut below = a.scale;
    let mut above = f64::INFINITY;
    for _ in 0..200 {
        let (p, unbalanced) = minimise(&mut a, size, target);
        a.stress_ratio = p;
        a.unbalanced = unbalanced;
        if p > 0.5 * target && p < 2.0 * target {
            break;
        }
        if p < target {
            below = a.scale;
        } else {
            above = a.scale;
        }
        a.scale = if above.is_finite() {
            0.5 * (below + above)
        } else {
            below * 1.005
        };
    }
    a
}

/// Minimise the overlap energy at the current scale with FIRE; returns (p/E*, unbalanced).
fn minimise(a: &mut Assembly, size: Vector, target: f64) -> (f64, f64) {
    const DT_START: f64 = 0.05;
    const DT_MAX: f64 = 0.5;
    const ALPHA_START: f64 = 0.1;
    let n = a.x.len();
    let mut v = vec![Vector::ZERO; n];
    let mut f = vec![Vector::ZERO; n];
    let mut dt = DT_START;
    let mut alpha = ALPHA_START;
    let mut since_uphill = 0usize;
    let mut last = (0.0, 0.0);
    for _ in 0..MAX_FIRE_STEPS {
        let stats = forces(a, size, &mut f);
        let unbalanced = f.iter().map(|f| f.length()).fold(0.0, f64::max);
        let mean = if stats.contacts > 0 {
            stats.force_sum / stats.contacts as f64
        } else {
            0.0
        };
        let ratio = if mean > 0.0 { unbalanced / mean } else { 0.0 };
        last = (stats.virial / (2.0 * size.x * size.y), ratio);
        if unbalanced < FORCE_TOLERANCE * target {
            break;
        }
        let power: f64 = f.iter().zip(&v).map(|(f, v)| f.dot(*v)).sum();
        if power > 0.0 {
            let vnorm = v.iter().map(|v| v.length_squared()).sum::<f64>().sqrt();
            let fnorm = f.iter().map(|f| f.length_squared()).sum::<f64>().sqrt();
            for (v, f) in v.iter_mut().zip(&f) {
                *v = (1.0 - alpha) * *v + alpha * vnorm / fnorm * *f;
            }
            since_uphill += 1;
            if since_uphill > 5 {
                dt = (dt * 1.1).min(DT_MAX);
                alpha *= 0.99;
            }
        } else {
            v.iter_mut().for_each(|v| *v = Vector::ZERO);
            dt *= 0.5;
            alpha = ALPHA_START;
            since_uphill = 0;
        }
        for ((x, v), f) in a.x.iter_mut().zip(v.iter_mut()).zip(&f) {
            *v += dt * *f;
            *x += dt * *v;
        }
    }
    last
}

struct ForceStats {
    contacts: usize,
    force_sum: f64,
    virial: f64,
}

/// Unit-spring forces (f = δ) on every disc from the others and the box sides.
fn forces(a: &Assembly, size: Vector, f: &mut [Vector]) -> ForceStats {
    f.iter_mut().for_each(|f| *f = Vector::ZERO);
    let mut stats = ForceStats {
        contacts: 0,
        force_sum: 0.0,
        virial: 0.0,
    };
    let s = a.scale;
    let grid = Grid::new(&a.x, size, 2.0 * s * max_of(&a.r));
    grid.for_each_pair(|i, j| {
        let d = a.x[j] - a.x[i];
        let dist = d.length();
        let overlap = s * (a.r[i] + a.r[j]) - dist;
        if overlap > 0.0 && dist > 0.0 {
            let push = overlap / dist * d;
            f[i] -= push;
            f[j] += push;
            stats.contacts += 1;
            stats.force_sum += overlap;
            stats.virial += overlap * dist;
        }
    });
    for (i, x) in a.x.iter().enumerate() {
        let r = s * a.r[i];
        for (gap, normal) in [
            (x.x, Vector::X),
            (size.x - x.x, -Vector::X),
            (x.y, Vector::Y),
            (size.y - x.y, -Vector::Y),
        ] {
            let overlap = r - gap;
            if overlap > 0.0 {
                f[i] += overlap * normal;
                stats.contacts += 1;
                stats.force_sum += overlap;
                stats.virial += overlap * gap.max(0.0);
            }
        }
    }
    stats
}

fn max_of(r: &[f64]) -> f64 {
    r.iter().copied().fold(0.0, f64::max)
}

/// Scale back to the drawn radii, remove the locked-in overlaps and the rattlers, and
/// return SI values.
fn finish(a: Assembly, size: Vector, unit: f64, origin: Vector) -> Packed {
    let inside: Vec<usize> = (0..a.x.len())
        .filter(|&i| {
            let x = a.x[i] / a.scale;
            x.x >= 0.0 && x.x <= size.x && x.y >= 0.0 && x.y <= size.y
        })
        .collect();
    let x: Vec<Vector> = inside.iter().map(|&i| a.x[i] / a.scale).collect();
    let mut r: Vec<f64> = inside.iter().map(|&i| a.r[i]).collect();
    relax(&x, &mut r, size);
    let neighbours = count_neighbours(&x, &r, size);
    let keep: Vec<usize> = (0..x.len()).filter(|&i| neighbours[i] >= 2).collect();
    let discs: Vec<(Vector, f64)> = keep
        .iter()
        .map(|&i| (origin + x[i] * unit, r[i] * unit))
        .collect();
    let kept_x: Vec<Vector> = keep.iter().map(|&i| x[i]).collect();
    let kept_r: Vec<f64> = keep.iter().map(|&i| r[i]).collect();
    let kept_neighbours = count_neighbours(&kept_x, &kept_r, size);
    let area = |r: &[f64]| r.iter().map(|r| std::f64::consts::PI * r * r).sum::<f64>();
    Packed {
        discs,
        stress_ratio: a.stress_ratio,
        unbalanced: a.unbalanced,
        fraction: area(&kept_r) / (size.x * size.y),
        jammed_fraction: area(&r) / (size.x * size.y),
        coordination: kept_neighbours.iter().sum::<usize>() as f64 / keep.len().max(1) as f64,
        rattlers: x.len() - keep.len(),
    }
}

/// Gap (units of r_max) left between discs that touch after the relaxation.
const ROUND_OFF: f64 = 1.0e-12;

/// Shrink every disc by half its largest overlap with another (and by its whole overlap
/// with a side), so that nothing overlaps.
fn relax(x: &[Vector], r: &mut [f64], size: Vector) {
    let mut shrink: Vec<f64> = (0..x.len())
        .map(|i| {
            let p = x[i];
            let wall = [p.x, size.x - p.x, p.y, size.y - p.y]
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            (r[i] - wall + ROUND_OFF).max(0.0)
        })
        .collect();
    let grid = Grid::new(x, size, 2.0 * max_of(r));
    grid.for_each_pair(|i, j| {
        // pairs touching to within round-off count as overlapping, so that the conversion
        // to metres leaves none
        let overlap = r[i] + r[j] - (x[j] - x[i]).length() + ROUND_OFF;
        if overlap > 0.0 {
            shrink[i] = shrink[i].max(0.5 * overlap);
            shrink[j] = shrink[j].max(0.5 * overlap);
        }
    });
    for (r, s) in r.iter_mut().zip(&shrink) {
        *r -= s;
    }
}

/// Neighbours within [`CONTACT_TOLERANCE`] of each disc.
fn count_neighbours(x: &[Vector], r: &[f64], size: Vector) -> Vec<usize> {
    let mut count = vec![0usize; x.len()];
    let grid = Grid::new(x, size, 2.0 * max_of(r) + CONTACT_TOLERANCE);
    grid.for_each_pair(|i, j| {
        if (x[j] - x[i]).length() - r[i] - r[j] <= CONTACT_TOLERANCE {
            count[i] += 1;
            count[j] += 1;
        }
    });
    count
}

/// A uniform cell grid over the box for the pair searches (cells at least the interaction
/// range; points outside the box are clamped into the border cells).
struct Grid {
    columns: usize,
    rows: usize,
    /// Points of each cell, cell-major, with `start[c]..start[c + 1]` the range of cell c.
    start: Vec<usize>,
    points: Vec<usize>,
}

impl Grid {
    fn new(x: &[Vector], size: Vector, range: f64) -> Self {
        let cell = range.max(1e-12);
        let columns = ((size.x / cell).floor() as usize).max(1);
        let rows = ((size.y / cell).floor() as usize).max(1);
        let cell_of = |p: Vector| {
            let i = ((p.x / size.x * columns as f64).floor().max(0.0) as usize).min(columns - 1);
            let j = ((p.y / size.y * rows as f64).floor().max(0.0) as usize).min(rows - 1);
            j * columns + i
        };
        let cells: Vec<usize> = x.iter().map(|p| cell_of(*p)).collect();
        let mut start = vec![0usize; columns * rows + 1];
        for &c in &cells {
            start[c + 1] += 1;
        }
        for c in 0..columns * rows {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut points = vec![0usize; x.len()];
        for (i, &c) in cells.iter().enumerate() {
            points[fill[c]] = i;
            fill[c] += 1;
        }
        Self {
            columns,
            rows,
            start,
            points,
        }
    }

    /// Every unordered pair in the same or adjacent cells, once, in a fixed order.
    fn for_each_pair(&self, mut visit: impl FnMut(usize, usize)) {
        for j in 0..self.rows {
            for i in 0..self.columns {
                let c = j * self.columns + i;
                let own = &self.points[self.start[c]..self.start[c + 1]];
                for (k, &a) in own.iter().enumerate() {
                    for &b in &own[k + 1..] {
                        visit(a, b);
                    }
                }
                // half the neighbourhood: east, north-west, north, north-east
                for (di, dj) in [(1i64, 0i64), (-1, 1), (0, 1), (1, 1)] {
                    let (ni, nj) = (i as i64 + di, j as i64 + dj);
                    if ni < 0 || nj < 0 || ni >= self.columns as i64 || nj >= self.rows as i64 {
                        continue;
                    }
                    let n = nj as usize * self.columns + ni as usize;
                    let other = &self.points[self.start[n]..self.start[n + 1]];
                    for &a in own {
                        for &b in other {
                            visit(a, b);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small(seed: u64) -> DensePacking {
        DensePacking {
            origin: Vector::new(1.0e-3, 2.0e-3),
            size: Vector::new(20.0e-6, 15.0e-6),
            radius: (0.25e-6, 0.5e-6),
            stress_ratio: 1.0e-4,
            seed,
        }
    }

    #[test]
    fn a_packing_is_dense_without_overlaps_and_inside_its_box() {
        let spec = small(7);
        let p = dense_random_packing(&spec);
        assert!(p.discs.len() > 200, "{} discs", p.discs.len());
        // random close packing of discs of radii uniform in (r, 2r): φ_J ≈ 0.84 in the bulk
        // (O'Hern et al. 2003, PRE 68 011306, for bidisperse 1:1.4 discs: 0.84); the box
        // sides lower it by a few per cent in a box 40 r_max wide
        assert!(
            p.jammed_fraction > 0.80 && p.jammed_fraction < 0.86,
            "φ_J = {}",
            p.jammed_fraction
        );
        // rattlers (typically 5–12 % of the discs in 2D frictionless packings) are left out
        assert!(p.rattlers < p.discs.len() / 6, "{} rattlers", p.rattlers);
        assert!(p.fraction > 0.70, "φ = {}", p.fraction);
        // a frictionless network at jamming is isostatic, z = 2d = 4 (O'Hern et al. 2003),
        // z − 4 ∝ √p above it; measured 3.99–4.01 over five 2,800-disc packings
        assert!(
            p.coordination > 3.8 && p.coordination < 4.3,
            "z = {}",
            p.coordination
        );
        assert!(p.stress_ratio > 0.5e-4 && p.stress_ratio < 2.0e-4);
        assert!(p.unbalanced < 0.05, "unbalanced {}", p.unbalanced);
        for (k, (a, ra)) in p.discs.iter().enumerate() {
            assert!(*ra >= 0.25e-6 * 0.99 && *ra <= 0.5e-6, "radius {ra}");
            let rel = *a - spec.origin;
            assert!(rel.x >= 0.0 && rel.y >= 0.0 && rel.x <= spec.size.x && rel.y <= spec.size.y);
            for (b, rb) in &p.discs[k + 1..] {
                assert!((*b - *a).length() >= ra + rb, "overlap at {a:?}");
            }
        }
    }

    #[test]
    fn radii_stay_the_drawn_ones_up_to_the_removed_overlaps() {
        let p = dense_random_packing(&small(3));
        let shrink = p
            .discs
            .iter()
            .map(|(_, r)| *r)
            .fold(f64::INFINITY, f64::min);
        assert!(
            shrink >= 0.25e-6 * (1.0 - 4.0e-3),
            "smallest radius {shrink}"
        );
    }

    #[test]
    fn a_packing_is_isotropic() {
        // fabric tensor of the contact normals: equal eigenvalues for an isotropic packing;
        // over ~600 contacts, the deviator is a few per cent
        let p = dense_random_packing(&small(11));
        let tol = CONTACT_TOLERANCE * 0.5e-6;
        let (mut xx, mut yy, mut xy, mut n) = (0.0, 0.0, 0.0, 0.0);
        for (k, (a, ra)) in p.discs.iter().enumerate() {
            for (b, rb) in &p.discs[k + 1..] {
                let d = *b - *a;
                if d.length() - ra - rb <= tol {
                    let u = d.normalize();
                    xx += u.x * u.x;
                    yy += u.y * u.y;
                    xy += u.x * u.y;
                    n += 1.0;
                }
            }
        }
        let (xx, yy, xy) = (xx / n, yy / n, xy / n);
        let deviator = (((xx - yy) / 2.0).powi(2) + xy * xy).sqrt();
        assert!(
            deviator < 0.05,
            "fabric deviator {deviator} over {n} contacts"
        );
    }

    #[test]
    fn a_seed_gives_the_same_packing_and_another_seed_another() {
        // computed twice (not from the cache), and then handed out again
        let a = pack(&small(5));
        let b = pack(&small(5));
        let c = pack(&small(6));
        assert_eq!(a, b);
        assert_ne!(a.discs, c.discs);
        assert_eq!(dense_random_packing(&small(5)), a);
        assert_eq!(dense_random_packing(&small(5)), a);
    }

    #[test]
    fn impossible_requests_are_refused() {
        let mut s = small(1);
        s.radius = (0.6e-6, 0.5e-6);
        assert_eq!(check(&s).unwrap_err().field, "radius");
        let mut s = small(1);
        s.size = Vector::new(1.0e-6, 15.0e-6);
        assert!(check(&s).unwrap_err().reason.contains("4 r_max"));
        let mut s = small(1);
        s.stress_ratio = 0.1;
        assert_eq!(check(&s).unwrap_err().field, "stress_ratio");
        assert!(check(&small(1)).is_ok());
    }
}
