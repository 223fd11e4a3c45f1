//! Mesh files: write → read round trips for every format, `write_mesh` refusing broken meshes,
//! readers refusing malformed files with typed errors, and the thesis B-Rep fixture.

use delone::io::ReadErrorKind;
use delone::io::brep::{Brep, Shell, parse_brep, write_brep};
use delone::io::mesh_formats::{
    MeshFormat, WriteError, parse_obj, parse_off, parse_ply, parse_stl, read_mesh,
    write_checked_mesh, write_mesh, write_mesh_as, write_mesh_unchecked, write_to,
};
use delone::mesh::{TriMesh, check};
use delone::predicates::Point3;
use std::path::PathBuf;

fn data(rel: &str) -> PathBuf {
    PathBuf::from(format!("{}/tests/data/{rel}", env!("CARGO_MANIFEST_DIR")))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-io-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn sphere() -> TriMesh {
    read_mesh(data("meshes/sphere966.off")).unwrap()
}

#[test]
fn exact_formats_round_trip_bit_for_bit() {
    let knot = read_mesh(data("meshes/knot1.off")).unwrap();
    for m in [sphere(), knot] {
        for (ext, format) in [
            ("ply", MeshFormat::Ply),
            ("ply", MeshFormat::PlyAscii),
            ("obj", MeshFormat::Obj),
            ("off", MeshFormat::Off),
            ("brep", MeshFormat::Brep),
        ] {
            let p = tmp(&format!("rt-{format:?}.{ext}"));
            write_mesh_as(&p, &m, format).unwrap();
            let back = read_mesh(&p).unwrap();
            assert_eq!(back, m, "{format:?}");
        }
    }
}

#[test]
fn write_mesh_chooses_the_format_by_extension() {
    let m = sphere();
    let p = tmp("by-ext.PLY");
    write_mesh(&p, &m).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    assert!(bytes.starts_with(b"ply\nformat binary_little_endian 1.0\n"));
    let p = tmp("by-ext.off");
    write_mesh(&p, &m).unwrap();
    assert!(
        std::fs::read_to_string(&p)
            .unwrap()
            .starts_with("OFF\n926 1848 0\n")
    );
    assert!(matches!(
        write_mesh(tmp("x.xyz"), &m),
        Err(WriteError::UnknownExtension { .. })
    ));
}

#[test]
fn stl_round_trips_the_f32_rounded_mesh() {
    let m = sphere();
    let p = tmp("rt.stl");
    write_mesh(&p, &m).unwrap();
    let back = read_mesh(&p).unwrap();
    let mut want = m.clone();
    for v in &mut want.vertices {
        *v = Point3::new(v.x as f32 as f64, v.y as f32 as f64, v.z as f32 as f64);
    }
    want.reindex_by_first_use();
    assert_eq!(back, want);
    assert_eq!(std::fs::metadata(&p).unwrap().len(), 84 + 50 * 1848);
    assert!(check(&back).is_ok());
}

#[test]
fn write_mesh_refuses_a_broken_mesh_and_writes_nothing() {
    let mut m = sphere();
    m.triangles.pop();
    let p = tmp("broken.obj");
    let _ = std::fs::remove_file(&p);
    match write_mesh(&p, &m) {
        Err(WriteError::Check { source, .. }) => {
            assert_eq!(source.report().boundary_edges.len(), 3);
            assert!(source.to_string().contains("3 boundary edges"), "{source}");
        }
        other => panic!("expected a check error, got {other:?}"),
    }
    assert!(!p.exists());
    // The unchecked variant writes it.
    write_mesh_unchecked(&p, &m).unwrap();
    assert_eq!(read_mesh(&p).unwrap(), m);
}

#[test]
fn write_checked_mesh_trusts_only_a_matching_ok_report() {
    let good = sphere();
    let good_report = check(&good);
    assert!(good_report.is_ok());
    let p = tmp("prechecked.ply");
    write_checked_mesh(&p, &good, &good_report).unwrap();
    assert_eq!(read_mesh(&p).unwrap(), good);
    // A broken mesh with its own (failed) report, or with the report of another mesh: checked
    // again, refused, nothing written.
    let mut broken = sphere();
    broken.triangles.pop();
    let own = check(&broken);
    for report in [&own, &good_report] {
        let q = tmp("prechecked_broken.ply");
        let _ = std::fs::remove_file(&q);
        assert!(
            matches!(
                write_checked_mesh(&q, &broken, report),
                Err(WriteError::Check { .. })
            ),
            "a broken mesh was written"
        );
        assert!(!q.exists());
    }
}

#[test]
fn stl_refuses_a_mesh_that_f32_rounding_breaks() {
    // Two faces 1e-12 apart: distinct in f64, coincident after rounding to f32.
    let s = sphere();
    let mut two = s.clone();
    let mut other = s.clone();
    for p in &mut other.vertices {
        p.x += 20.0 + 1e-12;
    }
    two.append(&other);
    assert!(check(&two).is_ok());
    assert!(write_mesh(tmp("ok.ply"), &two).is_ok());
    assert!(matches!(
        write_mesh(tmp("rounded.stl"), &two),
        Err(WriteError::Check { .. })
    ));
    // Its f64 report is ok, but STL stores f32: checked again and refused.
    assert!(matches!(
        write_checked_mesh(tmp("rounded2.stl"), &two, &check(&two)),
        Err(WriteError::Check { .. })
    ));
}

#[test]
fn ply_reader_handles_other_properties_and_big_endian() {
    let ascii = "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty float x\n\
        property float y\nproperty uchar red\nproperty float z\nelement face 1\n\
        property uchar flags\nproperty list uchar int vertex_index\nend_header\n\
        0 0 255 0\n1 0 0 0.5\n0 1 7 0\n9 3 0 1 2\n";
    let m = parse_ply(ascii.as_bytes()).unwrap();
    assert_eq!(m.vertices[1], Point3::new(1.0, 0.0, 0.5));
    assert_eq!(m.triangles, vec![[0, 1, 2]]);

    let mut be = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\n\
        property double y\nproperty double z\nelement face 1\n\
        property list uchar uint vertex_indices\nend_header\n"
        .to_vec();
    for p in &m.vertices {
        for c in [p.x, p.y, p.z] {
            be.extend_from_slice(&c.to_be_bytes());
        }
    }
    be.push(3);
    for i in [0u32, 1, 2] {
        be.extend_from_slice(&i.to_be_bytes());
    }
    assert_eq!(parse_ply(&be).unwrap(), m);
    // Truncated binary body.
    let e = parse_ply(&be[..be.len() - 2]).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
    // Data after the declared elements is refused (it was ignored), binary and ASCII (at its
    // line; trailing whitespace is fine); so is an integer out of its type's range.
    let mut longer = be.clone();
    longer.extend_from_slice(&[0, 0, 0, 0]);
    let e = parse_ply(&longer).unwrap_err();
    assert!(e.to_string().contains("4 byte(s) of data after"), "{e}");
    assert!(parse_ply(format!("{ascii}\n  \n").as_bytes()).is_ok());
    let e = parse_ply(format!("{ascii}3 0 1 2\n").as_bytes()).unwrap_err();
    assert_eq!(e.line, Some(17), "{e}");
    let e = parse_ply(ascii.replace("0 0 255 0", "0 0 256 0").as_bytes()).unwrap_err();
    assert!(e.to_string().contains("256 is out of range"), "{e}");
    assert_eq!(e.line, Some(13), "{e}");
}

#[test]
fn malformed_files_give_typed_errors_with_lines() {
    let e = parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(6));
    let e = parse_off("OFF\n1000000000 1 0\n0 0 0\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountTooLarge { .. }), "{e}");
    let e = parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2 0\n").unwrap_err();
    assert!(
        matches!(e.kind, ReadErrorKind::BadFace { face: 0, .. }),
        "{e}"
    );
    assert_eq!(e.line, Some(6));
    let e = parse_off("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::NonFinite { .. }), "{e}");
    assert_eq!(e.line, Some(4));
    let e = parse_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountMismatch { .. }), "{e}");
    let e = parse_off("OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 1 0\n3 0 1 2\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::OutOfRange { .. }), "{e}");

    // 1 2 3 4 is not the square's order: its edges 2-3 and 4-1 cross.
    let e = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3 4\n").unwrap_err();
    assert!(
        matches!(e.kind, ReadErrorKind::BadFace { face: 0, .. }),
        "{e}"
    );
    assert_eq!(e.line, Some(5));
    let e = parse_obj("v 0 0 0\nf 1 2 3\n").unwrap_err();
    assert_eq!(e.line, Some(2));
    let e = parse_obj("v 0 0 x\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::BadNumber { .. }), "{e}");
    let m = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3/1/1 -2//2 -1\n").unwrap();
    assert_eq!(m.triangles, vec![[0, 1, 2]]);

    let mut stl = vec![0u8; 84];
    stl[80] = 200; // 200 facets declared, none present
    let e = parse_stl(&stl).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountMismatch { .. }), "{e}");
    let e = parse_stl(b"solid x\nfacet normal 0 0 0\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
    assert_eq!(e.line, Some(2));

    let e = parse_ply(
        b"ply\nformat ascii 1.0\nelement vertex 99999999\nproperty float x\nend_header\n",
    )
    .unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountTooLarge { .. }), "{e}");

    let e = read_mesh(data("meshes/does-not-exist.off")).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Io(_)), "{e}");
    assert!(e.to_string().contains("does-not-exist.off"));
}

#[test]
fn stl_reader_welds_exactly_equal_vertices_only() {
    // Two facets sharing an edge, plus a third whose vertex differs from one of them by 1 ulp.
    let facets: [[[f32; 3]; 3]; 3] = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        [
            [-0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [f32::from_bits(1.0f32.to_bits() + 1), 0.0, 0.0],
        ],
    ];
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&3u32.to_le_bytes());
    for f in facets {
        b.extend_from_slice(&[0u8; 12]);
        for p in f {
            for c in p {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0, 0]);
    }
    let m = parse_stl(&b).unwrap();
    assert_eq!(m.vertices.len(), 6);
    assert_eq!(m.triangles, vec![[0, 1, 2], [1, 3, 2], [0, 4, 5]]);
}

#[test]
fn the_thesis_example_reads_and_writes_back_to_an_equivalent_shell_set() {
    let text = std::fs::read_to_string(data("brep/thesis_example.brep")).unwrap();
    let b = parse_brep(&text).unwrap();
    assert_eq!(b.shell_sets.len(), 1);
    let shells = &b.shell_sets[0].shells;
    assert_eq!(shells.len(), 2);
    assert_eq!(
        (shells[0].vertices.len(), shells[0].half_edges.len()),
        (8, 36)
    );
    assert_eq!(
        (shells[1].vertices.len(), shells[1].half_edges.len()),
        (18, 60)
    );
    assert_eq!(shells[0].vertices[1], Point3::new(2.404294, -2.154735, 0.0));
    assert!(shells[0].contours.is_empty());
    assert_eq!(
        shells[1].contours,
        vec![
            vec![0, 6, 15, 18, 25, 31, 35, 41, 48],
            vec![43, 36, 27, 23, 13, 59, 54]
        ]
    );

    // Write, read back: equal (the writer keeps what it is given).
    let mut out = Vec::new();
    write_brep(&mut out, &b).unwrap();
    let back = parse_brep(std::str::from_utf8(&out).unwrap()).unwrap();
    assert_eq!(back, b);

    // Recomputing each shell from its mesh gives the same partners and the same loops (up to
    // rotation and order): the file's links agree with the conventions.
    let recomputed = Brep {
        shell_sets: vec![delone::io::brep::ShellSet {
            shells: shells
                .iter()
                .map(|s| Shell::from_mesh(&s.to_mesh()).unwrap())
                .collect(),
        }],
    };
    assert!(recomputed.equivalent(&b));
    assert_ne!(recomputed, b); // the second loop is listed from another start in the file

    // The box is a closed, outward genus-0 shell; the band an open annulus.
    let r0 = check(&shells[0].to_mesh());
    assert!(r0.is_ok(), "{r0}");
    let r1 = check(&shells[1].to_mesh());
    assert_eq!(r1.components[0].boundary_loops, 2);
    assert_eq!(r1.components[0].euler_characteristic, 0);
    assert_eq!(r1.components[0].genus, Some(0));
    assert_eq!(r1.boundary_edges.len(), 16);
}

#[test]
fn brep_of_an_open_mesh_lists_its_boundary_loop() {
    let mut m = sphere();
    let t = m.triangles.remove(0);
    let b = Brep::from_mesh(&m).unwrap();
    let s = &b.shell_sets[0].shells[0];
    assert_eq!(s.contours.len(), 1);
    let l = &s.contours[0];
    assert_eq!(l.len(), 3);
    // The loop runs along the hole, opposite to the removed face.
    for (i, &h) in l.iter().enumerate() {
        let next = l[(i + 1) % 3];
        assert_eq!(s.partners[h as usize], next);
        assert_eq!(s.half_edges[h as usize][1], s.half_edges[next as usize][0]);
        let [a, b] = s.half_edges[h as usize];
        assert!((0..3).any(|k| t[k] == b && t[(k + 1) % 3] == a));
    }
    let mut out = Vec::new();
    write_to(&mut out, &m, MeshFormat::Brep).unwrap();
    let back = parse_brep(std::str::from_utf8(&out).unwrap()).unwrap();
    assert_eq!(back, b);
    assert_eq!(back.to_mesh(), m);
}

#[test]
fn brep_refuses_broken_links() {
    let text = std::fs::read_to_string(data("brep/thesis_example.brep")).unwrap();
    // Break a twin link (0's twin is 3) and a contour.
    for (from, to) in [
        ("0(3) 1(22)", "0(4) 1(22)"),
        ("(7) 43 36 27", "(7) 43 27 36"),
        ("CONTOURS 2", "CONTOURS 1"),
        ("EDGES 36", "EDGES 35"),
    ] {
        assert!(text.contains(from));
        let e = parse_brep(&text.replacen(from, to, 1)).unwrap_err();
        assert!(e.line.is_some(), "{from}: {e}");
    }
}

/// An L-shaped prism (non-convex hexagons at both ends, six quads around) written with
/// polygon faces as OBJ, OFF, ASCII PLY and binary PLY: each reads into the triangles of its
/// faces (4 per hexagon, 2 per quad, in the file's face order), passes the mesh check, and
/// has the prism's volume exactly (3 × 2, the L's area times its height 2).
#[test]
fn polygon_faces_are_cut_into_triangles() {
    // The L: (0,0) (2,0) (2,1) (1,1) (1,2) (0,2); bottom at z = 0 (seen from below: reversed),
    // top at z = 2.
    let l = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ];
    let mut vertices = Vec::new();
    for z in [0.0, 2.0] {
        for &(x, y) in &l {
            vertices.push([x, y, z]);
        }
    }
    let mut faces: Vec<Vec<usize>> = vec![(0..6).rev().collect(), (6..12).collect()];
    for i in 0..6 {
        let j = (i + 1) % 6;
        faces.push(vec![i, j, j + 6, i + 6]);
    }
    let obj: String = vertices
        .iter()
        .map(|v| format!("v {} {} {}\n", v[0], v[1], v[2]))
        .chain(faces.iter().map(|f| {
            let idx: Vec<String> = f.iter().map(|i| (i + 1).to_string()).collect();
            format!("f {}\n", idx.join(" "))
        }))
        .collect();
    let face_lines: Vec<String> = faces
        .iter()
        .map(|f| {
            let idx: Vec<String> = f.iter().map(|i| i.to_string()).collect();
            format!("{} {}\n", f.len(), idx.join(" "))
        })
        .collect();
    let vertex_lines: Vec<String> = vertices
        .iter()
        .map(|v| format!("{} {} {}\n", v[0], v[1], v[2]))
        .collect();
    let off = format!(
        "OFF\n12 {} 0\n{}{}",
        faces.len(),
        vertex_lines.concat(),
        face_lines.concat()
    );
    let header = |format: &str| {
        format!(
            "ply\nformat {format} 1.0\nelement vertex 12\nproperty double x\nproperty double y\n\
             property double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
            faces.len()
        )
    };
    let ply_ascii = format!(
        "{}{}{}",
        header("ascii"),
        vertex_lines.concat(),
        face_lines.concat()
    );
    let mut ply_bin = header("binary_little_endian").into_bytes();
    for v in &vertices {
        for c in v {
            ply_bin.extend_from_slice(&f64::to_le_bytes(*c));
        }
    }
    for f in &faces {
        ply_bin.push(f.len() as u8);
        for &i in f {
            ply_bin.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    let meshes = [
        ("obj", parse_obj(&obj).unwrap()),
        ("off", parse_off(&off).unwrap()),
        ("ply ascii", parse_ply(ply_ascii.as_bytes()).unwrap()),
        ("ply binary", parse_ply(&ply_bin).unwrap()),
    ];
    for (what, m) in &meshes {
        assert_eq!(m.triangles.len(), 4 + 4 + 6 * 2, "{what}");
        // File order: the bottom hexagon's 4 triangles use only vertices 0..6, the top's only
        // 6..12, then each quad's two.
        assert!(m.triangles[..4].iter().flatten().all(|&i| i < 6), "{what}");
        assert!(
            m.triangles[4..8].iter().flatten().all(|&i| i >= 6),
            "{what}"
        );
        for (q, pair) in m.triangles[8..].chunks(2).enumerate() {
            let quad: std::collections::BTreeSet<u32> =
                faces[2 + q].iter().map(|&i| i as u32).collect();
            assert!(
                pair.iter().flatten().all(|i| quad.contains(i)),
                "{what}: quad {q}"
            );
        }
        let report = check(m);
        assert!(report.is_ok(), "{what}: {report:?}");
        assert_eq!(m.signed_volume(), 6.0, "{what}");
    }
    assert_eq!(meshes[0].1.triangles, meshes[1].1.triangles);
    assert_eq!(meshes[1].1.triangles, meshes[2].1.triangles);
    assert_eq!(meshes[2].1.triangles, meshes[3].1.triangles);
}

/// A polygon face with vertices on a straight line (a square with a midpoint on each side)
/// becomes triangles none of which has zero area; and the faces that cannot be cut are refused
/// with the face and the line: a bow tie, a face naming a vertex twice, a face with two
/// vertices, a spike folding back, two vertices at one place, and more vertices than read.
#[test]
fn polygon_faces_with_straight_angles_and_bad_polygons() {
    let octagon = "OFF\n8 1 0\n0 0 0\n1 0 0\n2 0 0\n2 1 0\n2 2 0\n1 2 0\n0 2 0\n0 1 0\n\
                   8 0 1 2 3 4 5 6 7\n";
    let m = parse_off(octagon).unwrap();
    assert_eq!(m.triangles.len(), 6);
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        let cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        assert!(cross > 0.0, "{t:?} of {:?}: no area or turned", m.triangles);
    }
    let area: f64 = m
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) / 2.0
        })
        .sum();
    assert_eq!(area, 4.0);

    let square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 1 1 0\n";
    let cases: [(&str, &str); 6] = [
        ("f 1 2 4 3\n", "its edges 1 and 3 meet"),
        ("f 1 2 3 2\n", "names vertex 1 twice"),
        ("f 1 2\n", "at least 3 vertices"),
        ("f 1 5 2 3\n", "folds back at its vertex 1"),
        ("f 1 2 6 3 4\n", "its vertices 2 and 3 are at one place"),
        // (1,1) twice, not adjacent: the edges from them touch.
        ("f 1 2 3 5 6 4\n", "meet"),
    ];
    for (face, why) in cases {
        let e = parse_obj(&format!("{square}{face}")).unwrap_err();
        assert!(
            matches!(e.kind, ReadErrorKind::BadFace { face: 0, .. }),
            "{face}: {e}"
        );
        assert_eq!(e.line, Some(7), "{face}: {e}");
        assert!(e.to_string().contains(why), "{face}: {e}");
    }
    let big: String = (0..1025)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 1025.0;
            format!("v {} {} 0\n", a.cos(), a.sin())
        })
        .chain(std::iter::once(format!(
            "f {}\n",
            (1..=1025)
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        )))
        .collect();
    let e = parse_obj(&big).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Unsupported(_)), "{e}");
    assert_eq!(e.line, Some(1026));
}

/// ASCII STL, as CAD tools write it: the sphere written as ASCII STL (any keyword case, two
/// solids, names after `solid` and `endsolid`, blank lines) reads back to the same mesh as its
/// binary STL (the coordinates are f32 values, printed exactly), welded, and passes the check;
/// a binary STL whose header starts with "solid" is still read as binary; malformed ASCII STL
/// gives typed errors with lines.
#[test]
fn ascii_stl_reads_like_binary_stl() {
    let m = sphere();
    let mut bin = Vec::new();
    write_to(&mut bin, &m, MeshFormat::Stl).unwrap();
    let from_bin = parse_stl(&bin).unwrap();
    let mut ascii = String::from("solid sphere966 from the tests\n");
    for (k, t) in from_bin.triangles.iter().enumerate() {
        if k == from_bin.triangles.len() / 2 {
            ascii.push_str("endsolid sphere966\n\nSOLID second half\n");
        }
        ascii.push_str("  facet normal 0 0 1e-3\n    OUTER LOOP\n");
        for &i in t {
            let p = from_bin.vertices[i as usize];
            // f32 values print exactly as f64 decimals.
            ascii.push_str(&format!("      vertex {:?} {:?} {:?}\n", p.x, p.y, p.z));
        }
        ascii.push_str("    endloop\n  endfacet\n");
    }
    ascii.push_str("endsolid second half\n");
    let from_ascii = parse_stl(ascii.as_bytes()).unwrap();
    assert_eq!(from_ascii.vertices, from_bin.vertices);
    assert_eq!(from_ascii.triangles, from_bin.triangles);
    assert!(check(&from_ascii).is_ok());
    let path = tmp("ascii.stl");
    std::fs::write(&path, &ascii).unwrap();
    assert_eq!(read_mesh(&path).unwrap().triangles, from_bin.triangles);

    let mut solid_header = bin.clone();
    solid_header[..5].copy_from_slice(b"solid");
    assert_eq!(
        parse_stl(&solid_header).unwrap().triangles,
        from_bin.triangles
    );

    let facet = |body: &str| format!("solid t\nfacet normal 0 0 1\nouter loop\n{body}endsolid t\n");
    let tri = "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
    assert_eq!(
        parse_stl(facet(tri).as_bytes()).unwrap().triangles,
        vec![[0, 1, 2]]
    );
    let cases: [(String, usize, &str); 5] = [
        (
            facet("vertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n"),
            6,
            "with 2 vertices",
        ),
        (
            facet("vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\n"),
            7,
            "more than 3",
        ),
        (
            facet("vertex 0 0 x\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"),
            4,
            "not a number",
        ),
        (
            facet("vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendfacet\n"),
            7,
            "expected \"endloop\"",
        ),
        (
            facet("vertex 0 0 0\nvertex 1e999 0 0\nvertex 0 1 0\nendloop\nendfacet\n"),
            5,
            "not finite",
        ),
    ];
    for (text, line, why) in cases {
        let e = parse_stl(text.as_bytes()).unwrap_err();
        assert_eq!(e.line, Some(line), "{text}: {e}");
        assert!(e.to_string().contains(why), "{text}: {e}");
    }
}
