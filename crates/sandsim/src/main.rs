//! `sandsim`: see `sandsim --help` and the README.
use std::process::ExitCode;

use clap::Parser;
use sandsim::cli::{run, Cli, Failure};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(Failure::Input(message)) => {
            eprintln!("sandsim: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Runtime(e)) => {
            eprintln!("sandsim: {e:#}");
            ExitCode::from(1)
        }
    }
}
