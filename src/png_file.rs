//! PNG files: written atomically (a temporary file in the same folder, then a rename or a
//! no-clobber link), never overwriting unless asked, with the full scene embedded as an
//! iTXt chunk so that every exported image can be reproduced.

use std::path::Path;

use anyhow::{Context, Result, bail};
use shading_core::image::Rgb8Image;
use shading_core::scene::{MeshKind, Scene};

/// The iTXt keyword holding the scene's TOML.
pub const SCENE_KEYWORD: &str = "shadelab:scene";
/// The iTXt keyword saying which command made the image (`render` or `compare`).
pub const COMMAND_KEYWORD: &str = "shadelab:command";

/// What is embedded besides the pixels.
#[derive(Clone, Debug, Default)]
pub struct Embedded {
    pub scene_toml: String,
    pub command: String,
    pub description: String,
}

/// Encodes `image` as PNG bytes with the embedded text.
pub fn encode_png(image: &Rgb8Image, embedded: &Embedded) -> Result<Vec<u8>> {
    encode_png_with_alpha(image, None, embedded)
}

/// [`encode_png`], as RGBA with `alpha` (one byte a pixel) where given.
pub fn encode_png_with_alpha(
    image: &Rgb8Image,
    alpha: Option<&[u8]>,
    embedded: &Embedded,
) -> Result<Vec<u8>> {
    encode_png_with_text(image, alpha, embedded, &[])
}

/// The keywords of a shader lab program's two sources in a PNG.
pub const VERTEX_KEYWORD: &str = "shadelab:vertex-shader";
pub const FRAGMENT_KEYWORD: &str = "shadelab:fragment-shader";

/// [`encode_png_with_alpha`], with further (keyword, text) chunks: a custom shader's
/// sources, so that the image says what drew it.
pub fn encode_png_with_text(
    image: &Rgb8Image,
    alpha: Option<&[u8]>,
    embedded: &Embedded,
    extra: &[(&str, &str)],
) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, image.width, image.height);
        encoder.set_color(if alpha.is_some() {
            png::ColorType::Rgba
        } else {
            png::ColorType::Rgb
        });
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        // A plot has no scene: it gets no scene chunk, so `--from-png` refuses it.
        if !embedded.scene_toml.is_empty() {
            encoder.add_itxt_chunk(SCENE_KEYWORD.into(), embedded.scene_toml.clone())?;
        }
        encoder.add_itxt_chunk(COMMAND_KEYWORD.into(), embedded.command.clone())?;
        encoder.add_text_chunk(
            "Software".into(),
            format!("shadelab {}", env!("CARGO_PKG_VERSION")),
        )?;
        if !embedded.description.is_empty() {
            encoder.add_itxt_chunk("Description".into(), embedded.description.clone())?;
        }
        for (keyword, text) in extra {
            encoder.add_itxt_chunk((*keyword).into(), (*text).into())?;
        }
        let mut writer = encoder.write_header()?;
        match alpha {
            Some(alpha) => writer.write_image_data(&with_alpha(image, alpha))?,
            None => writer.write_image_data(&image.pixels)?,
        }
        writer.finish()?;
    }
    Ok(bytes)
}

/// RGBA bytes of `image` with `alpha`.
#[must_use]
pub fn with_alpha(image: &Rgb8Image, alpha: &[u8]) -> Vec<u8> {
    image
        .pixels
        .chunks_exact(3)
        .zip(alpha)
        .flat_map(|(rgb, a)| [rgb[0], rgb[1], rgb[2], *a])
        .collect()
}

/// Alpha from coverage: 255 where covered, 0 elsewhere.
#[must_use]
pub fn coverage_alpha(coverage: &[bool]) -> Vec<u8> {
    coverage.iter().map(|c| if *c { 255 } else { 0 }).collect()
}

/// Reads a PNG's text chunks (iTXt), as (keyword, text) pairs in the file's order.
pub fn read_text_chunks(path: &Path) -> Result<Vec<(String, String)>> {
    let file =
        std::fs::File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let reader = decoder
        .read_info()
        .with_context(|| format!("{}: not a PNG file", path.display()))?;
    Ok(reader
        .info()
        .utf8_text
        .iter()
        .filter_map(|c| Some((c.keyword.clone(), c.get_text().ok()?)))
        .collect())
}

/// Reads the embedded scene (and the command that made the image) from a PNG.
pub fn read_embedded(path: &Path) -> Result<(Scene, String)> {
    let chunks = read_text_chunks(path)?;
    let text = |keyword: &str| {
        chunks
            .iter()
            .find(|(k, _)| k == keyword)
            .map(|(_, text)| text.clone())
    };
    let Some(scene_toml) = text(SCENE_KEYWORD) else {
        bail!(
            "{}: no shadelab scene embedded (was it exported by shadelab?)",
            path.display()
        );
    };
    let command = text(COMMAND_KEYWORD).unwrap_or_else(|| "render".into());
    let scene = Scene::from_toml_str(&scene_toml, path).map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok((scene, command))
}

/// Reads a PNG's pixels as 8-bit RGB (for tests and comparisons).
pub fn read_rgb8(path: &Path) -> Result<Rgb8Image> {
    let file =
        std::fs::File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder
        .read_info()
        .with_context(|| format!("{}: not a PNG file", path.display()))?;
    let mut buffer = vec![0; reader.output_buffer_size().unwrap_or(0)];
    let frame = reader
        .next_frame(&mut buffer)
        .with_context(|| format!("{}: corrupt PNG", path.display()))?;
    let channels = frame.color_type.samples();
    let mut pixels = Vec::with_capacity((frame.width * frame.height * 3) as usize);
    for px in buffer[..frame.buffer_size()].chunks_exact(channels) {
        match channels {
            1 | 2 => pixels.extend_from_slice(&[px[0]; 3]),
            _ => pixels.extend_from_slice(&px[..3]),
        }
    }
    Ok(Rgb8Image {
        width: frame.width,
        height: frame.height,
        pixels,
    })
}

/// The scene as embedded in a PNG: an OBJ path made absolute, so `--from-png` works from
/// any folder.
pub fn embeddable(scene: &Scene) -> Scene {
    let mut embedded = scene.clone();
    if let (MeshKind::Obj, Some(path)) = (embedded.mesh.kind, &scene.mesh.path) {
        let full = scene.base_dir().join(path);
        embedded.mesh.path = Some(full.canonicalize().unwrap_or(full));
    }
    embedded
}
