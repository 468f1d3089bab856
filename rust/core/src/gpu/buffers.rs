//! The device buffers of the fluid passes, the `#[repr(C)]` structs mirrored in
//! shaders/common.wgsl, and the bind groups of the four stages. Buffers are sized for a capacity
//! of particles and of neighbour-list entries; `fits` tells the owner when a larger system needs
//! them made again (never a silent truncation).

use bytemuck::{Pod, Zeroable};

use crate::fluid::pressure::Site;

/// The uniform parameter block (WGSL `Params`): six u32 then eleven f64, 112 bytes, no padding.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
pub struct Params {
    pub n: u32,
    pub rule: u32,
    pub diffusion: u32,
    pub cavitation: u32,
    pub boundary_force: u32,
    pub moving: u32,
    pub inv_h: f64,
    pub gradient_scale: f64,
    pub support2: f64,
    pub soft: f64,
    pub elapsed: f64,
    pub step: f64,
    pub diffusivity: f64,
    pub source: f64,
    pub floor: f64,
    pub ambient: f64,
    pub threshold: f64,
}

// WGSL's `Site` is the CPU's, 48 bytes: vec2<f64> aligns to 16, and x, v, p, volume fill it.
const _: () = assert!(std::mem::size_of::<Site>() == 48);

/// Bytes of the outputs read back per particle: pressure and strain rate (f64), force (2 f64),
/// boundary flag (u32).
pub const READBACK_PER_PARTICLE: u64 = 8 + 8 + 16 + 4;

pub struct Buffers {
    /// Particles and neighbour-list entries the buffers hold.
    pub particles: usize,
    pub neighbours: usize,
    pub params: wgpu::Buffer,
    pub position: wgpu::Buffer,
    pub last: wgpu::Buffer,
    pub pressure: wgpu::Buffer,
    /// The pressures of an explicit step after the first, which alternates with `pressure`.
    pub next: wgpu::Buffer,
    pub volume: wgpu::Buffer,
    pub area: wgpu::Buffer,
    pub sites: wgpu::Buffer,
    pub start: wgpu::Buffer,
    pub list: wgpu::Buffer,
    pub boundary: wgpu::Buffer,
    /// The grains of cracks open to the sea (u32 1, else 0; `fluid::cracks`), uploaded as they grow.
    pub drained: wgpu::Buffer,
    pub strain_rate: wgpu::Buffer,
    pub force: wgpu::Buffer,
    pub staging: wgpu::Buffer,
    /// Of the stages sites, fields and gradient.
    pub sites_group: wgpu::BindGroup,
    pub fields_group: wgpu::BindGroup,
    pub gradient_group: wgpu::BindGroup,
    /// Of the diffuse stage: from `pressure` to `next`, and back.
    pub diffuse_groups: [wgpu::BindGroup; 2],
}

fn buffer(device: &wgpu::Device, label: &str, bytes: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    // Bindings may not be empty: at least one 16-byte element.
    device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: bytes.max(16), usage, mapped_at_creation: false })
}

/// A bind group of `pipeline` with `buffers` at bindings 0, 1, ...
fn bind(device: &wgpu::Device, pipeline: &wgpu::ComputePipeline, buffers: &[&wgpu::Buffer]) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> =
        buffers.iter().enumerate().map(|(k, buf)| wgpu::BindGroupEntry { binding: k as u32, resource: buf.as_entire_binding() }).collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout: &pipeline.get_bind_group_layout(0), entries: &entries })
}

impl Buffers {
    /// Buffers for `particles` particles and `neighbours` list entries, bound to `pipelines` (those
    /// of `device::STAGES`, in its order).
    pub fn new(device: &wgpu::Device, pipelines: &[wgpu::ComputePipeline], particles: usize, neighbours: usize) -> Self {
        use wgpu::BufferUsages as U;
        let (n, m) = (particles as u64, neighbours as u64);
        let storage = U::STORAGE | U::COPY_DST | U::COPY_SRC;
        let params = buffer(device, "params", std::mem::size_of::<Params>() as u64, U::UNIFORM | U::COPY_DST);
        let position = buffer(device, "position", 16 * n, storage);
        let last = buffer(device, "last", 16 * n, storage);
        let pressure = buffer(device, "pressure", 8 * n, storage);
        let next = buffer(device, "next", 8 * n, storage);
        let volume = buffer(device, "volume", 8 * n, storage);
        let area = buffer(device, "area", 8 * n, storage);
        let sites = buffer(device, "sites", std::mem::size_of::<Site>() as u64 * n, U::STORAGE);
        let start = buffer(device, "start", 4 * (n + 1), storage);
        let list = buffer(device, "neighbours", 4 * m, storage);
        let boundary = buffer(device, "boundary", 4 * n, storage);
        let drained = buffer(device, "drained", 4 * n, storage);
        let strain_rate = buffer(device, "strain_rate", 8 * n, storage);
        let force = buffer(device, "force", 16 * n, storage);
        let staging = buffer(device, "staging", READBACK_PER_PARTICLE * n, U::MAP_READ | U::COPY_DST);
        let [sites_stage, fields_stage, diffuse_stage, gradient_stage] = pipelines else {
            panic!("the four fluid stages, got {} pipelines", pipelines.len())
        };
        let diffuse = |from: &wgpu::Buffer, to: &wgpu::Buffer| {
            bind(device, diffuse_stage, &[&params, &sites, &start, &list, &boundary, &strain_rate, from, to])
        };
        Buffers {
            sites_group: bind(device, sites_stage, &[&params, &position, &last, &pressure, &volume, &sites]),
            fields_group: bind(device, fields_stage, &[&params, &sites, &start, &list, &pressure, &boundary, &strain_rate, &drained]),
            gradient_group: bind(device, gradient_stage, &[&params, &sites, &start, &list, &pressure, &boundary, &area, &force]),
            diffuse_groups: [diffuse(&pressure, &next), diffuse(&next, &pressure)],
            particles,
            neighbours,
            params,
            position,
            last,
            pressure,
            next,
            volume,
            area,
            sites,
            start,
            list,
            boundary,
            drained,
            strain_rate,
            force,
            staging,
        }
    }

    /// Whether `particles` particles with `neighbours` list entries fit.
    pub fn fits(&self, particles: usize, neighbours: usize) -> bool {
        particles <= self.particles && neighbours <= self.neighbours
    }
}
