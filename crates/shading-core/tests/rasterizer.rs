//! The CPU rasterizer's coverage, clipping and interpolation, against exact answers.

use std::sync::atomic::{AtomicU32, Ordering};

use shading_core::glam::{Vec2, Vec3, Vec4};
use shading_core::mesh::RenderMesh;
use shading_core::raster::{Framebuffer, Pipeline, rasterize};
use shading_core::shading::{Interpolation, ShadingOptions};

/// A pipeline whose vertices are given directly in clip space, which counts every
/// fragment per pixel and passes one scalar attribute through.
struct Counting {
    clip: Vec<Vec4>,
    attribute: Vec<f32>,
    width: u32,
    hits: Vec<AtomicU32>,
    values: Vec<AtomicU32>,
}

impl Counting {
    fn new(clip: Vec<Vec4>, attribute: Vec<f32>, width: u32, height: u32) -> Self {
        let n = (width * height) as usize;
        Self {
            clip,
            attribute,
            width,
            hits: (0..n).map(|_| AtomicU32::new(0)).collect(),
            values: (0..n).map(|_| AtomicU32::new(0)).collect(),
        }
    }

    fn hits(&self, x: u32, y: u32) -> u32 {
        self.hits[(y * self.width + x) as usize].load(Ordering::Relaxed)
    }

    fn value(&self, x: u32, y: u32) -> f32 {
        f32::from_bits(self.values[(y * self.width + x) as usize].load(Ordering::Relaxed))
    }
}

impl Pipeline for Counting {
    type Varying = Vec3;

    fn vertex(&self, index: u32) -> (Vec4, Vec3) {
        (
            self.clip[index as usize],
            Vec3::splat(self.attribute[index as usize]),
        )
    }

    fn fragment(&self, v: &Vec3, _: u32, frag_coord: Vec2) -> Vec3 {
        let i = (frag_coord.y as u32 * self.width + frag_coord.x as u32) as usize;
        self.hits[i].fetch_add(1, Ordering::Relaxed);
        self.values[i].store(v.x.to_bits(), Ordering::Relaxed);
        *v
    }
}

/// Triangles drawn in order, each nearer than the last, so every fragment passes the depth
/// test and double hits would be counted.
fn mesh_of(triangles: Vec<[u32; 3]>, vertex_count: usize) -> RenderMesh {
    let n = triangles.len();
    RenderMesh {
        positions: vec![Vec3::ZERO; vertex_count],
        normals: vec![Vec3::Z; vertex_count],
        triangles,
        triangle_polygon: (0..n as u32).collect(),
        ..RenderMesh::default()
    }
}

fn ndc(x: f32, y: f32, width: u32, height: u32) -> Vec4 {
    // Pixel coordinates (y down) to clip space with w = 1.
    Vec4::new(
        2.0 * x / width as f32 - 1.0,
        1.0 - 2.0 * y / height as f32,
        0.5,
        1.0,
    )
}

fn no_cull(interpolation: Interpolation) -> ShadingOptions {
    ShadingOptions {
        cull_back_faces: false,
        interpolation,
        ..ShadingOptions::default()
    }
}

#[test]
fn a_square_split_into_triangles_covers_each_pixel_exactly_once() {
    // A 24x24 square with corners exactly on pixel centres and edges through pixel centres,
    // split into a grid of 4x4 cells with both diagonals (4 triangles a cell, 64 in all):
    // the top-left rule must give every pixel centre inside or on the boundary of the union
    // exactly one owner along shared edges.
    let (w, h) = (32u32, 32u32);
    let mut clip = Vec::new();
    let mut triangles = Vec::new();
    let cell = 6.0;
    for i in 0..4 {
        for j in 0..4 {
            let (x0, y0) = (4.5 + i as f32 * cell, 4.5 + j as f32 * cell);
            let base = clip.len() as u32;
            for (x, y) in [
                (x0, y0),
                (x0 + cell, y0),
                (x0 + cell, y0 + cell),
                (x0, y0 + cell),
                (x0 + 0.5 * cell, y0 + 0.5 * cell),
            ] {
                clip.push(ndc(x, y, w, h));
            }
            for k in 0..4 {
                triangles.push([base + k, base + (k + 1) % 4, base + 4]);
            }
        }
    }
    let n = clip.len();
    let pipeline = Counting::new(clip, vec![0.0; n], w, h);
    let mut fb = Framebuffer::new(w, h);
    rasterize(
        &mut fb,
        &mesh_of(triangles, n),
        &pipeline,
        &no_cull(Interpolation::Perspective),
    );
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
            let strictly_inside = cx > 4.5 && cx < 28.5 && cy > 4.5 && cy < 28.5;
            let outside = !(4.5..=28.5).contains(&cx) || !(4.5..=28.5).contains(&cy);
            if strictly_inside {
                assert_eq!(
                    pipeline.hits(x, y),
                    1,
                    "pixel ({x}, {y}) inside hit {} times",
                    pipeline.hits(x, y)
                );
            } else if outside {
                assert_eq!(pipeline.hits(x, y), 0, "pixel ({x}, {y}) outside was hit");
            } else {
                // On the outer boundary: top and left edges are in, bottom and right are out.
                assert!(pipeline.hits(x, y) <= 1);
            }
        }
    }
    // Top-left rule on the outer boundary: the top row and left column at 4.5 are drawn,
    // the bottom row and right column at 28.5 are not.
    assert_eq!(pipeline.hits(10, 4), 1);
    assert_eq!(pipeline.hits(4, 10), 1);
    assert_eq!(pipeline.hits(10, 28), 0);
    assert_eq!(pipeline.hits(28, 10), 0);
}

#[test]
fn a_fan_of_thin_triangles_has_no_cracks_or_double_hits() {
    // 360 slivers around a centre that is not on the pixel grid: every pixel whose centre
    // is well inside the polygon is hit once.
    let (w, h) = (64u32, 64u32);
    let center = Vec2::new(31.3, 32.7);
    let mut clip = vec![ndc(center.x, center.y, w, h)];
    let n = 360;
    for k in 0..n {
        let a = std::f32::consts::TAU * k as f32 / n as f32;
        clip.push(ndc(
            center.x + 28.0 * a.cos(),
            center.y + 28.0 * a.sin(),
            w,
            h,
        ));
    }
    let triangles: Vec<[u32; 3]> = (0..n).map(|k| [0, 1 + k, 1 + (k + 1) % n]).collect();
    let count = clip.len();
    let pipeline = Counting::new(clip, vec![0.0; count], w, h);
    let mut fb = Framebuffer::new(w, h);
    rasterize(
        &mut fb,
        &mesh_of(triangles, count),
        &pipeline,
        &no_cull(Interpolation::Perspective),
    );
    let mut inside = 0;
    for y in 0..h {
        for x in 0..w {
            let d = Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance(center);
            if d < 27.5 {
                inside += 1;
                assert_eq!(pipeline.hits(x, y), 1, "pixel ({x}, {y}) at radius {d}");
            } else if d > 28.5 {
                assert_eq!(pipeline.hits(x, y), 0);
            }
        }
    }
    assert!(inside > 2000);
}

#[test]
fn triangles_crossing_the_near_plane_are_clipped_not_mirrored() {
    // One vertex behind the eye (w < 0). Without clipping, the projected triangle would
    // wrap around through infinity and cover the wrong side of the screen.
    let (w, h) = (64u32, 64u32);
    // Clip coordinates of a D3D-style projection: z = w - near, so points with w < near are
    // behind the near plane.
    let clip = vec![
        Vec4::new(-0.5, -0.5, 1.9, 2.0),
        Vec4::new(0.5, -0.5, 1.9, 2.0),
        Vec4::new(0.0, 2.0, -1.1, -1.0),
    ];
    let pipeline = Counting::new(clip, vec![0.0; 3], w, h);
    let mut fb = Framebuffer::new(w, h);
    rasterize(
        &mut fb,
        &mesh_of(vec![[0, 1, 2]], 3),
        &pipeline,
        &no_cull(Interpolation::Perspective),
    );
    let covered: Vec<(u32, u32)> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| pipeline.hits(x, y) > 0)
        .collect();
    assert!(!covered.is_empty(), "the visible part is drawn");
    // The visible part extends upwards from the two front vertices (towards the vertex
    // behind the eye, which projects to +infinity in y); nothing lands below them.
    let bottom_row = ((1.0 - (-0.25)) * 0.5 * h as f32) as u32;
    assert!(
        covered.iter().all(|&(_, y)| y <= bottom_row),
        "a mirrored triangle would cover the bottom"
    );
    // Entirely behind the eye: nothing drawn.
    let behind = Counting::new(
        vec![Vec4::new(0.0, 0.0, -1.0, -0.5); 3]
            .into_iter()
            .enumerate()
            .map(|(i, v)| v + Vec4::new(i as f32 * 0.1, (i % 2) as f32 * 0.1, 0.0, 0.0))
            .collect(),
        vec![0.0; 3],
        w,
        h,
    );
    let mut fb = Framebuffer::new(w, h);
    rasterize(
        &mut fb,
        &mesh_of(vec![[0, 1, 2]], 3),
        &behind,
        &no_cull(Interpolation::Perspective),
    );
    assert!(fb.triangle.iter().all(|t| *t == u32::MAX));
}

/// A triangle whose depth varies, with one attribute equal to its eye-space depth.
fn depth_ramp(interpolation: Interpolation) -> (Counting, Vec<(Vec2, f32)>) {
    let (w, h) = (128u32, 128u32);
    // Three view-space points at depths 1, 4 and 4, projected with a 90-degree frustum
    // (clip = (x, y, z', w) with w = depth).
    let view = [
        Vec3::new(-0.8, -0.8, 1.0),
        Vec3::new(3.2, -3.2, 4.0),
        Vec3::new(0.0, 3.2, 4.0),
    ];
    let clip: Vec<Vec4> = view
        .iter()
        .map(|p| Vec4::new(p.x, p.y, 0.5 * p.z, p.z))
        .collect();
    let attribute: Vec<f32> = view.iter().map(|p| p.z).collect();
    let pipeline = Counting::new(clip.clone(), attribute, w, h);
    let mut fb = Framebuffer::new(w, h);
    rasterize(
        &mut fb,
        &mesh_of(vec![[0, 1, 2]], 3),
        &pipeline,
        &no_cull(interpolation),
    );
    // The exact eye-space depth at each covered pixel: intersect the pixel's ray with the
    // triangle's plane.
    let normal = (view[1] - view[0]).cross(view[2] - view[0]);
    let mut exact = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if pipeline.hits(x, y) == 0 {
                continue;
            }
            let ndc = Vec2::new(
                2.0 * (x as f32 + 0.5) / w as f32 - 1.0,
                1.0 - 2.0 * (y as f32 + 0.5) / h as f32,
            );
            let ray = Vec3::new(ndc.x, ndc.y, 1.0);
            let t = normal.dot(view[0]) / normal.dot(ray);
            exact.push((Vec2::new(x as f32, y as f32), t));
        }
    }
    (pipeline, exact)
}

#[test]
fn perspective_correct_interpolation_matches_eye_space_depth() {
    let (pipeline, exact) = depth_ramp(Interpolation::Perspective);
    assert!(exact.len() > 1000);
    for (p, depth) in exact {
        let got = pipeline.value(p.x as u32, p.y as u32);
        // Relative to the attribute's range (1 to 4).
        assert!((got - depth).abs() / 3.0 < 1e-4, "at {p}: {got} vs {depth}");
    }
}

#[test]
fn affine_interpolation_errs_by_the_known_bound() {
    // Along an edge with depth ratio r, screen-linear interpolation is off by at most
    // (sqrt(r) - 1) / (sqrt(r) + 1) of the attribute range; here r = 4 gives 1/3.
    let (pipeline, exact) = depth_ramp(Interpolation::Affine);
    let bound = (4f32.sqrt() - 1.0) / (4f32.sqrt() + 1.0);
    let mut worst = 0.0f32;
    for (p, depth) in exact {
        let got = pipeline.value(p.x as u32, p.y as u32);
        worst = worst.max((got - depth).abs() / 3.0);
    }
    assert!(
        worst <= bound + 0.01,
        "worst {worst} exceeds the bound {bound}"
    );
    assert!(
        worst > 0.8 * bound,
        "worst {worst}: affine should come close to the bound {bound}"
    );
}
