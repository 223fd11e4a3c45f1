//! The `delone` command. Every error is one line on stderr and exit status 2.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = delone::cli::Cli::parse();
    match delone::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("delone: error: {e}");
            ExitCode::from(2)
        }
    }
}
