//! `sandsim run` and the default job: a world stepped with the recording, the
//! ROS 2 link where asked for, and a progress bar; then its files and summary.

use std::path::Path;
use std::time::Instant;

use sandsim_law::Medium;
use sandsim_ros2::link::{LinkError, Ros2Link};
use sandsim_scene::model::Ros2;
use sandsim_scene::{Observer, Outputs, Recorder, Recording, Scene, Sim, SimError};

use crate::failure::Failure;
use crate::plot::{xy_plot, Series};
use crate::report::print_report;
use crate::text::summary_text;

/// What a run is asked for beyond its scene.
pub struct RunOptions<'a> {
    /// How the world is named in the text summary.
    pub label: &'a str,
    /// Folder for the summary, CSVs and plots.
    pub out: &'a Path,
    /// Print the JSON summary instead of the text.
    pub json: bool,
    /// Start the ROS 2 bridge with these settings.
    pub ros2: Option<Ros2>,
    /// Record the bridge's messages to this MCAP file.
    pub record: Option<&'a Path>,
}

/// A simulation's error at the command line: bad input is status 2.
pub fn sim_failure(file: &Path, e: SimError) -> Failure {
    match e {
        SimError::Scene(e) => Failure::Input(e.to_string()),
        SimError::NonFinite { .. } => Failure::Runtime(e.into()),
        SimError::Observer(e) => Failure::Runtime(anyhow::anyhow!("{}: {e}", file.display())),
    }
}

/// Opens the output folder `out` before any work, so that an unusable one
/// is found first (bad input: status 2). A `shared` folder is one that
/// other commands write into too ([`Outputs::open_shared`]).
pub(crate) fn open_outputs(out: &Path, shared: bool) -> Result<Outputs, Failure> {
    let opened = if shared {
        Outputs::open_shared(out)
    } else {
        Outputs::open(out)
    };
    opened.map_err(|e| {
        Failure::Input(format!(
            "--out: {}",
            sandsim_law::input::one_line(&e.to_string())
        ))
    })
}

/// Runs `scene` to its duration, writes its files and prints its summary.
pub fn run_world(scene: &Scene, options: &RunOptions) -> Result<(), Failure> {
    let mut sim = Sim::build(scene)?;
    // An unusable --out is found before the simulation, not after it (and
    // after the build: bad input writes nothing, not even the folder).
    let mut outputs = open_outputs(options.out, false)?;
    for note in sim.notes() {
        eprintln!("sandsim: note: {}: {note}", scene.file.display());
    }
    let mut recorder = Recorder::new(&sim);
    // The ROS 2 bridge and the MCAP recording, only where asked for.
    let mut link = if options.ros2.is_some() || options.record.is_some() {
        Some(
            Ros2Link::start(&sim, options.ros2.as_ref(), options.record).map_err(|e| match e {
                LinkError::Bridge(e) => {
                    Failure::Input(format!("{}: ros2: {e}", scene.file.display()))
                }
                LinkError::Record(e) => Failure::Runtime(anyhow::anyhow!("--record: {e}")),
            })?,
        )
    } else {
        None
    };
    let name = scene
        .file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let started = Instant::now();
    {
        let mut bar = crate::progress::Progress::new(&name, true);
        let mut observers: Vec<&mut dyn Observer> = vec![&mut recorder];
        if let Some(link) = &mut link {
            observers.push(link);
        }
        observers.push(&mut bar);
        sim.run(&mut observers)
            .map_err(|e| sim_failure(&scene.file, e))?;
    }
    let wall_time = started.elapsed().as_secs_f64();
    let recording = recorder.finish(&sim);
    write_outputs(&recording, sim.medium(), &mut outputs)?;
    let written = outputs.commit().map_err(|e| Failure::Runtime(e.into()))?;
    let summary = options
        .json
        .then(|| serde_json::to_value(recording.summary()))
        .transpose()
        .map_err(anyhow::Error::from)?;
    print_report(
        summary.as_ref(),
        &summary_text(&recording, options.label, wall_time),
        &format!(
            "summary, trajectories and plots written to {}/",
            options.out.display()
        ),
        &written,
    )
}

/// Writes `summary.json`, one CSV per body, `depth.svg` and one
/// `force_<body>.svg` per body, and per robot `robot_<robot>.csv` (base
/// position and each foot's force and depth against time) and
/// `feet_<robot>.svg` (each foot's vertical force against time) into `out`;
/// staged in `out` until its commit.
pub fn write_outputs(run: &Recording, medium: &Medium, out: &mut Outputs) -> Result<(), Failure> {
    let io = |e: sandsim_scene::WriteError| Failure::Runtime(e.into());
    run.write_summary(out).map_err(io)?;
    let stems = run.body_stems();
    for (i, b) in run.bodies.iter().enumerate() {
        run.write_body_csv(out, i, &stems[i]).map_err(io)?;
        let force_path = out
            .path_for(&format!("force_{}.svg", stems[i]))
            .map_err(io)?;
        let mut series = vec![Series {
            label: format!("{}: granular force (vertical)", b.name),
            // In the sand only: above it the force is zero.
            points: b
                .samples
                .iter()
                .filter(|s| s.force_depth >= 0.0)
                .map(|s| (s.force_depth, s.force.z))
                .collect(),
            markers: false,
            color: i,
        }];
        if let Some(intruder) = b.intruder {
            let k = medium.pressure_gradient();
            let max = b.max_depth.max(0.0);
            let analytic = (0..=200)
                .map(|j| {
                    let z = max * j as f64 / 200.0;
                    (z, intruder.force(medium.law(), k, z))
                })
                .collect();
            series.push(Series {
                label: "analytic quasi-static F(z)".into(),
                points: analytic,
                markers: false,
                color: i + 1,
            });
        }
        xy_plot(
            &force_path,
            &format!("{}: granular force against depth", b.name),
            "depth of the lowest point (m)",
            "vertical granular force (N)",
            &series,
        )?;
    }
    let robot_stems = run.robot_stems();
    for (i, r) in run.robots.iter().enumerate() {
        run.write_robot_csv(out, i, &robot_stems[i]).map_err(io)?;
        let plot = out
            .path_for(&format!("feet_{}.svg", robot_stems[i]))
            .map_err(io)?;
        let series: Vec<Series> = r
            .feet
            .iter()
            .enumerate()
            .map(|(k, f)| Series {
                label: f.link.clone(),
                points: r
                    .samples
                    .iter()
                    .map(|s| (s.time, s.feet[k].force.z))
                    .collect(),
                markers: false,
                color: k,
            })
            .collect();
        xy_plot(
            &plot,
            &format!("{}: vertical granular force on each foot", r.name),
            "time (s)",
            "vertical granular force (N)",
            &series,
        )?;
    }
    if run.bodies.is_empty() {
        return Ok(());
    }
    let depth_path = out.path_for("depth.svg").map_err(io)?;
    let series: Vec<Series> = run
        .bodies
        .iter()
        .enumerate()
        .map(|(i, b)| Series {
            label: b.name.clone(),
            points: b.samples.iter().map(|s| (s.time, s.depth)).collect(),
            markers: false,
            color: i,
        })
        .collect();
    xy_plot(
        &depth_path,
        "depth of the lowest point against time",
        "time (s)",
        "depth (m)",
        &series,
    )?;
    Ok(())
}

/// Simulates `scene` to its duration with the recording alone.
pub fn simulate(scene: &Scene) -> Result<Recording, Failure> {
    sandsim_scene::simulate(scene, &mut []).map_err(|e| sim_failure(&scene.file, e))
}
