//! Defects of the RT Structure Set reader found by the RTSTRUCT probe (duplicate ROI numbers
//! and names, an ROI split over several ROIContourSequence items, orphan ROIContourSequence
//! items, bad NumberOfContourPoints and ContourData values, transfer syntaxes, ROI choice
//! without `--roi`). Files are built in memory (`hostile_common`); each expected value follows
//! from how the test built its file.

mod hostile_common;

use delone::io::read::{ContourInput, Format, ReadOptions, read_contours_from_bytes};
use delone::io::rtstruct::list_rois;
use delone::io::{ReadError, ReadErrorKind};
use dicom_core::VR;
use hostile_common::{
    Item, body, dataset, dataset_without_set_items, deflate, explicit_bytes, file_with_meta,
    implicit_bytes, items_of, roi, rtstruct, sq, square,
};

fn read(bytes: &[u8], roi: Option<&str>) -> Result<ContourInput, ReadError> {
    read_contours_from_bytes(
        bytes,
        Format::RtStruct,
        &ReadOptions {
            roi: roi.map(str::to_string),
            ..Default::default()
        },
    )
}

fn err(bytes: &[u8], roi: Option<&str>) -> ReadError {
    match read(bytes, roi) {
        Ok(i) => panic!("accepted: {:?}", i.stack),
        Err(e) => {
            assert!(!e.to_string().contains('\n'), "not one line: {e}");
            e
        }
    }
}

/// Two squares on z0 and z0 + 2, shifted by `dx` in x.
fn pair(number: i64, name: &str, dx: f64) -> hostile_common::Roi {
    let shift =
        |z: f64| -> Vec<[f64; 3]> { square(z).iter().map(|p| [p[0] + dx, p[1], p[2]]).collect() };
    roi(
        number,
        name,
        vec![Item::closed(&shift(0.0)), Item::closed(&shift(2.0))],
    )
}

#[test]
fn duplicate_roi_number_is_refused_by_name_and_by_number() {
    let bytes = rtstruct(&[pair(1, "A", 0.0), pair(1, "B", 10.0)]);
    for wanted in ["A", "B", "1"] {
        let e = err(&bytes, Some(wanted));
        match &e.kind {
            ReadErrorKind::DuplicateRoiNumber { number, rois } => {
                assert_eq!(*number, 1);
                assert_eq!(rois, &["1 \"A\"", "1 \"B\""], "--roi {wanted}");
            }
            k => panic!("--roi {wanted}: {k:?}"),
        }
    }
    let listed = list_rois(&bytes).unwrap();
    assert_eq!(listed.len(), 2);
    assert!(listed.iter().all(|r| r.number_shared), "{listed:?}");
    // An ROI with a number of its own in the same file stays readable.
    let bytes = rtstruct(&[pair(1, "A", 0.0), pair(1, "B", 10.0), pair(2, "C", 20.0)]);
    assert_eq!(read(&bytes, Some("C")).unwrap().roi.as_deref(), Some("C"));
}

#[test]
fn duplicate_name_is_ambiguous_and_numbers_choose() {
    let bytes = rtstruct(&[pair(3, "Lt Lung", 0.0), pair(5, "Lt Lung", 10.0)]);
    let e = err(&bytes, Some("Lt Lung"));
    match &e.kind {
        ReadErrorKind::AmbiguousRoi {
            requested,
            candidates,
        } => {
            assert_eq!(requested, "Lt Lung");
            assert_eq!(candidates, &["3 \"Lt Lung\"", "5 \"Lt Lung\""]);
        }
        k => panic!("{k:?}"),
    }
    assert!(e.to_string().contains("choose one by number"), "{e}");
    // By number: the second one is at x in [10, 14].
    let st = read(&bytes, Some("5")).unwrap().stack.unwrap();
    assert!(
        st.levels[0].contours[0].points.iter().all(|p| p.x >= 10.0),
        "{st:?}"
    );
}

#[test]
fn case_insensitive_matches_of_several_rois_are_ambiguous() {
    let bytes = rtstruct(&[pair(1, "lung", 0.0), pair(2, "LUNG", 10.0)]);
    let e = err(&bytes, Some("Lung"));
    assert!(
        matches!(&e.kind, ReadErrorKind::AmbiguousRoi { candidates, .. } if candidates.len() == 2),
        "{e}"
    );
    // An exact name is not ambiguous.
    assert!(read(&bytes, Some("LUNG")).is_ok());
}

#[test]
fn name_of_one_roi_and_number_of_another_is_ambiguous() {
    let bytes = rtstruct(&[pair(1, "2", 0.0), pair(2, "X", 10.0)]);
    let e = err(&bytes, Some("2"));
    match &e.kind {
        ReadErrorKind::AmbiguousRoi { candidates, .. } => {
            assert_eq!(candidates, &["1 \"2\"", "2 \"X\""]);
        }
        k => panic!("{k:?}"),
    }
    // "1" is only ROI 1's number; "X" only ROI 2's name.
    assert_eq!(read(&bytes, Some("1")).unwrap().roi.as_deref(), Some("2"));
    assert_eq!(read(&bytes, Some("X")).unwrap().roi.as_deref(), Some("X"));
}

#[test]
fn roi_split_over_two_roi_contour_items_is_read_whole() {
    // ROI 1 "Body": squares on z = 0 and 2 in one item, z = 4 in a second item.
    let first = roi(
        1,
        "Body",
        vec![Item::closed(&square(0.0)), Item::closed(&square(2.0))],
    );
    let second = roi(1, "Body", vec![Item::closed(&square(4.0))]);
    let bytes = implicit_bytes(&dataset_without_set_items(&[first, second.clone()], &[1]));
    let listed = list_rois(&bytes).unwrap();
    assert_eq!(listed.len(), 1);
    assert_eq!(listed[0].roi_contour_items, 2);
    assert_eq!(listed[0].contours, 3);
    assert_eq!(listed[0].points, 12);
    let st = read(&bytes, Some("Body")).unwrap().stack.unwrap();
    let zs: Vec<f64> = st.levels.iter().map(|l| l.z).collect();
    assert_eq!(zs, [0.0, 2.0, 4.0]);
    // Contour indices continue across the items: the second item's contour is contour 2.
    let bad = roi(
        1,
        "Body",
        vec![Item::closed(&square(4.0)).with_declared("5")],
    );
    let first = roi(
        1,
        "Body",
        vec![Item::closed(&square(0.0)), Item::closed(&square(2.0))],
    );
    let bytes = implicit_bytes(&dataset_without_set_items(&[first, bad], &[1]));
    let e = err(&bytes, Some("Body"));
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
    assert_eq!(e.contour, Some(2));
}

#[test]
fn orphan_roi_contour_item_is_listed_and_selectable_by_number() {
    let bytes = implicit_bytes(&dataset_without_set_items(
        &[body(), pair(7, "Gone", 10.0)],
        &[1],
    ));
    let listed = list_rois(&bytes).unwrap();
    assert_eq!(listed.len(), 2);
    assert!(listed[0].in_structure_set);
    assert_eq!(listed[1].number, 7);
    assert_eq!(listed[1].name, "");
    assert!(!listed[1].in_structure_set);
    assert_eq!(listed[1].contours, 2);
    let st = read(&bytes, Some("7")).unwrap().stack.unwrap();
    assert!(st.levels[0].contours[0].points.iter().all(|p| p.x >= 10.0));
    // Its (absent) name does not select it.
    assert!(matches!(
        err(&bytes, Some("")).kind,
        ReadErrorKind::NoSuchRoi { .. }
    ));
}

#[test]
fn roi_contour_item_without_referenced_number_is_refused() {
    let mut obj = dataset(&[body()]);
    let mut rc = items_of(&obj, hostile_common::ROI_CONTOUR_SEQUENCE);
    rc[0].remove_element(hostile_common::REFERENCED_ROI_NUMBER);
    obj.put(sq(hostile_common::ROI_CONTOUR_SEQUENCE, rc));
    let bytes = implicit_bytes(&obj);
    let e = list_rois(&bytes).unwrap_err();
    assert!(
        matches!(&e.kind, ReadErrorKind::Dicom(m) if m.contains("ROIContourSequence item 0")
            && m.contains("ReferencedROINumber")),
        "{e}"
    );
    assert!(matches!(
        err(&bytes, Some("Body")).kind,
        ReadErrorKind::Dicom(_)
    ));
}

#[test]
fn number_of_contour_points_not_an_integer() {
    for (text, contour) in [("abc", 1), ("-32", 1), ("", 1)] {
        let r = roi(
            1,
            "Body",
            vec![
                Item::closed(&square(0.0)),
                Item::closed(&square(2.0)).with_declared(text),
            ],
        );
        let e = err(&rtstruct(&[r]), Some("Body"));
        match &e.kind {
            ReadErrorKind::BadValue {
                element, text: t, ..
            } => {
                assert_eq!(*element, "NumberOfContourPoints");
                assert_eq!(t, text);
            }
            k => panic!("{text:?}: {k:?}"),
        }
        assert_eq!(e.contour, Some(contour));
        assert!(e.to_string().contains(&format!("{text:?}")), "{e}");
    }
}

#[test]
fn missing_number_of_contour_points_is_accepted() {
    let mut it = Item::closed(&square(2.0));
    it.declared = None;
    let r = roi(1, "Body", vec![Item::closed(&square(0.0)), it]);
    let st = read(&rtstruct(&[r]), Some("Body")).unwrap().stack.unwrap();
    assert_eq!(st.point_count(), 8);
}

#[test]
fn listed_points_are_the_points_of_contour_data() {
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)).with_declared("100000000000"),
            Item::closed(&square(2.0)).with_declared("479"),
        ],
    );
    let listed = list_rois(&rtstruct(&[r])).unwrap();
    assert_eq!(listed[0].points, 8);
}

#[test]
fn contour_data_values_that_are_not_decimal_strings() {
    for (bad, index) in [("12,5", 3), ("", 3), ("0x10", 3)] {
        let data = format!("0\\0\\2\\{bad}\\0\\2\\4\\4\\2");
        let r = roi(
            1,
            "Body",
            vec![
                Item::closed(&square(0.0)),
                Item::closed(&square(2.0))
                    .with_declared("3")
                    .with_data(VR::DS, &data),
            ],
        );
        let e = err(&rtstruct(&[r]), Some("Body"));
        match &e.kind {
            ReadErrorKind::BadValue {
                element,
                index: i,
                text,
                ..
            } => {
                assert_eq!(*element, "ContourData");
                assert_eq!(*i, index, "{bad:?}");
                assert_eq!(text, bad);
            }
            k => panic!("{bad:?}: {k:?}"),
        }
        assert_eq!(e.contour, Some(1));
        assert!(!e.to_string().contains("Strs"), "{e}");
    }
}

#[test]
fn missing_geometric_type_names_the_contour() {
    let mut obj = dataset(&[body()]);
    let mut rc = items_of(&obj, hostile_common::ROI_CONTOUR_SEQUENCE);
    let mut contours = items_of(&rc[0], hostile_common::CONTOUR_SEQUENCE);
    contours[1].remove_element(hostile_common::CONTOUR_GEOMETRIC_TYPE);
    rc[0].put(sq(hostile_common::CONTOUR_SEQUENCE, contours));
    obj.put(sq(hostile_common::ROI_CONTOUR_SEQUENCE, rc));
    let e = err(&implicit_bytes(&obj), Some("Body"));
    assert!(
        matches!(&e.kind, ReadErrorKind::Dicom(m) if m.contains("ContourGeometricType")
            && m.contains("missing")),
        "{e}"
    );
    assert_eq!(e.contour, Some(1));
}

#[test]
fn open_planar_refusal_names_first_contour_and_count() {
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(1.0)).with_type("OPEN_PLANAR"),
            Item::closed(&square(2.0)),
            Item::closed(&square(3.0)).with_type("OPEN_PLANAR"),
        ],
    );
    let e = err(&rtstruct(&[r]), Some("Body"));
    assert!(
        matches!(&e.kind, ReadErrorKind::NotClosedPlanar { geometric_type, count: 2, total: 4, .. }
            if geometric_type == "OPEN_PLANAR"),
        "{e}"
    );
    assert_eq!(e.contour, Some(1));
}

#[test]
fn deflated_explicit_little_endian_is_read() {
    let data = deflate(&explicit_bytes(&dataset(&[body()])));
    let bytes = file_with_meta("1.2.840.10008.1.2.1.99", &data);
    let st = read(&bytes, Some("Body")).unwrap().stack.unwrap();
    assert_eq!(st.levels.len(), 2);
    assert_eq!(st.point_count(), 8);
    // Cut short: the deflate stream is incomplete.
    let e = err(&bytes[..bytes.len() - data.len() / 2], Some("Body"));
    assert!(
        matches!(&e.kind, ReadErrorKind::Dicom(m) if m.contains("truncated")),
        "{e}"
    );
}

#[test]
fn unknown_transfer_syntax_is_named() {
    let bytes = file_with_meta("1.2.840.10008.1.2.4.", &explicit_bytes(&dataset(&[body()])));
    let e = err(&bytes, Some("Body"));
    assert!(
        matches!(&e.kind, ReadErrorKind::UnsupportedTransferSyntax { uid, .. }
            if uid == "1.2.840.10008.1.2.4."),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("unsupported transfer syntax 1.2.840.10008.1.2.4."),
        "{e}"
    );
}

#[test]
fn encapsulated_transfer_syntax_reads_its_explicit_data_set() {
    // JPEG Baseline: the data set (no pixel data here) is explicit VR little endian.
    let bytes = file_with_meta(
        "1.2.840.10008.1.2.4.50",
        &explicit_bytes(&dataset(&[body()])),
    );
    assert_eq!(
        read(&bytes, Some("Body"))
            .unwrap()
            .stack
            .unwrap()
            .point_count(),
        8
    );
}

#[test]
fn truncated_file_says_the_file_ends() {
    let bytes = file_with_meta("1.2.840.10008.1.2", &rtstruct(&[body()]));
    let e = err(&bytes[..bytes.len() - 20], Some("Body"));
    assert!(
        matches!(&e.kind, ReadErrorKind::Dicom(m) if m.contains("the file ends")),
        "{e}"
    );
    // Inside the file meta group.
    let e = err(&bytes[..150], Some("Body"));
    assert!(
        matches!(&e.kind, ReadErrorKind::Dicom(m) if m.contains("ends inside its file meta group")),
        "{e}"
    );
}

#[test]
fn without_roi_the_only_roi_with_contours_is_read() {
    let empty = hostile_common::Roi {
        number: "2".into(),
        name: "Empty".into(),
        items: None,
    };
    let i = read(&rtstruct(&[body(), empty]), None).unwrap();
    assert_eq!(i.roi.as_deref(), Some("Body"));
    let e = err(&rtstruct(&[body(), pair(2, "Other", 10.0)]), None);
    assert!(
        matches!(&e.kind, ReadErrorKind::NoSuchRoi { available, .. } if available.len() == 2),
        "{e}"
    );
}

#[test]
fn cli_takes_a_negative_roi_number_and_lists_orphans() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-rt-probe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("neg.dcm");
    let bytes = implicit_bytes(&dataset_without_set_items(
        &[
            pair(-1, "Neg", 0.0),
            pair(2, "Other", 10.0),
            pair(7, "Gone", 20.0),
        ],
        &[2],
    ));
    std::fs::write(&path, bytes).unwrap();
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_delone"))
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let p = path.to_str().unwrap();
    let (code, out, err) = run(&["info", p, "--roi", "-1"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("Neg"), "{out}");
    let (code, out, err) = run(&["info", p]);
    assert_eq!(code, Some(0), "{err}");
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with('7'))
        .unwrap();
    assert!(line.contains("not in StructureSetROISequence"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sagittal (x = const) or coronal (y = const) ROI is read as sections on those planes
/// (the stack view is the exact rotation to z = const); one such contour among axial ones is
/// refused with what it is, not as "vertex 1 is off its level's plane"; a tilted contour stays
/// that error.
#[test]
fn sagittal_and_coronal_contours_are_read_or_named() {
    for (axis, swap) in [('x', [2usize, 0, 1]), ('y', [0, 2, 1])] {
        // The square's (x, y, z) with its z moved into the `axis` coordinate.
        let plane = |c: f64| -> Vec<[f64; 3]> {
            square(c)
                .iter()
                .map(|p| [p[swap[0]], p[swap[1]], p[swap[2]]])
                .collect()
        };
        let bytes = rtstruct(&[roi(
            1,
            "S",
            vec![Item::closed(&plane(0.0)), Item::closed(&plane(2.0))],
        )]);
        let input = read(&bytes, Some("S")).unwrap_or_else(|e| panic!("{axis}: {e}"));
        assert_eq!(input.sections.sections.len(), 2, "{axis}");
        for s in &input.sections.sections {
            let n = s.plane.normal;
            assert_eq!(
                [n.x, n.y, n.z],
                if axis == 'x' {
                    [1.0, 0.0, 0.0]
                } else {
                    [0.0, 1.0, 0.0]
                }
            );
        }
        let (stack, conv) = input.sections.to_stack().expect("parallel planes");
        assert_eq!(stack.levels.len(), 2, "{axis}");
        // The rotation back gives every input point exactly (in either winding: the reader
        // orients the contours).
        for (l, c) in stack.levels.iter().zip([0.0, 2.0]) {
            let back: Vec<[f64; 3]> = l.contours[0]
                .points
                .iter()
                .map(|q| {
                    let b = conv.to_input_frame(delone::predicates::Point3::new(q.x, q.y, l.z));
                    [b.x, b.y, b.z]
                })
                .collect();
            for want in plane(c) {
                assert!(back.contains(&want), "{axis}: {want:?} not in {back:?}");
            }
        }
        // Mixed with an axial contour: refused as not axial.
        let bytes = rtstruct(&[roi(
            1,
            "M",
            vec![Item::closed(&square(0.0)), Item::closed(&plane(2.0))],
        )]);
        match err(&bytes, Some("M")).kind {
            ReadErrorKind::NotAxial { axis: a, value } => {
                assert_eq!((a, value), (axis, 2.0));
            }
            k => panic!("{axis}: {k:?}"),
        }
    }
    let mut tilted = square(0.0).to_vec();
    tilted[1][2] = 0.5;
    let bytes = rtstruct(&[roi(1, "T", vec![Item::closed(&tilted)])]);
    assert!(
        matches!(
            err(&bytes, Some("T")).kind,
            ReadErrorKind::Contour {
                defect: delone::contour::ContourDefect::OffPlane { vertex: 1 },
                ..
            }
        ),
        "tilted"
    );
}
