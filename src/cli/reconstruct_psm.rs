//! `delone reconstruct --method psm`: contours on parallel planes → a closed, checked mesh.
//!
//! * INPUT by extension (`.slc`, `.cnt`, `.contour`, `.dcm` with `--roi`), read, validated and
//!   oriented by `io::read`. Without INPUT the bundled sample (`examples/data/knot1_60.slc`, the shared knot mesh cut by 60 planes;
//!   embedded in the binary) is reconstructed.
//! * OUT by extension (`.ply`, `.obj`, `.stl`, `.off`, `.brep`; `io::mesh_formats`). Default
//!   when `-o` is absent: `<INPUT file stem>.ply` in the current directory (`knot1_60.ply`
//!   for the bundled sample). The path written is printed on stdout (unless `--quiet`).
//! * The mesh is checked (`mesh::check`) inside the PSM before anything is written; a failed
//!   check is an error (one line, exit status 2).
//! * `--overlap-threshold T` (default 0.1; 0: off): the 2DSS threshold of the PSM
//!   ([`crate::psm::PsmOptions`]); a fallback without the 2DSS is reported by a note.
//! * `--no-internal-points`: the PSM without the internal points of §5.3
//!   ([`crate::psm::PsmOptions::internal_points`]).
//! * A progress bar on stderr (indicatif), hidden when stderr is not a terminal or with
//!   `--quiet`. `--stats FILE` writes the run statistics ([`crate::psm::stats::Stats`]) as JSON.

use super::{CliResult, ReconstructArgs};
use crate::contour::StackConversion;
use crate::io::read::{Format, ReadOptions, read_contours, read_contours_from_bytes};
use crate::psm::{PsmOptions, Stage, reconstruct_with};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// The bundled sample (see `examples/data/README.md` for its provenance).
pub const SAMPLE: &[u8] = include_bytes!("../../examples/data/knot1_60.slc");
/// The bundled sample's name, used for the default output path.
pub const SAMPLE_NAME: &str = "knot1_60";

/// The PSM could not build a mesh that passes its checks from contours that were valid (its
/// fallbacks included): what `--method auto` hands to the ISM.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct PsmCannotBuild(pub String);

/// The input is not for the PSM: contours on planes that are not parallel. `--method auto`
/// hands it to the ISM.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct PsmNotApplicable(pub String);

pub fn run(args: ReconstructArgs) -> CliResult {
    let options = ReadOptions {
        roi: args.roi.clone(),
        fix_repeated: args.fix_repeated,
        ..ReadOptions::default()
    };
    let (input, stem) = match &args.input {
        Some(p) => (
            read_contours(p, &options)?,
            p.file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("out")
                .to_string(),
        ),
        None => (
            read_contours_from_bytes(SAMPLE, Format::Slc, &options)?,
            SAMPLE_NAME.to_string(),
        ),
    };
    // Consented repairs and accepted deviations are notes even with --quiet (which hides the
    // progress bar and the summary line only), as the PSM's own notes below.
    for r in &input.repairs {
        crate::errln!("delone: note: {r}");
    }
    // Errors after reading name the input as the readers' errors do.
    let place = match (&args.input, &args.roi) {
        (Some(p), Some(roi)) => format!("{} (ROI {roi:?})", p.display()),
        (Some(p), None) => p.display().to_string(),
        (None, _) => format!("the bundled sample {SAMPLE_NAME}.slc"),
    };
    let stack = input.stack_or_err().map_err(|e| {
        let text = match e.file {
            Some(_) => e.to_string(),
            None => format!("{place}: {e}"),
        };
        // No stack and no refusal of one: the planes are not parallel (not an input defect).
        if input.stack_refusal.is_none() {
            Box::new(PsmNotApplicable(text)) as Box<dyn std::error::Error + Send + Sync>
        } else {
            text.into()
        }
    })?;
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{stem}.ply")));

    let bar = ProgressBar::new(1);
    if args.quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{msg:>10} [{bar:40}] {pos}/{len}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let cb = |s: Stage, done: usize, total: usize| {
        bar.set_message(match s {
            Stage::Refine => "levels",
            Stage::Slabs => "slabs",
            Stage::Assembly => "assembly",
        });
        bar.set_length(total.max(1) as u64);
        bar.set_position(done as u64);
    };
    let cbr: crate::psm::Progress = &cb;
    let psm = PsmOptions {
        overlap_threshold: Some(
            args.overlap_threshold
                .unwrap_or(crate::psm::similarity::DEFAULT_THRESHOLD),
        )
        .filter(|&t| t != 0.0),
        internal_points: !args.no_internal_points,
        ..PsmOptions::default()
    };
    let result = reconstruct_with(stack, Some(cbr), &psm);
    bar.finish_and_clear();
    let mut r = result.map_err(|e| match e {
        // A mesh that no fallback made right: name the other method, which does not build on
        // the levels' Voronoi diagrams (README, known limits).
        // Also conditions that cannot be re-established in f64 (a split point that rounds
        // onto a vertex): valid contours the PSM cannot refine. Not a level alone between
        // planes the object does not meet: no method has a solid to build there (the ISM would
        // join across the empty planes).
        crate::psm::PsmError::Check(_)
        | crate::psm::PsmError::LostVertex { .. }
        | crate::psm::PsmError::Level(crate::psm::level::LevelError::Conditions { .. }) => {
            Box::new(PsmCannotBuild(format!(
                "{place}: {e} (the implicit method, --method ism or --method auto, does not \
                 build on the contours' Voronoi diagrams and may reconstruct this input)"
            ))) as Box<dyn std::error::Error + Send + Sync>
        }
        e => format!("{place}: {e}").into(),
    })?;
    // Parallel planes that are not z = const were rotated to z = const for the PSM
    // (`CrossSections::to_stack`): the mesh goes back to the input's frame, p = x' e1 + y' e2
    // + z' e3 (exact for axis-aligned planes, whose frame entries are 0 and ±1; rounded once
    // otherwise), and is checked again there.
    if let Some(conv @ StackConversion::Rotated { .. }) = &input.conversion {
        for p in &mut r.mesh.vertices {
            *p = conv.to_input_frame(*p);
        }
        r.report = crate::mesh::require_ok(&r.mesh).map_err(|e| {
            format!("the mesh rotated back to the input's planes fails the check: {e}")
        })?;
    }
    // Checked inside the PSM (`r.report`), or again after the rotation back.
    crate::io::mesh_formats::write_checked_mesh(&out, &r.mesh, &r.report)?;
    if let Some(png) = &args.preview {
        super::preview::write_preview(&r.mesh, &r.report, png)?;
    }
    if let Some(sp) = &args.stats {
        // "method" first, as in the ISM's statistics (with --method auto either may write).
        let mut obj = serde_json::Map::new();
        obj.insert("method".into(), "psm".into());
        if let serde_json::Value::Object(m) = serde_json::to_value(&r.stats)? {
            obj.extend(m);
        }
        let json = serde_json::to_string_pretty(&obj)?;
        std::fs::write(sp, json + "\n")
            .map_err(|e| format!("cannot write statistics to {}: {e}", sp.display()))?;
    }
    let joined = &r.stats.mapping_groups.joined;
    if !joined.is_empty() {
        // Not silent: beside these contours the 2DSS does not act.
        let list: Vec<String> = joined
            .iter()
            .map(|[l, c]| format!("level {l} contour {c}"))
            .collect();
        crate::errln!(
            "delone: note: beside {} contour(s) the 2DSS rule was turned off (capping a contour \
             that maps to nothing, or keeping mapping groups apart, would have taken a vertex off \
             the surface), so there contours may join any neighbour: {}",
            joined.len(),
            list.join(", ")
        );
    }
    if let Some(why) = &r.stats.mapping_groups.fallback {
        // Not silent: the contours that map to nothing were joined to their neighbours.
        crate::errln!(
            "delone: note: reconstructed without the 2DSS mapping groups: with them the \
             reconstruction failed ({why})"
        );
    }
    if let Some([with, without]) = r.stats.concavity_rule_redo {
        crate::errln!(
            "delone: note: redone without rule 2c (T12 tetrahedra filling concavities are kept, \
             as the thesis keeps them; volumes there may be too large): genus {with} with it, \
             {without} without (see --stats, \"concavity_rule_redo\")"
        );
    }
    if let Some(why) = &r.stats.band_rule_fallback {
        crate::errln!(
            "delone: note: reconstructed with rule 2d (T12 tetrahedra above a contour's notches \
             kept where the other level's material covers them): without it the reconstruction \
             failed ({why})"
        );
    }
    if let Some([without, with]) = r.stats.band_rule_redo {
        crate::errln!(
            "delone: note: redone with rule 2d (T12 tetrahedra above a contour's notches kept \
             where the other level's material covers them): {without} forced place(s) without \
             it, {with} with it (see --stats, \"band_rule_redo\")"
        );
    }
    if let Some(why) = &r.stats.continuing_holes_redo {
        crate::errln!(
            "delone: note: redone without the internal points from holes that go on to the next \
             level (a neighbour's hole overlapping a hole here; those of holes that end are \
             floors, one point per cluster): with them, {why} (see --stats, \
             \"continuing_holes_redo\")"
        );
    }
    if let Some(why) = &r.stats.concavity_rule_fallback {
        crate::errln!(
            "delone: note: reconstructed without rule 2c (T12 tetrahedra filling concavities \
             are kept, as the thesis keeps them; volumes there may be too large): with it the \
             reconstruction failed ({why})"
        );
    }
    if let Some(why) = &r.stats.encroaching_fallback {
        crate::errln!(
            "delone: note: reconstructed with the non-encroaching internal points only (those \
             outside every contour edge's diametral circle): with all of them the \
             reconstruction failed ({why})"
        );
    }
    if let Some(why) = &r.stats.internal_points_fallback {
        // Not silent: the slabs have only the contours' points (module docs of psm).
        crate::errln!(
            "delone: note: reconstructed without the internal points (EVS vertices of the \
             neighbouring levels): with them the reconstruction failed ({why})"
        );
    }
    let rp = &r.stats.repairs;
    if rp.forced_places > 0 || rp.t12_bridges > 0 {
        // Not silent: these repairs change the surface away from the input cross-sections.
        crate::errln!(
            "delone: note: {} place(s) made manifold by forced repairs ({} tetrahedra filled, {} \
             removed) and {} T12 bridge(s); there the surface does not reproduce the input \
             contours exactly (see --stats, \"repairs\")",
            rp.forced_places,
            rp.forced_fills,
            rp.forced_removals,
            rp.t12_bridges
        );
    }
    let cs = &r.stats.cross_sections;
    if cs.levels_affected > 0 {
        crate::errln!(
            "delone: note: the surface leaves the input cross-sections on {} level(s): {} contour \
             edge(s) not on it, {} edge(s) on an input plane outside the contours, {} internal \
             point(s) touching an input plane (see --stats, \"cross_sections\")",
            cs.levels_affected,
            cs.contour_edges_missing,
            cs.level_edges_outside,
            cs.internal_points_on_levels
        );
    }
    for redo in &r.stats.cone_redo {
        // Not silent: the redo changes the repairs (`psm::redo_without_cones`).
        let list: Vec<String> = redo
            .slabs
            .iter()
            .map(|s| format!("{}-{}", s[0], s[1]))
            .collect();
        crate::errln!(
            "delone: note: {} handle(s) closed within slabs (levels {}; genus {}): redone \
             without {}, genus {} (see --stats, \"cone_redo\")",
            redo.handles_before,
            list.join(", "),
            redo.genus_before,
            if redo.without_internal_points {
                "the internal points (EVS vertices of the neighbouring levels)"
            } else if redo.everywhere {
                "Steiner cones anywhere"
            } else {
                "Steiner cones there"
            },
            redo.genus_after
        );
    }
    let sh = &r.stats.slab_handles;
    if !sh.is_empty() {
        // Not silent: the genus may exceed the shape's (`psm::topology`).
        let list: Vec<String> = sh
            .iter()
            .map(|s| {
                format!(
                    "{} between levels {} and {}",
                    s.handles, s.levels[0], s.levels[1]
                )
            })
            .collect();
        crate::errln!(
            "delone: note: {} handle(s) of the surface close within one slab ({}): from \
             contours that interlock across the slab or a handle thinner than the spacing, \
             or made by the forced repairs; if the shape has no such handle, the genus is too \
             high (see --stats, \"slab_handles\" and \"shells\")",
            sh.iter().map(|s| s.handles).sum::<usize>(),
            list.join(", ")
        );
    }
    if !args.quiet {
        // The shells by genus, e.g. "3 shell(s): 2 of genus 0, 1 of genus 1".
        let mut by_genus = std::collections::BTreeMap::<i64, usize>::new();
        for s in &r.stats.shells {
            *by_genus.entry(s.genus).or_default() += 1;
        }
        let genera: Vec<String> = by_genus
            .iter()
            .map(|(g, n)| format!("{n} of genus {g}"))
            .collect();
        let m = &r.stats.measures;
        outln!(
            "reconstructed {place}: {} vertices, {} faces, {} shell(s): {}; volume {} (trapezoid \
             rule on the contour areas: {}) -> {}",
            r.stats.output_vertices,
            r.stats.output_faces,
            r.stats.shells.len(),
            genera.join(", "),
            super::volume_text(m.volume, input.format),
            super::volume_text(m.volume_trapezoid, input.format),
            out.display()
        )?;
    }
    Ok(ExitCode::SUCCESS)
}
