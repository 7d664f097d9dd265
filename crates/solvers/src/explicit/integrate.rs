//! Velocity Verlet for discs and spheres on the solver arrays, with local and viscous
//! damping; and the synchronisation of the arrays with the components.

use super::parallel;
use crate::shared::{outside_domain, StepFlags};
use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_geometry::neighbour::moved_beyond;
use tribodem_geometry::parallel::run_items;
use tribodem_geometry::Vector;

/// Particles per work item of the half-kicks, for `n` particles: n / 20 within [256, 1,024].
/// It depends on n alone, so the sums do not depend on the thread count. Each item costs a
/// hand-out (an atomic word both threads take items from, two locks), so items are large;
/// about 20 of them keep the threads' last items short (BENCHMARKS.md, "Thresholds").
pub(crate) fn chunk(n: usize) -> usize {
    (n / 20).clamp(256, 1024)
}

/// First half: v ← v + F/m·h/2 and x ← x + v·h for free particles; prescribed particles move
/// with their velocity. The work of gravity and applied forces is booked here (Δx = v·h).
/// The contact and bond force accumulators are zeroed in the same pass (for the explicit
/// solver this replaces `clear_forces`, a pass of its own).
pub fn integrate_first_half(
    config: Res<IntegratorConfig>,
    mut store: ResMut<ParticleStore>,
    mut contacts: ResMut<ContactStore>,
    mut ledger: ResMut<EnergyLedger>,
) {
    let (h, g) = (config.dt, config.gravity);
    let ParticleStore {
        position,
        velocity,
        angle,
        angular_velocity,
        mass,
        inverse_mass,
        inverse_inertia,
        motion,
        applied,
        force,
        torque,
        ..
    } = &mut *store;
    let n = position.len();
    // the neighbour list's skin test, in the same pass (it read every position again)
    let reference = contacts.neighbours.drift_reference(n);
    let chunk = chunk(n);
    let items: Vec<_> = position
        .chunks_mut(chunk)
        .zip(velocity.chunks_mut(chunk))
        .zip(angle.chunks_mut(chunk))
        .zip(angular_velocity.chunks_mut(chunk))
        .zip(force.chunks_mut(chunk).zip(torque.chunks_mut(chunk)))
        .enumerate()
        .collect();
    let work: Vec<DriftResult> = run_items(
        items,
        parallel(n),
        |(c, ((((xs, vs), angles), ws), (fs, ts)))| {
            let range = c * chunk..c * chunk + xs.len();
            let read = DriftInputs {
                mass: &mass[range.clone()],
                inverse_mass: &inverse_mass[range.clone()],
                inverse_inertia: &inverse_inertia[range.clone()],
                motion: &motion[range.clone()],
                applied: applied.get(range.clone()),
                reference: reference.map(|(x0, limit2)| (&x0[range], limit2)),
            };
            first_half_kick(h, g, &read, xs, vs, angles, ws, fs, ts)
        },
    );
    ledger.external_work += work.iter().map(|r| r.work).sum::<f64>();
    let moved = reference.map(|_| work.iter().any(|r| r.moved));
    contacts.drift_moved = moved;
}

/// The read-only arrays of one first-half-kick work item, sliced to its particles.
struct DriftInputs<'a> {
    mass: &'a [f64],
    inverse_mass: &'a [f64],
    inverse_inertia: &'a [f64],
    motion: &'a [Motion],
    /// `None` while no particle has an applied force.
    applied: Option<&'a [Vector]>,
    /// The neighbour list's positions at its last build (m) and the squared half skin (m²),
    /// to test the drifted positions against; `None` when the list has to be built anyway.
    reference: Option<(&'a [Vector], f64)>,
}

/// The first half-kick and drift of one work item; returns the work of gravity and the
/// applied forces (J), and whether a particle used up half the skin. `fs`, `ts`: the last
/// step's total in, zero out (this step's sums start from it).
///
/// Each particle's state is read into locals and stored once at the end: updated in place,
/// each stored value would be loaded again (the velocity for the drift, the position for the
/// skin test).
#[expect(
    clippy::too_many_arguments,
    reason = "a pure kernel over the plain arrays of one half-kick"
)]
fn first_half_kick(
    h: f64,
    g: Vector,
    read: &DriftInputs,
    xs: &mut [Vector],
    vs: &mut [Vector],
    angles: &mut [f64],
    ws: &mut [f64],
    fs: &mut [Vector],
    ts: &mut [f64],
) -> DriftResult {
    let mut work = 0.0;
    let mut moved = false;
    // every slice has the item's length; their minimum lets the compiler drop the checks
    let len = xs
        .len()
        .min(vs.len())
        .min(angles.len())
        .min(ws.len())
        .min(fs.len())
        .min(ts.len())
        .min(read.mass.len())
        .min(read.inverse_mass.len())
        .min(read.inverse_inertia.len())
        .min(read.motion.len());
    let half_h = 0.5 * h;
    for p in 0..len {
        let (total_force, total_torque) = (fs[p], ts[p]);
        let (mut x, mut v, mut a, mut w) = (xs[p], vs[p], angles[p], ws[p]);
        match read.motion[p] {
            Motion::Free => {
                v += total_force * (half_h * read.inverse_mass[p]);
                w += total_torque * (half_h * read.inverse_inertia[p]);
                let dx = v * h;
                x += dx;
                a += w * h;
                let applied = read.applied.map_or(Vector::ZERO, |f| f[p]);
                work += (g * read.mass[p] + applied).dot(dx);
            }
            Motion::Fixed => {
                v = Vector::ZERO;
                w = 0.0;
            }
            Motion::Prescribed => {
                x += v * h;
                a += w * h;
            }
        }
        if let Some((reference, limit2)) = read.reference {
            moved |= moved_beyond((x - reference[p]).length_squared(), limit2);
        }
        fs[p] = Vector::ZERO;
        ts[p] = 0.0;
        xs[p] = x;
        vs[p] = v;
        angles[p] = a;
        ws[p] = w;
    }
    DriftResult { work, moved }
}

/// What one work item of the first half-kick returns.
struct DriftResult {
    /// Work of gravity and the applied forces (J).
    work: f64,
    /// Whether a particle moved beyond half the skin since the list's last build.
    moved: bool,
}

/// Cundall local damping: each component of F is reduced by α|F_k| against v_k (PFC).
#[inline]
fn local_damping(force: Vector, velocity: Vector, alpha: f64) -> Vector {
    let c = |f: f64, v: f64| {
        if v == 0.0 {
            0.0
        } else {
            -alpha * f.abs() * v.signum()
        }
    };
    Vector::new(c(force.x, velocity.x), c(force.y, velocity.y))
}

#[derive(Clone, Copy, Default)]
struct ChunkResult {
    kinetic: f64,
    rotational: f64,
    dissipated: f64,
    non_finite: Option<usize>,
    escaped: Option<usize>,
}

/// The step's constants of the second half-kick.
struct KickConstants {
    h: f64,
    gravity: Vector,
    local_damping: f64,
    viscous_damping: f64,
    /// The health check's domain (lower, upper corner; m).
    domain: (Vector, Vector),
}

/// The read-only arrays of one work item's particles, sliced to them: indexed by the
/// particle's place in the item, with `first` the index of the item's first particle. (Sliced
/// once per item, the loop needs no bounds check per array and particle.)
struct KickInputs<'a> {
    first: usize,
    position: &'a [Vector],
    mass: &'a [f64],
    inertia: &'a [f64],
    inverse_mass: &'a [f64],
    inverse_inertia: &'a [f64],
    motion: &'a [Motion],
    /// `None` while no particle has an applied force.
    applied: Option<&'a [Vector]>,
}

/// The second half-kick of one work item. `fs`, `ts`: this step's contact and bond sums in,
/// the total force and torque out.
fn second_half_kick(
    k: &KickConstants,
    contacts: &ContactStore,
    read: &KickInputs,
    vs: &mut [Vector],
    ws: &mut [f64],
    fs: &mut [Vector],
    ts: &mut [f64],
) -> ChunkResult {
    let (h, alpha, c) = (k.h, k.local_damping, k.viscous_damping);
    let (lo, hi) = k.domain;
    let mut out = ChunkResult::default();
    let mut probe = Vector::ZERO;
    let (mut low, mut high) = (
        Vector::splat(f64::INFINITY),
        Vector::splat(f64::NEG_INFINITY),
    );
    // every slice has the item's length; their minimum lets the compiler drop the checks
    let len = vs
        .len()
        .min(ws.len())
        .min(fs.len())
        .min(ts.len())
        .min(read.position.len());
    for p in 0..len {
        let i = read.first + p;
        let (v, w) = (&mut vs[p], &mut ws[p]);
        let (fin, tin) = super::contacts::remote_contact_force(contacts, i);
        let contact_f = fs[p] + fin;
        let contact_t = ts[p] + tin;
        if read.motion[p].is_free() {
            let m = read.mass[p];
            let applied = read.applied.map_or(Vector::ZERO, |a| a[p]);
            let mut total = contact_f + k.gravity * m + applied;
            let mut t = contact_t;
            if alpha > 0.0 || c > 0.0 {
                let fd = local_damping(total, *v, alpha) - *v * (c * m);
                let td = if *w == 0.0 {
                    0.0
                } else {
                    -alpha * t.abs() * w.signum()
                } - c * read.inertia[p] * *w;
                out.dissipated -= (fd.dot(*v) + td * *w) * h;
                total += fd;
                t += td;
            }
            *v += total * (0.5 * h * read.inverse_mass[p]);
            *w += t * (0.5 * h * read.inverse_inertia[p]);
            fs[p] = total;
            ts[p] = t;
            let rot = 0.5 * read.inertia[p] * *w * *w;
            out.kinetic += 0.5 * m * v.length_squared() + rot;
            out.rotational += rot;
        } else {
            fs[p] = contact_f;
            ts[p] = contact_t;
        }
        // the health flags, without a branch per particle (with one, this pass ran 6 %
        // slower): the sum of `zero_if_finite` is NaN once any value is infinite or NaN,
        // and the item's bounding box tells whether any particle escaped; the (rare) item
        // that trips either is scanned again for its first culprit
        let x = read.position[p];
        probe += zero_if_finite(x) + zero_if_finite(*v) + zero_if_finite(fs[p]);
        low = low.min(x);
        high = high.max(x);
    }
    if !probe.is_finite() {
        out.non_finite = (0..len)
            .find(|&p| !(read.position[p].is_finite() && vs[p].is_finite() && fs[p].is_finite()))
            .map(|p| read.first + p);
    }
    if outside_domain(low, lo, hi) || outside_domain(high, lo, hi) {
        out.escaped = read
            .position
            .iter()
            .position(|&x| outside_domain(x, lo, hi))
            .map(|p| read.first + p);
    }
    out
}

/// a − a: zero where a is finite, NaN where it is infinite or NaN.
#[inline]
#[expect(
    clippy::eq_op,
    reason = "the difference is the point: it is NaN for an infinite a"
)]
fn zero_if_finite(a: Vector) -> Vector {
    a - a
}

/// Second half, in one pass per particle: add the incoming contacts, total force (contacts +
/// gravity + applied − damping), v ← v + F/m·h/2, kinetic energy of free particles, and the
/// NaN / escape flags for the health check.
pub fn integrate_second_half(
    config: Res<IntegratorConfig>,
    health: Res<HealthConfig>,
    contacts: Res<ContactStore>,
    mut store: ResMut<ParticleStore>,
    mut ledger: ResMut<EnergyLedger>,
    mut flags: ResMut<StepFlags>,
) {
    let (h, g) = (config.dt, config.gravity);
    let (alpha, c) = (config.local_damping, config.viscous_damping);
    let (lo, hi) = (health.domain_min, health.domain_max);
    let contacts = &*contacts;
    let ParticleStore {
        position,
        velocity,
        angular_velocity,
        mass,
        inertia,
        inverse_mass,
        inverse_inertia,
        motion,
        applied,
        force,
        torque,
        ..
    } = &mut *store;
    let constants = KickConstants {
        h,
        gravity: g,
        local_damping: alpha,
        viscous_damping: c,
        domain: (lo, hi),
    };
    let n = position.len();
    let chunk = chunk(n);
    let items: Vec<_> = velocity
        .chunks_mut(chunk)
        .zip(angular_velocity.chunks_mut(chunk))
        .zip(force.chunks_mut(chunk))
        .zip(torque.chunks_mut(chunk))
        .enumerate()
        .collect();
    let results: Vec<ChunkResult> = run_items(items, parallel(n), |(ci, (((vs, ws), fs), ts))| {
        let range = ci * chunk..ci * chunk + vs.len();
        let read = KickInputs {
            first: range.start,
            position: &position[range.clone()],
            mass: &mass[range.clone()],
            inertia: &inertia[range.clone()],
            inverse_mass: &inverse_mass[range.clone()],
            inverse_inertia: &inverse_inertia[range.clone()],
            motion: &motion[range.clone()],
            applied: applied.get(range),
        };
        second_half_kick(&constants, contacts, &read, vs, ws, fs, ts)
    });
    let (mut kinetic, mut rotational, mut dissipated) = (0.0, 0.0, 0.0);
    let mut step_flags = StepFlags::default();
    for r in results {
        kinetic += r.kinetic;
        rotational += r.rotational;
        dissipated += r.dissipated;
        step_flags.first_non_finite = step_flags.first_non_finite.or(r.non_finite);
        step_flags.first_escaped = step_flags.first_escaped.or(r.escaped);
    }
    ledger.kinetic = kinetic;
    ledger.rotational = rotational;
    ledger.local_damping += dissipated;
    *flags = step_flags;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs the second half-kick over one work item of `n` resting unit discs at x = p (m),
    /// starting at particle 100, after `edit` changed its arrays.
    fn kick(n: usize, edit: impl Fn(&mut [Vector], &mut [Vector], &mut [Vector])) -> ChunkResult {
        let mut position: Vec<Vector> = (0..n).map(|p| Vector::new(p as f64, 1.0)).collect();
        let (mut v, mut f) = (vec![Vector::ZERO; n], vec![Vector::ZERO; n]);
        edit(&mut position, &mut v, &mut f);
        let (ones, motion) = (vec![1.0; n], vec![Motion::Free; n]);
        let read = KickInputs {
            first: 100,
            position: &position,
            mass: &ones,
            inertia: &ones,
            inverse_mass: &ones,
            inverse_inertia: &ones,
            motion: &motion,
            applied: None,
        };
        let k = KickConstants {
            h: 1e-3,
            gravity: Vector::ZERO,
            local_damping: 0.0,
            viscous_damping: 0.0,
            domain: (Vector::new(-1.0, -1.0), Vector::new(n as f64, 2.0)),
        };
        let (mut w, mut t) = (vec![0.0; n], vec![0.0; n]);
        second_half_kick(
            &k,
            &ContactStore::default(),
            &read,
            &mut v,
            &mut w,
            &mut f,
            &mut t,
        )
    }

    #[test]
    fn health_flags_name_the_first_culprit_of_the_item() {
        let clean = kick(8, |_, _, _| {});
        assert_eq!((clean.non_finite, clean.escaped), (None, None));

        let bad = kick(8, |x, v, f| {
            f[6] = Vector::new(f64::NAN, 0.0);
            v[4] = Vector::new(0.0, f64::INFINITY);
            x[5].y = 3.0; // above the domain
            x[7].x = -2.0; // left of it
        });
        // the NaN force also makes velocity 6 NaN; the infinite velocity comes first
        assert_eq!(bad.non_finite, Some(104));
        assert_eq!(bad.escaped, Some(105));

        // an infinite position is both
        let inf = kick(8, |x, _, _| x[2].x = f64::INFINITY);
        assert_eq!((inf.non_finite, inf.escaped), (Some(102), Some(102)));
    }

    /// The first half-kick's skin test over 4 discs at rest at the list's reference, one of
    /// which moves at `speed` (m/s) for one step of 1 ms; half the skin is 0.05 m.
    fn drift_moved(speed: f64) -> bool {
        let reference: Vec<Vector> = (0..4).map(|p| Vector::new(p as f64, 0.0)).collect();
        let mut x = reference.clone();
        let mut v = vec![Vector::ZERO; 4];
        v[2].x = speed;
        let (ones, motion) = (vec![1.0; 4], vec![Motion::Free; 4]);
        let read = DriftInputs {
            mass: &ones,
            inverse_mass: &ones,
            inverse_inertia: &ones,
            motion: &motion,
            applied: None,
            reference: Some((&reference, 0.05 * 0.05)),
        };
        let (mut a, mut w) = (vec![0.0; 4], vec![0.0; 4]);
        let (mut f, mut t) = (vec![Vector::ZERO; 4], vec![0.0; 4]);
        let out = first_half_kick(
            1e-3,
            Vector::ZERO,
            &read,
            &mut x,
            &mut v,
            &mut a,
            &mut w,
            &mut f,
            &mut t,
        );
        out.moved
    }

    #[test]
    fn first_half_kick_finds_a_particle_past_half_the_skin() {
        // 49 mm and 51 mm in one step (v·h, no force)
        assert!(!drift_moved(49.0));
        assert!(drift_moved(51.0));
        // a NaN position counts as moved, as in `NeighbourList::needs_rebuild`
        assert!(drift_moved(f64::NAN));
    }
}
