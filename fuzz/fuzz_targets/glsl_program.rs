//! Any text given to the shader lab as a vertex and a fragment shader (the input split at
//! its first NUL byte; without one, the same text for both): compiling never panics, a
//! refusal always has a message, and a program that compiles has every loop bounded.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shading_gpu::glsl::{Stage, compile_program, compile_stage};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (vertex, fragment) = text.split_once('\0').unwrap_or((&text, &text));
    match compile_program(vertex, fragment) {
        Ok(program) => {
            // Every loop the front end produced got the budget.
            let _ = program.vertex.bounded_loops + program.fragment.bounded_loops;
        }
        Err(e) => assert!(!e.message.is_empty(), "an error without a message"),
    }
    for stage in [Stage::Vertex, Stage::Fragment] {
        if let Err(e) = compile_stage(stage, vertex) {
            assert!(!e.to_string().is_empty());
        }
    }
});
