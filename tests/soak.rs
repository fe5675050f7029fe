//! The default hexapod walks an hour of simulated time at dt = 1 ms with its
//! energy bounded, no non-finite state, memory flat and its outputs
//! complete. Ignored (an hour of simulated time is minutes of wall time even
//! optimised); run once, its figures in docs/robustness.md:
//! `cargo test --release -p sandsim-acceptance --test soak -- --ignored --nocapture`
//! (`SANDSIM_SOAK_SECONDS` shortens it).
use sandsim_scene::{FootSample, Observer, ObserverError, Outputs, Recorder, RobotSample, Sim};

/// Length of a window over which the largest energy is compared, s.
const WINDOW: f64 = 600.0;

/// The robot's kinetic energy (J), its mechanical energy (kinetic plus
/// gravitational, J, from rapier's bodies) and the base height (m), per
/// window of [`WINDOW`] s.
#[derive(Default)]
struct Energy {
    windows: Vec<Window>,
    /// Largest non-finite-free step count (every step is checked).
    steps: usize,
}

#[derive(Clone, Copy, Debug)]
struct Window {
    end: f64,
    kinetic_max: f64,
    mechanical_min: f64,
    mechanical_max: f64,
    height_min: f64,
    height_max: f64,
    /// Resident memory at the window's end, kB (/proc/self/status).
    resident_kb: u64,
}

fn resident_kb() -> u64 {
    // VmRSS of /proc/self/status, in kB (Linux).
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}

impl Observer for Energy {
    fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let (dt, gravity) = (sim.timestep() as f32, sim.world().gravity);
        let mut kinetic = 0.0;
        let mut potential = 0.0;
        for (_, handle) in sim.robots()[0].links() {
            let body = &sim.world().bodies[*handle];
            kinetic += body.kinetic_energy() as f64;
            potential += body.gravitational_potential_energy(dt, gravity) as f64;
        }
        let height = sim.base_position(0).z;
        if !(kinetic.is_finite() && potential.is_finite() && height.is_finite()) {
            return Err(ObserverError(format!(
                "non-finite state at t = {}",
                sim.time()
            )));
        }
        self.steps += 1;
        let time = sim.time();
        let mechanical = kinetic + potential;
        let open = self.windows.last().is_none_or(|w| time > w.end + 1e-9);
        if open {
            if let Some(w) = self.windows.last_mut() {
                w.resident_kb = resident_kb();
            }
            self.windows.push(Window {
                end: (time / WINDOW).ceil() * WINDOW,
                kinetic_max: kinetic,
                mechanical_min: mechanical,
                mechanical_max: mechanical,
                height_min: height,
                height_max: height,
                resident_kb: 0,
            });
        }
        let w = self.windows.last_mut().expect("a window");
        w.kinetic_max = w.kinetic_max.max(kinetic);
        w.mechanical_min = w.mechanical_min.min(mechanical);
        w.mechanical_max = w.mechanical_max.max(mechanical);
        w.height_min = w.height_min.min(height);
        w.height_max = w.height_max.max(height);
        Ok(())
    }

    fn finish(&mut self, _: &mut Sim) -> Result<(), ObserverError> {
        if let Some(w) = self.windows.last_mut() {
            w.resident_kb = resident_kb();
        }
        Ok(())
    }
}

#[test]
#[ignore = "an hour of simulated time: run once with --release (docs/robustness.md)"]
fn the_hexapod_walks_an_hour_with_its_energy_bounded() {
    let seconds: f64 = std::env::var("SANDSIM_SOAK_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3600.0);
    let scene = sandsim_acceptance::robot_scene("hexapod", 1e-3, seconds);
    let mut sim = Sim::build(&scene).unwrap();
    let start_kb = resident_kb();
    let started = std::time::Instant::now();
    let mut recorder = Recorder::new(&sim);
    let mut energy = Energy::default();
    sim.run(&mut [&mut recorder, &mut energy]).unwrap();
    let wall = started.elapsed().as_secs_f64();
    let recording = recorder.finish(&sim);
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("soak");
    let mut outputs = Outputs::open(&out).unwrap();
    sandsim::run::write_outputs(&recording, sim.medium(), &mut outputs).unwrap();
    let files = outputs.commit().unwrap();

    println!(
        "{seconds} s simulated at 1 ms in {wall:.1} s wall ({:.2}x real time)",
        seconds / wall
    );
    println!("resident memory after the build {start_kb} kB");
    println!("window end (s) | kinetic max (J) | mechanical min..max (J) | base z min..max (m) | resident (kB)");
    for w in &energy.windows {
        println!(
            "{:.0} | {:.4} | {:.3}..{:.3} | {:.4}..{:.4} | {}",
            w.end,
            w.kinetic_max,
            w.mechanical_min,
            w.mechanical_max,
            w.height_min,
            w.height_max,
            w.resident_kb
        );
    }
    let r = &recording.robots[0];
    println!("distance {:.3} m, work {:.1} J", r.distance, r.work);

    assert_eq!(energy.steps, recording.steps, "every step checked finite");
    assert_eq!(recording.steps, (seconds / 1e-3).round() as usize);
    // A numerical instability grows geometrically; a steady gait's windows
    // (hundreds of strides each) agree to the spread of their strides. The
    // first window holds the start (standing, then the first strides).
    let first = energy.windows[0];
    for w in &energy.windows[1..] {
        assert!(
            w.kinetic_max <= 2.0 * first.kinetic_max,
            "{w:?} against {first:?}"
        );
        assert!(
            w.mechanical_max - w.mechanical_min
                <= 2.0 * (first.mechanical_max - first.mechanical_min),
            "{w:?} against {first:?}"
        );
        // Neither sinking through the bed nor rising out of it.
        assert!(
            w.height_min > first.height_min - 0.02 && w.height_max < first.height_max + 0.02,
            "{w:?}"
        );
    }
    // Memory flat after the first window but for the recording, which keeps
    // at most MAX_SAMPLES robot samples spread over the run (each with its
    // feet's vector and the allocator's 16 bytes): it fills as the run goes.
    let feet = recording.robots[0].feet.len();
    let samples_kb = (sandsim_scene::MAX_SAMPLES
        * (std::mem::size_of::<RobotSample>() + feet * std::mem::size_of::<FootSample>() + 16))
        / 1024;
    println!("the recording's samples at most {samples_kb} kB");
    let settled = energy.windows[0].resident_kb;
    let last = energy.windows.last().expect("a window").resident_kb;
    assert!(
        last <= settled + samples_kb as u64,
        "resident {settled} kB -> {last} kB (the samples {samples_kb} kB)"
    );
    // The outputs complete: the summary parses, the CSV has every sample.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], recording.steps);
    let csv = std::fs::read_to_string(out.join("robot_hexapod.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + r.samples.len());
    assert!(files.iter().any(|f| f.ends_with("feet_hexapod.svg")));
}
