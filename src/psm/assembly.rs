//! Assembly of the whole stack into closed, oriented 2-manifold shells (thesis §6.2, §11.2).
//!
//! **Union formulation.** Every level has one Delone triangulation shared by the slab below
//! and the slab above (see `level`), so the tetrahedra of all slabs form one conforming
//! tetrahedral complex: two slabs meet along a level in the same triangles. The solid is the
//! union of the kept tetrahedra; the surface is its boundary, the faces of kept tetrahedra that
//! are not shared with another kept tetrahedron, oriented outward from their tetrahedron. This
//! is closed by construction (a boundary has no boundary), which is the watertightness the
//! thesis reaches by "homogenisation of vertices" (§11.2.3), and it contains the kept bases of
//! §6.4 / §11.2.1 (see `elimination`). Caps are not a separate step: the first and last levels,
//! and every region of a level whose tetrahedra are kept on one side only (a contour that ends,
//! a Φ mapping group), are covered by the bases of the kept side.
//!
//! **Non-manifold situations** (§11.2.2, fig. 11.3). A boundary of a union of tetrahedra can
//! still be non-manifold: an edge with four or more boundary faces (two solid wedges touching
//! along an edge, "one edge mapped to more than one edge") or a vertex whose boundary faces form
//! more than one fan (two solids, or two empty regions, touching at a point). They are resolved
//! in the complex, never by moving or duplicating an input vertex. First, once: a contour
//! vertex in no kept tetrahedron (a thin part of a contour whose Ti groups found no T12 on
//! either side) gets back the Ti of one slab eliminated there for a non-solid connection —
//! "keep the bases" (§6.4) made solid; their bases are internal, so the cross-section stays.
//! Then tiers tried in this order each round (the boundary is recomputed every round):
//! 1. *exact* — around a non-manifold edge the tetrahedra are ordered into a cycle (or a path on
//!    the complex's hull) of kept and eliminated runs; every eliminated run but one is *filled*
//!    if all its tetrahedra are fillable (Ti eliminated for a non-solid connection: internal
//!    base, so the level cross-sections do not change), otherwise every kept run but the
//!    largest is *removed* if all its tetrahedra are removable (T12, or a Ti whose base is
//!    covered by a kept tetrahedron on the other side of its level that is not removed with it
//!    — a T1 and the T2 on the same triangle must not justify each other's removal, which
//!    would open the cross-section) and no contour vertex is left in no kept tetrahedron. At a
//!    non-manifold vertex the kept fans of its star but the largest are removed if removable,
//!    else the fillable tetrahedra of the star are filled. A tetrahedron changed by an exact
//!    repair is not changed back by one (`CTet::repaired`): two places could otherwise undo
//!    each other round after round.
//! 2. *Steiner cones* — for a non-manifold level vertex or level edge σ, its star in one
//!    adjacent slab is replaced by the cone from a new point q straight above (below) σ's
//!    barycentre, at ½, ¼, … of the slab's height (rounded once to f64); each new tetrahedron
//!    (q, f) inherits kept / kind / fate from the old tetrahedron that owned the face f. All new
//!    tetrahedra must be positively oriented (exact `orient3d`), which makes the cone a valid
//!    re-tetrahedralisation of the star (the winding number of its boundary is one inside), so
//!    the complex stays conforming and the surface embedded. The level triangles at σ keep their
//!    state, so the cross-sections are unchanged; what touched σ from inside the slab (the notch
//!    of a branching saddle reaching a capped first level, typically) now ends at q. Accepted if
//!    q is manifold and σ is nearer to manifold than before (a vertex touched from both slabs
//!    takes a cone on each side); otherwise undone. No cone goes into the slabs of
//!    `Complex::no_cone_slabs` (the redo of `psm::redo_without_cones`: a cone joining two kept
//!    runs that the solid already joins elsewhere makes a handle).
//! 3. *T12 bridges* — an eliminated T12 may fill a gap around a non-manifold edge: no level's
//!    cross-section area changes, but the T12's other Delone edge becomes a zero-width contact
//!    with its level (`t12_bridges`).
//! 4. *forced* — when the tiers above change nothing (or after 64 rounds): around an edge every
//!    gap but the largest (or the one open to the outside of the complex) is filled, at a
//!    vertex every empty wedge of its star not open to the outside but one, then the rest. The
//!    wedge left is the largest at a contour vertex; at an internal or Steiner point (which may
//!    leave the surface) it is the one holding the most tetrahedra with an external base (or
//!    eliminated by the 2DSS rule), so the crack from the other level's notch stays and the
//!    pocket of T12 beside it is filled, not the crack (filling that adds material outside the
//!    contours). A fill that would *bury*
//!    a contour vertex (every tetrahedron around it kept, none on the hull: the vertex would
//!    leave the surface) is passed over; at a vertex pinched between kept fans around one
//!    closed empty wedge the fans but the largest are removed instead, once per vertex, if no
//!    contour vertex is left in no kept tetrahedron (`forced_removals`). A vertex still pinched
//!    between kept fans is then joined by a *chain*: the cheapest sequence of eliminated
//!    tetrahedra of its star, consecutive ones sharing a face through the vertex, from its
//!    smallest fan to another (a T12 or non-solid Ti costs 1, any other Ti 4, one eliminated by
//!    the 2DSS rule 16), is filled (`forced_chains`) — a bridge instead of a whole wedge; without it a fan removal at one
//!    vertex and the refill of the wedge it opened at the next undid each other until the phase
//!    gave up (a noisy torso seed was refused so). When nothing is left to do that way, a last
//!    stage allows the burying fills and repeats the fan removals; a vertex buried there makes
//!    the run fail with the typed error naming the lost contour vertex. Cut at 320 rounds in
//!    all, since each recomputes the boundary. The result is manifold but there the surface no
//!    longer reproduces the input cross-sections and may gain handles; counted in
//!    `forced_places`, `forced_fills`, `forced_removals`, and the CLI prints a note.
//!
//! What remains is reported (`repairs.unresolved`) and the mesh check then fails with its own
//! message.
//!
//! **Isolated contours** (§11.2.1, the Φ groups of 2DSS). A contour whose region kept no
//! tetrahedron on either side — every Ti on its triangles eliminated for a non-solid
//! connection or because the 2DSS maps the contour to Φ on both sides (`elimination`, rule 0),
//! no T12 kept — would vanish from the surface (the thesis keeps the bases: a zero-thickness
//! membrane, not a solid). Before the repairs, each such face-connected region of internal
//! triangles that is a disc (V − E + F = 1) is closed by a pyramid: a set of tetrahedra of the
//! slab above (else below) — first the Ti on the region's triangles alone, then the whole star
//! of the region's vertices — is re-tetrahedralised as the cone from a Steiner point `q`
//! straight above the region's vertex centroid (else above the centroid of one of its eight
//! largest triangles) at ½, ¼, … of the slab's height (rounded once to f64), accepted only if
//! every new tetrahedron is positively oriented (exact `orient3d`), and of the cone only the
//! tetrahedra on the region's triangles are kept. The region's
//! cross-section is then the input contour and the pyramid is a shell of its own
//! (`island_caps`; regions that are not discs, or that no apex sees, are counted in
//! `island_caps_refused` and the run refuses the lost vertex).
//!
//! **Lifting** (§6.2). An internal point on the surface would make the surface touch its level
//! inside the contours, so that cutting the result with the input planes would not give back
//! the input contours. Two cases are moved off the level, vertically, towards the mid-plane of
//! a slab:
//! * the eliminated tetrahedra of its star all lie on one side (the usual case: the point is
//!   the Voronoi vertex of a notch of the other level's contour, Algorithm 6, and the external
//!   tetrahedron on that notch, eliminated, reaches it — a crack; or the floor of a cavity): it
//!   goes into that slab, so the crack ends before the level and the level is covered there
//!   from the other side;
//! * otherwise, if its boundary faces all lie on its level and its star on one side of the
//!   level is entirely eliminated (a flat saddle): it goes into that side, the flat saddle
//!   becomes a roof.
//!
//! On a *capped* level (the first or last of a run of levels: no tetrahedron on the other side
//! of the point) moving the point would dent the cap, and the other side has nothing to cover
//! the level: there the first case of a *branching saddle* or a *hole floor* (an internal
//! point from the EVS between two contours of the neighbouring level, or inside a hole of a
//! neighbouring level with more holes: `RefinedLevel::saddles`) is done before the repairs, by
//! *raising* instead (`Complex::raise_internal_points`, counted in `raised_points`). The point
//! stays on its
//! level; a copy straight above (below) it takes its place in every tetrahedron of the slab,
//! and the space between the level triangles at the point and the raised copy is filled by
//! tetrahedra on those triangles (per triangle the prism to the raised copies, split by vertex
//! ids so that neighbouring prisms agree), all kept: a level triangle at an internal point is
//! inside the contours, and where the slab's tetrahedron on it was eliminated the crack had
//! come through the cap there (a turned grid of L shapes under a square: a handle). The cap
//! and the cross-section stay as they were, or get back what the crack took; the crack ends
//! at the copy.
//! This is a branching's saddle next to the first or last level (a rectangle over two circles):
//! its crack reaches that level along the whole row of internal points between the circles,
//! which the repairs (one Steiner cone per edge or vertex, at low heights among points a few
//! ulps apart) left non-manifold or closed by force, with the saddle on the level and, for a
//! 1 → 2 → 1 stack of three levels, the handle lost; and a blind hole or a closed bubble
//! ending at such a level (its floor: one point where a regular polygon's Voronoi vertices
//! cluster, the others shadowed, `skeleton::add_candidates`), whose dent the repairs punched
//! through to the level. Other internal points are not raised:
//! the cracks of a noisy contour's notches, raised at its cap, became hundreds of forced
//! places and 42 handles on the first two levels of the noisy torso pole
//! (`psm_shapes::rough_pole_is_built_with_the_band_rule`), which the repairs alone close.
//!
//! The point moves to the mid-plane, or ½, ¼, … (down to 2⁻¹⁰) of the way, the first position
//! at which every tetrahedron of its star stays positively oriented (exact `orient3d` on the
//! moved, once-rounded coordinates), which keeps the complex conforming and the surface
//! embedded; otherwise it stays (counted in `lifting_refused`). Points of one level joined by
//! an edge and going the same way move together first (circumcentres of nearly co-circular
//! triangles lie a hair apart, and moving one alone flips the slivers between them), then
//! each alone. Points touched from both sides, or not at all, stay. What stays on a level is
//! counted in `stats.cross_sections.internal_points_on_levels` (before this rule the lifting
//! took the flat case only and left ~4,700 of the ~4,750 internal points of the noisy torso
//! test, and all 6,031 of the smooth 200 × 2500 torso, on their levels).

use super::elimination::Fate;
use super::slab::{NO_TET, TetKind};
use super::{FastMap as HashMap, FastSet as HashSet};
use crate::mesh::TriMesh;
use crate::predicates::{Point3, Sign, orient3d};

/// The four faces of a positively oriented tetrahedron, each counter-clockwise seen from
/// outside (`orient3d` is positive for `(a, b, c)` seen from outside with `d` inside).
#[inline]
pub fn tet_faces(v: [u32; 4]) -> [[u32; 3]; 4] {
    [
        [v[0], v[1], v[2]],
        [v[1], v[0], v[3]],
        [v[0], v[2], v[3]],
        [v[1], v[3], v[2]],
    ]
}

fn sorted(f: [u32; 3]) -> [u32; 3] {
    let mut k = f;
    k.sort_unstable();
    k
}

/// How far `repair_edge` may go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EdgeMode {
    /// Fill fillable or remove removable tetrahedra: the level cross-sections stay exact.
    Exact,
    /// Also fill eliminated T12 (a zero-width contact with a level).
    Bridge,
    /// Fill whatever closes the gaps without burying a contour vertex (last resort, counted
    /// as forced).
    Force,
    /// Fill whatever closes the gaps.
    ForceAny,
}

/// One tetrahedron of the stack complex (global vertex ids).
#[derive(Clone, Copy, Debug)]
pub struct CTet {
    pub v: [u32; 4],
    pub kind: TetKind,
    pub fate: Fate,
    /// Index of the slab (between levels `slab` and `slab + 1`).
    pub slab: u32,
    pub kept: bool,
    /// Changed once by an exact repair (filled or removed): the exact tier does not change it
    /// back, which would let two places undo each other's repair round after round.
    pub repaired: bool,
}

/// Counters of the repairs and the lifting.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct RepairCounts {
    pub non_manifold_edges_found: usize,
    pub non_manifold_vertices_found: usize,
    pub tetrahedra_filled: usize,
    pub tetrahedra_removed: usize,
    /// Eliminated T12 filled to close a non-manifold edge (a zero-width contact with a level).
    pub t12_bridges: usize,
    /// Steiner points of the cones that resolved non-manifold level vertices and edges.
    pub steiner_points: usize,
    /// Last resort (module docs): eliminated tetrahedra filled, and kept ones removed, at the
    /// places (`forced_places`) the other repairs left non-manifold; there the surface no longer
    /// reproduces the input cross-sections exactly.
    pub forced_fills: usize,
    /// Kept tetrahedra eliminated at a pinched contour vertex where filling would have buried
    /// the vertex inside the solid.
    pub forced_removals: usize,
    pub forced_places: usize,
    /// Of the forced places, pinched vertices joined by a chain of filled tetrahedra around
    /// them (`force_path_fill`) rather than by filling or removing whole wedges.
    pub forced_chains: usize,
    pub rounds: usize,
    pub unresolved: usize,
    pub lifted_points: usize,
    pub lifting_refused: usize,
    /// Internal points raised before the repairs (`Complex::raise_internal_points`): each
    /// stays on its level, a copy above (below) it takes its place in the slab of its crack.
    pub raised_points: usize,
    /// Isolated contours (a region that kept no tetrahedron on either side) closed by a
    /// pyramid to a Steiner apex inside the adjacent slab.
    pub island_caps: usize,
    /// Isolated regions that could not be capped that way (not a disc, or no apex sees the
    /// whole star); the reconstruction then refuses the lost contour.
    pub island_caps_refused: usize,
}

impl RepairCounts {
    /// Adds another run's counts (`rounds` too: the rounds of all runs).
    pub fn add(&mut self, o: &RepairCounts) {
        self.non_manifold_edges_found += o.non_manifold_edges_found;
        self.non_manifold_vertices_found += o.non_manifold_vertices_found;
        self.tetrahedra_filled += o.tetrahedra_filled;
        self.tetrahedra_removed += o.tetrahedra_removed;
        self.t12_bridges += o.t12_bridges;
        self.steiner_points += o.steiner_points;
        self.forced_fills += o.forced_fills;
        self.forced_removals += o.forced_removals;
        self.forced_places += o.forced_places;
        self.forced_chains += o.forced_chains;
        self.rounds += o.rounds;
        self.unresolved += o.unresolved;
        self.lifted_points += o.lifted_points;
        self.lifting_refused += o.lifting_refused;
        self.raised_points += o.raised_points;
        self.island_caps += o.island_caps;
        self.island_caps_refused += o.island_caps_refused;
    }
}

/// The stack complex.
pub struct Complex {
    pub positions: Vec<Point3>,
    /// Level index of each vertex.
    pub vertex_level: Vec<u32>,
    /// Whether each vertex is an internal point (candidate for lifting).
    pub vertex_internal: Vec<bool>,
    /// The internal points that are branching saddles or hole floors (`RefinedLevel::saddles`),
    /// sorted ids: the ones `raise_internal_points` may raise.
    pub saddles: Vec<u32>,
    pub level_z: Vec<f64>,
    pub tets: Vec<CTet>,
    /// Face adjacency: entry `j` of `nb[i]` is the tetrahedron across the face opposite
    /// `tets[i].v[j]`, [`NO_TET`] on the complex's hull. Built from the slabs' JVDs and linked
    /// across the levels through the shared triangles; the Steiner cones and island caps keep
    /// it current (`link` / `unlink`).
    pub nb: Vec<[u32; 4]>,
    /// Set when tetrahedra were replaced (Steiner cones, island caps): debug builds then
    /// check the adjacency against a face map after the repairs.
    pub restructured: bool,
    /// Vertices of the tetrahedra changed (kept or not, put in or taken out of the adjacency)
    /// since the repair last looked: its rounds look for non-manifold places only there.
    pub touched: Vec<u32>,
    /// Slabs (their lower level, in this complex's numbering) where the repairs put no Steiner
    /// cone: the redo of a result with handles inside those slabs (`psm::reconstruct_part`).
    pub no_cone_slabs: Vec<u32>,
}

/// How many times the forced phase treats one place in one stage (see `repair`).
const FORCED_VISITS: u32 = 16;

/// The slot `j` of [`Complex::nb`] opposite face `k` of [`tet_faces`].
const FACE_OPPOSITE: [usize; 4] = [3, 2, 1, 0];

impl Complex {
    fn vertex_tets(&self) -> Vec<Vec<u32>> {
        let mut deg = vec![0u32; self.positions.len()];
        for t in &self.tets {
            for &v in &t.v {
                deg[v as usize] += 1;
            }
        }
        let mut vt: Vec<Vec<u32>> = deg
            .into_iter()
            .map(|d| Vec::with_capacity(d as usize))
            .collect();
        for (i, t) in self.tets.iter().enumerate() {
            for &v in &t.v {
                vt[v as usize].push(i as u32);
            }
        }
        vt
    }

    /// The boundary faces of the union of kept tetrahedra, oriented outward, sorted: the faces
    /// of kept tetrahedra with no kept tetrahedron across (by the face adjacency `nb`).
    pub fn boundary(&self) -> Vec<[u32; 3]> {
        use rayon::prelude::*;
        let mut out: Vec<[u32; 3]> = self
            .tets
            .par_iter()
            .zip(&self.nb)
            .filter(|(t, _)| t.kept)
            .flat_map_iter(|(t, nb)| {
                tet_faces(t.v)
                    .into_iter()
                    .zip(FACE_OPPOSITE)
                    .filter(|&(_, j)| {
                        let o = nb[j];
                        o == NO_TET || !self.tets[o as usize].kept
                    })
                    .map(|(f, _)| f)
            })
            .collect();
        out.par_sort_unstable();
        out
    }

    /// The kept tetrahedron of the adjacent slab on the base of Ti tetrahedron `i`, if any.
    fn covering_tet(&self, i: usize) -> Option<u32> {
        let t = &self.tets[i];
        let lv = |v: u32| self.vertex_level[v as usize];
        // The base is the face whose three vertices are on one level.
        let k = tet_faces(t.v)
            .iter()
            .position(|f| lv(f[0]) == lv(f[1]) && lv(f[1]) == lv(f[2]))?;
        let o = self.nb[i][FACE_OPPOSITE[k]];
        (o != NO_TET && self.tets[o as usize].kept).then_some(o)
    }

    /// Whether tetrahedron `t` has a face through vertex `v` on the hull of the complex.
    fn hull_face_at(&self, t: u32, v: u32) -> bool {
        tet_faces(self.tets[t as usize].v)
            .iter()
            .zip(FACE_OPPOSITE)
            .any(|(f, j)| f.contains(&v) && self.nb[t as usize][j] == NO_TET)
    }

    fn fillable(&self, i: usize) -> bool {
        let t = &self.tets[i];
        !t.kept && t.fate == Fate::NonSolidConnection && !t.repaired
    }

    /// An eliminated T12 that may bridge a gap around a non-manifold edge: filling it changes
    /// no level cross-section's area (a T12 has no base), only adds its other Delone edge as a
    /// zero-width contact with that level (counted in `t12_bridges`).
    fn bridgeable(&self, i: usize) -> bool {
        let t = &self.tets[i];
        // Not one that the 2DSS eliminated (rule 0): that would join a contour mapped to Φ.
        !t.kept && t.kind == TetKind::T12 && t.fate != Fate::Unmapped
    }

    /// Whether the tetrahedra `drop` may all be removed together: each is removable, and a Ti
    /// among them is covered across its level by a kept tetrahedron that is not removed with
    /// it (a T1 and the T2 on the same triangle must not justify each other's removal, which
    /// would open a hole in the level's cross-section).
    fn removable_all(&self, drop: &[u32], vt: &[Vec<u32>]) -> bool {
        let gone: HashSet<u32> = drop.iter().copied().collect();
        !self.orphans_contour_vertex(&gone, vt)
            && drop.iter().all(|&t| {
                let tt = &self.tets[t as usize];
                if !tt.kept || tt.repaired {
                    return false;
                }
                if tt.kind == TetKind::T12 {
                    return true;
                }
                self.covering_tet(t as usize)
                    .is_some_and(|o| !gone.contains(&o))
            })
    }

    /// Resolves non-manifold edges and vertices of the boundary (module docs).
    /// Per vertex: whether it is a vertex of some kept tetrahedron, and of any tetrahedron.
    fn vertex_use(&self) -> (Vec<bool>, Vec<bool>) {
        use rayon::prelude::*;
        let n = self.positions.len();
        // Per chunk of tetrahedra, then or-ed (a serial pass over tens of millions of
        // tetrahedra was a measurable part of the assembly).
        let or = |mut a: (Vec<bool>, Vec<bool>), b: (Vec<bool>, Vec<bool>)| {
            for (x, y) in a.0.iter_mut().zip(b.0) {
                *x |= y;
            }
            for (x, y) in a.1.iter_mut().zip(b.1) {
                *x |= y;
            }
            a
        };
        self.tets
            .par_chunks(1 << 22)
            .map(|c| {
                let mut kept = vec![false; n];
                let mut any = vec![false; n];
                for t in c {
                    for &x in &t.v {
                        any[x as usize] = true;
                        if t.kept {
                            kept[x as usize] = true;
                        }
                    }
                }
                (kept, any)
            })
            .reduce(|| (vec![false; n], vec![false; n]), or)
    }

    /// Marks tetrahedron `t` kept or eliminated, noting its vertices in `touched` if that
    /// changes it.
    fn set_kept(&mut self, t: u32, kept: bool) {
        let tt = &mut self.tets[t as usize];
        if tt.kept != kept {
            tt.kept = kept;
            self.touched.extend(tt.v);
        }
    }

    /// The boundary faces through vertex `v` (those of `boundary` that contain it, in its
    /// order), from the star `vt[v]`.
    fn boundary_at(&self, v: u32, vt: &[Vec<u32>]) -> Vec<[u32; 3]> {
        let mut out: Vec<[u32; 3]> = vt[v as usize]
            .iter()
            .filter(|&&t| self.tets[t as usize].kept)
            .flat_map(|&t| {
                let nb = self.nb[t as usize];
                tet_faces(self.tets[t as usize].v)
                    .into_iter()
                    .zip(FACE_OPPOSITE)
                    .filter(move |&(f, j)| {
                        let o = nb[j];
                        f.contains(&v) && (o == NO_TET || !self.tets[o as usize].kept)
                    })
                    .map(|(f, _)| f)
            })
            .collect();
        out.sort_unstable();
        out
    }

    /// Brings the non-manifold edges and vertices (`non_manifold` of `boundary`, kept sorted)
    /// up to date after changes to the complex at the vertices `dirty` (`touched`). Whether a
    /// vertex or an edge is manifold depends only on the boundary faces through it, which
    /// depend only on the tetrahedra of the vertex's star (a face's neighbour across it shares
    /// the face, so it is in the star too): only the vertices of tetrahedra that changed are
    /// looked at again, with the edges that end there. Debug builds (the tests) compare the
    /// result with the whole boundary's.
    fn renew_non_manifold(
        &self,
        mut dirty: Vec<u32>,
        vt: &[Vec<u32>],
        bad_edges: &mut Vec<(u32, u32)>,
        bad_vertices: &mut Vec<u32>,
    ) {
        dirty.sort_unstable();
        dirty.dedup();
        let is_dirty = |x: &u32| dirty.binary_search(x).is_ok();
        bad_vertices.retain(|v| !is_dirty(v));
        bad_edges.retain(|(a, b)| !is_dirty(a) && !is_dirty(b));
        for &v in &dirty {
            if v as usize >= vt.len() {
                continue;
            }
            let faces = self.boundary_at(v, vt);
            if faces.len() >= 3 && fans_at(v, &faces).1 > 1 {
                bad_vertices.push(v);
            }
            // An edge (v, w) lies in the faces through v that contain w: more than two is
            // non-manifold (found from both ends when both are dirty).
            let mut ends: Vec<u32> = faces
                .iter()
                .flatten()
                .copied()
                .filter(|&x| x != v)
                .collect();
            ends.sort_unstable();
            for run in ends.chunk_by(|x, y| x == y) {
                if run.len() > 2 {
                    bad_edges.push((v.min(run[0]), v.max(run[0])));
                }
            }
        }
        bad_edges.sort_unstable();
        bad_edges.dedup();
        bad_vertices.sort_unstable();
        #[cfg(debug_assertions)]
        {
            let whole = non_manifold(&self.boundary(), self.positions.len());
            assert_eq!(
                (&bad_edges[..], &bad_vertices[..]),
                (&whole.0[..], &whole.1[..]),
                "the non-manifold places found where the complex changed differ from the whole \
                 boundary's"
            );
        }
    }

    pub fn repair(&mut self, counts: &mut RepairCounts) {
        // Fast path (no global maps): a manifold boundary and no orphan contour vertex.
        {
            let (kept, any) = self.vertex_use();
            let orphan = (0..self.positions.len())
                .any(|w| any[w] && !kept[w] && self.is_contour_vertex(w as u32));
            if !orphan {
                let bnd = self.boundary();
                let (e, v) = non_manifold(&bnd, self.positions.len());
                if e.is_empty() && v.is_empty() {
                    counts.rounds += 1;
                    return;
                }
            }
        }
        let mut vt = self.vertex_tets();
        // Once the exact repairs are stuck, only forced fills (monotone: this ends).
        let mut forced = false;
        // Vertices where fans were removed by force once: the next time only fills (so the
        // forced phase still ends).
        let mut removed_at: HashSet<u32> = HashSet::default();
        let mut bury = false;
        // Forced actions per place (edge, or vertex with `u32::MAX`) and stage: a place treated
        // FORCED_VISITS times is left alone, so places that undo each other's repairs end the
        // forced phase in a few rounds (then the check names what is left) instead of 320.
        let mut visits: HashMap<(u32, u32, bool), u32> = HashMap::default();
        let mut visit = |a: u32, b: u32, bury: bool| {
            let n = visits.entry((a, b, bury)).or_insert(0);
            *n += 1;
            *n <= FORCED_VISITS
        };
        self.keep_orphan_bases(&vt, counts);
        // The first round finds the non-manifold places on the whole boundary; each later one
        // only where the previous round changed the complex (`renew_non_manifold`), so a round
        // costs what it repairs, not the stack's size. Bounded: what remains is reported as
        // unresolved and the mesh check refuses it.
        let (mut bad_edges, mut bad_vertices) =
            non_manifold(&self.boundary(), self.positions.len());
        self.touched.clear();
        for round in 0..320 {
            counts.rounds += 1;
            if round > 0 {
                let dirty = std::mem::take(&mut self.touched);
                self.renew_non_manifold(dirty, &vt, &mut bad_edges, &mut bad_vertices);
            }
            if bad_edges.is_empty() && bad_vertices.is_empty() {
                return;
            }
            counts.non_manifold_edges_found += bad_edges.len();
            counts.non_manifold_vertices_found += bad_vertices.len();
            // Debugging aid: DELONE_TRACE_REPAIR=K prints every round and the stars of the
            // non-manifold vertices at round K (3 if K is not a number).
            if let Some(trace) = std::env::var_os("DELONE_TRACE_REPAIR") {
                let at: usize = trace.to_str().and_then(|t| t.parse().ok()).unwrap_or(3);
                eprintln!(
                    "round {} forced {forced} bury {bury} edges {} verts {} counts {:?}",
                    counts.rounds,
                    bad_edges.len(),
                    bad_vertices.len(),
                    counts
                );
                if counts.rounds == at {
                    for &v in bad_vertices.iter().take(64) {
                        let star = &vt[v as usize];
                        let kept: Vec<u32> = star
                            .iter()
                            .copied()
                            .filter(|&t| self.tets[t as usize].kept)
                            .collect();
                        let empty: Vec<u32> = star
                            .iter()
                            .copied()
                            .filter(|&t| !self.tets[t as usize].kept)
                            .collect();
                        let kc = components(&kept, v, &self.tets);
                        let ec = components(&empty, v, &self.tets);
                        let desc = |c: &Vec<u32>| {
                            c.iter()
                                .map(|&t| {
                                    let t = &self.tets[t as usize];
                                    format!("{}{:?}{:?}", t.slab, t.kind, t.fate)
                                })
                                .collect::<Vec<_>>()
                                .join(",")
                        };
                        eprintln!(
                            "  v{} lvl {} internal {} kept {:?} empty {:?}",
                            v,
                            self.vertex_level[v as usize],
                            self.vertex_internal[v as usize],
                            kc.iter().map(desc).collect::<Vec<_>>(),
                            ec.iter().map(desc).collect::<Vec<_>>()
                        );
                    }
                }
            }
            let mut changed = false;
            if forced || counts.rounds > 64 {
                forced = true;
                let mode = if bury {
                    EdgeMode::ForceAny
                } else {
                    EdgeMode::Force
                };
                for &(u, v) in &bad_edges {
                    if visit(u.min(v), u.max(v), bury) {
                        changed |= self.repair_edge(u, v, &vt, counts, mode);
                    }
                }
                if bad_edges.is_empty() {
                    for &v in &bad_vertices {
                        if visit(v, u32::MAX, bury) {
                            changed |= self.force_vertex(v, &vt, &mut removed_at, bury, counts);
                        }
                    }
                }
                if !changed {
                    if bury {
                        break;
                    }
                    // The last resort of the last resort: fills that bury a contour vertex;
                    // the reconstruction then refuses the lost vertex by name.
                    bury = true;
                }
                continue;
            }
            for &(u, v) in &bad_edges {
                changed |= self.repair_edge(u, v, &vt, counts, EdgeMode::Exact);
            }
            if bad_edges.is_empty() {
                for &v in &bad_vertices {
                    changed |= self.repair_vertex(v, &vt, counts);
                }
            }
            if !changed {
                // Steiner cones (module docs), one element at a time: each changes the stars.
                for &(u, v) in &bad_edges {
                    if self.steiner_cone(&[u, v], &mut vt, counts) {
                        changed = true;
                    }
                }
                for &v in &bad_vertices {
                    if self.steiner_cone(&[v], &mut vt, counts) {
                        changed = true;
                    }
                }
            }
            if !changed {
                for &(u, v) in &bad_edges {
                    changed |= self.repair_edge(u, v, &vt, counts, EdgeMode::Bridge);
                }
            }
            if !changed {
                forced = true;
            }
        }
        let bnd = self.boundary();
        let (e, v) = non_manifold(&bnd, self.positions.len());
        counts.unresolved = e.len() + v.len();
    }

    /// Last resort at a non-manifold vertex (module docs): the empty wedges of its star not open
    /// to the outside of the complex are filled, all but one if none is (the largest at a
    /// contour vertex, the one with the most external bases elsewhere); if the vertex is still
    /// pinched between solids, its fans but the largest are removed (once per vertex), or a
    /// chain joins them (`force_path_fill`), else the last wedges are filled. Bounded by the
    /// per-place visits of `repair`, so the forced phase ends.
    fn force_vertex(
        &mut self,
        v: u32,
        vt: &[Vec<u32>],
        removed_at: &mut HashSet<u32>,
        bury: bool,
        counts: &mut RepairCounts,
    ) -> bool {
        let star = &vt[v as usize];
        let hull_face = |t: u32| self.hull_face_at(t, v);
        let on_hull = star.iter().any(|&t| hull_face(t));
        let empty: Vec<u32> = star
            .iter()
            .copied()
            .filter(|&t| !self.tets[t as usize].kept)
            .collect();
        let (mut comps, mut open): (Vec<Vec<u32>>, Vec<Vec<u32>>) =
            components(&empty, v, &self.tets)
                .into_iter()
                .partition(|c| !c.iter().any(|&t| hull_face(t)));
        // The closed wedge to leave empty (when one must be) is the one whose filling would
        // add the most material outside the contours (tetrahedra with an external base), then
        // the largest: a crack reaching an internal point from the other level's notch stays,
        // a pocket of T12 beside it is filled.
        let external = |c: &Vec<u32>| {
            c.iter()
                .filter(|&&t| matches!(self.tets[t as usize].fate, Fate::External | Fate::Unmapped))
                .count()
        };
        if self.is_contour_vertex(v) {
            comps.sort_by_key(|c| std::cmp::Reverse(c.len()));
        } else {
            comps.sort_by_key(|c| std::cmp::Reverse((external(c), c.len())));
        }
        open.sort_by_key(|c| std::cmp::Reverse(c.len()));
        // A contour vertex must stay on the surface: one closed wedge stays empty. A vertex
        // that is not one (an internal point, a Steiner point) need not: with one closed wedge
        // it is filled, burying the vertex; with more, all but one are, as for a contour vertex.
        let skip = usize::from(!on_hull && (self.is_contour_vertex(v) || comps.len() > 1));
        // Candidate fills in order of preference; one that would bury a contour vertex inside
        // the solid (every tetrahedron around it kept) is passed over.
        let fill_first: Vec<u32> = comps.iter().skip(skip).flatten().copied().collect();
        if comps.len() > skip && self.force_fill(&fill_first, vt, bury, counts) {
            return true;
        }
        // Pinched between solids around one closed empty wedge: filling it would bury the
        // vertex, so the kept fans but the largest go instead (once per vertex), unless that
        // leaves a contour vertex with no kept tetrahedron. Otherwise the last closed empty
        // wedge is filled, then the wedges open to the outside but the largest, then that one.
        if (bury || !comps.is_empty() && removed_at.insert(v))
            && self.force_remove_fans(v, vt, counts)
        {
            return true;
        }
        // Still pinched between kept fans: the cheapest chain of eliminated tetrahedra around
        // `v` joining the smallest fan to another is filled (a bridge, not a whole wedge).
        if self.force_path_fill(v, vt, bury, counts) {
            return true;
        }
        let rest_open: Vec<u32> = open.iter().skip(1).flatten().copied().collect();
        let tries: [&[u32]; 3] = [
            comps.first().map_or(&[], |c| c.as_slice()),
            &rest_open,
            open.first().map_or(&[], |c| c.as_slice()),
        ];
        tries
            .iter()
            .any(|f| !f.is_empty() && self.force_fill(f, vt, bury, counts))
    }

    /// The tetrahedra across the three faces of tetrahedron `t` that contain its vertex `v`
    /// (neighbours in the link of `v`).
    fn link_neighbours(&self, t: u32, v: u32) -> impl Iterator<Item = u32> + '_ {
        let tv = self.tets[t as usize].v;
        let nb = self.nb[t as usize];
        (0..4)
            .filter(move |&j| tv[j] != v)
            .map(move |j| nb[j])
            .filter(|&o| o != NO_TET)
    }

    /// Forced bridge at a vertex `v` pinched between kept fans (module docs): the cheapest
    /// chain of eliminated tetrahedra of its star, consecutive ones sharing a face through `v`,
    /// from its smallest kept fan to another fan is filled, so the fans become one. A T12 or a
    /// Ti eliminated for a non-solid connection costs 1 (no level's material changes, or only
    /// inside a contour), any other Ti 4 (an external one adds material outside a contour), a
    /// tetrahedron eliminated by the 2DSS rule 16 (it joins a contour mapped to Φ). Passed over
    /// if it would bury a contour vertex (unless `bury`). Counted as a forced place.
    fn force_path_fill(
        &mut self,
        v: u32,
        vt: &[Vec<u32>],
        bury: bool,
        counts: &mut RepairCounts,
    ) -> bool {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let mut fans = self.kept_fans(v, vt);
        if fans.len() < 2 {
            return false;
        }
        fans.sort_by_key(|c| (c.len(), c.first().copied()));
        let dst: HashSet<u32> = fans[1..].iter().flatten().copied().collect();
        let cost = |t: u32| {
            let t = &self.tets[t as usize];
            if t.fate == Fate::Unmapped {
                16u32
            } else if t.kind == TetKind::T12 || t.fate == Fate::NonSolidConnection {
                1
            } else {
                4
            }
        };
        let mut dist: HashMap<u32, u32> = HashMap::default();
        let mut prev: HashMap<u32, u32> = HashMap::default();
        let mut heap = BinaryHeap::new();
        for &s in &fans[0] {
            for o in self.link_neighbours(s, v) {
                if !self.tets[o as usize].kept && dist.get(&o).is_none_or(|&d| cost(o) < d) {
                    dist.insert(o, cost(o));
                    heap.push(Reverse((cost(o), o)));
                }
            }
        }
        let mut end = None;
        while let Some(Reverse((d, t))) = heap.pop() {
            if dist.get(&t).is_some_and(|&b| d > b) {
                continue;
            }
            if self.link_neighbours(t, v).any(|o| dst.contains(&o)) {
                end = Some(t);
                break;
            }
            for o in self.link_neighbours(t, v) {
                if self.tets[o as usize].kept {
                    continue;
                }
                let nd = d + cost(o);
                if dist.get(&o).is_none_or(|&b| nd < b) {
                    dist.insert(o, nd);
                    prev.insert(o, t);
                    heap.push(Reverse((nd, o)));
                }
            }
        }
        let Some(mut t) = end else {
            return false;
        };
        let mut path = vec![t];
        while let Some(&p) = prev.get(&t) {
            path.push(p);
            t = p;
        }
        let done = self.force_fill(&path, vt, bury, counts);
        counts.forced_chains += usize::from(done);
        done
    }

    /// A forced fill of `fill` unless it buries a contour vertex (see `buries_contour_vertex`).
    fn force_fill(
        &mut self,
        fill: &[u32],
        vt: &[Vec<u32>],
        bury: bool,
        counts: &mut RepairCounts,
    ) -> bool {
        let set: HashSet<u32> = fill.iter().copied().collect();
        if !bury && self.buries_contour_vertex(&set, vt) {
            return false;
        }
        counts.forced_places += 1;
        for &t in fill {
            self.set_kept(t, true);
            counts.forced_fills += 1;
        }
        true
    }

    /// Whether keeping the tetrahedra `fill` too would leave a contour vertex of theirs with
    /// every tetrahedron around it kept and no face on the hull of the complex: inside the
    /// solid, off the surface.
    fn buries_contour_vertex(&self, fill: &HashSet<u32>, vt: &[Vec<u32>]) -> bool {
        fill.iter().any(|&t| {
            self.tets[t as usize].v.iter().any(|&w| {
                self.is_contour_vertex(w)
                    && vt[w as usize].iter().all(|&o| {
                        (self.tets[o as usize].kept || fill.contains(&o))
                            && !self.hull_face_at(o, w)
                    })
            })
        })
    }

    /// Whether vertex `w` is a contour vertex of a level (not an internal point, not a Steiner
    /// point): it must stay on the surface.
    fn is_contour_vertex(&self, w: u32) -> bool {
        (self.vertex_level[w as usize] as usize) < self.level_z.len()
            && !self.vertex_internal[w as usize]
    }

    /// A contour vertex in no kept tetrahedron whose star holds Ti tetrahedra eliminated for a
    /// non-solid connection (a thin part of a contour whose groups found no T12 on either
    /// side) would vanish from the surface: those Ti of the slab holding more of them are kept
    /// again ("keep the bases", §6.4, made solid). Their bases are internal, so the level's
    /// cross-section is unchanged; counted in `tetrahedra_filled`.
    fn keep_orphan_bases(&mut self, vt: &[Vec<u32>], counts: &mut RepairCounts) {
        for (w, star) in vt.iter().enumerate() {
            if !self.is_contour_vertex(w as u32) || star.iter().any(|&t| self.tets[t as usize].kept)
            {
                continue;
            }
            let fill: Vec<u32> = star
                .iter()
                .copied()
                .filter(|&t| self.fillable(t as usize))
                .collect();
            let Some(&first) = fill.first() else {
                continue;
            };
            let slab_a = self.tets[first as usize].slab;
            let (a, b): (Vec<u32>, Vec<u32>) = fill
                .into_iter()
                .partition(|&t| self.tets[t as usize].slab == slab_a);
            for t in if a.len() >= b.len() { a } else { b } {
                self.set_kept(t, true);
                self.tets[t as usize].repaired = true;
                counts.tetrahedra_filled += 1;
            }
        }
    }

    /// Whether removing the tetrahedra `drop` would leave a contour vertex of theirs in no
    /// kept tetrahedron (so off the surface: its contour would lose it).
    fn orphans_contour_vertex(&self, drop: &HashSet<u32>, vt: &[Vec<u32>]) -> bool {
        drop.iter().any(|&t| {
            self.tets[t as usize].v.iter().any(|&w| {
                self.is_contour_vertex(w)
                    && !vt[w as usize]
                        .iter()
                        .any(|&o| self.tets[o as usize].kept && !drop.contains(&o))
            })
        })
    }

    /// The kept fans of the star of `v`: its kept tetrahedra, face-connected around `v`.
    fn kept_fans(&self, v: u32, vt: &[Vec<u32>]) -> Vec<Vec<u32>> {
        let kept: Vec<u32> = vt[v as usize]
            .iter()
            .copied()
            .filter(|&t| self.tets[t as usize].kept)
            .collect();
        components(&kept, v, &self.tets)
    }

    /// Forced removal at a pinched vertex `v`: every kept fan of its star but the largest is
    /// eliminated, provided each contour vertex of those tetrahedra keeps a kept tetrahedron
    /// outside them (so it stays on the surface). Counted as a forced place.
    fn force_remove_fans(&mut self, v: u32, vt: &[Vec<u32>], counts: &mut RepairCounts) -> bool {
        let mut fans = self.kept_fans(v, vt);
        if fans.len() < 2 {
            return false;
        }
        fans.sort_by_key(|c| std::cmp::Reverse(c.len()));
        let drop: HashSet<u32> = fans[1..].iter().flatten().copied().collect();
        if self.orphans_contour_vertex(&drop, vt) {
            return false;
        }
        counts.forced_places += 1;
        for &t in &drop {
            self.set_kept(t, false);
            counts.forced_removals += 1;
        }
        true
    }

    /// How far the boundary of the kept tetrahedra is from manifold at the simplex `sigma` (a
    /// vertex, or an edge of two vertices); 0 when manifold there. For a vertex: the excess
    /// faces at its edges plus the number of extra fans; for an edge: its excess faces.
    fn badness_at(&self, sigma: &[u32], vt: &[Vec<u32>]) -> usize {
        let w = sigma[0];
        let mut fc: HashMap<[u32; 3], ([u32; 3], u32)> = HashMap::default();
        for &t in &vt[w as usize] {
            let t = &self.tets[t as usize];
            if !t.kept {
                continue;
            }
            for f in tet_faces(t.v) {
                if f.contains(&w) {
                    fc.entry(sorted(f)).or_insert((f, 0)).1 += 1;
                }
            }
        }
        let bnd: Vec<[u32; 3]> = fc.into_values().filter(|x| x.1 == 1).map(|x| x.0).collect();
        if sigma.len() == 2 {
            let n = bnd.iter().filter(|f| f.contains(&sigma[1])).count();
            return n.saturating_sub(2);
        }
        let (excess, fans) = fans_at(w, &bnd);
        excess + fans.saturating_sub(1)
    }

    /// Steiner cone at a level vertex or level edge `sigma` (module docs): its star in one
    /// adjacent slab is re-tetrahedralised as the cone from a new point `q` above (or below)
    /// it, inside the slab; every new tetrahedron inherits the state of the old one that owned
    /// its base face. Accepted only if every new tetrahedron is positively oriented (exact
    /// `orient3d` on the once-rounded `q`), `q` is manifold and `sigma` is nearer to manifold
    /// than before (a vertex touched from both slabs needs a cone on each side).
    fn steiner_cone(
        &mut self,
        sigma: &[u32],
        vt: &mut Vec<Vec<u32>>,
        counts: &mut RepairCounts,
    ) -> bool {
        let lv = self.vertex_level[sigma[0] as usize];
        let nlev = self.level_z.len() as u32;
        if sigma.iter().any(|&x| self.vertex_level[x as usize] != lv) || lv >= nlev {
            return false;
        }
        let base = {
            let p: Vec<Point3> = sigma.iter().map(|&x| self.positions[x as usize]).collect();
            let k = p.len() as f64;
            (
                p.iter().map(|a| a.x).sum::<f64>() / k,
                p.iter().map(|a| a.y).sum::<f64>() / k,
            )
        };
        let z = self.level_z[lv as usize];
        for (slab, other) in [(lv, lv + 1), (lv.wrapping_sub(1), lv.wrapping_sub(1))] {
            if other >= nlev || self.no_cone_slabs.contains(&slab) {
                continue;
            }
            let zo = self.level_z[other as usize];
            let star: Vec<u32> = vt[sigma[0] as usize]
                .iter()
                .copied()
                .filter(|&t| {
                    let t = &self.tets[t as usize];
                    t.slab == slab && sigma.iter().all(|x| t.v.contains(x))
                })
                .collect();
            if star.is_empty() {
                continue;
            }
            // The whole star, and the star without its empty wedges that reach the level at
            // sigma (the outside of the contour there): coning those too would pinch q between
            // the outside and whatever touched sigma from inside the slab.
            let on_level_face = |t: u32| {
                tet_faces(self.tets[t as usize].v).into_iter().any(|f| {
                    sigma.iter().all(|x| f.contains(x))
                        && f.iter().all(|&x| self.vertex_level[x as usize] == lv)
                })
            };
            let empty: Vec<u32> = star
                .iter()
                .copied()
                .filter(|&t| !self.tets[t as usize].kept)
                .collect();
            let outside: HashSet<u32> = components(&empty, sigma[0], &self.tets)
                .into_iter()
                .filter(|c| c.iter().any(|&t| on_level_face(t)))
                .flatten()
                .collect();
            let part: Vec<u32> = star
                .iter()
                .copied()
                .filter(|t| !outside.contains(t))
                .collect();
            let mut cands = vec![(star.clone(), false)];
            if !outside.is_empty() && !part.is_empty() {
                cands.push((part, true));
            }
            for (star, partial) in cands {
                if self.cone_candidate(sigma, &star, partial, base, z, zo, vt, counts) {
                    return true;
                }
            }
        }
        false
    }

    /// The boundary faces of the tetrahedra `star`, each oriented outward from (and paired
    /// with) the star tetrahedron owning it, sorted.
    fn star_shell(&self, star: &[u32]) -> Vec<([u32; 3], u32)> {
        let mut fc: HashMap<[u32; 3], ([u32; 3], u32, u32)> = HashMap::default();
        for &t in star {
            for f in tet_faces(self.tets[t as usize].v) {
                fc.entry(sorted(f)).or_insert((f, t, 0)).2 += 1;
            }
        }
        let mut shell: Vec<([u32; 3], u32)> = fc
            .into_values()
            .filter(|x| x.2 == 1)
            .map(|x| (x.0, x.1))
            .collect();
        shell.sort_unstable();
        shell
    }

    /// Whether `q` lies strictly on the inner side of every face of `shell` (exact `orient3d`):
    /// then the cone from `q` over the shell is a valid re-tetrahedralisation of the star.
    fn sees_shell(&self, shell: &[([u32; 3], u32)], q: Point3) -> bool {
        shell.iter().all(|(f, _)| {
            let p = f.map(|x| self.positions[x as usize]);
            orient3d(p[0], p[1], p[2], q) == Sign::Positive
        })
    }

    /// Appends the Steiner point `q` (a level number past the last level marks it) and returns
    /// its id.
    fn push_steiner(&mut self, q: Point3, vt: &mut Vec<Vec<u32>>) -> u32 {
        let qid = self.positions.len() as u32;
        self.positions.push(q);
        self.vertex_level.push(self.level_z.len() as u32 + qid);
        self.vertex_internal.push(false);
        vt.push(Vec::new());
        qid
    }

    /// One Steiner-cone attempt on the tetrahedra `star` (see `steiner_cone`): q straight above
    /// (below) sigma, or for a partial star towards the centroid of its vertices.
    #[allow(clippy::too_many_arguments)]
    fn cone_candidate(
        &mut self,
        sigma: &[u32],
        star: &[u32],
        partial: bool,
        base: (f64, f64),
        z: f64,
        zo: f64,
        vt: &mut Vec<Vec<u32>>,
        counts: &mut RepairCounts,
    ) -> bool {
        {
            let star: Vec<u32> = star.to_vec();
            let shell = self.star_shell(&star);
            if shell.len() < star.len() {
                return false;
            }
            let centroid = {
                let mut c = (0.0, 0.0, 0.0);
                let mut n = 0.0;
                for &t in &star {
                    for &x in &self.tets[t as usize].v {
                        let p = self.positions[x as usize];
                        c = (c.0 + p.x, c.1 + p.y, c.2 + p.z);
                        n += 1.0;
                    }
                }
                (c.0 / n, c.1 / n, c.2 / n)
            };
            let mut frac = 0.5;
            for _ in 0..24 {
                let q = if partial {
                    Point3::new(
                        base.0 + frac * (centroid.0 - base.0),
                        base.1 + frac * (centroid.1 - base.1),
                        z + frac * (centroid.2 - z),
                    )
                } else {
                    Point3::new(base.0, base.1, z + frac * (zo - z))
                };
                frac *= 0.5;
                if !(q.z != z && q.z != zo) {
                    break;
                }
                if !self.sees_shell(&shell, q) {
                    continue;
                }
                let before = self.badness_at(sigma, vt);
                let snapshot = (self.tets.len(), self.positions.len());
                let old: Vec<CTet> = star.iter().map(|&t| self.tets[t as usize]).collect();
                let qid = self.push_steiner(q, vt);
                let new: Vec<CTet> = shell
                    .iter()
                    .map(|&(f, owner)| CTet {
                        v: [f[0], f[1], f[2], qid],
                        ..self.tets[owner as usize]
                    })
                    .collect();
                self.replace_tets(&star, &new, vt);
                let (after, bq) = (self.badness_at(sigma, vt), self.badness_at(&[qid], vt));
                if after < before && bq == 0 {
                    counts.steiner_points += 1;
                    return true;
                }
                // Revert.
                let back: Vec<u32> = star.clone();
                let cur: Vec<u32> = self.replace_ids(snapshot.0, &star, new.len());
                self.restore(&cur, &back, &old, vt);
                self.positions.truncate(snapshot.1);
                self.vertex_level.truncate(snapshot.1);
                self.vertex_internal.truncate(snapshot.1);
                vt.truncate(snapshot.1);
                debug_assert_eq!(self.tets.len(), snapshot.0);
                break;
            }
        }
        false
    }

    /// The ids that `replace_tets` gave to `n` new tetrahedra replacing `old` when the complex
    /// had `len` tetrahedra: the old slots first, then appended ones.
    fn replace_ids(&self, len: usize, old: &[u32], n: usize) -> Vec<u32> {
        let mut ids: Vec<u32> = old.iter().copied().take(n).collect();
        ids.extend((len..len + n.saturating_sub(old.len())).map(|x| x as u32));
        ids
    }

    /// Replaces the tetrahedra `old` (ids) by `new` (reusing the old slots, appending the rest;
    /// requires `new.len() >= old.len()`), keeping `vt` and `faces` current. Returns the new ids.
    fn replace_tets(&mut self, old: &[u32], new: &[CTet], vt: &mut [Vec<u32>]) -> Vec<u32> {
        self.restructured = true;
        let len = self.tets.len();
        let ids = self.replace_ids(len, old, new.len());
        self.unlink(old, vt);
        for (k, t) in new.iter().enumerate() {
            let id = ids[k];
            if (id as usize) < self.tets.len() {
                self.tets[id as usize] = *t;
            } else {
                self.tets.push(*t);
                self.nb.push([NO_TET; 4]);
            }
        }
        self.link(&ids, vt);
        ids
    }

    /// Undoes `replace_tets`: the tetrahedra `cur` go, `old` comes back in the slots `back`.
    fn restore(&mut self, cur: &[u32], back: &[u32], old: &[CTet], vt: &mut [Vec<u32>]) {
        self.unlink(cur, vt);
        let keep = back.len();
        for (k, &id) in back.iter().enumerate() {
            self.tets[id as usize] = old[k];
        }
        let min_appended = cur.iter().skip(keep).copied().min();
        if let Some(m) = min_appended {
            self.tets.truncate(m as usize);
            self.nb.truncate(m as usize);
        }
        self.link(back, vt);
    }

    /// Takes the tetrahedra `ids` out of `vt` and of the face adjacency (their neighbours then
    /// see the hull there until `link` puts tetrahedra back).
    fn unlink(&mut self, ids: &[u32], vt: &mut [Vec<u32>]) {
        for &id in ids {
            let t = self.tets[id as usize];
            self.touched.extend(t.v);
            for &x in &t.v {
                // A tetrahedron is once in the star of each of its vertices; the order of what
                // stays is kept (finding and moving the tail is cheaper than `retain`'s pass
                // over a star that may hold most of a level's tetrahedra: island caps).
                if let Some(l) = vt.get_mut(x as usize)
                    && let Some(p) = l.iter().position(|&y| y == id)
                {
                    l.remove(p);
                    debug_assert!(!l[p..].contains(&id));
                }
            }
            for j in 0..4 {
                let o = self.nb[id as usize][j];
                if o != NO_TET {
                    let ov = self.tets[o as usize].v;
                    if let Some(k) = (0..4).find(|&k| !t.v.contains(&ov[k]))
                        && self.nb[o as usize][k] == id
                    {
                        self.nb[o as usize][k] = NO_TET;
                    }
                }
            }
            self.nb[id as usize] = [NO_TET; 4];
        }
    }

    /// Puts the tetrahedra `ids` (already stored) into `vt` and the face adjacency: the
    /// tetrahedron across each face is found in the star of one of its vertices.
    fn link(&mut self, ids: &[u32], vt: &mut [Vec<u32>]) {
        for &id in ids {
            for &x in &self.tets[id as usize].v {
                vt[x as usize].push(id);
            }
            self.touched.extend(self.tets[id as usize].v);
        }
        for &id in ids {
            let v = self.tets[id as usize].v;
            for j in 0..4 {
                let f: Vec<u32> = (0..4).filter(|&k| k != j).map(|k| v[k]).collect();
                let w = *f
                    .iter()
                    .min_by_key(|&&x| vt[x as usize].len())
                    .unwrap_or(&f[0]);
                let o = vt[w as usize].iter().copied().find(|&o| {
                    o != id && {
                        let ov = &self.tets[o as usize].v;
                        f.iter().all(|x| ov.contains(x))
                    }
                });
                match o {
                    Some(o) => {
                        self.nb[id as usize][j] = o;
                        let ov = self.tets[o as usize].v;
                        if let Some(k) = (0..4).find(|&k| !f.contains(&ov[k])) {
                            self.nb[o as usize][k] = id;
                        }
                    }
                    None => self.nb[id as usize][j] = NO_TET,
                }
            }
        }
    }

    /// Whether the face adjacency agrees with the tetrahedra (checked in debug builds after
    /// the repairs): every face shared by two tetrahedra links them, every other face is on
    /// the hull.
    pub fn adjacency_is_consistent(&self) -> bool {
        let mut m: HashMap<[u32; 3], Vec<(u32, usize)>> = HashMap::default();
        for (i, t) in self.tets.iter().enumerate() {
            for (f, j) in tet_faces(t.v).into_iter().zip(FACE_OPPOSITE) {
                m.entry(sorted(f)).or_default().push((i as u32, j));
            }
        }
        self.nb.len() == self.tets.len()
            && m.values().all(|l| match l.as_slice() {
                [(a, j)] => self.nb[*a as usize][*j] == NO_TET,
                [(a, j), (b, k)] => {
                    self.nb[*a as usize][*j] == *b && self.nb[*b as usize][*k] == *a
                }
                _ => false,
            })
    }

    fn repair_edge(
        &mut self,
        u: u32,
        v: u32,
        vt: &[Vec<u32>],
        counts: &mut RepairCounts,
        mode: EdgeMode,
    ) -> bool {
        // Tetrahedra around the edge, ordered through their faces containing it.
        let around: Vec<u32> = vt[u as usize]
            .iter()
            .copied()
            .filter(|&t| self.tets[t as usize].v.contains(&v))
            .collect();
        if around.is_empty() {
            return false;
        }
        let others = |t: u32| -> [u32; 2] {
            let mut o = [u32::MAX; 2];
            let mut k = 0;
            for &x in &self.tets[t as usize].v {
                if x != u && x != v && k < 2 {
                    o[k] = x;
                    k += 1;
                }
            }
            o
        };
        let mut by_third: HashMap<u32, Vec<u32>> = HashMap::default();
        for &t in &around {
            for x in others(t) {
                by_third.entry(x).or_default().push(t);
            }
        }
        // Start at a path end (a third vertex with one tetrahedron) if any.
        let start = around
            .iter()
            .copied()
            .find(|&t| others(t).iter().any(|x| by_third[x].len() == 1))
            .unwrap_or(around[0]);
        let mut order = vec![start];
        let mut seen: HashSet<u32> = HashSet::from_iter([start]);
        let mut cur = start;
        loop {
            let mut next = None;
            for x in others(cur) {
                for &t in &by_third[&x] {
                    if !seen.contains(&t) {
                        next = Some(t);
                    }
                }
            }
            match next {
                Some(t) => {
                    seen.insert(t);
                    order.push(t);
                    cur = t;
                }
                None => break,
            }
        }
        let cyclic = others(start).iter().all(|x| by_third[x].len() == 2);
        // Runs of equal `kept`.
        let n = order.len();
        let mut runs: Vec<(bool, Vec<u32>)> = Vec::new();
        for &t in &order {
            let k = self.tets[t as usize].kept;
            match runs.last_mut() {
                Some((rk, r)) if *rk == k => r.push(t),
                _ => runs.push((k, vec![t])),
            }
        }
        if cyclic && runs.len() > 1 && runs[0].0 == runs[runs.len() - 1].0 {
            let last = runs.pop().unwrap_or((false, Vec::new()));
            runs[0].1.extend(last.1);
        }
        let _ = n;
        let gaps: Vec<&Vec<u32>> = runs.iter().filter(|r| !r.0).map(|r| &r.1).collect();
        let solids: Vec<&Vec<u32>> = runs.iter().filter(|r| r.0).map(|r| &r.1).collect();
        // On a path the two outer sides are outside the complex: they count as one gap.
        let need_fill = if cyclic {
            gaps.len().saturating_sub(1)
        } else {
            gaps.len()
        };
        // Exact: fill fillable, else remove removable runs (both keep the level cross-sections
        // exact). Bridge: eliminated T12 may fill a gap too. Force: anything fills.
        let ok = |t: u32| match mode {
            EdgeMode::Exact => self.fillable(t as usize),
            EdgeMode::Bridge => self.fillable(t as usize) || self.bridgeable(t as usize),
            EdgeMode::Force | EdgeMode::ForceAny => true,
        };
        let mut fill_ok: Vec<&Vec<u32>> = gaps
            .iter()
            .copied()
            .filter(|g| g.iter().all(|&t| ok(t)))
            .collect();
        fill_ok.sort_by_key(|g| g.len());
        if fill_ok.len() >= need_fill && need_fill > 0 {
            let fill: Vec<u32> = fill_ok[..need_fill]
                .iter()
                .flat_map(|g| g.iter().copied())
                .collect();
            if mode == EdgeMode::Force || mode == EdgeMode::ForceAny {
                return self.force_fill(&fill, vt, mode == EdgeMode::ForceAny, counts);
            }
            for t in fill {
                if !self.fillable(t as usize) {
                    counts.t12_bridges += 1;
                }
                self.set_kept(t, true);
                self.tets[t as usize].repaired = true;
                counts.tetrahedra_filled += 1;
            }
            return true;
        }
        if mode == EdgeMode::Exact && solids.len() > 1 {
            let mut s: Vec<&Vec<u32>> = solids.clone();
            s.sort_by_key(|r| std::cmp::Reverse(r.len()));
            let drop: Vec<u32> = s[1..].iter().flat_map(|r| r.iter().copied()).collect();
            if self.removable_all(&drop, vt) {
                for t in drop {
                    self.set_kept(t, false);
                    self.tets[t as usize].repaired = true;
                    counts.tetrahedra_removed += 1;
                }
                return true;
            }
        }
        false
    }

    fn repair_vertex(&mut self, v: u32, vt: &[Vec<u32>], counts: &mut RepairCounts) -> bool {
        let star = &vt[v as usize];
        let kept: Vec<u32> = star
            .iter()
            .copied()
            .filter(|&t| self.tets[t as usize].kept)
            .collect();
        let comps = components(&kept, v, &self.tets);
        if comps.len() > 1 {
            let mut c = comps.clone();
            c.sort_by_key(|r| std::cmp::Reverse(r.len()));
            let drop: Vec<u32> = c[1..].iter().flat_map(|r| r.iter().copied()).collect();
            if self.removable_all(&drop, vt) {
                for t in drop {
                    self.set_kept(t, false);
                    self.tets[t as usize].repaired = true;
                    counts.tetrahedra_removed += 1;
                }
                return true;
            }
        }
        let fill: Vec<u32> = star
            .iter()
            .copied()
            .filter(|&t| self.fillable(t as usize))
            .collect();
        if !fill.is_empty() {
            for t in fill {
                self.set_kept(t, true);
                self.tets[t as usize].repaired = true;
                counts.tetrahedra_filled += 1;
            }
            return true;
        }
        false
    }

    /// Caps of isolated contours (module docs). `internal[l]` lists the internal Delone
    /// triangles of level `l` (global vertex ids, counter-clockwise). A face-connected region
    /// of them none of whose vertices is in a kept tetrahedron would vanish from the surface;
    /// it is closed instead by the pyramid from a Steiner apex `q` above (below) the region,
    /// inside the adjacent slab: the region's star in that slab is re-tetrahedralised as the
    /// cone from `q` (every new tetrahedron positively oriented, exact `orient3d` on the
    /// once-rounded `q`), and of the cone only the tetrahedra on the region's triangles are
    /// kept. Regions that are not discs (a cone over an annulus would be pinched at `q`) are
    /// left alone and counted in `island_caps_refused`.
    pub fn cap_islands(&mut self, internal: &[Vec<[u32; 3]>], counts: &mut RepairCounts) {
        // Fast path: no level vertex of an internal triangle without a kept tetrahedron.
        let (kept, _) = self.vertex_use();
        if !internal
            .iter()
            .flatten()
            .flatten()
            .any(|&w| !kept[w as usize])
        {
            return;
        }
        let mut vt = self.vertex_tets();
        let nlev = self.level_z.len() as u32;
        for (lv, tris) in internal.iter().enumerate() {
            let lv = lv as u32;
            for comp in triangle_components(tris) {
                let region: Vec<[u32; 3]> = comp.iter().map(|&k| tris[k]).collect();
                let mut verts: Vec<u32> = region.iter().flatten().copied().collect();
                verts.sort_unstable();
                verts.dedup();
                let touched = verts
                    .iter()
                    .any(|&w| vt[w as usize].iter().any(|&t| self.tets[t as usize].kept));
                if touched {
                    continue;
                }
                let mut edges: Vec<(u32, u32)> = region
                    .iter()
                    .flat_map(|f| {
                        (0..3).map(move |k| (f[k].min(f[(k + 1) % 3]), f[k].max(f[(k + 1) % 3])))
                    })
                    .collect();
                edges.sort_unstable();
                edges.dedup();
                let euler = verts.len() as i64 - edges.len() as i64 + region.len() as i64;
                let capped = euler == 1
                    && [(lv, lv + 1), (lv.wrapping_sub(1), lv.wrapping_sub(1))]
                        .into_iter()
                        .filter(|&(_, other)| other < nlev)
                        .any(|(slab, other)| {
                            self.cone_island(&region, &verts, lv, slab, other, &mut vt)
                        });
                if capped {
                    counts.island_caps += 1;
                } else {
                    counts.island_caps_refused += 1;
                }
            }
        }
    }

    /// One island cap (see `cap_islands`) in slab `slab` towards level `other`.
    #[allow(clippy::too_many_arguments)]
    fn cone_island(
        &mut self,
        region: &[[u32; 3]],
        verts: &[u32],
        lv: u32,
        slab: u32,
        other: u32,
        vt: &mut Vec<Vec<u32>>,
    ) -> bool {
        let base: HashSet<[u32; 3]> = region.iter().map(|&f| sorted(f)).collect();
        let star = self.star_of(verts, Some(slab), vt);
        if star.is_empty() {
            return false;
        }
        // The cone replaces the tetrahedra on the region's triangles alone first (a smaller set,
        // more often star-shaped from a point just above the region), then the whole star of
        // its vertices.
        let on_region: Vec<u32> = star
            .iter()
            .copied()
            .filter(|&t| {
                tet_faces(self.tets[t as usize].v)
                    .iter()
                    .any(|&f| base.contains(&sorted(f)))
            })
            .collect();
        // Where q may stand: above the region's vertex centroid, else above the centroid of
        // one of its largest triangles (the vertex centroid of a thin, curved region may lie
        // outside it).
        let mut xy = vec![{
            let k = verts.len() as f64;
            let sx: f64 = verts.iter().map(|&w| self.positions[w as usize].x).sum();
            let sy: f64 = verts.iter().map(|&w| self.positions[w as usize].y).sum();
            (sx / k, sy / k)
        }];
        let mut tris: Vec<(f64, (f64, f64))> = base
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|w| self.positions[w as usize]);
                let area = ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)).abs();
                (area, ((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0))
            })
            .collect();
        tris.sort_by(|p, q| {
            q.0.total_cmp(&p.0)
                .then(p.1.0.total_cmp(&q.1.0))
                .then(p.1.1.total_cmp(&q.1.1))
        });
        xy.extend(tris.iter().take(8).map(|t| t.1));
        let (z, zo) = (self.level_z[lv as usize], self.level_z[other as usize]);
        let mut sets: Vec<&[u32]> = Vec::with_capacity(2);
        if on_region.len() == region.len() {
            sets.push(&on_region);
        }
        sets.push(&star);
        for set in sets {
            let shell = self.star_shell(set);
            for &(cx, cy) in &xy {
                if self.cone_island_at(set, &shell, &base, cx, cy, z, zo, lv, slab, vt) {
                    return true;
                }
            }
        }
        false
    }

    /// The island cap from an apex above `(cx, cy)` at ½, ¼, … of the slab's height, the
    /// first that sees the whole `shell` of `star`: the tetrahedra `star` are replaced by the
    /// cone from it over their boundary (see `cone_island`).
    #[allow(clippy::too_many_arguments)]
    fn cone_island_at(
        &mut self,
        star: &[u32],
        shell: &[([u32; 3], u32)],
        base: &HashSet<[u32; 3]>,
        cx: f64,
        cy: f64,
        z: f64,
        zo: f64,
        lv: u32,
        slab: u32,
        vt: &mut Vec<Vec<u32>>,
    ) -> bool {
        let mut frac = 0.5;
        for _ in 0..24 {
            let q = Point3::new(cx, cy, z + frac * (zo - z));
            frac *= 0.5;
            if !(q.z != z && q.z != zo) {
                return false;
            }
            if !self.sees_shell(shell, q) {
                continue;
            }
            let qid = self.push_steiner(q, vt);
            let kind = if slab == lv { TetKind::T1 } else { TetKind::T2 };
            let new: Vec<CTet> = shell
                .iter()
                .map(|&(f, owner)| {
                    let cap = base.contains(&sorted(f));
                    let o = self.tets[owner as usize];
                    CTet {
                        v: [f[0], f[1], f[2], qid],
                        kind: if cap { kind } else { o.kind },
                        fate: if cap { Fate::Kept } else { o.fate },
                        slab,
                        kept: cap,
                        repaired: true,
                    }
                })
                .collect();
            self.swap_tets(star, &new, vt);
            return true;
        }
        false
    }

    /// Replaces the tetrahedra `old` (ids) by `new`, any number: the old slots are reused,
    /// the rest appended, or the unused old slots filled from the end of the list (ids of the
    /// moved tetrahedra change; `vt` and `faces` are kept current).
    fn swap_tets(&mut self, old: &[u32], new: &[CTet], vt: &mut [Vec<u32>]) {
        self.restructured = true;
        if new.len() >= old.len() {
            self.replace_tets(old, new, vt);
            return;
        }
        self.unlink(old, vt);
        let (used, spare) = old.split_at(new.len());
        for (k, &id) in used.iter().enumerate() {
            self.tets[id as usize] = new[k];
        }
        self.link(used, vt);
        let mut spare: Vec<u32> = spare.to_vec();
        spare.sort_unstable_by(|a, b| b.cmp(a));
        for s in spare {
            let last = self.tets.len() as u32 - 1;
            if s != last {
                self.unlink(&[last], vt);
                self.tets[s as usize] = self.tets[last as usize];
                self.tets.pop();
                self.nb.pop();
                self.link(&[s], vt);
            } else {
                self.tets.pop();
                self.nb.pop();
            }
        }
    }

    /// The tetrahedra through any of `verts` (their stars in `vt`), of slab `slab` only if
    /// given, sorted, each once.
    fn star_of(&self, verts: &[u32], slab: Option<u32>, vt: &[Vec<u32>]) -> Vec<u32> {
        let mut star: Vec<u32> = verts
            .iter()
            .flat_map(|&w| vt[w as usize].iter().copied())
            .filter(|&t| slab.is_none_or(|s| self.tets[t as usize].slab == s))
            .collect();
        star.sort_unstable();
        star.dedup();
        star
    }

    /// Lifting of internal points (module docs): what `raise_internal_points` left, moved.
    pub fn lift_internal_points(&mut self, counts: &mut RepairCounts) {
        let vt = self.internal_stars();
        for (g, target, _) in self.lift_groups(&vt) {
            // The group together, else each member alone.
            let moved = if self.lift_group(&g, target, &vt) {
                g.len()
            } else if g.len() > 1 {
                g.iter()
                    .filter(|&&p| self.lift_group(&[p], target, &vt))
                    .count()
            } else {
                0
            };
            counts.lifted_points += moved;
            counts.lifting_refused += g.len() - moved;
        }
    }

    /// The stars of the internal points (the tetrahedra through each; empty for the other
    /// vertices), in one pass, no global face map.
    fn internal_stars(&self) -> Vec<Vec<u32>> {
        use rayon::prelude::*;
        let pairs: Vec<(u32, u32)> = self
            .tets
            .par_iter()
            .enumerate()
            .flat_map_iter(|(i, t)| {
                t.v.into_iter()
                    .filter(|&x| self.vertex_internal[x as usize])
                    .map(move |x| (x, i as u32))
            })
            .collect();
        let mut vt: Vec<Vec<u32>> = vec![Vec::new(); self.positions.len()];
        for (x, i) in pairs {
            vt[x as usize].push(i);
        }
        vt
    }

    /// The internal points to take off their level (module docs, Lifting), in groups that move
    /// together, sorted: each with its target height (a slab's mid-plane) and whether it is a
    /// *crack* (the eliminated tetrahedra of its stars lie on one side of the level only)
    /// rather than a flat saddle. `vt`: `internal_stars`.
    fn lift_groups(&self, vt: &[Vec<u32>]) -> Vec<(Vec<u32>, f64, bool)> {
        let nlev = self.level_z.len() as u32;
        // The points to move: id -> (target height, candidate index, crack).
        let mut cand: HashMap<u32, (f64, usize, bool)> = HashMap::default();
        for (p, star) in vt.iter().enumerate() {
            if !self.vertex_internal[p] || star.is_empty() {
                continue;
            }
            let mut at: HashMap<[u32; 3], ([u32; 3], u32)> = HashMap::default();
            for &t in star {
                let t = &self.tets[t as usize];
                if !t.kept {
                    continue;
                }
                for f in tet_faces(t.v) {
                    if f.contains(&(p as u32)) {
                        at.entry(sorted(f)).or_insert((f, 0)).1 += 1;
                    }
                }
            }
            let bnd_p: Vec<[u32; 3]> = at.into_values().filter(|x| x.1 == 1).map(|x| x.0).collect();
            if bnd_p.is_empty() {
                continue;
            }
            let lvl = self.vertex_level[p];
            if lvl >= nlev {
                continue;
            }
            let z = self.level_z[lvl as usize];
            let flat = bnd_p
                .iter()
                .all(|f| f.iter().all(|&x| self.positions[x as usize].z == z));
            let side = |above: bool, kept: bool| {
                star.iter().any(|&t| {
                    let t = &self.tets[t as usize];
                    t.kept == kept && (t.slab == lvl) == above
                })
            };
            let (above_kept, below_kept) = (side(true, true), side(false, true));
            let (above_empty, below_empty) = (side(true, false), side(false, false));
            let up = lvl + 1 < nlev;
            let down = lvl > 0;
            // Into the one side holding eliminated tetrahedra of its star (a crack from a notch
            // of the other level reaching the point, or the floor of a cavity): the crack ends
            // before the level, which the other side covers. Else a flat saddle goes to the
            // side that is entirely eliminated.
            let (into_up, crack) = match (above_empty, below_empty) {
                (true, false) => (Some(true), true),
                (false, true) => (Some(false), true),
                _ if flat => match (above_kept, below_kept) {
                    (false, true) => (Some(true), false),
                    (true, false) => (Some(false), false),
                    _ => (None, false),
                },
                _ => (None, false),
            };
            let target = match into_up {
                Some(true) if up => 0.5 * (z + self.level_z[lvl as usize + 1]),
                Some(false) if down => 0.5 * (z + self.level_z[lvl as usize - 1]),
                _ => continue,
            };
            cand.insert(p as u32, (target, cand.len(), crack));
        }
        // Candidates joined by an edge on their level that go the same way move together: the
        // circumcentres of (nearly) co-circular triangles, a hair apart, would otherwise each
        // flip the slivers between them.
        let mut parent: Vec<usize> = (0..cand.len()).collect();
        for (&p, &(target, i, crack)) in &cand {
            for &t in &vt[p as usize] {
                for &x in &self.tets[t as usize].v {
                    if let Some(&(tx, j, cx)) = cand.get(&x)
                        && tx == target
                        && cx == crack
                        && self.vertex_level[x as usize] == self.vertex_level[p as usize]
                    {
                        let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                        parent[ri] = rj;
                    }
                }
            }
        }
        let mut groups: HashMap<usize, Vec<u32>> = HashMap::default();
        for (&p, &(_, i, _)) in &cand {
            groups.entry(find(&mut parent, i)).or_default().push(p);
        }
        let mut groups: Vec<(Vec<u32>, f64, bool)> = groups
            .into_values()
            .map(|mut g| {
                g.sort_unstable();
                let (t, _, c) = cand[&g[0]];
                (g, t, c)
            })
            .collect();
        groups.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        groups
    }

    /// Raising of internal points (module docs, Lifting), before the repairs: the branching
    /// saddles and hole floors (`saddles`) among the cracks of `lift_groups` on a capped level (the first or
    /// last of a run of levels: no tetrahedron on the other side of the points). Each point `p` stays on its level and
    /// a copy `q` straight above (below) it, at the mid-plane or ½, ¼, … (down to 2⁻¹⁰) of the
    /// way, takes its place in the slab of the crack; the space between the level and the
    /// raised copies is filled by tetrahedra on the level triangles at the points
    /// (`raise_group`), kept (module docs). The level's triangles do not change, its
    /// cross-section keeps (or gets back) the material at the points, and the crack now ends
    /// at the copies: on a capped level (a branching's saddle reaching the first or last level) the
    /// cap stays flat, which moving the point would dent.
    pub fn raise_internal_points(&mut self, counts: &mut RepairCounts) {
        if self.saddles.is_empty() {
            return;
        }
        let stars = self.internal_stars();
        // Cracks on a capped level: every tetrahedron at the points is in the crack's slab.
        let capped = |g: &[u32], target: f64| {
            let lvl = self.vertex_level[g[0] as usize];
            let slab = if target > self.level_z[lvl as usize] {
                lvl
            } else {
                lvl.wrapping_sub(1)
            };
            g.iter().all(|&p| {
                stars[p as usize]
                    .iter()
                    .all(|&t| self.tets[t as usize].slab == slab)
            })
        };
        let saddle = |p: &u32| self.saddles.binary_search(p).is_ok();
        let groups: Vec<(Vec<u32>, f64, bool)> = self
            .lift_groups(&stars)
            .into_iter()
            .filter(|(g, target, crack)| *crack && capped(g, *target))
            .map(|(g, t, c)| (g.into_iter().filter(saddle).collect::<Vec<u32>>(), t, c))
            .filter(|(g, ..)| !g.is_empty())
            .collect();
        if groups.is_empty() {
            return;
        }
        // The stars of every vertex of the tetrahedra through the points (what `replace_tets`
        // updates and searches for face neighbours).
        let mut near = vec![false; self.positions.len()];
        for (g, ..) in &groups {
            for &p in g {
                for &t in &stars[p as usize] {
                    for &x in &self.tets[t as usize].v {
                        near[x as usize] = true;
                    }
                }
            }
        }
        drop(stars);
        let mut vt: Vec<Vec<u32>> = vec![Vec::new(); self.positions.len()];
        for (i, t) in self.tets.iter().enumerate() {
            for &x in &t.v {
                if near[x as usize] {
                    vt[x as usize].push(i as u32);
                }
            }
        }
        for (g, target, _) in groups {
            let raised = if self.raise_group(&g, target, &mut vt) {
                g.len()
            } else if g.len() > 1 {
                g.iter()
                    .filter(|&&p| self.raise_group(&[p], target, &mut vt))
                    .count()
            } else {
                0
            };
            counts.raised_points += raised;
        }
    }

    /// Raises the points `g` (one level's) towards `target` (see `raise_internal_points`):
    /// `false`, and nothing changed, when no height gives positively oriented tetrahedra.
    fn raise_group(&mut self, g: &[u32], target: f64, vt: &mut Vec<Vec<u32>>) -> bool {
        let lvl = self.vertex_level[g[0] as usize];
        let z = self.level_z[lvl as usize];
        let slab = if target > z {
            lvl
        } else {
            lvl.saturating_sub(1)
        };
        let star = self.star_of(g, Some(slab), vt);
        // The level triangles at the points: the bases (on this level) of the star's Ti.
        let on_level = |x: u32| self.vertex_level[x as usize] == lvl;
        let bases: Vec<([u32; 3], u32)> = star
            .iter()
            .filter_map(|&t| {
                let tt = &self.tets[t as usize];
                (tt.kind != TetKind::T12)
                    .then(|| {
                        tet_faces(tt.v)
                            .into_iter()
                            .find(|f| f.iter().all(|&x| on_level(x)))
                    })
                    .flatten()
                    .map(|f| (f, t))
            })
            .collect();
        let positive = |p: [Point3; 4]| orient3d(p[0], p[1], p[2], p[3]);
        for frac in (0..11).map(|k| 0.5f64.powi(k)) {
            let nz = z + frac * (target - z);
            if nz == z {
                break;
            }
            let copy = |x: u32| g.binary_search(&x).ok();
            let pos = |x: u32, lifted: bool| {
                let p = self.positions[x as usize];
                if lifted { Point3::new(p.x, p.y, nz) } else { p }
            };
            // The star with the points replaced by their copies.
            let ok_star = star.iter().all(|&t| {
                let v = self.tets[t as usize].v;
                positive(v.map(|x| pos(x, copy(x).is_some()))) == Sign::Positive
            });
            if !ok_star {
                continue;
            }
            // The fillers: per base triangle, the prism between it and its raised copy, split
            // by the vertex ids (the diagonal of each vertical quad from the lower end of its
            // smaller vertex to the upper end of the larger one, so that neighbouring prisms
            // agree); tetrahedra with a vertex twice (a vertex not raised) dropped.
            // (vertex, raised) pairs; a vertex not in `g` is never raised.
            let mut fillers: Vec<([(u32, bool); 4], u32)> = Vec::new();
            for &(f, owner) in &bases {
                let mut s = f;
                s.sort_unstable();
                let [a, b, c] = s;
                let up = |x: u32| (x, copy(x).is_some());
                let low = |x: u32| (x, false);
                for tet in [
                    [low(a), low(b), low(c), up(c)],
                    [low(a), low(b), up(b), up(c)],
                    [low(a), up(a), up(b), up(c)],
                ] {
                    let distinct = (0..4).all(|i| (i + 1..4).all(|j| tet[i] != tet[j]));
                    if distinct {
                        fillers.push((tet, owner));
                    }
                }
            }
            let mut new_fill: Vec<([(u32, bool); 4], u32)> = Vec::with_capacity(fillers.len());
            let mut ok = true;
            for (mut tet, owner) in fillers {
                match positive(tet.map(|(x, l)| pos(x, l))) {
                    Sign::Positive => {}
                    Sign::Negative => tet.swap(0, 1),
                    Sign::Zero => {
                        ok = false;
                        break;
                    }
                }
                new_fill.push((tet, owner));
            }
            if !ok {
                continue;
            }
            // Apply: the copies, the star renumbered, the fillers.
            let raised: Vec<Point3> = g.iter().map(|&p| pos(p, true)).collect();
            let ids: Vec<u32> = raised
                .into_iter()
                .map(|q| self.push_steiner(q, vt))
                .collect();
            let id = |(x, l): (u32, bool)| if l { ids[copy(x).unwrap_or(0)] } else { x };
            let mut new: Vec<CTet> = star
                .iter()
                .map(|&t| {
                    let old = self.tets[t as usize];
                    CTet {
                        v: old.v.map(|x| id((x, copy(x).is_some()))),
                        ..old
                    }
                })
                .collect();
            // Kept: a level triangle at an internal point is inside the contours, and on a
            // capped level nothing else covers it (its tetrahedron eliminated, the crack came
            // through the cap there).
            new.extend(new_fill.iter().map(|&(tet, owner)| CTet {
                v: tet.map(id),
                kept: true,
                fate: Fate::Kept,
                ..self.tets[owner as usize]
            }));
            self.replace_tets(&star, &new, vt);
            return true;
        }
        false
    }

    /// Moves the points `g` (one level's, stars in `vt`) vertically to `target`, or ½, ¼, … (down
    /// to 2⁻¹⁰) of the way, the first position where every tetrahedron of their stars is
    /// positively oriented (exact `orient3d`); leaves them where they were if there is none.
    fn lift_group(&mut self, g: &[u32], target: f64, vt: &[Vec<u32>]) -> bool {
        let z = self.positions[g[0] as usize].z;
        let old: Vec<Point3> = g.iter().map(|&p| self.positions[p as usize]).collect();
        let star = self.star_of(g, None, vt);
        for frac in (0..11).map(|k| 0.5f64.powi(k)) {
            let nz = z + frac * (target - z);
            for (&p, o) in g.iter().zip(&old) {
                self.positions[p as usize] = Point3::new(o.x, o.y, nz);
            }
            let ok = star.iter().all(|&t| {
                let v = self.tets[t as usize].v.map(|x| self.positions[x as usize]);
                orient3d(v[0], v[1], v[2], v[3]) == Sign::Positive
            });
            if ok {
                return true;
            }
        }
        for (&p, o) in g.iter().zip(&old) {
            self.positions[p as usize] = *o;
        }
        false
    }
}

/// Union–find root with path halving (the disjoint sets of the fan and component searches).
fn find(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

/// The fans at vertex `v` of `faces` (all containing `v`): faces are linked through their
/// shared edges (v, x). Returns the excess faces over two summed over those edges, and the
/// number of fans.
fn fans_at(v: u32, faces: &[[u32; 3]]) -> (usize, usize) {
    let mut by_other: HashMap<u32, Vec<usize>> = HashMap::default();
    for (k, f) in faces.iter().enumerate() {
        for &x in f {
            if x != v {
                by_other.entry(x).or_default().push(k);
            }
        }
    }
    let excess: usize = by_other.values().map(|l| l.len().saturating_sub(2)).sum();
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    for l in by_other.values() {
        for w in l.windows(2) {
            let (a, b) = (find(&mut parent, w[0]), find(&mut parent, w[1]));
            parent[a] = b;
        }
    }
    let fans = (0..faces.len())
        .filter(|&k| find(&mut parent, k) == k)
        .count();
    (excess, fans)
}

/// Edge-connected components of a set of triangles (indices into `tris`).
fn triangle_components(tris: &[[u32; 3]]) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..tris.len()).collect();
    let mut by_edge: HashMap<(u32, u32), usize> =
        HashMap::with_capacity_and_hasher(tris.len() * 2, Default::default());
    for (i, f) in tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            match by_edge.entry((a.min(b), a.max(b))) {
                std::collections::hash_map::Entry::Occupied(e) => {
                    let (x, y) = (find(&mut parent, i), find(&mut parent, *e.get()));
                    parent[x] = y;
                }
                std::collections::hash_map::Entry::Vacant(e) => {
                    e.insert(i);
                }
            }
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::default();
    for i in 0..tris.len() {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    let mut out: Vec<Vec<usize>> = groups.into_values().collect();
    out.sort();
    out
}

/// Face-connected components (through faces containing `v`) of the tetrahedra `set`.
fn components(set: &[u32], v: u32, tets: &[CTet]) -> Vec<Vec<u32>> {
    let mut by_face: HashMap<[u32; 3], Vec<usize>> = HashMap::default();
    for (k, &t) in set.iter().enumerate() {
        for f in tet_faces(tets[t as usize].v) {
            if f.contains(&v) {
                by_face.entry(sorted(f)).or_default().push(k);
            }
        }
    }
    let mut parent: Vec<usize> = (0..set.len()).collect();
    for l in by_face.values() {
        if l.len() == 2 {
            let (a, b) = (find(&mut parent, l[0]), find(&mut parent, l[1]));
            parent[a] = b;
        }
    }
    let mut groups: HashMap<usize, Vec<u32>> = HashMap::default();
    for (k, &t) in set.iter().enumerate() {
        let r = find(&mut parent, k);
        groups.entry(r).or_default().push(t);
    }
    let mut out: Vec<Vec<u32>> = groups.into_values().collect();
    out.sort();
    out
}

/// Non-manifold edges (more than two faces) and vertices (more than one fan) of a closed
/// triangle set.
pub fn non_manifold(faces: &[[u32; 3]], nv: usize) -> (Vec<(u32, u32)>, Vec<u32>) {
    use rayon::prelude::*;
    // Edges in more than two faces: sorted undirected edges, runs longer than two.
    let mut edges: Vec<(u32, u32)> = faces
        .par_iter()
        .flat_map_iter(|f| {
            (0..3).map(move |i| {
                let (a, b) = (f[i], f[(i + 1) % 3]);
                (a.min(b), a.max(b))
            })
        })
        .collect();
    edges.par_sort_unstable();
    // (In order: the runs of a sorted list.)
    let bad_edges: Vec<(u32, u32)> = edges
        .chunk_by(|x, y| x == y)
        .filter(|run| run.len() > 2)
        .map(|run| run[0])
        .collect();
    drop(edges);
    // Fans: around v, faces are linked through shared edges at v (the faces at each vertex in
    // one flat array, indexed by vertex).
    let mut start = vec![0usize; nv + 1];
    for f in faces {
        for &x in f {
            start[x as usize + 1] += 1;
        }
    }
    for v in 0..nv {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut at_vertex = vec![0u32; start[nv]];
    for (i, f) in faces.iter().enumerate() {
        for &x in f {
            at_vertex[fill[x as usize]] = i as u32;
            fill[x as usize] += 1;
        }
    }
    drop(fill);
    let bad_vertices: Vec<u32> = (0..nv as u32)
        .into_par_iter()
        .with_min_len(1 << 12)
        .filter(|&v| {
            let fl = &at_vertex[start[v as usize]..start[v as usize + 1]];
            if fl.len() < 3 {
                return false;
            }
            let at: Vec<[u32; 3]> = fl.iter().map(|&fi| faces[fi as usize]).collect();
            fans_at(v, &at).1 > 1
        })
        .collect();
    (bad_edges, bad_vertices)
}

/// Compacts a face set into a mesh (only the used vertices, in id order).
pub fn to_mesh(positions: &[Point3], faces: &[[u32; 3]]) -> TriMesh {
    let mut map = vec![u32::MAX; positions.len()];
    let mut vertices = Vec::new();
    let mut triangles = Vec::with_capacity(faces.len());
    let mut used: Vec<u32> = faces.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    for v in used {
        map[v as usize] = vertices.len() as u32;
        vertices.push(positions[v as usize]);
    }
    for f in faces {
        triangles.push(f.map(|x| map[x as usize]));
    }
    TriMesh {
        vertices,
        triangles,
    }
}

/// Per-shell statistics.
#[derive(Clone, Debug, Default, serde::Serialize, PartialEq)]
pub struct ShellInfo {
    pub faces: usize,
    pub vertices: usize,
    pub edges: usize,
    pub genus: i64,
    /// Signed volume (f64, reported only): positive for an outer shell, negative for the
    /// inward-facing shell of a cavity.
    pub volume: f64,
}

/// The shells of a checked mesh (its components, as the mesh check counted them: for a
/// closed 2-manifold mesh the vertex-connected components are the edge-connected ones), largest
/// first, each with its genus from Euler's relation (V − E + F = 2 − 2g).
pub fn shells(report: &crate::mesh::MeshReport) -> Vec<ShellInfo> {
    let mut out: Vec<ShellInfo> = report
        .components
        .iter()
        .map(|c| ShellInfo {
            faces: c.faces,
            vertices: c.vertices,
            edges: c.edges,
            genus: (2 - c.euler_characteristic) / 2,
            volume: c.signed_volume,
        })
        .collect();
    out.sort_by_key(|o| std::cmp::Reverse(o.faces));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference: edge counts in an ordered map, each vertex's faces by a full scan.
    fn brute(faces: &[[u32; 3]], nv: usize) -> (Vec<(u32, u32)>, Vec<u32>) {
        let mut ec = std::collections::BTreeMap::new();
        for f in faces {
            for i in 0..3 {
                let (a, b) = (f[i], f[(i + 1) % 3]);
                *ec.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let e = ec.into_iter().filter(|x| x.1 > 2).map(|x| x.0).collect();
        let v = (0..nv as u32)
            .filter(|&v| {
                let at: Vec<[u32; 3]> = faces.iter().filter(|f| f.contains(&v)).copied().collect();
                at.len() >= 3 && fans_at(v, &at).1 > 1
            })
            .collect();
        (e, v)
    }

    fn tet_surface(o: u32) -> Vec<[u32; 3]> {
        let [a, b, c, d] = [o, o + 1, o + 2, o + 3];
        vec![[a, c, b], [a, b, d], [b, c, d], [a, d, c]]
    }

    #[test]
    fn non_manifold_finds_pinched_vertices_and_edges_of_three_faces() {
        // Two tetrahedra sharing vertex 0 (ids 0..4 and 0, 4, 5, 6).
        let mut faces = tet_surface(0);
        faces.extend(
            tet_surface(3)
                .into_iter()
                .map(|f| f.map(|x| if x == 3 { 0 } else { x })),
        );
        assert_eq!(non_manifold(&faces, 7), (vec![], vec![0]));
        // A third face on edge (0, 1).
        faces.push([0, 1, 6]);
        let got = non_manifold(&faces, 7);
        assert_eq!(got.0, vec![(0, 1), (0, 6)]);
        assert_eq!(got, brute(&faces, 7));
        assert_eq!(non_manifold(&tet_surface(0), 4), (vec![], vec![]));
    }

    #[test]
    fn non_manifold_equals_the_reference_on_random_face_sets() {
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = |n: u32| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % n as u64) as u32
        };
        for round in 0..200 {
            let nv = 4 + round % 12;
            let faces: Vec<[u32; 3]> = (0..1 + round % 40)
                .filter_map(|_| {
                    let f = [next(nv), next(nv), next(nv)];
                    (f[0] != f[1] && f[1] != f[2] && f[0] != f[2]).then_some(f)
                })
                .collect();
            assert_eq!(
                non_manifold(&faces, nv as usize),
                brute(&faces, nv as usize),
                "{faces:?}"
            );
        }
    }
}
