//! Mesh files: PLY (Polygon File Format, binary little-endian and ASCII), OBJ (Wavefront),
//! STL (STereoLithography, binary), OFF (Object File Format) and the thesis B-Rep
//! ([`super::brep`]), chosen by the file's extension.
//!
//! # Writing
//! [`write_mesh`] runs [`crate::mesh::check()`] on exactly the mesh that the file will hold and
//! refuses a failing one with the report ([`WriteError::Check`]); [`write_mesh_unchecked`] is for
//! debugging tools that must be able to dump broken meshes. Coordinates are written exactly:
//! PLY binary as `double`, text formats in Rust's shortest round-trip form. STL stores `float`:
//! the mesh is rounded to f32 once, and it is that rounded mesh which is checked (rounding may
//! create intersections or degenerate faces; then the write is refused). `.ply` is written
//! binary little-endian; [`write_mesh_as`] with [`MeshFormat::PlyAscii`] gives ASCII.
//!
//! # Reading
//! [`read_mesh`] reads OBJ, OFF, PLY (ASCII, binary little- and big-endian), STL (binary) and
//! B-Rep into a [`TriMesh`]. Declared counts are checked against the file's size before
//! anything is allocated; coordinates must lie in [`EXACT_RANGE`] (a decimal that would round
//! to 0, such as `1e-400`, is refused as too small); indices must be in range;
//! faces must be triangles (polygons are refused, not triangulated). STL is a face soup: its
//! vertices are welded by exact coordinate equality, in order of first appearance. Attributes
//! that a `TriMesh` does not hold (normals, texture coordinates, colours, OBJ groups and
//! materials, PLY properties other than x, y, z and the face index list) are skipped.

use super::brep::{Brep, BrepError};
use super::error::{ReadError, ReadErrorKind};
use super::polygon_face::{MAX_FACE_VERTICES, push_face};
use crate::mesh::TriMesh;
use crate::mesh::check::{MeshCheckError, MeshReport, require_ok};
use crate::predicates::{EXACT_RANGE, Point3};
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// PLY, binary little-endian (`.ply`).
    Ply,
    /// PLY, ASCII.
    PlyAscii,
    Obj,
    /// STL, binary.
    Stl,
    Off,
    /// The thesis B-Rep format (SPEC.md §6).
    Brep,
}

impl MeshFormat {
    /// The format for a path's extension (case-insensitive): ply, obj, stl, off, brep.
    pub fn from_path(path: &Path) -> Option<MeshFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "ply" => MeshFormat::Ply,
            "obj" => MeshFormat::Obj,
            "stl" => MeshFormat::Stl,
            "off" => MeshFormat::Off,
            "brep" => MeshFormat::Brep,
            _ => return None,
        })
    }
}

/// Why a mesh was not written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("{path}: unknown mesh extension (use .ply, .obj, .stl, .off or .brep)")]
    UnknownExtension { path: String },
    #[error("{path}: {source}")]
    Check {
        path: String,
        #[source]
        source: MeshCheckError,
    },
    #[error("{path}: cannot write: {message}")]
    Io { path: String, message: String },
    #[error("{path}: {source}")]
    Brep {
        path: String,
        #[source]
        source: BrepError,
    },
    #[error("{path}: the mesh has {count} vertices, more than the format can index")]
    TooLarge { path: String, count: usize },
}

/// Checks `mesh` and writes it in the format of `path`'s extension; a mesh failing the check
/// is refused with its report and nothing is written.
pub fn write_mesh(path: impl AsRef<Path>, mesh: &TriMesh) -> Result<(), WriteError> {
    let path = path.as_ref();
    let format = format_of(path)?;
    write_mesh_as(path, mesh, format)
}

/// As [`write_mesh`] for a mesh its caller has already checked: `report` is
/// `mesh::check(mesh)` (the PSM checks its result before returning it, and checking a
/// million-face mesh twice costs seconds). A report that is not ok or not of this mesh's
/// size is not trusted: the mesh is checked again. A format that changes the coordinates
/// when storing them (STL: f32) is always checked again on what it stores.
pub fn write_checked_mesh(
    path: impl AsRef<Path>,
    mesh: &TriMesh,
    report: &MeshReport,
) -> Result<(), WriteError> {
    let path = path.as_ref();
    let format = format_of(path)?;
    let trusted = format != MeshFormat::Stl
        && report.is_ok()
        && report.vertex_count == mesh.vertices.len()
        && report.face_count == mesh.triangles.len();
    if !trusted {
        return write_mesh_as(path, mesh, format);
    }
    write_file(path, mesh, format)
}

/// As [`write_mesh`] with an explicit format.
pub fn write_mesh_as(path: &Path, mesh: &TriMesh, format: MeshFormat) -> Result<(), WriteError> {
    let stored = stored_mesh(mesh, format);
    let shown = path.display().to_string();
    require_ok(&stored).map_err(|source| WriteError::Check {
        path: shown.clone(),
        source,
    })?;
    write_file(path, &stored, format)
}

/// Writes without checking (for debugging tools that must dump broken meshes).
pub fn write_mesh_unchecked(path: impl AsRef<Path>, mesh: &TriMesh) -> Result<(), WriteError> {
    let path = path.as_ref();
    let format = format_of(path)?;
    write_file(path, &stored_mesh(mesh, format), format)
}

fn format_of(path: &Path) -> Result<MeshFormat, WriteError> {
    MeshFormat::from_path(path).ok_or_else(|| WriteError::UnknownExtension {
        path: path.display().to_string(),
    })
}

/// The mesh as the format will store it (STL: coordinates rounded to f32).
fn stored_mesh(mesh: &TriMesh, format: MeshFormat) -> std::borrow::Cow<'_, TriMesh> {
    if format == MeshFormat::Stl {
        let mut m = mesh.clone();
        for p in &mut m.vertices {
            *p = Point3::new(p.x as f32 as f64, p.y as f32 as f64, p.z as f32 as f64);
        }
        std::borrow::Cow::Owned(m)
    } else {
        std::borrow::Cow::Borrowed(mesh)
    }
}

fn write_file(path: &Path, mesh: &TriMesh, format: MeshFormat) -> Result<(), WriteError> {
    let shown = path.display().to_string();
    let io_err = |e: io::Error| WriteError::Io {
        path: shown.clone(),
        message: e.to_string(),
    };
    if format == MeshFormat::Brep {
        let b = Brep::from_mesh(mesh).map_err(|source| WriteError::Brep {
            path: shown.clone(),
            source,
        })?;
        let f = fs::File::create(path).map_err(io_err)?;
        let mut w = BufWriter::new(f);
        super::brep::write_brep(&mut w, &b).map_err(io_err)?;
        return w.flush().map_err(io_err);
    }
    if mesh.vertices.len() > u32::MAX as usize {
        return Err(WriteError::TooLarge {
            path: shown,
            count: mesh.vertices.len(),
        });
    }
    let f = fs::File::create(path).map_err(io_err)?;
    let mut w = BufWriter::new(f);
    write_to(&mut w, mesh, format).map_err(io_err)?;
    w.flush().map_err(io_err)
}

/// Writes `mesh` to `w` in `format` (no check; STL rounds to f32 here). B-Rep goes through
/// [`super::brep`] and is refused here.
pub fn write_to<W: Write>(w: &mut W, mesh: &TriMesh, format: MeshFormat) -> io::Result<()> {
    match format {
        MeshFormat::Ply => write_ply(w, mesh, false),
        MeshFormat::PlyAscii => write_ply(w, mesh, true),
        MeshFormat::Obj => write_obj(w, mesh),
        MeshFormat::Stl => write_stl(w, mesh),
        MeshFormat::Off => write_off(w, mesh),
        MeshFormat::Brep => {
            let b = Brep::from_mesh(mesh)
                .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e.to_string()))?;
            super::brep::write_brep(w, &b)
        }
    }
}

fn write_ply<W: Write>(w: &mut W, m: &TriMesh, ascii: bool) -> io::Result<()> {
    let idx = if m.vertices.len() <= i32::MAX as usize {
        "int"
    } else {
        "uint"
    };
    writeln!(w, "ply")?;
    writeln!(
        w,
        "format {} 1.0",
        if ascii {
            "ascii"
        } else {
            "binary_little_endian"
        }
    )?;
    writeln!(w, "comment written by delone")?;
    writeln!(w, "element vertex {}", m.vertices.len())?;
    for c in ["x", "y", "z"] {
        writeln!(w, "property double {c}")?;
    }
    writeln!(w, "element face {}", m.triangles.len())?;
    writeln!(w, "property list uchar {idx} vertex_indices")?;
    writeln!(w, "end_header")?;
    if ascii {
        for p in &m.vertices {
            writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
        }
        for t in &m.triangles {
            writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?;
        }
    } else {
        for p in &m.vertices {
            for c in [p.x, p.y, p.z] {
                w.write_all(&c.to_le_bytes())?;
            }
        }
        for t in &m.triangles {
            w.write_all(&[3u8])?;
            for &i in t {
                w.write_all(&i.to_le_bytes())?;
            }
        }
    }
    Ok(())
}

fn write_obj<W: Write>(w: &mut W, m: &TriMesh) -> io::Result<()> {
    writeln!(w, "# written by delone")?;
    for p in &m.vertices {
        writeln!(w, "v {:?} {:?} {:?}", p.x, p.y, p.z)?;
    }
    for t in &m.triangles {
        writeln!(w, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    Ok(())
}

fn write_off<W: Write>(w: &mut W, m: &TriMesh) -> io::Result<()> {
    writeln!(w, "OFF")?;
    writeln!(w, "{} {} 0", m.vertices.len(), m.triangles.len())?;
    for p in &m.vertices {
        writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
    }
    for t in &m.triangles {
        writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?;
    }
    Ok(())
}

fn write_stl<W: Write>(w: &mut W, m: &TriMesh) -> io::Result<()> {
    let mut header = [b' '; 80];
    let tag = b"binary STL written by delone";
    header[..tag.len()].copy_from_slice(tag);
    w.write_all(&header)?;
    let n = u32::try_from(m.triangles.len())
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many faces for STL"))?;
    w.write_all(&n.to_le_bytes())?;
    for f in 0..m.triangles.len() {
        let Some(pts) = m.face_points(f) else {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("face {f} has a vertex index out of range"),
            ));
        };
        let pts = pts.map(|p| [p.x as f32, p.y as f32, p.z as f32]);
        let u = [0, 1, 2].map(|k| (pts[1][k] - pts[0][k]) as f64);
        let v = [0, 1, 2].map(|k| (pts[2][k] - pts[0][k]) as f64);
        let n = crate::mesh::cross(u, v);
        let len = crate::mesh::norm(n);
        let n = if len > 0.0 {
            n.map(|c| c / len)
        } else {
            [0.0; 3]
        };
        for c in n {
            w.write_all(&(c as f32).to_le_bytes())?;
        }
        for p in pts {
            for c in p {
                w.write_all(&c.to_le_bytes())?;
            }
        }
        w.write_all(&[0u8, 0u8])?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Readers

/// Reads a mesh file chosen by extension (obj, off, ply, stl, brep).
pub fn read_mesh(path: impl AsRef<Path>) -> Result<TriMesh, ReadError> {
    let path = path.as_ref();
    let with_file = |e: ReadError| e.in_file(path);
    let format = MeshFormat::from_path(path).ok_or_else(|| {
        ReadError::new(ReadErrorKind::Unsupported(
            "unknown mesh extension (use .obj, .off, .ply, .stl or .brep)".into(),
        ))
        .in_file(path)
    })?;
    let bytes = fs::read(path)
        .map_err(|e| ReadError::new(ReadErrorKind::Io(e.to_string())).in_file(path))?;
    match format {
        MeshFormat::Ply | MeshFormat::PlyAscii => parse_ply(&bytes),
        MeshFormat::Stl => parse_stl(&bytes),
        MeshFormat::Obj => parse_obj(text(&bytes)?),
        MeshFormat::Off => parse_off(text(&bytes)?),
        MeshFormat::Brep => super::brep::parse_brep(text(&bytes)?).map(|b| b.to_mesh()),
    }
    .map_err(with_file)
}

fn text(bytes: &[u8]) -> Result<&str, ReadError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        ReadError::new(ReadErrorKind::Syntax("not UTF-8 text".into())).at_line(line)
    })
}

fn err(kind: ReadErrorKind, line: usize) -> ReadError {
    ReadError::new(kind).at_line(line)
}

/// Parses a coordinate and checks it against [`EXACT_RANGE`].
pub(crate) fn coordinate(tok: &str, line: usize) -> Result<f64, ReadError> {
    // Not a number, or a non-zero decimal that would be read as 0: refused by name.
    let v = super::read::parse_f64(tok).map_err(|k| err(k, line))?;
    check_coordinate(v).map_err(|k| err(k, line))?;
    Ok(v)
}

fn check_coordinate(v: f64) -> Result<(), ReadErrorKind> {
    if !v.is_finite() {
        return Err(ReadErrorKind::NonFinite { value: v });
    }
    if !EXACT_RANGE.contains(v) {
        return Err(ReadErrorKind::OutOfRange { value: v });
    }
    Ok(())
}

fn count(tok: &str, line: usize) -> Result<u64, ReadError> {
    tok.parse::<u64>().map_err(|_| {
        err(
            ReadErrorKind::BadNumber {
                token: tok.to_string(),
            },
            line,
        )
    })
}

/// Refuses `n` items of at least `min_bytes` each when the input has only `available` bytes.
fn check_count(what: &str, n: u64, min_bytes: u64, available: u64) -> Result<(), ReadErrorKind> {
    let limit = (available / min_bytes.max(1)).min(u32::MAX as u64);
    if n > limit {
        return Err(ReadErrorKind::CountTooLarge {
            what: what.to_string(),
            count: n,
            limit,
        });
    }
    Ok(())
}

fn index_error(face: usize, index: i64, n: usize) -> ReadErrorKind {
    ReadErrorKind::Syntax(format!(
        "face {face}: vertex index {index} out of range (the file has {n} vertices)"
    ))
}

/// Parses Wavefront OBJ text: `v x y z [w]` (w must be 1) and `f` lines of three or more
/// vertices (`i`, `i/t`, `i//n`, `i/t/n`; negative indices count back from the last vertex;
/// polygons are cut into triangles by [`super::polygon_face`]).
pub fn parse_obj(s: &str) -> Result<TriMesh, ReadError> {
    let mut m = TriMesh::default();
    // Faces as (line, start, length) into `pending_idx` (1-based, relative ones resolved).
    let mut pending: Vec<(usize, usize, usize)> = Vec::new();
    let mut pending_idx: Vec<i64> = Vec::new();
    for (ln, raw) in s.lines().enumerate() {
        let line = ln + 1;
        let body = raw.split('#').next().unwrap_or("");
        let mut toks = body.split_whitespace();
        let Some(kw) = toks.next() else { continue };
        match kw {
            "v" => {
                let t: Vec<&str> = toks.collect();
                if t.len() < 3 || t.len() > 4 {
                    return Err(err(
                        ReadErrorKind::Syntax(format!(
                            "a vertex needs 3 coordinates (and an optional w), found {}",
                            t.len()
                        )),
                        line,
                    ));
                }
                if t.len() == 4 && coordinate(t[3], line)? != 1.0 {
                    return Err(err(
                        ReadErrorKind::Unsupported("rational vertex (w ≠ 1)".into()),
                        line,
                    ));
                }
                m.vertices.push(Point3::new(
                    coordinate(t[0], line)?,
                    coordinate(t[1], line)?,
                    coordinate(t[2], line)?,
                ));
            }
            "f" => {
                let t: Vec<&str> = toks.collect();
                let start = pending_idx.len();
                for tok in &t {
                    let first = tok.split('/').next().unwrap_or("");
                    let mut i = first.parse::<i64>().map_err(|_| {
                        err(
                            ReadErrorKind::BadNumber {
                                token: tok.to_string(),
                            },
                            line,
                        )
                    })?;
                    if i < 0 {
                        // Relative to the vertices read so far; checked here, where the
                        // message can give the index as written.
                        let so_far = m.vertices.len();
                        if i < -(so_far as i64) {
                            return Err(err(
                                ReadErrorKind::Syntax(format!(
                                    "face {}: relative vertex index {i} reaches before the \
                                     first vertex ({so_far} vertices read so far)",
                                    pending.len(),
                                )),
                                line,
                            ));
                        }
                        i += so_far as i64 + 1;
                    }
                    pending_idx.push(i);
                }
                pending.push((line, start, t.len()));
            }
            "vt" | "vn" | "vp" | "g" | "o" | "s" | "usemtl" | "mtllib" => {}
            other => {
                return Err(err(
                    ReadErrorKind::Unsupported(format!("OBJ statement {other:?}")),
                    line,
                ));
            }
        }
    }
    let n = m.vertices.len();
    m.triangles.reserve(pending.len());
    let mut face = Vec::new();
    for (f, (line, start, len)) in pending.into_iter().enumerate() {
        face.clear();
        for &i in &pending_idx[start..start + len] {
            if i < 1 || i > n as i64 {
                return Err(err(index_error(f, i, n), line));
            }
            face.push((i - 1) as u32);
        }
        push_face(&mut m, f, &face).map_err(|k| err(k, line))?;
    }
    Ok(m)
}

/// Parses OFF text: optional `#` comments and blank lines, the `OFF` keyword (its counts may
/// follow on the same line), `V F E`, V vertex lines (extra values such as colours skipped), F
/// face lines `n i_1 … i_n` (extra values such as colours skipped; n ≥ 4 is cut into triangles
/// by [`super::polygon_face`]).
pub fn parse_off(s: &str) -> Result<TriMesh, ReadError> {
    let mut lines = s
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let (hl, header) = lines.next().ok_or_else(|| {
        ReadError::new(ReadErrorKind::UnexpectedEof {
            expected: "OFF".into(),
        })
    })?;
    let mut htoks = header.split_whitespace();
    if htoks.next() != Some("OFF") {
        return Err(err(
            ReadErrorKind::Syntax(format!("expected OFF, found {header:?}")),
            hl,
        ));
    }
    let rest: Vec<&str> = htoks.collect();
    let (cl, counts): (usize, Vec<&str>) = if rest.is_empty() {
        let (l, c) = lines.next().ok_or_else(|| {
            ReadError::new(ReadErrorKind::UnexpectedEof {
                expected: "vertex, face and edge counts".into(),
            })
        })?;
        (l, c.split_whitespace().collect())
    } else {
        (hl, rest)
    };
    if counts.len() < 2 || counts.len() > 3 {
        return Err(err(
            ReadErrorKind::Syntax("expected `vertices faces [edges]`".into()),
            cl,
        ));
    }
    let nv = count(counts[0], cl)?;
    let nf = count(counts[1], cl)?;
    let avail = s.len() as u64;
    check_count("vertices", nv, 6, avail).map_err(|k| err(k, cl))?;
    check_count("faces", nf, 8, avail).map_err(|k| err(k, cl))?;
    let mut m = TriMesh {
        vertices: Vec::with_capacity(nv as usize),
        triangles: Vec::with_capacity(nf as usize),
    };
    let mut face = Vec::new();
    for k in 0..nv {
        let (l, text) = lines.next().ok_or_else(|| {
            ReadError::new(ReadErrorKind::CountMismatch {
                what: "vertices".into(),
                declared: nv,
                found: k,
            })
        })?;
        let t: Vec<&str> = text.split_whitespace().collect();
        if t.len() < 3 {
            return Err(err(
                ReadErrorKind::Syntax("a vertex needs 3 coordinates".into()),
                l,
            ));
        }
        m.vertices.push(Point3::new(
            coordinate(t[0], l)?,
            coordinate(t[1], l)?,
            coordinate(t[2], l)?,
        ));
    }
    for k in 0..nf {
        let (l, text) = lines.next().ok_or_else(|| {
            ReadError::new(ReadErrorKind::CountMismatch {
                what: "faces".into(),
                declared: nf,
                found: k,
            })
        })?;
        let t: Vec<&str> = text.split_whitespace().collect();
        let arity = count(t.first().copied().unwrap_or(""), l)?;
        if arity > MAX_FACE_VERTICES as u64 {
            return Err(err(
                ReadErrorKind::Unsupported(format!(
                    "face {k} with {arity} vertices (at most {MAX_FACE_VERTICES} are read)"
                )),
                l,
            ));
        }
        if (t.len() as u64) < arity + 1 {
            return Err(err(
                ReadErrorKind::Syntax(format!(
                    "a face of {arity} vertices needs {arity} indices, found {}",
                    t.len().saturating_sub(1)
                )),
                l,
            ));
        }
        face.clear();
        for tok in &t[1..=arity as usize] {
            let i = count(tok, l)?;
            if i >= nv {
                return Err(err(index_error(k as usize, i as i64, nv as usize), l));
            }
            face.push(i as u32);
        }
        push_face(&mut m, k as usize, &face).map_err(|e| err(e, l))?;
    }
    if let Some((l, _)) = lines.next() {
        return Err(err(
            ReadErrorKind::Syntax("unexpected data after the last face".into()),
            l,
        ));
    }
    Ok(m)
}

/// Parses an STL file, binary or ASCII.
///
/// Binary: 80-byte header, `u32` facet count, 50 bytes per facet (normal, three vertices as
/// f32, attribute); the file size must match the count. A file whose size does not match and
/// that starts with `solid` (after blanks) is read as ASCII STL ([`parse_stl_ascii`]); a binary
/// file whose header happens to start with `solid` is still binary when its size matches.
/// Vertices are welded by exact equality in order of first appearance; the facet normals are
/// not used (the orientation is the vertex order's).
pub fn parse_stl(b: &[u8]) -> Result<TriMesh, ReadError> {
    let ascii = || {
        let start = b
            .iter()
            .position(|c| !c.is_ascii_whitespace())
            .unwrap_or(b.len());
        b[start..].starts_with(b"solid")
    };
    if b.len() < 84 {
        if ascii() {
            return parse_stl_ascii(text(b)?);
        }
        return Err(ReadError::new(ReadErrorKind::UnexpectedEof {
            expected: "the 84-byte binary STL header".into(),
        }));
    }
    let n = u32::from_le_bytes([b[80], b[81], b[82], b[83]]) as u64;
    let expected = 84 + 50 * n;
    if expected != b.len() as u64 {
        if ascii() {
            return parse_stl_ascii(text(b)?);
        }
        return Err(ReadError::new(ReadErrorKind::CountMismatch {
            what: "bytes for the declared facets".into(),
            declared: expected,
            found: b.len() as u64,
        }));
    }
    let mut m = TriMesh {
        vertices: Vec::with_capacity(3 * n as usize),
        triangles: Vec::with_capacity(n as usize),
    };
    for f in 0..n as usize {
        let rec = &b[84 + 50 * f..84 + 50 * (f + 1)];
        let mut t = [0u32; 3];
        for (k, tk) in t.iter_mut().enumerate() {
            let mut c = [0f64; 3];
            for (j, cj) in c.iter_mut().enumerate() {
                let o = 12 + 12 * k + 4 * j;
                let v = f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]) as f64;
                check_coordinate(v).map_err(ReadError::new)?;
                *cj = v;
            }
            *tk = m.vertices.len() as u32;
            m.vertices.push(Point3::new(c[0], c[1], c[2]));
        }
        m.triangles.push(t);
    }
    m.weld_exact();
    Ok(m)
}

/// Parses ASCII STL: one or more `solid [name] … endsolid [name]` blocks of facets
/// `facet normal nx ny nz / outer loop / vertex x y z` × 3 `/ endloop / endfacet` (keywords in
/// any case, tokens separated by any blanks and line breaks). Coordinates are read as f64 from
/// their decimal text (not rounded to f32 as in binary STL). Vertices are welded by exact
/// equality in order of first appearance; the normals are read (they must be numbers) but not
/// used. A facet loop of other than three vertices is refused.
pub fn parse_stl_ascii(s: &str) -> Result<TriMesh, ReadError> {
    let mut toks = StlTokens {
        it: Box::new(
            s.lines()
                .enumerate()
                .flat_map(|(i, l)| l.split_whitespace().map(move |t| (i + 1, t))),
        ),
        line: 1,
    };
    let mut m = TriMesh::default();
    let mut tok = toks.next("solid")?;
    loop {
        // `solid [name]`: the name runs to the end of its line.
        toks.keyword(tok, "solid")?;
        let name_line = tok.0;
        tok = toks.next("facet or endsolid")?;
        while tok.0 == name_line && !is(tok, "facet") && !is(tok, "endsolid") {
            tok = toks.next("facet or endsolid")?;
        }
        while !is(tok, "endsolid") {
            toks.keyword(tok, "facet")?;
            let t = toks.next("normal")?;
            toks.keyword(t, "normal")?;
            for _ in 0..3 {
                let (l, t) = toks.next("a normal coordinate")?;
                match t.parse::<f64>() {
                    Ok(v) if v.is_finite() => {}
                    Ok(v) => return Err(err(ReadErrorKind::NonFinite { value: v }, l)),
                    Err(_) => {
                        let token = t.to_string();
                        return Err(err(ReadErrorKind::BadNumber { token }, l));
                    }
                }
            }
            for want in ["outer", "loop"] {
                let t = toks.next(want)?;
                toks.keyword(t, want)?;
            }
            let facet = m.triangles.len();
            let mut tri = [0u32; 3];
            let mut k = 0;
            loop {
                let t = toks.next("vertex or endloop")?;
                let unsupported = |k: String| {
                    err(
                        ReadErrorKind::Unsupported(format!(
                            "facet {facet} with {k} vertices (STL facets are triangles)"
                        )),
                        t.0,
                    )
                };
                if k == 3 {
                    if is(t, "vertex") {
                        return Err(unsupported("more than 3".into()));
                    }
                    toks.keyword(t, "endloop")?;
                    break;
                }
                if is(t, "endloop") {
                    return Err(unsupported(k.to_string()));
                }
                toks.keyword(t, "vertex")?;
                let mut c = [0f64; 3];
                for cj in &mut c {
                    let (l, t) = toks.next("a vertex coordinate")?;
                    *cj = coordinate(t, l)?;
                }
                tri[k] = m.vertices.len() as u32;
                m.vertices.push(Point3::new(c[0], c[1], c[2]));
                k += 1;
            }
            m.triangles.push(tri);
            let t = toks.next("endfacet")?;
            toks.keyword(t, "endfacet")?;
            tok = toks.next("facet or endsolid")?;
        }
        // `endsolid [name]`: the name runs to the end of its line; then another solid, or the
        // end of the file.
        let end_line = tok.0;
        loop {
            match toks.it.next() {
                None => {
                    m.weld_exact();
                    return Ok(m);
                }
                Some((l, _)) if l == end_line => continue,
                Some(t) => {
                    toks.line = t.0;
                    tok = t;
                    break;
                }
            }
        }
    }
}

/// Whether the token is the keyword `want` (any case).
fn is(tok: (usize, &str), want: &str) -> bool {
    tok.1.eq_ignore_ascii_case(want)
}

/// The tokens of an ASCII STL file with their lines.
struct StlTokens<'a> {
    it: Box<dyn Iterator<Item = (usize, &'a str)> + 'a>,
    /// The line of the last token (for the end-of-file error).
    line: usize,
}

impl<'a> StlTokens<'a> {
    fn next(&mut self, expected: &str) -> Result<(usize, &'a str), ReadError> {
        match self.it.next() {
            Some(t) => {
                self.line = t.0;
                Ok(t)
            }
            None => Err(err(
                ReadErrorKind::UnexpectedEof {
                    expected: expected.into(),
                },
                self.line,
            )),
        }
    }

    fn keyword(&self, tok: (usize, &str), want: &str) -> Result<(), ReadError> {
        if is(tok, want) {
            Ok(())
        } else {
            Err(err(
                ReadErrorKind::Syntax(format!("expected {want:?}, found {:?}", tok.1)),
                tok.0,
            ))
        }
    }
}

/// Scalar types of PLY properties.
#[derive(Clone, Copy, Debug, PartialEq)]
enum PlyType {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl PlyType {
    fn parse(s: &str) -> Option<PlyType> {
        Some(match s {
            "char" | "int8" => PlyType::I8,
            "uchar" | "uint8" => PlyType::U8,
            "short" | "int16" => PlyType::I16,
            "ushort" | "uint16" => PlyType::U16,
            "int" | "int32" => PlyType::I32,
            "uint" | "uint32" => PlyType::U32,
            "float" | "float32" => PlyType::F32,
            "double" | "float64" => PlyType::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            PlyType::I8 | PlyType::U8 => 1,
            PlyType::I16 | PlyType::U16 => 2,
            PlyType::I32 | PlyType::U32 | PlyType::F32 => 4,
            PlyType::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
enum PlyProp {
    Scalar(PlyType, String),
    List(PlyType, PlyType, String),
}

#[derive(Clone, Debug)]
struct PlyElement {
    name: String,
    count: u64,
    props: Vec<PlyProp>,
}

#[derive(Clone, Copy, PartialEq)]
enum PlyEncoding {
    Ascii,
    Le,
    Be,
}

/// A cursor over the body of a PLY file: ASCII tokens (with line numbers) or binary values.
struct PlyBody<'a> {
    b: &'a [u8],
    pos: usize,
    enc: PlyEncoding,
    line: usize,
}

impl PlyBody<'_> {
    fn value(&mut self, t: PlyType) -> Result<f64, ReadError> {
        match self.enc {
            PlyEncoding::Ascii => {
                while self.pos < self.b.len() && self.b[self.pos].is_ascii_whitespace() {
                    if self.b[self.pos] == b'\n' {
                        self.line += 1;
                    }
                    self.pos += 1;
                }
                let start = self.pos;
                while self.pos < self.b.len() && !self.b[self.pos].is_ascii_whitespace() {
                    self.pos += 1;
                }
                if start == self.pos {
                    return Err(err(
                        ReadErrorKind::UnexpectedEof {
                            expected: "more PLY data".into(),
                        },
                        self.line,
                    ));
                }
                let tok = String::from_utf8_lossy(&self.b[start..self.pos]).into_owned();
                // An integer must fit its declared type (a `uchar` of -1 or 256 is refused).
                let range = match t {
                    PlyType::I8 => Some((i8::MIN as i64, i8::MAX as i64)),
                    PlyType::U8 => Some((0, u8::MAX as i64)),
                    PlyType::I16 => Some((i16::MIN as i64, i16::MAX as i64)),
                    PlyType::U16 => Some((0, u16::MAX as i64)),
                    PlyType::I32 => Some((i32::MIN as i64, i32::MAX as i64)),
                    PlyType::U32 => Some((0, u32::MAX as i64)),
                    PlyType::F32 | PlyType::F64 => None,
                };
                let v = match range {
                    // Not a number, or a non-zero decimal that would be read as 0 (in any
                    // property): refused by name.
                    None => return super::read::parse_f64(&tok).map_err(|k| err(k, self.line)),
                    Some((lo, hi)) => match tok.parse::<i64>() {
                        Ok(i) if !(lo..=hi).contains(&i) => {
                            return Err(err(
                                ReadErrorKind::Syntax(format!(
                                    "{i} is out of range for its type ({lo} to {hi})"
                                )),
                                self.line,
                            ));
                        }
                        Ok(i) => Some(i as f64),
                        Err(_) => None,
                    },
                };
                v.ok_or_else(|| err(ReadErrorKind::BadNumber { token: tok }, self.line))
            }
            enc => {
                let n = t.size();
                if self.pos + n > self.b.len() {
                    return Err(ReadError::new(ReadErrorKind::UnexpectedEof {
                        expected: format!("more PLY data at byte {}", self.pos),
                    }));
                }
                let mut raw = [0u8; 8];
                raw[..n].copy_from_slice(&self.b[self.pos..self.pos + n]);
                if enc == PlyEncoding::Be {
                    raw[..n].reverse();
                }
                self.pos += n;
                let v = match t {
                    PlyType::I8 => raw[0] as i8 as f64,
                    PlyType::U8 => raw[0] as f64,
                    PlyType::I16 => i16::from_le_bytes([raw[0], raw[1]]) as f64,
                    PlyType::U16 => u16::from_le_bytes([raw[0], raw[1]]) as f64,
                    PlyType::I32 => i32::from_le_bytes([raw[0], raw[1], raw[2], raw[3]]) as f64,
                    PlyType::U32 => u32::from_le_bytes([raw[0], raw[1], raw[2], raw[3]]) as f64,
                    PlyType::F32 => f32::from_le_bytes([raw[0], raw[1], raw[2], raw[3]]) as f64,
                    PlyType::F64 => f64::from_le_bytes(raw),
                };
                Ok(v)
            }
        }
    }

    fn here(&self, e: ReadErrorKind) -> ReadError {
        match self.enc {
            PlyEncoding::Ascii => err(e, self.line),
            _ => ReadError::new(e),
        }
    }
}

/// Parses a PLY file (ASCII, binary little- or big-endian) with a `vertex` element holding
/// `x y z` and a `face` element holding a `vertex_indices` (or `vertex_index`) list of 3 or more
/// (polygons are cut into triangles by [`super::polygon_face`]).
pub fn parse_ply(b: &[u8]) -> Result<TriMesh, ReadError> {
    let mut pos = 0usize;
    let mut line = 0usize;
    let mut next_line = |pos: &mut usize| -> Option<(usize, String)> {
        if *pos >= b.len() {
            return None;
        }
        let end = b[*pos..]
            .iter()
            .position(|&c| c == b'\n')
            .map_or(b.len(), |k| *pos + k);
        let s = String::from_utf8_lossy(&b[*pos..end])
            .trim_end_matches('\r')
            .to_string();
        *pos = (end + 1).min(b.len());
        line += 1;
        Some((line, s))
    };
    let eof = |what: &str| {
        ReadError::new(ReadErrorKind::UnexpectedEof {
            expected: what.into(),
        })
    };
    let (l, magic) = next_line(&mut pos).ok_or_else(|| eof("ply"))?;
    if magic.trim() != "ply" {
        return Err(err(ReadErrorKind::Syntax("not a PLY file".into()), l));
    }
    let mut enc = None;
    let mut elements: Vec<PlyElement> = Vec::new();
    let body_line;
    loop {
        let (l, s) = next_line(&mut pos).ok_or_else(|| eof("end_header"))?;
        let t: Vec<&str> = s.split_whitespace().collect();
        match t.first().copied() {
            Some("format") => {
                enc = Some(match (t.get(1).copied(), t.get(2).copied()) {
                    (Some("ascii"), Some("1.0")) => PlyEncoding::Ascii,
                    (Some("binary_little_endian"), Some("1.0")) => PlyEncoding::Le,
                    (Some("binary_big_endian"), Some("1.0")) => PlyEncoding::Be,
                    _ => {
                        return Err(err(
                            ReadErrorKind::Unsupported(format!("PLY format line {s:?}")),
                            l,
                        ));
                    }
                })
            }
            Some("comment") | Some("obj_info") | None => {}
            Some("element") => {
                if t.len() != 3 {
                    return Err(err(
                        ReadErrorKind::Syntax("expected `element name count`".into()),
                        l,
                    ));
                }
                elements.push(PlyElement {
                    name: t[1].to_string(),
                    count: count(t[2], l)?,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let el = elements.last_mut().ok_or_else(|| {
                    err(
                        ReadErrorKind::Syntax("property before any element".into()),
                        l,
                    )
                })?;
                let ty = |s: &str| {
                    PlyType::parse(s).ok_or_else(|| {
                        err(ReadErrorKind::Syntax(format!("unknown PLY type {s:?}")), l)
                    })
                };
                let p = match t.as_slice() {
                    ["property", "list", ct, it, name] => {
                        PlyProp::List(ty(ct)?, ty(it)?, name.to_string())
                    }
                    ["property", st, name] => PlyProp::Scalar(ty(st)?, name.to_string()),
                    _ => {
                        return Err(err(
                            ReadErrorKind::Syntax(format!("bad property line {s:?}")),
                            l,
                        ));
                    }
                };
                let name = |p: &PlyProp| match p {
                    PlyProp::Scalar(_, n) | PlyProp::List(_, _, n) => n.clone(),
                };
                if el.props.iter().any(|q| name(q) == name(&p)) {
                    // Which of the two would be the vertex's x? Neither guess is safe.
                    return Err(err(
                        ReadErrorKind::Syntax(format!(
                            "element {:?} declares property {:?} twice",
                            el.name,
                            name(&p)
                        )),
                        l,
                    ));
                }
                el.props.push(p);
            }
            Some("end_header") => {
                body_line = l + 1;
                break;
            }
            Some(other) => {
                return Err(err(
                    ReadErrorKind::Syntax(format!("unknown PLY header keyword {other:?}")),
                    l,
                ));
            }
        }
    }
    let enc = enc.ok_or_else(|| ReadError::new(ReadErrorKind::Syntax("no format line".into())))?;
    let avail = (b.len() - pos) as u64;
    for el in &elements {
        // Every element instance takes at least one byte per scalar (binary) or two (ASCII).
        let min = el.props.len().max(1) as u64;
        check_count(&el.name, el.count, min, avail).map_err(ReadError::new)?;
    }
    let mut body = PlyBody {
        b,
        pos,
        enc,
        line: body_line,
    };
    let mut m = TriMesh::default();
    let mut have_vertices = false;
    let mut have_faces = false;
    // Faces of more than three vertices: (triangles read before it, face index, line, indices).
    let mut polygons: Vec<(usize, usize, Option<usize>, Vec<u32>)> = Vec::new();
    for el in &elements {
        match el.name.as_str() {
            "vertex" => {
                let find = |c: &str| {
                    el.props
                        .iter()
                        .position(|p| matches!(p, PlyProp::Scalar(_, n) if n == c))
                };
                let (Some(ix), Some(iy), Some(iz)) = (find("x"), find("y"), find("z")) else {
                    return Err(ReadError::new(ReadErrorKind::Syntax(
                        "the vertex element lacks x, y or z".into(),
                    )));
                };
                m.vertices.reserve(el.count as usize);
                for _ in 0..el.count {
                    let mut c = [0.0; 3];
                    for (k, p) in el.props.iter().enumerate() {
                        let v = read_prop(&mut body, p)?;
                        for (slot, idx) in [ix, iy, iz].into_iter().enumerate() {
                            if k == idx {
                                check_coordinate(v).map_err(|e| body.here(e))?;
                                c[slot] = v;
                            }
                        }
                    }
                    m.vertices.push(Point3::new(c[0], c[1], c[2]));
                }
                have_vertices = true;
            }
            "face" => {
                let Some(il) = el.props.iter().position(|p| {
                    matches!(p, PlyProp::List(_, _, n) if n == "vertex_indices" || n == "vertex_index")
                }) else {
                    return Err(ReadError::new(ReadErrorKind::Syntax(
                        "the face element lacks a vertex_indices list".into(),
                    )));
                };
                m.triangles.reserve(el.count as usize);
                for f in 0..el.count as usize {
                    for (k, p) in el.props.iter().enumerate() {
                        if k != il {
                            read_prop(&mut body, p)?;
                            continue;
                        }
                        let PlyProp::List(ct, it, _) = p else {
                            continue;
                        };
                        let n = body.value(*ct)?;
                        if !(n >= 0.0 && n <= MAX_FACE_VERTICES as f64 && n.fract() == 0.0) {
                            return Err(body.here(ReadErrorKind::Unsupported(format!(
                                "face {f} with {n} vertices (at most {MAX_FACE_VERTICES} are read)"
                            ))));
                        }
                        let at = body.here(ReadErrorKind::Syntax(String::new()));
                        let mut face = Vec::with_capacity(n as usize);
                        for _ in 0..n as usize {
                            let i = body.value(*it)?;
                            if !(i >= 0.0 && i < u32::MAX as f64 && i.fract() == 0.0) {
                                return Err(body.here(ReadErrorKind::Syntax(format!(
                                    "face {f}: vertex index {i} is not a valid index"
                                ))));
                            }
                            face.push(i as u32);
                        }
                        if let [a, b, c] = face[..] {
                            m.triangles.push([a, b, c]);
                        } else {
                            // Cut once the vertices are known (they may come after the faces),
                            // in file order: before the triangle read next.
                            polygons.push((m.triangles.len(), f, at.line, face));
                        }
                    }
                }
                have_faces = true;
            }
            _ => {
                for _ in 0..el.count {
                    for p in &el.props {
                        read_prop(&mut body, p)?;
                    }
                }
            }
        }
    }
    if !have_vertices || !have_faces {
        return Err(ReadError::new(ReadErrorKind::Syntax(
            "a PLY mesh needs a vertex and a face element".into(),
        )));
    }
    // Nothing may follow the last element (it would be data the header does not declare).
    let rest = &body.b[body.pos..];
    let extra = match body.enc {
        PlyEncoding::Ascii => rest.iter().position(|c| !c.is_ascii_whitespace()),
        _ => (!rest.is_empty()).then_some(0),
    };
    if let Some(k) = extra {
        let line = body.line + rest[..k].iter().filter(|&&c| c == b'\n').count();
        let e = ReadErrorKind::Syntax(format!(
            "{} byte(s) of data after the elements the header declares (from byte {})",
            rest.len() - k,
            body.pos + k
        ));
        return Err(match body.enc {
            PlyEncoding::Ascii => err(e, line),
            _ => ReadError::new(e),
        });
    }
    let n = m.vertices.len();
    if let Some((f, t)) = m
        .triangles
        .iter()
        .enumerate()
        .find(|(_, t)| t.iter().any(|&i| i as usize >= n))
    {
        // The face's index in the file: triangles before it plus the polygons read before it.
        let f = f + polygons.iter().take_while(|p| p.0 <= f).count();
        let bad = t.iter().copied().find(|&i| i as usize >= n).unwrap_or(0);
        return Err(ReadError::new(index_error(f, bad as i64, n)));
    }
    if polygons.is_empty() {
        return Ok(m);
    }
    let triangles = std::mem::take(&mut m.triangles);
    let mut rest = triangles.iter();
    let mut taken = 0;
    for (at, f, line, face) in polygons {
        m.triangles.extend(rest.by_ref().take(at - taken));
        taken = at;
        let located = |k: ReadErrorKind| {
            let e = ReadError::new(k);
            match line {
                Some(l) => e.at_line(l),
                None => e,
            }
        };
        if let Some(&bad) = face.iter().find(|&&i| i as usize >= n) {
            return Err(located(index_error(f, bad as i64, n)));
        }
        push_face(&mut m, f, &face).map_err(located)?;
    }
    m.triangles.extend(rest);
    Ok(m)
}

/// Reads (and returns the last value of) one property instance.
fn read_prop(body: &mut PlyBody<'_>, p: &PlyProp) -> Result<f64, ReadError> {
    match p {
        PlyProp::Scalar(t, _) => body.value(*t),
        PlyProp::List(ct, it, _) => {
            let n = body.value(*ct)?;
            if !((0.0..=1e6).contains(&n) && n.fract() == 0.0) {
                return Err(body.here(ReadErrorKind::Syntax(format!("bad list length {n}"))));
            }
            let mut last = 0.0;
            for _ in 0..n as usize {
                last = body.value(*it)?;
            }
            Ok(last)
        }
    }
}
