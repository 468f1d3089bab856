// Stage 4, one thread per particle gathering over its kernel neighbours (the CPU's
// `pressure_gradient`): the symmetric gradient of the new pressures' excess over the ambient
// pressure and the coupling force -grad p pi R^2 t the DEM applies in its next step; none on
// free-surface particles under the paper's rule.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> sites: array<Site>;
@group(0) @binding(2) var<storage, read> start: array<u32>;
@group(0) @binding(3) var<storage, read> neighbours: array<u32>;
@group(0) @binding(4) var<storage, read> pressure: array<f64>;
@group(0) @binding(5) var<storage, read> boundary: array<u32>;
@group(0) @binding(6) var<storage, read> area: array<f64>;
@group(0) @binding(7) var<storage, read_write> force: array<vec2<f64>>;

@compute @workgroup_size(WORKGROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = particle(id);
    if i >= params.n {
        return;
    }
    if boundary[i] == 1u && params.boundary_force == 0u {
        force[i] = vec2<f64>(0.0, 0.0);
        return;
    }
    let me = sites[i].x;
    let excess = pressure[i] - params.ambient;
    var grad = vec2<f64>(0.0, 0.0);
    for (var k = start[i]; k < start[i + 1u]; k++) {
        let j = neighbours[k];
        let other = sites[j];
        let dx = vec2<f64>(other.x.x - me.x, other.x.y - me.y);
        let r2 = dx.x * dx.x + dx.y * dx.y;
        if r2 >= params.support2 {
            continue;
        }
        let w = other.volume * gradient_factor(r2) * (excess + (pressure[j] - params.ambient));
        grad = vec2<f64>(grad.x + w * dx.x, grad.y + w * dx.y);
    }
    force[i] = vec2<f64>(-grad.x * area[i], -grad.y * area[i]);
}
