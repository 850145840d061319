//! `shadelab animate`: checks the output before any frame is rendered, renders the frames
//! with the animation engine ([`crate::animate`]) and writes them.

use std::ops::ControlFlow;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use shading_core::scene::Scene;

use super::args::AnimateArgs;
use super::render::load_scene;
use crate::animate::{
    Layout, Output, Rendered, VideoQuality, encode_apng, has_program, render_frames, write_video,
};
use crate::atomic_file::write_atomically;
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
    let started = web_time::Instant::now();
    let mut progress = |done: usize, total: usize| {
        if done.is_multiple_of(10) || done == total {
            eprintln!(
                "shadelab animate: frame {done}/{total} ({:.0} ms a frame)",
                started.elapsed().as_secs_f64() * 1000.0 / done as f64
            );
        }
        ControlFlow::Continue(())
    };
    let Rendered {
        scene,
        frames,
        sweep,
    } = render_frames(&scene, &animation, &mut backend, &mut progress)?;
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
            write_atomically(&path, &bytes, force)?;
            Ok(format!(
                "wrote {} ({} frames, {width}x{height}, animated PNG)",
                path.display(),
                frames.len()
            ))
        }
        Output::Folder(dir) => {
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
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
            for (name, bytes) in names.iter().zip(&encoded) {
                write_atomically(name, bytes, force)?;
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
            write_video(&path, &frames, args.fps, quality, force)
        }
    }
}
