//! The colour groups of an NLGS sweep (multi-colour Gauss–Seidel: no two contacts of a group
//! share a moving body) and the parallel pass over one group, the one `unsafe` of the
//! solver: disjoint writes that the colouring guarantees.
#![expect(
    unsafe_code,
    reason = "the parallel group pass writes disjoint bodies through raw pointers; the colouring guarantees disjointness"
)]

use super::contact::{local_change, Contact, Increments, Inverse, NO_BODY};
use super::nlgs::relaxed_solve_at;
use rayon::prelude::*;
use tribodem_geometry::{cross, Vector};

/// Whether impulses move body b (1/m or 1/I non-zero; not a wall).
#[inline]
pub(super) fn moves(inv: &Inverse, b: u32) -> bool {
    b != NO_BODY && (inv.mass[b as usize] > 0.0 || inv.inertia[b as usize] > 0.0)
}

/// Colour groups with at least this many contacts are solved in parallel.
pub(super) const PARALLEL_GROUP: usize = 512;

/// Colours of the greedy colouring; contacts that need more go to a last group solved one
/// after another.
pub(super) const COLOURS: u32 = 63;

/// Split the sweep order into colour groups: no two contacts of a group share a body that
/// impulses move, so a group's local solves are independent (multi-colour Gauss–Seidel).
/// Greedy in `order`, so the groups, and the results, do not depend on the thread count.
pub(super) fn colour_groups(contacts: &[Contact], order: &[u32], inv: &Inverse) -> Vec<Vec<u32>> {
    let moves = |b: u32| moves(inv, b);
    let mut used = vec![0u64; inv.mass.len()];
    let mut groups: Vec<Vec<u32>> = Vec::new();
    for &k in order {
        let c = &contacts[k as usize];
        let mask = [c.a, c.b]
            .iter()
            .filter(|&&b| moves(b))
            .fold(0u64, |m, &b| m | used[b as usize]);
        let colour = (!mask).trailing_zeros().min(COLOURS);
        if colour < COLOURS {
            for b in [c.a, c.b] {
                if moves(b) {
                    used[b as usize] |= 1 << colour;
                }
            }
        }
        if groups.len() <= colour as usize {
            groups.resize(colour as usize + 1, Vec::new());
        }
        groups[colour as usize].push(k);
    }
    // within a group the solves are independent, so their order changes nothing but the
    // memory access pattern: detection order keeps neighbouring bodies together
    for g in groups.iter_mut().take(COLOURS as usize) {
        g.sort_unstable();
    }
    groups
}

/// Raw views of the contacts and the velocity increments for [`parallel_group`].
struct Shared {
    contacts: *mut Contact,
    count: usize,
    velocity: *mut Vector,
    angular: *mut f64,
    bodies: usize,
}

// SAFETY: shared only by `parallel_group`, whose callers touch disjoint contacts and write
// disjoint bodies (see there).
unsafe impl Sync for Shared {}

impl Shared {
    /// Contact k, for its one caller.
    ///
    /// # Safety
    /// No other thread uses contact k during the borrow.
    #[inline]
    #[expect(
        clippy::mut_from_ref,
        reason = "the contract: one caller per contact within a group"
    )]
    unsafe fn contact(&self, k: usize) -> &mut Contact {
        assert!(k < self.count);
        // SAFETY: in bounds (checked), exclusive to this caller (the contract)
        unsafe { &mut *self.contacts.add(k) }
    }

    /// Body i's (Δv, Δω).
    ///
    /// # Safety
    /// No other thread writes body i during the call.
    #[inline]
    unsafe fn body(&self, i: usize) -> (Vector, f64) {
        assert!(i < self.bodies);
        // SAFETY: in bounds (checked), not written concurrently (the contract)
        unsafe { (*self.velocity.add(i), *self.angular.add(i)) }
    }

    /// Add (Δv, Δω) to body i.
    ///
    /// # Safety
    /// No other thread reads or writes body i during the call.
    #[inline]
    unsafe fn add(&self, i: usize, dv: Vector, dw: f64) {
        assert!(i < self.bodies);
        // SAFETY: in bounds (checked), exclusive to this caller (the contract)
        unsafe {
            *self.velocity.add(i) += dv;
            *self.angular.add(i) += dw;
        }
    }
}

/// Solve and apply one colour group in parallel, without check sums (the sweeps between
/// checks). Within a colour group no two contacts share a body that impulses move
/// (`colour_groups`): each contact reads and writes only its own moving bodies, and reads
/// the others (fixed, prescribed, walls), which nobody writes. Every body therefore
/// receives the same single sum, computed by the same arithmetic, as in the serial order,
/// and the result does not depend on the thread count.
pub(super) fn parallel_group(
    contacts: &mut [Contact],
    group: &[u32],
    inv: &Inverse,
    dv: &mut Increments,
    omega: f64,
) {
    let moves = |b: u32| moves(inv, b);
    let shared = Shared {
        contacts: contacts.as_mut_ptr(),
        count: contacts.len(),
        velocity: dv.velocity.as_mut_ptr(),
        angular: dv.angular.as_mut_ptr(),
        bodies: dv.velocity.len().min(dv.angular.len()),
    };
    group.par_iter().for_each(|&k| {
        // SAFETY: a group lists each contact once, and its moving bodies are its own (above)
        let c = unsafe { shared.contact(k as usize) };
        let du = local_change(c, |i| unsafe { shared.body(i) });
        let u_now = [c.u_free[0] + du[0], c.u_free[1] + du[1]];
        let (r_new, status) = relaxed_solve_at(c, u_now, omega);
        let dr = [r_new[0] - c.r[0], r_new[1] - c.r[1]];
        c.r = r_new;
        c.status = status;
        if dr == [0.0, 0.0] {
            return;
        }
        let p = c.global(dr);
        if moves(c.a) {
            let a = c.a as usize;
            // SAFETY: body a is this contact's alone within the group
            unsafe { shared.add(a, p * inv.mass[a], cross(c.arm_a, p) * inv.inertia[a]) };
        }
        if moves(c.b) {
            let b = c.b as usize;
            // SAFETY: as above
            unsafe { shared.add(b, -p * inv.mass[b], -cross(c.arm_b, p) * inv.inertia[b]) };
        }
    });
}
