//! The parallel parse of an OBJ file's text: the text cut at line boundaries into pieces
//! parsed on every core, then joined. It reads the subset of OBJ that meshes from
//! modelling tools and scanners are written in (`v`, `vn`, `vt` and `f` lines, comments,
//! and `o`, `g`, `s`, `mtllib` and `usemtl` before or between them) and gives exactly the
//! polygons that tobj's parse, merged by the loader, gives: the same positions
//! in the same order (tobj numbers them in the order the faces first use them, and leaves
//! out those no face uses), the same corners and the same authored normals. Every float
//! and index is read by the standard library's `from_str`, as tobj reads them.
//!
//! Anything outside the subset, or anything tobj would refuse or treat in its own way,
//! makes [`parse`] answer `None`, and the loader hands the whole text to tobj: relative
//! (negative) or zero indices, a face with fewer than three corners, `l` lines, a `v` line
//! with a w or colours, an `o` or `g` line after a face (a second object), an index out of
//! range, a corner without a normal in a file with normals, a coordinate the loader
//! refuses, a `usemtl` without a name, a line that does not parse.

use glam::Vec3;
use rayon::prelude::*;

use super::polygons::{BAD_NORMAL, MAX_COORDINATE, NO_NORMALS, Parsed, Polygons};

/// An index a corner does not give (tobj's `MISSING_INDEX`, in 32 bits).
const MISSING: u32 = u32::MAX;

/// Pieces of text smaller than this are not cut further (a piece costs a task and a join).
const MIN_PIECE_BYTES: usize = 256 << 10;

/// One corner of a face as the file writes it: 0-based indices, or [`MISSING`].
#[derive(Clone, Copy)]
struct Corner {
    v: u32,
    vt: u32,
    vn: u32,
}

/// What one piece of the text holds, in the order of its lines.
#[derive(Default)]
struct Piece {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    texcoords: usize,
    corners: Vec<Corner>,
    /// Corners per face.
    arities: Vec<u32>,
    /// An `o` or `g` line is in this piece.
    group: bool,
    /// An `o` or `g` line follows a face of this piece.
    group_after_face: bool,
    /// A `mtllib` or `usemtl` line is in this piece.
    materials: bool,
}

/// The polygons of `text` as tobj's parse and the loader's merge give them, or `None`
/// when the text is outside the subset this parse reads (see the module's documentation).
pub(super) fn parse(text: &str) -> Option<Parsed> {
    let pieces: Vec<Piece> = cut_at_lines(text)
        .into_par_iter()
        .map(|range| parse_piece(&text[range]))
        .collect::<Option<_>>()?;
    // One object: no `o` or `g` line after the first face.
    let mut faces_before = false;
    for piece in &pieces {
        if piece.group_after_face || (piece.group && faces_before) {
            return None;
        }
        faces_before |= !piece.arities.is_empty();
    }
    let join = |part: fn(&Piece) -> &Vec<Vec3>| -> Vec<Vec3> {
        let mut all = Vec::with_capacity(pieces.iter().map(|p| part(p).len()).sum());
        pieces.iter().for_each(|p| all.extend_from_slice(part(p)));
        all
    };
    let file_positions = join(|p| &p.positions);
    let file_normals = join(|p| &p.normals);
    let texcoords: usize = pieces.iter().map(|p| p.texcoords).sum();
    let corner_count = pieces.iter().map(|p| p.corners.len()).sum();
    let mut corners: Vec<Corner> = Vec::with_capacity(corner_count);
    let mut offsets: Vec<u32> =
        Vec::with_capacity(1 + pieces.iter().map(|p| p.arities.len()).sum::<usize>());
    offsets.push(0);
    for piece in &pieces {
        corners.extend_from_slice(&piece.corners);
        for &arity in &piece.arities {
            offsets.push(offsets[offsets.len() - 1] + arity);
        }
    }
    let materials = pieces.iter().any(|p| p.materials);
    drop(pieces);

    // tobj's checks, made when it builds its mesh: each a refusal, left to tobj.
    let in_range = |i: u32, count: usize| i != MISSING && (i as usize) < count;
    let valid = corners.par_iter().all(|c| {
        in_range(c.v, file_positions.len())
            && (texcoords == 0 || c.vt == MISSING || (c.vt as usize) < texcoords)
            && (file_normals.is_empty() || in_range(c.vn, file_normals.len()))
    });
    if !valid {
        return None;
    }

    // The positions in the order the corners first use them, as tobj numbers them.
    let mut number_of = vec![MISSING; file_positions.len()];
    let mut positions = Vec::new();
    let corner_positions: Vec<u32> = corners
        .iter()
        .map(|c| {
            let number = &mut number_of[c.v as usize];
            if *number == MISSING {
                *number = positions.len() as u32;
                positions.push(file_positions[c.v as usize]);
            }
            *number
        })
        .collect();
    // A coordinate the loader refuses: tobj's path reports it, with its line.
    if !positions
        .par_iter()
        .all(|p| p.is_finite() && p.abs().max_element() <= MAX_COORDINATE)
    {
        return None;
    }
    let normals = if file_normals.is_empty() || corners.is_empty() {
        Err(NO_NORMALS.to_string())
    } else {
        let per_corner: Vec<Vec3> = corners
            .par_iter()
            .map(|c| file_normals[c.vn as usize])
            .collect();
        if per_corner.par_iter().all(|n| n.is_finite()) {
            Ok(per_corner)
        } else {
            Err(BAD_NORMAL.to_string())
        }
    };
    Some(Parsed {
        polygons: Polygons {
            positions,
            offsets,
            corners: corner_positions,
            normals,
            short_faces: 0,
        },
        objects: 1,
        materials_ignored: materials,
        authored_normals: !file_normals.is_empty() && !corners.is_empty(),
    })
}

/// Byte ranges of `text` that together cover it, each ending just after a line break
/// (the last at the end): a few per thread, so that the threads stay busy to the end.
fn cut_at_lines(text: &str) -> Vec<std::ops::Range<usize>> {
    let wanted = (rayon::current_num_threads() * 4).max(1);
    let piece = (text.len() / wanted).max(MIN_PIECE_BYTES);
    let bytes = text.as_bytes();
    let mut ranges = Vec::with_capacity(wanted + 1);
    let mut start = 0;
    while start < bytes.len() {
        let end = match bytes.get(start + piece..) {
            Some(rest) => rest
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |at| start + piece + at + 1),
            None => bytes.len(),
        };
        ranges.push(start..end);
        start = end;
    }
    ranges
}

/// The lines of one piece, or `None` when one is outside the subset.
fn parse_piece(text: &str) -> Option<Piece> {
    let mut piece = Piece::default();
    // tobj splits a line's words at Unicode whitespace. In ASCII text without a vertical
    // tab that is exactly `split_ascii_whitespace`, which is faster.
    if text.is_ascii() && !text.contains('\x0b') {
        for line in text.split('\n') {
            parse_line(line, line.split_ascii_whitespace(), &mut piece)?;
        }
    } else {
        for line in text.split('\n') {
            parse_line(line, line.split_whitespace(), &mut piece)?;
        }
    }
    Some(piece)
}

/// One line (without its line break) into `piece`; `words` are its words.
fn parse_line<'a>(
    line: &'a str,
    mut words: impl Iterator<Item = &'a str>,
    piece: &mut Piece,
) -> Option<()> {
    match words.next() {
        Some("v") => {
            let p = floats::<3>(&mut words)?;
            // A w or vertex colours: tobj's.
            if words.next().is_some() {
                return None;
            }
            piece.positions.push(Vec3::from_array(p));
        }
        // tobj reads the first three (two) values and ignores any more.
        Some("vn") => piece
            .normals
            .push(Vec3::from_array(floats::<3>(&mut words)?)),
        Some("vt") => {
            floats::<2>(&mut words)?;
            piece.texcoords += 1;
        }
        Some("f") => {
            let before = piece.corners.len();
            for word in words {
                piece.corners.push(corner(word)?);
            }
            let arity = piece.corners.len() - before;
            if arity < 3 {
                return None;
            }
            piece.arities.push(arity as u32);
        }
        Some("o" | "g") => {
            piece.group = true;
            piece.group_after_face |= !piece.arities.is_empty();
        }
        Some("mtllib") => piece.materials = true,
        Some("usemtl") => {
            // tobj refuses a `usemtl` without a name (its name is after the first space).
            let line = line.strip_suffix('\r').unwrap_or(line);
            if line.split_once(' ').unwrap_or_default().1.trim().is_empty() {
                return None;
            }
            piece.materials = true;
        }
        // A line that is a point or a line: tobj's (it may also be a polygon).
        Some("l") => return None,
        // Blank lines, comments, smoothing groups and what tobj ignores.
        _ => {}
    }
    Some(())
}

/// The first `N` words as floats, as tobj reads them.
fn floats<'a, const N: usize>(words: &mut impl Iterator<Item = &'a str>) -> Option<[f32; N]> {
    let mut values = [0.0; N];
    for value in &mut values {
        *value = words.next()?.parse().ok()?;
    }
    Some(values)
}

/// One corner, `v`, `v/vt`, `v//vn` or `v/vt/vn`, with positive indices.
fn corner(word: &str) -> Option<Corner> {
    let mut indices = [MISSING; 3];
    for (k, part) in word.split('/').enumerate() {
        let index = indices.get_mut(k)?;
        if !part.is_empty() {
            let value: isize = part.parse().ok()?;
            // Relative (negative) indices count back from the line; 0 is none at all.
            if value <= 0 {
                return None;
            }
            *index = u32::try_from(value - 1).ok().filter(|&i| i != MISSING)?;
        }
    }
    Some(Corner {
        v: indices[0],
        vt: indices[1],
        vn: indices[2],
    })
}

#[cfg(test)]
mod tests {
    //! The parallel parse against tobj's, merged the same way: equal wherever it answers,
    //! and it answers for the files meshes come in.

    use std::fmt::Write as _;
    use std::path::Path;

    use proptest::prelude::*;

    use super::*;

    /// tobj's parse of `text`, merged, or `None` where tobj (or the merge) refuses it.
    fn tobj(text: &str) -> Option<Parsed> {
        super::super::parse_with_tobj(text, Path::new("test.obj")).ok()
    }

    /// Asserts that the parallel parse, where it answers, gives tobj's polygons; returns
    /// whether it answered.
    fn agrees(label: &str, text: &str) -> bool {
        let Some(parsed) = parse(text) else {
            return false;
        };
        assert_eq!(Some(parsed), tobj(text), "{label}: differs from tobj's");
        true
    }

    const CUBE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";

    #[test]
    fn the_files_meshes_come_in_parse_as_tobj_parses_them() {
        let cases = [
            ("triangles", format!("{CUBE}f 1 2 3\nf 1 3 4\n")),
            (
                "a quad and a pentagon",
                format!("{CUBE}f 1 2 3 4\nf 5 6 7 8 1\n"),
            ),
            (
                "positions used out of order, forward, and not at all",
                "f 3 1 2\nf 2 5 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\nv 1 1 0\n".into(),
            ),
            (
                "normals",
                format!("{CUBE}vn 0 0 1\nvn 0 1 0\nf 1//1 2//1 3//2\nf 1//2 3//2 4//1\n"),
            ),
            (
                "texture coordinates and normals",
                format!(
                    "{CUBE}vt 0 0\nvt 1 0 0.5\nvn 0 0 1\nf 1/1/1 2/2/1 3/2/1\nf 1/2/1 3//1 4/1/1\n"
                ),
            ),
            (
                "a broken normal",
                format!("{CUBE}vn 0 0 1\nvn nan 0 1\nf 1//1 2//2 3//1\n"),
            ),
            (
                "comments, blank lines, groups before the faces, materials, CRLF, tabs",
                format!(
                    "# made by hand\r\nmtllib a.mtl\r\no cube\r\ng side\r\n\r\n{}s 1\r\nusemtl red\r\n\tf  1 2\t3 \r\nf 1 3 4",
                    CUBE.replace('\n', "\r\n")
                ),
            ),
            (
                "non-ASCII text, Unicode spaces and a vertical tab",
                format!("# Würfel — ein Test\n{CUBE}f\x0b1 2 3\nf 1\u{a0}3\u{2003}4\n"),
            ),
            (
                "exponents, signs, and values tobj's parse reads",
                "v 1e-3 -2.5E2 +.5\nv 3. 0 0\nv 0 1e1 0\nf 1 2 3\n".into(),
            ),
            ("no faces", CUBE.into()),
        ];
        for (label, text) in cases {
            assert!(agrees(label, &text), "{label}: the parallel parse declined");
        }
    }

    #[test]
    fn what_tobj_reads_in_its_own_way_is_left_to_tobj() {
        let cases = [
            ("relative indices", format!("{CUBE}f -1 -2 -3\n")),
            ("index 0", format!("{CUBE}f 0 1 2\n")),
            ("an index out of range", format!("{CUBE}f 1 2 9\n")),
            (
                "a normal index out of range",
                format!("{CUBE}vn 0 0 1\nf 1//1 2//1 3//2\n"),
            ),
            (
                "a corner without a normal",
                format!("{CUBE}vn 0 0 1\nf 1//1 2 3//1\n"),
            ),
            (
                "vertex normals never used",
                format!("{CUBE}vn 0 0 1\nf 1 2 3\n"),
            ),
            ("a face with two corners", format!("{CUBE}f 1 2\nf 1 2 3\n")),
            ("an l line", format!("{CUBE}l 1 2 3\n")),
            (
                "a second object",
                format!("{CUBE}o a\nf 1 2 3\no b\nf 1 3 4\n"),
            ),
            ("a w", format!("v 0 0 0 2\n{CUBE}f 1 2 3\n")),
            ("vertex colours", format!("v 0 0 0 1 0 0\n{CUBE}f 1 2 3\n")),
            ("a short v line", format!("v 0 0\n{CUBE}f 1 2 3\n")),
            (
                "a word that is not a float",
                format!("{CUBE}vn 0 x 1\nf 1 2 3\n"),
            ),
            (
                "an infinite coordinate",
                format!("v inf 0 0\n{CUBE}f 1 2 3\n"),
            ),
            ("a huge coordinate", format!("v 1e30 0 0\n{CUBE}f 1 2 3\n")),
            (
                "a usemtl without a name",
                format!("{CUBE}usemtl\nf 1 2 3\n"),
            ),
            ("four parts to a corner", format!("{CUBE}f 1/1/1/1 2 3\n")),
        ];
        for (label, text) in cases {
            assert!(
                parse(&text).is_none(),
                "{label}: the parallel parse answered"
            );
        }
    }

    #[test]
    fn the_bundled_meshes_parse_as_tobj_parses_them() {
        let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
        for name in ["bunny.obj", "teapot.obj"] {
            let text = std::fs::read_to_string(assets.join(name)).unwrap();
            assert!(agrees(name, &text), "{name}: the parallel parse declined");
        }
    }

    /// A grid of `n` x `n` quads with normals, a few MB: many pieces, cut mid-file.
    fn grid(n: usize, group_at_half: bool) -> String {
        let mut text = String::from("# grid\n");
        for j in 0..=n {
            for i in 0..=n {
                writeln!(
                    text,
                    "v {} {} {}",
                    i as f32 * 0.1,
                    j as f32 * 0.1,
                    ((i * j) % 7) as f32
                )
                .unwrap();
            }
        }
        text.push_str("vn 0 0 1\n");
        if group_at_half {
            text.push_str("g grid\n");
        }
        let v = |i: usize, j: usize| j * (n + 1) + i + 1;
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
                writeln!(text, "f {a}//1 {b}//1 {c}//1 {d}//1").unwrap();
            }
        }
        text
    }

    #[test]
    fn a_file_of_many_pieces_parses_as_tobj_parses_it() {
        let text = grid(400, true);
        assert!(cut_at_lines(&text).len() > 2, "the text is cut into pieces");
        assert!(agrees("grid", &text), "the parallel parse declined");
        // A second object whose `o` line is in a later piece than the first faces.
        let two_objects = format!("{text}o second\nf 1 2 3\n");
        assert!(
            parse(&two_objects).is_none(),
            "a second object, pieces apart"
        );
    }

    #[test]
    fn the_pieces_cover_the_text_and_end_at_line_breaks() {
        for text in [grid(300, false), String::new(), "v 1 2 3".into()] {
            let ranges = cut_at_lines(&text);
            let mut next = 0;
            for range in &ranges {
                assert_eq!(range.start, next, "pieces are contiguous");
                assert!(range.end > range.start);
                assert!(range.end == text.len() || text.as_bytes()[range.end - 1] == b'\n');
                next = range.end;
            }
            assert_eq!(next, text.len(), "the pieces cover the text");
        }
    }

    /// A line of an OBJ file: mostly well formed, sometimes not.
    fn obj_line() -> impl Strategy<Value = String> {
        let float = prop::sample::select(vec![
            "0", "1", "-2.5", "1e3", "+.5", "3.", "nan", "inf", "1e30", "x", "0x1",
        ]);
        let index = -2i32..12;
        let corner = (
            index.clone(),
            prop::option::of(index.clone()),
            prop::option::of(index),
        )
            .prop_map(|(v, vt, vn)| match (vt, vn) {
                (None, None) => v.to_string(),
                (Some(t), None) => format!("{v}/{t}"),
                (None, Some(n)) => format!("{v}//{n}"),
                (Some(t), Some(n)) => format!("{v}/{t}/{n}"),
            });
        prop_oneof![
            4 => prop::collection::vec(float.clone(), 3).prop_map(|f| format!("v {}", f.join(" "))),
            1 => prop::collection::vec(float.clone(), 1..7).prop_map(|f| format!("v {}", f.join(" "))),
            2 => prop::collection::vec(float.clone(), 3).prop_map(|f| format!("vn {}", f.join(" "))),
            1 => prop::collection::vec(float, 1..4).prop_map(|f| format!("vt {}", f.join(" "))),
            5 => prop::collection::vec(corner, 1..6).prop_map(|c| format!("f {}", c.join(" "))),
            1 => prop::sample::select(vec![
                "", "# comment", "o part", "g", "s off", "usemtl", "usemtl m", "mtllib m.mtl",
                "l 1 2", "\t", "vp 1", "f", "v\u{a0}1 2 3",
            ])
            .prop_map(String::from),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        #[test]
        fn wherever_it_answers_it_gives_tobjs_polygons(
            lines in prop::collection::vec(obj_line(), 0..40),
            crlf in any::<bool>(),
        ) {
            let text = lines.join(if crlf { "\r\n" } else { "\n" });
            agrees("random", &text);
        }

        #[test]
        fn well_formed_files_are_read_by_the_parallel_parse(
            faces in prop::collection::vec(prop::collection::vec(1u32..9, 3..6), 1..30),
            normals in any::<bool>(),
        ) {
            let mut text = String::from(CUBE);
            if normals {
                text.push_str("vn 0 0 1\nvn 1 0 0\n");
            }
            for face in &faces {
                let corners: Vec<String> = face
                    .iter()
                    .map(|v| if normals { format!("{v}//{}", 1 + v % 2) } else { v.to_string() })
                    .collect();
                writeln!(text, "f {}", corners.join(" ")).unwrap();
            }
            prop_assert!(agrees("well formed", &text), "declined: {text}");
        }
    }
}
