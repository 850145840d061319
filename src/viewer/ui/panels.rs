//! The panels' surroundings: the margins and gaps between them, the caption strip above
//! each, and what is drawn over the image (overlays, the probe line, the light suns).

use eframe::egui::{self, Color32, Rect, Ui};
use shading_core::render::PreparedMesh;

use super::super::overlays::{self, Projector};
use super::super::settings::Settings;
use super::super::view::PanelLayout;

/// The colour between and around the panels.
pub const GAP_COLOR: Color32 = Color32::from_rgb(14, 15, 18);
/// The caption strip's background, title and subtitle colours.
pub const LABEL_BACKGROUND: Color32 = Color32::from_rgb(24, 26, 31);
pub const TITLE_COLOR: Color32 = Color32::from_gray(240);
pub const SUBTITLE_COLOR: Color32 = Color32::from_gray(170);
/// The scanline probe's line and end points.
pub const PROBE_COLOR: Color32 = Color32::from_rgb(255, 230, 60);

/// Paints what of `outer` the panels (label and viewport) do not cover: the margin around
/// `inner`, the gaps between rows and, in each row, between its panels and after its last.
pub fn paint_gaps(painter: &egui::Painter, outer: Rect, inner: Rect, layouts: &[PanelLayout]) {
    let strip = |min: egui::Pos2, max: egui::Pos2| {
        let r = Rect::from_min_max(min, max);
        if r.width() > 0.0 && r.height() > 0.0 {
            painter.rect_filled(r, 0.0, GAP_COLOR);
        }
    };
    strip(outer.min, egui::pos2(outer.right(), inner.top()));
    strip(egui::pos2(outer.left(), inner.bottom()), outer.max);
    let columns = super::super::view::columns_of(layouts);
    let mut y = inner.top();
    for row in layouts.chunks(columns) {
        let (top, bottom) = (row[0].label_rect.top(), row[0].viewport.bottom());
        strip(egui::pos2(outer.left(), y), egui::pos2(outer.right(), top));
        let mut x = outer.left();
        for layout in row {
            let left = layout.label_rect.left();
            strip(egui::pos2(x, top), egui::pos2(left, bottom));
            x = layout.label_rect.right().max(left);
        }
        strip(egui::pos2(x, top), egui::pos2(outer.right(), bottom));
        y = bottom;
    }
    strip(
        egui::pos2(outer.left(), y),
        egui::pos2(outer.right(), inner.bottom()),
    );
}

/// The caption strip: title, and the subtitle (or `caption`, a measurement, instead).
pub fn panel_label_ui(ui: &mut Ui, layout: &PanelLayout, caption: Option<&str>) {
    ui.painter()
        .rect_filled(layout.label_rect, 0.0, LABEL_BACKGROUND);
    let mut child = ui.new_child(
        egui::UiBuilder::new().max_rect(layout.label_rect.shrink2(egui::vec2(4.0, 2.0))),
    );
    child.vertical_centered(|ui| {
        ui.label(
            egui::RichText::new(&layout.caption.title)
                .heading()
                .color(TITLE_COLOR),
        );
        let subtitle = caption.unwrap_or(&layout.caption.subtitle);
        ui.label(egui::RichText::new(subtitle).small().color(SUBTITLE_COLOR));
    });
}

/// Everything over panel `i`'s image. `projector` is in render space, as the mesh is.
pub fn paint_over_panel(
    painter: &egui::Painter,
    i: usize,
    projector: &Projector,
    settings: &Settings,
    prepared: &PreparedMesh,
    dragging_light: Option<usize>,
) {
    let render_scene = settings.scene.in_render_space();
    overlays::draw(
        painter,
        projector,
        &prepared.render_mesh,
        render_scene.camera.eye,
        &settings.overlays,
    );
    let viewport = projector.rect;
    if let Some(probe) = settings.probe {
        let at = |p: [f32; 2]| {
            egui::pos2(
                viewport.left() + p[0] * viewport.width(),
                viewport.top() + p[1] * viewport.height(),
            )
        };
        let (a, b) = (at(probe.start), at(probe.end));
        painter.line_segment([a, b], egui::Stroke::new(2.0, PROBE_COLOR));
        painter.circle_filled(a, 4.0, PROBE_COLOR);
        painter.circle_filled(b, 4.0, PROBE_COLOR);
    }
    if i < 3 {
        overlays::draw_lights(painter, projector, &render_scene.lights, dragging_light);
    }
}

/// The difference and error panels' legend along the bottom: the diverging map from
/// `-range` (darker) to `+range` (brighter) codes; `than` names what it is darker or
/// brighter than (the reference, for the error map).
pub fn paint_difference_legend(
    painter: &egui::Painter,
    viewport: Rect,
    range_codes: f32,
    than: &str,
) {
    let width = (viewport.width() * 0.8).min(320.0);
    if width < 60.0 || viewport.height() < 60.0 {
        return;
    }
    let bar = Rect::from_min_size(
        egui::pos2(viewport.center().x - width * 0.5, viewport.bottom() - 34.0),
        egui::vec2(width, 10.0),
    );
    let steps = 64;
    for k in 0..steps {
        let t = (k as f32 + 0.5) / steps as f32 * 2.0 - 1.0;
        let [r, g, b] = shading_core::difference::diverging_color(t);
        let x0 = bar.left() + width * k as f32 / steps as f32;
        let cell = Rect::from_min_max(
            egui::pos2(x0, bar.top()),
            egui::pos2(x0 + width / steps as f32 + 0.5, bar.bottom()),
        );
        painter.rect_filled(cell, 0.0, Color32::from_rgb(r, g, b));
    }
    let font = egui::FontId::proportional(11.0);
    let y = bar.bottom() + 2.0;
    // The fullest labels that fit under the bar without touching.
    let variants = [
        (
            format!("-{range_codes} darker{than}"),
            "0 codes",
            format!("+{range_codes} brighter{than}"),
        ),
        (
            format!("-{range_codes} darker"),
            "0 codes",
            format!("+{range_codes} brighter"),
        ),
        (
            format!("-{range_codes} darker"),
            "",
            format!("+{range_codes} brighter"),
        ),
        (format!("-{range_codes}"), "0", format!("+{range_codes}")),
    ];
    let text_width = |text: &str| {
        painter
            .layout_no_wrap(text.to_string(), font.clone(), SUBTITLE_COLOR)
            .size()
            .x
    };
    let fits = |(left, middle, right): &(String, &str, String)| {
        let (l, m, r) = (text_width(left), text_width(middle), text_width(right));
        if middle.is_empty() {
            l + r + 8.0 <= width
        } else {
            l.max(r) * 2.0 + m + 16.0 <= width
        }
    };
    let (left, middle, right) = variants
        .iter()
        .find(|v| fits(v))
        .unwrap_or(&variants[3])
        .clone();
    for (x, align, text) in [
        (bar.left(), egui::Align2::LEFT_TOP, left),
        (bar.center().x, egui::Align2::CENTER_TOP, middle.to_string()),
        (bar.right(), egui::Align2::RIGHT_TOP, right),
    ] {
        painter.text(egui::pos2(x, y), align, text, font.clone(), SUBTITLE_COLOR);
    }
}
