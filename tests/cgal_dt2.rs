//! The Delone tree (`DeloneTree::from_points`, random-order insertion on the history DAG, and
//! `DeloneTree::bulk_load`) against CGAL's `Delaunay_triangulation_2` (Epick, range insertion)
//! on the same points.
//!
//! General-position input (uniform random f64 points) is compared as canonical sorted triangle
//! lists, orientation included; degenerate input (integer grids, points on a few circles,
//! clustered duplicates, proptest sets of small integers) as Delaunay subdivisions (see
//! `tests/common`), since co-circular points have no unique triangulation. Duplicates: CGAL gets
//! the distinct points, ours the full list.
#![cfg(feature = "cgal")]

mod common;

use common::*;
use delone::delone_tree::DeloneTree;
use delone::predicates::Point2;
use delone::reference::{self, Dt2Mode};
use proptest::prelude::*;

type Builder = fn(
    &[Point2],
) -> Result<
    (DeloneTree, Vec<delone::delone_tree::VertexId>),
    delone::delone_tree::DeloneError,
>;

const BUILDERS: [(&str, Builder); 2] = [
    ("from_points", DeloneTree::from_points),
    ("bulk_load", DeloneTree::bulk_load),
];

/// Ours (each builder) on `points`, as triangles over the distinct points.
fn ours(build: Builder, points: &[Point2], distinct: &[Point2]) -> Vec<[u32; 3]> {
    let (dt, ids) = build(points).expect("admissible input");
    assert_eq!(ids.len(), points.len());
    let tris = tree_triangles_on(&dt, distinct);
    assert_eq!(tris.len(), dt.num_triangles());
    tris
}

fn cgal(distinct: &[Point2]) -> Vec<[u32; 3]> {
    reference::dt2(distinct, Dt2Mode::Range).expect("CGAL dt2")
}

/// Exact triangle lists must agree (general position).
fn same_triangles(points: &[Point2], what: &str) {
    let distinct = distinct2(points);
    let theirs = cgal(&distinct);
    assert!(all_ccw(&distinct, &theirs), "{what}: CGAL triangle not ccw");
    let theirs = canonical_triangles(&theirs);
    for (name, b) in BUILDERS {
        let mine = canonical_triangles(&ours(b, points, &distinct));
        assert_eq!(mine.len(), theirs.len(), "{what}: {name}: triangle count");
        assert!(
            mine == theirs,
            "{what}: {name}: triangles differ from CGAL's"
        );
    }
}

/// Delaunay subdivisions must agree (any input). Returns the number of cells.
fn same_subdivision(points: &[Point2], what: &str) -> usize {
    let distinct = distinct2(points);
    let theirs = cgal(&distinct);
    assert!(all_ccw(&distinct, &theirs), "{what}: CGAL triangle not ccw");
    let theirs_sub = subdivision2(&distinct, &theirs);
    for (name, b) in BUILDERS {
        let mine = ours(b, points, &distinct);
        assert!(
            all_ccw(&distinct, &mine),
            "{what}: {name}: triangle not ccw"
        );
        assert_eq!(mine.len(), theirs.len(), "{what}: {name}: triangle count");
        let mine_sub = subdivision2(&distinct, &mine);
        assert!(
            mine_sub == theirs_sub,
            "{what}: {name}: Delaunay subdivision differs from CGAL's ({} vs {} cells)",
            mine_sub.len(),
            theirs_sub.len()
        );
    }
    theirs_sub.len()
}

#[test]
fn harness_modes_agree() {
    // The harness itself: range insertion and the hierarchy give the same triangulation.
    let pts = uniform2(5000, 42);
    let a = canonical_triangles(&reference::dt2(&pts, Dt2Mode::Range).unwrap());
    let b =
        canonical_triangles(&reference::dt2(&pts, Dt2Mode::HierarchyOneByOne { seed: 7 }).unwrap());
    assert_eq!(a, b);
    // Euler: a triangulation of n points with h on the hull has 2n − 2 − h triangles.
    assert!(a.len() > 2 * 5000 - 2 - 200 && a.len() < 2 * 5000 - 2);
    assert_eq!(
        reference::dt2_count_flat(&reference::flatten2(&pts), Dt2Mode::Range).unwrap(),
        a.len()
    );
}

#[test]
fn random_sets_of_many_sizes() {
    for (i, n) in [3usize, 4, 5, 7, 10, 31, 100, 1000, 10_000, 100_000]
        .into_iter()
        .enumerate()
    {
        same_triangles(&uniform2(n, 1000 + i as u64), &format!("uniform n={n}"));
    }
}

#[test]
fn random_sets_far_from_origin_and_tiny() {
    // Translated and scaled copies: the same combinatorics must come out at any magnitude.
    let base = uniform2(3000, 5);
    for (scale, shift) in [(1e-30, 0.0), (1e30, 0.0), (1.0, 1e6), (1e-3, 1e3)] {
        let pts: Vec<Point2> = base
            .iter()
            .map(|p| Point2::new(p.x * scale + shift, p.y * scale + shift))
            .collect();
        same_subdivision(&pts, &format!("uniform ×{scale:e} +{shift:e}"));
    }
}

#[test]
fn integer_grids() {
    for (w, h) in [
        (2, 2),
        (3, 3),
        (2, 9),
        (7, 5),
        (10, 10),
        (64, 33),
        (300, 300),
    ] {
        let cells = same_subdivision(&grid2(w, h), &format!("grid {w}×{h}"));
        // Every unit square is one co-circular cell.
        assert_eq!(cells, (w - 1) * (h - 1), "grid {w}×{h}");
    }
}

#[test]
fn collinear_sets_have_no_triangles() {
    for n in [1usize, 2, 3, 10] {
        let pts = grid2(n, 1);
        assert!(cgal(&pts).is_empty());
        for (name, b) in BUILDERS {
            assert!(ours(b, &pts, &pts).is_empty(), "{name}: n={n}");
        }
    }
}

#[test]
fn points_on_a_few_circles() {
    let pts = circles2();
    let cells = same_subdivision(&pts, "circles");
    // The rings make some cells with more than three vertices.
    let tris = cgal(&distinct2(&pts)).len();
    assert!(
        cells < tris,
        "no co-circular cell merged ({cells} cells, {tris} triangles)"
    );
    // And a ring plus its centre plus a grid around it.
    let mut more = pts.clone();
    more.extend(
        grid2(20, 20)
            .into_iter()
            .map(|p| Point2::new(p.x * 50.0 - 500.0, p.y * 50.0 - 500.0)),
    );
    same_subdivision(&more, "circles + grid");
}

#[test]
fn clustered_duplicates_on_distinct_points() {
    for seed in 0..4 {
        let pts = clustered_duplicates(30, 40, seed);
        let distinct = distinct2(&pts);
        assert!(distinct.len() < pts.len(), "no duplicates generated");
        same_subdivision(&pts, &format!("clusters seed {seed}"));
    }
}

fn small_int_set() -> impl Strategy<Value = Vec<Point2>> {
    prop_oneof![
        // Small integers: co-circular and collinear subsets everywhere, duplicates.
        prop::collection::vec((-6i32..=6, -6i32..=6), 3..120).prop_map(|v| v
            .into_iter()
            .map(|(x, y)| Point2::new(x as f64, y as f64))
            .collect()),
        // Random floats.
        prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 3..300)
            .prop_map(|v| v.into_iter().map(|(x, y)| Point2::new(x, y)).collect()),
        // A coarse lattice far from the origin, stepped by ulps there.
        prop::collection::vec((0u32..8, 0u32..8), 3..100).prop_map(|v| v
            .into_iter()
            .map(|(x, y)| Point2::new(
                1e6 + x as f64 * 2f64.powi(-30),
                1e6 + y as f64 * 2f64.powi(-30)
            ))
            .collect()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 100, ..ProptestConfig::default() })]

    #[test]
    fn proptest_sets(points in small_int_set()) {
        same_subdivision(&points, "proptest");
    }
}
