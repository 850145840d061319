//! The Shader lab in the viewer, driven with egui_kittest (no window, no GPU: the path of a
//! machine without an adapter). What it proves: an exercise opens with its text, starter
//! and a "My shader" panel; a shader that does not compile shows its message with the line
//! marked and the last program that compiled is kept; an edit that compiles makes a new
//! program; without a GPU the lab and the custom panel say that custom shaders need one,
//! and the panel shows its mode instead; the text is kept in the settings.

use std::sync::{Arc, Mutex};

use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::lab::exercises::EXERCISES;
use shadelab::viewer::settings::{FourthPanel, Settings};
use shadelab::viewer::{ViewArgs, ViewerApp};

fn harness(exercise: usize) -> Harness<'static, ViewerApp> {
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(move |cc| {
            let args = ViewArgs {
                exercise: Some(exercise),
                ..ViewArgs::default()
            };
            ViewerApp::new(cc, args, Arc::new(Mutex::new(None)))
        });
    harness.run_steps(3);
    harness
}

fn generation(harness: &Harness<'_, ViewerApp>) -> Option<u64> {
    harness
        .state()
        .state
        .lab_program
        .as_ref()
        .map(|p| p.generation)
}

#[test]
fn an_exercise_opens_with_its_text_its_starter_and_a_custom_panel() {
    let harness = harness(3);
    let exercise = &EXERCISES[2];
    let settings = &harness.state().state.settings;
    assert!(settings.shader_lab.open);
    assert_eq!(settings.shader_lab.exercise, Some(3));
    assert_eq!(settings.shader_lab.sources, exercise.starter());
    assert!(
        matches!(settings.fourth_panel, FourthPanel::Panel(p) if p.custom),
        "the student's shader is the fourth panel"
    );
    harness.get_by_label(exercise.text);
    harness.get_by_label("My shader");
    assert!(generation(&harness).is_some(), "the starter compiled");
}

#[test]
fn a_broken_edit_marks_its_line_and_keeps_the_last_program() {
    let mut harness = harness(1);
    let before = generation(&harness).expect("the starter compiled");
    harness.state_mut().state.settings.shader_lab.sources.fragment =
        "layout(location = 0) in vec3 color;\nlayout(location = 0) out vec4 frag_color;\nvoid main() {\n    frag_color = encode(colour);\n}\n"
            .into();
    harness.run_steps(3);
    assert_eq!(
        generation(&harness),
        Some(before),
        "the last good program is kept"
    );
    let status = harness.state().state.status.clone().unwrap_or_default();
    assert!(status.contains("fragment shader, line 4"), "{status}");
    assert!(
        harness
            .get_all_by_label_contains("fragment shader, line 4")
            .count()
            >= 1,
        "the error is in the window"
    );
    // The editor shows the fragment shader with its line 4 marked.
    harness.get_by_label("Fragment shader").click();
    harness.run_steps(2);
    assert!(
        harness.get_all_by_label_contains("▶  4").count() >= 1,
        "line 4 is marked in the editor's margin"
    );
}

#[test]
fn an_edit_that_compiles_makes_a_new_program() {
    let mut harness = harness(1);
    let before = generation(&harness).expect("the starter compiled");
    let solution = EXERCISES[0].solution();
    harness.state_mut().state.settings.shader_lab.sources = solution.clone();
    harness.run_steps(3);
    let after = generation(&harness).expect("the solution compiled");
    assert!(after > before, "a new program: {before} -> {after}");
    assert!(
        harness
            .state()
            .state
            .status
            .as_deref()
            .is_none_or(|s| !s.contains("line"))
    );
    // The text is what the settings keep, so a restart keeps it.
    let saved = serde_json::to_string(&harness.state().state.settings).unwrap();
    let restored: Settings = serde_json::from_str(&saved).unwrap();
    assert_eq!(restored.shader_lab.sources, solution);
}

#[test]
fn without_a_gpu_the_lab_and_the_custom_panel_say_so() {
    let harness = harness(2);
    assert!(!harness.state().uses_gpu(), "kittest has no wgpu here");
    assert!(
        harness
            .get_all_by_label_contains("custom shaders need a GPU adapter")
            .count()
            >= 1,
        "the lab window says why it draws nothing"
    );
    let caption = harness.state().cpu_panel_caption(3).unwrap_or_default();
    assert!(
        caption.contains("custom shaders need a GPU adapter: showing Phong"),
        "the custom panel shows its mode and says why: {caption}"
    );
}

/// An export that shows a custom panel carries the student's two sources in the PNG, so a
/// figure says what drew it (the panel itself shows its mode here, without a GPU).
#[test]
fn an_export_with_a_custom_panel_embeds_its_shaders() {
    let mut harness = harness(2);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lab.png");
    harness
        .state_mut()
        .export_comparison(&path, 1)
        .expect("export");
    let bytes = std::fs::read(&path).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains(shadelab::png_file::VERTEX_KEYWORD));
    assert!(text.contains(shadelab::png_file::FRAGMENT_KEYWORD));
    assert!(
        text.contains("Exercise 2: the specular term"),
        "the fragment shader's own text is embedded"
    );
}

/// A scene saved while a panel draws the student's shader carries the shader
/// (`[shader_lab]`); opening that scene gives the lab the shader back and shows it.
#[test]
fn a_saved_scene_keeps_the_students_shader() {
    let mut harness = harness(4);
    let solution = EXERCISES[3].solution();
    harness.state_mut().state.settings.shader_lab.sources = solution.clone();
    harness.run_steps(2);
    let text = harness.state().state.scene_to_save().to_toml_string();
    assert!(text.contains("[shader_lab]"), "{text}");
    let mut fresh = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|cc| ViewerApp::new(cc, ViewArgs::default(), Arc::new(Mutex::new(None))));
    fresh.run_steps(2);
    fresh.state_mut().state.open_scene_text("saved.toml", &text);
    fresh.run_steps(3);
    let state = &fresh.state().state;
    assert_eq!(state.settings.shader_lab.sources, solution);
    assert!(
        state.settings.scene.shader_lab.is_none(),
        "the scene on screen carries none"
    );
    assert!(
        matches!(state.settings.fourth_panel, FourthPanel::Panel(p) if p.custom),
        "the shader is shown"
    );
    assert!(
        state.lab_program.is_some(),
        "and compiled, with the lab window closed"
    );
}
