//! Helpers shared by the ISM tests: fixture readers (small, test-only, until the crate's
//! readers land), mesh checks through `mesh::check`, distances.
#![allow(dead_code)]

use delone::contour::{CrossSections, PlanarContour, Plane, Section, SourceRef};
use delone::ism::slice::slice_mesh;
use delone::mesh::TriMesh;
use delone::predicates::Point3;
use delone::mesh::check::{MeshReport, check};
use std::path::{Path, PathBuf};

pub fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ism").join(rel)
}

/// Minimal SLC 1 reader for the fixtures of tests/data/ism (the crate's reader belongs to `io`).
pub fn read_slc1(path: &Path) -> CrossSections {
    let text = std::fs::read_to_string(path).expect("fixture");
    let mut sections = Vec::new();
    let mut origin = Point3::default();
    let mut normal = Point3::default();
    let mut cur: Option<Vec<Point3>> = None;
    let mut contours: Vec<PlanarContour> = Vec::new();
    let mut index = 0;
    let flush = |contours: &mut Vec<PlanarContour>, sections: &mut Vec<Section>, o, n| {
        if !contours.is_empty() {
            sections.push(Section {
                plane: Plane {
                    origin: o,
                    normal: n,
                },
                contours: std::mem::take(contours),
            });
        }
    };
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| t[i].parse::<f64>().unwrap();
        match t.first().copied() {
            None => {}
            Some("SLC") | Some("S") => {}
            Some("v") => flush(&mut contours, &mut sections, origin, normal),
            Some("o") => origin = Point3::new(num(1), num(2), num(3)),
            Some("n") => normal = Point3::new(num(1), num(2), num(3)),
            Some("{") => cur = Some(Vec::new()),
            Some("}") => {
                contours.push(PlanarContour {
                    plane: Plane { origin, normal },
                    points: cur.take().unwrap(),
                    source: SourceRef {
                        file: Some(path.to_path_buf()),
                        line: None,
                        contour_index: index,
                    },
                });
                index += 1;
            }
            Some(_) => cur
                .as_mut()
                .unwrap()
                .push(Point3::new(num(0), num(1), num(2))),
        }
    }
    flush(&mut contours, &mut sections, origin, normal);
    CrossSections { sections }
}

/// Minimal OFF / OBJ readers (triangles only) for the shared meshes.
pub fn read_mesh(path: &Path) -> TriMesh {
    let text = std::fs::read_to_string(path).expect("mesh");
    let mut m = TriMesh::default();
    if path.extension().and_then(|e| e.to_str()) == Some("obj") {
        for line in text.lines() {
            let t: Vec<&str> = line.split_whitespace().collect();
            match t.first().copied() {
                Some("v") => m.vertices.push(Point3::new(
                    t[1].parse().unwrap(),
                    t[2].parse().unwrap(),
                    t[3].parse().unwrap(),
                )),
                Some("f") => {
                    let idx: Vec<u32> = t[1..]
                        .iter()
                        .map(|s| s.split('/').next().unwrap().parse::<u32>().unwrap() - 1)
                        .collect();
                    for k in 1..idx.len() - 1 {
                        m.triangles.push([idx[0], idx[k], idx[k + 1]]);
                    }
                }
                _ => {}
            }
        }
        return m;
    }
    let mut toks = text
        .lines()
        .map(|l| l.split('#').next().unwrap())
        .flat_map(|l| l.split_whitespace())
        .skip(1);
    let mut next = || toks.next().unwrap();
    let nv: usize = next().parse().unwrap();
    let nf: usize = next().parse().unwrap();
    let _ne: usize = next().parse().unwrap();
    for _ in 0..nv {
        let x = next().parse().unwrap();
        let y = next().parse().unwrap();
        let z = next().parse().unwrap();
        m.vertices.push(Point3::new(x, y, z));
    }
    for _ in 0..nf {
        let k: usize = next().parse().unwrap();
        let idx: Vec<u32> = (0..k).map(|_| next().parse().unwrap()).collect();
        for j in 1..k - 1 {
            m.triangles.push([idx[0], idx[j], idx[j + 1]]);
        }
    }
    m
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
        let t = if l2 > 0.0 { (dot(ap, ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
        let q = [a.x + t * ab[0] - p.x, a.y + t * ab[1] - p.y, a.z + t * ab[2] - p.z];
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
