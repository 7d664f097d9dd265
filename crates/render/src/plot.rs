//! Line plots as PNG: the same layout as `tribodem_io::svg::line_plot` (round ticks, one
//! line per series, a legend), drawn with tiny-skia and the pixel font.

use crate::font::draw_text;
use tiny_skia::{Color, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};
use tribodem_io::svg::{range, ticks, Series, COLOURS, MAX_POINTS};

const WIDTH: u32 = 900;
const HEIGHT: u32 = 560;
const LEFT: f32 = 110.0;
const RIGHT: f32 = 24.0;
const TOP: f32 = 44.0;
const BOTTOM: f32 = 70.0;

fn paint(rgb: [u8; 3]) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(rgb[0], rgb[1], rgb[2], 255));
    p.anti_alias = true;
    p
}

fn line(pixmap: &mut Pixmap, a: (f32, f32), b: (f32, f32), rgb: [u8; 3], width: f32) {
    let mut pb = PathBuilder::new();
    pb.move_to(a.0, a.1);
    pb.line_to(b.0, b.1);
    if let Some(path) = pb.finish() {
        let stroke = Stroke {
            width,
            ..Stroke::default()
        };
        pixmap.stroke_path(&path, &paint(rgb), &stroke, Transform::identity(), None);
    }
}

/// A PNG-ready line plot of `series` with a title and axis labels.
pub fn line_plot_png(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Option<Pixmap> {
    line_plot_png_shaded(title, x_label, y_label, series, &[])
}

/// A line plot with vertical bands shaded over the x ranges `bands` (located windows).
pub fn line_plot_png_shaded(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    bands: &[(f64, f64)],
) -> Option<Pixmap> {
    let mut pixmap = Pixmap::new(WIDTH, HEIGHT)?;
    pixmap.fill(Color::WHITE);
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = range(all().map(|p| p.0));
    let (y0, y1) = range(all().map(|p| p.1));
    let (pw, ph) = (WIDTH as f32 - LEFT - RIGHT, HEIGHT as f32 - TOP - BOTTOM);
    let sx = |x: f64| LEFT + ((x - x0) / (x1 - x0)) as f32 * pw;
    let sy = |y: f64| TOP + ph - ((y - y0) / (y1 - y0)) as f32 * ph;
    for &(a, b) in bands {
        let (pa, pb) = (sx(a.max(x0)), sx(b.min(x1)));
        if let Some(rect) = Rect::from_xywh(pa.min(pb), TOP, (pb - pa).abs().max(1.0), ph) {
            let mut shade = paint([255, 200, 120]);
            shade.set_color(Color::from_rgba8(255, 190, 100, 110));
            pixmap.fill_rect(rect, &shade, Transform::identity(), None);
        }
    }
    draw_text(&mut pixmap, title, LEFT, 14.0, 2.0, [20, 20, 20]);
    for x in ticks(x0, x1) {
        let px = sx(x);
        line(&mut pixmap, (px, TOP), (px, TOP + ph), [225, 225, 225], 1.0);
        draw_text(
            &mut pixmap,
            &format!("{x:.3e}"),
            px - 30.0,
            TOP + ph + 8.0,
            1.5,
            [40, 40, 40],
        );
    }
    for y in ticks(y0, y1) {
        let py = sy(y);
        line(
            &mut pixmap,
            (LEFT, py),
            (LEFT + pw, py),
            [225, 225, 225],
            1.0,
        );
        draw_text(
            &mut pixmap,
            &format!("{y:.3e}"),
            6.0,
            py - 4.0,
            1.5,
            [40, 40, 40],
        );
    }
    if let Some(frame) = Rect::from_xywh(LEFT, TOP, pw, ph) {
        let border = PathBuilder::from_rect(frame);
        pixmap.stroke_path(
            &border,
            &paint([50, 50, 50]),
            &Stroke::default(),
            Transform::identity(),
            None,
        );
    }
    draw_text(
        &mut pixmap,
        x_label,
        LEFT + 0.35 * pw,
        HEIGHT as f32 - 28.0,
        2.0,
        [20, 20, 20],
    );
    draw_text(&mut pixmap, y_label, LEFT, TOP - 16.0, 1.5, [20, 20, 20]);
    for (k, s) in series.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let stride = (s.points.len() / MAX_POINTS).max(1);
        let mut pb = PathBuilder::new();
        let mut started = false;
        for p in s
            .points
            .iter()
            .step_by(stride)
            .filter(|p| p.0.is_finite() && p.1.is_finite())
        {
            let (px, py) = (sx(p.0), sy(p.1));
            if started {
                pb.line_to(px, py);
            } else {
                pb.move_to(px, py);
                started = true;
            }
        }
        if let Some(path) = pb.finish() {
            let stroke = Stroke {
                width: 1.5,
                ..Stroke::default()
            };
            pixmap.stroke_path(&path, &paint(colour), &stroke, Transform::identity(), None);
        }
        let ly = TOP + 14.0 + 16.0 * k as f32;
        line(
            &mut pixmap,
            (LEFT + 10.0, ly),
            (LEFT + 30.0, ly),
            colour,
            3.0,
        );
        draw_text(
            &mut pixmap,
            s.name,
            LEFT + 36.0,
            ly - 5.0,
            1.5,
            [20, 20, 20],
        );
    }
    Some(pixmap)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_has_its_series_colours() {
        let a: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, (i as f64).sin())).collect();
        let p = line_plot_png(
            "t",
            "x",
            "y",
            &[Series {
                name: "sin",
                points: &a,
            }],
        )
        .unwrap();
        let c = COLOURS[0];
        let found = p
            .pixels()
            .iter()
            .any(|px| (px.red(), px.green(), px.blue()) == (c[0], c[1], c[2]));
        assert!(found, "the series is drawn");
    }
}
