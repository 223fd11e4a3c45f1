//! The mesh checker: is a [`TriMesh`] a closed, consistently and outward oriented 2-manifold
//! without self-intersections and without zero-area faces?
//!
//! Every decision is exact:
//! * topology (boundary, non-manifold and inconsistently oriented edges, vertex fans, duplicate
//!   faces, components, Euler characteristic, genus) is combinatorics on indices
//!   ([`super::halfedge`]);
//! * zero-area faces are collinear corner triples (all three coordinate-plane `orient2d`s are
//!   zero);
//! * self-intersections are exact triangle–triangle tests ([`super::tritri`]) on the candidate
//!   pairs of a BVH (closed boxes that overlap, each pair once: the tree traversed against
//!   itself, in parallel with rayon); faces sharing vertices are reported only when they meet
//!   beyond the shared vertex or edge. Before the full test two certificates clear a pair:
//!   the faces' planes ([`crate::predicates::PlaneFilter`]: a float value of `orient3d` with
//!   Shewchuk's error bound, trusted only when it proves the sign) putting one face's unshared
//!   vertices strictly on one side of the other's plane, then an exact `orient2d` separating
//!   edge of the faces projected along the first one's dominant normal axis. Both only ever say
//!   "apart"; undecided pairs get the exact test. Long thin faces (contours with many more
//!   points than levels) have large boxes — 48 candidate pairs per face on the 1e6 torso —
//!   and these certificates clear all but ~4 % of them;
//! * the sign of each component's volume is exact ([`crate::predicates::exact_sum`]).
//!
//! # Design choices (the issue is silent on these)
//! * **Components** are the connected components of the vertex–face incidence graph (faces
//!   sharing a vertex are connected), so each vertex, edge and face belongs to one component
//!   and `χ = V − E + F` is well defined per component. Unreferenced vertices belong to no
//!   component; they are counted ([`MeshReport::unreferenced_vertices`]) but do not fail the
//!   check.
//! * **Genus** is given for a component that is a 2-manifold (with or without boundary) and
//!   consistently oriented: `g = (2 − χ − b) / 2` with `b` boundary loops.
//! * **Outward**: a closed, manifold, consistently oriented component bounds a solid; its
//!   exact volume sign must be positive when it is nested inside an even number of the other
//!   closed components (0: an outer surface) and negative when inside an odd number (a cavity).
//!   Nesting is decided by the parity of crossings of a segment from one of its vertices to a
//!   far point, with exact predicates; a segment that touches an edge or vertex is discarded
//!   and another far point is tried (up to 16); if all touch, the component is not declared
//!   outward. Nesting is meaningful only without self-intersections, which `is_ok` requires
//!   anyway. A mesh with no closed component is not outward.
//! * **Coordinates** must lie in [`ORIENT3D_RANGE`] (finite, no underflow or overflow of the
//!   exact predicates); faces touching a vertex outside it are reported in
//!   [`MeshReport::bad_coordinate_vertices`] and left out of every geometric test.
//! * Faces with an index out of range or a repeated index are reported and left out of the
//!   half-edge structure and of every other test.
//! * Faces with the same three vertices (in any order) are **duplicates**: reported as such and
//!   not as self-intersections; pairs involving a zero-area face are not tested for
//!   intersection (the face is reported as zero-area).

use super::bvh::{Bvh, Diag};
use super::halfedge::{EdgeKind, HalfEdges, UnionFind};
use super::tritri::{
    faces_apart_by_planes, faces_apart_in_projection, faces_intersect, is_degenerate,
    segment_meets_triangle,
};
use super::{Aabb, FaceId, TriMesh, VertexId};
use crate::predicates::{ExactSum, ORIENT3D_RANGE, PlaneFilter, Point3, Sign, orient3d};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt;

/// What [`check()`] found. Lists are sorted.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshReport {
    pub vertex_count: usize,
    pub face_count: usize,
    /// Undirected edges of the faces that enter the half-edge structure.
    pub edge_count: usize,
    /// Vertices used by no face.
    pub unreferenced_vertices: usize,
    /// Vertices with a coordinate that is not finite or outside [`ORIENT3D_RANGE`].
    pub bad_coordinate_vertices: Vec<VertexId>,
    /// Faces with a vertex index ≥ the vertex count.
    pub bad_index_faces: Vec<FaceId>,
    /// Faces using one vertex twice.
    pub repeated_vertex_faces: Vec<FaceId>,
    /// Edges with one face, as the face's directed edge.
    pub boundary_edges: Vec<[VertexId; 2]>,
    /// Edges with more than two faces (smaller index first).
    pub non_manifold_edges: Vec<[VertexId; 2]>,
    /// Vertices whose faces do not form a single fan (also the ends of non-manifold edges).
    pub non_manifold_vertices: Vec<VertexId>,
    /// Edges whose two faces traverse them in the same direction (smaller index first).
    pub inconsistent_edges: Vec<[VertexId; 2]>,
    /// Faces whose corners are collinear (exact).
    pub zero_area_faces: Vec<FaceId>,
    /// Pairs of faces with the same three vertices.
    pub duplicate_faces: Vec<[FaceId; 2]>,
    /// Pairs of faces that meet beyond their shared vertex or edge (exact).
    pub self_intersections: Vec<[FaceId; 2]>,
    pub components: Vec<ComponentReport>,
    /// Signed volume of the whole mesh (f64, reported only).
    pub signed_volume: f64,
    /// Every closed component has the orientation its nesting requires (see the module doc),
    /// and there is at least one.
    pub outward: bool,
}

/// One connected component.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComponentReport {
    pub vertices: usize,
    pub edges: usize,
    pub faces: usize,
    /// `V − E + F`.
    pub euler_characteristic: i64,
    pub boundary_edges: usize,
    /// Closed boundary loops (counted on the boundary edges' graph).
    pub boundary_loops: usize,
    /// No boundary edge.
    pub closed: bool,
    /// No non-manifold edge or vertex.
    pub manifold: bool,
    /// No inconsistently oriented edge.
    pub consistently_oriented: bool,
    /// `(2 − χ − b) / 2` for an oriented 2-manifold component.
    pub genus: Option<u32>,
    /// f64 signed volume (meaningful for closed components).
    pub signed_volume: f64,
    /// Exact sign of the volume (-1, 0, 1), for closed oriented manifold components.
    pub volume_sign: Option<i32>,
    /// How many other closed components enclose this one (closed ones only).
    pub nesting_depth: Option<u32>,
    /// Orientation as its nesting requires (closed ones only).
    pub outward: Option<bool>,
}

impl MeshReport {
    /// Closed, 2-manifold, consistently oriented, outward, no self-intersection, no zero-area,
    /// duplicate or invalid face, no bad coordinate, and not empty.
    pub fn is_ok(&self) -> bool {
        self.is_closed_oriented_manifold()
            && self.bad_coordinate_vertices.is_empty()
            && self.zero_area_faces.is_empty()
            && self.duplicate_faces.is_empty()
            && self.self_intersections.is_empty()
            && self.outward
    }

    /// Whether the mesh is a closed, consistently oriented 2-manifold (orientation sign and
    /// self-intersections aside).
    pub fn is_closed_oriented_manifold(&self) -> bool {
        self.face_count > 0
            && self.bad_index_faces.is_empty()
            && self.repeated_vertex_faces.is_empty()
            && self.boundary_edges.is_empty()
            && self.non_manifold_edges.is_empty()
            && self.non_manifold_vertices.is_empty()
            && self.inconsistent_edges.is_empty()
    }

    /// The defects, one short phrase each (empty when [`MeshReport::is_ok`]).
    pub fn defects(&self) -> Vec<String> {
        let mut d = Vec::new();
        let mut add = |n: usize, what: &str| {
            if n > 0 {
                d.push(format!("{n} {what}"));
            }
        };
        add(
            self.bad_coordinate_vertices.len(),
            "vertices with bad coordinates",
        );
        add(
            self.bad_index_faces.len(),
            "faces with an index out of range",
        );
        add(
            self.repeated_vertex_faces.len(),
            "faces with a repeated vertex",
        );
        add(self.boundary_edges.len(), "boundary edges");
        add(self.non_manifold_edges.len(), "non-manifold edges");
        add(self.non_manifold_vertices.len(), "non-manifold vertices");
        add(
            self.inconsistent_edges.len(),
            "inconsistently oriented edges",
        );
        add(self.zero_area_faces.len(), "zero-area faces");
        add(self.duplicate_faces.len(), "duplicate face pairs");
        add(
            self.self_intersections.len(),
            "self-intersecting face pairs",
        );
        if self.face_count == 0 {
            d.push("no faces".into());
        } else if !self.outward {
            d.push("not outward oriented".into());
        }
        d
    }
}

impl fmt::Display for MeshReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} vertices ({} unreferenced), {} edges, {} faces, {} component(s), signed volume {}",
            self.vertex_count,
            self.unreferenced_vertices,
            self.edge_count,
            self.face_count,
            self.components.len(),
            self.signed_volume
        )?;
        for (i, c) in self.components.iter().enumerate() {
            write!(
                f,
                "component {i}: V {} E {} F {} chi {} {}",
                c.vertices,
                c.edges,
                c.faces,
                c.euler_characteristic,
                if c.closed { "closed" } else { "open" }
            )?;
            if !c.closed {
                write!(f, " ({} boundary loops)", c.boundary_loops)?;
            }
            match c.genus {
                Some(g) => write!(f, " genus {g}")?,
                None => write!(f, " (not an oriented manifold)")?,
            }
            write!(f, " volume {}", c.signed_volume)?;
            if let Some(o) = c.outward {
                write!(
                    f,
                    " depth {} {}",
                    c.nesting_depth.unwrap_or(0),
                    if o { "outward" } else { "WRONG orientation" }
                )?;
            }
            writeln!(f)?;
        }
        let defects = self.defects();
        if defects.is_empty() {
            write!(
                f,
                "OK: closed, oriented 2-manifold, outward, no self-intersection"
            )
        } else {
            write!(f, "NOT OK: {}", defects.join(", "))
        }
    }
}

/// A mesh refused because it fails [`check()`]; carries the report.
#[derive(Debug, Clone, thiserror::Error)]
#[error("mesh check failed: {}", .0.defects().join(", "))]
pub struct MeshCheckError(pub Box<MeshReport>);

impl MeshCheckError {
    pub fn report(&self) -> &MeshReport {
        &self.0
    }
}

/// Checks `mesh` and returns the report as an error when it is not [`MeshReport::is_ok`].
pub fn require_ok(mesh: &TriMesh) -> Result<MeshReport, MeshCheckError> {
    let r = check(mesh);
    if r.is_ok() {
        Ok(r)
    } else {
        Err(MeshCheckError(Box::new(r)))
    }
}

/// Runs every test of the module doc on `mesh`. Never panics, whatever the indices and
/// coordinates.
pub fn check(mesh: &TriMesh) -> MeshReport {
    let nv = mesh.vertices.len();
    let nf = mesh.triangles.len();
    let tris = &mesh.triangles;

    let bad_coordinate_vertices: Vec<VertexId> = (0..nv)
        .filter(|&v| {
            let p = mesh.vertices[v];
            ![p.x, p.y, p.z].iter().all(|&c| ORIENT3D_RANGE.contains(c))
        })
        .map(|v| VertexId(v as u32))
        .collect();
    let mut bad_vertex = vec![false; nv];
    for v in &bad_coordinate_vertices {
        bad_vertex[v.index()] = true;
    }

    let mut bad_index_faces = Vec::new();
    let mut repeated_vertex_faces = Vec::new();
    let mut topo_ok = vec![true; nf];
    for (f, t) in tris.iter().enumerate() {
        if t.iter().any(|&i| i as usize >= nv) {
            bad_index_faces.push(FaceId(f as u32));
            topo_ok[f] = false;
        } else if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            repeated_vertex_faces.push(FaceId(f as u32));
            topo_ok[f] = false;
        }
    }
    let geom_ok: Vec<bool> = (0..nf)
        .map(|f| topo_ok[f] && tris[f].iter().all(|&i| !bad_vertex[i as usize]))
        .collect();

    let he = HalfEdges::build(tris, &topo_ok);

    // Edges.
    let mut boundary_edges = Vec::new();
    let mut non_manifold_edges = Vec::new();
    let mut inconsistent_edges = Vec::new();
    let mut nm_vertex = vec![false; nv];
    for e in 0..he.edge_count() {
        match he.kind(e) {
            EdgeKind::Manifold => {}
            EdgeKind::Boundary => {
                let h = he.edge_members(e)[0];
                boundary_edges.push([he.from(h), he.to(h)]);
            }
            EdgeKind::Inconsistent => inconsistent_edges.push(he.edge_ends(e)),
            EdgeKind::NonManifold => {
                let ends = he.edge_ends(e);
                non_manifold_edges.push(ends);
                nm_vertex[ends[0].index()] = true;
                nm_vertex[ends[1].index()] = true;
            }
        }
    }
    boundary_edges.sort();

    // Vertex fans: union the corners (face, vertex) across every edge with exactly two faces;
    // a vertex is a single fan iff its corners form one class.
    let mut corners = UnionFind::new(3 * nf);
    for e in 0..he.edge_count() {
        let m = he.edge_members(e);
        if m.len() != 2 {
            continue;
        }
        let (h0, h1) = (m[0], m[1]);
        for v in he.edge_ends(e) {
            let c0 = corner_of(tris, h0.face().index(), v.0);
            let c1 = corner_of(tris, h1.face().index(), v.0);
            if let (Some(c0), Some(c1)) = (c0, c1) {
                corners.union(c0, c1);
            }
        }
    }
    let mut fan_root = vec![u32::MAX; nv];
    let mut referenced = vec![false; nv];
    for f in (0..nf).filter(|&f| topo_ok[f]) {
        for (i, &v) in tris[f].iter().enumerate() {
            let v = v as usize;
            referenced[v] = true;
            let r = corners.find((3 * f + i) as u32);
            if fan_root[v] == u32::MAX {
                fan_root[v] = r;
            } else if fan_root[v] != r {
                nm_vertex[v] = true;
            }
        }
    }
    let non_manifold_vertices: Vec<VertexId> = (0..nv)
        .filter(|&v| nm_vertex[v])
        .map(|v| VertexId(v as u32))
        .collect();
    let unreferenced_vertices = referenced.iter().filter(|&&r| !r).count();

    // Zero-area faces (exact collinearity).
    let zero_area: Vec<bool> = (0..nf)
        .into_par_iter()
        .map(|f| {
            geom_ok[f] && {
                let [a, b, c] = tris[f].map(|i| mesh.vertices[i as usize]);
                is_degenerate(a, b, c)
            }
        })
        .collect();
    let zero_area_faces: Vec<FaceId> = (0..nf)
        .filter(|&f| zero_area[f])
        .map(|f| FaceId(f as u32))
        .collect();

    // Duplicate faces: same sorted vertex triple.
    let mut keyed: Vec<([u32; 3], u32)> = (0..nf)
        .filter(|&f| topo_ok[f])
        .map(|f| {
            let mut k = tris[f];
            k.sort_unstable();
            (k, f as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    let mut duplicate_faces = Vec::new();
    let mut i = 0;
    while i < keyed.len() {
        let mut j = i + 1;
        while j < keyed.len() && keyed[j].0 == keyed[i].0 {
            j += 1;
        }
        for a in i..j {
            for b in a + 1..j {
                duplicate_faces.push([FaceId(keyed[a].1), FaceId(keyed[b].1)]);
            }
        }
        i = j;
    }
    duplicate_faces.sort();

    // Self-intersections.
    let testable: Vec<bool> = (0..nf).map(|f| geom_ok[f] && !zero_area[f]).collect();
    let self_intersections = self_intersections(mesh, &testable);

    // Components (vertex–face incidence).
    let mut vuf = UnionFind::new(nv);
    for f in (0..nf).filter(|&f| topo_ok[f]) {
        let t = tris[f];
        vuf.union(t[0], t[1]);
        vuf.union(t[1], t[2]);
    }
    let mut comp_of_root = vec![u32::MAX; nv];
    let mut comp_of_vertex = vec![u32::MAX; nv];
    let mut ncomp = 0u32;
    for v in 0..nv {
        if !referenced[v] {
            continue;
        }
        let r = vuf.find(v as u32) as usize;
        if comp_of_root[r] == u32::MAX {
            comp_of_root[r] = ncomp;
            ncomp += 1;
        }
        comp_of_vertex[v] = comp_of_root[r];
    }
    let nc = ncomp as usize;
    let mut comps = vec![
        ComponentReport {
            vertices: 0,
            edges: 0,
            faces: 0,
            euler_characteristic: 0,
            boundary_edges: 0,
            boundary_loops: 0,
            closed: true,
            manifold: true,
            consistently_oriented: true,
            genus: None,
            signed_volume: 0.0,
            volume_sign: None,
            nesting_depth: None,
            outward: None,
        };
        nc
    ];
    for v in 0..nv {
        if referenced[v] {
            let c = &mut comps[comp_of_vertex[v] as usize];
            c.vertices += 1;
            if nm_vertex[v] {
                c.manifold = false;
            }
        }
    }
    let mut boundary_uf = UnionFind::new(nv);
    let mut boundary_vertex = vec![false; nv];
    for e in 0..he.edge_count() {
        let [a, b] = he.edge_ends(e);
        let c = &mut comps[comp_of_vertex[a.index()] as usize];
        c.edges += 1;
        match he.kind(e) {
            EdgeKind::Manifold => {}
            EdgeKind::Boundary => {
                c.boundary_edges += 1;
                c.closed = false;
                boundary_uf.union(a.0, b.0);
                boundary_vertex[a.index()] = true;
                boundary_vertex[b.index()] = true;
            }
            EdgeKind::Inconsistent => c.consistently_oriented = false,
            EdgeKind::NonManifold => c.manifold = false,
        }
    }
    for v in 0..nv {
        if boundary_vertex[v] && boundary_uf.find(v as u32) == v as u32 {
            comps[comp_of_vertex[v] as usize].boundary_loops += 1;
        }
    }
    let mut face_comp = vec![u32::MAX; nf];
    for f in (0..nf).filter(|&f| topo_ok[f]) {
        face_comp[f] = comp_of_vertex[tris[f][0] as usize];
        comps[face_comp[f] as usize].faces += 1;
    }
    let mut sums = vec![ExactSum::new(); nc];
    let mut exact_possible = vec![true; nc];
    for f in (0..nf).filter(|&f| topo_ok[f]) {
        let c = face_comp[f] as usize;
        let [a, b, d] = tris[f].map(|i| mesh.vertices[i as usize]);
        comps[c].signed_volume += super::det3(a, b, d) / 6.0;
        if geom_ok[f] {
            sums[c].add_det3([a.x, a.y, a.z], [b.x, b.y, b.z], [d.x, d.y, d.z]);
        } else {
            exact_possible[c] = false;
        }
    }
    for (k, c) in comps.iter_mut().enumerate() {
        c.euler_characteristic = c.vertices as i64 - c.edges as i64 + c.faces as i64;
        if c.manifold && c.consistently_oriented {
            let twice = 2 - c.euler_characteristic - c.boundary_loops as i64;
            if twice >= 0 && twice % 2 == 0 {
                c.genus = Some((twice / 2) as u32);
            }
            if c.closed && exact_possible[k] {
                c.volume_sign = Some(sums[k].signum());
            }
        }
    }

    // Nesting and outward orientation of the closed components.
    let solid: Vec<usize> = (0..nc)
        .filter(|&k| comps[k].volume_sign.is_some())
        .collect();
    let mut comp_faces: Vec<Vec<u32>> = vec![Vec::new(); nc];
    let mut comp_box = vec![Aabb::EMPTY; nc];
    for f in (0..nf).filter(|&f| topo_ok[f]) {
        let c = face_comp[f] as usize;
        comp_faces[c].push(f as u32);
        for &i in &tris[f] {
            comp_box[c] = comp_box[c].with_point(mesh.vertices[i as usize]);
        }
    }
    let mut outward = !solid.is_empty() && solid.len() == nc;
    // The shells whose box holds shell a's box, found by a sweep over x (a's min x lies in
    // their x-range), then tested exactly with a vertex of a: 90,000 small shells would
    // otherwise cost 8·10⁹ box tests.
    let mut depth_of: Vec<Option<u32>> = vec![Some(0); nc];
    let lo: Vec<f64> = solid.iter().map(|&b| comp_box[b].min[0]).collect();
    let hi: Vec<f64> = solid.iter().map(|&b| comp_box[b].max[0]).collect();
    let queries: Vec<(usize, f64)> = solid
        .iter()
        .enumerate()
        .map(|(k, &a)| (k, comp_box[a].min[0]))
        .collect();
    // The pairs first, then their exact tests in parallel (each walks all faces of `b`: a
    // lung with 40 small shells inside its box spent a fifth of its time here); the depth
    // counts do not depend on the order.
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    crate::sweep::for_each_x_overlap(&lo, &hi, &queries, |ka, kb| {
        let (a, b) = (solid[ka], solid[kb]);
        if b != a && comp_box[b].contains_box(&comp_box[a]) {
            pairs.push((a, b));
        }
    });
    let inside: Vec<Option<bool>> = pairs
        .par_iter()
        .map(|&(a, b)| {
            let q = mesh.vertices[tris[comp_faces[a][0] as usize][0] as usize];
            point_inside(mesh, &comp_faces[b], &comp_box[b], q)
        })
        .collect();
    for (&(a, _), inside) in pairs.iter().zip(inside) {
        match inside {
            Some(true) => depth_of[a] = depth_of[a].map(|d| d + 1),
            Some(false) => {}
            None => depth_of[a] = None,
        }
    }
    for &a in &solid {
        let depth = depth_of[a];
        let sign = comps[a].volume_sign.unwrap_or(0);
        let ok = match depth {
            Some(d) if d % 2 == 0 => sign > 0,
            Some(_) => sign < 0,
            None => false,
        };
        comps[a].nesting_depth = depth;
        comps[a].outward = Some(ok);
        outward &= ok;
    }

    MeshReport {
        vertex_count: nv,
        face_count: nf,
        edge_count: he.edge_count(),
        unreferenced_vertices,
        bad_coordinate_vertices,
        bad_index_faces,
        repeated_vertex_faces,
        boundary_edges,
        non_manifold_edges,
        non_manifold_vertices,
        inconsistent_edges,
        zero_area_faces,
        duplicate_faces,
        self_intersections,
        components: comps,
        signed_volume: mesh.signed_volume(),
        outward,
    }
}

/// The corner index `3 f + i` of vertex `v` in face `f`.
fn corner_of(tris: &[[u32; 3]], f: usize, v: u32) -> Option<u32> {
    tris[f]
        .iter()
        .position(|&w| w == v)
        .map(|i| (3 * f + i) as u32)
}

/// All pairs of testable faces that meet beyond their shared element (sorted).
fn self_intersections(mesh: &TriMesh, testable: &[bool]) -> Vec<[FaceId; 2]> {
    let tris = &mesh.triangles;
    let (boxes, diags): (Vec<Aabb>, Vec<Diag>) = (0..tris.len())
        .into_par_iter()
        .map(|f| match mesh.face_points(f) {
            Some(p @ [a, b, c]) if testable[f] => (Aabb::of_triangle(a, b, c), Diag::of_points(&p)),
            _ => (Aabb::EMPTY, Diag::EMPTY),
        })
        .unzip();
    let bvh = Bvh::build_with_diagonals(boxes, diags, |f| testable[f]);
    // Most candidate pairs of a fine mesh (long thin faces between contour levels have large
    // boxes) are cleared by the planes' certified float filters before any exact test.
    let planes: Vec<PlaneFilter> = (0..tris.len())
        .into_par_iter()
        .map(|f| match mesh.face_points(f) {
            // Untestable faces are not in the hierarchy; their filter is never asked.
            Some([a, b, c]) if testable[f] => PlaneFilter::new(a, b, c),
            _ => PlaneFilter::new(Point3::default(), Point3::default(), Point3::default()),
        })
        .collect();
    let mut pairs: Vec<[FaceId; 2]> = bvh.par_self_overlaps(|f, g| {
        // Duplicate faces (the same three vertices, reported as such) are neither cleared nor
        // reported here: both tests leave faces sharing three vertices alone.
        let (ti, ui) = (tris[f as usize], tris[g as usize]);
        let tp = ti.map(|i| mesh.vertices[i as usize]);
        let up = ui.map(|i| mesh.vertices[i as usize]);
        let (pf, pg) = (&planes[f as usize], &planes[g as usize]);
        if faces_apart_by_planes(ti, tp, pf, ui, up, pg)
            || faces_apart_in_projection(ti, tp, ui, up, pf.dominant_axis())
        {
            return None;
        }
        faces_intersect(ti, tp, ui, up).then_some([FaceId(f), FaceId(g)])
    });
    pairs.sort();
    pairs
}

/// Whether `q` lies inside the closed surface made of `faces` (box `bbox`), by the parity of
/// crossings of a segment from `q` to a far point. `None` when every tried segment touches an
/// edge or vertex, or `q` lies on the surface.
fn point_inside(mesh: &TriMesh, faces: &[u32], bbox: &Aabb, q: Point3) -> Option<bool> {
    let c = bbox.center();
    let r = 4.0 * bbox.diagonal().max(1.0) + bbox.max.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let mut rnd = super::unit_stream(0x9e37_79b9_7f4a_7c15);
    'attempt: for _ in 0..16 {
        let mut dir = [0.0; 3];
        for d in &mut dir {
            *d = rnd() * 2.0 - 1.0;
        }
        let n = super::norm(dir);
        if n < 0.1 {
            continue;
        }
        let far = Point3::new(
            c[0] + r * dir[0] / n,
            c[1] + r * dir[1] / n,
            c[2] + r * dir[2] / n,
        );
        if ![far.x, far.y, far.z]
            .iter()
            .all(|&v| ORIENT3D_RANGE.contains(v))
        {
            continue;
        }
        let mut crossings = 0u32;
        for &f in faces {
            let [a, b, d] = mesh.triangles[f as usize].map(|i| mesh.vertices[i as usize]);
            let sq = orient3d(a, b, d, q);
            let sf = orient3d(a, b, d, far);
            if sq != Sign::Zero && sq == sf {
                continue;
            }
            if sq == Sign::Zero || sf == Sign::Zero {
                if segment_meets_triangle(q, far, [a, b, d]) {
                    if sq == Sign::Zero {
                        return None; // q on the surface's plane and on the face
                    }
                    continue 'attempt;
                }
                continue;
            }
            let o = [
                orient3d(q, far, a, b),
                orient3d(q, far, b, d),
                orient3d(q, far, d, a),
            ];
            let pos = o.contains(&Sign::Positive);
            let neg = o.contains(&Sign::Negative);
            if pos && neg {
                continue;
            }
            if o.contains(&Sign::Zero) {
                continue 'attempt;
            }
            crossings += 1;
        }
        return Some(crossings % 2 == 1);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The filtered, tree-against-itself pair search finds exactly the pairs of the plain
    /// all-pairs exact test, on triangle soups dense in touching, coplanar and crossing faces
    /// (few distinct small-integer vertices, so faces share vertices and edges by index).
    #[test]
    fn self_intersections_equal_all_pairs_exact() {
        let mut s = 0x51ed_270b_1a2c_3d4eu64;
        for round in 0..6 {
            let mut rnd = |m: u64| crate::mesh::xorshift64(&mut s) % m;
            let vertices: Vec<Point3> = (0..40)
                .map(|_| {
                    let z = if round % 2 == 0 { 0.0 } else { rnd(3) as f64 };
                    Point3::new(rnd(7) as f64, rnd(7) as f64, z)
                })
                .collect();
            let triangles: Vec<[u32; 3]> = (0..300)
                .map(|_| [rnd(40) as u32, rnd(40) as u32, rnd(40) as u32])
                .collect();
            let mesh = TriMesh {
                vertices,
                triangles,
            };
            let testable: Vec<bool> = (0..mesh.triangles.len())
                .map(|f| {
                    let [a, b, c] = mesh.face_points(f).unwrap();
                    !is_degenerate(a, b, c)
                })
                .collect();
            let got = self_intersections(&mesh, &testable);
            let mut want = Vec::new();
            for f in 0..mesh.triangles.len() {
                for g in f + 1..mesh.triangles.len() {
                    if !(testable[f] && testable[g]) {
                        continue;
                    }
                    let (ti, ui) = (mesh.triangles[f], mesh.triangles[g]);
                    let (mut k1, mut k2) = (ti, ui);
                    k1.sort_unstable();
                    k2.sort_unstable();
                    let tp = mesh.face_points(f).unwrap();
                    let up = mesh.face_points(g).unwrap();
                    if k1 != k2 && faces_intersect(ti, tp, ui, up) {
                        want.push([FaceId(f as u32), FaceId(g as u32)]);
                    }
                }
            }
            assert_eq!(got, want, "round {round}");
            assert!(want.len() > 100, "round {round}: {}", want.len());
        }
    }
}
