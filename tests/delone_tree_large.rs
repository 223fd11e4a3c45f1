//! Large inputs, checked exactly at the end: the 1000 × 1000 integer grid (every cell
//! co-circular), random sets, and incremental insertion into finished trees.

use delone::delone_tree::{DeloneTree, VertexId};
use delone::predicates::Point2;

#[test]
fn grid_1000_by_1000_bulk_is_exactly_valid() {
    let k = 1000usize;
    let pts: Vec<Point2> = (0..k * k)
        .map(|i| Point2::new((i % k) as f64, (i / k) as f64))
        .collect();
    let (t, ids) = DeloneTree::bulk_load(&pts).unwrap();
    t.is_valid().unwrap();
    assert_eq!(t.num_vertices(), k * k);
    assert_eq!(t.num_triangles(), 2 * (k - 1) * (k - 1));
    assert_eq!(t.convex_hull().len(), 4 * (k - 1));
    // Every Delone edge of a unit-square grid triangulation has length 1 or is a diagonal.
    for (a, b) in t.edges().into_iter().step_by(997) {
        let (p, q) = (t.point(a), t.point(b));
        let (dx, dy) = ((p.x - q.x).abs(), (p.y - q.y).abs());
        assert!(dx <= 1.0 && dy <= 1.0 && dx + dy >= 1.0);
    }
    let mut seen = vec![false; k * k];
    for v in ids {
        seen[v.idx()] = true;
    }
    assert!(seen.iter().all(|&s| s));
}

#[test]
fn grid_200_by_200_delone_tree_is_exactly_valid() {
    let k = 200usize;
    let pts: Vec<Point2> = (0..k * k)
        .map(|i| Point2::new((i % k) as f64 * 0.5, (i / k) as f64 * 0.25))
        .collect();
    let (t, _) = DeloneTree::from_points(&pts).unwrap();
    t.is_valid().unwrap();
    assert_eq!(t.num_triangles(), 2 * (k - 1) * (k - 1));
}

#[test]
fn random_100k_both_paths_then_more_insertions() {
    let mut f = delone::mesh::unit_stream(0x1234_5678_9abc_def0);
    let pts: Vec<Point2> = (0..100_000).map(|_| Point2::new(f(), f())).collect();
    let extra: Vec<Point2> = (0..2000)
        .map(|i| {
            if i % 2 == 0 {
                Point2::new(f() * 3.0 - 1.0, f() * 3.0 - 1.0) // also outside the hull
            } else {
                Point2::new(f(), f())
            }
        })
        .collect();
    let (mut a, _) = DeloneTree::from_points(&pts).unwrap();
    let (mut b, _) = DeloneTree::bulk_load(&pts).unwrap();
    a.is_valid().unwrap();
    b.is_valid().unwrap();
    assert_eq!(a.num_triangles(), b.num_triangles());
    for &p in &extra {
        let va = a.insert(p).unwrap();
        let vb = b.insert(p).unwrap();
        assert_eq!(a.point(va), p);
        assert_eq!(b.point(vb), p);
    }
    // Midpoints of existing edges (rounded once, then treated as input), as the PSM does.
    let mids: Vec<Point2> = a
        .edges()
        .into_iter()
        .step_by(101)
        .map(|(u, v)| {
            let (p, q) = (a.point(u), a.point(v));
            Point2::new(0.5 * (p.x + q.x), 0.5 * (p.y + q.y))
        })
        .collect();
    for &m in &mids {
        a.insert(m).unwrap();
        b.insert(m).unwrap();
    }
    a.is_valid().unwrap();
    b.is_valid().unwrap();
    assert_eq!(a.num_vertices(), b.num_vertices());
    assert_eq!(a.num_triangles(), b.num_triangles());
    assert_eq!(a.edge(VertexId(0), VertexId(0)), None);
}

#[test]
fn long_collinear_inputs() {
    // All collinear (with duplicates and −0.0), then the same line plus one point off it.
    let line: Vec<Point2> = (0..100_000)
        .map(|i| {
            let t = ((i * 7919) % 50_000) as f64 - 25_000.0;
            Point2::new(2.0 * t, if t == 0.0 { -0.0 } else { -t })
        })
        .collect();
    for build in [DeloneTree::from_points, DeloneTree::bulk_load] {
        let (t, ids) = build(&line).unwrap();
        t.is_valid().unwrap();
        assert!(t.is_collinear());
        assert_eq!(t.num_vertices(), 50_000);
        assert_eq!(t.edges().len(), 49_999);
        assert_eq!(ids[0], ids[50_000]);
        let mut with_apex = line.clone();
        with_apex.push(Point2::new(1.0, 3.0));
        let (t, _) = build(&with_apex).unwrap();
        t.is_valid().unwrap();
        assert_eq!(t.num_triangles(), 49_999);
        assert_eq!(t.convex_hull().len(), 50_001);
    }
}
