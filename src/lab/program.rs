//! A student's program: the two sources, compiled by shading-gpu's GLSL front end, and the
//! shared handle ([`LabProgramRef`]) that the viewer's panels, the command line and the
//! render path draw it by.

use shading_gpu::{CompileError, ShaderProgram, compile_program};

/// A student's two sources (as a scene file's `[shader_lab]` holds them too).
pub use shading_core::scene::LabShaders as LabSources;

/// Compiles a student's sources (see [`shading_gpu::glsl`]).
pub fn compile(sources: &LabSources) -> Result<ShaderProgram, CompileError> {
    compile_program(&sources.vertex, &sources.fragment)
}

/// A compiled program as the viewer hands it to its panels and renderers: shared, and
/// compared by its generation (one per successful compile).
#[derive(Clone, Debug)]
pub struct LabProgramRef {
    pub generation: u64,
    pub program: std::sync::Arc<ShaderProgram>,
    /// What it was compiled from: embedded in the images it draws.
    pub sources: std::sync::Arc<LabSources>,
}

impl LabProgramRef {
    /// The sources as PNG text chunks (keyword, text), for an image this program drew.
    #[must_use]
    pub fn png_text(&self) -> [(&'static str, &str); 2] {
        [
            (crate::png_file::VERTEX_KEYWORD, &self.sources.vertex),
            (crate::png_file::FRAGMENT_KEYWORD, &self.sources.fragment),
        ]
    }
}

impl PartialEq for LabProgramRef {
    fn eq(&self, other: &Self) -> bool {
        self.generation == other.generation
    }
}

/// The id under which a program is set on the GPU (the command line's, and the viewer's
/// panels').
pub const CHECK_PROGRAM_ID: u64 = 0;
