//! `shadelab check` as a teacher runs it: every exercise's solution matches its target and
//! its starter does not, the exit codes (0 matches, 1 does not match, 2 does not compile or
//! cannot run), the JSON fields, a folder of submissions graded into a CSV with one broken
//! submission that stops nothing, and a runaway loop that returns. Needs a GPU adapter
//! (lavapipe in CI); without one the tests print that they did not run, and with
//! `SHADELAB_REQUIRE_GPU=1` they fail instead.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use shadelab::lab::exercises::EXERCISES;

fn shadelab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("run shadelab")
}

fn has_gpu() -> bool {
    match shading_gpu::GpuContext::new_headless() {
        Ok(_) => true,
        Err(e) => {
            assert!(
                std::env::var("SHADELAB_REQUIRE_GPU").as_deref() != Ok("1"),
                "SHADELAB_REQUIRE_GPU=1 but {e}"
            );
            eprintln!("NOT RUN: {e} (set SHADELAB_REQUIRE_GPU=1 to make this a failure)");
            false
        }
    }
}

fn exercise_file(folder: &str, name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/exercises")
        .join(folder)
        .join(name)
        .display()
        .to_string()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn check(exercise: usize, vertex: &str, fragment: &str, extra: &[&str]) -> Output {
    let n = exercise.to_string();
    let mut args = vec![
        "check",
        "--exercise",
        &n,
        "--vertex",
        vertex,
        "--fragment",
        fragment,
    ];
    args.extend_from_slice(extra);
    shadelab(&args)
}

#[test]
fn every_solution_matches_and_every_starter_does_not() {
    if !has_gpu() {
        return;
    }
    for ex in &EXERCISES {
        let file = |name| exercise_file(ex.folder, name);
        let solved = check(
            ex.number,
            &file("solution.vert"),
            &file("solution.frag"),
            &[],
        );
        assert_eq!(
            solved.status.code(),
            Some(0),
            "exercise {} solution: {}{}",
            ex.number,
            stdout(&solved),
            String::from_utf8_lossy(&solved.stderr)
        );
        assert!(
            stdout(&solved).contains("\nmatches: "),
            "{}",
            stdout(&solved)
        );
        let started = check(ex.number, &file("starter.vert"), &file("starter.frag"), &[]);
        assert_eq!(
            started.status.code(),
            Some(1),
            "exercise {} starter compiles and does not match: {}",
            ex.number,
            stdout(&started)
        );
        eprintln!(
            "exercise {}: starter {}",
            ex.number,
            stdout(&started).lines().last().unwrap_or("")
        );
    }
}

#[test]
fn json_has_the_verdict_and_its_figures() {
    if !has_gpu() {
        return;
    }
    let ex = &EXERCISES[1];
    let file = |name| exercise_file(ex.folder, name);
    let o = check(
        2,
        &file("solution.vert"),
        &file("solution.frag"),
        &["--json"],
    );
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).expect("one JSON object");
    assert_eq!(v["verdict"], "matches");
    assert_eq!(v["matches"], true);
    assert_eq!(v["target"], "phong");
    assert_eq!(v["width"], 480);
    assert!(v["share_within_one"].as_f64().unwrap() >= 0.99);
    assert!(v["target_covered_pixels"].as_u64().unwrap() > 1000);
    assert_eq!(v["coverage_mismatch"], 0);
    assert!(v["max_difference"].as_u64().unwrap() <= 1);
}

#[test]
fn a_compile_error_exits_2_with_file_line_and_column() {
    if !has_gpu() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.frag");
    std::fs::write(
        &broken,
        "layout(location = 0) out vec4 frag_color;\n\nvoid main() {\n    frag_color = vec4(colour, 1.0);\n}\n",
    )
    .unwrap();
    let broken = broken.display().to_string();
    let vert = exercise_file("02-specular", "solution.vert");
    let o = check(2, &vert, &broken, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("{broken}:4:")), "{err}");
    let o = check(2, &vert, &broken, &["--json"]);
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["verdict"], "does not compile");
    assert_eq!(v["file"], broken.as_str());
    assert!(v["error"].as_str().unwrap().contains(":4:"));
}

#[test]
fn the_cpu_renderer_and_missing_files_exit_2() {
    let vert = exercise_file("01-lambert", "solution.vert");
    let frag = exercise_file("01-lambert", "solution.frag");
    let o = check(1, &vert, &frag, &["--renderer", "cpu"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("custom shaders need a GPU adapter"));
    let o = check(1, &vert, "/nonexistent/x.frag", &[]);
    assert_eq!(o.status.code(), Some(2));
    let o = check(10, &vert, &frag, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("exercises 1 to 9"));
}

/// A loop that ends only by running out of its budget (`i--` for `i++`): the check
/// returns (the test's outer limit is generous: cargo's own) with a verdict.
#[test]
fn a_runaway_loop_returns_with_a_verdict() {
    if !has_gpu() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let frag = dir.path().join("runaway.frag");
    std::fs::write(
        &frag,
        "layout(location = 0) out vec4 frag_color;\nvoid main() {\n    float s = 0.0;\n    for (int i = 0; i < 10; i--) { s += 0.001; }\n    frag_color = vec4(s, s, s, 1.0);\n}\n",
    )
    .unwrap();
    let vert = exercise_file("02-specular", "solution.vert");
    let o = check(2, &vert, &frag.display().to_string(), &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    let endless = dir.path().join("endless.frag");
    std::fs::write(
        &endless,
        "layout(location = 0) out vec4 frag_color;\nvoid main() {\n    while (true) { }\n}\n",
    )
    .unwrap();
    let o = check(2, &vert, &endless.display().to_string(), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains(":3:"),
        "the loop's line"
    );
}

fn submission(root: &Path, name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = root.join(name);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text) in files {
        std::fs::write(dir.join(file), text).unwrap();
    }
    dir
}

#[test]
fn a_folder_of_submissions_is_graded_into_a_csv() {
    if !has_gpu() {
        return;
    }
    let ex = &EXERCISES[0];
    let read = |name| std::fs::read_to_string(exercise_file(ex.folder, name)).unwrap();
    let root = tempfile::tempdir().unwrap();
    let subs = root.path().join("lab1");
    submission(
        &subs,
        "ana",
        &[
            ("a.vert", &read("solution.vert")),
            ("a.frag", &read("solution.frag")),
        ],
    );
    submission(
        &subs,
        "bruno",
        &[
            ("b.vert", &read("starter.vert")),
            ("b.frag", &read("starter.frag")),
        ],
    );
    submission(
        &subs,
        "carla",
        &[
            ("c.vert", "void main() {"),
            ("c.frag", &read("solution.frag")),
        ],
    );
    submission(&subs, "dario", &[("only.vert", &read("solution.vert"))]);
    let csv = root.path().join("grades.csv");
    let args = |force: bool| {
        let mut a = vec![
            "check".to_string(),
            "--exercise".into(),
            "1".into(),
            "--submissions".into(),
            subs.display().to_string(),
            "--csv".into(),
            csv.display().to_string(),
        ];
        if force {
            a.push("--force".into());
        }
        a
    };
    let run = |force| {
        let a = args(force);
        shadelab(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let o = run(false);
    assert_eq!(
        o.status.code(),
        Some(1),
        "not every submission matches: {}",
        stdout(&o)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(
        rows.len(),
        5,
        "a header and one row per submission:\n{text}"
    );
    assert!(rows[0].starts_with("name,verdict,share_within_one"));
    assert!(rows[1].starts_with("\"ana\",matches,"), "{}", rows[1]);
    assert!(
        rows[2].starts_with("\"bruno\",does not match,"),
        "{}",
        rows[2]
    );
    assert!(
        rows[3].starts_with("\"carla\",does not compile,"),
        "{}",
        rows[3]
    );
    assert!(
        rows[3].contains("c.vert:"),
        "the first compile error names the file: {}",
        rows[3]
    );
    assert!(
        rows[4].starts_with("\"dario\",does not compile,"),
        "{}",
        rows[4]
    );
    assert!(rows[4].contains("one .vert and one .frag"));
    // No overwrite without --force.
    let o = run(false);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("already exists"));
    assert_eq!(run(true).status.code(), Some(1));
}

#[test]
fn render_draws_with_a_custom_shader_and_embeds_it() {
    if !has_gpu() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("lab.png");
    let scene = exercise_file("02-specular", "scene.toml");
    let vert = exercise_file("02-specular", "solution.vert");
    let frag = exercise_file("02-specular", "solution.frag");
    let o = shadelab(&[
        "render",
        &scene,
        "--vertex",
        &vert,
        "--fragment",
        &frag,
        "-o",
        &png.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let builtin = dir.path().join("builtin.png");
    let o = shadelab(&[
        "render",
        &scene,
        "--mode",
        "phong",
        "-o",
        &builtin.display().to_string(),
    ]);
    assert!(o.status.success());
    let a = shadelab::png_file::read_rgb8(&png).unwrap();
    let b = shadelab::png_file::read_rgb8(&builtin).unwrap();
    let worst = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap();
    assert!(
        worst <= 1,
        "the solution draws the built-in Phong image (worst {worst})"
    );
    let bytes = std::fs::read(&png).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(
        text.contains(shadelab::png_file::VERTEX_KEYWORD),
        "the shaders are embedded"
    );
    let o = shadelab(&[
        "render",
        &scene,
        "--vertex",
        &vert,
        "--fragment",
        &frag,
        "--renderer",
        "cpu",
        "-o",
        &dir.path().join("cpu.png").display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("custom shaders need a GPU adapter"));
}

/// `animate --vertex/--fragment` adds a "My shader" panel to every frame (four panels
/// where the compare layout has three), and without a GPU says that it needs one.
#[test]
fn animate_adds_a_my_shader_panel() {
    if !has_gpu() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = exercise_file("02-specular", "scene.toml");
    let vert = exercise_file("02-specular", "solution.vert");
    let frag = exercise_file("02-specular", "solution.frag");
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name).display().to_string();
        let mut args = vec![
            "animate", &scene, "-o", &out, "--sweep", "orbit", "--frames", "2", "--width", "100",
            "--height", "80",
        ];
        args.extend_from_slice(extra);
        (shadelab(&args), out)
    };
    let (plain, plain_path) = run("plain.png", &[]);
    assert!(plain.status.success());
    let (lab, lab_path) = run("lab.png", &["--vertex", &vert, "--fragment", &frag]);
    assert!(
        lab.status.success(),
        "{}",
        String::from_utf8_lossy(&lab.stderr)
    );
    let width = |path: &str| {
        shadelab::png_file::read_rgb8(Path::new(path))
            .unwrap()
            .width
    };
    let (three, four) = (width(&plain_path), width(&lab_path));
    assert!(
        four > three + 90,
        "a fourth panel: {three} -> {four} pixels wide"
    );
    // The animation says what drew its fourth panel: both sources, as given.
    let chunks = shadelab::png_file::read_text_chunks(Path::new(&lab_path)).unwrap();
    let chunk = |keyword: &str| {
        chunks
            .iter()
            .find(|(k, _)| k == keyword)
            .map(|(_, t)| t.clone())
    };
    assert_eq!(
        chunk(shadelab::png_file::VERTEX_KEYWORD),
        Some(std::fs::read_to_string(&vert).unwrap())
    );
    assert_eq!(
        chunk(shadelab::png_file::FRAGMENT_KEYWORD),
        Some(std::fs::read_to_string(&frag).unwrap())
    );
    let plain_chunks = shadelab::png_file::read_text_chunks(Path::new(&plain_path)).unwrap();
    assert!(
        plain_chunks
            .iter()
            .all(|(k, _)| k != shadelab::png_file::VERTEX_KEYWORD),
        "an animation without a custom panel embeds no shader"
    );
    let (cpu, _) = run(
        "cpu.png",
        &["--vertex", &vert, "--fragment", &frag, "--renderer", "cpu"],
    );
    assert_eq!(cpu.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&cpu.stderr).contains("custom shaders need a GPU adapter"));
}
