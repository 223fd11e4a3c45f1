//! `delone plot` (not written yet).

use super::{CliResult, PlotArgs};

pub fn run(args: PlotArgs) -> CliResult {
    let _ = args;
    Err("'delone plot' is not implemented yet".into())
}
