//! Per-vertex attributes of the creature's skin that come from the skeleton: smooth normals
//! (the field gradient), skin weights, part membership (for UV charts), and the fur maps as
//! vertex colours (rgb coat colour, alpha local fur length).
//!
//! Weights: each primitive's distance d_i at the vertex is compared with the nearest one's,
//! c_i = d_i - min_j d_j, and contributes (1 - c_i / W_i)^2 (W_i = half its radius plus its
//! blend radius) to its bone. Where two limb segments meet their surfaces coincide, so the
//! joint gets an even split that fades over W_i on either side. The four largest bone sums are
//! kept and normalised (glTF 2.0 §3.7.3.2 allows four per JOINTS_0/WEIGHTS_0 set).

use glam::{Vec3, Vec4};

use super::field::{FAR, Field};
use super::rig::{Part, Rig};
use crate::fur::rng::SplitMix64;

/// Skin attributes of one welded vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VertexInfo {
    pub normal: Vec3,
    pub joints: [u16; 4],
    pub weights: [f32; 4],
    /// Membership per [`Part::ALL`], summing to 1.
    pub parts: [f32; 10],
    pub color: Vec4,
}

/// Attributes for every vertex in `positions` (on the surface of `field`).
pub(crate) fn attributes(
    positions: &[Vec3],
    field: &Field,
    rig: &Rig,
    seed: u64,
    step: f32,
) -> Vec<VertexInfo> {
    let bone_count = rig.bones.len();
    let widths: Vec<f32> = field
        .prims
        .iter()
        .map(|p| 0.5 * p.ra.max(p.rb) + p.k)
        .collect();
    let noise = Noise::new(seed, rig.size);
    let mut dist = Vec::new();
    let mut sums = vec![0.0f32; bone_count];
    positions
        .iter()
        .map(|&p| {
            let g = field.gradient(p, 0.1 * step);
            let normal = g.try_normalize().unwrap_or(Vec3::Y);
            field.distances(p, &mut dist);
            let nearest = dist.iter().copied().fold(FAR, f32::min);
            sums.iter_mut().for_each(|s| *s = 0.0);
            if nearest < FAR {
                for ((prim, &d), &w) in field.prims.iter().zip(&dist).zip(&widths) {
                    let c = (d - nearest) / w;
                    if c < 1.0 {
                        sums[prim.bone] += (1.0 - c) * (1.0 - c);
                    }
                }
            } else {
                // Outside every primitive's reach (the margin makes this impossible on the
                // surface): bind rigidly to the pelvis rather than divide by zero.
                sums[rig.spine[0]] = 1.0;
            }
            let total: f32 = sums.iter().sum();
            let mut parts = [0.0f32; 10];
            for (b, &s) in sums.iter().enumerate() {
                parts[rig.bones[b].part.index()] += s / total;
            }
            // Top four bones, ties broken by bone index so the result is deterministic.
            let mut order: Vec<usize> = (0..bone_count).filter(|&b| sums[b] > 0.0).collect();
            order.sort_by(|&a, &b| sums[b].total_cmp(&sums[a]).then(a.cmp(&b)));
            order.truncate(4);
            let kept: f32 = order.iter().map(|&b| sums[b]).sum();
            let mut joints = [0u16; 4];
            let mut weights = [0.0f32; 4];
            for (k, &b) in order.iter().enumerate() {
                joints[k] = b as u16;
                weights[k] = sums[b] / kept;
            }
            // Make the sum exactly representable as 1 by giving the rounding to the largest.
            let rest: f32 = weights[1..].iter().sum();
            weights[0] = 1.0 - rest;
            let color = coat(p, normal, &joints, &weights, rig, &noise);
            VertexInfo {
                normal,
                joints,
                weights,
                parts,
                color,
            }
        })
        .collect()
}

/// A smooth, seeded value in about [-1, 1]: a few plane waves of random direction and phase
/// at the scale of a body part (cheap, bit-stable, no lattice artefacts at this scale).
struct Noise {
    waves: Vec<(Vec3, f32)>,
}

impl Noise {
    fn new(seed: u64, size: f32) -> Noise {
        let mut rng = SplitMix64::new(seed ^ 0xC0A7_u64);
        let waves = (0..6)
            .map(|i| {
                let d = Vec3::new(rng.signed(), rng.signed(), rng.signed()).normalize_or(Vec3::Y);
                let freq = (4.0 + 4.0 * i as f32) / size;
                (d * freq, rng.range(0.0, std::f32::consts::TAU))
            })
            .collect();
        Noise { waves }
    }

    fn at(&self, p: Vec3) -> f32 {
        self.waves
            .iter()
            .map(|(k, ph)| (k.dot(p) + ph).sin())
            .sum::<f32>()
            / self.waves.len() as f32
            * 1.6
    }
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Wolf-like coat: a dark saddle on the back, grey-brown flanks, a cream belly, chin and
/// inner legs, lighter lower legs and a dark tail tip; alpha is the local fur length (short
/// on the muzzle and paws, longest on the neck ruff and tail), blended by the skin weights so
/// it is as smooth as they are.
fn coat(p: Vec3, n: Vec3, joints: &[u16; 4], weights: &[f32; 4], rig: &Rig, noise: &Noise) -> Vec4 {
    let mut fur = 0.0;
    let mut tone = 0.0;
    let mut tail = 0.0;
    for (&j, &w) in joints.iter().zip(weights) {
        let b = &rig.bones[j as usize];
        fur += w * b.fur;
        tone += w * b.tone;
        if b.part == Part::Tail {
            tail += w;
        }
    }
    let back = Vec3::new(0.30, 0.27, 0.24);
    let flank = Vec3::new(0.55, 0.50, 0.43);
    let belly = Vec3::new(0.86, 0.82, 0.74);
    let up = n.y;
    let mut c = flank.lerp(back, smoothstep(0.25, 0.85, up) * (1.0 - 0.5 * tail));
    c = c.lerp(belly, smoothstep(-0.2, -0.75, up));
    if tone > 0.0 {
        c = c.lerp(belly, 0.6 * tone);
    } else {
        c = c.lerp(back * 0.7, -0.7 * tone);
    }
    let _ = p.y;
    c *= 1.0 + 0.08 * noise.at(p);
    // Back and ruff fur a little longer than the belly's.
    let length = fur * (0.85 + 0.15 * smoothstep(-0.5, 0.6, up));
    Vec4::new(
        c.x.clamp(0.0, 1.0),
        c.y.clamp(0.0, 1.0),
        c.z.clamp(0.0, 1.0),
        length.clamp(0.05, 1.0),
    )
}
