//! The polyhedral surface method (PSM; SPEC.md §4, thesis chapters 3, 5, 6): Boissonnat–Geiger,
//! improved.
//!
//! Abbreviations (the thesis's): 2DSS — 2D shape similarity (§3); IVS / EVS — internal /
//! external Voronoi skeleton (§5.3.1); JVD — Joint Voronoi Diagram (§5.4); T1 / T2 / T12 —
//! tetrahedra with a base triangle on level 1 / on level 2 / with one Delone edge on each level;
//! IR / ER — internal / external region of a level.
//!
//! Submodules and who writes them:
//! * `similarity` — 2DSS: mapping groups between adjacent levels (§3); a contour mapped to Φ
//!   is capped, not joined, and no tetrahedron joins two groups (`elimination`, rule 0;
//!   [`PsmOptions`]).
//! * `conditions` — conditions 0/1 and 2 (§5.1, §5.2, §6.1).
//! * `skeleton` — Voronoi skeletons and internal points (§5.3, Algorithm 6).
//! * `jvd` — the Joint Voronoi Diagram of a slab, special cases included (§5.4, §6.3).
//! * `elimination` — elimination of tetrahedra (§5.5, §6.4).
//! * `assembly` — the whole stack into closed manifold shells (§6.2, §11.2).
//! * `level` — the common refinement of a level shared by its two slabs (§11.2.3).
//! * `pipeline` (this file's [`reconstruct`]) and `stats` — the run and its statistics.
//! * `slab` — one slab's JVD tetrahedra in the numbering of `elimination` and `assembly`.
//! * `topology` — handles of the output that close within one slab (a diagnostic, `--stats`).
//!
//! The pipeline: every level is refined once, for both of its slabs (`level`); every slab's
//! JVD is built and eliminated independently, in parallel (`rayon`); the kept tetrahedra of all
//! slabs form one complex whose boundary is the surface (`assembly`), repaired where
//! non-manifold, with internal points lifted to the slabs' mid-planes; the mesh is checked
//! before it is returned.

pub mod assembly;
pub mod conditions;
pub mod elimination;
pub mod jvd;
pub mod level;
pub mod similarity;
pub mod skeleton;
pub mod slab;
pub mod stats;
pub mod topology;

use crate::contour::{ContourStack, Level};
use crate::mesh::TriMesh;
use crate::predicates::{Point3, bits3};
use assembly::{CTet, Complex, RepairCounts};
use elimination::Fate;
use jvd::JvdError;
use level::{LevelBuilder, LevelError, RefinedLevel, VertexKind};
use rayon::prelude::*;
use slab::TetKind;
use stats::{CrossSections, Stats};

/// The hash maps and sets of the PSM, keyed by ids (vertex, triangle, tetrahedron) that it
/// made itself: foldhash's fixed state (deterministic, unseeded) instead of the standard
/// SipHash with a random seed, which was about 5 % of a 1e6-point run. No result depends on
/// their iteration order (the meshes are the same byte for byte).
pub type FastMap<K, V> = std::collections::HashMap<K, V, foldhash::fast::FixedState>;
/// See [`FastMap`].
pub type FastSet<K> = std::collections::HashSet<K, foldhash::fast::FixedState>;
use FastSet as HashSet;
use std::time::Instant;

/// Why a reconstruction failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PsmError {
    #[error("the PSM needs at least two levels with contours (got {0})")]
    TooFewLevels(usize),
    /// A level with contours whose neighbours (or the stack's end) have none: between planes
    /// the object does not meet, it has no other level to be joined to.
    #[error(
        "level {index} (z = {z}) has contours, but the levels beside it have none: the PSM \
         joins consecutive levels with contours and has nothing to join this one to"
    )]
    IsolatedLevel { index: usize, z: f64 },
    #[error("levels are not sorted by strictly increasing z (level {index}: z = {z})")]
    UnsortedLevels { index: usize, z: f64 },
    #[error(transparent)]
    Level(#[from] LevelError),
    #[error(transparent)]
    Jvd(#[from] JvdError),
    #[error("invalid contours: {0}")]
    Contours(#[from] crate::contour::ContourError),
    #[error("the reconstructed mesh fails the check: {0}")]
    Check(String),
    /// An input contour vertex is not on the surface (its region kept no tetrahedron, or the
    /// repairs buried it): level and contour index in the stack, and the whole message.
    #[error("the reconstructed mesh fails the check: {what}")]
    LostVertex {
        level: usize,
        contour: usize,
        what: String,
    },
    #[error("the 2DSS overlap threshold must be in (0, 0.5) (0 turns the 2DSS off), got {0}")]
    Threshold(f64),
    #[error("2DSS of slab {slab} (levels {slab} and {}): {source}", slab + 1)]
    Similarity {
        slab: usize,
        source: similarity::SimilarityError,
    },
}

/// Stages reported to a progress callback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Refine,
    Slabs,
    Assembly,
}

/// A progress callback: `(stage, done, total)`.
pub type Progress<'a> = &'a (dyn Fn(Stage, usize, usize) + Sync);

/// The result of a reconstruction.
#[derive(Clone, Debug)]
pub struct Reconstruction {
    pub mesh: TriMesh,
    /// `mesh::check(&mesh)`, run before returning (it is ok).
    pub report: crate::mesh::MeshReport,
    pub stats: Stats,
    /// The refined levels (the input contours with the points added by the conditions).
    pub levels: Vec<RefinedLevel>,
}

/// Options of [`reconstruct_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsmOptions {
    /// The 2DSS overlap threshold (`similarity::mapping_groups`, in (0, 0.5)): two regions of
    /// adjacent levels belong to one mapping group when their projections overlap by at least
    /// this fraction of the smaller one's area; a contour whose group has Φ on the other side
    /// is capped there, not joined, and no tetrahedron joins two groups (`elimination`, rule
    /// 0). `None`: no 2DSS, every contour may join any.
    pub overlap_threshold: Option<f64>,
    /// The internal points of Algorithm 6 (§5.3): the EVS vertices of each level's neighbours
    /// that fall inside its material. `false`: none, as in the fallback of
    /// [`reconstruct_with`].
    pub internal_points: bool,
    /// With the internal points, also the branching candidates that encroach a contour edge
    /// (lie inside the diametral circle of one): EVS vertices between two contours of a
    /// neighbour level with more contours than this one (`skeleton::evs_points_split`,
    /// `skeleton::add_internal_points_bridging`), level by level where the conditions can be
    /// re-established with them. They are the saddle points of branchings whose contours lie
    /// far apart for their size; the contour edges they encroach are split by condition 2.
    /// `false`: the non-encroaching candidates only, as in the first fallback of
    /// [`reconstruct_with`].
    pub encroaching_internal_points: bool,
    /// Rule 2c of `elimination`: a T12 filling part of a concavity (its JVD vertex outside
    /// both its contour edges, inside the convex hull of one of their contours) is eliminated.
    /// `false`: the thesis's rules alone, as in the fallbacks of [`reconstruct_with`] (a
    /// result refused with the rule, or with more handles than without it).
    pub concavity_rule: bool,
    /// Rule 2d of `elimination` (T12 in the band above a contour's notches).
    pub band_rule: BandRule,
    /// The EVS vertices inside a neighbour level's holes are offered to a level as internal
    /// points also where that hole goes on into the level (overlaps one of its holes,
    /// `level::hole_overlaps`: a slanted wall, not a floor), and on a capped level they are
    /// floors where the neighbour has more holes. `false`: not those of holes that go on, and
    /// those of holes that overlap none of the level's holes are floors (one point per cluster
    /// of them, raised on a capped level, lifted elsewhere), as in the redo of
    /// [`reconstruct_with`].
    pub continuing_hole_candidates: bool,
    /// A result with handles closing inside slabs, built with internal points, is made once
    /// more without them, and the redo kept when it has fewer such handles
    /// ([`reconstruct_with`]; `stats.cone_redo`). `false`: no such redo.
    pub internal_points_handle_redo: bool,
}

/// When rule 2d of `elimination` applies ([`PsmOptions::band_rule`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BandRule {
    /// Never: the thesis's rule 2 alone.
    Never,
    /// A second attempt (the default): where the result without the rule is refused, or needs
    /// forced repairs at one contour vertex in a hundred or more, the stack is reconstructed
    /// with it, and that result kept when it is accepted and better ([`reconstruct_with`]).
    Fallback,
    /// In every slab of the attempt.
    Always,
}

impl PsmOptions {
    /// These options without the internal points (nor, then, the encroaching ones).
    fn without_internal_points(self) -> PsmOptions {
        PsmOptions {
            internal_points: false,
            encroaching_internal_points: false,
            ..self
        }
    }
}

impl Default for PsmOptions {
    fn default() -> Self {
        PsmOptions {
            overlap_threshold: Some(similarity::DEFAULT_THRESHOLD),
            internal_points: true,
            encroaching_internal_points: true,
            concavity_rule: true,
            band_rule: BandRule::Fallback,
            continuing_hole_candidates: true,
            internal_points_handle_redo: true,
        }
    }
}

/// Reconstructs the closed surface of a stack of parallel contours (levels sorted by z), with
/// the default [`PsmOptions`].
///
/// The stack is validated and oriented first (`ContourStack::prepare`: outer walls
/// counter-clockwise, holes clockwise, by nesting depth); a readers' stack is already, and this
/// is then a no-op check.
pub fn reconstruct(
    stack: &ContourStack,
    progress: Option<Progress>,
) -> Result<Reconstruction, PsmError> {
    reconstruct_with(stack, progress, &PsmOptions::default())
}

/// [`reconstruct`] with options.
///
/// With the 2DSS on, a region mapped to Φ whose cap cannot be built loses its contour's
/// vertices, and a vertex whose Delone neighbours on the other level all lie in another
/// mapping group loses its tetrahedra (a typed [`PsmError::LostVertex`] naming the contour):
/// rule 0 is then turned off
/// in the two slabs beside that contour (which joins it to its neighbours, as without the
/// 2DSS, and keeps the rule everywhere else) and the stack reconstructed again, up to
/// [`MAX_JOINED`] contours, listed in `stats.mapping_groups.joined`. If the result
/// still fails its checks after rule 0 acted, or the 2DSS itself fails on a slab, the stack is
/// reconstructed without the 2DSS (for every slab), and the first failure is kept in
/// `stats.mapping_groups.fallback`; if that fails too, its error names both. The CLI prints
/// both lists.
///
/// Then, if the result still fails its checks (or loses a contour vertex) and encroaching
/// internal points were inserted ([`PsmOptions::encroaching_internal_points`]), the stack is
/// reconstructed once more, as above, with the non-encroaching ones only; the first failure is
/// kept in `stats.encroaching_fallback` (a CLI note). Last, if that fails too and the levels
/// got internal points, the stack is reconstructed once more without them
/// ([`PsmOptions::internal_points`]); the failures are kept in
/// `stats.internal_points_fallback` (the CLI prints a note), and if that fails too its error
/// names them all. Why: an internal point is an EVS vertex, and a densely sampled contour whose
/// coordinates are rounded (an RT structure set at 0.001 mm, 2,000 points a contour) has
/// thousands of flat notches whose EVS vertices lie far out from the contour; inserted into the
/// neighbouring levels and lifted, they leave places no repair makes manifold (the RT probe's
/// sphere, 9 levels × 2,000 points: 11 non-manifold vertices with them, a clean mesh without).
///
/// Rule 2c of `elimination` ([`PsmOptions::concavity_rule`]; T12 tetrahedra filling part of a
/// concavity) can take away the only tetrahedra that keep a contour vertex on the surface, or
/// open places the repairs close with a handle. So: if every attempt above fails with it, all
/// of them are made again without it (`stats.concavity_rule_fallback` keeps the first
/// failure); and a result of genus > 0 in which the rule acted is reconstructed once more
/// without it, the redo kept when it has as many shells and a lower genus
/// (`stats.concavity_rule_redo`). The CLI notes both. Then the redo without Steiner cones
/// (`redo_without_cones`) runs on the kept result, with the kept result's options.
///
/// Neither redo goes below the genus the holes force: a chain of holes whose interiors overlap
/// from level to level, from the part's first level to its last, is a tunnel
/// (`level::through_holes`, exact; `stats.through_holes`), and a redo of lower genus than
/// their number is not kept (a turned octagonal tube shifted over two levels came out closed,
/// genus 0, from the redo without rule 2c: `scripts/topology_sweep`).
///
/// Rule 2d of `elimination` ([`PsmOptions::band_rule`]; T12 tetrahedra above a rough
/// contour's notches) is, by default, a second attempt made on each part (`reconstruct_part`)
/// when all of the above is refused or needed forced repairs at one contour vertex in a
/// hundred or more (`stats.band_rule_fallback`, `stats.band_rule_redo`); where it is refused
/// with the rule too, once more with the rule and without the internal points
/// (`stats.internal_points_fallback`).
///
/// Holes that go on from one level to the next ([`PsmOptions::continuing_hole_candidates`]):
/// by default every EVS vertex of a neighbour's hole inside a level's material is offered to it
/// as an internal point (the floor of a hole that ends there). Where the hole goes on, shifted
/// by more than its width, or jumps elsewhere, those points belong to a slanted wall, and the
/// result had forced repairs or was refused (a tube shifted over two levels, a hole jumping
/// A → B → A: sweep of `scripts/topology_sweep`). So a part refused, or with forced repairs,
/// whose stack has holes on two adjacent levels is redone (everything above once more) without
/// the EVS vertices of the neighbour's holes that overlap one of the level's holes
/// (`level::hole_overlaps`, exact), those of the holes that overlap none becoming floors (one
/// point per cluster: a regular polygon's Voronoi vertices are a cluster of rounded points,
/// which the lifting cannot all move); the redo is kept when the first attempt was refused, or
/// when it has fewer forced places and no more outer shells (of positive volume: a closed
/// bubble may appear) (`stats.continuing_holes_redo`, a CLI note).
///
/// Last ([`PsmOptions::internal_points_handle_redo`]), a part whose result still has handles
/// closing inside slabs and was built with internal points is made once more, all of the
/// above, without them, and the redo kept by the rule of the redo without cones
/// (`reconstruct_part`; `stats.cone_redo`, a CLI note).
pub fn reconstruct_with(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
) -> Result<Reconstruction, PsmError> {
    if let Some(t) = options.overlap_threshold
        && !(t > 0.0 && t < 0.5)
    {
        return Err(PsmError::Threshold(t));
    }
    let mut r = if stack.levels.iter().any(|l| l.contours.is_empty()) {
        reconstruct_runs(stack, progress, options)?
    } else {
        reconstruct_part(stack, progress, options, 0)?
    };
    r.stats.measures = stats::Measures::of(&r.mesh, r.report.signed_volume, stack);
    Ok(r)
}

/// [`reconstruct_with`] on a stack whose levels all have contours: `stack` is the part of a
/// larger stack that starts at its level `offset`, and errors name the larger stack's levels.
/// With [`BandRule::Fallback`]: the attempts of [`reconstruct_rules`] without rule 2d, then,
/// if they are refused or needed forced repairs at one contour vertex in a hundred or more,
/// once with it (the default rules and the redos of a result with genus, but not the whole
/// chain of fallbacks without rule 2c or the internal points: on the noisy 200 × 2500 torso
/// of `benches/psm_stack.py` none of those was accepted with the rule, and they took 280 s of
/// a 351 s refusal; only where the attempt with the rule is refused too, one more with it and
/// without the internal points); a refusal without the rule takes the result with it
/// (`stats.band_rule_fallback` keeps the first failure), and a result with forced repairs
/// takes it when it has fewer forced places, no more shells (the 2DSS keeps unmapped contours
/// apart with or without the rule; an extra shell without it is the repairs'), no higher genus
/// and no more contour edges off the surface (`stats.band_rule_redo`: the forced places
/// without and with the rule).
///
/// Last, a result that still has handles closing inside slabs (`stats.slab_handles`) and was
/// built with internal points is made once more, all of the above, without them (a lifted EVS
/// vertex can pinch a slab's surface into a handle the repairs keep: a smooth blob cut by 60
/// planes, `scripts/organic_probe`); the redo is kept by the rule of the redo without cones
/// (fewer handles inside slabs, as many shells, a genus lower by at least as much, not below
/// `stats.through_holes`) and recorded in `stats.cone_redo` (`without_internal_points`).
fn reconstruct_part(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    offset: usize,
) -> Result<Reconstruction, PsmError> {
    let t0 = Instant::now();
    let first = reconstruct_part_holes(stack, progress, options, offset)?;
    if !options.internal_points_handle_redo
        || !options.internal_points
        || first.stats.internal_points == 0
    {
        return Ok(first);
    }
    let h1 = slab_handle_count(&first);
    if h1 == 0 {
        return Ok(first);
    }
    let bare = options.without_internal_points();
    let mut kept = match reconstruct_part_holes(stack, progress, &bare, offset) {
        Ok(mut r) if handle_redo_acceptable(&first, &r) => {
            let genus_after = r.stats.genus();
            r.stats.cone_redo.push(stats::ConeRedo {
                slabs: first.stats.slab_handles.iter().map(|s| s.levels).collect(),
                everywhere: false,
                without_internal_points: true,
                handles_before: h1 as usize,
                genus_before: first.stats.genus(),
                genus_after,
            });
            r
        }
        _ => first,
    };
    charge_earlier_attempts(&mut kept.stats, t0);
    Ok(kept)
}

/// [`reconstruct_part`] up to its last redo, the one without the internal points: the attempts
/// of [`reconstruct_part_band`], and the redo without the continuing hole candidates.
fn reconstruct_part_holes(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    offset: usize,
) -> Result<Reconstruction, PsmError> {
    let t0 = Instant::now();
    let first = reconstruct_part_band(stack, progress, options, offset);
    if !options.continuing_hole_candidates || !options.internal_points || !holes_go_on(stack) {
        return first;
    }
    let forced = |r: &Reconstruction| r.stats.repairs.forced_places;
    // Outer shells (a cavity the redo closes off is not a part capped on its own).
    let outer = |r: &Reconstruction| r.stats.shells.iter().filter(|s| s.volume > 0.0).count();
    match &first {
        Ok(r) if forced(r) > 0 => {}
        Err(PsmError::Check(_) | PsmError::LostVertex { .. }) => {}
        _ => return first,
    }
    let off = PsmOptions {
        continuing_hole_candidates: false,
        ..*options
    };
    let alt = reconstruct_part_band(stack, progress, &off, offset);
    let (mut kept, why) = match (first, alt) {
        (Err(e), Ok(alt)) => (alt, format!("refused: {e}")),
        (Ok(r), Ok(alt)) if forced(&alt) < forced(&r) && outer(&alt) <= outer(&r) => {
            let why = format!(
                "{} forced place(s), {} without them",
                forced(&r),
                forced(&alt)
            );
            (alt, why)
        }
        (Ok(mut r), _) => {
            charge_earlier_attempts(&mut r.stats, t0);
            return Ok(r);
        }
        (Err(e), Err(_)) => return Err(e),
    };
    kept.stats.continuing_holes_redo = Some(why);
    charge_earlier_attempts(&mut kept.stats, t0);
    Ok(kept)
}

/// Whether two adjacent levels of `stack` both have holes (contours at odd nesting depth), so
/// that a hole may go on from one to the other.
fn holes_go_on(stack: &ContourStack) -> bool {
    let has_hole = |l: &crate::contour::Level| {
        l.contours.len() > 1 && {
            let polys: Vec<Vec<crate::predicates::Point2>> =
                l.contours.iter().map(|c| c.points.clone()).collect();
            level::nesting_depths(&polys).iter().any(|d| d % 2 == 1)
        }
    };
    let holes: Vec<bool> = stack.levels.iter().map(has_hole).collect();
    holes.windows(2).any(|w| w[0] && w[1])
}

/// [`reconstruct_part`] up to its redo without the continuing hole candidates: the attempts
/// without and with rule 2d.
fn reconstruct_part_band(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    offset: usize,
) -> Result<Reconstruction, PsmError> {
    if options.band_rule != BandRule::Fallback {
        return reconstruct_rules(stack, progress, options, offset, true);
    }
    let t0 = Instant::now();
    let without = PsmOptions {
        band_rule: BandRule::Never,
        ..*options
    };
    let with = PsmOptions {
        band_rule: BandRule::Always,
        ..*options
    };
    let forced = |r: &Reconstruction| r.stats.repairs.forced_places;
    let mut r = match reconstruct_rules(stack, progress, &without, offset, true) {
        Err(e @ (PsmError::Check(_) | PsmError::LostVertex { .. })) => {
            // Refused without the rule (after all its fallbacks): with it, then, if that is
            // refused too, with it and without the internal points (the one fallback of the
            // attempts without the rule that is made again here; the bottom of a blob sliced
            // from a mesh, its second level reaching far beyond the first, was refused both
            // ways otherwise).
            let with_rule = match reconstruct_rules(stack, progress, &with, offset, false) {
                Err(e2 @ (PsmError::Check(_) | PsmError::LostVertex { .. }))
                    if options.internal_points =>
                {
                    after_fallback(
                        reconstruct_rules(
                            stack,
                            progress,
                            &with.without_internal_points(),
                            offset,
                            false,
                        ),
                        e2,
                        "with the internal points too",
                        |s, why| s.internal_points_fallback = Some(why),
                    )
                }
                other => other,
            };
            after_fallback(
                with_rule,
                e,
                "without rule 2d (T12 in the band above a contour's notches)",
                |s, why| s.band_rule_fallback = Some(why),
            )?
        }
        Err(e) => return Err(e),
        // Worth a second attempt where the repairs acted at more than one contour vertex in a
        // hundred (the rough contours rule 2d is for; "BODY" has 35 forced places for 51,846
        // vertices and gains nothing from it, at three times the time).
        Ok(r) if forced(&r) > 0 && 100 * forced(&r) >= r.stats.contour_vertices => {
            match reconstruct_rules(stack, progress, &with, offset, false) {
                Ok(mut alt)
                    if forced(&alt) < forced(&r)
                        && alt.stats.shells.len() <= r.stats.shells.len()
                        && alt.stats.genus() <= r.stats.genus()
                        && alt.stats.cross_sections.contour_edges_missing
                            <= r.stats.cross_sections.contour_edges_missing =>
                {
                    alt.stats.band_rule_redo = Some([forced(&r), forced(&alt)]);
                    alt
                }
                _ => r,
            }
        }
        Ok(r) => return Ok(r),
    };
    charge_earlier_attempts(&mut r.stats, t0);
    Ok(r)
}

/// The time since `t0`, when attempts before the kept one ran since then: `seconds.total`
/// becomes all of it, and `seconds.earlier_attempts` all but the kept attempt's own share.
fn charge_earlier_attempts(stats: &mut Stats, t0: Instant) {
    let all = t0.elapsed().as_secs_f64();
    let s = &mut stats.seconds;
    s.earlier_attempts = (all - (s.total - s.earlier_attempts)).max(0.0);
    s.total = all;
}

/// [`reconstruct_part`] with rule 2d as `options` say: the fallbacks of the 2DSS, those of
/// rule 2c and of the internal points when `fallbacks`, the redos of a result with genus
/// (without rule 2c, without Steiner cones).
fn reconstruct_rules(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    offset: usize,
    fallbacks: bool,
) -> Result<Reconstruction, PsmError> {
    let t0 = Instant::now();
    let mut r = match reconstruct_fallbacks(stack, progress, options, offset, &[], fallbacks) {
        Ok(r) => r,
        // Rule 2c can take away the only tetrahedra that keep a contour vertex on the surface
        // or a place manifold: the thesis's rules alone are tried before giving up.
        Err(e @ (PsmError::Check(_) | PsmError::LostVertex { .. }))
            if fallbacks && options.concavity_rule =>
        {
            let without = PsmOptions {
                concavity_rule: false,
                ..*options
            };
            after_fallback(
                reconstruct_fallbacks(stack, progress, &without, offset, &[], true),
                e,
                "with rule 2c (T12 in concavities) too",
                |s, why| s.concavity_rule_fallback = Some(why),
            )?
        }
        Err(e) => return Err(e),
    };
    // Rule 2c can open places that the repairs close with a handle: a result with genus is
    // redone with the thesis's rules alone, and the redo kept when it has as many shells and a
    // lower genus.
    let genus = |r: &Reconstruction| r.stats.genus();
    let mut opts = *options;
    let mut redone = false;
    if opts.concavity_rule && genus(&r) > 0 && r.stats.elimination.t12_outside > 0 {
        redone = true;
        let off = PsmOptions {
            concavity_rule: false,
            ..opts
        };
        if let Ok(mut alt) = reconstruct_fallbacks(stack, progress, &off, offset, &[], fallbacks)
            && alt.stats.shells.len() == r.stats.shells.len()
            && genus(&alt) < genus(&r)
            && genus(&alt) >= r.stats.through_holes as i64
        {
            alt.stats.concavity_rule_redo = Some([genus(&r), genus(&alt)]);
            r = alt;
            opts = off;
        }
    }
    if !r.stats.slab_handles.is_empty() {
        redone = true;
        r = redo_without_cones(stack, progress, &opts, offset, r);
    }
    // `total` is the kept attempt's; when attempts were redone (each leaves its trace in the
    // statistics), the rest of the time went to them.
    let st = &r.stats;
    if redone
        || st.internal_points_fallback.is_some()
        || st.encroaching_fallback.is_some()
        || st.concavity_rule_fallback.is_some()
        || st.mapping_groups.fallback.is_some()
        || !st.mapping_groups.joined.is_empty()
    {
        charge_earlier_attempts(&mut r.stats, t0);
    }
    Ok(r)
}

/// The handles of a result that close inside one slab (`stats.slab_handles`).
fn slab_handle_count(r: &Reconstruction) -> i64 {
    r.stats.slab_handles.iter().map(|s| s.handles as i64).sum()
}

/// Whether `redo` may replace `first`, which has handles inside slabs (the redos without cones
/// and without the internal points): fewer such handles, as many shells, a genus lower by at
/// least as many as it lost, and not below the holes that go through the stack.
fn handle_redo_acceptable(first: &Reconstruction, redo: &Reconstruction) -> bool {
    let (h1, h) = (slab_handle_count(first), slab_handle_count(redo));
    let (g1, g) = (first.stats.genus(), redo.stats.genus());
    h < h1
        && redo.stats.shells.len() == first.stats.shells.len()
        && g + (h1 - h) <= g1
        && g >= first.stats.through_holes as i64
}

/// A result with handles inside slabs (`stats.slab_handles`), redone without Steiner cones:
/// most such handles come from a cone that joins two kept runs the solid already joins
/// elsewhere. Two redos: no cone in those slabs, and no cone at all (their places go to the
/// T12 bridges and forced repairs instead). A redo is acceptable when it has fewer handles
/// inside slabs, as many shells, and a genus lower by at least as much (the handles removed
/// were those); of the acceptable ones the one of lowest genus, then fewest forced places,
/// then fewest departures from the cross-sections is kept, recorded in `stats.cone_redo`.
/// Otherwise the first result stands.
fn redo_without_cones(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    offset: usize,
    first: Reconstruction,
) -> Reconstruction {
    let genus = |r: &Reconstruction| r.stats.genus();
    let departures = |r: &Reconstruction| {
        let c = &r.stats.cross_sections;
        c.contour_edges_missing + c.level_edges_outside + c.internal_points_on_levels
    };
    let flagged: Vec<u32> = first
        .stats
        .slab_handles
        .iter()
        .map(|s| (s.levels[0] - offset) as u32)
        .collect();
    let all: Vec<u32> = (0..stack.levels.len().saturating_sub(1) as u32).collect();
    let (h1, g1) = (slab_handle_count(&first), genus(&first));
    let mut best: Option<(Reconstruction, bool)> = None;
    // When every slab is flagged (a two-level stack), the second redo would be the first.
    let redos = if flagged == all {
        vec![(flagged, false)]
    } else {
        vec![(flagged, false), (all, true)]
    };
    // The redos are independent: run at the same time (the progress bar follows the first),
    // then weighed in order, so the choice is the same as one after the other.
    let results: Vec<(Result<Reconstruction, PsmError>, bool)> = redos
        .into_par_iter()
        .enumerate()
        .map(|(k, (slabs, everywhere))| {
            let progress = if k == 0 { progress } else { None };
            let r = reconstruct_fallbacks(stack, progress, options, offset, &slabs, true);
            (r, everywhere)
        })
        .collect();
    for (r, everywhere) in results {
        let Ok(r) = r else {
            continue;
        };
        if !handle_redo_acceptable(&first, &r) {
            continue;
        }
        let key = |r: &Reconstruction| (genus(r), r.stats.repairs.forced_places, departures(r));
        if best.as_ref().is_none_or(|(b, _)| key(&r) < key(b)) {
            best = Some((r, everywhere));
        }
    }
    match best {
        Some((mut r, everywhere)) => {
            let genus_after = genus(&r);
            r.stats.cone_redo.push(stats::ConeRedo {
                slabs: first.stats.slab_handles.iter().map(|s| s.levels).collect(),
                everywhere,
                without_internal_points: false,
                handles_before: h1 as usize,
                genus_before: g1,
                genus_after,
            });
            r
        }
        None => first,
    }
}

/// [`reconstruct_part`] without its time keeping and its redo; no Steiner cone in the slabs
/// `no_cones` (lower levels, numbered in `stack`); the fallback without internal points only
/// with `fallbacks`.
fn reconstruct_fallbacks(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    offset: usize,
    no_cones: &[u32],
    fallbacks: bool,
) -> Result<Reconstruction, PsmError> {
    let mut internal = InternalCount::default();
    let mut e = match reconstruct_2dss(stack, progress, options, offset, no_cones, &mut internal) {
        Ok(r) => return Ok(r),
        Err(e) => e,
    };
    let refused = |e: &PsmError| matches!(e, PsmError::Check(_) | PsmError::LostVertex { .. });
    if fallbacks
        && options.internal_points
        && options.encroaching_internal_points
        && internal.encroaching > 0
        && refused(&e)
    {
        let fewer = PsmOptions {
            encroaching_internal_points: false,
            ..*options
        };
        match after_fallback(
            reconstruct_2dss(stack, progress, &fewer, offset, no_cones, &mut internal),
            e,
            "with the encroaching internal points too",
            |s, why| s.encroaching_fallback = Some(why),
        ) {
            Ok(r) => return Ok(r),
            Err(e2) => e = e2,
        }
    }
    if !(fallbacks && options.internal_points && internal.points > 0 && refused(&e)) {
        return Err(e);
    }
    let without = options.without_internal_points();
    after_fallback(
        reconstruct_2dss(stack, progress, &without, offset, no_cones, &mut internal),
        e,
        "with the internal points too",
        |s, why| s.internal_points_fallback = Some(why),
    )
}

/// A stack with levels without contours (planes the object does not meet): the runs of
/// consecutive levels with contours are reconstructed apart, each closed by its own caps, and
/// their shells put together (they lie between different empty planes, so they are disjoint;
/// the whole is checked again). A run of a single level cannot be reconstructed (nothing to
/// join it to): refused with its z. Statistics are summed; `levels` counts the empty levels
/// too, level indices (`mapping_groups.joined`) are the stack's.
fn reconstruct_runs(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
) -> Result<Reconstruction, PsmError> {
    let t0 = Instant::now();
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    let mut start = None;
    for (i, l) in stack.levels.iter().enumerate() {
        match (l.contours.is_empty(), start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                runs.push(s..i);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        runs.push(s..stack.levels.len());
    }
    if runs.is_empty() {
        return Err(PsmError::TooFewLevels(0));
    }
    // Each part checks its own order; the order across the empty levels is checked here.
    for (i, w) in stack.levels.windows(2).enumerate() {
        if !(w[1].z > w[0].z) {
            return Err(PsmError::UnsortedLevels {
                index: i + 1,
                z: w[1].z,
            });
        }
    }
    if let Some(r) = runs.iter().find(|r| r.len() == 1) {
        return Err(PsmError::IsolatedLevel {
            index: r.start,
            z: stack.levels[r.start].z,
        });
    }
    let mut mesh = TriMesh::default();
    let mut stats = Stats::default();
    let mut levels = Vec::new();
    for r in runs {
        let sub = ContourStack {
            levels: stack.levels[r.clone()].to_vec(),
        };
        let mut one = reconstruct_part(&sub, progress, options, r.start)?;
        mesh.append(&one.mesh);
        for j in &mut one.stats.mapping_groups.joined {
            j[0] += r.start;
        }
        stats.merge(&one.stats);
        levels.append(&mut one.levels);
    }
    let t_check = Instant::now();
    let report = crate::mesh::require_ok(&mesh).map_err(|e| PsmError::Check(e.to_string()))?;
    stats.levels = stack.levels.len();
    stats.shells = assembly::shells(&report);
    stats.output_vertices = mesh.vertices.len();
    stats.output_faces = mesh.triangles.len();
    stats.seconds.check += t_check.elapsed().as_secs_f64();
    stats.seconds.total = t0.elapsed().as_secs_f64();
    Ok(Reconstruction {
        mesh,
        report,
        stats,
        levels,
    })
}

/// The outcome of a fallback run after the failure `first`: a success keeps `first` in its
/// statistics (`record`); a failed check names both failures (`first_was`: how the first run
/// differed, "with the internal points too").
fn after_fallback(
    second: Result<Reconstruction, PsmError>,
    first: PsmError,
    first_was: &str,
    record: impl FnOnce(&mut Stats, String),
) -> Result<Reconstruction, PsmError> {
    match second {
        Ok(mut r) => {
            record(&mut r.stats, first.to_string());
            Ok(r)
        }
        Err(PsmError::Check(s) | PsmError::LostVertex { what: s, .. }) => {
            Err(PsmError::Check(format!("{s}; {first_was}: {first}")))
        }
        Err(other) => Err(other),
    }
}

/// [`reconstruct_part`] up to the fallback without internal points; `internal` receives the
/// number of internal points of the last attempt.
fn reconstruct_2dss(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    offset: usize,
    no_cones: &[u32],
    internal: &mut InternalCount,
) -> Result<Reconstruction, PsmError> {
    let mut unmapped = 0;
    // Contours of `stack` (its own level indices) exempt from rule 0.
    let mut joined: Vec<[usize; 2]> = Vec::new();
    let once = |opts: &PsmOptions,
                joined: &[[usize; 2]],
                unmapped: &mut usize,
                internal: &mut InternalCount| {
        reconstruct_once(
            stack, progress, opts, joined, offset, no_cones, unmapped, internal,
        )
    };
    let e = loop {
        match once(options, &joined, &mut unmapped, internal) {
            Ok(mut r) => {
                r.stats.mapping_groups.joined = joined;
                return Ok(r);
            }
            Err(PsmError::LostVertex { level, contour, .. })
                if options.overlap_threshold.is_some()
                    && unmapped > 0
                    && joined.len() < MAX_JOINED
                    && !joined.contains(&[level - offset, contour]) =>
            {
                joined.push([level - offset, contour]);
            }
            Err(e) => break e,
        }
    };
    let two_dss = matches!(e, PsmError::Similarity { .. })
        || matches!(e, PsmError::Check(_) | PsmError::LostVertex { .. }) && unmapped > 0;
    if options.overlap_threshold.is_none() || !two_dss {
        return Err(e);
    }
    let off = PsmOptions {
        overlap_threshold: None,
        ..*options
    };
    after_fallback(
        once(&off, &[], &mut unmapped, internal),
        e,
        "with the 2DSS mapping groups too",
        |s, why| s.mapping_groups.fallback = Some(why),
    )
}

/// The internal points of an attempt (`reconstruct_once`), and of them the encroaching ones.
#[derive(Clone, Copy, Debug, Default)]
struct InternalCount {
    points: usize,
    encroaching: usize,
}

/// How many contours [`reconstruct_with`] exempts from the 2DSS rule one by one before it
/// reconstructs without the 2DSS.
pub const MAX_JOINED: usize = 4;

/// One reconstruction; rule 0 is off in the slabs beside the contours `joined`
/// (`[level, contour]`);
/// `unmapped` receives the number of tetrahedra eliminated by rule 0, `internal` the number
/// of internal points. Errors give level `i` of `stack` as `i + level_offset` (see
/// [`reconstruct_part`]).
#[allow(clippy::too_many_arguments)]
fn reconstruct_once(
    stack: &ContourStack,
    progress: Option<Progress>,
    options: &PsmOptions,
    joined: &[[usize; 2]],
    level_offset: usize,
    no_cones: &[u32],
    unmapped: &mut usize,
    internal: &mut InternalCount,
) -> Result<Reconstruction, PsmError> {
    let t0 = Instant::now();
    let mut prepared = stack.clone();
    let (forests, _) = prepared
        .prepare(&crate::contour::ValidationOptions::default())
        .map_err(|mut e| {
            e.level += level_offset;
            e
        })?;
    let stack = &prepared;
    let report = |s: Stage, d: usize, n: usize| {
        if let Some(p) = progress {
            p(s, d, n)
        }
    };
    for (i, w) in stack.levels.windows(2).enumerate() {
        if !(w[1].z > w[0].z) {
            return Err(PsmError::UnsortedLevels {
                index: i + 1 + level_offset,
                z: w[1].z,
            });
        }
    }
    let nonempty = stack
        .levels
        .iter()
        .filter(|l| !l.contours.is_empty())
        .count();
    if nonempty < 2 {
        return Err(PsmError::TooFewLevels(nonempty));
    }
    let mut stats = Stats {
        levels: stack.levels.len(),
        contours: stack.levels.iter().map(|l| l.contours.len()).sum(),
        contour_vertices: stack
            .levels
            .iter()
            .flat_map(|l| &l.contours)
            .map(|c| c.points.len())
            .sum(),
        ..Stats::default()
    };
    // 1. Conditions on every level.
    let nl = stack.levels.len();
    report(Stage::Refine, 0, 3 * nl);
    let mut builders: Vec<LevelBuilder> = stack
        .levels
        .par_iter()
        .map(|l| -> Result<LevelBuilder, PsmError> {
            let mut b = LevelBuilder::new(l)?;
            if !l.contours.is_empty() {
                b.satisfy_conditions()?;
            }
            Ok(b)
        })
        .collect::<Result<_, PsmError>>()?;
    report(Stage::Refine, nl, 3 * nl);
    // 2. EVS vertices; 3. internal points from both neighbours, conditions again.
    let evs: Vec<level::EvsVertices> = builders
        .par_iter()
        .map(|b| {
            if b.contours.is_empty() {
                Ok(level::EvsVertices::default())
            } else {
                b.evs_vertices()
            }
        })
        .collect::<Result<_, LevelError>>()?;
    report(Stage::Refine, 2 * nl, 3 * nl);
    let has_contours: Vec<bool> = stack
        .levels
        .iter()
        .map(|l| !l.contours.is_empty())
        .collect();
    stats.through_holes = level::through_holes(&evs, &has_contours);
    let continuing = std::sync::atomic::AtomicUsize::new(0);
    builders
        .par_iter_mut()
        .enumerate()
        .try_for_each(|(i, b)| -> Result<(), PsmError> {
            if b.contours.is_empty() {
                return Ok(());
            }
            // The EVS vertices of each neighbour; those between two of its contours may encroach
            // where it has more contours than this level (a branching: their saddle points).
            let empty = |j: usize| stack.levels.get(j).is_none_or(|l| l.contours.is_empty());
            let capped = i == 0 || empty(i - 1) || empty(i + 1);
            let neighbours: Vec<(&level::EvsVertices, usize)> = [i.wrapping_sub(1), i + 1]
                .into_iter()
                .filter_map(|j| evs.get(j).map(|e| (e, stack.levels[j].contours.len())))
                .collect();
            let c = level::Candidates::gather(
                &evs[i],
                stack.levels[i].contours.len(),
                &neighbours,
                capped,
                options.continuing_hole_candidates,
            );
            continuing.fetch_add(c.continuing, std::sync::atomic::Ordering::Relaxed);
            if options.internal_points {
                b.add_internal_points(
                    &c.candidates,
                    &c.bridging,
                    &c.holes,
                    options.encroaching_internal_points,
                )?;
            }
            Ok(())
        })?;
    stats.continuing_hole_candidates = continuing.into_inner();
    for (i, b) in builders.iter().enumerate() {
        stats.points_condition01 += b.counts.condition01;
        stats.points_condition2 += b.counts.condition2;
        stats.internal_points += b.counts.internal;
        stats.internal_points_encroaching += b.counts.encroaching;
        if b.counts.all_refused {
            stats
                .internal_points_non_encroaching_levels
                .push(i + level_offset);
        }
    }
    *internal = InternalCount {
        points: stats.internal_points,
        encroaching: stats.internal_points_encroaching,
    };
    let levels: Vec<RefinedLevel> = builders
        .par_iter()
        .map(|b| b.snapshot())
        .collect::<Result<_, LevelError>>()?;
    drop(builders);
    report(Stage::Refine, 3 * nl, 3 * nl);
    let t1 = Instant::now();
    stats.seconds.refine = (t1 - t0).as_secs_f64();

    // 4. Slabs: JVD and elimination, in parallel.
    let slab_ids: Vec<usize> = (0..nl - 1)
        .filter(|&i| !levels[i].triangles.is_empty() && !levels[i + 1].triangles.is_empty())
        .collect();
    stats.slabs = slab_ids.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let slabs: Vec<_> = slab_ids
        .par_iter()
        .map(|&i| -> Result<_, PsmError> {
            let sim =
                match options.overlap_threshold {
                    Some(t) => Some(similarity::of_slab(stack, &forests, i, t).map_err(
                        |source| PsmError::Similarity {
                            slab: i + level_offset,
                            source,
                        },
                    )?),
                    None => None,
                };
            // Rule 0 is off in the two slabs beside a contour that lost a vertex with it.
            let exempt = joined.iter().any(|&[l, _]| l == i || l == i + 1);
            let phi = sim
                .as_ref()
                .filter(|_| !exempt)
                .map(|s| phi_vertices(s, &levels[i], &levels[i + 1]));
            let (tets, jc) = slab::build(&levels[i], &levels[i + 1])?;
            let (fates, ec) = elimination::eliminate(
                &levels[i],
                &levels[i + 1],
                &tets,
                phi.as_ref(),
                options.concavity_rule,
                options.band_rule == BandRule::Always,
            );
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            report(Stage::Slabs, d, slab_ids.len());
            let mg = sim.map_or(stats::MappingGroupCounts::default(), |s| {
                stats::MappingGroupCounts {
                    groups: s.groups.len(),
                    phi: s.groups.iter().filter(|g| g.phi().is_some()).count(),
                    filtered: s.filtered.len(),
                    ..Default::default()
                }
            });
            Ok((i, tets, fates, jc, ec, mg))
        })
        .collect::<Result<_, PsmError>>()?;
    *unmapped = slabs.iter().map(|s| s.4.unmapped + s.4.cross_group).sum();
    let t2 = Instant::now();
    stats.seconds.jvd_and_elimination = (t2 - t1).as_secs_f64();

    // 5. The complex.
    report(Stage::Assembly, 0, 1);
    let mut offset = Vec::with_capacity(nl + 1);
    offset.push(0u32);
    for l in &levels {
        offset.push(offset[offset.len() - 1] + l.points.len() as u32);
    }
    let mut positions = Vec::with_capacity(offset[nl] as usize);
    let mut vertex_level = Vec::with_capacity(offset[nl] as usize);
    let mut vertex_internal = Vec::with_capacity(offset[nl] as usize);
    for (li, l) in levels.iter().enumerate() {
        for (p, k) in l.points.iter().zip(&l.kinds) {
            positions.push(p.lift(l.z));
            vertex_level.push(li as u32);
            vertex_internal.push(*k == VertexKind::Internal);
        }
    }
    let saddles: Vec<u32> = levels
        .iter()
        .enumerate()
        .flat_map(|(li, l)| {
            let o = offset[li];
            l.saddles.iter().map(move |&v| o + v)
        })
        .collect();
    let total: usize = slabs.iter().map(|s| s.1.len()).sum();
    for (_, _, _, jc, ec, mg) in &slabs {
        stats.mapping_groups.groups += mg.groups;
        stats.mapping_groups.phi += mg.phi;
        stats.mapping_groups.filtered += mg.filtered;
        stats.tetrahedra.t1 += jc.t1;
        stats.tetrahedra.t2 += jc.t2;
        stats.tetrahedra.t12 += jc.t12;
        stats.special_cases.add(jc);
        stats.elimination.add(ec);
    }
    // The complex's arrays are filled in parallel, straight into their memory (tens of
    // millions of tetrahedra on a large stack: a serial push loop was mostly page faults);
    // each slab lists its T1 by base triangle on the level below it and its T2 on the level
    // above, to link the face adjacency across the levels.
    let mut starts: Vec<usize> = Vec::with_capacity(slabs.len() + 1);
    starts.push(0);
    for sl in &slabs {
        starts.push(starts[starts.len() - 1] + sl.1.len());
    }
    let locate = |g: usize| -> (usize, usize) {
        let k = starts.partition_point(|&s| s <= g) - 1;
        (k, g - starts[k])
    };
    let (mut ctets, mut nb): (Vec<CTet>, Vec<[u32; 4]>) = (Vec::new(), Vec::new());
    (0..total)
        .into_par_iter()
        .with_min_len(1 << 14)
        .map(|g| {
            let (k, j) = locate(g);
            let (i, tets, fates, ..) = &slabs[k];
            let (t, f) = (&tets[j], fates[j]);
            let n1 = levels[*i].points.len() as u32;
            let (o1, o2) = (offset[*i], offset[*i + 1]);
            let t0 = starts[k] as u32;
            let ct = CTet {
                v: t.v.map(|x| if x < n1 { o1 + x } else { o2 + (x - n1) }),
                kind: t.kind,
                fate: f,
                slab: *i as u32,
                kept: f == Fate::Kept,
                repaired: false,
            };
            (ct, t.nb.map(|m| if m == slab::NO_TET { m } else { t0 + m }))
        })
        .unzip_into_vecs(&mut ctets, &mut nb);
    type Bases = Vec<(u32, u32, u8)>;
    let listed: Vec<(usize, Bases, Bases)> = slabs
        .par_iter()
        .zip(&starts)
        .map(|((i, tets, ..), &t0)| {
            let n1 = levels[*i].points.len() as u32;
            let (mut over, mut under) = (Vec::new(), Vec::new());
            for (k, t) in tets.iter().enumerate() {
                let id = (t0 + k) as u32;
                match t.kind {
                    TetKind::T1 => {
                        let apex = t.v.iter().position(|&x| x >= n1).unwrap_or(0);
                        over.push((t.base, id, apex as u8));
                    }
                    TetKind::T2 => {
                        let apex = t.v.iter().position(|&x| x < n1).unwrap_or(0);
                        under.push((t.base, id, apex as u8));
                    }
                    TetKind::T12 => {}
                }
            }
            (*i, over, under)
        })
        .collect();
    drop(slabs);
    // Per level and triangle: the T2 of the slab below and the T1 of the slab above on it.
    let mut under: Vec<Bases> = vec![Vec::new(); nl];
    let mut over: Vec<Bases> = vec![Vec::new(); nl];
    for (i, o, u) in listed {
        over[i] = o;
        under[i + 1] = u;
    }
    let links: Vec<Vec<(u32, u8, u32, u8)>> = levels
        .par_iter()
        .enumerate()
        .map(|(li, l)| {
            if under[li].is_empty() || over[li].is_empty() {
                return Vec::new();
            }
            let mut by_tri = vec![(u32::MAX, 0u8); l.triangles.len()];
            for &(t, id, slot) in &under[li] {
                by_tri[t as usize] = (id, slot);
            }
            over[li]
                .iter()
                .filter_map(|&(t, id, slot)| {
                    let (other, oslot) = by_tri[t as usize];
                    (other != u32::MAX).then_some((id, slot, other, oslot))
                })
                .collect()
        })
        .collect();
    drop((under, over));
    for (id, slot, other, oslot) in links.into_iter().flatten() {
        nb[id as usize][slot as usize] = other;
        nb[other as usize][oslot as usize] = id;
    }
    let mut cx = Complex {
        positions,
        vertex_level,
        vertex_internal,
        saddles,
        level_z: levels.iter().map(|l| l.z).collect(),
        tets: ctets,
        nb,
        restructured: false,
        touched: Vec::new(),
        no_cone_slabs: no_cones.to_vec(),
    };
    let mut rc = RepairCounts::default();
    let internal: Vec<Vec<[u32; 3]>> = levels
        .iter()
        .enumerate()
        .map(|(li, l)| {
            l.triangles
                .iter()
                .zip(&l.internal)
                .filter(|(_, inside)| **inside)
                .map(|(t, _)| t.map(|x| offset[li] + x))
                .collect()
        })
        .collect();
    cx.cap_islands(&internal, &mut rc);
    cx.raise_internal_points(&mut rc);
    cx.repair(&mut rc);
    cx.lift_internal_points(&mut rc);
    debug_assert!(
        !cx.restructured || cx.adjacency_is_consistent(),
        "face adjacency out of date after the Steiner cones / island caps"
    );
    let faces = cx.boundary();
    stats.cross_sections = cross_sections(&levels, &offset, &cx.positions, &faces);
    let mesh = assembly::to_mesh(&cx.positions, &faces);
    stats.repairs = rc;
    stats.output_vertices = mesh.vertices.len();
    stats.output_faces = mesh.triangles.len();
    let t3 = Instant::now();
    stats.seconds.assembly = (t3 - t2).as_secs_f64();
    report(Stage::Assembly, 1, 1);

    let report = crate::mesh::require_ok(&mesh).map_err(|e| {
        PsmError::Check(format!(
            "{e}{} (repairs: {})",
            defect_places(&mesh, e.report(), &stack.levels, level_offset),
            serde_json::to_string(&stats.repairs).unwrap_or_default()
        ))
    })?;
    // Nothing dropped silently: every input contour vertex must be a surface vertex (a contour
    // whose region got no kept tetrahedron on either side would vanish).
    let mut on_mesh: Vec<[u64; 3]> = mesh.vertices.iter().map(|p| bits3(p.x, p.y, p.z)).collect();
    on_mesh.par_sort_unstable();
    for (li, l) in stack.levels.iter().enumerate() {
        for (ci, c) in l.contours.iter().enumerate() {
            if let Some((vi, p)) = c
                .points
                .iter()
                .enumerate()
                .find(|(_, p)| on_mesh.binary_search(&bits3(p.x, p.y, l.z)).is_err())
            {
                return Err(PsmError::LostVertex {
                    level: li + level_offset,
                    contour: ci,
                    what: format!(
                        "level {} (z = {}), contour {ci} (input contour {}): vertex {vi} ({}, \
                         {}) is not on the surface (its region kept no tetrahedron, or the \
                         repairs buried it; repairs: {})",
                        li + level_offset,
                        l.z,
                        c.source.contour_index,
                        p.x,
                        p.y,
                        serde_json::to_string(&stats.repairs).unwrap_or_default()
                    ),
                });
            }
        }
    }
    stats.shells = assembly::shells(&report);
    let level_z: Vec<f64> = stack.levels.iter().map(|l| l.z).collect();
    let genus = stats.genus();
    stats.slab_handles = topology::slab_handles_of_genus(&mesh, &level_z, level_offset, genus);
    let t4 = Instant::now();
    stats.seconds.check = (t4 - t3).as_secs_f64();
    stats.seconds.total = (t4 - t0).as_secs_f64();
    Ok(Reconstruction {
        mesh,
        report,
        stats,
        levels,
    })
}

use elimination::NO_GROUP;

/// What rule 0 of the elimination needs of the slab's 2DSS: the vertices of its levels in
/// regions mapped to Φ (the vertices of the Φ groups' contours, and of the internal triangles
/// face-connected across non-contour edges to a triangle with such a vertex — the regions those
/// contours bound), and every vertex's solid mapping group.
fn phi_vertices(
    sim: &similarity::Similarity,
    lo: &RefinedLevel,
    hi: &RefinedLevel,
) -> elimination::PhiVertices {
    // Φ: one label for the Φ groups' contours; groups: each solid group's index.
    let phi = || sim.groups.iter().filter(|m| m.phi().is_some());
    let mark = |lv: &RefinedLevel, contours: &mut dyn Iterator<Item = usize>| -> Vec<bool> {
        let mut of_contour = vec![NO_GROUP; lv.contours.len()];
        for c in contours {
            if let Some(x) = of_contour.get_mut(c) {
                *x = 0;
            }
        }
        if of_contour.iter().all(|&x| x == NO_GROUP) {
            return vec![false; lv.points.len()];
        }
        region_labels(lv, &of_contour)
            .into_iter()
            .map(|x| x != NO_GROUP)
            .collect()
    };
    // With one solid group no tetrahedron can join two: no labels (the usual slab).
    let solid = sim
        .groups
        .iter()
        .filter(|m| m.kind == similarity::RegionKind::Solid)
        .count();
    let groups = |lv: &RefinedLevel, lower: bool| -> Vec<u32> {
        if solid < 2 {
            return Vec::new();
        }
        let mut of_contour = vec![NO_GROUP; lv.contours.len()];
        for (gi, m) in sim.groups.iter().enumerate() {
            if m.kind != similarity::RegionKind::Solid {
                continue;
            }
            for &c in if lower { &m.lower } else { &m.upper } {
                if let Some(x) = of_contour.get_mut(c) {
                    *x = gi as u32;
                }
            }
        }
        region_labels(lv, &of_contour)
    };
    elimination::PhiVertices {
        lower: mark(lo, &mut phi().flat_map(|m| m.lower.iter().copied())),
        upper: mark(hi, &mut phi().flat_map(|m| m.upper.iter().copied())),
        lower_group: groups(lo, true),
        upper_group: groups(hi, false),
    }
}

/// Per vertex of a level, the label of its region: a contour vertex has its contour's label
/// (`of_contour`, [`NO_GROUP`] for none); every other vertex of an internal triangle that is
/// face-connected across non-contour edges to an internal triangle with a labelled vertex gets
/// that triangle's label (an internal triangle joins vertices of one region only, so the
/// flood stays in the region of the contours it started from).
fn region_labels(lv: &RefinedLevel, of_contour: &[u32]) -> Vec<u32> {
    let mut g: Vec<u32> = lv
        .vertex_contour
        .iter()
        .map(|&k| {
            if k == level::NO_CONTOUR {
                NO_GROUP
            } else {
                of_contour.get(k as usize).copied().unwrap_or(NO_GROUP)
            }
        })
        .collect();
    let mut tri_group = vec![NO_GROUP; lv.triangles.len()];
    let mut stack: Vec<usize> = Vec::new();
    for (t, tri) in lv.triangles.iter().enumerate() {
        if let Some(&x) = tri
            .iter()
            .map(|&v| &g[v as usize])
            .find(|&&x| x != NO_GROUP)
            && lv.internal[t]
        {
            tri_group[t] = x;
            stack.push(t);
        }
    }
    while let Some(t) = stack.pop() {
        let tri = lv.triangles[t];
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if lv.is_contour_edge(a, b) {
                continue;
            }
            if let Some(&o) = lv.edge_tri.get(&(b, a))
                && lv.internal[o as usize]
                && tri_group[o as usize] == NO_GROUP
            {
                tri_group[o as usize] = tri_group[t];
                stack.push(o as usize);
            }
        }
    }
    for (tri, &x) in lv.triangles.iter().zip(&tri_group) {
        for &v in tri {
            if x != NO_GROUP && g[v as usize] == NO_GROUP {
                g[v as usize] = x;
            }
        }
    }
    g
}

/// The surface's cross-sections against the refined levels (see [`CrossSections`]), read off
/// the boundary `faces` of the complex (vertex ids: level `li`'s vertex `k` is `offset[li] + k`;
/// Steiner points come after the last level). Combinatorial: an edge lies on a level when both
/// ends are vertices of that level still at its height (not lifted), and whether it lies inside
/// the material is the level's exact classification of the Delone triangles flanking it.
fn cross_sections(
    levels: &[RefinedLevel],
    offset: &[u32],
    positions: &[Point3],
    faces: &[[u32; 3]],
) -> CrossSections {
    let nl = levels.len();
    let level_of = |x: u32| -> Option<usize> {
        let li = offset.partition_point(|&o| o <= x).checked_sub(1)?;
        (li < nl && positions[x as usize].z == levels[li].z).then_some(li)
    };
    // Undirected surface edges lying on a level, as local ids, per level.
    let mut on_level: Vec<HashSet<(u32, u32)>> = vec![HashSet::default(); nl];
    for f in faces {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            if let (Some(la), Some(lb)) = (level_of(a), level_of(b))
                && la == lb
            {
                let (x, y) = (a - offset[la], b - offset[la]);
                on_level[la].insert((x.min(y), x.max(y)));
            }
        }
    }
    // Vertices of a face that does not lie on one level.
    let mut off_level = HashSet::default();
    for f in faces {
        let l = level_of(f[0]);
        if l.is_none() || f[1..].iter().any(|&x| level_of(x) != l) {
            off_level.extend(f.iter().copied());
        }
    }
    // Internal points on the surface and still at their level's height, per level; on the
    // first and last levels not those whose faces all lie on the level: they are vertices
    // inside the cap, whose plane the surface contains there by design.
    let mut touching = vec![0usize; nl];
    let mut seen = HashSet::default();
    for &x in faces.iter().flatten() {
        if let Some(li) = level_of(x)
            && levels[li].kinds[(x - offset[li]) as usize] == VertexKind::Internal
            && ((li != 0 && li + 1 != nl) || off_level.contains(&x))
            && seen.insert(x)
        {
            touching[li] += 1;
        }
    }
    let mut cs = CrossSections::default();
    for (li, lv) in levels.iter().enumerate() {
        let is_contour = |a: u32, b: u32| lv.is_contour_edge(a, b);
        let missing = lv
            .contour_edges
            .iter()
            .filter(|&&(a, b)| !on_level[li].contains(&(a.min(b), a.max(b))))
            .count();
        let inside = |a: u32, b: u32| {
            [(a, b), (b, a)]
                .iter()
                .all(|e| lv.edge_tri.get(e).is_some_and(|&t| lv.internal[t as usize]))
        };
        let outside = on_level[li]
            .iter()
            .filter(|&&(a, b)| !is_contour(a, b) && !inside(a, b))
            .count();
        cs.contour_edges_missing += missing;
        cs.level_edges_outside += outside;
        cs.internal_points_on_levels += touching[li];
        cs.levels_affected += usize::from(missing + outside + touching[li] > 0);
    }
    cs
}

/// Where the first defects of a failed mesh check lie, for the error message: up to three
/// non-manifold vertices (or ends of non-manifold or boundary edges, or corners of
/// self-intersecting faces) with their coordinates and the input level they are on (or the two
/// levels they lie between: Steiner and lifted points). Empty when the report names none.
/// `levels` are those of a part starting at the stack's level `offset`.
fn defect_places(
    mesh: &TriMesh,
    r: &crate::mesh::MeshReport,
    levels: &[Level],
    offset: usize,
) -> String {
    let mut vs: Vec<u32> = r.non_manifold_vertices.iter().map(|v| v.0).collect();
    vs.extend(r.non_manifold_edges.iter().map(|e| e[0].0));
    vs.extend(r.boundary_edges.iter().map(|e| e[0].0));
    vs.extend(r.inconsistent_edges.iter().map(|e| e[0].0));
    vs.extend(
        r.self_intersections
            .iter()
            .filter_map(|p| mesh.triangles.get(p[0].0 as usize).map(|t| t[0])),
    );
    let mut seen = HashSet::default();
    let places: Vec<String> = vs
        .into_iter()
        .filter(|v| seen.insert(*v))
        .filter_map(|v| mesh.vertices.get(v as usize))
        .take(3)
        .map(|p| {
            let at = match levels.iter().position(|l| l.z == p.z) {
                Some(li) => format!("on level {}", li + offset),
                None => {
                    let above = levels.iter().position(|l| l.z > p.z);
                    match above {
                        Some(k) if k > 0 => {
                            format!("between levels {} and {}", k - 1 + offset, k + offset)
                        }
                        _ => "off the levels".to_string(),
                    }
                }
            };
            format!("({}, {}, {}) {at}", p.x, p.y, p.z)
        })
        .collect();
    if places.is_empty() {
        String::new()
    } else {
        format!("; first at {}", places.join(", "))
    }
}

/// Signed volume (f64, for output only): [`TriMesh::signed_volume`].
pub fn signed_volume(mesh: &TriMesh) -> f64 {
    mesh.signed_volume()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::Point3;

    /// A failed check names where: two tetrahedra touching at one vertex (non-manifold) on
    /// level 1, or between levels when the vertex is off them.
    #[test]
    fn defect_places_name_the_vertex_and_its_level() {
        let tet = |apex: Point3, o: f64| -> (Vec<Point3>, Vec<[u32; 3]>) {
            let s = if apex.z > 0.5 { -1.0 } else { 1.0 };
            (
                vec![
                    apex,
                    Point3::new(o, 0.0, 1.0 + s),
                    Point3::new(o + 1.0, 0.0, 1.0 + s),
                    Point3::new(o, 1.0, 1.0 + s),
                ],
                vec![[0, 2, 1], [0, 3, 2], [0, 1, 3], [1, 2, 3]],
            )
        };
        // A part starting at the stack's level 5 names the stack's levels.
        for (z, want, offset) in [
            (1.0, "on level 1", 0),
            (1.5, "between levels 1 and 2", 0),
            (1.0, "on level 6", 5),
            (1.5, "between levels 6 and 7", 5),
        ] {
            let p = Point3::new(0.25, 0.25, z);
            let (v1, f1) = tet(p, 0.0);
            let (mut v2, f2) = tet(p, 0.0);
            for q in &mut v2[1..] {
                q.z = 2.0 * z - q.z; // mirror the second tetrahedron through the shared vertex
            }
            let mut vertices = v1;
            vertices.extend_from_slice(&v2[1..]);
            let mut triangles = f1;
            // The second tetrahedron's apex is vertex 0 (shared), its base vertices 4..7,
            // reversed for the mirror.
            for t in f2 {
                let m = t.map(|i| if i == 0 { 0 } else { i + 3 });
                triangles.push([m[0], m[2], m[1]]);
            }
            let mesh = TriMesh {
                vertices,
                triangles,
            };
            let r = crate::mesh::check(&mesh);
            assert!(!r.non_manifold_vertices.is_empty(), "{r}");
            let levels: Vec<Level> = [0.0, 1.0, 2.0, 3.0]
                .iter()
                .map(|&z| Level {
                    z,
                    contours: Vec::new(),
                })
                .collect();
            let msg = defect_places(&mesh, &r, &levels, offset);
            assert!(msg.contains(&format!("(0.25, 0.25, {z}) {want}")), "{msg}");
        }
    }
}
