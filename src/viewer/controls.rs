//! The side panel's groups of controls: mesh, normals, lights, material, rendering,
//! overlays and view (the Panels group is [`super::panel_controls`]). Each is a `*_ui` function that edits the settings in place
//! (the state compares before and after to decide what to rebuild) and pushes a
//! [`Command`] for what only the app can do (dialogs, export). A value is written only
//! when its control is used: a scene whose values lie outside a slider's range stays as
//! typed until the user moves that slider.

use eframe::egui::{self, ComboBox, Slider, Ui};
use shading_core::color::Gamma;
use shading_core::glam::Vec3;
use shading_core::illumination::{IlluminationModel, Light, LightKind};
use shading_core::normals::NormalWeighting;
use shading_core::scene::{MeshKind, MeshSpec, NormalMatrix};
use shading_core::shading::Interpolation;

use shading_core::warning::MeshWarning;

use super::commands::Command;
use super::settings::{Overlays, Settings};

/// The most lights the viewer offers (as many as the GPU path evaluates).
pub const MAX_LIGHTS: usize = shading_gpu::uniforms::MAX_LIGHTS;

/// A slider that clamps only what the user enters, never the value it is shown.
fn slider<Num: egui::emath::Numeric>(
    value: &mut Num,
    range: std::ops::RangeInclusive<Num>,
) -> Slider<'_> {
    Slider::new(value, range).clamping(egui::SliderClamping::Edits)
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
    let changed = ui
        .horizontal(|ui| {
            let picked = ui
                .color_edit_button_rgb(&mut color)
                .on_hover_text(format!("{label}: colour (linear RGB)"))
                .changed();
            let slid = ui
                .add(slider(&mut new_intensity, 0.0..=max_intensity).text(label))
                .changed();
            picked || slid
        })
        .inner;
    // Written only when edited: shown, the value keeps its last bits.
    if changed {
        *value = Vec3::from_array(color) * new_intensity;
    }
}

pub fn mesh_ui(
    ui: &mut Ui,
    mesh: &mut MeshSpec,
    commands: &mut Vec<Command>,
    warnings: &[MeshWarning],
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
            ui.add(slider(&mut mesh.stacks, 2..=64).text("stacks"));
            ui.add(slider(&mut mesh.slices, 3..=128).text("slices"));
        }
        MeshKind::Icosphere => {
            ui.add(slider(&mut mesh.subdivisions, 0..=7).text("subdivision level"));
        }
        MeshKind::IrregularSphere => {
            ui.add(slider(&mut mesh.subdivisions, 0..=7).text("subdivision level"));
            ui.add(slider(&mut mesh.jitter, 0.0..=0.45).text("jitter (edge lengths)"));
            ui.add(slider(&mut mesh.seed, 1..=99).text("seed"));
        }
        MeshKind::Torus => {
            ui.add(slider(&mut mesh.major_segments, 3..=128).text("ring segments"));
            ui.add(slider(&mut mesh.minor_segments, 3..=128).text("tube segments"));
            ui.add(slider(&mut mesh.minor_radius, 0.05..=0.9).text("tube radius"));
        }
        MeshKind::Cylinder => {
            ui.add(slider(&mut mesh.segments, 3..=128).text("segments"));
            ui.checkbox(&mut mesh.caps, "end caps (n-gons)");
        }
        MeshKind::Cube => {
            let mut size = mesh.size.unwrap_or(1.5);
            if ui
                .add(slider(&mut size, 0.2..=3.0).text("edge length"))
                .changed()
            {
                mesh.size = Some(size);
            }
            ui.weak("crease angle below 90 deg makes it hard");
        }
        MeshKind::Plane => {
            ui.add(slider(&mut mesh.subdivisions_per_side, 1..=64).text("quads per side"));
        }
        MeshKind::Corrugated => {
            ui.add(slider(&mut mesh.folds, 2..=32).text("folds"));
            ui.add(slider(&mut mesh.fold_height, 0.0..=1.0).text("fold height"));
        }
        MeshKind::TJunction => {
            let mut weld = mesh.weld.unwrap_or(false);
            if ui
                .checkbox(&mut weld, "weld the T-junction vertex")
                .changed()
            {
                mesh.weld = Some(weld);
            }
        }
        MeshKind::Quad => {
            ui.horizontal(|ui| {
                ui.label("diagonal");
                ui.radio_value(&mut mesh.diagonal, 0, "A-C");
                ui.radio_value(&mut mesh.diagonal, 1, "B-D");
            });
        }
        MeshKind::Teapot => {
            ui.add(
                slider(&mut mesh.tessellation, 1..=64)
                    .logarithmic(true)
                    .text("segments per patch side"),
            );
            let mut weld = mesh.weld.unwrap_or(true);
            if ui
                .checkbox(&mut weld, "share vertices across patch borders")
                .changed()
            {
                mesh.weld = Some(weld);
            }
            ui.weak(format!(
                "Newell's 32 Bezier patches: {} quads",
                32 * mesh.tessellation * mesh.tessellation
            ));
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
                    .clamp_existing_to_range(false)
                    .prefix(format!("{axis} ")),
            );
        }
    });
    ui.checkbox(&mut mesh.flip_winding, "flipped winding (mistake)");
    ui.horizontal(|ui| {
        if ui
            .button("Open OBJ...")
            .on_hover_text("or drop an .obj file on the window")
            .clicked()
        {
            commands.push(Command::OpenObjDialog);
        }
        if ui.button("Frame (F)").clicked() {
            commands.push(Command::FrameMesh);
        }
    });
    if let Some(error) = error {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 100), error);
    }
    for w in warnings {
        // `w` is a typed `MeshWarning`; its words are its `Display`.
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
        slider(&mut mesh.crease_angle_deg, 0.0..=180.0)
            .text("crease angle")
            .suffix(" deg"),
    )
    .on_hover_text("faces meeting at more than this angle do not share a vertex normal");
}

/// Azimuth and elevation (degrees) and distance of an offset (a point seen from the
/// camera's target).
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

/// The ambient light and every light. A point light's azimuth, elevation and distance are
/// measured from `target` (the camera's), so that a scene far from the origin is lit from
/// where its sliders say.
pub fn lights_ui(ui: &mut Ui, ambient: &mut Vec3, lights: &mut Vec<Light>, target: Vec3) {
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
            light.position - target
        } else {
            -light.direction
        };
        let (mut azimuth, mut elevation, mut distance) = spherical(from);
        let mut changed = ui
            .add(
                slider(&mut azimuth, -180.0..=180.0)
                    .text("azimuth")
                    .suffix(" deg"),
            )
            .changed();
        changed |= ui
            .add(
                slider(&mut elevation, -89.0..=89.0)
                    .text("elevation")
                    .suffix(" deg"),
            )
            .changed();
        if light.kind == LightKind::Point {
            changed |= ui
                .add(
                    slider(&mut distance, 0.2..=20.0)
                        .logarithmic(true)
                        .text("distance"),
                )
                .changed();
        }
        if changed {
            match light.kind {
                LightKind::Point => {
                    light.position = target + from_spherical(azimuth, elevation, distance);
                }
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
            position: target + from_spherical(azimuth, 35.0, 4.0),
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
        slider(&mut m.shininess, 1.0..=1000.0)
            .logarithmic(true)
            .text("shininess h"),
    );
    let mut model = settings.scene.lighting.model;
    ComboBox::from_label("illumination model (all panels)")
        .selected_text(model.label_with_term())
        .show_ui(ui, |ui| {
            ui.selectable_value(
                &mut model,
                IlluminationModel::Phong,
                IlluminationModel::Phong.label_with_term(),
            );
            ui.selectable_value(
                &mut model,
                IlluminationModel::BlinnPhong,
                IlluminationModel::BlinnPhong.label_with_term(),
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

pub fn view_ui(ui: &mut Ui, settings: &mut Settings, commands: &mut Vec<Command>) {
    ui.add(slider(&mut settings.ui_scale, 0.75..=2.5).text("UI scale"));
    ui.checkbox(&mut settings.presentation, "presentation mode (P)");
    ui.horizontal(|ui| {
        ui.label("export size");
        for scale in [1, 2, 4] {
            ui.radio_value(&mut settings.export_scale, scale, format!("{scale}x"));
        }
    });
    ui.checkbox(
        &mut settings.export_transparent,
        "transparent background (RGBA; mesh and labels opaque)",
    );
    if !cfg!(target_arch = "wasm32") {
        let folder = settings.export_folder.as_ref().map_or_else(
            || "the current folder".to_string(),
            |f| f.display().to_string(),
        );
        ui.checkbox(&mut settings.export_asks_where, "ask where to save")
            .on_hover_text(format!("off: a new file in {folder}, without a dialog"));
    }
    let mut button = |ui: &mut Ui, label: &str, command: Command| {
        if ui.button(label).clicked() {
            commands.push(command);
        }
    };
    ui.horizontal(|ui| {
        button(ui, "Export PNG... (Ctrl+S)", Command::ExportPng);
        if cfg!(target_arch = "wasm32") {
            ui.add_enabled(false, egui::Button::new("Record animation..."))
                .on_disabled_hover_text(
                    "not in the browser: recording renders on a thread (run shadelab animate)",
                );
        } else {
            button(ui, "Record animation...", Command::OpenRecord);
        }
    });
    ui.horizontal(|ui| {
        button(ui, "Open scene...", Command::OpenSceneDialog);
        button(ui, "Save scene...", Command::SaveSceneDialog);
    });
    button(ui, "Reset to defaults", Command::ResetDefaults);
}
