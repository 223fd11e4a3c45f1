//! Run statistics of a PSM reconstruction (`delone reconstruct --stats FILE` writes them as
//! JSON).

use super::assembly::{RepairCounts, ShellInfo};
use super::elimination::EliminationCounts;
use serde::Serialize;

/// Tetrahedra of the Joint Voronoi Diagrams (JVD), by type (§5.4).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct TetCounts {
    pub t1: usize,
    pub t2: usize,
    pub t12: usize,
}

/// Special cases met while building the JVDs (§6.3), by kind.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct SpecialCases {
    /// A Voronoi vertex of one level equidistant from two or more vertices of the other level
    /// (the Voronoi vertex vs Voronoi edge / vertex cases, Algorithms 7–12).
    pub vertex_ties: usize,
    /// Five or more co-spherical points met around a T12 chain.
    pub chain_ties: usize,
    /// Tetrahedra of zero volume (four coplanar points, e.g. repeated vertices across levels).
    pub flat_tetrahedra: usize,
}

/// Seconds spent per stage.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Seconds {
    pub refine: f64,
    pub jvd_and_elimination: f64,
    pub assembly: f64,
    pub check: f64,
    pub total: f64,
}

/// Everything `--stats` reports.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Stats {
    pub levels: usize,
    pub slabs: usize,
    pub contours: usize,
    pub contour_vertices: usize,
    /// Points added by condition 0/1 (midpoints, §5.1).
    pub points_condition01: usize,
    /// Points added by condition 2 (orthogonal projections, §5.2).
    pub points_condition2: usize,
    /// Internal points (EVS vertices of a neighbour level, §5.3).
    pub internal_points: usize,
    pub tetrahedra: TetCounts,
    pub special_cases: SpecialCases,
    pub elimination: EliminationCounts,
    pub repairs: RepairCounts,
    pub output_vertices: usize,
    pub output_faces: usize,
    pub shells: Vec<ShellInfo>,
    pub seconds: Seconds,
}
