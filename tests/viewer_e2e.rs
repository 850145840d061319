//! End to end: the real binary under Xvfb, on whatever adapter wgpu finds (lavapipe in
//! CI). It opens the default scene, takes an in-app screenshot after a few frames with
//! `shadelab view --screenshot OUT.png --exit-after-frames N`, and the screenshot must show
//! three panels with distinct, non-empty content and their labels.
//!
//! Needs `xvfb-run` (package xvfb). Without it the test says it did not run; with
//! `SHADELAB_REQUIRE_GPU=1` (set by `.ci/run`) it fails instead.

use std::process::{Command, Output};
use std::sync::Mutex;

use shadelab::png_file::read_rgb8;
use shading_core::image::Rgb8Image;

fn has_xvfb() -> bool {
    has_program("xvfb-run", "xvfb")
}

/// Runs an `xvfb-run -a` command, one at a time in this test binary: two started together
/// can pick the same free display, and the second program then finds no X server.
fn output_under_xvfb(command: &mut Command) -> Output {
    static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());
    let _only = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    command.output().expect("run xvfb-run")
}

/// Whether `program` is installed (package `package`); without it the test says it did
/// not run, and with `SHADELAB_REQUIRE_GPU=1` fails instead.
fn has_program(program: &str, package: &str) -> bool {
    let found = Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var("SHADELAB_REQUIRE_GPU").as_deref() != Ok("1"),
            "SHADELAB_REQUIRE_GPU=1 but {program} is missing"
        );
        eprintln!("NOT RUN: {program} not found (apt-get install {package})");
    }
    found
}

/// Runs `shadelab view ARGS` under Xvfb at 1280x800 until it takes its screenshot after 8
/// frames; returns what it printed and the screenshot.
fn run_viewer(args: &[&str]) -> (String, Rgb8Image) {
    run_viewer_scaled("1280x800", None, args)
}

/// As [`run_viewer`], on a screen of `screen` pixels with winit's X11 scale factor set.
fn run_viewer_scaled(screen: &str, scale: Option<&str>, args: &[&str]) -> (String, Rgb8Image) {
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("viewer.png");
    let mut command = Command::new("xvfb-run");
    command
        .args(["-a", "-s", &format!("-screen 0 {screen}x24")])
        .arg(env!("CARGO_BIN_EXE_shadelab"))
        .arg("view")
        .args(args)
        .arg("--screenshot")
        .arg(&shot)
        .args(["--exit-after-frames", "8"])
        .env("XDG_RUNTIME_DIR", dir.path())
        .env("HOME", dir.path())
        .env_remove("WAYLAND_DISPLAY");
    if let Some(scale) = scale {
        command.env("WINIT_X11_SCALE_FACTOR", scale);
    }
    let output = output_under_xvfb(&mut command);
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "viewer {args:?} failed: {stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let image = read_rgb8(&shot).expect("the screenshot was written");
    (stdout, image)
}

struct Panel {
    title: String,
    label: [u32; 4],
    viewport: [u32; 4],
    /// Who drew it: `cpu-texture`, `gpu-texture` (read back) or `callback` (the GPU).
    drawn: String,
}

fn parse(stdout: &str) -> Vec<Panel> {
    stdout
        .lines()
        .filter(|l| l.starts_with("panel "))
        .map(|l| {
            let title = l.split('"').nth(1).unwrap_or_default().to_string();
            let numbers: Vec<u32> = l
                .split_whitespace()
                .filter_map(|w| w.parse::<f32>().ok())
                .map(|v| v as u32)
                .collect();
            Panel {
                title,
                label: [numbers[0], numbers[1], numbers[2], numbers[3]],
                viewport: [numbers[4], numbers[5], numbers[6], numbers[7]],
                drawn: l.split(" drawn ").nth(1).unwrap_or_default().to_string(),
            }
        })
        .collect()
}

/// At least a tenth of the panel's pixels differ from its background (its top-left
/// pixel) by more than 30 codes summed over the channels: the mesh is drawn.
fn assert_shows_the_mesh(image: &Rgb8Image, panel: &Panel) {
    let pixels = region(image, panel.viewport);
    let background = pixels[0];
    let lit = pixels
        .iter()
        .filter(|p| {
            p.iter()
                .zip(background)
                .map(|(a, b)| u32::from(a.abs_diff(b)))
                .sum::<u32>()
                > 30
        })
        .count();
    assert!(
        lit * 10 > pixels.len(),
        "{}: only {lit} of {} pixels show the mesh",
        panel.title,
        pixels.len()
    );
}

fn region(image: &Rgb8Image, [x, y, w, h]: [u32; 4]) -> Vec<[u8; 3]> {
    let mut out = Vec::new();
    for yy in y..(y + h).min(image.height) {
        for xx in x..(x + w).min(image.width) {
            out.push(image.get(xx, yy));
        }
    }
    out
}

/// The first screen: the three methods and the exact surface they approximate, filling
/// the 2x2 grid, each panel showing the mesh under its label, the three methods distinct.
#[test]
fn the_first_screen_shows_the_three_methods_and_the_exact_surface() {
    if !has_xvfb() {
        return;
    }
    let (stdout, image) = run_viewer(&[]);
    assert_eq!((image.width, image.height), (1280, 800));
    let panels = parse(&stdout);
    let titles: Vec<&str> = panels.iter().map(|p| p.title.as_str()).collect();
    assert_eq!(titles, ["Flat", "Gouraud", "Phong", "Reference"]);
    // Two rows of two, the same size: no quarter of the window left empty.
    let [a, b, c, d] = [0, 1, 2, 3].map(|i| panels[i].viewport);
    assert!(
        a[1] == b[1] && c[1] == d[1] && a[1] < c[1],
        "two rows: {a:?} {b:?} {c:?} {d:?}"
    );
    assert!(a[0] == c[0] && b[0] == d[0] && a[0] < b[0], "two columns");
    let mut contents = Vec::new();
    for panel in &panels {
        assert_shows_the_mesh(&image, panel);
        let pixels = region(&image, panel.viewport);
        // Label text: bright glyph pixels on the dark label bar.
        let text = region(&image, panel.label)
            .iter()
            .filter(|p| p[0] > 180 && p[1] > 180)
            .count();
        assert!(
            text > 30,
            "{}: no label text found ({text} bright pixels)",
            panel.title
        );
        contents.push(pixels);
    }
    for i in 0..3 {
        for j in i + 1..3 {
            let differing = contents[i]
                .iter()
                .zip(&contents[j])
                .filter(|(a, b)| a != b)
                .count();
            assert!(
                differing > 500,
                "panels {} and {} look the same ({differing} pixels differ)",
                panels[i].title,
                panels[j].title
            );
        }
    }
    println!("{stdout}");
}

/// Lesson 8 on the GPU (`--renderer gpu`, which keeps the panels on a software adapter
/// too): four panels, each drawing the irregular sphere's normal error with its own vertex
/// normals (the renderer's per-panel mesh slots). Mean, area and angle
/// weighting light up (errors of degrees); Max's panel stays dark (exact normals), which
/// it could not if the panels shared one mesh.
#[test]
fn lesson_8_draws_four_weightings_with_their_own_meshes() {
    if !has_xvfb() {
        return;
    }
    let (stdout, image) = run_viewer(&["--lesson", "8", "--renderer", "gpu"]);
    assert!(stdout.contains("renderer: GPU: "), "{stdout}");
    let panels = parse(&stdout);
    let titles: Vec<&str> = panels.iter().map(|p| p.title.as_str()).collect();
    assert_eq!(
        titles,
        [
            "Error of mean normals",
            "Error of area normals",
            "Error of angle normals",
            "Error of Max normals"
        ]
    );
    // Pixels brighter than the dark end of the ramp: an error of a degree or more.
    let bright = |panel: &Panel| {
        region(&image, panel.viewport)
            .iter()
            .filter(|p| p.iter().map(|c| u32::from(*c)).sum::<u32>() > 150)
            .count()
    };
    for panel in &panels[..3] {
        assert!(bright(panel) > 2000, "{}: {}", panel.title, bright(panel));
    }
    assert!(bright(&panels[3]) < 50, "Max: {}", bright(&panels[3]));
    println!("{stdout}");
}

/// A mesh of 250,000 triangles: on a software adapter (lavapipe) the viewer measures at
/// start which draws the panels faster, the CPU rasterizer (one visibility pass for the
/// three panels) or the adapter, the status line says which won and by what frames, and
/// the panels show the mesh. On a hardware GPU the GPU keeps them.
#[test]
fn a_big_mesh_on_a_software_adapter_is_shaded_by_the_faster_and_says_so() {
    if !has_xvfb() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("torus-250k.toml");
    std::fs::write(
        &scene,
        "[mesh]\nkind = \"torus\"\nmajor_segments = 500\nminor_segments = 250\n",
    )
    .unwrap();
    let (stdout, image) = run_viewer(&[scene.to_str().unwrap()]);
    let renderer = stdout
        .lines()
        .find_map(|l| l.split(" renderer: ").nth(1))
        .expect("the screenshot line names the renderer");
    if renderer.starts_with("GPU: ") {
        // A hardware GPU, or a software one whose window the panels raced and it won.
        assert!(
            !renderer.contains("software rasterizer") || renderer.contains("measured at start;"),
            "{renderer}"
        );
    } else if renderer.starts_with("CPU rasterizer for the panels (") {
        // "(90 ms a frame against llvmpipe's 197 ms, measured at start; ...)"
        assert!(renderer.contains("'s "), "{renderer}");
        assert!(
            renderer.contains(" ms, measured at start; --renderer gpu to use "),
            "{renderer}"
        );
    } else {
        // The adapter won: "llvmpipe for the panels (40 ms a frame against the CPU
        // rasterizer's 90 ms, measured at start; ...)".
        assert!(
            renderer.contains(" for the panels (")
                && renderer.contains(" against the CPU rasterizer's ")
                && renderer.contains("measured at start; --renderer cpu for the CPU rasterizer)"),
            "{renderer}"
        );
    }
    let panels = parse(&stdout);
    // Flat, Gouraud, Phong and the torus's exact surface.
    assert_eq!(panels.len(), 4, "{stdout}");
    for panel in &panels {
        let pixels = region(&image, panel.viewport);
        let background = pixels[0];
        let lit = pixels.iter().filter(|p| **p != background).count();
        assert!(
            lit * 10 > pixels.len(),
            "{}: {lit} of {} pixels show the mesh",
            panel.title,
            pixels.len()
        );
    }
}

/// A custom panel draws the student's GLSL on the GPU: with exercise 2's solution loaded
/// (`--vertex/--fragment`), the "My shader" panel beside the built-in Phong panel, at the
/// same size, shows the same image (at least 99% of pixels within 2 codes); with the
/// starter, which lacks the highlight, it does not. So with the panels on the GPU
/// (`--renderer gpu`), and as the viewer chooses itself (on a software adapter: the window
/// on OpenGL, the built-in panels by the CPU rasterizer, the student's GLSL on the
/// software GPU without a window).
#[test]
fn a_custom_panel_draws_the_students_shader() {
    if !has_xvfb() {
        return;
    }
    let exercise = |name: &str| {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets/exercises/02-specular")
            .join(name)
            .display()
            .to_string()
    };
    let scene = exercise("scene.toml");
    let agreement = |vertex: &str, fragment: &str, renderer: &[&str]| {
        let (vertex, fragment) = (exercise(vertex), exercise(fragment));
        let mut args = vec![&*scene, "--vertex", &vertex, "--fragment", &fragment];
        args.extend(renderer);
        let (stdout, image) = run_viewer(&args);
        let panels = parse(&stdout);
        let find = |title: &str| {
            panels
                .iter()
                .find(|p| p.title == title)
                .unwrap_or_else(|| panic!("no {title} panel in {stdout}"))
                .viewport
        };
        let (phong, mine) = (find("Phong"), find("My shader"));
        assert_eq!((phong[2], phong[3]), (mine[2], mine[3]), "the same size");
        let (a, b) = (region(&image, phong), region(&image, mine));
        let close = a
            .iter()
            .zip(&b)
            .filter(|(p, q)| (0..3).all(|k| p[k].abs_diff(q[k]) <= 2))
            .count();
        close as f64 / a.len() as f64
    };
    // `--renderer gpu`: the built-in Phong panel on the GPU too, so that the two differ
    // only by the GLSL.
    for renderer in [&["--renderer", "gpu"][..], &[]] {
        let solved = agreement("solution.vert", "solution.frag", renderer);
        assert!(
            solved >= 0.99,
            "{renderer:?}: the solution draws Phong: {:.2}% within 2",
            100.0 * solved
        );
        let started = agreement("starter.vert", "starter.frag", renderer);
        assert!(
            started < 0.99,
            "{renderer:?}: the starter lacks the highlight: {:.2}% within 2",
            100.0 * started
        );
    }
}

/// A student's runaway loop cannot freeze the viewer: a loop that ends only by running
/// out of its budget draws (the viewer reaches its screenshot and exits), and a loop that
/// can never end is refused, so the panel says that no shader compiled.
#[test]
fn a_runaway_loop_does_not_freeze_the_viewer() {
    if !has_xvfb() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let exercise =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/exercises/02-specular");
    let vertex = exercise.join("solution.vert").display().to_string();
    let scene = exercise.join("scene.toml").display().to_string();
    let runaway = dir.path().join("runaway.frag");
    std::fs::write(
        &runaway,
        "layout(location = 0) out vec4 frag_color;\nvoid main() {\n    float s = 0.0;\n    for (int i = 0; i < 10; i--) { s += 0.0001; }\n    frag_color = vec4(s, s, s, 1.0);\n}\n",
    )
    .unwrap();
    let (stdout, _) = run_viewer(&[
        &scene,
        "--vertex",
        &vertex,
        "--fragment",
        &runaway.display().to_string(),
    ]);
    assert!(stdout.contains("panel \"My shader\""), "{stdout}");
    let endless = dir.path().join("endless.frag");
    std::fs::write(
        &endless,
        "layout(location = 0) out vec4 frag_color;\nvoid main() {\n    while (true) { }\n}\n",
    )
    .unwrap();
    let (stdout, _) = run_viewer(&[
        &scene,
        "--vertex",
        &vertex,
        "--fragment",
        &endless.display().to_string(),
    ]);
    assert!(stdout.contains("panel \"My shader\""), "{stdout}");
}

/// At scale factors 1, 1.5 and 2 (a projector at 150%, a HiDPI screen) each of the three
/// panels on screen equals `shadelab render` of its scene at its pixel size: at least 99%
/// of its pixels within 2 codes (a panel between pixels would be resampled and differ along
/// every polygon edge).
#[test]
fn at_every_scale_factor_the_panels_equal_shadelab_render() {
    use shadelab::viewer::settings::Settings;
    use shadelab::viewer::view::panel_scene;
    if !has_xvfb() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // The panels as the viewer chooses to draw them (on a software adapter: textures from
    // the faster of the CPU rasterizer and the adapter), and as GPU paint callbacks
    // (`--renderer gpu`); at the first scale also with the CPU rasterizer handicapped in
    // the race at start (the hidden test hook), so that a software adapter beside the
    // OpenGL window wins it and draws the textures.
    let scales = [("1280x800", "1"), ("1920x1200", "1.5"), ("2560x1600", "2")];
    let handicap = ["--race-cpu-handicap-ms", "300"];
    let runs = [&[][..], &["--renderer", "gpu"][..]]
        .into_iter()
        .flat_map(|a| scales.map(|s| (a, s)))
        .chain([(&handicap[..], scales[0])]);
    for (viewer_args, (screen, scale)) in runs {
        let (stdout, image) = run_viewer_scaled(screen, Some(scale), viewer_args);
        // `shadelab render` on the renderer that drew the panels.
        let renderer = if stdout.contains("renderer: CPU rasterizer") {
            "cpu"
        } else {
            "gpu"
        };
        let panels = parse(&stdout);
        if viewer_args == handicap && !stdout.contains("(no usable wgpu adapter)") {
            // A software adapter beside the window raced a CPU rasterizer 300 ms slower
            // a frame and won, and draws the shaded panels (read back into textures);
            // a hardware GPU draws them anyway (paint callbacks).
            assert_eq!(renderer, "gpu", "{stdout}");
            assert!(
                stdout.contains("renderer: GPU: ")
                    || stdout.contains(" against the CPU rasterizer's "),
                "{stdout}"
            );
            for panel in &panels {
                assert_ne!(panel.drawn, "cpu-texture", "{}: {stdout}", panel.title);
            }
        } else if renderer == "cpu" {
            for panel in &panels {
                assert_eq!(panel.drawn, "cpu-texture", "{}: {stdout}", panel.title);
            }
        }
        for (i, mode) in ["flat", "gouraud", "phong"].into_iter().enumerate() {
            let [x, y, w, h] = panels[i].viewport;
            let mut scene = panel_scene(&Settings::default(), i, w as f32 / h as f32);
            scene.image.width = w;
            scene.image.height = h;
            let scene_path = dir.path().join(format!("{mode}-{scale}-{renderer}.toml"));
            std::fs::write(&scene_path, scene.to_toml_string()).unwrap();
            let out = dir.path().join(format!("{mode}-{scale}-{renderer}.png"));
            let o = Command::new(env!("CARGO_BIN_EXE_shadelab"))
                .args(["render", "--mode", mode, "--force", "--renderer", renderer])
                .arg(&scene_path)
                .arg("-o")
                .arg(&out)
                .env("XDG_RUNTIME_DIR", dir.path())
                .output()
                .unwrap();
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let rendered = read_rgb8(&out).unwrap();
            let on_screen = region(&image, [x, y, w, h]);
            assert_eq!(on_screen.len(), (w * h) as usize, "the panel is on screen");
            let close = on_screen
                .iter()
                .zip(rendered.pixels.chunks_exact(3))
                .filter(|(a, b)| a.iter().zip(b.iter()).all(|(a, b)| a.abs_diff(*b) <= 2))
                .count();
            let share = close as f64 / on_screen.len() as f64;
            println!(
                "scale {scale}, {renderer} panels: {mode} {w}x{h}, {:.2}% within 2 codes",
                share * 100.0
            );
            assert!(
                share >= 0.99,
                "scale {scale}, {renderer} panels: {mode} {w}x{h} at ({x}, {y}): only {:.2}% within 2 codes",
                share * 100.0
            );
        }
    }
}

/// A panic in the viewer leaves a report in the user's data folder and says where: the
/// hidden test hook `--panic-after-frames 3` panics in the fourth frame; the run fails, a line
/// on stderr names the report, and the report (under `XDG_DATA_HOME`, where eframe
/// keeps the settings) holds the panic's message, a backtrace, the version and the scene.
#[test]
fn a_panic_leaves_a_crash_report_and_says_where() {
    if !has_xvfb() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    let output = output_under_xvfb(
        Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 1280x800x24"])
            .arg(env!("CARGO_BIN_EXE_shadelab"))
            .args(["view", "--panic-after-frames", "3"])
            .env("XDG_RUNTIME_DIR", dir.path())
            .env("HOME", dir.path())
            .env("XDG_DATA_HOME", &data)
            .env_remove("WAYLAND_DISPLAY"),
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success(),
        "the panic fails the run: {stderr}"
    );
    let path = stderr
        .lines()
        .find_map(|l| {
            l.strip_prefix("shadelab: the viewer stopped on an internal error; a report is in ")
        })
        .and_then(|rest| rest.strip_suffix(" (please send it with a description of what you did)"))
        .unwrap_or_else(|| panic!("no line names the report: {stderr}"));
    let path = std::path::Path::new(path);
    assert!(
        path.starts_with(data.join("shadelab/crash-reports")),
        "in the data folder: {}",
        path.display()
    );
    let report = std::fs::read_to_string(path).expect("the report was written");
    for expected in [
        "--panic-after-frames 3: the test hook's panic",
        "backtrace:",
        &format!("shadelab {}", env!("CARGO_PKG_VERSION")),
        "renderer: ",
        "[mesh]",
        "kind = ",
    ] {
        assert!(report.contains(expected), "no {expected:?} in:\n{report}");
    }
}

/// The viewer on Wayland: under a headless weston (no X server, `DISPLAY` unset), the first
/// screen shows its four labelled panels with the mesh in each. Needs `weston` (package
/// weston); without it the test says it did not run, and fails with
/// `SHADELAB_REQUIRE_GPU=1`.
#[test]
fn the_viewer_runs_under_a_wayland_compositor() {
    if !has_program("weston", "weston") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let runtime = dir.path().join("runtime");
    std::fs::create_dir(&runtime).unwrap();
    let socket = "wayland-shadelab-test";
    let mut weston = Command::new("weston")
        .args([
            "--backend=headless-backend.so",
            "--width=1280",
            "--height=800",
        ])
        .arg(format!("--socket={socket}"))
        .arg("--idle-time=0")
        .env("XDG_RUNTIME_DIR", &runtime)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("start weston");
    // The compositor is ready when its socket exists.
    for _ in 0..200 {
        if runtime.join(socket).exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let shot = dir.path().join("wayland.png");
    let output = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .arg("view")
        .arg("--screenshot")
        .arg(&shot)
        .args(["--exit-after-frames", "8"])
        .env("XDG_RUNTIME_DIR", &runtime)
        .env("WAYLAND_DISPLAY", socket)
        .env("HOME", dir.path())
        .env_remove("DISPLAY")
        .output()
        .expect("run the viewer");
    let _ = weston.kill();
    let _ = weston.wait();
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "the viewer on Wayland failed: {stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let image = read_rgb8(&shot).expect("the screenshot was written");
    assert_eq!((image.width, image.height), (1280, 800));
    let panels = parse(&stdout);
    let titles: Vec<&str> = panels.iter().map(|p| p.title.as_str()).collect();
    assert_eq!(titles, ["Flat", "Gouraud", "Phong", "Reference"]);
    for panel in &panels {
        assert_shows_the_mesh(&image, panel);
    }
    println!("{stdout}");
}

/// A GPU error no error scope catches (the hidden test hook `--gpu-error-after-frames 3`
/// makes one on the real device, as a failing driver would; `--renderer gpu` keeps the
/// window and the panels on wgpu on a software adapter too): the panels of the next frames
/// are drawn by the CPU rasterizer, the renderer line says why, and the viewer runs on to
/// its screenshot with four drawn panels.
#[test]
fn after_a_gpu_error_the_panels_are_drawn_by_the_cpu() {
    if !has_xvfb() {
        return;
    }
    let (stdout, image) = run_viewer(&["--gpu-error-after-frames", "3", "--renderer", "gpu"]);
    assert!(
        stdout.contains("renderer: CPU rasterizer (after a GPU error)"),
        "{stdout}"
    );
    let panels = parse(&stdout);
    assert_eq!(panels.len(), 4, "{stdout}");
    for panel in &panels {
        assert_shows_the_mesh(&image, panel);
    }
}
