//! The pore-pressure solver's physics against analytic answers (physics.md sections 2 and 7):
//! a uniform excess pressure pushes no grain it surrounds, undrained strain gives p - p0 = -alpha M eps_v, a drained
//! block consolidates as Terzaghi's series, cavitation clamps suction, and the coupling works both
//! ways in a compressed bonded block. Every test runs on both backends (`name::cpu`, `name::gpu`):
//! the GPU path must pass the same physics.

#[macro_use]
mod common;
use common::*;
use smsdem_core::fluid::{PoreFluid, CAVITATION_PRESSURE, DIFFUSION_MARGIN, MAX_SUBSTEPS};
use smsdem_core::{BondInput, BondStrength, Config, ParticleInput, Simulation, Wall};

on_both_backends!(
    a_uniform_excess_pressure_pushes_no_grain_it_surrounds,
    undrained_compression_raises_pressure_by_alpha_m_eps,
    drained_block_consolidates_as_terzaghi,
    a_ten_times_more_permeable_block_consolidates_as_terzaghi_in_sub_steps,
    fluid_sub_cycling_leaves_consolidation_unchanged,
    cavitation_clamps_suction_at_the_vapour_pressure,
    a_dilating_bonded_specimen_develops_suction_only_under_water_pressure,
    a_compressed_saturated_block_builds_pressure_that_drains_and_pushes_back,
    a_suction_inside_confines_the_surface_layer,
    the_pore_pressure_exerts_no_net_force_on_a_free_block,
    a_loose_grain_in_a_pore_is_held_not_flung_by_the_pressure_it_raises,
    one_diffusion_step_at_its_margin_keeps_every_pressure_within_the_initial_range,
    a_diffusion_six_times_past_one_steps_limit_keeps_every_pressure_within_the_initial_range,
);

const R: f64 = 0.5e-3;

fn wet(fluid: PoreFluid, ambient: f64, modulus: f64) -> Config {
    let mut cfg = config(contact(modulus), None, 0.0);
    (cfg.fluid, cfg.ambient_pressure) = (Some(fluid), ambient);
    cfg
}

fn interior(sim: &Simulation) -> Vec<usize> {
    let f = sim.fluid().unwrap();
    (0..f.boundary.len()).filter(|&k| !f.boundary[k]).collect()
}

/// Centre of a set of points.
fn centre(x: &[[f64; 2]]) -> [f64; 2] {
    let (lo, hi) = smsdem_core::neighbor::grid::bounding_box(x);
    [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])]
}

fn a_uniform_excess_pressure_pushes_no_grain_it_surrounds(backend: Backend) {
    // 5 MPa over the ambient in an undrained fixed block: held (no strain, no diffusion), and on a
    // grain whose whole support holds it the gradient's sum over the centro-symmetric lattice
    // cancels. Near the free surface, held at the ambient, it pushes the grains out.
    let (ambient, excess) = (30e6, 5e6);
    let mut sim = simulate(backend, wet(pore_fluid(0.0), ambient, 1e9), fixed_lattice(30, 20, R, |_| [0.0; 2]), BondInput::default());
    let n = sim.particles().position.len();
    sim.set_pore_pressure(vec![ambient + excess; n]).unwrap();
    sim.step(200).unwrap();
    let (f, x) = (sim.fluid().unwrap(), &sim.particles().position);
    let edge: Vec<usize> = (0..n).filter(|&k| f.boundary[k]).collect();
    let h = f.fluid.smoothing_length;
    let reach = |k: usize| edge.iter().map(|&b| (x[k][0] - x[b][0]).hypot(x[k][1] - x[b][1])).fold(f64::INFINITY, f64::min);
    // The force a grain would feel from the excess over one side of its support: e pi R^2 / h.
    let scale = excess * std::f64::consts::PI * R * R / h;
    let surrounded: Vec<usize> = (0..n).filter(|&k| reach(k) >= 2.0 * h).collect();
    assert!(surrounded.len() > 100, "{} grains", surrounded.len());
    for &k in &surrounded {
        assert_eq!(f.pressure[k], ambient + excess, "grain {k}");
        assert!(f.force[k][0].hypot(f.force[k][1]) < 1e-9 * scale, "grain {k}: {:?} N/m", f.force[k]);
    }
    let outermost = (0..n).filter(|&k| !f.boundary[k] && reach(k) < 2.5 * R).map(|k| f.force[k][0].hypot(f.force[k][1]));
    let pushed = outermost.fold(0.0, f64::max);
    assert!(pushed > 0.1 * scale, "the excess pushes the grains beside the free surface: {pushed:.3e} of {scale:.3e} N/m");
}

fn undrained_compression_raises_pressure_by_alpha_m_eps(backend: Backend) {
    let rate = 1.0; // 1/s in each direction: eps_v = -2 rate t
    let x0 = hex_lattice(30, 20, R);
    let c = centre(&x0);
    let particles = fixed_lattice(30, 20, R, |q| [-rate * (q[0] - c[0]), -rate * (q[1] - c[1])]);
    // A Biot coefficient below 1, so that the source is seen to carry it.
    let fluid = PoreFluid { biot_coefficient: 0.6, ..pore_fluid(0.0) };
    let mut sim = simulate(backend, wet(fluid, 0.0, 1e9), particles, BondInput::default());
    sim.step((5e-4 / sim.dt()).round() as u64).unwrap();
    // The block's area is A0 (1 - rate t)^2: the pressure integrates -alpha_B M times its strain
    // rate, -2 rate / (1 - rate t), to -alpha_B M ln(A / A0) (alpha_B = 0.6, M = 2 GPa), about
    // 1.2 MPa; the small-strain -alpha_B M eps_v is 5e-4 off it. Exact on the lattice's interior
    // but for the rounding and the half step at which the fluid reads the velocities.
    let expected = -0.6 * 2e9 * 2.0 * (1.0 - rate * sim.time()).ln();
    let f = sim.fluid().unwrap();
    let inside = interior(&sim);
    assert!(inside.len() > 300);
    for k in inside {
        assert!((f.pressure[k] / expected - 1.0).abs() < 1e-6, "particle {k}: {:.6e} Pa, expected {expected:.6e}", f.pressure[k]);
    }
}

/// Excess pressure of Terzaghi's slab of width `a` (m) drained at both faces, at `xi` from a face,
/// after `t` s with diffusivity `d` (m^2/s), as a fraction of the initial excess.
fn slab(xi: f64, a: f64, d: f64, t: f64) -> f64 {
    (0..400)
        .map(|k| (2 * k + 1) as f64 * std::f64::consts::PI)
        .map(|m| 4.0 / m * (m * xi / a).sin() * (-(m / a).powi(2) * d * t).exp())
        .sum()
}

/// The largest interior errors of a fixed block of permeability `k` (m^2) draining from 2 to 1 MPa
/// against Terzaghi's series, at sqrt(D t) of 3.6, 5 and 7 h, updated every `interval` steps;
/// with its number of explicit steps per update and, at each time, the interior excesses as
/// fractions of the initial one.
fn consolidation(backend: Backend, k: f64, interval: u64) -> (Vec<(f64, f64)>, u32, Vec<Vec<f64>>) {
    let (x, _) = hex_block(40, 25, R);
    let n = x.len();
    let particles = ParticleInput { radius: vec![R; n], fixed: Some(vec![true; n]), position: x.clone(), ..Default::default() };
    let mut fluid = pore_fluid(k);
    fluid.interval = interval;
    // D = M k / mu written out, not the code's own `diffusivity`: M = 2 GPa, mu = 1 mPa s.
    let d = 2e9 * k / 1e-3;
    // A soft contact: the block is held fixed, and a larger time step keeps the test short.
    let mut sim = simulate(backend, wet(fluid, 1e6, 1e6), particles, BondInput::default());
    sim.set_pore_pressure(vec![2e6; n]).unwrap();
    // Drained at the centre lines of the boundary particles.
    let (lo, hi) = smsdem_core::neighbor::grid::bounding_box(&x);
    let (a, b) = (hi[0] - lo[0], hi[1] - lo[1]);
    let (mut errors, mut fields) = (Vec::new(), Vec::new());
    // From sqrt(D t) = 3.6 h on: before, the drainage front is narrower than the kernel can resolve
    // and the free surface drains as if half a radius further out (4 % off at sqrt(D t) = 2.3 h).
    for t in [5e-3, 1e-2, 2e-2].map(|t| t * 2.5e-15 / k) {
        sim.step(((t - sim.time()) / sim.dt()).round() as u64).unwrap();
        let f = sim.fluid().unwrap();
        let worst = interior(&sim)
            .iter()
            .map(|&k| {
                let exact = slab(x[k][0] - lo[0], a, d, sim.time()) * slab(x[k][1] - lo[1], b, d, sim.time());
                ((f.pressure[k] - 1e6) / 1e6 - exact).abs()
            })
            .fold(0.0, f64::max);
        errors.push((sim.time(), worst));
        fields.push(interior(&sim).iter().map(|&k| (f.pressure[k] - 1e6) / 1e6).collect());
    }
    (errors, sim.fluid().unwrap().substeps(), fields)
}

/// D = M k / mu = 5e-3 m^2/s: one explicit step a DEM step uses 16 % of the diffusion's limit.
const DRAINING: f64 = 2.5e-15;

/// The largest error against Terzaghi's series at each time: the worst point sits at the free
/// surface, whose error falls as the drainage front widens (2.6, 1.4 and 0.7 % measured, the same
/// in four sub-steps); the decay of the slowest mode below checks D itself.
const TERZAGHI: [f64; 3] = [0.03, 0.018, 0.009];

fn assert_terzaghi(errors: &[(f64, f64)], bounds: [f64; 3]) {
    for ((t, worst), bound) in errors.iter().zip(bounds) {
        assert!(*worst < bound, "at t = {t:.2e} s the largest error is {:.2} % of the initial excess", 100.0 * worst);
    }
}

fn drained_block_consolidates_as_terzaghi(backend: Backend) {
    let (errors, substeps, _) = consolidation(backend, DRAINING, 1);
    assert_eq!(substeps, 1);
    assert_terzaghi(&errors, TERZAGHI);
}

fn a_ten_times_more_permeable_block_consolidates_as_terzaghi_in_sub_steps(backend: Backend) {
    // One step would use 1.6 times the diffusion's limit: the update takes four.
    let (errors, substeps, _) = consolidation(backend, 10.0 * DRAINING, 1);
    assert_eq!(substeps, 4);
    assert_terzaghi(&errors, TERZAGHI);
}

#[test]
fn the_slowest_drainage_mode_decays_at_the_diffusivity_m_k_over_mu() {
    // Drained at the boundary particles' centre lines, the excess sin(pi x / a) sin(pi y / b) of a
    // fixed block keeps its shape and decays as exp(-pi^2 D (1/a^2 + 1/b^2) t). The decay of its
    // projection measures the effective D: 1.4 % slow on this block (3 % on one of 40 x 25 grains,
    // so a layer at the free surface, not the interior, drains slow), where the worst-point test
    // above lets a D 7 % low pass.
    let (x, _) = hex_block(80, 50, R);
    let n = x.len();
    let particles = ParticleInput { radius: vec![R; n], fixed: Some(vec![true; n]), position: x.clone(), ..Default::default() };
    let d = 2e9 * DRAINING / 1e-3;
    let mut sim = simulate(Backend::Cpu, wet(pore_fluid(DRAINING), 0.0, 1e6), particles, BondInput::default());
    let (lo, hi) = smsdem_core::neighbor::grid::bounding_box(&x);
    let (a, b) = (hi[0] - lo[0], hi[1] - lo[1]);
    let pi = std::f64::consts::PI;
    let mode: Vec<f64> = x.iter().map(|q| (pi * (q[0] - lo[0]) / a).sin() * (pi * (q[1] - lo[1]) / b).sin()).collect();
    sim.set_pore_pressure(mode.iter().map(|m| 1e6 * m).collect()).unwrap();
    sim.step((5e-3 / sim.dt()).round() as u64).unwrap();
    let inside = interior(&sim);
    let p = &sim.fluid().unwrap().pressure;
    let along: f64 = inside.iter().map(|&k| p[k] * mode[k]).sum::<f64>() / inside.iter().map(|&k| 1e6 * mode[k] * mode[k]).sum::<f64>();
    let effective = -along.ln() / (pi * pi * (a.powi(-2) + b.powi(-2)) * sim.time());
    assert!((effective / d - 1.0).abs() < 0.025, "effective D {effective:.4e} m^2/s against M k / mu = {d:.4e}");
}

fn fluid_sub_cycling_leaves_consolidation_unchanged(backend: Backend) {
    // The block does not deform, so updating the fluid every 3 or 10 steps with 3 or 10 times the
    // step changes only the explicit integration error of the diffusion; every 10 takes 4 explicit
    // steps an update.
    let (_, _, every) = consolidation(backend, DRAINING, 1);
    for interval in [3, 10] {
        let (errors, substeps, fields) = consolidation(backend, DRAINING, interval);
        assert_eq!(substeps, if interval == 3 { 1 } else { 4 });
        // A longer explicit step, a larger integration error where the front is steep: within the
        // every-step bounds plus the half percent the pressures may differ by below.
        assert_terzaghi(&errors, TERZAGHI.map(|b| b + 0.005));
        // The same pressures, particle by particle, to half a percent of the initial excess.
        for ((t, _), (a, b)) in errors.iter().zip(every.iter().zip(&fields)) {
            let apart = a.iter().zip(b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
            assert!(apart < 0.005, "every {interval} steps, at t = {t:.2e} s the excess differs by {apart:.4} of the initial");
        }
    }
}

/// The stretch rate of the dilated block, 1/s in each direction: eps_v = +2 rate t = +1e-2 after 1 ms.
const DILATION_RATE: f64 = 5.0;

fn dilated(backend: Backend, cavitation: bool) -> Simulation {
    let rate = DILATION_RATE;
    let x0 = hex_lattice(30, 20, R);
    let c = centre(&x0);
    let particles = fixed_lattice(30, 20, R, |q| [rate * (q[0] - c[0]), rate * (q[1] - c[1])]);
    let mut fluid = pore_fluid(0.0);
    fluid.cavitation = cavitation;
    let mut sim = simulate(backend, wet(fluid, 0.0, 1e9), particles, BondInput::default());
    sim.step((1e-3 / sim.dt()).round() as u64).unwrap();
    sim
}

fn cavitation_clamps_suction_at_the_vapour_pressure(backend: Backend) {
    let clamped = dilated(backend, true);
    let low = clamped.fluid().unwrap().pressure.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(low, CAVITATION_PRESSURE);
    let free = dilated(backend, false);
    let low = free.fluid().unwrap().pressure.iter().cloned().fold(f64::INFINITY, f64::min);
    // Unclamped, the interior follows -M ln(A / A0) = -2 M ln(1 + rate t), about -20 MPa.
    let expected = -2.0 * 2e9 * (1.0 + DILATION_RATE * free.time()).ln();
    assert!((low / expected - 1.0).abs() < 1e-6, "without the clamp the suction is {low:.6e} Pa, not {expected:.6e}");
}

/// A bonded block pulled outwards by its outer row for 0.5 ms; returns the lowest and the median
/// interior p - p0 (Pa), and the undrained answer -2 alpha M ln(1 + rate t) (Pa).
fn suction_in_dilating_bonded_block(backend: Backend, ambient: f64) -> (f64, f64, f64) {
    let (x, outer) = hex_block(30, 21, R);
    let n = x.len();
    let c = centre(&x);
    let rate = 2.0;
    let v = (0..n).map(|k| if outer[k] { [rate * (x[k][0] - c[0]), rate * (x[k][1] - c[1])] } else { [0.0; 2] }).collect();
    let particles = ParticleInput { radius: vec![R; n], velocity: Some(v), fixed: Some(outer), position: x.clone(), ..Default::default() };
    let bonds = bond_all(&x, &vec![R; n], 1e-9, BondStrength { tensile: 1e12, cohesion: 1e12 });
    let mut cfg = wet(pore_fluid(1e-17), ambient, 1e9);
    (cfg.bond, cfg.damping) = (Some(bond_law(1e10, 1.0)), 0.7);
    let mut sim = simulate(backend, cfg, particles, bonds);
    sim.step((5e-4 / sim.dt()).round() as u64).unwrap();
    let f = sim.fluid().unwrap();
    let mut excess: Vec<f64> = interior(&sim).iter().map(|&k| f.pressure[k] - ambient).collect();
    excess.sort_by(f64::total_cmp);
    // The block's area grows as (1 + rate t)^2, and k = 1e-17 m^2 keeps it undrained (alpha 1, M 2 GPa).
    (excess[0], excess[excess.len() / 2], -2.0 * 2e9 * (1.0 + rate * sim.time()).ln())
}

fn a_dilating_bonded_specimen_develops_suction_only_under_water_pressure(backend: Backend) {
    let (lowest, median, undrained) = suction_in_dilating_bonded_block(backend, 30e6);
    // The interior lags the pulled outer row a little (its inertia): 1 % short of the undrained 4 MPa.
    assert!((median / undrained - 1.0).abs() < 0.03, "at 30 MPa the suction is {median:.3e} Pa, undrained {undrained:.3e}");
    assert!(lowest > -30e6, "nowhere near the floor at 30 MPa: {lowest:.3e} Pa");
    let (shallow, _, _) = suction_in_dilating_bonded_block(backend, 0.0);
    assert_eq!(shallow, CAVITATION_PRESSURE, "at 0 MPa the same dilation's suction stops at cavitation");
}

fn a_compressed_saturated_block_builds_pressure_that_drains_and_pushes_back(backend: Backend) {
    let (cols, rows) = (30, 13);
    let (x, _) = hex_block(cols, rows, R);
    let n = x.len();
    let fixed = x.iter().map(|q| q[1] < R).collect();
    let particles = ParticleInput { radius: vec![R; n], fixed: Some(fixed), position: x.clone(), ..Default::default() };
    let bonds = bond_all(&x, &vec![R; n], 1e-9, BondStrength { tensile: 1e12, cohesion: 1e12 });
    // D = M k / mu = 0.02 m^2/s in rigid grains; the skeleton's compliance slows the coupled
    // consolidation to c = (k / mu) / (1 / M + alpha^2 / (lambda + 2 mu)) = 0.013 m^2/s (the
    // lattice's lambda + 2 mu = sqrt(3) kn, physics.md section 7, with bond and contact 2e9 N/m), so
    // the slowest mode of the 29 x 10.4 mm block decays in 1 / (pi^2 c (1/a^2 + 1/b^2)) = 0.77 ms.
    let mut cfg = wet(pore_fluid(1e-14), 10e6, 1e9);
    (cfg.bond, cfg.damping) = (Some(bond_law(1e9, 1.0)), 0.7);
    let mut sim = simulate(backend, cfg, particles, bonds);
    let top = x.iter().map(|q| q[1]).fold(0.0, f64::max) + R;
    sim.add_wall(Wall::new(vec![[-1.0, top], [1.0, top]], [0.0, -0.05], 0.0).unwrap());
    let mean_excess = |sim: &Simulation| {
        let f = sim.fluid().unwrap();
        let inside = interior(sim);
        inside.iter().map(|&k| f.pressure[k] - 10e6).sum::<f64>() / inside.len() as f64
    };
    // Squeeze for 0.5 ms (a strain of about 0.25 %), then hold the platen and let the block drain.
    sim.step((5e-4 / sim.dt()).round() as u64).unwrap();
    let squeezed = mean_excess(&sim);
    let pushing: f64 = sim.fluid().unwrap().force.iter().map(|g| g[0].hypot(g[1])).sum();
    sim.set_wall_velocity(0, [0.0, 0.0]).unwrap();
    sim.step((5e-3 / sim.dt()).round() as u64).unwrap();
    let drained = mean_excess(&sim);
    assert!(squeezed > 0.5e6, "compression must raise the pore pressure: {squeezed:.3e} Pa");
    // 5 ms is 6.5 such times, exp(-6.5) = 1.5e-3 (1.1e-3 measured); drainage at half that rate
    // would leave 4 %.
    assert!(drained < 1e-2 * squeezed, "the excess must drain: {squeezed:.3e} -> {drained:.3e} Pa");
    let e = sim.energy();
    assert!(pushing > 0.0 && e.fluid_work != 0.0, "the pore pressure must push the particles: {e:?}");
    // Closed as the dry ledger is (tests/conservation.rs), the fluid's work in it: 4.3e-4 measured.
    assert!(e.balance().abs() < 1e-3 * e.boundary_work, "ledger with the fluid's work: {e:?}");
}

/// A free bonded block, undrained, with its interior sucked `suction` (Pa) below the ambient 20 MPa;
/// after settling, the mean normal force (N/m, tension positive) of the bonds joining a boundary
/// particle to an interior one, and the fraction of boundary particles pushed towards the centre.
fn confined_surface(backend: Backend, suction: f64, boundary_force: bool) -> (f64, f64) {
    let (x, _) = hex_block(30, 21, R);
    let n = x.len();
    let particles = ParticleInput { radius: vec![R; n], position: x.clone(), ..Default::default() };
    let bonds = bond_all(&x, &vec![R; n], 1e-9, BondStrength { tensile: 1e12, cohesion: 1e12 });
    let mut fluid = pore_fluid(0.0);
    fluid.boundary_force = boundary_force;
    let mut cfg = wet(fluid, 20e6, 1e9);
    (cfg.bond, cfg.damping) = (Some(bond_law(1e10, 1.0)), 0.7);
    let mut sim = simulate(backend, cfg, particles, bonds);
    let boundary = sim.fluid().unwrap().boundary.clone();
    let p = boundary.iter().map(|&b| if b { 20e6 } else { 20e6 - suction }).collect();
    sim.set_pore_pressure(p).unwrap();
    let c = centre(&x);
    let f = sim.fluid().unwrap();
    let surface: Vec<usize> = (0..n).filter(|&k| boundary[k]).collect();
    let inward = surface.iter().filter(|&&k| f.force[k][0] * (x[k][0] - c[0]) + f.force[k][1] * (x[k][1] - c[1]) < 0.0).count();
    sim.step(3000).unwrap();
    let skin: Vec<f64> = sim.bonds().iter().filter(|b| boundary[b.i as usize] != boundary[b.j as usize]).map(|b| b.load.normal).collect();
    (skin.iter().sum::<f64>() / skin.len() as f64, inward as f64 / surface.len() as f64)
}

fn a_suction_inside_confines_the_surface_layer(backend: Backend) {
    // The water outside pushes the surface layer in towards the sucked-down interior, so the bonds
    // under the surface close (compression) instead of the interior pulling away from its skin.
    let (skin, inward) = confined_surface(backend, 10e6, true);
    assert!(inward > 0.95, "suction must pull the surface particles inwards: {:.0} % of them", 100.0 * inward);
    assert!(skin < 0.0, "the bonds under the surface must be in compression: mean {skin:.3e} N/m");
    // No suction, no load: the same bonds carry (next to) nothing.
    let (rest, _) = confined_surface(backend, 0.0, true);
    assert!(rest.abs() < 1e-3 * skin.abs(), "{rest:.3e} N/m at rest");
    // The paper's rule leaves the surface unpushed, so the skin is not held in compression.
    let (paper, none) = confined_surface(backend, 10e6, false);
    assert_eq!(none, 0.0, "the paper's rule pushes no surface particle");
    assert!(paper > 0.5 * skin, "without the surface push the skin carries less compression: {paper:.3e} vs {skin:.3e} N/m");
}

fn the_pore_pressure_exerts_no_net_force_on_a_free_block(backend: Backend) {
    // The water outside is at the ambient pressure, so the pore pressure's net force on the rock,
    // -integral of grad p over the rock = -(p - p0) on its surface, is zero whatever the pressures
    // inside: the pairwise forces of the gradient cancel (momentum is conserved).
    // Radii of 0.8-1 R: the pairs cancel only if each force's area pi R_i^2 t and its neighbour's
    // volume V_j go together (pi R_i^2 V_j = pi R_j^2 V_i), which equal radii would not show.
    let (x, _) = hex_block(20, 15, R);
    let n = x.len();
    let mut seed = 7;
    let radius = (0..n).map(|_| R * (0.8 + 0.2 * lcg(&mut seed))).collect();
    let particles = ParticleInput { radius, position: x, ..Default::default() };
    let mut sim = simulate(backend, wet(pore_fluid(0.0), 20e6, 1e9), particles, BondInput::default());
    let p = (0..n).map(|_| 20e6 + 10e6 * (lcg(&mut seed) - 0.5)).collect();
    sim.set_pore_pressure(p).unwrap();
    let force = &sim.fluid().unwrap().force;
    let net = force.iter().fold([0.0; 2], |s, f| [s[0] + f[0], s[1] + f[1]]);
    let scale: f64 = force.iter().map(|f| f[0].hypot(f[1])).sum();
    assert!(scale > 0.0);
    assert!(net[0].hypot(net[1]) < 1e-12 * scale, "net fluid force {net:?} N/m against {scale:.3e} N/m in all");
}

fn a_loose_grain_in_a_pore_is_held_not_flung_by_the_pressure_it_raises(backend: Backend) {
    // A small grain loose in a vacancy of a fixed saturated block, in the second row under the free
    // surface (inside, but its kernel support cut by the surface), undrained at 30 MPa, set moving
    // into the rock at 1 m/s. The water it squeezes must push it back, as a spring: it stops short
    // of the grains below and never moves faster than it started. (A gradient whose own-pressure
    // term pushed a compressed grain towards its neighbours fed on itself: this grain reached
    // 51 m/s and hit the grains below, and in a cut at 30 MPa one grain reached 1.9 km/s.)
    let (cols, rows) = (15, 13);
    let (x, _) = hex_block(cols, rows, R);
    let row = 3f64.sqrt() * R * (rows - 2) as f64;
    let middle = 0.5 * x.iter().map(|q| q[0]).fold(0.0, f64::max);
    let in_row = (0..x.len()).filter(|&k| (x[k][1] - row).abs() < 1e-9);
    let hole = in_row.min_by(|&a, &b| (x[a][0] - middle).abs().total_cmp(&(x[b][0] - middle).abs())).unwrap();
    let (n, centre, r) = (x.len(), x[hole], 0.3 * R);
    let mut radius = vec![R; n];
    radius[hole] = r;
    let mut velocity = vec![[0.0; 2]; n];
    velocity[hole] = [0.0, -1.0];
    let fixed = (0..n).map(|k| k != hole).collect();
    let particles = ParticleInput { radius, position: x, velocity: Some(velocity), fixed: Some(fixed), ..Default::default() };
    let mut sim = simulate(backend, wet(pore_fluid(0.0), 30e6, 1e9), particles, BondInput::default());
    assert!(!sim.fluid().unwrap().boundary[hole], "the grain's pore is inside the rock");
    let gap = R - r; // to the grains around it
    let (mut reach, mut fastest) = (0.0_f64, 0.0_f64);
    for _ in 0..2000 {
        sim.step(5).unwrap();
        let p = sim.particles();
        reach = reach.max((p.position[hole][0] - centre[0]).hypot(p.position[hole][1] - centre[1]));
        fastest = fastest.max(p.velocity[hole][0].hypot(p.velocity[hole][1]));
    }
    assert!(reach > 0.005 * R, "the grain moves: {reach:.3e} m");
    assert!(reach < 0.5 * gap, "the pressure must stop it well before it touches: reach {reach:.3e} m, gap {gap:.3e} m");
    assert!(fastest < 1.0 + 1e-3, "the fluid must not speed it up: {fastest:.4} m/s");
}

/// A fixed block with the pore fluid of permeability `k` (m^2) and pressures scattered between 1
/// and 3 MPa about an ambient 2 MPa.
fn scattered_pressures(backend: Backend, k: f64) -> Result<Simulation, smsdem_core::Error> {
    let (x, _) = hex_block(30, 20, R);
    let n = x.len();
    let particles = ParticleInput { radius: vec![R; n], fixed: Some(vec![true; n]), position: x, ..Default::default() };
    let mut sim = Simulation::new(wet(pore_fluid(k), 2e6, 1e6), particles, BondInput::default())?;
    if backend == Backend::Gpu {
        sim.use_gpu((0, 0)).unwrap();
    }
    let mut seed = 7;
    sim.set_pore_pressure((0..n).map(|_| 1e6 + 2e6 * lcg(&mut seed)).collect()).unwrap();
    Ok(sim)
}

/// The permeability (m^2) that puts one explicit diffusion step at `fraction` of its stability
/// limit, D dt max_i a_i = fraction, in `scattered_pressures`' block.
fn permeability_for(fraction: f64) -> f64 {
    permeability_at(&scattered_pressures(Backend::Cpu, 0.0).unwrap(), fraction)
}

/// Each explicit step makes a pressure a weighted mean of its old value and its neighbours' while
/// D dt a_i <= 1, so nothing can leave the initial range; a random field excites the shortest
/// waves, the first to grow past the limit. At `fraction` of one step's limit, 200 updates.
fn stays_in_range(backend: Backend, fraction: f64, substeps: u32) {
    let mut sim = scattered_pressures(backend, permeability_for(fraction)).unwrap();
    assert_eq!(sim.fluid().unwrap().substeps(), substeps);
    let spread = |sim: &Simulation| {
        let p = &sim.fluid().unwrap().pressure;
        (p.iter().copied().fold(f64::INFINITY, f64::min), p.iter().copied().fold(0.0, f64::max))
    };
    let (lo, hi) = spread(&sim);
    for _ in 0..20 {
        sim.step(10).unwrap();
        let (a, b) = spread(&sim);
        assert!(a >= lo * (1.0 - 1e-12) && b <= hi * (1.0 + 1e-12), "pressures {a:.6e}..{b:.6e} Pa left {lo:.6e}..{hi:.6e}");
    }
    // And it diffuses: the interior has evened out towards the ambient pressure.
    let f = sim.fluid().unwrap();
    let worst = interior(&sim).iter().map(|&k| (f.pressure[k] - 2e6).abs()).fold(0.0, f64::max);
    assert!(worst < 0.5e6, "the largest interior excess after 200 updates is {worst:.3e} Pa");
}

fn one_diffusion_step_at_its_margin_keeps_every_pressure_within_the_initial_range(backend: Backend) {
    stays_in_range(backend, 0.999 * DIFFUSION_MARGIN, 1);
}

fn a_diffusion_six_times_past_one_steps_limit_keeps_every_pressure_within_the_initial_range(backend: Backend) {
    // Taken in one step, half of this (D dt a_i = 3) reached 121 MPa from pressures of at most
    // 3 MPa; in twelve steps an update, each just within its margin, none leaves the range.
    stays_in_range(backend, 0.999 * 6.0, 12);
}

#[test]
fn the_diffusion_takes_the_fewest_sub_steps_within_its_margin_and_refuses_more_than_the_most() {
    let substeps = |fraction: f64| scattered_pressures(Backend::Cpu, permeability_for(fraction)).map(|s| s.fluid().unwrap().substeps());
    assert_eq!(substeps(0.0).unwrap(), 1);
    assert_eq!(substeps(0.99 * DIFFUSION_MARGIN).unwrap(), 1);
    assert_eq!(substeps(1.01 * DIFFUSION_MARGIN).unwrap(), 2);
    assert_eq!(substeps(2.99 * DIFFUSION_MARGIN).unwrap(), 3);
    let most = MAX_SUBSTEPS as f64 * DIFFUSION_MARGIN;
    assert_eq!(substeps(0.99 * most).unwrap(), 990);
    assert_eq!(substeps(0.9999 * most).unwrap(), MAX_SUBSTEPS);
    let e = substeps(1.01 * most).expect_err("refused").to_string();
    assert!(e.contains("fluid.permeability") && e.contains("m^2") && e.contains("dry"), "{e}");
}
