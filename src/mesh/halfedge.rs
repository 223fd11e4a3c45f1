//! Half-edge (HE) adjacency of an indexed triangle mesh. Pure combinatorics: no coordinates.
//!
//! Half-edge `h = 3 f + i` runs from corner `i` to corner `(i + 1) % 3` of face `f`, so the
//! half-edges of a face need not be stored. Half-edges are grouped by their undirected edge
//! `{u, v}`; an edge with exactly one half-edge is a boundary edge, with two opposite ones a
//! manifold edge (the two are twins), with two of the same direction an inconsistently oriented
//! edge, with more a non-manifold edge.

use super::{FaceId, HalfEdgeId, VertexId};
use rayon::prelude::*;

/// Marks a half-edge of a face left out of the structure.
const NONE: u32 = u32::MAX;

/// Half-edges grouped by undirected edge.
#[derive(Clone, Debug)]
pub struct HalfEdges {
    triangles: Vec<[u32; 3]>,
    /// Undirected edge of each half-edge (`NONE` for faces left out).
    edge_of: Vec<u32>,
    /// Edge `e` owns `members[start[e]..start[e + 1]]`.
    start: Vec<u32>,
    members: Vec<HalfEdgeId>,
    /// Endpoints of each undirected edge, smaller index first.
    ends: Vec<[u32; 2]>,
}

/// How the half-edges of one undirected edge are arranged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// One half-edge.
    Boundary,
    /// Two opposite half-edges (twins).
    Manifold,
    /// Two half-edges of the same direction: the faces disagree on orientation.
    Inconsistent,
    /// More than two half-edges.
    NonManifold,
}

impl HalfEdges {
    /// Builds the grouping over the faces with `include[f]`; the caller guarantees those have
    /// three distinct in-range indices.
    pub fn build(triangles: &[[u32; 3]], include: &[bool]) -> HalfEdges {
        let mut keyed: Vec<(u64, u32)> = triangles
            .par_iter()
            .enumerate()
            .filter(|(f, _)| include[*f])
            .flat_map_iter(|(f, t)| {
                (0..3).map(move |i| {
                    let (a, b) = (t[i], t[(i + 1) % 3]);
                    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                    (((lo as u64) << 32) | hi as u64, (3 * f + i) as u32)
                })
            })
            .collect();
        keyed.par_sort_unstable();
        let mut edge_of = vec![NONE; 3 * triangles.len()];
        let mut start = Vec::new();
        let mut ends = Vec::new();
        let mut members = Vec::with_capacity(keyed.len());
        let mut prev = u64::MAX;
        for &(key, h) in &keyed {
            if key != prev {
                start.push(members.len() as u32);
                ends.push([(key >> 32) as u32, key as u32]);
                prev = key;
            }
            edge_of[h as usize] = (ends.len() - 1) as u32;
            members.push(HalfEdgeId(h));
        }
        start.push(members.len() as u32);
        HalfEdges {
            triangles: triangles.to_vec(),
            edge_of,
            start,
            members,
            ends,
        }
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.ends.len()
    }
    /// Endpoints of edge `e` (smaller index first).
    pub fn edge_ends(&self, e: usize) -> [VertexId; 2] {
        self.ends[e].map(VertexId)
    }
    /// The half-edges of edge `e`.
    pub fn edge_members(&self, e: usize) -> &[HalfEdgeId] {
        &self.members[self.start[e] as usize..self.start[e + 1] as usize]
    }
    /// The undirected edge of half-edge `h`, `None` for a face left out.
    pub fn edge_of(&self, h: HalfEdgeId) -> Option<usize> {
        match self.edge_of.get(h.index()) {
            Some(&e) if e != NONE => Some(e as usize),
            _ => None,
        }
    }
    /// Tail vertex of `h`.
    pub fn from(&self, h: HalfEdgeId) -> VertexId {
        let t = self.triangles[h.index() / 3];
        VertexId(t[h.index() % 3])
    }
    /// Head vertex of `h`.
    pub fn to(&self, h: HalfEdgeId) -> VertexId {
        let t = self.triangles[h.index() / 3];
        VertexId(t[(h.index() % 3 + 1) % 3])
    }
    /// The next half-edge of the same face.
    pub fn next(h: HalfEdgeId) -> HalfEdgeId {
        HalfEdgeId(3 * (h.0 / 3) + (h.0 % 3 + 1) % 3)
    }
    /// The previous half-edge of the same face.
    pub fn prev(h: HalfEdgeId) -> HalfEdgeId {
        HalfEdgeId(3 * (h.0 / 3) + (h.0 % 3 + 2) % 3)
    }
    /// Classification of edge `e`.
    pub fn kind(&self, e: usize) -> EdgeKind {
        let m = self.edge_members(e);
        match m.len() {
            1 => EdgeKind::Boundary,
            2 => {
                if self.from(m[0]) == self.to(m[1]) {
                    EdgeKind::Manifold
                } else {
                    EdgeKind::Inconsistent
                }
            }
            _ => EdgeKind::NonManifold,
        }
    }
    /// The twin of `h`: the opposite half-edge when the edge is manifold.
    pub fn twin(&self, h: HalfEdgeId) -> Option<HalfEdgeId> {
        let e = self.edge_of(h)?;
        if self.kind(e) != EdgeKind::Manifold {
            return None;
        }
        let m = self.edge_members(e);
        Some(if m[0] == h { m[1] } else { m[0] })
    }
    /// The half-edges of every boundary edge.
    pub fn boundary_half_edges(&self) -> Vec<HalfEdgeId> {
        (0..self.edge_count())
            .filter(|&e| self.kind(e) == EdgeKind::Boundary)
            .map(|e| self.edge_members(e)[0])
            .collect()
    }
    /// The face of `h`.
    pub fn face(h: HalfEdgeId) -> FaceId {
        h.face()
    }
}

/// A union–find (disjoint sets) forest with path halving and union by size.
#[derive(Clone, Debug)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }
    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let g = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = g;
            x = g;
        }
        x
    }
    pub fn union(&mut self, a: u32, b: u32) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a as usize] < self.size[b as usize] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b as usize] = a;
        self.size[a as usize] += self.size[b as usize];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles_share_a_manifold_edge() {
        let t = vec![[0, 1, 2], [2, 1, 3]];
        let he = HalfEdges::build(&t, &[true, true]);
        assert_eq!(he.edge_count(), 5);
        let h = HalfEdgeId(1); // 1 -> 2
        let tw = he.twin(h).unwrap();
        assert_eq!(tw, HalfEdgeId(3)); // 2 -> 1
        assert_eq!(he.boundary_half_edges().len(), 4);
    }

    #[test]
    fn same_direction_is_inconsistent() {
        let t = vec![[0, 1, 2], [1, 2, 3]];
        let he = HalfEdges::build(&t, &[true, true]);
        let e = he.edge_of(HalfEdgeId(1)).unwrap();
        assert_eq!(he.kind(e), EdgeKind::Inconsistent);
        assert_eq!(he.twin(HalfEdgeId(1)), None);
    }
}
