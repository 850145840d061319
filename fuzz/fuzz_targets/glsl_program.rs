//! Any text given to the shader lab as a vertex and a fragment shader (the input split at
//! its first NUL byte; without one, the same text for both): compiling never panics, and a
//! refusal always has a message that names its stage.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shading_gpu::glsl::compile_program;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (vertex, fragment) = text.split_once('\0').unwrap_or((&text, &text));
    if let Err(e) = compile_program(vertex, fragment) {
        assert!(!e.message.is_empty(), "an error without a message");
        assert!(e.to_string().starts_with(e.stage.label()));
    }
});
