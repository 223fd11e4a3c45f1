//! Oracle: arbitrary bytes read as a DICOM RT Structure Set give `Ok` or a typed `ReadError`
//! (one line), never a panic, and no allocation sized by an unchecked length or count. When the
//! ROIs can be listed, each listed ROI read for a surface (`read_contours_from_bytes` with the
//! ROI's name, then with its number) is `Ok` or a typed error; on `Ok` both views re-validate
//! (`common::check_input`), the stack holds exactly the listed number of contours and at least
//! the listed number of points (the listing sums the declared counts; nothing may be dropped),
//! and only `CLOSED_PLANAR` was listed for it. Reading without an ROI is refused.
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
    if let Ok(i) = read_contours_from_bytes(data, Format::RtStruct, &ReadOptions::default()) {
        panic!("read without an ROI: {:?}", i.roi);
    }
    for info in rois.iter().take(4) {
        for key in [info.name.clone(), info.number.to_string()] {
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
                    let Some(read) = rois.iter().find(|r| Some(&r.name) == input.roi.as_ref())
                    else {
                        panic!("read ROI {:?} is not listed", input.roi);
                    };
                    if read.number == info.number {
                        let stack = input.stack.as_ref().expect("RT contours are parallel");
                        assert_eq!(stack.contour_count(), read.contours, "contours dropped");
                        // `points` sums the declared NumberOfContourPoints (absent: 0), which
                        // the reader checks against the data when present.
                        assert!(stack.point_count() >= read.points, "points dropped");
                        assert!(
                            read.geometric_types
                                .iter()
                                .all(|(t, _)| t == "CLOSED_PLANAR"),
                            "a surface from {:?}",
                            read.geometric_types
                        );
                    }
                }
            }
        }
    }
});
