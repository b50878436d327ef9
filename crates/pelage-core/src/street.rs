//! The demo's street at dusk, generated: two rows of town houses facing each other across a
//! cobbled street, their windows lit or dark, and street lamps along both kerbs, each a post, an
//! arm and a glowing lantern with a [`SpotLight`] under it shining down on the street.
//!
//! Everything is in units of `size` (the character's size), the street runs along Z, centred
//! on X = 0, the ground at Y = 0. Pure CPU: meshes with vertex colours (the houses' walls, roofs,
//! dark windows, the lamp posts), one mesh of lit window panes and one of lantern glass (both
//! drawn emissive), and the lamps. Deterministic: a seed picks the houses' sizes, colours and
//! which windows are lit, through SplitMix64 only.

use glam::{Mat3, Mat4, Quat, Vec3, Vec4};

use crate::camera::SpotLight;
use crate::fur::rng::SplitMix64;
use crate::mesh::Mesh;
use crate::procedural::cube;

/// Half the street's width, kerb to kerb, in sizes: the house fronts stand here.
pub const HALF_WIDTH: f32 = 2.6;

/// The street, built by [`street`].
#[derive(Debug, Clone)]
pub struct Street {
    /// Walls, roofs, ledges, dark windows and lamp posts, coloured per vertex.
    pub buildings: Mesh,
    /// The lit window panes (to draw emissive, warm).
    pub windows: Mesh,
    /// The lanterns' glass (to draw emissive, bright).
    pub lanterns: Mesh,
    /// One light under each lantern, pointing down.
    pub lamps: Vec<SpotLight>,
}

/// Appends `part` placed by `m`, coloured `colour`, to `into`.
fn place(into: &mut Mesh, part: &Mesh, m: Mat4, colour: Vec4) {
    let base = into.positions.len() as u32;
    let normal = Mat3::from_mat4(m).inverse().transpose();
    let linear = Mat3::from_mat4(m);
    into.positions
        .extend(part.positions.iter().map(|&p| m.transform_point3(p)));
    into.normals.extend(
        part.normals
            .iter()
            .map(|&n| (normal * n).normalize_or(Vec3::Y)),
    );
    into.tangents.extend(
        (part.tangents.iter()).map(|t| (linear * t.truncate()).normalize_or(Vec3::X).extend(t.w)),
    );
    into.uvs.extend(part.uvs.iter().copied());
    into.colors
        .extend(std::iter::repeat_n(colour, part.positions.len()));
    into.indices.extend(part.indices.iter().map(|i| base + i));
}

/// A box of `extent` (full sizes along X, Y, Z) with its centre at `centre`.
fn block(into: &mut Mesh, centre: Vec3, extent: Vec3, colour: Vec4) {
    let unit = cube(1.0);
    place(
        into,
        &unit,
        Mat4::from_scale_rotation_translation(extent, Quat::IDENTITY, centre),
        colour,
    );
}

/// Lamp colour: a sodium-warm white.
pub const LAMP_COLOR: Vec3 = Vec3::new(1.0, 0.76, 0.5);

/// The street for a character of `size`, from `z0` to `z1` (world units), lamps every
/// `lamp_spacing` sizes alternating sides, starting at `first_lamp` (world Z), the lamps'
/// irradiance on the street straight below them `brightness`.
pub fn street(
    size: f32,
    z0: f32,
    z1: f32,
    first_lamp: f32,
    lamp_spacing: f32,
    brightness: f32,
    seed: u64,
) -> Street {
    let s = size.max(1e-6);
    let mut rng = SplitMix64::new(seed ^ 0x0005_7EE7_u64);
    let mut buildings = Mesh::default();
    let mut windows = Mesh::default();
    let mut lanterns = Mesh::default();
    let walls = [
        Vec4::new(0.30, 0.17, 0.11, 1.0), // brick
        Vec4::new(0.42, 0.38, 0.32, 1.0), // limestone
        Vec4::new(0.26, 0.24, 0.22, 1.0), // grey render
        Vec4::new(0.36, 0.24, 0.16, 1.0), // sandstone
    ];
    let dark_glass = Vec4::new(0.02, 0.025, 0.035, 1.0);
    let ledge = Vec4::new(0.5, 0.47, 0.42, 1.0);
    for side in [-1.0f32, 1.0] {
        let mut z = z0;
        while z < z1 {
            let width = s * rng.range(2.2, 3.6);
            let height = s * rng.range(2.8, 4.6);
            let depth = s * 2.0;
            let wall = walls[(rng.next_u64() % walls.len() as u64) as usize];
            let front = side * HALF_WIDTH * s;
            let cx = front + side * depth * 0.5;
            let cz = z + width * 0.5;
            block(
                &mut buildings,
                Vec3::new(cx, height * 0.5, cz),
                Vec3::new(depth, height, width * 0.985),
                wall,
            );
            // A cornice along the top and a ledge above the ground floor.
            block(
                &mut buildings,
                Vec3::new(front + side * 0.02 * s, height - 0.06 * s, cz),
                Vec3::new(0.16 * s, 0.12 * s, width),
                ledge,
            );
            block(
                &mut buildings,
                Vec3::new(front, 1.05 * s, cz),
                Vec3::new(0.08 * s, 0.05 * s, width * 0.985),
                ledge,
            );
            // Windows: rows of tall panes a floor apart, a few lit.
            let floors = ((height / s - 0.6) / 1.05).floor().max(1.0) as u32;
            let columns = ((width / s) / 0.9).floor().max(1.0) as u32;
            for f in 0..floors {
                for c in 0..columns {
                    let wz = z + width * (c as f32 + 0.5) / columns as f32;
                    let wy = s * (0.6 + 1.05 * f as f32) + 0.2 * s;
                    let centre = Vec3::new(front - side * 0.01 * s, wy, wz);
                    let extent = Vec3::new(0.03 * s, 0.55 * s, 0.38 * s);
                    if rng.next_f32() < 0.38 {
                        block(&mut windows, centre, extent, Vec4::ONE);
                    } else {
                        block(&mut buildings, centre, extent, dark_glass);
                    }
                }
            }
            z += width;
        }
    }
    // Street lamps: a post at the kerb, an arm over the street, a lantern, a light.
    let iron = Vec4::new(0.05, 0.05, 0.055, 1.0);
    let mut lamps = Vec::new();
    let post_height = 2.3 * s;
    let mut z = first_lamp;
    let mut side = 1.0f32;
    while z < z1 {
        let x = side * (HALF_WIDTH - 0.35) * s;
        block(
            &mut buildings,
            Vec3::new(x, post_height * 0.5, z),
            Vec3::new(0.06 * s, post_height, 0.06 * s),
            iron,
        );
        block(
            &mut buildings,
            Vec3::new(x, 0.05 * s, z),
            Vec3::new(0.14 * s, 0.1 * s, 0.14 * s),
            iron,
        );
        let arm = 0.45 * s;
        let head = Vec3::new(x - side * arm, post_height - 0.05 * s, z);
        block(
            &mut buildings,
            Vec3::new(x - side * arm * 0.5, post_height, z),
            Vec3::new(arm, 0.035 * s, 0.035 * s),
            iron,
        );
        block(
            &mut buildings,
            head + Vec3::Y * 0.02 * s,
            Vec3::new(0.2 * s, 0.04 * s, 0.2 * s),
            iron,
        );
        block(
            &mut lanterns,
            head - Vec3::Y * 0.09 * s,
            Vec3::new(0.14 * s, 0.16 * s, 0.14 * s),
            Vec4::ONE,
        );
        let position = head - Vec3::Y * 0.2 * s;
        let h = position.y;
        let mut lamp = SpotLight {
            position,
            direction: Vec3::NEG_Y,
            color: LAMP_COLOR,
            range: 2.0 * h,
            inner: 25f32.to_radians(),
            outer: 72f32.to_radians(),
        };
        // `brightness` on the street straight below, after the falloff and the range window.
        lamp.color *= brightness / lamp.reach(Vec3::new(position.x, 0.0, position.z));
        lamps.push(lamp);
        z += lamp_spacing * s;
        side = -side;
    }
    Street {
        buildings,
        windows,
        lanterns,
        lamps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_street_is_lined_with_houses_and_lit_by_lamps() {
        let st = street(1.0, -5.0, 10.0, 0.0, 3.0, 1.2, 7);
        for m in [&st.buildings, &st.windows, &st.lanterns] {
            m.validate().unwrap();
            assert!(!m.indices.is_empty());
        }
        // Houses on both sides, none in the street (the cornices overhang it by under 0.1).
        let mut sides = [false; 2];
        for p in &st.buildings.positions {
            if p.y > 2.5 {
                assert!(p.x.abs() >= HALF_WIDTH - 0.1, "{p} stands in the street");
                sides[usize::from(p.x > 0.0)] = true;
            }
        }
        assert_eq!(sides, [true, true]);
        assert_eq!(st.lamps.len(), 4, "lamps at 0, 3, 6, 9");
        for l in &st.lamps {
            // The street below a lamp gets the brightness asked for, and it fades with distance.
            let below = Vec3::new(l.position.x, 0.0, l.position.z);
            let e = l.color.x * l.reach(below);
            assert!((e - 1.2 * LAMP_COLOR.x).abs() < 0.05 * 1.2, "{e}");
            let far = below + Vec3::Z * 2.5;
            assert!(l.color.x * l.reach(far) < 0.5 * e);
            assert_eq!(l.reach(below + Vec3::Z * 50.0), 0.0, "out of range");
        }
        // Same seed, same street; another seed, other houses.
        assert_eq!(
            street(1.0, -5.0, 10.0, 0.0, 3.0, 1.2, 7)
                .buildings
                .positions,
            st.buildings.positions
        );
        assert_ne!(
            street(1.0, -5.0, 10.0, 0.0, 3.0, 1.2, 8)
                .buildings
                .positions,
            st.buildings.positions
        );
    }
}
