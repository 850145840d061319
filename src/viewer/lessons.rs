//! The Lessons menu: every shading problem of the lecture in one click. Each lesson is a
//! scene file in `assets/scenes/` (also renderable with `shadelab compare`) plus the
//! viewer setup that shows it best and two or three sentences on what to look at. The
//! tests in `tests/lessons.rs` measure that each artifact is really there.

use shading_core::illumination::IlluminationModel;
use shading_core::scene::{Scene, SceneError};
use shading_core::shading::{Interpolation, NormalWeighting, ShadingMode};

pub use super::settings::LessonId;
use super::settings::{FourthPanel, Overlays, PanelSettings, Probe, Settings};

/// The one-click toggles a lesson shows under its explanation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LessonToggles {
    None,
    /// Rotate the quad (scanline panel), flip its diagonal.
    Orientation,
    /// The deliberate mistakes, one checkbox each.
    Mistakes,
    /// One term of the equation at a time.
    Terms,
}

/// The measurement a lesson shows beside its explanation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FigureKind {
    /// The worst depth ratio, and the predicted and measured affine error.
    Perspective,
    /// Each mode's peak intensity as the light swings.
    HighlightPeaks,
    /// Every term of the equation alone, and their sum, under every shading mode.
    TermsGrid,
}

pub struct Lesson {
    pub id: LessonId,
    /// The title without its number (see [`Lesson::heading`]).
    pub title: &'static str,
    pub toggles: LessonToggles,
    pub figures: Option<FigureKind>,
    pub scene_toml: &'static str,
    pub explanation: &'static str,
    /// Panels, overlays, probe: what the lesson shows besides the scene.
    pub setup: fn(&mut Settings),
    /// What the teacher says at each step ([`super::settings::STEP_NAMES`]: set up,
    /// predict, reveal, fix).
    pub steps: [&'static str; 4],
    /// The fix, applied at the last step.
    pub fix: fn(&mut Settings),
}

fn panels(settings: &mut Settings, modes: [(ShadingMode, Option<Interpolation>); 3]) {
    let model = settings.scene.lighting.model;
    for (panel, (mode, interpolation)) in settings.panels.iter_mut().zip(modes) {
        *panel = PanelSettings {
            mode,
            model,
            interpolation,
            ..PanelSettings::default()
        };
    }
}

fn standard(settings: &mut Settings) {
    panels(
        settings,
        [
            (ShadingMode::Flat, None),
            (ShadingMode::Gouraud, None),
            (ShadingMode::Phong, None),
        ],
    );
}

fn horizontal_probe(y: f32) -> Option<Probe> {
    Some(Probe {
        start: [0.08, y],
        end: [0.92, y],
    })
}

pub static LESSONS: [Lesson; 10] = [
    Lesson {
        id: LessonId::MachBands,
        title: "Mach bands",
        toggles: LessonToggles::None,
        figures: None,
        scene_toml: include_str!("../../assets/scenes/lesson-01-mach-bands.toml"),
        explanation: "Gouraud's intensity is continuous across each edge of the cylinder, but its slope changes there; the eye exaggerates such kinks into light and dark bands. The probe's second plot (first difference) steps at every edge under Gouraud, jumps under flat shading, and is nearly smooth under Phong. The fourth panel exaggerates: Gouraud's derivative in false colour.",
        setup: |s| {
            standard(s);
            s.probe = horizontal_probe(0.5);
            s.fourth_panel = FourthPanel::Derivative(1);
        },
        steps: [
            "A 12-sided cylinder lit from the side, in flat, Gouraud and Phong shading.",
            "Gouraud's intensity is continuous across every edge of the cylinder. Will you see the edges anyway, and where?",
            "Yes: light and dark bands along every edge. The slope of the intensity changes there (the probe's first difference steps; the derivative panel), and the eye exaggerates changes of slope.",
            "Finer tessellation (48 segments) makes each kink smaller; Phong shading removes most of them.",
        ],
        fix: |s| s.scene.mesh.segments = 48,
    },
    Lesson {
        id: LessonId::LostHighlight,
        title: "The lost highlight",
        toggles: LessonToggles::None,
        figures: Some(FigureKind::HighlightPeaks),
        scene_toml: include_str!("../../assets/scenes/lesson-02-highlight.toml"),
        explanation: "The exact highlight falls inside one triangle, far from its vertices. Gouraud lights only the vertices, so the highlight is lost or smeared over the triangle; Phong finds it. Drag the light (the numbered sun) and watch Gouraud's highlight jump from vertex to vertex and pulse.",
        setup: |s| {
            standard(s);
            s.fourth_panel = FourthPanel::Error(1);
        },
        steps: [
            "A coarse icosphere (80 triangles) with a tight highlight (h = 120).",
            "The exact highlight falls inside one triangle, far from its vertices. What will Gouraud show there?",
            "Almost nothing: Gouraud lights only the vertices, and none of them sees the highlight (the error panel shows the loss). Drag the light: Gouraud's highlight jumps from vertex to vertex.",
            "Phong lights every pixel and finds it; more triangles (subdivision level 3) let Gouraud catch it too.",
        ],
        fix: |s| s.scene.mesh.subdivisions = 3,
    },
    Lesson {
        id: LessonId::Silhouettes,
        title: "Polygonal silhouettes",
        toggles: LessonToggles::None,
        figures: None,
        scene_toml: include_str!("../../assets/scenes/lesson-03-silhouettes.toml"),
        explanation: "Phong shading makes the inside of a coarse sphere look round, but the outline stays the polygon's: compare the orange silhouette edges with the exact outline in cyan, and with the exact sphere in the fourth panel. Raise stacks and slices and the two converge.",
        setup: |s| {
            standard(s);
            s.overlays = Overlays {
                silhouette: true,
                exact_outline: true,
                ..Overlays::default()
            };
            s.fourth_panel = FourthPanel::Reference;
        },
        steps: [
            "A UV sphere of 6 stacks and 8 slices; silhouette edges in orange, the exact outline in cyan.",
            "Phong shading makes the inside of the sphere look round. Will the outline look round too?",
            "No: shading cannot move the outline, which stays the polygon's (compare with the exact sphere in the fourth panel).",
            "Only more geometry helps: 24 stacks and 32 slices.",
        ],
        fix: |s| {
            s.scene.mesh.stacks = 24;
            s.scene.mesh.slices = 32;
        },
    },
    Lesson {
        id: LessonId::Perspective,
        title: "Perspective distortion",
        toggles: LessonToggles::None,
        figures: Some(FigureKind::Perspective),
        scene_toml: include_str!("../../assets/scenes/lesson-04-perspective.toml"),
        explanation: "Two big triangles at a grazing angle. Interpolating linearly in screen space (affine) is not linear on the floor: the colours slide towards the viewer and the diagonal shows. Perspective-correct interpolation divides by depth and has no seam.",
        setup: |s| {
            panels(
                s,
                [
                    (ShadingMode::Gouraud, Some(Interpolation::Perspective)),
                    (ShadingMode::Gouraud, Some(Interpolation::Affine)),
                    (ShadingMode::Phong, Some(Interpolation::Affine)),
                ],
            );
            s.overlays = Overlays {
                wireframe: true,
                ..Overlays::default()
            };
        },
        steps: [
            "A floor of two big triangles at a grazing angle: the left panel interpolates perspective-correctly, the others affinely (linearly on the screen).",
            "Interpolating linearly on the screen: will the colours stay where they belong on the floor?",
            "No: affine interpolation slides the colours towards the viewer and shows the diagonal as a seam; the figure predicts the error from the depth ratio of each edge.",
            "Perspective-correct interpolation (divide by depth) in every panel: the seam is gone.",
        ],
        fix: |s| {
            for panel in &mut s.panels {
                panel.interpolation = Some(Interpolation::Perspective);
            }
        },
    },
    Lesson {
        id: LessonId::Orientation,
        title: "Orientation dependence",
        toggles: LessonToggles::Orientation,
        figures: None,
        scene_toml: include_str!("../../assets/scenes/lesson-05-orientation.toml"),
        explanation: "The quad's four vertex shades form a saddle. Split into two triangles (first three panels), the inside depends on which diagonal is chosen; interpolated along scanlines as on the lecture's slide (fourth panel), it depends on how the quad is turned on screen: rotate it and watch the shade at the ring.",
        setup: |s| {
            panels(
                s,
                [
                    (ShadingMode::Gouraud, None),
                    (ShadingMode::Gouraud, None),
                    (ShadingMode::Phong, None),
                ],
            );
            s.overlays = Overlays {
                wireframe: true,
                ..Overlays::default()
            };
            s.fourth_panel = FourthPanel::Scanline { rotated: false };
        },
        steps: [
            "A quad whose four vertex shades form a saddle; the fourth panel interpolates it along scanlines, as on the lecture's slide.",
            "Turn the quad by 90 degrees on the screen. Will the shade at the ringed point stay the same?",
            "No: scanline interpolation depends on how the quad lies on the screen (tick 'rotate the quad'); split into triangles, it depends on the diagonal chosen.",
            "Phong shading in every panel: the shading follows the surface's normals, not the screen.",
        ],
        fix: |s| {
            for panel in &mut s.panels {
                panel.mode = ShadingMode::Phong;
            }
        },
    },
    Lesson {
        id: LessonId::SharedVertices,
        title: "Shared vertices (T-junction)",
        toggles: LessonToggles::None,
        figures: None,
        scene_toml: include_str!("../../assets/scenes/lesson-06-t-junction.toml"),
        explanation: "The vertex in the middle of the shared edge belongs to the two right quads but not to the left one. The left quad interpolates straight past it; the right quads use its normal: the shading steps across the edge. Tick 'weld the T-junction vertex' and the step disappears.",
        setup: |s| {
            standard(s);
            s.overlays = Overlays {
                wireframe: true,
                vertex_normals: true,
                ..Overlays::default()
            };
            s.probe = horizontal_probe(0.5);
        },
        steps: [
            "Three quads share an edge; the vertex in the middle of that edge belongs to the two right quads only.",
            "Will the shading be continuous across the shared edge?",
            "No: the left quad interpolates straight past the vertex, the right quads use its normal, so the shading steps across the edge (probe).",
            "Weld the T-junction vertex into the left quad: the step disappears.",
        ],
        fix: |s| s.scene.mesh.weld = Some(true),
    },
    Lesson {
        id: LessonId::ErroneousMean,
        title: "Erroneous mean of normals",
        toggles: LessonToggles::None,
        figures: None,
        scene_toml: include_str!("../../assets/scenes/lesson-07-erroneous-mean.toml"),
        explanation: "At every fold the two faces are mirror images, so the averaged vertex normals all point straight up and Gouraud and Phong shade the strip as if it were flat. Choose face normals, or lower the crease angle below the fold angle, to bring the folds back.",
        setup: |s| {
            standard(s);
            s.overlays = Overlays {
                vertex_normals: true,
                face_normals: true,
                ..Overlays::default()
            };
            s.probe = horizontal_probe(0.5);
        },
        steps: [
            "A corrugated strip: at every fold the two faces are mirror images.",
            "Average the face normals at each vertex. Which way will the vertex normals point?",
            "Straight up (vertex-normal overlay): Gouraud and Phong shade the strip as if it were flat.",
            "A crease angle below the fold angle (30 degrees) keeps each face's own normal at the folds.",
        ],
        fix: |s| s.scene.mesh.crease_angle_deg = 30.0,
    },
    Lesson {
        id: LessonId::NormalWeightings,
        title: "Normal weightings compared",
        toggles: LessonToggles::None,
        figures: None,
        scene_toml: include_str!("../../assets/scenes/lesson-08-normal-weightings.toml"),
        explanation: "An irregular sphere: every vertex lies exactly on the sphere, the triangles are uneven. Four panels average the face normals at each vertex four ways: mean, area, angle and Max (1999). Each panel shows its vertex normals' angle to the exact sphere normal (Panels: untick \"normal error\" to see that panel's shading). Max's weights give the exact normal at every vertex; the other three do not.",
        setup: |s| {
            let model = s.scene.lighting.model;
            let weighted = |normals| PanelSettings {
                mode: ShadingMode::Phong,
                model,
                normals: Some(normals),
                normal_error: true,
                ..PanelSettings::default()
            };
            s.panels = [
                weighted(NormalWeighting::Mean),
                weighted(NormalWeighting::Area),
                weighted(NormalWeighting::Angle),
            ];
            s.fourth_panel = FourthPanel::Panel(weighted(NormalWeighting::Max));
        },
        steps: [
            "An irregular sphere, four panels: mean, area, angle and Max weighting of the same vertex normals.",
            "Which weighting gives the sphere's exact normal at every vertex?",
            "Only Max's: its normal-error panel is dark at every vertex; mean, area and angle are off by more than a degree.",
            "The shading itself: the four panels Phong-shaded, Max's the one whose highlight is not dented.",
        ],
        fix: |s| {
            for panel in &mut s.panels {
                panel.normal_error = false;
            }
            if let FourthPanel::Panel(panel) = &mut s.fourth_panel {
                panel.normal_error = false;
            }
        },
    },
    Lesson {
        id: LessonId::Mistakes,
        title: "Deliberate mistakes",
        toggles: LessonToggles::Mistakes,
        figures: None,
        scene_toml: include_str!("../../assets/scenes/lesson-09-mistakes.toml"),
        explanation: "Turn on one mistake at a time (toggles below) and name what goes wrong: unnormalized normals dim the middle of each face, ungated specular paints highlights on the dark side, the model matrix tilts the normals of a stretched shape, averaging across hard edges rounds off the caps, flipped winding shows the inside.",
        setup: standard,
        steps: [
            "A stretched shape with hard edges, shaded correctly.",
            "Turn on one mistake at a time (toggles below) and say what will go wrong before you look.",
            "Unnormalized normals dim the middle of each face, ungated specular lights the dark side, the model matrix tilts the normals of a stretched shape, averaging across hard edges rounds off the caps, flipped winding shows the inside.",
            "Every mistake undone: the scene as it was set up.",
        ],
        fix: |s| {
            let _ = apply(s, LessonId::Mistakes);
        },
    },
    Lesson {
        id: LessonId::Terms,
        title: "The terms apart",
        toggles: LessonToggles::Terms,
        figures: Some(FigureKind::TermsGrid),
        scene_toml: include_str!("../../assets/scenes/lesson-10-terms.toml"),
        explanation: "Show emissive, ambient, diffuse and specular alone, then summed, under each shading method (toggles below). The constant terms look the same everywhere; the diffuse term differs a little between methods; the specular term, a lot.",
        setup: standard,
        steps: [
            "One shape, the four terms of the equation summed.",
            "Show one term at a time (toggles below). Which term will differ most between flat, Gouraud and Phong?",
            "The specular term: it changes fastest across the surface, so where it is evaluated matters most. The constant terms look the same everywhere.",
            "All terms summed again.",
        ],
        fix: |s| s.scene.lighting.terms = shading_core::illumination::TermMask::ALL,
    },
];

impl Lesson {
    /// Its place in the Lessons menu, from 1.
    #[must_use]
    pub fn number(&self) -> usize {
        LESSONS
            .iter()
            .position(|l| l.id == self.id)
            .map_or(0, |i| i + 1)
    }

    /// "1. Mach bands".
    #[must_use]
    pub fn heading(&self) -> String {
        format!("{}. {}", self.number(), self.title)
    }
}

/// The lesson with this identity.
#[must_use]
pub fn lesson(id: LessonId) -> &'static Lesson {
    LESSONS.iter().find(|l| l.id == id).unwrap_or(&LESSONS[0])
}

/// The lesson numbered `number` in the menu (from 1), as `--lesson N` names it.
#[must_use]
pub fn by_number(number: usize) -> Option<LessonId> {
    LESSONS.get(number.checked_sub(1)?).map(|l| l.id)
}

/// Opens a lesson: its scene, camera, panels and overlays.
pub fn apply(settings: &mut Settings, id: LessonId) -> Result<(), SceneError> {
    let lesson = lesson(id);
    let scene = Scene::from_toml_str(lesson.scene_toml, std::path::Path::new(&lesson.heading()))?;
    settings.adopt_scene(scene);
    settings.fourth_panel = FourthPanel::Hidden;
    settings.overlays = Overlays::default();
    settings.probe = None;
    (lesson.setup)(settings);
    for panel in &mut settings.panels {
        if panel.model != IlluminationModel::BlinnPhong {
            panel.model = settings.scene.lighting.model;
        }
    }
    settings.lesson = Some(id);
    settings.lesson_step = 0;
    Ok(())
}
