//! The calibration file format (RON, SI units; angles in degrees as PFC writes them).

use serde::{Deserialize, Serialize};

/// The eleven micro-parameters of the bonded ceramic (the TBC study, Table 1): a parallel
/// bond in parallel with a linear contact, and a weak family of bonds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MicroParameters {
    /// Bond effective modulus Ē* (Pa).
    pub bond_modulus: f64,
    /// Contact-to-bond modulus ratio E*/Ē*: the linear contact has E* = ratio · Ē*.
    pub modulus_ratio: f64,
    /// Normal-to-shear stiffness ratio k̄* (bond) = k* (contact).
    pub stiffness_ratio: f64,
    /// Bond tensile strength σ̄c (Pa).
    pub tensile_strength: f64,
    /// Cohesion-to-tensile-strength ratio c̄/σ̄c.
    pub cohesion_ratio: f64,
    /// Contact friction coefficient μ.
    pub friction: f64,
    /// Bond friction angle φ̄ (degrees).
    pub friction_angle: f64,
    /// Moment contribution factor β̄ (0…1).
    pub moment_contribution: f64,
    /// Fraction of weak bonds R_f.
    pub weak_fraction: f64,
    /// Strength ratio of weak bonds R_σ.
    pub weak_strength_ratio: f64,
    /// Modulus ratio of weak bonds R_E.
    pub weak_modulus_ratio: f64,
}

/// Names of the micro-parameters, in [`MicroParameters::to_array`] order.
pub const MICRO_NAMES: [&str; 11] = [
    "bond_modulus",
    "modulus_ratio",
    "stiffness_ratio",
    "tensile_strength",
    "cohesion_ratio",
    "friction",
    "friction_angle",
    "moment_contribution",
    "weak_fraction",
    "weak_strength_ratio",
    "weak_modulus_ratio",
];

impl MicroParameters {
    /// The parameters as an array, in [`MICRO_NAMES`] order.
    pub fn to_array(&self) -> [f64; 11] {
        [
            self.bond_modulus,
            self.modulus_ratio,
            self.stiffness_ratio,
            self.tensile_strength,
            self.cohesion_ratio,
            self.friction,
            self.friction_angle,
            self.moment_contribution,
            self.weak_fraction,
            self.weak_strength_ratio,
            self.weak_modulus_ratio,
        ]
    }

    /// The parameters from an array in [`MICRO_NAMES`] order.
    pub fn from_array(a: [f64; 11]) -> Self {
        Self {
            bond_modulus: a[0],
            modulus_ratio: a[1],
            stiffness_ratio: a[2],
            tensile_strength: a[3],
            cohesion_ratio: a[4],
            friction: a[5],
            friction_angle: a[6],
            moment_contribution: a[7],
            weak_fraction: a[8],
            weak_strength_ratio: a[9],
            weak_modulus_ratio: a[10],
        }
    }
}

/// Macroscopic properties a calibration can aim at (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MacroTargets {
    /// Young's modulus E (Pa), from uniaxial compression.
    #[serde(default)]
    pub youngs_modulus: Option<f64>,
    /// Poisson ratio ν, from uniaxial compression.
    #[serde(default)]
    pub poisson_ratio: Option<f64>,
    /// Uniaxial compressive strength σbc (Pa).
    #[serde(default)]
    pub compressive_strength: Option<f64>,
    /// Flexural strength σbb (Pa), three-point bending.
    #[serde(default)]
    pub flexural_strength: Option<f64>,
    /// Fracture toughness K_IC (Pa·√m), single-edge-notched bending.
    #[serde(default)]
    pub fracture_toughness: Option<f64>,
}

/// How 2D (disc) results are read as material constants (docs/VALIDATION.md §3.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlaneReading {
    /// As measured on the 2D model (what PFC2D reports): E = E', ν = ν'.
    #[default]
    PlaneStress,
    /// The 2D model as a slice of a thick body: E = E'(1+2ν')/(1+ν')², ν = ν'/(1+ν').
    PlaneStrain,
}

/// How a specimen's discs are placed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SpecimenPacking {
    /// A hexagonal lattice of spacing 2 r0 (radii uniform in [smallest_radius · r0, r0]).
    #[default]
    Lattice,
    /// A dense random packing of the same radii jammed to p = `stress_ratio` E* and
    /// relaxed (`ParticleSpec::DensePacking`); bonds join the discs within 5e-3 r0.
    Random {
        /// p/E* of the jammed assembly before relaxation.
        stress_ratio: f64,
    },
}

/// The specimen: particles, thickness, material density, and the test geometries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecimenSpec {
    /// Density ρ of the material (kg/m³).
    pub density: f64,
    /// Out-of-plane thickness t of the 2D model (m): stresses are forces / (width · t).
    pub thickness: f64,
    /// Nominal particle radius r0 (m): the hexagonal lattice spacing is 2 r0.
    pub particle_radius: f64,
    /// Smallest radius as a fraction of r0 (radii uniform in [fraction · r0, r0]).
    #[serde(default = "radius_spread")]
    pub smallest_radius: f64,
    /// Uniaxial compression prism width × height (m).
    pub compression: (f64, f64),
    /// Bending beam: span S, depth W (m); the beam is S + 4 r0·2 long. SENB uses a notch
    /// of depth `notch` · W (S/W = 4 is the ASTM E399 geometry the Y factor is for).
    pub bending: (f64, f64),
    /// Notch depth ratio a/W of the SENB test.
    #[serde(default = "half")]
    pub notch: f64,
    /// Steps the loading takes to reach the expected peak (sets the loading rate).
    #[serde(default = "steps_to_peak")]
    pub steps_to_peak: u64,
    /// Cundall local damping α of the quasi-static tests.
    #[serde(default = "local_damping")]
    pub local_damping: f64,
    /// How 2D results are read.
    #[serde(default)]
    pub reading: PlaneReading,
    /// How the specimens are packed: a hexagonal lattice (exact elasticity, for checks) or a
    /// dense random packing without locked-in stress (PFC's specimen genesis).
    #[serde(default)]
    pub packing: SpecimenPacking,
    /// The coating system for the ASTM C633 bond-strength test: this material as the top
    /// coat on a bond coat on a substrate.
    #[serde(default)]
    pub stack: Option<StackSpec>,
}

/// A contact-bonded layer (PFC `linearcbond` on a linear contact).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactBondedLayer {
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Effective modulus E* of contacts and bonds (Pa): k_n = E* t for equal discs.
    pub modulus: f64,
    /// Normal-to-shear stiffness ratio k*.
    pub stiffness_ratio: f64,
    /// Contact friction μ.
    pub friction: f64,
    /// Bond tensile strength Tσ (Pa).
    pub tensile_strength: f64,
    /// Bond shear strength Sσ (Pa).
    pub shear_strength: f64,
}

/// The three-layer coating system of the TBC study (top coat / bond coat / substrate).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StackSpec {
    /// Width of the 2D strip (m).
    pub width: f64,
    /// Thickness of the top coat (this material) (m).
    pub top_coat: f64,
    /// Thickness of the bond coat (m).
    pub bond_coat: f64,
    /// Thickness of the substrate (m).
    pub substrate: f64,
    /// The bond coat (NiCrAlY in the study).
    pub bond_coat_layer: ContactBondedLayer,
    /// The substrate (GH4169 in the study).
    pub substrate_layer: ContactBondedLayer,
    /// Interface contact-bond strengths (Tσ, Sσ) (Pa) of both interfaces (200 MPa each in
    /// the study).
    pub interface_strength: (f64, f64),
}

fn radius_spread() -> f64 {
    0.95
}
fn half() -> f64 {
    0.5
}
fn steps_to_peak() -> u64 {
    6000
}
fn local_damping() -> f64 {
    0.7
}

/// A calibration: the specimen, the starting point, the design and the targets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// Name (the material).
    pub name: String,
    /// What it is.
    #[serde(default)]
    pub description: String,
    /// Seed of the specimens' radii and of the weak family.
    #[serde(default)]
    pub seed: u64,
    /// The specimens.
    pub specimen: SpecimenSpec,
    /// Three levels (low, mid, high) of each micro-parameter for the orthogonal L27 design.
    pub levels: Levels,
    /// The macroscopic targets (the paper's Table 5 experimental values).
    pub targets: MacroTargets,
    /// Relative tolerance on every target (0.1 = 10 %).
    #[serde(default = "ten_percent")]
    pub tolerance: f64,
    /// Re-runs after the regression's first inverse solve (fine-tuning).
    #[serde(default = "refinements")]
    pub refinements: u32,
    /// Let the inverse solve leave the design's levels (by up to one level range; the
    /// regressions are then extrapolated, and the report lists every micro-parameter
    /// outside its levels). Off: every micro-parameter stays within [low, high].
    #[serde(default)]
    pub extrapolate: bool,
}

fn ten_percent() -> f64 {
    0.1
}
fn refinements() -> u32 {
    8
}

/// The three levels of each micro-parameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Levels {
    /// Ē* (Pa).
    pub bond_modulus: (f64, f64, f64),
    /// E*/Ē*.
    pub modulus_ratio: (f64, f64, f64),
    /// k̄*.
    pub stiffness_ratio: (f64, f64, f64),
    /// σ̄c (Pa).
    pub tensile_strength: (f64, f64, f64),
    /// c̄/σ̄c.
    pub cohesion_ratio: (f64, f64, f64),
    /// μ.
    pub friction: (f64, f64, f64),
    /// φ̄ (degrees).
    pub friction_angle: (f64, f64, f64),
    /// β̄.
    pub moment_contribution: (f64, f64, f64),
    /// R_f.
    pub weak_fraction: (f64, f64, f64),
    /// R_σ.
    pub weak_strength_ratio: (f64, f64, f64),
    /// R_E.
    pub weak_modulus_ratio: (f64, f64, f64),
}

impl Levels {
    /// Level `k` (0, 1, 2) of every parameter, in [`MICRO_NAMES`] order.
    pub fn as_rows(&self) -> [[f64; 3]; 11] {
        let l = |t: (f64, f64, f64)| [t.0, t.1, t.2];
        [
            l(self.bond_modulus),
            l(self.modulus_ratio),
            l(self.stiffness_ratio),
            l(self.tensile_strength),
            l(self.cohesion_ratio),
            l(self.friction),
            l(self.friction_angle),
            l(self.moment_contribution),
            l(self.weak_fraction),
            l(self.weak_strength_ratio),
            l(self.weak_modulus_ratio),
        ]
    }
}

/// Parse a calibration file; errors name the file, line, column and what was expected.
pub fn parse(text: &str, file: &str) -> Result<Calibration, String> {
    ron::from_str(text).map_err(|e| {
        format!(
            "{file}:{}:{}: {}",
            e.span.start.line, e.span.start.col, e.code
        )
    })
}

/// Refuse non-physical numbers, naming the file and the field.
pub fn validate(c: &Calibration, file: &str) -> Result<(), String> {
    let bad = |field: &str, value: f64, why: &str| Err(format!("{file}: {field} = {value}: {why}"));
    let s = &c.specimen;
    for (field, v) in [
        ("specimen.density", s.density),
        ("specimen.thickness", s.thickness),
        ("specimen.particle_radius", s.particle_radius),
        ("specimen.compression.0", s.compression.0),
        ("specimen.compression.1", s.compression.1),
        ("specimen.bending.0", s.bending.0),
        ("specimen.bending.1", s.bending.1),
        ("tolerance", c.tolerance),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(field, v, "must be finite and > 0");
        }
    }
    if !(s.smallest_radius > 0.0 && s.smallest_radius <= 1.0) {
        return bad(
            "specimen.smallest_radius",
            s.smallest_radius,
            "a fraction of r0 in (0, 1]",
        );
    }
    if !(s.notch > 0.0 && s.notch < 1.0) {
        return bad("specimen.notch", s.notch, "a/W must be in (0, 1)");
    }
    if !(0.0..1.0).contains(&s.local_damping) {
        return bad(
            "specimen.local_damping",
            s.local_damping,
            "Cundall local damping needs 0 ≤ α < 1",
        );
    }
    if s.steps_to_peak == 0 {
        return bad("specimen.steps_to_peak", 0.0, "must be ≥ 1");
    }
    let min_size = 8.0 * s.particle_radius;
    if s.compression.0.min(s.compression.1).min(s.bending.1) < min_size {
        return Err(format!(
            "{file}: specimen sizes must be at least 8 particle radii ({min_size} m) across"
        ));
    }
    for (name, row) in MICRO_NAMES.iter().zip(c.levels.as_rows()) {
        if row.iter().any(|v| !v.is_finite() || *v < 0.0) || !(row[0] <= row[1] && row[1] <= row[2])
        {
            return Err(format!(
                "{file}: levels.{name} = {row:?}: three finite levels ≥ 0, low ≤ mid ≤ high"
            ));
        }
    }
    let t = &c.targets;
    for (name, v) in [
        ("youngs_modulus", t.youngs_modulus),
        ("poisson_ratio", t.poisson_ratio),
        ("compressive_strength", t.compressive_strength),
        ("flexural_strength", t.flexural_strength),
        ("fracture_toughness", t.fracture_toughness),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return bad(
                    &format!("targets.{name}"),
                    v,
                    "a target must be finite and > 0",
                );
            }
        }
    }
    if t.poisson_ratio.is_some_and(|v| v >= 0.5) {
        return bad(
            "targets.poisson_ratio",
            t.poisson_ratio.unwrap_or(0.0),
            "ν must be < 0.5",
        );
    }
    Ok(())
}
