//! `pelage render --export-reference DIR`: the frame as a path tracer needs it
//! ([`pelage_asset::reference_scene`]). Every hair of the groom is grown again, at the bake's
//! density over the model's texture area (a tile of the volume holds the bake's `density`
//! hairs, and the look tiles it `tiling` times across a unit of UV), expanded on the GPU exactly
//! as the strands are drawn (posed, combed, groomed, clumped) and read back; each hair's colour
//! is the fur's albedo at its root (the look's tint, the material's factor and base-colour map,
//! the vertex colour, the per-hair variation) toward the look's tip colour, and its radius the
//! bake's (its shape's taper, its thickness in tile widths) on a tile as wide as the shells lay
//! it on the mesh.

use super::{
    Ground, Grown, RenderArgs, Subject, frame_light, frame_stage, posed_parts, render_frame,
    subject_bounds,
};
use anyhow::Context;
use glam::{Vec2, Vec3};
use pelage_asset::reference_scene::{
    RefAmbient, RefCamera, RefHair, RefLight, RefMesh, ReferenceScene, sun_strength,
};
use pelage_core::fur::strands::{GrowOptions, MAX_STRANDS, clump_cell, grow_groomed};
use pelage_core::mesh::Mesh;
use pelage_render::{GpuContext, GpuFur, ImageRef, OffscreenTarget, Renderer};

/// The map's linear RGB at `uv` (repeating, nearest texel).
fn sample(map: &ImageRef<'_>, uv: Vec2) -> Vec3 {
    let (w, h, rgba) = (map.width, map.height, map.rgba);
    let x = (uv.x.rem_euclid(1.0) * w as f32) as u32 % w;
    let y = (uv.y.rem_euclid(1.0) * h as f32) as u32 % h;
    let i = ((y * w + x) * 4) as usize;
    Vec3::new(
        pelage_asset::output::srgb8_to_linear(rgba[i]),
        pelage_asset::output::srgb8_to_linear(rgba[i + 1]),
        pelage_asset::output::srgb8_to_linear(rgba[i + 2]),
    )
}

/// The mesh's area in UV space (set 0), where its fur grows (local length above 0).
fn uv_area(mesh: &Mesh) -> f64 {
    if mesh.uvs.len() != mesh.positions.len() {
        return 0.0;
    }
    let furry = |i: u32| mesh.colors.get(i as usize).is_none_or(|c| c.w > 0.0);
    mesh.indices
        .chunks_exact(3)
        .filter(|t| t.iter().any(|&i| furry(i)))
        .map(|t| {
            let (a, b, c) = (
                mesh.uvs[t[0] as usize],
                mesh.uvs[t[1] as usize],
                mesh.uvs[t[2] as usize],
            );
            f64::from((b - a).perp_dot(c - a).abs()) * 0.5
        })
        .sum()
}

/// One furry part: its fur, the mesh it grew on, and how wide one tile of the fur volume is on
/// it in the world (the shells' scale: the mesh's world size per unit of UV over the tiling).
struct Part<'a> {
    fur: &'a mut GpuFur,
    mesh: &'a Mesh,
    tile: f32,
}

/// World units per unit of UV on `mesh` placed at `positions` (its posed vertices): the square
/// root of its world area over its UV area; `None` without UVs.
fn world_per_uv(positions: &[Vec3], mesh: &Mesh) -> Option<f32> {
    let uv = uv_area(mesh);
    if uv <= 0.0 || positions.len() != mesh.positions.len() {
        return None;
    }
    let area: f64 = (mesh.indices.chunks_exact(3))
        .map(|t| {
            let (a, b, c) = (
                positions[t[0] as usize],
                positions[t[1] as usize],
                positions[t[2] as usize],
            );
            f64::from((b - a).cross(c - a).length()) * 0.5
        })
        .sum();
    Some((area / uv).sqrt() as f32)
}

/// The hairs a bake's density puts on `mesh`.
fn groom_hairs(grown: &Grown, look_tiling: f32, mesh: &Mesh) -> f64 {
    f64::from(grown.params.density) * f64::from(look_tiling).powi(2) * uv_area(mesh)
}

/// Builds the reference scene of the frame `args` describe (drawn already: this draws the frame
/// once more with every hair as a strand, to read the hairs back).
pub(super) fn export(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    subject: &mut Subject,
    ground: Option<&Ground>,
    args: &RenderArgs,
    grown: &Grown,
    target: &OffscreenTarget,
) -> anyhow::Result<ReferenceScene> {
    let time = args.time;
    let bounds = subject_bounds(subject, time);
    let (scene, stage) = frame_stage(bounds, args);
    let (camera, light) = (scene.camera, frame_light(args));
    let (sky, ground_light, background) = (scene.sky, scene.ground, scene.clear);

    // The skin, posed, and the furry parts.
    let mut meshes = Vec::new();
    let mut parts: Vec<Part<'_>> = Vec::new();
    match subject {
        Subject::Shape { mesh, fur, .. } => {
            meshes.push(RefMesh {
                name: "subject".into(),
                positions: mesh.positions.clone(),
                normals: mesh.normals.clone(),
                uvs: mesh.uvs.iter().map(|u| u.to_array()).collect(),
                colors: vec![],
                indices: mesh.indices.clone(),
                base_color: grown.params.root_color,
                base_color_map: None,
                roughness: 0.7,
            });
            if let Some(f) = fur.as_mut() {
                let tile = world_per_uv(&mesh.positions, mesh).map(|w| w / f.look.tiling);
                parts.push(Part {
                    tile: tile.unwrap_or(f.length / grown.params.shell_height.max(1e-6)),
                    fur: f,
                    mesh,
                });
            }
        }
        Subject::Model {
            model, gpu, clip, ..
        } => {
            for (part, (name, posed)) in gpu.parts.iter().zip(posed_parts(model, gpu, *clip, time))
            {
                let p = &model.meshes[part.mesh_index].primitives[part.primitive];
                let material = p.material.and_then(|m| model.materials.get(m));
                let map = pelage_render::base_color_image(model, p.material)
                    .map(|i| (i.width, i.height, i.rgba.to_vec()));
                meshes.push(RefMesh {
                    name,
                    positions: posed.positions,
                    normals: posed.normals,
                    uvs: if p.mesh.uvs.len() == p.mesh.positions.len() {
                        p.mesh.uvs.iter().map(|u| u.to_array()).collect()
                    } else {
                        vec![]
                    },
                    colors: (p.mesh.colors.iter())
                        .map(|c| c.truncate().to_array())
                        .collect(),
                    indices: p.mesh.indices.clone(),
                    base_color: material
                        .map_or([1.0; 3], |m| m.base_color_factor.truncate().to_array()),
                    base_color_map: map,
                    roughness: material.map_or(0.7, |m| m.roughness_factor.clamp(0.0, 1.0)),
                });
            }
            for (part, posed) in gpu.parts.iter_mut().zip(&meshes) {
                let p = &model.meshes[part.mesh_index].primitives[part.primitive];
                if let Some(f) = part.fur.as_mut() {
                    let tile = world_per_uv(&posed.positions, &p.mesh).map(|w| w / f.look.tiling);
                    parts.push(Part {
                        tile: tile.unwrap_or(f.length / grown.params.shell_height.max(1e-6)),
                        fur: f,
                        mesh: &p.mesh,
                    });
                }
            }
        }
    }
    anyhow::ensure!(
        !parts.is_empty(),
        "--export-reference: the subject has no fur"
    );

    // Every hair, grown again at the bake's density, drawn as strands everywhere.
    let wanted: Vec<f64> = (parts.iter())
        .map(|p| groom_hairs(grown, p.fur.look.tiling, p.mesh))
        .collect();
    let total: f64 = wanted.iter().sum();
    let cap = f64::from(args.reference_hairs);
    let mut grown_parts = Vec::new();
    let bar = crate::cli::progress(parts.len() as u64, "growing every hair", "parts");
    for (part, &n) in parts.iter_mut().zip(&wanted) {
        let share = if total > cap { n * cap / total } else { n };
        let count = (share.round().max(1.0) as u64).min(u64::from(MAX_STRANDS)) as u32;
        let look = &mut part.fur.look;
        (look.strand_fade_start, look.strand_fade_end) = (0.0, 0.0);
        look.strand_thinning = 0.0;
        look.strand_segment_pixels = 0.0;
        let segments = look.strand_segments;
        let options = GrowOptions {
            groom: grown.groom.as_ref(),
            clump_cell: clump_cell(&grown.params, part.fur.length),
        };
        let strands = grow_groomed(
            part.mesh,
            &grown.params,
            count,
            segments,
            grown.params.seed,
            &options,
        )
        .context("growing the reference's hairs")?;
        part.fur
            .set_strands(&ctx.device, &renderer.layouts, part.mesh, Some(&strands));
        // Thinned: each hair stands for this many, so it is drawn this much wider.
        let widen = if n > f64::from(count) {
            (n / f64::from(count)) as f32
        } else {
            1.0
        };
        grown_parts.push((strands, widen, part.tile));
        bar.inc(1);
    }
    bar.finish_and_clear();
    // The strands' expansion places only the hairs toward the silhouette (the shells are the
    // coat elsewhere): drawn from far away along each axis in turn, every root lies in that
    // band for one of the three (a normal is within 55 degrees of none of the axes only if it
    // is 0.577 from all, still inside the band's 0.65), and the first placing of each is kept.
    let centre = bounds.center();
    let far = bounds.diagonal().max(1e-3) * 20.0;
    let mut placed: Vec<Vec<Option<Vec<Vec3>>>> = (grown_parts.iter())
        .map(|(s, ..)| vec![None; s.roots.len()])
        .collect();
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        let mut view = args.clone();
        view.eye = Some(centre + axis * far);
        view.target = Some(centre);
        view.zoom = 1.0;
        view.focus = None;
        render_frame(ctx, renderer, subject, ground, &view, target, time)?;
        for (part, (fur, ..)) in placed.iter_mut().zip(subject_parts(subject)) {
            let Some(gpu_strands) = &fur.strands else {
                continue;
            };
            for (slot, strand) in part.iter_mut().zip(gpu_strands.read_points(ctx)?) {
                if slot.is_none() {
                    *slot = strand.map(|points| points.into_iter().map(|(p, _)| p).collect());
                }
            }
        }
    }

    // Read them back, and colour them.
    let mut hair = RefHair {
        groom_hairs: total.round() as u64,
        roughness: 0.3,
        ..Default::default()
    };
    let parts = subject_parts(subject);
    for (((fur, mesh, map), (strands, widen, tile)), points) in
        parts.into_iter().zip(&grown_parts).zip(&placed)
    {
        hair.points_per_curve = strands.points;
        let look = &fur.look;
        let tint = Vec3::from(look.tint) * fur.base_color().truncate();
        let tip = Vec3::from(look.tip_color);
        let last = strands.points.saturating_sub(1).max(1) as f32;
        for (i, strand) in points.iter().enumerate() {
            let Some(strand) = strand else { continue };
            let root = strands.roots[i];
            let t = root.triangle as usize * 3;
            let v = |k: usize| mesh.indices[t + k] as usize;
            let (b1, b2) = (root.bary[0], root.bary[1]);
            let b0 = 1.0 - b1 - b2;
            let mut albedo = tint;
            if let Some(map) = &map
                && mesh.uvs.len() == mesh.positions.len()
            {
                let uv = mesh.uvs[v(0)] * b0 + mesh.uvs[v(1)] * b1 + mesh.uvs[v(2)] * b2;
                albedo *= sample(map, uv);
            }
            if mesh.colors.len() == mesh.positions.len() {
                let c = mesh.colors[v(0)] * b0 + mesh.colors[v(1)] * b1 + mesh.colors[v(2)] * b2;
                albedo *= c.truncate();
            }
            // The shaders' per-hair brightness (fur_common.wgsl's `variation`).
            let random =
                (pelage_core::dynamics::noise::hash_u32(i as u32) >> 8) as f32 / 16_777_216.0;
            albedo *= 1.0 + look.hair_variation * (random * 2.0 - 1.0) * 0.5;
            if mesh.uvs.len() == mesh.positions.len() {
                let uv = mesh.uvs[v(0)] * b0 + mesh.uvs[v(1)] * b1 + mesh.uvs[v(2)] * b2;
                hair.root_uvs.push(uv.to_array());
            }
            let shape = strands.shape(root.shape);
            for (k, p) in strand.iter().enumerate() {
                let h = k as f32 / last;
                hair.positions.push(*p);
                // An albedo is at most 1 (pelage draws past it, a path tracer cannot).
                hair.colors.push(
                    (albedo * Vec3::ONE.lerp(tip, h))
                        .clamp(Vec3::ZERO, Vec3::ONE)
                        .to_array(),
                );
                let w = shape.get(k).map_or(0.0, |s| s[3]);
                // The shape's radius is in fur lengths, a tile being `shell_height` fur lengths
                // wide (the strands' scale): in tile widths it is w * shell_height, and a tile
                // is `tile` wide on this mesh, as the shells lay it.
                hair.radii
                    .push(w * grown.params.shell_height * tile * widen);
            }
        }
    }

    let ground = ground.map(|_| {
        let size = bounds.diagonal() * 4.0;
        let mut g = pelage_core::procedural::ground(size, 16, size / (size / 6.0).max(1e-6));
        let m = stage.ground_transform();
        for p in &mut g.positions {
            *p = m.transform_point3(*p);
        }
        let mut map = pelage_core::procedural::cobblestones(256, 8, 7);
        for px in map.chunks_exact_mut(4) {
            px[3] = 255;
        }
        RefMesh {
            name: "ground".into(),
            positions: g.positions,
            normals: g.normals,
            uvs: g.uvs.iter().map(|u| u.to_array()).collect(),
            colors: vec![],
            indices: g.indices,
            base_color: [1.0; 3],
            base_color_map: Some((256, 256, map)),
            roughness: 0.6,
        }
    });
    let (strength, sun_color) = sun_strength(light.color);
    Ok(ReferenceScene {
        camera: RefCamera {
            eye: camera.eye.to_array(),
            target: camera.target.to_array(),
            up: camera.up.to_array(),
            yfov_degrees: camera.fov_y.to_degrees(),
            width: args.size.width,
            height: args.size.height,
        },
        light: RefLight {
            toward: light.direction.normalize_or(Vec3::Y).to_array(),
            color: light.color.to_array(),
            sun_strength: strength,
            sun_color: sun_color.to_array(),
        },
        ambient: RefAmbient {
            sky: sky.to_array(),
            ground: ground_light.to_array(),
            background: background.to_array(),
        },
        meshes,
        ground,
        hair,
        source: format!(
            "pelage {} render {}",
            env!("CARGO_PKG_VERSION"),
            std::env::args().skip(2).collect::<Vec<_>>().join(" ")
        ),
    })
}

/// The reference's hairs as curves for other tools: each hair its polyline, its diameter at
/// every point, its root UV and its root's colour; one group.
pub(super) fn hair_curves(hair: &RefHair) -> pelage_curves::HairSet {
    let n = hair.points_per_curve.max(1) as usize;
    let curves = hair.positions.len() / n;
    let with_uv = hair.root_uvs.len() == curves;
    let hairs = (0..curves)
        .map(|i| {
            let span = i * n..(i + 1) * n;
            pelage_curves::Hair {
                points: hair.positions[span.clone()].to_vec(),
                widths: hair.radii[span.clone()].iter().map(|r| r * 2.0).collect(),
                root_uv: with_uv.then(|| Vec2::from(hair.root_uvs[i])),
                color: Some(Vec3::from(hair.colors[span.start])),
                group: 0,
                guide: false,
            }
        })
        .collect();
    pelage_curves::HairSet {
        hairs,
        notes: vec![],
        source: "pelage".into(),
        prims: vec![],
    }
}

/// The subject's furry parts (in the order [`export`] grew them): fur, mesh, colour map.
fn subject_parts(subject: &Subject) -> Vec<(&GpuFur, &Mesh, Option<ImageRef<'_>>)> {
    match subject {
        Subject::Shape { mesh, fur, .. } => fur.iter().map(|f| (f, mesh, None)).collect(),
        Subject::Model { model, gpu, .. } => (gpu.parts.iter())
            .filter_map(|part| {
                let p = &model.meshes[part.mesh_index].primitives[part.primitive];
                let map = pelage_render::base_color_image(model, p.material);
                part.fur.as_ref().map(|f| (f, &p.mesh, map))
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uv_area_counts_furry_triangles_only() {
        let mut m = pelage_core::procedural::ground(1.0, 1, 1.0);
        assert!((uv_area(&m) - 1.0).abs() < 1e-9);
        // Bare where the local length (colour alpha) is 0 at every corner.
        m.colors = vec![glam::Vec4::new(1.0, 1.0, 1.0, 0.0); m.positions.len()];
        assert_eq!(uv_area(&m), 0.0);
    }

    #[test]
    fn maps_repeat_and_are_read_in_linear_light() {
        let map = ImageRef {
            width: 2,
            height: 1,
            rgba: &[255, 255, 255, 255, 0, 0, 0, 255],
        };
        assert_eq!(sample(&map, Vec2::new(0.25, 0.5)), Vec3::ONE);
        assert_eq!(sample(&map, Vec2::new(1.75, 0.5)), Vec3::ZERO);
        assert!((pelage_asset::output::srgb8_to_linear(128) - 0.2159).abs() < 1e-3);
    }
}
