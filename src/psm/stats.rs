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

/// Special cases met while building the JVDs (§6.3), by kind, summed over the slabs (see
/// [`crate::psm::jvd::JvdStats`] for each kind's meaning).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct SpecialCases {
    /// Voronoi vertex of level 1 / level 2 on a Voronoi edge of the other (Algorithm 7).
    pub vertex_on_edge: [usize; 2],
    pub vertex_on_vertex_1a2b3c: usize,
    pub vertex_on_vertex_1ab23c: usize,
    pub vertex_on_vertex_aligned: usize,
    pub vertex_on_vertex_more: usize,
    pub nearest_ties: u64,
    pub crossing_ties: u64,
    pub parallel_pairs: u64,
}

impl SpecialCases {
    pub fn add(&mut self, s: &crate::psm::jvd::JvdStats) {
        self.vertex_on_edge[0] += s.vertex_on_edge[0];
        self.vertex_on_edge[1] += s.vertex_on_edge[1];
        self.vertex_on_vertex_1a2b3c += s.vertex_on_vertex_1a2b3c;
        self.vertex_on_vertex_1ab23c += s.vertex_on_vertex_1ab23c;
        self.vertex_on_vertex_aligned += s.vertex_on_vertex_aligned;
        self.vertex_on_vertex_more += s.vertex_on_vertex_more;
        self.nearest_ties += s.nearest_ties;
        self.crossing_ties += s.crossing_ties;
        self.parallel_pairs += s.parallel_pairs;
    }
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

/// How far the surface is from reproducing the (refined) input cross-sections (thesis §6.2:
/// cutting the result with the input planes gives the input back), measured on the output.
/// Forced repairs and T12 bridges cause most departures, but not all: a contour overhanging
/// the next one's can lose contour edges with exact repairs only (README "Known limits").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct CrossSections {
    /// Contour edges (after refinement) that are not surface edges.
    pub contour_edges_missing: usize,
    /// Surface edges lying on an input plane that are not contour edges and do not lie inside
    /// the level's material (both flanking Delone triangles internal).
    pub level_edges_outside: usize,
    /// Internal points (§5.3) that are surface vertices still on their level: the surface
    /// touches the plane inside the contours there (the lifting of §6.2 moves them off it
    /// where it can).
    pub internal_points_on_levels: usize,
    /// Levels with at least one of the above.
    pub levels_affected: usize,
}

/// Mapping groups of the 2DSS, summed over the slabs (all 0 with the 2DSS off).
#[derive(Clone, Debug, Default, Serialize)]
pub struct MappingGroupCounts {
    pub groups: usize,
    pub phi: usize,
    pub filtered: usize,
    /// Contours `[level, contour]` that lost a vertex with the 2DSS rule on (a region mapped to
    /// Φ whose cap could not be built, or a vertex whose only Delone neighbours on the other
    /// level lie in another mapping group): the rule is off in the two slabs beside each, so
    /// there contours join their neighbours as without the 2DSS (`psm::reconstruct_with`).
    pub joined: Vec<[usize; 2]>,
    /// Set when the reconstruction with the 2DSS failed its checks and was redone without it
    /// (`psm::reconstruct_with`): the first failure.
    pub fallback: Option<String>,
}

/// Everything `--stats` reports.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Stats {
    pub levels: usize,
    pub slabs: usize,
    pub contours: usize,
    pub contour_vertices: usize,
    /// Points added by condition 0/1 (midpoints, §5.1), all rounds and levels.
    pub points_condition01: usize,
    /// Points added by condition 2 (orthogonal projections, §5.2).
    pub points_condition2: usize,
    /// Internal points (EVS vertices of a neighbour level, §5.3).
    pub internal_points: usize,
    /// Set when the reconstruction with internal points failed its checks and was redone
    /// without them (`psm::reconstruct_with`): the first failure.
    pub internal_points_fallback: Option<String>,
    /// 2DSS (chapter 3) over all slabs: kept mapping groups, those with Φ on one side (a
    /// contour that ends or starts there), and groups dropped by the filters of §3.3.
    pub mapping_groups: MappingGroupCounts,
    pub tetrahedra: TetCounts,
    pub special_cases: SpecialCases,
    pub elimination: EliminationCounts,
    pub repairs: RepairCounts,
    pub cross_sections: CrossSections,
    pub output_vertices: usize,
    pub output_faces: usize,
    pub shells: Vec<ShellInfo>,
    pub seconds: Seconds,
}
