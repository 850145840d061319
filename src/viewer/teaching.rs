//! The lessons' views for the fourth panel: the first derivative of a panel in false colour
//! (Mach bands made visible on a projector; CPU work, on the float framebuffer), the angular
//! error of the vertex normals against the exact surface (shading-core's
//! `render_normal_error`; on the GPU `shaders/normal_error.wgsl` draws it), and the
//! lecture's textbook scanline interpolation of a quad (rotatable by 90 degrees, with a
//! marked surface point).

use shading_core::camera::Camera;
use shading_core::color::{Gamma, encode, saturate_rgb};
use shading_core::glam::Vec2;
use shading_core::illumination::illuminate;
use shading_core::image::Rgb8Image;
use shading_core::mesh::{Mesh, RenderMesh};
use shading_core::raster::scanline::ScreenPolygon;
use shading_core::raster::{Framebuffer, NO_TRIANGLE};
use shading_core::scene::Scene;
use shading_core::shading::ShadingOptions;

use super::heatmap::heat_color;
use shading_core::normal_error::{NORMAL_ERROR_MAX_DEG, render_normal_error, vertex_normal_errors};

/// The horizontal and vertical derivative of the displayed intensity, as a heat map: where
/// the slope of the shading changes abruptly (polygon edges under Gouraud), the colour
/// changes abruptly too.
#[must_use]
pub fn derivative_image(fb: &Framebuffer, gamma: Gamma) -> (Rgb8Image, String) {
    let (w, h) = (fb.width as usize, fb.height as usize);
    let luma = |i: usize| {
        let c = fb.color[i];
        0.2126 * encode(c.x, gamma) + 0.7152 * encode(c.y, gamma) + 0.0722 * encode(c.z, gamma)
    };
    let mut gradient = vec![0.0f32; w * h];
    for y in 1..h.saturating_sub(1) {
        for x in 1..w.saturating_sub(1) {
            let i = y * w + x;
            let neighbours = [i - 1, i + 1, i - w, i + w];
            if neighbours
                .iter()
                .chain([&i])
                .any(|&k| fb.triangle[k] == NO_TRIANGLE)
            {
                continue;
            }
            let gx = 0.5 * (luma(i + 1) - luma(i - 1));
            let gy = 0.5 * (luma(i + w) - luma(i - w));
            gradient[i] = (gx * gx + gy * gy).sqrt();
        }
    }
    let mut sorted: Vec<f32> = gradient.iter().copied().filter(|g| *g > 0.0).collect();
    sorted.sort_by(f32::total_cmp);
    let scale = sorted
        .get(sorted.len() * 98 / 100)
        .copied()
        .unwrap_or(1.0)
        .max(1e-6);
    let mut image = Rgb8Image::new(fb.width, fb.height, [10, 10, 14]);
    for (i, g) in gradient.iter().enumerate() {
        if fb.triangle[i] != NO_TRIANGLE {
            image.set((i % w) as u32, (i / w) as u32, heat_color(g / scale));
        }
    }
    (
        image,
        format!(
            "|gradient| of the displayed intensity, scale {:.4}/px",
            scale
        ),
    )
}

/// The normal-error view (shading-core's `render_normal_error`) and a caption with the
/// vertex normals' mean and max error.
#[must_use]
pub fn normal_error_image(
    mesh: &RenderMesh,
    camera: &Camera,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> (Rgb8Image, String) {
    match render_normal_error(mesh, camera, options, width, height) {
        Some(image) => (image, normal_error_caption(mesh)),
        None => (
            Rgb8Image::new(width, height, [10, 10, 14]),
            "no exact surface to compare with".into(),
        ),
    }
}

/// "vertex normals: mean 0.312 deg, max 1.204 deg (white: 5 deg)".
#[must_use]
pub fn normal_error_caption(mesh: &RenderMesh) -> String {
    let Some(surface) = mesh.analytic else {
        return "no exact surface to compare with".into();
    };
    let (mean, max) = vertex_normal_errors(mesh, &surface);
    format!(
        "vertex normals: mean {mean:.3} deg, max {max:.3} deg (white: {NORMAL_ERROR_MAX_DEG} deg)"
    )
}

/// The lecture's scanline interpolation of the mesh's first polygon, with its Gouraud
/// vertex shades, optionally rotated by 90 degrees about its centre on screen. A ring marks
/// one surface point (rotated with the polygon); the caption gives its shade. It stays on
/// the CPU: it draws one polygon, cached until its inputs change.
#[must_use]
pub fn scanline_image(
    mesh: &Mesh,
    render: &RenderMesh,
    scene: &Scene,
    rotated: bool,
    (width, height): (u32, u32),
) -> (Rgb8Image, String) {
    let (camera, material, gamma) = (&scene.camera, &scene.material, scene.lighting.gamma);
    let lighting = &scene.lighting();
    let mut image = Rgb8Image::new(width, height, [10, 10, 14]);
    if mesh.polygon_count() == 0 {
        return (image, String::new());
    }
    let clip_from_world = camera.clip_from_world(width as f32 / height.max(1) as f32);
    let corners = mesh.polygon_corners(0);
    let mut points = Vec::new();
    let mut shades = Vec::new();
    for c in corners {
        let v = mesh.corner_positions[c];
        let Some(r) = render.source_vertex.iter().position(|&s| s == v) else {
            continue;
        };
        let p = render.positions[r];
        let clip = clip_from_world * p.extend(1.0);
        if clip.w <= 0.0 {
            return (image, "the quad is behind the camera".into());
        }
        points.push(Vec2::new(
            (clip.x / clip.w + 1.0) * 0.5 * width as f32,
            (1.0 - clip.y / clip.w) * 0.5 * height as f32,
        ));
        shades.push(saturate_rgb(illuminate(
            p,
            render.normals[r],
            camera.eye,
            material,
            lighting,
        )));
    }
    if points.len() < 3 {
        return (image, String::new());
    }
    let polygon = ScreenPolygon { points, shades };
    let center = polygon.points.iter().copied().sum::<Vec2>() / polygon.points.len() as f32;
    // The marked point: a fixed blend of the corners, so it is the same surface point.
    let weights = [0.45, 0.1, 0.3, 0.15];
    let mark = polygon
        .points
        .iter()
        .zip(weights.iter().cycle())
        .map(|(p, w)| *p * *w)
        .sum::<Vec2>()
        / weights.iter().take(polygon.points.len()).sum::<f32>();
    let (shown, mark) = if rotated {
        let r = Vec2::from_angle(90f32.to_radians());
        (
            polygon.rotated(center, 90.0),
            center + r.rotate(mark - center),
        )
    } else {
        (polygon, mark)
    };
    for (i, shade) in shown.fill(width, height).iter().enumerate() {
        if let Some(s) = shade {
            let e = |v: f32| (encode(v, gamma) * 255.0).round() as u8;
            image.set(i as u32 % width, i as u32 / width, [e(s.x), e(s.y), e(s.z)]);
        }
    }
    // A ring around the marked point.
    for k in 0..64 {
        let a = std::f32::consts::TAU * k as f32 / 64.0;
        for radius in [6.0f32, 7.0] {
            let p = mark + radius * Vec2::new(a.cos(), a.sin());
            if p.x >= 0.0 && p.y >= 0.0 && (p.x as u32) < width && (p.y as u32) < height {
                image.set(p.x as u32, p.y as u32, [255, 60, 200]);
            }
        }
    }
    let caption = match shown.scanline_shade_at(mark) {
        Some(s) => format!(
            "scanline shade at the ring: {:.3}{}",
            s.x,
            if rotated { " (rotated 90 deg)" } else { "" }
        ),
        None => String::new(),
    };
    (image, caption)
}
