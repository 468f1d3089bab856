//! A disk meets a wall at its closest feature: near a convex corner it is pushed by the face or by
//! the corner, never by both, so the force is continuous as it passes from one to the other and
//! the energy ledger holds through the passage.

mod common;
use common::*;
use smsdem_core::{BondInput, ParticleInput, Simulation, Wall};

const R: f64 = 1e-3;
const MODULUS: f64 = 1e8;
/// Side of the square wall, m: its top-left corner is at the origin.
const SIDE: f64 = 0.01;

/// A frictionless, undamped disk of radius R at `x` moving at `v` beside a fixed square wall
/// occupying [0, SIDE] x [-SIDE, 0].
fn disk_by_a_corner(x: [f64; 2], v: [f64; 2], dt_fraction: f64) -> Simulation {
    let particles = ParticleInput { position: vec![x], radius: vec![R], velocity: Some(vec![v]), ..Default::default() };
    let probe = build(config(contact(MODULUS), None, 0.0), particles.clone(), BondInput::default());
    let mut cfg = config(contact(MODULUS), None, 0.0);
    cfg.dt = Some(probe.critical_dt() * dt_fraction);
    let mut sim = build(cfg, particles, BondInput::default());
    let square = vec![[0.0, 0.0], [SIDE, 0.0], [SIDE, -SIDE], [0.0, -SIDE]];
    sim.add_wall(Wall::new(square, [0.0, 0.0], 0.0).unwrap());
    sim
}

fn force_after_one_step(x: [f64; 2]) -> [f64; 2] {
    let mut sim = disk_by_a_corner(x, [0.0, 0.0], 0.5);
    sim.step(1).unwrap();
    sim.particles().force[0]
}

#[test]
fn a_disk_beside_a_convex_corner_is_pushed_by_the_face_alone() {
    let overlap = 0.01 * R;
    // Particle-wall stiffness, kn = 2 t E*.
    let kn = 2.0 * MODULUS;
    // Centre just below the corner's height, so the left face's foot is inside that face and the
    // corner is only as close as the face: the face alone must push, with kn times the overlap.
    for y in [-1e-9, -1e-6, -0.1 * R] {
        let f = force_after_one_step([-(R - overlap), y]);
        assert!((f[0] / (-kn * overlap) - 1.0).abs() < 1e-6 && f[1].abs() < 1e-9 * kn * overlap, "y = {y}: force {f:?}");
    }
    // Centre just above it: the corner pushes, along the line from the corner to the centre, with
    // a force of the same size as the face's just below.
    let f = force_after_one_step([-(R - overlap), 1e-9]);
    assert!((f[0].hypot(f[1]) / (kn * overlap) - 1.0).abs() < 1e-6, "force {f:?}");
}

#[test]
fn a_disk_sliding_off_a_corner_onto_the_face_keeps_its_energy() {
    // The disk comes down beside the left face and drifts into it: it meets the corner from above
    // and, within the same contact, passes below the corner's height onto the face. Frictionless and
    // undamped, nothing may be gained or lost on the way; the energy the contact takes up is that of
    // the drift, 1/2 m vx^2, and the ledger must hold to 1 % of it.
    let (vx, vy) = (0.1, -2.0);
    let mut sim = disk_by_a_corner([-(R + 2e-6), 0.05 * R], [vx, vy], 0.01);
    let drift = 0.5 * sim.particles().mass[0] * vx * vx;
    let e0 = sim.energy().balance();
    let (mut on_corner, mut on_face) = (false, false);
    for _ in 0..20_000 {
        sim.step(1).unwrap();
        let y = sim.particles().position[0][1];
        let touching = !sim.wall_contacts().is_empty();
        on_corner |= touching && y > 0.0;
        on_face |= touching && y < 0.0;
        let e = sim.energy();
        assert!(
            (e.balance() - e0).abs() < 0.01 * drift,
            "at y = {y:.4e} m the balance moved by {:.3e} J/m, the drift's energy is {drift:.3e}",
            e.balance() - e0
        );
    }
    assert!(on_corner && on_face, "the disk must touch the corner and then the face (on the corner {on_corner}, on the face {on_face})");
}
