// Stage 3, run once for each explicit step of an update after the first (none when the update is
// one step), one thread per particle gathering over its kernel neighbours on the particles where
// stage 2 found them (the CPU's `pressure::laplacian` and `pressure::Advance`): the Laplacian of
// the pressures `current`, then `next` = p + dt (D lap p - alpha_B M eps_v_dot) with stage 2's
// strain rate, clamped at the cavitation pressure; the ambient value on the free surface.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> sites: array<Site>;
@group(0) @binding(2) var<storage, read> start: array<u32>;
@group(0) @binding(3) var<storage, read> neighbours: array<u32>;
@group(0) @binding(4) var<storage, read> boundary: array<u32>;
@group(0) @binding(5) var<storage, read> strain_rate: array<f64>;
@group(0) @binding(6) var<storage, read> current: array<f64>;
@group(0) @binding(7) var<storage, read_write> next: array<f64>;

@compute @workgroup_size(WORKGROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = particle(id);
    if i >= params.n {
        return;
    }
    if boundary[i] == 1u {
        next[i] = params.ambient;
        return;
    }
    let me = sites[i].x;
    let p = current[i];
    var laplacian = 0.0lf;
    var normaliser = 0.0lf;
    for (var k = start[i]; k < start[i + 1u]; k++) {
        let j = neighbours[k];
        let other = sites[j];
        let dx = vec2<f64>(other.x.x - me.x, other.x.y - me.y);
        let r2 = dx.x * dx.x + dx.y * dx.y;
        if r2 >= params.support2 {
            continue;
        }
        let damped = other.volume * gradient_factor(r2) * r2 / (r2 + params.soft);
        laplacian += damped * (current[j] - p);
        normaliser += damped * r2;
    }
    next[i] = advanced(p, scaled_laplacian(laplacian, normaliser), strain_rate[i]);
}
