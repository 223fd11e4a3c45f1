//! The mesh checker on known-good meshes (tests/data/meshes, counts verified independently, see
//! its README) and on meshes broken on purpose.

use delone::io::mesh_formats::read_mesh;
use delone::mesh::{FaceId, TriMesh, VertexId, check};
use delone::predicates::Point3;

fn data(name: &str) -> TriMesh {
    let p = format!("{}/tests/data/meshes/{name}", env!("CARGO_MANIFEST_DIR"));
    read_mesh(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn translated(m: &TriMesh, dx: f64) -> TriMesh {
    let mut t = m.clone();
    for p in &mut t.vertices {
        p.x += dx;
    }
    t
}

fn scaled(m: &TriMesh, s: f64) -> TriMesh {
    let mut t = m.clone();
    for p in &mut t.vertices {
        *p = Point3::new(p.x * s, p.y * s, p.z * s);
    }
    t
}

/// Expected V, E, F, genus from the independent count (tests/data/meshes/README.md).
#[test]
fn shared_meshes_are_closed_oriented_manifolds_of_the_stated_genus() {
    for (name, v, e, f, genus) in [
        ("sphere966.off", 926, 2772, 1848, 0),
        ("knot1.off", 3200, 9600, 6400, 1),
        ("bunny.obj", 1839, 5511, 3674, 0),
    ] {
        let m = data(name);
        let r = check(&m);
        assert!(r.is_ok(), "{name}: {r}");
        assert_eq!(
            (r.vertex_count, r.edge_count, r.face_count),
            (v, e, f),
            "{name}"
        );
        assert_eq!(r.components.len(), 1, "{name}");
        let c = &r.components[0];
        assert_eq!(c.euler_characteristic, v as i64 - e as i64 + f as i64);
        assert_eq!(c.genus, Some(genus), "{name}");
        assert_eq!(c.volume_sign, Some(1), "{name}");
        assert!(c.closed && c.manifold && c.consistently_oriented);
        assert!(r.signed_volume > 0.0);
    }
}

#[test]
fn a_removed_face_leaves_three_boundary_edges_in_one_loop() {
    let mut m = data("sphere966.off");
    let t = m.triangles.remove(100);
    let r = check(&m);
    assert!(!r.is_ok());
    let mut want: Vec<[VertexId; 2]> = (0..3)
        .map(|i| [VertexId(t[(i + 1) % 3]), VertexId(t[i])])
        .collect();
    want.sort();
    assert_eq!(r.boundary_edges, want);
    let c = &r.components[0];
    assert!(!c.closed);
    assert_eq!(c.boundary_loops, 1);
    assert_eq!(c.euler_characteristic, 1);
    assert_eq!(c.genus, Some(0)); // a disc
    assert!(!r.outward);
    assert!(r.self_intersections.is_empty());
}

#[test]
fn a_flipped_face_gives_three_inconsistent_edges() {
    let mut m = data("knot1.off");
    let t = m.triangles[7];
    m.triangles[7] = [t[0], t[2], t[1]];
    let r = check(&m);
    assert!(!r.is_ok());
    assert_eq!(r.inconsistent_edges.len(), 3);
    let mut want: Vec<[VertexId; 2]> = (0..3)
        .map(|i| {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            [VertexId(a.min(b)), VertexId(a.max(b))]
        })
        .collect();
    want.sort();
    let mut got = r.inconsistent_edges.clone();
    got.sort();
    assert_eq!(got, want);
    assert!(r.boundary_edges.is_empty() && r.non_manifold_edges.is_empty());
    assert_eq!(r.components[0].genus, None);
}

#[test]
fn a_duplicated_face_makes_non_manifold_edges_and_a_duplicate_pair() {
    let mut m = data("bunny.obj");
    let t = m.triangles[5];
    m.triangles.push(t);
    let r = check(&m);
    assert!(!r.is_ok());
    assert_eq!(r.non_manifold_edges.len(), 3);
    assert_eq!(r.duplicate_faces, vec![[FaceId(5), FaceId(3674)]]);
    let mut nm: Vec<VertexId> = t.iter().map(|&i| VertexId(i)).collect();
    nm.sort();
    assert_eq!(r.non_manifold_vertices, nm);
    assert!(r.self_intersections.is_empty());
}

#[test]
fn a_reversed_duplicate_is_still_refused() {
    // A face and its reverse: every edge has two opposite half-edges, so the pair alone is a
    // "closed manifold" of volume zero; the duplicate report must catch it.
    let m = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ],
        vec![[0, 1, 2], [0, 2, 1]],
    );
    let r = check(&m);
    assert!(r.boundary_edges.is_empty() && r.inconsistent_edges.is_empty());
    assert_eq!(r.duplicate_faces, vec![[FaceId(0), FaceId(1)]]);
    assert_eq!(r.components[0].volume_sign, Some(0));
    assert!(!r.outward);
    assert!(!r.is_ok());
}

#[test]
fn two_overlapping_spheres_self_intersect_and_two_apart_do_not() {
    let s = data("sphere966.off");
    let b = s.bounding_box().unwrap();
    assert_eq!((b.min[0], b.max[0]), (-10.0, 10.0));

    let mut two = s.clone();
    two.append(&translated(&s, 5.0));
    let r = check(&two);
    assert_eq!(r.components.len(), 2);
    assert!(!r.self_intersections.is_empty());
    assert!(!r.is_ok());
    // Every reported pair has one face in each sphere.
    let n = s.triangles.len() as u32;
    assert!(
        r.self_intersections
            .iter()
            .all(|[a, b]| a.0 < n && b.0 >= n)
    );

    let mut apart = s.clone();
    apart.append(&translated(&s, 20.5));
    let r = check(&apart);
    assert!(r.is_ok(), "{r}");
    assert_eq!(r.components.len(), 2);

    // Touching: the copy at exactly 20 shares the point (10, 0, 0) = (−10 + 20, 0, 0).
    let mut touching = s.clone();
    touching.append(&translated(&s, 20.0));
    let r = check(&touching);
    assert!(
        !r.self_intersections.is_empty(),
        "touching spheres must be reported"
    );
}

#[test]
fn a_cavity_must_be_inward_and_an_outer_shell_outward() {
    let s = data("sphere966.off");
    let mut hollow = s.clone();
    hollow.append(&scaled(&s, 0.5).flipped());
    let r = check(&hollow);
    assert!(r.is_ok(), "{r}");
    let depths: Vec<Option<u32>> = r.components.iter().map(|c| c.nesting_depth).collect();
    assert_eq!(depths, vec![Some(0), Some(1)]);
    assert_eq!(r.components[1].volume_sign, Some(-1));

    let mut wrong = s.clone();
    wrong.append(&scaled(&s, 0.5));
    let r = check(&wrong);
    assert!(!r.outward);
    assert_eq!(r.components[1].outward, Some(false));
    assert!(!r.is_ok());

    let r = check(&s.flipped());
    assert!(!r.outward);
    assert_eq!(r.components[0].volume_sign, Some(-1));
    assert!(!r.is_ok());
}

#[test]
fn nesting_depths_of_many_shells_side_by_side() {
    // One big sphere around three columns of nested spheres (1, 2 and 3 deep), built in
    // this order; the depths follow from the construction. Each shell's orientation must
    // alternate with its depth; one shell of a column turned the wrong way is caught.
    let s = data("sphere966.off");
    let mut m = translated(&scaled(&s, 4.0), 25.0);
    let mut want = vec![Some(0)];
    for (column, deep) in [(0.0, 1), (25.0, 2), (50.0, 3)] {
        for d in 0..deep {
            let shell = translated(&scaled(&s, 0.7f64.powi(d)), column);
            let depth = d as u32 + 1;
            m.append(&if depth % 2 == 1 {
                shell.flipped()
            } else {
                shell
            });
            want.push(Some(depth));
        }
    }
    let r = check(&m);
    assert!(r.is_ok(), "{r}");
    let depths: Vec<Option<u32>> = r.components.iter().map(|c| c.nesting_depth).collect();
    assert_eq!(depths, want);

    let mut wrong = translated(&scaled(&s, 4.0), 25.0);
    for (column, deep) in [(0.0, 1), (25.0, 2), (50.0, 3)] {
        for d in 0..deep {
            let shell = translated(&scaled(&s, 0.7f64.powi(d)), column);
            // The innermost shell of the last column keeps the outer orientation.
            let flip = (d % 2 == 0) != (column == 50.0 && d == 2);
            wrong.append(&if flip { shell.flipped() } else { shell });
        }
    }
    let r = check(&wrong);
    assert!(!r.outward && !r.is_ok(), "{r}");
    let bad: Vec<usize> = (0..r.components.len())
        .filter(|&k| r.components[k].outward == Some(false))
        .collect();
    assert_eq!(bad, vec![6]);
}

#[test]
fn a_zero_area_face_is_reported() {
    // A tetrahedron with vertex m = midpoint of edge ab; face (a, m, b) is collinear.
    let v = vec![
        Point3::new(0.0, 0.0, 0.0), // a 0
        Point3::new(2.0, 0.0, 0.0), // b 1
        Point3::new(0.0, 2.0, 0.0), // c 2
        Point3::new(0.0, 0.0, 2.0), // d 3
        Point3::new(1.0, 0.0, 0.0), // m 4
    ];
    let t = vec![
        [0, 2, 1], // a c b (bottom, outward −z)
        [1, 2, 3],
        [0, 3, 2],
        [1, 3, 4], // b d m
        [4, 3, 0], // m d a
        [0, 1, 4], // a b m: degenerate
    ];
    let m = TriMesh::new(v, t);
    let r = check(&m);
    assert!(r.boundary_edges.is_empty(), "{r}");
    assert!(r.inconsistent_edges.is_empty() && r.non_manifold_edges.is_empty());
    assert_eq!(r.zero_area_faces, vec![FaceId(5)]);
    assert!(!r.is_ok());
}

#[test]
fn invalid_indices_and_coordinates_are_reported_not_panicked_on() {
    let m = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(f64::NAN, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ],
        vec![[0, 1, 2], [0, 0, 2], [0, 2, 9]],
    );
    let r = check(&m);
    assert_eq!(r.bad_coordinate_vertices, vec![VertexId(1)]);
    assert_eq!(r.repeated_vertex_faces, vec![FaceId(1)]);
    assert_eq!(r.bad_index_faces, vec![FaceId(2)]);
    assert!(!r.is_ok());
    assert!(!check(&TriMesh::default()).is_ok());
}

/// A torus of `n × m` quads (2nm triangles), outward: P_u × P_v points away from the tube's
/// axis for u along i and v along j.
fn torus(n: usize, m: usize) -> TriMesh {
    let (big, small) = (3.0, 1.0);
    let mut v = Vec::with_capacity(n * m);
    for i in 0..n {
        let u = i as f64 / n as f64 * std::f64::consts::TAU;
        for j in 0..m {
            let w = j as f64 / m as f64 * std::f64::consts::TAU;
            let r = big + small * w.cos();
            v.push(Point3::new(r * u.cos(), r * u.sin(), small * w.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + (j % m)) as u32;
    let mut t = Vec::with_capacity(2 * n * m);
    for i in 0..n {
        for j in 0..m {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(v, t)
}

#[test]
fn a_million_triangle_torus_checks() {
    let m = torus(1000, 500);
    assert_eq!(m.triangles.len(), 1_000_000);
    let r = check(&m);
    assert!(r.is_ok(), "{r}");
    assert_eq!(r.components.len(), 1);
    assert_eq!(r.components[0].genus, Some(1));
    assert_eq!(r.components[0].euler_characteristic, 0);
}

#[test]
fn a_torus_pushed_through_itself_is_caught() {
    // Move one vertex of a coarse torus through the opposite side of the tube.
    let mut m = torus(24, 12);
    let i = 5 * 12; // u = 5/24 turn, v = 0: outermost point of the tube
    let p = m.vertices[i];
    m.vertices[i] = Point3::new(p.x * 0.3, p.y * 0.3, p.z);
    let r = check(&m);
    assert!(!r.self_intersections.is_empty(), "{r}");
    assert!(r.boundary_edges.is_empty() && r.inconsistent_edges.is_empty());
}

#[test]
fn two_tetrahedra_sharing_a_vertex_make_it_non_manifold() {
    let v = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
        Point3::new(0.0, 0.0, 1.0),
        Point3::new(-1.0, 0.0, 0.0),
        Point3::new(0.0, -1.0, 0.0),
        Point3::new(0.0, 0.0, -1.0),
    ];
    // Tetrahedron 0,1,2,3 (outward) and its point reflection through vertex 0: 0,4,5,6.
    let tet = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
    let mut t: Vec<[u32; 3]> = tet.to_vec();
    t.extend(
        tet.iter()
            .map(|f| f.map(|i| if i == 0 { 0 } else { i + 3 })),
    );
    let m = TriMesh::new(v, t);
    let r = check(&m);
    assert!(r.boundary_edges.is_empty() && r.non_manifold_edges.is_empty());
    assert!(r.inconsistent_edges.is_empty());
    assert_eq!(r.non_manifold_vertices, vec![VertexId(0)]);
    assert_eq!(r.components.len(), 1);
    assert_eq!(r.components[0].genus, None);
    assert!(r.self_intersections.is_empty(), "{r}");
    assert!(!r.is_ok());
}
