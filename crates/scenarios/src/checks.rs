//! Load-time checks of a scenario that its types cannot express: every number a drive, the
//! domain or the recording takes finite and in range, path times increasing, names unique,
//! one law per pair, no wall through the particles. Each failure names the field and says
//! what would be valid; a scenario that passes cannot fail later with a wrong cause.

use crate::build::{finite_positive, Ctx};
use crate::error::ScenarioError;
use crate::spec::ShapeSpec;
use crate::spec::{DomainSpec, PairGroups, ParticleSpec, Scenario};
use tribodem_core::{Drive, ParticleShape, WallShape};
use tribodem_geometry::{NeighbourList, NeighbourSettings, Vector};

/// Every number a drive takes, checked: unit directions, finite non-negative gains, times
/// and forces, positive speeds and strokes, finite velocities and forces, path points in
/// increasing time.
pub(crate) fn drive(drive: &Drive, path: &str, ctx: &Ctx) -> Result<(), ScenarioError> {
    let f = DriveFields { path, ctx };
    match *drive {
        Drive::Servo {
            direction,
            target_force,
            ramp_time,
            gain,
            max_speed,
        } => {
            f.unit(direction, "direction")?;
            f.non_negative(target_force, "target_force")?;
            f.non_negative(ramp_time, "ramp_time")?;
            f.non_negative(gain, "gain")?;
            f.positive(max_speed, "max_speed", "the speed limit")
        }
        Drive::Reciprocating {
            direction,
            target_force,
            ramp_time,
            gain,
            max_speed,
            slide,
            sliding_speed,
            stroke,
            dwell,
            integral_time,
        } => {
            f.unit(direction, "direction")?;
            f.unit(slide, "slide")?;
            f.non_negative(integral_time, "integral_time")?;
            f.non_negative(target_force, "target_force")?;
            f.non_negative(ramp_time, "ramp_time")?;
            f.non_negative(gain, "gain")?;
            f.non_negative(dwell, "dwell")?;
            f.positive(max_speed, "max_speed", "the speed limit")?;
            f.positive(sliding_speed, "sliding_speed", "the sliding speed")?;
            f.positive(stroke, "stroke", "the stroke")
        }
        Drive::Spring {
            stiffness,
            damping,
            velocity,
        } => {
            f.positive(stiffness, "stiffness", "the spring stiffness")?;
            if !(damping.is_finite() && damping >= 0.0) {
                return Err(f.invalid("damping", damping, "must be finite and ≥ 0 (N·s/m)"));
            }
            f.finite(velocity, "velocity")
        }
        Drive::Velocity {
            velocity,
            angular_velocity,
        } => {
            f.finite(velocity, "velocity")?;
            if !angular_velocity.is_finite() {
                let reason = "must be finite (rad/s)";
                return Err(f.invalid("angular_velocity", angular_velocity, reason));
            }
            Ok(())
        }
        Drive::Force { force } => f.finite(force, "force"),
        Drive::Path { ref points } => path_points(points, &f),
        Drive::Free | Drive::Fixed => Ok(()),
    }
}

/// The points of a path drive: at least one, times finite, ≥ 0 and increasing, positions
/// finite.
fn path_points(points: &[(f64, Vector)], f: &DriveFields) -> Result<(), ScenarioError> {
    if points.is_empty() {
        let reason = "a path needs at least one (time, (x, y)) point";
        return Err(f.invalid("points", "[]", reason));
    }
    for (k, (t, x)) in points.iter().enumerate() {
        if !t.is_finite() || *t < 0.0 {
            let reason = "a path time is finite and ≥ 0 (s from the stage's start)";
            return Err(f.invalid(&format!("points[{k}].0"), t, reason));
        }
        f.finite(*x, &format!("points[{k}].1"))?;
        if k > 0 && *t <= points[k - 1].0 {
            return Err(f.invalid(
                &format!("points[{k}].0"),
                t,
                format!(
                    "path times must increase: {t} s follows {} s (the body would jump)",
                    points[k - 1].0
                ),
            ));
        }
    }
    Ok(())
}

/// The fields of one drive at `path`, for the refusals that name them.
struct DriveFields<'a> {
    path: &'a str,
    ctx: &'a Ctx<'a>,
}

impl DriveFields<'_> {
    fn invalid(
        &self,
        field: &str,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> ScenarioError {
        self.ctx
            .invalid(format!("{}.{field}", self.path), value, reason)
    }
    fn unit(&self, v: Vector, field: &str) -> Result<(), ScenarioError> {
        if v.is_finite() && (v.length() - 1.0).abs() < 1e-6 {
            return Ok(());
        }
        let reason = "must be a unit vector, e.g. (0.0, -1.0)";
        Err(self.invalid(field, format!("{v:?}"), reason))
    }
    fn non_negative(&self, v: f64, field: &str) -> Result<(), ScenarioError> {
        if v.is_finite() && v >= 0.0 {
            return Ok(());
        }
        Err(self.invalid(field, v, "must be finite and ≥ 0"))
    }
    fn finite(&self, v: Vector, field: &str) -> Result<(), ScenarioError> {
        if v.is_finite() {
            return Ok(());
        }
        Err(self.invalid(field, format!("{v:?}"), "must be finite"))
    }
    fn positive(&self, v: f64, field: &str, what: &str) -> Result<(), ScenarioError> {
        finite_positive(self.ctx, &format!("{}.{field}", self.path), v, what)
    }
}

/// Finite origins of the particle generators (a NaN origin makes every particle NaN).
pub(crate) fn generator_origins(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
    for (k, p) in s.particles.iter().enumerate() {
        let origin = match p {
            ParticleSpec::JitteredLattice { origin, .. }
            | ParticleSpec::HexagonalLattice { origin, .. }
            | ParticleSpec::DensePacking { origin, .. }
            | ParticleSpec::ColumnarCoating { origin, .. } => *origin,
            ParticleSpec::Single { .. } => continue,
        };
        if !origin.is_finite() {
            return Err(ctx.invalid(
                format!("particles[{k}].origin"),
                format!("{origin:?}"),
                "must be finite (m)",
            ));
        }
    }
    Ok(())
}

/// An explicit domain is a finite box with min < max on both axes.
pub(crate) fn domain(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
    if let DomainSpec::Box { min, max } = s.domain {
        if !(min.is_finite() && max.is_finite() && min.x < max.x && min.y < max.y) {
            return Err(ctx.invalid(
                "domain",
                format!("min {min:?}, max {max:?}"),
                "an explicit domain needs finite corners with min < max along x and y",
            ));
        }
    }
    Ok(())
}

/// A frame interval of at least one step.
pub(crate) fn recording(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
    if s.recording.state_interval == 0 {
        return Err(ctx.invalid(
            "recording.state_interval",
            0,
            "the steps between particle frames must be ≥ 1",
        ));
    }
    if s.recording.restart_interval == Some(0) {
        return Err(ctx.invalid(
            "recording.restart_interval",
            0,
            "the steps between full-state records must be ≥ 1 (leave it out for 10 × state_interval)",
        ));
    }
    Ok(())
}

/// Unique body names: each records on `/bodies/NAME`.
pub(crate) fn unique_body_names(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
    for (k, b) in s.bodies.iter().enumerate() {
        if let Some(j) = s.bodies[..k].iter().position(|o| o.name == b.name) {
            return Err(ctx.inconsistent(format!(
                "bodies[{j}] and bodies[{k}] share the name `{}`: each body records on /bodies/NAME, give them different names",
                b.name
            )));
        }
    }
    Ok(())
}

/// One law per pair of materials and groups: a second one would silently replace the
/// first, and its time step limit with it.
pub(crate) fn unique_laws(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
    let key = |pair: &(String, String), between: PairGroups| {
        let (a, b) = if pair.0 <= pair.1 {
            (pair.0.clone(), pair.1.clone())
        } else {
            (pair.1.clone(), pair.0.clone())
        };
        (a, b, between)
    };
    for (k, law) in s.laws.iter().enumerate() {
        let this = key(&law.pair, law.between);
        if let Some(j) = s.laws[..k]
            .iter()
            .position(|o| key(&o.pair, o.between) == this)
        {
            return Err(ctx.inconsistent(format!(
                "laws[{j}] and laws[{k}] are both for ({}, {}) between `{}`: keep one of them",
                this.0,
                this.1,
                this.2.name()
            )));
        }
    }
    Ok(())
}

/// No particle starts inside a wall's material side by more than half its radius (the
/// initial-overlap rule for particle pairs): a wall placed through a bed would push the
/// particles out with energy from nothing.
pub(crate) fn wall_overlaps(
    s: &Scenario,
    positions: &[Vector],
    radii: &[f64],
    ctx: &Ctx,
) -> Result<(), ScenarioError> {
    for w in &s.walls {
        for (i, (x, r)) in positions.iter().zip(radii).enumerate() {
            let gap = match w.shape {
                WallShape::HalfPlane { point, normal } => (*x - point).dot(normal),
                WallShape::Segment { start, end } => {
                    let d = end - start;
                    let t = ((*x - start).dot(d) / d.length_squared()).clamp(0.0, 1.0);
                    (*x - (start + d * t)).length()
                }
            };
            let overlap = r - gap;
            if overlap > 0.5 * r {
                return Err(ctx.inconsistent(format!(
                    "particle {i} at ({:.4e}, {:.4e}) m starts {overlap:.3e} m into wall `{}`, more than half its radius {r:.3e} m; \
                     move the wall or the particles (a wall through the bed would push them out with energy from nothing)",
                    x.x, x.y, w.name
                )));
            }
        }
    }
    Ok(())
}

/// The scalar settings: time step, skin, mass scaling, damping and gravity in range, a disc
/// thickness > 0, at least one stage; the particle shape they give.
pub(crate) fn settings(s: &Scenario, ctx: &Ctx) -> Result<ParticleShape, ScenarioError> {
    finite_positive(ctx, "time_step", s.time_step, "the time step")?;
    finite_positive(ctx, "skin", s.skin, "the neighbour skin")?;
    finite_positive(
        ctx,
        "mass_scaling",
        s.mass_scaling,
        "the mass-scaling factor",
    )?;
    if !(0.0..1.0).contains(&s.damping.local) {
        return Err(ctx.invalid(
            "damping.local",
            s.damping.local,
            "Cundall local damping needs 0 ≤ α < 1",
        ));
    }
    if !(s.damping.viscous >= 0.0 && s.damping.viscous.is_finite()) {
        return Err(ctx.invalid(
            "damping.viscous",
            s.damping.viscous,
            "must be finite and ≥ 0 (1/s)",
        ));
    }
    if !s.gravity.is_finite() {
        return Err(ctx.invalid("gravity", format!("{:?}", s.gravity), "must be finite"));
    }
    let shape = match s.shape {
        ShapeSpec::Disc { thickness } => {
            finite_positive(ctx, "shape.thickness", thickness, "the disc thickness")?;
            ParticleShape::Disc { thickness }
        }
        ShapeSpec::Sphere => ParticleShape::Sphere,
    };
    if s.stages.is_empty() {
        return Err(ctx.inconsistent("`stages` is empty: give at least one stage, e.g. `stages: [(name: \"run\", steps: 1000)]`"));
    }
    Ok(shape)
}

/// Every drive of the scenario (bodies', walls', stage changes'), checked by [`drive`].
pub(crate) fn drives(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
    let drives = s
        .bodies
        .iter()
        .enumerate()
        .map(|(k, b)| (&b.drive, format!("bodies[{k}].drive")))
        .chain(
            s.walls
                .iter()
                .enumerate()
                .map(|(k, w)| (&w.drive, format!("walls[{k}].drive"))),
        )
        .chain(s.stages.iter().enumerate().flat_map(|(k, st)| {
            st.drives
                .iter()
                .enumerate()
                .map(move |(c, d)| (&d.drive, format!("stages[{k}].drives[{c}].drive")))
        }));
    for (drive, path) in drives {
        self::drive(drive, &path, ctx)?;
    }
    Ok(())
}

/// Every wall well formed (a unit normal, two distinct segment ends), names unique, no two
/// half-planes that coincide or face each other with no space between them.
pub(crate) fn walls(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
    for (k, w) in s.walls.iter().enumerate() {
        match w.shape {
            WallShape::HalfPlane { point, normal } => {
                if !(point.is_finite()
                    && normal.is_finite()
                    && (normal.length() - 1.0).abs() < 1e-9)
                {
                    return Err(ctx.invalid(
                        format!("walls[{k}].shape.normal"),
                        format!("{normal:?}"),
                        "a half-plane needs a finite point and a unit normal",
                    ));
                }
            }
            WallShape::Segment { start, end } => {
                if !(start.is_finite() && end.is_finite()) || start == end {
                    return Err(ctx.invalid(
                        format!("walls[{k}].shape"),
                        format!("{start:?}–{end:?}"),
                        "a segment needs two distinct finite ends",
                    ));
                }
            }
        }
        for (k2, w2) in s.walls.iter().enumerate().skip(k + 1) {
            if w.name == w2.name {
                return Err(ctx.inconsistent(format!(
                    "walls[{k}] and walls[{k2}] share the name `{}`",
                    w.name
                )));
            }
            if let (
                WallShape::HalfPlane {
                    point: p1,
                    normal: n1,
                },
                WallShape::HalfPlane {
                    point: p2,
                    normal: n2,
                },
            ) = (w.shape, w2.shape)
            {
                let opposite = n1.dot(n2) < -1.0 + 1e-9;
                if opposite && (p2 - p1).dot(n1) <= 0.0 {
                    return Err(ctx.inconsistent(format!(
                        "walls `{}` and `{}` overlap: they face each other with no space between them (their material sides do not intersect)",
                        w.name, w2.name
                    )));
                }
                if n1.dot(n2) > 1.0 - 1e-12 && ((p2 - p1).dot(n1)).abs() < 1e-15 {
                    return Err(
                        ctx.inconsistent(format!("walls `{}` and `{}` coincide", w.name, w2.name))
                    );
                }
            }
        }
    }
    Ok(())
}

/// No two particles start overlapping by more than half the smaller radius.
pub(crate) fn initial_overlaps(
    positions: &[Vector],
    radii: &[f64],
    ctx: &Ctx,
) -> Result<(), ScenarioError> {
    let mut list = NeighbourList::new(NeighbourSettings::default());
    list.build(positions, radii);
    for (&i, &j) in list.owners.iter().zip(&list.partners) {
        let (i, j) = (i as usize, j as usize);
        let overlap = radii[i] + radii[j] - (positions[i] - positions[j]).length();
        if overlap > 0.5 * radii[i].min(radii[j]) {
            return Err(ctx.inconsistent(format!(
                "particles {i} and {j} start overlapping by {overlap:.3e} m, more than half the smaller radius; \
                 the run would explode. Space the particles further apart"
            )));
        }
    }
    Ok(())
}
