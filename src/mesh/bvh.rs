//! A bounding-volume hierarchy (BVH) of axis-aligned boxes over a set of triangles.
//!
//! Built top-down by median splits of the box centres along the longest axis (the split is a
//! heuristic and uses f64 centres; correctness never depends on it). Node boxes are unions of
//! the exact triangle boxes, so an overlap query never misses a pair whose closed boxes touch.
//! Used for candidate pairs of the self-intersection test and for nearest-triangle queries of
//! the Hausdorff distance.
//!
//! For the pair traversal the items may carry a second bound, [`Diag`]: their extents along
//! the six diagonals `x ± y`, `x ± z`, `y ± z`, rounded outward. A box is a poor bound for a
//! long thin face at an angle to the axes — the faces between two fine contour levels, a
//! point spacing wide and a slab high, run along the contour — and two such faces side by side
//! have overlapping boxes where their diagonal extents are apart (a face whose contour runs at
//! 45° to the axes). Two bounds apart along any axis or diagonal mean the items are apart (a
//! separating direction), so the extra test only removes pairs that cannot meet.

use super::Aabb;
use crate::predicates::Point3;

const LEAF_SIZE: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Node {
    bbox: Aabb,
    /// Leaf: items `start..start + count`; inner: children `left` and `left + 1`… stored as
    /// explicit indices.
    start: u32,
    count: u32,
    left: u32,
    right: u32,
    /// Items in the subtree.
    size: u32,
    /// The union of the items' diagonal bounds ([`Diag::ALL`] without them).
    diag: Diag,
}

/// A conservative bound of a set of points along the six diagonals `x + y`, `x − y`, `x + z`,
/// `x − z`, `y + z`, `y − z`: for every point and diagonal `k`, `lo[k] ≤` the exact value
/// `≤ hi[k]` (the f64 sum is widened by one step each way, which covers its rounding, then
/// rounded outward to f32 to keep the bound small).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diag {
    lo: [f32; 6],
    hi: [f32; 6],
}

impl Diag {
    /// The empty bound (the identity of [`Diag::union`]).
    pub const EMPTY: Diag = Diag {
        lo: [f32::INFINITY; 6],
        hi: [f32::NEG_INFINITY; 6],
    };
    /// The bound of everything: overlaps every bound.
    pub const ALL: Diag = Diag {
        lo: [f32::NEG_INFINITY; 6],
        hi: [f32::INFINITY; 6],
    };

    /// The bound of `points` ([`Diag::ALL`] if a coordinate is NaN).
    pub fn of_points(points: &[Point3]) -> Diag {
        let mut d = Diag::EMPTY;
        for p in points {
            let v = [
                p.x + p.y,
                p.x - p.y,
                p.x + p.z,
                p.x - p.z,
                p.y + p.z,
                p.y - p.z,
            ];
            for (k, x) in v.into_iter().enumerate() {
                if x.is_nan() {
                    return Diag::ALL;
                }
                d.lo[k] = d.lo[k].min(down32(x.next_down()));
                d.hi[k] = d.hi[k].max(up32(x.next_up()));
            }
        }
        d
    }

    /// The smallest bound holding both.
    pub fn union(self, o: Diag) -> Diag {
        let mut r = self;
        for k in 0..6 {
            r.lo[k] = r.lo[k].min(o.lo[k]);
            r.hi[k] = r.hi[k].max(o.hi[k]);
        }
        r
    }

    /// Whether the two bounds overlap (touching counts) on all six diagonals.
    #[inline]
    pub fn overlaps(&self, o: &Diag) -> bool {
        (0..6).all(|k| self.lo[k] <= o.hi[k] && o.lo[k] <= self.hi[k])
    }
}

/// The largest f32 not above `x` (f32::MAX for a finite `x` beyond it, -inf below -f32::MAX).
fn down32(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) > x { y.next_down() } else { y }
}

/// The smallest f32 not below `x`.
fn up32(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) < x { y.next_up() } else { y }
}

/// A BVH over items with boxes (item `i` is the caller's index `ids[i]`).
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    items: Vec<u32>,
    boxes: Vec<Aabb>,
    /// The items' diagonal bounds, indexed like `boxes` (empty: none given).
    diags: Vec<Diag>,
}

impl Bvh {
    /// Builds the hierarchy over `boxes` (indexed by the caller's ids `0..boxes.len()`), keeping
    /// only the ids with `include[i]`.
    pub fn build(boxes: Vec<Aabb>, include: impl Fn(usize) -> bool) -> Bvh {
        Bvh::build_with_diagonals(boxes, Vec::new(), include)
    }

    /// As [`Bvh::build`], with each item's diagonal bound too (`diags` indexed like `boxes`,
    /// or empty), which the pair traversal [`Bvh::par_self_overlaps`] tests as well.
    pub fn build_with_diagonals(
        boxes: Vec<Aabb>,
        diags: Vec<Diag>,
        include: impl Fn(usize) -> bool,
    ) -> Bvh {
        assert!(diags.is_empty() || diags.len() == boxes.len());
        let mut items: Vec<u32> = (0..boxes.len() as u32)
            .filter(|&i| include(i as usize))
            .collect();
        let centers: Vec<[f64; 3]> = boxes.iter().map(|b| b.center()).collect();
        let mut nodes = Vec::with_capacity(2 * items.len() / LEAF_SIZE + 1);
        if !items.is_empty() {
            let n = items.len();
            build_rec(&mut nodes, &mut items, 0, n, &boxes, &diags, &centers);
        }
        Bvh {
            nodes,
            items,
            boxes,
            diags,
        }
    }

    /// Whether the bounds of items `i` and `j` overlap (box and diagonals).
    #[inline]
    fn items_overlap(&self, i: u32, j: u32) -> bool {
        self.boxes[i as usize].overlaps(&self.boxes[j as usize])
            && (self.diags.is_empty() || self.diags[i as usize].overlaps(&self.diags[j as usize]))
    }

    /// Whether the bounds of nodes `a` and `b` overlap (box and diagonals).
    #[inline]
    fn nodes_overlap(&self, a: u32, b: u32) -> bool {
        let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        na.bbox.overlaps(&nb.bbox) && na.diag.overlaps(&nb.diag)
    }

    /// Whether the bounds of item `i` and node `n` overlap (box and diagonals).
    #[inline]
    fn item_node_overlap(&self, i: u32, n: &Node) -> bool {
        self.boxes[i as usize].overlaps(&n.bbox)
            && (self.diags.is_empty() || self.diags[i as usize].overlaps(&n.diag))
    }

    /// Whether the hierarchy is empty.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The box of item `i`.
    pub fn item_box(&self, i: usize) -> &Aabb {
        &self.boxes[i]
    }

    /// Calls `f(id)` for every item whose closed box overlaps `q`.
    pub fn for_each_overlap(&self, q: &Aabb, mut f: impl FnMut(u32)) {
        if self.nodes.is_empty() {
            return;
        }
        // The tree is balanced (median splits): depth ≤ log2(n) + 1 < 64.
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !node.bbox.overlaps(q) {
                continue;
            }
            if node.count > 0 {
                for &id in &self.items[node.start as usize..(node.start + node.count) as usize] {
                    if self.boxes[id as usize].overlaps(q) {
                        f(id);
                    }
                }
            } else {
                stack[top] = node.left;
                stack[top + 1] = node.right;
                top += 2;
            }
        }
    }

    /// Every unordered pair of distinct items whose closed boxes overlap, each pair once, by a
    /// traversal of the tree against itself (node pairs whose boxes are apart are skipped as a
    /// whole), in parallel: `test(i, j)` (with `i < j`) is called once per such pair and its
    /// `Some` results are collected, in no particular order.
    pub fn par_self_overlaps<T: Send>(
        &self,
        test: impl Fn(u32, u32) -> Option<T> + Sync,
    ) -> Vec<T> {
        use rayon::prelude::*;
        if self.nodes.is_empty() {
            return Vec::new();
        }
        // Split the traversal into independent node pairs, then walk each on its own.
        let mut tasks = Vec::new();
        self.split_pairs(0, 0, 10, &mut tasks);
        tasks
            .into_par_iter()
            .flat_map_iter(|(a, b)| {
                let mut out = Vec::new();
                self.walk_pair(a, b, &mut |i, j| {
                    let (i, j) = if i < j { (i, j) } else { (j, i) };
                    if let Some(t) = test(i, j) {
                        out.push(t);
                    }
                });
                out
            })
            .collect()
    }

    /// The children of node `n`, or `None` for a leaf.
    fn children(&self, n: u32) -> Option<(u32, u32)> {
        let node = &self.nodes[n as usize];
        (node.count == 0).then_some((node.left, node.right))
    }

    /// The node pairs (of the traversal of `(a, b)`) down to `depth` more levels.
    fn split_pairs(&self, a: u32, b: u32, depth: u32, tasks: &mut Vec<(u32, u32)>) {
        if a != b && !self.nodes_overlap(a, b) {
            return;
        }
        if depth == 0 {
            tasks.push((a, b));
            return;
        }
        if a == b {
            match self.children(a) {
                Some((l, r)) => {
                    self.split_pairs(l, l, depth - 1, tasks);
                    self.split_pairs(r, r, depth - 1, tasks);
                    self.split_pairs(l, r, depth - 1, tasks);
                }
                None => tasks.push((a, b)),
            }
            return;
        }
        match (self.children(a), self.children(b)) {
            (Some((l, r)), _) => {
                self.split_pairs(l, b, depth - 1, tasks);
                self.split_pairs(r, b, depth - 1, tasks);
            }
            (None, Some((l, r))) => {
                self.split_pairs(a, l, depth - 1, tasks);
                self.split_pairs(a, r, depth - 1, tasks);
            }
            (None, None) => tasks.push((a, b)),
        }
    }

    /// Calls `f(i, j)` for the overlapping item pairs of node pair `(a, b)`: within node `a`
    /// when `a == b` (each unordered pair once), else one item of each.
    fn walk_pair(&self, a: u32, b: u32, f: &mut impl FnMut(u32, u32)) {
        let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        if a != b && !self.nodes_overlap(a, b) {
            return;
        }
        let items = |n: &Node| &self.items[n.start as usize..(n.start + n.count) as usize];
        match (self.children(a), self.children(b)) {
            (None, None) if a == b => {
                let it = items(na);
                for (k, &i) in it.iter().enumerate() {
                    for &j in &it[k + 1..] {
                        if self.items_overlap(i, j) {
                            f(i, j);
                        }
                    }
                }
            }
            (None, None) => {
                for &i in items(na) {
                    if !self.item_node_overlap(i, nb) {
                        continue;
                    }
                    for &j in items(nb) {
                        if self.items_overlap(i, j) {
                            f(i, j);
                        }
                    }
                }
            }
            (Some((l, r)), _) if a == b => {
                self.walk_pair(l, l, f);
                self.walk_pair(r, r, f);
                self.walk_pair(l, r, f);
            }
            // Split the inner node, or of two inner nodes the one with more items.
            (Some((l, r)), Some((bl, br))) => {
                if na.size >= nb.size {
                    self.walk_pair(l, b, f);
                    self.walk_pair(r, b, f);
                } else {
                    self.walk_pair(a, bl, f);
                    self.walk_pair(a, br, f);
                }
            }
            (Some((l, r)), None) => {
                self.walk_pair(l, b, f);
                self.walk_pair(r, b, f);
            }
            (None, Some((l, r))) => {
                self.walk_pair(a, l, f);
                self.walk_pair(a, r, f);
            }
        }
    }

    /// The item minimising `dist2(p, id)` (a squared distance that the item's box bounds from
    /// below, as [`Aabb::dist2`] does for any point of the box), with that distance. `None`
    /// when empty.
    pub fn nearest(&self, p: [f64; 3], dist2: impl Fn(u32) -> f64) -> Option<(u32, f64)> {
        if self.nodes.is_empty() {
            return None;
        }
        let mut best: Option<(u32, f64)> = None;
        let mut stack = vec![(0u32, self.nodes[0].bbox.dist2(p))];
        while let Some((n, lb)) = stack.pop() {
            if let Some((_, d)) = best
                && lb > d
            {
                continue;
            }
            let node = &self.nodes[n as usize];
            if node.count > 0 {
                for &id in &self.items[node.start as usize..(node.start + node.count) as usize] {
                    let d = dist2(id);
                    if best.is_none_or(|(_, bd)| d < bd) {
                        best = Some((id, d));
                    }
                }
            } else {
                let dl = self.nodes[node.left as usize].bbox.dist2(p);
                let dr = self.nodes[node.right as usize].bbox.dist2(p);
                // Visit the nearer child first (pushed last).
                if dl < dr {
                    stack.push((node.right, dr));
                    stack.push((node.left, dl));
                } else {
                    stack.push((node.left, dl));
                    stack.push((node.right, dr));
                }
            }
        }
        best
    }
}

fn build_rec(
    nodes: &mut Vec<Node>,
    items: &mut [u32],
    offset: usize,
    len: usize,
    boxes: &[Aabb],
    diags: &[Diag],
    centers: &[[f64; 3]],
) -> u32 {
    let slice = &mut items[offset..offset + len];
    let bbox = slice
        .iter()
        .fold(Aabb::EMPTY, |b, &i| b.union(boxes[i as usize]));
    let diag = if diags.is_empty() {
        Diag::ALL
    } else {
        slice
            .iter()
            .fold(Diag::EMPTY, |d, &i| d.union(diags[i as usize]))
    };
    let me = nodes.len() as u32;
    nodes.push(Node {
        bbox,
        start: offset as u32,
        count: len as u32,
        left: 0,
        right: 0,
        size: len as u32,
        diag,
    });
    if len <= LEAF_SIZE {
        return me;
    }
    let cb = slice.iter().fold(Aabb::EMPTY, |b, &i| {
        let c = centers[i as usize];
        b.with_point(Point3::new(c[0], c[1], c[2]))
    });
    let ext = [0, 1, 2].map(|k| cb.max[k] - cb.min[k]);
    let axis = if ext[0] >= ext[1] && ext[0] >= ext[2] {
        0
    } else if ext[1] >= ext[2] {
        1
    } else {
        2
    };
    let mid = len / 2;
    slice.select_nth_unstable_by(mid, |&a, &b| {
        centers[a as usize][axis].total_cmp(&centers[b as usize][axis])
    });
    let left = build_rec(nodes, items, offset, mid, boxes, diags, centers);
    let right = build_rec(nodes, items, offset + mid, len - mid, boxes, diags, centers);
    let node = &mut nodes[me as usize];
    node.count = 0;
    node.left = left;
    node.right = right;
    me
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::Point3;

    #[test]
    fn self_overlaps_match_brute_force() {
        let mut s = 777u64;
        let mut rnd = || (crate::mesh::xorshift64(&mut s) % 1000) as f64 / 100.0;
        for n in [0usize, 1, 2, 5, 40, 700, 6000] {
            let mut boxes = Vec::new();
            for _ in 0..n {
                let p = Point3::new(rnd(), rnd(), rnd());
                let q = Point3::new(p.x + rnd() / 5.0, p.y + rnd() / 5.0, p.z + rnd() / 5.0);
                boxes.push(Aabb::of_point(p).with_point(q));
            }
            let include = |i: usize| i % 5 != 2;
            let bvh = Bvh::build(boxes.clone(), include);
            let mut got = bvh.par_self_overlaps(|i, j| Some((i, j)));
            got.sort();
            let mut want = Vec::new();
            for i in (0..n).filter(|&i| include(i)) {
                for j in (i + 1..n).filter(|&j| include(j)) {
                    if boxes[i].overlaps(&boxes[j]) {
                        want.push((i as u32, j as u32));
                    }
                }
            }
            assert_eq!(got, want, "{n} boxes");
            if n == 700 {
                assert!(want.len() > 100, "{}", want.len());
            }
        }
    }

    /// The diagonal bound holds the exact sums (rug rationals) for coordinates over a wide
    /// range of magnitudes, where the f64 sums round (also onto an f32 value), and for sums
    /// that overflow f32 and f64.
    #[test]
    fn diagonal_bounds_hold_the_exact_values() {
        use rug::Rational;
        let mut s = 4242u64;
        let mut coord = || {
            let m = (crate::mesh::xorshift64(&mut s) % 2_000_001) as f64 / 1e6 - 1.0;
            let e = (crate::mesh::xorshift64(&mut s) % 80) as i32 - 40;
            m * 2f64.powi(e) + 1.0 / 3.0
        };
        let mut points: Vec<Point3> = (0..3000)
            .map(|_| Point3::new(coord(), coord(), coord()))
            .collect();
        points.push(Point3::new(f64::MAX, f64::MAX, -f64::MAX));
        points.push(Point3::new(3.0e38, 3.0e38, 1e-300));
        // Sums whose f64 rounding lands on an f32 value: only the f64 widening covers them.
        let tiny = 2f64.powi(-60);
        points.push(Point3::new(1.0, tiny, -tiny));
        points.push(Point3::new(-tiny, 1.0, tiny));
        points.push(Point3::new(tiny, -tiny, 1.0));
        for tri in points.chunks(3) {
            let d = Diag::of_points(tri);
            for p in tri {
                let [x, y, z] = [p.x, p.y, p.z].map(|v| Rational::from_f64(v).unwrap());
                let exact = [
                    x.clone() + &y,
                    x.clone() - &y,
                    x.clone() + &z,
                    x.clone() - &z,
                    y.clone() + &z,
                    y - z,
                ];
                for (k, v) in exact.iter().enumerate() {
                    if d.lo[k].is_finite() {
                        assert!(
                            Rational::from_f64(f64::from(d.lo[k])).unwrap() <= *v,
                            "{p:?} {k}"
                        );
                    } else {
                        assert_eq!(d.lo[k], f32::NEG_INFINITY);
                    }
                    if d.hi[k].is_finite() {
                        assert!(
                            Rational::from_f64(f64::from(d.hi[k])).unwrap() >= *v,
                            "{p:?} {k}"
                        );
                    } else {
                        assert_eq!(d.hi[k], f32::INFINITY);
                    }
                }
            }
        }
        let nan = Diag::of_points(&[Point3::new(f64::NAN, 0.0, 0.0)]);
        assert_eq!(nan, Diag::ALL);
    }

    /// With diagonal bounds the traversal reports exactly the pairs whose boxes and diagonal
    /// bounds both overlap, and the diagonals do remove pairs of thin faces along a diagonal.
    #[test]
    fn self_overlaps_with_diagonals_match_brute_force() {
        // Thin slanted faces side by side along the line x = y (a contour at 45°), one
        // "slab" high, plus random ones.
        let mut tris = Vec::new();
        for i in 0..400 {
            let t = i as f64 * 0.01;
            let a = Point3::new(t, t, 0.0);
            let b = Point3::new(t + 0.01, t + 0.01, 0.0);
            let c = Point3::new(t + 0.005 + 0.03, t + 0.005 - 0.03, 0.05);
            tris.push([a, b, c]);
        }
        let mut s = 99u64;
        let mut rnd = || (crate::mesh::xorshift64(&mut s) % 1000) as f64 / 250.0;
        for _ in 0..300 {
            let p = Point3::new(rnd(), rnd(), rnd() / 10.0);
            tris.push([
                p,
                Point3::new(p.x + rnd() / 20.0, p.y, p.z),
                Point3::new(p.x, p.y + rnd() / 20.0, p.z + 0.01),
            ]);
        }
        let boxes: Vec<Aabb> = tris
            .iter()
            .map(|t| Aabb::of_triangle(t[0], t[1], t[2]))
            .collect();
        let diags: Vec<Diag> = tris.iter().map(|t| Diag::of_points(t)).collect();
        let include = |i: usize| i % 9 != 4;
        let bvh = Bvh::build_with_diagonals(boxes.clone(), diags.clone(), include);
        let mut got = bvh.par_self_overlaps(|i, j| Some((i, j)));
        got.sort();
        let (mut want, mut boxes_only) = (Vec::new(), 0);
        for i in (0..tris.len()).filter(|&i| include(i)) {
            for j in (i + 1..tris.len()).filter(|&j| include(j)) {
                if boxes[i].overlaps(&boxes[j]) {
                    boxes_only += 1;
                    if diags[i].overlaps(&diags[j]) {
                        want.push((i as u32, j as u32));
                    }
                }
            }
        }
        assert_eq!(got, want);
        assert!(
            2 * want.len() < boxes_only,
            "{} of {boxes_only}",
            want.len()
        );
    }

    #[test]
    fn overlap_query_matches_brute_force() {
        let mut boxes = Vec::new();
        let mut s = 12345u64;
        let mut rnd = || (crate::mesh::xorshift64(&mut s) % 1000) as f64 / 100.0;
        for _ in 0..300 {
            let p = Point3::new(rnd(), rnd(), rnd());
            let q = Point3::new(p.x + rnd() / 10.0, p.y + rnd() / 10.0, p.z + rnd() / 10.0);
            boxes.push(Aabb::of_point(p).with_point(q));
        }
        let bvh = Bvh::build(boxes.clone(), |i| i % 7 != 3);
        for (i, q) in boxes.iter().enumerate().take(50) {
            let mut got = Vec::new();
            bvh.for_each_overlap(q, |j| got.push(j));
            got.sort();
            let want: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&j| j % 7 != 3 && boxes[j as usize].overlaps(q))
                .collect();
            assert_eq!(got, want, "query {i}");
        }
    }
}
