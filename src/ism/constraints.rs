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
//! contour edges (a local sampling size; the longer one, so that a tiny edge left by a cut
//! through a mesh vertex does not put margins next to the vertex), `D` the diagonal of the contour's bounding box,
//! `α = 0.5` ([`ConstraintOptions::margin_edge_fraction`]) and `β = 0.1`
//! ([`ConstraintOptions::margin_size_fraction`]). The direction is the bisector of the two edge
//! normals in the plane. A margin point is accepted only if it falls, by an exact
//! point-in-polygon count over all contours of its plane, on the side its value claims
//! (material for +1, void for −1); otherwise the offset is halved, at most 3 times, and a point
//! that still fails, or whose offset would be below `10⁻³·D` (near-coincident constraints with
//! different values make (8.4) ill-conditioned), is left out and *counted*
//! ([`ConstraintSet::dropped_margins`]).
//!
//! # Crowding filter (§9.1)
//! Where planes cross, hand-drawn contours put nearly coincident points of different planes.
//! Rule: inside one class (same h), two points of *different* planes whose Chebyshev distance
//! is at most `δ = γ·S` (`S` the largest side of the bounding box of all contour vertices,
//! `γ = 0.05` as in the thesis, [`ConstraintOptions::crowding_fraction`]; 0 disables) are
//! linked; each connected group of linked points is replaced by its centroid (rounded once).
//! Exact duplicates (same location) of one class are merged; the same location with two
//! different values is an error ([`IsmError::ConflictingConstraints`]).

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
}

/// Tunables of Algorithm 13 (see the module doc for their meaning).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintOptions {
    pub margin_edge_fraction: f64,
    pub margin_size_fraction: f64,
    pub crowding_fraction: f64,
}

impl Default for ConstraintOptions {
    fn default() -> Self {
        ConstraintOptions {
            margin_edge_fraction: 0.5,
            margin_size_fraction: 0.1,
            crowding_fraction: 0.05,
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
    /// Points removed by the crowding filter (replaced by centroids) or exact-duplicate merge.
    pub merged_points: usize,
    /// Groups replaced by a centroid.
    pub merged_groups: usize,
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
    out.constraints = filter(raw, opts.crowding_fraction, &mut out)?;
    Ok(out)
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
        for i in 0..n {
            let prev = pts[(i + n - 1) % n];
            let p = pts[i];
            let next = pts[(i + 1) % n];
            raw.push(Constraint {
                location: p,
                value: BOUNDARY_VALUE,
                kind: ConstraintKind::Boundary,
                section: si as u32,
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

struct Dsu(Vec<usize>);
impl Dsu {
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }
    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b)] = a.min(b);
        }
    }
}

fn key(p: Point3) -> (u64, u64, u64) {
    // +0.0 and −0.0 are the same location.
    let f = |v: f64| if v == 0.0 { 0u64 } else { v.to_bits() };
    (f(p.x), f(p.y), f(p.z))
}

fn filter(
    raw: Vec<Constraint>,
    crowding: f64,
    out: &mut ConstraintSet,
) -> Result<Vec<Constraint>, IsmError> {
    // Exact duplicates first: same location, same value → one; different values → error.
    let mut seen: HashMap<(u64, u64, u64), usize> = HashMap::new();
    let mut uniq: Vec<Constraint> = Vec::with_capacity(raw.len());
    for c in raw {
        match seen.get(&key(c.location)) {
            Some(&j) => {
                if uniq[j].value != c.value {
                    return Err(IsmError::ConflictingConstraints {
                        location: c.location,
                        values: (uniq[j].value, c.value),
                    });
                }
                out.merged_points += 1;
            }
            None => {
                seen.insert(key(c.location), uniq.len());
                uniq.push(c);
            }
        }
    }
    let Some((lo, hi)) = bbox(
        uniq.iter()
            .filter(|c| c.kind == ConstraintKind::Boundary)
            .map(|c| c.location),
    ) else {
        return Ok(uniq);
    };
    let side = (hi.x - lo.x).max(hi.y - lo.y).max(hi.z - lo.z);
    let delta = crowding * side;
    if !(delta > 0.0) {
        return Ok(uniq);
    }
    let cell = |p: Point3| {
        (
            ((p.x - lo.x) / delta).floor() as i64,
            ((p.y - lo.y) / delta).floor() as i64,
            ((p.z - lo.z) / delta).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (i, c) in uniq.iter().enumerate() {
        grid.entry(cell(c.location)).or_default().push(i);
    }
    let mut dsu = Dsu((0..uniq.len()).collect());
    for (i, c) in uniq.iter().enumerate() {
        let (cx, cy, cz) = cell(c.location);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(list) = grid.get(&(cx + dx, cy + dy, cz + dz)) else {
                        continue;
                    };
                    for &j in list {
                        let d = &uniq[j];
                        if j > i
                            && d.kind == c.kind
                            && d.section != c.section
                            && (d.location.x - c.location.x).abs() <= delta
                            && (d.location.y - c.location.y).abs() <= delta
                            && (d.location.z - c.location.z).abs() <= delta
                        {
                            dsu.union(i, j);
                        }
                    }
                }
            }
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for i in 0..uniq.len() {
        let r = dsu.find(i);
        groups.entry(r).or_default().push(i);
    }
    let mut result = Vec::with_capacity(uniq.len());
    for i in 0..uniq.len() {
        let Some(g) = groups.get(&i) else { continue };
        if g.len() == 1 {
            result.push(uniq[i]);
            continue;
        }
        let k = g.len() as f64;
        let (mut sx, mut sy, mut sz) = (0.0, 0.0, 0.0);
        for &j in g {
            sx += uniq[j].location.x;
            sy += uniq[j].location.y;
            sz += uniq[j].location.z;
        }
        result.push(Constraint {
            location: Point3::new(sx / k, sy / k, sz / k),
            ..uniq[i]
        });
        out.merged_points += g.len() - 1;
        out.merged_groups += 1;
    }
    // A centroid may land exactly on another constraint.
    let mut seen: HashMap<(u64, u64, u64), f64> = HashMap::new();
    let mut fin = Vec::with_capacity(result.len());
    for c in result {
        match seen.get(&key(c.location)) {
            Some(&v) if v != c.value => {
                return Err(IsmError::ConflictingConstraints {
                    location: c.location,
                    values: (v, c.value),
                });
            }
            Some(_) => out.merged_points += 1,
            None => {
                seen.insert(key(c.location), c.value);
                fin.push(c);
            }
        }
    }
    Ok(fin)
}
