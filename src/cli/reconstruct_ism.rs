//! `delone reconstruct --method ism` (not written yet).

use super::{CliResult, ReconstructArgs};

pub fn run(args: ReconstructArgs) -> CliResult {
    let _ = args;
    Err("'delone reconstruct --method ism' is not implemented yet".into())
}
