//! LOCAL MINIMAL STAND-IN (helper `psm`) for the Delone tree of `src/delone_tree`, written
//! because that branch had not landed when the PSM pipeline needed a 2D Delone triangulation.
//! It is a plain Bowyer–Watson incremental triangulation with a ghost vertex, exact through
//! [`crate::predicates`] (a point exactly on a circumcircle does not conflict, SPEC.md §3), and
//! it offers only what the pipeline uses. Swap for [`crate::delone_tree::DeloneTree`] once that
//! is implemented.

use crate::predicates::{Point2, Sign, incircle, orient2d};
use std::collections::HashMap;

/// The ghost vertex closing the hull.
const GHOST: u32 = u32::MAX;

#[derive(Clone, Copy, Debug)]
struct Tri {
    v: [u32; 3],
    alive: bool,
}

/// A 2D Delone triangulation (minimal local version).
#[derive(Clone, Debug, Default)]
pub struct LocalDelone {
    points: Vec<Point2>,
    tris: Vec<Tri>,
    /// Directed edge `(a, b)` → the triangle having it counter-clockwise.
    edges: HashMap<(u32, u32), u32>,
    dup: HashMap<(u64, u64), u32>,
    /// Points waiting for a first non-degenerate triangle.
    pending: Vec<u32>,
    last: u32,
}

fn key(p: Point2) -> (u64, u64) {
    // +0.0 and -0.0 are one point.
    let fx = if p.x == 0.0 { 0.0f64 } else { p.x };
    let fy = if p.y == 0.0 { 0.0f64 } else { p.y };
    (fx.to_bits(), fy.to_bits())
}

impl LocalDelone {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn points(&self) -> &[Point2] {
        &self.points
    }

    pub fn num_vertices(&self) -> usize {
        self.points.len()
    }

    /// Inserts `p` and returns its id (the existing one for a duplicate).
    pub fn insert(&mut self, p: Point2) -> u32 {
        if let Some(&id) = self.dup.get(&key(p)) {
            return id;
        }
        let id = self.points.len() as u32;
        self.points.push(p);
        self.dup.insert(key(p), id);
        if self.tris.is_empty() {
            self.pending.push(id);
            self.try_start();
            return id;
        }
        self.insert_existing(id);
        id
    }

    fn try_start(&mut self) {
        let n = self.pending.len();
        if n < 3 {
            return;
        }
        let a = self.pending[0];
        let b = self.pending[1];
        let mut third = None;
        for (i, &c) in self.pending.iter().enumerate().skip(2) {
            if orient2d(self.pt(a), self.pt(b), self.pt(c)) != Sign::Zero {
                third = Some(i);
                break;
            }
        }
        let Some(i) = third else { return };
        let c = self.pending[i];
        let (a, b) = if orient2d(self.pt(a), self.pt(b), self.pt(c)) == Sign::Positive {
            (a, b)
        } else {
            (b, a)
        };
        self.add_tri([a, b, c]);
        self.add_tri([b, a, GHOST]);
        self.add_tri([c, b, GHOST]);
        self.add_tri([a, c, GHOST]);
        let rest: Vec<u32> = self
            .pending
            .iter()
            .copied()
            .filter(|&v| v != a && v != b && v != c)
            .collect();
        self.pending.clear();
        for v in rest {
            self.insert_existing(v);
        }
    }

    fn pt(&self, v: u32) -> Point2 {
        self.points[v as usize]
    }

    fn add_tri(&mut self, v: [u32; 3]) -> u32 {
        let t = self.tris.len() as u32;
        self.tris.push(Tri { v, alive: true });
        for i in 0..3 {
            self.edges.insert((v[i], v[(i + 1) % 3]), t);
        }
        if !v.contains(&GHOST) {
            self.last = t;
        }
        t
    }

    fn kill(&mut self, t: u32) {
        let v = self.tris[t as usize].v;
        self.tris[t as usize].alive = false;
        for i in 0..3 {
            let e = (v[i], v[(i + 1) % 3]);
            if self.edges.get(&e) == Some(&t) {
                self.edges.remove(&e);
            }
        }
    }

    fn conflict(&self, t: u32, p: Point2) -> bool {
        let v = self.tris[t as usize].v;
        if let Some(g) = v.iter().position(|&x| x == GHOST) {
            let a = self.pt(v[(g + 1) % 3]);
            let b = self.pt(v[(g + 2) % 3]);
            // Ghost (a, b, ∞): the finite side of the hull edge is to the right of a → b.
            match orient2d(a, b, p) {
                Sign::Positive => true,
                Sign::Negative => false,
                Sign::Zero => crate::predicates::on_segment(a, b, p) && p != a && p != b,
            }
        } else {
            incircle(self.pt(v[0]), self.pt(v[1]), self.pt(v[2]), p) == Sign::Positive
        }
    }

    fn locate_conflict(&self, p: Point2) -> u32 {
        let mut t = self.last;
        let mut steps = 0usize;
        loop {
            steps += 1;
            let v = self.tris[t as usize].v;
            if v.contains(&GHOST) {
                return t;
            }
            let mut moved = false;
            let start = steps % 3;
            for k in 0..3 {
                let i = (start + k) % 3;
                let a = v[i];
                let b = v[(i + 1) % 3];
                if orient2d(self.pt(a), self.pt(b), p) == Sign::Negative {
                    if let Some(&n) = self.edges.get(&(b, a)) {
                        t = n;
                        moved = true;
                        break;
                    }
                }
            }
            if !moved || steps > 4 * self.tris.len() + 16 {
                return t;
            }
        }
    }

    fn insert_existing(&mut self, id: u32) {
        let p = self.pt(id);
        let mut start = self.locate_conflict(p);
        if !self.conflict(start, p) {
            // The walk ended in a triangle p lies on the boundary of, or on a ghost whose
            // edge line p is collinear with: search the neighbourhood.
            let mut found = None;
            for (i, t) in self.tris.iter().enumerate() {
                if t.alive && self.conflict(i as u32, p) {
                    found = Some(i as u32);
                    break;
                }
            }
            match found {
                Some(t) => start = t,
                None => return,
            }
        }
        let mut cavity = vec![start];
        let mut in_cavity = std::collections::HashSet::new();
        in_cavity.insert(start);
        let mut k = 0;
        while k < cavity.len() {
            let t = cavity[k];
            k += 1;
            let v = self.tris[t as usize].v;
            for i in 0..3 {
                let e = (v[(i + 1) % 3], v[i]);
                if let Some(&n) = self.edges.get(&e) {
                    if !in_cavity.contains(&n) && self.conflict(n, p) {
                        in_cavity.insert(n);
                        cavity.push(n);
                    }
                }
            }
        }
        let mut boundary = Vec::new();
        for &t in &cavity {
            let v = self.tris[t as usize].v;
            for i in 0..3 {
                let a = v[i];
                let b = v[(i + 1) % 3];
                match self.edges.get(&(b, a)) {
                    Some(n) if in_cavity.contains(n) => {}
                    _ => boundary.push((a, b)),
                }
            }
        }
        for &t in &cavity {
            self.kill(t);
        }
        for (a, b) in boundary {
            if a == GHOST {
                self.add_tri([id, GHOST, b]);
            } else if b == GHOST {
                self.add_tri([a, id, GHOST]);
            } else {
                self.add_tri([a, b, id]);
            }
        }
    }

    /// The current finite triangles, counter-clockwise.
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        self.tris
            .iter()
            .filter(|t| t.alive && !t.v.contains(&GHOST))
            .map(|t| t.v)
            .collect()
    }

    /// Whether `(a, b)` is an edge of the triangulation (either direction).
    pub fn has_edge(&self, a: u32, b: u32) -> bool {
        self.edges.contains_key(&(a, b)) || self.edges.contains_key(&(b, a))
    }

    /// The third vertex of the finite triangle to the left of `a → b`, if any.
    pub fn left_apex(&self, a: u32, b: u32) -> Option<u32> {
        let t = *self.edges.get(&(a, b))?;
        let v = self.tris[t as usize].v;
        let c = v.iter().copied().find(|&x| x != a && x != b)?;
        (c != GHOST).then_some(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_delaunay_and_complete() {
        let mut dt = LocalDelone::new();
        for i in 0..7 {
            for j in 0..5 {
                dt.insert(Point2::new(i as f64 * 0.5, j as f64));
            }
        }
        let tris = dt.triangles();
        let pts = dt.points();
        for t in &tris {
            assert_eq!(
                orient2d(pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]),
                Sign::Positive
            );
            for (k, &q) in pts.iter().enumerate() {
                if !t.contains(&(k as u32)) {
                    assert_ne!(
                        incircle(pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize], q),
                        Sign::Positive
                    );
                }
            }
        }
        // Euler: 2n - 2 - h triangles; the hull has 2·(7 + 5) - 4 = 20 vertices.
        assert_eq!(tris.len(), 2 * 35 - 2 - 20);
    }
}
