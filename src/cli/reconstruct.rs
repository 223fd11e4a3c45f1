//! `delone reconstruct`: dispatch by method.

use super::{CliResult, Method, ReconstructArgs};

pub fn run(args: ReconstructArgs) -> CliResult {
    // An option of the other method would be ignored: refuse it instead of running without it.
    let foreign: &[(&str, bool)] = match args.method {
        Method::Psm => &[
            ("--cell", args.cell.is_some()),
            ("--solver", args.solver.is_some()),
        ],
        Method::Ism => &[
            ("--overlap-threshold", args.overlap_threshold.is_some()),
            ("--no-internal-points", args.no_internal_points),
        ],
        // Either method may run: the options of both apply.
        Method::Auto => &[],
    };
    if let Some((name, _)) = foreign.iter().find(|(_, given)| *given) {
        let (method, other) = match args.method {
            Method::Psm => ("psm", "ism"),
            _ => ("ism", "psm"),
        };
        return Err(format!(
            "{name} applies to --method {other} only; it has no meaning with --method {method}"
        )
        .into());
    }
    if args.all_rois {
        return all_rois(args);
    }
    by_method(args)
}

/// One reconstruction by `args.method`. `auto`: the PSM, and the ISM where the PSM cannot
/// build a checked mesh from valid contours ([`super::reconstruct_psm::PsmCannotBuild`]) or
/// the contours are not on parallel planes ([`super::reconstruct_psm::PsmNotApplicable`]);
/// errors of the input (files, contours) are not retried, since the ISM reads the same
/// contours.
fn by_method(args: ReconstructArgs) -> CliResult {
    match args.method {
        Method::Psm => super::reconstruct_psm::run(args),
        Method::Ism => super::reconstruct_ism::run(args),
        Method::Auto => match super::reconstruct_psm::run(args.clone()) {
            Err(e)
                if e.downcast_ref::<super::reconstruct_psm::PsmCannotBuild>()
                    .is_some() =>
            {
                // The first failure only (the error lists every fallback's; --method psm
                // prints it whole).
                let text = e.to_string();
                let first = text.split(" (repairs").next().unwrap_or(&text);
                crate::errln!(
                    "delone: note: the polyhedral method could not build a checked mesh \
                     ({first}; --method psm gives the whole error): reconstructing with the \
                     implicit method instead (--method auto); its surface passes near the \
                     contours, not exactly through them"
                );
                super::reconstruct_ism::run(args)
            }
            Err(e)
                if e.downcast_ref::<super::reconstruct_psm::PsmNotApplicable>()
                    .is_some() =>
            {
                crate::errln!(
                    "delone: note: the contours are not on parallel planes, which the \
                     polyhedral method needs: reconstructing with the implicit method \
                     (--method auto); its surface passes near the contours, not exactly through \
                     them"
                );
                super::reconstruct_ism::run(args)
            }
            r => r,
        },
    }
}

/// `--all-rois`: each ROI of an RT Structure Set with closed contours, one after the other.
fn all_rois(args: ReconstructArgs) -> CliResult {
    use crate::io::read::Format;
    let Some(input) = args.input.clone() else {
        return Err("--all-rois needs an RT Structure Set (.dcm) INPUT".into());
    };
    if Format::of_path(&input) != Some(Format::RtStruct) {
        return Err(format!(
            "{}: --all-rois needs an RT Structure Set (.dcm) INPUT",
            input.display()
        )
        .into());
    }
    let bytes =
        std::fs::read(&input).map_err(|e| format!("{}: cannot read: {e}", input.display()))?;
    let rois =
        crate::io::rtstruct::list_rois(&bytes).map_err(|e| format!("{}: {e}", input.display()))?;
    let stem = |p: &std::path::Path| {
        p.file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("out")
            .to_string()
    };
    let (out_dir, out_stem, out_ext) = match &args.output {
        Some(o) => (
            o.parent().map(|d| d.to_path_buf()).unwrap_or_default(),
            stem(o),
            o.extension()
                .and_then(|e| e.to_str())
                .unwrap_or("ply")
                .to_string(),
        ),
        None => (std::path::PathBuf::new(), stem(&input), "ply".to_string()),
    };
    // Every ROI would fail to write: said once, before any reconstruction.
    if !out_dir.as_os_str().is_empty() && !out_dir.is_dir() {
        return Err(format!("{}: no such directory for the meshes", out_dir.display()).into());
    }
    let per_roi = |p: &Option<std::path::PathBuf>, tag: &str| {
        p.as_ref().map(|p| {
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            p.with_file_name(format!("{}_{tag}.{ext}", stem(p)))
        })
    };
    let (mut done, mut failed, mut used) = (0usize, Vec::new(), Vec::<String>::new());
    for (i, roi) in rois.iter().enumerate() {
        let label = if roi.in_structure_set {
            format!("ROI {} {:?}", roi.number, roi.name)
        } else {
            format!("ROI {} (no name)", roi.number)
        };
        if roi.contours == 0 {
            crate::errln!("delone: note: {label}: no contours, skipped");
            continue;
        }
        let closed = crate::io::rtstruct::bounds_surface;
        if let Some((t, n)) = roi.geometric_types.iter().find(|(t, _)| !closed(t)) {
            crate::errln!(
                "delone: note: {label}: {n} contour(s) of type {t}, which bound no surface, \
                 skipped"
            );
            continue;
        }
        // Selected by its name when no other ROI could match it, else by its number.
        let unique_name = roi.in_structure_set
            && !roi.name.is_empty()
            && rois
                .iter()
                .enumerate()
                .all(|(j, o)| j == i || (o.name != roi.name && o.number.to_string() != roi.name));
        let key = if unique_name {
            roi.name.clone()
        } else {
            roi.number.to_string()
        };
        // The file name's tag: the name's letters, digits, '-' and '_' (others become '_'),
        // the number appended when that tag is taken or empty.
        let mut tag: String = roi
            .name
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if tag.is_empty() || used.contains(&tag) {
            tag = format!(
                "{tag}{}{}",
                if tag.is_empty() { "roi" } else { "_" },
                roi.number
            );
        }
        used.push(tag.clone());
        let one = ReconstructArgs {
            roi: Some(key),
            all_rois: false,
            output: Some(out_dir.join(format!("{out_stem}_{tag}.{out_ext}"))),
            stats: per_roi(&args.stats, &tag),
            preview: per_roi(&args.preview, &tag),
            ..args.clone()
        };
        let r = by_method(one);
        match r {
            Ok(_) => done += 1,
            Err(e) => {
                crate::errln!("delone: error: {label}: {e}");
                failed.push(label);
            }
        }
    }
    if failed.is_empty() {
        if done == 0 {
            return Err(format!("{}: no ROI has closed contours", input.display()).into());
        }
        if !args.quiet {
            outln!("{done} ROI(s) reconstructed")?;
        }
        Ok(std::process::ExitCode::SUCCESS)
    } else {
        Err(format!(
            "{done} ROI(s) reconstructed, {} failed: {}",
            failed.len(),
            failed.join(", ")
        )
        .into())
    }
}
