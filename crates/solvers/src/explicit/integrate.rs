//! Velocity Verlet for discs and spheres, with local and viscous damping.

use super::drives::drive_velocity;
use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_geometry::Vector;

type FreeParticle<'a> = (
    &'a mut Position,
    &'a mut Velocity,
    &'a mut Angle,
    &'a mut AngularVelocity,
    &'a Mass,
    &'a MomentOfInertia,
    &'a Force,
    &'a Torque,
    &'a Motion,
    Option<&'a Drive>,
);

/// First half: v ← v + F/m·h/2 and x ← x + v·h for free particles and free bodies;
/// prescribed particles move with their velocity. Gravity's work is booked here, since
/// Δx is exactly v·h.
pub fn integrate_first_half(
    config: Res<IntegratorConfig>,
    mut ledger: ResMut<EnergyLedger>,
    mut particles: Query<FreeParticle, Without<Wall>>,
) {
    let h = config.dt;
    let g = config.gravity;
    let mut gravity_work = 0.0;
    for (mut x, mut v, mut angle, mut omega, m, inertia, f, t, motion, drive) in &mut particles {
        match motion {
            Motion::Free => {
                v.0 += f.0 * (0.5 * h / m.0);
                omega.0 += t.0 * (0.5 * h / inertia.0);
                let dx = v.0 * h;
                x.0 += dx;
                angle.0 += omega.0 * h;
                gravity_work += m.0 * g.dot(dx);
                if let Some(Drive::Force { force }) = drive {
                    gravity_work += force.dot(dx);
                }
            }
            Motion::Fixed => {
                v.0 = Vector::ZERO;
                omega.0 = 0.0;
            }
            Motion::Prescribed {
                velocity,
                angular_velocity,
            } => {
                v.0 = *velocity;
                omega.0 = *angular_velocity;
                x.0 += *velocity * h;
                angle.0 += angular_velocity * h;
            }
        }
    }
    ledger.external_work += gravity_work;
}

/// Kinematically driven rigid bodies take their drive's velocity for this step (their work on
/// the particles is booked in `measure_reactions`, once the new reaction is known).
pub fn move_kinematic_bodies(
    config: Res<IntegratorConfig>,
    clock: Res<SimulationClock>,
    mut bodies: Query<
        (
            &mut Position,
            &mut Velocity,
            &mut Angle,
            &mut AngularVelocity,
            &mut Motion,
            &Drive,
            &DriveStart,
            &Reaction,
        ),
        With<RigidBody>,
    >,
) {
    let h = config.dt;
    for (mut x, mut v, mut angle, mut omega, mut motion, drive, start, reaction) in &mut bodies {
        match drive_velocity(drive, start, x.0, reaction.0, clock.time, h) {
            Some(velocity) => {
                let angular_velocity = match drive {
                    Drive::Velocity {
                        angular_velocity, ..
                    } => *angular_velocity,
                    _ => 0.0,
                };
                *motion = Motion::Prescribed {
                    velocity,
                    angular_velocity,
                };
                v.0 = velocity;
                omega.0 = angular_velocity;
                x.0 += velocity * h;
                angle.0 += angular_velocity * h;
            }
            None => {
                if !motion.is_free() {
                    // switched from kinematic to free: it is integrated from the next step
                    *motion = Motion::Free;
                }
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
    Vector::new(
        -alpha * force.x.abs() * velocity.x.signum() * (velocity.x != 0.0) as i32 as f64,
        -alpha * force.y.abs() * velocity.y.signum() * (velocity.y != 0.0) as i32 as f64,
    )
}

/// Second half: total force, damping, v ← v + F/m·h/2; kinetic energy of free particles.
pub fn integrate_second_half(
    config: Res<IntegratorConfig>,
    store: Res<ParticleStore>,
    mut ledger: ResMut<EnergyLedger>,
    mut particles: Query<(
        &ParticleId,
        &mut Velocity,
        &mut AngularVelocity,
        &Mass,
        &MomentOfInertia,
        &mut Force,
        &mut Torque,
        &Motion,
        Option<&Drive>,
    )>,
) {
    let h = config.dt;
    let (alpha, c) = (config.local_damping, config.viscous_damping);
    let mut kinetic = 0.0;
    let mut rotational = 0.0;
    let mut dissipated = 0.0;
    for (id, mut v, mut omega, m, inertia, mut f, mut t, motion, drive) in &mut particles {
        let i = id.0 as usize;
        let contact = store.force[i];
        let contact_torque = store.torque[i];
        if !motion.is_free() {
            f.0 = contact;
            t.0 = contact_torque;
            continue;
        }
        let applied = match drive {
            Some(Drive::Force { force }) => *force,
            _ => Vector::ZERO,
        };
        let mut total = contact + config.gravity * m.0 + applied;
        let mut torque = contact_torque;
        if alpha > 0.0 || c > 0.0 {
            let fd = local_damping(total, v.0, alpha) - v.0 * (c * m.0);
            let td = -alpha * torque.abs() * omega.0.signum() * (omega.0 != 0.0) as i32 as f64
                - c * inertia.0 * omega.0;
            dissipated -= (fd.dot(v.0) + td * omega.0) * h;
            total += fd;
            torque += td;
        }
        v.0 += total * (0.5 * h / m.0);
        omega.0 += torque * (0.5 * h / inertia.0);
        f.0 = total;
        t.0 = torque;
        let rot = 0.5 * inertia.0 * omega.0 * omega.0;
        kinetic += 0.5 * m.0 * v.0.length_squared() + rot;
        rotational += rot;
    }
    ledger.kinetic = kinetic;
    ledger.rotational = rotational;
    ledger.local_damping += dissipated;
}
