//! Kinematic motion of the driven rigid bodies and the walls for one step.

use super::drives::drive_velocity;
use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_geometry::Vector;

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
