//! The command line as a user runs it: each subcommand on good and bad input, exit codes,
//! one-line messages naming the file, no overwrite without --force, no partial output,
//! and the round trip through --from-png.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use shadelab::png_file::{read_embedded, read_rgb8};

mod common;
#[cfg(target_os = "linux")]
use common::Mount;

fn shadelab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("run shadelab")
}

fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/scenes")
        .join(name)
        .display()
        .to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The error line (Mesa may add its own noise lines before it).
fn error_line(o: &Output) -> String {
    stderr(o)
        .lines()
        .filter(|l| l.starts_with("shadelab: error:"))
        .collect::<Vec<_>>()
        .join("\n")
}

fn out(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

#[test]
fn render_writes_a_png_with_the_scene_embedded() {
    let dir = tempfile::tempdir().unwrap();
    let png = out(&dir, "sphere.png");
    let o = shadelab(&[
        "render",
        &scene("sphere.toml"),
        "-o",
        png.to_str().unwrap(),
        "--renderer",
        "cpu",
        "--width",
        "96",
        "--height",
        "64",
        "--mode",
        "gouraud",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let image = read_rgb8(&png).unwrap();
    assert_eq!((image.width, image.height), (96, 64));
    let (embedded, command) = read_embedded(&png).unwrap();
    assert_eq!(command, "render");
    assert_eq!(
        (embedded.image.width, embedded.image.height),
        (96, 64),
        "the overrides are what is embedded"
    );
    assert_eq!(
        embedded.shading.mode,
        shading_core::shading::ShadingMode::Gouraud
    );
    // The centre of the sphere is lit, the corner is background.
    assert_ne!(image.get(48, 32), image.get(0, 0));
}

#[test]
fn from_png_reproduces_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let first = out(&dir, "first.png");
    let second = out(&dir, "second.png");
    let o = shadelab(&[
        "render",
        &scene("bunny.toml"),
        "-o",
        first.to_str().unwrap(),
        "--renderer",
        "cpu",
        "--width",
        "80",
        "--height",
        "80",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // From another working directory: the embedded OBJ path is absolute.
    let o = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args([
            "render",
            "--from-png",
            first.to_str().unwrap(),
            "-o",
            second.to_str().unwrap(),
            "--renderer",
            "cpu",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(read_rgb8(&first).unwrap(), read_rgb8(&second).unwrap());
}

#[test]
fn compare_lays_out_three_labelled_panels() {
    let dir = tempfile::tempdir().unwrap();
    let png = out(&dir, "compare.png");
    let o = shadelab(&[
        "compare",
        &scene("default.toml"),
        "-o",
        png.to_str().unwrap(),
        "--renderer",
        "cpu",
        "--width",
        "120",
        "--height",
        "100",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let image = read_rgb8(&png).unwrap();
    assert_eq!(
        image.width,
        3 * 120 + 2 * 2,
        "three panels and two 2-pixel gaps"
    );
    assert!(image.height > 100, "a label bar above the panels");
    // Each label bar has text: bright pixels on the dark bar.
    for panel in 0..3u32 {
        let x0 = panel * 122;
        let bright = (x0..x0 + 120)
            .flat_map(|x| (0..20).map(move |y| (x, y)))
            .filter(|&(x, y)| image.get(x, y)[0] > 150)
            .count();
        assert!(bright > 5, "panel {panel} has no label text");
    }
    assert_eq!(read_embedded(&png).unwrap().1, "compare");
}

#[test]
fn bad_input_fails_with_one_line_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let png = out(&dir, "x.png");
    let png = png.to_str().unwrap();
    let bad_toml = dir.path().join("bad.toml");
    std::fs::write(&bad_toml, "[mesh\nkind = 1").unwrap();
    let misspelled = dir.path().join("misspelled.toml");
    std::fs::write(&misspelled, "[material]\nshinyness = 3.0\n").unwrap();
    let hostile = dir.path().join("hostile.toml");
    let nan_obj = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates/shading-core/tests/fixtures/hostile/nan.obj");
    std::fs::write(
        &hostile,
        format!(
            "[mesh]\nkind = \"obj\"\npath = {:?}\n",
            nan_obj.display().to_string()
        ),
    )
    .unwrap();
    let (floor, sphere) = (scene("floor.toml"), scene("sphere.toml"));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["render", "/no/such/scene.toml", "-o", png],
            "/no/such/scene.toml",
        ),
        (
            vec!["render", bad_toml.to_str().unwrap(), "-o", png],
            "bad.toml",
        ),
        (
            vec!["render", misspelled.to_str().unwrap(), "-o", png],
            "shinyness",
        ),
        (
            vec![
                "render",
                hostile.to_str().unwrap(),
                "-o",
                png,
                "--renderer",
                "cpu",
            ],
            "nan.obj",
        ),
        (
            vec![
                "render",
                &floor,
                "-o",
                png,
                "--mode",
                "reference",
                "--renderer",
                "cpu",
            ],
            "exact surface",
        ),
        (
            vec![
                "render",
                &sphere,
                "-o",
                "/no/such/dir/out.png",
                "--renderer",
                "cpu",
            ],
            "/no/such/dir",
        ),
        (
            vec!["render", &sphere, "-o", png, "--width", "0"],
            "image.width",
        ),
        (
            vec![
                "render",
                "--from-png",
                bad_toml.to_str().unwrap(),
                "-o",
                png,
            ],
            "bad.toml",
        ),
    ];
    for (args, needle) in cases {
        let o = shadelab(&args);
        assert!(!o.status.success(), "{args:?} succeeded");
        let line = error_line(&o);
        assert_eq!(
            line.lines().count(),
            1,
            "{args:?}: expected one error line, got {:?}",
            stderr(&o)
        );
        assert!(line.contains(needle), "{args:?}: {line}");
        assert!(!stderr(&o).contains("panicked"), "{args:?} panicked");
    }
    assert!(!Path::new(png).exists(), "no partial output is left behind");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn existing_output_is_kept_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let png = out(&dir, "keep.png");
    std::fs::write(&png, b"precious").unwrap();
    let args = [
        "render",
        &scene("sphere.toml"),
        "-o",
        png.to_str().unwrap(),
        "--renderer",
        "cpu",
        "--width",
        "32",
        "--height",
        "32",
    ];
    let o = shadelab(&args);
    assert!(!o.status.success());
    assert!(error_line(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&png).unwrap(), b"precious");
    let mut forced = args.to_vec();
    forced.push("--force");
    let o = shadelab(&forced);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(read_rgb8(&png).unwrap().width, 32);
}

#[test]
fn help_lists_the_subcommands() {
    let o = shadelab(&["--help"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for command in ["render", "compare", "view", "explain"] {
        assert!(text.contains(command), "{text}");
    }
}

#[test]
fn the_viewer_without_a_display_fails_cleanly() {
    // No arguments opens the viewer; with no display that is one clear error, not a panic.
    let o = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(!o.status.success());
    let line = error_line(&o);
    assert!(line.contains("window"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[test]
fn bench_quick_writes_the_table_and_refuses_to_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let o = shadelab(&["bench", "--quick", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("bench.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "mesh,mode,renderer,level,triangles,width,height,time_ms,rmse,max_err,flip_mean,silhouette_px,rmse_linear,gpu_pass_ms"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 3 meshes x 5 levels x 3 modes x (CPU, and the GPU when there is one).
    assert!(rows.len() == 45 || rows.len() == 90, "{} rows", rows.len());
    assert!(
        rows.iter()
            .all(|r| r.len() == 14 && r[7].parse::<f64>().unwrap() > 0.0)
    );
    // Column `column` of the icosphere's Phong CPU row at `level`.
    let phong = |level: &str, column: usize| -> f64 {
        rows.iter()
            .find(|r| r[0] == "icosphere" && r[1] == "phong" && r[2] == "cpu" && r[3] == level)
            .unwrap()[column]
            .parse()
            .unwrap()
    };
    // Finer meshes are more accurate: Phong's 8-bit RMSE falls from level 0 to 4.
    let (coarse, fine) = (phong("0", 8), phong("4", 8));
    assert!(fine < coarse / 4.0, "{fine} vs {coarse}");
    // The linear-light error (CPU rows only) shows the theoretical order: it falls by more
    // than 100x over the 4 halvings of the edge (order 2 would be 256x).
    let (coarse, fine) = (phong("0", 12), phong("4", 12));
    assert!(coarse / fine > 100.0, "{fine} vs {coarse}");
    // GPU pass times (timestamp queries) only on GPU rows, and positive where present.
    assert!(
        rows.iter()
            .filter(|r| r[2] == "cpu")
            .all(|r| r[13].is_empty())
    );
    assert!(
        rows.iter()
            .filter(|r| !r[13].is_empty())
            .all(|r| r[2] == "gpu" && r[13].parse::<f64>().unwrap() > 0.0)
    );
    assert!(
        rows.iter()
            .filter(|r| r[2] == "gpu")
            .all(|r| r[12].is_empty()),
        "the GPU path has no float framebuffer, so no linear-light error"
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("convergence order"));
    // The plot is a real image of the expected size, and the skips were timed.
    let plot = image::open(out.join("bench.png")).unwrap();
    assert_eq!((plot.width(), plot.height()), (1800, 620));
    let skips = std::fs::read_to_string(out.join("skips.csv")).unwrap();
    assert!(skips.lines().count() >= 7, "{skips}");
    assert!(skips.contains("\"back-face culling\""));
    assert!(
        std::fs::read_to_string(out.join("bench.md"))
            .unwrap()
            .contains("| icosphere |")
    );
    let again = shadelab(&["bench", "--quick", "--out", out.to_str().unwrap()]);
    assert!(!again.status.success() && error_line(&again).contains("--force"));
}

/// A GPU frame that cannot be read back is an error with one line and no file, never a
/// black picture (the failure is injected through the command line's hidden test flag).
#[test]
fn a_failed_gpu_read_back_exits_with_one_line_and_writes_nothing() {
    let probe = shadelab::backend::Backend::new(shadelab::backend::RendererChoice::Auto).unwrap();
    if !probe.is_gpu() {
        assert!(
            std::env::var("SHADELAB_REQUIRE_GPU").as_deref() != Ok("1"),
            "SHADELAB_REQUIRE_GPU=1 but {}",
            probe.description
        );
        eprintln!("NOT RUN: {}", probe.description);
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let output = out(&dir, "black.png");
    let o = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(["render", &scene("sphere.toml"), "--renderer", "gpu"])
        .args(["--fail-first-gpu-read-back", "-o"])
        .arg(&output)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", stderr(&o));
    let line = error_line(&o);
    assert_eq!(line.lines().count(), 1, "{}", stderr(&o));
    assert!(line.contains("reading the frame back failed"), "{line}");
    assert!(!stderr(&o).contains("Caused by"), "{}", stderr(&o));
    assert!(!output.exists(), "no file is written");
}

/// `shadelab explain --json` in its documented format, at pixels of both interpolations of
/// the lost-highlight scene: each mode's `rgb8` is the pixel `shadelab render --renderer
/// cpu --mode M` writes; flat's and Phong's terms sum to `linear`, Gouraud's weighted
/// vertex colours do. The text form names the equation, and a bad pixel or file fails with
/// one line naming the file.
#[test]
fn explain_prints_the_documented_json_and_matches_the_render() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene("lesson-02-highlight.toml");
    let size = ["--width", "80", "--height", "60"];
    let sum3 = |v: &serde_json::Value| -> [f64; 3] {
        let mut s = [0.0; 3];
        for (k, c) in s.iter_mut().enumerate() {
            *c = ["emissive", "ambient", "diffuse", "specular"]
                .iter()
                .map(|t| v[t][k].as_f64().unwrap())
                .sum();
        }
        s
    };
    let mut covered = 0;
    for interpolation in ["perspective", "affine"] {
        let mut images = std::collections::HashMap::new();
        for mode in ["flat", "gouraud", "phong"] {
            let png = out(&dir, &format!("{mode}-{interpolation}.png"));
            let mut args = vec!["render", &path, "-o", png.to_str().unwrap(), "--force"];
            args.extend(["--renderer", "cpu", "--mode", mode]);
            args.extend(["--interpolation", interpolation]);
            args.extend(size);
            assert!(shadelab(&args).status.success());
            images.insert(mode, read_rgb8(&png).unwrap());
        }
        for (x, y) in [(40, 30), (2, 2), (33, 21), (47, 36), (55, 28)] {
            let (xs, ys) = (x.to_string(), y.to_string());
            let mut args = vec!["explain", &path, "--pixel", &xs, &ys, "--json"];
            args.extend(["--interpolation", interpolation]);
            args.extend(size);
            let o = shadelab(&args);
            assert!(o.status.success(), "{}", stderr(&o));
            let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            assert_eq!(v["pixel"], serde_json::json!([x, y]));
            for mode in ["flat", "gouraud", "phong"] {
                let m = &v["modes"][mode];
                let rgb8: Vec<u8> = m["rgb8"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|c| c.as_u64().unwrap() as u8)
                    .collect();
                assert_eq!(rgb8, images[mode].get(x, y), "{mode} ({x}, {y})");
                if !m["covered"].as_bool().unwrap() {
                    continue;
                }
                covered += 1;
                for key in ["l", "n_dot_l", "spec_cos", "diffuse", "specular"] {
                    assert!(!m["lights"][0][key].is_null(), "{mode}: lights[0].{key}");
                }
                let linear: Vec<f64> = (0..3).map(|k| m["linear"][k].as_f64().unwrap()).collect();
                let sum = if mode == "gouraud" {
                    let vertices = m["vertices"].as_array().unwrap();
                    assert_eq!(vertices.len(), 3);
                    let mut s = [0.0; 3];
                    for vertex in vertices {
                        assert!(vertex["index"].is_u64());
                        let w = vertex["weight"].as_f64().unwrap();
                        for (k, c) in s.iter_mut().enumerate() {
                            *c += w * vertex["linear"][k].as_f64().unwrap();
                        }
                    }
                    s
                } else {
                    sum3(&m["terms"])
                };
                for k in 0..3 {
                    assert!(
                        (sum[k] - linear[k]).abs() < 1e-4,
                        "{mode} ({x}, {y}): {sum:?} vs {linear:?}"
                    );
                }
            }
        }
    }
    assert!(covered >= 20, "only {covered} covered cases");
    let o = shadelab(&["explain", &path, "--pixel", "256", "256"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("I = I_E + k_A I_A"), "{text}");
    assert!(
        text.contains("Gouraud") && text.contains("weight"),
        "{text}"
    );
    let o = shadelab(&["explain", &path, "--pixel", "9999", "0"]);
    assert!(!o.status.success());
    assert!(
        error_line(&o).contains("lesson-02-highlight.toml") && error_line(&o).contains("outside"),
        "{}",
        stderr(&o)
    );
    let o = shadelab(&["explain", "/nonexistent.toml", "--pixel", "1", "1"]);
    assert!(
        !o.status.success() && error_line(&o).contains("/nonexistent.toml"),
        "{}",
        stderr(&o)
    );
}

/// `--view NAME` renders from the scene's `[[views]]` entry (and embeds it); an unknown
/// name fails with one line that lists the scene's views.
#[test]
fn render_with_a_named_view() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene("lesson-04-perspective.toml");
    let render = |view: Option<&str>, name: &str| {
        let png = out(&dir, name);
        let mut args = vec!["render", &path, "-o", png.to_str().unwrap()];
        args.extend(["--renderer", "cpu", "--width", "64", "--height", "48"]);
        if let Some(v) = view {
            args.extend(["--view", v]);
        }
        (shadelab(&args), png)
    };
    let (o, plain) = render(None, "plain.png");
    assert!(o.status.success(), "{}", stderr(&o));
    let (o, top) = render(Some("top"), "top.png");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(read_rgb8(&plain).unwrap(), read_rgb8(&top).unwrap());
    let (embedded, _) = read_embedded(&top).unwrap();
    assert_eq!(
        embedded.camera.eye,
        shading_core::glam::Vec3::new(0.0, 16.0, 0.01)
    );
    let (o, missing) = render(Some("front"), "front.png");
    assert!(!o.status.success());
    let line = error_line(&o);
    assert!(
        line.contains("front") && line.contains("grazing, top"),
        "{line}"
    );
    assert!(!missing.exists(), "no file for a failed render");
}

/// The chunks of a PNG file, checked by hand (an independent decoder of the container):
/// each chunk's CRC-32 verified; returns (type, data) pairs.
fn png_chunks(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    fn crc32(data: &[u8]) -> u32 {
        let mut crc = 0xffff_ffffu32;
        for byte in data {
            crc ^= u32::from(*byte);
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xedb8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let mut chunks = Vec::new();
    let mut at = 8;
    while at + 12 <= bytes.len() {
        let len = u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        let kind = &bytes[at + 4..at + 8];
        let data = &bytes[at + 8..at + 8 + len];
        let crc = u32::from_be_bytes(bytes[at + 8 + len..at + 12 + len].try_into().unwrap());
        assert_eq!(
            crc,
            crc32(&bytes[at + 4..at + 8 + len]),
            "CRC of {:?}",
            String::from_utf8_lossy(kind)
        );
        chunks.push((String::from_utf8_lossy(kind).into_owned(), data.to_vec()));
        at += 12 + len;
    }
    assert_eq!(chunks.last().map(|c| c.0.as_str()), Some("IEND"));
    chunks
}

/// `shadelab animate`: an orbit as an animated PNG has the frames asked for, in the `image`
/// crate's APNG decoder and by a chunk-level reading (acTL, one fcTL per frame, CRCs), the
/// frames change, and the scene and the sweep are embedded; a tessellation sweep into a
/// folder writes one PNG per value with that value's scene; video without ffmpeg is one
/// clear error and no file; an existing output is kept unless forced.
#[test]
fn animate_writes_apng_and_frames_and_refuses_what_it_cannot() {
    use image::AnimationDecoder;
    let dir = tempfile::tempdir().unwrap();
    let apng = out(&dir, "orbit.png");
    let path = scene("sphere.toml");
    let args = |output: &Path, extra: &[&str]| {
        let mut a = vec!["animate".to_string(), path.clone(), "-o".into()];
        a.push(output.to_str().unwrap().into());
        a.extend(["--width", "64", "--height", "48", "--renderer", "cpu"].map(String::from));
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run = |a: Vec<String>| shadelab(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let o = run(args(
        &apng,
        &["--sweep", "orbit", "--frames", "6", "--fps", "12"],
    ));
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&apng).unwrap();
    let decoder = image::codecs::png::PngDecoder::new(std::io::Cursor::new(&bytes)).unwrap();
    let frames: Vec<_> = decoder
        .apng()
        .unwrap()
        .into_frames()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(frames.len(), 6);
    assert!(
        frames.windows(2).all(|w| w[0].buffer() != w[1].buffer()),
        "every frame differs"
    );
    let chunks = png_chunks(&bytes);
    let actl = chunks
        .iter()
        .find(|c| c.0 == "acTL")
        .expect("an animation control chunk");
    assert_eq!(u32::from_be_bytes(actl.1[..4].try_into().unwrap()), 6);
    assert_eq!(chunks.iter().filter(|c| c.0 == "fcTL").count(), 6);
    assert!(
        chunks.iter().all(|c| c.0 != "PLTE"),
        "truecolour, no palette"
    );
    let (embedded, command) = read_embedded(&apng).unwrap();
    assert_eq!(command, "animate");
    assert_eq!(
        embedded.mesh,
        shading_core::scene::Scene::load(Path::new(&path))
            .unwrap()
            .mesh
    );
    let text = String::from_utf8_lossy(&bytes);
    assert!(
        text.contains("--sweep orbit --frames 6"),
        "the sweep is embedded"
    );
    // An existing output is kept.
    let o = run(args(&apng, &["--sweep", "orbit", "--frames", "2"]));
    assert!(!o.status.success() && error_line(&o).contains("already exists"));
    assert_eq!(std::fs::read(&apng).unwrap(), bytes);
    // A folder of numbered frames, one per tessellation value.
    let folder = dir.path().join("frames");
    let folder_arg = format!("{}/", folder.display());
    let o = run(args(
        Path::new(&folder_arg),
        &["--sweep", "tessellation", "--from", "4", "--to", "6"],
    ));
    assert!(o.status.success(), "{}", stderr(&o));
    for (k, stacks) in [(1, 4), (2, 5), (3, 6)] {
        let frame = folder.join(format!("frame-{k:04}.png"));
        let (s, _) = read_embedded(&frame).unwrap();
        assert_eq!(
            (s.mesh.stacks, s.mesh.slices),
            (stacks, 2 * stacks),
            "{}",
            frame.display()
        );
    }
    assert!(!folder.join("frame-0004.png").exists());
    // Video: through ffmpeg where it is installed, else one error naming it.
    let video = out(&dir, "orbit.mp4");
    let o = run(args(&video, &["--sweep", "orbit", "--frames", "4"]));
    let has_ffmpeg = std::process::Command::new("ffmpeg")
        .arg("-version")
        .output()
        .is_ok();
    if has_ffmpeg {
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(std::fs::metadata(&video).unwrap().len() > 0);
    } else {
        assert!(!o.status.success());
        assert!(error_line(&o).contains("ffmpeg"), "{}", stderr(&o));
        assert!(!video.exists(), "no partial file");
    }
    let o = run(args(&out(&dir, "x.gif"), &["--sweep", "orbit"]));
    assert!(
        !o.status.success() && error_line(&o).contains(".png"),
        "{}",
        stderr(&o)
    );
}

/// `--transparent`: RGBA output whose background is alpha 0 and whose mesh is alpha 255,
/// with every covered pixel exactly the opaque render's colour (nothing of the background
/// blended into the silhouette), on both renderers; compare keeps its label bars opaque;
/// animate writes RGBA frames; a transparent video is refused.
#[test]
fn transparent_output_has_alpha_from_coverage_and_no_halo() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene("sphere.toml");
    let size = ["--width", "80", "--height", "60"];
    let has_gpu = shading_gpu::GpuContext::new_headless().is_ok();
    assert!(
        has_gpu || std::env::var("SHADELAB_REQUIRE_GPU").as_deref() != Ok("1"),
        "SHADELAB_REQUIRE_GPU=1 but no adapter"
    );
    if !has_gpu {
        eprintln!("NOT RUN on the GPU: no adapter (the CPU case ran)");
    }
    for renderer in ["cpu", "gpu"]
        .into_iter()
        .filter(|r| *r == "cpu" || has_gpu)
    {
        let (opaque, clear) = (out(&dir, "opaque.png"), out(&dir, "clear.png"));
        for (file, extra) in [(&opaque, None), (&clear, Some("--transparent"))] {
            let mut args = vec!["render", &path, "-o", file.to_str().unwrap(), "--force"];
            args.extend(["--renderer", renderer]);
            args.extend(size);
            args.extend(extra);
            let o = shadelab(&args);
            assert!(o.status.success(), "{}", stderr(&o));
        }
        let rgba = image::open(&clear).unwrap();
        assert_eq!(rgba.color(), image::ColorType::Rgba8, "{renderer}");
        let rgba = rgba.to_rgba8();
        let rgb = read_rgb8(&opaque).unwrap();
        let (mut covered, mut clear_px) = (0, 0);
        for (x, y, p) in rgba.enumerate_pixels() {
            match p.0[3] {
                255 => {
                    covered += 1;
                    assert_eq!(p.0[..3], rgb.get(x, y), "{renderer} ({x}, {y}): no halo");
                }
                0 => clear_px += 1,
                a => panic!("{renderer}: alpha {a} at ({x}, {y}): nothing is blended"),
            }
        }
        assert!(
            covered > 500 && clear_px > 500,
            "{renderer}: {covered} covered, {clear_px} clear"
        );
        assert_eq!(rgba.get_pixel(0, 0).0[3], 0, "the corner is background");
    }
    let compare = out(&dir, "compare.png");
    let mut args = vec![
        "compare",
        &path,
        "-o",
        compare.to_str().unwrap(),
        "--transparent",
    ];
    args.extend(["--renderer", "cpu"]);
    args.extend(size);
    assert!(shadelab(&args).status.success());
    let image = image::open(&compare).unwrap().to_rgba8();
    assert!(
        (0..image.width()).all(|x| image.get_pixel(x, 2).0[3] == 255 || (x % 82) >= 80),
        "label bars opaque"
    );
    assert_eq!(
        image.get_pixel(1, image.height() - 1).0[3],
        0,
        "the background is clear"
    );
    let anim = out(&dir, "anim.png");
    let mut args = vec![
        "animate",
        &path,
        "-o",
        anim.to_str().unwrap(),
        "--transparent",
    ];
    args.extend(["--sweep", "orbit", "--frames", "3", "--renderer", "cpu"]);
    args.extend(size);
    assert!(shadelab(&args).status.success());
    let decoder = image::codecs::png::PngDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&anim).unwrap(),
    ))
    .unwrap();
    use image::AnimationDecoder;
    let frames: Vec<_> = decoder
        .apng()
        .unwrap()
        .into_frames()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(frames.len(), 3);
    assert!(frames[0].buffer().pixels().any(|p| p.0[3] == 0));
    let video = out(&dir, "anim.mp4");
    let mut args = vec![
        "animate",
        &path,
        "-o",
        video.to_str().unwrap(),
        "--transparent",
    ];
    args.extend(["--sweep", "orbit", "--frames", "2"]);
    let o = shadelab(&args);
    assert!(
        !o.status.success() && error_line(&o).contains("--transparent"),
        "{}",
        stderr(&o)
    );
}

/// Whether ffmpeg runs here; where `SHADELAB_REQUIRE_FFMPEG=1` (CI installs it) its absence
/// fails the test instead of skipping the video checks.
fn ffmpeg_available() -> bool {
    let found = Command::new("ffmpeg").arg("-version").output().is_ok();
    if !found {
        assert!(
            std::env::var("SHADELAB_REQUIRE_FFMPEG").as_deref() != Ok("1"),
            "SHADELAB_REQUIRE_FFMPEG=1 but ffmpeg is not installed"
        );
        eprintln!("ffmpeg not installed: the video checks are skipped");
    }
    found
}

/// ffprobe's `codec_name,profile,pix_fmt,width,height` of a video's first stream.
fn probe(video: &Path) -> String {
    let o = Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0", "-show_entries"])
        .args([
            "stream=codec_name,profile,pix_fmt,width,height",
            "-of",
            "csv=p=0",
        ])
        .arg(video)
        .output()
        .expect("run ffprobe");
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

/// MP4 and WebM play everywhere by default: 4:2:0 chroma (H.264 High, not High 4:4:4),
/// odd sizes padded to even, the MP4's index at the front (`+faststart`: `moov` before
/// `mdat`); `--lossless` keeps exact 4:4:4 colour.
#[test]
fn videos_play_everywhere_unless_lossless() {
    if !ffmpeg_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = scene("sphere.toml");
    let animate = |name: &str, extra: &[&str]| {
        let video = out(&dir, name);
        let mut args = vec!["animate", &path, "-o", video.to_str().unwrap()];
        args.extend(["--width", "65", "--height", "47", "--renderer", "cpu"]);
        args.extend(["--layout", "single", "--sweep", "orbit", "--frames", "3"]);
        args.extend(extra);
        let o = shadelab(&args);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        video
    };
    // The lossless video is the frames' exact size (65 wide, the caption bar under 47
    // rows making the height odd too); the playable ones are padded to even sizes.
    let exact = animate("exact.mp4", &["--lossless"]);
    let fields = |p: &Path| probe(p).split(',').map(String::from).collect::<Vec<_>>();
    let e = fields(&exact);
    assert_eq!(
        (e[0].as_str(), e[1].as_str(), e[4].as_str()),
        ("h264", "High 4:4:4 Predictive", "yuv444p"),
        "{e:?}"
    );
    let (width, height): (u32, u32) = (e[2].parse().unwrap(), e[3].parse().unwrap());
    assert_eq!((width % 2, height % 2), (1, 1), "{e:?}");
    let even = [(width + 1).to_string(), (height + 1).to_string()];
    let mp4 = animate("slides.mp4", &[]);
    assert_eq!(
        fields(&mp4),
        ["h264", "High", &even[0], &even[1], "yuv420p"]
    );
    let bytes = std::fs::read(&mp4).unwrap();
    let at = |tag: &[u8]| bytes.windows(4).position(|w| w == tag).unwrap();
    assert!(at(b"moov") < at(b"mdat"), "+faststart puts the index first");
    let webm = animate("slides.webm", &[]);
    let w = fields(&webm);
    assert_eq!(
        (w[0].as_str(), &w[2..]),
        (
            "vp9",
            &[even[0].clone(), even[1].clone(), "yuv420p".into()][..]
        ),
        "{w:?}"
    );
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 3, "no partial file is left: {names:?}");
}

/// Every file the command line writes gets the permissions a file the user creates
/// gets (0666 less the umask; here 027 gives 0640), whatever the format: a colleague in the
/// group, or a web server, can read it.
#[cfg(unix)]
#[test]
fn every_output_gets_the_users_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let path = scene("sphere.toml");
    let with_umask = |args: &[&str]| {
        let o = Command::new("sh")
            .arg("-c")
            .arg("umask 027 && exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_shadelab"))
            .args(args)
            .args(["--width", "32", "--height", "32", "--renderer", "cpu"])
            .env("XDG_RUNTIME_DIR", std::env::temp_dir())
            .output()
            .expect("run shadelab");
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    let name = |n: &str| out(&dir, n).display().to_string();
    with_umask(&["render", &path, "-o", &name("render.png")]);
    with_umask(&["compare", &path, "-o", &name("compare.png")]);
    let sweep = ["--sweep", "orbit", "--frames", "2"];
    with_umask(&[&["animate", &path, "-o", &name("orbit.png")], &sweep[..]].concat());
    let frames = format!("{}/", name("frames"));
    with_umask(&[&["animate", &path, "-o", &frames], &sweep[..]].concat());
    let mut files = vec![
        out(&dir, "render.png"),
        out(&dir, "compare.png"),
        out(&dir, "orbit.png"),
        out(&dir, "frames/frame-0001.png"),
    ];
    if ffmpeg_available() {
        with_umask(&[&["animate", &path, "-o", &name("orbit.mp4")], &sweep[..]].concat());
        files.push(out(&dir, "orbit.mp4"));
    }
    for file in files {
        let mode = std::fs::metadata(&file).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640, "{}: mode {mode:o}", file.display());
    }
}

/// Runs `command`, sends it SIGINT (what Ctrl+C sends) as soon as a line of its stderr
/// starts with `line_start` (by then its Ctrl+C handler is installed), and returns its
/// exit status and stderr.
#[cfg(unix)]
fn interrupted_at(mut command: Command, line_start: &str) -> (std::process::ExitStatus, String) {
    use std::io::{BufRead, BufReader};
    let mut child = command
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run shadelab");
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let mut log = String::new();
    let mut reached = false;
    for line in lines.by_ref() {
        let line = line.unwrap();
        log.push_str(&line);
        log.push('\n');
        if line.starts_with(line_start) {
            reached = true;
            break;
        }
    }
    assert!(
        reached,
        "no line starts with {line_start:?} before the end:\n{log}"
    );
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("run kill");
    assert!(kill.success(), "kill -INT failed");
    for line in lines {
        log.push_str(&line.unwrap());
        log.push('\n');
    }
    (child.wait().unwrap(), log)
}

/// The line of an interrupted run's `log` that says so; its `status` must be 130.
#[cfg(unix)]
fn interrupted_line(status: std::process::ExitStatus, log: &str) -> &str {
    assert_eq!(status.code(), Some(130), "{status}:\n{log}");
    log.lines()
        .find(|l| l.contains("interrupted"))
        .unwrap_or_else(|| panic!("no line says it was interrupted:\n{log}"))
}

/// `shadelab animate` to `output`, sent SIGINT once its first progress line says frames are
/// being rendered. A run that finished before the signal arrived is run again with more
/// frames; never passed off as interrupted.
#[cfg(unix)]
fn animate_interrupted(output: &Path) -> (std::process::ExitStatus, String) {
    for frames in [400, 2000] {
        let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab"));
        command
            .args(["animate", &scene("sphere.toml"), "-o"])
            .arg(output)
            .args(["--sweep", "orbit", "--renderer", "cpu", "--frames"])
            .arg(frames.to_string())
            .args(["--width", "256", "--height", "256"]);
        let (status, log) = interrupted_at(command, "shadelab animate: frame ");
        if status.success() {
            eprintln!("{frames} frames were done before SIGINT arrived; again with more");
            continue;
        }
        return (status, log);
    }
    panic!("shadelab animate finished before SIGINT arrived every time, even with 2000 frames");
}

/// Ctrl+C while `shadelab bench` times the skips (its last phase) stops it there: within
/// the skip being timed, not after all of them, with 130, a line saying where it was, and
/// no file written.
#[cfg(unix)]
#[test]
fn ctrl_c_stops_bench_while_it_times_the_skips() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab"));
    command.args(["bench", "--quick", "--out"]).arg(&out);
    let (status, log) = interrupted_at(command, "shadelab bench: timing the skips");
    let line = interrupted_line(status, &log);
    assert!(
        line.starts_with("shadelab bench: interrupted while timing the skips (")
            && line.ends_with("timed); nothing was written"),
        "{line}"
    );
    // The CPU rasterizer alone has six skips to time; the signal came before the first
    // was done, and the run stopped in the one it was timing.
    let timed = log.lines().filter(|l| l.starts_with("[skip ")).count();
    assert!(timed < 6, "every skip was timed before it stopped:\n{log}");
    assert!(
        !out.exists() || names_in(&out).is_empty(),
        "{:?}",
        names_in(&out)
    );
}

/// Every name in `dir`, hidden ones (a partial file's) included.
#[cfg(unix)]
fn names_in(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_animate_with_130_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let apng = out(&dir, "orbit.png");
    let (status, log) = animate_interrupted(&apng);
    let line = interrupted_line(status, &log);
    assert!(
        // While rendering ("after k of n frames"), or while encoding (before writing).
        (line.starts_with("shadelab animate: interrupted after ")
            && line.ends_with("frames; nothing was written"))
            || line == "shadelab animate: interrupted before writing; nothing was written",
        "{line}"
    );
    assert!(!apng.exists());
    assert_eq!(
        names_in(dir.path()),
        Vec::<String>::new(),
        "no partial file"
    );

    // A folder of numbered frames is complete or absent: here absent, as nothing was written.
    let folder = out(&dir, "frames");
    let (status, log) = animate_interrupted(Path::new(&format!("{}/", folder.display())));
    assert_eq!(status.code(), Some(130), "{status}:\n{log}");
    assert!(log.contains("interrupted"), "{log}");
    assert!(
        !folder.exists() || names_in(&folder).is_empty(),
        "{:?}",
        names_in(&folder)
    );
    assert!(
        names_in(dir.path()).iter().all(|n| n == "frames"),
        "{:?}",
        names_in(dir.path())
    );
}

/// Into a read-only folder or onto a full disk, `render`, `compare` and `animate` (animated
/// PNG, numbered frames, video) fail with one error line naming the path they were given,
/// and leave no file, not even a hidden partial one (ffmpeg exits with 0 when it cannot
/// write a video's trailer; that is caught). Skipped, saying so, where mounting a tmpfs is
/// not allowed.
#[cfg(target_os = "linux")]
#[test]
fn read_only_folders_and_full_disks_fail_naming_the_path_and_leave_nothing() {
    let path = scene("sphere.toml");
    let small = ["--width", "256", "--height", "256", "--renderer", "cpu"];
    let sweep = ["--sweep", "orbit", "--frames", "4"];
    let mut outputs = vec![("render", "one.png"), ("compare", "three.png")];
    outputs.extend([("animate", "orbit.png"), ("animate", "frames/")]);
    if ffmpeg_available() {
        outputs.push(("animate", "orbit.mp4"));
    }
    // Read-only, and full: 16 KiB holds no 256x256 image or video.
    for (options, why) in [("ro,size=1m", "Read-only"), ("size=16k", "No space left")] {
        let Some(mount) = Mount::tmpfs(options) else {
            return;
        };
        for (command, name) in &outputs {
            let target = mount.path(name);
            let mut args = vec![*command, &path, "-o", &target];
            args.extend(small);
            if *command == "animate" {
                args.extend(sweep);
            }
            let o = shadelab(&args);
            assert!(
                !o.status.success(),
                "{command} -o {name} ({options}) succeeded"
            );
            let line = error_line(&o);
            assert!(
                line.lines().count() == 1 && line.contains(&target) && line.contains(why),
                "{command} -o {name} ({options}): {}",
                stderr(&o)
            );
            assert!(
                mount.is_empty(),
                "{command} -o {name} ({options}) left a file"
            );
        }
    }
}
