//! [`Stage`]: the environment set up around a subject — where the ground goes, the box the
//! shadow map covers, fog scaled to the subject, the light — so that every program that frames
//! a character (`pelage render`, `demo`, `bench`, the viewer) sets it up the same way.

use crate::frame::scene::FrameScene;
use glam::{Mat4, Vec3};
use pelage_core::camera::{DirectionalLight, SpotLight};
use pelage_core::mesh::Aabb;

/// The stage around a subject's bounds; see the module docs. Build with [`Stage::around`] and
/// the chained setters, then [`Stage::apply`] it to a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// World bounds of the subject (at this frame).
    pub subject: Aabb,
    /// The subject's size: its bounds' diagonal unless set.
    pub size: f32,
    /// How far around the subject its shadow may fall, in sizes, sideways.
    pub shadow_margin: f32,
    /// Shadow-map the light over [`Stage::shadow_bounds`].
    pub shadows: bool,
    /// Fog colour (linear RGB) and amount: density `amount / size` per world unit.
    pub fog: Option<(Vec3, f32)>,
    /// The light, when not the scene's default.
    pub light: Option<DirectionalLight>,
    /// A lamp as the key light (it casts the shadows; the directional light then shines
    /// unshadowed).
    pub key_lamp: Option<SpotLight>,
}

impl Stage {
    /// Shadows fall within one subject size of the subject, sideways, and half a size above
    /// (room for a raised tail or head).
    pub const SHADOW_MARGIN: f32 = 1.0;

    /// A stage around `subject`: shadows on, no fog, the default light.
    pub fn around(subject: Aabb) -> Stage {
        Stage {
            subject,
            size: subject.diagonal().max(1e-6),
            shadow_margin: Self::SHADOW_MARGIN,
            shadows: true,
            fog: None,
            light: None,
            key_lamp: None,
        }
    }

    /// Measures margins and fog by `size` instead of the bounds' diagonal (a character whose
    /// posed bounds change frame to frame keeps one size).
    pub fn size(self, size: f32) -> Stage {
        Stage {
            size: size.max(1e-6),
            ..self
        }
    }

    /// A wider (or narrower) shadow margin, in sizes: a street whose props should cast too.
    pub fn shadow_margin(self, margin: f32) -> Stage {
        Stage {
            shadow_margin: margin.max(0.0),
            ..self
        }
    }

    /// Shadows on or off.
    pub fn shadows(self, on: bool) -> Stage {
        Stage {
            shadows: on,
            ..self
        }
    }

    /// Fog of `color` with density `amount / size` (no fog when `amount` is 0).
    pub fn fog(self, color: Vec3, amount: f32) -> Stage {
        Stage {
            fog: (amount > 0.0).then_some((color, amount)),
            ..self
        }
    }

    /// The light.
    pub fn light(self, light: DirectionalLight) -> Stage {
        Stage {
            light: Some(light),
            ..self
        }
    }

    /// A lamp as the key light, which casts the shadows (a perspective map around
    /// [`Stage::shadow_bounds`]) in place of the directional light.
    pub fn key_lamp(self, lamp: SpotLight) -> Stage {
        Stage {
            key_lamp: Some(lamp),
            ..self
        }
    }

    /// Where a ground plane goes: centred under the subject, at its lowest point.
    pub fn ground_transform(&self) -> Mat4 {
        let c = self.subject.center();
        Mat4::from_translation(Vec3::new(c.x, self.subject.min.y, c.z))
    }

    /// The box the shadow map covers: the subject, [`Stage::shadow_margin`] sizes around it
    /// sideways and half a size above.
    pub fn shadow_bounds(&self) -> Aabb {
        let side = Vec3::new(1.0, 0.0, 1.0) * self.size * self.shadow_margin;
        Aabb {
            min: self.subject.min - side,
            max: self.subject.max + side + Vec3::Y * self.size * 0.5,
        }
    }

    /// Sets `scene`'s shadows, fog and light.
    pub fn apply(&self, scene: &mut FrameScene<'_>) {
        scene.shadows = self.shadows.then(|| self.shadow_bounds());
        scene.fog = match self.fog {
            Some((color, amount)) => color.extend(amount / self.size),
            None => glam::Vec4::ZERO,
        };
        if let Some(l) = self.light {
            scene.light = l;
        }
        if let Some(l) = self.key_lamp {
            scene.key_lamp = Some(l);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Aabb {
        Aabb {
            min: Vec3::new(-1.0, 2.0, -1.0),
            max: Vec3::new(1.0, 4.0, 1.0),
        }
    }

    #[test]
    fn the_ground_is_under_the_lowest_point_and_shadows_surround_the_subject() {
        let s = Stage::around(unit());
        assert_eq!(
            s.ground_transform().w_axis.truncate(),
            Vec3::new(0.0, 2.0, 0.0)
        );
        let b = s.shadow_bounds();
        let d = unit().diagonal();
        assert!((b.min.x - (-1.0 - d)).abs() < 1e-5 && (b.max.z - (1.0 + d)).abs() < 1e-5);
        assert_eq!(b.min.y, 2.0, "nothing below the ground casts");
        assert!(b.max.y > 4.0);
    }

    #[test]
    fn fog_scales_with_the_subject_and_zero_means_none() {
        let c = Vec3::new(0.1, 0.2, 0.3);
        let small = Stage::around(unit()).fog(c, 0.5);
        let big = Stage::around(unit()).size(10.0).fog(c, 0.5);
        let mut scene = FrameScene::new(pelage_core::camera::Camera::look_at(Vec3::Z, Vec3::ZERO));
        small.apply(&mut scene);
        let d_small = scene.fog.w;
        big.apply(&mut scene);
        assert!((d_small / scene.fog.w - 10.0 / unit().diagonal()).abs() < 1e-4);
        Stage::around(unit()).fog(c, 0.0).apply(&mut scene);
        assert_eq!(scene.fog, glam::Vec4::ZERO);
        Stage::around(unit()).shadows(false).apply(&mut scene);
        assert_eq!(scene.shadows, None);
    }
}
