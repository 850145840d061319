//! Hostile OBJ input: every fixture in `tests/fixtures/hostile/` gives its documented
//! error or warnings and never panics; random bytes and mutated OBJ text never panic.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use shading_core::mesh::obj::{MeshError, ObjOptions, load_obj, parse_obj};
use shading_core::warning::MeshWarning;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/hostile")
        .join(name)
}

fn load(name: &str) -> Result<(shading_core::mesh::Mesh, Vec<MeshWarning>), MeshError> {
    load_obj(&fixture(name), &ObjOptions::default())
}

fn error(name: &str) -> MeshError {
    match load(name) {
        Ok((mesh, warnings)) => panic!(
            "{name} loaded: {} triangles, {warnings:?}",
            mesh.triangle_count()
        ),
        Err(e) => {
            assert!(
                e.to_string().contains(name),
                "the message names the file: {e}"
            );
            e
        }
    }
}

fn warnings(name: &str) -> Vec<MeshWarning> {
    let (mesh, warnings) = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(mesh.triangle_count() > 0);
    assert!(mesh.positions.iter().all(|p| p.is_finite()));
    warnings
}

#[test]
fn non_finite_coordinates_are_errors_with_the_line() {
    let e = error("nan.obj");
    assert!(
        matches!(
            e,
            MeshError::BadCoordinate {
                vertex: 4,
                line: Some(4),
                ..
            }
        ),
        "{e}"
    );
    assert!(matches!(
        error("inf.obj"),
        MeshError::BadCoordinate { vertex: 4, .. }
    ));
    assert!(matches!(
        error("huge.obj"),
        MeshError::BadCoordinate { vertex: 2, .. }
    ));
}

#[test]
fn bad_indices_are_errors() {
    for name in [
        "bad_index.obj",
        "negative_index.obj",
        "zero_index.obj",
        "bad_normal_index.obj",
    ] {
        let e = error(name);
        assert!(
            matches!(
                e,
                MeshError::IndexOutOfRange { .. } | MeshError::Parse { .. }
            ),
            "{name}: {e}"
        );
    }
}

#[test]
fn files_without_faces_are_errors() {
    for name in [
        "empty.obj",
        "lines_only.obj",
        "not_obj_text.obj",
        "zero_area.obj",
    ] {
        let e = error(name);
        assert!(
            matches!(e, MeshError::Empty { .. } | MeshError::Parse { .. }),
            "{name}: {e}"
        );
    }
    assert!(matches!(error("zero_area.obj"), MeshError::Empty { .. }));
    assert!(matches!(error("empty.obj"), MeshError::Empty { .. }));
}

#[test]
fn binary_data_and_directories_are_refused() {
    assert!(matches!(
        error("random_bytes.obj"),
        MeshError::NotText { .. }
    ));
    assert!(matches!(error("dir.obj"), MeshError::IsDirectory { .. }));
    assert!(matches!(error("missing.obj"), MeshError::Io { .. }));
}

#[test]
fn oversized_input_is_refused_before_parsing() {
    let options = ObjOptions {
        max_bytes: 16,
        ..ObjOptions::default()
    };
    let e = load_obj(&fixture("some_zero_area.obj"), &options).unwrap_err();
    assert!(matches!(e, MeshError::TooLarge { limit: 16, .. }), "{e}");
}

#[test]
fn recoverable_problems_are_counted_warnings() {
    // A short MTL line would panic tobj: MTL files are never parsed.
    assert!(warnings("short_mtl.obj").contains(&MeshWarning::MaterialsIgnored));
    assert!(warnings("non_utf8.obj").contains(&MeshWarning::InvalidUtf8Lines(1)));
    assert!(warnings("some_zero_area.obj").contains(&MeshWarning::DegenerateFacesDropped(1)));
    assert!(warnings("two_vertex_face.obj").contains(&MeshWarning::ShortFacesDropped(1)));
}

#[test]
fn tiny_and_far_away_meshes_load_and_are_fitted() {
    for name in ["tiny.obj", "far_away.obj"] {
        let (mesh, _) = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (center, radius) = mesh.bounding_sphere();
        assert!(
            center.length() < 1e-3 && (radius - 1.0).abs() < 1e-3,
            "{name}: fitted to {center} {radius}"
        );
        assert!(
            mesh.try_polygon_normal(0).is_some(),
            "{name}: the face keeps its normal"
        );
    }
}

#[test]
fn malformed_lines_do_not_panic() {
    for name in ["malformed_face.obj", "short_vertex.obj"] {
        // Either outcome is acceptable; what matters is a value, not a panic.
        let _ = load(name);
    }
}

fn obj_line() -> impl Strategy<Value = String> {
    let num = prop_oneof![
        (-1e3f32..1e3).prop_map(|v| v.to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e39".to_string()),
        Just("".to_string()),
        "[0-9.eE+-]{1,6}",
    ];
    let index = prop_oneof![(-20i32..20).prop_map(|v| v.to_string()), "[0-9/-]{1,5}"];
    prop_oneof![
        (num.clone(), num.clone(), num.clone()).prop_map(|(a, b, c)| format!("v {a} {b} {c}")),
        (num.clone(), num.clone(), num).prop_map(|(a, b, c)| format!("vn {a} {b} {c}")),
        proptest::collection::vec(index, 0..6).prop_map(|v| format!("f {}", v.join(" "))),
        Just("mtllib x.mtl".to_string()),
        Just("usemtl x".to_string()),
        Just("o part".to_string()),
        "[ -~]{0,20}",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Random bytes never panic the loader.
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let _ = parse_obj(&bytes, Path::new("random.obj"), &ObjOptions::default());
    }

    /// Mutated OBJ text never panics, and whatever loads is finite and indexed in range.
    #[test]
    fn mutated_obj_text_never_panics(lines in proptest::collection::vec(obj_line(), 0..40)) {
        let text = lines.join("\n");
        if let Ok((mesh, _)) = parse_obj(text.as_bytes(), Path::new("mutated.obj"), &ObjOptions::default()) {
            prop_assert!(mesh.positions.iter().all(|p| p.is_finite()));
            prop_assert!(mesh.corner_positions.iter().all(|&i| (i as usize) < mesh.positions.len()));
            prop_assert!(mesh.triangle_count() > 0);
        }
    }
}
