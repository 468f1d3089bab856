//! A simulation: what does not change (the configuration, the laws) next to what does (particles,
//! bonds, contacts, walls, records). Built from validated input; advanced by `step`.

use std::sync::Arc;

use crate::bond::parallel::{bond_geometry, bond_strain_energy, BondStrength, ParallelBond};
use crate::contact::linear::{contact_strain_energy, pair_stiffness, wall_stiffness, LinearContact};
use crate::error::Error;
use crate::fluid::{FluidState, PoreFluid};
use crate::gather::{Adjacency, ParticleLoad};
use crate::gpu::GpuFluid;
use crate::kinematics::{disk_pair_frame, PairLoad};
use crate::neighbor::verlet::Verlet;
use crate::pool::{self, thread_pool, MAX_THREADS};
use crate::record::{Crack, Energy, WallHistory};
use crate::state::{Bond, Contact, Particles};
use crate::step::StageTimes;
use crate::timestep::{critical_time_step, time_step};
use crate::validate;
use crate::wall::{Wall, WallCandidate, WallContact};

/// Settings of a simulation, all in SI units.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Config {
    /// Particle density, kg/m^3.
    pub density: f64,
    pub contact: LinearContact,
    /// The bond law; needed when bonds are given.
    pub bond: Option<ParallelBond>,
    /// PFC local damping coefficient alpha, in [0, 1).
    pub damping: f64,
    /// Time step, s; None = `DEFAULT_SAFETY` times the critical estimate.
    pub dt: Option<f64>,
    /// Verlet skin, m; None = a quarter of the smallest radius.
    pub skin: Option<f64>,
    /// Steps per record of the wall force history (each record is the mean over them).
    pub record_interval: u64,
    /// Worker threads; None = rayon's global pool (RAYON_NUM_THREADS or the core count).
    pub threads: Option<usize>,
    /// The pore fluid; None = dry.
    pub fluid: Option<PoreFluid>,
    /// Ambient (gauge) pore pressure, Pa: the initial pressure and the free-surface value.
    pub ambient_pressure: f64,
    /// Initial 2D porosity for the fluid's volumes; None = estimated with the kernel.
    pub porosity: Option<f64>,
}

/// The particles as given by the user.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleInput {
    /// Centres, m.
    pub position: Vec<[f64; 2]>,
    /// Radii, m.
    pub radius: Vec<f64>,
    /// Initial (or, for fixed particles, prescribed) velocities, m/s; None = at rest.
    pub velocity: Option<Vec<[f64; 2]>>,
    /// Initial (or prescribed) angular velocities, rad/s; None = zero.
    pub angular_velocity: Option<Vec<f64>>,
    /// Particles that keep their prescribed velocity; None = none.
    pub fixed: Option<Vec<bool>>,
}

/// Bonds to install, stress-free, with one strength per bond (soft and hard bonds can mix).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BondInput {
    pub pairs: Vec<[i64; 2]>,
    pub strength: Vec<BondStrength>,
}

#[derive(serde::Serialize, serde::Deserialize)]
pub struct Simulation {
    pub(crate) config: Config,
    pub(crate) particles: Particles,
    pub(crate) bonds: Vec<Bond>,
    pub(crate) contacts: Vec<Contact>,
    pub(crate) contact_adjacency: Adjacency,
    pub(crate) contact_loads: Vec<PairLoad>,
    /// Bond index ranges of the pair pass's chunks (see `forces::pair_pass`).
    pub(crate) bond_chunks: Vec<usize>,
    pub(crate) walls: Vec<Wall>,
    pub(crate) wall_candidates: Vec<WallCandidate>,
    pub(crate) wall_contacts: Vec<WallContact>,
    /// This step's wall contact loads on the particles, sorted by particle.
    pub(crate) wall_loads: Vec<ParticleLoad>,
    pub(crate) wall_history: Vec<WallHistory>,
    pub(crate) verlet: Verlet,
    pub(crate) dt: f64,
    pub(crate) critical_dt: f64,
    pub(crate) time: f64,
    pub(crate) steps: u64,
    pub(crate) cracks: Vec<Crack>,
    /// Kinetic energy of the last step and the accumulated path-dependent terms.
    pub(crate) ledger: Energy,
    pub(crate) timers: StageTimes,
    /// Rebuilt from `config.threads` when a checkpoint is loaded.
    #[serde(skip)]
    pub(crate) pool: Option<Arc<rayon::ThreadPool>>,
    pub(crate) fluid: Option<FluidState>,
}

fn check_config(c: &Config) -> Result<(), Error> {
    validate::positive("density", "kg/m^3", c.density)?;
    validate::positive("contact.modulus", "Pa", c.contact.modulus)?;
    validate::positive("contact.stiffness_ratio", "-", c.contact.stiffness_ratio)?;
    validate::non_negative("contact.friction", "-", c.contact.friction)?;
    if let Some(b) = &c.bond {
        validate::positive("bond.modulus", "Pa", b.modulus)?;
        validate::positive("bond.stiffness_ratio", "-", b.stiffness_ratio)?;
        validate::positive("bond.radius_multiplier", "-", b.radius_multiplier)?;
        validate::non_negative("bond.moment_factor", "-", b.moment_factor)?;
        if b.moment_factor > 1.0 {
            return Err(Error::invalid("bond.moment_factor", format!("must be in [0, 1] (-), got {}", b.moment_factor)));
        }
        validate::non_negative("bond.friction_angle", "tan of the angle", b.tan_friction)?;
    }
    if !(c.damping >= 0.0 && c.damping < 1.0) {
        return Err(Error::invalid("damping", format!("must be in [0, 1), got {}", c.damping)));
    }
    if let Some(skin) = c.skin {
        validate::positive("skin", "m", skin)?;
    }
    if c.record_interval == 0 {
        return Err(Error::invalid("record_interval", "must be at least 1 step"));
    }
    check_threads(c.threads)
}

fn check_threads(threads: Option<usize>) -> Result<(), Error> {
    match threads {
        Some(0) => Err(Error::invalid("threads", "must be at least 1")),
        Some(t) if t > MAX_THREADS => {
            Err(Error::invalid("threads", format!("{t} is more than {MAX_THREADS}: each is an operating-system thread")))
        }
        _ => Ok(()),
    }
}

fn check_particles(p: &ParticleInput) -> Result<(), Error> {
    let n = p.position.len();
    if n == 0 {
        return Err(Error::invalid("positions", "at least one particle is needed"));
    }
    validate::all_finite("positions", "m", p.position.iter().flatten())?;
    validate::length("radii", p.radius.len(), n)?;
    validate::all_positive("radii", "m", &p.radius)?;
    if let Some(v) = &p.velocity {
        validate::length("velocities", v.len(), n)?;
        validate::all_finite("velocities", "m/s", v.iter().flatten())?;
    }
    if let Some(w) = &p.angular_velocity {
        validate::length("angular_velocities", w.len(), n)?;
        validate::all_finite("angular_velocities", "rad/s", w)?;
    }
    if let Some(f) = &p.fixed {
        validate::length("fixed", f.len(), n)?;
    }
    Ok(())
}

/// A Verlet skin over the largest grain's diameter lists pairs more than a grain apart: the list
/// grows with the skin squared (every pair of the domain at its size, out of memory) and saves few
/// rebuilds, as a grain moves that far in hundreds of steps.
fn check_skin(skin: Option<f64>, radius: &[f64]) -> Result<(), Error> {
    let largest = 2.0 * radius.iter().cloned().fold(0.0, f64::max);
    match skin {
        Some(s) if s > largest => Err(Error::invalid(
            "skin",
            format!("{s:e} m is more than the largest grain's diameter, {largest:e} m: the pair list would hold pairs that far apart"),
        )),
        _ => Ok(()),
    }
}

fn install_bonds(input: &BondInput, law: Option<&ParallelBond>, p: &Particles) -> Result<Vec<Bond>, Error> {
    let pairs = validate::bond_pairs(&input.pairs, p.len())?;
    if pairs.is_empty() {
        return Ok(Vec::new());
    }
    let Some(law) = law else {
        return Err(Error::invalid("bond", "bond pairs were given but no bond law (ParallelBond)"));
    };
    if input.strength.len() != pairs.len() {
        return Err(Error::invalid("bond_strengths", format!("{} strengths for {} bonds", input.strength.len(), pairs.len())));
    }
    validate::all_finite("bond.tensile_strength", "Pa", input.strength.iter().map(|s| &s.tensile))?;
    validate::all_finite("bond.cohesion", "Pa", input.strength.iter().map(|s| &s.cohesion))?;
    if let Some(k) = input.strength.iter().position(|s| s.tensile < 0.0 || s.cohesion < 0.0) {
        return Err(Error::invalid("bond.tensile_strength", format!("bond {k} has a negative strength (Pa)")));
    }
    // Sorted by pair, as the pair pass needs (see forces::pair_pass).
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_unstable_by_key(|&k| pairs[k]);
    Ok(order
        .iter()
        .map(|&k| (pairs[k], input.strength[k]))
        .map(|([i, j], strength)| Bond {
            i,
            j,
            geometry: bond_geometry(law, p.radius[i as usize], p.radius[j as usize]),
            strength,
            load: Default::default(),
            intact: true,
        })
        .collect())
}

impl Simulation {
    /// Validates everything, installs the bonds, finds the contacts and the critical time step.
    pub fn new(config: Config, input: ParticleInput, bonds: BondInput) -> Result<Self, Error> {
        check_config(&config)?;
        check_particles(&input)?;
        check_skin(config.skin, &input.radius)?;
        let n = input.position.len();
        let particles = Particles::new(
            input.position,
            input.radius,
            config.density,
            input.velocity.unwrap_or_else(|| vec![[0.0; 2]; n]),
            input.angular_velocity.unwrap_or_else(|| vec![0.0; n]),
            input.fixed.unwrap_or_else(|| vec![false; n]),
        );
        let bonds = install_bonds(&bonds, config.bond.as_ref(), &particles)?;
        let skin = config.skin.unwrap_or(0.25 * particles.radius.iter().cloned().fold(f64::INFINITY, f64::min));
        let pool = thread_pool(config.threads)?;
        let mut sim = Simulation {
            bonds,
            contacts: Vec::new(),
            contact_adjacency: Adjacency::default(),
            contact_loads: Vec::new(),
            bond_chunks: Vec::new(),
            walls: Vec::new(),
            wall_candidates: Vec::new(),
            wall_contacts: Vec::new(),
            wall_loads: Vec::new(),
            wall_history: Vec::new(),
            verlet: Verlet::new(skin, n),
            dt: 0.0,
            critical_dt: 0.0,
            time: 0.0,
            steps: 0,
            cracks: Vec::new(),
            ledger: Energy::default(),
            timers: StageTimes::default(),
            pool,
            fluid: None,
            particles,
            config,
        };
        // No contacts before the first build: nothing to release.
        sim.in_pool(|s| s.rebuild_neighbours());
        sim.refuse_shared_centres()?;
        sim.load_initial_overlaps();
        sim.critical_dt = critical_time_step(&sim.particles, &sim.contacts, &sim.bonds, &sim.config.contact);
        sim.dt = time_step(sim.config.dt, sim.critical_dt)?;
        sim.ledger.kinetic = sim.initial_kinetic_energy();
        if let Some(fluid) = sim.config.fluid {
            let (ambient, porosity) = (sim.config.ambient_pressure, sim.config.porosity);
            let mut state = sim.in_pool(|s| FluidState::new(fluid, ambient, porosity, &s.particles.position, &s.particles.radius))?;
            state.plan_diffusion(sim.dt)?;
            sim.fluid = Some(state);
        }
        Ok(sim)
    }

    /// Two disks on one centre have no contact normal: the pair would be skipped, each passing
    /// through the other unseen. Any such pair is a neighbour candidate, so the list finds them all.
    fn refuse_shared_centres(&self) -> Result<(), Error> {
        let x = &self.particles.position;
        match self.contacts.iter().find(|c| x[c.i as usize] == x[c.j as usize]) {
            Some(c) => Err(Error::invalid(
                "positions",
                format!(
                    "particles {} and {} share the centre ({:e}, {:e}) m: no contact can act between them",
                    c.i, c.j, x[c.i as usize][0], x[c.i as usize][1]
                ),
            )),
            None => Ok(()),
        }
    }

    /// Overlaps present at creation push from the first step on: book their normal forces now, so
    /// that the ledger counts the elastic energy they hold from the start.
    fn load_initial_overlaps(&mut self) {
        let p = &self.particles;
        for c in &mut self.contacts {
            let (i, j) = (c.i as usize, c.j as usize);
            if let Some(f) = disk_pair_frame(p.position[i], p.position[j], p.radius[i], p.radius[j]) {
                c.normal = pair_stiffness(&self.config.contact, p.radius[i], p.radius[j]).0 * (-f.gap).max(0.0);
            }
        }
    }

    /// Runs `f` on this simulation's thread pool (`pool::run`).
    pub(crate) fn in_pool<R: Send>(&mut self, f: impl FnOnce(&mut Self) -> R + Send) -> R {
        let (pool, particles) = (self.pool.clone(), self.particles.len());
        pool::run(pool.as_deref(), particles, || f(self))
    }

    /// Adds a wall and returns its index. Particles it already overlaps are pushed out from the next
    /// step on; the elastic energy of those overlaps enters the ledger as work done on the assembly.
    pub fn add_wall(&mut self, wall: Wall) -> usize {
        let p = &self.particles;
        let kn = wall_stiffness(&self.config.contact).0;
        self.ledger.boundary_work += (0..p.len())
            .map(|q| (p.radius[q] - wall.distance(p.position[q])).max(0.0))
            .map(|overlap| 0.5 * kn * overlap * overlap)
            .sum::<f64>();
        self.walls.push(wall);
        self.wall_history.push(WallHistory::default());
        self.verlet.invalidate();
        self.walls.len() - 1
    }

    /// Sets the prescribed velocity of wall `k`, m/s.
    pub fn set_wall_velocity(&mut self, k: usize, velocity: [f64; 2]) -> Result<(), Error> {
        crate::wall::check_velocity(velocity)?;
        let n = self.walls.len();
        let wall = self.walls.get_mut(k).ok_or_else(|| Error::invalid("wall", format!("no wall {k} (there are {n})")))?;
        wall.velocity = velocity;
        Ok(())
    }

    /// Sets the steps per wall-force record (each record is the mean over them); takes effect from
    /// the record being accumulated now.
    pub fn set_record_interval(&mut self, steps: u64) -> Result<(), Error> {
        if steps == 0 {
            return Err(Error::invalid("record_interval", "must be at least 1 step"));
        }
        self.config.record_interval = steps;
        Ok(())
    }

    /// Steps on `threads` workers from now on (None: rayon's global pool); results do not depend on
    /// the count, so a run resumed on another machine may take its own.
    pub fn set_threads(&mut self, threads: Option<usize>) -> Result<(), Error> {
        check_threads(threads)?;
        self.pool = thread_pool(threads)?;
        self.config.threads = threads;
        Ok(())
    }

    /// Replaces the velocities (m/s): the state of free particles, the prescribed motion of fixed ones.
    /// The kinetic energy they carry enters the ledger as work done on the assembly.
    pub fn set_velocities(&mut self, velocity: Vec<[f64; 2]>) -> Result<(), Error> {
        validate::length("velocities", velocity.len(), self.particles.len())?;
        validate::all_finite("velocities", "m/s", velocity.iter().flatten())?;
        let p = &self.particles;
        let before: f64 = (0..p.len()).map(|q| 0.5 * p.mass[q] * (p.velocity[q][0].powi(2) + p.velocity[q][1].powi(2))).sum();
        let after: f64 = (0..p.len()).map(|q| 0.5 * p.mass[q] * (velocity[q][0].powi(2) + velocity[q][1].powi(2))).sum();
        self.ledger.boundary_work += after - before;
        self.particles.velocity = velocity;
        Ok(())
    }

    /// 1/2 m v^2 + 1/2 I omega^2 with the stored half-step velocities, J/m (before the first step).
    fn initial_kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .map(|q| {
                0.5 * p.mass[q] * (p.velocity[q][0].powi(2) + p.velocity[q][1].powi(2)) + 0.5 * p.inertia[q] * p.angular_velocity[q].powi(2)
            })
            .sum()
    }

    /// The energy ledger now, J/m: stored energies from the current forces, the rest as accumulated.
    pub fn energy(&self) -> Energy {
        let p = &self.particles;
        let law = &self.config.contact;
        let pairs: f64 = self
            .contacts
            .iter()
            .filter(|c| c.normal > 0.0 || c.shear != 0.0)
            .map(|c| {
                let (kn, ks) = pair_stiffness(law, p.radius[c.i as usize], p.radius[c.j as usize]);
                contact_strain_energy(c.normal, c.shear, kn, ks)
            })
            .sum();
        let walls: f64 = self
            .wall_contacts
            .iter()
            .map(|c| {
                let (kn, ks) = wall_stiffness(law);
                contact_strain_energy(c.normal, c.shear, kn, ks)
            })
            .sum();
        let bonds = self.bonds.iter().filter(|b| b.intact).map(|b| bond_strain_energy(&b.load, &b.geometry)).sum();
        Energy { strain_contact: pairs + walls, strain_bond: bonds, ..self.ledger }
    }

    pub fn particles(&self) -> &Particles {
        &self.particles
    }
    pub fn bonds(&self) -> &[Bond] {
        &self.bonds
    }
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }
    pub fn wall_contacts(&self) -> &[WallContact] {
        &self.wall_contacts
    }
    pub fn wall_history(&self, k: usize) -> Option<&WallHistory> {
        self.wall_history.get(k)
    }
    pub fn cracks(&self) -> &[Crack] {
        &self.cracks
    }
    pub fn config(&self) -> &Config {
        &self.config
    }
    /// The pore-pressure field, if the simulation has a fluid.
    pub fn fluid(&self) -> Option<&FluidState> {
        self.fluid.as_ref()
    }

    /// Runs the pore-pressure updates on the process's GPU from now on (`gpu` module), with buffers
    /// for at least `capacity` (particles, neighbour entries; they grow when needed). Returns the
    /// adapter; Err names why there is none. A dry simulation has no fluid passes to move: Err.
    pub fn use_gpu(&mut self, capacity: (usize, usize)) -> Result<String, Error> {
        let Some(fluid) = &mut self.fluid else {
            return Err(Error::invalid("backend", "\"gpu\" runs the pore-pressure passes, and this simulation has no pore fluid"));
        };
        let gpu = GpuFluid::with_capacity(capacity.0, capacity.1)?;
        let adapter = gpu.description().to_string();
        fluid.set_gpu(Some(gpu));
        Ok(adapter)
    }

    /// Why the GPU path was given up for the CPU during the run, once (then None).
    pub fn take_gpu_fault(&mut self) -> Option<String> {
        self.fluid.as_mut().and_then(FluidState::take_gpu_fault)
    }

    /// Waits for each phase of every GPU update to time it (`gpu::Timings`; benchmarks), instead
    /// of overlapping the update with the next DEM step; false when the fluid is not on the GPU.
    pub fn set_gpu_profile(&mut self, on: bool) -> bool {
        self.fluid.as_mut().and_then(FluidState::gpu_mut).map(|g| g.profile = on).is_some()
    }

    /// Makes the next GPU update fail as a lost device would (tests of the fallback); false when
    /// the fluid is not on the GPU.
    pub fn inject_gpu_fault(&mut self) -> bool {
        self.fluid.as_mut().and_then(FluidState::gpu_mut).map(GpuFluid::inject_fault).is_some()
    }

    /// Where the pore-pressure passes run: "cpu", or "gpu: " and the adapter; "none" for a dry
    /// simulation, which has none.
    pub fn backend(&self) -> String {
        match &self.fluid {
            None => "none".to_string(),
            Some(fluid) => match fluid.gpu() {
                Some(gpu) => format!("gpu: {}", gpu.description()),
                None => "cpu".to_string(),
            },
        }
    }

    /// Replaces the pore pressures (Pa); free-surface particles stay at the ambient pressure.
    pub fn set_pore_pressure(&mut self, values: Vec<f64>) -> Result<(), Error> {
        let p = &self.particles;
        match &mut self.fluid {
            Some(f) => f.set_pressure(values, &p.position, &p.radius),
            None => Err(Error::invalid("pore_pressure", "the simulation has no pore fluid (give fluid=PoreFluid(...))")),
        }
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The critical time step estimate at creation, s.
    pub fn critical_dt(&self) -> f64 {
        self.critical_dt
    }
    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Wall-clock time spent in each stage so far.
    pub fn stage_times(&self) -> &StageTimes {
        &self.timers
    }
}
