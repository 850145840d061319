//! Wavefront OBJ loading: tobj parses, this module guards and validates.
//!
//! Guards around tobj 4.0.5: MTL files are never parsed (tobj panics on short lines such as
//! `Kd 1 1`); input is size-limited and checked to be text before parsing; invalid UTF-8 is
//! replaced rather than rejected; the parse runs under `catch_unwind` so an unknown tobj
//! panic becomes an error rather than a crash. After parsing: NaN or infinite coordinates,
//! out-of-range indices and empty meshes are errors; short and zero-area faces are dropped
//! with counted warnings.

use std::io::BufReader;
use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use rayon::prelude::*;
use thiserror::Error;

use super::Mesh;
use crate::warning::MeshWarning;

/// Largest coordinate magnitude accepted: beyond it squared lengths overflow f32.
pub const MAX_COORDINATE: f32 = 1e18;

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
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: is a directory, not an OBJ file")]
    IsDirectory { path: PathBuf },
    #[error("{path}: {bytes} bytes is larger than the limit of {limit} bytes")]
    TooLarge {
        path: PathBuf,
        bytes: u64,
        limit: u64,
    },
    #[error("{path}: not a text file (binary data found); expected a Wavefront OBJ")]
    NotText { path: PathBuf },
    #[error("{path}: OBJ parse error: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: vertex {vertex}{} has a coordinate that is NaN, infinite or beyond 1e18", line_suffix(*.line))]
    BadCoordinate {
        path: PathBuf,
        vertex: usize,
        line: Option<usize>,
    },
    #[error("{path}: face refers to vertex {index} but the file has {count} vertices")]
    IndexOutOfRange {
        path: PathBuf,
        index: usize,
        count: usize,
    },
    #[error("{path}: no faces with area: nothing to shade")]
    Empty { path: PathBuf },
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
pub fn parse_obj(
    bytes: &[u8],
    path: &Path,
    options: &ObjOptions,
) -> Result<(Mesh, Vec<MeshWarning>), MeshError> {
    let path_buf = path.to_path_buf();
    if bytes.len() as u64 > options.max_bytes {
        return Err(MeshError::TooLarge {
            path: path_buf,
            bytes: bytes.len() as u64,
            limit: options.max_bytes,
        });
    }
    if looks_binary(bytes) {
        return Err(MeshError::NotText { path: path_buf });
    }
    let mut warnings = Vec::new();
    // Checking the whole buffer first keeps the per-line count off the common path.
    // Valid UTF-8 (the common case) is used as it is, checked once.
    let text = match std::str::from_utf8(bytes) {
        Ok(text) => std::borrow::Cow::Borrowed(text),
        Err(_) => {
            let invalid_lines = bytes
                .split(|&b| b == b'\n')
                .filter(|line| std::str::from_utf8(line).is_err())
                .count();
            warnings.push(MeshWarning::InvalidUtf8Lines(invalid_lines));
            String::from_utf8_lossy(bytes)
        }
    };

    let load_options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    // tobj's parse and, beside it on another thread, one pass over the text for what tobj
    // does not report: `usemtl` lines (materials are ignored) and faces with fewer than
    // three corners (which it drops silently).
    let (parsed, (uses_materials, short_in_text)) = rayon::join(
        || {
            std::panic::catch_unwind(|| {
                let mut reader = BufReader::new(text.as_bytes());
                // Never parse MTL files: the material loader always declines.
                tobj::load_obj_buf(&mut reader, &load_options, |_| {
                    Err(tobj::LoadError::OpenFileFailed)
                })
            })
        },
        || {
            let (mut uses_materials, mut short_in_text) = (false, 0usize);
            for line in text.lines() {
                let mut words = line.split_whitespace();
                match words.next() {
                    Some("usemtl") => uses_materials = true,
                    Some("f") if words.nth(2).is_none() => short_in_text += 1,
                    _ => {}
                }
            }
            (uses_materials, short_in_text)
        },
    );
    let (models, materials) = match parsed {
        Ok(Ok(result)) => result,
        Ok(Err(e)) => {
            return Err(MeshError::Parse {
                path: path_buf,
                message: e.to_string(),
            });
        }
        Err(_) => {
            return Err(MeshError::Parse {
                path: path_buf,
                message: "the OBJ parser failed on this file".into(),
            });
        }
    };
    if materials.is_err() || uses_materials {
        warnings.push(MeshWarning::MaterialsIgnored);
    }
    if models.len() > 1 {
        warnings.push(MeshWarning::ObjectsMerged(models.len()));
    }

    // Merge the models into one indexed polygon list, checking every value. Every list is
    // allocated at its final size once: grown by doubling, the corners of a million
    // triangles would be copied again at each step, into fresh pages.
    let total = |count: fn(&tobj::Mesh) -> usize| models.iter().map(|m| count(&m.mesh)).sum();
    let mut positions: Vec<Vec3> = Vec::with_capacity(total(|m| m.positions.len() / 3));
    // Polygons as one flat corner list with offsets (a million small vectors would cost
    // a million allocations).
    let mut corners: Vec<u32> = Vec::with_capacity(total(|m| m.indices.len()));
    let mut offsets: Vec<u32> = Vec::with_capacity(
        1 + total(|m| {
            if m.face_arities.is_empty() {
                m.indices.len() / 3
            } else {
                m.face_arities.len()
            }
        }),
    );
    offsets.push(0);
    let mut normals: Vec<Vec3> = Vec::with_capacity(total(|m| m.normal_indices.len()));
    let mut normals_ok = Ok(());
    let mut short_faces = 0usize;
    for model in &models {
        let m = &model.mesh;
        let base = positions.len();
        for (i, xyz) in m.positions.chunks_exact(3).enumerate() {
            let p = Vec3::new(xyz[0], xyz[1], xyz[2]);
            if !p.is_finite() || p.abs().max_element() > MAX_COORDINATE {
                // tobj renumbers vertices; find the bad one in the text itself.
                let (vertex, line) = first_bad_vertex_line(&text).unwrap_or((base + i + 1, 0));
                return Err(MeshError::BadCoordinate {
                    path: path_buf,
                    vertex,
                    line: (line > 0).then_some(line),
                });
            }
            positions.push(p);
        }
        let has_normals = !m.normals.is_empty() && m.normal_indices.len() == m.indices.len();
        if !has_normals && normals_ok.is_ok() {
            normals_ok = Err("some faces have no normals".to_string());
        }
        // tobj leaves the arities out when every face is a triangle.
        let all_triangles = m.face_arities.is_empty();
        let face_count = if all_triangles {
            m.indices.len() / 3
        } else {
            m.face_arities.len()
        };
        let mut start = 0usize;
        for f in 0..face_count {
            let arity = if all_triangles { 3 } else { m.face_arities[f] };
            let end = start + arity as usize;
            let Some(face) = m.indices.get(start..end) else {
                return Err(MeshError::Parse {
                    path: path_buf,
                    message: "face list is truncated".into(),
                });
            };
            let count = m.positions.len() / 3;
            if let Some(&bad) = face.iter().find(|&&i| i as usize >= count) {
                return Err(MeshError::IndexOutOfRange {
                    path: path_buf,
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
                            _ => {
                                normals_ok =
                                    Err("a normal index is out of range or not finite".to_string())
                            }
                        }
                    }
                }
            }
            start = end;
        }
    }
    let short_faces = short_faces.max(short_in_text);
    if short_faces > 0 {
        warnings.push(MeshWarning::ShortFacesDropped(short_faces));
    }

    // Drop faces with no area (measured in f64, relative to the face's size).
    let before = offsets.len() - 1;
    let keep: Vec<bool> = offsets
        .par_windows(2)
        .map(|w| polygon_has_area(&positions, &corners[w[0] as usize..w[1] as usize]))
        .collect();
    let had_normals = !normals.is_empty();
    let (corners, offsets, kept_normals) = if keep.iter().all(|k| *k) {
        // The common case: nothing to drop, nothing to copy.
        let normals = if normals_ok.is_ok() && normals.len() >= corners.len() {
            normals
        } else {
            Vec::new()
        };
        (corners, offsets, normals)
    } else {
        let (mut kept_corners, mut kept_offsets) = (Vec::with_capacity(corners.len()), vec![0u32]);
        let mut kept_normals = Vec::with_capacity(normals.len());
        for (w, keep) in offsets.windows(2).zip(keep) {
            let range = w[0] as usize..w[1] as usize;
            if keep {
                if normals_ok.is_ok() && range.end <= normals.len() {
                    kept_normals.extend_from_slice(&normals[range.clone()]);
                }
                kept_corners.extend_from_slice(&corners[range]);
                kept_offsets.push(kept_corners.len() as u32);
            }
        }
        (kept_corners, kept_offsets, kept_normals)
    };
    let polygon_count = offsets.len() - 1;
    if polygon_count < before {
        warnings.push(MeshWarning::DegenerateFacesDropped(before - polygon_count));
    }
    if polygon_count == 0 {
        return Err(MeshError::Empty { path: path_buf });
    }
    let authored = match normals_ok {
        Ok(()) => Some(kept_normals),
        Err(why) => {
            // Files without any normals are common; only report partial or broken ones.
            if had_normals || models.iter().any(|m| !m.mesh.normals.is_empty()) {
                warnings.push(MeshWarning::AuthoredNormalsDropped(why));
            }
            None
        }
    };
    let mut used = vec![false; positions.len()];
    corners.iter().for_each(|&i| used[i as usize] = true);
    let unused = used.iter().filter(|u| !**u).count();
    if unused > 0 {
        warnings.push(MeshWarning::UnusedVertices(unused));
    }
    let mut mesh = Mesh::from_corner_list(positions, offsets, corners, authored);
    if options.fit_unit_sphere {
        mesh.fit_unit_sphere();
    }
    Ok((mesh, warnings))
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
