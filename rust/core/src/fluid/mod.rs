//! The smoothed-particle pore-pressure solver on the DEM particle centres, coupled two-way
//! (physics.md section 2; the paper's Sec. 3.2-3.3). This is the CPU reference path.
//!
//! dp/dt = D lap(p) - alpha_B M d(eps_v)/dt with D = M k / mu, integrated explicitly; boundary
//! particles held at the ambient pressure; pressures clamped at the cavitation limit; the force
//! -grad p pi R^2 t on every particle, free-surface ones included unless
//! `PoreFluid::boundary_force` is false (boundary.rs), acts on the DEM in the next step.

pub mod boundary;
pub mod cracks;
mod inspect;
pub mod kernel;
pub mod lanes;
mod material;
pub mod neighbours;
pub mod pressure;

use rayon::prelude::*;

use crate::error::Error;
use crate::gpu::GpuFluid;
use crate::state::THICKNESS;
use crate::validate;
use boundary::is_boundary;
use cracks::CrackNetwork;
pub use material::PoreFluid;
use neighbours::KernelPairs;
use pressure::{laplacian, laplacian_weight, local_fields, pressure_gradient, Advance, Site, LANES};

/// Gauge pressure at which water cavitates: its vapour pressure at 20 C (2.34 kPa) less the
/// atmospheric 101.325 kPa, Pa.
pub const CAVITATION_PRESSURE: f64 = 2.34e3 - 101.325e3;

/// Fewest kernel neighbours of a typical particle for the operators to mean anything (the paper's
/// packing has about 13 inside its search radius).
pub const MIN_NEIGHBOURS: f64 = 8.0;

/// The largest smoothing length taken, in mean particle radii. The paper's 1.4 mm is 2.2 of its
/// grains'; at 20 each particle averages over some 1,300 neighbours, no longer a local pressure,
/// and the kernel lists grow as h^2. Above it a length is almost surely in mm given as m.
pub const MAX_SMOOTHING_RADII: f64 = 20.0;

/// The most of its stability limit one explicit diffusion step may use, judged on the particles as
/// they are at creation: as the rock is cut its grains come closer and the Laplacian's weights
/// grow, so half of it is kept in reserve.
pub const DIFFUSION_MARGIN: f64 = 0.5;

/// The most diffusion sub-steps one fluid update may take (`FluidState::plan_diffusion`). A rock
/// that needs more spreads a pressure over some ten grains in every DEM step; for a specimen
/// tens of grains across, as in the cutting case, its excess pore pressure is then a small part of
/// what a slower rock builds up, and a dry run is the cheaper model of it.
pub const MAX_SUBSTEPS: u32 = 1000;

/// Particles per parallel task of the CPU passes (a multiple of `LANES`).
const BLOCK: usize = 128 * LANES;

/// The pore-pressure field and what the solver keeps between updates.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
pub struct FluidState {
    pub fluid: PoreFluid,
    /// Ambient (gauge) pressure p0, Pa: the initial pressure and the boundary value.
    pub ambient: f64,
    /// Pore pressure (gauge) on each particle, Pa.
    pub pressure: Vec<f64>,
    /// Free-surface flags: the free-surface rule's, and the grains of cracks open to the sea.
    pub boundary: Vec<bool>,
    /// The cracks and which the sea has reached (`PoreFluid::crack_drainage`).
    pub(crate) cracks: CrackNetwork,
    /// Volumetric strain rate of the last update, 1/s.
    pub strain_rate: Vec<f64>,
    /// Coupling force on each particle, applied in the next DEM step, N/m.
    pub force: Vec<[f64; 2]>,
    /// Interpolation volumes V_j = pi R_j^2 t / (1 - n0), m^2 per m.
    pub volume: Vec<f64>,
    /// Initial 2D porosity n0 of the specimen.
    pub porosity: f64,
    /// Median number of kernel neighbours at creation (the count rule's reference).
    pub typical_neighbours: f64,
    pub(crate) pairs: KernelPairs,
    /// Positions at the last update, m: the fluid sees the mean velocity since then.
    pub(crate) last_position: Vec<[f64; 2]>,
    /// DEM steps since the last update.
    pub(crate) steps_since: u64,
    /// Equal explicit steps each update's pressure equation is integrated in
    /// (`plan_diffusion`); 1 unless the diffusion is too fast for one.
    substeps: u32,
    /// Where the updates run: None = this CPU path. Not part of a checkpoint (the loader picks the
    /// backend again).
    #[serde(skip)]
    gpu: Option<GpuFluid>,
    /// Why the GPU path was given up for the CPU during the run, until `take_gpu_fault`.
    #[serde(skip)]
    gpu_fault: Option<String>,
    /// The elapsed time (s) of an update submitted to the GPU and not yet collected.
    #[serde(skip)]
    in_flight: Option<f64>,
    /// What the first CPU pass leaves the second: the weight V_j F_ij of each kernel-list entry
    /// (0 outside the support), m^-2, so that the gradient needs no square root.
    #[serde(skip)]
    weights: Vec<f64>,
    /// What it leaves the diffusion's later steps, when an update takes several: the damped
    /// weight of each entry (m^-2, `pressure::local_fields`; else empty) and each particle's
    /// Laplacian normaliser.
    #[serde(skip)]
    damped: Vec<f64>,
    #[serde(skip)]
    normaliser: Vec<f64>,
    /// The sites of the last update, kept for their allocation.
    #[serde(skip)]
    site_buffer: Vec<Site>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_unstable_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

impl FluidState {
    /// The fluid at rest at `ambient` pressure (Pa) in the particles at `x` (m) with radii `radius`
    /// (m). `porosity` None = estimated with the kernel: 1 - the median over particles of
    /// sum_j pi R_j^2 t W_ij, the kernel-weighted solid fraction around each.
    pub fn new(fluid: PoreFluid, ambient: f64, porosity: Option<f64>, x: &[[f64; 2]], radius: &[f64]) -> Result<Self, Error> {
        fluid.check()?;
        validate::finite("ambient_pressure", "Pa", ambient)?;
        let n = x.len();
        let h = fluid.smoothing_length;
        let mean_radius = radius.iter().sum::<f64>() / n as f64;
        // Before the kernel lists, which a mistyped unit would make of every pair.
        if h > MAX_SMOOTHING_RADII * mean_radius {
            return Err(Error::invalid(
                "fluid.smoothing_length",
                format!(
                    "h = {h:.3e} m is {:.0} mean particle radii, at most {MAX_SMOOTHING_RADII} (about {:.2e} m here; the \
                     paper's 1.4 mm is 2.2): is a length in mm given as m?",
                    h / mean_radius,
                    MAX_SMOOTHING_RADII * mean_radius
                ),
            ));
        }
        let pairs = KernelPairs::new(h, x);
        let solid: Vec<f64> = radius.iter().map(|r| std::f64::consts::PI * r * r * THICKNESS).collect();
        let porosity = match porosity {
            Some(n0) if (0.0..1.0).contains(&n0) => n0,
            Some(n0) => return Err(Error::invalid("porosity", format!("must be in [0, 1), got {n0}"))),
            None => {
                let w0 = kernel::wendland(0.0, h);
                let fraction = (0..n)
                    .into_par_iter()
                    .map(|i| {
                        let xi = x[i];
                        solid[i] * w0 + pairs.of(i).map(|j| solid[j] * kernel::wendland(distance(xi, x[j]), h)).sum::<f64>()
                    })
                    .collect();
                (1.0 - median(fraction)).clamp(0.0, 0.99)
            }
        };
        let inside = |i: usize, j: usize| distance(x[i], x[j]) < 2.0 * h;
        let typical = median((0..n).map(|i| pairs.of(i).filter(|&j| inside(i, j)).count() as f64).collect());
        if typical < MIN_NEIGHBOURS {
            return Err(Error::invalid(
                "fluid.smoothing_length",
                format!(
                    "h = {h:.3e} m leaves a typical particle {typical} kernel neighbours; the solver needs at least \
                     {MIN_NEIGHBOURS}: take h of at least 1.2 mean spacings (about {:.2e} m here)",
                    2.4 * mean_radius
                ),
            ));
        }
        let mut state = FluidState {
            fluid,
            ambient,
            pressure: vec![ambient; n],
            boundary: vec![false; n],
            cracks: CrackNetwork::new(n, fluid.crack_drainage),
            strain_rate: vec![0.0; n],
            force: vec![[0.0; 2]; n],
            volume: solid.iter().map(|v| v / (1.0 - porosity)).collect(),
            porosity,
            typical_neighbours: typical,
            pairs,
            last_position: x.to_vec(),
            steps_since: 0,
            substeps: 1,
            gpu: None,
            gpu_fault: None,
            in_flight: None,
            weights: Vec::new(),
            damped: Vec::new(),
            normaliser: Vec::new(),
            site_buffer: Vec::new(),
        };
        state.push(state.sites(x, |_| [0.0; 2]), radius, 0.0);
        Ok(state)
    }

    /// The largest sum of a particle's Laplacian weights, max_i a_i (m^-2; `pressure::laplacian_weight`),
    /// on the particles as they were at the last update: an explicit diffusion step of dt (s) is
    /// stable while D dt max_i a_i <= 1.
    pub fn laplacian_weight_max(&self) -> f64 {
        let (x, v, k, d) = (&self.last_position, &self.volume, &self.pairs, self.fluid.diffusion);
        (0..x.len()).into_par_iter().map(|i| laplacian_weight(i, x, v, k, d)).reduce(|| 0.0, f64::max)
    }

    /// Splits each update of the pressure equation, over `dt` (s) times the interval, into the
    /// fewest equal explicit steps that each use at most DIFFUSION_MARGIN of the diffusion's
    /// stability limit, D dt max_i a_i <= 1 (`laplacian_weight_max`); past the limit the pressures
    /// oscillate and grow without bound. The particles stay where the update found them, the
    /// strain rate is spread evenly over the steps, and one step gives the plain update, bit for
    /// bit. Refuses a fluid that would need more than MAX_SUBSTEPS.
    pub fn plan_diffusion(&mut self, dt: f64) -> Result<(), Error> {
        let f = &self.fluid;
        let update = dt * f.interval as f64;
        let used = f.diffusivity() * update * self.laplacian_weight_max() / DIFFUSION_MARGIN;
        if used <= MAX_SUBSTEPS as f64 {
            self.substeps = used.ceil().max(1.0) as u32;
            return Ok(());
        }
        let largest = MAX_SUBSTEPS as f64 / used * f.permeability;
        Err(Error::invalid(
            "fluid.permeability",
            format!(
                "k = {:.3e} m^2 gives a pressure diffusivity D = M k / mu = {:.3e} m^2/s, which would take {used:.0} \
                 diffusion sub-steps per fluid update of {update:.3e} s, more than the {MAX_SUBSTEPS} allowed (k below \
                 {largest:.3e} m^2): the pressure spreads over tens of grains in every DEM step, so in a specimen tens \
                 of grains across it barely leaves the ambient pressure; run the case dry instead",
                f.permeability,
                f.diffusivity(),
            ),
        ))
    }

    /// Explicit steps per fluid update (`plan_diffusion`).
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// The step law of an update over `elapsed` s (0: the pressures only take their boundary
    /// values), and how many explicit steps follow the one its first pass takes. The CPU and GPU
    /// paths both take them from here.
    pub(crate) fn advance(&self, elapsed: f64) -> (Advance, u32) {
        let f = self.fluid;
        let advance = Advance {
            dt: elapsed / self.substeps as f64,
            diffusivity: f.diffusivity(),
            source: f.biot_coefficient * f.biot_modulus,
            floor: if f.cavitation { CAVITATION_PRESSURE } else { f64::NEG_INFINITY },
            ambient: self.ambient,
        };
        (advance, if elapsed > 0.0 { self.substeps - 1 } else { 0 })
    }

    /// Runs the updates on `gpu` from now on (None: on the CPU).
    pub fn set_gpu(&mut self, gpu: Option<GpuFluid>) {
        self.gpu = gpu;
    }

    /// Adds the crack of the bond between grains `i` and `j`, broken this step.
    pub fn crack(&mut self, i: u32, j: u32) {
        self.cracks.crack(i, j);
    }

    /// The crack networks and which are drained.
    pub fn cracks(&self) -> &CrackNetwork {
        &self.cracks
    }

    /// The kernel neighbour lists.
    pub fn kernel_pairs(&self) -> &KernelPairs {
        &self.pairs
    }

    /// The GPU the updates run on, if any.
    pub fn gpu(&self) -> Option<&GpuFluid> {
        self.gpu.as_ref()
    }

    /// As `gpu`, to change it (`GpuFluid::inject_fault`).
    pub fn gpu_mut(&mut self) -> Option<&mut GpuFluid> {
        self.gpu.as_mut()
    }

    /// Why the GPU path was given up during the run (once; then None).
    pub fn take_gpu_fault(&mut self) -> Option<String> {
        self.gpu_fault.take()
    }

    /// One fluid update after `elapsed` seconds (the DEM steps since the last one): boundary flags,
    /// strain rate from the mean velocities over the interval, pressure update with the cavitation
    /// clamp and the boundary values, then the coupling force for the next step. It comes in two
    /// halves so that on the GPU the update runs while the caller does other work: the CPU path
    /// does it all here; the GPU path submits it, and `finish_update`, called with the same
    /// particles before anything reads the fluid, collects it. If the GPU path fails (out of
    /// memory, a lost device), this update and the rest of the run are done on the CPU, and
    /// `take_gpu_fault` says why.
    pub fn begin_update(&mut self, x: &[[f64; 2]], radius: &[f64], elapsed: f64) {
        self.cracks.soak(&self.boundary);
        if let Some(mut gpu) = self.gpu.take() {
            let drift2 = (0..x.len()).into_par_iter().map(|i| self.pairs.drift2(i, x[i])).reduce(|| 0.0, f64::max);
            self.pairs.update(x, drift2);
            match gpu.submit(self, x, radius, elapsed) {
                Ok(()) => {
                    (self.gpu, self.in_flight, self.steps_since) = (Some(gpu), Some(elapsed), 0);
                    return;
                }
                Err(e) => self.fall_back(e),
            }
        }
        self.update_on_cpu(x, radius, elapsed);
    }

    /// Collects an update `begin_update` submitted to the GPU (nothing to do otherwise); if the GPU
    /// failed meanwhile, the update is done on the CPU now.
    pub fn finish_update(&mut self, x: &[[f64; 2]], radius: &[f64]) {
        let Some(elapsed) = self.in_flight.take() else { return };
        // Out of `self` while it collects into `self`'s arrays; put back unless it failed.
        let mut gpu = self.gpu.take().expect("an update in flight has its GPU");
        match gpu.collect(self) {
            Ok(()) => {
                self.last_position.copy_from_slice(x);
                self.gpu = Some(gpu);
            }
            Err(e) => {
                self.fall_back(e);
                // The host's state is untouched by a failed update: the CPU path starts from it.
                self.update_on_cpu(x, radius, elapsed);
            }
        }
    }

    /// Gives the GPU up for the rest of the run.
    fn fall_back(&mut self, fault: Error) {
        (self.gpu, self.gpu_fault) = (None, Some(fault.to_string()));
    }

    fn update_on_cpu(&mut self, x: &[[f64; 2]], radius: &[f64], elapsed: f64) {
        // One pass: the sites with the mean velocities since the last update, the drift of the
        // kernel list, and the positions remembered for the next update. The sites stand midway
        // between the two positions, where the chord's velocity is the particles' velocity: at the
        // end positions a rigid rotation by omega dt would read as a dilation of omega^2 dt, and
        // suck the pore pressure of a spinning chip down (physics.md section 7: no change under a
        // rigid motion).
        let (pairs, pressure, volume) = (&self.pairs, &self.pressure, &self.volume);
        let mut sites = std::mem::take(&mut self.site_buffer);
        sites.resize(x.len(), Site::default());
        let drift2 = (sites.par_iter_mut().zip(&mut self.last_position).enumerate())
            .map(|(i, (site, last))| {
                let v = [(x[i][0] - last[0]) / elapsed, (x[i][1] - last[1]) / elapsed];
                let middle = [(x[i][0] + last[0]) * 0.5, (x[i][1] + last[1]) * 0.5];
                *last = x[i];
                *site = Site { x: middle, v, p: pressure[i], volume: volume[i] };
                pairs.drift2(i, x[i])
            })
            .reduce(|| 0.0, f64::max);
        self.pairs.update(x, drift2);
        self.push(sites, radius, elapsed);
        self.steps_since = 0;
    }

    /// Replaces the pressures (Pa); boundary particles stay at the ambient pressure. The coupling
    /// force follows at once.
    pub fn set_pressure(&mut self, values: Vec<f64>, x: &[[f64; 2]], radius: &[f64]) -> Result<(), Error> {
        validate::length("pore_pressure", values.len(), self.pressure.len())?;
        validate::all_finite("pore_pressure", "Pa", &values)?;
        self.pressure = values;
        self.push(self.sites(x, |_| [0.0; 2]), radius, 0.0);
        if let Some(gpu) = &mut self.gpu {
            gpu.invalidate();
        }
        Ok(())
    }

    /// From the particles' `sites`: the boundary flags, the strain rates and the pressure update over
    /// `dt` (s; 0 updates nothing) in `substeps` steps, the boundary values, then the coupling
    /// force.
    fn push(&mut self, mut sites: Vec<Site>, radius: &[f64], dt: f64) {
        let f = self.fluid;
        let (pairs, typical, ambient, cracks) = (&self.pairs, self.typical_neighbours, self.ambient, &self.cracks);
        let (advance, later_steps) = self.advance(dt);
        let (start, listed) = pairs.lists();
        self.weights.resize(listed.len(), 0.0);
        self.damped.resize(if later_steps > 0 { listed.len() } else { 0 }, 0.0);
        self.normaliser.resize(sites.len(), 0.0);
        let (weights, damped) = (stretches(&mut self.weights, start), stretches(&mut self.damped, start));
        let fields = (self.pressure.par_chunks_mut(BLOCK).zip(self.boundary.par_chunks_mut(BLOCK)))
            .zip(self.strain_rate.par_chunks_mut(BLOCK).zip(self.normaliser.par_chunks_mut(BLOCK)));
        fields.zip(weights.into_par_iter().zip(damped)).enumerate().for_each(|(b, (((p, boundary), (rate, norm)), (w, d)))| {
            let (first, keeping) = (b * BLOCK, !d.is_empty());
            let base = start[first] as usize;
            for group in (0..p.len()).step_by(LANES) {
                // Two instances of the pass: the one that keeps no damped weights (one step an
                // update) does not form their lanes' arrays at all; asking at each entry cost 13 %.
                let fields = if keeping {
                    local_fields(first + group, &sites, pairs, f.diffusion, |e, weight, damped| {
                        (w[e - base], d[e - base]) = (weight, damped)
                    })
                } else {
                    local_fields(first + group, &sites, pairs, f.diffusion, |e, weight, _| w[e - base] = weight)
                };
                for (o, local) in (group..p.len()).zip(fields) {
                    let drained = cracks.drained(first + o);
                    boundary[o] = drained || is_boundary(f.boundary, local.divergence, local.neighbours, typical);
                    p[o] = advance.pressure(sites[first + o].p, local.laplacian, local.strain_rate, boundary[o]);
                    (rate[o], norm[o]) = (local.strain_rate, local.normaliser);
                }
            }
        });
        let (damped, normaliser) = (&self.damped, &self.normaliser);
        let lap = |i: usize, p: &[f64]| {
            let list = start[i] as usize..start[i + 1] as usize;
            laplacian(i, p, &listed[list.clone()], &damped[list], normaliser[i], f.diffusion)
        };
        diffuse(&mut self.pressure, &self.boundary, &self.strain_rate, advance, later_steps, lap);
        sites.par_iter_mut().zip(&self.pressure).for_each(|(s, &p)| s.p = p);
        // Every particle, boundary ones included (unless the paper's rule is asked for), feels the
        // gradient: a free-surface particle held at the ambient pressure is pushed by the
        // difference to its interior neighbours, which is how the water outside confines (or,
        // over-pressured inside, pushes off) the surface layer.
        let (boundary, pushed, weights) = (&self.boundary, f.boundary_force, &self.weights);
        self.force.par_iter_mut().enumerate().for_each(|(i, force)| {
            *force = if boundary[i] && !pushed {
                [0.0; 2]
            } else {
                let list = start[i] as usize..start[i + 1] as usize;
                let g = pressure_gradient(i, &sites, &listed[list.clone()], &weights[list], ambient);
                let area = std::f64::consts::PI * radius[i] * radius[i] * THICKNESS;
                [-g[0] * area, -g[1] * area]
            };
        });
        self.site_buffer = sites;
    }

    /// The particles as the operators read them, with velocities `v(i)`, m/s.
    pub(crate) fn sites(&self, x: &[[f64; 2]], v: impl Fn(usize) -> [f64; 2] + Sync) -> Vec<Site> {
        (0..x.len()).into_par_iter().map(|i| Site { x: x[i], v: v(i), p: self.pressure[i], volume: self.volume[i] }).collect()
    }
}

/// The stretch of `buffer` (one value per kernel-list entry, or empty) that each block of BLOCK
/// particles' lists span, the lists starting at `start`; all empty for an empty buffer.
fn stretches<'a>(buffer: &'a mut [f64], start: &[u32]) -> Vec<&'a mut [f64]> {
    let n = start.len() - 1;
    let mut rest = buffer;
    let mut out = Vec::with_capacity(n.div_ceil(BLOCK));
    for b in (0..n).step_by(BLOCK) {
        let size = if rest.is_empty() { 0 } else { (start[(b + BLOCK).min(n)] - start[b]) as usize };
        let (mine, later) = std::mem::take(&mut rest).split_at_mut(size);
        out.push(mine);
        rest = later;
    }
    out
}

/// `steps` more explicit steps `advance` of the `pressure` (Pa) after an update's first, with the
/// free-surface flags and strain rates (1/s) it found and `lap(i, p)`, the Laplacian of pressures
/// p at particle i (Pa/m^2) on the particles where the update found them.
fn diffuse(
    pressure: &mut Vec<f64>,
    boundary: &[bool],
    strain_rate: &[f64],
    advance: Advance,
    steps: u32,
    lap: impl Fn(usize, &[f64]) -> f64 + Sync,
) {
    if steps == 0 {
        return;
    }
    let mut next = vec![0.0; pressure.len()];
    for _ in 0..steps {
        let p = &pressure[..];
        next.par_iter_mut().enumerate().for_each(|(i, q)| {
            let l = if boundary[i] { 0.0 } else { lap(i, p) };
            *q = advance.pressure(p[i], l, strain_rate[i], boundary[i]);
        });
        std::mem::swap(pressure, &mut next);
    }
}

#[inline]
pub(crate) fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
}
