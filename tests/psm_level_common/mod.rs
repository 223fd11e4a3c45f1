//! Shared helpers of the `psm_level_*` tests: building a level (Delone tree + contours as
//! vertex ids) and exact rational oracles (`rug`) that do not use the code under test.
#![allow(dead_code)]

use delone::delone_tree::{DeloneTree, VertexId};
use delone::predicates::Point2;
use rug::Rational;
use std::cmp::Ordering;

pub fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point2> {
    vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)]
}

pub fn reversed(mut v: Vec<Point2>) -> Vec<Point2> {
    v.reverse();
    v
}

/// A level: the tree of all contour points and the contours as vertex-id cycles.
pub fn level(contours: &[Vec<Point2>]) -> (DeloneTree, Vec<Vec<VertexId>>) {
    let all: Vec<Point2> = contours.iter().flatten().copied().collect();
    let (tree, ids) = DeloneTree::from_points(&all).expect("admissible points");
    let mut out = Vec::new();
    let mut i = 0;
    for c in contours {
        out.push(ids[i..i + c.len()].to_vec());
        i += c.len();
    }
    (tree, out)
}

pub fn rat(v: f64) -> Rational {
    Rational::from_f64(v).expect("finite")
}

pub struct RPoint {
    pub x: Rational,
    pub y: Rational,
}

pub fn rp(p: Point2) -> RPoint {
    RPoint {
        x: rat(p.x),
        y: rat(p.y),
    }
}

/// Exact (a − c)·(b − c).
pub fn dot_exact(a: Point2, b: Point2, c: Point2) -> Rational {
    let (a, b, c) = (rp(a), rp(b), rp(c));
    (a.x - &c.x) * (b.x - &c.x) + (a.y - &c.y) * (b.y - c.y)
}

/// Exact cross product (b − a) × (q − a) on rational points.
pub fn cross_r(a: &RPoint, b: &RPoint, q: &RPoint) -> Rational {
    Rational::from(&b.x - &a.x) * Rational::from(&q.y - &a.y)
        - Rational::from(&b.y - &a.y) * Rational::from(&q.x - &a.x)
}

/// Exact circumcenter of a non-degenerate triangle.
pub fn circumcenter_exact(a: Point2, b: Point2, c: Point2) -> RPoint {
    let (a, b, c) = (rp(a), rp(b), rp(c));
    let bx = Rational::from(&b.x - &a.x);
    let by = Rational::from(&b.y - &a.y);
    let cx = Rational::from(&c.x - &a.x);
    let cy = Rational::from(&c.y - &a.y);
    let d = (Rational::from(&bx * &cy) - Rational::from(&by * &cx)) * 2;
    let b2 = Rational::from(&bx * &bx) + Rational::from(&by * &by);
    let c2 = Rational::from(&cx * &cx) + Rational::from(&cy * &cy);
    let ux = (Rational::from(&cy * &b2) - Rational::from(&by * &c2)) / &d;
    let uy = (Rational::from(&bx * &c2) - Rational::from(&cx * &b2)) / &d;
    RPoint {
        x: a.x + ux,
        y: a.y + uy,
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pip {
    Inside,
    Outside,
    Boundary,
}

/// Exact point-in-polygon on rationals (crossing number, half-open rule).
pub fn pip_exact(poly: &[Point2], q: &RPoint) -> Pip {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let a = rp(poly[i]);
        let b = rp(poly[(i + 1) % n]);
        let cr = cross_r(&a, &b, q);
        if cr == 0 {
            let within =
                |u: &Rational, v: &Rational, w: &Rational| (u <= w && w <= v) || (v <= w && w <= u);
            if within(&a.x, &b.x, &q.x) && within(&a.y, &b.y, &q.y) {
                return Pip::Boundary;
            }
        }
        if (a.y > q.y) != (b.y > q.y) {
            // x of the crossing > q.x  ⇔  sign(cross) agrees with the edge's direction in y.
            let up = b.y > a.y;
            if (up && cr > 0) || (!up && cr < 0) {
                inside = !inside;
            }
        }
    }
    if inside { Pip::Inside } else { Pip::Outside }
}

/// Exact location against a level's solid: inside an odd number of contours.
pub fn solid_exact(contours: &[Vec<Point2>], q: &RPoint) -> Pip {
    let mut count = 0;
    for c in contours {
        match pip_exact(c, q) {
            Pip::Boundary => return Pip::Boundary,
            Pip::Inside => count += 1,
            Pip::Outside => {}
        }
    }
    if count % 2 == 1 {
        Pip::Inside
    } else {
        Pip::Outside
    }
}

/// One ulp of `v` (the gap to the next f64 away from zero).
pub fn ulp(v: f64) -> f64 {
    let a = v.abs();
    f64::from_bits(a.to_bits() + 1) - a
}

/// Whether `q` lies within `k` ulps (of the largest coordinate magnitude of the segment) of
/// the closed segment `ab`, exactly.
pub fn near_segment(a: Point2, b: Point2, q: Point2, k: f64) -> bool {
    let scale = a.x.abs().max(a.y.abs()).max(b.x.abs()).max(b.y.abs());
    let tol = rat(k * ulp(scale));
    let (ra, rb, rq) = (rp(a), rp(b), rp(q));
    let dx = Rational::from(&rb.x - &ra.x);
    let dy = Rational::from(&rb.y - &ra.y);
    let len2 = Rational::from(&dx * &dx) + Rational::from(&dy * &dy);
    let t = (Rational::from(&rq.x - &ra.x) * &dx + Rational::from(&rq.y - &ra.y) * &dy) / &len2;
    let t = if t < 0 {
        Rational::new()
    } else if t > 1 {
        Rational::from(1)
    } else {
        t
    };
    let fx = Rational::from(&t * &dx) + &ra.x;
    let fy = Rational::from(&t * &dy) + &ra.y;
    let ex = (rq.x - fx).abs();
    let ey = (rq.y - fy).abs();
    ex.cmp(&tol) != Ordering::Greater && ey.cmp(&tol) != Ordering::Greater
}

/// Regular-ish star-shaped polygon with `n` vertices, radii in `[r0, r1]`, counter-clockwise.
pub fn star(n: usize, r0: f64, r1: f64, seed: u64) -> Vec<Point2> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * (i as f64) / (n as f64);
            let r = rng.random_range(r0..r1);
            p(r * t.cos(), r * t.sin())
        })
        .collect()
}
