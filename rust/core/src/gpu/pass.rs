//! One GPU update, mechanically: buffers sized (and regrown) for the system, uploads, the four
//! stages dispatched (the third once per explicit step after the first), and the readback through one staging buffer.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use super::buffers::{Buffers, Params, READBACK_PER_PARTICLE};
use super::{GpuFluid, Readback};
use crate::error::Error;
use crate::fluid::boundary::BoundaryRule;
use crate::fluid::kernel::Wendland;
use crate::fluid::pressure::{Diffusion, Site, LAPLACIAN_SOFTENING};
use crate::fluid::{FluidState, CAVITATION_PRESSURE};
use crate::state::THICKNESS;

/// Threads per workgroup (WGSL `WORKGROUP`) and the most workgroups along one dispatch dimension.
const WORKGROUP: u32 = 64;
const MAX_GROUPS: u32 = 65_535;

fn device_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Device { message: format!("{what}: {e}") }
}

/// Byte ranges of the outputs in the staging buffer for `n` particles, in the order pressure,
/// strain rate, force, boundary flags: (offset, size).
fn sections(n: usize) -> [(u64, u64); 4] {
    let n8 = 8 * n as u64;
    [(0, n8), (n8, n8), (2 * n8, 2 * n8), (4 * n8, 4 * n as u64)]
}

impl GpuFluid {
    /// Sizes the buffers, uploads what changed and submits the stages and the copies into the
    /// staging buffer, whose mapping `receive` waits for.
    pub(super) fn enqueue(&mut self, s: &FluidState, x: &[[f64; 2]], radius: &[f64], elapsed: f64) -> Result<(), Error> {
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
            (self.stale, self.uploaded_pairs, self.uploaded_drained) = (true, None, None);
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
        let (generation, fresh) = (s.cracks.generation(), s.cracks.fresh());
        match self.uploaded_drained {
            Some(g) if g == generation => {}
            // One soak on from what the device holds: only its grains, unless they are many.
            Some(g) if g + 1 == generation && fresh.len() < n / 16 => {
                for &i in fresh {
                    queue.write_buffer(&b.drained, 4 * i as u64, bytemuck::bytes_of(&1u32));
                }
            }
            _ => {
                let drained: Vec<u32> = (0..n).map(|i| s.cracks.drained(i) as u32).collect();
                queue.write_buffer(&b.drained, 0, bytemuck::cast_slice(&drained));
            }
        }
        self.uploaded_drained = Some(generation);
        queue.write_buffer(&b.position, 0, bytemuck::cast_slice(x));
        queue.write_buffer(&b.params, 0, bytemuck::bytes_of(&params(s, n, elapsed)));
        if self.profile {
            queue.submit([]);
            self.wait()?;
        }
        let uploaded = Instant::now();

        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        let groups = (n as u32).div_ceil(WORKGROUP);
        let (gx, gy) = if groups <= MAX_GROUPS { (groups, 1) } else { (MAX_GROUPS, groups.div_ceil(MAX_GROUPS)) };
        let [sites, fields, diffuse, gradient] = &self.ctx.pipelines[..] else { unreachable!("device::STAGES has four") };
        let dispatch = |encoder: &mut wgpu::CommandEncoder, stages: &[(&wgpu::ComputePipeline, &wgpu::BindGroup)]| {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            for (pipeline, group) in stages {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, *group, &[]);
                pass.dispatch_workgroups(gx, gy, 1);
            }
        };
        // The explicit steps after the first go from `pressure` to `next` and back; an odd number
        // leaves the last in `next`, copied back for the gradient and the readback.
        let (_, steps) = s.advance(elapsed);
        let mut stages = vec![(sites, &b.sites_group), (fields, &b.fields_group)];
        stages.extend((0..steps).map(|k| (diffuse, &b.diffuse_groups[k as usize % 2])));
        dispatch(&mut encoder, &stages);
        if steps % 2 == 1 {
            encoder.copy_buffer_to_buffer(&b.next, 0, &b.pressure, 0, 8 * n as u64);
        }
        dispatch(&mut encoder, &[(gradient, &b.gradient_group)]);
        let copies = |encoder: &mut wgpu::CommandEncoder| {
            let sources = [&b.pressure, &b.strain_rate, &b.force, &b.boundary];
            for (source, (offset, size)) in sources.into_iter().zip(sections(n)) {
                encoder.copy_buffer_to_buffer(source, 0, &b.staging, offset, size);
            }
        };
        if self.profile {
            queue.submit([encoder.finish()]);
            self.wait()?;
            self.timings.compute += uploaded.elapsed();
            encoder = self.ctx.device.create_command_encoder(&Default::default());
        }
        copies(&mut encoder);
        queue.submit([encoder.finish()]);
        let outcome = Arc::new(Mutex::new(None));
        let landing = outcome.clone();
        b.staging.slice(0..READBACK_PER_PARTICLE * n as u64).map_async(wgpu::MapMode::Read, move |r| {
            if let Ok(mut slot) = landing.lock() {
                *slot = Some(r);
            }
        });
        self.in_flight = Some((outcome, n));
        self.timings.upload += uploaded - clock;
        Ok(())
    }

    /// Waits for the submitted update and copies its outputs into `self.outputs`.
    pub(super) fn receive(&mut self) -> Result<(), Error> {
        let (outcome, n) = self.in_flight.take().ok_or_else(|| device_error("reading back", "no update was submitted"))?;
        let clock = Instant::now();
        self.landed(&outcome)?.map_err(|e| device_error("reading back", e))?;
        let mapped = Instant::now();
        let b = self.buffers.as_ref().expect("allocated before any update");
        let slice = b.staging.slice(0..READBACK_PER_PARTICLE * n as u64);
        {
            let data = slice.get_mapped_range().map_err(|e| device_error("reading back", e))?;
            let part = |k: usize| {
                let (offset, size) = sections(n)[k];
                &data[offset as usize..(offset + size) as usize]
            };
            let o = &mut self.outputs;
            o.pressure.resize(n, 0.0);
            o.strain_rate.resize(n, 0.0);
            o.force.resize(n, [0.0; 2]);
            o.boundary.resize(n, false);
            bytemuck::cast_slice_mut(&mut o.pressure).copy_from_slice(part(0));
            bytemuck::cast_slice_mut(&mut o.strain_rate).copy_from_slice(part(1));
            bytemuck::cast_slice_mut(&mut o.force).copy_from_slice(part(2));
            let flags = part(3).chunks_exact(4).map(|f| u32::from_ne_bytes([f[0], f[1], f[2], f[3]]) == 1);
            o.boundary.iter_mut().zip(flags).for_each(|(b, f)| *b = f);
        }
        b.staging.unmap();
        let t = &mut self.timings;
        t.updates += 1;
        // Profiled, the stages were timed at submission and this wait was the copies' alone.
        if self.profile {
            t.download += clock.elapsed();
        } else {
            t.compute += mapped - clock;
            t.download += mapped.elapsed();
        }
        Ok(())
    }

    /// The outcome of the mapping `outcome` watches, once the device has finished. The callback that
    /// sets it runs inside whichever thread polls the device next: with simulations on several
    /// threads, another thread's poll may be running it when this one's returns, so this polls
    /// again, for up to a second after the device is done, before it calls the GPU faulty.
    fn landed(&self, outcome: &Readback) -> Result<Result<(), wgpu::BufferAsyncError>, Error> {
        let taken = || outcome.lock().ok().and_then(|mut slot| slot.take());
        // The second starts once the device is done: an update may take longer than that itself.
        self.wait()?;
        let deadline = Instant::now() + std::time::Duration::from_secs(1);
        loop {
            if let Some(result) = taken() {
                return Ok(result);
            }
            if Instant::now() > deadline {
                return Err(Error::Device { message: "the readback's mapping was not reported within 1 s of the GPU finishing".into() });
            }
            std::thread::yield_now();
            self.wait()?;
        }
    }

    /// Refuses, before allocating, a system larger than the adapter can bind or dispatch.
    fn check_limits(&self, particles: usize, neighbours: usize) -> Result<(), Error> {
        let limits = &self.ctx.limits;
        let largest = (std::mem::size_of::<Site>() * particles).max(4 * neighbours) as u64;
        let groups = (particles as u64).div_ceil(WORKGROUP as u64);
        if largest > limits.max_storage_buffer_binding_size || largest > limits.max_buffer_size {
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
}

/// The parameter block of one update of `s` with `n` particles, `elapsed` s after the last; every
/// derived constant is worked out as the CPU path works it out.
fn params(s: &FluidState, n: usize, elapsed: f64) -> Params {
    let (f, (advance, _)) = (s.fluid, s.advance(elapsed));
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
        soft: LAPLACIAN_SOFTENING * h * h,
        elapsed,
        step: advance.dt,
        diffusivity: advance.diffusivity,
        source: advance.source,
        // The floor without cavitation (-inf) is left to the flag: WGSL need not keep infinities.
        floor: CAVITATION_PRESSURE,
        ambient: advance.ambient,
        threshold,
    }
}
