//! A bonded pair held and pulled apart, sheared or bent at constant speed breaks when the bond stress
//! reaches its strength, at the time physics.md section 7 gives, and the crack log says so; a free
//! pair bent and let go rocks at the frequency its bending stiffness gives.

mod common;
use common::*;
use smsdem_core::{BondInput, BondStrength, Config, CrackMode, LinearContact, ParallelBond, ParticleInput, Simulation};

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

/// A touching bonded pair whose disks spin at -w and +w: the contact point does not slide (each
/// surface moves by w R the same way), so the bond is bent and neither stretched nor sheared.
fn counter_rotated_pair(w: f64, moment_factor: f64, fixed: bool, dt: Option<f64>) -> Simulation {
    let particles = ParticleInput {
        position: vec![[0.0, 0.0], [2.0 * R, 0.0]],
        radius: vec![R, R],
        angular_velocity: Some(vec![-w, w]),
        fixed: Some(vec![fixed, fixed]),
        ..Default::default()
    };
    let bonds = BondInput { pairs: vec![[0, 1]], strength: vec![STRENGTH] };
    let law = ParallelBond { moment_factor, ..bond_law(MODULUS, 1.0) };
    build(Config { dt, ..config(contact(1e9), Some(law), 0.0) }, particles, bonds)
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
    // The contact point sits mid-gap where the bond broke, at the breaking step's start: the pair has
    // opened by v t there, and the step's motion opens it by v dt more.
    assert!((crack.position[0] - (R + 0.5 * v * crack.time)).abs() < 1e-12 && crack.position[1].abs() < 1e-12);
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
    // The bond stored Fn^2 / (2 kn) at failure, Fn = sigma_c Ab within one step's increment: Fn
    // grows linearly in time, so past its strength by at most dt / t of it, and the energy by 2 dt / t.
    let g = sim.bonds()[0].geometry;
    let stored = (STRENGTH.tensile * g.area).powi(2) / (2.0 * g.kn);
    let within = 2.0 * sim.dt() / sim.cracks()[0].time;
    assert!(within < 1e-3 && (e.bond_break / stored - 1.0).abs() <= within, "{} of {stored}", e.bond_break);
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

#[test]
fn bent_bond_carries_kbn_ib_per_radian_and_breaks_in_tension_when_beta_m_rb_over_ib_reaches_sigma_c() {
    // The disks turn apart at 2w, so M = -kbn Ib 2w t; it breaks when beta |M| Rb / Ib = sigma_c,
    // at t = sigma_c / (2 w beta Rb kbn) = sigma_c / (w beta E) with kbn = E / 2R and Rb = R.
    let w = 1.0;
    for beta in [1.0, 0.5] {
        let mut sim = counter_rotated_pair(w, beta, true, None);
        sim.step(50).unwrap();
        let (b, t) = (sim.bonds()[0], sim.time());
        assert!(b.intact);
        assert_eq!((b.load.normal, b.load.shear), (0.0, 0.0), "pure bending");
        let expected = -b.geometry.km * 2.0 * w * t;
        assert!((b.load.moment / expected - 1.0).abs() < 1e-12, "M = {:e}, kbn Ib 2w t = {expected:e}", b.load.moment);
        assert!((b.geometry.km - MODULUS / (2.0 * R) * 2.0 / 3.0 * R.powi(3)).abs() < 1e-9 * b.geometry.km);
        let torque = &sim.particles().torque;
        assert_eq!((torque[0], torque[1]), (-b.load.moment, b.load.moment), "the bond turns each disk back");
        run_until_broken(&mut sim);
        let crack = sim.cracks()[0];
        let expected = STRENGTH.tensile / (w * beta * MODULUS);
        assert_eq!(crack.mode, CrackMode::Tensile);
        assert!((crack.time - expected).abs() <= sim.dt(), "beta {beta}: broke at {:.6e} s, expected {expected:.6e} s", crack.time);
    }
}

#[test]
fn a_free_bent_pair_rocks_at_the_frequency_of_its_bending_stiffness() {
    // I theta_j'' = -km (theta_j - theta_i) and the opposite for i: the spins' difference oscillates
    // at Omega = sqrt(2 km / I), each disk's angle as (w / Omega) sin(Omega t). The time step is a
    // fiftieth of the critical one so that the leapfrog's phase error, (Omega dt)^2 / 24, stays under 1e-6.
    let w = 1.0;
    let critical = counter_rotated_pair(w, 1.0, false, None).critical_dt();
    let mut sim = counter_rotated_pair(w, 1.0, false, Some(critical / 50.0));
    let (km, inertia) = (sim.bonds()[0].geometry.km, sim.particles().inertia[1]);
    let omega = (2.0 * km / inertia).sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut crossings = Vec::new();
    let (mut high, mut low) = (f64::MIN, f64::MAX);
    let mut last = (sim.time(), sim.particles().angular_velocity[1]);
    while sim.time() < 5.2 * period {
        sim.step(1).unwrap();
        let now = (sim.time(), sim.particles().angular_velocity[1]);
        if now.1 * last.1 < 0.0 {
            crossings.push(last.0 + (now.0 - last.0) * last.1 / (last.1 - now.1));
        }
        (high, low) = (high.max(sim.particles().rotation[1]), low.min(sim.particles().rotation[1]));
        last = now;
    }
    // The spin of j is w cos(Omega t): zero at (2n + 1) T / 4, ten times in five periods.
    assert_eq!(crossings.len(), 10);
    let measured = (crossings[9] - crossings[1]) / 4.0;
    assert!((measured / period - 1.0).abs() < 1e-4, "period {measured:.6e} s, 2 pi / sqrt(2 km / I) = {period:.6e} s");
    let amplitude = 0.5 * (high - low);
    assert!((amplitude / (w / omega) - 1.0).abs() < 1e-4, "amplitude {amplitude:e} rad, w / Omega = {:e}", w / omega);
    // The given spins are the leapfrog's velocities of the half step before t = 0: the first step's
    // bond increment counts w dt of turning the disks did not do, so they rock about -w dt, not 0.
    let centre = 0.5 * (high + low);
    assert!((centre / (-w * sim.dt()) - 1.0).abs() < 1e-3, "centre {centre:e} rad, -w dt = {:e}", -w * sim.dt());
    let p = sim.particles();
    assert_eq!(p.position[1], [2.0 * R, 0.0], "bending alone moves neither centre");
    assert_eq!(p.angular_velocity[0], -p.angular_velocity[1]);
}

/// A free bonded pair flying apart (and counter-rotating, which bends the bond) with no damping and
/// frictionless contacts, so that the bond's strain energy is all it can lose, at a step `dt_fraction`
/// of the critical estimate.
fn free_pair_flying_apart(dt_fraction: f64) -> Simulation {
    let particles = |dt| {
        let input = ParticleInput {
            position: vec![[0.0, 0.0], [2.0 * R, 0.0]],
            radius: vec![R, R],
            velocity: Some(vec![[-2.5, 0.0], [2.5, 0.0]]),
            angular_velocity: Some(vec![-1e3, 1e3]),
            ..Default::default()
        };
        let bonds = BondInput { pairs: vec![[0, 1]], strength: vec![STRENGTH] };
        let law = LinearContact { friction: 0.0, ..contact(1e9) };
        build(Config { dt, ..config(law, Some(bond_law(MODULUS, 1.0)), 0.0) }, input, bonds)
    };
    let estimate = particles(None).dt() / 0.8;
    particles(Some(dt_fraction * estimate))
}

#[test]
fn a_free_bond_breaking_releases_the_energy_the_leapfrog_stored_and_no_more() {
    // The leapfrog keeps 1/2 m v(n-1/2) v(n+1/2) + F_n^2 / 2k exactly for a linear spring, so the
    // ledger balances to round-off while the bond holds; the step that breaks it drops the load
    // F_n it computed and never applied, whose energy the particles never gave up: the bond had
    // released F_(n-1) F_n / 2k, not F_n^2 / 2k (half a step's work, F_n v dt / 2, too much).
    for dt_fraction in [0.02, 0.05, 0.1] {
        let mut sim = free_pair_flying_apart(dt_fraction);
        sim.step(1).unwrap();
        let e0 = sim.energy().balance();
        run_until_broken(&mut sim);
        assert!(sim.cracks()[0].step > 2, "at {dt_fraction} of the critical step it broke in step {}", sim.cracks()[0].step);
        sim.step(10).unwrap();
        let e = sim.energy();
        assert!(e.bond_break > 0.1 * e0, "the bond held much of the energy before it broke: {e:?}");
        assert!((e.balance() / e0 - 1.0).abs() < 1e-9, "at {dt_fraction} of the critical step: {e:?}, initially {e0:.9e} J/m");
    }
}

#[test]
fn a_moment_factor_over_one_and_a_skin_over_a_diameter_are_refused_naming_them() {
    // PFC's pb_mcf lies in [0, 1]; a skin of 0.25 for 0.25 mm would list every pair of a block.
    let particles = || ParticleInput { position: vec![[0.0, 0.0], [2.0 * R, 0.0]], radius: vec![R, R], ..Default::default() };
    let name_of = |c: Config| match Simulation::new(c, particles(), BondInput::default()) {
        Err(smsdem_core::Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected a refusal, got {:?}", other.map(|_| ())),
    };
    let bond = ParallelBond { moment_factor: 1.5, ..bond_law(MODULUS, 1.0) };
    assert_eq!(name_of(config(contact(1e9), Some(bond), 0.0)), "bond.moment_factor");
    let wide = Config { skin: Some(0.25), ..config(contact(1e9), None, 0.0) };
    assert_eq!(name_of(wide), "skin");
    let diameter = Config { skin: Some(2.0 * R), ..config(contact(1e9), None, 0.0) };
    assert!(Simulation::new(diameter, particles(), BondInput::default()).is_ok(), "a skin of one diameter is taken");
}
