//! The same case gives bit-identical results on 1 and 2 threads: every per-particle sum is gathered
//! in a fixed order and every reduction runs over fixed chunks.

mod common;
use common::*;
use smsdem_core::Simulation;

fn cut_block_run(threads: usize, wet: bool) -> Simulation {
    run(cut_block(Some(threads), wet, Backend::Cpu))
}

fn run(mut sim: Simulation) -> Simulation {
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
    assert_same_fluid_runs(cut_block_run(1, true), cut_block_run(2, true));
}

#[test]
fn with_the_diffusion_in_three_steps_an_update_one_and_two_threads_give_bit_identical_runs() {
    let k = Some(permeability_at(&cut_block(None, true, Backend::Cpu), 1.2));
    let on = |threads| run(cut_block_draining(Some(threads), k, Backend::Cpu));
    let (a, b) = (on(1), on(2));
    assert_eq!(a.fluid().unwrap().substeps(), 3);
    assert_same_fluid_runs(a, b);
}

fn assert_same_fluid_runs(a: Simulation, b: Simulation) {
    assert_identical(&a, &b);
    let (fa, fb) = (a.fluid().unwrap(), b.fluid().unwrap());
    assert!(fa.pressure.iter().any(|&p| p != 20e6), "the cut must move the pore pressure");
    assert_eq!((&fa.pressure, &fa.boundary, &fa.force), (&fb.pressure, &fb.boundary, &fb.force));
}

#[test]
fn a_run_switched_to_another_thread_count_midway_gives_the_same_numbers() {
    let straight = cut_block_run(1, false);
    let mut switched = cut_block(Some(2), false, Backend::Cpu);
    switched.step(400).unwrap();
    switched.set_threads(None).unwrap();
    switched.step(300).unwrap();
    switched.set_threads(Some(1)).unwrap();
    switched.step(300).unwrap();
    assert_eq!(switched.config().threads, Some(1));
    assert_identical(&straight, &switched);
    assert!(switched.set_threads(Some(0)).is_err());
}
