//! ISM on synthetic inputs: the thesis's two synthetic examples (§10.1) rebuilt as fixtures,
//! component and hole handling (§12.2), constraints, errors, residuals of both solver paths.

mod ism_common;

use delone::contour::{CrossSections, PlanarContour, Plane, Section, SourceRef};
use delone::ism::constraints::{ConstraintKind, ConstraintOptions, build_constraints};
use delone::ism::polygonise::PolygoniseOptions;
use delone::ism::slice::slice_mesh;
use delone::ism::solve::{Implicit, Solver};
use delone::ism::{IsmError, IsmOptions, fit_constraints, reconstruct};
use delone::predicates::Point3;
use ism_common::*;

fn ring(c: Point3, r: f64, n: usize, axis: usize, ccw: bool) -> Vec<Point3> {
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64 * if ccw { 1.0 } else { -1.0 };
            let (u, v) = (r * t.cos(), r * t.sin());
            match axis {
                0 => Point3::new(c.x, c.y + u, c.z + v),
                1 => Point3::new(c.x + v, c.y, c.z + u),
                _ => Point3::new(c.x + u, c.y + v, c.z),
            }
        })
        .collect()
}

fn plane(axis: usize, at: f64) -> Plane {
    let mut o = [0.0; 3];
    o[axis] = at;
    let mut n = [0.0; 3];
    n[axis] = 1.0;
    Plane {
        origin: Point3::new(o[0], o[1], o[2]),
        normal: Point3::new(n[0], n[1], n[2]),
    }
}

fn contour(plane: Plane, points: Vec<Point3>) -> PlanarContour {
    PlanarContour {
        plane,
        points,
        source: SourceRef::default(),
    }
}

/// Sections of spheres (centre, radius) on planes normal to each axis, with nested rings where
/// a plane cuts several spheres concentrically (`hollow`: the second sphere is a cavity).
fn sphere_sections(balls: &[(Point3, f64)], cuts: &[(usize, f64)], n: usize) -> CrossSections {
    let mut sections = Vec::new();
    for &(axis, at) in cuts {
        let pl = plane(axis, at);
        let mut contours = Vec::new();
        for (k, &(c, r)) in balls.iter().enumerate() {
            let d = at - [c.x, c.y, c.z][axis];
            if d.abs() < r {
                let rr = (r * r - d * d).sqrt();
                let mut cc = c;
                match axis {
                    0 => cc.x = at,
                    1 => cc.y = at,
                    _ => cc.z = at,
                }
                // Alternate the input winding: the method must not trust it.
                contours.push(contour(pl, ring(cc, rr, n, axis, k % 2 == 0)));
            }
        }
        if !contours.is_empty() {
            sections.push(Section {
                plane: pl,
                contours,
            });
        }
    }
    CrossSections { sections }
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

fn report(name: &str, r: &delone::ism::IsmResult, extent: f64) {
    println!(
        "{name}: {}; solver {}, residual {:.3e} \
         (relative to extent {:.3e}), {} triangles, {} vertices, times {:?}",
        filter_summary(&r.constraints),
        r.fit.implicit.solver().name(),
        r.fit.residual,
        r.fit.residual / extent,
        r.mesh.triangles.len(),
        r.mesh.vertices.len(),
        r.timings
    );
}

#[test]
fn branching_pipe_fixture() {
    let cs = read_slc1(&data("branching_pipe.slc"));
    assert_eq!(count_points(&cs), (9, 92));
    assert_eq!(cs.sections.len(), 4);
    let ext = extent(&cs);
    let r = reconstruct(&cs, &opts(40.0, ext)).unwrap();
    report("branching pipe", &r, ext);
    // 92 vertices give 276 constraints in the thesis; the crowding filter has nothing to merge
    // on parallel planes; the far-field points come on top.
    assert_eq!(r.constraints.far_field, 98);
    assert_eq!(r.constraints.constraints.len(), 276 + 98);
    assert!(r.fit.residual <= 1e-8, "residual {}", r.fit.residual);
    let t = assert_checked(&r.mesh, "branching pipe");
    assert_eq!(
        t.components.len(),
        1,
        "one branching surface, got {:?}",
        volumes(&t)
    );
    // The middle branch of z = 10 starts above the gap between the two z = 5 branches: whether
    // it joins one or both is the interpolant's choice, so the genus is reported, not asserted.
    println!("branching pipe: genus {:?}", t.components[0].genus);
    // The surface passes near every contour vertex: re-slice at the input planes.
    let mut worst: f64 = 0.0;
    for s in &cs.sections {
        let loops = slice_mesh(&r.mesh, &s.plane).unwrap();
        let pts: Vec<Point3> = s.contours.iter().flat_map(|c| c.points.clone()).collect();
        worst = worst.max(polyline_distance(&pts, &loops));
    }
    println!("branching pipe: re-sliced contours within {worst:.4} of the input (extent {ext})");
    assert!(worst < 2.0 * r.polygonise.cell, "re-slice distance {worst}");
}

#[test]
fn tamarind_fixture() {
    let cs = read_slc1(&data("tamarind.slc"));
    assert_eq!(count_points(&cs), (5, 57));
    let ext = extent(&cs);
    let r = reconstruct(&cs, &opts(40.0, ext)).unwrap();
    report("tamarind", &r, ext);
    assert!(
        r.constraints.crowding_groups > 0,
        "orthogonal planes cross: filter must act"
    );
    assert!(r.fit.residual <= 1e-8, "residual {}", r.fit.residual);
    let t = assert_checked(&r.mesh, "tamarind");
    assert_eq!(t.components.len(), 1, "{:?}", volumes(&t));
    assert_eq!(t.components[0].genus, Some(0));
    // Pod volume: between the inscribed and a generous bound of the described solid.
    let v = t.signed_volume;
    println!("tamarind: volume {v:.3}");
    assert!(v > 5.0 && v < 40.0, "volume {v}");
}

#[test]
fn two_balls_give_two_shells() {
    let balls = [
        (Point3::new(-2.0, 0.0, 0.0), 1.0),
        (Point3::new(2.0, 0.0, 0.0), 1.0),
    ];
    let cuts = [(2, -0.6), (2, 0.0), (2, 0.6), (0, -2.0), (0, 2.0), (1, 0.0)];
    let cs = sphere_sections(&balls, &cuts, 16);
    let r = reconstruct(&cs, &opts(48.0, 4.0)).unwrap();
    report("two balls", &r, 4.0);
    let t = assert_checked(&r.mesh, "two balls");
    assert_eq!(t.components.len(), 2, "volumes {:?}", volumes(&t));
    for v in &volumes(&t) {
        // Unit ball: 4.19; a smooth interpolant of 3 orientations of sections stays close.
        assert!(*v > 3.0 && *v < 5.5, "ball volume {v}");
    }
}

#[test]
fn hollow_sphere_has_inner_shell() {
    let balls = [
        (Point3::new(0.0, 0.0, 0.0), 1.0),
        (Point3::new(0.0, 0.0, 0.0), 0.55),
    ];
    let cuts = [
        (2, -0.75),
        (2, -0.4),
        (2, 0.0),
        (2, 0.4),
        (2, 0.75),
        (0, 0.0),
        (1, 0.0),
    ];
    let cs = sphere_sections(&balls, &cuts, 20);
    let r = reconstruct(&cs, &opts(48.0, 2.0)).unwrap();
    report("hollow sphere", &r, 2.0);
    // Inner rings are at odd depth: holes.
    assert!(r.constraints.depths.iter().any(|d| d.contains(&1)));
    let t = assert_checked(&r.mesh, "hollow sphere");
    assert_eq!(t.components.len(), 2, "volumes {:?}", volumes(&t));
    let v = volumes(&t);
    let (outer, inner) = (v[0], v[1]);
    assert!(t.components.iter().any(|c| c.nesting_depth == Some(1)));
    println!("hollow sphere: outer shell {outer:.3}, inner shell {inner:.3}");
    // The cavity is a shell oriented towards the cavity (negative volume) of about
    // 4/3 π 0.55³ = 0.70.
    assert!(inner < -0.3 && inner > -1.2, "inner shell volume {inner}");
    assert!(outer > 3.0 && outer < 5.5, "outer shell volume {outer}");
}

#[test]
fn margins_follow_nesting_not_input_winding() {
    let balls = [
        (Point3::new(0.0, 0.0, 0.0), 1.0),
        (Point3::new(0.0, 0.0, 0.0), 0.5),
    ];
    let cs = sphere_sections(&balls, &[(2, 0.0), (2, 0.3)], 12);
    let set = build_constraints(&cs, &ConstraintOptions::default()).unwrap();
    assert_eq!(set.depths, vec![vec![0, 1], vec![0, 1]]);
    assert_eq!(set.dropped_margins, 0);
    for c in set.constraints.iter().filter(|c| c.section != u32::MAX) {
        let r = (c.location.x.powi(2) + c.location.y.powi(2)).sqrt();
        match c.kind {
            ConstraintKind::Boundary => {}
            // Inner (+1) margins lie in the material, the annulus between the rings.
            ConstraintKind::Inner => {
                let z = c.location.z;
                let (ro, ri) = ((1.0 - z * z).sqrt(), (0.25 - z * z).sqrt());
                assert!(r < ro && r > ri, "inner margin at r = {r}");
            }
            ConstraintKind::Outer => {
                let z = c.location.z;
                let (ro, ri) = ((1.0 - z * z).sqrt(), (0.25 - z * z).sqrt());
                assert!(r > ro || r < ri, "outer margin at r = {r}");
            }
        }
    }
}

#[test]
fn single_plane_is_refused() {
    let pl = plane(2, 0.0);
    let cs = CrossSections {
        sections: vec![Section {
            plane: pl,
            contours: vec![contour(
                pl,
                ring(Point3::new(0.0, 0.0, 0.0), 1.0, 8, 2, true),
            )],
        }],
    };
    assert_eq!(
        reconstruct(&cs, &IsmOptions::default()).unwrap_err(),
        IsmError::Coplanar
    );
    assert_eq!(
        reconstruct(&CrossSections::default(), &IsmOptions::default()).unwrap_err(),
        IsmError::NoContours
    );
}

#[test]
fn bad_contours_are_named() {
    let pl = plane(2, 0.0);
    let mut pts = ring(Point3::new(0.0, 0.0, 0.0), 1.0, 8, 2, true);
    pts[3] = pts[2];
    let cs = CrossSections {
        sections: vec![Section {
            plane: pl,
            contours: vec![
                contour(pl, ring(Point3::new(5.0, 0.0, 0.0), 1.0, 8, 2, true)),
                contour(pl, pts),
            ],
        }],
    };
    match reconstruct(&cs, &IsmOptions::default()).unwrap_err() {
        IsmError::BadContour {
            section, contour, ..
        } => assert_eq!((section, contour), (0, 1)),
        e => panic!("unexpected {e:?}"),
    }
    let two = CrossSections {
        sections: vec![Section {
            plane: pl,
            contours: vec![contour(
                pl,
                vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)],
            )],
        }],
    };
    assert!(matches!(
        reconstruct(&two, &IsmOptions::default()),
        Err(IsmError::BadContour { .. })
    ));
}

/// The constraints of nine z-cuts of the unit sphere, 170 points each (≈ 4,700 constraints),
/// on which the solver paths are compared.
fn nine_cuts_of_the_unit_sphere() -> delone::ism::constraints::ConstraintSet {
    let balls = [(Point3::new(0.0, 0.0, 0.0), 1.0)];
    let cuts: Vec<(usize, f64)> = (0..9).map(|i| (2, -0.8 + 0.2 * i as f64)).collect();
    let cs = sphere_sections(&balls, &cuts, 170);
    build_constraints(&cs, &ConstraintOptions::default()).unwrap()
}

/// The scalable path (partition of unity of local dense fits) on the constraints of nine cuts
/// of a sphere: several pieces, residual at every constraint within 1e-8 of the data's ±1
/// (the issue asks ≤ 1e-5 of the scalable path), and the blended function has the dense
/// interpolant's sign wherever that one is clearly away from zero.
#[test]
fn scalable_path_interpolates_and_agrees_with_dense() {
    let set = nine_cuts_of_the_unit_sphere();
    let n = set.constraints.len();
    let mut dense = fit_constraints(&set.constraints, Solver::Dense).unwrap();
    let mut pou = fit_constraints(&set.constraints, Solver::Scalable).unwrap();
    let stats = pou.pou.expect("piece statistics of the scalable path");
    println!(
        "n = {n}: dense residual {:.3e}, scalable residual {:.3e}, {stats:?}",
        dense.residual, pou.residual
    );
    assert!(matches!(pou.implicit, Implicit::Pou(_)));
    assert!(stats.pieces > 1, "{stats:?}");
    assert!(
        stats.largest_piece <= delone::ism::pou::LEAF_MAX.max(n / 2),
        "{stats:?}"
    );
    assert!(dense.residual <= 1e-8);
    assert!(pou.residual <= 1e-8, "residual {}", pou.residual);
    // Probes on a lattice through the ball and around it.
    let probes: Vec<Point3> = (0..11 * 11 * 11)
        .map(|i| {
            let c = |k: usize| -1.25 + 0.25 * k as f64;
            Point3::new(c(i % 11), c(i / 11 % 11), c(i / 121))
        })
        .collect();
    let a = dense.implicit.eval_many(&probes);
    let b = pou.implicit.eval_many(&probes);
    let mut compared = 0;
    for ((p, x), y) in probes.iter().zip(&a).zip(&b) {
        assert!(y.is_finite(), "f({p:?}) = {y}");
        if x.abs() > 0.25 {
            compared += 1;
            assert_eq!(x.signum(), y.signum(), "at {p:?}: dense {x}, scalable {y}");
        }
    }
    assert!(compared > 500, "{compared} probes compared");
}

/// The whole method on the scalable path: two balls still give two closed shells near the
/// unit ball's volume, as on the dense path (`two_balls_give_two_shells`).
#[test]
fn scalable_path_end_to_end_two_balls() {
    let balls = [
        (Point3::new(-2.0, 0.0, 0.0), 1.0),
        (Point3::new(2.0, 0.0, 0.0), 1.0),
    ];
    let cuts = [(2, -0.6), (2, 0.0), (2, 0.6), (0, -2.0), (0, 2.0), (1, 0.0)];
    let cs = sphere_sections(&balls, &cuts, 160);
    let mut o = opts(48.0, 4.0);
    o.solver = Solver::Scalable;
    let r = reconstruct(&cs, &o).unwrap();
    report("two balls, scalable", &r, 4.0);
    let stats = r.fit.pou.expect("scalable path");
    assert!(stats.pieces > 1, "{stats:?}");
    assert!(r.fit.residual <= 1e-8, "residual {}", r.fit.residual);
    let t = assert_checked(&r.mesh, "two balls, scalable");
    assert_eq!(t.components.len(), 2, "volumes {:?}", volumes(&t));
    for v in &volumes(&t) {
        assert!(*v > 3.0 && *v < 5.5, "ball volume {v}");
    }
}

#[cfg(feature = "ferreus")]
/// The FMM path (ferreus_rbf) on the same constraints as the dense one: within 1e-5, and the
/// two global interpolants agree away from the constraints.
#[test]
fn dense_and_fmm_residuals() {
    let set = nine_cuts_of_the_unit_sphere();
    let n = set.constraints.len();
    let mut dense = fit_constraints(&set.constraints, Solver::Dense).unwrap();
    let mut fmm = fit_constraints(&set.constraints, Solver::Fmm).unwrap();
    println!(
        "n = {n}: dense residual {:.3e}, fmm residual {:.3e}",
        dense.residual, fmm.residual
    );
    assert!(dense.residual <= 1e-8);
    assert!(fmm.residual <= 1e-5);
    assert!(matches!(fmm.implicit, Implicit::Fmm(_)));
    let probes: Vec<Point3> = (0..50)
        .map(|i| {
            let t = i as f64 * 0.37;
            Point3::new(0.5 * t.cos(), 0.5 * t.sin(), -0.7 + 0.028 * i as f64)
        })
        .collect();
    fmm.implicit
        .prepare(Point3::new(-1.2, -1.2, -1.2), Point3::new(1.2, 1.2, 1.2));
    let a = dense.implicit.eval_many(&probes);
    let b = fmm.implicit.eval_many(&probes);
    let diff = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let scale = a.iter().map(|x| x.abs()).fold(0.0, f64::max);
    println!("dense vs fmm at probes: max diff {diff:.3e} (max |f| {scale:.3e})");
    assert!(diff <= 1e-3 * scale.max(1.0), "diff {diff}");
}

#[cfg(not(feature = "ferreus"))]
/// Without the `ferreus` feature, asking for the FMM path is a typed error, and `Auto` picks
/// the dense path below `DENSE_LIMIT`.
#[test]
fn fmm_path_absent_is_an_error() {
    let balls = [(Point3::new(0.0, 0.0, 0.0), 1.0)];
    let cs = sphere_sections(&balls, &[(2, -0.5), (2, 0.0), (2, 0.5)], 12);
    let set = build_constraints(&cs, &ConstraintOptions::default()).unwrap();
    assert_eq!(
        fit_constraints(&set.constraints, Solver::Fmm).unwrap_err(),
        IsmError::FmmUnavailable
    );
    let fit = fit_constraints(&set.constraints, Solver::Auto).unwrap();
    assert!(matches!(fit.implicit, Implicit::Dense(_)));
    assert!(fit.residual <= 1e-8, "residual {}", fit.residual);
}
