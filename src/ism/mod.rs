//! The implicit surface method (ISM; SPEC.md §5, thesis chapters 8–10, §11.1, §12.2, §12.3).
//!
//! ISM reconstructs a smooth closed surface from planar contours on *any* planes (parallel,
//! orthogonal, oblique) as the zero set of a thin-plate interpolant, after Turk and O'Brien
//! (1999). Abbreviations: ISM implicit surface method, RBF radial basis function, FMM fast
//! multipole method, FGMRES flexible generalised minimal residual method, LBLᵀ the
//! Bunch–Kaufman symmetric indefinite factorisation.
//!
//! Pipeline ([`reconstruct`]):
//! 1. [`constraints`] — Algorithm 13: contour vertices h = 0, inner margin h = +1, outer
//!    margin h = −1 at a tenth of the contour's size, margins following each contour's nesting
//!    depth in its plane (holes, §12.2), crowding filter where planes cross (§9.1, relative to
//!    the local spacing), a minimum-spacing rule that merges or drops near-coincident
//!    constraints (conditioning of (8.4)), and far-field points h = −1 outside the
//!    polygoniser's box. Everything merged or dropped is counted in the
//!    [`constraints::ConstraintSet`] (and in the CLI's `--stats`).
//! 2. [`solve`] / [`scalable`] — the r³ interpolant with a degree-one polynomial, system (8.4):
//!    dense LBLᵀ (faer) with iterative refinement on compensated residuals up to
//!    [`solve::DENSE_LIMIT`] constraints; beyond, [`pou`]: a partition of unity of local
//!    dense fits over an octree cover, which keeps interpolation at every constraint
//!    (`ferreus_rbf`'s FMM-accelerated global solve is there for comparison with the
//!    non-default cargo feature `ferreus`). Every path reports max |f(c_i) − h_i|, measured
//!    on the function the polygoniser evaluates.
//! 3. [`polygonise`] — continuation marching tetrahedra on a cubic lattice, seeded at the
//!    contour vertices, bounded and closed on the contours' box plus a margin (§11.1).
//! 4. [`slice`] — contours of the surface on given planes (§9.3.1).
//!
//! The library checks the mesh (`mesh::require_ok`) before it returns it: a surface that fails
//! the check is an `IsmError::Check`; before that, a contour that the lattice did not resolve
//! (no surface near any of its vertices: smaller than a cell, typically) is an
//! `IsmError::MissedContour` naming it and the cell size that would resolve it, rather than a
//! part silently missing from the output.

pub mod constraints;
pub mod polygonise;
pub mod pou;
pub mod scalable;
pub mod slice;
pub mod solve;

use crate::contour::CrossSections;
use crate::mesh::TriMesh;
use crate::predicates::Point3;
use constraints::{ConstraintKind, ConstraintOptions, ConstraintSet};
use polygonise::{Lattice, PolygoniseOptions, PolygoniseStats};
use solve::{Fit, Solver};
use std::time::Instant;
use thiserror::Error;

/// Why the ISM refused or failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IsmError {
    #[error("no contour vertices in the input")]
    NoContours,
    #[error("section {section}: the plane's normal is zero or not finite")]
    BadPlane { section: usize },
    #[error("section {section}, contour {contour}: {defect}")]
    BadContour {
        section: usize,
        contour: usize,
        defect: String,
    },
    #[error("two constraints at ({}, {}, {}) with different values {} and {}", location.x, location.y, location.z, values.0, values.1)]
    ConflictingConstraints {
        location: Point3,
        values: (f64, f64),
    },
    #[error("all constraints lie on one plane: the ISM needs contours on at least two planes")]
    Coplanar,
    #[error("all constraints have the same value (no margin could be placed)")]
    SingleValue,
    #[error("the interpolation system (8.4) is numerically singular")]
    Singular,
    #[error("bad cell size: {0}")]
    BadCell(String),
    #[error("the implicit function is not finite at ({}, {}, {})", .0.x, .0.y, .0.z)]
    NonFiniteValue(Point3),
    #[error(
        "{constraints} constraints: the dense path takes at most {} (use the scalable path)",
        solve::DENSE_MAX
    )]
    TooManyForDense { constraints: usize },
    #[error(
        "scalable path: no well-posed neighbourhood of at most {constraints} constraints around \
         ({}, {}, {}) (all nearer constraints coplanar or of one value)", at.x, at.y, at.z
    )]
    NoLocalFit { at: Point3, constraints: usize },
    #[error("the FMM solver (ferreus_rbf) is not built in: cargo feature `ferreus`")]
    FmmUnavailable,
    #[error("the polygonised surface fails the mesh check: {0}")]
    Check(String),
    #[error(
        "section {section}, contour {contour}: the lattice (cell {cell}) does not resolve its \
         surface (no crossing within two cells of any of its vertices, the contour spans \
         {size}); use a cell size below {}",
        size / 4.0
    )]
    MissedContour {
        section: usize,
        contour: usize,
        cell: f64,
        size: f64,
    },
}

/// All ISM options.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IsmOptions {
    pub constraints: ConstraintOptions,
    pub solver: Solver,
    pub polygonise: PolygoniseOptions,
}

/// Stage timings in seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    pub constraints: f64,
    pub solve: f64,
    pub polygonise: f64,
}

/// Result of [`reconstruct`].
#[derive(Debug)]
pub struct IsmResult {
    pub mesh: TriMesh,
    pub constraints: ConstraintSet,
    pub fit: Fit,
    pub polygonise: PolygoniseStats,
    pub timings: Timings,
}

/// Stages, for progress reporting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Constraints,
    Solve,
    Polygonise,
}

/// Step 1 and 2: constraints and the fitted function.
pub fn fit(
    sections: &CrossSections,
    opts: &IsmOptions,
) -> Result<(ConstraintSet, Fit, Timings), IsmError> {
    let t0 = Instant::now();
    let cs = constraints::build_constraints(sections, &opts.constraints)?;
    let t1 = Instant::now();
    let fit = fit_constraints(&cs.constraints, opts.solver)?;
    let t2 = Instant::now();
    let timings = Timings {
        constraints: (t1 - t0).as_secs_f64(),
        solve: (t2 - t1).as_secs_f64(),
        polygonise: 0.0,
    };
    Ok((cs, fit, timings))
}

/// Fits constraints with the chosen solver.
pub fn fit_constraints(cs: &[constraints::Constraint], solver: Solver) -> Result<Fit, IsmError> {
    let solver = match solver {
        Solver::Auto if cs.len() <= solve::DENSE_LIMIT => Solver::Dense,
        Solver::Auto => Solver::Scalable,
        s => s,
    };
    match solver {
        Solver::Dense if cs.len() > solve::DENSE_MAX => Err(IsmError::TooManyForDense {
            constraints: cs.len(),
        }),
        Solver::Scalable => pou::solve_pou(cs),
        Solver::Fmm => scalable::solve_scalable(cs),
        _ => solve::solve_dense(cs),
    }
}

/// Refuses a surface that misses a contour: the zero set passes through every contour vertex
/// (they are interpolated), so a contour none of whose vertices has a mesh vertex within two
/// lattice cells was not resolved by the lattice (a contour smaller than a cell, typically) —
/// its part of the object would otherwise be dropped without a word.
fn require_every_contour(
    sections: &CrossSections,
    mesh: &TriMesh,
    lattice: &Lattice,
) -> Result<(), IsmError> {
    let near: std::collections::HashSet<[usize; 3]> =
        mesh.vertices.iter().map(|&v| lattice.cell_of(v)).collect();
    let hit = |p: Point3| {
        let c = lattice.cell_of(p);
        (-2i64..=2).any(|dz| {
            (-2i64..=2).any(|dy| {
                (-2i64..=2).any(|dx| {
                    let n = [c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz];
                    n.iter().all(|&k| k >= 0)
                        && near.contains(&[n[0] as usize, n[1] as usize, n[2] as usize])
                })
            })
        })
    };
    for (si, s) in sections.sections.iter().enumerate() {
        for (ci, c) in s.contours.iter().enumerate() {
            if c.points.is_empty() || c.points.iter().any(|&p| hit(p)) {
                continue;
            }
            let (lo, hi) = constraints::bbox(c.points.iter().copied()).unwrap_or_default();
            let size = (hi.x - lo.x).max(hi.y - lo.y).max(hi.z - lo.z);
            return Err(IsmError::MissedContour {
                section: si,
                contour: ci,
                cell: lattice.cell,
                size,
            });
        }
    }
    Ok(())
}

/// The whole method: contours → closed mesh (unchecked; see the module doc).
pub fn reconstruct(sections: &CrossSections, opts: &IsmOptions) -> Result<IsmResult, IsmError> {
    reconstruct_with_progress(sections, opts, &mut |_| {})
}

/// [`reconstruct`], calling `progress` as each stage starts.
pub fn reconstruct_with_progress(
    sections: &CrossSections,
    opts: &IsmOptions,
    progress: &mut dyn FnMut(Stage),
) -> Result<IsmResult, IsmError> {
    progress(Stage::Constraints);
    let t0 = Instant::now();
    let cs = constraints::build_constraints(sections, &opts.constraints)?;
    let t1 = Instant::now();
    progress(Stage::Solve);
    let mut fit = fit_constraints(&cs.constraints, opts.solver)?;
    let t2 = Instant::now();
    progress(Stage::Polygonise);
    let (lo, hi) = cs.boundary_bbox().ok_or(IsmError::NoContours)?;
    let lattice = Lattice::new(lo, hi, &opts.polygonise)?;
    let seeds: Vec<Point3> = cs
        .constraints
        .iter()
        .filter(|c| c.kind == ConstraintKind::Boundary)
        .map(|c| c.location)
        .collect();
    let (mesh, pstats) = polygonise::polygonise(&mut fit.implicit, &seeds, &lattice)?;
    require_every_contour(sections, &mesh, &lattice)?;
    // Every returned mesh is checked (an empty one too: no surface crossed the lattice).
    crate::mesh::require_ok(&mesh).map_err(|e| IsmError::Check(e.to_string()))?;
    let t3 = Instant::now();
    Ok(IsmResult {
        mesh,
        constraints: cs,
        fit,
        polygonise: pstats,
        timings: Timings {
            constraints: (t1 - t0).as_secs_f64(),
            solve: (t2 - t1).as_secs_f64(),
            polygonise: (t3 - t2).as_secs_f64(),
        },
    })
}
