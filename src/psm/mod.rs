//! The polyhedral surface method (PSM; SPEC.md §4, thesis chapters 3, 5, 6): Boissonnat–Geiger,
//! improved.
//!
//! Abbreviations (the thesis's): 2DSS — 2D shape similarity (§3); IVS / EVS — internal /
//! external Voronoi skeleton (§5.3.1); JVD — Joint Voronoi Diagram (§5.4); T1 / T2 / T12 —
//! tetrahedra with a base triangle on level 1 / on level 2 / with one Delone edge on each level.
//!
//! Submodules and who writes them:
//! * `similarity` — 2DSS: mapping groups between adjacent levels (§3).
//! * `conditions` — conditions 0/1 and 2 (§5.1, §5.2, §6.1).
//! * `skeleton` — Voronoi skeletons and internal points (§5.3, Algorithm 6).
//! * `jvd` — the Joint Voronoi Diagram of a slab, special cases included (§5.4, §6.3).
//! * `elimination` — elimination of tetrahedra (§5.5, §6.4).
//! * `assembly` — the whole stack into closed manifold shells (§6.2, §11.2).

pub mod assembly;
pub mod conditions;
pub mod elimination;
pub mod jvd;
pub mod similarity;
pub mod skeleton;
