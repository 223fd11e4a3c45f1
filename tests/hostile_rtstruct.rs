//! Hostile-input catalogue (issue 8), DICOM RT Structure Sets: files built in memory with
//! `dicom-object` (`hostile_common`) or cut from `tests/data/rtstruct/pydicom_rtstruct.dcm`.
//! Each case asserts the error kind and the contour it points at (the 0-based item index in
//! the ROI's ContourSequence).

mod hostile_common;

use delone::contour::ContourDefect;
use delone::io::read::{ContourInput, Format, ReadOptions, read_contours_from_bytes};
use delone::io::rtstruct::list_rois;
use delone::io::{ReadError, ReadErrorKind};
use dicom_core::VR;
use hostile_common::{Item, Roi, body, roi, rtstruct, square};

fn read_roi(bytes: &[u8], name: &str) -> Result<ContourInput, ReadError> {
    read_contours_from_bytes(
        bytes,
        Format::RtStruct,
        &ReadOptions {
            roi: Some(name.into()),
            ..Default::default()
        },
    )
}

fn err(bytes: &[u8], name: &str) -> ReadError {
    match read_roi(bytes, name) {
        Ok(i) => panic!("accepted: {:?}", i.stack),
        Err(e) => {
            assert!(!e.to_string().contains('\n'), "not one line: {e}");
            e
        }
    }
}

fn pydicom() -> Vec<u8> {
    std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/rtstruct/pydicom_rtstruct.dcm"
    ))
    .unwrap()
}

#[test]
fn baseline_reads() {
    let i = read_roi(&rtstruct(&[body()]), "Body").unwrap();
    let st = i.stack.unwrap();
    assert_eq!(st.levels.len(), 2);
    assert_eq!(st.point_count(), 8);
}

#[test]
fn rt_empty_file() {
    let e = err(b"", "Body");
    assert!(matches!(e.kind, ReadErrorKind::Dicom(_)), "{e}");
}

#[test]
fn rt_not_dicom() {
    let e = err(b"SLC 0\nS 1\nv 3 z 0\n{ 0 0 1 0 0 1 }\n", "Body");
    assert!(matches!(e.kind, ReadErrorKind::Dicom(_)), "{e}");
}

#[test]
fn rt_truncated_file() {
    let b = pydicom();
    for cut in [10, 200, b.len() / 2, b.len() - 7] {
        let e = err(&b[..cut], "1");
        assert!(
            matches!(e.kind, ReadErrorKind::Dicom(_)),
            "cut at {cut}: {e}"
        );
    }
}

#[test]
fn rt_preamble_then_garbage() {
    let mut b = vec![0u8; 128];
    b.extend_from_slice(b"DICM");
    b.extend_from_slice(&[0xff; 64]);
    let e = err(&b, "1");
    assert!(matches!(e.kind, ReadErrorKind::Dicom(_)), "{e}");
}

#[test]
fn rt_missing_roi() {
    let e = err(&rtstruct(&[body()]), "Liver");
    match &e.kind {
        ReadErrorKind::NoSuchRoi {
            requested,
            available,
        } => {
            assert_eq!(requested, "Liver");
            assert_eq!(available.len(), 1);
            assert!(available[0].contains("Body"), "{available:?}");
        }
        k => panic!("{k:?}"),
    }
}

#[test]
fn rt_no_roi_given() {
    // Two ROIs with contours: one must be chosen (a single one is read: rtstruct_probe_defects).
    let other = roi(
        2,
        "Other",
        vec![Item::closed(&square(4.0)), Item::closed(&square(6.0))],
    );
    let e = read_contours_from_bytes(
        &rtstruct(&[body(), other]),
        Format::RtStruct,
        &ReadOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&e.kind, ReadErrorKind::NoSuchRoi { available, .. } if available.len() == 2),
        "{e}"
    );
}

#[test]
fn rt_open_planar() {
    let r = roi(
        2,
        "Line",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(1.0)).with_type("OPEN_PLANAR"),
        ],
    );
    let e = err(&rtstruct(&[body(), r]), "Line");
    assert!(
        matches!(&e.kind, ReadErrorKind::NotClosedPlanar { roi, geometric_type, count: 1, total: 2 }
            if roi == "Line" && geometric_type == "OPEN_PLANAR"),
        "{e}"
    );
}

#[test]
fn rt_point() {
    let r = roi(
        2,
        "Marker",
        vec![Item::closed(&[[1.0, 2.0, 3.0]]).with_type("POINT")],
    );
    let e = err(&rtstruct(&[body(), r]), "2");
    assert!(
        matches!(&e.kind, ReadErrorKind::NotClosedPlanar { geometric_type, .. }
            if geometric_type == "POINT"),
        "{e}"
    );
}

#[test]
fn rt_roi_without_contours() {
    let r = Roi {
        number: "3".into(),
        name: "Empty".into(),
        items: None,
    };
    let e = err(&rtstruct(&[body(), r]), "Empty");
    assert!(
        matches!(&e.kind, ReadErrorKind::EmptyRoi { roi } if roi == "Empty"),
        "{e}"
    );
}

#[test]
fn rt_declared_points_disagree() {
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(2.0)).with_declared("5"),
        ],
    );
    let e = err(&rtstruct(&[r]), "Body");
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountMismatch {
                declared: 5,
                found: 4,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.contour, Some(1));
}

#[test]
fn rt_declared_points_1e12() {
    let r = roi(
        1,
        "Body",
        vec![Item::closed(&square(0.0)).with_declared("1000000000000")],
    );
    let bytes = rtstruct(&[r]);
    let e = err(&bytes, "Body");
    assert!(matches!(e.kind, ReadErrorKind::CountMismatch { .. }), "{e}");
    assert_eq!(e.contour, Some(0));
}

#[test]
fn rt_contour_data_not_triples() {
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(2.0)).with_data(VR::DS, "0\\0\\2\\4\\0\\2\\4\\4"),
        ],
    );
    let e = err(&rtstruct(&[r]), "Body");
    assert!(matches!(e.kind, ReadErrorKind::Dicom(_)), "{e}");
    assert_eq!(e.contour, Some(1));
}

#[test]
fn rt_contour_data_wrong_value_representation() {
    // ContourData written (explicit VR) as LO text that is not numbers.
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(2.0)).with_data(VR::LO, "a\\b\\c"),
        ],
    );
    let bytes = hostile_common::explicit_bytes(&hostile_common::dataset(&[r]));
    let e = err(&bytes, "Body");
    assert!(
        matches!(&e.kind, ReadErrorKind::BadValue { element, index: 0, text, .. }
            if *element == "ContourData" && text == "a"),
        "{e}"
    );
    assert_eq!(e.contour, Some(1));
}

#[test]
fn rt_roi_number_not_a_number() {
    let mut r = body();
    r.number = "abc".into();
    let e = err(&rtstruct(&[r]), "Body");
    assert!(
        matches!(&e.kind, ReadErrorKind::Dicom(m)
            if m.contains("ROINumber") && m.contains("\"abc\"")),
        "{e}"
    );
}

#[test]
fn rt_contour_with_varying_z() {
    let mut pts = square(2.0);
    pts[2][2] = 2.5;
    let r = roi(
        1,
        "Body",
        vec![Item::closed(&square(0.0)), Item::closed(&pts)],
    );
    let e = err(&rtstruct(&[r]), "Body");
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::Contour {
                defect: ContourDefect::OffPlane { vertex: 2 },
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.contour, Some(1));
}

/// A NaN in contour 1's vertex 1 (its ContourData as given) is reported as not finite at that
/// vertex of level 1 (or refused by the DS parser, naming contour 1).
fn nan_at_vertex_1(data: &str) -> ReadError {
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(2.0))
                .with_declared("3")
                .with_data(VR::DS, data),
        ],
    );
    let e = err(&rtstruct(&[r]), "Body");
    match &e.kind {
        ReadErrorKind::Contour {
            level: 1,
            defect: ContourDefect::NonFinite { vertex: 1, .. },
        } => {}
        // A DS parser may refuse "nan" itself: then the DICOM layer says so, for contour 1.
        ReadErrorKind::Dicom(_) => {}
        k => panic!("{k:?}"),
    }
    assert_eq!(e.contour, Some(1));
    e
}

#[test]
fn rt_nan_x() {
    nan_at_vertex_1("0\\0\\2\\nan\\0\\2\\4\\4\\2");
}

/// A NaN z on a later point of a contour is reported as not finite at that vertex (it was
/// "off its level's plane").
#[test]
fn rt_nan_z_on_a_later_point() {
    let e = nan_at_vertex_1("0\\0\\2\\4\\0\\nan\\4\\4\\2");
    assert!(!e.to_string().contains("off its level"), "{e}");
}

#[test]
fn rt_1e308_coordinate() {
    let mut pts = square(2.0);
    pts[1][0] = 1e308;
    let r = roi(
        1,
        "Body",
        vec![Item::closed(&square(0.0)), Item::closed(&pts)],
    );
    let e = err(&rtstruct(&[r]), "Body");
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::Contour {
                level: 1,
                defect: ContourDefect::OutOfRange { vertex: 1, .. }
            }
        ),
        "{e}"
    );
    assert_eq!(e.contour, Some(1));
}

#[test]
fn rt_two_contours_crossing() {
    // Items 0 and 2 on z = 0 cross; item 1 is on z = 2.
    let moved: Vec<[f64; 3]> = square(0.0)
        .iter()
        .map(|p| [p[0] + 2.0, p[1] + 2.0, p[2]])
        .collect();
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(2.0)),
            Item::closed(&moved),
        ],
    );
    let e = err(&rtstruct(&[r]), "Body");
    match &e.kind {
        ReadErrorKind::Contour {
            level: 0,
            defect:
                ContourDefect::ContoursMeet {
                    other_contour,
                    proper: true,
                    ..
                },
        } => {
            let mut pair = [e.contour.unwrap(), *other_contour];
            pair.sort();
            assert_eq!(pair, [0, 2]);
        }
        k => panic!("{k:?}"),
    }
}

#[test]
fn rt_two_points() {
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&[[0.0, 0.0, 2.0], [1.0, 0.0, 2.0]]),
        ],
    );
    let e = err(&rtstruct(&[r]), "Body");
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::Contour {
                defect: ContourDefect::TooFewVertices { distinct: 2 },
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.contour, Some(1));
}

#[test]
fn rt_list_rois_of_a_structure_set_without_rois() {
    let e = list_rois(&hostile_common::implicit_bytes(
        &dicom_object::InMemDicomObject::new_empty(),
    ))
    .unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Dicom(_)), "{e}");
}

/// Sequences nested thousands deep (a bare explicit-VR data set: ROIContourSequence items
/// each holding the next) used to abort the process: dicom-object builds them by recursion
/// and ran out of stack. They are refused by the pre-parse walk with a DICOM error, in
/// `list_rois` and in reading; a nesting as deep as real files have is not refused for it.
#[test]
fn sequences_nested_thousands_deep_are_refused_not_a_stack_overflow() {
    let nested = |depth: usize| {
        let mut b = Vec::new();
        for _ in 0..depth {
            b.extend([
                0x06, 0x30, 0x39, 0x00, b'S', b'Q', 0, 0, 0xFF, 0xFF, 0xFF, 0xFF,
            ]);
            b.extend([0xFE, 0xFF, 0x00, 0xE0, 0xFF, 0xFF, 0xFF, 0xFF]);
        }
        for _ in 0..depth {
            b.extend([0xFE, 0xFF, 0x0D, 0xE0, 0, 0, 0, 0]);
            b.extend([0xFE, 0xFF, 0xDD, 0xE0, 0, 0, 0, 0]);
        }
        b
    };
    for depth in [10_000, 200_000] {
        let b = nested(depth);
        let e = read_roi(&b, "x").unwrap_err();
        assert!(
            matches!(&e.kind, ReadErrorKind::Dicom(m) if m.contains("nested more than 128 deep")),
            "{depth}: {e}"
        );
        assert!(list_rois(&b).is_err(), "{depth}");
    }
    // Three levels, as an RT Structure Set has: refused for other reasons (no structure set),
    // not for its nesting.
    let e = read_roi(&nested(3), "x").unwrap_err();
    assert!(!e.to_string().contains("nested more than"), "{e}");
}

/// Two contours of one slice whose z strings differ by float noise ("2.0" and
/// "2.000000001", as a planning system's printing may leave them) are two levels 1e-9 apart:
/// read as written, with a note naming both levels and the median spacing, not merged and not
/// silent. Evenly spaced slices get no such note.
#[test]
fn rt_slice_with_noisy_z_is_two_close_levels_and_a_note() {
    let at = |x: f64, z: f64| Item::closed(&square(z).map(|p| [p[0] + x, p[1], p[2]]));
    let items = vec![
        at(0.0, 0.0),
        at(0.0, 2.0),
        at(10.0, 2.000000001),
        at(0.0, 4.0),
        at(0.0, 6.0),
    ];
    let i = read_roi(&rtstruct(&[roi(1, "Lobes", items)]), "Lobes").unwrap();
    let zs: Vec<f64> = i
        .stack
        .as_ref()
        .unwrap()
        .levels
        .iter()
        .map(|l| l.z)
        .collect();
    assert_eq!(zs, [0.0, 2.0, 2.000000001, 4.0, 6.0]);
    let close: Vec<String> = i
        .repairs
        .iter()
        .filter(|r| matches!(r, delone::contour::Repair::CloseLevels { .. }))
        .map(|r| r.to_string())
        .collect();
    assert_eq!(close.len(), 1, "{:?}", i.repairs);
    assert!(
        close[0].contains("levels 1 and 2 (z = 2 and 2.000000001)")
            && close[0].contains("median spacing 2"),
        "{}",
        close[0]
    );
    let even = vec![at(0.0, 0.0), at(0.0, 2.0), at(0.0, 4.0)];
    let i = read_roi(&rtstruct(&[roi(1, "Even", even)]), "Even").unwrap();
    assert!(i.repairs.is_empty(), "{:?}", i.repairs);
}

/// A contour with a hole written as one keyhole polygon (DICOM allows either that or a separate
/// inner contour): refused by name without consent (the cut's edges, the item), split into the
/// outer wall and the hole with the fix-repeated option, and reported.
#[test]
fn rt_keyhole_contour_is_named_or_split_with_consent() {
    let keyhole = |z: f64| -> Vec<[f64; 3]> {
        [
            (10.0, 5.0),
            (10.0, 10.0),
            (0.0, 10.0),
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 5.0),
            (7.0, 5.0),
            (7.0, 3.0),
            (3.0, 3.0),
            (3.0, 7.0),
            (7.0, 7.0),
            (7.0, 5.0),
        ]
        .map(|(x, y)| [x, y, z])
        .to_vec()
    };
    let items = vec![Item::closed(&keyhole(0.0)), Item::closed(&keyhole(3.0))];
    let bytes = rtstruct(&[roi(1, "Ring", items)]);
    let e = err(&bytes, "Ring");
    match &e.kind {
        ReadErrorKind::Contour {
            level: 0,
            defect:
                ContourDefect::KeyholeCut {
                    edge: 5,
                    other_edge: 11,
                },
        } => assert_eq!(e.contour, Some(0)),
        k => panic!("{k:?}"),
    }
    assert!(e.to_string().contains("keyhole"), "{e}");
    let i = read_contours_from_bytes(
        &bytes,
        Format::RtStruct,
        &ReadOptions {
            roi: Some("Ring".into()),
            fix_repeated: true,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let splits = i
        .repairs
        .iter()
        .filter(|r| {
            matches!(
                r,
                delone::contour::Repair::SplitKeyhole {
                    cuts: 1,
                    loops: 2,
                    ..
                }
            )
        })
        .count();
    assert_eq!(splits, 2, "{:?}", i.repairs);
    let st = i.stack.unwrap();
    assert!(st.levels.iter().all(|l| l.contours.len() == 2));
}

/// CLOSEDPLANAR_XOR contours (the standard's later type: a plane's contours combined by
/// exclusive or) are read as CLOSED_PLANAR ones, mixed or not: a square with a square inside it
/// is a square with a hole either way. A type neither closed one is still refused.
#[test]
fn rt_closedplanar_xor_is_read_as_closed_planar() {
    let inner = |z: f64| -> Vec<[f64; 3]> {
        [(1.0, 1.0), (3.0, 1.0), (3.0, 3.0), (1.0, 3.0)]
            .map(|(x, y)| [x, y, z])
            .to_vec()
    };
    let items = vec![
        Item::closed(&square(0.0)).with_type("CLOSEDPLANAR_XOR"),
        Item::closed(&inner(0.0)).with_type("CLOSEDPLANAR_XOR"),
        Item::closed(&square(1.0)),
        Item::closed(&inner(1.0)).with_type("CLOSEDPLANAR_XOR"),
    ];
    let i = read_roi(&rtstruct(&[roi(1, "Ring", items)]), "Ring").unwrap();
    let forests = &i.stack_forests;
    assert_eq!(forests.len(), 2);
    for f in forests {
        let depths: Vec<u32> = f.nodes.iter().map(|n| n.depth).collect();
        assert_eq!(depths, [0, 1], "outer wall and hole on each level");
    }
    let e = err(
        &rtstruct(&[roi(
            1,
            "Xor",
            vec![Item::closed(&square(0.0)).with_type("CLOSEDPLANAR_OR")],
        )]),
        "Xor",
    );
    assert!(
        matches!(&e.kind, ReadErrorKind::NotClosedPlanar { geometric_type, .. }
            if geometric_type == "CLOSEDPLANAR_OR"),
        "{e}"
    );
}

/// A contour written explicitly closed (its first point again at the end, as several planning
/// systems export them) is read without any option: the point is removed and reported with
/// the contour's item index.
#[test]
fn rt_explicitly_closed_contour_is_read_and_reported() {
    let closed = |z: f64| {
        let mut s = square(z).to_vec();
        s.push(s[0]);
        s
    };
    let items = vec![Item::closed(&closed(0.0)), Item::closed(&square(1.0))];
    let i = read_roi(&rtstruct(&[roi(1, "Box", items)]), "Box").unwrap();
    assert_eq!(i.stack.as_ref().unwrap().point_count(), 8);
    match i.repairs.as_slice() {
        [
            r @ delone::contour::Repair::RemovedClosingPoint {
                vertex: 4, source, ..
            },
        ] => {
            assert_eq!(source.contour_index, 0);
            assert!(r.to_string().contains("closure is implicit"), "{r}");
        }
        r => panic!("repairs {r:?}"),
    }
}
