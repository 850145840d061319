//! Named views: `[[views]]` in scene files, so that the same grazing camera is found again
//! every year. Each has a `name`, an `eye` and a `target`; `up`, `fov_y_deg`, `near` and
//! `far` default to `[camera]`'s.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::{Scene, SceneError};
use crate::camera::Camera;

/// One `[[views]]` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedView {
    /// The name the view is picked by.
    pub name: String,
    /// The eye position, in world space.
    pub eye: Vec3,
    /// The point looked at, in world space.
    pub target: Vec3,
    /// The up direction, in world space; `[camera]`'s where absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub up: Option<Vec3>,
    /// Vertical field of view, in degrees; `[camera]`'s where absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fov_y_deg: Option<f32>,
    /// Distance from the eye to the near clip plane, in world units; `[camera]`'s where absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub near: Option<f32>,
    /// Distance from the eye to the far clip plane, in world units; `[camera]`'s where absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub far: Option<f32>,
}

impl NamedView {
    /// The view of `camera` (every field written out).
    #[must_use]
    pub fn of_camera(name: &str, camera: &Camera) -> Self {
        Self {
            name: name.to_string(),
            eye: camera.eye,
            target: camera.target,
            up: Some(camera.up),
            fov_y_deg: Some(camera.fov_y_deg),
            near: Some(camera.near),
            far: Some(camera.far),
        }
    }

    /// The camera this view describes, the fields it leaves out taken from `base`.
    #[must_use]
    pub fn camera(&self, base: &Camera) -> Camera {
        Camera {
            eye: self.eye,
            target: self.target,
            up: self.up.unwrap_or(base.up),
            fov_y_deg: self.fov_y_deg.unwrap_or(base.fov_y_deg),
            near: self.near.unwrap_or(base.near),
            far: self.far.unwrap_or(base.far),
        }
    }

    /// This view as a `[[views]]` TOML entry (to copy and paste).
    #[must_use]
    pub fn to_toml_string(&self) -> String {
        #[derive(Serialize)]
        struct Entry<'a> {
            views: [&'a NamedView; 1],
        }
        toml::to_string(&Entry { views: [self] }).unwrap_or_default()
    }

    /// Parses one `[[views]]` entry (as [`NamedView::to_toml_string`] writes it).
    pub fn from_toml_str(text: &str) -> Result<Self, String> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Entries {
            views: Vec<NamedView>,
        }
        let entries: Entries = toml::from_str(text).map_err(|e| e.to_string())?;
        entries
            .views
            .into_iter()
            .next()
            .ok_or_else(|| "no [[views]] entry".to_string())
    }
}

impl Scene {
    /// The names of the scene's views.
    #[must_use]
    pub fn view_names(&self) -> Vec<&str> {
        self.views.iter().map(|v| v.name.as_str()).collect()
    }

    /// The scene seen from its view `name`; an unknown name is an error listing the names.
    pub fn with_view(&self, name: &str) -> Result<Scene, SceneError> {
        let view = self.views.iter().find(|v| v.name == name).ok_or_else(|| {
            let known = self.view_names();
            SceneError::UnknownView {
                path: self.source.clone().unwrap_or_else(|| "scene".into()),
                name: name.to_string(),
                known: if known.is_empty() {
                    "the scene has no [[views]]".into()
                } else {
                    format!("its views are: {}", known.join(", "))
                },
            }
        })?;
        let mut scene = self.clone();
        scene.camera = view.camera(&self.camera);
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    const SCENE: &str = r#"
[camera]
eye = [0.0, 0.0, 3.0]
fov_y_deg = 40.0
[[views]]
name = "top"
eye = [0.0, 4.0, 0.01]
target = [0.0, 0.0, 0.0]
[[views]]
name = "grazing"
eye = [3.0, 0.2, 0.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov_y_deg = 20.0
"#;

    #[test]
    fn views_parse_default_to_the_camera_and_round_trip() {
        let scene = Scene::from_toml_str(SCENE, Path::new("s.toml")).unwrap();
        assert_eq!(scene.view_names(), ["top", "grazing"]);
        let top = scene.with_view("top").unwrap();
        assert_eq!(top.camera.eye, Vec3::new(0.0, 4.0, 0.01));
        assert_eq!(top.camera.fov_y_deg, 40.0, "from [camera]");
        assert_eq!(scene.with_view("grazing").unwrap().camera.fov_y_deg, 20.0);
        let again = Scene::from_toml_str(&scene.to_toml_string(), Path::new("s.toml")).unwrap();
        assert_eq!(again, scene);
        let entry = NamedView::of_camera("copied", &top.camera);
        assert_eq!(NamedView::from_toml_str(&entry.to_toml_string()), Ok(entry));
    }

    #[test]
    fn an_unknown_view_lists_the_names_and_bad_views_are_invalid() {
        let scene = Scene::from_toml_str(SCENE, Path::new("s.toml")).unwrap();
        let error = scene.with_view("front").unwrap_err().to_string();
        assert!(
            error.contains("front") && error.contains("top, grazing"),
            "{error}"
        );
        let duplicate = format!(
            "{SCENE}\n[[views]]\nname = \"top\"\neye = [1.0, 1.0, 1.0]\ntarget = [0.0, 0.0, 0.0]\n"
        );
        let error = Scene::from_toml_str(&duplicate, Path::new("d.toml")).unwrap_err();
        assert!(error.to_string().contains("top"), "{error}");
        let degenerate =
            "[[views]]\nname = \"x\"\neye = [1.0, 1.0, 1.0]\ntarget = [1.0, 1.0, 1.0]\n";
        let error = Scene::from_toml_str(degenerate, Path::new("x.toml")).unwrap_err();
        assert!(
            error.to_string().contains("views") && error.to_string().contains("x"),
            "{error}"
        );
    }
}
