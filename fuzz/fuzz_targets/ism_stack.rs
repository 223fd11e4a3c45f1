//! Oracle: small arbitrary cross-sections (a stack from `common::shapes` on planes z = const,
//! plus optionally one contour on a crossing plane x = const) are either refused by validation
//! (`CrossSections::prepare`, a typed `ContourError`), refused by the ISM with a typed
//! `IsmError`, or reconstructed (`ism::reconstruct`, 16 lattice cells along the largest side)
//! into a mesh that passes `mesh::check` (closed, manifold, oriented outward, no
//! self-intersection). A validated stack of contours on at least two distinct parallel planes
//! (no crossing plane; levels at equal z count once) must not be refused, unless
//! `DELONE_FUZZ_LENIENT=1` is set — but for `IsmError::MissedContour`: the lattice here has
//! 16 cells along the largest side, and a contour smaller than a cell is rightly refused
//! (named, with the cell size that resolves it) rather than dropped.
#![no_main]

#[path = "common/shapes.rs"]
mod shapes;

use arbitrary::Arbitrary;
use delone::contour::{PlanarContour, Plane, Section, SourceRef, ValidationOptions};
use delone::ism::polygonise::PolygoniseOptions;
use delone::ism::{IsmOptions, reconstruct};
use delone::mesh::check;
use delone::predicates::Point3;
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    stack: shapes::StackSpec,
    /// A contour on the plane x = k: shape (u, v) ↦ (k, u, v).
    crossing: Option<(i8, shapes::Shape)>,
}

fuzz_target!(|input: Input| {
    let Some(stack) = input.stack.stack(3, 2) else {
        return;
    };
    let mut cs = stack.to_sections();
    if let Some((k, shape)) = &input.crossing {
        let k = (k % 24) as f64;
        let plane = Plane {
            origin: Point3::new(k, 0.0, 0.0),
            normal: Point3::new(1.0, 0.0, 0.0),
        };
        cs.sections.push(Section {
            plane,
            contours: vec![PlanarContour {
                plane,
                points: shape
                    .points()
                    .iter()
                    .map(|p| Point3::new(k, p.x, p.y))
                    .collect(),
                source: SourceRef {
                    file: None,
                    line: None,
                    contour_index: stack.contour_count(),
                },
            }],
        });
    }
    if cs.prepare(&ValidationOptions::default()).is_err() {
        return;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in cs
        .sections
        .iter()
        .flat_map(|s| &s.contours)
        .flat_map(|c| &c.points)
    {
        for (i, v) in [p.x, p.y, p.z].into_iter().enumerate() {
            lo[i] = lo[i].min(v);
            hi[i] = hi[i].max(v);
        }
    }
    let side = (0..3).map(|i| hi[i] - lo[i]).fold(0.0, f64::max).max(1.0);
    let opts = IsmOptions {
        polygonise: PolygoniseOptions {
            cell: Some(side / 16.0),
            ..Default::default()
        },
        ..Default::default()
    };
    match reconstruct(&cs, &opts) {
        Err(e) => {
            let lenient = std::env::var_os("DELONE_FUZZ_LENIENT").is_some();
            // At least two distinct planes (levels at equal z are one plane: the ISM refuses
            // constraints on a single plane, rightly).
            let mut zs: Vec<u64> = cs
                .sections
                .iter()
                .flat_map(|s| &s.contours)
                .flat_map(|c| &c.points)
                .map(|p| (p.z + 0.0).to_bits())
                .collect();
            zs.sort_unstable();
            zs.dedup();
            let parallel_stack = input.crossing.is_none() && zs.len() >= 2;
            let too_coarse = matches!(e, delone::ism::IsmError::MissedContour { .. });
            assert!(
                lenient || !parallel_stack || too_coarse,
                "validated parallel stack refused: {e}"
            );
        }
        Ok(r) => {
            let report = check(&r.mesh);
            assert!(report.is_ok(), "ISM mesh fails the check: {report:?}");
        }
    }
});
