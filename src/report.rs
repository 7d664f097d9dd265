//! `tribodem run … --report DIR`: a run report a person reads in a browser — the scenario,
//! the summary numbers, plots of the recorded channels, and renders of the first and last
//! frames — as `index.html` with its pictures beside it.

use anyhow::{Context, Result};
use std::fmt::Write;
use std::path::Path;
use tribodem_io::Recording;

pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// One plot of a report: file name, title, the channels (topic, field), the abscissa
/// (a field of the same topic; time when `None`).
struct PlotSpec {
    file: String,
    title: String,
    channels: Vec<(String, String)>,
    x: Option<(String, String)>,
}

/// The plots a report shows, for the channels the recording has.
fn plot_specs(rec: &Recording) -> Vec<PlotSpec> {
    let mut out = Vec::new();
    if rec.channels.contains_key("/scalars") {
        let fields = [
            "kinetic_energy",
            "elastic_energy",
            "external_work",
            "energy_balance",
        ];
        out.push(PlotSpec {
            file: "energy.svg".into(),
            title: "energies (J) against time".into(),
            channels: fields
                .iter()
                .map(|f| ("/scalars".into(), f.to_string()))
                .collect(),
            x: None,
        });
    }
    for topic in rec.channels.keys().filter(|t| t.starts_with("/bodies/")) {
        let name = topic.trim_start_matches("/bodies/");
        if name.starts_with("grip_") {
            continue;
        }
        out.push(PlotSpec {
            file: format!("body-{name}.svg"),
            title: format!("reaction on `{name}` (N) against time"),
            channels: vec![(topic.clone(), "fx".into()), (topic.clone(), "fy".into())],
            x: None,
        });
    }
    if rec.channels.contains_key("/bonds") {
        out.push(PlotSpec {
            file: "cracks.svg".into(),
            title: "broken bonds against time".into(),
            channels: vec![
                ("/bonds".into(), "cracks_tension".into()),
                ("/bonds".into(), "cracks_shear".into()),
            ],
            x: None,
        });
    }
    if rec.channels.contains_key("/wear/cycles") {
        out.push(PlotSpec {
            file: "cof.svg".into(),
            title: "coefficient of friction per cycle".into(),
            channels: vec![
                ("/wear/cycles".into(), "cof_force_ratio".into()),
                ("/wear/cycles".into(), "cof_energy".into()),
            ],
            x: Some(("/wear/cycles".into(), "cycle".into())),
        });
        out.push(PlotSpec {
            file: "cracks-per-cycle.svg".into(),
            title: "new and cumulative cracks per cycle".into(),
            channels: vec![
                ("/wear/cycles".into(), "new_cracks_tensile".into()),
                ("/wear/cycles".into(), "new_cracks_shear".into()),
                ("/wear/cycles".into(), "cracks".into()),
            ],
            x: Some(("/wear/cycles".into(), "cycle".into())),
        });
        out.push(PlotSpec {
            file: "bond-failure-energy.svg".into(),
            title: "cumulative bond-failure energy (J) per cycle".into(),
            channels: vec![("/wear/cycles".into(), "bond_failure_energy".into())],
            x: Some(("/wear/cycles".into(), "cycle".into())),
        });
    }
    out
}

fn plot(
    rec: &Recording,
    title: &str,
    channels: &[(String, String)],
    x: &Option<(String, String)>,
) -> String {
    let series: Vec<(String, Vec<(f64, f64)>)> = channels
        .iter()
        .map(|(topic, field)| {
            let y = tribodem_render::recording::field(rec, topic, field);
            let points = match x {
                None => y,
                Some((xt, xf)) => tribodem_render::recording::field(rec, xt, xf)
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| (a.1, b.1))
                    .collect(),
            };
            (format!("{topic}:{field}"), points)
        })
        .collect();
    let list: Vec<tribodem_io::svg::Series> = series
        .iter()
        .map(|(n, p)| tribodem_io::svg::Series { name: n, points: p })
        .collect();
    let x_label = x
        .as_ref()
        .map_or("time (s)".to_owned(), |(t, f)| format!("{t}:{f}"));
    tribodem_io::svg::line_plot(title, &x_label, "", &list)
}

/// Write the report of a finished run's recording `recording` into `dir`.
pub fn write_report(recording: &Path, summary: &crate::run::Summary, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let rec =
        tribodem_io::read(recording).with_context(|| format!("reading {}", recording.display()))?;
    let mut html = String::new();
    let _ = write!(
        html,
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>{0}</title>\
         <style>body{{font-family:sans-serif;max-width:980px;margin:2em auto}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 8px;text-align:right}}\
         img{{max-width:100%}}pre{{background:#f6f6f6;padding:1em;overflow:auto;max-height:30em}}</style>\
         </head><body><h1>{0}</h1><p>recording <code>{1}</code>, scenario <code>{2}</code></p>",
        escape(&summary.name),
        escape(&recording.display().to_string()),
        escape(&summary.scenario)
    );
    let _ = write!(html, "<h2>Summary</h2><table>");
    let rows: Vec<(&str, String)> = vec![
        ("completed", summary.completed.to_string()),
        ("steps", summary.steps.to_string()),
        ("simulated time (s)", format!("{:.6e}", summary.time)),
        ("particles", summary.particles.to_string()),
        ("time step (s)", format!("{:.3e}", summary.time_step)),
        (
            "critical time step (s)",
            format!("{:.3e}", summary.critical_time_step),
        ),
        ("wall time (s)", format!("{:.2}", summary.wall_seconds)),
        (
            "particle-steps/s",
            format!("{:.3e}", summary.particle_steps_per_second),
        ),
        (
            "energy balance error",
            format!("{:.2e}", summary.energy.balance_error),
        ),
        (
            "external work (J)",
            format!("{:.4e}", summary.energy.external_work),
        ),
    ];
    for (k, v) in rows {
        let _ = write!(html, "<tr><th>{k}</th><td>{}</td></tr>", escape(&v));
    }
    let _ = write!(html, "</table>");
    if let Some(d) = &summary.diagnosis {
        let _ = write!(html, "<p><b>The run stopped:</b> {}</p>", escape(d));
    }
    if let Some(cycles) = &summary.cycles {
        let _ = write!(
            html,
            "<h2>Wear cycles</h2><table><tr><th>cycle</th><th>COF (force)</th><th>COF (energy)</th>\
             <th>numerical / friction dissipation</th>\
             <th>new cracks T + S</th><th>cracks</th><th>wear depth (m)</th><th>debris</th></tr>"
        );
        for c in cycles {
            let flag = if c.numerical_flag { " (above 5 %)" } else { "" };
            let _ = write!(
                html,
                "<tr><td>{}</td><td>{:.3}</td><td>{:.3}</td><td>{:.2} %{flag}</td><td>{} + {}</td><td>{}</td><td>{:.3e}</td><td>{}</td></tr>",
                c.cycle,
                c.cof_force_ratio,
                c.cof_energy,
                100.0 * c.numerical_share,
                c.new_cracks_tensile,
                c.new_cracks_shear,
                c.cracks,
                c.wear_depth_max,
                c.debris_particles
            );
        }
        let _ = write!(html, "</table>");
    }
    let _ = write!(html, "<h2>Plots</h2>");
    for p in plot_specs(&rec) {
        tribodem_io::write_atomic(dir.join(&p.file), plot(&rec, &p.title, &p.channels, &p.x))?;
        let _ = write!(
            html,
            "<p><img src=\"{}\" alt=\"{}\"></p>",
            p.file,
            escape(&p.title)
        );
    }
    let _ = write!(html, "<h2>Frames</h2>");
    for (file, caption) in crate::render::report_frames(&rec, dir)? {
        let _ = write!(
            html,
            "<figure><img src=\"{file}\"><figcaption>{}</figcaption></figure>",
            escape(&caption)
        );
    }
    let scenario = rec.metadata.get("scenario").cloned().unwrap_or_default();
    let _ = writeln!(
        html,
        "<h2>Scenario</h2><pre>{}</pre></body></html>",
        escape(&scenario)
    );
    tribodem_io::write_atomic(dir.join("index.html"), html)?;
    Ok(())
}
