//! Pictures of particle states: discs drawn to scale and coloured by a field or a category,
//! line segments (walls, cracks), a scale bar in physical units, a colour bar and the time,
//! as PNG images and GIF animations. Pure Rust (tiny-skia, gif), no system libraries; the
//! text is a built-in pixel font, so no fonts are needed either.
//!
//! A [`Scene`] is plain data in SI units; [`render`] turns it into a pixmap.

mod font;
pub mod plot;
pub mod recording;

use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// A disc (m), with its colour value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Radius (m).
    pub radius: f64,
    /// The value it is coloured by (a category index for [`Colouring::Categories`]).
    pub value: f64,
    /// Drawn with a dark outline (debris, a rigid body).
    pub highlight: bool,
}

/// A line segment (m) in a colour, `width` pixels wide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// One end (m).
    pub a: (f64, f64),
    /// Other end (m).
    pub b: (f64, f64),
    /// RGB colour.
    pub colour: [u8; 3],
    /// Width (px).
    pub width: f32,
}

/// How disc values map to colours.
#[derive(Clone, Debug, PartialEq)]
pub enum Colouring {
    /// `value` is a category index (material, layer): a fixed palette, no colour bar.
    Categories,
    /// A continuous field from `low` to `high` (values outside are clamped), with its label
    /// (name and unit) on the colour bar.
    Field {
        /// Value at the bottom of the scale.
        low: f64,
        /// Value at the top of the scale.
        high: f64,
        /// Label, e.g. `|v| (m/s)`.
        label: String,
    },
}

/// Everything one picture shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The discs.
    pub discs: Vec<Disc>,
    /// Segments drawn over the discs (walls, cracks, force chains).
    pub segments: Vec<Segment>,
    /// The part of the plane shown: (x_min, y_min), (x_max, y_max) (m).
    pub view: ((f64, f64), (f64, f64)),
    /// Colouring of the discs.
    pub colouring: Colouring,
    /// Simulated time (s), printed in the corner.
    pub time: f64,
}

/// The palette of categories.
pub const CATEGORY_COLOURS: [[u8; 3]; 8] = [
    [78, 121, 167],
    [242, 142, 43],
    [225, 87, 89],
    [118, 183, 178],
    [89, 161, 79],
    [237, 201, 72],
    [176, 122, 161],
    [156, 117, 95],
];

/// A perceptually ordered map (viridis at five stops, linearly interpolated), t in [0, 1].
pub fn field_colour(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let c = |i: usize| (STOPS[k][i] + (STOPS[k + 1][i] - STOPS[k][i]) * f).round() as u8;
    [c(0), c(1), c(2)]
}

fn paint(rgb: [u8; 3]) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(rgb[0], rgb[1], rgb[2], 255));
    p.anti_alias = true;
    p
}

/// Margins around the plot area (px): room for the scale bar, the colour bar and the time.
const MARGIN: f32 = 16.0;
const BAR_WIDTH: f32 = 110.0;
const FOOTER: f32 = 44.0;

/// Pixel size of the picture of `scene` `width` pixels wide (the height follows the view).
pub fn picture_size(scene: &Scene, width: u32) -> (u32, u32) {
    let ((x0, y0), (x1, y1)) = scene.view;
    let plot_w = width as f32 - 2.0 * MARGIN - BAR_WIDTH;
    let aspect = ((y1 - y0) / (x1 - x0)) as f32;
    let height = (plot_w * aspect + 2.0 * MARGIN + FOOTER).ceil().max(120.0);
    (width, height as u32)
}

/// Narrowest picture (px): the margins, the colour bar and a plot area.
pub const MIN_WIDTH: u32 = 2 * MARGIN as u32 + BAR_WIDTH as u32 + 64;

/// Largest picture side (px); 16,384² RGBA pixels are 1 GiB.
pub const MAX_SIDE: u32 = 16_384;

/// The picture size of a scene `width` pixels wide, or why it cannot be made: too narrow
/// for the plot beside the colour bar, taller or wider than [`MAX_SIDE`], or a view that is
/// not a finite box.
pub fn checked_picture_size(scene: &Scene, width: u32) -> Result<(u32, u32), String> {
    if width < MIN_WIDTH {
        return Err(format!(
            "--width {width}: too narrow; the margins and the colour bar need at least {MIN_WIDTH} px"
        ));
    }
    if width > MAX_SIDE {
        return Err(format!(
            "--width {width}: too wide; at most {MAX_SIDE} px per side"
        ));
    }
    let ((x0, y0), (x1, y1)) = scene.view;
    if !(x0.is_finite()
        && y0.is_finite()
        && x1.is_finite()
        && y1.is_finite()
        && x1 > x0
        && y1 >= y0)
    {
        return Err(format!(
            "the particles span no finite box (view ({x0}, {y0})–({x1}, {y1})): non-finite positions?"
        ));
    }
    let (w, h) = picture_size(scene, width);
    if h > MAX_SIDE {
        return Err(format!(
            "a {w} px wide picture of this {:.3e} × {:.3e} m view would be {h} px tall, above {MAX_SIDE} px; use a smaller --width",
            x1 - x0,
            y1 - y0
        ));
    }
    Ok((w, h))
}

/// Render a scene `width` pixels wide.
pub fn render(scene: &Scene, width: u32) -> Option<Pixmap> {
    let (w, h) = picture_size(scene, width);
    let mut pixmap = Pixmap::new(w, h)?;
    pixmap.fill(Color::WHITE);
    let ((x0, y0), (x1, y1)) = scene.view;
    let plot_w = w as f32 - 2.0 * MARGIN - BAR_WIDTH;
    let scale = plot_w as f64 / (x1 - x0); // px per m
    let plot_h = ((y1 - y0) * scale) as f32;
    let to_px = |x: f64, y: f64| {
        (
            MARGIN + ((x - x0) * scale) as f32,
            MARGIN + plot_h - ((y - y0) * scale) as f32,
        )
    };
    let frame = Rect::from_xywh(MARGIN, MARGIN, plot_w, plot_h)?;
    pixmap.fill_rect(frame, &paint([248, 248, 248]), Transform::identity(), None);
    for d in &scene.discs {
        let colour = match &scene.colouring {
            Colouring::Categories => {
                CATEGORY_COLOURS[(d.value.max(0.0) as usize) % CATEGORY_COLOURS.len()]
            }
            Colouring::Field { low, high, .. } => {
                field_colour((d.value - low) / (high - low).max(f64::MIN_POSITIVE))
            }
        };
        let (cx, cy) = to_px(d.x, d.y);
        let r = ((d.radius * scale) as f32).max(0.5);
        let Some(circle) = PathBuilder::from_circle(cx, cy, r) else {
            continue;
        };
        pixmap.fill_path(
            &circle,
            &paint(colour),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
        if d.highlight {
            let stroke = Stroke {
                width: (0.25 * r).clamp(0.5, 2.0),
                ..Stroke::default()
            };
            pixmap.stroke_path(
                &circle,
                &paint([20, 20, 20]),
                &stroke,
                Transform::identity(),
                None,
            );
        }
    }
    for s in &scene.segments {
        let (ax, ay) = to_px(s.a.0, s.a.1);
        let (bx, by) = to_px(s.b.0, s.b.1);
        let mut pb = PathBuilder::new();
        pb.move_to(ax, ay);
        pb.line_to(bx, by);
        if let Some(path) = pb.finish() {
            let stroke = Stroke {
                width: s.width,
                ..Stroke::default()
            };
            pixmap.stroke_path(
                &path,
                &paint(s.colour),
                &stroke,
                Transform::identity(),
                None,
            );
        }
    }
    // the frame and the labels are drawn over what sticks out of the view
    let mut clear = |r: Option<Rect>| {
        if let Some(r) = r {
            pixmap.fill_rect(r, &paint([255, 255, 255]), Transform::identity(), None);
        }
    };
    clear(Rect::from_xywh(0.0, 0.0, w as f32, MARGIN));
    clear(Rect::from_xywh(0.0, 0.0, MARGIN, h as f32));
    clear(Rect::from_xywh(MARGIN + plot_w, 0.0, w as f32, h as f32));
    clear(Rect::from_xywh(0.0, MARGIN + plot_h, w as f32, h as f32));
    let border = PathBuilder::from_rect(frame);
    pixmap.stroke_path(
        &border,
        &paint([60, 60, 60]),
        &Stroke::default(),
        Transform::identity(),
        None,
    );
    let footer_y = MARGIN + plot_h + 12.0;
    draw_scale_bar(&mut pixmap, MARGIN, footer_y, scale, plot_w);
    font::draw_text(
        &mut pixmap,
        &format!("t = {:.4e} s", scene.time),
        MARGIN + 0.5 * plot_w,
        footer_y,
        2.0,
        [30, 30, 30],
    );
    if let Colouring::Field { low, high, label } = &scene.colouring {
        draw_colour_bar(
            &mut pixmap,
            MARGIN + plot_w + 14.0,
            MARGIN,
            plot_h,
            *low,
            *high,
            label,
        );
    }
    Some(pixmap)
}

/// A round length (1, 2 or 5 × 10^k m) about a fifth of the plot width, with its label.
fn scale_length(scale: f64, plot_w: f32) -> (f64, String) {
    let target = 0.2 * plot_w as f64 / scale;
    let magnitude = 10f64.powf(target.log10().floor());
    let length = [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|l| *l <= target)
        .unwrap_or(magnitude);
    let label = if length >= 1.0 {
        format!("{length} m")
    } else if length >= 1e-3 {
        format!("{} mm", (length * 1e3 * 1e6).round() / 1e6)
    } else if length >= 1e-6 {
        format!("{} um", (length * 1e6 * 1e6).round() / 1e6)
    } else {
        format!("{} nm", (length * 1e9 * 1e6).round() / 1e6)
    };
    (length, label)
}

fn draw_scale_bar(pixmap: &mut Pixmap, x: f32, y: f32, scale: f64, plot_w: f32) {
    let (length, label) = scale_length(scale, plot_w);
    let px = (length * scale) as f32;
    if let Some(r) = Rect::from_xywh(x, y, px, 5.0) {
        pixmap.fill_rect(r, &paint([20, 20, 20]), Transform::identity(), None);
    }
    font::draw_text(pixmap, &label, x, y + 10.0, 2.0, [20, 20, 20]);
}

fn draw_colour_bar(
    pixmap: &mut Pixmap,
    x: f32,
    y: f32,
    height: f32,
    low: f64,
    high: f64,
    label: &str,
) {
    let steps = 64;
    let bar_h = height.max(40.0);
    for k in 0..steps {
        let t = k as f64 / (steps - 1) as f64;
        let y_k = y + bar_h * (1.0 - (k + 1) as f32 / steps as f32);
        if let Some(r) = Rect::from_xywh(x, y_k, 14.0, bar_h / steps as f32 + 0.5) {
            pixmap.fill_rect(r, &paint(field_colour(t)), Transform::identity(), None);
        }
    }
    font::draw_text(
        pixmap,
        &format!("{high:.3e}"),
        x + 18.0,
        y,
        1.0,
        [20, 20, 20],
    );
    font::draw_text(
        pixmap,
        &format!("{low:.3e}"),
        x + 18.0,
        y + bar_h - 7.0,
        1.0,
        [20, 20, 20],
    );
    font::draw_text(pixmap, label, x, y + bar_h + 6.0, 1.0, [20, 20, 20]);
}

/// PNG bytes of a pixmap.
pub fn png(pixmap: &Pixmap) -> Result<Vec<u8>, String> {
    pixmap.encode_png().map_err(|e| e.to_string())
}

/// A looping GIF of equally sized frames, `delay` hundredths of a second each.
pub fn gif(frames: &[Pixmap], delay: u16) -> Result<Vec<u8>, String> {
    let Some(first) = frames.first() else {
        return Err("no frames to animate".into());
    };
    let (w, h) = (first.width() as u16, first.height() as u16);
    let mut out = Vec::new();
    {
        let mut encoder = gif::Encoder::new(&mut out, w, h, &[]).map_err(|e| e.to_string())?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        for p in frames {
            if p.width() as u16 != w || p.height() as u16 != h {
                return Err("animation frames differ in size".into());
            }
            let mut rgba = p.data().to_vec();
            let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 10);
            frame.delay = delay;
            encoder.write_frame(&frame).map_err(|e| e.to_string())?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(n: usize) -> Scene {
        let side = (n as f64).sqrt().ceil() as usize;
        let discs = (0..n)
            .map(|k| Disc {
                x: (k % side) as f64 * 2e-3,
                y: (k / side) as f64 * 2e-3,
                radius: 1e-3,
                value: k as f64,
                highlight: k % 7 == 0,
            })
            .collect();
        let extent = side as f64 * 2e-3;
        Scene {
            discs,
            segments: vec![Segment {
                a: (0.0, 0.0),
                b: (extent, extent),
                colour: [200, 0, 0],
                width: 2.0,
            }],
            view: ((-1e-3, -1e-3), (extent, extent)),
            colouring: Colouring::Field {
                low: 0.0,
                high: n as f64,
                label: "id".into(),
            },
            time: 1.25e-3,
        }
    }

    #[test]
    fn a_disc_is_drawn_in_its_colour_at_its_place() {
        let s = Scene {
            discs: vec![Disc {
                x: 0.5,
                y: 0.5,
                radius: 0.25,
                value: 2.0,
                highlight: false,
            }],
            segments: vec![],
            view: ((0.0, 0.0), (1.0, 1.0)),
            colouring: Colouring::Categories,
            time: 0.0,
        };
        let p = render(&s, 400).unwrap();
        let plot_w = 400.0 - 2.0 * MARGIN - BAR_WIDTH;
        let (cx, cy) = (MARGIN + 0.5 * plot_w, MARGIN + 0.5 * plot_w);
        let px = p.pixel(cx as u32, cy as u32).unwrap();
        let c = CATEGORY_COLOURS[2];
        assert_eq!((px.red(), px.green(), px.blue()), (c[0], c[1], c[2]));
        let outside = p.pixel((MARGIN + 0.05 * plot_w) as u32, cy as u32).unwrap();
        assert_eq!(outside.red(), 248);
    }

    #[test]
    fn png_and_gif_encode() {
        let p = render(&scene(100), 300).unwrap();
        let bytes = png(&p).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let g = gif(&[p.clone(), p], 10).unwrap();
        assert_eq!(&g[..3], b"GIF");
    }

    #[test]
    fn scale_bar_is_a_round_length() {
        let (l, label) = scale_length(1e5, 500.0); // 500 px = 5 mm
        assert_eq!((l, label.as_str()), (1e-3, "1 mm"));
        let (l, label) = scale_length(1e8, 500.0); // 5 µm
        assert_eq!((l, label.as_str()), (1e-6, "1 um"));
    }
}
