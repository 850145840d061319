//! The range of every value a scene file may hold, as one table of rules; an error names
//! the field and the file.

use std::borrow::Cow;
use std::fmt::Display;
use std::ops::RangeInclusive;
use std::path::Path;

use glam::Vec3;

use super::{MAX_IMAGE_SIDE, Scene, SceneError};
use crate::camera::Camera;
use crate::illumination::LightKind;

/// One row of the table: a field, its value, whether the value is in range, and the range
/// in words.
struct Rule<'a> {
    field: &'static str,
    value: &'a dyn Display,
    in_range: bool,
    expected: Cow<'static, str>,
}

impl<'a> Rule<'a> {
    fn new(
        field: &'static str,
        value: &'a dyn Display,
        in_range: bool,
        expected: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self {
            field,
            value,
            in_range,
            expected: expected.into(),
        }
    }

    /// An integer in `range`, which the message spells "lo to hi".
    fn within(field: &'static str, value: &'a u32, range: RangeInclusive<u32>) -> Self {
        let expected = format!("{} to {}", range.start(), range.end());
        Self::new(field, value, range.contains(value), expected)
    }

    /// A length or size: finite, positive and below 1e6.
    fn positive(field: &'static str, value: &'a f32) -> Self {
        let in_range = value.is_finite() && *value > 0.0 && *value < 1e6;
        Self::new(field, value, in_range, "a positive number below 1e6")
    }

    /// A colour: finite and non-negative on every channel.
    fn colour(field: &'static str, value: &'a Vec3) -> Self {
        let in_range = value.is_finite() && value.min_element() >= 0.0;
        Self::new(field, value, in_range, "non-negative finite RGB")
    }

    /// A finite vector.
    fn finite(field: &'static str, value: &'a Vec3) -> Self {
        Self::new(field, value, value.is_finite(), "a finite vector")
    }
}

impl Scene {
    /// Checks every value's range; the error names the field and the file (the first
    /// broken rule of the table, in the order of the file's sections).
    pub fn validate(&self, path: &Path) -> Result<(), SceneError> {
        first_broken(self.rules(), path)?;
        let mut names = std::collections::HashSet::new();
        for view in &self.views {
            if !names.insert(view.name.as_str()) {
                return Err(invalid(
                    path,
                    "views",
                    view.name.clone(),
                    "one view of each name",
                ));
            }
            let camera = view.camera(&self.camera);
            if let Some(rule) = camera_rules(&camera).into_iter().find(|r| !r.in_range) {
                return Err(invalid(
                    path,
                    "views",
                    format!("\"{}\" ({} = {})", view.name, rule.field, rule.value),
                    rule.expected,
                ));
            }
        }
        Ok(())
    }

    /// The table: every rule of the image, mesh, camera, material and lights sections.
    fn rules(&self) -> Vec<Rule<'_>> {
        let (i, m, mat) = (&self.image, &self.mesh, &self.material);
        let side = 1..=MAX_IMAGE_SIDE;
        let mut rules = vec![
            Rule::within("image.width", &i.width, side.clone()),
            Rule::within("image.height", &i.height, side),
            Rule::colour("image.background", &i.background),
            Rule::within("mesh.subdivisions", &m.subdivisions, 0..=8),
            Rule::within("mesh.stacks", &m.stacks, 2..=1024),
            Rule::within("mesh.slices", &m.slices, 3..=2048),
            Rule::within("mesh.major_segments", &m.major_segments, 3..=2048),
            Rule::within("mesh.minor_segments", &m.minor_segments, 3..=2048),
            Rule::within("mesh.segments", &m.segments, 3..=4096),
            Rule::within(
                "mesh.subdivisions_per_side",
                &m.subdivisions_per_side,
                1..=1024,
            ),
            Rule::within("mesh.folds", &m.folds, 2..=1024),
            Rule::new("mesh.diagonal", &m.diagonal, m.diagonal <= 1, "0 or 1"),
            Rule::within("mesh.tessellation", &m.tessellation, 1..=128),
            Rule::positive("mesh.radius", &m.radius),
            Rule::positive("mesh.major_radius", &m.major_radius),
            Rule::positive("mesh.minor_radius", &m.minor_radius),
            Rule::positive("mesh.height", &m.height),
            Rule::positive("mesh.fold_width", &m.fold_width),
            Rule::positive("mesh.depth", &m.depth),
            Rule::new(
                "mesh.fold_height",
                &m.fold_height,
                m.fold_height.is_finite() && m.fold_height > -1.0 && m.fold_height < 1e6,
                "greater than -1, below 1e6",
            ),
            Rule::new(
                "mesh.jitter",
                &m.jitter,
                (0.0..=0.45).contains(&m.jitter),
                "0 to 0.45",
            ),
            Rule::new(
                "mesh.center",
                &m.center,
                m.center.is_finite() && m.center.abs().max_element() <= 1e6,
                "finite, within 1e6 of the origin",
            ),
            Rule::new(
                "mesh.scale",
                &m.scale,
                m.scale.is_finite()
                    && m.scale.min_element() >= 1e-3
                    && m.scale.max_element() <= 1e3,
                "0.001 to 1000 on each axis",
            ),
            Rule::new(
                "mesh.crease_angle_deg",
                &m.crease_angle_deg,
                (0.0..=180.0).contains(&m.crease_angle_deg),
                "0 to 180",
            ),
        ];
        if let Some(size) = &m.size {
            rules.push(Rule::positive("mesh.size", size));
        }
        rules.extend(camera_rules(&self.camera));
        rules.extend([
            Rule::colour("material.emissive", &mat.emissive),
            Rule::colour("material.ambient", &mat.ambient),
            Rule::colour("material.diffuse", &mat.diffuse),
            Rule::colour("material.specular", &mat.specular),
            Rule::new(
                "material.shininess",
                &mat.shininess,
                (0.0..=10_000.0).contains(&mat.shininess),
                "0 to 10000",
            ),
            Rule::colour("lighting.ambient", &self.lighting.ambient),
        ]);
        for light in &self.lights {
            rules.extend([
                Rule::colour("lights.diffuse", &light.diffuse),
                Rule::colour("lights.specular", &light.specular),
                Rule::finite("lights.position", &light.position),
                Rule::finite("lights.direction", &light.direction),
                Rule::new(
                    "lights.direction",
                    &light.direction,
                    light.kind != LightKind::Directional || light.direction.length() > 0.0,
                    "a non-zero vector",
                ),
            ]);
        }
        rules
    }
}

/// A camera's rules (its fields named `camera.*`).
fn camera_rules(c: &Camera) -> Vec<Rule<'_>> {
    let finite = c.eye.is_finite() && c.target.is_finite();
    vec![
        Rule::finite("camera.eye", &c.eye),
        Rule::finite("camera.target", &c.target),
        Rule::finite("camera.up", &c.up),
        Rule::new(
            "camera.target",
            &c.target,
            !finite || c.eye.distance(c.target) > 1e-6 * c.eye.length().max(1.0),
            "a point different from camera.eye",
        ),
        Rule::new("camera.up", &c.up, c.up.length() > 0.0, "a non-zero vector"),
        Rule::new(
            "camera.fov_y_deg",
            &c.fov_y_deg,
            (1.0..=179.0).contains(&c.fov_y_deg),
            "1 to 179 degrees",
        ),
        Rule::new(
            "camera.near",
            &c.near,
            c.near.is_finite() && c.near > 0.0,
            "a positive number",
        ),
        Rule::new(
            "camera.far",
            &c.far,
            c.far.is_finite() && c.far > c.near && c.far / c.near <= 1e7,
            "greater than near, with far/near at most 1e7",
        ),
    ]
}

/// The error of the first rule that does not hold.
fn first_broken(rules: Vec<Rule<'_>>, path: &Path) -> Result<(), SceneError> {
    match rules.into_iter().find(|r| !r.in_range) {
        Some(rule) => Err(invalid(
            path,
            rule.field,
            rule.value.to_string(),
            rule.expected,
        )),
        None => Ok(()),
    }
}

/// The error for `field = value`, which should be `expected`.
fn invalid(
    path: &Path,
    field: &'static str,
    value: String,
    expected: impl Into<Cow<'static, str>>,
) -> SceneError {
    SceneError::Invalid {
        path: path.to_path_buf(),
        field,
        value,
        expected: expected.into().into_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every rule of the table: the default scene holds, and one value out of range makes
    /// validation fail naming exactly that field (and the file).
    #[test]
    fn each_out_of_range_value_is_named() {
        let path = Path::new("class.toml");
        assert!(Scene::default().validate(path).is_ok());
        type Break = fn(&mut Scene);
        let cases: &[(&str, Break)] = &[
            ("image.width", |s| s.image.width = 0),
            ("image.height", |s| s.image.height = MAX_IMAGE_SIDE + 1),
            ("image.background", |s| s.image.background.x = -0.1),
            ("mesh.subdivisions", |s| s.mesh.subdivisions = 9),
            ("mesh.stacks", |s| s.mesh.stacks = 1),
            ("mesh.slices", |s| s.mesh.slices = 2049),
            ("mesh.major_segments", |s| s.mesh.major_segments = 2),
            ("mesh.minor_segments", |s| s.mesh.minor_segments = 2),
            ("mesh.segments", |s| s.mesh.segments = 4097),
            ("mesh.subdivisions_per_side", |s| {
                s.mesh.subdivisions_per_side = 0
            }),
            ("mesh.folds", |s| s.mesh.folds = 1),
            ("mesh.diagonal", |s| s.mesh.diagonal = 2),
            ("mesh.tessellation", |s| s.mesh.tessellation = 0),
            ("mesh.radius", |s| s.mesh.radius = 0.0),
            ("mesh.major_radius", |s| s.mesh.major_radius = f32::NAN),
            ("mesh.minor_radius", |s| s.mesh.minor_radius = -1.0),
            ("mesh.height", |s| s.mesh.height = 1e7),
            ("mesh.size", |s| s.mesh.size = Some(0.0)),
            ("mesh.fold_width", |s| s.mesh.fold_width = 0.0),
            ("mesh.depth", |s| s.mesh.depth = f32::INFINITY),
            ("mesh.fold_height", |s| s.mesh.fold_height = -1.0),
            ("mesh.jitter", |s| s.mesh.jitter = 0.5),
            ("mesh.center", |s| s.mesh.center.y = 2e6),
            ("mesh.scale", |s| s.mesh.scale.z = 1e-4),
            ("mesh.crease_angle_deg", |s| s.mesh.crease_angle_deg = 181.0),
            ("camera.eye", |s| s.camera.eye.x = f32::NAN),
            ("camera.target", |s| s.camera.target = s.camera.eye),
            ("camera.up", |s| s.camera.up = Vec3::ZERO),
            ("camera.fov_y_deg", |s| s.camera.fov_y_deg = 180.0),
            ("camera.near", |s| s.camera.near = 0.0),
            ("camera.far", |s| s.camera.far = s.camera.near * 2e7),
            ("material.emissive", |s| s.material.emissive.z = f32::NAN),
            ("material.ambient", |s| s.material.ambient.x = -1.0),
            ("material.diffuse", |s| s.material.diffuse.y = f32::INFINITY),
            ("material.specular", |s| s.material.specular.x = -0.5),
            ("material.shininess", |s| s.material.shininess = 10_001.0),
            ("lighting.ambient", |s| s.lighting.ambient.y = -1.0),
            ("lights.diffuse", |s| s.lights[0].diffuse.x = -1.0),
            ("lights.specular", |s| s.lights[0].specular.x = f32::NAN),
            ("lights.position", |s| {
                s.lights[0].position.x = f32::INFINITY
            }),
            ("lights.direction", |s| {
                s.lights[0].kind = LightKind::Directional;
                s.lights[0].direction = Vec3::ZERO;
            }),
        ];
        for (field, break_it) in cases {
            let mut scene = Scene::default();
            break_it(&mut scene);
            match scene.validate(path) {
                Err(SceneError::Invalid { field: named, .. }) => {
                    assert_eq!(named, *field, "the broken field is the one named")
                }
                other => panic!("{field}: expected an Invalid error, got {other:?}"),
            }
            let message = scene.validate(path).unwrap_err().to_string();
            assert!(message.starts_with("class.toml: "), "{message}");
        }
    }

    /// A view whose camera breaks a camera rule is named, with the rule it breaks.
    #[test]
    fn a_broken_view_names_the_view_and_the_rule() {
        let err = Scene::from_toml_str(
            "[[views]]\nname = \"close\"\neye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y_deg = 0.5\n",
            Path::new("v.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("views") && err.contains("\"close\"") && err.contains("camera.fov_y_deg"),
            "{err}"
        );
    }
}
