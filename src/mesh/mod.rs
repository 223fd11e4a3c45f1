//! Indexed triangle meshes and the mesh checker (issue 4 item 4).
//!
//! STUB written by the integrator: `TriMesh` is the contract shared by `psm`, `ism` and `io`.

use crate::predicates::Point3;

/// An indexed triangle mesh. Faces are counter-clockwise seen from outside (outward normals).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TriMesh {
    pub vertices: Vec<Point3>,
    pub triangles: Vec<[u32; 3]>,
}
