//! A bonded pair held and pulled apart (or sheared) at constant speed breaks when the bond stress
//! reaches its strength, at the time physics.md section 7 gives, and the crack log says so.

mod common;
use common::*;
use smsdem_core::{BondInput, BondStrength, CrackMode, ParticleInput, Simulation};

const R: f64 = 1e-3;
const MODULUS: f64 = 10e9;
const STRENGTH: BondStrength = BondStrength { tensile: 10e6, cohesion: 5e6 };

fn held_pair(velocity_j: [f64; 2], stiffness_ratio: f64) -> Simulation {
    let particles = ParticleInput {
        position: vec![[0.0, 0.0], [2.0 * R, 0.0]],
        radius: vec![R, R],
        velocity: Some(vec![[0.0, 0.0], velocity_j]),
        fixed: Some(vec![true, true]),
        ..Default::default()
    };
    let bonds = BondInput { pairs: vec![[0, 1]], strength: vec![STRENGTH] };
    build(config(contact(1e9), Some(bond_law(MODULUS, stiffness_ratio)), 0.0), particles, bonds)
}

fn run_until_broken(sim: &mut Simulation) {
    for _ in 0..1_000_000 {
        if !sim.cracks().is_empty() {
            return;
        }
        sim.step(1).unwrap();
    }
    panic!("the bond never broke");
}

#[test]
fn pulled_bond_breaks_in_tension_at_its_strength() {
    let v = 1e-3;
    let mut sim = held_pair([v, 0.0], 1.0);
    run_until_broken(&mut sim);
    let crack = sim.cracks()[0];
    let expected = STRENGTH.tensile * 2.0 * R / (MODULUS * v);
    assert_eq!(crack.mode, CrackMode::Tensile);
    assert!((crack.time - expected).abs() <= sim.dt(), "broke at {:.6e} s, expected {expected:.6e} s", crack.time);
    assert_eq!((crack.i, crack.j), (0, 1));
    // The contact point sits mid-gap at the end of the breaking step: the pair has opened by v (t + dt).
    assert!((crack.position[0] - (R + 0.5 * v * (crack.time + sim.dt()))).abs() < 1e-12 && crack.position[1].abs() < 1e-12);
    assert!((crack.normal[0] - 1.0).abs() < 1e-12);
    assert!(!sim.bonds()[0].intact);
    assert_eq!(sim.cracks().len(), 1);
}

#[test]
fn sheared_bond_breaks_in_shear_at_its_cohesion() {
    let v = 1e-3;
    let kratio = 2.0;
    let mut sim = held_pair([0.0, v], kratio);
    run_until_broken(&mut sim);
    let crack = sim.cracks()[0];
    let expected = STRENGTH.cohesion * 2.0 * R * kratio / (MODULUS * v);
    assert_eq!(crack.mode, CrackMode::Shear);
    assert!((crack.time - expected).abs() <= sim.dt(), "broke at {:.6e} s, expected {expected:.6e} s", crack.time);
    assert_eq!(crack.step as f64, (crack.time / sim.dt()).round());
}

#[test]
fn a_broken_bond_carries_nothing_and_its_energy_is_booked() {
    let mut sim = held_pair([1e-3, 0.0], 1.0);
    run_until_broken(&mut sim);
    let e = sim.energy();
    assert_eq!(e.strain_bond, 0.0);
    // The bond stored Fn^2 / (2 kn) at failure, Fn = sigma_c Ab (within one step's increment).
    let g = sim.bonds()[0].geometry;
    let stored = (STRENGTH.tensile * g.area).powi(2) / (2.0 * g.kn);
    assert!((e.bond_break / stored - 1.0).abs() < 0.01);
    sim.step(10).unwrap();
    assert_eq!(sim.particles().force[1], [0.0, 0.0]);
}

#[test]
fn a_bond_installed_across_a_gap_wider_than_the_skin_still_holds_and_breaks() {
    // The pair is 4 radii apart, far beyond the default skin (R/4): the bond keeps it in the pair
    // list, stress-free at installation, and it breaks at the same time as a touching pair's.
    let v = 1e-3;
    let particles = ParticleInput {
        position: vec![[0.0, 0.0], [6.0 * R, 0.0]],
        radius: vec![R, R],
        velocity: Some(vec![[0.0, 0.0], [v, 0.0]]),
        fixed: Some(vec![true, true]),
        ..Default::default()
    };
    let bonds = BondInput { pairs: vec![[1, 0]], strength: vec![STRENGTH] };
    let mut sim = build(config(contact(1e9), Some(bond_law(MODULUS, 1.0)), 0.0), particles, bonds);
    assert_eq!((sim.bonds()[0].i, sim.bonds()[0].j), (0, 1), "bonds are stored with i < j");
    sim.step(100).unwrap();
    assert!(sim.bonds()[0].load.normal > 0.0 && sim.particles().force[1][0] < 0.0, "the bond pulls j back");
    run_until_broken(&mut sim);
    let expected = STRENGTH.tensile * 2.0 * R / (MODULUS * v);
    assert!((sim.cracks()[0].time - expected).abs() <= sim.dt());
}
