//! Checks shared by the PSM tests.

#![allow(dead_code)]

use delone::contour::ContourStack;
use delone::predicates::{Point2, Point3};
use delone::psm::Reconstruction;
use delone::psm::level::point_in_polygon;
use std::collections::{HashMap, HashSet};

/// Bit patterns with −0 read as +0 (the same point).
fn key(p: Point3) -> (u64, u64, u64) {
    (
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    )
}

/// The shells' genera, sorted, are `want` (sorted).
pub fn assert_genus(r: &Reconstruction, want: &[i64]) {
    let mut got: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    got.sort_unstable();
    let mut w = want.to_vec();
    w.sort_unstable();
    assert_eq!(got, w, "shell genera; stats: {:?}", r.stats.shells);
}

/// Every input contour vertex is a mesh vertex.
pub fn check_input_vertices(stack: &ContourStack, r: &Reconstruction) {
    let index: HashSet<(u64, u64, u64)> = r.mesh.vertices.iter().map(|&p| key(p)).collect();
    for l in &stack.levels {
        for c in &l.contours {
            for p in &c.points {
                assert!(
                    index.contains(&key(p.lift(l.z))),
                    "input vertex {p:?} at z = {} missing",
                    l.z
                );
            }
        }
    }
}

/// Every input contour vertex is a mesh vertex; every refined contour edge is a mesh edge; every
/// other mesh edge lying on an input plane has its midpoint strictly inside the material.
pub fn check_cross_sections(stack: &ContourStack, r: &Reconstruction) {
    let mesh = &r.mesh;
    let index: HashMap<(u64, u64, u64), u32> = mesh
        .vertices
        .iter()
        .enumerate()
        .map(|(i, &p)| (key(p), i as u32))
        .collect();
    for l in &stack.levels {
        for c in &l.contours {
            for p in &c.points {
                assert!(
                    index.contains_key(&key(p.lift(l.z))),
                    "input vertex {p:?} at z = {} missing",
                    l.z
                );
            }
        }
    }
    let mut edges: HashSet<(u32, u32)> = HashSet::new();
    for f in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            edges.insert((a.min(b), a.max(b)));
        }
    }
    for lv in &r.levels {
        let mut cedges = HashSet::new();
        let polys: Vec<Vec<Point2>> = lv
            .contours
            .iter()
            .map(|c| c.iter().map(|&v| lv.points[v as usize]).collect())
            .collect();
        for c in &lv.contours {
            for k in 0..c.len() {
                let pa = lv.points[c[k] as usize].lift(lv.z);
                let pb = lv.points[c[(k + 1) % c.len()] as usize].lift(lv.z);
                let (a, b) = (index[&key(pa)], index[&key(pb)]);
                assert!(
                    edges.contains(&(a.min(b), a.max(b))),
                    "contour edge {pa:?}-{pb:?} is not a mesh edge"
                );
                cedges.insert((a.min(b), a.max(b)));
            }
        }
        for &(a, b) in &edges {
            let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
            if pa.z != lv.z || pb.z != lv.z || cedges.contains(&(a, b)) {
                continue;
            }
            let m = Point2::new(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y));
            let depth = polys
                .iter()
                .filter(|p| point_in_polygon(m, p) == Some(true))
                .count();
            assert!(
                depth % 2 == 1,
                "mesh edge {pa:?}-{pb:?} on plane z = {} lies outside the contours",
                lv.z
            );
        }
    }
}
