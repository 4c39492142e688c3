//! A small, fast, fuzz-safe Wavefront OBJ reader and writer that keeps
//! polygons as they are. Every error names its 1-based line number.
//!
//! Read: `v x y z` (extra values such as `w` or vertex colours ignored), `f`
//! with corners `v`, `v/vt`, `v//vn`, `v/vt/vn`, negative (relative) indices,
//! comments (whole-line and trailing), CRLF, tabs, blank lines, `\` line
//! continuations and scientific notation. The records `vt vn vp o g s usemtl
//! mtllib l p` and unknown keywords are ignored.

use super::PolyMesh;
use crate::error::{Error, ObjError, ObjErrorKind};
use nalgebra::Vector3;
use std::fmt::Write;

/// Parses OBJ text into a [`PolyMesh`].
///
/// ```
/// let mesh = polyddg::read_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
/// assert_eq!((mesh.vertex_count(), mesh.face_count(), mesh.face_degree(0)), (4, 1, 4));
/// let err = polyddg::read_obj("v 0 0 0\nf 1 2 3\n").unwrap_err();
/// assert_eq!(err.to_string(), "line 2: face refers to vertex 2, but only 1 vertices are defined");
/// ```
pub fn read_obj(text: &str) -> Result<PolyMesh, Error> {
    let mut positions: Vec<Vector3<f64>> = Vec::new();
    let mut face_sizes: Vec<u32> = Vec::new();
    let mut face_vertices: Vec<u32> = Vec::new();
    let mut record = String::new();
    let mut record_line = 0usize;
    let mut lines = text.split('\n').enumerate().peekable();
    while let Some((index, raw)) = lines.next() {
        let mut line = raw.strip_suffix('\r').unwrap_or(raw);
        // A trailing backslash continues the record on the next physical line.
        let continued = line.trim_end().ends_with('\\') && lines.peek().is_some();
        if continued {
            line = line.trim_end().strip_suffix('\\').unwrap_or(line);
        }
        if record.is_empty() {
            record_line = index + 1;
        }
        if continued || !record.is_empty() {
            record.push_str(line);
            record.push(' ');
            if continued {
                continue;
            }
        }
        let logical: &str = if record.is_empty() { line } else { &record };
        let content = logical.split('#').next().unwrap_or("");
        let fail = |kind| Error::Obj(ObjError { line: record_line, kind });
        let mut tokens = content.split_ascii_whitespace();
        match tokens.next() {
            Some("v") => {
                let mut xyz = [0.0; 3];
                let mut n = 0;
                for token in tokens.by_ref().take(3) {
                    let value: f64 = token.parse().map_err(|_| fail(ObjErrorKind::BadNumber(token.to_string())))?;
                    if !value.is_finite() {
                        return Err(fail(ObjErrorKind::NonFiniteCoordinate(token.to_string())));
                    }
                    xyz[n] = value;
                    n += 1;
                }
                if n < 3 {
                    return Err(fail(ObjErrorKind::TooFewCoordinates(n)));
                }
                positions.push(Vector3::new(xyz[0], xyz[1], xyz[2]));
            }
            Some("f") => {
                let start = face_vertices.len();
                for token in tokens {
                    let v = parse_corner(token, positions.len()).map_err(fail)?;
                    if face_vertices[start..].contains(&v) {
                        face_vertices.truncate(start);
                        return Err(fail(ObjErrorKind::RepeatedVertex(v as usize + 1)));
                    }
                    face_vertices.push(v);
                }
                let size = face_vertices.len() - start;
                if size < 3 {
                    return Err(fail(ObjErrorKind::FaceTooSmall(size)));
                }
                face_sizes.push(size as u32);
            }
            _ => {}
        }
        record.clear();
    }
    Ok(PolyMesh::from_flat_vectors(positions, &face_sizes, face_vertices)?)
}

/// Resolves the vertex index of one face corner (`v`, `v/vt`, `v//vn`, `v/vt/vn`).
fn parse_corner(token: &str, defined: usize) -> Result<u32, ObjErrorKind> {
    let bad = || ObjErrorKind::BadCorner(token.to_string());
    let mut parts = token.split('/');
    let vertex = parts.next().ok_or_else(bad)?;
    let rest: Vec<&str> = parts.collect();
    if rest.len() > 2
        || rest.iter().any(|p| !p.is_empty() && p.parse::<i64>().is_err())
        || (rest.len() == 2 && rest[0].is_empty() && rest[1].is_empty())
    {
        return Err(bad());
    }
    let index: i64 = vertex.parse().map_err(|_| bad())?;
    let resolved = match index {
        0 => return Err(ObjErrorKind::ZeroIndex),
        i if i > 0 => i - 1,
        i => defined as i64 + i,
    };
    if resolved < 0 || resolved >= defined as i64 {
        return Err(ObjErrorKind::IndexOutOfRange { index, count: defined });
    }
    Ok(resolved as u32)
}

/// Writes a mesh as OBJ text (`v` and `f` records, 1-based indices, shortest
/// round-trip number formatting).
pub fn write_obj(mesh: &PolyMesh) -> String {
    let mut out = String::with_capacity(mesh.vertex_count() * 40 + mesh.corner_count() * 8);
    for p in mesh.positions() {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for face in mesh.faces() {
        out.push('f');
        for &v in face {
            let _ = write!(out, " {}", v + 1);
        }
        out.push('\n');
    }
    out
}
