//! The contour readers on the shared files. Every asserted count was computed independently
//! of the crate by `tests/data/verify_counts.py` (token counting for SLC and `.contour`,
//! pydicom for RTSTRUCT, float ray casting for nesting).

use delone::contour::{ContourStack, Repair, StackConversion};
use delone::io::read::{
    ContourInput, Format, ReadOptions, read_contours, read_contours_from_bytes,
};
use delone::io::rtstruct::{list_rois, read_roi};
use delone::io::slc::write_slc;
use delone::io::{ReadError, ReadErrorKind};
use std::path::{Path, PathBuf};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

fn read(rel: &str, options: &ReadOptions) -> Result<ContourInput, ReadError> {
    read_contours(&data(rel), options)
}

fn sizes(st: &ContourStack) -> Vec<Vec<usize>> {
    st.levels
        .iter()
        .map(|l| l.contours.iter().map(|c| c.points.len()).collect())
        .collect()
}

#[test]
fn pelvis_slc() {
    let input = read("slc/pelvis1_2_3.slc", &ReadOptions::default()).unwrap();
    assert_eq!(input.format, Format::Slc);
    let st = input.stack.as_ref().unwrap();
    assert_eq!(
        sizes(st),
        vec![
            vec![62],
            vec![18, 14, 14, 14],
            vec![15, 15, 17, 22],
            vec![20, 19, 18, 21]
        ]
    );
    let per_level: Vec<usize> = sizes(st).iter().map(|l| l.iter().sum()).collect();
    assert_eq!(per_level, vec![62, 60, 69, 78]);
    assert_eq!(input.sections.sections.len(), 4);
    assert!(input.repairs.is_empty());
    // Unnested contours: all outer walls.
    assert!(input.stack_forests.iter().all(|f| f.max_depth() == 0));
    // The first point of the file, exactly.
    assert_eq!(st.levels[0].contours[0].points[0].x, 246.0);
    assert_eq!(st.levels[0].contours[0].source.line, Some(5));
}

#[test]
fn blibli_parallel_and_arbitrary_planes_agree() {
    let a = read("slc/blibli_parallele.slc", &ReadOptions::default()).unwrap();
    let b = read("slc/blibli_non_parallele.slc", &ReadOptions::default()).unwrap();
    let (sa, sb) = (a.stack.unwrap(), b.stack.unwrap());
    assert_eq!(sizes(&sa), vec![vec![3, 3], vec![4, 3], vec![3], vec![4]]);
    assert_eq!(b.conversion, Some(StackConversion::Exact));
    // Same coordinates, kept exactly by the SLC 1 → stack conversion.
    for (la, lb) in sa.levels.iter().zip(&sb.levels) {
        assert_eq!(la.z, lb.z);
        for (ca, cb) in la.contours.iter().zip(&lb.contours) {
            assert_eq!(ca.points, cb.points);
        }
    }
}

#[test]
fn bermano_contour() {
    let input = read("contour/Bermano.contour", &ReadOptions::default()).unwrap();
    assert_eq!(input.format, Format::Contour);
    assert_eq!(input.materials, vec![0, 1]);
    assert_eq!(input.material, Some(1));
    let n: Vec<usize> = input
        .sections
        .sections
        .iter()
        .map(|s| s.contours.iter().map(|c| c.points.len()).sum())
        .collect();
    assert_eq!(n, vec![72, 86, 79, 76, 36]);
    assert_eq!(input.sections.point_count(), 349);
    // Non-parallel planes: no stack.
    assert!(input.stack.is_none() && input.stack_refusal.is_none());
    // The decimal vertices are not exactly coplanar: reported, not silently accepted.
    assert!(input.repairs.iter().all(
        |r| matches!(r, Repair::NotExactlyPlanar { max_distance, .. } if *max_distance < 1e-3)
    ));
    assert!(!input.repairs.is_empty());
    // Plane 0 is written a x + b y + c z + d = 0 (d = -36.978758): the origin must satisfy
    // a x + b y + c z = 36.978758.
    let p = input.sections.sections[0].plane;
    let s = p.normal.x * p.origin.x + p.normal.y * p.origin.y + p.normal.z * p.origin.z;
    assert!((s - 36.978758).abs() < 1e-9, "{s}");
    // Refused under exact planarity.
    let strict = ReadOptions {
        planarity: delone::contour::Planarity::Exact,
        ..Default::default()
    };
    let e = read("contour/Bermano.contour", &strict).unwrap_err();
    assert!(matches!(
        e.kind,
        ReadErrorKind::Contour {
            defect: delone::contour::ContourDefect::NonPlanar { .. },
            ..
        }
    ));
    assert!(e.line.is_some());
}

#[test]
fn ringc_materials() {
    // Material 1: one loop per plane.
    let m1 = read("contour/ringc.contour", &ReadOptions::default()).unwrap();
    assert_eq!(m1.materials, vec![0, 1, 2]);
    assert_eq!(m1.material, Some(1));
    let loops: Vec<Vec<usize>> = m1
        .sections
        .sections
        .iter()
        .map(|s| s.contours.iter().map(|c| c.points.len()).collect())
        .collect();
    assert_eq!(loops, vec![vec![29], vec![29], vec![32], vec![32]]);
    // Plane 0 is written a x + b y + c z = d (d = -0.19344): derived from the vertices.
    let p = m1.sections.sections[0].plane;
    let s = p.normal.x * p.origin.x + p.normal.y * p.origin.y + p.normal.z * p.origin.z;
    assert!((s + 0.19344).abs() < 1e-9, "{s}");
    // Material 2: two nested loops on planes 0 and 1 (an annulus), absent from planes 2, 3.
    let m2 = read(
        "contour/ringc.contour",
        &ReadOptions {
            material: Some(2),
            ..Default::default()
        },
    )
    .unwrap();
    let mut loops: Vec<Vec<usize>> = m2
        .sections
        .sections
        .iter()
        .map(|s| {
            let mut v: Vec<usize> = s.contours.iter().map(|c| c.points.len()).collect();
            v.sort();
            v
        })
        .collect();
    loops.sort();
    assert_eq!(loops, vec![vec![40, 44], vec![40, 44]]);
    assert!(m2.section_forests.iter().all(|f| f.hole_count() == 1));
    // Material 0 (the outside): two loops per plane on planes 0 and 1.
    let m0 = read(
        "contour/ringc.contour",
        &ReadOptions {
            material: Some(0),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(m0.sections.point_count(), 40 + 65 + 40 + 65 + 32 + 32);
}

#[test]
fn dicompyler_rois() {
    let bytes = std::fs::read(data("rtstruct/dicompyler_rtss.dcm")).unwrap();
    let rois = list_rois(&bytes).unwrap();
    assert_eq!(rois.len(), 10);
    let get = |name: &str| rois.iter().find(|r| r.name == name).unwrap();
    assert_eq!(
        (get("Lt Lung").contours, get("Lt Lung").points),
        (165, 19956)
    );
    assert_eq!((get("BODY").contours, get("BODY").points), (141, 51846));
    assert_eq!((get("Heart").contours, get("Heart").points), (33, 4732));
    assert_eq!(get("Areola").contours, 0);
    assert_eq!(
        get("BODY").geometric_types,
        vec![("CLOSED_PLANAR".to_string(), 141)]
    );
    assert_eq!(get("BODY").number, 1);
}

#[test]
fn dicompyler_lung_and_body() {
    let lung = read(
        "rtstruct/dicompyler_rtss.dcm",
        &ReadOptions {
            roi: Some("Lt Lung".into()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(lung.roi.as_deref(), Some("Lt Lung"));
    let st = lung.stack.as_ref().unwrap();
    assert_eq!(st.levels.len(), 80);
    assert_eq!(st.contour_count(), 165);
    assert_eq!(st.point_count(), 19956);
    let holes: usize = lung.stack_forests.iter().map(|f| f.hole_count()).sum();
    assert_eq!(holes, 77);
    let outer: Vec<usize> = lung
        .stack_forests
        .iter()
        .map(|f| f.outer_wall_count())
        .collect();
    assert_eq!(outer.windows(2).filter(|w| w[0] != w[1]).count(), 10);
    let counts: Vec<usize> = st.levels.iter().map(|l| l.contours.len()).collect();
    assert_eq!(counts.windows(2).filter(|w| w[0] != w[1]).count(), 36);
    assert_eq!(counts.iter().max(), Some(&7));
    // Levels sorted, dz = 3 mm somewhere.
    assert!(st.levels.windows(2).all(|w| w[0].z < w[1].z));

    // By number.
    let body = read(
        "rtstruct/dicompyler_rtss.dcm",
        &ReadOptions {
            roi: Some("1".into()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(body.roi.as_deref(), Some("BODY"));
    let st = body.stack.as_ref().unwrap();
    assert_eq!(
        (st.levels.len(), st.contour_count(), st.point_count()),
        (98, 141, 51846)
    );
    let holes: usize = body.stack_forests.iter().map(|f| f.hole_count()).sum();
    assert_eq!(holes, 2);
}

#[test]
fn dicom_preamble_variants_read_the_same() {
    let bytes = std::fs::read(data("rtstruct/dicompyler_rtss.dcm")).unwrap();
    assert_eq!(&bytes[128..132], b"DICM");
    let full = read_roi(&bytes, "Heart").unwrap();
    // Without the 128-byte preamble (magic first).
    let no_preamble = read_roi(&bytes[128..], "Heart").unwrap();
    assert_eq!(full, no_preamble);
    assert_eq!(full.point_count(), 4732);
}

#[test]
fn pydicom_bare_dataset() {
    let bytes = std::fs::read(data("rtstruct/pydicom_rtstruct.dcm")).unwrap();
    assert_ne!(&bytes[..4], b"DICM");
    let rois = list_rois(&bytes).unwrap();
    let names: Vec<&str> = rois.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, vec!["patient", "Isocenter 1", "Isocenter 2"]);
    assert_eq!((rois[0].contours, rois[0].points), (3, 17));
    // Each contour repeats its first point at the end (an explicit closure): read without
    // consent, each removal reported as such, on its contour's last vertex.
    let input = read(
        "rtstruct/pydicom_rtstruct.dcm",
        &ReadOptions {
            roi: Some("patient".into()),
            ..Default::default()
        },
    )
    .unwrap();
    let st = input.stack.unwrap();
    assert_eq!(st.contour_count(), 3);
    assert_eq!(st.point_count() + input.repairs.len(), 17);
    assert_eq!(input.repairs.len(), 3);
    for r in &input.repairs {
        match r {
            delone::contour::Repair::RemovedClosingPoint {
                level,
                contour,
                vertex,
                ..
            } => {
                // The last point as read: the kept contour has exactly the points before it.
                assert_eq!(st.levels[*level].contours[*contour].points.len(), *vertex);
                assert!(r.to_string().contains("pydicom_rtstruct.dcm"), "{r}");
            }
            r => panic!("unexpected repair {r:?}"),
        }
    }
}

#[test]
fn rt_typed_refusals() {
    let rel = "rtstruct/pydicom_rtstruct.dcm";
    let e = read(
        rel,
        &ReadOptions {
            roi: Some("Isocenter 1".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e.kind,
        ReadErrorKind::NotClosedPlanar {
            roi: "Isocenter 1".into(),
            geometric_type: "POINT".into(),
            count: 1,
            total: 1,
        }
    );
    let e = read(
        "rtstruct/dicompyler_rtss.dcm",
        &ReadOptions {
            roi: Some("Areola".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e.kind,
        ReadErrorKind::EmptyRoi {
            roi: "Areola".into()
        }
    );
    let e = read(
        rel,
        &ReadOptions {
            roi: Some("liver".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e.kind, ReadErrorKind::NoSuchRoi { ref available, .. } if available.len() == 3)
    );
    let e = read(rel, &ReadOptions::default()).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::NoSuchRoi { .. }));
    // Garbage is a DICOM error, not a panic.
    let e = read_contours_from_bytes(
        b"not dicom at all",
        Format::RtStruct,
        &ReadOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Dicom(_)));
}

#[test]
fn slc_writer_round_trip() {
    let input = read("slc/pelvis1_2_3.slc", &ReadOptions::default()).unwrap();
    let st = input.stack.unwrap();
    let mut buf = Vec::new();
    write_slc(&st, &mut buf).unwrap();
    let back = read_contours_from_bytes(&buf, Format::Slc, &ReadOptions::default()).unwrap();
    let bst = back.stack.unwrap();
    assert_eq!(bst.levels.len(), st.levels.len());
    for (a, b) in st.levels.iter().zip(&bst.levels) {
        assert_eq!(a.z, b.z);
        let pa: Vec<_> = a.contours.iter().map(|c| &c.points).collect();
        let pb: Vec<_> = b.contours.iter().map(|c| &c.points).collect();
        assert_eq!(pa, pb);
    }
    // SLC 1 writer too.
    let mut buf = Vec::new();
    delone::io::slc::write_slc_sections(&input.sections, &mut buf).unwrap();
    let back = read_contours_from_bytes(&buf, Format::Slc, &ReadOptions::default()).unwrap();
    let geom = |cs: &delone::contour::CrossSections| {
        cs.sections
            .iter()
            .map(|s| {
                (
                    s.plane,
                    s.contours
                        .iter()
                        .map(|c| c.points.clone())
                        .collect::<Vec<_>>(),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(geom(&back.sections), geom(&input.sections));
}

#[test]
fn error_display_is_one_line_with_file_and_line() {
    let e = read(
        "rtstruct/pydicom_rtstruct.dcm",
        &ReadOptions {
            roi: Some("Isocenter 1".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    let s = e.to_string();
    assert!(!s.contains('\n'));
    assert!(s.contains("pydicom_rtstruct.dcm"), "{s}");
    let e = read_contours(Path::new("/nonexistent/x.slc"), &ReadOptions::default()).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Io(_)));
    let e = read_contours(Path::new("x.txt"), &ReadOptions::default()).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Unsupported(_)));
}
