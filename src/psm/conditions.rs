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
//! of the apex of an obtuse triangle in front of it (Algorithm 5), or at the edge's midpoint
//! where that projection rounds onto an endpoint of the edge and the apex is a vertex of the
//! same contour (a corner almost square with a vertex a hair from its end; at most 52 such
//! halvings in a row, `MAX_HALVINGS`, and two such chains per contour vertex in a run). As in
//! the thesis (§6.1) the loop checks condition 0/1 before condition 2 in every round and
//! repeats until neither adds a point.
//!
//! # Contours
//! A level's contours are given as cyclic lists of vertex ids of the level's
//! [`DeloneTree`] (the closing vertex not repeated); every added point is spliced into its
//! contour between the two endpoints of the edge it splits.
//!
//! # Exactness and rounding
//! Decisions are exact: "is `(a, b)` a Delone edge" is combinatorial; "is the angle at `c` in
//! triangle `(a, b, c)` obtuse" is the sign of `(a − c)·(b − c)`, evaluated exactly by
//! [`crate::predicates::dot_sign`] (expansion arithmetic; see its docs). Constructed points are
//! rounded once to f64 and then treated as input: the midpoint is the correctly rounded
//! midpoint; the projection is computed in double-double arithmetic and rounded, so it is
//! within one ulp (per coordinate) of the exact projection. A rounded point may lie off the line
//! of the edge it splits: the contour then changes by less than an ulp. This is expected; at the
//! end the refined contours are checked exactly to still be simple and pairwise disjoint (every
//! contour edge is a Delone edge, so no two contour edges cross; every vertex is used by at most
//! one contour position).
//!
//! # Cost
//! After a first pass over all contour edges the loop is output-sensitive: only the contour
//! edges at the neighbours of an inserted point are re-checked. The number of added points
//! depends on the shape: about 0.9 per input vertex on a noisy 5,000-vertex circle, but
//! ~160 per vertex on a 5,000-vertex random star with radii in [50, 100] (hundreds of needle
//! spikes whose sharp corners are refined down to the size of their neighbours).
//!
//! # Levels shared by two slabs
//! [`split_contour_edges`] splices given points into contour edges, in their exact order along
//! the edge ([`cmp_along`], [`crate::predicates::dot_diff_sign`]); [`sync_refinements`] uses it
//! to bring two independently refined copies of one level to a common contour refinement.
//!
//! # Termination
//! The loop is capped at `max_rounds` rounds ([`DEFAULT_MAX_ROUNDS`]); reaching the cap is the
//! typed error [`ConditionError::RoundLimit`]. A constructed point that coincides with an
//! existing vertex (an edge too short to be split in f64, or a projection rounding onto an end
//! after `MAX_HALVINGS` halvings: a wedge of 1e-9 rad) is [`ConditionError::SplitPointExists`].

use crate::delone_tree::{DeloneError, DeloneTree, Location, VertexId};
use crate::predicates::dot::{two_diff, two_prod, two_sum};
use crate::predicates::{Point2, Sign, orient2d};
use thiserror::Error;

/// Moved to [`crate::predicates::dot`]; re-exported so the old paths still build.
pub use crate::predicates::{cmp_along, dot_diff_sign, dot_sign, is_obtuse_at};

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

impl std::fmt::Display for AddedBy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            AddedBy::Condition01 => "condition 0/1: it is not a Delone edge, split at its midpoint",
            AddedBy::Condition2 => {
                "condition 2: an obtuse Delone triangle faces it, split at the apex's projection"
            }
        })
    }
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
    /// Of those, edge midpoints instead of the apex's projection, which rounded to an endpoint
    /// of the edge.
    pub condition2_midpoints: usize,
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
        self.condition2_midpoints += other.condition2_midpoints;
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
        "contour {contour}: its edge from vertex {} to vertex {} must be split ({by}), but the split point ({x}, {y}), rounded to f64, is vertex {} itself: the edge is too short for f64 at these coordinates (or a vertex lies on it)",
        a.0, b.0, existing.0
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
    /// The rounded split point of the contour edge `(a, b)` lies on another contour edge
    /// `(u, v)`: the contours would touch.
    #[error(
        "contour {contour}: its edge from vertex {} to vertex {} must be split ({by}), but the split point ({x}, {y}), rounded to f64, lies on the edge from vertex {} to vertex {} of contour {other}: the contours would touch",
        a.0, b.0, u.0, v.0
    )]
    SplitPointOnContour {
        contour: usize,
        a: VertexId,
        b: VertexId,
        x: f64,
        y: f64,
        by: AddedBy,
        other: usize,
        u: VertexId,
        v: VertexId,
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

impl ConditionError {
    /// The level's contour the error is about, if it names one.
    pub fn contour(&self) -> Option<usize> {
        match self {
            ConditionError::Delone { contour, .. }
            | ConditionError::InvalidContour { contour, .. }
            | ConditionError::SplitPointExists { contour, .. }
            | ConditionError::SplitPointOnContour { contour, .. } => Some(*contour),
            ConditionError::RoundLimit { .. } => None,
        }
    }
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

// ---------------------------------------------------------------------------------------------
// Double-double arithmetic (Dekker 1971) for the constructions, on the error-free
// transformations of `predicates::dot`. Not a predicate: its results are rounded once to f64.

/// A double-double number `hi + lo`, `|lo| <= ulp(hi)/2`: about 106 bits of precision, for
/// constructions (projections, circumcenters) that are then rounded once to f64.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dd {
    pub hi: f64,
    pub lo: f64,
}

impl Dd {
    #[inline]
    pub(crate) fn from_f64(v: f64) -> Dd {
        Dd { hi: v, lo: 0.0 }
    }
    /// `a − b` exactly.
    #[inline]
    pub(crate) fn diff(a: f64, b: f64) -> Dd {
        let (hi, lo) = two_diff(a, b);
        Dd { hi, lo }
    }
    #[inline]
    fn renorm(s: f64, e: f64) -> Dd {
        let hi = s + e;
        Dd {
            hi,
            lo: e - (hi - s),
        }
    }
    #[inline]
    pub(crate) fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        Dd::renorm(s, e + self.lo + o.lo)
    }
    #[inline]
    pub(crate) fn sub(self, o: Dd) -> Dd {
        self.add(Dd {
            hi: -o.hi,
            lo: -o.lo,
        })
    }
    #[inline]
    pub(crate) fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, o.hi);
        Dd::renorm(p, e + self.hi * o.lo + self.lo * o.hi)
    }
    #[inline]
    pub(crate) fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul(Dd::from_f64(q1)));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul(Dd::from_f64(q2)));
        let q3 = r.hi / o.hi;
        Dd::renorm(q1, q2).add(Dd::from_f64(q3))
    }
    /// Rounded to the nearest f64 (up to a double rounding in `hi + lo`).
    #[inline]
    pub(crate) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

// ---------------------------------------------------------------------------------------------
// Constructions.

/// The midpoint of `ab`, correctly rounded to f64 (computed as `a/2 + b/2`: halving is exact
/// inside the exact range, the sum rounds once).
pub fn midpoint(a: Point2, b: Point2) -> Point2 {
    Point2::new(0.5 * a.x + 0.5 * b.x, 0.5 * a.y + 0.5 * b.y)
}

/// The orthogonal projection of `c` on the line `ab` (`a != b`), computed in double-double
/// arithmetic and rounded to f64: within one ulp per coordinate of the exact projection.
pub fn projection(a: Point2, b: Point2, c: Point2) -> Point2 {
    let ux = Dd::diff(b.x, a.x);
    let uy = Dd::diff(b.y, a.y);
    let wx = Dd::diff(c.x, a.x);
    let wy = Dd::diff(c.y, a.y);
    let num = wx.mul(ux).add(wy.mul(uy));
    let den = ux.mul(ux).add(uy.mul(uy));
    let t = num.div(den);
    let x = Dd::from_f64(a.x).add(t.mul(ux));
    let y = Dd::from_f64(a.y).add(t.mul(uy));
    Point2::new(x.to_f64(), y.to_f64())
}

// ---------------------------------------------------------------------------------------------
// The refinement loop.

const NONE: u32 = u32::MAX;

/// The contours of a level as doubly linked cycles over vertex ids, so that splitting an edge
/// is O(1) and a directed contour edge is named by its tail vertex.
struct Links {
    next: Vec<u32>,
    prev: Vec<u32>,
    contour: Vec<u32>,
    heads: Vec<u32>,
}

impl Links {
    fn new(num_vertices: usize, contours: &[Vec<VertexId>]) -> Result<Links, ConditionError> {
        let mut l = Links {
            next: vec![NONE; num_vertices],
            prev: vec![NONE; num_vertices],
            contour: vec![NONE; num_vertices],
            heads: Vec::with_capacity(contours.len()),
        };
        for (k, c) in contours.iter().enumerate() {
            if c.len() < 3 {
                return Err(ConditionError::InvalidContour {
                    contour: k,
                    reason: format!("{} vertices (at least 3 needed)", c.len()),
                });
            }
            for v in c {
                if v.idx() >= num_vertices {
                    return Err(ConditionError::InvalidContour {
                        contour: k,
                        reason: format!("vertex {v:?} is not in the Delone tree"),
                    });
                }
                if l.contour[v.idx()] != NONE {
                    return Err(ConditionError::InvalidContour {
                        contour: k,
                        reason: format!(
                            "vertex {v:?} is used twice (also by contour {})",
                            l.contour[v.idx()]
                        ),
                    });
                }
                l.contour[v.idx()] = k as u32;
            }
            for i in 0..c.len() {
                let a = c[i].0;
                let b = c[(i + 1) % c.len()].0;
                l.next[a as usize] = b;
                l.prev[b as usize] = a;
            }
            l.heads.push(c[0].0);
        }
        Ok(l)
    }

    fn grow(&mut self, n: usize) {
        if self.next.len() < n {
            self.next.resize(n, NONE);
            self.prev.resize(n, NONE);
            self.contour.resize(n, NONE);
        }
    }

    fn on_contour(&self, v: u32) -> bool {
        (v as usize) < self.contour.len() && self.contour[v as usize] != NONE
    }

    /// The contour of the contour edge `(u, v)` in either direction, if it is one.
    fn edge_contour(&self, u: u32, v: u32) -> Option<usize> {
        if !self.on_contour(u) || !self.on_contour(v) {
            return None;
        }
        if self.next[u as usize] == v || self.next[v as usize] == u {
            Some(self.contour[u as usize] as usize)
        } else {
            None
        }
    }

    fn write_back(&self, contours: &mut [Vec<VertexId>]) {
        for (k, c) in contours.iter_mut().enumerate() {
            c.clear();
            let h = self.heads[k];
            let mut v = h;
            loop {
                c.push(VertexId(v));
                v = self.next[v as usize];
                if v == h {
                    break;
                }
            }
        }
    }
}

/// Work queue of directed contour edges (by tail vertex), each queued at most once.
#[derive(Default)]
struct Queue {
    items: Vec<u32>,
    queued: Vec<bool>,
}

impl Queue {
    fn push(&mut self, v: u32) {
        let i = v as usize;
        if self.queued.len() <= i {
            self.queued.resize(i + 1, false);
        }
        if !self.queued[i] {
            self.queued[i] = true;
            self.items.push(v);
        }
    }
    fn take(&mut self) -> Vec<u32> {
        let items = std::mem::take(&mut self.items);
        for &v in &items {
            self.queued[v as usize] = false;
        }
        items
    }
}

struct Refiner<'t> {
    tree: &'t mut DeloneTree,
    links: Links,
    q01: Queue,
    q2: Queue,
    stats: ConditionStats,
    /// Per vertex: how many condition-2 midpoint halvings in a row made it (0: any other
    /// vertex); see [`MAX_HALVINGS`].
    halvings: Vec<u8>,
    /// How many condition-2 halvings the run may make: two chains of [`MAX_HALVINGS`] per
    /// contour vertex at the start (one on each side of a corner).
    halving_budget: usize,
}

/// At most this many condition-2 midpoints in a row (each halving an edge one of whose ends
/// the previous one made): after 52 halvings, the width of an f64 mantissa, a half is below the
/// ulp of the edge it came from. A thin wedge (two contour edges 1e-9 rad apart) would
/// otherwise halve its edges towards the apex until the coordinates leave the exact range;
/// past the cap the projection is used and its typed error stands.
const MAX_HALVINGS: u8 = 52;

impl<'t> Refiner<'t> {
    fn new(
        tree: &'t mut DeloneTree,
        contours: &[Vec<VertexId>],
    ) -> Result<Refiner<'t>, ConditionError> {
        let links = Links::new(tree.num_vertices(), contours)?;
        let mut r = Refiner {
            tree,
            links,
            q01: Queue::default(),
            q2: Queue::default(),
            stats: ConditionStats::default(),
            halvings: Vec::new(),
            halving_budget: 2
                * MAX_HALVINGS as usize
                * contours.iter().map(Vec::len).sum::<usize>(),
        };
        for c in contours {
            for v in c {
                r.q01.push(v.0);
                r.q2.push(v.0);
            }
        }
        Ok(r)
    }

    fn pt(&self, v: u32) -> Point2 {
        self.tree.point(VertexId(v))
    }

    /// Queues both contour edges at every contour vertex of the star of `m`: after inserting
    /// `m`, every Delone edge that disappeared, and every edge whose incident triangles changed,
    /// has both endpoints among `m`'s neighbours.
    fn requeue_around(&mut self, m: u32) {
        let mut around = self.tree.vertex_neighbors(VertexId(m));
        around.push(VertexId(m));
        for v in around {
            let v = v.0;
            if self.links.on_contour(v) {
                let p = self.links.prev[v as usize];
                for tail in [v, p] {
                    self.q01.push(tail);
                    self.q2.push(tail);
                }
            }
        }
    }

    /// Splits the contour edge `tail → next[tail]` at `p`.
    fn split(&mut self, tail: u32, p: Point2, by: AddedBy) -> Result<u32, ConditionError> {
        let head = self.links.next[tail as usize];
        let k = self.links.contour[tail as usize];
        let (contour, a, b) = (k as usize, VertexId(tail), VertexId(head));
        match self.tree.locate(p) {
            Location::OnVertex(existing) => {
                return Err(ConditionError::SplitPointExists {
                    contour,
                    a,
                    b,
                    x: p.x,
                    y: p.y,
                    by,
                    existing,
                });
            }
            Location::OnEdge(u, v) => {
                if let Some(other) = self.links.edge_contour(u.0, v.0) {
                    let same = (u.0 == tail && v.0 == head) || (u.0 == head && v.0 == tail);
                    if !same {
                        return Err(ConditionError::SplitPointOnContour {
                            contour,
                            a,
                            b,
                            x: p.x,
                            y: p.y,
                            by,
                            other,
                            u,
                            v,
                        });
                    }
                }
            }
            _ => {}
        }
        let before = self.tree.num_vertices();
        let m = self
            .tree
            .insert(p)
            .map_err(|source| ConditionError::Delone {
                contour,
                x: p.x,
                y: p.y,
                source,
            })?;
        if m.idx() < before {
            return Err(ConditionError::SplitPointExists {
                contour,
                a,
                b,
                x: p.x,
                y: p.y,
                by,
                existing: m,
            });
        }
        let m = m.0;
        self.links.grow(self.tree.num_vertices());
        self.links.next[tail as usize] = m;
        self.links.prev[m as usize] = tail;
        self.links.next[m as usize] = head;
        self.links.prev[head as usize] = m;
        self.links.contour[m as usize] = k;
        if orient2d(self.pt(tail), self.pt(head), p) != Sign::Zero {
            self.stats.off_line_points += 1;
        }
        match by {
            AddedBy::Condition01 => self.stats.condition01_points += 1,
            AddedBy::Condition2 => self.stats.condition2_points += 1,
        }
        self.stats.added.push((VertexId(m), by));
        self.requeue_around(m);
        Ok(m)
    }

    fn pending01(&self) -> usize {
        self.q01
            .items
            .iter()
            .filter(|&&t| {
                let h = self.links.next[t as usize];
                self.tree.edge(VertexId(t), VertexId(h)).is_none()
            })
            .count()
    }

    /// Algorithm 4 to its fixpoint over the queued edges; `rounds_left` counts down.
    fn condition01(&mut self, rounds_left: &mut usize) -> Result<(), ConditionError> {
        loop {
            let mut points = Vec::new();
            for tail in self.q01.take() {
                let head = self.links.next[tail as usize];
                if self.tree.edge(VertexId(tail), VertexId(head)).is_none() {
                    points.push((tail, midpoint(self.pt(tail), self.pt(head))));
                }
            }
            if points.is_empty() {
                return Ok(());
            }
            if *rounds_left == 0 {
                for (tail, _) in &points {
                    self.q01.push(*tail);
                }
                return Err(ConditionError::RoundLimit {
                    rounds: self.stats.rounds + self.stats.rounds01,
                    pending01: points.len(),
                    pending2: self.q2.items.len(),
                });
            }
            *rounds_left -= 1;
            self.stats.rounds01 += 1;
            for (tail, p) in points {
                self.split(tail, p, AddedBy::Condition01)?;
            }
        }
    }

    /// The apex of the triangle `t` opposite the edge `(a, b)`.
    fn apex(&self, t: crate::delone_tree::TriangleId, a: u32, b: u32) -> u32 {
        let tri = self.tree.triangle(t);
        tri.iter()
            .map(|v| v.0)
            .find(|&v| v != a && v != b)
            .unwrap_or(a)
    }

    /// The condition-2 split point of the Delone edge `tail → head`, if an obtuse angle faces
    /// it (left triangle first, as in Algorithm 5): the apex's projection, or the edge's
    /// midpoint where the projection rounds onto an endpoint and the apex is a vertex of the
    /// same contour (a corner almost square with a vertex a hair from its end: a slicer's
    /// plane a hair from a mesh vertex writes such pairs), within the run's budget (two chains
    /// of [`MAX_HALVINGS`] per contour vertex). Any other apex keeps the projection's error: an internal
    /// point (which `skeleton` answers by the level's non-encroaching internal points only), or
    /// another contour a hair away (two rings 7e-12 apart halved each other's edges for minutes
    /// before the budget). Halving the edge is a refinement as good; the loop goes on until the angle no
    /// longer faces a contour edge (once the half is shorter than the apex's distance over the
    /// cosine of the angle, a few rounds), counted in `condition2_midpoints`.
    fn condition2_point(&self, tail: u32, head: u32) -> Option<(Point2, bool)> {
        let e = self.tree.edge(VertexId(tail), VertexId(head))?;
        let pa = self.pt(tail);
        let pb = self.pt(head);
        for t in [e.left, e.right].into_iter().flatten() {
            let c = self.apex(t, tail, head);
            let pc = self.pt(c);
            if is_obtuse_at(pa, pb, pc) {
                let p = projection(pa, pb, pc);
                let halve = (p == pa || p == pb)
                    && self.links.contour.get(c as usize)
                        == Some(&self.links.contour[tail as usize])
                    && self.halving(tail, head) < MAX_HALVINGS
                    && self.stats.condition2_midpoints < self.halving_budget;
                return Some(if halve {
                    (midpoint(pa, pb), true)
                } else {
                    (p, false)
                });
            }
        }
        None
    }

    /// The halvings in a row that made the ends of the edge `tail → head` (the larger).
    fn halving(&self, tail: u32, head: u32) -> u8 {
        let h = |v: u32| self.halvings.get(v as usize).copied().unwrap_or(0);
        h(tail).max(h(head))
    }

    fn run(&mut self, max_rounds: usize, with_condition2: bool) -> Result<(), ConditionError> {
        let mut rounds_left = max_rounds;
        loop {
            self.condition01(&mut rounds_left)?;
            if !with_condition2 {
                return Ok(());
            }
            let mut points = Vec::new();
            for tail in self.q2.take() {
                let head = self.links.next[tail as usize];
                if self.tree.edge(VertexId(tail), VertexId(head)).is_none() {
                    // Cannot happen after the fixpoint of condition 0/1; re-queue defensively.
                    self.q01.push(tail);
                    self.q2.push(tail);
                    continue;
                }
                if let Some((p, halved)) = self.condition2_point(tail, head) {
                    points.push((tail, p, halved));
                }
            }
            if points.is_empty() && self.q01.items.is_empty() {
                return Ok(());
            }
            if rounds_left == 0 {
                let pending2 = points.len();
                for (tail, _, _) in &points {
                    self.q2.push(*tail);
                }
                return Err(ConditionError::RoundLimit {
                    rounds: self.stats.rounds + self.stats.rounds01,
                    pending01: self.pending01(),
                    pending2,
                });
            }
            rounds_left -= 1;
            self.stats.rounds += 1;
            for (tail, p, halved) in points {
                let depth = self.halving(tail, self.links.next[tail as usize]);
                let m = self.split(tail, p, AddedBy::Condition2)?;
                if halved {
                    self.stats.condition2_midpoints += 1;
                    if self.halvings.len() <= m as usize {
                        self.halvings.resize(m as usize + 1, 0);
                    }
                    self.halvings[m as usize] = depth + 1;
                }
            }
        }
    }
}

/// Algorithm 4: splits contour edges at their midpoints until every contour edge is a Delone
/// edge. Inserts each midpoint into `tree` and into its contour.
///
/// Precondition: every id in `contours` is a vertex of `tree`; each contour has ≥ 3 vertices and
/// no vertex is used twice (checked: [`ConditionError::InvalidContour`]). On success, condition
/// 0/1 holds. At most `max_rounds` rounds (one round inserts the midpoints of all the edges
/// found missing in one pass). On error, `contours` holds the partial refinement (consistent
/// with `tree`).
pub fn satisfy_condition01(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    max_rounds: usize,
) -> Result<ConditionStats, ConditionError> {
    run_refiner(tree, contours, max_rounds, false)
}

/// Algorithm 5 (with Algorithm 4 inside, §6.1): establishes conditions 0/1 and 2. On success
/// [`check_conditions`] passes. Same precondition and error behaviour as
/// [`satisfy_condition01`]; `max_rounds` caps the rounds of both algorithms together.
///
/// Work is output-sensitive: after the first pass over all contour edges, only the contour
/// edges at the neighbours of an inserted point are re-checked (every edge whose Delone status
/// or incident triangles an insertion changes has both endpoints in the new vertex's star).
pub fn satisfy_conditions(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    max_rounds: usize,
) -> Result<ConditionStats, ConditionError> {
    run_refiner(tree, contours, max_rounds, true)
}

fn run_refiner(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    max_rounds: usize,
    with_condition2: bool,
) -> Result<ConditionStats, ConditionError> {
    let mut r = Refiner::new(tree, contours)?;
    let res = r.run(max_rounds, with_condition2);
    r.links.write_back(contours);
    res.map(|()| r.stats)
}

/// Splits the given contour edges at the given points, inserting them into the tree and the
/// contours (for a common refinement of a level shared by two slabs). Each triple is
/// `(a, b, p)`: `a → b` or `b → a` must be a contour edge; several points on one edge are
/// inserted in their exact order along it ([`cmp_along`]). Returns the new vertex id of each point, in input
/// order. A point equal to an existing vertex is an error (`SplitPointExists`), and so is a
/// pair that is not a contour edge (`InvalidContour`).
pub fn split_contour_edges(
    tree: &mut DeloneTree,
    contours: &mut [Vec<VertexId>],
    splits: &[(VertexId, VertexId, Point2)],
) -> Result<Vec<VertexId>, ConditionError> {
    let mut r = Refiner::new(tree, contours)?;
    // Directed edge (tail, head) → indices of its split points.
    let mut by_edge: std::collections::BTreeMap<(u32, u32), Vec<usize>> = Default::default();
    for (i, &(a, b, _)) in splits.iter().enumerate() {
        let (a, b) = (a.0, b.0);
        let key = if r.links.on_contour(a) && r.links.next[a as usize] == b {
            (a, b)
        } else if r.links.on_contour(b) && r.links.next[b as usize] == a {
            (b, a)
        } else {
            return Err(ConditionError::InvalidContour {
                contour: if r.links.on_contour(a) {
                    r.links.contour[a as usize] as usize
                } else {
                    0
                },
                reason: format!("({a}, {b}) is not a contour edge (split {i})"),
            });
        };
        by_edge.entry(key).or_default().push(i);
    }
    let mut out = vec![VertexId(NONE); splits.len()];
    let res = (|| {
        for ((tail, head), mut idx) in by_edge {
            let (pt, ph) = (r.pt(tail), r.pt(head));
            idx.sort_by(|&i, &j| cmp_along(pt, ph, splits[i].2, splits[j].2));
            let mut t = tail;
            for i in idx {
                t = r.split(t, splits[i].2, AddedBy::Condition01)?;
                out[i] = VertexId(t);
            }
        }
        Ok(())
    })();
    r.links.write_back(contours);
    res.map(|()| out)
}

/// Exact check of conditions 0/1 and 2 and of the contours' simplicity (no vertex used twice;
/// together with condition 0/1 this means the contours are simple and pairwise disjoint, since
/// Delone edges do not cross).
pub fn check_conditions(
    tree: &DeloneTree,
    contours: &[Vec<VertexId>],
) -> Result<(), ConditionViolation> {
    let mut used = vec![false; tree.num_vertices()];
    for (k, c) in contours.iter().enumerate() {
        for &v in c {
            match used.get_mut(v.idx()) {
                Some(u) if !*u => *u = true,
                _ => {
                    return Err(ConditionViolation::RepeatedVertex {
                        contour: k,
                        vertex: v,
                    });
                }
            }
        }
    }
    for (k, c) in contours.iter().enumerate() {
        for i in 0..c.len() {
            let a = c[i];
            let b = c[(i + 1) % c.len()];
            let Some(e) = tree.edge(a, b) else {
                return Err(ConditionViolation::MissingEdge { contour: k, a, b });
            };
            for t in [e.left, e.right].into_iter().flatten() {
                let Some(&apex) = tree.triangle(t).iter().find(|v| **v != a && **v != b) else {
                    continue;
                };
                if is_obtuse_at(tree.point(a), tree.point(b), tree.point(apex)) {
                    return Err(ConditionViolation::ObtuseAngle {
                        contour: k,
                        a,
                        b,
                        apex,
                    });
                }
            }
        }
    }
    Ok(())
}

/// What [`sync_refinements`] did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SyncStats {
    /// Exchange rounds (0 if the copies already agreed).
    pub rounds: usize,
    /// Contour points copied from `b` into `a`.
    pub copied_into_a: usize,
    /// Contour points copied from `a` into `b`.
    pub copied_into_b: usize,
    /// Conditions re-established on `a` after each copy (accumulated).
    pub conditions_a: ConditionStats,
    /// Conditions re-established on `b` after each copy (accumulated).
    pub conditions_b: ConditionStats,
}

fn key(p: Point2) -> (u64, u64) {
    ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())
}

/// The splits that bring the contours of `a` to contain every contour vertex of `b`.
///
/// Contour `k` of both copies refines the same input contour, so the vertices common to both
/// appear in the same cyclic order in each; between two consecutive common vertices `pa`, `na`
/// the vertices of `a` alone and of `b` alone are merged by their exact order along
/// `pa → na` ([`cmp_along`]), each sequence keeping its own order.
fn missing_splits(
    a_tree: &DeloneTree,
    a: &[Vec<VertexId>],
    b_tree: &DeloneTree,
    b: &[Vec<VertexId>],
) -> Result<Vec<(VertexId, VertexId, Point2)>, ConditionError> {
    if a.len() != b.len() {
        return Err(ConditionError::InvalidContour {
            contour: a.len().min(b.len()),
            reason: format!("the copies have {} and {} contours", a.len(), b.len()),
        });
    }
    let mut out = Vec::new();
    for (k, (ca, cb)) in a.iter().zip(b).enumerate() {
        let in_a: std::collections::HashMap<(u64, u64), usize> = ca
            .iter()
            .enumerate()
            .map(|(i, v)| (key(a_tree.point(*v)), i))
            .collect();
        let in_b: std::collections::HashSet<(u64, u64)> =
            cb.iter().map(|v| key(b_tree.point(*v))).collect();
        let Some(start) = cb
            .iter()
            .position(|v| in_a.contains_key(&key(b_tree.point(*v))))
        else {
            return Err(ConditionError::InvalidContour {
                contour: k,
                reason: "the two copies share no contour vertex".into(),
            });
        };
        let nb = cb.len();
        let na = ca.len();
        let mut i = 0;
        while i < nb {
            // cb[start + i] is common; collect the b-only run after it.
            let pa_b = cb[(start + i) % nb];
            let ia = in_a[&key(b_tree.point(pa_b))];
            let mut run = Vec::new();
            let mut j = i + 1;
            while j < nb && !in_a.contains_key(&key(b_tree.point(cb[(start + j) % nb]))) {
                run.push(b_tree.point(cb[(start + j) % nb]));
                j += 1;
            }
            let na_b = cb[(start + j) % nb];
            let ja = in_a[&key(b_tree.point(na_b))];
            if !run.is_empty() {
                // The a-chain from ia to ja: vertices of a alone.
                let mut chain = vec![ca[ia]];
                let mut t = (ia + 1) % na;
                while t != ja {
                    if in_b.contains(&key(a_tree.point(ca[t]))) {
                        return Err(ConditionError::InvalidContour {
                            contour: k,
                            reason: "the common vertices are not in the same order in both copies"
                                .into(),
                        });
                    }
                    chain.push(ca[t]);
                    t = (t + 1) % na;
                    if chain.len() > na {
                        break;
                    }
                }
                chain.push(ca[ja]);
                let (pt, ph) = (a_tree.point(ca[ia]), a_tree.point(ca[ja]));
                // Merge: each run point goes into the a-edge whose head is the first chain
                // vertex after it along pt → ph.
                let mut e = 0; // edge chain[e] → chain[e + 1]
                for q in run {
                    while e + 2 < chain.len()
                        && cmp_along(pt, ph, a_tree.point(chain[e + 1]), q).is_lt()
                    {
                        e += 1;
                    }
                    out.push((chain[e], chain[e + 1], q));
                }
            }
            i = j;
        }
    }
    Ok(out)
}

/// Brings two copies of one level to a common contour refinement: `a` and `b` hold the same
/// contours (contour `k` of each refines the same input contour, e.g. the level as refined in
/// the slab below and in the slab above), each refined independently. Every contour vertex of
/// one is spliced into the other at the same coordinates (by the exact order along the edge),
/// then the conditions are re-established on both, and so on until both have the same contour
/// vertices — at most `max_rounds` exchanges (then [`ConditionError::RoundLimit`]).
///
/// Non-contour vertices (internal points) are not exchanged: they belong to their slab.
/// On success, contour `k` of `a` and of `b` list the same points in the same cyclic order, and
/// conditions 0/1 and 2 hold on both.
pub fn sync_refinements(
    a_tree: &mut DeloneTree,
    a_contours: &mut [Vec<VertexId>],
    b_tree: &mut DeloneTree,
    b_contours: &mut [Vec<VertexId>],
    max_rounds: usize,
) -> Result<SyncStats, ConditionError> {
    let mut stats = SyncStats::default();
    loop {
        let into_a = missing_splits(a_tree, a_contours, b_tree, b_contours)?;
        let into_b = missing_splits(b_tree, b_contours, a_tree, a_contours)?;
        if into_a.is_empty() && into_b.is_empty() {
            return Ok(stats);
        }
        if stats.rounds >= max_rounds {
            return Err(ConditionError::RoundLimit {
                rounds: stats.rounds,
                pending01: into_a.len() + into_b.len(),
                pending2: 0,
            });
        }
        stats.rounds += 1;
        if !into_a.is_empty() {
            split_contour_edges(a_tree, a_contours, &into_a)?;
            stats.copied_into_a += into_a.len();
            let s = satisfy_conditions(a_tree, a_contours, max_rounds)?;
            stats.conditions_a.accumulate(&s);
        }
        if !into_b.is_empty() {
            split_contour_edges(b_tree, b_contours, &into_b)?;
            stats.copied_into_b += into_b.len();
            let s = satisfy_conditions(b_tree, b_contours, max_rounds)?;
            stats.conditions_b.accumulate(&s);
        }
    }
}
