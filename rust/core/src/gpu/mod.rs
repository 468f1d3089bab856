//! The GPU path of the pore-pressure solver: the fluid update of `fluid::FluidState` as four WGSL
//! compute stages through wgpu (shaders/), while the DEM stays on the CPU (architecture.md).
//!
//! One update uploads the positions (and, when they changed, the kernel neighbour lists the CPU
//! builds: rebuilt only after a drift of half the skin, they are uploaded rarely), runs the stages
//! `sites` (mean velocities), `fields` (free-surface flags, corrected strain rate, Laplacian,
//! pressure update with the clamp and the boundary values), `diffuse` (once for each further
//! explicit step of an update that takes several) and `gradient` (coupling force), each one
//! thread per particle gathering over its neighbours in the CPU's order, and reads back the
//! pressures, flags, strain rates and forces. Everything is f64, so the GPU gives the CPU's numbers
//! but for the device's rounding (tests/gpu_parity.rs); an adapter without f64 in shaders is not
//! used (physics.md section 2 allows f32 on differences; that variant is not written yet).
//!
//! An update is `submit`ted at the end of a DEM step and `collect`ed just before the next step
//! sums its loads, so the GPU works while the CPU does that step's neighbour and pair stages; the
//! numbers are those of doing it at once (the force is applied in the next step either way).

pub mod buffers;
pub mod device;
mod pass;

use std::sync::{Arc, Mutex};
use std::time::Duration;

use buffers::Buffers;
use device::Context;

use crate::error::Error;
use crate::fluid::FluidState;

/// Wall-clock time spent in the GPU updates, by phase. With `GpuFluid::profile` each phase is
/// waited for, so these are the phases' own times; without it (the default, overlapped with the
/// DEM) `upload` is the host's time to queue the update, `compute` the time the CPU then waited for
/// the results (what the overlap did not hide), `download` the copy out of the mapped buffer.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    pub updates: u64,
    /// Host to device: positions, parameters, neighbour lists when rebuilt.
    pub upload: Duration,
    /// The stages.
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

/// Where a submitted readback's mapping reports its outcome (set by wgpu's callback).
type Readback = Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>;

/// The device buffers of one fluid and what has been uploaded to them.
pub struct GpuFluid {
    ctx: Arc<Context>,
    buffers: Option<Buffers>,
    /// Smallest capacity to allocate (particles, neighbour entries).
    capacity: (usize, usize),
    /// The `KernelPairs` generation the device holds, and the `CrackNetwork` one.
    uploaded_pairs: Option<u64>,
    uploaded_drained: Option<u64>,
    /// The host's pressures, volumes and last positions must be uploaded before the next update.
    stale: bool,
    outputs: Outputs,
    /// Fail the next update as a lost device would (`inject_fault`).
    injected: bool,
    /// The readback of a submitted update: where its mapping's outcome lands, its particle count.
    in_flight: Option<(Readback, usize)>,
    /// Wait for each phase, to time it (benchmarks); off, the update overlaps the DEM.
    pub profile: bool,
    pub timings: Timings,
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
            uploaded_drained: None,
            stale: true,
            outputs: Outputs::default(),
            injected: false,
            in_flight: None,
            profile: false,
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

    /// Begins the GPU stages of `FluidState::update` for the particles at `x` (m) with radii
    /// `radius` (m), `elapsed` s after the last update; the kernel pairs are already up to date.
    /// `collect` ends it. Err (an out-of-memory, a validation or internal error, a lost device, a
    /// panic in wgpu) leaves `s` as it was, so the caller can do the update on the CPU instead.
    pub(crate) fn submit(&mut self, s: &FluidState, x: &[[f64; 2]], radius: &[f64], elapsed: f64) -> Result<(), Error> {
        if std::mem::take(&mut self.injected) {
            return Err(Error::Device { message: "injected fault (a test of the fallback)".into() });
        }
        self.ctx.healthy()?;
        let ctx = self.ctx.clone();
        self.guarded(&ctx, |g| g.enqueue(s, x, radius, elapsed))
    }

    /// Waits for the submitted update and moves its results into `s`'s pressure, boundary,
    /// strain-rate and force arrays; on Err `s` is as it was.
    pub(crate) fn collect(&mut self, s: &mut FluidState) -> Result<(), Error> {
        let ctx = self.ctx.clone();
        self.guarded(&ctx, |g| g.receive())?;
        let o = &mut self.outputs;
        std::mem::swap(&mut s.pressure, &mut o.pressure);
        std::mem::swap(&mut s.strain_rate, &mut o.strain_rate);
        std::mem::swap(&mut s.force, &mut o.force);
        std::mem::swap(&mut s.boundary, &mut o.boundary);
        Ok(())
    }

    /// `work` with every error wgpu can report captured and a panic in it caught, any of them
    /// returned as Err; then nothing on the device can be trusted and the buffers are dropped (a
    /// later update would start from fresh ones).
    fn guarded(&mut self, ctx: &Context, work: impl FnOnce(&mut Self) -> Result<(), Error>) -> Result<(), Error> {
        let filters = [wgpu::ErrorFilter::OutOfMemory, wgpu::ErrorFilter::Validation, wgpu::ErrorFilter::Internal];
        let scopes = filters.map(|f| ctx.device.push_error_scope(f));
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(self)));
        let mut faults: Vec<String> = scopes.into_iter().rev().filter_map(|g| pollster::block_on(g.pop())).map(|e| e.to_string()).collect();
        match run {
            Ok(Ok(())) => {}
            Ok(Err(e)) => faults.push(e.to_string()),
            Err(_) => faults.push("wgpu panicked".into()),
        }
        if faults.is_empty() {
            return Ok(());
        }
        (self.buffers, self.stale, self.in_flight) = (None, true, None);
        Err(Error::Device { message: faults.join("; ") })
    }
}

impl std::fmt::Debug for GpuFluid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuFluid").field("adapter", &self.ctx.description).field("capacity", &self.capacity()).finish()
    }
}
