//! The smoothed-particle operators on a hexagonal lattice (physics.md sections 2 and 7): position
//! divergence near 2 inside, the consistent Laplacian of x^2 + y^2 equal to 4, the corrected strain
//! rate exact for a linear field and zero for a rigid rotation, and free-surface detection that
//! flags exactly the outer row and follows a fragment that breaks away.

mod common;
use common::*;
use smsdem_core::fluid::boundary::BoundaryRule;
use smsdem_core::fluid::FluidState;
use smsdem_core::BondInput;

use std::f64::consts::PI;

const R: f64 = 0.5e-3;
const H: f64 = 1.4e-3;

/// Lattice indices (col, row) of a `cols` x `rows` block.
fn col_row(k: usize, cols: usize) -> (usize, usize) {
    (k % cols, k / cols)
}

/// Particles at least 2h + one spacing from every edge: their kernel support is complete.
fn deep_inside(x: &[[f64; 2]]) -> Vec<usize> {
    let (lo, hi) = smsdem_core::neighbor::grid::bounding_box(x);
    let margin = 2.0 * H + 2.0 * R;
    (0..x.len())
        .filter(|&k| x[k][0] > lo[0] + margin && x[k][0] < hi[0] - margin && x[k][1] > lo[1] + margin && x[k][1] < hi[1] - margin)
        .collect()
}

fn lattice_fluid(cols: usize, rows: usize) -> (Vec<[f64; 2]>, Vec<f64>, FluidState) {
    let x = hex_lattice(cols, rows, R);
    let r = vec![R; x.len()];
    let state = FluidState::new(pore_fluid(1e-15), 0.0, None, &x, &r).unwrap();
    (x, r, state)
}

/// Wendland C2 in 2D, 1/m^2, and -(dW/dr)/r, 1/m^4, written out here from physics.md section 2
/// (not the crate's kernel), for the lattice sums below.
fn wendland(r: f64) -> f64 {
    let q = r / H;
    7.0 / (4.0 * PI * H * H) * (1.0 - 0.5 * q).powi(4) * (2.0 * q + 1.0)
}
fn gradient_factor(r: f64) -> f64 {
    35.0 / (4.0 * PI * H.powi(4)) * (1.0 - 0.5 * r / H).powi(3)
}

/// The distances from one site of the hexagonal lattice of spacing 2R to every other site within
/// the support 2h: a particle deep inside sees exactly these.
fn lattice_shells() -> Vec<f64> {
    let s = 2.0 * R;
    let n = (2.0 * H / s).ceil() as i64 + 1;
    let mut out = vec![];
    for b in -2 * n..=2 * n {
        for a in -2 * n..=2 * n {
            let r = ((a as f64 + 0.5 * b as f64) * s).hypot(b as f64 * 3f64.sqrt() * R);
            if r > 0.0 && r < 2.0 * H {
                out.push(r);
            }
        }
    }
    out
}

/// The kernel's porosity of the lattice, 1 - sum_j pi R^2 W_ij (the particle itself included).
fn lattice_porosity() -> f64 {
    let solid = PI * R * R;
    1.0 - solid * (wendland(0.0) + lattice_shells().iter().map(|&r| wendland(r)).sum::<f64>())
}

/// sum_j V_j F r^2 weighted by `s(r)`, with the interpolation volume V = pi R^2 / (1 - n0).
fn lattice_sum(s: impl Fn(f64) -> f64) -> f64 {
    let volume = PI * R * R / (1.0 - lattice_porosity());
    lattice_shells().iter().map(|&r| volume * gradient_factor(r) * r * r * s(r)).sum()
}

#[test]
fn kernel_estimate_of_the_lattice_porosity() {
    let (_, _, state) = lattice_fluid(40, 40);
    // The median particle is deep inside, so the estimate is the lattice's kernel sum, 0.0883:
    // near the packing's own 1 - pi / (2 sqrt 3) = 0.0931, the kernel's smoothing the difference.
    let (sum, packing) = (lattice_porosity(), 1.0 - PI / (2.0 * 3f64.sqrt()));
    assert!((state.porosity / sum - 1.0).abs() < 1e-9, "porosity {} vs the lattice sum {sum}", state.porosity);
    assert!((sum - packing).abs() < 0.01, "the kernel's {sum} against the packing's {packing}");
}

#[test]
fn interior_position_divergence_is_two() {
    let (x, _, state) = lattice_fluid(40, 40);
    let fields = state.fields(&x, &vec![[0.0; 2]; x.len()]);
    // The lattice sum, 1.978 for h = 1.4 spacings: within 1.5 % of the continuum's 2.
    let sum = lattice_sum(|_| 1.0);
    assert!((sum - 2.0).abs() < 0.03, "{sum}");
    for k in deep_inside(&x) {
        assert!((fields[k].divergence / sum - 1.0).abs() < 1e-9, "particle {k}: {} of {sum}", fields[k].divergence);
    }
}

#[test]
fn consistent_laplacian_of_r_squared_is_four() {
    let (x, r, mut state) = lattice_fluid(40, 40);
    let p: Vec<f64> = x.iter().map(|q| (q[0] - 0.02).powi(2) + (q[1] - 0.017).powi(2)).collect();
    state.set_pressure(p, &x, &r).unwrap();
    let fields = state.fields(&x, &vec![[0.0; 2]; x.len()]);
    let inside = deep_inside(&x);
    assert!(inside.len() > 100);
    for &k in &inside {
        // Renormalised, the operator is exact for |x - x_k|^2; this field differs from that by a
        // linear one, which a complete, centro-symmetric support cancels to rounding.
        assert!((fields[k].laplacian / 4.0 - 1.0).abs() < 1e-9, "particle {k}: {}", fields[k].laplacian);
    }
    // The paper's Eq. 11 is the plain sum sum_j V_j (p_j - p_i) F s_ij, without physics.md's factor
    // 2. For this field the support's symmetry cancels the linear part of p_j - p_i, leaving
    // sum_j V_j F s_ij r^2: the consistent operator's normaliser, exactly; the lattice's sum puts
    // it at 1.953, half of 4 less the lattice's bias and the softening s_ij = r^2 / (r^2 + 0.01 h^2)
    // (physics.md's 1.93 is this to 1.2 %).
    state.fluid.diffusion = smsdem_core::fluid::pressure::Diffusion::Paper;
    let paper = state.fields(&x, &vec![[0.0; 2]; x.len()]);
    let sum = lattice_sum(|r| r * r / (r * r + 0.01 * H * H));
    assert!((sum / 1.953 - 1.0).abs() < 1e-3, "{sum}");
    for &k in &inside {
        let f = paper[k];
        assert!((f.laplacian / f.normaliser - 1.0).abs() < 1e-9, "paper's operator at {k}: {} of {}", f.laplacian, f.normaliser);
        assert!((f.laplacian / sum - 1.0).abs() < 1e-9, "paper's operator at {k}: {}, the lattice sum {sum}", f.laplacian);
    }
}

#[test]
fn a_linear_pressure_pushes_every_deep_particle_down_its_gradient_times_its_area() {
    // p = p1 + G . x: the symmetric gradient is then M G, M = sum_j V_j F dx (x) dx, whose trace is
    // the position divergence and which a hexagonal lattice makes isotropic (its shells are
    // six-fold), so grad p = (div / 2) G and the force is -(div / 2) G pi R^2 t (t = 1 m).
    let (x, r, mut state) = lattice_fluid(40, 40);
    let g = [1e9, -4e8]; // Pa/m
    let p = x.iter().map(|q| 3e7 + g[0] * q[0] + g[1] * q[1]).collect();
    state.set_pressure(p, &x, &r).unwrap();
    let fields = state.fields(&x, &vec![[0.0; 2]; x.len()]);
    let (area, deep) = (std::f64::consts::PI * R * R, deep_inside(&x));
    assert!(deep.len() > 100);
    for k in deep {
        let half = fields[k].divergence / 2.0;
        for c in 0..2 {
            let expected = -half * g[c] * area;
            let got = state.force[k][c];
            assert!((got / expected - 1.0).abs() < 1e-9, "particle {k}, component {c}: {got:e} N/m vs {expected:e}");
        }
    }
}

#[test]
fn corrected_strain_rate_is_exact_for_linear_fields_and_zero_for_rotation() {
    let (x, _, state) = lattice_fluid(30, 30);
    let expansion: Vec<[f64; 2]> = x.iter().map(|q| [q[0], q[1]]).collect();
    let rotation: Vec<[f64; 2]> = x.iter().map(|q| [-q[1], q[0]]).collect();
    let sheared: Vec<[f64; 2]> = x.iter().map(|q| [0.3 * q[0] + 2.0 * q[1], -0.5 * q[0] + 0.1 * q[1]]).collect();
    let (e, w, s) = (state.fields(&x, &expansion), state.fields(&x, &rotation), state.fields(&x, &sheared));
    // Exact on every particle with at least two non-collinear neighbours, the free surface included.
    for k in 0..x.len() {
        assert!((e[k].strain_rate - 2.0).abs() < 1e-9, "particle {k}: {}", e[k].strain_rate);
        assert!(w[k].strain_rate.abs() < 1e-9, "particle {k}: {}", w[k].strain_rate);
        assert!((s[k].strain_rate - 0.4).abs() < 1e-9, "particle {k}: {}", s[k].strain_rate);
    }
}

#[test]
fn a_rigid_rotation_between_two_updates_changes_no_pore_pressure() {
    // The update sees each particle's chord velocity (x1 - x0) / dt. Read at the end positions, a
    // rotation by omega dt has a divergence of (2 - 2 cos(omega dt)) / dt, about omega^2 dt (0.1 /s
    // here, 2e8 Pa/s of suction at M = 2 GPa); read midway, where the chord is the velocity, none.
    let (x0, r, mut state) = lattice_fluid(30, 30);
    let (omega, dt): (f64, f64) = (1.0e3, 1.0e-7);
    let (lo, hi) = smsdem_core::neighbor::grid::bounding_box(&x0);
    let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    let (sin, cos) = (omega * dt).sin_cos();
    let x1: Vec<[f64; 2]> =
        x0.iter().map(|q| [c[0] + cos * (q[0] - c[0]) - sin * (q[1] - c[1]), c[1] + sin * (q[0] - c[0]) + cos * (q[1] - c[1])]).collect();
    let before = state.pressure.clone();
    state.begin_update(&x1, &r, dt);
    state.finish_update(&x1, &r);
    let end_point_error = omega * omega * dt;
    for k in 0..x0.len() {
        assert!(state.strain_rate[k].abs() < 1e-4 * end_point_error, "particle {k}: {:e} /s", state.strain_rate[k]);
        assert!((state.pressure[k] - before[k]).abs() < 1e-4 * 2e9 * end_point_error * dt, "particle {k}");
    }
}

#[test]
fn divergence_rule_flags_exactly_the_outer_row() {
    // An odd number of rows: top and bottom rows are both full, as are the corners.
    let (x, outer) = hex_block(30, 21, R);
    let r = vec![R; x.len()];
    let state = FluidState::new(pore_fluid(1e-15), 0.0, None, &x, &r).unwrap();
    for k in 0..x.len() {
        assert_eq!(state.boundary[k], outer[k], "particle {k} at {:?}", x[k]);
    }
    // The paper's neighbour-count rule finds the same outer row, and near the corners a few more.
    let mut fluid = pore_fluid(1e-15);
    fluid.boundary = BoundaryRule::NeighbourCount { fraction: 0.75 };
    let counted = FluidState::new(fluid, 0.0, None, &x, &r).unwrap();
    let (lo, hi) = smsdem_core::neighbor::grid::bounding_box(&x);
    let near_corner = |q: [f64; 2]| (q[0] - lo[0]).min(hi[0] - q[0]) < 4.0 * R && (q[1] - lo[1]).min(hi[1] - q[1]) < 4.0 * R;
    for k in 0..x.len() {
        assert!(counted.boundary[k] == outer[k] || near_corner(x[k]), "count rule, particle {k} at {:?}", x[k]);
    }
}

#[test]
fn boundary_detection_follows_a_fragment_that_breaks_away() {
    boundary_follows_a_breaking_fragment(Backend::Cpu);
}

#[test]
fn on_the_gpu_boundary_detection_follows_a_fragment_that_breaks_away() {
    if gpu_available() {
        boundary_follows_a_breaking_fragment(Backend::Gpu);
    }
}

fn boundary_follows_a_breaking_fragment(backend: Backend) {
    let (cols, rows) = (30, 20);
    // The top six rows break away upwards as one slab; the rest of the block stays.
    let top = 3f64.sqrt() * R * 13.5;
    let particles = fixed_lattice(cols, rows, R, |q| if q[1] > top { [0.0, 5.0] } else { [0.0, 0.0] });
    let x0 = particles.position.clone();
    let mut cfg = config(contact(1e9), None, 0.0);
    cfg.fluid = Some(pore_fluid(1e-15));
    let mut sim = simulate(backend, cfg, particles, BondInput::default());
    // The two rows that face each other across the break, away from the block's sides.
    let facing: Vec<usize> = (0..x0.len())
        .filter(|&k| {
            let (c, w) = col_row(k, cols);
            (w == 13 || w == 14) && c > 0 && c < cols - 1
        })
        .collect();
    let before = sim.fluid().unwrap().boundary.clone();
    assert!(facing.iter().all(|&k| !before[k]), "attached, the rows at the future break are inside");
    // 3 mm apart: beyond the kernel support 2h = 2.8 mm.
    sim.step((6e-4 / sim.dt()).ceil() as u64).unwrap();
    let after = &sim.fluid().unwrap().boundary;
    for &k in &facing {
        assert!(after[k], "particle {k} at {:?} faces the new gap but is not flagged", x0[k]);
    }
}

#[test]
fn shepard_interpolation_reproduces_constants_and_interior_linear_fields() {
    let (x, _, state) = lattice_fluid(30, 30);
    let constant = state.interpolate(&x, &vec![3.5e6; x.len()]);
    assert!(constant.iter().all(|&v| (v - 3.5e6).abs() < 1e-6));
    // A linear field is reproduced where the neighbourhood is symmetric, deep inside.
    let linear: Vec<f64> = x.iter().map(|q| 1e6 + 2e8 * q[0] - 5e7 * q[1]).collect();
    let smooth = state.interpolate(&x, &linear);
    for k in deep_inside(&x) {
        assert!((smooth[k] - linear[k]).abs() < 1e-6 * linear[k].abs(), "particle {k}: {} vs {}", smooth[k], linear[k]);
    }
}
