//! The exact sign of a dot product of coordinate differences, `(a − b)·(c − d)`, and what is
//! decided with it: "is this angle obtuse" ([`dot_sign`], [`is_obtuse_at`]; condition 2 of the
//! PSM, `psm::conditions`, and the encroachment test of the internal points, `psm::skeleton`)
//! and the exact order of points along a direction ([`cmp_along`], [`dot_diff_sign`]; splicing
//! points into a contour edge, `psm::conditions::split_contour_edges`), and on which side of a
//! segment two perpendicular bisectors cross ([`bisector_crossing_side`], from
//! [`dot_diff_sum_sign`]; rule 2c of `psm::elimination`).
//!
//! The `robust` crate has no dot-product predicate, so this module carries its own small piece
//! of Shewchuk's expansion arithmetic (Shewchuk 1997; Dekker 1971): the error-free
//! transformations `two_sum`, `two_diff`, `two_prod` (crate-internal; also used by the
//! double-double constructions `Dd` of `psm::conditions`) and a growing expansion whose most
//! significant component has the sign of the exact result. Exact as long as no product
//! overflows or has a subnormal round-off term, which holds for coordinates in
//! [`ORIENT2D_RANGE`](super::ORIENT2D_RANGE) (degree 2, like orient2d); `dot_sign` and
//! `dot_diff_sign` are tested against exact rationals in `tests/psm_level_conditions.rs`.

use super::{Point2, Sign, lex_cmp2};

/// `a + b = s + e` exactly, `|e| <= ulp(s)/2` (Knuth's two-sum).
#[inline]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

/// `a − b = s + e` exactly.
#[inline]
pub(crate) fn two_diff(a: f64, b: f64) -> (f64, f64) {
    let s = a - b;
    let bv = a - s;
    let av = s + bv;
    (s, (a - av) + (bv - b))
}

/// `a · b = p + e` exactly (the fused multiply-add computes the round-off exactly).
#[inline]
pub(crate) fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// Adds `b` to the non-overlapping expansion `e` (increasing magnitude), keeping it
/// non-overlapping and free of zeros (Shewchuk's Grow-Expansion with zero elimination).
fn grow_expansion(e: &mut Vec<f64>, b: f64) {
    let mut q = b;
    let mut out = 0;
    for i in 0..e.len() {
        let (s, h) = two_sum(q, e[i]);
        q = s;
        if h != 0.0 {
            e[out] = h;
            out += 1;
        }
    }
    e.truncate(out);
    if q != 0.0 {
        e.push(q);
    }
}

/// Sign of a non-overlapping expansion: that of its largest (last non-zero) component.
fn expansion_sign(e: &[f64]) -> Sign {
    match e.iter().rev().find(|v| **v != 0.0) {
        Some(v) if *v > 0.0 => Sign::Positive,
        Some(_) => Sign::Negative,
        None => Sign::Zero,
    }
}

/// Exact sign of the dot product `(a − c)·(b − c)`.
///
/// `Negative` iff the angle at `c` in the triangle `(a, b, c)` is obtuse, i.e. iff `c` lies
/// strictly inside the circle with diameter `ab` (Thales); `Zero` iff the angle is right (or `c`
/// coincides with `a` or `b`); `Positive` iff acute.
///
/// A floating-point filter decides the clear cases; otherwise Shewchuk's expansion arithmetic
/// takes over: each difference is split exactly into a two-term expansion (two-diff), the eight
/// partial products are exact two-term expansions (two-product by fused multiply-add), and
/// their sum is accumulated into an exact non-overlapping expansion whose most significant
/// component has the sign of the result. Exact for coordinates in
/// [`super::ORIENT2D_RANGE`] (degree 2, like orient2d: no overflow, and no round-off term
/// underflows). Tested against exact rationals in `tests/psm_level_conditions.rs`.
pub fn dot_sign(a: Point2, b: Point2, c: Point2) -> Sign {
    dot_diff_sign(a, c, b, c)
}

/// Exact sign of `(a − b)·(c − d)`, by the same method as [`dot_sign`] (which is
/// `dot_diff_sign(a, c, b, c)`). Used to order points along a direction exactly: `p` comes
/// before `q` along `t → h` iff `dot_diff_sign(q, p, h, t)` is `Positive`.
pub fn dot_diff_sign(a: Point2, b: Point2, c: Point2, d: Point2) -> Sign {
    let ux = a.x - b.x;
    let uy = a.y - b.y;
    let vx = c.x - d.x;
    let vy = c.y - d.y;
    let px = ux * vx;
    let py = uy * vy;
    let det = px + py;
    // Each difference has relative error <= ε, each product <= 3ε, the sum one more: a bound of
    // 8ε on the sum of absolute values is safe (ε = 2^-53).
    let bound = 8.0 * f64::EPSILON * 0.5 * (px.abs() + py.abs());
    if det > bound {
        return Sign::Positive;
    }
    if -det > bound {
        return Sign::Negative;
    }
    exact_dot_diff_sum_sign(&[(a, b, c, d)])
}

/// Exact sign of `Σ (a − b)·(c − d)` over `terms`, by the expansion arithmetic of
/// [`dot_diff_sign`] (after a floating-point filter on the whole sum).
/// Exact for coordinates in [`super::ORIENT2D_RANGE`] (degree 2).
pub fn dot_diff_sum_sign(terms: &[(Point2, Point2, Point2, Point2)]) -> Sign {
    let mut approx = 0.0;
    let mut magnitude = 0.0;
    for &(a, b, c, d) in terms {
        let (px, py) = ((a.x - b.x) * (c.x - d.x), (a.y - b.y) * (c.y - d.y));
        approx += px + py;
        magnitude += px.abs() + py.abs();
    }
    // Per term as in `dot_diff_sign` (8ε on its absolute sum), plus one rounding per term of
    // the sum: 16ε (ε = 2^-53) per term on the total absolute sum is safe.
    let bound = 16.0 * f64::EPSILON * 0.5 * terms.len() as f64 * magnitude;
    if approx > bound {
        return Sign::Positive;
    }
    if -approx > bound {
        return Sign::Negative;
    }
    exact_dot_diff_sum_sign(terms)
}

/// The exact part of [`dot_diff_sign`] and [`dot_diff_sum_sign`]: each difference split
/// exactly into a two-term expansion (two-diff), each term's eight partial products exact
/// two-term expansions (two-product), all accumulated into one non-overlapping expansion
/// whose most significant component has the sign of the sum.
fn exact_dot_diff_sum_sign(terms: &[(Point2, Point2, Point2, Point2)]) -> Sign {
    let mut e: Vec<f64> = Vec::with_capacity(16 * terms.len());
    for &(a, b, c, d) in terms {
        let (ux, uxl) = two_diff(a.x, b.x);
        let (uy, uyl) = two_diff(a.y, b.y);
        let (vx, vxl) = two_diff(c.x, d.x);
        let (vy, vyl) = two_diff(c.y, d.y);
        for (p, q) in [
            (ux, vx),
            (ux, vxl),
            (uxl, vx),
            (uxl, vxl),
            (uy, vy),
            (uy, vyl),
            (uyl, vy),
            (uyl, vyl),
        ] {
            let (h, l) = two_prod(p, q);
            grow_expansion(&mut e, l);
            grow_expansion(&mut e, h);
        }
    }
    expansion_sign(&e)
}

/// On which side of the line `a → b` the perpendicular bisectors of `ab` and `cd` meet:
/// the exact sign of `orient2d(a, b, v)` for their crossing point `v`, without constructing
/// `v`; `None` when the bisectors are parallel (`ab ∥ cd`, or `a = b`).
///
/// With `m` the midpoint of `ab` and `n` its normal `(b − a)` turned a quarter to the left,
/// `v = m + t n` and `orient2d(a, b, v) = t |b − a|²`, where
/// `t = (c + d − a − b)·(d − c) / (2 n·(d − c))`: the sign is that of the numerator,
/// `(c − a)·(d − c) + (d − b)·(d − c)`, times that of `n·(d − c)`, which is
/// `(rot b − rot a)·(d − c)` with `rot (x, y) = (−y, x)` (exact in f64). Both are dot
/// products of coordinate differences ([`dot_diff_sum_sign`], [`dot_diff_sign`]). Used by
/// rule 2c of `psm::elimination`: the crossing point is the JVD vertex of a T12 with edge
/// `ab` on one level and `cd` on the other (the projection of its circumcentre).
pub fn bisector_crossing_side(a: Point2, b: Point2, c: Point2, d: Point2) -> Option<Sign> {
    let rot = |p: Point2| Point2::new(-p.y, p.x);
    let den = dot_diff_sign(rot(b), rot(a), d, c);
    if den == Sign::Zero || a == b {
        return None;
    }
    let num = dot_diff_sum_sign(&[(c, a, d, c), (d, b, d, c)]);
    Some(match (num, den) {
        (Sign::Zero, _) => Sign::Zero,
        (x, y) if x == y => Sign::Positive,
        _ => Sign::Negative,
    })
}

/// Exact order of `p` and `q` along the direction `t → h`: by the parameter of their
/// orthogonal projections, ties broken lexicographically (total order on distinct points).
pub fn cmp_along(t: Point2, h: Point2, p: Point2, q: Point2) -> std::cmp::Ordering {
    match dot_diff_sign(p, q, h, t) {
        Sign::Negative => std::cmp::Ordering::Less,
        Sign::Positive => std::cmp::Ordering::Greater,
        Sign::Zero => lex_cmp2(p, q),
    }
}

/// Whether the angle at `c` in the triangle `(a, b, c)` is obtuse (strictly), exactly.
#[inline]
pub fn is_obtuse_at(a: Point2, b: Point2, c: Point2) -> bool {
    dot_sign(a, b, c) == Sign::Negative
}
