//! # delone
//!
//! Exact surface reconstruction from planar contours: stacks of closed planar polygons (CT/MRI
//! segmentations, RT structure sets, GIS level lines, digitized cross-sections) in, closed
//! watertight triangle meshes out.
//!
//! The specification is Gómez' 2003 thesis "Surface Reconstruction" (see `SPEC.md` in the
//! project's shared folder, and `ARCHITECTURE.md` for the module graph):
//!
//! * [`predicates`] — orient2d, incircle, orient3d, insphere, adaptive exact; every topological
//!   decision of the crate goes through them.
//! * [`delone_tree`] — randomised incremental 2D Delone (Delaunay) triangulation on the
//!   Boissonnat–Teillaud history DAG, with its Voronoi dual.
//! * [`contour`] — contours, levels, stacks; validation, orientation, nesting forests.
//! * [`psm`] — the polyhedral surface method (Boissonnat–Geiger, improved).
//! * [`ism`] — the implicit surface method (thin-plate |r|³ interpolation, polygoniser).
//! * [`mesh`] — indexed triangle meshes and the mesh checker.
//! * [`io`] — SLC/CNT, `.contour`, DICOM RT Structure Set readers; B-Rep, PLY, OBJ, STL, OFF.

// `!(a < b)` is how the crate rejects NaN together with the ordinary failing case (a NaN makes
// every comparison false); rewriting it with `partial_cmp` would hide that intent.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod cli;
pub mod contour;
pub mod delone_tree;
pub mod io;
pub mod ism;
pub mod mesh;
pub mod plot;
pub mod predicates;
pub mod psm;
#[cfg(feature = "cgal")]
pub mod reference;
pub mod render;
pub(crate) mod sweep;
