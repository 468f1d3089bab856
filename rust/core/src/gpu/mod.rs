//! The GPU path of the pore-pressure solver: the fluid update of `fluid::FluidState` as three WGSL
//! compute stages through wgpu (shaders/), while the DEM stays on the CPU (architecture.md).
//!
//! One update uploads the positions (and, when they changed, the kernel neighbour lists the CPU
//! builds: rebuilt only after a drift of half the skin, they are uploaded rarely), runs the stages
//! `sites` (mean velocities), `fields` (free-surface flags, corrected strain rate, Laplacian,
//! pressure update with the clamp and the boundary values) and `gradient` (coupling force), each one
//! thread per particle gathering over its neighbours in the CPU's order, and reads back the
//! pressures, flags, strain rates and forces. Everything is f64, so the GPU gives the CPU's numbers
//! but for the device's rounding (tests/gpu_parity.rs); an adapter without f64 in shaders is not
//! used (physics.md section 2 allows f32 on differences; that variant is not written yet).

pub mod buffers;
pub mod device;

use std::sync::Arc;
use std::time::{Duration, Instant};

use buffers::{Buffers, Params, READBACK_PER_PARTICLE};
use device::Context;

use crate::error::Error;
use crate::fluid::boundary::BoundaryRule;
use crate::fluid::kernel::Wendland;
use crate::fluid::pressure::Diffusion;
use crate::fluid::{FluidState, CAVITATION_PRESSURE};
use crate::state::THICKNESS;

/// Threads per workgroup (WGSL `WORKGROUP`) and the most workgroups along one dispatch dimension.
const WORKGROUP: u32 = 64;
const MAX_GROUPS: u32 = 65_535;

/// Wall-clock time spent in the GPU updates, by phase.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    pub updates: u64,
    /// Host to device: positions, parameters, neighbour lists when rebuilt.
    pub upload: Duration,
    /// The three stages.
    pub compute: Duration,
    /// Device to host: pressures, flags, strain rates, forces.
    pub download: Duration,
}

/// What one update reads back, kept between updates and swapped into the fluid's arrays only
/// once the whole update is known to have succeeded.
#[derive(Debug, Default)]
struct Outputs {
    pressure: Vec<f64>,
    strain_rate: Vec<f64>,
    force: Vec<[f64; 2]>,
    boundary: Vec<bool>,
}

/// The device buffers of one fluid and what has been uploaded to them.
pub struct GpuFluid {
    ctx: Arc<Context>,
    buffers: Option<Buffers>,
    /// Smallest capacity to allocate (particles, neighbour entries).
    capacity: (usize, usize),
    /// The `KernelPairs` generation the device holds.
    uploaded_pairs: Option<u64>,
    /// The host's pressures, volumes and last positions must be uploaded before the next update.
    stale: bool,
    outputs: Outputs,
    /// Fail the next update as a lost device would (`inject_fault`).
    injected: bool,
    pub timings: Timings,
}

fn device_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Device { message: format!("{what}: {e}") }
}

impl GpuFluid {
    /// A GPU fluid on the process's device; Err names why there is none.
    pub fn new() -> Result<Self, Error> {
        Self::with_capacity(0, 0)
    }

    /// As `new`, with buffers for at least `particles` particles and `neighbours` neighbour-list
    /// entries (they grow past these when needed).
    pub fn with_capacity(particles: usize, neighbours: usize) -> Result<Self, Error> {
        let ctx = device::context().map_err(|e| Error::invalid("backend", format!("\"gpu\" is not available: {e}")))?;
        Ok(GpuFluid {
            ctx,
            buffers: None,
            capacity: (particles, neighbours),
            uploaded_pairs: None,
            stale: true,
            outputs: Outputs::default(),
            injected: false,
            timings: Timings::default(),
        })
    }

    /// The adapter in use, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)".
    pub fn description(&self) -> &str {
        &self.ctx.description
    }

    /// Particles and neighbour entries the device buffers hold now.
    pub fn capacity(&self) -> (usize, usize) {
        self.buffers.as_ref().map_or((0, 0), |b| (b.particles, b.neighbours))
    }

    /// The host changed the pressures: upload them before the next update.
    pub fn invalidate(&mut self) {
        self.stale = true;
    }

    /// Makes the next update fail as a lost device would: for tests of the fallback to the CPU.
    pub fn inject_fault(&mut self) {
        self.injected = true;
    }

    /// The GPU stages of `FluidState::update` for the particles at `x` (m) with radii `radius` (m),
    /// `elapsed` s after the last update; the kernel pairs are already up to date. The outputs land
    /// in `s`'s pressure, boundary, strain-rate and force arrays, and only if nothing went wrong:
    /// an out-of-memory, a validation or internal error, a lost device or a panic in wgpu leaves
    /// `s` as it was and returns Err, so the caller can do the update on the CPU instead.
    pub(crate) fn update(&mut self, s: &mut FluidState, x: &[[f64; 2]], radius: &[f64], elapsed: f64) -> Result<(), Error> {
        if std::mem::take(&mut self.injected) {
            return Err(Error::Device { message: "injected fault (a test of the fallback)".into() });
        }
        self.ctx.healthy()?;
        let ctx = self.ctx.clone();
        let filters = [wgpu::ErrorFilter::OutOfMemory, wgpu::ErrorFilter::Validation, wgpu::ErrorFilter::Internal];
        let scopes = filters.map(|f| ctx.device.push_error_scope(f));
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.run(s, x, radius, elapsed)));
        let mut faults: Vec<String> = scopes.into_iter().rev().filter_map(|g| pollster::block_on(g.pop())).map(|e| e.to_string()).collect();
        match run {
            Ok(Ok(())) => {}
            Ok(Err(e)) => faults.push(e.to_string()),
            Err(_) => faults.push("wgpu panicked".into()),
        }
        if !faults.is_empty() {
            // Nothing on the device can be trusted now: a retry would start from fresh buffers.
            (self.buffers, self.stale) = (None, true);
            return Err(Error::Device { message: faults.join("; ") });
        }
        let o = &mut self.outputs;
        std::mem::swap(&mut s.pressure, &mut o.pressure);
        std::mem::swap(&mut s.strain_rate, &mut o.strain_rate);
        std::mem::swap(&mut s.force, &mut o.force);
        std::mem::swap(&mut s.boundary, &mut o.boundary);
        Ok(())
    }

    /// `update` proper, reading the results back into `self.outputs`.
    fn run(&mut self, s: &FluidState, x: &[[f64; 2]], radius: &[f64], elapsed: f64) -> Result<(), Error> {
        let n = x.len();
        let clock = Instant::now();
        let (start, list) = s.pairs.lists();
        if !self.buffers.as_ref().is_some_and(|b| b.fits(n, list.len())) {
            // A quarter of headroom, so that a list growing by a few entries does not reallocate
            // at every rebuild.
            let particles = (n + n / 4).max(self.capacity.0);
            let neighbours = (list.len() + list.len() / 4).max(self.capacity.1);
            self.check_limits(particles, neighbours)?;
            self.buffers = Some(Buffers::new(&self.ctx.device, &self.ctx.pipelines, particles, neighbours));
            (self.stale, self.uploaded_pairs) = (true, None);
        }
        let (b, queue) = (self.buffers.as_ref().expect("allocated above"), &self.ctx.queue);
        if self.stale {
            let area: Vec<f64> = radius.iter().map(|r| std::f64::consts::PI * r * r * THICKNESS).collect();
            queue.write_buffer(&b.last, 0, bytemuck::cast_slice(&s.last_position));
            queue.write_buffer(&b.pressure, 0, bytemuck::cast_slice(&s.pressure));
            queue.write_buffer(&b.volume, 0, bytemuck::cast_slice(&s.volume));
            queue.write_buffer(&b.area, 0, bytemuck::cast_slice(&area));
            self.stale = false;
        }
        if self.uploaded_pairs != Some(s.pairs.generation()) {
            queue.write_buffer(&b.start, 0, bytemuck::cast_slice(start));
            queue.write_buffer(&b.list, 0, bytemuck::cast_slice(list));
            self.uploaded_pairs = Some(s.pairs.generation());
        }
        queue.write_buffer(&b.position, 0, bytemuck::cast_slice(x));
        queue.write_buffer(&b.params, 0, bytemuck::bytes_of(&params(s, n, elapsed)));
        queue.submit([]);
        self.wait()?;
        let uploaded = Instant::now();

        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            let groups = (n as u32).div_ceil(WORKGROUP);
            let (gx, gy) = if groups <= MAX_GROUPS { (groups, 1) } else { (MAX_GROUPS, groups.div_ceil(MAX_GROUPS)) };
            for (pipeline, group) in self.ctx.pipelines.iter().zip(&b.bind_groups) {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, group, &[]);
                pass.dispatch_workgroups(gx, gy, 1);
            }
        }
        queue.submit([encoder.finish()]);
        self.wait()?;
        let computed = Instant::now();

        self.read_back(n)?;
        let t = &mut self.timings;
        t.updates += 1;
        t.upload += uploaded - clock;
        t.compute += computed - uploaded;
        t.download += computed.elapsed();
        Ok(())
    }

    /// Refuses, before allocating, a system larger than the adapter can bind or dispatch.
    fn check_limits(&self, particles: usize, neighbours: usize) -> Result<(), Error> {
        let limits = &self.ctx.limits;
        let largest = (std::mem::size_of::<buffers::Site>() * particles).max(4 * neighbours) as u64;
        let groups = (particles as u64).div_ceil(WORKGROUP as u64);
        if largest > limits.max_storage_buffer_binding_size as u64 || largest > limits.max_buffer_size {
            return Err(Error::Device {
                message: format!(
                    "{particles} particles with {neighbours} kernel neighbours need a {largest}-byte buffer; {} binds at most {} bytes",
                    self.ctx.description, limits.max_storage_buffer_binding_size
                ),
            });
        }
        if groups > MAX_GROUPS as u64 * limits.max_compute_workgroups_per_dimension as u64 {
            return Err(Error::Device { message: format!("{particles} particles exceed what one dispatch covers") });
        }
        Ok(())
    }

    fn wait(&self) -> Result<(), Error> {
        self.ctx.device.poll(wgpu::PollType::wait_indefinitely()).map(|_| ()).map_err(|e| device_error("waiting for the GPU", e))
    }

    /// Copies the outputs into one staging buffer and from it into `self.outputs`.
    fn read_back(&mut self, n: usize) -> Result<(), Error> {
        let b = self.buffers.as_ref().expect("allocated before any update");
        let n8 = 8 * n as u64;
        let sections: [(&wgpu::Buffer, u64, u64); 4] =
            [(&b.pressure, 0, n8), (&b.strain_rate, n8, n8), (&b.force, 2 * n8, 2 * n8), (&b.boundary, 4 * n8, 4 * n as u64)];
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        for (source, offset, size) in sections {
            encoder.copy_buffer_to_buffer(source, 0, &b.staging, offset, size);
        }
        self.ctx.queue.submit([encoder.finish()]);
        let total = READBACK_PER_PARTICLE * n as u64;
        let slice = b.staging.slice(0..total);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.wait()?;
        rx.recv().map_err(|e| device_error("reading back", e))?.map_err(|e| device_error("reading back", e))?;
        {
            let data = slice.get_mapped_range().map_err(|e| device_error("reading back", e))?;
            let part = |k: usize| &data[sections[k].1 as usize..(sections[k].1 + sections[k].2) as usize];
            let o = &mut self.outputs;
            o.pressure.resize(n, 0.0);
            o.strain_rate.resize(n, 0.0);
            o.force.resize(n, [0.0; 2]);
            o.boundary.resize(n, false);
            bytemuck::cast_slice_mut(&mut o.pressure).copy_from_slice(part(0));
            bytemuck::cast_slice_mut(&mut o.strain_rate).copy_from_slice(part(1));
            bytemuck::cast_slice_mut(&mut o.force).copy_from_slice(part(2));
            let flags: &[u8] = part(3);
            o.boundary.iter_mut().zip(flags.chunks_exact(4)).for_each(|(b, f)| *b = u32::from_ne_bytes([f[0], f[1], f[2], f[3]]) == 1);
        }
        b.staging.unmap();
        Ok(())
    }
}

/// The parameter block of one update of `s` with `n` particles, `elapsed` s after the last; every
/// derived constant is worked out as the CPU path works it out.
fn params(s: &FluidState, n: usize, elapsed: f64) -> Params {
    let f = s.fluid;
    let h = f.smoothing_length;
    let kernel = Wendland::new(h);
    let (rule, threshold) = match f.boundary {
        BoundaryRule::Divergence { threshold } => (0, threshold),
        BoundaryRule::NeighbourCount { fraction } => (1, fraction * s.typical_neighbours),
    };
    Params {
        n: n as u32,
        rule,
        diffusion: match f.diffusion {
            Diffusion::Consistent => 0,
            Diffusion::Paper => 1,
        },
        cavitation: f.cavitation as u32,
        boundary_force: f.boundary_force as u32,
        moving: (elapsed > 0.0) as u32,
        inv_h: kernel.inv_h,
        gradient_scale: kernel.gradient_scale,
        support2: 4.0 * h * h,
        soft: 0.01 * h * h,
        elapsed,
        diffusivity: f.diffusivity(),
        source: f.biot_coefficient * f.biot_modulus,
        floor: CAVITATION_PRESSURE,
        ambient: s.ambient,
        threshold,
    }
}

impl std::fmt::Debug for GpuFluid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuFluid").field("adapter", &self.ctx.description).field("capacity", &self.capacity()).finish()
    }
}
