//! Exact validation of contours and levels (SPEC.md §1).
//!
//! Every test is a comparison of input values or a sign of [`crate::predicates`]; nothing is
//! decided with an epsilon. The search for crossing or touching edges (within a contour and
//! between the contours of a level) runs on a uniform grid whose cell assignment is a monotone
//! function of the coordinates, hence a conservative filter: two segments that meet share a
//! cell, so the exact [`segment_intersection`] test sees every candidate pair. Each pair is
//! tested once, in the cell holding the lower-left corner of the intersection of their cell
//! ranges. The cells are squares of about the mean edge extent, stored sparsely as sorted
//! (cell, segment) entries; the side starts at half the mean edge extent and is doubled
//! while the edges' cell ranges would hold more than 16 entries per edge, so memory stays
//! linear. On contours whose edges are not much longer than the distance between neighbouring
//! edges (sampled curves: RT structures, sliced meshes) the search is O(n log n); see
//! `benches/contour_validation.rs` for 10⁶ vertices. Dense zigzags whose edges are far longer
//! than their spacing crowd the cells and degrade towards quadratic.

use super::{Contour, ContourStack, Level, SourceRef};
use crate::predicates::{
    EXACT_RANGE, Point2, SegmentIntersection, Sign, lex_cmp2, on_segment, orient2d,
    segment_intersection,
};
use std::fmt;

/// What is wrong with a contour (or with a level). Vertex and edge indices are 0-based in the
/// contour's vertex order *as read* (before any consented removal); edge `e` joins vertex `e`
/// to vertex `e + 1` (cyclically).
#[derive(Clone, Debug, PartialEq)]
pub enum ContourDefect {
    /// Fewer than 3 distinct vertices.
    TooFewVertices { distinct: usize },
    /// A coordinate that is NaN or infinite.
    NonFinite { vertex: usize, value: f64 },
    /// A coordinate outside [`EXACT_RANGE`].
    OutOfRange { vertex: usize, value: f64 },
    /// Vertex `vertex` equals its predecessor (vertex 0's predecessor is the last vertex: a
    /// repeated closing vertex is reported on the last vertex).
    RepeatedPoint { vertex: usize },
    /// All vertices collinear.
    ZeroArea,
    /// Two edges of the contour meet: `proper` when they cross at a point interior to both,
    /// otherwise they touch or overlap.
    SelfIntersection {
        edge: usize,
        other_edge: usize,
        proper: bool,
    },
    /// Edges `edge` and `other_edge` of the contour run along the same segment in opposite
    /// directions: a keyhole cut, the zero-width channel by which some systems join a hole to
    /// its outer wall in one polygon (DICOM RT allows it). With the fix-repeated option the
    /// contour is split at its cuts instead ([`Repair::SplitKeyhole`]).
    KeyholeCut { edge: usize, other_edge: usize },
    /// An edge of this contour meets an edge of another contour of the same level
    /// (`other_contour` is the other's index in the file, [`SourceRef::contour_index`]).
    ContoursMeet {
        edge: usize,
        other_contour: usize,
        other_edge: usize,
        proper: bool,
    },
    /// Vertex `vertex` is not coplanar with the contour's reference triangle (exact orient3d).
    NonPlanar { vertex: usize },
    /// Vertex `vertex` is not on its section's plane (exact orient3d against the section's
    /// reference triangle, or exact coordinate comparison for an axis-aligned plane).
    OffPlane { vertex: usize },
    /// A level (section) without contours.
    EmptyLevel,
    /// Levels not in strictly increasing z order (`z` follows `previous`).
    LevelOrder { previous: f64, z: f64 },
    /// A section plane whose normal is zero, not finite, or has a component outside
    /// [`EXACT_RANGE`] (or whose origin is not finite).
    DegeneratePlane,
}

impl ContourDefect {
    /// The vertex the defect is located at, when there is one (for line numbers).
    pub fn vertex(&self) -> Option<usize> {
        use ContourDefect::*;
        match *self {
            NonFinite { vertex, .. }
            | OutOfRange { vertex, .. }
            | RepeatedPoint { vertex }
            | NonPlanar { vertex }
            | OffPlane { vertex } => Some(vertex),
            SelfIntersection { edge, .. } | ContoursMeet { edge, .. } | KeyholeCut { edge, .. } => {
                Some(edge)
            }
            _ => None,
        }
    }

    /// A short machine-friendly name of the defect kind.
    pub fn name(&self) -> &'static str {
        use ContourDefect::*;
        match self {
            TooFewVertices { .. } => "too-few-vertices",
            NonFinite { .. } => "non-finite",
            OutOfRange { .. } => "out-of-range",
            RepeatedPoint { .. } => "repeated-point",
            ZeroArea => "zero-area",
            SelfIntersection { .. } => "self-intersection",
            KeyholeCut { .. } => "keyhole-cut",
            ContoursMeet { .. } => "contours-meet",
            NonPlanar { .. } => "non-planar",
            OffPlane { .. } => "off-plane",
            EmptyLevel => "empty-level",
            LevelOrder { .. } => "level-order",
            DegeneratePlane => "degenerate-plane",
        }
    }

    /// Shifts vertex/edge indices from a reduced vertex list back to the indices as read.
    pub(crate) fn remap(self, kept: Option<&[usize]>) -> Self {
        let Some(kept) = kept else { return self };
        let m = |i: usize| kept.get(i).copied().unwrap_or(i);
        use ContourDefect::*;
        match self {
            NonFinite { vertex, value } => NonFinite {
                vertex: m(vertex),
                value,
            },
            OutOfRange { vertex, value } => OutOfRange {
                vertex: m(vertex),
                value,
            },
            RepeatedPoint { vertex } => RepeatedPoint { vertex: m(vertex) },
            NonPlanar { vertex } => NonPlanar { vertex: m(vertex) },
            OffPlane { vertex } => OffPlane { vertex: m(vertex) },
            SelfIntersection {
                edge,
                other_edge,
                proper,
            } => SelfIntersection {
                edge: m(edge),
                other_edge: m(other_edge),
                proper,
            },
            ContoursMeet {
                edge,
                other_contour,
                other_edge,
                proper,
            } => ContoursMeet {
                edge: m(edge),
                other_contour,
                other_edge,
                proper,
            },
            KeyholeCut { edge, other_edge } => KeyholeCut {
                edge: m(edge),
                other_edge: m(other_edge),
            },
            d => d,
        }
    }
}

impl fmt::Display for ContourDefect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ContourDefect::*;
        match self {
            TooFewVertices { distinct } => {
                write!(f, "fewer than 3 distinct vertices ({distinct})")
            }
            NonFinite { vertex, value } => {
                write!(f, "vertex {vertex}: coordinate {value} is not finite")
            }
            OutOfRange { vertex, value } => write!(
                f,
                "vertex {vertex}: coordinate {value:e} is outside the exact range (zero or magnitude in [{:e}, {:e}])",
                EXACT_RANGE.min_abs, EXACT_RANGE.max_abs
            ),
            RepeatedPoint { vertex } => write!(
                f,
                "vertex {vertex} repeats its predecessor (use the fix-repeated option to remove repeats)"
            ),
            ZeroArea => write!(f, "zero area (all vertices collinear)"),
            SelfIntersection {
                edge,
                other_edge,
                proper,
            } => {
                write!(
                    f,
                    "self-intersection: edges {edge} and {other_edge} {}",
                    if *proper { "cross" } else { "touch" }
                )?;
                if !*proper && *other_edge == edge + 1 {
                    write!(
                        f,
                        " (the contour folds back on itself at vertex {other_edge}: a zero-width \
                         spike, which the fix-repeated option removes)"
                    )?;
                }
                Ok(())
            }
            KeyholeCut { edge, other_edge } => write!(
                f,
                "self-intersection: edges {edge} and {other_edge} run along the same segment in \
                 opposite directions (a keyhole cut joining a hole to the outer wall; the \
                 fix-repeated option splits the contour there into its outer wall and hole)"
            ),
            ContoursMeet {
                edge,
                other_contour,
                other_edge,
                proper,
            } => write!(
                f,
                "edge {edge} {} edge {other_edge} of contour {other_contour} on the same level",
                if *proper { "crosses" } else { "touches" }
            ),
            NonPlanar { vertex } => {
                write!(f, "not planar: vertex {vertex} is off the contour's plane")
            }
            OffPlane { vertex } => write!(f, "vertex {vertex} is off its level's plane"),
            EmptyLevel => write!(f, "level without contours"),
            LevelOrder { previous, z } if previous == z => write!(
                f,
                "two levels on the plane z = {z} (a slice given twice, or two slices with the \
                 same z; the contours of one plane belong in one slice)"
            ),
            LevelOrder { previous, z } => {
                write!(
                    f,
                    "levels not in increasing z order: z = {z} after z = {previous}"
                )
            }
            DegeneratePlane => write!(
                f,
                "plane normal is zero, not finite, or has a component outside the exact range"
            ),
        }
    }
}

/// A defect with its place: level (section) index, contour index within the level, and the
/// contour's [`SourceRef`].
#[derive(Clone, Debug, PartialEq)]
pub struct ContourError {
    pub level: usize,
    /// Index of the contour within its level; `None` for level-wide defects.
    pub contour: Option<usize>,
    pub source: SourceRef,
    pub defect: ContourDefect,
}

impl fmt::Display for ContourError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.source.file {
            write!(f, "{}", file.display())?;
            if let Some(line) = self.source.line {
                write!(f, ":{line}")?;
            }
            write!(f, ": ")?;
        }
        write!(f, "level {}", self.level)?;
        if self.contour.is_some() {
            write!(f, ", contour {}", self.source.contour_index)?;
        }
        write!(f, ": {}", self.defect)
    }
}

impl std::error::Error for ContourError {}

/// Options of the validation.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ValidationOptions {
    /// Remove repeated consecutive points instead of refusing them (each removal is reported as
    /// [`Repair::RemovedRepeated`]), and the tips of zero-width spikes, where a contour folds
    /// back on itself ([`remove_spikes`]; each reported as [`Repair::RemovedSpike`]), and split
    /// keyhole contours at their cuts ([`split_keyhole`]; each reported as
    /// [`Repair::SplitKeyhole`]).
    pub fix_repeated: bool,
    /// What to do with contours on oblique planes that are not exactly coplanar (see
    /// [`super::Planarity`]); irrelevant for a [`ContourStack`].
    pub planarity: super::Planarity,
}

/// A change made (with consent) or a deviation accepted during validation; always reported.
#[derive(Clone, Debug, PartialEq)]
pub enum Repair {
    /// The contour was written explicitly closed — its last point equal to its first, as many
    /// RT Structure Set and GIS exports write a ring — and that last point was removed, since
    /// closure is implicit ([`drop_closing_point`]). Done without `fix_repeated`: the point is a
    /// convention of the writer, not a defect, and the region is unchanged. `vertex` is its
    /// index as read (the last).
    RemovedClosingPoint {
        level: usize,
        contour: usize,
        source: SourceRef,
        vertex: usize,
    },
    /// A repeated consecutive point was removed: `vertex` is its index as read.
    RemovedRepeated {
        level: usize,
        contour: usize,
        source: SourceRef,
        vertex: usize,
    },
    /// The tip of a zero-width spike was removed: at vertex `vertex` (its index as read) the
    /// contour folded back on itself (its neighbours collinear with it and not on both sides
    /// of it), so the spike enclosed no area and removing it leaves the region as it was.
    RemovedSpike {
        level: usize,
        contour: usize,
        source: SourceRef,
        vertex: usize,
    },
    /// A level of a stack has no contours: a plane the object does not meet. The PSM
    /// reconstructs the levels on either side of it apart; the ISM, which has no section
    /// there, does not use it.
    LevelWithoutContours { level: usize, z: f64 },
    /// A plane of a `.contour` file has no boundary of the chosen material, so it gives no
    /// section: the reconstruction is not constrained there (between two planes that have
    /// the material, the surface passes through it). `source.line` is the plane's first line.
    PlaneWithoutMaterial {
        plane: usize,
        source: SourceRef,
        material: u32,
        vertices: usize,
        edges: usize,
    },
    /// The contour's vertices are not exactly coplanar (or not exactly on their oblique section
    /// plane); accepted under [`super::Planarity::Report`]. `max_distance` is the largest
    /// distance of a vertex to the plane of the reference triangle, computed in f64 for the
    /// report only.
    NotExactlyPlanar {
        level: usize,
        contour: usize,
        source: SourceRef,
        vertices: usize,
        max_distance: f64,
    },
    /// Parallel planes that are not z = const were rotated to z = const
    /// ([`super::CrossSections::to_stack`]). Oblique planes: the rotated coordinates are
    /// constructions rounded once; `max_offset` is the largest distance of a rotated vertex from
    /// its level's z (the level takes the mean). Planes normal to the x or y axis: a signed
    /// permutation of the coordinates, exact, and `max_offset` is 0.
    Rotated { levels: usize, max_offset: f64 },
    /// A keyhole contour (one polygon running out to a hole and back along the same segment,
    /// [`ContourDefect::KeyholeCut`]) was split at its `cuts` zero-width cuts into `loops`
    /// contours (the outer wall and its holes), with the fix-repeated option: the region is
    /// unchanged, the cut edges are gone. `contour` is its index on the level as read.
    SplitKeyhole {
        level: usize,
        contour: usize,
        source: SourceRef,
        cuts: usize,
        loops: usize,
    },
    /// Two adjacent levels lie much closer together than the stack's other levels
    /// ([`close_levels`]): `gap` is less than [`CLOSE_LEVELS_RATIO`] times the median spacing.
    /// Typically the contours of one slice written with slightly different z values (an RT
    /// Structure Set whose z strings carry float noise). Nothing is changed: each level is
    /// reconstructed as written, so the slice's contours lie on two levels and a thin slab
    /// joins them; the note says where.
    CloseLevels {
        level: usize,
        z: f64,
        next_z: f64,
        gap: f64,
        median_spacing: f64,
    },
    /// The file lists its slices out of z order (`slice`, 0-based in the file, has `z` below
    /// the slice before it): the levels are sorted by z, which changes no contour; level
    /// indices in later messages are the sorted ones.
    LevelsSorted { slice: usize, z: f64 },
}

/// Adjacent levels closer than this fraction of the median spacing are reported
/// ([`Repair::CloseLevels`]). A report only, computed in f64: no decision depends on it.
pub const CLOSE_LEVELS_RATIO: f64 = 1e-3;

/// Adjacent levels (z strictly increasing) whose spacing is below [`CLOSE_LEVELS_RATIO`]
/// times the median spacing of the stack, as notes; none for fewer than three levels.
pub fn close_levels(zs: &[f64]) -> Vec<Repair> {
    let gaps: Vec<f64> = zs.windows(2).map(|w| w[1] - w[0]).collect();
    if gaps.len() < 2 {
        return Vec::new();
    }
    let mut sorted = gaps.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    gaps.iter()
        .enumerate()
        .filter(|(_, g)| **g < CLOSE_LEVELS_RATIO * median)
        .map(|(level, &gap)| Repair::CloseLevels {
            level,
            z: zs[level],
            next_z: zs[level + 1],
            gap,
            median_spacing: median,
        })
        .collect()
}

/// `file:line: ` of a [`SourceRef`], when it names a file (as the readers' errors write it).
fn write_place(f: &mut fmt::Formatter<'_>, source: &SourceRef) -> fmt::Result {
    if let Some(file) = &source.file {
        write!(f, "{}", file.display())?;
        if let Some(line) = source.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
    }
    Ok(())
}

impl fmt::Display for Repair {
    /// One line in the form of the readers' errors (`file:line: contour k: level l: …`; the
    /// reader sets the line of the removed vertex itself where it knows each vertex's line).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Repair::RemovedClosingPoint {
                level,
                source,
                vertex,
                ..
            } => {
                write_place(f, source)?;
                write!(
                    f,
                    "contour {}: level {level}: removed vertex {vertex}, the first point written \
                     again to close the contour (closure is implicit)",
                    source.contour_index
                )
            }
            Repair::RemovedRepeated {
                level,
                source,
                vertex,
                ..
            } => {
                write_place(f, source)?;
                write!(
                    f,
                    "contour {}: level {level}: removed repeated vertex {vertex}",
                    source.contour_index
                )
            }
            Repair::RemovedSpike {
                level,
                source,
                vertex,
                ..
            } => {
                write_place(f, source)?;
                write!(
                    f,
                    "contour {}: level {level}: removed vertex {vertex}, the tip of a zero-width spike (the contour folds back on itself there)",
                    source.contour_index
                )
            }
            Repair::NotExactlyPlanar {
                level,
                source,
                vertices,
                max_distance,
                ..
            } => {
                write_place(f, source)?;
                write!(
                    f,
                    "contour {}: level {level}: {vertices} vertices not exactly on the plane (max distance {max_distance:e}); accepted",
                    source.contour_index
                )
            }
            Repair::PlaneWithoutMaterial {
                plane,
                source,
                material,
                vertices,
                edges,
            } => {
                write_place(f, source)?;
                write!(
                    f,
                    "plane {plane} ({vertices} vertices, {edges} edges) has no boundary of material \
                     {material}: it gives no section, so nothing constrains the surface there"
                )
            }
            Repair::LevelWithoutContours { level, z } => write!(
                f,
                "level {level} (z = {z}) has no contours: the object does not meet that plane \
                 (the PSM reconstructs the levels on either side of it apart; the ISM does not \
                 use it)"
            ),
            Repair::SplitKeyhole {
                level,
                source,
                cuts,
                loops,
                ..
            } => {
                write_place(f, source)?;
                write!(
                    f,
                    "contour {}: level {level}: keyhole contour split at {cuts} zero-width cut(s) \
                     into {loops} contours (outer wall and holes; the region is unchanged)",
                    source.contour_index
                )
            }
            Repair::LevelsSorted { slice, z } => write!(
                f,
                "the slices are not in z order in the file (slice {slice}, z = {z}, comes after \
                 a higher one): the levels were sorted by z, and level numbers in later messages \
                 are the sorted ones"
            ),
            Repair::CloseLevels {
                level,
                z,
                next_z,
                gap,
                median_spacing,
            } => write!(
                f,
                "levels {level} and {} (z = {z} and {next_z}) are {gap:e} apart, under 1/1000 of \
                 the median spacing {median_spacing}: contours of one slice written with \
                 different z? Each level is reconstructed as written (a thin slab joins them)",
                level + 1
            ),
            Repair::Rotated { levels, max_offset } if *max_offset == 0.0 => write!(
                f,
                "{levels} parallel levels on planes normal to the x or y axis turned to z = const \
                 (a permutation of the coordinates: exact; the mesh is turned back)"
            ),
            Repair::Rotated { levels, max_offset } => write!(
                f,
                "{levels} oblique parallel levels rotated to z = const (max offset {max_offset:e}; \
                 the mesh is rotated back)"
            ),
        }
    }
}

/// The report of a successful validation.
pub type ValidationReport = Vec<Repair>;

/// Checks one coordinate value against [`EXACT_RANGE`].
pub(crate) fn check_value(vertex: usize, value: f64) -> Result<(), ContourDefect> {
    if !value.is_finite() {
        return Err(ContourDefect::NonFinite { vertex, value });
    }
    if !EXACT_RANGE.contains(value) {
        return Err(ContourDefect::OutOfRange { vertex, value });
    }
    Ok(())
}

/// Finds repeated consecutive points (cyclically) of `points` under equality `eq`. Without
/// `fix`, the first is an error; with `fix`, they are removed (keeping the first of each run)
/// and the kept original indices are returned (`None` when nothing was removed).
pub(crate) fn repeated<T: Copy + PartialEq>(
    points: &mut Vec<T>,
    fix: bool,
) -> Result<Option<Vec<usize>>, ContourDefect> {
    let n = points.len();
    if n < 2 {
        return Ok(None);
    }
    let mut first_bad = None;
    for i in 1..n {
        if points[i] == points[i - 1] {
            first_bad = Some(i);
            break;
        }
    }
    if first_bad.is_none() && points[0] == points[n - 1] {
        first_bad = Some(n - 1);
    }
    let Some(bad) = first_bad else {
        return Ok(None);
    };
    if !fix {
        return Err(ContourDefect::RepeatedPoint { vertex: bad });
    }
    let mut kept: Vec<usize> = Vec::with_capacity(n);
    for i in 0..n {
        if kept.last().is_some_and(|&k| points[k] == points[i]) {
            continue;
        }
        kept.push(i);
    }
    // Trailing points equal to the first one close the loop twice.
    while kept.len() > 1 && kept.last().is_some_and(|&k| points[k] == points[0]) {
        kept.pop();
    }
    let reduced: Vec<T> = kept.iter().map(|&k| points[k]).collect();
    *points = reduced;
    Ok(Some(kept))
}

/// What the consented removals took out of a contour: the original indices kept, in order, and
/// those of the removed spike tips (every other missing index was a repeated point).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Removed {
    pub kept: Vec<usize>,
    pub spikes: Vec<usize>,
}

/// Removes the tips of zero-width spikes from a closed contour without repeated consecutive
/// points: a vertex `b` between `a` and `c` where `folds(a, b, c)` (exact: the three are
/// collinear and `b` is not strictly between the other two, so the contour runs out to `b` and
/// back over the same segment). Each removal can make a new fold or a repeat (`a b a` leaves
/// `a a`), which is removed in turn, so what remains has neither (or fewer than 3 vertices,
/// left for the callers' checks to refuse). `kept` maps `points` to their original indices
/// and is updated; returns the original indices of the spike tips, in increasing order. Linear
/// time: a worklist over a cyclic linked list.
pub(crate) fn remove_spikes<T: Copy + PartialEq>(
    points: &mut Vec<T>,
    kept: &mut Vec<usize>,
    folds: impl Fn(T, T, T) -> bool,
) -> Vec<usize> {
    let n = points.len();
    if n < 3 {
        return Vec::new();
    }
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let mut alive = vec![true; n];
    let mut spike = vec![false; n];
    let mut count = n;
    let mut work: Vec<usize> = (0..n).rev().collect();
    while let Some(v) = work.pop() {
        if !alive[v] || count < 3 {
            continue;
        }
        let (p, q) = (prev[v], next[v]);
        // Of two equal neighbours the later one goes (as `repeated` keeps the first of a run).
        let (gone, tip) = if points[v] == points[q] {
            (q, false)
        } else if points[p] == points[v] {
            (v, false)
        } else if folds(points[p], points[v], points[q]) {
            (v, true)
        } else {
            continue;
        };
        spike[gone] = tip;
        alive[gone] = false;
        count -= 1;
        let (p, q) = (prev[gone], next[gone]);
        next[p] = q;
        prev[q] = p;
        work.push(q);
        work.push(p);
    }
    let tips: Vec<usize> = (0..n).filter(|&i| spike[i]).map(|i| kept[i]).collect();
    if count == n {
        return tips;
    }
    *points = (0..n).filter(|&i| alive[i]).map(|i| points[i]).collect();
    *kept = (0..n).filter(|&i| alive[i]).map(|i| kept[i]).collect();
    tips
}

/// [`remove_spikes`]' fold test for points of a plane: `a, b, c` collinear and `b` not
/// strictly between `a` and `c` (the consecutive edges overlap, as [`check_level_edges`]
/// refuses them).
pub(crate) fn folds_2d(a: Point2, b: Point2, c: Point2) -> bool {
    orient2d(a, b, c) == Sign::Zero && (on_segment(a, b, c) || on_segment(b, c, a))
}

/// Removes the last point of a contour written explicitly closed (at least four points, the
/// last exactly equal to the first) and returns its index as read, or None. Only one such
/// point goes: a contour that repeats its first point several times at the end still has a
/// repeated point, refused or removed as any other.
pub fn drop_closing_point<T: Copy + PartialEq>(points: &mut Vec<T>) -> Option<usize> {
    let n = points.len();
    (n >= 4 && points[0] == points[n - 1]).then(|| {
        points.pop();
        n - 1
    })
}

/// [`drop_closing_point`] on contour `contour` of level (or section) `level`, reported as
/// [`Repair::RemovedClosingPoint`].
pub(crate) fn drop_closing_point_noted<T: Copy + PartialEq>(
    level: usize,
    contour: usize,
    source: &SourceRef,
    points: &mut Vec<T>,
    repairs: &mut Vec<Repair>,
) {
    if let Some(vertex) = drop_closing_point(points) {
        repairs.push(Repair::RemovedClosingPoint {
            level,
            contour,
            source: source.clone(),
            vertex,
        });
    }
}

/// [`repeated`], then with `fix` [`remove_spikes`] under `folds`: the consented removals of a
/// contour, `None` when nothing was removed.
pub(crate) fn remove_degenerate<T: Copy + PartialEq>(
    points: &mut Vec<T>,
    fix: bool,
    folds: impl Fn(T, T, T) -> bool,
) -> Result<Option<Removed>, ContourDefect> {
    let n0 = points.len();
    let kept = repeated(points, fix)?;
    if !fix {
        return Ok(None);
    }
    let mut kept = kept.unwrap_or_else(|| (0..n0).collect());
    let spikes = remove_spikes(points, &mut kept, folds);
    Ok((kept.len() < n0).then_some(Removed { kept, spikes }))
}

/// Number of distinct values among `points`, counted up to 3.
pub(crate) fn distinct_up_to_3<T: Copy + PartialEq>(points: &[T]) -> usize {
    let Some(&a) = points.first() else { return 0 };
    let Some(&b) = points.iter().find(|&&p| p != a) else {
        return 1;
    };
    if points.iter().any(|&p| p != a && p != b) {
        3
    } else {
        2
    }
}

/// Whether all points are collinear (exact). Precondition: at least two distinct points.
pub(crate) fn all_collinear(points: &[Point2]) -> bool {
    let Some(&a) = points.first() else {
        return true;
    };
    let Some(&b) = points.iter().find(|&&p| p != a) else {
        return true;
    };
    points.iter().all(|&p| orient2d(a, b, p) == Sign::Zero)
}

/// The first keyhole cut of a closed contour: edges `i < j` with edge `j` the reverse of edge
/// `i` (exact coordinate equality, `key` giving each point's bits), or None. Consecutive such
/// edges (cyclically) are a spike, not a cut, and count only with `spikes`.
pub(crate) fn keyhole_cut<T: Copy>(
    points: &[T],
    key: impl Fn(&T) -> [u64; 3],
    spikes: bool,
) -> Option<(usize, usize)> {
    let n = points.len();
    let mut first: std::collections::HashMap<([u64; 3], [u64; 3]), usize> =
        std::collections::HashMap::with_capacity(n);
    let mut best: Option<(usize, usize)> = None;
    for e in 0..n {
        let (a, b) = (key(&points[e]), key(&points[(e + 1) % n]));
        if a == b {
            continue;
        }
        if let Some(&i) = first.get(&(b, a)) {
            let adjacent = e == i + 1 || (i == 0 && e + 1 == n);
            if (spikes || !adjacent) && best.is_none_or(|(bi, _)| i < bi) {
                best = Some((i, e));
            }
        }
        first.entry((a, b)).or_insert(e);
    }
    best
}

/// Splits a closed contour at its keyhole cuts (pairs of edges running along the same segment
/// in opposite directions, not consecutive), repeatedly, into loops given as indices into
/// `points`; a loop of fewer than 3 points (what is left of a cut with several vertices) is
/// dropped. Returns the loops and the number of cuts (spikes a split leaves included), or
/// None when the contour has no cut.
pub(crate) fn split_keyhole<T: Copy>(
    points: &[T],
    key: impl Fn(&T) -> [u64; 3] + Copy,
) -> Option<(Vec<Vec<usize>>, usize)> {
    keyhole_cut(points, key, false)?;
    let mut todo: Vec<Vec<usize>> = vec![(0..points.len()).collect()];
    let mut done = Vec::new();
    let mut cuts = 0;
    while let Some(ids) = todo.pop() {
        let pts: Vec<T> = ids.iter().map(|&i| points[i]).collect();
        // A spike left by a split (the first edge of a cut with several vertices, say) is cut
        // away like the rest.
        let Some((i, j)) = keyhole_cut(&pts, key, true) else {
            if ids.len() >= 3 {
                done.push(ids);
            }
            continue;
        };
        cuts += 1;
        // Rotated so that the cut's first edge is edge 0: q0 q1 … q_j' with edge j' = (q1, q0).
        let n = ids.len();
        let q: Vec<usize> = (0..n).map(|k| ids[(i + k) % n]).collect();
        let jj = (j + n - i) % n;
        // The part between the cut's two traversals (q1 … q_{j'-1}) and the rest (q_{j'+1}
        // = q0 … q_{n-1}).
        todo.push(q[1..jj].to_vec());
        todo.push(if jj + 1 < n {
            q[jj + 1..].to_vec()
        } else {
            vec![q[0]]
        });
    }
    done.sort_by_key(|l| l.iter().copied().min());
    Some((done, cuts))
}

/// The bits of a 2D point for [`split_keyhole`] (−0 read as +0, the same point).
pub(crate) fn key2(p: &Point2) -> [u64; 3] {
    crate::predicates::bits3(p.x, p.y, 0.0)
}

/// The single-contour checks of a 2D contour, in this order: coordinates, repeated
/// consecutive points (and, with `fix_repeated`, their removal and that of spike tips), fewer
/// than 3 distinct vertices, zero area. Returns what was removed (with `fix_repeated`).
pub(crate) fn check_contour_2d(
    points: &mut Vec<Point2>,
    fix_repeated: bool,
) -> Result<Option<Removed>, ContourDefect> {
    for (i, p) in points.iter().enumerate() {
        check_value(i, p.x)?;
        check_value(i, p.y)?;
    }
    let kept = remove_degenerate(points, fix_repeated, folds_2d)?;
    let distinct = distinct_up_to_3(points);
    if distinct < 3 {
        return Err(ContourDefect::TooFewVertices { distinct });
    }
    if all_collinear(points) {
        return Err(ContourDefect::ZeroArea);
    }
    Ok(kept)
}

/// A located intersection defect: contour index within the level plus the defect (with
/// `other_contour` still a level index, to be mapped by the caller).
pub(crate) type LevelHit = (usize, ContourDefect);

/// Exact search for meeting edges among the contours of one level (each with ≥ 3 distinct
/// vertices and no repeated consecutive point). Reports a self-intersection (two edges of one
/// contour other than consecutive ones sharing their common vertex, or consecutive ones that
/// fold back over each other) or two contours meeting; `other_contour` is an index into
/// `contours`.
pub(crate) fn check_level_edges(contours: &[&[Point2]]) -> Result<(), LevelHit> {
    // Consecutive edges share a vertex; they are fine unless they fold back (collinear, the
    // far endpoint of one lying on the other).
    for (ci, pts) in contours.iter().enumerate() {
        let n = pts.len();
        for e in 0..n {
            let a = pts[e];
            let b = pts[(e + 1) % n];
            let c = pts[(e + 2) % n];
            if orient2d(a, b, c) == Sign::Zero && (on_segment(a, b, c) || on_segment(b, c, a)) {
                return Err((
                    ci,
                    ContourDefect::SelfIntersection {
                        edge: e,
                        other_edge: (e + 1) % n,
                        proper: false,
                    },
                ));
            }
        }
    }
    let total: usize = contours.iter().map(|c| c.len()).sum();
    if total == 0 {
        return Ok(());
    }
    let grid = SegmentGrid::build(contours, total);
    grid.find_meeting(contours)
}

/// The sparse uniform grid of the edge search: cells about the mean edge extent, stored as
/// sorted (cell, segment) entries, so only occupied cells cost memory.
struct SegmentGrid {
    /// Segments: (contour, edge, cell range x0..=x1, y0..=y1).
    segs: Vec<(u32, u32, [u32; 4])>,
    /// (cell x, cell y, segment), sorted.
    entries: Vec<(u32, u32, u32)>,
}

impl SegmentGrid {
    fn build(contours: &[&[Point2]], total: usize) -> Self {
        let (mut minx, mut miny, mut maxx, mut maxy) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        let mut extent_sum = 0.0;
        for pts in contours {
            let n = pts.len();
            for e in 0..n {
                let (a, b) = (pts[e], pts[(e + 1) % n]);
                minx = minx.min(a.x);
                miny = miny.min(a.y);
                maxx = maxx.max(a.x);
                maxy = maxy.max(a.y);
                extent_sum += (a.x - b.x).abs().max((a.y - b.y).abs());
            }
        }
        let span = (maxx - minx).max(maxy - miny);
        // Cell side: half the mean edge extent, doubled below until the load bound
        // holds (a heuristic: only the filter's efficiency depends on it), at least
        // span / 2^30 so cell indices fit in u32.
        let mut side = (0.5 * extent_sum / total as f64).max(span / (1u64 << 30) as f64);
        if side.is_nan() || side <= 0.0 || side.is_infinite() {
            side = 1.0;
        }
        loop {
            // The cell of a coordinate is a monotone non-decreasing function of it (rounded
            // subtraction and multiplication by a positive constant are monotone), so the
            // cell ranges of two segments with overlapping boxes overlap: a conservative filter.
            let inv = 1.0 / side;
            let cx = |x: f64| (((x - minx) * inv) as u64).min(u32::MAX as u64) as u32;
            let cy = |y: f64| (((y - miny) * inv) as u64).min(u32::MAX as u64) as u32;
            let mut segs = Vec::with_capacity(total);
            let mut load: u64 = 0;
            for (ci, pts) in contours.iter().enumerate() {
                let n = pts.len();
                for e in 0..n {
                    let a = pts[e];
                    let b = pts[(e + 1) % n];
                    let r = [
                        cx(a.x.min(b.x)),
                        cx(a.x.max(b.x)),
                        cy(a.y.min(b.y)),
                        cy(a.y.max(b.y)),
                    ];
                    load += (r[1] - r[0] + 1) as u64 * (r[3] - r[2] + 1) as u64;
                    segs.push((ci as u32, e as u32, r));
                }
            }
            if load > 16 * total as u64 + 4096 && side < span {
                side *= 2.0;
                continue;
            }
            let mut entries = Vec::with_capacity(load as usize);
            for (k, (_, _, r)) in segs.iter().enumerate() {
                for y in r[2]..=r[3] {
                    for x in r[0]..=r[1] {
                        entries.push((x, y, k as u32));
                    }
                }
            }
            entries.sort_unstable();
            return SegmentGrid { segs, entries };
        }
    }

    fn find_meeting(&self, contours: &[&[Point2]]) -> Result<(), LevelHit> {
        let mut start = 0;
        while start < self.entries.len() {
            let (x, y, _) = self.entries[start];
            let mut end = start + 1;
            while end < self.entries.len() && self.entries[end].0 == x && self.entries[end].1 == y {
                end += 1;
            }
            let list = &self.entries[start..end];
            start = end;
            for (k, &(_, _, si)) in list.iter().enumerate() {
                let (ci, ei, ri) = self.segs[si as usize];
                for &(_, _, sj) in &list[k + 1..] {
                    let (cj, ej, rj) = self.segs[sj as usize];
                    // Test each pair once: in the lower-left cell of their common range.
                    if ri[0].max(rj[0]) != x || ri[2].max(rj[2]) != y {
                        continue;
                    }
                    let pi = contours[ci as usize];
                    let pj = contours[cj as usize];
                    let (ci, ei, cj, ej) = (ci as usize, ei as usize, cj as usize, ej as usize);
                    if ci == cj {
                        let n = pi.len();
                        if (ei + 1) % n == ej || (ej + 1) % n == ei {
                            continue; // consecutive: checked separately
                        }
                    }
                    let (a, b) = (pi[ei], pi[(ei + 1) % pi.len()]);
                    let (c, d) = (pj[ej], pj[(ej + 1) % pj.len()]);
                    // Exact box rejection before the predicates.
                    if a.x.max(b.x) < c.x.min(d.x)
                        || c.x.max(d.x) < a.x.min(b.x)
                        || a.y.max(b.y) < c.y.min(d.y)
                        || c.y.max(d.y) < a.y.min(b.y)
                    {
                        continue;
                    }
                    let hit = segment_intersection(a, b, c, d);
                    if hit == SegmentIntersection::Disjoint {
                        continue;
                    }
                    let proper = hit == SegmentIntersection::Proper;
                    let (lo, hi) = if (ci, ei) <= (cj, ej) {
                        ((ci, ei), (cj, ej))
                    } else {
                        ((cj, ej), (ci, ei))
                    };
                    return Err(if ci == cj {
                        (
                            ci,
                            ContourDefect::SelfIntersection {
                                edge: lo.1,
                                other_edge: hi.1,
                                proper,
                            },
                        )
                    } else {
                        (
                            lo.0,
                            ContourDefect::ContoursMeet {
                                edge: lo.1,
                                other_contour: hi.0,
                                other_edge: hi.1,
                                proper,
                            },
                        )
                    });
                }
            }
        }
        Ok(())
    }
}

/// Validates one level's contours in place (the 2D checks of SPEC.md §1); `level` is its index
/// for the errors and repairs.
pub fn validate_level(
    level_index: usize,
    level: &mut Level,
    options: &ValidationOptions,
    repairs: &mut Vec<Repair>,
) -> Result<(), ContourError> {
    let err = |contour: Option<usize>, source: SourceRef, defect| ContourError {
        level: level_index,
        contour,
        source,
        defect,
    };
    // A level without contours is a plane the object does not meet (the PSM reconstructs the
    // levels on either side of it apart); a section without contours is still refused.
    if level.contours.is_empty() {
        return Ok(());
    }
    let mut kept_maps: Vec<Option<Vec<usize>>> = Vec::with_capacity(level.contours.len());
    for (ci, c) in level.contours.iter_mut().enumerate() {
        drop_closing_point_noted(level_index, ci, &c.source, &mut c.points, repairs);
        let n0 = c.points.len();
        match check_contour_2d(&mut c.points, options.fix_repeated) {
            Ok(removed) => {
                if let Some(r) = &removed {
                    report_removals(level_index, ci, &c.source, n0, r, repairs);
                }
                kept_maps.push(removed.map(|r| r.kept));
            }
            Err(d) => return Err(err(Some(ci), c.source.clone(), d)),
        }
    }
    if options.fix_repeated {
        let split = split_keyholes_in(
            level_index,
            &mut level.contours,
            &mut kept_maps,
            repairs,
            |c| (c.points.as_slice(), &c.source),
            key2,
            |c, points| Contour {
                points,
                source: c.source.clone(),
            },
            // The loops keep the contour's order, so they have no repeated consecutive point.
            |pts| check_contour_2d(&mut pts.to_vec(), false).map(|_| ()),
        );
        if let Err((ci, source, d)) = split {
            return Err(err(Some(ci), source, d));
        }
    }
    let views: Vec<&[Point2]> = level.contours.iter().map(|c| c.points.as_slice()).collect();
    check_level_edges(&views).map_err(|(ci, d)| {
        let d = keyhole_or(d, &level.contours[ci].points, key2);
        let d = match d {
            ContourDefect::ContoursMeet {
                edge,
                other_contour,
                other_edge,
                proper,
            } => {
                let other_edge = kept_maps[other_contour]
                    .as_deref()
                    .and_then(|k| k.get(other_edge).copied())
                    .unwrap_or(other_edge);
                ContourDefect::ContoursMeet {
                    edge,
                    other_contour: level.contours[other_contour].source.contour_index,
                    other_edge,
                    proper,
                }
            }
            d => d,
        };
        err(
            Some(ci),
            level.contours[ci].source.clone(),
            d.remap(kept_maps[ci].as_deref()),
        )
    })
}

/// A self-intersection of a contour that has a keyhole cut is reported as the cut (its edges
/// in the contour's current numbering, remapped by the caller like the others).
pub(crate) fn keyhole_or<T: Copy>(
    d: ContourDefect,
    points: &[T],
    key: impl Fn(&T) -> [u64; 3],
) -> ContourDefect {
    match d {
        ContourDefect::SelfIntersection { proper: false, .. } => {
            match keyhole_cut(points, key, false) {
                Some((edge, other_edge)) => ContourDefect::KeyholeCut { edge, other_edge },
                None => d,
            }
        }
        d => d,
    }
}

/// Splits the keyhole contours of a level or section (fix-repeated option): each becomes its
/// loops, in its place, with the same source, and is reported. `kept_maps` (per contour, the
/// as-read index of each vertex, None for the identity) follows. `parts` gives a contour's
/// points and source, `make` a contour of the same kind with other points, `check` the
/// single-contour checks each loop must pass (an error gives the loop's index on the level,
/// the contour's source and the defect with as-read indices; the level is then left partly
/// split, which does not matter: the validation has failed).
#[allow(clippy::too_many_arguments)]
pub(crate) fn split_keyholes_in<C, T: Copy>(
    level_index: usize,
    contours: &mut Vec<C>,
    kept_maps: &mut Vec<Option<Vec<usize>>>,
    repairs: &mut Vec<Repair>,
    parts: impl Fn(&C) -> (&[T], &SourceRef),
    key: impl Fn(&T) -> [u64; 3] + Copy,
    make: impl Fn(&C, Vec<T>) -> C,
    check: impl Fn(&[T]) -> Result<(), ContourDefect>,
) -> Result<(), (usize, SourceRef, ContourDefect)> {
    let mut out = Vec::with_capacity(contours.len());
    let mut maps = Vec::with_capacity(kept_maps.len());
    for (ci, (c, map)) in contours.drain(..).zip(kept_maps.drain(..)).enumerate() {
        let (points, source) = parts(&c);
        let Some((loops, cuts)) = split_keyhole(points, key) else {
            out.push(c);
            maps.push(map);
            continue;
        };
        repairs.push(Repair::SplitKeyhole {
            level: level_index,
            contour: ci,
            source: source.clone(),
            cuts,
            loops: loops.len(),
        });
        let back = |i: usize| map.as_deref().and_then(|m| m.get(i).copied()).unwrap_or(i);
        for l in loops {
            let pts: Vec<T> = l.iter().map(|&i| points[i]).collect();
            let as_read: Vec<usize> = l.iter().map(|&i| back(i)).collect();
            if let Err(d) = check(&pts) {
                return Err((out.len(), source.clone(), d.remap(Some(&as_read))));
            }
            maps.push(Some(as_read));
            out.push(make(&c, pts));
        }
    }
    *contours = out;
    *kept_maps = maps;
    Ok(())
}

/// Records one [`Repair::RemovedSpike`] per spike tip and one [`Repair::RemovedRepeated`] per
/// other original index missing from `removed.kept`, in vertex order.
pub(crate) fn report_removals(
    level: usize,
    contour: usize,
    source: &SourceRef,
    n_orig: usize,
    removed: &Removed,
    repairs: &mut Vec<Repair>,
) {
    let mut is_kept = vec![false; n_orig];
    for &k in &removed.kept {
        if let Some(x) = is_kept.get_mut(k) {
            *x = true;
        }
    }
    let mut tips = removed.spikes.iter().peekable();
    for (vertex, _) in is_kept.iter().enumerate().filter(|(_, k)| !**k) {
        let source = source.clone();
        if tips.next_if(|&&t| t == vertex).is_some() {
            repairs.push(Repair::RemovedSpike {
                level,
                contour,
                source,
                vertex,
            });
        } else {
            repairs.push(Repair::RemovedRepeated {
                level,
                contour,
                source,
                vertex,
            });
        }
    }
}

impl ContourStack {
    /// Validates every level (SPEC.md §1) and the order of the levels (strictly increasing z).
    /// On success returns the repairs made (only with [`ValidationOptions::fix_repeated`]).
    /// The stack is changed only by consented removals.
    pub fn validate(
        &mut self,
        options: &ValidationOptions,
    ) -> Result<ValidationReport, ContourError> {
        let mut repairs = Vec::new();
        for (li, level) in self.levels.iter_mut().enumerate() {
            if let Err(d) = check_value(0, level.z) {
                return Err(ContourError {
                    level: li,
                    contour: None,
                    source: SourceRef::default(),
                    defect: d,
                });
            }
            validate_level(li, level, options, &mut repairs)?;
        }
        for li in 1..self.levels.len() {
            let (previous, z) = (self.levels[li - 1].z, self.levels[li].z);
            if z <= previous {
                return Err(ContourError {
                    level: li,
                    contour: None,
                    source: self.levels[li]
                        .contours
                        .first()
                        .map(|c| c.source.clone())
                        .unwrap_or_default(),
                    defect: ContourDefect::LevelOrder { previous, z },
                });
            }
        }
        Ok(repairs)
    }
}

/// Lexicographically smallest vertex index (exact comparisons).
pub(crate) fn lex_min_index(points: &[Point2]) -> usize {
    let mut best = 0;
    for i in 1..points.len() {
        if lex_cmp2(points[i], points[best]).is_lt() {
            best = i;
        }
    }
    best
}
