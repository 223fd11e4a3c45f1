//! Delone tree: degenerate families, validity after every insertion, queries.

use delone::delone_tree::{DeloneTree, Location, VertexId};
use delone::predicates::{Point2, Sign, incircle, orient2d};

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

/// Tiny deterministic generator for test inputs (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn f(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// All three modes (DAG first-conflict + adjacency, full Algorithm 1, walking), inserting one
/// by one, valid after every step; all give the same triangle count. Returns the DAG tree and
/// the walking one.
fn insert_all_checked(pts: &[Point2]) -> [DeloneTree; 2] {
    let [a, b, c] = insert_all_checked3(pts);
    assert_eq!(a.num_triangles(), c.num_triangles());
    assert_eq!(a.edges().len(), c.edges().len());
    [a, b]
}

fn insert_all_checked3(pts: &[Point2]) -> [DeloneTree; 3] {
    let mut trees = [
        DeloneTree::new(),
        DeloneTree::new_walking(),
        DeloneTree::new_full_dag(),
    ];
    for t in trees.iter_mut() {
        for (i, &q) in pts.iter().enumerate() {
            let id = t.insert(q).unwrap();
            assert_eq!(
                t.point(id),
                q,
                "insert {i} returned a vertex at another point"
            );
            if let Err(e) = t.is_valid() {
                panic!(
                    "invalid after inserting point {i} {q:?} (dag: {}): {e}",
                    t.has_dag()
                );
            }
        }
    }
    trees
}

/// Brute-force Delaunay property: no vertex strictly inside any triangle's circumcircle.
fn brute_force_delaunay(t: &DeloneTree) {
    for tr in t.triangles() {
        let [a, b, c] = t.triangle(tr).map(|v| t.point(v));
        for &q in t.points() {
            assert_ne!(incircle(a, b, c, q), Sign::Positive, "{q:?} inside {tr:?}");
        }
    }
}

#[test]
fn zero_one_two_three_points() {
    let mut t = DeloneTree::new();
    t.is_valid().unwrap();
    assert_eq!(t.locate(p(0.0, 0.0)), Location::Empty);
    assert_eq!(t.num_triangles(), 0);
    assert_eq!(t.insert(p(1.0, 1.0)).unwrap(), VertexId(0));
    t.is_valid().unwrap();
    assert_eq!(t.insert(p(1.0, 1.0)).unwrap(), VertexId(0));
    assert_eq!(t.num_vertices(), 1);
    assert_eq!(t.insert(p(3.0, 1.0)).unwrap(), VertexId(1));
    t.is_valid().unwrap();
    assert_eq!(t.edges(), vec![(VertexId(0), VertexId(1))]);
    assert!(t.edge(VertexId(0), VertexId(1)).is_some());
    assert_eq!(t.num_triangles(), 0);
    assert_eq!(t.insert(p(2.0, 5.0)).unwrap(), VertexId(2));
    t.is_valid().unwrap();
    assert_eq!(t.num_triangles(), 1);
    assert_eq!(t.edges().len(), 3);
    let tr = t.triangles().next().unwrap();
    let v = t.triangle(tr).map(|v| t.point(v));
    assert_eq!(orient2d(v[0], v[1], v[2]), Sign::Positive);
    assert_eq!(t.convex_hull().len(), 3);
    for i in 0..3 {
        assert_eq!(t.neighbor(tr, i), None);
    }
}

#[test]
fn collinear_then_off_line() {
    for off in [p(3.5, 10.0), p(3.5, -10.0), p(-5.0, 1.0), p(100.0, 0.5)] {
        let mut pts: Vec<Point2> = [5.0, 1.0, 3.0, 0.0, 7.0, 2.0, 4.0, 6.0]
            .iter()
            .map(|&x| p(x, 0.5 * x))
            .collect();
        pts.push(p(3.0, 1.5)); // duplicate
        pts.push(off);
        let [a, b] = insert_all_checked(&pts);
        for t in [&a, &b] {
            assert_eq!(t.num_vertices(), 9);
            assert_eq!(t.num_triangles(), 7);
            // Every chain point is on the hull.
            assert_eq!(t.convex_hull().len(), 9);
            brute_force_delaunay(t);
        }
    }
}

#[test]
fn collinear_stage_queries() {
    let mut t = DeloneTree::new();
    for x in [4.0, 0.0, 2.0, 1.0] {
        t.insert(p(x, -x)).unwrap();
    }
    t.is_valid().unwrap();
    assert!(t.is_collinear());
    assert_eq!(t.edges().len(), 3);
    assert_eq!(
        t.locate(p(3.0, -3.0)),
        Location::OnEdge(VertexId(2), VertexId(0))
    );
    assert_eq!(t.locate(p(2.0, -2.0)), Location::OnVertex(VertexId(2)));
    assert_eq!(t.locate(p(5.0, -5.0)), Location::OutsideHull);
    assert_eq!(t.locate(p(2.0, 2.0)), Location::OutsideHull);
    assert!(t.edge(VertexId(3), VertexId(2)).is_some());
    assert!(t.edge(VertexId(0), VertexId(1)).is_none());
    assert_eq!(t.vertex_neighbors(VertexId(2)).len(), 2);
}

#[test]
fn duplicates_return_existing_ids() {
    let mut r = Rng(42);
    let pts: Vec<Point2> = (0..200).map(|_| p(r.f(), r.f())).collect();
    for mut t in [DeloneTree::new(), DeloneTree::new_walking()] {
        let ids: Vec<VertexId> = pts.iter().map(|&q| t.insert(q).unwrap()).collect();
        for (i, &q) in pts.iter().enumerate() {
            assert_eq!(t.insert(q).unwrap(), ids[i]);
        }
        assert_eq!(t.num_vertices(), 200);
        t.is_valid().unwrap();
    }
    let mut all = pts.clone();
    all.extend_from_slice(&pts);
    let (t, ids) = DeloneTree::from_points(&all).unwrap();
    assert_eq!(t.num_vertices(), 200);
    assert_eq!(ids[..200], ids[200..]);
    let (t2, ids2) = DeloneTree::bulk_load(&all).unwrap();
    assert_eq!(t2.num_vertices(), 200);
    assert_eq!(ids2[..200], ids2[200..]);
}

#[test]
fn points_on_hull_edges_and_interior_edges() {
    // A square, then points on its sides, on the diagonal, on new edges, and outside on the
    // lines of hull edges.
    let pts = vec![
        p(0.0, 0.0),
        p(8.0, 0.0),
        p(8.0, 8.0),
        p(0.0, 8.0),
        p(4.0, 0.0),
        p(8.0, 4.0),
        p(4.0, 4.0),
        p(2.0, 2.0),
        p(6.0, 6.0),
        p(2.0, 0.0),
        p(12.0, 0.0),
        p(-4.0, 0.0),
        p(0.0, 4.0),
        p(3.0, 3.0),
        p(0.0, 12.0),
    ];
    let [a, b] = insert_all_checked(&pts);
    for t in [&a, &b] {
        brute_force_delaunay(t);
        // (12,0), (8,0), (4,0), (2,0), (0,0), (-4,0) are all hull vertices.
        let hull = t.convex_hull();
        let bottom = hull.iter().filter(|&&v| t.point(v).y == 0.0).count();
        assert_eq!(bottom, 6);
    }
}

#[test]
fn cocircular_ring() {
    // Points exactly on the circle x² + y² = 25 (Pythagorean integer points) and the centre.
    let mut pts = vec![];
    for &(x, y) in &[(5.0, 0.0), (3.0, 4.0), (4.0, 3.0), (0.0, 5.0)] {
        for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            pts.push(p(sx * x, sy * y));
        }
    }
    let [a, b] = insert_all_checked(&pts);
    for t in [&a, &b] {
        assert_eq!(t.num_vertices(), 12);
        assert_eq!(t.num_triangles(), 10);
        assert_eq!(t.convex_hull().len(), 12);
    }
    pts.push(p(0.0, 0.0));
    let [a, _] = insert_all_checked(&pts);
    assert_eq!(a.num_triangles(), 12);
}

#[test]
fn small_integer_grids_every_step() {
    for (w, h) in [(2, 2), (3, 3), (5, 4), (10, 10), (1, 7)] {
        let mut pts = vec![];
        for i in 0..w {
            for j in 0..h {
                pts.push(p(i as f64, j as f64));
            }
        }
        let mut r = Rng(w as u64 * 31 + h as u64);
        for i in (1..pts.len()).rev() {
            pts.swap(i, (r.next() % (i as u64 + 1)) as usize);
        }
        let [a, b] = insert_all_checked(&pts);
        for t in [&a, &b] {
            if w > 1 && h > 1 {
                assert_eq!(t.num_triangles(), 2 * (w - 1) * (h - 1));
                assert_eq!(t.convex_hull().len(), 2 * (w + h) - 4);
            } else {
                assert!(t.is_collinear());
            }
        }
    }
}

#[test]
fn random_small_sets_every_step() {
    let mut r = Rng(7);
    for _ in 0..20 {
        let pts: Vec<Point2> = (0..60).map(|_| p(r.f() * 10.0, r.f() * 10.0)).collect();
        let [a, b] = insert_all_checked(&pts);
        brute_force_delaunay(&a);
        brute_force_delaunay(&b);
        assert_eq!(a.num_triangles(), b.num_triangles());
    }
}

#[test]
fn queries_are_consistent() {
    let mut r = Rng(99);
    let pts: Vec<Point2> = (0..300).map(|_| p(r.f(), r.f())).collect();
    for t in [
        DeloneTree::from_points(&pts).unwrap().0,
        DeloneTree::bulk_load(&pts).unwrap().0,
    ] {
        t.is_valid().unwrap();
        let edges = t.edges();
        let n = t.num_vertices();
        let hull = t.convex_hull();
        assert_eq!(edges.len(), 3 * n - 3 - hull.len());
        for &(a, b) in &edges {
            let e = t.edge(a, b).unwrap();
            let f = t.edge(b, a).unwrap();
            assert_eq!((e.left, e.right), (f.right, f.left));
            if let Some(l) = e.left {
                let v = t.triangle(l);
                let i = v.iter().position(|&x| x == a).unwrap();
                assert_eq!(v[(i + 1) % 3], b);
            }
        }
        for v in 0..n as u32 {
            let v = VertexId(v);
            let nb = t.vertex_neighbors(v);
            let tr = t.vertex_triangles(v);
            let on_hull = hull.contains(&v);
            assert_eq!(nb.len(), tr.len() + usize::from(on_hull));
            for w in &nb {
                assert!(t.edge(v, *w).is_some());
            }
            for (k, &tt) in tr.iter().enumerate() {
                // ccw order: the triangle k has edge (v, nb[k]) ... (v, nb[k+1]).
                let vs = t.triangle(tt);
                assert!(
                    vs.contains(&v) && vs.contains(&nb[k]) && vs.contains(&nb[(k + 1) % nb.len()])
                );
            }
        }
        // Locate every vertex and some triangle centroids.
        for v in 0..n as u32 {
            assert_eq!(
                t.locate(t.point(VertexId(v))),
                Location::OnVertex(VertexId(v))
            );
        }
        for tr in t.triangles().take(50) {
            let [a, b, c] = t.triangle(tr).map(|v| t.point(v));
            let g = p((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
            match t.locate(g) {
                Location::InTriangle(x) => assert_eq!(x, tr),
                other => panic!("centroid located as {other:?}"),
            }
        }
        assert_eq!(t.locate(p(2.0, 2.0)), Location::OutsideHull);
    }
}

#[test]
fn refused_input_leaves_the_structure_unchanged() {
    let mut r = Rng(5);
    let pts: Vec<Point2> = (0..50).map(|_| p(r.f(), r.f())).collect();
    for mut t in [DeloneTree::new(), DeloneTree::new_walking()] {
        for &q in &pts {
            t.insert(q).unwrap();
        }
        let before = (t.points().to_vec(), t.edges(), t.num_triangles());
        for bad in [
            p(f64::NAN, 0.5),
            p(0.5, f64::INFINITY),
            p(1e300, 0.0),
            p(0.5, 1e-300),
        ] {
            assert!(t.insert(bad).is_err());
            t.is_valid().unwrap();
            assert_eq!((t.points().to_vec(), t.edges(), t.num_triangles()), before);
        }
    }
    assert!(DeloneTree::from_points(&[p(0.0, 0.0), p(f64::NAN, 1.0)]).is_err());
    assert!(DeloneTree::bulk_load(&[p(0.0, 0.0), p(1.0, 1e200)]).is_err());
}
