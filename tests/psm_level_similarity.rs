//! 2DSS (thesis chapter 3): mapping groups, Φ groups and the filters of §3.3.1 and §3.3.2 on
//! small synthetic levels whose expected groups follow from the geometry by hand; the overlap
//! area against an independent exact rational oracle (convex clipping in `rug` rationals).

use delone::predicates::Point2;
use delone::psm::similarity::{
    DEFAULT_THRESHOLD, FilterReason, HoleDecision, LevelShape, PhiSide, RegionKind, Similarity,
    mapping_groups, overlap_area,
};
use rand::{Rng, SeedableRng};
use rug::Rational;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

/// Axis-aligned rectangle, counter-clockwise.
fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point2> {
    vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)]
}

fn cw(mut v: Vec<Point2>) -> Vec<Point2> {
    v.reverse();
    v
}

fn edges(poly: &[Point2]) -> Vec<(Point2, Point2)> {
    (0..poly.len())
        .map(|i| (poly[i], poly[(i + 1) % poly.len()]))
        .collect()
}

fn run(
    lc: &[Vec<Point2>],
    lp: &[Option<usize>],
    uc: &[Vec<Point2>],
    up: &[Option<usize>],
) -> Similarity {
    mapping_groups(
        LevelShape {
            contours: lc,
            parent: lp,
        },
        LevelShape {
            contours: uc,
            parent: up,
        },
        DEFAULT_THRESHOLD,
    )
    .expect("valid levels")
}

// ---- exact oracle: area of the intersection of two convex polygons, in rationals ----------

type Q = (Rational, Rational);

fn q(p: Point2) -> Q {
    (
        Rational::from_f64(p.x).unwrap(),
        Rational::from_f64(p.y).unwrap(),
    )
}

fn cross(o: &Q, a: &Q, b: &Q) -> Rational {
    let ax = Rational::from(&a.0 - &o.0);
    let ay = Rational::from(&a.1 - &o.1);
    let bx = Rational::from(&b.0 - &o.0);
    let by = Rational::from(&b.1 - &o.1);
    ax * by - ay * bx
}

/// Sutherland–Hodgman clipping of `subject` by the convex counter-clockwise `clip`, exact.
fn clip_exact(subject: &[Point2], clip: &[Point2]) -> Vec<Q> {
    let mut out: Vec<Q> = subject.iter().map(|&v| q(v)).collect();
    let cl: Vec<Q> = clip.iter().map(|&v| q(v)).collect();
    for i in 0..cl.len() {
        let (a, b) = (&cl[i], &cl[(i + 1) % cl.len()]);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let cur = &input[j];
            let prev = &input[(j + input.len() - 1) % input.len()];
            let sc = cross(a, b, cur);
            let sp = cross(a, b, prev);
            let inside_c = sc >= 0;
            let inside_p = sp >= 0;
            if inside_c != inside_p {
                let t = sp.clone() / (sp.clone() - &sc);
                let x = t.clone() * (cur.0.clone() - &prev.0) + &prev.0;
                let y = t.clone() * (cur.1.clone() - &prev.1) + &prev.1;
                out.push((x, y));
            }
            if inside_c {
                out.push(cur.clone());
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

fn area_exact(poly: &[Q]) -> Rational {
    let mut s = Rational::new();
    for i in 0..poly.len() {
        let (a, b) = (&poly[i], &poly[(i + 1) % poly.len()]);
        s += Rational::from(&a.0 * &b.1) - Rational::from(&a.1 * &b.0);
    }
    s / 2
}

fn convex_hull(mut pts: Vec<Point2>) -> Vec<Point2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    let turn = |o: Point2, a: Point2, b: Point2| {
        delone::predicates::orient2d(o, a, b) == delone::predicates::Sign::Positive
    };
    let mut lower: Vec<Point2> = Vec::new();
    for &v in &pts {
        while lower.len() >= 2 && !turn(lower[lower.len() - 2], lower[lower.len() - 1], v) {
            lower.pop();
        }
        lower.push(v);
    }
    let mut upper: Vec<Point2> = Vec::new();
    for &v in pts.iter().rev() {
        while upper.len() >= 2 && !turn(upper[upper.len() - 2], upper[upper.len() - 1], v) {
            upper.pop();
        }
        upper.push(v);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

#[test]
fn overlap_area_of_rectangles() {
    let a = rect(0.0, 0.0, 2.0, 2.0);
    let b = rect(1.0, 1.0, 3.0, 3.0);
    assert!((overlap_area(&edges(&a), &edges(&b)) - 1.0).abs() < 1e-12);
    // A hole (clockwise) subtracts; disjoint gives zero; identical gives the area.
    assert!((overlap_area(&edges(&a), &edges(&a)) - 4.0).abs() < 1e-12);
    assert!(overlap_area(&edges(&a), &edges(&rect(5.0, 5.0, 6.0, 6.0))).abs() < 1e-12);
    let mut ring = edges(&rect(0.0, 0.0, 10.0, 10.0));
    ring.extend(edges(&cw(rect(2.0, 2.0, 8.0, 8.0))));
    assert!((overlap_area(&ring, &edges(&rect(0.0, 0.0, 5.0, 5.0))) - (25.0 - 9.0)).abs() < 1e-9);
}

#[test]
fn overlap_area_matches_exact_convex_clipping() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for case in 0..200 {
        let mk = |rng: &mut rand::rngs::StdRng| {
            let cx: f64 = rng.random_range(-5.0..5.0);
            let cy: f64 = rng.random_range(-5.0..5.0);
            let n = rng.random_range(3..12);
            let pts: Vec<Point2> = (0..n)
                .map(|_| {
                    p(
                        cx + rng.random_range(-4.0..4.0),
                        cy + rng.random_range(-4.0..4.0),
                    )
                })
                .collect();
            convex_hull(pts)
        };
        let a = mk(&mut rng);
        let b = mk(&mut rng);
        if a.len() < 3 || b.len() < 3 {
            continue;
        }
        let exact = area_exact(&clip_exact(&a, &b)).to_f64();
        let got = overlap_area(&edges(&a), &edges(&b));
        assert!(
            (got - exact).abs() <= 1e-9 * (1.0 + exact.abs()),
            "case {case}: overlap {got} vs exact {exact}\na = {a:?}\nb = {b:?}"
        );
    }
}

#[test]
fn branching_one_to_two_is_one_group() {
    let lower = vec![rect(0.0, 0.0, 10.0, 4.0)];
    let upper = vec![rect(1.0, 1.0, 4.0, 3.0), cw(rect(6.0, 1.0, 9.0, 3.0))];
    let s = run(&lower, &[None], &upper, &[None, None]);
    assert_eq!(s.groups.len(), 1, "{s:?}");
    let g = &s.groups[0];
    assert_eq!(g.kind, RegionKind::Solid);
    assert_eq!(g.lower, vec![0]);
    assert_eq!(g.upper, vec![0, 1]);
    assert_eq!(g.phi(), None);
    assert!(s.filtered.is_empty());
}

#[test]
fn nested_annuli_keep_the_solid_group_and_drop_the_redundant_hole_group() {
    // Lower: square with a square hole; upper: the same, shifted a little. The holes match
    // each other (non-solid group) and are also walls of the solid group: redundant.
    let lower = vec![rect(0.0, 0.0, 10.0, 10.0), cw(rect(3.0, 3.0, 7.0, 7.0))];
    let upper = vec![rect(0.5, 0.0, 10.5, 10.0), rect(3.5, 3.0, 7.5, 7.0)]; // hole given ccw
    let s = run(&lower, &[None, Some(0)], &upper, &[None, Some(0)]);
    assert_eq!(s.groups.len(), 1, "{s:?}");
    let g = &s.groups[0];
    assert_eq!(g.kind, RegionKind::Solid);
    assert_eq!((g.lower.clone(), g.upper.clone()), (vec![0, 1], vec![0, 1]));
    assert_eq!(g.level, 0);
    assert_eq!(s.filtered.len(), 1, "{s:?}");
    let (h, why) = &s.filtered[0];
    assert_eq!(*why, FilterReason::Redundant);
    assert_eq!(h.kind, RegionKind::NonSolid);
    assert_eq!(
        (h.lower_regions.clone(), h.upper_regions.clone()),
        (vec![1], vec![1])
    );
    assert!(s.phi_holes.is_empty());
}

#[test]
fn a_contour_that_ends_gets_a_phi_group() {
    let lower = vec![rect(0.0, 0.0, 4.0, 4.0), rect(10.0, 0.0, 14.0, 4.0)];
    let upper = vec![rect(0.5, 0.5, 3.5, 3.5)];
    let s = run(&lower, &[None, None], &upper, &[None]);
    assert_eq!(s.groups.len(), 2, "{s:?}");
    let skin = s.groups.iter().find(|g| g.phi().is_none()).expect("a skin");
    assert_eq!((skin.lower.clone(), skin.upper.clone()), (vec![0], vec![0]));
    let cap = s.groups.iter().find(|g| g.phi().is_some()).expect("a cap");
    assert_eq!(cap.phi(), Some(PhiSide::Upper));
    assert_eq!(cap.lower, vec![1]);
    assert!(cap.upper.is_empty());
    // And the other way round: a contour that starts.
    let s = run(&upper, &[None], &lower, &[None, None]);
    let cap = s.groups.iter().find(|g| g.phi().is_some()).expect("a cap");
    assert_eq!(cap.phi(), Some(PhiSide::Lower));
    assert_eq!(cap.upper, vec![1]);
}

#[test]
fn a_hole_that_closes_is_tiled_and_stays_in_the_solid_group() {
    // §3.3.1 rule 2: the hole of the lower level is covered by the upper solid.
    let lower = vec![rect(0.0, 0.0, 10.0, 10.0), cw(rect(3.0, 3.0, 7.0, 7.0))];
    let upper = vec![rect(0.0, 0.0, 10.0, 10.0)];
    let s = run(&lower, &[None, Some(0)], &upper, &[None]);
    assert_eq!(s.phi_holes.len(), 1, "{s:?}");
    let h = s.phi_holes[0];
    assert_eq!(
        (h.side, h.contour, h.decision),
        (PhiSide::Upper, 1, HoleDecision::Tiled)
    );
    assert!((h.coverage - 1.0).abs() < 1e-12);
    assert_eq!(s.groups.len(), 1);
    assert_eq!(
        (s.groups[0].lower.clone(), s.groups[0].upper.clone()),
        (vec![0, 1], vec![0])
    );
    assert!(
        s.filtered
            .iter()
            .all(|(_, r)| *r == FilterReason::Redundant)
    );
}

#[test]
fn a_hole_over_empty_space_is_ignored() {
    // §3.3.1 rule 3: the upper level is a "C" whose slot leaves the lower hole uncovered.
    let lower = vec![rect(0.0, 0.0, 10.0, 10.0), cw(rect(4.0, 4.0, 6.0, 6.0))];
    let upper = vec![vec![
        p(0.0, 0.0),
        p(10.0, 0.0),
        p(10.0, 10.0),
        p(6.0, 10.0),
        p(6.0, 4.0),
        p(4.0, 4.0),
        p(4.0, 10.0),
        p(0.0, 10.0),
    ]];
    let s = run(&lower, &[None, Some(0)], &upper, &[None]);
    assert_eq!(s.phi_holes.len(), 1, "{s:?}");
    assert_eq!(s.phi_holes[0].decision, HoleDecision::Ignored);
    assert!(s.phi_holes[0].coverage < 1e-12);
    assert!(
        s.filtered
            .iter()
            .any(|(g, r)| *r == FilterReason::Ignored && g.lower == vec![1])
    );
    assert_eq!(s.groups.len(), 1);
    assert_eq!(s.groups[0].lower, vec![0, 1]);
}

#[test]
fn rule_one_discards_holes_whose_parents_are_not_mapped() {
    // Thin rings offset so that the rings barely overlap (ratio 2/36 < 0.1) while the holes do
    // (36/64): the hole group's parents are in different (Φ) solid groups.
    let lower = vec![rect(0.0, 0.0, 10.0, 10.0), cw(rect(1.0, 1.0, 9.0, 9.0))];
    let upper = vec![rect(2.0, 2.0, 12.0, 12.0), cw(rect(3.0, 3.0, 11.0, 11.0))];
    let s = run(&lower, &[None, Some(0)], &upper, &[None, Some(0)]);
    assert!(
        s.filtered
            .iter()
            .any(|(g, r)| *r == FilterReason::ParentsNotMapped && g.kind == RegionKind::NonSolid),
        "{s:?}"
    );
    assert_eq!(s.groups.len(), 2, "{s:?}");
    assert!(s.groups.iter().all(|g| g.phi().is_some()));
}

#[test]
fn bad_forests_are_typed_errors() {
    let c = vec![rect(0.0, 0.0, 1.0, 1.0), rect(2.0, 0.0, 3.0, 1.0)];
    let ok = LevelShape {
        contours: &c,
        parent: &[None, None],
    };
    let cyc = LevelShape {
        contours: &c,
        parent: &[Some(1), Some(0)],
    };
    let short = LevelShape {
        contours: &c,
        parent: &[None],
    };
    assert!(mapping_groups(cyc, ok, 0.1).is_err());
    assert!(mapping_groups(ok, short, 0.1).is_err());
    assert!(mapping_groups(ok, ok, 0.7).is_err());
    let flat = vec![vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)]];
    let flat = LevelShape {
        contours: &flat,
        parent: &[None],
    };
    assert!(mapping_groups(ok, flat, 0.1).is_err());
}

#[test]
fn nesting_depth_three_islands_and_a_closing_hole() {
    // Lower: A ⊃ hole B ⊃ island F ⊃ hole G; upper: the same without G (cf. thesis fig. 3.2,
    // regions (F G) vs (7) and (G) vs Φ). The solid groups survive, the hole groups are
    // redundant, G is tiled.
    let lower = vec![
        rect(0.0, 0.0, 20.0, 20.0),
        cw(rect(2.0, 2.0, 18.0, 18.0)),
        rect(5.0, 5.0, 15.0, 15.0),
        cw(rect(8.0, 8.0, 12.0, 12.0)),
    ];
    let upper = vec![
        rect(0.0, 0.0, 20.0, 20.0),
        cw(rect(2.0, 2.0, 18.0, 18.0)),
        rect(5.5, 5.0, 15.5, 15.0),
    ];
    let s = run(
        &lower,
        &[None, Some(0), Some(1), Some(2)],
        &upper,
        &[None, Some(0), Some(1)],
    );
    let mut kept: Vec<(Vec<usize>, Vec<usize>, usize)> = s
        .groups
        .iter()
        .map(|g| (g.lower.clone(), g.upper.clone(), g.level))
        .collect();
    kept.sort();
    assert_eq!(
        kept,
        vec![(vec![0, 1], vec![0, 1], 0), (vec![2, 3], vec![2], 2)],
        "{s:?}"
    );
    assert!(s.groups.iter().all(|g| g.kind == RegionKind::Solid));
    assert!(
        s.filtered
            .iter()
            .all(|(g, r)| *r == FilterReason::Redundant && g.kind == RegionKind::NonSolid)
    );
    assert_eq!(s.phi_holes.len(), 1);
    assert_eq!(s.phi_holes[0].contour, 3);
    assert_eq!(s.phi_holes[0].decision, HoleDecision::Tiled);
}
