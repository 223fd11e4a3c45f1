//! Internal / external classification of a level's Delone triangles, the Voronoi skeletons and
//! the internal points (thesis §5.3, §5.3.1, Algorithm 6; SPEC.md §4 item 3).
//!
//! Abbreviations: IVS — internal Voronoi skeleton (Voronoi edges whose dual Delone edge is
//! shared by two internal triangles); EVS — external Voronoi skeleton (likewise with external
//! triangles, plus the Voronoi rays of hull edges that are not contour edges). IR / ER —
//! internal / external region (the solid of the level and its complement).
//!
//! # Classification (condition 1)
//! With condition 0/1 satisfied every contour edge is a Delone edge, so the triangles split
//! into regions bounded by contour edges. [`classify`] decides each triangle exactly and
//! combinatorially: a flood fill from the convex hull (outside is external) that keeps the side
//! across non-contour edges and flips it across contour edges (the parity of the number of
//! contours around the triangle). It then checks the result against the orientation of the
//! contours (material to the left of each directed contour edge, as given by the nesting forest:
//! outer walls counter-clockwise, inner walls clockwise) and reports any disagreement.
//!
//! # Voronoi vertices
//! A Voronoi vertex is the circumcenter of its Delone triangle: an f64 construction (computed
//! in double-double arithmetic, rounded once) used only as a candidate internal point, never in
//! a decision about the level it comes from. An "EVS vertex" here is the Voronoi vertex of any
//! external triangle (design choice: the thesis's "vertices belonging to the EVS"; an external
//! triangle bounded by three contour edges has no EVS edge but its circumcenter is still in ER
//! under condition 2, so it is kept).
//!
//! # Internal points (Algorithm 6)
//! A candidate point (an EVS vertex of the adjacent level, rounded) is an internal point of this
//! level iff it lies strictly inside this level's solid: decided exactly by locating it in this
//! level's Delone tree and reading the classification of the triangle (a point on a contour edge
//! or on a vertex is not strictly inside and is skipped, counted). The accepted points are
//! inserted and then the conditions are established again (§6.1).

use crate::delone_tree::{DeloneTree, TriangleId, VertexId};
use crate::predicates::Point2;
use crate::psm::conditions::{ConditionError, ConditionStats};
use std::collections::HashMap;
use thiserror::Error;

/// The region a Delone triangle belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Inside the level's solid (IR).
    Internal,
    /// Outside the level's solid (ER).
    External,
}

/// Why a level could not be classified.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SkeletonError {
    /// A contour edge is not a Delone edge: condition 0/1 does not hold.
    #[error("contour {contour}: edge ({a:?}, {b:?}) is not a Delone edge (condition 0/1 missing)")]
    ConditionMissing {
        contour: usize,
        a: VertexId,
        b: VertexId,
    },
    /// The parity classification disagrees with the contour's orientation at this edge (the
    /// material is not to its left): the contours are not oriented by the nesting forest.
    #[error(
        "contour {contour}: the material is not to the left of edge ({a:?}, {b:?}): orientation disagrees with the nesting"
    )]
    Orientation {
        contour: usize,
        a: VertexId,
        b: VertexId,
    },
    /// The conditions could not be re-established after inserting internal points.
    #[error(transparent)]
    Conditions(#[from] ConditionError),
}

/// The side of every current triangle of a level, plus its contour edges.
#[derive(Clone, Debug, Default)]
pub struct Classification {
    side: HashMap<TriangleId, Side>,
    contour_edges: HashMap<(VertexId, VertexId), usize>,
}

impl Classification {
    /// The side of the triangle `t` (a current triangle of the classified tree).
    pub fn side(&self, t: TriangleId) -> Option<Side> {
        self.side.get(&t).copied()
    }
    /// Whether `(a, b)` (either direction) is a contour edge; returns its contour.
    pub fn contour_of_edge(&self, a: VertexId, b: VertexId) -> Option<usize> {
        self.contour_edges.get(&(a.min(b), a.max(b))).copied()
    }
    /// The internal triangles.
    pub fn internal(&self) -> impl Iterator<Item = TriangleId> + '_ {
        self.side
            .iter()
            .filter(|(_, s)| **s == Side::Internal)
            .map(|(t, _)| *t)
    }
    /// The external triangles.
    pub fn external(&self) -> impl Iterator<Item = TriangleId> + '_ {
        self.side
            .iter()
            .filter(|(_, s)| **s == Side::External)
            .map(|(t, _)| *t)
    }
}

/// Classifies every triangle of `tree` as internal or external (condition 1).
///
/// Precondition: condition 0/1 holds for `contours` (checked: [`SkeletonError::ConditionMissing`]);
/// contours oriented with the material to their left (checked:
/// [`SkeletonError::Orientation`]).
pub fn classify(
    tree: &DeloneTree,
    contours: &[Vec<VertexId>],
) -> Result<Classification, SkeletonError> {
    let _ = (tree, contours);
    todo!()
}

/// The Voronoi skeletons of a classified level, as the dual Delone elements (Voronoi vertices
/// as their triangles, Voronoi edges as their Delone edges `(a, b)` with `a < b`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VoronoiSkeletons {
    /// Voronoi vertices of internal triangles.
    pub ivs_vertices: Vec<TriangleId>,
    /// Voronoi vertices of external triangles.
    pub evs_vertices: Vec<TriangleId>,
    /// IVS edges: non-contour Delone edges between two internal triangles.
    pub ivs_edges: Vec<(VertexId, VertexId)>,
    /// EVS edges: non-contour Delone edges between two external triangles.
    pub evs_edges: Vec<(VertexId, VertexId)>,
    /// EVS rays: hull edges that are not contour edges (their Voronoi ray starts at an
    /// external triangle).
    pub evs_rays: Vec<(VertexId, VertexId)>,
}

/// Computes the IVS and EVS of a classified level (§5.3.1).
pub fn skeletons(tree: &DeloneTree, classification: &Classification) -> VoronoiSkeletons {
    let _ = (tree, classification);
    todo!()
}

/// The circumcenter of the triangle `(a, b, c)` (not collinear), computed in double-double
/// arithmetic and rounded to f64 (within about one ulp of the exact circumcenter). A
/// construction: never used in a decision about `a, b, c`.
pub fn circumcenter(a: Point2, b: Point2, c: Point2) -> Point2 {
    let _ = (a, b, c);
    todo!()
}

/// The EVS vertices of a classified level as points (rounded circumcenters of its external
/// triangles), sorted lexicographically and deduplicated: the candidates that Algorithm 6
/// offers to the adjacent level.
pub fn evs_points(tree: &DeloneTree, classification: &Classification) -> Vec<Point2> {
    let _ = (tree, classification);
    todo!()
}

/// Where a point lies with respect to a classified level's solid, decided exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointSide {
    /// Strictly inside the solid (inside an internal triangle, or on a non-contour edge
    /// between internal triangles).
    Inside,
    /// Strictly outside the solid.
    Outside,
    /// On a contour edge.
    OnContour,
    /// Coincides with an existing vertex.
    OnVertex(VertexId),
    /// A coordinate is non-finite or outside the exact range.
    Inadmissible,
}

/// Exact location of `p` against the solid of a classified level (the classification must be
/// of the current `tree`).
pub fn point_side(tree: &DeloneTree, classification: &Classification, p: Point2) -> PointSide {
    let _ = (tree, classification, p);
    todo!()
}

/// What [`add_internal_points`] did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InternalPointsStats {
    /// Candidate points offered.
    pub candidates: usize,
    /// The inserted internal points (new vertices, not on any contour).
    pub inserted: Vec<VertexId>,
    /// Candidates outside the solid.
    pub outside: usize,
    /// Candidates on a contour edge (not strictly inside: skipped).
    pub on_contour: usize,
    /// Candidates coinciding with an existing vertex (skipped).
    pub on_vertex: usize,
    /// Candidates with an inadmissible coordinate (skipped).
    pub inadmissible: usize,
    /// The conditions re-established after the insertion.
    pub conditions: ConditionStats,
}

/// Algorithm 6: inserts into level i (`tree`, `contours`) every candidate (the EVS vertices of
/// the adjacent level j, see [`evs_points`]) that lies strictly inside level i's solid, then
/// establishes conditions 0/1 and 2 again (at most `max_rounds` rounds).
///
/// Precondition: conditions 0/1 (at least) hold; contours oriented (material to the left).
pub fn add_internal_points(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    candidates: &[Point2],
    max_rounds: usize,
) -> Result<InternalPointsStats, SkeletonError> {
    let _ = (tree, contours, candidates, max_rounds);
    todo!()
}
