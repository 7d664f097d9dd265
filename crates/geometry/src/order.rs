//! A spatial order for particles, so that particles near each other in space are near each
//! other in the arrays.
//!
//! The explicit solver's contact kernel splits the particles into work items of consecutive
//! indices; a contact whose two particles lie in different items has its reaction added in a
//! second pass. In the order of a row-by-row lattice of a wide box (the shared 2D settling
//! benchmark: 400 columns, 50 rows), each boundary between two items runs along a whole row,
//! and 28 % of the settled pile's listed pairs crossed one. Ordered in strips across the long
//! side, a boundary runs across the short side: 2 % did. Each particle's partners are also
//! within about a strip's population of it in the arrays (a row of 400 before), so they stay
//! in the first cache levels. LAMMPS sorts its atoms into spatial bins for the same reasons
//! (`atom_modify sort`).

use crate::Vector;

/// The indices of `positions` (m) in strip order: strips `width` (m) wide across the longer
/// side of their bounding box, taken from its low end; each strip walked along the shorter
/// side, from low to high. Positions that tie keep their given order. A `width` that is not
/// finite and positive gives one strip.
pub fn strip_order(positions: &[Vector], width: f64) -> Vec<usize> {
    let lo = positions
        .iter()
        .fold(Vector::splat(f64::INFINITY), |a, &p| a.min(p));
    let hi = positions
        .iter()
        .fold(Vector::splat(f64::NEG_INFINITY), |a, &p| a.max(p));
    let extent = hi - lo;
    let (long, short) = if extent.x >= extent.y { (0, 1) } else { (1, 0) };
    let strip = |p: Vector| {
        if width.is_finite() && width > 0.0 {
            // a float-to-int cast saturates: no overflow for any position
            ((p[long] - lo[long]) / width) as u64
        } else {
            0
        }
    };
    let keys: Vec<(u64, f64)> = positions.iter().map(|&p| (strip(p), p[short])).collect();
    let mut order: Vec<usize> = (0..positions.len()).collect();
    // a stable sort: ties keep the given order
    order.sort_by(|&a, &b| {
        let (ka, kb) = (keys[a], keys[b]);
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row-by-row lattice, `columns` × `rows`, spacing 1 m.
    fn rows_first(columns: usize, rows: usize) -> Vec<Vector> {
        (0..rows)
            .flat_map(|j| (0..columns).map(move |i| Vector::new(i as f64, j as f64)))
            .collect()
    }

    #[test]
    fn a_wide_lattice_is_walked_column_by_column() {
        // 4 columns × 2 rows: strips 1 m wide hold one column each, walked upwards
        let p = rows_first(4, 2);
        assert_eq!(strip_order(&p, 1.0), vec![0, 4, 1, 5, 2, 6, 3, 7]);
        // strips 2 m wide hold two columns, walked upwards, ties by index
        assert_eq!(strip_order(&p, 2.0), vec![0, 1, 4, 5, 2, 3, 6, 7]);
    }

    #[test]
    fn a_tall_lattice_is_walked_row_by_row() {
        let p = rows_first(2, 3);
        assert_eq!(strip_order(&p, 1.0), vec![0, 1, 2, 3, 4, 5]);
    }

    #[test]
    fn every_particle_appears_once_whatever_the_width() {
        let p = rows_first(7, 3);
        for width in [0.3, 1.0, 2.5, 100.0, 0.0, f64::NAN, f64::INFINITY] {
            let mut order = strip_order(&p, width);
            order.sort_unstable();
            assert_eq!(order, (0..p.len()).collect::<Vec<_>>(), "width {width}");
        }
        assert!(strip_order(&[], 1.0).is_empty());
    }

    #[test]
    fn neighbours_in_space_are_near_in_the_order() {
        // 400 × 50 at spacing 1 (the benchmark's proportions): a particle's neighbour in the
        // next row was 400 places away; in strips of 2 columns, at most a strip's 2 × 50 less one
        let p = rows_first(400, 50);
        let order = strip_order(&p, 2.0);
        let mut place = vec![0; p.len()];
        for (k, &i) in order.iter().enumerate() {
            place[i] = k;
        }
        let farthest = (0..p.len())
            .flat_map(|i| [i + 1, i + 400].map(move |j| (i, j)))
            .filter(|&(i, j)| j < p.len() && (p[i] - p[j]).length() <= 1.0)
            .map(|(i, j)| place[i].abs_diff(place[j]))
            .max();
        assert_eq!(farthest, Some(2 * 50 - 1));
    }
}
