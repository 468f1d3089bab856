//! The same case gives bit-identical results on 1 and 2 threads: every per-particle sum is gathered
//! in a fixed order and every reduction runs over fixed chunks.

mod common;
use common::*;
use smsdem_core::Simulation;

fn cut_block_run(threads: usize, wet: bool) -> Simulation {
    let mut sim = cut_block(Some(threads), wet, Backend::Cpu);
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
    assert_identical(&cut_block_run(1, false), &cut_block_run(2, false));
}

#[test]
fn with_the_pore_fluid_one_and_two_threads_give_bit_identical_runs() {
    let (a, b) = (cut_block_run(1, true), cut_block_run(2, true));
    assert_identical(&a, &b);
    let (fa, fb) = (a.fluid().unwrap(), b.fluid().unwrap());
    assert!(fa.pressure.iter().any(|&p| p != 20e6), "the cut must move the pore pressure");
    assert_eq!((&fa.pressure, &fa.boundary, &fa.force), (&fb.pressure, &fb.boundary, &fb.force));
}
