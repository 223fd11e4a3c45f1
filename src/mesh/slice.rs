//! Cutting a mesh with planes `z = const` into closed polylines, and a small writer of the SLC 0
//! format (Nuages slices on z-planes, as CGAL reads it) for `delone slice`.
//!
//! Decisions are exact: a vertex is above or below the plane by comparing its z with the
//! plane's z; which edges cross and how the segments chain into loops is combinatorics on edge
//! indices. Each section point is constructed once in f64 on its (undirected) edge, always from
//! the edge's smaller vertex index, so the two faces of an edge get the identical point.
//!
//! Degenerate sections are refused, not resolved: a plane through a vertex (some vertex z equal
//! to the plane's z) gives [`SliceError::VertexOnPlane`] — choose planes that avoid the vertex z
//! values (`delone slice --z` or another `--planes` count). A section that does not close
//! (boundary edges) or that branches (non-manifold edges) is an error as well. A plane that
//! misses every vertex but passes within rounding of one gives section points that round to
//! the same f64 (repeated points, which `delone slice` refuses when it reads its slices back);
//! [`even_planes`] keeps the automatic planes clear of that.
//!
//! Orientation: for an outward-oriented closed mesh, each loop runs counter-clockwise seen from
//! +z around material (outer walls) and clockwise around holes, as SPEC.md §1 wants: the
//! segment of a face runs along `e_z × n` (from the point on its edge going down through the
//! plane to the point on its edge going up).

use super::TriMesh;
use crate::predicates::{Point2, Point3};
use std::collections::HashMap;
use std::io::{self, Write};

/// Why a plane cannot be sliced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SliceError {
    VertexOnPlane { z: f64, vertex: u32 },
    NotFinite { z: f64 },
    BadFace { face: usize },
    OpenSection { z: f64 },
    NonManifoldSection { z: f64 },
}

impl SliceError {
    /// The message with the planes named along `axis` (`"x"`, `"y"`, `"z"`): the slicer cuts
    /// a mesh turned so that the chosen axis is z, and its errors name the axis the user chose.
    pub fn along(&self, axis: &str) -> String {
        let a = axis;
        match self {
            SliceError::VertexOnPlane { z, vertex } => format!(
                "plane {a} = {z:?} passes through vertex {vertex} (choose planes avoiding vertex \
                 {a} values)"
            ),
            SliceError::NotFinite { z } => format!(
                "plane {a} = {z:?}: a vertex has a non-finite {a} or the plane is not finite"
            ),
            SliceError::BadFace { face } => format!("face {face} has a vertex index out of range"),
            SliceError::OpenSection { z } => format!(
                "plane {a} = {z:?}: the section does not close (the mesh has a boundary there)"
            ),
            SliceError::NonManifoldSection { z } => {
                format!("plane {a} = {z:?}: the section branches (non-manifold edges there)")
            }
        }
    }
}

impl std::fmt::Display for SliceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.along("z"))
    }
}

/// The section of `mesh` by the plane `z`: closed polylines (first point not repeated).
pub fn slice_z(mesh: &TriMesh, z: f64) -> Result<Vec<Vec<Point2>>, SliceError> {
    if !z.is_finite() {
        return Err(SliceError::NotFinite { z });
    }
    for t in &mesh.triangles {
        for &i in t {
            match mesh.vertices.get(i as usize) {
                None => {
                    return Err(SliceError::BadFace {
                        face: mesh.triangles.iter().position(|u| u == t).unwrap_or(0),
                    });
                }
                Some(p) if p.z.is_nan() => return Err(SliceError::NotFinite { z }),
                Some(p) if p.z == z => return Err(SliceError::VertexOnPlane { z, vertex: i }),
                _ => {}
            }
        }
    }
    let above = |i: u32| mesh.vertices[i as usize].z > z;
    let key = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };
    // start edge -> end edge of the segment of one face.
    let mut next: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
    for t in &mesh.triangles {
        let s = t.map(above);
        if s[0] == s[1] && s[1] == s[2] {
            continue;
        }
        let mut down = None;
        let mut up = None;
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            match (s[i], s[(i + 1) % 3]) {
                (true, false) => down = Some(key(a, b)),
                (false, true) => up = Some(key(a, b)),
                _ => {}
            }
        }
        let (Some(d), Some(u)) = (down, up) else {
            continue; // unreachable: a face with mixed sides has one edge of each kind
        };
        if next.insert(d, u).is_some() {
            return Err(SliceError::NonManifoldSection { z });
        }
    }
    let point = |(a, b): (u32, u32)| {
        let p = mesh.vertices[a as usize];
        let q = mesh.vertices[b as usize];
        let t = (z - p.z) / (q.z - p.z);
        Point2::new(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y))
    };
    let mut starts: Vec<(u32, u32)> = next.keys().copied().collect();
    starts.sort_unstable();
    let mut done: HashMap<(u32, u32), ()> = HashMap::with_capacity(next.len());
    let mut loops = Vec::new();
    for s in starts {
        if done.contains_key(&s) {
            continue;
        }
        let mut poly = Vec::new();
        let mut e = s;
        loop {
            if done.insert(e, ()).is_some() {
                // Reached an edge already used by another loop: two segments end on it.
                return Err(SliceError::NonManifoldSection { z });
            }
            poly.push(point(e));
            match next.get(&e) {
                Some(&n) if n == s => break,
                Some(&n) => e = n,
                None => return Err(SliceError::OpenSection { z }),
            }
        }
        loops.push(poly);
    }
    Ok(loops)
}

/// `n` planes spaced evenly strictly inside the z extent of the referenced vertices: the
/// nominal plane `z_k = z_min + (k + 1)(z_max − z_min) / (n + 1)` (spacing `s`, the quotient)
/// is kept when it passes through no vertex and its sections are valid contours (the checks
/// the contour reader makes, `contour::validate::validate_level`, default options: nothing
/// fixed). Otherwise it is moved: its clearance is its distance to the nearest vertex z value;
/// within `z_k ± s / 8`, the point of largest clearance is found (the middle of a gap between
/// consecutive vertex z values, or the window's end where a gap runs past it), and the plane
/// goes there unless its own clearance is at least a quarter of that largest one.
///
/// So a plane never passes through a vertex (the slicer would refuse it), and not within
/// rounding of one either: a mesh rotated by 90° has vertices whose z values differ by
/// 1e-17 where they should be equal, and a plane between them cuts edges at points that round
/// to the same f64 (repeated points, which the contour reader refuses). A plane is moved only
/// where it must be: moving one that cuts well changes which thin features the planes meet (on
/// the bunny at 20 planes, a plane 0.00024 from an ear vertex moved by 0.013 missed the ear's
/// edge, and the reconstruction's distance to the original grew from 0.36 to 0.47). A plane is
/// dropped in the pathological case that no f64 lies strictly between two adjacent vertex z
/// values, and a plane that lands on another is kept once. Empty for an empty or flat mesh.
/// Vertex z values −0 and +0 are one value (the slicer compares with `==`).
pub fn even_planes(mesh: &TriMesh, n: usize) -> Vec<f64> {
    let mut zs: Vec<f64> = mesh
        .triangles
        .iter()
        .flatten()
        .filter_map(|&i| mesh.vertices.get(i as usize))
        // `+ 0.0` maps −0 to +0, so the searches below (by `total_cmp`) see one zero.
        .map(|p| p.z + 0.0)
        .filter(|z| z.is_finite())
        .collect();
    zs.sort_by(f64::total_cmp);
    zs.dedup_by(|a, b| a == b);
    let (Some(&lo), Some(&hi)) = (zs.first(), zs.last()) else {
        return Vec::new();
    };
    if lo >= hi {
        return Vec::new();
    }
    let s = (hi - lo) / (n + 1) as f64;
    let mut planes: Vec<f64> = (0..n)
        .filter_map(|k| {
            let z = lo + (k + 1) as f64 * (hi - lo) / (n + 1) as f64 + 0.0;
            if zs.binary_search_by(|v| v.total_cmp(&z)).is_err() && sections_valid(mesh, z) {
                Some(z)
            } else {
                clear_plane(&zs, z, s / 8.0)
            }
        })
        .collect();
    planes.sort_by(f64::total_cmp);
    planes.dedup();
    planes
}

/// Whether the plane `z` cuts `mesh` in sections the contour reader takes (no vertex on the
/// plane, closed unbranched loops, valid contours under the default options).
fn sections_valid(mesh: &TriMesh, z: f64) -> bool {
    use crate::contour::validate::{ValidationOptions, validate_level};
    use crate::contour::{Contour, Level, SourceRef};
    let Ok(loops) = slice_z(mesh, z) else {
        return false;
    };
    let mut level = Level {
        z,
        contours: loops
            .into_iter()
            .map(|points| Contour {
                points,
                source: SourceRef::default(),
            })
            .collect(),
    };
    validate_level(
        0,
        &mut level,
        &ValidationOptions::default(),
        &mut Vec::new(),
    )
    .is_ok()
}

/// The plane near `z` (within `z ± w`) kept clear of the sorted, distinct vertex z values `zs`
/// (at least two, `zs[0] < z < zs[last]`), as [`even_planes`] describes; `None` if no plane
/// strictly between two vertex z values exists there.
fn clear_plane(zs: &[f64], z: f64, w: f64) -> Option<f64> {
    let clearance = |c: f64, a: f64, b: f64| (c - a).min(b - c);
    let (lo_w, hi_w) = (z - w, z + w);
    // The first gap that reaches into the window: from the last vertex z value at or below
    // its lower end.
    let first = zs.partition_point(|&v| v <= lo_w).saturating_sub(1);
    let mut best: Option<(f64, f64)> = None; // (clearance, plane)
    let mut nominal = 0.0;
    for g in zs[first..].windows(2) {
        let (a, b) = (g[0], g[1]);
        if a >= hi_w {
            break;
        }
        if a < z && z < b {
            nominal = clearance(z, a, b);
        }
        let c = (0.5 * (a + b)).clamp(a.max(lo_w), b.min(hi_w)) + 0.0;
        let d = clearance(c, a, b);
        if d > 0.0
            && best.is_none_or(|(bd, bc)| d > bd || (d == bd && (c - z).abs() < (bc - z).abs()))
        {
            best = Some((d, c));
        }
    }
    let (bd, bc) = best?;
    Some(if nominal > 0.0 && nominal >= 0.25 * bd {
        z
    } else {
        bc
    })
}

/// The mesh with its coordinates permuted cyclically so that `axis` (0 = x, 1 = y, 2 = z)
/// becomes z: `(y, z, x)` for x, `(z, x, y)` for y, unchanged for z. A cyclic permutation is a
/// rotation (exact, orientation kept), so [`slice_z`] of the result cuts the mesh with planes
/// normal to `axis`; [`from_axis_frame`] maps the section points back.
pub fn to_axis_frame(mesh: &TriMesh, axis: usize) -> TriMesh {
    let vertices = mesh
        .vertices
        .iter()
        .map(|p| match axis {
            0 => Point3::new(p.y, p.z, p.x),
            1 => Point3::new(p.z, p.x, p.y),
            _ => *p,
        })
        .collect();
    TriMesh::new(vertices, mesh.triangles.clone())
}

/// A point `(u, v)` on the plane at `w` in the frame of [`to_axis_frame`], in the mesh's
/// coordinates (the inverse permutation).
pub fn from_axis_frame(axis: usize, u: f64, v: f64, w: f64) -> Point3 {
    match axis {
        0 => Point3::new(w, u, v),
        1 => Point3::new(v, w, u),
        _ => Point3::new(u, v, w),
    }
}

/// Writes slices normal to `axis` (0 = x, 1 = y; sections in the frame of
/// [`to_axis_frame`]) in the SLC 1 format: per slice the plane's origin (on the axis) and its
/// normal (the axis's unit vector), then the contours as 3D points in the mesh's coordinates.
/// Seen from the normal's side, outer walls run counter-clockwise as in [`write_slc0`].
pub fn write_slc1_axis<W: Write>(
    w: &mut W,
    axis: usize,
    slices: &[(f64, Vec<Vec<Point2>>)],
) -> io::Result<()> {
    writeln!(w, "SLC 1")?;
    writeln!(w, "S {}", slices.len())?;
    for (c, loops) in slices {
        let n: usize = loops.iter().map(Vec::len).sum();
        let o = from_axis_frame(axis, 0.0, 0.0, *c);
        let nn = from_axis_frame(axis, 0.0, 0.0, 1.0);
        writeln!(w, "v {n}")?;
        writeln!(w, "o {:?} {:?} {:?}", o.x, o.y, o.z)?;
        writeln!(w, "n {:?} {:?} {:?}", nn.x, nn.y, nn.z)?;
        for l in loops {
            writeln!(w, "{{")?;
            for p in l {
                let q = from_axis_frame(axis, p.x, p.y, *c);
                writeln!(w, "{:?} {:?} {:?}", q.x, q.y, q.z)?;
            }
            writeln!(w, "}}")?;
        }
    }
    Ok(())
}

/// Writes slices in the SLC 0 format: `SLC 0`, `S <slices>`, per slice
/// `v <points in slice> z <z>` and one `{ … }` block of `x y` lines per contour (the first point
/// not repeated). Numbers are written in Rust's shortest round-trip form, so reading them back
/// gives the same f64 values.
pub fn write_slc0<W: Write>(w: &mut W, slices: &[(f64, Vec<Vec<Point2>>)]) -> io::Result<()> {
    writeln!(w, "SLC 0")?;
    writeln!(w, "S {}", slices.len())?;
    for (z, loops) in slices {
        let n: usize = loops.iter().map(|l| l.len()).sum();
        writeln!(w, "v {n} z {z:?}")?;
        for l in loops {
            writeln!(w, "{{")?;
            for p in l {
                writeln!(w, "{:?} {:?}", p.x, p.y)?;
            }
            writeln!(w, "}}")?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::{Point3, Sign, orient2d};

    fn octahedron() -> TriMesh {
        let v = vec![
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(-1.0, 0.0, 0.0),
            Point3::new(0.0, -1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
            Point3::new(0.0, 0.0, -1.0),
        ];
        let mut t = Vec::new();
        for i in 0..4u32 {
            let j = (i + 1) % 4;
            t.push([i, j, 4]);
            t.push([j, i, 5]);
        }
        TriMesh::new(v, t)
    }

    #[test]
    fn octahedron_section_is_a_ccw_square() {
        let m = octahedron();
        assert!(m.signed_volume() > 0.0);
        let loops = slice_z(&m, 0.5).unwrap();
        assert_eq!(loops.len(), 1);
        let l = &loops[0];
        assert_eq!(l.len(), 4);
        for i in 0..4 {
            assert_eq!(
                orient2d(l[i], l[(i + 1) % 4], l[(i + 2) % 4]),
                Sign::Positive
            );
        }
        assert!(matches!(
            slice_z(&m, 0.0),
            Err(SliceError::VertexOnPlane { .. })
        ));
        assert!(slice_z(&m, 2.0).unwrap().is_empty());
    }

    #[test]
    fn open_mesh_is_refused() {
        let mut m = octahedron();
        m.triangles.remove(0);
        assert_eq!(slice_z(&m, 0.5), Err(SliceError::OpenSection { z: 0.5 }));
    }
}
