//! Cracks open to the sea (`PoreFluid::crack_drainage`, physics.md section 2): the grains of a
//! crack network that reaches the free surface are held at the ambient pressure from the next
//! fluid update on, a network sealed inside the rock keeps its pore pressure, and without the
//! option a crack changes no pressure. On both backends; the GPU gives the CPU's flags in a cut.

#[macro_use]
mod common;
use common::*;
use smsdem_core::fluid::FluidState;
use smsdem_core::gpu::GpuFluid;

const R: f64 = 0.5e-3;
const AMBIENT: f64 = 10e6;
const EXCESS: f64 = 5e6;
const COLS: usize = 30;
const ROWS: usize = 20;

/// The index of lattice site (col, row) in `hex_lattice(COLS, ROWS, ..)`.
fn site(col: usize, row: usize) -> usize {
    row * COLS + col
}

/// Grains on the bonds broken down a column from `from` to `to` (rows): (col, row) with
/// (col, row - 1), which touch in the hexagonal lattice.
fn column_crack(col: usize, from: usize, to: usize) -> Vec<[usize; 2]> {
    (to + 1..=from).rev().map(|w| [site(col, w), site(col, w - 1)]).collect()
}

/// A lattice block at rest at AMBIENT + EXCESS inside (undrained, k = 0: nothing but the
/// boundary values moves a pressure), with a crack from the top edge down to row 9 of column 15
/// and a crack sealed inside, rows 8 to 6 of column 6 (`cracked` false: no crack); returns the
/// pressures and flags after one fluid update and the grains of each crack.
fn cracked_block(backend: Backend, drain: bool, cracked: bool) -> (FluidState, Vec<usize>, Vec<usize>) {
    let x = hex_lattice(COLS, ROWS, R);
    let r = vec![R; x.len()];
    let mut fluid = pore_fluid(0.0);
    fluid.crack_drainage = drain;
    let mut state = FluidState::new(fluid, AMBIENT, None, &x, &r).unwrap();
    if backend == Backend::Gpu {
        state.set_gpu(Some(GpuFluid::new().unwrap()));
    }
    state.set_pressure(vec![AMBIENT + EXCESS; x.len()], &x, &r).unwrap();
    let (open, sealed) = (column_crack(15, ROWS - 1, 9), column_crack(6, 8, 6));
    for [i, j] in open.iter().chain(&sealed).filter(|_| cracked) {
        state.crack(*i as u32, *j as u32);
    }
    state.begin_update(&x, &r, 1e-7);
    state.finish_update(&x, &r);
    let grains = |c: &[[usize; 2]]| {
        let mut g: Vec<usize> = c.iter().flatten().copied().collect();
        g.dedup();
        g
    };
    (state, grains(&open), grains(&sealed))
}

fn a_crack_that_reaches_the_surface_drains_and_a_sealed_one_does_not(backend: Backend) {
    let (state, open, sealed) = cracked_block(backend, true, true);
    let (uncracked, _, _) = cracked_block(backend, true, false);
    let rule = &uncracked.boundary;
    assert!(rule[open[0]] && open[1..].iter().all(|&g| !rule[g]), "the crack starts on the free surface and runs inside");
    for &g in &open {
        assert!(state.boundary[g], "grain {g} of the open crack is not held");
        assert_eq!(state.pressure[g], AMBIENT, "grain {g} of the open crack");
    }
    for &g in &sealed {
        assert!(!state.boundary[g]);
        assert_eq!(state.pressure[g], AMBIENT + EXCESS, "grain {g} of the sealed crack");
    }
    assert_eq!(state.cracks().drained_count(), open.len());
    // Nothing else changed: the free surface is the rule's and the open crack's, and every grain
    // is at the ambient pressure exactly where it is held.
    for (g, (&p, &held)) in state.pressure.iter().zip(&state.boundary).enumerate() {
        assert_eq!(held, rule[g] || open.contains(&g), "grain {g}");
        assert_eq!(p, if held { AMBIENT } else { AMBIENT + EXCESS }, "grain {g}");
    }
}

fn without_crack_drainage_a_crack_changes_no_pressure(backend: Backend) {
    let (state, _, _) = cracked_block(backend, false, true);
    let (uncracked, _, _) = cracked_block(backend, false, false);
    assert_eq!(state.boundary, uncracked.boundary, "the free surface is the rule's alone");
    assert_eq!(state.pressure, uncracked.pressure);
    assert_eq!(state.cracks().drained_count(), 0);
}

on_both_backends!(a_crack_that_reaches_the_surface_drains_and_a_sealed_one_does_not, without_crack_drainage_a_crack_changes_no_pressure);

/// `cut_block` at 20 MPa (k = 1e-13 m^2) with its cracks draining.
fn draining_cut(backend: Backend) -> smsdem_core::Simulation {
    let mut fluid = pore_fluid(1e-13);
    (fluid.smoothing_length, fluid.crack_drainage) = (2.8e-3, true);
    cut_block_in(None, Some(fluid), 20e6, backend)
}

#[test]
fn in_a_cut_the_gpu_drains_the_cpus_cracks() {
    if !gpu_available() {
        return;
    }
    let (mut cpu, mut gpu) = (draining_cut(Backend::Cpu), draining_cut(Backend::Gpu));
    cpu.step(1_000).unwrap();
    gpu.step(1_000).unwrap();
    let (c, g) = (cpu.fluid().unwrap(), gpu.fluid().unwrap());
    assert!(c.cracks().drained_count() > 0, "the cut must open cracks to the sea");
    assert_eq!(c.cracks().drained_count(), g.cracks().drained_count());
    assert_eq!(c.boundary, g.boundary, "free-surface flags, drained grains included, must be identical");
    let worst = c.pressure.iter().zip(&g.pressure).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    // As gpu_parity's thousand steps of this cut: rounding fed back through the DEM.
    assert!(worst <= 1e-9 * 20e6, "pressures differ by {worst:.3e} Pa");
}
