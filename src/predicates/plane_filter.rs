//! A certified floating-point filter for many [`orient3d`](super::orient3d) queries against the
//! same plane.
//!
//! The mesh checker asks, for each candidate pair of faces, on which side of one face's plane the
//! other face's vertices lie. [`PlaneFilter`] precomputes, once per face `(a, b, c)`, the
//! normal `n = (b − a) × (c − a)` and the absolute products it is made of; a query `p` then costs
//! one dot product `n · (p − a)` and one error bound, and answers with the exact sign of
//! `orient3d(a, b, c, p)` **only when the floating-point value certifies it** — otherwise `None`,
//! and the caller must ask the exact predicate.
//!
//! # Why the answer is exact when it is given
//!
//! `n · (p − a)` is the determinant `det[b − a, c − a, p − a]`, evaluated as
//! `Σᵢ wᵢ (xⱼ yₖ − xₖ yⱼ)` where `x, y, w` are the rounded differences `b − a`, `c − a`,
//! `p − a`: three terms, each a rounded difference times a difference of two products of
//! rounded differences, summed left to right. That is the expression tree of stage A of
//! Shewchuk's `orient3d` (there expanded along another row), whose error bound
//! `(7 + 56ε) ε · permanent` holds for any such tree, `permanent` being the same sum with every
//! product and difference replaced by its absolute value (computed in floating point, as here).
//! The filter doubles that bound for margin. Inside [`ORIENT3D_RANGE`](super::ORIENT3D_RANGE)
//! no product overflows or underflows, which the bound assumes. `orient3d(a, b, c, p)` is
//! `−det[b − a, c − a, p − a]` (positive when `p` lies below the counter-clockwise triangle), and
//! the filter returns that sign.

use super::{Point3, Sign};

const EPSILON: f64 = f64::EPSILON / 2.0;
/// Twice Shewchuk's `o3derrboundA`.
const ERRBOUND: f64 = 2.0 * (7.0 + 56.0 * EPSILON) * EPSILON;

/// The plane of a triangle `(a, b, c)`, prepared for certified side queries.
#[derive(Clone, Copy, Debug)]
pub struct PlaneFilter {
    a: [f64; 3],
    /// `(b − a) × (c − a)`, each component `xⱼ yₖ − xₖ yⱼ` rounded as computed.
    n: [f64; 3],
    /// `|xⱼ yₖ| + |xₖ yⱼ|` per component (the permanent's factors).
    m: [f64; 3],
}

impl PlaneFilter {
    /// Prepares the plane through `a, b, c` (any three points; for collinear ones every query
    /// returns `None` or `Some(Sign::Zero)`… never a wrong sign).
    pub fn new(a: Point3, b: Point3, c: Point3) -> PlaneFilter {
        let x = [b.x - a.x, b.y - a.y, b.z - a.z];
        let y = [c.x - a.x, c.y - a.y, c.z - a.z];
        let mut n = [0.0; 3];
        let mut m = [0.0; 3];
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let p = x[j] * y[k];
            let q = x[k] * y[j];
            n[i] = p - q;
            m[i] = p.abs() + q.abs();
        }
        PlaneFilter {
            a: [a.x, a.y, a.z],
            n,
            m,
        }
    }

    /// The sign of `orient3d(a, b, c, p)` when floating point certifies it, else `None`. Never
    /// returns `Some(Sign::Zero)`: a zero (or too small) value is left to the exact predicate.
    #[inline]
    pub fn orient(&self, p: Point3) -> Option<Sign> {
        let w = [p.x - self.a[0], p.y - self.a[1], p.z - self.a[2]];
        let det = w[0] * self.n[0] + w[1] * self.n[1] + w[2] * self.n[2];
        let permanent = w[0].abs() * self.m[0] + w[1].abs() * self.m[1] + w[2].abs() * self.m[2];
        let bound = ERRBOUND * permanent;
        if det > bound {
            Some(Sign::Negative)
        } else if -det > bound {
            Some(Sign::Positive)
        } else {
            None
        }
    }

    /// The coordinate axis (0, 1, 2) of the float normal's largest component: the axis to
    /// project along for the least foreshortening (a hint; nothing depends on it exactly).
    pub fn dominant_axis(&self) -> usize {
        let a = self.n.map(f64::abs);
        if a[0] >= a[1] && a[0] >= a[2] {
            0
        } else if a[1] >= a[2] {
            1
        } else {
            2
        }
    }

    /// Whether the points (at least one) are certified to lie strictly on one side of the
    /// plane: then a triangle or segment on them cannot meet it.
    #[inline]
    pub fn strictly_one_side(&self, pts: &[Point3]) -> bool {
        match pts.split_first() {
            Some((&p, rest)) => match self.orient(p) {
                Some(s) => rest.iter().all(|&q| self.orient(q) == Some(s)),
                None => false,
            },
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::orient3d;

    fn rng(s: &mut u64) -> f64 {
        *s ^= *s << 13;
        *s ^= *s >> 7;
        *s ^= *s << 17;
        (*s >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Near-coplanar points (a point of the plane rounded, then nudged by a few ulps) are where a
    /// wrong filter would show; every certified answer must be the exact sign.
    #[test]
    fn certified_signs_are_the_exact_signs() {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let (mut generic_certified, mut generic) = (0usize, 0usize);
        for round in 0..20_000 {
            let scale = [1e-3, 1.0, 1e3, 1e6][round % 4];
            let pt = |s: &mut u64| {
                Point3::new(
                    (rng(s) - 0.5) * scale,
                    (rng(s) - 0.5) * scale,
                    (rng(s) - 0.5) * scale,
                )
            };
            let (a, b, c) = (pt(&mut s), pt(&mut s), pt(&mut s));
            let f = PlaneFilter::new(a, b, c);
            for k in 0..8 {
                let (u, v) = (rng(&mut s) * 3.0 - 1.0, rng(&mut s) * 3.0 - 1.0);
                let mut p = Point3::new(
                    a.x + u * (b.x - a.x) + v * (c.x - a.x),
                    a.y + u * (b.y - a.y) + v * (c.y - a.y),
                    a.z + u * (b.z - a.z) + v * (c.z - a.z),
                );
                // Nudge by 0..k ulps in z (k = 0: the rounded plane point itself).
                for _ in 0..k {
                    p.z = if round % 2 == 0 {
                        p.z.next_up()
                    } else {
                        p.z.next_down()
                    };
                }
                if k == 7 {
                    p = pt(&mut s); // a generic point
                }
                generic += usize::from(k == 7);
                if let Some(sign) = f.orient(p) {
                    generic_certified += usize::from(k == 7);
                    assert_eq!(sign, orient3d(a, b, c, p), "{a:?} {b:?} {c:?} {p:?}");
                }
            }
        }
        // The filter is useful: generic points are nearly always certified.
        assert!(
            generic_certified * 100 >= generic * 99,
            "{generic_certified} of {generic}"
        );
    }

    #[test]
    fn degenerate_triangles_never_give_a_sign() {
        let a = Point3::new(0.0, 0.0, 0.0);
        let b = Point3::new(1.0, 1.0, 1.0);
        let c = Point3::new(2.0, 2.0, 2.0);
        let f = PlaneFilter::new(a, b, c);
        for p in [Point3::new(5.0, -3.0, 1.0), Point3::new(0.1, 0.2, 0.3)] {
            assert_eq!(f.orient(p), None);
        }
        let f = PlaneFilter::new(a, a, a);
        assert_eq!(f.orient(b), None);
    }

    #[test]
    fn sides_follow_orient3d_convention() {
        let a = Point3::new(0.0, 0.0, 0.0);
        let b = Point3::new(1.0, 0.0, 0.0);
        let c = Point3::new(0.0, 1.0, 0.0);
        let f = PlaneFilter::new(a, b, c);
        let below = Point3::new(0.2, 0.2, -1.0);
        let above = Point3::new(0.2, 0.2, 1.0);
        assert_eq!(f.orient(below), Some(orient3d(a, b, c, below)));
        assert_eq!(f.orient(below), Some(Sign::Positive));
        assert_eq!(f.orient(above), Some(Sign::Negative));
        assert!(f.strictly_one_side(&[below, below, Point3::new(9.0, -4.0, -0.5)]));
        assert!(!f.strictly_one_side(&[below, above, below]));
        assert!(!f.strictly_one_side(&[below, Point3::new(3.0, 3.0, 0.0)]));
    }
}
