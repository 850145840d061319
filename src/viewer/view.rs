//! Pure functions from the settings to what the panels show: how many panels, the scene
//! each one renders, their captions and where they sit. Used by the screen, the exports,
//! the probe and the figures alike, so that they cannot disagree.

use eframe::egui::{Rect, pos2, vec2};
use shading_core::caption::{PanelCaption, panel_caption};
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode};

use super::panel_meshes::PanelMeshes;
use super::settings::{AbShow, Arrangement, ExactSurface, FourthPanel, Settings};
use super::state::ViewerState;

/// The widest field of view a tall panel may widen to (degrees).
pub const MAX_PANEL_FOV_Y_DEG: f32 = 170.0;

/// Space between panels, and around them (points).
pub const PANEL_GAP: f32 = 6.0;

/// The largest side of a panel's image, on screen or exported, in pixels.
pub const MAX_PANEL_SIDE: u32 = 8192;

/// Points (egui's unit) to physical pixels, rounded: the one conversion the panels, the
/// export, explain-a-pixel and the screenshot make. `pixels_per_point` is the context's,
/// which includes both the screen's scale (2 on a HiDPI screen) and the zoom factor.
#[must_use]
pub fn to_pixels(points: f32, pixels_per_point: f32) -> f32 {
    (points * pixels_per_point).round()
}

/// `rect` with its corners moved to the nearest physical pixel: a panel whose corners lie
/// between pixels would be drawn resampled, its polygon edges smeared over two pixels, and
/// would no longer equal `shadelab render` at its size (at 1.25 or 1.5 pixels a point).
#[must_use]
pub fn snap_to_pixels(rect: Rect, pixels_per_point: f32) -> Rect {
    let snap = |points: f32| to_pixels(points, pixels_per_point) / pixels_per_point;
    Rect::from_min_max(
        pos2(snap(rect.min.x), snap(rect.min.y)),
        pos2(snap(rect.max.x), snap(rect.max.y)),
    )
}

/// The pixel grid a panel is rendered at on screen: its viewport in pixels, at least 1 and
/// at most [`MAX_PANEL_SIDE`] a side.
#[must_use]
pub fn panel_pixels(viewport: Rect, pixels_per_point: f32) -> [u32; 2] {
    let side =
        |points: f32| to_pixels(points, pixels_per_point).clamp(1.0, MAX_PANEL_SIDE as f32) as u32;
    [side(viewport.width()), side(viewport.height())]
}

/// One panel as laid out this frame: its caption above, its image below.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelLayout {
    pub caption: PanelCaption,
    pub label_rect: Rect,
    pub viewport: Rect,
}

/// The read-only view every panel, window and export takes of the state.
#[derive(Clone, Copy)]
pub struct ViewContext<'a> {
    pub settings: &'a Settings,
    pub prepared: &'a PreparedMesh,
    /// The mesh each panel draws (`prepared`, or its normals' variant).
    pub meshes: &'a PanelMeshes,
    pub generation: u64,
    pub layouts: &'a [PanelLayout],
    /// The Shader lab's program, for custom panels.
    pub lab: Option<&'a crate::lab::LabProgramRef>,
}

impl<'a> ViewContext<'a> {
    /// The view of `state` with the panels laid out as in `layouts`.
    #[must_use]
    pub fn new(state: &'a ViewerState, layouts: &'a [PanelLayout]) -> Self {
        Self {
            settings: &state.settings,
            prepared: &state.prepared,
            meshes: &state.meshes,
            generation: state.generation,
            layouts,
            lab: state.lab_program.as_ref(),
        }
    }

    /// The program panel `i` draws, if it is a custom panel and a program compiled.
    #[must_use]
    pub fn panel_lab(&self, i: usize) -> Option<crate::lab::LabProgramRef> {
        self.settings
            .shaded_panel(i)
            .filter(|p| p.custom)
            .and(self.lab)
            .cloned()
    }

    /// Panel `i`'s scene at an aspect ratio (see [`panel_scene`]).
    #[must_use]
    pub fn panel_scene(&self, i: usize, aspect: f32) -> Scene {
        panel_scene(self.settings, i, aspect)
    }

    /// Panel `i`'s scene at its size on screen.
    #[must_use]
    pub fn panel_scene_on_screen(&self, i: usize) -> Scene {
        let aspect = self.layouts.get(i).map_or(1.0, |l| aspect_of(l.viewport));
        self.panel_scene(i, aspect)
    }
}

/// Width over height, never dividing by zero.
#[must_use]
pub fn aspect_of(rect: Rect) -> f32 {
    rect.width() / rect.height().max(1.0)
}

/// Panels shown: the three modes, and the fourth panel if it is on and the mesh has what
/// it needs (an exact surface, for the reference views).
#[must_use]
pub fn panel_count(settings: &Settings, exact: ExactSurface) -> usize {
    let fourth = settings.fourth_panel;
    if settings.answer_hidden() {
        // "Predict first": the lesson's measurement waits for the reveal step (a fourth
        // shaded panel is not a measurement: it stays).
        return if matches!(fourth, FourthPanel::Panel(_)) {
            4
        } else {
            3
        };
    }
    if fourth != FourthPanel::Hidden && fourth.available(exact) {
        4
    } else {
        3
    }
}

/// The field of view of a panel of `aspect` (width over height). The scene's `fov_y_deg`
/// spans the height of a panel at least as wide as tall; in a taller panel it spans the
/// width instead, so that the mesh fits the narrow side (as in MeshLab and Blender):
/// `tan(fov_y / 2) = tan(fov / 2) / aspect`, at most [`MAX_PANEL_FOV_Y_DEG`].
#[must_use]
pub fn panel_fov_y_deg(fov_y_deg: f32, aspect: f32) -> f32 {
    if aspect < 1.0 && aspect > 0.0 {
        let half = (fov_y_deg.to_radians() * 0.5).tan() / aspect;
        (2.0 * half.atan()).to_degrees().min(MAX_PANEL_FOV_Y_DEG)
    } else {
        fov_y_deg
    }
}

/// The scene panel `i` renders, as written (the renderers move it into render space):
/// the settings' scene with the panel's mode, model and interpolation, and the field of
/// view for its aspect. Panel 3 (the fourth) is the reference.
#[must_use]
pub fn panel_scene(settings: &Settings, i: usize, aspect: f32) -> Scene {
    let mut scene = settings.scene.clone();
    scene.camera.fov_y_deg = panel_fov_y_deg(scene.camera.fov_y_deg, aspect);
    match settings.shaded_panel(i) {
        Some(panel) => {
            scene.shading.mode = panel.mode;
            scene.lighting.model = panel.model;
            if let Some(interpolation) = panel.interpolation {
                scene.shading.interpolation = interpolation;
            }
            if let Some(normals) = panel.normals {
                scene.mesh.normals = Some(normals);
            }
        }
        None => scene.shading.mode = ShadingMode::Reference,
    }
    scene
}

/// Panel `i`'s title and subtitle (the fourth panel's say what it measures).
#[must_use]
pub fn panel_caption_of(settings: &Settings, i: usize) -> PanelCaption {
    let caption = |title: &str, subtitle: String| PanelCaption {
        title: title.to_string(),
        subtitle,
    };
    if let Some(panel) = settings.shaded_panel(i) {
        let scene = panel_scene(settings, i, 1.0);
        let any_affine = (0..settings.panels.len()).any(|k| {
            let s = panel_scene(settings, k, 1.0);
            s.shading.mode.is_smooth() && s.shading.interpolation == Interpolation::Affine
        });
        let mut words = panel_caption(&scene.shading, scene.lighting.model, any_affine);
        // A panel with its own normals is titled with them (lesson 8's four weightings).
        if let Some(normals) = panel.normals {
            words.title = format!("{}, {}", words.title, normals.title());
        }
        if panel.custom && !panel.normal_error {
            return caption(
                "My shader",
                format!("Shader lab GLSL ({} where it cannot run)", words.title),
            );
        }
        if panel.normal_error {
            // Titled with the normals it measures; the subtitle gives way to the figures.
            let normals = scene.mesh.weighting().title();
            return caption(
                &format!("Error of {normals}"),
                "angle to the exact normal".into(),
            );
        }
        return words;
    }
    match settings.fourth_panel {
        FourthPanel::Error(k) => caption("Error", format!("panel {} vs exact", k + 1)),
        FourthPanel::Derivative(k) => {
            caption("Derivative", format!("of panel {}, false colour", k + 1))
        }
        FourthPanel::NormalError => caption("Normal error", "angle to the exact normal".into()),
        FourthPanel::Difference(a, b) => match settings.ab_show {
            AbShow::Difference => caption(
                "Difference",
                format!(
                    "panel {} - panel {}: orange brighter, blue darker",
                    a + 1,
                    b + 1
                ),
            ),
            AbShow::Wipe => caption(
                "Wipe",
                format!("panel {} left of the line, panel {} right", a + 1, b + 1),
            ),
            AbShow::Flicker => {
                let (shown, other) = if settings.ab_flicker_b {
                    (b, a)
                } else {
                    (a, b)
                };
                caption(
                    "Flicker",
                    format!("showing panel {} (X: panel {})", shown + 1, other + 1),
                )
            }
        },
        FourthPanel::Scanline { .. } => caption(
            "Scanline",
            "the lecture's edge-then-span interpolation".into(),
        ),
        FourthPanel::Reference | FourthPanel::Hidden | FourthPanel::Panel(_) => {
            let scene = panel_scene(settings, 3, 1.0);
            panel_caption(&scene.shading, scene.lighting.model, false)
        }
    }
}

/// The rows and columns `n` panels take in `area` (each panel a label strip of
/// `label_height` over its viewport): one row, or two rows where that makes each viewport's
/// shorter side at least 10% longer (with [`Arrangement::Auto`]).
#[must_use]
pub fn grid_of(
    arrangement: Arrangement,
    area: Rect,
    n: usize,
    label_height: f32,
) -> (usize, usize) {
    let n = n.max(1);
    let shorter_side = |rows: usize| {
        let columns = n.div_ceil(rows);
        let w = (area.width() - PANEL_GAP * (columns as f32 - 1.0)) / columns as f32;
        let h = (area.height() - PANEL_GAP * (rows as f32 - 1.0)) / rows as f32 - label_height;
        w.min(h)
    };
    let rows = match arrangement {
        Arrangement::Row => 1,
        Arrangement::Grid => 2.min(n),
        Arrangement::Auto => {
            if n >= 2 && shorter_side(2) > 1.1 * shorter_side(1) {
                2
            } else {
                1
            }
        }
    };
    (rows, n.div_ceil(rows))
}

/// `n` panels in `area`, in rows of [`grid_of`], left to right and top to bottom: each a
/// label strip of `label_height` over its viewport, [`PANEL_GAP`] apart.
#[must_use]
pub fn layout_panels(
    settings: &Settings,
    area: Rect,
    n: usize,
    label_height: f32,
    pixels_per_point: f32,
) -> Vec<PanelLayout> {
    let (rows, columns) = grid_of(settings.arrangement, area, n, label_height);
    let width = ((area.width() - PANEL_GAP * (columns as f32 - 1.0)) / columns as f32).max(0.0);
    let height = ((area.height() - PANEL_GAP * (rows as f32 - 1.0)) / rows as f32).max(0.0);
    (0..n)
        .map(|i| {
            let (row, column) = (i / columns, i % columns);
            let left = area.left() + column as f32 * (width + PANEL_GAP);
            let top = area.top() + row as f32 * (height + PANEL_GAP);
            let label_rect =
                Rect::from_min_size(pos2(left, top), vec2(width, label_height.min(height)));
            let viewport = Rect::from_min_max(
                pos2(left, label_rect.bottom()),
                pos2(left + width, top + height),
            );
            PanelLayout {
                caption: panel_caption_of(settings, i),
                label_rect: snap_to_pixels(label_rect, pixels_per_point),
                viewport: snap_to_pixels(viewport, pixels_per_point),
            }
        })
        .collect()
}

/// How many panels the first row of `layouts` holds.
#[must_use]
pub fn columns_of(layouts: &[PanelLayout]) -> usize {
    let top = layouts.first().map_or(0.0, |l| l.label_rect.top());
    layouts
        .iter()
        .take_while(|l| (l.label_rect.top() - top).abs() < 0.5)
        .count()
        .max(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viewer::settings::PanelSettings;

    #[test]
    fn auto_arrangement_picks_two_rows_only_where_panels_get_squarer() {
        let area = Rect::from_min_size(pos2(0.0, 0.0), vec2(900.0, 720.0));
        // Four panels: 222 px wide in a row, about 330 px in two rows.
        assert_eq!(grid_of(Arrangement::Auto, area, 4, 40.0), (2, 2));
        // Three panels in a wide, low area stay in a row.
        let low = Rect::from_min_size(pos2(0.0, 0.0), vec2(1200.0, 420.0));
        assert_eq!(grid_of(Arrangement::Auto, low, 3, 40.0), (1, 3));
        assert_eq!(grid_of(Arrangement::Row, area, 4, 40.0), (1, 4));
        assert_eq!(grid_of(Arrangement::Grid, low, 3, 40.0), (2, 2));
        let mut settings = Settings {
            fourth_panel: FourthPanel::Reference,
            ..Settings::default()
        };
        settings.arrangement = Arrangement::Grid;
        let layouts = layout_panels(&settings, area, 4, 40.0, 1.0);
        assert_eq!(columns_of(&layouts), 2);
        // No two panels overlap, and all lie inside the area.
        for (i, a) in layouts.iter().enumerate() {
            let cell = a.label_rect.union(a.viewport);
            assert!(area.contains_rect(cell), "{cell:?}");
            for b in &layouts[i + 1..] {
                assert!(!cell.intersects(b.label_rect.union(b.viewport).shrink(0.5)));
            }
        }
        assert!(layouts[0].viewport.width() > 400.0 && layouts[3].viewport.top() > 360.0);
    }

    #[test]
    fn tall_panels_widen_the_field_of_view_to_span_their_width() {
        assert_eq!(panel_fov_y_deg(45.0, 1.5), 45.0);
        assert_eq!(panel_fov_y_deg(45.0, 1.0), 45.0);
        let tall = panel_fov_y_deg(45.0, 0.5);
        let horizontal = 2.0 * ((tall.to_radians() * 0.5).tan() * 0.5).atan();
        assert!((horizontal.to_degrees() - 45.0).abs() < 1e-3, "{tall}");
        assert_eq!(panel_fov_y_deg(120.0, 0.01), MAX_PANEL_FOV_Y_DEG);
    }

    #[test]
    fn panel_scenes_carry_the_panel_options_and_nothing_else() {
        let mut settings = Settings::default();
        settings.panels[1] = PanelSettings {
            mode: ShadingMode::Gouraud,
            model: shading_core::illumination::IlluminationModel::BlinnPhong,
            interpolation: Some(Interpolation::Affine),
            normals: Some(shading_core::shading::NormalWeighting::Angle),
            normal_error: false,
            custom: false,
        };
        let scene = panel_scene(&settings, 1, 2.0);
        assert_eq!(scene.shading.mode, ShadingMode::Gouraud);
        assert_eq!(scene.shading.interpolation, Interpolation::Affine);
        assert_eq!(
            scene.mesh.normals,
            Some(shading_core::shading::NormalWeighting::Angle)
        );
        let mut back = scene.clone();
        back.shading = settings.scene.shading;
        back.lighting.model = settings.scene.lighting.model;
        back.mesh.normals = settings.scene.mesh.normals;
        assert_eq!(back, settings.scene, "only the panel's options differ");
        assert_eq!(
            panel_scene(&settings, 3, 1.0).shading.mode,
            ShadingMode::Reference
        );
        // A fourth shaded panel is a panel like the three.
        settings.fourth_panel = FourthPanel::Panel(settings.panels[1]);
        assert_eq!(panel_scene(&settings, 3, 2.0), scene);
    }

    #[test]
    fn captions_come_from_the_core_and_mark_perspective_only_beside_affine() {
        let mut settings = Settings::default();
        assert_eq!(
            panel_caption_of(&settings, 1).subtitle,
            "per vertex, Phong lighting"
        );
        settings.panels[2].interpolation = Some(Interpolation::Affine);
        assert_eq!(
            panel_caption_of(&settings, 1).subtitle,
            "per vertex, Phong lighting, perspective-correct"
        );
        assert_eq!(
            panel_caption_of(&settings, 2).subtitle,
            "per pixel, Phong lighting, affine"
        );
        settings.fourth_panel = FourthPanel::Reference;
        assert_eq!(panel_caption_of(&settings, 3).title, "Reference");
    }

    #[test]
    fn layouts_tile_the_area_without_overlap() {
        let settings = Settings::default();
        let area = Rect::from_min_size(pos2(10.0, 20.0), vec2(900.0, 500.0));
        let layouts = layout_panels(&settings, area, 3, 40.0, 1.0);
        assert_eq!(layouts.len(), 3);
        for pair in layouts.windows(2) {
            assert!((pair[1].viewport.left() - pair[0].viewport.right() - PANEL_GAP).abs() < 1e-3);
        }
        assert!((layouts[2].viewport.right() - area.right()).abs() < 1e-3);
        assert_eq!(layouts[0].viewport.bottom(), area.bottom());
        assert_eq!(layouts[1].caption.title, "Gouraud");
        // A window resized to nothing gives empty panels, not negative ones.
        let none = layout_panels(
            &settings,
            Rect::from_min_size(area.min, vec2(0.0, 0.0)),
            4,
            0.0,
            1.5,
        );
        assert!(none.iter().all(|l| l.viewport.width() >= 0.0));
    }

    /// At every scale factor a classroom screen has, each panel's corners lie on whole
    /// physical pixels, and its pixel size is its size in points times the scale exactly.
    #[test]
    fn panels_are_snapped_to_whole_pixels_at_every_scale() {
        let settings = Settings {
            fourth_panel: FourthPanel::Reference,
            ..Settings::default()
        };
        // An area whose edges fall between pixels at every scale.
        let area = Rect::from_min_size(pos2(7.3, 31.7), vec2(1021.9, 687.35));
        for ppp in [1.0, 1.25, 1.5, 1.75, 2.0, 3.0] {
            for layout in layout_panels(&settings, area, 4, 41.3, ppp) {
                for rect in [layout.viewport, layout.label_rect] {
                    for v in [rect.min.x, rect.min.y, rect.max.x, rect.max.y] {
                        let px = v * ppp;
                        assert!((px - px.round()).abs() < 1e-3, "{v} points at {ppp}");
                    }
                }
                // Its size in pixels is whole too: the image drawn fills it one to one.
                let [w, h] = panel_pixels(layout.viewport, ppp);
                assert!((layout.viewport.width() * ppp - w as f32).abs() < 1e-3);
                assert!((layout.viewport.height() * ppp - h as f32).abs() < 1e-3);
                assert!(layout.label_rect.bottom() <= layout.viewport.top() + 1e-4);
            }
        }
    }
}
