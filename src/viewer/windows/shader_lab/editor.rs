//! The Shader lab's editors: tabs for the two shaders, the given prelude and the target's
//! built-in GLSL; line numbers with the error's line marked; GLSL highlighted as the C
//! family it belongs to.

use eframe::egui::{self, Color32, RichText};
use egui_extras::syntax_highlighting::{CodeTheme, highlight};
use shading_gpu::glsl::twins::builtin_glsl;
use shading_gpu::glsl::{CompileError, PRELUDE_GLSL, Stage, VERTEX_INPUTS};

use crate::viewer::settings::LabSettings;

/// What the editor area shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum Tab {
    #[default]
    Vertex,
    Fragment,
    /// shadelab.glsl, read-only.
    Prelude,
    /// The target's built-in GLSL, read-only.
    Builtin,
}

/// The editors; returns whether the text changed.
pub(super) fn editor_ui(
    ui: &mut egui::Ui,
    selected: &mut Tab,
    lab: &mut LabSettings,
    error: Option<&CompileError>,
) -> bool {
    // The editor is named by its tab, for screen readers.
    let tab_label = ui
        .horizontal(|ui| {
            let mut chosen = None;
            for (tab, name) in [
                (Tab::Vertex, "Vertex shader"),
                (Tab::Fragment, "Fragment shader"),
                (Tab::Prelude, "shadelab.glsl (given)"),
                (Tab::Builtin, "Built-in GLSL"),
            ] {
                let response = ui.selectable_value(selected, tab, name);
                if *selected == tab {
                    chosen = Some(response.id);
                }
            }
            chosen
        })
        .inner
        .unwrap_or(ui.scope_id());
    if let Some(e) = error {
        ui.colored_label(Color32::from_rgb(240, 110, 90), e.to_string());
    } else {
        ui.label("Compiles as you type; Ctrl+Enter compiles at once.");
    }
    let inputs = VERTEX_INPUTS
        .iter()
        .map(|i| format!("{} {}", i.location, i.name))
        .collect::<Vec<_>>()
        .join(", ");
    let builtin = builtin_glsl(lab.target.mode());
    let builtin_text;
    let (text, editable, stage): (&mut dyn egui::TextBuffer, bool, Option<Stage>) = match *selected
    {
        Tab::Vertex => (&mut lab.sources.vertex, true, Some(Stage::Vertex)),
        Tab::Fragment => (&mut lab.sources.fragment, true, Some(Stage::Fragment)),
        Tab::Prelude => (&mut { PRELUDE_GLSL }, false, None),
        Tab::Builtin => {
            builtin_text = builtin.map_or_else(String::new, |p| {
                format!(
                    "// {}\n{}\n// {}\n{}",
                    p.vertex_file, p.vertex, p.fragment_file, p.fragment
                )
            });
            (&mut builtin_text.as_str(), false, None)
        }
    };
    if stage == Some(Stage::Vertex) {
        ui.small(format!(
            "Vertex inputs (vec3; 0 to 3 in world space, 4 and 5 in object space): {inputs}."
        ));
    }
    if *selected == Tab::Builtin {
        ui.small(format!(
            "{} as GLSL; CPU twin: {} in shading-core (raster/shaders.rs); equation: I = I_E + k_A I_A + Σ k_D I_D (n·l) + k_S I_S (v·r)^h",
            lab.target.label(),
            match lab.target.mode() {
                shading_core::shading::ShadingMode::Flat => "FlatShader",
                shading_core::shading::ShadingMode::Gouraud => "GouraudShader",
                _ => "PhongShader",
            }
        ));
    }
    let error_line = error
        .filter(|e| Some(e.stage) == stage)
        .and_then(|e| e.line);
    let mut changed = false;
    // Lines are never wrapped, so that each stays beside its number: long ones scroll.
    egui::ScrollArea::both()
        .id_salt(("shader lab editor", *selected as u8))
        .max_height(ui.available_height().max(120.0))
        .show(ui, |ui| {
            ui.horizontal_top(|ui| {
                let lines = text.as_str().lines().count().max(1);
                let numbers: String = (1..=lines)
                    .map(|n| {
                        if Some(n as u32) == error_line {
                            format!("▶{n:>3}\n")
                        } else {
                            format!("{n:>4}\n")
                        }
                    })
                    .collect();
                ui.add(
                    egui::Label::new(RichText::new(numbers).monospace().color(
                        if error_line.is_some() {
                            Color32::from_rgb(240, 130, 110)
                        } else {
                            Color32::GRAY
                        },
                    ))
                    .selectable(false),
                );
                // GLSL is highlighted as the C family it belongs to (comments,
                // numbers, keywords such as float, int, if, for, return, struct).
                let mut layouter = |ui: &egui::Ui, text: &dyn egui::TextBuffer, _wrap: f32| {
                    let theme = CodeTheme::from_style(ui.style());
                    let mut job = highlight(ui.ctx(), ui.style(), &theme, text.as_str(), "c");
                    job.wrap.max_width = f32::INFINITY;
                    ui.fonts_mut(|f| f.layout_job(job))
                };
                let editor = egui::TextEdit::multiline(text)
                    .code_editor()
                    .layouter(&mut layouter)
                    .interactive(editable)
                    .desired_width(ui.available_width())
                    .desired_rows(24);
                changed = ui.add(editor).labelled_by(tab_label).changed();
            });
        });
    changed
}
