//! Contours, levels and stacks (SPEC.md §1, thesis §2.1, §3.1).
//!
//! STUB written by the integrator: the data types below are the contract shared by `io`, `psm`
//! and `ism`; the contour issue fills in validation, orientation and the nesting forest.

use crate::predicates::{Point2, Point3};
use std::path::PathBuf;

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

/// The contours of one plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    pub plane: Plane,
    pub contours: Vec<PlanarContour>,
}
