//! Indexed triangle meshes, the half-edge structure and the mesh checker (issue 4 item 4).
//!
//! * [`TriMesh`] — the indexed mesh every method of the crate produces (the contract shared by
//!   `psm`, `ism` and `io`): vertices and counter-clockwise (seen from outside) index triples.
//! * [`halfedge`] — the half-edge (HE) adjacency of a `TriMesh`: half-edge `3f + i` runs from
//!   corner `i` to corner `i + 1` of face `f`; twins, undirected edges, vertex fans. Pure
//!   combinatorics, no coordinates.
//! * [`check()`] / [`MeshReport`] — closedness, 2-manifoldness, orientation, zero-area faces,
//!   duplicates, components with Euler characteristic and genus, signed volume, outward
//!   orientation and exact self-intersection tests (through [`crate::predicates`]), with a
//!   bounding-volume hierarchy ([`bvh`], BVH) and rayon for the pair tests.
//! * [`tritri`] — exact triangle–triangle (tri–tri) intersection tests.
//! * [`hausdorff`] — an approximate symmetric Hausdorff distance for tests of the PSM and ISM.
//! * [`slice`] — cutting a mesh with planes `z = const` into contours, and a small SLC 0 writer.
//!
//! Every topological decision is exact: orientation and collinearity by `orient3d`/`orient2d`,
//! box overlaps by comparisons of input values, the sign of a component's volume by an exact
//! superaccumulator ([`crate::predicates::exact_sum`]). Lengths, areas, volumes and distances
//! that are *reported* are plain f64.

pub mod bvh;
pub mod check;
pub mod halfedge;
pub mod hausdorff;
pub mod slice;
pub mod tritri;

/// Moved to [`crate::predicates::exact_sum`]; re-exported so the old path still builds.
pub use crate::predicates::exact_sum;
pub use check::{ComponentReport, MeshCheckError, MeshReport, check, require_ok};
pub use hausdorff::{HausdorffDistance, hausdorff};
pub use slice::{SliceError, slice_z, write_slc0};

/// One step of Marsaglia's xorshift64 (shifts 13, 7, 17): a deterministic stream for the
/// sampling here (Hausdorff points, ray directions) and for tests. `state` must not be 0.
pub fn xorshift64(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

/// Uniform f64 in [0, 1) from the top 53 bits of successive [`xorshift64`] steps from `seed`.
pub fn unit_stream(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || (xorshift64(&mut s) >> 11) as f64 / (1u64 << 53) as f64
}

use crate::predicates::Point3;
use serde::Serialize;
use std::collections::HashMap;
use std::fmt;

/// An indexed triangle mesh. Faces are counter-clockwise seen from outside (outward normals).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TriMesh {
    pub vertices: Vec<Point3>,
    pub triangles: Vec<[u32; 3]>,
}

/// Index of a vertex of a [`TriMesh`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(transparent)]
pub struct VertexId(pub u32);

/// Index of a face (triangle) of a [`TriMesh`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(transparent)]
pub struct FaceId(pub u32);

/// Index of a half-edge: `3 f + i` runs from corner `i` to corner `(i + 1) % 3` of face `f`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(transparent)]
pub struct HalfEdgeId(pub u32);

impl VertexId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}
impl FaceId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}
impl HalfEdgeId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
    /// The face this half-edge belongs to.
    pub fn face(self) -> FaceId {
        FaceId(self.0 / 3)
    }
}

impl fmt::Display for VertexId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "v{}", self.0)
    }
}
impl fmt::Display for FaceId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "f{}", self.0)
    }
}

/// An axis-aligned bounding box (closed). Its corners are input coordinates (minima and maxima),
/// so overlap tests between boxes are exact comparisons.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Aabb {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

impl Aabb {
    /// The empty box (min = +inf, max = -inf): the identity of [`Aabb::union`].
    pub const EMPTY: Aabb = Aabb {
        min: [f64::INFINITY; 3],
        max: [f64::NEG_INFINITY; 3],
    };

    pub fn of_point(p: Point3) -> Aabb {
        Aabb {
            min: [p.x, p.y, p.z],
            max: [p.x, p.y, p.z],
        }
    }
    pub fn of_triangle(a: Point3, b: Point3, c: Point3) -> Aabb {
        Aabb::of_point(a).with_point(b).with_point(c)
    }
    /// This box grown to contain `p`.
    pub fn with_point(self, p: Point3) -> Aabb {
        let mut r = self;
        for (k, q) in [p.x, p.y, p.z].into_iter().enumerate() {
            r.min[k] = r.min[k].min(q);
            r.max[k] = r.max[k].max(q);
        }
        r
    }
    pub fn union(self, o: Aabb) -> Aabb {
        let mut r = self;
        for k in 0..3 {
            r.min[k] = r.min[k].min(o.min[k]);
            r.max[k] = r.max[k].max(o.max[k]);
        }
        r
    }
    /// Whether the closed boxes share a point (touching counts). Exact.
    #[inline]
    pub fn overlaps(&self, o: &Aabb) -> bool {
        (0..3).all(|k| self.min[k] <= o.max[k] && o.min[k] <= self.max[k])
    }
    /// Whether `o` lies inside this closed box. Exact.
    pub fn contains_box(&self, o: &Aabb) -> bool {
        (0..3).all(|k| self.min[k] <= o.min[k] && o.max[k] <= self.max[k])
    }
    pub fn is_empty(&self) -> bool {
        (0..3).any(|k| self.min[k] > self.max[k])
    }
    pub fn center(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| 0.5 * (self.min[k] + self.max[k]))
    }
    pub fn diagonal(&self) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        let d = [0, 1, 2].map(|k| self.max[k] - self.min[k]);
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    }
    /// Squared distance (f64) from a point to the box; 0 inside.
    pub fn dist2(&self, p: [f64; 3]) -> f64 {
        let mut s = 0.0;
        for (k, &pk) in p.iter().enumerate() {
            let d = if pk < self.min[k] {
                self.min[k] - pk
            } else if pk > self.max[k] {
                pk - self.max[k]
            } else {
                0.0
            };
            s += d * d;
        }
        s
    }
}

impl TriMesh {
    pub fn new(vertices: Vec<Point3>, triangles: Vec<[u32; 3]>) -> Self {
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// The three corner points of face `f`, or `None` when an index is out of range.
    pub fn face_points(&self, f: usize) -> Option<[Point3; 3]> {
        let t = self.triangles.get(f)?;
        Some([
            *self.vertices.get(t[0] as usize)?,
            *self.vertices.get(t[1] as usize)?,
            *self.vertices.get(t[2] as usize)?,
        ])
    }

    /// Bounding box of the vertices (all of them, referenced or not); `None` for no vertices.
    pub fn bounding_box(&self) -> Option<Aabb> {
        if self.vertices.is_empty() {
            return None;
        }
        Some(
            self.vertices
                .iter()
                .fold(Aabb::EMPTY, |b, &p| b.with_point(p)),
        )
    }

    /// Signed volume `Σ det(a, b, c) / 6` over the faces, in f64 (reported, never decided on:
    /// [`check()`] decides the sign of each component's volume exactly). Positive for a closed
    /// mesh with outward normals. Faces with an index out of range are skipped.
    pub fn signed_volume(&self) -> f64 {
        (0..self.triangles.len())
            .filter_map(|f| self.face_points(f))
            .map(|[a, b, c]| det3(a, b, c))
            .sum::<f64>()
            / 6.0
    }

    /// Absolute value of [`TriMesh::signed_volume`].
    pub fn volume(&self) -> f64 {
        self.signed_volume().abs()
    }

    /// Total surface area (f64).
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .filter_map(|f| self.face_points(f))
            .map(|[a, b, c]| 0.5 * norm(cross(sub(b, a), sub(c, a))))
            .sum()
    }

    /// Merges vertices with exactly equal coordinates (`0.0 == -0.0`; NaN never equals), keeping
    /// the first occurrence; faces are re-indexed, nothing else changes (faces that become
    /// degenerate are kept, for the checker to report). Returns the map old index → new index.
    pub fn weld_exact(&mut self) -> Vec<u32> {
        let mut map = Vec::with_capacity(self.vertices.len());
        let mut seen: HashMap<[u64; 3], u32> = HashMap::with_capacity(self.vertices.len());
        let mut out: Vec<Point3> = Vec::with_capacity(self.vertices.len());
        for &p in &self.vertices {
            let id = if p.x.is_nan() || p.y.is_nan() || p.z.is_nan() {
                out.push(p);
                (out.len() - 1) as u32
            } else {
                *seen.entry(coord_key(p)).or_insert_with(|| {
                    out.push(p);
                    (out.len() - 1) as u32
                })
            };
            map.push(id);
        }
        for t in &mut self.triangles {
            for i in t.iter_mut() {
                if let Some(&m) = map.get(*i as usize) {
                    *i = m;
                }
            }
        }
        self.vertices = out;
        map
    }

    /// Drops unreferenced vertices and numbers the rest in order of first use by the faces (the
    /// order a face-soup format such as STL reproduces). Faces with an out-of-range index are
    /// left untouched.
    pub fn reindex_by_first_use(&mut self) {
        let mut map = vec![u32::MAX; self.vertices.len()];
        let mut out = Vec::new();
        for t in &mut self.triangles {
            if t.iter().any(|&i| i as usize >= map.len()) {
                continue;
            }
            for i in t.iter_mut() {
                let m = &mut map[*i as usize];
                if *m == u32::MAX {
                    *m = out.len() as u32;
                    out.push(self.vertices[*i as usize]);
                }
                *i = *m;
            }
        }
        self.vertices = out;
    }

    /// The same mesh with every face reversed (inward normals become outward and vice versa).
    pub fn flipped(&self) -> TriMesh {
        TriMesh {
            vertices: self.vertices.clone(),
            triangles: self.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect(),
        }
    }

    /// Appends `other` (its indices shifted).
    pub fn append(&mut self, other: &TriMesh) {
        let off = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + off)));
    }
}

/// The hash key of a point for exact welding: the bit patterns with `-0.0` mapped to `0.0`.
fn coord_key(p: Point3) -> [u64; 3] {
    [p.x, p.y, p.z].map(|v| if v == 0.0 { 0u64 } else { v.to_bits() })
}

#[inline]
pub(crate) fn sub(a: Point3, b: Point3) -> [f64; 3] {
    [a.x - b.x, a.y - b.y, a.z - b.z]
}
#[inline]
pub(crate) fn cross(u: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}
#[inline]
pub(crate) fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}
#[inline]
pub(crate) fn norm(u: [f64; 3]) -> f64 {
    dot(u, u).sqrt()
}
/// `a · (b × c)` in f64 (six times the signed volume of the tetrahedron `0, a, b, c`).
#[inline]
pub(crate) fn det3(a: Point3, b: Point3, c: Point3) -> f64 {
    dot([a.x, a.y, a.z], cross([b.x, b.y, b.z], [c.x, c.y, c.z]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tet() -> TriMesh {
        TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
            ],
            vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
        )
    }

    #[test]
    fn volume_of_unit_tetrahedron() {
        let m = tet();
        assert_eq!(m.signed_volume(), 1.0 / 6.0);
        assert_eq!(m.flipped().signed_volume(), -1.0 / 6.0);
    }

    #[test]
    fn weld_merges_equal_coordinates_only() {
        let mut m = tet();
        m.vertices.push(Point3::new(-0.0, 0.0, 0.0));
        m.vertices.push(Point3::new(0.0, 0.0, 1e-300));
        m.triangles.push([4, 5, 1]);
        let map = m.weld_exact();
        assert_eq!(map, vec![0, 1, 2, 3, 0, 4]);
        assert_eq!(m.vertices.len(), 5);
        assert_eq!(m.triangles[4], [0, 4, 1]);
    }

    #[test]
    fn reindex_drops_unused() {
        let mut m = tet();
        m.vertices.insert(0, Point3::new(9.0, 9.0, 9.0));
        for t in &mut m.triangles {
            for i in t.iter_mut() {
                *i += 1;
            }
        }
        m.reindex_by_first_use();
        assert_eq!(m.vertices.len(), 4);
        assert_eq!(m.triangles[0], [0, 1, 2]);
        assert_eq!(m.signed_volume(), 1.0 / 6.0);
    }
}
