//! `delone slice` (not written yet).

use super::{CliResult, SliceArgs};

pub fn run(args: SliceArgs) -> CliResult {
    let _ = args;
    Err("'delone slice' is not implemented yet".into())
}
