//! Components. A particle is an entity with the kinematic and inertial components below;
//! a rigid body (indenter, bead, ball) is a particle with a [`RigidBody`] and a [`Drive`];
//! a wall is an entity with a [`Wall`]; a bond is an entity with a [`Bond`]. Forces and
//! torques are solver output and stay in the solver's arrays
//! ([`crate::ParticleStore::force`], `torque`, indexed by [`ParticleId`]), not
//! in components: two components cost 40 B per particle, a tenth of the memory budget.

use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};
use tribodem_geometry::Vector;

/// Dense index of a particle into the solver arrays, 0..N, stable for the whole run.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ParticleId(pub u32);

/// Centre position (m).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Position(pub Vector);

/// Centre velocity (m/s).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Velocity(pub Vector);

/// Orientation about the out-of-plane axis (rad).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Angle(pub f64);

/// Angular velocity about the out-of-plane axis (rad/s).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct AngularVelocity(pub f64);

/// Radius (m).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Radius(pub f64);

/// Mass (kg), after any mass scaling.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Mass(pub f64);

/// Moment of inertia about the centre (kg·m²), after any mass scaling.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct MomentOfInertia(pub f64);

/// Index of the particle's material in [`crate::MaterialTable`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaterialIndex(pub u16);

/// How a particle moves.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub enum Motion {
    /// Integrated from its forces.
    #[default]
    Free,
    /// Never moves; acts as an infinite mass in contacts.
    Fixed,
    /// Moves with a prescribed velocity (kinematic): its [`Velocity`] and
    /// [`AngularVelocity`], which forces do not change; infinite mass in contacts.
    Prescribed,
}

impl Motion {
    /// Whether forces move the particle.
    pub fn is_free(&self) -> bool {
        matches!(self, Motion::Free)
    }
}

/// Marks a particle as a named rigid body whose reaction is measured (indenter, bead, ball).
#[derive(Component, Clone, Debug, PartialEq)]
pub struct RigidBody {
    /// Name used by the scenario and the recording (`/bodies/NAME`).
    pub name: String,
}

/// Force that the particles exert on a rigid body or a wall, measured each step (N).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Reaction(pub Vector);

/// How a rigid body or a wall is driven. Kinematic drives give the body an infinite mass in
/// contacts and count its work on the particles as external work.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Drive {
    /// Moves under its own forces and gravity (a dropped ball).
    Free,
    /// Held in place.
    Fixed,
    /// Constant velocity.
    Velocity {
        /// Velocity (m/s).
        velocity: Vector,
        /// Angular velocity (rad/s); ignored for walls.
        #[serde(default)]
        angular_velocity: f64,
    },
    /// Piecewise-linear displacement path: points of (time (s), position (m)), relative to
    /// the stage start; held at the last point afterwards.
    Path {
        /// (time, position) pairs, times increasing.
        points: Vec<(f64, Vector)>,
    },
    /// Free body with a constant applied force in addition to gravity (dead weight) (N).
    Force {
        /// Applied force (N).
        force: Vector,
    },
    /// Free body held by a linear spring and dashpot to an anchor that moves at `velocity`
    /// (an AFM cantilever's base, an indenter's frame): applied force
    /// F = k (x_a − x) − c (v − v_a). The anchor starts at the body's position in the
    /// scenario (the spring relaxed there) and moves only while a `spring` drive is on, so
    /// stages add up (see [`SpringAnchor`]); the body's own mass and rotation stay free. The
    /// reaction of the contacts is then fixed by the body's momentum balance, where a
    /// prescribed body pressing into a hyperstatic network of rigid particles has no unique
    /// one.
    Spring {
        /// Spring stiffness k (N/m).
        stiffness: f64,
        /// Dashpot c (N·s/m) on the velocity relative to the anchor.
        #[serde(default)]
        damping: f64,
        /// Anchor velocity v_a (m/s).
        velocity: Vector,
    },
    /// Servo to a target reaction force along `direction` (PFC servo): the velocity along
    /// `direction` is gain × (F_target(t) − F_measured), limited to `max_speed`, with
    /// F_target ramped linearly from 0 over `ramp_time`.
    Servo {
        /// Unit direction of travel towards the sample (e.g. (0, −1) for an indenter).
        direction: Vector,
        /// Target reaction force along −direction (N).
        target_force: f64,
        /// Time to ramp the target from 0 (s).
        ramp_time: f64,
        /// Servo gain (m/s per N).
        gain: f64,
        /// Speed limit (m/s).
        max_speed: f64,
    },
    /// Ball-on-flat reciprocating sliding (a tribometer): the servo of [`Drive::Servo`],
    /// with an integral term when `integral_time` > 0, along `direction` holds the normal
    /// load, while the body slides along `slide` at
    /// `sliding_speed`, forward for `stroke` then back, from the stage start; a cycle is
    /// one stroke forward and one back (2 · stroke / sliding_speed).
    Reciprocating {
        /// Unit direction of the load, towards the sample (e.g. (0, −1)).
        direction: Vector,
        /// Normal load along −direction (N).
        target_force: f64,
        /// Time to ramp the load from 0 (s).
        ramp_time: f64,
        /// Servo gain (m/s per N).
        gain: f64,
        /// Speed limit of the servo (m/s).
        max_speed: f64,
        /// Unit sliding direction of the first stroke (e.g. (1, 0)).
        slide: Vector,
        /// Sliding speed V (m/s).
        sliding_speed: f64,
        /// Stroke length (m).
        stroke: f64,
        /// Time the body waits under load before sliding (s).
        #[serde(default)]
        dwell: f64,
        /// Integral time T_i of the load servo (s): the servo speed is
        /// gain × (e + ∫e dt / T_i), e the load error (N), so a surface that wears away under
        /// the ball is followed without a standing error. 0 (the default): proportional only.
        #[serde(default)]
        integral_time: f64,
    },
}

impl Drive {
    /// Sliding velocity of a reciprocating drive `elapsed` seconds after its start (zero
    /// during the dwell), and the number of cycles completed.
    pub fn sliding(&self, elapsed: f64) -> Option<(Vector, f64)> {
        let Drive::Reciprocating {
            slide,
            sliding_speed,
            stroke,
            dwell,
            ..
        } = self
        else {
            return None;
        };
        let t = elapsed - dwell;
        if t < 0.0 || *stroke <= 0.0 || *sliding_speed <= 0.0 {
            return Some((Vector::ZERO, 0.0));
        }
        let strokes = t * sliding_speed / stroke;
        let forward = (strokes.floor() as u64).is_multiple_of(2);
        let v = *slide * *sliding_speed * if forward { 1.0 } else { -1.0 };
        Some((v, 0.5 * strokes))
    }
}

impl Drive {
    /// Whether the drive prescribes the motion (infinite mass in contacts).
    pub fn is_kinematic(&self) -> bool {
        !matches!(
            self,
            Drive::Free | Drive::Force { .. } | Drive::Spring { .. }
        )
    }
}

/// Where a rigid body's spring anchor starts: the body's position and drive at step 0 (the
/// stage plan gives the rest, so the anchor at any step is a function of the step alone and
/// a restart finds it again bit for bit).
#[derive(Component, Clone, Debug, PartialEq)]
pub struct SpringAnchor {
    /// Position at step 0 (m).
    pub position: Vector,
    /// Drive at step 0.
    pub drive: Drive,
}

/// When the current drive started (s), for ramps and paths.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveStart {
    /// Start time (s).
    pub time: f64,
    /// Position at the start (m).
    pub position: Vector,
    /// Integral of the load servo's error since the start (N·s), for a servo with an
    /// integral time; it is not integrated while the servo runs at its speed limit.
    pub servo_integral: f64,
}

/// Shape of a wall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum WallShape {
    /// Half-plane through `point` with inward unit `normal` (LAMMPS `xplane`/`yplane`).
    HalfPlane {
        /// A point on the boundary line (m).
        point: Vector,
        /// Inward unit normal (towards the particles).
        normal: Vector,
    },
    /// Two-sided segment from `start` to `end` (PFC wall facet) (m).
    Segment {
        /// First end (m).
        start: Vector,
        /// Second end (m).
        end: Vector,
    },
}

impl WallShape {
    /// The shape moved by `d` (m).
    pub fn translated(&self, d: Vector) -> Self {
        match *self {
            WallShape::HalfPlane { point, normal } => WallShape::HalfPlane {
                point: point + d,
                normal,
            },
            WallShape::Segment { start, end } => WallShape::Segment {
                start: start + d,
                end: end + d,
            },
        }
    }
}

/// A wall. Its current shape is `shape` moved by `displacement`.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct Wall {
    /// Name (`/walls/NAME` in the recording).
    pub name: String,
    /// Index into the wall arrays, 0..W.
    pub index: u32,
    /// Shape at the start of the run.
    pub shape: WallShape,
    /// Material index.
    pub material: u16,
    /// Displacement since the start (m).
    pub displacement: Vector,
    /// Current velocity (m/s).
    pub velocity: Vector,
}

impl Wall {
    /// The wall's current shape.
    pub fn current_shape(&self) -> WallShape {
        self.shape.translated(self.displacement)
    }
}

/// A bond between two particles (the bonded-particle model of the TBC study). Bonds are
/// entities so that breaking one is despawning it; the solver's working state of bond k
/// (forces, moment) lives in [`crate::BondStore`] at `index`.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Bond {
    /// First particle.
    pub a: ParticleId,
    /// Second particle.
    pub b: ParticleId,
    /// Index into the bond arrays, stable for the whole run.
    pub index: u32,
}
