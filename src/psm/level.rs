//! The common refinement of one level (thesis §5.1–§5.3, §6.1, §11.2.3).
//!
//! Design (the issue leaves the form open): every level has ONE Delone triangulation, shared by
//! the slab below and the slab above. It holds the contour vertices, the points added by
//! condition 0/1 (midpoints, §5.1) and condition 2 (orthogonal projections, §5.2) and the
//! internal points of BOTH neighbouring levels (the external Voronoi skeleton (EVS) vertices of
//! level i−1 and of level i+1 that fall inside a contour of level i, Algorithm 6). The order is
//! the thesis's, run over the whole stack:
//! 1. conditions 0/1 and 2 on every level (Algorithm 5, which calls Algorithm 4 each round);
//! 2. the EVS vertices of every level, from the triangulations of step 1;
//! 3. every level receives the EVS vertices of its two neighbours that lie strictly inside its
//!    material, then conditions 0/1 and 2 again (Algorithm 6, line 10).
//!
//! Because both slabs read the same triangulation, the shells of adjacent slabs share every
//! vertex and every horizontal triangle of the level: the "homogenisation of vertices" of
//! §11.2.3 is not needed afterwards. Step 3 is done once (as in the thesis); the EVS of step 2
//! is not recomputed after step 3.
//!
//! The conditions, the classification, the EVS and Algorithm 6 are those of `psm::conditions`
//! and `psm::skeleton`; this file only runs them in the stack-wide order above.

use super::conditions::{ConditionError, DEFAULT_MAX_ROUNDS, satisfy_conditions};
use super::skeleton::{self, Side, SkeletonError};
use super::{FastMap as HashMap, FastSet as HashSet};
use crate::contour::{Level, SourceRef};
use crate::delone_tree::{DeloneTree, VertexId};
use crate::predicates::{Point2, Sign, orient2d};

/// Where a vertex of a refined level comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum VertexKind {
    /// An input contour vertex.
    Contour,
    /// A point added on a contour edge by condition 0/1 or 2 (§5.1, §5.2).
    Added,
    /// An internal point (an EVS vertex of a neighbouring level, §5.3).
    Internal,
}

/// A level's EVS vertices as candidates for its neighbours ([`LevelBuilder::evs_vertices`]).
#[derive(Clone, Debug, Default)]
pub struct EvsVertices {
    /// Of external triangles on one contour (`skeleton::evs_points_split`).
    pub one: Vec<Point2>,
    /// Of external triangles on two or more contours (between contours).
    pub two: Vec<Point2>,
    /// Of `one`, those inside a hole, with the hole each lies in
    /// (`skeleton::evs_points_by_hole`; sorted by point).
    pub by_hole: Vec<(u32, Point2)>,
    /// The level's holes (inner walls, `skeleton::hole_polygons`).
    pub hole_polygons: Vec<(u32, Vec<Point2>)>,
}

impl EvsVertices {
    /// The number of the level's holes.
    pub fn hole_count(&self) -> usize {
        self.hole_polygons.len()
    }

    /// The EVS vertices inside holes (of `one`), without their holes.
    fn in_holes(&self) -> impl Iterator<Item = Point2> + '_ {
        self.by_hole.iter().map(|&(_, p)| p)
    }

    /// The holes of this level that go on into a level whose holes are `other`: those whose
    /// interior overlaps the interior of one of them ([`hole_overlaps`]).
    pub fn holes_going_on(&self, other: &[(u32, Vec<Point2>)]) -> Vec<u32> {
        self.hole_polygons
            .iter()
            .filter(|(_, poly)| other.iter().any(|(_, q)| hole_overlaps(poly, q)))
            .map(|&(h, _)| h)
            .collect()
    }
}

/// The holes that go through a stack: chains of holes (inner walls) of adjacent levels whose
/// interiors overlap ([`hole_overlaps`]), from the first level with contours to
/// the last (`evs`: every level's EVS vertices, in stack order; `has_contours`: whether each
/// level has any). Each such chain is a tunnel
/// from the solid's bottom face to its top face, so a reconstruction of the stack has at least
/// this genus (summed over its shells): `psm::reconstruct_with` keeps no redo of lower genus.
/// The count is of connected components of the overlap graph (a hole that splits on the way
/// is one chain: the bound stays a lower bound).
pub fn through_holes(evs: &[EvsVertices], has_contours: &[bool]) -> usize {
    let used: Vec<usize> = (0..evs.len().min(has_contours.len()))
        .filter(|&i| has_contours[i])
        .collect();
    let (Some(&first), Some(&last)) = (used.first(), used.last()) else {
        return 0;
    };
    if first == last || evs[first].hole_count() == 0 || evs[last].hole_count() == 0 {
        return 0;
    }
    // Union–find over (level, hole) nodes, numbered level by level.
    let mut base = vec![0usize; evs.len() + 1];
    for (i, e) in evs.iter().enumerate() {
        base[i + 1] = base[i] + e.hole_count();
    }
    let mut sets = crate::mesh::halfedge::UnionFind::new(base[evs.len()]);
    for i in first..last {
        let (lo, hi) = (&evs[i], &evs[i + 1]);
        for (a, (_, pa)) in lo.hole_polygons.iter().enumerate() {
            for (b, (_, pb)) in hi.hole_polygons.iter().enumerate() {
                if hole_overlaps(pa, pb) {
                    sets.union((base[i] + a) as u32, (base[i + 1] + b) as u32);
                }
            }
        }
    }
    let mut roots = |level: usize| -> Vec<u32> {
        let mut r: Vec<u32> = (base[level]..base[level + 1])
            .map(|x| sets.find(x as u32))
            .collect();
        r.sort_unstable();
        r.dedup();
        r
    };
    let (bottom, top) = (roots(first), roots(last));
    bottom
        .iter()
        .filter(|r| top.binary_search(r).is_ok())
        .count()
}

/// Exact: do the interiors of the simple polygons `p` and `q` (either orientation) overlap?
/// Yes when two edges cross properly, when a piece of one boundary lies strictly inside the
/// other polygon, or when the two boundaries are the same curve (the same region); polygons
/// that only touch, at vertices or along edges, do not overlap. Each edge of one polygon is cut
/// at the other's vertices lying on it; without a proper crossing each open piece then lies
/// wholly inside the other polygon, outside it or on its boundary, which exact `orient2d` tests
/// decide at the piece's start ([`piece_against`]). Complete: if the interiors overlap and
/// neither boundary enters the other's interior, each interior lies in the other, so the two
/// are one region and every piece lies on the other's boundary.
pub fn hole_overlaps(p: &[Point2], q: &[Point2]) -> bool {
    if p.len() < 3 || q.len() < 3 {
        return false;
    }
    let (bp, bq) = (bbox(p), bbox(q));
    if bp[2] < bq[0] || bq[2] < bp[0] || bp[3] < bq[1] || bq[3] < bp[1] {
        return false;
    }
    // The common case first (holes that go on overlap widely): a vertex of one strictly
    // inside the other.
    let inside = |x: &Point2, poly: &[Point2]| point_in_polygon(*x, poly) == Some(true);
    if p.iter().any(|x| inside(x, q)) || q.iter().any(|x| inside(x, p)) {
        return true;
    }
    let crossing = (0..p.len()).any(|i| {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        (0..q.len()).any(|j| {
            crate::predicates::segment_intersection(a, b, q[j], q[(j + 1) % q.len()])
                == crate::predicates::SegmentIntersection::Proper
        })
    });
    if crossing {
        return true;
    }
    let (inside, on_boundary) = boundary_against(p, q);
    inside || on_boundary || boundary_against(q, p).0
}

/// Where an open piece of one polygon's boundary lies against another polygon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Piece {
    Inside,
    Outside,
    Boundary,
}

/// The boundary of `p` against `q` (no proper crossing between them): whether a piece lies
/// strictly inside `q`, and whether every piece lies on `q`'s boundary.
fn boundary_against(p: &[Point2], q: &[Point2]) -> (bool, bool) {
    let ccw = match polygon_orientation(q) {
        Sign::Positive => true,
        Sign::Negative => false,
        Sign::Zero => return (false, false),
    };
    let mut all_on = true;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        let mut cuts: Vec<Point2> = q
            .iter()
            .copied()
            .filter(|v| *v != a && *v != b && crate::predicates::on_segment(a, b, *v))
            .collect();
        cuts.sort_by(|u, v| crate::predicates::cmp_along(a, b, *u, *v));
        cuts.dedup();
        let mut from = a;
        for to in cuts.into_iter().chain(std::iter::once(b)) {
            match piece_against(from, to, q, ccw) {
                Piece::Inside => return (true, false),
                Piece::Outside => all_on = false,
                Piece::Boundary => {}
            }
            from = to;
        }
    }
    (false, all_on)
}

/// The open segment `(u, v)`, which meets no vertex of `q` and crosses none of its edges
/// properly, against `q` (`ccw`: its orientation): decided at `u` — at a vertex of `q` by the
/// direction to `v` against the interior angle there, on an edge of `q` by the side of `v`,
/// elsewhere by the even–odd test of `u`.
fn piece_against(u: Point2, v: Point2, q: &[Point2], ccw: bool) -> Piece {
    let n = q.len();
    let interior = |s: Sign| s == if ccw { Sign::Positive } else { Sign::Negative };
    if let Some(k) = q.iter().position(|&x| x == u) {
        // Traversed with the interior on the left.
        let (prev, next) = if ccw {
            (q[(k + n - 1) % n], q[(k + 1) % n])
        } else {
            (q[(k + 1) % n], q[(k + n - 1) % n])
        };
        let (o1, o2) = (orient2d(prev, u, v), orient2d(u, next, v));
        let along = |w: Point2, o: Sign| {
            o == Sign::Zero && crate::predicates::dot_sign(w, v, u) == Sign::Positive
        };
        if along(next, o2) || along(prev, o1) {
            return Piece::Boundary;
        }
        let left = |o: Sign| o == Sign::Positive;
        let inside = if orient2d(prev, u, next) == Sign::Positive {
            left(o1) && left(o2)
        } else {
            left(o1) || left(o2)
        };
        return if inside {
            Piece::Inside
        } else {
            Piece::Outside
        };
    }
    for j in 0..n {
        let (c, d) = (q[j], q[(j + 1) % n]);
        if crate::predicates::on_segment(c, d, u) {
            let o = orient2d(c, d, v);
            return if o == Sign::Zero {
                Piece::Boundary
            } else if interior(o) {
                Piece::Inside
            } else {
                Piece::Outside
            };
        }
    }
    match point_in_polygon(u, q) {
        Some(true) => Piece::Inside,
        _ => Piece::Outside,
    }
}

/// The EVS vertices of a classified level: within one contour and between contours
/// (`skeleton::evs_points_split`), of the first those inside a hole
/// (`skeleton::evs_points_by_hole`), and its holes.
pub fn evs_vertices_of(
    tree: &DeloneTree,
    contours: &[Vec<VertexId>],
) -> Result<EvsVertices, SkeletonError> {
    let cls = skeleton::classify(tree, contours)?;
    let (one, two) = skeleton::evs_points_split(tree, &cls, contours);
    let hole_polygons = skeleton::hole_polygons(tree, contours);
    let by_hole = if hole_polygons.is_empty() {
        Vec::new()
    } else {
        skeleton::evs_points_by_hole(tree, &cls, contours)
    };
    Ok(EvsVertices {
        one,
        two,
        by_hole,
        hole_polygons,
    })
}

/// A level's internal-point candidates from its neighbours' EVS vertices, as the PSM inserts
/// them: the arguments of [`LevelBuilder::add_internal_points`].
#[derive(Clone, Debug, Default)]
pub struct Candidates {
    /// Every neighbour's EVS vertices on one contour, and those between contours of a
    /// neighbour with no more contours than this level; without
    /// `continuing_hole_candidates`, not those inside a neighbour's hole that goes on into this
    /// level.
    pub candidates: Vec<Point2>,
    /// The EVS vertices between two contours of a neighbour with more contours (branching
    /// saddles; they may encroach a contour edge).
    pub bridging: Vec<Point2>,
    /// Of `candidates`, the floors of holes that end here (see [`Candidates::gather`]).
    pub holes: Vec<Point2>,
    /// The neighbours' EVS vertices inside holes that go on into this level (overlap one of
    /// its holes, [`hole_overlaps`]), offered or not.
    pub continuing: usize,
}

impl Candidates {
    /// The candidates of a level whose EVS vertices are `own`, with `contours` contours, from
    /// its `neighbours` (each with its contour count). `capped`: the first or last level of
    /// its run. Hole floors: with `continuing_hole_candidates` (the default), on a capped level
    /// every EVS vertex inside a neighbour's holes where it has more holes than this level;
    /// without, on every level those inside a neighbour's holes that overlap none of this
    /// level's, and the EVS vertices of the holes that do overlap one are not offered at all
    /// (a hole that goes on, shifted: a slanted wall, not a floor).
    pub fn gather(
        own: &EvsVertices,
        contours: usize,
        neighbours: &[(&EvsVertices, usize)],
        capped: bool,
        continuing_hole_candidates: bool,
    ) -> Candidates {
        let mut c = Candidates::default();
        for &(e, n) in neighbours {
            let going_on = if e.hole_polygons.is_empty() || own.hole_polygons.is_empty() {
                Vec::new()
            } else {
                e.holes_going_on(&own.hole_polygons)
            };
            // Sorted: `by_hole` is sorted by point.
            let on: Vec<Point2> = e
                .by_hole
                .iter()
                .filter(|(h, _)| going_on.contains(h))
                .map(|&(_, p)| p)
                .collect();
            c.continuing += on.len();
            let is_on = |p: &Point2| {
                on.binary_search_by(|q| crate::predicates::lex_cmp2(*q, *p))
                    .is_ok()
            };
            if continuing_hole_candidates || on.is_empty() {
                c.candidates.extend_from_slice(&e.one);
            } else {
                c.candidates.extend(e.one.iter().filter(|p| !is_on(p)));
            }
            if continuing_hole_candidates {
                if capped && e.hole_count() > own.hole_count() {
                    c.holes.extend(e.in_holes());
                }
            } else {
                c.holes.extend(e.in_holes().filter(|p| !is_on(p)));
            }
            if n > contours {
                c.bridging.extend_from_slice(&e.two);
            } else {
                c.candidates.extend_from_slice(&e.two);
            }
        }
        c
    }
}

/// `skeleton::slab_internal_points` as the PSM inserts them on a stack of the two levels of a
/// slab (both capped, default options: [`Candidates::gather`],
/// `skeleton::add_internal_points_branching`): each level gets the other's EVS vertices, the
/// encroaching ones between two of the other's contours when the other level has more
/// contours, the floors of the other's holes where it has more; a level whose conditions
/// cannot be re-established with the encroaching ones gets the non-encroaching ones only (its
/// `encroaching_inserted` is then 0). For `delone plot`.
pub fn slab_internal_points_bridging(
    lower_tree: &mut DeloneTree,
    lower_contours: &mut [Vec<VertexId>],
    upper_tree: &mut DeloneTree,
    upper_contours: &mut [Vec<VertexId>],
    max_rounds: usize,
) -> Result<skeleton::SlabInternalPoints, SkeletonError> {
    let lo = evs_vertices_of(lower_tree, lower_contours)?;
    let up = evs_vertices_of(upper_tree, upper_contours)?;
    let (nl, nu) = (lower_contours.len(), upper_contours.len());
    let for_lower = Candidates::gather(&lo, nl, &[(&up, nu)], true, true);
    let for_upper = Candidates::gather(&up, nu, &[(&lo, nl)], true, true);
    let add = |tree: &mut DeloneTree, contours: &mut [Vec<VertexId>], c: &Candidates| {
        skeleton::add_internal_points_branching(
            tree,
            contours,
            &c.candidates,
            &c.bridging,
            &c.holes,
            true,
            max_rounds,
        )
        .map(|(st, _)| st)
    };
    Ok(skeleton::SlabInternalPoints {
        lower: add(lower_tree, lower_contours, &for_lower)?,
        upper: add(upper_tree, upper_contours, &for_upper)?,
    })
}

/// One level after the common refinement.
#[derive(Clone, Debug)]
pub struct RefinedLevel {
    pub z: f64,
    pub points: Vec<Point2>,
    pub kinds: Vec<VertexKind>,
    /// The refined contours as vertex loops, oriented with the material on the left (outer walls
    /// counter-clockwise, inner walls clockwise, by nesting depth; SPEC.md §1).
    pub contours: Vec<Vec<u32>>,
    /// Delone triangles, counter-clockwise.
    pub triangles: Vec<[u32; 3]>,
    /// Per triangle: inside the material (internal region IR) or not (external region ER).
    pub internal: Vec<bool>,
    /// Directed edge → the triangle having it counter-clockwise.
    pub edge_tri: HashMap<(u32, u32), u32>,
    /// Per triangle, entry `k`: the triangle across its edge `(t[k], t[k + 1])`, [`NO_TRIANGLE`]
    /// on the hull (the walks of [`RefinedLevel::strictly_inside_from`] step by it).
    pub tri_nbr: Vec<[u32; 3]>,
    /// Directed contour edges (material on the left).
    pub contour_edges: HashSet<(u32, u32)>,
    /// Per vertex: the index of its contour in the level (input order), [`NO_CONTOUR`] for an
    /// internal point.
    pub vertex_contour: Vec<u32>,
    /// The internal points that are branching saddles or the floors of holes that end here:
    /// EVS vertices between two contours of a neighbouring level with more contours than this
    /// one, or inside one of its holes where it has more holes (the `bridging` and `holes`
    /// candidates of [`LevelBuilder::add_internal_points`]), sorted ids.
    pub saddles: Vec<u32>,
}

/// [`RefinedLevel::vertex_contour`] of a vertex on no contour.
pub const NO_CONTOUR: u32 = u32::MAX;

/// [`RefinedLevel::tri_nbr`] beyond the hull.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// Why a level could not be refined.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LevelError {
    #[error("level z = {z}: {what}")]
    Conditions { z: f64, what: String },
    #[error("level z = {z}: two contours share a vertex")]
    SharedVertex { z: f64 },
}

/// Counters of one level's refinement.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct LevelCounts {
    pub condition01: usize,
    pub condition2: usize,
    pub internal: usize,
    /// Of the internal points, the encroaching (bridging) candidates inserted.
    pub encroaching: usize,
    /// Whether the conditions could not be re-established with every candidate, so that only
    /// the non-encroaching ones were inserted.
    pub all_refused: bool,
}

// ---------------------------------------------------------------------------------------------
// Orientation and nesting (local stand-in for the contour module's forest).

/// Exact orientation of a simple polygon: the sign of the turn at its lexicographically lowest
/// vertex.
pub fn polygon_orientation(pts: &[Point2]) -> Sign {
    let n = pts.len();
    let mut k = 0;
    for i in 1..n {
        if crate::predicates::lex_cmp2(pts[i], pts[k]).is_lt() {
            k = i;
        }
    }
    orient2d(pts[(k + n - 1) % n], pts[k], pts[(k + 1) % n])
}

/// Exact even–odd test: is `p` strictly inside the polygon (`None` if on its boundary)?
pub fn point_in_polygon(p: Point2, poly: &[Point2]) -> Option<bool> {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        if crate::predicates::on_segment(a, b, p) {
            return None;
        }
        // Half-open rule on y: the edge counts if it straddles the horizontal line through p.
        let a_above = a.y > p.y;
        let b_above = b.y > p.y;
        if a_above != b_above {
            // Crossing to the right of p iff p is left of the upward-directed edge.
            let s = if b_above {
                orient2d(a, b, p)
            } else {
                orient2d(b, a, p)
            };
            if s == Sign::Positive {
                inside = !inside;
            }
        }
    }
    Some(inside)
}

/// Nesting depth of every contour of a level (number of contours strictly containing it).
pub fn nesting_depths(polys: &[Vec<Point2>]) -> Vec<usize> {
    let boxes: Vec<[f64; 4]> = polys.iter().map(|p| bbox(p)).collect();
    (0..polys.len())
        .map(|i| {
            let p = polys[i][0];
            (0..polys.len())
                .filter(|&j| {
                    j != i
                        && contains_box(&boxes[j], &boxes[i])
                        && point_in_polygon(p, &polys[j]) == Some(true)
                })
                .count()
        })
        .collect()
}

fn bbox(p: &[Point2]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for q in p {
        b[0] = b[0].min(q.x);
        b[1] = b[1].min(q.y);
        b[2] = b[2].max(q.x);
        b[3] = b[3].max(q.y);
    }
    b
}

fn contains_box(outer: &[f64; 4], inner: &[f64; 4]) -> bool {
    outer[0] <= inner[0] && outer[1] <= inner[1] && outer[2] >= inner[2] && outer[3] >= inner[3]
}

// ---------------------------------------------------------------------------------------------

/// A level being refined.
pub struct LevelBuilder {
    pub z: f64,
    pub tree: DeloneTree,
    pub contours: Vec<Vec<VertexId>>,
    /// Number of input contour vertices (ids `0..n_input` after the bulk load).
    n_input: usize,
    internal_ids: HashSet<u32>,
    /// Of `internal_ids`, the bridging candidates inserted (`RefinedLevel::saddles`).
    saddle_ids: HashSet<u32>,
    pub counts: LevelCounts,
    /// Where each contour came from (file, line, index in the file), for errors.
    sources: Vec<SourceRef>,
}

impl LevelBuilder {
    /// A condition error with the input contour it is about (the level's contour index alone
    /// does not find it in the file).
    fn cond_err(&self, e: ConditionError) -> LevelError {
        let whence = e
            .contour()
            .and_then(|c| self.sources.get(c))
            .map(|s| {
                let mut w = format!(" [input contour {}", s.contour_index);
                if let Some(f) = &s.file {
                    w += &format!(", {}", f.display());
                }
                if let Some(l) = s.line {
                    w += &format!(" line {l}");
                }
                w + "]"
            })
            .unwrap_or_default();
        LevelError::Conditions {
            z: self.z,
            what: format!("{e}{whence}"),
        }
    }
}

fn skel_err(z: f64) -> impl Fn(SkeletonError) -> LevelError {
    move |e| LevelError::Conditions {
        z,
        what: e.to_string(),
    }
}

impl LevelBuilder {
    /// Loads the contours of `level` (validated and oriented: material on the left).
    pub fn new(level: &Level) -> Result<Self, LevelError> {
        let z = level.z;
        let pts: Vec<Point2> = level
            .contours
            .iter()
            .flat_map(|c| c.points.iter().copied())
            .collect();
        let (tree, ids) = DeloneTree::bulk_load(&pts).map_err(|e| LevelError::Conditions {
            z,
            what: e.to_string(),
        })?;
        let mut contours = Vec::with_capacity(level.contours.len());
        let mut k = 0;
        for c in &level.contours {
            contours.push(ids[k..k + c.points.len()].to_vec());
            k += c.points.len();
        }
        if tree.num_vertices() != pts.len() {
            return Err(LevelError::SharedVertex { z });
        }
        Ok(LevelBuilder {
            z,
            tree,
            contours,
            n_input: pts.len(),
            internal_ids: HashSet::default(),
            saddle_ids: HashSet::default(),
            counts: LevelCounts::default(),
            sources: level.contours.iter().map(|c| c.source.clone()).collect(),
        })
    }

    /// Conditions 0/1 and 2 until neither adds a point (`conditions::satisfy_conditions`,
    /// Algorithm 5 around Algorithm 4).
    pub fn satisfy_conditions(&mut self) -> Result<(), LevelError> {
        let st = satisfy_conditions(&mut self.tree, &mut self.contours, DEFAULT_MAX_ROUNDS)
            .map_err(|e| self.cond_err(e))?;
        self.counts.condition01 += st.condition01_points;
        self.counts.condition2 += st.condition2_points;
        Ok(())
    }

    /// Algorithm 6 (`skeleton::add_internal_points_with`): the candidates strictly inside this
    /// level's material are inserted, then the conditions again — those of `candidates` where
    /// they do not encroach a contour edge, those of `bridging` (EVS vertices between two
    /// contours of the adjacent level: branching saddles, `skeleton::evs_points_split`) even
    /// where they do when `encroaching` (`skeleton::add_internal_points_branching`). Where the
    /// conditions cannot be re-established with those (a split point that does not round to a
    /// new vertex), the level as it was gets the non-encroaching ones of both lists only
    /// (`counts.all_refused`). `holes` (a subset of `candidates`): EVS vertices inside holes of
    /// an adjacent level with more holes than this one, the floors of holes that end here (the
    /// PSM passes them on a capped level only). One of them is skipped where another already
    /// inserted is its nearest vertex (`skeleton::add_internal_points_branching`, shadow); the
    /// inserted ones of `bridging` and `holes` are this level's [`RefinedLevel::saddles`].
    pub fn add_internal_points(
        &mut self,
        candidates: &[Point2],
        bridging: &[Point2],
        holes: &[Point2],
        encroaching: bool,
    ) -> Result<(), LevelError> {
        let (st, refused) = skeleton::add_internal_points_branching(
            &mut self.tree,
            &mut self.contours,
            candidates,
            bridging,
            holes,
            encroaching,
            DEFAULT_MAX_ROUNDS,
        )
        .map_err(skel_err(self.z))?;
        self.counts.all_refused |= refused;
        self.counts.encroaching += st.encroaching_inserted;
        self.counts.internal += st.inserted.len();
        self.counts.condition01 += st.conditions.condition01_points;
        self.counts.condition2 += st.conditions.condition2_points;
        self.internal_ids.extend(st.inserted.iter().map(|v| v.0));
        let raisable: Vec<Point2> = bridging.iter().chain(holes).copied().collect();
        self.mark_saddles(&raisable);
        Ok(())
    }

    /// The EVS vertices, within one contour and between contours
    /// (`skeleton::evs_points_split`), and of the first those inside a hole
    /// (`skeleton::evs_points_by_hole`); see [`evs_vertices_of`].
    pub fn evs_vertices(&self) -> Result<EvsVertices, LevelError> {
        evs_vertices_of(&self.tree, &self.contours).map_err(skel_err(self.z))
    }

    /// Marks the internal points at `pts` (any order) as saddles (`RefinedLevel::saddles`).
    fn mark_saddles(&mut self, pts: &[Point2]) {
        let mut pts = pts.to_vec();
        pts.sort_by(|p, q| crate::predicates::lex_cmp2(*p, *q));
        let tree = &self.tree;
        self.saddle_ids
            .extend(self.internal_ids.iter().copied().filter(|&v| {
                let p = tree.point(crate::delone_tree::VertexId(v));
                pts.binary_search_by(|q| crate::predicates::lex_cmp2(*q, p))
                    .is_ok()
            }));
    }

    /// The refined level as it stands.
    pub fn snapshot(&self) -> Result<RefinedLevel, LevelError> {
        if self.contours.is_empty() {
            return Ok(RefinedLevel {
                z: self.z,
                points: Vec::new(),
                kinds: Vec::new(),
                contours: Vec::new(),
                triangles: Vec::new(),
                internal: Vec::new(),
                edge_tri: HashMap::default(),
                tri_nbr: Vec::new(),
                contour_edges: HashSet::default(),
                vertex_contour: Vec::new(),
                saddles: Vec::new(),
            });
        }
        let cls = skeleton::classify(&self.tree, &self.contours).map_err(skel_err(self.z))?;
        let mut triangles = Vec::with_capacity(self.tree.num_triangles());
        let mut internal = Vec::with_capacity(self.tree.num_triangles());
        for t in self.tree.triangles() {
            triangles.push(self.tree.triangle(t).map(|v| v.0));
            internal.push(cls.side(t) == Some(Side::Internal));
        }
        let mut edge_tri =
            HashMap::with_capacity_and_hasher(triangles.len() * 3, Default::default());
        for (t, tri) in triangles.iter().enumerate() {
            for i in 0..3 {
                edge_tri.insert((tri[i], tri[(i + 1) % 3]), t as u32);
            }
        }
        let tri_nbr: Vec<[u32; 3]> = triangles
            .iter()
            .map(|tri| {
                [0, 1, 2].map(|i| {
                    edge_tri
                        .get(&(tri[(i + 1) % 3], tri[i]))
                        .copied()
                        .unwrap_or(NO_TRIANGLE)
                })
            })
            .collect();
        let contours: Vec<Vec<u32>> = self
            .contours
            .iter()
            .map(|c| c.iter().map(|v| v.0).collect())
            .collect();
        let mut contour_edges = HashSet::default();
        for c in &contours {
            for k in 0..c.len() {
                contour_edges.insert((c[k], c[(k + 1) % c.len()]));
            }
        }
        let points = self.tree.points().to_vec();
        let mut vertex_contour = vec![NO_CONTOUR; points.len()];
        for (k, c) in contours.iter().enumerate() {
            for &v in c {
                vertex_contour[v as usize] = k as u32;
            }
        }
        let kinds = (0..points.len() as u32)
            .map(|v| {
                if (v as usize) < self.n_input {
                    VertexKind::Contour
                } else if self.internal_ids.contains(&v) {
                    VertexKind::Internal
                } else {
                    VertexKind::Added
                }
            })
            .collect();
        Ok(RefinedLevel {
            z: self.z,
            points,
            kinds,
            contours,
            triangles,
            internal,
            edge_tri,
            tri_nbr,
            contour_edges,
            vertex_contour,
            saddles: {
                let mut v: Vec<u32> = self.saddle_ids.iter().copied().collect();
                v.sort_unstable();
                v
            },
        })
    }
}

/// Where a point lies against a level's material ([`RefinedLevel::side_from`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MaterialSide {
    Inside,
    Outside,
    /// On a contour edge or vertex.
    Boundary,
}

/// Circumcenter in f64 (a construction; `None` for a degenerate triangle).
pub fn circumcenter(a: Point2, b: Point2, c: Point2) -> Option<Point2> {
    let bx = b.x - a.x;
    let by = b.y - a.y;
    let cx = c.x - a.x;
    let cy = c.y - a.y;
    let d = 2.0 * (bx * cy - by * cx);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    let x = a.x + (cy * b2 - by * c2) / d;
    let y = a.y + (bx * c2 - cx * b2) / d;
    (x.is_finite() && y.is_finite()).then(|| Point2::new(x, y))
}

impl RefinedLevel {
    /// Whether the Delone edge `(a, b)` is solid: at least one flanking triangle is internal
    /// (contour edges and internal edges; "i-solid" of §6.4).
    pub fn edge_solid(&self, a: u32, b: u32) -> bool {
        [(a, b), (b, a)].iter().any(|e| {
            self.edge_tri
                .get(e)
                .is_some_and(|&t| self.internal[t as usize])
        })
    }

    /// Whether the point `m` lies strictly inside this level's material: a visibility walk
    /// (exact `orient2d`) from the triangle on the Delone edge `(a, b)` to the triangle holding
    /// `m`, whose class decides. A point on a contour edge or on a vertex, outside the
    /// triangulation, or (as a guard) a walk longer than the triangle count, is not strictly
    /// inside.
    pub fn strictly_inside_from(&self, m: Point2, a: u32, b: u32) -> bool {
        self.side_from(m, a, b) == Some(MaterialSide::Inside)
    }

    /// Whether `m` lies strictly outside this level's material (in an external triangle, not
    /// on a contour edge or vertex, or beyond the triangulation's hull): the walk of
    /// [`Self::strictly_inside_from`].
    pub fn strictly_outside_from(&self, m: Point2, a: u32, b: u32) -> bool {
        self.side_from(m, a, b) == Some(MaterialSide::Outside)
    }

    /// The side of the material `m` lies on, by a visibility walk from the triangle on the
    /// Delone edge `(a, b)`; `None` when the edge is not a Delone edge or the walk does not
    /// end (a guard).
    fn side_from(&self, m: Point2, a: u32, b: u32) -> Option<MaterialSide> {
        let start = self
            .edge_tri
            .get(&(a, b))
            .or_else(|| self.edge_tri.get(&(b, a)));
        let &start = start?;
        let mut t = start;
        for _ in 0..=self.triangles.len() {
            let tri = self.triangles[t as usize];
            let mut next = None;
            let mut on_boundary = false;
            for k in 0..3 {
                let (p, q) = (tri[k], tri[(k + 1) % 3]);
                let (pp, pq) = (self.points[p as usize], self.points[q as usize]);
                match orient2d(pp, pq, m) {
                    Sign::Negative => {
                        let n = self.tri_nbr[t as usize][k];
                        next = Some((n != NO_TRIANGLE).then_some(n));
                        break;
                    }
                    Sign::Zero if m == pp || m == pq || self.is_contour_edge(p, q) => {
                        on_boundary = true;
                    }
                    _ => {}
                }
            }
            match next {
                // Beyond a hull edge: outside the triangulation.
                Some(None) => return Some(MaterialSide::Outside),
                Some(Some(u)) => t = u,
                None if on_boundary => return Some(MaterialSide::Boundary),
                None if self.internal[t as usize] => return Some(MaterialSide::Inside),
                None => return Some(MaterialSide::Outside),
            }
        }
        None
    }

    /// Whether `a b` is a contour edge, in either direction.
    pub fn is_contour_edge(&self, a: u32, b: u32) -> bool {
        self.contour_edges.contains(&(a, b)) || self.contour_edges.contains(&(b, a))
    }

    /// The neighbours of every vertex (Delone edges).
    pub fn adjacency(&self) -> Vec<Vec<u32>> {
        let mut adj = vec![Vec::new(); self.points.len()];
        for &(a, b) in self.edge_tri.keys() {
            adj[a as usize].push(b);
            if !self.edge_tri.contains_key(&(b, a)) {
                adj[b as usize].push(a);
            }
        }
        for l in &mut adj {
            l.sort_unstable();
            l.dedup();
        }
        adj
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contour::Contour;

    /// `hole_overlaps` against the cases it must tell apart: the same square (either
    /// orientation), squares sharing an edge, a corner or part of an edge only, apart, one
    /// inside the other, overlaps along collinear edges with no vertex strictly inside the
    /// other (pixel-aligned holes: missed before session 20), a vertex on an edge pointing in
    /// or out, a reflex corner, and a cross of two rectangles (only crossing edges).
    #[test]
    fn hole_overlaps_decides_interior_overlap_exactly() {
        let p = Point2::new;
        let rect = |x: f64, y: f64, w: f64, h: f64| {
            vec![p(x, y), p(x + w, y), p(x + w, y + h), p(x, y + h)]
        };
        let sq = |x: f64, y: f64, s: f64| rect(x, y, s, s);
        let a = sq(0.0, 0.0, 1.0);
        let mut cw = a.clone();
        cw.reverse();
        assert!(hole_overlaps(&a, &a), "the same polygon");
        assert!(
            hole_overlaps(&a, &cw),
            "the same region, either orientation"
        );
        assert!(!hole_overlaps(&a, &sq(1.0, 0.0, 1.0)), "a shared edge");
        assert!(!hole_overlaps(&a, &sq(1.0, 1.0, 1.0)), "a shared corner");
        assert!(
            !hole_overlaps(&a, &sq(1.0, 0.5, 1.0)),
            "touching along part of an edge"
        );
        assert!(!hole_overlaps(&a, &sq(3.0, 0.0, 1.0)));
        assert!(hole_overlaps(&a, &sq(-1.0, -1.0, 3.0)), "inside");
        assert!(hole_overlaps(&sq(-1.0, -1.0, 3.0), &a), "around");
        // Edges on the same lines, no vertex strictly inside the other, no proper crossing:
        // the pixel-aligned case.
        assert!(
            hole_overlaps(&a, &sq(0.6, 0.0, 1.0)),
            "shifted along collinear edges"
        );
        assert!(
            hole_overlaps(&a, &rect(0.0, 0.0, 1.0, 2.0)),
            "three edges shared"
        );
        assert!(hole_overlaps(&a, &rect(0.0, 0.0, 0.5, 1.0)), "half of it");
        // A vertex of one on an edge of the other, pointing in or out.
        let tri_in = vec![p(0.5, 0.0), p(0.8, 0.5), p(0.2, 0.5)];
        assert!(hole_overlaps(&a, &tri_in));
        let tri_out = vec![p(0.5, 0.0), p(0.8, -0.5), p(0.2, -0.5)];
        assert!(!hole_overlaps(&a, &tri_out));
        // A reflex vertex: an L whose notch holds a square touching it at the corner.
        let l = vec![
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 1.0),
            p(1.0, 1.0),
            p(1.0, 2.0),
            p(0.0, 2.0),
        ];
        assert!(!hole_overlaps(&l, &sq(1.0, 1.0, 1.0)), "in the notch");
        assert!(
            hole_overlaps(&l, &sq(0.5, 0.5, 1.0)),
            "over the reflex corner"
        );
        let (w, t) = (rect(-2.0, 0.0, 4.0, 1.0), rect(0.25, -2.0, 0.5, 4.0));
        assert!(hole_overlaps(&w, &t), "crossing edges only");
        assert!(!hole_overlaps(&w, &sq(5.0, 5.0, 1.0)));
    }

    /// Chains of overlapping holes from the first level to the last are counted, one per
    /// connected chain: a tube (1), a tube whose hole splits in two and merges again (still
    /// 1), two tubes side by side (2), a blind hole, a bubble and a hole that jumps aside (0),
    /// and levels without contours at either end do not count as first or last.
    #[test]
    fn through_holes_counts_chains_from_first_to_last_level() {
        let p = Point2::new;
        let sq = |x: f64, y: f64, s: f64| vec![p(x, y), p(x + s, y), p(x + s, y + s), p(x, y + s)];
        let level = |holes: &[(f64, f64, f64)]| EvsVertices {
            by_hole: holes
                .iter()
                .enumerate()
                .map(|(k, &(x, y, s))| (k as u32 + 1, p(x + s / 2.0, y + s / 2.0)))
                .collect(),
            hole_polygons: holes
                .iter()
                .enumerate()
                .map(|(k, &(x, y, s))| (k as u32 + 1, sq(x, y, s)))
                .collect(),
            ..EvsVertices::default()
        };
        let count = |levels: &[&[(f64, f64, f64)]]| {
            let evs: Vec<EvsVertices> = levels.iter().map(|h| level(h)).collect();
            through_holes(&evs, &vec![true; levels.len()])
        };
        let a: &[(f64, f64, f64)] = &[(0.0, 0.0, 1.0)];
        let shifted: &[(f64, f64, f64)] = &[(0.6, 0.0, 1.0)];
        let aside: &[(f64, f64, f64)] = &[(3.0, 0.0, 1.0)];
        let split: &[(f64, f64, f64)] = &[(-0.5, 0.0, 0.8), (0.7, 0.0, 0.8)];
        let two: &[(f64, f64, f64)] = &[(0.0, 0.0, 1.0), (5.0, 0.0, 1.0)];
        let none: &[(f64, f64, f64)] = &[];
        assert_eq!(count(&[a, a]), 1, "a straight tube (the same polygon)");
        assert_eq!(count(&[a, shifted, a]), 1, "a tube that shifts and back");
        assert_eq!(count(&[a, split, a]), 1, "a hole that splits and merges");
        assert_eq!(count(&[two, two, two]), 2);
        assert_eq!(count(&[none, a, a]), 0, "a blind hole");
        assert_eq!(count(&[none, a, none]), 0, "a bubble");
        assert_eq!(count(&[a, aside]), 0, "a hole that jumps aside");
        assert_eq!(count(&[a]), 0, "one level");
        // Empty levels at the ends are not the first or last level.
        let evs: Vec<EvsVertices> = [none, a, a, none].iter().map(|h| level(h)).collect();
        assert_eq!(through_holes(&evs, &[false, true, true, false]), 1);
        assert_eq!(through_holes(&evs, &[true, true, true, false]), 0);
    }

    /// A condition error names the input contour (index, file, line), not only the level's
    /// own contour number: the thin wedge's obtuse apex faces an edge whose split point is not
    /// representable (see `tests/psm_level_conditions.rs::very_thin_polygons`).
    #[test]
    fn condition_errors_name_the_input_contour() {
        let p = Point2::new;
        let level = Level {
            z: 2.5,
            contours: vec![Contour {
                points: vec![p(0.0, 0.0), p(1.0, 1e-9), p(1e6, 0.5), p(1.0, 2e-9)],
                source: SourceRef {
                    file: Some("stack.slc".into()),
                    line: Some(12),
                    contour_index: 7,
                },
            }],
        };
        let mut b = LevelBuilder::new(&level).unwrap();
        match b.satisfy_conditions() {
            Err(LevelError::Conditions { z, what }) => {
                assert_eq!(z, 2.5);
                assert!(
                    what.contains("[input contour 7, stack.slc line 12]")
                        && what.contains("is vertex")
                        && what.contains("condition 2"),
                    "{what}"
                );
            }
            other => panic!("expected a condition error, got {other:?}"),
        }
    }
}
