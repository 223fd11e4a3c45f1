//! Insertion machinery shared by the DAG and the walking mode: the collinear start, the
//! conflict test, the visibility walk, and the replacement of a conflict region by the fan
//! around the new point (thesis Algorithm 2).

use super::{ALIVE, DeloneTree, FREE, INF, Location, NONE, TriangleId, VertexId, next3, prev3};
use crate::predicates::{Point2, Sign, incircle, lex_cmp2, orient2d};
use std::cmp::Ordering;
use std::collections::HashMap;

/// Outcome of a visibility walk.
pub(super) enum Walk {
    /// The point coincides with this vertex.
    OnVertex(u32),
    /// The point lies in the closed finite simplex.
    Inside(u32),
    /// The point lies strictly beyond the visible edge of this infinite simplex.
    Outside(u32),
}

/// Conflict with the infinite simplex of visible edge `a → b`: strictly left of it, or on its
/// line strictly inside the segment.
#[inline]
pub(super) fn conflicts_half_plane(pa: Point2, pb: Point2, p: Point2) -> bool {
    match orient2d(pa, pb, p) {
        Sign::Positive => true,
        Sign::Negative => false,
        Sign::Zero => {
            // Collinear: lexicographic order is the order along the line.
            let ca = lex_cmp2(pa, p);
            let cb = lex_cmp2(p, pb);
            ca != Ordering::Equal && ca == cb
        }
    }
}

/// Conflict test of a DAG node.
#[inline]
pub(super) fn node_conflicts(n: &super::DagNode, p: Point2) -> bool {
    if n.infinite {
        conflicts_half_plane(n.p[0], n.p[1], p)
    } else {
        incircle(n.p[0], n.p[1], n.p[2], p) == Sign::Positive
    }
}

impl DeloneTree {
    #[inline]
    pub(super) fn pt(&self, v: u32) -> Point2 {
        self.points[v as usize]
    }

    pub(super) fn reserve(&mut self, n: usize) {
        self.points.reserve(n);
        self.vtri.reserve(n);
        self.start_at.reserve(n + 1);
        let m = if self.dag.is_some() {
            n * 13 / 2 + 16
        } else {
            2 * n + 16
        };
        self.tv.reserve(m);
        self.tn.reserve(m);
        self.mark.reserve(m);
        if let Some(d) = self.dag.as_mut() {
            d.nodes.reserve(m);
            d.father.reserve(m);
            d.stepfather.reserve(m);
        }
    }

    /// Inserts an admissible point, returning its (possibly existing) vertex id.
    pub(super) fn insert_point(&mut self, p: Point2) -> u32 {
        if self.tv.is_empty() {
            return self.insert_collinear_stage(p);
        }
        if self.dag.is_some() {
            return self.insert_dag(p);
        }
        // Spatially sorted input walks from the last triangle; a lone insertion jumps first.
        let start = if self.coherent {
            self.walk_start()
        } else {
            self.walk_start_near(p)
        };
        match self.walk(start, p) {
            Walk::OnVertex(v) => v,
            Walk::Inside(t) | Walk::Outside(t) => self.insert_from_seed(p, t),
        }
    }

    pub(super) fn push_vertex_pub(&mut self, p: Point2) -> u32 {
        self.push_vertex(p)
    }

    fn push_vertex(&mut self, p: Point2) -> u32 {
        let q = self.points.len() as u32;
        self.points.push(p);
        self.vtri.push(NONE);
        q
    }

    /// 0, 1, 2, … collinear points: keep them sorted along their line; the first point off the
    /// line triggers the first triangulation.
    fn insert_collinear_stage(&mut self, p: Point2) -> u32 {
        let pos = self
            .chain
            .binary_search_by(|&w| lex_cmp2(self.points[w as usize], p));
        let pos = match pos {
            Ok(i) => return self.chain[i],
            Err(i) => i,
        };
        let n = self.chain.len();
        if n < 2 || orient2d(self.pt(self.chain[0]), self.pt(self.chain[n - 1]), p) == Sign::Zero {
            let q = self.push_vertex(p);
            self.chain.insert(pos, q);
            return q;
        }
        let q = self.push_vertex(p);
        self.build_first_triangulation(q);
        q
    }

    /// Joins `q` (off the line) to the chain: finite fan plus the infinite simplices; all of
    /// them become the root's sons.
    fn build_first_triangulation(&mut self, q: u32) {
        let mut chain = std::mem::take(&mut self.chain);
        let (c0, c1) = (chain[0], chain[chain.len() - 1]);
        if orient2d(self.pt(c0), self.pt(c1), self.pt(q)) == Sign::Negative {
            chain.reverse();
        }
        // Now q is left of chain[0] → chain[last]; the hull, ccw, is chain then q.
        let mut tris: Vec<[u32; 3]> = Vec::with_capacity(2 * chain.len() + 2);
        for w in chain.windows(2) {
            tris.push([w[0], w[1], q]);
        }
        let mut hull = chain.clone();
        hull.push(q);
        for i in 0..hull.len() {
            let a = hull[i];
            let b = hull[(i + 1) % hull.len()];
            tris.push([b, a, INF]);
        }
        let base = self.tv.len() as u32;
        let mut edges: HashMap<(u32, u32), (u32, usize)> = HashMap::with_capacity(3 * tris.len());
        for (k, v) in tris.iter().enumerate() {
            for i in 0..3 {
                edges.insert((v[next3(i)], v[prev3(i)]), (base + k as u32, i));
            }
        }
        for v in &tris {
            let t = self.alloc(*v, [NONE; 3]);
            if let Some(d) = self.dag.as_mut() {
                d.root_sons.push(t);
            }
        }
        for (k, v) in tris.iter().enumerate() {
            let t = base + k as u32;
            for i in 0..3 {
                // Every edge has its twin: the fan plus hull simplices close the sphere.
                if let Some(&(u, _)) = edges.get(&(v[prev3(i)], v[next3(i)])) {
                    self.tn[t as usize][i] = u;
                }
            }
            for &x in v {
                if x != INF {
                    self.vtri[x as usize] = t;
                }
            }
            if v[2] != INF {
                self.num_finite += 1;
                self.last = t;
            }
        }
    }

    /// A new alive simplex (recycling a free slot in walking mode).
    pub(super) fn alloc(&mut self, v: [u32; 3], n: [u32; 3]) -> u32 {
        if let Some(t) = self.free.pop() {
            self.tv[t as usize] = v;
            self.tn[t as usize] = n;
            self.mark[t as usize] = ALIVE;
            return t;
        }
        let t = self.tv.len() as u32;
        self.tv.push(v);
        self.tn.push(n);
        self.mark.push(ALIVE);
        if self.dag.is_some() {
            let node = self.dag_node(v);
            if let Some(d) = self.dag.as_mut() {
                d.nodes.push(node);
                d.father.push(NONE);
                d.stepfather.push(NONE);
            }
        }
        t
    }

    /// Whether `p` is in conflict with simplex `t`: strictly inside its circumcircle; for an
    /// infinite simplex `(a, b, ∞)`, strictly left of `a → b` or inside the open segment.
    #[inline]
    pub(super) fn conflicts(&self, t: u32, p: Point2) -> bool {
        let [a, b, c] = self.tv[t as usize];
        if c == INF {
            self.conflicts_inf(a, b, p)
        } else if a == INF {
            self.conflicts_inf(b, c, p)
        } else if b == INF {
            self.conflicts_inf(c, a, p)
        } else {
            incircle(self.pt(a), self.pt(b), self.pt(c), p) == Sign::Positive
        }
    }

    #[inline]
    fn conflicts_inf(&self, a: u32, b: u32, p: Point2) -> bool {
        conflicts_half_plane(self.pt(a), self.pt(b), p)
    }

    /// The DAG node of a new simplex (copies of its points; visible edge first if infinite).
    fn dag_node(&self, v: [u32; 3]) -> super::DagNode {
        let k = v.iter().position(|&x| x == INF);
        let w = match k {
            Some(k) => [v[next3(k)], v[prev3(k)], v[next3(k)]],
            None => v,
        };
        super::DagNode {
            p: w.map(|x| self.pt(x)),
            sons: [NONE; 3],
            first_stepson: NONE,
            next_stepsibling: NONE,
            visit: 0,
            killer: ALIVE,
            infinite: k.is_some(),
        }
    }

    /// A finite alive simplex to start walking from.
    pub(super) fn walk_start(&self) -> u32 {
        let t = self.last;
        if t != NONE && self.is_alive(t) && self.is_finite(t) {
            return t;
        }
        (0..self.tv.len() as u32)
            .find(|&t| self.is_alive(t) && self.is_finite(t))
            .unwrap_or(NONE)
    }

    /// A finite start for a walk towards `p` of a query without locality: the nearest, in f64
    /// distance (a heuristic only: the walk that follows is exact), of about n^(1/3) sampled
    /// vertices and the last created triangle ("jump and walk", Mücke, Saias, Zhu 1996), for
    /// an expected O(n^(1/3)) location.
    pub(super) fn walk_start_near(&self, p: Point2) -> u32 {
        let last = self.walk_start();
        let n = self.points.len();
        if n < 512 || last == NONE {
            return last;
        }
        let d2 = |q: Point2| (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
        let [a, _, _] = self.tv[last as usize];
        let (mut best, mut best_d) = (a, d2(self.pt(a)));
        let m = (n as f64).cbrt() as usize;
        let stride = n / m.max(1);
        let mut v = stride / 2;
        while v < n {
            let d = d2(self.points[v]);
            if d < best_d {
                best = v as u32;
                best_d = d;
            }
            v += stride;
        }
        self.finite_at(best)
    }

    /// A finite simplex with vertex `v`: its stored simplex, or, for (a, b, ∞), the finite
    /// simplex across the visible edge.
    fn finite_at(&self, v: u32) -> u32 {
        let t = self.vtri[v as usize];
        if self.is_finite(t) {
            t
        } else {
            self.finite_across(t)
        }
    }

    /// The finite simplex across the visible edge of the infinite simplex `t`.
    fn finite_across(&self, t: u32) -> u32 {
        self.tn[t as usize][self.index_in(t, INF)]
    }

    /// Visibility walk from the finite simplex `start` towards `p` (orient2d per edge). It
    /// terminates on a Delaunay triangulation (Edelsbrunner; Devillers–Pion–Teillaud 2002).
    pub(super) fn walk(&self, start: u32, p: Point2) -> Walk {
        let mut t = start;
        let mut prev = NONE;
        let mut off = 0usize;
        let mut rng: u32 = 0x9E37_79B9 ^ start;
        loop {
            let v = self.tv[t as usize];
            let mut moved = false;
            for k in 0..3 {
                let i = (k + off) % 3;
                let nb = self.tn[t as usize][i];
                if nb == prev {
                    continue;
                }
                let (a, b) = (v[next3(i)], v[prev3(i)]);
                if orient2d(self.pt(a), self.pt(b), p) == Sign::Negative {
                    prev = t;
                    t = nb;
                    moved = true;
                    break;
                }
            }
            if !moved {
                for &x in &v {
                    if self.pt(x) == p {
                        return Walk::OnVertex(x);
                    }
                }
                return Walk::Inside(t);
            }
            if !self.is_finite(t) {
                return Walk::Outside(t);
            }
            // Stochastic choice of the first edge tested (Devillers–Pion–Teillaud): the walk
            // terminates with probability 1 even where the visibility order could cycle
            // (co-circular cells, where the lifted triangles are coplanar).
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            off = (rng % 3) as usize;
        }
    }

    /// Bowyer–Watson insertion from one simplex known to conflict with `p` (walking mode):
    /// the conflict region is collected by a breadth-first search (it is connected).
    pub(super) fn insert_from_seed(&mut self, p: Point2, seed: u32) -> u32 {
        let q = self.push_vertex(p);
        let mut cavity = std::mem::take(&mut self.cavity);
        cavity.clear();
        cavity.push(seed);
        self.mark[seed as usize] = q;
        // Simplices found not in conflict: the cavity boundary is short, and a repeated
        // exact-zero incircle (co-circular input) is the expensive case of the predicate.
        let mut rejected = std::mem::take(&mut self.new_tris);
        rejected.clear();
        let mut i = 0;
        while i < cavity.len() {
            let t = cavity[i];
            for j in 0..3 {
                let nb = self.tn[t as usize][j];
                if self.mark[nb as usize] == q || rejected.contains(&nb) {
                    continue;
                }
                if self.conflicts(nb, p) {
                    self.mark[nb as usize] = q;
                    cavity.push(nb);
                } else {
                    rejected.push(nb);
                }
            }
            i += 1;
        }
        self.new_tris = rejected;
        self.cavity = cavity;
        self.retriangulate(q);
        q
    }

    /// Algorithm 2: replaces the simplices of `self.cavity` (all marked killed by `q`) by the
    /// fan joining `q` to the boundary of their union; records the DAG relations when there
    /// is a DAG.
    pub(super) fn retriangulate(&mut self, q: u32) {
        let cavity = std::mem::take(&mut self.cavity);
        let mut new_tris = std::mem::take(&mut self.new_tris);
        new_tris.clear();
        if self.start_at.len() < self.points.len() + 1 {
            self.start_at.resize(self.points.len() + 1, NONE);
        }
        let slot = |v: u32| if v == INF { 0 } else { v as usize + 1 };
        if let Some(d) = self.dag.as_mut() {
            for &to in &cavity {
                d.nodes[to as usize].killer = q;
            }
        }
        for &to in &cavity {
            if self.is_finite(to) {
                self.num_finite -= 1;
            }
            for i in 0..3 {
                let nb = self.tn[to as usize][i];
                if self.mark[nb as usize] == q {
                    continue;
                }
                let v = self.tv[to as usize];
                let (a, b) = (v[next3(i)], v[prev3(i)]);
                let t = self.alloc([a, b, q], [NONE, NONE, nb]);
                let nbn = &mut self.tn[nb as usize];
                for x in nbn.iter_mut() {
                    if *x == to {
                        *x = t;
                        break;
                    }
                }
                self.start_at[slot(a)] = t;
                if let Some(d) = self.dag.as_mut() {
                    d.nodes[to as usize].sons[i] = t;
                    d.father[t as usize] = to;
                    d.stepfather[t as usize] = nb;
                    d.nodes[t as usize].next_stepsibling = d.nodes[nb as usize].first_stepson;
                    d.nodes[nb as usize].first_stepson = t;
                }
                new_tris.push(t);
            }
        }
        for &t in &new_tris {
            let [a, b, _] = self.tv[t as usize];
            let s = self.start_at[slot(b)];
            self.tn[t as usize][0] = s;
            self.tn[s as usize][1] = t;
            if a != INF {
                self.vtri[a as usize] = t;
            }
            if b != INF {
                self.vtri[b as usize] = t;
                if a != INF {
                    self.num_finite += 1;
                    self.last = t;
                }
            }
        }
        // q's incident simplex: prefer a finite one.
        self.vtri[q as usize] = self.last;
        if self.dag.is_none() {
            for &to in &cavity {
                self.mark[to as usize] = FREE;
                self.free.push(to);
            }
        }
        self.cavity = cavity;
        self.new_tris = new_tris;
    }

    /// Exact location by a walk from the last created triangle.
    pub(super) fn locate_point(&self, p: Point2) -> Location {
        if self.points.is_empty() {
            return Location::Empty;
        }
        if self.is_collinear() {
            let n = self.chain.len();
            if let Ok(i) = self
                .chain
                .binary_search_by(|&w| lex_cmp2(self.points[w as usize], p))
            {
                return Location::OnVertex(VertexId(self.chain[i]));
            }
            if n >= 2 {
                let (a, b) = (self.pt(self.chain[0]), self.pt(self.chain[n - 1]));
                if orient2d(a, b, p) == Sign::Zero {
                    let i = self
                        .chain
                        .partition_point(|&w| lex_cmp2(self.points[w as usize], p).is_lt());
                    if i > 0 && i < n {
                        return Location::OnEdge(
                            VertexId(self.chain[i - 1]),
                            VertexId(self.chain[i]),
                        );
                    }
                }
            }
            return Location::OutsideHull;
        }
        self.locate_walking(p, self.walk_start_near(p)).0
    }

    /// [`locate_point`](Self::locate_point) with the walk started at `hint` when it is a live
    /// finite triangle; also returns the finite triangle the walk ended in (or beside), a hint
    /// for a nearby query.
    pub(super) fn locate_point_from(&self, p: Point2, hint: u32) -> (Location, u32) {
        if self.points.is_empty() || self.is_collinear() {
            return (self.locate_point(p), NONE);
        }
        let start =
            if (hint as usize) < self.tv.len() && self.is_alive(hint) && self.is_finite(hint) {
                hint
            } else {
                self.walk_start_near(p)
            };
        self.locate_walking(p, start)
    }

    fn locate_walking(&self, p: Point2, start: u32) -> (Location, u32) {
        match self.walk(start, p) {
            Walk::OnVertex(v) => (Location::OnVertex(VertexId(v)), self.finite_at(v)),
            Walk::Outside(t) => (Location::OutsideHull, self.finite_across(t)),
            Walk::Inside(t) => {
                let v = self.tv[t as usize];
                for i in 0..3 {
                    let (a, b) = (v[next3(i)], v[prev3(i)]);
                    if orient2d(self.pt(a), self.pt(b), p) == Sign::Zero {
                        return (Location::OnEdge(VertexId(a), VertexId(b)), t);
                    }
                }
                (Location::InTriangle(TriangleId(t)), t)
            }
        }
    }
}
