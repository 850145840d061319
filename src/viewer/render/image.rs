//! The image of any panel at any size, from exactly what it depends on: the three shaded
//! panels through [`Backend::render`] (the command line's path), the derivative and error
//! views through [`Backend::derivative`] and [`Backend::error_map`] (compute passes on a
//! GPU, shading-core on the CPU), the normal-error and scanline views on the CPU. The
//! viewer's texture panels and its exports both call [`panel_image`].

use anyhow::Result;
use shading_core::difference::{DifferenceMap, difference_caption};
use shading_core::error_map::error_caption;
use shading_core::image::Rgb8Image;
use shading_core::render::render_cpu;
use shading_core::scene::Scene;

use super::super::panel_meshes::PanelMeshes;
use super::super::settings::{AbShow, FourthPanel};
use super::super::teaching;
use super::super::view::ViewContext;
use crate::backend::Backend;

/// What a panel shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PanelView {
    /// The scene shaded in its mode (the analytic reference included).
    Shaded,
    /// The derivative of the scene's intensity, false colour.
    Derivative,
    /// The scene's signed error against the reference, on the diverging map.
    Error,
    /// The vertex normals' angle to the exact surface.
    NormalError,
    /// The lecture's scanline interpolation of the first polygon.
    Scanline { rotated: bool },
    /// The scene minus `PanelKey::other`, signed, this many codes at either end.
    Difference { range_codes: f32 },
    /// The scene left of `split` (0 to 1 across), `PanelKey::other` right of it.
    Wipe { split: f32 },
}

/// Everything a panel's image depends on, and nothing else: equal keys, equal images.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelKey {
    pub view: PanelView,
    /// The scene the image is computed from, as written (for the derived views, the scene
    /// of the panel they derive from).
    pub scene: Scene,
    /// The difference view's second scene (B of A - B).
    pub other: Option<Scene>,
    /// The mesh generation (see `ViewerState::generation`).
    pub generation: u64,
    pub size: [u32; 2],
    /// The Shader lab program that draws `scene` and `other` (custom panels), if any.
    pub lab: Option<crate::lab::LabProgramRef>,
    pub other_lab: Option<crate::lab::LabProgramRef>,
}

impl PanelKey {
    /// Whether a student's GLSL draws this panel (which needs a GPU wherever it is drawn).
    #[must_use]
    pub fn draws_glsl(&self) -> bool {
        self.lab.is_some() || self.other_lab.is_some()
    }

    /// Panel `i` of the view at `size` pixels.
    #[must_use]
    pub fn new(view: &ViewContext<'_>, i: usize, size: [u32; 2]) -> Self {
        let aspect = size[0] as f32 / size[1].max(1) as f32;
        let source = |k: usize| view.panel_scene(k.min(2), aspect);
        let mut other = None;
        let (mut lab, mut other_lab) = (None, None);
        let (panel_view, scene) = match (i, view.settings.fourth_panel) {
            _ if view.settings.shaded_panel(i).is_some() => {
                let normal_error = view
                    .settings
                    .shaded_panel(i)
                    .is_some_and(|p| p.normal_error);
                let shown = if normal_error {
                    PanelView::NormalError
                } else {
                    lab = view.panel_lab(i);
                    PanelView::Shaded
                };
                (shown, view.panel_scene(i, aspect))
            }
            (0..=2, _) => {
                lab = view.panel_lab(i);
                (PanelView::Shaded, view.panel_scene(i, aspect))
            }
            (_, FourthPanel::Derivative(k)) => (PanelView::Derivative, source(k)),
            (_, FourthPanel::Error(k)) => (PanelView::Error, source(k)),
            (_, FourthPanel::NormalError) => (PanelView::NormalError, view.panel_scene(i, aspect)),
            (_, FourthPanel::Scanline { rotated }) => {
                (PanelView::Scanline { rotated }, view.panel_scene(i, aspect))
            }
            (_, FourthPanel::Difference(a, b)) => {
                let settings = view.settings;
                let flickered = if settings.ab_flicker_b { b } else { a };
                (lab, other_lab) = match settings.ab_show {
                    AbShow::Flicker => (view.panel_lab(flickered.min(2)), None),
                    _ => (view.panel_lab(a.min(2)), view.panel_lab(b.min(2))),
                };
                match settings.ab_show {
                    AbShow::Difference => {
                        other = Some(source(b));
                        let range_codes = settings.difference_range_codes;
                        (PanelView::Difference { range_codes }, source(a))
                    }
                    AbShow::Wipe => {
                        other = Some(source(b));
                        (
                            PanelView::Wipe {
                                split: settings.ab_wipe,
                            },
                            source(a),
                        )
                    }
                    // The panel shown as it is, at this panel's size.
                    AbShow::Flicker => (
                        PanelView::Shaded,
                        source(if settings.ab_flicker_b { b } else { a }),
                    ),
                }
            }
            (_, FourthPanel::Reference | FourthPanel::Hidden | FourthPanel::Panel(_)) => {
                (PanelView::Shaded, view.panel_scene(i, aspect))
            }
        };
        Self {
            view: panel_view,
            scene,
            other,
            generation: view.generation,
            size,
            lab,
            other_lab,
        }
    }
}

/// A panel's pixels, and the caption that replaces its subtitle (the error panel's RMSE).
pub struct PanelImage {
    pub image: Rgb8Image,
    pub caption: Option<String>,
    /// Which pixels the mesh covers (the shaded panels; the teaching views cover all).
    pub coverage: Option<Vec<bool>>,
}

/// Renders the panel `key` describes, each scene with the mesh `meshes` gives it (its
/// normals may be the panel's own). `backend` draws the shaded panels and the derivative
/// and error views; the normal-error and scanline views here are CPU work (the viewer
/// draws the normal-error view with a GPU pass where it can).
pub fn panel_image(
    key: &PanelKey,
    meshes: &PanelMeshes,
    backend: &mut Backend,
) -> Result<PanelImage> {
    let [width, height] = key.size;
    let scene = &key.scene;
    let (prepared, generation) = meshes.for_scene(scene);
    backend.use_mesh(&prepared, generation);
    let prepared = &*prepared;
    let mut coverage = None;
    let (image, caption) = match key.view {
        PanelView::Shaded => {
            let (image, covered, caption) =
                shaded(backend, scene, prepared, key.lab.as_ref(), key.size)?;
            coverage = Some(covered);
            (image, caption)
        }
        PanelView::Derivative => {
            let (image, caption) =
                backend.derivative(scene, prepared, &scene.shading, width, height)?;
            (image, Some(caption))
        }
        PanelView::Error => {
            let (image, comparison) =
                backend.error_map(scene, prepared, &scene.shading, width, height)?;
            (image, Some(error_caption(&comparison)))
        }
        PanelView::NormalError => {
            let render_scene = scene.in_render_space();
            let (image, caption) = teaching::normal_error_image(
                &prepared.render_mesh,
                &render_scene.camera,
                &render_scene.shading,
                width,
                height,
                backend.cpu_visibility(),
            );
            (image, Some(caption))
        }
        PanelView::Difference { range_codes } => {
            let other = key.other.as_ref().unwrap_or(scene);
            let mut render =
                |scene: &Scene, lab: Option<&crate::lab::LabProgramRef>| -> Result<_> {
                    let (prepared, generation) = meshes.for_scene(scene);
                    if lab.is_some() && backend.is_gpu() {
                        backend.use_mesh(&prepared, generation);
                        let (image, covered, _) = shaded(backend, scene, &prepared, lab, key.size)?;
                        return Ok((image, covered));
                    }
                    let fb = render_cpu(scene, &prepared, &scene.shading, width, height)?;
                    let image = fb.to_rgb8(scene.lighting.gamma, scene.image.background);
                    Ok((image, fb.coverage_mask()))
                };
            let (a, a_coverage) = render(scene, key.lab.as_ref())?;
            let (b, b_coverage) = render(other, key.other_lab.as_ref())?;
            let map = DifferenceMap::new(&a, &a_coverage, &b, &b_coverage);
            let caption = difference_caption(&map.summary(), range_codes);
            (map.image(range_codes), Some(caption))
        }
        PanelView::Wipe { split } => {
            let other = key.other.as_ref().unwrap_or(scene);
            let (a, _, _) = shaded(backend, scene, prepared, key.lab.as_ref(), key.size)?;
            let (other_prepared, other_generation) = meshes.for_scene(other);
            backend.use_mesh(&other_prepared, other_generation);
            let (b, _, _) = shaded(
                backend,
                other,
                &other_prepared,
                key.other_lab.as_ref(),
                key.size,
            )?;
            (wipe(&a, &b, split), None)
        }
        PanelView::Scanline { rotated } => {
            let (image, caption) = teaching::scanline_image(
                &prepared.mesh,
                &prepared.render_mesh,
                &scene.in_render_space(),
                rotated,
                (width, height),
            );
            (image, Some(caption).filter(|c| !c.is_empty()))
        }
    };
    Ok(PanelImage {
        image,
        caption,
        coverage,
    })
}

/// A shaded panel and its coverage: by the Shader lab's program where it has one and the
/// backend is a GPU; else by its mode (a custom panel on the CPU says so in its caption).
fn shaded(
    backend: &mut Backend,
    scene: &Scene,
    prepared: &shading_core::render::PreparedMesh,
    lab: Option<&crate::lab::LabProgramRef>,
    [width, height]: [u32; 2],
) -> Result<(Rgb8Image, Vec<bool>, Option<String>)> {
    if let Some(lab) = lab {
        if backend.is_gpu() {
            let (image, covered) = backend.render_program(scene, prepared, lab, width, height)?;
            return Ok((image, covered, None));
        }
        let (image, covered) =
            backend.render_with_coverage(scene, prepared, &scene.shading, width, height)?;
        // In the browser the page has a GPU (WebGL at least) that a link can ask for.
        let how = if cfg!(target_arch = "wasm32") {
            " (open the page with #renderer=gpu)"
        } else {
            ""
        };
        let caption = format!(
            "custom shaders need a GPU adapter{how}: showing {}",
            scene.shading.mode.label()
        );
        return Ok((image, covered, Some(caption)));
    }
    let (image, covered) =
        backend.render_with_coverage(scene, prepared, &scene.shading, width, height)?;
    Ok((image, covered, None))
}

/// `a` left of `split` (0 to 1 across), `b` right of it, a light line between.
fn wipe(a: &Rgb8Image, b: &Rgb8Image, split: f32) -> Rgb8Image {
    let column = (split.clamp(0.0, 1.0) * a.width as f32).round() as u32;
    let mut out = b.clone();
    for y in 0..a.height {
        for x in 0..a.width {
            if x < column {
                out.set(x, y, a.get(x, y));
            }
            if x + 1 == column || x == column {
                out.set(x, y, [235, 235, 235]);
            }
        }
    }
    out
}
