//! Which of a program's two shaders: vertex or fragment.

/// Which of the two shaders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The vertex shader.
    Vertex,
    /// The fragment shader.
    Fragment,
}

impl Stage {
    /// The stage's name in error messages: "vertex shader" or "fragment shader".
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Vertex => "vertex shader",
            Self::Fragment => "fragment shader",
        }
    }

    pub(super) fn naga(self) -> naga::ShaderStage {
        match self {
            Self::Vertex => naga::ShaderStage::Vertex,
            Self::Fragment => naga::ShaderStage::Fragment,
        }
    }
}
