//! Wavefront OBJ loading: tobj parses, this module guards and validates.
//!
//! Guards around tobj 4.0.5: MTL files are never parsed (tobj panics on short lines such as
//! `Kd 1 1`); input is size-limited and checked to be text before parsing; invalid UTF-8 is
//! replaced rather than rejected; the parse runs under `catch_unwind` so an unknown tobj
//! panic becomes an error rather than a crash. After parsing: NaN or infinite coordinates,
//! out-of-range indices and empty meshes are errors; short and zero-area faces are dropped
//! with counted warnings.
//!
//! The text of most files is parsed on every core (`obj/parallel.rs`), which gives exactly the
//! polygons tobj's parse gives and hands tobj whatever is outside the subset it reads.

mod parallel;
mod polygons;

pub use polygons::MAX_COORDINATE;
use polygons::{BAD_NORMAL, NO_NORMALS, Parsed, Polygons};

use std::borrow::Cow;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use rayon::prelude::*;
use thiserror::Error;

use super::Mesh;
use crate::warning::MeshWarning;

/// Options for [`load_obj`].
#[derive(Clone, Copy, Debug)]
pub struct ObjOptions {
    /// Files larger than this are refused (default 256 MiB).
    pub max_bytes: u64,
    /// Centre the mesh and scale it into the unit sphere.
    pub fit_unit_sphere: bool,
}

impl Default for ObjOptions {
    fn default() -> Self {
        Self {
            max_bytes: 256 << 20,
            fit_unit_sphere: true,
        }
    }
}

/// Why a mesh file could not be loaded. Every variant names the file.
#[derive(Debug, Error)]
pub enum MeshError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The path names a directory.
    #[error("{path}: is a directory, not an OBJ file")]
    IsDirectory {
        /// The directory.
        path: PathBuf,
    },
    /// The file is larger than [`ObjOptions::max_bytes`].
    #[error("{path}: {bytes} bytes is larger than the limit of {limit} bytes")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size in bytes.
        bytes: u64,
        /// The limit in bytes.
        limit: u64,
    },
    /// The data has a NUL byte or many control characters.
    #[error("{path}: not a text file (binary data found); expected a Wavefront OBJ")]
    NotText {
        /// The file.
        path: PathBuf,
    },
    /// tobj refused the text, or a face list is truncated.
    #[error("{path}: OBJ parse error: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong, in words.
        message: String,
    },
    /// A vertex coordinate is NaN, infinite or beyond [`MAX_COORDINATE`].
    #[error("{path}: vertex {vertex}{} has a coordinate that is NaN, infinite or beyond 1e18", line_suffix(*.line))]
    BadCoordinate {
        /// The file.
        path: PathBuf,
        /// The vertex's 1-based number, as in the file's `f` lines.
        vertex: usize,
        /// Its 1-based line, when found in the text.
        line: Option<usize>,
    },
    /// A face refers to a vertex the file does not have.
    #[error("{path}: face refers to vertex {index} but the file has {count} vertices")]
    IndexOutOfRange {
        /// The file.
        path: PathBuf,
        /// The 1-based vertex number the face uses.
        index: usize,
        /// The number of vertices in the file.
        count: usize,
    },
    /// No face is left once short and zero-area faces are dropped.
    #[error("{path}: no faces with area: nothing to shade")]
    Empty {
        /// The file.
        path: PathBuf,
    },
}

fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(" (line {l})")).unwrap_or_default()
}

/// Loads and validates an OBJ file.
pub fn load_obj(path: &Path, options: &ObjOptions) -> Result<(Mesh, Vec<MeshWarning>), MeshError> {
    let io = |source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    };
    let metadata = std::fs::metadata(path).map_err(io)?;
    if metadata.is_dir() {
        return Err(MeshError::IsDirectory {
            path: path.to_path_buf(),
        });
    }
    if metadata.len() > options.max_bytes {
        return Err(MeshError::TooLarge {
            path: path.to_path_buf(),
            bytes: metadata.len(),
            limit: options.max_bytes,
        });
    }
    let bytes = std::fs::read(path).map_err(io)?;
    parse_obj(&bytes, path, options)
}

/// Parses and validates OBJ data; `path` is used only to name the source in messages.
///
/// The steps, each its own function below: refuse what is too large or not text, decode
/// the text, parse it into one polygon list checking every value (in parallel, or with
/// tobj and a scan for what tobj does not report), drop the faces without area, and keep
/// the authored normals only when every face has valid ones.
pub fn parse_obj(
    bytes: &[u8],
    path: &Path,
    options: &ObjOptions,
) -> Result<(Mesh, Vec<MeshWarning>), MeshError> {
    if bytes.len() as u64 > options.max_bytes {
        return Err(MeshError::TooLarge {
            path: path.to_path_buf(),
            bytes: bytes.len() as u64,
            limit: options.max_bytes,
        });
    }
    if looks_binary(bytes) {
        return Err(MeshError::NotText {
            path: path.to_path_buf(),
        });
    }
    let mut warnings = Vec::new();
    let text = decode_text(bytes, &mut warnings);
    let parsed = match parallel::parse(&text) {
        Some(parsed) => parsed,
        None => parse_with_tobj(&text, path)?,
    };
    if parsed.materials_ignored {
        warnings.push(MeshWarning::MaterialsIgnored);
    }
    if parsed.objects > 1 {
        warnings.push(MeshWarning::ObjectsMerged(parsed.objects));
    }
    let mut polygons = parsed.polygons;
    if polygons.short_faces > 0 {
        warnings.push(MeshWarning::ShortFacesDropped(polygons.short_faces));
    }
    let dropped = polygons.drop_faces_without_area();
    if dropped > 0 {
        warnings.push(MeshWarning::DegenerateFacesDropped(dropped));
    }
    if polygons.offsets.len() == 1 {
        return Err(MeshError::Empty {
            path: path.to_path_buf(),
        });
    }
    let authored = match polygons.normals {
        Ok(normals) => Some(normals),
        Err(why) => {
            // Files without any normals are common; only report partial or broken ones.
            if parsed.authored_normals {
                warnings.push(MeshWarning::AuthoredNormalsDropped(why));
            }
            None
        }
    };
    let unused = count_unused_vertices(polygons.positions.len(), &polygons.corners);
    if unused > 0 {
        warnings.push(MeshWarning::UnusedVertices(unused));
    }
    let mut mesh = Mesh::from_corner_list(
        polygons.positions,
        polygons.offsets,
        polygons.corners,
        authored,
    );
    if options.fit_unit_sphere {
        mesh.fit_unit_sphere();
    }
    Ok((mesh, warnings))
}

/// The bytes as text: valid UTF-8 (the common case) as it is, checked once; otherwise with
/// invalid sequences replaced and the lines that had them counted in a warning.
fn decode_text<'a>(bytes: &'a [u8], warnings: &mut Vec<MeshWarning>) -> Cow<'a, str> {
    match std::str::from_utf8(bytes) {
        Ok(text) => Cow::Borrowed(text),
        Err(_) => {
            let invalid_lines = bytes
                .split(|&b| b == b'\n')
                .filter(|line| std::str::from_utf8(line).is_err())
                .count();
            warnings.push(MeshWarning::InvalidUtf8Lines(invalid_lines));
            String::from_utf8_lossy(bytes)
        }
    }
}

/// tobj's parse of `text` (never of an MTL file, and under `catch_unwind`) merged into one
/// polygon list, and, beside it on another thread, one pass over the text for what tobj
/// does not report: `usemtl` lines (materials are ignored) and faces with fewer than three
/// corners (which it drops silently).
fn parse_with_tobj(text: &str, path: &Path) -> Result<Parsed, MeshError> {
    let load_options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (parsed, scan) = rayon::join(
        || {
            std::panic::catch_unwind(|| {
                let mut reader = BufReader::new(text.as_bytes());
                // Never parse MTL files: the material loader always declines.
                tobj::load_obj_buf(&mut reader, &load_options, |_| {
                    Err(tobj::LoadError::OpenFileFailed)
                })
            })
        },
        || scan_text(text),
    );
    let (models, materials) = match parsed {
        Ok(Ok(result)) => result,
        Ok(Err(e)) => {
            return Err(MeshError::Parse {
                path: path.to_path_buf(),
                message: e.to_string(),
            });
        }
        Err(_) => {
            return Err(MeshError::Parse {
                path: path.to_path_buf(),
                message: "the OBJ parser failed on this file".into(),
            });
        }
    };
    let mut polygons = merge_models(&models, text, path)?;
    polygons.short_faces = polygons.short_faces.max(scan.short_faces);
    Ok(Parsed {
        polygons,
        objects: models.len(),
        materials_ignored: materials.is_err() || scan.uses_materials,
        authored_normals: models.iter().any(|m| !m.mesh.normals.is_empty()),
    })
}

/// What one pass over the text finds that tobj does not report.
struct TextScan {
    /// A `usemtl` line is present.
    uses_materials: bool,
    /// `f` lines with fewer than three corners.
    short_faces: usize,
}

fn scan_text(text: &str) -> TextScan {
    let mut scan = TextScan {
        uses_materials: false,
        short_faces: 0,
    };
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("usemtl") => scan.uses_materials = true,
            Some("f") if words.nth(2).is_none() => scan.short_faces += 1,
            _ => {}
        }
    }
    scan
}

/// Merges the models, checking every value: coordinates finite and within
/// [`MAX_COORDINATE`], indices in range. Every list is allocated at its final size once:
/// grown by doubling, the corners of a million triangles would be copied again at each
/// step, into fresh pages. Polygons are one flat corner list with offsets (a million small
/// vectors would cost a million allocations).
fn merge_models(models: &[tobj::Model], text: &str, path: &Path) -> Result<Polygons, MeshError> {
    let total = |count: fn(&tobj::Mesh) -> usize| models.iter().map(|m| count(&m.mesh)).sum();
    let mut positions: Vec<Vec3> = Vec::with_capacity(total(|m| m.positions.len() / 3));
    let mut corners: Vec<u32> = Vec::with_capacity(total(|m| m.indices.len()));
    let mut offsets: Vec<u32> = Vec::with_capacity(1 + total(face_count));
    offsets.push(0);
    let mut normals: Vec<Vec3> = Vec::with_capacity(total(|m| m.normal_indices.len()));
    let mut normals_ok = Ok(());
    let mut short_faces = 0usize;
    for model in models {
        let m = &model.mesh;
        let base = positions.len();
        for (i, xyz) in m.positions.chunks_exact(3).enumerate() {
            let p = Vec3::new(xyz[0], xyz[1], xyz[2]);
            if !p.is_finite() || p.abs().max_element() > MAX_COORDINATE {
                // tobj renumbers vertices; find the bad one in the text itself.
                let (vertex, line) = first_bad_vertex_line(text).unwrap_or((base + i + 1, 0));
                return Err(MeshError::BadCoordinate {
                    path: path.to_path_buf(),
                    vertex,
                    line: (line > 0).then_some(line),
                });
            }
            positions.push(p);
        }
        let has_normals = !m.normals.is_empty() && m.normal_indices.len() == m.indices.len();
        if !has_normals && normals_ok.is_ok() {
            normals_ok = Err(NO_NORMALS.to_string());
        }
        // tobj leaves the arities out when every face is a triangle.
        let all_triangles = m.face_arities.is_empty();
        let mut start = 0usize;
        for f in 0..face_count(m) {
            let arity = if all_triangles { 3 } else { m.face_arities[f] };
            let end = start + arity as usize;
            let Some(face) = m.indices.get(start..end) else {
                return Err(MeshError::Parse {
                    path: path.to_path_buf(),
                    message: "face list is truncated".into(),
                });
            };
            let count = m.positions.len() / 3;
            if let Some(&bad) = face.iter().find(|&&i| i as usize >= count) {
                return Err(MeshError::IndexOutOfRange {
                    path: path.to_path_buf(),
                    index: bad as usize + 1,
                    count,
                });
            }
            if arity < 3 {
                short_faces += 1;
            } else {
                corners.extend(face.iter().map(|&i| (base + i as usize) as u32));
                offsets.push(corners.len() as u32);
                if has_normals && normals_ok.is_ok() {
                    for &ni in &m.normal_indices[start..end] {
                        let n = m.normals.get(3 * ni as usize..3 * ni as usize + 3);
                        match n {
                            Some(n) if n.iter().all(|c| c.is_finite()) => {
                                normals.push(Vec3::new(n[0], n[1], n[2]))
                            }
                            _ => normals_ok = Err(BAD_NORMAL.to_string()),
                        }
                    }
                }
            }
            start = end;
        }
    }
    Ok(Polygons {
        positions,
        offsets,
        corners,
        normals: normals_ok.map(|()| normals),
        short_faces,
    })
}

/// The number of faces of a tobj mesh (which leaves the arities out when every face is a
/// triangle).
fn face_count(m: &tobj::Mesh) -> usize {
    if m.face_arities.is_empty() {
        m.indices.len() / 3
    } else {
        m.face_arities.len()
    }
}

impl Polygons {
    /// Drops the faces with no area (measured in f64, relative to the face's size) and
    /// their normals; returns how many.
    fn drop_faces_without_area(&mut self) -> usize {
        let before = self.offsets.len() - 1;
        let keep: Vec<bool> = self
            .offsets
            .par_windows(2)
            .map(|w| polygon_has_area(&self.positions, &self.corners[w[0] as usize..w[1] as usize]))
            .collect();
        if keep.iter().all(|k| *k) {
            // The common case: nothing to drop, nothing to copy.
            return 0;
        }
        let (mut kept_corners, mut kept_offsets) =
            (Vec::with_capacity(self.corners.len()), vec![0u32]);
        let mut kept_normals = self.normals.as_ref().map(|n| Vec::with_capacity(n.len()));
        for (w, keep) in self.offsets.windows(2).zip(keep) {
            let range = w[0] as usize..w[1] as usize;
            if keep {
                if let (Ok(kept), Ok(normals)) = (&mut kept_normals, &self.normals) {
                    kept.extend_from_slice(&normals[range.clone()]);
                }
                kept_corners.extend_from_slice(&self.corners[range]);
                kept_offsets.push(kept_corners.len() as u32);
            }
        }
        self.corners = kept_corners;
        self.offsets = kept_offsets;
        self.normals = kept_normals.map_err(|why| why.clone());
        before - (self.offsets.len() - 1)
    }
}

/// Vertices that no face uses.
fn count_unused_vertices(vertex_count: usize, corners: &[u32]) -> usize {
    let mut used = vec![false; vertex_count];
    corners.iter().for_each(|&i| used[i as usize] = true);
    used.iter().filter(|u| !**u).count()
}

/// True for data that is clearly not text: a NUL byte, or many control characters.
fn looks_binary(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(8192)];
    if head.contains(&0) {
        return true;
    }
    let control = head
        .iter()
        .filter(|&&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r' | 0x0c))
        .count();
    control * 20 > head.len().max(1)
}

/// The first `v` line with a coordinate that is not finite or beyond [`MAX_COORDINATE`]:
/// its 1-based vertex number and line.
fn first_bad_vertex_line(text: &str) -> Option<(usize, usize)> {
    let mut vertex = 0;
    for (line_number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("v") {
            vertex += 1;
            let bad = words.take(3).any(|w| {
                w.parse::<f32>()
                    .is_ok_and(|v| !v.is_finite() || v.abs() > MAX_COORDINATE)
            });
            if bad {
                return Some((vertex, line_number + 1));
            }
        }
    }
    None
}

fn polygon_has_area(positions: &[Vec3], polygon: &[u32]) -> bool {
    let origin = positions[polygon[0] as usize].as_dvec3();
    let mut sum = DVec3::ZERO;
    let mut scale = 0.0f64;
    for i in 0..polygon.len() {
        let a = positions[polygon[i] as usize].as_dvec3() - origin;
        let b = positions[polygon[(i + 1) % polygon.len()] as usize].as_dvec3() - origin;
        sum += a.cross(b);
        scale = scale.max(a.length_squared()).max(b.length_squared());
    }
    sum.length() > 1e-12 * scale
}
