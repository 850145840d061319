//! Where shading-gpu's WGSL and GLSL are read from: `shaders/` in the crate (the packaged
//! crate's copy, or the link to the repository's `shaders/`), else the repository's
//! `shaders/` itself (a clone whose link checked out as a small text file, as git does
//! where symlinks are off, the default on Windows).

use std::path::Path;

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let in_crate = Path::new(&manifest).join("shaders");
    let dir = if in_crate.join("lighting.wgsl").is_file() {
        in_crate
    } else {
        Path::new(&manifest).join("../../shaders")
    };
    println!("cargo:rustc-env=SHADELAB_SHADERS_DIR={}", dir.display());
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=shaders");
}
