//! Builders shared by the physics tests: small cases with known answers.
#![allow(dead_code)]

use smsdem_core::{BondInput, BondStrength, Config, LinearContact, ParallelBond, ParticleInput, Simulation};

pub const DENSITY: f64 = 2650.0;

pub fn contact(modulus: f64) -> LinearContact {
    LinearContact { modulus, stiffness_ratio: 1.0, friction: 0.5 }
}

pub fn bond_law(modulus: f64, stiffness_ratio: f64) -> ParallelBond {
    ParallelBond { modulus, stiffness_ratio, radius_multiplier: 1.0, moment_factor: 1.0, tan_friction: 0.0 }
}

pub fn config(contact: LinearContact, bond: Option<ParallelBond>, damping: f64) -> Config {
    Config {
        density: DENSITY,
        contact,
        bond,
        damping,
        dt: None,
        skin: None,
        record_interval: 1,
        threads: None,
        fluid: None,
        ambient_pressure: 0.0,
        porosity: None,
    }
}

/// Positions of a hexagonal lattice of `cols` x `rows` disks of radius `r` touching their neighbours,
/// odd rows shifted by r.
pub fn hex_lattice(cols: usize, rows: usize, r: f64) -> Vec<[f64; 2]> {
    let mut x = Vec::with_capacity(cols * rows);
    for row in 0..rows {
        for col in 0..cols {
            let shift = if row % 2 == 1 { r } else { 0.0 };
            x.push([2.0 * r * col as f64 + shift, 3f64.sqrt() * r * row as f64]);
        }
    }
    x
}

/// Every pair of disks closer than touching plus `gap`, bonded with one strength.
pub fn bond_all(x: &[[f64; 2]], r: &[f64], gap: f64, strength: BondStrength) -> BondInput {
    let pairs = smsdem_core::neighbor::grid::pairs_within(x, r, gap);
    BondInput { strength: vec![strength; pairs.len()], pairs: pairs.iter().map(|p| [p[0] as i64, p[1] as i64]).collect() }
}

/// A deterministic generator in [0, 1), so the tests need no random-number crate.
pub fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

pub fn build(config: Config, particles: ParticleInput, bonds: BondInput) -> Simulation {
    Simulation::new(config, particles, bonds).expect("valid test case")
}

pub fn momentum(sim: &Simulation) -> [f64; 2] {
    let p = sim.particles();
    (0..p.len()).fold([0.0; 2], |m, q| [m[0] + p.mass[q] * p.velocity[q][0], m[1] + p.mass[q] * p.velocity[q][1]])
}

/// The permeability (m^2) that puts one explicit diffusion step of `sim`'s fluid at `fraction` of
/// its stability limit, D dt max_i a_i = fraction.
pub fn permeability_at(sim: &Simulation, fraction: f64) -> f64 {
    let f = sim.fluid().expect("a fluid");
    fraction / (sim.dt() * f.fluid.interval as f64 * f.laplacian_weight_max()) * f.fluid.viscosity / f.fluid.biot_modulus
}

/// The paper's pore fluid (physics.md section 2) with a chosen permeability, m^2.
pub fn pore_fluid(permeability: f64) -> smsdem_core::fluid::PoreFluid {
    smsdem_core::fluid::PoreFluid {
        biot_modulus: 2e9,
        permeability,
        viscosity: 1e-3,
        biot_coefficient: 1.0,
        smoothing_length: 1.4e-3,
        cavitation: true,
        boundary: smsdem_core::fluid::boundary::BoundaryRule::Divergence { threshold: 1.5 },
        diffusion: smsdem_core::fluid::pressure::Diffusion::Consistent,
        interval: 1,
        boundary_force: true,
        crack_drainage: false,
    }
}

/// Particles of a hexagonal lattice block, every one fixed with velocity `velocity(x)`.
pub fn fixed_lattice(cols: usize, rows: usize, r: f64, velocity: impl Fn([f64; 2]) -> [f64; 2]) -> ParticleInput {
    let x = hex_lattice(cols, rows, r);
    let n = x.len();
    ParticleInput {
        velocity: Some(x.iter().map(|&p| velocity(p)).collect()),
        position: x,
        radius: vec![r; n],
        fixed: Some(vec![true; n]),
        ..Default::default()
    }
}

/// A hexagonal block with straight sides: odd rows, shifted by r, hold one disk fewer. Returns the
/// positions and which disks form its outer row (first or last of a row, or in the first or last
/// row).
pub fn hex_block(cols: usize, rows: usize, r: f64) -> (Vec<[f64; 2]>, Vec<bool>) {
    let (mut x, mut outer) = (Vec::new(), Vec::new());
    for w in 0..rows {
        let n = if w % 2 == 1 { cols - 1 } else { cols };
        for c in 0..n {
            x.push([2.0 * r * c as f64 + r * (w % 2) as f64, 3f64.sqrt() * r * w as f64]);
            outer.push(c == 0 || c == n - 1 || w == 0 || w == rows - 1);
        }
    }
    (x, outer)
}

/// Where a test's pore fluid runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Backend {
    Cpu,
    Gpu,
}

/// Whether the GPU tests can run here. Without an adapter they are skipped with a note, unless
/// SMSDEM_REQUIRE_GPU=1 (set by CI, which installs Mesa's lavapipe) makes that a failure.
pub fn gpu_available() -> bool {
    match smsdem_core::gpu::GpuFluid::new() {
        Ok(_) => true,
        Err(e) if std::env::var("SMSDEM_REQUIRE_GPU").as_deref() == Ok("1") => panic!("SMSDEM_REQUIRE_GPU=1 but {e}"),
        Err(e) => {
            eprintln!("skipping a GPU test: {e}");
            false
        }
    }
}

/// `Simulation::new` with the pore fluid on `backend`.
pub fn simulate(backend: Backend, config: Config, particles: ParticleInput, bonds: BondInput) -> Simulation {
    let mut sim = Simulation::new(config, particles, bonds).unwrap();
    if backend == Backend::Gpu {
        sim.use_gpu((0, 0)).unwrap();
    }
    sim
}

/// A bonded block of 2,400 disks of about 1 mm, fixed at its base, with a wedge moving in at 5 m/s
/// (not yet stepped): bonds break and free surfaces open within 1,000 steps. `wet` saturates it at
/// 20 MPa (kernel twice the paper's, for these larger disks), the fluid on `backend`.
pub fn cut_block(threads: Option<usize>, wet: bool, backend: Backend) -> Simulation {
    cut_block_draining(threads, wet.then_some(1e-13), backend)
}

/// `cut_block` saturated with a fluid of `permeability` (m^2; None: dry).
pub fn cut_block_draining(threads: Option<usize>, permeability: Option<f64>, backend: Backend) -> Simulation {
    let fluid = permeability.map(|k| {
        let mut fluid = pore_fluid(k);
        fluid.smoothing_length = 2.8e-3;
        fluid
    });
    cut_block_in(threads, fluid, 20e6, backend)
}

/// `cut_block` saturated with `fluid` (None: dry) at `ambient` pressure, Pa.
pub fn cut_block_in(threads: Option<usize>, fluid: Option<smsdem_core::fluid::PoreFluid>, ambient: f64, backend: Backend) -> Simulation {
    let r0 = 1e-3;
    let x = hex_lattice(60, 40, r0);
    let mut seed = 11;
    let r: Vec<f64> = x.iter().map(|_| r0 * (0.9 + 0.1 * lcg(&mut seed))).collect();
    let fixed = x.iter().map(|p| p[1] < r0).collect();
    let bonds = bond_all(&x, &r, 0.25 * r0, BondStrength { tensile: 1e6, cohesion: 1e6 });
    let particles = ParticleInput { position: x, radius: r, fixed: Some(fixed), ..Default::default() };
    let mut cfg = config(contact(1e9), Some(bond_law(5e9, 1.5)), 0.2);
    cfg.threads = threads;
    if fluid.is_some() {
        (cfg.fluid, cfg.ambient_pressure) = (fluid, ambient);
    }
    let mut sim = simulate(backend, cfg, particles, bonds);
    let top = 39.0 * 3f64.sqrt() * r0;
    sim.add_wall(smsdem_core::Wall::new(vec![[-1e-3, top - 6e-3], [-1e-3, top + 5e-3], [-20e-3, top + 5e-3]], [5.0, 0.0], 0.3).unwrap());
    sim
}

/// Each named test runs twice: `name::cpu`, and `name::gpu` where an adapter exists.
#[allow(unused_macros)]
macro_rules! on_both_backends {
    ($($name:ident),* $(,)?) => {
        $(mod $name {
            #[test]
            fn cpu() {
                super::$name(super::Backend::Cpu)
            }
            #[test]
            fn gpu() {
                if super::gpu_available() {
                    super::$name(super::Backend::Gpu)
                }
            }
        })*
    };
}
