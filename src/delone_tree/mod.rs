//! The Delone tree: randomised incremental 2D Delaunay ("Delone") triangulation on the
//! Boissonnat–Teillaud history DAG (thesis §4.3.6, Algorithms 1–3; SPEC.md §3), with its
//! Voronoi dual (thesis Table 4.1).
//!
//! API CONTRACT (stub written by the integrator; the implementation fills it in and may add to
//! it, but the signatures below are what `psm`, `psm::jvd`, tests and benches rely on).
//!
//! * Vertex ids are dense: the i-th distinct inserted point gets `VertexId(i)`; a duplicate
//!   insertion returns the existing id.
//! * `TriangleId`s name the current (alive, finite) triangles; they are valid until the next
//!   insertion.
//! * Triangles are counter-clockwise. `neighbor(t, i)` is the triangle across the edge opposite
//!   the i-th vertex of `t` (None on the convex hull).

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

/// The Delone tree.
#[derive(Clone, Debug, Default)]
pub struct DeloneTree {
    points: Vec<Point2>,
}

impl DeloneTree {
    /// An empty triangulation (random insertion order seed 0 for the bulk helpers).
    pub fn new() -> Self {
        todo!()
    }
    /// Triangulates `points` inserted one by one in a random order (fixed seed: deterministic).
    /// Returns the vertex id of each input point (duplicates share ids).
    pub fn from_points(points: &[Point2]) -> Result<(Self, Vec<VertexId>), DeloneError> {
        let _ = points;
        todo!()
    }
    /// Same result kind as [`from_points`](Self::from_points), built by the fast bulk path.
    pub fn bulk_load(points: &[Point2]) -> Result<(Self, Vec<VertexId>), DeloneError> {
        let _ = points;
        todo!()
    }
    /// Inserts one point; returns the existing id for a duplicate. Exact for admissible input
    /// (`predicates::EXACT_RANGE`); refuses anything else leaving the structure unchanged.
    pub fn insert(&mut self, p: Point2) -> Result<VertexId, DeloneError> {
        let _ = p;
        todo!()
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
        todo!()
    }
    /// The current finite triangles.
    pub fn triangles(&self) -> impl Iterator<Item = TriangleId> + '_ {
        std::iter::empty()
    }
    /// The vertices of `t`, counter-clockwise.
    pub fn triangle(&self, t: TriangleId) -> [VertexId; 3] {
        let _ = t;
        todo!()
    }
    /// The triangle across the edge of `t` opposite its i-th vertex (None on the hull).
    pub fn neighbor(&self, t: TriangleId, i: usize) -> Option<TriangleId> {
        let _ = (t, i);
        todo!()
    }
    /// The Delone edge `(a, b)` if it exists. O(1) expected.
    pub fn edge(&self, a: VertexId, b: VertexId) -> Option<EdgeRef> {
        let _ = (a, b);
        todo!()
    }
    /// Every Delone edge once, as `(a, b)` with `a < b`.
    pub fn edges(&self) -> Vec<(VertexId, VertexId)> {
        todo!()
    }
    /// The finite triangles incident to `v`, counter-clockwise around `v`.
    pub fn vertex_triangles(&self, v: VertexId) -> Vec<TriangleId> {
        let _ = v;
        todo!()
    }
    /// The Delone neighbours of `v`, counter-clockwise around `v`.
    pub fn vertex_neighbors(&self, v: VertexId) -> Vec<VertexId> {
        let _ = v;
        todo!()
    }
    /// The convex hull, counter-clockwise, without collinear repetitions removed: every vertex
    /// on the hull boundary is listed (hull edges are Delone edges).
    pub fn convex_hull(&self) -> Vec<VertexId> {
        todo!()
    }
    /// Exact point location.
    pub fn locate(&self, p: Point2) -> Location {
        let _ = p;
        todo!()
    }
    /// Exact structural and empty-circle check (SPEC.md §3).
    pub fn is_valid(&self) -> Result<(), ValidityError> {
        todo!()
    }
}
