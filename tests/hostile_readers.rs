//! Hostile-input catalogue (issue 8), text readers: SLC / CNT, `.contour`, B-Rep and the mesh
//! formats. Every case asserts the error kind and where it points (1-based file line, contour
//! index in file order, level index); the 10^6-vertex contour must be read.
//!
//! Line numbers are counted by hand from the inline texts (each test's text is short).

use delone::contour::{ContourDefect, Repair};
use delone::io::brep::parse_brep;
use delone::io::mesh_formats::{parse_obj, parse_off, parse_ply, parse_stl};
use delone::io::read::{ContourInput, Format, ReadOptions, read_contours_from_bytes};
use delone::io::{ReadError, ReadErrorKind};

fn read(bytes: &[u8], format: Format) -> Result<ContourInput, ReadError> {
    read_contours_from_bytes(bytes, format, &ReadOptions::default())
}

fn slc_err(text: &str) -> ReadError {
    match read(text.as_bytes(), Format::Slc) {
        Ok(i) => panic!("accepted: {:?}", i.sections),
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.contains('\n'), "not one line: {msg}");
            e
        }
    }
}

/// The level index and defect of a validation error.
fn defect(e: &ReadError) -> (usize, &ContourDefect) {
    match &e.kind {
        ReadErrorKind::Contour { level, defect } => (*level, defect),
        k => panic!("not a contour defect: {k:?}"),
    }
}

/// A valid triangle on z = 0 (contour 0, lines 3–8), then a second slice at `z` holding one
/// contour with `pts` (contour 1): its vertex k is on line 11 + k.
fn second(z: &str, pts: &[&str]) -> String {
    format!(
        "SLC 0\nS 2\nv 3 z 0\n{{\n0 0\n4 0\n0 4\n}}\nv {} z {z}\n{{\n{}\n}}\n",
        pts.len(),
        pts.join("\n")
    )
}

// ---- SLC / CNT: structure and counts ----------------------------------------------------

#[test]
fn slc_empty_file() {
    let e = slc_err("");
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
    assert_eq!(e.line, Some(1));
}

#[test]
fn slc_blank_lines_only() {
    let e = slc_err("\n\n  \n");
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
    assert_eq!(e.line, Some(3));
}

#[test]
fn slc_header_only() {
    let e = slc_err("SLC 0\n");
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
    assert_eq!(e.line, Some(1));
}

#[test]
fn slc_truncated_inside_a_point() {
    let e = slc_err("SLC 0\nS 1\nv 3 z 0\n{\n0 0\n1 0\n0");
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
    assert_eq!(e.line, Some(7));
}

#[test]
fn slc_truncated_before_closing_brace() {
    let e = slc_err("S 1\nv 3 z 0\n{ 0 0\n1 0\n0 1\n");
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
    assert_eq!((e.line, e.contour), (Some(5), Some(0)));
}

#[test]
fn slc_slice_count_1e12() {
    let e = slc_err("S 1000000000000\nv 3 z 0\n{ 0 0 1 0 0 1 }\n");
    match &e.kind {
        ReadErrorKind::CountTooLarge { count, limit, .. } => {
            assert_eq!(*count, 1_000_000_000_000);
            assert!(*limit < 10, "limit {limit} not bounded by the file");
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(e.line, Some(1));
}

#[test]
fn slc_vertex_count_1e12() {
    let e = slc_err("S 1\nv 1000000000000 z 0\n{ 0 0 1 0 0 1 }\n");
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountTooLarge {
                count: 1_000_000_000_000,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.line, Some(2));
}

#[test]
fn slc_count_beyond_u64() {
    let e = slc_err("S 99999999999999999999999\n");
    assert!(matches!(e.kind, ReadErrorKind::BadNumber { .. }), "{e}");
    assert_eq!(e.line, Some(1));
}

#[test]
fn slc_negative_count() {
    let e = slc_err("S 1\nv -3 z 0\n{ 0 0 1 0 0 1 }\n");
    assert!(matches!(e.kind, ReadErrorKind::BadNumber { .. }), "{e}");
    assert_eq!(e.line, Some(2));
}

#[test]
fn slc_more_points_than_declared() {
    let e = slc_err("S 1\nv 3 z 0\n{\n0 0\n1 0\n0 1\n1 1\n}\n");
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountMismatch {
                declared: 3,
                found: 4,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!((e.line, e.contour), (Some(7), Some(0)));
}

#[test]
fn slc_fewer_points_than_declared() {
    // The slice declares 5 vertices, its contour has 3: the next token (line 4) is not a "{".
    let e = slc_err("S 2\nv 5 z 0\n{ 0 0 1 0 0 1 }\nv 3 z 1\n{ 0 0 1 0 0 1 }\n");
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(4));
}

#[test]
fn slc_trailing_garbage() {
    let e = slc_err("S 1\nv 3 z 0\n{ 0 0 1 0 0 1 }\nextra\n");
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(4));
}

#[test]
fn slc_mode_2() {
    let e = slc_err("SLC 2\nS 1\n");
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(1));
}

#[test]
fn slc_not_utf8() {
    let e = read(b"S 1\nv 3 z 0\n{ 0 0 \xff 0 0 4 }\n", Format::Slc).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(3));
}

#[test]
fn slc_bad_number() {
    let e = slc_err(&second("1", &["0 0", "4 zero", "0 4"]));
    assert!(
        matches!(&e.kind, ReadErrorKind::BadNumber { token } if token == "zero"),
        "{e}"
    );
    assert_eq!(e.line, Some(12));
}

// ---- SLC / CNT: coordinates --------------------------------------------------------------

#[test]
fn slc_nan_coordinate() {
    let e = slc_err(&second("1", &["0 0", "nan 0", "0 4"]));
    let (level, d) = defect(&e);
    assert!(matches!(d, ContourDefect::NonFinite { vertex: 1, value } if value.is_nan()));
    assert_eq!((level, e.line, e.contour), (1, Some(12), Some(1)));
}

#[test]
fn slc_plus_infinity() {
    let e = slc_err(&second("1", &["0 0", "4 inf", "0 4"]));
    let (level, d) = defect(&e);
    assert_eq!(
        d,
        &ContourDefect::NonFinite {
            vertex: 1,
            value: f64::INFINITY
        }
    );
    assert_eq!((level, e.line, e.contour), (1, Some(12), Some(1)));
}

#[test]
fn slc_minus_infinity() {
    let e = slc_err(&second("1", &["0 0", "4 0", "-inf 4"]));
    let (_, d) = defect(&e);
    assert_eq!(
        d,
        &ContourDefect::NonFinite {
            vertex: 2,
            value: f64::NEG_INFINITY
        }
    );
    assert_eq!((e.line, e.contour), (Some(13), Some(1)));
}

#[test]
fn slc_1e308() {
    let e = slc_err(&second("1", &["0 0", "1e308 0", "0 4"]));
    let (_, d) = defect(&e);
    assert_eq!(
        d,
        &ContourDefect::OutOfRange {
            vertex: 1,
            value: 1e308
        }
    );
    assert_eq!((e.line, e.contour), (Some(12), Some(1)));
}

#[test]
fn slc_subnormal() {
    let e = slc_err(&second("1", &["0 0", "4 5e-324", "0 4"]));
    let (_, d) = defect(&e);
    assert_eq!(
        d,
        &ContourDefect::OutOfRange {
            vertex: 1,
            value: 5e-324
        }
    );
    assert_eq!((e.line, e.contour), (Some(12), Some(1)));
}

#[test]
fn slc_nan_level_z() {
    let e = slc_err(&second("nan", &["0 0", "4 0", "0 4"]));
    // Refused where it is written (before the levels are sorted, which put NaN last).
    assert!(matches!(e.kind, ReadErrorKind::NonFinite { .. }), "{e}");
    assert_eq!(e.line, Some(9), "{e}");
}

// ---- SLC / CNT: contour geometry ---------------------------------------------------------

#[test]
fn slc_two_points() {
    let e = slc_err(&second("1", &["0 0", "4 0"]));
    let (level, d) = defect(&e);
    assert_eq!(d, &ContourDefect::TooFewVertices { distinct: 2 });
    assert_eq!((level, e.line, e.contour), (1, Some(11), Some(1)));
}

#[test]
fn slc_bow_tie() {
    let e = slc_err(&second("1", &["0 0", "4 4", "4 0", "0 4"]));
    let (_, d) = defect(&e);
    match d {
        ContourDefect::SelfIntersection {
            edge,
            other_edge,
            proper,
        } => {
            assert!(*proper);
            let mut pair = [*edge, *other_edge];
            pair.sort();
            assert_eq!(pair, [0, 2]);
        }
        d => panic!("{d:?}"),
    }
    assert_eq!(e.contour, Some(1));
}

#[test]
fn slc_repeated_point() {
    let e = slc_err(&second("1", &["0 0", "4 0", "4 0", "0 4"]));
    let (_, d) = defect(&e);
    assert_eq!(d, &ContourDefect::RepeatedPoint { vertex: 2 });
    assert_eq!((e.line, e.contour), (Some(13), Some(1)));
}

#[test]
fn slc_closing_vertex_written_again_is_removed_and_reported() {
    // The first point written again at the end (an explicitly closed ring, as many exporters
    // write one): removed without consent, reported on the last vertex with its line.
    let text = second("1", &["0 0", "4 0", "0 4", "0 0"]);
    let input = read(text.as_bytes(), Format::Slc).expect("explicit closure is accepted");
    assert_eq!(
        input.stack.as_ref().unwrap().levels[1].contours[0]
            .points
            .len(),
        3
    );
    match input.repairs.as_slice() {
        [
            Repair::RemovedClosingPoint {
                level: 1,
                contour: 0,
                source,
                vertex: 3,
            },
        ] => assert_eq!((source.line, source.contour_index), (Some(14), 1)),
        r => panic!("repairs {r:?}"),
    }
    // Written twice: one closing point goes, the other is still a repeated point.
    let e = slc_err(&second("1", &["0 0", "4 0", "0 4", "0 0", "0 0"]));
    let (_, d) = defect(&e);
    assert_eq!(d, &ContourDefect::RepeatedPoint { vertex: 3 });
    // A triangle "a b a" is not a closed ring: refused as before.
    let e = slc_err(&second("1", &["0 0", "4 0", "0 0"]));
    let (_, d) = defect(&e);
    assert_eq!(d, &ContourDefect::RepeatedPoint { vertex: 2 });
}

#[test]
fn slc_collinear_contour() {
    let e = slc_err(&second("1", &["0 0", "1 1", "2 2"]));
    let (_, d) = defect(&e);
    assert_eq!(d, &ContourDefect::ZeroArea);
    assert_eq!(e.contour, Some(1));
}

#[test]
fn slc_contour_touching_another() {
    // Two triangles of one level sharing the vertex (4, 0).
    let e = slc_err("S 1\nv 6 z 0\n{ 0 0 4 0 0 4 }\n{ 4 0 8 0 8 4 }\n");
    let (level, d) = defect(&e);
    match d {
        ContourDefect::ContoursMeet {
            other_contour,
            proper,
            ..
        } => {
            assert!(!proper, "touching is not a proper crossing");
            let mut pair = [e.contour.unwrap(), *other_contour];
            pair.sort();
            assert_eq!(pair, [0, 1]);
        }
        d => panic!("{d:?}"),
    }
    assert_eq!(level, 0);
}

#[test]
fn slc_two_contours_crossing() {
    let e = slc_err("S 1\nv 8 z 0\n{ 0 0 4 0 4 4 0 4 }\n{ 2 2 6 2 6 6 2 6 }\n");
    let (_, d) = defect(&e);
    match d {
        ContourDefect::ContoursMeet {
            other_contour,
            proper,
            ..
        } => {
            assert!(*proper);
            let mut pair = [e.contour.unwrap(), *other_contour];
            pair.sort();
            assert_eq!(pair, [0, 1]);
        }
        d => panic!("{d:?}"),
    }
}

#[test]
fn slc_empty_slice() {
    // An empty slice is read as a level without contours, and reported.
    let i = read(b"S 2\nv 0 z 0\nv 3 z 1\n{ 0 0 4 0 0 4 }\n", Format::Slc).unwrap();
    let st = i.stack.as_ref().unwrap();
    assert_eq!(st.levels.len(), 2);
    assert!(st.levels[0].contours.is_empty());
    assert_eq!(
        i.sections.sections.len(),
        1,
        "no section for the empty level"
    );
    assert!(matches!(
        i.repairs.as_slice(),
        [delone::contour::Repair::LevelWithoutContours { level: 0, z }] if *z == 0.0
    ));
}

#[test]
fn slc_levels_with_equal_z() {
    let e = slc_err("S 2\nv 3 z 1\n{ 0 0 4 0 0 4 }\nv 3 z 1\n{ 0 0 4 0 0 4 }\n");
    let (level, d) = defect(&e);
    assert_eq!(
        d,
        &ContourDefect::LevelOrder {
            previous: 1.0,
            z: 1.0
        }
    );
    assert_eq!((level, e.line), (1, Some(5)));
}

#[test]
fn slc_levels_out_of_order_are_sorted() {
    // A parallel format's slices may come in any z order: they are sorted, the contours keep
    // their file indices.
    let i = read(
        b"S 2\nv 3 z 5\n{ 0 0 4 0 0 4 }\nv 3 z 1\n{ 0 0 2 0 0 2 }\n",
        Format::Slc,
    )
    .unwrap();
    let st = i.stack.unwrap();
    let zs: Vec<f64> = st.levels.iter().map(|l| l.z).collect();
    assert_eq!(zs, [1.0, 5.0]);
    assert_eq!(st.levels[0].contours[0].source.contour_index, 1);
    assert_eq!(st.levels[0].contours[0].source.line, Some(5));
}

#[test]
fn slc_crlf_line_endings() {
    let e = slc_err(&second("1", &["0 0", "4 0"]).replace('\n', "\r\n"));
    assert_eq!((e.line, e.contour), (Some(11), Some(1)));
}

// ---- SLC 1: planes -----------------------------------------------------------------------

#[test]
fn slc1_contour_off_its_axis_plane() {
    let e = slc_err("SLC 1\nS 1\nv 3\no 0 0 0\nn 0 0 1\n{\n0 0 0\n4 0 0\n0 4 1\n}\n");
    let (level, d) = defect(&e);
    assert_eq!(d, &ContourDefect::OffPlane { vertex: 2 });
    assert_eq!((level, e.line, e.contour), (0, Some(9), Some(0)));
}

#[test]
fn slc1_non_planar_contour_on_oblique_plane() {
    // Plane x + y + z = 0; vertex 3 (line 10) is 0.25 off it (z = 1.75 instead of 1.5). The
    // projection (x, y) is a convex quadrilateral. Default: accepted and reported; exact
    // planarity: refused at the vertex that is not on the reference triangle's plane.
    let text = "SLC 1\nS 1\nv 4\no 0 0 0\nn 1 1 1\n{\n1 -1 0\n0 1 -1\n-1 0 1\n0 -1.5 1.75\n}\n";
    let i = read(text.as_bytes(), Format::Slc).unwrap();
    assert!(
        i.repairs
            .iter()
            .any(|r| matches!(r, Repair::NotExactlyPlanar { contour: 0, .. })),
        "{:?}",
        i.repairs
    );
    let e = read_contours_from_bytes(
        text.as_bytes(),
        Format::Slc,
        &ReadOptions {
            planarity: delone::contour::Planarity::Exact,
            ..Default::default()
        },
    )
    .unwrap_err();
    let (_, d) = defect(&e);
    match d {
        ContourDefect::NonPlanar { vertex } => assert_eq!(e.line, Some(7 + vertex)),
        d => panic!("{d:?}"),
    }
    assert_eq!(e.contour, Some(0));
}

#[test]
fn slc1_zero_normal() {
    let e = slc_err("SLC 1\nS 1\nv 3\no 0 0 0\nn 0 0 0\n{\n0 0 0\n4 0 0\n0 4 0\n}\n");
    let (level, d) = defect(&e);
    assert_eq!(d, &ContourDefect::DegeneratePlane);
    assert_eq!(level, 0);
}

#[test]
fn slc1_nan_plane_origin() {
    let e = slc_err("SLC 1\nS 1\nv 3\no nan 0 0\nn 0 0 1\n{\n0 0 0\n4 0 0\n0 4 0\n}\n");
    assert!(matches!(e.kind, ReadErrorKind::NonFinite { .. }), "{e}");
    assert_eq!(e.line, Some(4), "{e}");
}

#[test]
fn slc1_origin_given_twice() {
    let e = slc_err("SLC 1\nS 1\nv 3\no 0 0 0\no 0 0 1\n{\n0 0 0\n4 0 0\n0 4 0\n}\n");
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(5));
}

// ---- a contour of 10^6 vertices -----------------------------------------------------------

#[test]
fn slc_million_vertex_contour_is_read() {
    // A regular 10^6-gon of radius 10^6 (edges ~6.3 long; f64 rounding of cos/sin moves the
    // vertices by ~1e-10, so the polygon stays simple), on two levels.
    let n = 1_000_000usize;
    let mut text = String::with_capacity(50 * n);
    text.push_str(&format!("SLC 0\nS 2\nv {n} z 0\n{{\n"));
    let mut body = String::with_capacity(25 * n);
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        body.push_str(&format!("{:?} {:?}\n", 1e6 * a.cos(), 1e6 * a.sin()));
    }
    text.push_str(&body);
    text.push_str("}\nv 3 z 1\n{\n0 0\n4 0\n0 4\n}\n");
    let i = read(text.as_bytes(), Format::Slc).unwrap();
    let st = i.stack.unwrap();
    assert_eq!(st.levels[0].contours[0].points.len(), n);
    assert_eq!(st.point_count(), n + 3);
    assert!(i.repairs.is_empty());
}

// ---- .contour ----------------------------------------------------------------------------

fn contour_err(text: &str) -> ReadError {
    match read(text.as_bytes(), Format::Contour) {
        Ok(i) => panic!("accepted: {:?}", i.sections),
        Err(e) => {
            assert!(!e.to_string().contains('\n'));
            e
        }
    }
}

/// One plane z = 0 (`0 0 1 0`) with a unit square of material 1 (outside 0): vertices on lines
/// 4–7, edges on lines 8–11.
const SQUARE: &str =
    "1\n0 0 1 0\n4 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n";

#[test]
fn contour_valid_square_reads() {
    let i = read(SQUARE.as_bytes(), Format::Contour).unwrap();
    assert_eq!(i.sections.contour_count(), 1);
    assert_eq!(i.material, Some(1));
}

#[test]
fn contour_empty_file() {
    let e = contour_err("");
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
}

#[test]
fn contour_plane_count_1e12() {
    let e = contour_err(&SQUARE.replacen('1', "1000000000000", 1));
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountTooLarge {
                count: 1_000_000_000_000,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.line, Some(1));
}

#[test]
fn contour_edge_count_1e12() {
    let e = contour_err(&SQUARE.replace("4 4\n", "4 1000000000000\n"));
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountTooLarge {
                count: 1_000_000_000_000,
                ..
            }
        ),
        "{e}"
    );
    // The PLY reader gives no line for a header count (the "element vertex" line is 3).
    assert!(e.line.is_none() || e.line == Some(3), "{e}");
}

#[test]
fn contour_truncated() {
    let cut = &SQUARE[..SQUARE.find("2 3 1 0").unwrap()];
    let e = contour_err(cut);
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::UnexpectedEof { .. } | ReadErrorKind::CountTooLarge { .. }
        ),
        "{e}"
    );
}

#[test]
fn contour_edge_beyond_the_vertices() {
    let e = contour_err(&SQUARE.replace("3 0 1 0", "3 7 1 0"));
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(11));
}

#[test]
fn contour_material_label_too_large() {
    let e = contour_err(&SQUARE.replace("3 0 1 0", "3 0 1 4294967296"));
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(11));
}

#[test]
fn contour_open_curve() {
    // Edge 3–0 bounds nothing: vertices 3 and 0 have degree 1 on material 1's boundary.
    let e = contour_err(&SQUARE.replace("3 0 1 0", "3 0 0 0"));
    match e.kind {
        ReadErrorKind::Junction {
            plane: 0,
            vertex,
            degree: 1,
        } => assert!(vertex == 0 || vertex == 3),
        k => panic!("{k:?}"),
    }
    assert!(e.line == Some(4) || e.line == Some(7), "{e}");
}

#[test]
fn contour_junction_of_degree_3() {
    // A fifth vertex (line 8) and an edge 1–4 with material 1 on one side: vertex 1 has degree 3.
    let text = "1\n0 0 1 0\n5 5\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n1 4 1 0\n";
    let e = contour_err(text);
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::Junction {
                plane: 0,
                vertex: 1,
                degree: 3
            }
        ),
        "{e}"
    );
    assert_eq!(e.line, Some(5));
}

#[test]
fn contour_missing_material() {
    let e = read_contours_from_bytes(
        SQUARE.as_bytes(),
        Format::Contour,
        &ReadOptions {
            material: Some(7),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
}

#[test]
fn contour_nan_vertex() {
    let e = contour_err(&SQUARE.replacen("1 1 0\n", "1 nan 0\n", 1));
    let (_, d) = defect(&e);
    assert!(matches!(d, ContourDefect::NonFinite { .. }), "{e}");
    assert_eq!((e.line, e.contour), (Some(6), Some(0)));
}

#[test]
fn contour_vertex_off_its_plane() {
    // The plane is z = 0 (axis-aligned): a vertex at z = 1 is off it, exactly.
    let e = contour_err(&SQUARE.replacen("1 1 0\n", "1 1 1\n", 1));
    let (_, d) = defect(&e);
    assert!(matches!(d, ContourDefect::OffPlane { .. }), "{e}");
    assert_eq!((e.line, e.contour), (Some(6), Some(0)));
}

#[test]
fn contour_infinite_plane_coefficient() {
    let e = contour_err(&SQUARE.replace("0 0 1 0\n", "0 0 inf 0\n"));
    let (_, d) = defect(&e);
    assert_eq!(d, &ContourDefect::DegeneratePlane, "{e}");
}

// ---- B-Rep -------------------------------------------------------------------------------

const BREP: &str = include_str!("data/brep/thesis_example.brep");

fn brep_err(text: &str) -> ReadError {
    match parse_brep(text) {
        Ok(_) => panic!("accepted"),
        Err(e) => {
            assert!(!e.to_string().contains('\n'));
            e
        }
    }
}

#[test]
fn brep_empty() {
    let e = brep_err("");
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
}

#[test]
fn brep_truncated() {
    let cut = &BREP[..BREP.find("FACES 20").unwrap()];
    let e = brep_err(cut);
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
}

#[test]
fn brep_shell_set_count_1e12() {
    let e = brep_err(&BREP.replacen("NUM_SHELL_SETS 1", "NUM_SHELL_SETS 1000000000000", 1));
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountTooLarge {
                count: 1_000_000_000_000,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.line, Some(1));
}

#[test]
fn brep_edges_not_three_per_face() {
    let e = brep_err(&BREP.replacen("FACES 12", "FACES 11", 1));
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountMismatch {
                declared: 36,
                found: 33,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn brep_nan_coordinate() {
    let e = brep_err(&BREP.replacen("2.404294 -2.154735 10", "2.404294 nan 10", 1));
    assert!(matches!(e.kind, ReadErrorKind::BadNumber { .. }), "{e}");
}

#[test]
fn brep_1e308_coordinate() {
    let e = brep_err(&BREP.replacen("2.404294 -2.154735 10", "2.404294 1e308 10", 1));
    assert!(matches!(e.kind, ReadErrorKind::OutOfRange { .. }), "{e}");
}

#[test]
fn brep_contour_half_edge_beyond_u32() {
    // 4294967296 = 2^32: must be refused as out of range, not read as half-edge 0.
    let e = brep_err(&BREP.replacen("(9) 0 6", "(9) 4294967296 6", 1));
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(42));
}

#[test]
fn brep_partner_out_of_range() {
    let e = brep_err(&BREP.replacen("0(3)", "0(99)", 1));
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
}

// ---- mesh formats (what `delone check` reads) ---------------------------------------------

#[test]
fn off_vertex_count_1e12() {
    let e = parse_off("OFF\n1000000000000 1 0\n0 0 0\n").unwrap_err();
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountTooLarge {
                count: 1_000_000_000_000,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.line, Some(2));
}

#[test]
fn off_nan_vertex() {
    let e = parse_off("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::NonFinite { .. }), "{e}");
    assert_eq!(e.line, Some(4));
}

#[test]
fn obj_face_index_out_of_range() {
    let e = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(4));
}

#[test]
fn obj_relative_index_before_the_first_vertex_is_named_as_written() {
    // `-4` after three vertices reaches before the first one; the message gives `-4`, not the
    // index it would have been turned into (0).
    let e = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(4));
    let msg = e.to_string();
    assert!(
        msg.contains("-4") && msg.contains("3 vertices read so far"),
        "{msg}"
    );
    // Relative indices inside the range still read.
    let m = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n").unwrap();
    assert_eq!(m.triangles, vec![[0, 1, 2]]);
}

#[test]
fn stl_truncated() {
    let mut b = vec![b' '; 80];
    b.extend_from_slice(&2u32.to_le_bytes());
    b.extend_from_slice(&[0u8; 60]);
    let e = parse_stl(&b).unwrap_err();
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::UnexpectedEof { .. }
                | ReadErrorKind::CountMismatch { .. }
                | ReadErrorKind::CountTooLarge { .. }
        ),
        "{e}"
    );
}

#[test]
fn stl_triangle_count_4e9() {
    let mut b = vec![b' '; 80];
    b.extend_from_slice(&u32::MAX.to_le_bytes());
    b.extend_from_slice(&[0u8; 50]);
    let e = parse_stl(&b).unwrap_err();
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountMismatch { .. } | ReadErrorKind::CountTooLarge { .. }
        ),
        "{e}"
    );
}

#[test]
fn ply_vertex_count_1e12() {
    let text = "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n";
    let e = parse_ply(text.as_bytes()).unwrap_err();
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountTooLarge {
                count: 1_000_000_000_000,
                ..
            }
        ),
        "{e}"
    );
    // The PLY reader gives no line for a header count (the "element vertex" line is 3).
    assert!(e.line.is_none() || e.line == Some(3), "{e}");
}

#[test]
fn ply_property_declared_twice_is_refused() {
    // Two `x` properties: which one is the vertex's x cannot be known, so the file is refused
    // at the second declaration (line 5), not read with one of them.
    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n9 0 0 0\n9 1 0 0\n9 0 1 0\n3 0 1 2\n";
    let e = parse_ply(text.as_bytes()).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, Some(5), "{e}");
    assert!(e.to_string().contains("\"x\" twice"), "{e}");
    // Without the second x the same data reads.
    let ok = text.replacen("property float x\n", "property float w\n", 1);
    assert_eq!(parse_ply(ok.as_bytes()).unwrap().triangles.len(), 1);
}

/// A decimal with a non-zero digit that rounds to 0 in f64 (`1e-400`) is refused at its line
/// by every text mesh reader, as by the contour readers, not read as 0; an exact `0e5` or
/// `-0.0` is a zero like any other.
#[test]
fn mesh_readers_refuse_a_decimal_that_underflows() {
    let too_small = |e: &ReadError, line: usize| {
        assert!(
            matches!(&e.kind, ReadErrorKind::TooSmall { token } if token == "1e-400"),
            "{e}"
        );
        assert_eq!(e.line, Some(line), "{e}");
    };
    too_small(
        &parse_obj("v 0 0 0\nv 1 0 0\nv 0 1e-400 0\nf 1 2 3\n").unwrap_err(),
        3,
    );
    too_small(
        &parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e-400 0\n3 0 1 2\n").unwrap_err(),
        5,
    );
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
               property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
               end_header\n0 0 0\n1 0 0\n0 1e-400 0\n3 0 1 2\n";
    too_small(&parse_ply(ply.as_bytes()).unwrap_err(), 12);
    assert!(BREP.lines().nth(5).unwrap().contains(".2404294e1"));
    too_small(&brep_err(&BREP.replacen(".2404294e1", "1e-400", 1)), 6);
    // Exact zeros still read.
    let m = parse_obj("v 0e5 -0.0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    assert_eq!(m.vertices[0].x, 0.0);
    let m = parse_ply(ply.replace("1e-400", "0e5").as_bytes()).unwrap();
    assert_eq!(m.vertices[2].y, 0.0);
}
