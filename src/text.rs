//! Text on exported images (panel labels), rasterized with ab_glyph from egui's own
//! default font, so exports look like the viewer.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use shading_core::image::Rgb8Image;

fn font() -> Option<FontRef<'static>> {
    FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).ok()
}

/// Width in pixels of `text` at `size_px`.
#[must_use]
pub fn text_width(text: &str, size_px: f32) -> f32 {
    let Some(font) = font() else { return 0.0 };
    let scaled = font.as_scaled(PxScale::from(size_px));
    let mut width = 0.0;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            width += scaled.kern(p, id);
        }
        width += scaled.h_advance(id);
        previous = Some(id);
    }
    width
}

/// Draws `text` with its baseline-box top-left at `(x, y)`, blending `color` over the image.
pub fn draw_text(image: &mut Rgb8Image, text: &str, x: f32, y: f32, size_px: f32, color: [u8; 3]) {
    let Some(font) = font() else { return };
    let scaled = font.as_scaled(PxScale::from(size_px));
    let mut caret = x;
    let baseline = y + scaled.ascent();
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            caret += scaled.kern(p, id);
        }
        let glyph =
            id.with_scale_and_position(PxScale::from(size_px), ab_glyph::point(caret, baseline));
        caret += scaled.h_advance(id);
        previous = Some(id);
        let Some(outlined) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outlined.px_bounds();
        outlined.draw(|gx, gy, coverage| {
            let px = bounds.min.x as i64 + i64::from(gx);
            let py = bounds.min.y as i64 + i64::from(gy);
            if px < 0 || py < 0 || px >= i64::from(image.width) || py >= i64::from(image.height) {
                return;
            }
            let old = image.get(px as u32, py as u32);
            let a = coverage.clamp(0.0, 1.0);
            let mix = |o: u8, n: u8| (f32::from(o) * (1.0 - a) + f32::from(n) * a).round() as u8;
            image.set(
                px as u32,
                py as u32,
                [
                    mix(old[0], color[0]),
                    mix(old[1], color[1]),
                    mix(old[2], color[2]),
                ],
            );
        });
    }
}
