//! Drives of rigid bodies and walls, and the stage plan that changes them.

use bevy_ecs::prelude::*;
use tribodem_core::{Drive, DriveStart, Position, RigidBody, SimulationClock, Wall};
use tribodem_geometry::Vector;

/// A drive change at a stage boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct StageChange {
    /// Step at whose start the change applies.
    pub at_step: u64,
    /// Name of the body or wall.
    pub target: String,
    /// The new drive.
    pub drive: Drive,
}

/// The stages of the experiment: names, their first steps, and the drive changes.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct StagePlan {
    /// (name, first step) of each stage, in order.
    pub stages: Vec<(String, u64)>,
    /// Drive changes, sorted by step.
    pub changes: Vec<StageChange>,
}

impl StagePlan {
    /// Index and name of the stage a step belongs to.
    pub fn stage_at(&self, step: u64) -> Option<(usize, &str)> {
        self.stages
            .iter()
            .enumerate()
            .rev()
            .find(|(_, (_, first))| *first <= step)
            .map(|(i, (n, _))| (i, n.as_str()))
    }
}

/// Apply the drive changes scheduled for the step about to run.
pub fn apply_stage_changes(
    plan: Res<StagePlan>,
    clock: Res<SimulationClock>,
    mut bodies: Query<(&RigidBody, &Position, &mut Drive, &mut DriveStart), Without<Wall>>,
    mut walls: Query<(&Wall, &mut Drive, &mut DriveStart), Without<RigidBody>>,
) {
    for change in plan.changes.iter().filter(|c| c.at_step == clock.step) {
        for (body, position, mut drive, mut start) in &mut bodies {
            if body.name == change.target {
                *drive = change.drive.clone();
                *start = DriveStart {
                    time: clock.time,
                    position: position.0,
                };
            }
        }
        for (wall, mut drive, mut start) in &mut walls {
            if wall.name == change.target {
                *drive = change.drive.clone();
                *start = DriveStart {
                    time: clock.time,
                    position: wall.displacement,
                };
            }
        }
    }
}

/// Velocity (m/s) that a kinematic drive imposes over the step from `time` to `time + dt`,
/// given the current position (m) and the measured reaction (N). `None` for dynamic drives.
pub fn drive_velocity(
    drive: &Drive,
    start: &DriveStart,
    position: Vector,
    reaction: Vector,
    time: f64,
    dt: f64,
) -> Option<Vector> {
    match drive {
        Drive::Free | Drive::Force { .. } => None,
        Drive::Fixed => Some(Vector::ZERO),
        Drive::Velocity { velocity, .. } => Some(*velocity),
        Drive::Path { points } => {
            let target = path_position(points, time + dt - start.time);
            Some((start.position + target - position) / dt)
        }
        Drive::Servo {
            direction,
            target_force,
            ramp_time,
            gain,
            max_speed,
        } => Some(servo(
            *direction,
            *target_force,
            *ramp_time,
            *gain,
            *max_speed,
            time - start.time,
            reaction,
        )),
        Drive::Reciprocating {
            direction,
            target_force,
            ramp_time,
            gain,
            max_speed,
            ..
        } => {
            let elapsed = time - start.time;
            let normal = servo(
                *direction,
                *target_force,
                *ramp_time,
                *gain,
                *max_speed,
                elapsed,
                reaction,
            );
            let (sliding, _) = drive.sliding(elapsed).unwrap_or_default();
            Some(normal + sliding)
        }
    }
}

/// Servo velocity along `direction`: gain × (ramped target − measured reaction), limited.
fn servo(
    direction: Vector,
    target_force: f64,
    ramp_time: f64,
    gain: f64,
    max_speed: f64,
    elapsed: f64,
    reaction: Vector,
) -> Vector {
    let ramp = if ramp_time > 0.0 {
        (elapsed / ramp_time).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let measured = -reaction.dot(direction);
    let speed = (gain * (target_force * ramp - measured)).clamp(-max_speed, max_speed);
    direction * speed
}

/// Displacement along a piecewise-linear path at time t (s) since its start.
fn path_position(points: &[(f64, Vector)], t: f64) -> Vector {
    match points {
        [] => Vector::ZERO,
        [only] => only.1,
        _ => {
            if t <= points[0].0 {
                return points[0].1;
            }
            for w in points.windows(2) {
                let ((t0, p0), (t1, p1)) = (w[0], w[1]);
                if t <= t1 {
                    let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                    return p0 + (p1 - p0) * s;
                }
            }
            points[points.len() - 1].1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn servo_approaches_at_max_speed_and_stops_at_target() {
        let drive = Drive::Servo {
            direction: Vector::new(0.0, -1.0),
            target_force: 1.0,
            ramp_time: 0.0,
            gain: 10.0,
            max_speed: 0.1,
        };
        let start = DriveStart::default();
        let v = drive_velocity(&drive, &start, Vector::ZERO, Vector::ZERO, 0.0, 1e-3).unwrap();
        assert_eq!(v, Vector::new(0.0, -0.1));
        // reaction pushes up with exactly the target force: no motion
        let v = drive_velocity(
            &drive,
            &start,
            Vector::ZERO,
            Vector::new(0.0, 1.0),
            0.0,
            1e-3,
        )
        .unwrap();
        assert_eq!(v, Vector::ZERO);
    }

    #[test]
    fn reciprocating_slides_forward_then_back() {
        let drive = Drive::Reciprocating {
            direction: Vector::new(0.0, -1.0),
            target_force: 1.0,
            ramp_time: 0.0,
            gain: 0.0,
            max_speed: 0.1,
            slide: Vector::X,
            sliding_speed: 0.1,
            stroke: 1e-3,
            dwell: 1e-3,
        };
        let start = DriveStart::default();
        let v =
            |t: f64| drive_velocity(&drive, &start, Vector::ZERO, Vector::ZERO, t, 1e-6).unwrap();
        assert_eq!(v(0.5e-3), Vector::ZERO); // dwell
        assert_eq!(v(1.5e-3), Vector::new(0.1, 0.0)); // first stroke (10 ms long)
        assert_eq!(v(12e-3), Vector::new(-0.1, 0.0)); // back
        assert_eq!(v(22e-3), Vector::new(0.1, 0.0)); // second cycle
        let (_, cycles) = drive.sliding(21e-3).unwrap();
        assert!((cycles - 1.0).abs() < 1e-12);
    }

    #[test]
    fn path_is_followed_exactly() {
        let drive = Drive::Path {
            points: vec![(0.0, Vector::ZERO), (1.0, Vector::new(0.0, -1.0))],
        };
        let start = DriveStart::default();
        let v = drive_velocity(&drive, &start, Vector::ZERO, Vector::ZERO, 0.0, 0.5).unwrap();
        assert_eq!(v, Vector::new(0.0, -1.0));
    }
}
