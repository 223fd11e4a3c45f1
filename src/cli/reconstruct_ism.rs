//! `delone reconstruct INPUT --method ism [--cell SIZE] [--solver auto|dense|scalable|fmm] [-o OUT] [--stats FILE] [--quiet]`
//! (SPEC.md §5; thesis chapter 9).
//!
//! Stages: read → validate (`contour::CrossSections::validate`, repairs reported on stderr) →
//! constraints → solve → polygonise → `mesh::check` (a failed check is an error, nothing is
//! written) → write. A progress bar (indicatif) shows the stage; it is hidden when stderr is not
//! a terminal or with `--quiet`.
//!
//! * Default output path (no `-o`): next to the input, its file stem with `.ism.off`
//!   (`pipe.slc` → `pipe.ism.off`).
//! * `--stats FILE`: JSON with the input, the constraint counts (boundary, inner, outer,
//!   merged — exact duplicates, crowding filter, minimum spacing — and dropped margins), the
//!   solver used, the residual max|f(c_i) − h_i|, the lattice,
//!   seconds per stage and the output size.
//! * Formats: every contour input of `io::read::read_contours` (`.slc`/`.cnt` SLC 0 or 1,
//!   `.contour`, `.dcm` with `--roi`), every mesh output of `io::mesh_formats::write_mesh`
//!   (`.ply .obj .stl .off .brep`, by extension). The reader validates and orients the contours
//!   (SPEC.md §1); its repairs and accepted deviations are printed as notes.

use super::{CliResult, ReconstructArgs, SolverArg};
use crate::io::mesh_formats::write_mesh;
use crate::io::read::{ReadOptions, read_contours};
use crate::ism::constraints::ConstraintKind;
use crate::ism::polygonise::PolygoniseOptions;
use crate::ism::solve::Solver;
use crate::ism::{IsmOptions, Stage, reconstruct_with_progress};
use crate::mesh::check::require_ok;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The default output path for `input` (see the module doc).
pub fn default_output(input: &Path) -> PathBuf {
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "ism".into());
    input.with_file_name(format!("{stem}.ism.off"))
}

pub fn run(args: ReconstructArgs) -> CliResult {
    let Some(input) = args.input.clone() else {
        return Err("'delone reconstruct --method ism' needs an INPUT file".into());
    };
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&input));
    let t_start = Instant::now();
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(4), ProgressDrawTarget::hidden())
    } else {
        let b = ProgressBar::new(4);
        if let Ok(style) = ProgressStyle::with_template("{spinner} [{pos}/{len}] {msg}") {
            b.set_style(style);
        }
        b.enable_steady_tick(std::time::Duration::from_millis(120));
        b
    };
    bar.set_message("reading");
    let read = read_contours(
        &input,
        &ReadOptions {
            roi: args.roi.clone(),
            fix_repeated: args.fix_repeated,
            ..ReadOptions::default()
        },
    )?;
    let sections = read.sections;
    let format = read.format;
    // Notes even with --quiet (which hides the progress bar and the summary line only).
    for r in &read.repairs {
        bar.suspend(|| crate::errln!("delone: note: {r}"));
    }
    let t_read = t_start.elapsed().as_secs_f64();
    let opts = IsmOptions {
        polygonise: PolygoniseOptions {
            cell: args.cell,
            ..PolygoniseOptions::default()
        },
        solver: match args.solver.unwrap_or(SolverArg::Auto) {
            SolverArg::Auto => Solver::Auto,
            SolverArg::Dense => Solver::Dense,
            SolverArg::Scalable => Solver::Scalable,
            SolverArg::Fmm => Solver::Fmm,
        },
        ..IsmOptions::default()
    };
    let result = reconstruct_with_progress(&sections, &opts, &mut |s| {
        bar.inc(1);
        bar.set_message(match s {
            Stage::Constraints => "constraints",
            Stage::Solve => "solving (8.4)",
            Stage::Polygonise => "polygonising",
        });
    })
    .map_err(|e| format!("{}: {e}", input.display()))?;
    bar.set_message("checking the mesh");
    let t_check = Instant::now();
    let report = require_ok(&result.mesh).map_err(|e| format!("ISM output refused: {e}"))?;
    let check_s = t_check.elapsed().as_secs_f64();
    bar.set_message("writing");
    let t_write = Instant::now();
    // `write_mesh` checks the stored form of the mesh again before writing it.
    write_mesh(&output, &result.mesh)?;
    if let Some(png) = &args.preview {
        let report = crate::mesh::check(&result.mesh);
        super::preview::write_preview(&result.mesh, &report, png)?;
    }
    let bytes = std::fs::metadata(&output).map(|m| m.len()).unwrap_or(0);
    let write_s = t_write.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let cs = &result.constraints;
    let count = |k: ConstraintKind| cs.constraints.iter().filter(|c| c.kind == k).count();
    if let Some(stats) = &args.stats {
        let json = serde_json::json!({
            "method": "ism",
            "input": input.display().to_string(),
            "output": output.display().to_string(),
            "sections": sections.sections.len(),
            "contours": sections.sections.iter().map(|s| s.contours.len()).sum::<usize>(),
            "input_vertices": cs.input_vertices,
            "constraints": {
                "total": cs.constraints.len(),
                "boundary": count(ConstraintKind::Boundary),
                "inner": count(ConstraintKind::Inner),
                "outer": count(ConstraintKind::Outer),
                "merged_points": cs.merged_points,
                "merged_groups": cs.merged_groups,
                "duplicate_points": cs.duplicate_points,
                "crowding_points": cs.crowding_points,
                "crowding_groups": cs.crowding_groups,
                "spacing_points": cs.spacing_points,
                "spacing_groups": cs.spacing_groups,
                "spacing_dropped_margins": cs.spacing_dropped,
                "dropped_margins": cs.dropped_margins,
            },
            "solver": result.fit.implicit.solver().name(),
            "residual": result.fit.residual,
            // The scalable path's pieces (null on the dense path).
            "partition_of_unity": result.fit.pou,
            "lattice": {
                "cell": result.polygonise.cell,
                "dims": result.polygonise.dims,
                "evaluations": result.polygonise.evaluations,
                "surface_cells": result.polygonise.surface_cells,
            },
            "seconds": {
                "read": t_read,
                "constraints": result.timings.constraints,
                "solve": result.timings.solve,
                "polygonise": result.timings.polygonise,
                "check": check_s,
                "write": write_s,
                "total": t_start.elapsed().as_secs_f64(),
            },
            "output_size": {
                "vertices": result.mesh.vertices.len(),
                "triangles": result.mesh.triangles.len(),
                "components": report.components.len(),
                "bytes": bytes,
            },
            // f64, reported only: the mesh's signed volume and its area (input units).
            "measures": {
                "volume": report.signed_volume,
                "area": result.mesh.area(),
            },
        });
        std::fs::write(stats, serde_json::to_string_pretty(&json)? + "\n")
            .map_err(|e| format!("{}: {e}", stats.display()))?;
    }
    if !args.quiet {
        crate::errln!(
            "{}: {} constraints, {} solver, residual {:.2e}, {} triangles in {} shell(s), \
             volume {} → {}",
            input.display(),
            cs.constraints.len(),
            result.fit.implicit.solver().name(),
            result.fit.residual,
            result.mesh.triangles.len(),
            report.components.len(),
            super::volume_text(report.signed_volume, format),
            output.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}
