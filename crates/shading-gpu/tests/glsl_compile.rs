//! The shader lab's compile step, without a GPU: the GLSL twins of the built-ins compile,
//! and a student's mistakes come back as errors at the student's own line, never as a
//! panic. (The prelude's uniform block is checked against the Rust struct in
//! `uniform_layout.rs`.)

use shading_gpu::glsl::twins::{FLAT, FLAT_PROVOKING, GOURAUD, PHONG};
use shading_gpu::glsl::{CompileError, Stage, compile_program, compile_stage};

fn refused(vertex: &str, fragment: &str) -> CompileError {
    match compile_program(vertex, fragment) {
        Ok(_) => panic!("compiled, but should have been refused:\n{vertex}\n---\n{fragment}"),
        Err(e) => e,
    }
}

#[test]
fn every_twin_compiles_and_its_loops_are_bounded() {
    for pair in [FLAT, FLAT_PROVOKING, GOURAUD, PHONG] {
        let program = compile_program(pair.vertex, pair.fragment)
            .unwrap_or_else(|e| panic!("{} / {}: {e}", pair.vertex_file, pair.fragment_file));
        // The light loop is in the stage that lights: vertex for flat and Gouraud,
        // fragment for Phong.
        let lit = if pair.vertex_file.starts_with("phong") {
            &program.fragment
        } else {
            &program.vertex
        };
        assert!(
            lit.bounded_loops >= 1,
            "{}: light loop bounded",
            pair.vertex_file
        );
    }
}

const FRAG: &str =
    "layout(location = 0) out vec4 frag_color;\nvoid main() { frag_color = vec4(1.0); }\n";
const VERT: &str = "layout(location = 0) in vec3 position_in_world;\nvoid main() {\n    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);\n}\n";

#[test]
fn a_minimal_program_compiles_and_reads_one_input() {
    let program = compile_program(VERT, FRAG).expect("compiles");
    assert_eq!(program.inputs.len(), 1);
    assert_eq!(program.inputs[0].name, "position_in_world");
    assert_eq!(program.vertex.bounded_loops, 0);
}

#[test]
fn a_syntax_error_points_at_the_students_line() {
    // Line 3 lacks its semicolon; the parser sees it at the next token, on line 4.
    let vertex = "#version 450\nlayout(location = 0) in vec3 position_in_world;\nvoid main() {\n    vec3 p = position_in_world\n    gl_Position = vec4(p, 1.0);\n}\n";
    let e = refused(vertex, FRAG);
    assert_eq!(e.stage, Stage::Vertex);
    assert_eq!(e.line, Some(5), "{e}");
    assert!(e.column.is_some(), "{e}");
    assert!(
        e.to_string().starts_with("vertex shader, line 5, column"),
        "{e}"
    );
}

/// A character GLSL does not have (typed by accident: `@`, a quote, a non-ASCII letter) is
/// found at its line and column, though the preprocessor gives no position for it; one in
/// a comment is allowed.
#[test]
fn a_foreign_character_points_at_its_line_and_column() {
    for (bad, c) in [("@@@", '@'), ("\"", '"'), ("é", 'é')] {
        let vertex = format!(
            "// a comment with @, quotes \" and é\nlayout(location = 0) in vec3 position_in_world;\nvoid main() {{\n    {bad}gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);\n}}\n"
        );
        let e = refused(&vertex, FRAG);
        assert_eq!((e.line, e.column), (Some(4), Some(5)), "{bad}: {e}");
        assert!(e.to_string().contains(c), "{e}");
        assert!(
            e.to_string().starts_with("vertex shader, line 4, column 5"),
            "{e}"
        );
    }
}

#[test]
fn an_undeclared_name_points_at_its_line() {
    let fragment = "layout(location = 0) out vec4 frag_color;\n\nvoid main() {\n    frag_color = vec4(colour, 1.0);\n}\n";
    let e = refused(VERT, fragment);
    assert_eq!(e.stage, Stage::Fragment);
    assert_eq!(e.line, Some(4), "{e}");
}

#[test]
fn a_cookbook_version_line_is_accepted_and_keeps_line_numbers() {
    let vertex = format!("#version 430\n{VERT}");
    compile_program(&vertex, FRAG).expect("a #version line of the student's is dropped");
    let broken = "#version 460\n\n\nvoid main() { gl_Position = vec4(nonsense); }\n";
    assert_eq!(refused(broken, FRAG).line, Some(4));
}

#[test]
fn inputs_outputs_and_bindings_that_do_not_exist_are_named() {
    let vertex = "layout(location = 7) in vec3 tangent;\nvoid main() { gl_Position = vec4(tangent, 1.0); }\n";
    let e = refused(vertex, FRAG);
    assert!(
        e.message.contains("location 7") && e.message.contains("position_in_world"),
        "{e}"
    );

    let vertex =
        "layout(location = 1) in vec4 n_in_world;\nvoid main() { gl_Position = n_in_world; }\n";
    let e = refused(vertex, FRAG);
    assert!(
        e.message.contains("vec4") && e.message.contains("vec3"),
        "{e}"
    );

    let fragment = "layout(location = 2) in vec3 color;\nlayout(location = 0) out vec4 frag_color;\nvoid main() { frag_color = vec4(color, 1.0); }\n";
    let e = refused(VERT, fragment);
    assert_eq!(e.stage, Stage::Fragment);
    assert!(e.message.contains("does not write"), "{e}");

    let fragment = "layout(location = 0) out vec4 frag_color;\nlayout(std140, set = 0, binding = 1) uniform Extra { vec4 tint; } extra;\nvoid main() { frag_color = extra.tint; }\n";
    let e = refused(VERT, fragment);
    assert!(
        e.message
            .contains("`extra` at set 0, binding 1 does not exist in shadelab"),
        "{e}"
    );
    assert_eq!(e.line, Some(2), "{e}");

    let fragment =
        "layout(location = 0) out vec3 frag_color;\nvoid main() { frag_color = vec3(1.0); }\n";
    let e = refused(VERT, fragment);
    assert!(e.message.contains("must be a vec4"), "{e}");

    let fragment = "void main() { }\n";
    let e = refused(VERT, fragment);
    assert!(e.message.contains("writes no colour"), "{e}");
}

#[test]
fn stages_must_agree_on_flat() {
    let vertex = "layout(location = 0) in vec3 position_in_world;\nlayout(location = 0) flat out vec3 color;\nvoid main() { gl_Position = vec4(position_in_world, 1.0); color = position_in_world; }\n";
    let fragment = "layout(location = 0) in vec3 color;\nlayout(location = 0) out vec4 frag_color;\nvoid main() { frag_color = vec4(color, 1.0); }\n";
    let e = refused(vertex, fragment);
    assert!(e.message.contains("flat"), "{e}");
}

#[test]
fn a_loop_that_cannot_end_is_refused_at_its_line() {
    let fragment = "layout(location = 0) out vec4 frag_color;\nvoid main() {\n    frag_color = vec4(0.0);\n    while (true) {\n        frag_color.r += 0.1;\n    }\n}\n";
    let e = refused(VERT, fragment);
    assert!(e.message.contains("never ends"), "{e}");
    assert_eq!(e.line, Some(4), "{e}");
    let fragment = "layout(location = 0) out vec4 frag_color;\nvoid main() {\n    for (;;) { }\n    frag_color = vec4(1.0);\n}\n";
    assert!(refused(VERT, fragment).message.contains("never ends"));
}

#[test]
fn a_loop_that_may_end_compiles_with_the_budget() {
    // `i--` where `i++` was meant: it ends only by overflow, so it runs into the budget.
    let fragment = "layout(location = 0) out vec4 frag_color;\nvoid main() {\n    float sum = 0.0;\n    for (int i = 0; i < 10; i--) { sum += 0.001; }\n    frag_color = vec4(sum);\n}\n";
    let program = compile_program(VERT, fragment).expect("a loop with a condition compiles");
    assert_eq!(program.fragment.bounded_loops, 1);
}

#[test]
fn nonsense_never_panics() {
    for text in [
        "",
        "\0\0\0",
        "void main() {",
        "#version 100\nvoid main() {}",
        "#define X X X\nX",
        "uniform float f;\nvoid main() {}",
        "struct S { S s; };",
        "void f(); void main() { f(); }",
        "void main() { int a[2]; a[5] = 1; }",
        "layout(location = 0) out vec4 c; void main() { c = vec4(1.0 / 0.0); }",
        "}}}}{{{{",
    ] {
        for stage in [Stage::Vertex, Stage::Fragment] {
            let _ = compile_stage(stage, text);
        }
        let _ = compile_program(text, text);
    }
}
