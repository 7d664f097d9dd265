//! Drives of rigid bodies and walls, and the stage plan that changes them.

use bevy_ecs::prelude::*;
use tribodem_core::{Drive, DriveStart, Position, RigidBody, SimulationClock, SpringAnchor, Wall};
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
                    ..Default::default()
                };
            }
        }
        for (wall, mut drive, mut start) in &mut walls {
            if wall.name == change.target {
                *drive = change.drive.clone();
                *start = DriveStart {
                    time: clock.time,
                    position: wall.displacement,
                    ..Default::default()
                };
            }
        }
    }
}

/// The spring anchor of body `target` at the start of `step` and its velocity then (m,
/// m/s): from its start, each stage with a `spring` drive moves it at that drive's velocity
/// for the stage's steps (integer steps × dt, so the sum is the same whichever step it is
/// computed from).
pub fn spring_anchor(
    plan: &StagePlan,
    target: &str,
    start: &SpringAnchor,
    step: u64,
    dt: f64,
) -> (Vector, Vector) {
    let mut segments: Vec<(u64, &Drive)> = vec![(0, &start.drive)];
    segments.extend(
        plan.changes
            .iter()
            .filter(|c| c.target == target && c.at_step <= step)
            .map(|c| (c.at_step, &c.drive)),
    );
    let mut anchor = start.position;
    let mut velocity = Vector::ZERO;
    for (k, (at, drive)) in segments.iter().enumerate() {
        let end = segments.get(k + 1).map_or(step, |next| next.0);
        if let Drive::Spring { velocity: v, .. } = drive {
            anchor += *v * (end.saturating_sub(*at) as f64 * dt);
            if k + 1 == segments.len() {
                velocity = *v;
            }
        }
    }
    (anchor, velocity)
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
        Drive::Free | Drive::Force { .. } | Drive::Spring { .. } => None,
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
        } => {
            let error = servo_error(
                *direction,
                *target_force,
                *ramp_time,
                time - start.time,
                reaction,
            );
            Some(*direction * servo_speed(*gain, *max_speed, error).0)
        }
        Drive::Reciprocating { direction, .. } => {
            let servo = load_servo(drive, start, reaction, time)?;
            let (sliding, _) = drive.sliding(time - start.time).unwrap_or_default();
            Some(*direction * servo.speed + sliding)
        }
    }
}

/// Load error of a servo (N): the ramped target minus the reaction measured along −direction.
fn servo_error(
    direction: Vector,
    target_force: f64,
    ramp_time: f64,
    elapsed: f64,
    reaction: Vector,
) -> f64 {
    let ramp = if ramp_time > 0.0 {
        (elapsed / ramp_time).clamp(0.0, 1.0)
    } else {
        1.0
    };
    target_force * ramp + reaction.dot(direction)
}

/// Servo speed (m/s) along its direction, gain × error, limited to ±max_speed; and whether
/// the limit acted.
fn servo_speed(gain: f64, max_speed: f64, error: f64) -> (f64, bool) {
    let wanted = gain * error;
    let speed = wanted.clamp(-max_speed, max_speed);
    (speed, speed != wanted)
}

/// The load servo of a reciprocating drive at `time`.
struct LoadServo {
    /// Speed along the load direction (m/s).
    speed: f64,
    /// Whether the speed limit acted.
    limited: bool,
    /// Load error (N).
    error: f64,
    /// Integral time (s); 0: proportional only.
    integral_time: f64,
}

/// The servo of a `reciprocating` drive: gain × (e + ∫e dt / T_i), limited; None for other
/// drives.
fn load_servo(drive: &Drive, start: &DriveStart, reaction: Vector, time: f64) -> Option<LoadServo> {
    let Drive::Reciprocating {
        direction,
        target_force,
        ramp_time,
        gain,
        max_speed,
        integral_time,
        ..
    } = drive
    else {
        return None;
    };
    let error = servo_error(
        *direction,
        *target_force,
        *ramp_time,
        time - start.time,
        reaction,
    );
    let integral = if *integral_time > 0.0 {
        start.servo_integral / integral_time
    } else {
        0.0
    };
    let (speed, limited) = servo_speed(*gain, *max_speed, error + integral);
    Some(LoadServo {
        speed,
        limited,
        error,
        integral_time: *integral_time,
    })
}

/// Integrate the load error of a reciprocating drive's servo with an integral time over the
/// step (N·s), after [`drive_velocity`] used the integral so far; not while the servo runs at
/// its speed limit (so it does not wind up while the ball is out of contact).
pub fn advance_servo_integral(
    drive: &Drive,
    start: &mut DriveStart,
    reaction: Vector,
    time: f64,
    dt: f64,
) {
    if let Some(servo) = load_servo(drive, start, reaction, time) {
        if servo.integral_time > 0.0 && !servo.limited {
            start.servo_integral += servo.error * dt;
        }
    }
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
            integral_time: 0.0,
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
    fn integral_servo_removes_a_standing_error_and_does_not_wind_up() {
        let pi = |integral_time: f64, max_speed: f64| Drive::Reciprocating {
            direction: Vector::new(0.0, -1.0),
            target_force: 5.0,
            ramp_time: 0.0,
            gain: 0.02,
            max_speed,
            slide: Vector::X,
            sliding_speed: 0.1,
            stroke: 1e-3,
            dwell: 1.0,
            integral_time,
        };
        // the ball carries 4 N of its 5 N: 1 N of error
        let reaction = Vector::new(0.0, 4.0);
        let speed = |d: &Drive, s: &DriveStart| {
            -drive_velocity(d, s, Vector::ZERO, reaction, 0.0, 1e-6)
                .unwrap()
                .y
        };
        // proportional only: 0.02 m/s per N, no state
        let (p, mut start) = (pi(0.0, 1.0), DriveStart::default());
        advance_servo_integral(&p, &mut start, reaction, 0.0, 1e-6);
        assert_eq!(start.servo_integral, 0.0);
        assert!((speed(&p, &start) - 0.02).abs() < 1e-15);
        // with T_i = 10 µs, 10 µs of 1 N error adds the proportional speed once more
        let d = pi(1e-5, 1.0);
        for _ in 0..10 {
            advance_servo_integral(&d, &mut start, reaction, 0.0, 1e-6);
        }
        assert!((start.servo_integral - 1e-5).abs() < 1e-18);
        assert!((speed(&d, &start) - 0.04).abs() < 1e-12);
        // at the speed limit the error is not integrated
        let (limited, mut start) = (pi(1e-5, 0.01), DriveStart::default());
        advance_servo_integral(&limited, &mut start, reaction, 0.0, 1e-6);
        assert_eq!(start.servo_integral, 0.0);
        assert_eq!(speed(&limited, &start), 0.01);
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

    /// The anchor moves only while a spring drive is on, and the stages add up.
    #[test]
    fn the_spring_anchor_adds_up_the_spring_stages() {
        let spring = |vy: f64| Drive::Spring {
            stiffness: 1.0,
            damping: 0.0,
            velocity: Vector::new(0.0, vy),
        };
        let change = |at_step: u64, drive: Drive| StageChange {
            at_step,
            target: "bead".into(),
            drive,
        };
        let plan = StagePlan {
            stages: Vec::new(),
            changes: vec![
                change(10, spring(-1.0)),
                change(30, Drive::Fixed),
                change(40, spring(2.0)),
            ],
        };
        let start = SpringAnchor {
            position: Vector::new(0.0, 5.0),
            drive: Drive::Fixed,
        };
        let at = |step| spring_anchor(&plan, "bead", &start, step, 0.5);
        assert_eq!(at(10), (Vector::new(0.0, 5.0), Vector::new(0.0, -1.0)));
        assert_eq!(at(20), (Vector::new(0.0, 0.0), Vector::new(0.0, -1.0)));
        assert_eq!(at(35), (Vector::new(0.0, -5.0), Vector::ZERO));
        assert_eq!(at(44), (Vector::new(0.0, -1.0), Vector::new(0.0, 2.0)));
        assert_eq!(
            spring_anchor(&plan, "other", &start, 44, 0.5).0,
            start.position
        );
    }
}
