//! One level of a slab as the JVD needs it: its points lifted to `z`, its Delone triangles
//! (counter-clockwise) with their adjacency, its Delone edges with their flanking triangles and
//! the vertex adjacency (CSR) used by the walks.
//!
//! Combinatorics only: the one geometric decision here (orientation of the input triangles,
//! collinearity of a level without triangles) goes through `crate::predicates`.

use super::JvdError;
use crate::delone_tree::DeloneTree;
use crate::predicates::{Point2, Point3, Sign, lex_cmp2, orient2d};

/// "No triangle / no vertex / no tetrahedron".
pub(crate) const NONE: u32 = u32::MAX;

/// A Delone edge `a → b` with the triangle on its left (`left`, third vertex `c`) and on its
/// right (`right`, third vertex `d`); `NONE` beyond the hull (or both, on a level without
/// triangles, whose Delone graph is the path of its collinear points).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    pub a: u32,
    pub b: u32,
    pub left: u32,
    pub right: u32,
    pub c: u32,
    pub d: u32,
    /// Index of `c` in `tris[left]` and of `d` in `tris[right]` (0 when absent).
    pub ci: u8,
    pub di: u8,
}

#[derive(Clone, Debug)]
pub(crate) struct Level {
    pub z: f64,
    pub pts: Vec<Point2>,
    pub lifted: Vec<Point3>,
    pub tris: Vec<[u32; 3]>,
    /// Triangle across the edge opposite vertex i (`NONE` on the hull).
    pub tri_nbr: Vec<[u32; 3]>,
    pub edges: Vec<Edge>,
    /// CSR: the neighbours of vertex v are `adj[adj_start[v]..adj_start[v + 1]]` as
    /// `(neighbour, edge id)`.
    pub adj_start: Vec<u32>,
    pub adj: Vec<(u32, u32)>,
}

/// The triangles renumbered in the order of their largest vertex id (a counting sort, stable).
/// Vertex ids of a Delone tree follow its insertion order, a BRIO whose rounds run along a
/// Hilbert curve, and most triangles have their largest vertex in the last, largest round: in
/// this order consecutive triangles are mostly neighbours in the plane, so the walks that
/// visit them in storage order (and the edges listed from them) touch the other level's
/// arrays coherently (≈ 15 % less time than the tree's storage order on 2 × 500k points).
/// The triangles are out-of-range-checked by the callers before (`from_triangles`) or come
/// from a tree.
fn spatial_order(
    nv: usize,
    tris: Vec<[u32; 3]>,
    tri_nbr: Vec<[u32; 3]>,
) -> (Vec<[u32; 3]>, Vec<[u32; 3]>) {
    let key = |t: &[u32; 3]| (t[0].max(t[1]).max(t[2]) as usize).min(nv.saturating_sub(1));
    let mut start = vec![0u32; nv + 1];
    for t in &tris {
        start[key(t) + 1] += 1;
    }
    for i in 0..nv {
        start[i + 1] += start[i];
    }
    // new_of[old] = new index.
    let mut new_of = vec![0u32; tris.len()];
    for (old, t) in tris.iter().enumerate() {
        let k = key(t);
        new_of[old] = start[k];
        start[k] += 1;
    }
    drop(start);
    let mut out_tris = vec![[0u32; 3]; tris.len()];
    let mut out_nbr = vec![[NONE; 3]; tris.len()];
    for (old, (t, nb)) in tris.iter().zip(&tri_nbr).enumerate() {
        let n = new_of[old] as usize;
        out_tris[n] = *t;
        out_nbr[n] = nb.map(|m| if m == NONE { NONE } else { new_of[m as usize] });
    }
    (out_tris, out_nbr)
}

impl Level {
    /// From a Delone tree (its vertex ids are kept).
    pub fn from_tree(index: u8, tree: &DeloneTree, z: f64) -> Result<Level, JvdError> {
        let pts = tree.points().to_vec();
        let ids: Vec<_> = tree.triangles().collect();
        let max = ids.iter().map(|t| t.idx() + 1).max().unwrap_or(0);
        let mut dense = vec![NONE; max];
        for (i, t) in ids.iter().enumerate() {
            dense[t.idx()] = i as u32;
        }
        let mut tris = Vec::with_capacity(ids.len());
        let mut tri_nbr = Vec::with_capacity(ids.len());
        for &t in &ids {
            let v = tree.triangle(t);
            tris.push([v[0].0, v[1].0, v[2].0]);
            let mut nb = [NONE; 3];
            for (i, slot) in nb.iter_mut().enumerate() {
                if let Some(n) = tree.neighbor(t, i) {
                    *slot = dense.get(n.idx()).copied().unwrap_or(NONE);
                    if *slot == NONE {
                        return Err(JvdError::BadTriangulation {
                            level: index,
                            what: format!("triangle {} has a neighbour that is not alive", t.0),
                        });
                    }
                }
            }
            tri_nbr.push(nb);
        }
        Self::assemble(index, z, pts, tris, tri_nbr)
    }

    /// From raw counter-clockwise triangles over `pts` (which must be a Delone triangulation of
    /// the distinct points `pts`); the adjacency is computed here.
    pub fn from_triangles(
        index: u8,
        pts: Vec<Point2>,
        tris: Vec<[u32; 3]>,
        z: f64,
    ) -> Result<Level, JvdError> {
        let n = pts.len() as u64;
        let bad = |what: String| JvdError::BadTriangulation { level: index, what };
        let mut half: Vec<(u64, u32, u8)> = Vec::with_capacity(tris.len() * 3);
        for (t, tri) in tris.iter().enumerate() {
            if tri.iter().any(|&v| v as u64 >= n) {
                return Err(bad(format!("triangle {t} has a vertex out of range")));
            }
            for i in 0..3 {
                let a = tri[(i + 1) % 3] as u64;
                let b = tri[(i + 2) % 3] as u64;
                half.push((a.min(b) * n + a.max(b), t as u32, i as u8));
            }
        }
        half.sort_unstable();
        let mut tri_nbr = vec![[NONE; 3]; tris.len()];
        let mut k = 0;
        while k < half.len() {
            let mut j = k + 1;
            while j < half.len() && half[j].0 == half[k].0 {
                j += 1;
            }
            match j - k {
                1 => {}
                2 => {
                    let (_, t0, i0) = half[k];
                    let (_, t1, i1) = half[k + 1];
                    tri_nbr[t0 as usize][i0 as usize] = t1;
                    tri_nbr[t1 as usize][i1 as usize] = t0;
                }
                _ => return Err(bad("an edge is shared by more than two triangles".into())),
            }
            k = j;
        }
        Self::assemble(index, z, pts, tris, tri_nbr)
    }

    fn assemble(
        index: u8,
        z: f64,
        pts: Vec<Point2>,
        tris: Vec<[u32; 3]>,
        tri_nbr: Vec<[u32; 3]>,
    ) -> Result<Level, JvdError> {
        let bad = |what: String| JvdError::BadTriangulation { level: index, what };
        let (tris, tri_nbr) = spatial_order(pts.len(), tris, tri_nbr);
        let lifted: Vec<Point3> = pts.iter().map(|p| p.lift(z)).collect();
        let mut edges = Vec::with_capacity(tris.len() * 3 / 2 + 4);
        for (t, tri) in tris.iter().enumerate() {
            let p = |i: usize| pts[tri[i] as usize];
            if orient2d(p(0), p(1), p(2)) != Sign::Positive {
                return Err(bad(format!("triangle {t} is not counter-clockwise")));
            }
            for i in 0..3 {
                let nb = tri_nbr[t][i];
                if nb != NONE && (nb as usize) < t {
                    continue;
                }
                let (a, b) = (tri[(i + 1) % 3], tri[(i + 2) % 3]);
                let mut d = NONE;
                let mut di = 0u8;
                if nb != NONE {
                    let other = tris[nb as usize];
                    let Some(j) = (0..3).find(|&j| other[j] != a && other[j] != b) else {
                        return Err(bad(format!("triangles {t} and {nb} coincide")));
                    };
                    if tri_nbr[nb as usize][j] != t as u32 {
                        return Err(bad(format!("adjacency of {t} and {nb} is not symmetric")));
                    }
                    d = other[j];
                    di = j as u8;
                }
                edges.push(Edge {
                    a,
                    b,
                    left: t as u32,
                    right: nb,
                    c: tri[i],
                    d,
                    ci: i as u8,
                    di,
                });
            }
        }
        if tris.is_empty() && pts.len() >= 2 {
            // No triangle: the points are collinear and their Delone graph is the path through
            // them in lexicographic order.
            let mut order: Vec<u32> = (0..pts.len() as u32).collect();
            order.sort_by(|&i, &j| lex_cmp2(pts[i as usize], pts[j as usize]));
            let (p0, p1) = (pts[order[0] as usize], pts[order[1] as usize]);
            if let Some(&k) = order
                .iter()
                .find(|&&k| orient2d(p0, p1, pts[k as usize]) != Sign::Zero)
            {
                return Err(bad(format!(
                    "no triangle, but point {k} is not collinear with the others"
                )));
            }
            for w in order.windows(2) {
                edges.push(Edge {
                    a: w[0],
                    b: w[1],
                    left: NONE,
                    right: NONE,
                    c: NONE,
                    d: NONE,
                    ci: 0,
                    di: 0,
                });
            }
        }
        let n = pts.len();
        let mut deg = vec![0u32; n + 1];
        for e in &edges {
            deg[e.a as usize] += 1;
            deg[e.b as usize] += 1;
        }
        let mut adj_start = vec![0u32; n + 1];
        for v in 0..n {
            adj_start[v + 1] = adj_start[v] + deg[v];
        }
        let mut fill: Vec<u32> = adj_start[..n].to_vec();
        let mut adj = vec![(NONE, NONE); edges.len() * 2];
        for (id, e) in edges.iter().enumerate() {
            adj[fill[e.a as usize] as usize] = (e.b, id as u32);
            fill[e.a as usize] += 1;
            adj[fill[e.b as usize] as usize] = (e.a, id as u32);
            fill[e.b as usize] += 1;
        }
        Ok(Level {
            z,
            pts,
            lifted,
            tris,
            tri_nbr,
            edges,
            adj_start,
            adj,
        })
    }

    #[inline]
    pub fn neighbors(&self, v: u32) -> &[(u32, u32)] {
        let s = self.adj_start[v as usize] as usize;
        let e = self.adj_start[v as usize + 1] as usize;
        &self.adj[s..e]
    }

    #[inline]
    pub fn p3(&self, v: u32) -> Point3 {
        self.lifted[v as usize]
    }

    #[inline]
    pub fn p2(&self, v: u32) -> Point2 {
        self.pts[v as usize]
    }
}
