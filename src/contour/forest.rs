//! The nesting forest of a level and the orientation normalisation (thesis §3.1, "contour
//! orientation and inclusion calculation"; SPEC.md §1).
//!
//! Each tree of the forest is a hierarchy of nested contours: a contour's *depth*
//! (level-in-a-tree, in the thesis' words) is the number of contours enclosing it. Even depth
//! is an outer (external) wall, oriented counter-clockwise; odd depth an inner (internal) wall,
//! a hole, oriented clockwise; the material lies to the left of every directed edge.
//!
//! Regions (thesis §3.1): a *solid region* SR is an outer wall minus the holes directly inside
//! it; a *non-solid region* NSR is a hole minus the outer walls (islands) directly inside it.
//! Every contour bounds exactly one region from outside, so [`NestingForest::regions`] has one
//! region per contour.
//!
//! Containment is decided exactly: contour A is inside contour B iff A's vertex 0 is inside B
//! by the crossing-number test whose every decision is an exact [`orient2d`] sign or a
//! comparison of input coordinates. A single vertex suffices because the contours of a
//! validated level neither cross nor touch. Candidate pairs are filtered by bounding boxes
//! (exact comparisons) in a sweep over x ([`crate::sweep`]), so a contour's vertex is tested
//! only against the contours whose x-range holds it: O(m log m) plus the boxes each vertical
//! line crosses, instead of m² box tests (90,000 small contours on one level took 23 s).

use super::{ContourId, ContourStack, Level};
use crate::predicates::{Point2, Sign, on_segment, orient2d};
use crate::sweep::for_each_x_overlap;

/// Where a point lies with respect to a closed polygon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    Inside,
    Outside,
    /// On an edge or a vertex.
    Boundary,
}

/// Exact point-in-polygon test (crossing number with the half-open rule on y; every decision
/// an [`orient2d`] sign or a coordinate comparison). The polygon may have any orientation; it
/// should be simple for "inside" to mean what it says (otherwise it is the even-odd rule).
pub fn point_in_contour(points: &[Point2], q: Point2) -> Location {
    let n = points.len();
    let mut inside = false;
    for i in 0..n {
        let a = points[i];
        let b = points[(i + 1) % n];
        let (lo, hi) = if a.y <= b.y { (a.y, b.y) } else { (b.y, a.y) };
        if q.y < lo || q.y > hi {
            continue;
        }
        if on_segment(a, b, q) {
            return Location::Boundary;
        }
        if (a.y > q.y) != (b.y > q.y) {
            // The edge straddles the horizontal line through q: does it cross it right of q?
            let o = orient2d(a, b, q);
            let right = if b.y > a.y {
                o == Sign::Positive
            } else {
                o == Sign::Negative
            };
            if right {
                inside = !inside;
            }
        }
    }
    if inside {
        Location::Inside
    } else {
        Location::Outside
    }
}

/// Exact orientation of a simple polygon: `Positive` if counter-clockwise. It is the turn at
/// the lexicographically smallest vertex, which is convex; for a simple polygon with at least
/// 3 distinct vertices it is never `Zero` (both neighbours of the smallest vertex would then
/// lie on one ray from it, so its two edges would overlap).
pub fn contour_orientation(points: &[Point2]) -> Sign {
    let n = points.len();
    if n < 3 {
        return Sign::Zero;
    }
    let k = super::validate::lex_min_index(points);
    orient2d(points[(k + n - 1) % n], points[k], points[(k + 1) % n])
}

/// Twice the signed area (shoelace, f64, relative to the first vertex): output only.
pub(crate) fn signed_area_f64(points: &[Point2]) -> f64 {
    let Some(&o) = points.first() else { return 0.0 };
    let mut s = 0.0;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        s += (a.x - o.x) * (b.y - o.y) - (b.x - o.x) * (a.y - o.y);
    }
    s
}

/// One contour in the forest.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct NestingNode {
    /// Number of contours enclosing this one (0 for the roots).
    pub depth: u32,
    /// The innermost enclosing contour.
    pub parent: Option<ContourId>,
    /// The contours directly inside this one, in increasing id order.
    pub children: Vec<ContourId>,
    /// Whether the orientation normalisation reversed this contour (only set by
    /// [`Level::orient`] and friends; [`NestingForest::build`] leaves it false).
    pub reversed: bool,
}

/// A region bounded by one contour from outside and by its children from inside.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub boundary: ContourId,
    /// The contours directly inside `boundary`.
    pub holes: Vec<ContourId>,
    /// Solid region SR (boundary is an outer wall, even depth) or non-solid NSR (odd depth).
    pub solid: bool,
}

/// The nesting forest of one level: one node per contour, indexed by [`ContourId`] (the
/// contour's index in the level).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct NestingForest {
    pub nodes: Vec<NestingNode>,
    /// Contours of depth 0, in increasing id order.
    pub roots: Vec<ContourId>,
}

#[derive(Clone, Copy)]
struct Bbox {
    minx: f64,
    miny: f64,
    maxx: f64,
    maxy: f64,
}

fn bbox(points: &[Point2]) -> Bbox {
    let mut b = Bbox {
        minx: f64::INFINITY,
        miny: f64::INFINITY,
        maxx: f64::NEG_INFINITY,
        maxy: f64::NEG_INFINITY,
    };
    for p in points {
        b.minx = b.minx.min(p.x);
        b.miny = b.miny.min(p.y);
        b.maxx = b.maxx.max(p.x);
        b.maxy = b.maxy.max(p.y);
    }
    b
}

impl NestingForest {
    /// Builds the forest of a level's contours. Precondition: the contours are simple, have at
    /// least 3 distinct vertices, and pairwise neither cross nor touch (a validated level);
    /// otherwise the result is some forest, without panic.
    pub fn build(contours: &[&[Point2]]) -> Self {
        let m = contours.len();
        let boxes: Vec<Bbox> = contours.iter().map(|c| bbox(c)).collect();
        let mut containers: Vec<Vec<usize>> = vec![Vec::new(); m];
        // Contour j is a candidate for contour i's vertex 0, q, iff q is in j's box: the
        // sweep pairs q with the boxes whose x-range holds it, then y is tested.
        let lo: Vec<f64> = boxes.iter().map(|b| b.minx).collect();
        let hi: Vec<f64> = boxes.iter().map(|b| b.maxx).collect();
        let queries: Vec<(usize, f64)> = (0..m)
            .filter_map(|i| contours[i].first().map(|q| (i, q.x)))
            .collect();
        for_each_x_overlap(&lo, &hi, &queries, |i, j| {
            let (q, b) = (contours[i][0], boxes[j]);
            if j != i
                && q.y >= b.miny
                && q.y <= b.maxy
                && point_in_contour(contours[j], q) != Location::Outside
            {
                containers[i].push(j);
            }
        });
        let mut nodes: Vec<NestingNode> = containers
            .iter()
            .map(|c| NestingNode {
                depth: c.len() as u32,
                ..NestingNode::default()
            })
            .collect();
        let mut roots = Vec::new();
        for i in 0..m {
            let parent = containers[i]
                .iter()
                .copied()
                .max_by_key(|&j| (containers[j].len(), std::cmp::Reverse(j)));
            match parent {
                Some(p) => {
                    nodes[i].parent = Some(ContourId(p as u32));
                    nodes[p].children.push(ContourId(i as u32));
                }
                None => roots.push(ContourId(i as u32)),
            }
        }
        NestingForest { nodes, roots }
    }

    /// Number of contours.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    /// Whether the level has no contours.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
    /// Depth (level-in-a-tree) of a contour.
    pub fn depth(&self, id: ContourId) -> u32 {
        self.nodes[id.index()].depth
    }
    /// The innermost contour enclosing `id`.
    pub fn parent(&self, id: ContourId) -> Option<ContourId> {
        self.nodes[id.index()].parent
    }
    /// The contours directly inside `id`.
    pub fn children(&self, id: ContourId) -> &[ContourId] {
        &self.nodes[id.index()].children
    }
    /// The contours of depth 0.
    pub fn roots(&self) -> &[ContourId] {
        &self.roots
    }
    /// Whether `id` is an outer (external) wall: even depth.
    pub fn is_outer_wall(&self, id: ContourId) -> bool {
        self.depth(id).is_multiple_of(2)
    }
    /// Whether `id` is an inner (internal) wall, a hole: odd depth.
    pub fn is_hole(&self, id: ContourId) -> bool {
        !self.is_outer_wall(id)
    }
    /// Largest depth (0 for a level of unnested contours; 0 also for an empty level).
    pub fn max_depth(&self) -> u32 {
        self.nodes.iter().map(|n| n.depth).max().unwrap_or(0)
    }
    /// Number of outer walls (even depth).
    pub fn outer_wall_count(&self) -> usize {
        self.nodes
            .iter()
            .filter(|n| n.depth.is_multiple_of(2))
            .count()
    }
    /// Number of holes (odd depth).
    pub fn hole_count(&self) -> usize {
        self.nodes.len() - self.outer_wall_count()
    }
    /// One region per contour, in id order: the contour minus its direct children.
    pub fn regions(&self) -> Vec<Region> {
        (0..self.nodes.len())
            .map(|i| {
                let id = ContourId(i as u32);
                Region {
                    boundary: id,
                    holes: self.nodes[i].children.clone(),
                    solid: self.is_outer_wall(id),
                }
            })
            .collect()
    }
    /// The solid regions SR (outer wall minus its direct holes).
    pub fn solid_regions(&self) -> Vec<Region> {
        self.regions().into_iter().filter(|r| r.solid).collect()
    }
    /// The non-solid regions NSR (hole minus the islands directly inside it).
    pub fn non_solid_regions(&self) -> Vec<Region> {
        self.regions().into_iter().filter(|r| !r.solid).collect()
    }
    /// The innermost contour whose closed interior contains `q` (exact), or `None` when `q` is
    /// outside every contour; with [`Location::Boundary`] when `q` is on that contour's
    /// boundary. `contours` must be the ones the forest was built from. `q` is in the material
    /// iff the returned contour is an outer wall and `q` is inside (not on) it, or `q` is on
    /// a boundary.
    pub fn locate(&self, contours: &[&[Point2]], q: Point2) -> Option<(ContourId, Location)> {
        // Walk down from the roots: at most one child of a contour contains q.
        let mut current: Option<(ContourId, Location)> = None;
        let mut candidates: &[ContourId] = &self.roots;
        'down: loop {
            for &c in candidates {
                let Some(pts) = contours.get(c.index()) else {
                    continue;
                };
                match point_in_contour(pts, q) {
                    Location::Outside => {}
                    Location::Boundary => return Some((c, Location::Boundary)),
                    Location::Inside => {
                        current = Some((c, Location::Inside));
                        candidates = self.children(c);
                        continue 'down;
                    }
                }
            }
            return current;
        }
    }
    /// Whether `q` lies in the material of the level (inside an outer wall and outside its
    /// holes), boundary included; exact.
    pub fn in_material(&self, contours: &[&[Point2]], q: Point2) -> bool {
        match self.locate(contours, q) {
            None => false,
            Some((_, Location::Boundary)) => true,
            Some((c, _)) => self.is_outer_wall(c),
        }
    }
}

/// Reverses a contour keeping vertex 0 first (so its [`super::SourceRef`] line stays right).
pub(crate) fn reverse_keep_first<T>(points: &mut [T]) {
    if points.len() > 2 {
        points[1..].reverse();
    }
}

impl Level {
    /// The nesting forest of this level (precondition: validated).
    pub fn forest(&self) -> NestingForest {
        let views: Vec<&[Point2]> = self.contours.iter().map(|c| c.points.as_slice()).collect();
        NestingForest::build(&views)
    }

    /// Builds the forest and normalises orientations (SPEC.md §1): even depth
    /// counter-clockwise, odd depth clockwise; a reversed contour keeps its vertex 0 and has
    /// `reversed` set in its node. Precondition: validated.
    pub fn orient(&mut self) -> NestingForest {
        let mut forest = self.forest();
        for (i, c) in self.contours.iter_mut().enumerate() {
            let want = if forest.nodes[i].depth.is_multiple_of(2) {
                Sign::Positive
            } else {
                Sign::Negative
            };
            let have = contour_orientation(&c.points);
            if have != want && have != Sign::Zero {
                reverse_keep_first(&mut c.points);
                forest.nodes[i].reversed = true;
            }
        }
        forest
    }
}

impl ContourStack {
    /// Orients every level and returns their forests (precondition: validated).
    pub fn orient(&mut self) -> Vec<NestingForest> {
        self.levels.iter_mut().map(Level::orient).collect()
    }

    /// [`ContourStack::validate`] then [`ContourStack::orient`]: what the PSM starts from.
    pub fn prepare(
        &mut self,
        options: &super::ValidationOptions,
    ) -> Result<(Vec<NestingForest>, super::ValidationReport), super::ContourError> {
        let repairs = self.validate(options)?;
        Ok((self.orient(), repairs))
    }
}
