//! Contact geometry, named by shape pair (as Parry's `contact_ball_ball`): from two shapes
//! to the unit normal, the overlap δ and the branch vectors to the contact point.

use crate::math::Vector;

/// The geometry of one contact, seen from body i (the candidate) against body j (the antagonist).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactGeometry {
    /// Unit normal pointing from j towards i (dimensionless).
    pub normal: Vector,
    /// Overlap δ = r_i + r_j − |x_i − x_j| (m); positive in contact, negative is a gap.
    pub overlap: f64,
    /// Vector from the centre of i to the contact point (m).
    pub branch_i: Vector,
    /// Vector from the centre (or reference point) of j to the contact point (m).
    pub branch_j: Vector,
}

/// Disc (or sphere) i against disc j. Returns the geometry also for a gap (negative overlap),
/// so that cohesive laws can act at a distance; `None` only for coincident centres.
///
/// The contact point is taken midway through the overlap, as LAMMPS and PFC do.
#[inline]
pub fn disc_disc(xi: Vector, ri: f64, xj: Vector, rj: f64) -> Option<ContactGeometry> {
    let d = xi - xj;
    let dist2 = d.length_squared();
    if dist2 == 0.0 {
        return None;
    }
    let dist = dist2.sqrt();
    let normal = d / dist;
    let overlap = ri + rj - dist;
    Some(ContactGeometry {
        normal,
        overlap,
        branch_i: -normal * (ri - 0.5 * overlap),
        branch_j: normal * (rj - 0.5 * overlap),
    })
}

/// Disc against a half-plane bounded by the line through `point` with inward unit `normal`
/// (the side the material is on). Overlap = r − (x − p)·n, so a disc that crossed the line
/// is still pushed back (LAMMPS `fix wall/gran ... xplane`).
#[inline]
pub fn disc_half_plane(x: Vector, r: f64, point: Vector, normal: Vector) -> ContactGeometry {
    let distance = (x - point).dot(normal);
    let overlap = r - distance;
    let foot = x - normal * distance;
    ContactGeometry {
        normal,
        overlap,
        branch_i: -normal * (r - 0.5 * overlap),
        branch_j: foot,
    }
}

/// Disc against a two-sided line segment from `a` to `b` (PFC wall facet). The normal points
/// from the closest point of the segment towards the disc centre; `branch_j` is the closest
/// point itself (absolute position), since a wall has no centre.
#[inline]
pub fn disc_segment(x: Vector, r: f64, a: Vector, b: Vector) -> Option<ContactGeometry> {
    let ab = b - a;
    let len2 = ab.length_squared();
    let s = if len2 > 0.0 {
        ((x - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let closest = a + ab * s;
    let d = x - closest;
    let dist2 = d.length_squared();
    if dist2 == 0.0 {
        return None;
    }
    let dist = dist2.sqrt();
    let normal = d / dist;
    let overlap = r - dist;
    Some(ContactGeometry {
        normal,
        overlap,
        branch_i: -normal * (r - 0.5 * overlap),
        branch_j: closest,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disc_disc_overlap_and_normal() {
        let g = disc_disc(Vector::new(1.9, 0.0), 1.0, Vector::ZERO, 1.0).unwrap();
        assert!((g.overlap - 0.1).abs() < 1e-15);
        assert_eq!(g.normal, Vector::X);
        // contact point is the same seen from both sides
        let pi = Vector::new(1.9, 0.0) + g.branch_i;
        let pj = Vector::ZERO + g.branch_j;
        assert!((pi - pj).length() < 1e-15);
    }

    #[test]
    fn coincident_centres_have_no_normal() {
        assert!(disc_disc(Vector::ZERO, 1.0, Vector::ZERO, 1.0).is_none());
    }

    #[test]
    fn half_plane_pushes_back_a_disc_that_crossed() {
        let g = disc_half_plane(Vector::new(0.0, -0.5), 1.0, Vector::ZERO, Vector::Y);
        assert!((g.overlap - 1.5).abs() < 1e-15);
        assert_eq!(g.normal, Vector::Y);
    }

    #[test]
    fn segment_end_gives_radial_normal() {
        let g = disc_segment(
            Vector::new(2.0, 1.0),
            1.5,
            Vector::ZERO,
            Vector::new(1.0, 0.0),
        )
        .unwrap();
        let expected = Vector::new(1.0, 1.0).normalize();
        assert!((g.normal - expected).length() < 1e-15);
        assert!((g.overlap - (1.5 - 2f64.sqrt())).abs() < 1e-15);
    }
}
