//! Oracle: arbitrary bytes read as a DICOM RT Structure Set give `Ok` or a typed `ReadError`
//! (one line), never a panic, and no allocation sized by an unchecked length or count. When the
//! ROIs can be listed, each listed ROI read for a surface (`read_contours_from_bytes` with the
//! ROI's name, then with its number) is `Ok` or a typed error; on `Ok` both views re-validate
//! (`common::check_input`), the stack holds exactly the listed number of contours and at least
//! the listed number of points less the explicit closing points it reports (the listing
//! counts ContourData's points; nothing else may be dropped), and only `CLOSED_PLANAR` or
//! `CLOSEDPLANAR_XOR` was listed for it. Reading without an ROI is refused
//! unless exactly one listed ROI has contours.
#![no_main]

#[path = "common/mod.rs"]
mod common;

use delone::io::ReadErrorKind;
use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
use delone::io::rtstruct::list_rois;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let rois = match list_rois(data) {
        Err(e) => {
            common::check_error(&e, None);
            return;
        }
        Ok(r) => r,
    };
    // Without an ROI only a file with exactly one ROI that has contours is read.
    let with_contours = rois.iter().filter(|r| r.contours > 0).count();
    match read_contours_from_bytes(data, Format::RtStruct, &ReadOptions::default()) {
        Ok(i) => assert_eq!(with_contours, 1, "read without an ROI: {:?}", i.roi),
        Err(e) => common::check_error(&e, None),
    }
    for info in rois.iter().take(4) {
        // An ROI missing from StructureSetROISequence has no name: only its number finds it.
        let keys = if info.in_structure_set {
            vec![info.name.clone(), info.number.to_string()]
        } else {
            vec![info.number.to_string()]
        };
        for key in keys {
            let options = ReadOptions {
                roi: Some(key.clone()),
                ..Default::default()
            };
            match read_contours_from_bytes(data, Format::RtStruct, &options) {
                Err(e) => {
                    common::check_error(&e, None);
                    if let ReadErrorKind::NoSuchRoi { .. } = e.kind {
                        panic!("listed ROI {key:?} not found: {e}");
                    }
                }
                Ok(input) => {
                    common::check_input(&input, &options);
                    // Names and numbers may be ambiguous (two ROIs with one name): compare
                    // only with the ROI actually read.
                    // An ROI missing from StructureSetROISequence is named by its number.
                    let Some(read) = rois.iter().find(|r| {
                        let named = if r.in_structure_set {
                            r.name.clone()
                        } else {
                            r.number.to_string()
                        };
                        Some(&named) == input.roi.as_ref()
                    }) else {
                        panic!("read ROI {:?} is not listed", input.roi);
                    };
                    if read.number == info.number {
                        // Axial, sagittal or coronal: parallel planes, so a stack, unless its
                        // validation refused it (then the refusal says why).
                        let Some(stack) = input.stack.as_ref() else {
                            assert!(input.stack_refusal.is_some(), "no stack and no refusal");
                            continue;
                        };
                        assert_eq!(stack.contour_count(), read.contours, "contours dropped");
                        // `points` counts the points of ContourData; an explicit closing
                        // point (the first written again at the end) is removed and reported.
                        let closing = input
                            .repairs
                            .iter()
                            .filter(|r| {
                                matches!(r, delone::contour::Repair::RemovedClosingPoint { .. })
                            })
                            .count();
                        assert!(stack.point_count() + closing >= read.points, "points dropped");
                        assert!(
                            read.geometric_types
                                .iter()
                                .all(|(t, _)| delone::io::rtstruct::bounds_surface(t)),
                            "a surface from {:?}",
                            read.geometric_types
                        );
                    }
                }
            }
        }
    }
});
