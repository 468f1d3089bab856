// Stage 1: the sites the operators read, with each particle's mean velocity since the last update
// (the displacement over `elapsed`), midway between its two positions, where that chord is its
// velocity (so a rigid rotation reads as no dilation, as on the CPU); the positions are remembered
// for the next update. An update without a time step (a pressure set by the user) sees the
// particles at rest where they are.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> position: array<vec2<f64>>;
@group(0) @binding(2) var<storage, read_write> last: array<vec2<f64>>;
@group(0) @binding(3) var<storage, read> pressure: array<f64>;
@group(0) @binding(4) var<storage, read> volume: array<f64>;
@group(0) @binding(5) var<storage, read_write> sites: array<Site>;

@compute @workgroup_size(WORKGROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = particle(id);
    if i >= params.n {
        return;
    }
    let x = position[i];
    var at = x;
    var v = vec2<f64>(0.0, 0.0);
    if params.moving == 1u {
        let l = last[i];
        v = vec2<f64>((x.x - l.x) / params.elapsed, (x.y - l.y) / params.elapsed);
        at = vec2<f64>((x.x + l.x) * 0.5, (x.y + l.y) * 0.5);
        last[i] = x;
    }
    sites[i] = Site(at, v, pressure[i], volume[i]);
}
