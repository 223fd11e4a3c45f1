//! The slicer: sections of the shared sphere and of composite meshes, and the SLC 0 writer.

use delone::io::mesh_formats::read_mesh;
use delone::mesh::TriMesh;
use delone::mesh::slice::{SliceError, even_planes, slice_z, write_slc0};
use delone::predicates::{Point2, SegmentIntersection, segment_intersection};

fn sphere() -> TriMesh {
    read_mesh(format!(
        "{}/tests/data/meshes/sphere966.off",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn area(l: &[Point2]) -> f64 {
    (0..l.len())
        .map(|i| {
            let (a, b) = (l[i], l[(i + 1) % l.len()]);
            a.x * b.y - a.y * b.x
        })
        .sum::<f64>()
        / 2.0
}

/// Exact simplicity: non-adjacent edges disjoint, adjacent ones meet only at their vertex.
fn is_simple(l: &[Point2]) -> bool {
    let n = l.len();
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (l[i], l[(i + 1) % n]);
            let (c, d) = (l[j], l[(j + 1) % n]);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let s = segment_intersection(a, b, c, d);
            if !adjacent && s != SegmentIntersection::Disjoint {
                return false;
            }
        }
    }
    true
}

#[test]
fn each_plane_cuts_the_sphere_in_one_ccw_simple_contour() {
    let m = sphere();
    for z in [-9.3, -5.1, 0.37, 4.9, 9.4] {
        let loops = slice_z(&m, z).unwrap();
        assert_eq!(loops.len(), 1, "z = {z}");
        let l = &loops[0];
        assert!(l.len() >= 3);
        assert!(area(l) > 0.0, "z = {z}: counter-clockwise");
        assert!(is_simple(l), "z = {z}");
        let r = (100.0 - z * z).sqrt();
        for p in l {
            let d = (p.x * p.x + p.y * p.y).sqrt();
            assert!(
                d <= r + 1e-9 && d >= 0.9 * r,
                "z = {z}: point at {d}, circle {r}"
            );
        }
    }
    assert!(slice_z(&m, 10.5).unwrap().is_empty());
}

#[test]
fn even_planes_avoid_the_poles_and_all_cut() {
    let m = sphere();
    let planes = even_planes(&m, 7);
    assert_eq!(planes.len(), 7);
    assert!(planes.iter().all(|&z| z > -10.0 && z < 10.0));
    for z in planes {
        assert_eq!(slice_z(&m, z).unwrap().len(), 1);
    }
}

#[test]
fn automatic_planes_step_off_vertex_z_values() {
    let m = sphere();
    // 5 even planes of [-10, 10] would include z = 0, the equator's vertices.
    assert!(m.vertices.iter().any(|p| p.z == 0.0));
    let planes = even_planes(&m, 5);
    assert_eq!(planes.len(), 5);
    assert!(planes[2] != 0.0 && planes[2].abs() < 1.0, "{planes:?}");
    for z in planes {
        assert!(m.vertices.iter().all(|p| p.z != z));
        assert_eq!(slice_z(&m, z).unwrap().len(), 1);
    }
}

#[test]
fn a_plane_through_a_vertex_is_refused() {
    let m = sphere();
    let z = m.vertices[0].z;
    assert_eq!(
        slice_z(&m, z),
        Err(SliceError::VertexOnPlane { z, vertex: 0 })
    );
}

#[test]
fn a_hollow_sphere_gives_an_outer_ccw_and_an_inner_cw_contour() {
    let s = sphere();
    let mut inner = s.flipped();
    for p in &mut inner.vertices {
        p.x *= 0.5;
        p.y *= 0.5;
        p.z *= 0.5;
    }
    let mut m = s.clone();
    m.append(&inner);
    let loops = slice_z(&m, 1.3).unwrap();
    assert_eq!(loops.len(), 2);
    let mut areas: Vec<f64> = loops.iter().map(|l| area(l)).collect();
    areas.sort_by(f64::total_cmp);
    assert!(areas[0] < 0.0 && areas[1] > 0.0);
    assert!(areas[1] > -areas[0]);
}

#[test]
fn slc0_output_reads_back_exactly() {
    let m = sphere();
    let slices: Vec<(f64, Vec<Vec<Point2>>)> = [-3.3, 2.7]
        .iter()
        .map(|&z| (z, slice_z(&m, z).unwrap()))
        .collect();
    let mut out = Vec::new();
    write_slc0(&mut out, &slices).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("SLC 0"));
    assert_eq!(lines.next(), Some("S 2"));
    for (z, loops) in &slices {
        let head: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        assert_eq!(head[0], "v");
        assert_eq!(head[1].parse::<usize>().unwrap(), loops[0].len());
        assert_eq!(head[2], "z");
        assert_eq!(head[3].parse::<f64>().unwrap(), *z);
        assert_eq!(lines.next(), Some("{"));
        for p in &loops[0] {
            let xy: Vec<f64> = lines
                .next()
                .unwrap()
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            assert_eq!(xy, vec![p.x, p.y]);
        }
        assert_eq!(lines.next(), Some("}"));
    }
    assert_eq!(lines.next(), None);
}

/// A closed mesh from OFF text (the sweep's reproducers, session 10).
fn off(text: &str) -> TriMesh {
    delone::io::mesh_formats::parse_off(text).unwrap()
}

/// The automatic planes are never refused by the slicer and never repeat: an octahedron with
/// vertices at z = −0 (one) and +0 (others) gets a plane off both zeros (it got 0.0, which
/// then passes through the −0 vertex), and a bipyramid whose second plane lands on a vertex
/// and moves onto the next plane gets that plane once.
#[test]
fn even_planes_see_one_zero_and_do_not_repeat() {
    let octa = off(
        "OFF\n6 8 0\n1 0 0\n0 1 0\n-1 0 -0.0\n0 -1 0\n0 0 1\n0 0 -1\n\
                    3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n3 1 0 5\n3 2 1 5\n3 3 2 5\n3 0 3 5\n",
    );
    let planes = even_planes(&octa, 1);
    assert_eq!(planes.len(), 1);
    assert!(planes[0] != 0.0, "{planes:?}");
    for &z in &planes {
        assert!(slice_z(&octa, z).is_ok(), "plane {z} refused");
    }
    let bipyramid = off("OFF\n6 8 0\n1 0 1\n0 1 1\n-1 0 1\n0 -1 1\n0 0 3\n0 0 0\n\
                         3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n3 1 0 5\n3 2 1 5\n3 3 2 5\n3 0 3 5\n");
    let planes = even_planes(&bipyramid, 2);
    assert!(planes.windows(2).all(|w| w[0] < w[1]), "{planes:?}");
    for &z in &planes {
        assert!(slice_z(&bipyramid, z).is_ok(), "plane {z} refused");
    }
}

/// A cube of side 2 whose faces are 2 × 2 grids of squares (each cut in two triangles),
/// outward, turned by 90° about the x axis with f64's cos(π/2) = 6.1e-17: vertices that
/// should share a z value (the middle row of the grids, z = 0) now differ by about 1e-17.
fn turned_grid_cube() -> TriMesh {
    use delone::predicates::Point3;
    use std::collections::HashMap;
    let mut index: HashMap<[i32; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let (c, s) = (
        std::f64::consts::FRAC_PI_2.cos(),
        std::f64::consts::FRAC_PI_2.sin(),
    );
    assert!(c != 0.0);
    let mut vertex = |p: [i32; 3], vertices: &mut Vec<Point3>| {
        *index.entry(p).or_insert_with(|| {
            let (x, y, z) = (p[0] as f64, p[1] as f64, p[2] as f64);
            vertices.push(Point3::new(x, c * y - s * z, s * y + c * z));
            (vertices.len() - 1) as u32
        })
    };
    for axis in 0..3 {
        for sign in [-1, 1] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            for i in -1..1 {
                for j in -1..1 {
                    let corner = |di: i32, dj: i32| {
                        let mut p = [0; 3];
                        p[axis] = sign;
                        p[u] = i + di;
                        p[v] = j + dj;
                        p
                    };
                    // (u, v, axis) is a right-handed frame, so (0,0) (1,0) (1,1) turns about
                    // +axis: outward on the + face, reversed on the − face.
                    let mut quad = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                    if sign < 0 {
                        quad.reverse();
                    }
                    let q = quad.map(|p| vertex(p, &mut vertices));
                    triangles.push([q[0], q[1], q[2]]);
                    triangles.push([q[0], q[2], q[3]]);
                }
            }
        }
    }
    TriMesh::new(vertices, triangles)
}

/// The automatic planes keep clear of vertices that are not on them but within rounding of
/// them: a plane between z = 0 and z = 6e-17 (where the former rule, "move off a vertex to the
/// midpoint to the next vertex z value", put the middle plane of this cube) cuts the edges
/// from a vertex at z = 0 to the row above at points that round to that vertex, and the
/// reader refuses the repeated points; every automatic plane slices into contours that read
/// back.
#[test]
fn automatic_planes_keep_clear_of_vertices_within_rounding() {
    use delone::io::read::{Format, ReadOptions, read_contours_from_bytes};
    let m = turned_grid_cube();
    assert!(m.signed_volume() > 7.99 && m.signed_volume() < 8.01);
    let mut zs: Vec<f64> = m.vertices.iter().map(|p| p.z).collect();
    zs.sort_by(f64::total_cmp);
    zs.dedup();
    let near_zero: Vec<f64> = zs.iter().copied().filter(|z| z.abs() < 1e-9).collect();
    assert!(near_zero.len() >= 2, "{near_zero:?}");
    let reads_back = |z: f64| {
        let loops = slice_z(&m, z).unwrap();
        let mut buf = Vec::new();
        write_slc0(&mut buf, &[(z, loops)]).unwrap();
        read_contours_from_bytes(&buf, Format::Slc, &ReadOptions::default()).is_ok()
    };
    let between = 0.5 * (near_zero[0] + near_zero[1]);
    assert!(
        !reads_back(between),
        "the plane z = {between} should give repeated points"
    );
    for n in [1, 3, 7, 45] {
        let planes = even_planes(&m, n);
        assert_eq!(planes.len(), n, "{planes:?}");
        for &z in &planes {
            assert!(reads_back(z), "{n} planes: z = {z} does not read back");
            // Clear of the vertices by more than rounding: a quarter of the largest clearance
            // within z ± s/8 (spacing s = 2 / (n + 1)), which is s/8 here since the vertex
            // rows are one apart.
            let clearance = zs
                .iter()
                .map(|v| (v - z).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                clearance > 0.5 / (n + 1) as f64 / 8.0,
                "{n} planes: z = {z}"
            );
        }
    }
}

/// A plane that cuts well is not moved: a bipyramid (apexes at z = 0 and 4, equator at
/// z = 2.0004) gets, at 3 planes, exactly z = 1, 2, 3 (the formula's values, computed here),
/// though the plane z = 2 passes 0.0004 from the equator's vertices (session 15's rule moved it
/// to the largest clearance; on the bunny at 20 planes that moved a plane off an ear's edge).
#[test]
fn planes_that_cut_well_are_not_moved() {
    let m = off(
        "OFF\n6 8 0\n1 0 2.0004\n0 1 2.0004\n-1 0 2.0004\n0 -1 2.0004\n0 0 4\n0 0 0\n\
                 3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n3 1 0 5\n3 2 1 5\n3 3 2 5\n3 0 3 5\n",
    );
    let want: Vec<f64> = (1..=3).map(|k| k as f64 * 4.0 / 4.0).collect();
    assert_eq!(even_planes(&m, 3), want);
}
