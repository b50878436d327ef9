//! Kajiya-Kay hair lighting (Kajiya & Kay 1989) as plain functions: the CPU mirror of
//! `kajiya_kay` in pelage-render's `shaders/fur_common.wgsl`, kept here so the sign convention is
//! pinned by a unit test.
//!
//! Symbols: T unit hair tangent (root to tip), L unit vector toward the light, V unit vector
//! toward the eye; both L and V point away from the surface. Then
//!   diffuse  = sin(T, L) = sqrt(1 - (T.L)^2)
//!   specular = max(0, sin(T,L) sin(T,V) - (T.L)(T.V))^p = max(0, cos(theta_L + theta_V))^p
//! where theta are the angles from the normal plane of T. The highlight is greatest when V lies
//! on the mirror cone of L, i.e. T.V = -T.L (V is L mirrored across the plane normal to T).
//! Codes that write "+ (T.L)(T.V)" are right only when L is the incident direction.

use glam::Vec3;

/// Diffuse and specular Kajiya-Kay terms (before colours and coefficients).
pub fn kajiya_kay(t: Vec3, l: Vec3, v: Vec3, exponent: f32) -> (f32, f32) {
    let tl = t.dot(l);
    let tv = t.dot(v);
    let sin_tl = (1.0 - tl * tl).max(0.0).sqrt();
    let sin_tv = (1.0 - tv * tv).max(0.0).sqrt();
    let diffuse = sin_tl;
    let specular = (sin_tl * sin_tv - tl * tv).max(0.0).powf(exponent);
    (diffuse, specular)
}

/// Default coefficients, from NVIDIA's 2007 DirectX 10 fur sample.
pub const KA: f32 = 0.3;
/// Default diffuse coefficient.
pub const KD: f32 = 0.7;
/// Default specular coefficient.
pub const KS: f32 = 0.2;
/// Default specular exponent.
pub const EXPONENT: f32 = 20.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// Reflects `l` across the plane normal to `t`.
    fn mirror(l: Vec3, t: Vec3) -> Vec3 {
        l - 2.0 * l.dot(t) * t
    }

    #[test]
    fn the_highlight_peaks_when_v_mirrors_l_across_the_plane_normal_to_t() {
        let t = Vec3::new(0.3, 0.2, 0.93).normalize();
        let l = Vec3::new(-0.5, 0.4, 0.6).normalize();
        let v_peak = mirror(l, t);
        let (_, peak) = kajiya_kay(t, l, v_peak, EXPONENT);
        assert!((peak - 1.0).abs() < 1e-5, "peak {peak}");
        // Every other view direction on a sphere of samples gives less.
        let mut best = (0.0f32, Vec3::ZERO);
        for i in 0..64 {
            for j in 0..32 {
                let phi = i as f32 / 64.0 * std::f32::consts::TAU;
                let theta = (j as f32 + 0.5) / 32.0 * std::f32::consts::PI;
                let v = Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                );
                let (_, s) = kajiya_kay(t, l, v, EXPONENT);
                assert!(s <= peak + 1e-5);
                if s > best.0 {
                    best = (s, v);
                }
            }
        }
        // The best sampled direction lies on the mirror cone: T.V = -T.L.
        assert!((best.1.dot(t) + l.dot(t)).abs() < 0.1, "{best:?}");
    }

    #[test]
    fn the_wrong_sign_would_peak_elsewhere() {
        // With V = L (looking from the light), the correct form is not at its peak unless
        // T.L = 0; the "+" form would be (sin^2 + cos^2) = 1 there.
        let t = Vec3::new(0.0, 0.6, 0.8);
        let l = Vec3::new(0.0, 0.8, 0.6).normalize();
        let (_, s) = kajiya_kay(t, l, l, EXPONENT);
        assert!(s < 0.5, "{s}");
    }

    #[test]
    fn diffuse_is_the_sine_between_tangent_and_light() {
        let (d, _) = kajiya_kay(Vec3::Z, Vec3::Z, Vec3::X, EXPONENT);
        assert!(d.abs() < 1e-6);
        let (d, _) = kajiya_kay(Vec3::Z, Vec3::X, Vec3::X, EXPONENT);
        assert!((d - 1.0).abs() < 1e-6);
    }
}
