//! `delone reconstruct --method psm` (not written yet).

use super::{CliResult, ReconstructArgs};

pub fn run(args: ReconstructArgs) -> CliResult {
    let _ = args;
    Err("'delone reconstruct --method psm' is not implemented yet".into())
}
