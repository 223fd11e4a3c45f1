//! Conditions 0/1 and 2 (thesis §5.1, §5.2, §6.1): on convex, non-convex, very thin,
//! co-circular and random star-shaped contours, after `satisfy_conditions` every contour edge is
//! a Delone edge and no obtuse angle faces a contour edge — both asserted with an independent
//! exact check (rationals); the added points lie within an ulp or so of the input edges; the
//! circumcenter of every triangle lies in the closure of its own region (confinement, eq. 5.3),
//! checked with exact rational circumcenters and point-in-polygon. Also the exact `dot_sign`
//! predicate (`predicates::dot`) and the constructions against rationals.

mod psm_level_common;

use delone::delone_tree::{DeloneTree, VertexId};
use delone::predicates::{Point2, Sign, bisector_crossing_side, dot_diff_sign, dot_sign};
use delone::psm::conditions::{
    AddedBy, ConditionError, DEFAULT_MAX_ROUNDS, check_conditions, midpoint, projection,
    satisfy_condition01, satisfy_conditions,
};
use psm_level_common::*;
use rand::{Rng, SeedableRng};
use rug::Rational;

/// Runs the conditions on `contours` and checks everything that must hold afterwards, with
/// oracles independent of the code under test. Returns the stats' point counts.
fn refine_and_check(name: &str, contours: &[Vec<Point2>]) -> (usize, usize) {
    let (mut tree, mut ids) = level(contours);
    let originals: Vec<Vec<VertexId>> = ids.clone();
    let stats = satisfy_conditions(&mut tree, &mut ids, DEFAULT_MAX_ROUNDS)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    tree.is_valid().unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(
        stats.added.len(),
        stats.condition01_points + stats.condition2_points,
        "{name}"
    );
    assert_eq!(
        tree.num_vertices(),
        originals.iter().map(|c| c.len()).sum::<usize>() + stats.added.len(),
        "{name}: every added vertex is new"
    );
    check_conditions(&tree, &ids).unwrap_or_else(|e| panic!("{name}: {e}"));

    for (k, c) in ids.iter().enumerate() {
        // The original vertices, in their cyclic order, with the added ones in between.
        let orig = &originals[k];
        let start = c
            .iter()
            .position(|v| *v == orig[0])
            .expect("first vertex kept");
        let rot: Vec<VertexId> = c[start..].iter().chain(&c[..start]).copied().collect();
        let mut j = 0;
        let mut seg_start = rot[0];
        for &v in &rot {
            if j < orig.len() && v == orig[j] {
                seg_start = v;
                j += 1;
                continue;
            }
            // An added vertex: between orig[j-1] and orig[j % len].
            let a = tree.point(seg_start);
            let b = tree.point(orig[j % orig.len()]);
            let q = tree.point(v);
            assert!(
                near_segment(a, b, q, 4.0),
                "{name}: added point {q:?} is not within 4 ulps of its edge {a:?}–{b:?}"
            );
        }
        assert_eq!(j, orig.len(), "{name}: original vertices kept in order");

        // Independent exact checks: Delone edge, and no obtuse angle in front (rationals).
        for i in 0..c.len() {
            let (a, b) = (c[i], c[(i + 1) % c.len()]);
            let e = tree
                .edge(a, b)
                .unwrap_or_else(|| panic!("{name}: contour edge {a:?}-{b:?} missing"));
            for t in [e.left, e.right].into_iter().flatten() {
                let apex = *tree
                    .triangle(t)
                    .iter()
                    .find(|v| **v != a && **v != b)
                    .expect("apex");
                let d = dot_exact(tree.point(a), tree.point(b), tree.point(apex));
                assert!(
                    d >= 0,
                    "{name}: obtuse angle at {apex:?} in front of {a:?}-{b:?}"
                );
            }
        }
    }

    // Confinement of circumcenters (eq. 5.3): each triangle's exact circumcenter lies in the
    // closure of the region the triangle belongs to (the region of its exact centroid).
    let refined: Vec<Vec<Point2>> = ids
        .iter()
        .map(|c| c.iter().map(|v| tree.point(*v)).collect())
        .collect();
    for t in tree.triangles() {
        let [a, b, c] = tree.triangle(t).map(|v| tree.point(v));
        let centroid = RPoint {
            x: (rat(a.x) + rat(b.x) + rat(c.x)) / 3,
            y: (rat(a.y) + rat(b.y) + rat(c.y)) / 3,
        };
        let side = solid_exact(&refined, &centroid);
        assert_ne!(side, Pip::Boundary, "{name}: centroid on a contour");
        let cc = circumcenter_exact(a, b, c);
        let cside = solid_exact(&refined, &cc);
        assert!(
            cside == side || cside == Pip::Boundary,
            "{name}: circumcenter of {a:?} {b:?} {c:?} is {cside:?}, triangle {side:?}"
        );
    }
    (stats.condition01_points, stats.condition2_points)
}

#[test]
fn dot_sign_matches_rationals() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let mut zeros = 0;
    for i in 0..20000 {
        let (a, b, c) = match i % 4 {
            0 => (
                p(rng.random_range(-1e3..1e3), rng.random_range(-1e3..1e3)),
                p(rng.random_range(-1e3..1e3), rng.random_range(-1e3..1e3)),
                p(rng.random_range(-1e3..1e3), rng.random_range(-1e3..1e3)),
            ),
            1 => {
                // Thales: integer points on the circle of diameter ab, perturbed by ulps.
                let a = p(-5.0, 0.0);
                let b = p(5.0, 0.0);
                let base: (f64, f64) = [(3.0, 4.0), (-4.0, 3.0), (0.0, 5.0), (4.0, -3.0)][i % 3];
                let k = rng.random_range(-3i64..=3);
                let x = f64::from_bits((base.0 + 10.0).to_bits().wrapping_add(k as u64)) - 10.0;
                (a, b, p(x, base.1))
            }
            2 => {
                // Right angles on a scaled integer grid, plus 1-ulp nudges.
                let s: f64 = rng.random_range(1e-3..1e3);
                let u = (
                    rng.random_range(-20i32..20) as f64,
                    rng.random_range(-20i32..20) as f64,
                );
                let c = p(s * 0.5, s * 0.25);
                let a = p(c.x + s * u.0, c.y + s * u.1);
                let b = p(c.x - s * u.1, c.y + s * u.0);
                let nudge = |v: f64, k: i64| f64::from_bits((v.to_bits() as i64 + k) as u64);
                let k = rng.random_range(-1i64..=1);
                (a, p(nudge(b.x, k), b.y), c)
            }
            _ => {
                let x = rng.random_range(-1.0..1.0) * 1e-30;
                (p(x, 1e-30), p(-x, -1e-30), p(1e-31, x))
            }
        };
        let exact = dot_exact(a, b, c);
        let want = match exact.cmp0() {
            std::cmp::Ordering::Less => Sign::Negative,
            std::cmp::Ordering::Equal => Sign::Zero,
            std::cmp::Ordering::Greater => Sign::Positive,
        };
        if want == Sign::Zero {
            zeros += 1;
        }
        assert_eq!(dot_sign(a, b, c), want, "case {i}: {a:?} {b:?} {c:?}");
    }
    assert!(zeros > 100, "degenerate cases exercised: {zeros}");
}

#[test]
fn midpoint_is_correctly_rounded_and_projection_within_an_ulp() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    for i in 0..5000 {
        let s = 10f64.powi(rng.random_range(-6..8));
        let a = p(
            s * rng.random_range(-1.0..1.0),
            s * rng.random_range(-1.0..1.0),
        );
        let b = p(
            s * rng.random_range(-1.0..1.0),
            s * rng.random_range(-1.0..1.0),
        );
        let c = p(
            s * rng.random_range(-1.0..1.0),
            s * rng.random_range(-1.0..1.0),
        );
        let m = midpoint(a, b);
        let ex_x: Rational = (rat(a.x) + rat(b.x)) / 2;
        let ex_y: Rational = (rat(a.y) + rat(b.y)) / 2;
        for (got, ex) in [(m.x, ex_x), (m.y, ex_y)] {
            let err: Rational = (rat(got) - ex).abs();
            let half: Rational = rat(ulp(got)) / 2;
            assert!(
                err <= half,
                "case {i}: midpoint coordinate {got} not correctly rounded"
            );
        }
        let q = projection(a, b, c);
        let (ra, rb, rc) = (rp(a), rp(b), rp(c));
        let dx = Rational::from(&rb.x - &ra.x);
        let dy = Rational::from(&rb.y - &ra.y);
        let t = (Rational::from(&rc.x - &ra.x) * &dx + Rational::from(&rc.y - &ra.y) * &dy)
            / (Rational::from(&dx * &dx) + Rational::from(&dy * &dy));
        let ex = ra.x + Rational::from(&t * &dx);
        let ey = ra.y + t * &dy;
        assert!(
            (rat(q.x) - ex).abs() <= rat(ulp(q.x)),
            "case {i}: projection x"
        );
        assert!(
            (rat(q.y) - ey).abs() <= rat(ulp(q.y)),
            "case {i}: projection y"
        );
    }
}

#[test]
fn convex_polygons() {
    refine_and_check("square", &[rect(0.0, 0.0, 1.0, 1.0)]);
    refine_and_check("long rectangle", &[rect(0.0, 0.0, 100.0, 1.0)]);
    let (_, c2) = refine_and_check(
        "obtuse triangle",
        &[vec![p(0.0, 0.0), p(10.0, 0.0), p(5.0, 0.5)]],
    );
    assert!(c2 > 0, "the apex faces the long edge at an obtuse angle");
    refine_and_check("hexagon", &[star(6, 3.0, 3.0001, 1)]);
}

#[test]
fn non_convex_polygons() {
    let l_shape = vec![
        p(0.0, 0.0),
        p(4.0, 0.0),
        p(4.0, 1.0),
        p(1.0, 1.0),
        p(1.0, 4.0),
        p(0.0, 4.0),
    ];
    refine_and_check("L", &[l_shape]);
    // A comb: long teeth whose tips see across the gaps.
    let mut comb = vec![p(0.0, 0.0), p(21.0, 0.0)];
    for i in (0..10).rev() {
        let x = 2.0 * i as f64 + 1.0;
        comb.push(p(x + 1.0, 10.0));
        comb.push(p(x + 0.5, 10.0));
        comb.push(p(x + 0.5, 1.0));
        comb.push(p(x, 1.0));
    }
    comb.push(p(0.0, 10.0));
    refine_and_check("comb", &[comb]);
    let mut c01 = 0;
    for seed in 0..30 {
        c01 += refine_and_check(&format!("star {seed}"), &[star(40, 1.0, 10.0, seed)]).0;
    }
    assert!(c01 > 0, "random stars need midpoints");
}

#[test]
fn very_thin_polygons() {
    // A sliver: two long nearly coincident chains with staggered vertices.
    let n = 50;
    let mut sliver: Vec<Point2> = (0..=n).map(|i| p(i as f64, 0.0)).collect();
    for i in (0..n).rev() {
        sliver.push(p(i as f64 + 0.5, 1e-3));
    }
    let (_, c2) = refine_and_check("sliver", &[sliver]);
    assert!(c2 > 0, "obtuse angles across the sliver");
    // A needle triangle.
    refine_and_check(
        "needle",
        &[vec![p(0.0, 0.0), p(1000.0, 0.0), p(500.0, 1e-6)]],
    );
    // A thin wedge with a far vertex.
    refine_and_check(
        "wedge",
        &[vec![p(0.0, 0.0), p(1.0, 1e-4), p(1e3, 0.5), p(1.0, 2e-4)]],
    );
    // Thinner: the obtuse apex (1, 1e-9) faces the edge (1, 2e-9)–(0, 0) but its foot is
    // 2e-18 from the endpoint, not representable. The edge is then halved instead, and the
    // halves again, towards the wedge's apex (0, 0), each half faced by an obtuse angle across
    // the 1e-9 rad wedge, 52 times in a row at most (the mantissa's width): the 52nd half
    // ends at 2^-52 (1, 2e-9), where the projection rounds onto that end and its typed error
    // stands, not a loop, a panic or coordinates driven out of the exact range.
    let (mut tree, mut ids) = level(&[vec![p(0.0, 0.0), p(1.0, 1e-9), p(1e6, 0.5), p(1.0, 2e-9)]]);
    let h = (-52f64).exp2();
    match satisfy_conditions(&mut tree, &mut ids, DEFAULT_MAX_ROUNDS) {
        Err(ConditionError::SplitPointExists { by, x, y, .. }) => {
            assert_eq!((by, x, y), (AddedBy::Condition2, h, 2e-9 * h));
        }
        other => panic!("expected SplitPointExists, got {other:?}"),
    }
}

/// Condition 2 where the apex's projection rounds onto an endpoint of the edge it faces: a
/// contour corner a hair less than square, its short side 1e-9 long (a slicer's plane a
/// hair from a mesh vertex writes such pairs; `delone slice` of a float32 mesh did). The
/// edge is halved instead (`condition2_midpoints`), a few times, until no obtuse angle faces
/// it; before, the level was refused (`SplitPointExists`).
#[test]
fn condition2_halves_an_edge_whose_foot_rounds_to_its_end() {
    let p = Point2::new;
    let (a, b) = (p(1.0, 1.0), p(4.0, 5.0));
    // c = a + 1e-9 n + t d (n, d: the unit normal and direction of a → b), t between h²/|ab|
    // (the angle at c obtuse) and an ulp (the foot rounds to a): searched among the f64
    // neighbours of the rounded point, the conditions decided exactly.
    let base = p(1.0 - 0.8e-9, 1.0 + 0.6e-9);
    let c = (-64..=64)
        .flat_map(|i| (-64..=64).map(move |j| (i, j)))
        .map(|(i, j): (i64, i64)| {
            let step = |v: f64, k: i64| f64::from_bits((v.to_bits() as i64 + k) as u64);
            p(step(base.x, i), step(base.y, j))
        })
        .find(|&c| dot_sign(a, b, c) == Sign::Negative && projection(a, b, c) == a)
        .expect("an apex whose foot rounds to a");
    // c → a → b → d: the short side c–a, the corner at a, the edge a → b faced by c.
    let contour = vec![c, a, b, p(0.0, 5.0)];
    let (mut tree, mut ids) = level(std::slice::from_ref(&contour));
    let stats = satisfy_conditions(&mut tree, &mut ids, DEFAULT_MAX_ROUNDS)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(stats.condition2_midpoints > 0, "{stats:?}");
    refine_and_check("square corner, short side", &[contour]);
}

#[test]
fn co_circular_polygons() {
    // The 12 integer points of the circle x² + y² = 25, counter-clockwise.
    let ring: Vec<Point2> = [
        (5, 0),
        (4, 3),
        (3, 4),
        (0, 5),
        (-3, 4),
        (-4, 3),
        (-5, 0),
        (-4, -3),
        (-3, -4),
        (0, -5),
        (3, -4),
        (4, -3),
    ]
    .iter()
    .map(|&(x, y)| p(x as f64, y as f64))
    .collect();
    refine_and_check("12-gon on a circle", std::slice::from_ref(&ring));
    // Integer octagon (co-circular in pairs) and a "Pac-Man" through the center.
    let octagon: Vec<Point2> = [
        (1, 0),
        (2, 0),
        (3, 1),
        (3, 2),
        (2, 3),
        (1, 3),
        (0, 2),
        (0, 1),
    ]
    .iter()
    .map(|&(x, y)| p(x as f64, y as f64))
    .collect();
    refine_and_check("integer octagon", &[octagon]);
    let mut pacman = vec![p(0.0, 0.0)];
    pacman.extend(ring[1..10].iter().copied());
    refine_and_check("pac-man", &[pacman]);
    // Concentric: a square inside a co-circular ring (a hole, clockwise).
    refine_and_check(
        "ring with square hole",
        &[ring, reversed(rect(-1.0, -1.0, 1.0, 1.0))],
    );
    // An integer staircase: co-circular grid cells everywhere.
    let mut stairs = vec![p(0.0, 0.0), p(6.0, 0.0)];
    for i in (0..6).rev() {
        stairs.push(p(i as f64 + 1.0, 6.0 - i as f64));
        stairs.push(p(i as f64, 6.0 - i as f64));
    }
    stairs.pop();
    refine_and_check("staircase", &[stairs]);
}

#[test]
fn nested_and_several_contours() {
    refine_and_check(
        "square with hole",
        &[
            rect(0.0, 0.0, 10.0, 10.0),
            reversed(rect(3.0, 3.0, 7.0, 7.0)),
        ],
    );
    refine_and_check(
        "two close squares",
        &[rect(0.0, 0.0, 10.0, 10.0), rect(10.001, 0.5, 20.0, 9.5)],
    );
    refine_and_check(
        "thin ring",
        &[star(60, 10.0, 10.5, 3), reversed(star(60, 9.9, 9.9001, 4))],
    );
}

#[test]
fn condition01_alone_and_round_cap() {
    let comb = star(40, 1.0, 10.0, 0);
    let (mut tree, mut ids) = level(std::slice::from_ref(&comb));
    let s = satisfy_condition01(&mut tree, &mut ids, DEFAULT_MAX_ROUNDS).expect("converges");
    assert!(s.condition01_points > 0);
    assert_eq!(s.condition2_points, 0);
    assert!(s.added.iter().all(|(_, by)| *by == AddedBy::Condition01));
    for c in &ids {
        for i in 0..c.len() {
            assert!(tree.edge(c[i], c[(i + 1) % c.len()]).is_some());
        }
    }
    // With no rounds allowed, the same input is a typed error, not a loop.
    let (mut tree, mut ids) = level(&[comb]);
    let before = ids.clone();
    match satisfy_conditions(&mut tree, &mut ids, 0) {
        Err(ConditionError::RoundLimit { pending01, .. }) => assert!(pending01 > 0),
        other => panic!("expected RoundLimit, got {other:?}"),
    }
    assert_eq!(ids, before, "nothing inserted with a zero cap");
}

#[test]
fn invalid_contours_are_typed_errors() {
    let (mut tree, _) = level(&[rect(0.0, 0.0, 1.0, 1.0)]);
    let mut two = vec![vec![VertexId(0), VertexId(1)]];
    assert!(matches!(
        satisfy_conditions(&mut tree, &mut two, 10),
        Err(ConditionError::InvalidContour { contour: 0, .. })
    ));
    let mut unknown = vec![vec![VertexId(0), VertexId(1), VertexId(99)]];
    assert!(matches!(
        satisfy_conditions(&mut tree, &mut unknown, 10),
        Err(ConditionError::InvalidContour { .. })
    ));
    let mut shared = vec![
        vec![VertexId(0), VertexId(1), VertexId(2)],
        vec![VertexId(2), VertexId(3), VertexId(0)],
    ];
    assert!(matches!(
        satisfy_conditions(&mut tree, &mut shared, 10),
        Err(ConditionError::InvalidContour { contour: 1, .. })
    ));
    let _ = DeloneTree::new();
}

/// `dot_diff_sign(a, b, c, d)` = sign of (a − b)·(c − d), the general form behind `dot_sign`
/// and `cmp_along`, against exact rationals: random points, and perpendicular integer
/// directions at random scales nudged by one ulp (zeros and near-zeros).
#[test]
fn dot_diff_sign_matches_rationals() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(12);
    let mut zeros = 0;
    for i in 0..20000 {
        let (a, b, c, d) = if i % 2 == 0 {
            let mut q = || p(rng.random_range(-1e3..1e3), rng.random_range(-1e3..1e3));
            (q(), q(), q(), q())
        } else {
            let s: f64 = rng.random_range(1e-3..1e3);
            let u = (
                rng.random_range(-20i32..20) as f64,
                rng.random_range(-20i32..20) as f64,
            );
            let b = p(s * 0.25, -s * 0.5);
            let d = p(-s * 0.75, s * 0.125);
            let a = p(b.x + s * u.0, b.y + s * u.1);
            let nudge = |v: f64, k: i64| f64::from_bits((v.to_bits() as i64 + k) as u64);
            let k = rng.random_range(-1i64..=1);
            let c = p(nudge(d.x - s * u.1, k), d.y + s * u.0);
            (a, b, c, d)
        };
        let r = |q: Point2| {
            (
                rug::Rational::from_f64(q.x).unwrap(),
                rug::Rational::from_f64(q.y).unwrap(),
            )
        };
        let (ra, rb, rc, rd) = (r(a), r(b), r(c), r(d));
        let exact = rug::Rational::from(&ra.0 - &rb.0) * rug::Rational::from(&rc.0 - &rd.0)
            + rug::Rational::from(&ra.1 - &rb.1) * rug::Rational::from(&rc.1 - &rd.1);
        let want = match exact.cmp0() {
            std::cmp::Ordering::Less => Sign::Negative,
            std::cmp::Ordering::Equal => Sign::Zero,
            std::cmp::Ordering::Greater => Sign::Positive,
        };
        zeros += usize::from(want == Sign::Zero);
        assert_eq!(
            dot_diff_sign(a, b, c, d),
            want,
            "case {i}: {a:?} {b:?} {c:?} {d:?}"
        );
    }
    assert!(zeros > 100, "degenerate cases exercised: {zeros}");
}

/// `bisector_crossing_side(a, b, c, d)`: the side of `a → b` on which the perpendicular
/// bisectors of `ab` and `cd` cross, against exact rationals computed independently of the
/// predicate's formula — the crossing `v` solved from `2 v·(b − a) = |b|² − |a|²` and
/// `2 v·(d − c) = |d|² − |c|²` by Cramer's rule, then `orient2d(a, b, v)`. Random points;
/// crossings exactly on the line (`cd` symmetric about the midpoint of `ab`) and one ulp off;
/// parallel bisectors (`None`).
#[test]
fn bisector_crossing_side_matches_rationals() {
    use rug::Rational as Q;
    let mut rng = rand::rngs::StdRng::seed_from_u64(13);
    let (mut zeros, mut parallel) = (0, 0);
    for i in 0..20000 {
        let (a, b, c, d) = match i % 3 {
            0 => {
                let mut q = || p(rng.random_range(-1e3..1e3), rng.random_range(-1e3..1e3));
                (q(), q(), q(), q())
            }
            1 => {
                // Midpoint m exact; c, d = m + u and m + u turned a quarter: |m − c| = |m − d|,
                // so the bisector of cd passes through m, on the line of ab.
                let s = 2f64.powi(rng.random_range(-8..8));
                let mut int = || rng.random_range(-40i32..40) as f64 * s;
                let (ax, ay, bx, by) = (2.0 * int(), 2.0 * int(), 2.0 * int(), 2.0 * int());
                let m = p(0.5 * (ax + bx), 0.5 * (ay + by));
                let (ux, uy) = (int(), int());
                // One ulp off (0 is not nudged: its neighbours are subnormal, outside the
                // predicates' exact range).
                let nudge = |v: f64, k: i64| {
                    if v == 0.0 {
                        v
                    } else {
                        f64::from_bits((v.to_bits() as i64 + k) as u64)
                    }
                };
                let k = rng.random_range(-1i64..=1);
                (
                    p(ax, ay),
                    p(bx, by),
                    p(nudge(m.x + ux, k), m.y + uy),
                    p(m.x - uy, m.y + ux),
                )
            }
            _ => {
                // cd parallel to ab: d − c an integer multiple of b − a.
                let mut int = || rng.random_range(-40i32..40) as f64;
                let (a, b) = (p(int(), int()), p(int(), int()));
                let c = p(int(), int());
                let k = int();
                (a, b, c, p(c.x + k * (b.x - a.x), c.y + k * (b.y - a.y)))
            }
        };
        let r = |q: Point2| (Q::from_f64(q.x).unwrap(), Q::from_f64(q.y).unwrap());
        let (ra, rb, rc, rd) = (r(a), r(b), r(c), r(d));
        let sq = |q: &(Q, Q)| Q::from(&q.0 * &q.0) + Q::from(&q.1 * &q.1);
        // Rows: 2 (b − a), 2 (d − c); right-hand sides |b|² − |a|², |d|² − |c|².
        let (m11, m12) = (Q::from(&rb.0 - &ra.0) * 2u32, Q::from(&rb.1 - &ra.1) * 2u32);
        let (m21, m22) = (Q::from(&rd.0 - &rc.0) * 2u32, Q::from(&rd.1 - &rc.1) * 2u32);
        let (r1, r2) = (sq(&rb) - sq(&ra), sq(&rd) - sq(&rc));
        let det = Q::from(&m11 * &m22) - Q::from(&m12 * &m21);
        let got = bisector_crossing_side(a, b, c, d);
        if det.cmp0().is_eq() {
            parallel += 1;
            assert_eq!(got, None, "case {i}: {a:?} {b:?} {c:?} {d:?}");
            continue;
        }
        let vx = (Q::from(&r1 * &m22) - Q::from(&m12 * &r2)) / &det;
        let vy = (Q::from(&m11 * &r2) - Q::from(&r1 * &m21)) / &det;
        let orient = Q::from(&rb.0 - &ra.0) * (vy - &ra.1) - Q::from(&rb.1 - &ra.1) * (vx - &ra.0);
        let want = match orient.cmp0() {
            std::cmp::Ordering::Less => Sign::Negative,
            std::cmp::Ordering::Equal => Sign::Zero,
            std::cmp::Ordering::Greater => Sign::Positive,
        };
        zeros += usize::from(want == Sign::Zero);
        assert_eq!(got, Some(want), "case {i}: {a:?} {b:?} {c:?} {d:?}");
    }
    assert!(
        zeros > 500 && parallel > 1000,
        "zeros {zeros}, parallel {parallel}"
    );
}
