//! `shadelab animate`: the artifacts that only show in motion, for slides. A sweep (orbit,
//! light, tessellation, shininess) renders one labelled frame per value, each with a
//! caption of the swept value, and writes them as a lossless animated PNG, as numbered
//! PNGs in a folder, or through ffmpeg as MP4 or WebM. Every frame is rendered before
//! anything is written, and each file is written atomically: an interrupted run leaves no
//! partial file.

mod output;

pub use output::{Frame, Output, VideoQuality, encode_apng, has_program, write_video};

use std::ops::ControlFlow;

use anyhow::{Result, bail};
use shading_core::glam::{Quat, Vec3};
use shading_core::image::Rgb8Image;
use shading_core::scene::{MeshKind, Scene};
use shading_core::shading::{ShadingMode, ShadingOptions};

use crate::backend::Backend;
use crate::backend::{compare_panels, prepare};
use crate::compose::{LabelledPanel, compose, compose_alpha};
use crate::text::{draw_text, text_width};

/// What changes from frame to frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// The camera turns about its target (degrees; a full turn by default).
    Orbit,
    /// The first light swings about the vertical axis through the target (degrees).
    Light,
    /// The mesh's tessellation parameter, one frame per integer value.
    Tessellation,
    /// The shininess h, logarithmically.
    Shininess,
}

/// How the frames are laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Flat, Gouraud and Phong side by side, labelled (as `shadelab compare`).
    Compare,
    /// One mode (`--mode`, or the scene's).
    Single,
}

/// What an animation sweeps and how (the command line's options without the files).
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    pub sweep: Sweep,
    pub frames: u32,
    pub fps: f32,
    pub from: Option<f32>,
    pub to: Option<f32>,
    pub layout: Layout,
    pub with_reference: bool,
    pub transparent: bool,
    /// A shader lab program drawn as a "My shader" panel after the compare layout's.
    pub lab: Option<crate::lab::LabProgramRef>,
}

/// The swept values, one per frame.
pub fn sweep_values(args: &Animation, scene: &Scene) -> Result<Vec<f32>> {
    let n = args.frames.max(1);
    let linear = |from: f32, to: f32, closed_loop: bool| -> Vec<f32> {
        let steps = if closed_loop { n } else { (n - 1).max(1) };
        (0..n)
            .map(|k| from + (to - from) * k as f32 / steps as f32)
            .collect()
    };
    Ok(match args.sweep {
        Sweep::Orbit => {
            let (from, to) = (args.from.unwrap_or(0.0), args.to.unwrap_or(360.0));
            // A full turn loops: its last frame is not the first again.
            linear(from, to, ((to - from).abs() - 360.0).abs() < 1e-3)
        }
        Sweep::Light => linear(args.from.unwrap_or(-90.0), args.to.unwrap_or(90.0), false),
        Sweep::Shininess => {
            let (from, to) = (args.from.unwrap_or(1.0), args.to.unwrap_or(1000.0));
            if !(from > 0.0 && to > 0.0) {
                bail!("--sweep shininess: --from and --to must be positive");
            }
            linear(from.ln(), to.ln(), false)
                .into_iter()
                .map(f32::exp)
                .collect()
        }
        Sweep::Tessellation => {
            let (low, high) = tessellation_range(scene.mesh.kind)?;
            let from = args.from.map_or(low, |v| v.round() as u32);
            let to = args.to.map_or(high, |v| v.round() as u32);
            let (a, b) = (from.min(to), from.max(to));
            let mut values: Vec<f32> = (a..=b).map(|v| v as f32).collect();
            if from > to {
                values.reverse();
            }
            values
        }
    })
}

/// The default range of a kind's tessellation parameter.
fn tessellation_range(kind: MeshKind) -> Result<(u32, u32)> {
    Ok(match kind {
        MeshKind::Icosphere | MeshKind::IrregularSphere => (0, 5),
        MeshKind::UvSphere => (3, 32),
        MeshKind::Torus => (3, 32),
        MeshKind::Cylinder => (3, 48),
        other => bail!(
            "--sweep tessellation: mesh kind `{}` has no tessellation parameter (the sphere kinds, the torus and the cylinder do)",
            other.name()
        ),
    })
}

/// The scene at one swept value, and the caption that says it.
pub fn frame_scene(base: &Scene, sweep: Sweep, value: f32) -> (Scene, String) {
    let mut scene = base.clone();
    let caption = match sweep {
        Sweep::Orbit => {
            let c = &mut scene.camera;
            let turn = Quat::from_axis_angle(c.up.normalize_or(Vec3::Y), value.to_radians());
            c.eye = c.target + turn * (c.eye - c.target);
            format!("camera orbit {value:.1} deg")
        }
        Sweep::Light => {
            let target = scene.camera.target;
            if let Some(light) = scene.lights.first_mut() {
                let turn = Quat::from_axis_angle(Vec3::Y, value.to_radians());
                light.position = target + turn * (light.position - target);
                light.direction = turn * light.direction;
            }
            format!("light 1 swung {value:.1} deg")
        }
        Sweep::Shininess => {
            scene.material.shininess = value;
            format!("shininess h = {value:.1}")
        }
        Sweep::Tessellation => {
            let v = value.round() as u32;
            let m = &mut scene.mesh;
            match m.kind {
                MeshKind::Icosphere | MeshKind::IrregularSphere => m.subdivisions = v,
                MeshKind::UvSphere => {
                    m.stacks = v;
                    m.slices = 2 * v;
                }
                MeshKind::Torus => {
                    m.minor_segments = v;
                    m.major_segments = 2 * v;
                }
                _ => m.segments = v,
            }
            format!("tessellation {v}")
        }
    };
    (scene, caption)
}

/// A caption strip under `image`.
fn with_caption(image: &Rgb8Image, caption: &str) -> Rgb8Image {
    let bar = (image.height / 14).clamp(18, 48);
    let mut out = Rgb8Image::new(image.width, image.height + bar, [24, 24, 30]);
    out.blit(image, 0, 0);
    let size = bar as f32 * 0.62;
    let x = (image.width as f32 - text_width(caption, size)) * 0.5;
    draw_text(
        &mut out,
        caption,
        x.max(2.0),
        image.height as f32 + bar as f32 * 0.16,
        size,
        [225, 225, 225],
    );
    out
}

/// The rendered animation: the scene as loaded, the frames, and the sweep's description
/// (embedded in the output, so the animation can be made again).
pub struct Rendered {
    pub scene: Scene,
    pub frames: Vec<Frame>,
    pub sweep: String,
}

/// Renders every frame of the animation of `scene` with `backend`; `progress(done, total)`
/// after each frame may stop it (an error then).
pub fn render_frames(
    scene: &Scene,
    args: &Animation,
    backend: &mut Backend,
    progress: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
) -> Result<Rendered> {
    let scene = scene.clone();
    let values = sweep_values(args, &scene)?;
    let mut prepared = prepare(&scene)?;
    backend.set_mesh(&prepared);
    let mut built = scene.mesh.clone();
    let mut frames = Vec::with_capacity(values.len());
    for (k, value) in values.iter().enumerate() {
        let (frame, caption) = frame_scene(&scene, args.sweep, *value);
        if frame.mesh != built {
            prepared = prepare(&frame)?;
            backend.set_mesh(&prepared);
            built = frame.mesh.clone();
        }
        let (panels, coverages) = match args.layout {
            Layout::Compare => {
                let (mut panels, mut coverages) =
                    compare_panels(&frame, &prepared, backend, args.with_reference)?;
                if let Some(lab) = &args.lab {
                    let (width, height) = (frame.image.width, frame.image.height);
                    let (image, coverage) =
                        backend.render_program(&frame, &prepared, lab, width, height)?;
                    panels.push(LabelledPanel {
                        title: "My shader".into(),
                        subtitle: "Shader lab GLSL".into(),
                        image,
                    });
                    coverages.push(coverage);
                }
                (panels, coverages)
            }
            Layout::Single => {
                let options = ShadingOptions { ..frame.shading };
                let (image, coverage) = backend.render_with_coverage(
                    &frame,
                    &prepared,
                    &options,
                    frame.image.width,
                    frame.image.height,
                )?;
                let caption =
                    shading_core::caption::panel_caption(&options, frame.lighting.model, false);
                let panel = LabelledPanel {
                    title: caption.title,
                    subtitle: caption.subtitle,
                    image,
                };
                (vec![panel], vec![coverage])
            }
        };
        let image = with_caption(&compose(&panels), &caption);
        // The caption strip under the panels is opaque, like the label bars.
        let alpha = args.transparent.then(|| {
            let mut alpha = compose_alpha(&panels, &coverages);
            alpha.resize((image.width * image.height) as usize, 255);
            alpha
        });
        frames.push(Frame {
            scene: frame,
            image,
            alpha,
        });
        if progress(k + 1, values.len()).is_break() {
            bail!(
                "stopped after {} of {} frames; nothing was written",
                k + 1,
                values.len()
            );
        }
    }
    let mode_note = if args.layout == Layout::Single {
        format!(
            " --layout single --mode {}",
            scene.shading.mode.label().to_lowercase()
        )
    } else if args.with_reference {
        " --with-reference".to_string()
    } else {
        String::new()
    };
    let sweep = format!(
        "shadelab animate --sweep {} --frames {} --fps {} --from {} --to {}{mode_note}; {}",
        format!("{:?}", args.sweep).to_lowercase(),
        values.len(),
        args.fps,
        values.first().copied().unwrap_or(0.0),
        values.last().copied().unwrap_or(0.0),
        backend.description
    );
    if scene.shading.mode == ShadingMode::Reference && !prepared.has_reference() {
        bail!("the reference mode needs an exact surface");
    }
    Ok(Rendered {
        scene,
        frames,
        sweep,
    })
}
