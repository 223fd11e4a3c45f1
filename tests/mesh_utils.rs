//! Utilities the PSM/ISM tests use: volume, bounding box, Hausdorff distance, exact welding.

use delone::io::mesh_formats::read_mesh;
use delone::mesh::{TriMesh, check, hausdorff};
use delone::predicates::Point3;

fn sphere() -> TriMesh {
    read_mesh(format!(
        "{}/tests/data/meshes/sphere966.off",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn sphere_volume_and_box() {
    let m = sphere();
    let b = m.bounding_box().unwrap();
    assert_eq!(b.min, [-10.0, -10.0, -10.0]);
    assert_eq!(b.max, [10.0, 10.0, 10.0]);
    // An inscribed polyhedron: a little less than the ball's 4/3 π 10³ ≈ 4188.79.
    let ball = 4.0 / 3.0 * std::f64::consts::PI * 1000.0;
    let v = m.volume();
    assert!(v < ball && v > 0.98 * ball, "{v}");
    assert_eq!(m.flipped().signed_volume(), -m.signed_volume());
}

#[test]
fn hausdorff_of_a_scaled_copy_is_about_the_radius_difference() {
    let m = sphere();
    let mut big = m.clone();
    for p in &mut big.vertices {
        *p = Point3::new(p.x * 1.1, p.y * 1.1, p.z * 1.1);
    }
    let h = hausdorff(&m, &big, 20_000);
    // Vertices of the big sphere are at 11 from the centre; the small one's faces are within
    // [9.8, 10] of it, so the distance lies in [1, 1.25].
    assert!(h.max() >= 1.0 && h.max() <= 1.25, "{h:?}");
    assert!(h.b_to_a >= h.a_to_b);
    assert!(hausdorff(&m, &m, 1000).max() < 1e-12);
}

#[test]
fn welding_a_face_soup_restores_the_closed_mesh() {
    let m = sphere();
    let mut soup = TriMesh::default();
    for t in &m.triangles {
        let base = soup.vertices.len() as u32;
        for &i in t {
            soup.vertices.push(m.vertices[i as usize]);
        }
        soup.triangles.push([base, base + 1, base + 2]);
    }
    assert!(!check(&soup).is_ok());
    soup.weld_exact();
    let r = check(&soup);
    assert!(r.is_ok(), "{r}");
    assert_eq!(soup.vertices.len(), 926);
}
