//! The Joint Voronoi Diagram (JVD) of a slab (thesis §5.4, special cases §6.3, Algorithms
//! 7–12; SPEC.md §4 items 4–5), and through it the exact 3D Delone (Delaunay)
//! tetrahedralization of the slab's points.
//!
//! Abbreviations (the thesis's): JVD — Joint Voronoi Diagram; VV / VE — Voronoi vertex / edge;
//! T1 — a node on a Voronoi vertex of level 1 (tetrahedron: a level-1 Delone triangle plus the
//! level-2 vertex nearest to its circumcenter); T2 — likewise with the levels swapped; T12 — a
//! node where a Voronoi edge of level 1 crosses one of level 2 (tetrahedron: the two dual
//! Delone edges). In code the thesis's level 1 / level 2 are `level` 0 / 1 ([`JvdVertex`]).
//!
//! # Why the JVD is the 3D Delone tetrahedralization
//! Every point of the two planes z = z₀, z₁ is a lifted input point. For any x in the plane
//! there is exactly one sphere centred on the vertical line through x that touches the
//! nearest level-0 points to x and the nearest level-1 points to x (the height `cz` of the
//! centre solves a linear equation), and it is empty. So the 3D Delone cells are dual to the
//! overlay of the two projected Voronoi diagrams: a Voronoi vertex of one level inside a cell
//! of the other (T1, T2), two crossing Voronoi edges (T12).
//!
//! # Exact decisions (all through `crate::predicates`, on the lifted points)
//! * **Nearest vertex.** For a triangle `abc` of one level and vertices `p`, `q` of the other,
//!   the sphere through `a, b, c, p` is centred above the circumcenter `v` of `abc`, so `q`
//!   (on `p`'s plane) is inside it iff `|v − q| < |v − p|`. With `abc` counter-clockwise,
//!   `orient3d(a, b, c, p)` is `Positive` iff `p`'s plane lies below `abc`'s (Shewchuk's
//!   convention); hence "q nearer" is `insphere(a, b, c, p, q) · [z_p < z_a ? +1 : −1] > 0`.
//! * **Crossing Voronoi edges.** The Voronoi edge of the Delone edge `ab` (flanked by `c`, `d`)
//!   is the part of the bisector of `ab` nearer to `a, b` than to `c` and `d`; the two
//!   bisectors of `ab` and `pq` meet at the projection of the centre of the sphere through
//!   `a, b, p, q`, so the Voronoi edges cross iff `c, d, r, s` are all outside that sphere:
//!   `insphere(a, b, p, q, f) · orient3d(a, b, p, q) < 0` for each flank `f`. A missing flank
//!   (hull edge: Voronoi ray; collinear level: Voronoi line) drops its condition. Parallel
//!   Delone edges (`orient3d(a, b, p, q) = 0`, a flat tetrahedron) have parallel bisectors.
//!
//! # Degeneracies: one uniform symbolic perturbation
//! Level 1 is translated in the plane by `δ = (ε, ε²)`, `ε → 0⁺` (the thesis's "virtual
//! displacement of level j", §6.3.1, applied once for the whole slab). Translation keeps each
//! level's own Delone triangulation (the given one, co-circular choices included) and makes
//! the overlay generic: no Voronoi vertex of one level on a Voronoi edge or vertex of the
//! other, and no overlapping Voronoi edges (parallel bisectors stay apart). All perturbed signs
//! reduce to the unperturbed predicate plus, on an exact zero, a term linear in `δ`, whose
//! sign is a lexicographic comparison of input coordinates times `orient2d`/`orient3d` signs
//! ([`decide`] documents each formula). The perturbed triangulation has no flat tetrahedron
//! (a T1/T2 has a proper base and its apex off the base's plane; a T12 on parallel edges
//! never arises), and its spheres are empty up to the boundary in the limit, so it is a
//! Delone tetrahedralization of the unperturbed points whose bottom and top are the two given
//! 2D Delone triangulations. In the thesis's terms: in Algorithm 7 the elected apex is the
//! lexicographically smaller of the two (for a level-1 Voronoi vertex) or larger (for a
//! level-2 one); in Algorithms 9–10 the two apices and the T12s follow from the same rule,
//! so every special case is resolved into one of the valid configurations the thesis lists
//! (for 1ab23c not necessarily the one with a single T12).
//!
//! The special cases are still detected exactly (insphere == 0 in the walks) and counted in
//! [`JvdStats`]: Voronoi vertex on Voronoi edge (five co-spherical points, per level), vertex
//! on vertex with three co-circular points per level told apart by Algorithm 8 (1a2b3c,
//! 1ab23c, and "aligned" when an edge direction of one level equals one of the other, which
//! the thesis does not list), and vertex on vertex with more co-circular points.
//!
//! # Complexity
//! Not the thesis's all-pairs intersection (§12.1). The nearest vertex of each triangle is
//! found by a greedy walk on the other level's Delone graph starting from the answer of an
//! adjacent triangle (breadth-first over the triangles); each Voronoi edge of level 0 is then
//! followed across the cells of level 1 from the cell of one endpoint to the cell of the
//! other (rays: until no further crossing), each step testing the Delone neighbours of the
//! current cell's vertex. Cost O(n + m + k·Δ) after the two Delone trees, Δ the mean degree,
//! k the number of tetrahedra. If level 0 has no triangle (≤ 2 points, or collinear) the
//! Voronoi edges of level 1 are followed across level 0's parallel Voronoi lines instead; if
//! neither level has a triangle, all pairs of Voronoi lines are tested (every non-parallel
//! pair crosses, so that is output-sensitive but for parallel levels). The walks run in
//! parallel (rayon) in fixed chunks; the output does not depend on the scheduling.
//!
//! # Speed (design choices; figures in `benches/README.md`)
//! * **Floating-point filter** in front of the nearest-vertex decision: "q nearer than p to
//!   the circumcenter of t" has the sign of `incircle(t, q) − incircle(t, p)` (the in-circle
//!   polynomial is `K (R² − |x − v|²)`, `K > 0`), evaluated in f64 with Shewchuk's stage-A
//!   error bound (doubled); only what the bound does not certify (in particular every exact
//!   tie) goes to the exact lifted `insphere`. The filter only ever answers a sign it has
//!   proved, so every decision stays exact ([`decide`]).
//! * **Crossings as two side signs**: the Voronoi edge of a level-1 Delone edge crosses the
//!   bisector line of the walking level-0 edge iff its two endpoints (circumcenters) are
//!   nearer to different ends of that edge: two filtered nearest-vertex signs, cached per
//!   cell. In a cell after the first that is the whole test (the walk leaves the convex cell
//!   through exactly one other edge); in the first cell it selects the candidates for the full
//!   perturbed test, which also decides every exact zero and every Voronoi ray.
//! * **Spatial order**: each level's triangles are renumbered by their largest vertex id, so
//!   that the walks (in storage order, each starting from a treated neighbour's answer) and
//!   the edges listed from the triangles touch memory coherently.

mod build;
pub(crate) mod decide;
mod level;
mod special;
mod valid;

use crate::delone_tree::{DeloneError, DeloneTree, VertexId};
use crate::predicates::{EXACT_RANGE, Point2, Point3, check_coordinate};
use thiserror::Error;

/// A vertex of the slab: `level` 0 (the thesis's level 1, at `z[0]`) or 1 (level 2, `z[1]`),
/// and its id in that level's Delone tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JvdVertex {
    pub level: u8,
    pub v: VertexId,
}

/// A node of the JVD (index into [`Jvd::nodes`] and [`Jvd::tets`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

impl NodeId {
    #[inline]
    pub fn idx(self) -> usize {
        self.0 as usize
    }
}

/// The kind of a node (§5.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    T1,
    T2,
    T12,
}

/// A node of the JVD with the Delone elements that define it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JvdNode {
    /// Voronoi vertex of level 0: its Delone triangle (ccw, level-0 ids) and the nearest
    /// level-1 vertex.
    T1 {
        triangle: [VertexId; 3],
        apex: VertexId,
    },
    /// Voronoi vertex of level 1: its Delone triangle (ccw, level-1 ids) and the nearest
    /// level-0 vertex.
    T2 {
        triangle: [VertexId; 3],
        apex: VertexId,
    },
    /// Crossing of the Voronoi edges of the level-0 Delone edge `edge1` and the level-1 Delone
    /// edge `edge2`.
    T12 {
        edge1: (VertexId, VertexId),
        edge2: (VertexId, VertexId),
    },
}

impl JvdNode {
    pub fn kind(&self) -> NodeKind {
        match self {
            JvdNode::T1 { .. } => NodeKind::T1,
            JvdNode::T2 { .. } => NodeKind::T2,
            JvdNode::T12 { .. } => NodeKind::T12,
        }
    }
}

/// Counts per node type and special case (§6.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct JvdStats {
    pub t1: usize,
    pub t2: usize,
    pub t12: usize,
    /// Voronoi vertices of level `i` (one per Delone triangle) lying on a Voronoi edge of the
    /// other level: five co-spherical points (§6.3.1, Algorithm 7).
    pub vertex_on_edge: [usize; 2],
    /// Voronoi vertex on Voronoi vertex, edges alternating (§6.3.2, Algorithms 8–9).
    pub vertex_on_vertex_1a2b3c: usize,
    /// Voronoi vertex on Voronoi vertex, two consecutive edges of one level (Algorithms 8,
    /// 10–12).
    pub vertex_on_vertex_1ab23c: usize,
    /// Voronoi vertex on Voronoi vertex with a Voronoi edge of one level along one of the
    /// other (parallel Delone edges; not a thesis sub-case).
    pub vertex_on_vertex_aligned: usize,
    /// Voronoi vertex on Voronoi vertex with more than three co-circular points on a level
    /// (more than six co-spherical points), counted per level-0 Delone triangle.
    pub vertex_on_vertex_more: usize,
    /// Exact zeros met by nearest-vertex comparisons (resolved by the perturbation).
    pub nearest_ties: u64,
    /// Exact zeros met by Voronoi-edge crossing tests (resolved by the perturbation).
    pub crossing_ties: u64,
    /// Crossing tests on parallel Delone edges (whose tetrahedron would be flat).
    pub parallel_pairs: u64,
}

/// Why a JVD could not be built or is not valid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum JvdError {
    #[error("level {level} of the slab has no point")]
    EmptyLevel { level: u8 },
    #[error("the two levels of the slab are on the same plane z = {z}")]
    SamePlane { z: f64 },
    #[error("level {level}: plane height z = {z} is not admissible: {source}")]
    BadHeight {
        level: u8,
        z: f64,
        #[source]
        source: crate::predicates::PredicateError,
    },
    #[error("level {level}: {source}")]
    Delone {
        level: u8,
        #[source]
        source: DeloneError,
    },
    #[error("level {level}: the given triangulation is not usable: {what}")]
    BadTriangulation { level: u8, what: String },
    #[error("internal inconsistency of the JVD construction: {0}")]
    Internal(String),
    #[error("invalid JVD: {0}")]
    Invalid(String),
}

/// The Joint Voronoi Diagram of a slab and its tetrahedra.
///
/// `nodes[i]` and `tets[i]` describe the same node: T1 nodes first (one per level-0 Delone
/// triangle, ordered by the triangle's largest vertex id, ties in the order of the tree's
/// `triangles()` or of the given list: a spatially coherent order for the walks), then T2,
/// then T12. Each tetrahedron is
/// positively oriented (`orient3d(t[0], t[1], t[2], t[3]) == Positive` on the lifted points);
/// `neighbors[i][j]` is the node sharing the face opposite `tets[i][j]` (`None` on the convex
/// hull). Those face adjacencies are the edges of the JVD graph (T1–T1, T1–T12, T12–T12,
/// T12–T2, T2–T2; never T1–T2).
#[derive(Clone, Debug)]
pub struct Jvd {
    /// Plane of each level.
    pub z: [f64; 2],
    /// Points of each level, indexed by `VertexId`.
    pub points: [Vec<Point2>; 2],
    pub tets: Vec<[JvdVertex; 4]>,
    pub nodes: Vec<JvdNode>,
    neighbors: Vec<[u32; 4]>,
    pub stats: JvdStats,
}

impl Jvd {
    /// The JVD of the slab whose level 0 (at `z0`) and level 1 (at `z1`) are given by their
    /// Delone trees.
    pub fn build(
        tree0: &DeloneTree,
        z0: f64,
        tree1: &DeloneTree,
        z1: f64,
    ) -> Result<Jvd, JvdError> {
        check_heights(z0, z1)?;
        let (l0, l1) = rayon::join(
            || level::Level::from_tree(0, tree0, z0),
            || level::Level::from_tree(1, tree1, z1),
        );
        build::build(l0?, l1?)
    }

    /// The same from raw Delone triangulations (counter-clockwise triangles over distinct
    /// points): for tests and for callers with their own triangulator. The triangulations are
    /// trusted to be Delone; [`is_valid`](Self::is_valid) checks the result.
    pub fn from_triangulations(
        points0: &[Point2],
        tris0: &[[u32; 3]],
        z0: f64,
        points1: &[Point2],
        tris1: &[[u32; 3]],
        z1: f64,
    ) -> Result<Jvd, JvdError> {
        check_heights(z0, z1)?;
        for (lv, pts) in [(0u8, points0), (1u8, points1)] {
            for p in pts {
                for v in [p.x, p.y] {
                    check_coordinate(v, &EXACT_RANGE, "input").map_err(|source| {
                        JvdError::BadTriangulation {
                            level: lv,
                            what: format!("point ({}, {}): {source}", p.x, p.y),
                        }
                    })?;
                }
            }
        }
        let l0 = level::Level::from_triangles(0, points0.to_vec(), tris0.to_vec(), z0)?;
        let l1 = level::Level::from_triangles(1, points1.to_vec(), tris1.to_vec(), z1)?;
        build::build(l0, l1)
    }

    pub fn num_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// The lifted point of a slab vertex.
    pub fn point3(&self, v: JvdVertex) -> Point3 {
        self.points[v.level as usize][v.v.idx()].lift(self.z[v.level as usize])
    }

    /// The node across the face of `n` opposite its `j`-th vertex.
    pub fn neighbor(&self, n: NodeId, j: usize) -> Option<NodeId> {
        let m = *self.neighbors.get(n.idx())?.get(j)?;
        (m != level::NONE).then_some(NodeId(m))
    }

    /// The face adjacency: entry `j` of node `i` is the node across the face opposite
    /// `tets[i][j]`, `u32::MAX` on the convex hull.
    pub fn adjacency(&self) -> &[[u32; 4]] {
        &self.neighbors
    }

    /// The edges of the JVD graph, each once as `(a, b)` with `a < b`.
    pub fn graph_edges(&self) -> Vec<(NodeId, NodeId)> {
        let mut out = Vec::new();
        for (i, nb) in self.neighbors.iter().enumerate() {
            for &m in nb {
                if m != level::NONE && (i as u32) < m {
                    out.push((NodeId(i as u32), NodeId(m)));
                }
            }
        }
        out
    }

    /// Exact check that the tetrahedra form a Delone tetrahedralization of the slab's points
    /// (see [`valid`]): every tetrahedron positively oriented (non-flat); every interior face
    /// shared by exactly two tetrahedra lying on opposite sides of it, and the stored
    /// adjacency agreeing; every interior face locally Delone (the opposite apex not strictly
    /// inside the other's sphere); the boundary a closed 2-manifold of Euler characteristic 2
    /// whose faces are facets of the convex hull (no point strictly outside); every point a
    /// vertex. Costs O(k log k + n·h) (h: boundary faces not on a level plane).
    pub fn is_valid(&self) -> Result<(), JvdError> {
        valid::check(self)
    }
}

fn check_heights(z0: f64, z1: f64) -> Result<(), JvdError> {
    for (level, z) in [(0u8, z0), (1u8, z1)] {
        check_coordinate(z, &EXACT_RANGE, "input").map_err(|source| JvdError::BadHeight {
            level,
            z,
            source,
        })?;
    }
    if z0 == z1 {
        return Err(JvdError::SamePlane { z: z0 });
    }
    Ok(())
}

/// Builds both Delone trees (bulk load) and the JVD of the slab: `level1` at `z1` becomes
/// level 0, `level2` at `z2` level 1. Vertex ids are the trees' (insertion order); duplicate
/// points within a level share a vertex id. See [`build_jvd_from_points_with_ids`] for the
/// input-to-id maps.
pub fn build_jvd_from_points(
    level1: &[Point2],
    z1: f64,
    level2: &[Point2],
    z2: f64,
) -> Result<Jvd, JvdError> {
    build_jvd_from_points_with_ids(level1, z1, level2, z2).map(|(j, _)| j)
}

/// [`build_jvd_from_points`], also returning for each level the vertex id of every input point.
pub fn build_jvd_from_points_with_ids(
    level1: &[Point2],
    z1: f64,
    level2: &[Point2],
    z2: f64,
) -> Result<(Jvd, [Vec<VertexId>; 2]), JvdError> {
    check_heights(z1, z2)?;
    let (t0, t1) = rayon::join(
        || DeloneTree::bulk_load(level1),
        || DeloneTree::bulk_load(level2),
    );
    let (t0, ids0) = t0.map_err(|source| JvdError::Delone { level: 0, source })?;
    let (t1, ids1) = t1.map_err(|source| JvdError::Delone { level: 1, source })?;
    Ok((Jvd::build(&t0, z1, &t1, z2)?, [ids0, ids1]))
}
