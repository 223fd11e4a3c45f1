//! Adaptive exact geometric predicates (SPEC.md §2).
//!
//! Every combinatorial decision of the crate — which side of a line, inside a circle, which
//! side of a plane, inside a sphere — goes through the four predicates of this module. They wrap
//! Shewchuk's adaptive-precision expansion arithmetic as implemented by the `robust` crate and
//! return a [`Sign`], never an `f64`, so that no caller is tempted to compare against an epsilon.
//!
//! Three helpers that `robust` does not provide live in submodules (the first two with their
//! own expansion arithmetic):
//! * [`dot`] — the exact sign of a dot product of differences ([`dot_sign`],
//!   [`dot_diff_sign`]), hence "is this angle obtuse" ([`is_obtuse_at`]) and the exact order of
//!   points along a direction ([`cmp_along`]); degree 2, exact inside [`ORIENT2D_RANGE`];
//! * [`exact_sum`] — an exact superaccumulator of f64 values ([`ExactSum`]), for the exact sign
//!   of a mesh's volume; exact for triple products of coordinates inside [`ORIENT3D_RANGE`];
//! * [`plane_filter`] — [`PlaneFilter`], a certified floating-point filter for many `orient3d`
//!   queries against one plane (it answers only when the float value proves the sign, else the
//!   caller asks [`orient3d`]); used by the mesh checker's self-intersection pairs.
//!
//! # Exactness range
//!
//! Shewchuk's expansion arithmetic is exact as long as no intermediate product overflows and no
//! product's round-off term underflows. For a predicate of algebraic degree `d` (in coordinate
//! differences: orient2d 2, orient3d 3, incircle 4, insphere 5) this gives two conditions on the
//! inputs, both derived here and checked by the tests against exact rationals:
//!
//! * **overflow**: with every |coordinate| ≤ `M`, each difference is ≤ `2M` and each product
//!   term ≤ `(2M)^d` times a small combinatorial factor (< 2^8); it must stay below
//!   `f64::MAX ≈ 2^1024`, and the Dekker splitter (`2^27 + 1`) must not overflow either.
//! * **underflow**: an f64 `x` with |x| ≥ `2^e` is a multiple of `2^(e-52)`, so is any difference
//!   of such numbers (or zero), and any product of `d` differences is a multiple of
//!   `2^(d(e-52))`. Requiring `d(e-52) ≥ -1022` keeps every product, and every round-off tail
//!   of a product, a normal number or an exact zero.
//!
//! Hence each predicate has an exact range `[MIN_ABS, MAX_ABS]` for non-zero coordinates (zero
//! itself is always allowed); the values below include a safety margin of at least 2^8 on each
//! side. [`EXACT_RANGE`] is the intersection of all four and is what the crate's readers accept
//! for input coordinates, since any input point may reach the 3D predicates once lifted to its
//! level's plane.
//!
//! The unchecked functions ([`orient2d`] …) are exact only inside their range; the checked
//! entry points ([`orient2d_checked`] …) refuse anything outside with [`PredicateError`].

use thiserror::Error;

pub mod dot;
pub mod exact_sum;
pub mod plane_filter;

pub use dot::{
    bisector_crossing_side, cmp_along, dot_diff_sign, dot_diff_sum_sign, dot_sign, is_obtuse_at,
};
pub use exact_sum::ExactSum;
pub use plane_filter::PlaneFilter;

/// A point of the plane. Coordinates are plain `f64` input values (or constructed values rounded
/// once to `f64`, which from then on count as input).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point2 {
    pub x: f64,
    pub y: f64,
}

/// A point of space.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Point2 {
    pub const fn new(x: f64, y: f64) -> Self {
        Point2 { x, y }
    }
    /// This point on the plane `z`, for the 3D predicates of a slab.
    pub const fn lift(self, z: f64) -> Point3 {
        Point3 {
            x: self.x,
            y: self.y,
            z,
        }
    }
}

/// The bit patterns of a point with −0 read as +0 (the same point): exact equality of
/// coordinates as a hashable, sortable key (a reader may keep the sign of a zero that a
/// computation does not).
pub fn bits3(x: f64, y: f64, z: f64) -> [u64; 3] {
    [
        (x + 0.0).to_bits(),
        (y + 0.0).to_bits(),
        (z + 0.0).to_bits(),
    ]
}

impl Point3 {
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Point3 { x, y, z }
    }
    /// Orthogonal projection on the plane z = 0.
    pub const fn xy(self) -> Point2 {
        Point2 {
            x: self.x,
            y: self.y,
        }
    }
}

/// The sign of a predicate. `Zero` always means an exact degeneracy (collinear, co-circular,
/// coplanar, co-spherical), never "small".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Sign {
    Negative = -1,
    Zero = 0,
    Positive = 1,
}

impl Sign {
    #[inline]
    fn of(v: f64) -> Sign {
        if v > 0.0 {
            Sign::Positive
        } else if v < 0.0 {
            Sign::Negative
        } else {
            Sign::Zero
        }
    }
    /// The opposite sign (`Zero` stays `Zero`).
    #[inline]
    pub fn reversed(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }
    /// Product of two signs.
    #[inline]
    pub fn times(self, other: Sign) -> Sign {
        Sign::of((self as i8 * other as i8) as f64)
    }
    #[inline]
    pub fn is_positive(self) -> bool {
        self == Sign::Positive
    }
    #[inline]
    pub fn is_negative(self) -> bool {
        self == Sign::Negative
    }
    #[inline]
    pub fn is_zero(self) -> bool {
        self == Sign::Zero
    }
    /// -1, 0 or 1.
    #[inline]
    pub fn as_i32(self) -> i32 {
        self as i32
    }
}

/// Closed range of magnitudes `[min_abs, max_abs]` of non-zero coordinates for which a predicate
/// is exact. Zero is always admissible.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactRange {
    pub min_abs: f64,
    pub max_abs: f64,
}

impl ExactRange {
    /// Whether `v` is finite and either zero or of magnitude inside the range.
    #[inline]
    pub fn contains(&self, v: f64) -> bool {
        if v == 0.0 {
            return true;
        }
        let a = v.abs();
        a.is_finite() && a >= self.min_abs && a <= self.max_abs
    }
}

/// `2^e` for a normal exponent, as a constant (exact: only the exponent field is set).
const fn pow2(e: i32) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// orient2d, degree 2: overflow needs (2M)^2·2 < 2^1023 (M < 2^510); underflow needs
/// 2(e−52) ≥ −1022 (e ≥ −459). Margins: M = 2^500, e = −450.
pub const ORIENT2D_RANGE: ExactRange = ExactRange {
    min_abs: pow2(-450),
    max_abs: pow2(500),
};
/// orient3d, degree 3: M < 2^338, e ≥ −288. Margins: M = 2^330, e = −280.
pub const ORIENT3D_RANGE: ExactRange = ExactRange {
    min_abs: pow2(-280),
    max_abs: pow2(330),
};
/// incircle, degree 4: M < 2^253, e ≥ −203. Margins: M = 2^245, e = −195.
pub const INCIRCLE_RANGE: ExactRange = ExactRange {
    min_abs: pow2(-195),
    max_abs: pow2(245),
};
/// insphere, degree 5: M < 2^202, e ≥ −152. Margins: M = 2^195, e = −145.
pub const INSPHERE_RANGE: ExactRange = ExactRange {
    min_abs: pow2(-145),
    max_abs: pow2(195),
};
/// The range every input coordinate of the crate must lie in: the intersection of the four
/// predicate ranges (insphere's, the narrowest).
pub const EXACT_RANGE: ExactRange = INSPHERE_RANGE;

/// A coordinate refused by a checked predicate or by a reader.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PredicateError {
    #[error("coordinate {value} is not finite")]
    NonFinite { value: f64 },
    #[error(
        "coordinate {value:e} is outside the exact range of {predicate}: zero or magnitude in [{min:e}, {max:e}]"
    )]
    OutOfRange {
        value: f64,
        predicate: &'static str,
        min: f64,
        max: f64,
    },
}

/// Checks one coordinate against a range, naming the predicate in the error.
pub fn check_coordinate(
    value: f64,
    range: &ExactRange,
    predicate: &'static str,
) -> Result<(), PredicateError> {
    if !value.is_finite() {
        return Err(PredicateError::NonFinite { value });
    }
    if !range.contains(value) {
        return Err(PredicateError::OutOfRange {
            value,
            predicate,
            min: range.min_abs,
            max: range.max_abs,
        });
    }
    Ok(())
}

#[inline(always)]
fn c2(p: Point2) -> robust::Coord<f64> {
    robust::Coord { x: p.x, y: p.y }
}
#[inline(always)]
fn c3(p: Point3) -> robust::Coord3D<f64> {
    robust::Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Orientation of the triangle `(a, b, c)`: `Positive` if `c` lies to the left of the directed
/// line `a → b` (counter-clockwise turn), `Negative` if to the right, `Zero` if the three points
/// are collinear (including coincident points). Exact inside [`ORIENT2D_RANGE`].
#[inline]
pub fn orient2d(a: Point2, b: Point2, c: Point2) -> Sign {
    Sign::of(robust::orient2d(c2(a), c2(b), c2(c)))
}

/// In-circle test: with `(a, b, c)` counter-clockwise, `Positive` if `d` lies strictly inside
/// their circumcircle, `Negative` if strictly outside, `Zero` if the four points are
/// co-circular. If `(a, b, c)` is clockwise the sign is reversed; if it is degenerate the result
/// is the sign of the lifted determinant (meaningful only to callers that know why).
/// Exact inside [`INCIRCLE_RANGE`].
#[inline]
pub fn incircle(a: Point2, b: Point2, c: Point2, d: Point2) -> Sign {
    Sign::of(robust::incircle(c2(a), c2(b), c2(c), c2(d)))
}

/// Orientation of the tetrahedron `(a, b, c, d)` in Shewchuk's convention: `Positive` if `d`
/// lies below the plane through `a, b, c`, where "below" means that `a, b, c` appear
/// counter-clockwise when seen from above (equivalently det[a−d, b−d, c−d] > 0); `Negative` if
/// above; `Zero` if coplanar. Exact inside [`ORIENT3D_RANGE`].
///
/// For a tetrahedron with `a, b, c` counter-clockwise seen from outside (the usual outward
/// orientation), `orient3d(a, b, c, d)` is `Positive`.
#[inline]
pub fn orient3d(a: Point3, b: Point3, c: Point3, d: Point3) -> Sign {
    Sign::of(robust::orient3d(c3(a), c3(b), c3(c), c3(d)))
}

/// In-sphere test: with `orient3d(a, b, c, d) == Positive`, `Positive` if `e` lies strictly
/// inside the sphere through `a, b, c, d`, `Negative` if strictly outside, `Zero` if the five
/// points are co-spherical. If the tetrahedron is negatively oriented the sign is reversed.
/// Exact inside [`INSPHERE_RANGE`].
#[inline]
pub fn insphere(a: Point3, b: Point3, c: Point3, d: Point3, e: Point3) -> Sign {
    Sign::of(robust::insphere(c3(a), c3(b), c3(c), c3(d), c3(e)))
}

/// [`incircle`] made independent of the orientation of `(a, b, c)`: `Positive` iff `d` is
/// strictly inside the circle through `a, b, c`. `Zero` also when `a, b, c` are collinear.
#[inline]
pub fn incircle_oriented(a: Point2, b: Point2, c: Point2, d: Point2) -> Sign {
    incircle(a, b, c, d).times(orient2d(a, b, c))
}

/// [`insphere`] made independent of the orientation of `(a, b, c, d)`: `Positive` iff `e` is
/// strictly inside the sphere through `a, b, c, d`. `Zero` also when `a, b, c, d` are coplanar.
#[inline]
pub fn insphere_oriented(a: Point3, b: Point3, c: Point3, d: Point3, e: Point3) -> Sign {
    insphere(a, b, c, d, e).times(orient3d(a, b, c, d))
}

fn check2(pts: &[Point2], range: &ExactRange, name: &'static str) -> Result<(), PredicateError> {
    for p in pts {
        check_coordinate(p.x, range, name)?;
        check_coordinate(p.y, range, name)?;
    }
    Ok(())
}

fn check3(pts: &[Point3], range: &ExactRange, name: &'static str) -> Result<(), PredicateError> {
    for p in pts {
        check_coordinate(p.x, range, name)?;
        check_coordinate(p.y, range, name)?;
        check_coordinate(p.z, range, name)?;
    }
    Ok(())
}

/// [`orient2d`], refusing non-finite or out-of-range coordinates.
pub fn orient2d_checked(a: Point2, b: Point2, c: Point2) -> Result<Sign, PredicateError> {
    check2(&[a, b, c], &ORIENT2D_RANGE, "orient2d")?;
    Ok(orient2d(a, b, c))
}

/// [`incircle`], refusing non-finite or out-of-range coordinates.
pub fn incircle_checked(
    a: Point2,
    b: Point2,
    c: Point2,
    d: Point2,
) -> Result<Sign, PredicateError> {
    check2(&[a, b, c, d], &INCIRCLE_RANGE, "incircle")?;
    Ok(incircle(a, b, c, d))
}

/// [`orient3d`], refusing non-finite or out-of-range coordinates.
pub fn orient3d_checked(
    a: Point3,
    b: Point3,
    c: Point3,
    d: Point3,
) -> Result<Sign, PredicateError> {
    check3(&[a, b, c, d], &ORIENT3D_RANGE, "orient3d")?;
    Ok(orient3d(a, b, c, d))
}

/// [`insphere`], refusing non-finite or out-of-range coordinates.
pub fn insphere_checked(
    a: Point3,
    b: Point3,
    c: Point3,
    d: Point3,
    e: Point3,
) -> Result<Sign, PredicateError> {
    check3(&[a, b, c, d, e], &INSPHERE_RANGE, "insphere")?;
    Ok(insphere(a, b, c, d, e))
}

/// Checks that a point is admissible crate-wide ([`EXACT_RANGE`]).
pub fn check_point2(p: Point2) -> Result<(), PredicateError> {
    check2(&[p], &EXACT_RANGE, "input")
}

/// Checks that a point is admissible crate-wide ([`EXACT_RANGE`]).
pub fn check_point3(p: Point3) -> Result<(), PredicateError> {
    check3(&[p], &EXACT_RANGE, "input")
}

/// Lexicographic (x, then y) comparison of exact f64 values: a total order on admissible points,
/// used for deterministic tie-breaking (exact: adding +0 changes only the sign of a zero).
/// −0 and +0 are the same coordinate: `total_cmp` alone puts −0 first, which made the
/// lexicographic minimum of a contour a non-extreme vertex (fuzz read_slc, session 4).
#[inline]
pub fn lex_cmp2(a: Point2, b: Point2) -> std::cmp::Ordering {
    coord_cmp(a.x, b.x).then(coord_cmp(a.y, b.y))
}

/// Lexicographic (x, y, z) comparison (−0 equal to +0, as in [`lex_cmp2`]).
#[inline]
pub fn lex_cmp3(a: Point3, b: Point3) -> std::cmp::Ordering {
    coord_cmp(a.x, b.x)
        .then(coord_cmp(a.y, b.y))
        .then(coord_cmp(a.z, b.z))
}

/// Total order of one coordinate with −0 read as +0.
#[inline]
fn coord_cmp(a: f64, b: f64) -> std::cmp::Ordering {
    (a + 0.0).total_cmp(&(b + 0.0))
}

/// Whether `p` lies in the closed segment `[a, b]`, decided exactly: collinear by
/// [`orient2d`], then inside the bounding box (comparisons of input values, exact).
pub fn on_segment(a: Point2, b: Point2, p: Point2) -> bool {
    orient2d(a, b, p) == Sign::Zero
        && p.x >= a.x.min(b.x)
        && p.x <= a.x.max(b.x)
        && p.y >= a.y.min(b.y)
        && p.y <= a.y.max(b.y)
}

/// How two closed segments `[a, b]` and `[c, d]` meet, decided exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentIntersection {
    /// No common point.
    Disjoint,
    /// They cross at a single point interior to both.
    Proper,
    /// They share a point that is an endpoint of at least one of them, or they overlap
    /// collinearly.
    Touching,
}

/// Exact classification of the intersection of the closed segments `[a, b]` and `[c, d]`.
pub fn segment_intersection(a: Point2, b: Point2, c: Point2, d: Point2) -> SegmentIntersection {
    let o1 = orient2d(a, b, c);
    let o2 = orient2d(a, b, d);
    let o3 = orient2d(c, d, a);
    let o4 = orient2d(c, d, b);
    if o1 != Sign::Zero && o2 != Sign::Zero && o3 != Sign::Zero && o4 != Sign::Zero {
        if o1 != o2 && o3 != o4 {
            return SegmentIntersection::Proper;
        }
        return SegmentIntersection::Disjoint;
    }
    if (o1 == Sign::Zero && on_segment(a, b, c))
        || (o2 == Sign::Zero && on_segment(a, b, d))
        || (o3 == Sign::Zero && on_segment(c, d, a))
        || (o4 == Sign::Zero && on_segment(c, d, b))
    {
        return SegmentIntersection::Touching;
    }
    SegmentIntersection::Disjoint
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_powers_of_two_as_documented() {
        assert_eq!(ORIENT2D_RANGE.min_abs, 2f64.powi(-450));
        assert_eq!(ORIENT2D_RANGE.max_abs, 2f64.powi(500));
        assert_eq!(ORIENT3D_RANGE.min_abs, 2f64.powi(-280));
        assert_eq!(ORIENT3D_RANGE.max_abs, 2f64.powi(330));
        assert_eq!(INCIRCLE_RANGE.min_abs, 2f64.powi(-195));
        assert_eq!(INCIRCLE_RANGE.max_abs, 2f64.powi(245));
        assert_eq!(INSPHERE_RANGE.min_abs, 2f64.powi(-145));
        assert_eq!(INSPHERE_RANGE.max_abs, 2f64.powi(195));
    }

    #[test]
    fn checked_rejects_bad_coordinates() {
        let o = Point2::new(0.0, 0.0);
        assert!(matches!(
            orient2d_checked(o, Point2::new(f64::NAN, 0.0), o),
            Err(PredicateError::NonFinite { .. })
        ));
        assert!(matches!(
            insphere_checked(
                Point3::default(),
                Point3::new(1e100, 0.0, 0.0),
                Point3::default(),
                Point3::default(),
                Point3::default()
            ),
            Err(PredicateError::OutOfRange { .. })
        ));
        assert!(matches!(
            orient2d_checked(o, Point2::new(1e-300, 0.0), o),
            Err(PredicateError::OutOfRange { .. })
        ));
        assert_eq!(
            orient2d_checked(o, Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)),
            Ok(Sign::Positive)
        );
    }

    #[test]
    fn segment_cases() {
        let p = Point2::new;
        use SegmentIntersection::*;
        assert_eq!(
            segment_intersection(p(0., 0.), p(2., 2.), p(0., 2.), p(2., 0.)),
            Proper
        );
        assert_eq!(
            segment_intersection(p(0., 0.), p(2., 2.), p(1., 1.), p(3., 0.)),
            Touching
        );
        assert_eq!(
            segment_intersection(p(0., 0.), p(1., 0.), p(2., 0.), p(3., 0.)),
            Disjoint
        );
        assert_eq!(
            segment_intersection(p(0., 0.), p(2., 0.), p(1., 0.), p(3., 0.)),
            Touching
        );
    }
}
