//! `shadelab animate`: checks the output before any frame is rendered, renders the frames
//! with the animation engine ([`crate::animate`]) and writes them.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use shading_core::scene::Scene;

use super::args::AnimateArgs;
use super::progress::{Interrupted, Progress, interrupted};
use super::render::load_scene;
use crate::animate::{
    Layout, Output, Rendered, VideoQuality, encode_apng, has_program, render_frames, sweep_values,
    write_video,
};
use crate::atomic_file::{check_can_create_in, write_atomically};
use crate::png_file::{Embedded, embeddable, encode_png_with_text};

/// `shadelab animate`.
pub fn run(args: &AnimateArgs) -> Result<String> {
    let output = Output::of(&args.scene.output)?;
    let force = args.scene.force;
    match &output {
        Output::AnimatedPng(path) | Output::Video(path) if path.exists() && !force => {
            bail!(
                "{}: already exists (use --force to overwrite)",
                path.display()
            )
        }
        Output::Video(path) if args.scene.transparent => bail!(
            "{}: --transparent needs an animated .png or a folder of PNGs (videos here have no alpha)",
            path.display()
        ),
        Output::Video(path) if !has_program("ffmpeg") => bail!(
            "{}: writing video needs the program `ffmpeg`, which was not found (install it, e.g. `apt install ffmpeg`, or write an animated .png)",
            path.display()
        ),
        _ => {}
    }
    // A read-only folder is said before the frames are rendered, not after.
    match &output {
        Output::Folder(dir) => {
            // The folder, or the nearest of its parents that exists (it is created later).
            let existing = dir
                .ancestors()
                .map(|a| {
                    if a.as_os_str().is_empty() {
                        Path::new(".")
                    } else {
                        a
                    }
                })
                .find(|a| a.is_dir())
                .unwrap_or(Path::new("."));
            check_can_create_in(existing, dir)?;
        }
        Output::AnimatedPng(path) | Output::Video(path) => {
            let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
            check_can_create_in(parent.unwrap_or(Path::new(".")), path)?;
        }
    }
    let (mut scene, _) = load_scene(&args.scene)?;
    if let Some(mode) = args.mode {
        scene.shading.mode = mode.into();
    }
    let mut backend = args.scene.backend()?.sharing_visibility();
    let mut animation = args.animation();
    if let (Some(vertex), Some(fragment)) = (&args.vertex, &args.fragment) {
        if args.layout != Layout::Compare {
            bail!(
                "--vertex and --fragment add a panel to the compare layout, not to --layout single"
            );
        }
        animation.lab = Some(super::render::lab_program(vertex, fragment, &backend)?);
    }
    super::progress::catch_interrupts();
    let total = sweep_values(&animation, &scene)?.len();
    let bar = Progress::new("shadelab animate", total, "frames");
    let started = web_time::Instant::now();
    let mut rendered = 0;
    let mut progress = |done: usize, total: usize| {
        rendered = done;
        let ms_a_frame = started.elapsed().as_secs_f64() * 1000.0 / done as f64;
        bar.advance(done);
        bar.message(&format!("{ms_a_frame:.0} ms a frame"));
        if done.is_multiple_of(10) || done == total {
            bar.plain(&format!(
                "shadelab animate: frame {done}/{total} ({ms_a_frame:.0} ms a frame)"
            ));
        }
        if interrupted() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let result = render_frames(&scene, &animation, &mut backend, &mut progress);
    let Rendered {
        scene,
        frames,
        sweep,
    } = result.map_err(|e| stopped(e, format!(" after {rendered} of {total} frames")))?;
    bar.message("writing");
    let embedded = |frame_scene: &Scene| Embedded {
        scene_toml: embeddable(frame_scene).to_toml_string(),
        command: "animate".into(),
        description: sweep.clone(),
    };
    let (width, height) = frames
        .first()
        .map_or((0, 0), |f| (f.image.width, f.image.height));
    let lab_text = animation
        .lab
        .as_ref()
        .map(crate::lab::LabProgramRef::png_text);
    let extra = lab_text.as_ref().map_or(&[][..], |t| t.as_slice());
    match output {
        Output::AnimatedPng(path) => {
            let bytes = encode_apng(&frames, args.fps, &embedded(&scene), extra)?;
            unless_interrupted()?;
            write_atomically(&path, &bytes, force)?;
            Ok(format!(
                "wrote {} ({} frames, {width}x{height}, animated PNG)",
                path.display(),
                frames.len()
            ))
        }
        Output::Folder(dir) => {
            let names: Vec<PathBuf> = (1..=frames.len())
                .map(|k| dir.join(format!("frame-{k:04}.png")))
                .collect();
            if !force && let Some(existing) = names.iter().find(|p| p.exists()) {
                bail!(
                    "{}: already exists (use --force to overwrite)",
                    existing.display()
                );
            }
            // Encoded before the first is written, so that a failure writes nothing.
            let encoded: Vec<Vec<u8>> = frames
                .iter()
                .map(|f| {
                    encode_png_with_text(&f.image, f.alpha.as_deref(), &embedded(&f.scene), extra)
                })
                .collect::<Result<_>>()?;
            // The folder is made only now, so that an interrupted run leaves none. From
            // here on Ctrl+C waits for the last frame: the folder is complete or absent.
            unless_interrupted()?;
            // The folders this run creates (the frames' folder and any missing parent).
            let created: Vec<PathBuf> = dir
                .ancestors()
                .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
                .map(Path::to_path_buf)
                .collect();
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
            for (k, (name, bytes)) in names.iter().zip(&encoded).enumerate() {
                if let Err(e) = write_atomically(name, bytes, force) {
                    // A failed write (a full disk) leaves no frame of this run: the frames
                    // written so far (with --force, ones they replaced are gone too) and
                    // the folders made for them are removed.
                    for written in &names[..k] {
                        let _ = std::fs::remove_file(written);
                    }
                    for folder in &created {
                        let _ = std::fs::remove_dir(folder);
                    }
                    return Err(e);
                }
            }
            Ok(format!(
                "wrote {} frames ({width}x{height}) to {}",
                names.len(),
                dir.display()
            ))
        }
        Output::Video(path) => {
            let quality = if args.lossless {
                VideoQuality::Lossless
            } else {
                VideoQuality::Playable
            };
            // Ctrl+C on a terminal reaches ffmpeg too (one process group); SIGTERM only
            // this process, which then lets ffmpeg finish and throws its file away.
            write_video(&path, &frames, args.fps, quality, force, &interrupted)
                .map_err(|e| stopped(e, " while writing the video".into()))
        }
    }
}

/// `error`, or [`Interrupted`] when Ctrl+C stopped the run (`when`: how far it got).
fn stopped(error: anyhow::Error, when: String) -> anyhow::Error {
    if interrupted() {
        Interrupted {
            command: "animate",
            when,
        }
        .into()
    } else {
        error
    }
}

/// [`Interrupted`] if Ctrl+C came while the frames were encoded: nothing is written yet.
fn unless_interrupted() -> Result<()> {
    if interrupted() {
        return Err(Interrupted {
            command: "animate",
            when: " before writing".into(),
        }
        .into());
    }
    Ok(())
}
