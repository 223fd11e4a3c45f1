//! `delone check MESH [--json]`: runs the mesh checker ([`crate::mesh::check()`]) on a mesh file
//! (.obj, .off, .ply, .stl, .brep) and prints its report, as text or JSON. Exit status 0 when
//! the mesh passes ([`crate::mesh::MeshReport::is_ok`]: a closed, consistently and outward
//! oriented 2-manifold without self-intersections or zero-area faces), 1 when it does not; a
//! file that cannot be read is an error (one line, exit status 2).

use super::{CheckArgs, CliResult};
use crate::io::mesh_formats::read_mesh;
use crate::mesh::check;
use std::process::ExitCode;

pub fn run(args: CheckArgs) -> CliResult {
    let mesh = read_mesh(&args.mesh)?;
    let report = check(&mesh);
    if args.json {
        let mut v = serde_json::to_value(&report)?;
        if let Some(o) = v.as_object_mut() {
            o.insert("ok".into(), serde_json::Value::Bool(report.is_ok()));
            o.insert(
                "file".into(),
                serde_json::Value::String(args.mesh.display().to_string()),
            );
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("{}: {report}", args.mesh.display());
    }
    Ok(if report.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
