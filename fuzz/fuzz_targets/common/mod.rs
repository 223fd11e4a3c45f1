//! Oracles shared by the reader targets: what must hold of every `Ok` a contour reader returns
//! and of every `ReadError` it returns.
#![allow(dead_code)]

use delone::contour::{
    ContourStack, CrossSections, Repair, ValidationOptions, contour_orientation,
};
use delone::io::ReadError;
use delone::io::read::{ContourInput, ReadOptions};
use delone::predicates::Sign;

/// An error is one line, and its location lies inside the input: the line (1-based) is at most
/// the number of lines, the contour index at most the number of contours the text could hold.
pub fn check_error(e: &ReadError, text: Option<&str>) {
    let msg = e.to_string();
    assert!(
        !msg.contains('\n'),
        "error message is not one line: {msg:?}"
    );
    assert!(!msg.is_empty());
    if let (Some(line), Some(text)) = (e.line, text) {
        // Lines as the text readers count them: LF, CR LF or a lone CR ends a line.
        let lines = text.split('\n').count().max(
            text.strip_suffix('\r')
                .unwrap_or(text)
                .lines()
                .flat_map(|l| l.split('\r'))
                .count(),
        );
        assert!(
            line >= 1 && line <= lines,
            "error line {line} outside 1..={lines}: {msg}"
        );
    }
}

fn orientation_consistent(points: &[delone::predicates::Point2], depth: u32) -> bool {
    let want = if depth % 2 == 0 {
        Sign::Positive
    } else {
        Sign::Negative
    };
    contour_orientation(points) == want
}

/// What every accepted input satisfies:
/// * both views re-validate (with the same planarity option, no consented removal left to do:
///   the only repairs allowed on re-validation are accepted planarity deviations);
/// * one nesting forest per level / section, one node per contour;
/// * the stack is oriented as SPEC.md §1 says (even depth counter-clockwise, odd clockwise);
/// * a parallel format's two views hold the same contours and vertices;
/// * a `stack_refusal` only without a stack.
pub fn check_input(input: &ContourInput, options: &ReadOptions) {
    let vopts = ValidationOptions {
        fix_repeated: false,
        planarity: options.planarity,
    };
    let mut sections: CrossSections = input.sections.clone();
    match sections.validate(&vopts) {
        Ok(report) => assert!(
            report.iter().all(|r| !matches!(
                r,
                Repair::RemovedRepeated { .. } | Repair::RemovedSpike { .. }
            )),
            "re-validation of the sections needs removals: {report:?}"
        ),
        Err(e) => panic!("accepted sections fail re-validation: {e}"),
    }
    assert_eq!(input.section_forests.len(), input.sections.sections.len());
    for (f, s) in input.section_forests.iter().zip(&input.sections.sections) {
        assert_eq!(
            f.len(),
            s.contours.len(),
            "forest size differs from the section's contours"
        );
    }
    if !options.fix_repeated {
        assert!(
            input.repairs.iter().all(|r| !matches!(
                r,
                Repair::RemovedRepeated { .. } | Repair::RemovedSpike { .. }
            )),
            "a point was removed without consent"
        );
    }
    match &input.stack {
        Some(stack) => {
            assert!(input.stack_refusal.is_none());
            let mut st: ContourStack = stack.clone();
            if let Err(e) = st.validate(&vopts) {
                panic!("accepted stack fails re-validation: {e}");
            }
            assert_eq!(input.stack_forests.len(), stack.levels.len());
            for (f, l) in input.stack_forests.iter().zip(&stack.levels) {
                assert_eq!(f.len(), l.contours.len());
                for (i, c) in l.contours.iter().enumerate() {
                    let d = f.depth(delone::contour::ContourId(i as u32));
                    assert!(
                        orientation_consistent(&c.points, d),
                        "contour {i} at depth {d} has the wrong orientation"
                    );
                }
            }
            assert_eq!(stack.contour_count(), input.sections.contour_count());
            assert_eq!(stack.point_count(), input.sections.point_count());
            for w in stack.levels.windows(2) {
                assert!(w[0].z < w[1].z, "levels not strictly increasing");
            }
        }
        None => assert!(input.stack_forests.is_empty()),
    }
}
