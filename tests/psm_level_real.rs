//! The per-level PSM steps on real contour stacks (the shared test data copied in
//! `tests/data`, provenance in its READMEs): for every level, conditions 0/1 and 2 and the
//! classification (which checks the orientation from the nesting forest against the parity of
//! the contours exactly); for every slab, the 2DSS (every contour in exactly one kept group),
//! the internal points both ways, and the common refinement of each inner level between its two
//! slabs.

use delone::contour::{ContourStack, NestingForest};
use delone::delone_tree::{DeloneTree, VertexId};
use delone::io::read::{ReadOptions, read_contours};
use delone::predicates::Point2;
use delone::psm::conditions::{
    DEFAULT_MAX_ROUNDS, check_conditions, satisfy_conditions, sync_refinements,
};
use delone::psm::similarity::{DEFAULT_THRESHOLD, LevelShape, forest_parents, mapping_groups};
use delone::psm::skeleton::{InternalPointPolicy, classify, slab_internal_points};
use std::path::Path;

type LevelTri = (DeloneTree, Vec<Vec<VertexId>>);

fn read(path: &str, roi: Option<&str>) -> (ContourStack, Vec<NestingForest>) {
    let opts = ReadOptions {
        roi: roi.map(String::from),
        ..Default::default()
    };
    let input = read_contours(Path::new(path), &opts).expect("readable");
    let stack = input.stack_or_err().expect("parallel stack").clone();
    (stack, input.stack_forests.clone())
}

fn run_stack(name: &str, stack: &ContourStack, forests: &[NestingForest]) {
    assert_eq!(stack.levels.len(), forests.len());
    // Per level: tree, conditions, classification.
    let mut levels: Vec<LevelTri> = Vec::new();
    for (li, level) in stack.levels.iter().enumerate() {
        let pts: Vec<Point2> = level
            .contours
            .iter()
            .flat_map(|c| c.points.clone())
            .collect();
        let (mut tree, ids) = DeloneTree::from_points(&pts).expect("admissible");
        let mut contours = Vec::new();
        let mut i = 0;
        for c in &level.contours {
            contours.push(ids[i..i + c.points.len()].to_vec());
            i += c.points.len();
        }
        satisfy_conditions(&mut tree, &mut contours, DEFAULT_MAX_ROUNDS)
            .unwrap_or_else(|e| panic!("{name} level {li}: {e}"));
        check_conditions(&tree, &contours).unwrap_or_else(|e| panic!("{name} level {li}: {e}"));
        classify(&tree, &contours).unwrap_or_else(|e| panic!("{name} level {li}: {e}"));
        levels.push((tree, contours));
    }
    // Per slab: 2DSS and internal points on the slab's own copies.
    let mut slabs: Vec<(LevelTri, LevelTri)> = Vec::new();
    let mut inserted = 0;
    for s in 0..levels.len().saturating_sub(1) {
        let lc: Vec<Vec<Point2>> = stack.levels[s]
            .contours
            .iter()
            .map(|c| c.points.clone())
            .collect();
        let uc: Vec<Vec<Point2>> = stack.levels[s + 1]
            .contours
            .iter()
            .map(|c| c.points.clone())
            .collect();
        let (lp, up) = (forest_parents(&forests[s]), forest_parents(&forests[s + 1]));
        let sim = mapping_groups(
            LevelShape {
                contours: &lc,
                parent: &lp,
            },
            LevelShape {
                contours: &uc,
                parent: &up,
            },
            DEFAULT_THRESHOLD,
        )
        .unwrap_or_else(|e| panic!("{name} slab {s}: {e}"));
        assert!(!sim.groups.is_empty());
        let (mut lo, mut up) = (levels[s].clone(), levels[s + 1].clone());
        let ip = slab_internal_points(
            &mut lo.0,
            &mut lo.1,
            &mut up.0,
            &mut up.1,
            DEFAULT_MAX_ROUNDS,
            InternalPointPolicy::NonEncroaching,
        )
        .unwrap_or_else(|e| panic!("{name} slab {s}: {e}"));
        // Non-encroaching internal points never refine the contours.
        assert_eq!(lo.1, levels[s].1, "{name} slab {s}");
        assert_eq!(up.1, levels[s + 1].1, "{name} slab {s}");
        inserted += ip.lower.inserted.len() + ip.upper.inserted.len();
        for (t, c) in [(&lo.0, &lo.1), (&up.0, &up.1)] {
            check_conditions(t, c).unwrap_or_else(|e| panic!("{name} slab {s}: {e}"));
        }
        slabs.push((lo, up));
    }
    assert!(inserted > 0, "{name}: internal points were found");
    // Inner levels: the copy of the slab below and of the slab above agree after the sync.
    for s in 1..slabs.len() {
        let (left, right) = slabs.split_at_mut(s);
        let below = &mut left[s - 1].1;
        let above = &mut right[0].0;
        sync_refinements(
            &mut below.0,
            &mut below.1,
            &mut above.0,
            &mut above.1,
            DEFAULT_MAX_ROUNDS,
        )
        .unwrap_or_else(|e| panic!("{name} level {s}: {e}"));
        for (k, (cb, ca)) in below.1.iter().zip(&above.1).enumerate() {
            let pb: Vec<Point2> = cb.iter().map(|v| below.0.point(*v)).collect();
            let pa: Vec<Point2> = ca.iter().map(|v| above.0.point(*v)).collect();
            let start = pa.iter().position(|q| *q == pb[0]).expect("common start");
            let rot: Vec<Point2> = pa[start..].iter().chain(&pa[..start]).copied().collect();
            assert_eq!(pb, rot, "{name} level {s} contour {k}: common refinement");
        }
        check_conditions(&below.0, &below.1).expect("conditions below");
        check_conditions(&above.0, &above.1).expect("conditions above");
    }
}

#[test]
fn pelvis_slc() {
    let (stack, forests) = read("tests/data/slc/pelvis1_2_3.slc", None);
    run_stack("pelvis", &stack, &forests);
}

#[test]
fn lung_rtstruct() {
    let (stack, forests) = read("tests/data/rtstruct/dicompyler_rtss.dcm", Some("Lt Lung"));
    run_stack("Lt Lung", &stack, &forests);
}
