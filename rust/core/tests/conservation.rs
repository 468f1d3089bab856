//! Conservation: a free bonded cluster keeps its momentum to round-off; without damping the energy
//! ledger balances within 0.5 % over a long run (0.35 % measured: the velocity-Verlet energy
//! oscillates by O(dt^2) and does not drift); with damping, friction, breakage and a moving wall
//! every joule supplied is found stored or dissipated.

mod common;
use common::*;
use smsdem_core::{BondStrength, ParticleInput, Simulation, Wall};

const R: f64 = 1e-3;

fn spinning_cluster(damping: f64) -> Simulation {
    let x = hex_lattice(12, 12, R);
    let r: Vec<f64> = x.iter().enumerate().map(|(k, _)| R * (0.98 + 0.02 * (k % 3) as f64 / 2.0)).collect();
    let mut seed = 3;
    let v: Vec<[f64; 2]> = x.iter().map(|_| [0.05 * (lcg(&mut seed) - 0.5), 0.05 * (lcg(&mut seed) - 0.5)]).collect();
    let bonds = bond_all(&x, &r, 0.05 * R, BondStrength { tensile: 1e12, cohesion: 1e12 });
    let particles = ParticleInput { position: x, radius: r, velocity: Some(v), ..Default::default() };
    // Frictionless contacts: nothing dissipates, so kinetic and elastic energy must add up.
    let law = smsdem_core::LinearContact { friction: 0.0, ..contact(1e9) };
    build(config(law, Some(bond_law(5e9, 1.5)), damping), particles, bonds)
}

#[test]
fn free_cluster_conserves_momentum() {
    let mut sim = spinning_cluster(0.0);
    let p0 = momentum(&sim);
    let scale: f64 = sim.particles().mass.iter().sum::<f64>() * 0.05;
    sim.step(5_000).unwrap();
    let p1 = momentum(&sim);
    assert!((p1[0] - p0[0]).abs() < 1e-12 * scale && (p1[1] - p0[1]).abs() < 1e-12 * scale, "{p0:?} -> {p1:?}");
}

#[test]
fn undamped_energy_ledger_balances_over_a_long_run() {
    let mut sim = spinning_cluster(0.0);
    sim.step(1).unwrap();
    let e0 = sim.energy().balance();
    for _ in 0..40 {
        sim.step(1_000).unwrap();
        let e = sim.energy();
        assert!((e.balance() / e0 - 1.0).abs() < 5e-3, "balance {:.6e} J/m, initially {e0:.6e}: {e:?}", e.balance());
    }
    let e = sim.energy();
    assert!(e.strain_bond > 0.1 * e0 && e.kinetic > 0.1 * e0, "energy must move between forms: {e:?}");
    assert_eq!((e.friction, e.damping), (0.0, 0.0));
}

#[test]
fn supplied_work_is_stored_or_dissipated_with_damping_friction_and_breakage() {
    let x = hex_lattice(30, 12, R);
    let r = vec![R; x.len()];
    let fixed = x.iter().map(|p| p[1] < R).collect();
    let bonds = bond_all(&x, &r, 1e-9, BondStrength { tensile: 2e6, cohesion: 2e6 });
    let particles = ParticleInput { position: x, radius: r, fixed: Some(fixed), ..Default::default() };
    let mut sim = build(config(contact(1e9), Some(bond_law(5e9, 1.5)), 0.3), particles, bonds);
    // A wedge-like tool moving into the upper-left corner of the block.
    let top = 11.0 * 3f64.sqrt() * R;
    let tool = vec![[-2.0 * R, top - 3.0 * R], [-2.0 * R, top + 5.0 * R], [-12.0 * R, top + 5.0 * R]];
    sim.add_wall(Wall::new(tool, [2.0, 0.0], 0.3).unwrap());
    sim.step(6_000).unwrap();
    let e = sim.energy();
    assert!(!sim.cracks().is_empty(), "the tool must break bonds");
    assert!(e.boundary_work > 0.0 && e.damping > 0.0 && e.friction > 0.0 && e.bond_break > 0.0, "{e:?}");
    // 1.9e-4 measured: what is left is the step's discrete work and dissipation against the
    // energies read at its end, O(dt) of each contact's loading.
    assert!(e.balance().abs() < 1e-3 * e.boundary_work, "balance {:.4e} J/m of {:.4e} supplied: {e:?}", e.balance(), e.boundary_work);
}

#[test]
fn a_wall_placed_into_particles_books_their_overlap_energy_as_work() {
    let x = hex_lattice(10, 4, R);
    let r = vec![R; x.len()];
    let particles = ParticleInput { position: x, radius: r, ..Default::default() };
    let mut sim = build(config(contact(1e9), None, 0.0), particles, Default::default());
    let e0 = sim.energy().balance();
    // A floor 0.1 R above the bottom row's lowest point: ten disks overlap it by 0.1 R.
    sim.add_wall(Wall::new(vec![[-1.0, -0.9 * R], [1.0, -0.9 * R]], [0.0, 0.0], 0.0).unwrap());
    let kn = 2.0 * 1e9;
    let supplied = sim.energy().boundary_work;
    assert!((supplied / (10.0 * 0.5 * kn * (0.1 * R).powi(2)) - 1.0).abs() < 1e-9);
    sim.step(1).unwrap();
    assert!((sim.energy().balance() - e0).abs() < 1e-3 * supplied, "{:?}", sim.energy());
}
