//! Local transforms of scene nodes: translation, rotation, scale (TRS), or a plain matrix.
//!
//! glTF 2.0 §3.5.3 (Transformations): a node's local transform is either a 4x4 `matrix` or the
//! product T * R * S; nodes targeted by animation always use TRS. [`LocalTransform`] keeps
//! whichever the source gave, so that a non-decomposable matrix (shear) survives unchanged, and
//! decomposes only when an animation channel writes one TRS component into it.
//! Pure math on glam types: no file format, no GPU.

use glam::{Mat4, Quat, Vec3};

/// A TRS transform; as a matrix it is `T * R * S` (scale first, then rotate, then translate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Translation.
    pub translation: Vec3,
    /// Unit quaternion (normalised by [`Transform::to_matrix`] before use).
    pub rotation: Quat,
    /// Scale along each local axis.
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    /// No translation, no rotation, unit scale.
    pub const IDENTITY: Transform = Transform {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    /// A pure translation.
    pub fn from_translation(translation: Vec3) -> Transform {
        Transform {
            translation,
            ..Transform::IDENTITY
        }
    }

    /// `T * R * S` (glTF 2.0 §3.5.3). The rotation is normalised first: files such as
    /// SimpleSkin carry quaternions whose length is off by ~2e-4, which would otherwise add a
    /// small scale/shear.
    pub fn to_matrix(&self) -> Mat4 {
        let r = self.rotation.try_normalize_or_identity();
        Mat4::from_scale_rotation_translation(self.scale, r, self.translation)
    }

    /// Decomposes an affine matrix; shear and perspective are lost.
    pub fn from_matrix(m: &Mat4) -> Transform {
        let (scale, rotation, translation) = m.to_scale_rotation_translation();
        Transform {
            translation,
            rotation,
            scale,
        }
    }
}

/// Normalisation that tolerates the zero quaternion.
trait TryNormalizeQuat {
    fn try_normalize_or_identity(self) -> Quat;
}

impl TryNormalizeQuat for Quat {
    fn try_normalize_or_identity(self) -> Quat {
        let len = self.length();
        if len > 0.0 && len.is_finite() {
            self / len
        } else {
            Quat::IDENTITY
        }
    }
}

/// Normalises `q`, giving the identity for a zero or non-finite quaternion.
pub fn normalize_quat(q: Quat) -> Quat {
    q.try_normalize_or_identity()
}

/// A node's local transform as the source describes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalTransform {
    /// Translation, rotation and scale.
    Trs(Transform),
    /// A column-major matrix used as given (it may contain shear).
    Matrix(Mat4),
}

impl Default for LocalTransform {
    fn default() -> Self {
        LocalTransform::Trs(Transform::IDENTITY)
    }
}

impl LocalTransform {
    /// The local matrix (`T * R * S` for TRS).
    pub fn matrix(&self) -> Mat4 {
        match self {
            LocalTransform::Trs(t) => t.to_matrix(),
            LocalTransform::Matrix(m) => *m,
        }
    }

    /// The TRS form for writing one component, decomposing a matrix in place if needed
    /// (glTF forbids animating matrix nodes, so this only happens for malformed files).
    pub fn trs_mut(&mut self) -> &mut Transform {
        if let LocalTransform::Matrix(m) = *self {
            *self = LocalTransform::Trs(Transform::from_matrix(&m));
        }
        match self {
            LocalTransform::Trs(t) => t,
            LocalTransform::Matrix(_) => unreachable!("converted to TRS just above"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trs_applies_scale_then_rotation_then_translation() {
        let t = Transform {
            translation: Vec3::new(1.0, 2.0, 3.0),
            rotation: Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
            scale: Vec3::new(2.0, 1.0, 1.0),
        };
        let p = t.to_matrix().transform_point3(Vec3::X);
        // scale: (2,0,0); rotate 90 deg about z: (0,2,0); translate: (1,4,3)
        assert!((p - Vec3::new(1.0, 4.0, 3.0)).length() < 1e-6, "{p}");
    }

    #[test]
    fn non_unit_rotation_is_normalised() {
        let t = Transform {
            rotation: Quat::from_xyzw(0.0, 0.0, 0.0, 1.001),
            ..Transform::IDENTITY
        };
        assert!(t.to_matrix().abs_diff_eq(Mat4::IDENTITY, 1e-7));
        assert_eq!(
            normalize_quat(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)),
            Quat::IDENTITY
        );
    }

    #[test]
    fn matrix_node_decomposes_when_written() {
        let m = Mat4::from_translation(Vec3::new(0.0, 5.0, 0.0));
        let mut l = LocalTransform::Matrix(m);
        assert_eq!(l.matrix(), m);
        l.trs_mut().scale = Vec3::splat(2.0);
        let p = l.matrix().transform_point3(Vec3::X);
        assert!((p - Vec3::new(2.0, 5.0, 0.0)).length() < 1e-6);
    }
}
