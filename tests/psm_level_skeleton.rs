//! Classification of Delone triangles, Voronoi skeletons and internal points (thesis §5.3,
//! §5.3.1, Algorithm 6), checked against exact rational point-in-polygon oracles.

mod psm_level_common;

use delone::delone_tree::{DeloneTree, VertexId};
use delone::predicates::Point2;
use delone::psm::conditions::{
    DEFAULT_MAX_ROUNDS, check_conditions, satisfy_conditions, sync_refinements,
};
use delone::psm::skeleton::{
    InternalPointPolicy, PointSide, Side, SkeletonError, add_internal_points,
    add_internal_points_branching, add_internal_points_with, circumcenter, classify, evs_points,
    evs_points_in_holes, hole_count, nearest_vertex, point_side, skeletons, slab_internal_points,
};
use psm_level_common::*;
use rand::{Rng, SeedableRng};

/// A level with its conditions established.
fn refined_level(contours: &[Vec<Point2>]) -> (DeloneTree, Vec<Vec<VertexId>>) {
    let (mut tree, mut ids) = level(contours);
    satisfy_conditions(&mut tree, &mut ids, DEFAULT_MAX_ROUNDS).expect("conditions");
    (tree, ids)
}

fn polys(tree: &DeloneTree, ids: &[Vec<VertexId>]) -> Vec<Vec<Point2>> {
    ids.iter()
        .map(|c| c.iter().map(|v| tree.point(*v)).collect())
        .collect()
}

fn centroid(tree: &DeloneTree, t: delone::delone_tree::TriangleId) -> RPoint {
    let [a, b, c] = tree.triangle(t).map(|v| tree.point(v));
    RPoint {
        x: (rat(a.x) + rat(b.x) + rat(c.x)) / 3,
        y: (rat(a.y) + rat(b.y) + rat(c.y)) / 3,
    }
}

/// Exact oracle: `q` strictly inside the diametral circle of some contour edge.
fn encroaches_exact(shape: &[Vec<Point2>], q: Point2) -> bool {
    shape
        .iter()
        .any(|c| (0..c.len()).any(|i| dot_exact(c[i], c[(i + 1) % c.len()], q) < 0))
}

/// Classification, skeletons and their invariants against the exact oracle.
fn check_level(name: &str, contours: &[Vec<Point2>]) {
    let (tree, ids) = refined_level(contours);
    let cls = classify(&tree, &ids).unwrap_or_else(|e| panic!("{name}: {e}"));
    let shape = polys(&tree, &ids);
    let mut n_int = 0;
    for t in tree.triangles() {
        let want = match solid_exact(&shape, &centroid(&tree, t)) {
            Pip::Inside => Side::Internal,
            Pip::Outside => Side::External,
            Pip::Boundary => panic!("{name}: centroid on a contour"),
        };
        assert_eq!(cls.side(t), Some(want), "{name}: triangle {t:?}");
        if want == Side::Internal {
            n_int += 1;
        }
    }
    assert_eq!(cls.num_internal(), n_int, "{name}");
    assert_eq!(
        cls.num_internal() + cls.num_external(),
        tree.num_triangles()
    );

    let sk = skeletons(&tree, &cls);
    assert_eq!(sk.ivs_vertices.len(), cls.num_internal());
    assert_eq!(sk.evs_vertices.len(), cls.num_external());
    // Every Delone edge is a contour edge, an IVS edge, an EVS edge or an EVS ray; the sides
    // of each agree with the oracle.
    let n_contour: usize = ids.iter().map(|c| c.len()).sum();
    assert_eq!(
        tree.edges().len(),
        n_contour + sk.ivs_edges.len() + sk.evs_edges.len() + sk.evs_rays.len(),
        "{name}: every Delone edge accounted for"
    );
    for &(a, b) in &sk.ivs_edges {
        let e = tree.edge(a, b).expect("edge");
        for t in [e.left, e.right] {
            let t = t.expect("an IVS edge has two triangles");
            assert_eq!(
                solid_exact(&shape, &centroid(&tree, t)),
                Pip::Inside,
                "{name}"
            );
        }
    }
    for &(a, b) in sk.evs_edges.iter().chain(&sk.evs_rays) {
        let e = tree.edge(a, b).expect("edge");
        for t in [e.left, e.right].into_iter().flatten() {
            assert_eq!(
                solid_exact(&shape, &centroid(&tree, t)),
                Pip::Outside,
                "{name}"
            );
        }
    }
    for &(a, b) in &sk.evs_rays {
        let e = tree.edge(a, b).expect("edge");
        assert!(
            e.left.is_none() || e.right.is_none(),
            "{name}: a ray is a hull edge"
        );
    }
    // EVS vertices: the exact circumcenters lie in the closure of the external region
    // (condition 2), and the rounded ones are near them.
    for t in &sk.evs_vertices {
        let [a, b, c] = tree.triangle(*t).map(|v| tree.point(v));
        let exact = circumcenter_exact(a, b, c);
        assert_ne!(
            solid_exact(&shape, &exact),
            Pip::Inside,
            "{name}: EVS vertex inside"
        );
        let r = circumcenter(a, b, c);
        let ex = (rat(r.x) - &exact.x).abs();
        let ey = (rat(r.y) - &exact.y).abs();
        assert!(
            ex <= rat(2.0 * ulp(r.x)) && ey <= rat(2.0 * ulp(r.y)),
            "{name}: rounding"
        );
    }
}

#[test]
fn square_with_square_hole() {
    let contours = [
        rect(0.0, 0.0, 10.0, 10.0),
        reversed(rect(3.0, 3.0, 7.0, 7.0)),
    ];
    check_level("square with hole", &contours);
    let (tree, ids) = refined_level(&contours);
    let cls = classify(&tree, &ids).expect("classified");
    assert!(cls.num_internal() > 0 && cls.num_external() > 0);
    let sk = skeletons(&tree, &cls);
    // The hole is triangulated by external triangles; the ring has an IVS; the hull is the
    // outer square, all contour edges: no rays.
    assert!(!sk.ivs_edges.is_empty());
    assert!(sk.evs_rays.is_empty());
    // Exact point sides.
    assert_eq!(point_side(&tree, &cls, p(1.5, 1.25)), PointSide::Inside);
    assert_eq!(
        point_side(&tree, &cls, p(5.0, 5.0 + 1e-9)),
        PointSide::Outside
    );
    assert_eq!(point_side(&tree, &cls, p(-1.0, 5.0)), PointSide::Outside);
    assert_eq!(
        point_side(&tree, &cls, p(0.0, 0.0)),
        PointSide::OnVertex(ids[0][0])
    );
    let on_edge = p(3.0, 3.0 + 1.0 / 1024.0 + 1.0 / 4096.0);
    assert_eq!(point_side(&tree, &cls, on_edge), PointSide::OnContour);
    assert_eq!(
        point_side(&tree, &cls, p(f64::NAN, 0.0)),
        PointSide::Inadmissible
    );
    assert_eq!(
        point_side(&tree, &cls, p(1e300, 0.0)),
        PointSide::Inadmissible
    );
}

#[test]
fn classification_of_various_levels() {
    check_level("star", &[star(50, 2.0, 10.0, 9)]);
    check_level(
        "nested depth 2",
        &[
            rect(0.0, 0.0, 20.0, 20.0),
            reversed(rect(2.0, 2.0, 18.0, 18.0)),
            rect(5.0, 5.0, 15.0, 15.0),
            reversed(rect(8.0, 8.0, 12.0, 12.0)),
        ],
    );
    check_level(
        "two stars",
        &[star(30, 1.0, 4.0, 1), {
            let s = star(30, 1.0, 4.0, 2);
            s.into_iter().map(|q| p(q.x + 12.0, q.y)).collect()
        }],
    );
}

#[test]
fn classification_errors_are_typed() {
    // Holes must be clockwise.
    let (tree, ids) = refined_level(&[rect(0.0, 0.0, 10.0, 10.0), rect(3.0, 3.0, 7.0, 7.0)]);
    assert!(matches!(
        classify(&tree, &ids),
        Err(SkeletonError::Orientation { contour: 1, .. })
    ));
    // Condition 0/1 must hold: find a star whose raw triangulation misses a contour edge.
    let mut seen_missing = false;
    for seed in 0..20 {
        let (tree, ids) = level(&[star(40, 1.0, 10.0, seed)]);
        let missing = (0..40).any(|i| tree.edge(ids[0][i], ids[0][(i + 1) % 40]).is_none());
        if missing {
            assert!(matches!(
                classify(&tree, &ids),
                Err(SkeletonError::ConditionMissing { .. })
            ));
            seen_missing = true;
        }
    }
    assert!(seen_missing);
}

#[test]
fn internal_points_from_a_branching_level() {
    // Level i: one square; level j: two rectangles with a gap (1 → 2 branching). The EVS of j
    // runs along the gap; its vertices inside i's square become internal points of i.
    let level_i = [rect(0.0, 0.0, 10.0, 10.0)];
    let level_j = [rect(0.0, 0.0, 4.0, 10.0), rect(6.0, 0.0, 10.0, 10.0)];
    let (tj, idj) = refined_level(&level_j);
    let clsj = classify(&tj, &idj).expect("j classified");
    let cand = evs_points(&tj, &clsj);
    assert!(!cand.is_empty());
    let (mut ti, mut idi) = refined_level(&level_i);
    let shape_i = polys(&ti, &idi);
    let inside: Vec<Point2> = cand
        .iter()
        .copied()
        .filter(|c| solid_exact(&shape_i, &rp(*c)) == Pip::Inside)
        .filter(|c| !ti.points().contains(c))
        .collect();
    assert!(!inside.is_empty(), "some EVS vertices of j fall inside i");
    let expected: Vec<Point2> = inside
        .iter()
        .copied()
        .filter(|c| !encroaches_exact(&shape_i, *c))
        .collect();
    assert!(!expected.is_empty());
    // The thesis's policy on a copy: every inside candidate, then the conditions again.
    let (mut ta, mut ida) = (ti.clone(), idi.clone());
    let all = add_internal_points_with(
        &mut ta,
        &mut ida,
        &cand,
        DEFAULT_MAX_ROUNDS,
        InternalPointPolicy::All,
    )
    .expect("all");
    assert_eq!(all.inserted.len(), inside.len());
    assert_eq!(all.encroaching, 0);
    ta.is_valid().expect("valid");
    check_conditions(&ta, &ida).expect("conditions after All");
    // The default: the encroaching ones are skipped, and the contours stay as they are.
    let n_before = ti.num_vertices();
    let contours_before = idi.clone();
    let stats = add_internal_points(&mut ti, &mut idi, &cand, DEFAULT_MAX_ROUNDS).expect("ok");
    assert_eq!(stats.candidates, cand.len());
    assert_eq!(stats.inserted.len(), expected.len(), "{stats:?}");
    assert_eq!(stats.encroaching, inside.len() - expected.len());
    assert_eq!(
        stats.conditions.added.len(),
        0,
        "non-encroaching points need no split"
    );
    assert_eq!(idi, contours_before);
    for v in &stats.inserted {
        let q = ti.point(*v);
        assert!(v.idx() >= n_before);
        assert!(expected.contains(&q));
        // In the gap of level j (closure of its external region), strictly inside level i.
        assert!(
            (4.0..=6.0).contains(&q.x) && q.y > 0.0 && q.y < 10.0,
            "{q:?}"
        );
        assert!(
            idi.iter().all(|c| !c.contains(v)),
            "internal points are not contour points"
        );
    }
    ti.is_valid().expect("valid tree");
    check_conditions(&ti, &idi).expect("conditions again");
    classify(&ti, &idi).expect("still classifiable");
}

#[test]
fn internal_points_between_offset_shapes() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for seed in 0..6 {
        let a = star(40, 5.0, 10.0, seed);
        let (dx, dy) = (rng.random_range(-4.0..4.0), rng.random_range(-4.0..4.0));
        let b: Vec<Point2> = star(40, 5.0, 10.0, seed + 100)
            .into_iter()
            .map(|q| p(q.x + dx, q.y + dy))
            .collect();
        let (tj, idj) = refined_level(&[b]);
        let clsj = classify(&tj, &idj).expect("classified");
        let cand = evs_points(&tj, &clsj);
        let (mut ti, mut idi) = refined_level(&[a]);
        let shape_i = polys(&ti, &idi);
        let inside = cand
            .iter()
            .filter(|c| {
                solid_exact(&shape_i, &rp(**c)) == Pip::Inside
                    && !ti.points().contains(c)
                    && !encroaches_exact(&shape_i, **c)
            })
            .count();
        let stats = add_internal_points(&mut ti, &mut idi, &cand, DEFAULT_MAX_ROUNDS)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert_eq!(stats.inserted.len(), inside, "seed {seed}");
        assert_eq!(
            stats.inserted.len()
                + stats.outside
                + stats.on_contour
                + stats.on_vertex
                + stats.inadmissible
                + stats.encroaching,
            cand.len()
        );
        for v in &stats.inserted {
            assert_eq!(solid_exact(&shape_i, &rp(ti.point(*v))), Pip::Inside);
        }
        ti.is_valid().expect("valid");
        check_conditions(&ti, &idi).expect("conditions");
        let cls = classify(&ti, &idi).expect("classified");
        // The internal points are vertices of internal triangles only.
        for v in &stats.inserted {
            for t in ti.vertex_triangles(*v) {
                assert_eq!(cls.side(t), Some(Side::Internal));
            }
        }
    }
}

fn points_of(tree: &DeloneTree, c: &[VertexId]) -> Vec<(u64, u64)> {
    c.iter()
        .map(|v| {
            let q = tree.point(*v);
            (q.x.to_bits(), q.y.to_bits())
        })
        .collect()
}

/// Rotates a cycle to start at its smallest element.
fn canonical(mut v: Vec<(u64, u64)>) -> Vec<(u64, u64)> {
    let i = (0..v.len()).min_by_key(|&i| v[i]).unwrap_or(0);
    v.rotate_left(i);
    v
}

#[test]
fn slab_internal_points_and_common_refinement() {
    // Level i is shared by the slab below (with level h) and the slab above (with level j):
    // each slab inserts different internal points, whose conditions split i's contour edges
    // differently; `sync_refinements` brings the two copies of i to one contour refinement.
    let mut differed = 0;
    for seed in 0..8 {
        let shift = |s: Vec<Point2>, dx: f64, dy: f64| -> Vec<Point2> {
            s.into_iter().map(|q| p(q.x + dx, q.y + dy)).collect()
        };
        let level_i = vec![star(40, 5.0, 10.0, seed)];
        let level_h = vec![shift(star(40, 5.0, 10.0, seed + 50), 3.0, -2.0)];
        let level_j = vec![shift(star(40, 5.0, 10.0, seed + 90), -3.0, 2.5)];
        let (mut ti_lo, mut ci_lo) = refined_level(&level_i); // i in the slab (h, i)
        let (mut ti_up, mut ci_up) = refined_level(&level_i); // i in the slab (i, j)
        let (mut th, mut ch) = refined_level(&level_h);
        let (mut tj, mut cj) = refined_level(&level_j);
        let below = slab_internal_points(
            &mut th,
            &mut ch,
            &mut ti_lo,
            &mut ci_lo,
            DEFAULT_MAX_ROUNDS,
            InternalPointPolicy::All,
        )
        .expect("slab (h, i)");
        let above = slab_internal_points(
            &mut ti_up,
            &mut ci_up,
            &mut tj,
            &mut cj,
            DEFAULT_MAX_ROUNDS,
            InternalPointPolicy::All,
        )
        .expect("slab (i, j)");
        assert!(!below.upper.inserted.is_empty() || !above.lower.inserted.is_empty());
        for (t, c) in [(&th, &ch), (&ti_lo, &ci_lo), (&ti_up, &ci_up), (&tj, &cj)] {
            check_conditions(t, c).expect("conditions after internal points");
        }
        let before_lo = canonical(points_of(&ti_lo, &ci_lo[0]));
        let before_up = canonical(points_of(&ti_up, &ci_up[0]));
        if before_lo != before_up {
            differed += 1;
        }
        let stats = sync_refinements(
            &mut ti_lo,
            &mut ci_lo,
            &mut ti_up,
            &mut ci_up,
            DEFAULT_MAX_ROUNDS,
        )
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let after_lo = canonical(points_of(&ti_lo, &ci_lo[0]));
        let after_up = canonical(points_of(&ti_up, &ci_up[0]));
        assert_eq!(
            after_lo, after_up,
            "seed {seed}: common refinement ({stats:?})"
        );
        // Both refinements survive in the common one.
        for q in before_lo.iter().chain(&before_up) {
            assert!(
                after_lo.contains(q),
                "seed {seed}: a contour point was lost"
            );
        }
        for (t, c) in [(&ti_lo, &ci_lo), (&ti_up, &ci_up)] {
            t.is_valid().expect("valid");
            check_conditions(t, c).expect("conditions after sync");
            classify(t, c).expect("classified after sync");
        }
        // Internal points stay in their own slab's copy.
        for v in &below.upper.inserted {
            let q = ti_lo.point(*v);
            assert!(!after_lo.contains(&(q.x.to_bits(), q.y.to_bits())));
        }
    }
    assert!(differed > 0, "some case needed a synchronisation");
}

/// Regular polygon of `n` vertices, radius `r`, counter-clockwise.
fn ngon(n: usize, r: f64) -> Vec<Point2> {
    (0..n)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            p(r * a.cos(), r * a.sin())
        })
        .collect()
}

/// The floor of a hole that ends (`evs_points_in_holes`): inside a regular 32-gon hole the EVS
/// vertices are, exactly, nearly one point, and rounded a cluster; each lies strictly inside
/// the hole (exact oracle). A level without holes has none, and a hole's count is exact.
/// Offered to the disc below as shadowed candidates, one of the cluster is inserted and every
/// other one is skipped; without shadowing all of them go in (the slivers the PSM's raising
/// could not move).
#[test]
fn hole_floor_candidates_are_one_point_per_cluster() {
    let disc = ngon(32, 2.0);
    let hole = reversed(ngon(32, 0.6));
    let (tj, idj) = refined_level(&[disc.clone(), hole.clone()]);
    assert_eq!(hole_count(&tj, &idj), 1);
    let clsj = classify(&tj, &idj).expect("classified");
    let floors = evs_points_in_holes(&tj, &clsj, &idj);
    assert!(floors.len() > 1, "a cluster, not one point: {floors:?}");
    for f in &floors {
        assert_eq!(pip_exact(&hole, &rp(*f)), Pip::Inside, "{f:?}");
        assert!(f.x.abs() < 1e-12 && f.y.abs() < 1e-12, "{f:?}");
    }
    let (td, idd) = refined_level(std::slice::from_ref(&disc));
    assert_eq!(hole_count(&td, &idd), 0);
    let clsd = classify(&td, &idd).expect("classified");
    assert!(evs_points_in_holes(&td, &clsd, &idd).is_empty());
    let (mut a, mut ida) = (td.clone(), idd.clone());
    let (shadowed, _) = add_internal_points_branching(
        &mut a,
        &mut ida,
        &floors,
        &[],
        &floors,
        false,
        DEFAULT_MAX_ROUNDS,
    )
    .expect("inserted");
    assert_eq!(shadowed.inserted.len(), 1, "{shadowed:?}");
    assert_eq!(shadowed.shadowed, floors.len() - 1);
    let (mut b, mut idb) = (td.clone(), idd.clone());
    let (all, _) = add_internal_points_branching(
        &mut b,
        &mut idb,
        &floors,
        &[],
        &[],
        false,
        DEFAULT_MAX_ROUNDS,
    )
    .expect("inserted");
    assert_eq!(all.inserted.len(), floors.len());
    assert_eq!(all.shadowed, 0);
}

/// `nearest_vertex` (the greedy walk of the shadowing) against the exact nearest vertex by
/// rational squared distances over all vertices, from every start, on random points, on a
/// grid (many ties: any vertex at the least distance is right) and on a regular polygon.
#[test]
fn nearest_vertex_is_an_exact_nearest_vertex() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(18);
    let random: Vec<Point2> = (0..60)
        .map(|_| p(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)))
        .collect();
    let grid: Vec<Point2> = (0..49).map(|k| p((k % 7) as f64, (k / 7) as f64)).collect();
    for pts in [random, grid, ngon(40, 1.5)] {
        let (tree, ids) = DeloneTree::from_points(&pts).expect("triangulated");
        let d2 = |a: Point2, q: Point2| {
            let (dx, dy) = (rat(a.x) - rat(q.x), rat(a.y) - rat(q.y));
            dx.clone() * dx + dy.clone() * dy
        };
        for _ in 0..40 {
            let q = p(rng.random_range(-1.5..7.5), rng.random_range(-1.5..7.5));
            let best = ids
                .iter()
                .map(|&v| d2(tree.point(v), q))
                .min()
                .expect("points");
            for &s in ids.iter().step_by(7) {
                let v = nearest_vertex(&tree, q, s);
                assert_eq!(d2(tree.point(v), q), best, "query {q:?} from {s:?}");
            }
        }
    }
}
