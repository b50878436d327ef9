//! Building the procedural creature (rig, implicit body, marching tetrahedra, relaxation,
//! weights, UV charts, tangents, three clips) at detail 1 (~20,000 triangles) and 0.5.
//! Target: well under a second at detail 1 in release on 2 cores.

use criterion::{Criterion, criterion_group, criterion_main};
use pelage_core::creature::{CreatureParams, build};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("creature");
    g.sample_size(10);
    for detail in [0.5f32, 1.0] {
        let p = CreatureParams {
            detail,
            ..Default::default()
        };
        g.bench_function(format!("build_detail_{detail}"), |b| {
            b.iter(|| build(&p).expect("builds"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
