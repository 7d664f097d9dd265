//! `tribodem calibrate` and `tribodem material-test`: virtual tests of a bonded material and
//! the calibration of its micro-parameters.

use anyhow::{Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tribodem_calibration::calibrate::{format_macros, MACRO_NAMES};
use tribodem_calibration::spec::MICRO_NAMES;
use tribodem_calibration::{Calibration, MicroParameters, TestKind};

/// Arguments of `tribodem calibrate`.
#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// The calibration file (RON), e.g. scenarios/calibration/lzo.ron.
    pub file: PathBuf,
    /// Write the report (targets, simulated, errors, micro-parameters, Pearson table,
    /// regressions, every group and re-run) as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Folder for the resumable group results (default: `calibration-NAME` beside the
    /// report, or in the current folder).
    #[arg(long)]
    pub work: Option<PathBuf>,
    /// Threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

/// Arguments of `tribodem material-test`.
#[derive(Args, Debug)]
pub struct MaterialTestArgs {
    /// The calibration file (RON) that describes the specimen.
    pub file: PathBuf,
    /// compression, tension, bending, notched_bending or brazilian.
    #[arg(long)]
    pub test: String,
    /// Micro-parameters from a calibration report (its `micro`); the mid levels otherwise.
    #[arg(long)]
    pub micro: Option<PathBuf>,
    /// Write the load curve (displacement, load, lateral and axial strain, cracks) as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write the readings as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write the test's scenario (RON) here: `tribodem run` records it with its cracks.
    #[arg(long)]
    pub scenario_out: Option<PathBuf>,
    /// Write the stress–strain (or load–displacement) plot as SVG here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn load(file: &Path) -> Result<Calibration> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let c = tribodem_calibration::parse(&text, &file.display().to_string())
        .map_err(anyhow::Error::msg)?;
    tribodem_calibration::spec::validate(&c, &file.display().to_string())
        .map_err(anyhow::Error::msg)?;
    Ok(c)
}

fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    tribodem_core::check_threads(threads).map_err(anyhow::Error::msg)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the thread pool")
}

pub fn calibrate(a: CalibrateArgs) -> Result<ExitCode> {
    let c = load(&a.file)?;
    let work = a.work.clone().unwrap_or_else(|| {
        let dir = a
            .json
            .as_ref()
            .and_then(|j| j.parent().map(Path::to_path_buf))
            .unwrap_or_default();
        dir.join(format!("calibration-{}", c.name.to_lowercase()))
    });
    eprintln!(
        "calibrating {}: 27 design groups (work folder {}, resumable)",
        c.name,
        work.display()
    );
    let start = std::time::Instant::now();
    let progress = |m: &str| eprintln!("  [{:6.1} s] {m}", start.elapsed().as_secs_f64());
    let report = pool(a.threads)?
        .install(|| tribodem_calibration::calibrate(&c, Some(&work), &progress))
        .map_err(anyhow::Error::msg)?;
    print_report(&report);
    crate::outln!("run time {:.1} s", start.elapsed().as_secs_f64());
    if let Some(path) = &a.json {
        let text = serde_json::to_string_pretty(&report)?;
        tribodem_io::write_atomic(path, text)?;
        crate::outln!("report: {}", path.display());
    }
    Ok(if report.converged {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn print_report(r: &tribodem_calibration::CalibrationReport) {
    crate::outln!("\nPearson correlation coefficients (micro × macro), |r| ≥ 0.3 marked *");
    crate::out!("{:<22}", "");
    for m in MACRO_NAMES {
        crate::out!("{:>22}", m);
    }
    crate::outln!();
    for (name, row) in &r.pearson {
        crate::out!("{name:<22}");
        for v in row {
            let mark = if v.abs() >= 0.3 { "*" } else { " " };
            crate::out!("{:>21.3}{mark}", v);
        }
        crate::outln!();
    }
    crate::outln!("\nregressions of the inverse step");
    for reg in &r.regressions {
        let terms: Vec<String> = reg
            .coefficients
            .iter()
            .map(|(n, b)| format!("{b:+.4e}·{n}"))
            .collect();
        crate::outln!(
            "  {} = {:.4e} {}   (R² = {:.3})",
            reg.r#macro,
            reg.intercept,
            terms.join(" "),
            reg.r_squared
        );
    }
    crate::outln!("\nre-runs:");
    for (k, e) in r.iterations.iter().enumerate() {
        crate::outln!("  {k}: {}", format_macros(&e.macros));
    }
    crate::outln!("\nfinal micro-parameters:");
    for (name, v) in MICRO_NAMES.iter().zip(r.micro.to_array()) {
        crate::outln!("  {name:<22} {v:.6e}");
    }
    crate::outln!(
        "\n{:<22} {:>14} {:>14} {:>9}   ({:?} reading, thickness {} m)",
        "macro",
        "target",
        "simulated",
        "error %",
        r.reading,
        r.thickness
    );
    for (name, m) in &r.r#macro {
        crate::outln!(
            "{name:<22} {:>14.4e} {:>14.4e} {:>9.2}   {}",
            m.target,
            m.simulated,
            100.0 * m.error,
            m.unit
        );
    }
    for line in &r.outside_levels {
        crate::outln!("warning: {line}");
    }
    crate::outln!(
        "{}",
        if r.converged {
            format!("every macro within {:.0} %", 100.0 * r.tolerance)
        } else {
            format!(
                "NOT converged: some macro is outside {:.0} %",
                100.0 * r.tolerance
            )
        }
    );
}

pub fn material_test(a: MaterialTestArgs) -> Result<ExitCode> {
    let c = load(&a.file)?;
    let kind = TestKind::from_name(&a.test).with_context(|| {
        let names: Vec<&str> = TestKind::ALL.iter().map(|k| k.name()).collect();
        format!("--test {}: not a test; one of {}", a.test, names.join(", "))
    })?;
    let micro = match &a.micro {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            let v: serde_json::Value = serde_json::from_str(&text)
                .with_context(|| format!("{}: not JSON", path.display()))?;
            serde_json::from_value::<MicroParameters>(v["micro"].clone())
                .with_context(|| format!("{}: no `micro` object", path.display()))?
        }
        None => {
            let rows = c.levels.as_rows();
            MicroParameters::from_array(std::array::from_fn(|k| rows[k][1]))
        }
    };
    if let Some(path) = &a.scenario_out {
        let prepared =
            tribodem_calibration::virtual_tests::prepare_test(kind, &c.specimen, &micro, c.seed)
                .map_err(anyhow::Error::msg)?;
        let text =
            ron::ser::to_string_pretty(&prepared.scenario, ron::ser::PrettyConfig::default())?;
        tribodem_io::write_atomic(path, text)?;
        crate::outln!("scenario: {}", path.display());
    }
    let start = std::time::Instant::now();
    let r = tribodem_calibration::run_test(kind, &c.specimen, &micro, c.seed)
        .map_err(anyhow::Error::msg)?;
    crate::outln!(
        "{} test of {}: {} particles, {} bonds, {} steps of {:.3e} s, cracks {} (tension) + {} (shear), {:.1} s",
        kind.name(),
        c.name,
        r.particles,
        r.bonds,
        r.steps,
        r.time_step,
        r.cracks[0],
        r.cracks[1],
        start.elapsed().as_secs_f64()
    );
    if let Some(d) = &r.halted {
        crate::outln!("stopped early: {d}");
    }
    for x in &r.readings {
        crate::outln!("  {:<22} {:>14.6e} {}", x.name, x.value, x.unit);
    }
    if !r.broken_by_pair.is_empty() {
        crate::outln!("  broken bonds by pair of materials (where it failed):");
        for ((x, y), n) in &r.broken_by_pair {
            crate::outln!("    {x:<10} – {y:<10} {n:>6}");
        }
    }
    if kind == TestKind::BondStrength {
        let (sim, exp) = tribodem_materials::tbc::C633_BOND_STRENGTH;
        crate::outln!(
            "  the TBC study: {:.2} MPa simulated (PFC), {:.2} MPa measured (ASTM C633)",
            sim / 1e6,
            exp / 1e6
        );
    }
    if let Some(path) = &a.plot {
        tribodem_io::write_atomic(path, r.plot_svg(&c.name))?;
        crate::outln!("plot: {}", path.display());
    }
    if let Some(path) = &a.csv {
        tribodem_io::write_atomic(path, r.csv())?;
        crate::outln!("curve: {}", path.display());
    }
    if let Some(path) = &a.json {
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&r)?)?;
    }
    Ok(ExitCode::SUCCESS)
}
