//! Each special case of the Joint Voronoi Diagram (thesis §6.3, Algorithms 7–12) reached by a
//! whole PSM reconstruction, not only by a hand-built slab (issue 6): levels that repeat each
//! other's vertices or share a circumcircle. Every result is a checked mesh with the input's
//! cross-sections and genus 0.

#[path = "support/slicer.rs"]
mod slicer;
mod support;

use delone::contour::ContourStack;
use delone::predicates::Point2;
use delone::psm::{Reconstruction, reconstruct};
use support::common::*;

fn run(stack: &ContourStack) -> Reconstruction {
    let r = reconstruct(stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    check_cross_sections(stack, &r);
    assert_genus(&r, &[0]);
    r
}

/// The twelve integer points of the circle of radius 5 about the origin, counter-clockwise
/// from (5, 0).
const CIRCLE5: [(f64, f64); 12] = [
    (5., 0.),
    (4., 3.),
    (3., 4.),
    (0., 5.),
    (-3., 4.),
    (-4., 3.),
    (-5., 0.),
    (-4., -3.),
    (-3., -4.),
    (0., -5.),
    (3., -4.),
    (4., -3.),
];

fn triangle(ids: [usize; 3]) -> Vec<Point2> {
    ids.iter()
        .map(|&i| Point2::new(CIRCLE5[i].0, CIRCLE5[i].1))
        .collect()
}

fn two_triangles(a: [usize; 3], b: [usize; 3]) -> ContourStack {
    ContourStack {
        levels: vec![
            slicer::level(0.0, vec![triangle(a)]),
            slicer::level(1.0, vec![triangle(b)]),
        ],
    }
}

// Two triangles inscribed in the same circle have the same circumcentre, so a Voronoi vertex of
// one level projects on a Voronoi vertex of the other (six co-spherical points). The Voronoi
// edges of such a triangle leave the centre between consecutive vertices, so their cyclic
// order follows the order of the vertices on the circle.

#[test]
fn vertex_on_vertex_1a2b3c() {
    // Angles 0°, 126.9°, 233.1° against 36.9°, 143.1°, 270°: the vertices alternate, so do
    // the Voronoi edges — case 1a2b3c.
    let r = run(&two_triangles([0, 4, 8], [1, 5, 9]));
    let sc = &r.stats.special_cases;
    assert!(sc.vertex_on_vertex_1a2b3c > 0, "{sc:?}");
}

#[test]
fn vertex_on_vertex_1ab23c() {
    // Angles 0°, 126.9°, 233.1° against 36.9°, 53.1°, 216.9°: two edges of the second level
    // fall between two consecutive edges of the first — case 1ab23c.
    let r = run(&two_triangles([0, 4, 8], [1, 2, 7]));
    let sc = &r.stats.special_cases;
    assert!(sc.vertex_on_vertex_1ab23c > 0, "{sc:?}");
}

#[test]
fn repeated_levels_give_aligned_vertices() {
    // A prism: the same polygon (on a 1/64 grid, so exactly repeated) on four levels. Every
    // Voronoi vertex of a level lies on one of the next with the same edges.
    let n = 21;
    let pts: Vec<Point2> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let r = 1.0 + 0.3 * ((i * 7 + 9) % 5) as f64 / 5.0;
            Point2::new(
                (r * a.cos() * 64.0).round() / 64.0,
                (r * a.sin() * 64.0).round() / 64.0,
            )
        })
        .collect();
    let stack = ContourStack {
        levels: (0..4)
            .map(|k| slicer::level(k as f64, vec![pts.clone()]))
            .collect(),
    };
    let r = run(&stack);
    let sc = &r.stats.special_cases;
    assert!(sc.vertex_on_vertex_aligned > 0, "{sc:?}");
    assert_eq!(r.stats.repairs.forced_places, 0);
}
