//! Parallel contours of a surface (thesis §9.3.1; SPEC.md §5.4): the polylines where a plane
//! cuts a closed, oriented triangle mesh — the ISM's polygonised surface or any other mesh.
//!
//! The thesis tracks the zero set on a planar grid of f; cutting the polygonised mesh instead
//! gives the contours of exactly the surface that is written out, closed by construction.
//!
//! Side rule: a vertex is *above* the plane if its signed distance is ≥ 0 (ties go above), so
//! every edge is either crossed once or not at all and each crossed triangle contributes one
//! segment. For an axis-aligned plane (normal along a coordinate axis) the side is decided on
//! the coordinate itself, exactly; otherwise by the f64 signed distance (contours are output,
//! not topology of the crate). On a closed 2-manifold every crossed edge has two triangles, so
//! the segments link into closed loops. The loops are traced consistently with the mesh's
//! orientation; callers that need a winding recompute it (as the ISM's constraints do).

use crate::contour::Plane;
use crate::mesh::TriMesh;
use crate::predicates::Point3;
use std::collections::HashMap;

/// Signed side of `p` relative to `plane` (≥ 0: above).
fn side(plane: &Plane, p: Point3) -> f64 {
    let n = plane.normal;
    let o = plane.origin;
    if n.y == 0.0 && n.z == 0.0 && n.x != 0.0 {
        return (p.x - o.x) * n.x.signum();
    }
    if n.x == 0.0 && n.z == 0.0 && n.y != 0.0 {
        return (p.y - o.y) * n.y.signum();
    }
    if n.x == 0.0 && n.y == 0.0 && n.z != 0.0 {
        return (p.z - o.z) * n.z.signum();
    }
    (p.x - o.x) * n.x + (p.y - o.y) * n.y + (p.z - o.z) * n.z
}

/// Cuts `mesh` with `plane`: closed loops (first point not repeated). Returns `None` if the
/// segments do not link into closed loops (the mesh is not a closed manifold).
pub fn slice_mesh(mesh: &TriMesh, plane: &Plane) -> Option<Vec<Vec<Point3>>> {
    let s: Vec<f64> = mesh.vertices.iter().map(|&p| side(plane, p)).collect();
    let above = |v: u32| s[v as usize] >= 0.0;
    let key = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };
    // One directed segment per crossed triangle, from one crossed edge to the other, with
    // the same rule in every triangle so that the segments chain.
    let mut next: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
    for t in &mesh.triangles {
        let up = [above(t[0]), above(t[1]), above(t[2])];
        let count = up.iter().filter(|&&b| b).count();
        if count == 0 || count == 3 {
            continue;
        }
        // Find the lone vertex i; the edges (i, i+1) and (i+2, i) are crossed.
        let lone = (0..3)
            .find(|&i| up[i] != up[(i + 1) % 3] && up[i] != up[(i + 2) % 3])
            .unwrap_or(0);
        let a = t[lone];
        let b = t[(lone + 1) % 3];
        let c = t[(lone + 2) % 3];
        let (from, to) = if up[lone] {
            (key(c, a), key(a, b))
        } else {
            (key(a, b), key(c, a))
        };
        if next.insert(from, to).is_some() {
            return None;
        }
    }
    let point = |e: (u32, u32)| {
        let (pa, pb) = (mesh.vertices[e.0 as usize], mesh.vertices[e.1 as usize]);
        let (sa, sb) = (s[e.0 as usize], s[e.1 as usize]);
        let t = sa / (sa - sb);
        Point3::new(
            pa.x + t * (pb.x - pa.x),
            pa.y + t * (pb.y - pa.y),
            pa.z + t * (pb.z - pa.z),
        )
    };
    let mut loops = Vec::new();
    let mut keys: Vec<(u32, u32)> = next.keys().copied().collect();
    keys.sort_unstable();
    let mut used: HashMap<(u32, u32), bool> = HashMap::new();
    for start in keys {
        if used.contains_key(&start) {
            continue;
        }
        let mut lp = Vec::new();
        let mut e = start;
        loop {
            used.insert(e, true);
            // A vertex on the plane is the crossing point of all its crossed edges: keep it
            // once (consecutive equal points are one point).
            let q = point(e);
            if lp.last() != Some(&q) {
                lp.push(q);
            }
            e = *next.get(&e)?;
            if e == start {
                break;
            }
            if used.contains_key(&e) {
                return None;
            }
        }
        while lp.len() > 1 && lp.first() == lp.last() {
            lp.pop();
        }
        loops.push(lp);
    }
    Some(loops)
}
