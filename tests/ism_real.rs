//! ISM on real shapes: 3 × 4 orthogonal cuts of the shared sphere mesh, compared with the
//! original by the symmetric Hausdorff distance; re-sliced contours against the input (§11.1).
//! (The bunny and the femur-head-like set are not here yet: see the ISM notes in the report —
//! the bunny's cut contours have near-duplicate vertices that make (8.4) ill-conditioned, and
//! the 5 % crowding filter merges too much of densely sampled cuts.)
//!
//! # The Hausdorff bound (design choice)
//! Twelve cuts (four per axis, at 1/5 … 4/5 of the extent) sample a shape only on the cutting
//! planes; between them the interpolant follows the smoothest (minimum thin-plate energy)
//! surface, not the original. A feature that no plane cuts (a bunny ear tip past the last
//! plane) is simply not in the data. The spacing between neighbouring cuts is 1/5 of the extent
//! along each axis, so a point of the original is at most about half a spacing (1/10 of the
//! extent) away from a plane where the data pins the surface; we bound the distance by that
//! geometry: sphere ≤ 5 % of the bounding-box diagonal (a sphere is what the interpolant
//! prefers), bunny ≤ 15 % (ears and feet extend past the last planes).

mod ism_common;

use delone::contour::CrossSections;
use delone::ism::polygonise::PolygoniseOptions;
use delone::ism::slice::slice_mesh;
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
fn rebuild(name: &str, original: &TriMesh, cs: &CrossSections, cells: f64) -> (f64, f64) {
    let ext = extent(cs);
    let (contours, points) = count_points(cs);
    let r = reconstruct(cs, &opts(cells, ext)).unwrap();
    if r.fit.residual > 1e-8 {
        let c = &r.constraints.constraints;
        let mut best = (f64::INFINITY, 0, 0);
        for i in 0..c.len() {
            for j in i + 1..c.len() {
                let (a, b) = (c[i].location, c[j].location);
                let d = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt();
                if d < best.0 {
                    best = (d, i, j);
                }
            }
        }
        println!(
            "{name}: closest constraints {:?}: {:?} / {:?}",
            best.0, c[best.1], c[best.2]
        );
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
         ({} merged), residual {:.3e}, {} triangles, {} shell(s); Hausdorff ISM→orig {ab:.4}, \
         orig→ISM {ba:.4} = {:.2} % of diagonal {diag:.3}; re-sliced contours within \
         {reslice:.4} ({:.2} % of diagonal, cell {:.4}); times {:?}",
        cs.sections.len(),
        r.constraints.constraints.len(),
        r.constraints.merged_points,
        r.fit.residual,
        r.mesh.triangles.len(),
        rep.components.len(),
        100.0 * ab.max(ba) / diag,
        100.0 * reslice / diag,
        r.polygonise.cell,
        r.timings
    );
    (ab.max(ba) / diag, reslice / diag)
}

#[test]
fn sphere_cut_by_3x4_planes() {
    let m = read_mesh(&shared("sphere966.off"));
    let cs = cut(&m, &axis_planes(&m, [QUARTERS, QUARTERS, QUARTERS]));
    assert_eq!(cs.sections.len(), 12);
    let (h, reslice) = rebuild("sphere966 3x4", &m, &cs, 40.0);
    assert!(h <= 0.05, "Hausdorff {h} of the diagonal");
    assert!(reslice <= 0.02, "re-slice {reslice} of the diagonal");
}
