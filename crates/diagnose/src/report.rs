//! The diagnosis report a person reads: `index.html` with the verdict, the located windows,
//! the candidate ranking and PNG plots (recording, calibrated baseline and fitted model
//! overlaid; residuals before and after with the located windows shaded).

use crate::diagnosis::Diagnosis;
use std::fmt::Write;
use std::path::Path;
use tribodem_io::svg::Series;
use tribodem_render::plot::line_plot_png_shaded;

fn save(
    dir: &Path,
    name: &str,
    title: &str,
    axes: (&str, &str),
    series: &[Series],
    bands: &[(f64, f64)],
) -> std::io::Result<()> {
    let pixmap = line_plot_png_shaded(title, axes.0, axes.1, series, bands)
        .ok_or_else(|| std::io::Error::other("plot could not be drawn"))?;
    pixmap
        .save_png(dir.join(name))
        .map_err(std::io::Error::other)
}

/// The samples to plot: all for a force curve, the first two cycles of a friction test.
fn plotted_range(d: &Diagnosis) -> std::ops::Range<usize> {
    let n = d.curves.time.len();
    if d.experiment != "ReciprocatingFriction" || n < 2 {
        return 0..n;
    }
    let t = &d.curves.time;
    let cycles = d.curves.cycle_time * 2.0;
    let end = t.iter().position(|x| *x > t[0] + cycles).unwrap_or(n);
    0..end
}

fn plots(d: &Diagnosis, dir: &Path) -> std::io::Result<()> {
    let c = &d.curves;
    let range = plotted_range(d);
    let by_axis = d.experiment != "ReciprocatingFriction";
    let x: &[f64] = if by_axis { &c.axis } else { &c.time };
    let pts = |y: &[f64]| -> Vec<(f64, f64)> { range.clone().map(|i| (x[i], y[i])).collect() };
    let (obs, base, fit) = (pts(&c.observed), pts(&c.baseline), pts(&c.fitted));
    let x_label = if by_axis { d.axis.as_str() } else { "time_s" };
    save(
        dir,
        "overlay.png",
        "RECORDING, CALIBRATED BASELINE, FITTED MODEL",
        (x_label, &d.channel),
        &[
            Series {
                name: "recording",
                points: &obs,
            },
            Series {
                name: "baseline",
                points: &base,
            },
            Series {
                name: "fitted",
                points: &fit,
            },
        ],
        &[],
    )?;
    let before: Vec<(f64, f64)> = c
        .time
        .iter()
        .enumerate()
        .map(|(i, t)| (*t, c.observed[i] - c.baseline[i]))
        .collect();
    let after: Vec<(f64, f64)> = c
        .time
        .iter()
        .enumerate()
        .map(|(i, t)| (*t, c.observed[i] - c.fitted[i]))
        .collect();
    let bands: Vec<(f64, f64)> = d
        .mismatch
        .iter()
        .filter(|w| d.experiment != "ReciprocatingFriction" || w.axis == "time_s")
        .map(|w| w.time)
        .collect();
    save(
        dir,
        "residuals.png",
        "RESIDUALS: BASELINE, FITTED (LOCATED WINDOWS SHADED)",
        ("time_s", &d.channel),
        &[
            Series {
                name: "baseline",
                points: &before,
            },
            Series {
                name: "fitted",
                points: &after,
            },
        ],
        &bands,
    )?;
    Ok(())
}

fn table(rows: &[Vec<String>], header: &[&str]) -> String {
    let mut s = String::from("<table><tr>");
    for h in header {
        let _ = write!(s, "<th>{h}</th>");
    }
    s.push_str("</tr>");
    for r in rows {
        s.push_str("<tr>");
        for cell in r {
            let _ = write!(s, "<td>{cell}</td>");
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>");
    s
}

/// Write `dir/index.html` and its plots.
pub fn write(d: &Diagnosis, dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    plots(d, dir)?;
    let c = &d.curves;
    let mut csv = format!("time_s,{},{},baseline,fitted\n", d.axis, d.channel);
    for i in 0..c.time.len() {
        let _ = writeln!(
            csv,
            "{:e},{:e},{:e},{:e},{:e}",
            c.time[i], c.axis[i], c.observed[i], c.baseline[i], c.fitted[i]
        );
    }
    tribodem_io::write_atomic(dir.join("curves.csv"), csv)?;
    let mut html = String::new();
    let _ = write!(
        html,
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>diagnosis: {name}</title>\
         <style>body{{font-family:sans-serif;max-width:980px;margin:2em auto}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #ccc;padding:3px 8px;text-align:left}}img{{max-width:100%}}</style></head><body>\
         <h1>Diagnosis of {name}</h1><p><b>Verdict:</b> {verdict}.</p>\
         <p>Experiment {exp}; channel <code>{ch}</code>; noise σ = {noise:.3e} with an integrated correlation time \
         of {tau:.1} samples ({neff:.0} effective samples); {spikes} spikes left out of the fit (kept in the data).</p>",
        name = d.case,
        verdict = d.verdict,
        exp = d.experiment,
        ch = d.channel,
        noise = d.noise,
        tau = d.noise_correlation_samples,
        neff = d.effective_samples,
        spikes = d.spikes_excluded
    );
    for f in &d.flags {
        let _ = write!(html, "<p><b>Note:</b> {}.</p>", f.sentence());
    }
    let params: Vec<Vec<String>> = d
        .parameters
        .iter()
        .map(|(k, v)| {
            vec![
                k.clone(),
                format!("{v:.4e}"),
                d.uncertainties
                    .get(k)
                    .map_or("–".into(), |s| format!("{s:.2e}")),
                d.intervals_90
                    .get(k)
                    .map_or("–".into(), |[lo, hi]| format!("{lo:.4e} … {hi:.4e}")),
            ]
        })
        .collect();
    let _ = write!(
        html,
        "<h2>Mechanisms: {}</h2>",
        if d.mechanisms.is_empty() {
            "none".into()
        } else {
            d.mechanisms.join(", ")
        }
    );
    html.push_str(&table(
        &params,
        &["parameter (SI)", "value", "± 1σ", "90 % interval"],
    ));
    let limits: Vec<Vec<String>> = d
        .detection_limits
        .iter()
        .map(|(m, limit)| match limit.iter().next() {
            Some((p, v)) => vec![m.clone(), p.clone(), format!("{v:.3e}")],
            None => vec![m.clone(), "–".into(), "undetectable here".into()],
        })
        .collect();
    html.push_str("<h2>Detection limits (the smallest effect this recording resolves)</h2>");
    html.push_str(&table(&limits, &["mechanism", "parameter", "limit (SI)"]));
    let _ = write!(
        html,
        "<p>Residual RMS: calibrated baseline {:.4e}, final model {:.4e}.</p>",
        d.rms_before, d.rms_after
    );
    if let Some(r) = &d.resimulation {
        let _ = write!(
            html,
            "<p>The simulation's scenario run again with the mechanism as its contact law              (<code>--law {}</code>), calibrated like the baseline: residual RMS {:.4e}.</p>",
            r.law, r.rms
        );
    }
    html.push_str("<h2>Calibrated baseline and instrument</h2>");
    let base: Vec<Vec<String>> = d
        .baseline_parameters
        .iter()
        .chain(&d.instrument)
        .map(|(k, v)| {
            let sigma = d
                .baseline_uncertainties
                .get(k)
                .map_or(String::new(), |s| format!("{s:.2e}"));
            vec![k.clone(), format!("{v:.4e}"), sigma]
        })
        .collect();
    html.push_str(&table(&base, &["parameter", "value (SI)", "1σ"]));
    html.push_str("<h2>Plots</h2><img src=\"overlay.png\" alt=\"overlay\"><img src=\"residuals.png\" alt=\"residuals\">");
    html.push_str("<h2>Where the calibrated baseline misses</h2>");
    let windows: Vec<Vec<String>> = d
        .mismatch
        .iter()
        .map(|w| {
            vec![
                w.channel.clone(),
                w.axis.clone(),
                format!("{:.4e}", w.start),
                format!("{:.4e}", w.end),
                w.phase.clone(),
                format!("{:.1}", w.significance),
            ]
        })
        .collect();
    html.push_str(&table(
        &windows,
        &[
            "channel",
            "axis",
            "start",
            "end",
            "phase",
            "significance (z)",
        ],
    ));
    html.push_str(
        "<h2>Candidates (information criterion on the effective sample size; lower is better)</h2>",
    );
    let cands: Vec<Vec<String>> = d
        .candidates
        .iter()
        .map(|c| {
            let p: Vec<String> = c
                .parameters
                .iter()
                .map(|(k, v)| format!("{k} = {v:.3e}"))
                .collect();
            vec![
                if c.mechanisms.is_empty() {
                    "baseline".into()
                } else {
                    c.mechanisms.join(" + ")
                },
                format!("{:.4e}", c.rms),
                format!("{:.1}", c.criterion),
                p.join(", "),
            ]
        })
        .collect();
    html.push_str(&table(
        &cands,
        &["mechanisms", "rms", "criterion", "parameters"],
    ));
    html.push_str("<p>The curves behind the plots: <a href=\"curves.csv\">curves.csv</a>.</p></body></html>\n");
    tribodem_io::write_atomic(dir.join("index.html"), html)
}
