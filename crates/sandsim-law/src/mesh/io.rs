//! STL (ASCII and binary) and Wavefront OBJ readers.

use std::path::Path;

use nalgebra::Point3;

use super::{weld, MeshError, TriMesh};

/// File format a mesh was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    /// Binary STL (80-byte header, triangle count, 50 bytes per triangle).
    StlBinary,
    /// ASCII STL (`solid ... facet normal ... outer loop ... vertex ...`).
    StlAscii,
    /// Wavefront OBJ (`v` and `f` statements).
    Obj,
}

/// What a reader found besides the mesh itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LoadInfo {
    /// The format that was detected.
    pub format: MeshFormat,
    /// Vertices merged while welding STL corners by exact coordinate equality
    /// (always 0 for OBJ, which is indexed already and is welded, if needed,
    /// by [`TriMesh::prepare`]).
    pub merged_vertices: usize,
}

/// Size of the binary STL header plus triangle count (bytes).
const STL_HEADER: usize = 84;
/// Size of one binary STL triangle record (bytes).
const STL_RECORD: usize = 50;

impl TriMesh {
    /// Reads a mesh file, choosing the reader by extension (case-insensitive):
    /// `.stl` ([`TriMesh::from_stl_bytes`]) or `.obj`
    /// ([`TriMesh::from_obj_str`]). Coordinates are taken as metres.
    ///
    /// # Errors
    /// [`MeshError::UnsupportedFormat`] for another extension,
    /// [`MeshError::Io`] when the file cannot be read, and the parser errors.
    pub fn load(path: &Path) -> Result<TriMesh, MeshError> {
        Self::load_with_info(path).map(|(mesh, _)| mesh)
    }

    /// Like [`TriMesh::load`], also returning the detected format and the
    /// number of vertices welded.
    ///
    /// # Errors
    /// As [`TriMesh::load`].
    pub fn load_with_info(path: &Path) -> Result<(TriMesh, LoadInfo), MeshError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let read = || {
            crate::input::read_bounded(path, crate::input::MESH_BYTES_MAX).map_err(|source| {
                MeshError::Io {
                    path: path.to_path_buf(),
                    source,
                }
            })
        };
        match ext.as_deref() {
            Some("stl") => Self::from_stl_bytes_with_info(&read()?),
            Some("obj") => {
                // OBJ numbers and keywords are ASCII; comments or names in
                // another encoding must not make the file unreadable.
                let bytes = read()?;
                let text = String::from_utf8_lossy(&bytes);
                let mesh = Self::from_obj_str(&text)?;
                Ok((
                    mesh,
                    LoadInfo {
                        format: MeshFormat::Obj,
                        merged_vertices: 0,
                    },
                ))
            }
            _ => Err(MeshError::UnsupportedFormat {
                path: path.to_path_buf(),
            }),
        }
    }

    /// Parses STL data, ASCII or binary, and welds the corners of its facets
    /// by exact coordinate equality (STL has no shared vertices).
    ///
    /// Detection: data of at least 84 bytes whose size is exactly
    /// `84 + 50 n`, with `n` the little-endian count at bytes 80..84, is
    /// binary even when its header starts with `solid` (many CAD exporters
    /// write that). Otherwise text (no control bytes other than white space)
    /// starting with `solid` (case-insensitive, after white space) is ASCII,
    /// other text is rejected, and anything else of at least 84 bytes is
    /// taken as a binary file whose size is wrong (e.g. truncated). Facet
    /// normals are ignored (the winding defines the normal); ASCII loops with
    /// more than three vertices are fan-triangulated; several `solid` blocks
    /// are concatenated. Coordinates are taken as metres.
    ///
    /// # Errors
    /// [`MeshError::EmptyInput`], [`MeshError::UnrecognizedStl`],
    /// [`MeshError::StlSizeMismatch`] (e.g. a truncated file),
    /// [`MeshError::Parse`] with the line number for ASCII syntax errors,
    /// [`MeshError::NonFiniteVertex`] (index `3 × facet + corner`),
    /// [`MeshError::NoTriangles`] for a file without facets.
    pub fn from_stl_bytes(bytes: &[u8]) -> Result<TriMesh, MeshError> {
        Self::from_stl_bytes_with_info(bytes).map(|(mesh, _)| mesh)
    }

    /// Like [`TriMesh::from_stl_bytes`], also returning the detected format
    /// and the number of corners merged by welding.
    ///
    /// # Errors
    /// As [`TriMesh::from_stl_bytes`].
    pub fn from_stl_bytes_with_info(bytes: &[u8]) -> Result<(TriMesh, LoadInfo), MeshError> {
        if bytes.iter().all(u8::is_ascii_whitespace) {
            return Err(MeshError::EmptyInput { format: "STL" });
        }
        let (corners, format) = if binary_size_matches(bytes) {
            (parse_binary(bytes)?, MeshFormat::StlBinary)
        } else if let Some(text) = stl_text(bytes) {
            if starts_with_solid(&text) {
                (parse_ascii(&text)?, MeshFormat::StlAscii)
            } else {
                return Err(MeshError::UnrecognizedStl { bytes: bytes.len() });
            }
        } else if bytes.len() >= STL_HEADER {
            // Not text: a binary file whose size is wrong (truncated, or
            // trailing bytes). parse_binary reports the mismatch.
            (parse_binary(bytes)?, MeshFormat::StlBinary)
        } else {
            return Err(MeshError::UnrecognizedStl { bytes: bytes.len() });
        };
        if corners.is_empty() {
            return Err(MeshError::NoTriangles);
        }
        let (vertices, remap) = weld(&corners);
        if vertices.len() > u32::MAX as usize {
            return Err(MeshError::TooManyVertices {
                count: vertices.len(),
            });
        }
        let triangles = remap.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let info = LoadInfo {
            format,
            merged_vertices: corners.len() - vertices.len(),
        };
        Ok((
            TriMesh {
                vertices,
                triangles,
            },
            info,
        ))
    }

    /// Parses Wavefront OBJ text: `v x y z [w]` vertices (extra values such
    /// as `w` or colours ignored) and `f` faces whose references may be `v`,
    /// `v/vt`, `v//vn` or `v/vt/vn`, 1-based or negative (relative to the
    /// vertices read so far). Faces with more than three vertices are
    /// fan-triangulated from their first vertex; every other statement
    /// (`vt`, `vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, `l`, ...) and `#`
    /// comments are ignored. Coordinates are taken as metres. Vertices are not
    /// welded here; [`TriMesh::prepare`] does that.
    ///
    /// # Errors
    /// [`MeshError::EmptyInput`], [`MeshError::Parse`] with the line number
    /// (bad number, index 0 or out of range, face with fewer than three
    /// vertices), [`MeshError::NonFiniteVertex`] (0-based `v` index),
    /// [`MeshError::NoTriangles`] when there is no face.
    pub fn from_obj_str(text: &str) -> Result<TriMesh, MeshError> {
        if text.trim().is_empty() {
            return Err(MeshError::EmptyInput { format: "OBJ" });
        }
        let mut vertices: Vec<Point3<f64>> = Vec::new();
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        // Largest positive (forward-capable) reference and its line, checked
        // once all vertices are known.
        let mut max_ref: Option<(u64, usize)> = None;
        let mut face: Vec<u32> = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let content = raw.split('#').next().unwrap_or("");
            let mut tokens = content.split_whitespace();
            match tokens.next() {
                Some("v") => {
                    let mut xyz = [0.0; 3];
                    for c in &mut xyz {
                        let tok = tokens.next();
                        *c = tok.and_then(|t| t.parse::<f64>().ok()).ok_or_else(|| {
                            obj_err(line, "a vertex coordinate (number)", found(tok))
                        })?;
                    }
                    if xyz.iter().any(|c| !c.is_finite()) {
                        return Err(MeshError::NonFiniteVertex {
                            index: vertices.len(),
                        });
                    }
                    if vertices.len() >= u32::MAX as usize {
                        return Err(MeshError::TooManyVertices {
                            count: vertices.len() + 1,
                        });
                    }
                    vertices.push(Point3::new(xyz[0], xyz[1], xyz[2]));
                }
                Some("f") => {
                    face.clear();
                    for tok in tokens {
                        let idx = tok.split('/').next().unwrap_or("");
                        let value: i64 = idx.parse().map_err(|_| {
                            obj_err(
                                line,
                                "a vertex reference (v, v/vt, v//vn or v/vt/vn)",
                                found(Some(tok)),
                            )
                        })?;
                        let resolved = if value > 0 {
                            let zero_based = (value - 1) as u64;
                            if max_ref.is_none_or(|(m, _)| zero_based > m) {
                                max_ref = Some((zero_based, line));
                            }
                            zero_based
                        } else if value < 0 && value.unsigned_abs() <= vertices.len() as u64 {
                            vertices.len() as u64 - value.unsigned_abs()
                        } else {
                            return Err(obj_err(
                                line,
                                &format!(
                                    "a vertex index in 1..={n} or -{n}..=-1 ({n} vertices so far)",
                                    n = vertices.len()
                                ),
                                found(Some(tok)),
                            ));
                        };
                        let resolved = u32::try_from(resolved).map_err(|_| {
                            obj_err(line, "a vertex index below 2^32", found(Some(tok)))
                        })?;
                        face.push(resolved);
                    }
                    if face.len() < 3 {
                        return Err(obj_err(
                            line,
                            "at least 3 vertex references in a face",
                            format!("{}", face.len()),
                        ));
                    }
                    for k in 1..face.len() - 1 {
                        triangles.push([face[0], face[k], face[k + 1]]);
                    }
                }
                _ => {}
            }
        }
        if let Some((m, line)) = max_ref {
            if m >= vertices.len() as u64 {
                return Err(obj_err(
                    line,
                    &format!("a vertex index in 1..={}", vertices.len()),
                    format!("`{}`", m + 1),
                ));
            }
        }
        if triangles.is_empty() {
            return Err(MeshError::NoTriangles);
        }
        Ok(TriMesh {
            vertices,
            triangles,
        })
    }
}

fn obj_err(line: usize, expected: &str, found: String) -> MeshError {
    MeshError::Parse {
        format: "OBJ",
        line,
        expected: expected.to_owned(),
        found,
    }
}

fn found(tok: Option<&str>) -> String {
    match tok {
        Some(t) => format!("`{t}`"),
        None => "end of line".to_owned(),
    }
}

/// Declared triangle count of a binary STL, if the data holds a header.
fn declared_count(bytes: &[u8]) -> Option<u32> {
    let raw = bytes.get(80..STL_HEADER)?;
    Some(u32::from_le_bytes([raw[0], raw[1], raw[2], raw[3]]))
}

fn binary_expected_len(count: u32) -> u64 {
    STL_HEADER as u64 + STL_RECORD as u64 * u64::from(count)
}

fn binary_size_matches(bytes: &[u8]) -> bool {
    declared_count(bytes).is_some_and(|n| binary_expected_len(n) == bytes.len() as u64)
}

/// The data as text if it is text: no NUL or other ASCII control bytes
/// except white space (binary STL floats almost never pass). Bytes of 0x80
/// and above are allowed, so solid names in a legacy 8-bit encoding do not
/// make an ASCII file look binary; they are decoded lossily.
fn stl_text(bytes: &[u8]) -> Option<std::borrow::Cow<'_, str>> {
    let binary_like = bytes
        .iter()
        .any(|&b| (b < 0x20 && !b.is_ascii_whitespace()) || b == 0x7f);
    (!binary_like).then(|| String::from_utf8_lossy(bytes))
}

/// Whether the first word is `solid` (case-insensitive).
fn starts_with_solid(text: &str) -> bool {
    text.split_whitespace()
        .next()
        .is_some_and(|w| w.eq_ignore_ascii_case("solid"))
}

/// Facet corners of a binary STL, three per facet, in file order.
fn parse_binary(bytes: &[u8]) -> Result<Vec<Point3<f64>>, MeshError> {
    let Some(count) = declared_count(bytes) else {
        return Err(MeshError::UnrecognizedStl { bytes: bytes.len() });
    };
    let expected = binary_expected_len(count);
    if expected != bytes.len() as u64 {
        return Err(MeshError::StlSizeMismatch {
            declared_triangles: count,
            expected_bytes: expected,
            actual_bytes: bytes.len() as u64,
        });
    }
    let body = bytes.get(STL_HEADER..).unwrap_or(&[]);
    let mut corners = Vec::with_capacity(3 * count as usize);
    for record in body.chunks_exact(STL_RECORD) {
        // Bytes 0..12 are the facet normal (ignored), 12..48 the corners,
        // 48..50 the attribute byte count (ignored).
        for k in 0..3 {
            let mut xyz = [0.0f64; 3];
            for (a, c) in xyz.iter_mut().enumerate() {
                let o = 12 + 12 * k + 4 * a;
                let v =
                    f32::from_le_bytes([record[o], record[o + 1], record[o + 2], record[o + 3]]);
                *c = f64::from(v);
            }
            if xyz.iter().any(|c| !c.is_finite()) {
                return Err(MeshError::NonFiniteVertex {
                    index: corners.len(),
                });
            }
            corners.push(Point3::new(xyz[0], xyz[1], xyz[2]));
        }
    }
    Ok(corners)
}

/// Whitespace tokens with their 1-based line numbers, streamed.
struct Lexer<'a> {
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    current: std::str::SplitWhitespace<'a>,
    line: usize,
}

impl<'a> Lexer<'a> {
    fn new(text: &'a str) -> Self {
        Lexer {
            lines: text.lines().enumerate(),
            current: "".split_whitespace(),
            line: 0,
        }
    }

    fn next(&mut self) -> Option<&'a str> {
        loop {
            if let Some(t) = self.current.next() {
                return Some(t);
            }
            let (i, l) = self.lines.next()?;
            self.line = i + 1;
            self.current = l.split_whitespace();
        }
    }

    /// Drops the rest of the current line (solid names).
    fn skip_line(&mut self) {
        self.current = "".split_whitespace();
    }

    fn error(&self, expected: &str, tok: Option<&str>) -> MeshError {
        MeshError::Parse {
            format: "ASCII STL",
            line: self.line.max(1),
            expected: expected.to_owned(),
            found: match tok {
                Some(t) => format!("`{t}`"),
                None => "end of input".to_owned(),
            },
        }
    }

    fn keyword(&mut self, word: &str) -> Result<(), MeshError> {
        match self.next() {
            Some(t) if t.eq_ignore_ascii_case(word) => Ok(()),
            other => Err(self.error(&format!("`{word}`"), other)),
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, MeshError> {
        let tok = self.next();
        tok.and_then(|t| t.parse::<f64>().ok())
            .ok_or_else(|| self.error(what, tok))
    }
}

/// Facet corners of an ASCII STL, three per triangle, in file order.
fn parse_ascii(text: &str) -> Result<Vec<Point3<f64>>, MeshError> {
    let mut lx = Lexer::new(text);
    let mut corners = Vec::new();
    let mut solids = 0usize;
    let mut polygon: Vec<Point3<f64>> = Vec::new();
    loop {
        match lx.next() {
            None if solids > 0 => break,
            Some(t) if t.eq_ignore_ascii_case("solid") => {
                lx.skip_line();
                solids += 1;
            }
            other => return Err(lx.error("`solid`", other)),
        }
        loop {
            match lx.next() {
                Some(t) if t.eq_ignore_ascii_case("endsolid") => {
                    lx.skip_line();
                    break;
                }
                Some(t) if t.eq_ignore_ascii_case("facet") => {}
                other => return Err(lx.error("`facet` or `endsolid`", other)),
            }
            lx.keyword("normal")?;
            for _ in 0..3 {
                // The normal is ignored, but it must be there; exporters
                // write non-finite normals for degenerate facets, so accept
                // any spelling of NaN or infinity too.
                let tok = lx.next();
                let ok = tok.is_some_and(|t| {
                    let lower = t.to_ascii_lowercase();
                    t.parse::<f64>().is_ok() || lower.contains("nan") || lower.contains("inf")
                });
                if !ok {
                    return Err(lx.error("a normal component (number)", tok));
                }
            }
            lx.keyword("outer")?;
            lx.keyword("loop")?;
            polygon.clear();
            loop {
                match lx.next() {
                    Some(t) if t.eq_ignore_ascii_case("vertex") => {
                        let x = lx.number("a vertex coordinate (number)")?;
                        let y = lx.number("a vertex coordinate (number)")?;
                        let z = lx.number("a vertex coordinate (number)")?;
                        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
                            return Err(MeshError::NonFiniteVertex {
                                index: corners.len() + polygon.len(),
                            });
                        }
                        polygon.push(Point3::new(x, y, z));
                    }
                    Some(t) if t.eq_ignore_ascii_case("endloop") && polygon.len() >= 3 => break,
                    Some(t) if t.eq_ignore_ascii_case("endloop") => {
                        return Err(lx.error("at least 3 `vertex` lines before `endloop`", Some(t)))
                    }
                    other => return Err(lx.error("`vertex` or `endloop`", other)),
                }
            }
            lx.keyword("endfacet")?;
            for k in 1..polygon.len() - 1 {
                corners.extend_from_slice(&[polygon[0], polygon[k], polygon[k + 1]]);
            }
        }
    }
    Ok(corners)
}
