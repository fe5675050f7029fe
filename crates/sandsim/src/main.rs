//! `sandsim`: see `sandsim --help` and the README.
use std::process::ExitCode;

use clap::Parser;

use sandsim::cli::{run, Cli};
use sandsim::failure::Failure;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(Failure::Input(message)) => {
            eprintln!("sandsim: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Runtime(e))
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) =>
        {
            // The reader went away (e.g. `| head`): not an error of ours.
            ExitCode::SUCCESS
        }
        Err(Failure::Runtime(e)) => {
            eprintln!("sandsim: {e:#}");
            ExitCode::from(1)
        }
    }
}
