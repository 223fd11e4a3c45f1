//! Hostile-input catalogue (issue 8), the pipeline: stacks handed to validation, the PSM
//! (`psm::reconstruct`) and the ISM (`ism::reconstruct`) directly, without a file. Each case
//! asserts the error kind and the level / contour it points at.

use delone::contour::{
    Contour, ContourDefect, ContourStack, CrossSections, Level, PlanarContour, Plane, Section,
    SourceRef, ValidationOptions,
};
use delone::ism::{IsmError, IsmOptions};
use delone::predicates::{Point2, Point3};
use delone::psm::PsmError;

fn contour(pts: &[(f64, f64)], index: usize) -> Contour {
    Contour {
        points: pts.iter().map(|&(x, y)| Point2::new(x, y)).collect(),
        source: SourceRef {
            file: None,
            line: None,
            contour_index: index,
        },
    }
}

const SQUARE: [(f64, f64); 4] = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)];

fn stack(zs: &[f64]) -> ContourStack {
    ContourStack {
        levels: zs
            .iter()
            .enumerate()
            .map(|(i, &z)| Level {
                z,
                contours: vec![contour(&SQUARE, i)],
            })
            .collect(),
    }
}

fn validate(mut st: ContourStack) -> Result<ContourStack, delone::contour::ContourError> {
    st.prepare(&ValidationOptions::default()).map(|_| st)
}

#[test]
fn levels_with_equal_z() {
    let e = validate(stack(&[0.0, 1.0, 1.0])).unwrap_err();
    assert_eq!(
        e.defect,
        ContourDefect::LevelOrder {
            previous: 1.0,
            z: 1.0
        }
    );
    assert_eq!((e.level, e.source.contour_index), (2, 2));
}

#[test]
fn levels_out_of_order() {
    let e = validate(stack(&[0.0, 5.0, 1.0])).unwrap_err();
    assert_eq!(
        e.defect,
        ContourDefect::LevelOrder {
            previous: 5.0,
            z: 1.0
        }
    );
    assert_eq!(e.level, 2);
}

#[test]
fn level_at_infinity() {
    let e = validate(stack(&[0.0, f64::INFINITY])).unwrap_err();
    assert!(matches!(e.defect, ContourDefect::NonFinite { .. }), "{e}");
    assert_eq!(e.level, 1);
}

#[test]
fn empty_level_in_the_middle() {
    // A level without contours is valid (a plane the object does not meet); the PSM then has
    // two levels with contours that are each alone between it and the stack's ends, and
    // names the first.
    let mut st = stack(&[0.0, 1.0, 2.0]);
    st.levels[1].contours.clear();
    let st = validate(st).unwrap();
    match delone::psm::reconstruct(&st, None) {
        Err(delone::psm::PsmError::IsolatedLevel { index, z }) => assert_eq!((index, z), (0, 0.0)),
        other => panic!("{:?}", other.map(|r| r.stats)),
    }
}

#[test]
fn psm_single_level() {
    let st = validate(stack(&[0.0])).unwrap();
    let e = delone::psm::reconstruct(&st, None).unwrap_err();
    assert_eq!(e, PsmError::TooFewLevels(1));
}

#[test]
fn psm_no_level() {
    let e = delone::psm::reconstruct(&ContourStack::default(), None).unwrap_err();
    assert_eq!(e, PsmError::TooFewLevels(0));
}

#[test]
fn psm_unvalidated_levels_out_of_order() {
    // The PSM validates the stack itself (it may be called without a reader): the defect is
    // named with its level.
    let e = delone::psm::reconstruct(&stack(&[0.0, 2.0, 1.0]), None).unwrap_err();
    match e {
        PsmError::Contours(ce) => {
            assert_eq!(ce.level, 2);
            assert_eq!(
                ce.defect,
                delone::contour::ContourDefect::LevelOrder {
                    previous: 2.0,
                    z: 1.0
                }
            );
        }
        e => panic!("expected a level-order defect, got {e}"),
    }
}

#[test]
fn psm_unvalidated_nan_level() {
    let e = delone::psm::reconstruct(&stack(&[0.0, f64::NAN]), None).unwrap_err();
    assert!(
        matches!(
            &e,
            PsmError::Contours(ce) if ce.level == 1
                && matches!(ce.defect, delone::contour::ContourDefect::NonFinite { .. })
        ),
        "{e}"
    );
}

#[test]
fn psm_contour_touching_another_is_refused_before_the_psm() {
    // Two squares sharing an edge on level 1.
    let mut st = stack(&[0.0, 1.0]);
    st.levels[1].contours.push(contour(
        &[(4.0, 0.0), (8.0, 0.0), (8.0, 4.0), (4.0, 4.0)],
        2,
    ));
    let e = validate(st).unwrap_err();
    match e.defect {
        ContourDefect::ContoursMeet { proper, .. } => assert!(!proper),
        d => panic!("{d:?}"),
    }
    assert_eq!(e.level, 1);
}

fn sections_at(zs: &[f64]) -> CrossSections {
    let mut cs = stack(zs).to_sections();
    cs.prepare(&ValidationOptions::default()).unwrap();
    cs
}

#[test]
fn ism_no_contours() {
    let e =
        delone::ism::reconstruct(&CrossSections::default(), &IsmOptions::default()).unwrap_err();
    assert_eq!(e, IsmError::NoContours);
}

#[test]
fn ism_single_plane() {
    let e = delone::ism::reconstruct(&sections_at(&[0.0]), &IsmOptions::default()).unwrap_err();
    assert_eq!(e, IsmError::Coplanar);
}

#[test]
fn ism_zero_normal_section() {
    let plane = Plane {
        origin: Point3::new(0.0, 0.0, 0.0),
        normal: Point3::new(0.0, 0.0, 0.0),
    };
    let cs = CrossSections {
        sections: vec![Section {
            plane,
            contours: vec![PlanarContour {
                plane,
                points: SQUARE
                    .iter()
                    .map(|&(x, y)| Point3::new(x, y, 0.0))
                    .collect(),
                source: SourceRef::default(),
            }],
        }],
    };
    let mut v = cs.clone();
    let e = v.validate(&ValidationOptions::default()).unwrap_err();
    assert_eq!((e.defect, e.level), (ContourDefect::DegeneratePlane, 0));
    let e = delone::ism::reconstruct(&cs, &IsmOptions::default()).unwrap_err();
    assert_eq!(e, IsmError::BadPlane { section: 0 });
}

#[test]
fn ism_bad_cell_size() {
    let mut opts = IsmOptions::default();
    opts.polygonise.cell = Some(-1.0);
    let e = delone::ism::reconstruct(&sections_at(&[0.0, 1.0]), &opts).unwrap_err();
    assert!(matches!(e, IsmError::BadCell(_)), "{e}");
    opts.polygonise.cell = Some(1e-9);
    let e = delone::ism::reconstruct(&sections_at(&[0.0, 1.0]), &opts).unwrap_err();
    assert!(matches!(e, IsmError::BadCell(_)), "{e}");
}
