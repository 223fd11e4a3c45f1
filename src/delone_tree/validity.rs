//! `is_valid()`: exact structural and empty-circle check (SPEC.md §3).

use super::{ALIVE, DeloneTree, INF, NONE, ValidityError, next3, prev3};
use crate::predicates::{Sign, incircle, lex_cmp2, orient2d};

fn err<T>(msg: String) -> Result<T, ValidityError> {
    Err(ValidityError(msg))
}

impl DeloneTree {
    pub(super) fn check_valid(&self) -> Result<(), ValidityError> {
        let n = self.points.len();
        if self.vtri.len() != n {
            return err(format!("{} vertex links for {} points", self.vtri.len(), n));
        }
        if self.is_collinear() {
            return self.check_chain();
        }
        if !self.chain.is_empty() {
            return err("collinear chain left after triangulating".into());
        }
        let ns = self.tv.len();
        let mut finite = 0usize;
        let mut infinite = 0usize;
        let mut edge_sides = 0usize;
        for t in 0..ns {
            if self.mark[t] != ALIVE {
                continue;
            }
            let v = self.tv[t];
            let infs = v.iter().filter(|&&x| x == INF).count();
            if infs > 1 {
                return err(format!("simplex {t} has {infs} infinite vertices"));
            }
            for &x in &v {
                if x != INF && x as usize >= n {
                    return err(format!("simplex {t} names vertex {x} of {n}"));
                }
            }
            if v[0] == v[1] || v[1] == v[2] || v[0] == v[2] {
                return err(format!("simplex {t} repeats a vertex: {v:?}"));
            }
            if infs == 0 {
                finite += 1;
                let (a, b, c) = (self.pt(v[0]), self.pt(v[1]), self.pt(v[2]));
                if orient2d(a, b, c) != Sign::Positive {
                    return err(format!("triangle {t} {v:?} is not counter-clockwise"));
                }
            } else {
                infinite += 1;
            }
            for i in 0..3 {
                let u = self.tn[t][i];
                if u == NONE || u as usize >= ns || self.mark[u as usize] != ALIVE {
                    return err(format!("simplex {t}: neighbour {i} ({u}) is not alive"));
                }
                let (a, b) = (v[next3(i)], v[prev3(i)]);
                if a != INF && b != INF {
                    edge_sides += 1;
                }
                let w = self.tv[u as usize];
                let Some(j) = (0..3).find(|&j| self.tn[u as usize][j] == t as u32) else {
                    return err(format!("adjacency not symmetric: {t} → {u}"));
                };
                if w[next3(j)] != b || w[prev3(j)] != a {
                    return err(format!(
                        "simplices {t} {v:?} and {u} {w:?} do not share their edge ({a}, {b})"
                    ));
                }
                // Exact local empty-circle test across every interior edge, once per edge.
                let d = w[j];
                if infs == 0 && d != INF && (t as u32) < u {
                    let s = incircle(self.pt(v[0]), self.pt(v[1]), self.pt(v[2]), self.pt(d));
                    if s == Sign::Positive {
                        return err(format!(
                            "edge ({a}, {b}) is not locally Delone: vertex {d} inside the circumcircle of {v:?}"
                        ));
                    }
                }
            }
        }
        if finite != self.num_finite {
            return err(format!(
                "{finite} finite triangles, counter says {}",
                self.num_finite
            ));
        }
        // Every vertex present, with a correct incident simplex.
        for (v, &t) in self.vtri.iter().enumerate() {
            if t == NONE || t as usize >= ns || self.mark[t as usize] != ALIVE {
                return err(format!("vertex {v} has no alive incident simplex"));
            }
            if !self.tv[t as usize].contains(&(v as u32)) {
                return err(format!(
                    "vertex {v}'s incident simplex {t} does not contain it"
                ));
            }
        }
        // Euler's relation for a triangulated disc: V − E + F = 1.
        if !edge_sides.is_multiple_of(2) {
            return err("odd number of edge sides".into());
        }
        let e = edge_sides / 2;
        if n as i64 - e as i64 + finite as i64 != 1 {
            return err(format!("Euler: V − E + F = {n} − {e} + {finite} ≠ 1"));
        }
        // Convex hull: one cycle through all infinite simplices, turning left or straight,
        // and winding once (every fan triangle from the first hull vertex non-negative).
        let hull = self.hull_cycle();
        if hull.len() != infinite {
            return err(format!(
                "hull cycle has {} vertices, {} infinite simplices",
                hull.len(),
                infinite
            ));
        }
        let h = hull.len();
        if h < 3 {
            return err(format!("hull with {h} vertices"));
        }
        let mut seen = vec![false; n];
        for k in 0..h {
            let (a, b, c) = (hull[k], hull[(k + 1) % h], hull[(k + 2) % h]);
            if std::mem::replace(&mut seen[a as usize], true) {
                return err(format!("hull vertex {a} repeated"));
            }
            if orient2d(self.pt(a), self.pt(b), self.pt(c)) == Sign::Negative {
                return err(format!("hull turns right at {b}"));
            }
            if k + 2 < h {
                let o = orient2d(self.pt(hull[0]), self.pt(hull[k + 1]), self.pt(hull[k + 2]));
                if o == Sign::Negative {
                    return err("hull winds more than once".into());
                }
            }
        }
        if let Some(d) = &self.dag {
            self.check_dag(d)?;
        }
        // V − E + F = 1 with F = finite triangles, all ccw, symmetric adjacency and a convex
        // boundary: a triangulation of the hull; locally Delone everywhere, hence Delone.
        Ok(())
    }

    /// The history DAG: one node per simplex ever created, killed-by marks matching the
    /// store, alive nodes without sons, every non-root node a son of its (dead) father and on
    /// the stepson list of its stepfather.
    fn check_dag(&self, d: &super::Dag) -> Result<(), ValidityError> {
        let ns = self.tv.len();
        if d.nodes.len() != ns || d.father.len() != ns || d.stepfather.len() != ns {
            return err(format!(
                "DAG has {} nodes for {ns} simplices",
                d.nodes.len()
            ));
        }
        let mut on_list = vec![false; ns];
        let mut root = vec![false; ns];
        for &r in &d.root_sons {
            if let Some(x) = root.get_mut(r as usize) {
                *x = true;
            }
        }
        for (t, node) in d.nodes.iter().enumerate() {
            if (node.killer == ALIVE) != (self.mark[t] == ALIVE) {
                return err(format!("node {t}: killed-by mark differs from the store"));
            }
            if node.killer == ALIVE && node.sons.iter().any(|&s| s != NONE) {
                return err(format!("alive node {t} has sons"));
            }
            let mut s = node.first_stepson;
            let mut steps = 0usize;
            while s != NONE {
                if s as usize >= ns || d.stepfather[s as usize] != t as u32 || steps > ns {
                    return err(format!("stepson list of {t} is broken at {s}"));
                }
                on_list[s as usize] = true;
                s = d.nodes[s as usize].next_stepsibling;
                steps += 1;
            }
        }
        for t in 0..ns {
            let f = d.father[t];
            if f == NONE {
                if !root[t] {
                    return err(format!("node {t} has no father and is not a root son"));
                }
                continue;
            }
            if f as usize >= ns || d.nodes[f as usize].killer == ALIVE {
                return err(format!("node {t}: father {f} is not dead"));
            }
            if !d.nodes[f as usize].sons.contains(&(t as u32)) {
                return err(format!("node {t} is not a son of its father {f}"));
            }
            if !on_list[t] {
                return err(format!(
                    "node {t} missing from its stepfather's stepson list"
                ));
            }
        }
        Ok(())
    }

    fn check_chain(&self) -> Result<(), ValidityError> {
        let n = self.points.len();
        if self.chain.len() != n {
            return err(format!(
                "chain holds {} of {} vertices",
                self.chain.len(),
                n
            ));
        }
        if self.num_finite != 0 || !self.tv.is_empty() {
            return err("triangles in the collinear stage".into());
        }
        let mut seen = vec![false; n];
        for &v in &self.chain {
            if v as usize >= n || std::mem::replace(&mut seen[v as usize], true) {
                return err(format!("chain vertex {v} repeated or unknown"));
            }
        }
        for w in self.chain.windows(2) {
            if !lex_cmp2(self.pt(w[0]), self.pt(w[1])).is_lt() {
                return err(format!("chain not strictly sorted at {} {}", w[0], w[1]));
            }
        }
        if n >= 3 {
            let (a, b) = (self.pt(self.chain[0]), self.pt(self.chain[n - 1]));
            for &v in &self.chain {
                if orient2d(a, b, self.pt(v)) != Sign::Zero {
                    return err(format!("chain vertex {v} is off the line"));
                }
            }
        }
        Ok(())
    }
}
