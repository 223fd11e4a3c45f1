//! Our four predicates against CGAL's Epick kernel (filtered, with an exact fallback), a second
//! exact oracle besides rug (`tests/predicates_exact.rs`): on the 4 × 1,000 fixture cases
//! (`tests/data/predicates`) and on exactly degenerate and ulp-perturbed integer cases.
//!
//! Sign conventions (see `src/reference.rs`): 2D signs agree; CGAL's 3D orientation and
//! side_of_oriented_sphere are the opposites of Shewchuk's orient3d and insphere.
#![cfg(feature = "cgal")]

use delone::predicates::{Point2, Point3, Sign, incircle, insphere, orient2d, orient3d};
use delone::reference;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn fixture(name: &str, ncoords: usize) -> Vec<Vec<f64>> {
    let path = format!(
        "{}/tests/data/predicates/{name}.txt",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let cases: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<f64> = l
                .split_whitespace()
                .skip(1)
                .take(ncoords)
                .map(|t| t.parse().unwrap_or_else(|e| panic!("{path}: {t}: {e}")))
                .collect();
            assert_eq!(f.len(), ncoords, "{path}: {l}");
            f
        })
        .collect();
    assert_eq!(cases.len(), 1000, "{path}");
    cases
}

fn pts2<const N: usize>(c: &[f64]) -> [Point2; N] {
    std::array::from_fn(|i| Point2::new(c[2 * i], c[2 * i + 1]))
}
fn pts3<const N: usize>(c: &[f64]) -> [Point3; N] {
    std::array::from_fn(|i| Point3::new(c[3 * i], c[3 * i + 1], c[3 * i + 2]))
}

/// Small-integer cases (many exact zeros) and the same moved by one ulp in one coordinate.
fn int_cases(ncoords: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut r = StdRng::seed_from_u64(seed);
    let mut out = Vec::new();
    for _ in 0..n {
        let scale = 2f64.powi(r.random_range(-60..60));
        let mut c: Vec<f64> = (0..ncoords)
            .map(|_| r.random_range(-3i32..=3) as f64 * scale + 1024.0 * scale)
            .collect();
        out.push(c.clone());
        let i = r.random_range(0..ncoords);
        c[i] = if r.random_bool(0.5) {
            c[i].next_up()
        } else {
            c[i].next_down()
        };
        out.push(c);
    }
    out
}

fn cases(name: &str, ncoords: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut v = fixture(name, ncoords);
    v.extend(int_cases(ncoords, 2000, seed));
    v
}

/// Both outcomes must occur, so that the comparison is not vacuous.
fn assert_mixed(name: &str, signs: &[Sign]) {
    for s in [Sign::Negative, Sign::Zero, Sign::Positive] {
        assert!(signs.contains(&s), "{name}: no {s:?} case");
    }
}

#[test]
fn orientation_2_agrees() {
    let cs = cases("orient2d", 6, 1);
    let input: Vec<[Point2; 3]> = cs.iter().map(|c| pts2::<3>(c)).collect();
    let cgal = reference::orientation_2(&input).unwrap();
    for (i, (p, s)) in input.iter().zip(&cgal).enumerate() {
        assert_eq!(orient2d(p[0], p[1], p[2]), *s, "case {i}: {p:?}");
    }
    assert_mixed("orient2d", &cgal);
}

#[test]
fn side_of_oriented_circle_agrees() {
    let cs = cases("incircle", 8, 2);
    let input: Vec<[Point2; 4]> = cs.iter().map(|c| pts2::<4>(c)).collect();
    let cgal = reference::side_of_oriented_circle(&input).unwrap();
    for (i, (p, s)) in input.iter().zip(&cgal).enumerate() {
        assert_eq!(incircle(p[0], p[1], p[2], p[3]), *s, "case {i}: {p:?}");
    }
    assert_mixed("incircle", &cgal);
}

#[test]
fn orientation_3_is_opposite_of_orient3d() {
    let cs = cases("orient3d", 12, 3);
    let input: Vec<[Point3; 4]> = cs.iter().map(|c| pts3::<4>(c)).collect();
    let cgal = reference::orientation_3(&input).unwrap();
    for (i, (p, s)) in input.iter().zip(&cgal).enumerate() {
        assert_eq!(
            orient3d(p[0], p[1], p[2], p[3]),
            s.reversed(),
            "case {i}: {p:?}"
        );
    }
    assert_mixed("orient3d", &cgal);
}

#[test]
fn side_of_oriented_sphere_is_opposite_of_insphere() {
    let cs = cases("insphere", 15, 4);
    let input: Vec<[Point3; 5]> = cs.iter().map(|c| pts3::<5>(c)).collect();
    let cgal = reference::side_of_oriented_sphere(&input).unwrap();
    for (i, (p, s)) in input.iter().zip(&cgal).enumerate() {
        assert_eq!(
            insphere(p[0], p[1], p[2], p[3], p[4]),
            s.reversed(),
            "case {i}: {p:?}"
        );
    }
    assert_mixed("insphere", &cgal);
}

/// The conventions themselves, on cases whose answer is known by construction.
#[test]
fn cgal_conventions_on_known_cases() {
    let o = Point3::new(0.0, 0.0, 0.0);
    let x = Point3::new(1.0, 0.0, 0.0);
    let y = Point3::new(0.0, 1.0, 0.0);
    let down = Point3::new(0.0, 0.0, -1.0);
    // Shewchuk: positive (down is below the ccw triangle o, x, y); CGAL: negative.
    assert_eq!(orient3d(o, x, y, down), Sign::Positive);
    assert_eq!(
        reference::orientation_3(&[[o, x, y, down]]).unwrap(),
        vec![Sign::Negative]
    );
    let mx = Point3::new(-1.0, 0.0, 0.0);
    let far = Point3::new(0.0, 0.0, 5.0);
    assert_eq!(insphere(x, y, mx, down, o), Sign::Positive);
    assert_eq!(
        reference::side_of_oriented_sphere(&[[x, y, mx, down, o], [x, y, mx, down, far]]).unwrap(),
        vec![Sign::Negative, Sign::Positive]
    );
}
