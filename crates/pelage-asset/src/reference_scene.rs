//! One frame as a path tracer needs it (`pelage render --export-reference DIR`): every hair of
//! the groom as a curve at its posed place with its colour and width, the skin with its
//! base-colour map, the ground with its texture, the key light and the ambient in physical
//! units, and the camera. `scripts/cycles-reference` builds it in Blender and renders it with
//! Cycles (Chiang et al. 2016's Principled Hair BSDF on real curves).
//!
//! A folder: `reference.json` (what is below, with the names of the arrays) and raw
//! little-endian arrays beside it (`*.f32`, `*.u32`: what numpy's `fromfile` reads), and the
//! maps as PNG. Coordinates are pelage's world (Y up, metres as the model's units); Blender's
//! script keeps them (it rotates nothing: the camera, light and world are given in the same
//! frame). Units: pelage lights a Lambertian skin of albedo `a` by `a * light * N.L`, and the
//! ambient by `a * ambient`; a Cycles sun of strength `S` W/m^2 gives `a / pi * S * N.L`, and a
//! world of radiance `W` gives `a * W`: so the sun's strength is pi times the light's, and the
//! world's radiance the ambient itself ([`sun_strength`]).

use crate::output::{OutputError, write_atomic};
use glam::Vec3;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The camera: a perspective look-at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RefCamera {
    /// Where the camera is.
    pub eye: [f32; 3],
    /// What it looks at.
    pub target: [f32; 3],
    /// Its up direction.
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub yfov_degrees: f32,
    /// Picture width, pixels.
    pub width: u32,
    /// Picture height, pixels.
    pub height: u32,
}

/// The key light: a sun.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RefLight {
    /// Unit direction toward the light.
    pub toward: [f32; 3],
    /// pelage's light colour, linear RGB (what a white Lambertian surface facing it shows).
    pub color: [f32; 3],
    /// The Cycles sun's strength, W/m^2 (`color` = strength / pi * `sun_color`).
    pub sun_strength: f32,
    /// The sun's colour (its brightest channel 1).
    pub sun_color: [f32; 3],
}

/// The ambient: a sky above and a ground colour below, blended by the direction's Y as
/// pelage's hemisphere light is by the normal's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RefAmbient {
    /// Linear RGB from straight above.
    pub sky: [f32; 3],
    /// Linear RGB from straight below.
    pub ground: [f32; 3],
    /// The background colour of pelage's picture (linear): what the camera sees past the scene.
    pub background: [f32; 3],
}

/// A triangle mesh's arrays.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RefMesh {
    /// The mesh's name.
    pub name: String,
    /// World-space positions.
    pub positions: Vec<Vec3>,
    /// World-space unit normals.
    pub normals: Vec<Vec3>,
    /// UV set 0 (may be empty).
    pub uvs: Vec<[f32; 2]>,
    /// Linear RGB per vertex (may be empty; multiplies the base colour).
    pub colors: Vec<[f32; 3]>,
    /// Triangles.
    pub indices: Vec<u32>,
    /// The base colour factor, linear RGB.
    pub base_color: [f32; 3],
    /// The base-colour map (sRGB RGBA8) and its size, if any.
    pub base_color_map: Option<(u32, u32, Vec<u8>)>,
    /// Roughness of the skin's specular, 0..1.
    pub roughness: f32,
}

/// Every hair as a curve.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RefHair {
    /// Points a curve, root first.
    pub points_per_curve: u32,
    /// Every point of every curve.
    pub positions: Vec<Vec3>,
    /// Linear RGB of every point (the hair's colour, root to tip).
    pub colors: Vec<[f32; 3]>,
    /// Radius of every point, world units.
    pub radii: Vec<f32>,
    /// The hairs counted at the bake's density (before any cap), for the record.
    pub groom_hairs: u64,
    /// Roughness of the hair lobes (Principled Hair's longitudinal roughness), 0..1.
    pub roughness: f32,
    /// Each curve's root UV on the skin (TEXCOORD_0, glTF's v down), where the mesh has one:
    /// for hair written as curves (`--export-hair`); the folder does not hold it.
    pub root_uvs: Vec<[f32; 2]>,
}

/// A whole reference frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceScene {
    /// The camera.
    pub camera: RefCamera,
    /// The key light.
    pub light: RefLight,
    /// The ambient light.
    pub ambient: RefAmbient,
    /// The posed skin.
    pub meshes: Vec<RefMesh>,
    /// The ground (its map tiles as its UVs say), if drawn.
    pub ground: Option<RefMesh>,
    /// Every hair.
    pub hair: RefHair,
    /// What drew the frame, for the record (pelage's version and the command's settings).
    pub source: String,
}

/// A Cycles sun's strength and colour for pelage's light colour `color`.
pub fn sun_strength(color: Vec3) -> (f32, Vec3) {
    let peak = color.max_element().max(0.0);
    if peak <= 0.0 {
        return (0.0, Vec3::ONE);
    }
    (std::f32::consts::PI * peak, color / peak)
}

/// Why a reference scene could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// A file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The scene does not hold together.
    #[error("{path}: {message}")]
    Invalid {
        /// The folder or file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

#[derive(Serialize)]
struct ArrayRef {
    file: String,
    count: usize,
    components: usize,
}

#[derive(Serialize)]
struct MeshJson {
    name: String,
    positions: ArrayRef,
    normals: ArrayRef,
    uvs: Option<ArrayRef>,
    colors: Option<ArrayRef>,
    indices: ArrayRef,
    base_color: [f32; 3],
    base_color_map: Option<String>,
    roughness: f32,
}

#[derive(Serialize)]
struct HairJson {
    curves: usize,
    points_per_curve: u32,
    positions: ArrayRef,
    colors: ArrayRef,
    radii: ArrayRef,
    groom_hairs: u64,
    roughness: f32,
    mean_root_radius: f32,
}

#[derive(Serialize)]
struct SceneJson {
    format: &'static str,
    source: String,
    camera: RefCamera,
    light: RefLight,
    ambient: RefAmbient,
    meshes: Vec<MeshJson>,
    ground: Option<MeshJson>,
    hair: HairJson,
}

fn write_f32(
    dir: &Path,
    name: &str,
    values: impl Iterator<Item = f32>,
    components: usize,
) -> Result<ArrayRef, ReferenceError> {
    let mut bytes = Vec::new();
    let mut n = 0usize;
    for v in values {
        bytes.extend(v.to_le_bytes());
        n += 1;
    }
    write_atomic(&dir.join(name), &bytes)?;
    Ok(ArrayRef {
        file: name.to_owned(),
        count: n / components.max(1),
        components,
    })
}

fn write_mesh(dir: &Path, prefix: &str, m: &RefMesh) -> Result<MeshJson, ReferenceError> {
    let n = m.positions.len();
    let bad = |message: String| ReferenceError::Invalid {
        path: dir.to_owned(),
        message: format!("mesh {}: {message}", m.name),
    };
    if m.normals.len() != n
        || (!m.uvs.is_empty() && m.uvs.len() != n)
        || (!m.colors.is_empty() && m.colors.len() != n)
    {
        return Err(bad("its vertex arrays differ in length".into()));
    }
    if !m.indices.len().is_multiple_of(3) || m.indices.iter().any(|&i| i as usize >= n) {
        return Err(bad("its indices are not triangles of its vertices".into()));
    }
    let positions = write_f32(
        dir,
        &format!("{prefix}.positions.f32"),
        m.positions.iter().flat_map(|p| p.to_array()),
        3,
    )?;
    let normals = write_f32(
        dir,
        &format!("{prefix}.normals.f32"),
        m.normals.iter().flat_map(|p| p.to_array()),
        3,
    )?;
    let uvs = if m.uvs.is_empty() {
        None
    } else {
        Some(write_f32(
            dir,
            &format!("{prefix}.uvs.f32"),
            m.uvs.iter().flatten().copied(),
            2,
        )?)
    };
    let colors = if m.colors.is_empty() {
        None
    } else {
        Some(write_f32(
            dir,
            &format!("{prefix}.colors.f32"),
            m.colors.iter().flatten().copied(),
            3,
        )?)
    };
    let mut ib = Vec::with_capacity(m.indices.len() * 4);
    for i in &m.indices {
        ib.extend(i.to_le_bytes());
    }
    let iname = format!("{prefix}.indices.u32");
    write_atomic(&dir.join(&iname), &ib)?;
    let base_color_map = match &m.base_color_map {
        Some((w, h, rgba)) => {
            let name = format!("{prefix}.base_color.png");
            crate::output::write_png_rgba8(&dir.join(&name), *w, *h, rgba)?;
            Some(name)
        }
        None => None,
    };
    Ok(MeshJson {
        name: m.name.clone(),
        positions,
        normals,
        uvs,
        colors,
        indices: ArrayRef {
            file: iname,
            count: m.indices.len(),
            components: 1,
        },
        base_color: m.base_color,
        base_color_map,
        roughness: m.roughness,
    })
}

impl ReferenceScene {
    /// Writes the scene into `dir` (made if missing; each file written to a temporary name and
    /// renamed, `reference.json` last, so a folder with it is whole).
    pub fn write(&self, dir: &Path) -> Result<(), ReferenceError> {
        std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
            path: dir.to_owned(),
            source,
        })?;
        let h = &self.hair;
        let per = h.points_per_curve as usize;
        let points = h.positions.len();
        if per < 2
            || !points.is_multiple_of(per)
            || h.colors.len() != points
            || h.radii.len() != points
        {
            return Err(ReferenceError::Invalid {
                path: dir.to_owned(),
                message: format!(
                    "hair: {points} points, {} colours and {} radii do not make curves of {per} points",
                    h.colors.len(),
                    h.radii.len()
                ),
            });
        }
        let meshes = (self.meshes.iter().enumerate())
            .map(|(i, m)| write_mesh(dir, &format!("mesh{i}"), m))
            .collect::<Result<Vec<_>, _>>()?;
        let ground = match &self.ground {
            Some(g) => Some(write_mesh(dir, "ground", g)?),
            None => None,
        };
        let curves = points / per;
        let mean_root_radius = if curves > 0 {
            (0..curves).map(|c| h.radii[c * per]).sum::<f32>() / curves as f32
        } else {
            0.0
        };
        let hair = HairJson {
            curves,
            points_per_curve: h.points_per_curve,
            positions: write_f32(
                dir,
                "hair.positions.f32",
                h.positions.iter().flat_map(|p| p.to_array()),
                3,
            )?,
            colors: write_f32(
                dir,
                "hair.colors.f32",
                h.colors.iter().flatten().copied(),
                3,
            )?,
            radii: write_f32(dir, "hair.radii.f32", h.radii.iter().copied(), 1)?,
            groom_hairs: h.groom_hairs,
            roughness: h.roughness,
            mean_root_radius,
        };
        let json = SceneJson {
            format: "pelage reference scene 1",
            source: self.source.clone(),
            camera: self.camera,
            light: self.light,
            ambient: self.ambient,
            meshes,
            ground,
            hair,
        };
        let text = serde_json::to_vec_pretty(&json).map_err(|e| ReferenceError::Invalid {
            path: dir.join("reference.json"),
            message: e.to_string(),
        })?;
        write_atomic(&dir.join("reference.json"), &text)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> ReferenceScene {
        let tri = RefMesh {
            name: "skin".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: vec![Vec3::Z; 3],
            uvs: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            colors: vec![],
            indices: vec![0, 1, 2],
            base_color: [0.8, 0.6, 0.1],
            base_color_map: Some((2, 1, vec![255, 0, 0, 255, 0, 255, 0, 255])),
            roughness: 0.5,
        };
        ReferenceScene {
            camera: RefCamera {
                eye: [0.0, 0.0, 3.0],
                target: [0.0; 3],
                up: [0.0, 1.0, 0.0],
                yfov_degrees: 40.0,
                width: 64,
                height: 64,
            },
            light: RefLight {
                toward: [0.0, 1.0, 0.0],
                color: [2.0, 2.0, 1.0],
                sun_strength: sun_strength(Vec3::new(2.0, 2.0, 1.0)).0,
                sun_color: [1.0, 1.0, 0.5],
            },
            ambient: RefAmbient {
                sky: [0.3; 3],
                ground: [0.1; 3],
                background: [0.05; 3],
            },
            meshes: vec![tri.clone()],
            ground: None,
            hair: RefHair {
                points_per_curve: 3,
                positions: vec![Vec3::ZERO, Vec3::Z * 0.1, Vec3::Z * 0.2],
                colors: vec![[0.5; 3]; 3],
                radii: vec![0.01, 0.008, 0.002],
                groom_hairs: 1,
                roughness: 0.3,
                root_uvs: vec![],
            },
            source: "test".into(),
        }
    }

    #[test]
    fn a_sun_lights_a_lambertian_surface_as_pelage_does() {
        let (s, c) = sun_strength(Vec3::new(2.0, 1.0, 0.5));
        // a / pi * S * colour = a * light.
        let back = c * s / std::f32::consts::PI;
        assert!(back.distance(Vec3::new(2.0, 1.0, 0.5)) < 1e-6, "{back}");
    }

    #[test]
    fn the_folder_holds_the_arrays_the_json_names() {
        let dir = tempfile::tempdir().unwrap();
        scene().write(dir.path()).unwrap();
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("reference.json")).unwrap())
                .unwrap();
        assert_eq!(json["hair"]["curves"], 1);
        let f = json["hair"]["positions"]["file"].as_str().unwrap();
        assert_eq!(std::fs::metadata(dir.path().join(f)).unwrap().len(), 9 * 4);
        let m = &json["meshes"][0];
        assert_eq!(m["indices"]["count"], 3);
        assert!(
            dir.path()
                .join(m["base_color_map"].as_str().unwrap())
                .exists()
        );
        assert!(
            (json["light"]["sun_strength"].as_f64().unwrap() - 2.0 * std::f64::consts::PI).abs()
                < 1e-5
        );
    }

    #[test]
    fn hair_that_does_not_make_curves_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = scene();
        s.hair.radii.pop();
        let e = s.write(dir.path()).unwrap_err().to_string();
        assert!(e.contains("do not make curves"), "{e}");
        let mut s = scene();
        s.meshes[0].indices = vec![0, 1, 7];
        let e = s.write(dir.path()).unwrap_err().to_string();
        assert!(e.contains("mesh skin"), "{e}");
    }
}
