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
        outln!("{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        outln!("{}: {report}", args.mesh.display())?;
        print_examples(&report)?;
    }
    Ok(if report.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The first few offending elements of each defect list (all of them are in `--json`).
fn print_examples(r: &crate::mesh::MeshReport) -> Result<(), String> {
    const SHOWN: usize = 5;
    fn show<T: std::fmt::Debug>(what: &str, items: &[T]) -> Result<(), String> {
        if items.is_empty() {
            return Ok(());
        }
        let list: Vec<String> = items.iter().take(SHOWN).map(|i| format!("{i:?}")).collect();
        let more = if items.len() > SHOWN { ", …" } else { "" };
        outln!("  {what}: {}{more}", list.join(", "))
    }
    let ids = |v: &[[crate::mesh::VertexId; 2]]| -> Vec<[u32; 2]> {
        v.iter().map(|e| [e[0].0, e[1].0]).collect()
    };
    let faces = |v: &[[crate::mesh::FaceId; 2]]| -> Vec<[u32; 2]> {
        v.iter().map(|e| [e[0].0, e[1].0]).collect()
    };
    let one = |v: &[crate::mesh::FaceId]| -> Vec<u32> { v.iter().map(|f| f.0).collect() };
    show(
        "vertices with bad coordinates",
        &r.bad_coordinate_vertices
            .iter()
            .map(|v| v.0)
            .collect::<Vec<_>>(),
    )?;
    show("faces with an index out of range", &one(&r.bad_index_faces))?;
    show(
        "faces with a repeated vertex",
        &one(&r.repeated_vertex_faces),
    )?;
    show("boundary edges (vertex pairs)", &ids(&r.boundary_edges))?;
    show("non-manifold edges", &ids(&r.non_manifold_edges))?;
    show(
        "non-manifold vertices",
        &r.non_manifold_vertices
            .iter()
            .map(|v| v.0)
            .collect::<Vec<_>>(),
    )?;
    show("inconsistently oriented edges", &ids(&r.inconsistent_edges))?;
    show("zero-area faces", &one(&r.zero_area_faces))?;
    show("duplicate faces (face pairs)", &faces(&r.duplicate_faces))?;
    show(
        "self-intersecting faces (face pairs)",
        &faces(&r.self_intersections),
    )?;
    Ok(())
}
