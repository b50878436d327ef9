//! Hair lighting as plain functions: the CPU mirrors of `kajiya_kay` (Kajiya & Kay 1989) and
//! `marschner` (Marschner et al. 2003, azimuthal fits of Karis 2016) in pelage-render's
//! `shaders/fur_common.wgsl`, kept here so their conventions are pinned by unit tests.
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

/// The three lobes of the two-lobe hair model (plus transmission) before colours, for unit
/// tangent `t` and unit `l`, `v` pointing away from the hair; `shift` and `width` are the
/// primary highlight's longitudinal shift and width in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HairLobes {
    /// Reflection off the surface (R): the primary, white highlight.
    pub r: f32,
    /// Transmission through the hair (TT): the rim of backlit fur.
    pub tt: f32,
    /// Transmission, internal reflection, transmission (TRT): the secondary, coloured highlight.
    pub trt: f32,
}

/// The longitudinal lobe: a Gaussian of width `b`, normalised over theta_v (theta_h moves half
/// as fast as theta_v, hence the 1/2) so that no lobe scatters more than arrives.
fn gauss(b: f32, x: f32) -> f32 {
    0.5 * (-0.5 * x * x / (b * b)).exp() / (b * (2.0 * std::f32::consts::PI).sqrt())
}

fn fresnel(cos_t: f32) -> f32 {
    let f0 = 0.046;
    f0 + (1.0 - f0) * (1.0 - cos_t.clamp(0.0, 1.0)).powi(5)
}

/// Marschner et al. 2003's R, TT and TRT lobes: longitudinal Gaussians in sin(theta_h), theta_h
/// the half angle (theta from the plane normal to `t`, positive toward the tip), whose sine is
/// (sin theta_l + sin theta_v) / (2 cos theta_d), so no inverse trigonometry is needed; R is
/// centred on sin(shift) and `width` wide, TT on sin(-shift/2) and width/2, TRT on
/// sin(-3 shift/2) and 2 width. Azimuthal terms from Karis 2016 (R: cos(phi/2)/4 with Fresnel,
/// TT: exp(-3.65 cos phi - 3.98), TRT: exp(17 cos phi - 16.78)).
pub fn marschner(t: Vec3, l: Vec3, v: Vec3, shift: f32, width: f32) -> HairLobes {
    let sin_l = t.dot(l).clamp(-1.0, 1.0);
    let sin_v = t.dot(v).clamp(-1.0, 1.0);
    let cos_l = (1.0 - sin_l * sin_l).max(0.0).sqrt();
    let cos_v = (1.0 - sin_v * sin_v).max(0.0).sqrt();
    let cos_diff = cos_v * cos_l + sin_v * sin_l;
    let cos_d = (0.5 + 0.5 * cos_diff).max(0.0).sqrt().max(1e-3);
    let sin_h = ((sin_l + sin_v) / (2.0 * cos_d)).clamp(-1.0, 1.0);
    let lp = l - sin_l * t;
    let vp = v - sin_v * t;
    let cos_phi = lp.dot(vp) / (lp.length_squared() * vp.length_squared()).max(1e-8).sqrt();
    let cos_half_phi = (0.5 + 0.5 * cos_phi).clamp(0.0, 1.0).sqrt();
    let r = gauss(width, sin_h - shift.sin())
        * 0.25
        * cos_half_phi
        * fresnel((0.5 + 0.5 * l.dot(v)).clamp(0.0, 1.0).sqrt());
    let f = fresnel(cos_d * 0.5);
    let tt = gauss(width * 0.5, sin_h - (-0.5 * shift).sin())
        * (-3.65 * cos_phi - 3.98).exp()
        * (1.0 - f)
        * (1.0 - f);
    let trt = gauss(width * 2.0, sin_h - (-1.5 * shift).sin())
        * (17.0 * cos_phi - 16.78).exp()
        * (1.0 - f)
        * (1.0 - f)
        * f;
    HairLobes { r, tt, trt }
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

    /// theta_h of the strongest lobe value `f` along a sweep of view directions in the plane of
    /// `t` and `l`, for a light at theta_l = 20 degrees.
    fn peak_theta_h(f: impl Fn(HairLobes) -> f32, back: bool) -> f32 {
        let t = Vec3::Z;
        let theta_l = 20f32.to_radians();
        let l = Vec3::new(theta_l.cos(), 0.0, theta_l.sin());
        let mut best = (f32::MIN, 0.0);
        for i in 0..=3600 {
            let theta_v = (i as f32 / 3600.0 * 180.0 - 90.0).to_radians();
            // Same side as the light (back-scattering) or the far side (forward).
            let x = if back { theta_v.cos() } else { -theta_v.cos() };
            let v = Vec3::new(x, 0.0, theta_v.sin());
            let value = f(marschner(t, l, v, (-7f32).to_radians(), 8f32.to_radians()));
            if value > best.0 {
                best = (value, 0.5 * (theta_l + theta_v));
            }
        }
        best.1.to_degrees()
    }

    #[test]
    fn the_primary_highlight_sits_toward_the_root_and_the_secondary_toward_the_tip() {
        // theta positive toward the tip: R at the shift (-7), TRT at -1.5 x shift (+10.5).
        let r = peak_theta_h(|h| h.r, true);
        let trt = peak_theta_h(|h| h.trt, true);
        assert!((r + 7.0).abs() < 1.0, "R peaks at theta_h {r}");
        assert!((trt - 10.5).abs() < 1.5, "TRT peaks at theta_h {trt}");
        // Kajiya-Kay's single highlight sits on the mirror cone, theta_h = 0.
    }

    #[test]
    fn transmission_is_strong_only_with_the_light_behind_the_hair() {
        let t = Vec3::X;
        let l = Vec3::new(0.0, 0.3, 1.0).normalize();
        let behind = marschner(t, l, -l, -0.12, 0.14);
        let front = marschner(t, l, Vec3::new(0.0, 0.3, 1.0).normalize(), -0.12, 0.14);
        assert!(behind.tt > 0.5, "{behind:?}");
        assert!(front.tt < behind.tt * 0.01, "{front:?} vs {behind:?}");
        // And the reflection lobes are the other way round.
        assert!(front.r > behind.r && front.trt > behind.trt);
    }

    #[test]
    fn no_light_direction_scatters_more_energy_than_arrives() {
        // White hair, no absorption: the lobes integrated over every view direction stay below
        // 1, for lights from the root to the tip and whatever the highlight's width.
        let t = Vec3::Z;
        for width_deg in [3.0f32, 8.0, 20.0] {
            for theta_l_deg in [-80.0f32, -40.0, 0.0, 40.0, 80.0] {
                let th = theta_l_deg.to_radians();
                let l = Vec3::new(th.cos(), 0.0, th.sin());
                let (n_theta, n_phi) = (720, 360);
                let mut total = 0.0f64;
                for i in 0..n_theta {
                    let theta = ((i as f32 + 0.5) / n_theta as f32 - 0.5) * std::f32::consts::PI;
                    for j in 0..n_phi {
                        let phi = (j as f32 + 0.5) / n_phi as f32 * std::f32::consts::TAU;
                        let v = Vec3::new(
                            theta.cos() * phi.cos(),
                            theta.cos() * phi.sin(),
                            theta.sin(),
                        );
                        let h = marschner(t, l, v, (-7f32).to_radians(), width_deg.to_radians());
                        // d omega = cos theta d theta d phi, times the cos theta_v of the
                        // scattering integral (Marschner et al. 2003, eq. 1).
                        let w = theta.cos() * theta.cos() * std::f32::consts::PI / n_theta as f32
                            * std::f32::consts::TAU
                            / n_phi as f32;
                        total += ((h.r + h.tt + h.trt) * w) as f64;
                    }
                }
                assert!(
                    total < 1.0,
                    "width {width_deg}, theta_l {theta_l_deg}: {total}"
                );
                if theta_l_deg == 0.0 {
                    // Lit square on, most of the light is scattered (little is absorbed).
                    assert!(total > 0.3, "width {width_deg}: {total}");
                }
            }
        }
    }
}
