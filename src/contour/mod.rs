//! Contours, levels and stacks (SPEC.md §1, thesis §2.1, §3.1).
//!
//! A *contour* is a closed, simple, planar polygon with at least three distinct vertices (the
//! closing vertex is not repeated). A *level* is the set of contours on one plane. The PSM
//! (polyhedral surface method) takes a [`ContourStack`] of parallel levels normalised to planes
//! z = const; the ISM (implicit surface method) takes [`CrossSections`] on arbitrary planes.
//!
//! What this module adds to the plain data types:
//!
//! * [`validate`] — exact validation with typed errors ([`ContourDefect`], [`ContourError`]):
//!   fewer than 3 distinct vertices, non-finite or out-of-range coordinates, repeated
//!   consecutive points (an error unless the caller consents to their removal, and then every
//!   removal is reported as a [`Repair`]), zero area, self-intersection, two contours of one
//!   level crossing or touching, non-planar contours and contours off their section's plane.
//!   Every decision is a sign of [`crate::predicates`]; a uniform grid filter keeps the
//!   intersection search near-linear.
//! * [`forest`] — the nesting forest of a level (thesis §3.1, "contour orientation and
//!   inclusion calculation"): depth, parent, children, solid regions SR (an outer wall minus its
//!   direct holes) and non-solid regions NSR (a hole minus the islands directly inside it), and
//!   the orientation normalisation of SPEC.md §1: outer walls (even depth) counter-clockwise
//!   seen from +z, inner walls (odd depth) clockwise, so the material lies to the left of every
//!   directed edge. (The thesis' §3.1 says "to the right" and then "external walls CCW", which
//!   contradict each other; SPEC.md fixes the left-hand rule.)
//! * [`sections`] — the 3D checks of contours on arbitrary planes and the conversions
//!   [`CrossSections`] ↔ [`ContourStack`].
//!
//! Design choices where the issue is silent:
//! * Validation does not reorder or drop anything; the only changes it may make are the
//!   removals of repeated consecutive points and of zero-width spikes' tips, with consent,
//!   each reported.
//! * Two levels with the same z, or levels out of increasing z order, are refused
//!   ([`ContourDefect::LevelOrder`]): readers sort levels by z before validating. A level
//!   without contours is valid in a stack (a plane the object does not meet; readers report
//!   it, the PSM reconstructs the levels on either side of it apart); a section without
//!   contours is refused ([`ContourDefect::EmptyLevel`]).
//! * "Zero area" means all vertices collinear. A polygon whose vertices are not collinear but
//!   whose signed area is zero (a figure eight) is self-intersecting and reported as such.

use crate::predicates::{Point2, Point3};
use std::path::PathBuf;

pub mod forest;
pub mod sections;
pub mod validate;

pub use forest::{
    Location, NestingForest, NestingNode, Region, contour_orientation, point_in_contour,
};
pub use sections::{Planarity, SectionFrame, StackConversion};
pub use validate::{
    CLOSE_LEVELS_RATIO, ContourDefect, ContourError, Repair, ValidationOptions, ValidationReport,
    close_levels, drop_closing_point,
};

/// Index of a contour within its level (or section): a `u32` newtype, as every id of the crate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct ContourId(pub u32);

impl ContourId {
    /// The id as a `usize` index.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Where a contour came from, for error messages: file, 1-based line of its first point (when
/// the format has lines), and its index in the file's own numbering.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SourceRef {
    pub file: Option<PathBuf>,
    pub line: Option<usize>,
    /// Index of the contour in the file (0-based, in file order).
    pub contour_index: usize,
}

/// A closed simple polygon on a plane z = const (the level's). The closing vertex is not
/// repeated.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Contour {
    pub points: Vec<Point2>,
    pub source: SourceRef,
}

impl Contour {
    /// Twice the signed area by the shoelace formula, in f64: for output and statistics only
    /// (the exact orientation is [`contour_orientation`]).
    pub fn signed_area(&self) -> f64 {
        forest::signed_area_f64(&self.points)
    }
}

/// All contours on one plane z = `z`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Level {
    pub z: f64,
    pub contours: Vec<Contour>,
}

/// Parallel levels, sorted by increasing z (what the PSM takes).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ContourStack {
    pub levels: Vec<Level>,
}

impl ContourStack {
    /// Total number of contours.
    pub fn contour_count(&self) -> usize {
        self.levels.iter().map(|l| l.contours.len()).sum()
    }
    /// Total number of vertices.
    pub fn point_count(&self) -> usize {
        self.levels
            .iter()
            .flat_map(|l| &l.contours)
            .map(|c| c.points.len())
            .sum()
    }
}

/// A plane through `origin` with normal `normal` (not necessarily unit length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub origin: Point3,
    pub normal: Point3,
}

/// A closed planar polygon on an arbitrary plane (what the ISM takes).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarContour {
    pub plane: Plane,
    pub points: Vec<Point3>,
    pub source: SourceRef,
}

/// Contours on arbitrary planes, grouped by plane.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct CrossSections {
    pub sections: Vec<Section>,
}

impl CrossSections {
    /// Total number of contours.
    pub fn contour_count(&self) -> usize {
        self.sections.iter().map(|s| s.contours.len()).sum()
    }
    /// Total number of vertices.
    pub fn point_count(&self) -> usize {
        self.sections
            .iter()
            .flat_map(|s| &s.contours)
            .map(|c| c.points.len())
            .sum()
    }
}

/// The contours of one plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    pub plane: Plane,
    pub contours: Vec<PlanarContour>,
}
