//! Location in the history DAG (thesis Algorithm 1) and insertion (Algorithm 3).

use super::{ALIVE, DeloneTree, NONE};
use crate::predicates::Point2;

impl DeloneTree {
    /// Algorithm 3: collects every alive simplex in conflict with `p` by the DAG traversal of
    /// Algorithm 1 from the root's sons, then replaces them (Algorithm 2). A point in conflict
    /// with nothing coincides with an existing vertex, found by a walk.
    pub(super) fn insert_dag(&mut self, p: Point2) -> u32 {
        let q = self.points.len() as u32;
        let Some(mut dag) = self.dag.take() else {
            return q;
        };
        if dag.query == u32::MAX {
            dag.visit.iter_mut().for_each(|v| *v = 0);
            dag.query = 0;
        }
        dag.query += 1;
        let stamp = dag.query;
        let mut cavity = std::mem::take(&mut self.cavity);
        cavity.clear();
        let mut stack = std::mem::take(&mut dag.stack);
        stack.clear();
        stack.extend_from_slice(&dag.root_sons);
        while let Some(t) = stack.pop() {
            let tu = t as usize;
            if dag.visit[tu] == stamp {
                continue;
            }
            dag.visit[tu] = stamp;
            if !self.conflicts(t, p) {
                continue;
            }
            // Stepsons (their circumcircles may contain p although t's sons' do not).
            let mut s = dag.first_stepson[tu];
            while s != NONE {
                stack.push(s);
                s = dag.next_stepsibling[s as usize];
            }
            if self.mark[tu] != ALIVE {
                for &s in &dag.sons[tu] {
                    if s != NONE {
                        stack.push(s);
                    }
                }
            } else {
                // Killed by q.
                self.mark[tu] = q;
                cavity.push(t);
            }
        }
        dag.stack = stack;
        self.dag = Some(dag);
        if cavity.is_empty() {
            self.cavity = cavity;
            // Nothing conflicts: p is an existing vertex.
            return match self.walk(self.walk_start(), p) {
                super::core::Walk::OnVertex(v) => v,
                // Unreachable on a valid triangulation; insert by the walk's seed so that the
                // structure stays a triangulation in any case.
                super::core::Walk::Inside(t) | super::core::Walk::Outside(t) => {
                    debug_assert!(false, "DAG location found no conflict for a new point");
                    self.insert_from_seed(p, t)
                }
            };
        }
        self.cavity = cavity;
        let q2 = self.push_vertex_pub(p);
        debug_assert_eq!(q, q2);
        self.retriangulate(q);
        q
    }
}
