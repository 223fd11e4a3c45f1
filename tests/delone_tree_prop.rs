//! Property tests: any admissible point sequence (with many degeneracies: small integer
//! lattices, duplicates, collinear runs, ulp steps) gives a valid Delone tree after every
//! insertion in every mode, and the same Delaunay subdivision vertex count and triangle count.

use delone::delone_tree::{DeloneTree, Location};
use delone::predicates::Point2;
use proptest::prelude::*;

fn lattice_point() -> impl Strategy<Value = Point2> {
    (0i32..8, 0i32..8).prop_map(|(x, y)| Point2::new(x as f64, y as f64))
}

fn ulp_point() -> impl Strategy<Value = Point2> {
    (0u64..6, 0u64..6).prop_map(|(i, j)| {
        Point2::new(
            f64::from_bits(1.0f64.to_bits() + i),
            f64::from_bits(3.0f64.to_bits() + j),
        )
    })
}

fn line_point() -> impl Strategy<Value = Point2> {
    (-20i32..20).prop_map(|t| Point2::new(3.0 * t as f64, -2.0 * t as f64 + 1.0))
}

fn any_point() -> impl Strategy<Value = Point2> {
    (-1e3f64..1e3, -1e3f64..1e3).prop_map(|(x, y)| Point2::new(x, y))
}

fn mixed() -> impl Strategy<Value = Vec<Point2>> {
    prop_oneof![
        prop::collection::vec(lattice_point(), 0..60),
        prop::collection::vec(ulp_point(), 0..40),
        prop::collection::vec(prop_oneof![line_point(), lattice_point()], 0..40),
        prop::collection::vec(prop_oneof![3 => line_point(), 1 => any_point()], 0..40),
        prop::collection::vec(any_point(), 0..80),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn valid_after_every_insertion(pts in mixed()) {
        let mut trees = [DeloneTree::new(), DeloneTree::new_walking(), DeloneTree::new_full_dag()];
        for t in trees.iter_mut() {
            for &p in &pts {
                let v = t.insert(p).unwrap();
                prop_assert_eq!(t.point(v), p);
                prop_assert_eq!(t.locate(p), Location::OnVertex(v));
                if let Err(e) = t.is_valid() {
                    return Err(TestCaseError::fail(format!("{e} after {p:?} in {pts:?}")));
                }
            }
        }
        let [a, b, c] = &trees;
        prop_assert_eq!(a.num_vertices(), b.num_vertices());
        prop_assert_eq!(a.num_triangles(), b.num_triangles());
        prop_assert_eq!(a.num_triangles(), c.num_triangles());
        prop_assert_eq!(a.convex_hull().len(), b.convex_hull().len());
        let (d, ids) = DeloneTree::from_points(&pts).unwrap();
        let (e, _) = DeloneTree::bulk_load(&pts).unwrap();
        d.is_valid().unwrap();
        e.is_valid().unwrap();
        prop_assert_eq!(d.num_triangles(), a.num_triangles());
        prop_assert_eq!(e.num_triangles(), a.num_triangles());
        for (i, &p) in pts.iter().enumerate() {
            prop_assert_eq!(d.point(ids[i]), p);
        }
    }
}

fn half_lattice_point() -> impl Strategy<Value = Point2> {
    (-2i32..18, -2i32..18).prop_map(|(x, y)| Point2::new(x as f64 * 0.5, y as f64 * 0.5))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Insertion keeps working on finished trees of both kinds (the PSM inserts midpoints and
    /// projections into a finished triangulation): on-vertex, on-edge, on-hull-line and
    /// outside points on a half-step lattice.
    #[test]
    fn insertion_into_finished_trees(
        base in proptest::collection::vec(lattice_point(), 0..50),
        extra in proptest::collection::vec(half_lattice_point(), 1..30),
    ) {
        let (mut a, _) = DeloneTree::from_points(&base).unwrap();
        let (mut b, _) = DeloneTree::bulk_load(&base).unwrap();
        for &p in &extra {
            let va = a.insert(p).unwrap();
            let vb = b.insert(p).unwrap();
            prop_assert_eq!(a.point(va), p);
            prop_assert_eq!(b.point(vb), p);
            if let Err(e) = a.is_valid().and(b.is_valid()) {
                return Err(TestCaseError::fail(format!("{e} after {p:?}; base {base:?}")));
            }
        }
        prop_assert_eq!(a.num_vertices(), b.num_vertices());
        prop_assert_eq!(a.num_triangles(), b.num_triangles());
    }
}

/// Where `p` lies, by brute force over every triangle (exact orient2d): the oracle of
/// `chained_locations_are_exact`. Edges as sorted vertex pairs.
fn brute_location(t: &DeloneTree, p: Point2) -> Location {
    use delone::predicates::{Sign, orient2d};
    if t.num_vertices() == 0 {
        return Location::Empty;
    }
    for v in 0..t.num_vertices() as u32 {
        let v = delone::delone_tree::VertexId(v);
        if t.point(v) == p {
            return Location::OnVertex(v);
        }
    }
    if t.is_collinear() {
        return t.locate(p);
    }
    let mut on_edge = None;
    for tri in t.triangles() {
        let [a, b, c] = t.triangle(tri);
        let s = [(a, b), (b, c), (c, a)].map(|(u, w)| orient2d(t.point(u), t.point(w), p));
        if s.iter().all(|&x| x == Sign::Positive) {
            return Location::InTriangle(tri);
        }
        if s.iter().all(|&x| x != Sign::Negative) {
            let k = s.iter().position(|&x| x == Sign::Zero).unwrap();
            let (u, w) = [(a, b), (b, c), (c, a)][k];
            on_edge = Some(Location::OnEdge(u.min(w), u.max(w)));
        }
    }
    on_edge.unwrap_or(Location::OutsideHull)
}

fn sorted(l: Location) -> Location {
    match l {
        Location::OnEdge(a, b) => Location::OnEdge(a.min(b), a.max(b)),
        l => l,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// `locate_from`, each walk started where the previous ended (in Hilbert order and in the
    /// given order), finds what a brute-force scan of the triangles finds, in both tree kinds.
    #[test]
    fn chained_locations_are_exact(pts in mixed(), queries in mixed()) {
        let (d, _) = DeloneTree::from_points(&pts).unwrap();
        let (w, _) = DeloneTree::bulk_load(&pts).unwrap();
        for t in [&d, &w] {
            for order in [DeloneTree::hilbert_order(&queries), (0..queries.len() as u32).collect()] {
                let mut hint = None;
                for &i in &order {
                    let q = queries[i as usize];
                    let (loc, h) = t.locate_from(q, hint);
                    hint = h;
                    prop_assert_eq!(sorted(loc), brute_location(t, q), "query {:?}", q);
                    prop_assert_eq!(sorted(t.locate(q)), sorted(loc));
                }
            }
        }
    }
}
