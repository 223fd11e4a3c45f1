//! Oracle: after inserting an arbitrary point sequence (duplicates, collinear runs, grids, huge
//! and tiny magnitudes are all reachable from the byte encoding below) the Delone tree passes
//! `is_valid()` (exact empty-circle test included), every admissible inserted point is a
//! vertex at exactly its coordinates, duplicates share one id, and refused points leave the
//! tree unchanged. Both construction paths (history DAG and walking) are exercised. Chained
//! point location (`locate_from`) agrees with `locate`.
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
    // Chained location (`locate_from`, each walk from where the previous ended) finds what
    // `locate` finds: the inserted points (in Hilbert order and as inserted), and the
    // midpoints of consecutive ones (on edges, in triangles, outside the hull).
    let sorted = |l: Location| match l {
        Location::OnEdge(a, b) => Location::OnEdge(a.min(b), a.max(b)),
        l => l,
    };
    // (At most 32 of each: the oracle must not dominate the target's executions.)
    let mut queries: Vec<Point2> = inserted.iter().take(32).map(|(p, _)| *p).collect();
    for w in inserted.windows(2).take(32) {
        queries.push(Point2::new(
            0.5 * (w[0].0.x + w[1].0.x),
            0.5 * (w[0].0.y + w[1].0.y),
        ));
    }
    for order in [
        DeloneTree::hilbert_order(&queries),
        (0..queries.len() as u32).collect(),
    ] {
        let mut hint = None;
        for &i in &order {
            let q = queries[i as usize];
            let (loc, h) = dt.locate_from(q, hint);
            hint = h;
            assert_eq!(sorted(loc), sorted(dt.locate(q)), "query {q:?}");
        }
    }
});
