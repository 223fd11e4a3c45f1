//! Detection and classification of the special cases of §6.3 (Algorithms 7–12): exact ties
//! met by the nearest-vertex walks. Their resolution is the uniform perturbation of
//! [`super::decide`]; here they are only told apart and counted.

use super::JvdStats;
use super::decide::{Geo, cross_dirs};
use super::level::NONE;
use crate::predicates::{Point2, Sign, incircle, orient2d};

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
        let [a, b, c] = tri.map(|v| l0.p2(v));
        // A fourth co-circular point of level 0 would be the apex of a neighbouring triangle
        // (the co-circular cell is triangulated); of level 1, a neighbour of one of the two
        // tied neighbours of p (the cell's boundary edges are Delone edges).
        let more0 = l0.tri_nbr[t].iter().any(|&nb| {
            nb != NONE
                && l0.tris[nb as usize]
                    .iter()
                    .any(|&w| !tri.contains(&w) && incircle(a, b, c, l0.p2(w)) == Sign::Zero)
        });
        let tied: Vec<u32> = l1
            .neighbors(p)
            .iter()
            .map(|&(w, _)| w)
            .filter(|&w| geo.tied(0, tri, p, w))
            .collect();
        let Some(&q1) = tied.first() else {
            continue;
        };
        let s1 = [p, q1, tied.get(1).copied().unwrap_or(NONE)];
        let more1 = tied.len() != 2 || {
            let [x, y, z] = s1.map(|v| l1.p2(v));
            [s1[1], s1[2]].iter().any(|&m| {
                l1.neighbors(m)
                    .iter()
                    .any(|&(w, _)| !s1.contains(&w) && incircle(x, y, z, l1.p2(w)) == Sign::Zero)
            })
        };
        if more0 || more1 {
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
