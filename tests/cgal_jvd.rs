//! Each slab's tetrahedra from the Joint Voronoi Diagram (`delone::psm::jvd`) against CGAL's
//! `Delaunay_triangulation_3` (Epick, range insertion) of the same lifted points, compared as
//! 3D Delaunay subdivisions (tetrahedra whose five vertices are exactly co-spherical merged into
//! cells; see `tests/common`), and on general-position input also as sorted tetrahedron lists.
//! CGAL resolves co-spherical points by its symbolic perturbation, the JVD by its own (a
//! translation of level 1): only the subdivisions must agree.
#![cfg(feature = "cgal")]

mod common;

use common::*;
use delone::predicates::{Point2, Point3};
use delone::psm::jvd::{Jvd, build_jvd_from_points};
use delone::reference;
use proptest::prelude::*;

/// The slab's lifted points (level 0 then level 1, in vertex-id order) and its tetrahedra as
/// indices into them.
fn jvd_tets(j: &Jvd) -> (Vec<Point3>, Vec<[u32; 4]>) {
    let n0 = j.points[0].len() as u32;
    let mut pts: Vec<Point3> = j.points[0].iter().map(|p| p.lift(j.z[0])).collect();
    pts.extend(j.points[1].iter().map(|p| p.lift(j.z[1])));
    let tets = j
        .tets
        .iter()
        .map(|t| t.map(|v| v.v.0 + if v.level == 0 { 0 } else { n0 }))
        .collect();
    (pts, tets)
}

/// Builds the JVD of the slab and compares it with CGAL. Returns (our tets, cells).
fn compare(
    level0: &[Point2],
    z0: f64,
    level1: &[Point2],
    z1: f64,
    what: &str,
    generic: bool,
) -> (usize, usize) {
    let j = build_jvd_from_points(level0, z0, level1, z1)
        .unwrap_or_else(|e| panic!("{what}: JVD: {e}"));
    j.is_valid().unwrap_or_else(|e| panic!("{what}: {e}"));
    let (pts, ours) = jvd_tets(&j);
    assert!(
        all_nondegenerate(&pts, &ours),
        "{what}: flat JVD tetrahedron"
    );
    let theirs = reference::dt3(&pts).expect("CGAL dt3");
    assert!(
        all_nondegenerate(&pts, &theirs),
        "{what}: flat CGAL tetrahedron"
    );
    if generic {
        assert!(
            canonical_tetrahedra(&ours) == canonical_tetrahedra(&theirs),
            "{what}: tetrahedra differ from CGAL's ({} vs {})",
            ours.len(),
            theirs.len()
        );
    }
    let a = subdivision3(&pts, &ours);
    let b = subdivision3(&pts, &theirs);
    assert!(
        a == b,
        "{what}: Delaunay subdivision differs from CGAL's ({} vs {} cells; {} vs {} tets)",
        a.len(),
        b.len(),
        ours.len(),
        theirs.len()
    );
    (ours.len(), a.len())
}

#[test]
fn uniform_random_slabs() {
    for (i, n) in [3usize, 4, 10, 100, 1000, 20_000].into_iter().enumerate() {
        let a = uniform2(n, 10 + i as u64);
        let b = uniform2(n + i, 100 + i as u64);
        for (z0, z1) in [(0.0, 1.0), (2.0, 2.1), (-5.0, 7.5)] {
            compare(
                &a,
                z0,
                &b,
                z1,
                &format!("uniform {n}+{} z {z0}..{z1}", n + i),
                true,
            );
        }
    }
}

#[test]
fn copied_levels_are_prisms() {
    for n in [3usize, 5, 50, 2000] {
        let a = uniform2(n, 7 + n as u64);
        let (tets, cells) = compare(&a, 0.0, &a, 1.0, &format!("copy {n}"), false);
        // Each Delone triangle and its copy are six co-spherical points: one cell per
        // triangle, three tetrahedra each.
        let tris = reference::dt2(&a, reference::Dt2Mode::Range).unwrap().len();
        assert_eq!(cells, tris, "copy {n}");
        assert_eq!(tets, 3 * tris, "copy {n}");
    }
}

#[test]
fn grids_on_both_levels() {
    let g = grid2(12, 9);
    compare(&g, 0.0, &g, 1.0, "grid copy", false);
    let shifted: Vec<Point2> = g
        .iter()
        .map(|p| Point2::new(p.x + 0.5, p.y + 0.5))
        .collect();
    compare(&g, 0.0, &shifted, 0.5, "grid vs shifted grid", false);
    let coarse: Vec<Point2> = grid2(4, 4)
        .iter()
        .map(|p| Point2::new(p.x * 3.0, p.y * 3.0))
        .collect();
    compare(&g, 0.0, &coarse, 2.0, "grid vs coarse grid", false);
    compare(&circles2(), 0.0, &g, 1.0, "circles vs grid", false);
}

#[test]
fn collinear_and_tiny_levels() {
    let line: Vec<Point2> = (0..6)
        .map(|i| Point2::new(i as f64, 0.5 * i as f64))
        .collect();
    let cloud = uniform2(40, 3)
        .iter()
        .map(|p| Point2::new(p.x * 5.0, p.y * 5.0))
        .collect::<Vec<_>>();
    compare(&line, 0.0, &cloud, 1.0, "collinear level 0", false);
    compare(&cloud, 0.0, &line, 1.0, "collinear level 1", false);
    compare(
        &[Point2::new(0.0, 0.0)],
        0.0,
        &cloud,
        1.0,
        "one point below",
        false,
    );
    compare(
        &cloud,
        0.0,
        &[Point2::new(0.3, 0.1), Point2::new(-1.0, 2.0)],
        1.0,
        "two points above",
        false,
    );
}

#[test]
fn clustered_levels_with_duplicates() {
    for seed in 0..3 {
        let a = clustered_duplicates(10, 20, seed);
        let b = clustered_duplicates(10, 20, seed + 100);
        compare(&a, 0.0, &b, 1.0, &format!("clusters {seed}"), false);
    }
}

fn small_int_level() -> impl Strategy<Value = Vec<Point2>> {
    prop::collection::vec((-4i32..=4, -4i32..=4), 1..40).prop_map(|v| {
        v.into_iter()
            .map(|(x, y)| Point2::new(x as f64, y as f64))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 60, ..ProptestConfig::default() })]

    #[test]
    fn proptest_small_integer_slabs(a in small_int_level(), b in small_int_level(), dz in 1u32..4) {
        // A slab needs three dimensions: skip (not fail) the inputs that do not span space.
        let all: Vec<Point3> = a.iter().map(|p| p.lift(0.0)).chain(b.iter().map(|p| p.lift(dz as f64))).collect();
        if reference::dt3(&all).unwrap().is_empty() {
            return Ok(());
        }
        compare(&a, 0.0, &b, dz as f64, "proptest", false);
    }
}
