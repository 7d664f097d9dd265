//! Velocity Verlet for discs and spheres on the solver arrays, with local and viscous
//! damping; and the synchronisation of the arrays with the components.

use super::drives::drive_velocity;
use super::{parallel, SERIAL_BELOW};
use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_geometry::neighbour::moved_beyond;
use tribodem_geometry::parallel::run_items;
use tribodem_geometry::Vector;

/// Particles per work item of the half-kicks, for `n` particles: n / 20 within [256, 1,024].
/// It depends on n alone, so the sums do not depend on the thread count. Each item costs a
/// hand-out (an atomic word both threads take items from, two locks): on the 20,000-disc
/// bench, two threads, steps with items of 1,024 were 1.5 % faster than steps with items of
/// 256, and items of 64 5.5 % slower (alternate steps of one run). About 20 items keep the
/// threads' last items short.
pub(crate) fn chunk(n: usize) -> usize {
    (n / 20).clamp(256, 1024)
}

type Synced<'a> = (
    &'a ParticleId,
    &'a Position,
    &'a Velocity,
    &'a Angle,
    &'a AngularVelocity,
    &'a Radius,
    &'a Mass,
    &'a MomentOfInertia,
    &'a MaterialIndex,
    &'a Motion,
    Option<&'a Drive>,
);

/// The state a user system may edit between steps. Angle, inertia, material, force, torque
/// and drives are set-up data or solver output; editing them mid-run needs a stage change
/// (or a matching edit of one of these). Watching fewer components keeps the scan cheap.
type AnyChange = Or<(
    Changed<Position>,
    Changed<Velocity>,
    Changed<AngularVelocity>,
    Changed<Motion>,
    Changed<Radius>,
    Changed<Mass>,
)>;

/// Gather into the arrays the particles whose components someone changed since the last step
/// (all of them at the first step). The solver's own write-back bypasses change detection,
/// so this sees only edits by user systems, stage changes and set-up. The scan for changes
/// runs in parallel; the (rare) changed particles are then copied in id order. Inside a
/// `run` with only the built-in systems ([`ComponentSync`]) no one can edit, and the scan is
/// skipped.
///
/// An edit is work done by an outside agent: its change of kinetic energy and of gravity's
/// potential energy is booked as external work, so the energy budget still balances.
pub fn sync_into_store(
    config: Res<IntegratorConfig>,
    sync: Option<Res<ComponentSync>>,
    mut ledger: ResMut<EnergyLedger>,
    mut store: ResMut<ParticleStore>,
    all: Query<&ParticleId>,
    changed: Query<(Entity, &ParticleId), AnyChange>,
    data: Query<Synced>,
) {
    let n = all.iter().len();
    let first_gather = store.len() != n;
    if first_gather {
        // allocated together, not each in a mapping of its own: see `placement`
        tribodem_core::placement::in_heap(|| store.resize(n));
    } else if sync.is_some_and(|s| !s.this_step) {
        // inside a run with only the built-in systems: nobody can have edited a particle
        return;
    }
    // changes are rare (all particles only at the first step): one lock per changed particle
    let found = std::sync::Mutex::new(Vec::new());
    let push = |(e, id): (Entity, &ParticleId)| {
        found
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push((id.0, e));
    };
    if n < SERIAL_BELOW {
        changed.iter().for_each(push);
    } else {
        changed.par_iter().for_each(push);
    }
    let mut found = found.into_inner().unwrap_or_else(|p| p.into_inner());
    found.sort_unstable_by_key(|(id, _)| *id);
    found.dedup_by_key(|(id, _)| *id);
    let s = &mut *store;
    for (_, e) in found {
        let Ok((id, x, v, a, w, r, m, inertia, mat, motion, drive)) = data.get(e) else {
            continue;
        };
        let i = id.0 as usize;
        if !first_gather && s.motion[i].is_free() && motion.is_free() {
            let kinetic =
                |m: f64, i: f64, v: Vector, w: f64| 0.5 * m * v.length_squared() + 0.5 * i * w * w;
            ledger.external_work += kinetic(m.0, inertia.0, v.0, w.0)
                - kinetic(
                    s.mass[i],
                    s.inertia[i],
                    s.velocity[i],
                    s.angular_velocity[i],
                )
                - m.0 * config.gravity.dot(x.0 - s.position[i]);
        }
        s.position[i] = x.0;
        s.velocity[i] = v.0;
        s.angle[i] = a.0;
        s.angular_velocity[i] = w.0;
        s.radius[i] = r.0;
        s.mass[i] = m.0;
        s.inertia[i] = inertia.0;
        s.material[i] = mat.0;
        s.set_motion(i, *motion);
        let applied = match drive {
            Some(Drive::Force { force }) => *force,
            // the spring's force is a function of the state, set with the drift
            // (`move_kinematic_bodies`); an edit or a stage change keeps it
            Some(Drive::Spring { .. }) => s.applied(i),
            _ => Vector::ZERO,
        };
        s.set_applied(i, applied);
    }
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
/// each stored value was loaded again (the velocity for the drift, the position for the skin
/// test), and the pass ran 6–10 % slower (alternate steps of one bench run, 1 and 2 threads).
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

/// Kinematically driven rigid bodies take their drive's velocity for this step (their work on
/// the particles is booked in `measure_reactions`, once the new reaction is known).
#[expect(
    clippy::type_complexity,
    reason = "a system's queries over bodies and walls"
)]
pub fn move_kinematic_bodies(
    config: Res<IntegratorConfig>,
    clock: Res<SimulationClock>,
    plan: Option<Res<super::drives::StagePlan>>,
    nscd: Option<Res<crate::nscd::NscdConfig>>,
    mut store: ResMut<ParticleStore>,
    mut contacts: ResMut<ContactStore>,
    mut bodies: Query<
        (
            &ParticleId,
            &RigidBody,
            &Drive,
            &mut DriveStart,
            &Reaction,
            Option<&SpringAnchor>,
        ),
        With<RigidBody>,
    >,
) {
    let h = config.dt;
    for (id, body, drive, mut start, reaction, anchor) in &mut bodies {
        let i = id.0 as usize;
        // the position before this step's drift (the first half already moved prescribed bodies)
        let before = match store.motion[i] {
            Motion::Prescribed => store.position[i] - store.velocity[i] * h,
            _ => store.position[i],
        };
        let velocity = drive_velocity(drive, &start, before, reaction.0, clock.time, h);
        super::drives::advance_servo_integral(drive, &mut start, reaction.0, clock.time, h);
        match velocity {
            Some(velocity) => {
                let angular_velocity = match drive {
                    Drive::Velocity {
                        angular_velocity, ..
                    } => *angular_velocity,
                    _ => 0.0,
                };
                store.set_motion(i, Motion::Prescribed);
                store.velocity[i] = velocity;
                store.angular_velocity[i] = angular_velocity;
                store.position[i] = before + velocity * h;
                // moved after the first half-kick's skin test: the list tests again
                contacts.drift_moved = None;
            }
            None => {
                if !store.motion[i].is_free() {
                    // switched from kinematic to free: integrated from the next step on
                    store.set_motion(i, Motion::Free);
                }
                let applied = match (drive, anchor, plan.as_deref()) {
                    (Drive::Force { force }, ..) => *force,
                    (
                        Drive::Spring {
                            stiffness, damping, ..
                        },
                        Some(anchor),
                        Some(plan),
                    ) => {
                        // the explicit solver has drifted to the end of the step: the force
                        // there; NSCD has not started it: the force at t + (1 − θ) h, at the
                        // configuration it detects contacts in, q + (1 − θ) h v
                        let (x, v) = (store.position[i], store.velocity[i]);
                        let (at, lead) = match nscd.as_deref() {
                            Some(c) => (clock.step, (1.0 - c.theta) * h),
                            None => (clock.step + 1, 0.0),
                        };
                        let (xa, va) =
                            super::drives::spring_anchor(plan, &body.name, anchor, at, h);
                        (xa + va * lead - x - v * lead) * *stiffness - (v - va) * *damping
                    }
                    _ => Vector::ZERO,
                };
                store.set_applied(i, applied);
            }
        }
    }
}

/// Walls move with their drive's velocity (work booked in `measure_reactions`).
pub fn move_walls(
    config: Res<IntegratorConfig>,
    clock: Res<SimulationClock>,
    mut walls: Query<(&mut Wall, &Drive, &DriveStart, &Reaction)>,
) {
    let h = config.dt;
    for (mut wall, drive, start, reaction) in &mut walls {
        let v = drive_velocity(drive, start, wall.displacement, reaction.0, clock.time, h)
            .unwrap_or(Vector::ZERO);
        wall.velocity = v;
        wall.displacement += v * h;
    }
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

/// First particle (in id order) found non-finite or outside the domain by the second
/// half-kick; read by the health check.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct StepFlags {
    /// First particle with a non-finite position, velocity or force.
    pub first_non_finite: Option<usize>,
    /// First particle outside the domain.
    pub first_escaped: Option<usize>,
}

/// Whether position x (m) lies outside the health check's domain, lower corner `lo`, upper
/// corner `hi` (m); a NaN position does not (the non-finite flag takes it).
#[inline]
pub fn outside_domain(x: Vector, lo: Vector, hi: Vector) -> bool {
    x.x < lo.x || x.y < lo.y || x.x > hi.x || x.y > hi.y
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

/// Write the arrays back to the components (in parallel; no change ticks, so that
/// `sync_into_store` sees only other writers): the rigid bodies every step, the particles
/// when [`ComponentSync`] asks for it or a particle frame is recorded at the end of the step.
pub fn write_back_components(
    store: Res<ParticleStore>,
    sync: Option<Res<ComponentSync>>,
    clock: Res<SimulationClock>,
    plan: Option<Res<super::RunPlan>>,
    recorder: Option<Res<Recorder>>,
    mut bodies: Query<WriteBack, With<RigidBody>>,
    mut particles: Query<WriteBack, Without<RigidBody>>,
) {
    let s = &*store;
    let write = |(id, mut x, mut v, mut a, mut w, mut motion): WriteBackItem| {
        let i = id.0 as usize;
        x.bypass_change_detection().0 = s.position[i];
        v.bypass_change_detection().0 = s.velocity[i];
        a.bypass_change_detection().0 = s.angle[i];
        w.bypass_change_detection().0 = s.angular_velocity[i];
        *motion.bypass_change_detection() = s.motion[i];
    };
    bodies.iter_mut().for_each(write);
    // the step the record system is about to write (the clock advances in between)
    let next = clock.step + 1;
    let frame_due = recorder.is_some_and(|r| {
        r.writer.is_some()
            && (next.is_multiple_of(r.state_interval.max(1))
                || plan.is_some_and(|p| next == p.total_steps))
    });
    if !(frame_due || sync.is_none_or(|s| s.this_step)) {
        return;
    }
    // bevy's task pool wakes up for a parallel pass at a cost that a few thousand particles
    // do not repay (a 1,022-disc run was 20 % slower on two threads than on one)
    if s.len() < SERIAL_BELOW {
        particles.iter_mut().for_each(write);
    } else {
        particles.par_iter_mut().for_each(write);
    }
}

type WriteBack = (
    &'static ParticleId,
    &'static mut Position,
    &'static mut Velocity,
    &'static mut Angle,
    &'static mut AngularVelocity,
    &'static mut Motion,
);

type WriteBackItem<'a> = (
    &'a ParticleId,
    Mut<'a, Position>,
    Mut<'a, Velocity>,
    Mut<'a, Angle>,
    Mut<'a, AngularVelocity>,
    Mut<'a, Motion>,
);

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
