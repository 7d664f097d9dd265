//! `tribodem hertz` and `tribodem validate`.

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;
use tribodem_contact_laws::hertz::{
    analyse, line_thickness_for_point_peak_pressure, HertzGeometry,
};
use tribodem_materials::{effective_modulus, Material};
use tribodem_validation::Tolerance;

/// Arguments of `tribodem hertz`.
#[derive(Args, Debug)]
pub struct HertzArgs {
    /// Normal load P (N); with --line, the total load on a length --thickness.
    #[arg(long, allow_negative_numbers = true)]
    pub load: f64,
    /// Radius of the ball or cylinder R (m); the sample is flat.
    #[arg(long, allow_negative_numbers = true)]
    pub radius: f64,
    /// Young's modulus of the ball (Pa).
    #[arg(long, allow_negative_numbers = true)]
    pub e1: f64,
    /// Poisson ratio of the ball.
    #[arg(long, allow_negative_numbers = true)]
    pub nu1: f64,
    /// Young's modulus of the sample (Pa).
    #[arg(long, allow_negative_numbers = true)]
    pub e2: f64,
    /// Poisson ratio of the sample.
    #[arg(long, allow_negative_numbers = true)]
    pub nu2: f64,
    /// Line contact (2D discs / cylinder on flat): the load acts on a length --thickness.
    #[arg(long)]
    pub line: bool,
    /// Out-of-plane length of the line contact (m).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub thickness: f64,
    /// Fracture toughness K_IC of the sample (Pa·√m), for the cone-crack length.
    #[arg(long, allow_negative_numbers = true)]
    pub kic: Option<f64>,
    /// Dimensionless cone-crack constant χ (0.1…1).
    #[arg(long, default_value_t = 0.5)]
    pub chi: f64,
    /// Write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn check(name: &str, v: f64, ok: bool, what: &str) -> Result<()> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        anyhow::bail!("--{name} = {v}: {what}")
    }
}

pub fn hertz(a: HertzArgs) -> Result<ExitCode> {
    check("load", a.load, a.load >= 0.0, "the load must be ≥ 0 N")?;
    check(
        "radius",
        a.radius,
        a.radius > 0.0,
        "the radius must be > 0 m",
    )?;
    check("e1", a.e1, a.e1 > 0.0, "Young's modulus must be > 0 Pa")?;
    check("e2", a.e2, a.e2 > 0.0, "Young's modulus must be > 0 Pa")?;
    check(
        "nu1",
        a.nu1,
        a.nu1 > -1.0 && a.nu1 < 0.5,
        "needs −1 < ν < 0.5",
    )?;
    check(
        "nu2",
        a.nu2,
        a.nu2 > -1.0 && a.nu2 < 0.5,
        "needs −1 < ν < 0.5",
    )?;
    check("thickness", a.thickness, a.thickness > 0.0, "must be > 0 m")?;
    if let Some(k) = a.kic {
        check("kic", k, k > 0.0, "K_IC must be > 0 Pa·√m")?;
    }
    let ball = Material::new("ball", a.e1, a.nu1, 1.0);
    let sample = Material::new("sample", a.e2, a.nu2, 1.0);
    let e_star = effective_modulus(&ball, Some(&sample));
    let (geometry, load) = if a.line {
        (HertzGeometry::Line, a.load / a.thickness)
    } else {
        (HertzGeometry::Point, a.load)
    };
    let r = analyse(
        geometry,
        load,
        a.radius,
        e_star,
        a.nu2,
        a.kic.map(|k| (k, a.chi)),
    );
    let size = if a.line {
        "contact half-width b"
    } else {
        "contact radius a"
    };
    crate::outln!(
        "Hertz {} contact, P = {} N{}",
        if a.line { "line" } else { "point" },
        a.load,
        if a.line {
            format!(" on {} m (P' = {:.6e} N/m)", a.thickness, load)
        } else {
            String::new()
        }
    );
    crate::outln!(
        "  {:<34} {:>14.6e} Pa",
        "effective modulus E*",
        r.effective_modulus
    );
    crate::outln!("  {:<34} {:>14.6e} m", size, r.contact_radius);
    crate::outln!(
        "  {:<34} {:>14.6e} Pa",
        "maximum pressure p0",
        r.max_pressure
    );
    crate::outln!(
        "  {:<34} {:>14.6e} Pa",
        "maximum tensile stress (edge)",
        r.max_tensile_stress
    );
    crate::outln!(
        "  {:<34} {:>14.6e} Pa",
        "maximum subsurface shear τ1",
        r.max_shear_stress
    );
    crate::outln!("  {:<34} {:>14.6e} m", "depth of τ1", r.max_shear_depth);
    if !a.line {
        crate::outln!(
            "  {:<34} {:>14.6e} m (the 2D thickness whose line contact has this p0 at this load)",
            "equivalent 2D thickness",
            line_thickness_for_point_peak_pressure(a.load, a.radius, e_star)
        );
    }
    match r.indentation {
        Some(d) => crate::outln!("  {:<34} {:>14.6e} m", "indentation δ", d),
        None => crate::outln!(
            "  {:<34} {:>14} (no unique P'–δ relation for a line contact, Johnson §5.6)",
            "indentation δ",
            "—"
        ),
    }
    if let Some(c) = r.cone_crack_length {
        crate::outln!(
            "  {:<34} {:>14.6e} m  (c = (χP/K_IC)^(2/3), χ = {})",
            "cone-crack length c",
            c,
            a.chi
        );
    }
    crate::outln!(
        "E* uses 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2 (Johnson 1985); stresses are the sample's (ν2)."
    );
    if let Some(path) = a.json {
        tribodem_io::write_atomic(&path, serde_json::to_string_pretty(&r)?)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Arguments of `tribodem validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Only cases whose id starts with this (e.g. `CO`, `HZ-2`).
    #[arg(long)]
    pub only: Option<String>,
}

#[derive(Serialize)]
struct CaseRow<'a> {
    id: &'a str,
    quantity: &'a str,
    passed: bool,
    expected: f64,
    got: f64,
    tolerance: Tolerance,
    source: &'a str,
}

#[derive(Serialize)]
struct Unsupported<'a> {
    id: &'a str,
    name: &'a str,
    reason: &'a str,
}

pub fn validate(a: ValidateArgs) -> Result<ExitCode> {
    let prefix = a.only.unwrap_or_default();
    let cases: Vec<_> = tribodem_validation::all_cases()
        .into_iter()
        .filter(|c| c.id.starts_with(&prefix))
        .collect();
    if cases.is_empty() {
        let ids: Vec<&str> = tribodem_validation::all_cases()
            .iter()
            .map(|c| c.id)
            .collect();
        anyhow::bail!(
            "--only {prefix}: no validation case id starts with it; the ids are {}",
            ids.join(", ")
        );
    }
    let mut checks = Vec::new();
    let mut unsupported = Vec::new();
    for c in &cases {
        match c.unsupported {
            Some(reason) => unsupported.push(Unsupported {
                id: c.id,
                name: c.name,
                reason,
            }),
            None => checks.extend((c.run)()),
        }
    }
    crate::outln!(
        "{:<7} {:<48} {:>14} {:>14} {:>16}  pass  source",
        "id",
        "quantity",
        "expected",
        "got",
        "tolerance"
    );
    for c in &checks {
        let tol = match c.tolerance {
            Tolerance::Relative(t) => format!("rel {t:.0e}"),
            Tolerance::Absolute(t) => format!("abs {t:.0e}"),
        };
        crate::outln!(
            "{:<7} {:<48} {:>14.6e} {:>14.6e} {:>16}  {}  {}",
            c.id,
            c.quantity,
            c.expected,
            c.got,
            tol,
            if c.passed { "yes " } else { "NO  " },
            c.source
        );
    }
    for u in &unsupported {
        crate::outln!("{:<7} {:<48} unsupported: {}", u.id, u.name, u.reason);
    }
    let failed = checks.iter().filter(|c| !c.passed).count();
    let supported = cases.len() - unsupported.len();
    crate::outln!(
        "validate: {} checks in {} supported cases: {} passed, {} failed; {} cases unsupported",
        checks.len(),
        supported,
        checks.len() - failed,
        failed,
        unsupported.len()
    );
    if let Some(path) = a.json {
        let rows: Vec<CaseRow> = checks
            .iter()
            .map(|c| CaseRow {
                id: &c.id,
                quantity: &c.quantity,
                passed: c.passed,
                expected: c.expected,
                got: c.got,
                tolerance: c.tolerance,
                source: &c.source,
            })
            .collect();
        let doc = serde_json::json!({ "cases": rows, "unsupported": unsupported });
        tribodem_io::write_atomic(&path, serde_json::to_string_pretty(&doc)?)?;
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Arguments of `tribodem cohesion`.
#[derive(Args, Debug)]
pub struct CohesionArgs {
    /// Work of adhesion W (J/m²) to turn into a cohesive force F_c.
    #[arg(long, conflicts_with = "force")]
    pub work_of_adhesion: Option<f64>,
    /// Cohesive force F_c (N) to turn into a work of adhesion W.
    #[arg(long)]
    pub force: Option<f64>,
    /// Attraction distance d_w (m).
    #[arg(long)]
    pub attraction_distance: f64,
    /// Particle diameter d (m) of the coating.
    #[arg(long)]
    pub diameter: f64,
    /// Radius R (m) of the bead (the AFM microbead) whose pull-off measures W.
    #[arg(long)]
    pub bead_radius: f64,
}

/// Convert between the unilateral cohesive law (F_c, d_w) and a work of adhesion W by the
/// Derjaguin approximation of the MoS2 study's Eq. 1: a bead of radius R pulled off a flat
/// coating of discs of diameter d holds N_c = 2 √(2 (R + d/2) d_w) / d contacts, each pulling
/// F_c, so F_ad = N_c F_c and W = F_ad / (2π R).
pub fn cohesion(args: CohesionArgs) -> Result<ExitCode> {
    use tribodem_contact_laws::{cohesion_for_work_of_adhesion, cohesive_work_of_adhesion};
    for (name, v) in [
        ("--attraction-distance", args.attraction_distance),
        ("--diameter", args.diameter),
        ("--bead-radius", args.bead_radius),
    ] {
        if !(v.is_finite() && v > 0.0) {
            anyhow::bail!("{name} = {v}: must be a positive length (m)");
        }
    }
    let (dw, d, r) = (args.attraction_distance, args.diameter, args.bead_radius);
    let n = tribodem_contact_laws::contacts_within_attraction(r, d, dw);
    let context = |f: f64| {
        format!(
            "N_c = {n:.2} contacts within d_w = {dw:.3e} m of a bead of R = {r:.3e} m on discs of d = {d:.3e} m; pull-off F_ad = {:.4e} N",
            n * f
        )
    };
    match (args.work_of_adhesion, args.force) {
        (Some(w), None) if w.is_finite() && w >= 0.0 => {
            let f = cohesion_for_work_of_adhesion(w, dw, d, r);
            crate::outln!(
                "W = {w:.4e} J/m² → cohesion F_c = 2π R W / N_c = {f:.4e} N ({})",
                context(f)
            );
        }
        (None, Some(f)) if f.is_finite() && f >= 0.0 => {
            let w = cohesive_work_of_adhesion(f, dw, d, r);
            crate::outln!(
                "cohesion F_c = {f:.4e} N → W = N_c F_c / (2π R) = {w:.4e} J/m² ({})",
                context(f)
            );
        }
        _ => anyhow::bail!("give one of --work-of-adhesion W (J/m², ≥ 0) or --force F_c (N, ≥ 0)"),
    }
    Ok(ExitCode::SUCCESS)
}
