//! The GPU path gives the CPU path's fluid: identical free-surface flags, and pressures, strain
//! rates and forces equal but for rounding, after one step and after 1,000 coupled steps of a
//! cutting-like case, and with the diffusion in sub-steps; buffers too small for the particles or the neighbour lists are regrown.
//! Skipped without an adapter unless SMSDEM_REQUIRE_GPU=1. The cutting-like case is
//! `common::cut_block`, the determinism test's.
//!
//! Tolerances: both paths work in f64 and gather in the same order, so they differ only where the
//! device rounds sqrt or fuses a multiply-add differently, a few ulps per term. Pressures, strain
//! rates and forces are compared relative to their largest magnitude in the specimen (for the
//! pressures of a cut at 20 MPa, the ambient pressure they sit on): strain rates and forces are
//! sums of cancelling terms.

mod common;
use common::*;
use smsdem_core::fluid::pressure::Diffusion;
use smsdem_core::fluid::{FluidState, CAVITATION_PRESSURE};
use smsdem_core::Simulation;

const AMBIENT: f64 = 20e6;

/// Largest difference of `a` and `b` relative to `scale`.
fn worst(a: impl Iterator<Item = f64>, b: impl Iterator<Item = f64>, scale: f64) -> f64 {
    a.zip(b).map(|(x, y)| (x - y).abs() / scale).fold(0.0, f64::max)
}

fn largest(v: impl Iterator<Item = f64>) -> f64 {
    v.map(f64::abs).fold(0.0, f64::max)
}

/// Asserts the two fluids agree; returns the (pressure, strain-rate, force) differences.
fn assert_same_fluid(cpu: &FluidState, gpu: &FluidState, tolerance: f64) -> [f64; 3] {
    let flipped = cpu.boundary.iter().zip(&gpu.boundary).filter(|(a, b)| a != b).count();
    assert_eq!(flipped, 0, "free-surface flags must be identical");
    let pressure = worst(cpu.pressure.iter().copied(), gpu.pressure.iter().copied(), largest(cpu.pressure.iter().copied()));
    let rate = worst(cpu.strain_rate.iter().copied(), gpu.strain_rate.iter().copied(), largest(cpu.strain_rate.iter().copied()));
    let flat = |f: &FluidState| f.force.iter().flatten().copied().collect::<Vec<f64>>();
    let (fc, fg) = (flat(cpu), flat(gpu));
    let force = worst(fc.iter().copied(), fg.iter().copied(), largest(fc.iter().copied()));
    let d = [pressure, rate, force];
    eprintln!("relative differences: pressure {pressure:.2e}, strain rate {rate:.2e}, force {force:.2e}");
    assert!(d.iter().all(|&e| e <= tolerance), "GPU vs CPU beyond {tolerance:.0e}: {d:?}");
    d
}

#[test]
fn one_step_gives_the_cpu_fluid() {
    if !gpu_available() {
        return;
    }
    let (mut cpu, mut gpu) = (cut_block(None, true, Backend::Cpu), cut_block(None, true, Backend::Gpu));
    cpu.step(1).unwrap();
    gpu.step(1).unwrap();
    assert_same_fluid(cpu.fluid().unwrap(), gpu.fluid().unwrap(), 1e-12);
}

#[test]
fn a_thousand_coupled_steps_of_a_cut_give_the_cpu_fluid() {
    if !gpu_available() {
        return;
    }
    let (mut cpu, mut gpu) = (cut_block(None, true, Backend::Cpu), cut_block(None, true, Backend::Gpu));
    cpu.step(1_000).unwrap();
    gpu.step(1_000).unwrap();
    assert!(!cpu.cracks().is_empty(), "the case must break bonds");
    let f = cpu.fluid().unwrap();
    assert!(f.pressure.iter().any(|&p| (p - AMBIENT).abs() > 1e5), "the cut must move the pore pressure");
    // The rounding differences feed back through the DEM for 1,000 steps.
    assert_same_fluid(f, gpu.fluid().unwrap(), 1e-9);
    assert_eq!(cpu.cracks().len(), gpu.cracks().len());
}

#[test]
fn a_diffusion_in_sub_steps_gives_the_cpu_fluid() {
    if !gpu_available() {
        return;
    }
    // Two explicit steps an update (the last in the second pressure buffer, copied back) and three
    // (back in the first), over 300 coupled steps of the cut.
    let probe = cut_block(None, true, Backend::Cpu);
    for (fraction, substeps) in [(0.75, 2), (1.25, 3)] {
        let k = Some(permeability_at(&probe, fraction));
        let (mut cpu, mut gpu) = (cut_block_draining(None, k, Backend::Cpu), cut_block_draining(None, k, Backend::Gpu));
        assert_eq!(cpu.fluid().unwrap().substeps(), substeps);
        cpu.step(300).unwrap();
        gpu.step(300).unwrap();
        assert_same_fluid(cpu.fluid().unwrap(), gpu.fluid().unwrap(), 1e-9);
    }
}

#[test]
fn the_papers_laplacian_and_the_cavitation_floor_in_sub_steps_give_the_cpu_fluid() {
    if !gpu_available() {
        return;
    }
    // The other branch of the shaders' Laplacian, and at 0 Pa a cut whose dilation pulls pressures
    // down to the cavitation floor, which every one of three steps an update clamps at.
    let fluid = |k: f64| {
        let mut fluid = pore_fluid(k);
        (fluid.smoothing_length, fluid.diffusion) = (2.8e-3, Diffusion::Paper);
        fluid
    };
    let probe = cut_block_in(None, Some(fluid(1e-13)), 0.0, Backend::Cpu);
    let f = fluid(permeability_at(&probe, 1.25));
    let (mut cpu, mut gpu) = (cut_block_in(None, Some(f), 0.0, Backend::Cpu), cut_block_in(None, Some(f), 0.0, Backend::Gpu));
    assert_eq!(cpu.fluid().unwrap().substeps(), 3);
    cpu.step(300).unwrap();
    gpu.step(300).unwrap();
    let clamped = cpu.fluid().unwrap().pressure.iter().filter(|&&p| p == CAVITATION_PRESSURE).count();
    assert!(clamped > 0, "the cut must reach the cavitation floor");
    assert_same_fluid(cpu.fluid().unwrap(), gpu.fluid().unwrap(), 1e-9);
}

/// A fixed lattice to be squeezed by 25 % each way in 2.5 ms: its kernel lists are rebuilt with
/// ever more neighbours, past the headroom of the first allocation.
fn squeezed(backend: Backend, capacity: (usize, usize)) -> Simulation {
    let x0 = hex_lattice(30, 20, 0.5e-3);
    let (lo, hi) = smsdem_core::neighbor::grid::bounding_box(&x0);
    let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    let rate = 100.0;
    let particles = fixed_lattice(30, 20, 0.5e-3, |q| [-rate * (q[0] - c[0]), -rate * (q[1] - c[1])]);
    let mut cfg = config(contact(1e9), None, 0.0);
    (cfg.fluid, cfg.ambient_pressure) = (Some(pore_fluid(1e-13)), AMBIENT);
    let mut sim = Simulation::new(cfg, particles, Default::default()).unwrap();
    if backend == Backend::Gpu {
        sim.use_gpu(capacity).unwrap();
    }
    sim
}

/// Steps `sim` on to the end of the squeeze.
fn squeeze(mut sim: Simulation) -> Simulation {
    let total = (2.5e-3 / sim.dt()).round() as u64;
    sim.step(total - sim.steps()).unwrap();
    sim
}

fn capacity(sim: &Simulation) -> (usize, usize) {
    sim.fluid().unwrap().gpu().unwrap().capacity()
}

#[test]
fn buffers_too_small_for_the_particles_or_their_neighbours_are_regrown() {
    if !gpu_available() {
        return;
    }
    let cpu = squeeze(squeezed(Backend::Cpu, (0, 0)));
    let n = cpu.particles().len();
    // Room for 16 particles only: the first update must reallocate for all of them.
    let small = squeeze(squeezed(Backend::Gpu, (16, 16)));
    assert!(capacity(&small).0 >= n, "{:?} for {n} particles", capacity(&small));
    assert_same_fluid(cpu.fluid().unwrap(), small.fluid().unwrap(), 1e-9);
    // Sized by the first lists, the neighbour buffer overflows at a later rebuild and is regrown.
    let mut grown = squeezed(Backend::Gpu, (0, 0));
    grown.step(1).unwrap();
    let first = capacity(&grown).1;
    let grown = squeeze(grown);
    assert!(capacity(&grown).1 > first, "the neighbour buffer must have grown: {first} -> {:?}", capacity(&grown));
    assert_same_fluid(cpu.fluid().unwrap(), grown.fluid().unwrap(), 1e-9);
}

#[test]
fn a_gpu_fault_mid_run_falls_back_to_the_cpu_and_loses_no_step() {
    if !gpu_available() {
        return;
    }
    let (mut cpu, mut gpu) = (cut_block(None, true, Backend::Cpu), cut_block(None, true, Backend::Gpu));
    cpu.step(600).unwrap();
    gpu.step(300).unwrap();
    assert!(gpu.inject_gpu_fault());
    gpu.step(300).unwrap();
    let fault = gpu.take_gpu_fault().expect("the fault is reported");
    assert!(fault.contains("injected"), "{fault}");
    assert_eq!(gpu.take_gpu_fault(), None, "reported once");
    assert_eq!(gpu.backend(), "cpu");
    // The failed update was done again on the CPU: the run is the CPU's, step for step.
    assert_eq!(gpu.steps(), cpu.steps());
    assert_same_fluid(cpu.fluid().unwrap(), gpu.fluid().unwrap(), 1e-9);
}

#[test]
fn the_gpu_path_is_deterministic_on_its_adapter() {
    if !gpu_available() {
        return;
    }
    let runs: Vec<Simulation> = (0..2)
        .map(|_| {
            let mut sim = cut_block(None, true, Backend::Gpu);
            sim.step(300).unwrap();
            sim
        })
        .collect();
    let (a, b) = (runs[0].fluid().unwrap(), runs[1].fluid().unwrap());
    assert_eq!((&a.pressure, &a.boundary, &a.force), (&b.pressure, &b.boundary, &b.force));
    assert_eq!(runs[0].particles().position, runs[1].particles().position);
}
