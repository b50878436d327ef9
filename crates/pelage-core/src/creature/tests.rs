//! Properties of the default creature: a closed, consistently oriented, connected skin of
//! about 20,000 triangles, at least 40 bones, normalised four-bone weights, usable UVs and
//! tangents, clips that loop, planted paws, determinism and parameter errors.

use std::collections::HashMap;
use std::sync::OnceLock;

use glam::Vec3;

use super::*;
use crate::edges::weld;

fn default_model() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| build(&CreatureParams::default()).expect("default creature builds"))
}

fn skin(model: &Model) -> &Mesh {
    &model.meshes[0].primitives[0].mesh
}

#[test]
fn skin_is_closed_manifold_and_consistently_oriented() {
    let mesh = skin(default_model());
    let w = weld(mesh);
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for [a, b, c] in mesh.triangles() {
        let (a, b, c) = (w[a as usize], w[b as usize], w[c as usize]);
        assert!(
            a != b && b != c && a != c,
            "degenerate triangle after welding"
        );
        for e in [(a, b), (b, c), (c, a)] {
            *directed.entry(e).or_default() += 1;
        }
    }
    for (&(a, b), &count) in &directed {
        assert_eq!(count, 1, "directed edge {a}->{b} used {count} times");
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "edge {a}-{b} has no opposite half-edge (boundary or flipped face)"
        );
    }
    // One piece: every welded vertex reachable from the first.
    let mut adj: HashMap<u32, Vec<u32>> = HashMap::new();
    for &(a, b) in directed.keys() {
        adj.entry(a).or_default().push(b);
    }
    let start = *adj.keys().min().unwrap();
    let mut seen = std::collections::HashSet::from([start]);
    let mut stack = vec![start];
    while let Some(v) = stack.pop() {
        for &n in &adj[&v] {
            if seen.insert(n) {
                stack.push(n);
            }
        }
    }
    assert_eq!(seen.len(), adj.len(), "the skin is not one connected piece");
    // Closed and oriented outward: the signed volume is positive.
    let volume: f32 = mesh
        .triangles()
        .map(|[a, b, c]| {
            let p = |i: u32| mesh.positions[i as usize];
            p(a).dot(p(b).cross(p(c))) / 6.0
        })
        .sum();
    assert!(volume > 0.0, "signed volume {volume}");
}

#[test]
fn triangle_and_bone_budget() {
    let m = default_model();
    let t = m.triangle_count() as f32;
    assert!((16_000.0..=24_000.0).contains(&t), "{t} triangles");
    assert!(
        m.skins[0].joint_count() >= 40,
        "{} bones",
        m.skins[0].joint_count()
    );
    let small = build(&CreatureParams {
        detail: 0.5,
        ..Default::default()
    })
    .unwrap();
    let ts = small.triangle_count() as f32;
    assert!(
        (0.15 * t..=0.35 * t).contains(&ts),
        "detail 0.5 gave {ts} triangles, detail 1 {t}"
    );
}

#[test]
fn weights_are_four_normalised_influences() {
    let mesh = skin(default_model());
    let joints = default_model().skins[0].joint_count();
    for (v, (w, j)) in mesh.weights.iter().zip(&mesh.joints).enumerate() {
        let sum: f32 = w.iter().sum();
        assert!(
            (sum - 1.0).abs() <= 1e-5,
            "vertex {v}: weights sum to {sum}"
        );
        assert!(
            w.iter().all(|&x| (0.0..=1.0).contains(&x)),
            "vertex {v}: {w:?}"
        );
        assert!(j.iter().all(|&j| (j as usize) < joints));
    }
}

#[test]
fn the_groom_atlas_keeps_every_part_apart() {
    // Set 0's charts overlap (each starts at its own origin); set 1 holds them apart in the
    // unit square, so that a groom painted on the left leg leaves the right one alone.
    let mesh = skin(default_model());
    assert_eq!(mesh.uvs1.len(), mesh.vertex_count());
    assert!(
        (mesh.uvs1.iter()).all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y))
    );
    let at = [(mesh, glam::Mat4::IDENTITY)];
    let set0 = crate::groom::GroomCanvas::new(&at, 512, 512, 0);
    let set1 = crate::groom::GroomCanvas::new(&at, 512, 512, 1);
    println!(
        "overlap: set 0 {:.3}, set 1 {:.4} ({} texels covered of 512^2)",
        set0.overlap(),
        set1.overlap(),
        set1.covered
    );
    assert!(set0.overlap() > 0.2, "{}", set0.overlap());
    assert!(set1.overlap() < 0.01, "{}", set1.overlap());
    // The square is used: the charts cover a good part of it.
    assert!(set1.covered > 512 * 512 / 4, "{}", set1.covered);
}

#[test]
fn uvs_normals_tangents_and_colours_are_usable() {
    let mesh = skin(default_model());
    let n = mesh.vertex_count();
    assert_eq!(mesh.uvs.len(), n);
    assert_eq!(mesh.colors.len(), n);
    assert_eq!(mesh.tangents.len(), n);
    for (t, nrm) in mesh.tangents.iter().zip(&mesh.normals) {
        assert!(
            (t.truncate().length() - 1.0).abs() < 1e-3 && t.w.abs() == 1.0,
            "{t}"
        );
        assert!((nrm.length() - 1.0).abs() < 1e-3);
    }
    // UV area against 3D area: no collapsed charts, and roughly isometric on the whole.
    let mut degenerate = 0;
    let mut ratios = Vec::new();
    for [a, b, c] in mesh.triangles() {
        let (a, b, c) = (a as usize, b as usize, c as usize);
        let area3 = (mesh.positions[b] - mesh.positions[a])
            .cross(mesh.positions[c] - mesh.positions[a])
            .length();
        let (ua, ub, uc) = (mesh.uvs[a], mesh.uvs[b], mesh.uvs[c]);
        let area2 = (ub - ua).perp_dot(uc - ua).abs();
        if area3 > 0.0 {
            let r = area2 / area3;
            if r < 0.05 {
                degenerate += 1;
            }
            ratios.push(r);
        }
    }
    ratios.sort_by(f32::total_cmp);
    let median = ratios[ratios.len() / 2];
    assert!(
        (0.6..=1.6).contains(&median),
        "median UV/3D area ratio {median}"
    );
    let frac = degenerate as f32 / ratios.len() as f32;
    assert!(
        frac < 0.02,
        "{:.2}% of triangles have collapsed UVs",
        frac * 100.0
    );
    // Fur length: short muzzle and paws, long ruff and tail.
    let alpha: Vec<f32> = mesh.colors.iter().map(|c| c.w).collect();
    assert!(alpha.iter().all(|a| (0.0..=1.0).contains(a)));
    let lo = alpha.iter().copied().fold(1.0, f32::min);
    let hi = alpha.iter().copied().fold(0.0, f32::max);
    assert!(lo < 0.3 && hi > 0.8, "fur length range {lo}..{hi}");
}

fn locals_equal(m: &Model, clip: usize, t0: f32, t1: f32) -> f32 {
    let a = m.evaluate(&m.pose(Some(clip), t0));
    let b = m.evaluate(&m.pose(Some(clip), t1));
    a.world
        .iter()
        .zip(&b.world)
        .map(|(x, y)| {
            (*x - *y)
                .abs()
                .to_cols_array()
                .into_iter()
                .fold(0.0, f32::max)
        })
        .fold(0.0, f32::max)
}

#[test]
fn clips_loop_without_a_jump() {
    let m = default_model();
    let names: Vec<_> = m
        .clips
        .iter()
        .map(|c| c.name.clone().unwrap_or_default())
        .collect();
    assert_eq!(names, ["walk", "trot", "idle"]);
    for (c, clip) in m.clips.iter().enumerate() {
        let d = clip.duration();
        assert!(d > 0.3, "{} lasts {d} s", names[c]);
        let jump = locals_equal(m, c, 0.0, d);
        assert!(
            jump <= 1e-5,
            "{}: first and last pose differ by {jump}",
            names[c]
        );
        // And it really moves.
        assert!(
            locals_equal(m, c, 0.0, d * 0.5) > 1e-3,
            "{} is static",
            names[c]
        );
    }
}

#[test]
fn walk_is_four_beat_with_planted_paws() {
    let m = default_model();
    let names = ["thigh_L", "upper_arm_L", "thigh_R", "upper_arm_R"];
    let paw = |name: &str| -> usize {
        let leg = m
            .hierarchy
            .nodes()
            .iter()
            .position(|n| n.name.as_deref() == Some(name))
            .unwrap();
        // leg root -> middle -> distal -> paw
        let mut j = leg;
        for _ in 0..3 {
            j = m.hierarchy.nodes()[j].children[0];
        }
        j
    };
    let walk = &m.clips[0];
    let d = walk.duration();
    let steps = 60;
    // Lowest paw height per leg over time; a paw is "down" when near the ground.
    let heights: Vec<Vec<f32>> = (0..steps)
        .map(|s| {
            let mats = m.evaluate(&m.pose(Some(0), d * s as f32 / steps as f32));
            names
                .iter()
                .map(|n| mats.world[paw(n)].transform_point3(Vec3::ZERO).y)
                .collect()
        })
        .collect();
    let ground: Vec<f32> = (0..4)
        .map(|l| heights.iter().map(|h| h[l]).fold(f32::MAX, f32::min))
        .collect();
    // A paw is down when within 3 mm of its lowest point. With the IK keeping planted paws on
    // the ground, each is down for most of the cycle (duty factor 0.65).
    let mut lift = [0usize; 4];
    for l in 0..4 {
        let up = |s: usize| heights[s][l] > ground[l] + 0.003;
        let down = (0..steps).filter(|&s| !up(s)).count();
        assert!(
            down as f32 >= 0.55 * steps as f32,
            "leg {} is on the ground for only {down} of {steps} samples",
            names[l]
        );
        lift[l] = (0..steps)
            .find(|&s| up(s) && !up((s + steps - 1) % steps))
            .unwrap();
    }
    // LH, LF, RH, RF a quarter cycle apart.
    for l in 1..4 {
        let gap = (lift[l] + steps - lift[l - 1]) % steps;
        assert!(
            (gap as i32 - steps as i32 / 4).abs() <= 2,
            "lift-offs {lift:?}"
        );
    }
}

#[test]
fn same_seed_same_model_other_seed_other_model() {
    let p = CreatureParams {
        detail: 0.4,
        ..Default::default()
    };
    let a = build(&p).unwrap();
    let b = build(&p).unwrap();
    assert_eq!(a, b);
    let c = build(&CreatureParams { seed: 7, ..p }).unwrap();
    assert_ne!(skin(&a).positions, skin(&c).positions);
}

#[test]
fn parameters_are_validated_with_the_field_and_range() {
    let e = build(&CreatureParams {
        leg_length: 3.0,
        ..Default::default()
    })
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "creature parameter `leg_length` = 3 is outside its range 0.6..=1.5"
    );
    let e = CreatureParams {
        detail: f32::NAN,
        ..Default::default()
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.field, "detail");
    let p: CreatureParams = toml::from_str("seed = 3\nsnout_length = 1.2").unwrap();
    assert_eq!(p.seed, 3);
    assert_eq!(p.snout_length, 1.2);
    assert!(toml::from_str::<CreatureParams>("snout = 1").is_err());
    // Extreme but valid proportions still give a closed skin.
    for p in [
        CreatureParams {
            leg_length: 1.5,
            body_length: 0.6,
            snout_length: 1.6,
            tail_length: 0.3,
            detail: 0.4,
            ..Default::default()
        },
        CreatureParams {
            leg_length: 0.6,
            body_length: 1.6,
            girth: 1.4,
            tail_length: 1.6,
            ear_size: 1.6,
            detail: 0.4,
            ..Default::default()
        },
    ] {
        let m = build(&p).unwrap();
        let mesh = skin(&m);
        let w = weld(mesh);
        let mut directed = std::collections::HashSet::new();
        for [a, b, c] in mesh.triangles() {
            let (a, b, c) = (w[a as usize], w[b as usize], w[c as usize]);
            for e in [(a, b), (b, c), (c, a)] {
                assert!(directed.insert(e), "{p:?}: edge used twice");
            }
        }
        assert!(
            directed.iter().all(|&(a, b)| directed.contains(&(b, a))),
            "{p:?}: open"
        );
    }
}

#[test]
fn clip_cycles_are_found_with_and_without_root_motion() {
    let m = default_model();
    for c in 0..m.clips.len() {
        let cycle = m.clip_cycle(c).expect("the creature's clips loop");
        assert_eq!(cycle.root_motion, None, "in place, nothing moves on");
    }
    let walking = build(&CreatureParams {
        root_motion: true,
        ..Default::default()
    })
    .unwrap();
    let cycle = walking
        .clip_cycle(0)
        .expect("a walk with root motion still loops");
    let (node, stride) = cycle
        .root_motion
        .expect("the root moves on a stride a cycle");
    assert!(stride.z > 0.0 && stride.x.abs() < 1e-4, "{stride}");
    // Looped, the walk carries on without a jump across the cycle's seam, forward and back.
    let d = cycle.duration;
    for seam in [d, 0.0, -d] {
        let a = walking.evaluate(&walking.pose_looped(0, &cycle, seam - 1e-3));
        let b = walking.evaluate(&walking.pose_looped(0, &cycle, seam + 1e-3));
        let jump = (a.world[node].w_axis - b.world[node].w_axis).length();
        assert!(
            jump < 0.01 * stride.length(),
            "seam at {seam}: root jumps {jump}"
        );
    }
    // A clip whose last pose turns a joint away from its first does not loop.
    let mut once = walking.clone();
    let turned = (once.clips[0].channels.iter_mut()).find_map(|c| match &mut c.sampler.values {
        crate::animation::Values::Rotation(v) => Some(v),
        _ => None,
    });
    let last = turned.expect("a rotation channel").last_mut().unwrap();
    *last = glam::Quat::from_rotation_x(1.0) * *last;
    assert!(once.clip_cycle(0).is_none());
}

/// The fraction of `mesh`'s vertices that pass `select` whose grooming direction (the bitangent
/// B = cross(N, T) x handedness, which `FurLook::groom` bends the hair along) points along
/// `flow` by more than 60 degrees' worth (cosine 0.5).
fn groomed_along(mesh: &Mesh, select: impl Fn(Vec3, Vec3) -> bool, flow: Vec3) -> f32 {
    let (mut hits, mut total) = (0, 0);
    for i in 0..mesh.positions.len() {
        let (p, n, t) = (mesh.positions[i], mesh.normals[i], mesh.tangents[i]);
        if !select(p, n) {
            continue;
        }
        let b = n.cross(t.truncate()).normalize_or_zero() * t.w.signum();
        total += 1;
        // Along the flow as it lies on the surface.
        let f = (flow - n * flow.dot(n)).normalize_or_zero();
        if b.dot(f) > 0.5 {
            hits += 1;
        }
    }
    assert!(total > 50, "only {total} vertices selected");
    hits as f32 / total as f32
}

#[test]
fn the_coat_is_groomed_head_to_tail_and_down_the_legs() {
    let model = default_model();
    let mesh = skin(model);
    let bounds = mesh.bounds();
    let top = bounds.max.y;
    // The back between the shoulders and the hips: toward the tail (-Z).
    let back = groomed_along(
        mesh,
        |p, n| n.y > 0.8 && p.z.abs() < 0.15 && p.y > 0.5 * top,
        Vec3::NEG_Z,
    );
    assert!(
        back > 0.9,
        "{:.0}% of the back groomed toward the tail",
        back * 100.0
    );
    // The lower legs: down.
    let legs = groomed_along(
        mesh,
        |p, n| p.y < 0.2 * top && p.y > 0.06 * top && n.y.abs() < 0.3,
        Vec3::NEG_Y,
    );
    assert!(
        legs > 0.9,
        "{:.0}% of the lower legs groomed down",
        legs * 100.0
    );
}

#[test]
fn the_face_has_bare_glossy_eyes_and_nose_on_the_head() {
    let model = default_model();
    let prims = &model.meshes[0].primitives;
    assert_eq!(prims.len(), 2, "the skin and the bare parts");
    let bare = &prims[1].mesh;
    assert!(
        bare.colors.iter().all(|c| c.w == 0.0),
        "no fur on the eyes and nose"
    );
    let head = model
        .hierarchy
        .nodes()
        .iter()
        .position(|n| n.name.as_deref() == Some("head"))
        .expect("a head bone");
    assert!(bare.joints.iter().all(|j| j[0] as usize == head));
    // Three pieces (two eyes, a nose), in front of the head joint, the nose farthest forward,
    // each touching the skin: some vertices inside the body, some out.
    let skin_bounds = skin(model).bounds();
    let b = bare.bounds();
    assert!(
        b.max.z <= skin_bounds.max.z + 0.02 && b.min.z > 0.0,
        "{b:?}"
    );
    let material = &model.materials[prims[1].material.unwrap()];
    assert!(material.roughness_factor < 0.5, "glossy");
}

#[test]
fn a_fox_and_a_bear_cub_are_a_few_numbers_away() {
    let fox: CreatureParams =
        toml::from_str(include_str!("../../../../presets/creatures/fox.toml")).unwrap();
    let cub: CreatureParams =
        toml::from_str(include_str!("../../../../presets/creatures/bear-cub.toml")).unwrap();
    for p in [fox, cub] {
        let m = build(&CreatureParams { detail: 0.5, ..p }).unwrap();
        assert_eq!(m.meshes[0].primitives.len(), 2);
        m.validate().unwrap();
    }
    let wolf = build(&CreatureParams {
        detail: 0.5,
        ..Default::default()
    })
    .unwrap();
    let fox = build(&CreatureParams { detail: 0.5, ..fox }).unwrap();
    let (w, f) = (skin(&wolf).bounds(), skin(&fox).bounds());
    assert!(f.diagonal() < 0.8 * w.diagonal(), "the fox is smaller");
    let colour = |m: &Model| {
        let c = &skin(m).colors;
        c.iter().map(|c| c.truncate()).sum::<Vec3>() / c.len() as f32
    };
    let (cw, cf) = (colour(&wolf), colour(&fox));
    assert!(
        cf.x / cf.z > 1.3 * cw.x / cw.z,
        "the fox is redder: {cf} against {cw}"
    );
}
