//! The GPU context: instance, chosen adapter, device and queue, plus the error sink that turns
//! wgpu's asynchronous errors (uncaptured validation errors, device loss) into [`RenderError`]s.
//!
//! Adapter choice honours wgpu's environment variables: `WGPU_BACKEND` limits the backends,
//! `WGPU_ADAPTER_NAME` picks by (case-insensitive) name substring, and the instance flags come
//! from the environment as wgpu reads them. Otherwise a hardware adapter is preferred, then a
//! software Vulkan driver (lavapipe), then GL (llvmpipe through EGL), then anything else.

use crate::gpu::error::RenderError;
use std::sync::{Arc, Mutex};

/// How an adapter ranked, for `pelage adapters` and logs.
#[derive(Debug, Clone)]
pub struct AdapterChoice {
    /// The adapter's name as the driver reports it.
    pub name: String,
    /// The backend it runs on (Vulkan, Metal, DX12, GL).
    pub backend: wgpu::Backend,
    /// Discrete, integrated, virtual, CPU (software) or other.
    pub device_type: wgpu::DeviceType,
    /// Driver name and version, trimmed; may be empty.
    pub driver: String,
    /// Lower is preferred.
    pub rank: u32,
}

impl AdapterChoice {
    /// Ranks an adapter from its info (hardware first, then lavapipe, then llvmpipe GL).
    pub fn of(info: &wgpu::AdapterInfo) -> AdapterChoice {
        let hardware = matches!(
            info.device_type,
            wgpu::DeviceType::DiscreteGpu
                | wgpu::DeviceType::IntegratedGpu
                | wgpu::DeviceType::VirtualGpu
        );
        let rank = match (hardware, info.backend) {
            (true, wgpu::Backend::Gl) => 1,
            (true, _) => 0,
            (false, wgpu::Backend::Vulkan) => 2,
            (false, wgpu::Backend::Gl) => 3,
            (false, _) => 4,
        };
        AdapterChoice {
            name: info.name.clone(),
            backend: info.backend,
            device_type: info.device_type,
            driver: format!("{} {}", info.driver, info.driver_info)
                .trim()
                .to_owned(),
            rank,
        }
    }
}

impl std::fmt::Display for AdapterChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({:?}, {:?}",
            self.name, self.backend, self.device_type
        )?;
        if !self.driver.is_empty() {
            write!(f, ", {}", self.driver)?;
        }
        write!(f, ")")
    }
}

/// Errors reported by wgpu callbacks, drained by [`GpuContext::check`].
#[derive(Debug, Default)]
struct ErrorSink {
    errors: Vec<String>,
    lost: Option<String>,
}

/// Instance, adapter, device and queue, shared by every target and pass. A clone is another
/// handle to the same device (and the same error sink), not a second device.
#[derive(Clone)]
pub struct GpuContext {
    /// The instance the adapter came from (and window surfaces are made with).
    pub instance: wgpu::Instance,
    /// The chosen adapter.
    pub adapter: wgpu::Adapter,
    /// The device every resource is created on.
    pub device: wgpu::Device,
    /// The device's queue: uploads and command submission.
    pub queue: wgpu::Queue,
    /// How the adapter ranked, for reports and logs.
    pub choice: AdapterChoice,
    sink: Arc<Mutex<ErrorSink>>,
}

impl std::fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuContext")
            .field("adapter", &self.choice)
            .finish()
    }
}

/// The instance descriptor used everywhere: defaults overridden by wgpu's environment
/// variables (WGPU_BACKEND, WGPU_DEBUG, WGPU_VALIDATION, ...).
pub fn instance_descriptor() -> wgpu::InstanceDescriptor {
    wgpu::InstanceDescriptor::new_without_display_handle_from_env()
}

/// All adapters the instance can see, best first, after `WGPU_ADAPTER_NAME` filtering.
pub fn ranked_adapters(
    instance: &wgpu::Instance,
    surface: Option<&wgpu::Surface<'_>>,
) -> Vec<(wgpu::Adapter, AdapterChoice)> {
    let all = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
    rank_adapters(all, surface)
}

/// `adapters` that can present to `surface` (when given) and match `WGPU_ADAPTER_NAME`, best
/// first: what [`GpuContext::headless`] and the viewer's window both choose from.
pub fn rank_adapters(
    adapters: impl IntoIterator<Item = wgpu::Adapter>,
    surface: Option<&wgpu::Surface<'_>>,
) -> Vec<(wgpu::Adapter, AdapterChoice)> {
    let wanted = std::env::var("WGPU_ADAPTER_NAME")
        .ok()
        .map(|s| s.to_lowercase());
    let mut adapters: Vec<_> = adapters
        .into_iter()
        .filter(|a| surface.is_none_or(|s| a.is_surface_supported(s)))
        .map(|a| {
            let c = AdapterChoice::of(&a.get_info());
            (a, c)
        })
        .filter(|(_, c)| {
            wanted
                .as_ref()
                .is_none_or(|w| c.name.to_lowercase().contains(w))
        })
        .collect();
    // Stable sort keeps the instance's own order among equals.
    adapters.sort_by_key(|(_, c)| c.rank);
    adapters
}

/// How many GPU objects of a kind the context's instance holds alive now ([`GpuContext::resources`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ResourceCounts {
    /// Buffers.
    pub buffers: usize,
    /// Textures.
    pub textures: usize,
    /// Texture views.
    pub texture_views: usize,
    /// Bind groups.
    pub bind_groups: usize,
    /// Render and compute pipelines.
    pub pipelines: usize,
}

impl GpuContext {
    /// The GPU objects alive now, from wgpu's own registry report (`None` on a backend without
    /// one, such as the browser's WebGPU): what a long session watches for leaks.
    pub fn resources(&self) -> Option<ResourceCounts> {
        #[cfg(target_arch = "wasm32")]
        return None;
        #[cfg(not(target_arch = "wasm32"))]
        {
            let r = self.instance.generate_report()?.hub;
            Some(ResourceCounts {
                buffers: r.buffers.num_allocated,
                textures: r.textures.num_allocated,
                texture_views: r.texture_views.num_allocated,
                bind_groups: r.bind_groups.num_allocated,
                pipelines: r.render_pipelines.num_allocated + r.compute_pipelines.num_allocated,
            })
        }
    }

    /// Features requested on the device when the adapter offers them, and only then (so no
    /// adapter is refused for lacking one): the queries of frame profiling
    /// ([`crate::frame::profile`]). Nothing else depends on them.
    pub const OPTIONAL_FEATURES: wgpu::Features = wgpu::Features::TIMESTAMP_QUERY
        .union(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS)
        .union(wgpu::Features::TIMESTAMP_QUERY_INSIDE_PASSES)
        .union(wgpu::Features::PIPELINE_STATISTICS_QUERY);

    /// A context with no window, for offscreen rendering and tests.
    pub fn headless() -> Result<GpuContext, RenderError> {
        let instance = wgpu::Instance::new(instance_descriptor());
        Self::with_instance(instance, None)
    }

    /// A context on `instance` whose adapter can present to `surface` (when given).
    pub fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<GpuContext, RenderError> {
        let mut ranked = ranked_adapters(&instance, surface);
        if ranked.is_empty() {
            let mut tried = match std::env::var("WGPU_BACKEND") {
                Ok(b) => format!("searched WGPU_BACKEND={b}"),
                Err(_) => "searched all backends".to_owned(),
            };
            if let Ok(name) = std::env::var("WGPU_ADAPTER_NAME") {
                tried.push_str(&format!(", adapter name containing '{name}'"));
            }
            return Err(RenderError::NoAdapter { tried });
        }
        let (adapter, choice) = ranked.remove(0);
        log::info!("adapter: {choice}");
        let limits = wgpu::Limits::default().using_resolution(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("GpuContext::device"),
            required_features: adapter.features() & GpuContext::OPTIONAL_FEATURES,
            required_limits: limits,
            ..Default::default()
        }))
        .map_err(|e| RenderError::RequestDevice {
            adapter: choice.name.clone(),
            message: e.to_string(),
        })?;

        let ctx = Self::from_parts(instance, adapter, device, queue);
        ctx.install_error_handler();
        Ok(ctx)
    }

    /// Wraps a device made elsewhere (a window toolkit's, such as eframe's, or a host engine's).
    /// No error handler is installed: the device keeps whatever its owner set, and
    /// [`GpuContext::check`] reports nothing until [`GpuContext::install_error_handler`] is
    /// called (pelage's own programs do; a host with its own handler should not).
    pub fn from_parts(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> GpuContext {
        let choice = AdapterChoice::of(&adapter.get_info());
        GpuContext {
            instance,
            adapter,
            device,
            queue,
            choice,
            sink: Arc::new(Mutex::new(ErrorSink::default())),
        }
    }

    /// Installs pelage's uncaptured-error handler and device-lost callback on the device, so
    /// that [`GpuContext::check`] reports what wgpu raised. They replace any the device had.
    pub fn install_error_handler(&self) {
        let s = self.sink.clone();
        self.device
            .on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                if let Ok(mut s) = s.lock() {
                    // Logged once: a failure repeats every frame and would flood the log; the
                    // rest are counted and reported together by `check`.
                    if s.errors.is_empty() {
                        log::error!("wgpu: {e}");
                    }
                    s.errors.push(e.to_string());
                }
            }));
        let s = self.sink.clone();
        self.device
            .set_device_lost_callback(move |reason, message| {
                // Dropping the device on purpose also reports a loss; that is not an error.
                if reason != wgpu::DeviceLostReason::Destroyed
                    && let Ok(mut s) = s.lock()
                {
                    s.lost = Some(format!("{reason:?}: {message}"));
                }
            });
    }

    /// Returns the first error wgpu reported since the last check (device loss first), clearing
    /// the list. Call after each frame; a frame with errors must not be trusted.
    pub fn check(&self) -> Result<(), RenderError> {
        let mut s = self
            .sink
            .lock()
            .map_err(|_| RenderError::Gpu("error sink poisoned".into()))?;
        if let Some(lost) = s.lost.clone() {
            return Err(RenderError::DeviceLost(lost));
        }
        if !s.errors.is_empty() {
            let all = std::mem::take(&mut s.errors);
            let more = match all.len() - 1 {
                0 => String::new(),
                n => format!("\n(and {n} more wgpu errors after it)"),
            };
            return Err(RenderError::Gpu(format!("{}{more}", all[0])));
        }
        Ok(())
    }

    /// Blocks until the GPU has finished all submitted work.
    pub fn wait_idle(&self) -> Result<(), RenderError> {
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| RenderError::DeviceLost(e.to_string()))?;
        Ok(())
    }

    /// True when the adapter is a software rasteriser (lavapipe, llvmpipe).
    pub fn is_software(&self) -> bool {
        self.choice.device_type == wgpu::DeviceType::Cpu
    }
}
