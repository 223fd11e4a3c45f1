//! `delone render` (not written yet).

use super::{CliResult, RenderArgs};

pub fn run(args: RenderArgs) -> CliResult {
    let _ = args;
    Err("'delone render' is not implemented yet".into())
}
