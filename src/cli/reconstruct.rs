//! `delone reconstruct`: dispatch by method.

use super::{CliResult, Method, ReconstructArgs};

pub fn run(args: ReconstructArgs) -> CliResult {
    // An option of the other method would be ignored: refuse it instead of running without it.
    let foreign: &[(&str, bool)] = match args.method {
        Method::Psm => &[
            ("--cell", args.cell.is_some()),
            ("--solver", args.solver.is_some()),
        ],
        Method::Ism => &[
            ("--overlap-threshold", args.overlap_threshold.is_some()),
            ("--no-internal-points", args.no_internal_points),
        ],
    };
    if let Some((name, _)) = foreign.iter().find(|(_, given)| *given) {
        let (method, other) = match args.method {
            Method::Psm => ("psm", "ism"),
            Method::Ism => ("ism", "psm"),
        };
        return Err(format!(
            "{name} applies to --method {other} only; it has no meaning with --method {method}"
        )
        .into());
    }
    match args.method {
        Method::Psm => super::reconstruct_psm::run(args),
        Method::Ism => super::reconstruct_ism::run(args),
    }
}
