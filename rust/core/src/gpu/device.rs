//! The one GPU device of the process and the compiled fluid pipelines. Creating a device takes
//! about half a second (stack.md), so it is made once, on first use, and shared by every
//! simulation; when none can be made the reason is kept and every request gets it.

use std::sync::{Arc, Mutex, OnceLock};

use crate::error::Error;

/// The fluid stages in the order one update runs them, each with its WGSL source (the shared
/// preamble `common.wgsl` is prepended at load).
pub const STAGES: [(&str, &str); 4] = [
    ("sites", include_str!("../../../../shaders/sites.wgsl")),
    ("fields", include_str!("../../../../shaders/fields.wgsl")),
    ("diffuse", include_str!("../../../../shaders/diffuse.wgsl")),
    ("gradient", include_str!("../../../../shaders/gradient.wgsl")),
];

const COMMON: &str = include_str!("../../../../shaders/common.wgsl");

/// The complete WGSL of a stage: the shared preamble followed by the stage.
pub fn source(stage: &str) -> String {
    format!("{COMMON}\n{stage}")
}

/// The adapter, its device and the pipelines of `STAGES`.
pub struct Context {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// "name (backend, device type)", as the run summaries report it.
    pub description: String,
    /// A software device (Mesa's lavapipe): it runs on the CPU cores, slower than the CPU path.
    pub software: bool,
    pub limits: wgpu::Limits,
    pub pipelines: Vec<wgpu::ComputePipeline>,
    /// The first error wgpu reported outside an error scope, or the device's loss: from then on
    /// every GPU update refuses, and the fluids fall back to the CPU.
    fault: Arc<Mutex<Option<String>>>,
}

impl Context {
    /// Err once the device is lost or reported an error nobody captured.
    pub fn healthy(&self) -> Result<(), Error> {
        match self.fault.lock().map(|f| f.clone()) {
            Ok(None) => Ok(()),
            Ok(Some(message)) => Err(Error::Device { message }),
            Err(_) => Err(Error::Device { message: "the GPU's fault record was poisoned by a panic".into() }),
        }
    }
}

/// Records `message` as the context's fault unless one is recorded already.
fn record(fault: &Mutex<Option<String>>, message: String) {
    if let Ok(mut f) = fault.lock() {
        f.get_or_insert(message);
    }
}

static CONTEXT: OnceLock<Result<Arc<Context>, String>> = OnceLock::new();

/// The process's GPU context, or why there is none (no adapter, or none with f64 in shaders).
pub fn context() -> Result<Arc<Context>, String> {
    CONTEXT.get_or_init(|| create().map(Arc::new)).clone()
}

/// The adapter the GPU path would use and whether it is a software device; Err says why there is
/// none.
pub fn adapter() -> Result<(String, bool), String> {
    context().map(|c| (c.description.clone(), c.software))
}

/// Preference among adapters that have f64: a real GPU before a software one.
fn rank(kind: wgpu::DeviceType) -> u8 {
    match kind {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

fn create() -> Result<Context, String> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    // OpenGL has no f64 in shaders: only the modern backends can run these passes.
    desc.backends &= wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12;
    let backends = desc.backends;
    if backends.is_empty() {
        return Err("no GPU backend with f64 in shaders is enabled (WGPU_BACKEND names only others)".into());
    }
    let instance = wgpu::Instance::new(desc);
    let adapters = pollster::block_on(instance.enumerate_adapters(backends));
    if adapters.is_empty() {
        return Err("no GPU adapter found (on Linux without a GPU, Mesa's lavapipe provides one: \
                    apt-get install mesa-vulkan-drivers libvulkan1)"
            .into());
    }
    let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
    let adapter = adapters
        .into_iter()
        .filter(|a| a.features().contains(wgpu::Features::SHADER_F64))
        .min_by_key(|a| rank(a.get_info().device_type))
        .ok_or_else(|| format!("no GPU adapter with f64 in shaders (found {})", names.join(", ")))?;
    let info = adapter.get_info();
    // The adapter's own limits, not WebGPU's defaults (128 MiB per binding, 8 storage buffers).
    let limits = adapter.limits();
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("smsdem"),
        required_features: wgpu::Features::SHADER_F64,
        required_limits: limits.clone(),
        ..Default::default()
    }))
    .map_err(|e| format!("{}: could not open the device: {e}", info.name))?;
    let pipelines = STAGES
        .iter()
        .map(|(name, stage)| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(source(stage).into()),
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(name),
                layout: None,
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            })
        })
        .collect();
    let description = format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type);
    let software = info.device_type == wgpu::DeviceType::Cpu;
    // wgpu's defaults panic on an uncaptured error; here it is kept, and the fluids fall back.
    let fault = Arc::new(Mutex::new(None));
    let (f1, f2) = (fault.clone(), fault.clone());
    device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| record(&f1, e.to_string())));
    device.set_device_lost_callback(move |reason, message| record(&f2, format!("device lost ({reason:?}): {message}")));
    Ok(Context { device, queue, description, software, limits, pipelines, fault })
}
