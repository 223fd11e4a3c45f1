//! Delone tree against `spade` (an independent exact-predicate Delaunay triangulation):
//! canonical sorted triangle lists on general-position input, Delaunay subdivisions (cells =
//! triangles merged across edges whose exact incircle is zero, compared as vertex sets) on
//! degenerate input.

use delone::delone_tree::{DeloneTree, VertexId};
use delone::predicates::{Point2, Sign, incircle};
use spade::{DelaunayTriangulation, Triangulation};
use std::collections::{BTreeSet, HashMap};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn f(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn key(p: Point2) -> (u64, u64) {
    ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())
}

/// Triangles of our tree as vertex-id triples.
fn ours(t: &DeloneTree) -> Vec<[u32; 3]> {
    t.triangles()
        .map(|tr| t.triangle(tr).map(|v| v.0))
        .collect()
}

/// spade's triangles, mapped to our vertex ids through the coordinates.
fn spade_tris(t: &DeloneTree, bulk: bool) -> Vec<[u32; 3]> {
    let id: HashMap<(u64, u64), u32> = (0..t.num_vertices() as u32)
        .map(|v| (key(t.point(VertexId(v))), v))
        .collect();
    let pts: Vec<spade::Point2<f64>> = t
        .points()
        .iter()
        .map(|p| spade::Point2::new(p.x, p.y))
        .collect();
    let s = if bulk {
        DelaunayTriangulation::<spade::Point2<f64>>::bulk_load(pts).unwrap()
    } else {
        let mut s = DelaunayTriangulation::<spade::Point2<f64>>::new();
        for p in pts {
            s.insert(p).unwrap();
        }
        s
    };
    s.inner_faces()
        .map(|f| {
            f.vertices().map(|v| {
                let p = v.position();
                id[&key(Point2::new(p.x, p.y))]
            })
        })
        .collect()
}

fn canonical(mut tris: Vec<[u32; 3]>) -> Vec<[u32; 3]> {
    for t in tris.iter_mut() {
        t.sort_unstable();
    }
    tris.sort_unstable();
    tris
}

/// The Delaunay subdivision: triangles merged across every edge whose exact incircle is zero;
/// each cell as its sorted vertex set.
fn subdivision(points: &[Point2], tris: &[[u32; 3]]) -> BTreeSet<Vec<u32>> {
    let mut parent: Vec<usize> = (0..tris.len()).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let mut edges: HashMap<(u32, u32), (usize, u32)> = HashMap::new();
    for (k, t) in tris.iter().enumerate() {
        for i in 0..3 {
            let (a, b, c) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
            let e = (a.min(b), a.max(b));
            if let Some(&(k2, d)) = edges.get(&e) {
                let [x, y, z] = tris[k].map(|v| points[v as usize]);
                if incircle(x, y, z, points[d as usize]) == Sign::Zero {
                    let (r1, r2) = (find(&mut parent, k), find(&mut parent, k2));
                    parent[r1] = r2;
                }
            } else {
                edges.insert(e, (k, c));
            }
        }
    }
    let mut cells: HashMap<usize, BTreeSet<u32>> = HashMap::new();
    for (k, t) in tris.iter().enumerate() {
        let r = find(&mut parent, k);
        cells.entry(r).or_default().extend(t.iter().copied());
    }
    cells
        .into_values()
        .map(|c| c.into_iter().collect())
        .collect()
}

#[test]
fn random_general_position_equals_spade() {
    let mut r = Rng(2024);
    for (n, scale) in [(10, 1.0), (100, 1e-3), (2000, 1.0), (5000, 1e6)] {
        let pts: Vec<Point2> = (0..n)
            .map(|_| Point2::new(r.f() * scale, r.f() * scale))
            .collect();
        let (a, _) = DeloneTree::from_points(&pts).unwrap();
        let (b, _) = DeloneTree::bulk_load(&pts).unwrap();
        let (c, _) = DeloneTree::from_points_uniform(&pts).unwrap();
        a.is_valid().unwrap();
        b.is_valid().unwrap();
        c.is_valid().unwrap();
        // Same vertex ids are not guaranteed between builds: compare through coordinates,
        // by re-expressing b and c in a's ids.
        let to_a: HashMap<(u64, u64), u32> = (0..a.num_vertices() as u32)
            .map(|v| (key(a.point(VertexId(v))), v))
            .collect();
        let remap = |t: &DeloneTree| -> Vec<[u32; 3]> {
            ours(t)
                .into_iter()
                .map(|tr| tr.map(|v| to_a[&key(t.point(VertexId(v)))]))
                .collect()
        };
        let expect = canonical(spade_tris(&a, true));
        assert_eq!(
            canonical(ours(&a)),
            expect,
            "from_points vs spade bulk, n = {n}"
        );
        assert_eq!(
            canonical(remap(&b)),
            expect,
            "bulk_load vs spade bulk, n = {n}"
        );
        assert_eq!(
            canonical(remap(&c)),
            expect,
            "uniform vs spade bulk, n = {n}"
        );
        assert_eq!(
            canonical(spade_tris(&a, false)),
            expect,
            "spade incremental, n = {n}"
        );
    }
}

fn degenerate_sets() -> Vec<(String, Vec<Point2>)> {
    let mut sets = vec![];
    // Integer grids.
    for (w, h) in [(20, 20), (7, 31), (50, 3)] {
        let pts = (0..w * h)
            .map(|i| Point2::new((i % w) as f64, (i / w) as f64))
            .collect();
        sets.push((format!("grid {w}x{h}"), pts));
    }
    // A grid stepped by one ulp (exactly representable: 1 + i·2^-52).
    let u = f64::EPSILON;
    let pts = (0..15 * 15)
        .map(|i| Point2::new(1.0 + (i % 15) as f64 * u, 2.0 + (i / 15) as f64 * 2.0 * u))
        .collect();
    sets.push(("ulp grid".into(), pts));
    // Integer grid with every point moved by -1, 0 or +1 ulp (near-degenerate).
    let mut r = Rng(77);
    let pts = (0..25 * 25)
        .map(|i| {
            let mut x = (i % 25) as f64 + 16.0;
            let mut y = (i / 25) as f64 + 16.0;
            match r.next() % 3 {
                0 => x = x.next_up(),
                1 => y = y.next_down(),
                _ => {}
            }
            Point2::new(x, y)
        })
        .collect();
    sets.push(("grid ± 1 ulp".into(), pts));
    // Co-circular ring (Pythagorean points on x² + y² = 625) plus centre and inner ring.
    let mut pts = vec![Point2::new(0.0, 0.0)];
    for &(x, y) in &[
        (25.0, 0.0),
        (24.0, 7.0),
        (20.0, 15.0),
        (15.0, 20.0),
        (7.0, 24.0),
        (0.0, 25.0),
    ] {
        for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            pts.push(Point2::new(sx * x, sy * y));
            pts.push(Point2::new(sx * x / 5.0, sy * y / 5.0));
        }
    }
    sets.push(("rings".into(), pts));
    // Random points on a coarse integer lattice with duplicates.
    let pts = (0..3000)
        .map(|_| Point2::new((r.next() % 40) as f64, (r.next() % 40) as f64))
        .collect();
    sets.push(("lattice with duplicates".into(), pts));
    sets
}

#[test]
fn degenerate_inputs_have_spades_delaunay_subdivision() {
    for (name, pts) in degenerate_sets() {
        for (mode, t) in [
            ("from_points", DeloneTree::from_points(&pts).unwrap().0),
            ("bulk_load", DeloneTree::bulk_load(&pts).unwrap().0),
        ] {
            t.is_valid()
                .unwrap_or_else(|e| panic!("{name} / {mode}: {e}"));
            let mine = subdivision(t.points(), &ours(&t));
            for bulk in [true, false] {
                let theirs = subdivision(t.points(), &spade_tris(&t, bulk));
                assert_eq!(mine, theirs, "{name} / {mode} vs spade (bulk {bulk})");
            }
        }
    }
}

mod proptests {
    use super::*;
    use proptest::prelude::*;

    fn lattice() -> impl Strategy<Value = Vec<Point2>> {
        proptest::collection::vec(
            (0i32..10, 0i32..10).prop_map(|(x, y)| Point2::new(x as f64, y as f64)),
            3..80,
        )
    }

    fn ulps() -> impl Strategy<Value = Vec<Point2>> {
        proptest::collection::vec(
            (0u64..8, 0u64..8).prop_map(|(i, j)| {
                Point2::new(
                    f64::from_bits(0.5f64.to_bits() + i),
                    f64::from_bits(0.75f64.to_bits() + j),
                )
            }),
            3..50,
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn degenerate_sets_match_spade(pts in prop_oneof![lattice(), ulps()]) {
            let (t, _) = DeloneTree::from_points(&pts).unwrap();
            let (b, _) = DeloneTree::bulk_load(&pts).unwrap();
            t.is_valid().unwrap();
            b.is_valid().unwrap();
            if t.is_collinear() {
                prop_assert!(b.is_collinear());
                prop_assert_eq!(spade_tris(&t, true).len(), 0);
                return Ok(());
            }
            let mine = subdivision(t.points(), &ours(&t));
            let theirs = subdivision(t.points(), &spade_tris(&t, true));
            prop_assert_eq!(&mine, &theirs);
            let bulk = subdivision(b.points(), &ours(&b));
            let theirs_b = subdivision(b.points(), &spade_tris(&b, false));
            prop_assert_eq!(bulk, theirs_b);
        }
    }
}
