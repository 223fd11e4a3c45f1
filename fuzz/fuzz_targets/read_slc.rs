//! Oracle: arbitrary bytes read as SLC / CNT (`read_contours_from_bytes`) give `Ok` or a typed
//! `ReadError` (one line, its line number inside the file), never a panic; counts are checked
//! before allocating (libFuzzer's `-malloc_limit_mb` catches an allocation sized by a count).
//! On `Ok`: both views re-validate, forests and orientations agree (`common::check_input`), and
//! writing the contours back as SLC (`write_slc` / `write_slc_sections`) and reading that gives
//! exactly the same vertices, planes and levels (the writer uses shortest round-trip floats).
#![no_main]

#[path = "common/mod.rs"]
mod common;

use delone::contour::{ContourStack, CrossSections};
use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
use delone::io::slc::{write_slc, write_slc_sections};
use libfuzzer_sys::fuzz_target;

fn same_stack(a: &ContourStack, b: &ContourStack) -> bool {
    a.levels.len() == b.levels.len()
        && a.levels.iter().zip(&b.levels).all(|(x, y)| {
            x.z.to_bits() == y.z.to_bits()
                && x.contours.len() == y.contours.len()
                && x.contours
                    .iter()
                    .zip(&y.contours)
                    .all(|(c, d)| c.points == d.points)
        })
}

fn same_sections(a: &CrossSections, b: &CrossSections) -> bool {
    a.sections.len() == b.sections.len()
        && a.sections.iter().zip(&b.sections).all(|(x, y)| {
            x.plane == y.plane
                && x.contours.len() == y.contours.len()
                && x.contours
                    .iter()
                    .zip(&y.contours)
                    .all(|(c, d)| c.points == d.points)
        })
}

fuzz_target!(|data: &[u8]| {
    let text = std::str::from_utf8(data).ok();
    for fix_repeated in [false, true] {
        let options = ReadOptions {
            fix_repeated,
            ..Default::default()
        };
        match read_contours_from_bytes(data, Format::Slc, &options) {
            Err(e) => common::check_error(&e, text),
            Ok(input) => {
                common::check_input(&input, &options);
                // Round trip through the writer (the oriented contours are re-read as they are).
                let mut buf = Vec::new();
                let plain = ReadOptions::default();
                if let (None, Some(stack)) = (&input.conversion, &input.stack) {
                    write_slc(stack, &mut buf).unwrap();
                    let back = read_contours_from_bytes(&buf, Format::Slc, &plain)
                        .unwrap_or_else(|e| panic!("written SLC 0 is refused: {e}"));
                    assert!(
                        same_stack(stack, back.stack.as_ref().unwrap()),
                        "SLC 0 round trip changed the stack"
                    );
                } else {
                    write_slc_sections(&input.sections, &mut buf).unwrap();
                    let back = read_contours_from_bytes(&buf, Format::Slc, &plain)
                        .unwrap_or_else(|e| panic!("written SLC 1 is refused: {e}"));
                    assert!(
                        same_sections(&input.sections, &back.sections),
                        "SLC 1 round trip changed the sections"
                    );
                }
            }
        }
    }
});
