//! Malformed inputs: one per validation defect and per syntax refusal, each asserting the
//! error kind and its location (line, contour index in file order).

use delone::contour::ContourDefect;
use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
use delone::io::{ReadError, ReadErrorKind};

fn slc(text: &str) -> Result<delone::io::read::ContourInput, ReadError> {
    read_contours_from_bytes(text.as_bytes(), Format::Slc, &ReadOptions::default())
}

fn defect(e: &ReadError) -> &ContourDefect {
    match &e.kind {
        ReadErrorKind::Contour { defect, .. } => defect,
        k => panic!("not a contour defect: {k:?}"),
    }
}

/// A valid unit square on z = 0 (contour 0, points on lines 5–8) followed by `rest` as the
/// second slice.
fn with_second_slice(rest: &str) -> String {
    format!("SLC 0\nS 2\nv 4 z 0\n{{\n0 0\n1 0\n1 1\n0 1\n}}\n{rest}")
}

#[test]
fn too_few_vertices_at_line() {
    let e = slc(&with_second_slice("v 2 z 1\n{\n0 0\n1 0\n}\n")).unwrap_err();
    assert_eq!(defect(&e), &ContourDefect::TooFewVertices { distinct: 2 });
    assert_eq!((e.line, e.contour), (Some(12), Some(1)));
}

#[test]
fn non_finite_at_line() {
    let e = slc(&with_second_slice("v 3 z 1\n{\n0 0\n1 0\n0 nan\n}\n")).unwrap_err();
    assert!(matches!(
        defect(&e),
        ContourDefect::NonFinite { vertex: 2, .. }
    ));
    assert_eq!((e.line, e.contour), (Some(14), Some(1)));
}

#[test]
fn out_of_range_at_line() {
    let e = slc(&with_second_slice("v 3 z 1\n{\n0 0\n1e250 0\n0 1\n}\n")).unwrap_err();
    assert!(matches!(
        defect(&e),
        ContourDefect::OutOfRange { vertex: 1, .. }
    ));
    assert_eq!((e.line, e.contour), (Some(13), Some(1)));
}

#[test]
fn out_of_range_level_z() {
    let e = slc(&with_second_slice("v 3 z 1e-300\n{\n0 0\n1 0\n0 1\n}\n")).unwrap_err();
    assert!(matches!(defect(&e), ContourDefect::OutOfRange { .. }));
}

#[test]
fn repeated_point_at_line_and_fixed_with_consent() {
    let text = with_second_slice("v 4 z 1\n{\n0 0\n1 0\n1 0\n0 1\n}\n");
    let e = slc(&text).unwrap_err();
    assert_eq!(defect(&e), &ContourDefect::RepeatedPoint { vertex: 2 });
    assert_eq!((e.line, e.contour), (Some(14), Some(1)));
    let ok = read_contours_from_bytes(
        text.as_bytes(),
        Format::Slc,
        &ReadOptions {
            fix_repeated: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(ok.repairs.len(), 1);
    assert_eq!(ok.stack.unwrap().levels[1].contours[0].points.len(), 3);
}

#[test]
fn zero_area_at_contour() {
    let e = slc(&with_second_slice("v 3 z 1\n{\n0 0\n1 1\n2 2\n}\n")).unwrap_err();
    assert_eq!(defect(&e), &ContourDefect::ZeroArea);
    // No vertex to point at: the line of the contour's first point.
    assert_eq!((e.line, e.contour), (Some(12), Some(1)));
}

#[test]
fn self_intersection_at_line() {
    let e = slc(&with_second_slice("v 4 z 1\n{\n0 0\n1 1\n1 0\n0 1\n}\n")).unwrap_err();
    assert_eq!(
        defect(&e),
        &ContourDefect::SelfIntersection {
            edge: 0,
            other_edge: 2,
            proper: true
        }
    );
    assert_eq!((e.line, e.contour), (Some(12), Some(1)));
}

#[test]
fn contours_meet_at_line() {
    // Second slice: two squares overlapping; contours 1 and 2 in file order.
    let e = slc(&with_second_slice(
        "v 8 z 1\n{\n0 0\n2 0\n2 2\n0 2\n}\n{\n1 1\n3 1\n3 3\n1 3\n}\n",
    ))
    .unwrap_err();
    match defect(&e) {
        ContourDefect::ContoursMeet {
            edge,
            other_contour,
            proper,
            ..
        } => {
            assert_eq!((*other_contour, *proper), (2, true));
            // Line of the reported edge's first vertex in contour 1 (lines 12–15).
            assert_eq!(e.line, Some(12 + edge));
        }
        d => panic!("{d:?}"),
    }
    assert_eq!(e.contour, Some(1));
}

#[test]
fn empty_level() {
    // Read as a level without contours (a plane the object does not meet), with a note.
    let i = slc(&with_second_slice("v 0 z 1\n")).unwrap();
    let notes: Vec<String> = i.repairs.iter().map(|r| r.to_string()).collect();
    assert!(
        notes.iter().any(|n| n.contains("has no contours")),
        "{notes:?}"
    );
}

#[test]
fn duplicate_level_z() {
    let e = slc(&with_second_slice("v 3 z 0\n{\n5 5\n6 5\n5 6\n}\n")).unwrap_err();
    assert!(matches!(defect(&e), ContourDefect::LevelOrder { .. }));
    // Said as what it is, not as an order problem.
    let text = e.to_string();
    assert!(text.contains("two levels on the plane z = 0"), "{text}");
}

#[test]
fn levels_out_of_order_are_sorted() {
    let ok =
        slc("SLC 0\nS 2\nv 3 z 5\n{\n0 0\n1 0\n0 1\n}\nv 3 z 1\n{\n0 0\n1 0\n0 1\n}\n").unwrap();
    // Reported, not silent: the level numbers of later messages are the sorted ones.
    let notes: Vec<String> = ok.repairs.iter().map(|r| r.to_string()).collect();
    assert!(
        notes
            .iter()
            .any(|n| n.contains("not in z order in the file (slice 1, z = 1")),
        "{notes:?}"
    );
    let st = ok.stack.unwrap();
    assert_eq!((st.levels[0].z, st.levels[1].z), (1.0, 5.0));
    assert_eq!(st.levels[0].contours[0].source.contour_index, 1);
    let sorted = slc(&with_second_slice("v 3 z 1\n{\n0 0\n1 0\n0 1\n}\n")).unwrap();
    assert!(sorted.repairs.is_empty(), "{:?}", sorted.repairs);
}

/// A slice's z that is NaN or infinite is refused where it is written (not later, as a vertex
/// of whichever level it sorted to); likewise an SLC 1 plane's origin or normal.
#[test]
fn non_finite_slice_z_at_its_line() {
    for z in ["NaN", "inf", "-inf"] {
        let e = slc(&with_second_slice(&format!(
            "v 3 z {z}\n{{\n0 0\n1 0\n0 1\n}}\n"
        )))
        .unwrap_err();
        assert!(
            matches!(e.kind, ReadErrorKind::NonFinite { .. }),
            "{z}: {:?}",
            e.kind
        );
        assert_eq!(e.line, Some(10), "{z}: {e}");
    }
    let e = slc("SLC 1\nS 1\nv 3 o 0 0 0 n 0 nan 1\n{\n0 0 0\n1 0 0\n0 1 0\n}\n").unwrap_err();
    assert!(
        matches!(e.kind, ReadErrorKind::NonFinite { .. }),
        "{:?}",
        e.kind
    );
    assert_eq!(e.line, Some(3), "{e}");
}

/// A file cut short: the count that no longer fits says the file may be truncated.
#[test]
fn truncated_file_says_so() {
    let full = with_second_slice("v 4 z 1\n{\n0 0\n1 0\n1 1\n0 1\n}\n");
    let cut = &full[..full.len() - 12];
    let e = slc(cut).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("truncated"), "{text}");
    assert_eq!(e.line, Some(10), "{text}");
}

#[test]
fn non_planar_slc1_at_line() {
    // SLC 1 on an oblique plane x + y + z = 3 with exact planarity required.
    let text = "SLC 1\nS 1\nv 4\no 1 1 1\nn 1 1 1\n{\n3 0 0\n0 3 0\n0 0 3\n2 0 1.25\n}\n";
    let e = read_contours_from_bytes(
        text.as_bytes(),
        Format::Slc,
        &ReadOptions {
            planarity: delone::contour::Planarity::Exact,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(defect(&e), &ContourDefect::NonPlanar { vertex: 3 });
    assert_eq!((e.line, e.contour), (Some(10), Some(0)));
}

#[test]
fn off_plane_slc1_at_line() {
    // Plane z = 2 declared; vertex 1 at z = 2.5.
    let text = "SLC 1\nS 1\nv 3\no 0 0 2\nn 0 0 1\n{\n0 0 2\n1 0 2.5\n0 1 2\n}\n";
    let e = slc(text).unwrap_err();
    assert_eq!(defect(&e), &ContourDefect::OffPlane { vertex: 1 });
    assert_eq!((e.line, e.contour), (Some(8), Some(0)));
}

#[test]
fn degenerate_plane_slc1() {
    let text = "SLC 1\nS 1\nv 3\nn 0 0 0\no 0 0 2\n{\n0 0 2\n1 0 2\n0 1 2\n}\n";
    let e = slc(text).unwrap_err();
    assert_eq!(defect(&e), &ContourDefect::DegeneratePlane);
}

#[test]
fn count_mismatch_and_too_large() {
    // Blocks sum to more than the slice's count.
    let e = slc("S 1\nv 3 z 0\n{\n0 0\n1 0\n0 1\n1 1\n}\n").unwrap_err();
    assert!(matches!(
        e.kind,
        ReadErrorKind::CountMismatch {
            declared: 3,
            found: 4,
            ..
        }
    ));
    assert_eq!((e.line, e.contour), (Some(7), Some(0)));
    // A slice count that cannot fit in the file: refused before allocating.
    let e = slc("SLC 0\nS 18446744073709551615\nv 3 z 0\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountTooLarge { .. }));
    assert_eq!(e.line, Some(2));
    let e = slc("S 1\nv 4000000000 z 0\n{\n0 0\n}\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountTooLarge { .. }));
    // Fewer points than declared, then the end of the file.
    let e = slc("S 1\nv 4 z 0\n{\n0 0\n1 0\n0 1\n}\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }));
}

#[test]
fn syntax_errors_at_line() {
    let e = slc("SLC 0\nS 1\nv 3 z 0\n{\n0 0\n1 x\n0 1\n}\n").unwrap_err();
    assert_eq!(e.kind, ReadErrorKind::BadNumber { token: "x".into() });
    assert_eq!(e.line, Some(6));
    let e = slc("SLC 2\nS 1\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)));
    let e = slc("SLC 0\nS 1\nw 3 z 0\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)));
    assert_eq!(e.line, Some(3));
    let e = slc("SLC 0\nS 1\nv 3 z 0\n{\n0 0\n1 0\n0 1\n}\nextra\n").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)));
    assert_eq!(e.line, Some(9));
    let e = read_contours_from_bytes(&[0xff, 0xfe, b'\n'], Format::Slc, &ReadOptions::default())
        .unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)));
}

#[test]
fn cnt_without_header_case_insensitive_and_glued_braces() {
    let ok = read_contours_from_bytes(
        b"s 1\nV 3 Z 0.5\n{0 0\n1 0\n0 1}\n",
        Format::Cnt,
        &ReadOptions::default(),
    )
    .unwrap();
    let st = ok.stack.unwrap();
    assert_eq!(st.levels[0].z, 0.5);
    assert_eq!(st.levels[0].contours[0].points.len(), 3);
}

fn contour_file(
    text: &str,
    material: Option<u32>,
) -> Result<delone::io::read::ContourInput, ReadError> {
    read_contours_from_bytes(
        text.as_bytes(),
        Format::Contour,
        &ReadOptions {
            material,
            ..Default::default()
        },
    )
}

#[test]
fn contour_file_junction_at_line() {
    // Plane z = 0 (0 0 1 0). Vertex 0 has three edges bounding material 1.
    let text = "1\n0 0 1 0\n4 4\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 1 1 0\n1 2 1 0\n2 0 1 0\n0 3 1 0\n";
    let e = contour_file(text, Some(1)).unwrap_err();
    assert_eq!(
        e.kind,
        ReadErrorKind::Junction {
            plane: 0,
            vertex: 0,
            degree: 3
        }
    );
    assert_eq!(e.line, Some(4));
}

#[test]
fn contour_file_bad_index_and_material() {
    let text = "1\n0 0 1 0\n3 3\n0 0 0\n1 0 0\n0 1 0\n0 1 1 0\n1 2 1 0\n2 7 1 0\n";
    let e = contour_file(text, None).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)));
    assert_eq!(e.line, Some(9));
    let good = "1\n0 0 1 0\n3 3\n0 0 0\n1 0 0\n0 1 0\n0 1 1 0\n1 2 1 0\n2 0 1 0\n";
    let ok = contour_file(good, None).unwrap();
    // z = 0 planes with normal +z: an exact stack.
    assert_eq!(ok.stack.unwrap().levels[0].contours[0].points.len(), 3);
    let e = contour_file(good, Some(5)).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Syntax(_)));
    let e = contour_file("99999999999\n", None).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountTooLarge { .. }));
}

#[test]
fn contour_file_self_intersection_at_line() {
    // Bow tie on z = 0: edges chained 0-1-2-3-0 with (0,0),(1,1),(1,0),(0,1).
    let text = "1\n0 0 1 0\n4 4\n0 0 0\n1 1 0\n1 0 0\n0 1 0\n0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n";
    let e = contour_file(text, None).unwrap_err();
    assert!(matches!(
        defect(&e),
        ContourDefect::SelfIntersection { proper: true, .. }
    ));
    assert_eq!((e.line, e.contour), (Some(4), Some(0)));
}

mod no_panic {
    use super::*;
    use proptest::prelude::*;

    fn token() -> impl Strategy<Value = String> {
        prop_oneof![
            Just("SLC".to_string()),
            Just("S".to_string()),
            Just("v".to_string()),
            Just("z".to_string()),
            Just("o".to_string()),
            Just("n".to_string()),
            Just("{".to_string()),
            Just("}".to_string()),
            Just("\n".to_string()),
            (0u32..6).prop_map(|v| v.to_string()),
            (-3i32..4).prop_map(|v| format!("{}.5", v)),
            Just("1e300".to_string()),
            Just("nan".to_string()),
            Just("18446744073709551615".to_string()),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// Token soup never panics any text reader: it reads or is refused with an error.
        #[test]
        fn text_readers_never_panic(tokens in prop::collection::vec(token(), 0..60)) {
            let text = tokens.join(" ");
            for f in [Format::Slc, Format::Cnt, Format::Contour] {
                let _ = read_contours_from_bytes(text.as_bytes(), f, &ReadOptions::default());
            }
            let with_header = format!("SLC 0 S 1 v 4 z 0 {{ {text}");
            let _ = read_contours_from_bytes(with_header.as_bytes(), Format::Slc, &ReadOptions::default());
        }

        /// Truncated RT files (both layouts) are refused or read, never a panic. (Byte flips
        /// are not tried: a flipped element length makes dicom-parser reserve up to 4 GiB.)
        #[test]
        fn rt_reader_never_panics(cut in 0usize..2534, big_cut in 0usize..1_940_626) {
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rtstruct");
            let small = std::fs::read(dir.join("pydicom_rtstruct.dcm")).unwrap();
            let b = &small[..cut.min(small.len())];
            let _ = read_contours_from_bytes(
                b,
                Format::RtStruct,
                &ReadOptions { roi: Some("patient".into()), fix_repeated: true, ..Default::default() },
            );
            let _ = delone::io::rtstruct::list_rois(b);
            let big = std::fs::read(dir.join("dicompyler_rtss.dcm")).unwrap();
            let _ = delone::io::rtstruct::list_rois(&big[..big_cut.min(big.len())]);
        }
    }
}

/// `.contour`: a plane of unit squares on z = 0, 1, 2 where the middle one's curves bound
/// material 2 only (`m` is the label inside the square on plane 1).
fn three_planes(m: u32, extra_vertex: &str) -> String {
    let square = |z: u32, label: u32, extra: &str| {
        let nv = if extra.is_empty() { 4 } else { 5 };
        format!(
            "0 0 1 {z}\n{nv} 4\n0 0 {z}\n1 0 {z}\n1 1 {z}\n0 1 {z}\n{extra}\
             0 1 {label} 0\n1 2 {label} 0\n2 3 {label} 0\n3 0 {label} 0\n"
        )
    };
    format!(
        "3\n{}{}{}",
        square(0, 1, extra_vertex),
        square(1, m, ""),
        square(2, 1, "")
    )
}

/// A plane without the chosen material's boundary gives no section, and says so in a note
/// naming the plane and its line (it was dropped without a word); with the material there it
/// is a section like the others. A NaN vertex is refused at its line even when no edge uses
/// it (it was ignored).
#[test]
fn contour_plane_without_the_material_is_a_note_and_nan_is_refused() {
    let read = |text: &str| {
        read_contours_from_bytes(text.as_bytes(), Format::Contour, &ReadOptions::default())
    };
    let r = read(&three_planes(2, "")).unwrap();
    assert_eq!(r.sections.sections.len(), 2);
    let notes: Vec<String> = r.repairs.iter().map(|r| r.to_string()).collect();
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(
        notes[0].starts_with("plane 1 (4 vertices, 4 edges) has no boundary of material 1"),
        "{notes:?}"
    );
    assert!(matches!(
        r.repairs[0],
        delone::contour::Repair::PlaneWithoutMaterial {
            plane: 1,
            material: 1,
            ..
        }
    ));
    assert_eq!(
        match &r.repairs[0] {
            delone::contour::Repair::PlaneWithoutMaterial { source, .. } => source.line,
            _ => None,
        },
        Some(12)
    );
    let r = read(&three_planes(1, "")).unwrap();
    assert_eq!((r.sections.sections.len(), r.repairs.len()), (3, 0));
    let e = read(&three_planes(1, "7 7 nan\n")).unwrap_err();
    assert_eq!(e.line, Some(8), "{e}");
    assert!(e.to_string().contains("not finite"), "{e}");
}

/// `.contour` where no plane has a boundary of the material read (only material 0 labels):
/// refused at the first line, naming the material and the labels (it said "not on parallel
/// planes", with no section at all).
#[test]
fn contour_without_any_boundary_of_the_material_is_refused() {
    let text = "1\n0 0 1 0\n4 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n\
                0 1 0 0\n1 2 0 0\n2 3 0 0\n3 0 0 0\n";
    let e = read_contours_from_bytes(text.as_bytes(), Format::Contour, &ReadOptions::default())
        .unwrap_err();
    assert_eq!(e.line, Some(1), "{e}");
    assert!(
        e.to_string()
            .contains("no plane has a boundary of material 0 (labels: [0])"),
        "{e}"
    );
}
