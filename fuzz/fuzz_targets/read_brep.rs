//! Oracle: arbitrary text read as a B-Rep file (`parse_brep`) gives `Ok` or a typed `ReadError`
//! (one line, its line inside the file), never a panic, and no allocation sized by an unchecked
//! count. On `Ok` the shells are internally consistent (three half-edges per face, every index
//! in range, every coordinate finite) and writing them (`write_brep`) and reading that back
//! gives the same B-Rep exactly; the concatenated mesh has as many vertices and faces as the
//! shells.
#![no_main]

#[path = "common/mod.rs"]
mod common;

use delone::io::brep::{parse_brep, write_brep};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match parse_brep(text) {
        Err(e) => common::check_error(&e, Some(text)),
        Ok(b) => {
            let (mut nv, mut nf) = (0, 0);
            for s in b.shell_sets.iter().flat_map(|s| &s.shells) {
                let v = s.vertices.len() as u64;
                let h = s.half_edges.len() as u64;
                assert_eq!(h % 3, 0, "half-edges not a multiple of 3");
                assert_eq!(s.partners.len() as u64, h);
                assert!(s.half_edges.iter().flatten().all(|&i| (i as u64) < v));
                assert!(s.partners.iter().all(|&p| (p as u64) < h));
                assert!(s.contours.iter().flatten().all(|&e| (e as u64) < h));
                assert!(
                    s.vertices
                        .iter()
                        .all(|p| p.x.is_finite() && p.y.is_finite() && p.z.is_finite())
                );
                nv += s.vertices.len();
                nf += s.half_edges.len() / 3;
            }
            let m = b.to_mesh();
            assert_eq!((m.vertices.len(), m.triangles.len()), (nv, nf));
            let mut buf = Vec::new();
            write_brep(&mut buf, &b).unwrap();
            let again = std::str::from_utf8(&buf).unwrap();
            match parse_brep(again) {
                Ok(b2) => assert_eq!(b2, b, "B-Rep write/read round trip differs"),
                Err(e) => panic!("written B-Rep is refused: {e}"),
            }
        }
    }
});
