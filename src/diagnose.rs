//! `tribodem diagnose`: a lab recording against the model the user believes in.

use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use tribodem_diagnose::Diagnosis;

/// Arguments of `tribodem diagnose`.
#[derive(Args, Debug)]
pub struct DiagnoseArgs {
    /// The case file (case.ron): experiment, instrument, materials, baseline and data file;
    /// or a folder, whose every case (`case.ron` in it or below it, other `.ron` files in
    /// it) is diagnosed in turn, with one summary (a failing case never stops the batch).
    pub case: PathBuf,
    /// Write the diagnosis as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a report (index.html and PNG plots) into this folder.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Compare with this tribodem recording (an `indentation` measurement of the same test)
    /// instead of the case's analytic baseline; a mechanism found is then added to the
    /// recording's scenario and run again.
    #[arg(long)]
    pub simulation: Option<PathBuf>,
    /// The probed body in the `--simulation` recording, when it has several.
    #[arg(long, requires = "simulation")]
    pub body: Option<String>,
}

/// Print a diagnosis as a person reads it.
pub fn print(d: &Diagnosis) {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(out, "{} ({}): {}", d.case, d.experiment, d.verdict);
    let _ = writeln!(
        out,
        "  noise {:.3e} ({}), correlation time {:.1} samples, {:.0} effective samples, {} spikes left out",
        d.noise, d.channel, d.noise_correlation_samples, d.effective_samples, d.spikes_excluded
    );
    for (k, v) in &d.baseline_parameters {
        let s = d
            .baseline_uncertainties
            .get(k)
            .map_or(String::new(), |s| format!(" ± {s:.2e}"));
        let _ = writeln!(out, "  baseline {k} = {v:.4e}{s}");
    }
    for f in &d.flags {
        let _ = writeln!(out, "  note: {}", f.sentence());
    }
    for (k, v) in &d.parameters {
        let s = d
            .uncertainties
            .get(k)
            .map_or(String::new(), |s| format!(" ± {s:.2e}"));
        let interval = d.intervals_90.get(k).map_or(String::new(), |[lo, hi]| {
            format!(", 90 % [{lo:.4e}, {hi:.4e}]")
        });
        let _ = writeln!(out, "  {k} = {v:.4e}{s}{interval}");
    }
    for (k, v) in &d.instrument {
        let _ = writeln!(out, "  instrument {k} = {v:.4e}");
    }
    for (m, limit) in &d.detection_limits {
        let text = match limit.iter().next() {
            Some((p, v)) => format!("{p} = {v:.3e}"),
            None => "undetectable in this recording".into(),
        };
        let _ = writeln!(out, "  detection limit {m}: {text}");
    }
    for w in &d.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
    let _ = writeln!(
        out,
        "  rms before {:.4e}, after {:.4e}",
        d.rms_before, d.rms_after
    );
    if let Some(r) = &d.resimulation {
        let _ = writeln!(
            out,
            "  the scenario run again with {}: rms {:.4e}",
            r.law, r.rms
        );
    }
    let _ = writeln!(out, "  mismatch (calibrated baseline):");
    for w in d.mismatch.iter().take(6) {
        let _ = writeln!(
            out,
            "    {} along {} {:.4e}…{:.4e} [{}] z = {:.1}",
            w.channel, w.axis, w.start, w.end, w.phase, w.significance
        );
    }
    let _ = writeln!(out, "  candidates (criterion, lower is better):");
    for c in &d.candidates {
        let name = if c.mechanisms.is_empty() {
            "baseline".to_string()
        } else {
            c.mechanisms.join(" + ")
        };
        let _ = writeln!(
            out,
            "    {:<40} rms {:.4e}  criterion {:.1}",
            name, c.rms, c.criterion
        );
    }
    crate::out!("{out}");
}

/// Run `tribodem diagnose`.
pub fn diagnose(args: DiagnoseArgs) -> Result<ExitCode> {
    if !args.case.exists() {
        bail!("{}: no such case file", args.case.display());
    }
    if args.case.is_dir() {
        return batch(&args);
    }
    let d = match &args.simulation {
        Some(recording) => {
            crate::simulated::diagnose_against(&args.case, recording, args.body.as_deref())?
        }
        None => tribodem_diagnose::diagnose_file(&args.case).map_err(anyhow::Error::msg)?,
    };
    print(&d);
    if let Some(path) = &args.json {
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&d)?)?;
        crate::outln!("wrote {}", path.display());
    }
    if let Some(dir) = &args.report {
        tribodem_diagnose::report::write(&d, dir).with_context(|| dir.display().to_string())?;
        crate::outln!("wrote {}", dir.join("index.html").display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `tribodem diagnose DIR`: every case of a folder, a line each, then the summary.
fn batch(args: &DiagnoseArgs) -> Result<ExitCode> {
    use tribodem_diagnose::batch;
    if args.simulation.is_some() {
        bail!("--simulation compares one case with one run; give a case file, not a folder");
    }
    let cases = batch::case_files(&args.case)
        .with_context(|| format!("cannot list {}", args.case.display()))?;
    if cases.is_empty() {
        bail!(
            "{}: no case files (case.ron in it or below it, or .ron files in it)",
            args.case.display()
        );
    }
    eprintln!(
        "diagnosing {} case(s) of {}",
        cases.len(),
        args.case.display()
    );
    let result = batch::diagnose_all(&cases, |e| match (&e.diagnosis, &e.error) {
        (Some(d), _) => crate::outln!(
            "{:<40} {:<22} {:<36} {:.1} s",
            e.case.display(),
            d.experiment,
            batch::set_name(&d.mechanisms),
            e.seconds
        ),
        (None, error) => crate::outln!(
            "{:<40} failed: {}",
            e.case.display(),
            error.as_deref().unwrap_or("no diagnosis")
        ),
    });
    crate::outln!(
        "{} case(s): {} diagnosed, {} without a diagnosis",
        result.entries.len(),
        result.entries.len() - result.failed,
        result.failed
    );
    for (set, n) in &result.mechanism_counts {
        crate::outln!("  {n:>5}  {set}");
    }
    if let Some(path) = &args.json {
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&result)?)?;
        crate::outln!("wrote {}", path.display());
    }
    if let Some(dir) = &args.report {
        batch_report(&result, dir)?;
        crate::outln!("wrote {}", dir.join("index.html").display());
    }
    Ok(if result.failed > 0 {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    })
}

/// The batch report: a report per diagnosed case in a folder of its own, and `index.html`
/// with the summary table linking to them.
fn batch_report(result: &tribodem_diagnose::batch::Batch, dir: &std::path::Path) -> Result<()> {
    use crate::report::escape;
    use std::fmt::Write as _;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut rows = String::new();
    for (k, e) in result.entries.iter().enumerate() {
        let case = escape(&e.case.display().to_string());
        match &e.diagnosis {
            Some(d) => {
                let sub = format!("{k:04}-{}", crate::run::file_name_of(&d.case));
                let cell = match tribodem_diagnose::report::write(d, &dir.join(&sub)) {
                    Ok(()) => format!("<a href=\"{sub}/index.html\">{}</a>", escape(&d.case)),
                    Err(err) => format!(
                        "{} (report not written: {})",
                        escape(&d.case),
                        escape(&err.to_string())
                    ),
                };
                let parameters: Vec<String> = d
                    .parameters
                    .iter()
                    .map(|(k, v)| format!("{k} = {v:.4e}"))
                    .collect();
                let _ = writeln!(
                    rows,
                    "<tr><td>{cell}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td></tr>",
                    escape(&d.experiment),
                    escape(&tribodem_diagnose::batch::set_name(&d.mechanisms)),
                    escape(&parameters.join(", ")),
                    escape(&d.verdict),
                    e.seconds
                );
            }
            None => {
                let _ = writeln!(
                    rows,
                    "<tr><td>{case}</td><td></td><td>failed</td><td></td><td>{}</td><td>{:.1}</td></tr>",
                    escape(e.error.as_deref().unwrap_or("")),
                    e.seconds
                );
            }
        }
    }
    let mut counts = String::new();
    for (set, n) in &result.mechanism_counts {
        let _ = writeln!(counts, "<tr><td>{}</td><td>{n}</td></tr>", escape(set));
    }
    let html = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>tribodem diagnose: {} cases</title>\
         <style>body{{font-family:sans-serif}}td,th{{padding:2px 8px;border-bottom:1px solid #ddd;text-align:left}}</style></head><body>\
         <h1>{} cases, {} without a diagnosis</h1><h2>Mechanisms named</h2><table><tr><th>set</th><th>cases</th></tr>{counts}</table>\
         <h2>Cases</h2><table><tr><th>case</th><th>experiment</th><th>mechanisms</th><th>parameters (SI)</th><th>verdict</th><th>s</th></tr>{rows}</table></body></html>\n",
        result.entries.len(),
        result.entries.len(),
        result.failed
    );
    tribodem_io::write_atomic(dir.join("index.html"), html)?;
    Ok(())
}

/// Arguments of `tribodem diagnose-bench`.
#[derive(Args, Debug)]
pub struct DiagnoseBenchArgs {
    /// Number of synthetic cases (AFM, indentation and tribometer in turn).
    #[arg(long, default_value_t = 30)]
    pub count: usize,
    /// Seed of the suite.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Only the cases of one experiment: afm, indentation or tribometer (the suite's other
    /// cases are skipped, so the same seed gives the same cases).
    #[arg(long)]
    pub experiment: Option<String>,
    /// Also write each case (case.ron, recording.csv, truth.json) under this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the scores and the summary as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Run `tribodem diagnose-bench`: the confusion of true and reported mechanism sets, the
/// parameter errors, the false positives on controls, the coverage of the 90 % intervals
/// and the time per case, on generated cases.
pub fn bench(args: DiagnoseBenchArgs) -> Result<ExitCode> {
    use tribodem_diagnose::{bench, synth};
    if args.count == 0 {
        bail!("--count 0: give the number of cases to generate (at least 1)");
    }
    let kinds = ["afm", "indentation", "tribometer"];
    let only = match &args.experiment {
        None => None,
        Some(k) => Some(kinds.iter().position(|x| x == k).with_context(|| {
            format!("--experiment {k}: give one of afm, indentation, tribometer")
        })?),
    };
    let mut scores = Vec::new();
    for i in (0..)
        .filter(|i| only.is_none_or(|k| i % 3 == k))
        .take(args.count)
    {
        let case = synth::case(args.seed, i);
        if let Some(dir) = &args.out {
            synth::write(&case, &dir.join(&case.case.name))?;
        }
        let start = std::time::Instant::now();
        let d = tribodem_diagnose::diagnose(&case.case, &case.samples);
        let s = bench::score(&case, &d, start.elapsed().as_secs_f64());
        if let Some(why) = &d.refused {
            eprintln!("{}: no verdict: {why}", s.case);
        }
        crate::outln!(
            "{:<30} a={:.2} truth {:<38} found {:<38} {}{} ({:.1} s)",
            s.case,
            s.artefact_level,
            format!("{:?}", s.truth),
            format!("{:?}", s.found),
            if s.attributed { "ok" } else { "WRONG" },
            if s.parameters_ok {
                " params ok"
            } else if s.attributed && !s.truth.is_empty() {
                " params off"
            } else if !s.above_limit {
                " (below limit)"
            } else {
                ""
            },
            s.seconds
        );
        scores.push(s);
    }
    let summary = bench::summarise(&scores);
    print_summary("all", &summary);
    for kind in kinds {
        let of: Vec<_> = scores.iter().filter(|s| s.kind == kind).cloned().collect();
        if !of.is_empty() && only.is_none() {
            print_summary(kind, &bench::summarise(&of));
        }
    }
    crate::outln!("confusion (truth -> reported: cases):");
    for (truth, row) in &summary.confusion {
        let cells: Vec<String> = row.iter().map(|(f, n)| format!("{f}: {n}")).collect();
        crate::outln!("  {truth:<40} -> {}", cells.join(", "));
    }
    crate::outln!("parameter |relative error| where the set is right (median, 90th percentile):");
    for (name, [median, p90]) in &summary.parameter_errors {
        crate::outln!("  {name:<24} {median:.3}  {p90:.3}");
    }
    if let Some(path) = &args.json {
        let json = serde_json::json!({ "summary": summary, "scores": scores });
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&json)?)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn print_summary(label: &str, s: &tribodem_diagnose::bench::Summary) {
    crate::outln!(
        "{label:<12} {} cases: controls clean {}; exact set above the limit {}, parameters there {}; exact set at any strength {}; 90 % intervals cover {}; time per case median {:.1} s, max {:.1} s",
        s.cases,
        s.controls_clean,
        s.attributed_above_limit,
        s.parameters_above_limit,
        s.attributed_all,
        s.coverage_90,
        s.seconds[0],
        s.seconds[1]
    );
}
