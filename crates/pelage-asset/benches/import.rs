//! Import plus preparation of a generated 1,000,000-triangle skinned mesh (a 1000 x 500 quad
//! grid, 501,501 vertices, no NORMAL so normals are computed; 32-joint chain; u32 indices),
//! from a GLB held in memory. Target: under 1 s.

use criterion::{Criterion, criterion_group, criterion_main};
use pelage_asset::gltf::{ImportOptions, import_slice};
use std::path::Path;

fn push(bin: &mut Vec<u8>, views: &mut Vec<String>, bytes: &[u8]) -> usize {
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    views.push(format!(
        r#"{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#,
        bin.len(),
        bytes.len()
    ));
    bin.extend_from_slice(bytes);
    views.len() - 1
}

fn generate() -> Vec<u8> {
    let (w, h) = (1000usize, 500usize);
    let joints = 32usize;
    let mut pos = Vec::new();
    let mut jnt = Vec::new();
    let mut wgt = Vec::new();
    for y in 0..=h {
        for x in 0..=w {
            for v in [
                x as f32 / w as f32,
                y as f32 / h as f32 * 0.5,
                ((x + y) as f32 * 0.01).sin() * 0.01,
            ] {
                pos.extend_from_slice(&v.to_le_bytes());
            }
            let j = (y * (joints - 1) / h) as u8;
            jnt.extend_from_slice(&[j, j + 1, 0, 0]);
            let t = (y * (joints - 1)) as f32 / h as f32 - j as f32;
            for v in [1.0 - t, t, 0.0, 0.0f32] {
                wgt.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    let mut idx = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let a = (y * (w + 1) + x) as u32;
            let (b, c, d) = (a + 1, a + (w + 1) as u32, a + (w + 2) as u32);
            for i in [a, b, c, c, b, d] {
                idx.extend_from_slice(&i.to_le_bytes());
            }
        }
    }
    let mut ibm = Vec::new();
    for j in 0..joints {
        let m = [
            1.,
            0.,
            0.,
            0.,
            0.,
            1.,
            0.,
            0.,
            0.,
            0.,
            1.,
            0.,
            0.,
            -(j as f32) * 0.5 / (joints - 1) as f32,
            0.,
            1.0f32,
        ];
        m.iter()
            .for_each(|v| ibm.extend_from_slice(&v.to_le_bytes()));
    }
    let n = (w + 1) * (h + 1);
    let (mut bin, mut views) = (Vec::new(), Vec::new());
    let vp = push(&mut bin, &mut views, &pos);
    let vj = push(&mut bin, &mut views, &jnt);
    let vw = push(&mut bin, &mut views, &wgt);
    let vi = push(&mut bin, &mut views, &idx);
    let vb = push(&mut bin, &mut views, &ibm);
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let nodes: Vec<String> = (0..joints)
        .map(|j| {
            let child = if j + 1 < joints {
                format!(r#","children":[{}]"#, j + 2)
            } else {
                String::new()
            };
            format!(
                r#"{{"translation":[0,{}{}]}}"#,
                if j == 0 {
                    "0".into()
                } else {
                    format!("{}", 0.5 / (joints - 1) as f32)
                } + ",0",
                child
            )
        })
        .collect();
    let joint_list: Vec<String> = (1..=joints).map(|j| j.to_string()).collect();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0,1]}}],
        "nodes":[{{"mesh":0,"skin":0}},{}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"JOINTS_0":1,"WEIGHTS_0":2}},"indices":3}}]}}],
        "skins":[{{"joints":[{}],"inverseBindMatrices":4}}],
        "accessors":[
          {{"bufferView":{vp},"componentType":5126,"type":"VEC3","count":{n},"min":[0,0,-1],"max":[1,1,1]}},
          {{"bufferView":{vj},"componentType":5121,"type":"VEC4","count":{n}}},
          {{"bufferView":{vw},"componentType":5126,"type":"VEC4","count":{n}}},
          {{"bufferView":{vi},"componentType":5125,"type":"SCALAR","count":{}}},
          {{"bufferView":{vb},"componentType":5126,"type":"MAT4","count":{joints}}}],
        "bufferViews":[{}],
        "buffers":[{{"byteLength":{}}}]}}"#,
        nodes.join(","),
        joint_list.join(","),
        idx.len() / 4,
        views.join(","),
        bin.len()
    );
    let mut json = json.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut glb = Vec::with_capacity(total);
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(json.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&json);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    glb
}

fn bench(c: &mut Criterion) {
    let glb = generate();
    let options = ImportOptions::default();
    let model = import_slice(&glb, Path::new("."), &options).expect("generated GLB imports");
    assert_eq!(model.triangle_count(), 1_000_000);
    let mut group = c.benchmark_group("import");
    group.sample_size(10);
    group.bench_function(
        "1M-triangle skinned GLB: import + validate + normals",
        |b| {
            b.iter(|| {
                import_slice(std::hint::black_box(&glb), Path::new("."), &options).expect("imports")
            })
        },
    );
    group.bench_function("1M-triangle skinned GLB: import + rest pose skinned", |b| {
        b.iter(|| {
            let m = import_slice(&glb, Path::new("."), &options).expect("imports");
            let mats = m.evaluate(&m.pose(None, 0.0));
            m.pose_node(0, &mats)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
