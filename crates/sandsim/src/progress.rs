//! A progress bar on stderr while a world runs, when stderr is a terminal.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use sandsim_scene::{Observer, ObserverError, Sim};

/// Redraws a bar at most 10 times a second; clears its line when dropped.
pub struct Progress {
    enabled: bool,
    drawn: bool,
    last: Instant,
    label: String,
}

impl Progress {
    /// A bar labelled `label`, drawn only if `enabled` and stderr is a terminal.
    pub fn new(label: &str, enabled: bool) -> Self {
        Progress {
            enabled: enabled && std::io::stderr().is_terminal(),
            drawn: false,
            last: Instant::now() - Duration::from_secs(1),
            label: label.to_string(),
        }
    }
}

impl Observer for Progress {
    fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        if !self.enabled || self.last.elapsed() < Duration::from_millis(100) {
            return Ok(());
        }
        self.last = Instant::now();
        self.drawn = true;
        let fraction = sim.steps_taken() as f64 / sim.steps_total().max(1) as f64;
        let width = 30;
        let filled = ((fraction * width as f64) as usize).min(width);
        eprint!(
            "\r{} [{}{}] {:3.0}% t = {:.3} s",
            self.label,
            "#".repeat(filled),
            "-".repeat(width - filled),
            fraction * 100.0,
            sim.time()
        );
        Ok(())
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if self.drawn {
            eprint!("\r\x1b[2K");
        }
    }
}
