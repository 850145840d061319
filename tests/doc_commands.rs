//! The commands the README and the docs show, run, so that the docs cannot rot.
//!
//! Every line of a fenced `sh` block in `README.md`, `ARCHITECTURE.md`, `TESTING.md` and
//! `docs/*.md` is either a shadelab command (`shadelab ARGS`, `cargo run --release -- ARGS`,
//! `cargo run --release` for the viewer), which this test runs against the built binary, or
//! one of the few other commands in [`RUN_ELSEWHERE`], each checked against the CI script
//! that runs it. A new command in the docs that is neither fails here.
//!
//! The shadelab commands of one file run in order in one scratch folder that sees the
//! repository's `assets/` (so `render --from-png compare.png` finds the `compare.png` an
//! earlier line wrote), with the files the docs assume a reader has: a class of shader
//! submissions (`class/`, `lab3/`) and a student's `my.vert`/`my.frag`. The viewer's
//! commands run under Xvfb for a few frames. `check` may say "does not match" (exit 1): that
//! is a verdict; it must never fail to compile (exit 2) unless there is no GPU.

use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Commands the docs show that are not shadelab's, and the file that runs each in CI (its
/// text must contain the command) or, for `None`, why it is not run.
const RUN_ELSEWHERE: &[(&str, Result<&str, &str>)] = &[
    ("cargo test", Ok(".ci/run")),
    ("SHADELAB_REQUIRE_GPU=1 cargo test", Ok(".ci/run")),
    ("bash .ci/run", Err("it is CI itself")),
    ("rustup target add wasm32-unknown-unknown", Ok(".ci/web")),
    (
        "cargo install trunk --version 0.21.14 --locked",
        Ok(".ci/web"),
    ),
    ("trunk build --release", Ok(".ci/web")),
    (
        "trunk serve",
        Err("a development server that runs until stopped"),
    ),
    (
        "sudo apt-get install mesa-vulkan-drivers libvulkan1",
        Ok(".ci/run"),
    ),
    (
        "sudo apt-get install libgl1-mesa-dri libglx-mesa0 libegl-mesa0",
        Ok(".ci/run"),
    ),
    ("sudo apt-get install xvfb xauth", Ok(".ci/run")),
];

/// The documents whose `sh` blocks are checked.
fn documents() -> Vec<PathBuf> {
    let root = Path::new(ROOT);
    let mut docs: Vec<PathBuf> = ["README.md", "ARCHITECTURE.md", "TESTING.md"]
        .iter()
        .map(|name| root.join(name))
        .collect();
    let mut more: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    more.sort();
    docs.extend(more);
    docs
}

/// The command lines of a document's fenced `sh` blocks, without their comments.
fn sh_lines(text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with("```") {
            inside = !inside && trimmed == "```sh";
            continue;
        }
        if inside {
            let command = trimmed.split(" #").next().unwrap_or_default().trim();
            if !command.is_empty() && !command.starts_with('#') {
                lines.push(command.to_string());
            }
        }
    }
    lines
}

/// shadelab's arguments, if the line runs shadelab.
fn shadelab_args(line: &str) -> Option<Vec<String>> {
    let words = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
    if let Some(rest) = line.strip_prefix("cargo run --release -- ") {
        Some(words(rest))
    } else if line == "cargo run --release" {
        Some(Vec::new())
    } else {
        line.strip_prefix("shadelab ").map(words)
    }
}

fn has_gpu() -> bool {
    shading_gpu::GpuContext::new_headless().is_ok()
}

fn require_gpu() -> bool {
    std::env::var("SHADELAB_REQUIRE_GPU").as_deref() == Ok("1")
}

fn has_xvfb() -> bool {
    Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// The files the docs' commands assume: the repository's assets, a class of submissions
/// (one that matches exercise N, one that does not, one that does not compile) and a
/// student's shaders.
fn scratch_folder() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let assets = Path::new(ROOT).join("assets");
    std::os::unix::fs::symlink(&assets, dir.path().join("assets")).unwrap();
    let exercise = |folder: &str, name: &str| {
        std::fs::read_to_string(assets.join("exercises").join(folder).join(name)).unwrap()
    };
    for (class, folder) in [("class", "02-specular"), ("lab3", "03-gouraud-to-phong")] {
        for (student, kind) in [("ada", "solution"), ("bob", "starter"), ("cy", "broken")] {
            let sub = dir.path().join(class).join(student);
            std::fs::create_dir_all(&sub).unwrap();
            let vertex = exercise(folder, "solution.vert");
            let fragment = match kind {
                "broken" => "void main() { this is not GLSL }\n".to_string(),
                _ => exercise(folder, &format!("{kind}.frag")),
            };
            std::fs::write(sub.join("shader.vert"), vertex).unwrap();
            std::fs::write(sub.join("shader.frag"), fragment).unwrap();
        }
    }
    std::fs::write(
        dir.path().join("my.vert"),
        exercise("03-gouraud-to-phong", "solution.vert"),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("my.frag"),
        exercise("03-gouraud-to-phong", "solution.frag"),
    )
    .unwrap();
    dir
}

/// Runs one documented shadelab command in `dir`; returns a failure's description.
fn run(doc: &Path, line: &str, mut args: Vec<String>, dir: &Path) -> Result<(), String> {
    let viewer = args.first().is_none_or(|a| a == "view");
    let mut command = if viewer {
        if !has_xvfb() {
            assert!(
                !require_gpu(),
                "SHADELAB_REQUIRE_GPU=1 but xvfb-run is missing"
            );
            eprintln!("NOT RUN (no xvfb-run): {line}");
            return Ok(());
        }
        if args.is_empty() {
            args.push("view".into());
        }
        args.extend(["--exit-after-frames".into(), "3".into()]);
        let mut c = Command::new("xvfb-run");
        c.args(["-a", "-s", "-screen 0 1280x800x24"])
            .arg(env!("CARGO_BIN_EXE_shadelab"))
            .env("HOME", dir)
            .env("XDG_RUNTIME_DIR", dir)
            .env_remove("WAYLAND_DISPLAY");
        c
    } else {
        Command::new(env!("CARGO_BIN_EXE_shadelab"))
    };
    let output = command
        .args(&args)
        .current_dir(dir)
        .output()
        .map_err(|e| format!("{line}: cannot run ({e})"))?;
    let code = output.status.code();
    let stderr = String::from_utf8_lossy(&output.stderr);
    let is_check = args.first().is_some_and(|a| a == "check");
    let fine = match code {
        Some(0) => true,
        // A verdict of "does not match" (a class with a starter in it).
        Some(1) => is_check,
        // Custom shaders need a GPU; without one, and only then, check says so.
        Some(2) => {
            is_check
                && !has_gpu()
                && !require_gpu()
                && stderr.contains("custom shaders need a GPU adapter")
        }
        _ => false,
    };
    if fine {
        Ok(())
    } else {
        Err(format!(
            "{}: `{line}` exited {code:?}:\n{stderr}",
            doc.display()
        ))
    }
}

#[test]
fn every_documented_command_runs() {
    let mut failures = Vec::new();
    let mut ran = 0;
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let dir = scratch_folder();
        for line in sh_lines(&text) {
            if let Some(args) = shadelab_args(&line) {
                ran += 1;
                if let Err(e) = run(&doc, &line, args, dir.path()) {
                    failures.push(e);
                }
            } else if !RUN_ELSEWHERE.iter().any(|(known, _)| *known == line)
                // Its version is held to Cargo.lock's below; .ci/web installs that one.
                && !line.starts_with("cargo install wasm-bindgen-cli --version ")
            {
                failures.push(format!(
                    "{}: `{line}` is neither a shadelab command nor listed in RUN_ELSEWHERE",
                    doc.display()
                ));
            }
        }
    }
    assert!(ran >= 8, "only {ran} shadelab commands found in the docs");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The commands the docs leave to CI are in the scripts that run them, as written.
#[test]
fn commands_left_to_ci_are_in_its_scripts() {
    for (command, place) in RUN_ELSEWHERE {
        let Ok(script) = place else { continue };
        let text = std::fs::read_to_string(Path::new(ROOT).join(script)).unwrap();
        // `sudo apt-get install A B` is `apt-get install ... A B` there (as root).
        let words: Vec<&str> = command
            .split_whitespace()
            .filter(|w| !matches!(*w, "sudo" | "apt-get" | "install"))
            .collect();
        let found = if command.contains("apt-get") {
            text.lines()
                .any(|l| l.contains("apt-get install") && words.iter().all(|w| l.contains(w)))
        } else if let Some(rest) = command.strip_prefix("SHADELAB_REQUIRE_GPU=1 ") {
            text.contains("export SHADELAB_REQUIRE_GPU=1") && text.contains(rest)
        } else {
            text.contains(command)
        };
        assert!(found, "{script} does not run `{command}`");
    }
}

/// The wasm-bindgen command line the docs install is the version in Cargo.lock (trunk
/// takes the one on PATH only when they are equal).
#[test]
fn the_documented_wasm_bindgen_is_the_locked_one() {
    let lock = std::fs::read_to_string(Path::new(ROOT).join("Cargo.lock")).unwrap();
    let locked = lock
        .split("[[package]]")
        .find(|p| p.contains("name = \"wasm-bindgen\"\n"))
        .and_then(|p| p.lines().find_map(|l| l.strip_prefix("version = ")))
        .map(|v| v.trim_matches('"').to_string())
        .expect("wasm-bindgen in Cargo.lock");
    let mut seen = 0;
    for doc in documents() {
        for line in sh_lines(&std::fs::read_to_string(&doc).unwrap()) {
            if let Some(rest) = line.strip_prefix("cargo install wasm-bindgen-cli --version ") {
                seen += 1;
                assert_eq!(rest.trim(), locked, "{}: `{line}`", doc.display());
            }
        }
    }
    assert!(seen > 0, "the docs say how to install wasm-bindgen-cli");
}
