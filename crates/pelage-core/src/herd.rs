//! A herd: where each of many creatures stands, which of a few built variants it is, which clip
//! it plays and from what phase, all from one seed. The renderer-free half of `pelage demo
//! --herd` and of the benchmark's herd scenes: the caller builds each variant once and draws a
//! copy of it per member.
//!
//! Member 0 is always the subject: variant 0, clip 0, phase 0, at the origin facing +Z.

use crate::fur::rng::SplitMix64;
use glam::{Mat4, Quat, Vec2, Vec3};

/// One creature of a herd.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HerdMember {
    /// Which of the built variants (0..variants).
    pub variant: usize,
    /// Which of the caller's clips (0..clips).
    pub clip: usize,
    /// Seconds into its clip at time 0.
    pub phase: f32,
    /// Where it stands on the ground: (x, z), world units.
    pub position: Vec2,
    /// Turn about +Y from facing +Z, radians.
    pub heading: f32,
}

impl HerdMember {
    /// Its placement: the heading, then the position, on the ground plane y = 0.
    pub fn placement(&self) -> Mat4 {
        Mat4::from_rotation_translation(
            Quat::from_rotation_y(self.heading),
            Vec3::new(self.position.x, 0.0, self.position.y),
        )
    }
}

fn subject() -> HerdMember {
    HerdMember {
        variant: 0,
        clip: 0,
        phase: 0.0,
        position: Vec2::ZERO,
        heading: 0.0,
    }
}

/// `count` creatures spread over a wedge seen from a camera: the subject at the origin, the
/// others from `near` to `far` away along `away` (a unit vector on the ground, pointing from
/// the camera past the subject), spaced evenly on a log scale (so about as many at every
/// size on screen), each up to `spread` times its distance to either side. Headings, variants
/// (of `variants`), clips (of `clips`) and phases (0..2 s) from `seed`.
pub fn wedge(
    count: usize,
    variants: usize,
    clips: usize,
    seed: u64,
    (near, far): (f32, f32),
    spread: f32,
    away: Vec2,
) -> Vec<HerdMember> {
    let away = away.normalize_or(Vec2::Y);
    let side = away.perp();
    let (near, far) = (near.max(1e-3), far.max(near.max(1e-3)));
    let others = count.saturating_sub(1);
    let mut herd = Vec::with_capacity(count);
    if count > 0 {
        herd.push(subject());
    }
    for i in 0..others {
        let mut rng = SplitMix64::for_item(seed, 0x4E4D, i as u64);
        let t = if others > 1 {
            i as f32 / (others - 1) as f32
        } else {
            0.0
        };
        let r = near * (far / near).powf(t) * rng.range(0.95, 1.05);
        // A low-discrepancy side offset (golden ratio), jittered: neighbours in depth do not
        // line up behind one another.
        let u = ((i as f32 * 0.618_034 + rng.range(0.0, 0.2)).fract()) * 2.0 - 1.0;
        herd.push(HerdMember {
            variant: (i + 1) % variants.max(1),
            clip: (rng.next_u64() % clips.max(1) as u64) as usize,
            phase: rng.range(0.0, 2.0),
            position: away * r + side * (u * spread * r),
            heading: rng.range(0.0, std::f32::consts::TAU),
        });
    }
    herd
}

/// `count` creatures down a street along +Z, in lanes at the given x positions, every one
/// facing +Z: the subject in lane 0 at the origin, the others ahead and behind it in their
/// lanes, `spacing` apart (jittered by a tenth). Every creature of a lane plays the same clip
/// (lane `l` plays clip `l % clips`), so that none walks through the one ahead. Variants and
/// phases from `seed`.
pub fn street(
    count: usize,
    variants: usize,
    clips: usize,
    seed: u64,
    spacing: f32,
    lanes: &[f32],
) -> Vec<HerdMember> {
    let lanes = if lanes.is_empty() { &[0.0][..] } else { lanes };
    let mut filled = vec![0usize; lanes.len()];
    let mut herd = Vec::with_capacity(count);
    if count > 0 {
        herd.push(HerdMember {
            position: Vec2::new(lanes[0], 0.0),
            ..subject()
        });
        filled[0] = 1;
    }
    for i in 1..count {
        let mut rng = SplitMix64::for_item(seed, 0x5743, i as u64);
        let lane = i % lanes.len();
        let slot = filled[lane];
        filled[lane] += 1;
        // Slots 0, 1, 2, 3, ... stand at 0, +1, -1, +2, -2, ... spacings; lanes other than the
        // subject's start half a spacing off so that neighbours across lanes do not pair up.
        let offset = if lane == 0 { 0.0 } else { 0.5 };
        let k = slot.div_ceil(2) as f32 * if slot % 2 == 1 { 1.0 } else { -1.0 };
        let z = (k + offset) * spacing + rng.range(-0.1, 0.1) * spacing;
        herd.push(HerdMember {
            variant: i % variants.max(1),
            clip: lane % clips.max(1),
            phase: rng.range(0.0, 2.0),
            position: Vec2::new(lanes[lane] + rng.range(-0.05, 0.05) * spacing, z),
            heading: 0.0,
        });
    }
    herd
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wedge_spreads_members_over_every_distance() {
        let away = Vec2::new(-1.0, -0.8).normalize();
        let herd = wedge(50, 3, 3, 7, (2.0, 40.0), 0.4, away);
        assert_eq!(herd.len(), 50);
        assert_eq!(herd[0], subject());
        let depth: Vec<f32> = herd[1..].iter().map(|m| m.position.dot(away)).collect();
        assert!(
            depth.iter().all(|&d| (1.8..=42.0).contains(&d)),
            "{depth:?}"
        );
        // As many members nearer than the geometric middle (about 9) as beyond it.
        let near = depth
            .iter()
            .filter(|&&d| d < (2.0f32 * 40.0).sqrt())
            .count();
        assert!(
            (20..=29).contains(&near),
            "{near} of 49 nearer than the middle"
        );
        for m in &herd[1..] {
            let d = m.position.dot(away);
            assert!(m.position.dot(away.perp()).abs() <= 0.4 * d + 1e-4);
            assert!(m.variant < 3 && m.clip < 3 && (0.0..2.0).contains(&m.phase));
        }
        // Every variant and clip is used, and the layout is the seed's alone.
        for k in 0..3 {
            assert!(herd.iter().any(|m| m.variant == k));
            assert!(herd.iter().any(|m| m.clip == k));
        }
        assert_eq!(herd, wedge(50, 3, 3, 7, (2.0, 40.0), 0.4, away));
        assert_ne!(herd, wedge(50, 3, 3, 8, (2.0, 40.0), 0.4, away));
        assert!(wedge(0, 3, 3, 7, (2.0, 40.0), 0.4, away).is_empty());
        assert_eq!(wedge(1, 3, 3, 7, (2.0, 40.0), 0.4, away), vec![subject()]);
    }

    #[test]
    fn street_lanes_keep_one_clip_and_apart() {
        let lanes = [0.0, -1.0, 1.0];
        let herd = street(50, 3, 3, 1, 2.0, &lanes);
        assert_eq!(herd.len(), 50);
        assert_eq!(herd[0].position, Vec2::ZERO);
        for (l, &x) in lanes.iter().enumerate() {
            let mut zs: Vec<f32> = (herd.iter())
                .filter(|m| (m.position.x - x).abs() < 0.2)
                .inspect(|m| assert_eq!(m.clip, l % 3))
                .map(|m| m.position.y)
                .collect();
            zs.sort_by(f32::total_cmp);
            assert!(zs.len() >= 16, "lane {l}: {}", zs.len());
            // Neighbours in a lane stand at least 0.8 spacings apart: no two overlap.
            assert!(
                zs.windows(2).all(|w| w[1] - w[0] >= 1.6),
                "lane {l}: {zs:?}"
            );
        }
        assert!(herd.iter().all(|m| m.heading == 0.0));
        let p = herd[5].placement().transform_point3(Vec3::ZERO);
        assert_eq!(p, Vec3::new(herd[5].position.x, 0.0, herd[5].position.y));
    }
}
