//! The viewers' orbit camera (`pelage view` and the web page): yaw and pitch around a target
//! point at a distance, moved by mouse or touch drags (orbit), right- or shift-drags (pan) and
//! the wheel or a pinch (zoom).

use crate::camera::Camera;
use crate::mesh::Aabb;
use glam::Vec3;

/// Pitch stays short of the poles so that "up" is always defined.
const MAX_PITCH: f32 = 1.5;

/// A camera turning about a target point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at and turned about.
    pub target: Vec3,
    /// Radians about +Y; 0 looks along -Z.
    pub yaw: f32,
    /// Radians above the horizon.
    pub pitch: f32,
    /// From the target to the eye.
    pub distance: f32,
    /// Size of the subject (bounding-box diagonal): scales pan speed and the clip planes.
    pub scale: f32,
}

impl OrbitCamera {
    /// Frames `bounds` from the front-right, a little above (as `pelage render`'s default view).
    pub fn framing(bounds: &Aabb) -> OrbitCamera {
        let scale = bounds.diagonal().max(1e-4);
        OrbitCamera {
            target: bounds.center(),
            yaw: 0.5,
            pitch: 0.3,
            distance: scale * 1.3,
            scale,
        }
    }

    /// Unit vector from the target towards the eye.
    fn backward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(sy * cp, sp, cy * cp)
    }

    /// Where the camera is.
    pub fn eye(&self) -> Vec3 {
        self.target + self.backward() * self.distance
    }

    /// Turns by a drag of `dx`, `dy` pixels (right drag turns the subject right).
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Moves the target in the view plane by a drag of `dx`, `dy` pixels in a view
    /// `height` pixels tall, so the point under the cursor follows it.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32, fov_y: f32) {
        let back = self.backward();
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        let per_pixel = 2.0 * self.distance * (fov_y * 0.5).tan() / height.max(1.0);
        self.target += (-right * dx + up * dy) * per_pixel;
    }

    /// Zooms by wheel `steps` (positive = closer), keeping the distance in a sane range.
    pub fn zoom(&mut self, steps: f32) {
        self.distance =
            (self.distance * 0.9f32.powf(steps)).clamp(self.scale * 0.02, self.scale * 50.0);
    }

    /// The camera, with a vertical field of view of `fov_y` radians and clip planes that fit
    /// the subject's size.
    pub fn camera(&self, fov_y: f32) -> Camera {
        let mut c = Camera::look_at(self.eye(), self.target);
        c.fov_y = fov_y;
        c.near = (self.distance * 0.01).max(self.scale * 1e-4);
        c.far = self.distance + self.scale * 40.0;
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> OrbitCamera {
        OrbitCamera::framing(&Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        })
    }

    #[test]
    fn orbit_keeps_the_distance_and_clamps_pitch() {
        let mut c = cam();
        let d = c.eye().distance(c.target);
        c.orbit(300.0, 0.0);
        assert!((c.eye().distance(c.target) - d).abs() < 1e-4);
        c.orbit(0.0, 1e6);
        assert!(c.pitch <= MAX_PITCH);
        assert!(c.camera(0.7).view().is_finite());
    }

    #[test]
    fn pan_moves_target_and_eye_together() {
        let mut c = cam();
        let (t, e) = (c.target, c.eye());
        c.pan(100.0, 0.0, 400.0, 0.7);
        assert!(c.target.distance(t) > 0.01);
        assert!(((c.eye() - e) - (c.target - t)).length() < 1e-4);
    }

    #[test]
    fn zoom_in_gets_closer_and_stays_bounded() {
        let mut c = cam();
        let d = c.distance;
        c.zoom(1.0);
        assert!(c.distance < d);
        c.zoom(1e4);
        assert!(c.distance >= c.scale * 0.02 - 1e-6);
        c.zoom(-1e4);
        assert!(c.distance <= c.scale * 50.0 + 1e-3);
    }
}
