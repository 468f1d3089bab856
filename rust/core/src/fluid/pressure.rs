//! The smoothed-particle operators of the pore-pressure equation (physics.md section 2), evaluated
//! at one particle from its kernel neighbours. With grad_i W_ij = F_ij (x_j - x_i), F the kernel's
//! gradient factor (`kernel::gradient_factor`), and dx = x_j - x_i, r = |dx|:
//!
//! - position divergence  div r_i = sum_j V_j F r^2 (= -sum_j V_j |x_ij| dW/dr);
//! - corrected strain rate eps_v_dot_i = tr(G M^-1), G = sum_j V_j F (v_j - v_i) (x) dx and
//!   M = sum_j V_j F dx (x) dx, so that a linear velocity field is exact and a rigid motion gives 0;
//! - consistent Laplacian: physics.md's lap p_i = sum_j V_j 2 (p_j - p_i) F r^2 / (r^2 + 0.01 h^2),
//!   renormalised per particle so that it is exact for p = |x - x_i|^2 wherever the particle sits:
//!   lap p_i = 4 sum_j V_j (p_j - p_i) F s_ij / sum_j V_j r^2 F s_ij with s_ij = r^2/(r^2 + 0.01 h^2).
//!   Inside a lattice this removes a 2 % bias of the lattice sum, and near a free surface it restores
//!   the flux lost with the cut support: it halved the consolidation error (tests/fluid_physics.rs).
//!   The paper's Eq. 11 as printed (`Diffusion::Paper`) is the plain sum without the factor 2, half
//!   the Laplacian (1.93 instead of 4 for x^2 + y^2 on a lattice);
//! - difference-form gradient grad p_i = sum_j V_j (p_j - p_i) F dx, exactly zero for uniform p.

use super::kernel::Wendland;
use super::neighbours::KernelPairs;

/// The Laplacian operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Diffusion {
    /// The renormalised consistent operator (module notes): exact for a quadratic everywhere.
    Consistent,
    /// The paper's Eq. 11 as printed: sum_j V_j (p_j - p_i) F r^2 / (r^2 + 0.01 h^2), half the Laplacian.
    Paper,
}

/// What the first fluid pass finds at one particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LocalFields {
    /// Position divergence, dimensionless (about 2 inside).
    pub divergence: f64,
    /// Neighbours inside the support.
    pub neighbours: u32,
    /// Volumetric strain rate, 1/s.
    pub strain_rate: f64,
    /// Laplacian of the pore pressure, Pa/m^2.
    pub laplacian: f64,
}

/// Divergence tr(G M^-1) of the velocity field whose difference sums are G (see the module notes).
/// Where M is singular (a particle with collinear or no neighbours) the uncorrected tr(G) is used.
#[inline]
pub fn corrected_divergence(g: [[f64; 2]; 2], m: [[f64; 2]; 2]) -> f64 {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let scale = m[0][0] + m[1][1];
    // NaN-safe: a determinant that is not clearly positive (or not a number) means no correction.
    if det.is_nan() || det <= 1e-6 * scale * scale {
        return g[0][0] + g[1][1];
    }
    let inv = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]];
    g[0][0] * inv[0][0] + g[0][1] * inv[1][0] + g[1][0] * inv[0][1] + g[1][1] * inv[1][1]
}

/// What the operators read of one particle, packed so that a neighbour costs one cache line.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Site {
    /// Position, m.
    pub x: [f64; 2],
    /// Velocity, m/s.
    pub v: [f64; 2],
    /// Pore pressure, Pa.
    pub p: f64,
    /// Interpolation volume, m^2 per m.
    pub volume: f64,
}

/// The neighbours of particle `i` inside the kernel support, each with its site, dx = x_j - x_i (m),
/// r^2 (m^2) and the gradient factor F (1/m^4), in list order.
#[inline]
fn in_support<'a>(i: usize, sites: &'a [Site], k: &'a KernelPairs) -> impl Iterator<Item = (usize, &'a Site, [f64; 2], f64, f64)> + 'a {
    let (me, support2, kernel) = (sites[i].x, 4.0 * k.h * k.h, Wendland::new(k.h));
    k.of(i).filter_map(move |j| {
        let other = &sites[j];
        let dx = [other.x[0] - me[0], other.x[1] - me[1]];
        let r2 = dx[0] * dx[0] + dx[1] * dx[1];
        (r2 < support2).then(|| (j, other, dx, r2, kernel.gradient_factor(r2.sqrt())))
    })
}

/// A neighbour inside the support as the first pass leaves it for the second: its index and its
/// weight V_j F_ij (m^-2), so that the gradient needs no square root and no support test.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Weighted {
    pub j: u32,
    pub w: f64,
}

/// The first pass at particle `i`; `keep` receives each neighbour inside the support, in list order.
#[inline]
pub fn local_fields(i: usize, sites: &[Site], k: &KernelPairs, diffusion: Diffusion, mut keep: impl FnMut(Weighted)) -> LocalFields {
    let me = sites[i];
    let soft = 0.01 * k.h * k.h;
    let mut out = LocalFields::default();
    let (mut g, mut m) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
    let mut normaliser = 0.0;
    for (j, other, dx, r2, f) in in_support(i, sites, k) {
        let dv = [other.v[0] - me.v[0], other.v[1] - me.v[1]];
        let w = other.volume * f;
        keep(Weighted { j: j as u32, w });
        out.divergence += w * r2;
        out.neighbours += 1;
        for a in 0..2 {
            for b in 0..2 {
                m[a][b] += w * dx[a] * dx[b];
                g[a][b] += w * dv[a] * dx[b];
            }
        }
        let damped = w * r2 / (r2 + soft);
        out.laplacian += damped * (other.p - me.p);
        normaliser += damped * r2;
    }
    out.laplacian = match diffusion {
        Diffusion::Consistent if normaliser > 0.0 => 4.0 * out.laplacian / normaliser,
        Diffusion::Consistent => 0.0,
        Diffusion::Paper => out.laplacian,
    };
    out.strain_rate = corrected_divergence(g, m);
    out
}

/// Difference-form pressure gradient at particle `i`, Pa/m, over its neighbours inside the support
/// with their weights as the first pass found them.
#[inline]
pub fn pressure_gradient(i: usize, sites: &[Site], support: &[Weighted]) -> [f64; 2] {
    let (me, p) = (sites[i].x, sites[i].p);
    support.iter().fold([0.0; 2], |grad, n| {
        let other = &sites[n.j as usize];
        let dx = [other.x[0] - me[0], other.x[1] - me[1]];
        let w = n.w * (other.p - p);
        [grad[0] + w * dx[0], grad[1] + w * dx[1]]
    })
}
