//! `shadelab check`: a student's shaders (or a folder of submissions) rendered beside the
//! built-in target on a scene, with the verdict. Exit status: 0 matches, 1 does not match,
//! 2 does not compile or cannot run (no GPU adapter, a missing file), 130 a `--submissions`
//! run stopped by Ctrl+C (no CSV written).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, anyhow, bail};
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::verdict::Verdict;
use shading_gpu::glsl::Stage;

use super::args::CheckArgs;
use super::progress::{Interrupted, Progress, interrupted};
use crate::atomic_file::write_atomically;
use crate::backend::{Backend, RendererChoice, prepare};
use crate::lab::exercises::{EXERCISES, exercise};
use crate::lab::{CHECK_PROGRAM_ID, LabSources, LabTarget, check_program, located};

/// What happened to one program.
enum Outcome {
    Checked(Verdict),
    /// It did not compile (or the GPU refused it): where, and the message.
    Refused {
        file: Option<PathBuf>,
        error: String,
    },
}

impl Outcome {
    fn verdict_word(&self) -> &'static str {
        match self {
            Self::Checked(v) if v.matches() => "matches",
            Self::Checked(_) => "does not match",
            Self::Refused { .. } => "does not compile",
        }
    }

    fn exit_code(&self) -> u8 {
        match self {
            Self::Checked(v) if v.matches() => 0,
            Self::Checked(_) => 1,
            Self::Refused { .. } => 2,
        }
    }
}

/// The GPU, set up for one scene's checks.
struct Session {
    backend: Backend,
    scene: Scene,
    prepared: PreparedMesh,
    target: LabTarget,
    threshold: f64,
    mesh_has_lab_inputs: bool,
}

impl Session {
    /// Compiles and checks one program.
    fn check(&mut self, sources: &LabSources, vertex: &Path, fragment: &Path) -> Result<Outcome> {
        let program = match crate::lab::compile(sources) {
            Ok(program) => program,
            Err(e) => {
                let file = match e.stage {
                    Stage::Vertex => vertex,
                    Stage::Fragment => fragment,
                };
                return Ok(Outcome::Refused {
                    file: Some(file.to_path_buf()),
                    error: located(&e, vertex, fragment),
                });
            }
        };
        if let Err(e) = self.backend.set_program(CHECK_PROGRAM_ID, &program) {
            return Ok(Outcome::Refused {
                file: None,
                error: format!("{e:#}"),
            });
        }
        if !self.mesh_has_lab_inputs {
            self.backend.set_mesh(&self.prepared);
            self.mesh_has_lab_inputs = true;
        }
        let checked = check_program(
            &mut self.backend,
            &self.scene,
            &self.prepared,
            self.target,
            CHECK_PROGRAM_ID,
            self.threshold,
        )?;
        Ok(Outcome::Checked(checked.verdict))
    }
}

/// The scene and target the arguments name.
fn scene_and_target(args: &CheckArgs) -> Result<(Scene, LabTarget, String)> {
    let chosen = match args.exercise {
        Some(n) => Some(exercise(n).ok_or_else(|| {
            anyhow!(
                "--exercise {n}: there are exercises 1 to {}",
                EXERCISES.len()
            )
        })?),
        None => None,
    };
    let (scene, origin) = match (&args.scene, chosen) {
        (Some(path), _) => (
            Scene::load(path).map_err(|e| anyhow!("{e}"))?,
            path.display().to_string(),
        ),
        (None, Some(ex)) => (
            ex.scene().map_err(|e| anyhow!("{e}"))?,
            format!("exercise {} ({})", ex.number, ex.title),
        ),
        (None, None) => bail!("give a scene file, or --exercise N"),
    };
    let target = match (args.against, chosen) {
        (Some(t), _) => t,
        (None, Some(ex)) => ex.target,
        (None, None) => bail!("give the target: --against flat|gouraud|phong|blinn-phong"),
    };
    let scene = args.overrides.apply(scene, Path::new(&origin))?;
    Ok((scene, target, origin))
}

fn read_source(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))
}

fn json_line(name: Option<&str>, outcome: &Outcome, session: &Session, origin: &str) -> String {
    let mut object = serde_json::json!({
        "verdict": outcome.verdict_word(),
        "matches": outcome.exit_code() == 0,
        "target": session.target.name(),
        "scene": origin,
        "width": session.scene.image.width,
        "height": session.scene.image.height,
        "threshold": session.threshold,
        "renderer": session.backend.description,
    });
    if let Some(name) = name {
        object["name"] = name.into();
    }
    match outcome {
        Outcome::Checked(v) => {
            object["target_covered_pixels"] = v.target_covered.into();
            object["share_within_one"] = v.share_within_one().into();
            object["max_difference"] = v.max_difference.into();
            object["coverage_mismatch"] = v.coverage_mismatch.into();
        }
        Outcome::Refused { file, error } => {
            object["error"] = error.as_str().into();
            if let Some(file) = file {
                object["file"] = file.display().to_string().into();
            }
        }
    }
    object.to_string()
}

fn text_line(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Checked(v) => v.summary(),
        Outcome::Refused { error, .. } => format!("does not compile: {error}"),
    }
}

/// `shadelab check`; prints its report and returns the exit status.
pub fn run(args: &CheckArgs) -> ExitCode {
    match run_checks(args) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            if let Some(interrupted) = e.downcast_ref::<Interrupted>() {
                eprintln!("{interrupted}");
                return ExitCode::from(Interrupted::EXIT_STATUS);
            }
            eprintln!("shadelab check: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run_checks(args: &CheckArgs) -> Result<u8> {
    if !(0.0..=1.0).contains(&args.threshold) {
        bail!(
            "--threshold {}: give a share between 0 and 1",
            args.threshold
        );
    }
    if let Some(csv) = &args.csv
        && csv.exists()
        && !args.force
    {
        bail!(
            "{}: already exists (use --force to overwrite)",
            csv.display()
        );
    }
    let (scene, target, origin) = scene_and_target(args)?;
    if args.renderer == RendererChoice::Cpu {
        bail!(
            "custom shaders need a GPU adapter (lavapipe, Mesa's software Vulkan, counts); --renderer cpu cannot run them"
        );
    }
    let backend = Backend::new(RendererChoice::Gpu).map_err(|e| {
        anyhow!(
            "custom shaders need a GPU adapter (lavapipe, Mesa's software Vulkan, counts): {e:#}"
        )
    })?;
    let prepared = prepare(&scene)?;
    let mut session = Session {
        backend,
        scene,
        prepared,
        target,
        threshold: args.threshold,
        mesh_has_lab_inputs: false,
    };
    match (&args.submissions, &args.vertex, &args.fragment) {
        (Some(dir), _, _) => check_submissions(args, &mut session, dir, &origin),
        (None, Some(vertex), Some(fragment)) => {
            let sources = LabSources {
                vertex: read_source(vertex)?,
                fragment: read_source(fragment)?,
            };
            let outcome = session.check(&sources, vertex, fragment)?;
            if args.json {
                println!("{}", json_line(None, &outcome, &session, &origin));
            } else {
                println!(
                    "{} + {} against {} on {origin} ({}x{}, {}):",
                    vertex.display(),
                    fragment.display(),
                    target.label(),
                    session.scene.image.width,
                    session.scene.image.height,
                    session.backend.description
                );
                println!("{}", text_line(&outcome));
            }
            if let Outcome::Refused { error, .. } = &outcome
                && !args.json
            {
                eprintln!("{error}");
            }
            Ok(outcome.exit_code())
        }
        _ => bail!("give --vertex and --fragment, or --submissions DIR"),
    }
}

/// One submission folder's two files, or why it is not one.
fn submission_files(dir: &Path) -> Result<(PathBuf, PathBuf), String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries.filter_map(|e| Some(e.ok()?.path())).collect();
    files.sort();
    let with = |ext: &str| -> Vec<PathBuf> {
        files
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == ext))
            .cloned()
            .collect()
    };
    let (verts, frags) = (with("vert"), with("frag"));
    match (verts.as_slice(), frags.as_slice()) {
        ([v], [f]) => Ok((v.clone(), f.clone())),
        _ => Err(format!(
            "{}: a submission holds one .vert and one .frag; found {} and {}",
            dir.display(),
            verts.len(),
            frags.len()
        )),
    }
}

/// A CSV field, quoted.
fn csv_field(text: &str) -> String {
    format!(
        "\"{}\"",
        text.replace('"', "\"\"").replace(['\n', '\r'], " ")
    )
}

fn check_submissions(
    args: &CheckArgs,
    session: &mut Session,
    dir: &Path,
    origin: &str,
) -> Result<u8> {
    let mut folders: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("{}: cannot read the submissions folder", dir.display()))?
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.is_dir())
        .collect();
    folders.sort();
    if folders.is_empty() {
        bail!("{}: no submission folders in it", dir.display());
    }
    let mut csv = String::from(
        "name,verdict,share_within_one,max_difference,coverage_mismatch,target_covered_pixels,first_error\n",
    );
    super::progress::catch_interrupts();
    let bar = Progress::new("shadelab check", folders.len(), "submissions");
    let mut all_match = true;
    for (k, folder) in folders.iter().enumerate() {
        if interrupted() {
            return Err(Interrupted {
                command: "check",
                when: format!(" after {k} of {} submissions", folders.len()),
            }
            .into());
        }
        let name = folder
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let outcome = match submission_files(folder) {
            Err(why) => Outcome::Refused {
                file: None,
                error: why,
            },
            Ok((vertex, fragment)) => match (read_source(&vertex), read_source(&fragment)) {
                (Ok(v), Ok(f)) => {
                    let sources = LabSources {
                        vertex: v,
                        fragment: f,
                    };
                    session.check(&sources, &vertex, &fragment)?
                }
                (Err(e), _) | (_, Err(e)) => Outcome::Refused {
                    file: None,
                    error: format!("{e:#}"),
                },
            },
        };
        all_match &= outcome.exit_code() == 0;
        bar.suspend(|| {
            if args.json {
                println!("{}", json_line(Some(&name), &outcome, session, origin));
            } else {
                println!("{name}: {}", text_line(&outcome));
            }
        });
        bar.advance(k + 1);
        let row = match &outcome {
            Outcome::Checked(v) => format!(
                "{},{},{:.6},{},{},{},\n",
                csv_field(&name),
                outcome.verdict_word(),
                v.share_within_one(),
                v.max_difference,
                v.coverage_mismatch,
                v.target_covered
            ),
            Outcome::Refused { error, .. } => format!(
                "{},{},,,,,{}\n",
                csv_field(&name),
                outcome.verdict_word(),
                csv_field(error)
            ),
        };
        csv.push_str(&row);
    }
    drop(bar);
    if interrupted() {
        return Err(Interrupted {
            command: "check",
            when: " before writing".into(),
        }
        .into());
    }
    if let Some(path) = &args.csv {
        write_atomically(path, csv.as_bytes(), args.force)?;
        if !args.json {
            println!("wrote {} ({} submissions)", path.display(), folders.len());
        }
    }
    Ok(u8::from(!all_match))
}
