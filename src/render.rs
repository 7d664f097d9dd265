//! `tribodem render` (particle frames as PNG, an animation as GIF) and `tribodem plot`
//! (recorded channels as SVG line plots).

use crate::inspect::{beside, open};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tribodem_io::{ParticleFrame, Recording};
use tribodem_render::recording::{
    at, body_rows, cracks, debris, field, force_chains, groups, transferred, view_of,
};
use tribodem_render::{Colouring, Disc, Scene, Segment};

/// What the discs are coloured by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColourBy {
    /// Material index (categories).
    Material,
    /// Speed |v| (m/s).
    Velocity,
    /// Distance from the position in the first frame (m).
    Displacement,
    /// Magnitude of the total force |F| (N).
    Force,
    /// Angular velocity ω (rad/s).
    Spin,
    /// Group (the column of a columnar coating; categories).
    Group,
}

/// Arguments of `tribodem render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The recording (.mcap).
    pub file: PathBuf,
    /// Output folder (default: FILE without extension, plus `-frames`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Render the frame at this step (the last frame at or before it).
    #[arg(long, conflicts_with = "every")]
    pub step: Option<u64>,
    /// Render every K-th recorded frame (default: only the last frame).
    #[arg(long)]
    pub every: Option<usize>,
    /// Colour the discs by this.
    #[arg(long, value_enum, default_value_t = ColourBy::Material)]
    pub color: ColourBy,
    /// Draw the broken bonds so far as short segments (tension red, shear blue).
    #[arg(long)]
    pub cracks: bool,
    /// Outline the debris: bonded particles no longer in the largest bonded cluster.
    #[arg(long)]
    pub debris: bool,
    /// Outline the particles an `indentation` measurement found transferred to the bead.
    #[arg(long)]
    pub transferred: bool,
    /// Draw the pair forces (contacts and bonds) as lines between centres, width ∝ force.
    #[arg(long)]
    pub force_chains: bool,
    /// Also assemble the rendered frames into `animation.gif`.
    #[arg(long)]
    pub gif: bool,
    /// Picture width (px).
    #[arg(long, default_value_t = 900)]
    pub width: u32,
}

/// Arguments of `tribodem plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// The recording (.mcap).
    pub file: PathBuf,
    /// Channels to plot, as `TOPIC:FIELD` (e.g. `/bodies/indenter:fy`, `/scalars:kinetic_energy`).
    #[arg(required = true)]
    pub channels: Vec<String>,
    /// Abscissa: `TOPIC:FIELD` of the same topic as the channels, or `time` (default).
    #[arg(long, default_value = "time")]
    pub x: String,
    /// More recordings whose same channels are drawn on the same plot.
    #[arg(long)]
    pub overlay: Vec<PathBuf>,
    /// Output file, `.svg` or `.png` (default: FILE without extension, plus `-plot.svg`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The particle frames that decode; each one that does not is named in a warning.
fn frames(rec: &Recording) -> Vec<ParticleFrame> {
    rec.topic("/particles")
        .filter_map(|m| match ParticleFrame::from_json(&m.data) {
            Ok(f) => Some(f),
            Err(e) => {
                eprintln!(
                    "warning: the particle frame at t = {:.6e} s does not decode and is left out: {e}",
                    m.log_time as f64 * 1e-9
                );
                None
            }
        })
        .collect()
}

/// Warn about particles whose recorded position is not finite (a blown-up run): they are
/// left out of the picture.
fn warn_non_finite(f: &ParticleFrame) {
    let bad = f
        .rows
        .iter()
        .filter(|r| !(r[1].is_finite() && r[2].is_finite() && r[4].is_finite()))
        .count();
    if bad > 0 {
        eprintln!(
            "warning: step {}: {bad} particle(s) with a non-finite position or radius are not drawn",
            f.step
        );
    }
}

/// Wall segments in the view at time t, from the embedded scenario and the wall channels.
fn walls(rec: &Recording, t: f64, view: ((f64, f64), (f64, f64))) -> Vec<Segment> {
    let Some(s) = rec
        .metadata
        .get("scenario")
        .and_then(|text| tribodem_scenarios::parse(text, "recording").ok())
    else {
        return Vec::new();
    };
    let ((x0, y0), (x1, y1)) = view;
    let reach = (x1 - x0).hypot(y1 - y0);
    let mut out = Vec::new();
    for w in &s.walls {
        let topic = format!("/walls/{}", w.name);
        let d = glam::DVec2::new(
            at(&field(rec, &topic, "dx"), t).unwrap_or(0.0),
            at(&field(rec, &topic, "dy"), t).unwrap_or(0.0),
        );
        let (a, b) = match w.shape.translated(d) {
            tribodem_core::WallShape::HalfPlane { point, normal } => {
                let along = glam::DVec2::new(-normal.y, normal.x) * reach;
                (point - along, point + along)
            }
            tribodem_core::WallShape::Segment { start, end } => (start, end),
        };
        out.push(Segment {
            a: (a.x, a.y),
            b: (b.x, b.y),
            colour: [40, 40, 40],
            width: 3.0,
        });
    }
    out
}

fn value(row: &[f64; 13], first: Option<&[f64; 13]>, by: ColourBy, group: Option<f64>) -> f64 {
    match by {
        ColourBy::Group => group.unwrap_or(0.0),
        ColourBy::Material => row[12],
        ColourBy::Velocity => row[5].hypot(row[6]),
        ColourBy::Force => row[9].hypot(row[10]),
        ColourBy::Spin => row[8],
        ColourBy::Displacement => first.map_or(0.0, |f| (row[1] - f[1]).hypot(row[2] - f[2])),
    }
}

fn scene(
    rec: &Recording,
    frame: &ParticleFrame,
    first: &ParticleFrame,
    view: ((f64, f64), (f64, f64)),
    args: &RenderArgs,
    range: (f64, f64),
) -> Scene {
    let bodies = body_rows(rec, frame);
    let mut detached = if args.debris {
        debris(rec, frame.time, frame.rows.len())
    } else {
        vec![false; frame.rows.len()]
    };
    if args.transferred {
        for (d, t) in detached.iter_mut().zip(transferred(rec, frame.rows.len())) {
            *d |= t;
        }
    }
    let group = groups(rec);
    let discs = frame
        .rows
        .iter()
        .enumerate()
        .map(|(k, r)| Disc {
            x: r[1],
            y: r[2],
            radius: r[4],
            value: value(r, first.rows.get(k), args.color, group.get(k).copied()),
            highlight: bodies.contains(&k) || detached[k],
        })
        .collect();
    let mean_d =
        2.0 * frame.rows.iter().map(|r| r[4]).sum::<f64>() / frame.rows.len().max(1) as f64;
    let mut segments = walls(rec, frame.time, view);
    if args.force_chains {
        segments.extend(force_chains(rec, frame));
    }
    if args.cracks {
        segments.extend(cracks(rec, frame.time, mean_d));
    }
    let colouring = match args.color {
        ColourBy::Material | ColourBy::Group => Colouring::Categories,
        by => Colouring::Field {
            low: range.0,
            high: range.1,
            label: match by {
                ColourBy::Velocity => "|v| (m/s)",
                ColourBy::Displacement => "|u| (m)",
                ColourBy::Force => "|F| (N)",
                ColourBy::Spin => "omega (rad/s)",
                ColourBy::Material | ColourBy::Group => "",
            }
            .into(),
        },
    };
    Scene {
        discs,
        segments,
        view,
        colouring,
        time: frame.time,
    }
}

/// Most memory the pictures of one GIF may take before it is encoded (bytes).
const GIF_MEMORY: f64 = 4.0 * 1073741824.0;

pub fn render(args: RenderArgs) -> Result<ExitCode> {
    let rec = open(&args.file)?;
    let all = frames(&rec);
    let (Some(first), Some(last)) = (all.first(), all.last()) else {
        bail!(
            "{}: no particle frames (/particles) to render",
            args.file.display()
        );
    };
    let chosen: Vec<&ParticleFrame> = match (args.step, args.every) {
        (Some(step), _) => {
            let f = all
                .iter()
                .take_while(|f| f.step <= step)
                .last()
                .with_context(|| {
                    format!(
                        "no frame at or before step {step}; the first is at step {}",
                        first.step
                    )
                })?;
            vec![f]
        }
        (None, Some(0)) => bail!("--every 0: give a frame interval of at least 1"),
        (None, Some(k)) => all.iter().step_by(k).collect(),
        (None, None) => vec![last],
    };
    let view = view_of(first);
    // one colour scale for every picture, so an animation does not flicker
    let group = groups(&rec);
    let values = chosen.iter().flat_map(|f| {
        f.rows
            .iter()
            .enumerate()
            .map(|(k, r)| value(r, first.rows.get(k), args.color, group.get(k).copied()))
    });
    let range = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let range = if range.1 > range.0 {
        range
    } else {
        (range.0, range.0 + 1.0)
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| beside(&args.file, "-frames"));
    let probe = scene(&rec, first, first, view, &args, range);
    let (w, h) =
        tribodem_render::checked_picture_size(&probe, args.width).map_err(anyhow::Error::msg)?;
    let gif_bytes = chosen.len() as f64 * f64::from(w) * f64::from(h) * 4.0;
    if args.gif && gif_bytes > GIF_MEMORY {
        bail!(
            "--gif of {} frames of {w} × {h} px needs {:.1} GiB of pictures in memory, above {:.0} GiB; use --every or a smaller --width",
            chosen.len(),
            gif_bytes / 1073741824.0,
            GIF_MEMORY / 1073741824.0
        );
    }
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let start = std::time::Instant::now();
    let mut pictures = Vec::new();
    for f in &chosen {
        warn_non_finite(f);
        let s = scene(&rec, f, first, view, &args, range);
        let pixmap = tribodem_render::render(&s, args.width)
            .with_context(|| format!("step {}: the picture could not be drawn", f.step))?;
        let path = out.join(format!("frame-{:09}.png", f.step));
        tribodem_io::write_atomic(
            &path,
            tribodem_render::png(&pixmap).map_err(anyhow::Error::msg)?,
        )?;
        crate::outln!(
            "{} (step {}, t = {:.6e} s, {} particles)",
            path.display(),
            f.step,
            f.time,
            f.rows.len()
        );
        if args.gif {
            pictures.push(pixmap);
        }
    }
    if args.gif {
        let path = out.join("animation.gif");
        tribodem_io::write_atomic(
            &path,
            tribodem_render::gif(&pictures, 8).map_err(anyhow::Error::msg)?,
        )?;
        crate::outln!("{}", path.display());
    }
    eprintln!(
        "rendered {} frame(s) in {:.2} s",
        chosen.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

fn parse_channel(spec: &str) -> Result<(&str, &str)> {
    spec.rsplit_once(':')
        .filter(|(t, f)| t.starts_with('/') && !f.is_empty())
        .with_context(|| {
            format!("`{spec}`: give a channel as TOPIC:FIELD, e.g. /scalars:kinetic_energy")
        })
}

pub fn plot(args: PlotArgs) -> Result<ExitCode> {
    let mut recordings = vec![(args.file.clone(), open(&args.file)?)];
    for p in &args.overlay {
        recordings.push((p.clone(), open(p)?));
    }
    let mut series: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for spec in &args.channels {
        let (topic, name) = parse_channel(spec)?;
        for (path, rec) in &recordings {
            if !rec.channels.contains_key(topic) {
                let known: Vec<&String> = rec.channels.keys().collect();
                bail!("{}: no channel {topic}; it has {known:?}", path.display());
            }
            let y = field(rec, topic, name);
            if y.is_empty() {
                bail!(
                    "{}: channel {topic} has no numeric field `{name}`",
                    path.display()
                );
            }
            let points = if args.x == "time" {
                y
            } else {
                let (xt, xf) = parse_channel(&args.x)?;
                if xt != topic {
                    bail!("--x {}: must be `time` or a field of {topic}", args.x);
                }
                let x = field(rec, xt, xf);
                x.iter().zip(&y).map(|(a, b)| (a.1, b.1)).collect()
            };
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
            let label = if recordings.len() > 1 {
                format!("{spec} ({stem})")
            } else {
                spec.clone()
            };
            series.insert(label, points);
        }
    }
    let list: Vec<tribodem_io::svg::Series> = series
        .iter()
        .map(|(name, points)| tribodem_io::svg::Series { name, points })
        .collect();
    let x_label = if args.x == "time" {
        "time (s)".to_owned()
    } else {
        args.x.clone()
    };
    let title = args
        .file
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or("")
        .to_owned();
    let svg = tribodem_io::svg::line_plot(&title, &x_label, &args.channels.join(", "), &list);
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| beside(&args.file, "-plot.svg"));
    match out.extension().and_then(|e| e.to_str()) {
        Some("svg") => tribodem_io::write_atomic(&out, svg)?,
        Some("png") => {
            let y_label = args.channels.join(", ");
            let pixmap = tribodem_render::plot::line_plot_png(&title, &x_label, &y_label, &list)
                .context("cannot make the picture")?;
            tribodem_io::write_atomic(
                &out,
                tribodem_render::png(&pixmap).map_err(anyhow::Error::msg)?,
            )?
        }
        _ => bail!("--out {}: give a .svg or .png file", out.display()),
    }
    crate::outln!("plot: {}", out.display());
    Ok(ExitCode::SUCCESS)
}

/// The first and last frames, coloured by material, with cracks, debris and force chains
/// when the recording has them, written into `dir` for a report: (file, caption).
pub(crate) fn report_frames(rec: &Recording, dir: &Path) -> Result<Vec<(String, String)>> {
    let all = frames(rec);
    let (Some(first), Some(last)) = (all.first(), all.last()) else {
        return Ok(Vec::new());
    };
    let bonded = rec
        .channels
        .contains_key(tribodem_io::channels::BondList::TOPIC);
    let args = RenderArgs {
        file: PathBuf::new(),
        out: None,
        step: None,
        every: None,
        color: ColourBy::Material,
        cracks: bonded,
        debris: bonded,
        transferred: false,
        force_chains: false,
        gif: false,
        width: 900,
    };
    let view = view_of(first);
    let mut out = Vec::new();
    for (name, f) in [("first", first), ("last", last)] {
        let s = scene(rec, f, first, view, &args, (0.0, 1.0));
        tribodem_render::checked_picture_size(&s, args.width).map_err(anyhow::Error::msg)?;
        let pixmap = tribodem_render::render(&s, args.width)
            .with_context(|| format!("step {}: the picture could not be drawn", f.step))?;
        let file = format!("frame-{name}.png");
        tribodem_io::write_atomic(
            dir.join(&file),
            tribodem_render::png(&pixmap).map_err(anyhow::Error::msg)?,
        )?;
        out.push((
            file,
            format!(
                "step {}, t = {:.6e} s, coloured by material",
                f.step, f.time
            ),
        ));
    }
    Ok(out)
}
