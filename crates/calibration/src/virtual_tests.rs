//! The virtual tests of the TBC study (section 2.1, Fig. 1; docs/VALIDATION.md §3.5): uniaxial
//! compression, uniaxial tension, three-point bending, single-edge-notched bending, and
//! the Brazilian disc. Each builds its specimen, loads it quasi-statically at a constant
//! platen or loader speed (strain control) until the load has dropped well past its peak,
//! and reads the macroscopic property from the load–displacement curve.

use crate::spec::{MicroParameters, PlaneReading, SpecimenSpec};
use crate::specimen::{self, block, extent, platens, shell, sites, tool};
use serde::Serialize;
use tribodem_core::*;
use tribodem_geometry::Vector;
use tribodem_scenarios::{BodySpec, BuildOptions, Scenario};

/// Which test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TestKind {
    /// Uniaxial compression between frictionless platens: E, ν, σbc.
    Compression,
    /// Uniaxial tension by bonded grips: σb.
    Tension,
    /// Three-point bending: σbb = 3PS/(2tW²).
    Bending,
    /// Single-edge-notched bending: K_IC = Y·3PS√a/(2tW²) (ASTM E399, S = 4W).
    NotchedBending,
    /// Brazilian disc (diametral compression): σt = 2P/(πDt).
    Brazilian,
    /// ASTM C633 bond strength of the coating system (top coat / bond coat / substrate)
    /// pulled apart by its faces: σ = F_max/(W t), and where it broke.
    BondStrength,
}

impl TestKind {
    /// Every test.
    pub const ALL: [TestKind; 6] = [
        TestKind::Compression,
        TestKind::Tension,
        TestKind::Bending,
        TestKind::NotchedBending,
        TestKind::Brazilian,
        TestKind::BondStrength,
    ];

    /// Keyword.
    pub fn name(self) -> &'static str {
        match self {
            TestKind::Compression => "compression",
            TestKind::Tension => "tension",
            TestKind::Bending => "bending",
            TestKind::NotchedBending => "notched_bending",
            TestKind::Brazilian => "brazilian",
            TestKind::BondStrength => "bond_strength",
        }
    }

    /// The test of a keyword.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// A named number a test reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reading {
    /// Name (`youngs_modulus`, …).
    pub name: String,
    /// Value (SI).
    pub value: f64,
    /// Unit.
    pub unit: &'static str,
}

/// What a test found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TestReport {
    /// Which test.
    pub test: TestKind,
    /// Its readings.
    pub readings: Vec<Reading>,
    /// Column names of `curve`.
    pub columns: Vec<&'static str>,
    /// The load curve, one row per sample.
    pub curve: Vec<Vec<f64>>,
    /// Particles and bonds of the specimen.
    pub particles: usize,
    /// Bonds installed.
    pub bonds: usize,
    /// Bonds broken in tension and in shear.
    pub cracks: [u64; 2],
    /// Steps run and the time step (s).
    pub steps: u64,
    /// Time step (s).
    pub time_step: f64,
    /// Why the run stopped early, if it did.
    pub halted: Option<String>,
    /// Broken bonds per pair of materials (names), where the specimen failed.
    pub broken_by_pair: Vec<((String, String), u64)>,
    /// Cross-section the load acts on, width × thickness (m²).
    pub section_area: f64,
    /// Length the nominal strain is taken over: the specimen's height (m).
    pub gauge_length: f64,
}

impl TestReport {
    /// A reading by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.readings
            .iter()
            .find(|r| r.name == name)
            .map(|r| r.value)
    }

    /// The load curve as an SVG plot: stress against the specimen's axial strain for
    /// compression, stress against the nominal strain (grip displacement / height) for
    /// tension and bond strength, load against the loader's displacement for the others.
    pub fn plot_svg(&self, material: &str) -> String {
        use tribodem_io::svg::{line_plot, Series};
        let title = format!("{} test of {material}", self.test.name());
        let (x_label, y_label, points): (&str, &str, Vec<(f64, f64)>) = match self.test {
            TestKind::Compression => (
                "axial strain (particle field)",
                "axial stress (Pa)",
                self.curve
                    .iter()
                    .map(|r| (r[3], r[1] / self.section_area))
                    .collect(),
            ),
            TestKind::Tension | TestKind::BondStrength => (
                "nominal strain (grip displacement / height)",
                "tensile stress (Pa)",
                self.curve
                    .iter()
                    .map(|r| (r[0] / self.gauge_length, r[1] / self.section_area))
                    .collect(),
            ),
            _ => (
                "loader displacement (m)",
                "load (N)",
                self.curve.iter().map(|r| (r[0], r[1])).collect(),
            ),
        };
        line_plot(
            &title,
            x_label,
            y_label,
            &[Series {
                name: material,
                points: &points,
            }],
        )
    }

    /// The curve as CSV text.
    pub fn csv(&self) -> String {
        let mut out = self.columns.join(",");
        out.push('\n');
        for row in &self.curve {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }
}

/// Y(a/W) of the SENB specimen with S/W = 4 (ASTM E399; docs/VALIDATION.md BPM-9).
pub fn senb_y(x: f64) -> f64 {
    (1.99 - x * (1.0 - x) * (2.15 - 3.93 * x + 2.7 * x * x))
        / ((1.0 + 2.0 * x) * (1.0 - x).powf(1.5))
}

/// K_I = Y·3PS√a/(2BW²) (Pa·√m) for load P (N), span S, thickness B, depth W, notch a (m).
pub fn senb_toughness(p: f64, span: f64, b: f64, w: f64, a: f64) -> f64 {
    senb_y(a / w) * 3.0 * p * span * a.sqrt() / (2.0 * b * w * w)
}

/// σ_f = 3PS/(2bh²) (Pa).
pub fn flexural_strength(p: f64, span: f64, b: f64, h: f64) -> f64 {
    3.0 * p * span / (2.0 * b * h * h)
}

/// σ_t = 2P/(πDt) (Pa).
pub fn brazilian_strength(p: f64, d: f64, t: f64) -> f64 {
    2.0 * p / (std::f64::consts::PI * d * t)
}

/// (E, ν) read from the 2D model's (E', ν') (docs/VALIDATION.md §3.5).
pub fn read_plane(e: f64, nu: f64, reading: PlaneReading) -> (f64, f64) {
    match reading {
        PlaneReading::PlaneStress => (e, nu),
        PlaneReading::PlaneStrain => (e * (1.0 + 2.0 * nu) / (1.0 + nu).powi(2), nu / (1.0 + nu)),
    }
}

/// Least-squares slope of y on x.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    if x.len() < 2 {
        return f64::NAN;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// What a test's loop needs: the scenario, how to read the load and displacement, and
/// the expected displacement at the peak (sets the loading speed).
pub(crate) struct Setup {
    pub(crate) scenario: Scenario,
    /// Name of the driven wall or body, and the unit direction it moves in.
    pub(crate) driven: Vec<(String, Vector)>,
    /// Expected displacement at the peak (m).
    pub(crate) peak_displacement: f64,
}

/// Rough strain at the peak from the micro-parameters (for the loading speed only).
pub(crate) fn peak_strain(micro: &MicroParameters) -> f64 {
    micro.tensile_strength / micro.bond_modulus
}

fn compression_setup(spec: &SpecimenSpec, micro: &MicroParameters, seed: u64) -> Setup {
    let (w, h) = spec.compression;
    let b = block(spec, w, h, seed, Vec::new());
    let (lo, hi) = extent(&sites(&b));
    let mut s = shell("compression", spec, micro, seed);
    s.particles.push(b);
    s.walls = platens(lo, hi);
    Setup {
        scenario: s,
        driven: vec![("top".into(), -Vector::Y)],
        peak_displacement: 3.0 * peak_strain(micro) * (hi.y - lo.y),
    }
}

fn brazilian_setup(spec: &SpecimenSpec, micro: &MicroParameters, seed: u64) -> Setup {
    let d = spec.compression.0;
    let b = block(spec, d, d, seed, Vec::new());
    let all = sites(&b);
    let (lo, hi) = extent(&all);
    let centre = 0.5 * (lo + hi);
    // keep the sites inside the disc: cut the four corners with boxes that miss the disc
    let radius = 0.5 * (hi.x - lo.x).min(hi.y - lo.y);
    let outside: Vec<(Vector, Vector)> = all
        .iter()
        .filter(|(x, r)| (*x - centre).length() + r > radius)
        .map(|(x, _)| (*x, *x))
        .collect();
    let b = block(spec, d, d, seed, outside);
    let kept = sites(&b);
    let (lo, hi) = extent(&kept);
    let mut s = shell("brazilian", spec, micro, seed);
    s.particles.push(b);
    s.walls = platens(lo, hi);
    Setup {
        scenario: s,
        driven: vec![("top".into(), -Vector::Y)],
        peak_displacement: 2.0 * peak_strain(micro) * (hi.y - lo.y),
    }
}

/// Beam of span S and depth W on two supports, loaded at mid-span from above; `notch`
/// cuts a slot of depth a/W · W from the bottom at mid-span.
fn bending_setup(spec: &SpecimenSpec, micro: &MicroParameters, seed: u64, notch: bool) -> Setup {
    let (span, depth) = spec.bending;
    let r0 = spec.particle_radius;
    let rt = 4.0 * r0; // tool radius
    let length = span + 4.0 * rt;
    let probe = block(spec, length, depth, seed, Vec::new());
    let (lo, hi) = extent(&sites(&probe));
    let mid = 0.5 * (lo.x + hi.x);
    let cutouts = if notch {
        let a = spec.notch * (hi.y - lo.y);
        vec![(
            Vector::new(mid - 1.05 * r0, lo.y - r0),
            Vector::new(mid + 1.05 * r0, lo.y + a),
        )]
    } else {
        Vec::new()
    };
    let b = block(spec, length, depth, seed, cutouts);
    let beam = sites(&b);
    let mut s = shell(
        if notch { "notched_bending" } else { "bending" },
        spec,
        micro,
        seed,
    );
    s.particles.push(b);
    s.bodies = vec![
        tool(
            "support_left",
            touching(&beam, mid - 0.5 * span, rt, -1.0),
            rt,
        ),
        tool(
            "support_right",
            touching(&beam, mid + 0.5 * span, rt, -1.0),
            rt,
        ),
        tool("loader", touching(&beam, mid, rt, 1.0), rt),
    ];
    let e = 1.4 * micro.bond_modulus;
    let sigma = 0.5 * micro.tensile_strength;
    let w = hi.y - lo.y;
    Setup {
        scenario: s,
        driven: vec![("loader".into(), -Vector::Y)],
        peak_displacement: 2.0 * sigma * span * span / (6.0 * e * w) + peak_strain(micro) * w,
    }
}

/// Centre of a tool disc of radius `rt` at abscissa `x` that just touches the sites from
/// below (`side` = −1) or above (+1).
fn touching(sites: &[(Vector, f64)], x: f64, rt: f64, side: f64) -> Vector {
    let mut y = if side > 0.0 {
        f64::NEG_INFINITY
    } else {
        f64::INFINITY
    };
    for (p, r) in sites {
        let reach = r + rt;
        let dx = p.x - x;
        if dx.abs() < reach {
            let yc = p.y + side * (reach * reach - dx * dx).sqrt();
            y = if side > 0.0 { y.max(yc) } else { y.min(yc) };
        }
    }
    Vector::new(x, y)
}

/// Turn the sites into particles, except the top and bottom two rows: those become
/// rigid discs of the same material (bonded like the rest), the bottom ones held, the top
/// ones driven upwards. Returns the driven names.
pub(crate) fn gripped(
    s: &mut Scenario,
    sites: &[(Vector, f64)],
    r0: f64,
    material: impl Fn(Vector) -> String,
) -> Vec<(String, Vector)> {
    let (lo, hi) = extent(sites);
    let grip = 2.0 * r0 * 1.8;
    let mut driven = Vec::new();
    for (k, (x, r)) in sites.iter().enumerate() {
        let body = |name: String| BodySpec {
            name,
            position: *x,
            radius: *r,
            material: material(*x),
            drive: Drive::Fixed,
        };
        if x.y > hi.y - grip {
            s.bodies.push(body(format!("grip_top_{k}")));
            driven.push((format!("grip_top_{k}"), Vector::Y));
        } else if x.y < lo.y + grip {
            s.bodies.push(body(format!("grip_bottom_{k}")));
        } else {
            s.particles.push(tribodem_scenarios::ParticleSpec::Single {
                position: *x,
                radius: *r,
                material: material(*x),
                velocity: Vector::ZERO,
                angular_velocity: 0.0,
                fixed: false,
            });
        }
    }
    driven
}

/// Prism pulled by bonded grips (its top and bottom two rows).
fn tension_setup(spec: &SpecimenSpec, micro: &MicroParameters, seed: u64) -> Setup {
    let (w, h) = spec.compression;
    let all = sites(&block(spec, w, h, seed, Vec::new()));
    let (lo, hi) = extent(&all);
    let mut s = shell("tension", spec, micro, seed);
    let driven = gripped(&mut s, &all, spec.particle_radius, |_| {
        specimen::SAMPLE.into()
    });
    Setup {
        scenario: s,
        driven,
        peak_displacement: 2.0 * peak_strain(micro) * (hi.y - lo.y),
    }
}

fn setup(
    kind: TestKind,
    spec: &SpecimenSpec,
    micro: &MicroParameters,
    seed: u64,
) -> Result<Setup, String> {
    Ok(match kind {
        TestKind::Compression => compression_setup(spec, micro, seed),
        TestKind::Tension => tension_setup(spec, micro, seed),
        TestKind::Bending => bending_setup(spec, micro, seed, false),
        TestKind::NotchedBending => bending_setup(spec, micro, seed, true),
        TestKind::Brazilian => brazilian_setup(spec, micro, seed),
        TestKind::BondStrength => {
            let stack = spec.stack.as_ref().ok_or(
                "the bond-strength test needs `specimen.stack` (the bond coat and substrate)",
            )?;
            crate::stack::stack_setup(spec, stack, micro, seed)
        }
    })
}

fn build(s: &Scenario) -> Result<tribodem_scenarios::Experiment, String> {
    tribodem_scenarios::build(
        s,
        BuildOptions {
            file: format!("<virtual test {}>", s.name),
            threads: 1,
            ..Default::default()
        },
    )
    .map_err(|e| e.to_string())
}

/// Sum of the reactions (N) of the named walls and bodies along `direction`'s opposite:
/// the load the sample resists with.
fn load(world: &mut bevy_ecs::world::World, driven: &[(String, Vector)]) -> f64 {
    let mut total = 0.0;
    let mut walls = world.query::<(&Wall, &Reaction)>();
    for (wall, r) in walls.iter(world) {
        if let Some((_, dir)) = driven.iter().find(|(n, _)| *n == wall.name) {
            total -= r.0.dot(*dir);
        }
    }
    let mut bodies = world.query::<(&RigidBody, &Reaction)>();
    for (body, r) in bodies.iter(world) {
        if let Some((_, dir)) = driven.iter().find(|(n, _)| *n == body.name) {
            total -= r.0.dot(*dir);
        }
    }
    total
}

/// Normal strains (εxx, εyy) of the least-squares fit u = ε·(x − x̄) + c of the
/// displacements of particles `ids` from their `reference` positions.
fn homogeneous_strain(reference: &[Vector], ids: &[usize], store: &ParticleStore) -> (f64, f64) {
    let n = ids.len().max(1) as f64;
    let mean_ref = reference.iter().fold(Vector::ZERO, |a, x| a + *x) / n;
    let mean_u = ids
        .iter()
        .zip(reference)
        .fold(Vector::ZERO, |a, (&i, x)| a + (store.position[i] - *x))
        / n;
    let (mut sxu, mut sxx, mut syv, mut syy) = (0.0, 0.0, 0.0, 0.0);
    for (&i, x) in ids.iter().zip(reference) {
        let d = *x - mean_ref;
        let u = store.position[i] - *x - mean_u;
        sxu += d.x * u.x;
        sxx += d.x * d.x;
        syv += d.y * u.y;
        syy += d.y * d.y;
    }
    (sxu / sxx, syv / syy)
}

/// A test ready to run: its scenario (time step and drives set) and what it loads with.
pub struct PreparedTest {
    /// The scenario: `tribodem run` runs it as it is (and records its cracks).
    pub scenario: Scenario,
    /// Driven walls or bodies and their unit directions.
    pub driven: Vec<(String, Vector)>,
    /// Loading speed (m/s).
    pub speed: f64,
}

/// The scenario of a test on the material of `micro`: the time step is 0.7 of the bond
/// network's critical step, the platen or loader speed reaches the expected peak in
/// `steps_to_peak` steps, and the run may last 8 × `steps_to_peak`.
pub fn prepare_test(
    kind: TestKind,
    spec: &SpecimenSpec,
    micro: &MicroParameters,
    seed: u64,
) -> Result<PreparedTest, String> {
    let Setup {
        mut scenario,
        driven,
        peak_displacement,
    } = setup(kind, spec, micro, seed)?;
    // first build: the critical time step of this bond network
    let probe = build(&scenario)?;
    let dt = 0.7 * probe.info.critical_time_step;
    drop(probe);
    let max_steps = 8 * spec.steps_to_peak;
    let speed = peak_displacement / (spec.steps_to_peak as f64 * dt);
    scenario.time_step = dt;
    scenario.stages[0].steps = max_steps;
    for (name, dir) in &driven {
        let drive = Drive::Velocity {
            velocity: *dir * speed,
            angular_velocity: 0.0,
        };
        if let Some(w) = scenario.walls.iter_mut().find(|w| &w.name == name) {
            w.drive = drive.clone();
        }
        if let Some(b) = scenario.bodies.iter_mut().find(|b| &b.name == name) {
            b.drive = drive;
        }
    }
    Ok(PreparedTest {
        scenario,
        driven,
        speed,
    })
}

/// Run a test on the material of `micro`.
pub fn run_test(
    kind: TestKind,
    spec: &SpecimenSpec,
    micro: &MicroParameters,
    seed: u64,
) -> Result<TestReport, String> {
    let PreparedTest {
        scenario,
        driven,
        speed,
    } = prepare_test(kind, spec, micro, seed)?;
    let (dt, max_steps) = (scenario.time_step, scenario.stages[0].steps);
    let experiment = build(&scenario)?;
    let particles = experiment.info.particles;
    let mut sim = experiment.simulation;
    let bonds = sim.world.resource::<BondStore>().pairs.len();
    // the sample's particles (not the tools), by id, from the components (the solver
    // arrays are filled by the first step)
    let mut sample: Vec<(usize, Vector, f64)> = sim
        .world
        .query_filtered::<(&ParticleId, &Position, &Radius), bevy_ecs::query::Without<RigidBody>>()
        .iter(&sim.world)
        .map(|(id, x, r)| (id.0 as usize, x.0, r.0))
        .collect();
    sample.sort_by_key(|p| p.0);
    let pts: Vec<(Vector, f64)> = sample.iter().map(|p| (p.1, p.2)).collect();
    let (lo, hi) = extent(&pts);
    // strains of the specimen itself, not of the platens (whose seating on a rough edge
    // would enter): the least-squares homogeneous strain of the particles' displacements
    let ids: Vec<usize> = sample.iter().map(|p| p.0).collect();
    let reference: Vec<Vector> = sample.iter().map(|p| p.1).collect();
    let gauge = |store: &ParticleStore| homogeneous_strain(&reference, &ids, store);

    let mut curve: Vec<Vec<f64>> = Vec::new();
    let (mut peak, mut step, mut halted) = (0.0f64, 0u64, None);
    let chunk = (spec.steps_to_peak / 200).max(1);
    while step < max_steps {
        for _ in 0..chunk {
            sim.step();
        }
        step += chunk;
        if let Some(d) = sim.world.resource::<Halt>().diagnosis.clone() {
            halted = Some(d);
            break;
        }
        let f = load(&mut sim.world, &driven);
        let displacement = speed * dt * step as f64;
        let (exx, eyy) = gauge(sim.world.resource::<ParticleStore>());
        let (lateral, axial) = (exx, -eyy);
        let cracks = sim.world.resource::<BondStore>().breaks;
        curve.push(vec![
            displacement,
            f,
            lateral,
            axial,
            (cracks[0] + cracks[1]) as f64,
        ]);
        peak = peak.max(f);
        // stop once the load has fallen well below its peak (post-peak softening)
        if peak > 0.0 && f < 0.5 * peak && cracks[0] + cracks[1] > 0 {
            break;
        }
    }
    let cracks = sim.world.resource::<BondStore>().breaks;
    let broken_by_pair = broken_bonds_by_pair(&sim);
    let mut report = TestReport {
        test: kind,
        readings: Vec::new(),
        columns: vec![
            "displacement_m",
            "load_n",
            "lateral_strain",
            "axial_strain",
            "cracks",
        ],
        curve,
        particles,
        bonds,
        cracks,
        steps: step,
        time_step: dt,
        halted,
        broken_by_pair,
        section_area: f64::NAN,
        gauge_length: f64::NAN,
    };
    read_properties(&mut report, spec, lo, hi);
    Ok(report)
}

/// Broken bonds counted by the materials of their two particles.
fn broken_bonds_by_pair(sim: &Simulation) -> Vec<((String, String), u64)> {
    let bonds = sim.world.resource::<BondStore>();
    let store = sim.world.resource::<ParticleStore>();
    let table = sim.world.resource::<MaterialTable>();
    let mut counts: std::collections::BTreeMap<(String, String), u64> = Default::default();
    for (k, &(a, b)) in bonds.pairs.iter().enumerate() {
        if bonds.intact[k] {
            continue;
        }
        let name = |p: u32| {
            table.materials[store.material[p as usize] as usize]
                .name
                .clone()
        };
        let (x, y) = (name(a), name(b));
        let key = if x <= y { (x, y) } else { (y, x) };
        *counts.entry(key).or_default() += 1;
    }
    counts.into_iter().collect()
}

fn push(report: &mut TestReport, name: &str, value: f64, unit: &'static str) {
    report.readings.push(Reading {
        name: name.into(),
        value,
        unit,
    });
}

/// Read the test's properties from its curve.
fn read_properties(report: &mut TestReport, spec: &SpecimenSpec, lo: Vector, hi: Vector) {
    let t = spec.thickness;
    // a hexagonal block's rows are `columns` spacings wide, their envelope half a spacing
    // more (odd rows shift): stresses use the rows' width
    let (width, height) = (hi.x - lo.x - spec.particle_radius, hi.y - lo.y);
    let peak = report.curve.iter().map(|r| r[1]).fold(0.0, f64::max);
    push(report, "peak_load", peak, "N");
    report.section_area = width * t;
    report.gauge_length = height;
    match report.test {
        TestKind::Compression => {
            let area = width * t;
            push(report, "compressive_strength", peak / area, "Pa");
            // E and ν over the elastic part of the loading branch: from 2 % of the peak
            // (past the platens' seating) to 50 % of it or to the first broken bond, whichever
            // comes first (a crack lets the free edges bulge, which is not elasticity); at
            // least the first four points above 2 % when a bond breaks that early
            let peak_at = report.curve.iter().position(|r| r[1] == peak).unwrap_or(0);
            let loading: Vec<&Vec<f64>> = report.curve[..=peak_at]
                .iter()
                .filter(|r| r[1] >= 0.02 * peak)
                .collect();
            let elastic = loading
                .iter()
                .take_while(|r| r[1] <= 0.5 * peak && r[4] == 0.0)
                .count()
                .max(4)
                .min(loading.len());
            let window = &loading[..elastic];
            let window_top = window.last().map_or(f64::NAN, |r| r[1] / peak);
            let strain: Vec<f64> = window.iter().map(|r| r[3]).collect();
            let stress: Vec<f64> = window.iter().map(|r| r[1] / area).collect();
            let lateral: Vec<f64> = window.iter().map(|r| r[2]).collect();
            let e2 = slope(&strain, &stress);
            let nu2 = slope(&strain, &lateral);
            let (e, nu) = read_plane(e2, nu2, spec.reading);
            push(report, "elastic_window_points", elastic as f64, "1");
            push(report, "elastic_window_top", window_top, "1");
            push(report, "youngs_modulus_2d", e2, "Pa");
            push(report, "poisson_ratio_2d", nu2, "1");
            push(report, "youngs_modulus", e, "Pa");
            push(report, "poisson_ratio", nu, "1");
        }
        TestKind::Tension => {
            push(report, "tensile_strength", peak / (width * t), "Pa");
        }
        TestKind::Bending => {
            let span = spec.bending.0;
            push(
                report,
                "flexural_strength",
                flexural_strength(peak, span, t, height),
                "Pa",
            );
        }
        TestKind::NotchedBending => {
            let span = spec.bending.0;
            let a = spec.notch * height;
            push(
                report,
                "fracture_toughness",
                senb_toughness(peak, span, t, height, a),
                "Pa·√m",
            );
        }
        TestKind::BondStrength => {
            push(report, "bond_strength", peak / (width * t), "Pa");
        }
        TestKind::Brazilian => {
            push(
                report,
                "tensile_strength",
                brazilian_strength(peak, width, t),
                "Pa",
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bpm8_brazilian_formula() {
        // docs/VALIDATION.md BPM-8: D = 50 mm, t = 25 mm, P = 10 kN → σt = 5.0930 MPa (rel 1e-6, ISRM)
        assert!((brazilian_strength(10e3, 0.05, 0.025) / 5.0930e6 - 1.0).abs() < 1e-4);
    }

    #[test]
    fn bpm9_bending_and_senb_formulas() {
        // docs/VALIDATION.md BPM-9 (ASTM E399): S = 40, B = 5, W = 10, a = 5 mm, P = 200 N
        assert!((flexural_strength(200.0, 0.04, 0.005, 0.010) / 24.0e6 - 1.0).abs() < 1e-9);
        assert!((senb_y(0.5) / 2.5102 - 1.0).abs() < 1e-4);
        let k = senb_toughness(200.0, 0.04, 0.005, 0.010, 0.005);
        assert!((k / 4.2600e6 - 1.0).abs() < 1e-4, "{k}");
        for (x, y) in [(0.3, 1.8516), (0.4, 2.0890), (0.45, 2.2713), (0.55, 2.8248)] {
            assert!((senb_y(x) / y - 1.0).abs() < 1e-4, "Y({x})");
        }
    }

    #[test]
    fn plane_strain_reading() {
        // E' = E/(1−ν²), ν' = ν/(1−ν) read back to E, ν
        let (e, nu) = (175e9, 0.28);
        let (e2, nu2) = (e / (1.0 - nu * nu), nu / (1.0 - nu));
        let (e_back, nu_back) = read_plane(e2, nu2, PlaneReading::PlaneStrain);
        assert!((e_back / e - 1.0).abs() < 1e-12 && (nu_back / nu - 1.0).abs() < 1e-12);
    }
}
