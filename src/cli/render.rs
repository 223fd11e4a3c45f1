//! `delone render MESH -o mesh.png [--views 3] [--width W --height H]`: reads a mesh (.obj,
//! .off, .ply, .stl, .brep), runs the mesh checker ([`crate::mesh::check()`]) and writes a
//! flat-shaded picture ([`crate::render`]) with one panel per view (front, side, top, oblique:
//! the first `--views`, 1 … 4) and a header with the counts, genus, components and the check
//! result ([`super::preview::picture`]). A mesh that fails the check is still drawn (back
//! faces in red show orientation defects); its first defect is in the header and in the
//! printed line. Unreadable files and bad sizes are errors (one line, exit status 2).

use super::{CliResult, RenderArgs, preview};
use crate::io::mesh_formats::read_mesh;
use crate::mesh::check;
use std::process::ExitCode;

pub fn run(args: RenderArgs) -> CliResult {
    let mesh = read_mesh(&args.mesh)?;
    let report = check(&mesh);
    let label = args
        .mesh
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let img = preview::picture(&mesh, &report, &label, args.views, args.width, args.height)?;
    img.save_png(&args.output)?;
    outln!(
        "{}: {} ({}×{}, {} view{})",
        args.output.display(),
        preview::summary(&report),
        args.width,
        args.height,
        args.views,
        if args.views == 1 { "" } else { "s" }
    )?;
    Ok(ExitCode::SUCCESS)
}
