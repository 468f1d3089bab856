//! Every WGSL stage parses and validates with naga, as wgpu will compile it (f64 in shaders),
//! without a GPU.

use smsdem_core::gpu::device::{source, STAGES};

#[test]
fn every_shader_validates() {
    for (name, stage) in STAGES {
        let module = naga::front::wgsl::parse_str(&source(stage)).unwrap_or_else(|e| panic!("{name}.wgsl: {}", e.emit_to_string(stage)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::FLOAT64)
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}.wgsl: {e:?}"));
    }
}

/// Byte offset of every member of the WGSL struct `name` as naga lays it out, and its size.
fn wgsl_layout(name: &str) -> (Vec<(String, usize)>, usize) {
    let module = naga::front::wgsl::parse_str(&source(STAGES[0].1)).unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let (handle, ty) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap();
    let naga::TypeInner::Struct { members, .. } = &ty.inner else { panic!("{name} is not a struct") };
    let offsets = members.iter().map(|m| (m.name.clone().unwrap(), m.offset as usize)).collect();
    (offsets, layouter[handle].size as usize)
}

#[test]
fn the_host_structs_match_their_wgsl_mirrors() {
    use smsdem_core::fluid::pressure::Site;
    use smsdem_core::gpu::buffers::Params;
    use std::mem::{offset_of, size_of};
    let params = [
        ("n", offset_of!(Params, n)),
        ("rule", offset_of!(Params, rule)),
        ("diffusion", offset_of!(Params, diffusion)),
        ("cavitation", offset_of!(Params, cavitation)),
        ("boundary_force", offset_of!(Params, boundary_force)),
        ("moving", offset_of!(Params, moving)),
        ("inv_h", offset_of!(Params, inv_h)),
        ("gradient_scale", offset_of!(Params, gradient_scale)),
        ("support2", offset_of!(Params, support2)),
        ("soft", offset_of!(Params, soft)),
        ("elapsed", offset_of!(Params, elapsed)),
        ("step", offset_of!(Params, step)),
        ("diffusivity", offset_of!(Params, diffusivity)),
        ("source", offset_of!(Params, source)),
        ("floor", offset_of!(Params, floor)),
        ("ambient", offset_of!(Params, ambient)),
        ("threshold", offset_of!(Params, threshold)),
    ];
    let site = [("x", offset_of!(Site, x)), ("v", offset_of!(Site, v)), ("p", offset_of!(Site, p)), ("volume", offset_of!(Site, volume))];
    for (name, host, size) in [("Params", &params[..], size_of::<Params>()), ("Site", &site[..], size_of::<Site>())] {
        let (offsets, wgsl_size) = wgsl_layout(name);
        let host: Vec<(String, usize)> = host.iter().map(|(f, o)| (f.to_string(), *o)).collect();
        assert_eq!(offsets, host, "{name}: member offsets");
        assert_eq!(wgsl_size, size, "{name}: size");
    }
}
