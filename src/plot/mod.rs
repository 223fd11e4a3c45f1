//! Pictures of one level of a contour stack, and of a slab (issue 9): what `delone plot` draws.
//!
//! Abbreviations (the thesis's, chapter 5): PSM — polyhedral surface method; IVS / EVS —
//! internal / external Voronoi skeleton (§5.3.1); JVD — Joint Voronoi Diagram (§5.4); 2DSS — 2D
//! shape similarity, whose mapping groups pair the regions of two adjacent levels (chapter 3).
//!
//! [`level_plot`] recomputes a level the way the PSM prepares it, with the crate's own code:
//! 1. the Delone triangulation of the level's contour vertices ([`DeloneTree::from_points`]);
//! 2. conditions 0/1 and 2 ([`satisfy_conditions`], §5.1, §5.2, Algorithms 4 and 5), each added
//!    point recorded with its cause;
//! 3. the internal points of one slab ([`slab_internal_points`], §5.3, Algorithm 6, default
//!    non-encroaching policy): the EVS vertices of the adjacent level that fall strictly inside
//!    this level's solid, inserted, and the conditions established again;
//! 4. the internal / external classification of the triangles and the IVS / EVS
//!    ([`classify`], [`skeletons`]).
//!
//! With a slab it also computes the mapping groups of the slab's two levels
//! ([`mapping_groups`], chapter 3) and the JVD of the slab's two refined levels
//! ([`Jvd::build`]), whose tetrahedra are drawn projected: the edges joining a vertex of one
//! level to a vertex of the other (the edges within a level are that level's own Delone
//! triangulation).
//!
//! # Design choices (the issue is silent)
//! * Internal points belong to a slab, not to a level (a level shared by two slabs gets one set
//!   from each, §5.3). Without `--slab`, the plot of level K uses the slab (K, K+1), or (K−1, K)
//!   for the top level; a one-level stack has no internal points. The legend names the slab.
//! * With `--slab K` the drawn level must be K or K+1; the other level of the slab is drawn
//!   as dashed contours, and every contour of both levels gets a halo in its mapping group's
//!   colour (kept groups only; the filtered ones are counted in the legend).
//! * Everything drawn is an f64 construction for output only (circumcenters, ray directions,
//!   clipping to the view box, screen coordinates); no decision is taken here.
//!
//! [`svg::write_svg`] writes the picture by hand (no dependency): +y up, a viewBox fitted to the
//! level (and, with a slab, to the other level too), Voronoi rays and far circumcenters clipped
//! to it, and a legend with the counts.

pub mod svg;

use crate::contour::{ContourStack, Level, NestingForest};
use crate::delone_tree::{DeloneError, DeloneTree, VertexId};
use crate::predicates::Point2;
use crate::psm::conditions::{AddedBy, ConditionError, DEFAULT_MAX_ROUNDS, satisfy_conditions};
use crate::psm::jvd::{Jvd, JvdError};
use crate::psm::level::slab_internal_points_bridging;
use crate::psm::similarity::{DEFAULT_THRESHOLD, Similarity, SimilarityError, of_slab};
use crate::psm::skeleton::{Classification, SkeletonError, VoronoiSkeletons, classify, skeletons};
use thiserror::Error;

/// Why a level could not be drawn.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlotError {
    #[error("level {level} does not exist (the stack has {levels} levels, numbered from 0)")]
    LevelOutOfRange { level: usize, levels: usize },
    #[error(
        "slab {slab} does not exist (the stack has {levels} levels, so slabs 0 … {last})",
        last = levels.saturating_sub(2)
    )]
    SlabOutOfRange { slab: usize, levels: usize },
    #[error("--slab {slab} draws level {slab} or {next}, not level {level} (pass --level {slab})", next = slab + 1)]
    LevelNotInSlab { level: usize, slab: usize },
    #[error("level {level}: {source}")]
    Delone {
        level: usize,
        #[source]
        source: DeloneError,
    },
    #[error("level {level}: {source}")]
    Conditions {
        level: usize,
        #[source]
        source: ConditionError,
    },
    #[error("level {level}: {source}")]
    Skeleton {
        level: usize,
        #[source]
        source: SkeletonError,
    },
    #[error("slab {slab}: {source}")]
    Similarity {
        slab: usize,
        #[source]
        source: SimilarityError,
    },
}

/// Where a vertex of a refined level comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointKind {
    /// A contour vertex of the input.
    Input,
    /// Added for condition 0/1 (midpoint of a contour edge that was not a Delone edge).
    Condition01,
    /// Added for condition 2 (projection of an obtuse apex on a contour edge).
    Condition2,
    /// An internal point (an EVS vertex of the adjacent level inside this level's solid).
    Internal,
}

impl From<AddedBy> for PointKind {
    fn from(a: AddedBy) -> Self {
        match a {
            AddedBy::Condition01 => PointKind::Condition01,
            AddedBy::Condition2 => PointKind::Condition2,
        }
    }
}

/// One level refined as the PSM refines it: Delone tree, contours as cyclic vertex-id lists,
/// the cause of every vertex.
#[derive(Clone, Debug)]
pub struct RefinedLevel {
    /// Index of the level in its stack.
    pub index: usize,
    pub z: f64,
    pub tree: DeloneTree,
    /// Contours as cyclic lists of vertex ids (outer walls counter-clockwise, inner walls
    /// clockwise: the material to the left).
    pub contours: Vec<Vec<VertexId>>,
    /// Nesting depth of each contour (even: outer wall, odd: inner wall).
    pub depth: Vec<u32>,
    /// Cause of each vertex, indexed by vertex id.
    pub kinds: Vec<PointKind>,
}

impl RefinedLevel {
    /// Vertices of the given kind.
    pub fn count(&self, kind: PointKind) -> usize {
        self.kinds.iter().filter(|k| **k == kind).count()
    }
    fn record(&mut self, v: VertexId, kind: PointKind) {
        if self.kinds.len() < self.tree.num_vertices() {
            self.kinds
                .resize(self.tree.num_vertices(), PointKind::Input);
        }
        if let Some(k) = self.kinds.get_mut(v.idx()) {
            *k = kind;
        }
    }
}

/// Steps 1 and 2 of the module docs on level `index` of `stack`: Delone triangulation of its
/// contour vertices and conditions 0/1 and 2.
pub fn refine_level(
    level: &Level,
    index: usize,
    forest: &NestingForest,
) -> Result<RefinedLevel, PlotError> {
    let pts: Vec<Point2> = level
        .contours
        .iter()
        .flat_map(|c| c.points.iter().copied())
        .collect();
    let (mut tree, ids) = DeloneTree::from_points(&pts).map_err(|source| PlotError::Delone {
        level: index,
        source,
    })?;
    let mut contours = Vec::with_capacity(level.contours.len());
    let mut i = 0;
    for c in &level.contours {
        contours.push(ids[i..i + c.points.len()].to_vec());
        i += c.points.len();
    }
    let stats =
        satisfy_conditions(&mut tree, &mut contours, DEFAULT_MAX_ROUNDS).map_err(|source| {
            PlotError::Conditions {
                level: index,
                source,
            }
        })?;
    let depth = (0..level.contours.len())
        .map(|k| forest.nodes.get(k).map_or(0, |n| n.depth))
        .collect();
    let mut r = RefinedLevel {
        index,
        z: level.z,
        kinds: vec![PointKind::Input; tree.num_vertices()],
        tree,
        contours,
        depth,
    };
    for (v, by) in stats.added {
        r.record(v, by.into());
    }
    Ok(r)
}

/// The slab part of a plot.
#[derive(Clone, Debug)]
pub struct SlabPlot {
    /// The slab's lower level index K (levels K and K+1).
    pub slab: usize,
    /// The slab's other level (the one not drawn in full), refined.
    pub other: RefinedLevel,
    /// Whether the drawn level is the slab's lower one.
    pub drawn_is_lower: bool,
    /// The 2DSS of the slab.
    pub similarity: Similarity,
    /// The JVD of the slab's two refined levels, or why it could not be built.
    pub jvd: Result<Jvd, JvdError>,
}

/// Everything [`svg::write_svg`] draws.
#[derive(Clone, Debug)]
pub struct LevelPlot {
    pub level: RefinedLevel,
    pub classification: Classification,
    pub skeletons: VoronoiSkeletons,
    /// The slab whose internal points were added to the level (its lower level index), if any.
    pub internal_slab: Option<usize>,
    pub slab: Option<SlabPlot>,
}

/// Computes the picture of level `level` of `stack` (forests: one per level, as
/// [`crate::io::read::ContourInput::stack_forests`]), with the slab `slab` if given. See the
/// module docs for the steps and the choice of the internal points' slab.
pub fn level_plot(
    stack: &ContourStack,
    forests: &[NestingForest],
    level: usize,
    slab: Option<usize>,
) -> Result<LevelPlot, PlotError> {
    let n = stack.levels.len().min(forests.len());
    if level >= n {
        return Err(PlotError::LevelOutOfRange { level, levels: n });
    }
    if let Some(s) = slab {
        if s + 1 >= n {
            return Err(PlotError::SlabOutOfRange { slab: s, levels: n });
        }
        if level != s && level != s + 1 {
            return Err(PlotError::LevelNotInSlab { level, slab: s });
        }
    }
    let internal_slab = match slab {
        Some(s) => Some(s),
        None if level + 1 < n => Some(level),
        None if level > 0 => Some(level - 1),
        None => None,
    };
    let mut drawn = refine_level(&stack.levels[level], level, &forests[level])?;
    let mut other = None;
    if let Some(s) = internal_slab {
        let o = if level == s { s + 1 } else { s };
        let mut oth = refine_level(&stack.levels[o], o, &forests[o])?;
        let (lower, upper) = if level == s {
            (&mut drawn, &mut oth)
        } else {
            (&mut oth, &mut drawn)
        };
        // As the PSM inserts them (branching saddles may encroach).
        let ip = slab_internal_points_bridging(
            &mut lower.tree,
            &mut lower.contours,
            &mut upper.tree,
            &mut upper.contours,
            DEFAULT_MAX_ROUNDS,
        )
        .map_err(|source| PlotError::Skeleton { level: s, source })?;
        for (lv, st) in [(lower, &ip.lower), (upper, &ip.upper)] {
            for &v in &st.inserted {
                lv.record(v, PointKind::Internal);
            }
            for &(v, by) in &st.conditions.added {
                lv.record(v, by.into());
            }
        }
        other = Some(oth);
    }
    let classification = classify(&drawn.tree, &drawn.contours)
        .map_err(|source| PlotError::Skeleton { level, source })?;
    let sk = skeletons(&drawn.tree, &classification);
    let slab_plot = match (slab, other) {
        (Some(s), Some(other)) => {
            let similarity = of_slab(stack, forests, s, DEFAULT_THRESHOLD)
                .map_err(|source| PlotError::Similarity { slab: s, source })?;
            let drawn_is_lower = level == s;
            let (lo, hi) = if drawn_is_lower {
                (&drawn, &other)
            } else {
                (&other, &drawn)
            };
            let jvd = Jvd::build(&lo.tree, lo.z, &hi.tree, hi.z);
            Some(SlabPlot {
                slab: s,
                other,
                drawn_is_lower,
                similarity,
                jvd,
            })
        }
        _ => None,
    };
    Ok(LevelPlot {
        level: drawn,
        classification,
        skeletons: sk,
        internal_slab,
        slab: slab_plot,
    })
}

/// The projected edges of the JVD's tetrahedra that join the two levels, each once, as
/// `(level-0 vertex, level-1 vertex)` (sorted).
pub fn jvd_cross_edges(jvd: &Jvd) -> Vec<(VertexId, VertexId)> {
    let mut out = Vec::new();
    for t in &jvd.tets {
        for a in t {
            for b in t {
                if a.level == 0 && b.level == 1 {
                    out.push((a.v, b.v));
                }
            }
        }
    }
    out.sort();
    out.dedup();
    out
}
