//! `delone reconstruct` (not written yet).

use super::{CliResult, ReconstructArgs};

pub fn run(args: ReconstructArgs) -> CliResult {
    let _ = args;
    Err("'delone reconstruct' is not implemented yet".into())
}
