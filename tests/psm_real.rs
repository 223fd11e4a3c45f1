//! PSM end to end on real stacks (issue 6): the pelvis (1 → 4 branching), ROIs of the two RT
//! Structure Sets, and the shared meshes sliced at 40–60 planes and compared with the original.
//! "BODY" and "Lt Lung" need forced repairs, so their tests assert what holds there: a checked
//! mesh that keeps every input vertex (README "Known limits").
//! Test data provenance: `../shared/data/README.md` (pelvis1_2_3.slc is also bundled in
//! `examples/data/`; the RT files and meshes are copied in `tests/data`, provenance in the
//! READMEs there).

mod support;

use delone::contour::{Contour, ContourStack, Level, SourceRef};
use delone::io::mesh_formats::read_mesh;
use delone::io::read::{ReadOptions, read_contours};
use delone::mesh::{TriMesh, hausdorff, slice::even_planes, slice_z};
use delone::predicates::Point3;
use delone::psm::{Reconstruction, reconstruct, signed_volume};
use std::path::{Path, PathBuf};
use support::common::{assert_cross_section_stats, assert_lifted, check_cross_sections};

fn data(rel: &str) -> PathBuf {
    let local = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel);
    if local.exists() {
        return local;
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data")
        .join(rel)
}

fn read_stack(rel: &str, roi: Option<&str>) -> ContourStack {
    let opts = ReadOptions {
        roi: roi.map(str::to_string),
        ..ReadOptions::default()
    };
    let p = data(rel);
    let input = read_contours(&p, &opts).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    input.stack_or_err().expect("parallel stack").clone()
}

/// A reconstruction whose repairs stayed exact: no forced fill, no T12 bridge.
fn assert_exact_repairs(r: &Reconstruction) {
    assert_eq!(r.stats.repairs.forced_places, 0, "{:?}", r.stats.repairs);
    assert_eq!(r.stats.repairs.t12_bridges, 0, "{:?}", r.stats.repairs);
}

#[test]
fn pelvis_branching_one_to_four() {
    let stack = read_stack("slc/pelvis1_2_3.slc", None);
    let r = run(&stack);
    eprintln!("pelvis stats: {}", serde_json::to_string(&r.stats).unwrap());
    assert_exact_repairs(&r);
    // One bone surface branching into four: one shell of genus 0, outward.
    let g: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    assert_eq!(g, [0]);
    assert!(signed_volume(&r.mesh) > 0.0);
    // The branching needs the Steiner cones of the assembly (first level capped under a saddle).
    assert!(r.stats.repairs.steiner_points > 0);
}

#[test]
fn rt_heart() {
    let stack = read_stack("rtstruct/dicompyler_rtss.dcm", Some("Heart"));
    let r = run(&stack);
    eprintln!("Heart: {}", serde_json::to_string(&r.stats).unwrap());
    assert_exact_repairs(&r);
    // Its 39 internal points on the surface stayed on their levels until the lifting took
    // the cracks' case too (session 6).
    assert_lifted(&r);
    // Contours on a scanner's grid are degenerate: the JVD's special case "Voronoi vertex on a
    // Voronoi edge of the other level" (five co-spherical points) occurs in this real run, in
    // both directions, and is resolved exactly.
    let sc = &r.stats.special_cases;
    assert!(
        sc.vertex_on_edge[0] > 0 && sc.vertex_on_edge[1] > 0,
        "{sc:?}"
    );
    assert!(signed_volume(&r.mesh) > 0.0);
}

#[test]
fn rt_lt_lung_forced_repairs_reported() {
    forced_roi("Lt Lung");
}

/// A dicompyler ROI that needs forced repairs: a checked mesh (`reconstruct` returns only
/// those) that keeps every input vertex, reports its departures from the cross-sections
/// truly, agrees with CGAL's checks, encloses a positive volume and leaves nothing
/// unresolved; the cross-sections themselves and the genus are not asserted.
fn forced_roi(roi: &str) -> Reconstruction {
    let stack = read_stack("rtstruct/dicompyler_rtss.dcm", Some(roi));
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    eprintln!("{roi}: {}", serde_json::to_string(&r.stats).unwrap());
    // The surface leaves the cross-sections where the repairs were forced: the library counts
    // those places, and the count is the one found independently here.
    support::common::assert_cross_section_stats(&stack, &r);
    cgal_agrees(&r.mesh);
    assert!(signed_volume(&r.mesh) > 0.0);
    assert_eq!(r.stats.repairs.unresolved, 0);
    r
}

/// pydicom's test RT Structure Set, ROI "patient": a 400 × 300 box over z = −200 … −180 whose
/// two upper rectangles carry a fifth, collinear vertex (200, −0) — a zero with its sign, which
/// the input check once failed to match against the mesh's +0 and refused as lost. Read with
/// the default options: each contour repeats its first vertex at the end, which the reader
/// removes and reports (`Repair::RemovedClosingPoint`).
/// The volume of a box is known: 400 × 300 × 20.
#[test]
fn rt_pydicom_box_with_a_collinear_vertex() {
    let opts = ReadOptions {
        roi: Some("patient".into()),
        ..ReadOptions::default()
    };
    let p = data("rtstruct/pydicom_rtstruct.dcm");
    let input = read_contours(&p, &opts).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let stack = input.stack_or_err().expect("parallel stack").clone();
    let r = run(&stack);
    assert_exact_repairs(&r);
    let g: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    assert_eq!(g, [0]);
    let v = signed_volume(&r.mesh);
    assert!((v - 400.0 * 300.0 * 20.0).abs() <= 1e-9 * v, "volume {v}");
}

/// The smaller ROIs of the dicompyler RT Structure Set reconstruct with exact repairs only:
/// checked, cross-sections reproduced, CGAL's checks agree, one genus-0 shell each ("Breast"
/// needed a forced fill until the exact removals stopped letting a T1 and the T2 on the same
/// triangle justify each other's removal).
#[test]
fn rt_small_rois_exact() {
    for roi in [
        "Borders",
        "Breast",
        "Nodes",
        "Scar",
        "Tumor Bed",
        "Tumor Bed Block",
    ] {
        let stack = read_stack("rtstruct/dicompyler_rtss.dcm", Some(roi));
        let r = run(&stack);
        assert_exact_repairs(&r);
        assert_lifted(&r);
        assert!(signed_volume(&r.mesh) > 0.0, "{roi}");
        let g: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
        assert_eq!(g, [0], "{roi}");
    }
}

/// The bunny sliced at 40 and 60 planes: refused until session 4 (lost contour vertices,
/// unresolved non-manifold places), then checked only through forced repairs with genus 3–5;
/// since the fan rule of the elimination (rule 2b) one genus-0 shell with no repair, within one
/// spacing of the original and 5 % of its volume.
#[test]
fn bunny_sliced_40() {
    compare("meshes/bunny.obj", 40, &[0]);
}

#[test]
fn bunny_sliced_60() {
    compare("meshes/bunny.obj", 60, &[0]);
}

/// The bunny at 20 planes had genus 1 (sessions 7–12): a Steiner cone beside an ear section
/// joined two kept runs that the solid already joined, a handle inside slab 5–6. The handle is
/// now found (`stats.slab_handles`) and the stack redone without cones there
/// (`psm::redo_without_cones`): the bunny's genus 0, within one spacing and 5 % of its volume.
/// Two forced places stay there (their departures from the cross-sections counted exactly).
#[test]
fn bunny_sliced_20_has_the_bunny_s_genus() {
    compare_with("meshes/bunny.obj", 20, &[0], false);
}

/// "BODY" (141 contours, 51,846 points): refused until session 4 — contours that map to nothing
/// on either side lost their vertices, and the repairs left non-manifold places. Now a checked
/// mesh that keeps every input vertex, with the isolated contours closed by island caps and a
/// few forced repairs (reported; README "Known limits", so genus and cross-sections are not
/// asserted).
#[test]
fn rt_body_checked_with_island_caps() {
    let r = forced_roi("BODY");
    assert!(r.stats.repairs.island_caps > 0, "{:?}", r.stats.repairs);
}

fn run(stack: &ContourStack) -> Reconstruction {
    let r = reconstruct(stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    check_cross_sections(stack, &r);
    cgal_agrees(&r.mesh);
    r
}

/// The reference harness's mesh checks (CGAL Polygon_mesh_processing) agree with ours: closed,
/// oriented 2-manifold, outward, no self-intersection (the suite enables feature `cgal`).
#[cfg(feature = "cgal")]
fn cgal_agrees(mesh: &TriMesh) {
    let p = delone::reference::mesh_properties(mesh).expect("CGAL mesh properties");
    assert!(p.is_polygon_mesh && p.orientable_manifold, "{p:?}");
    assert_eq!(p.closed, Some(true), "{p:?}");
    assert_eq!(p.outward, Some(true), "{p:?}");
    assert_eq!(p.self_intersects, Some(false), "{p:?}");
}

#[cfg(not(feature = "cgal"))]
fn cgal_agrees(_: &TriMesh) {}

fn sliced(mesh: &TriMesh, planes: usize) -> (ContourStack, f64) {
    let zs = even_planes(mesh, planes);
    let spacing = (zs[zs.len() - 1] - zs[0]) / (zs.len() - 1) as f64;
    let levels = zs
        .iter()
        .map(|&z| Level {
            z,
            contours: slice_z(mesh, z)
                .unwrap_or_else(|e| panic!("slice at {z}: {e}"))
                .into_iter()
                .enumerate()
                .map(|(i, points)| Contour {
                    points,
                    source: SourceRef {
                        file: None,
                        line: None,
                        contour_index: i,
                    },
                })
                .collect(),
        })
        .collect();
    (ContourStack { levels }, spacing)
}

/// Reconstructs a mesh sliced at `planes` planes and compares: Hausdorff distance at most one
/// slice spacing, volume within 5 %, and the expected genera. The comparison is against the
/// part of the original between the first and last plane (the caps of the reconstruction sit
/// on those planes), so the original is measured clipped by its own slicing: its volume is
/// taken from the same planes (trapezoid rule is not used; the reconstruction is compared with
/// the original's full volume minus the two end caps, bounded by spacing × cap area).
fn compare(rel: &str, planes: usize, genus: &[i64]) {
    compare_with(rel, planes, genus, true);
}

/// [`compare`]; with `exact_sections` false the cross-sections may depart where forced repairs
/// acted, but the library's count of the departures must agree with the independent one.
fn compare_with(rel: &str, planes: usize, genus: &[i64], exact_sections: bool) {
    let orig = read_mesh(data(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
    let (stack, spacing) = sliced(&orig, planes);
    let r = if exact_sections {
        run(&stack)
    } else {
        let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
        assert_cross_section_stats(&stack, &r);
        cgal_agrees(&r.mesh);
        r
    };
    assert_lifted(&r);
    let h = hausdorff(&orig, &r.mesh, 20_000);
    let (v0, v1) = (signed_volume(&orig), signed_volume(&r.mesh));
    eprintln!(
        "{rel} @ {planes}: hausdorff {:.4} (spacing {spacing:.4}), volume {v1:.4} vs {v0:.4}, shells {:?}",
        h.max(),
        r.stats.shells
    );
    // The end caps sit one spacing from the original's extremes (`even_planes`), so the
    // distance equals the spacing there; the relative 1e-9 only absorbs the f64 rounding of the
    // two measurements (a metric comparison, not a topological decision).
    assert!(
        h.max() <= spacing * (1.0 + 1e-9),
        "Hausdorff {} > spacing {spacing}",
        h.max()
    );
    assert!((v1 - v0).abs() <= 0.05 * v0.abs(), "volume {v1} vs {v0}");
    let mut g: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    g.sort_unstable();
    assert_eq!(g, genus);
}

#[test]
fn sphere966_sliced_40() {
    compare("meshes/sphere966.off", 40, &[0]);
}

#[test]
fn knot_sliced_60() {
    compare("meshes/knot1.off", 60, &[1]);
}

#[test]
fn knot_sliced_40() {
    compare("meshes/knot1.off", 40, &[1]);
}

/// The knot cut across another axis (x the slicing axis: coordinates (y, z, x)) at 13 planes:
/// between adjacent levels its tube passes close to another pass of itself without
/// overlapping it, and the slab's Delone tetrahedra joining the two gave extra handles (genus
/// 3) until rule 0 eliminated tetrahedra joining two mapping groups. The knot's genus is
/// asserted; the departures from the cross-sections (this coarse stack needs a forced
/// repair) are matched against the stats, not required to be none.
#[test]
fn knot_cut_across_at_13_planes_keeps_its_genus() {
    let orig = read_mesh(data("meshes/knot1.off")).unwrap();
    let across = TriMesh {
        vertices: orig
            .vertices
            .iter()
            .map(|p| Point3::new(p.y, p.z, p.x))
            .collect(),
        triangles: orig.triangles.clone(),
    };
    let (stack, _) = sliced(&across, 13);
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    assert_cross_section_stats(&stack, &r);
    cgal_agrees(&r.mesh);
    assert!(
        r.stats.elimination.cross_group > 0,
        "{:?}",
        r.stats.elimination
    );
    let g: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    assert_eq!(g, [1], "{:?}", r.stats.repairs);
}
