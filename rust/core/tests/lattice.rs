//! A bonded hexagonal lattice pulled slowly by its end columns (contacts open, bonds only) has the
//! lattice's analytic plane Young's modulus and Poisson's ratio (physics.md section 7):
//! E = 2 sqrt(3) kn (kn + ks)/(3 kn + ks), nu = (kn - ks)/(3 kn + ks), kn = kbn Ab per bond.
//!
//! The strain is affine even at the free top and bottom: with sigma_yy = 0 each diagonal bond
//! carries no y force, so the edge particles are in balance. A vertical section then cuts one
//! horizontal bond per row, F_h = 2 R kn eps, but one diagonal per layer between rows, F_d =
//! 2 R eps (kn (1 - 3 nu) + 3 ks (1 + nu)) / 8: ROWS - 1 of them. A strip of ROWS rows, each of
//! height sqrt(3) R, is softer than the bulk by the factor 1 - F_d / (ROWS (F_h + F_d)): 1.5 % for
//! 15 rows. Measured within 5e-5 of it, and nu within 1e-4 (what is left of the settling and of
//! the strain's second order), so 0.1 % is asked.

mod common;
use common::*;
use smsdem_core::{BondStrength, ParticleInput};

const R: f64 = 1e-3;
const COLS: usize = 101;
const ROWS: usize = 15;

fn column_mean_x(x: &[[f64; 2]], col: usize) -> f64 {
    (0..ROWS).map(|row| x[row * COLS + col][0]).sum::<f64>() / ROWS as f64
}

/// Height of the lattice over its middle columns, from the mean y of its top and bottom rows.
fn height(x: &[[f64; 2]]) -> f64 {
    let mean_y = |row: usize| (30..=70).map(|c| x[row * COLS + c][1]).sum::<f64>() / 41.0;
    mean_y(ROWS - 1) - mean_y(0)
}

#[test]
fn lattice_modulus_and_poisson_ratio_match_the_analytic_values() {
    let (eb, kratio) = (1e9, 2.0);
    let x0 = hex_lattice(COLS, ROWS, R);
    let r = vec![R; x0.len()];
    let grip = |x: &[f64; 2]| x[0] < 2.5 * R || x[0] > 2.0 * R * (COLS - 1) as f64 - 1.5 * R;
    let right = |x: &[f64; 2]| x[0] > R * COLS as f64;
    let fixed: Vec<bool> = x0.iter().map(grip).collect();
    let strong = BondStrength { tensile: 1e12, cohesion: 1e12 };
    let bonds = bond_all(&x0, &r, 1e-9, strong);
    assert_eq!(bonds.pairs.len(), 3 * COLS * ROWS - 2 * COLS - 2 * ROWS + 1);
    let particles = ParticleInput { position: x0.clone(), radius: r.clone(), fixed: Some(fixed.clone()), ..Default::default() };
    let mut sim = build(config(contact(1e9), Some(bond_law(eb, kratio)), 0.7), particles, bonds);

    // Pull the right grip to a strain of about 1e-4, slowly, then hold it and let the lattice settle.
    let (strain, ramp_steps) = (1e-4, 20_000u64);
    let length = x0.last().unwrap()[0];
    let speed = strain * length / (ramp_steps as f64 * sim.dt());
    let pull = |on: bool| x0.iter().map(|x| if on && right(x) { [speed, 0.0] } else { [0.0, 0.0] }).collect();
    sim.set_velocities(pull(true)).unwrap();
    sim.step(ramp_steps).unwrap();
    sim.set_velocities(pull(false)).unwrap();
    sim.step(20_000).unwrap();

    let x = &sim.particles().position;
    let eps_x = (column_mean_x(x, 70) - column_mean_x(x, 30)) / (column_mean_x(&x0, 70) - column_mean_x(&x0, 30)) - 1.0;
    let eps_y = height(x) / height(&x0) - 1.0;
    let p = sim.particles();
    let tension: f64 = (0..p.len()).filter(|&q| fixed[q] && right(&x0[q])).map(|q| -p.force[q][0]).sum();
    let stress = tension / (ROWS as f64 * 3f64.sqrt() * R);
    let (kn, ks) = (eb, eb / kratio); // kbn Ab = Eb / (2 R) * 2 R t
    let young = 2.0 * 3f64.sqrt() * kn * (kn + ks) / (3.0 * kn + ks);
    let poisson = (kn - ks) / (3.0 * kn + ks);
    let diagonal = (kn * (1.0 - 3.0 * poisson) + 3.0 * ks * (1.0 + poisson)) / 8.0;
    let strip = young * (1.0 - diagonal / (ROWS as f64 * (kn + diagonal)));
    let contact_force: f64 = sim.contacts().iter().map(|c| c.normal).sum();
    assert!(contact_force < 1e-6 * tension, "contacts must stay open: {contact_force:.3e} N/m of {tension:.3e}");
    assert!((stress / eps_x / strip - 1.0).abs() < 1e-3, "E = {:.6e} Pa, analytic {strip:.6e} Pa ({young:.4e} Pa in bulk)", stress / eps_x);
    assert!((-eps_y / eps_x / poisson - 1.0).abs() < 1e-3, "nu = {:.6}, analytic {poisson:.6}", -eps_y / eps_x);
}
