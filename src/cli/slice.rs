//! `delone slice MESH -o OUT.slc [--planes N | --z a,b,c] [--axis x|y|z]`: cuts a mesh with
//! planes normal to the axis (z by default; [`crate::mesh::slice_z`] on the mesh turned so
//! that the axis is z, [`crate::mesh::slice::to_axis_frame`], a cyclic permutation of the
//! coordinates, exact) and writes the sections: planes z = const as an SLC 0 file
//! ([`crate::mesh::write_slc0`]), planes x = const or y = const as an SLC 1 file with 3D points
//! in the mesh's frame ([`crate::mesh::slice::write_slc1_axis`]), which `reconstruct` turns to
//! z = const and back, so its mesh lies on the original. `--planes N` spaces N planes evenly
//! strictly inside the mesh's extent along the axis, each moved by at most an eighth of the
//! spacing where it would pass through or within rounding of a vertex
//! ([`crate::mesh::slice::even_planes`]); `--z` gives their positions along the axis
//! explicitly. An explicit plane through a vertex, or a section that does not close, is an
//! error (exit status 2) naming the plane; so are slices that the reader would refuse (they
//! are read back before anything is written) and more than [`MAX_PLANES`] planes.

use super::{CliResult, SliceArgs};
use crate::io::mesh_formats::read_mesh;
use crate::io::read::{Format, ReadOptions, read_contours_from_bytes};
use crate::mesh::slice::{even_planes, slice_z, to_axis_frame, write_slc0, write_slc1_axis};
use std::io::Write;
use std::process::ExitCode;

/// The most planes `--planes` takes (each plane is a pass over the mesh and a level of the
/// file; far more than any stack the reconstruction is meant for).
pub const MAX_PLANES: usize = 100_000;

pub fn run(args: SliceArgs) -> CliResult {
    let axis = match args.axis.as_str() {
        "x" => 0,
        "y" => 1,
        _ => 2,
    };
    // Planes normal to x or y: the mesh turned so that the axis is z (a cyclic permutation of
    // the coordinates, exact), sliced, and the sections written back in the mesh's frame.
    let mesh = to_axis_frame(&read_mesh(&args.mesh)?, axis);
    let planes = if args.z.is_empty() {
        if args.planes == 0 {
            return Err("--planes must be at least 1".into());
        }
        if args.planes > MAX_PLANES {
            return Err(format!("--planes {} is more than {MAX_PLANES}", args.planes).into());
        }
        let p = even_planes(&mesh, args.planes);
        if p.is_empty() {
            return Err(format!(
                "{}: the mesh has no {} extent to slice",
                args.mesh.display(),
                args.axis
            )
            .into());
        }
        p
    } else {
        args.z.clone()
    };
    let mut slices = Vec::with_capacity(planes.len());
    for &z in &planes {
        // The mesh is turned so that the axis is z: the error names the axis the user chose.
        let loops = slice_z(&mesh, z)
            .map_err(|e| format!("{}: {}", args.mesh.display(), e.along(&args.axis)))?;
        // SLC 0 keeps a plane that misses the mesh as a level without contours; SLC 1 has no
        // empty sections (the reader refuses them): say which plane, rather than the reader.
        if loops.is_empty() && axis != 2 {
            return Err(format!(
                "{}: the plane {} = {z} misses the mesh (an SLC 1 section needs a contour: \
                 leave the plane out)",
                args.mesh.display(),
                args.axis
            )
            .into());
        }
        slices.push((z, loops));
    }
    // What is written must be a contour file that `reconstruct` takes: the slices are read
    // back (validated exactly) before the file is written. Two equal planes, or contours that
    // touch or cross (a self-intersecting mesh, a plane through a vertex where the surface
    // pinches) are refused here, not left for the reader (a plane that misses the mesh is a
    // level without contours, which the reader takes).
    let mut buf = Vec::new();
    if axis == 2 {
        write_slc0(&mut buf, &slices)
    } else {
        write_slc1_axis(&mut buf, axis, &slices)
    }
    .map_err(|e| format!("{}: cannot write: {e}", args.output.display()))?;
    if let Err(e) = read_contours_from_bytes(&buf, Format::Slc, &ReadOptions::default()) {
        return Err(format!(
            "{}: its slices are not valid contours, so nothing was written ({e}; lines of the \
             SLC that would have been written)",
            args.mesh.display()
        )
        .into());
    }
    let file = std::fs::File::create(&args.output)
        .map_err(|e| format!("{}: cannot write: {e}", args.output.display()))?;
    let mut w = std::io::BufWriter::new(file);
    w.write_all(&buf)
        .and_then(|_| w.flush())
        .map_err(|e| format!("{}: cannot write: {e}", args.output.display()))?;
    let contours: usize = slices.iter().map(|s| s.1.len()).sum();
    crate::errln!(
        "{}: {} planes, {} contours",
        args.output.display(),
        slices.len(),
        contours
    );
    Ok(ExitCode::SUCCESS)
}
