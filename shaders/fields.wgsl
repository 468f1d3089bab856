// Stage 2, one thread per particle gathering over its kernel neighbours (the CPU's `local_fields`
// and the pressure update of `FluidState::push`): the position divergence and the neighbour count
// (free-surface detection; the grains of cracks open to the sea count as free surface too), the
// corrected volumetric strain rate, the Laplacian, then the new pressure after the first explicit
// step: the ambient value on the free surface, else
// p + dt (D lap p - alpha_B M eps_v_dot), clamped at the cavitation pressure (the CPU's
// `pressure::Advance`).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> sites: array<Site>;
@group(0) @binding(2) var<storage, read> start: array<u32>;
@group(0) @binding(3) var<storage, read> neighbours: array<u32>;
@group(0) @binding(4) var<storage, read_write> pressure: array<f64>;
@group(0) @binding(5) var<storage, read_write> boundary: array<u32>;
@group(0) @binding(6) var<storage, read_write> strain_rate: array<f64>;
@group(0) @binding(7) var<storage, read> drained: array<u32>;

// tr(G M^-1), or tr(G) where M is singular (the CPU's `corrected_divergence`).
fn corrected_divergence(g: mat2x2<f64>, m: mat2x2<f64>) -> f64 {
    // Matrices are indexed [row][column] as on the CPU: g[a][b] is column a here, and only
    // transposed pairs are read, so the storage order does not matter.
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let scale = m[0][0] + m[1][1];
    if det != det || det <= 1e-6 * scale * scale {
        return g[0][0] + g[1][1];
    }
    let i00 = m[1][1] / det;
    let i01 = -m[0][1] / det;
    let i10 = -m[1][0] / det;
    let i11 = m[0][0] / det;
    return g[0][0] * i00 + g[0][1] * i10 + g[1][0] * i01 + g[1][1] * i11;
}

@compute @workgroup_size(WORKGROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = particle(id);
    if i >= params.n {
        return;
    }
    let me = sites[i];
    var divergence = 0.0lf;
    var count = 0u;
    var laplacian = 0.0lf;
    var normaliser = 0.0lf;
    var g = mat2x2<f64>(0.0, 0.0, 0.0, 0.0);
    var m = mat2x2<f64>(0.0, 0.0, 0.0, 0.0);
    for (var k = start[i]; k < start[i + 1u]; k++) {
        let other = sites[neighbours[k]];
        let dx = vec2<f64>(other.x.x - me.x.x, other.x.y - me.x.y);
        let r2 = dx.x * dx.x + dx.y * dx.y;
        if r2 >= params.support2 {
            continue;
        }
        let dv = vec2<f64>(other.v.x - me.v.x, other.v.y - me.v.y);
        let w = other.volume * gradient_factor(r2);
        divergence += w * r2;
        count += 1u;
        for (var a = 0; a < 2; a++) {
            for (var b = 0; b < 2; b++) {
                m[a][b] += w * dx[a] * dx[b];
                g[a][b] += w * dv[a] * dx[b];
            }
        }
        let damped = w * r2 / (r2 + params.soft);
        laplacian += damped * (other.p - me.p);
        normaliser += damped * r2;
    }
    let rate = corrected_divergence(g, m);
    // A grain of a crack open to the sea is held as the free surface is (the CPU's `cracks`).
    var free_surface = drained[i] != 0u;
    if params.rule == 0u {
        free_surface = free_surface || divergence < params.threshold;
    } else {
        free_surface = free_surface || f64(count) < params.threshold;
    }
    if free_surface {
        pressure[i] = params.ambient;
    } else {
        pressure[i] = advanced(me.p, scaled_laplacian(laplacian, normaliser), rate);
    }
    boundary[i] = select(0u, 1u, free_surface);
    strain_rate[i] = rate;
}
