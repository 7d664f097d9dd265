//! `tribodem diagnose`: a lab recording against the model the user believes in.

use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use tribodem_diagnose::Diagnosis;

/// Arguments of `tribodem diagnose`.
#[derive(Args, Debug)]
pub struct DiagnoseArgs {
    /// The case file (case.ron): experiment, instrument, materials, baseline and data file.
    pub case: PathBuf,
    /// Write the diagnosis as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a report (index.html and PNG plots) into this folder.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

/// Print a diagnosis as a person reads it.
pub fn print(d: &Diagnosis) {
    println!("{} ({}): {}", d.case, d.experiment, d.verdict);
    println!(
        "  noise {:.3e} ({}), correlation time {:.1} samples, {:.0} effective samples, {} spikes left out",
        d.noise, d.channel, d.noise_correlation_samples, d.effective_samples, d.spikes_excluded
    );
    for (k, v) in &d.baseline_parameters {
        println!("  baseline {k} = {v:.4e}");
    }
    for (k, v) in &d.parameters {
        let s = d
            .uncertainties
            .get(k)
            .map_or(String::new(), |s| format!(" ± {s:.2e}"));
        println!("  {k} = {v:.4e}{s}");
    }
    println!(
        "  rms before {:.4e}, after {:.4e}",
        d.rms_before, d.rms_after
    );
    println!("  mismatch (calibrated baseline):");
    for w in d.mismatch.iter().take(6) {
        println!(
            "    {} along {} {:.4e}…{:.4e} [{}] z = {:.1}",
            w.channel, w.axis, w.start, w.end, w.phase, w.significance
        );
    }
    println!("  candidates (criterion, lower is better):");
    for c in &d.candidates {
        let name = if c.mechanisms.is_empty() {
            "baseline".to_string()
        } else {
            c.mechanisms.join(" + ")
        };
        println!(
            "    {:<40} rms {:.4e}  criterion {:.1}",
            name, c.rms, c.criterion
        );
    }
}

/// Run `tribodem diagnose`.
pub fn diagnose(args: DiagnoseArgs) -> Result<ExitCode> {
    if !args.case.exists() {
        bail!("{}: no such case file", args.case.display());
    }
    let d = tribodem_diagnose::diagnose_file(&args.case).map_err(anyhow::Error::msg)?;
    print(&d);
    if let Some(path) = &args.json {
        std::fs::write(path, serde_json::to_string_pretty(&d)?)
            .with_context(|| path.display().to_string())?;
        println!("wrote {}", path.display());
    }
    if let Some(dir) = &args.report {
        tribodem_diagnose::report::write(&d, dir).with_context(|| dir.display().to_string())?;
        println!("wrote {}", dir.join("index.html").display());
    }
    Ok(ExitCode::SUCCESS)
}
