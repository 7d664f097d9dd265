//! The specimens of the virtual tests as scenarios: a bonded hexagonal lattice of discs
//! (the micro-parameters as a parallel bond + linear contact), with the platens, supports
//! and grips of each test.

use crate::spec::{MicroParameters, SpecimenPacking, SpecimenSpec};
use tribodem_contact_laws::{DampingSpec, LawSpec, NormalSpec, RollingSpec, TangentialSpec};
use tribodem_core::{Drive, WallShape};
use tribodem_geometry::Vector;
use tribodem_scenarios::generators::generated_sites;
use tribodem_scenarios::packing::CONTACT_TOLERANCE;
use tribodem_scenarios::*;

/// Material names in the generated scenarios.
pub const SAMPLE: &str = "sample";
/// Platens, supports and loaders.
pub const TOOL: &str = "tool";
/// Rigid walls.
pub const PLATEN: &str = "platen";

/// The linear contact of the sample: k_n = E* t (PFC deformability for equal discs,
/// k_n = E* A/L with A = 2rt, L = 2r), k_s = k_n/k*, Coulomb μ.
pub fn sample_law(micro: &MicroParameters, thickness: f64) -> LawSpec {
    let kn = micro.modulus_ratio * micro.bond_modulus * thickness;
    LawSpec::Composed {
        normal: NormalSpec::Hooke { stiffness: kn },
        damping: DampingSpec::None,
        tangential: TangentialSpec::LinearHistory {
            stiffness: kn / micro.stiffness_ratio,
            gamma_t: 0.0,
            friction: micro.friction,
        },
        rolling: RollingSpec::None,
    }
}

/// A tool contact as stiff as the sample's bonds (k_n = Ē* t), with Coulomb friction
/// `friction` (0: frictionless platens; supports and loaders hold the beam with a little
/// friction so it cannot slide off them).
fn tool_law(micro: &MicroParameters, thickness: f64, friction: f64) -> LawSpec {
    let kn = micro.bond_modulus * thickness;
    LawSpec::Composed {
        normal: NormalSpec::Hooke { stiffness: kn },
        damping: DampingSpec::None,
        tangential: if friction > 0.0 {
            TangentialSpec::LinearHistory {
                stiffness: kn / micro.stiffness_ratio,
                gamma_t: 0.0,
                friction,
            }
        } else {
            TangentialSpec::None
        },
        rolling: RollingSpec::None,
    }
}

/// Friction of supports and loaders.
const TOOL_FRICTION: f64 = 0.3;

/// The parallel bond with the weak family, installed between neighbours: in a lattice up
/// to the widest neighbour gap 2(1 − r_min/r0) r0 (plus 5 % of r0), far below the
/// second-neighbour gap (2√3 − 2) r0; in a random packing between the discs of the jammed
/// network, within its contact tolerance.
pub fn sample_bonds(micro: &MicroParameters, spec: &SpecimenSpec) -> BondSpec {
    let r0 = spec.particle_radius;
    let gap = match spec.packing {
        SpecimenPacking::Lattice => (2.0 * (1.0 - spec.smallest_radius) + 0.05) * r0,
        SpecimenPacking::Random { .. } => CONTACT_TOLERANCE * r0,
    };
    BondSpec {
        pair: (SAMPLE.into(), SAMPLE.into()),
        gap,
        model: BondModelSpec::Parallel {
            bond_modulus: micro.bond_modulus,
            stiffness_ratio: micro.stiffness_ratio,
            tensile_strength: micro.tensile_strength,
            cohesion: micro.cohesion_ratio * micro.tensile_strength,
            friction_angle: micro.friction_angle,
            moment_contribution: micro.moment_contribution,
            radius_multiplier: 1.0,
        },
        weak: (micro.weak_fraction > 0.0).then_some(WeakBondSpec {
            fraction: micro.weak_fraction,
            strength_ratio: micro.weak_strength_ratio,
            modulus_ratio: micro.weak_modulus_ratio,
        }),
    }
}

fn material(name: &str, e: f64, density: f64, rigid: bool) -> MaterialSpec {
    MaterialSpec {
        name: name.into(),
        youngs_modulus: e,
        poisson_ratio: 0.25,
        density,
        rigid,
    }
}

/// A scenario shell around a sample: materials, laws, bonds, damping, no particles yet.
pub fn shell(name: &str, spec: &SpecimenSpec, micro: &MicroParameters, seed: u64) -> Scenario {
    let t = spec.thickness;
    let e_contact = micro.modulus_ratio * micro.bond_modulus;
    Scenario {
        name: name.into(),
        description: format!("virtual test `{name}` of a bonded-particle material"),
        seed,
        solver: SolverSpec::Explicit,
        shape: ShapeSpec::Disc { thickness: t },
        time_step: 1e-12,
        gravity: Vector::ZERO,
        skin: 0.1 * spec.particle_radius,
        damping: DampingSettings {
            local: spec.local_damping,
            viscous: 0.0,
        },
        mass_scaling: 1.0,
        materials: vec![
            material(SAMPLE, e_contact, spec.density, false),
            material(TOOL, 10.0 * micro.bond_modulus, spec.density, false),
            material(PLATEN, 10.0 * micro.bond_modulus, spec.density, true),
        ],
        laws: vec![
            PairLawSpec {
                between: Default::default(),
                pair: (SAMPLE.into(), SAMPLE.into()),
                law: sample_law(micro, t),
            },
            PairLawSpec {
                between: Default::default(),
                pair: (SAMPLE.into(), TOOL.into()),
                law: tool_law(micro, t, TOOL_FRICTION),
            },
            PairLawSpec {
                between: Default::default(),
                pair: (SAMPLE.into(), PLATEN.into()),
                law: tool_law(micro, t, 0.0),
            },
            PairLawSpec {
                between: Default::default(),
                pair: (TOOL.into(), TOOL.into()),
                law: tool_law(micro, t, 0.0),
            },
        ],
        mixing: Default::default(),
        particles: Vec::new(),
        particle_order: ParticleOrder::AsListed,
        bonds: vec![sample_bonds(micro, spec)],
        walls: Vec::new(),
        bodies: Vec::new(),
        stages: vec![StageSpec {
            name: "load".into(),
            steps: 1,
            drives: Vec::new(),
        }],
        recording: RecordingSpec {
            state_interval: 1000,
            restart_interval: None,
        },
        domain: DomainSpec::Auto,
        analytics: Vec::new(),
        measurements: Vec::new(),
    }
}

/// The discs filling a `width` × `height` box from the origin, with `cutouts`: a
/// hexagonal lattice or a dense random packing (`spec.packing`).
pub fn block(
    spec: &SpecimenSpec,
    width: f64,
    height: f64,
    seed: u64,
    cutouts: Vec<(Vector, Vector)>,
) -> ParticleSpec {
    let r0 = spec.particle_radius;
    let radius = (spec.smallest_radius * r0, r0);
    if let SpecimenPacking::Random { stress_ratio } = spec.packing {
        return ParticleSpec::DensePacking {
            origin: Vector::ZERO,
            size: Vector::new(width, height),
            radius,
            material: SAMPLE.into(),
            stress_ratio,
            seed: Some(seed),
            cutouts,
        };
    }
    let spacing = 2.0 * r0;
    let columns = ((width - r0) / spacing).floor().max(1.0) as u32;
    let rows = (((height - spacing) / (spacing * 3f64.sqrt() / 2.0)).floor() + 1.0).max(1.0) as u32;
    ParticleSpec::HexagonalLattice {
        origin: Vector::ZERO,
        columns,
        rows,
        spacing,
        radius,
        material: SAMPLE.into(),
        seed: Some(seed),
        cutouts,
    }
}

/// The sites a block generates (what the builder will spawn, in the same order).
pub fn sites(block: &ParticleSpec) -> Vec<(Vector, f64)> {
    generated_sites(block, 0).unwrap_or_default()
}

/// Bounding box (min, max) of the discs themselves.
pub fn extent(sites: &[(Vector, f64)]) -> (Vector, Vector) {
    sites.iter().fold(
        (
            Vector::splat(f64::INFINITY),
            Vector::splat(f64::NEG_INFINITY),
        ),
        |(lo, hi), (x, r)| {
            (
                lo.min(*x - Vector::splat(*r)),
                hi.max(*x + Vector::splat(*r)),
            )
        },
    )
}

/// Two rigid platens: `bottom` (fixed) and `top`, touching the sample's extent.
pub fn platens(lo: Vector, hi: Vector) -> Vec<WallSpec> {
    vec![
        WallSpec {
            name: "bottom".into(),
            shape: WallShape::HalfPlane {
                point: Vector::new(0.0, lo.y),
                normal: Vector::Y,
            },
            material: PLATEN.into(),
            drive: Drive::Fixed,
        },
        WallSpec {
            name: "top".into(),
            shape: WallShape::HalfPlane {
                point: Vector::new(0.0, hi.y),
                normal: -Vector::Y,
            },
            material: PLATEN.into(),
            drive: Drive::Fixed,
        },
    ]
}

/// A rigid tool disc.
pub fn tool(name: &str, position: Vector, radius: f64) -> BodySpec {
    BodySpec {
        name: name.into(),
        position,
        radius,
        material: TOOL.into(),
        drive: Drive::Fixed,
    }
}
