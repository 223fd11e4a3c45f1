//! Every sign of `delone::predicates::{orient2d, incircle, orient3d, insphere}` against an exact
//! evaluation of the same determinant in arbitrary-precision integers (`rug`, GMP).
//!
//! The oracle: every finite f64 is `m · 2^e` with integer `m`; scaling all coordinates of one
//! case by the same positive power of two `2^-e_min` turns them into integers without changing
//! the sign of any of the four determinants (each is a homogeneous polynomial in coordinate
//! differences), so the determinant is evaluated exactly in `rug::Integer`.
//!
//! Inputs (all inside each predicate's exact range, `ORIENT2D_RANGE` …, see
//! `src/predicates/mod.rs`):
//! * the 4 × 1,000 fixture cases of the `robust` crate (`tests/data/predicates`, provenance in
//!   its README);
//! * random inputs: uniform, mixed magnitudes, small integers, and tight clusters far from the
//!   origin;
//! * near-degenerate inputs: points exactly on a line / circle / plane / sphere (integer
//!   constructions: lattice lines and planes, Pythagorean points on a circle and a sphere),
//!   scaled by powers of two to magnitudes 1e-100 … 1e100 clamped to the range, optionally
//!   translated far from the origin, then moved by 1–3 ulps (or not moved: exact zeros);
//! * proptest, 100,000 cases per predicate, over the same generators.
//!
//! The checked entry points are tested to refuse NaN, ±inf and magnitudes outside the range in
//! every argument position, and to accept the range's bounds.

use std::sync::OnceLock;

use delone::predicates::{
    self, ExactRange, INCIRCLE_RANGE, INSPHERE_RANGE, ORIENT2D_RANGE, ORIENT3D_RANGE, Point2,
    Point3, PredicateError, Sign,
};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rug::Integer;

// ---------------------------------------------------------------------------------------------
// Exact oracle
// ---------------------------------------------------------------------------------------------

/// `x = m · 2^e` exactly (subnormals included); `(0, 0)` for zero.
fn decompose(x: f64) -> (i64, i32) {
    assert!(x.is_finite(), "oracle needs finite input, got {x}");
    let bits = x.to_bits();
    let neg = bits >> 63 == 1;
    let exp = ((bits >> 52) & 0x7ff) as i32;
    let frac = (bits & ((1u64 << 52) - 1)) as i64;
    let (m, e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1i64 << 52), exp - 1075)
    };
    if m == 0 {
        return (0, 0);
    }
    (if neg { -m } else { m }, e)
}

/// All coordinates of one case as integers, scaled by the same power of two.
fn scaled(coords: &[f64]) -> Vec<Integer> {
    let parts: Vec<(i64, i32)> = coords.iter().map(|&c| decompose(c)).collect();
    let emin = parts
        .iter()
        .filter(|(m, _)| *m != 0)
        .map(|&(_, e)| e)
        .min()
        .unwrap_or(0);
    parts
        .iter()
        .map(|&(m, e)| {
            if m == 0 {
                Integer::new()
            } else {
                Integer::from(m) << ((e - emin) as u32)
            }
        })
        .collect()
}

fn sign_of(v: &Integer) -> Sign {
    match v.cmp0() {
        std::cmp::Ordering::Less => Sign::Negative,
        std::cmp::Ordering::Equal => Sign::Zero,
        std::cmp::Ordering::Greater => Sign::Positive,
    }
}

fn cross(ax: &Integer, ay: &Integer, bx: &Integer, by: &Integer) -> Integer {
    Integer::from(ax * by) - Integer::from(ay * bx)
}

/// Shewchuk's orient2d determinant `(a−c) × (b−c)`.
fn exact_orient2d(a: Point2, b: Point2, c: Point2) -> Sign {
    let v = scaled(&[a.x, a.y, b.x, b.y, c.x, c.y]);
    let acx = Integer::from(&v[0] - &v[4]);
    let acy = Integer::from(&v[1] - &v[5]);
    let bcx = Integer::from(&v[2] - &v[4]);
    let bcy = Integer::from(&v[3] - &v[5]);
    sign_of(&cross(&acx, &acy, &bcx, &bcy))
}

/// Shewchuk's incircle determinant (lifted, relative to `d`).
fn exact_incircle(a: Point2, b: Point2, c: Point2, d: Point2) -> Sign {
    let v = scaled(&[a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y]);
    let dx = |i: usize| Integer::from(&v[2 * i] - &v[6]);
    let dy = |i: usize| Integer::from(&v[2 * i + 1] - &v[7]);
    let (adx, ady, bdx, bdy, cdx, cdy) = (dx(0), dy(0), dx(1), dy(1), dx(2), dy(2));
    let lift = |x: &Integer, y: &Integer| Integer::from(x * x) + Integer::from(y * y);
    let det = lift(&adx, &ady) * cross(&bdx, &bdy, &cdx, &cdy)
        + lift(&bdx, &bdy) * cross(&cdx, &cdy, &adx, &ady)
        + lift(&cdx, &cdy) * cross(&adx, &ady, &bdx, &bdy);
    sign_of(&det)
}

/// Shewchuk's orient3d determinant `det[a−d, b−d, c−d]`.
fn exact_orient3d(a: Point3, b: Point3, c: Point3, d: Point3) -> Sign {
    let v = scaled(&[a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z]);
    let r = |i: usize, k: usize| Integer::from(&v[3 * i + k] - &v[9 + k]);
    let (adx, ady, adz) = (r(0, 0), r(0, 1), r(0, 2));
    let (bdx, bdy, bdz) = (r(1, 0), r(1, 1), r(1, 2));
    let (cdx, cdy, cdz) = (r(2, 0), r(2, 1), r(2, 2));
    let det = adx * cross(&bdy, &bdz, &cdy, &cdz)
        + bdx * cross(&cdy, &cdz, &ady, &adz)
        + cdx * cross(&ady, &adz, &bdy, &bdz);
    sign_of(&det)
}

/// Shewchuk's insphere determinant (lifted, relative to `e`).
fn exact_insphere(a: Point3, b: Point3, c: Point3, d: Point3, e: Point3) -> Sign {
    let v = scaled(&[
        a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z, e.x, e.y, e.z,
    ]);
    let r = |i: usize, k: usize| Integer::from(&v[3 * i + k] - &v[12 + k]);
    let p: Vec<[Integer; 3]> = (0..4).map(|i| [r(i, 0), r(i, 1), r(i, 2)]).collect();
    // Rows (x, y, z, x²+y²+z²) of a−e, b−e, c−e, d−e; Laplace expansion along the lift column.
    let lift: Vec<Integer> = p
        .iter()
        .map(|q| Integer::from(&q[0] * &q[0]) + Integer::from(&q[1] * &q[1]) + &q[2] * &q[2])
        .collect();
    let det3 = |i: usize, j: usize, k: usize| {
        let (a, b, c) = (&p[i], &p[j], &p[k]);
        Integer::from(&a[0] * &cross(&b[1], &b[2], &c[1], &c[2]))
            - Integer::from(&a[1] * &cross(&b[0], &b[2], &c[0], &c[2]))
            + Integer::from(&a[2] * &cross(&b[0], &b[1], &c[0], &c[1]))
    };
    // det[[a,la],[b,lb],[c,lc],[d,ld]] expanded along column 4 (signs −,+,−,+ for rows 1..4).
    let det = Integer::from(&lift[1] * &det3(0, 2, 3)) - Integer::from(&lift[0] * &det3(1, 2, 3))
        + Integer::from(&lift[3] * &det3(0, 1, 2))
        - Integer::from(&lift[2] * &det3(0, 1, 3));
    sign_of(&det)
}

/// The same determinants in plain f64 (no error control): what the tests must beat.
fn naive(pred: Pred, c: &[f64]) -> Sign {
    let sg = |v: f64| {
        if v > 0.0 {
            Sign::Positive
        } else if v < 0.0 {
            Sign::Negative
        } else {
            Sign::Zero
        }
    };
    let cr = |ax: f64, ay: f64, bx: f64, by: f64| ax * by - ay * bx;
    match pred {
        Pred::Orient2d => sg(cr(c[0] - c[4], c[1] - c[5], c[2] - c[4], c[3] - c[5])),
        Pred::Incircle => {
            let d: Vec<f64> = (0..6).map(|i| c[i] - c[6 + i % 2]).collect();
            let l = |i: usize| d[2 * i] * d[2 * i] + d[2 * i + 1] * d[2 * i + 1];
            sg(l(0) * cr(d[2], d[3], d[4], d[5])
                + l(1) * cr(d[4], d[5], d[0], d[1])
                + l(2) * cr(d[0], d[1], d[2], d[3]))
        }
        Pred::Orient3d => {
            let d: Vec<f64> = (0..9).map(|i| c[i] - c[9 + i % 3]).collect();
            sg(d[0] * cr(d[4], d[5], d[7], d[8])
                + d[3] * cr(d[7], d[8], d[1], d[2])
                + d[6] * cr(d[1], d[2], d[4], d[5]))
        }
        Pred::Insphere => {
            let d: Vec<f64> = (0..12).map(|i| c[i] - c[12 + i % 3]).collect();
            let r = |i: usize| [d[3 * i], d[3 * i + 1], d[3 * i + 2]];
            let l = |i: usize| {
                let q = r(i);
                q[0] * q[0] + q[1] * q[1] + q[2] * q[2]
            };
            let det3 = |i: usize, j: usize, k: usize| {
                let (a, b, c) = (r(i), r(j), r(k));
                a[0] * cr(b[1], b[2], c[1], c[2]) - a[1] * cr(b[0], b[2], c[0], c[2])
                    + a[2] * cr(b[0], b[1], c[0], c[1])
            };
            sg(
                l(1) * det3(0, 2, 3) - l(0) * det3(1, 2, 3) + l(3) * det3(0, 1, 2)
                    - l(2) * det3(0, 1, 3),
            )
        }
    }
}

// ---------------------------------------------------------------------------------------------
// One case of each predicate, checked three ways: unchecked, checked, oracle
// ---------------------------------------------------------------------------------------------

fn p2(c: &[f64]) -> Vec<Point2> {
    c.chunks(2).map(|q| Point2::new(q[0], q[1])).collect()
}
fn p3(c: &[f64]) -> Vec<Point3> {
    c.chunks(3).map(|q| Point3::new(q[0], q[1], q[2])).collect()
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pred {
    Orient2d,
    Incircle,
    Orient3d,
    Insphere,
}

impl Pred {
    const ALL: [Pred; 4] = [
        Pred::Orient2d,
        Pred::Incircle,
        Pred::Orient3d,
        Pred::Insphere,
    ];
    fn range(self) -> ExactRange {
        match self {
            Pred::Orient2d => ORIENT2D_RANGE,
            Pred::Incircle => INCIRCLE_RANGE,
            Pred::Orient3d => ORIENT3D_RANGE,
            Pred::Insphere => INSPHERE_RANGE,
        }
    }
    fn dim(self) -> usize {
        match self {
            Pred::Orient2d | Pred::Incircle => 2,
            _ => 3,
        }
    }
    fn npoints(self) -> usize {
        match self {
            Pred::Orient2d => 3,
            Pred::Incircle | Pred::Orient3d => 4,
            Pred::Insphere => 5,
        }
    }
    fn ncoords(self) -> usize {
        self.dim() * self.npoints()
    }
    fn name(self) -> &'static str {
        match self {
            Pred::Orient2d => "orient2d",
            Pred::Incircle => "incircle",
            Pred::Orient3d => "orient3d",
            Pred::Insphere => "insphere",
        }
    }
    fn ours(self, c: &[f64]) -> Sign {
        match self {
            Pred::Orient2d => {
                let p = p2(c);
                predicates::orient2d(p[0], p[1], p[2])
            }
            Pred::Incircle => {
                let p = p2(c);
                predicates::incircle(p[0], p[1], p[2], p[3])
            }
            Pred::Orient3d => {
                let p = p3(c);
                predicates::orient3d(p[0], p[1], p[2], p[3])
            }
            Pred::Insphere => {
                let p = p3(c);
                predicates::insphere(p[0], p[1], p[2], p[3], p[4])
            }
        }
    }
    fn checked(self, c: &[f64]) -> Result<Sign, PredicateError> {
        match self {
            Pred::Orient2d => {
                let p = p2(c);
                predicates::orient2d_checked(p[0], p[1], p[2])
            }
            Pred::Incircle => {
                let p = p2(c);
                predicates::incircle_checked(p[0], p[1], p[2], p[3])
            }
            Pred::Orient3d => {
                let p = p3(c);
                predicates::orient3d_checked(p[0], p[1], p[2], p[3])
            }
            Pred::Insphere => {
                let p = p3(c);
                predicates::insphere_checked(p[0], p[1], p[2], p[3], p[4])
            }
        }
    }
    fn exact(self, c: &[f64]) -> Sign {
        match self {
            Pred::Orient2d => {
                let p = p2(c);
                exact_orient2d(p[0], p[1], p[2])
            }
            Pred::Incircle => {
                let p = p2(c);
                exact_incircle(p[0], p[1], p[2], p[3])
            }
            Pred::Orient3d => {
                let p = p3(c);
                exact_orient3d(p[0], p[1], p[2], p[3])
            }
            Pred::Insphere => {
                let p = p3(c);
                exact_insphere(p[0], p[1], p[2], p[3], p[4])
            }
        }
    }
}

/// The case in a form that can be pasted back as a regression test.
fn show(c: &[f64]) -> String {
    let parts: Vec<String> = c.iter().map(|x| format!("{x:e}")).collect();
    format!("[{}]", parts.join(", "))
}

/// Asserts ours == exact for an in-range case, and that the checked entry point accepts it with
/// the same sign. Returns the sign.
fn check_case(pred: Pred, c: &[f64], what: &str) -> Sign {
    assert_eq!(c.len(), pred.ncoords());
    let r = pred.range();
    assert!(
        c.iter().all(|&x| r.contains(x)),
        "{what}: generator produced an out-of-range {} case {}",
        pred.name(),
        show(c)
    );
    let exact = pred.exact(c);
    let ours = pred.ours(c);
    assert_eq!(
        ours,
        exact,
        "{what}: {} disagrees with the exact sign on {}",
        pred.name(),
        show(c)
    );
    assert_eq!(
        pred.checked(c),
        Ok(exact),
        "{what}: checked {}",
        pred.name()
    );
    exact
}

// ---------------------------------------------------------------------------------------------
// Generators
// ---------------------------------------------------------------------------------------------

/// `2^e` (e within the normal range).
fn pow2(e: i32) -> f64 {
    2f64.powi(e)
}

/// Binary exponent of a decimal magnitude `10^k`.
fn bin_exp(k: i32) -> i32 {
    (k as f64 * std::f64::consts::LOG2_10).round() as i32
}

/// log2 of the range bounds (they are powers of two).
fn range_exps(r: ExactRange) -> (i32, i32) {
    (r.min_abs.log2() as i32, r.max_abs.log2() as i32)
}

/// Moves `x` by `n` ulps up (n > 0) or down (n < 0); zero is left alone (a move would leave
/// the range's normal numbers).
fn ulps(x: f64, n: i32) -> f64 {
    if x == 0.0 {
        return x;
    }
    let mut y = x;
    for _ in 0..n.unsigned_abs() {
        y = if n > 0 { y.next_up() } else { y.next_down() };
    }
    y
}

/// Integer points (a, b) with a² + b² = R², R = 5·13·17 = 1105 (many representations).
fn circle_points() -> &'static [(i64, i64)] {
    static PTS: OnceLock<Vec<(i64, i64)>> = OnceLock::new();
    PTS.get_or_init(|| {
        let r: i64 = 1105;
        let mut v = Vec::new();
        for a in -r..=r {
            let b2 = r * r - a * a;
            let b = (b2 as f64).sqrt().round() as i64;
            if b * b == b2 {
                v.push((a, b));
                if b != 0 {
                    v.push((a, -b));
                }
            }
        }
        v
    })
}

/// Integer points (a, b, c) with a² + b² + c² = R², R = 3·5·7 = 105.
fn sphere_points() -> &'static [(i64, i64, i64)] {
    static PTS: OnceLock<Vec<(i64, i64, i64)>> = OnceLock::new();
    PTS.get_or_init(|| {
        let r: i64 = 105;
        let mut v = Vec::new();
        for a in -r..=r {
            for b in -r..=r {
                let c2 = r * r - a * a - b * b;
                if c2 < 0 {
                    continue;
                }
                let c = (c2 as f64).sqrt().round() as i64;
                if c * c == c2 {
                    v.push((a, b, c));
                    if c != 0 {
                        v.push((a, b, -c));
                    }
                }
            }
        }
        v
    })
}

/// The kinds of generated cases.
const KINDS: u8 = 6;

/// One case of `pred`: `kind` selects the generator, `k` the decimal magnitude (clamped to the
/// predicate's range), the rest comes from `rng`.
fn gen_case(pred: Pred, kind: u8, k: i32, rng: &mut StdRng) -> Vec<f64> {
    let (lo, hi) = range_exps(pred.range());
    match kind % KINDS {
        0 => random_uniform(pred, k, lo, hi, rng),
        1 => random_mixed(pred, lo, hi, rng),
        2 => random_small_int(pred, k, lo, hi, rng),
        3 => random_cluster(pred, k, lo, hi, rng),
        4 => degenerate(pred, k, lo, hi, rng, false),
        _ => degenerate(pred, k, lo, hi, rng, true),
    }
}

/// Uniform in [−1, 1]·2^E with E the clamped magnitude; tiny values flushed to zero so the case
/// stays in range.
fn random_uniform(pred: Pred, k: i32, lo: i32, hi: i32, rng: &mut StdRng) -> Vec<f64> {
    let e = bin_exp(k).clamp(lo + 60, hi - 1);
    (0..pred.ncoords())
        .map(|_| {
            let x = rng.random_range(-1.0..1.0) * pow2(e);
            if x.abs() < pow2(lo) { 0.0 } else { x }
        })
        .collect()
}

/// Every coordinate with its own random exponent anywhere in the range.
fn random_mixed(pred: Pred, lo: i32, hi: i32, rng: &mut StdRng) -> Vec<f64> {
    (0..pred.ncoords())
        .map(|_| {
            if rng.random_range(0..16) == 0 {
                return 0.0;
            }
            let m: f64 = rng.random_range(1.0..2.0);
            let s = if rng.random_bool(0.5) { -1.0 } else { 1.0 };
            s * m * pow2(rng.random_range(lo..hi))
        })
        .collect()
}

/// Small integers times a power of two: many exact degeneracies and duplicates.
fn random_small_int(pred: Pred, k: i32, lo: i32, hi: i32, rng: &mut StdRng) -> Vec<f64> {
    let s = bin_exp(k).clamp(lo, hi - 4);
    (0..pred.ncoords())
        .map(|_| rng.random_range(-4i32..=4) as f64 * pow2(s))
        .collect()
}

/// A tight cluster far from the origin: offset 2^E, spread 2^(E−t) with t up to 50, so that
/// the differences carry only a few significant bits.
fn random_cluster(pred: Pred, k: i32, lo: i32, hi: i32, rng: &mut StdRng) -> Vec<f64> {
    let t = rng.random_range(1..=50);
    let e = bin_exp(k).clamp(lo + t + 1, hi - 2);
    let d = pred.dim();
    let offset: Vec<f64> = (0..d)
        .map(|_| rng.random_range(1.0..2.0) * pow2(e))
        .collect();
    (0..pred.ncoords())
        .map(|i| offset[i % d] + rng.random_range(-1.0..1.0) * pow2(e - t))
        .collect()
}

/// Points exactly on a line / circle / plane / sphere (integers), scaled by 2^s, optionally
/// translated by an integer offset (keeping every coordinate an integer below 2^53 times 2^s),
/// then, if `perturb`, one or more coordinates moved by 1–3 ulps.
fn degenerate(pred: Pred, k: i32, lo: i32, hi: i32, rng: &mut StdRng, perturb: bool) -> Vec<f64> {
    let mut ints: Vec<i64> = match pred {
        Pred::Orient2d => {
            let a = [
                rng.random_range(-1000..=1000),
                rng.random_range(-1000..=1000),
            ];
            let u = [rng.random_range(-30..=30), rng.random_range(-30..=30)];
            let mut v = Vec::new();
            for _ in 0..3 {
                let t: i64 = rng.random_range(-100..=100);
                v.extend([a[0] + t * u[0], a[1] + t * u[1]]);
            }
            v
        }
        Pred::Incircle => {
            let cp = circle_points();
            let c = [
                rng.random_range(-2000..=2000),
                rng.random_range(-2000..=2000),
            ];
            let mut v = Vec::new();
            for _ in 0..4 {
                let (a, b) = cp[rng.random_range(0..cp.len())];
                v.extend([c[0] + a, c[1] + b]);
            }
            v
        }
        Pred::Orient3d => {
            let r = |rng: &mut StdRng, m: i64| rng.random_range(-m..=m);
            let a = [r(rng, 1000), r(rng, 1000), r(rng, 1000)];
            let u = [r(rng, 8), r(rng, 8), r(rng, 8)];
            // Sometimes the plane z = const (a lifted 2D configuration, as in a slab).
            let flat = rng.random_bool(0.25);
            let w = if flat {
                [r(rng, 8), r(rng, 8), 0]
            } else {
                [r(rng, 8), r(rng, 8), r(rng, 8)]
            };
            let u = if flat { [u[0], u[1], 0] } else { u };
            let mut v = Vec::new();
            for _ in 0..4 {
                let (i, j) = (r(rng, 50), r(rng, 50));
                v.extend((0..3).map(|q| a[q] + i * u[q] + j * w[q]));
            }
            v
        }
        Pred::Insphere => {
            let sp = sphere_points();
            let c = [
                rng.random_range(-200..=200),
                rng.random_range(-200..=200),
                rng.random_range(-200..=200),
            ];
            let mut v = Vec::new();
            for _ in 0..5 {
                let (a, b, z) = sp[rng.random_range(0..sp.len())];
                v.extend([c[0] + a, c[1] + b, c[2] + z]);
            }
            v
        }
    };
    // Optional translation far away (in units of the lattice): up to 2^40, keeping < 2^53.
    if rng.random_bool(0.5) {
        let t = rng.random_range(12..=40);
        let d = pred.dim();
        let off: Vec<i64> = (0..d)
            .map(|_| rng.random_range(-(1i64 << t)..=(1i64 << t)))
            .collect();
        for (i, x) in ints.iter_mut().enumerate() {
            *x += off[i % d];
        }
    }
    let bits = ints
        .iter()
        .map(|x| 64 - x.unsigned_abs().leading_zeros() as i32)
        .max()
        .unwrap_or(0);
    // Largest coordinate ≈ 10^k: scale 2^s with s + bits ≈ bin_exp(k), clamped so the smallest
    // non-zero coordinate (≥ 2^s > 2^lo, moved down by 3 ulps) and the largest (< 2^(s+bits),
    // moved up by 3 ulps) stay in the range.
    let s = (bin_exp(k) - bits).clamp(lo + 1, hi - bits - 1);
    let mut c: Vec<f64> = ints.iter().map(|&x| x as f64 * pow2(s)).collect();
    if perturb {
        let moves = rng.random_range(1..=3);
        for _ in 0..moves {
            let i = if rng.random_bool(0.5) {
                // A coordinate of the last point (the one tested against the others).
                c.len() - pred.dim() + rng.random_range(0..pred.dim())
            } else {
                rng.random_range(0..c.len())
            };
            let n = rng.random_range(1..=3) * if rng.random_bool(0.5) { 1 } else { -1 };
            c[i] = ulps(c[i], n);
        }
    }
    c
}

// ---------------------------------------------------------------------------------------------
// The oracle itself (so that a wrong oracle cannot agree with a wrong predicate by accident)
// ---------------------------------------------------------------------------------------------

#[test]
fn oracle_has_shewchuk_conventions() {
    let o = Point2::new(0.0, 0.0);
    let x = Point2::new(1.0, 0.0);
    let y = Point2::new(0.0, 1.0);
    assert_eq!(exact_orient2d(o, x, y), Sign::Positive);
    assert_eq!(exact_orient2d(o, y, x), Sign::Negative);
    assert_eq!(exact_orient2d(o, x, Point2::new(2.0, 0.0)), Sign::Zero);
    // Unit circle through (1,0), (0,1), (−1,0) counter-clockwise: origin inside.
    let m = Point2::new(-1.0, 0.0);
    assert_eq!(exact_incircle(x, y, m, o), Sign::Positive);
    assert_eq!(exact_incircle(x, y, m, Point2::new(0.0, -1.0)), Sign::Zero);
    assert_eq!(
        exact_incircle(x, y, m, Point2::new(3.0, 0.0)),
        Sign::Negative
    );
    assert_eq!(exact_incircle(y, x, m, o), Sign::Negative);
    // det[a−d, b−d, c−d] > 0: d below the plane of a, b, c (ccw seen from above).
    let a = Point3::new(0.0, 0.0, 0.0);
    let b = Point3::new(1.0, 0.0, 0.0);
    let c = Point3::new(0.0, 1.0, 0.0);
    assert_eq!(
        exact_orient3d(a, b, c, Point3::new(0.0, 0.0, -1.0)),
        Sign::Positive
    );
    assert_eq!(
        exact_orient3d(a, b, c, Point3::new(0.0, 0.0, 1.0)),
        Sign::Negative
    );
    assert_eq!(
        exact_orient3d(a, b, c, Point3::new(5.0, 7.0, 0.0)),
        Sign::Zero
    );
    // Unit sphere: a, b, c, d positively oriented, centre inside, antipode on, far point out.
    let d = Point3::new(0.0, 0.0, -1.0);
    let (b1, c1, a1) = (
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
        Point3::new(-1.0, 0.0, 0.0),
    );
    assert_eq!(exact_orient3d(b1, c1, a1, d), Sign::Positive);
    assert_eq!(exact_insphere(b1, c1, a1, d, a), Sign::Positive);
    assert_eq!(
        exact_insphere(b1, c1, a1, d, Point3::new(0.0, 0.0, 1.0)),
        Sign::Zero
    );
    assert_eq!(
        exact_insphere(b1, c1, a1, d, Point3::new(0.0, 0.0, 2.0)),
        Sign::Negative
    );
    assert_eq!(exact_insphere(c1, b1, a1, d, a), Sign::Negative);
    // Scaling invariance with extreme exponents (the oracle's only trick).
    let t = |p: Point2| Point2::new(p.x * 2f64.powi(-1000), p.y * 2f64.powi(-1000));
    assert_eq!(exact_orient2d(t(o), t(x), t(y)), Sign::Positive);
    assert_eq!(decompose(5e-324), (1, -1074));
    let (m, e) = decompose(-1.5);
    assert_eq!(m as f64 * 2f64.powi(e), -1.5);
}

// ---------------------------------------------------------------------------------------------
// Fixtures
// ---------------------------------------------------------------------------------------------

fn fixture(pred: Pred) -> Vec<(Vec<f64>, f64)> {
    let path = format!(
        "{}/tests/data/predicates/{}.txt",
        env!("CARGO_MANIFEST_DIR"),
        pred.name()
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<f64> = l
                .split_whitespace()
                .skip(1)
                .map(|t| t.parse().unwrap_or_else(|e| panic!("{path}: {t}: {e}")))
                .collect();
            assert_eq!(f.len(), pred.ncoords() + 1, "{path}: {l}");
            let sign = f[pred.ncoords()];
            (f[..pred.ncoords()].to_vec(), sign)
        })
        .collect()
}

fn fixture_sign(s: f64) -> Sign {
    if s > 0.0 {
        Sign::Positive
    } else if s < 0.0 {
        Sign::Negative
    } else {
        Sign::Zero
    }
}

#[test]
fn fixtures_agree_with_exact_and_file() {
    for pred in Pred::ALL {
        let cases = fixture(pred);
        assert_eq!(cases.len(), 1000, "{}", pred.name());
        let mut zeros = 0;
        for (i, (c, s)) in cases.iter().enumerate() {
            let exact = check_case(pred, c, &format!("fixture {} line {}", pred.name(), i + 1));
            assert_eq!(
                exact,
                fixture_sign(*s),
                "fixture {} line {}: file's sign",
                pred.name(),
                i + 1
            );
            zeros += usize::from(exact == Sign::Zero);
        }
        // The fixtures are hard but not degenerate cases; nothing to assert about zeros beyond
        // the file's own signs.
        let _ = zeros;
    }
}

// ---------------------------------------------------------------------------------------------
// Deterministic sweeps: every generator × every decade 1e-100 … 1e100
// ---------------------------------------------------------------------------------------------

#[test]
fn sweep_random_and_near_degenerate_over_magnitudes() {
    for pred in Pred::ALL {
        let mut rng = StdRng::seed_from_u64(0x5eed ^ pred as u64);
        let mut zero = 0usize;
        let mut nonzero = 0usize;
        let mut naive_wrong = 0usize;
        for k in (-100..=100).step_by(5) {
            for kind in 0..KINDS {
                for _ in 0..40 {
                    let c = gen_case(pred, kind, k, &mut rng);
                    let what = format!("sweep kind {kind} 1e{k}");
                    let exact = check_case(pred, &c, &what);
                    match exact {
                        Sign::Zero => zero += 1,
                        _ => nonzero += 1,
                    }
                    naive_wrong += usize::from(naive(pred, &c) != exact);
                }
            }
        }
        // The unperturbed degenerate generator must really produce exact zeros, and the
        // perturbed one must produce non-zeros: otherwise the sweep tests nothing hard.
        assert!(zero > 500, "{}: only {zero} exact zeros", pred.name());
        assert!(nonzero > 2000, "{}: only {nonzero} non-zeros", pred.name());
        // And plain f64 evaluation must get many of them wrong: the cases reach the adaptive
        // stages of the predicates.
        assert!(
            naive_wrong > 200,
            "{}: plain f64 wrong on only {naive_wrong} cases",
            pred.name()
        );
    }
}

/// The perturbed degenerate cases sit right at the boundary: both signs must occur, and at the
/// edges of each range (the clamps of the generator).
#[test]
fn near_degenerate_at_range_edges_have_both_signs() {
    for pred in Pred::ALL {
        let mut rng = StdRng::seed_from_u64(77 + pred as u64);
        for k in [-400, 400] {
            let mut seen = [0usize; 3];
            for _ in 0..600 {
                let c = degenerate(
                    pred,
                    k,
                    range_exps(pred.range()).0,
                    range_exps(pred.range()).1,
                    &mut rng,
                    true,
                );
                let s = check_case(pred, &c, &format!("edge 1e{k}"));
                seen[(s as i32 + 1) as usize] += 1;
            }
            assert!(
                seen[0] > 0 && seen[2] > 0,
                "{} at 1e{k}: signs seen {seen:?}",
                pred.name()
            );
        }
    }
}

/// Exactly at the bounds of each range (max_abs and min_abs themselves).
#[test]
fn cases_at_the_exact_bounds() {
    for pred in Pred::ALL {
        let r = pred.range();
        let mut rng = StdRng::seed_from_u64(3);
        for _ in 0..2000 {
            let c: Vec<f64> = (0..pred.ncoords())
                .map(|_| {
                    let v = match rng.random_range(0..5) {
                        0 => 0.0,
                        1 => r.max_abs,
                        2 => r.min_abs,
                        3 => r.max_abs.next_down(),
                        _ => r.min_abs.next_up(),
                    };
                    if rng.random_bool(0.5) { -v } else { v }
                })
                .collect();
            check_case(pred, &c, "bounds");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Checked entry points
// ---------------------------------------------------------------------------------------------

#[test]
fn checked_entry_points_reject_bad_coordinates_in_every_position() {
    for pred in Pred::ALL {
        let r = pred.range();
        // A valid non-degenerate base case.
        let mut rng = StdRng::seed_from_u64(11);
        let base = random_uniform(pred, 0, range_exps(r).0, range_exps(r).1, &mut rng);
        assert!(pred.checked(&base).is_ok());
        let bad = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            r.max_abs.next_up(),
            -r.max_abs.next_up(),
            r.min_abs.next_down(),
            -r.min_abs.next_down(),
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
        ];
        for i in 0..pred.ncoords() {
            for &b in &bad {
                let mut c = base.clone();
                c[i] = b;
                let res = pred.checked(&c);
                if b.is_finite() {
                    match res {
                        Err(PredicateError::OutOfRange {
                            value, predicate, ..
                        }) => {
                            assert_eq!(value.to_bits(), b.to_bits());
                            assert_eq!(predicate, pred.name());
                        }
                        other => panic!("{} pos {i} value {b:e}: {other:?}", pred.name()),
                    }
                } else {
                    assert!(
                        matches!(res, Err(PredicateError::NonFinite { .. })),
                        "{} pos {i} value {b}: {res:?}",
                        pred.name()
                    );
                }
            }
            for ok in [0.0, -0.0, r.max_abs, -r.max_abs, r.min_abs, -r.min_abs] {
                let mut c = base.clone();
                c[i] = ok;
                assert_eq!(pred.checked(&c), Ok(pred.exact(&c)), "{}", pred.name());
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// proptest: 100,000 cases per predicate
// ---------------------------------------------------------------------------------------------

fn case_strategy(pred: Pred) -> impl Strategy<Value = Vec<f64>> {
    (0u8..KINDS, -100i32..=100, any::<u64>())
        .prop_map(move |(kind, k, seed)| gen_case(pred, kind, k, &mut StdRng::seed_from_u64(seed)))
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 100_000,
        max_shrink_iters: 2_000,
        ..ProptestConfig::default()
    }
}

fn prop_check(pred: Pred, c: &[f64]) -> Result<(), TestCaseError> {
    let exact = pred.exact(c);
    prop_assert_eq!(pred.ours(c), exact, "{} on {}", pred.name(), show(c));
    prop_assert_eq!(pred.checked(c), Ok(exact));
    Ok(())
}

/// Runs 100,000 proptest cases of `pred` and checks that they all ran.
fn run_prop(pred: Pred) {
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let ran = std::cell::Cell::new(0usize);
    let result = runner.run(&case_strategy(pred), |c| {
        ran.set(ran.get() + 1);
        prop_check(pred, &c)
    });
    if let Err(e) = result {
        panic!("{}: {e}", pred.name());
    }
    assert!(
        ran.get() >= 100_000,
        "{}: only {} cases",
        pred.name(),
        ran.get()
    );
}

#[test]
fn prop_orient2d() {
    run_prop(Pred::Orient2d);
}

#[test]
fn prop_incircle() {
    run_prop(Pred::Incircle);
}

#[test]
fn prop_orient3d() {
    run_prop(Pred::Orient3d);
}

#[test]
fn prop_insphere() {
    run_prop(Pred::Insphere);
}

/// The oriented variants are the raw sign times the orientation.
#[test]
fn oriented_variants_match_exact() {
    let mut rng = StdRng::seed_from_u64(99);
    for _ in 0..5000 {
        let kind = rng.random_range(0..KINDS);
        let k = rng.random_range(-100..=100);
        let c = gen_case(Pred::Incircle, kind, k, &mut rng);
        let p = p2(&c);
        let want = exact_incircle(p[0], p[1], p[2], p[3]).times(exact_orient2d(p[0], p[1], p[2]));
        assert_eq!(
            predicates::incircle_oriented(p[0], p[1], p[2], p[3]),
            want,
            "{}",
            show(&c)
        );
        let c = gen_case(Pred::Insphere, kind, k, &mut rng);
        let p = p3(&c);
        let want = exact_insphere(p[0], p[1], p[2], p[3], p[4])
            .times(exact_orient3d(p[0], p[1], p[2], p[3]));
        assert_eq!(
            predicates::insphere_oriented(p[0], p[1], p[2], p[3], p[4]),
            want,
            "{}",
            show(&c)
        );
    }
}
