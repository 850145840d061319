//! Device creation: tries the platform's adapters and reports which one it got, so that a
//! user can always see when they are on a software rasterizer.

use std::fmt;

/// Why the GPU gives no device, or no frame. What to do about it (fall back to the CPU
/// rasterizer, or stop) is the caller's choice.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// wgpu found no adapter it could use (the reason it gave).
    #[error("no usable GPU adapter ({0})")]
    NoAdapter(String),
    /// The adapter would not create a device (the reason it gave).
    #[error("the GPU adapter could not create a device ({0})")]
    Device(String),
    /// A frame could not be rendered or read back (validation, memory, a lost device).
    #[error("the GPU could not render the frame: {0}")]
    Render(String),
}

/// What the user is told about the adapter in use.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterDescription {
    /// The adapter's name, as its driver reports it.
    pub name: String,
    /// The graphics API in use (`Vulkan`, `Metal`, `Dx12`, `Gl`, ...), as wgpu's `Debug`
    /// writes it.
    pub backend: String,
    /// The kind of device (`DiscreteGpu`, `IntegratedGpu`, `Cpu`, ...), as wgpu's `Debug`
    /// writes it.
    pub device_type: String,
    /// The driver's name and version information, trimmed (empty where the driver gives
    /// none).
    pub driver: String,
    /// A CPU implementation (lavapipe, llvmpipe, WARP, SwiftShader).
    pub is_software: bool,
}

impl AdapterDescription {
    /// The description of the adapter that wgpu reports as `info`.
    #[must_use]
    pub fn from_info(info: &wgpu::AdapterInfo) -> Self {
        Self {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver: format!("{} {}", info.driver, info.driver_info)
                .trim()
                .to_string(),
            is_software: info.device_type == wgpu::DeviceType::Cpu,
        }
    }
}

impl AdapterDescription {
    /// The adapter wgpu would choose here ([`GpuContext::new_headless`]'s choice, which
    /// honours `WGPU_BACKEND`), without creating a device; `None` where there is none.
    #[must_use]
    pub fn probe() -> Option<Self> {
        let (_instance, adapter) = request_adapter(wgpu::Backends::all()).ok()?;
        Some(Self::from_info(&adapter.get_info()))
    }
}

/// An instance on `backends` (and those `WGPU_BACKEND` names) and its high-performance
/// adapter, or the fallback adapter where there is none.
fn request_adapter(backends: wgpu::Backends) -> Result<(wgpu::Instance, wgpu::Adapter), GpuError> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    descriptor.backends &= backends;
    let instance = wgpu::Instance::new(descriptor);
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        ..Default::default()
    }))
    .or_else(|_| {
        pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            force_fallback_adapter: true,
            ..Default::default()
        }))
    })
    .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
    Ok((instance, adapter))
}

impl fmt::Display for AdapterDescription {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({}, {})", self.name, self.backend, self.device_type)?;
        if self.is_software {
            write!(f, " - software rasterizer")?;
        }
        Ok(())
    }
}

/// A device and queue for offscreen rendering, with the adapter's description.
pub struct GpuContext {
    /// The device every buffer, texture and pipeline is created on.
    pub device: wgpu::Device,
    /// The queue that takes the device's uploads and command buffers.
    pub queue: wgpu::Queue,
    /// What the user is told about the adapter the device came from.
    pub adapter: AdapterDescription,
}

impl GpuContext {
    /// Creates a device with no window. Honours `WGPU_BACKEND` and friends.
    pub fn new_headless() -> Result<Self, GpuError> {
        Self::new_headless_on(wgpu::Backends::all())
    }

    /// [`GpuContext::new_headless`] on a thread that holds an OpenGL context of its own
    /// (a window drawn with OpenGL): every backend but wgpu's OpenGL one, which cannot
    /// list its adapters there.
    pub fn new_headless_beside_gl() -> Result<Self, GpuError> {
        Self::new_headless_on(wgpu::Backends::all() - wgpu::Backends::GL)
    }

    /// A device on the first of `backends` (narrowed further by `WGPU_BACKEND`) that has
    /// an adapter.
    fn new_headless_on(backends: wgpu::Backends) -> Result<Self, GpuError> {
        let (_instance, adapter) = request_adapter(backends)?;
        let info = adapter.get_info();
        let limits = if info.backend == wgpu::Backend::Gl {
            wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits())
        } else {
            wgpu::Limits::default().using_resolution(adapter.limits())
        };
        // Timestamp queries where the adapter has them: the bench then reports the GPU's
        // own time for the render pass beside the wall time.
        let optional = wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shadelab"),
            required_features: adapter.features() & optional,
            required_limits: limits,
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            adapter: AdapterDescription::from_info(&info),
        })
    }

    /// Whether render passes can be timed on the GPU (timestamp queries).
    #[must_use]
    pub fn has_timestamps(&self) -> bool {
        self.device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
    }

    /// The largest texture side this device can render to.
    #[must_use]
    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}
