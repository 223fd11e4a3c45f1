//! Insertion orders: the seeded shuffle of the random-order Delone tree and the BRIO with
//! Hilbert-sorted rounds of the bulk path. Orders are heuristics for speed only; no
//! topological decision depends on them (the result is the Delaunay triangulation of the
//! points, unique up to the triangulation of co-circular cells).

use crate::predicates::Point2;

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, fixed generator so that the insertion order
/// is reproducible independently of any crate's version.
pub(super) struct SplitMix64(u64);

impl SplitMix64 {
    pub(super) fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }
    pub(super) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (n > 0), by Lemire's multiply-shift (the tiny bias is irrelevant here).
    fn below(&mut self, n: usize) -> usize {
        (((self.next_u64() >> 32) * n as u64) >> 32) as usize
    }
}

/// Fisher–Yates shuffle with a fixed seed.
pub(super) fn shuffle(v: &mut [u32], seed: u64) {
    let mut rng = SplitMix64::new(seed);
    for i in (1..v.len()).rev() {
        let j = rng.below(i + 1);
        v.swap(i, j);
    }
}

/// Index along the Hilbert curve of order 16 of the cell `(x, y)` (classic rotate-and-flip).
fn hilbert_index(mut x: u32, mut y: u32) -> u32 {
    let n: u32 = 1 << 16;
    let mut d: u32 = 0;
    let mut s = n >> 1;
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d = d.wrapping_add(s.wrapping_mul(s).wrapping_mul((3 * rx) ^ ry));
        if ry == 0 {
            if rx == 1 {
                x = n - 1 - x;
                y = n - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s >>= 1;
    }
    d
}

/// The Hilbert index of every point on the 2^16 × 2^16 grid over their bounding box (scaled in
/// f64 for ordering only; a constant axis when the box is flat).
fn hilbert_keys(points: &[Point2]) -> Vec<u32> {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in points {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    let sx = if x1 > x0 { 65535.0 / (x1 - x0) } else { 0.0 };
    let sy = if y1 > y0 { 65535.0 / (y1 - y0) } else { 0.0 };
    points
        .iter()
        .map(|p| {
            let gx = (((p.x - x0) * sx) as u32).min(65535);
            let gy = (((p.y - y0) * sy) as u32).min(65535);
            hilbert_index(gx, gy)
        })
        .collect()
}

/// The indices of `points` sorted along a Hilbert curve over their bounding box (ties by
/// index): consecutive points are near each other, so a sequence of point locations that
/// starts each walk where the previous one ended walks a short way.
pub(super) fn hilbert_order(points: &[Point2]) -> Vec<u32> {
    let mut keys: Vec<(u32, u32)> = hilbert_keys(points)
        .into_iter()
        .enumerate()
        .map(|(i, h)| (h, i as u32))
        .collect();
    keys.sort_unstable();
    keys.into_iter().map(|k| k.1).collect()
}

/// BRIO (Amenta, Choi, Rote 2003): each point is put into a random round (round sizes grow by
/// a factor 8: the last round holds 7/8 of the points, the one before 7/64, …, at most 8
/// rounds), the rounds are inserted in order and each round is sorted along a Hilbert curve
/// over the bounding box. The round of point `i` comes from a seeded hash of `i`, so a single
/// sort of 64-bit keys `(round, Hilbert index, i)` gives the whole order (the keys are computed
/// in one sequential pass: no random access before the sort).
pub(super) fn brio_order(points: &[Point2], seed: u64) -> Vec<u32> {
    let n = points.len();
    if n < 2 {
        return (0..n as u32).collect();
    }
    let mut keys: Vec<u64> = hilbert_keys(points)
        .into_iter()
        .enumerate()
        .map(|(i, h)| {
            let mut rng = SplitMix64::new(seed ^ (i as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93));
            let r = rng.next_u64();
            // Level = number of leading 3-bit groups that are zero (probability 1/8 each).
            let level = ((r.leading_zeros() / 3) as u64).min(7);
            ((7 - level) << 60) | (u64::from(h) << 28) | i as u64
        })
        .collect();
    keys.sort_unstable();
    keys.into_iter()
        .map(|k| (k & ((1 << 28) - 1)) as u32)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hilbert_visits_every_cell_of_a_small_grid_once() {
        // Cells (x, y) < 2^16 at the corners of the top-level quadrants map to distinct,
        // adjacent-in-order indices: check the curve is a bijection on a 4 × 4 sub-block of
        // the first quadrant, whose 16 indices must be exactly 0..16.
        let mut v: Vec<u32> = (0..4)
            .flat_map(|x| (0..4).map(move |y| hilbert_index(x, y)))
            .collect();
        v.sort_unstable();
        assert_eq!(v, (0..16).collect::<Vec<_>>());
    }

    #[test]
    fn shuffle_is_a_permutation_and_deterministic() {
        let mut a: Vec<u32> = (0..1000).collect();
        let mut b = a.clone();
        shuffle(&mut a, 7);
        shuffle(&mut b, 7);
        assert_eq!(a, b);
        assert_ne!(a, (0..1000).collect::<Vec<_>>());
        a.sort_unstable();
        assert_eq!(a, (0..1000).collect::<Vec<_>>());
    }

    #[test]
    fn brio_order_is_a_permutation() {
        let pts: Vec<Point2> = (0..5000)
            .map(|i| Point2::new((i * 37 % 101) as f64, (i * 91 % 103) as f64))
            .collect();
        let mut o = brio_order(&pts, 0);
        o.sort_unstable();
        assert_eq!(o, (0..5000).collect::<Vec<_>>());
    }
}
