//! The shader lab's exercises, tied to the lecture: a text, hints, a starter shader with
//! the part to write marked, a scene and a target (`assets/exercises/NN-name/`), and a
//! solution that the tests check (the viewer shows it only when asked).

use shading_core::scene::{Scene, SceneError};

use super::{LabSources, LabTarget};

/// One exercise.
#[derive(Clone, Copy, Debug)]
pub struct Exercise {
    /// 1-based, as on the command line (`--exercise N`) and in the menu.
    pub number: usize,
    /// The folder under `assets/exercises/`.
    pub folder: &'static str,
    pub title: &'static str,
    pub text: &'static str,
    pub hints: &'static [&'static str],
    pub target: LabTarget,
    pub scene_toml: &'static str,
    pub starter_vertex: &'static str,
    pub starter_fragment: &'static str,
    pub solution_vertex: &'static str,
    pub solution_fragment: &'static str,
}

impl Exercise {
    /// The starter shaders, as a student opens them.
    #[must_use]
    pub fn starter(&self) -> LabSources {
        LabSources {
            vertex: self.starter_vertex.into(),
            fragment: self.starter_fragment.into(),
        }
    }

    /// The solution.
    #[must_use]
    pub fn solution(&self) -> LabSources {
        LabSources {
            vertex: self.solution_vertex.into(),
            fragment: self.solution_fragment.into(),
        }
    }

    /// The exercise's scene, parsed.
    pub fn scene(&self) -> Result<Scene, SceneError> {
        let origin = format!("assets/exercises/{}/scene.toml", self.folder);
        Scene::from_toml_str(self.scene_toml, std::path::Path::new(&origin))
    }
}

/// Exercise `number` (1-based).
#[must_use]
pub fn exercise(number: usize) -> Option<&'static Exercise> {
    number.checked_sub(1).and_then(|i| EXERCISES.get(i))
}

macro_rules! exercise_file {
    ($folder:literal, $name:literal) => {
        include_str!(concat!("../../assets/exercises/", $folder, "/", $name))
    };
}

pub static EXERCISES: [Exercise; 9] = [
    Exercise {
        number: 1,
        folder: "01-lambert",
        title: "The diffuse term, per vertex",
        text: "Write Lambert's diffuse term k_D I_D (n.l) in a Gouraud vertex shader: the colour is computed once per vertex and interpolated across each triangle.",
        hints: &[
            "n.l is the cosine between the normal and the direction to the light: dot(n, l).",
            "A light behind the surface (n.l < 0) must add nothing, not subtract: max(dot(n, l), 0.0).",
            "Multiply the material's k_D by the light's I_D, component by component.",
        ],
        target: LabTarget::Gouraud,
        scene_toml: exercise_file!("01-lambert", "scene.toml"),
        starter_vertex: exercise_file!("01-lambert", "starter.vert"),
        starter_fragment: exercise_file!("01-lambert", "starter.frag"),
        solution_vertex: exercise_file!("01-lambert", "solution.vert"),
        solution_fragment: exercise_file!("01-lambert", "solution.frag"),
    },
    Exercise {
        number: 2,
        folder: "02-specular",
        title: "The specular term (v.r)^h",
        text: "Add Phong's specular term k_S I_S (v.r)^h in the fragment shader, where r is the light direction reflected about the normal. Only lights in front of the surface (n.l > 0) may add a highlight.",
        hints: &[
            "GLSL's reflect(i, n) reflects the incident direction i: the incident direction is -l.",
            "Clamp: a negative v.r adds no highlight, and pow() of a negative number is undefined.",
            "The guard n.l > 0 is already there: put the term inside it, or the back of the sphere gets highlights.",
        ],
        target: LabTarget::Phong,
        scene_toml: exercise_file!("02-specular", "scene.toml"),
        starter_vertex: exercise_file!("02-specular", "starter.vert"),
        starter_fragment: exercise_file!("02-specular", "starter.frag"),
        solution_vertex: exercise_file!("02-specular", "solution.vert"),
        solution_fragment: exercise_file!("02-specular", "solution.frag"),
    },
    Exercise {
        number: 3,
        folder: "03-gouraud-to-phong",
        title: "From Gouraud to Phong",
        text: "These shaders light each vertex and interpolate the colour (Gouraud). Move the lighting into the fragment shader, so that the normal is interpolated and every pixel is lit: Phong shading.",
        hints: &[
            "The vertex shader writes the position and the normal as `out` variables instead of a colour.",
            "The fragment shader reads them as `in` variables at the same locations, with the same types.",
            "An interpolated normal is shorter than 1: normalize it before lighting.",
        ],
        target: LabTarget::Phong,
        scene_toml: exercise_file!("03-gouraud-to-phong", "scene.toml"),
        starter_vertex: exercise_file!("03-gouraud-to-phong", "starter.vert"),
        starter_fragment: exercise_file!("03-gouraud-to-phong", "starter.frag"),
        solution_vertex: exercise_file!("03-gouraud-to-phong", "solution.vert"),
        solution_fragment: exercise_file!("03-gouraud-to-phong", "solution.frag"),
    },
    Exercise {
        number: 4,
        folder: "04-blinn-phong",
        title: "Blinn-Phong's half vector",
        text: "Replace Phong's specular cosine v.r with Blinn's n.h, where h is the half vector between the direction to the light and the direction to the viewer.",
        hints: &[
            "h = normalize(l + v).",
            "Blinn's cosine is dot(n, h); the rest of the term stays as it is.",
            "With the same exponent, Blinn-Phong's highlight is wider than Phong's.",
        ],
        target: LabTarget::BlinnPhong,
        scene_toml: exercise_file!("04-blinn-phong", "scene.toml"),
        starter_vertex: exercise_file!("04-blinn-phong", "starter.vert"),
        starter_fragment: exercise_file!("04-blinn-phong", "starter.frag"),
        solution_vertex: exercise_file!("04-blinn-phong", "solution.vert"),
        solution_fragment: exercise_file!("04-blinn-phong", "solution.frag"),
    },
    Exercise {
        number: 5,
        folder: "05-flat",
        title: "Flat shading, and why `flat` is not the centroid",
        text: "The cookbook's flat shading lights each vertex with its own normal and lets `flat` take the provoking (first) vertex's colour. Make it the lecture's flat shading: one colour per polygon, lit at the polygon's centroid with its face normal.",
        hints: &[
            "Every corner of a polygon carries the polygon's centroid (location 2) and face normal (location 3).",
            "Declare those inputs and light them instead of position_in_world and n_in_world.",
            "Compare the two: the provoking vertex depends on the corner order, and its vertex normal is an average of several faces.",
        ],
        target: LabTarget::Flat,
        scene_toml: exercise_file!("05-flat", "scene.toml"),
        starter_vertex: exercise_file!("05-flat", "starter.vert"),
        starter_fragment: exercise_file!("05-flat", "starter.frag"),
        solution_vertex: exercise_file!("05-flat", "solution.vert"),
        solution_fragment: exercise_file!("05-flat", "solution.frag"),
    },
    Exercise {
        number: 6,
        folder: "06-normal-matrix",
        title: "The normal matrix under a non-uniform scale",
        text: "This vertex shader takes the mesh from object space to world space itself, with u.world_from_object (the cookbook's model matrix), which stretches the sphere to twice its width. Positions follow the matrix; normals transformed the same way are no longer perpendicular to the surface. Give the normals the inverse transpose of the matrix's upper 3x3 (the cookbook's NormalMatrix).",
        hints: &[
            "mat3(m) is the upper-left 3x3 of a mat4: the part that turns and scales directions.",
            "GLSL has inverse() and transpose() for matrices.",
            "Compare with the Normals group's \"model (mistake)\" setting: the built-ins show the same lean.",
        ],
        target: LabTarget::Phong,
        scene_toml: exercise_file!("06-normal-matrix", "scene.toml"),
        starter_vertex: exercise_file!("06-normal-matrix", "starter.vert"),
        starter_fragment: exercise_file!("06-normal-matrix", "starter.frag"),
        solution_vertex: exercise_file!("06-normal-matrix", "solution.vert"),
        solution_fragment: exercise_file!("06-normal-matrix", "solution.frag"),
    },
    Exercise {
        number: 7,
        folder: "07-renormalize",
        title: "Renormalize the interpolated normal",
        text: "Interpolating unit normals does not keep their length: in the middle of a triangle the normal is shorter than 1, and the shading comes out too dark. Make it a unit vector again before lighting.",
        hints: &[
            "GLSL's normalize(x) divides x by its length.",
            "Compare the two images: the difference is largest in the middle of each large triangle.",
            "Turn 'renormalize' off in a built-in Phong panel to see the same mistake.",
        ],
        target: LabTarget::Phong,
        scene_toml: exercise_file!("07-renormalize", "scene.toml"),
        starter_vertex: exercise_file!("07-renormalize", "starter.vert"),
        starter_fragment: exercise_file!("07-renormalize", "starter.frag"),
        solution_vertex: exercise_file!("07-renormalize", "solution.vert"),
        solution_fragment: exercise_file!("07-renormalize", "solution.frag"),
    },
    Exercise {
        number: 8,
        folder: "08-noperspective",
        title: "Perspective-correct against screen-space interpolation",
        text: "The GPU interpolates perspective-correctly by default. The target interpolates the colour linearly on the screen, as the lecture's scanline algorithm does (the scene's interpolation is affine). Ask for that interpolation with the right qualifier in both stages.",
        hints: &[
            "GLSL has three interpolation qualifiers: smooth (the default), flat and noperspective.",
            "The `out` of the vertex shader and the `in` of the fragment shader must use the same qualifier.",
            "Compare with the perspective-correct image: on a floor seen at a grazing angle, the light's pool slides.",
        ],
        target: LabTarget::Gouraud,
        scene_toml: exercise_file!("08-noperspective", "scene.toml"),
        starter_vertex: exercise_file!("08-noperspective", "starter.vert"),
        starter_fragment: exercise_file!("08-noperspective", "starter.frag"),
        solution_vertex: exercise_file!("08-noperspective", "solution.vert"),
        solution_fragment: exercise_file!("08-noperspective", "solution.frag"),
    },
    Exercise {
        number: 9,
        folder: "09-lost-highlight",
        title: "The highlight per vertex: Gouraud's lost highlight",
        text: "Add the specular term to a Gouraud vertex shader. Then compare the result with the Phong panel: on this coarse sphere the highlight falls between vertices, and interpolating colours smears it or loses it.",
        hints: &[
            "The specular term is the same as in exercise 2, evaluated at the vertex.",
            "r = reflect(-l, n), cosine = dot(v, r), and only a positive cosine adds a highlight.",
            "Gouraud clamps each vertex colour to [0, 1] before interpolating it.",
        ],
        target: LabTarget::Gouraud,
        scene_toml: exercise_file!("09-lost-highlight", "scene.toml"),
        starter_vertex: exercise_file!("09-lost-highlight", "starter.vert"),
        starter_fragment: exercise_file!("09-lost-highlight", "starter.frag"),
        solution_vertex: exercise_file!("09-lost-highlight", "solution.vert"),
        solution_fragment: exercise_file!("09-lost-highlight", "solution.frag"),
    },
];
