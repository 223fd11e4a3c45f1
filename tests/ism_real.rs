//! ISM on real shapes: cuts of the shared sphere and bunny meshes by orthogonal planes — 3 × 4
//! planes, and the femur-head-like set (§10.3: 11 contours, 5 planes ∥ XY, 2 ∥ XZ, 4 ∥ YZ, here
//! cut from the shared sphere, the "head") — compared with the original by the symmetric
//! Hausdorff distance (both one-sided distances reported, relative to the original's
//! bounding-box diagonal), and the re-sliced contours against the input (§11.1).
//!
//! # The Hausdorff bounds (design choice)
//! The cuts sample a shape only on the cutting planes; between them the interpolant follows
//! the smoothest (minimum thin-plate energy) surface, not the original, and what no plane cuts
//! is not in the data. Planes at 1/5 … 4/5 of the extent leave slabs of 1/5 of the extent
//! between neighbouring cuts and beyond the outermost ones; a point of the original is at most
//! about that far from a plane where the data pin the surface.
//! * Sphere and femur-head-like set: ≤ 5 % of the diagonal both ways. A sphere is what the
//!   interpolant prefers; 5 % is a quarter of the slab width (20 % of a side ≈ 11.5 % of the
//!   diagonal), so a real deviation between the planes or a missing part fails.
//! * Bunny, original → ISM ≤ 15 % (every part of the bunny is found: the ear tips and the
//!   feet lie up to one slab, 1/5 of the extent ≈ 12 % of the diagonal, beyond the outermost
//!   planes) and ISM → original ≤ 1/3: the 12 sections do not show the bunny's concavities
//!   (between the ears, under the head, between the legs), which the smooth interpolant
//!   bridges and bulges over (the ISM volume is ≈ 1.5 × the bunny's). That bound is loose on
//!   purpose and only catches a leak of the surface to the lattice box's corners (≈ 43 % of
//!   the diagonal, measured with the far-field constraints off); a tighter ISM → original
//!   bound for the bunny needs a better prior far from the planes (see the README's limits).
//! * Re-sliced contours within 2 % of the diagonal of the input (§11.1: they differ, the
//!   interpolant is only pinned at the contour vertices; 2 % is a few lattice cells, the
//!   polygoniser's resolution at 40 cells along the largest side).

mod ism_common;

use delone::contour::CrossSections;
use delone::ism::polygonise::PolygoniseOptions;
use delone::ism::slice::slice_mesh;
use delone::ism::solve::Solver;
use delone::ism::{IsmOptions, reconstruct};
use delone::mesh::TriMesh;
use delone::predicates::Point3;
use ism_common::*;
use std::path::Path;

fn shared(rel: &str) -> std::path::PathBuf {
    // The shared meshes are copied under tests/data/ism with their provenance (README.md).
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ism")
        .join(rel)
}

fn opts(cells: f64, extent: f64) -> IsmOptions {
    IsmOptions {
        polygonise: PolygoniseOptions {
            cell: Some(extent / cells),
            ..PolygoniseOptions::default()
        },
        ..IsmOptions::default()
    }
}

const QUARTERS: &[f64] = &[0.2, 0.4, 0.6, 0.8];

/// Rebuilds the shape from its cuts, checks the mesh, reports and returns the Hausdorff
/// distance relative to the original's bounding-box diagonal, and the re-slice distance.
fn rebuild(name: &str, original: &TriMesh, cs: &CrossSections, cells: f64) -> (f64, f64, f64) {
    rebuild_with(name, original, cs, cells, Solver::Auto)
}

fn rebuild_with(
    name: &str,
    original: &TriMesh,
    cs: &CrossSections,
    cells: f64,
    solver: Solver,
) -> (f64, f64, f64) {
    let ext = extent(cs);
    let (contours, points) = count_points(cs);
    let mut o = opts(cells, ext);
    o.solver = solver;
    let r = reconstruct(cs, &o).unwrap();
    if solver == Solver::Scalable {
        let stats = r.fit.pou.expect("the scalable path reports its pieces");
        println!("{name}: {stats:?}");
        assert!(stats.pieces > 1, "{name}: one piece is the dense path");
    }
    let rep = assert_checked(&r.mesh, name);
    // Residual relative to the data's extent (the criterion); absolute value printed.
    assert!(
        r.fit.residual / ext <= 1e-8,
        "{name}: residual {}",
        r.fit.residual
    );
    let (ab, ba) = hausdorff(&r.mesh, original);
    let diag = bbox_diag(original);
    let mut reslice: f64 = 0.0;
    for s in &cs.sections {
        let loops = slice_mesh(&r.mesh, &s.plane).unwrap();
        let pts: Vec<Point3> = s.contours.iter().flat_map(|c| c.points.clone()).collect();
        reslice = reslice.max(polyline_distance(&pts, &loops));
    }
    println!(
        "{name}: {contours} contours / {points} points on {} planes, {} constraints \
         ({}), residual {:.3e}, {} triangles, {} shell(s); Hausdorff ISM→orig {ab:.4}, \
         orig→ISM {ba:.4} = {:.2} % of diagonal {diag:.3}; re-sliced contours within \
         {reslice:.4} ({:.2} % of diagonal, cell {:.4}); times {:?}",
        cs.sections.len(),
        r.constraints.constraints.len(),
        filter_summary(&r.constraints),
        r.fit.residual,
        r.mesh.triangles.len(),
        rep.components.len(),
        100.0 * ab.max(ba) / diag,
        100.0 * reslice / diag,
        r.polygonise.cell,
        r.timings
    );
    (ab / diag, ba / diag, reslice / diag)
}

/// The bounds of the module doc for the sphere and the femur-head-like set: Hausdorff ≤ 5 %, re-slice ≤ 2 % of the diagonal.
fn assert_sphere_bounds((ab, ba, reslice): (f64, f64, f64)) {
    assert!(ab.max(ba) <= 0.05, "Hausdorff {ab} / {ba} of the diagonal");
    assert!(reslice <= 0.02, "re-slice {reslice} of the diagonal");
}

/// The bunny's bounds of the module doc: original → ISM ≤ 15 %, ISM → original ≤ 1/3,
/// re-slice ≤ 2 % of the diagonal.
fn assert_bunny_bounds((ab, ba, reslice): (f64, f64, f64)) {
    assert!(
        ba <= 0.15,
        "original → ISM {ba} of the diagonal: a part is missing"
    );
    assert!(
        ab <= 1.0 / 3.0,
        "ISM → original {ab} of the diagonal: leak to the box"
    );
    assert!(reslice <= 0.02, "re-slice {reslice} of the diagonal");
}

#[test]
fn sphere_cut_by_3x4_planes() {
    let m = read_mesh(&shared("sphere966.off"));
    let cs = cut(&m, &axis_planes(&m, [QUARTERS, QUARTERS, QUARTERS]));
    assert_eq!(cs.sections.len(), 12);
    assert_sphere_bounds(rebuild("sphere966 3x4", &m, &cs, 40.0));
}

#[test]
fn bunny_cut_by_3x4_planes() {
    let m = read_mesh(&shared("bunny.obj"));
    let cs = cut(&m, &axis_planes(&m, [QUARTERS, QUARTERS, QUARTERS]));
    assert_eq!(cs.sections.len(), 12);
    assert_bunny_bounds(rebuild("bunny 3x4", &m, &cs, 40.0));
}

/// The scalable path (partition of unity, `ism::pou`) on the same cuts, with the same bounds
/// as the dense path: the blend of local fits must find every part and not leak.
#[test]
fn sphere_and_bunny_on_the_scalable_path() {
    let m = read_mesh(&shared("sphere966.off"));
    let cs = cut(&m, &axis_planes(&m, [QUARTERS, QUARTERS, QUARTERS]));
    assert_sphere_bounds(rebuild_with(
        "sphere966 3x4 pou",
        &m,
        &cs,
        40.0,
        Solver::Scalable,
    ));
    let m = read_mesh(&shared("bunny.obj"));
    let cs = cut(&m, &axis_planes(&m, [QUARTERS, QUARTERS, QUARTERS]));
    assert_bunny_bounds(rebuild_with(
        "bunny 3x4 pou",
        &m,
        &cs,
        40.0,
        Solver::Scalable,
    ));
}

#[test]
fn femur_head_like_11_contours() {
    let m = read_mesh(&shared("sphere966.off"));
    let planes = axis_planes(
        &m,
        [
            &[0.2, 0.4, 0.6, 0.8],
            &[0.35, 0.65],
            &[0.1, 0.3, 0.5, 0.7, 0.9],
        ],
    );
    let cs = cut(&m, &planes);
    assert_eq!(count_points(&cs).0, 11);
    assert_sphere_bounds(rebuild("femur-head-like", &m, &cs, 40.0));
}
