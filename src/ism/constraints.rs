//! Constraints of the ISM (thesis §9.1, Algorithm 13; SPEC.md §5.1; holes after §12.2).
//!
//! Every contour vertex becomes a *boundary* constraint (h = 0). Each vertex is also offset in
//! the contour's own plane along the in-plane normal, once towards the material (the *inner
//! margin*, h = +1) and once away from it (the *outer margin*, h = −1).
//!
//! # Orientation and nesting (§12.2)
//! Within each plane the contours are projected exactly on a coordinate plane (the coordinate
//! of the largest normal component is dropped — no rounding), their orientation is the exact
//! `orient2d` sign at the lexicographically smallest vertex, and the nesting depth of a contour
//! is the number of other contours of its plane that contain one of its vertices (exact
//! crossing-number point-in-polygon with `orient2d`). Even depth: outer wall, material inside;
//! odd depth: inner wall (hole), material outside. The margins follow the material, so for a
//! hole the "inner" margin (+1) lies outside the hole contour: a hollow object comes out hollow.
//! The input's own winding is not trusted (SPEC.md §1).
//!
//! # Offset rule (documented design choice; the thesis only says "a TINY distance")
//! The offset of vertex `i` is `d_i = min(α·ℓ_i, β·D)` where `ℓ_i` is the longer of its two
//! contour edges, `D` the diagonal of the contour's bounding box, `β = 0.1`
//! ([`ConstraintOptions::margin_size_fraction`]) and by default `α = ∞`
//! ([`ConstraintOptions::margin_edge_fraction`]): the margin is at a tenth of the contour's
//! size. Measured on cuts of the shared meshes, an offset tied to the sampling instead
//! (`α = 0.5`: half an edge, a *tiny* distance on densely sampled contours) leaves the r³
//! interpolant free to turn positive far from the contours: the sphere cut by 12 planes came
//! out closed on the box corners (Hausdorff distance 32 % of the diagonal against 0.5 % with
//! `β·D`). The direction is the bisector of the two edge normals in the plane. A margin point
//! is accepted only if it falls, by an exact point-in-polygon count over all contours of its
//! plane, on the side its value claims (material for +1, void for −1); otherwise the offset is
//! halved, at most 3 times, and a point that still fails, or whose offset would be below
//! `10⁻³·D` (near-coincident constraints with different values make (8.4) ill-conditioned),
//! is left out and *counted* ([`ConstraintSet::dropped_margins`]).
//!
//! # Far field (design choice)
//! The data say nothing about the space far from the contours, and the r³ interpolant of a
//! narrow band of constraints may change sign there (observed with the bunny's 12 cuts: the
//! surface reached the polygoniser box's corners, Hausdorff distance 43 % of the diagonal).
//! So h = −1 is also imposed at the 98 points of a 5 × 5 × 5 grid on the surface of the
//! contours' bounding box grown by 30 % of its largest side
//! ([`ConstraintOptions::far_field_fraction`]; 0 disables): outside the polygoniser's box
//! (10 %, §11.1). Measured: at 10 % (on the box) the far field cuts the ends of the
//! branching pipe, whose open ends reach the box, off as separate shells; at 30 % the pipe is
//! whole and the bunny's leak shrinks (43 % → 29 % of the diagonal; the rest is the smooth
//! interpolant bridging what the cuts do not show). They are counted in
//! [`ConstraintSet::far_field`] and have kind [`ConstraintKind::Outer`] and section `u32::MAX`.
//! Coplanar or single-valued data are refused before they are added.
//!
//! # Local spacing
//! Every constraint carries the *spacing* of its contour: the median of the contour's edge
//! lengths (the median, so that a tiny edge left by a cut passing near a mesh vertex does not
//! count as the sampling size), but at most the margin offset β·D (on a coarse contour, a
//! 4-vertex square, the median edge exceeds the offset and the minimum-spacing rule would
//! otherwise drop every margin). The two rules below are relative to it, never absolute.
//!
//! # Crowding filter (§9.1)
//! Where planes cross, hand-drawn contours put nearly coincident points of different planes.
//! The thesis replaces the points that fall in a box of 5 % of the bounding box by their
//! centroid. Rule here: two points of the same class (same h) and of *different* planes are
//! crowded if their Chebyshev (max-norm) distance is at most
//! `δ = min(γ·S, κ·min(spacing_a, spacing_b))`, `S` the largest side of the bounding box of
//! all contour vertices, `γ = 0.05` as in the thesis ([`ConstraintOptions::crowding_fraction`];
//! 0 disables) and `κ = 0.5` ([`ConstraintOptions::crowding_spacing_fraction`]). The κ term
//! is what keeps the filter from eating densely sampled contours (cuts of a mesh: with the
//! thesis's 5 % alone, whole arcs near a crossing collapse). Groups are formed greedily,
//! closest pairs first, by *complete linkage*: every two members of a group are crowded, and
//! a group holds at most one point per plane (so chains along one contour never collapse into
//! one point). Each group is replaced by its centroid (rounded once), counted in
//! [`ConstraintSet::crowding_points`] / [`ConstraintSet::crowding_groups`].
//!
//! # Minimum spacing (conditioning of (8.4))
//! Two constraints closer (Euclidean) than `σ = μ·min(spacing_a, spacing_b)`, `μ = 0.2`
//! ([`ConstraintOptions::min_spacing_fraction`]; 0 disables), make two nearly equal rows of
//! (8.4) — cuts of a mesh through or near a mesh vertex produce such pairs (the bunny). Same
//! value: merged into their centroid, by the same greedy complete linkage (every two members
//! within σ), counted in [`ConstraintSet::spacing_points`] / [`ConstraintSet::spacing_groups`].
//! Different values (a margin next to a contour vertex or a margin of the other side, at thin
//! parts): the margin point(s) are dropped and counted in [`ConstraintSet::spacing_dropped`];
//! a contour vertex is never dropped. Nothing is removed without being counted.
//!
//! Exact duplicates (same location) of one value are merged
//! ([`ConstraintSet::duplicate_points`]); the same location with two different values is an
//! error ([`IsmError::ConflictingConstraints`]).

use super::IsmError;
use crate::contour::{CrossSections, PlanarContour, Plane};
use crate::predicates::{Point2, Point3, Sign, lex_cmp2, orient2d};
use std::collections::HashMap;

/// Value at a contour vertex (thesis: BOUNDARY VALUE).
pub const BOUNDARY_VALUE: f64 = 0.0;
/// Value at the inner margin (INTERNAL VALUE).
pub const INTERNAL_VALUE: f64 = 1.0;
/// Value at the outer margin (EXTERNAL VALUE).
pub const EXTERNAL_VALUE: f64 = -1.0;

/// What a constraint stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ConstraintKind {
    /// A contour vertex, h = 0.
    Boundary,
    /// Inner margin, h = +1.
    Inner,
    /// Outer margin, h = −1.
    Outer,
}

impl ConstraintKind {
    pub fn value(self) -> f64 {
        match self {
            ConstraintKind::Boundary => BOUNDARY_VALUE,
            ConstraintKind::Inner => INTERNAL_VALUE,
            ConstraintKind::Outer => EXTERNAL_VALUE,
        }
    }
}

/// One constraint `(c_i, h_i)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constraint {
    pub location: Point3,
    pub value: f64,
    pub kind: ConstraintKind,
    /// Index of the section (plane) it came from (the first one for a merged group).
    pub section: u32,
    /// Local sampling size: the median edge length of the contour it came from (the smallest
    /// one for a merged group). The crowding and minimum-spacing rules are relative to it.
    pub spacing: f64,
}

/// Tunables of Algorithm 13 (see the module doc for their meaning).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintOptions {
    /// α of the offset rule.
    pub margin_edge_fraction: f64,
    /// β of the offset rule.
    pub margin_size_fraction: f64,
    /// γ of the crowding filter (0 disables it).
    pub crowding_fraction: f64,
    /// κ of the crowding filter: the crowding distance is at most κ times the local spacing.
    pub crowding_spacing_fraction: f64,
    /// μ of the minimum-spacing rule (0 disables it).
    pub min_spacing_fraction: f64,
    /// Growth of the far-field box (fraction of the largest side; 0: no far-field points).
    pub far_field_fraction: f64,
}

impl Default for ConstraintOptions {
    fn default() -> Self {
        ConstraintOptions {
            margin_edge_fraction: f64::INFINITY,
            margin_size_fraction: 0.1,
            crowding_fraction: 0.05,
            crowding_spacing_fraction: 0.5,
            min_spacing_fraction: 0.2,
            far_field_fraction: 0.3,
        }
    }
}

/// The constraints of a set of cross-sections, with what the filter did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConstraintSet {
    pub constraints: Vec<Constraint>,
    /// Contour vertices in the input.
    pub input_vertices: usize,
    /// Margin points that could not be placed on their side (see the module doc).
    pub dropped_margins: usize,
    /// All points removed by merging: `duplicate_points + crowding_points + spacing_points`.
    pub merged_points: usize,
    /// All groups replaced by a centroid: `crowding_groups + spacing_groups`.
    pub merged_groups: usize,
    /// Exact duplicates (same location, same value) merged into one.
    pub duplicate_points: usize,
    /// Points removed by the crowding filter (§9.1) ...
    pub crowding_points: usize,
    /// ... in this many groups, each replaced by its centroid.
    pub crowding_groups: usize,
    /// Points removed by the minimum-spacing rule (same value, near-coincident) ...
    pub spacing_points: usize,
    /// ... in this many groups, each replaced by its centroid.
    pub spacing_groups: usize,
    /// Margin points dropped by the minimum-spacing rule (near a constraint of another value).
    pub spacing_dropped: usize,
    /// Far-field constraints added (h = −1 around the data; see the module doc).
    pub far_field: usize,
    /// Nesting depth of each contour, per section, in input order.
    pub depths: Vec<Vec<u32>>,
}

impl ConstraintSet {
    /// Axis-aligned bounding box of the boundary constraints (the contours).
    pub fn boundary_bbox(&self) -> Option<(Point3, Point3)> {
        bbox(
            self.constraints
                .iter()
                .filter(|c| c.kind == ConstraintKind::Boundary)
                .map(|c| c.location),
        )
    }
}

pub(crate) fn bbox(points: impl Iterator<Item = Point3>) -> Option<(Point3, Point3)> {
    let mut it = points.peekable();
    let first = *it.peek()?;
    let (mut lo, mut hi) = (first, first);
    for p in it {
        lo = Point3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z));
        hi = Point3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z));
    }
    Some((lo, hi))
}

/// Exact projection of a plane's points on a coordinate plane: `axis` is dropped; `flip` says
/// whether counter-clockwise in the projection is clockwise seen from the plane normal's tip.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Projection {
    axis: usize,
    flip: bool,
}

impl Projection {
    pub(crate) fn of(normal: Point3) -> Option<Projection> {
        let a = [normal.x.abs(), normal.y.abs(), normal.z.abs()];
        if !(a[0].is_finite() && a[1].is_finite() && a[2].is_finite()) {
            return None;
        }
        let axis = if a[0] >= a[1] && a[0] >= a[2] {
            0
        } else if a[1] >= a[2] {
            1
        } else {
            2
        };
        let c = [normal.x, normal.y, normal.z][axis];
        if c == 0.0 {
            return None;
        }
        // Dropping x keeps (y, z), dropping y keeps (z, x), dropping z keeps (x, y): each is a
        // cyclic (right-handed) order, so the projection is counter-clockwise seen from +axis.
        Some(Projection {
            axis,
            flip: c < 0.0,
        })
    }
    pub(crate) fn apply(self, p: Point3) -> Point2 {
        match self.axis {
            0 => Point2::new(p.y, p.z),
            1 => Point2::new(p.z, p.x),
            _ => Point2::new(p.x, p.y),
        }
    }
    /// Orientation seen from the normal's tip.
    pub(crate) fn orient(self, a: Point2, b: Point2, c: Point2) -> Sign {
        let s = orient2d(a, b, c);
        if self.flip { s.reversed() } else { s }
    }
}

/// Orientation of a simple polygon (seen from the normal): the exact turn at its
/// lexicographically smallest vertex, which is convex.
pub(crate) fn polygon_orientation(proj: Projection, pts: &[Point2]) -> Sign {
    let n = pts.len();
    if n < 3 {
        return Sign::Zero;
    }
    let mut m = 0;
    for i in 1..n {
        if lex_cmp2(pts[i], pts[m]) == std::cmp::Ordering::Less {
            m = i;
        }
    }
    proj.orient(pts[(m + n - 1) % n], pts[m], pts[(m + 1) % n])
}

/// Exact crossing-number test: `Some(true)` strictly inside, `Some(false)` strictly outside,
/// `None` on the boundary.
pub(crate) fn point_in_polygon(q: Point2, pts: &[Point2]) -> Option<bool> {
    let n = pts.len();
    let mut inside = false;
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        if crate::predicates::on_segment(a, b, q) {
            return None;
        }
        // Half-open rule on y: the edge counts if it straddles the horizontal line through q.
        if (a.y > q.y) != (b.y > q.y) {
            let s = orient2d(a, b, q);
            // q is left of an upward edge => the ray to +x crosses it.
            if (b.y > a.y && s == Sign::Positive) || (b.y < a.y && s == Sign::Negative) {
                inside = !inside;
            }
        }
    }
    Some(inside)
}

fn sub(a: Point3, b: Point3) -> [f64; 3] {
    [a.x - b.x, a.y - b.y, a.z - b.z]
}
fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let l = norm(v);
    (l > 0.0 && l.is_finite()).then(|| [v[0] / l, v[1] / l, v[2] / l])
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Builds the constraints of Algorithm 13 for all contours of `sections`.
pub fn build_constraints(
    sections: &CrossSections,
    opts: &ConstraintOptions,
) -> Result<ConstraintSet, IsmError> {
    let mut out = ConstraintSet::default();
    let mut raw: Vec<Constraint> = Vec::new();
    for (si, section) in sections.sections.iter().enumerate() {
        let depths = section_constraints(
            si,
            section.plane,
            &section.contours,
            opts,
            &mut raw,
            &mut out,
        )?;
        out.depths.push(depths);
    }
    if out.input_vertices == 0 {
        return Err(IsmError::NoContours);
    }
    out.constraints = filter(raw, opts, &mut out)?;
    // Refuse coplanar or single-valued data before the far field would hide it.
    super::solve::check_solvable(&out.constraints)?;
    add_far_field(&mut out, opts.far_field_fraction);
    Ok(out)
}

/// Points per side of the far-field grid.
pub const FAR_FIELD_PER_SIDE: usize = 5;

/// Far-field constraints: h = −1 at the 98 points of the 5 × 5 × 5 grid that lie on the
/// surface of the contours' bounding box grown by `fraction` of its largest side;
/// `fraction` ≤ 0 adds none.
fn add_far_field(out: &mut ConstraintSet, fraction: f64) {
    if !(fraction > 0.0) {
        return;
    }
    let Some((lo, hi)) = out.boundary_bbox() else {
        return;
    };
    let side = (hi.x - lo.x).max(hi.y - lo.y).max(hi.z - lo.z);
    let g = fraction * side;
    let (lo, hi) = (
        [lo.x - g, lo.y - g, lo.z - g],
        [hi.x + g, hi.y + g, hi.z + g],
    );
    let spacing = out
        .constraints
        .iter()
        .map(|c| c.spacing)
        .fold(f64::INFINITY, f64::min);
    let per = FAR_FIELD_PER_SIDE;
    let last = per - 1;
    for i in 0..per {
        for j in 0..per {
            for k in 0..per {
                if i != 0 && i != last && j != 0 && j != last && k != 0 && k != last {
                    continue;
                }
                let at = |t: usize, a: usize| lo[a] + (hi[a] - lo[a]) * t as f64 / last as f64;
                out.constraints.push(Constraint {
                    location: Point3::new(at(i, 0), at(j, 1), at(k, 2)),
                    value: EXTERNAL_VALUE,
                    kind: ConstraintKind::Outer,
                    section: u32::MAX,
                    spacing,
                });
                out.far_field += 1;
            }
        }
    }
}

fn section_constraints(
    si: usize,
    plane: Plane,
    contours: &[PlanarContour],
    opts: &ConstraintOptions,
    raw: &mut Vec<Constraint>,
    out: &mut ConstraintSet,
) -> Result<Vec<u32>, IsmError> {
    let proj = Projection::of(plane.normal).ok_or(IsmError::BadPlane { section: si })?;
    let nhat = unit([plane.normal.x, plane.normal.y, plane.normal.z])
        .ok_or(IsmError::BadPlane { section: si })?;
    let flat: Vec<Vec<Point2>> = contours
        .iter()
        .map(|c| c.points.iter().map(|&p| proj.apply(p)).collect())
        .collect();
    let mut depths = Vec::with_capacity(contours.len());
    for (ci, c) in contours.iter().enumerate() {
        if c.points.len() < 3 {
            return Err(IsmError::BadContour {
                section: si,
                contour: ci,
                defect: format!("{} vertices (at least 3 needed)", c.points.len()),
            });
        }
        for p in &c.points {
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return Err(IsmError::BadContour {
                    section: si,
                    contour: ci,
                    defect: "non-finite coordinate".into(),
                });
            }
        }
        let mut depth = 0u32;
        for (cj, other) in flat.iter().enumerate() {
            if cj == ci {
                continue;
            }
            // Contours of a plane do not cross (validated upstream): the first vertex not on
            // `other` decides.
            if let Some(inside) = flat[ci].iter().find_map(|&q| point_in_polygon(q, other)) {
                depth += inside as u32;
            }
        }
        depths.push(depth);
    }
    for (ci, c) in contours.iter().enumerate() {
        let orient = polygon_orientation(proj, &flat[ci]);
        if orient == Sign::Zero {
            return Err(IsmError::BadContour {
                section: si,
                contour: ci,
                defect: "zero area (degenerate orientation)".into(),
            });
        }
        // Material to the left: counter-clockwise for outer walls, clockwise for holes.
        let want_ccw = depths[ci] % 2 == 0;
        let mut pts: Vec<Point3> = c.points.clone();
        if (orient == Sign::Positive) != want_ccw {
            pts.reverse();
        }
        let n = pts.len();
        out.input_vertices += n;
        let (lo, hi) = bbox(pts.iter().copied()).unwrap_or_default();
        let diag = norm(sub(hi, lo));
        let mut edges: Vec<f64> = (0..n)
            .map(|i| norm(sub(pts[(i + 1) % n], pts[i])))
            .collect();
        edges.sort_by(f64::total_cmp);
        // Never above the margin offset: on a coarse contour (a 4-vertex square) the median
        // edge exceeds the offset, and the minimum-spacing rule would drop every margin.
        let spacing = edges[n / 2].min(opts.margin_size_fraction * diag);
        for i in 0..n {
            let prev = pts[(i + n - 1) % n];
            let p = pts[i];
            let next = pts[(i + 1) % n];
            raw.push(Constraint {
                location: p,
                value: BOUNDARY_VALUE,
                kind: ConstraintKind::Boundary,
                section: si as u32,
                spacing,
            });
            let e0 = sub(p, prev);
            let e1 = sub(next, p);
            let (Some(t0), Some(t1)) = (unit(e0), unit(e1)) else {
                return Err(IsmError::BadContour {
                    section: si,
                    contour: ci,
                    defect: format!("repeated vertex {i}"),
                });
            };
            let ell = norm(e0).max(norm(e1));
            let d0 = (opts.margin_edge_fraction * ell).min(opts.margin_size_fraction * diag);
            // Left normal of each edge in the plane: n̂ × t points into the material.
            let l0 = cross(nhat, t0);
            let l1 = cross(nhat, t1);
            let dir = unit([l0[0] + l1[0], l0[1] + l1[1], l0[2] + l1[2]]).unwrap_or(l1);
            for (kind, sgn) in [(ConstraintKind::Inner, 1.0), (ConstraintKind::Outer, -1.0)] {
                let mut d = d0;
                let mut placed = false;
                // A margin much closer to its vertex than the contour's size makes (8.4)
                // ill-conditioned: below 1e-3·D it is not placed (and counted).
                let tries = if d0 >= 1e-3 * diag { 4 } else { 0 };
                for _ in 0..tries {
                    let q = Point3::new(
                        p.x + sgn * d * dir[0],
                        p.y + sgn * d * dir[1],
                        p.z + sgn * d * dir[2],
                    );
                    if in_material(proj.apply(q), &flat) == Some(kind == ConstraintKind::Inner) {
                        raw.push(Constraint {
                            location: q,
                            value: kind.value(),
                            kind,
                            section: si as u32,
                            spacing,
                        });
                        placed = true;
                        break;
                    }
                    d *= 0.5;
                }
                if !placed {
                    out.dropped_margins += 1;
                }
            }
        }
    }
    Ok(depths)
}

/// Exact: inside an odd number of the plane's contours (`None` on a contour).
fn in_material(q: Point2, flat: &[Vec<Point2>]) -> Option<bool> {
    let mut count = 0usize;
    for c in flat {
        count += point_in_polygon(q, c)? as usize;
    }
    Some(count % 2 == 1)
}

fn key(p: Point3) -> (u64, u64, u64) {
    // +0.0 and −0.0 are the same location.
    let f = |v: f64| if v == 0.0 { 0u64 } else { v.to_bits() };
    (f(p.x), f(p.y), f(p.z))
}

/// Merges exact duplicates (same location, same value); the same location with two values is
/// an error. Returns the kept constraints and how many were merged.
fn dedup(cs: Vec<Constraint>) -> Result<(Vec<Constraint>, usize), IsmError> {
    let mut seen: HashMap<(u64, u64, u64), usize> = HashMap::new();
    let mut uniq: Vec<Constraint> = Vec::with_capacity(cs.len());
    let mut merged = 0;
    for c in cs {
        match seen.get(&key(c.location)) {
            Some(&j) => {
                if uniq[j].value != c.value {
                    return Err(IsmError::ConflictingConstraints {
                        location: c.location,
                        values: (uniq[j].value, c.value),
                    });
                }
                uniq[j].spacing = uniq[j].spacing.min(c.spacing);
                merged += 1;
            }
            None => {
                seen.insert(key(c.location), uniq.len());
                uniq.push(c);
            }
        }
    }
    Ok((uniq, merged))
}

/// Pairs `(distance, i, j)`, `i < j`, with `distance ≤ radius(i, j)`, where `reach` bounds
/// every radius; `chebyshev` picks the distance (max norm, else Euclidean). Sorted by
/// distance, then indices (deterministic).
fn close_pairs(
    cs: &[Constraint],
    reach: f64,
    chebyshev: bool,
    radius: impl Fn(&Constraint, &Constraint) -> f64,
) -> Vec<(f64, usize, usize)> {
    let mut pairs = Vec::new();
    if !(reach > 0.0 && reach.is_finite()) || cs.is_empty() {
        return pairs;
    }
    let Some((lo, _)) = bbox(cs.iter().map(|c| c.location)) else {
        return pairs;
    };
    let cell = |p: Point3| {
        (
            ((p.x - lo.x) / reach).floor() as i64,
            ((p.y - lo.y) / reach).floor() as i64,
            ((p.z - lo.z) / reach).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (i, c) in cs.iter().enumerate() {
        grid.entry(cell(c.location)).or_default().push(i);
    }
    for (i, c) in cs.iter().enumerate() {
        let (cx, cy, cz) = cell(c.location);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(list) = grid.get(&(cx + dx, cy + dy, cz + dz)) else {
                        continue;
                    };
                    for &j in list {
                        if j <= i {
                            continue;
                        }
                        let d = sub(cs[j].location, c.location);
                        let dist = if chebyshev {
                            d[0].abs().max(d[1].abs()).max(d[2].abs())
                        } else {
                            norm(d)
                        };
                        if dist <= radius(c, &cs[j]) {
                            pairs.push((dist, i, j));
                        }
                    }
                }
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    pairs
}

/// Greedy complete-linkage grouping: the pairs are taken closest first, and a pair joins
/// (or creates, or unites) groups only if every two members of the result satisfy `fits`.
/// Returns the groups of at least two members.
fn greedy_groups(
    n: usize,
    pairs: &[(f64, usize, usize)],
    fits: impl Fn(usize, usize) -> bool,
) -> Vec<Vec<usize>> {
    let mut group_of: Vec<Option<usize>> = vec![None; n];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for &(_, i, j) in pairs {
        match (group_of[i], group_of[j]) {
            (None, None) => {
                group_of[i] = Some(groups.len());
                group_of[j] = Some(groups.len());
                groups.push(vec![i, j]);
            }
            (Some(g), None) | (None, Some(g)) => {
                let k = if group_of[i].is_none() { i } else { j };
                if groups[g].iter().all(|&m| fits(m, k)) {
                    group_of[k] = Some(g);
                    groups[g].push(k);
                }
            }
            (Some(g), Some(h))
                if g != h
                    && groups[g]
                        .iter()
                        .all(|&a| groups[h].iter().all(|&b| fits(a, b))) =>
            {
                let moved = std::mem::take(&mut groups[h]);
                for &m in &moved {
                    group_of[m] = Some(g);
                }
                groups[g].extend(moved);
            }
            _ => {}
        }
    }
    groups.retain(|g| g.len() >= 2);
    groups
}

/// Replaces each group by its centroid (rounded once; kind, value and section of its first
/// member, the smallest spacing). Returns the new list and how many points were removed.
fn replace_groups(cs: Vec<Constraint>, groups: &[Vec<usize>]) -> (Vec<Constraint>, usize) {
    let mut rep: Vec<Option<Constraint>> = cs.iter().copied().map(Some).collect();
    let mut removed = 0;
    for g in groups {
        let mut g = g.clone();
        g.sort_unstable();
        let k = g.len() as f64;
        let (mut sx, mut sy, mut sz) = (0.0, 0.0, 0.0);
        let mut spacing = f64::INFINITY;
        for &j in &g {
            sx += cs[j].location.x;
            sy += cs[j].location.y;
            sz += cs[j].location.z;
            spacing = spacing.min(cs[j].spacing);
        }
        for &j in &g[1..] {
            rep[j] = None;
        }
        rep[g[0]] = Some(Constraint {
            location: Point3::new(sx / k, sy / k, sz / k),
            spacing,
            ..cs[g[0]]
        });
        removed += g.len() - 1;
    }
    (rep.into_iter().flatten().collect(), removed)
}

fn filter(
    raw: Vec<Constraint>,
    opts: &ConstraintOptions,
    out: &mut ConstraintSet,
) -> Result<Vec<Constraint>, IsmError> {
    let (mut cs, dups) = dedup(raw)?;
    out.duplicate_points += dups;
    let max_spacing = cs.iter().map(|c| c.spacing).fold(0.0, f64::max);

    // Crowding filter (§9.1): same class, different planes, pairwise within δ (max norm), at
    // most one point per plane in a group.
    if let Some((lo, hi)) = bbox(
        cs.iter()
            .filter(|c| c.kind == ConstraintKind::Boundary)
            .map(|c| c.location),
    ) {
        let side = (hi.x - lo.x).max(hi.y - lo.y).max(hi.z - lo.z);
        let cap = opts.crowding_fraction * side;
        let kappa = opts.crowding_spacing_fraction;
        let delta = |a: &Constraint, b: &Constraint| {
            if a.kind != b.kind || a.section == b.section {
                return -1.0;
            }
            cap.min(kappa * a.spacing.min(b.spacing))
        };
        let pairs = close_pairs(&cs, cap.min(kappa * max_spacing), true, delta);
        let groups = greedy_groups(cs.len(), &pairs, |a, b| {
            let (a, b) = (&cs[a], &cs[b]);
            let d = sub(a.location, b.location);
            d[0].abs().max(d[1].abs()).max(d[2].abs()) <= delta(a, b)
        });
        let (next, removed) = replace_groups(cs, &groups);
        out.crowding_points += removed;
        out.crowding_groups += groups.len();
        cs = next;
    }

    // Minimum spacing (conditioning of (8.4)): constraints closer than σ = μ·min(spacing)
    // (Euclidean). Same value: merged, pairwise within σ. Different values: margins dropped.
    let mu = opts.min_spacing_fraction;
    if mu > 0.0 {
        let sigma = |a: &Constraint, b: &Constraint| mu * a.spacing.min(b.spacing);
        let same = close_pairs(&cs, mu * max_spacing, false, |a, b| {
            if a.value == b.value {
                sigma(a, b)
            } else {
                -1.0
            }
        });
        let groups = greedy_groups(cs.len(), &same, |a, b| {
            let (a, b) = (&cs[a], &cs[b]);
            a.value == b.value && norm(sub(a.location, b.location)) <= sigma(a, b)
        });
        let (next, removed) = replace_groups(cs, &groups);
        out.spacing_points += removed;
        out.spacing_groups += groups.len();
        cs = next;
        let other = close_pairs(&cs, mu * max_spacing, false, |a, b| {
            if a.value != b.value {
                sigma(a, b)
            } else {
                -1.0
            }
        });
        let mut drop = vec![false; cs.len()];
        for &(_, i, j) in &other {
            for k in [i, j] {
                if cs[k].kind != ConstraintKind::Boundary {
                    drop[k] = true;
                }
            }
        }
        out.spacing_dropped += drop.iter().filter(|&&d| d).count();
        cs = cs
            .into_iter()
            .zip(drop)
            .filter_map(|(c, d)| (!d).then_some(c))
            .collect();
    }

    // A centroid may land exactly on another constraint.
    let (cs, dups) = dedup(cs)?;
    out.duplicate_points += dups;
    out.merged_points = out.duplicate_points + out.crowding_points + out.spacing_points;
    out.merged_groups = out.crowding_groups + out.spacing_groups;
    Ok(cs)
}
