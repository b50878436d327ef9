//! What every fur technique reads while it records a frame: the frame's bind groups and the
//! object slots that [`crate::fur::FurRenderer`] uploaded in its prepare phase.

use crate::resources::object_slots::ObjectSlots;

/// The fur's per-frame bindings, made by [`crate::fur::FurRenderer`] for each phase.
#[derive(Debug, Clone, Copy)]
pub struct FurFrame<'a> {
    /// Group 0 of the colour draws and compute steps: frame uniforms and the light's maps.
    pub group: &'a wgpu::BindGroup,
    /// Group 0 of draws into a map of the light (stand-ins for the maps being drawn).
    pub casting: &'a wgpu::BindGroup,
    /// Group 2: instance i's uniforms at slot i.
    pub objects: &'a ObjectSlots,
    /// The uploaded frame shadows the fur by the deep opacity map (its pipelines are the deep
    /// variants).
    pub deep_on: bool,
}
