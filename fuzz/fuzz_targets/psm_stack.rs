//! Oracle: a small arbitrary contour stack (`common::shapes`) is either refused by validation
//! (`ContourStack::prepare`, a typed `ContourError`) or reconstructed by the PSM
//! (`psm::reconstruct`) into a mesh that passes `mesh::check` (closed, manifold, oriented
//! outward, no self-intersection) and contains every input contour vertex at exactly its lifted
//! coordinates (nothing lost). A validated stack of at least two levels with contours, none of
//! them isolated between levels without contours, must not be refused: any `PsmError` fails
//! the run, unless `DELONE_FUZZ_LENIENT=1` is set (then only panics and
//! wrong `Ok`s fail, to keep exploring past a known refusal).
#![no_main]

#[path = "common/shapes.rs"]
mod shapes;

use delone::contour::ValidationOptions;
use delone::mesh::check;
use libfuzzer_sys::fuzz_target;
use std::collections::HashSet;

fuzz_target!(|spec: shapes::StackSpec| {
    let Some(mut stack) = spec.stack(4, 3) else {
        return;
    };
    if stack.prepare(&ValidationOptions::default()).is_err() {
        return;
    }
    match delone::psm::reconstruct(&stack, None) {
        Err(e) => {
            let lenient = std::env::var_os("DELONE_FUZZ_LENIENT").is_some();
            // The only refusals a validated stack may get: fewer than two levels with
            // contours, or a level with contours between levels (or ends) without any.
            let full: Vec<bool> = stack
                .levels
                .iter()
                .map(|l| !l.contours.is_empty())
                .collect();
            let n = full.len();
            let isolated =
                (0..n).any(|i| full[i] && !(i > 0 && full[i - 1]) && !(i + 1 < n && full[i + 1]));
            let allowed = match e {
                delone::psm::PsmError::TooFewLevels(_) => full.iter().filter(|&&f| f).count() < 2,
                delone::psm::PsmError::IsolatedLevel { .. } => isolated,
                _ => false,
            };
            assert!(lenient || allowed, "validated stack refused: {e}");
        }
        Ok(rec) => {
            assert!(
                stack
                    .levels
                    .iter()
                    .filter(|l| !l.contours.is_empty())
                    .count()
                    >= 2
            );
            let report = check(&rec.mesh);
            assert!(report.is_ok(), "PSM mesh fails the check: {report:?}");
            let have: HashSet<(u64, u64, u64)> = rec
                .mesh
                .vertices
                .iter()
                .map(|p| {
                    (
                        (p.x + 0.0).to_bits(),
                        (p.y + 0.0).to_bits(),
                        (p.z + 0.0).to_bits(),
                    )
                })
                .collect();
            for l in &stack.levels {
                for c in &l.contours {
                    for p in &c.points {
                        let key = (
                            (p.x + 0.0).to_bits(),
                            (p.y + 0.0).to_bits(),
                            (l.z + 0.0).to_bits(),
                        );
                        assert!(
                            have.contains(&key),
                            "contour vertex {p:?} at z {} lost",
                            l.z
                        );
                    }
                }
            }
        }
    }
});
