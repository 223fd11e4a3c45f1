//! Run statistics of a PSM reconstruction (`delone reconstruct --stats FILE` writes them as
//! JSON).

use super::assembly::{RepairCounts, ShellInfo};
use super::elimination::EliminationCounts;
use super::topology::SlabHandles;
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

/// Adds the special-case counters of `$from` into `$to`: a [`SpecialCases`] or a slab's
/// [`crate::psm::jvd::JvdStats`], which name them alike (one list for both sums).
macro_rules! add_special_cases {
    ($to:expr, $from:expr) => {{
        let (to, from) = ($to, $from);
        to.vertex_on_edge[0] += from.vertex_on_edge[0];
        to.vertex_on_edge[1] += from.vertex_on_edge[1];
        to.vertex_on_vertex_1a2b3c += from.vertex_on_vertex_1a2b3c;
        to.vertex_on_vertex_1ab23c += from.vertex_on_vertex_1ab23c;
        to.vertex_on_vertex_aligned += from.vertex_on_vertex_aligned;
        to.vertex_on_vertex_more += from.vertex_on_vertex_more;
        to.nearest_ties += from.nearest_ties;
        to.crossing_ties += from.crossing_ties;
        to.parallel_pairs += from.parallel_pairs;
    }};
}

impl SpecialCases {
    pub fn add(&mut self, s: &crate::psm::jvd::JvdStats) {
        add_special_cases!(self, s);
    }
}

/// Seconds spent per stage. The stages are those of the reconstruction that was kept; when
/// earlier attempts were redone (a contour joined, the fallbacks without the 2DSS or without
/// internal points, see `psm::reconstruct_with`), their time is `earlier_attempts`, and
/// `total` counts it too: `total` is the whole call.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Seconds {
    pub refine: f64,
    pub jvd_and_elimination: f64,
    pub assembly: f64,
    pub check: f64,
    /// Attempts whose result was thrown away (0 when the first attempt was kept).
    pub earlier_attempts: f64,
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
    /// where it can). Not counted: those of the first and last levels whose surface faces all
    /// lie on the level (vertices inside a cap, which lies in the plane anyway).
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

/// A result with handles inside slabs replaced by its redo without Steiner cones
/// (`psm::redo_without_cones`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ConeRedo {
    /// The slabs of the first result that held handles (`[level below, level above]`).
    pub slabs: Vec<[usize; 2]>,
    /// Whether the kept redo had no cone anywhere (else none in `slabs` only).
    pub everywhere: bool,
    /// Whether the kept redo was the last one of `psm::reconstruct_part`, without the internal
    /// points (cones as in the first result; `everywhere` is then false and `slabs` only says
    /// where the handles were).
    pub without_internal_points: bool,
    /// The first result's handles inside slabs and total genus, and the redo's genus.
    pub handles_before: usize,
    pub genus_before: i64,
    pub genus_after: i64,
}

/// What the solid measures, in the input's units (millimetres for an RT Structure Set),
/// computed in f64 for the report only: no decision depends on it.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct Measures {
    /// The mesh's signed volume (outward shells count positive, cavities negative): the
    /// volume of the solid the shells bound.
    pub volume: f64,
    /// The surface area of all shells.
    pub area: f64,
    /// The trapezoid rule on the levels' contour areas (holes subtracted): half the sum of
    /// the areas of two adjacent levels times their spacing, over the pairs of adjacent levels
    /// that both have contours. What a planimetric estimate from the contours alone gives; it
    /// differs from `volume` where the surface is not a ruled band between two contours
    /// (branching, caps, lifted internal points), and a large difference is worth a look.
    pub volume_trapezoid: f64,
}

impl Measures {
    /// The measures of `mesh`, reconstructed from `stack`; `volume` is the signed volume its
    /// check computed (`MeshReport::signed_volume`).
    pub fn of(
        mesh: &crate::mesh::TriMesh,
        volume: f64,
        stack: &crate::contour::ContourStack,
    ) -> Measures {
        let areas: Vec<Option<f64>> = stack.levels.iter().map(level_area).collect();
        let volume_trapezoid = stack
            .levels
            .windows(2)
            .zip(areas.windows(2))
            .filter_map(|(l, a)| Some(0.5 * (a[0]? + a[1]?) * (l[1].z - l[0].z)))
            .sum();
        Measures {
            volume,
            area: mesh.area(),
            volume_trapezoid,
        }
    }
}

/// The area of a level's region (the contours' areas, those at odd nesting depth, the holes,
/// subtracted), None for a level without contours.
fn level_area(level: &crate::contour::Level) -> Option<f64> {
    if level.contours.is_empty() {
        return None;
    }
    let views: Vec<&[crate::predicates::Point2]> =
        level.contours.iter().map(|c| c.points.as_slice()).collect();
    let forest = crate::contour::NestingForest::build(&views);
    Some(
        level
            .contours
            .iter()
            .zip(&forest.nodes)
            .map(|(c, n)| {
                let a = 0.5 * c.signed_area().abs();
                if n.depth % 2 == 0 { a } else { -a }
            })
            .sum(),
    )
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
    /// Of the internal points, those that encroach a contour edge (inside its diametral
    /// circle): branching saddles, EVS vertices between two contours of a neighbour level with
    /// more contours (`PsmOptions::encroaching_internal_points`), counted as candidates.
    pub internal_points_encroaching: usize,
    /// Levels on which the conditions could not be re-established with the encroaching
    /// internal points, which got the non-encroaching ones only.
    pub internal_points_non_encroaching_levels: Vec<usize>,
    /// Set when the reconstruction with the encroaching internal points failed its checks and
    /// was redone with the non-encroaching ones only (`psm::reconstruct_with`): the first
    /// failure.
    pub encroaching_fallback: Option<String>,
    /// Set when the reconstruction with internal points failed its checks and was redone
    /// without them (`psm::reconstruct_with`): the first failure (or failures).
    pub internal_points_fallback: Option<String>,
    /// Set when the reconstruction with rule 2c of `elimination` (T12 in concavities) failed
    /// its checks and was redone without it (`psm::reconstruct_with`): the first failure.
    pub concavity_rule_fallback: Option<String>,
    /// Set when a result with genus was redone without rule 2c and the redo, as many shells
    /// and a lower genus, was kept (`psm::reconstruct_with`): the genus with and without it.
    pub concavity_rule_redo: Option<[i64; 2]>,
    /// Set when the reconstruction without rule 2d of `elimination` (T12 in the band above a
    /// contour's notches) failed its checks and was redone with it (`psm::reconstruct_with`):
    /// the first failure.
    pub band_rule_fallback: Option<String>,
    /// Set when a result with forced repairs was redone with rule 2d and the redo kept
    /// (`psm::reconstruct_with`): the forced places without and with it.
    pub band_rule_redo: Option<[usize; 2]>,
    /// EVS vertices inside a neighbour level's holes that go on into the level (overlap one of
    /// its holes, `level::hole_overlaps`), offered as internal points unless
    /// `PsmOptions::continuing_hole_candidates` is off.
    pub continuing_hole_candidates: usize,
    /// Set when a result refused, or with forced repairs, was redone without those candidates
    /// and the redo kept (`psm::reconstruct_with`): what the first attempt gave.
    pub continuing_holes_redo: Option<String>,
    /// Holes that go through the stack (`level::through_holes`): chains of overlapping holes
    /// from a part's first level to its last, summed over the parts. Each is a tunnel, so the
    /// genus is at least this; a redo of lower genus (without rule 2c, without Steiner cones)
    /// is not kept.
    pub through_holes: usize,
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
    /// The solid's volume and area, and the volume the contours alone suggest.
    pub measures: Measures,
    /// Slabs in which the surface has handles of its own (`psm::topology`): handles closing
    /// between two adjacent levels, from contours that interlock across the slab, a handle
    /// thinner than the spacing, or a forced repair. Empty for most stacks.
    pub slab_handles: Vec<SlabHandles>,
    /// The redos without Steiner cones that were kept (`psm::redo_without_cones`), and the
    /// last redo without the internal points (`psm::reconstruct_part`, after the kept
    /// attempt's own entries), per part of the stack. Their time, and that of redos not kept,
    /// is in `seconds.earlier_attempts`.
    pub cone_redo: Vec<ConeRedo>,
    pub seconds: Seconds,
}

impl Stats {
    /// The sum of the shells' genera.
    pub fn genus(&self) -> i64 {
        self.shells.iter().map(|s| s.genus).sum()
    }

    /// Adds the statistics of another run (a separate part of the stack, see
    /// `psm::reconstruct_with`): counts and seconds summed, shells and joined contours
    /// appended, the first fallback reason kept. `levels`, `shells` and the output counts are
    /// the caller's to set for the whole.
    pub fn merge(&mut self, o: &Stats) {
        self.levels += o.levels;
        self.slabs += o.slabs;
        self.contours += o.contours;
        self.contour_vertices += o.contour_vertices;
        self.points_condition01 += o.points_condition01;
        self.points_condition2 += o.points_condition2;
        self.internal_points += o.internal_points;
        self.internal_points_encroaching += o.internal_points_encroaching;
        self.internal_points_non_encroaching_levels
            .extend_from_slice(&o.internal_points_non_encroaching_levels);
        if self.encroaching_fallback.is_none() {
            self.encroaching_fallback = o.encroaching_fallback.clone();
        }
        if self.internal_points_fallback.is_none() {
            self.internal_points_fallback = o.internal_points_fallback.clone();
        }
        if self.concavity_rule_redo.is_none() {
            self.concavity_rule_redo = o.concavity_rule_redo;
        }
        if self.concavity_rule_fallback.is_none() {
            self.concavity_rule_fallback = o.concavity_rule_fallback.clone();
        }
        if self.band_rule_fallback.is_none() {
            self.band_rule_fallback = o.band_rule_fallback.clone();
        }
        if self.band_rule_redo.is_none() {
            self.band_rule_redo = o.band_rule_redo;
        }
        self.continuing_hole_candidates += o.continuing_hole_candidates;
        self.through_holes += o.through_holes;
        if self.continuing_holes_redo.is_none() {
            self.continuing_holes_redo = o.continuing_holes_redo.clone();
        }
        let (m, n) = (&mut self.mapping_groups, &o.mapping_groups);
        m.groups += n.groups;
        m.phi += n.phi;
        m.filtered += n.filtered;
        m.joined.extend(&n.joined);
        if m.fallback.is_none() {
            m.fallback = n.fallback.clone();
        }
        self.tetrahedra.t1 += o.tetrahedra.t1;
        self.tetrahedra.t2 += o.tetrahedra.t2;
        self.tetrahedra.t12 += o.tetrahedra.t12;
        add_special_cases!(&mut self.special_cases, &o.special_cases);
        self.elimination.add(&o.elimination);
        self.repairs.add(&o.repairs);
        let (c, d) = (&mut self.cross_sections, &o.cross_sections);
        c.contour_edges_missing += d.contour_edges_missing;
        c.level_edges_outside += d.level_edges_outside;
        c.internal_points_on_levels += d.internal_points_on_levels;
        c.levels_affected += d.levels_affected;
        self.output_vertices += o.output_vertices;
        self.output_faces += o.output_faces;
        self.shells.extend(o.shells.iter().cloned());
        self.slab_handles.extend(&o.slab_handles);
        self.cone_redo.extend(o.cone_redo.iter().cloned());
        let (s, t) = (&mut self.seconds, &o.seconds);
        s.refine += t.refine;
        s.jvd_and_elimination += t.jvd_and_elimination;
        s.assembly += t.assembly;
        s.check += t.check;
        s.earlier_attempts += t.earlier_attempts;
        s.total += t.total;
    }
}
