//! Printing a command's result: its JSON, or its text and the files it wrote.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;

use crate::failure::Failure;

/// Prints `json` if given, else `text`, `heading` and the files written.
pub fn print_report(
    json: Option<&serde_json::Value>,
    text: &str,
    heading: &str,
    written: &[PathBuf],
) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    match json {
        Some(v) => writeln!(
            stdout,
            "{}",
            serde_json::to_string_pretty(v).context("json")?
        )?,
        None => {
            write!(stdout, "{text}")?;
            writeln!(stdout, "{heading}")?;
            for f in written {
                writeln!(stdout, "  {}", f.display())?;
            }
        }
    }
    Ok(())
}
