//! Explain a pixel: the lecture's equation with the numbers filled in, for each shading mode
//! at one pixel of a scene, taken from the very rasterization that draws it.
//!
//! The scene is rasterized with each mode's own shader wrapped in a tracer: the wrapper
//! carries, beside the shader's varyings, the weight of each of the triangle's vertices
//! (through clipping too), and records the varyings, weights and colour of the fragment that
//! wins the depth test at the pixel. So `rgb8` is the pixel `render_cpu` writes, exactly,
//! and the terms are evaluated at the point and normal that gave it:
//! - flat: the polygon's centroid and face normal, lit once;
//! - Gouraud: the three vertex colours (each lit at its vertex and clamped) and the pixel's
//!   weights (perspective-correct or affine, as the scene says), blended;
//! - Phong: the interpolated position and (renormalized) normal, lit at the pixel. The
//!   pixel's colour is the one the fragment stage's lanes computed; the terms are the
//!   scalar equation's, and sum to it within half an 8-bit code (the lanes leave out a
//!   specular term too small to change a code: [`crate::lanes::illumination`]).

use std::sync::Mutex;

use glam::{Vec2, Vec3, Vec4};

use crate::color::encode_rgb8;
use crate::illumination::{
    Lighting, Terms, illuminate, illuminate_terms, light_terms, specular_cosine,
};
use crate::mesh::RenderMesh;
use crate::raster::pipeline::Fragment;
use crate::raster::{
    FlatShader, FrameUniforms, Framebuffer, GouraudShader, NO_TRIANGLE, PhongShader, Pipeline,
    Varying, rasterize,
};
use crate::render::PreparedMesh;
use crate::scene::Scene;
use crate::shading::{ShadingMode, ShadingOptions};

/// One light's part at the explained point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightPart {
    /// Unit vector towards the light.
    pub l: Vec3,
    /// `n.l`, unclamped: negative where the light is behind the surface.
    pub n_dot_l: f32,
    /// `v.r` (Phong) or `n.h` (Blinn-Phong).
    pub spec_cos: f32,
    /// `k_D I_D max(n.l, 0)`, linear light.
    pub diffuse: Vec3,
    /// `k_S I_S (spec_cos)^h`, linear light.
    pub specular: Vec3,
}

/// The equation evaluated at one point with one normal.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The point (in the world, though the equation is evaluated in render space).
    pub point_in_world: Vec3,
    /// The normal the equation used.
    pub n_in_world: Vec3,
    /// Unit vector to the eye.
    pub v: Vec3,
    /// The terms the scene sums (a term switched off by `[lighting] terms` is zero).
    pub terms: Terms,
    /// Each light's part, in the scene's order.
    pub lights: Vec<LightPart>,
}

/// A Gouraud vertex's part.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexPart {
    /// The render-mesh vertex.
    pub index: u32,
    /// Its colour as the vertex stage computed it (clamped to [0, 1]).
    pub linear: Vec3,
    /// The pixel's weight of this vertex.
    pub weight: f32,
    /// The equation at the vertex.
    pub evaluation: Evaluation,
}

/// One mode at the pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeExplanation {
    /// The mode explained.
    pub mode: ShadingMode,
    /// Whether a fragment of the mesh wins the depth test at the pixel.
    pub covered: bool,
    /// The pixel as `shadelab render` writes it.
    pub rgb8: [u8; 3],
    /// The fragment's colour before clamping and encoding (the background where not
    /// covered).
    pub linear: Vec3,
    /// The render-mesh triangle and the polygon it belongs to.
    pub triangle: Option<u32>,
    /// The polygon (as authored) that the triangle belongs to.
    pub polygon: Option<u32>,
    /// Flat: at the centroid; Phong: at the pixel; Gouraud: the weighted blend of the
    /// vertices' evaluations (what interpolating them would give, before each is clamped).
    pub evaluation: Option<Evaluation>,
    /// Gouraud only: the three vertices.
    pub vertices: Vec<VertexPart>,
}

/// Every mode at one pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelExplanation {
    /// The explained pixel, `[x, y]` (row 0 at the top).
    pub pixel: [u32; 2],
    /// The image's size, `[width, height]` in pixels.
    pub size: [u32; 2],
    /// Flat, Gouraud and Phong at the pixel, in that order.
    pub modes: Vec<ModeExplanation>,
}

/// Why a pixel cannot be explained.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum ExplainError {
    /// The pixel is not inside the image.
    #[error("pixel ({x}, {y}) is outside the {width}x{height} image")]
    OutsideImage {
        /// The pixel's column.
        x: u32,
        /// The pixel's row.
        y: u32,
        /// The image's width, in pixels.
        width: u32,
        /// The image's height, in pixels.
        height: u32,
    },
}

/// Explains pixel (`x`, `y`) (row 0 at the top, centre at x + 0.5) of `scene` at its image
/// size, in flat, Gouraud and Phong. `prepared` is `PreparedMesh::new(scene)`.
pub fn explain_pixel(
    scene: &Scene,
    prepared: &PreparedMesh,
    x: u32,
    y: u32,
) -> Result<PixelExplanation, ExplainError> {
    let (width, height) = (scene.image.width, scene.image.height);
    if x >= width || y >= height {
        return Err(ExplainError::OutsideImage {
            x,
            y,
            width,
            height,
        });
    }
    let world = scene;
    let scene = scene.in_render_space();
    let lighting = scene.lighting();
    let aspect = width as f32 / height.max(1) as f32;
    let uniforms = FrameUniforms::new(&scene.camera, aspect, &scene.material, &lighting);
    let mesh = &prepared.render_mesh;
    let modes = ShadingMode::RASTERIZED
        .into_iter()
        .map(|mode| {
            let options = ShadingOptions {
                mode,
                ..scene.shading
            };
            let mut m = explain_mode(&scene, mesh, &uniforms, &options, [x, y, width, height]);
            // Computed in render space (the floating origin); points reported in the world.
            let evaluations = m.evaluation.iter_mut();
            for e in evaluations.chain(m.vertices.iter_mut().map(|v| &mut v.evaluation)) {
                e.point_in_world = world.point_in_world(e.point_in_world);
            }
            m
        })
        .collect();
    Ok(PixelExplanation {
        pixel: [x, y],
        size: [width, height],
        modes,
    })
}

/// The equation at `point` with normal `n`, as the scene's lighting sums it.
#[must_use]
pub fn evaluate(scene: &Scene, lighting: &Lighting, point: Vec3, n: Vec3) -> Evaluation {
    let (material, eye) = (&scene.material, scene.camera.eye);
    let v = (eye - point).normalize_or_zero();
    let all = illuminate_terms(point, n, eye, material, lighting);
    let keep = |on: bool, t: Vec3| if on { t } else { Vec3::ZERO };
    let mask = lighting.terms;
    let lights = lighting
        .lights
        .iter()
        .map(|light| {
            let (diffuse, specular) = light_terms(light, point, n, v, material, lighting);
            let l = light.l_in_world(point);
            LightPart {
                l,
                n_dot_l: n.dot(l),
                spec_cos: specular_cosine(lighting.model, n, l, v),
                diffuse: keep(mask.diffuse, diffuse),
                specular: keep(mask.specular, specular),
            }
        })
        .collect();
    Evaluation {
        point_in_world: point,
        n_in_world: n,
        v,
        terms: Terms {
            emissive: keep(mask.emissive, all.emissive),
            ambient: keep(mask.ambient, all.ambient),
            diffuse: keep(mask.diffuse, all.diffuse),
            specular: keep(mask.specular, all.specular),
        },
        lights,
    }
}

fn explain_mode(
    scene: &Scene,
    mesh: &RenderMesh,
    uniforms: &FrameUniforms<'_>,
    options: &ShadingOptions,
    pixel: [u32; 4],
) -> ModeExplanation {
    let lighting = uniforms.lighting;
    let traced = match options.mode {
        ShadingMode::Flat => trace(&FlatShader::new(mesh, uniforms), mesh, options, pixel)
            .map(|t| (t.color, t.triangle, t.weights, None)),
        ShadingMode::Gouraud => trace(&GouraudShader::new(mesh, uniforms), mesh, options, pixel)
            .map(|t| (t.color, t.triangle, t.weights, None)),
        _ => {
            let shader = PhongShader::new(mesh, uniforms, options.renormalize);
            trace(&shader, mesh, options, pixel).map(|t| {
                let n = if options.renormalize {
                    t.varying.n_in_world.normalize_or_zero()
                } else {
                    t.varying.n_in_world
                };
                (
                    t.color,
                    t.triangle,
                    t.weights,
                    Some((t.varying.position_in_world, n)),
                )
            })
        }
    };
    let gamma = scene.lighting.gamma;
    let Some((linear, triangle, weights, phong)) = traced else {
        return ModeExplanation {
            mode: options.mode,
            covered: false,
            rgb8: encode_rgb8(scene.image.background, gamma),
            linear: scene.image.background,
            triangle: None,
            polygon: None,
            evaluation: None,
            vertices: Vec::new(),
        };
    };
    let polygon = mesh.triangle_polygon[triangle as usize];
    let mut vertices = Vec::new();
    let evaluation = match (options.mode, phong) {
        (ShadingMode::Flat, _) => evaluate(
            scene,
            lighting,
            mesh.polygon_centroids[polygon as usize],
            mesh.polygon_normals[polygon as usize],
        ),
        (ShadingMode::Gouraud, _) => {
            vertices = weights
                .iter()
                .filter(|(index, _)| *index != NO_VERTEX)
                .map(|&(index, weight)| {
                    let (p, n) = (mesh.positions[index as usize], mesh.normals[index as usize]);
                    VertexPart {
                        index,
                        linear: crate::color::saturate_rgb(illuminate(
                            p,
                            n,
                            scene.camera.eye,
                            &scene.material,
                            lighting,
                        )),
                        weight,
                        evaluation: evaluate(scene, lighting, p, n),
                    }
                })
                .collect();
            blend(&vertices)
        }
        (_, Some((point, n))) => evaluate(scene, lighting, point, n),
        (_, None) => unreachable!("Phong traces its varyings"),
    };
    ModeExplanation {
        mode: options.mode,
        covered: true,
        rgb8: encode_rgb8(crate::color::saturate_rgb(linear), gamma),
        linear,
        triangle: Some(triangle),
        polygon: Some(polygon),
        evaluation: Some(evaluation),
        vertices,
    }
}

/// The vertices' evaluations blended by their weights.
fn blend(vertices: &[VertexPart]) -> Evaluation {
    let sum = |f: &dyn Fn(&Evaluation) -> Vec3| {
        vertices
            .iter()
            .map(|v| f(&v.evaluation) * v.weight)
            .sum::<Vec3>()
    };
    let light_count = vertices.first().map_or(0, |v| v.evaluation.lights.len());
    let lights = (0..light_count)
        .map(|k| {
            let part = |f: &dyn Fn(&LightPart) -> Vec3| {
                vertices
                    .iter()
                    .map(|v| f(&v.evaluation.lights[k]) * v.weight)
                    .sum::<Vec3>()
            };
            let scalar = |f: &dyn Fn(&LightPart) -> f32| {
                vertices
                    .iter()
                    .map(|v| f(&v.evaluation.lights[k]) * v.weight)
                    .sum::<f32>()
            };
            LightPart {
                l: part(&|p| p.l),
                n_dot_l: scalar(&|p| p.n_dot_l),
                spec_cos: scalar(&|p| p.spec_cos),
                diffuse: part(&|p| p.diffuse),
                specular: part(&|p| p.specular),
            }
        })
        .collect();
    Evaluation {
        point_in_world: sum(&|e| e.point_in_world),
        n_in_world: sum(&|e| e.n_in_world),
        v: sum(&|e| e.v),
        terms: Terms {
            emissive: sum(&|e| e.terms.emissive),
            ambient: sum(&|e| e.terms.ambient),
            diffuse: sum(&|e| e.terms.diffuse),
            specular: sum(&|e| e.terms.specular),
        },
        lights,
    }
}

/// An empty slot of [`Traced::weights`].
const NO_VERTEX: u32 = u32::MAX;

/// A shader's varyings, and the weight of each original vertex in them.
#[derive(Clone, Copy)]
struct Traced<V> {
    inner: V,
    weights: [(u32, f32); 3],
}

impl<V: Varying> Varying for Traced<V> {
    fn weighted(a: &Self, b: &Self, c: &Self, w: [f32; 3]) -> Self {
        let mut weights = [(NO_VERTEX, 0.0f32); 3];
        for (x, wx) in [(a, w[0]), (b, w[1]), (c, w[2])] {
            for &(index, weight) in &x.weights {
                if index == NO_VERTEX {
                    continue;
                }
                // All come from one triangle's three vertices: there is always a slot.
                if let Some(slot) = weights
                    .iter_mut()
                    .find(|(i, _)| *i == index || *i == NO_VERTEX)
                {
                    *slot = (index, slot.1 + wx * weight);
                }
            }
        }
        Self {
            inner: V::weighted(&a.inner, &b.inner, &c.inner, w),
            weights,
        }
    }
}

/// What the winning fragment at the pixel had.
struct Trace<V> {
    varying: V,
    weights: [(u32, f32); 3],
    triangle: u32,
    color: Vec3,
}

/// Runs `inner` wrapped so that it records the pixel's fragments; the fragment stage runs
/// only at that pixel (everywhere else only coverage and depth matter).
struct Tracer<'a, P: Pipeline> {
    inner: &'a P,
    frag_coord: Vec2,
    last: Mutex<Option<Trace<P::Varying>>>,
}

impl<P: Pipeline> Pipeline for Tracer<'_, P> {
    type Varying = Traced<P::Varying>;

    fn vertex(&self, index: u32) -> (Vec4, Self::Varying) {
        let (clip, inner) = self.inner.vertex(index);
        let weights = [(index, 1.0), (NO_VERTEX, 0.0), (NO_VERTEX, 0.0)];
        (clip, Traced { inner, weights })
    }

    fn fragment(&self, varying: &Self::Varying, triangle: u32, frag_coord: Vec2) -> Vec3 {
        if frag_coord != self.frag_coord {
            return Vec3::ZERO;
        }
        // The inner shader's own row stage, on this one fragment: Phong's lanes give the
        // colour the image has (lanes do not depend on each other).
        let mut colors = crate::raster::RunColors::default();
        let fragment = Fragment {
            x: frag_coord.x as u32,
            triangle,
            varying: varying.inner,
        };
        self.inner
            .fragment_row(&[fragment], frag_coord.y as u32, &mut colors);
        let color = colors.at(0);
        // The depth test runs before the fragment stage and the pixel's fragments arrive
        // in order: the last one recorded is the one the image keeps.
        if let Ok(mut last) = self.last.lock() {
            *last = Some(Trace {
                varying: varying.inner,
                weights: varying.weights,
                triangle,
                color,
            });
        }
        color
    }
}

fn trace<P: Pipeline>(
    inner: &P,
    mesh: &RenderMesh,
    options: &ShadingOptions,
    [x, y, width, height]: [u32; 4],
) -> Option<Trace<P::Varying>> {
    let tracer = Tracer {
        inner,
        frag_coord: Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
        last: Mutex::new(None),
    };
    let mut fb = Framebuffer::new(width, height);
    rasterize(&mut fb, mesh, &tracer, options);
    let winner = fb.triangle[(y * width + x) as usize];
    let last = tracer.last.into_inner().ok().flatten()?;
    (winner != NO_TRIANGLE && last.triangle == winner).then_some(last)
}
