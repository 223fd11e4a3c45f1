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

use super::FastMap as HashMap;
use crate::delone_tree::{DeloneError, DeloneTree, Location, TriangleId, VertexId};
use crate::predicates::{
    Point2, Sign, check_point2, dot_diff_sum_sign, dot_sign, incircle, lex_cmp2,
};
use crate::psm::conditions::{ConditionError, ConditionStats, Dd, satisfy_conditions};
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
    /// The flood fill reached a triangle with both sides (the contour lists do not form closed
    /// cycles of Delone edges, or two contours share an edge).
    #[error("inconsistent classification across the Delone edge ({a:?}, {b:?})")]
    Inconsistent { a: VertexId, b: VertexId },
    /// A contour list is unusable (fewer than 3 vertices, unknown vertex, repeated edge).
    #[error("contour {contour}: {reason}")]
    InvalidContour { contour: usize, reason: String },
    /// The Delone tree refused an internal point.
    #[error("cannot insert internal point ({x}, {y}): {source}")]
    Delone {
        x: f64,
        y: f64,
        #[source]
        source: DeloneError,
    },
    /// The conditions could not be re-established after inserting internal points.
    #[error(transparent)]
    Conditions(#[from] ConditionError),
}

const NO_SIDE: u8 = 0;
const INTERNAL: u8 = 1;
const EXTERNAL: u8 = 2;

/// The side of every current triangle of a level, plus its contour edges. Valid for the tree it
/// was computed from until the next insertion.
#[derive(Clone, Debug, Default)]
pub struct Classification {
    /// Indexed by triangle id (`NO_SIDE` for ids that are not current finite triangles).
    side: Vec<u8>,
    /// Undirected contour edge → its contour.
    contour_edges: HashMap<(VertexId, VertexId), usize>,
    internal: usize,
    external: usize,
}

impl Classification {
    /// The side of the triangle `t` (None if `t` is not a current triangle of the classified
    /// tree).
    pub fn side(&self, t: TriangleId) -> Option<Side> {
        match self.side.get(t.idx()).copied() {
            Some(INTERNAL) => Some(Side::Internal),
            Some(EXTERNAL) => Some(Side::External),
            _ => None,
        }
    }
    /// Whether `(a, b)` (either direction) is a contour edge; returns its contour.
    pub fn contour_of_edge(&self, a: VertexId, b: VertexId) -> Option<usize> {
        self.contour_edges.get(&(a.min(b), a.max(b))).copied()
    }
    /// Number of internal triangles.
    pub fn num_internal(&self) -> usize {
        self.internal
    }
    /// Number of external triangles.
    pub fn num_external(&self) -> usize {
        self.external
    }
    /// The internal triangles, in id order.
    pub fn internal(&self) -> impl Iterator<Item = TriangleId> + '_ {
        self.with(INTERNAL)
    }
    /// The external triangles, in id order.
    pub fn external(&self) -> impl Iterator<Item = TriangleId> + '_ {
        self.with(EXTERNAL)
    }
    fn with(&self, s: u8) -> impl Iterator<Item = TriangleId> + '_ {
        self.side
            .iter()
            .enumerate()
            .filter(move |(_, v)| **v == s)
            .map(|(t, _)| TriangleId(t as u32))
    }
}

/// Classifies every triangle of `tree` as internal or external (condition 1).
///
/// Precondition: condition 0/1 holds for `contours` (checked: [`SkeletonError::ConditionMissing`]);
/// contours oriented with the material to their left (checked:
/// [`SkeletonError::Orientation`]). Cost O(n) plus one `edge` query per contour edge.
pub fn classify(
    tree: &DeloneTree,
    contours: &[Vec<VertexId>],
) -> Result<Classification, SkeletonError> {
    let mut contour_edges = HashMap::default();
    for (k, c) in contours.iter().enumerate() {
        if c.len() < 3 {
            return Err(SkeletonError::InvalidContour {
                contour: k,
                reason: format!("{} vertices (at least 3 needed)", c.len()),
            });
        }
        for i in 0..c.len() {
            let (a, b) = (c[i], c[(i + 1) % c.len()]);
            if tree.edge(a, b).is_none() {
                return Err(SkeletonError::ConditionMissing { contour: k, a, b });
            }
            if contour_edges.insert((a.min(b), a.max(b)), k).is_some() {
                return Err(SkeletonError::InvalidContour {
                    contour: k,
                    reason: format!("edge ({a:?}, {b:?}) is used twice"),
                });
            }
        }
    }
    let mut cls = Classification {
        side: vec![NO_SIDE; tree.triangle_id_bound()],
        contour_edges,
        internal: 0,
        external: 0,
    };
    let is_contour = |cls: &Classification, a: VertexId, b: VertexId| {
        cls.contour_edges.contains_key(&(a.min(b), a.max(b)))
    };
    // Seeds: the triangles along the hull (outside is external; crossing a contour edge flips).
    let hull = tree.convex_hull();
    let mut stack: Vec<TriangleId> = Vec::new();
    for i in 0..hull.len() {
        let (u, v) = (hull[i], hull[(i + 1) % hull.len()]);
        let Some(t) = tree.edge(u, v).and_then(|e| e.left) else {
            continue;
        };
        let s = if is_contour(&cls, u, v) {
            INTERNAL
        } else {
            EXTERNAL
        };
        let cur = cls.side[t.idx()];
        if cur == NO_SIDE {
            cls.side[t.idx()] = s;
            stack.push(t);
        } else if cur != s {
            return Err(SkeletonError::Inconsistent { a: u, b: v });
        }
    }
    while let Some(t) = stack.pop() {
        let tv = tree.triangle(t);
        let s = cls.side[t.idx()];
        for i in 0..3 {
            let Some(n) = tree.neighbor(t, i) else {
                continue;
            };
            let (a, b) = (tv[(i + 1) % 3], tv[(i + 2) % 3]);
            let sn = if is_contour(&cls, a, b) {
                INTERNAL + EXTERNAL - s
            } else {
                s
            };
            let cur = cls.side[n.idx()];
            if cur == NO_SIDE {
                cls.side[n.idx()] = sn;
                stack.push(n);
            } else if cur != sn {
                return Err(SkeletonError::Inconsistent { a, b });
            }
        }
    }
    for s in &cls.side {
        match *s {
            INTERNAL => cls.internal += 1,
            EXTERNAL => cls.external += 1,
            _ => {}
        }
    }
    // The orientation must agree: material (internal) to the left of each directed edge.
    for (k, c) in contours.iter().enumerate() {
        for i in 0..c.len() {
            let (a, b) = (c[i], c[(i + 1) % c.len()]);
            let Some(e) = tree.edge(a, b) else {
                return Err(SkeletonError::ConditionMissing { contour: k, a, b });
            };
            let left_ok = e.left.is_some_and(|t| cls.side[t.idx()] == INTERNAL);
            let right_ok = e.right.is_none_or(|t| cls.side[t.idx()] == EXTERNAL);
            if !left_ok || !right_ok {
                return Err(SkeletonError::Orientation { contour: k, a, b });
            }
        }
    }
    Ok(cls)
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
    let mut sk = VoronoiSkeletons {
        ivs_vertices: classification.internal().collect(),
        evs_vertices: classification.external().collect(),
        ..Default::default()
    };
    for (a, b) in tree.edges() {
        if classification.contour_of_edge(a, b).is_some() {
            continue;
        }
        let Some(e) = tree.edge(a, b) else { continue };
        let l = e.left.and_then(|t| classification.side(t));
        let r = e.right.and_then(|t| classification.side(t));
        match (l, r) {
            (Some(Side::Internal), Some(Side::Internal)) => sk.ivs_edges.push((a, b)),
            (Some(Side::External), Some(Side::External)) => sk.evs_edges.push((a, b)),
            (Some(Side::External), None) | (None, Some(Side::External)) => sk.evs_rays.push((a, b)),
            // Across a non-contour edge both sides agree (flood fill); a hull edge borders
            // the outside, which is external.
            _ => {}
        }
    }
    sk
}

/// The circumcenter of the triangle `(a, b, c)` (not collinear), computed in double-double
/// arithmetic and rounded to f64 (within about one ulp of the exact circumcenter). A
/// construction: never used in a decision about `a, b, c`.
pub fn circumcenter(a: Point2, b: Point2, c: Point2) -> Point2 {
    let bx = Dd::diff(b.x, a.x);
    let by = Dd::diff(b.y, a.y);
    let cx = Dd::diff(c.x, a.x);
    let cy = Dd::diff(c.y, a.y);
    let d = bx.mul(cy).sub(by.mul(cx));
    let d = d.add(d);
    let b2 = bx.mul(bx).add(by.mul(by));
    let c2 = cx.mul(cx).add(cy.mul(cy));
    let ux = cy.mul(b2).sub(by.mul(c2)).div(d);
    let uy = bx.mul(c2).sub(cx.mul(b2)).div(d);
    Point2::new(
        Dd::from_f64(a.x).add(ux).to_f64(),
        Dd::from_f64(a.y).add(uy).to_f64(),
    )
}

/// The EVS vertices of a classified level as points (rounded circumcenters of its external
/// triangles), sorted lexicographically and deduplicated: the candidates that Algorithm 6
/// offers to the adjacent level.
pub fn evs_points(tree: &DeloneTree, classification: &Classification) -> Vec<Point2> {
    let mut pts: Vec<Point2> = classification
        .external()
        .map(|t| {
            let [a, b, c] = tree.triangle(t);
            circumcenter(tree.point(a), tree.point(b), tree.point(c))
        })
        .collect();
    pts.sort_by(|p, q| lex_cmp2(*p, *q));
    pts.dedup_by(|p, q| lex_cmp2(*p, *q).is_eq());
    pts
}

/// [`evs_points`] in two lists: the circumcenters of external triangles whose vertices lie on
/// one contour of `contours` (a concavity of that contour), and of those with vertices on two
/// or more (a gap between contours: where the adjacent level has one contour there, a
/// branching's saddle). A point of both kinds is in the second list only; a vertex on no
/// contour counts as a contour of its own.
pub fn evs_points_split(
    tree: &DeloneTree,
    classification: &Classification,
    contours: &[Vec<VertexId>],
) -> (Vec<Point2>, Vec<Point2>) {
    let mut of = vec![usize::MAX; tree.num_vertices()];
    for (c, vs) in contours.iter().enumerate() {
        for v in vs {
            if let Some(x) = of.get_mut(v.idx()) {
                *x = c;
            }
        }
    }
    let contour = |v: VertexId| match of.get(v.idx()) {
        Some(&c) if c != usize::MAX => c,
        _ => usize::MAX - 1 - v.idx(),
    };
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for t in classification.external() {
        let [a, b, c] = tree.triangle(t);
        let p = circumcenter(tree.point(a), tree.point(b), tree.point(c));
        if contour(a) == contour(b) && contour(b) == contour(c) {
            one.push(p);
        } else {
            two.push(p);
        }
    }
    for l in [&mut one, &mut two] {
        l.sort_by(|p, q| lex_cmp2(*p, *q));
        l.dedup_by(|p, q| lex_cmp2(*p, *q).is_eq());
    }
    one.retain(|p| two.binary_search_by(|q| lex_cmp2(*q, *p)).is_err());
    (one, two)
}

/// The holes of a level: its clockwise contours (`contours` oriented with the material on the
/// left; exact orientation).
pub fn hole_count(tree: &DeloneTree, contours: &[Vec<VertexId>]) -> usize {
    contours.iter().filter(|vs| is_hole(tree, vs)).count()
}

/// Whether a contour of an oriented level (material on the left) is a hole: clockwise.
fn is_hole(tree: &DeloneTree, contour: &[VertexId]) -> bool {
    let pts: Vec<Point2> = contour.iter().map(|&v| tree.point(v)).collect();
    pts.len() >= 3 && crate::psm::level::polygon_orientation(&pts) == Sign::Negative
}

/// The EVS vertices inside the holes of a classified level: circumcenters of external
/// triangles whose vertices all lie on one inner wall (a clockwise contour of `contours`, which
/// are oriented with the material on the left). Where the adjacent level has material there,
/// they are the floor of a hole that ends (a blind hole, a bubble): see
/// `psm::assembly::Complex::raise_internal_points`. Sorted, deduplicated.
pub fn evs_points_in_holes(
    tree: &DeloneTree,
    classification: &Classification,
    contours: &[Vec<VertexId>],
) -> Vec<Point2> {
    let mut pts: Vec<Point2> = evs_points_by_hole(tree, classification, contours)
        .into_iter()
        .map(|(_, p)| p)
        .collect();
    pts.dedup_by(|p, q| lex_cmp2(*p, *q).is_eq());
    pts
}

/// [`evs_points_in_holes`] with the index (in `contours`) of the hole each lies in; sorted by
/// point, then hole.
pub fn evs_points_by_hole(
    tree: &DeloneTree,
    classification: &Classification,
    contours: &[Vec<VertexId>],
) -> Vec<(u32, Point2)> {
    let mut hole = vec![u32::MAX; tree.num_vertices()];
    for (c, vs) in contours.iter().enumerate() {
        if is_hole(tree, vs) {
            for v in vs {
                if let Some(x) = hole.get_mut(v.idx()) {
                    *x = c as u32;
                }
            }
        }
    }
    let mut pts: Vec<(u32, Point2)> = classification
        .external()
        .filter_map(|t| {
            let [a, b, c] = tree.triangle(t);
            let h = hole[a.idx()];
            (h != u32::MAX && hole[b.idx()] == h && hole[c.idx()] == h)
                .then(|| (h, circumcenter(tree.point(a), tree.point(b), tree.point(c))))
        })
        .collect();
    pts.sort_by(|p, q| lex_cmp2(p.1, q.1).then(p.0.cmp(&q.0)));
    pts.dedup_by(|p, q| lex_cmp2(p.1, q.1).is_eq() && p.0 == q.0);
    pts
}

/// The holes (inner walls: clockwise contours) of an oriented level, with their indices in
/// `contours`.
pub fn hole_polygons(tree: &DeloneTree, contours: &[Vec<VertexId>]) -> Vec<(u32, Vec<Point2>)> {
    contours
        .iter()
        .enumerate()
        .filter(|(_, c)| is_hole(tree, c))
        .map(|(k, c)| (k as u32, c.iter().map(|&v| tree.point(v)).collect()))
        .collect()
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
    if check_point2(p).is_err() {
        return PointSide::Inadmissible;
    }
    side_of_location(tree, classification, tree.locate(p))
}

/// [`point_side`] of a point already located in `tree`.
fn side_of_location(
    tree: &DeloneTree,
    classification: &Classification,
    loc: Location,
) -> PointSide {
    let side_of = |t: Option<TriangleId>| match t.and_then(|t| classification.side(t)) {
        Some(Side::Internal) => PointSide::Inside,
        _ => PointSide::Outside,
    };
    match loc {
        Location::Empty | Location::OutsideHull => PointSide::Outside,
        Location::OnVertex(v) => PointSide::OnVertex(v),
        Location::OnEdge(a, b) => {
            if classification.contour_of_edge(a, b).is_some() {
                PointSide::OnContour
            } else {
                side_of(tree.edge(a, b).and_then(|e| e.left.or(e.right)))
            }
        }
        Location::InTriangle(t) => side_of(Some(t)),
    }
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
    /// Candidates coinciding with an existing vertex or with another candidate (skipped).
    pub on_vertex: usize,
    /// Candidates with an inadmissible coordinate (skipped).
    pub inadmissible: usize,
    /// Candidates inside the solid but strictly inside the diametral circle of a contour edge
    /// (skipped under [`InternalPointPolicy::NonEncroaching`], inserted under
    /// [`InternalPointPolicy::All`]; counted before duplicates are removed).
    pub encroaching: usize,
    /// Of those, the ones inserted (all under [`InternalPointPolicy::All`], the bridging ones
    /// with [`add_internal_points_bridging`]).
    pub encroaching_inserted: usize,
    /// Candidates of the `shadow` list whose nearest vertex (exact distances), when their turn
    /// came, was a `shadow` candidate already inserted (skipped: see `add_candidates`).
    pub shadowed: usize,
    /// The conditions re-established after the insertion.
    pub conditions: ConditionStats,
}

/// Which candidates [`add_internal_points_with`] inserts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InternalPointPolicy {
    /// Every candidate strictly inside the solid that does not encroach a contour edge, i.e.
    /// does not lie strictly inside the diametral circle of a contour edge (decided exactly
    /// with [`crate::predicates::dot_sign`]). Such a point breaks neither condition 0/1
    /// nor condition 2 (a contour edge with an empty diametral circle stays a Delone edge with
    /// no obtuse angle in front), so the contours are not refined again. The fallback of the
    /// PSM (`psm::level::LevelBuilder::add_internal_points`) where the encroaching bridging
    /// candidates fail: with [`Self::All`] an EVS vertex of the adjacent level within rounding
    /// distance of a contour vertex (common when adjacent levels share grid coordinates, as in
    /// RT structure sets) made condition 2 ask for a projection that is not representable
    /// (seen on "Lt Lung").
    #[default]
    NonEncroaching,
    /// The thesis's Algorithm 6: every candidate strictly inside the solid; the conditions
    /// re-established afterwards may then split contour edges. The PSM takes a middle way
    /// ([`add_internal_points_bridging`]): the encroaching candidates it inserts are the EVS
    /// vertices between two contours of a neighbour level that has more contours — the saddle
    /// points of branchings whose contours are far apart for their size (two squares side by
    /// side under one rectangle that covers both: the EVS vertex between the squares lies
    /// inside the diametral circle of the rectangle's long sides; without it the branching
    /// came out as two shells, one leg capped on its own). With every candidate, a contour
    /// that shifts between levels of equal contour counts (the pelvis, 4 → 4) or a knot cut
    /// across got encroaching points near its edges that cost a contour edge on the surface
    /// or added a handle.
    All,
}

/// Algorithm 6 with the default [`InternalPointPolicy::NonEncroaching`]: see
/// [`add_internal_points_with`].
pub fn add_internal_points(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    candidates: &[Point2],
    max_rounds: usize,
) -> Result<InternalPointsStats, SkeletonError> {
    add_internal_points_with(
        tree,
        contours,
        candidates,
        max_rounds,
        InternalPointPolicy::default(),
    )
}

/// Whether `p`, located in the triangles `start`, lies strictly inside the diametral circle of
/// a contour edge. That circle's disk, on each side of the edge, lies in the circumdisk of the
/// triangle on that side (its apex angle is not obtuse: condition 2), so such an edge belongs to
/// a triangle whose circumcircle strictly contains `p`; those triangles form a connected set
/// (the conflict region) containing `start`, searched by exact in-circle tests.
fn encroaches(
    tree: &DeloneTree,
    classification: &Classification,
    p: Point2,
    start: &[TriangleId],
) -> bool {
    let mut seen: super::FastSet<TriangleId> = start.iter().copied().collect();
    let mut stack: Vec<TriangleId> = start.to_vec();
    while let Some(t) = stack.pop() {
        let tv = tree.triangle(t);
        for i in 0..3 {
            let (a, b) = (tv[(i + 1) % 3], tv[(i + 2) % 3]);
            if classification.contour_of_edge(a, b).is_some()
                && dot_sign(tree.point(a), tree.point(b), p) == Sign::Negative
            {
                return true;
            }
            if let Some(n) = tree.neighbor(t, i) {
                if seen.contains(&n) {
                    continue;
                }
                let [u, v, w] = tree.triangle(n).map(|x| tree.point(x));
                if incircle(u, v, w, p) == Sign::Positive {
                    seen.insert(n);
                    stack.push(n);
                }
            }
        }
    }
    false
}

/// The triangles containing a located point (one, or two for a point on an edge).
fn containing_triangles(tree: &DeloneTree, loc: Location) -> Vec<TriangleId> {
    match loc {
        Location::InTriangle(t) => vec![t],
        Location::OnEdge(a, b) => tree
            .edge(a, b)
            .map(|e| [e.left, e.right].into_iter().flatten().collect())
            .unwrap_or_default(),
        _ => Vec::new(),
    }
}

/// Algorithm 6: inserts into level i (`tree`, `contours`) the candidates (the EVS vertices of
/// the adjacent level j, see [`evs_points`]) that lie strictly inside level i's solid and that
/// `policy` admits, then establishes conditions 0/1 and 2 again (at most `max_rounds` rounds;
/// under the default policy this adds nothing). All decisions are made on the tree as it is on
/// entry (the admitted candidates do not change the contour edges).
///
/// Precondition: conditions 0/1 and 2 hold; contours oriented (material to the left).
pub fn add_internal_points_with(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    candidates: &[Point2],
    max_rounds: usize,
    policy: InternalPointPolicy,
) -> Result<InternalPointsStats, SkeletonError> {
    let all = policy == InternalPointPolicy::All;
    add_candidates(tree, contours, candidates, &|_| all, &[], max_rounds)
}

/// Algorithm 6 with the non-encroaching `candidates` and every one of `bridging`, encroaching
/// or not: the EVS vertices of the adjacent level between two of its contours
/// ([`evs_points_split`]), the saddle points of its branchings. See
/// [`add_internal_points_with`].
/// `shadow` (sorted): candidates skipped where one of them already inserted is their nearest
/// vertex (see `add_candidates`).
pub fn add_internal_points_bridging(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    candidates: &[Point2],
    bridging: &[Point2],
    shadow: &[Point2],
    max_rounds: usize,
) -> Result<InternalPointsStats, SkeletonError> {
    let n = candidates.len();
    let both: Vec<Point2> = candidates.iter().chain(bridging).copied().collect();
    add_candidates(tree, contours, &both, &|i| i >= n, shadow, max_rounds)
}

/// The candidates strictly inside the solid that do not encroach a contour edge, or that do
/// and `may_encroach(i)` allows, are inserted (in lexicographic order); then the conditions
/// again. A candidate in `shadow` (sorted; the PSM passes the hole floors of a capped level,
/// `psm::level::LevelBuilder::add_internal_points`) whose nearest vertex, when its turn comes,
/// is a `shadow` candidate already inserted is skipped (`shadowed`): the Voronoi vertices of a
/// regular polygon's inside round to a cluster of points a few ulps apart that all stand for
/// one (exactly they would be one), and the cluster leaves slivers that neither the raising
/// nor the repairs move (a blind hole or a bubble in a 32-gon: a handle, or refused). The
/// nearest vertex is exact (`nearest_vertex`), and the point found is already the apex of the
/// slab's tetrahedron on the skipped vertex's triangle. Only those: shadowing every
/// candidate dropped half of the internal points of smooth stacks (the bunny and knot slices,
/// "BODY", "Lt Lung") and cost forced places and a handle on the knot; shadowing the branching
/// saddles too cost a ring cavity its handle (a square nested four deep), and shadowing by
/// any internal point, not only by floor points, as well.
fn add_candidates(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    candidates: &[Point2],
    may_encroach: &dyn Fn(usize) -> bool,
    shadow: &[Point2],
    max_rounds: usize,
) -> Result<InternalPointsStats, SkeletonError> {
    let cls = classify(tree, contours)?;
    let mut stats = InternalPointsStats {
        candidates: candidates.len(),
        ..Default::default()
    };
    let mut inside = Vec::new();
    // In Hilbert order, each location walks from where the previous one ended (the jump to a
    // sampled vertex alone walks across O(n) long chords of a dense contour).
    let mut hint = None;
    for i in DeloneTree::hilbert_order(candidates) {
        let p = candidates[i as usize];
        if check_point2(p).is_err() {
            stats.inadmissible += 1;
            continue;
        }
        let (loc, h) = tree.locate_from(p, hint);
        hint = h;
        match side_of_location(tree, &cls, loc) {
            PointSide::Inside => {
                if encroaches(tree, &cls, p, &containing_triangles(tree, loc)) {
                    stats.encroaching += 1;
                    if may_encroach(i as usize) {
                        stats.encroaching_inserted += 1;
                        inside.push(p);
                    }
                } else {
                    inside.push(p);
                }
            }
            PointSide::Outside => stats.outside += 1,
            PointSide::OnContour => stats.on_contour += 1,
            PointSide::OnVertex(_) => stats.on_vertex += 1,
            PointSide::Inadmissible => stats.inadmissible += 1,
        }
    }
    inside.sort_by(|p, q| lex_cmp2(*p, *q));
    let before_dedup = inside.len();
    inside.dedup_by(|p, q| lex_cmp2(*p, *q).is_eq());
    stats.on_vertex += before_dedup - inside.len();
    // The inserted candidates of `shadow`, by vertex id.
    let mut shadow_inserted: Vec<bool> = Vec::new();
    for p in inside {
        let shadowing = shadow.binary_search_by(|q| lex_cmp2(*q, p)).is_ok();
        if shadowing
            && let Some(start) = location_vertex(tree, tree.locate(p))
            && shadow_inserted
                .get(nearest_vertex(tree, p, start).idx())
                .copied()
                .unwrap_or(false)
        {
            stats.shadowed += 1;
            continue;
        }
        let n = tree.num_vertices();
        let v = tree.insert(p).map_err(|source| SkeletonError::Delone {
            x: p.x,
            y: p.y,
            source,
        })?;
        if v.idx() < n {
            stats.on_vertex += 1;
        } else {
            stats.inserted.push(v);
            if shadowing {
                if shadow_inserted.len() <= v.idx() {
                    shadow_inserted.resize(v.idx() + 1, false);
                }
                shadow_inserted[v.idx()] = true;
            }
        }
    }
    stats.conditions = satisfy_conditions(tree, contours, max_rounds)?;
    Ok(stats)
}

/// A vertex of the triangle, edge or vertex where a point was located (`None` outside).
fn location_vertex(tree: &DeloneTree, loc: Location) -> Option<VertexId> {
    match loc {
        Location::OnVertex(v) | Location::OnEdge(v, _) => Some(v),
        Location::InTriangle(t) => Some(tree.triangle(t)[0]),
        Location::Empty | Location::OutsideHull => None,
    }
}

/// The vertex of `tree` nearest to `q`, by a greedy walk from `start` over Delone edges to a
/// strictly nearer neighbour (exact squared distances, [`dot_diff_sum_sign`]); in a Delone
/// triangulation a vertex with no nearer neighbour is a nearest vertex. Ties: the first found.
pub fn nearest_vertex(tree: &DeloneTree, q: Point2, start: VertexId) -> VertexId {
    let mut v = start;
    'walk: loop {
        let pv = tree.point(v);
        for w in tree.vertex_neighbors(v) {
            let pw = tree.point(w);
            // |q − v|² − |q − w|² > 0: w is nearer.
            if dot_diff_sum_sign(&[(q, pv, q, pv), (pw, q, q, pw)]) == Sign::Positive {
                v = w;
                continue 'walk;
            }
        }
        return v;
    }
}

/// What [`slab_internal_points`] did on the two levels of a slab.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SlabInternalPoints {
    /// Internal points added to the lower level (from the upper level's EVS).
    pub lower: InternalPointsStats,
    /// Internal points added to the upper level (from the lower level's EVS).
    pub upper: InternalPointsStats,
}

/// Algorithm 6 for both levels of a slab (§5.3: "the External Voronoi Vertices on level i whose
/// projections fall inside any contour on level j are added to the triangulation of level j and
/// vice versa"). Both candidate sets are taken from the levels as they are on entry (before
/// either receives internal points), then each level gets the other's under `policy` and its
/// conditions are re-established.
///
/// With [`InternalPointPolicy::NonEncroaching`] the contours are left as they are. With
/// [`InternalPointPolicy::All`] the re-established conditions may split contour edges, and a
/// level shared by two slabs, given different internal points in each, may end with two
/// contour refinements: [`crate::psm::conditions::sync_refinements`] brings two copies of a
/// level to a common one.
///
/// Precondition: conditions 0/1 and 2 hold on both levels; contours oriented (material to the
/// left).
pub fn slab_internal_points(
    lower_tree: &mut DeloneTree,
    lower_contours: &mut [Vec<VertexId>],
    upper_tree: &mut DeloneTree,
    upper_contours: &mut [Vec<VertexId>],
    max_rounds: usize,
    policy: InternalPointPolicy,
) -> Result<SlabInternalPoints, SkeletonError> {
    let lower_cls = classify(lower_tree, lower_contours)?;
    let upper_cls = classify(upper_tree, upper_contours)?;
    let from_lower = evs_points(lower_tree, &lower_cls);
    let from_upper = evs_points(upper_tree, &upper_cls);
    let lower =
        add_internal_points_with(lower_tree, lower_contours, &from_upper, max_rounds, policy)?;
    let upper =
        add_internal_points_with(upper_tree, upper_contours, &from_lower, max_rounds, policy)?;
    Ok(SlabInternalPoints { lower, upper })
}

/// The PSM's insertion of one level's internal points (`psm::level::LevelBuilder`): the
/// non-encroaching ones of `candidates` and, with `encroaching`, every one of `bridging`
/// ([`add_internal_points_bridging`]); where the conditions cannot be re-established with those,
/// the level as it was gets the non-encroaching ones of both lists only. The flag says whether
/// that fallback was taken. Candidates of `shadow` are skipped where one of them already
/// inserted is their nearest vertex (`add_candidates`).
pub fn add_internal_points_branching(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    candidates: &[Point2],
    bridging: &[Point2],
    shadow: &[Point2],
    encroaching: bool,
    max_rounds: usize,
) -> Result<(InternalPointsStats, bool), SkeletonError> {
    let mut shadow = shadow.to_vec();
    shadow.sort_by(|p, q| lex_cmp2(*p, *q));
    let mut refused = false;
    if encroaching && !bridging.is_empty() {
        let (mut t, mut c) = (tree.clone(), contours.to_vec());
        match add_internal_points_bridging(
            &mut t, &mut c, candidates, bridging, &shadow, max_rounds,
        ) {
            Ok(st) => {
                *tree = t;
                contours.clone_from_slice(&c);
                return Ok((st, false));
            }
            Err(_) => refused = true,
        }
    }
    let all: Vec<Point2> = candidates.iter().chain(bridging).copied().collect();
    Ok((
        add_candidates(tree, contours, &all, &|_| false, &shadow, max_rounds)?,
        refused,
    ))
}
