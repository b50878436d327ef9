//! [`FrameContext`]: what every pass reads while it records one frame, made once per frame by
//! [`crate::renderer::Renderer`] after culling and uploads.

use crate::frame::draws::FurDraws;
use crate::frame::scene::FrameScene;
use crate::resources::material::GpuMaterial;
use crate::resources::object_slots::ObjectSlots;
use pelage_core::scene_graph::DrawList;

/// One frame as the passes see it.
#[derive(Debug, Clone, Copy)]
pub struct FrameContext<'f, 'a> {
    /// The scene being drawn.
    pub scene: &'f FrameScene<'a>,
    /// Culled and sorted objects: item ids are indices into `scene.objects`.
    pub list: &'f DrawList,
    /// The furry objects, all of them (shadow casters) and the visible ones back to front.
    pub fur: &'f FurDraws<'a>,
    /// Group 0: frame uniforms and the shadow maps.
    pub frame_bind_group: &'f wgpu::BindGroup,
    /// Group 2 slots, slot i for `scene.objects[i]`.
    pub objects: &'f ObjectSlots,
    /// For objects without a material.
    pub default_material: &'f GpuMaterial,
    /// The fur casts into the deep opacity map this frame (not into the shadow map).
    pub deep_shadows: bool,
}
