//! The viewer driven through its UI with egui_kittest (no window, no GPU: the panels are
//! drawn by the CPU rasterizer into egui textures, the path a machine without an adapter
//! takes).

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use shadelab::png_file::{read_embedded, read_rgb8};
use shadelab::viewer::settings::Settings;
use shadelab::viewer::{ViewArgs, ViewerApp};

mod common;

fn harness(path: Option<PathBuf>) -> Harness<'static, ViewerApp> {
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(move |cc| {
            // kittest has no storage: the viewer starts from the default settings.
            let args = ViewArgs {
                path,
                screenshot: None,
                ..ViewArgs::default()
            };
            ViewerApp::new(cc, args, Arc::new(Mutex::new(None)))
        });
    harness.run_steps(3);
    harness
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates/shading-core/tests/fixtures/hostile")
        .join(name)
}

#[derive(Debug)]
struct DroppedPath(PathBuf);

impl egui::DroppedFile for DroppedPath {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn starts_on_the_default_scene_with_three_labelled_panels() {
    let harness = harness(None);
    for label in ["Flat", "Gouraud", "Phong"] {
        harness.get_by_label(label);
    }
    let app = harness.state();
    assert!(!app.uses_gpu(), "kittest has no wgpu here: the CPU path");
    assert!(app.renderer_description().contains("CPU rasterizer"));
    assert_eq!(
        app.render_mesh().triangle_count(),
        320,
        "the default icosphere, level 2"
    );
    let keys = app.cpu_panel_keys();
    assert!(
        keys[..3].iter().all(Option::is_some),
        "all three panels were drawn"
    );
}

#[test]
fn changing_a_slider_changes_the_rendered_panels() {
    let mut harness = harness(None);
    let before = harness.state().cpu_panel_keys();
    harness
        .get_by_role_and_label(egui::accesskit::Role::Slider, "shininess h")
        .set_value_accesskit(400.0);
    harness.run_steps(2);
    assert_eq!(
        harness.state().state.settings.scene.material.shininess,
        400.0
    );
    let after = harness.state().cpu_panel_keys();
    for i in 0..3 {
        assert_ne!(before[i], after[i], "panel {i} was not redrawn");
    }
}

#[test]
fn an_idle_viewer_does_not_render_again() {
    let mut harness = harness(None);
    let renders = harness.state().cpu_renders();
    harness.run_steps(5);
    assert_eq!(
        harness.state().cpu_renders(),
        renders,
        "frames without changes re-rendered the panels"
    );
}

#[test]
fn a_hostile_obj_shows_an_error_and_keeps_the_old_mesh() {
    let mut harness = harness(None);
    let triangles = harness.state().render_mesh().triangle_count();
    harness.state_mut().open_path(&fixture("nan.obj"));
    harness.run_steps(2);
    let app = harness.state();
    let error = app.state.error.clone().expect("an error is shown");
    assert!(error.contains("nan.obj"), "{error}");
    assert_eq!(
        app.render_mesh().triangle_count(),
        triangles,
        "the previous mesh is kept"
    );
    assert_ne!(
        app.state.settings.scene.mesh.kind,
        shading_core::scene::MeshKind::Obj
    );
    assert!(
        harness.get_all_by_label_contains("nan.obj").count() >= 1,
        "the error is on screen"
    );
}

#[test]
fn dropping_an_obj_on_the_window_loads_it() {
    let mut harness = harness(None);
    let bunny = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/bunny.obj");
    harness
        .input_mut()
        .dropped_files
        .push(Arc::new(DroppedPath(bunny)));
    harness.run_steps(2);
    let app = harness.state();
    assert_eq!(app.render_mesh().triangle_count(), 3674, "the bunny");
    assert!(app.state.error.is_none(), "{:?}", app.state.error);
}

#[test]
fn a_scene_given_on_the_command_line_is_opened() {
    let torus = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/torus.toml");
    let harness = harness(Some(torus));
    assert_eq!(harness.state().render_mesh().triangle_count(), 24 * 12 * 2);
}

/// An in-memory eframe storage, to round-trip the settings as eframe does.
#[derive(Default)]
struct MemoryStorage(std::collections::HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_string(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

#[test]
fn settings_round_trip_through_persistence_and_survive_missing_fields() {
    let mut settings = Settings::default();
    settings.scene.material.shininess = 123.0;
    settings.overlays.wireframe = true;
    settings.ui_scale = 1.5;
    let mut storage = MemoryStorage::default();
    eframe::set_value(&mut storage, eframe::APP_KEY, &settings);
    let back: Settings = eframe::get_value(&storage, eframe::APP_KEY).expect("settings load back");
    assert_eq!(back, settings);
    // A settings file from an older version, with fields missing, still loads.
    let mut old = MemoryStorage::default();
    eframe::Storage::set_string(&mut old, eframe::APP_KEY, "(ui_scale: 2.0)".into());
    let partial: Settings = eframe::get_value(&old, eframe::APP_KEY).expect("old settings load");
    assert_eq!(partial.ui_scale, 2.0);
    assert_eq!(partial.scene, Settings::default().scene);
}

#[test]
fn exporting_writes_a_labelled_png_with_the_scene_embedded() {
    let mut harness = harness(None);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("export.png");
    let size = harness
        .state_mut()
        .export_comparison(&path, 1)
        .expect("export");
    let image = read_rgb8(&path).unwrap();
    assert_eq!(size, format!("{}x{}", image.width, image.height));
    assert!(
        image.width > 600,
        "three panels side by side: {}x{}",
        image.width,
        image.height
    );
    let (scene, command) = read_embedded(&path).unwrap();
    assert_eq!(command, "compare");
    assert_eq!(scene.mesh, harness.state().state.settings.scene.mesh);
    // Never overwrites: a second export to the same path fails and leaves the file.
    let again = harness.state_mut().export_comparison(&path, 2);
    assert!(again.is_err());
    assert_eq!(read_rgb8(&path).unwrap(), image);
}

#[test]
fn presentation_mode_hides_the_side_panel() {
    let mut harness = harness(None);
    assert!(harness.query_all_by_label("Normals").count() > 0);
    harness.key_press(egui::Key::P);
    harness.run_steps(2);
    assert!(harness.state().state.settings.presentation);
    assert_eq!(
        harness.query_all_by_label("Normals").count(),
        0,
        "the side panel is hidden"
    );
    harness.key_press(egui::Key::P);
    harness.run_steps(2);
    assert!(!harness.state().state.settings.presentation);
}

#[test]
fn the_benchmark_window_measures_live_and_stops_when_asked() {
    let mut harness = harness(None);
    harness.get_by_label("Benchmark").click();
    harness.run_steps(2);
    harness.get_by_label_contains("Run quick").click();
    harness.run_steps(1);
    // The sweep runs on its own thread; wait (bounded) for its first configurations.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    while harness.state().benchmark_progress().0 < 4 {
        assert!(std::time::Instant::now() < deadline, "no progress in 300 s");
        assert!(
            harness.state().benchmark_progress().1,
            "the sweep ended early"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
        harness.run_steps(1);
    }
    // Progress is shown as "k of N", N the size of the quick sweep (45 without a GPU).
    assert!(
        harness.query_by_label_contains(" of 90").is_some()
            || harness.query_by_label_contains(" of 45").is_some()
    );
    harness.get_by_label("Stop").click();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while harness.state().benchmark_progress().1 {
        assert!(
            std::time::Instant::now() < deadline,
            "Stop did not stop the sweep"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
        harness.run_steps(1);
    }
    harness.run_steps(2);
    let (measured, _) = harness.state().benchmark_progress();
    assert!((4..45).contains(&measured), "{measured} configurations");
    harness.get_by_label_contains("stopped after");
    // The plotted mesh can be switched, and the results can be saved (button enabled).
    harness.get_by_label("torus").click();
    harness.run_steps(2);
    assert!(
        !harness
            .get_by_label("Save results...")
            .accesskit_node()
            .is_disabled()
    );
}

/// The default scene moved `offset` from the origin, lit by a point light about 10 units
/// from the sphere, on its left (so light from the wrong side shows at once).
fn scene_at(offset: f32) -> shading_core::scene::Scene {
    use shading_core::glam::Vec3;
    let mut scene = shadelab::viewer::settings::default_scene();
    let shift = Vec3::new(offset, 0.0, 0.0);
    scene.mesh.center = shift;
    scene.camera.eye += shift;
    scene.camera.target += shift;
    scene.lights[0].position = shift + Vec3::new(-7.0, 5.0, 5.0);
    scene
}

/// One render path: each of the viewer's panels, pixel for pixel, is what `shadelab
/// render` writes for the scene the viewer would save, at the panel's size, with the
/// field of view widened by the documented rule for tall panels
/// (`view::panel_fov_y_deg`). Checked for a scene 1e5 units from the origin (before the
/// viewer used the floating origin, about 71% of such a panel's pixels were within 2
/// codes of the command line's) and for the same scene at the origin.
#[test]
fn viewer_panels_equal_shadelab_render_near_and_far_from_the_origin() {
    use shadelab::viewer::view::panel_fov_y_deg;
    for offset in [0.0, 1e5] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scene.toml");
        std::fs::write(&path, scene_at(offset).to_toml_string()).unwrap();
        let mut harness = harness(Some(path));
        // One row, so that the panels are tall and the field-of-view rule is exercised.
        harness.state_mut().state.settings.arrangement =
            shadelab::viewer::settings::Arrangement::Row;
        harness.run_steps(3);
        let app = harness.state();
        assert!(app.state.error.is_none(), "{:?}", app.state.error);
        assert_eq!(
            app.state.scene_to_save().lights,
            scene_at(offset).lights,
            "opening the scene kept its light to the last bit"
        );
        for (i, mode) in ["flat", "gouraud", "phong"].into_iter().enumerate() {
            let panel = app.cpu_panel_pixels(i).expect("a CPU panel").clone();
            let (w, h) = (panel.width, panel.height);
            assert!(h > w, "kittest's panels are tall: {w}x{h}");
            let mut saved = app.state.scene_to_save();
            saved.camera.fov_y_deg = panel_fov_y_deg(saved.camera.fov_y_deg, w as f32 / h as f32);
            let scene_path = dir.path().join(format!("{mode}.toml"));
            std::fs::write(&scene_path, saved.to_toml_string()).unwrap();
            let out = dir.path().join(format!("{mode}.png"));
            let status = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
                .args(["render", "--renderer", "cpu", "--mode", mode])
                .args(["--width", &w.to_string(), "--height", &h.to_string()])
                .arg(&scene_path)
                .arg("-o")
                .arg(&out)
                .output()
                .unwrap();
            assert!(status.status.success(), "{status:?}");
            let cli = read_rgb8(&out).unwrap();
            let differing = panel
                .pixels
                .chunks_exact(3)
                .zip(cli.pixels.chunks_exact(3))
                .filter(|(a, b)| a != b)
                .count();
            let background = panel.get(0, 0);
            let lit = panel
                .pixels
                .chunks_exact(3)
                .filter(|p| **p != background)
                .count();

            println!(
                "offset {offset}: panel {mode} {w}x{h}, {differing} pixels differ from shadelab render, {lit} lit"
            );
            assert_eq!(differing, 0, "panel {mode} at offset {offset}");
            assert!(lit > (w * h / 20) as usize, "the sphere is drawn and lit");
        }
        // Lit from the left, as the light is placed: the left half is the brighter.
        let phong = app.cpu_panel_pixels(2).unwrap();
        let half = |left: bool| -> u64 {
            (0..phong.height)
                .flat_map(|y| (0..phong.width).map(move |x| (x, y)))
                .filter(|(x, _)| (*x < phong.width / 2) == left)
                .map(|(x, y)| u64::from(phong.get(x, y)[0]))
                .sum()
        };
        assert!(
            half(true) > half(false),
            "offset {offset}: lit from the wrong side"
        );
    }
}

/// Showing a scene never edits it: values outside the controls' ranges (a light straight
/// above the target and 50 units away, shininess 5000, a scale of 0.01 and 50, a diffuse
/// colour of intensity 17.3, a camera off the orbit's poles limit) stay as typed, to the
/// last bit, until the user moves their control.
#[test]
fn showing_a_scene_leaves_every_value_as_typed() {
    use shading_core::glam::Vec3;
    let mut scene = scene_at(1e5);
    scene.lights[0].position = scene.camera.target + Vec3::new(0.0, 50.0, 0.0);
    scene.lights.push(shading_core::illumination::Light {
        position: scene.camera.target + Vec3::new(0.1, -0.2, 33.3),
        ..Default::default()
    });
    scene.material.shininess = 5000.0;
    scene.mesh.scale = Vec3::new(0.01, 50.0, 1.0);
    scene.material.diffuse = Vec3::new(17.3, 0.1, 0.123_456_7);
    scene.camera.eye = scene.camera.target + Vec3::new(0.0, 3.0, 0.001);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, scene.to_toml_string()).unwrap();
    let mut harness = harness(Some(path.clone()));
    harness.run_steps(3);
    let loaded = shading_core::scene::Scene::load(&path).unwrap();
    let mut shown = harness.state().state.scene_to_save();
    shown.source = loaded.source.clone();
    assert_eq!(shown, loaded);
}

/// A window resized to almost nothing, with every fourth panel, draws without a panic and
/// keeps its state.
#[test]
fn a_tiny_window_with_any_fourth_panel_does_not_panic() {
    use shadelab::viewer::settings::FourthPanel;
    let mut harness = Harness::builder()
        .with_size(egui::vec2(40.0, 30.0))
        .build_eframe(|cc| ViewerApp::new(cc, ViewArgs::default(), Arc::new(Mutex::new(None))));
    for fourth in [
        FourthPanel::Reference,
        FourthPanel::Error(1),
        FourthPanel::Derivative(0),
        FourthPanel::NormalError,
        FourthPanel::Scanline { rotated: true },
    ] {
        harness.state_mut().state.settings.fourth_panel = fourth;
        harness.run_steps(2);
        assert_eq!(harness.state().state.settings.fourth_panel, fourth);
        assert!(harness.state().state.error.is_none());
    }
}

/// Every fourth panel draws a non-blank image of its panel's size (on the CPU path), and
/// the error panel's measurement replaces its subtitle.
#[test]
fn every_fourth_panel_draws() {
    use shadelab::viewer::settings::FourthPanel;
    let mut harness = harness(None);
    for fourth in [
        FourthPanel::Reference,
        FourthPanel::Error(1),
        FourthPanel::Derivative(0),
        FourthPanel::NormalError,
        FourthPanel::Scanline { rotated: false },
        FourthPanel::Difference(1, 2),
    ] {
        harness.state_mut().state.settings.fourth_panel = fourth;
        harness.run_steps(2);
        let app = harness.state();
        let image = app
            .cpu_panel_pixels(3)
            .unwrap_or_else(|| panic!("{fourth:?} drew nothing"));
        let viewport = app.layouts()[3].viewport;
        assert_eq!(image.width, viewport.width().round() as u32, "{fourth:?}");
        let background = image.get(0, 0);
        assert!(
            image.pixels.chunks_exact(3).any(|p| p != background),
            "{fourth:?} is blank"
        );
    }
    harness.state_mut().state.settings.fourth_panel = FourthPanel::Error(1);
    harness.run_steps(2);
    harness.get_by_label_contains("RMSE");
}

/// Alt + click at `pos`, and a few frames for the explanation.
fn alt_click(harness: &mut Harness<'static, ViewerApp>, pos: egui::Pos2) {
    let alt = egui::Modifiers::ALT;
    harness.hover_at(pos);
    harness.run_steps(1);
    harness.event(egui::Event::ModifiersChanged(alt));
    for pressed in [true, false] {
        harness.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: alt,
        });
        harness.run_steps(1);
    }
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    harness.run_steps(3);
}

/// Alt + click on a panel pins that pixel: the explain window opens with the equation for
/// every mode, its Phong pixel is the Phong panel's pixel there, exactly, and it is not
/// recomputed while nothing changes; closing the window removes the pin.
#[test]
fn alt_click_explains_the_pixel_in_every_mode() {
    let mut harness = harness(None);
    let viewport = harness.state().layouts()[2].viewport;
    let pos = viewport.center() + egui::vec2(7.0, -11.0);
    alt_click(&mut harness, pos);
    harness.get_by_label("Explain this pixel");
    let app = harness.state();
    let explained = app.explained_pixel().expect("a pixel is pinned").clone();
    let phong = &explained.modes[2];
    assert!(phong.covered, "the pin is on the sphere");
    let image = app.cpu_panel_pixels(2).unwrap();
    assert_eq!([image.width, image.height], explained.size);
    let [x, y] = explained.pixel;
    assert_eq!(
        phong.rgb8,
        image.get(x, y),
        "the explained pixel is the panel's"
    );
    assert!(
        harness
            .query_by_label_contains("each vertex is lit and clamped")
            .is_some()
    );
    harness.run_steps(3);
    assert_eq!(harness.state().explained_pixel(), Some(&explained));
    harness.get_by_label("Close window").click();
    harness.run_steps(2);
    assert!(harness.state().explained_pixel().is_none());
    assert!(harness.query_by_label("Explain this pixel").is_none());
}

/// Four panels in the default window are laid out in two rows of two (each panel's shorter
/// side longer than in one row), no panel covers another, and an export has the same
/// arrangement: two rows of two labelled panels, each the panel's size on screen.
#[test]
fn four_panels_take_a_grid_and_the_export_follows_it() {
    use shadelab::viewer::settings::{Arrangement, FourthPanel};
    let mut harness = harness(None);
    harness.state_mut().state.settings.fourth_panel = FourthPanel::Reference;
    harness.run_steps(3);
    let layouts = harness.state().layouts().to_vec();
    assert_eq!(layouts.len(), 4);
    let rows: std::collections::BTreeSet<i64> = layouts
        .iter()
        .map(|l| l.viewport.top().round() as i64)
        .collect();
    assert_eq!(rows.len(), 2, "two rows: {layouts:?}");
    for (i, a) in layouts.iter().enumerate() {
        for b in &layouts[i + 1..] {
            assert!(
                !a.viewport.intersects(b.viewport.shrink(0.5)),
                "{a:?} {b:?}"
            );
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("grid.png");
    harness
        .state_mut()
        .export_comparison(&path, 1)
        .expect("export");
    let image = read_rgb8(&path).unwrap();
    let panel = harness.state().cpu_panel_pixels(0).unwrap().clone();
    assert!(image.width >= 2 * panel.width && image.width < 3 * panel.width);
    assert!(
        image.height > 2 * panel.height,
        "{}x{}",
        image.width,
        image.height
    );
    // One row when asked, also in the export.
    harness.state_mut().state.settings.arrangement = Arrangement::Row;
    harness.run_steps(3);
    let one_row = harness.state().layouts().to_vec();
    assert!(
        one_row
            .iter()
            .all(|l| (l.viewport.top() - one_row[0].viewport.top()).abs() < 0.5)
    );
    let path = dir.path().join("row.png");
    harness
        .state_mut()
        .export_comparison(&path, 1)
        .expect("export");
    let image = read_rgb8(&path).unwrap();
    assert!(image.width > 4 * harness.state().cpu_panel_pixels(0).unwrap().width);
}

/// Every lesson, opened in the default window: no panel is covered by the docked probe,
/// the lesson text or any window; lesson 1's probe sits between the panels and the lesson
/// text.
#[test]
fn no_lesson_covers_its_panels() {
    let mut harness = harness(None);
    for number in 1..=10 {
        let id = shadelab::viewer::lessons::by_number(number).unwrap();
        harness.state_mut().state.open_lesson(id);
        harness.run_steps(4);
        let layouts = harness.state().layouts().to_vec();
        assert!(layouts.len() >= 3, "lesson {number}");
        let title = shadelab::viewer::lessons::lesson(id).heading();
        let heading = harness.get_by_label(&title).rect();
        if number == 1 {
            assert!(
                harness.query_by_label("Scanline probe").is_some(),
                "lesson 1 has a probe"
            );
        }
        for layout in &layouts {
            let panel = layout.viewport.shrink(0.5);
            assert!(
                !panel.intersects(heading),
                "lesson {number}: the lesson text covers {panel:?}"
            );
            if let Some(probe) = harness.query_by_label("Scanline probe") {
                assert!(
                    !panel.intersects(probe.rect()),
                    "lesson {number}: the probe covers {panel:?}"
                );
                assert!(
                    probe.rect().bottom() <= heading.top() + 0.5,
                    "lesson {number}: probe above the text"
                );
            }
        }
    }
}

/// Presenting a lesson with "predict first": PageDown walks set up, predict, reveal, fix;
/// the answer (lesson 1's derivative panel and probe) is hidden until the reveal step, the
/// fix is applied at the last step (48 segments), and PageUp goes back, undoing the fix.
#[test]
fn lesson_steps_hide_the_answer_until_the_reveal_and_apply_the_fix() {
    let mut harness = harness(None);
    harness.state_mut().state.settings.predict_first = true;
    let id = shadelab::viewer::lessons::by_number(1).unwrap();
    harness.state_mut().state.open_lesson(id);
    harness.run_steps(3);
    let panels = |h: &Harness<'static, ViewerApp>| h.state().layouts().len();
    let step = |h: &Harness<'static, ViewerApp>| h.state().state.settings.lesson_step;
    assert_eq!((step(&harness), panels(&harness)), (0, 3));
    assert!(
        harness.query_by_label("Scanline probe").is_none(),
        "the probe waits"
    );
    assert!(
        harness
            .query_by_label_contains("Step 1 of 4: Set up")
            .is_some()
    );
    let triangles = harness.state().render_mesh().triangle_count();
    for (expected_step, expected_panels) in [(1, 3), (2, 4), (3, 4), (3, 4)] {
        harness.key_press(egui::Key::PageDown);
        harness.run_steps(3);
        assert_eq!(
            (step(&harness), panels(&harness)),
            (expected_step, expected_panels)
        );
    }
    assert!(
        harness.query_by_label("Scanline probe").is_some(),
        "revealed"
    );
    assert_eq!(
        harness.state().state.settings.scene.mesh.segments,
        48,
        "the fix"
    );
    assert!(harness.state().render_mesh().triangle_count() > triangles);
    harness.key_press(egui::Key::PageUp);
    harness.run_steps(3);
    assert_eq!(step(&harness), 2);
    assert_eq!(
        harness.state().state.settings.scene.mesh.segments,
        12,
        "fix undone"
    );
    for _ in 0..3 {
        harness.key_press(egui::Key::PageUp);
        harness.run_steps(2);
    }
    assert_eq!((step(&harness), panels(&harness)), (0, 3));
}

/// Every lesson's fix changes what is shown and leaves a valid scene.
#[test]
fn every_lesson_has_a_fix_that_changes_the_view() {
    let mut harness = harness(None);
    for number in 1..=10 {
        let id = shadelab::viewer::lessons::by_number(number).unwrap();
        harness.state_mut().state.open_lesson(id);
        harness.run_steps(2);
        if number == 9 {
            // Lesson 9's fix undoes the mistakes: make one first.
            harness
                .state_mut()
                .state
                .settings
                .scene
                .lighting
                .gate_specular = false;
        }
        if number == 10 {
            // Lesson 10's fix sums the terms again: show one alone first.
            harness
                .state_mut()
                .state
                .settings
                .scene
                .lighting
                .terms
                .diffuse = false;
        }
        let before = harness.state().state.settings.clone();
        for _ in 0..3 {
            harness.state_mut().state.step_lesson(true);
        }
        harness.run_steps(2);
        let app = harness.state();
        assert_eq!(app.state.settings.lesson_step, 3, "lesson {number}");
        assert_eq!(
            app.state.settings.lesson,
            Some(id),
            "lesson {number} stays open"
        );
        assert!(
            app.state.error.is_none(),
            "lesson {number}: {:?}",
            app.state.error
        );
        let mut after = app.state.settings.clone();
        after.lesson_step = before.lesson_step;
        assert_ne!(after, before, "lesson {number}'s fix changes nothing");
    }
}

/// The A/B panel (Gouraud minus Phong) is shading-core's `DifferenceMap` of exactly the two
/// panels on screen: its caption's figures are the map's summary of the Gouraud and Phong
/// panels' pixels, and changing the shared range recolours it.
#[test]
fn the_difference_panel_is_the_difference_of_the_two_panels_shown() {
    use shadelab::viewer::settings::FourthPanel;
    use shading_core::difference::{DifferenceMap, difference_caption};
    let mut harness = harness(None);
    harness.state_mut().state.settings.fourth_panel = FourthPanel::Difference(1, 2);
    harness.run_steps(3);
    let app = harness.state();
    let (a, b) = (
        app.cpu_panel_pixels(1).unwrap(),
        app.cpu_panel_pixels(2).unwrap(),
    );
    let shown = app.cpu_panel_pixels(3).unwrap().clone();
    assert_eq!((a.width, a.height), (shown.width, shown.height));
    let background = a.get(0, 0);
    let coverage = |image: &shading_core::image::Rgb8Image| -> Vec<bool> {
        image
            .pixels
            .chunks_exact(3)
            .map(|p| p != background)
            .collect()
    };
    let map = DifferenceMap::new(a, &coverage(a), b, &coverage(b));
    let summary = map.summary();
    assert!(
        summary.pixels > 1000 && summary.rmse_codes > 0.1,
        "{summary:?}"
    );
    let caption = difference_caption(&summary, 16.0);
    harness.get_by_label(&caption);
    harness.state_mut().state.settings.difference_range_codes = 4.0;
    harness.run_steps(3);
    assert_ne!(
        harness.state().cpu_panel_pixels(3).unwrap(),
        &shown,
        "the range recolours"
    );
}

/// Lesson 10's grid shows every term under every mode (the specular term differs between
/// flat and Phong, the ambient term does not).
#[test]
fn the_terms_grid_shows_every_term_under_every_mode() {
    use shadelab::viewer::lessons::{by_number, lesson};
    use shadelab::viewer::windows::figures::{Figures, terms_grid_figure};
    use shading_core::render::PreparedMesh;
    use shading_core::scene::Scene;
    let scene_of = |n: usize| {
        let l = lesson(by_number(n).unwrap());
        Scene::from_toml_str(l.scene_toml, Path::new("lesson")).unwrap()
    };
    let terms = scene_of(10);
    let Figures::Grid {
        columns,
        rows,
        cells,
        ..
    } = terms_grid_figure(&terms, &PreparedMesh::new(&terms).unwrap())
    else {
        panic!("a grid")
    };
    assert_eq!((rows.len(), columns.len(), cells.len()), (3, 5, 15));
    let at = |row: usize, column: usize| &cells[row * 5 + column];
    assert_eq!(
        at(0, 1),
        at(2, 1),
        "ambient alone: the same under flat and Phong"
    );
    assert_ne!(at(0, 3), at(2, 3), "specular alone differs");
}

/// Orbiting every frame, lesson 2's peaks figure (51 small renders) is computed again at
/// most every `RECOMPUTE_INTERVAL_S` of the app's clock, not every frame; once the camera
/// stops it is computed for where it stopped. egui's clock here advances by the harness's
/// step, 1/60 s, whatever the machine's speed.
#[test]
fn a_lesson_figure_follows_an_orbit_at_its_interval_and_settles_where_it_stops() {
    use shadelab::viewer::windows::figures::{RECOMPUTE_INTERVAL_S, highlight_peaks_figure};
    use shading_core::glam::Quat;
    use shading_core::render::PreparedMesh;
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_step_dt(1.0 / 60.0)
        .build_eframe(|cc| ViewerApp::new(cc, ViewArgs::default(), Arc::new(Mutex::new(None))));
    let id = shadelab::viewer::lessons::by_number(2).unwrap();
    harness.state_mut().state.open_lesson(id);
    harness.run_steps(3);
    let computations = |h: &Harness<'static, ViewerApp>| h.state().lesson_figures().computations;
    let opened = computations(&harness);
    assert!(opened >= 1, "the figure is shown when the lesson opens");
    let fresh = |h: &Harness<'static, ViewerApp>| {
        let scene = &h.state().state.settings.scene;
        highlight_peaks_figure(scene, &PreparedMesh::new(scene).unwrap())
    };
    let frames = 60;
    for _ in 0..frames {
        let camera = &mut harness.state_mut().state.settings.scene.camera;
        camera.eye = camera.target + Quat::from_rotation_y(0.02) * (camera.eye - camera.target);
        harness.step();
    }
    let during = computations(&harness) - opened;
    let seconds = f64::from(frames) / 60.0;
    let most = (seconds / RECOMPUTE_INTERVAL_S).ceil() as u64 + 1;
    assert!(
        (2..=most).contains(&during),
        "{during} computations over {frames} orbiting frames ({seconds} s): at most {most}"
    );
    harness.run_steps(30);
    assert_eq!(
        harness.state().lesson_figures().shown(),
        Some(&fresh(&harness)),
        "the figure of where the camera stopped"
    );
}

/// Lesson 8 compares the four weightings in four panels, each titled with its normals and
/// drawn with its own mesh: the normal-error views measure Max's vertex normals exact on
/// the irregular sphere (mean below 0.01 degrees) and the others off by more than one; at
/// the last step the four are Phong-shaded, and Max's differs from the mean's.
#[test]
fn lesson_8_shows_the_four_weightings_side_by_side() {
    let mut harness = harness(None);
    let id = shadelab::viewer::lessons::by_number(8).unwrap();
    harness.state_mut().state.open_lesson(id);
    harness.run_steps(4);
    let app = harness.state();
    let titles: Vec<String> = app
        .layouts()
        .iter()
        .map(|l| l.caption.title.clone())
        .collect();
    assert_eq!(
        titles,
        [
            "Error of mean normals",
            "Error of area normals",
            "Error of angle normals",
            "Error of Max normals"
        ]
    );
    let mean_degrees = |i: usize| -> f64 {
        let caption = app
            .cpu_panel_caption(i)
            .unwrap_or_else(|| panic!("panel {i}"));
        caption
            .split("mean ")
            .nth(1)
            .and_then(|rest| rest.split(" deg").next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{caption}"))
    };
    assert!(mean_degrees(3) < 0.01, "Max: {}", mean_degrees(3));
    for i in 0..3 {
        assert!(mean_degrees(i) > 1.0, "panel {i}: {}", mean_degrees(i));
    }
    for _ in 0..3 {
        harness.state_mut().state.step_lesson(true);
    }
    harness.run_steps(4);
    let app = harness.state();
    assert!(
        app.layouts()[3]
            .caption
            .title
            .starts_with("Phong, Max normals")
    );
    let (mean, max) = (
        app.cpu_panel_pixels(0).expect("mean panel"),
        app.cpu_panel_pixels(3).expect("Max panel"),
    );
    assert_eq!((mean.width, mean.height), (max.width, max.height));
    assert_ne!(mean.pixels, max.pixels, "the weightings shade differently");
}

/// Named views in the viewer: 7 looks from the top at the same distance, V stores the
/// camera as "view 1" in the scene (so saving writes it), a stored view can be jumped back
/// to, 0 returns to the scene's camera, and a pasted `[[views]]` entry is added and shown.
#[test]
fn views_are_stored_jumped_to_and_pasted() {
    use shading_core::glam::Vec3;
    use shading_core::scene::NamedView;
    let mut harness = harness(None);
    let home = harness.state().state.settings.scene.camera;
    let distance = home.eye.distance(home.target);
    harness.key_press(egui::Key::Num7);
    harness.run_steps(2);
    let top = harness.state().state.settings.scene.camera;
    assert!((top.eye.distance(top.target) - distance).abs() < 1e-4);
    assert!(
        top.eye.y - top.target.y > 0.99 * distance,
        "from above: {top:?}"
    );
    harness.key_press(egui::Key::V);
    harness.run_steps(2);
    let views = &harness.state().state.scene_to_save().views;
    assert_eq!(views.len(), 1);
    assert_eq!((views[0].name.as_str(), views[0].eye), ("view 1", top.eye));
    harness.key_press(egui::Key::Num0);
    harness.run_steps(2);
    assert_eq!(harness.state().state.settings.scene.camera, home);
    harness.state_mut().state.go_to_view("view 1");
    harness.run_steps(2);
    assert_eq!(harness.state().state.settings.scene.camera.eye, top.eye);
    let pasted = NamedView {
        name: "pasted".into(),
        eye: Vec3::new(4.0, 0.5, 0.0),
        target: Vec3::ZERO,
        up: None,
        fov_y_deg: None,
        near: None,
        far: None,
    };
    harness
        .state_mut()
        .state
        .paste_view(&pasted.to_toml_string());
    assert_eq!(harness.state().state.settings.scene.camera.eye, pasted.eye);
    assert_eq!(harness.state().state.scene_to_save().views.len(), 2);
    harness.state_mut().state.paste_view("not toml [");
    assert!(
        harness
            .state()
            .state
            .error
            .as_deref()
            .unwrap()
            .contains("pasted view")
    );
}

/// The export's transparent background: RGBA, the label bars and the mesh opaque, the
/// panels' background clear, the mesh's pixels the opaque export's exactly.
#[test]
fn a_transparent_export_keeps_the_mesh_and_labels_and_clears_the_background() {
    let mut harness = harness(None);
    let dir = tempfile::tempdir().unwrap();
    let (opaque, clear) = (dir.path().join("opaque.png"), dir.path().join("clear.png"));
    harness.state_mut().export_comparison(&opaque, 1).unwrap();
    harness.state_mut().state.settings.export_transparent = true;
    harness.state_mut().export_comparison(&clear, 1).unwrap();
    let rgb = read_rgb8(&opaque).unwrap();
    let rgba = image::open(&clear).unwrap();
    assert_eq!(rgba.color(), image::ColorType::Rgba8);
    let rgba = rgba.to_rgba8();
    assert_eq!((rgba.width(), rgba.height()), (rgb.width, rgb.height));
    let (w, h) = (rgb.width, rgb.height);
    assert_eq!(rgba.get_pixel(w / 6, 2).0[3], 255, "label bar");
    assert_eq!(rgba.get_pixel(w / 6, h - 2).0[3], 0, "panel background");
    let mut opaque_mesh = 0;
    for (x, y, p) in rgba.enumerate_pixels() {
        if p.0[3] == 255 {
            assert_eq!(p.0[..3], rgb.get(x, y));
            opaque_mesh += 1;
        }
    }
    assert!(opaque_mesh > (w * h / 10) as usize);
}

/// Steps the viewer until its recording has ended and left its message.
fn wait_for_recording(harness: &mut Harness<'static, ViewerApp>) {
    let mut steps = 0;
    while harness.state().recording().0.is_some() || harness.state().recording().1.is_none() {
        harness.run_steps(1);
        std::thread::sleep(std::time::Duration::from_millis(20));
        steps += 1;
        assert!(steps < 3000, "the recording never finished");
    }
}

/// Record: the window records the current scene as an animated PNG in the background, with
/// progress, into a new file; Cancel stops a recording and writes nothing.
#[test]
fn record_writes_an_animation_in_the_background_and_cancel_writes_nothing() {
    let mut harness = harness(None);
    let dir = tempfile::tempdir().unwrap();
    harness.state_mut().state.settings.scene.image.width = 48;
    harness.state_mut().state.settings.scene.image.height = 40;
    {
        let app = harness.state_mut();
        let record = app.record_window();
        record.open = true;
        record.folder = dir.path().to_path_buf();
        record.animation.frames = 4;
    }
    harness.run_steps(2);
    harness.get_by_label("Record").click();
    wait_for_recording(&mut harness);
    let message = harness.state().recording().1.unwrap().to_string();
    assert!(message.starts_with("wrote"), "{message}");
    let files: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
    assert_eq!(files.len(), 1, "one new file");
    let (scene, command) = read_embedded(&files[0].path()).unwrap();
    assert_eq!(command, "animate");
    assert_eq!(scene.image.width, 48);
    // Cancel: a long recording stopped at once leaves no file.
    harness.state_mut().record_window().animation.frames = 240;
    harness.state_mut().state.settings.scene.image.width = 512;
    harness.state_mut().state.settings.scene.image.height = 512;
    harness.run_steps(1);
    harness.get_by_label("Record").click();
    harness.run_steps(2);
    harness.get_by_label("Cancel").click();
    let mut steps = 0;
    while harness.state().recording().0.is_some() {
        harness.run_steps(1);
        std::thread::sleep(std::time::Duration::from_millis(20));
        steps += 1;
        assert!(steps < 3000, "cancel did not stop it");
    }
    let message = harness.state().recording().1.unwrap().to_string();
    assert!(message.contains("stopped"), "{message}");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "nothing new written"
    );
}

/// The teapot from its patches in the viewer: its reference panel (the patch surface,
/// ray-cast on the CPU) draws and covers what Phong covers, the normal-error view, which
/// needs an analytic surface, is not shown, and the tessellation setting rebuilds the mesh.
#[test]
fn the_teapot_has_a_patch_reference_and_a_tessellation() {
    use shadelab::viewer::settings::FourthPanel;
    let teapot = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/teapot.toml");
    let mut harness = harness(Some(teapot));
    harness.state_mut().state.settings.fourth_panel = FourthPanel::Reference;
    harness.run_steps(3);
    assert_eq!(harness.state().layouts().len(), 4);
    let app = harness.state();
    let reference = app.cpu_panel_pixels(3).expect("the reference drew");
    let background = reference.get(0, 0);
    let covered = reference
        .pixels
        .chunks_exact(3)
        .filter(|p| *p != background)
        .count();
    assert!(
        covered * 10 > reference.pixels.len() / 3,
        "{covered} pixels"
    );

    harness.state_mut().state.settings.fourth_panel = FourthPanel::NormalError;
    harness.run_steps(2);
    assert_eq!(
        harness.state().layouts().len(),
        3,
        "no normal error on patches"
    );

    let before = harness.state().state.render_mesh().triangle_count();
    harness.state_mut().state.settings.scene.mesh.tessellation = 4;
    harness.run_steps(2);
    let after = harness.state().state.render_mesh().triangle_count();
    assert!(after * 3 < before, "{before} -> {after} triangles");
    assert!(harness.state().state.error.is_none());
}

/// At 1.25, 1.5 and 2 pixels a point (a projector at 125% or 150%, a HiDPI screen) the
/// panels lie on whole pixels and are drawn at their pixel size, a 1x export has that
/// size, and Alt + click explains exactly the pixel under the pointer (the zoom factor
/// alone, 1 here, taken for the pixels per point, would export the panels at their size in
/// points).
#[test]
fn at_every_scale_the_export_and_explain_use_the_panels_pixels() {
    for ppp in [1.25f32, 1.5, 2.0] {
        let mut harness = Harness::builder()
            .with_size(egui::vec2(1280.0, 800.0))
            .with_pixels_per_point(ppp)
            .build_eframe(|cc| ViewerApp::new(cc, ViewArgs::default(), Arc::new(Mutex::new(None))));
        harness.run_steps(3);
        let viewport = harness.state().layouts()[2].viewport;
        for v in [
            viewport.min.x,
            viewport.min.y,
            viewport.max.x,
            viewport.max.y,
        ] {
            assert!(
                (v * ppp - (v * ppp).round()).abs() < 1e-3,
                "at {ppp}: a corner at {v} points lies between pixels"
            );
        }
        let panel = harness
            .state()
            .cpu_panel_pixels(2)
            .expect("a CPU panel")
            .clone();
        assert_eq!(
            [panel.width, panel.height],
            shadelab::viewer::view::panel_pixels(viewport, ppp),
            "at {ppp}: the panel is drawn at its size in pixels"
        );
        assert!(
            (viewport.width() * ppp - panel.width as f32).abs() < 1e-3,
            "at {ppp}: its size in points times the scale, a whole number of pixels"
        );
        // A 1x export: each panel at its on-screen pixel size (two columns of panels).
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scaled.png");
        harness
            .state_mut()
            .export_comparison(&path, 1)
            .expect("export");
        let image = read_rgb8(&path).unwrap();
        assert!(
            image.width >= 2 * panel.width && image.width < 2 * panel.width + 64,
            "at {ppp}: two panels of {} pixels across: {}",
            panel.width,
            image.width
        );
        // Alt + click the centre of pixel (k, m) of the panel: that pixel is explained.
        let (k, m) = (
            (panel.width as f32 * 0.55) as u32,
            (panel.height as f32 * 0.4) as u32,
        );
        let pos = viewport.min + egui::vec2((k as f32 + 0.5) / ppp, (m as f32 + 0.5) / ppp);
        alt_click(&mut harness, pos);
        let explained = harness
            .state()
            .explained_pixel()
            .expect("a pixel is pinned")
            .clone();
        assert_eq!(explained.size, [panel.width, panel.height]);
        assert_eq!(explained.pixel, [k, m], "at {ppp}: the clicked pixel");
        assert_eq!(
            explained.modes[2].rgb8,
            panel.get(k, m),
            "at {ppp}: the panel's own pixel"
        );
    }
}

/// Ctrl+S with `--export-dir DIR` (the no-dialog path for scripts and classrooms' shared
/// folders): the comparison goes into DIR under a fresh name, the status line names its
/// full path and offers to show the folder, the folder is remembered for the next export's
/// dialog, and a second export takes a second name instead of overwriting the first.
#[test]
fn ctrl_s_into_an_export_folder_names_the_full_path() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().to_path_buf();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(move |cc| {
            let args = ViewArgs {
                export_dir: Some(folder),
                ..ViewArgs::default()
            };
            ViewerApp::new(cc, args, Arc::new(Mutex::new(None)))
        });
    harness.run_steps(3);
    for expected in 1..=2 {
        harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
        harness.run_steps(2);
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        assert_eq!(files.len(), expected, "{files:?}");
        let newest = files
            .iter()
            .find(|f| {
                harness
                    .state()
                    .state
                    .status
                    .as_deref()
                    .is_some_and(|s| s.contains(&f.display().to_string()))
            })
            .expect("the status line names the file's full path");
        assert!(newest.is_absolute());
        let name = newest.file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.starts_with("shadelab-compare-") && name.ends_with(".png"));
        read_rgb8(newest).expect("a PNG");
    }
    assert_eq!(
        harness.state().state.settings.export_folder.as_deref(),
        Some(dir.path()),
        "the folder is remembered"
    );
    harness.get_by_label("Show folder");
}

/// Export and Record into a read-only folder: each fails with a message naming the file it
/// was given, and leaves nothing there (Linux, where a tmpfs can be mounted; else skipped,
/// saying so).
#[cfg(target_os = "linux")]
#[test]
fn export_and_record_into_a_read_only_folder_name_the_path_and_leave_nothing() {
    let Some(mount) = common::Mount::tmpfs("ro,size=1m") else {
        return;
    };
    let mut harness = harness(None);
    let target = mount.path("export.png");
    let error = harness
        .state_mut()
        .export_comparison(Path::new(&target), 1)
        .expect_err("a read-only folder");
    let message = format!("{error:#}");
    assert!(
        message.contains(&target) && message.contains("Read-only"),
        "{message}"
    );
    assert!(mount.is_empty());
    {
        let app = harness.state_mut();
        app.state.settings.scene.image.width = 48;
        app.state.settings.scene.image.height = 40;
        let record = app.record_window();
        record.open = true;
        record.folder = PathBuf::from(mount.path(""));
        record.animation.frames = 3;
    }
    harness.run_steps(2);
    harness.get_by_label("Record").click();
    wait_for_recording(&mut harness);
    let message = harness.state().recording().1.unwrap().to_string();
    assert!(
        message.contains(&mount.path("")) && message.contains("Read-only"),
        "{message}"
    );
    assert!(mount.is_empty(), "nothing written");
}
