//! The shader lab's GLSL: a vertex and a fragment shader, as a student writes them, compiled
//! through naga's GLSL front end into the modules the renderer draws with (the same
//! uniform block as the built-in WGSL, one vertex layout of four `vec3` inputs).
//!
//! A student's shader is hostile input. Compiling it never panics; every refusal is a
//! [`CompileError`] naming the stage, the line and the column in the student's own file.
//! What it may do once it runs is bounded: [`loop_budget`] caps the loop iterations of one
//! invocation, wgpu's bounds checks clamp every index, and GLSL has no recursion.

mod interface;
pub mod loop_budget;
mod stage;
pub mod twins;

use std::fmt;

pub use interface::{VERTEX_INPUTS, VertexInput};
pub use loop_budget::LOOP_BUDGET;
pub use stage::Stage;

/// What every lab shader is given: the uniform block, its structs and two helpers. It is
/// joined in front of the student's source (a `#version` line of theirs is dropped).
pub const PRELUDE_GLSL: &str = shader_source!("glsl/shadelab.glsl");

/// The GLSL version the lab compiles (naga's front end reads 440 to 460).
const VERSION_LINE: &str = "#version 450\n";

/// Why a shader was refused: where (1-based line and column in the student's file, when
/// the compiler knows) and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompileError {
    /// The shader the error is in.
    pub stage: Stage,
    /// The 1-based line in the student's file; `None` where the error is in the prelude or
    /// has no position.
    pub line: Option<u32>,
    /// The 1-based column on `line`; `None` where the line is unknown.
    pub column: Option<u32>,
    /// What is wrong, as the compiler or shadelab's checks say it.
    pub message: String,
    /// How many further errors the compiler reported after this one.
    pub more: usize,
}

impl fmt::Display for CompileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.stage.label())?;
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
            if let Some(column) = self.column {
                write!(f, ", column {column}")?;
            }
        }
        write!(f, ": {}", self.message)?;
        if self.more > 0 {
            write!(f, " (and {} more)", self.more)?;
        }
        Ok(())
    }
}

impl std::error::Error for CompileError {}

/// One stage compiled: its naga module, validated, with its loops bounded.
#[derive(Clone, Debug)]
pub struct CompiledStage {
    /// The naga module: parsed, validated, and its loops bounded.
    pub module: naga::Module,
    /// How many loops were given the iteration budget.
    pub bounded_loops: usize,
}

/// A vertex and a fragment shader that compiled, validated and fit together, ready for
/// [`crate::MeshRenderer::set_program`].
#[derive(Clone, Debug)]
pub struct ShaderProgram {
    /// The compiled vertex shader.
    pub vertex: CompiledStage,
    /// The compiled fragment shader.
    pub fragment: CompiledStage,
    /// Which of [`VERTEX_INPUTS`] the vertex shader reads.
    pub inputs: Vec<VertexInput>,
}

/// The full source the compiler sees for a student's `source`, and the number of lines
/// in front of the student's first line.
#[must_use]
pub fn joined_source(source: &str) -> (String, u32) {
    let mut joined =
        String::with_capacity(VERSION_LINE.len() + PRELUDE_GLSL.len() + source.len() + 2);
    joined.push_str(VERSION_LINE);
    joined.push_str(PRELUDE_GLSL);
    if !joined.ends_with('\n') {
        joined.push('\n');
    }
    let offset = joined.lines().count() as u32;
    // The student's own `#version` (the cookbook's files start with one) would come after
    // the prelude, where GLSL forbids it: blank it, keeping the line numbers.
    for (i, line) in source.lines().enumerate() {
        if i > 0 {
            joined.push('\n');
        }
        if line.trim_start().starts_with("#version") {
            continue;
        }
        joined.push_str(line);
    }
    joined.push('\n');
    (joined, offset)
}

/// The first character of `source` outside GLSL's character set (letters, digits, white
/// space, its punctuation and the line continuation `\`), ignoring comments: its
/// 1-based line and column, and itself.
fn first_foreign_character(source: &str) -> Option<(u32, u32, char)> {
    let allowed = |c: char| {
        c.is_ascii_alphanumeric()
            || c.is_ascii_whitespace()
            || "_.,;:()[]{}+-*/%<>=!&|^~?#\\".contains(c)
    };
    let mut in_block_comment = false;
    for (n, line) in source.lines().enumerate() {
        let chars: Vec<char> = line.chars().collect();
        let mut k = 0;
        while k < chars.len() {
            let next = chars.get(k + 1).copied();
            if in_block_comment {
                if chars[k] == '*' && next == Some('/') {
                    in_block_comment = false;
                    k += 1;
                }
            } else if chars[k] == '/' && next == Some('/') {
                break;
            } else if chars[k] == '/' && next == Some('*') {
                in_block_comment = true;
                k += 1;
            } else if !allowed(chars[k]) {
                return Some((n as u32 + 1, k as u32 + 1, chars[k]));
            }
            k += 1;
        }
    }
    None
}

/// Where `span` of the joined source is in the student's file (None: in the prelude, or
/// unknown).
fn student_location(span: naga::Span, joined: &str, offset: u32) -> (Option<u32>, Option<u32>) {
    if span == naga::Span::UNDEFINED {
        return (None, None);
    }
    let location = span.location(joined);
    match location.line_number.checked_sub(offset) {
        Some(line) if line > 0 => (Some(line), Some(location.line_position)),
        _ => (None, None),
    }
}

/// Parses and validates one stage (no interface checks against the other stage).
pub fn compile_stage(stage: Stage, source: &str) -> Result<CompiledStage, CompileError> {
    let (joined, offset) = joined_source(source);
    let error = |span: naga::Span, message: String, more: usize| {
        let (line, column) = student_location(span, &joined, offset);
        CompileError {
            stage,
            line,
            column,
            message,
            more,
        }
    };
    let mut frontend = naga::front::glsl::Frontend::default();
    let options = naga::front::glsl::Options::from(stage.naga());
    let mut module = frontend.parse(&options, &joined).map_err(|errors| {
        let first = errors.errors.first();
        let mut e = error(
            first.map_or(naga::Span::UNDEFINED, |e| e.meta),
            first.map_or_else(
                || "the shader does not parse".into(),
                |e| e.kind.to_string(),
            ),
            errors.errors.len().saturating_sub(1),
        );
        // The preprocessor gives no position for a character it cannot read: the first
        // character of the student's text that GLSL does not allow is that one.
        if e.line.is_none()
            && let Some((line, column, c)) = first_foreign_character(source)
        {
            e.line = Some(line);
            e.column = Some(column);
            e.message = format!("`{c}` is not a character of GLSL ({})", e.message);
        }
        e
    })?;
    if module.entry_points.is_empty() {
        return Err(error(
            naga::Span::UNDEFINED,
            "no `void main()`: a shader needs an entry point".into(),
            0,
        ));
    }
    validate(&module).map_err(|(span, message)| error(span, message, 0))?;
    if let Some((span, message)) = loop_budget::endless_loop(&module) {
        return Err(error(span, message, 0));
    }
    let bounded_loops = loop_budget::bound_loops(&mut module);
    validate(&module).map_err(|(span, message)| {
        error(span, format!("after bounding its loops: {message}"), 0)
    })?;
    Ok(CompiledStage {
        module,
        bounded_loops,
    })
}

/// naga's validation, with the span and message of its error.
fn validate(module: &naga::Module) -> Result<naga::valid::ModuleInfo, (naga::Span, String)> {
    use naga::valid::{Capabilities, ValidationFlags, Validator};
    Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(module)
        .map_err(|e| {
            let span = e.spans().next().map_or(naga::Span::UNDEFINED, |(s, _)| *s);
            let mut message = e.as_inner().to_string();
            let mut source = std::error::Error::source(e.as_inner());
            while let Some(inner) = source {
                message.push_str(": ");
                message.push_str(&inner.to_string());
                source = inner.source();
            }
            (span, message)
        })
}

/// Compiles a vertex and a fragment shader and checks that they fit shadelab's pipeline
/// and each other: the vertex inputs exist, the one uniform block is the only binding, the
/// fragment reads only what the vertex shader writes, and writes one colour.
pub fn compile_program(vertex: &str, fragment: &str) -> Result<ShaderProgram, CompileError> {
    let vertex_stage = compile_stage(Stage::Vertex, vertex)?;
    let fragment_stage = compile_stage(Stage::Fragment, fragment)?;
    let (vertex_joined, vertex_offset) = joined_source(vertex);
    let (fragment_joined, fragment_offset) = joined_source(fragment);
    let locate = |stage: Stage, span: naga::Span| match stage {
        Stage::Vertex => student_location(span, &vertex_joined, vertex_offset),
        Stage::Fragment => student_location(span, &fragment_joined, fragment_offset),
    };
    let inputs = interface::check(&vertex_stage.module, &fragment_stage.module).map_err(
        |interface::Mismatch {
             stage,
             span,
             message,
         }| {
            let (line, column) = locate(stage, span);
            CompileError {
                stage,
                line,
                column,
                message,
                more: 0,
            }
        },
    )?;
    Ok(ShaderProgram {
        vertex: vertex_stage,
        fragment: fragment_stage,
        inputs,
    })
}
