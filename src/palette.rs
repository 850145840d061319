//! One colour for each shading mode, wherever modes are plotted: the bench PNG, the
//! viewer's Benchmark window, the scanline probe and the lesson figures.

use shading_core::shading::ShadingMode;

/// The mode's colour (sRGB); the analytic reference is light grey.
#[must_use]
pub fn mode_rgb(mode: ShadingMode) -> [u8; 3] {
    match mode {
        ShadingMode::Flat => [214, 96, 39],
        ShadingMode::Gouraud => [44, 120, 200],
        ShadingMode::Phong => [40, 150, 70],
        ShadingMode::Reference => [230, 230, 230],
    }
}
