//! Contours on arbitrary planes (the ISM's input, thesis §2.1): their 3D checks, their exact
//! 2D view, and the conversions [`CrossSections`] ↔ [`ContourStack`].
//!
//! # Exact 2D view of a section
//! The 2D checks (simplicity, contours meeting, nesting, orientation) of a section are made on
//! the projection that drops the coordinate of the largest normal component ([`SectionFrame`]):
//! dropping a coordinate is exact, and for a planar polygon it is an affine bijection of its
//! plane onto a coordinate plane, so simplicity, disjointness and nesting are preserved. The
//! kept coordinates are taken cyclically, (y, z) when x is dropped, (z, x) for y, (x, y) for z,
//! so a counter-clockwise polygon seen from the +axis side stays counter-clockwise.
//!
//! # Planarity
//! Each contour is checked for exact coplanarity by [`orient3d`] against a reference triangle
//! of three of its vertices chosen far apart (the farthest vertex from vertex 0, then the one
//! farthest from that line — chosen in f64, decided exactly), and each contour of a section
//! against the reference triangle of the section's first contour ("off its level's plane"). On
//! an axis-aligned plane (two zero normal components) the test is instead an exact comparison of
//! the constant coordinate with the plane origin's, and it always applies.
//!
//! On an oblique plane, vertices printed in decimal are almost never exactly coplanar in f64
//! (the `.contour` files carry 4–6 significant digits), so the default [`Planarity::Report`]
//! accepts such contours and reports each one ([`Repair::NotExactlyPlanar`], with the largest
//! f64 distance), while [`Planarity::Exact`] refuses them ([`ContourDefect::NonPlanar`],
//! [`ContourDefect::OffPlane`]). Either way every topological decision is made on the exact 2D
//! view, never with a tolerance.

use super::validate::{
    ContourDefect, ContourError, Repair, ValidationOptions, ValidationReport, check_level_edges,
    check_value, distinct_up_to_3, report_removals, split_keyholes_in,
};
use super::{
    Contour, ContourStack, CrossSections, Level, NestingForest, PlanarContour, Plane, Section,
    SourceRef, contour_orientation,
};
use crate::predicates::{Point2, Point3, Sign, orient2d, orient3d};

/// How contours on oblique planes that are not exactly coplanar are treated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Planarity {
    /// Accept them and report each ([`Repair::NotExactlyPlanar`]).
    #[default]
    Report,
    /// Refuse them ([`ContourDefect::NonPlanar`] / [`ContourDefect::OffPlane`]).
    Exact,
}

/// The exact 2D view of a plane: which coordinate is dropped, and whether the normal's
/// component along it is positive (the projection then preserves orientation seen from the
/// normal's side).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SectionFrame {
    /// 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    pub positive: bool,
}

impl SectionFrame {
    /// The frame of a normal: the axis of its largest |component| (ties: z, then y, then x);
    /// `None` for a zero or non-finite normal.
    pub fn of(normal: Point3) -> Option<Self> {
        let c = [normal.x, normal.y, normal.z];
        if c.iter().any(|v| !v.is_finite()) || c.iter().all(|&v| v == 0.0) {
            return None;
        }
        let mut axis = 2;
        for k in [1, 0] {
            if c[k].abs() > c[axis].abs() {
                axis = k;
            }
        }
        Some(SectionFrame {
            axis,
            positive: c[axis] > 0.0,
        })
    }
    /// The exact projection (a coordinate dropped, the others in cyclic order).
    #[inline]
    pub fn project(&self, p: Point3) -> Point2 {
        match self.axis {
            0 => Point2::new(p.y, p.z),
            1 => Point2::new(p.z, p.x),
            _ => Point2::new(p.x, p.y),
        }
    }
    /// Orientation seen from the normal's side of a projected polygon's 2D orientation.
    pub fn seen_from_normal(&self, s: Sign) -> Sign {
        if self.positive { s } else { s.reversed() }
    }
}

fn coord(p: Point3, k: usize) -> f64 {
    match k {
        0 => p.x,
        1 => p.y,
        _ => p.z,
    }
}

fn sub(a: Point3, b: Point3) -> [f64; 3] {
    [a.x - b.x, a.y - b.y, a.z - b.z]
}
fn cross(u: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}
fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}
fn norm(u: [f64; 3]) -> f64 {
    dot(u, u).sqrt()
}

/// Whether three points are exactly collinear in space (all three coordinate projections are).
fn collinear3(a: Point3, b: Point3, c: Point3) -> bool {
    let p = |q: Point3, k: usize| match k {
        0 => Point2::new(q.y, q.z),
        1 => Point2::new(q.z, q.x),
        _ => Point2::new(q.x, q.y),
    };
    (0..3).all(|k| orient2d(p(a, k), p(b, k), p(c, k)) == Sign::Zero)
}

/// A reference triangle of a contour: three vertices, far apart (chosen in f64), exactly not
/// collinear; `None` when all vertices are collinear. Precondition: ≥ 2 distinct points.
pub(crate) fn reference_triangle(points: &[Point3]) -> Option<[Point3; 3]> {
    let a = *points.first()?;
    let b = *points
        .iter()
        .max_by(|p, q| norm(sub(**p, a)).total_cmp(&norm(sub(**q, a))))?;
    if b == a {
        return None;
    }
    let ab = sub(b, a);
    let c = *points
        .iter()
        .max_by(|p, q| norm(cross(ab, sub(**p, a))).total_cmp(&norm(cross(ab, sub(**q, a)))))?;
    if !collinear3(a, b, c) {
        return Some([a, b, c]);
    }
    // The f64 choice was fooled (nearly collinear data): any exactly non-collinear vertex.
    points
        .iter()
        .find(|&&p| !collinear3(a, b, p))
        .map(|&c| [a, b, c])
}

/// Whether `p` lies exactly on the plane through `o` with normal `n`: the exact sign of
/// `p·n − o·n`, each product summed exactly (the normal's components were checked to be in
/// the exact range, so no product overflows).
fn on_declared_plane(o: Point3, n: Point3, p: Point3) -> bool {
    let mut s = crate::predicates::ExactSum::new();
    for (a, b) in [(p.x, n.x), (p.y, n.y), (p.z, n.z)] {
        s.add_product3(a, b, 1.0);
    }
    for (a, b) in [(o.x, n.x), (o.y, n.y), (o.z, n.z)] {
        s.add_product3(-a, b, 1.0);
    }
    s.signum() == 0
}

/// The distance of `p` to the plane through `o` with normal `n`, in f64, for reports only.
fn distance_to_declared(o: Point3, n: Point3, p: Point3) -> f64 {
    let n = [n.x, n.y, n.z];
    let l = norm(n);
    if l == 0.0 {
        return 0.0;
    }
    (dot(n, sub(p, o)) / l).abs()
}

/// Distance of `p` from the plane of `t` (f64, for reports only).
fn distance(t: &[Point3; 3], p: Point3) -> f64 {
    let [x, y, z] = cross(sub(t[1], t[0]), sub(t[2], t[0]));
    distance_to_declared(t[0], Point3::new(x, y, z), p)
}

impl Section {
    /// The exact 2D view of this section's contours (see the module docs); `None` for a
    /// degenerate plane normal.
    pub fn frame(&self) -> Option<SectionFrame> {
        SectionFrame::of(self.plane.normal)
    }
    /// The contours projected by [`Section::frame`].
    pub fn projected(&self) -> Option<Vec<Vec<Point2>>> {
        let f = self.frame()?;
        Some(
            self.contours
                .iter()
                .map(|c| c.points.iter().map(|&p| f.project(p)).collect())
                .collect(),
        )
    }
}

impl CrossSections {
    /// Validates every section (SPEC.md §1): the 2D checks on the exact 2D view and the
    /// planarity checks of the module docs. Returns the repairs and accepted deviations.
    pub fn validate(
        &mut self,
        options: &ValidationOptions,
    ) -> Result<ValidationReport, ContourError> {
        let mut repairs = Vec::new();
        for (si, s) in self.sections.iter_mut().enumerate() {
            validate_section(si, s, options, &mut repairs)?;
        }
        Ok(repairs)
    }

    /// Builds each section's nesting forest on its exact 2D view and normalises orientations:
    /// even depth counter-clockwise seen from the +normal side, odd depth clockwise.
    /// Precondition: validated.
    pub fn orient(&mut self) -> Vec<NestingForest> {
        self.sections
            .iter_mut()
            .map(|s| {
                let Some(f) = s.frame() else {
                    return NestingForest::default();
                };
                let proj = s.projected().unwrap_or_default();
                let views: Vec<&[Point2]> = proj.iter().map(|c| c.as_slice()).collect();
                let mut forest = NestingForest::build(&views);
                for (i, c) in s.contours.iter_mut().enumerate() {
                    let want = if forest.nodes[i].depth.is_multiple_of(2) {
                        Sign::Positive
                    } else {
                        Sign::Negative
                    };
                    let have = f.seen_from_normal(contour_orientation(&proj[i]));
                    if have != want && have != Sign::Zero {
                        super::forest::reverse_keep_first(&mut c.points);
                        forest.nodes[i].reversed = true;
                    }
                }
                forest
            })
            .collect()
    }

    /// [`CrossSections::validate`] then [`CrossSections::orient`]: what the ISM starts from.
    pub fn prepare(
        &mut self,
        options: &ValidationOptions,
    ) -> Result<(Vec<NestingForest>, ValidationReport), ContourError> {
        let repairs = self.validate(options)?;
        Ok((self.orient(), repairs))
    }

    /// Whether all section normals are exactly parallel (each normal's cross product with the
    /// first one is exactly zero: three exact 2×2 determinants, by [`orient2d`] against the
    /// origin).
    pub fn all_parallel(&self) -> bool {
        let Some(first) = self.sections.first() else {
            return true;
        };
        let a = first.plane.normal;
        let o = Point2::new(0.0, 0.0);
        self.sections.iter().all(|s| {
            let b = s.plane.normal;
            orient2d(o, Point2::new(a.y, a.z), Point2::new(b.y, b.z)) == Sign::Zero
                && orient2d(o, Point2::new(a.z, a.x), Point2::new(b.z, b.x)) == Sign::Zero
                && orient2d(o, Point2::new(a.x, a.y), Point2::new(b.x, b.y)) == Sign::Zero
        })
    }

    /// The parallel view, when all planes are parallel ([`CrossSections::all_parallel`]):
    /// levels sorted by z (two sections on one plane give two levels of equal z, refused by
    /// the stack's validation), contours keeping their [`SourceRef`]. If the planes are z = const (normals (0, 0, ±c)) the x, y
    /// coordinates are kept exactly and each level's z is its points' (common, validated) z.
    /// Otherwise the points are rotated by an orthonormal frame whose third axis is the first
    /// normal (f64 constructions rounded once, then input; `Rotated` says how far the rotated
    /// points are from their level's z, which is the mean of theirs). Returns `None` when the
    /// planes are not parallel or a normal is degenerate. The result should be validated. A
    /// mesh built from a rotated stack is in the rotated frame: map its vertices back with
    /// [`StackConversion::to_input_frame`].
    pub fn to_stack(&self) -> Option<(ContourStack, StackConversion)> {
        if !self.all_parallel() {
            return None;
        }
        let first = self.sections.first()?;
        let n = first.plane.normal;
        SectionFrame::of(n)?;
        let mut levels: Vec<Level> = Vec::new();
        let conversion;
        if n.x == 0.0 && n.y == 0.0 {
            for s in &self.sections {
                let z = s
                    .contours
                    .iter()
                    .flat_map(|c| c.points.first())
                    .map(|p| p.z)
                    .next()
                    .unwrap_or(s.plane.origin.z);
                levels.push(Level {
                    z,
                    contours: s
                        .contours
                        .iter()
                        .map(|c| Contour {
                            points: c.points.iter().map(|p| p.xy()).collect(),
                            source: c.source.clone(),
                        })
                        .collect(),
                });
            }
            conversion = StackConversion::Exact;
        } else {
            let nn = [n.x, n.y, n.z];
            let axis_aligned = nn.iter().filter(|v| **v != 0.0).count() == 1;
            let l = norm(nn);
            let e3 = [nn[0] / l, nn[1] / l, nn[2] / l];
            // The coordinate axis least aligned with the normal gives a well-conditioned e1.
            let k = (0..3)
                .min_by(|&i, &j| e3[i].abs().total_cmp(&e3[j].abs()))
                .unwrap_or(0);
            let mut axis = [0.0; 3];
            axis[k] = 1.0;
            let c1 = cross(e3, axis);
            let l1 = norm(c1);
            let e1 = [c1[0] / l1, c1[1] / l1, c1[2] / l1];
            let e2 = cross(e3, e1);
            let mut max_offset: f64 = 0.0;
            for s in &self.sections {
                let mut zs = 0.0;
                let mut count = 0usize;
                let mut contours = Vec::with_capacity(s.contours.len());
                for c in &s.contours {
                    let mut pts = Vec::with_capacity(c.points.len());
                    for &p in &c.points {
                        let v = [p.x, p.y, p.z];
                        pts.push(Point2::new(dot(e1, v), dot(e2, v)));
                        zs += dot(e3, v);
                        count += 1;
                    }
                    contours.push(Contour {
                        points: pts,
                        source: c.source.clone(),
                    });
                }
                let o = s.plane.origin;
                let first = s.contours.iter().flat_map(|c| c.points.first()).next();
                let z = match first {
                    // A plane normal to an axis: the frame is a signed permutation, e3·p is
                    // ±p's coordinate exactly, and the validation put every point exactly on
                    // the plane: the level's z is that coordinate, not a rounded mean.
                    Some(&p) if axis_aligned => dot(e3, [p.x, p.y, p.z]),
                    _ if count > 0 => zs / count as f64,
                    _ => dot(e3, [o.x, o.y, o.z]),
                };
                for c in &s.contours {
                    for &p in &c.points {
                        max_offset = max_offset.max((dot(e3, [p.x, p.y, p.z]) - z).abs());
                    }
                }
                levels.push(Level { z, contours });
            }
            conversion = StackConversion::Rotated {
                frame: [e1, e2, e3],
                max_offset,
            };
        }
        // Two sections on one plane stay two levels of equal z, which the stack's validation
        // refuses (`LevelOrder`, as for SLC 0): merging them would make a contour of one a
        // hole of the other's without a word. The sections themselves stay valid (ISM).
        levels.sort_by(|a, b| a.z.total_cmp(&b.z));
        Some((ContourStack { levels }, conversion))
    }
}

/// How [`CrossSections::to_stack`] mapped the planes to z = const.
#[derive(Clone, Debug, PartialEq)]
pub enum StackConversion {
    /// The planes were z = const: coordinates kept exactly.
    Exact,
    /// Oblique parallel planes, rotated: `frame` rows e1, e2, e3 (right-handed, e3 the unit
    /// normal) give (x', y', z') = (e1·p, e2·p, e3·p).
    Rotated {
        frame: [[f64; 3]; 3],
        max_offset: f64,
    },
}

impl StackConversion {
    /// A point of the stack's frame (a mesh vertex built from the stack) in the input's frame:
    /// `p = x' e1 + y' e2 + z' e3` for `Rotated` (exact when the frame's entries are 0 and ±1,
    /// axis-aligned normals; rounded once otherwise), unchanged for `Exact`.
    pub fn to_input_frame(&self, p: Point3) -> Point3 {
        match self {
            StackConversion::Exact => p,
            StackConversion::Rotated {
                frame: [e1, e2, e3],
                ..
            } => Point3::new(
                p.x * e1[0] + p.y * e2[0] + p.z * e3[0],
                p.x * e1[1] + p.y * e2[1] + p.z * e3[1],
                p.x * e1[2] + p.y * e2[2] + p.z * e3[2],
            ),
        }
    }
}

impl ContourStack {
    /// The arbitrary-plane view of a stack (for the ISM): one section per level with contours
    /// (a level without any gives none), plane z = level.z with normal +z, points lifted
    /// exactly.
    pub fn to_sections(&self) -> CrossSections {
        CrossSections {
            sections: self
                .levels
                .iter()
                .filter(|l| !l.contours.is_empty())
                .map(|l| {
                    let plane = Plane {
                        origin: Point3::new(0.0, 0.0, l.z),
                        normal: Point3::new(0.0, 0.0, 1.0),
                    };
                    Section {
                        plane,
                        contours: l
                            .contours
                            .iter()
                            .map(|c| PlanarContour {
                                plane,
                                points: c.points.iter().map(|p| p.lift(l.z)).collect(),
                                source: c.source.clone(),
                            })
                            .collect(),
                    }
                })
                .collect(),
        }
    }
}

fn validate_section(
    si: usize,
    s: &mut Section,
    options: &ValidationOptions,
    repairs: &mut Vec<Repair>,
) -> Result<(), ContourError> {
    let err = |contour: Option<usize>, source: SourceRef, defect| ContourError {
        level: si,
        contour,
        source,
        defect,
    };
    let first_source = s
        .contours
        .first()
        .map(|c| c.source.clone())
        .unwrap_or_default();
    let o = s.plane.origin;
    if [o.x, o.y, o.z].iter().any(|v| !v.is_finite()) {
        return Err(err(None, first_source, ContourDefect::DegeneratePlane));
    }
    let Some(frame) = SectionFrame::of(s.plane.normal) else {
        return Err(err(None, first_source, ContourDefect::DegeneratePlane));
    };
    // The exact plane tests multiply coordinates by the normal's components.
    let n = s.plane.normal;
    if [n.x, n.y, n.z]
        .iter()
        .any(|&v| !crate::predicates::EXACT_RANGE.contains(v))
    {
        return Err(err(None, first_source, ContourDefect::DegeneratePlane));
    }
    if s.contours.is_empty() {
        return Err(err(None, first_source, ContourDefect::EmptyLevel));
    }
    let nrm = s.plane.normal;
    let nc = [nrm.x, nrm.y, nrm.z];
    let axis_aligned = nc.iter().filter(|&&v| v == 0.0).count() == 2;
    let mut section_ref: Option<[Point3; 3]> = None;
    let mut kept_maps = Vec::with_capacity(s.contours.len());
    for (ci, c) in s.contours.iter_mut().enumerate() {
        let src = c.source.clone();
        let e = |d: ContourDefect| err(Some(ci), src.clone(), d);
        for (i, p) in c.points.iter().enumerate() {
            for v in [p.x, p.y, p.z] {
                check_value(i, v).map_err(e)?;
            }
        }
        super::validate::drop_closing_point_noted(si, ci, &src, &mut c.points, repairs);
        let n0 = c.points.len();
        let removed =
            super::validate::remove_degenerate(&mut c.points, options.fix_repeated, folds_3d)
                .map_err(e)?;
        if let Some(r) = &removed {
            report_removals(si, ci, &src, n0, r, repairs);
        }
        let kept = removed.map(|r| r.kept);
        let back = |i: usize| kept.as_deref().and_then(|k| k.get(i).copied()).unwrap_or(i);
        let distinct = distinct_up_to_3(&c.points);
        if distinct < 3 {
            return Err(e(ContourDefect::TooFewVertices { distinct }));
        }
        if axis_aligned {
            let k = frame.axis;
            let want = coord(o, k);
            if let Some(i) = c.points.iter().position(|&p| coord(p, k) != want) {
                return Err(e(ContourDefect::OffPlane { vertex: back(i) }));
            }
        }
        let Some(tri) = reference_triangle(&c.points) else {
            return Err(e(ContourDefect::ZeroArea));
        };
        // Vertices off the contour's own plane, off the section's (its first contour's), or
        // off the declared plane (oblique planes; axis-aligned ones were compared above):
        // refused under `Planarity::Exact`, else counted once each and reported with the
        // largest distance.
        let mut off_vertex = vec![false; c.points.len()];
        let mut max_distance: f64 = 0.0;
        for (i, &p) in c.points.iter().enumerate() {
            if orient3d(tri[0], tri[1], tri[2], p) != Sign::Zero {
                if options.planarity == Planarity::Exact {
                    return Err(e(ContourDefect::NonPlanar { vertex: back(i) }));
                }
                off_vertex[i] = true;
                max_distance = max_distance.max(distance(&tri, p));
            }
        }
        match &section_ref {
            None => section_ref = Some(tri),
            Some(t) => {
                for (i, &p) in c.points.iter().enumerate() {
                    if orient3d(t[0], t[1], t[2], p) != Sign::Zero {
                        if options.planarity == Planarity::Exact {
                            return Err(e(ContourDefect::OffPlane { vertex: back(i) }));
                        }
                        off_vertex[i] = true;
                        max_distance = max_distance.max(distance(t, p));
                    }
                }
            }
        }
        if !axis_aligned {
            for (i, &p) in c.points.iter().enumerate() {
                if !on_declared_plane(o, nrm, p) {
                    if options.planarity == Planarity::Exact {
                        return Err(e(ContourDefect::OffPlane { vertex: back(i) }));
                    }
                    off_vertex[i] = true;
                    max_distance = max_distance.max(distance_to_declared(o, nrm, p));
                }
            }
        }
        let off = off_vertex.iter().filter(|&&b| b).count();
        if off > 0 {
            repairs.push(Repair::NotExactlyPlanar {
                level: si,
                contour: ci,
                source: src.clone(),
                vertices: off,
                max_distance,
            });
        }
        // The exact 2D view must itself be a proper polygon.
        let proj: Vec<Point2> = c.points.iter().map(|&p| frame.project(p)).collect();
        if super::validate::all_collinear(&proj) {
            return Err(e(ContourDefect::ZeroArea));
        }
        kept_maps.push(kept);
    }
    if options.fix_repeated {
        let split = split_keyholes_in(
            si,
            &mut s.contours,
            &mut kept_maps,
            repairs,
            |c| (c.points.as_slice(), &c.source),
            key3,
            |c, points| PlanarContour {
                plane: c.plane,
                points,
                source: c.source.clone(),
            },
            |pts| {
                let distinct = distinct_up_to_3(pts);
                if distinct < 3 {
                    return Err(ContourDefect::TooFewVertices { distinct });
                }
                let proj: Vec<Point2> = pts.iter().map(|&p| frame.project(p)).collect();
                if super::validate::all_collinear(&proj) {
                    return Err(ContourDefect::ZeroArea);
                }
                Ok(())
            },
        );
        if let Err((ci, source, d)) = split {
            return Err(err(Some(ci), source, d));
        }
    }
    let proj = s.projected().unwrap_or_default();
    let views: Vec<&[Point2]> = proj.iter().map(|c| c.as_slice()).collect();
    check_level_edges(&views).map_err(|(ci, d)| {
        let d = super::validate::keyhole_or(d, &s.contours[ci].points, key3);
        let d = match d {
            ContourDefect::ContoursMeet {
                edge,
                other_contour,
                other_edge,
                proper,
            } => ContourDefect::ContoursMeet {
                edge,
                other_contour: s.contours[other_contour].source.contour_index,
                other_edge: kept_maps[other_contour]
                    .as_deref()
                    .and_then(|k: &[usize]| k.get(other_edge).copied())
                    .unwrap_or(other_edge),
                proper,
            },
            d => d,
        };
        err(
            Some(ci),
            s.contours[ci].source.clone(),
            d.remap(kept_maps[ci].as_deref()),
        )
    })
}

/// The bits of a point for the keyhole search (−0 read as +0, the same point).
fn key3(p: &Point3) -> [u64; 3] {
    crate::predicates::bits3(p.x, p.y, p.z)
}

/// The fold test of [`super::validate::remove_spikes`] in space: `a, b, c` collinear (exact:
/// each coordinate-plane projection collinear) and `b` not strictly between `a` and `c`.
fn folds_3d(a: Point3, b: Point3, c: Point3) -> bool {
    let proj = |p: Point3, k: usize| match k {
        0 => Point2::new(p.y, p.z),
        1 => Point2::new(p.z, p.x),
        _ => Point2::new(p.x, p.y),
    };
    let collinear = (0..3).all(|k| orient2d(proj(a, k), proj(b, k), proj(c, k)) == Sign::Zero);
    // Collinear points: `p` on the closed segment `[u, v]` iff within its box on every axis.
    let within = |u: Point3, v: Point3, p: Point3| {
        [(u.x, v.x, p.x), (u.y, v.y, p.y), (u.z, v.z, p.z)]
            .iter()
            .all(|&(u, v, p)| p >= u.min(v) && p <= u.max(v))
    };
    collinear && (within(a, b, c) || within(b, c, a))
}
