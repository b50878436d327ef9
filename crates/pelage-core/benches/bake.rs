//! Fur bake benchmarks. Target: the default bake (16 x 256 x 256 volume, 40 000 hairs, with
//! mips, fin texture and preview) under 150 ms on the 2-core development machine. Also how the
//! time grows with the hair count and with the slice count, and the voxelization alone.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pelage_core::fur::{self, FurParams, hairs, volume};
use std::hint::black_box;
use std::time::Duration;

fn bench_bake(c: &mut Criterion) {
    let mut g = c.benchmark_group("fur_bake");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1));

    let default = FurParams::default();
    assert_eq!(
        (
            default.density,
            default.slices,
            default.width,
            default.height
        ),
        (40_000, 16, 256, 256)
    );
    g.bench_function("default_16x256x256_40k", |b| {
        b.iter(|| fur::bake(black_box(&default)).unwrap())
    });

    for density in [20_000u32, 40_000, 80_000] {
        let p = FurParams {
            density,
            ..FurParams::default()
        };
        g.bench_with_input(BenchmarkId::new("hairs", density), &p, |b, p| {
            b.iter(|| fur::bake(p).unwrap())
        });
    }
    for slices in [8u32, 16, 32] {
        let p = FurParams {
            slices,
            ..FurParams::default()
        };
        g.bench_with_input(BenchmarkId::new("slices", slices), &p, |b, p| {
            b.iter(|| fur::bake(p).unwrap())
        });
    }

    // The stages apart: growing hairs, and voxelizing them (level 0 only).
    g.bench_function("stage/generate_40k", |b| {
        b.iter(|| hairs::generate(black_box(&default)))
    });
    let grown = hairs::generate(&default);
    let size = volume::VolumeSize {
        slices: 16,
        width: 256,
        height: 256,
    };
    g.bench_function("stage/voxelize_40k", |b| {
        b.iter(|| volume::voxelize(black_box(&grown), size, &|| {}))
    });
    let baked = fur::bake(&default).unwrap();
    g.bench_function("stage/mips", |b| {
        b.iter(|| fur::mips::mip_chain(baked.volume.levels[0].clone(), 256, 256, 16))
    });
    let fin_depth = baked.params.fin_depth; // the automatic depth, as resolved by the bake
    g.bench_function("stage/fin", |b| {
        b.iter(|| fur::fin::fin_texture(black_box(&grown), 256, 128, fin_depth))
    });
    g.bench_function("stage/preview", |b| {
        b.iter(|| fur::preview::preview(black_box(&grown), &default))
    });
    g.finish();
}

criterion_group!(benches, bench_bake);
criterion_main!(benches);
