//! Oracle: for two small arbitrary levels (duplicates, collinear runs, grids, co-circular
//! sets, huge and tiny magnitudes reachable from the encoding) the Joint Voronoi Diagram of the
//! slab (`build_jvd_from_points`) is built whenever the input is admissible (every coordinate
//! and both heights in the exact range, distinct heights, points on both levels) and then
//! passes its exact `is_valid()` (a Delone tetrahedralization of the slab's points whose
//! bottom and top are the levels' Delone triangulations), each level keeps exactly its
//! distinct points, and every input point maps to a vertex at exactly its coordinates.
//! Inadmissible inputs are refused with a typed error.
#![no_main]

use arbitrary::Arbitrary;
use delone::predicates::{EXACT_RANGE, Point2};
use delone::psm::jvd::build_jvd_from_points_with_ids;
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
enum Coord {
    Small(i8),
    /// Quarter steps in a small box: dense grids and many co-circular quadruples.
    Quarter(i8),
    Scaled(i16, i8),
    Raw(f64),
}

impl Coord {
    fn value(&self) -> f64 {
        match *self {
            Coord::Small(v) => (v % 8) as f64,
            Coord::Quarter(v) => v as f64 / 4.0,
            Coord::Scaled(m, e) => m as f64 * 2f64.powi(e as i32),
            Coord::Raw(v) => v,
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Input {
    z0: Coord,
    z1: Coord,
    level0: Vec<(Coord, Coord)>,
    level1: Vec<(Coord, Coord)>,
    /// Level 1 is level 0 translated by this (small integer) offset: many equal projections.
    copy: Option<(i8, i8)>,
}

fn distinct(pts: &[Point2]) -> usize {
    let mut v: Vec<(u64, u64)> = pts
        .iter()
        .map(|p| ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits()))
        .collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}

fuzz_target!(|input: Input| {
    if input.level0.len() > 48 || input.level1.len() > 48 {
        return;
    }
    let pts = |l: &[(Coord, Coord)]| -> Vec<Point2> {
        l.iter()
            .map(|(x, y)| Point2::new(x.value(), y.value()))
            .collect()
    };
    let p0 = pts(&input.level0);
    let p1 = match input.copy {
        Some((dx, dy)) => p0
            .iter()
            .map(|p| Point2::new(p.x + (dx % 4) as f64, p.y + (dy % 4) as f64))
            .collect(),
        None => pts(&input.level1),
    };
    let (z0, z1) = (input.z0.value(), input.z1.value());
    let ok = |v: f64| v.is_finite() && EXACT_RANGE.contains(v);
    let admissible = ok(z0)
        && ok(z1)
        && z0 != z1
        && !p0.is_empty()
        && !p1.is_empty()
        && p0.iter().chain(&p1).all(|p| ok(p.x) && ok(p.y));
    match build_jvd_from_points_with_ids(&p0, z0, &p1, z1) {
        Err(e) => assert!(!admissible, "admissible slab refused: {e}"),
        Ok((jvd, ids)) => {
            assert!(admissible, "inadmissible slab accepted");
            if let Err(e) = jvd.is_valid() {
                panic!("{e}");
            }
            assert_eq!(jvd.points[0].len(), distinct(&p0));
            assert_eq!(jvd.points[1].len(), distinct(&p1));
            for (lv, inp) in [(0, &p0), (1, &p1)] {
                assert_eq!(ids[lv].len(), inp.len());
                for (p, v) in inp.iter().zip(&ids[lv]) {
                    assert_eq!(jvd.points[lv][v.0 as usize], *p);
                }
            }
        }
    }
});
