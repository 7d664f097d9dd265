//! One contact of a Moreau–Jean step and the kernels on it, on plain arrays: its Delassus
//! block W = Hᵀ M⁻¹ H, the bodies' velocity increments Δv = M⁻¹ Σ H r, local velocities, and
//! the natural-map residual that measures a solution whatever solver found it.

use tribodem_contact_laws::{Delassus, Local, LocalProblem, LocalStatus};
use tribodem_geometry::{cross, cross_scalar, Vector};

/// No antagonist body (a wall, or a prescribed body whose velocity is in U_free).
pub const NO_BODY: u32 = u32::MAX;

/// One contact of the step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Candidate body (the normal points towards it).
    pub a: u32,
    /// Antagonist body, or [`NO_BODY`].
    pub b: u32,
    /// Unit normal, from antagonist to candidate.
    pub normal: Vector,
    /// Contact point relative to a's centre (m).
    pub arm_a: Vector,
    /// Contact point relative to b's centre (m).
    pub arm_b: Vector,
    /// Delassus block W_αα (1/kg).
    pub w: Delassus,
    /// Local velocity of the free motion, U_free = Hᵀ v_free (m/s).
    pub u_free: Local,
    /// The law's problem for this step.
    pub problem: LocalProblem,
    /// Impulse (N·s), warm-started from the last step.
    pub r: Local,
    /// Status after the last local solve.
    pub status: LocalStatus,
}

impl Contact {
    /// Tangent t = n turned by +90°.
    pub fn tangent(&self) -> Vector {
        Vector::new(-self.normal.y, self.normal.x)
    }

    /// The global impulse on a for a local impulse r (N·s).
    pub fn global(&self, r: Local) -> Vector {
        self.tangent() * r[0] + self.normal * r[1]
    }
}

/// Inverse masses and inertias of the bodies (0 for bodies that do not move under impulses).
#[derive(Clone, Copy, Debug)]
pub struct Inverse<'a> {
    /// 1/m (1/kg).
    pub mass: &'a [f64],
    /// 1/I (1/(kg·m²)).
    pub inertia: &'a [f64],
}

/// Local velocity (t, n) of a point at `arm` on a body moving with (v, ω), along (t, n).
#[inline]
pub fn local_velocity(v: Vector, omega: f64, arm: Vector, t: Vector, n: Vector) -> Local {
    let u = v + cross_scalar(omega, arm);
    [u.dot(t), u.dot(n)]
}

/// The part of W = Hᵀ M⁻¹ H from one body with inverse mass and inertia (im, ii) and arm b.
#[inline]
fn body_delassus(im: f64, ii: f64, arm: Vector, t: Vector, n: Vector) -> Delassus {
    let (bt, bn) = (cross(arm, t), cross(arm, n));
    [
        [im + ii * bt * bt, im * t.dot(n) + ii * bt * bn],
        [im * n.dot(t) + ii * bn * bt, im + ii * bn * bn],
    ]
}

/// Fill the Delassus block of a contact from the bodies' inverse masses.
pub fn assemble_delassus(c: &mut Contact, inv: &Inverse) {
    let (t, n) = (c.tangent(), c.normal);
    let a = c.a as usize;
    let mut w = body_delassus(inv.mass[a], inv.inertia[a], c.arm_a, t, n);
    if c.b != NO_BODY {
        let b = c.b as usize;
        let wb = body_delassus(inv.mass[b], inv.inertia[b], c.arm_b, t, n);
        for (row, row_b) in w.iter_mut().zip(wb) {
            for (x, y) in row.iter_mut().zip(row_b) {
                *x += y;
            }
        }
    }
    c.w = w;
}

/// Velocity changes of the bodies from the impulses: Δv, Δω per body.
#[derive(Clone, Debug, Default)]
pub struct Increments {
    /// Δv (m/s).
    pub velocity: Vec<Vector>,
    /// Δω (rad/s).
    pub angular: Vec<f64>,
}

impl Increments {
    /// Zeroed for n bodies.
    pub fn reset(&mut self, n: usize) {
        self.velocity.clear();
        self.velocity.resize(n, Vector::ZERO);
        self.angular.clear();
        self.angular.resize(n, 0.0);
    }

    /// Add the effect of a change of impulse `dr` of contact c.
    #[inline]
    pub fn apply(&mut self, c: &Contact, dr: Local, inv: &Inverse) {
        let p = c.global(dr);
        let a = c.a as usize;
        self.velocity[a] += p * inv.mass[a];
        self.angular[a] += cross(c.arm_a, p) * inv.inertia[a];
        if c.b != NO_BODY {
            let b = c.b as usize;
            self.velocity[b] -= p * inv.mass[b];
            self.angular[b] -= cross(c.arm_b, p) * inv.inertia[b];
        }
    }

    /// Local velocity change at contact c.
    #[inline]
    pub fn local(&self, c: &Contact) -> Local {
        local_change(c, |i| (self.velocity[i], self.angular[i]))
    }
}

/// Local velocity change at contact c from the bodies' (Δv, Δω), read by `body`.
#[inline]
pub(super) fn local_change(c: &Contact, body: impl Fn(usize) -> (Vector, f64)) -> Local {
    let (t, n) = (c.tangent(), c.normal);
    let (va, wa) = body(c.a as usize);
    let ua = local_velocity(va, wa, c.arm_a, t, n);
    if c.b == NO_BODY {
        return ua;
    }
    let (vb, wb) = body(c.b as usize);
    let ub = local_velocity(vb, wb, c.arm_b, t, n);
    [ua[0] - ub[0], ua[1] - ub[1]]
}

#[inline]
pub(super) fn mat_vec(w: &Delassus, r: Local) -> Local {
    [
        w[0][0] * r[0] + w[0][1] * r[1],
        w[1][0] * r[0] + w[1][1] * r[1],
    ]
}

#[inline]
pub(super) fn dot(a: Local, b: Local) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Local velocity with every reaction in place, U_α = U_free,α + H_αᵀ Δv (m/s).
pub fn local_velocity_now(c: &Contact, dv: &Increments) -> Local {
    let du = dv.local(c);
    [c.u_free[0] + du[0], c.u_free[1] + du[1]]
}

/// The Euclidean projection of z = (t, n) onto the Coulomb cone |t| ≤ μ n.
pub fn project_on_cone(z: Local, mu: f64) -> Local {
    let (t, n) = (z[0], z[1]);
    if t.abs() <= mu * n {
        z
    } else if n <= -mu * t.abs() {
        [0.0, 0.0]
    } else {
        // onto the boundary ray e = (±μ, 1)/√(1 + μ²)
        let e = [mu * t.signum(), 1.0];
        let s = (z[0] * e[0] + z[1] * e[1]) / (1.0 + mu * mu);
        [s * e[0], s * e[1]]
    }
}

/// The natural-map residual of one contact, in velocity units (m/s): with the cone's apex
/// moved by the cohesion, R̄ = r + (0, c), the De Saxcé velocity Û = U + (0, μ|U_t|) (U with
/// the law's shift) and the scale d (1/kg) that makes impulses velocities,
/// F = d R̄ − d P_K(R̄ − Û/d). F = 0 exactly when r satisfies the local law given U, whatever
/// solver found r (Siconos' `fc2d_compute_error` measures the same on the problem scaled by d).
pub fn natural_map(r: Local, u: Local, problem: &LocalProblem, d: f64) -> Local {
    let rbar = [r[0], r[1] + problem.cohesion];
    let u_hat = [u[0], u[1] + problem.friction * u[0].abs()];
    let z = [rbar[0] - u_hat[0] / d, rbar[1] - u_hat[1] / d];
    let p = project_on_cone(z, problem.friction);
    [d * (rbar[0] - p[0]), d * (rbar[1] - p[1])]
}

/// Fill `apex` with M⁻¹ Σ H (0, c): the velocity changes of the bodies (of `inv`) that every
/// contact's cohesive apex shift c gives.
pub fn apply_cohesive_apex(contacts: &[Contact], inv: &Inverse, apex: &mut Increments) {
    apex.reset(inv.mass.len());
    for c in contacts {
        if c.problem.cohesion != 0.0 {
            apex.apply(c, [0.0, c.problem.cohesion], inv);
        }
    }
}

/// The free velocity of contact c's problem with the cohesive apex moved,
/// q = U_free + shift − W (0, c) (m/s), from `apex` filled by [`apply_cohesive_apex`].
pub fn apex_free_velocity(c: &Contact, apex: &Increments) -> Local {
    let du = apex.local(c);
    [
        c.u_free[0] + c.problem.shift[0] - du[0],
        c.u_free[1] + c.problem.shift[1] - du[1],
    ]
}

/// The natural-map residual of a problem's impulses (see [`natural_map`]), relative as
/// Siconos' `fc2d_compute_error` (4.4) makes it: sqrt(Σ |F_α|²) / max(|d R̄|, |U|, |q|), with
/// d the mean diagonal of W, U the local velocities (with the laws' shifts) and q = U_free +
/// shift − W (0, c) the free velocities of the problem with the cohesive apex moved. Zero for
/// no contacts. `increments` holds M⁻¹ Σ H r of the impulses; `apex` is scratch
/// ([`apply_cohesive_apex`]).
pub fn natural_map_residual(
    contacts: &[Contact],
    increments: &Increments,
    apex: &mut Increments,
    inv: &Inverse,
) -> f64 {
    let n = contacts.len();
    if n == 0 {
        return 0.0;
    }
    let d = contacts
        .iter()
        .map(|c| 0.5 * (c.w[0][0] + c.w[1][1]))
        .sum::<f64>()
        / n as f64;
    apply_cohesive_apex(contacts, inv, apex);
    let norm2 = |x: Local| x[0] * x[0] + x[1] * x[1];
    let (mut f2, mut r2, mut u2, mut q2) = (0.0, 0.0, 0.0, 0.0);
    for c in contacts {
        let u = local_velocity_now(c, increments);
        let u = [u[0] + c.problem.shift[0], u[1] + c.problem.shift[1]];
        f2 += norm2(natural_map(c.r, u, &c.problem, d));
        r2 += norm2([d * c.r[0], d * (c.r[1] + c.problem.cohesion)]);
        u2 += norm2(u);
        q2 += norm2(apex_free_velocity(c, apex));
    }
    let scale = r2.max(u2).max(q2).sqrt();
    if scale > f64::EPSILON {
        f2.sqrt() / scale
    } else {
        f2.sqrt()
    }
}
