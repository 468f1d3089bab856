// Shared by every fluid stage (prepended to each at load): the parameter block and the particle
// site, mirrored by `gpu::Params` and `gpu::Site` in rust/core/src/gpu/buffers.rs. Everything is
// f64 (the adapter must have SHADER_F64) and every expression is written in the order of the CPU
// reference (rust/core/src/fluid/pressure.rs), so that the two paths differ only by the device's
// rounding of sqrt and any fused multiply-adds.

struct Params {
    // Particles.
    n: u32,
    // Free-surface rule: 0 = position divergence below `threshold`, 1 = fewer kernel neighbours
    // than `threshold` (the fraction times the typical count).
    rule: u32,
    // Laplacian: 0 = renormalised consistent operator, 1 = the paper's Eq. 11 (softened as the CPU's).
    diffusion: u32,
    // 1 = clamp pressures at `floor` (cavitation).
    cavitation: u32,
    // 1 = free-surface particles feel the gradient too.
    boundary_force: u32,
    // 1 = this update has a time step (velocities from the displacements over `elapsed`).
    moving: u32,
    // Smoothing length h (m) worked out as the CPU's `Wendland` does: 1/h (1/m), the gradient
    // factor's 35/(4 pi h^4) (1/m^4), the support (2h)^2 (m^2) and the Laplacian's 0.01 h^2 (m^2).
    inv_h: f64,
    gradient_scale: f64,
    support2: f64,
    soft: f64,
    // Seconds since the last update (the fluid time step), and the length of each of the explicit
    // steps the pressure equation is integrated in over it (`FluidState::plan_diffusion`).
    elapsed: f64,
    step: f64,
    // D = M k / mu (m^2/s) and alpha_B M (Pa).
    diffusivity: f64,
    source: f64,
    // Cavitation pressure and ambient pressure, Pa (gauge).
    floor: f64,
    ambient: f64,
    threshold: f64,
}

// What the operators read of one particle (the CPU's `Site`): position (m), velocity (m/s),
// pore pressure (Pa), interpolation volume (m^2 per m).
struct Site {
    x: vec2<f64>,
    v: vec2<f64>,
    p: f64,
    volume: f64,
}

const WORKGROUP: u32 = 64u;

// The gradient factor F = -(dW/dr)/r of the Wendland C2 kernel at squared distance r2 < (2h)^2.
fn gradient_factor(r2: f64) -> f64 {
    let a = 1.0 - 0.5 * sqrt(r2) * params.inv_h;
    return params.gradient_scale * a * a * a;
}

// The Laplacian from its two sums over a particle's support, the damped weights times p_j - p_i
// and times r^2 (the CPU's `Diffusion::scaled`): renormalised, or the paper's plain sum.
fn scaled_laplacian(sum: f64, normaliser: f64) -> f64 {
    if params.diffusion == 1u {
        return sum;
    }
    if normaliser > 0.0 {
        return 4.0 * sum / normaliser;
    }
    return 0.0;
}

// One explicit step of an interior particle's pressure p (Pa) with its Laplacian (Pa/m^2) and
// strain rate (1/s), clamped at the cavitation pressure (the CPU's `pressure::Advance`).
fn advanced(p: f64, laplacian: f64, rate: f64) -> f64 {
    let updated = p + params.step * (params.diffusivity * laplacian - params.source * rate);
    // Not max(): WGSL leaves max with a NaN unspecified; a NaN must stay one, as on the CPU.
    if params.cavitation == 1u && updated < params.floor {
        return params.floor;
    }
    return updated;
}

// The particle of a global invocation id laid out in 2D (rows of 65,535 workgroups).
fn particle(id: vec3<u32>) -> u32 {
    return id.x + id.y * 65535u * WORKGROUP;
}
