//! Nesting forest, orientation normalisation, regions, point location and the
//! stack ↔ cross-section conversions.

use delone::contour::{
    Contour, ContourId, ContourStack, CrossSections, Level, Location, PlanarContour, Plane,
    Section, SourceRef, StackConversion, ValidationOptions, contour_orientation, point_in_contour,
};
use delone::predicates::{Point2, Point3, Sign};

fn sq(index: usize, x0: f64, y0: f64, s: f64, ccw: bool) -> Contour {
    let mut pts = vec![
        Point2::new(x0, y0),
        Point2::new(x0 + s, y0),
        Point2::new(x0 + s, y0 + s),
        Point2::new(x0, y0 + s),
    ];
    if !ccw {
        pts[1..].reverse();
    }
    Contour {
        points: pts,
        source: SourceRef {
            contour_index: index,
            ..Default::default()
        },
    }
}

/// Figure 3.1-like level: A (outer) ⊃ B (hole) ⊃ C (island) ⊃ D (hole); E separate outer,
/// F a second hole of A. Orientations deliberately wrong for some.
fn nested_level() -> Level {
    Level {
        z: 0.0,
        contours: vec![
            sq(0, 2.0, 2.0, 4.0, true),    // C: island inside B (depth 2)
            sq(1, 0.0, 0.0, 20.0, false),  // A: outer (depth 0), given cw
            sq(2, 1.0, 1.0, 8.0, true),    // B: hole of A (depth 1), given ccw
            sq(3, 3.0, 3.0, 1.0, true),    // D: hole in C (depth 3)
            sq(4, 30.0, 0.0, 5.0, true),   // E: separate outer (depth 0)
            sq(5, 12.0, 12.0, 3.0, false), // F: hole of A (depth 1)
        ],
    }
}

#[test]
fn forest_depths_parents_children() {
    let mut s = ContourStack {
        levels: vec![nested_level()],
    };
    s.validate(&ValidationOptions::default()).unwrap();
    let f = s.levels[0].forest();
    let d: Vec<u32> = (0..6).map(|i| f.depth(ContourId(i))).collect();
    assert_eq!(d, vec![2, 0, 1, 3, 0, 1]);
    assert_eq!(f.parent(ContourId(0)), Some(ContourId(2)));
    assert_eq!(f.parent(ContourId(1)), None);
    assert_eq!(f.parent(ContourId(3)), Some(ContourId(0)));
    assert_eq!(f.parent(ContourId(5)), Some(ContourId(1)));
    assert_eq!(f.children(ContourId(1)), &[ContourId(2), ContourId(5)]);
    assert_eq!(f.roots(), &[ContourId(1), ContourId(4)]);
    assert_eq!(f.max_depth(), 3);
    assert_eq!(f.hole_count(), 3);
    assert_eq!(f.outer_wall_count(), 3);
    let solid: Vec<(u32, Vec<u32>)> = f
        .solid_regions()
        .into_iter()
        .map(|r| (r.boundary.0, r.holes.iter().map(|h| h.0).collect()))
        .collect();
    assert_eq!(solid, vec![(0, vec![3]), (1, vec![2, 5]), (4, vec![])]);
    let non_solid: Vec<(u32, Vec<u32>)> = f
        .non_solid_regions()
        .into_iter()
        .map(|r| (r.boundary.0, r.holes.iter().map(|h| h.0).collect()))
        .collect();
    assert_eq!(non_solid, vec![(2, vec![0]), (3, vec![]), (5, vec![])]);
}

#[test]
fn orientation_follows_depth() {
    let mut s = ContourStack {
        levels: vec![nested_level()],
    };
    let (forests, _) = s.prepare(&ValidationOptions::default()).unwrap();
    let f = &forests[0];
    for (i, c) in s.levels[0].contours.iter().enumerate() {
        let want = if f.depth(ContourId(i as u32)) % 2 == 0 {
            Sign::Positive
        } else {
            Sign::Negative
        };
        assert_eq!(contour_orientation(&c.points), want, "contour {i}");
        // f64 area has the same sign on these small integer squares.
        assert_eq!(c.signed_area() > 0.0, want == Sign::Positive);
    }
    let reversed: Vec<bool> = f.nodes.iter().map(|n| n.reversed).collect();
    // C ccw at depth 2: kept; A cw at 0: reversed; B ccw at 1: reversed; D ccw at 3: reversed;
    // E ccw at 0: kept; F cw at 1: kept.
    assert_eq!(reversed, vec![false, true, true, true, false, false]);
    // Vertex 0 is kept first by the reversal.
    assert_eq!(s.levels[0].contours[1].points[0], Point2::new(0.0, 0.0));
}

#[test]
fn locate_and_material() {
    let mut s = ContourStack {
        levels: vec![nested_level()],
    };
    let (forests, _) = s.prepare(&ValidationOptions::default()).unwrap();
    let views: Vec<&[Point2]> = s.levels[0]
        .contours
        .iter()
        .map(|c| c.points.as_slice())
        .collect();
    let f = &forests[0];
    let q = Point2::new;
    assert_eq!(
        f.locate(&views, q(0.5, 0.5)),
        Some((ContourId(1), Location::Inside))
    );
    assert!(f.in_material(&views, q(0.5, 0.5)));
    assert!(!f.in_material(&views, q(1.5, 1.5))); // in hole B
    assert!(f.in_material(&views, q(2.5, 2.5))); // in island C
    assert!(!f.in_material(&views, q(3.5, 3.5))); // in hole D
    assert_eq!(
        f.locate(&views, q(3.0, 3.5)),
        Some((ContourId(3), Location::Boundary))
    );
    assert_eq!(f.locate(&views, q(25.0, 1.0)), None);
}

#[test]
fn point_in_contour_exact_near_edges() {
    // A thin triangle; points one ulp either side of its long edge.
    let a = Point2::new(0.0, 0.0);
    let b = Point2::new(1.0, 1.0);
    let c = Point2::new(1.0, 0.0);
    let tri = [a, b, c];
    let x: f64 = 0.5;
    assert_eq!(
        point_in_contour(&tri, Point2::new(x, x)),
        Location::Boundary
    );
    assert_eq!(
        point_in_contour(&tri, Point2::new(x, x.next_up())),
        Location::Outside
    );
    assert_eq!(
        point_in_contour(&tri, Point2::new(x, x.next_down())),
        Location::Inside
    );
    assert_eq!(point_in_contour(&tri, b), Location::Boundary);
    // A point level with a vertex (half-open rule).
    assert_eq!(
        point_in_contour(&tri, Point2::new(0.5, 0.0)),
        Location::Boundary
    );
    assert_eq!(
        point_in_contour(&tri, Point2::new(-0.5, 1.0)),
        Location::Outside
    );
}

#[test]
fn stack_to_sections_and_back_is_exact() {
    let mut s = ContourStack {
        levels: vec![
            Level {
                z: 0.1,
                contours: vec![sq(0, 0.1, 0.2, 0.3, true)],
            },
            Level {
                z: 0.7,
                contours: vec![sq(1, 0.3, 0.1, 0.7, true)],
            },
        ],
    };
    s.validate(&ValidationOptions::default()).unwrap();
    let cs = s.to_sections();
    assert_eq!(cs.sections.len(), 2);
    assert_eq!(cs.sections[1].contours[0].points[2].z, 0.7);
    let (back, conv) = cs.to_stack().unwrap();
    assert_eq!(conv, StackConversion::Exact);
    assert_eq!(back, s);
}

#[test]
fn oblique_parallel_sections_rotate_and_non_parallel_refuse() {
    // Two triangles on the planes x = 1 and x = 2: normal +x.
    let plane = |x: f64| Plane {
        origin: Point3::new(x, 0.0, 0.0),
        normal: Point3::new(1.0, 0.0, 0.0),
    };
    let tri = |x: f64, i: usize| PlanarContour {
        plane: plane(x),
        points: vec![
            Point3::new(x, 0.0, 0.0),
            Point3::new(x, 1.0, 0.0),
            Point3::new(x, 0.0, 1.0),
        ],
        source: SourceRef {
            contour_index: i,
            ..Default::default()
        },
    };
    let mut cs = CrossSections {
        sections: vec![
            Section {
                plane: plane(2.0),
                contours: vec![tri(2.0, 0)],
            },
            Section {
                plane: plane(0.1),
                contours: vec![tri(0.1, 1)],
            },
        ],
    };
    cs.prepare(&ValidationOptions::default()).unwrap();
    let (mut st, conv) = cs.to_stack().unwrap();
    assert!(matches!(conv, StackConversion::Rotated { .. }));
    // Sorted by the rotated z = x.
    assert_eq!(st.levels.len(), 2);
    // Planes x = const: the frame is a signed permutation, the levels' z exactly the planes'
    // (the mean of three 0.1 would be 0.10000000000000002).
    assert_eq!((st.levels[0].z, st.levels[1].z), (0.1, 2.0));
    assert!(matches!(conv, StackConversion::Rotated { max_offset, .. } if max_offset == 0.0));
    assert_eq!(st.levels[0].contours[0].source.contour_index, 1);
    let (forests, _) = st.prepare(&ValidationOptions::default()).unwrap();
    assert_eq!(forests[0].max_depth(), 0);
    // Seen from +x the triangle (y,z): (0,0),(1,0),(0,1) is ccw: kept ccw after rotation.
    assert_eq!(
        contour_orientation(&st.levels[0].contours[0].points),
        Sign::Positive
    );
    // Tilt one normal: no longer parallel.
    cs.sections[1].plane.normal = Point3::new(1.0, 1e-300_f64.max(1e-30), 0.0);
    assert!(!cs.all_parallel());
    assert!(cs.to_stack().is_none());
}

/// The forest from its definition, in O(m²): contour i's containers are the contours holding
/// its vertex 0 (exact point test), its depth their number, its parent the deepest of them.
fn brute_force_forest(contours: &[&[Point2]]) -> Vec<(u32, Option<usize>)> {
    let containers: Vec<Vec<usize>> = (0..contours.len())
        .map(|i| {
            (0..contours.len())
                .filter(|&j| {
                    j != i && point_in_contour(contours[j], contours[i][0]) != Location::Outside
                })
                .collect()
        })
        .collect();
    containers
        .iter()
        .map(|c| {
            let parent = c.iter().copied().max_by_key(|&j| containers[j].len());
            (c.len() as u32, parent)
        })
        .collect()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// The sweep of `NestingForest::build` against the definition, on a grid of cells each
    /// holding a chain of nested squares (0 to 4), sometimes all inside one big square: boxes
    /// of a column share their x-range, so many enter and leave between queries and out of
    /// order (the bookkeeping of the active set). Equal coordinates at a box's end cannot
    /// decide anything on a valid level (a vertex there is on the contour or outside it);
    /// the sweep's own unit tests check those ends, -0.0 and NaN.
    #[test]
    fn sweep_forest_agrees_with_the_definition(
        chains in proptest::collection::vec(0usize..5, 1..40),
        cols in 1usize..7,
        enclose in proptest::bool::ANY,
    ) {
        let mut contours: Vec<Vec<Point2>> = Vec::new();
        for (cell, &k) in chains.iter().enumerate() {
            let (col, row) = ((cell % cols) as f64, (cell / cols) as f64);
            for d in 0..k {
                let o = d as f64;
                let x0 = col * 10.0 + o;
                let y0 = row * 10.0 + o;
                let s = 9.0 - 2.0 * o;
                contours.push(vec![
                    Point2::new(x0, y0),
                    Point2::new(x0 + s, y0),
                    Point2::new(x0 + s, y0 + s),
                    Point2::new(x0, y0 + s),
                ]);
            }
        }
        if enclose {
            let rows = chains.len().div_ceil(cols) as f64;
            let (w, h) = (cols as f64 * 10.0 + 1.0, rows * 10.0 + 1.0);
            contours.push(vec![
                Point2::new(-1.0, -1.0),
                Point2::new(w, -1.0),
                Point2::new(w, h),
                Point2::new(-1.0, h),
            ]);
        }
        let refs: Vec<&[Point2]> = contours.iter().map(|c| c.as_slice()).collect();
        let f = delone::contour::NestingForest::build(&refs);
        let want = brute_force_forest(&refs);
        for (i, &(depth, parent)) in want.iter().enumerate() {
            let id = ContourId(i as u32);
            proptest::prop_assert_eq!(f.depth(id), depth, "contour {}", i);
            proptest::prop_assert_eq!(f.parent(id).map(|p| p.index()), parent, "contour {}", i);
        }
    }
}
