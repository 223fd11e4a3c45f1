//! Continuation polygoniser (thesis §9.3 after Bloomenthal, "An implicit surface polygonizer",
//! Graphics Gems IV, 1994; bounded as §11.1 asks; seeded as §12.2 asks).
//!
//! * **Lattice.** A cubic lattice of cell size `s` over the bounding box of the contours grown
//!   by a margin ([`PolygoniseOptions::box_margin`] of the largest side, and at least two
//!   cells). Lattice points on the outer layer of the box are *forced outside* (value −1,
//!   never evaluated): where the interpolated surface would leave the box (open pipe ends,
//!   §11.1, Figure 11.1) it is closed on the box instead, so the result is always closed.
//! * **Signs.** Inside is f ≥ 0 (the inner margins carry +1); the tie rule f == 0 ⇒ inside
//!   is applied to every lattice value, so each lattice point has exactly one side.
//! * **Cells → tetrahedra.** Every cube is split into the 6 tetrahedra of the Kuhn
//!   (Freudenthal) subdivision around its main diagonal, identically in every cube, so that
//!   the face diagonals of neighbouring cubes agree. On each tetrahedron the zero set of the
//!   linear interpolant of the corner values is one triangle or one quad (two triangles).
//!   The pieces meet exactly along shared lattice faces, so the union is a closed 2-manifold
//!   separating the inside lattice points from the outside ones, oriented (triangles
//!   counter-clockwise seen from outside) by the fixed case tables below.
//! * **Shared vertices.** The crossing point on a lattice edge is the linear interpolation
//!   of its end values, computed once per edge (hash map on the edge's two lattice indices)
//!   and rounded once. The parameter is clamped to `[1e-4, 1 − 1e-4]` so that no two crossing
//!   points of different edges coincide (a geometric, not topological, choice).
//! * **Continuation and seeds.** Only cells that the surface crosses are visited: starting from
//!   the cells containing a boundary constraint (h = 0 points, with their 26 neighbours),
//!   a breadth-first walk moves to the neighbour across every face whose corners do not all
//!   have one sign. Every component of the surface passes near some contour vertex (the
//!   constraints are interpolated), so every component is found without a hand-given seed.
//!   The values of each wave of cells are evaluated together, in parallel.
//! * **Resolution.** Default cell size: the largest side of the contours' bounding box / 64
//!   ([`DEFAULT_CELLS`]).

use super::IsmError;
use super::solve::Implicit;
use crate::mesh::TriMesh;
use crate::predicates::Point3;
use std::collections::{HashMap, HashSet};

/// Default number of cells along the largest side of the contours' bounding box.
pub const DEFAULT_CELLS: f64 = 64.0;
/// Largest lattice accepted along one axis.
pub const MAX_CELLS_PER_AXIS: usize = 4096;

/// Parameter clamp for crossing points (see the module doc).
const T_CLAMP: f64 = 1e-4;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolygoniseOptions {
    /// Cell size in data units; `None`: [`DEFAULT_CELLS`] cells along the largest side.
    pub cell: Option<f64>,
    /// Margin added around the contours' bounding box on each side, as a fraction of its
    /// largest side.
    pub box_margin: f64,
}

impl Default for PolygoniseOptions {
    fn default() -> Self {
        PolygoniseOptions {
            cell: None,
            box_margin: 0.1,
        }
    }
}

/// What the polygoniser did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolygoniseStats {
    pub cell: f64,
    pub dims: [usize; 3],
    pub evaluations: usize,
    pub surface_cells: usize,
    pub box_lo: [f64; 3],
    pub box_hi: [f64; 3],
}

/// A cubic lattice over a box.
#[derive(Clone, Copy, Debug)]
pub struct Lattice {
    pub origin: Point3,
    pub cell: f64,
    /// Number of cells along x, y, z.
    pub dims: [usize; 3],
}

impl Lattice {
    /// The lattice over `[lo, hi]` grown by the margin.
    pub fn new(lo: Point3, hi: Point3, opts: &PolygoniseOptions) -> Result<Lattice, IsmError> {
        let side = (hi.x - lo.x).max(hi.y - lo.y).max(hi.z - lo.z);
        if !(side > 0.0 && side.is_finite()) {
            return Err(IsmError::BadCell("the contours span no volume".into()));
        }
        let cell = opts.cell.unwrap_or(side / DEFAULT_CELLS);
        if !(cell > 0.0 && cell.is_finite()) {
            return Err(IsmError::BadCell(format!(
                "cell size {cell} must be positive"
            )));
        }
        let margin = (opts.box_margin.max(0.0) * side).max(2.0 * cell);
        let origin = Point3::new(lo.x - margin, lo.y - margin, lo.z - margin);
        let ext = [
            hi.x - lo.x + 2.0 * margin,
            hi.y - lo.y + 2.0 * margin,
            hi.z - lo.z + 2.0 * margin,
        ];
        let mut dims = [0usize; 3];
        for k in 0..3 {
            let d = (ext[k] / cell).ceil();
            if !(d <= MAX_CELLS_PER_AXIS as f64) {
                return Err(IsmError::BadCell(format!(
                    "cell size {cell} gives {d} cells along an axis (at most {MAX_CELLS_PER_AXIS})"
                )));
            }
            dims[k] = (d as usize).max(3);
        }
        Ok(Lattice { origin, cell, dims })
    }

    #[inline]
    fn index(&self, i: usize, j: usize, k: usize) -> u64 {
        i as u64 + (self.dims[0] as u64 + 1) * (j as u64 + (self.dims[1] as u64 + 1) * k as u64)
    }
    #[inline]
    fn coords(&self, idx: u64) -> (usize, usize, usize) {
        let nx = self.dims[0] as u64 + 1;
        let ny = self.dims[1] as u64 + 1;
        (
            (idx % nx) as usize,
            ((idx / nx) % ny) as usize,
            (idx / (nx * ny)) as usize,
        )
    }
    #[inline]
    fn point(&self, idx: u64) -> Point3 {
        let (i, j, k) = self.coords(idx);
        Point3::new(
            self.origin.x + i as f64 * self.cell,
            self.origin.y + j as f64 * self.cell,
            self.origin.z + k as f64 * self.cell,
        )
    }
    #[inline]
    fn on_boundary(&self, idx: u64) -> bool {
        let (i, j, k) = self.coords(idx);
        i == 0 || j == 0 || k == 0 || i == self.dims[0] || j == self.dims[1] || k == self.dims[2]
    }
    pub fn hi(&self) -> Point3 {
        Point3::new(
            self.origin.x + self.dims[0] as f64 * self.cell,
            self.origin.y + self.dims[1] as f64 * self.cell,
            self.origin.z + self.dims[2] as f64 * self.cell,
        )
    }
    /// The cell containing `p` (clamped into the lattice).
    /// The cell holding `p` (clamped to the lattice).
    pub fn cell_of(&self, p: Point3) -> [usize; 3] {
        let c = |v: f64, o: f64, n: usize| {
            let t = ((v - o) / self.cell).floor();
            if t.is_nan() || t < 0.0 {
                0
            } else {
                (t as usize).min(n - 1)
            }
        };
        [
            c(p.x, self.origin.x, self.dims[0]),
            c(p.y, self.origin.y, self.dims[1]),
            c(p.z, self.origin.z, self.dims[2]),
        ]
    }
    fn corners(&self, c: [usize; 3]) -> [u64; 8] {
        let mut out = [0u64; 8];
        for (b, o) in out.iter_mut().enumerate() {
            *o = self.index(c[0] + (b & 1), c[1] + ((b >> 1) & 1), c[2] + ((b >> 2) & 1));
        }
        out
    }
}

/// The 4 corners (cube corner numbers, bit 0 = x, bit 1 = y, bit 2 = z) of each face: −x, +x,
/// −y, +y, −z, +z, with the neighbour offset.
const FACES: [([usize; 4], [i64; 3]); 6] = [
    ([0, 2, 4, 6], [-1, 0, 0]),
    ([1, 3, 5, 7], [1, 0, 0]),
    ([0, 1, 4, 5], [0, -1, 0]),
    ([2, 3, 6, 7], [0, 1, 0]),
    ([0, 1, 2, 3], [0, 0, -1]),
    ([4, 5, 6, 7], [0, 0, 1]),
];

/// The Kuhn tetrahedra of a cube: for each permutation (a1, a2, a3) of the axes, the path
/// 0 → e_a1 → e_a1 + e_a2 → 7; ordered so that every tetrahedron is positively oriented
/// (det[v1 − v0, v2 − v0, v3 − v0] > 0 in a right-handed lattice).
const TETS: [[usize; 4]; 6] = {
    // Even permutations of (x, y, z) give positive paths; odd ones get v2 and v3 swapped.
    [
        [0, 1, 3, 7], // x, y, z (even)
        [0, 2, 6, 7], // y, z, x (even)
        [0, 4, 5, 7], // z, x, y (even)
        [0, 1, 7, 5], // x, z, y (odd) swapped
        [0, 2, 7, 3], // y, x, z (odd) swapped
        [0, 4, 7, 6], // z, y, x (odd) swapped
    ]
};

/// Even permutations of a positive tetrahedron putting vertex `i` first.
const LONE: [[usize; 4]; 4] = [[0, 1, 2, 3], [1, 0, 3, 2], [2, 3, 0, 1], [3, 2, 1, 0]];

/// Even permutation putting the inside pair first, indexed by the 4-bit inside mask.
fn pair_perm(mask: u8) -> [usize; 4] {
    match mask {
        0b0011 => [0, 1, 2, 3],
        0b1100 => [2, 3, 0, 1],
        0b0101 => [0, 2, 3, 1],
        0b1001 => [0, 3, 1, 2],
        0b0110 => [1, 2, 0, 3],
        _ => [1, 3, 2, 0], // 0b1010
    }
}

struct Builder<'a> {
    lat: &'a Lattice,
    values: &'a HashMap<u64, f64>,
    edge_vertex: HashMap<(u64, u64), u32>,
    mesh: TriMesh,
}

impl Builder<'_> {
    fn value(&self, idx: u64) -> f64 {
        // Every corner of a visited cell was evaluated (or forced) before triangulation.
        self.values.get(&idx).copied().unwrap_or(-1.0)
    }
    fn vertex(&mut self, a: u64, b: u64) -> u32 {
        let key = if a < b { (a, b) } else { (b, a) };
        if let Some(&v) = self.edge_vertex.get(&key) {
            return v;
        }
        let (fa, fb) = (self.value(key.0), self.value(key.1));
        let t = (fa / (fa - fb)).clamp(T_CLAMP, 1.0 - T_CLAMP);
        let (pa, pb) = (self.lat.point(key.0), self.lat.point(key.1));
        let p = Point3::new(
            pa.x + t * (pb.x - pa.x),
            pa.y + t * (pb.y - pa.y),
            pa.z + t * (pb.z - pa.z),
        );
        let id = self.mesh.vertices.len() as u32;
        self.mesh.vertices.push(p);
        self.edge_vertex.insert(key, id);
        id
    }
    fn tet(&mut self, v: [u64; 4]) {
        let inside: [bool; 4] = std::array::from_fn(|i| self.value(v[i]) >= 0.0);
        let mask = inside
            .iter()
            .enumerate()
            .fold(0u8, |m, (i, &b)| m | ((b as u8) << i));
        match mask.count_ones() {
            0 | 4 => {}
            1 | 3 => {
                let lone = if mask.count_ones() == 1 {
                    mask.trailing_zeros() as usize
                } else {
                    (!mask & 0xf).trailing_zeros() as usize
                };
                let p = LONE[lone];
                let (a, b, c, d) = (v[p[0]], v[p[1]], v[p[2]], v[p[3]]);
                let (ab, ac, ad) = (self.vertex(a, b), self.vertex(a, c), self.vertex(a, d));
                if mask.count_ones() == 1 {
                    self.mesh.triangles.push([ab, ac, ad]);
                } else {
                    self.mesh.triangles.push([ab, ad, ac]);
                }
            }
            _ => {
                let p = pair_perm(mask);
                let (a, b, c, d) = (v[p[0]], v[p[1]], v[p[2]], v[p[3]]);
                let ac = self.vertex(a, c);
                let ad = self.vertex(a, d);
                let bd = self.vertex(b, d);
                let bc = self.vertex(b, c);
                self.mesh.triangles.push([ac, ad, bd]);
                self.mesh.triangles.push([ac, bd, bc]);
            }
        }
    }
}

/// Polygonises {f ≥ 0} ∩ box around the cells of `seeds`.
pub fn polygonise(
    f: &mut Implicit,
    seeds: &[Point3],
    lattice: &Lattice,
) -> Result<(TriMesh, PolygoniseStats), IsmError> {
    let lat = lattice;
    f.prepare(lat.origin, lat.hi());
    let mut values: HashMap<u64, f64> = HashMap::new();
    let mut visited: HashSet<[usize; 3]> = HashSet::new();
    let mut frontier: Vec<[usize; 3]> = Vec::new();
    for &p in seeds {
        let c = lat.cell_of(p);
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let n = [c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz];
                    if (0..3).all(|k| n[k] >= 0 && (n[k] as usize) < lat.dims[k]) {
                        let n = [n[0] as usize, n[1] as usize, n[2] as usize];
                        if visited.insert(n) {
                            frontier.push(n);
                        }
                    }
                }
            }
        }
    }
    let mut surface: Vec<[usize; 3]> = Vec::new();
    let mut evaluations = 0usize;
    while !frontier.is_empty() {
        // Evaluate the missing corners of this wave together.
        let mut todo: Vec<u64> = Vec::new();
        let mut pending: HashSet<u64> = HashSet::new();
        for &c in &frontier {
            for idx in lat.corners(c) {
                if !values.contains_key(&idx) && pending.insert(idx) {
                    if lat.on_boundary(idx) {
                        values.insert(idx, -1.0);
                    } else {
                        todo.push(idx);
                    }
                }
            }
        }
        let pts: Vec<Point3> = todo.iter().map(|&i| lat.point(i)).collect();
        let vals = f.eval_many(&pts);
        evaluations += vals.len();
        for (idx, v) in todo.into_iter().zip(vals) {
            if !v.is_finite() {
                return Err(IsmError::NonFiniteValue(lat.point(idx)));
            }
            values.insert(idx, v);
        }
        let mut next = Vec::new();
        for c in frontier {
            let corners = lat.corners(c);
            let inside: [bool; 8] = std::array::from_fn(|b| values[&corners[b]] >= 0.0);
            if inside.iter().all(|&b| b) || inside.iter().all(|&b| !b) {
                continue;
            }
            surface.push(c);
            for (face, off) in FACES {
                let s0 = inside[face[0]];
                if face.iter().all(|&b| inside[b] == s0) {
                    continue;
                }
                let n = [
                    c[0] as i64 + off[0],
                    c[1] as i64 + off[1],
                    c[2] as i64 + off[2],
                ];
                if (0..3).all(|k| n[k] >= 0 && (n[k] as usize) < lat.dims[k]) {
                    let n = [n[0] as usize, n[1] as usize, n[2] as usize];
                    if visited.insert(n) {
                        next.push(n);
                    }
                }
            }
        }
        frontier = next;
    }
    surface.sort_unstable_by_key(|c| (c[2], c[1], c[0]));
    let mut b = Builder {
        lat,
        values: &values,
        edge_vertex: HashMap::new(),
        mesh: TriMesh::default(),
    };
    for c in &surface {
        let corners = lat.corners(*c);
        for t in TETS {
            b.tet([corners[t[0]], corners[t[1]], corners[t[2]], corners[t[3]]]);
        }
    }
    let hi = lat.hi();
    let stats = PolygoniseStats {
        cell: lat.cell,
        dims: lat.dims,
        evaluations,
        surface_cells: surface.len(),
        box_lo: [lat.origin.x, lat.origin.y, lat.origin.z],
        box_hi: [hi.x, hi.y, hi.z],
    };
    Ok((b.mesh, stats))
}
