//! Head-on collision of two equal disks (physics.md section 7): contact time pi sqrt(m_eff/kn) and
//! restitution 1 without damping; restitution sqrt((1 - alpha)/(1 + alpha)) with local damping.

mod common;
use common::*;
use smsdem_core::{BondInput, ParticleInput};

const R: f64 = 1e-3;
const MODULUS: f64 = 1e8;

/// Runs two disks approaching at `speed` each until they separate; returns (relative speed after /
/// before, contact duration in s).
fn collide(alpha: f64, speed: f64) -> (f64, f64) {
    let particles = ParticleInput {
        position: vec![[-R - 1e-6, 0.0], [R + 1e-6, 0.0]],
        radius: vec![R, R],
        velocity: Some(vec![[speed, 0.0], [-speed, 0.0]]),
        ..Default::default()
    };
    let probe = build(config(contact(MODULUS), None, alpha), particles.clone(), BondInput::default());
    // Resolve the contact with hundreds of steps: near the critical step the discrete answer is off.
    let mut cfg = config(contact(MODULUS), None, alpha);
    cfg.dt = Some(probe.critical_dt() / 100.0);
    let mut sim = build(cfg, particles, BondInput::default());
    let (mut touching_steps, mut touched) = (0u64, false);
    for _ in 0..100_000 {
        sim.step(1).unwrap();
        let in_contact = sim.contacts().iter().any(|c| c.normal > 0.0);
        touching_steps += in_contact as u64;
        touched |= in_contact;
        if touched && !in_contact {
            break;
        }
    }
    assert!(touched, "the disks never met");
    let v = &sim.particles().velocity;
    ((v[1][0] - v[0][0]) / (2.0 * speed), touching_steps as f64 * sim.dt())
}

#[test]
fn undamped_collision_keeps_energy_and_lasts_half_a_period() {
    let (e, duration) = collide(0.0, 0.1);
    // Leapfrog keeps a linear spring's energy to O(dt^2): 2e-6 off at a hundredth of the critical step.
    assert!((e - 1.0).abs() < 2e-5, "restitution {e}");
    let m = smsdem_core::state::disk_mass(DENSITY, R);
    let kn = MODULUS; // kn = 2 min(R) t E* / (2 R)
    let expected = std::f64::consts::PI * (0.5 * m / kn).sqrt();
    assert!((duration / expected - 1.0).abs() < 0.01, "contact lasted {duration:.4e} s, expected {expected:.4e} s");
}

#[test]
fn local_damping_gives_the_analytic_restitution() {
    for alpha in [0.1, 0.3, 0.5, 0.7] {
        let (e, _) = collide(alpha, 0.1);
        let expected = ((1.0 - alpha) / (1.0 + alpha)).sqrt();
        // The damping's sign turns with the velocity within a step, an O(dt) error: 2e-6 at 0.1 to
        // 1.7e-4 at 0.7, here at a hundredth of the critical step.
        assert!((e / expected - 1.0).abs() < 5e-4, "alpha {alpha}: restitution {e}, expected {expected}");
    }
}
