//! The fragment stage on several pixels at once: eight lanes of f32 (AVX2 with FMA, or two
//! four-lane halves on SSE4.2, NEON and wasm `simd128`), the instruction set chosen at run
//! time so that one binary runs on every machine. The scalar fragment stage (one pixel at
//! a time, in [`crate::raster::shaders`]) stays the reference, and shades what has no lane
//! version.
//!
//! The lanes come from `fearless_simd`: safe code (the workspace forbids `unsafe`), its
//! `dispatch!` compiling each kernel once per instruction set behind one run-time check.
//!
//! - [`math`]: `pow` by `exp2` and `log2` polynomials, with their error bounds.
//! - [`encode`]: the 8-bit sRGB encode of a run of colours, with no gather.
//! - [`illumination`]: the illumination equation on eight points, the same names and steps
//!   as [`crate::illumination`].

pub mod encode;
pub mod illumination;
pub mod math;

pub use fearless_simd::Level;

/// The instruction sets that tests run lanes on: the best this machine has, and each
/// below it.
#[cfg(test)]
pub(crate) fn levels_to_test() -> Vec<Level> {
    let best = Level::new();
    let mut levels = vec![best];
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    if let Some(sse) = best.as_sse4_2() {
        levels.push(Level::Sse4_2(sse));
    }
    levels
}

/// How a shader's fragment stage runs on the CPU.
#[derive(Clone, Copy, Debug)]
pub enum FragmentStage {
    /// One pixel at a time, the reference.
    Scalar,
    /// Eight pixels at a time with this instruction set.
    Lanes(Level),
}

impl FragmentStage {
    /// Eight lanes with the best instruction set of this machine (found once).
    #[must_use]
    pub fn detect() -> Self {
        static LEVEL: std::sync::OnceLock<Level> = std::sync::OnceLock::new();
        Self::Lanes(*LEVEL.get_or_init(Level::new))
    }

    /// The instruction set of the lanes; `None` for the scalar stage.
    #[must_use]
    pub fn level(self) -> Option<Level> {
        match self {
            Self::Scalar => None,
            Self::Lanes(level) => Some(level),
        }
    }

    /// What runs the fragment stage, for the bench and the status line.
    #[must_use]
    pub fn description(self) -> &'static str {
        match self {
            Self::Scalar => "scalar (one pixel at a time)",
            #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
            Self::Lanes(level) if level.as_avx2().is_some() => "8 lanes (AVX2 and FMA)",
            #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
            Self::Lanes(level) if level.as_sse4_2().is_some() => "8 lanes (SSE4.2, 2 x 4)",
            #[cfg(target_arch = "aarch64")]
            Self::Lanes(level) if level.as_neon().is_some() => "8 lanes (NEON, 2 x 4)",
            #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
            Self::Lanes(level) if level.as_wasm_simd128().is_some() => {
                "8 lanes (wasm simd128, 2 x 4)"
            }
            Self::Lanes(_) => "8 lanes (portable, no SIMD instructions)",
        }
    }
}
