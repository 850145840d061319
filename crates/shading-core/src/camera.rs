//! The camera: look-at view and perspective projection in WebGPU conventions (right-handed
//! world and view space, view looking down -z, clip depth 0..1, y up in NDC), and the orbit
//! camera the viewer drives. No UI types here.

use glam::{Mat4, Vec2, Vec3, Vec4};
use serde::{Deserialize, Serialize};

/// A pinhole camera as written in a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Camera {
    /// The eye position, in world space.
    pub eye: Vec3,
    /// The point the eye looks at, in world space.
    pub target: Vec3,
    /// The up direction, in world space; need not be unit length, and is replaced where it is
    /// parallel to the view direction (see [`Camera::safe_up`]).
    pub up: Vec3,
    /// Vertical field of view, spanning the image height.
    pub fov_y_deg: f32,
    /// Distance from the eye to the near clip plane, in world units.
    pub near: f32,
    /// Distance from the eye to the far clip plane, in world units.
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

impl Camera {
    /// The unit viewing direction (eye to target).
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize_or(Vec3::NEG_Z)
    }

    /// An up vector that is unit length and not parallel to the view direction.
    #[must_use]
    pub fn safe_up(&self) -> Vec3 {
        let forward = self.forward();
        let up = self.up.normalize_or(Vec3::Y);
        if forward.cross(up).length_squared() > 1e-8 {
            up
        } else if forward.cross(Vec3::Y).length_squared() > 1e-8 {
            Vec3::Y
        } else {
            Vec3::Z
        }
    }

    /// World to view space (the eye at the origin looking down -z).
    #[must_use]
    pub fn view_from_world(&self) -> Mat4 {
        glam::camera::rh::view::look_to_mat4(self.eye, self.forward(), self.safe_up())
    }

    /// View to clip space, depth 0 at `near` and 1 at `far` (WebGPU and Direct3D).
    #[must_use]
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let fov_y = self.fov_y_deg.clamp(1.0, 179.0).to_radians();
        let near = self.near.max(1e-6);
        let far = self.far.max(near * (1.0 + 1e-4));
        glam::camera::rh::proj::directx::perspective(fov_y, aspect.max(1e-6), near, far)
    }

    /// World to clip space for an image `aspect` (width over height) wide.
    #[must_use]
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// The world-space ray through pixel position `(x, y)` (pixel centres at +0.5, row 0 at
    /// the top) of a `width` x `height` image: origin and unit direction.
    #[must_use]
    pub fn ray_through_pixel(&self, x: f32, y: f32, width: u32, height: u32) -> (Vec3, Vec3) {
        self.pixel_rays(width, height).through(x, y)
    }

    /// The rays through the pixels of a `width` x `height` image, with the inverse
    /// projection computed once for all of them (what [`Camera::ray_through_pixel`] gives,
    /// bit for bit).
    #[must_use]
    pub fn pixel_rays(&self, width: u32, height: u32) -> PixelRays {
        let aspect = width as f32 / height.max(1) as f32;
        PixelRays {
            world_from_clip: self.clip_from_world(aspect).inverse(),
            eye: self.eye,
            forward: self.forward(),
            size: Vec2::new(width.max(1) as f32, height.max(1) as f32),
        }
    }
}

/// The rays through the pixels of one image: [`Camera::pixel_rays`].
#[derive(Clone, Copy, Debug)]
pub struct PixelRays {
    world_from_clip: Mat4,
    eye: Vec3,
    forward: Vec3,
    size: Vec2,
}

impl PixelRays {
    /// The world-space ray through pixel position `(x, y)` (pixel centres at +0.5, row 0 at
    /// the top): origin and unit direction.
    #[must_use]
    pub fn through(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let ndc_x = 2.0 * x / self.size.x - 1.0;
        let ndc_y = 1.0 - 2.0 * y / self.size.y;
        let near = self.world_from_clip * Vec4::new(ndc_x, ndc_y, 0.0, 1.0);
        let far = self.world_from_clip * Vec4::new(ndc_x, ndc_y, 1.0, 1.0);
        let near = near.truncate() / near.w;
        let far = far.truncate() / far.w;
        (self.eye, (far - near).normalize_or(self.forward))
    }
}

/// Orbit-camera state: the eye on a sphere around `target`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    /// The point orbited and looked at, in world space.
    pub target: Vec3,
    /// Angle around the world y axis, from +z towards +x.
    pub azimuth_rad: f32,
    /// Angle above the xz-plane, kept inside (-89, 89) degrees.
    pub elevation_rad: f32,
    /// Distance from the target to the eye, in world units.
    pub distance: f32,
    /// Vertical field of view, in degrees.
    pub fov_y_deg: f32,
    /// Distance from the eye to the near clip plane, in world units.
    pub near: f32,
    /// Distance from the eye to the far clip plane, in world units.
    pub far: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self::from_camera(&Camera::default())
    }
}

impl OrbitCamera {
    const MAX_ELEVATION: f32 = 89.0 * std::f32::consts::PI / 180.0;

    /// The orbit that reproduces `camera`'s eye and target (its `up` is taken as +y).
    #[must_use]
    pub fn from_camera(camera: &Camera) -> Self {
        let offset = camera.eye - camera.target;
        let distance = offset.length().max(1e-4);
        let dir = offset / distance;
        Self {
            target: camera.target,
            azimuth_rad: dir.x.atan2(dir.z),
            elevation_rad: dir
                .y
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-Self::MAX_ELEVATION, Self::MAX_ELEVATION),
            distance,
            fov_y_deg: camera.fov_y_deg,
            near: camera.near,
            far: camera.far,
        }
    }

    /// The eye position, in world space.
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        let (sa, ca) = self.azimuth_rad.sin_cos();
        let (se, ce) = self.elevation_rad.sin_cos();
        self.target + self.distance * Vec3::new(ce * sa, se, ce * ca)
    }

    /// The look-at camera at this orbit's eye and target, with +y up.
    #[must_use]
    pub fn to_camera(&self) -> Camera {
        Camera {
            eye: self.eye(),
            target: self.target,
            up: Vec3::Y,
            fov_y_deg: self.fov_y_deg,
            near: self.near,
            far: self.far,
        }
    }

    /// Rotates by the given angles; elevation stops short of the poles.
    pub fn orbit(&mut self, d_azimuth_rad: f32, d_elevation_rad: f32) {
        self.azimuth_rad = (self.azimuth_rad + d_azimuth_rad).rem_euclid(std::f32::consts::TAU);
        self.elevation_rad =
            (self.elevation_rad + d_elevation_rad).clamp(-Self::MAX_ELEVATION, Self::MAX_ELEVATION);
    }

    /// Moves the target in the view plane by a fraction of the visible height.
    pub fn pan(&mut self, right_fraction: f32, up_fraction: f32) {
        let camera = self.to_camera();
        let forward = camera.forward();
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let visible_height = 2.0 * self.distance * (self.fov_y_deg.to_radians() * 0.5).tan();
        self.target += (right * right_fraction + up * up_fraction) * visible_height;
    }

    /// Multiplies the distance by `factor`, within sane limits relative to the near plane.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(self.near * 1.5, self.far * 0.5);
        }
    }

    /// Aims at a bounding sphere so that it fills the vertical field of view.
    pub fn frame(&mut self, center: Vec3, radius: f32) {
        self.target = center;
        let half = (self.fov_y_deg.clamp(1.0, 179.0).to_radians() * 0.5).sin();
        self.distance = (radius / half * 1.1).max(self.near * 2.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_maps_near_and_far_to_0_and_1() {
        let camera = Camera::default();
        let clip_from_world = camera.clip_from_world(1.0);
        let project = |p: Vec3| {
            let c = clip_from_world * p.extend(1.0);
            c.truncate() / c.w
        };
        // The eye is at z = 3 looking at the origin: near plane at z = 2.9, far at z = -97.
        assert!((project(Vec3::new(0.0, 0.0, 2.9)).z - 0.0).abs() < 1e-4);
        assert!((project(Vec3::new(0.0, 0.0, -97.0)).z - 1.0).abs() < 1e-4);
        // Right-handed, y up: +x lands right and +y lands up in NDC.
        assert!(project(Vec3::new(0.5, 0.0, 0.0)).x > 0.0);
        assert!(project(Vec3::new(0.0, 0.5, 0.0)).y > 0.0);
        // The vertical field of view spans the image height: a point at the top edge of
        // the frustum at distance 3 is at NDC y = 1.
        let top = 3.0 * (22.5f32).to_radians().tan();
        assert!((project(Vec3::new(0.0, top, 0.0)).y - 1.0).abs() < 1e-5);
    }

    #[test]
    fn pixel_rays_pass_through_pixel_centres() {
        let camera = Camera::default();
        let (origin, dir) = camera.ray_through_pixel(50.0, 50.0, 100, 100);
        assert_eq!(origin, camera.eye);
        assert!(dir.abs_diff_eq(Vec3::NEG_Z, 1e-6));
        let (_, top) = camera.ray_through_pixel(50.0, 0.0, 100, 100);
        assert!((top.angle_between(Vec3::NEG_Z).to_degrees() - 22.5).abs() < 1e-3);
        assert!(top.y > 0.0, "row 0 is at the top");
    }

    #[test]
    fn orbit_round_trips_and_stays_off_the_poles() {
        let camera = Camera {
            eye: Vec3::new(1.0, 2.0, 3.0),
            target: Vec3::new(0.0, 0.5, 0.0),
            ..Camera::default()
        };
        let mut orbit = OrbitCamera::from_camera(&camera);
        assert!(orbit.eye().abs_diff_eq(camera.eye, 1e-5));
        orbit.orbit(0.0, 10.0);
        assert!(orbit.elevation_rad < 89.1f32.to_radians());
        let view = orbit.to_camera().view_from_world();
        assert!(view.is_finite());
        orbit.zoom(0.0);
        orbit.zoom(f32::NAN);
        assert!(orbit.distance.is_finite() && orbit.distance > 0.0);
    }

    #[test]
    fn degenerate_up_is_replaced() {
        let camera = Camera {
            eye: Vec3::new(0.0, 5.0, 0.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            ..Camera::default()
        };
        assert!(camera.view_from_world().is_finite());
    }
}
