//! The small math vocabulary that keeps the dimension in one place (as Rapier's `math`).
//!
//! tribodem is 2D today: a [`Vector`] is a `DVec2` and an angular quantity ([`AngVector`])
//! is a scalar about the out-of-plane axis. A 3D build would change these lines only.

/// A position, velocity or force in the plane (m, m/s, N).
pub type Vector = glam::DVec2;
/// An angle, angular velocity or torque about the out-of-plane axis (rad, rad/s, N·m).
pub type AngVector = f64;
/// Number of spatial dimensions.
pub const DIM: usize = 2;

/// z-component of the 2D cross product a × b.
#[inline]
pub fn cross(a: Vector, b: Vector) -> f64 {
    a.x * b.y - a.y * b.x
}

/// ω × r for an angular velocity ω about z and an in-plane vector r.
#[inline]
pub fn cross_scalar(omega: AngVector, r: Vector) -> Vector {
    Vector::new(-omega * r.y, omega * r.x)
}

/// The vector turned a quarter turn anticlockwise: the tangent of a normal.
#[inline]
pub fn perp(v: Vector) -> Vector {
    Vector::new(-v.y, v.x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_products_are_consistent() {
        let r = Vector::new(2.0, 3.0);
        let w = 1.5;
        // (ω ẑ × r) · r = 0 and |ω × r| = |ω||r|
        assert_eq!(cross_scalar(w, r).dot(r), 0.0);
        assert!((cross_scalar(w, r).length() - w * r.length()).abs() < 1e-12);
        assert_eq!(cross(Vector::X, Vector::Y), 1.0);
        assert_eq!(perp(Vector::X), Vector::Y);
    }
}
