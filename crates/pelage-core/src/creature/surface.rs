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
use super::params::Coat;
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
    /// The way the hair lies here: unit, in the surface's plane (see [`groom`]).
    pub groom: Vec3,
}

/// The grooming direction at `p` (normal `n`, part membership `parts`): each part's axis
/// direction at the axis point nearest `p` (every axis runs the way its hair lies: head to
/// tail, down the legs, out along the ears and the tail), blended by membership, so that it
/// turns smoothly where parts meet, and laid into the surface's plane. Where that leaves
/// nothing (an end cap facing along its axis) any direction in the plane.
pub(crate) fn groom(p: Vec3, n: Vec3, parts: &[f32; 10], rig: &Rig) -> Vec3 {
    let mut flow = Vec3::ZERO;
    for (k, &w) in parts.iter().enumerate() {
        if w < 1e-3 {
            continue;
        }
        let pts = &rig.axes[k].points;
        let mut best = (f32::INFINITY, Vec3::ZERO);
        for s in pts.windows(2) {
            let d = s[1] - s[0];
            let l2 = d.length_squared();
            if l2 <= 0.0 {
                continue;
            }
            let t = ((p - s[0]).dot(d) / l2).clamp(0.0, 1.0);
            let dist = (s[0] + d * t).distance_squared(p);
            if dist < best.0 {
                best = (dist, d / l2.sqrt());
            }
        }
        flow += best.1 * w;
    }
    let along = flow - n * flow.dot(n);
    along
        .try_normalize()
        .unwrap_or_else(|| n.any_orthonormal_vector())
}

/// Attributes for every vertex in `positions` (on the surface of `field`).
pub(crate) fn attributes(
    positions: &[Vec3],
    field: &Field,
    rig: &Rig,
    seed: u64,
    step: f32,
    colours: &Coat,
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
            let color = coat(p, normal, &joints, &weights, &parts, rig, colours, &noise);
            VertexInfo {
                normal,
                joints,
                weights,
                parts,
                color,
                groom: groom(p, normal, &parts, rig),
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

/// The coat (see [`Coat`]): rgb the colour, alpha the local fur length.
///
/// Colour: countershading over the body (the saddle on top, the flanks' colour at the sides,
/// the belly's below and on the throat and chest), the legs' colour on the outside of the lower
/// legs and the belly's inside them, the paws', a mask over the forehead, around the eyes and
/// down the top of the muzzle with pale cheeks, lips and chin, pale fronts and dark backs to the
/// ears, and a dark tail tip with a paler underside. Length: each bone's `fur` blended by the
/// skin weights (long on the ruff and tail, short on the muzzle, ears and paws), a little
/// longer on top than below, and none at the eyes and the nose.
#[allow(clippy::too_many_arguments)]
fn coat(
    p: Vec3,
    n: Vec3,
    joints: &[u16; 4],
    weights: &[f32; 4],
    parts: &[f32; 10],
    rig: &Rig,
    colours: &Coat,
    noise: &Noise,
) -> Vec4 {
    let c3 = |c: [f32; 3]| Vec3::from_array(c);
    let mut fur = 0.0;
    for (&j, &w) in joints.iter().zip(weights) {
        fur += w * rig.bones[j as usize].fur;
    }
    let part = |q: Part| parts[q.index()];
    let legs = part(Part::FrontL) + part(Part::FrontR) + part(Part::HindL) + part(Part::HindR);
    let ears = part(Part::EarL) + part(Part::EarR);
    let head = part(Part::Head);
    let tail = part(Part::Tail);
    let face = &rig.face;
    let s = rig.size;
    let up = n.y;

    // The body: countershaded, the saddle reaching down the sides and over the tail's top.
    let mut c = c3(colours.flank).lerp(c3(colours.saddle), smoothstep(0.4, 0.9, up));
    c = c.lerp(c3(colours.belly), smoothstep(-0.15, -0.6, up));
    // Throat and chest: pale where the neck and brisket face forward and down.
    let front = smoothstep(0.2, 0.7, n.z) * smoothstep(0.45, -0.2, up);
    let throat = (part(Part::Neck) + part(Part::Torso) * smoothstep(0.1, 0.3, p.z / s)) * front;
    c = c.lerp(c3(colours.belly), throat.clamp(0.0, 1.0));

    // Legs: the legs' colour outside below the elbow and knee, the belly's on the inside,
    // the paws' at the bottom.
    let height = p.y / rig.leg_height.max(1e-6);
    let low = smoothstep(0.7, 0.45, height);
    let side = if p.x >= 0.0 { 1.0 } else { -1.0 };
    let inside = smoothstep(0.1, -0.5, n.x * side);
    let mut leg = c.lerp(c3(colours.legs), low);
    leg = leg.lerp(c3(colours.belly), inside * smoothstep(0.9, 0.5, height));
    leg = leg.lerp(c3(colours.paws), smoothstep(0.14, 0.06, height));
    c = c.lerp(leg, legs.clamp(0.0, 1.0));

    // The head: a mask over the forehead and the top of the muzzle, around the eyes, and pale
    // below the eyes (cheeks, lips, chin).
    let hs = face.scale;
    let eye_y = 0.5 * (face.eye_sockets[0].0.y + face.eye_sockets[1].0.y);
    let below = smoothstep(eye_y - 0.005 * hs, eye_y - 0.03 * hs, p.y);
    let mut h = c3(colours.mask).lerp(
        c3(colours.flank),
        smoothstep(0.2 * hs, 0.0, p.z - face.head.z) * 0.5,
    );
    h = h.lerp(c3(colours.belly), below * smoothstep(0.7, 0.2, up));
    let eye_d = (face.eye_sockets.iter())
        .map(|(e, _)| e.distance(p))
        .fold(f32::INFINITY, f32::min);
    h = h.lerp(
        c3(colours.mask) * 0.5,
        smoothstep(3.2 * face.eye_radius, 2.2 * face.eye_radius, eye_d),
    );
    let nose_d = face.nose_socket.0.distance(p);
    h = h.lerp(
        Vec3::splat(0.02),
        smoothstep(1.9 * face.nose_radius, 1.3 * face.nose_radius, nose_d),
    );
    c = c.lerp(h, head.clamp(0.0, 1.0));

    // Ears: pale inside (facing forward), dark behind.
    let ear_front = smoothstep(-0.1, 0.4, n.z);
    let e = c3(colours.ear_backs).lerp(c3(colours.belly), ear_front * 0.8);
    c = c.lerp(e, ears.clamp(0.0, 1.0));

    // Tail: a paler underside, the last third dark.
    let tip = tail_fraction(rig, p);
    let mut t = c.lerp(c3(colours.flank), smoothstep(0.0, -0.6, up) * 0.6);
    t = t.lerp(c3(colours.tail_tip), smoothstep(0.55, 0.8, tip));
    c = c.lerp(t, tail.clamp(0.0, 1.0));

    c *= 1.0 + 0.07 * noise.at(p);
    // Length: a little longer on top than below; none at the eyes and nose, short round them.
    let mut length = fur * (0.85 + 0.15 * smoothstep(-0.5, 0.6, up));
    length *= smoothstep(1.3 * face.eye_radius, 3.0 * face.eye_radius, eye_d);
    length *= smoothstep(1.2 * face.nose_radius, 2.5 * face.nose_radius, nose_d);
    Vec4::new(
        c.x.clamp(0.0, 1.0),
        c.y.clamp(0.0, 1.0),
        c.z.clamp(0.0, 1.0),
        length.clamp(0.02, 1.0),
    )
}

/// How far along the tail `p` lies, 0 at its root to 1 at its tip (by the nearest joint).
fn tail_fraction(rig: &Rig, p: Vec3) -> f32 {
    let n = rig.tail.len();
    let nearest = (0..n)
        .min_by(|&a, &b| {
            let da = rig.bones[rig.tail[a]].pos.distance_squared(p);
            let db = rig.bones[rig.tail[b]].pos.distance_squared(p);
            da.total_cmp(&db)
        })
        .unwrap_or(0);
    nearest as f32 / (n.max(2) - 1) as f32
}
