//! Construction of the JVD (§5.4): nearest-vertex walks for the Ti nodes, walks along the
//! Voronoi edges of level 0 across the diagram of level 1 for the T12 nodes, then the face
//! adjacency of the tetrahedra.

use super::decide::{Geo, incircle_approx};
use super::level::{Level, NONE};
use super::special;
use super::{Jvd, JvdError, JvdNode, JvdStats, JvdVertex};
use crate::delone_tree::VertexId;
use crate::predicates::{Sign, orient3d};
use std::sync::atomic::Ordering::Relaxed;

/// Nearest vertex of the other level to the circumcenter of every triangle of level `lv`, and
/// the number of exact ties met at the answer (neighbours at the same distance).
fn apexes(geo: &Geo, lv: usize) -> Result<(Vec<u32>, Vec<u8>), JvdError> {
    let a = geo.l[lv];
    let o = geo.l[1 - lv];
    let nt = a.tris.len();
    let mut apex = vec![NONE; nt];
    let mut ties = vec![0u8; nt];
    // Triangles in storage order (sequential memory access); each walk starts from the answer
    // of an already treated neighbour, else from the previous triangle's.
    let mut last = 0u32;
    for t in 0..nt {
        let mut start = last;
        for &nb in &a.tri_nbr[t] {
            if nb != NONE && apex[nb as usize] != NONE {
                start = apex[nb as usize];
                break;
            }
        }
        let (p, k) = nearest(geo, lv, a.tris[t], start, o.pts.len())?;
        apex[t] = p;
        ties[t] = k;
        last = p;
    }
    Ok((apex, ties))
}

/// Greedy walk on the other level's Delone graph: move to any neighbour strictly nearer
/// (perturbed) to the circumcenter of `tri`. A vertex of a Delone triangulation that is not
/// the nearest to a point always has a strictly nearer Delone neighbour (its Voronoi cell is
/// the intersection of the half-planes of its Delone neighbours), so the walk ends at the
/// nearest vertex; the perturbed distances strictly decrease, so it visits each vertex once.
/// Each comparison goes through the floating-point filter of [`Geo::nearer_filtered`] (the
/// current vertex's in-circle value computed once per step), the exact predicates deciding
/// whatever the filter does not certify.
fn nearest(
    geo: &Geo,
    lv: usize,
    tri: [u32; 3],
    start: u32,
    n: usize,
) -> Result<(u32, u8), JvdError> {
    let o = geo.l[1 - lv];
    let [ta, tb, tc] = geo.tri2(lv, tri);
    let mut p = start;
    let mut ip = incircle_approx(ta, tb, tc, o.p2(p));
    let mut steps = 0usize;
    'walk: loop {
        let mut k = 0u8;
        for &(q, _) in o.neighbors(p) {
            let iq = incircle_approx(ta, tb, tc, o.p2(q));
            let (nearer, tie) = geo.nearer_filtered(lv, tri, p, ip, q, iq);
            if nearer {
                p = q;
                ip = iq;
                steps += 1;
                if steps > n {
                    return Err(JvdError::Internal(
                        "nearest-vertex walk does not end".into(),
                    ));
                }
                continue 'walk;
            }
            if tie {
                k = k.saturating_add(1);
            }
        }
        return Ok((p, k));
    }
}

/// Walk along the Voronoi edge of the edge `ew` of the walking level `w` across the diagram
/// of the other level, from the cell of `start` (which contains the edge's start point) to the
/// cell of `target` (`NONE`: a ray, to the cell containing its end at infinity). Every Voronoi
/// edge of the other level crossed is a T12 node, pushed as `(level-0 edge, level-1 edge)`. In
/// each cell the edge enters through the Voronoi edge shared with the previous cell and leaves
/// through exactly one other (cells are convex; the perturbed overlay is generic).
///
/// In a middle cell (entered from `prev`, not the `target`) the test is cheaper than the full
/// crossing test: the bisector line `L` of the walking edge enters the convex cell through the
/// shared Voronoi edge and, since the walking Voronoi edge's end is not in this cell, leaves it
/// through exactly one other Voronoi edge, which is the next crossing; the walking edge's own
/// flank conditions hold there and need no test. A Voronoi edge (the segment between the
/// circumcenters of the two triangles of the Delone edge `pq`) crosses `L` iff its endpoints
/// lie strictly on opposite sides of `L`, that is, are nearer to `a` for one and to `b` for
/// the other: two nearest-vertex signs (filtered, [`Geo::nearer_sign_filtered`]). An exact zero
/// (five co-spherical points) and Voronoi rays (hull edges) go to the full perturbed test
/// [`Geo::crossing`], as do walks on level 1. In the first cell both crossings of `L` with
/// the boundary are candidates: the side signs select them, the full test decides.
fn follow(
    geo: &Geo,
    w: usize,
    ew: u32,
    start: u32,
    target: u32,
    out: &mut Vec<(u32, u32)>,
) -> Result<(), JvdError> {
    let (lw, lo) = (geo.l[w], geo.l[1 - w]);
    let e = lw.edges[ew as usize];
    let fw = [e.c, e.d];
    let mut prev = NONE;
    let mut p = start;
    let mut steps = 0usize;
    while p != target {
        let mut next = NONE;
        let mut sides = [(NONE, Sign::Zero); 16];
        let mut n_sides = 0usize;
        for &(q, f) in lo.neighbors(p) {
            if q == prev {
                continue;
            }
            let fe = &lo.edges[f as usize];
            let hit = if w == 0 && fe.left != NONE && fe.right != NONE {
                // The Voronoi edge of pq crosses the line L iff its two endpoints lie strictly
                // on opposite sides of L (see above).
                let mut side = |t: u32| {
                    // Each triangle around p flanks two candidates: remember its sign.
                    if let Some(&(_, s)) = sides[..n_sides].iter().find(|&&(u, _)| u == t) {
                        return s;
                    }
                    let s = geo.nearer_sign_filtered(1, lo.tris[t as usize], e.a, e.b);
                    if n_sides < sides.len() {
                        sides[n_sides] = (t, s);
                        n_sides += 1;
                    }
                    s
                };
                let sl = side(fe.left);
                let sr = side(fe.right);
                match (sl, sr) {
                    (Sign::Zero, _) | (_, Sign::Zero) => {
                        geo.crossing(e.a, e.b, fw, p, q, [fe.c, fe.d])
                    }
                    (sl, sr) if sl == sr => false,
                    // A middle cell: this is the exit, the walking edge's flanks hold there.
                    _ if prev != NONE => true,
                    // The first cell: one of the two crossings of L may lie behind the start.
                    _ => geo.crossing(e.a, e.b, fw, p, q, [fe.c, fe.d]),
                }
            } else if w == 0 {
                geo.crossing(e.a, e.b, fw, p, q, [fe.c, fe.d])
            } else {
                geo.crossing(p, q, [fe.c, fe.d], e.a, e.b, fw)
            };
            if hit {
                next = q;
                out.push(if w == 0 { (ew, f) } else { (f, ew) });
                break;
            }
        }
        if next == NONE {
            if target == NONE {
                return Ok(());
            }
            return Err(JvdError::Internal(format!(
                "Voronoi edge of level-{w} edge ({}, {}) does not reach the cell of {target}",
                e.a, e.b
            )));
        }
        prev = p;
        p = next;
        steps += 1;
        if steps > lo.pts.len() {
            return Err(JvdError::Internal("Voronoi-edge walk does not end".into()));
        }
    }
    Ok(())
}

/// All T12 nodes as `(level-0 edge id, level-1 edge id)`, sorted.
fn t12_nodes(geo: &Geo, apex: [&[u32]; 2]) -> Result<Vec<(u32, u32)>, JvdError> {
    let (l0, l1) = (geo.l[0], geo.l[1]);
    let mut out = Vec::new();
    if l0.edges.is_empty() || l1.edges.is_empty() {
        return Ok(out);
    }
    // The walking level must have triangles (finite Voronoi vertices to start from).
    let w = if !l0.tris.is_empty() {
        0
    } else if !l1.tris.is_empty() {
        1
    } else {
        // Neither level has a triangle: both Voronoi diagrams are sets of parallel lines and
        // every non-parallel pair crosses, so testing all pairs is output-sensitive (up to the
        // parallel case, where nothing crosses).
        for (i, e) in l0.edges.iter().enumerate() {
            for (j, f) in l1.edges.iter().enumerate() {
                if geo.crossing(e.a, e.b, [NONE, NONE], f.a, f.b, [NONE, NONE]) {
                    out.push((i as u32, j as u32));
                }
            }
        }
        return Ok(out);
    };
    let lw = geo.l[w];
    let aw = apex[w];
    // Independent walks, one per Voronoi edge of the walking level, in parallel chunks; the
    // output is sorted, so it does not depend on scheduling.
    use rayon::prelude::*;
    const CHUNK: usize = 4096;
    let parts: Vec<Result<Vec<(u32, u32)>, JvdError>> = (0..lw.edges.len())
        .step_by(CHUNK)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|lo| {
            let mut part = Vec::new();
            for i in lo..(lo + CHUNK).min(lw.edges.len()) {
                let e = lw.edges[i];
                match (e.left, e.right) {
                    (NONE, NONE) => {
                        return Err(JvdError::Internal(
                            "edge without triangles on a triangulated level".into(),
                        ));
                    }
                    (t, NONE) | (NONE, t) => {
                        follow(geo, w, i as u32, aw[t as usize], NONE, &mut part)?
                    }
                    (l, r) => {
                        let (pl, pr) = (aw[l as usize], aw[r as usize]);
                        if pl != pr {
                            follow(geo, w, i as u32, pr, pl, &mut part)?;
                        }
                    }
                }
            }
            Ok(part)
        })
        .collect();
    for part in parts {
        out.extend(part?);
    }
    if w == 1 {
        out.sort_unstable();
    }
    Ok(out)
}

fn jv(level: u8, v: u32) -> JvdVertex {
    JvdVertex {
        level,
        v: VertexId(v),
    }
}

/// Pairs the faces of one group (all tetrahedra around one Delone edge): `entries` are
/// `(key vertex, tet, slot of the vertex opposite the face)`.
fn pair_faces(entries: &mut [(u32, u32, u8)], nbr: &mut [[u32; 4]]) -> Result<(), JvdError> {
    entries.sort_unstable();
    let mut k = 0;
    while k < entries.len() {
        let mut j = k + 1;
        while j < entries.len() && entries[j].0 == entries[k].0 {
            j += 1;
        }
        match j - k {
            1 => {}
            2 => {
                let (_, t0, s0) = entries[k];
                let (_, t1, s1) = entries[k + 1];
                nbr[t0 as usize][s0 as usize] = t1;
                nbr[t1 as usize][s1 as usize] = t0;
            }
            _ => {
                return Err(JvdError::Internal(
                    "a face is shared by more than two tetrahedra".into(),
                ));
            }
        }
        k = j;
    }
    Ok(())
}

pub(crate) fn build(l0: Level, l1: Level) -> Result<Jvd, JvdError> {
    if l0.pts.is_empty() || l1.pts.is_empty() {
        return Err(JvdError::EmptyLevel {
            level: if l0.pts.is_empty() { 0 } else { 1 },
        });
    }
    let geo = Geo::new(&l0, &l1);
    let (r0, r1) = rayon::join(|| apexes(&geo, 0), || apexes(&geo, 1));
    let ((apex0, ties0), (apex1, ties1)) = (r0?, r1?);
    let t12 = t12_nodes(&geo, [&apex0, &apex1])?;

    let n_t1 = l0.tris.len();
    let n_t2 = l1.tris.len();
    let total = n_t1 + n_t2 + t12.len();
    let mut tets = Vec::with_capacity(total);
    let mut nodes = Vec::with_capacity(total);
    // orient3d(base ccw, apex) is Positive iff the apex lies below the base's plane.
    let up = geo.sk == Sign::Positive;
    for (t, tri) in l0.tris.iter().enumerate() {
        let p = apex0[t];
        let [a, b, c] = tri.map(|v| jv(0, v));
        tets.push(if up {
            [a, c, b, jv(1, p)]
        } else {
            [a, b, c, jv(1, p)]
        });
        nodes.push(JvdNode::T1 {
            triangle: tri.map(VertexId),
            apex: VertexId(p),
        });
    }
    for (t, tri) in l1.tris.iter().enumerate() {
        let p = apex1[t];
        let [a, b, c] = tri.map(|v| jv(1, v));
        tets.push(if up {
            [a, b, c, jv(0, p)]
        } else {
            [a, c, b, jv(0, p)]
        });
        nodes.push(JvdNode::T2 {
            triangle: tri.map(VertexId),
            apex: VertexId(p),
        });
    }
    for &(e0, e1) in &t12 {
        let (e, f) = (l0.edges[e0 as usize], l1.edges[e1 as usize]);
        let o = orient3d(l0.p3(e.a), l0.p3(e.b), l1.p3(f.a), l1.p3(f.b));
        let (a, b) = if o == Sign::Positive {
            (e.a, e.b)
        } else {
            (e.b, e.a)
        };
        tets.push([jv(0, a), jv(0, b), jv(1, f.a), jv(1, f.b)]);
        nodes.push(JvdNode::T12 {
            edge1: (VertexId(e.a), VertexId(e.b)),
            edge2: (VertexId(f.a), VertexId(f.b)),
        });
    }

    // Face adjacency: a face with two level-0 vertices a, b lies in a tetrahedron around the
    // Delone edge ab (the T1 on either side, the T12 of that edge); likewise for level 1. The
    // slot of the vertex opposite each face follows from how the tetrahedra were laid out
    // above (T1/T2: the base triangle's order, swapped or not; T12: level 0 in slots 0–1,
    // level 1 in 2–3), so only the T12 tetrahedra are read back.
    let mut nbr = vec![[NONE; 4]; total];
    let base12 = (n_t1 + n_t2) as u32;
    // Position in the tetrahedron of the base triangle's vertex i: T1 tetrahedra are laid out
    // [a, c, b, apex] when `up`, T2 when not.
    let tri_slot = |i: u8, swapped: bool| -> u8 { if swapped { [0, 2, 1][i as usize] } else { i } };
    for lv in 0..2usize {
        let l = geo.l[lv];
        let ne = l.edges.len();
        let mut start = vec![0u32; ne + 1];
        for &(e0, e1) in &t12 {
            start[if lv == 0 { e0 } else { e1 } as usize + 1] += 1;
        }
        for i in 0..ne {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut grouped = vec![0u32; t12.len()];
        for (k, &(e0, e1)) in t12.iter().enumerate() {
            let e = if lv == 0 { e0 } else { e1 } as usize;
            grouped[fill[e] as usize] = k as u32;
            fill[e] += 1;
        }
        drop(fill);
        let (apex, tbase, swapped) = if lv == 0 {
            (&apex0, 0u32, up)
        } else {
            (&apex1, n_t1 as u32, !up)
        };
        // In a T12 tetrahedron the other level's vertices are in slots `os` and `os + 1`.
        let os = if lv == 0 { 2 } else { 0 };
        let mut entries: Vec<(u32, u32, u8)> = Vec::new();
        for (id, e) in l.edges.iter().enumerate() {
            entries.clear();
            for (t, i) in [(e.left, e.ci), (e.right, e.di)] {
                if t != NONE {
                    entries.push((apex[t as usize], tbase + t, tri_slot(i, swapped)));
                }
            }
            for &k in &grouped[start[id] as usize..start[id + 1] as usize] {
                let tet = base12 + k;
                let tv = &tets[tet as usize];
                // The face opposite one of the other level's vertices holds the other one.
                entries.push((tv[os + 1].v.0, tet, os as u8));
                entries.push((tv[os].v.0, tet, os as u8 + 1));
            }
            pair_faces(&mut entries, &mut nbr)?;
        }
    }

    let mut stats = JvdStats {
        t1: n_t1,
        t2: n_t2,
        t12: t12.len(),
        ..Default::default()
    };
    special::classify(&geo, &apex0, &ties0, &ties1, &mut stats);
    stats.nearest_ties = geo.ties.nearest.load(Relaxed);
    stats.crossing_ties = geo.ties.crossing.load(Relaxed);
    stats.parallel_pairs = geo.ties.parallel.load(Relaxed);

    Ok(Jvd {
        z: [l0.z, l1.z],
        points: [l0.pts, l1.pts],
        tets,
        nodes,
        neighbors: nbr,
        stats,
    })
}
