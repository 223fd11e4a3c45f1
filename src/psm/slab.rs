//! One slab's tetrahedra: the Joint Voronoi Diagram (JVD, `psm::jvd`, §5.4, §6.3) of the two
//! refined levels, in the slab-local numbering that `elimination` and `assembly` use.

use super::jvd::{Jvd, JvdError, JvdNode, JvdStats, NodeKind};
use super::level::RefinedLevel;

pub use super::jvd::NodeKind as TetKind;

/// A tetrahedron of a slab. Vertex ids are slab-local: `0..n1` the lower level's vertices,
/// `n1..n1+n2` the upper level's (shifted by `n1`). Positively oriented (`orient3d > 0`).
#[derive(Clone, Copy, Debug)]
pub struct Tet {
    pub v: [u32; 4],
    pub kind: TetKind,
    /// T1/T2: the base triangle's index in its level; T12: `u32::MAX`.
    pub base: u32,
    /// T12: the lower edge (level-1 ids) and the upper edge (level-2 ids).
    pub e1: [u32; 2],
    pub e2: [u32; 2],
    /// Entry `j`: the tetrahedron of this slab across the face opposite `v[j]` (an index into
    /// the slab's list), [`NO_TET`] on the slab's convex hull and on the base of a Ti (the
    /// tetrahedron beyond a base lies in the adjacent slab).
    pub nb: [u32; 4],
}

/// No tetrahedron (hull, or the other side of a level).
pub const NO_TET: u32 = u32::MAX;

/// Builds the JVD of the slab `lo`–`hi` from the levels' own Delone triangulations and
/// converts its nodes. In debug builds (tests) the JVD's exact `is_valid` is run too.
pub fn build(lo: &RefinedLevel, hi: &RefinedLevel) -> Result<(Vec<Tet>, JvdStats), JvdError> {
    let jvd = Jvd::from_triangulations(
        &lo.points,
        &lo.triangles,
        lo.z,
        &hi.points,
        &hi.triangles,
        hi.z,
    )?;
    if cfg!(debug_assertions) {
        jvd.is_valid()?;
    }
    let n1 = lo.points.len() as u32;
    let base_of = |lv: &RefinedLevel, tri: [u32; 3]| -> Result<u32, JvdError> {
        lv.edge_tri
            .get(&(tri[0], tri[1]))
            .copied()
            .ok_or_else(|| JvdError::Internal(format!("JVD base {tri:?} is not a level triangle")))
    };
    let mut out = Vec::with_capacity(jvd.tets.len());
    for ((t, node), nb) in jvd.tets.iter().zip(&jvd.nodes).zip(jvd.adjacency()) {
        let v = (*t).map(|x| if x.level == 0 { x.v.0 } else { n1 + x.v.0 });
        let (base, e1, e2) = match *node {
            JvdNode::T1 { triangle, .. } => (base_of(lo, triangle.map(|x| x.0))?, [0; 2], [0; 2]),
            JvdNode::T2 { triangle, .. } => (base_of(hi, triangle.map(|x| x.0))?, [0; 2], [0; 2]),
            JvdNode::T12 { edge1, edge2 } => (
                u32::MAX,
                [edge1.0.0.min(edge1.1.0), edge1.0.0.max(edge1.1.0)],
                [edge2.0.0.min(edge2.1.0), edge2.0.0.max(edge2.1.0)],
            ),
        };
        out.push(Tet {
            v,
            kind: node.kind(),
            base,
            e1,
            e2,
            nb: *nb,
        });
    }
    let _ = NodeKind::T1;
    Ok((out, jvd.stats))
}
