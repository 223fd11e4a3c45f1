//! `delone info` (not written yet).

use super::{CliResult, InfoArgs};

pub fn run(args: InfoArgs) -> CliResult {
    let _ = args;
    Err("'delone info' is not implemented yet".into())
}
