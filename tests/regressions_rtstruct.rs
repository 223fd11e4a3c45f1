//! Regression tests for defects of the RT Structure Set reader found by the fuzz helper
//! (issue 8). Each names the input and the expected typed result.

mod hostile_common;

use delone::io::ReadErrorKind;
use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
use delone::io::rtstruct::list_rois;
use dicom_core::VR;
use hostile_common::{Item, roi, rtstruct, square};

/// A contour whose z is NaN is a non-finite coordinate (it was reported as vertex 0 being off
/// its plane, because NaN != NaN).
#[test]
fn regression_rtstruct_nan_z_is_non_finite() {
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)),
            Item::closed(&square(2.0))
                .with_declared("3")
                .with_data(VR::DS, "0\\0\\nan\\4\\0\\nan\\4\\4\\nan"),
        ],
    );
    let e = read_contours_from_bytes(
        &rtstruct(&[r]),
        Format::RtStruct,
        &ReadOptions {
            roi: Some("Body".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    match &e.kind {
        ReadErrorKind::NonFinite { value } => assert!(value.is_nan()),
        ReadErrorKind::Dicom(_) => {} // if the DS parser refuses "nan" itself
        k => panic!("NaN z reported as {k:?}"),
    }
    assert_eq!(e.contour, Some(1));
}

/// NumberOfContourPoints near i64::MAX on three contours: listing the ROIs must not overflow
/// (it panicked with "attempt to add with overflow" in builds with overflow checks), and
/// reading the ROI is a count mismatch.
#[test]
fn regression_rtstruct_huge_declared_point_counts_do_not_overflow() {
    let big = "9223372036854775807";
    let r = roi(
        1,
        "Body",
        vec![
            Item::closed(&square(0.0)).with_declared(big),
            Item::closed(&square(1.0)).with_declared(big),
            Item::closed(&square(2.0)).with_declared(big),
        ],
    );
    let bytes = rtstruct(&[r]);
    let rois = list_rois(&bytes).unwrap();
    assert_eq!(rois.len(), 1);
    assert_eq!(rois[0].contours, 3);
    let e = read_contours_from_bytes(
        &bytes,
        Format::RtStruct,
        &ReadOptions {
            roi: Some("Body".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::CountMismatch { .. }), "{e}");
    assert_eq!(e.contour, Some(0));
}
