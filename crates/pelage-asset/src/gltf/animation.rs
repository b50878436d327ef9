//! glTF animations (glTF 2.0 §3.11) to [`Clip`]s: one [`Channel`] per TRS channel. Morph
//! target weight channels are dropped with a warning (pelage has no morph targets).

use glam::{Quat, Vec3};
use gltf::accessor::Dimensions;
use gltf::animation::{Interpolation as GInterp, Property};
use pelage_core::animation::{Channel, Clip, Interpolation, Sampler, Values};

use super::accessor::read_f32;
use super::{Context, Problem};

pub(super) fn convert(cx: &Context, warnings: &mut Vec<String>) -> Result<Vec<Clip>, Problem> {
    let b = cx.buffers;
    let mut clips = Vec::new();
    for anim in cx.doc.animations() {
        let mut channels = Vec::new();
        for ch in anim.channels() {
            let place = |what: &str| {
                format!(
                    "animation {} channel {}{}{what}",
                    anim.index(),
                    ch.index(),
                    if what.is_empty() { "" } else { " " }
                )
            };
            let target = ch.target();
            let s = ch.sampler();
            let interpolation = match s.interpolation() {
                GInterp::Step => Interpolation::Step,
                GInterp::Linear => Interpolation::Linear,
                GInterp::CubicSpline => Interpolation::CubicSpline,
            };
            let times: Vec<f32> = read_f32::<1>(&s.input(), b, &[Dimensions::Scalar], 0.0)
                .map_err(Context::accessor_err(place("input")))?
                .into_iter()
                .map(|[t]| t)
                .collect();
            let out = s.output();
            let v3 = || -> Result<Vec<Vec3>, Problem> {
                Ok(read_f32::<3>(&out, b, &[Dimensions::Vec3], 0.0)
                    .map_err(Context::accessor_err(place("output")))?
                    .into_iter()
                    .map(Vec3::from)
                    .collect())
            };
            let values = match target.property() {
                Property::Translation => Values::Translation(v3()?),
                Property::Scale => Values::Scale(v3()?),
                Property::Rotation => Values::Rotation(
                    read_f32::<4>(&out, b, &[Dimensions::Vec4], 0.0)
                        .map_err(Context::accessor_err(place("output")))?
                        .into_iter()
                        .map(Quat::from_array)
                        .collect(),
                ),
                Property::MorphTargetWeights => {
                    warnings.push(format!(
                        "{}: morph target weights are not supported; channel dropped",
                        place("")
                    ));
                    continue;
                }
            };
            let sampler =
                Sampler::new(times, values, interpolation).map_err(|e| Problem::Invalid {
                    place: place(&format!("sampler {}", s.index())),
                    reason: e.to_string(),
                })?;
            channels.push(Channel {
                node: target.node().index(),
                sampler,
            });
        }
        clips.push(Clip {
            name: anim.name().map(str::to_owned),
            channels,
        });
    }
    Ok(clips)
}
