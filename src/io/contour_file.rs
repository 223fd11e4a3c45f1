//! `.contour` files: the cross-section networks of Liu et al. and Ju et al. (used by the
//! EG2018 and Multitopo repositories).
//!
//! ```text
//! <planes>
//! per plane:  a b c d            the plane (sign convention varies, see below)
//!             <nV> <nE>
//!             nV lines  x y z    vertices (0-based, local to the plane)
//!             nE lines  i j m1 m2   an edge and the material labels on either side
//! ```
//!
//! * **Plane sign convention.** Some files write a x + b y + c z + d = 0, others
//!   a x + b y + c z = d. The reader takes, per plane, the convention under which the vertices'
//!   mean |residual| is smaller (an f64 interpretation of the file's metadata, not a
//!   topological decision). The plane's normal is (a, b, c); its origin the point of the plane
//!   nearest to the coordinate origin.
//! * **Materials.** Each edge separates two labelled materials. For a single object the reader
//!   takes the curves bounding one material `m` (option, default the smallest non-zero label):
//!   the edges with `m` on exactly one side, chained into closed loops. A vertex where that
//!   boundary does not pass exactly once (degree ≠ 2: a junction of curves, or an open end) is
//!   refused with [`ReadErrorKind::Junction`]. Junctions of the full network (degree-3
//!   vertices where three materials meet) are fine as long as the chosen material's boundary
//!   passes through them once. A file without any edge names no material and is refused
//!   (a syntax error at its first line). A plane with no boundary of the chosen material
//!   gives no section and is reported (`Repair::PlaneWithoutMaterial`, with its line); a
//!   non-finite coordinate is refused on every vertex, on the material's curves or not.

use super::error::{ReadError, ReadErrorKind};
use super::read::{LineTable, Raw, RawInput, Tokens, check_count};
use crate::contour::{CrossSections, PlanarContour, Plane, Repair, Section, SourceRef};
use crate::predicates::Point3;

struct RawPlane {
    coef: [f64; 4],
    /// The line of its coefficients.
    line: u32,
    verts: Vec<Point3>,
    vlines: Vec<u32>,
    edges: Vec<(usize, usize, u32, u32, u32)>, // i, j, m1, m2, line
}

/// Parses a `.contour` text (no validation).
pub(crate) fn parse(text: &str, material: Option<u32>) -> Result<RawInput, ReadError> {
    let mut t = Tokens::new(text);
    let (np, l) = t.count("number of planes")?;
    // A plane takes at least `a b c d nV nE` (6 tokens).
    let np = check_count("planes", np, 6, t.remaining(), l)?;
    let mut planes = Vec::with_capacity(np);
    for _ in 0..np {
        let mut coef = [0.0; 4];
        let pl = t.line() as u32;
        for c in &mut coef {
            *c = t.number("plane coefficient")?.0;
        }
        let (nv, lv) = t.count("number of vertices")?;
        let (ne, le) = t.count("number of edges")?;
        let nv = check_count("vertices", nv, 3, t.remaining(), lv)?;
        let ne = check_count("edges", ne, 4, t.remaining().saturating_sub(3 * nv), le)?;
        let mut verts = Vec::with_capacity(nv);
        let mut vlines = Vec::with_capacity(nv);
        for _ in 0..nv {
            let (x, xl) = t.number("x")?;
            let y = t.number("y")?.0;
            let z = t.number("z")?.0;
            verts.push(Point3::new(x, y, z));
            vlines.push(xl);
        }
        let mut edges = Vec::with_capacity(ne);
        for _ in 0..ne {
            let (i, il) = t.count("edge vertex")?;
            let (j, _) = t.count("edge vertex")?;
            let (m1, _) = t.count("material label")?;
            let (m2, _) = t.count("material label")?;
            if i >= nv as u64 || j >= nv as u64 {
                return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                    "edge ({i}, {j}) refers to a vertex beyond the plane's {nv}"
                )))
                .at_line(il as usize));
            }
            let label = |m: u64| {
                u32::try_from(m).map_err(|_| {
                    ReadError::new(ReadErrorKind::Syntax(format!(
                        "material label {m} too large"
                    )))
                    .at_line(il as usize)
                })
            };
            edges.push((i as usize, j as usize, label(m1)?, label(m2)?, il));
        }
        planes.push(RawPlane {
            coef,
            line: pl,
            verts,
            vlines,
            edges,
        });
    }
    if let Some((w, l)) = t.peek() {
        return Err(ReadError::new(ReadErrorKind::Syntax(format!(
            "unexpected {w:?} after the last plane"
        )))
        .at_line(l as usize));
    }
    let mut materials: Vec<u32> = planes
        .iter()
        .flat_map(|p| p.edges.iter().flat_map(|e| [e.2, e.3]))
        .collect();
    materials.sort_unstable();
    materials.dedup();
    if materials.is_empty() {
        // No edge at all: no material labels, so no material to read (and none to report).
        return Err(ReadError::new(ReadErrorKind::Syntax(format!(
            "no edges in {np} plane(s): no material boundary to read"
        )))
        .at_line(l as usize));
    }
    let chosen = match material {
        Some(m) => {
            if !materials.contains(&m) {
                return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                    "material {m} does not occur (labels: {materials:?})"
                ))));
            }
            m
        }
        None => materials
            .iter()
            .copied()
            .find(|&m| m != 0)
            .or(materials.first().copied())
            .unwrap_or(0), // not reached: `materials` is not empty
    };
    let mut sections = Vec::new();
    let mut lines: LineTable = Vec::new();
    let mut contour_index = 0usize;
    let mut notes = Vec::new();
    for (pi, p) in planes.iter().enumerate() {
        let plane = plane_of(p);
        let loops = chain(pi, p, chosen)?;
        // The vertices of the chosen material's curves are validated as contour points; the
        // others are checked here: a file with a NaN is malformed wherever it is.
        let mut used = vec![false; p.verts.len()];
        for &v in loops.iter().flatten() {
            used[v] = true;
        }
        for (k, v) in p.verts.iter().enumerate().filter(|&(k, _)| !used[k]) {
            if let Some(c) = [v.x, v.y, v.z].into_iter().find(|c| !c.is_finite()) {
                return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                    "vertex {k} of plane {pi} (on no curve of material {chosen}): coordinate \
                     {c} is not finite"
                )))
                .at_line(p.vlines[k] as usize));
            }
        }
        let mut contours = Vec::with_capacity(loops.len());
        for lp in loops {
            let vl: Vec<u32> = lp.iter().map(|&v| p.vlines[v]).collect();
            contours.push(PlanarContour {
                plane,
                points: lp.iter().map(|&v| p.verts[v]).collect(),
                source: SourceRef {
                    file: None,
                    line: vl.first().map(|&l| l as usize),
                    contour_index,
                },
            });
            lines.push(vl);
            contour_index += 1;
        }
        // A plane where the material does not occur gives no section (the material's object
        // does not reach that plane); not silently: a note names it.
        if contours.is_empty() {
            notes.push(Repair::PlaneWithoutMaterial {
                plane: pi,
                source: SourceRef {
                    file: None,
                    line: Some(p.line as usize),
                    contour_index,
                },
                material: chosen,
                vertices: p.verts.len(),
                edges: p.edges.len(),
            });
        } else {
            sections.push(Section { plane, contours });
        }
    }
    // No plane with the material: nothing to reconstruct (and no parallel view to speak of).
    if sections.is_empty() {
        return Err(ReadError::new(ReadErrorKind::Syntax(format!(
            "no plane has a boundary of material {chosen} (labels: {materials:?})"
        )))
        .at_line(l as usize));
    }
    Ok(RawInput {
        raw: Raw::Sections(CrossSections { sections }),
        lines: Some(lines),
        materials,
        material: Some(chosen),
        roi: None,
        notes,
    })
}

/// The plane of a file entry, with the sign convention derived from the vertices.
fn plane_of(p: &RawPlane) -> Plane {
    let [a, b, c, d] = p.coef;
    let mut r_plus = 0.0; // a x + b y + c z + d = 0
    let mut r_minus = 0.0; // a x + b y + c z = d
    for v in &p.verts {
        let s = a * v.x + b * v.y + c * v.z;
        r_plus += (s + d).abs();
        r_minus += (s - d).abs();
    }
    let rhs = if r_plus <= r_minus { -d } else { d };
    let nn = a * a + b * b + c * c;
    let k = if nn > 0.0 { rhs / nn } else { 0.0 };
    Plane {
        origin: Point3::new(a * k, b * k, c * k),
        normal: Point3::new(a, b, c),
    }
}

/// Chains the edges bounding material `m` on plane `pi` into closed loops of vertex indices.
fn chain(pi: usize, p: &RawPlane, m: u32) -> Result<Vec<Vec<usize>>, ReadError> {
    let nv = p.verts.len();
    let bound: Vec<(usize, usize, u32)> = p
        .edges
        .iter()
        .filter(|e| (e.2 == m) != (e.3 == m))
        .map(|e| (e.0, e.1, e.4))
        .collect();
    let mut deg = vec![0usize; nv];
    for &(i, j, _) in &bound {
        deg[i] += 1;
        deg[j] += 1;
    }
    if let Some((v, &d)) = deg.iter().enumerate().find(|&(_, &d)| d != 0 && d != 2) {
        return Err(ReadError::new(ReadErrorKind::Junction {
            plane: pi,
            vertex: v,
            degree: d,
        })
        .at_line(p.vlines[v] as usize));
    }
    // Two incident boundary edges per used vertex.
    let mut inc: Vec<[usize; 2]> = vec![[usize::MAX; 2]; nv];
    for (k, &(i, j, _)) in bound.iter().enumerate() {
        for v in [i, j] {
            let slot = if inc[v][0] == usize::MAX { 0 } else { 1 };
            inc[v][slot] = k;
        }
    }
    let mut used = vec![false; bound.len()];
    let mut loops = Vec::new();
    for start in 0..bound.len() {
        if used[start] {
            continue;
        }
        let (a, b, _) = bound[start];
        if a == b {
            return Err(ReadError::new(ReadErrorKind::Junction {
                plane: pi,
                vertex: a,
                degree: 2,
            })
            .at_line(bound[start].2 as usize));
        }
        used[start] = true;
        let mut lp = vec![a];
        let mut cur = b;
        let mut edge = start;
        while cur != a {
            lp.push(cur);
            let [e0, e1] = inc[cur];
            let next = if e0 == edge { e1 } else { e0 };
            if next == usize::MAX || used[next] {
                // Cannot happen with all degrees 2; refuse rather than loop.
                return Err(ReadError::new(ReadErrorKind::Junction {
                    plane: pi,
                    vertex: cur,
                    degree: deg[cur],
                })
                .at_line(p.vlines[cur] as usize));
            }
            used[next] = true;
            let (x, y, _) = bound[next];
            cur = if x == cur { y } else { x };
            edge = next;
        }
        loops.push(lp);
    }
    Ok(loops)
}
