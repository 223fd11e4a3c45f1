//! The Delone tree: randomised incremental 2D Delaunay ("Delone") triangulation on the
//! Boissonnat–Teillaud history DAG (thesis §4.3.6, Algorithms 1–3; SPEC.md §3), with its
//! Voronoi dual (thesis Table 4.1).
//!
//! Abbreviations: DAG = directed acyclic graph (the history of all simplices ever created);
//! DT = Delone triangle, DE = Delone edge, DV = Delone vertex; VV / VE / VR = Voronoi vertex,
//! edge, region (Table 4.1); BRIO = biased randomised insertion order (Amenta, Choi, Rote 2003).
//!
//! # Contract
//!
//! * Vertex ids are dense: the i-th distinct inserted point gets `VertexId(i)`; a duplicate
//!   insertion returns the existing id.
//! * `TriangleId`s name the current (alive, finite) triangles; they are valid until the next
//!   insertion. They are *not* dense: they index the internal simplex store, which also holds
//!   the dead simplices of the history DAG and the infinite simplices. Every id is below
//!   [`DeloneTree::triangle_id_bound`], so per-triangle side tables can be sized by it.
//! * Triangles are counter-clockwise. `neighbor(t, i)` is the triangle across the edge opposite
//!   the i-th vertex of `t` (None on the convex hull).
//!
//! # Design
//!
//! **Simplex store.** One structure of arrays indexed by a `u32` simplex id: the three vertices
//! (counter-clockwise; the infinite vertex `∞` is the id `u32::MAX`), the three neighbours
//! (neighbour `i` is across the edge opposite vertex `i`) and a mark: alive, or the id of the
//! vertex that killed the simplex (the thesis's "killed by" mark). The convex hull is closed by
//! *infinite simplices* `t_ij∞` (§4.3.6): `(i, j, ∞)` stored counter-clockwise has the visible
//! edge `i → j`, with the finite triangulation to its right; its "circumcircle" degenerates to
//! the line through `i, j`, so `q` conflicts with it iff `q` lies strictly left of `i → j`, or on
//! the line strictly inside the segment `(i, j)` (the open segment belongs to the open disc of
//! the finite triangle on the other side, keeping the conflict region connected).
//!
//! **Conflicts.** A point strictly inside a circumcircle conflicts; a point *on* a circumcircle
//! does not (SPEC.md §3), so co-circular input (integer grids) never creates a zero-area
//! triangle or an ambiguous cavity. The conflict region of a non-duplicate point is non-empty
//! and star-shaped from the point; it is replaced by the fan joining the point to its boundary
//! (Algorithm 2, Bowyer–Watson). Every decision is `orient2d` or `incircle` of
//! `crate::predicates`, or an exact comparison of input coordinates (the order of collinear
//! points).
//!
//! **History DAG** (`dag.rs`, Algorithms 1 and 3). Every simplex created by inserting `q` from
//! the boundary edge `e_ij` of the conflict region has one *father* (the killed simplex that had
//! `e_ij`) and one *stepfather* (the surviving simplex across `e_ij`); it is the *son* of its
//! father through edge `e_ij` and a *stepson* of its stepfather. A DAG node is one record (about
//! one cache line) holding copies of the simplex's points, its sons as a fixed `[u32; 3]` (at
//! most one son per edge), the head of its stepson list and its link in its stepfather's list
//! (intrusive linked lists: no per-node allocation), the visited stamp of Algorithm 1 and the
//! killed-by mark; father and stepfather live in side arrays that location never reads.
//!
//! Location is the depth-first traversal of Algorithm 1 from the root's sons (explicit stack,
//! per-query stamp, stepson lists walked lazily with a prefetch hint) *stopped at the first
//! alive simplex in conflict*; the rest of the affected set `T_o` is collected from it through
//! the current adjacency (the conflict region is connected), which yields exactly the set the
//! full traversal would, at about a third of the DAG visits. The full Algorithm 1 is kept
//! ([`DeloneTree::new_full_dag`]) and the tests check that both give the same triangulations.
//!
//! **Insertion order.** [`DeloneTree::from_points`] inserts in a BRIO (below), a randomised
//! order for which Amenta, Choi and Rote (2003) prove the expected O(n log n) bound of the
//! randomised incremental construction with a history DAG; it keeps consecutive queries in
//! nearby, recently used DAG nodes (measured 4× faster than a uniform order on 10^5 points,
//! where each DAG visit is a cache miss). [`DeloneTree::from_points_uniform`] is the textbook
//! uniformly random order. Both are seeded (deterministic).
//!
//! **Degenerate start.** Algorithm 3 needs a first non-degenerate triangle. Until the first
//! point off the line arrives, the distinct points are kept as a chain sorted along their common
//! line (0, 1, 2 or more collinear points; the Delone edges are consecutive chain points, the
//! Voronoi edges parallel lines). The first point off the line is joined to the whole chain (a
//! fan, which is Delaunay because the chain points are collinear) and those triangles with their
//! infinite simplices become the root's sons.
//!
//! **Bulk path** (`bulk.rs`, [`DeloneTree::bulk_load`]). No DAG: the points are put in a BRIO
//! (each point in a random round by a seeded hash, round sizes growing by a factor 8, each
//! round sorted along a Hilbert curve on a 2^16 × 2^16 grid over the bounding box: one sort of
//! 64-bit keys; the order is a heuristic and decides nothing topological) and each point is
//! located by a visibility walk (orient2d per edge, Devillers–Pion–Teillaud 2002) from the last
//! created triangle, then inserted by the same conflict-region replacement, the region found by
//! a breadth-first search. Dead simplices are recycled through a free list, so the store stays
//! at about `2n` simplices of 28 bytes. A tree built this way keeps inserting by walking.
//!
//! **Queries.** Each vertex remembers one incident alive simplex; turning around it gives its
//! star, so `edge(a, b)` is O(degree) = O(1) expected. [`DeloneTree::locate`], a lone
//! insertion in walking mode and the duplicate lookup of the DAG mode walk from the nearest
//! (f64 distance, a heuristic) of about n^(1/3) sampled vertices ("jump and walk").
//!
//! **Measured** (release, 10^6 uniform random points, user time on the shared 2-core machine,
//! same run): bulk path 0.47–0.55 s vs spade `bulk_load` 0.70–0.77 s, peak RSS 119 MB vs 166
//! MB; Delone tree (`from_points`) 1.8–2.3 s vs spade incremental insert with its hierarchy
//! 8.6 s (peak RSS 766 MB: the DAG keeps about 6.2n nodes of 80 bytes).
//!
//! **Refused input.** Coordinates outside `predicates::EXACT_RANGE` (or non-finite) are refused
//! before anything is touched; the structure is unchanged.

mod bulk;
mod core;
mod dag;
mod validity;
mod voronoi;

pub use voronoi::{Voronoi, VoronoiEdge, VoronoiEdgeKind, VoronoiRegion, VoronoiVertex};

use crate::predicates::{Point2, PredicateError};
use thiserror::Error;

/// A vertex of the triangulation (index into [`DeloneTree::points`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VertexId(pub u32);

/// A current finite triangle; valid until the next insertion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TriangleId(pub u32);

impl VertexId {
    #[inline]
    pub fn idx(self) -> usize {
        self.0 as usize
    }
}
impl TriangleId {
    #[inline]
    pub fn idx(self) -> usize {
        self.0 as usize
    }
}

/// Refused insertion; the triangulation is left unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeloneError {
    #[error("point {index} ({x}, {y}): {source}")]
    BadCoordinate {
        index: usize,
        x: f64,
        y: f64,
        #[source]
        source: PredicateError,
    },
    #[error("too many vertices (the limit is {limit})")]
    TooManyVertices { limit: usize },
}

/// A failed invariant found by [`DeloneTree::is_valid`].
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid Delone tree: {0}")]
pub struct ValidityError(pub String);

/// Where a query point lies in the current triangulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// No vertex yet.
    Empty,
    /// Coincides with an existing vertex.
    OnVertex(VertexId),
    /// In the relative interior of the Delone edge `(a, b)`.
    OnEdge(VertexId, VertexId),
    /// Strictly inside a finite triangle.
    InTriangle(TriangleId),
    /// Outside the convex hull (or off the line while all points are collinear).
    OutsideHull,
}

/// One Delone edge with the triangles on either side: `left` is the triangle to the left of the
/// directed edge `a → b` as asked, `right` the one to its right; `None` beyond the hull.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeRef {
    pub a: VertexId,
    pub b: VertexId,
    pub left: Option<TriangleId>,
    pub right: Option<TriangleId>,
}

/// The infinite vertex `∞` (also "no simplex" in neighbour / son links).
pub(crate) const INF: u32 = u32::MAX;
/// No simplex.
pub(crate) const NONE: u32 = u32::MAX;
/// Mark of an alive simplex (otherwise the mark is the id of its killer, or [`FREE`]).
pub(crate) const ALIVE: u32 = u32::MAX;
/// Mark of a recycled slot (bulk mode only).
pub(crate) const FREE: u32 = u32::MAX - 1;
/// Maximal number of vertices: keeps every vertex and simplex id below the reserved values.
pub const MAX_VERTICES: usize = 1 << 28;

/// One node of the history DAG: a simplex ever created, with the data Algorithm 1 reads kept
/// together (one cache line and a half), including copies of its points so that the conflict
/// test touches no other memory.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DagNode {
    /// The points of the simplex; for an infinite simplex `(a, b, ∞)` its visible edge `a, b`.
    pub(crate) p: [Point2; 3],
    /// Son through edge i (created on edge i when this simplex was killed), or NONE.
    pub(crate) sons: [u32; 3],
    /// Head of the stepson list (intrusive, linked through `next_stepsibling`).
    pub(crate) first_stepson: u32,
    /// Next stepson of this node's stepfather.
    pub(crate) next_stepsibling: u32,
    /// Visited stamp of Algorithm 1.
    pub(crate) visit: u32,
    /// ALIVE or the id of the killer vertex.
    pub(crate) killer: u32,
    pub(crate) infinite: bool,
}

/// The history DAG of the Delone tree (absent on a bulk-built tree), indexed by simplex id.
#[derive(Clone, Debug, Default)]
pub(crate) struct Dag {
    pub(crate) nodes: Vec<DagNode>,
    /// The father (killed simplex that had the creation edge) of each node.
    pub(crate) father: Vec<u32>,
    /// The stepfather (surviving simplex across the creation edge) of each node.
    pub(crate) stepfather: Vec<u32>,
    pub(crate) query: u32,
    /// The root's sons (the first triangulation).
    pub(crate) root_sons: Vec<u32>,
    pub(crate) stack: Vec<u32>,
}

/// The Delone tree.
#[derive(Clone, Debug)]
pub struct DeloneTree {
    points: Vec<Point2>,
    /// Collinear stage: the distinct points sorted lexicographically (= along their line),
    /// while there is no triangle yet.
    chain: Vec<u32>,
    /// Vertices of each simplex, counter-clockwise.
    tv: Vec<[u32; 3]>,
    /// Neighbour across the edge opposite vertex i.
    tn: Vec<[u32; 3]>,
    /// ALIVE, FREE or the killer's vertex id.
    mark: Vec<u32>,
    /// Recycled slots (bulk mode).
    free: Vec<u32>,
    /// One alive simplex incident to each vertex.
    vtri: Vec<u32>,
    num_finite: usize,
    /// A recently created alive finite simplex (walk start).
    last: u32,
    dag: Option<Dag>,
    /// Run Algorithm 1 in full (every affected simplex found in the DAG) instead of stopping
    /// at the first one; for tests cross-checking both.
    full_localize: bool,
    /// Insertions come in a spatially coherent order (bulk loading): walk from the last
    /// triangle instead of jumping to a sampled vertex first.
    coherent: bool,
    // Scratch buffers of an insertion.
    cavity: Vec<u32>,
    new_tris: Vec<u32>,
    start_at: Vec<u32>,
}

impl Default for DeloneTree {
    fn default() -> Self {
        Self::new()
    }
}

#[inline]
pub(crate) fn next3(i: usize) -> usize {
    if i == 2 { 0 } else { i + 1 }
}
#[inline]
pub(crate) fn prev3(i: usize) -> usize {
    if i == 0 { 2 } else { i - 1 }
}

impl DeloneTree {
    /// An empty triangulation (random insertion order seed 0 for the bulk helpers).
    pub fn new() -> Self {
        Self::with_mode(true)
    }
    /// An empty triangulation without history DAG: insertions locate by walking (the mode of
    /// [`bulk_load`](Self::bulk_load)).
    pub fn new_walking() -> Self {
        Self::with_mode(false)
    }
    fn with_mode(dag: bool) -> Self {
        DeloneTree {
            points: Vec::new(),
            chain: Vec::new(),
            tv: Vec::new(),
            tn: Vec::new(),
            mark: Vec::new(),
            free: Vec::new(),
            vtri: Vec::new(),
            num_finite: 0,
            last: NONE,
            dag: if dag { Some(Dag::default()) } else { None },
            full_localize: false,
            coherent: false,
            cavity: Vec::new(),
            new_tris: Vec::new(),
            start_at: Vec::new(),
        }
    }
    /// An empty Delone tree whose insertions run Algorithm 1 in full: every affected simplex
    /// is found by the DAG traversal (the default stops at the first one and collects the
    /// rest by adjacency; both give the same triangulation).
    pub fn new_full_dag() -> Self {
        let mut t = Self::with_mode(true);
        t.full_localize = true;
        t
    }
    /// Whether this tree keeps the history DAG (built by [`new`](Self::new) /
    /// [`from_points`](Self::from_points)) or locates by walking
    /// ([`bulk_load`](Self::bulk_load)).
    pub fn has_dag(&self) -> bool {
        self.dag.is_some()
    }
    /// Triangulates `points` inserted one by one in a random order (fixed seed: deterministic)
    /// into a Delone tree (history DAG). Returns the vertex id of each input point (duplicates
    /// share ids). Vertex ids follow the insertion order, not the input order: map through the
    /// returned vector.
    ///
    /// The order is a BRIO (biased randomised insertion order: random rounds, each sorted
    /// along a Hilbert curve). Amenta, Choi and Rote (2003) prove that it keeps the expected
    /// O(n log n) cost of randomised incremental construction with a history DAG, while
    /// consecutive points locate through nearby, recently used DAG nodes (about 4× faster
    /// than a uniformly random order on 10^5 points, where every DAG visit is a cache miss).
    /// [`from_points_uniform`](Self::from_points_uniform) is the textbook uniform order.
    pub fn from_points(points: &[Point2]) -> Result<(Self, Vec<VertexId>), DeloneError> {
        Self::check_all(points)?;
        let order = bulk::brio_order(points, 0);
        Self::build_dag(points, order)
    }
    /// [`from_points`](Self::from_points) with a uniformly random insertion order (seeded
    /// Fisher–Yates shuffle, deterministic).
    pub fn from_points_uniform(points: &[Point2]) -> Result<(Self, Vec<VertexId>), DeloneError> {
        Self::check_all(points)?;
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        bulk::shuffle(&mut order, 0);
        Self::build_dag(points, order)
    }
    fn build_dag(points: &[Point2], order: Vec<u32>) -> Result<(Self, Vec<VertexId>), DeloneError> {
        let mut t = Self::new();
        t.reserve(points.len());
        Self::insert_in_order(t, points, order)
    }
    /// Same result kind as [`from_points`](Self::from_points), built by the fast bulk path.
    pub fn bulk_load(points: &[Point2]) -> Result<(Self, Vec<VertexId>), DeloneError> {
        Self::check_all(points)?;
        let order = bulk::brio_order(points, 0);
        let mut t = Self::new_walking();
        t.reserve(points.len());
        Self::insert_in_order(t, points, order)
    }
    /// Inserts `points` in `order` (gathered first into one sequential array: the gather's
    /// cache misses overlap, the insertion loop's would not).
    ///
    /// The collinear start keeps a sorted chain (O(k) per insertion), so the order is adjusted
    /// to keep it short: the first point off the line of the first two distinct points is moved
    /// right after them, and input that is collinear throughout is inserted in sorted order
    /// (each chain insertion at the end). Deterministic, and no decision depends on it.
    fn insert_in_order(
        mut t: Self,
        points: &[Point2],
        mut order: Vec<u32>,
    ) -> Result<(Self, Vec<VertexId>), DeloneError> {
        if t.is_collinear() {
            Self::shorten_collinear_start(points, &mut order);
        }
        let sorted: Vec<Point2> = order.iter().map(|&i| points[i as usize]).collect();
        let mut out = Vec::with_capacity(points.len());
        t.coherent = true;
        for &p in &sorted {
            out.push(t.insert(p)?);
        }
        t.coherent = false;
        drop(sorted);
        let mut ids = vec![VertexId(0); points.len()];
        for (&i, &v) in order.iter().zip(&out) {
            ids[i as usize] = v;
        }
        Ok((t, ids))
    }
    fn shorten_collinear_start(points: &[Point2], order: &mut [u32]) {
        use crate::predicates::{Sign, lex_cmp2, orient2d};
        let pt = |k: usize| {
            let p = points[order[k] as usize];
            Point2::new(p.x + 0.0, p.y + 0.0)
        };
        let Some(j) = (1..order.len()).find(|&k| pt(k) != pt(0)) else {
            return;
        };
        let (a, b) = (pt(0), pt(j));
        match (j + 1..order.len()).find(|&k| orient2d(a, b, pt(k)) != Sign::Zero) {
            Some(k) => order[j + 1..=k].rotate_right(1),
            None => order.sort_by(|&u, &v| {
                let (p, q) = (points[u as usize], points[v as usize]);
                lex_cmp2(
                    Point2::new(p.x + 0.0, p.y + 0.0),
                    Point2::new(q.x + 0.0, q.y + 0.0),
                )
                .then(u.cmp(&v))
            }),
        }
    }
    fn check_all(points: &[Point2]) -> Result<(), DeloneError> {
        if points.len() > MAX_VERTICES {
            return Err(DeloneError::TooManyVertices {
                limit: MAX_VERTICES,
            });
        }
        for (index, p) in points.iter().enumerate() {
            crate::predicates::check_point2(*p).map_err(|source| DeloneError::BadCoordinate {
                index,
                x: p.x,
                y: p.y,
                source,
            })?;
        }
        Ok(())
    }
    /// Inserts one point; returns the existing id for a duplicate. Exact for admissible input
    /// (`predicates::EXACT_RANGE`); refuses anything else leaving the structure unchanged.
    pub fn insert(&mut self, p: Point2) -> Result<VertexId, DeloneError> {
        crate::predicates::check_point2(p).map_err(|source| DeloneError::BadCoordinate {
            index: self.points.len(),
            x: p.x,
            y: p.y,
            source,
        })?;
        if self.points.len() >= MAX_VERTICES {
            return Err(DeloneError::TooManyVertices {
                limit: MAX_VERTICES,
            });
        }
        // −0.0 becomes +0.0 (exact; `lex_cmp2` orders them apart, `==` does not).
        let p = Point2::new(p.x + 0.0, p.y + 0.0);
        Ok(VertexId(self.insert_point(p)))
    }
    pub fn num_vertices(&self) -> usize {
        self.points.len()
    }
    pub fn point(&self, v: VertexId) -> Point2 {
        self.points[v.idx()]
    }
    pub fn points(&self) -> &[Point2] {
        &self.points
    }
    /// Number of current finite triangles.
    pub fn num_triangles(&self) -> usize {
        self.num_finite
    }
    /// An upper bound (exclusive) of every [`TriangleId`], for side tables.
    pub fn triangle_id_bound(&self) -> usize {
        self.tv.len()
    }
    /// Whether all points inserted so far are collinear (0, 1, 2 or more points, no triangle).
    pub fn is_collinear(&self) -> bool {
        self.tv.is_empty()
    }
    /// The current finite triangles.
    pub fn triangles(&self) -> impl Iterator<Item = TriangleId> + '_ {
        (0..self.tv.len() as u32)
            .filter(move |&t| self.is_alive(t) && self.is_finite(t))
            .map(TriangleId)
    }
    /// The vertices of `t`, counter-clockwise.
    pub fn triangle(&self, t: TriangleId) -> [VertexId; 3] {
        let [a, b, c] = self.tv[t.idx()];
        [VertexId(a), VertexId(b), VertexId(c)]
    }
    /// The triangle across the edge of `t` opposite its i-th vertex (None on the hull).
    pub fn neighbor(&self, t: TriangleId, i: usize) -> Option<TriangleId> {
        let n = self.tn[t.idx()][i];
        self.finite_id(n)
    }
    /// The Delone edge `(a, b)` if it exists. O(1) expected.
    pub fn edge(&self, a: VertexId, b: VertexId) -> Option<EdgeRef> {
        if a == b || a.idx() >= self.points.len() || b.idx() >= self.points.len() {
            return None;
        }
        if self.is_collinear() {
            let pa = self.chain_pos(a.0)?;
            let pb = self.chain_pos(b.0)?;
            return (pa.abs_diff(pb) == 1).then_some(EdgeRef {
                a,
                b,
                left: None,
                right: None,
            });
        }
        let start = self.vtri[a.idx()];
        let mut t = start;
        loop {
            let i = self.index_in(t, a.0);
            if self.tv[t as usize][next3(i)] == b.0 {
                let right = self.tn[t as usize][prev3(i)];
                return Some(EdgeRef {
                    a,
                    b,
                    left: self.finite_id(t),
                    right: self.finite_id(right),
                });
            }
            t = self.tn[t as usize][next3(i)];
            if t == start {
                return None;
            }
        }
    }
    /// Every Delone edge once, as `(a, b)` with `a < b`.
    pub fn edges(&self) -> Vec<(VertexId, VertexId)> {
        if self.is_collinear() {
            return self
                .chain
                .windows(2)
                .map(|w| (VertexId(w[0].min(w[1])), VertexId(w[0].max(w[1]))))
                .collect();
        }
        let mut out = Vec::with_capacity(self.num_finite * 3 / 2 + 4);
        for t in 0..self.tv.len() {
            if self.mark[t] != ALIVE {
                continue;
            }
            let v = self.tv[t];
            for i in 0..3 {
                let (a, b) = (v[next3(i)], v[prev3(i)]);
                // Each finite edge once: from the side where a < b (∞ = u32::MAX never is).
                if a < b && b != INF {
                    out.push((VertexId(a), VertexId(b)));
                }
            }
        }
        out
    }
    /// The finite triangles incident to `v`, counter-clockwise around `v`.
    pub fn vertex_triangles(&self, v: VertexId) -> Vec<TriangleId> {
        self.star(v)
            .into_iter()
            .filter_map(|(t, _)| self.finite_id(t))
            .collect()
    }
    /// The Delone neighbours of `v`, counter-clockwise around `v`.
    pub fn vertex_neighbors(&self, v: VertexId) -> Vec<VertexId> {
        if self.is_collinear() {
            let Some(p) = self.chain_pos(v.0) else {
                return Vec::new();
            };
            let mut out = Vec::new();
            if p > 0 {
                out.push(VertexId(self.chain[p - 1]));
            }
            if p + 1 < self.chain.len() {
                out.push(VertexId(self.chain[p + 1]));
            }
            return out;
        }
        self.star(v)
            .into_iter()
            .filter(|&(_, w)| w != INF)
            .map(|(_, w)| VertexId(w))
            .collect()
    }
    /// The convex hull, counter-clockwise, without collinear repetitions removed: every vertex
    /// on the hull boundary is listed (hull edges are Delone edges). While all points are
    /// collinear the hull is degenerate and the chain of points sorted along their line is
    /// returned.
    pub fn convex_hull(&self) -> Vec<VertexId> {
        if self.is_collinear() {
            return self.chain.iter().map(|&v| VertexId(v)).collect();
        }
        self.hull_cycle().into_iter().map(VertexId).collect()
    }
    /// Exact point location.
    pub fn locate(&self, p: Point2) -> Location {
        if crate::predicates::check_point2(p).is_err() {
            // Not admissible: not a point of the triangulation's domain.
            return Location::OutsideHull;
        }
        self.locate_point(Point2::new(p.x + 0.0, p.y + 0.0))
    }
    /// Exact point location of a sequence of queries: the walk starts at `hint`, the hint
    /// returned by the previous call (`None` the first time), so nearby queries in turn (for
    /// example in [`hilbert_order`](Self::hilbert_order)) each walk a short way; the result is
    /// the same as [`locate`](Self::locate)'s. The hint is only valid for the tree as it was
    /// (an insertion may free its triangle: it is then ignored).
    pub fn locate_from(
        &self,
        p: Point2,
        hint: Option<TriangleId>,
    ) -> (Location, Option<TriangleId>) {
        if crate::predicates::check_point2(p).is_err() {
            return (Location::OutsideHull, hint);
        }
        let (loc, t) = self.locate_point_from(
            Point2::new(p.x + 0.0, p.y + 0.0),
            hint.map_or(u32::MAX, |t| t.0),
        );
        (loc, (t != u32::MAX).then_some(TriangleId(t)))
    }
    /// The indices of `points` along a Hilbert curve over their bounding box (a query order
    /// for [`locate_from`](Self::locate_from); a heuristic for speed only).
    pub fn hilbert_order(points: &[Point2]) -> Vec<u32> {
        bulk::hilbert_order(points)
    }
    /// Exact structural and empty-circle check (SPEC.md §3).
    pub fn is_valid(&self) -> Result<(), ValidityError> {
        self.check_valid()
    }
    /// The Voronoi dual (thesis Table 4.1).
    pub fn voronoi(&self) -> Voronoi {
        voronoi::build(self)
    }

    // ---- small internal helpers ----

    #[inline]
    fn is_alive(&self, t: u32) -> bool {
        self.mark[t as usize] == ALIVE
    }
    #[inline]
    fn is_finite(&self, t: u32) -> bool {
        let v = self.tv[t as usize];
        v[0] != INF && v[1] != INF && v[2] != INF
    }
    #[inline]
    fn finite_id(&self, t: u32) -> Option<TriangleId> {
        (t != NONE && self.is_finite(t)).then_some(TriangleId(t))
    }
    #[inline]
    fn index_in(&self, t: u32, v: u32) -> usize {
        let tv = self.tv[t as usize];
        if tv[0] == v {
            0
        } else if tv[1] == v {
            1
        } else {
            2
        }
    }
    fn chain_pos(&self, v: u32) -> Option<usize> {
        let p = *self.points.get(v as usize)?;
        let i = self
            .chain
            .binary_search_by(|&w| crate::predicates::lex_cmp2(self.points[w as usize], p))
            .ok()?;
        (self.chain[i] == v).then_some(i)
    }
    /// The alive simplices around `v`, counter-clockwise, each with the vertex following `v`
    /// in it; starts right after the infinite simplex for a hull vertex (so that the finite
    /// ones are contiguous).
    fn star(&self, v: VertexId) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        if self.is_collinear() || v.idx() >= self.points.len() {
            return out;
        }
        let start = self.vtri[v.idx()];
        let mut t = start;
        loop {
            let i = self.index_in(t, v.0);
            out.push((t, self.tv[t as usize][next3(i)]));
            t = self.tn[t as usize][next3(i)];
            if t == start {
                break;
            }
        }
        // A hull vertex has two consecutive infinite simplices in its star: start after the
        // second one, so that the finite triangles come out contiguous.
        if let Some(k) = out.iter().position(|&(t, _)| !self.is_finite(t)) {
            let n = out.len();
            let mut j = k;
            while !self.is_finite(out[(j + 1) % n].0) && (j + 1) % n != k {
                j = (j + 1) % n;
            }
            out.rotate_left((j + 1) % n);
        }
        out
    }
    /// The convex hull cycle read from the infinite simplices (triangulated stage).
    fn hull_cycle(&self) -> Vec<u32> {
        // An infinite simplex: start from any alive one.
        let Some(start) =
            (0..self.tv.len() as u32).find(|&t| self.is_alive(t) && !self.is_finite(t))
        else {
            return Vec::new();
        };
        let mut out = Vec::new();
        let mut t = start;
        loop {
            let k = self.index_in(t, INF);
            let a = self.tv[t as usize][next3(k)];
            // (a, b, ∞) has visible edge a → b: the hull, counter-clockwise, runs b → a, and
            // the next hull edge a → c belongs to the infinite simplex (c, a, ∞) across the
            // edge (∞, a), i.e. opposite b.
            out.push(a);
            t = self.tn[t as usize][prev3(k)];
            if t == start || out.len() > self.tv.len() {
                break;
            }
        }
        out
    }
}
