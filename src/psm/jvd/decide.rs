//! The exact decisions of the JVD, on the lifted points, with the symbolic perturbation that
//! resolves every degeneracy (module docs of [`super`] derive each formula).
//!
//! Level 0 is the thesis's level 1, level 1 its level 2. The perturbation translates level 1
//! in the plane by `δ = (ε, ε²)`, `ε → 0⁺`; the sign of a linear form `δ·w` is the sign of
//! `w.x`, or of `w.y` when `w.x = 0`: a lexicographic comparison of input coordinates.

use super::level::{Level, NONE};
use crate::predicates::{Point2, Point3, Sign, incircle, insphere, lex_cmp2, orient2d, orient3d};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

/// Sign of `δ·(u − w)`.
#[inline]
pub(crate) fn lex_sign(u: Point2, w: Point2) -> Sign {
    match lex_cmp2(u, w) {
        std::cmp::Ordering::Less => Sign::Negative,
        std::cmp::Ordering::Equal => Sign::Zero,
        std::cmp::Ordering::Greater => Sign::Positive,
    }
}

/// Sign of the 2D cross product `(b − a) × (d − c)` of two difference vectors of arbitrary
/// points, exactly: lifted to `z = 0` (`a`, `b`) and `z = 1` (`c`, `d`),
/// `orient3d(a, b, c, d) = (1 − 0) · (b − a) × (d − c)`.
#[inline]
pub(crate) fn cross_dirs(a: Point2, b: Point2, c: Point2, d: Point2) -> Sign {
    orient3d(a.lift(0.0), b.lift(0.0), c.lift(1.0), d.lift(1.0))
}

/// Shewchuk's first-stage error bound of `incircle` (`iccerrboundA = (10 + 96ε)ε`, ε = 2⁻⁵³),
/// doubled: a bound on the absolute error of [`incircle_approx`] relative to its permanent.
const ICC_ERRBOUND: f64 = 2.0 * (10.0 + 96.0 * f64::EPSILON / 2.0) * (f64::EPSILON / 2.0);

/// `incircle(a, b, c, x)` in plain f64 (Shewchuk's `incirclefast`, the same polynomial as the
/// exact predicate: positive iff `x` is inside the circle of the counter-clockwise `abc`) and
/// a bound on the absolute error of that value: twice Shewchuk's stage-A bound
/// `iccerrboundA · permanent`. Inside `EXACT_RANGE` no product overflows and none underflows
/// to a subnormal, so the usual relative error of each operation holds and the bound is
/// rigorous.
#[inline]
pub(crate) fn incircle_approx(a: Point2, b: Point2, c: Point2, x: Point2) -> (f64, f64) {
    let (adx, ady) = (a.x - x.x, a.y - x.y);
    let (bdx, bdy) = (b.x - x.x, b.y - x.y);
    let (cdx, cdy) = (c.x - x.x, c.y - x.y);
    let (bdxcdy, cdxbdy) = (bdx * cdy, cdx * bdy);
    let alift = adx * adx + ady * ady;
    let (cdxady, adxcdy) = (cdx * ady, adx * cdy);
    let blift = bdx * bdx + bdy * bdy;
    let (adxbdy, bdxady) = (adx * bdy, bdx * ady);
    let clift = cdx * cdx + cdy * cdy;
    let det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * alift
        + (cdxady.abs() + adxcdy.abs()) * blift
        + (adxbdy.abs() + bdxady.abs()) * clift;
    (det, ICC_ERRBOUND * permanent)
}

/// The sign of `I(q) − I(p)` for two [`incircle_approx`] values `(I, error)` of the same
/// triangle if the float difference certifies it, else `None`. The subtraction's own rounding
/// (relative ε/2) is covered by the factor `1 − 4ε` on the left.
#[inline]
pub(crate) fn certified_diff(q: (f64, f64), p: (f64, f64)) -> Option<Sign> {
    let d = q.0 - p.0;
    let bound = (q.1 + p.1) * (1.0 + 8.0 * f64::EPSILON);
    if d.abs() * (1.0 - 4.0 * f64::EPSILON) > bound {
        Some(if d > 0.0 {
            Sign::Positive
        } else {
            Sign::Negative
        })
    } else {
        None
    }
}

/// Same projection (exact comparison of input coordinates).
#[inline]
fn same_xy(u: Point3, v: Point3) -> bool {
    u.x == v.x && u.y == v.y
}

/// Degenerate-path counters (updated only when an exact zero is met).
#[derive(Default)]
pub(crate) struct Ties {
    /// insphere == 0 in a nearest-vertex comparison.
    pub nearest: AtomicU64,
    /// insphere == 0 in a Voronoi-edge crossing test.
    pub crossing: AtomicU64,
    /// Parallel Delone edges (flat candidate T12) met by a crossing test.
    pub parallel: AtomicU64,
}

pub(crate) struct Geo<'a> {
    pub l: [&'a Level; 2],
    /// sign(z₁ − z₀).
    pub sk: Sign,
    pub ties: Ties,
}

impl<'a> Geo<'a> {
    pub fn new(l0: &'a Level, l1: &'a Level) -> Geo<'a> {
        let sk = if l1.z > l0.z {
            Sign::Positive
        } else {
            Sign::Negative
        };
        Geo {
            l: [l0, l1],
            sk,
            ties: Ties::default(),
        }
    }

    /// For a triangle `t` of level `lv` (ccw) and two vertices `p`, `q` of the other level:
    /// is `q` strictly nearer than `p` to the circumcenter of `t` (perturbed)? Returns
    /// `(nearer, exact_tie)`.
    ///
    /// Unperturbed: the sphere through `t` and `p` is centred on the vertical line through
    /// the circumcenter `v`, so `q` (on the same plane as `p`) is inside it iff
    /// `|v − q| < |v − p|`; `orient3d(t, p)` is `Positive` iff `p` lies below the plane of
    /// `t`. Tie, level-0 triangle: `q + δ` is nearer iff `δ·(q − p) < 0` (the
    /// lexicographically smaller vertex wins); level-1 triangle (`v + δ` against level-0
    /// points): `q` nearer iff `δ·(p − q) < 0` (the larger wins).
    #[inline]
    pub fn nearer(&self, lv: usize, t: [u32; 3], p: u32, q: u32) -> (bool, bool) {
        let o = &self.l[1 - lv];
        match self.nearer_sign(lv, t, p, q) {
            Sign::Positive => (true, false),
            Sign::Negative => (false, false),
            Sign::Zero => {
                self.ties.nearest.fetch_add(1, Relaxed);
                let l = lex_sign(o.p2(q), o.p2(p));
                let nearer = if lv == 0 {
                    l == Sign::Negative
                } else {
                    l == Sign::Positive
                };
                (nearer, true)
            }
        }
    }

    /// The 2D points of triangle `t` of level `lv`.
    #[inline]
    pub fn tri2(&self, lv: usize, t: [u32; 3]) -> [Point2; 3] {
        let a = self.l[lv];
        [a.p2(t[0]), a.p2(t[1]), a.p2(t[2])]
    }

    /// [`nearer`](Self::nearer) with a floating-point filter in front: `ip`, `iq` are the
    /// [`incircle_approx`] values of `p` and `q` against `t`. With `v` the circumcenter and
    /// `R` the radius of the counter-clockwise `t`, `incircle(t, x) = K (R² − |x − v|²)` for a
    /// constant `K > 0` (the polynomial is quadratic in `x` with leading term `K |x|²` and
    /// vanishes on the circle), so "`q` nearer than `p`" has exactly the sign of
    /// `incircle(t, q) − incircle(t, p)`; when the float difference certifies that sign (it is
    /// then non-zero, so no tie and no perturbation) it is returned, otherwise the exact path
    /// decides.
    #[inline]
    pub fn nearer_filtered(
        &self,
        lv: usize,
        t: [u32; 3],
        p: u32,
        ip: (f64, f64),
        q: u32,
        iq: (f64, f64),
    ) -> (bool, bool) {
        match certified_diff(iq, ip) {
            Some(s) => (s == Sign::Positive, false),
            None => self.nearer(lv, t, p, q),
        }
    }

    /// Unperturbed sign of "`q` nearer than `p` to the circumcenter of `t`", through the
    /// floating-point filter of [`nearer_filtered`](Self::nearer_filtered) first.
    #[inline]
    pub fn nearer_sign_filtered(&self, lv: usize, t: [u32; 3], p: u32, q: u32) -> Sign {
        let [a, b, c] = self.tri2(lv, t);
        let o = self.l[1 - lv];
        let ip = incircle_approx(a, b, c, o.p2(p));
        let iq = incircle_approx(a, b, c, o.p2(q));
        certified_diff(iq, ip).unwrap_or_else(|| self.nearer_sign(lv, t, p, q))
    }

    /// Unperturbed sign of "`q` nearer than `p` to the circumcenter of `t`". A vertex of the
    /// other level with the projection of a vertex of `t` lies on the circumcircle, so for
    /// such `p` (or `q`) the 3D test reduces exactly to the 2D in-circle test of the other
    /// point (and to `Zero` for both): the same sign, far cheaper on the degenerate inputs
    /// (levels sharing points) where the exact path of insphere would be taken.
    #[inline]
    fn nearer_sign(&self, lv: usize, t: [u32; 3], p: u32, q: u32) -> Sign {
        let a = self.l[lv];
        let o = &self.l[1 - lv];
        let (ta, tb, tc) = (a.p3(t[0]), a.p3(t[1]), a.p3(t[2]));
        let (pp, qq) = (o.p3(p), o.p3(q));
        let on = |x: Point3| same_xy(x, ta) || same_xy(x, tb) || same_xy(x, tc);
        match (on(pp), on(qq)) {
            (true, true) => Sign::Zero,
            // |v − p| = R: q nearer iff strictly inside the circumcircle (t is ccw).
            (true, false) => incircle(ta.xy(), tb.xy(), tc.xy(), qq.xy()),
            // |v − q| = R: q nearer iff p strictly outside.
            (false, true) => incircle(ta.xy(), tb.xy(), tc.xy(), pp.xy()).reversed(),
            (false, false) => {
                // orient3d(t, p): Positive iff p's plane is below t's plane.
                let below = if lv == 0 { self.sk.reversed() } else { self.sk };
                insphere(ta, tb, tc, pp, qq).times(below)
            }
        }
    }

    /// Exact tie only (no perturbation): is `q` at the same distance as `p` from the
    /// circumcenter of `t`?
    #[inline]
    pub fn tied(&self, lv: usize, t: [u32; 3], p: u32, q: u32) -> bool {
        self.nearer_sign(lv, t, p, q) == Sign::Zero
    }

    /// Do the Voronoi edge of the level-0 Delone edge `(a, b)` (flanking vertices `fa`) and
    /// the Voronoi edge of the level-1 Delone edge `(p, q)` (flanking vertices `fb`) cross in
    /// projection (perturbed)? A missing flank (`NONE`) makes the edge a ray or a line.
    ///
    /// They cross iff the point `x` where the bisector of `ab` meets the bisector of `pq`
    /// is strictly nearer to `a, b` than to every flank of level 0 and to `p, q` than to every
    /// flank of level 1; unperturbed, `x` projects the centre of the sphere through
    /// `a, b, p, q`, so each condition is "the flank is outside that sphere":
    /// `insphere(a, b, p, q, f) · orient3d(a, b, p, q) < 0`. Parallel edges (`orient3d = 0`)
    /// have parallel bisectors, which the translation keeps apart: no crossing.
    ///
    /// Ties: with `K = (b − a) × (q − p)` (`sign K = sign orient3d(a, b, p, q) · sign(z₁ − z₀)`)
    /// the perturbed crossing is `x0 + t·perp(b − a)` with `t = δ·(q − p) / K`; a level-0 flank
    /// `c` is then outside iff `−sign(t) · orient2d(a, b, c) > 0`. In the translated frame
    /// `x − δ = x0 + s·perp(q − p)` with `s = δ·(b − a) / K`; a level-1 flank `r` is outside
    /// iff `−sign(s) · orient2d(p, q, r) > 0`.
    pub fn crossing(&self, a: u32, b: u32, fa: [u32; 2], p: u32, q: u32, fb: [u32; 2]) -> bool {
        let (l0, l1) = (self.l[0], self.l[1]);
        let (a3, b3, p3, q3) = (l0.p3(a), l0.p3(b), l1.p3(p), l1.p3(q));
        // The same edge on both levels (levels sharing points): exactly parallel, known
        // without the exact path of orient3d.
        let o = if (same_xy(a3, p3) && same_xy(b3, q3)) || (same_xy(a3, q3) && same_xy(b3, p3)) {
            Sign::Zero
        } else {
            orient3d(a3, b3, p3, q3)
        };
        if o == Sign::Zero {
            self.ties.parallel.fetch_add(1, Relaxed);
            return false;
        }
        let sk = o.times(self.sk);
        // If a vertex of one edge has the projection of a vertex of the other, x is at the
        // same distance from all four, and a flank with the projection of any of them lies on
        // the sphere: an exact zero known without the exact path of insphere.
        let coincide = same_xy(a3, p3) || same_xy(a3, q3) || same_xy(b3, p3) || same_xy(b3, q3);
        let side = |f: Point3| {
            if coincide && (same_xy(f, a3) || same_xy(f, b3) || same_xy(f, p3) || same_xy(f, q3)) {
                Sign::Zero
            } else {
                insphere(a3, b3, p3, q3, f).times(o)
            }
        };
        for &r in &fb {
            if r == NONE {
                continue;
            }
            match side(l1.p3(r)) {
                Sign::Negative => {}
                Sign::Positive => return false,
                Sign::Zero => {
                    self.ties.crossing.fetch_add(1, Relaxed);
                    let s = lex_sign(l0.p2(b), l0.p2(a)).times(sk);
                    let turn = orient2d(l1.p2(p), l1.p2(q), l1.p2(r));
                    if s.times(turn) != Sign::Negative {
                        return false;
                    }
                }
            }
        }
        for &c in &fa {
            if c == NONE {
                continue;
            }
            match side(l0.p3(c)) {
                Sign::Negative => {}
                Sign::Positive => return false,
                Sign::Zero => {
                    self.ties.crossing.fetch_add(1, Relaxed);
                    let t = lex_sign(l1.p2(q), l1.p2(p)).times(sk);
                    let turn = orient2d(l0.p2(a), l0.p2(b), l0.p2(c));
                    if t.times(turn) != Sign::Negative {
                        return false;
                    }
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_dirs_is_the_cross_product_sign() {
        let p = Point2::new;
        let pts = [
            p(0., 0.),
            p(1., 0.),
            p(0., 1.),
            p(2., 3.),
            p(-1., 2.),
            p(3., -1.),
        ];
        for &a in &pts {
            for &b in &pts {
                for &c in &pts {
                    for &d in &pts {
                        let v = (b.x - a.x) * (d.y - c.y) - (b.y - a.y) * (d.x - c.x);
                        let want = if v > 0.0 {
                            Sign::Positive
                        } else if v < 0.0 {
                            Sign::Negative
                        } else {
                            Sign::Zero
                        };
                        assert_eq!(cross_dirs(a, b, c, d), want, "{a:?} {b:?} {c:?} {d:?}");
                    }
                }
            }
        }
    }

    /// The exact sign of "q nearer than p to the circumcenter of the ccw triangle t": the
    /// lifted insphere of `nearer_sign` (t on z = 0, p and q on z = 1, so p is above t's
    /// plane and the orientation factor is −1).
    fn exact_nearer(t: [Point2; 3], p: Point2, q: Point2) -> Sign {
        let [a, b, c] = t.map(|v| v.lift(0.0));
        insphere(a, b, c, p.lift(1.0), q.lift(1.0)).reversed()
    }

    fn check_filter(t: [Point2; 3], p: Point2, q: Point2, certified: &mut usize) {
        let [a, b, c] = t;
        assert_eq!(orient2d(a, b, c), Sign::Positive);
        let ip = incircle_approx(a, b, c, p);
        let iq = incircle_approx(a, b, c, q);
        let want = exact_nearer(t, p, q);
        if let Some(s) = certified_diff(iq, ip) {
            *certified += 1;
            assert_eq!(s, want, "filter wrong on {t:?} {p:?} {q:?}");
        }
    }

    /// Whenever the filter of the nearest-vertex comparison answers, it agrees with the exact
    /// predicate: random triangles and points, near-ties (q the rounded rotation of p about
    /// the f64 circumcenter), exact ties on integer co-circular points, thin triangles, and
    /// coordinates of very different magnitudes.
    #[test]
    fn nearest_filter_agrees_with_insphere() {
        use rand::rngs::StdRng;
        use rand::{Rng, SeedableRng};
        let mut rng = StdRng::seed_from_u64(7);
        let mut certified = 0usize;
        let mut total = 0usize;
        for scale in [1e-3, 1.0, 1e3, 1e6] {
            for _ in 0..4000 {
                let mut r = |s: f64| Point2::new(rng.random_range(-s..s), rng.random_range(-s..s));
                let (mut a, mut b, c) = (r(scale), r(scale), r(scale));
                match orient2d(a, b, c) {
                    Sign::Zero => continue,
                    Sign::Negative => std::mem::swap(&mut a, &mut b),
                    Sign::Positive => {}
                }
                let t = [a, b, c];
                let (p, q) = (r(2.0 * scale), r(2.0 * scale));
                check_filter(t, p, q, &mut certified);
                // Near-tie: q at the same f64 distance from the f64 circumcenter as p.
                let d = 2.0 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
                let (bx, by, cx, cy) = (b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y);
                let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
                let v = Point2::new(a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d);
                let ang: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let (dx, dy) = (p.x - v.x, p.y - v.y);
                let q2 = Point2::new(
                    v.x + dx * ang.cos() - dy * ang.sin(),
                    v.y + dx * ang.sin() + dy * ang.cos(),
                );
                check_filter(t, p, q2, &mut certified);
                // A vertex of t against another point (a zero in-circle value).
                check_filter(t, a, q, &mut certified);
                check_filter(t, q, b, &mut certified);
                total += 4;
            }
        }
        // Exact ties: integer points on the circle x² + y² = 25.
        let on = [
            (5., 0.),
            (4., 3.),
            (3., 4.),
            (0., 5.),
            (-3., 4.),
            (-4., -3.),
            (0., -5.),
        ]
        .map(|(x, y)| Point2::new(x, y));
        let t = [on[0], on[2], on[4]];
        for &p in &on {
            for &q in &on {
                assert_eq!(exact_nearer(t, p, q), Sign::Zero);
                let [a, b, c] = t;
                let r = certified_diff(incircle_approx(a, b, c, q), incircle_approx(a, b, c, p));
                assert_eq!(r, None, "filter answered an exact tie {p:?} {q:?}");
            }
        }
        // The filter must answer most random cases, or it is useless.
        assert!(
            certified * 2 > total,
            "filter certified {certified} of {total}"
        );
    }

    #[test]
    fn lex_sign_orders_x_then_y() {
        let p = Point2::new;
        assert_eq!(lex_sign(p(1., 0.), p(0., 5.)), Sign::Positive);
        assert_eq!(lex_sign(p(0., 1.), p(0., 5.)), Sign::Negative);
        assert_eq!(lex_sign(p(0., 5.), p(0., 5.)), Sign::Zero);
    }
}
