//! glTF animations (glTF 2.0 §3.11) to [`Clip`]s: one [`Channel`] per TRS channel. Morph
//! target weight channels are dropped with a warning (pelage has no morph targets).

use glam::{Quat, Vec3};
use gltf::json::accessor::Type as Dimensions;
use gltf::json::animation::{Interpolation as GInterp, Property};
use gltf::json::validation::Checked;
use pelage_core::animation::{Channel, Clip, Interpolation, Sampler, Values};

use super::accessor::read_f32;
use super::{Context, Log, Problem};

pub(super) fn convert(cx: &Context, log: &mut Log) -> Result<Vec<Clip>, Problem> {
    let mut clips = Vec::with_capacity(cx.root.animations.len());
    for (ai, anim) in cx.root.animations.iter().enumerate() {
        let mut channels = Vec::with_capacity(anim.channels.len());
        for (ci, ch) in anim.channels.iter().enumerate() {
            let place = |what: &str| {
                format!(
                    "animation {ai} channel {ci}{}{what}",
                    if what.is_empty() { "" } else { " " }
                )
            };
            let si = ch.sampler.value();
            let s = super::get(&anim.samplers, ch.sampler, || place("sampler"), "sampler")?;
            let interpolation = match s.interpolation {
                Checked::Valid(GInterp::Step) => Interpolation::Step,
                Checked::Valid(GInterp::Linear) => Interpolation::Linear,
                Checked::Valid(GInterp::CubicSpline) => Interpolation::CubicSpline,
                Checked::Invalid => {
                    return Err(Problem::Invalid {
                        place: place(&format!("sampler {si}")),
                        reason: "not a valid interpolation".into(),
                    });
                }
            };
            let property = match ch.target.path {
                Checked::Valid(p) => p,
                Checked::Invalid => {
                    log.warn(format!(
                        "{}: unknown target path; channel ignored",
                        place("")
                    ));
                    continue;
                }
            };
            if property == Property::MorphTargetWeights {
                log.warn(format!(
                    "{}: morph target weights are not supported; channel dropped",
                    place("")
                ));
                continue;
            }
            let times: Vec<f32> = read_f32::<1>(
                cx,
                s.input.value(),
                &place("input"),
                &[Dimensions::Scalar],
                0.0,
            )?
            .into_iter()
            .map(|[t]| t)
            .collect();
            let out = s.output.value();
            let output = place("output");
            let v3 = || -> Result<Vec<Vec3>, Problem> {
                Ok(read_f32::<3>(cx, out, &output, &[Dimensions::Vec3], 0.0)?
                    .into_iter()
                    .map(Vec3::from)
                    .collect())
            };
            let values = match property {
                Property::Translation => Values::Translation(v3()?),
                Property::Scale => Values::Scale(v3()?),
                // Rotations may be normalized integers (§3.11, KHR_mesh_quantization); the
                // accessor read decodes them.
                _ => Values::Rotation(
                    read_f32::<4>(cx, out, &output, &[Dimensions::Vec4], 0.0)?
                        .into_iter()
                        .map(Quat::from_array)
                        .collect(),
                ),
            };
            let sampler =
                Sampler::new(times, values, interpolation).map_err(|e| Problem::Invalid {
                    place: place(&format!("sampler {si}")),
                    reason: e.to_string(),
                })?;
            channels.push(Channel {
                node: ch.target.node.value(),
                sampler,
            });
        }
        clips.push(Clip {
            name: anim.name.clone(),
            channels,
        });
    }
    Ok(clips)
}
