//! Voronoi dual (thesis Table 4.1) consistency: one Voronoi vertex per Delone triangle at its
//! circumcentre, each Voronoi edge joining the circumcentres of the two triangles flanking its
//! Delone edge (rays on hull edges, lines in the collinear case), one region per vertex.

use delone::delone_tree::{DeloneTree, VertexId, VoronoiEdgeKind};
use delone::predicates::{Point2, Sign, orient2d};

fn check(t: &DeloneTree) {
    t.is_valid().unwrap();
    let vor = t.voronoi();
    assert_eq!(vor.vertices.len(), t.num_triangles());
    assert_eq!(vor.edges.len(), t.edges().len());
    assert_eq!(vor.regions.len(), t.num_vertices());
    for (k, vv) in vor.vertices.iter().enumerate() {
        assert_eq!(vor.vertex_of(vv.triangle), Some(k));
        let [a, b, c] = t.triangle(vv.triangle).map(|v| t.point(v));
        let d = |p: Point2| ((p.x - vv.center.x).powi(2) + (p.y - vv.center.y).powi(2)).sqrt();
        let (ra, rb, rc) = (d(a), d(b), d(c));
        let scale = ra.max(1e-300);
        assert!((ra - rb).abs() <= 1e-9 * scale && (ra - rc).abs() <= 1e-9 * scale);
    }
    let hull = t.convex_hull();
    let mut rays = 0;
    for (k, ve) in vor.edges.iter().enumerate() {
        assert_eq!(vor.edge_of(ve.a, ve.b), Some(k));
        let e = t.edge(ve.a, ve.b).expect("Voronoi edge of a non-edge");
        let (pa, pb) = (t.point(ve.a), t.point(ve.b));
        match ve.kind {
            VoronoiEdgeKind::Segment { from, to } => {
                assert_eq!(Some(vor.vertices[from].triangle), e.left);
                assert_eq!(Some(vor.vertices[to].triangle), e.right);
            }
            VoronoiEdgeKind::Ray { from, direction } => {
                rays += 1;
                // a → b is a ccw hull edge with its triangle on the left.
                assert_eq!(Some(vor.vertices[from].triangle), e.left);
                assert_eq!(e.right, None);
                let i = hull.iter().position(|&v| v == ve.a).unwrap();
                assert_eq!(hull[(i + 1) % hull.len()], ve.b);
                // Perpendicular and pointing to the right of a → b (outwards).
                let dot = direction.0 * (pb.x - pa.x) + direction.1 * (pb.y - pa.y);
                assert_eq!(dot, 0.0);
                let out = Point2::new(pa.x + direction.0, pa.y + direction.1);
                assert_eq!(orient2d(pa, pb, out), Sign::Negative);
            }
            VoronoiEdgeKind::Line { .. } => panic!("line in a triangulated set"),
        }
    }
    assert_eq!(rays, hull.len());
    for (v, reg) in vor.regions.iter().enumerate() {
        let v = VertexId(v as u32);
        assert_eq!(reg.site, v);
        assert_eq!(reg.bounded, !hull.contains(&v));
        assert_eq!(reg.vertices.len(), t.vertex_triangles(v).len());
        assert_eq!(reg.edges.len(), t.vertex_neighbors(v).len());
        for &k in &reg.edges {
            let ve = vor.edges[k];
            assert!(ve.a == v || ve.b == v);
        }
    }
}

#[test]
fn random_points() {
    let mut f = delone::mesh::unit_stream(99);
    let pts: Vec<Point2> = (0..500).map(|_| Point2::new(f(), f())).collect();
    check(&DeloneTree::from_points(&pts).unwrap().0);
    check(&DeloneTree::bulk_load(&pts).unwrap().0);
}

#[test]
fn integer_grid() {
    // Co-circular cells: coincident Voronoi vertices (zero-length segments) are expected.
    let pts: Vec<Point2> = (0..100)
        .map(|i| Point2::new((i % 10) as f64, (i / 10) as f64))
        .collect();
    check(&DeloneTree::from_points(&pts).unwrap().0);
}

#[test]
fn collinear_points_give_parallel_lines() {
    let pts: Vec<Point2> = (0..6)
        .map(|i| Point2::new(i as f64, 2.0 * i as f64))
        .collect();
    let (t, _) = DeloneTree::from_points(&pts).unwrap();
    let vor = t.voronoi();
    assert!(vor.vertices.is_empty());
    assert_eq!(vor.edges.len(), 5);
    for ve in &vor.edges {
        let (pa, pb) = (t.point(ve.a), t.point(ve.b));
        match ve.kind {
            VoronoiEdgeKind::Line { point, direction } => {
                let dot = direction.0 * (pb.x - pa.x) + direction.1 * (pb.y - pa.y);
                assert_eq!(dot, 0.0);
                assert_eq!(point, Point2::new(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y)));
            }
            _ => panic!("not a line"),
        }
    }
    assert_eq!(vor.regions.len(), 6);
    assert_eq!(vor.regions[0].edges.len() + vor.regions[5].edges.len(), 2);
}
