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
//! Every dropped group is returned with its reason ([`Similarity::filtered`]): nothing is
//! dropped silently. After the filters every contour of both levels is in exactly one kept
//! group (checked).

use crate::predicates::Point2;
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
    /// Non-solid Φ groups kept as tiles (§3.3.1 rule 2), by index into `groups`, with the
    /// coverage ratio; those with coverage below `1 − threshold` are the "partial" ones.
    pub tiled: Vec<(usize, f64)>,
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

/// The 2DSS of two adjacent levels: mapping groups, Φ groups, filters §3.3.1 and §3.3.2.
pub fn mapping_groups(
    lower: LevelShape<'_>,
    upper: LevelShape<'_>,
    threshold: f64,
) -> Result<Similarity, SimilarityError> {
    let _ = (lower, upper, threshold);
    todo!()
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
    let _ = (a, b);
    todo!()
}
