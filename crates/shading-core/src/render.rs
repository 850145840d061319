//! From a scene to pixels on the CPU: move it into render space (a floating origin), build
//! the mesh and its shading normals once, then render any shading mode (rasterized, or the
//! analytic reference) at any size.

use glam::Vec3;

use crate::image::Rgb8Image;
use crate::mesh::{Mesh, RenderMesh};
use crate::normals::build_render_mesh;
use crate::raster::{self, FrameUniforms, Framebuffer, Target, Visibility};
use crate::reference::{PatchReference, ReferenceError, render_reference};
use crate::scene::{MeshSpec, NormalMatrix, Scene, SceneError};
use crate::shading::{ShadingMode, ShadingOptions};
use crate::warning::MeshWarning;

/// The floating origin: every renderer draws `scene.in_render_space()`, so a scene far
/// from the world origin renders as precisely as one at it.
impl Scene {
    /// Where the renderers put their origin: the mesh's centre, for the kinds placed by
    /// `mesh.center` (the sphere kinds and the torus), times `mesh.scale`; else the origin.
    #[must_use]
    pub fn render_origin(&self) -> glam::DVec3 {
        match self.mesh.kind {
            crate::scene::MeshKind::UvSphere
            | crate::scene::MeshKind::Icosphere
            | crate::scene::MeshKind::IrregularSphere
            | crate::scene::MeshKind::Torus => {
                self.mesh.center.as_dvec3() * self.mesh.scale.as_dvec3()
            }
            _ => glam::DVec3::ZERO,
        }
    }

    /// The same scene moved by `-render_origin()` (a floating origin): the mesh is built
    /// around the origin, and the camera and the point lights are moved with it in f64. The
    /// image is the same, but a sphere 1e5 units out no longer has its vertices rounded to
    /// f32's 0.008-unit spacing there, nor do the view transforms cancel 1e5-sized terms.
    /// Renderers take this; files and the viewer keep the scene as written.
    #[must_use]
    pub fn in_render_space(&self) -> Scene {
        let origin = self.render_origin();
        let mut moved = self.clone();
        if origin == glam::DVec3::ZERO {
            return moved;
        }
        let shift = |p: Vec3| (p.as_dvec3() - origin).as_vec3();
        moved.mesh.center = Vec3::ZERO;
        moved.camera.eye = shift(self.camera.eye);
        moved.camera.target = shift(self.camera.target);
        for light in &mut moved.lights {
            light.position = shift(light.position);
        }
        moved
    }

    /// A point of render space (the mesh as built from [`Scene::in_render_space`]) back in
    /// the world, in f64 before rounding.
    #[must_use]
    pub fn point_in_world(&self, point_in_render: Vec3) -> Vec3 {
        (self.render_origin() + point_in_render.as_dvec3()).as_vec3()
    }
}

/// A scene's mesh, built and given its shading normals: rebuilt only when the mesh, the
/// weighting or the crease angle changes.
#[derive(Clone, Debug)]
pub struct PreparedMesh {
    /// The mesh as built: polygons as authored.
    pub mesh: Mesh,
    /// What the rasterizers draw: shading normals by the scene's weighting and crease angle,
    /// then `[mesh] scale`.
    pub render_mesh: RenderMesh,
    /// What building the mesh and its normals reported.
    pub warnings: Vec<MeshWarning>,
    /// The teapot's reference (its patches, finely tessellated), built on first use.
    pub patch_reference: PatchReference,
}

impl PreparedMesh {
    /// Builds the mesh of `scene` in render space (see [`Scene::in_render_space`]).
    pub fn new(scene: &Scene) -> Result<Self, SceneError> {
        let scene = scene.in_render_space();
        let (mesh, mut warnings) = scene.mesh.build(&scene.base_dir())?;
        Ok(Self::from_mesh(mesh, &mut warnings, &scene))
    }

    /// Computes the shading normals of an already built mesh under the scene's settings.
    #[must_use]
    pub fn from_mesh(mesh: Mesh, warnings: &mut Vec<MeshWarning>, scene: &Scene) -> Self {
        let (render_mesh, normal_warnings) = build_render_mesh_for(&mesh, &scene.mesh);
        warnings.extend(normal_warnings);
        Self {
            mesh,
            render_mesh,
            warnings: std::mem::take(warnings),
            patch_reference: PatchReference::for_spec(&scene.mesh),
        }
    }

    /// Whether the reference views exist: the mesh has an analytic surface, or patches.
    #[must_use]
    pub fn has_reference(&self) -> bool {
        self.render_mesh.analytic.is_some() || self.patch_reference.exists()
    }
}

/// The render mesh of `mesh` under a scene's `[mesh]` settings: shading normals by the
/// weighting and crease angle, then the scale with its normal matrix.
#[must_use]
pub fn build_render_mesh_for(mesh: &Mesh, spec: &MeshSpec) -> (RenderMesh, Vec<MeshWarning>) {
    let (mut render_mesh, warnings) =
        build_render_mesh(mesh, spec.weighting(), spec.crease_angle_deg);
    render_mesh.apply_scale(
        spec.scale,
        spec.normal_matrix == NormalMatrix::InverseTranspose,
    );
    (render_mesh, warnings)
}

/// Renders one panel with the CPU: a rasterized mode, or the ray-cast reference. `scene`
/// may be as written or already in render space (moving it is idempotent); `prepared` is
/// [`PreparedMesh::new`] of it.
pub fn render_cpu(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> Result<Framebuffer, ReferenceError> {
    render_cpu_shared(scene, prepared, options, width, height, &mut None)
}

/// [`render_cpu`], rasterizing coverage only when `visibility` is not already that of
/// this geometry (see [`raster::rasterize_shared`]), and leaving it there for the next.
pub fn render_cpu_shared(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    width: u32,
    height: u32,
    visibility: &mut Option<Visibility>,
) -> Result<Framebuffer, ReferenceError> {
    let scene = &scene.in_render_space();
    if options.mode == ShadingMode::Reference {
        return render_cpu_reference(scene, prepared, options, width, height);
    }
    let mut framebuffer = Framebuffer::new(width, height);
    rasterize_scene(
        Target::Framebuffer(&mut framebuffer),
        scene,
        prepared,
        options,
        visibility,
    );
    Ok(framebuffer)
}

/// [`render_cpu`], encoded with the scene's gamma over its background.
pub fn render_cpu_rgb8(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> Result<Rgb8Image, ReferenceError> {
    render_cpu_rgb8_shared(scene, prepared, options, width, height, &mut None, false)
        .map(|(image, _)| image)
}

/// [`render_cpu_shared`], encoded with the scene's gamma over its background, and, with
/// `coverage`, which pixels the mesh (or the exact surface) covers, row by row. The
/// rasterized modes write the 8-bit image directly, without a framebuffer: exactly the
/// image [`Framebuffer::to_rgb8`] encodes.
pub fn render_cpu_rgb8_shared(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    width: u32,
    height: u32,
    visibility: &mut Option<Visibility>,
    coverage: bool,
) -> Result<(Rgb8Image, Option<Vec<bool>>), ReferenceError> {
    let scene = &scene.in_render_space();
    let (gamma, background) = (scene.lighting.gamma, scene.image.background);
    if options.mode == ShadingMode::Reference {
        let fb = render_cpu_reference(scene, prepared, options, width, height)?;
        let mask = coverage.then(|| fb.coverage_mask());
        return Ok((fb.to_rgb8(gamma, background), mask));
    }
    let mut image = Rgb8Image {
        width,
        height,
        pixels: vec![0; width as usize * height as usize * 3],
    };
    let target = Target::Rgb8 {
        image: &mut image,
        gamma,
        background,
    };
    rasterize_scene(target, scene, prepared, options, visibility);
    let mask = coverage.then(|| {
        visibility
            .as_ref()
            .map_or_else(Vec::new, Visibility::coverage_mask)
    });
    Ok((image, mask))
}

/// Rasterizes a mode of `scene` (in render space) into `target`.
fn rasterize_scene(
    target: Target<'_>,
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    visibility: &mut Option<Visibility>,
) {
    let lighting = scene.lighting();
    let (width, height) = target.size();
    let aspect = width as f32 / height.max(1) as f32;
    let uniforms = FrameUniforms::new(&scene.camera, aspect, &scene.material, &lighting);
    raster::render_to(
        target,
        &prepared.render_mesh,
        &uniforms,
        options,
        visibility,
    );
}

/// The ray-cast reference of `scene` (in render space): the analytic surface, or the
/// teapot's patches.
fn render_cpu_reference(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> Result<Framebuffer, ReferenceError> {
    let lighting = scene.lighting();
    if let Some(surface) = prepared.render_mesh.analytic {
        return Ok(render_reference(
            &surface,
            &scene.camera,
            &scene.material,
            &lighting,
            width,
            height,
        ));
    }
    prepared
        .patch_reference
        .render(
            &scene.camera,
            &scene.material,
            &lighting,
            options,
            width,
            height,
        )
        .ok_or_else(|| ReferenceError::NoAnalyticSurface(scene.mesh.kind.name().to_string()))
}
