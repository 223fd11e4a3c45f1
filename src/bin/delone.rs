//! The `delone` command. Every error is one line on stderr and exit status 2.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = delone::cli::Cli::parse();
    match delone::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            // One line whatever the message holds (a file name or a string from the file
            // with a line break in it): line breaks are shown escaped.
            let msg = e.to_string().replace('\r', "\\r").replace('\n', "\\n");
            delone::errln!("delone: error: {msg}");
            ExitCode::from(2)
        }
    }
}
