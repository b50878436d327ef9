//! Cameras and lights as plain data, with the WebGPU clip-space convention (depth 0..1, y up,
//! right-handed view space looking down -Z).

use crate::mesh::Aabb;
use glam::{Mat4, Vec3};

/// A perspective camera given by eye, target and up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, world space.
    pub eye: Vec3,
    /// The point looked at, world space.
    pub target: Vec3,
    /// Up direction, world space.
    pub up: Vec3,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Distance to the near plane, > 0.
    pub near: f32,
    /// Distance to the far plane, > `near`.
    pub far: f32,
}

impl Camera {
    /// A camera at `eye` looking at `target`, 40 degrees vertical field of view.
    pub fn look_at(eye: Vec3, target: Vec3) -> Camera {
        let d = (target - eye).length().max(1e-3);
        Camera {
            eye,
            target,
            up: Vec3::Y,
            fov_y: 40f32.to_radians(),
            near: d * 0.01,
            far: d * 100.0,
        }
    }

    /// Frames `bounds` from the direction `from` (pointing from the target to the eye), so that
    /// the bounding sphere fits the vertical field of view with a small margin.
    pub fn framing(bounds: &Aabb, from: Vec3, fov_y: f32) -> Camera {
        let center = if bounds.is_empty() {
            Vec3::ZERO
        } else {
            bounds.center()
        };
        let radius = (bounds.diagonal() * 0.5).max(1e-3);
        let distance = radius * 1.1 / (fov_y * 0.5).sin();
        let dir = from.try_normalize().unwrap_or(Vec3::Z);
        Camera {
            eye: center + dir * distance,
            target: center,
            up: Vec3::Y,
            fov_y,
            near: (distance - radius * 1.5).max(distance * 0.01),
            far: distance + radius * 1.5,
        }
    }

    /// The camera moved toward its target by `factor` (2 = half the distance), with near and
    /// far planes scaled alike so that nothing in front of the target is clipped. Moving closer
    /// than the framing distance, the near plane also comes to at most a tenth of the new
    /// distance: what the framing took for empty space in front of the subject (its bounding
    /// sphere's near side) may now hold the subject's nearest parts and their fur.
    pub fn zoomed(&self, factor: f32) -> Camera {
        let f = factor.max(1e-3);
        let eye = self.target + (self.eye - self.target) / f;
        let mut near = self.near / f;
        if f > 1.0 {
            near = near.min(0.1 * eye.distance(self.target)).max(1e-6);
        }
        Camera {
            eye,
            near,
            far: self.far / f,
            ..*self
        }
    }

    /// World to view matrix (right-handed, looking down -Z).
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up)
    }

    /// Projection for `aspect` = width / height, depth mapped to 0..1.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::directx::perspective(
            self.fov_y,
            aspect.max(1e-6),
            self.near,
            self.far,
        )
    }

    /// World to clip matrix for a viewport of width / height `aspect`: projection times view.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }
}

/// A light at a point: a street lamp, a torch. A spot when `outer` is below pi (its cone's
/// half-angle about `direction`, fading in from `outer` to `inner`), else a point light.
/// Irradiance falls off with the inverse square of the distance, windowed to zero at `range`
/// (the smooth window (1 - (d/range)^4)^2 of Karis 2013, "Real Shading in Unreal Engine 4").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpotLight {
    /// Position, world space.
    pub position: Vec3,
    /// The direction the lamp shines along (unit; a point light ignores it).
    pub direction: Vec3,
    /// Linear RGB irradiance at one world unit from the lamp, on its axis.
    pub color: Vec3,
    /// Distance beyond which the lamp lights nothing (0 = no limit).
    pub range: f32,
    /// Half-angle (radians) inside which the cone is at full strength.
    pub inner: f32,
    /// Half-angle (radians) outside which the cone lights nothing; pi or more = a point light.
    pub outer: f32,
}

impl SpotLight {
    /// A point light: every direction, no cone.
    pub fn point(position: Vec3, color: Vec3, range: f32) -> SpotLight {
        SpotLight {
            position,
            direction: Vec3::NEG_Y,
            color,
            range,
            inner: std::f32::consts::PI,
            outer: std::f32::consts::PI,
        }
    }

    /// Whether the lamp has a cone (else it lights every direction).
    pub fn is_spot(&self) -> bool {
        self.outer < std::f32::consts::PI
    }

    /// Irradiance factor at `p` (no shadow): inverse square, range window and cone.
    pub fn reach(&self, p: Vec3) -> f32 {
        let d = self.position - p;
        let dist2 = d.length_squared().max(1e-8);
        let mut k = 1.0 / dist2;
        if self.range > 0.0 {
            let x = dist2 / (self.range * self.range);
            let w = (1.0 - x * x).clamp(0.0, 1.0);
            k *= w * w;
        }
        if self.is_spot() {
            let c = (-d / dist2.sqrt()).dot(self.direction.normalize_or(Vec3::NEG_Y));
            let (lo, hi) = (self.outer.cos(), self.inner.min(self.outer).cos());
            let t = ((c - lo) / (hi - lo).max(1e-6)).clamp(0.0, 1.0);
            k *= t * t * (3.0 - 2.0 * t);
        }
        k
    }
}

/// A directional light: `direction` points from the scene toward the light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalLight {
    /// Direction from the scene toward the light, world space.
    pub direction: Vec3,
    /// Linear RGB colour times intensity.
    pub color: Vec3,
}

impl Default for DirectionalLight {
    fn default() -> Self {
        DirectionalLight {
            direction: Vec3::new(-0.4, 0.8, 0.6).normalize(),
            color: Vec3::splat(1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framed_bounds_project_inside_the_image() {
        let b = Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::new(1.0, 3.0, 2.0),
        };
        let cam = Camera::framing(&b, Vec3::new(1.0, 0.5, 2.0), 40f32.to_radians());
        let vp = cam.view_projection(1.0);
        for i in 0..8 {
            let p = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            let c = vp.project_point3(p);
            assert!(c.x.abs() <= 1.0 && c.y.abs() <= 1.0, "{p} -> {c}");
            assert!((0.0..=1.0).contains(&c.z), "depth {c}");
        }
    }
}
