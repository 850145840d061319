//! The side panel's Panels group: what each panel shows (mode, illumination model,
//! interpolation, normals, normal error), the fourth panel, the arrangement, and the A/B
//! panel's difference, wipe or flicker. Like [`super::controls`], each `*_ui` function
//! edits the settings in place.

use eframe::egui::{self, ComboBox, Ui};
use shading_core::illumination::IlluminationModel;
use shading_core::normals::NormalWeighting;
use shading_core::shading::{Interpolation, ShadingMode};

use super::settings::{Arrangement, ExactSurface, FourthPanel, PanelSettings, Settings};

/// The A/B panel: difference (with its range, shared by every difference panel), wipe
/// (with its split) or flicker (`X`).
pub fn ab_ui(ui: &mut Ui, settings: &mut Settings) {
    use super::settings::AbShow;
    ui.horizontal(|ui| {
        ui.label("A/B");
        ui.radio_value(&mut settings.ab_show, AbShow::Difference, "difference");
        ui.radio_value(&mut settings.ab_show, AbShow::Wipe, "wipe");
        ui.radio_value(&mut settings.ab_show, AbShow::Flicker, "flicker (X)");
    });
    match settings.ab_show {
        AbShow::Difference => {
            ui.add(
                egui::Slider::new(&mut settings.difference_range_codes, 1.0..=128.0)
                    .logarithmic(true)
                    .clamping(egui::SliderClamping::Edits)
                    .text("difference range (codes)"),
            );
        }
        AbShow::Wipe => {
            ui.add(
                egui::Slider::new(&mut settings.ab_wipe, 0.0..=1.0)
                    .clamping(egui::SliderClamping::Edits)
                    .text("wipe: A left of the line"),
            );
        }
        AbShow::Flicker => {
            let shown = if settings.ab_flicker_b { "B" } else { "A" };
            if ui.button(format!("showing {shown}: switch (X)")).clicked() {
                settings.ab_flicker_b = !settings.ab_flicker_b;
            }
        }
    }
}

/// Panels in one row, two rows, or whichever keeps them squarer (exports follow).
pub fn arrangement_ui(ui: &mut Ui, arrangement: &mut Arrangement) {
    ComboBox::from_label("arrangement")
        .selected_text(arrangement.label())
        .show_ui(ui, |ui| {
            for a in super::settings::Arrangement::ALL {
                ui.selectable_value(arrangement, a, a.label());
            }
        });
}

/// One shaded panel's settings on one line: mode, illumination model, interpolation,
/// normals, and (for meshes with an analytic surface) its normal-error view.
fn panel_row(ui: &mut Ui, i: usize, panel: &mut PanelSettings, exact: ExactSurface) {
    ui.horizontal_wrapped(|ui| {
        ui.label(format!("panel {}", i + 1));
        ComboBox::from_id_salt(("panel mode", i))
            .selected_text(panel.mode.label())
            .show_ui(ui, |ui| {
                for mode in ShadingMode::RASTERIZED {
                    ui.selectable_value(&mut panel.mode, mode, mode.label());
                }
            });
        ComboBox::from_id_salt(("panel model", i))
            .selected_text(panel.model.label())
            .show_ui(ui, |ui| {
                for model in IlluminationModel::ALL {
                    ui.selectable_value(&mut panel.model, model, model.label());
                }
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
        ComboBox::from_id_salt(("panel normals", i))
            .selected_text(
                panel
                    .normals
                    .map_or("scene's normals", NormalWeighting::title),
            )
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut panel.normals, None, "scene's normals");
                for w in NormalWeighting::ALL {
                    ui.selectable_value(&mut panel.normals, Some(w), w.label());
                }
            });
        if exact == ExactSurface::Analytic {
            ui.checkbox(&mut panel.normal_error, "normal error");
        }
        ui.checkbox(&mut panel.custom, "my shader")
            .on_hover_text("draw this panel with the Shader lab's GLSL (the last that compiled)");
    });
}

/// What the reference panel shows, by the kind of exact surface.
fn reference_name(exact: ExactSurface) -> &'static str {
    match exact {
        ExactSurface::Patches => "reference (the Bezier patches)",
        _ => "analytic reference",
    }
}

pub fn panels_ui(
    ui: &mut Ui,
    panels: &mut [PanelSettings; 3],
    fourth: &mut FourthPanel,
    exact: ExactSurface,
) {
    for (i, panel) in panels.iter_mut().enumerate() {
        panel_row(ui, i, panel, exact);
    }
    if let FourthPanel::Panel(panel) = fourth {
        panel_row(ui, 3, panel, exact);
    }
    ui.add_enabled_ui(true, |ui| {
        ComboBox::from_label("fourth panel")
            .selected_text(match fourth {
                FourthPanel::Hidden => "hidden".to_string(),
                FourthPanel::Reference => reference_name(exact).to_string(),
                FourthPanel::Error(i) => format!("error of panel {}", *i + 1),
                FourthPanel::Derivative(i) => format!("derivative of panel {}", *i + 1),
                FourthPanel::NormalError => "normal error".to_string(),
                FourthPanel::Scanline { .. } => "scanline (textbook)".to_string(),
                FourthPanel::Difference(a, b) => format!("panel {} - panel {}", *a + 1, *b + 1),
                FourthPanel::Panel(_) => "a fourth shaded panel".to_string(),
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(fourth, FourthPanel::Hidden, "hidden");
                if FourthPanel::Reference.available(exact) {
                    ui.selectable_value(fourth, FourthPanel::Reference, reference_name(exact));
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
                if FourthPanel::NormalError.available(exact) {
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
                for (a, b) in [(1, 2), (2, 1), (0, 1), (0, 2)] {
                    ui.selectable_value(
                        fourth,
                        FourthPanel::Difference(a, b),
                        format!("difference: panel {} - panel {}", a + 1, b + 1),
                    );
                }
                if !matches!(fourth, FourthPanel::Panel(_))
                    && ui
                        .selectable_label(false, "a fourth shaded panel (its own settings)")
                        .clicked()
                {
                    *fourth = FourthPanel::Panel(PanelSettings::default());
                }
            });
    })
    .response
    .on_disabled_hover_text(
        "only meshes that approximate an exact surface (spheres, torus) have a reference",
    );
}
