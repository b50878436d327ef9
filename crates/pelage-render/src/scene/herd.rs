//! [`GpuHerd`]: many copies of a few built creatures, each posed, placed and drawn apart
//! ([`pelage_core::herd`] says where each stands and what it plays).
//!
//! Each variant is uploaded once at two mesh details (the full mesh, and a coarse one for
//! creatures small on screen), with its fur; every member is a [`GpuModel::instance`] of both
//! (shared indices, attributes, skin weights, materials, fin edges and fur maps; its own skinned
//! vertices, joints and fur uniforms). Each frame a member is drawn at the coarse detail when
//! its body is smaller on screen than [`GpuHerd::coarse_below`] pixels, is posed at that detail
//! only, and is culled by bounds around its joints (no CPU skinning).

use crate::frame::scene::FrameScene;
use crate::gpu::context::GpuContext;
use crate::renderer::Renderer;
use crate::resources::fur::GpuFurTextures;
use crate::scene::model::GpuModel;
use crate::scene::model::posed_bounds;
use pelage_core::camera::Camera;
use pelage_core::fur_look::FurLook;
use pelage_core::herd::HerdMember;
use pelage_core::model::{ClipCycle, Model};

/// One kind of creature in a herd: the same creature built at two mesh details (the same
/// skeleton and clips; the coarse one may be the full one again).
#[derive(Debug, Clone, Copy)]
pub struct HerdVariant<'m> {
    /// The full mesh.
    pub full: &'m Model,
    /// The mesh drawn when the creature is small on screen.
    pub coarse: &'m Model,
}

/// One member on the GPU: its two copies and what it plays.
#[derive(Debug)]
struct Member<'m> {
    member: HerdMember,
    models: [&'m Model; 2],
    gpu: [GpuModel; 2],
    clip: Option<usize>,
    cycle: Option<ClipCycle>,
    duration: f32,
    /// The creature's rest size (bounding-box diagonal) and its culling margin around the joints.
    size: f32,
    margin: f32,
    /// Which detail the last update posed (0 full, 1 coarse).
    detail: usize,
}

/// A herd on the GPU: see the module docs.
#[derive(Debug)]
pub struct GpuHerd<'m> {
    members: Vec<Member<'m>>,
    /// Pixels of body size on screen (rest bounding-box diagonal) under which a member is drawn
    /// at its variant's coarse detail.
    pub coarse_below: f32,
}

/// How many members of the herd each detail drew in the last update.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HerdStats {
    /// Members posed at the full detail.
    pub full: u32,
    /// Members posed at the coarse detail.
    pub coarse: u32,
}

impl<'m> GpuHerd<'m> {
    /// Uploads every variant at both details with fur of `look` (as long as `look.length`
    /// says, of each variant's rest size; `textures` the bake) and makes one member of each
    /// of `members` (their `variant` indexes `variants`, their `clip` the variant's clips).
    pub fn new(
        ctx: &GpuContext,
        renderer: &Renderer,
        textures: &GpuFurTextures,
        look: &FurLook,
        variants: &[HerdVariant<'m>],
        members: &[HerdMember],
    ) -> GpuHerd<'m> {
        let upload = |model: &Model| {
            let mut gpu = GpuModel::new(ctx, renderer, model, true);
            let clip = (!model.clips.is_empty()).then_some(0);
            let size = posed_bounds(model, &model.pose(clip, 0.0)).diagonal();
            gpu.add_fur(ctx, renderer, model, textures, look, look.length * size);
            (gpu, size)
        };
        let templates: Vec<[(GpuModel, f32); 2]> = (variants.iter())
            .map(|v| [upload(v.full), upload(v.coarse)])
            .collect();
        let members = (members.iter())
            .filter(|m| m.variant < variants.len())
            .map(|m| {
                let v = variants[m.variant];
                let t = &templates[m.variant];
                let clips = v.full.clips.len();
                let clip = (clips > 0).then_some(m.clip % clips.max(1));
                let cycle = clip.and_then(|c| v.full.clip_cycle(c));
                Member {
                    member: *m,
                    models: [v.full, v.coarse],
                    gpu: [
                        t[0].0.instance(ctx, renderer, textures),
                        t[1].0.instance(ctx, renderer, textures),
                    ],
                    clip,
                    duration: clip.map_or(1.0, |c| v.full.clips[c].duration()),
                    cycle,
                    size: t[0].1,
                    margin: 0.25 * t[0].1,
                    detail: 0,
                }
            })
            .collect();
        GpuHerd {
            members,
            coarse_below: 160.0,
        }
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// Whether the herd has no member.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Poses the first `count` members at time `t` (each from its phase, its clip looped, root
    /// motion carried on), each at the detail its size on screen asks for, seen by `camera`
    /// into a target `height` pixels high.
    pub fn update(
        &mut self,
        ctx: &GpuContext,
        camera: &Camera,
        height: u32,
        t: f32,
        count: usize,
    ) -> HerdStats {
        let scale = 1.0 / (camera.fov_y * 0.5).tan() * height as f32 * 0.5;
        let mut stats = HerdStats::default();
        for m in self.members.iter_mut().take(count) {
            // Where it stood after the last update (its placement before the first).
            let last = m.gpu[m.detail].skeleton_bounds(m.models[m.detail], 0.0);
            let at = if last.is_empty() {
                m.member.placement().w_axis.truncate()
            } else {
                last.center()
            };
            let pixels = m.size * scale / camera.eye.distance(at).max(1e-6);
            m.detail = usize::from(pixels < self.coarse_below);
            if m.detail == 0 {
                stats.full += 1;
            } else {
                stats.coarse += 1;
            }
            let model = m.models[m.detail];
            let time = t + m.member.phase;
            let pose = match (&m.cycle, m.clip) {
                (Some(cycle), Some(c)) => model.pose_looped(c, cycle, time),
                (None, clip) => model.pose(clip, time % m.duration.max(1e-3)),
                (Some(_), None) => model.pose(None, 0.0),
            };
            m.gpu[m.detail].update_placed(ctx, model, &pose, m.member.placement());
        }
        stats
    }

    /// Adds the first `count` members (at the detail the last update posed) to `scene`, with
    /// culling bounds around their joints.
    pub fn add_to<'a>(&'a self, scene: &mut FrameScene<'a>, with_fur: bool, count: usize) {
        for m in self.members.iter().take(count) {
            let gpu = &m.gpu[m.detail];
            let bounds = gpu.skeleton_bounds(m.models[m.detail], m.margin);
            gpu.add_to_with_bounds(scene, with_fur, Some(bounds));
        }
    }

    /// Changes every member's fur look by `edit` (at both details).
    pub fn set_look(&mut self, queue: &wgpu::Queue, edit: impl Fn(&mut FurLook)) {
        let parts = (self.members.iter_mut())
            .flat_map(|m| m.gpu.iter_mut())
            .flat_map(|g| g.parts.iter_mut());
        for part in parts {
            if let Some(fur) = &mut part.fur {
                let mut look = fur.look.clone();
                edit(&mut look);
                fur.set_shells(queue, &look);
            }
        }
    }
}
