//! The headless wgpu context every pass runs in.
//!
//! The adapter follows wgpu's usual environment variables: `WGPU_BACKEND` (vulkan, gl, …)
//! restricts the backends, `WGPU_ADAPTER_NAME` picks the first adapter whose name contains it
//! (case-insensitive), `WGPU_POWER_PREF` is honoured otherwise; the default is the
//! high-performance adapter of the primary backends (Vulkan, Metal, DX12), then GL if none has
//! one. No adapter is an error that says how to get one.

use serde::Serialize;

use crate::error::{GpuError, Result};

/// The adapter a result was computed on, as recorded in reports and bench output.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct AdapterDescription {
    pub name: String,
    /// wgpu backend: Vulkan, Gl, Metal, Dx12.
    pub backend: String,
    pub driver: String,
    pub driver_info: String,
    pub device_type: String,
}

impl std::fmt::Display for AdapterDescription {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({}, {} {})",
            self.name, self.backend, self.driver, self.driver_info
        )
    }
}

impl AdapterDescription {
    /// A short name for file names: lower-case alphanumerics and dashes.
    pub fn slug(&self) -> String {
        let s: String = format!("{}-{}", self.backend, self.name)
            .to_lowercase()
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
            .collect();
        s.split('-')
            .filter(|p| !p.is_empty())
            .collect::<Vec<_>>()
            .join("-")
    }

    /// Is this a software rasterizer (lavapipe, llvmpipe, WARP, SwiftShader)?
    pub fn is_software(&self) -> bool {
        self.device_type == "Cpu"
    }
}

/// A device and queue on the chosen adapter.
pub struct GpuContext {
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub description: AdapterDescription,
    /// Whether render and compute passes can be timed with timestamp queries.
    pub timestamps: bool,
    /// The first wgpu error no error scope caught since the last report (a buffer over the
    /// adapter's limits made outside [`GpuContext::scoped`], …), reported once by the next
    /// [`GpuContext::wait`] or [`GpuContext::scoped`] instead of by wgpu's default handler,
    /// which panics.
    uncaptured: std::sync::Arc<std::sync::Mutex<Option<String>>>,
}

impl GpuContext {
    /// Open the adapter chosen by the environment (see the module docs).
    pub fn new() -> Result<GpuContext> {
        pollster::block_on(Self::new_async())
    }

    async fn new_async() -> Result<GpuContext> {
        let backends_env = std::env::var("WGPU_BACKEND").ok().filter(|b| !b.is_empty());
        if backends_env.is_none() {
            // Primary backends first; GL only as a fallback (probing it prints EGL noise).
            for backends in [wgpu::Backends::PRIMARY, wgpu::Backends::GL] {
                match Self::open(backends, None).await {
                    Err(GpuError::NoAdapter { .. }) => continue,
                    other => return other,
                }
            }
            return Err(GpuError::NoAdapter { backends: None });
        }
        Self::open(wgpu::Backends::all(), backends_env).await
    }

    /// Open an adapter among `backends` (narrowed by `WGPU_BACKEND` when `backends_env` is set).
    async fn open(backends: wgpu::Backends, backends_env: Option<String>) -> Result<GpuContext> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if backends_env.is_none() {
            desc.backends = backends;
        }
        let instance = wgpu::Instance::new(desc);
        let adapter = match std::env::var("WGPU_ADAPTER_NAME") {
            Ok(wanted) if !wanted.is_empty() => {
                let adapters = instance.enumerate_adapters(backends).await;
                let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
                adapters
                    .into_iter()
                    .find(|a| {
                        a.get_info()
                            .name
                            .to_lowercase()
                            .contains(&wanted.to_lowercase())
                    })
                    .ok_or_else(|| {
                        if names.is_empty() {
                            GpuError::NoAdapter {
                                backends: backends_env.clone(),
                            }
                        } else {
                            GpuError::AdapterNotFound {
                                wanted: wanted.clone(),
                                available: names.join(", "),
                            }
                        }
                    })?
            }
            _ => instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::from_env()
                        .unwrap_or(wgpu::PowerPreference::HighPerformance),
                    ..Default::default()
                })
                .await
                .map_err(|_| GpuError::NoAdapter {
                    backends: backends_env.clone(),
                })?,
        };
        let info = adapter.get_info();
        let description = AdapterDescription {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            driver: info.driver.clone(),
            driver_info: info.driver_info.clone(),
            device_type: format!("{:?}", info.device_type),
        };
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        // Timestamps when available; adapter-specific format features so that GL drivers that
        // can render to 32-bit float targets (llvmpipe can) say so.
        let wanted = wgpu::Features::TIMESTAMP_QUERY
            | wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES;
        let required_features = adapter.features() & wanted;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("ssgi_device"),
                required_features,
                required_limits: adapter.limits(),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device {
                adapter: description.to_string(),
                message: e.to_string(),
            })?;
        let uncaptured = std::sync::Arc::new(std::sync::Mutex::new(None));
        let slot = uncaptured.clone();
        device.on_uncaptured_error(std::sync::Arc::new(move |e: wgpu::Error| {
            if let Ok(mut first) = slot.lock() {
                first.get_or_insert_with(|| e.to_string());
            }
        }));
        Ok(GpuContext {
            adapter,
            device,
            queue,
            description,
            timestamps,
            uncaptured,
        })
    }

    /// Run `f` (which records and submits GPU work) inside validation, out-of-memory and
    /// internal error scopes, so that a wgpu error becomes a [`GpuError::Validation`] naming `pass` instead of
    /// a panic from the default handler.
    pub fn scoped<T>(&self, pass: &str, f: impl FnOnce() -> T) -> Result<T> {
        // An earlier error outside any scope is the cause of whatever this one would catch.
        self.uncaptured_error()?;
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        let errors = [
            pollster::block_on(validation.pop()),
            pollster::block_on(oom.pop()),
            pollster::block_on(internal.pop()),
        ];
        match errors.into_iter().flatten().next() {
            Some(e) => Err(GpuError::Validation {
                pass: pass.to_string(),
                message: e.to_string(),
            }),
            None => Ok(value),
        }
    }

    /// Block until the queue is idle.
    pub fn wait(&self) -> Result<()> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Validation {
                pass: "poll".into(),
                message: e.to_string(),
            })?;
        self.uncaptured_error()
    }

    /// The first error no scope caught since the last call, if any (see `uncaptured`).
    pub fn uncaptured_error(&self) -> Result<()> {
        let first = self.uncaptured.lock().ok().and_then(|mut e| e.take());
        match first {
            Some(message) => Err(GpuError::Validation {
                pass: "GPU work".into(),
                message,
            }),
            None => Ok(()),
        }
    }

    /// Check up front that `format` can be rendered to, with a message instead of a wgpu
    /// validation error later.
    pub fn require_render_target(&self, format: wgpu::TextureFormat) -> Result<()> {
        let features = self.adapter.get_texture_format_features(format);
        self.require(
            &format!("{format:?} render targets"),
            features
                .allowed_usages
                .contains(wgpu::TextureUsages::RENDER_ATTACHMENT),
        )
    }

    /// Check a device limit up front, with a message instead of a wgpu panic later.
    pub fn require(&self, what: &str, ok: bool) -> Result<()> {
        if ok {
            Ok(())
        } else {
            Err(GpuError::Unsupported {
                adapter: self.description.to_string(),
                what: what.to_string(),
            })
        }
    }
}
