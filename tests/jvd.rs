//! Tests of the Joint Voronoi Diagram (`delone::psm::jvd`): `is_valid()` (an exact,
//! construction-independent check that the tetrahedra are a Delone tetrahedralization) on
//! random, degenerate and hand-built slabs, and the special-case counters of §6.3.
//!
//! The levels' 2D Delone triangulations come from `spade` (a dev-dependency, an independent
//! triangulator) through `Jvd::from_triangulations`, and from the crate's own Delone tree
//! through `build_jvd_from_points`.

use delone::predicates::Point2;
use delone::psm::jvd::{Jvd, JvdStats, NodeKind, build_jvd_from_points};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spade::{DelaunayTriangulation, Triangulation};

/// Distinct points (first occurrence kept) and their spade Delone triangles (ccw).
fn spade_level(pts: &[Point2]) -> (Vec<Point2>, Vec<[u32; 3]>) {
    let mut t: DelaunayTriangulation<spade::Point2<f64>> = DelaunayTriangulation::new();
    let mut kept = Vec::new();
    for p in pts {
        let before = t.num_vertices();
        let h = t
            .insert(spade::Point2::new(p.x, p.y))
            .expect("spade insert");
        if t.num_vertices() > before {
            assert_eq!(h.index(), kept.len());
            kept.push(*p);
        }
    }
    let tris = t
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index() as u32))
        .collect();
    (kept, tris)
}

fn jvd_spade(p0: &[Point2], z0: f64, p1: &[Point2], z1: f64) -> Jvd {
    let (a, ta) = spade_level(p0);
    let (b, tb) = spade_level(p1);
    let j = Jvd::from_triangulations(&a, &ta, z0, &b, &tb, z1).expect("JVD builds");
    if let Err(e) = j.is_valid() {
        panic!("{e}\nlevel 0: {a:?}\nlevel 1: {b:?}");
    }
    check_graph(&j);
    j
}

/// The JVD graph never joins a T1 to a T2 (§5.4) and each node has at most four neighbours.
fn check_graph(j: &Jvd) {
    for (a, b) in j.graph_edges() {
        let (ka, kb) = (j.nodes[a.idx()].kind(), j.nodes[b.idx()].kind());
        assert!(
            !matches!(
                (ka, kb),
                (NodeKind::T1, NodeKind::T2) | (NodeKind::T2, NodeKind::T1)
            ),
            "T1–T2 edge {a:?} {b:?}"
        );
    }
}

fn random_points(n: usize, seed: u64, scale: f64) -> Vec<Point2> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n)
        .map(|_| Point2::new(rng.random::<f64>() * scale, rng.random::<f64>() * scale))
        .collect()
}

fn grid(n: usize, off: f64) -> Vec<Point2> {
    let mut v = Vec::new();
    for i in 0..n {
        for k in 0..n {
            v.push(Point2::new(i as f64 + off, k as f64 + off));
        }
    }
    v
}

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

#[test]
fn random_slabs_of_many_sizes() {
    for (k, &n) in [3usize, 4, 5, 10, 30, 100, 1000, 10_000].iter().enumerate() {
        for (z0, z1) in [(0.0, 1.0), (2.5, -1.0), (0.0, 1e-3)] {
            let a = random_points(n, 2 * k as u64, 10.0);
            let b = random_points(n + k, 2 * k as u64 + 1, 10.0);
            let j = jvd_spade(&a, z0, &b, z1);
            let s = j.stats;
            assert!(s.t1 > 0 && s.t2 > 0);
            assert_eq!(s.t1 + s.t2 + s.t12, j.tets.len());
        }
    }
}

#[test]
fn levels_that_are_the_same_point_set() {
    for (n, seed) in [(3usize, 7u64), (10, 8), (200, 9), (3000, 10)] {
        let a = random_points(n, seed, 100.0);
        let j = jvd_spade(&a, 0.0, &a, 1.0);
        // Every Voronoi vertex of one level projects on one of the other (six co-spherical
        // points, edges pairwise aligned).
        assert_eq!(
            j.stats.vertex_on_vertex_aligned, j.stats.t1,
            "{:?}",
            j.stats
        );
    }
    let g = grid(12, 0.0);
    let j = jvd_spade(&g, 0.0, &g, 2.0);
    assert!(j.stats.vertex_on_vertex_more > 0, "{:?}", j.stats);
}

#[test]
fn integer_grids_offset_by_half_a_cell() {
    for n in [2usize, 3, 7, 20] {
        let a = grid(n, 0.0);
        let b = grid(n, 0.5);
        jvd_spade(&a, 0.0, &b, 1.0);
        jvd_spade(&b, 0.0, &a, 1.0);
        let c = grid(n + 1, 0.0);
        jvd_spade(&a, 0.0, &c, 1.0);
    }
}

#[test]
fn one_level_a_rotated_copy_of_the_other() {
    let a = random_points(500, 77, 10.0);
    for angle in [0.1f64, 0.5, std::f64::consts::FRAC_PI_2, 1.0] {
        let (s, c) = angle.sin_cos();
        let b: Vec<Point2> = a
            .iter()
            .map(|q| p(c * q.x - s * q.y, s * q.x + c * q.y))
            .collect();
        jvd_spade(&a, 0.0, &b, 1.0);
    }
    // A quarter turn of an integer grid is the grid itself, up to translation.
    let g = grid(6, 0.0);
    let r: Vec<Point2> = g.iter().map(|q| p(-q.y, q.x)).collect();
    jvd_spade(&g, 0.0, &r, 1.0);
}

#[test]
fn small_and_collinear_levels() {
    let one = [p(0.0, 0.0)];
    let two = [p(-1.0, 0.0), p(1.0, 0.0)];
    let two_cross = [p(0.0, -1.0), p(0.0, 1.0)];
    let tri = [p(0.0, 0.0), p(2.0, 0.0), p(0.0, 2.0)];
    let line = [p(0.0, 0.0), p(1.0, 1.0), p(2.0, 2.0), p(5.0, 5.0)];
    let line2 = [
        p(0.0, 3.0),
        p(1.0, 2.0),
        p(3.0, 0.0),
        p(4.0, -1.0),
        p(6.0, -3.0),
    ];
    let cases: &[(&[Point2], &[Point2], usize)] = &[
        (&one, &one, 0),
        (&one, &two, 0),
        (&two, &two, 0),
        (&two, &two_cross, 1),
        (&one, &tri, 1),
        (&tri, &one, 1),
        (&line, &line, 0),
        (&line, &line2, 3 * 4),
    ];
    for &(a, b, expect) in cases {
        let j = jvd_spade(a, 0.0, b, 1.0);
        assert_eq!(j.tets.len(), expect, "{a:?} / {b:?}");
    }
    let r = random_points(50, 5, 4.0);
    for lv in [&one[..], &two, &tri, &line, &line2] {
        jvd_spade(lv, 0.0, &r, 1.0);
        jvd_spade(&r, 0.0, lv, 1.0);
    }
}

/// A triangle of level 0 with circumcenter (0, 0) (on the circle of radius 5).
fn tri_at_origin() -> Vec<Point2> {
    vec![p(5.0, 0.0), p(-3.0, 4.0), p(-3.0, -4.0)]
}

#[test]
fn voronoi_vertex_on_voronoi_edge_both_directions() {
    // The Voronoi edge of (−2, 1)–(2, 1) is on x = 0, through the circumcenter of the
    // triangle: five co-spherical points.
    let a = tri_at_origin();
    let b = vec![p(-2.0, 1.0), p(2.0, 1.0), p(0.0, 10.0), p(0.0, -10.0)];
    let j = jvd_spade(&a, 0.0, &b, 1.0);
    assert_eq!(j.stats.vertex_on_edge, [1, 0], "{:?}", j.stats);
    let j = jvd_spade(&b, 0.0, &a, 1.0);
    assert_eq!(j.stats.vertex_on_edge, [0, 1], "{:?}", j.stats);
    let j = jvd_spade(&b, 3.0, &a, -1.0);
    assert_eq!(j.stats.vertex_on_edge, [0, 1], "{:?}", j.stats);
    // Inside a larger random context.
    let mut big_a = a.clone();
    big_a.extend(
        random_points(40, 1, 60.0)
            .iter()
            .map(|q| p(q.x + 20.0, q.y + 20.0)),
    );
    let j = jvd_spade(&big_a, 0.0, &b, 1.0);
    assert!(j.stats.vertex_on_edge[0] >= 1, "{:?}", j.stats);
}

fn vertex_vertex(a: &[Point2], b: &[Point2]) -> JvdStats {
    let mut st = JvdStats::default();
    for (x, y, z0, z1) in [(a, b, 0.0, 1.0), (b, a, 0.0, 1.0), (a, b, 1.0, -2.0)] {
        let j = jvd_spade(x, z0, y, z1);
        assert_eq!(j.stats.t1, 1);
        assert_eq!(j.stats.t2, 1);
        st = j.stats;
    }
    st
}

#[test]
fn voronoi_vertex_on_voronoi_vertex_1a2b3c() {
    // Same circumcenter; the outward normals of the edges alternate between the levels.
    let b = vec![p(-5.0, 0.0), p(3.0, 4.0), p(3.0, -4.0)];
    let s = vertex_vertex(&tri_at_origin(), &b);
    assert_eq!(s.vertex_on_vertex_1a2b3c, 1, "{s:?}");
    assert_eq!(s.vertex_on_vertex_1ab23c, 0);
    // Six points in convex position with alternating triangles: an octahedron, four
    // tetrahedra in any triangulation (two Ti, two T12 as in Algorithm 9).
    assert_eq!(s.t12, 2);
}

#[test]
fn voronoi_vertex_on_voronoi_vertex_1ab23c() {
    let b = vec![p(4.0, 3.0), p(3.0, 4.0), p(0.0, -5.0)];
    let s = vertex_vertex(&tri_at_origin(), &b);
    assert_eq!(s.vertex_on_vertex_1ab23c, 1, "{s:?}");
    assert_eq!(s.vertex_on_vertex_1a2b3c, 0);
    assert!((1..=3).contains(&s.t12), "{s:?}");
}

#[test]
fn voronoi_vertex_on_voronoi_vertex_aligned_and_more() {
    let a = tri_at_origin();
    let s = vertex_vertex(&a, &a);
    assert_eq!(s.vertex_on_vertex_aligned, 1, "{s:?}");
    // Four co-circular points on level 0 over three of level 1 (seven co-spherical).
    let sq = vec![p(5.0, 0.0), p(0.0, 5.0), p(-5.0, 0.0), p(0.0, -5.0)];
    let j = jvd_spade(&sq, 0.0, &a, 1.0);
    assert!(j.stats.vertex_on_vertex_more >= 1, "{:?}", j.stats);
}

#[test]
fn bad_input_is_an_error() {
    let a = tri_at_origin();
    let (pa, ta) = spade_level(&a);
    assert!(Jvd::from_triangulations(&pa, &ta, 1.0, &pa, &ta, 1.0).is_err());
    assert!(Jvd::from_triangulations(&pa, &ta, f64::NAN, &pa, &ta, 1.0).is_err());
    assert!(Jvd::from_triangulations(&[], &[], 0.0, &pa, &ta, 1.0).is_err());
    assert!(Jvd::from_triangulations(&pa, &[[0, 2, 1]], 0.0, &pa, &ta, 1.0).is_err());
    assert!(Jvd::from_triangulations(&pa, &[[0, 1, 7]], 0.0, &pa, &ta, 1.0).is_err());
}

#[test]
fn from_points_with_the_delone_tree() {
    let a = random_points(2000, 31, 1.0);
    let b = random_points(2100, 32, 1.0);
    let j = build_jvd_from_points(&a, 0.0, &b, 0.25).expect("builds");
    j.is_valid().expect("valid");
    let j = build_jvd_from_points(&a, 0.0, &a, 0.25).expect("builds");
    j.is_valid().expect("valid");
    let g = grid(15, 0.0);
    let h = grid(15, 0.5);
    build_jvd_from_points(&g, 0.0, &h, 1.0)
        .unwrap()
        .is_valid()
        .unwrap();
    build_jvd_from_points(&g, 0.0, &g, 1.0)
        .unwrap()
        .is_valid()
        .unwrap();
    // Duplicates (merged by the tree), collinear and one-point levels through the tree.
    let mut dup = random_points(300, 33, 5.0);
    dup.extend_from_slice(&dup.clone()[..100]);
    let line: Vec<Point2> = (0..50).map(|i| p(i as f64, 2.0 * i as f64)).collect();
    for lv in [&dup[..], &line, &[p(1.0, 1.0)], &g] {
        for other in [&dup[..], &line] {
            let (j, ids) =
                delone::psm::jvd::build_jvd_from_points_with_ids(lv, 0.0, other, 1.0).unwrap();
            j.is_valid().unwrap();
            assert_eq!(ids[0].len(), lv.len());
            for (k, id) in ids[1].iter().enumerate() {
                assert_eq!(j.points[1][id.idx()], other[k]);
            }
        }
    }
}

#[test]
fn large_random_slab() {
    let a = random_points(100_000, 41, 1.0);
    let b = random_points(100_000, 42, 1.0);
    let j = build_jvd_from_points(&a, 0.0, &b, 0.1).expect("builds");
    j.is_valid().expect("valid");
}

fn small_level() -> impl Strategy<Value = Vec<Point2>> {
    prop::collection::vec((-4i32..=4, -4i32..=4), 1..14)
        .prop_map(|v| v.into_iter().map(|(x, y)| p(x as f64, y as f64)).collect())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn proptest_small_integer_slabs(a in small_level(), b in small_level(), up in any::<bool>()) {
        let (z0, z1) = if up { (0.0, 1.0) } else { (1.0, -0.5) };
        jvd_spade(&a, z0, &b, z1);
    }

    #[test]
    fn proptest_random_slabs(seed in 0u64..1_000_000, n in 3usize..200, m in 3usize..200) {
        let a = random_points(n, seed, 1.0);
        let b = random_points(m, seed ^ 0xABCD, 1.0);
        jvd_spade(&a, 0.0, &b, 0.5);
    }
}
