//! Checks shared by the PSM tests.

#![allow(dead_code)]

use delone::contour::ContourStack;
use delone::predicates::{Point2, Point3};
use delone::psm::Reconstruction;
use delone::psm::level::point_in_polygon;
use std::collections::{HashMap, HashSet};

/// Bit patterns with −0 read as +0 (the same point).
fn key(p: Point3) -> (u64, u64, u64) {
    (
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    )
}

/// The shells' genera, sorted, are `want` (sorted).
pub fn assert_genus(r: &Reconstruction, want: &[i64]) {
    let mut got: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    got.sort_unstable();
    let mut w = want.to_vec();
    w.sort_unstable();
    assert_eq!(got, w, "shell genera; stats: {:?}", r.stats.shells);
    assert_slab_handles_within_genus(r);
}

/// The handles counted inside single slabs (`stats.slab_handles`) are some of the surface's
/// handles: their sum is at most the shells' total genus (gluing the slabs' pieces along the
/// contours can only add handles, see `psm::topology`).
pub fn assert_slab_handles_within_genus(r: &Reconstruction) {
    let handles: usize = r.stats.slab_handles.iter().map(|s| s.handles).sum();
    let genus: i64 = r.stats.shells.iter().map(|s| s.genus).sum();
    assert!(
        handles as i64 <= genus,
        "{handles} slab handles > genus {genus}: {:?}",
        r.stats.slab_handles
    );
}

/// What `cross_section_defects` finds against the input cross-sections.
#[derive(Debug, Default)]
pub struct Defects {
    /// Input contour vertices that are not mesh vertices.
    pub vertices_missing: Vec<String>,
    /// Refined contour edges that are not mesh edges.
    pub contour_edges_missing: Vec<String>,
    /// Other mesh edges on an input plane whose midpoint is not inside the material.
    pub edges_outside: Vec<String>,
    /// Mesh vertices on an input plane that are not vertices of its refined contours (the
    /// internal points left on their level), but for those inside a cap (on the first or last
    /// level of a run of levels with contours, every face at them on the plane).
    pub points_on_levels: Vec<String>,
    /// Levels with any of the above (but lost input vertices).
    pub levels_affected: usize,
}

/// The mesh against the input cross-sections, found independently of the library's own count
/// (`stats.cross_sections`, combinatorial): mesh vertices matched by coordinates, "inside" by
/// the parity of `point_in_polygon` at the edge's midpoint (f64).
pub fn cross_section_defects(stack: &ContourStack, r: &Reconstruction) -> Defects {
    let mesh = &r.mesh;
    let mut d = Defects::default();
    let index: HashMap<(u64, u64, u64), u32> = mesh
        .vertices
        .iter()
        .enumerate()
        .map(|(i, &p)| (key(p), i as u32))
        .collect();
    for l in &stack.levels {
        for c in &l.contours {
            for p in &c.points {
                if !index.contains_key(&key(p.lift(l.z))) {
                    d.vertices_missing
                        .push(format!("input vertex {p:?} at z = {} missing", l.z));
                }
            }
        }
    }
    let mut edges: HashSet<(u32, u32)> = HashSet::new();
    for f in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            edges.insert((a.min(b), a.max(b)));
        }
    }
    // Vertices of a face not parallel to the levels (all three at one height).
    let mut off_plane = vec![false; mesh.vertices.len()];
    for f in &mesh.triangles {
        let z = mesh.vertices[f[0] as usize].z;
        if f.iter().any(|&x| mesh.vertices[x as usize].z != z) {
            for &x in f {
                off_plane[x as usize] = true;
            }
        }
    }
    // First and last levels of the runs of levels with contours (closed by caps).
    let n = stack.levels.len();
    let empty = |j: usize| stack.levels[j].contours.is_empty();
    let capped = |z: f64| {
        stack
            .levels
            .iter()
            .position(|l| l.z == z)
            .is_some_and(|j| j == 0 || j + 1 == n || empty(j - 1) || empty(j + 1))
    };
    for lv in &r.levels {
        let mut cedges = HashSet::new();
        let mut bad = false;
        let cap = capped(lv.z);
        let on_contours: HashSet<(u64, u64, u64)> = lv
            .contours
            .iter()
            .flatten()
            .map(|&v| key(lv.points[v as usize].lift(lv.z)))
            .collect();
        for (i, &p) in mesh.vertices.iter().enumerate() {
            // Inside a cap, all of whose faces lie in the plane: not a departure.
            if cap && !off_plane[i] {
                continue;
            }
            if p.z == lv.z && !on_contours.contains(&key(p)) {
                bad = true;
                d.points_on_levels.push(format!(
                    "mesh vertex {p:?} on plane z = {} is no contour vertex",
                    lv.z
                ));
            }
        }
        let polys: Vec<Vec<Point2>> = lv
            .contours
            .iter()
            .map(|c| c.iter().map(|&v| lv.points[v as usize]).collect())
            .collect();
        for c in &lv.contours {
            for k in 0..c.len() {
                let pa = lv.points[c[k] as usize].lift(lv.z);
                let pb = lv.points[c[(k + 1) % c.len()] as usize].lift(lv.z);
                match (index.get(&key(pa)), index.get(&key(pb))) {
                    (Some(&a), Some(&b)) if edges.contains(&(a.min(b), a.max(b))) => {
                        cedges.insert((a.min(b), a.max(b)));
                    }
                    _ => {
                        bad = true;
                        d.contour_edges_missing
                            .push(format!("contour edge {pa:?}-{pb:?} is not a mesh edge"));
                    }
                }
            }
        }
        for &(a, b) in &edges {
            let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
            if pa.z != lv.z || pb.z != lv.z || cedges.contains(&(a, b)) {
                continue;
            }
            let m = Point2::new(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y));
            let depth = polys
                .iter()
                .filter(|p| point_in_polygon(m, p) == Some(true))
                .count();
            if depth % 2 == 0 {
                bad = true;
                d.edges_outside.push(format!(
                    "mesh edge {pa:?}-{pb:?} on plane z = {} lies outside the contours",
                    lv.z
                ));
            }
        }
        d.levels_affected += usize::from(bad);
    }
    d
}

/// The library's count of cross-section defects (`stats.cross_sections`) is the one found
/// independently by `cross_section_defects`, and no input vertex is lost.
pub fn assert_cross_section_stats(stack: &ContourStack, r: &Reconstruction) -> Defects {
    let d = cross_section_defects(stack, r);
    assert!(d.vertices_missing.is_empty(), "{:?}", d.vertices_missing);
    let cs = &r.stats.cross_sections;
    assert_eq!(
        (
            d.contour_edges_missing.len(),
            d.edges_outside.len(),
            d.points_on_levels.len(),
            d.levels_affected
        ),
        (
            cs.contour_edges_missing,
            cs.level_edges_outside,
            cs.internal_points_on_levels,
            cs.levels_affected
        ),
        "stats {cs:?}; found {d:?}"
    );
    d
}

/// Every input contour vertex is a mesh vertex; every refined contour edge is a mesh edge; every
/// other mesh edge lying on an input plane has its midpoint strictly inside the material — and
/// the library's own count (`stats.cross_sections`) agrees, internal points left on their
/// level included (asserted to be none by `assert_lifted` where the lifting reaches them all).
pub fn check_cross_sections(stack: &ContourStack, r: &Reconstruction) {
    let d = assert_cross_section_stats(stack, r);
    assert!(
        d.contour_edges_missing.is_empty() && d.edges_outside.is_empty(),
        "{:?} {:?}",
        d.contour_edges_missing.first(),
        d.edges_outside.first()
    );
}

/// Every internal point on the surface was lifted off its level (§6.2): the surface meets the
/// input planes only in the contours. Reads the library's count, which `check_cross_sections`
/// (run first by every caller) has matched against the mesh.
pub fn assert_lifted(r: &Reconstruction) {
    assert_eq!(
        r.stats.cross_sections.internal_points_on_levels, 0,
        "{:?}",
        r.stats.cross_sections
    );
}
