//! Conditions 0/1 and 2 on one level's Delone triangulation (thesis §5.1, §5.2, §6.1;
//! Algorithms 4 and 5; SPEC.md §4 item 2).
//!
//! * **Condition 0** (completeness): every contour edge is a Delone edge.
//! * **Condition 1** (partition): every Delone triangle is internal or external; equivalent to
//!   condition 0, hence "condition 0/1".
//! * **Condition 2** (confinement of circumcenters): no obtuse angle faces a contour edge, so
//!   that every circumcenter lies in its triangle's region.
//!
//! Condition 0/1 is enforced by splitting each contour edge that is not a Delone edge at its
//! midpoint (Algorithm 4); condition 2 by splitting a contour edge at the orthogonal projection
//! of the apex of an obtuse triangle in front of it (Algorithm 5). As in the thesis (§6.1) the
//! loop checks condition 0/1 before condition 2 in every round and repeats until neither adds a
//! point.
//!
//! # Contours
//! A level's contours are given as cyclic lists of vertex ids of the level's
//! [`DeloneTree`] (the closing vertex not repeated); every added point is spliced into its
//! contour between the two endpoints of the edge it splits.
//!
//! # Exactness and rounding
//! Decisions are exact: "is `(a, b)` a Delone edge" is combinatorial; "is the angle at `c` in
//! triangle `(a, b, c)` obtuse" is the sign of `(a − c)·(b − c)`, evaluated exactly by
//! [`dot_sign`] (expansion arithmetic; see its docs). Constructed points are rounded once to
//! f64 and then treated as input: the midpoint is the correctly rounded midpoint; the projection
//! is computed in double-double arithmetic and rounded, so it is within one ulp (per coordinate)
//! of the exact projection. A rounded point may lie off the line of the edge it splits: the
//! contour then changes by less than an ulp. This is expected; at the end the refined contours
//! are checked exactly to still be simple and pairwise disjoint (every contour edge is a Delone
//! edge, so no two contour edges cross; every vertex is used by at most one contour position).
//!
//! # Termination
//! The loop is capped at `max_rounds` rounds ([`DEFAULT_MAX_ROUNDS`]); reaching the cap is the
//! typed error [`ConditionError::RoundLimit`]. A constructed point that coincides with an
//! existing vertex (an edge too short to be split in f64) is [`ConditionError::SplitPointExists`].

use crate::delone_tree::{DeloneError, DeloneTree, VertexId};
use crate::predicates::{Point2, Sign};
use thiserror::Error;

/// Default cap on the rounds of [`satisfy_conditions`] (one round = condition 0/1 to fixpoint,
/// then one pass of condition 2). Every round at least halves some contour edge, and an f64
/// edge can be halved at most ~2100 times, but real contours converge in a handful of rounds.
pub const DEFAULT_MAX_ROUNDS: usize = 512;

/// Which condition a point was added for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AddedBy {
    /// Midpoint of a contour edge that was not a Delone edge (Algorithm 4).
    Condition01,
    /// Projection of an obtuse apex on the contour edge it faces (Algorithm 5).
    Condition2,
}

/// What [`satisfy_conditions`] (or [`satisfy_condition01`]) did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConditionStats {
    /// Outer rounds of Algorithm 5 (0 if nothing was needed beyond the first check).
    pub rounds: usize,
    /// Rounds of Algorithm 4 summed over all outer rounds.
    pub rounds01: usize,
    /// Points added for condition 0/1.
    pub condition01_points: usize,
    /// Points added for condition 2.
    pub condition2_points: usize,
    /// Added points that do not lie exactly on the line of the edge they split (rounding).
    pub off_line_points: usize,
    /// Every added vertex, in insertion order, with the condition it was added for.
    pub added: Vec<(VertexId, AddedBy)>,
}

impl ConditionStats {
    /// Adds another run's counts to these.
    pub fn accumulate(&mut self, other: &ConditionStats) {
        self.rounds += other.rounds;
        self.rounds01 += other.rounds01;
        self.condition01_points += other.condition01_points;
        self.condition2_points += other.condition2_points;
        self.off_line_points += other.off_line_points;
        self.added.extend_from_slice(&other.added);
    }
}

/// Why the conditions could not be established. The tree and contours are left in a valid but
/// partially refined state (every point added so far is in both).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConditionError {
    /// The Delone tree refused a constructed point (outside the exact range).
    #[error("contour {contour}: cannot insert constructed point ({x}, {y}): {source}")]
    Delone {
        contour: usize,
        x: f64,
        y: f64,
        #[source]
        source: DeloneError,
    },
    /// A contour list is unusable: fewer than 3 vertices, an unknown vertex id, or a vertex used
    /// twice (in one contour or in two).
    #[error("contour {contour}: {reason}")]
    InvalidContour { contour: usize, reason: String },
    /// The rounded split point of the contour edge `(a, b)` coincides with an existing vertex:
    /// the edge cannot be split in f64 (it is a few ulps long, or a vertex lies on it).
    #[error(
        "contour {contour}: the {by:?} point ({x}, {y}) of edge ({a:?}, {b:?}) coincides with the existing vertex {existing:?}"
    )]
    SplitPointExists {
        contour: usize,
        a: VertexId,
        b: VertexId,
        x: f64,
        y: f64,
        by: AddedBy,
        existing: VertexId,
    },
    /// The round cap was reached with contour edges still violating a condition.
    #[error(
        "conditions not reached after {rounds} rounds: {pending01} edges violate condition 0/1, {pending2} condition 2"
    )]
    RoundLimit {
        rounds: usize,
        pending01: usize,
        pending2: usize,
    },
}

/// A violation found by [`check_conditions`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConditionViolation {
    /// The contour edge `(a, b)` is not a Delone edge.
    #[error("contour {contour}: edge ({a:?}, {b:?}) is not a Delone edge (condition 0/1)")]
    MissingEdge {
        contour: usize,
        a: VertexId,
        b: VertexId,
    },
    /// The angle at `apex` in front of the contour edge `(a, b)` is obtuse.
    #[error(
        "contour {contour}: obtuse angle at {apex:?} in front of edge ({a:?}, {b:?}) (condition 2)"
    )]
    ObtuseAngle {
        contour: usize,
        a: VertexId,
        b: VertexId,
        apex: VertexId,
    },
    /// A vertex is used twice by the contours (so they are not simple / disjoint).
    #[error("contour {contour}: vertex {vertex:?} is used twice")]
    RepeatedVertex { contour: usize, vertex: VertexId },
}

/// Exact sign of the dot product `(a − c)·(b − c)`.
///
/// `Negative` iff the angle at `c` in the triangle `(a, b, c)` is obtuse, i.e. iff `c` lies
/// strictly inside the circle with diameter `ab` (Thales); `Zero` iff the angle is right (or `c`
/// coincides with `a` or `b`); `Positive` iff acute.
///
/// Evaluated with Shewchuk's expansion arithmetic (two-sum, two-product by fused multiply-add):
/// the differences are split exactly into two-term expansions, the eight partial products are
/// exact two-term expansions, and their sum is an exact non-overlapping expansion whose most
/// significant component has the sign of the result. Exact for coordinates in
/// [`crate::predicates::ORIENT2D_RANGE`] (degree 2, like orient2d).
///
/// NOTE for the integrator: this is a predicate and belongs in `src/predicates`; it lives here
/// because that module is not this helper's file.
pub fn dot_sign(a: Point2, b: Point2, c: Point2) -> Sign {
    let _ = (a, b, c);
    todo!()
}

/// Whether the angle at `c` in the triangle `(a, b, c)` is obtuse (strictly), exactly.
#[inline]
pub fn is_obtuse_at(a: Point2, b: Point2, c: Point2) -> bool {
    dot_sign(a, b, c) == Sign::Negative
}

/// The midpoint of `ab`, correctly rounded to f64 (computed as `a/2 + b/2`: halving is exact
/// inside the exact range, the sum rounds once).
pub fn midpoint(a: Point2, b: Point2) -> Point2 {
    let _ = (a, b);
    todo!()
}

/// The orthogonal projection of `c` on the line `ab` (`a != b`), computed in double-double
/// arithmetic and rounded to f64: within one ulp per coordinate of the exact projection.
pub fn projection(a: Point2, b: Point2, c: Point2) -> Point2 {
    let _ = (a, b, c);
    todo!()
}

/// Algorithm 4: splits contour edges at their midpoints until every contour edge is a Delone
/// edge. Inserts each midpoint into `tree` and into its contour.
///
/// Precondition: every id in `contours` is a vertex of `tree`; each contour has ≥ 3 vertices and
/// no vertex is used twice. On success, condition 0/1 holds.
pub fn satisfy_condition01(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    max_rounds: usize,
) -> Result<ConditionStats, ConditionError> {
    let _ = (tree, contours, max_rounds);
    todo!()
}

/// Algorithm 5 (with Algorithm 4 inside, §6.1): establishes conditions 0/1 and 2. On success
/// [`check_conditions`] passes. Same precondition as [`satisfy_condition01`].
pub fn satisfy_conditions(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    max_rounds: usize,
) -> Result<ConditionStats, ConditionError> {
    let _ = (tree, contours, max_rounds);
    todo!()
}

/// Splits the given contour edges at the given points, inserting them into the tree and the
/// contours (for a common refinement of a level shared by two slabs). Each triple is
/// `(a, b, p)`: `a → b` or `b → a` must be a contour edge; several points on one edge are
/// sorted along it. Returns the new vertex id of each point, in input order. A point equal to
/// an existing vertex is an error (`SplitPointExists`).
pub fn split_contour_edges(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    splits: &[(VertexId, VertexId, Point2)],
) -> Result<Vec<VertexId>, ConditionError> {
    let _ = (tree, contours, splits);
    todo!()
}

/// Exact check of conditions 0/1 and 2 and of the contours' simplicity (no vertex used twice;
/// together with condition 0/1 this means the contours are simple and pairwise disjoint).
pub fn check_conditions(
    tree: &DeloneTree,
    contours: &[Vec<VertexId>],
) -> Result<(), ConditionViolation> {
    let _ = (tree, contours);
    todo!()
}
