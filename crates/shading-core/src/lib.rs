//! shading-core: the tested truth of shadelab.
//!
//! Illumination ([`illumination`]), normals ([`normals`]), meshes ([`mesh`]), the camera
//! ([`camera`]), the CPU reference rasterizer ([`raster`]), the analytic ground truth
//! ([`reference`]), error metrics ([`metrics`]), the scanline probe ([`profile`]), colour
//! encoding ([`color`]) and scene files ([`scene`]). Nothing here knows about a GPU or a UI.

// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN, which is
// exactly the case the guards exist for.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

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
