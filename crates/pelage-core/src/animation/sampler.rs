//! Animation samplers: key times, key values and the interpolation between them.
//!
//! glTF 2.0 §3.11 and Appendix C (Interpolation), symbols as there: keys t_k with values v_k;
//! for t_k <= t < t_{k+1}, t_d = t_{k+1} - t_k and s = (t - t_k) / t_d.
//! - STEP: v_k.
//! - LINEAR: (1 - s) v_k + s v_{k+1}; rotations use slerp along the shorter arc, normalised.
//! - CUBICSPLINE: each key stores (in-tangent a_k, value v_k, out-tangent b_k); the Hermite
//!   spline with p0 = v_k, m0 = t_d b_k, p1 = v_{k+1}, m1 = t_d a_{k+1}:
//!   (2s^3 - 3s^2 + 1) p0 + (s^3 - 2s^2 + s) m0 + (-2s^3 + 3s^2) p1 + (s^3 - s^2) m1;
//!   rotations are normalised afterwards.
//!
//! Before the first key the first value holds, after the last the last value holds.

use glam::{Quat, Vec3, Vec4};

use crate::animation::Property;
use crate::transform::normalize_quat;

/// How values between keys are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// The value of the last key at or before the time.
    Step,
    /// Linear interpolation between neighbouring keys (slerp for rotations).
    Linear,
    /// Cubic Hermite spline with per-key in- and out-tangents.
    CubicSpline,
}

/// Key values of one TRS property. For [`Interpolation::CubicSpline`] there are three per key:
/// in-tangent, value, out-tangent.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Translations.
    Translation(Vec<Vec3>),
    /// Rotations as quaternions.
    Rotation(Vec<Quat>),
    /// Scales.
    Scale(Vec<Vec3>),
}

impl Values {
    /// Number of stored values (three per key for cubic splines).
    pub fn len(&self) -> usize {
        match self {
            Values::Translation(v) | Values::Scale(v) => v.len(),
            Values::Rotation(v) => v.len(),
        }
    }

    /// True when there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The TRS property these values animate.
    pub fn property(&self) -> Property {
        match self {
            Values::Translation(_) => Property::Translation,
            Values::Rotation(_) => Property::Rotation,
            Values::Scale(_) => Property::Scale,
        }
    }
}

/// Why keys cannot form a sampler.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum SamplerError {
    /// No key times.
    #[error("a sampler needs at least one key")]
    NoKeys,
    /// The value count does not match the key count.
    #[error("{values} key values for {times} key times (expected {expected})")]
    ValueCount {
        /// Number of key times.
        times: usize,
        /// Number of key values.
        values: usize,
        /// Values needed: one per key, three for cubic splines.
        expected: usize,
    },
    /// A key time is not finite or not after the previous one.
    #[error("key time {index} ({time}) is not finite or not greater than the previous one")]
    Times {
        /// The key.
        index: usize,
        /// Its time, seconds.
        time: f32,
    },
    /// A key value has a NaN or infinite component.
    #[error("key value {index} is not finite")]
    NonFinite {
        /// The value's index.
        index: usize,
    },
}

/// Keys of one animated property.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    /// Strictly increasing, finite, in seconds.
    pub times: Vec<f32>,
    /// Key values, one per time (three for [`Interpolation::CubicSpline`]).
    pub values: Values,
    /// How values between keys are found.
    pub interpolation: Interpolation,
}

impl Sampler {
    /// Checks the key counts (one value per key, three for cubic splines), that times are
    /// finite and strictly increasing (glTF 2.0 §3.11) and that values are finite.
    pub fn new(
        times: Vec<f32>,
        values: Values,
        interpolation: Interpolation,
    ) -> Result<Sampler, SamplerError> {
        if times.is_empty() {
            return Err(SamplerError::NoKeys);
        }
        let per_key = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let expected = times.len() * per_key;
        if values.len() != expected {
            return Err(SamplerError::ValueCount {
                times: times.len(),
                values: values.len(),
                expected,
            });
        }
        for (index, &time) in times.iter().enumerate() {
            if !time.is_finite() || (index > 0 && time <= times[index - 1]) {
                return Err(SamplerError::Times { index, time });
            }
        }
        let bad = match &values {
            Values::Translation(v) | Values::Scale(v) => v.iter().position(|x| !x.is_finite()),
            Values::Rotation(v) => v.iter().position(|x| !x.is_finite()),
        };
        if let Some(index) = bad {
            return Err(SamplerError::NonFinite { index });
        }
        Ok(Sampler {
            times,
            values,
            interpolation,
        })
    }

    /// Where `time` falls: `Key(k)` to use key k as is, or `Between(k, s)` for t_k <= t < t_{k+1}.
    fn locate(&self, time: f32) -> Locus {
        let n = self.times.len();
        if n == 1 || time.is_nan() || time <= self.times[0] {
            return Locus::Key(0);
        }
        if time >= self.times[n - 1] {
            return Locus::Key(n - 1);
        }
        // First index with t_i > time, minus one: t_k <= time < t_{k+1}.
        let k = self.times.partition_point(|&t| t <= time) - 1;
        let td = self.times[k + 1] - self.times[k];
        Locus::Between(k, td, (time - self.times[k]) / td)
    }

    /// Samples a translation or scale sampler at `time`.
    ///
    /// # Panics
    /// If this is a rotation sampler.
    pub fn sample_vec3(&self, time: f32) -> Vec3 {
        let v = match &self.values {
            Values::Translation(v) | Values::Scale(v) => v,
            Values::Rotation(_) => panic!("sample_vec3 on a rotation sampler"),
        };
        let cubic = self.interpolation == Interpolation::CubicSpline;
        let value = |k: usize| if cubic { v[3 * k + 1] } else { v[k] };
        match self.locate(time) {
            Locus::Key(k) => value(k),
            Locus::Between(k, td, s) => match self.interpolation {
                Interpolation::Step => v[k],
                Interpolation::Linear => v[k].lerp(v[k + 1], s),
                Interpolation::CubicSpline => {
                    let [h00, h10, h01, h11] = hermite(s);
                    let (p0, m0) = (v[3 * k + 1], v[3 * k + 2] * td);
                    let (p1, m1) = (v[3 * (k + 1) + 1], v[3 * (k + 1)] * td);
                    p0 * h00 + m0 * h10 + p1 * h01 + m1 * h11
                }
            },
        }
    }

    /// Samples a rotation sampler at `time`; the result is a unit quaternion.
    ///
    /// # Panics
    /// If this is not a rotation sampler.
    pub fn sample_quat(&self, time: f32) -> Quat {
        let Values::Rotation(v) = &self.values else {
            panic!("sample_quat on a translation/scale sampler")
        };
        let cubic = self.interpolation == Interpolation::CubicSpline;
        let value = |k: usize| if cubic { v[3 * k + 1] } else { v[k] };
        match self.locate(time) {
            Locus::Key(k) => normalize_quat(value(k)),
            Locus::Between(k, td, s) => match self.interpolation {
                Interpolation::Step => normalize_quat(v[k]),
                Interpolation::Linear => slerp(v[k], v[k + 1], s),
                Interpolation::CubicSpline => {
                    let [h00, h10, h01, h11] = hermite(s);
                    let q = |i: usize| Vec4::from(v[i]);
                    let (p0, m0) = (q(3 * k + 1), q(3 * k + 2) * td);
                    let (p1, m1) = (q(3 * (k + 1) + 1), q(3 * (k + 1)) * td);
                    normalize_quat(Quat::from_vec4(p0 * h00 + m0 * h10 + p1 * h01 + m1 * h11))
                }
            },
        }
    }
}

enum Locus {
    Key(usize),
    /// k, t_d, s
    Between(usize, f32, f32),
}

/// Hermite basis [h00, h10, h01, h11] at s (glTF 2.0 Appendix C).
fn hermite(s: f32) -> [f32; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    ]
}

/// Spherical linear interpolation from `a` to `b` along the shorter arc (glTF 2.0 Appendix C,
/// "Quaternion slerp"): both ends are normalised first, `b` is negated when `a . b < 0`, nearly
/// parallel ends fall back to a normalised lerp; the result is normalised.
pub fn slerp(a: Quat, b: Quat, s: f32) -> Quat {
    let a = Vec4::from(normalize_quat(a));
    let mut b = Vec4::from(normalize_quat(b));
    let mut d = a.dot(b);
    if d < 0.0 {
        b = -b;
        d = -d;
    }
    if d > 0.9995 {
        return normalize_quat(Quat::from_vec4(a.lerp(b, s)));
    }
    let theta0 = d.min(1.0).acos();
    let theta = theta0 * s;
    let (sin_t, sin_t0) = (theta.sin(), theta0.sin());
    let sa = theta.cos() - d * sin_t / sin_t0;
    let sb = sin_t / sin_t0;
    normalize_quat(Quat::from_vec4(a * sa + b * sb))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn near(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    fn lin(interp: Interpolation) -> Sampler {
        let v = vec![
            Vec3::ZERO,
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
        ];
        Sampler::new(vec![1.0, 2.0, 4.0], Values::Translation(v), interp).unwrap()
    }

    #[test]
    fn step_holds_the_previous_key() {
        let s = lin(Interpolation::Step);
        assert_eq!(s.sample_vec3(1.99), Vec3::ZERO);
        assert_eq!(s.sample_vec3(2.0), Vec3::X);
        assert_eq!(s.sample_vec3(3.9), Vec3::X);
        assert_eq!(s.sample_vec3(4.0), Vec3::new(1.0, 2.0, 0.0));
    }

    #[test]
    fn linear_interpolates_and_clamps() {
        let s = lin(Interpolation::Linear);
        assert!(near(s.sample_vec3(1.5), Vec3::new(0.5, 0.0, 0.0)));
        assert!(near(s.sample_vec3(3.0), Vec3::new(1.0, 1.0, 0.0)));
        assert_eq!(s.sample_vec3(-10.0), Vec3::ZERO);
        assert_eq!(s.sample_vec3(0.999), Vec3::ZERO);
        assert_eq!(s.sample_vec3(100.0), Vec3::new(1.0, 2.0, 0.0));
        assert_eq!(s.sample_vec3(f32::NAN), Vec3::ZERO);
    }

    #[test]
    fn cubic_spline_scales_tangents_by_the_key_interval() {
        // Keys at t=0 and t=2; values 0 and 1 (x); out-tangent of key 0 = 1, in-tangent of
        // key 1 = 0. With t_d = 2 at s = 0.5: h00=0.5, h10=0.125, h01=0.5, h11=-0.125, so
        // x = 0.5*0 + 0.125*(2*1) + 0.5*1 + (-0.125)*(2*0) = 0.75.
        let v = vec![
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::X, // key 0: in, value, out
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(9.0, 9.0, 9.0), // key 1: in, value, out (out unused)
        ];
        let s = Sampler::new(
            vec![0.0, 2.0],
            Values::Translation(v),
            Interpolation::CubicSpline,
        )
        .unwrap();
        assert!(
            near(s.sample_vec3(1.0), Vec3::new(0.75, 0.0, 0.0)),
            "{}",
            s.sample_vec3(1.0)
        );
        assert_eq!(s.sample_vec3(-1.0), Vec3::ZERO);
        assert_eq!(s.sample_vec3(2.0), Vec3::X);
        assert_eq!(s.sample_vec3(5.0), Vec3::X);
        // s = 0.25: h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = -0.046875
        let x = 0.140625 * 2.0 + 0.15625;
        assert!(near(s.sample_vec3(0.5), Vec3::new(x, 0.0, 0.0)));
    }

    #[test]
    fn cubic_spline_rotation_is_normalised() {
        let z = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
        let a = Quat::IDENTITY;
        let b = Quat::from_rotation_y(1.0);
        let s = Sampler::new(
            vec![0.0, 1.0],
            Values::Rotation(vec![z, a, z, z, b, z]),
            Interpolation::CubicSpline,
        )
        .unwrap();
        let q = s.sample_quat(0.5);
        assert!((q.length() - 1.0).abs() < 1e-6);
        // Zero tangents: the Hermite blend is 0.5 a + 0.5 b, normalised = slerp halfway.
        assert!(q.abs_diff_eq(Quat::from_rotation_y(0.5), 1e-5), "{q}");
    }

    #[test]
    fn slerp_takes_the_short_way_and_normalises() {
        let a = Quat::from_rotation_z(0.0);
        let b = -Quat::from_rotation_z(1.0); // same rotation as +, on the far hemisphere
        let q = slerp(a, b, 0.5);
        let expect = Quat::from_rotation_z(0.5);
        assert!(
            q.abs_diff_eq(expect, 1e-5) || q.abs_diff_eq(-expect, 1e-5),
            "{q}"
        );
        assert!((q.length() - 1.0).abs() < 1e-6);
        // Non-unit ends (as in SimpleSkin) still give a unit result on the same arc.
        let q = slerp(a * 1.01, Quat::from_rotation_z(1.0) * 0.99, 0.25);
        assert!((q.length() - 1.0).abs() < 1e-6);
        assert!(q.abs_diff_eq(Quat::from_rotation_z(0.25), 1e-5), "{q}");
        // Nearly parallel ends take the lerp path.
        let q = slerp(a, Quat::from_rotation_z(1e-4), 0.5);
        assert!(q.abs_diff_eq(Quat::from_rotation_z(5e-5), 1e-6));
    }

    #[test]
    fn linear_rotation_sampler_uses_slerp() {
        let v = vec![Quat::IDENTITY, Quat::from_rotation_x(2.0)];
        let s = Sampler::new(vec![0.0, 1.0], Values::Rotation(v), Interpolation::Linear).unwrap();
        assert!(
            s.sample_quat(0.75)
                .abs_diff_eq(Quat::from_rotation_x(1.5), 1e-5)
        );
    }

    #[test]
    fn bad_keys_are_rejected() {
        let t = |times: Vec<f32>, n: usize, i| {
            Sampler::new(times, Values::Scale(vec![Vec3::ONE; n]), i)
        };
        assert_eq!(
            t(vec![], 0, Interpolation::Linear),
            Err(SamplerError::NoKeys)
        );
        assert!(matches!(
            t(vec![0.0, 1.0], 2, Interpolation::CubicSpline),
            Err(SamplerError::ValueCount { .. })
        ));
        assert!(matches!(
            t(vec![0.0, 0.0], 2, Interpolation::Linear),
            Err(SamplerError::Times { index: 1, .. })
        ));
        assert!(matches!(
            t(vec![0.0, f32::NAN], 2, Interpolation::Linear),
            Err(SamplerError::Times { .. })
        ));
        let nan = Sampler::new(
            vec![0.0],
            Values::Scale(vec![Vec3::NAN]),
            Interpolation::Step,
        );
        assert_eq!(nan, Err(SamplerError::NonFinite { index: 0 }));
    }
}
