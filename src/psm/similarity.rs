//! 2DSS — 2D shape similarity (thesis chapter 3; SPEC.md §4 item 1): the mapping groups between
//! two adjacent levels.
//!
//! # Regions (§3.1)
//! Each contour `k` of a level bounds one region `R(k)`: the interior of `k` minus the interiors
//! of its children in the nesting forest. `R(k)` is a solid region (SR) if `k` has even depth
//! (an outer wall) and a non-solid region (NSR) if odd (an inner wall).
//!
//! # Mapping groups (§3.2)
//! Two regions of the same kind on the two levels overlap when the area of the intersection of
//! their projections is at least `threshold` times the area of the smaller one (design choice:
//! the thesis asks for "a significant portion of the area of each region"; measuring against the
//! smaller region lets a large region branch into several small ones, §3.2 fig. 3.2).
//! [`DEFAULT_THRESHOLD`] is 0.1. The mapping groups are the connected components of this
//! overlap relation, per kind; a region with no partner forms a group with Φ (the empty region)
//! on the other side.
//!
//! The overlap *area* is computed in f64 (a ratio against a threshold needs no exactness);
//! the inclusion and orientation decisions (depth, which side is material) are exact: depths
//! come from the nesting forest, and each contour's orientation is recomputed exactly
//! (orient2d at its lexicographically lowest vertex) rather than trusted.
//!
//! # Filters (§3.3)
//! * §3.3.1, internal walls. Rule 1: a non-solid group whose inner walls' parents are not all
//!   in one common solid group is discarded. Rules 2 and 3: a non-solid region `B` mapped to Φ
//!   is tiled (kept as a cap of `B`) if the area of `B` covered by the solid of the opposite
//!   level is at least `1 − threshold` of `B`, and ignored (the group is dropped; `B` stays in
//!   its parent's solid group) if it is at most `threshold`. Design choice: the thesis writes
//!   `Area(B ∩ Q)` "for every external wall Q" of the opposite level; the coverage by the
//!   opposite level's solid is used instead (it equals the sum over external walls when `B`
//!   meets no opposite hole, which is the case when `B` is mapped to Φ). Between the two
//!   thresholds the group is kept as a tile too (counted as partial).
//! * §3.3.2, redundancy: groups are taken in ascending level (the lowest depth among their
//!   contours, recomputed after each removal; ties: solid before non-solid, untouched before
//!   trimmed, then input order); each taken group's contours are removed from the remaining
//!   groups; groups left empty are dropped.
//!
//! Consequence, worth knowing when building skins: every inner wall (odd depth `d`) is a wall of
//! its parent's solid group (level ≤ `d − 1`), and every island (even depth `d + 1`) is the
//! outer wall of a solid group of level ≤ `d + 1`; with solid groups first on ties, every
//! non-solid group is emptied by the redundancy filter. So the kept groups are exactly the solid
//! groups (pairwise contour-disjoint): each solid group's skin must handle its holes itself (in
//! the B+G construction the Joint Voronoi Diagram of the group's contours does: a hole covered
//! on the other level is closed by tetrahedra of the other level's internal triangles — which
//! is the "tiling" of rule 2; its decision is still reported in [`Similarity::phi_holes`]). A
//! solid group with Φ on one side is a solid region that ends (or starts) there: a cap.
//!
//! Every dropped group is returned with its reason ([`Similarity::filtered`]): nothing is
//! dropped silently. After the filters every contour of both levels is in exactly one kept
//! group (checked).

use crate::predicates::{Point2, Sign};
use thiserror::Error;

/// Default overlap threshold (fraction of the smaller region's area).
pub const DEFAULT_THRESHOLD: f64 = 0.1;

/// One level's contours with their nesting forest.
#[derive(Clone, Copy, Debug)]
pub struct LevelShape<'a> {
    /// The contours (closing vertex not repeated). Their orientation is not trusted: it is
    /// recomputed exactly from the depth (even: counter-clockwise, odd: clockwise).
    pub contours: &'a [Vec<Point2>],
    /// The nesting forest: `parent[k]` is the innermost contour strictly containing contour `k`.
    pub parent: &'a [Option<usize>],
}

/// Solid or non-solid region (or mapping group).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RegionKind {
    /// SR: bounded outside by an outer wall (even depth).
    Solid,
    /// NSR: bounded outside by an inner wall (odd depth).
    NonSolid,
}

/// A mapping group `{regions of the lower level} vs {regions of the upper level}`.
#[derive(Clone, Debug, PartialEq)]
pub struct MappingGroup {
    pub kind: RegionKind,
    /// The regions of the lower level, each named by its outer contour (empty: Φ).
    pub lower_regions: Vec<usize>,
    /// The regions of the upper level (empty: Φ).
    pub upper_regions: Vec<usize>,
    /// The contours of the lower level in the group (the regions' boundaries, minus contours
    /// removed by the redundancy filter), ascending.
    pub lower: Vec<usize>,
    /// The contours of the upper level in the group, ascending.
    pub upper: Vec<usize>,
    /// level(mg): the lowest depth in the nesting forests among the group's contours.
    pub level: usize,
}

/// Which side of a group is Φ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhiSide {
    Lower,
    Upper,
}

impl MappingGroup {
    /// `Some(side)` if the group has Φ on `side` (its other side ends there and gets a cap).
    pub fn phi(&self) -> Option<PhiSide> {
        if self.lower_regions.is_empty() {
            Some(PhiSide::Lower)
        } else if self.upper_regions.is_empty() {
            Some(PhiSide::Upper)
        } else {
            None
        }
    }
}

/// Why a mapping group was filtered out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterReason {
    /// §3.3.1 rule 1: the parents of its inner walls are not mapped to each other.
    ParentsNotMapped,
    /// §3.3.1 rule 3: an inner wall mapped to Φ and barely covered: ignored.
    Ignored,
    /// §3.3.2: all its contours were already in lower groups.
    Redundant,
}

/// The result of the 2DSS for one slab.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Similarity {
    /// The kept mapping groups, each a skin (or, with Φ, a cap) to build.
    pub groups: Vec<MappingGroup>,
    /// The groups dropped by the filters, as they were when dropped.
    pub filtered: Vec<(MappingGroup, FilterReason)>,
    /// The decision of §3.3.1 rules 2 and 3 for every non-solid region mapped to Φ.
    pub phi_holes: Vec<PhiHole>,
}

/// A non-solid region (an inner wall minus its islands) with no partner on the other level,
/// and the decision of §3.3.1 rules 2 and 3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhiHole {
    /// The side that is Φ (the hole is on the other level).
    pub side: PhiSide,
    /// The inner wall bounding the region.
    pub contour: usize,
    /// Area of the region covered by the solid of the opposite level, over its area.
    pub coverage: f64,
    /// What the rules decide.
    pub decision: HoleDecision,
}

/// §3.3.1 rules 2 and 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HoleDecision {
    /// Rule 2 (coverage ≥ 1 − threshold): the hole is tiled (it closes between the levels).
    Tiled,
    /// Between the thresholds: tiled as well, counted apart.
    PartiallyTiled,
    /// Rule 3 (coverage ≤ threshold): ignored, the wall stays in its parent's solid group.
    Ignored,
}

/// Bad input to the 2DSS.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimilarityError {
    #[error("{level} level: the nesting forest has {parents} entries for {contours} contours")]
    ForestSize {
        level: &'static str,
        parents: usize,
        contours: usize,
    },
    #[error("{level} level, contour {contour}: bad parent in the nesting forest ({reason})")]
    BadForest {
        level: &'static str,
        contour: usize,
        reason: &'static str,
    },
    #[error("{level} level, contour {contour}: fewer than 3 vertices or zero area")]
    Degenerate { level: &'static str, contour: usize },
    #[error("threshold {0} is not in (0, 0.5)")]
    Threshold(f64),
    #[error("internal error: contour {contour} of the {level} level ends in {count} groups")]
    Coverage {
        level: &'static str,
        contour: usize,
        count: usize,
    },
}

const LOWER: &str = "lower";
const UPPER: &str = "upper";

/// One level prepared for the overlap computation.
struct Prepared {
    depth: Vec<usize>,
    /// The children of each contour in the nesting forest.
    children: Vec<Vec<usize>>,
    /// Area of the region bounded outside by each contour.
    region_area: Vec<f64>,
    /// Every contour edge oriented with the material to its left, with its contour.
    edges: Vec<(Point2, Point2, usize)>,
}

impl Prepared {
    fn new(shape: LevelShape<'_>, level: &'static str) -> Result<Prepared, SimilarityError> {
        let n = shape.contours.len();
        if shape.parent.len() != n {
            return Err(SimilarityError::ForestSize {
                level,
                parents: shape.parent.len(),
                contours: n,
            });
        }
        let mut children = vec![Vec::new(); n];
        for (k, p) in shape.parent.iter().enumerate() {
            if let Some(p) = *p {
                if p >= n {
                    return Err(SimilarityError::BadForest {
                        level,
                        contour: k,
                        reason: "parent index out of range",
                    });
                }
                children[p].push(k);
            }
        }
        let mut depth = vec![0usize; n];
        for (k, d) in depth.iter_mut().enumerate() {
            let mut c = k;
            let mut steps = 0;
            while let Some(p) = shape.parent[c] {
                steps += 1;
                if steps > n {
                    return Err(SimilarityError::BadForest {
                        level,
                        contour: k,
                        reason: "the parents form a cycle",
                    });
                }
                c = p;
            }
            *d = steps;
        }
        let mut signed = vec![0.0; n];
        let mut edges = Vec::new();
        for (k, pts) in shape.contours.iter().enumerate() {
            let o = crate::contour::contour_orientation(pts);
            if o == Sign::Zero {
                return Err(SimilarityError::Degenerate { level, contour: k });
            }
            // Material to the left: even depth counter-clockwise, odd depth clockwise.
            let want = if depth[k].is_multiple_of(2) {
                Sign::Positive
            } else {
                Sign::Negative
            };
            let m = pts.len();
            let mut area2 = 0.0;
            let o0 = pts[0];
            for i in 0..m {
                let (a, b) = (pts[i], pts[(i + 1) % m]);
                let (a, b) = if o == want { (a, b) } else { (b, a) };
                edges.push((a, b, k));
                area2 += (a.x - o0.x) * (b.y - o0.y) - (b.x - o0.x) * (a.y - o0.y);
            }
            signed[k] = 0.5 * area2;
        }
        let region_area = (0..n)
            .map(|k| {
                let s = signed[k] + children[k].iter().map(|&c| signed[c]).sum::<f64>();
                if depth[k].is_multiple_of(2) { s } else { -s }
            })
            .collect();
        Ok(Prepared {
            depth,
            children,
            region_area,
            edges,
        })
    }

    fn solid(&self, k: usize) -> bool {
        self.depth[k].is_multiple_of(2)
    }
    fn sigma(&self, k: usize) -> f64 {
        if self.solid(k) { 1.0 } else { -1.0 }
    }
    /// The regions an edge of contour `k` bounds: its own and its parent's.
    fn regions_of(&self, k: usize, parent: &[Option<usize>]) -> [Option<usize>; 2] {
        [Some(k), parent[k]]
    }
    /// The contours bounding the region of contour `k`.
    fn region_contours(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::once(k).chain(self.children[k].iter().copied())
    }
}

/// The 2DSS of two adjacent levels: mapping groups, Φ groups, filters §3.3.1 and §3.3.2.
///
/// `threshold` must be in (0, 0.5) (rules 2 and 3 compare against `threshold` and
/// `1 − threshold`). Errors name the level and contour of a bad forest or a degenerate contour.
pub fn mapping_groups(
    lower: LevelShape<'_>,
    upper: LevelShape<'_>,
    threshold: f64,
) -> Result<Similarity, SimilarityError> {
    if !(threshold > 0.0 && threshold < 0.5) {
        return Err(SimilarityError::Threshold(threshold));
    }
    let lo = Prepared::new(lower, LOWER)?;
    let up = Prepared::new(upper, UPPER)?;
    let nl = lower.contours.len();
    let nu = upper.contours.len();

    // Area of R_lower(k) ∩ R_upper(l) for every pair of regions whose boundaries meet in x.
    let overlaps = region_overlaps(&lo, lower.parent, &up, upper.parent);

    // Overlap graph between regions of the same kind; components by union-find over
    // 0..nl (lower) and nl..nl+nu (upper).
    let mut uf = UnionFind::new(nl + nu);
    for (&(k, l), &a) in &overlaps {
        if lo.solid(k) != up.solid(l) || a <= 0.0 {
            continue;
        }
        let smaller = lo.region_area[k].min(up.region_area[l]);
        if a >= threshold * smaller {
            uf.union(k, nl + l);
        }
    }
    let mut comp_of: std::collections::BTreeMap<usize, usize> = Default::default();
    let mut groups: Vec<MappingGroup> = Vec::new();
    for r in 0..nl + nu {
        let root = uf.find(r);
        let g = *comp_of.entry(root).or_insert_with(|| {
            groups.push(MappingGroup {
                kind: RegionKind::Solid,
                lower_regions: Vec::new(),
                upper_regions: Vec::new(),
                lower: Vec::new(),
                upper: Vec::new(),
                level: usize::MAX,
            });
            groups.len() - 1
        });
        let grp = &mut groups[g];
        if r < nl {
            grp.kind = kind_of(lo.solid(r));
            grp.lower_regions.push(r);
            grp.lower.extend(lo.region_contours(r));
        } else {
            let l = r - nl;
            grp.kind = kind_of(up.solid(l));
            grp.upper_regions.push(l);
            grp.upper.extend(up.region_contours(l));
        }
    }
    for g in &mut groups {
        g.lower.sort_unstable();
        g.lower.dedup();
        g.upper.sort_unstable();
        g.upper.dedup();
        g.level = group_level(g, &lo, &up);
    }

    let mut filtered = Vec::new();
    let mut phi_holes = Vec::new();

    // §3.3.1 rule 1: the parents of mapped inner walls must be mapped to each other, i.e. lie
    // in one solid group.
    let mut solid_group_of_lower = vec![usize::MAX; nl];
    let mut solid_group_of_upper = vec![usize::MAX; nu];
    for (gi, g) in groups.iter().enumerate() {
        if g.kind == RegionKind::Solid {
            for &k in &g.lower_regions {
                solid_group_of_lower[k] = gi;
            }
            for &l in &g.upper_regions {
                solid_group_of_upper[l] = gi;
            }
        }
    }
    let mut keep = vec![true; groups.len()];
    for (gi, g) in groups.iter().enumerate() {
        if g.kind != RegionKind::NonSolid {
            continue;
        }
        if g.phi().is_none() {
            let mut parents_groups = g
                .lower_regions
                .iter()
                .filter_map(|&k| lower.parent[k].map(|p| solid_group_of_lower[p]))
                .chain(
                    g.upper_regions
                        .iter()
                        .filter_map(|&l| upper.parent[l].map(|p| solid_group_of_upper[p])),
                );
            let first = parents_groups.next();
            if parents_groups.any(|x| Some(x) != first) {
                keep[gi] = false;
                filtered.push((g.clone(), FilterReason::ParentsNotMapped));
            }
            continue;
        }
        // Rules 2 and 3: a hole mapped to Φ, by its coverage by the opposite solid.
        let (side, regions, this, other_solid): (PhiSide, &[usize], &Prepared, bool) = match g.phi()
        {
            Some(PhiSide::Upper) => (PhiSide::Upper, &g.lower_regions, &lo, true),
            _ => (PhiSide::Lower, &g.upper_regions, &up, false),
        };
        let mut covered = 0.0;
        let mut area = 0.0;
        for &k in regions {
            let c: f64 = overlaps
                .iter()
                .filter(|((a, b), _)| {
                    if other_solid {
                        *a == k && up.solid(*b)
                    } else {
                        *b == k && lo.solid(*a)
                    }
                })
                .map(|(_, v)| *v)
                .sum();
            let ak = this.region_area[k];
            let cov = if ak > 0.0 {
                (c / ak).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let decision = if cov >= 1.0 - threshold {
                HoleDecision::Tiled
            } else if cov <= threshold {
                HoleDecision::Ignored
            } else {
                HoleDecision::PartiallyTiled
            };
            phi_holes.push(PhiHole {
                side,
                contour: k,
                coverage: cov,
                decision,
            });
            covered += c;
            area += ak;
        }
        let cov = if area > 0.0 { covered / area } else { 0.0 };
        if cov <= threshold {
            keep[gi] = false;
            filtered.push((g.clone(), FilterReason::Ignored));
        }
    }

    // §3.3.2: redundancy, in ascending level.
    let mut remaining: Vec<(MappingGroup, bool)> = groups
        .into_iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|(g, _)| (g, false))
        .collect();
    let mut used_lower = vec![false; nl];
    let mut used_upper = vec![false; nu];
    let mut kept = Vec::new();
    while !remaining.is_empty() {
        let pick = (0..remaining.len())
            .min_by_key(|&i| {
                let (g, trimmed) = &remaining[i];
                (g.level, g.kind != RegionKind::Solid, *trimmed, i)
            })
            .unwrap_or(0);
        let (g, _) = remaining.remove(pick);
        for &k in &g.lower {
            used_lower[k] = true;
        }
        for &l in &g.upper {
            used_upper[l] = true;
        }
        kept.push(g);
        let mut next = Vec::with_capacity(remaining.len());
        for (mut g, mut trimmed) in remaining {
            let before = g.lower.len() + g.upper.len();
            g.lower.retain(|&k| !used_lower[k]);
            g.upper.retain(|&l| !used_upper[l]);
            if g.lower.len() + g.upper.len() != before {
                trimmed = true;
            }
            if g.lower.is_empty() && g.upper.is_empty() {
                filtered.push((g, FilterReason::Redundant));
            } else {
                g.level = group_level(&g, &lo, &up);
                next.push((g, trimmed));
            }
        }
        remaining = next;
    }

    // Every contour must be in exactly one kept group.
    for (level, n, side) in [(LOWER, nl, true), (UPPER, nu, false)] {
        for k in 0..n {
            let count = kept
                .iter()
                .filter(|g| {
                    if side {
                        g.lower.binary_search(&k).is_ok()
                    } else {
                        g.upper.binary_search(&k).is_ok()
                    }
                })
                .count();
            if count != 1 {
                return Err(SimilarityError::Coverage {
                    level,
                    contour: k,
                    count,
                });
            }
        }
    }
    Ok(Similarity {
        groups: kept,
        filtered,
        phi_holes,
    })
}

fn kind_of(solid: bool) -> RegionKind {
    if solid {
        RegionKind::Solid
    } else {
        RegionKind::NonSolid
    }
}

fn group_level(g: &MappingGroup, lo: &Prepared, up: &Prepared) -> usize {
    g.lower
        .iter()
        .map(|&k| lo.depth[k])
        .chain(g.upper.iter().map(|&l| up.depth[l]))
        .min()
        .unwrap_or(usize::MAX)
}

struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
        }
    }
    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }
}

/// A non-vertical edge as an x-interval with the heights at its ends and its trapezoid sign
/// (+1 for an edge running towards −x, −1 towards +x: for a counter-clockwise polygon the
/// indicator of its interior at `(x, y)` is the sum of the signs of the edges above `(x, y)`).
#[derive(Clone, Copy)]
struct Span {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    sign: f64,
}

fn span(a: Point2, b: Point2, ox: f64, oy: f64) -> Option<Span> {
    let (ax, ay, bx, by) = (a.x - ox, a.y - oy, b.x - ox, b.y - oy);
    if ax < bx {
        Some(Span {
            x0: ax,
            x1: bx,
            y0: ay,
            y1: by,
            sign: -1.0,
        })
    } else if ax > bx {
        Some(Span {
            x0: bx,
            x1: ax,
            y0: by,
            y1: ay,
            sign: 1.0,
        })
    } else {
        None
    }
}

impl Span {
    #[inline]
    fn y_at(&self, x: f64) -> f64 {
        if x <= self.x0 {
            self.y0
        } else if x >= self.x1 {
            self.y1
        } else {
            self.y0 + (self.y1 - self.y0) * ((x - self.x0) / (self.x1 - self.x0))
        }
    }
}

/// ∫ min(e(x), f(x)) dx over the common x-range of two spans (0 if they do not overlap).
fn min_integral(e: &Span, f: &Span) -> f64 {
    let l = e.x0.max(f.x0);
    let r = e.x1.min(f.x1);
    if r <= l {
        return 0.0;
    }
    let w = r - l;
    let (el, er, fl, fr) = (e.y_at(l), e.y_at(r), f.y_at(l), f.y_at(r));
    let (dl, dr) = (el - fl, er - fr);
    let abs_int = if (dl >= 0.0) == (dr >= 0.0) || dl == 0.0 || dr == 0.0 {
        w * (dl + dr).abs() * 0.5
    } else {
        w * (dl * dl + dr * dr) / (2.0 * (dl.abs() + dr.abs()))
    };
    0.5 * (w * 0.5 * (el + er + fl + fr) - abs_int)
}

/// Sweeps the two span sets in x and calls `visit(i, j)` for every pair whose open x-ranges
/// overlap.
fn overlapping_pairs(a: &[Span], b: &[Span], mut visit: impl FnMut(usize, usize)) {
    // Events: (x, kind, set, index); at equal x ends (kind 0) come before starts (kind 1).
    let mut ev: Vec<(f64, u8, u8, usize)> = Vec::with_capacity(2 * (a.len() + b.len()));
    for (i, s) in a.iter().enumerate() {
        ev.push((s.x0, 1, 0, i));
        ev.push((s.x1, 0, 0, i));
    }
    for (j, s) in b.iter().enumerate() {
        ev.push((s.x0, 1, 1, j));
        ev.push((s.x1, 0, 1, j));
    }
    ev.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    let mut active: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
    let mut pos: [Vec<usize>; 2] = [vec![0; a.len()], vec![0; b.len()]];
    for (_, kind, set, i) in ev {
        let s = set as usize;
        if kind == 0 {
            let p = pos[s][i];
            let last = active[s].len() - 1;
            active[s].swap(p, last);
            let moved = active[s][p];
            pos[s][moved] = p;
            active[s].pop();
        } else {
            for &j in &active[1 - s] {
                if s == 0 { visit(i, j) } else { visit(j, i) }
            }
            pos[s][i] = active[s].len();
            active[s].push(i);
        }
    }
}

/// The origin used to keep the f64 magnitudes of the trapezoid integrals small.
fn common_origin<'e>(edges: impl Iterator<Item = &'e Point2>) -> (f64, f64) {
    let mut ox = f64::INFINITY;
    let mut oy = f64::INFINITY;
    for p in edges {
        ox = ox.min(p.x);
        oy = oy.min(p.y);
    }
    if ox.is_finite() { (ox, oy) } else { (0.0, 0.0) }
}

/// Area of the intersection of the projections of two oriented edge sets, in f64.
///
/// Each edge set stands for the function "winding number" of its closed oriented polygons
/// (counter-clockwise counts +1 inside); the result is the integral of the product of the two
/// functions. For a region given by its boundary with the material to the left (outer walls
/// counter-clockwise, holes clockwise) this is the area of the intersection of the regions.
/// Computed by the trapezoid decomposition under each edge, pairing only edges whose x-ranges
/// overlap.
pub fn overlap_area(a: &[(Point2, Point2)], b: &[(Point2, Point2)]) -> f64 {
    let (ox, oy) = common_origin(a.iter().chain(b.iter()).flat_map(|(p, q)| [p, q]));
    let sa: Vec<Span> = a.iter().filter_map(|&(p, q)| span(p, q, ox, oy)).collect();
    let sb: Vec<Span> = b.iter().filter_map(|&(p, q)| span(p, q, ox, oy)).collect();
    let mut total = 0.0;
    overlapping_pairs(&sa, &sb, |i, j| {
        total += sa[i].sign * sb[j].sign * min_integral(&sa[i], &sb[j]);
    });
    total
}

/// Area of `R_lower(k) ∩ R_upper(l)` for every pair of regions (named by their outer contours)
/// with boundary edges sharing an x-range; the decomposition is exact in exact arithmetic, and
/// edge pairs without a common x-range contribute nothing, so unlisted pairs do not overlap.
fn region_overlaps(
    lo: &Prepared,
    lo_parent: &[Option<usize>],
    up: &Prepared,
    up_parent: &[Option<usize>],
) -> std::collections::BTreeMap<(usize, usize), f64> {
    let (ox, oy) = common_origin(
        lo.edges
            .iter()
            .chain(up.edges.iter())
            .flat_map(|(p, q, _)| [p, q]),
    );
    let mut sa = Vec::with_capacity(lo.edges.len());
    let mut ka = Vec::with_capacity(lo.edges.len());
    for &(p, q, k) in &lo.edges {
        if let Some(s) = span(p, q, ox, oy) {
            sa.push(s);
            ka.push(k);
        }
    }
    let mut sb = Vec::with_capacity(up.edges.len());
    let mut kb = Vec::with_capacity(up.edges.len());
    for &(p, q, k) in &up.edges {
        if let Some(s) = span(p, q, ox, oy) {
            sb.push(s);
            kb.push(k);
        }
    }
    // Accumulate per contour pair first (one entry per pair of contours), then distribute to
    // the regions each contour bounds.
    let mut by_contours: std::collections::HashMap<(usize, usize), f64> = Default::default();
    overlapping_pairs(&sa, &sb, |i, j| {
        let v = sa[i].sign * sb[j].sign * min_integral(&sa[i], &sb[j]);
        *by_contours.entry((ka[i], kb[j])).or_insert(0.0) += v;
    });
    let mut out: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
    for ((k, l), v) in by_contours {
        for rk in lo.regions_of(k, lo_parent).into_iter().flatten() {
            for rl in up.regions_of(l, up_parent).into_iter().flatten() {
                *out.entry((rk, rl)).or_insert(0.0) += lo.sigma(rk) * up.sigma(rl) * v;
            }
        }
    }
    out
}

/// The `parent` array of a [`LevelShape`] from the contour module's nesting forest.
pub fn forest_parents(forest: &crate::contour::NestingForest) -> Vec<Option<usize>> {
    forest
        .nodes
        .iter()
        .map(|n| n.parent.map(|c| c.index()))
        .collect()
}

/// The 2DSS of slab `slab` of a prepared stack (levels `slab` and `slab + 1`, with their nesting
/// `forests`, one per level as `ContourStack::prepare` returns them).
pub fn of_slab(
    stack: &crate::contour::ContourStack,
    forests: &[crate::contour::NestingForest],
    slab: usize,
    threshold: f64,
) -> Result<Similarity, SimilarityError> {
    let shape = |l: usize| -> (Vec<Vec<Point2>>, Vec<Option<usize>>) {
        (
            stack.levels[l]
                .contours
                .iter()
                .map(|c| c.points.clone())
                .collect(),
            forests.get(l).map_or_else(Vec::new, forest_parents),
        )
    };
    let (lc, lp) = shape(slab);
    let (uc, up) = shape(slab + 1);
    mapping_groups(
        LevelShape {
            contours: &lc,
            parent: &lp,
        },
        LevelShape {
            contours: &uc,
            parent: &up,
        },
        threshold,
    )
}
