//! `shadelab`: flat, Gouraud and Phong shading side by side, measured against the exact
//! surface. Natively, the command line (`shadelab::cli`); in the browser (wasm32), the
//! viewer.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    shadelab::cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {
    shadelab::viewer::web::start();
}
