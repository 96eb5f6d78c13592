//! GPU context: headless adapter selection, feature detection and
//! validation-error capture.
//!
//! Every GPU error is a failure: the context installs an uncaptured-error
//! handler that records errors, and [`GpuContext::check`] turns any recorded
//! error (or a lost device) into [`Error::Gpu`]. Passes call it after
//! submitting their work.

pub mod objects;
pub mod readback;
pub mod require;
pub mod timestamps;
pub mod vertex;

use crate::{Error, Result};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Which graphics API to run on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BackendChoice {
    /// `WGPU_BACKEND` if set, else Vulkan, falling back to GL.
    #[default]
    Auto,
    Vulkan,
    Gl,
}

impl std::str::FromStr for BackendChoice {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "auto" => Ok(BackendChoice::Auto),
            "vulkan" | "vk" => Ok(BackendChoice::Vulkan),
            "gl" | "gles" | "opengl" => Ok(BackendChoice::Gl),
            _ => Err(Error::param(
                "backend",
                format!("'{s}' is not one of vulkan, gl, auto"),
            )),
        }
    }
}

/// Optional features a technique may use; detected once at start.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct GpuFeatures {
    /// R32Float / RG32Float textures can be linearly filtered.
    pub float32_filterable: bool,
    /// 16-bit normalised formats (RGBA16Unorm) render and filter
    /// (TEXTURE_FORMAT_16BIT_NORM).
    pub unorm16: bool,
    /// Timestamp queries inside and between passes.
    pub timestamp_query: bool,
    /// Timestamp writes inside encoders (not only at pass boundaries).
    pub timestamp_query_inside_encoders: bool,
    /// Anisotropic filtering and BC compression are not needed here; this is
    /// whether the adapter is a CPU rasteriser (lavapipe, llvmpipe).
    pub software: bool,
}

/// Whether RGBA16Unorm can be drawn into and filtered on `adapter` with
/// the device features `enabled`: wgpu guarantees it neither, the adapter
/// may allow both.
fn unorm16_renders_and_filters(adapter: &wgpu::Adapter, enabled: wgpu::Features) -> bool {
    let needed = wgpu::Features::TEXTURE_FORMAT_16BIT_NORM
        | wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES;
    let f = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba16Unorm);
    enabled.contains(needed)
        && f.allowed_usages
            .contains(wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING)
        && f.flags
            .contains(wgpu::TextureFormatFeatureFlags::FILTERABLE)
}

/// A short description of the adapter for reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AdapterSummary {
    pub name: String,
    pub backend: String,
    pub device_type: String,
    pub driver: String,
    pub driver_info: String,
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}, {})", self.name, self.backend, self.driver)
    }
}

/// The device, queue and what they can do.
pub struct GpuContext {
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub features: GpuFeatures,
    pub summary: AdapterSummary,
    errors: Arc<Mutex<Vec<String>>>,
    /// Set by the device-lost callback, for any reason.
    lost: Arc<AtomicBool>,
}

/// "Vulkan" or "GL" for the one-backend sets the fallback order tries.
fn backend_name(backends: wgpu::Backends) -> String {
    match backends {
        wgpu::Backends::VULKAN => "Vulkan".into(),
        wgpu::Backends::GL => "GL".into(),
        other => format!("{other:?}"),
    }
}

const INSTALL_HINT: &str =
    "install a Vulkan or GL driver (on Debian: apt-get install mesa-vulkan-drivers)";

impl GpuContext {
    /// Finds an adapter headlessly and opens a device with validation.
    pub fn new(choice: BackendChoice) -> Result<Self> {
        pollster::block_on(Self::new_async(choice))
    }

    async fn new_async(choice: BackendChoice) -> Result<Self> {
        let order: Vec<wgpu::Backends> = match choice {
            BackendChoice::Vulkan => vec![wgpu::Backends::VULKAN],
            BackendChoice::Gl => vec![wgpu::Backends::GL],
            BackendChoice::Auto => match wgpu::Backends::from_env() {
                Some(b) => vec![b],
                None => vec![wgpu::Backends::VULKAN, wgpu::Backends::GL],
            },
        };
        let mut failed: Vec<(wgpu::Backends, String)> = Vec::new();
        for backends in order {
            match Self::open(backends).await {
                Ok(ctx) => {
                    // A fallback draws, and times, unlike the backend tried
                    // first: say so once (why, at debug level).
                    if let Some((first, _)) = failed.first() {
                        for (_, e) in &failed {
                            log::debug!("{e}");
                        }
                        let first = backend_name(*first);
                        log::warn!("no {first} adapter; drawing on {} instead", ctx.summary);
                    }
                    return Ok(ctx);
                }
                Err(e) => failed.push((backends, e)),
            }
        }
        let why = failed
            .pop()
            .map_or_else(|| "no backend tried".into(), |(_, e)| e);
        Err(Error::NoAdapter(format!("{why}; {INSTALL_HINT}")))
    }

    async fn open(backends: wgpu::Backends) -> std::result::Result<Self, String> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        desc.flags = wgpu::InstanceFlags::VALIDATION.with_env();
        let instance = wgpu::Instance::new(desc);
        Self::open_with(&instance, None, backends).await
    }

    /// Opens a device on `instance` that can present to `surface` (a
    /// window's), with the features and error capture of
    /// [`GpuContext::new`].
    pub fn for_surface(instance: &wgpu::Instance, surface: &wgpu::Surface<'_>) -> Result<Self> {
        pollster::block_on(Self::open_with(
            instance,
            Some(surface),
            wgpu::Backends::all(),
        ))
        .map_err(|e| Error::NoAdapter(format!("{e}; {INSTALL_HINT}")))
    }

    async fn open_with(
        instance: &wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
        backends: wgpu::Backends,
    ) -> std::result::Result<Self, String> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: surface,
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| format!("{backends:?}: {e}"))?;
        let available = adapter.features();
        let wanted = wgpu::Features::FLOAT32_FILTERABLE
            | wgpu::Features::TEXTURE_FORMAT_16BIT_NORM
            | wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES
            | wgpu::Features::TIMESTAMP_QUERY
            | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS;
        let required_features = available & wanted;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("texmap device"),
                required_features,
                required_limits: adapter.limits(),
                ..Default::default()
            })
            .await
            .map_err(|e| format!("{backends:?}: {e}"))?;
        Ok(Self::adopt(adapter, device, queue))
    }

    /// Wraps a device the caller opened (a window's, say), detecting its
    /// features and capturing its validation errors as [`GpuContext::new`]
    /// does. This replaces the device's uncaptured-error handler.
    pub fn adopt(adapter: wgpu::Adapter, device: wgpu::Device, queue: wgpu::Queue) -> Self {
        let info = adapter.get_info();
        let enabled = device.features();
        let features = GpuFeatures {
            float32_filterable: enabled.contains(wgpu::Features::FLOAT32_FILTERABLE),
            unorm16: unorm16_renders_and_filters(&adapter, enabled),
            timestamp_query: enabled.contains(wgpu::Features::TIMESTAMP_QUERY),
            timestamp_query_inside_encoders: enabled
                .contains(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS),
            software: info.device_type == wgpu::DeviceType::Cpu
                || info.name.contains("llvmpipe")
                || info.name.contains("lavapipe"),
        };
        let summary = AdapterSummary {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend).to_lowercase(),
            device_type: format!("{:?}", info.device_type),
            driver: info.driver.clone(),
            driver_info: info.driver_info.clone(),
        };
        let errors: Arc<Mutex<Vec<String>>> = Arc::default();
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            sink.lock().unwrap().push(one_line(&e.to_string()));
        }));
        let sink = errors.clone();
        let lost = Arc::new(AtomicBool::new(false));
        let flag = lost.clone();
        device.set_device_lost_callback(move |reason, msg| {
            flag.store(true, Ordering::Release);
            if reason != wgpu::DeviceLostReason::Destroyed {
                sink.lock()
                    .unwrap()
                    .push(format!("device lost ({reason:?}): {}", one_line(&msg)));
            }
        });
        GpuContext {
            adapter,
            device,
            queue,
            features,
            summary,
            errors,
            lost,
        }
    }

    /// Whether the device is lost (a driver reset, a removed GPU, or
    /// `device.destroy()`): nothing made with it works again, and a frame
    /// loop opens a new one.
    pub fn is_lost(&self) -> bool {
        self.lost.load(Ordering::Acquire)
    }

    /// Waits for submitted work and fails on any GPU error recorded since the
    /// last check.
    pub fn check(&self) -> Result<()> {
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
        self.take_errors()
    }

    /// Fails on any GPU error recorded since the last check, without waiting
    /// for the GPU: a frame loop calls this each frame, and sees errors of
    /// work that has finished by then.
    pub fn take_errors(&self) -> Result<()> {
        let mut errs = self.errors.lock().unwrap_or_else(|e| e.into_inner());
        if errs.is_empty() {
            return Ok(());
        }
        let first = errs[0].clone();
        let n = errs.len();
        errs.clear();
        Err(Error::Gpu(if n > 1 {
            format!("{first} (and {} more)", n - 1)
        } else {
            first
        }))
    }
    pub fn limits(&self) -> wgpu::Limits {
        self.device.limits()
    }

    /// Largest 2D texture side the device accepts.
    pub fn max_texture_dim(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Checks a render target size against the device's limits.
    pub fn check_target_size(&self, width: u32, height: u32) -> Result<()> {
        let max = self.max_texture_dim();
        if width == 0 || height == 0 {
            return Err(Error::param("size", "width and height must be at least 1"));
        }
        if width > max || height > max {
            return Err(Error::param(
                "size",
                format!("{width}x{height} exceeds the device's maximum texture size {max}"),
            ));
        }
        Ok(())
    }
}

/// Collapses a multi-line wgpu error into one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
