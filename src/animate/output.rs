//! What `shadelab animate` writes, chosen by the output's name: an animated PNG (lossless
//! 8-bit RGB or RGBA, the scene and the sweep embedded), numbered PNGs in a folder, or a
//! video through ffmpeg.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use shading_core::image::Rgb8Image;
use shading_core::scene::Scene;

use crate::png_file::{COMMAND_KEYWORD, Embedded, SCENE_KEYWORD, encode_png, with_alpha};

/// How the frames are written, from the output's name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Output {
    AnimatedPng(PathBuf),
    Folder(PathBuf),
    /// Through ffmpeg: MP4 (H.264) or WebM (VP9), as [`VideoQuality`] says.
    Video(PathBuf),
}

impl Output {
    /// `*.png` an animated PNG, a name ending in `/` or an existing folder numbered PNGs,
    /// `*.mp4` and `*.webm` a video.
    pub fn of(path: &Path) -> Result<Self> {
        let text = path.to_string_lossy();
        if text.ends_with('/') || path.is_dir() {
            return Ok(Self::Folder(path.to_path_buf()));
        }
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_lowercase)
        {
            Some(e) if e == "png" => Ok(Self::AnimatedPng(path.to_path_buf())),
            Some(e) if e == "mp4" || e == "webm" => Ok(Self::Video(path.to_path_buf())),
            _ => bail!(
                "{}: give an output ending in .png (animated PNG), .mp4 or .webm (ffmpeg), or / (a folder of numbered PNGs)",
                path.display()
            ),
        }
    }
}

/// One frame: its scene, its pixels, and (with `--transparent`) its alpha.
pub struct Frame {
    pub scene: Scene,
    pub image: Rgb8Image,
    pub alpha: Option<Vec<u8>>,
}

/// Encodes the frames as an animated PNG (lossless, 8-bit RGB or RGBA: no palette), with
/// the scene and the sweep embedded.
///
/// `extra` holds further (keyword, text) chunks: a "My shader" panel's sources.
pub fn encode_apng(
    frames: &[Frame],
    fps: f32,
    embedded: &Embedded,
    extra: &[(&str, &str)],
) -> Result<Vec<u8>> {
    let Some(first) = frames.first().map(|f| &f.image) else {
        bail!("no frames");
    };
    let rgba = frames.iter().all(|f| f.alpha.is_some());
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, first.width, first.height);
        encoder.set_color(if rgba {
            png::ColorType::Rgba
        } else {
            png::ColorType::Rgb
        });
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        // fdeflate's fast mode: several times quicker than the default on 60 large frames.
        encoder.set_compression(png::Compression::Fast);
        encoder.set_animated(frames.len() as u32, 0)?;
        // The delay as a fraction of a second: 1000 / (fps * 1000).
        let denominator = (fps.clamp(0.1, 240.0) * 100.0).round() as u16;
        encoder.set_frame_delay(100, denominator)?;
        encoder.add_itxt_chunk(SCENE_KEYWORD.into(), embedded.scene_toml.clone())?;
        encoder.add_itxt_chunk(COMMAND_KEYWORD.into(), embedded.command.clone())?;
        encoder.add_itxt_chunk("Description".into(), embedded.description.clone())?;
        for (keyword, text) in extra {
            encoder.add_itxt_chunk((*keyword).into(), (*text).into())?;
        }
        let mut writer = encoder.write_header()?;
        for frame in frames {
            let image = &frame.image;
            if (image.width, image.height) != (first.width, first.height) {
                bail!("frames differ in size");
            }
            match (&frame.alpha, rgba) {
                (Some(alpha), true) => writer.write_image_data(&with_alpha(image, alpha))?,
                _ => writer.write_image_data(&image.pixels)?,
            }
        }
        writer.finish()?;
    }
    Ok(bytes)
}

/// Whether `program` runs (`program -version`).
pub fn has_program(program: &str) -> bool {
    Command::new(program)
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// How a video is encoded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VideoQuality {
    /// What every player and slide program plays: H.264 4:2:0 (`yuv420p`, sizes padded to
    /// even, `+faststart`) for MP4, VP9 4:2:0 for WebM, both at a high quality.
    #[default]
    Playable,
    /// The full chroma without loss, for analysis: H.264 4:4:4 at `-qp 0` (High 4:4:4
    /// Predictive, which QuickTime, Safari and hardware decoders do not play; its YUV
    /// differs from the frames' RGB by rounding) or lossless VP9.
    Lossless,
}

impl VideoQuality {
    /// ffmpeg's arguments for the codec of a file with this extension.
    fn codec_args(self, extension: &str) -> &'static [&'static str] {
        let webm = extension.eq_ignore_ascii_case("webm");
        // Padding to even sizes: 4:2:0 halves the chroma in both directions.
        match (self, webm) {
            (Self::Playable, false) => &[
                "-c:v",
                "libx264",
                "-pix_fmt",
                "yuv420p",
                "-crf",
                "16",
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-movflags",
                "+faststart",
            ],
            (Self::Playable, true) => &[
                "-c:v",
                "libvpx-vp9",
                "-pix_fmt",
                "yuv420p",
                "-crf",
                "20",
                "-b:v",
                "0",
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            ],
            (Self::Lossless, false) => &["-c:v", "libx264", "-pix_fmt", "yuv444p", "-qp", "0"],
            (Self::Lossless, true) => &["-c:v", "libvpx-vp9", "-lossless", "1"],
        }
    }
}

/// A file that is removed when dropped: the partial video, so that a failed or interrupted
/// run leaves nothing (once in place under its own name, nothing is left to remove).
struct Partial(PathBuf);

impl Drop for Partial {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Runs ffmpeg on the frames in a temporary folder, into a file beside `path` that ffmpeg
/// creates (so it gets the user's usual permissions, as every other output does), then
/// renames it into place. `stop()` is asked after each frame written to the folder and
/// before the video is put in place: when it says yes, nothing is written (an error).
pub fn write_video(
    path: &Path,
    frames: &[Frame],
    fps: f32,
    quality: VideoQuality,
    force: bool,
    stop: &dyn Fn() -> bool,
) -> Result<String> {
    let stopped = || anyhow::anyhow!("{}: stopped; nothing was written", path.display());
    let dir = tempfile::Builder::new()
        .prefix("shadelab-frames-")
        .tempdir()
        .context("cannot create a temporary folder")?;
    for (k, frame) in frames.iter().enumerate() {
        let bytes = encode_png(&frame.image, &Embedded::default())?;
        let frame_path = dir.path().join(format!("frame-{:04}.png", k + 1));
        std::fs::write(&frame_path, bytes).with_context(|| {
            format!(
                "{}: cannot write its frames to {}",
                path.display(),
                frame_path.display()
            )
        })?;
        if stop() {
            return Err(stopped());
        }
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("mp4");
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let partial = Partial(parent.join(format!(
        ".{file_name}.{}.partial.{extension}",
        std::process::id()
    )));
    let _ = std::fs::remove_file(&partial.0);
    let output = Command::new("ffmpeg")
        .args([
            "-y",
            "-loglevel",
            "error",
            "-framerate",
            &fps.to_string(),
            "-i",
        ])
        .arg(dir.path().join("frame-%04d.png"))
        .args(quality.codec_args(extension))
        .arg(&partial.0)
        .stdin(std::process::Stdio::null())
        .output()
        .context("running ffmpeg")?;
    if stop() {
        return Err(stopped());
    }
    // At `-loglevel error` anything on stderr is an error: ffmpeg exits with 0 when it
    // cannot write the file's trailer (a full disk), leaving a truncated video.
    let errors = String::from_utf8_lossy(&output.stderr);
    let first_error = errors.lines().map(str::trim).find(|l| !l.is_empty());
    if !output.status.success() || first_error.is_some() {
        // ffmpeg names the partial file; the user knows the one asked for.
        let why = first_error
            .map(|l| l.replace(&partial.0.display().to_string(), "the file"))
            .unwrap_or_else(|| output.status.to_string());
        bail!(
            "{}: ffmpeg failed ({why}); nothing was written",
            path.display()
        );
    }
    if path.exists() && !force {
        bail!(
            "{}: already exists (use --force to overwrite)",
            path.display()
        );
    }
    if force {
        std::fs::rename(&partial.0, path)
            .with_context(|| format!("{}: cannot write", path.display()))?;
    } else {
        // A hard link fails if the file appeared meanwhile: no race can clobber it.
        match std::fs::hard_link(&partial.0, path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => bail!(
                "{}: already exists (use --force to overwrite)",
                path.display()
            ),
            Err(_) => std::fs::rename(&partial.0, path)
                .with_context(|| format!("{}: cannot write", path.display()))?,
        }
    }
    Ok(format!(
        "wrote {} ({} frames, ffmpeg{})",
        path.display(),
        frames.len(),
        match quality {
            VideoQuality::Playable => "",
            VideoQuality::Lossless => ", lossless",
        }
    ))
}
