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

#[test]
fn a_disk_sliding_round_a_corner_keeps_its_friction() {
    // A disk held to a prescribed velocity slides left along the top face, pressed into it by
    // 1 % of its radius, and on round the corner at the origin: it passes from the face to the
    // vertex within one contact. Sliding all the way, the friction on it must stay at mu times the
    // normal force and oppose the slide; a shear spring that started afresh on the vertex gave
    // nearly none there.
    let (overlap, v, mu) = (0.01 * R, 0.1, 0.5);
    let particles = ParticleInput {
        position: vec![[0.2 * R, R - overlap]],
        radius: vec![R],
        velocity: Some(vec![[-v, 0.0]]),
        fixed: Some(vec![true]),
        ..Default::default()
    };
    let mut sim = build(config(contact(MODULUS), None, 0.0), particles, BondInput::default());
    let square = vec![[0.0, 0.0], [SIDE, 0.0], [SIDE, -SIDE], [0.0, -SIDE]];
    sim.add_wall(Wall::new(square, [0.0, 0.0], mu).unwrap());
    let (mut on_face, mut on_vertex) = (0, 0);
    while sim.particles().position[0][0] > -0.2 * R {
        let x = sim.particles().position[0]; // where this step's forces are found
        sim.step(1).unwrap();
        if sim.wall_contacts().is_empty() || x[0] > 0.15 * R {
            continue; // not touching, or the slide has not yet built up the friction
        }
        // Force on the disk, and its normal and tangential parts about the closest point.
        let w = sim.walls()[0].force;
        let f = [-w[0], -w[1]];
        let c = if x[0] > 0.0 { [x[0], 0.0] } else { [0.0, 0.0] };
        let d = ((x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2)).sqrt();
        let n = [(x[0] - c[0]) / d, (x[1] - c[1]) / d];
        let fn_ = f[0] * n[0] + f[1] * n[1];
        let ft = [f[0] - fn_ * n[0], f[1] - fn_ * n[1]];
        let slide = [-v - (-v * n[0]) * n[0], -(-v * n[0]) * n[1]]; // the disk's tangential velocity
        assert!(
            (ft[0].hypot(ft[1]) / (mu * fn_) - 1.0).abs() < 1e-6 && ft[0] * slide[0] + ft[1] * slide[1] < 0.0,
            "at x = {:.4e} m (on the {}): friction {ft:?} N/m, normal {fn_:.4e} N/m",
            x[0],
            if x[0] > 0.0 { "face" } else { "vertex" }
        );
        if x[0] > 0.0 {
            on_face += 1;
        } else {
            on_vertex += 1;
        }
    }
    assert!(on_face > 10 && on_vertex > 10, "steps on the face {on_face}, on the vertex {on_vertex}");
}
