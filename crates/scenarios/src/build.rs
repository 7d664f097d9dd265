//! Assemble a world and a step schedule from a scenario, refusing what is not physical.

use crate::error::ScenarioError;
use crate::generators::{columnar_coating, generated_sites, packing_request, ColumnarCoating};
use crate::packing;
use crate::spec::*;
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::LogLevel;
use tribodem_contact_laws::{
    build_law, mix_geometric, LawRegistry, LawSpec, MixingRule, PairContext,
};
use tribodem_core::health::EnergyWatch;
use tribodem_core::*;
use tribodem_geometry::{NeighbourList, NeighbourSettings, Vector};
use tribodem_materials::{rayleigh_time_step, Material};
use tribodem_solvers::explicit::{RunPlan, StageChange, StagePlan};
use tribodem_solvers::hertz_probe::{record_hertz_predictions, HertzProbe, HertzProbes};
use tribodem_solvers::indentation::{measure_indentation, IndentationProbe};
use tribodem_solvers::nscd::{GroupRelation, NscdConfig, NscdLawTable, NscdStats, NscdWorkspace};
use tribodem_solvers::timestep::{pair_critical_time_step, Lightest};

/// Options of a build.
#[derive(Default)]
pub struct BuildOptions<'a> {
    /// File name for messages.
    pub file: String,
    /// Laws registered from outside the core crates.
    pub registry: Option<&'a LawRegistry>,
    /// Threads (0 = all cores).
    pub threads: usize,
    /// Where to record; `None` = no recording.
    pub recorder: Option<Recorder>,
    /// Override the total number of steps.
    pub steps: Option<u64>,
}

/// Numbers found while building, for the run summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BuildInfo {
    /// Particles, bodies included.
    pub particles: usize,
    /// Walls.
    pub walls: usize,
    /// Critical time step of the explicit scheme (s).
    pub critical_time_step: f64,
    /// The mode and pair that set it.
    pub critical_mode: String,
    /// Smallest Rayleigh time step over materials with Hertz/Mindlin laws (s).
    pub rayleigh_time_step: Option<f64>,
    /// Time step / critical time step.
    pub time_step_ratio: f64,
    /// Steps to run.
    pub total_steps: u64,
}

/// A built experiment: the simulation and what was learned building it.
pub struct Experiment {
    /// The simulation.
    pub simulation: Simulation,
    /// Build numbers.
    pub info: BuildInfo,
}

pub(crate) struct Ctx<'s> {
    pub(crate) file: &'s str,
}

impl Ctx<'_> {
    pub(crate) fn invalid(
        &self,
        path: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.to_owned(),
            path: path.into(),
            value: readable_number(value.to_string()),
            reason: reason.into(),
        }
    }
    pub(crate) fn inconsistent(&self, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Inconsistent {
            file: self.file.to_owned(),
            message: message.into(),
        }
    }
}

/// A number as a person reads it: a long decimal form (`1e308` is 309 digits in Rust's
/// `Display`) in scientific notation; anything else as it was.
fn readable_number(text: String) -> String {
    match text.parse::<f64>() {
        Ok(v) if text.len() > 16 => format!("{v:e}"),
        _ => text,
    }
}

pub(crate) fn finite_positive(
    ctx: &Ctx,
    path: &str,
    v: f64,
    what: &str,
) -> Result<(), ScenarioError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ctx.invalid(path, v, format!("{what} must be finite and > 0")))
    }
}

/// A (min, max) size range: finite, min > 0, min ≤ max; `symbol` names it (d or r).
fn size_range(ctx: &Ctx, path: &str, range: (f64, f64), symbol: &str) -> Result<(), ScenarioError> {
    finite_positive(ctx, &format!("{path}.0"), range.0, "a size")?;
    if range.1 >= range.0 && range.1.is_finite() {
        Ok(())
    } else {
        Err(ctx.invalid(
            path,
            format!("{range:?}"),
            format!("needs {symbol}_min ≤ {symbol}_max"),
        ))
    }
}

/// One particle to spawn.
#[derive(Clone, Copy)]
struct Seed {
    position: Vector,
    radius: f64,
    material: u16,
    velocity: Vector,
    angular_velocity: f64,
    fixed: bool,
    /// Group (column) of the particle; 0 = none.
    group: u32,
}

impl Seed {
    /// A free particle at rest, in no group (what the lattice and packing generators make).
    fn at_rest((position, radius): (Vector, f64), material: u16) -> Self {
        Self {
            position,
            radius,
            material,
            velocity: Vector::ZERO,
            angular_velocity: 0.0,
            fixed: false,
            group: 0,
        }
    }
}

/// Reorder the grains by [`ParticleOrder::Spatial`]: strips two largest diameters wide.
fn sort_in_space(grains: &mut [Seed]) {
    let positions: Vec<Vector> = grains.iter().map(|g| g.position).collect();
    let largest = grains.iter().map(|g| g.radius).fold(0.0, f64::max);
    let order = tribodem_geometry::order::strip_order(&positions, 4.0 * largest);
    let listed = grains.to_vec();
    for (slot, k) in grains.iter_mut().zip(order) {
        *slot = listed[k];
    }
}

fn materials(s: &Scenario, ctx: &Ctx) -> Result<MaterialTable, ScenarioError> {
    let mut table = MaterialTable::default();
    for (k, m) in s.materials.iter().enumerate() {
        let mat = Material::new(&m.name, m.youngs_modulus, m.poisson_ratio, m.density);
        mat.validate()
            .map_err(|e| ctx.invalid(format!("materials[{k}]"), &m.name, e.to_string()))?;
        if table.index_of(&m.name).is_some() {
            return Err(ctx.inconsistent(format!("material `{}` is defined twice", m.name)));
        }
        table.materials.push(mat);
        table.rigid.push(m.rigid);
    }
    Ok(table)
}

fn material_index(
    table: &MaterialTable,
    name: &str,
    path: &str,
    ctx: &Ctx,
) -> Result<u16, ScenarioError> {
    table.index_of(name).ok_or_else(|| {
        let known: Vec<&str> = table.materials.iter().map(|m| m.name.as_str()).collect();
        ctx.inconsistent(format!(
            "{path}: unknown material `{name}`; defined materials: [{}]",
            known.join(", ")
        ))
    })
}

fn particle_seeds(
    s: &Scenario,
    table: &MaterialTable,
    ctx: &Ctx,
) -> Result<Vec<Seed>, ScenarioError> {
    let mut seeds = Vec::new();
    for (k, p) in s.particles.iter().enumerate() {
        let path = format!("particles[{k}]");
        match p {
            ParticleSpec::Single {
                position,
                radius,
                material,
                velocity,
                angular_velocity,
                fixed,
            } => {
                finite_positive(ctx, &format!("{path}.radius"), *radius, "a radius")?;
                if !(position.is_finite() && velocity.is_finite() && angular_velocity.is_finite()) {
                    return Err(ctx.invalid(
                        &path,
                        format!("{position:?}"),
                        "position and velocity must be finite",
                    ));
                }
                seeds.push(Seed {
                    position: *position,
                    radius: *radius,
                    material: material_index(table, material, &path, ctx)?,
                    velocity: *velocity,
                    angular_velocity: *angular_velocity,
                    fixed: *fixed,
                    group: 0,
                });
            }
            ParticleSpec::JitteredLattice {
                spacing,
                diameter,
                material,
                ..
            } => {
                size_range(ctx, &format!("{path}.diameter"), *diameter, "d")?;
                if spacing.is_nan() || *spacing < diameter.1 {
                    return Err(ctx.invalid(
                        format!("{path}.spacing"),
                        spacing,
                        format!(
                            "the lattice spacing must be at least d_max = {}",
                            diameter.1
                        ),
                    ));
                }
                let m = material_index(table, material, &path, ctx)?;
                let sites = generated_sites(p, s.seed).unwrap_or_default();
                seeds.extend(sites.into_iter().map(|site| Seed::at_rest(site, m)));
            }
            ParticleSpec::HexagonalLattice {
                spacing,
                radius,
                material,
                ..
            } => {
                size_range(ctx, &format!("{path}.radius"), *radius, "r")?;
                if spacing.is_nan() || *spacing < 2.0 * radius.1 * (1.0 - 1e-12) {
                    return Err(ctx.invalid(
                        format!("{path}.spacing"),
                        spacing,
                        format!(
                            "the centre spacing must be at least 2 r_max = {}",
                            2.0 * radius.1
                        ),
                    ));
                }
                let m = material_index(table, material, &path, ctx)?;
                let sites = generated_sites(p, s.seed).unwrap_or_default();
                seeds.extend(sites.into_iter().map(|site| Seed::at_rest(site, m)));
            }
            ParticleSpec::DensePacking { material, .. } => {
                if let Some(request) = packing_request(p, s.seed) {
                    packing::check(&request).map_err(|refusal| {
                        ctx.invalid(
                            format!("{path}.{}", refusal.field),
                            refusal.value,
                            refusal.reason,
                        )
                    })?;
                }
                let m = material_index(table, material, &path, ctx)?;
                let sites = generated_sites(p, s.seed).unwrap_or_default();
                seeds.extend(sites.into_iter().map(|site| Seed::at_rest(site, m)));
            }
            ParticleSpec::ColumnarCoating {
                origin,
                length,
                height,
                diameter,
                column_width,
                roughness,
                material,
                fixed_base,
                seed,
            } => {
                size_range(ctx, &format!("{path}.diameter"), *diameter, "d")?;
                size_range(ctx, &format!("{path}.column_width"), *column_width, "w")?;
                finite_positive(
                    ctx,
                    &format!("{path}.length"),
                    *length,
                    "the coating length",
                )?;
                finite_positive(
                    ctx,
                    &format!("{path}.height"),
                    *height,
                    "the coating height",
                )?;
                if !(roughness.is_finite() && *roughness >= 0.0 && *roughness < *height) {
                    return Err(ctx.invalid(
                        format!("{path}.roughness"),
                        roughness,
                        "the roughness must be ≥ 0 and below the height (m)",
                    ));
                }
                if column_width.0 < 2.0 * diameter.1 {
                    return Err(ctx.invalid(
                        format!("{path}.column_width"),
                        format!("{column_width:?}"),
                        "a column must be at least two particle diameters wide",
                    ));
                }
                // a coating of more discs than this is a typo (a length in µm read as m)
                const MAX_DISCS: f64 = 2e7;
                let estimate =
                    length * height / (0.25 * std::f64::consts::PI * diameter.0 * diameter.0);
                if estimate.is_nan() || estimate > MAX_DISCS {
                    return Err(ctx.invalid(
                        format!("{path}.length"),
                        format!("{length:e} × {height:e} m with d_min = {:e} m", diameter.0),
                        format!("that is about {estimate:.3e} discs; at most {MAX_DISCS:e} are generated (check the units: m)"),
                    ));
                }
                let m = material_index(table, material, &path, ctx)?;
                let first_group = seeds.iter().map(|s| s.group).max().unwrap_or(0);
                let coating = columnar_coating(&ColumnarCoating {
                    origin: *origin,
                    length: *length,
                    height: *height,
                    diameter: *diameter,
                    column_width: *column_width,
                    roughness: *roughness,
                    seed: seed.unwrap_or(s.seed),
                });
                // the substrate: discs within a quarter of d_min of the bottom line
                let base = origin.y + 0.25 * diameter.0;
                seeds.extend(coating.into_iter().map(|p| Seed {
                    position: p.position,
                    radius: p.radius,
                    material: m,
                    velocity: Vector::ZERO,
                    angular_velocity: 0.0,
                    fixed: *fixed_base && p.position.y - p.radius < base,
                    group: first_group + p.column,
                }));
            }
        }
    }
    Ok(seeds)
}

/// The law entry of a material pair for a group relation: the last entry of the pair whose
/// `between` is that relation or `any` (so a later, narrower entry overrides an `any`).
fn pair_law<'s>(s: &'s Scenario, a: &str, b: &str, same_group: bool) -> Option<&'s LawSpec> {
    let wanted = if same_group {
        PairGroups::SameGroup
    } else {
        PairGroups::DifferentGroups
    };
    s.laws
        .iter()
        .rev()
        .find(|l| {
            ((l.pair.0 == a && l.pair.1 == b) || (l.pair.0 == b && l.pair.1 == a))
                && (l.between == PairGroups::Any || l.between == wanted)
        })
        .map(|l| &l.law)
}

fn pair_table(
    s: &Scenario,
    table: &MaterialTable,
    used: &[(u16, u16)],
    registry: &LawRegistry,
    ctx: &Ctx,
) -> Result<PairTable, ScenarioError> {
    let n = table.materials.len();
    for (k, l) in s.laws.iter().enumerate() {
        for m in [&l.pair.0, &l.pair.1] {
            material_index(table, m, &format!("laws[{k}].pair"), ctx)?;
        }
    }
    let grouped = s.laws.iter().any(|l| l.between != PairGroups::Any);
    let mut out = PairTable {
        count: n,
        table: vec![u16::MAX; n * n],
        same_group: if grouped {
            vec![u16::MAX; n * n]
        } else {
            Vec::new()
        },
        ..Default::default()
    };
    for &(a, b) in used {
        for same in [false, true] {
            let slots = if same { &out.same_group } else { &out.table };
            if slots.is_empty() || slots[a as usize * n + b as usize] != u16::MAX {
                continue;
            }
            let (na, nb) = (
                table.materials[a as usize].name.as_str(),
                table.materials[b as usize].name.as_str(),
            );
            if same {
                let (own, any) = (pair_law(s, na, nb, true), pair_law(s, na, nb, false));
                let shared = matches!((own, any), (Some(x), Some(y)) if std::ptr::eq(x, y));
                if shared || (own.is_none() && a != b) {
                    continue; // the different-group law serves: copied in below
                }
            }
            let spec = pair_spec(s, table, a, b, same, ctx)?;
            let (ma, mb) = (&table.materials[a as usize], &table.materials[b as usize]);
            let rigid_b = table.rigid[b as usize];
            let context = PairContext::new(na, ma, nb, (!rigid_b).then_some(mb));
            let law = build_law(&spec, &context, registry)
                .map_err(|e| ctx.inconsistent(e.to_string()))?;
            let index = out.laws.len() as u16;
            out.laws.push(law);
            let slots = if same {
                &mut out.same_group
            } else {
                &mut out.table
            };
            slots[a as usize * n + b as usize] = index;
            slots[b as usize * n + a as usize] = index;
        }
    }
    for (same, any) in out.same_group.iter_mut().zip(&out.table) {
        if *same == u16::MAX {
            *same = *any;
        }
    }
    out.update_ranges();
    Ok(out)
}

/// The law of a material pair for a group relation, from the table or by mixing.
fn pair_spec(
    s: &Scenario,
    table: &MaterialTable,
    a: u16,
    b: u16,
    same: bool,
    ctx: &Ctx,
) -> Result<LawSpec, ScenarioError> {
    let (na, nb) = (
        table.materials[a as usize].name.as_str(),
        table.materials[b as usize].name.as_str(),
    );
    if let Some(spec) = pair_law(s, na, nb, same) {
        return Ok(spec.clone());
    }
    match (s.mixing, pair_law(s, na, na, same), pair_law(s, nb, nb, same)) {
        (MixingRule::Geometric, Some(x), Some(y)) => mix_geometric(x, y).ok_or_else(|| {
            ctx.inconsistent(format!(
                "pair ({na}, {nb}) has no law and the laws of ({na}, {na}) and ({nb}, {nb}) use different models, so `geometric` mixing cannot combine them; add a `laws` entry for the pair"
            ))
        }),
        _ if same => Err(ctx.inconsistent(format!(
            "no law for two `{na}`/`{nb}` particles of the same group (column); add `(pair: (\"{na}\", \"{nb}\"), between: same_group, law: ...)` or one with `between: any`"
        ))),
        _ => Err(missing_pair(s, na, nb, ctx)),
    }
}

/// The impulse laws of an NSCD scenario, checked: every law an impulse law with physical
/// parameters, every pair that can touch covered for each group relation it can have.
fn nscd_law_table(
    s: &Scenario,
    table: &MaterialTable,
    used: &[(u16, u16)],
    seeds: &[Seed],
    ctx: &Ctx,
) -> Result<NscdLawTable, ScenarioError> {
    let mut out = NscdLawTable::new(table.materials.len());
    for (k, entry) in s.laws.iter().enumerate() {
        let LawSpec::Nscd(law) = &entry.law else {
            return Err(ctx.invalid(
                format!("laws[{k}].law"),
                entry.law.kind(),
                "a force law of solver `explicit`; solver `nscd` takes impulse laws: `nscd(iqs_clb(...))`, `nscd(iqs_ds_clb(...))`, `nscd(rst_clb(...))` or `nscd(iqs_wet_ds_clb(...))`",
            ));
        };
        law.check()
            .map_err(|e| ctx.invalid(format!("laws[{k}].law.{}", e.field), e.value, e.reason))?;
        let a = material_index(table, &entry.pair.0, &format!("laws[{k}].pair"), ctx)?;
        let b = material_index(table, &entry.pair.1, &format!("laws[{k}].pair"), ctx)?;
        let relation = match entry.between {
            PairGroups::Any => GroupRelation::Any,
            PairGroups::SameGroup => GroupRelation::Same,
            PairGroups::DifferentGroups => GroupRelation::Different,
        };
        out.set(a, b, relation, *law);
    }
    let grouped = |m: u16| seeds.iter().any(|sd| sd.material == m && sd.group != 0);
    let name = |i: u16| table.materials[i as usize].name.as_str();
    for &(a, b) in used {
        if out.law(a, b, false).is_none() {
            return Err(missing_pair(s, name(a), name(b), ctx));
        }
        if a == b && grouped(a) && out.law(a, b, true).is_none() {
            return Err(ctx.inconsistent(format!(
                "no law for two `{}` particles of the same group (column); add `(pair: (\"{0}\", \"{0}\"), between: same_group, law: ...)` or one with `between: any`",
                name(a)
            )));
        }
    }
    Ok(out)
}

/// The work of adhesion (J/m²) the cohesive law between a bead of radius R (m) and a coating
/// implies by the Derjaguin approximation (`cohesive_work_of_adhesion`, mean coating diameter).
fn implied_work_of_adhesion(
    laws: &NscdLawTable,
    seeds: &[Seed],
    bead_radius: f64,
    bead: u16,
    coating: u16,
) -> Option<f64> {
    let tribodem_contact_laws::ImpulseLaw::IqsWetDsClb {
        cohesion,
        attraction_distance,
        ..
    } = laws.law(bead, coating, false)?
    else {
        return None;
    };
    let grains: Vec<f64> = seeds
        .iter()
        .filter(|sd| sd.material == coating)
        .map(|sd| 2.0 * sd.radius)
        .collect();
    let d = grains.iter().sum::<f64>() / grains.len().max(1) as f64;
    Some(tribodem_contact_laws::cohesive_work_of_adhesion(
        *cohesion,
        *attraction_distance,
        d,
        bead_radius,
    ))
}

/// The NSCD settings of the scenario, checked.
fn nscd_config(s: &Scenario, ctx: &Ctx) -> Result<NscdConfig, ScenarioError> {
    let SolverSpec::Nscd {
        theta,
        tolerance,
        norm,
        relaxation,
        check_every,
        max_checks,
        order,
        acceleration,
        alert_distance,
    } = s.solver
    else {
        return Err(ctx.inconsistent("internal: nscd_config called for another solver"));
    };
    if !(0.5..=1.0).contains(&theta) {
        return Err(ctx.invalid(
            "solver.theta",
            theta,
            "the Moreau–Jean θ must lie in [0.5, 1]",
        ));
    }
    finite_positive(ctx, "solver.tolerance", tolerance, "the NLGS tolerance")?;
    if !(relaxation > 0.0 && relaxation <= 1.0) {
        return Err(ctx.invalid(
            "solver.relaxation",
            relaxation,
            "the relaxation must lie in (0, 1]",
        ));
    }
    if check_every == 0 || max_checks == 0 {
        return Err(ctx.invalid(
            "solver.check_every",
            format!("{check_every} × {max_checks}"),
            "both `check_every` and `max_checks` must be at least 1",
        ));
    }
    if let tribodem_solvers::nscd::Acceleration::Anderson { depth } = acceleration {
        if !(1..=50).contains(&depth) {
            return Err(ctx.invalid(
                "solver.acceleration.depth",
                depth,
                "Anderson mixing keeps 1 to 50 sweeps",
            ));
        }
    }
    let alert = alert_distance.unwrap_or(0.5 * s.skin);
    if !(alert.is_finite() && alert >= 0.0 && alert <= s.skin) {
        return Err(ctx.invalid(
            "solver.alert_distance",
            alert,
            format!(
                "must lie in [0, skin = {}] (m): the Verlet list holds the pairs within the skin",
                s.skin
            ),
        ));
    }
    Ok(NscdConfig {
        theta,
        nlgs: tribodem_solvers::nscd::NlgsSettings {
            tolerance,
            norm,
            relaxation,
            check_every,
            max_checks,
            order,
            acceleration,
        },
        alert_distance: alert,
        seed: s.seed,
    })
}

fn missing_pair(s: &Scenario, a: &str, b: &str, ctx: &Ctx) -> ScenarioError {
    let listed: Vec<String> = s
        .laws
        .iter()
        .map(|l| format!("({}, {})", l.pair.0, l.pair.1))
        .collect();
    ctx.inconsistent(format!(
        "no contact law for the material pair ({a}, {b}), which can touch in this scenario; listed pairs: [{}]. \
         Add `(pair: (\"{a}\", \"{b}\"), law: ...)` to `laws`, or set `mixing: geometric`",
        listed.join(", ")
    ))
}

/// Refuse drives whose numbers cannot move anything sensibly (`path` names the drive).
fn check_walls(s: &Scenario, ctx: &Ctx) -> Result<(), ScenarioError> {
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

fn check_initial_overlaps(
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

fn lightest(seeds: &[Seed], masses: &[f64], inertias: &[f64], material: u16) -> Option<Lightest> {
    seeds
        .iter()
        .zip(masses.iter().zip(inertias))
        .filter(|(s, _)| s.material == material && !s.fixed)
        .map(|(s, (m, i))| Lightest {
            mass: *m,
            radius: s.radius,
            inertia: *i,
        })
        .min_by(|a, b| a.mass.total_cmp(&b.mass))
}

const WALL: Lightest = Lightest {
    mass: f64::INFINITY,
    radius: f64::INFINITY,
    inertia: f64::INFINITY,
};

fn domain(s: &Scenario, seeds: &[Seed]) -> (Vector, Vector) {
    if let DomainSpec::Box { min, max } = s.domain {
        return (min, max);
    }
    let mut lo = Vector::splat(f64::INFINITY);
    let mut hi = Vector::splat(f64::NEG_INFINITY);
    for sd in seeds {
        lo = lo.min(sd.position - Vector::splat(sd.radius));
        hi = hi.max(sd.position + Vector::splat(sd.radius));
    }
    for w in &s.walls {
        let pts = match w.shape {
            WallShape::HalfPlane { point, .. } => [point, point],
            WallShape::Segment { start, end } => [start, end],
        };
        for p in pts {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    let centre = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo).max(Vector::splat((hi - lo).max_element()));
    (centre - half * 10.0, centre + half * 10.0)
}

/// The bonds to install and the time step they allow.
struct Bonds {
    list: Vec<crate::bonds::NewBond>,
    critical: Option<(f64, usize)>,
}

#[allow(
    clippy::too_many_arguments,
    reason = "what the bond network needs from the build"
)]
fn install_bonds(
    s: &Scenario,
    table: &MaterialTable,
    pairs: &PairTable,
    seeds: &[Seed],
    masses: &[f64],
    inertias: &[f64],
    shape: ParticleShape,
    ctx: &Ctx,
) -> Result<Bonds, ScenarioError> {
    if s.bonds.is_empty() {
        return Ok(Bonds {
            list: Vec::new(),
            critical: None,
        });
    }
    let Some(thickness) = shape.thickness() else {
        return Err(ctx.invalid(
            "shape",
            "sphere",
            "bonds need discs of a thickness (`shape: disc(thickness: t)`): the bond area 2R̄t and Ī = (2/3)tR̄³ are 2D",
        ));
    };
    let mut spec_materials = Vec::new();
    for (k, b) in s.bonds.iter().enumerate() {
        crate::bonds::validate(b)
            .map_err(|e| ctx.invalid(format!("bonds[{k}].{}", e.field), e.value, e.reason))?;
        let path = format!("bonds[{k}].pair");
        spec_materials.push((
            material_index(table, &b.pair.0, &path, ctx)?,
            material_index(table, &b.pair.1, &path, ctx)?,
        ));
    }
    let positions: Vec<Vector> = seeds.iter().map(|sd| sd.position).collect();
    let radii: Vec<f64> = seeds.iter().map(|sd| sd.radius).collect();
    let materials: Vec<u16> = seeds.iter().map(|sd| sd.material).collect();
    let list = crate::bonds::find_bonds(
        &s.bonds,
        &spec_materials,
        &positions,
        &radii,
        &materials,
        thickness,
        s.seed,
    );
    let free: Vec<bool> = seeds.iter().map(|sd| !sd.fixed).collect();
    let contact = |a: u32, b: u32| {
        let (a, b) = (a as usize, b as usize);
        let r = radii[a] * radii[b] / (radii[a] + radii[b]);
        let m = masses[a] * masses[b] / (masses[a] + masses[b]);
        let k = pairs
            .law(materials[a], materials[b])
            .stiffness(r, m, 0.01 * r);
        (k.normal, k.tangential)
    };
    let critical =
        crate::bonds::bond_critical_time_step(&list, &radii, masses, inertias, &free, contact);
    Ok(Bonds {
        critical: critical.0.is_finite().then_some(critical),
        list,
    })
}

/// Spawn one entity per bond and the solver's bond arrays.
/// Spawn the particles (in one batch, so the ECS tables are sized once) and the rigid bodies.
fn spawn_particles(
    world: &mut World,
    s: &Scenario,
    seeds: &[Seed],
    masses: &[f64],
    inertias: &[f64],
    first_body: usize,
) {
    let components = |k: usize, sd: &Seed| {
        (
            ParticleId(k as u32),
            Position(sd.position),
            Velocity(sd.velocity),
            Angle(0.0),
            AngularVelocity(sd.angular_velocity),
            Radius(sd.radius),
            Mass(masses[k]),
            MomentOfInertia(inertias[k]),
            MaterialIndex(sd.material),
            if sd.fixed {
                Motion::Fixed
            } else {
                Motion::Free
            },
        )
    };
    world
        .spawn_batch(
            seeds[..first_body]
                .iter()
                .enumerate()
                .map(|(k, sd)| components(k, sd)),
        )
        .for_each(drop);
    for (k, sd) in seeds.iter().enumerate().skip(first_body) {
        let spec = &s.bodies[k - first_body];
        world.spawn((
            components(k, sd),
            RigidBody {
                name: spec.name.clone(),
            },
            spec.drive.clone(),
            DriveStart {
                time: 0.0,
                position: sd.position,
                ..Default::default()
            },
            SpringAnchor {
                position: sd.position,
                drive: spec.drive.clone(),
            },
            Reaction::default(),
        ));
    }
}

fn spawn_bonds(world: &mut World, list: Vec<crate::bonds::NewBond>, particles: usize) -> BondStore {
    let mut store = BondStore::default();
    for (k, b) in list.into_iter().enumerate() {
        let entity = world
            .spawn(Bond {
                a: ParticleId(b.pair.0),
                b: ParticleId(b.pair.1),
                index: k as u32,
            })
            .id();
        store.pairs.push(b.pair);
        store.models.push(b.model);
        store.states.push(Default::default());
        store.intact.push(true);
        store.weak.push(b.weak);
        store.entities.push(entity);
    }
    store.intact_count = store.pairs.len() as u64;
    store.index_contact_bonds(particles);
    store
}

/// Build the experiment a scenario describes.
pub fn build(s: &Scenario, options: BuildOptions) -> Result<Experiment, ScenarioError> {
    let default_registry = LawRegistry::default();
    let registry = options.registry.unwrap_or(&default_registry);
    let ctx = Ctx {
        file: &options.file,
    };
    finite_positive(&ctx, "time_step", s.time_step, "the time step")?;
    finite_positive(&ctx, "skin", s.skin, "the neighbour skin")?;
    finite_positive(
        &ctx,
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
            finite_positive(&ctx, "shape.thickness", thickness, "the disc thickness")?;
            ParticleShape::Disc { thickness }
        }
        ShapeSpec::Sphere => ParticleShape::Sphere,
    };
    if s.stages.is_empty() {
        return Err(ctx.inconsistent("`stages` is empty: give at least one stage, e.g. `stages: [(name: \"run\", steps: 1000)]`"));
    }
    let table = materials(s, &ctx)?;
    crate::checks::generator_origins(s, &ctx)?;
    crate::limits::check_particle_count(s, crate::limits::available_memory())
        .map_err(|m| ctx.inconsistent(m))?;
    let mut seeds = particle_seeds(s, &table, &ctx)?;
    let first_body = seeds.len();
    for (k, b) in s.bodies.iter().enumerate() {
        finite_positive(&ctx, &format!("bodies[{k}].radius"), b.radius, "a radius")?;
        seeds.push(Seed {
            position: b.position,
            radius: b.radius,
            material: material_index(&table, &b.material, &format!("bodies[{k}]"), &ctx)?,
            velocity: Vector::ZERO,
            angular_velocity: 0.0,
            fixed: false,
            group: 0,
        });
    }
    if seeds.is_empty() {
        return Err(ctx.inconsistent("the scenario has no particles"));
    }
    for (k, sd) in seeds.iter().enumerate() {
        if table.rigid[sd.material as usize] {
            return Err(ctx.inconsistent(format!(
                "particle {k} uses the rigid material `{}`; rigid materials are for walls",
                table.materials[sd.material as usize].name
            )));
        }
    }
    check_walls(s, &ctx)?;
    crate::checks::domain(s, &ctx)?;
    crate::checks::recording(s, &ctx)?;
    crate::checks::unique_body_names(s, &ctx)?;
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
        crate::checks::drive(drive, &path, &ctx)?;
    }
    {
        let positions: Vec<Vector> = seeds.iter().map(|s| s.position).collect();
        let radii: Vec<f64> = seeds.iter().map(|s| s.radius).collect();
        check_initial_overlaps(&positions, &radii, &ctx)?;
        crate::checks::wall_overlaps(s, &positions, &radii, &ctx)?;
    }
    // after the checks, whose messages name particles in the listed order
    if s.particle_order == ParticleOrder::Spatial {
        sort_in_space(&mut seeds[..first_body]);
    }
    let wall_materials: Vec<u16> = s
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| material_index(&table, &w.material, &format!("walls[{k}]"), &ctx))
        .collect::<Result<_, _>>()?;

    // which pairs can touch
    let mut particle_materials: Vec<u16> = seeds.iter().map(|s| s.material).collect();
    particle_materials.sort_unstable();
    particle_materials.dedup();
    let mut used = Vec::new();
    for (x, &a) in particle_materials.iter().enumerate() {
        for &b in &particle_materials[x..] {
            used.push((a, b));
        }
        for &w in &wall_materials {
            used.push((a, w));
        }
    }
    let nscd = match s.solver {
        SolverSpec::Explicit => None,
        SolverSpec::Nscd { .. } => Some(nscd_law_table(s, &table, &used, &seeds, &ctx)?),
    };
    let pairs = match &nscd {
        None => pair_table(s, &table, &used, registry, &ctx)?,
        Some(_) => PairTable {
            count: table.materials.len(),
            ..Default::default()
        },
    };
    // after the tables, whose messages name a missing law first
    crate::checks::unique_laws(s, &ctx)?;

    // masses
    let masses: Vec<f64> = seeds
        .iter()
        .map(|sd| {
            shape.mass(sd.radius, table.materials[sd.material as usize].density) * s.mass_scaling
        })
        .collect();
    let inertias: Vec<f64> = seeds
        .iter()
        .zip(&masses)
        .map(|(sd, m)| shape.inertia(*m, sd.radius))
        .collect();

    // critical time step
    let mut critical = f64::INFINITY;
    let mut critical_mode = String::from("none");
    let mut rayleigh: Option<f64> = None;
    let explicit_pairs: &[(u16, u16)] = if nscd.is_none() { &used } else { &[] };
    for &(a, b) in explicit_pairs {
        let la = lightest(&seeds, &masses, &inertias, a);
        let is_wall_pair = wall_materials.contains(&b) && !particle_materials.contains(&b);
        let lb = if is_wall_pair {
            Some(WALL)
        } else {
            lightest(&seeds, &masses, &inertias, b)
        };
        let (Some(la), Some(lb)) = (la, lb) else {
            continue;
        };
        let law = pairs.law(a, b);
        let (h, mode) = pair_critical_time_step(law, la, lb);
        if h < critical {
            critical = h;
            critical_mode = format!(
                "{mode} mode of the ({}, {}) law `{}`",
                table.materials[a as usize].name,
                table.materials[b as usize].name,
                law.name()
            );
        }
        if law.uses_material_moduli() {
            let r = rayleigh_time_step(&table.materials[a as usize], la.radius);
            rayleigh = Some(rayleigh.map_or(r, |x: f64| x.min(r)));
        }
    }
    if nscd.is_some() && !s.bonds.is_empty() {
        return Err(ctx.inconsistent(
            "`bonds` need solver `explicit`: solver `nscd` treats particles as rigid and has no bond model; use a cohesive law (`nscd(iqs_wet_ds_clb(...))`) instead",
        ));
    }
    if nscd.is_some() {
        critical_mode =
            "none: Moreau–Jean NSCD is implicit in velocity, without a stability limit".into();
    }
    let bonds = install_bonds(s, &table, &pairs, &seeds, &masses, &inertias, shape, &ctx)?;
    if let Some((h, i)) = bonds.critical {
        if h < critical {
            critical = h;
            critical_mode = format!(
                "bond network (Gershgorin bound over the {} bonds of particle {i})",
                bonds.list.len()
            );
        }
    }
    if s.time_step > critical {
        return Err(ctx.invalid(
            "time_step",
            s.time_step,
            format!(
                "above the stability limit of velocity Verlet: the critical time step is {critical:.4e} s, set by the {critical_mode} \
                 (h_c = (2/ω)(√(1+ζ²) − ζ), ω = √(k/m*), lightest particles); use at most {:.4e} s (0.2 h_c)",
                0.2 * critical
            ),
        ));
    }

    // the world
    let mut world = World::new();
    for (k, (w, &m)) in s.walls.iter().zip(&wall_materials).enumerate() {
        world.spawn((
            Wall {
                name: w.name.clone(),
                index: k as u32,
                shape: w.shape,
                material: m,
                displacement: Vector::ZERO,
                velocity: Vector::ZERO,
            },
            w.drive.clone(),
            DriveStart::default(),
            Reaction::default(),
        ));
    }
    let targets: Vec<&str> = s
        .bodies
        .iter()
        .map(|b| b.name.as_str())
        .chain(s.walls.iter().map(|w| w.name.as_str()))
        .collect();
    let mut plan = StagePlan::default();
    let mut first = 0u64;
    for (k, st) in s.stages.iter().enumerate() {
        plan.stages.push((st.name.clone(), first));
        for (c, ch) in st.drives.iter().enumerate() {
            if !targets.contains(&ch.target.as_str()) {
                return Err(ctx.inconsistent(format!(
                    "stages[{k}].drives[{c}]: no body or wall named `{}`; known: [{}]",
                    ch.target,
                    targets.join(", ")
                )));
            }
            plan.changes.push(StageChange {
                at_step: first,
                target: ch.target.clone(),
                drive: ch.drive.clone(),
            });
        }
        first += st.steps;
    }
    let total_steps = options.steps.unwrap_or(first);
    // the longest reach of a law beyond contact: searched on top of the skin
    let range = pairs.max_range() + nscd.as_ref().map_or(0.0, |t| t.max_range());
    let (domain_min, domain_max) = domain(s, &seeds);
    world.insert_resource(IntegratorConfig {
        dt: s.time_step,
        gravity: s.gravity,
        local_damping: s.damping.local,
        viscous_damping: s.damping.viscous,
        mass_scaling: s.mass_scaling,
        shape,
    });
    world.insert_resource(SimulationClock::default());
    world.insert_resource(table);
    world.insert_resource(pairs);
    world.insert_resource(ParticleStore::default());
    let mut neighbours = NeighbourList::new(NeighbourSettings {
        skin: s.skin,
        range,
    });
    // the non-smooth solver gathers every contact through the reverse index
    neighbours.keep_incoming = matches!(s.solver, SolverSpec::Nscd { .. });
    world.insert_resource(ContactStore {
        neighbours,
        ..Default::default()
    });
    world.insert_resource(WallStore::default());
    world.insert_resource(EnergyLedger::default());
    let r_min = seeds.iter().map(|s| s.radius).fold(f64::INFINITY, f64::min);
    let m_min = masses.iter().copied().fold(f64::INFINITY, f64::min);
    let k_critical = if critical.is_finite() {
        m_min * (2.0 / critical).powi(2)
    } else {
        0.0
    };
    world.insert_resource(HealthConfig {
        domain_min,
        domain_max,
        energy_tolerance: 0.1,
        energy_floor: seeds.len() as f64 * 0.5 * k_critical * (1e-6 * r_min).powi(2),
    });
    world.insert_resource(EnergyWatch::default());
    world.insert_resource(tribodem_solvers::explicit::StepFlags::default());
    world.insert_resource(Halt::default());
    world.insert_resource(plan);
    world.insert_resource(RunPlan { total_steps });
    let grains = &seeds[..first_body];
    let mean_diameter = if grains.is_empty() {
        0.0
    } else {
        2.0 * grains.iter().map(|g| g.radius).sum::<f64>() / grains.len() as f64
    };
    let grain_density = grains.first().map_or(0.0, |g| {
        s.materials[g.material as usize].density * s.mass_scaling
    });
    world.insert_resource(InertialNumberInputs {
        mean_diameter,
        density: grain_density,
        thickness: shape.thickness().unwrap_or(2.0 * mean_diameter),
    });
    world.insert_resource(options.recorder.unwrap_or_default());
    let mut probes = HertzProbes::default();
    for (k, a) in s.analytics.iter().enumerate() {
        let AnalyticsSpec::Hertz {
            body,
            sample,
            geometry,
            fracture_toughness,
            chi,
        } = a;
        if !s.bodies.iter().any(|b| &b.name == body) {
            return Err(ctx.inconsistent(format!("analytics[{k}]: no rigid body named `{body}`")));
        }
        let table = world.resource::<MaterialTable>();
        let sample = material_index(table, sample, &format!("analytics[{k}]"), &ctx)?;
        let crack = (*fracture_toughness > 0.0).then_some((*fracture_toughness, *chi));
        probes.0.push(HertzProbe {
            body: body.clone(),
            sample,
            geometry: *geometry,
            crack,
        });
    }
    let has_probes = !probes.0.is_empty();
    let mut wear = None;
    let mut indentation = None;
    for (k, m) in s.measurements.iter().enumerate() {
        let (body, coating) = match m {
            MeasurementSpec::Indentation { body, coating } => {
                if !s.bodies.iter().any(|b| &b.name == body) {
                    return Err(ctx
                        .inconsistent(format!("measurements[{k}]: no rigid body named `{body}`")));
                }
                let table = world.resource::<MaterialTable>();
                let coating =
                    material_index(table, coating, &format!("measurements[{k}].coating"), &ctx)?;
                let reach = range + 1e-3 * mean_diameter;
                let mut probe = IndentationProbe::new(body, coating, reach);
                let bead = s.bodies.iter().find(|b| &b.name == body);
                probe.summary.work_of_adhesion = bead.and_then(|b| {
                    let material = table.index_of(&b.material)?;
                    implied_work_of_adhesion(nscd.as_ref()?, &seeds, b.radius, material, coating)
                });
                indentation = Some(probe);
                continue;
            }
            MeasurementSpec::Wear { body, coating } => (body, coating),
        };
        let Some(spec) = s.bodies.iter().find(|b| &b.name == body) else {
            return Err(
                ctx.inconsistent(format!("measurements[{k}]: no rigid body named `{body}`"))
            );
        };
        if !matches!(spec.drive, Drive::Reciprocating { .. })
            && !s.stages.iter().any(|st| {
                st.drives
                    .iter()
                    .any(|d| &d.target == body && matches!(d.drive, Drive::Reciprocating { .. }))
            })
        {
            return Err(ctx.inconsistent(format!(
                "measurements[{k}]: the wear ball `{body}` needs a `reciprocating` drive (at the start or in a stage)"
            )));
        }
        let table = world.resource::<MaterialTable>();
        let coating = material_index(table, coating, &format!("measurements[{k}].coating"), &ctx)?;
        wear = Some(tribodem_solvers::wear::WearProbe::new(body, coating));
    }
    let has_wear = wear.is_some();
    let has_indentation = indentation.is_some();
    if let Some(p) = indentation {
        world.insert_resource(p);
    }
    if let Some(w) = wear {
        world.insert_resource(w);
    }
    world.insert_resource(probes);
    // no array when no particle has a group (4 B per particle saved)
    let grouped = seeds.iter().any(|sd| sd.group != 0);
    world.insert_resource(ParticleGroups(if grouped {
        seeds.iter().map(|sd| sd.group).collect()
    } else {
        Vec::new()
    }));
    let nscd_solver = matches!(s.solver, SolverSpec::Nscd { .. }) && nscd.is_some();
    if let (true, Some(laws)) = (nscd_solver, nscd) {
        world.insert_resource(nscd_config(s, &ctx)?);
        world.insert_resource(laws);
        world.insert_resource(NscdStats::default());
        world.insert_resource(NscdWorkspace::default());
    }
    // counted as the executor will run it (with its sync points), so that a system added
    // later shows as a larger count
    world.insert_resource(ComponentSync::new(usize::MAX));
    world.insert_resource(BondBreaks::default());
    world.init_resource::<Schedules>();
    // Particles and bonds are spawned after the resources (the bond store is filled in
    // place, and the schedule's resource exists before it is initialised): every resource
    // is an entity with a sparse set indexed by entity, so a resource spawned after N
    // particles costs 4 N bytes.
    world.insert_resource(BondStore::default());
    spawn_particles(&mut world, s, &seeds, &masses, &inertias, first_body);
    *world.resource_mut::<BondStore>() = spawn_bonds(&mut world, bonds.list, seeds.len());
    let mut schedule = new_step_schedule(LogLevel::Ignore);
    if nscd_solver {
        tribodem_solvers::add_nscd_solver(&mut schedule);
    } else {
        tribodem_solvers::add_explicit_solver(&mut schedule);
    }
    if has_probes {
        schedule.add_systems(record_hertz_predictions.in_set(StepSystems::Measure));
    }
    if has_wear {
        schedule.add_systems(tribodem_solvers::wear::measure_wear.in_set(StepSystems::Measure));
    }
    if has_indentation {
        schedule.add_systems(measure_indentation.in_set(StepSystems::Measure));
    }
    schedule
        .initialize(&mut world)
        .map_err(|e| ctx.inconsistent(format!("the step schedule: {e}")))?;
    world.resource_mut::<ComponentSync>().builtin_systems = schedule.systems_len();
    let simulation = Simulation::new(world, schedule, options.threads, total_steps)
        .map_err(|e| ctx.inconsistent(e))?;
    Ok(Experiment {
        simulation,
        info: BuildInfo {
            particles: seeds.len(),
            walls: s.walls.len(),
            critical_time_step: critical,
            critical_mode,
            rayleigh_time_step: rayleigh,
            time_step_ratio: s.time_step / critical,
            total_steps,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 40 × 5 lattice (spacing 1.25 m, d ∈ [0.8, 1.2] m) and a body above it, in the
    /// given particle order; the spawned (id, position, radius) in id order.
    fn spawned(order: &str) -> Vec<(u32, Vector, f64)> {
        let text = format!(
            r#"Scenario(
    name: "order", shape: disc(thickness: 1.0), time_step: 1e-4, skin: 0.1,
    materials: [(name: "g", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1.0)],
    laws: [(pair: ("g", "g"), law: composed(normal: hooke(stiffness: 2e5),
            damping: none, tangential: none, rolling: none))],
    particles: [jittered_lattice(origin: (0.0, 0.0), columns: 40, rows: 5, spacing: 1.25,
                                 diameter: (0.8, 1.2), material: "g")],
    particle_order: {order},
    bodies: [(name: "ball", position: (25.0, 20.0), radius: 3.0, material: "g")],
    stages: [(name: "s", steps: 1)],
)"#
        );
        let s = crate::parse(&text, "order.ron").unwrap();
        let mut e = build(&s, BuildOptions::default()).unwrap();
        let world = &mut e.simulation.world;
        let mut q = world.query::<(&ParticleId, &Position, &Radius)>();
        let mut out: Vec<_> = q.iter(world).map(|(i, x, r)| (i.0, x.0, r.0)).collect();
        out.sort_by_key(|p| p.0);
        out
    }

    /// The largest id difference between lattice neighbours (centres within 1.5 spacings).
    fn farthest_neighbours(p: &[(u32, Vector, f64)]) -> u32 {
        let grains = &p[..p.len() - 1];
        let mut far = 0;
        for a in grains {
            for b in grains {
                if (a.1 - b.1).length() < 1.5 * 1.25 {
                    far = far.max(a.0.abs_diff(b.0));
                }
            }
        }
        far
    }

    #[test]
    fn an_unknown_particle_order_is_refused_with_the_valid_names() {
        let text = "Scenario(name: \"o\", shape: sphere, time_step: 1e-4, skin: 0.1,\n\
                    materials: [], laws: [], particles: [],\n\
                    particle_order: hilbert, stages: [])";
        let e = crate::parse(text, "o.ron").unwrap_err().to_string();
        assert!(e.contains("o.ron:3:"), "{e}");
        assert!(
            e.contains("hilbert") && e.contains("as_listed") && e.contains("spatial"),
            "{e}"
        );
    }

    #[test]
    fn spatial_order_renumbers_the_same_grains_and_keeps_the_bodies_last() {
        let listed = spawned("as_listed");
        let spatial = spawned("spatial");
        assert_eq!(listed.len(), 201);
        // the same grains, renumbered
        let key = |p: &(u32, Vector, f64)| (p.1.x.to_bits(), p.1.y.to_bits(), p.2.to_bits());
        let mut a: Vec<_> = listed.iter().map(key).collect();
        let mut b: Vec<_> = spatial.iter().map(key).collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b);
        assert_ne!(listed, spatial);
        // the body keeps the id after the grains
        assert_eq!(spatial[200].1, Vector::new(25.0, 20.0));
        assert_eq!(listed[200], spatial[200]);
        // as listed (row by row), a disc and the one above it are a row, 40 ids, apart; in
        // strips 4 × 0.6 m = 2.4 m wide (about two columns, ten discs), at most two strips
        assert_eq!(farthest_neighbours(&listed), 41);
        let far = farthest_neighbours(&spatial);
        assert!(far <= 20, "{far}");
    }
}
