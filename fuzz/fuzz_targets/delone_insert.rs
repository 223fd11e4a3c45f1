//! Oracle: after inserting an arbitrary point sequence (duplicates, collinear runs, grids, huge
//! and tiny magnitudes are all reachable from the byte encoding below) the Delone tree passes
//! `is_valid()` (exact empty-circle test included), every admissible inserted point is a
//! vertex at exactly its coordinates, duplicates share one id, and refused points leave the
//! tree unchanged. Both construction paths (history DAG and walking) are exercised.
#![no_main]

use arbitrary::Arbitrary;
use delone::delone_tree::{DeloneTree, Location};
use delone::predicates::{EXACT_RANGE, Point2};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
enum Coord {
    /// Small integers: grids, collinear runs, co-circular sets, duplicates.
    Small(i8),
    /// An integer scaled by a power of two (huge and tiny magnitudes, exactly).
    Scaled(i16, i8),
    /// Any f64, non-finite and out of range included (must be refused, not crash).
    Raw(f64),
}

impl Coord {
    fn value(&self) -> f64 {
        match *self {
            Coord::Small(v) => v as f64,
            Coord::Scaled(m, e) => m as f64 * 2f64.powi(e as i32),
            Coord::Raw(v) => v,
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Input {
    walking: bool,
    points: Vec<(Coord, Coord)>,
}

fuzz_target!(|input: Input| {
    if input.points.len() > 300 {
        return;
    }
    let mut dt = if input.walking {
        DeloneTree::new_walking()
    } else {
        DeloneTree::new()
    };
    let mut inserted = Vec::new();
    for (cx, cy) in &input.points {
        let p = Point2::new(cx.value(), cy.value());
        let admissible = EXACT_RANGE.contains(p.x) && EXACT_RANGE.contains(p.y);
        let before = dt.num_vertices();
        match dt.insert(p) {
            Ok(v) => {
                assert!(admissible, "accepted an inadmissible point {p:?}");
                assert_eq!(dt.point(v), p);
                assert_eq!(dt.locate(p), Location::OnVertex(v));
                inserted.push((p, v));
            }
            Err(_) => {
                assert!(!admissible, "refused an admissible point {p:?}");
                assert_eq!(dt.num_vertices(), before, "refusal changed the tree");
            }
        }
    }
    if let Err(e) = dt.is_valid() {
        panic!("{e}");
    }
    for (p, v) in &inserted {
        assert_eq!(dt.point(*v), *p);
    }
    // Duplicates share ids: the number of vertices is the number of distinct points.
    let mut distinct: Vec<(u64, u64)> = inserted
        .iter()
        .map(|(p, _)| ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits()))
        .collect();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(dt.num_vertices(), distinct.len());
});
