//! What a parse of an OBJ text gives, by tobj or by the parallel parse alike: one indexed
//! polygon list with its authored normals, and what the parse found beside it.

use glam::Vec3;

/// Largest coordinate magnitude accepted: beyond it squared lengths overflow f32.
pub const MAX_COORDINATE: f32 = 1e18;

/// One indexed polygon list, as a parse gives it: polygon `i` is
/// `corners[offsets[i]..offsets[i + 1]]`, indices into `positions`.
#[derive(Debug, PartialEq)]
pub(super) struct Polygons {
    pub(super) positions: Vec<Vec3>,
    pub(super) offsets: Vec<u32>,
    pub(super) corners: Vec<u32>,
    /// One normal per corner when every face has valid authored normals; otherwise why not.
    pub(super) normals: Result<Vec<Vec3>, String>,
    /// Faces with fewer than three corners, left out.
    pub(super) short_faces: usize,
}

/// The polygons of an OBJ text, and what the parse found beside them.
#[derive(Debug, PartialEq)]
pub(super) struct Parsed {
    pub(super) polygons: Polygons,
    /// Objects (tobj's models) merged into one mesh.
    pub(super) objects: usize,
    /// The file names materials (`mtllib` or `usemtl`), which are ignored.
    pub(super) materials_ignored: bool,
    /// The file has authored normals (used or not).
    pub(super) authored_normals: bool,
}

/// Why authored normals are not used: some faces have none.
pub(super) const NO_NORMALS: &str = "some faces have no normals";
/// Why authored normals are not used: one is missing or broken.
pub(super) const BAD_NORMAL: &str = "a normal index is out of range or not finite";
