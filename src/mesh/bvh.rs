//! A bounding-volume hierarchy (BVH) of axis-aligned boxes over a set of triangles.
//!
//! Built top-down by median splits of the box centres along the longest axis (the split is a
//! heuristic and uses f64 centres; correctness never depends on it). Node boxes are unions of
//! the exact triangle boxes, so an overlap query never misses a pair whose closed boxes touch.
//! Used for candidate pairs of the self-intersection test and for nearest-triangle queries of
//! the Hausdorff distance.

use super::Aabb;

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
}

/// A BVH over items with boxes (item `i` is the caller's index `ids[i]`).
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    items: Vec<u32>,
    boxes: Vec<Aabb>,
}

impl Bvh {
    /// Builds the hierarchy over `boxes` (indexed by the caller's ids `0..boxes.len()`), keeping
    /// only the ids with `include[i]`.
    pub fn build(boxes: Vec<Aabb>, include: impl Fn(usize) -> bool) -> Bvh {
        let mut items: Vec<u32> = (0..boxes.len() as u32)
            .filter(|&i| include(i as usize))
            .collect();
        let centers: Vec<[f64; 3]> = boxes.iter().map(|b| b.center()).collect();
        let mut nodes = Vec::with_capacity(2 * items.len() / LEAF_SIZE + 1);
        if !items.is_empty() {
            let n = items.len();
            build_rec(&mut nodes, &mut items, 0, n, &boxes, &centers);
        }
        Bvh {
            nodes,
            items,
            boxes,
        }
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
        if a != b
            && !self.nodes[a as usize]
                .bbox
                .overlaps(&self.nodes[b as usize].bbox)
        {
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
        if a != b && !na.bbox.overlaps(&nb.bbox) {
            return;
        }
        let items = |n: &Node| &self.items[n.start as usize..(n.start + n.count) as usize];
        match (self.children(a), self.children(b)) {
            (None, None) if a == b => {
                let it = items(na);
                for (k, &i) in it.iter().enumerate() {
                    for &j in &it[k + 1..] {
                        if self.boxes[i as usize].overlaps(&self.boxes[j as usize]) {
                            f(i, j);
                        }
                    }
                }
            }
            (None, None) => {
                for &i in items(na) {
                    let bi = &self.boxes[i as usize];
                    if !bi.overlaps(&nb.bbox) {
                        continue;
                    }
                    for &j in items(nb) {
                        if bi.overlaps(&self.boxes[j as usize]) {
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
    centers: &[[f64; 3]],
) -> u32 {
    let slice = &mut items[offset..offset + len];
    let bbox = slice
        .iter()
        .fold(Aabb::EMPTY, |b, &i| b.union(boxes[i as usize]));
    let me = nodes.len() as u32;
    nodes.push(Node {
        bbox,
        start: offset as u32,
        count: len as u32,
        left: 0,
        right: 0,
        size: len as u32,
    });
    if len <= LEAF_SIZE {
        return me;
    }
    let cb = slice.iter().fold(Aabb::EMPTY, |b, &i| {
        let c = centers[i as usize];
        b.with_point(crate::predicates::Point3::new(c[0], c[1], c[2]))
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
    let left = build_rec(nodes, items, offset, mid, boxes, centers);
    let right = build_rec(nodes, items, offset + mid, len - mid, boxes, centers);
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
