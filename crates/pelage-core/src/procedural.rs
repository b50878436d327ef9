//! Built-in procedural meshes (sphere, torus, cube) with normals, tangents and UVs.
//!
//! They are the renderer's first test subjects and the shapes that fur is tried on before any
//! character is loaded. Every mesh is deterministic, counter-clockwise front faces, +Y up.

use crate::mesh::Mesh;
use glam::{Vec2, Vec3, Vec4};
use std::f32::consts::{PI, TAU};

/// The built-in shapes, as named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A UV sphere.
    Sphere,
    /// A torus.
    Torus,
    /// A cube.
    Cube,
}

impl Shape {
    /// Every shape.
    pub const ALL: [Shape; 3] = [Shape::Sphere, Shape::Torus, Shape::Cube];

    /// The shape's command-line name ("sphere", "torus", "cube").
    pub fn name(self) -> &'static str {
        match self {
            Shape::Sphere => "sphere",
            Shape::Torus => "torus",
            Shape::Cube => "cube",
        }
    }

    /// The shape with command-line name `name`, if any.
    pub fn from_name(name: &str) -> Option<Shape> {
        Shape::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The shape at a default tessellation, unit-sized around the origin.
    pub fn build(self) -> Mesh {
        match self {
            Shape::Sphere => uv_sphere(1.0, 64, 32),
            Shape::Torus => torus(0.7, 0.3, 64, 32),
            Shape::Cube => cube(1.6),
        }
    }
}

/// A UV sphere of `radius` with `segments` around the equator and `rings` pole to pole.
/// The seam column is duplicated so that UVs run 0..1 without wrapping.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let segments = segments.max(3);
    let rings = rings.max(2);
    let mut m = Mesh::default();
    for r in 0..=rings {
        let v = r as f32 / rings as f32;
        let theta = v * PI; // polar angle from +Y
        for s in 0..=segments {
            let u = s as f32 / segments as f32;
            let phi = u * TAU;
            let n = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            );
            // d(position)/d(u) direction: along increasing phi.
            let t = Vec3::new(-phi.sin(), 0.0, -phi.cos());
            m.positions.push(n * radius);
            m.normals.push(n);
            m.tangents.push(t.extend(1.0));
            m.uvs.push(Vec2::new(u, v));
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * row + s;
            let b = a + row;
            if r != 0 {
                m.indices.extend([a, b, a + 1]);
            }
            if r != rings - 1 {
                m.indices.extend([a + 1, b, b + 1]);
            }
        }
    }
    m
}

/// A torus around +Y: ring radius `major`, tube radius `minor`.
pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
    let segments = segments.max(3);
    let sides = sides.max(3);
    let mut m = Mesh::default();
    for s in 0..=segments {
        let u = s as f32 / segments as f32;
        let phi = u * TAU;
        let ring_dir = Vec3::new(phi.cos(), 0.0, -phi.sin());
        let t = Vec3::new(-phi.sin(), 0.0, -phi.cos());
        for k in 0..=sides {
            let v = k as f32 / sides as f32;
            let psi = v * TAU;
            let n = ring_dir * psi.cos() + Vec3::Y * psi.sin();
            m.positions.push(ring_dir * major + n * minor);
            m.normals.push(n);
            m.tangents.push(t.extend(1.0));
            m.uvs.push(Vec2::new(u * 4.0, v));
        }
    }
    let row = sides + 1;
    for s in 0..segments {
        for k in 0..sides {
            let a = s * row + k;
            let b = a + row;
            m.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    m
}

/// An axis-aligned cube of edge `size`, 24 vertices so that each face has its own normal.
pub fn cube(size: f32) -> Mesh {
    let h = size * 0.5;
    let mut m = Mesh::default();
    // (normal, tangent = +u direction)
    let faces = [
        (Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_X, Vec3::Z),
        (Vec3::Y, Vec3::X),
        (Vec3::NEG_Y, Vec3::X),
        (Vec3::Z, Vec3::X),
        (Vec3::NEG_Z, Vec3::NEG_X),
    ];
    for (n, t) in faces {
        let b = n.cross(t); // +v direction (uv v runs down, so positions use -b for v)
        let base = m.positions.len() as u32;
        for (u, v) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let p = n * h + t * (u - 0.5) * size + b * (0.5 - v) * size;
            m.positions.push(p);
            m.normals.push(n);
            m.tangents.push(Vec4::from((t, 1.0)));
            m.uvs.push(Vec2::new(u, v));
        }
        m.indices
            .extend([base, base + 3, base + 1, base + 1, base + 3, base + 2]);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle's winding must agree with the stored normals (front faces CCW, outward).
    fn assert_outward(m: &Mesh) {
        assert_eq!(m.validate(), Ok(()));
        for [a, b, c] in m.triangles() {
            let (pa, pb, pc) = (
                m.positions[a as usize],
                m.positions[b as usize],
                m.positions[c as usize],
            );
            let face = (pb - pa).cross(pc - pa);
            if face.length() < 1e-9 {
                continue;
            }
            let n = m.normals[a as usize] + m.normals[b as usize] + m.normals[c as usize];
            assert!(face.dot(n) > 0.0, "triangle {a},{b},{c} winds inward");
        }
    }

    #[test]
    fn shapes_are_valid_and_outward() {
        for s in Shape::ALL {
            let m = s.build();
            assert!(m.triangle_count() >= 12, "{}", s.name());
            assert_outward(&m);
            assert_eq!(Shape::from_name(s.name()), Some(s));
        }
    }

    #[test]
    fn tangents_are_perpendicular_to_normals() {
        for s in Shape::ALL {
            let m = s.build();
            for (n, t) in m.normals.iter().zip(&m.tangents) {
                assert!(n.dot(t.truncate()).abs() < 1e-5, "{}", s.name());
                assert!((t.truncate().length() - 1.0).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn tangent_follows_increasing_u() {
        // On the sphere's equator, moving +u along the stored tangent must increase u.
        let m = uv_sphere(1.0, 16, 8);
        let i = 4 * 17 + 3; // ring 4 (equator), segment 3
        let j = i + 1;
        let dp = m.positions[j] - m.positions[i];
        assert!(dp.dot(m.tangents[i].truncate()) > 0.0);
    }
}

/// A flat square of side `size` on y = 0, facing +Y, `segments` quads a side, UVs running
/// 0..`uv_repeat` across it (for tiling a street texture).
pub fn ground(size: f32, segments: u32, uv_repeat: f32) -> Mesh {
    let n = segments.max(1);
    let mut m = Mesh::default();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            m.positions
                .push(Vec3::new((u - 0.5) * size, 0.0, (v - 0.5) * size));
            m.normals.push(Vec3::Y);
            m.tangents.push(Vec4::new(1.0, 0.0, 0.0, 1.0));
            m.uvs.push(Vec2::new(u, v) * uv_repeat);
        }
    }
    let row = n + 1;
    for j in 0..n {
        for i in 0..n {
            let a = j * row + i;
            m.indices
                .extend([a, a + row, a + 1, a + 1, a + row, a + row + 1]);
        }
    }
    m
}

/// Per-texel description of a cobblestone street: which stone a texel belongs to and how far
/// it lies from the mortar.
struct CobbleTexel {
    /// 0 in the mortar, rising to 1 a short way inside a stone.
    edge: f32,
    /// The stone's tone, 0.75..1.1.
    tone: f32,
    /// Fine per-texel roughness noise, 0..1.
    grain: f32,
}

/// Worley-noise cobblestones on a jittered grid of `stones` x `stones` cells, tiling over
/// `size` x `size` texels. Deterministic in `seed`.
fn cobble_texels(size: u32, stones: u32, seed: u64) -> Vec<CobbleTexel> {
    let stones = stones.max(1);
    let hash = |x: u32, y: u32, k: u32| -> f32 {
        let mut h = seed
            ^ (x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
        h ^= (k as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
        h ^= h >> 31;
        h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
        h ^= h >> 29;
        (h >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut out = Vec::with_capacity((size * size) as usize);
    for py in 0..size {
        for px in 0..size {
            let (fx, fy) = (
                px as f32 / size as f32 * stones as f32,
                py as f32 / size as f32 * stones as f32,
            );
            let (cx, cy) = (fx.floor() as i64, fy.floor() as i64);
            // Nearest and second-nearest jittered cell centres (Worley noise): the gap between
            // the two distances is small near the border between stones, the mortar.
            let (mut d1, mut d2, mut id) = (f32::MAX, f32::MAX, (0u32, 0u32));
            for oy in -1..=1 {
                for ox in -1..=1 {
                    let (gx, gy) = (cx + ox, cy + oy);
                    let (wx, wy) = (
                        gx.rem_euclid(stones as i64) as u32,
                        gy.rem_euclid(stones as i64) as u32,
                    );
                    let c = Vec2::new(
                        gx as f32 + 0.2 + 0.6 * hash(wx, wy, 0),
                        gy as f32 + 0.2 + 0.6 * hash(wx, wy, 1),
                    );
                    let d = c.distance(Vec2::new(fx, fy));
                    if d < d1 {
                        (d2, d1, id) = (d1, d, (wx, wy));
                    } else if d < d2 {
                        d2 = d;
                    }
                }
            }
            out.push(CobbleTexel {
                edge: ((d2 - d1) / 0.12).clamp(0.0, 1.0),
                tone: 0.75 + 0.35 * hash(id.0, id.1, 2),
                grain: hash(px, py, 3 + seed as u32 % 7),
            });
        }
    }
    out
}

/// A cobblestone colour texture (RGBA8, sRGB, `size` x `size`, tiling seamlessly): rounded
/// stones on a jittered grid of `stones` x `stones` cells, each a slightly different grey-brown,
/// with dark mortar between. Alpha holds gloss (stones shinier than mortar, with a little
/// variation from texel to texel). Deterministic.
pub fn cobblestones(size: u32, stones: u32, seed: u64) -> Vec<u8> {
    let mut out = Vec::with_capacity((size * size * 4) as usize);
    for t in cobble_texels(size, stones, seed) {
        let stone = Vec3::new(0.46, 0.42, 0.38) * t.tone;
        let mortar = Vec3::new(0.16, 0.15, 0.14);
        let c = mortar.lerp(stone, t.edge.sqrt());
        let srgb = |v: f32| (v.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8;
        let gloss = 40.0 + 150.0 * t.edge * (0.8 + 0.2 * t.grain);
        out.extend([srgb(c.x), srgb(c.y), srgb(c.z), gloss as u8]);
    }
    out
}

/// The tangent-space normal map of [`cobblestones`] with the same `size`, `stones` and `seed`
/// (RGBA8, linear, n * 0.5 + 0.5 with +Z out of the surface, +X along U and +Y along V as the
/// mesh tangents run). Stones are domes rising out of the mortar; `relief` scales the height
/// (in texels of height per unit of the dome profile; about 2-6 looks right). Tiles seamlessly:
/// the slopes are central differences that wrap around the edges.
pub fn cobblestone_normals(size: u32, stones: u32, seed: u64, relief: f32) -> Vec<u8> {
    let texels = cobble_texels(size, stones, seed);
    let height: Vec<f32> = texels
        .iter()
        .map(|t| t.edge.sqrt() * (0.9 + 0.1 * t.tone) + 0.04 * t.grain)
        .collect();
    let n = size as i64;
    let at = |x: i64, y: i64| height[(y.rem_euclid(n) * n + x.rem_euclid(n)) as usize];
    let mut out = Vec::with_capacity((size * size * 4) as usize);
    for y in 0..n {
        for x in 0..n {
            let dx = (at(x + 1, y) - at(x - 1, y)) * 0.5 * relief;
            let dy = (at(x, y + 1) - at(x, y - 1)) * 0.5 * relief;
            let normal = Vec3::new(-dx, -dy, 1.0).normalize();
            let enc = |v: f32| ((v * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0).round() as u8;
            out.extend([enc(normal.x), enc(normal.y), enc(normal.z), 255]);
        }
    }
    out
}

#[cfg(test)]
mod ground_tests {
    use super::*;

    #[test]
    fn ground_faces_up_and_cobblestones_tile() {
        let g = ground(10.0, 4, 3.0);
        assert_eq!(g.validate(), Ok(()));
        assert_eq!(g.triangle_count(), 32);
        let tex = cobblestones(64, 4, 1);
        assert_eq!(tex.len(), 64 * 64 * 4);
        assert_eq!(tex, cobblestones(64, 4, 1));
        // Opposite edges match closely (it tiles): compare column 0 with column 63 + 1 step.
        let px = |x: usize, y: usize| tex[(y * 64 + x) * 4] as i32;
        let seam: i32 = (0..64).map(|y| (px(0, y) - px(63, y)).abs()).sum::<i32>() / 64;
        let inner: i32 = (0..64).map(|y| (px(31, y) - px(32, y)).abs()).sum::<i32>() / 64;
        assert!(seam <= inner + 12, "seam {seam} vs interior {inner}");
        // Mortar and stones differ.
        let (lo, hi) = tex
            .chunks(4)
            .fold((255u8, 0u8), |(a, b), p| (a.min(p[0]), b.max(p[0])));
        assert!(hi - lo > 60);
    }

    #[test]
    fn cobblestone_normals_tilt_at_the_mortar_and_tile() {
        let size = 64;
        let nm = cobblestone_normals(size, 4, 1, 4.0);
        assert_eq!(nm.len(), (size * size * 4) as usize);
        assert_eq!(nm, cobblestone_normals(size, 4, 1, 4.0));
        let tex = cobblestones(size, 4, 1);
        let decode = |i: usize| {
            Vec3::new(
                nm[i * 4] as f32 / 127.5 - 1.0,
                nm[i * 4 + 1] as f32 / 127.5 - 1.0,
                nm[i * 4 + 2] as f32 / 127.5 - 1.0,
            )
        };
        // Every normal is a unit vector out of the surface.
        for i in 0..(size * size) as usize {
            let n = decode(i);
            assert!((n.length() - 1.0).abs() < 0.02, "texel {i}: {n}");
            assert!(n.z > 0.2, "texel {i}: {n}");
        }
        // The stone tops (high gloss) are flatter than the stone borders next to the mortar.
        let (mut top, mut top_n, mut rim, mut rim_n) = (0.0, 0, 0.0, 0);
        for i in 0..(size * size) as usize {
            let gloss = tex[i * 4 + 3];
            if gloss > 170 {
                top += decode(i).z;
                top_n += 1;
            } else if gloss < 110 {
                rim += decode(i).z;
                rim_n += 1;
            }
        }
        assert!(top_n > 0 && rim_n > 0);
        assert!(
            top / top_n as f32 > rim / rim_n as f32 + 0.05,
            "tops {} rims {}",
            top / top_n as f32,
            rim / rim_n as f32
        );
        // No step at the wrap-around seam beyond what the interior has.
        let z = |x: usize, y: usize| nm[(y * size as usize + x) * 4 + 2] as i32;
        let seam: i32 = (0..64).map(|y| (z(0, y) - z(63, y)).abs()).sum::<i32>();
        let inner: i32 = (0..64).map(|y| (z(31, y) - z(32, y)).abs()).sum::<i32>();
        assert!(seam <= inner * 2 + 64, "seam {seam} vs interior {inner}");
    }
}
