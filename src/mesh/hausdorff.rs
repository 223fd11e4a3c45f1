//! Approximate symmetric Hausdorff distance between two meshes (a measurement for tests of the
//! PSM and ISM, not a decision: plain f64).
//!
//! Each one-sided distance `h(A, B) = max over samples p of A of dist(p, B)` samples every
//! vertex of A, every face centroid and edge midpoint, and `extra` further points spread over
//! A's faces in proportion to their area (deterministic pseudo-random barycentric samples);
//! `dist(p, B)` is the exact-in-f64 point–triangle distance to the nearest face of B, found
//! through a BVH. The result under-estimates the true Hausdorff distance by at most the sample
//! spacing.

use super::bvh::Bvh;
use super::{Aabb, TriMesh, dot, sub};
use crate::predicates::Point3;
use rayon::prelude::*;

/// Both one-sided distances and their maximum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HausdorffDistance {
    /// max over samples of `a` of the distance to `b`.
    pub a_to_b: f64,
    /// max over samples of `b` of the distance to `a`.
    pub b_to_a: f64,
}

impl HausdorffDistance {
    /// The symmetric distance.
    pub fn max(&self) -> f64 {
        self.a_to_b.max(self.b_to_a)
    }
}

/// Symmetric approximate Hausdorff distance with about `extra` area-weighted samples per side
/// on top of vertices, centroids and edge midpoints. Faces with an index out of range are
/// ignored; an empty mesh is at infinite distance from a non-empty one.
pub fn hausdorff(a: &TriMesh, b: &TriMesh, extra: usize) -> HausdorffDistance {
    HausdorffDistance {
        a_to_b: one_sided(a, b, extra),
        b_to_a: one_sided(b, a, extra),
    }
}

/// `max over samples p of a of dist(p, b)`.
pub fn one_sided(a: &TriMesh, b: &TriMesh, extra: usize) -> f64 {
    let samples = sample_points(a, extra);
    if samples.is_empty() {
        return 0.0;
    }
    let faces: Vec<[Point3; 3]> = (0..b.triangles.len())
        .filter_map(|f| b.face_points(f))
        .collect();
    if faces.is_empty() {
        return f64::INFINITY;
    }
    let boxes: Vec<Aabb> = faces
        .iter()
        .map(|&[p, q, r]| Aabb::of_triangle(p, q, r))
        .collect();
    let bvh = Bvh::build(boxes, |_| true);
    samples
        .par_iter()
        .map(|&p| {
            bvh.nearest(p, |f| point_triangle_dist2(p, faces[f as usize]))
                .map_or(f64::INFINITY, |(_, d)| d.sqrt())
        })
        .reduce(|| 0.0, f64::max)
}

/// Sample points of a mesh (see the module doc).
pub fn sample_points(m: &TriMesh, extra: usize) -> Vec<[f64; 3]> {
    let faces: Vec<[Point3; 3]> = (0..m.triangles.len())
        .filter_map(|f| m.face_points(f))
        .collect();
    let mut out: Vec<[f64; 3]> = Vec::new();
    let mut used = vec![false; m.vertices.len()];
    for t in &m.triangles {
        for &i in t {
            if let Some(u) = used.get_mut(i as usize) {
                *u = true;
            }
        }
    }
    for (v, p) in m.vertices.iter().enumerate() {
        if used[v] {
            out.push([p.x, p.y, p.z]);
        }
    }
    let areas: Vec<f64> = faces
        .iter()
        .map(|&[p, q, r]| 0.5 * super::norm(super::cross(sub(q, p), sub(r, p))))
        .collect();
    let total: f64 = areas.iter().sum();
    let mut rnd = super::unit_stream(0x2545_f491_4f6c_dd1d);
    let mut carry = 0.0;
    for (k, &[p, q, r]) in faces.iter().enumerate() {
        out.push(bary(p, q, r, 1.0 / 3.0, 1.0 / 3.0));
        out.push(bary(p, q, r, 0.5, 0.5));
        out.push(bary(p, q, r, 0.0, 0.5));
        out.push(bary(p, q, r, 0.5, 0.0));
        if total > 0.0 && extra > 0 {
            carry += areas[k] / total * extra as f64;
            while carry >= 1.0 {
                carry -= 1.0;
                let (mut u, mut v) = (rnd(), rnd());
                if u + v > 1.0 {
                    u = 1.0 - u;
                    v = 1.0 - v;
                }
                out.push(bary(p, q, r, u, v));
            }
        }
    }
    out
}

fn bary(p: Point3, q: Point3, r: Point3, u: f64, v: f64) -> [f64; 3] {
    let w = 1.0 - u - v;
    [
        w * p.x + u * q.x + v * r.x,
        w * p.y + u * q.y + v * r.y,
        w * p.z + u * q.z + v * r.z,
    ]
}

/// Squared distance from `p` to the closed triangle `t` (Ericson, Real-Time Collision
/// Detection §5.1.5), f64.
pub fn point_triangle_dist2(p: [f64; 3], t: [Point3; 3]) -> f64 {
    let pp = Point3::new(p[0], p[1], p[2]);
    let [a, b, c] = t;
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(pp, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    let closest: [f64; 3] = if d1 <= 0.0 && d2 <= 0.0 {
        [a.x, a.y, a.z]
    } else {
        let bp = sub(pp, b);
        let d3 = dot(ab, bp);
        let d4 = dot(ac, bp);
        if d3 >= 0.0 && d4 <= d3 {
            [b.x, b.y, b.z]
        } else {
            let vc = d1 * d4 - d3 * d2;
            if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
                let v = d1 / (d1 - d3);
                lerp(a, ab, ac, v, 0.0)
            } else {
                let cp = sub(pp, c);
                let d5 = dot(ab, cp);
                let d6 = dot(ac, cp);
                if d6 >= 0.0 && d5 <= d6 {
                    [c.x, c.y, c.z]
                } else {
                    let vb = d5 * d2 - d1 * d6;
                    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
                        let w = d2 / (d2 - d6);
                        lerp(a, ab, ac, 0.0, w)
                    } else {
                        let va = d3 * d6 - d5 * d4;
                        if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
                            let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
                            [
                                b.x + w * (c.x - b.x),
                                b.y + w * (c.y - b.y),
                                b.z + w * (c.z - b.z),
                            ]
                        } else {
                            let denom = va + vb + vc;
                            if denom == 0.0 || !denom.is_finite() {
                                // Degenerate triangle: nearest of its three edges' ends.
                                return [a, b, c]
                                    .iter()
                                    .map(|q| {
                                        let d = sub(pp, *q);
                                        dot(d, d)
                                    })
                                    .fold(f64::INFINITY, f64::min);
                            }
                            let v = vb / denom;
                            let w = vc / denom;
                            lerp(a, ab, ac, v, w)
                        }
                    }
                }
            }
        }
    };
    let d = [p[0] - closest[0], p[1] - closest[1], p[2] - closest[2]];
    dot(d, d)
}

fn lerp(a: Point3, ab: [f64; 3], ac: [f64; 3], v: f64, w: f64) -> [f64; 3] {
    [
        a.x + v * ab[0] + w * ac[0],
        a.y + v * ab[1] + w * ac[1],
        a.z + v * ab[2] + w * ac[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_a_triangle() {
        let t = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        assert_eq!(point_triangle_dist2([0.25, 0.25, 2.0], t), 4.0);
        assert_eq!(point_triangle_dist2([-1.0, -1.0, 0.0], t), 2.0);
        assert_eq!(point_triangle_dist2([1.0, 1.0, 0.0], t), 0.5);
        assert_eq!(point_triangle_dist2([2.0, 0.0, 0.0], t), 1.0);
    }

    #[test]
    fn translated_copy_is_at_its_offset() {
        let t = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        );
        let mut u = t.clone();
        for p in &mut u.vertices {
            p.z += 0.5;
        }
        let h = hausdorff(&t, &u, 100);
        assert!((h.a_to_b - 0.5).abs() < 1e-12);
        assert!((h.b_to_a - 0.5).abs() < 1e-12);
        assert!(hausdorff(&t, &t, 100).max() < 1e-12);
    }
}
