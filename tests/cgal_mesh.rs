//! Our mesh checker (`delone::mesh::check`) against CGAL's Polygon_mesh_processing on the same
//! meshes: the shared test meshes (bunny, sphere, knot; `tests/data/meshes`) and broken versions
//! of them (a removed face, a flipped face, a duplicated face, the whole mesh inverted, two
//! intersecting spheres, two disjoint ones). Verdicts compared: closed, 2-manifold,
//! consistently oriented, outward, self-intersecting, volume; and the approximate Hausdorff
//! distance against CGAL's.
#![cfg(feature = "cgal")]

mod common;

use common::read_test_mesh;
use delone::mesh::{MeshReport, TriMesh, check};
use delone::predicates::Point3;
use delone::reference::{self, MeshProperties};

/// What both checkers must agree on, as far as CGAL defines it.
fn compare(name: &str, mesh: &TriMesh) -> (MeshReport, MeshProperties) {
    let ours = check(mesh);
    let cgal = reference::mesh_properties(mesh).expect("CGAL mesh properties");
    let manifold = ours.non_manifold_edges.is_empty()
        && ours.non_manifold_vertices.is_empty()
        && ours.duplicate_faces.is_empty()
        && ours.repeated_vertex_faces.is_empty();
    assert_eq!(
        manifold, cgal.orientable_manifold,
        "{name}: 2-manifold: ours {manifold}, CGAL {cgal:?}"
    );
    let consistent = manifold && ours.inconsistent_edges.is_empty();
    assert_eq!(
        consistent, cgal.is_polygon_mesh,
        "{name}: consistently oriented manifold: ours {consistent}, CGAL {cgal:?}"
    );
    if let Some(closed) = cgal.closed {
        assert_eq!(
            ours.boundary_edges.is_empty(),
            closed,
            "{name}: closed: ours {} boundary edges, CGAL {cgal:?}",
            ours.boundary_edges.len()
        );
    }
    if let Some(si) = cgal.self_intersects {
        assert_eq!(
            !ours.self_intersections.is_empty(),
            si,
            "{name}: self-intersecting: ours {} pairs, CGAL {si}",
            ours.self_intersections.len()
        );
    }
    // Outward orientation is only meaningful for a closed, consistently oriented surface that
    // does not cross itself (both libraries document this precondition).
    if let (Some(out), Some(false)) = (cgal.outward, cgal.self_intersects) {
        assert_eq!(
            ours.outward, out,
            "{name}: outward: ours {}, CGAL {out}",
            ours.outward
        );
    }
    if let Some(v) = cgal.volume {
        let tol = 1e-9 * v.abs().max(1e-12);
        assert!(
            (ours.signed_volume - v).abs() <= tol,
            "{name}: volume ours {} CGAL {v}",
            ours.signed_volume
        );
    }
    (ours, cgal)
}

fn meshes() -> Vec<(&'static str, TriMesh)> {
    ["bunny.obj", "sphere966.off", "knot1.off"]
        .into_iter()
        .map(|n| (n, read_test_mesh(n)))
        .collect()
}

#[test]
fn shared_meshes_are_valid_for_both() {
    for (name, m) in meshes() {
        let (ours, cgal) = compare(name, &m);
        assert!(ours.is_ok(), "{name}: ours: {:?}", ours.defects());
        assert_eq!(
            (
                cgal.is_polygon_mesh,
                cgal.closed,
                cgal.outward,
                cgal.self_intersects
            ),
            (true, Some(true), Some(true), Some(false)),
            "{name}: CGAL"
        );
        assert!(cgal.volume.unwrap() > 0.0);
    }
}

#[test]
fn removed_face() {
    for (name, mut m) in meshes() {
        m.triangles.remove(m.triangles.len() / 2);
        let (ours, cgal) = compare(name, &m);
        assert!(!ours.is_ok());
        assert_eq!(cgal.closed, Some(false), "{name}");
        assert_eq!(ours.boundary_edges.len(), 3, "{name}");
    }
}

#[test]
fn flipped_face() {
    for (name, mut m) in meshes() {
        m.triangles[7].swap(0, 1);
        let (ours, cgal) = compare(name, &m);
        assert!(!ours.is_ok());
        assert!(
            !cgal.is_polygon_mesh && cgal.orientable_manifold,
            "{name}: {cgal:?}"
        );
        assert_eq!(ours.inconsistent_edges.len(), 3, "{name}");
    }
}

#[test]
fn duplicated_face() {
    for (name, mut m) in meshes() {
        let t = m.triangles[11];
        m.triangles.push(t);
        let (ours, cgal) = compare(name, &m);
        assert!(!ours.is_ok());
        assert!(!cgal.orientable_manifold, "{name}: {cgal:?}");
        assert_eq!(ours.duplicate_faces.len(), 1, "{name}");
    }
}

#[test]
fn inverted_mesh_is_not_outward() {
    for (name, m) in meshes() {
        let (ours, cgal) = compare(name, &m.flipped());
        assert_eq!(cgal.outward, Some(false), "{name}");
        assert!(!ours.outward && !ours.is_ok(), "{name}");
        assert!(cgal.volume.unwrap() < 0.0);
    }
}

fn translated(m: &TriMesh, dx: f64) -> TriMesh {
    let mut t = m.clone();
    for v in &mut t.vertices {
        *v = Point3::new(v.x + dx, v.y, v.z);
    }
    t
}

/// Half the x-extent of a mesh.
fn half_width(m: &TriMesh) -> f64 {
    let (lo, hi) = m
        .vertices
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.x), hi.max(v.x))
        });
    (hi - lo) / 2.0
}

#[test]
fn two_spheres_intersecting_and_disjoint() {
    let s = read_test_mesh("sphere966.off");
    let r = half_width(&s);
    let mut two = s.clone();
    two.append(&translated(&s, r));
    let (ours, cgal) = compare("two intersecting spheres", &two);
    assert_eq!(cgal.self_intersects, Some(true));
    assert!(!ours.self_intersections.is_empty() && !ours.is_ok());
    let mut apart = s.clone();
    apart.append(&translated(&s, 3.0 * r));
    let (ours, cgal) = compare("two disjoint spheres", &apart);
    assert_eq!(cgal.self_intersects, Some(false));
    assert_eq!(cgal.outward, Some(true));
    assert!(ours.is_ok(), "{:?}", ours.defects());
    // One inside the other, the inner one inverted: a closed shell with a cavity.
    let inner = {
        let mut t = s.flipped();
        let c = s
            .vertices
            .iter()
            .fold([0.0; 3], |a, v| [a[0] + v.x, a[1] + v.y, a[2] + v.z]);
        let n = s.vertices.len() as f64;
        let c = c.map(|x| x / n);
        for v in &mut t.vertices {
            *v = Point3::new(
                c[0] + (v.x - c[0]) * 0.5,
                c[1] + (v.y - c[1]) * 0.5,
                c[2] + (v.z - c[2]) * 0.5,
            );
        }
        t
    };
    let mut shell = s.clone();
    shell.append(&inner);
    let (ours, cgal) = compare("shell with cavity", &shell);
    assert_eq!(cgal.outward, Some(true));
    assert!(ours.is_ok(), "{:?}", ours.defects());
}

#[test]
fn hausdorff_distance_agrees_with_cgal() {
    for (name, m) in meshes() {
        let d = half_width(&m) * 0.01;
        let moved = translated(&m, d);
        let ours = delone::mesh::hausdorff(&m, &moved, 20_000).max();
        let cgal = reference::hausdorff(&m, &moved, 20_000, 1).expect("CGAL hausdorff");
        // Both are approximations from below of the true distance, which is at most d.
        assert!(
            cgal <= d * (1.0 + 1e-9) && ours <= d * (1.0 + 1e-9),
            "{name}: {ours} {cgal} {d}"
        );
        assert!(
            (ours - cgal).abs() <= 0.1 * d,
            "{name}: ours {ours}, CGAL {cgal} (translation {d})"
        );
        // Identical meshes are at distance zero for both (up to the rounding of CGAL's sample
        // points on the faces).
        assert!(delone::mesh::hausdorff(&m, &m, 1000).max() <= 1e-9 * d);
        assert!(reference::hausdorff(&m, &m, 1000, 1).unwrap() <= 1e-9 * d);
    }
}
