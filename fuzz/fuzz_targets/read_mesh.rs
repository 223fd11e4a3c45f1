//! Oracle: arbitrary bytes read as OBJ, OFF, STL (binary or ASCII) and PLY (`parse_obj`, `parse_off`,
//! `parse_stl`, `parse_ply`, what `delone check` reads) give `Ok` or a typed `ReadError` (one
//! line, its line inside the file), never a panic, and no allocation sized by an unchecked
//! count. On `Ok`: every face index is in range, every coordinate is finite and in the exact
//! range, and writing the mesh as OFF and as binary PLY and reading it back gives exactly the
//! same vertices and triangles.
#![no_main]

#[path = "common/mod.rs"]
mod common;

use delone::io::ReadError;
use delone::io::mesh_formats::{MeshFormat, parse_obj, parse_off, parse_ply, parse_stl, write_to};
use delone::mesh::TriMesh;
use delone::predicates::EXACT_RANGE;
use libfuzzer_sys::fuzz_target;

type Parse = fn(&[u8]) -> Result<TriMesh, ReadError>;

fn off_bytes(b: &[u8]) -> Result<TriMesh, ReadError> {
    parse_off(std::str::from_utf8(b).expect("the OFF writer writes UTF-8"))
}

fn check_mesh(m: &TriMesh) {
    let n = m.vertices.len() as u64;
    assert!(
        m.triangles.iter().flatten().all(|&i| (i as u64) < n),
        "index out of range"
    );
    assert!(
        m.vertices.iter().all(|p| [p.x, p.y, p.z]
            .iter()
            .all(|&c| c.is_finite() && EXACT_RANGE.contains(c))),
        "coordinate outside the exact range"
    );
    let formats: [(MeshFormat, Parse); 2] =
        [(MeshFormat::Off, off_bytes), (MeshFormat::Ply, parse_ply)];
    for (format, parse) in formats {
        let mut buf = Vec::new();
        write_to(&mut buf, m, format).unwrap();
        match parse(&buf) {
            Ok(back) => {
                assert_eq!(back.vertices, m.vertices, "{format:?} round trip: vertices");
                assert_eq!(
                    back.triangles, m.triangles,
                    "{format:?} round trip: triangles"
                );
            }
            Err(e) => panic!("written {format:?} is refused: {e}"),
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let text = std::str::from_utf8(data).ok();
    if let Some(t) = text {
        for r in [parse_obj(t), parse_off(t)] {
            match r {
                Ok(m) => check_mesh(&m),
                Err(e) => common::check_error(&e, Some(t)),
            }
        }
    }
    for r in [parse_stl(data), parse_ply(data)] {
        match r {
            Ok(m) => check_mesh(&m),
            Err(e) => common::check_error(&e, text),
        }
    }
});
