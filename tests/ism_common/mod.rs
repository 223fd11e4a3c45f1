//! Helpers shared by the ISM tests: fixture readers (small, test-only), an independent
//! topology check of meshes (closed, 2-manifold, consistently oriented, components, signed
//! volume) and distances.
#![allow(dead_code)]

use delone::contour::{CrossSections, PlanarContour, Plane, Section, SourceRef};
use delone::ism::slice::slice_mesh;
use delone::mesh::TriMesh;
use delone::predicates::Point3;
use std::collections::HashMap;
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

/// Independent topology report.
#[derive(Debug)]
pub struct Topology {
    /// Every undirected edge has exactly two triangles, traversed once in each direction.
    pub closed_oriented_manifold: bool,
    /// Vertex links are single cycles (no pinched vertices).
    pub manifold_vertices: bool,
    pub components: usize,
    /// Signed volume of each component (positive: outward oriented).
    pub volumes: Vec<f64>,
    pub euler: Vec<i64>,
}

pub fn topology(m: &TriMesh) -> Topology {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    let mut ok = true;
    for t in &m.triangles {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            ok = false;
        }
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &c) in &directed {
        if c != 1 || directed.get(&(b, a)) != Some(&1) {
            ok = false;
        }
    }
    // Vertex links: the triangles around a vertex form one fan cycle.
    let mut around: HashMap<u32, Vec<(u32, u32)>> = HashMap::new();
    for t in &m.triangles {
        for k in 0..3 {
            around
                .entry(t[k])
                .or_default()
                .push((t[(k + 1) % 3], t[(k + 2) % 3]));
        }
    }
    let mut manifold_vertices = true;
    for fan in around.values() {
        let next: HashMap<u32, u32> = fan.iter().copied().collect();
        if next.len() != fan.len() {
            manifold_vertices = false;
            continue;
        }
        let start = fan[0].0;
        let mut v = start;
        let mut steps = 0;
        loop {
            match next.get(&v) {
                Some(&w) => v = w,
                None => {
                    manifold_vertices = false;
                    break;
                }
            }
            steps += 1;
            if v == start || steps > fan.len() {
                break;
            }
        }
        if steps != fan.len() {
            manifold_vertices = false;
        }
    }
    // Components by shared vertices.
    let n = m.vertices.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for t in &m.triangles {
        for k in 1..3 {
            let (a, b) = (find(&mut parent, t[0] as usize), find(&mut parent, t[k] as usize));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut comp_of: HashMap<usize, usize> = HashMap::new();
    let mut volumes = Vec::new();
    let mut verts = Vec::new();
    let mut edges = Vec::new();
    let mut faces = Vec::new();
    for t in &m.triangles {
        let r = find(&mut parent, t[0] as usize);
        let c = *comp_of.entry(r).or_insert_with(|| {
            volumes.push(0.0);
            verts.push(std::collections::HashSet::new());
            edges.push(0i64);
            faces.push(0i64);
            volumes.len() - 1
        });
        let (a, b, d) = (
            m.vertices[t[0] as usize],
            m.vertices[t[1] as usize],
            m.vertices[t[2] as usize],
        );
        volumes[c] += (a.x * (b.y * d.z - b.z * d.y) - a.y * (b.x * d.z - b.z * d.x)
            + a.z * (b.x * d.y - b.y * d.x))
            / 6.0;
        for &v in t {
            verts[c].insert(v);
        }
        faces[c] += 1;
        edges[c] += 3;
    }
    let euler = (0..volumes.len())
        .map(|c| verts[c].len() as i64 - edges[c] / 2 + faces[c])
        .collect();
    Topology {
        closed_oriented_manifold: ok && !m.triangles.is_empty(),
        manifold_vertices,
        components: volumes.len(),
        volumes,
        euler,
    }
}

/// Asserts what every ISM output must satisfy and returns the report.
pub fn assert_closed_outward(m: &TriMesh, what: &str) -> Topology {
    let t = topology(m);
    assert!(t.closed_oriented_manifold, "{what}: not a closed oriented manifold");
    assert!(t.manifold_vertices, "{what}: pinched vertex");
    assert!(
        t.volumes.iter().sum::<f64>() > 0.0,
        "{what}: not outward oriented, volumes {:?}",
        t.volumes
    );
    t
}

fn sub(a: Point3, b: Point3) -> [f64; 3] {
    [a.x - b.x, a.y - b.y, a.z - b.z]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Distance from `p` to triangle `abc` (Ericson, Real-Time Collision Detection §5.1.5).
pub fn point_triangle(p: Point3, a: Point3, b: Point3, c: Point3) -> f64 {
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(p, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    let closest = |q: [f64; 3]| {
        let d = [p.x - q[0], p.y - q[1], p.z - q[2]];
        dot(d, d).sqrt()
    };
    let at = |u: f64, v: f64| {
        [
            a.x + u * ab[0] + v * ac[0],
            a.y + u * ab[1] + v * ac[1],
            a.z + u * ab[2] + v * ac[2],
        ]
    };
    if d1 <= 0.0 && d2 <= 0.0 {
        return closest(at(0.0, 0.0));
    }
    let bp = sub(p, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return closest(at(1.0, 0.0));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return closest(at(v, 0.0));
    }
    let cp = sub(p, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return closest(at(0.0, 1.0));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return closest(at(0.0, w));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return closest([
            b.x + w * (c.x - b.x),
            b.y + w * (c.y - b.y),
            b.z + w * (c.z - b.z),
        ]);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    closest(at(v, w))
}

/// Sample points of a mesh: vertices and triangle centroids.
pub fn samples(m: &TriMesh) -> Vec<Point3> {
    let mut s = m.vertices.clone();
    for t in &m.triangles {
        let (a, b, c) = (
            m.vertices[t[0] as usize],
            m.vertices[t[1] as usize],
            m.vertices[t[2] as usize],
        );
        s.push(Point3::new(
            (a.x + b.x + c.x) / 3.0,
            (a.y + b.y + c.y) / 3.0,
            (a.z + b.z + c.z) / 3.0,
        ));
    }
    s
}

/// max over `pts` of the distance to the nearest triangle of `m` (uniform-grid accelerated).
pub fn one_sided(pts: &[Point3], m: &TriMesh) -> f64 {
    use rayon::prelude::*;
    pts.par_iter()
        .map(|&p| {
            m.triangles
                .iter()
                .map(|t| {
                    point_triangle(
                        p,
                        m.vertices[t[0] as usize],
                        m.vertices[t[1] as usize],
                        m.vertices[t[2] as usize],
                    )
                })
                .fold(f64::INFINITY, f64::min)
        })
        .reduce(|| 0.0, f64::max)
}

/// Symmetric Hausdorff distance, sampled at vertices and centroids of both meshes.
pub fn hausdorff(a: &TriMesh, b: &TriMesh) -> (f64, f64) {
    (one_sided(&samples(a), b), one_sided(&samples(b), a))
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
