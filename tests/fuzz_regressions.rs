//! Regression tests for defects found by the fuzz targets (`fuzz/`, issue 8). Each test names
//! the target that found the input (or the known risk it guards), gives the minimised input
//! inline, and asserts the typed result that the fixed code returns.

use delone::io::ReadErrorKind;
use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
use delone::io::rtstruct::list_rois;

/// A contour of the fuzz targets' stacks: points in order, numbered `i` in the stack.
fn contour(i: usize, pts: &[(f64, f64)]) -> delone::contour::Contour {
    delone::contour::Contour {
        points: pts
            .iter()
            .map(|&(x, y)| delone::predicates::Point2::new(x, y))
            .collect(),
        source: delone::contour::SourceRef {
            file: None,
            line: None,
            contour_index: i,
        },
    }
}

/// Asserts that `bytes` read as an RT Structure Set are refused, before any large allocation,
/// with a DICOM error naming the element's declared value length and the bytes left.
fn refused_length(bytes: &[u8], declared: u64) {
    let e = list_rois(bytes).unwrap_err();
    match &e.kind {
        ReadErrorKind::Dicom(m) => assert!(
            m.contains(&format!("declares a value of {declared} bytes")) && m.contains("left"),
            "{e}"
        ),
        k => panic!("refused as {k:?}, not as a length too large: {e}"),
    }
    assert!(!e.to_string().contains('\n'));
    let e2 = read_contours_from_bytes(
        bytes,
        Format::RtStruct,
        &ReadOptions {
            roi: Some("1".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(e2.kind, e.kind);
}

/// Known risk of issue 8 (read_rtstruct): a bare explicit VR data set whose first element,
/// an OB, declares 0xFFFFFFF0 bytes. `dicom-parser` reserved and zero-filled 4 GiB for these
/// 12 bytes before failing to read them.
#[test]
fn regression_rtstruct_bare_explicit_ob_length_4gib() {
    let bytes = [
        0x08, 0x00, 0x16, 0x00, b'O', b'B', 0x00, 0x00, 0xF0, 0xFF, 0xFF, 0xFF,
    ];
    refused_length(&bytes, 0xFFFF_FFF0);
}

/// The same in implicit VR: (0008,0016) is a UI by the dictionary, declared 0xFFFFFFF0 bytes.
#[test]
fn regression_rtstruct_bare_implicit_ui_length_4gib() {
    let bytes = [0x08, 0x00, 0x16, 0x00, 0xF0, 0xFF, 0xFF, 0xFF];
    refused_length(&bytes, 0xFFFF_FFF0);
}

/// After the `DICM` magic, a file meta element (0002,0002) written with the long-form VR OB
/// and a length of 0xFFFFFF00 (the meta reader reserved that much for the UID string).
#[test]
fn regression_rtstruct_meta_element_length_4gib() {
    let mut bytes = b"DICM".to_vec();
    // (0002,0000) UL 4: group length 24.
    bytes.extend_from_slice(&[0x02, 0x00, 0x00, 0x00, b'U', b'L', 0x04, 0x00, 24, 0, 0, 0]);
    // (0002,0002) OB, reserved, length 0xFFFFFF00, then 8 bytes of value.
    bytes.extend_from_slice(&[0x02, 0x00, 0x02, 0x00, b'O', b'B', 0x00, 0x00, 0x00, 0xFF]);
    bytes.extend_from_slice(&[0xFF, 0xFF, b'1', b'.', b'2', 0, 0, 0, 0, 0]);
    refused_length(&bytes, 0xFFFF_FF00);
}

/// The same defect inside an undefined-length sequence item: StructureSetROISequence
/// (3006,0020) SQ of undefined length, an item of undefined length, then ROIName (3006,0026)
/// written as UN (long form) declaring 0x7FFFFFF0 bytes.
#[test]
fn regression_rtstruct_nested_item_element_length_2gib() {
    let bytes = [
        0x06, 0x30, 0x20, 0x00, b'S', b'Q', 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, // SQ
        0xFE, 0xFF, 0x00, 0xE0, 0xFF, 0xFF, 0xFF, 0xFF, // item, undefined length
        0x06, 0x30, 0x26, 0x00, b'U', b'N', 0x00, 0x00, 0xF0, 0xFF, 0xFF, 0x7F, // UN
        b'B', b'o', b'd', b'y',
    ];
    refused_length(&bytes, 0x7FFF_FFF0);
}

/// read_contour (`fuzz/artifacts/read_contour/crash-b6589fc6…`, base64 `MA==`): the text
/// `0`, a `.contour` file with zero planes, was accepted with material 0 although no
/// material occurs in it (the list of materials was empty). A file without edges names no
/// material: refused at its first line.
#[test]
fn regression_contour_zero_planes_names_no_material() {
    for text in [
        "0",
        "1\n0 0 1 0\n0 0\n",
        "1\n0 0 1 0\n3 0\n0 0 0\n1 0 0\n0 1 0\n",
    ] {
        let e = read_contours_from_bytes(text.as_bytes(), Format::Contour, &ReadOptions::default())
            .unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{text:?}: {e}");
        assert_eq!(e.line, Some(1), "{text:?}: {e}");
        assert!(e.to_string().contains("no material"), "{e}");
    }
}

/// psm_stack (`fuzz/artifacts/psm_stack/crash-4456a778…`, found in the first minute): a
/// 1×6 rectangle at z = 4 below a 2×5 rectangle and a small triangle at z = 7 (the fuzz
/// spec's shapes, coordinates computed by hand from `fuzz/fuzz_targets/common/shapes.rs`).
/// The stack validates; the PSM's union-of-tetrahedra assembly left a non-manifold vertex that
/// its repairs did not resolve, so it returned `PsmError::Check`. Since session 4 (forced fills
/// that would bury a contour vertex are passed over, forced removal at a pinched vertex) it is
/// resolved: `Ok` is the only right answer (the fuzz target's strict oracle), with a mesh that
/// passes the check and keeps every contour vertex.
#[test]
fn regression_psm_rectangle_below_rectangle_and_triangle() {
    use delone::contour::{ContourStack, Level, ValidationOptions};
    let mut stack = ContourStack {
        levels: vec![
            Level {
                z: 4.0,
                contours: vec![contour(
                    0,
                    &[(-15.0, -15.0), (-14.0, -15.0), (-14.0, -9.0), (-15.0, -9.0)],
                )],
            },
            Level {
                z: 7.0,
                contours: vec![
                    contour(1, &[(7.0, -5.0), (9.0, -5.0), (9.0, 0.0), (7.0, 0.0)]),
                    contour(2, &[(-16.0, -13.0), (-17.5, -12.25), (-17.5, -13.75)]),
                ],
            },
        ],
    };
    stack
        .prepare(&ValidationOptions::default())
        .expect("the stack is valid");
    match delone::psm::reconstruct(&stack, None) {
        Ok(rec) => {
            let report = delone::mesh::check(&rec.mesh);
            assert!(report.is_ok(), "PSM mesh fails the check: {report:?}");
            for l in &stack.levels {
                for p in l.contours.iter().flat_map(|c| &c.points) {
                    assert!(
                        rec.mesh
                            .vertices
                            .iter()
                            .any(|v| v.x == p.x && v.y == p.y && v.z == l.z),
                        "contour vertex {p:?} at z {} lost",
                        l.z
                    );
                }
            }
        }
        Err(e) => panic!("validated stack refused: {e}"),
    }
}

/// ism_stack (`fuzz/artifacts/ism_stack/crash-4ce4e24d…`, base64
/// `////ywH/Fcv4XwAAABUPjf//vv//`, after 549 s): a unit square at z = −1 with corner
/// (−8, 23) and a unit square at z = 7 with corner (0, 0), polygonised with 16 cells along
/// the largest side (cell 1.5, as the fuzz target does). `ism::reconstruct` returned `Ok` with
/// an empty mesh (0 vertices, 0 faces), which fails `mesh::check`: an unchecked result. The
/// ISM must refuse with a typed `IsmError` or return a mesh that passes the check (fixed: the
/// library checks every mesh it returns).
#[test]
fn regression_ism_two_far_unit_squares_not_an_empty_ok() {
    use delone::contour::{ContourStack, Level, ValidationOptions};
    use delone::ism::polygonise::PolygoniseOptions;
    use delone::ism::{IsmOptions, reconstruct};
    let square = |i: usize, x: f64, y: f64| {
        contour(i, &[(x, y), (x + 1.0, y), (x + 1.0, y + 1.0), (x, y + 1.0)])
    };
    let stack = ContourStack {
        levels: vec![
            Level {
                z: -1.0,
                contours: vec![square(0, -8.0, 23.0)],
            },
            Level {
                z: 7.0,
                contours: vec![square(1, 0.0, 0.0)],
            },
        ],
    };
    let mut cs = stack.to_sections();
    cs.prepare(&ValidationOptions::default())
        .expect("two unit squares on two planes are valid");
    let opts = IsmOptions {
        polygonise: PolygoniseOptions {
            cell: Some(24.0 / 16.0),
            ..Default::default()
        },
        ..Default::default()
    };
    if let Ok(r) = reconstruct(&cs, &opts) {
        let report = delone::mesh::check(&r.mesh);
        assert!(
            report.is_ok(),
            "ism::reconstruct returned Ok with a mesh that fails the check: {report:?}"
        );
    }
}

/// ism_stack, strict (`fuzz/artifacts/ism_stack/crash-79c659f4…`, base64
/// `uTD/fbm5G365AEIAAP///xW5Ibmh`, decoded by `cargo fuzz fmt`): two triangles of radius 1,
/// centred at (−23, 0) on z = 0 and at (0, 0) on z = −1, polygonised with 16 cells along the
/// largest side (cell ≈ 1.5, larger than either triangle). No lattice edge crossed the two
/// small blobs, and the ISM refused with "mesh check failed: no faces": typed, but it did not
/// say which part was lost nor what to do. Now the contour the lattice misses is named, with
/// a cell size that resolves it, and that cell size gives a checked mesh.
#[test]
fn regression_ism_contour_smaller_than_a_cell_is_named() {
    use delone::contour::{CrossSections, PlanarContour, Plane, Section, SourceRef};
    use delone::ism::polygonise::PolygoniseOptions;
    use delone::ism::{IsmError, IsmOptions, reconstruct};
    use delone::predicates::Point3;
    let q = |v: f64| (v * 4.0).round() / 4.0;
    let triangle = |i: usize, cx: f64, z: f64| {
        let plane = Plane {
            origin: Point3::new(0.0, 0.0, z),
            normal: Point3::new(0.0, 0.0, 1.0),
        };
        let points = (0..3)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 3.0;
                Point3::new(q(cx + a.cos()), q(a.sin()), z)
            })
            .collect();
        Section {
            plane,
            contours: vec![PlanarContour {
                plane,
                points,
                source: SourceRef {
                    file: None,
                    line: None,
                    contour_index: i,
                },
            }],
        }
    };
    let mut cs = CrossSections {
        sections: vec![triangle(0, 0.0, -1.0), triangle(1, -23.0, 0.0)],
    };
    cs.prepare(&delone::contour::ValidationOptions::default())
        .expect("two triangles on two planes are valid");
    let with_cell = |cell: f64| IsmOptions {
        polygonise: PolygoniseOptions {
            cell: Some(cell),
            ..Default::default()
        },
        ..Default::default()
    };
    let suggested = match reconstruct(&cs, &with_cell(24.5 / 16.0)) {
        Err(e @ IsmError::MissedContour { size, cell, .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("use a cell size below"), "{msg}");
            assert!(size < 2.0 && cell > size / 4.0, "{msg}");
            size / 4.0
        }
        other => panic!("expected the missed contour to be named, got {other:?}"),
    };
    let r = reconstruct(&cs, &with_cell(suggested)).expect("the suggested cell resolves it");
    assert!(delone::mesh::check(&r.mesh).is_ok());
}

/// psm_stack with `DELONE_FUZZ_LENIENT=1` (`fuzz/artifacts/psm_stack/crash-79183868…`, base64
/// `KwD/f39/f3//d3d3dwAAACB3d39/fwB/x38vMP9/x8dHg0dH`): a triangle at z = 0, a 1×16 rectangle
/// and a small triangle at z = 7 (coordinates computed by hand from the fuzz spec). The PSM
/// returned `Ok` with a mesh that lacks the contour vertex (24, 23) at z = 7: a contour vertex
/// lost. First fixed by refusing such a result with the typed check error; since session 4 the
/// repairs keep the vertex, and `Ok` (every contour vertex kept, the check passed) is the only
/// right answer.
#[test]
fn regression_psm_keeps_every_contour_vertex() {
    use delone::contour::{ContourStack, Level, ValidationOptions};
    let mut stack = ContourStack {
        levels: vec![
            Level {
                z: 0.0,
                contours: vec![contour(0, &[(7.0, 23.0), (-1.5, 23.75), (-1.5, 22.25)])],
            },
            Level {
                z: 7.0,
                contours: vec![
                    contour(1, &[(7.0, 23.0), (8.0, 23.0), (8.0, 39.0), (7.0, 39.0)]),
                    contour(2, &[(24.0, 23.0), (22.5, 23.75), (22.5, 22.25)]),
                ],
            },
        ],
    };
    stack
        .prepare(&ValidationOptions::default())
        .expect("the stack is valid");
    match delone::psm::reconstruct(&stack, None) {
        Ok(rec) => {
            for l in &stack.levels {
                for p in l.contours.iter().flat_map(|c| &c.points) {
                    assert!(
                        rec.mesh
                            .vertices
                            .iter()
                            .any(|v| v.x == p.x && v.y == p.y && v.z == l.z),
                        "contour vertex {p:?} at z {} lost",
                        l.z
                    );
                }
            }
            let report = delone::mesh::check(&rec.mesh);
            assert!(report.is_ok(), "PSM mesh fails the check: {report:?}");
        }
        Err(e) => panic!("validated stack refused: {e}"),
    }
}

/// read_rtstruct (`tests/data/fuzz/rtstruct_newline_8837d2ae.dcm`, see the README there): a
/// geometric type with a newline in it (`CLOSED_PLA\nAR`) made a two-line error message; text
/// from the file is now escaped, so the refusal is one line that still names the type.
#[test]
fn regression_rtstruct_error_with_newline_in_the_file_is_one_line() {
    use delone::io::rtstruct::read_roi;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/fuzz/rtstruct_newline_8837d2ae.dcm"
    );
    let bytes = std::fs::read(path).unwrap();
    let rois = list_rois(&bytes).expect("the ROI list is readable");
    let mut refused = 0;
    for roi in &rois {
        for key in [roi.name.clone(), roi.number.to_string()] {
            if let Err(e) = read_roi(&bytes, &key) {
                let msg = e.to_string();
                assert!(!msg.contains('\n'), "two lines: {msg:?}");
                if let ReadErrorKind::NotClosedPlanar { geometric_type, .. } = &e.kind
                    && geometric_type.contains('\n')
                {
                    assert!(msg.contains("CLOSED_PLA\\nAR"), "{msg}");
                    refused += 1;
                }
            }
        }
    }
    assert!(refused > 0, "the ROI with the mangled type is refused");
}

/// read_slc (`tests/data/fuzz/slc_negative_zero_9b1776a7.slc`, see the README there): an SLC 1
/// file of four parallel planes whose last contour has a vertex (−0, 2) on its straight side
/// x = 0. The stack was accepted with that contour's orientation undecided (the lexicographic
/// minimum put −0 before +0, at a collinear vertex). Every accepted contour has the
/// orientation of its nesting depth: here all are outer walls, counter-clockwise.
#[test]
fn regression_slc_negative_zero_orientation() {
    use delone::contour::forest::contour_orientation;
    use delone::predicates::Sign;
    let bytes = std::fs::read(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/fuzz/slc_negative_zero_9b1776a7.slc"),
    )
    .expect("fuzz input");
    let input = read_contours_from_bytes(&bytes, Format::Slc, &ReadOptions::default())
        .expect("a valid SLC file");
    let stack = input.stack_or_err().expect("parallel planes");
    assert_eq!(stack.levels.len(), 4);
    for (li, l) in stack.levels.iter().enumerate() {
        for (ci, c) in l.contours.iter().enumerate() {
            assert_eq!(
                contour_orientation(&c.points),
                Sign::Positive,
                "level {li}, contour {ci}"
            );
        }
    }
}

/// read_rtstruct (`tests/data/fuzz/rtstruct_tab_name_609c3d1d.dcm`, see the README there): an
/// ROI named "\t±t" was listed under that name but `--roi` with it found nothing (requests
/// were trimmed of all white space, names only of DICOM padding). Every listed ROI must be
/// found by its listed name and by its number (or refused for another reason).
#[test]
fn regression_rtstruct_every_listed_roi_is_selectable() {
    use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/fuzz/rtstruct_tab_name_609c3d1d.dcm"
    );
    let bytes = std::fs::read(path).unwrap();
    let rois = list_rois(&bytes).expect("the ROI list is readable");
    assert!(rois.iter().any(|r| r.name == "\t±t"), "{rois:?}");
    for roi in rois.iter().filter(|r| r.in_structure_set) {
        for key in [roi.name.clone(), roi.number.to_string()] {
            let options = ReadOptions {
                roi: Some(key.clone()),
                ..Default::default()
            };
            if let Err(e) = read_contours_from_bytes(&bytes, Format::RtStruct, &options) {
                assert!(
                    !matches!(e.kind, ReadErrorKind::NoSuchRoi { .. }),
                    "listed ROI {key:?} not found: {e}"
                );
            }
        }
    }
}

/// read_contour (`tests/data/fuzz/contour_lone_cr_352140e6.contour`: LF, CR, NUL): the NUL
/// is on line 3 once a lone CR ends a line as LF does (session 10); the error says line 3, in
/// one line, and the fuzz oracle counts lines the same way.
#[test]
fn regression_contour_lone_cr_counts_as_a_line() {
    let b = include_bytes!("data/fuzz/contour_lone_cr_352140e6.contour");
    let e = read_contours_from_bytes(b, Format::Contour, &ReadOptions::default()).unwrap_err();
    assert_eq!(e.line, Some(3), "{e}");
    assert!(!e.to_string().contains('\n'), "{e}");
}
