//! `delone plot INPUT --level K -o level.svg [--slab K] [--roi NAME]`: one level of a contour
//! stack as SVG — contours with their orientation, the Delone triangulation after conditions
//! 0/1 and 2 with internal / external triangles shaded, the IVS and EVS, the added and
//! internal points, and with `--slab K` the mapping groups and the projected JVD of the slab
//! (levels K and K+1). What is computed and how it is drawn: [`crate::plot`],
//! [`crate::plot::svg`]. The input is read exactly as `reconstruct` reads it (validated,
//! oriented); it must be on parallel planes. Errors are one line, exit status 2.

use super::{CliResult, PlotArgs};
use crate::io::read::{ReadOptions, read_contours};
use crate::plot::{level_plot, svg::write_svg};
use std::process::ExitCode;

pub fn run(args: PlotArgs) -> CliResult {
    let opts = ReadOptions {
        roi: args.roi.clone(),
        ..Default::default()
    };
    let input = read_contours(&args.input, &opts)?;
    let stack = input.stack_or_err()?;
    let plot = level_plot(stack, &input.stack_forests, args.level, args.slab)?;
    let name = args
        .input
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let title = match &input.roi {
        Some(r) => format!("{name} — {r}"),
        None => name,
    };
    let (svg, s) = write_svg(&plot, &title);
    std::fs::write(&args.output, svg)
        .map_err(|e| format!("cannot write {}: {e}", args.output.display()))?;
    let mut line = format!(
        "{}: level {} (z {}): {} contours, {} triangles ({} internal, {} external), IVS {} edges, EVS {} edges + {} rays, {} + {} points added for conditions 0/1 + 2, {} internal points",
        args.output.display(),
        plot.level.index,
        plot.level.z,
        s.contours,
        s.triangles,
        s.internal_triangles,
        s.external_triangles,
        s.ivs_edges,
        s.evs_edges,
        s.evs_rays,
        s.condition01_points,
        s.condition2_points,
        s.internal_points
    );
    if let Some(sl) = &plot.slab {
        line.push_str(&format!(
            "; slab {}: {} mapping groups, {}",
            sl.slab,
            s.groups,
            match &sl.jvd {
                Ok(_) => format!("{} projected JVD edges", s.jvd_edges),
                Err(e) => format!("no JVD ({e})"),
            }
        ));
    }
    outln!("{line}")?;
    Ok(ExitCode::SUCCESS)
}
