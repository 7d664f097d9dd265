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
    /// Order of the particles' ids (which is the order of the solver's arrays): `as_listed`
    /// (the default) or `spatial`.
    #[serde(default)]
    pub particle_order: ParticleOrder,
    /// Bonds installed between particles at the start (bonded-particle model).
    #[serde(default)]
    pub bonds: Vec<BondSpec>,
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
    /// Measurement systems run every step (their own channels and summary numbers).
    #[serde(default)]
    pub measurements: Vec<MeasurementSpec>,
}

/// A measurement system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum MeasurementSpec {
    /// Wear of a coating under a reciprocating ball (`/wear`, `/wear/cycles`; the run
    /// summary's `cycles`): friction per cycle by force ratio and by energy, cracks per
    /// cycle, wear depth, debris, depth of the largest lateral force beside Hertz.
    Wear {
        /// The ball: a rigid body with a `reciprocating` drive.
        body: String,
        /// The coating's material (its surface is the one that wears).
        coating: String,
    },
    /// Force–displacement of a rigid bead on a coating (`/indentation/BODY`; the run
    /// summary's `max_force`, `adhesive_force`, `transferred_particles`).
    Indentation {
        /// The bead: a rigid body.
        body: String,
        /// The coating's material.
        coating: String,
    },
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
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SolverSpec {
    /// Explicit soft-contact DEM (velocity Verlet), with force laws (`composed`, `custom`).
    #[default]
    Explicit,
    /// Non-smooth contact dynamics of rigid particles (Moreau–Jean θ scheme, NLGS; LMGC90),
    /// with impulse laws (`nscd(...)`). LMGC90's `ExSolver` names in brackets.
    Nscd {
        /// θ of the scheme, ½ ≤ θ ≤ 1.
        #[serde(default = "half")]
        theta: f64,
        /// Tolerance of the convergence norm (LMGC90 `tol`).
        #[serde(default = "nscd_tolerance")]
        tolerance: f64,
        /// Convergence norm: `quad`, `maxm` or `quad_maxm16` [`norm`: Quad, Maxm, QM/16].
        #[serde(default)]
        norm: tribodem_solvers::nscd::ConvergenceNorm,
        /// Relaxation ω, 0 < ω ≤ 1 (LMGC90 `relax`).
        #[serde(default = "one")]
        relaxation: f64,
        /// Sweeps between convergence checks (LMGC90 `gs_it1`).
        #[serde(default = "fifty")]
        check_every: u32,
        /// Checks at most (LMGC90 `gs_it2`); a step that reaches the cap is counted and reported.
        #[serde(default = "thousand")]
        max_checks: u32,
        /// Contact order in a sweep: `detection` or `random`.
        #[serde(default)]
        order: tribodem_solvers::nscd::ContactOrder,
        /// Acceleration of the sweeps: `none` (LMGC90's NLGS) or `anderson(depth: N)`.
        #[serde(default)]
        acceleration: tribodem_solvers::nscd::Acceleration,
        /// Alert distance (m): pairs closer than this at the predicted configuration enter the
        /// contact problem (besides each law's attraction distance); default skin/2.
        #[serde(default)]
        alert_distance: Option<f64>,
    },
}

fn nscd_tolerance() -> f64 {
    1.666e-4
}

fn fifty() -> u32 {
    50
}

fn thousand() -> u32 {
    1000
}

impl SolverSpec {
    /// The solver's name in messages.
    pub fn name(&self) -> &'static str {
        match self {
            SolverSpec::Explicit => "explicit",
            SolverSpec::Nscd { .. } => "nscd",
        }
    }
}

/// Order of the particles' ids, and of the solver's arrays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParticleOrder {
    /// In the order of the `particles` list, each generator in its own loop order (a
    /// lattice row by row).
    #[default]
    AsListed,
    /// The listed particles sorted in space ([`tribodem_geometry::order::strip_order`]):
    /// strips two largest diameters wide across the longer side of their bounding box, each
    /// walked along the shorter side. Bodies keep their ids after them. Particles that touch
    /// are then near each other in the arrays, and fewer contacts join two work items of the
    /// contact kernel: a large system runs faster (the 20,000-disc settling benchmark, 400 ×
    /// 50: a few per cent, about as much as the test host's noise; see BENCHMARKS.md). The
    /// order is made once, at the start; particles that mix later are not sorted again
    /// (LAMMPS `atom_modify sort` does that every 1,000 steps).
    Spatial,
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
    /// Which particle pairs of the two materials it governs: `any` (default), `same_group`
    /// (e.g. two particles of one column) or `different_groups`; a pair left without a law
    /// for one of the two relations is refused at load.
    #[serde(default)]
    pub between: PairGroups,
    /// The law.
    pub law: LawSpec,
}

/// The group relation a pair law applies to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PairGroups {
    /// Every pair of the two materials.
    #[default]
    Any,
    /// Pairs of particles of the same group (the same column of a columnar coating).
    SameGroup,
    /// Pairs of particles of different groups.
    DifferentGroups,
}

impl PairGroups {
    /// The scenario keyword.
    pub fn name(self) -> &'static str {
        match self {
            PairGroups::Any => "any",
            PairGroups::SameGroup => "same_group",
            PairGroups::DifferentGroups => "different_groups",
        }
    }

    /// From the scenario keyword; the error lists the valid ones.
    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "any" => Ok(PairGroups::Any),
            "same_group" => Ok(PairGroups::SameGroup),
            "different_groups" => Ok(PairGroups::DifferentGroups),
            other => Err(format!(
                "`{other}`: use any, same_group or different_groups"
            )),
        }
    }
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
    /// A hexagonal (triangular) lattice, the densest packing of discs, for bonded
    /// specimens: `columns` × `rows` sites at centre spacing A; row j at
    /// y = origin.y + r_max + j·A√3/2, odd rows shifted by A/2; radii uniform in `radius`
    /// (one splitmix64 draw per site, i fastest). Sites inside a `cutouts` box (a notch, a slot) are left out.
    HexagonalLattice {
        /// Lower-left corner (m).
        origin: Vector,
        /// Sites per row.
        columns: u32,
        /// Rows.
        rows: u32,
        /// Centre spacing A (m), at least 2 r_max.
        spacing: f64,
        /// Radius range (r_min, r_max) (m).
        radius: (f64, f64),
        /// Material name.
        material: String,
        /// Seed of the stream; the scenario seed when absent.
        #[serde(default)]
        seed: Option<u64>,
        /// Boxes ((x_min, y_min), (x_max, y_max)) (m) whose sites are left out.
        #[serde(default)]
        cutouts: Vec<(Vector, Vector)>,
    },
    /// A dense random packing without locked-in stress (PFC's bonded-specimen genesis,
    /// Potyondy & Cundall 2004 §3.2): radii uniform in `radius`, jammed in the box
    /// [origin, origin + size] by energy minimisation to the isotropic stress
    /// p = `stress_ratio` E*, then relaxed so that no two discs overlap and the contacts of
    /// the jammed network are gaps below 5e-3 r_max (a bond `gap` of that size bonds them);
    /// rattlers left out (see `packing.rs`). Discs whose centre lies in a `cutouts` box are
    /// left out after the packing. Isotropic, unlike a lattice: cracks do not follow
    /// lattice planes.
    DensePacking {
        /// Lower-left corner (m).
        origin: Vector,
        /// Box size (m), at least 4 r_max on both sides.
        size: Vector,
        /// Radius range (r_min, r_max) (m).
        radius: (f64, f64),
        /// Material name.
        material: String,
        /// Isotropic stress of the jammed assembly over the contact modulus, p/E*, in
        /// (0, 1e-3]; 1e-4 when absent.
        #[serde(default = "packing_stress_ratio")]
        stress_ratio: f64,
        /// Seed of the stream; the scenario seed when absent.
        #[serde(default)]
        seed: Option<u64>,
        /// Boxes ((x_min, y_min), (x_max, y_max)) (m) whose discs are left out.
        #[serde(default)]
        cutouts: Vec<(Vector, Vector)>,
    },
    /// A columnar coating (the sputtered MoS2 of the MoS2 study, Fig. 7): columns of random
    /// width side by side on a substrate line, each filled with a dense random packing of
    /// discs, with a rough top. Every particle's group is its column (numbered from 1 in x).
    /// The bottom row can be held fixed (the substrate).
    ColumnarCoating {
        /// Lower-left corner (m).
        origin: Vector,
        /// Length along x (m).
        length: f64,
        /// Mean height (m).
        height: f64,
        /// Particle diameter range (d_min, d_max) (m).
        diameter: (f64, f64),
        /// Column width range (w_min, w_max) (m).
        column_width: (f64, f64),
        /// Amplitude of the column heads' height variation (m): each column's top is
        /// height ± roughness/2, with a rounded head.
        #[serde(default)]
        roughness: f64,
        /// Material name.
        material: String,
        /// Hold the particles touching the bottom fixed.
        #[serde(default = "yes")]
        fixed_base: bool,
        /// Seed of the stream; the scenario seed when absent.
        #[serde(default)]
        seed: Option<u64>,
    },
}

fn yes() -> bool {
    true
}

fn packing_stress_ratio() -> f64 {
    1.0e-4
}

/// Bonds installed at the start between particles closer than `gap` (PFC `contact method
/// bond gap`), with the parameters of Potyondy & Cundall (2004); PFC names in brackets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondSpec {
    /// The two materials whose particles are bonded (order does not matter).
    pub pair: (String, String),
    /// Largest surface gap (m) at which a bond is installed; 0 bonds touching particles.
    #[serde(default)]
    pub gap: f64,
    /// The bond model.
    pub model: BondModelSpec,
    /// A weak family (the TBC study's strong/weak split); none when absent.
    #[serde(default)]
    pub weak: Option<WeakBondSpec>,
}

/// A bond model. Stiffnesses follow PFC's deformability method for discs of thickness t
/// between particles of radii R_a, R_b: k = E A / (R_a + R_b), A = 2 r t.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum BondModelSpec {
    /// Parallel bond (PFC `linearpbond`): force and moment, breaks in tension (peak stress
    /// σ̄ = F̄n/Ā + β̄|M̄|R̄/Ī ≥ σ̄c) or shear (τ̄ = |F̄s|/Ā ≥ c̄ − σ̄n tan φ̄).
    Parallel {
        /// Bond effective modulus Ē* (Pa) (PFC `pb_emod`): k̄n = Ē*/(R_a + R_b) (Pa/m).
        bond_modulus: f64,
        /// Bond normal-to-shear stiffness ratio k̄* = k̄n/k̄s (PFC `pb_kratio`).
        stiffness_ratio: f64,
        /// Tensile strength σ̄c (Pa) (PFC `pb_ten`).
        tensile_strength: f64,
        /// Cohesion c̄ (Pa) (PFC `pb_coh`).
        cohesion: f64,
        /// Friction angle φ̄ (degrees) (PFC `pb_fa`).
        #[serde(default)]
        friction_angle: f64,
        /// Moment contribution factor β̄ (0…1) (PFC `pb_mcf`).
        #[serde(default = "one")]
        moment_contribution: f64,
        /// Radius multiplier λ̄: R̄ = λ̄ min(R_a, R_b) (PFC `pb_rmul`).
        #[serde(default = "one")]
        radius_multiplier: f64,
    },
    /// Contact bond (PFC `linearcbond`): a point bond, no moment. While intact it carries
    /// the pair's whole normal force (compression and tension, from the state in which it
    /// was installed, gap or overlap) and shear force; the pair's contact law is off, so
    /// nothing slips. Once broken, the contact law takes over from the current geometry.
    Contact {
        /// Effective modulus E* (Pa): k_n = E* A/(R_a + R_b), A = 2 min(R_a, R_b) t.
        modulus: f64,
        /// Normal-to-shear stiffness ratio k* = k_n/k_s.
        stiffness_ratio: f64,
        /// Tensile strength Tσ (Pa); the bond breaks at a tensile force Tσ A.
        tensile_strength: f64,
        /// Shear strength Sσ (Pa); the bond breaks at a shear force Sσ A.
        shear_strength: f64,
    },
}

/// The weak family of bonds: a random fraction of the bonds (drawn from the scenario seed)
/// with scaled strengths and stiffnesses.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeakBondSpec {
    /// Fraction R_f of the bonds that are weak (0…1).
    pub fraction: f64,
    /// Strength ratio R_σ of weak to strong bonds.
    pub strength_ratio: f64,
    /// Modulus ratio R_E of weak to strong bonds.
    pub modulus_ratio: f64,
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
    /// Full restart state (`/state`: contact histories, bond states) every this many steps,
    /// at a particle frame; `tribodem replay FILE --from STEP` restarts there. Default: every
    /// tenth frame (and always the last step).
    #[serde(default)]
    pub restart_interval: Option<u64>,
}

fn hundred() -> u64 {
    100
}

impl Default for RecordingSpec {
    fn default() -> Self {
        Self {
            state_interval: 100,
            restart_interval: None,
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

    /// Set one parameter of the law of the material pair (a, b) (either order) for the
    /// group relation `between` (see [`LawSpec::set_parameter`] for the names).
    pub fn set_law_parameter(
        &mut self,
        pair: (&str, &str),
        between: PairGroups,
        name: &str,
        value: f64,
    ) -> Result<(), String> {
        let (a, b) = pair;
        let k = self.law_index(pair, between).ok_or_else(|| {
            format!(
                "no law for the pair ({a}, {b}) with `between: {}`",
                between.name()
            )
        })?;
        self.laws[k]
            .law
            .set_parameter(name, value)
            .map_err(|e| format!("the law of ({a}, {b}): {e}"))
    }

    /// Index in `laws` of the law of the material pair (a, b) (either order) for the group
    /// relation `between`.
    pub fn law_index(&self, pair: (&str, &str), between: PairGroups) -> Option<usize> {
        let (a, b) = pair;
        self.laws.iter().position(|l| {
            l.between == between
                && ((l.pair.0 == a && l.pair.1 == b) || (l.pair.0 == b && l.pair.1 == a))
        })
    }
}
