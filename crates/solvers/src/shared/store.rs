//! The solver arrays and the components: the particles someone edited gathered into the
//! arrays before a step, and the arrays written back where someone can look after it.

use super::SERIAL_BELOW;
use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_geometry::Vector;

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
    // do not repay (`SERIAL_BELOW`)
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
