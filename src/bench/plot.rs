//! `bench.png`: interior RMSE against frame time, log-log, one chart per mesh, one curve per
//! shading mode and renderer (solid CPU, dashed GPU), the Pareto front marked. Drawn with
//! plotters into a pixel buffer, labelled with egui's own font (through plotters' ab_glyph
//! backend), then written as a PNG by png_file.

use std::sync::Once;

use anyhow::{Result, anyhow};
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use shading_core::image::Rgb8Image;
use shading_core::shading::ShadingMode;

use super::results::{MESHES, Row, pareto_front};
use crate::palette::mode_rgb;
use crate::png_file::{Embedded, encode_png};

const WIDTH: u32 = 1800;
const HEIGHT: u32 = 620;

fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // egui's default font is always valid; a failure would only leave the labels out.
        let _ = register_font(
            "sans-serif",
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}

/// The rows one chart shows: one mesh at the sweep's smallest resolution.
fn chart_rows<'a>(rows: &'a [Row], mesh: &str) -> Vec<&'a Row> {
    let size = rows.iter().map(|r| r.width).min().unwrap_or(256);
    rows.iter()
        .filter(|r| r.mesh == mesh && r.width == size && r.time_ms > 0.0 && r.rmse > 0.0)
        .collect()
}

fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo.is_finite() && hi > lo {
        lo / 1.3..hi * 1.3
    } else if lo.is_finite() && lo > 0.0 {
        // One value (or all equal): a range around it.
        lo / 2.0..lo * 2.0
    } else {
        0.1..10.0
    }
}

/// The 1-2-5 values inside `range`: the axis labels and grid lines of a log axis.
fn key_points(range: &std::ops::Range<f64>) -> Vec<f64> {
    let mut points = Vec::new();
    let mut decade = 10f64.powf(range.start.log10().floor());
    while decade <= range.end {
        for m in [1.0, 2.0, 5.0] {
            let v = m * decade;
            if range.contains(&v) {
                points.push(v);
            }
        }
        decade *= 10.0;
    }
    points
}

/// Draws the plot and returns it as PNG bytes.
pub fn draw(rows: &[Row], renderer_note: &str) -> Result<Vec<u8>> {
    register_fonts();
    let mut pixels = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area();
        let plot_error =
            |e: &dyn std::fmt::Debug| anyhow!("bench.png: cannot draw the plot: {e:?}");
        root.fill(&WHITE).map_err(|e| plot_error(&e))?;
        let (title, body) = root.split_vertically(44);
        title
            .draw_text(
                &format!(
                    "Interior RMSE against frame time (log-log). Solid: CPU rasterizer; dashed: {renderer_note}. Ringed: the Pareto front."
                ),
                &("sans-serif", 20).into_font().color(&BLACK),
                (16, 14),
            )
            .map_err(|e| plot_error(&e))?;
        for (area, (mesh, _)) in body.split_evenly((1, MESHES.len())).iter().zip(MESHES) {
            let shown = chart_rows(rows, mesh);
            if shown.is_empty() {
                continue;
            }
            let size = shown[0].width;
            let time_range = range(shown.iter().map(|r| r.time_ms));
            let error_range = range(shown.iter().map(|r| r.rmse));
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{mesh}, {size}x{size}"), ("sans-serif", 22))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d(
                    time_range
                        .clone()
                        .log_scale()
                        .with_key_points(key_points(&time_range)),
                    error_range
                        .clone()
                        .log_scale()
                        .with_key_points(key_points(&error_range)),
                )
                .map_err(|e| plot_error(&e))?;
            chart
                .configure_mesh()
                .x_desc("frame time (ms)")
                .y_desc("interior RMSE (8-bit codes)")
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 17))
                .draw()
                .map_err(|e| plot_error(&e))?;
            for mode in ShadingMode::RASTERIZED {
                let [r, g, b] = mode_rgb(mode);
                let color = RGBColor(r, g, b);
                for renderer in ["cpu", "gpu"] {
                    // In level order, coarse to fine.
                    let points: Vec<(f64, f64)> = shown
                        .iter()
                        .filter(|row| row.mode == mode && row.renderer == renderer)
                        .map(|row| (row.time_ms, row.rmse))
                        .collect();
                    if points.is_empty() {
                        continue;
                    }
                    let style = color.stroke_width(2);
                    let label = format!("{} ({renderer})", mode.label());
                    if renderer == "cpu" {
                        chart
                            .draw_series(LineSeries::new(points.clone(), style))
                            .map_err(|e| plot_error(&e))?
                            .label(label)
                            .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], style));
                    } else {
                        chart
                            .draw_series(DashedLineSeries::new(points.clone(), 8, 5, style))
                            .map_err(|e| plot_error(&e))?
                            .label(label)
                            .legend(move |(x, y)| PathElement::new([(x, y), (x + 8, y)], style));
                    }
                    chart
                        .draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))
                        .map_err(|e| plot_error(&e))?;
                }
            }
            let all: Vec<(f64, f64)> = shown.iter().map(|r| (r.time_ms, r.rmse)).collect();
            let front: Vec<(f64, f64)> = pareto_front(&all).into_iter().map(|i| all[i]).collect();
            chart
                .draw_series(
                    front
                        .iter()
                        .map(|p| Circle::new(*p, 7, BLACK.stroke_width(2))),
                )
                .map_err(|e| plot_error(&e))?
                .label("Pareto front")
                .legend(|(x, y)| Circle::new((x + 12, y), 6, BLACK.stroke_width(2)));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerLeft)
                .label_font(("sans-serif", 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|e| plot_error(&e))?;
        }
        root.present().map_err(|e| plot_error(&e))?;
    }
    let image = Rgb8Image {
        width: WIDTH,
        height: HEIGHT,
        pixels,
    };
    encode_png(
        &image,
        &Embedded {
            command: "bench".into(),
            description: "shadelab bench: interior RMSE against frame time".into(),
            ..Embedded::default()
        },
    )
}
