//! Elimination of tetrahedra (thesis §5.5 with the corrections of §6.4).
//!
//! Of the tetrahedra of a slab's Joint Voronoi Diagram (JVD) only those inside the object are
//! kept. The rules, applied in this order:
//!
//! 0. **Unmapped** (chapter 3, 2DSS; ours in this form): the 2DSS of the slab
//!    (`similarity::mapping_groups`) puts every contour of its two levels into one mapping
//!    group; each group is a skin of its own (or, with Φ on one side, a cap). Two triggers:
//!    * **Φ**: a group with Φ on one side is a region (a contour with its holes) that overlaps
//!      nothing on the other level by at least the threshold: it ends there and must be
//!      capped, not joined to whatever the Delone tetrahedra reach on the other level (a
//!      contour far from any other, or a small one beside an unrelated large one). Every
//!      tetrahedron of the slab with a vertex in such a region (its contour vertices, and the
//!      vertices of its internal triangles, internal points included) is eliminated; the
//!      region is then closed by the other slab's tetrahedra on its triangles, or, if it maps
//!      to nothing on either side, by an island cap (`assembly`).
//!    * **Cross-group**: a tetrahedron whose vertices lie in the regions of two different
//!      solid groups is eliminated (`cross_group`). The thesis builds one JVD per group, so
//!      no tetrahedron joins two skins; here the slab has one JVD (the levels' triangulations
//!      are shared with the neighbouring slabs, see `assembly`), and without this two tubes
//!      that pass close to each other without overlapping (a knot sliced across, 13 levels)
//!      were joined by Delone tetrahedra into extra handles. Where a contour vertex's Delone
//!      neighbours on the other level all lie in another group, the vertex is left in no
//!      tetrahedron; the reconstruction then names it (`PsmError::LostVertex`) and
//!      `psm::reconstruct_with` turns rule 0 off in the two slabs beside that contour ("BODY":
//!      one contour).
//!
//!    Off with `PsmOptions::overlap_threshold = None`.
//! 1. **External** (§5.5): a T1 / T2 whose base Delone triangle is external (its Voronoi vertex
//!    is an external Voronoi vertex) is eliminated.
//! 2. **T12 solidity** (§6.4, replacing the T12 part of the non-solid rule of §5.5): a T12 is
//!    kept iff it is 1-solid and 2-solid, where "i-solid" means that its Delone edge on level i
//!    is solid — a contour edge or an internal edge, i.e. at least one of its two flanking
//!    triangles is internal. A T12 with an edge on the external Voronoi skeleton (EVS) is thus
//!    eliminated.
//!
//!    **2c. T12 in a concavity** (ours): a T12 whose two Delone edges are both contour edges
//!    is 1-solid and 2-solid, yet where the material is concave — a hole, the notch of a star
//!    — it can join two different sides of the concavity and fill a corner of it. Every check
//!    passes and the cross-sections are exact; only the volume is wrong (a 4 × 4 square washer
//!    with a 2 × 2 hole on two levels: 24 + 4/3 instead of 24; a disc with a hole, sheared:
//!    +6 %). Such a T12 is eliminated (`Outside`) when its JVD vertex `v` — the crossing of
//!    its two edges' perpendicular bisectors, the projection of its circumcentre — lies
//!    strictly on the outer side of both contour edges (to their right, the material being on
//!    the left; exact, `predicates::bisector_crossing_side`) **and** inside the convex hull of
//!    the contour of one of the two edges (exact `orient2d` on `v` rounded once to f64, as
//!    every constructed point). The hull condition keeps the walls of slanted convex tubes:
//!    there the bisectors of the T12's edges are nearly parallel and cross far outside both
//!    contours, and the T12 belongs to the tube (without it, sheared circles lost 0.5–12 % of
//!    their volume). A crossing on an edge's line, parallel bisectors, or a `v` that does not
//!    round to a finite point keep the T12 (rule 2 alone decides) — unless the second test
//!    holds: `v` outside both edges as above, and the T12's centroid projected (the mean of
//!    its four vertices, rounded once) strictly outside the material of both levels (exact
//!    visibility walks, `RefinedLevel::strictly_outside_from`) and inside the convex hulls of
//!    both edges' contours. That is a T12 in a concavity both levels share, whose bisectors
//!    cross beyond the concavity's chord: a prism over a notched polygon (an arrow, a star,
//!    an L turned off the axes) had part of each notch filled, +5 % to +22 % of its volume,
//!    with every check passing. The walls of a slanted tube keep their centroids inside one
//!    level's material (or outside the hulls where the tube moves by more than its width).
//!
//!    **2b. Detached T12** (ours; the thesis leaves these as non-manifold situations, §11.2.2):
//!    around a contour edge of either level the slab's tetrahedra form a fan, from the Ti on
//!    the edge's internal triangle through T12 tetrahedra (ordered as the edge's Voronoi edge
//!    crosses the other level's Voronoi edges) to the Ti on its external triangle. Outside the
//!    other level's contour, Voronoi edges dual to its contour edges (solid) alternate with
//!    those of its external skeleton (not solid), so rule 2 alone keeps runs of T12 that touch
//!    the edge but not the solid — fins that give the edge four or more surface faces (929 such
//!    edges on the knot sample, 11,385 on "BODY", before this rule). Walking the fan from the
//!    internal Ti, every T12 after the first eliminated one is eliminated too: the kept part
//!    of the fan is one run attached to the inside, so the edge has exactly two surface faces
//!    from this slab. No level cross-section changes (a T12 has no base).
//!    **2d. T12 in the band above a contour's notches** (ours; only in the attempts
//!    `psm::reconstruct_with` makes with `PsmOptions::band_rule`): a T12 with one solid Delone
//!    edge and one that is not (on its level's external skeleton) is kept when the midpoint of
//!    the non-solid edge (rounded once) lies strictly inside the other level's material (an
//!    exact visibility walk from the solid edge, `RefinedLevel::strictly_inside_from`). Where
//!    a rough contour (a segmentation's staircase, radial noise) lies several point spacings
//!    inside the next level's, its notches have external triangles and skeleton edges that
//!    rule 2 would eliminate with every T12 above them: pockets from the notches up to the
//!    other level, each pinching a vertex there, and the repairs then fill them by force or
//!    close them with handles (two noisy concentric circles, 400 points each, radii 0.5 and 1,
//!    0.25 apart, seeds 1–4 of `tests/psm_shapes.rs`: 211–379 forced places and genus 1–11
//!    without the rule, 6–11 and genus 0 with it, the volume within 0.7 % of the smooth
//!    frustum's). The non-solid edge must close a notch: its ends on one contour at most
//!    `NOTCH_SPAN` (4) contour edges apart; a concave bay of a smooth contour is wider, and
//!    without that limit the rule bridged the bays of the knot cut by 7 planes (too coarse
//!    for the PSM; `tests/psm_cli.rs`) and a closed mesh came out where the PSM must refuse.
//!    Even so it is a second attempt, not a default (`psm::reconstruct_with`). A notch's
//!    mouth then touches the level plane (an edge on the plane outside the contour, counted
//!    in `cross_sections.level_edges_outside`); the level's region is unchanged.
//! 3. **Non-solid connections** (§5.5): the kept Ti tetrahedra are grouped by face adjacency
//!    (two T1 sharing a vertical face: adjacent bases with the same apex; the JVD's Ti–Ti
//!    edges); a group with no face shared with a kept T12 is eliminated.
//!
//!    **3b. Islands inside the other level** (ours): rules 2b and 3 can cut a small contour
//!    off the slab although it lies inside the other level's material. A pixel island that
//!    touches the boundary of the region above (marching squares put both levels' vertices on
//!    the same grid, so the island's corner lies under a vertex of that boundary): its Ti all
//!    have that boundary vertex as apex, and the T12 joining its edges to the region's edges
//!    there sit, in the fan of the region's contour edge, after the T12 of the gap between the
//!    island and the rest of the level — rule 2b detaches them, rule 3 then drops the Ti, and
//!    the island was capped apart (an extra shell; `scripts/voxel_sweep`). So a contour left
//!    with no kept tetrahedron on its side of the slab (no kept Ti on a triangle, no kept T12
//!    on an edge, with one of its vertices), none of whose vertices lies strictly outside the
//!    other level's material (exact visibility walk), gets back the Ti groups rule 3
//!    eliminated on its triangles and the T12 next to them that rule 2b detached while their
//!    fan on the island's side held them attached (`island_restored`). The contour edge whose
//!    fan then has two kept runs is left to the repairs of `assembly`.
//!
//! "Keep the bases of the Ti tetrahedra eliminated for non-solid connections" (§6.4, §11.2.1):
//! the surface is assembled as the boundary of the union of the kept tetrahedra of all slabs
//! (see `assembly`), so the base of such a tetrahedron is a surface face exactly when the
//! tetrahedron on the other side of the level (in the adjacent slab) is kept — which is where the
//! thesis needed it to close the hole. Where no tetrahedron on the other side exists (first and
//! last level) or it was eliminated too, keeping the base would leave a dangling face or a
//! doubled membrane; the union rule drops it instead, so the result stays closed.

use super::level::{NO_CONTOUR, RefinedLevel};
use super::slab::{NO_TET, Tet, TetKind};
use crate::predicates::{Point2, Sign, bisector_crossing_side, lex_cmp2, orient2d};

/// Why a tetrahedron was eliminated (or not).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    Kept,
    /// Rule 1: external base.
    External,
    /// Rule 2: T12 not 1-solid or not 2-solid.
    NotSolid,
    /// Rule 3: Ti group without a kept T12 neighbour.
    NonSolidConnection,
    /// Rule 2b: T12 beyond an eliminated T12 in the fan of a contour edge, walked from the
    /// edge's internal Ti.
    Detached,
    /// Rule 0: has a vertex in a region that the 2DSS maps to Φ on the slab's other level, or
    /// vertices in regions of two different mapping groups.
    Unmapped,
    /// Rule 2c: T12 on two contour edges whose JVD vertex lies outside both, in the convex
    /// hull of one of their contours (a T12 filling part of a concavity).
    Outside,
}

/// Counters of the elimination (summed over slabs in the run statistics).
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct EliminationCounts {
    /// Rule 0: tetrahedra with a vertex in a region mapped to Φ.
    pub unmapped: usize,
    /// Rule 0: tetrahedra joining regions of two different mapping groups.
    pub cross_group: usize,
    pub external_t1: usize,
    pub external_t2: usize,
    pub t12_not_solid: usize,
    pub t12_detached: usize,
    /// Rule 2c: T12 in a concavity (JVD vertex outside both contour edges, inside the convex
    /// hull of one of their contours).
    pub t12_outside: usize,
    /// Rule 2d: T12 with one edge not solid kept, that edge's midpoint being strictly inside
    /// the other level's material (the band above a contour's notches).
    pub t12_band: usize,
    pub non_solid_t1: usize,
    pub non_solid_t2: usize,
    /// Rule 3b: tetrahedra given back to a contour that kept none in the slab although it lies
    /// inside the other level's material (Ti of rule 3, T12 of rule 2b; counted as kept, not
    /// in those rules' counts).
    pub island_restored: usize,
    pub kept_t1: usize,
    pub kept_t2: usize,
    pub kept_t12: usize,
}

impl EliminationCounts {
    pub fn add(&mut self, o: &EliminationCounts) {
        self.unmapped += o.unmapped;
        self.cross_group += o.cross_group;
        self.external_t1 += o.external_t1;
        self.external_t2 += o.external_t2;
        self.t12_not_solid += o.t12_not_solid;
        self.t12_detached += o.t12_detached;
        self.t12_outside += o.t12_outside;
        self.t12_band += o.t12_band;
        self.non_solid_t1 += o.non_solid_t1;
        self.non_solid_t2 += o.non_solid_t2;
        self.island_restored += o.island_restored;
        self.kept_t1 += o.kept_t1;
        self.kept_t2 += o.kept_t2;
        self.kept_t12 += o.kept_t12;
    }
}

fn find(p: &mut [u32], mut x: u32) -> u32 {
    while p[x as usize] != x {
        p[x as usize] = p[p[x as usize] as usize];
        x = p[x as usize];
    }
    x
}

/// [`PhiVertices::lower_group`] of a vertex in no solid mapping group.
pub const NO_GROUP: u32 = u32::MAX;

/// What rule 0 needs of the 2DSS of a slab, per vertex of its two levels (`lower[v]`: vertex
/// `v` of the lower level): whether it lies in a region mapped to Φ on the other side (the
/// region's contour vertices and the vertices of its internal triangles, internal points
/// included), and the index of the solid mapping group of its region ([`NO_GROUP`]: none,
/// e.g. a contour dropped by a filter; both group arrays empty when the slab has at most one
/// solid group).
#[derive(Clone, Debug, Default)]
pub struct PhiVertices {
    pub lower: Vec<bool>,
    pub upper: Vec<bool>,
    pub lower_group: Vec<u32>,
    pub upper_group: Vec<u32>,
}

/// Applies rules 0–3 to the tetrahedra of the slab `lo`–`hi` (vertex ids slab-local); rule 0
/// only with `phi`, rule 2c only with `concavity_rule`, rule 2d only with `band_rule`.
pub fn eliminate(
    lo: &RefinedLevel,
    hi: &RefinedLevel,
    tets: &[Tet],
    phi: Option<&PhiVertices>,
    concavity_rule: bool,
    band_rule: bool,
) -> (Vec<Fate>, EliminationCounts) {
    let mut fate = Vec::with_capacity(tets.len());
    let mut c = EliminationCounts::default();
    let n1 = lo.points.len() as u32;
    // Rule 0: a tetrahedron with a vertex in a region mapped to Φ (every tetrahedron of the
    // slab reaches the other level), or with vertices in two groups' regions.
    // The entry of slab vertex `x` (the lower level's ids below `n1`) in per-level arrays.
    fn entry<T: Copy>(lower: &[T], upper: &[T], x: u32, n1: u32) -> Option<T> {
        if x < n1 {
            lower.get(x as usize).copied()
        } else {
            upper.get((x - n1) as usize).copied()
        }
    }
    let unmapped = |t: &Tet| -> bool {
        phi.is_some_and(|p| {
            t.v.iter()
                .any(|&x| entry(&p.lower, &p.upper, x, n1).unwrap_or(false))
        })
    };
    let cross = |t: &Tet| -> bool {
        phi.is_some_and(|p| {
            let mut groups =
                t.v.iter()
                    .filter_map(|&x| entry(&p.lower_group, &p.upper_group, x, n1))
                    .filter(|&h| h != NO_GROUP);
            groups.next().is_some_and(|g| groups.any(|h| h != g))
        })
    };
    let mut hulls = [ConvexHulls::new(lo), ConvexHulls::new(hi)];
    let mut positions = [LoopPositions::new(lo), LoopPositions::new(hi)];
    for t in tets {
        if unmapped(t) {
            c.unmapped += 1;
            fate.push(Fate::Unmapped);
            continue;
        }
        if cross(t) {
            c.cross_group += 1;
            fate.push(Fate::Unmapped);
            continue;
        }
        let f = match t.kind {
            TetKind::T1 if !lo.internal[t.base as usize] => {
                c.external_t1 += 1;
                Fate::External
            }
            TetKind::T2 if !hi.internal[t.base as usize] => {
                c.external_t2 += 1;
                Fate::External
            }
            TetKind::T12 => {
                let solid = [
                    lo.edge_solid(t.e1[0], t.e1[1]),
                    hi.edge_solid(t.e2[0], t.e2[1]),
                ];
                if solid != [true, true] {
                    if band_rule && in_band(lo, hi, t.e1, t.e2, solid, &mut positions) {
                        c.t12_band += 1;
                        Fate::Kept
                    } else {
                        c.t12_not_solid += 1;
                        Fate::NotSolid
                    }
                } else if concavity_rule && in_concavity(lo, hi, t.e1, t.e2, &mut hulls) {
                    c.t12_outside += 1;
                    Fate::Outside
                } else {
                    Fate::Kept
                }
            }
            _ => Fate::Kept,
        };
        fate.push(f);
    }
    // Rule 2b.
    let attached = detach_fans(lo, hi, tets, &mut fate, &mut c);
    // Rule 3: Ti groups by the slab's face adjacency (each face once, from its lower id).
    let mut parent: Vec<u32> = (0..tets.len() as u32).collect();
    let mut anchored = vec![false; tets.len()];
    for (a, t) in tets.iter().enumerate() {
        if fate[a] != Fate::Kept {
            continue;
        }
        for &b in &t.nb {
            if b == NO_TET || (b as usize) < a || fate[b as usize] != Fate::Kept {
                continue;
            }
            let (ka, kb) = (t.kind, tets[b as usize].kind);
            match (ka == TetKind::T12, kb == TetKind::T12) {
                (false, false) => {
                    let (ra, rb) = (find(&mut parent, a as u32), find(&mut parent, b));
                    parent[ra as usize] = rb;
                }
                (false, true) => anchored[a] = true,
                (true, false) => anchored[b as usize] = true,
                (true, true) => {}
            }
        }
    }
    let mut root_anchored = vec![false; tets.len()];
    for i in 0..tets.len() {
        if fate[i] == Fate::Kept && tets[i].kind != TetKind::T12 && anchored[i] {
            let r = find(&mut parent, i as u32);
            root_anchored[r as usize] = true;
        }
    }
    for i in 0..tets.len() {
        if fate[i] != Fate::Kept {
            continue;
        }
        match tets[i].kind {
            TetKind::T12 => c.kept_t12 += 1,
            k => {
                let r = find(&mut parent, i as u32);
                if root_anchored[r as usize] {
                    if k == TetKind::T1 {
                        c.kept_t1 += 1;
                    } else {
                        c.kept_t2 += 1;
                    }
                } else {
                    fate[i] = Fate::NonSolidConnection;
                    if k == TetKind::T1 {
                        c.non_solid_t1 += 1;
                    } else {
                        c.non_solid_t2 += 1;
                    }
                }
            }
        }
    }
    // Rule 3b: it gives back only what rule 3 eliminated.
    if c.non_solid_t1 + c.non_solid_t2 == 0 {
        return (fate, c);
    }
    let [t1, t2, t12] = restore_islands(lo, hi, tets, &mut fate, &mut parent, &attached);
    c.non_solid_t1 -= t1;
    c.non_solid_t2 -= t2;
    c.t12_detached -= t12;
    c.kept_t1 += t1;
    c.kept_t2 += t2;
    c.kept_t12 += t12;
    c.island_restored += t1 + t2 + t12;
    (fate, c)
}

/// Rule 2d: a T12 with one solid Delone edge and one that is not (on its level's external
/// skeleton; `solid`: whether `e1`, `e2` are) whose non-solid edge's midpoint (rounded once)
/// lies strictly inside the material of the other level: the band between a contour and a
/// larger one around it, above the notches of the smaller one.
/// The non-solid edge must close a notch: its ends on one contour, at most [`NOTCH_SPAN`]
/// contour edges apart (a concave bay of a smooth contour, which the rule must not bridge, is
/// wider).
fn in_band(
    lo: &RefinedLevel,
    hi: &RefinedLevel,
    e1: [u32; 2],
    e2: [u32; 2],
    [s1, s2]: [bool; 2],
    positions: &mut [LoopPositions; 2],
) -> bool {
    let mid = |l: &RefinedLevel, e: [u32; 2]| {
        let (a, b) = (l.points[e[0] as usize], l.points[e[1] as usize]);
        Point2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y))
    };
    let [p_lo, p_hi] = positions;
    match (s1, s2) {
        (false, true) => p_lo.notch(e1) && hi.strictly_inside_from(mid(lo, e1), e2[0], e2[1]),
        (true, false) => p_hi.notch(e2) && lo.strictly_inside_from(mid(hi, e2), e1[0], e1[1]),
        _ => false,
    }
}

/// Rule 2d's widest notch, in contour edges between the ends of the edge that closes it.
const NOTCH_SPAN: usize = 4;

/// Each vertex's place in its refined contour loop, computed when first asked for.
struct LoopPositions<'a> {
    level: &'a RefinedLevel,
    place: Option<Vec<u32>>,
}

impl<'a> LoopPositions<'a> {
    fn new(level: &'a RefinedLevel) -> Self {
        LoopPositions { level, place: None }
    }

    /// Whether `a b` joins two vertices of one contour at most [`NOTCH_SPAN`] edges apart.
    fn notch(&mut self, [a, b]: [u32; 2]) -> bool {
        let lv = self.level;
        let place = self.place.get_or_insert_with(|| {
            let mut place = vec![u32::MAX; lv.points.len()];
            for c in &lv.contours {
                for (k, &v) in c.iter().enumerate() {
                    if let Some(p) = place.get_mut(v as usize) {
                        *p = k as u32;
                    }
                }
            }
            place
        });
        let (Some(&ca), Some(&cb)) = (
            lv.vertex_contour.get(a as usize),
            lv.vertex_contour.get(b as usize),
        ) else {
            return false;
        };
        let (Some(&pa), Some(&pb), Some(c)) = (
            place.get(a as usize),
            place.get(b as usize),
            lv.contours.get(ca as usize),
        ) else {
            return false;
        };
        if ca != cb || ca == NO_CONTOUR || pa == u32::MAX || pb == u32::MAX {
            return false;
        }
        let d = (pa as usize).abs_diff(pb as usize);
        d.min(c.len() - d) <= NOTCH_SPAN
    }
}

/// The convex hulls of a level's contours (counter-clockwise, exact turns), computed when
/// first asked for.
struct ConvexHulls<'a> {
    level: &'a RefinedLevel,
    hulls: Vec<Option<Vec<Point2>>>,
}

impl<'a> ConvexHulls<'a> {
    fn new(level: &'a RefinedLevel) -> Self {
        ConvexHulls {
            level,
            hulls: vec![None; level.contours.len()],
        }
    }

    /// Whether `v` lies strictly inside the convex hull of the contour through vertex `x`.
    fn contains(&mut self, x: u32, v: Point2) -> bool {
        let lv = self.level;
        let Some(&ci) = lv.vertex_contour.get(x as usize) else {
            return false;
        };
        let (Some(slot), Some(contour)) = (
            self.hulls.get_mut(ci as usize),
            lv.contours.get(ci as usize),
        ) else {
            return false;
        };
        let hull = slot.get_or_insert_with(|| {
            convex_hull(contour.iter().map(|&i| lv.points[i as usize]).collect())
        });
        inside_convex(hull, v)
    }
}

/// Andrew's monotone chain with exact turns: the hull's vertices counter-clockwise, without
/// collinear ones.
fn convex_hull(mut pts: Vec<Point2>) -> Vec<Point2> {
    pts.sort_by(|p, q| lex_cmp2(*p, *q));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    // Appends `p` to the chain that starts at `start`, popping what does not turn left.
    fn grow(hull: &mut Vec<Point2>, start: usize, p: Point2) {
        while hull.len() >= start + 2
            && orient2d(hull[hull.len() - 2], hull[hull.len() - 1], p) != Sign::Positive
        {
            hull.pop();
        }
        hull.push(p);
    }
    let mut hull: Vec<Point2> = Vec::with_capacity(pts.len() + 1);
    for &p in &pts {
        grow(&mut hull, 0, p);
    }
    hull.pop();
    let start = hull.len();
    for &p in pts.iter().rev() {
        grow(&mut hull, start, p);
    }
    hull.pop();
    hull
}

/// Whether `v` lies strictly inside the counter-clockwise convex polygon `hull` (exact; a
/// binary search for the wedge from `hull[0]` holding `v`).
fn inside_convex(hull: &[Point2], v: Point2) -> bool {
    let n = hull.len();
    if n < 3 {
        return false;
    }
    let o = hull[0];
    if orient2d(o, hull[1], v) != Sign::Positive || orient2d(hull[n - 1], o, v) != Sign::Positive {
        return false;
    }
    // The last k in 1..n−1 with v strictly left of o → hull[k].
    let (mut lo, mut hi) = (1, n - 1);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if orient2d(o, hull[mid], v) == Sign::Positive {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    orient2d(hull[lo], hull[lo + 1], v) == Sign::Positive
}

/// Rule 2c (module docs): the edges `e1` (lower level) and `e2` (upper level) of a T12 are
/// both contour edges, the crossing point `v` of their perpendicular bisectors lies strictly
/// to the right of both as each contour runs (outside the material), and `v` rounded to f64
/// lies inside the convex hull of one of the two contours, or the T12's projected centroid
/// lies strictly outside both levels' material and inside both contours' hulls.
fn in_concavity(
    lo: &RefinedLevel,
    hi: &RefinedLevel,
    e1: [u32; 2],
    e2: [u32; 2],
    hulls: &mut [ConvexHulls<'_>; 2],
) -> bool {
    let directed = |lv: &RefinedLevel, [a, b]: [u32; 2]| {
        if lv.contour_edges.contains(&(a, b)) {
            Some((a, lv.points[a as usize], lv.points[b as usize]))
        } else if lv.contour_edges.contains(&(b, a)) {
            Some((b, lv.points[b as usize], lv.points[a as usize]))
        } else {
            None
        }
    };
    let (Some((x1, a, b)), Some((x2, c, d))) = (directed(lo, e1), directed(hi, e2)) else {
        return false;
    };
    if bisector_crossing_side(a, b, c, d) != Some(Sign::Negative)
        || bisector_crossing_side(c, d, a, b) != Some(Sign::Negative)
    {
        return false;
    }
    let [h1, h2] = hulls;
    if let Some(v) = bisector_crossing(a, b, c, d)
        && (h1.contains(x1, v) || h2.contains(x2, v))
    {
        return true;
    }
    // The T12's centroid, projected (the mean of its four vertices, rounded once), strictly
    // outside both levels' material and inside both contours' hulls: the T12 lies in a
    // concavity the two levels share (a notch of a prism, whose bisectors cross beyond the
    // notch's chord and so outside the hull).
    let m = Point2::new(
        0.25 * ((a.x + b.x) + (c.x + d.x)),
        0.25 * ((a.y + b.y) + (c.y + d.y)),
    );
    // Strictly right of both directed edges first (exact, cheap): a wall of a tube has its
    // centroid between its two edges, left of one of them.
    m.x.is_finite()
        && m.y.is_finite()
        && orient2d(a, b, m) == Sign::Negative
        && orient2d(c, d, m) == Sign::Negative
        && h1.contains(x1, m)
        && h2.contains(x2, m)
        && lo.strictly_outside_from(m, e1[0], e1[1])
        && hi.strictly_outside_from(m, e2[0], e2[1])
}

/// The crossing point of the perpendicular bisectors of `ab` and `cd`, constructed in f64 and
/// rounded once (relative to `a`: `w = v − a` solves `2 w·(b − a) = |b − a|²` and
/// `2 w·(d − c) = |d − a|² − |c − a|²`); a coordinate below the predicates' range is taken as
/// 0. None when it is not finite or beyond the range (the crossing is then far outside every
/// contour).
fn bisector_crossing(a: Point2, b: Point2, c: Point2, d: Point2) -> Option<Point2> {
    let (ux, uy) = (b.x - a.x, b.y - a.y);
    let (px, py) = (d.x - c.x, d.y - c.y);
    let r1 = 0.5 * (ux * ux + uy * uy);
    let (dx, dy, cx, cy) = (d.x - a.x, d.y - a.y, c.x - a.x, c.y - a.y);
    let r2 = 0.5 * ((dx * dx + dy * dy) - (cx * cx + cy * cy));
    let det = ux * py - uy * px;
    let v = Point2::new(
        a.x + (r1 * py - uy * r2) / det,
        a.y + (ux * r2 - r1 * px) / det,
    );
    let range = crate::predicates::ORIENT2D_RANGE;
    let fit = |t: f64| {
        if t.is_finite() && t.abs() < range.min_abs {
            Some(0.0)
        } else {
            range.contains(t).then_some(t)
        }
    };
    Some(Point2::new(fit(v.x)?, fit(v.y)?))
}

/// Rule 3b (module docs): a contour of either level left with no kept tetrahedron on its side
/// of the slab (no kept Ti on a triangle, no kept T12 on an edge, with one of its vertices),
/// none of whose vertices lies strictly outside the other level's material, gets back the Ti
/// groups rule 3 eliminated on its triangles, with the T12 next to them that rule 2b detached
/// although their fan on this contour's side holds them attached (`attached`). Returns the
/// numbers of T1, T2 and T12 given back.
fn restore_islands(
    lo: &RefinedLevel,
    hi: &RefinedLevel,
    tets: &[Tet],
    fate: &mut [Fate],
    parent: &mut [u32],
    attached: &[bool],
) -> [usize; 3] {
    let n1 = lo.points.len();
    let mut touched = vec![false; n1 + hi.points.len()];
    for (t, f) in tets.iter().zip(fate.iter()) {
        if *f != Fate::Kept {
            continue;
        }
        match t.kind {
            TetKind::T1 => lo.triangles[t.base as usize]
                .iter()
                .for_each(|&v| touched[v as usize] = true),
            TetKind::T2 => hi.triangles[t.base as usize]
                .iter()
                .for_each(|&v| touched[n1 + v as usize] = true),
            TetKind::T12 => {
                t.e1.iter().for_each(|&v| touched[v as usize] = true);
                t.e2.iter().for_each(|&v| touched[n1 + v as usize] = true);
            }
        }
    }
    // Slab ids of the vertices of the contours to give their tetrahedra back.
    let mut islands: Vec<u32> = Vec::new();
    for (lv, other, off) in [(lo, hi, 0), (hi, lo, n1)] {
        let Some(&(a, b)) = other.contour_edges.iter().next() else {
            continue;
        };
        for contour in &lv.contours {
            if contour.iter().any(|&v| touched[off + v as usize])
                || contour
                    .iter()
                    .any(|&v| other.strictly_outside_from(lv.points[v as usize], a, b))
            {
                continue;
            }
            islands.extend(contour.iter().map(|&v| (off + v as usize) as u32));
        }
    }
    if islands.is_empty() {
        return [0; 3];
    }
    islands.sort_unstable();
    let on_island = |t: &Tet| -> bool {
        let base: &[u32] = match t.kind {
            TetKind::T1 => &lo.triangles[t.base as usize],
            TetKind::T2 => &hi.triangles[t.base as usize],
            TetKind::T12 => return false,
        };
        let off = if t.kind == TetKind::T1 { 0 } else { n1 as u32 };
        base.iter()
            .any(|&v| islands.binary_search(&(v + off)).is_ok())
    };
    let mut roots: Vec<u32> = (0..tets.len())
        .filter(|&i| fate[i] == Fate::NonSolidConnection && on_island(&tets[i]))
        .map(|i| find(parent, i as u32))
        .collect();
    roots.sort_unstable();
    roots.dedup();
    let mut given = [0; 3];
    for i in 0..tets.len() {
        if fate[i] != Fate::NonSolidConnection
            || roots.binary_search(&find(parent, i as u32)).is_err()
        {
            continue;
        }
        fate[i] = Fate::Kept;
        given[if tets[i].kind == TetKind::T1 { 0 } else { 1 }] += 1;
        for &b in &tets[i].nb {
            if b != NO_TET && fate[b as usize] == Fate::Detached && attached[b as usize] {
                fate[b as usize] = Fate::Kept;
                given[2] += 1;
            }
        }
    }
    given
}

/// Rule 2b (module docs): around a contour edge of either level, the slab's tetrahedra form a
/// fan from the Ti on the edge's internal triangle through T12 tetrahedra to the Ti on its
/// external triangle (linked by their faces through the edge). The kept tetrahedra must be one
/// run starting at the internal Ti, or the edge gets more than two surface faces: every T12
/// after the first eliminated one of the walk is eliminated too (`Detached`).
fn detach_fans(
    lo: &RefinedLevel,
    hi: &RefinedLevel,
    tets: &[Tet],
    fate: &mut [Fate],
    c: &mut EliminationCounts,
) -> Vec<bool> {
    let n1 = lo.points.len() as u32;
    // Ti by base triangle, per level.
    let mut t1_of = vec![NO_TET; lo.triangles.len()];
    let mut t2_of = vec![NO_TET; hi.triangles.len()];
    for (i, t) in tets.iter().enumerate() {
        match t.kind {
            TetKind::T1 => t1_of[t.base as usize] = i as u32,
            TetKind::T2 => t2_of[t.base as usize] = i as u32,
            TetKind::T12 => {}
        }
    }
    let sides = [(lo, &t1_of, true), (hi, &t2_of, false)];
    let mut attached = vec![false; tets.len()];
    for (lv, ti_of, lower) in sides {
        let own = if lower { 0 } else { n1 };
        for &(a, b) in &lv.contour_edges {
            let Some(&tri) = lv.edge_tri.get(&(a, b)) else {
                continue;
            };
            let start = ti_of[tri as usize];
            if start == NO_TET {
                continue;
            }
            let (ga, gb) = (a + own, b + own);
            let st = &tets[start as usize];
            // The apex (the other level's vertex) and the slot of the base's third vertex:
            // the face opposite it is the first face of the fan through the edge.
            let Some(mut cur) =
                st.v.iter()
                    .copied()
                    .find(|&x| x != ga && x != gb && (x >= n1) == lower)
            else {
                continue;
            };
            let Some(mut slot) = st.v.iter().position(|&x| x != ga && x != gb && x != cur) else {
                continue;
            };
            let mut at = start;
            let mut cut = fate[start as usize] != Fate::Kept;
            // Around the edge, each tetrahedron shares the face (a, b, cur) with the next; the
            // walk ends at the Ti on the edge's external triangle, or on the hull.
            for _ in 0..tets.len() {
                let next = tets[at as usize].nb[slot];
                if next == NO_TET || tets[next as usize].kind != TetKind::T12 {
                    break;
                }
                let nt = &tets[next as usize];
                let (Some(w), Some(s)) = (
                    nt.v.iter()
                        .copied()
                        .find(|&x| x != ga && x != gb && x != cur),
                    nt.v.iter().position(|&x| x == cur),
                ) else {
                    break;
                };
                if cut {
                    if fate[next as usize] == Fate::Kept {
                        fate[next as usize] = Fate::Detached;
                        c.t12_detached += 1;
                    }
                } else if fate[next as usize] != Fate::Kept {
                    cut = true;
                } else {
                    attached[next as usize] = true;
                }
                at = next;
                slot = s;
                cur = w;
            }
        }
    }
    attached
}
