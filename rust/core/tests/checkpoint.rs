//! A run continued from a checkpoint is the uninterrupted run, bit for bit; damaged files are refused.

mod common;
use common::*;
use smsdem_core::{BondStrength, ParticleInput, Simulation, Wall};

const R: f64 = 0.5e-3;

/// A wet bonded block of permeability `k` (m^2), fixed at its base, cut by a wedge: contacts with
/// shear history, bonds breaking, the fluid and the wall all in play; `drain`: its cracks drain to
/// the sea.
fn cutting_block(k: f64, drain: bool) -> Simulation {
    let (x, _) = hex_block(40, 15, R);
    let n = x.len();
    let fixed = x.iter().map(|q| q[1] < R).collect();
    let particles = ParticleInput { radius: vec![R; n], fixed: Some(fixed), position: x.clone(), ..Default::default() };
    let bonds = bond_all(&x, &vec![R; n], 1e-9, BondStrength { tensile: 5e6, cohesion: 5e6 });
    let mut cfg = config(contact(1e9), Some(bond_law(1e10, 1.0)), 0.1);
    let fluid = smsdem_core::fluid::PoreFluid { crack_drainage: drain, ..pore_fluid(k) };
    (cfg.fluid, cfg.ambient_pressure, cfg.record_interval) = (Some(fluid), 20e6, 10);
    let mut sim = Simulation::new(cfg, particles, bonds).unwrap();
    let top = x.iter().map(|q| q[1]).fold(0.0, f64::max) + R;
    let tip = [-R, top - 3.0 * R];
    sim.add_wall(Wall::new(vec![tip, [tip[0] - 2e-3, tip[1] + 8e-3], [tip[0] - 8e-3, tip[1] + 2e-3]], [2.0, 0.0], 0.5).unwrap());
    sim
}

/// Positions, velocities, pore pressures, the ledger's terms, the wall force and the crack count,
/// as bits.
fn fingerprint(sim: &Simulation) -> Vec<u64> {
    let p = sim.particles();
    let e = sim.energy();
    let ledger = [e.kinetic, e.strain_contact, e.strain_bond, e.damping, e.friction, e.bond_break, e.boundary_work, e.fluid_work];
    let values =
        p.position.iter().chain(&p.velocity).flatten().chain(&sim.fluid().unwrap().pressure).chain(&ledger).chain(&sim.walls()[0].force);
    values.map(|v| v.to_bits()).chain([sim.cracks().len() as u64]).collect()
}

#[test]
fn a_run_continued_from_a_checkpoint_is_bit_identical() {
    continues_bit_identically(1e-15, false, 1);
}

#[test]
fn a_run_whose_cracks_drain_continues_bit_identically() {
    // The crack networks, and which the sea has reached, are saved: drained grains stay held.
    continues_bit_identically(1e-15, true, 1);
}

#[test]
fn a_run_whose_diffusion_takes_several_steps_an_update_continues_bit_identically() {
    // The damped weights the later steps reuse are not saved: the first pass after loading
    // forms them again.
    let k = permeability_at(&cutting_block(0.0, false), 1.2);
    continues_bit_identically(k, false, 3);
}

fn continues_bit_identically(k: f64, drain: bool, substeps: u32) {
    let mut straight = cutting_block(k, drain);
    assert_eq!(straight.fluid().unwrap().substeps(), substeps);
    straight.step(1500).unwrap();
    let drained = straight.fluid().unwrap().cracks().drained_count();
    assert_eq!(drained > 0, drain, "{drained} grains drained");
    let mut bytes = Vec::new();
    straight.save_checkpoint(&mut bytes).unwrap();
    straight.step(1500).unwrap();

    let mut resumed = Simulation::load_checkpoint(&mut bytes.as_slice()).unwrap();
    assert_eq!(resumed.steps(), 1500);
    assert_eq!(resumed.fluid().unwrap().substeps(), substeps);
    resumed.step(1500).unwrap();
    assert_eq!(fingerprint(&resumed), fingerprint(&straight));
    assert!(!straight.cracks().is_empty(), "the case must break bonds to test the crack log");
    assert_eq!(resumed.wall_history(0).unwrap().force, straight.wall_history(0).unwrap().force);
}

#[test]
fn a_damaged_checkpoint_is_refused_with_a_reason() {
    let sim = cutting_block(1e-15, false);
    let mut bytes = Vec::new();
    sim.save_checkpoint(&mut bytes).unwrap();
    let refused = |b: &[u8]| Simulation::load_checkpoint(&mut &b[..]).err().expect("must be refused").to_string();
    assert!(refused(&bytes[..bytes.len() / 2]).contains("truncated"));
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 0x40;
    assert!(refused(&flipped).contains("checksum"));
    assert!(refused(b"not a checkpoint at all").contains("SMSDEMCK"));
    let mut future = bytes.clone();
    future[8] = 99;
    assert!(refused(&future).contains("version 99"));
}
