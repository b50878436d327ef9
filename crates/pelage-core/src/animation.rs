//! Key-framed animation: clips of channels that drive node translation, rotation and scale,
//! and the [`Pose`] (one local transform per node) that sampling a clip produces.
//!
//! glTF 2.0 §3.11 (Animations): a channel targets one TRS property of one node and samples a
//! [`Sampler`] (key times, key values, interpolation). Sampling a clip at time t writes each
//! targeted property into the pose; untargeted properties keep their rest values. Times before
//! the first key clamp to the first key, times after the last clamp to the last. Clips are
//! format-neutral: the glTF importer and procedural code build the same types.

use crate::scene::Hierarchy;
use crate::transform::LocalTransform;

pub mod sampler;

pub use sampler::{Interpolation, Sampler, SamplerError, Values, slerp};

/// Which TRS component a channel drives; the [`Values`] variant must match.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Property {
    /// The node's translation.
    Translation,
    /// The node's rotation.
    Rotation,
    /// The node's scale.
    Scale,
}

/// One animated property of one node.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Index of the animated node in the hierarchy.
    pub node: usize,
    /// The keys of the animated property.
    pub sampler: Sampler,
}

impl Channel {
    /// The TRS property this channel drives.
    pub fn property(&self) -> Property {
        self.sampler.values.property()
    }
}

/// A named set of channels played together.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Clip {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// The animated properties.
    pub channels: Vec<Channel>,
}

/// A clip that does not fit its node hierarchy.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum ClipError {
    /// A channel targets a node past the last one.
    #[error("channel {channel} targets node {node}, but there are only {count} nodes")]
    NodeOutOfRange {
        /// Index of the channel in [`Clip::channels`].
        channel: usize,
        /// The node index it targets.
        node: usize,
        /// How many nodes there are.
        count: usize,
    },
}

impl Clip {
    /// The last key time over all channels (0 for an empty clip). Playback runs from 0 to this.
    pub fn duration(&self) -> f32 {
        self.channels
            .iter()
            .filter_map(|c| c.sampler.times.last().copied())
            .fold(0.0, f32::max)
    }

    /// Checks every channel's node against `node_count`.
    pub fn validate(&self, node_count: usize) -> Result<(), ClipError> {
        match self
            .channels
            .iter()
            .enumerate()
            .find(|(_, c)| c.node >= node_count)
        {
            Some((channel, c)) => Err(ClipError::NodeOutOfRange {
                channel,
                node: c.node,
                count: node_count,
            }),
            None => Ok(()),
        }
    }

    /// Samples every channel at `time` (seconds) into `pose`.
    ///
    /// # Panics
    /// If the clip does not [`validate`](Clip::validate) against the pose's node count.
    pub fn apply(&self, time: f32, pose: &mut Pose) {
        for c in &self.channels {
            let trs = pose.local[c.node].trs_mut();
            match &c.sampler.values {
                Values::Translation(_) => trs.translation = c.sampler.sample_vec3(time),
                Values::Scale(_) => trs.scale = c.sampler.sample_vec3(time),
                Values::Rotation(_) => trs.rotation = c.sampler.sample_quat(time),
            }
        }
    }
}

/// Local transforms of every node at one instant.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pose {
    /// One per node, indexed like [`Hierarchy::nodes`].
    pub local: Vec<LocalTransform>,
}

impl Pose {
    /// The rest pose: every node's transform as given by its source.
    pub fn rest(hierarchy: &Hierarchy) -> Pose {
        Pose {
            local: hierarchy.nodes().iter().map(|n| n.transform).collect(),
        }
    }

    /// The rest pose with `clip` sampled at `time` on top.
    pub fn sample(hierarchy: &Hierarchy, clip: &Clip, time: f32) -> Pose {
        let mut pose = Pose::rest(hierarchy);
        clip.apply(time, &mut pose);
        pose
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Node;
    use glam::{Quat, Vec3};

    #[test]
    fn clip_overrides_only_targeted_properties() {
        let h = Hierarchy::new(vec![Node::default(), Node::default()]).unwrap();
        let clip = Clip {
            name: Some("move".into()),
            channels: vec![Channel {
                node: 1,
                sampler: Sampler::new(
                    vec![0.0, 2.0],
                    Values::Translation(vec![Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0)]),
                    Interpolation::Linear,
                )
                .unwrap(),
            }],
        };
        assert!(clip.validate(2).is_ok());
        assert!(clip.validate(1).is_err());
        assert_eq!(clip.duration(), 2.0);
        let pose = Pose::sample(&h, &clip, 0.5);
        let LocalTransform::Trs(t) = pose.local[1] else {
            panic!("TRS expected")
        };
        assert!((t.translation - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-6);
        assert_eq!(t.rotation, Quat::IDENTITY);
        assert_eq!(pose.local[0], LocalTransform::default());
    }
}
