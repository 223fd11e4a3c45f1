//! Handles that lie within one slab: a diagnostic of the output's topology.
//!
//! The genus of a shell is reported (`Stats::shells`), but not where its handles are. A handle
//! that the contours call for spans levels: a torus lying flat is seen as annuli, a standing
//! one as a branching, and each slab's piece of surface is then a sphere with holes (a tube, a
//! pair of pants, ...). A handle can also close *inside* one slab: contours that interlock
//! across a single slab (a C under a turned C), a handle thinner than the slice spacing, or a
//! forced repair (`assembly`, tier 4) that bridged a crack. The first two are the shape's; the
//! last is the method's, and is what this count is for: a checked, watertight mesh with a
//! handle that the input does not have is otherwise revealed by nothing but its genus.
//!
//! **Definition.** Every surface face bounds the solid of one slab: a face between two
//! heights lies in one slab (every tetrahedron does), and a face in a level's plane (a cap, a
//! Φ region, or a place where the surface touches its level) bounds the solid below it if its
//! outward normal points up (exact `orient2d` of its projection), the solid above otherwise.
//! The faces of slab k, glued along the edges they share, form a surface with boundary, S_k:
//! its boundary runs along the contours (a vertex where S_k is pinched counts once per fan of
//! faces, i.e. S_k is the abstract surface, not its image). Each connected component C of S_k
//! is orientable (the mesh is) with Euler characteristic χ = V − E + F and b boundary circles,
//! so its genus is g = (2 − b − χ) / 2. The count for slab k is the sum of g over its
//! components: for a sphere sliced anywhere it is 0 in every slab (discs and tubes), and a
//! 2-level stack's count is the genus of its shells. Combinatorial and exact: it needs only
//! which vertices lie at a level's z (exact f64 comparison), the orientation of the faces in a
//! level's plane, and the mesh's connectivity.

use crate::mesh::TriMesh;
use crate::predicates::{Point2, Sign, orient2d};
use rayon::slice::ParallelSliceMut;
use serde::Serialize;

/// Handles within one slab of the stack (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct SlabHandles {
    /// The slab's two levels (stack numbering: the level below, the level above).
    pub levels: [usize; 2],
    /// The sum of the genera of the slab's pieces of surface.
    pub handles: usize,
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[parent[x as usize] as usize];
        parent[x as usize] = p;
        x = p;
    }
    x
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (a, b) = (find(parent, a), find(parent, b));
    if a != b {
        parent[a as usize] = b;
    }
}

/// [`slab_handles`] when some shell has a handle: the genera of disjoint subsurfaces add up to
/// at most the genus of the surface holding them (their handles' curves stay independent in
/// its homology), so a mesh of genus-0 shells (`genus`, their sum) has none and is not walked.
pub fn slab_handles_of_genus(
    mesh: &TriMesh,
    level_z: &[f64],
    offset: usize,
    genus: i64,
) -> Vec<SlabHandles> {
    if genus <= 0 {
        return Vec::new();
    }
    slab_handles(mesh, level_z, offset)
}

/// The slabs of `mesh` holding handles, for levels at `level_z` (strictly increasing) that are
/// the stack's levels `offset ..`. `mesh` must be a closed, oriented 2-manifold (checked): each
/// directed edge is in one face. Slabs without a handle are not listed.
pub fn slab_handles(mesh: &TriMesh, level_z: &[f64], offset: usize) -> Vec<SlabHandles> {
    let z = |v: u32| mesh.vertices[v as usize].z;
    // Slab of each face: the slab whose solid it bounds. A face between two heights lies in
    // the slab holding them (every tetrahedron does); a face in a level's plane bounds the
    // solid below it when its normal points up (counter-clockwise seen from above, exact
    // orient2d), else the solid above. None: outside the levels.
    let slab: Vec<Option<usize>> = mesh
        .triangles
        .iter()
        .map(|t| {
            let lo = t.iter().map(|&v| z(v)).fold(f64::INFINITY, f64::min);
            let hi = t.iter().map(|&v| z(v)).fold(f64::NEG_INFINITY, f64::max);
            // The level at or below lo.
            let k = level_z.partition_point(|&l| l <= lo).checked_sub(1)?;
            if lo == hi && level_z[k] == lo {
                let p =
                    |v: u32| Point2::new(mesh.vertices[v as usize].x, mesh.vertices[v as usize].y);
                return match orient2d(p(t[0]), p(t[1]), p(t[2])) {
                    Sign::Positive => k.checked_sub(1),
                    Sign::Negative => (k + 1 < level_z.len()).then_some(k),
                    Sign::Zero => None, // a zero-area face; the mesh check refuses those
                };
            }
            (k + 1 < level_z.len() && hi <= level_z[k + 1]).then_some(k)
        })
        .collect();
    // Half-edges of the faces with a slab, as (undirected edge, corner at the tail): 3 f + i
    // is the corner of face f at its vertex i. Sorted, the two half-edges of an edge are
    // neighbours (the mesh is closed and manifold); one alone has its twin in no slab.
    let mut half: Vec<(u64, u32)> = Vec::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        if slab[f].is_some() {
            for i in 0..3 {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                half.push((
                    (u64::from(a.min(b)) << 32) | u64::from(a.max(b)),
                    (3 * f + i) as u32,
                ));
            }
        }
    }
    half.par_sort_unstable();
    let next_corner = |c: u32| 3 * (c / 3) + (c % 3 + 1) % 3;
    // Corners glued across the edges two faces of the same slab share; faces likewise.
    let nc = 3 * mesh.triangles.len();
    let mut corner: Vec<u32> = (0..nc as u32).collect();
    let mut face: Vec<u32> = (0..mesh.triangles.len() as u32).collect();
    let mut boundary: Vec<u32> = Vec::new(); // corners at the tail of a boundary half-edge
    let mut i = 0;
    while i < half.len() {
        let (key, c) = half[i];
        match half.get(i + 1) {
            Some(&(k2, d)) if k2 == key => {
                if slab[c as usize / 3] == slab[d as usize / 3] {
                    // c: tail a, head b; d: tail b, head a (opposite orientations).
                    union(&mut corner, c, next_corner(d));
                    union(&mut corner, next_corner(c), d);
                    union(&mut face, c / 3, d / 3);
                } else {
                    boundary.extend([c, d]);
                }
                i += 2;
            }
            _ => {
                boundary.push(c);
                i += 1;
            }
        }
    }
    drop(half);
    // Per component (indexed by its face root): V (corner classes), E, F, boundary circles.
    #[derive(Clone, Copy, Default)]
    struct Count {
        slab: usize,
        v: i64,
        e2: i64, // twice the edges: each half-edge counts 1, a boundary one 2
        f: i64,
        circles: i64,
    }
    let mut comps: Vec<Count> = vec![Count::default(); mesh.triangles.len()];
    let mut seen_class: Vec<bool> = vec![false; nc];
    for (f, s) in slab.iter().enumerate() {
        let Some(k) = *s else { continue };
        let root = find(&mut face, f as u32) as usize;
        let cnt = &mut comps[root];
        cnt.slab = k;
        cnt.f += 1;
        cnt.e2 += 3;
        for i in 0..3 {
            let cl = find(&mut corner, (3 * f + i) as u32) as usize;
            if !seen_class[cl] {
                seen_class[cl] = true;
                cnt.v += 1;
            }
        }
    }
    drop(seen_class);
    // A boundary half-edge c (tail a, head b) is followed, along the same circle, by the
    // boundary half-edge whose tail corner is in the class of c's head corner: in an abstract
    // surface each boundary vertex (one fan) has one boundary half-edge leaving it.
    let mut leaving: Vec<u32> = vec![u32::MAX; nc];
    for &c in &boundary {
        let cl = find(&mut corner, c) as usize;
        leaving[cl] = c;
    }
    let mut done: Vec<bool> = vec![false; nc];
    for &c in &boundary {
        let root = find(&mut face, c / 3) as usize;
        comps[root].e2 += 1;
        if done[c as usize] {
            continue;
        }
        comps[root].circles += 1;
        let mut x = c;
        while !done[x as usize] {
            done[x as usize] = true;
            let head = find(&mut corner, next_corner(x)) as usize;
            match leaving[head] {
                u32::MAX => break, // not a manifold input; the mesh check refuses those
                y => x = y,
            }
        }
    }
    let mut per_slab: Vec<usize> = vec![0; level_z.len().saturating_sub(1)];
    for cnt in comps.iter().filter(|c| c.f > 0) {
        let chi = cnt.v - cnt.e2 / 2 + cnt.f;
        let twice_genus = 2 - cnt.circles - chi;
        if twice_genus > 0 {
            per_slab[cnt.slab] += (twice_genus / 2) as usize;
        }
    }
    per_slab
        .iter()
        .enumerate()
        .filter(|(_, h)| **h > 0)
        .map(|(k, &h)| SlabHandles {
            levels: [k + offset, k + 1 + offset],
            handles: h,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::Point3;

    /// A square washer (a square with a square hole) extruded through the heights `zs`: rings
    /// of 4 outer and 4 inner vertices at each height, walls between consecutive heights,
    /// annulus caps at the first and last. A torus (genus 1). Checked by `mesh::require_ok`.
    fn washer(zs: &[f64]) -> TriMesh {
        let (o, i) = (2.0, 1.0);
        let sq = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]; // counter-clockwise
        let mut m = TriMesh::default();
        for &z in zs {
            for r in [o, i] {
                for (x, y) in sq {
                    m.vertices.push(Point3::new(r * x, r * y, z));
                }
            }
        }
        let out = |j: usize, k: usize| (8 * j + k % 4) as u32;
        let inn = |j: usize, k: usize| (8 * j + 4 + k % 4) as u32;
        let last = zs.len() - 1;
        for k in 0..4 {
            // Top cap counter-clockwise seen from above, bottom cap the other way.
            let (a, b, c, d) = (
                out(last, k),
                out(last, k + 1),
                inn(last, k + 1),
                inn(last, k),
            );
            m.triangles.extend([[a, b, c], [a, c, d]]);
            let (a, b, c, d) = (out(0, k), out(0, k + 1), inn(0, k + 1), inn(0, k));
            m.triangles.extend([[a, c, b], [a, d, c]]);
            for j in 0..last {
                let (a, b, c, d) = (out(j, k), out(j, k + 1), out(j + 1, k + 1), out(j + 1, k));
                m.triangles.extend([[a, b, c], [a, c, d]]);
                let (a, b, c, d) = (inn(j, k), inn(j, k + 1), inn(j + 1, k + 1), inn(j + 1, k));
                m.triangles.extend([[a, c, b], [a, d, c]]);
            }
        }
        let report = crate::mesh::require_ok(&m).expect("the washer is a checked torus");
        assert_eq!(report.components.len(), 1);
        m
    }

    #[test]
    fn a_torus_between_two_levels_is_a_handle_of_that_slab() {
        // All of it bounds the solid of slab 0, caps included: counted as one handle. With the
        // caps left out (or given to the wrong side) the slab would hold two tubes, genus 0.
        let m = washer(&[0.0, 1.0]);
        let want = vec![SlabHandles {
            levels: [0, 1],
            handles: 1,
        }];
        assert_eq!(slab_handles(&m, &[0.0, 1.0], 0), want);
        // The stack's numbering: the part starts at level 7.
        let got = slab_handles(&m, &[0.0, 1.0], 7);
        assert_eq!(got[0].levels, [7, 8]);
    }

    #[test]
    fn a_handle_spanning_levels_is_no_slab_handle() {
        // Through three levels the washer's slabs are each two tubes plus a cap: the handle is
        // made by the gluing at the middle level, not inside a slab.
        let m = washer(&[0.0, 1.0, 2.5]);
        assert_eq!(slab_handles(&m, &[0.0, 1.0, 2.5], 0), vec![]);
        // Levels the mesh has no vertices on in between: the faces span them and belong to no
        // slab, so nothing is counted rather than a wrong slab.
        assert_eq!(slab_handles(&m, &[0.0, 0.5, 1.0, 2.5], 0), vec![]);
    }

    #[test]
    fn a_box_has_no_handle() {
        // A cube between two levels: a sphere, in slab 0.
        let mut m = TriMesh::default();
        for z in [0.0, 1.0] {
            for (x, y) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                m.vertices.push(Point3::new(x, y, z));
            }
        }
        m.triangles = vec![
            [0, 2, 1],
            [0, 3, 2],
            [4, 5, 6],
            [4, 6, 7],
            [0, 1, 5],
            [0, 5, 4],
            [1, 2, 6],
            [1, 6, 5],
            [2, 3, 7],
            [2, 7, 6],
            [3, 0, 4],
            [3, 4, 7],
        ];
        crate::mesh::require_ok(&m).expect("a checked cube");
        assert_eq!(slab_handles(&m, &[0.0, 1.0], 0), vec![]);
    }
}
