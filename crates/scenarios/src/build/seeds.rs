//! The particles to spawn: the material table, then one seed per grain (listed, generated
//! or packed) and per rigid body, checked as they are made.

use super::context::{finite_positive, size_range, Ctx};
use crate::error::ScenarioError;
use crate::generators::{columnar_coating, generated_sites, packing_request, ColumnarCoating};
use crate::packing;
use crate::spec::*;
use tribodem_core::MaterialTable;
use tribodem_geometry::Vector;
use tribodem_materials::Material;

/// One particle to spawn.
#[derive(Clone, Copy)]
pub(crate) struct Seed {
    pub(crate) position: Vector,
    pub(crate) radius: f64,
    pub(crate) material: u16,
    pub(crate) velocity: Vector,
    pub(crate) angular_velocity: f64,
    pub(crate) fixed: bool,
    /// Group (column) of the particle; 0 = none.
    pub(crate) group: u32,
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
pub(crate) fn sort_in_space(grains: &mut [Seed]) {
    let positions: Vec<Vector> = grains.iter().map(|g| g.position).collect();
    let largest = grains.iter().map(|g| g.radius).fold(0.0, f64::max);
    let order = tribodem_geometry::order::strip_order(&positions, 4.0 * largest);
    let listed = grains.to_vec();
    for (slot, k) in grains.iter_mut().zip(order) {
        *slot = listed[k];
    }
}

/// The materials, each validated, names unique.
pub(crate) fn materials(s: &Scenario, ctx: &Ctx) -> Result<MaterialTable, ScenarioError> {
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

/// The index of a material by name; an unknown name is refused with the defined ones.
pub(crate) fn material_index(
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

/// The seeds of all grains, in the listed order, then those of the rigid bodies; the index of
/// the first body is returned beside them. No particle may use a rigid material.
pub(crate) fn all_seeds(
    s: &Scenario,
    table: &MaterialTable,
    ctx: &Ctx,
) -> Result<(Vec<Seed>, usize), ScenarioError> {
    let mut seeds = Vec::new();
    for (k, p) in s.particles.iter().enumerate() {
        particle_seeds(s, p, &format!("particles[{k}]"), table, &mut seeds, ctx)?;
    }
    let first_body = seeds.len();
    for (k, b) in s.bodies.iter().enumerate() {
        finite_positive(ctx, &format!("bodies[{k}].radius"), b.radius, "a radius")?;
        seeds.push(Seed {
            position: b.position,
            radius: b.radius,
            material: material_index(table, &b.material, &format!("bodies[{k}]"), ctx)?,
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
    Ok((seeds, first_body))
}

/// The seed of a `single` entry, checked.
fn single_seed(
    p: &ParticleSpec,
    path: &str,
    table: &MaterialTable,
    ctx: &Ctx,
) -> Result<Seed, ScenarioError> {
    let ParticleSpec::Single {
        position,
        radius,
        material,
        velocity,
        angular_velocity,
        fixed,
    } = p
    else {
        return Err(ctx.inconsistent("internal: single_seed called for another entry"));
    };
    finite_positive(ctx, &format!("{path}.radius"), *radius, "a radius")?;
    if !(position.is_finite() && velocity.is_finite() && angular_velocity.is_finite()) {
        return Err(ctx.invalid(
            path,
            format!("{position:?}"),
            "position and velocity must be finite",
        ));
    }
    Ok(Seed {
        position: *position,
        radius: *radius,
        material: material_index(table, material, path, ctx)?,
        velocity: *velocity,
        angular_velocity: *angular_velocity,
        fixed: *fixed,
        group: 0,
    })
}

/// The seeds of one `particles` entry (at `path`), appended to `seeds`.
fn particle_seeds(
    s: &Scenario,
    p: &ParticleSpec,
    path: &str,
    table: &MaterialTable,
    seeds: &mut Vec<Seed>,
    ctx: &Ctx,
) -> Result<(), ScenarioError> {
    let generated = |material: &str, seeds: &mut Vec<Seed>| {
        let m = material_index(table, material, path, ctx)?;
        let sites = generated_sites(p, s.seed).unwrap_or_default();
        seeds.extend(sites.into_iter().map(|site| Seed::at_rest(site, m)));
        Ok(())
    };
    match p {
        ParticleSpec::Single { .. } => {
            seeds.push(single_seed(p, path, table, ctx)?);
            Ok(())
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
            generated(material, seeds)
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
            generated(material, seeds)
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
            generated(material, seeds)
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
            let coating = ColumnarCoating {
                origin: *origin,
                length: *length,
                height: *height,
                diameter: *diameter,
                column_width: *column_width,
                roughness: *roughness,
                seed: seed.unwrap_or(s.seed),
            };
            let m = (material.as_str(), *fixed_base);
            coating_seeds(&coating, m, path, table, seeds, ctx)
        }
    }
}

/// The seeds of a `columnar_coating` entry of a material (with its bottom discs fixed when
/// asked), checked; its columns are numbered after the groups already used.
fn coating_seeds(
    coating: &ColumnarCoating,
    (material, fixed_base): (&str, bool),
    path: &str,
    table: &MaterialTable,
    seeds: &mut Vec<Seed>,
    ctx: &Ctx,
) -> Result<(), ScenarioError> {
    let ColumnarCoating {
        origin,
        length,
        height,
        diameter,
        column_width,
        roughness,
        ..
    } = coating;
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
    let estimate = length * height / (0.25 * std::f64::consts::PI * diameter.0 * diameter.0);
    if estimate.is_nan() || estimate > MAX_DISCS {
        return Err(ctx.invalid(
            format!("{path}.length"),
            format!("{length:e} × {height:e} m with d_min = {:e} m", diameter.0),
            format!("that is about {estimate:.3e} discs; at most {MAX_DISCS:e} are generated (check the units: m)"),
        ));
    }
    let m = material_index(table, material, path, ctx)?;
    let first_group = seeds.iter().map(|s| s.group).max().unwrap_or(0);
    let discs = columnar_coating(coating);
    // the substrate: discs within a quarter of d_min of the bottom line
    let base = origin.y + 0.25 * diameter.0;
    seeds.extend(discs.into_iter().map(|p| Seed {
        position: p.position,
        radius: p.radius,
        material: m,
        velocity: Vector::ZERO,
        angular_velocity: 0.0,
        fixed: fixed_base && p.position.y - p.radius < base,
        group: first_group + p.column,
    }));
    Ok(())
}
