//! The scenario file format. Every length is in m, time in s, mass in kg, force in N,
//! stiffness in N/m, modulus in Pa, density in kg/m³. Unknown fields are refused.

use serde::{Deserialize, Serialize};
use tribodem_contact_laws::{LawSpec, MixingRule};
use tribodem_core::{Drive, WallShape};
use tribodem_geometry::Vector;

/// An experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name of the experiment.
    pub name: String,
    /// What it is, for people.
    #[serde(default)]
    pub description: String,
    /// Seed of every random generator of the scenario.
    #[serde(default)]
    pub seed: u64,
    /// Which solver advances the experiment.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Particle shape: `disc(thickness: t)` (2D discs of thickness t, m) or `sphere`
    /// (spheres held in the plane).
    pub shape: ShapeSpec,
    /// Time step h (s); refused above the critical time step.
    pub time_step: f64,
    /// Gravitational acceleration (m/s²), e.g. `(0.0, -9.81)`.
    #[serde(default)]
    pub gravity: Vector,
    /// Neighbour-list skin (m): the list is rebuilt after a particle moves skin/2.
    pub skin: f64,
    /// Global damping.
    #[serde(default)]
    pub damping: DampingSettings,
    /// Mass-scaling factor on every mass and inertia (1 = none), for quasi-static runs.
    #[serde(default = "one")]
    pub mass_scaling: f64,
    /// Materials.
    pub materials: Vec<MaterialSpec>,
    /// Contact law of each pair of materials (order within a pair does not matter).
    pub laws: Vec<PairLawSpec>,
    /// What an unlisted pair gets: `none` (refused at load) or `geometric`.
    #[serde(default)]
    pub mixing: MixingRule,
    /// Particles: explicit lists and generators.
    pub particles: Vec<ParticleSpec>,
    /// Walls.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Rigid bodies (indenters, beads, balls): large discs with a drive.
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    /// Stages, run in order.
    pub stages: Vec<StageSpec>,
    /// What is recorded.
    #[serde(default)]
    pub recording: RecordingSpec,
    /// The domain; a particle leaving it stops the run.
    #[serde(default)]
    pub domain: DomainSpec,
    /// Analytic solutions run beside the solver, recorded next to the measurements.
    #[serde(default)]
    pub analytics: Vec<AnalyticsSpec>,
}

/// An analytic solution run beside the solver.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum AnalyticsSpec {
    /// Hertz predictions for the load measured on a rigid body pressed on a sample
    /// (`/hertz/BODY`): contact size, pressures, stresses, indentation, cone crack.
    Hertz {
        /// Name of the rigid body.
        body: String,
        /// Material of the sample.
        sample: String,
        /// `point` (sphere on flat, load in N) or `line` (disc on flat, load per thickness).
        geometry: tribodem_contact_laws::hertz::HertzGeometry,
        /// Sample fracture toughness K_IC (Pa·√m), 0 = no cone-crack prediction.
        #[serde(default)]
        fracture_toughness: f64,
        /// Cone-crack constant χ (dimensionless).
        #[serde(default = "half")]
        chi: f64,
    },
}

fn half() -> f64 {
    0.5
}

fn one() -> f64 {
    1.0
}

/// Solver selection.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverSpec {
    /// Explicit soft-contact DEM (velocity Verlet).
    #[default]
    Explicit,
}

/// Particle shape.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// Discs of out-of-plane thickness (m).
    Disc {
        /// Thickness t (m).
        thickness: f64,
    },
    /// Spheres held in the plane.
    Sphere,
}

/// Global damping (PFC `ball damp`, LAMMPS `fix viscous`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSettings {
    /// Cundall local damping α, 0 ≤ α < 1.
    #[serde(default)]
    pub local: f64,
    /// Viscous damping rate c (1/s).
    #[serde(default)]
    pub viscous: f64,
}

/// A material.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name, used by particles, walls, bodies and the pair table.
    pub name: String,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson ratio ν, −1 < ν < 0.5.
    pub poisson_ratio: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// A rigid counter-face: no term in E* (walls only).
    #[serde(default)]
    pub rigid: bool,
}

/// The law of one pair of materials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairLawSpec {
    /// The two material names.
    pub pair: (String, String),
    /// The law.
    pub law: LawSpec,
}

/// Particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ParticleSpec {
    /// One particle.
    Single {
        /// Centre (m).
        position: Vector,
        /// Radius (m).
        radius: f64,
        /// Material name.
        material: String,
        /// Initial velocity (m/s).
        #[serde(default)]
        velocity: Vector,
        /// Initial angular velocity (rad/s).
        #[serde(default)]
        angular_velocity: f64,
        /// Held fixed.
        #[serde(default)]
        fixed: bool,
    },
    /// A square lattice with a jittered particle per cell (the recipe of the shared
    /// settling benchmark): site (i, j) at origin + ((i+½)A, (j+½)A); per particle, in
    /// order i fastest, draws u1, u2, u3 from one splitmix64 stream: d = d_min + (d_max −
    /// d_min) u1, centre offset (u − ½)(A − d) along x and y.
    JitteredLattice {
        /// Lower-left corner (m).
        origin: Vector,
        /// Sites along x.
        columns: u32,
        /// Sites along y.
        rows: u32,
        /// Lattice spacing A (m), at least d_max.
        spacing: f64,
        /// Diameter range (d_min, d_max) (m).
        diameter: (f64, f64),
        /// Material name.
        material: String,
        /// Seed of the stream; the scenario seed when absent.
        #[serde(default)]
        seed: Option<u64>,
    },
}

/// A wall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Name (`/walls/NAME`).
    pub name: String,
    /// `half_plane(point: (x, y), normal: (nx, ny))` or `segment(start: .., end: ..)`.
    pub shape: WallShape,
    /// Material name.
    pub material: String,
    /// Drive at the start; `fixed` by default.
    #[serde(default = "fixed")]
    pub drive: Drive,
}

fn fixed() -> Drive {
    Drive::Fixed
}

/// A rigid body: a large disc (or sphere) with a drive; its reaction is recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name (`/bodies/NAME`).
    pub name: String,
    /// Centre (m).
    pub position: Vector,
    /// Radius (m).
    pub radius: f64,
    /// Material name (its density gives the mass).
    pub material: String,
    /// Drive at the start; `fixed` by default.
    #[serde(default = "fixed")]
    pub drive: Drive,
}

/// A stage of the experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    /// Name.
    pub name: String,
    /// Steps.
    pub steps: u64,
    /// Drive changes at the start of the stage.
    #[serde(default)]
    pub drives: Vec<DriveChangeSpec>,
}

/// A drive change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveChangeSpec {
    /// Body or wall name.
    pub target: String,
    /// New drive.
    pub drive: Drive,
}

/// Recording settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordingSpec {
    /// Particle frame every this many steps (scalars are recorded every step).
    #[serde(default = "hundred")]
    pub state_interval: u64,
}

fn hundred() -> u64 {
    100
}

impl Default for RecordingSpec {
    fn default() -> Self {
        Self {
            state_interval: 100,
        }
    }
}

/// The domain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum DomainSpec {
    /// The initial bounding box of particles and walls, grown tenfold around its centre.
    #[default]
    Auto,
    /// An explicit box (m).
    Box {
        /// Lower corner (m).
        min: Vector,
        /// Upper corner (m).
        max: Vector,
    },
}

impl Scenario {
    /// Total steps of all stages.
    pub fn total_steps(&self) -> u64 {
        self.stages.iter().map(|s| s.steps).sum()
    }
}
