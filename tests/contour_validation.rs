//! Validation of contours and levels: one test per defect (kind and location), the consented
//! removal of repeated points, and a brute-force oracle for the grid-filtered edge search.

use delone::contour::{
    Contour, ContourDefect, ContourStack, CrossSections, Level, PlanarContour, Planarity, Plane,
    Repair, Section, SourceRef, ValidationOptions,
};
use delone::predicates::{Point2, Point3, SegmentIntersection, segment_intersection};
use proptest::prelude::*;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn contour(index: usize, pts: &[(f64, f64)]) -> Contour {
    Contour {
        points: pts.iter().map(|&(x, y)| p(x, y)).collect(),
        source: SourceRef {
            file: None,
            line: Some(10 * index + 1),
            contour_index: index,
        },
    }
}

fn stack(levels: Vec<(f64, Vec<Contour>)>) -> ContourStack {
    ContourStack {
        levels: levels
            .into_iter()
            .map(|(z, contours)| Level { z, contours })
            .collect(),
    }
}

fn square(index: usize, x0: f64, y0: f64, s: f64) -> Contour {
    contour(
        index,
        &[(x0, y0), (x0 + s, y0), (x0 + s, y0 + s), (x0, y0 + s)],
    )
}

/// Validates a one-level stack and returns the defect with its level and contour index.
fn defect_of(contours: Vec<Contour>) -> (usize, Option<usize>, ContourDefect) {
    let mut s = stack(vec![(0.0, contours)]);
    let e = s
        .validate(&ValidationOptions::default())
        .expect_err("must be refused");
    (e.level, e.contour.map(|_| e.source.contour_index), e.defect)
}

#[test]
fn valid_square_passes() {
    let mut s = stack(vec![(0.0, vec![square(0, 0.0, 0.0, 1.0)])]);
    assert_eq!(s.validate(&ValidationOptions::default()), Ok(vec![]));
}

#[test]
fn too_few_distinct_vertices() {
    let (_, c, d) = defect_of(vec![
        square(0, 5.0, 5.0, 1.0),
        contour(1, &[(0.0, 0.0), (1.0, 0.0)]),
    ]);
    assert_eq!(c, Some(1));
    assert_eq!(d, ContourDefect::TooFewVertices { distinct: 2 });
    // Three vertices but only two distinct (not consecutive repeats).
    let (_, c, d) = defect_of(vec![contour(0, &[(0.0, 0.0), (1.0, 0.0), (0.0, 0.0)])]);
    assert_eq!(c, Some(0));
    // vertex 2 repeats vertex 0 cyclically: reported as a repeat first.
    assert_eq!(d, ContourDefect::RepeatedPoint { vertex: 2 });
    let (_, _, d) = defect_of(vec![contour(
        0,
        &[(0.0, 0.0), (1.0, 0.0), (0.0, 0.0), (1.0, 0.0)],
    )]);
    assert_eq!(d, ContourDefect::TooFewVertices { distinct: 2 });
}

#[test]
fn non_finite_coordinate() {
    let (_, c, d) = defect_of(vec![contour(0, &[(0.0, 0.0), (1.0, f64::NAN), (0.0, 1.0)])]);
    assert_eq!(c, Some(0));
    assert!(matches!(d, ContourDefect::NonFinite { vertex: 1, value } if value.is_nan()));
    let (_, _, d) = defect_of(vec![contour(
        0,
        &[(0.0, 0.0), (1.0, 0.0), (f64::INFINITY, 1.0)],
    )]);
    assert_eq!(
        d,
        ContourDefect::NonFinite {
            vertex: 2,
            value: f64::INFINITY
        }
    );
}

#[test]
fn out_of_range_coordinate() {
    let (_, _, d) = defect_of(vec![contour(0, &[(0.0, 0.0), (1e200, 0.0), (0.0, 1.0)])]);
    assert_eq!(
        d,
        ContourDefect::OutOfRange {
            vertex: 1,
            value: 1e200
        }
    );
    let (_, _, d) = defect_of(vec![contour(0, &[(0.0, 0.0), (1.0, 0.0), (0.0, 1e-300)])]);
    assert_eq!(
        d,
        ContourDefect::OutOfRange {
            vertex: 2,
            value: 1e-300
        }
    );
}

#[test]
fn repeated_points_refused_then_removed_with_consent() {
    let pts = [
        (0.0, 0.0),
        (1.0, 0.0),
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (0.0, 0.0),
    ];
    let (_, c, d) = defect_of(vec![contour(3, &pts)]);
    assert_eq!(c, Some(3));
    assert_eq!(d, ContourDefect::RepeatedPoint { vertex: 2 });

    let mut s = stack(vec![(0.0, vec![contour(3, &pts)])]);
    let repairs = s
        .validate(&ValidationOptions {
            fix_repeated: true,
            ..Default::default()
        })
        .unwrap();
    // The last point, the first written again, is an explicit closure (removed with or
    // without consent, and reported as such); vertex 2 is a repeated point.
    let removed: Vec<(usize, bool)> = repairs
        .iter()
        .map(|r| match r {
            Repair::RemovedRepeated { vertex, .. } => (*vertex, false),
            Repair::RemovedClosingPoint { vertex, .. } => (*vertex, true),
            other => panic!("unexpected {other:?}"),
        })
        .collect();
    assert_eq!(removed, vec![(5, true), (2, false)]);
    assert_eq!(s.levels[0].contours[0].points.len(), 4);
}

#[test]
fn zero_area() {
    let (_, c, d) = defect_of(vec![contour(0, &[(0.0, 0.0), (1.0, 1.0), (3.0, 3.0)])]);
    assert_eq!((c, d), (Some(0), ContourDefect::ZeroArea));
}

#[test]
fn self_intersection_crossing_and_touching() {
    // Bow tie: edges 0 (0,0)-(1,1) and 2 (1,0)-(0,1) cross.
    let (_, c, d) = defect_of(vec![contour(
        0,
        &[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)],
    )]);
    assert_eq!(c, Some(0));
    assert_eq!(
        d,
        ContourDefect::SelfIntersection {
            edge: 0,
            other_edge: 2,
            proper: true
        }
    );
    // A vertex touching a non-adjacent edge: vertex 3 (1,0) lies on edge 0 (0,0)-(2,0).
    let (_, _, d) = defect_of(vec![contour(
        0,
        &[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (1.0, 0.0), (0.0, 2.0)],
    )]);
    assert!(matches!(
        d,
        ContourDefect::SelfIntersection { proper: false, .. }
    ));
    // A spike folding back over the previous edge.
    let (_, _, d) = defect_of(vec![contour(
        0,
        &[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)],
    )]);
    assert_eq!(
        d,
        ContourDefect::SelfIntersection {
            edge: 0,
            other_edge: 1,
            proper: false
        }
    );
}

#[test]
fn contours_of_one_level_crossing_or_touching() {
    let (_, c, d) = defect_of(vec![square(4, 0.0, 0.0, 2.0), square(7, 1.0, 1.0, 2.0)]);
    assert_eq!(c, Some(4));
    assert!(matches!(
        d,
        ContourDefect::ContoursMeet {
            other_contour: 7,
            proper: true,
            ..
        }
    ));
    // Sharing a vertex only.
    let (_, _, d) = defect_of(vec![square(0, 0.0, 0.0, 1.0), square(1, 1.0, 1.0, 1.0)]);
    assert!(matches!(
        d,
        ContourDefect::ContoursMeet {
            other_contour: 1,
            proper: false,
            ..
        }
    ));
    // A nested contour touching its parent from inside.
    let (_, _, d) = defect_of(vec![
        square(0, 0.0, 0.0, 4.0),
        contour(1, &[(0.0, 2.0), (2.0, 1.0), (2.0, 3.0)]),
    ]);
    assert!(matches!(
        d,
        ContourDefect::ContoursMeet { proper: false, .. }
    ));
}

#[test]
fn empty_level_and_level_order() {
    // A level without contours is a plane the object does not meet (session 10; it was
    // refused as `EmptyLevel`): valid in a stack, and kept.
    let mut s = stack(vec![(0.0, vec![square(0, 0.0, 0.0, 1.0)]), (1.0, vec![])]);
    assert_eq!(s.validate(&ValidationOptions::default()), Ok(vec![]));
    assert!(s.levels[1].contours.is_empty());
    let mut s = stack(vec![
        (1.0, vec![square(0, 0.0, 0.0, 1.0)]),
        (1.0, vec![square(1, 0.0, 0.0, 1.0)]),
    ]);
    let e = s.validate(&ValidationOptions::default()).unwrap_err();
    assert_eq!(
        (e.level, e.defect),
        (
            1,
            ContourDefect::LevelOrder {
                previous: 1.0,
                z: 1.0
            }
        )
    );
}

fn planar(index: usize, plane: Plane, pts: &[(f64, f64, f64)]) -> PlanarContour {
    PlanarContour {
        plane,
        points: pts.iter().map(|&(x, y, z)| Point3::new(x, y, z)).collect(),
        source: SourceRef {
            file: None,
            line: None,
            contour_index: index,
        },
    }
}

fn sections(plane: Plane, contours: Vec<PlanarContour>) -> CrossSections {
    CrossSections {
        sections: vec![Section { plane, contours }],
    }
}

#[test]
fn non_planar_contour_on_oblique_plane() {
    let plane = Plane {
        origin: Point3::new(1.0, 1.0, 1.0),
        normal: Point3::new(1.0, 1.0, 1.0),
    };
    // x + y + z = 3, exactly; vertex 3 is off by 0.25 in z.
    let good = [(3.0, 0.0, 0.0), (0.0, 3.0, 0.0), (0.0, 0.0, 3.0)];
    let bad = [
        (3.0, 0.0, 0.0),
        (0.0, 3.0, 0.0),
        (0.0, 0.0, 3.0),
        (2.0, 0.0, 1.25),
    ];
    let strict = ValidationOptions {
        planarity: Planarity::Exact,
        ..Default::default()
    };
    let mut cs = sections(plane, vec![planar(0, plane, &good)]);
    assert_eq!(cs.validate(&strict), Ok(vec![]));
    let mut cs = sections(plane, vec![planar(5, plane, &bad)]);
    let e = cs.validate(&strict).unwrap_err();
    assert_eq!(e.source.contour_index, 5);
    assert_eq!(e.defect, ContourDefect::NonPlanar { vertex: 3 });
    // The default reports instead of refusing.
    let mut cs = sections(plane, vec![planar(5, plane, &bad)]);
    let r = cs.validate(&ValidationOptions::default()).unwrap();
    assert!(matches!(
        r.as_slice(),
        [Repair::NotExactlyPlanar { vertices: 1, max_distance, .. }] if *max_distance > 0.1
    ));
}

#[test]
fn contour_off_its_level_plane() {
    // Axis-aligned plane z = 1: checked exactly whatever the planarity option.
    let plane = Plane {
        origin: Point3::new(0.0, 0.0, 1.0),
        normal: Point3::new(0.0, 0.0, 1.0),
    };
    let c0 = planar(
        0,
        plane,
        &[(0.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.0, 1.0, 1.0)],
    );
    let c1 = planar(
        1,
        plane,
        &[(5.0, 0.0, 1.0), (6.0, 0.0, 1.0), (5.0, 1.0, 1.0 + 1e-12)],
    );
    let mut cs = sections(plane, vec![c0.clone(), c1]);
    let e = cs.validate(&ValidationOptions::default()).unwrap_err();
    assert_eq!(e.contour, Some(1));
    assert_eq!(e.defect, ContourDefect::OffPlane { vertex: 2 });
    // Oblique plane x + y + z = 3: the second contour planar by itself but on a parallel plane.
    let ob = Plane {
        origin: Point3::new(1.0, 1.0, 1.0),
        normal: Point3::new(1.0, 1.0, 1.0),
    };
    let strict = ValidationOptions {
        planarity: Planarity::Exact,
        ..Default::default()
    };
    let a = planar(0, ob, &[(3.0, 0.0, 0.0), (0.0, 3.0, 0.0), (0.0, 0.0, 3.0)]);
    let b = planar(1, ob, &[(9.0, 0.0, 0.0), (0.0, 9.0, 0.0), (0.0, 0.0, 9.0)]);
    let mut cs = sections(ob, vec![a, b.clone()]);
    let e = cs.validate(&strict).unwrap_err();
    assert_eq!(e.contour, Some(1));
    assert_eq!(e.defect, ContourDefect::OffPlane { vertex: 0 });
    // A contour alone on its section, planar, but on x + y + z = 9 and not on the declared
    // plane: refused under `Exact`, reported with its distance (6 / √3) by default.
    let mut cs = sections(ob, vec![b.clone()]);
    let e = cs.validate(&strict).unwrap_err();
    assert_eq!(e.defect, ContourDefect::OffPlane { vertex: 0 });
    let mut cs = sections(ob, vec![b]);
    let r = cs.validate(&ValidationOptions::default()).unwrap();
    assert!(
        matches!(
            r.as_slice(),
            [Repair::NotExactlyPlanar { vertices: 3, max_distance, .. }]
                if (max_distance - 6.0 / 3f64.sqrt()).abs() < 1e-9
        ),
        "{r:?}"
    );
}

#[test]
fn degenerate_plane() {
    let plane = Plane {
        origin: Point3::new(0.0, 0.0, 0.0),
        normal: Point3::new(0.0, 0.0, 0.0),
    };
    let mut cs = sections(
        plane,
        vec![planar(
            0,
            plane,
            &[(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)],
        )],
    );
    let e = cs.validate(&ValidationOptions::default()).unwrap_err();
    assert_eq!(e.defect, ContourDefect::DegeneratePlane);
}

#[test]
fn sections_crossing_in_their_plane() {
    let plane = Plane {
        origin: Point3::new(2.0, 0.0, 0.0),
        normal: Point3::new(1.0, 0.0, 0.0),
    };
    let a = planar(
        0,
        plane,
        &[
            (2.0, 0.0, 0.0),
            (2.0, 2.0, 0.0),
            (2.0, 2.0, 2.0),
            (2.0, 0.0, 2.0),
        ],
    );
    let b = planar(
        1,
        plane,
        &[
            (2.0, 1.0, 1.0),
            (2.0, 3.0, 1.0),
            (2.0, 3.0, 3.0),
            (2.0, 1.0, 3.0),
        ],
    );
    let mut cs = sections(plane, vec![a, b]);
    let e = cs.validate(&ValidationOptions::default()).unwrap_err();
    assert!(matches!(
        e.defect,
        ContourDefect::ContoursMeet {
            other_contour: 1,
            proper: true,
            ..
        }
    ));
}

#[test]
fn large_contour_validates() {
    // A 200,000-vertex wavy circle: simple, validated without a quadratic search (pairwise it
    // would take minutes at opt-level 1).
    let n = 200_000;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / n as f64;
            let r = 100.0 + (50.0 * t).sin();
            (r * t.cos(), r * t.sin())
        })
        .collect();
    let mut s = stack(vec![(0.0, vec![contour(0, &pts)])]);
    assert_eq!(s.validate(&ValidationOptions::default()), Ok(vec![]));
    // One vertex pushed across the polygon makes it self-intersecting.
    let mut bad = pts.clone();
    bad[1000] = (-150.0, 0.5);
    let mut s = stack(vec![(0.0, vec![contour(0, &bad)])]);
    let e = s.validate(&ValidationOptions::default()).unwrap_err();
    assert!(matches!(e.defect, ContourDefect::SelfIntersection { .. }));
}

/// Brute-force oracle: any two non-consecutive edges meeting, or consecutive ones folding.
fn brute_force_meets(polys: &[Vec<Point2>]) -> bool {
    let mut edges = Vec::new();
    for (c, pts) in polys.iter().enumerate() {
        let n = pts.len();
        for e in 0..n {
            edges.push((c, e, n, pts[e], pts[(e + 1) % n]));
        }
    }
    for i in 0..edges.len() {
        for j in i + 1..edges.len() {
            let (ci, ei, n, a, b) = edges[i];
            let (cj, ej, _, c, d) = edges[j];
            let hit = segment_intersection(a, b, c, d);
            if ci == cj && ((ei + 1) % n == ej || (ej + 1) % n == ei) {
                // consecutive: they share one vertex; a fold-back is an overlap.
                let (shared, far1, far2) = if (ei + 1) % n == ej {
                    (b, a, d)
                } else {
                    (a, b, c)
                };
                let _ = shared;
                if delone::predicates::on_segment(c, d, far1)
                    || delone::predicates::on_segment(a, b, far2)
                {
                    return true;
                }
                continue;
            }
            if hit != SegmentIntersection::Disjoint {
                return true;
            }
        }
    }
    false
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn grid_search_agrees_with_brute_force(
        polys in prop::collection::vec(
            prop::collection::vec((0i32..12, 0i32..12), 3..9), 1..4)
    ) {
        let polys: Vec<Vec<Point2>> = polys
            .into_iter()
            .map(|v| v.into_iter().map(|(x, y)| p(x as f64 * 0.5, y as f64)).collect())
            .collect();
        let contours: Vec<Contour> = polys
            .iter()
            .enumerate()
            .map(|(i, v)| Contour { points: v.clone(), source: SourceRef { contour_index: i, ..Default::default() } })
            .collect();
        let mut s = stack(vec![(0.0, contours)]);
        let r = s.validate(&ValidationOptions::default());
        // The brute force sees the polygons as the validation does: an explicit closing point
        // (the first point again at the end) is removed before any check.
        let polys: Vec<Vec<Point2>> = polys
            .into_iter()
            .map(|mut v| {
                delone::contour::drop_closing_point(&mut v);
                v
            })
            .collect();
        match r {
            Ok(_) => prop_assert!(!brute_force_meets(&polys)),
            Err(e) => match e.defect {
                ContourDefect::SelfIntersection { .. } | ContourDefect::ContoursMeet { .. } => {
                    prop_assert!(brute_force_meets(&polys))
                }
                // earlier single-contour defects: no claim about intersections
                _ => {}
            },
        }
    }
}

/// Validates one contour on one level with `fix_repeated`; returns the validated points and
/// the removals as (vertex, is a spike tip).
fn fixed(pts: &[(f64, f64)]) -> (Vec<Point2>, Vec<(usize, bool)>) {
    let mut s = stack(vec![(0.0, vec![contour(0, pts)])]);
    let repairs = s
        .validate(&ValidationOptions {
            fix_repeated: true,
            ..Default::default()
        })
        .unwrap();
    let removed = repairs
        .iter()
        .map(|r| match r {
            Repair::RemovedRepeated { vertex, .. } => (*vertex, false),
            Repair::RemovedSpike { vertex, .. } => (*vertex, true),
            other => panic!("unexpected {other:?}"),
        })
        .collect();
    (s.levels[0].contours[0].points.clone(), removed)
}

/// A zero-width spike (the contour runs out to a tip and back over the same segment) is refused
/// by default as a fold, and with `fix_repeated` its tip goes (reported as such) and so does
/// the repeat the removal leaves; nested spikes go too, and so does a fold back over part of
/// the previous edge. What is left bounds the same region.
#[test]
fn spikes_are_refused_or_removed_with_consent() {
    // Square with a spike (2,1) → (3,1) → (2,1) on its right side.
    let spiked = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (3.0, 1.0),
        (2.0, 1.0),
        (2.0, 2.0),
        (0.0, 2.0),
    ];
    let (_, _, d) = defect_of(vec![contour(0, &spiked)]);
    assert_eq!(
        d,
        ContourDefect::SelfIntersection {
            edge: 2,
            other_edge: 3,
            proper: false
        }
    );
    assert!(d.to_string().contains("fix-repeated option removes"), "{d}");
    let (pts, removed) = fixed(&spiked);
    let want = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (2.0, 2.0), (0.0, 2.0)];
    assert_eq!(pts, want.map(|(x, y)| p(x, y)));
    assert_eq!(removed, vec![(3, true), (4, false)]);

    // A spike of two segments out and back: (4,1) → (6,1) → (7,1) → (6,1) → (4,1).
    let nested = [
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 1.0),
        (6.0, 1.0),
        (7.0, 1.0),
        (6.0, 1.0),
        (4.0, 1.0),
        (4.0, 2.0),
        (0.0, 2.0),
    ];
    let (pts, removed) = fixed(&nested);
    let want = [(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (4.0, 2.0), (0.0, 2.0)];
    assert_eq!(pts, want.map(|(x, y)| p(x, y)));
    assert_eq!(removed.len(), 4);
    assert_eq!(removed.iter().filter(|r| r.1).count(), 2, "{removed:?}");

    // Folding back over part of the previous edge: (0,0) → (2,0) → (1,0) → (1,1).
    let (pts, removed) = fixed(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
    assert_eq!(pts, [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)]);
    assert_eq!(removed, vec![(1, true)]);

    // A contour that is all spike is still refused (nothing of it bounds an area).
    let mut s = stack(vec![(
        0.0,
        vec![contour(
            0,
            &[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 0.0)],
        )],
    )]);
    assert!(
        s.validate(&ValidationOptions {
            fix_repeated: true,
            ..Default::default()
        })
        .is_err()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// Spikes spliced into a star-shaped polygon (after a vertex `a`: out to tips and back
    /// over the same points to `a`) are removed exactly with `fix_repeated`: the validated
    /// contour is the polygon itself, and one spike tip is reported per spike.
    #[test]
    fn spliced_spikes_are_removed_exactly(
        radii in prop::collection::vec(1u32..8, 5..12),
        spikes in prop::collection::vec((0usize..12, prop::collection::vec((-20i32..20, -20i32..20), 1..4)), 1..4),
    ) {
        let n = radii.len();
        let poly: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = radii[i] as f64;
                (r * t.cos(), r * t.sin())
            })
            .collect();
        let mut spiked = Vec::new();
        let mut tips = 0;
        for (i, &a) in poly.iter().enumerate() {
            spiked.push(a);
            for (at, path) in &spikes {
                if at % n != i {
                    continue;
                }
                // Out along `path`, back along it reversed, to `a`; a path point equal to its
                // predecessor would be a plain repeat, not a spike.
                let mut out: Vec<(f64, f64)> = Vec::new();
                for &(x, y) in path {
                    let q = (x as f64 * 0.5, y as f64 * 0.5);
                    if Some(&q) != out.last().or(Some(&a)) {
                        out.push(q);
                    }
                }
                if out.is_empty() {
                    continue;
                }
                tips += 1;
                spiked.extend(&out);
                spiked.extend(out.iter().rev().skip(1));
                spiked.push(a);
            }
        }
        let (pts, removed) = fixed(&spiked);
        prop_assert_eq!(pts, poly.iter().map(|&(x, y)| p(x, y)).collect::<Vec<_>>());
        prop_assert_eq!(removed.len(), spiked.len() - n);
        // Each spike has at least one tip; collinear paths fold at several points.
        prop_assert!(removed.iter().filter(|r| r.1).count() >= tips);
    }
}

/// `close_levels`: a spacing under 1/1000 of the median is named (level below, both z, the
/// gap, the median); uneven but ordinary spacings are not, and neither is a stack of fewer
/// than three levels (no spacing to compare with).
#[test]
fn close_levels_names_a_spacing_far_below_the_median() {
    use delone::contour::{Repair, close_levels};
    let got = close_levels(&[0.0, 2.0, 2.0 + 1e-9, 4.0, 6.0]);
    match got.as_slice() {
        [
            Repair::CloseLevels {
                level: 1,
                z,
                next_z,
                gap,
                median_spacing,
            },
        ] => {
            assert_eq!((*z, *next_z), (2.0, 2.0 + 1e-9));
            assert_eq!(*gap, (2.0 + 1e-9) - 2.0);
            assert_eq!(*median_spacing, 2.0);
        }
        other => panic!("{other:?}"),
    }
    // Uneven spacings 1, 0.5, 2.5, 0.01, 0.99: the median is 0.99 and 0.01 is above 1/1000 of it.
    assert_eq!(close_levels(&[0.0, 1.0, 1.5, 4.0, 4.01, 5.0]), vec![]);
    assert_eq!(close_levels(&[0.0, 1e-12]), vec![]);
    assert_eq!(close_levels(&[]), vec![]);
}

/// A 10 × 10 square with a 4 × 4 square hole drawn as one keyhole polygon (DICOM RT allows
/// it): the outer wall counter-clockwise from (10, 5), in along the cut to (7, 5), the hole
/// clockwise, and back out along the same cut. `via` puts extra points on the cut.
fn keyhole(via: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut k = vec![
        (10.0, 5.0),
        (10.0, 10.0),
        (0.0, 10.0),
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 5.0),
    ];
    k.extend(via);
    k.extend([
        (7.0, 5.0),
        (7.0, 3.0),
        (3.0, 3.0),
        (3.0, 7.0),
        (7.0, 7.0),
        (7.0, 5.0),
    ]);
    k.extend(via.iter().rev());
    k
}

const KEYHOLE_OUTER: [(f64, f64); 5] = [
    (10.0, 5.0),
    (10.0, 10.0),
    (0.0, 10.0),
    (0.0, 0.0),
    (10.0, 0.0),
];
const KEYHOLE_HOLE: [(f64, f64); 5] = [(7.0, 5.0), (7.0, 3.0), (3.0, 3.0), (3.0, 7.0), (7.0, 7.0)];

/// Keyhole contours: refused as such (the cut's two edges named, as read) without consent;
/// with the fix-repeated option split into the outer wall and the hole, reported, the hole
/// nested in the wall — also when the cut has a vertex of its own, and on a section plane.
#[test]
fn keyhole_contours_are_refused_or_split_with_consent() {
    let (_, _, d) = defect_of(vec![contour(0, &keyhole(&[]))]);
    assert_eq!(
        d,
        ContourDefect::KeyholeCut {
            edge: 5,
            other_edge: 11
        }
    );
    assert!(d.to_string().contains("fix-repeated option splits"), "{d}");
    let (_, _, d) = defect_of(vec![contour(0, &keyhole(&[(8.5, 5.0)]))]);
    assert_eq!(
        d,
        ContourDefect::KeyholeCut {
            edge: 5,
            other_edge: 13
        }
    );

    let fix = ValidationOptions {
        fix_repeated: true,
        ..Default::default()
    };
    for via in [&[][..], &[(8.5, 5.0)][..], &[(9.0, 5.0), (8.0, 5.0)][..]] {
        let mut s = stack(vec![(
            0.0,
            vec![square(3, 20.0, 0.0, 1.0), contour(4, &keyhole(via))],
        )]);
        let (forests, repairs) = s.prepare(&fix).unwrap_or_else(|e| panic!("{e}"));
        match repairs.as_slice() {
            [
                Repair::SplitKeyhole {
                    level: 0,
                    contour: 1,
                    loops: 2,
                    cuts,
                    source,
                },
            ] => {
                assert_eq!(*cuts, via.len() + 1);
                assert_eq!(source.contour_index, 4);
            }
            r => panic!("{r:?}"),
        }
        let got: Vec<Vec<Point2>> = s.levels[0]
            .contours
            .iter()
            .map(|c| c.points.clone())
            .collect();
        let pts = |v: &[(f64, f64)]| v.iter().map(|&(x, y)| p(x, y)).collect::<Vec<_>>();
        assert_eq!(got.len(), 3, "{got:?}");
        assert_eq!(got[1], pts(&KEYHOLE_OUTER), "via {via:?}");
        assert_eq!(got[2], pts(&KEYHOLE_HOLE), "via {via:?}");
        // The hole lies in the wall: nesting depth 1.
        assert_eq!(forests[0].depth(delone::contour::ContourId(2)), 1);
    }

    // The same polygon on the plane z = 1 of a cross-section.
    let plane = Plane {
        origin: Point3::new(0.0, 0.0, 1.0),
        normal: Point3::new(0.0, 0.0, 1.0),
    };
    let k3: Vec<(f64, f64, f64)> = keyhole(&[]).iter().map(|&(x, y)| (x, y, 1.0)).collect();
    let mut cs = sections(plane, vec![planar(0, plane, &k3)]);
    let e = cs
        .validate(&ValidationOptions::default())
        .expect_err("a keyhole");
    assert_eq!(
        e.defect,
        ContourDefect::KeyholeCut {
            edge: 5,
            other_edge: 11
        }
    );
    let repairs = cs.validate(&fix).unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(
        repairs.as_slice(),
        [Repair::SplitKeyhole {
            cuts: 1,
            loops: 2,
            ..
        }]
    ));
    assert_eq!(cs.sections[0].contours.len(), 2);
}

/// A section contour written explicitly closed (its first point again at the end) loses that
/// point without consent, reported on its last vertex; written closed twice, the second copy
/// is still a repeated point.
#[test]
fn sections_explicit_closing_point_is_removed_and_reported() {
    let plane = Plane {
        origin: Point3::new(2.0, 0.0, 0.0),
        normal: Point3::new(1.0, 0.0, 0.0),
    };
    let ring = [
        (2.0, 0.0, 0.0),
        (2.0, 2.0, 0.0),
        (2.0, 2.0, 2.0),
        (2.0, 0.0, 0.0),
    ];
    let mut cs = sections(plane, vec![planar(7, plane, &ring)]);
    let r = cs.validate(&ValidationOptions::default()).unwrap();
    assert!(
        matches!(
            r.as_slice(),
            [Repair::RemovedClosingPoint { level: 0, contour: 0, vertex: 3, source }]
                if source.contour_index == 7
        ),
        "{r:?}"
    );
    assert_eq!(cs.sections[0].contours[0].points.len(), 3);
    let twice = [
        (2.0, 0.0, 0.0),
        (2.0, 2.0, 0.0),
        (2.0, 2.0, 2.0),
        (2.0, 0.0, 0.0),
        (2.0, 0.0, 0.0),
    ];
    let mut cs = sections(plane, vec![planar(7, plane, &twice)]);
    let e = cs.validate(&ValidationOptions::default()).unwrap_err();
    assert_eq!(e.defect, ContourDefect::RepeatedPoint { vertex: 3 });
}
