//! Oracle: the sign of each of the four predicates on arbitrary f64 inputs inside its exact
//! range equals the sign of the same determinant evaluated in exact rationals (rug).
#![no_main]

use delone::predicates::*;
use libfuzzer_sys::fuzz_target;
use rug::Rational;

fn q(v: f64) -> Rational {
    Rational::from_f64(v).expect("finite")
}

fn sign(r: &Rational) -> Sign {
    match r.cmp0() {
        std::cmp::Ordering::Less => Sign::Negative,
        std::cmp::Ordering::Equal => Sign::Zero,
        std::cmp::Ordering::Greater => Sign::Positive,
    }
}

fn det3(m: [[Rational; 3]; 3]) -> Rational {
    let [a, b, c] = m;
    let t1 = Rational::from(&b[1] * &c[2]) - Rational::from(&b[2] * &c[1]);
    let t2 = Rational::from(&b[0] * &c[2]) - Rational::from(&b[2] * &c[0]);
    let t3 = Rational::from(&b[0] * &c[1]) - Rational::from(&b[1] * &c[0]);
    Rational::from(&a[0] * &t1) - Rational::from(&a[1] * &t2) + Rational::from(&a[2] * &t3)
}

fn det4(m: [[Rational; 4]; 4]) -> Rational {
    let mut total = Rational::new();
    for col in 0..4 {
        let minor: [[Rational; 3]; 3] = std::array::from_fn(|i| {
            let row = &m[i + 1];
            let mut it = (0..4).filter(|&c| c != col).map(|c| row[c].clone());
            std::array::from_fn(|_| it.next().unwrap())
        });
        let term = Rational::from(&m[0][col] * &det3(minor));
        if col % 2 == 0 {
            total += term;
        } else {
            total -= term;
        }
    }
    total
}

/// Maps arbitrary f64 into the range: non-finite and out-of-range values are skipped by the
/// caller; this keeps the fuzzer's inputs meaningful.
fn admissible(v: &[f64], r: &ExactRange) -> bool {
    v.iter().all(|&x| r.contains(x))
}

fuzz_target!(|data: (u8, [f64; 15])| {
    let (which, v) = data;
    match which % 4 {
        0 => {
            if !admissible(&v[..6], &ORIENT2D_RANGE) {
                return;
            }
            let (a, b, c) = (
                Point2::new(v[0], v[1]),
                Point2::new(v[2], v[3]),
                Point2::new(v[4], v[5]),
            );
            let m = [
                [q(a.x) - q(c.x), q(a.y) - q(c.y), Rational::from(1)],
                [q(b.x) - q(c.x), q(b.y) - q(c.y), Rational::from(1)],
                [Rational::new(), Rational::new(), Rational::from(1)],
            ];
            assert_eq!(
                orient2d(a, b, c),
                sign(&det3(m)),
                "orient2d {a:?} {b:?} {c:?}"
            );
        }
        1 => {
            if !admissible(&v[..8], &INCIRCLE_RANGE) {
                return;
            }
            let p: [Point2; 4] = std::array::from_fn(|i| Point2::new(v[2 * i], v[2 * i + 1]));
            let m: [[Rational; 3]; 3] = std::array::from_fn(|i| {
                let dx = q(p[i].x) - q(p[3].x);
                let dy = q(p[i].y) - q(p[3].y);
                let l = Rational::from(&dx * &dx) + Rational::from(&dy * &dy);
                [dx, dy, l]
            });
            assert_eq!(
                incircle(p[0], p[1], p[2], p[3]),
                sign(&det3(m)),
                "incircle {p:?}"
            );
        }
        2 => {
            if !admissible(&v[..12], &ORIENT3D_RANGE) {
                return;
            }
            let p: [Point3; 4] =
                std::array::from_fn(|i| Point3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]));
            let m: [[Rational; 3]; 3] = std::array::from_fn(|i| {
                [
                    q(p[i].x) - q(p[3].x),
                    q(p[i].y) - q(p[3].y),
                    q(p[i].z) - q(p[3].z),
                ]
            });
            assert_eq!(
                orient3d(p[0], p[1], p[2], p[3]),
                sign(&det3(m)),
                "orient3d {p:?}"
            );
        }
        _ => {
            if !admissible(&v, &INSPHERE_RANGE) {
                return;
            }
            let p: [Point3; 5] =
                std::array::from_fn(|i| Point3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]));
            let m: [[Rational; 4]; 4] = std::array::from_fn(|i| {
                let dx = q(p[i].x) - q(p[4].x);
                let dy = q(p[i].y) - q(p[4].y);
                let dz = q(p[i].z) - q(p[4].z);
                let l = Rational::from(&dx * &dx)
                    + Rational::from(&dy * &dy)
                    + Rational::from(&dz * &dz);
                [dx, dy, dz, l]
            });
            // Shewchuk's insphere is det[p_i - e, |p_i - e|^2] with rows a, b, c, d.
            let exact = sign(&det4(m));
            assert_eq!(
                insphere(p[0], p[1], p[2], p[3], p[4]),
                exact,
                "insphere {p:?}"
            );
        }
    }
});
