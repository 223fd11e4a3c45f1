//! `delone check` (not written yet).

use super::{CheckArgs, CliResult};

pub fn run(args: CheckArgs) -> CliResult {
    let _ = args;
    Err("'delone check' is not implemented yet".into())
}
