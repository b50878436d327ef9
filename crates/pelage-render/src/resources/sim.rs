//! [`GpuFurSim`]: the simulation state of one fur (64 bytes a vertex on the GPU, a [`SimClock`]
//! on the CPU), stepped by [`crate::passes::dynamics::DynamicsPass`].

use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;
use crate::gpu::uniforms::DynamicsUniforms;
use crate::resources::fur::GpuFur;
use bytemuck::Zeroable;
use glam::{Mat4, Vec4};
use pelage_core::dynamics::{Advance, FurDynamics, HairState, SETTLE_STEPS, SimClock};
use wgpu::util::DeviceExt;

/// Group 0 of the simulation shader: binding 0 [`DynamicsUniforms`], 1 vertices and 2
/// attributes (read-only storage), 3 hair states and 4 tip offsets (read-write storage). Made
/// once by [`crate::passes::dynamics::DynamicsPass`]; every [`GpuFurSim`] is bound with it.
#[derive(Debug, Clone)]
pub struct SimLayout(pub wgpu::BindGroupLayout);

impl SimLayout {
    /// The layout on `device`.
    pub fn new(device: &wgpu::Device) -> SimLayout {
        use crate::gpu::layouts::{compute_storage_entry as storage, compute_uniform_entry};
        SimLayout(
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("SimLayout"),
                entries: &[
                    compute_uniform_entry(0, size_of::<DynamicsUniforms>()),
                    storage(1, true),
                    storage(2, true),
                    storage(3, false),
                    storage(4, false),
                    storage(5, true),
                ],
            }),
        )
    }
}

/// Refuses parameters out of range and a world scale that is not a positive number.
fn check(params: &FurDynamics, units_per_metre: f32) -> Result<(), RenderError> {
    params
        .validate()
        .map_err(|e| RenderError::Geometry(e.to_string()))?;
    if !(units_per_metre.is_finite() && units_per_metre > 0.0) {
        return Err(RenderError::Geometry(format!(
            "fur dynamics: {units_per_metre} world units per metre is not a positive number"
        )));
    }
    Ok(())
}

/// The simulation state of one fur.
#[derive(Debug)]
pub struct GpuFurSim {
    /// One [`HairState`] per vertex (`STORAGE | COPY_SRC`).
    pub state: wgpu::Buffer,
    uniforms: wgpu::Buffer,
    pub(crate) bind_group: wgpu::BindGroup,
    tips: wgpu::Buffer,
    pub(crate) vertex_count: u32,
    params: FurDynamics,
    units_per_metre: f32,
    clock: SimClock,
}

impl GpuFurSim {
    /// A simulation of `fur` with `params`, in a world of `units_per_metre` (see
    /// `pelage_core::dynamics`: 1 for glTF's metres). Refuses parameters out of range.
    pub fn new(
        device: &wgpu::Device,
        layout: &SimLayout,
        fur: &GpuFur,
        params: &FurDynamics,
        units_per_metre: f32,
    ) -> Result<GpuFurSim, RenderError> {
        check(params, units_per_metre)?;
        let n = fur.vertex_count.max(1);
        let state = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("GpuFurSim::state"),
            size: u64::from(n) * size_of::<HairState>() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuFurSim::uniforms"),
            contents: bytemuck::bytes_of(&DynamicsUniforms::zeroed()),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let g = &fur.geometry;
        let bind_group = crate::gpu::layouts::bind_in_order(
            device,
            "GpuFurSim::bind_group",
            &layout.0,
            &[
                uniforms.as_entire_binding(),
                g.vertices.as_entire_binding(),
                g.attributes.as_entire_binding(),
                state.as_entire_binding(),
                fur.tips.as_entire_binding(),
                fur.groom().vertices.as_entire_binding(),
            ],
        );
        Ok(GpuFurSim {
            state,
            uniforms,
            bind_group,
            tips: fur.tips.clone(),
            vertex_count: fur.vertex_count,
            params: params.clone(),
            units_per_metre,
            clock: SimClock::new(),
        })
    }

    /// The parameters it runs with.
    pub fn params(&self) -> &FurDynamics {
        &self.params
    }

    /// Whether it runs (the parameters' `enabled`).
    pub fn running(&self) -> bool {
        self.params.enabled && self.vertex_count > 0
    }

    /// New parameters and world scale, from the next frame on (live). Turning it off puts the
    /// fur back on the skin; turning it on starts from rest.
    pub fn set_params(
        &mut self,
        queue: &wgpu::Queue,
        params: &FurDynamics,
        units_per_metre: f32,
    ) -> Result<(), RenderError> {
        check(params, units_per_metre)?;
        self.units_per_metre = units_per_metre;
        if params.enabled != self.params.enabled {
            self.clock.reset();
            if !params.enabled {
                let zeros = vec![0u8; self.tips.size() as usize];
                queue.write_buffer(&self.tips, 0, &zeros);
            }
        }
        self.params = params.clone();
        Ok(())
    }

    /// Makes the next frame start from rest (a cut, a clip change).
    pub fn reset(&mut self) {
        self.clock.reset();
    }

    /// Advances the clock to scene time `time` (seconds) for `fur` (the one it was made for:
    /// its length and comb as they are now) with its vertices placed by `transform` (identity
    /// for vertices skinned into world space), and uploads what the next recorded dispatch does.
    pub fn advance(
        &mut self,
        queue: &wgpu::Queue,
        fur: &GpuFur,
        time: f64,
        transform: Mat4,
    ) -> Advance {
        let a = self.clock.advance(time);
        let p = &self.params;
        let normal_matrix = Mat4::from_mat3(glam::Mat3::from_mat4(transform).inverse().transpose());
        let u = DynamicsUniforms {
            model: transform,
            normal_matrix,
            comb: glam::Vec3::from(fur.look.comb)
                .normalize_or_zero()
                .extend(fur.look.comb_strength),
            shape: Vec4::new(fur.length, self.units_per_metre, time as f32, a.frame_dt),
            spring: Vec4::new(p.omega(), p.damping, p.inertia, p.clearance),
            gravity: Vec4::new(
                0.0,
                -pelage_core::dynamics::GRAVITY * p.gravity,
                0.0,
                p.gust,
            ),
            wind: glam::Vec3::from(p.wind).extend(p.turbulence),
            steps: [
                a.substeps,
                u32::from(a.reset),
                self.vertex_count,
                SETTLE_STEPS,
            ],
            groom: Vec4::new(fur.look.groom, 0.0, 0.0, 0.0),
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        a
    }

    /// Reads every hair's state back (for tests and tools; waits for the GPU).
    pub fn read_state(&self, ctx: &GpuContext) -> Result<Vec<HairState>, RenderError> {
        let bytes = crate::gpu::readback::read_buffer(ctx, &self.state, self.state.size())?;
        Ok(bytemuck::cast_slice(&bytes)[..self.vertex_count as usize].to_vec())
    }
}
