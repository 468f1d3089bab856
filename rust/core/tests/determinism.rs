//! The same case gives bit-identical results on 1 and 2 threads: every per-particle sum is gathered
//! in a fixed order and every reduction runs over fixed chunks.

mod common;
use common::*;
use smsdem_core::{BondStrength, ParticleInput, Simulation, Wall};

fn cut_block(threads: usize, wet: bool) -> Simulation {
    let r0 = 1e-3;
    let x = hex_lattice(60, 40, r0);
    let mut seed = 11;
    let r: Vec<f64> = x.iter().map(|_| r0 * (0.9 + 0.1 * lcg(&mut seed))).collect();
    let fixed = x.iter().map(|p| p[1] < r0).collect();
    let bonds = bond_all(&x, &r, 0.25 * r0, BondStrength { tensile: 1e6, cohesion: 1e6 });
    let particles = ParticleInput { position: x, radius: r, fixed: Some(fixed), ..Default::default() };
    let mut cfg = config(contact(1e9), Some(bond_law(5e9, 1.5)), 0.2);
    cfg.threads = Some(threads);
    if wet {
        let mut fluid = pore_fluid(1e-13);
        fluid.smoothing_length = 2.8e-3; // these disks are 1 mm: twice the paper's kernel
        (cfg.fluid, cfg.ambient_pressure) = (Some(fluid), 20e6);
    }
    let mut sim = build(cfg, particles, bonds);
    let top = 39.0 * 3f64.sqrt() * r0;
    sim.add_wall(Wall::new(vec![[-1e-3, top - 6e-3], [-1e-3, top + 5e-3], [-20e-3, top + 5e-3]], [5.0, 0.0], 0.3).unwrap());
    sim.step(1_000).unwrap();
    sim
}

fn assert_identical(a: &Simulation, b: &Simulation) {
    assert!(a.particles().len() > 2 * 1024, "the case must span several parallel chunks");
    assert!(!a.cracks().is_empty(), "the case must break bonds");
    assert_eq!(a.particles().position, b.particles().position);
    assert_eq!(a.particles().angular_velocity, b.particles().angular_velocity);
    assert_eq!(a.cracks(), b.cracks());
    assert_eq!(a.walls()[0].force, b.walls()[0].force);
    assert_eq!(a.energy(), b.energy());
}

#[test]
fn one_and_two_threads_give_bit_identical_runs() {
    assert_identical(&cut_block(1, false), &cut_block(2, false));
}

#[test]
fn with_the_pore_fluid_one_and_two_threads_give_bit_identical_runs() {
    let (a, b) = (cut_block(1, true), cut_block(2, true));
    assert_identical(&a, &b);
    let (fa, fb) = (a.fluid().unwrap(), b.fluid().unwrap());
    assert!(fa.pressure.iter().any(|&p| p != 20e6), "the cut must move the pore pressure");
    assert_eq!((&fa.pressure, &fa.boundary, &fa.force), (&fb.pressure, &fb.boundary, &fb.force));
}
