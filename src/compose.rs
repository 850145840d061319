//! The comparison image: panels side by side, each under a label bar with its mode, as a
//! teacher would paste into slides.

use shading_core::image::Rgb8Image;

use crate::text::{draw_text, text_width};

/// One panel of a comparison.
pub struct LabelledPanel {
    pub title: String,
    pub subtitle: String,
    pub image: Rgb8Image,
}

const BAR_COLOR: [u8; 3] = [24, 26, 31];
const GAP_COLOR: [u8; 3] = [60, 62, 70];
const TITLE_COLOR: [u8; 3] = [240, 240, 240];
const SUBTITLE_COLOR: [u8; 3] = [165, 170, 180];

/// The height of the label bar for panels of the given height.
#[must_use]
pub fn label_bar_height(panel_height: u32) -> u32 {
    (panel_height as f32 * 0.12).clamp(28.0, 160.0).round() as u32
}

/// The gap between panels, in pixels.
const GAP_PX: u32 = 2;

/// Lays the panels out left to right with a 2-pixel gap, each under its label bar.
#[must_use]
pub fn compose(panels: &[LabelledPanel]) -> Rgb8Image {
    let panel_height = panels.iter().map(|p| p.image.height).max().unwrap_or(0);
    let bar = label_bar_height(panel_height);
    let gap = GAP_PX;
    let width = panels.iter().map(|p| p.image.width).sum::<u32>()
        + gap * panels.len().saturating_sub(1) as u32;
    let mut out = Rgb8Image::new(width.max(1), (panel_height + bar).max(1), GAP_COLOR);
    let mut x = 0;
    for panel in panels {
        let w = panel.image.width;
        let mut label = Rgb8Image::new(w, bar, BAR_COLOR);
        // Shrink the text to fit narrow panels.
        let fit = |text: &str, size: f32| {
            let w_at_size = text_width(text, size);
            if w_at_size > 0.94 * w as f32 {
                size * 0.94 * w as f32 / w_at_size
            } else {
                size
            }
        };
        let title_size = fit(&panel.title, bar as f32 * 0.5);
        let subtitle_size = fit(&panel.subtitle, bar as f32 * 0.26);
        let title_width = text_width(&panel.title, title_size);
        draw_text(
            &mut label,
            &panel.title,
            (w as f32 - title_width) * 0.5,
            bar as f32 * 0.08,
            title_size,
            TITLE_COLOR,
        );
        let sub_width = text_width(&panel.subtitle, subtitle_size);
        draw_text(
            &mut label,
            &panel.subtitle,
            (w as f32 - sub_width) * 0.5,
            bar as f32 * 0.62,
            subtitle_size,
            SUBTITLE_COLOR,
        );
        out.blit(&label, x, 0);
        out.blit(&panel.image, x, bar);
        x += w + gap;
    }
    out
}

/// Lays the panels out in rows of `columns` (each row as [`compose`]), 2 pixels apart; a
/// shorter last row is padded with the gap colour.
#[must_use]
pub fn compose_grid(panels: &[LabelledPanel], columns: usize) -> Rgb8Image {
    let rows: Vec<Rgb8Image> = panels.chunks(columns.max(1)).map(compose).collect();
    if rows.len() == 1 {
        return rows.into_iter().next().unwrap_or_else(|| compose(&[]));
    }
    let gap = GAP_PX;
    let width = rows.iter().map(|r| r.width).max().unwrap_or(1);
    let height = rows.iter().map(|r| r.height).sum::<u32>() + gap * (rows.len() as u32 - 1);
    let mut out = Rgb8Image::new(width, height, GAP_COLOR);
    let mut y = 0;
    for row in &rows {
        out.blit(row, 0, y);
        y += row.height + gap;
    }
    out
}

/// The alpha of [`compose`]'s image for transparent output: the label bars opaque (their
/// own backing keeps the labels readable), each panel's pixels opaque where `coverage[i]`
/// says its render covered them, the gaps and the background transparent. No pixel is
/// blended: an edge pixel is the mesh's colour at full alpha or absent.
#[must_use]
pub fn compose_alpha(panels: &[LabelledPanel], coverage: &[Vec<bool>]) -> Vec<u8> {
    let panel_height = panels.iter().map(|p| p.image.height).max().unwrap_or(0);
    let bar = label_bar_height(panel_height);
    let gap = GAP_PX;
    let width = (panels.iter().map(|p| p.image.width).sum::<u32>()
        + gap * panels.len().saturating_sub(1) as u32)
        .max(1);
    let height = (panel_height + bar).max(1);
    let mut alpha = vec![0u8; (width * height) as usize];
    let mut x = 0;
    for (panel, covered) in panels.iter().zip(coverage) {
        let w = panel.image.width;
        for row in 0..bar {
            let start = (row * width + x) as usize;
            alpha[start..start + w as usize].fill(255);
        }
        for py in 0..panel.image.height {
            for px in 0..w {
                if covered[(py * w + px) as usize] {
                    alpha[((bar + py) * width + x + px) as usize] = 255;
                }
            }
        }
        x += w + gap;
    }
    alpha
}

/// The alpha of [`compose_grid`]'s image (rows of [`compose_alpha`], the gaps between rows
/// transparent).
#[must_use]
pub fn compose_grid_alpha(
    panels: &[LabelledPanel],
    coverage: &[Vec<bool>],
    columns: usize,
) -> Vec<u8> {
    let columns = columns.max(1);
    let rows: Vec<(Rgb8Image, Vec<u8>)> = panels
        .chunks(columns)
        .zip(coverage.chunks(columns))
        .map(|(p, c)| (compose(p), compose_alpha(p, c)))
        .collect();
    if rows.len() == 1 {
        return rows.into_iter().next().map(|(_, a)| a).unwrap_or_default();
    }
    let width = rows.iter().map(|(r, _)| r.width).max().unwrap_or(1) as usize;
    let mut alpha = Vec::new();
    for (k, (row, row_alpha)) in rows.iter().enumerate() {
        if k > 0 {
            alpha.resize(alpha.len() + GAP_PX as usize * width, 0);
        }
        for line in row_alpha.chunks(row.width as usize) {
            alpha.extend_from_slice(line);
            alpha.resize(alpha.len() + width - line.len(), 0);
        }
    }
    alpha
}
