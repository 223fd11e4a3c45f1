//! Detection and classification of the special cases of §6.3 (Algorithms 7–12): exact ties
//! met by the nearest-vertex walks. Their resolution is the uniform perturbation of
//! [`super::decide`]; here they are only told apart and counted.

use super::JvdStats;
use super::decide::{Geo, cross_dirs};
use crate::predicates::{Point2, Sign, incircle, orient2d};

/// Vertices of level `lv` reachable from `seeds` through Delone edges whose far end satisfies
/// `on` (the vertices of a co-circular cell are connected by its boundary edges).
fn flood(geo: &Geo, lv: usize, seeds: &[u32], on: impl Fn(u32) -> bool) -> Vec<u32> {
    let l = geo.l[lv];
    let mut set: Vec<u32> = seeds.to_vec();
    let mut k = 0;
    while k < set.len() {
        let v = set[k];
        k += 1;
        for &(w, _) in l.neighbors(v) {
            if !set.contains(&w) && on(w) {
                set.push(w);
            }
        }
    }
    set
}

/// Half-plane of a direction: 0 for angles in [0, π), 1 for [π, 2π).
fn half(from: Point2, to: Point2) -> u8 {
    if to.y > from.y || (to.y == from.y && to.x > from.x) {
        0
    } else {
        1
    }
}

/// Sub-case of six co-spherical points (Algorithm 8): the Voronoi edges of the two vertices
/// around the common projected point leave along the outward normals of the two triangles'
/// edges; their angular order is the order of the edge directions (a rotation by −90°),
/// compared exactly by half-plane and [`cross_dirs`].
pub(crate) enum VertexVertex {
    /// The edges of the two levels alternate around the point.
    Alternating,
    /// Two consecutive edges belong to the same level.
    Consecutive,
    /// An edge of one level has the direction of an edge of the other (overlapping Voronoi
    /// edges: a degeneracy beyond the thesis's two sub-cases).
    Aligned,
}

pub(crate) fn vertex_vs_vertex(t0: [Point2; 3], t1: [Point2; 3]) -> VertexVertex {
    // (level, from, to)
    let mut dirs: Vec<(u8, Point2, Point2)> = Vec::with_capacity(6);
    for (lv, t) in [(0u8, t0), (1u8, t1)] {
        for i in 0..3 {
            dirs.push((lv, t[i], t[(i + 1) % 3]));
        }
    }
    let cmp = |x: &(u8, Point2, Point2), y: &(u8, Point2, Point2)| {
        let (hx, hy) = (half(x.1, x.2), half(y.1, y.2));
        hx.cmp(&hy)
            .then_with(|| match cross_dirs(x.1, x.2, y.1, y.2) {
                Sign::Positive => std::cmp::Ordering::Less,
                Sign::Negative => std::cmp::Ordering::Greater,
                Sign::Zero => std::cmp::Ordering::Equal,
            })
    };
    dirs.sort_by(cmp);
    for i in 0..6 {
        if cmp(&dirs[i], &dirs[(i + 1) % 6]) == std::cmp::Ordering::Equal {
            return VertexVertex::Aligned;
        }
    }
    if (0..6).any(|i| dirs[i].0 == dirs[(i + 1) % 6].0) {
        VertexVertex::Consecutive
    } else {
        VertexVertex::Alternating
    }
}

/// Counts the special cases from the ties recorded by the nearest-vertex walks.
///
/// * One tie at a triangle of level `i`: its Voronoi vertex lies on a Voronoi edge of the
///   other level (five co-spherical points, Algorithm 7), counted in `vertex_on_edge[i]`.
/// * Two or more ties at a triangle of level 0: its Voronoi vertex lies on a Voronoi vertex
///   of level 1 (counted once, from level 0). With exactly three co-circular points on each
///   level it is the six-point case, classified by Algorithm 8; more co-circular points on
///   either level are counted in `vertex_on_vertex_more`.
pub(crate) fn classify(geo: &Geo, apex0: &[u32], ties0: &[u8], ties1: &[u8], stats: &mut JvdStats) {
    let (l0, l1) = (geo.l[0], geo.l[1]);
    stats.vertex_on_edge[1] += ties1.iter().filter(|&&k| k == 1).count();
    for (t, &k) in ties0.iter().enumerate() {
        if k == 0 {
            continue;
        }
        if k == 1 {
            stats.vertex_on_edge[0] += 1;
            continue;
        }
        let tri = l0.tris[t];
        let p = apex0[t];
        let s1 = flood(geo, 1, &[p], |w| geo.tied(0, tri, p, w));
        let [a, b, c] = tri.map(|v| l0.p2(v));
        let s0 = flood(geo, 0, &tri, |w| incircle(a, b, c, l0.p2(w)) == Sign::Zero);
        if s0.len() != 3 || s1.len() != 3 {
            stats.vertex_on_vertex_more += 1;
            continue;
        }
        let mut q = [l1.p2(s1[0]), l1.p2(s1[1]), l1.p2(s1[2])];
        if orient2d(q[0], q[1], q[2]) == Sign::Negative {
            q.swap(1, 2);
        }
        match vertex_vs_vertex([a, b, c], q) {
            VertexVertex::Alternating => stats.vertex_on_vertex_1a2b3c += 1,
            VertexVertex::Consecutive => stats.vertex_on_vertex_1ab23c += 1,
            VertexVertex::Aligned => stats.vertex_on_vertex_aligned += 1,
        }
    }
}
