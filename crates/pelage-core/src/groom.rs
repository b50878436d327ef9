//! The groom: where fur grows on a character, how long it is, which way it lies, where it clumps
//! and what colour it takes, as maps in the mesh's UV space: texture coordinate set 0, or set 1
//! ([`Groom::tex_coord`]) where set 0 mirrors or overlaps islands and a second UV set was made
//! for the groom. Directions are always in the tangent frame of the mesh's TANGENT attribute
//! (set 0's), whichever set the maps are stored in.
//!
//! Each map is optional; a groom without maps changes nothing (every technique samples neutral
//! values). The maps are 8-bit RGBA, as a paint tool writes them:
//!
//! | map | channels | meaning | neutral |
//! |---|---|---|---|
//! | `length` | r | fraction of [`Groom::length_max`] times the look's length | 1 / `length_max` |
//! | `density` | r | how much of the fur grows (0 = bald, 1 = the bake's density) | 1 |
//! | `direction` | r, g | the comb in the surface's tangent frame, a flow map: `(r - 128) / 127` along the tangent T, `(g - 128) / 127` along the bitangent B; its length is the strength (1 lays the hair [`COMB_LAY`] times the normal's length toward it) | 128, 128 |
//! | `clump` | r | how strongly the strands gather toward their clump centre | 0 |
//! | `color` | r, g, b | a tint over the base colour (sRGB-encoded, as any colour texture) | white |
//!
//! Peers: HairWorks reads density, width, clumpiness and waviness from control textures; Godot's
//! ShellFur one RGBA mask (length, density, thickness, growth); Unity fur shaders a length map
//! and a combing map stored like a normal map; the direction map here is a flow map in the sense
//! of Vlachos, "Water Flow in Portal 2" (SIGGRAPH 2010): a tangent-space vector whose length is
//! its strength, centred on 128 like a normal map so that 0 is exact in 8 bits.
//!
//! [`GroomCanvas`] maps texels back to the surface (which point of the rest mesh each texel
//! covers), which is what brushes ([`Stroke`]) paint through, and what tells overlapping or
//! mirrored UV islands ([`GroomCanvas::overlap`]): two triangles covering one texel cannot be
//! groomed apart in that UV set. A second UV set made for the groom (`tex_coord = 1`, glTF's
//! TEXCOORD_1: a Blender UV map unwrapped with every island apart, for instance) lets each
//! side be painted on its own.

use crate::mesh::Mesh;
use glam::{Mat4, Vec2, Vec3, Vec4};

/// How many texels a painted map bleeds out of its UV islands ([`GroomCanvas::paint`]).
pub const DILATE_RINGS: usize = 4;
/// Widest or tallest map a groom takes (texels).
pub const MAX_MAP_SIZE: u32 = 4096;
/// How far a comb of strength 1 lays the hair: the comb vector is added to the unit normal
/// scaled by this (2: about 63 degrees from the normal).
pub const COMB_LAY: f32 = 2.0;
/// The largest [`Groom::length_max`].
pub const MAX_LENGTH_SCALE: f32 = 16.0;

/// One map of a groom: `width x height` RGBA8 texels, row 0 at v = 0 (glTF's convention).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroomMap {
    /// Texels across.
    pub width: u32,
    /// Texels down.
    pub height: u32,
    /// `width * height * 4` bytes, RGBA, row by row from v = 0.
    pub texels: Vec<u8>,
}

/// What is wrong with a groom.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GroomError {
    /// A map's size is zero or over [`MAX_MAP_SIZE`].
    #[error("groom {map} map: {width}x{height} is out of range 1..={MAX_MAP_SIZE} a side")]
    Size {
        /// Which map.
        map: &'static str,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
    },
    /// A map's texels do not fill it.
    #[error("groom {map} map: {actual} bytes of texels, expected {expected} (RGBA8)")]
    Texels {
        /// Which map.
        map: &'static str,
        /// Bytes given.
        actual: usize,
        /// Bytes a `width x height` RGBA8 map holds.
        expected: usize,
    },
    /// The length scale is not finite or out of range.
    #[error("groom lengthMax: {0} is not in 0..={MAX_LENGTH_SCALE}")]
    LengthMax(f32),
    /// The UV set is neither 0 nor 1.
    #[error("groom texCoord: {0} is not a UV set a groom can use (0 or 1)")]
    TexCoord(u32),
}

impl GroomMap {
    /// A `width x height` map of one colour.
    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> GroomMap {
        GroomMap {
            width,
            height,
            texels: rgba.repeat(width as usize * height as usize),
        }
    }

    /// Checks the size and the texel count; `map` names it in the error.
    pub fn validate(&self, map: &'static str) -> Result<(), GroomError> {
        if self.width == 0
            || self.height == 0
            || self.width > MAX_MAP_SIZE
            || self.height > MAX_MAP_SIZE
        {
            return Err(GroomError::Size {
                map,
                width: self.width,
                height: self.height,
            });
        }
        let expected = self.width as usize * self.height as usize * 4;
        if self.texels.len() != expected {
            return Err(GroomError::Texels {
                map,
                actual: self.texels.len(),
                expected,
            });
        }
        Ok(())
    }

    /// The texel at column `x`, row `y` (wrapped), 0..1 a channel.
    pub fn texel(&self, x: i64, y: i64) -> Vec4 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.rem_euclid(self.height as i64) as usize;
        let i = (y * self.width as usize + x) * 4;
        let t = &self.texels[i..i + 4];
        Vec4::new(t[0] as f32, t[1] as f32, t[2] as f32, t[3] as f32) / 255.0
    }

    /// Bilinear sample at `uv`, repeating (glTF's default wrap), 0..1 a channel; as the GPU's
    /// linear filter samples the same map (texel centres at half-integers).
    pub fn sample(&self, uv: Vec2) -> Vec4 {
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return self.texel(0, 0);
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.texel(x0, y0).lerp(self.texel(x0 + 1, y0), fx);
        let bottom = self.texel(x0, y0 + 1).lerp(self.texel(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }

    /// This map resampled (bilinear) to `width x height`.
    pub fn resampled(&self, width: u32, height: u32) -> GroomMap {
        if (width, height) == (self.width, self.height) {
            return self.clone();
        }
        let mut texels = Vec::with_capacity(width as usize * height as usize * 4);
        for y in 0..height {
            for x in 0..width {
                let uv = Vec2::new(
                    (x as f32 + 0.5) / width as f32,
                    (y as f32 + 0.5) / height as f32,
                );
                let s = self.sample(uv) * 255.0;
                texels.extend(s.to_array().map(|c| c.round().clamp(0.0, 255.0) as u8));
            }
        }
        GroomMap {
            width,
            height,
            texels,
        }
    }

    pub(crate) fn put(&mut self, index: usize, rgba: Vec4) {
        let b = (rgba * 255.0).round().clamp(Vec4::ZERO, Vec4::splat(255.0));
        self.texels[index * 4..index * 4 + 4].copy_from_slice(&b.to_array().map(|c| c as u8));
    }

    pub(crate) fn get(&self, index: usize) -> Vec4 {
        let t = &self.texels[index * 4..index * 4 + 4];
        Vec4::new(t[0] as f32, t[1] as f32, t[2] as f32, t[3] as f32) / 255.0
    }
}

/// Which of a groom's maps (for errors, brushes and files).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MapKind {
    /// [`Groom::length`].
    Length,
    /// [`Groom::density`].
    Density,
    /// [`Groom::direction`].
    Direction,
    /// [`Groom::clump`].
    Clump,
    /// [`Groom::color`].
    Color,
}

impl MapKind {
    /// Every kind, in the order of [`Groom`]'s fields.
    pub const ALL: [MapKind; 5] = [
        MapKind::Length,
        MapKind::Density,
        MapKind::Direction,
        MapKind::Clump,
        MapKind::Color,
    ];

    /// Its name in files and messages.
    pub fn name(self) -> &'static str {
        match self {
            MapKind::Length => "length",
            MapKind::Density => "density",
            MapKind::Direction => "direction",
            MapKind::Clump => "clump",
            MapKind::Color => "color",
        }
    }
}

/// The groom of a character: maps in UV space (set `tex_coord`), each optional (see the module's
/// table).
#[derive(Debug, Clone, PartialEq)]
pub struct Groom {
    /// The UV set the maps are in: 0 (TEXCOORD_0, the default) or 1 (TEXCOORD_1, a set made for
    /// the groom). A mesh without that set takes the neutral groom.
    pub tex_coord: u32,
    /// Length: r is the fraction of `length_max` (so 1 / `length_max` keeps the look's length).
    pub length: Option<GroomMap>,
    /// The longest the length map can make the fur, in look lengths (1..=16; default 2).
    pub length_max: f32,
    /// Density: r, 0 bald .. 1.
    pub density: Option<GroomMap>,
    /// Direction (comb): a flow map in the tangent frame, rg centred on 128.
    pub direction: Option<GroomMap>,
    /// Clump strength: r.
    pub clump: Option<GroomMap>,
    /// Tint over the base colour: rgb, sRGB-encoded.
    pub color: Option<GroomMap>,
}

impl Default for Groom {
    fn default() -> Groom {
        Groom {
            tex_coord: 0,
            length: None,
            length_max: 2.0,
            density: None,
            direction: None,
            clump: None,
            color: None,
        }
    }
}

/// The groom at one point of the surface, decoded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroomSample {
    /// Fur length in look lengths (1 = the look's).
    pub length: f32,
    /// Density multiplier, 0..1.
    pub density: f32,
    /// Comb in the tangent frame (x along T, y along B), length = strength, at most about 1.4.
    pub comb: Vec2,
    /// Clump strength, 0..1.
    pub clump: f32,
    /// Linear tint.
    pub tint: Vec3,
}

impl GroomSample {
    /// The groom where there are no maps.
    pub const NEUTRAL: GroomSample = GroomSample {
        length: 1.0,
        density: 1.0,
        comb: Vec2::ZERO,
        clump: 0.0,
        tint: Vec3::ONE,
    };
}

/// A direction texel's comb: `(c - 128) / 127` for r and g, clamped to -1..1.
pub fn decode_comb(r: u8, g: u8) -> Vec2 {
    Vec2::new(
        ((r as f32 - 128.0) / 127.0).max(-1.0),
        ((g as f32 - 128.0) / 127.0).max(-1.0),
    )
}

/// The r, g bytes of a comb vector (each component clamped to -1..1).
pub fn encode_comb(comb: Vec2) -> [u8; 2] {
    let c = comb.clamp(Vec2::splat(-1.0), Vec2::ONE) * 127.0 + 128.0;
    [c.x.round() as u8, c.y.round() as u8]
}

/// sRGB-encoded 0..1 to linear.
fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl Groom {
    /// True when no map is set: the groom changes nothing.
    pub fn is_empty(&self) -> bool {
        MapKind::ALL.iter().all(|&k| self.map(k).is_none())
    }

    /// The map of `kind`, if set.
    pub fn map(&self, kind: MapKind) -> Option<&GroomMap> {
        match kind {
            MapKind::Length => self.length.as_ref(),
            MapKind::Density => self.density.as_ref(),
            MapKind::Direction => self.direction.as_ref(),
            MapKind::Clump => self.clump.as_ref(),
            MapKind::Color => self.color.as_ref(),
        }
    }

    /// The map of `kind`, to change or set.
    pub fn map_mut(&mut self, kind: MapKind) -> &mut Option<GroomMap> {
        match kind {
            MapKind::Length => &mut self.length,
            MapKind::Density => &mut self.density,
            MapKind::Direction => &mut self.direction,
            MapKind::Clump => &mut self.clump,
            MapKind::Color => &mut self.color,
        }
    }

    /// The neutral texel of `kind`'s map (what it holds where nothing was painted).
    pub fn neutral_texel(&self, kind: MapKind) -> [u8; 4] {
        match kind {
            MapKind::Length => {
                let r = (255.0 / self.length_max.max(1.0)).round() as u8;
                [r, r, r, 255]
            }
            MapKind::Density => [255, 255, 255, 255],
            MapKind::Direction => [128, 128, 0, 255],
            MapKind::Clump => [0, 0, 0, 255],
            MapKind::Color => [255, 255, 255, 255],
        }
    }

    /// Checks every map and the length scale.
    pub fn validate(&self) -> Result<(), GroomError> {
        if !(self.length_max.is_finite() && (1.0..=MAX_LENGTH_SCALE).contains(&self.length_max)) {
            return Err(GroomError::LengthMax(self.length_max));
        }
        if self.tex_coord > 1 {
            return Err(GroomError::TexCoord(self.tex_coord));
        }
        for kind in MapKind::ALL {
            if let Some(m) = self.map(kind) {
                m.validate(kind.name())?;
            }
        }
        Ok(())
    }

    /// The texture coordinates of `mesh` the maps are sampled at (its set `tex_coord`; empty
    /// when the mesh has none there).
    pub fn uvs<'a>(&self, mesh: &'a Mesh) -> &'a [Vec2] {
        mesh.uv_set(self.tex_coord)
    }

    /// The groom at `uv`.
    pub fn at(&self, uv: Vec2) -> GroomSample {
        let mut s = GroomSample::NEUTRAL;
        if let Some(m) = &self.length {
            s.length = m.sample(uv).x * self.length_max;
        }
        if let Some(m) = &self.density {
            s.density = m.sample(uv).x;
        }
        if let Some(m) = &self.direction {
            // Decoded per texel and then filtered, as the GPU filters the signed texture.
            let x = uv.x * m.width as f32 - 0.5;
            let y = uv.y * m.height as f32 - 0.5;
            let (x0, y0) = (x.floor(), y.floor());
            let (fx, fy) = (x - x0, y - y0);
            let c = |dx: i64, dy: i64| {
                let t = m.texel(x0 as i64 + dx, y0 as i64 + dy) * 255.0;
                decode_comb(t.x as u8, t.y as u8)
            };
            s.comb = if x.is_finite() && y.is_finite() {
                c(0, 0)
                    .lerp(c(1, 0), fx)
                    .lerp(c(0, 1).lerp(c(1, 1), fx), fy)
            } else {
                Vec2::ZERO
            };
        }
        if let Some(m) = &self.clump {
            s.clump = m.sample(uv).x;
        }
        if let Some(m) = &self.color {
            let c = m.sample(uv);
            s.tint = Vec3::new(c.x, c.y, c.z).map(srgb_to_linear);
        }
        s
    }

    /// Sets the map of `kind` to `map` resampled to `width x height` when it is another size
    /// (maps painted elsewhere come in at any size); `None` keeps the map's own size.
    pub fn set_map(&mut self, kind: MapKind, map: GroomMap, size: Option<(u32, u32)>) {
        let map = match size {
            Some((w, h)) => map.resampled(w, h),
            None => map,
        };
        *self.map_mut(kind) = Some(map);
    }
}

/// Where each texel of a `width x height` map lies on the rest surface: the triangles of the
/// furry meshes rasterised in UV space (texel centres), with the position, normal and tangent
/// frame interpolated there. What brushes paint through.
#[derive(Debug, Clone)]
pub struct GroomCanvas {
    /// Texels across.
    pub width: u32,
    /// Texels down.
    pub height: u32,
    /// Per texel: the surface point it covers, if any.
    pub texels: Vec<Option<CanvasTexel>>,
    /// Texels covered by two or more triangles (overlapping or mirrored UV islands).
    pub overlapping: usize,
    /// Texels covered by one triangle or more.
    pub covered: usize,
}

/// A point of the rest surface under a texel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanvasTexel {
    /// Position (model space, at rest).
    pub position: Vec3,
    /// Unit normal.
    pub normal: Vec3,
    /// Unit tangent T (along +u).
    pub tangent: Vec3,
    /// Unit bitangent B = cross(N, T) times the handedness (the shaders' B).
    pub bitangent: Vec3,
}

impl GroomCanvas {
    /// Rasterises the triangles of `meshes` (each with its model-space transform at rest) in
    /// UV set `tex_coord` into a `width x height` map's texels. Meshes without that UV set,
    /// normals or tangents are skipped.
    pub fn new(meshes: &[(&Mesh, Mat4)], width: u32, height: u32, tex_coord: u32) -> GroomCanvas {
        let (w, h) = (width.clamp(1, MAX_MAP_SIZE), height.clamp(1, MAX_MAP_SIZE));
        let mut texels: Vec<Option<CanvasTexel>> = vec![None; w as usize * h as usize];
        let mut hits = vec![0u8; w as usize * h as usize];
        for (mesh, at) in meshes {
            let uvs = mesh.uv_set(tex_coord);
            if uvs.is_empty() || mesh.normals.is_empty() || mesh.tangents.is_empty() {
                continue;
            }
            let normal_matrix = at.inverse().transpose();
            for tri in mesh.indices.chunks_exact(3) {
                let ix = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
                let uv = ix.map(|i| uvs[i] * Vec2::new(w as f32, h as f32));
                let min = uv[0].min(uv[1]).min(uv[2]);
                let max = uv[0].max(uv[1]).max(uv[2]);
                let area = (uv[1] - uv[0]).perp_dot(uv[2] - uv[0]);
                if area.abs() < 1e-12 || !area.is_finite() {
                    continue;
                }
                let x0 = (min.x - 0.5).ceil().max(0.0) as u32;
                let y0 = (min.y - 0.5).ceil().max(0.0) as u32;
                let x1 = ((max.x - 0.5).floor()).min(w as f32 - 1.0);
                let y1 = ((max.y - 0.5).floor()).min(h as f32 - 1.0);
                if x1 < 0.0 || y1 < 0.0 {
                    continue;
                }
                for y in y0..=y1 as u32 {
                    for x in x0..=x1 as u32 {
                        // Nudged off the texel centre so that a centre on an edge two
                        // triangles share falls in one of them (no fill rule needed).
                        let p = Vec2::new(x as f32 + 0.500_13, y as f32 + 0.500_31);
                        let b1 = (p - uv[0]).perp_dot(uv[2] - uv[0]) / area;
                        let b2 = (uv[1] - uv[0]).perp_dot(p - uv[0]) / area;
                        let b0 = 1.0 - b1 - b2;
                        if b0 < 0.0 || b1 < 0.0 || b2 < 0.0 {
                            continue;
                        }
                        let mix3 = |a: Vec3, b: Vec3, c: Vec3| a * b0 + b * b1 + c * b2;
                        let pos = mix3(
                            mesh.positions[ix[0]],
                            mesh.positions[ix[1]],
                            mesh.positions[ix[2]],
                        );
                        let n = mix3(
                            mesh.normals[ix[0]],
                            mesh.normals[ix[1]],
                            mesh.normals[ix[2]],
                        );
                        let t4 = ix.map(|i| mesh.tangents[i]);
                        let t = mix3(t4[0].truncate(), t4[1].truncate(), t4[2].truncate());
                        let n = normal_matrix.transform_vector3(n).normalize_or(Vec3::Y);
                        let t = at.transform_vector3(t);
                        let t = (t - n * t.dot(n)).normalize_or(n.any_orthonormal_vector());
                        let sign = if t4[0].w < 0.0 { -1.0 } else { 1.0 };
                        let k = (y * w + x) as usize;
                        hits[k] = hits[k].saturating_add(1);
                        if texels[k].is_none() {
                            texels[k] = Some(CanvasTexel {
                                position: at.transform_point3(pos),
                                normal: n,
                                tangent: t,
                                bitangent: n.cross(t) * sign,
                            });
                        }
                    }
                }
            }
        }
        GroomCanvas {
            width: w,
            height: h,
            overlapping: hits.iter().filter(|&&n| n > 1).count(),
            covered: hits.iter().filter(|&&n| n > 0).count(),
            texels,
        }
    }

    /// The fraction of covered texels that two or more triangles share: over a few per cent,
    /// the UV set mirrors or overlaps islands, and a brush on one side paints the other too.
    pub fn overlap(&self) -> f32 {
        if self.covered == 0 {
            0.0
        } else {
            self.overlapping as f32 / self.covered as f32
        }
    }

    /// Paints `stroke` into `groom` (creating the map it paints, at this canvas's size, where
    /// there is none; resampling one of another size). Returns how many texels changed.
    pub fn paint(&self, groom: &mut Groom, stroke: &Stroke) -> usize {
        let kind = stroke.brush.map();
        let neutral = groom.neutral_texel(kind);
        let (w, h) = (self.width, self.height);
        let map = match groom.map_mut(kind).take() {
            Some(m) => m.resampled(w, h),
            None => GroomMap::filled(w, h, neutral),
        };
        let mut map = map;
        let before = map.clone();
        let length_max = groom.length_max;
        let mut centres: Vec<(Vec3, Vec3)> = Vec::new();
        for (i, &p) in stroke.points.iter().enumerate() {
            let next = stroke.points.get(i + 1).copied();
            let prev = if i > 0 {
                Some(stroke.points[i - 1])
            } else {
                None
            };
            let drag = match (prev, next) {
                (_, Some(n)) => n - p,
                (Some(q), None) => p - q,
                _ => Vec3::ZERO,
            };
            centres.push((p, drag));
            if stroke.mirror_x {
                let m = Vec3::new(-1.0, 1.0, 1.0);
                centres.push((p * m, drag * m));
            }
        }
        let r = stroke.radius.max(1e-6);
        // A smoothing brush averages the 3x3 neighbourhood of the map before the stroke.
        for (k, texel) in self.texels.iter().enumerate() {
            let Some(t) = texel else { continue };
            let mut weight = 0.0f32;
            let mut drag = Vec3::ZERO;
            for (c, d) in &centres {
                let dist = t.position.distance(*c) / r;
                if dist < 1.0 {
                    let f = stroke.falloff.weight(dist);
                    if f > weight {
                        weight = f;
                        drag = *d;
                    }
                }
            }
            let a = (weight * stroke.strength).clamp(0.0, 1.0);
            if a <= 0.0 {
                continue;
            }
            let old = before.get(k);
            let new = match stroke.brush {
                Brush::Length(v) => Vec4::splat(v / length_max).with_w(1.0),
                Brush::Density(v) | Brush::Clump(v) => Vec4::splat(v).with_w(1.0),
                Brush::Color(c) => Vec3::from(c)
                    .map(|x| {
                        let x = x.clamp(0.0, 1.0);
                        if x <= 0.0031308 {
                            x * 12.92
                        } else {
                            1.055 * x.powf(1.0 / 2.4) - 0.055
                        }
                    })
                    .extend(1.0),
                Brush::Comb => {
                    let d = drag - t.normal * drag.dot(t.normal);
                    if d.length_squared() < 1e-20 {
                        continue;
                    }
                    let d = d.normalize();
                    let [r8, g8] = encode_comb(Vec2::new(d.dot(t.tangent), d.dot(t.bitangent)));
                    Vec4::new(r8 as f32 / 255.0, g8 as f32 / 255.0, 0.0, 1.0)
                }
                Brush::Smooth(_) => {
                    let (x, y) = ((k as u32 % w) as i64, (k as u32 / w) as i64);
                    let mut sum = Vec4::ZERO;
                    for dy in -1..=1 {
                        for dx in -1..=1 {
                            sum += before.texel(x + dx, y + dy);
                        }
                    }
                    sum / 9.0
                }
            };
            map.put(k, old.lerp(new, a));
        }
        let changed = (map.texels.chunks_exact(4))
            .zip(before.texels.chunks_exact(4))
            .filter(|(a, b)| a != b)
            .count();
        self.dilate(&mut map);
        *groom.map_mut(kind) = Some(map);
        changed
    }

    /// Bleeds the covered texels of `map` [`DILATE_RINGS`] texels out into the uncovered ones
    /// round them (each ring the mean of its covered or already bled 4-neighbours), so that
    /// bilinear filtering and the coarser mip levels at an island's edge read what was painted
    /// inside it, not the neutral texels between the islands (a bald patch across a seam would
    /// show a line of fur along it).
    pub(crate) fn dilate(&self, map: &mut GroomMap) {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut known: Vec<bool> = self.texels.iter().map(Option::is_some).collect();
        for _ in 0..DILATE_RINGS {
            let mut ring = Vec::new();
            for y in 0..h {
                for x in 0..w {
                    let k = y * w + x;
                    if known[k] {
                        continue;
                    }
                    let mut sum = Vec4::ZERO;
                    let mut n = 0.0;
                    for (dx, dy) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                        if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                            continue;
                        }
                        let j = ny as usize * w + nx as usize;
                        if known[j] {
                            sum += map.get(j);
                            n += 1.0;
                        }
                    }
                    if n > 0.0 {
                        ring.push((k, sum / n));
                    }
                }
            }
            if ring.is_empty() {
                break;
            }
            for (k, v) in ring {
                map.put(k, v);
                known[k] = true;
            }
        }
    }
}

/// What a brush does, and to which map.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase", tag = "brush", content = "value")]
pub enum Brush {
    /// Lays the hair along the stroke (the drag between its points).
    Comb,
    /// Paints the fur's length toward this many look lengths.
    Length(f32),
    /// Paints the density toward this (0 = bald).
    Density(f32),
    /// Paints the clump strength toward this.
    Clump(f32),
    /// Paints the tint toward this linear colour.
    Color([f32; 3]),
    /// Smooths the map it names.
    Smooth(MapKind),
}

impl Brush {
    /// The map it paints.
    pub fn map(&self) -> MapKind {
        match self {
            Brush::Comb => MapKind::Direction,
            Brush::Length(_) => MapKind::Length,
            Brush::Density(_) => MapKind::Density,
            Brush::Clump(_) => MapKind::Clump,
            Brush::Color(_) => MapKind::Color,
            Brush::Smooth(k) => *k,
        }
    }
}

/// How a brush's effect falls off from its centre to its radius.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Falloff {
    /// Full strength to the edge.
    Constant,
    /// Straight down to 0 at the radius.
    Linear,
    /// Smoothstep down to 0 at the radius.
    #[default]
    Smooth,
}

impl Falloff {
    /// The weight at `d` radii from the centre (0..1).
    pub fn weight(self, d: f32) -> f32 {
        let x = (1.0 - d).clamp(0.0, 1.0);
        match self {
            Falloff::Constant => 1.0,
            Falloff::Linear => x,
            Falloff::Smooth => x * x * (3.0 - 2.0 * x),
        }
    }
}

/// One brush stroke over the rest surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Stroke {
    /// What it paints.
    pub brush: Brush,
    /// The stroke's path on (or near) the surface, model space at rest.
    pub points: Vec<Vec3>,
    /// Its radius, model units.
    pub radius: f32,
    /// How much of the brush's value each texel takes (0..1).
    pub strength: f32,
    /// How the effect falls off toward the radius.
    pub falloff: Falloff,
    /// Also paints the stroke mirrored in x (x = 0 the plane of symmetry).
    pub mirror_x: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> Mesh {
        // A unit square in the xz plane, uv = (x, z), normal +y, tangent +x.
        Mesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 1.0),
                Vec3::new(0.0, 0.0, 1.0),
            ],
            normals: vec![Vec3::Y; 4],
            tangents: vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4],
            uvs: vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 1.0),
            ],
            indices: vec![0, 2, 1, 0, 3, 2],
            ..Default::default()
        }
    }

    fn stroke(brush: Brush, points: Vec<Vec3>, radius: f32) -> Stroke {
        Stroke {
            brush,
            points,
            radius,
            strength: 1.0,
            falloff: Falloff::Constant,
            mirror_x: false,
        }
    }

    #[test]
    fn an_empty_groom_is_neutral() {
        let g = Groom::default();
        assert!(g.is_empty());
        assert_eq!(g.at(Vec2::new(0.3, 0.7)), GroomSample::NEUTRAL);
    }

    #[test]
    fn neutral_maps_decode_to_the_neutral_sample() {
        let mut g = Groom {
            length_max: 1.0,
            ..Groom::default()
        };
        for k in MapKind::ALL {
            *g.map_mut(k) = Some(GroomMap::filled(3, 2, g.neutral_texel(k)));
        }
        let s = g.at(Vec2::new(0.4, 0.1));
        assert_eq!(s.length, 1.0);
        assert_eq!(s.density, 1.0);
        assert_eq!(s.comb, Vec2::ZERO);
        assert_eq!(s.clump, 0.0);
        assert_eq!(s.tint, Vec3::ONE);
    }

    #[test]
    fn bilinear_sampling_matches_texel_centres_and_midpoints() {
        let m = GroomMap {
            width: 2,
            height: 1,
            texels: vec![0, 0, 0, 255, 255, 0, 0, 255],
        };
        assert_eq!(m.sample(Vec2::new(0.25, 0.5)).x, 0.0);
        assert_eq!(m.sample(Vec2::new(0.75, 0.5)).x, 1.0);
        assert!((m.sample(Vec2::new(0.5, 0.5)).x - 0.5).abs() < 1e-6);
        // Repeats: u = 1.25 is u = 0.25.
        assert_eq!(m.sample(Vec2::new(1.25, 0.5)).x, 0.0);
    }

    #[test]
    fn comb_encoding_round_trips_and_centres_on_128() {
        assert_eq!(decode_comb(128, 128), Vec2::ZERO);
        assert_eq!(encode_comb(Vec2::ZERO), [128, 128]);
        let c = Vec2::new(0.6, -0.8);
        let d = decode_comb(encode_comb(c)[0], encode_comb(c)[1]);
        assert!((d - c).length() < 0.01, "{d}");
        assert_eq!(decode_comb(0, 255), Vec2::new(-1.0, 1.0));
    }

    #[test]
    fn validation_names_the_map_and_the_problem() {
        let mut g = Groom {
            density: Some(GroomMap {
                width: 2,
                height: 2,
                texels: vec![0; 15],
            }),
            ..Groom::default()
        };
        let e = g.validate().unwrap_err();
        assert!(
            e.to_string().contains("density") && e.to_string().contains("15"),
            "{e}"
        );
        g.density = Some(GroomMap::filled(1, 1, [0; 4]));
        g.clump = Some(GroomMap {
            width: MAX_MAP_SIZE + 1,
            height: 1,
            texels: vec![],
        });
        assert!(matches!(
            g.validate(),
            Err(GroomError::Size { map: "clump", .. })
        ));
        g.clump = None;
        g.length_max = f32::NAN;
        assert!(matches!(g.validate(), Err(GroomError::LengthMax(_))));
        g.length_max = 2.0;
        assert_eq!(g.validate(), Ok(()));
    }

    #[test]
    fn resampling_keeps_a_flat_map_flat() {
        let m = GroomMap::filled(3, 5, [10, 20, 30, 40]);
        let r = m.resampled(8, 2);
        assert_eq!((r.width, r.height), (8, 2));
        assert!(r.texels.chunks_exact(4).all(|t| t == [10, 20, 30, 40]));
    }

    #[test]
    fn the_canvas_covers_a_quad_once_and_finds_its_points() {
        let mesh = quad();
        let c = GroomCanvas::new(&[(&mesh, Mat4::IDENTITY)], 8, 8, 0);
        assert_eq!(c.covered, 64);
        assert_eq!(c.overlapping, 0);
        let t = c.texels[8 + 3].unwrap(); // x = 3, y = 1: uv (0.4375, 0.1875)
        assert!((t.position - Vec3::new(0.4375, 0.0, 0.1875)).length() < 1e-4);
        assert!((t.normal - Vec3::Y).length() < 1e-5);
        assert!((t.tangent - Vec3::X).length() < 1e-5);
        // B = N x T = y x x = -z.
        assert!((t.bitangent + Vec3::Z).length() < 1e-5);
    }

    #[test]
    fn mirrored_uvs_are_found_as_overlap() {
        let a = quad();
        let mut b = quad();
        for p in &mut b.positions {
            p.x = -p.x;
        }
        let c = GroomCanvas::new(&[(&a, Mat4::IDENTITY), (&b, Mat4::IDENTITY)], 8, 8, 0);
        assert!((c.overlap() - 1.0).abs() < 1e-6, "{}", c.overlap());
        let one = GroomCanvas::new(&[(&a, Mat4::IDENTITY)], 8, 8, 0);
        assert_eq!(one.overlap(), 0.0);
    }

    #[test]
    fn a_density_stroke_paints_a_bald_patch_inside_its_radius_only() {
        let mesh = quad();
        let c = GroomCanvas::new(&[(&mesh, Mat4::IDENTITY)], 16, 16, 0);
        let mut g = Groom::default();
        let n = c.paint(
            &mut g,
            &stroke(Brush::Density(0.0), vec![Vec3::new(0.5, 0.0, 0.5)], 0.2),
        );
        assert!(n > 0);
        assert!(g.at(Vec2::new(0.5, 0.5)).density < 0.01);
        assert_eq!(g.at(Vec2::new(0.05, 0.05)).density, 1.0);
        // Untouched maps stay unset.
        assert!(g.length.is_none() && g.direction.is_none());
    }

    #[test]
    fn a_length_stroke_reaches_its_value_in_look_lengths() {
        let mesh = quad();
        let c = GroomCanvas::new(&[(&mesh, Mat4::IDENTITY)], 16, 16, 0);
        let mut g = Groom::default();
        c.paint(
            &mut g,
            &stroke(Brush::Length(1.8), vec![Vec3::new(0.5, 0.0, 0.5)], 0.3),
        );
        assert!((g.at(Vec2::new(0.5, 0.5)).length - 1.8).abs() < 0.02);
        // Unpainted texels keep the look's length (to 8 bits).
        assert!((g.at(Vec2::new(0.03, 0.97)).length - 1.0).abs() < 0.01);
    }

    #[test]
    fn a_comb_stroke_lays_the_hair_along_the_drag() {
        let mesh = quad();
        let c = GroomCanvas::new(&[(&mesh, Mat4::IDENTITY)], 16, 16, 0);
        let mut g = Groom::default();
        // Drag toward +z, which is -B on this quad (B = -z).
        let s = stroke(
            Brush::Comb,
            vec![Vec3::new(0.5, 0.0, 0.3), Vec3::new(0.5, 0.0, 0.7)],
            0.3,
        );
        c.paint(&mut g, &s);
        let comb = g.at(Vec2::new(0.5, 0.5)).comb;
        assert!((comb - Vec2::new(0.0, -1.0)).length() < 0.02, "{comb}");
    }

    #[test]
    fn mirror_x_paints_both_sides() {
        // A quad from x = -1 to 1 with uv over both halves.
        let mut mesh = quad();
        for p in &mut mesh.positions {
            p.x = p.x * 2.0 - 1.0;
        }
        let c = GroomCanvas::new(&[(&mesh, Mat4::IDENTITY)], 32, 32, 0);
        let mut g = Groom::default();
        let mut s = stroke(Brush::Density(0.0), vec![Vec3::new(0.6, 0.0, 0.5)], 0.2);
        s.mirror_x = true;
        c.paint(&mut g, &s);
        // x = 0.6 is u = 0.8, x = -0.6 is u = 0.2.
        assert!(g.at(Vec2::new(0.8, 0.5)).density < 0.01);
        assert!(g.at(Vec2::new(0.2, 0.5)).density < 0.01);
        assert_eq!(g.at(Vec2::new(0.5, 0.5)).density, 1.0);
    }

    #[test]
    fn smoothing_softens_an_edge() {
        let mesh = quad();
        let c = GroomCanvas::new(&[(&mesh, Mat4::IDENTITY)], 16, 16, 0);
        let mut g = Groom::default();
        c.paint(
            &mut g,
            &stroke(Brush::Density(0.0), vec![Vec3::new(0.25, 0.0, 0.5)], 0.2),
        );
        let edge = |g: &Groom| g.at(Vec2::new(0.25 + 0.2, 0.5)).density;
        let before = edge(&g);
        c.paint(
            &mut g,
            &stroke(
                Brush::Smooth(MapKind::Density),
                vec![Vec3::new(0.25, 0.0, 0.5)],
                0.5,
            ),
        );
        assert_ne!(edge(&g), before);
    }

    #[test]
    fn paint_bleeds_out_of_its_island_and_no_further() {
        // The quad's UVs squeezed into the left half of a 32 x 8 map: texels x >= 16 are
        // outside every island.
        let mut mesh = quad();
        for uv in &mut mesh.uvs {
            uv.x *= 0.5;
        }
        let c = GroomCanvas::new(&[(&mesh, Mat4::IDENTITY)], 32, 8, 0);
        let mut g = Groom::default();
        let changed = c.paint(
            &mut g,
            &stroke(Brush::Density(0.0), vec![Vec3::new(0.5, 0.0, 0.5)], 2.0),
        );
        // Only covered texels count as painted.
        assert_eq!(changed, 16 * 8);
        let m = g.density.as_ref().unwrap();
        let at = |x: i64| m.texel(x, 4).x;
        assert_eq!(at(15), 0.0);
        // Bled: the rings just outside the island.
        for x in 16..16 + DILATE_RINGS as i64 {
            assert_eq!(at(x), 0.0, "x = {x}");
        }
        // Beyond them, neutral.
        assert_eq!(at(16 + DILATE_RINGS as i64), 1.0);
        assert_eq!(at(31), 1.0);
    }
}
