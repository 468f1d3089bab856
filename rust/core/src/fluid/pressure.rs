//! The smoothed-particle operators of the pore-pressure equation (physics.md section 2), evaluated
//! at one particle from its kernel neighbours. With grad_i W_ij = F_ij (x_j - x_i), F the kernel's
//! gradient factor (`kernel::Wendland::gradient_factor`), and dx = x_j - x_i, r = |dx|:
//!
//! - position divergence  div r_i = sum_j V_j F r^2 (= -sum_j V_j |x_ij| dW/dr);
//! - corrected strain rate eps_v_dot_i = tr(G M^-1), G = sum_j V_j F (v_j - v_i) (x) dx and
//!   M = sum_j V_j F dx (x) dx, so that a linear velocity field is exact and a rigid motion gives 0;
//! - consistent Laplacian: physics.md's lap p_i = sum_j V_j 2 (p_j - p_i) F r^2 / (r^2 + 0.01 h^2),
//!   renormalised per particle so that it is exact for p = |x - x_i|^2 wherever the particle sits:
//!   lap p_i = 4 sum_j V_j (p_j - p_i) F s_ij / sum_j V_j r^2 F s_ij with s_ij = r^2/(r^2 + 0.01 h^2).
//!   Inside a lattice this removes a 2 % bias of the lattice sum, and near a free surface it restores
//!   the flux lost with the cut support: it halved the consolidation error (tests/fluid_physics.rs).
//!   The paper's Eq. 11 (`Diffusion::Paper`), with physics.md's 0.01 h^2 softening (about 1 %), is the
//!   plain sum without the factor 2, half
//!   the Laplacian (1.93 instead of 4 for x^2 + y^2 on a lattice);
//! - symmetric gradient of the excess over the ambient pressure p0,
//!   grad p_i = sum_j V_j ((p_i - p0) + (p_j - p0)) F dx: exactly zero at the ambient pressure, and
//!   the forces -grad p_i pi R_i^2 t it gives are pairwise equal and opposite (pi R^2 t / V is the
//!   same 1 - n0 for every particle), so the pore pressure's net force on the rock is zero, as it
//!   is in the continuum with the water outside at p0. Not physics.md's difference form
//!   sum_j V_j (p_j - p_i) F dx: where a particle's support is cut (near a free surface, in a
//!   crack) that form's own-pressure term, -(p_i - p0) sum_j V_j F dx, pushes a compressed
//!   particle towards its neighbours, compressing it further. That fed on itself: in a cut of the
//!   white rock at 30 MPa one grain reached 1.9 km/s and the fluid did 126 times the tool's work
//!   (benchmarks/RESULTS.md, "A grain flung by its own pressure"). Here the own-pressure term
//!   pushes it back, a spring (tests/fluid_physics.rs, `a_loose_grain_in_a_pore_...`). The two forms
//!   differ by 2 (p_i - p0) sum_j V_j F dx, zero only where the neighbours' volumes sit
//!   symmetrically; in a packing of unequal grains it is not, even far from a surface: the price of
//!   the balance (docs/decisions.md; benchmarks/RESULTS.md, "The symmetric gradient's zero-order error").

use super::kernel::Wendland;
#[cfg(target_arch = "x86_64")]
use super::lanes::Avx2;
use super::lanes::Lanes;
use super::neighbours::KernelPairs;

/// The Laplacian's softening of r^2 in its denominator, in h^2 (physics.md: r^2 + 0.01 h^2), which
/// keeps a neighbour almost on top of a particle from weighing without bound.
pub const LAPLACIAN_SOFTENING: f64 = 0.01;

/// The Laplacian operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Diffusion {
    /// The renormalised consistent operator (module notes): exact for a quadratic everywhere.
    Consistent,
    /// The paper's Eq. 11 with physics.md's softening: sum_j V_j (p_j - p_i) F r^2 / (r^2 + 0.01 h^2),
    /// half the Laplacian (Eq. 11 as printed has no 0.01 h^2, which changes it by about 1 %).
    Paper,
}

impl Diffusion {
    /// The operator from its sums over a particle's support: `sum` of the damped weights V_j F s_ij
    /// times whatever they weigh (p_j - p_i, or 1 for the weights' own sum) and `normaliser` of
    /// those weights times r^2. The consistent operator renormalises by the normaliser (module
    /// notes); the paper's is the plain sum.
    #[inline]
    pub fn scaled(self, sum: f64, normaliser: f64) -> f64 {
        match self {
            Diffusion::Consistent if normaliser > 0.0 => 4.0 * sum / normaliser,
            Diffusion::Consistent => 0.0,
            Diffusion::Paper => sum,
        }
    }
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
    /// The Laplacian's normaliser sum_j d_ij r^2 (dimensionless; module notes), for the
    /// diffusion's later steps (`laplacian`).
    pub normaliser: f64,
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
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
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

/// Particles the first pass evaluates side by side, one per SIMD lane (`lanes`). Each lane walks
/// its own particle's list in order and adds nothing (+0) for what lies outside the support, so
/// every particle's sums are the ones it would add alone, in the order the GPU adds them: the lanes
/// change the speed, not the numbers.
pub const LANES: usize = 4;

/// f64 values per `Site`, in field order: x, y, vx, vy, p, volume.
const SITE: usize = 6;
const _: () = assert!(std::mem::size_of::<Site>() == SITE * std::mem::size_of::<f64>());

/// The first pass at particles `first..first + LANES` (lanes past the last particle give zeros).
/// `keep(entry, w, d)` receives the weight w = V_j F_ij and the Laplacian's damped weight
/// d = w s_ij (both m^-2; 0 outside the support) of every entry of these particles' kernel lists
/// (`KernelPairs::lists`), for the gradient pass and the diffusion's later steps.
#[inline]
pub fn local_fields(
    first: usize,
    sites: &[Site],
    k: &KernelPairs,
    diffusion: Diffusion,
    keep: impl FnMut(usize, f64, f64),
) -> [LocalFields; LANES] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: this CPU has AVX2.
        return unsafe { local_fields_avx2(first, sites, k, diffusion, keep) };
    }
    local_fields_one_lane(first, sites, k, diffusion, keep)
}

/// `local_fields` one particle at a time, in plain f64.
fn local_fields_one_lane(
    first: usize,
    sites: &[Site],
    k: &KernelPairs,
    diffusion: Diffusion,
    mut keep: impl FnMut(usize, f64, f64),
) -> [LocalFields; LANES] {
    std::array::from_fn(|l| first_pass::<f64, 1>(first + l, sites, k, diffusion, &mut keep)[0])
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn local_fields_avx2(
    first: usize,
    sites: &[Site],
    k: &KernelPairs,
    diffusion: Diffusion,
    keep: impl FnMut(usize, f64, f64),
) -> [LocalFields; LANES] {
    first_pass::<Avx2, LANES>(first, sites, k, diffusion, keep)
}

/// Where particles `index` start in the sites as f64; each must be below `n`, the particle count.
#[inline(always)]
fn rows<const N: usize>(index: [usize; N], n: usize) -> [usize; N] {
    let mut rows = [0; N];
    for l in 0..N {
        assert!(index[l] < n, "a kernel neighbour outside the particles");
        rows[l] = SITE * index[l];
    }
    rows
}

/// `local_fields` for particles `first..first + N` in the lanes `V`.
#[inline(always)]
fn first_pass<V: Lanes<N>, const N: usize>(
    first: usize,
    sites: &[Site],
    k: &KernelPairs,
    diffusion: Diffusion,
    mut keep: impl FnMut(usize, f64, f64),
) -> [LocalFields; N] {
    let (start, listed) = k.lists();
    let flat: &[f64] = bytemuck::cast_slice(sites);
    let (support2, soft, kernel) = (V::splat(4.0 * k.h * k.h), V::splat(LAPLACIAN_SOFTENING * k.h * k.h), Wendland::new(k.h));
    let (mut own, mut begin, mut len) = ([0; N], [0; N], [0; N]);
    for l in 0..N {
        own[l] = (first + l).min(sites.len() - 1);
        begin[l] = start[own[l]] as usize;
        if first + l < sites.len() {
            len[l] = start[own[l] + 1] as usize - begin[l];
        }
    }
    // SAFETY: `rows` keeps every row inside `flat`, SITE f64 per particle.
    let [x, y, vx, vy, p, _] = unsafe { V::load_sites(flat, rows(own, sites.len())) };
    let zero = V::splat(0.0);
    let (mut divergence, mut laplacian, mut normaliser, mut m, mut g) = (zero, zero, zero, [[zero; 2]; 2], [[zero; 2]; 2]);
    let mut neighbours = [0; N];
    for t in 0..len.into_iter().max().unwrap_or(0) {
        // A lane whose list has ended reads its own site and adds nothing.
        let (mut active, mut j) = (0, own);
        for l in 0..N {
            if t < len[l] {
                active |= 1 << l;
                j[l] = listed[begin[l] + t] as usize;
            }
        }
        // SAFETY: as for this lane's own site.
        let [ox, oy, ovx, ovy, op, volume] = unsafe { V::load_sites(flat, rows(j, sites.len())) };
        let dx = [ox - x, oy - y];
        let r2 = dx[0] * dx[0] + dx[1] * dx[1];
        let inside = r2.below(support2) & active;
        let entry: [usize; N] = std::array::from_fn(|l| begin[l] + t);
        if inside == 0 {
            (0..N).filter(|l| active >> l & 1 == 1).for_each(|l| keep(entry[l], 0.0, 0.0));
            continue;
        }
        let w = (volume * kernel.gradient_factor(r2.sqrt())).keep(inside);
        let damped = w * r2 / (r2 + soft);
        let (weights, damped_weights) = (w.to_array(), damped.to_array());
        for l in (0..N).filter(|l| active >> l & 1 == 1) {
            keep(entry[l], weights[l], damped_weights[l]);
            neighbours[l] += inside >> l & 1;
        }
        let dv = [ovx - vx, ovy - vy];
        divergence = divergence + w * r2;
        for a in 0..2 {
            for b in 0..2 {
                m[a][b] = m[a][b] + w * dx[a] * dx[b];
                g[a][b] = g[a][b] + w * dv[a] * dx[b];
            }
        }
        laplacian = laplacian + damped * (op - p);
        normaliser = normaliser + damped * r2;
    }
    let lanes = |m: [[V; 2]; 2]| m.map(|row| row.map(V::to_array));
    let (divergence, laplacian, normaliser, m, g) =
        (divergence.to_array(), laplacian.to_array(), normaliser.to_array(), lanes(m), lanes(g));
    std::array::from_fn(|l| LocalFields {
        divergence: divergence[l],
        neighbours: neighbours[l],
        strain_rate: corrected_divergence(
            [[g[0][0][l], g[0][1][l]], [g[1][0][l], g[1][1][l]]],
            [[m[0][0][l], m[0][1][l]], [m[1][0][l], m[1][1][l]]],
        ),
        laplacian: diffusion.scaled(laplacian[l], normaliser[l]),
        normaliser: normaliser[l],
    })
}

/// The sum a_i of the weights of particle `i`'s Laplacian, m^-2, for particles at `x` with
/// interpolation volumes `volume`: the operator is lap p_i = sum_j c_ij (p_j - p_i) with every
/// c_ij >= 0 (the kernel's gradient factor is never negative), and a_i = sum_j c_ij. An explicit
/// update p_i += D dt lap p_i makes the new p_i a weighted mean of the old p_i and its
/// neighbours' while D dt a_i <= 1, so no pressure overshoots and none grows: the diffusion's
/// stability limit.
pub fn laplacian_weight(i: usize, x: &[[f64; 2]], volume: &[f64], k: &KernelPairs, diffusion: Diffusion) -> f64 {
    let (h2, kernel) = (k.h * k.h, Wendland::new(k.h));
    let (mut sum, mut normaliser) = (0.0, 0.0);
    for j in k.of(i) {
        let r2 = (x[j][0] - x[i][0]).powi(2) + (x[j][1] - x[i][1]).powi(2);
        if r2 < 4.0 * h2 {
            let damped = volume[j] * kernel.gradient_factor(r2.sqrt()) * r2 / (r2 + LAPLACIAN_SOFTENING * h2);
            sum += damped;
            normaliser += damped * r2;
        }
    }
    diffusion.scaled(sum, normaliser)
}

/// The Laplacian of the pressures `p` (Pa/m^2) at particle `i`, from the damped weights `damped`
/// (m^-2) of its kernel list `listed` and its `normaliser` as the first pass found them (`keep` of
/// `local_fields`, `LocalFields::normaliser`): the first pass's Laplacian of the same pressures,
/// bit for bit (an entry outside the support weighs 0 and adds nothing). The diffusion's later
/// steps use it, on the particles where the update's first pass found them.
#[inline]
pub fn laplacian(i: usize, p: &[f64], listed: &[u32], damped: &[f64], normaliser: f64, diffusion: Diffusion) -> f64 {
    let sum = listed.iter().zip(damped).fold(0.0, |sum, (&j, &d)| sum + d * (p[j as usize] - p[i]));
    diffusion.scaled(sum, normaliser)
}

/// One explicit step of the pressure equation at a particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advance {
    /// Length of the step, s.
    pub dt: f64,
    /// D = M k / mu, m^2/s.
    pub diffusivity: f64,
    /// alpha_B M, Pa.
    pub source: f64,
    /// Lowest pressure (the cavitation clamp, or -inf), Pa.
    pub floor: f64,
    /// The free surface's pressure, Pa.
    pub ambient: f64,
}

impl Advance {
    /// p + dt (D lap p - alpha_B M eps_v_dot) clamped at the floor, from pressure `p` (Pa), its
    /// Laplacian (Pa/m^2) and the strain rate (1/s); the ambient pressure on the free surface.
    /// A NaN stays NaN (`f64::max` would turn it into the floor), so that a diverging pressure
    /// reaches the particles' forces and the run stops with the particle.
    #[inline]
    pub fn pressure(&self, p: f64, laplacian: f64, strain_rate: f64, boundary: bool) -> f64 {
        if boundary {
            return self.ambient;
        }
        let updated = p + self.dt * (self.diffusivity * laplacian - self.source * strain_rate);
        if updated < self.floor {
            self.floor
        } else {
            updated
        }
    }
}

/// Pressure gradient at particle `i`, Pa/m, in the symmetric form of the excess over `ambient` (Pa;
/// module notes), over its kernel list `listed` with the weights the first pass found (0 outside
/// the support, which adds nothing).
#[inline]
pub fn pressure_gradient(i: usize, sites: &[Site], listed: &[u32], weights: &[f64], ambient: f64) -> [f64; 2] {
    let (me, excess) = (sites[i].x, sites[i].p - ambient);
    listed.iter().zip(weights).fold([0.0; 2], |grad, (&j, &w)| {
        let other = &sites[j as usize];
        let dx = [other.x[0] - me[0], other.x[1] - me[1]];
        let w = w * (excess + (other.p - ambient));
        [grad[0] + w * dx[0], grad[1] + w * dx[1]]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A jittered hexagonal patch (with a hole and a loose particle) whose sites move and carry
    /// pressures that vary from particle to particle; 103 of them, so the last group is partial.
    fn patch() -> (Vec<Site>, KernelPairs) {
        let (spacing, h) = (1.25e-3, 1.4e-3);
        let mut noise = 12345_u64;
        let mut next = move || {
            noise = noise.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (noise >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut sites = Vec::new();
        for row in 0..10 {
            for col in 0..11 {
                let x = [(col as f64 + 0.5 * (row % 2) as f64) * spacing, row as f64 * spacing * 0.866];
                if (row, col) == (5, 5) || (row, col) == (5, 6) {
                    continue;
                }
                sites.push(Site {
                    x: [x[0] + 0.4 * spacing * next(), x[1] + 0.4 * spacing * next()],
                    v: [next(), next()],
                    p: 2e7 * (1.0 + next()),
                    volume: 1.3e-6 * (1.0 + 0.1 * next()),
                });
            }
        }
        sites.truncate(102);
        sites.push(Site { x: [1.0, 1.0], v: [0.0; 2], p: 0.0, volume: 1e-6 });
        let x: Vec<[f64; 2]> = sites.iter().map(|s| s.x).collect();
        (sites, KernelPairs::new(h, &x))
    }

    type Pass<'a> = &'a dyn Fn(usize, &mut dyn FnMut(usize, f64, f64)) -> [LocalFields; LANES];

    /// Every particle's fields, and the weights and damped weights of its list entries, by `pass`.
    fn run(sites: &[Site], pass: Pass) -> (Vec<LocalFields>, Vec<f64>, Vec<f64>) {
        let entries = 4 * sites.len() * sites.len();
        let (mut fields, mut weights, mut damped) = (Vec::new(), vec![f64::NAN; entries], vec![f64::NAN; entries]);
        for first in (0..sites.len()).step_by(LANES) {
            let group = pass(first, &mut |entry, w, d| (weights[entry], damped[entry]) = (w, d));
            fields.extend(group.into_iter().take(sites.len() - first));
        }
        (fields, weights, damped)
    }

    fn bits(f: &LocalFields) -> [u64; 5] {
        [f.divergence.to_bits(), f.neighbours as u64, f.strain_rate.to_bits(), f.laplacian.to_bits(), f.normaliser.to_bits()]
    }

    #[test]
    fn the_simd_lanes_give_the_bits_of_one_particle_at_a_time() {
        let (sites, k) = patch();
        let entries = k.lists().1.len();
        let (single, weights, damped) = run(&sites, &|first, keep| local_fields_one_lane(first, &sites, &k, Diffusion::Consistent, keep));
        assert!(single.iter().any(|f| f.neighbours == 0), "the loose particle");
        assert!(single.iter().map(|f| f.neighbours).max() > Some(12));
        assert!(weights[..entries].iter().chain(&damped[..entries]).all(|w| w.is_finite()), "weights for every entry");
        assert!(weights[..entries].contains(&0.0), "entries outside the support");
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: this CPU has AVX2.
            let lanes = run(&sites, &|first, keep| unsafe { local_fields_avx2(first, &sites, &k, Diffusion::Consistent, keep) });
            for (i, (a, b)) in single.iter().zip(&lanes.0).enumerate() {
                assert_eq!(bits(a), bits(b), "particle {i}: {a:?} against {b:?}");
            }
            let same = |a: &[f64], b: &[f64]| a[..entries].iter().zip(b).all(|(a, b)| a.to_bits() == b.to_bits());
            assert!(same(&weights, &lanes.1), "the weights of the list entries");
            assert!(same(&damped, &lanes.2), "the damped weights of the list entries");
            return;
        }
        eprintln!("no AVX2 here: only the one-lane path ran");
    }
    #[test]
    fn a_later_steps_laplacian_from_the_kept_weights_is_the_first_pass_laplacian_bit_for_bit() {
        // The weights kept from a pass over one pressure field, applied to another, give what a
        // first pass over that other field gives.
        let (sites, k) = patch();
        let (start, listed) = k.lists();
        let mut moved = sites.clone();
        moved.iter_mut().enumerate().for_each(|(i, s)| s.p = 1e6 * ((i * 7919) % 101) as f64);
        let p: Vec<f64> = moved.iter().map(|s| s.p).collect();
        for diffusion in [Diffusion::Consistent, Diffusion::Paper] {
            let (kept, _, damped) = run(&sites, &|first, keep| local_fields_one_lane(first, &sites, &k, diffusion, keep));
            let (fresh, _, _) = run(&moved, &|first, keep| local_fields_one_lane(first, &moved, &k, diffusion, keep));
            for (i, f) in fresh.iter().enumerate() {
                let list = start[i] as usize..start[i + 1] as usize;
                let again = laplacian(i, &p, &listed[list.clone()], &damped[list], kept[i].normaliser, diffusion);
                assert_eq!(again.to_bits(), f.laplacian.to_bits(), "{diffusion:?}, particle {i}: {again:e} vs {:e}", f.laplacian);
            }
        }
    }

    #[test]
    fn the_consistent_laplacian_is_exact_for_a_quadratic_about_any_particle_with_neighbours() {
        // The patch has edges, a hole and a loose particle: supports cut every way.
        let (mut sites, k) = patch();
        let mut checked = 0;
        for i in 0..sites.len() {
            let centre = sites[i].x;
            // No offset: one of 5 MPa would round the m^2-sized differences away.
            sites.iter_mut().for_each(|s| s.p = (s.x[0] - centre[0]).powi(2) + (s.x[1] - centre[1]).powi(2));
            let first = i - i % LANES;
            let local = local_fields_one_lane(first, &sites, &k, Diffusion::Consistent, |_, _, _| ())[i - first];
            if local.neighbours == 0 {
                assert_eq!(local.laplacian, 0.0, "particle {i} has no neighbours");
                continue;
            }
            assert!((local.laplacian / 4.0 - 1.0).abs() < 1e-9, "particle {i}: {}", local.laplacian);
            checked += 1;
        }
        assert!(checked > 100);
    }

    #[test]
    fn a_step_clamps_at_the_floor_but_keeps_a_nan_for_the_divergence_check() {
        let step = Advance { dt: 1e-6, diffusivity: 1.0, source: 2e9, floor: -99e3, ambient: 0.0 };
        assert_eq!(step.pressure(0.0, 0.0, 1e3, false), -99e3, "dilating at 1000/s for 1 us: 2 MPa of suction, below the floor");
        assert_eq!(step.pressure(0.0, 0.0, 1.0, false), -2e3, "at 1/s: 2 kPa, above it");
        assert_eq!(step.pressure(0.0, 2e6, 0.0, false), 2.0, "1 m^2/s on 2 MPa/m^2 for 1 us");
        assert_eq!(step.pressure(5.0, f64::NAN, 0.0, true), 0.0, "the free surface holds the ambient");
        assert!(step.pressure(0.0, f64::NAN, 0.0, false).is_nan());
    }

    #[test]
    fn the_laplacian_weight_is_minus_the_laplacian_of_a_unit_spike() {
        // lap p_i = sum_j c_ij (p_j - p_i): with p = 1 at i and 0 elsewhere it is -a_i.
        let (mut sites, k) = patch();
        let x: Vec<[f64; 2]> = sites.iter().map(|s| s.x).collect();
        let volume: Vec<f64> = sites.iter().map(|s| s.volume).collect();
        for diffusion in [Diffusion::Consistent, Diffusion::Paper] {
            for i in [0, 17, 50, 101] {
                sites.iter_mut().enumerate().for_each(|(j, s)| s.p = if j == i { 1.0 } else { 0.0 });
                let first = i - i % LANES;
                let lap = local_fields_one_lane(first, &sites, &k, diffusion, |_, _, _| {})[i - first].laplacian;
                let a = laplacian_weight(i, &x, &volume, &k, diffusion);
                assert!(a > 0.0 && (lap + a).abs() <= 1e-12 * a, "{diffusion:?}, particle {i}: lap {lap:.6e}, a {a:.6e}");
            }
        }
    }
}
