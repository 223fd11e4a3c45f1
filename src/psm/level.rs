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
//! LOCAL STAND-INS (helper `psm`): the conditions, the EVS and the internal/external labels
//! below duplicate in minimal form what `psm::conditions` / `psm::skeleton` are to provide; they
//! were written because those files were still empty. Exact: every decision is an
//! `orient2d`/`incircle` sign or an exact dot-product sign ([`dot_sign`]).

use super::local_dt::LocalDelone;
use crate::contour::Level;
use crate::predicates::{Point2, Sign, orient2d};
use std::collections::{HashMap, HashSet};

/// Where a vertex of a refined level comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum VertexKind {
    /// An input contour vertex.
    Contour,
    /// A midpoint added for condition 0/1 (§5.1).
    Condition01,
    /// An orthogonal projection added for condition 2 (§5.2).
    Condition2,
    /// An internal point (an EVS vertex of a neighbouring level, §5.3).
    Internal,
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
    /// Nesting depth of each contour in the level's forest (even: outer wall).
    pub depth: Vec<usize>,
    /// Delone triangles, counter-clockwise.
    pub triangles: Vec<[u32; 3]>,
    /// Per triangle: inside the material (internal region IR) or not (external region ER).
    pub internal: Vec<bool>,
    /// Directed edge → the triangle having it counter-clockwise.
    pub edge_tri: HashMap<(u32, u32), u32>,
    /// Directed contour edges (material on the left).
    pub contour_edges: HashSet<(u32, u32)>,
}

/// Why a level could not be refined.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LevelError {
    #[error("level z = {z}: the conditions did not converge after {rounds} rounds")]
    NoConvergence { z: f64, rounds: usize },
    #[error("level z = {z}: contour {contour} has fewer than 3 distinct vertices")]
    Degenerate { z: f64, contour: usize },
    #[error("level z = {z}: contour {contour} shares vertex ({x}, {y}) with another contour")]
    SharedVertex {
        z: f64,
        contour: usize,
        x: f64,
        y: f64,
    },
}

/// Counters of one level's refinement.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct LevelCounts {
    pub condition01: usize,
    pub condition2: usize,
    pub internal: usize,
}

// ---------------------------------------------------------------------------------------------
// Exact sign of a dot product (condition 2 needs "is the angle at c obtuse").

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// Exact sign of a sum of f64 terms (Shewchuk's grow-expansion, then the largest term).
fn exact_sum_sign(terms: &[f64]) -> Sign {
    let mut e: Vec<f64> = Vec::with_capacity(terms.len());
    for &t in terms {
        let mut q = t;
        let mut out = Vec::with_capacity(e.len() + 1);
        for &x in &e {
            let (s, err) = two_sum(q, x);
            if err != 0.0 {
                out.push(err);
            }
            q = s;
        }
        if q != 0.0 {
            out.push(q);
        }
        e = out;
    }
    match e.last() {
        Some(&v) if v > 0.0 => Sign::Positive,
        Some(&v) if v < 0.0 => Sign::Negative,
        _ => Sign::Zero,
    }
}

/// Exact sign of `(a − c) · (b − c)`: `Negative` iff the angle at `c` in triangle `abc` is
/// obtuse.
pub fn dot_sign(a: Point2, b: Point2, c: Point2) -> Sign {
    let (ax, ax_e) = two_sum(a.x, -c.x);
    let (bx, bx_e) = two_sum(b.x, -c.x);
    let (ay, ay_e) = two_sum(a.y, -c.y);
    let (by, by_e) = two_sum(b.y, -c.y);
    let mut terms = Vec::with_capacity(16);
    for (u, v) in [(ax, bx), (ax, bx_e), (ax_e, bx), (ax_e, bx_e)] {
        let (p, e) = two_prod(u, v);
        terms.push(p);
        terms.push(e);
    }
    for (u, v) in [(ay, by), (ay, by_e), (ay_e, by), (ay_e, by_e)] {
        let (p, e) = two_prod(u, v);
        terms.push(p);
        terms.push(e);
    }
    exact_sum_sign(&terms)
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
    let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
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
    pub dt: LocalDelone,
    pub kinds: Vec<VertexKind>,
    pub contours: Vec<Vec<u32>>,
    pub depth: Vec<usize>,
    pub counts: LevelCounts,
}

const MAX_ROUNDS: usize = 64;

impl LevelBuilder {
    /// Inserts the contours of `level`, oriented by nesting depth.
    pub fn new(level: &Level) -> Result<Self, LevelError> {
        let z = level.z;
        let mut polys: Vec<Vec<Point2>> = Vec::with_capacity(level.contours.len());
        for (ci, c) in level.contours.iter().enumerate() {
            let mut p: Vec<Point2> = Vec::with_capacity(c.points.len());
            for &q in &c.points {
                if p.last() != Some(&q) {
                    p.push(q);
                }
            }
            while p.len() > 1 && p.first() == p.last() {
                p.pop();
            }
            if p.len() < 3 || polygon_orientation(&p) == Sign::Zero {
                return Err(LevelError::Degenerate { z, contour: ci });
            }
            polys.push(p);
        }
        let depth = nesting_depths(&polys);
        let mut dt = LocalDelone::new();
        let mut kinds = Vec::new();
        let mut contours = Vec::with_capacity(polys.len());
        for (ci, p) in polys.iter().enumerate() {
            let want = if depth[ci] % 2 == 0 {
                Sign::Positive
            } else {
                Sign::Negative
            };
            let mut ids = Vec::with_capacity(p.len());
            for &q in p {
                let before = dt.num_vertices();
                let id = dt.insert(q);
                if dt.num_vertices() == before {
                    return Err(LevelError::SharedVertex {
                        z,
                        contour: ci,
                        x: q.x,
                        y: q.y,
                    });
                }
                kinds.push(VertexKind::Contour);
                ids.push(id);
            }
            if polygon_orientation(p) != want {
                ids.reverse();
            }
            contours.push(ids);
        }
        Ok(LevelBuilder {
            z,
            dt,
            kinds,
            contours,
            depth,
            counts: LevelCounts::default(),
        })
    }

    fn add(&mut self, p: Point2, kind: VertexKind) -> u32 {
        let before = self.dt.num_vertices();
        let id = self.dt.insert(p);
        if self.dt.num_vertices() > before {
            self.kinds.push(kind);
            match kind {
                VertexKind::Condition01 => self.counts.condition01 += 1,
                VertexKind::Condition2 => self.counts.condition2 += 1,
                VertexKind::Internal => self.counts.internal += 1,
                VertexKind::Contour => {}
            }
        }
        id
    }

    /// Conditions 0/1 and 2 until neither adds a point (Algorithm 5 around Algorithm 4).
    pub fn satisfy_conditions(&mut self) -> Result<(), LevelError> {
        for _ in 0..MAX_ROUNDS {
            self.satisfy_01()?;
            if !self.condition2_round() {
                return Ok(());
            }
        }
        Err(LevelError::NoConvergence {
            z: self.z,
            rounds: MAX_ROUNDS,
        })
    }

    /// Algorithm 4: split every contour edge that is not a Delone edge at its midpoint.
    fn satisfy_01(&mut self) -> Result<(), LevelError> {
        for _ in 0..MAX_ROUNDS * 4 {
            let mut splits: Vec<(usize, usize, Point2)> = Vec::new();
            for (ci, c) in self.contours.iter().enumerate() {
                for k in 0..c.len() {
                    let a = c[k];
                    let b = c[(k + 1) % c.len()];
                    if !self.dt.has_edge(a, b) {
                        let pa = self.dt.points()[a as usize];
                        let pb = self.dt.points()[b as usize];
                        let m = Point2::new(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y));
                        splits.push((ci, k, m));
                    }
                }
            }
            if splits.is_empty() {
                return Ok(());
            }
            self.apply_splits(splits, VertexKind::Condition01);
        }
        Err(LevelError::NoConvergence {
            z: self.z,
            rounds: MAX_ROUNDS * 4,
        })
    }

    /// Inserts split points into contour edges (edge `k` of contour `ci`), latest edge first so
    /// that indices stay valid.
    fn apply_splits(&mut self, mut splits: Vec<(usize, usize, Point2)>, kind: VertexKind) {
        splits.sort_by(|x, y| (x.0, x.1).cmp(&(y.0, y.1)).reverse());
        for (ci, k, m) in splits {
            let id = self.add(m, kind);
            let c = &self.contours[ci];
            let a = c[k];
            let b = c[(k + 1) % c.len()];
            if id == a || id == b {
                continue;
            }
            self.contours[ci].insert(k + 1, id);
        }
    }

    /// One round of condition 2 (Algorithm 5, lines 3–24). Returns whether points were added.
    fn condition2_round(&mut self) -> bool {
        let pts = self.dt.points();
        let mut splits = Vec::new();
        for (ci, c) in self.contours.iter().enumerate() {
            for k in 0..c.len() {
                let a = c[k];
                let b = c[(k + 1) % c.len()];
                let pa = pts[a as usize];
                let pb = pts[b as usize];
                for apex in [self.dt.left_apex(a, b), self.dt.left_apex(b, a)]
                    .into_iter()
                    .flatten()
                {
                    let pc = pts[apex as usize];
                    if dot_sign(pa, pb, pc) == Sign::Negative {
                        splits.push((ci, k, project(pa, pb, pc)));
                        break;
                    }
                }
            }
        }
        if splits.is_empty() {
            return false;
        }
        self.apply_splits(splits, VertexKind::Condition2);
        true
    }

    /// Inserts internal points (Algorithm 6, lines 1–9): those of `candidates` strictly inside
    /// the material of this level.
    pub fn add_internal_points(&mut self, candidates: &[Point2]) {
        let polys: Vec<Vec<Point2>> = self
            .contours
            .iter()
            .map(|c| c.iter().map(|&v| self.dt.points()[v as usize]).collect())
            .collect();
        let boxes: Vec<[f64; 4]> = polys.iter().map(|p| bbox(p)).collect();
        for &q in candidates {
            let mut depth = 0usize;
            let mut on_boundary = false;
            for (poly, b) in polys.iter().zip(&boxes) {
                if q.x < b[0] || q.x > b[2] || q.y < b[1] || q.y > b[3] {
                    continue;
                }
                match point_in_polygon(q, poly) {
                    Some(true) => depth += 1,
                    Some(false) => {}
                    None => on_boundary = true,
                }
            }
            if !on_boundary && depth % 2 == 1 {
                self.add(q, VertexKind::Internal);
            }
        }
    }

    /// The EVS vertices (§5.3.1): circumcenters (rounded once) of the external triangles
    /// incident to a Voronoi edge whose dual Delone edge is shared by two external triangles.
    pub fn evs_vertices(&self) -> Vec<Point2> {
        let lv = self.snapshot();
        let mut out = Vec::new();
        for (t, tri) in lv.triangles.iter().enumerate() {
            if lv.internal[t] {
                continue;
            }
            let on_evs = (0..3).any(|i| {
                let a = tri[i];
                let b = tri[(i + 1) % 3];
                match lv.edge_tri.get(&(b, a)) {
                    Some(&n) => !lv.internal[n as usize],
                    None => false,
                }
            });
            if on_evs {
                let p = tri.map(|v| lv.points[v as usize]);
                if let Some(c) = circumcenter(p[0], p[1], p[2]) {
                    out.push(c);
                }
            }
        }
        out
    }

    /// The refined level as it stands.
    pub fn snapshot(&self) -> RefinedLevel {
        let triangles = self.dt.triangles();
        let mut edge_tri = HashMap::with_capacity(triangles.len() * 3);
        for (t, tri) in triangles.iter().enumerate() {
            for i in 0..3 {
                edge_tri.insert((tri[i], tri[(i + 1) % 3]), t as u32);
            }
        }
        let mut contour_edges = HashSet::new();
        for c in &self.contours {
            for k in 0..c.len() {
                contour_edges.insert((c[k], c[(k + 1) % c.len()]));
            }
        }
        // Flood fill across non-contour edges from the triangles flanking contour edges.
        let mut label: Vec<Option<bool>> = vec![None; triangles.len()];
        let mut stack = Vec::new();
        for &(a, b) in &contour_edges {
            if let Some(&t) = edge_tri.get(&(a, b)) {
                stack.push((t, true));
            }
            if let Some(&t) = edge_tri.get(&(b, a)) {
                stack.push((t, false));
            }
        }
        while let Some((t, inside)) = stack.pop() {
            if label[t as usize].is_some() {
                continue;
            }
            label[t as usize] = Some(inside);
            let tri = triangles[t as usize];
            for i in 0..3 {
                let a = tri[i];
                let b = tri[(i + 1) % 3];
                if contour_edges.contains(&(a, b)) || contour_edges.contains(&(b, a)) {
                    continue;
                }
                if let Some(&n) = edge_tri.get(&(b, a)) {
                    if label[n as usize].is_none() {
                        stack.push((n, inside));
                    }
                }
            }
        }
        RefinedLevel {
            z: self.z,
            points: self.dt.points().to_vec(),
            kinds: self.kinds.clone(),
            contours: self.contours.clone(),
            depth: self.depth.clone(),
            internal: label.iter().map(|l| l.unwrap_or(false)).collect(),
            triangles,
            edge_tri,
            contour_edges,
        }
    }
}

/// Orthogonal projection of `c` on the line `ab`, rounded once; the midpoint if rounding puts it
/// on an endpoint.
fn project(a: Point2, b: Point2, c: Point2) -> Point2 {
    let dx = b.x - a.x;
    let dy = b.y - a.y;
    let t = ((c.x - a.x) * dx + (c.y - a.y) * dy) / (dx * dx + dy * dy);
    let p = Point2::new(a.x + t * dx, a.y + t * dy);
    if !(t > 0.0 && t < 1.0) || p == a || p == b {
        Point2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y))
    } else {
        p
    }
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
        [(a, b), (b, a)]
            .iter()
            .any(|e| self.edge_tri.get(e).is_some_and(|&t| self.internal[t as usize]))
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

    #[test]
    fn dot_sign_detects_right_and_obtuse_angles_exactly() {
        let a = Point2::new(0.0, 0.0);
        let b = Point2::new(2.0, 0.0);
        assert_eq!(dot_sign(a, b, Point2::new(1.0, 1.0)), Sign::Zero);
        assert_eq!(dot_sign(a, b, Point2::new(1.0, 0.5)), Sign::Negative);
        assert_eq!(dot_sign(a, b, Point2::new(1.0, 1.5)), Sign::Positive);
        let tiny = f64::EPSILON;
        assert_eq!(
            dot_sign(a, b, Point2::new(1.0, 1.0 - tiny)),
            Sign::Negative
        );
    }
}
