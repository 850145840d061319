//! Any bytes given to the OBJ loader: it returns a mesh or an error, never panics, and a
//! mesh it returns gets finite unit shading normals under every weighting.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use shading_core::mesh::obj::{ObjOptions, parse_obj};
use shading_core::normals::{NormalWeighting, build_render_mesh};

fuzz_target!(|data: &[u8]| {
    let Ok((mesh, _warnings)) = parse_obj(data, Path::new("fuzz.obj"), &ObjOptions::default())
    else {
        return;
    };
    assert!(mesh.positions.iter().all(|p| p.is_finite()));
    for weighting in NormalWeighting::ALL {
        for crease_angle_deg in [30.0, 180.0] {
            let (render, _) = build_render_mesh(&mesh, weighting, crease_angle_deg);
            for n in &render.normals {
                assert!(
                    n.is_finite() && (n.length() - 1.0).abs() < 1e-3,
                    "{weighting:?}: normal {n}"
                );
            }
        }
    }
});
