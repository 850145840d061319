//! shading-core: the tested truth of shadelab. Nothing here knows about a GPU or a UI.
//!
//! The module families:
//! - **The lecture's equation**: [`illumination`] (Phong and Blinn-Phong, term by term),
//!   [`color`] (linear light to 8-bit, the one place gamma happens), [`shading`] (the
//!   modes, interpolations and normal weightings a panel picks).
//! - **Geometry**: [`mesh`] (polygons as authored, the built-in meshes, the teapot, OBJ
//!   loading, the render mesh), [`normals`] (face normals, vertex normals under every
//!   weighting, creases), [`camera`].
//! - **Scenes**: [`scene`] (the TOML files, their validation and named views), [`render`]
//!   (the floating origin, the prepared mesh, a scene drawn on the CPU).
//! - **Drawing**: [`raster`] (the CPU rasterizer shaped like a GPU pipeline, and the
//!   lecture's textbook scanline), [`reference`](mod@reference) (the exact surface, ray-cast), [`image`].
//! - **Measuring**: [`metrics`] (RMSE, FLIP, coverage), [`difference`] (A/B of two
//!   renders), [`verdict`] (the shader lab's), [`profile`] (the scanline probe),
//!   [`explain`] (one pixel's equation with its numbers).
//! - **Teaching views**: [`derivative`], [`error_map`], [`normal_error`] and their ramp
//!   [`heat`]; [`caption`] (a panel's title and subtitle); [`warning`] (what loading a mesh
//!   reported).

// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN, which is
// exactly the case the guards exist for.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![warn(missing_docs)]

pub mod camera;
pub mod caption;
pub mod color;
pub mod derivative;
pub mod difference;
pub mod error_map;
pub mod explain;
pub mod heat;
pub mod illumination;
pub mod image;
pub mod lanes;
pub mod mesh;
pub mod metrics;
pub mod normal_error;
pub mod normals;
pub mod profile;
pub mod raster;
pub mod reference;
pub mod render;
pub mod scene;
pub mod shading;
pub mod verdict;
pub mod warning;

pub use glam;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
