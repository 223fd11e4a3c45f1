//! `Jvd::is_valid`: an exact check, independent of the construction, that the tetrahedra form
//! a Delone tetrahedralization of the slab's points.
//!
//! Positively oriented tetrahedra glued face to face with opposite orientations form a
//! pseudo-manifold immersed without folds; with a boundary made of convex-hull facets that is a
//! closed 2-manifold of Euler characteristic 2 it covers the hull; locally Delone faces then make
//! it globally Delone (Delaunay's lemma).

use super::level::NONE;
use super::{Jvd, JvdError, JvdNode, JvdVertex};
use crate::predicates::{Point2, Point3, Sign, insphere, orient2d, orient3d};

fn code(v: JvdVertex) -> u64 {
    ((v.level as u64) << 32) | v.v.0 as u64
}

fn face_key(mut f: [u64; 3]) -> u128 {
    f.sort_unstable();
    ((f[0] as u128) << 66) | ((f[1] as u128) << 33) | f[2] as u128
}

pub(crate) fn check(j: &Jvd) -> Result<(), JvdError> {
    let bad = |s: String| Err(JvdError::Invalid(s));
    let n = [j.points[0].len(), j.points[1].len()];
    if j.nodes.len() != j.tets.len() || j.neighbors.len() != j.tets.len() {
        return bad("nodes, tetrahedra and adjacency differ in length".into());
    }
    let mut counts = [0usize; 3];
    for (i, (node, tet)) in j.nodes.iter().zip(&j.tets).enumerate() {
        for v in tet {
            if v.level > 1 || v.v.idx() >= n[v.level as usize] {
                return bad(format!("tetrahedron {i} has a vertex out of range"));
            }
        }
        let mut expect: Vec<JvdVertex> = match *node {
            JvdNode::T1 { triangle, apex } => {
                counts[0] += 1;
                let mut w: Vec<_> = triangle
                    .iter()
                    .map(|&v| JvdVertex { level: 0, v })
                    .collect();
                w.push(JvdVertex { level: 1, v: apex });
                w
            }
            JvdNode::T2 { triangle, apex } => {
                counts[1] += 1;
                let mut w: Vec<_> = triangle
                    .iter()
                    .map(|&v| JvdVertex { level: 1, v })
                    .collect();
                w.push(JvdVertex { level: 0, v: apex });
                w
            }
            JvdNode::T12 { edge1, edge2 } => {
                counts[2] += 1;
                vec![
                    JvdVertex {
                        level: 0,
                        v: edge1.0,
                    },
                    JvdVertex {
                        level: 0,
                        v: edge1.1,
                    },
                    JvdVertex {
                        level: 1,
                        v: edge2.0,
                    },
                    JvdVertex {
                        level: 1,
                        v: edge2.1,
                    },
                ]
            }
        };
        let mut got = tet.to_vec();
        expect.sort();
        got.sort();
        if expect != got {
            return bad(format!("tetrahedron {i} does not match its node {node:?}"));
        }
        if got.windows(2).any(|w| w[0] == w[1]) {
            return bad(format!("tetrahedron {i} repeats a vertex"));
        }
        let p = tet.map(|v| j.point3(v));
        if orient3d(p[0], p[1], p[2], p[3]) != Sign::Positive {
            return bad(format!(
                "tetrahedron {i} {tet:?} is not positively oriented"
            ));
        }
    }
    let s = &j.stats;
    if counts != [s.t1, s.t2, s.t12] {
        return bad(format!("node counts {counts:?} differ from the statistics"));
    }

    // Faces.
    let mut faces: Vec<(u128, u32, u8)> = Vec::with_capacity(j.tets.len() * 4);
    for (i, tet) in j.tets.iter().enumerate() {
        for k in 0..4 {
            let f = [0, 1, 2, 3].map(|m| code(tet[m]));
            let g = [f[(k + 1) % 4], f[(k + 2) % 4], f[(k + 3) % 4]];
            faces.push((face_key(g), i as u32, k as u8));
        }
    }
    faces.sort_unstable();
    let all: Vec<JvdVertex> = (0..2u8)
        .flat_map(|level| {
            (0..n[level as usize] as u32).map(move |v| JvdVertex {
                level,
                v: crate::delone_tree::VertexId(v),
            })
        })
        .collect();
    let mut used = [vec![false; n[0]], vec![false; n[1]]];
    for tet in &j.tets {
        for v in tet {
            used[v.level as usize][v.v.idx()] = true;
        }
    }
    let mut directed: Vec<(u64, u64)> = Vec::new();
    let mut boundary_faces = 0usize;
    let mut boundary_vertices: Vec<u64> = Vec::new();
    let mut k = 0;
    while k < faces.len() {
        let mut m = k + 1;
        while m < faces.len() && faces[m].0 == faces[k].0 {
            m += 1;
        }
        let (_, t0, s0) = faces[k];
        let tet0 = j.tets[t0 as usize];
        let fv: Vec<JvdVertex> = (1..4).map(|d| tet0[(s0 as usize + d) % 4]).collect();
        let fp: Vec<Point3> = fv.iter().map(|&v| j.point3(v)).collect();
        let apex0 = j.point3(tet0[s0 as usize]);
        match m - k {
            1 => {
                if j.neighbors[t0 as usize][s0 as usize] != NONE {
                    return bad(format!("boundary face of {t0} has a stored neighbour"));
                }
                // Outward orientation: the tetrahedron's apex below the face.
                let (a, mut b, mut c) = (fv[0], fv[1], fv[2]);
                let (pa, mut pb, mut pc) = (fp[0], fp[1], fp[2]);
                if orient3d(pa, pb, pc, apex0) == Sign::Negative {
                    std::mem::swap(&mut b, &mut c);
                    std::mem::swap(&mut pb, &mut pc);
                }
                let flat_level = (a.level == b.level && b.level == c.level).then_some(a.level);
                let out_of_hull =
                    |w: &JvdVertex| orient3d(pa, pb, pc, j.point3(*w)) == Sign::Negative;
                let offender = match flat_level {
                    Some(l) => all.iter().find(|w| w.level != l).filter(|w| out_of_hull(w)),
                    None => all.iter().find(|w| out_of_hull(w)),
                };
                if let Some(w) = offender {
                    return bad(format!(
                        "boundary face {:?} of tetrahedron {t0} is not a hull facet: {w:?} is outside",
                        [a, b, c]
                    ));
                }
                let (ca, cb, cc) = (code(a), code(b), code(c));
                directed.extend([(ca, cb), (cb, cc), (cc, ca)]);
                boundary_vertices.extend([ca, cb, cc]);
                boundary_faces += 1;
            }
            2 => {
                let (_, t1, s1) = faces[k + 1];
                if j.neighbors[t0 as usize][s0 as usize] != t1
                    || j.neighbors[t1 as usize][s1 as usize] != t0
                {
                    return bad(format!("stored adjacency of {t0} and {t1} is wrong"));
                }
                let tet1 = j.tets[t1 as usize];
                let apex1 = j.point3(tet1[s1 as usize]);
                let o0 = orient3d(fp[0], fp[1], fp[2], apex0);
                let o1 = orient3d(fp[0], fp[1], fp[2], apex1);
                if o0 == Sign::Zero || o1 != o0.reversed() {
                    return bad(format!(
                        "tetrahedra {t0} and {t1} lie on the same side of their common face"
                    ));
                }
                let p = tet0.map(|v| j.point3(v));
                if insphere(p[0], p[1], p[2], p[3], apex1) == Sign::Positive {
                    return bad(format!(
                        "face between {t0} and {t1} is not locally Delone: {:?} is inside the sphere of {t0}",
                        tet1[s1 as usize]
                    ));
                }
            }
            _ => return bad("a face is shared by more than two tetrahedra".into()),
        }
        k = m;
    }

    if j.tets.is_empty() {
        // No tetrahedron: all points must be coplanar.
        let pts: Vec<Point3> = all.iter().map(|&v| j.point3(v)).collect();
        let Some(&a) = pts.first() else {
            return Ok(());
        };
        let Some(&b) = pts.iter().find(|&&p| p != a) else {
            return Ok(());
        };
        // Collinear in space iff collinear in the three coordinate projections.
        let collinear = |c: Point3| {
            let pr = |p: Point3, k: usize| match k {
                0 => Point2::new(p.x, p.y),
                1 => Point2::new(p.y, p.z),
                _ => Point2::new(p.x, p.z),
            };
            (0..3).all(|k| orient2d(pr(a, k), pr(b, k), pr(c, k)) == Sign::Zero)
        };
        if let Some(&c) = pts.iter().find(|&&c| !collinear(c))
            && let Some(d) = pts.iter().find(|&&d| orient3d(a, b, c, d) != Sign::Zero)
        {
            return bad(format!(
                "no tetrahedron, but the points are not coplanar ({d:?})"
            ));
        }
        return Ok(());
    }
    for (l, u) in used.iter().enumerate() {
        if let Some(v) = u.iter().position(|&x| !x) {
            return bad(format!("point {v} of level {l} is in no tetrahedron"));
        }
    }

    // The boundary: a closed oriented 2-manifold (each directed edge once, with its reverse)
    // of Euler characteristic 2.
    directed.sort_unstable();
    if directed.windows(2).any(|w| w[0] == w[1]) {
        return bad("a directed boundary edge is used twice".into());
    }
    for &(a, b) in &directed {
        if directed.binary_search(&(b, a)).is_err() {
            return bad(format!("boundary edge {a:x}->{b:x} has no opposite"));
        }
    }
    boundary_vertices.sort_unstable();
    boundary_vertices.dedup();
    let euler =
        boundary_vertices.len() as i64 - (directed.len() / 2) as i64 + boundary_faces as i64;
    if euler != 2 {
        return bad(format!("boundary Euler characteristic is {euler}, not 2"));
    }
    Ok(())
}
