//! `delone reconstruct`: dispatch by method.

use super::{CliResult, Method, ReconstructArgs};

pub fn run(args: ReconstructArgs) -> CliResult {
    match args.method {
        Method::Psm => super::reconstruct_psm::run(args),
        Method::Ism => super::reconstruct_ism::run(args),
    }
}
