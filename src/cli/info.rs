//! `delone info INPUT [--roi NAME] [--json]`: what a contour file holds.
//!
//! Prints the format, the number of levels (sections), contours and points, the nesting depth,
//! the holes (odd-depth contours), and the branching changes: adjacent levels whose numbers of
//! outer walls (even-depth contours) differ. For inputs on non-parallel planes the per-section
//! numbers are given instead of levels. For an RT Structure Set without `--roi` it lists the
//! ROIs (number, name, contours, points, geometric types). The file is read exactly as
//! `reconstruct` reads it (validated, oriented); repairs and accepted deviations are listed.

use super::{CliResult, InfoArgs};
use crate::contour::NestingForest;
use crate::io::read::{ContourInput, Format, ReadOptions, read_contours};
use crate::io::rtstruct;
use crate::io::{ReadError, ReadErrorKind};
use serde::Serialize;
use std::process::ExitCode;

#[derive(Serialize)]
struct LevelInfo {
    /// z of the level (parallel view) or the plane origin's distance along the normal.
    z: Option<f64>,
    normal: [f64; 3],
    contours: usize,
    points: usize,
    outer_walls: usize,
    holes: usize,
    max_depth: u32,
}

#[derive(Serialize)]
struct Summary {
    file: String,
    format: &'static str,
    parallel: bool,
    rotated: bool,
    levels: usize,
    contours: usize,
    points: usize,
    /// Points as read, before consented removals of repeated points.
    points_read: usize,
    max_depth: u32,
    holes: usize,
    max_contours_per_level: usize,
    branching_changes: usize,
    contour_count_changes: usize,
    materials: Vec<u32>,
    material: Option<u32>,
    roi: Option<String>,
    repairs: Vec<String>,
    per_level: Vec<LevelInfo>,
}

fn level_info(z: Option<f64>, normal: [f64; 3], sizes: Vec<usize>, f: &NestingForest) -> LevelInfo {
    LevelInfo {
        z,
        normal,
        contours: sizes.len(),
        points: sizes.iter().sum(),
        outer_walls: f.outer_wall_count(),
        holes: f.hole_count(),
        max_depth: f.max_depth(),
    }
}

fn summarise(path: &std::path::Path, input: &ContourInput) -> Summary {
    let per_level: Vec<LevelInfo> = match &input.stack {
        Some(st) => st
            .levels
            .iter()
            .zip(&input.stack_forests)
            .map(|(l, f)| {
                level_info(
                    Some(l.z),
                    [0.0, 0.0, 1.0],
                    l.contours.iter().map(|c| c.points.len()).collect(),
                    f,
                )
            })
            .collect(),
        None => input
            .sections
            .sections
            .iter()
            .zip(&input.section_forests)
            .map(|(s, f)| {
                let n = s.plane.normal;
                level_info(
                    None,
                    [n.x, n.y, n.z],
                    s.contours.iter().map(|c| c.points.len()).collect(),
                    f,
                )
            })
            .collect(),
    };
    let branching_changes = match &input.stack {
        Some(_) => per_level
            .windows(2)
            .filter(|w| w[0].outer_walls != w[1].outer_walls)
            .count(),
        None => 0,
    };
    let contour_count_changes = per_level
        .windows(2)
        .filter(|w| w[0].contours != w[1].contours)
        .count();
    Summary {
        contour_count_changes,
        file: path.display().to_string(),
        format: input.format.name(),
        parallel: input.stack.is_some(),
        rotated: matches!(
            input.conversion,
            Some(crate::contour::StackConversion::Rotated { .. })
        ),
        levels: per_level.len(),
        contours: per_level.iter().map(|l| l.contours).sum(),
        points: per_level.iter().map(|l| l.points).sum(),
        points_read: per_level.iter().map(|l| l.points).sum::<usize>()
            + input
                .repairs
                .iter()
                .filter(|r| {
                    matches!(
                        r,
                        crate::contour::Repair::RemovedRepeated { .. }
                            | crate::contour::Repair::RemovedClosingPoint { .. }
                            | crate::contour::Repair::RemovedSpike { .. }
                    )
                })
                .count(),
        max_depth: per_level.iter().map(|l| l.max_depth).max().unwrap_or(0),
        holes: per_level.iter().map(|l| l.holes).sum(),
        max_contours_per_level: per_level.iter().map(|l| l.contours).max().unwrap_or(0),
        branching_changes,
        materials: input.materials.clone(),
        material: input.material,
        roi: input.roi.clone(),
        repairs: input.repairs.iter().map(|r| r.to_string()).collect(),
        per_level,
    }
}

fn print_summary(out: &mut String, s: &Summary) {
    use std::fmt::Write as _;
    let _ = writeln!(out, "{}: {}", s.file, s.format);
    if let Some(r) = &s.roi {
        let _ = writeln!(out, "ROI: {r}");
    }
    if !s.materials.is_empty() {
        let _ = writeln!(
            out,
            "materials: {:?}, read: {}",
            s.materials,
            s.material.map_or("-".into(), |m| m.to_string())
        );
    }
    let kind = if s.parallel {
        if s.rotated {
            "levels (parallel planes, rotated to z = const)"
        } else {
            "levels (parallel planes z = const)"
        }
    } else {
        "sections (non-parallel planes)"
    };
    let _ = writeln!(out, "{} {kind}", s.levels);
    let _ = writeln!(
        out,
        "contours: {} (at most {} per level)",
        s.contours, s.max_contours_per_level
    );
    if s.points_read != s.points {
        let _ = writeln!(out, "points: {} ({} as read)", s.points, s.points_read);
    } else {
        let _ = writeln!(out, "points: {}", s.points);
    }
    let _ = writeln!(out, "nesting depth: {}", s.max_depth);
    let _ = writeln!(out, "holes: {}", s.holes);
    if s.parallel {
        let _ = writeln!(
            out,
            "branching changes: {} (adjacent levels with different numbers of outer walls; {} with different numbers of contours)",
            s.branching_changes, s.contour_count_changes
        );
    }
    for (i, l) in s.per_level.iter().enumerate() {
        let place = match l.z {
            Some(z) => format!("z = {z}"),
            None => format!("normal ({}, {}, {})", l.normal[0], l.normal[1], l.normal[2]),
        };
        let _ = writeln!(
            out,
            "  {i:>4}  {place}: {} contours, {} points, {} outer, {} holes, depth {}",
            l.contours, l.points, l.outer_walls, l.holes, l.max_depth
        );
    }
    for r in &s.repairs {
        let _ = writeln!(out, "note: {r}");
    }
}

pub fn run(args: InfoArgs) -> CliResult {
    let path = &args.input;
    if Format::of_path(path) == Some(Format::RtStruct) && args.roi.is_none() {
        let bytes = std::fs::read(path)
            .map_err(|e| ReadError::new(ReadErrorKind::Io(e.to_string())).in_file(path))?;
        let rois = rtstruct::list_rois(&bytes).map_err(|e| e.in_file(path))?;
        let mut out = String::new();
        use std::fmt::Write as _;
        if args.json {
            #[derive(Serialize)]
            struct Rois<'a> {
                file: String,
                format: &'static str,
                rois: &'a [rtstruct::RoiInfo],
            }
            out = serde_json::to_string_pretty(&Rois {
                file: path.display().to_string(),
                format: Format::RtStruct.name(),
                rois: &rois,
            })?;
            out.push('\n');
        } else {
            let _ = writeln!(
                out,
                "{}: RTSTRUCT, {} ROIs (choose one with --roi)",
                path.display(),
                rois.len()
            );
            for r in &rois {
                let types: Vec<String> = r
                    .geometric_types
                    .iter()
                    .map(|(t, n)| format!("{t} ×{n}"))
                    .collect();
                let mut notes = String::new();
                if !r.in_structure_set {
                    notes.push_str("  (not in StructureSetROISequence: choose it by number)");
                }
                if r.number_shared {
                    notes.push_str("  (number shared with another ROI: unreadable)");
                }
                if r.roi_contour_items > 1 {
                    let _ = write!(
                        notes,
                        "  ({} ROIContourSequence items)",
                        r.roi_contour_items
                    );
                }
                let _ = writeln!(
                    out,
                    "  {:>4}  {:<24} {:>5} contours {:>7} points  {}{notes}",
                    r.number,
                    format!("{:?}", r.name),
                    r.contours,
                    r.points,
                    types.join(", ")
                );
            }
        }
        return emit(&out);
    }
    // `info` describes; repeated points are removed and every removal is listed as a note.
    let options = ReadOptions {
        roi: args.roi.clone(),
        fix_repeated: true,
        ..ReadOptions::default()
    };
    let input = read_contours(path, &options)?;
    let s = summarise(path, &input);
    let mut out = String::new();
    if args.json {
        out = serde_json::to_string_pretty(&s)?;
        out.push('\n');
    } else {
        print_summary(&mut out, &s);
    }
    emit(&out)
}

/// Writes the report; a closed pipe (`delone info … | head`) is not an error.
fn emit(out: &str) -> CliResult {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(out.as_bytes())
        .and_then(|_| stdout.flush())
    {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(ExitCode::SUCCESS),
        Err(e) => Err(e.into()),
    }
}
