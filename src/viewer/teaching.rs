//! The lessons' views for the fourth panel that are the app's own: the angular error of the
//! vertex normals against the exact surface with its caption (shading-core's
//! `render_normal_error`; on the GPU `shaders/normal_error.wgsl` draws it), and the
//! lecture's textbook scanline interpolation of a quad (rotatable by 90 degrees, with a
//! marked surface point). The derivative and error views are shading-core's `derivative`
//! and `error_map` (shading-gpu's on a GPU).

use shading_core::camera::Camera;
use shading_core::color::{encode, saturate_rgb};
use shading_core::glam::Vec2;
use shading_core::illumination::illuminate;
use shading_core::image::Rgb8Image;
use shading_core::mesh::{Mesh, RenderMesh};
use shading_core::normal_error::{
    NORMAL_ERROR_MAX_DEG, render_normal_error_shared, vertex_normal_errors,
};
use shading_core::raster::Visibility;
use shading_core::raster::scanline::ScreenPolygon;
use shading_core::scene::Scene;
use shading_core::shading::ShadingOptions;

/// The normal-error view (shading-core's `render_normal_error`) and a caption with the
/// vertex normals' mean and max error. `visibility` is the CPU rasterizer's kept coverage
/// pass: panels of one geometry that differ only in their normals share it.
#[must_use]
pub fn normal_error_image(
    mesh: &RenderMesh,
    camera: &Camera,
    options: &ShadingOptions,
    width: u32,
    height: u32,
    visibility: &mut Option<Visibility>,
) -> (Rgb8Image, String) {
    match render_normal_error_shared(mesh, camera, options, width, height, visibility) {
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
