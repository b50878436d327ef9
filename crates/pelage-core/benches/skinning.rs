//! CPU reference skinning of 100,000 vertices (4 influences each, with normals and tangents)
//! against 64 joints. Target: under 5 ms on 2 cores.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Mat4, Quat, Vec3, Vec4};
use pelage_core::mesh::Mesh;
use pelage_core::skinning::{SkinnedVertices, skin};

fn mesh(n: usize, joints: usize) -> Mesh {
    let f = |i: usize, k: u32| {
        ((i as u32).wrapping_mul(2654435761).wrapping_add(k) >> 8) as f32 / (1u32 << 24) as f32
    };
    Mesh {
        positions: (0..n)
            .map(|i| Vec3::new(f(i, 1), f(i, 2), f(i, 3)))
            .collect(),
        normals: (0..n)
            .map(|i| Vec3::new(f(i, 4) - 0.5, 1.0, f(i, 5) - 0.5).normalize())
            .collect(),
        tangents: (0..n).map(|_| Vec4::new(1.0, 0.0, 0.0, 1.0)).collect(),
        joints: (0..n)
            .map(|i| [0, 1, 2, 3].map(|k| ((i + k * 7) % joints) as u16))
            .collect(),
        weights: (0..n)
            .map(|i| [0.4, 0.3, 0.2 + 0.05 * f(i, 6), 0.1])
            .collect(),
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let joints = 64;
    let m = mesh(100_000, joints);
    let matrices: Vec<Mat4> = (0..joints)
        .map(|j| {
            Mat4::from_rotation_translation(
                Quat::from_rotation_y(j as f32 * 0.1),
                Vec3::splat(j as f32),
            )
        })
        .collect();
    let mut out = SkinnedVertices::default();
    c.bench_function("skin 100k vertices (positions, normals, tangents)", |b| {
        b.iter(|| {
            skin(std::hint::black_box(&m), &matrices, &mut out);
            std::hint::black_box(&out);
        })
    });
    let positions_only = Mesh {
        normals: Vec::new(),
        tangents: Vec::new(),
        ..m.clone()
    };
    c.bench_function("skin 100k vertices (positions only)", |b| {
        b.iter(|| skin(std::hint::black_box(&positions_only), &matrices, &mut out))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
