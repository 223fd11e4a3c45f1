//! A sweep over x that pairs query abscissae with the intervals holding them, for the box
//! filters that decide nothing themselves (the nesting forest of a level, the nesting of a
//! mesh's shells): each query meets only the intervals its vertical line crosses, in
//! O((n + m) log(n + m) + pairs) instead of n·m interval tests.

use std::cmp::Ordering::Greater;

/// Calls `visit(q, j)` for every query `q` (with abscissa `x`, in `queries`) and every
/// interval `j` with `lo[j] <= x <= hi[j]`. `lo` and `hi` have one entry per interval.
///
/// The intervals are a filter: with a NaN anywhere, some pairs outside the rule may be
/// visited as well (never fewer), and nothing panics.
pub(crate) fn for_each_x_overlap(
    lo: &[f64],
    hi: &[f64],
    queries: &[(usize, f64)],
    mut visit: impl FnMut(usize, usize),
) {
    let m = lo.len().min(hi.len());
    let order = |key: &[f64]| {
        let mut o: Vec<usize> = (0..m).collect();
        o.sort_by(|&a, &b| key[a].total_cmp(&key[b]));
        o
    };
    let (by_lo, by_hi) = (order(lo), order(hi));
    let mut queries = queries.to_vec();
    queries.sort_by(|a, b| a.1.total_cmp(&b.1));
    // The intervals entered and not yet left, and each one's place there (usize::MAX: not).
    let mut active: Vec<usize> = Vec::new();
    let mut slot = vec![usize::MAX; m];
    let (mut enter, mut leave) = (0, 0);
    for &(q, x) in &queries {
        while enter < m && lo[by_lo[enter]].partial_cmp(&x) != Some(Greater) {
            let j = by_lo[enter];
            slot[j] = active.len();
            active.push(j);
            enter += 1;
        }
        while leave < m && hi[by_hi[leave]] < x {
            let j = by_hi[leave];
            leave += 1;
            let k = std::mem::replace(&mut slot[j], usize::MAX);
            if k == usize::MAX {
                continue; // never entered (a NaN bound): it stays out
            }
            active.swap_remove(k);
            if let Some(&moved) = active.get(k) {
                slot[moved] = k;
            }
        }
        for &j in &active {
            visit(q, j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the definition, on small integer intervals (many shared ends) and queries.
    #[test]
    fn agrees_with_the_definition() {
        let mut seed = 7u64;
        let mut next = |k: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) % k) as f64
        };
        for _ in 0..200 {
            let m = next(30) as usize;
            let (mut lo, mut hi) = (Vec::new(), Vec::new());
            for _ in 0..m {
                let a = next(20);
                lo.push(a);
                hi.push(a + next(6));
            }
            let queries: Vec<(usize, f64)> =
                (0..next(30) as usize).map(|q| (q, next(24))).collect();
            let mut got = Vec::new();
            for_each_x_overlap(&lo, &hi, &queries, |q, j| got.push((q, j)));
            let mut want = Vec::new();
            for &(q, x) in &queries {
                for j in 0..m {
                    if lo[j] <= x && x <= hi[j] {
                        want.push((q, j));
                    }
                }
            }
            got.sort_unstable();
            assert_eq!(got, want);
        }
    }

    #[test]
    fn nan_bounds_and_queries_do_not_panic() {
        let lo = [0.0, f64::NAN, 1.0, -0.0];
        let hi = [2.0, 3.0, f64::NAN, 0.0];
        let q = [(0, 1.0), (1, f64::NAN), (2, -f64::NAN), (3, 0.0)];
        let mut got = Vec::new();
        for_each_x_overlap(&lo, &hi, &q, |q, j| got.push((q, j)));
        // The pairs of the rule are all there (query 0 in interval 0, query 3 in 0 and 3).
        for pair in [(0, 0), (3, 0), (3, 3)] {
            assert!(got.contains(&pair), "{pair:?} in {got:?}");
        }
    }
}
