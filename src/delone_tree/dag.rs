//! Location in the history DAG (thesis Algorithm 1) and insertion (Algorithm 3).

use super::core::{Walk, node_conflicts};
use super::{ALIVE, DeloneTree, NONE};
use crate::predicates::Point2;

impl DeloneTree {
    /// Algorithm 3: collects every alive simplex in conflict with `p` by the DAG traversal of
    /// Algorithm 1 from the root's sons, then replaces them (Algorithm 2). A point in conflict
    /// with nothing coincides with an existing vertex, found by a walk.
    pub(super) fn insert_dag(&mut self, p: Point2) -> u32 {
        if !self.full_localize {
            // Algorithm 1 stopped at the first alive simplex in conflict; the rest of the
            // conflict region is collected through the adjacency of the current triangulation
            // (it is connected), which yields the same set T_o with far fewer DAG visits.
            return match self.localize_first(p) {
                Some(t) => self.insert_from_seed(p, t),
                None => self.duplicate_of(p),
            };
        }
        let q = self.points.len() as u32;
        let Some(mut dag) = self.dag.take() else {
            return q;
        };
        if dag.query == u32::MAX {
            dag.nodes.iter_mut().for_each(|n| n.visit = 0);
            dag.query = 0;
        }
        dag.query += 1;
        let stamp = dag.query;
        let mut cavity = std::mem::take(&mut self.cavity);
        cavity.clear();
        let mut stack = std::mem::take(&mut dag.stack);
        stack.clear();
        stack.extend_from_slice(&dag.root_sons);
        let nodes = &mut dag.nodes;
        while let Some(t) = stack.pop() {
            let node = &mut nodes[t as usize];
            // Algorithm 1, line 1: visited once per query, and only if in conflict.
            if node.visit == stamp {
                continue;
            }
            node.visit = stamp;
            if !node_conflicts(node, p) {
                continue;
            }
            // Lines 3–6: the stepsons.
            let mut s = node.first_stepson;
            if node.killer != ALIVE {
                // Lines 7–11: a dead simplex passes the query to its sons.
                for &s in &node.sons {
                    if s != NONE {
                        stack.push(s);
                    }
                }
            } else {
                // Lines 13–14: killed by q.
                node.killer = q;
                cavity.push(t);
            }
            while s != NONE {
                stack.push(s);
                s = nodes[s as usize].next_stepsibling;
            }
        }
        dag.stack = stack;
        self.dag = Some(dag);
        if cavity.is_empty() {
            self.cavity = cavity;
            return self.duplicate_of(p);
        }
        for &t in &cavity {
            self.mark[t as usize] = q;
        }
        self.cavity = cavity;
        let q2 = self.push_vertex_pub(p);
        debug_assert_eq!(q, q2);
        self.retriangulate(q);
        q
    }

    /// A point in conflict with nothing coincides with an existing vertex, found by a walk.
    fn duplicate_of(&mut self, p: Point2) -> u32 {
        match self.walk(self.walk_start_near(p), p) {
            Walk::OnVertex(v) => v,
            // Unreachable on a valid triangulation; insert by the walk's seed so that the
            // structure stays a triangulation in any case.
            Walk::Inside(t) | Walk::Outside(t) => {
                debug_assert!(false, "DAG location found no conflict for a new point");
                self.insert_from_seed(p, t)
            }
        }
    }

    /// Depth-first traversal of Algorithm 1 that returns the first alive simplex in conflict
    /// with `p` (None: `p` conflicts with nothing, i.e. it is an existing vertex).
    fn localize_first(&mut self, p: Point2) -> Option<u32> {
        // Stack entries with the CHAIN bit continue along the stepson list of their node's
        // stepfather when popped: the list is walked lazily, so that an early exit does not
        // pay for the rest of it (each link is a cache miss).
        const CHAIN: u32 = 1 << 31;
        let dag = self.dag.as_mut()?;
        if dag.query == u32::MAX {
            dag.nodes.iter_mut().for_each(|n| n.visit = 0);
            dag.query = 0;
        }
        dag.query += 1;
        let stamp = dag.query;
        let stack = &mut dag.stack;
        stack.clear();
        stack.extend_from_slice(&dag.root_sons);
        let nodes = &mut dag.nodes;
        while let Some(e) = stack.pop() {
            let t = e & !CHAIN;
            let node = &mut nodes[t as usize];
            if e & CHAIN != 0 && node.next_stepsibling != NONE {
                let s = node.next_stepsibling;
                stack.push(s | CHAIN);
                prefetch(nodes, s);
            }
            let node = &mut nodes[t as usize];
            if node.visit == stamp {
                continue;
            }
            node.visit = stamp;
            if !node_conflicts(node, p) {
                continue;
            }
            if node.killer == ALIVE {
                return Some(t);
            }
            let sons = node.sons;
            let s = node.first_stepson;
            if s != NONE {
                stack.push(s | CHAIN);
                prefetch(nodes, s);
            }
            // Sons last: explored first (they replaced t, the likeliest way down).
            for s in sons {
                if s != NONE {
                    stack.push(s);
                    prefetch(nodes, s);
                }
            }
        }
        None
    }
}

/// Hints the cache to load a node that the traversal will test soon (the DAG is visited in
/// an order unrelated to memory: each visit is otherwise a cache miss).
#[inline(always)]
fn prefetch(nodes: &[super::DagNode], i: u32) {
    #[cfg(target_arch = "x86_64")]
    if let Some(n) = nodes.get(i as usize) {
        let ptr: *const i8 = (n as *const super::DagNode).cast();
        // SAFETY: `_mm_prefetch` is only a hint: it never faults and reads nothing; SSE is
        // part of the x86_64 baseline.
        unsafe {
            std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(ptr);
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (nodes, i);
}
