//! Key-framed clips of the creature from a gait model: `walk` (four-beat lateral-sequence
//! walk), `trot` (diagonal pairs) and `idle` (breathing, tail sway, looking around).
//!
//! Each leg follows a foot path in its cycle phase: on the ground for the duty fraction D,
//! sliding back by one stride S (the creature walks in place), then a swing that lifts and
//! returns it. Footfalls are offset by a quarter cycle in the order left hind, left fore,
//! right hind, right fore for the walk (Hildebrand's lateral-sequence walk) and pair the
//! diagonals for the trot. Legs are solved by planar two-bone IK in the sagittal plane of the
//! leg's parent (hip-knee-hock or shoulder-elbow-wrist), with the distal segment (metatarsus /
//! metacarpus) at a phase-dependent angle and the paw kept flat in stance, so the body's bob
//! and sway never lift a planted paw. Keys are sampled at `fps`, LINEAR, and the last key of
//! every clip is computed at phase 0 again, so the clips loop with no jump.
//!
//! Angles: rotations are about local X (all rest rotations are the identity). For a vector v in
//! a joint's frame, ang(v) = atan2(-v.z, -v.y) is 0 straight down and grows as v swings
//! backwards; a rotation by θ about +X adds θ to it.

use std::f32::consts::{PI, TAU};

use glam::{Mat4, Quat, Vec3};

use super::rig::Rig;
use crate::animation::{Channel, Clip, Interpolation, Sampler, Values};
use crate::scene::Hierarchy;
use crate::transform::{LocalTransform, Transform};

/// Which clip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Gait {
    Walk,
    Trot,
    Idle,
}

struct GaitShape {
    cycle_frames: u32,
    duty: f32,
    /// Touch-down phase of each leg, in [`Rig::legs`] order (LH, LF, RH, RF).
    offsets: [f32; 4],
    stride: f32,
    lift: f32,
    bob: f32,
    sway: f32,
    tail: f32,
}

fn ang(v: Vec3) -> f32 {
    (-v.z).atan2(-v.y)
}

fn wrap(a: f32) -> f32 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Local rotation and translation of every node for one key.
struct Key {
    rotation: Vec<Quat>,
    translation: Vec<Vec3>,
}

/// The clip `gait` for `rig` over `hierarchy` (bones are nodes 0..bones.len()).
pub(crate) fn clip(
    rig: &Rig,
    hierarchy: &Hierarchy,
    gait: Gait,
    fps: u32,
    root_motion: bool,
) -> Clip {
    let h = rig.leg_height;
    let s = rig.size;
    let fps_f = fps as f32;
    let shape = match gait {
        Gait::Walk => GaitShape {
            cycle_frames: (fps_f * 1.0).round() as u32,
            duty: 0.65,
            offsets: [0.0, 0.25, 0.5, 0.75],
            stride: 0.55 * h,
            lift: 0.12 * h,
            bob: 0.012 * s,
            sway: 0.05,
            tail: 0.12,
        },
        Gait::Trot => GaitShape {
            cycle_frames: (fps_f * 0.6).round() as u32,
            duty: 0.45,
            offsets: [0.0, 0.5, 0.5, 0.0],
            stride: 0.8 * h,
            lift: 0.16 * h,
            bob: 0.02 * s,
            sway: 0.03,
            tail: 0.08,
        },
        Gait::Idle => GaitShape {
            cycle_frames: (fps_f * 4.0).round() as u32,
            duty: 1.0,
            offsets: [0.0; 4],
            stride: 0.0,
            lift: 0.0,
            bob: 0.0,
            sway: 0.0,
            tail: 0.2,
        },
    };
    let frames = shape.cycle_frames.max(4) as usize;
    let duration = frames as f32 / fps_f;
    let keys: Vec<Key> = (0..=frames)
        .map(|k| {
            let phase = (k % frames) as f32 / frames as f32;
            let mut key = pose(rig, hierarchy, gait, &shape, phase);
            if root_motion && gait != Gait::Idle {
                // One stride per cycle: what the stance feet push back, the root moves on.
                key.translation[rig.root].z += shape.stride * k as f32 / frames as f32;
            }
            key
        })
        .collect();
    let times: Vec<f32> = (0..=frames).map(|k| k as f32 / fps_f).collect();
    let mut channels = Vec::new();
    for b in 0..rig.bones.len() {
        let moves_t = keys
            .iter()
            .any(|k| k.translation[b] != keys[0].translation[b])
            || b == rig.spine[0];
        if moves_t {
            channels.push(Channel {
                node: b,
                sampler: sampler(
                    &times,
                    Values::Translation(keys.iter().map(|k| k.translation[b]).collect()),
                ),
            });
        }
        if b != rig.root {
            channels.push(Channel {
                node: b,
                sampler: sampler(
                    &times,
                    Values::Rotation(keys.iter().map(|k| k.rotation[b]).collect()),
                ),
            });
        }
    }
    let _ = duration;
    Clip {
        name: Some(
            match gait {
                Gait::Walk => "walk",
                Gait::Trot => "trot",
                Gait::Idle => "idle",
            }
            .to_owned(),
        ),
        channels,
    }
}

fn sampler(times: &[f32], values: Values) -> Sampler {
    // Times are strictly increasing and values finite by construction.
    Sampler::new(times.to_vec(), values, Interpolation::Linear)
        .expect("gait keys are finite and strictly increasing")
}

fn smooth(x: f32) -> f32 {
    x * x * (3.0 - 2.0 * x)
}

fn pose(rig: &Rig, hierarchy: &Hierarchy, gait: Gait, g: &GaitShape, phase: f32) -> Key {
    let n = rig.bones.len();
    let rest: Vec<Vec3> = (0..n)
        .map(|b| match rig.bones[b].parent {
            Some(p) => rig.bones[b].pos - rig.bones[p].pos,
            None => rig.bones[b].pos,
        })
        .collect();
    let mut key = Key {
        rotation: vec![Quat::IDENTITY; n],
        translation: rest.clone(),
    };
    let w = TAU * phase;
    let rot = |x: f32, y: f32, z: f32| Quat::from_euler(glam::EulerRot::YXZ, y, x, z);

    // Body: bob twice per stride, sideways wave along the spine, rolls that follow the legs.
    let pelvis = rig.spine[0];
    match gait {
        Gait::Walk | Gait::Trot => {
            key.translation[pelvis].y += g.bob * (2.0 * w).cos();
            key.rotation[pelvis] = rot(0.02 * (2.0 * w).sin(), g.sway * w.sin(), 0.03 * w.sin());
            for (i, &b) in rig.spine[1..].iter().enumerate() {
                let lag = 0.4 * (i + 1) as f32;
                key.rotation[b] = rot(
                    0.0,
                    -0.5 * g.sway * (w - lag).sin(),
                    -0.012 * (w - lag).sin(),
                );
            }
            key.rotation[rig.neck[0]] = rot(
                0.05 * (2.0 * w + 0.6).sin(),
                0.3 * g.sway * (w + PI).sin(),
                0.0,
            );
            key.rotation[rig.head] = rot(-0.04 * (2.0 * w + 0.6).sin(), 0.0, 0.0);
            key.rotation[rig.jaw] = rot(
                if gait == Gait::Trot {
                    -0.08 - 0.03 * (2.0 * w).sin()
                } else {
                    0.0
                },
                0.0,
                0.0,
            );
            for (side, ear) in rig.ears.iter().enumerate() {
                let sgn = if side == 0 { 1.0 } else { -1.0 };
                key.rotation[ear[0]] = rot(0.05 * (2.0 * w).sin(), 0.0, sgn * 0.03 * w.sin());
            }
        }
        Gait::Idle => {
            // Breathing twice per 4 s cycle: ribs rise (spine pitch) and the chest lifts.
            let breath = (2.0 * w).sin();
            key.rotation[rig.spine[3]] = rot(-0.012 * breath, 0.0, 0.0);
            key.rotation[rig.spine[4]] = rot(0.012 * breath, 0.0, 0.0);
            key.translation[pelvis].y += 0.003 * rig.size * breath;
            // Looking around: the neck turns once to each side, the head leads a little.
            key.rotation[rig.neck[0]] = rot(0.03 * (2.0 * w).sin(), 0.28 * w.sin(), 0.0);
            key.rotation[rig.neck[1]] = rot(0.0, 0.1 * w.sin(), 0.05 * w.sin());
            key.rotation[rig.head] =
                rot(-0.05 + 0.06 * (3.0 * w).sin(), 0.18 * (w + 0.4).sin(), 0.0);
            key.rotation[rig.jaw] = rot(-0.03 * (1.0 - (2.0 * w).cos()), 0.0, 0.0);
            for (side, ear) in rig.ears.iter().enumerate() {
                let sgn = if side == 0 { 1.0 } else { -1.0 };
                let twitch = (4.0 * w + side as f32).sin().max(0.0).powi(4);
                key.rotation[ear[0]] = rot(0.25 * twitch, sgn * 0.1 * twitch, 0.0);
            }
        }
    }
    // Tail: a travelling wave from root to tip, held slightly up.
    for (i, &b) in rig.tail.iter().enumerate().take(rig.tail.len() - 1) {
        let lag = 0.5 * i as f32;
        let (freq, lift) = match gait {
            Gait::Idle => (2.0, 0.0),
            _ => (1.0, -0.04),
        };
        key.rotation[b] = rot(
            lift + 0.03 * (freq * w - lag).cos(),
            g.tail * (freq * w - lag).sin(),
            0.0,
        );
    }

    if gait == Gait::Idle {
        return key;
    }
    // Legs: world matrices of the body as posed so far, then IK per leg in its parent frame.
    let mut locals: Vec<LocalTransform> = hierarchy.nodes().iter().map(|nd| nd.transform).collect();
    let apply = |locals: &mut Vec<LocalTransform>, key: &Key| {
        // Bones are nodes 0..n; the mesh node after them keeps its rest transform.
        for ((l, &translation), &rotation) in
            locals.iter_mut().zip(&key.translation).zip(&key.rotation)
        {
            *l = LocalTransform::Trs(Transform {
                translation,
                rotation,
                scale: Vec3::ONE,
            });
        }
    };
    // Scapulae swing with their legs before the legs are solved in the scapula frame.
    for (k, leg) in rig.legs.iter().enumerate() {
        if leg.front {
            let lp = (phase - g.offsets[k]).rem_euclid(1.0);
            let sc = rig.scapulae[usize::from(leg.side < 0.0)];
            // Forward with the paw at touch-down, back at push-off: it lengthens the reach.
            key.rotation[sc] = rot(-0.12 * (TAU * lp).cos(), 0.0, 0.0);
        }
    }
    apply(&mut locals, &key);
    let mut world = Vec::new();
    hierarchy.world_matrices(&locals, &mut world);
    for (k, leg) in rig.legs.iter().enumerate() {
        let lp = (phase - g.offsets[k]).rem_euclid(1.0);
        let (dz, dy, delta, curl) = if lp < g.duty {
            let t = lp / g.duty;
            (g.stride * (0.5 - t), 0.0, -0.05 + 0.25 * t, 0.0)
        } else {
            let t = (lp - g.duty) / (1.0 - g.duty);
            let flex = if leg.front { 1.0 } else { 0.4 };
            let arc = (PI * t).sin();
            (
                g.stride * (smooth(t) - 0.5),
                g.lift * arc,
                0.2 - 0.25 * t + flex * arc,
                0.5 * arc,
            )
        };
        let [j0, j1, j2, j3, _] = leg.joints;
        let parent = rig.bones[j0].parent.unwrap_or(rig.root);
        // The paw knuckle's target: on the root's ground plane (root frame = world moved by
        // root motion), then in the parent's frame.
        let target_root = rig.bones[j3].pos + Vec3::new(0.0, dy, dz);
        let to_parent: Mat4 = world[parent].inverse() * world[rig.root];
        let target = to_parent.transform_point3(target_root);
        let o = rest[j0];
        let u0 = rest[j1];
        let v0 = rest[j2];
        let w0 = rest[j3];
        let flat = |v: Vec3| Vec3::new(0.0, v.y, v.z);
        let (a, b) = (flat(u0).length(), flat(v0).length());
        // Where the distal joint (hock / wrist) must be for the distal segment, rotated by
        // delta from rest, to end on the target.
        let wd = Quat::from_rotation_x(delta) * flat(w0);
        // The body's sway moves the parent sideways under a planted paw: tilt the leg's plane
        // about the upper joint's Z axis (abduction) by gamma so that it contains the target.
        // The chain's own sideways offset px is fixed (X rotations keep x), so with the target
        // t relative to the upper joint, rotating (px, y) by gamma must give (t.x, t.y).
        let t = target - o;
        let px = u0.x + v0.x + w0.x;
        let y_plane = -(t.x * t.x + t.y * t.y - px * px).max(0.0).sqrt();
        let gamma = t.x.atan2(-t.y) - px.atan2(-y_plane);
        let hock = Vec3::new(0.0, y_plane, t.z) - wd;
        let d = hock
            .length()
            .clamp((a - b).abs() * 1.01 + 1e-6, (a + b) * 0.999);
        let beta = ((a * a + d * d - b * b) / (2.0 * a * d))
            .clamp(-1.0, 1.0)
            .acos();
        // Bend the same way as at rest (knees forward of the hip-hock line, elbows behind).
        let rest_bend = wrap(ang(u0) - ang(u0 + v0));
        let sign = if rest_bend >= 0.0 { 1.0 } else { -1.0 };
        let thigh = ang(hock) + sign * beta;
        let th0 = wrap(thigh - ang(u0));
        let knee = Quat::from_rotation_x(th0) * flat(u0);
        let th1 = wrap(ang(hock - knee) - ang(v0) - th0);
        let th2 = delta - th0 - th1;
        key.rotation[j0] = Quat::from_rotation_z(wrap(gamma)) * Quat::from_rotation_x(th0);
        key.rotation[j1] = Quat::from_rotation_x(th1);
        key.rotation[j2] = Quat::from_rotation_x(th2);
        key.rotation[j3] = Quat::from_rotation_x(-delta + curl);
    }
    key
}
