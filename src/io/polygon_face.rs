//! Polygon faces of the mesh readers (OBJ `f`, OFF and PLY faces with more than three
//! vertices: quads of CAD exports, n-gon caps of cylinders, the faces of polyhedra), cut into
//! triangles.
//!
//! A face of `n ≥ 4` vertices is projected on the coordinate plane its Newell normal is closest
//! to (the largest normal component's coordinate is dropped, which is exact), and triangulated
//! there by ear clipping with exact [`orient2d`]. What it takes, exactly:
//! - the face names `n` distinct vertices;
//! - its projection is a simple polygon: non-adjacent edges disjoint, adjacent edges meeting
//!   only at their common vertex (no vertex twice at one place, no spike folding back);
//!   vertices on a straight line (a straight angle) are allowed and become corners of the
//!   triangles, never of a zero-area one.
//!
//! Anything else is a [`ReadErrorKind::BadFace`] naming the face and what is wrong (the reader
//! adds the line). The triangles keep the face's orientation. A face that is not planar gets
//! the triangulation of its projection, one of its triangulations: the choice is not reported,
//! since the face does not say which surface it means, and the mesh check then applies to the
//! triangles. Triangles are kept as written (`n = 3`; a degenerate triangle is the mesh
//! check's to report, not the reader's).
//!
//! Choice of projection plane is a floating-point decision (the Newell normal), but it decides
//! nothing topological: any plane in which the projection is simple gives a valid
//! triangulation of the face, and every test made in the chosen plane is exact.

use super::error::ReadErrorKind;
use crate::mesh::TriMesh;
use crate::predicates::{
    Point2, Point3, SegmentIntersection, Sign, orient2d, segment_intersection,
};

/// The most vertices a face may have (ear clipping is quadratic in them).
pub const MAX_FACE_VERTICES: usize = 1024;

/// Appends the triangles of face `face` (vertex indices `idx`, each already known to be less
/// than `vertices.len()`) to `mesh.triangles`.
pub(crate) fn push_face(mesh: &mut TriMesh, face: usize, idx: &[u32]) -> Result<(), ReadErrorKind> {
    let bad = |reason: String| ReadErrorKind::BadFace {
        face,
        vertices: idx.len(),
        reason,
    };
    let n = idx.len();
    if n < 3 {
        return Err(bad("a face needs at least 3 vertices".into()));
    }
    if n == 3 {
        mesh.triangles.push([idx[0], idx[1], idx[2]]);
        return Ok(());
    }
    if n > MAX_FACE_VERTICES {
        return Err(ReadErrorKind::Unsupported(format!(
            "face {face} with {n} vertices (at most {MAX_FACE_VERTICES} are read)"
        )));
    }
    let mut sorted = idx.to_vec();
    sorted.sort_unstable();
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(bad(format!("it names vertex {} twice", w[0])));
    }
    let p3: Vec<Point3> = idx.iter().map(|&i| mesh.vertices[i as usize]).collect();
    let (pts, plane) = project(&p3);
    if let Some(why) = not_simple(&pts) {
        return Err(bad(format!(
            "it is not a simple polygon seen along {plane} ({why})"
        )));
    }
    let s = orientation(&pts);
    let mut ring: Vec<usize> = (0..n).collect();
    let mut k = 0;
    while ring.len() > 3 {
        let m = ring.len();
        let ear = (0..m).map(|j| (k + j) % m).find(|&j| {
            let (a, b, c) = (ring[(j + m - 1) % m], ring[j], ring[(j + 1) % m]);
            orient2d(pts[a], pts[b], pts[c]) == s
                && !ring.iter().any(|&q| {
                    q != a
                        && q != b
                        && q != c
                        && in_closed_triangle(pts[q], [pts[a], pts[b], pts[c]], s)
                })
        });
        // A simple polygon has an ear with a strict turn (two, in fact) while it has a corner
        // that is not a straight angle: all of a ring's vertices on one line cannot happen,
        // since the ring's corners are the polygon's and its area is not zero.
        let Some(j) = ear else {
            return Err(bad("no triangle can be cut from it".into()));
        };
        let (a, b, c) = (ring[(j + m - 1) % m], ring[j], ring[(j + 1) % m]);
        mesh.triangles.push([idx[a], idx[b], idx[c]]);
        ring.remove(j);
        k = j.saturating_sub(1);
    }
    if orient2d(pts[ring[0]], pts[ring[1]], pts[ring[2]]) != s {
        return Err(bad("its last triangle has no area".into()));
    }
    mesh.triangles
        .push([idx[ring[0]], idx[ring[1]], idx[ring[2]]]);
    Ok(())
}

/// The face's points on the coordinate plane its Newell normal is closest to, in the order
/// that keeps that normal component's sign (so the orientation seen from the normal's side is
/// the 2D orientation), and the plane's name.
fn project(p: &[Point3]) -> (Vec<Point2>, &'static str) {
    let mut nrm = [0.0f64; 3];
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        nrm[0] += (a.y - b.y) * (a.z + b.z);
        nrm[1] += (a.z - b.z) * (a.x + b.x);
        nrm[2] += (a.x - b.x) * (a.y + b.y);
    }
    let ax = (0..3)
        .max_by(|&i, &j| nrm[i].abs().total_cmp(&nrm[j].abs()))
        .unwrap_or(2);
    let pts = p
        .iter()
        .map(|q| match ax {
            0 => Point2::new(q.y, q.z),
            1 => Point2::new(q.z, q.x),
            _ => Point2::new(q.x, q.y),
        })
        .collect();
    (pts, ["x", "y", "z"][ax])
}

/// Why the closed polygon `l` (at least 4 points) is not simple, if it is not.
fn not_simple(l: &[Point2]) -> Option<String> {
    let n = l.len();
    if let Some(i) = (0..n).find(|&i| l[i] == l[(i + 1) % n]) {
        return Some(format!(
            "its vertices {i} and {} are at one place",
            (i + 1) % n
        ));
    }
    for i in 0..n {
        let (a, b) = (l[i], l[(i + 1) % n]);
        // Adjacent edges (i, i+1) and (i+1, i+2): they share l[i+1]; any more is a fold.
        let c = l[(i + 2) % n];
        if orient2d(a, b, c) == Sign::Zero && !strictly_beyond(a, b, c) {
            return Some(format!("it folds back at its vertex {}", (i + 1) % n));
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through vertex 0
            }
            let (c, d) = (l[j], l[(j + 1) % n]);
            if segment_intersection(a, b, c, d) != SegmentIntersection::Disjoint {
                return Some(format!("its edges {i} and {j} meet"));
            }
        }
    }
    None
}

/// For collinear `a`, `b`, `c`: whether `c` lies on the ray from `a` through `b` strictly
/// beyond `b` (the path a → b → c goes straight on).
fn strictly_beyond(a: Point2, b: Point2, c: Point2) -> bool {
    // Collinear, so comparing along the dominant axis of b − a is exact in sign.
    let along = |p: Point2, q: Point2| {
        if (b.x - a.x).abs() >= (b.y - a.y).abs() {
            (p.x, q.x, b.x > a.x)
        } else {
            (p.y, q.y, b.y > a.y)
        }
    };
    let (bb, cc, up) = along(b, c);
    if up { cc > bb } else { cc < bb }
}

/// The sign of the polygon's orientation: the turn at its lowest (then leftmost) vertex, which
/// is a strict convex corner of a simple polygon.
fn orientation(l: &[Point2]) -> Sign {
    let n = l.len();
    let k = (0..n)
        .min_by(|&i, &j| l[i].y.total_cmp(&l[j].y).then(l[i].x.total_cmp(&l[j].x)))
        .unwrap_or(0);
    orient2d(l[(k + n - 1) % n], l[k], l[(k + 1) % n])
}

/// Whether `q` lies in the closed triangle `t`, which turns with sign `s` (not zero).
fn in_closed_triangle(q: Point2, t: [Point2; 3], s: Sign) -> bool {
    (0..3).all(|i| orient2d(t[i], t[(i + 1) % 3], q) != s.reversed())
}
