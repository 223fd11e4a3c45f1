//! Oracle: arbitrary bytes read as a `.contour` file (`read_contours_from_bytes`) give `Ok` or a
//! typed `ReadError` (one line, inside the file), never a panic, and no allocation sized by an
//! unchecked count. On `Ok`: both views re-validate, forests and orientations agree
//! (`common::check_input`), the material read is one of those listed, and reading again with
//! each listed material chosen explicitly is also `Ok` or a typed error; choosing the default
//! material explicitly gives the same contours.
#![no_main]

#[path = "common/mod.rs"]
mod common;

use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = std::str::from_utf8(data).ok();
    let options = ReadOptions::default();
    match read_contours_from_bytes(data, Format::Contour, &options) {
        Err(e) => common::check_error(&e, text),
        Ok(input) => {
            common::check_input(&input, &options);
            let m = input.material.expect("a .contour input names its material");
            assert!(
                input.materials.contains(&m),
                "material {m} not among {:?}",
                input.materials
            );
            for &other in input.materials.iter().take(4) {
                let o = ReadOptions {
                    material: Some(other),
                    ..Default::default()
                };
                match read_contours_from_bytes(data, Format::Contour, &o) {
                    Err(e) => {
                        assert_ne!(
                            other, m,
                            "the default material {m} is refused explicitly: {e}"
                        );
                        common::check_error(&e, text)
                    }
                    Ok(again) => {
                        common::check_input(&again, &o);
                        if other == m {
                            assert_eq!(again.sections, input.sections);
                        }
                    }
                }
            }
        }
    }
});
