//! The range of every value a scene file may hold; an error names the field and the file.

use std::path::Path;

use glam::Vec3;

use super::{MAX_IMAGE_SIDE, Scene, SceneError};
use crate::illumination::LightKind;

impl Scene {
    /// Checks every value's range; the error names the field and the file.
    pub fn validate(&self, path: &Path) -> Result<(), SceneError> {
        let invalid = |field, value, expected: &str| invalid(path, field, value, expected);
        let image_side = format!("1 to {MAX_IMAGE_SIDE}");
        let finite = |v: Vec3| v.is_finite();
        let colour = |v: Vec3| v.is_finite() && v.min_element() >= 0.0;
        let i = &self.image;
        if !(1..=MAX_IMAGE_SIDE).contains(&i.width) {
            return invalid("image.width", i.width.to_string(), &image_side);
        }
        if !(1..=MAX_IMAGE_SIDE).contains(&i.height) {
            return invalid("image.height", i.height.to_string(), &image_side);
        }
        if !colour(i.background) {
            return invalid(
                "image.background",
                format!("{}", i.background),
                "non-negative finite RGB",
            );
        }
        let m = &self.mesh;
        let ranges: [(&'static str, u32, u32, u32, &'static str); 10] = [
            ("mesh.subdivisions", m.subdivisions, 0, 8, "0 to 8"),
            ("mesh.stacks", m.stacks, 2, 1024, "2 to 1024"),
            ("mesh.slices", m.slices, 3, 2048, "3 to 2048"),
            (
                "mesh.major_segments",
                m.major_segments,
                3,
                2048,
                "3 to 2048",
            ),
            (
                "mesh.minor_segments",
                m.minor_segments,
                3,
                2048,
                "3 to 2048",
            ),
            ("mesh.segments", m.segments, 3, 4096, "3 to 4096"),
            (
                "mesh.subdivisions_per_side",
                m.subdivisions_per_side,
                1,
                1024,
                "1 to 1024",
            ),
            ("mesh.folds", m.folds, 2, 1024, "2 to 1024"),
            ("mesh.diagonal", m.diagonal, 0, 1, "0 or 1"),
            ("mesh.tessellation", m.tessellation, 1, 128, "1 to 128"),
        ];
        for (field, value, lo, hi, expected) in ranges {
            if !(lo..=hi).contains(&value) {
                return invalid(field, value.to_string(), expected);
            }
        }
        let positive: [(&'static str, f32); 8] = [
            ("mesh.radius", m.radius),
            ("mesh.major_radius", m.major_radius),
            ("mesh.minor_radius", m.minor_radius),
            ("mesh.height", m.height),
            ("mesh.size", m.size.unwrap_or(1.0)),
            ("mesh.fold_width", m.fold_width),
            ("mesh.depth", m.depth),
            ("mesh.fold_height", m.fold_height + 1.0),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0 && value < 1e6) {
                return invalid(field, value.to_string(), "a positive number below 1e6");
            }
        }
        if !(0.0..=0.45).contains(&m.jitter) {
            return invalid("mesh.jitter", m.jitter.to_string(), "0 to 0.45");
        }
        if !finite(m.center) || m.center.abs().max_element() > 1e6 {
            return invalid(
                "mesh.center",
                format!("{}", m.center),
                "finite, within 1e6 of the origin",
            );
        }
        if !m.scale.is_finite() || m.scale.min_element() < 1e-3 || m.scale.max_element() > 1e3 {
            return invalid(
                "mesh.scale",
                format!("{}", m.scale),
                "0.001 to 1000 on each axis",
            );
        }
        if !(0.0..=180.0).contains(&m.crease_angle_deg) {
            return invalid(
                "mesh.crease_angle_deg",
                m.crease_angle_deg.to_string(),
                "0 to 180",
            );
        }
        validate_camera(&self.camera, path)?;
        let mut names = std::collections::HashSet::new();
        for view in &self.views {
            if !names.insert(view.name.as_str()) {
                return invalid("views", view.name.clone(), "one view of each name");
            }
            if let Err(SceneError::Invalid {
                field,
                value,
                expected,
                ..
            }) = validate_camera(&view.camera(&self.camera), path)
            {
                return Err(SceneError::Invalid {
                    path: path.to_path_buf(),
                    field: "views",
                    value: format!("\"{}\" ({field} = {value})", view.name),
                    expected,
                });
            }
        }
        let mat = &self.material;
        for (field, value) in [
            ("material.emissive", mat.emissive),
            ("material.ambient", mat.ambient),
            ("material.diffuse", mat.diffuse),
            ("material.specular", mat.specular),
        ] {
            if !colour(value) {
                return invalid(field, format!("{value}"), "non-negative finite RGB");
            }
        }
        if !(0.0..=10_000.0).contains(&mat.shininess) {
            return invalid(
                "material.shininess",
                mat.shininess.to_string(),
                "0 to 10000",
            );
        }
        if !colour(self.lighting.ambient) {
            return invalid(
                "lighting.ambient",
                format!("{}", self.lighting.ambient),
                "non-negative finite RGB",
            );
        }
        for light in &self.lights {
            if !colour(light.diffuse) || !colour(light.specular) {
                return invalid(
                    "lights.diffuse/specular",
                    format!("{} {}", light.diffuse, light.specular),
                    "non-negative finite RGB",
                );
            }
            if !finite(light.position) || !finite(light.direction) {
                return invalid(
                    "lights.position/direction",
                    format!("{} {}", light.position, light.direction),
                    "finite vectors",
                );
            }
            if light.kind == LightKind::Directional && light.direction.length() == 0.0 {
                return invalid(
                    "lights.direction",
                    format!("{}", light.direction),
                    "a non-zero vector",
                );
            }
        }
        Ok(())
    }
}

/// A camera's checks (its fields named `camera.*`).
fn validate_camera(c: &crate::camera::Camera, path: &Path) -> Result<(), SceneError> {
    let invalid = |field, value, expected: &str| invalid(path, field, value, expected);
    let finite = |v: Vec3| v.is_finite();
    if !finite(c.eye) || !finite(c.target) || !finite(c.up) {
        return invalid(
            "camera",
            format!("eye {} target {} up {}", c.eye, c.target, c.up),
            "finite vectors",
        );
    }
    if c.eye.distance(c.target) <= 1e-6 * c.eye.length().max(1.0) {
        return invalid(
            "camera.target",
            format!("{}", c.target),
            "a point different from camera.eye",
        );
    }
    if c.up.length() == 0.0 {
        return invalid("camera.up", format!("{}", c.up), "a non-zero vector");
    }
    if !(1.0..=179.0).contains(&c.fov_y_deg) {
        return invalid(
            "camera.fov_y_deg",
            c.fov_y_deg.to_string(),
            "1 to 179 degrees",
        );
    }
    if !(c.near.is_finite() && c.near > 0.0) {
        return invalid("camera.near", c.near.to_string(), "a positive number");
    }
    if !(c.far.is_finite() && c.far > c.near && c.far / c.near <= 1e7) {
        return invalid(
            "camera.far",
            c.far.to_string(),
            "greater than near, with far/near at most 1e7",
        );
    }
    Ok(())
}

/// The error for `field = value`, which should be `expected`.
fn invalid(
    path: &Path,
    field: &'static str,
    value: String,
    expected: &str,
) -> Result<(), SceneError> {
    Err(SceneError::Invalid {
        path: path.to_path_buf(),
        field,
        value,
        expected: expected.to_string(),
    })
}
