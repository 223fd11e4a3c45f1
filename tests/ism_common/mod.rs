//! Helpers shared by the ISM tests: fixtures through the crate's readers, mesh checks through
//! `mesh::check`, distances.
#![allow(dead_code)]

use delone::contour::{CrossSections, PlanarContour, Plane, Section, SourceRef};
use delone::io::read::{ReadOptions, read_contours};
use delone::ism::slice::slice_mesh;
use delone::mesh::TriMesh;
use delone::mesh::check::{MeshReport, check};
use delone::predicates::Point3;
use std::path::{Path, PathBuf};

pub fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ism")
        .join(rel)
}

/// Reads a contour fixture with the crate's reader (validated, oriented).
pub fn read_slc1(path: &Path) -> CrossSections {
    read_contours(path, &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .sections
}

/// Reads a mesh with the crate's reader.
pub fn read_mesh(path: &Path) -> TriMesh {
    delone::io::mesh_formats::read_mesh(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// What every ISM output must satisfy, by the crate's checker (`mesh::check`): closed,
/// 2-manifold, consistently and outward oriented, no self-intersection, no zero-area face.
pub fn assert_checked(m: &TriMesh, what: &str) -> MeshReport {
    let r = check(m);
    assert!(r.is_ok(), "{what}: mesh check failed: {:?}", r.defects());
    r
}

/// Signed volumes of the components, largest magnitude first.
pub fn volumes(r: &MeshReport) -> Vec<f64> {
    let mut v: Vec<f64> = r.components.iter().map(|c| c.signed_volume).collect();
    v.sort_by(|a, b| b.abs().total_cmp(&a.abs()));
    v
}

/// Symmetric Hausdorff distance (the crate's sampler, `extra` area-weighted samples per side).
pub fn hausdorff(a: &TriMesh, b: &TriMesh) -> (f64, f64) {
    let h = delone::mesh::hausdorff(a, b, 20_000);
    (h.a_to_b, h.b_to_a)
}

fn sub(a: Point3, b: Point3) -> [f64; 3] {
    [a.x - b.x, a.y - b.y, a.z - b.z]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn bbox_diag(m: &TriMesh) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &m.vertices {
        for (k, v) in [p.x, p.y, p.z].into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt()
}

/// Planes normal to each axis at `fractions` of the mesh's extent.
pub fn axis_planes(m: &TriMesh, per_axis: [&[f64]; 3]) -> Vec<Plane> {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &m.vertices {
        for (k, v) in [p.x, p.y, p.z].into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    let mut planes = Vec::new();
    for axis in 0..3 {
        for &f in per_axis[axis] {
            let c = lo[axis] + f * (hi[axis] - lo[axis]);
            let mut o = [0.0; 3];
            o[axis] = c;
            let mut n = [0.0; 3];
            n[axis] = 1.0;
            planes.push(Plane {
                origin: Point3::new(o[0], o[1], o[2]),
                normal: Point3::new(n[0], n[1], n[2]),
            });
        }
    }
    planes
}

/// Cuts `m` with each plane into cross-sections (one section per plane).
pub fn cut(m: &TriMesh, planes: &[Plane]) -> CrossSections {
    let mut sections = Vec::new();
    let mut index = 0;
    for &plane in planes {
        let loops = slice_mesh(m, &plane).expect("closed mesh slices into loops");
        let contours: Vec<PlanarContour> = loops
            .into_iter()
            .filter(|l| l.len() >= 3)
            .map(|points| {
                index += 1;
                PlanarContour {
                    plane,
                    points,
                    source: SourceRef {
                        file: None,
                        line: None,
                        contour_index: index - 1,
                    },
                }
            })
            .collect();
        if !contours.is_empty() {
            sections.push(Section { plane, contours });
        }
    }
    CrossSections { sections }
}

/// Distance from each input contour vertex to the nearest point of the polylines `loops`.
pub fn polyline_distance(input: &[Point3], loops: &[Vec<Point3>]) -> f64 {
    let seg = |p: Point3, a: Point3, b: Point3| {
        let ab = sub(b, a);
        let ap = sub(p, a);
        let l2 = dot(ab, ab);
        let t = if l2 > 0.0 {
            (dot(ap, ab) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [
            a.x + t * ab[0] - p.x,
            a.y + t * ab[1] - p.y,
            a.z + t * ab[2] - p.z,
        ];
        dot(q, q).sqrt()
    };
    input
        .iter()
        .map(|&p| {
            loops
                .iter()
                .flat_map(|l| (0..l.len()).map(move |i| (l[i], l[(i + 1) % l.len()])))
                .map(|(a, b)| seg(p, a, b))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// Data extent: largest side of the contours' bounding box.
pub fn extent(cs: &CrossSections) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for s in &cs.sections {
        for c in &s.contours {
            for p in &c.points {
                for (k, v) in [p.x, p.y, p.z].into_iter().enumerate() {
                    lo[k] = lo[k].min(v);
                    hi[k] = hi[k].max(v);
                }
            }
        }
    }
    (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
}

pub fn count_points(cs: &CrossSections) -> (usize, usize) {
    let contours = cs.sections.iter().map(|s| s.contours.len()).sum();
    let points = cs
        .sections
        .iter()
        .flat_map(|s| &s.contours)
        .map(|c| c.points.len())
        .sum();
    (contours, points)
}

/// What the constraint filters did, for the test output (nothing is dropped silently).
pub fn filter_summary(c: &delone::ism::constraints::ConstraintSet) -> String {
    format!(
        "{} constraints from {} vertices: {} exact duplicates merged, crowding {} points in {} \
         groups, min-spacing {} points in {} groups merged and {} margins dropped, {} margins \
         not placed",
        c.constraints.len(),
        c.input_vertices,
        c.duplicate_points,
        c.crowding_points,
        c.crowding_groups,
        c.spacing_points,
        c.spacing_groups,
        c.spacing_dropped,
        c.dropped_margins
    )
}
