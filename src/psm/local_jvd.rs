//! LOCAL MINIMAL STAND-IN (helper `psm`) for the Joint Voronoi Diagram of `psm::jvd`, written
//! because that branch had not landed. It builds the same object — the 3D Delone
//! tetrahedralization of a slab's two levels, with the levels' own 2D Delone triangulations as
//! its bottom and top (thesis §5.4) — without intersecting Voronoi edges:
//!
//! * T1 (T2): for each Delone triangle of level 1 (2), the apex is the vertex of the other level
//!   nearest to the projected circumcenter, found by a greedy walk on the other level's Delone
//!   graph (a Delone graph always has a strictly nearer neighbour unless the vertex is the
//!   nearest); "q nearer than p" is `insphere(a, b, c, p, q)` on the lifted points (SPEC.md §4.4).
//! * T12: around each level-1 Delone edge `ab`, the tetrahedra form a chain from the T1 on its
//!   left to the T1 on its right; each step is one gift-wrapping step across the face
//!   `(a, b, w)` whose candidates are only the level-2 Delone neighbours of `w` and the
//!   level-1 vertex opposite `ab` on the right (no other point can close the face).
//!
//! Ties (more than four co-spherical points, §6.3) are broken by the lower vertex id and
//! counted; the result is validated (every face in at most two tetrahedra, each chain ending on
//! the apex found by the walk) and a failed validation is an error, never a silent output.

use super::level::RefinedLevel;
use crate::predicates::{Point3, Sign, insphere_oriented, orient3d};
use std::collections::HashMap;

/// The kind of a JVD node / tetrahedron (§5.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TetKind {
    /// Base on the lower level, apex on the upper.
    T1,
    /// Base on the upper level, apex on the lower.
    T2,
    /// One Delone edge on each level.
    T12,
}

/// A tetrahedron of a slab. Vertex ids are slab-local: `0..n1` the lower level's vertices,
/// `n1..n1+n2` the upper level's (shifted by `n1`). Positively oriented unless flat.
#[derive(Clone, Copy, Debug)]
pub struct Tet {
    pub v: [u32; 4],
    pub kind: TetKind,
    /// T1/T2: the base triangle's index in its level; T12: unused (u32::MAX).
    pub base: u32,
    /// T12: the lower edge (level-1 ids) and the upper edge (level-2 ids).
    pub e1: [u32; 2],
    pub e2: [u32; 2],
}

/// Counters of one slab's JVD.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct JvdCounts {
    pub t1: usize,
    pub t2: usize,
    pub t12: usize,
    /// Nearest-vertex ties (a Voronoi vertex on a Voronoi edge or vertex of the other level).
    pub vertex_ties: usize,
    /// Gift-wrapping ties (five or more co-spherical points around a T12 chain).
    pub chain_ties: usize,
    /// Tetrahedra of zero volume.
    pub flat: usize,
}

/// Why the local JVD failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JvdError {
    #[error("slab z = {z0}..{z1}: inconsistent tetrahedralization ({what})")]
    Inconsistent { z0: f64, z1: f64, what: String },
}

struct Side<'a> {
    lv: &'a RefinedLevel,
    lifted: Vec<Point3>,
    adj: Vec<Vec<u32>>,
}

fn side(lv: &RefinedLevel) -> Side<'_> {
    Side {
        lv,
        lifted: lv.points.iter().map(|p| p.lift(lv.z)).collect(),
        adj: lv.adjacency(),
    }
}

/// Nearest vertex of `other` to the circumcenter of `base` (lifted), by a greedy walk from
/// `start`. Returns the vertex and whether a tie was met.
fn nearest(base: [Point3; 3], other: &Side, start: u32) -> (u32, bool) {
    let mut cur = start;
    let mut tie = false;
    'walk: loop {
        let pc = other.lifted[cur as usize];
        for &q in &other.adj[cur as usize] {
            let s = insphere_oriented(base[0], base[1], base[2], pc, other.lifted[q as usize]);
            if s == Sign::Positive || (s == Sign::Zero && q < cur) {
                if s == Sign::Zero {
                    tie = true;
                }
                cur = q;
                continue 'walk;
            }
            if s == Sign::Zero {
                tie = true;
            }
        }
        return (cur, tie);
    }
}

fn apexes(base: &Side, other: &Side) -> (Vec<u32>, usize) {
    let tris = &base.lv.triangles;
    let mut apex = vec![u32::MAX; tris.len()];
    let mut ties = 0;
    // Visit triangles by a flood over adjacency so that each walk starts near its answer.
    let mut order = Vec::with_capacity(tris.len());
    let mut seen = vec![false; tris.len()];
    let mut hint = vec![0u32; tris.len()];
    for s in 0..tris.len() {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        order.push(s);
        let mut k = order.len() - 1;
        while k < order.len() {
            let t = order[k];
            k += 1;
            let tri = tris[t];
            for i in 0..3 {
                if let Some(&n) = base.lv.edge_tri.get(&(tri[(i + 1) % 3], tri[i])) {
                    if !seen[n as usize] {
                        seen[n as usize] = true;
                        hint[n as usize] = t as u32;
                        order.push(n as usize);
                    }
                }
            }
        }
    }
    for &t in &order {
        let tri = tris[t];
        let start = if apex[hint[t] as usize] != u32::MAX {
            apex[hint[t] as usize]
        } else {
            0
        };
        let b = tri.map(|v| base.lifted[v as usize]);
        let (a, tie) = nearest(b, other, start);
        if tie {
            ties += 1;
        }
        apex[t] = a;
    }
    (apex, ties)
}

/// Builds the tetrahedra of the slab between `lo` (level 1) and `hi` (level 2).
pub fn build(lo: &RefinedLevel, hi: &RefinedLevel) -> Result<(Vec<Tet>, JvdCounts), JvdError> {
    let s1 = side(lo);
    let s2 = side(hi);
    let n1 = lo.points.len() as u32;
    let mut counts = JvdCounts::default();
    let (apex1, ties1) = apexes(&s1, &s2);
    let (apex2, ties2) = apexes(&s2, &s1);
    counts.vertex_ties = ties1 + ties2;
    let p = |v: u32| -> Point3 {
        if v < n1 {
            s1.lifted[v as usize]
        } else {
            s2.lifted[(v - n1) as usize]
        }
    };
    let mut tets = Vec::new();
    for (t, tri) in lo.triangles.iter().enumerate() {
        tets.push(Tet {
            v: [tri[0], tri[1], tri[2], apex1[t] + n1],
            kind: TetKind::T1,
            base: t as u32,
            e1: [0; 2],
            e2: [0; 2],
        });
    }
    for (t, tri) in hi.triangles.iter().enumerate() {
        tets.push(Tet {
            v: [tri[0] + n1, tri[1] + n1, tri[2] + n1, apex2[t]],
            kind: TetKind::T2,
            base: t as u32,
            e1: [0; 2],
            e2: [0; 2],
        });
    }
    counts.t1 = lo.triangles.len();
    counts.t2 = hi.triangles.len();
    let bad = |what: String| JvdError::Inconsistent {
        z0: lo.z,
        z1: hi.z,
        what,
    };
    // T12 chains around the level-1 edges.
    for (&(a, b), &tl) in &lo.edge_tri {
        let right = lo.edge_tri.get(&(b, a)).copied();
        if let Some(tr) = right {
            if a > b {
                continue; // each interior edge once
            }
            let _ = tr;
        }
        let tri_l = lo.triangles[tl as usize];
        let c = tri_l.into_iter().find(|&x| x != a && x != b).unwrap_or(a);
        let d = right.map(|tr| {
            lo.triangles[tr as usize]
                .into_iter()
                .find(|&x| x != a && x != b)
                .unwrap_or(a)
        });
        let (pa, pb) = (p(a), p(b));
        let mut prev = c; // slab-local id
        let mut cur = apex1[tl as usize]; // level-2 id
        let end = right.map(|tr| apex1[tr as usize]);
        let mut steps = 0usize;
        loop {
            steps += 1;
            if steps > hi.points.len() + 4 {
                return Err(bad(format!("chain around edge ({a}, {b}) does not close")));
            }
            let pc = p(cur + n1);
            let side_prev = orient3d(pa, pb, pc, p(prev));
            let mut best: Option<u32> = None; // slab-local
            let mut cands: Vec<u32> = s2.adj[cur as usize].iter().map(|&w| w + n1).collect();
            if let Some(d) = d {
                cands.push(d);
            }
            for y in cands {
                let sy = orient3d(pa, pb, pc, p(y));
                if sy == Sign::Zero || sy == side_prev {
                    continue;
                }
                best = match best {
                    None => Some(y),
                    Some(bv) => {
                        let s = insphere_oriented(pa, pb, pc, p(bv), p(y));
                        if s == Sign::Zero {
                            counts.chain_ties += 1;
                        }
                        if s == Sign::Positive || (s == Sign::Zero && y < bv) {
                            Some(y)
                        } else {
                            Some(bv)
                        }
                    }
                };
            }
            match best {
                None => {
                    if end.is_some() {
                        return Err(bad(format!(
                            "chain around interior edge ({a}, {b}) reached the hull"
                        )));
                    }
                    break;
                }
                Some(y) if Some(y) == d => {
                    if end != Some(cur) {
                        return Err(bad(format!(
                            "chain around edge ({a}, {b}) ends on {cur}, apex is {:?}",
                            end
                        )));
                    }
                    break;
                }
                Some(y) => {
                    tets.push(Tet {
                        v: [a, b, cur + n1, y],
                        kind: TetKind::T12,
                        base: u32::MAX,
                        e1: [a.min(b), a.max(b)],
                        e2: [cur.min(y - n1), cur.max(y - n1)],
                    });
                    counts.t12 += 1;
                    prev = cur + n1;
                    cur = y - n1;
                }
            }
        }
    }
    // Orientation and validation.
    let mut faces: HashMap<[u32; 3], u32> = HashMap::with_capacity(tets.len() * 4);
    for t in &mut tets {
        match orient3d(p(t.v[0]), p(t.v[1]), p(t.v[2]), p(t.v[3])) {
            Sign::Negative => t.v.swap(0, 1),
            Sign::Zero => counts.flat += 1,
            Sign::Positive => {}
        }
        for f in super::assembly::tet_faces(t.v) {
            let mut k = f;
            k.sort_unstable();
            *faces.entry(k).or_insert(0) += 1;
        }
    }
    if let Some((f, n)) = faces.iter().find(|(_, n)| **n > 2) {
        return Err(bad(format!("face {f:?} in {n} tetrahedra")));
    }
    Ok((tets, counts))
}
