//! Mouse input on a panel: orbit, pan and zoom the scene's camera, drag a light around the
//! camera's target, draw the scanline probe. Every gesture edits the scene in place (the
//! one copy of the camera and the lights); nothing moves until the user moves it.

use eframe::egui::{self, PointerButton, Pos2, Rect, Response};
use shading_core::camera::{Camera, OrbitCamera};

use super::commands::Command;
use super::overlays::{self, Projector};
use super::settings::{Probe, Settings};

/// How close to a light's sun a drag must start to move the light (points).
pub const LIGHT_PICK_RADIUS: f32 = 12.0;
/// Orbit speed (radians per point dragged).
pub const ORBIT_RAD_PER_POINT: f32 = 0.01;
/// Zoom speed (the distance is multiplied by exp(-this x wheel points)).
pub const ZOOM_PER_WHEEL_POINT: f32 = 0.003;
/// The shortest probe drawn (points).
pub const MIN_PROBE_LENGTH: f32 = 3.0;

/// Applies an orbit-camera edit to `camera`, keeping its up vector.
pub fn edit_orbit(camera: &mut Camera, edit: impl FnOnce(&mut OrbitCamera)) {
    let mut orbit = OrbitCamera::from_camera(camera);
    edit(&mut orbit);
    *camera = Camera {
        up: camera.up,
        ..orbit.to_camera()
    };
}

/// The state of a gesture across frames.
#[derive(Default)]
pub struct PanelInput {
    /// The light being dragged, by index.
    pub dragging_light: Option<usize>,
    probe_drag_start: Option<Pos2>,
}

impl PanelInput {
    /// Handles the pointer over one panel. `projector` maps world points into it.
    pub fn handle(
        &mut self,
        ui: &egui::Ui,
        response: &Response,
        projector: &Projector,
        settings: &mut Settings,
        commands: &mut Vec<Command>,
    ) {
        let viewport = projector.rect;
        if response.drag_started_by(PointerButton::Primary)
            && let Some(pointer) = response.interact_pointer_pos()
        {
            let lights =
                overlays::light_positions(projector, &settings.scene.in_render_space().lights);
            self.dragging_light = lights
                .iter()
                .position(|p| p.is_some_and(|p| p.distance(pointer) < LIGHT_PICK_RADIUS));
        }
        let delta = response.drag_delta();
        let (shift, ctrl) = ui.input(|i| (i.modifiers.shift, i.modifiers.command));
        if ctrl && response.dragged_by(PointerButton::Primary) {
            self.probe(response, viewport, settings);
            return;
        }
        self.probe_drag_start = None;
        let scene = &mut settings.scene;
        if response.dragged_by(PointerButton::Primary) && !shift && delta != egui::Vec2::ZERO {
            let target = scene.camera.target;
            match self.dragging_light.and_then(|k| scene.lights.get_mut(k)) {
                Some(light) => {
                    // The light orbits the camera's target, as the camera does.
                    let mut at_light = Camera {
                        eye: light.position,
                        target,
                        ..Camera::default()
                    };
                    edit_orbit(&mut at_light, |o| {
                        o.orbit(
                            delta.x * ORBIT_RAD_PER_POINT,
                            -delta.y * ORBIT_RAD_PER_POINT,
                        );
                    });
                    light.position = at_light.eye;
                }
                None => edit_orbit(&mut scene.camera, |o| {
                    o.orbit(
                        -delta.x * ORBIT_RAD_PER_POINT,
                        delta.y * ORBIT_RAD_PER_POINT,
                    );
                }),
            }
        }
        let panning = response.dragged_by(PointerButton::Secondary)
            || (response.dragged_by(PointerButton::Primary) && shift);
        if panning && delta != egui::Vec2::ZERO {
            let h = viewport.height().max(1.0);
            edit_orbit(&mut scene.camera, |o| o.pan(-delta.x / h, delta.y / h));
        }
        if response.drag_stopped() {
            self.dragging_light = None;
        }
        if response.double_clicked() {
            commands.push(Command::ResetCamera);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                edit_orbit(&mut scene.camera, |o| {
                    o.zoom((-scroll * ZOOM_PER_WHEEL_POINT).exp());
                });
            }
        }
    }

    /// Ctrl + drag: the scanline probe, in panel coordinates shared by all panels.
    fn probe(&mut self, response: &Response, viewport: Rect, settings: &mut Settings) {
        let pointer = response.interact_pointer_pos();
        if response.drag_started() || self.probe_drag_start.is_none() {
            self.probe_drag_start = pointer;
        }
        if let (Some(start), Some(end)) = (self.probe_drag_start, pointer) {
            let to_panel = |p: Pos2| {
                [
                    ((p.x - viewport.left()) / viewport.width().max(1.0)).clamp(0.0, 1.0),
                    ((p.y - viewport.top()) / viewport.height().max(1.0)).clamp(0.0, 1.0),
                ]
            };
            if start.distance(end) > MIN_PROBE_LENGTH {
                settings.probe = Some(Probe {
                    start: to_panel(start),
                    end: to_panel(end),
                });
            }
        }
        if response.drag_stopped() {
            self.probe_drag_start = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shading_core::glam::Vec3;

    #[test]
    fn orbiting_keeps_the_target_and_the_distance_and_the_up_vector() {
        let mut camera = Camera {
            eye: Vec3::new(100_000.0, 1.0, 3.0),
            target: Vec3::new(100_000.0, 0.0, 0.0),
            up: Vec3::new(0.0, 1.0, 0.1),
            ..Camera::default()
        };
        let before = camera;
        edit_orbit(&mut camera, |o| o.orbit(0.3, 0.1));
        assert_eq!(camera.target, before.target);
        assert_eq!(camera.up, before.up);
        let (d0, d1) = (
            before.eye.distance(before.target),
            camera.eye.distance(camera.target),
        );
        assert!((d0 - d1).abs() < 0.02, "{d0} vs {d1}");
        assert!(camera.eye.distance(before.eye) > 0.1, "it moved");
    }
}
