//! The side panel: grouped controls for the mesh, normals, lights, material, rendering,
//! overlays, panels and view. Each group is a `*_ui` function that edits the settings in
//! place; the app compares before and after to decide what to rebuild.

use eframe::egui::{self, ComboBox, Slider, Ui};
use shading_core::color::Gamma;
use shading_core::glam::Vec3;
use shading_core::illumination::{IlluminationModel, Light, LightKind};
use shading_core::normals::NormalWeighting;
use shading_core::scene::{MeshKind, MeshSpec, NormalMatrix};
use shading_core::shading::{Interpolation, ShadingMode};

use super::settings::{FourthPanel, Overlays, PanelSettings, Settings};

/// The most lights the viewer offers (as many as the GPU path evaluates).
pub const MAX_LIGHTS: usize = shading_gpu::uniforms::MAX_LIGHTS;

/// Buttons pressed in the side panel, handled by the app after the UI pass.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Actions {
    pub open_obj: bool,
    pub open_scene: bool,
    pub save_scene: bool,
    pub export_png: bool,
    pub reset_defaults: bool,
    pub frame_mesh: bool,
    pub lesson: Option<usize>,
}

fn model_label(model: IlluminationModel) -> &'static str {
    match model {
        IlluminationModel::Phong => "Phong (v.r)^h",
        IlluminationModel::BlinnPhong => "Blinn-Phong (n.h)^h",
    }
}

/// A linear colour edited as a colour (picker) times an intensity (slider).
fn color_intensity_ui(ui: &mut Ui, label: &str, value: &mut Vec3, max_intensity: f32) {
    let intensity = value.max_element().max(0.0);
    let mut color = if intensity > 0.0 {
        (*value / intensity).to_array()
    } else {
        [1.0; 3]
    };
    let mut new_intensity = intensity;
    ui.horizontal(|ui| {
        ui.color_edit_button_rgb(&mut color)
            .on_hover_text(format!("{label}: colour (linear RGB)"));
        ui.add(Slider::new(&mut new_intensity, 0.0..=max_intensity).text(label));
    });
    let rebuilt = Vec3::from_array(color) * new_intensity;
    if (rebuilt - *value).abs().max_element() > 1e-6 {
        *value = rebuilt;
    }
}

pub fn mesh_ui(
    ui: &mut Ui,
    mesh: &mut MeshSpec,
    actions: &mut Actions,
    warnings: &[String],
    error: Option<&str>,
) {
    ComboBox::from_label("Mesh")
        .selected_text(mesh.kind.name())
        .show_ui(ui, |ui| {
            for kind in MeshKind::ALL {
                ui.selectable_value(&mut mesh.kind, kind, kind.name());
            }
        });
    match mesh.kind {
        MeshKind::UvSphere => {
            ui.add(Slider::new(&mut mesh.stacks, 2..=64).text("stacks"));
            ui.add(Slider::new(&mut mesh.slices, 3..=128).text("slices"));
        }
        MeshKind::Icosphere => {
            ui.add(Slider::new(&mut mesh.subdivisions, 0..=7).text("subdivision level"));
        }
        MeshKind::IrregularSphere => {
            ui.add(Slider::new(&mut mesh.subdivisions, 0..=7).text("subdivision level"));
            ui.add(Slider::new(&mut mesh.jitter, 0.0..=0.45).text("jitter (edge lengths)"));
            ui.add(Slider::new(&mut mesh.seed, 1..=99).text("seed"));
        }
        MeshKind::Torus => {
            ui.add(Slider::new(&mut mesh.major_segments, 3..=128).text("ring segments"));
            ui.add(Slider::new(&mut mesh.minor_segments, 3..=128).text("tube segments"));
            ui.add(Slider::new(&mut mesh.minor_radius, 0.05..=0.9).text("tube radius"));
        }
        MeshKind::Cylinder => {
            ui.add(Slider::new(&mut mesh.segments, 3..=128).text("segments"));
            ui.checkbox(&mut mesh.caps, "end caps (n-gons)");
        }
        MeshKind::Cube => {
            let mut size = mesh.size.unwrap_or(1.5);
            ui.add(Slider::new(&mut size, 0.2..=3.0).text("edge length"));
            mesh.size = Some(size);
            ui.weak("crease angle below 90 deg makes it hard");
        }
        MeshKind::Plane => {
            ui.add(Slider::new(&mut mesh.subdivisions_per_side, 1..=64).text("quads per side"));
        }
        MeshKind::Corrugated => {
            ui.add(Slider::new(&mut mesh.folds, 2..=32).text("folds"));
            ui.add(Slider::new(&mut mesh.fold_height, 0.0..=1.0).text("fold height"));
        }
        MeshKind::TJunction => {
            let mut weld = mesh.weld.unwrap_or(false);
            ui.checkbox(&mut weld, "weld the T-junction vertex");
            mesh.weld = Some(weld);
        }
        MeshKind::Quad => {
            ui.horizontal(|ui| {
                ui.label("diagonal");
                ui.radio_value(&mut mesh.diagonal, 0, "A-C");
                ui.radio_value(&mut mesh.diagonal, 1, "B-D");
            });
        }
        MeshKind::Teapot => {
            let mut weld = mesh.weld.unwrap_or(true);
            ui.checkbox(&mut weld, "weld patch seams");
            mesh.weld = Some(weld);
            ui.weak("fixed triangulation (992 triangles)");
        }
        MeshKind::Obj => {
            let name = mesh
                .path
                .as_deref()
                .map_or("(none)".into(), |p| p.display().to_string());
            ui.label(format!("file: {name}"));
        }
    }
    ui.horizontal(|ui| {
        ui.label("scale");
        for (axis, value) in ["x", "y", "z"].iter().zip(mesh.scale.as_mut()) {
            ui.add(
                egui::DragValue::new(value)
                    .speed(0.01)
                    .range(0.05..=20.0)
                    .prefix(format!("{axis} ")),
            );
        }
    });
    ui.checkbox(&mut mesh.flip_winding, "flipped winding (mistake)");
    ui.horizontal(|ui| {
        actions.open_obj |= ui
            .button("Open OBJ...")
            .on_hover_text("or drop an .obj file on the window")
            .clicked();
        actions.frame_mesh |= ui.button("Frame (F)").clicked();
    });
    if let Some(error) = error {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 100), error);
    }
    for w in warnings {
        ui.colored_label(
            egui::Color32::from_rgb(240, 200, 90),
            format!("warning: {w}"),
        );
    }
}

pub fn normals_ui(ui: &mut Ui, mesh: &mut MeshSpec) {
    ui.horizontal(|ui| {
        ui.label("normal matrix");
        ui.radio_value(
            &mut mesh.normal_matrix,
            NormalMatrix::InverseTranspose,
            "inverse transpose",
        );
        ui.radio_value(
            &mut mesh.normal_matrix,
            NormalMatrix::Model,
            "model (mistake)",
        );
    });
    let mut weighting = mesh.weighting();
    ComboBox::from_label("weighting")
        .selected_text(weighting.label())
        .show_ui(ui, |ui| {
            for w in NormalWeighting::ALL {
                ui.selectable_value(&mut weighting, w, w.label());
            }
        });
    if weighting != mesh.weighting() {
        mesh.normals = Some(weighting);
    }
    ui.add(
        Slider::new(&mut mesh.crease_angle_deg, 0.0..=180.0)
            .text("crease angle")
            .suffix(" deg"),
    )
    .on_hover_text("faces meeting at more than this angle do not share a vertex normal");
}

/// Azimuth and elevation (degrees) and distance of a point seen from the origin.
fn spherical(p: Vec3) -> (f32, f32, f32) {
    let distance = p.length().max(1e-4);
    let azimuth = p.x.atan2(p.z).to_degrees();
    let elevation = (p.y / distance).clamp(-1.0, 1.0).asin().to_degrees();
    (azimuth, elevation, distance)
}

fn from_spherical(azimuth_deg: f32, elevation_deg: f32, distance: f32) -> Vec3 {
    let (sa, ca) = azimuth_deg.to_radians().sin_cos();
    let (se, ce) = elevation_deg.to_radians().sin_cos();
    distance * Vec3::new(ce * sa, se, ce * ca)
}

pub fn lights_ui(ui: &mut Ui, ambient: &mut Vec3, lights: &mut Vec<Light>) {
    color_intensity_ui(ui, "ambient I_A", ambient, 2.0);
    let mut remove = None;
    for (i, light) in lights.iter_mut().enumerate() {
        ui.separator();
        ui.horizontal(|ui| {
            ui.strong(format!("Light {}", i + 1));
            ui.radio_value(&mut light.kind, LightKind::Point, "point");
            ui.radio_value(&mut light.kind, LightKind::Directional, "directional");
            if ui.small_button("remove").clicked() {
                remove = Some(i);
            }
        });
        let from = if light.kind == LightKind::Point {
            light.position
        } else {
            -light.direction
        };
        let (mut azimuth, mut elevation, mut distance) = spherical(from);
        let before = (azimuth, elevation, distance);
        ui.add(
            Slider::new(&mut azimuth, -180.0..=180.0)
                .text("azimuth")
                .suffix(" deg"),
        );
        ui.add(
            Slider::new(&mut elevation, -89.0..=89.0)
                .text("elevation")
                .suffix(" deg"),
        );
        if light.kind == LightKind::Point {
            ui.add(
                Slider::new(&mut distance, 0.2..=20.0)
                    .logarithmic(true)
                    .text("distance"),
            );
        }
        if before != (azimuth, elevation, distance) {
            match light.kind {
                LightKind::Point => light.position = from_spherical(azimuth, elevation, distance),
                LightKind::Directional => {
                    light.direction = -from_spherical(azimuth, elevation, 1.0)
                }
            }
        }
        color_intensity_ui(ui, "diffuse I_D", &mut light.diffuse, 2.0);
        color_intensity_ui(ui, "specular I_S", &mut light.specular, 2.0);
    }
    if let Some(i) = remove {
        lights.remove(i);
    }
    ui.separator();
    let can_add = lights.len() < MAX_LIGHTS;
    if ui
        .add_enabled(can_add, egui::Button::new("Add light"))
        .clicked()
    {
        let azimuth = -40.0 + 70.0 * lights.len() as f32;
        lights.push(Light {
            position: from_spherical(azimuth, 35.0, 4.0),
            ..Light::default()
        });
    }
    if lights.is_empty() {
        ui.weak("no lights: only I_E + k_A I_A");
    }
}

pub fn material_ui(ui: &mut Ui, settings: &mut Settings) {
    let m = &mut settings.scene.material;
    color_intensity_ui(ui, "emissive I_E", &mut m.emissive, 1.0);
    color_intensity_ui(ui, "ambient k_A", &mut m.ambient, 1.0);
    color_intensity_ui(ui, "diffuse k_D", &mut m.diffuse, 1.0);
    color_intensity_ui(ui, "specular k_S", &mut m.specular, 1.0);
    m.shininess = m.shininess.clamp(1.0, 1000.0);
    ui.horizontal(|ui| {
        ui.label("terms");
        let t = &mut settings.scene.lighting.terms;
        ui.checkbox(&mut t.emissive, "I_E");
        ui.checkbox(&mut t.ambient, "ambient");
        ui.checkbox(&mut t.diffuse, "diffuse");
        ui.checkbox(&mut t.specular, "specular");
    });
    let m = &mut settings.scene.material;
    ui.add(
        Slider::new(&mut m.shininess, 1.0..=1000.0)
            .logarithmic(true)
            .text("shininess h"),
    );
    let mut model = settings.scene.lighting.model;
    ComboBox::from_label("illumination model (all panels)")
        .selected_text(model_label(model))
        .show_ui(ui, |ui| {
            ui.selectable_value(
                &mut model,
                IlluminationModel::Phong,
                model_label(IlluminationModel::Phong),
            );
            ui.selectable_value(
                &mut model,
                IlluminationModel::BlinnPhong,
                model_label(IlluminationModel::BlinnPhong),
            );
        });
    if model != settings.scene.lighting.model {
        settings.scene.lighting.model = model;
        for panel in &mut settings.panels {
            panel.model = model;
        }
    }
}

pub fn rendering_ui(ui: &mut Ui, settings: &mut Settings) {
    let shading = &mut settings.scene.shading;
    ui.horizontal(|ui| {
        ui.label("interpolation");
        ui.radio_value(
            &mut shading.interpolation,
            Interpolation::Perspective,
            "perspective",
        );
        ui.radio_value(&mut shading.interpolation, Interpolation::Affine, "affine");
    });
    ui.checkbox(&mut shading.renormalize, "renormalize the Phong normal");
    ui.checkbox(
        &mut settings.scene.lighting.gate_specular,
        "specular only where n.l > 0",
    );
    ui.checkbox(&mut shading.cull_back_faces, "cull back faces");
    ui.horizontal(|ui| {
        ui.label("gamma");
        ui.radio_value(&mut settings.scene.lighting.gamma, Gamma::Srgb, "sRGB");
        ui.radio_value(
            &mut settings.scene.lighting.gamma,
            Gamma::None,
            "none (linear)",
        );
    });
}

pub fn overlays_ui(ui: &mut Ui, overlays: &mut Overlays) {
    let Overlays {
        wireframe,
        vertex_normals,
        face_normals,
        silhouette,
        exact_outline,
    } = overlays;
    ui.checkbox(wireframe, "wireframe (W)");
    ui.checkbox(vertex_normals, "vertex normals");
    ui.checkbox(face_normals, "face normals");
    ui.checkbox(silhouette, "silhouette edges");
    ui.checkbox(exact_outline, "exact outline (spheres)");
}

pub fn panels_ui(
    ui: &mut Ui,
    panels: &mut [PanelSettings; 3],
    fourth: &mut FourthPanel,
    has_reference: bool,
) {
    for (i, panel) in panels.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            ui.label(format!("panel {}", i + 1));
            ComboBox::from_id_salt(("panel mode", i))
                .selected_text(panel.mode.label())
                .show_ui(ui, |ui| {
                    for mode in ShadingMode::RASTERIZED {
                        ui.selectable_value(&mut panel.mode, mode, mode.label());
                    }
                });
            ComboBox::from_id_salt(("panel model", i))
                .selected_text(match panel.model {
                    IlluminationModel::Phong => "Phong",
                    IlluminationModel::BlinnPhong => "Blinn-Phong",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut panel.model, IlluminationModel::Phong, "Phong");
                    ui.selectable_value(
                        &mut panel.model,
                        IlluminationModel::BlinnPhong,
                        "Blinn-Phong",
                    );
                });
            ComboBox::from_id_salt(("panel interpolation", i))
                .selected_text(match panel.interpolation {
                    None => "scene's",
                    Some(Interpolation::Perspective) => "perspective",
                    Some(Interpolation::Affine) => "affine",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut panel.interpolation, None, "scene's");
                    ui.selectable_value(
                        &mut panel.interpolation,
                        Some(Interpolation::Perspective),
                        "perspective",
                    );
                    ui.selectable_value(
                        &mut panel.interpolation,
                        Some(Interpolation::Affine),
                        "affine",
                    );
                });
        });
    }
    ui.add_enabled_ui(true, |ui| {
        ComboBox::from_label("fourth panel")
            .selected_text(match fourth {
                FourthPanel::Hidden => "hidden".to_string(),
                FourthPanel::Reference => "analytic reference".to_string(),
                FourthPanel::Error(i) => format!("error of panel {}", *i + 1),
                FourthPanel::Derivative(i) => format!("derivative of panel {}", *i + 1),
                FourthPanel::NormalError => "normal error".to_string(),
                FourthPanel::Scanline { .. } => "scanline (textbook)".to_string(),
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(fourth, FourthPanel::Hidden, "hidden");
                if has_reference {
                    ui.selectable_value(fourth, FourthPanel::Reference, "analytic reference");
                    for i in 0..3 {
                        ui.selectable_value(
                            fourth,
                            FourthPanel::Error(i),
                            format!("error of panel {}", i + 1),
                        );
                    }
                }
                for i in 0..3 {
                    ui.selectable_value(
                        fourth,
                        FourthPanel::Derivative(i),
                        format!("derivative of panel {} (exaggerate)", i + 1),
                    );
                }
                if has_reference {
                    ui.selectable_value(fourth, FourthPanel::NormalError, "normal error (degrees)");
                }
                ui.selectable_value(
                    fourth,
                    FourthPanel::Scanline { rotated: false },
                    "scanline (textbook), first polygon",
                );
                ui.selectable_value(
                    fourth,
                    FourthPanel::Scanline { rotated: true },
                    "scanline, rotated 90 deg",
                );
            });
    })
    .response
    .on_disabled_hover_text(
        "only meshes that approximate an exact surface (spheres, torus) have a reference",
    );
}

pub fn view_ui(ui: &mut Ui, settings: &mut Settings, actions: &mut Actions) {
    ui.add(Slider::new(&mut settings.ui_scale, 0.75..=2.5).text("UI scale"));
    ui.checkbox(&mut settings.presentation, "presentation mode (P)");
    ui.horizontal(|ui| {
        ui.label("export size");
        for scale in [1, 2, 4] {
            ui.radio_value(&mut settings.export_scale, scale, format!("{scale}x"));
        }
    });
    ui.horizontal(|ui| {
        actions.export_png |= ui.button("Export PNG... (Ctrl+S)").clicked();
    });
    ui.horizontal(|ui| {
        actions.open_scene |= ui.button("Open scene...").clicked();
        actions.save_scene |= ui.button("Save scene...").clicked();
    });
    actions.reset_defaults |= ui.button("Reset to defaults").clicked();
}
