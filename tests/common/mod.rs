//! Canonical forms for comparing triangulations from different implementations (ours, CGAL,
//! spade), shared by the differential tests.
//!
//! * General-position input has a unique Delaunay triangulation: compare sorted simplex lists
//!   ([`canonical_triangles`], [`canonical_tetrahedra`]).
//! * Degenerate input (co-circular / co-spherical points: grids, rings, two parallel planes) has
//!   several: compare the **Delaunay subdivision** instead ([`subdivision2`],
//!   [`subdivision3`]): adjacent triangles whose exact incircle is zero (tetrahedra whose exact
//!   insphere is zero) are merged into one cell, and cells are compared as sorted vertex sets.
//!   This is unique: a cell is the convex hull of all input points on one empty circle
//!   (sphere).
//!
//! The exact decisions use `delone::predicates` (checked against rug in
//! `tests/predicates_exact.rs`).
#![allow(dead_code)]

use std::collections::HashMap;

use delone::delone_tree::{DeloneTree, VertexId};
use delone::predicates::{Point2, Point3, Sign, incircle, insphere, orient2d, orient3d};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Each triangle rotated so its smallest index comes first (orientation kept), then sorted.
pub fn canonical_triangles(tris: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let mut v: Vec<[u32; 3]> = tris
        .iter()
        .map(|&[a, b, c]| {
            if a < b && a < c {
                [a, b, c]
            } else if b < c {
                [b, c, a]
            } else {
                [c, a, b]
            }
        })
        .collect();
    v.sort_unstable();
    v
}

/// Each tetrahedron as a sorted vertex set, then sorted (orientation is checked separately).
pub fn canonical_tetrahedra(tets: &[[u32; 4]]) -> Vec<[u32; 4]> {
    let mut v: Vec<[u32; 4]> = tets
        .iter()
        .map(|t| {
            let mut s = *t;
            s.sort_unstable();
            s
        })
        .collect();
    v.sort_unstable();
    v
}

/// Union–find over simplex indices.
struct Dsu(Vec<usize>);

impl Dsu {
    fn new(n: usize) -> Self {
        Dsu((0..n).collect())
    }
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }
    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.0[ra] = rb;
        }
    }
}

/// Groups simplices by their union–find root into sorted, deduplicated vertex sets, sorted.
fn cells<const K: usize>(simplices: &[[u32; K]], dsu: &mut Dsu) -> Vec<Vec<u32>> {
    let mut by_root: HashMap<usize, Vec<u32>> = HashMap::new();
    for (i, s) in simplices.iter().enumerate() {
        by_root.entry(dsu.find(i)).or_default().extend_from_slice(s);
    }
    let mut out: Vec<Vec<u32>> = by_root
        .into_values()
        .map(|mut v| {
            v.sort_unstable();
            v.dedup();
            v
        })
        .collect();
    out.sort_unstable();
    out
}

/// The Delaunay subdivision of a 2D triangulation (indices into `points`): adjacent triangles
/// whose four vertices are exactly co-circular merged into cells, each a sorted vertex set.
///
/// Panics if an edge has more than two triangles (not a triangulation).
pub fn subdivision2(points: &[Point2], tris: &[[u32; 3]]) -> Vec<Vec<u32>> {
    let mut dsu = Dsu::new(tris.len());
    let mut edges: HashMap<(u32, u32), (usize, u32)> = HashMap::new();
    for (t, &[a, b, c]) in tris.iter().enumerate() {
        for (u, v, w) in [(a, b, c), (b, c, a), (c, a, b)] {
            let key = (u.min(v), u.max(v));
            match edges.get(&key).copied() {
                None => {
                    edges.insert(key, (t, w));
                }
                Some((t2, w2)) => {
                    assert!(t2 != usize::MAX, "edge {key:?} has more than two triangles");
                    let p = |i: u32| points[i as usize];
                    if incircle(p(a), p(b), p(c), p(w2)) == Sign::Zero {
                        dsu.union(t, t2);
                    }
                    // Mark the edge as used by two triangles.
                    edges.insert(key, (usize::MAX, u32::MAX));
                }
            }
        }
    }
    cells(tris, &mut dsu)
}

/// The Delaunay subdivision of a 3D triangulation: adjacent tetrahedra whose five vertices are
/// exactly co-spherical merged into cells, each a sorted vertex set.
pub fn subdivision3(points: &[Point3], tets: &[[u32; 4]]) -> Vec<Vec<u32>> {
    let mut dsu = Dsu::new(tets.len());
    let mut faces: HashMap<[u32; 3], (usize, u32)> = HashMap::new();
    for (t, tet) in tets.iter().enumerate() {
        for skip in 0..4 {
            let mut f = [0u32; 3];
            let mut k = 0;
            for (i, &v) in tet.iter().enumerate() {
                if i != skip {
                    f[k] = v;
                    k += 1;
                }
            }
            f.sort_unstable();
            let opposite = tet[skip];
            match faces.get(&f).copied() {
                None => {
                    faces.insert(f, (t, opposite));
                }
                Some((t2, o2)) => {
                    assert!(t2 != usize::MAX, "face {f:?} has more than two tetrahedra");
                    let p = |i: u32| points[i as usize];
                    let s = insphere(p(tet[0]), p(tet[1]), p(tet[2]), p(tet[3]), p(o2));
                    if s == Sign::Zero {
                        dsu.union(t, t2);
                    }
                    faces.insert(f, (usize::MAX, u32::MAX));
                }
            }
        }
    }
    cells(tets, &mut dsu)
}

/// The finite triangles of a Delone tree, counter-clockwise, as vertex-id triples.
pub fn tree_triangles(dt: &DeloneTree) -> Vec<[u32; 3]> {
    dt.triangles()
        .map(|t| {
            let [a, b, c] = dt.triangle(t);
            [a.0, b.0, c.0]
        })
        .collect()
}

/// The finite triangles of a Delone tree in terms of input indices, given the per-input vertex
/// ids returned by `from_points`/`bulk_load` on *distinct* input points.
pub fn tree_triangles_as_input(dt: &DeloneTree, ids: &[VertexId]) -> Vec<[u32; 3]> {
    let mut input_of = vec![u32::MAX; dt.num_vertices()];
    for (i, v) in ids.iter().enumerate() {
        assert_eq!(
            input_of[v.idx()],
            u32::MAX,
            "input points {} and {i} share vertex {v:?}: pass distinct points",
            input_of[v.idx()]
        );
        input_of[v.idx()] = i as u32;
    }
    tree_triangles(dt)
        .into_iter()
        .map(|t| t.map(|v| input_of[v as usize]))
        .collect()
}

/// The distinct points of `points` in first-occurrence order (exact f64 equality; −0 = +0).
pub fn distinct2(points: &[Point2]) -> Vec<Point2> {
    let mut seen = std::collections::HashSet::new();
    points
        .iter()
        .copied()
        .filter(|p| seen.insert(((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())))
        .collect()
}

/// Every triangle counter-clockwise (strictly positive orient2d).
pub fn all_ccw(points: &[Point2], tris: &[[u32; 3]]) -> bool {
    tris.iter().all(|&[a, b, c]| {
        orient2d(points[a as usize], points[b as usize], points[c as usize]) == Sign::Positive
    })
}

/// Every tetrahedron non-degenerate (orient3d non-zero).
pub fn all_nondegenerate(points: &[Point3], tets: &[[u32; 4]]) -> bool {
    tets.iter().all(|t| {
        let p = |i: usize| points[t[i] as usize];
        orient3d(p(0), p(1), p(2), p(3)) != Sign::Zero
    })
}

/// A fixed-seed generator for test inputs.
pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// `n` uniform random points in `[-1, 1]²`.
pub fn uniform2(n: usize, seed: u64) -> Vec<Point2> {
    let mut r = rng(seed);
    (0..n)
        .map(|_| Point2::new(r.random_range(-1.0..1.0), r.random_range(-1.0..1.0)))
        .collect()
}

/// The `w × h` integer grid (row-major).
pub fn grid2(w: usize, h: usize) -> Vec<Point2> {
    (0..h)
        .flat_map(|y| (0..w).map(move |x| Point2::new(x as f64, y as f64)))
        .collect()
}

/// Integer points on a few concentric and non-concentric circles (Pythagorean points of radii
/// 5, 25, 65, 325 around integer centres): heavily co-circular, exactly.
pub fn circles2() -> Vec<Point2> {
    let mut out = Vec::new();
    for (r, cx, cy) in [
        (5i64, 0i64, 0i64),
        (25, 0, 0),
        (65, 200, 0),
        (325, -100, 700),
    ] {
        for a in -r..=r {
            let b2 = r * r - a * a;
            let b = (b2 as f64).sqrt().round() as i64;
            if b * b == b2 {
                out.push(Point2::new((cx + a) as f64, (cy + b) as f64));
                if b != 0 {
                    out.push(Point2::new((cx + a) as f64, (cy - b) as f64));
                }
            }
        }
    }
    out
}

/// `clusters` tight clusters with `per` points each, many of them exact duplicates.
pub fn clustered_duplicates(clusters: usize, per: usize, seed: u64) -> Vec<Point2> {
    let mut r = rng(seed);
    let mut out = Vec::new();
    for _ in 0..clusters {
        let c = Point2::new(r.random_range(-100.0..100.0), r.random_range(-100.0..100.0));
        for _ in 0..per {
            let p = match r.random_range(0..3) {
                0 => c,
                1 => Point2::new(
                    c.x + r.random_range(-4i32..=4) as f64 * 2f64.powi(-20),
                    c.y + r.random_range(-4i32..=4) as f64 * 2f64.powi(-20),
                ),
                _ => Point2::new(
                    c.x + r.random_range(-1e-3..1e-3),
                    c.y + r.random_range(-1e-3..1e-3),
                ),
            };
            out.push(p);
            if r.random_bool(0.3) {
                out.push(p);
            }
        }
    }
    out
}

/// Exact-equality key of a point (−0 and +0 identified).
pub fn key2(p: Point2) -> (u64, u64) {
    ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())
}

/// The finite triangles of a Delone tree in terms of indices into `distinct` (which must hold
/// each of the tree's points exactly once), counter-clockwise.
pub fn tree_triangles_on(dt: &DeloneTree, distinct: &[Point2]) -> Vec<[u32; 3]> {
    let index: HashMap<(u64, u64), u32> = distinct
        .iter()
        .enumerate()
        .map(|(i, &p)| (key2(p), i as u32))
        .collect();
    assert_eq!(index.len(), distinct.len(), "points are not distinct");
    assert_eq!(dt.num_vertices(), distinct.len(), "vertex count");
    tree_triangles(dt)
        .into_iter()
        .map(|t| {
            t.map(|v| {
                let p = dt.point(VertexId(v));
                *index
                    .get(&key2(p))
                    .unwrap_or_else(|| panic!("tree vertex {v} at {p:?} is not an input point"))
            })
        })
        .collect()
}

/// Reads a test mesh (trusted files in `tests/data/meshes`): OFF (`3 i j k` faces) or OBJ
/// (`v x y z`, `f a b c` with 1-based indices, `a/t/n` forms allowed). Panics on anything else.
pub fn read_test_mesh(name: &str) -> delone::mesh::TriMesh {
    let path = format!("{}/tests/data/meshes/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let num = |t: &str| -> f64 { t.parse().unwrap_or_else(|e| panic!("{path}: {t}: {e}")) };
    let idx = |t: &str| -> u32 {
        let first = t.split('/').next().unwrap_or(t);
        first.parse().unwrap_or_else(|e| panic!("{path}: {t}: {e}"))
    };
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    if name.ends_with(".obj") {
        for line in text.lines() {
            let f: Vec<&str> = line.split_whitespace().collect();
            match f.first() {
                Some(&"v") => vertices.push(Point3::new(num(f[1]), num(f[2]), num(f[3]))),
                Some(&"f") => {
                    assert_eq!(f.len(), 4, "{path}: not a triangle: {line}");
                    triangles.push([idx(f[1]) - 1, idx(f[2]) - 1, idx(f[3]) - 1]);
                }
                _ => {}
            }
        }
    } else {
        let mut tokens = text
            .lines()
            .map(|l| l.split('#').next().unwrap_or(""))
            .flat_map(|l| l.split_whitespace());
        assert_eq!(tokens.next(), Some("OFF"), "{path}: no OFF header");
        let nv = num(tokens.next().unwrap()) as usize;
        let nf = num(tokens.next().unwrap()) as usize;
        let _ne = tokens.next();
        for _ in 0..nv {
            let c: Vec<f64> = (0..3).map(|_| num(tokens.next().unwrap())).collect();
            vertices.push(Point3::new(c[0], c[1], c[2]));
        }
        for _ in 0..nf {
            assert_eq!(tokens.next(), Some("3"), "{path}: not a triangle");
            triangles.push([0, 0, 0].map(|_: u32| idx(tokens.next().unwrap())));
        }
    }
    delone::mesh::TriMesh::new(vertices, triangles)
}
