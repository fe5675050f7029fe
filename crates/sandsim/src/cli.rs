//! The `sandsim` command line.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use sandsim_law::{try_evaluate, BodyState};
use serde_json::json;

use crate::scene::{self, SceneError};
use crate::{bench, figure, run, validate};

/// Granular ground for robot simulation: the resistive force of Brzinski,
/// Mayor & Durian (PRL 2013) on triangulated bodies. SI units, z up.
#[derive(Parser, Debug)]
#[command(name = "sandsim", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate a world in rapier3d: summary, CSV trajectories and SVG plots.
    Run {
        /// Scene file (TOML).
        world: PathBuf,
        /// Folder for summary.json, <body>.csv, depth.svg and force_<body>.svg
        /// (default: out/<world file stem>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the JSON summary instead of the text one.
        #[arg(long)]
        json: bool,
        /// Start the ROS 2 bridge (the world's [ros2] table, or its defaults:
        /// domain 0, 100 Hz, paced at real time).
        #[arg(long)]
        ros2: bool,
        /// Record the bridge's messages (ROS 2 CDR, with their schemas) to
        /// this MCAP file, with or without --ros2.
        #[arg(long, value_name = "FILE.mcap")]
        record: Option<PathBuf>,
    },
    /// The granular wrench on every body of a world at its initial state (no stepping).
    Force {
        /// Scene file (TOML).
        world: PathBuf,
        /// Print JSON: {"bodies":[{"name", "force", "torque", "facets", "submerged_facets"}]}.
        #[arg(long)]
        json: bool,
    },
    /// The paper's figures from simulations: 1 and 2 the lowering curves, 3
    /// the impact depth against U/Uc; exits 1 if a point misses the exact value.
    Figure {
        /// 1, 2 or 3.
        #[arg(value_parser = clap::value_parser!(u8).range(1..=3))]
        number: u8,
        /// Folder for the plots and figureN.json.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
        /// Print the JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// What accuracy costs in time: force error against facets and time per
    /// evaluation, final-depth error against time step, the cost of each
    /// effect and of bodies away from the sand, kernel throughput against a
    /// NumPy implementation of the same law; tables, bench.json and log-log
    /// plots (pareto.svg, dynamics.svg).
    Bench {
        /// Folder for bench.json, accuracy_and_cost.md and the plots.
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
        /// Print the JSON instead of the tables.
        #[arg(long)]
        json: bool,
        /// A short run with fewer resolutions and time steps (for tests).
        #[arg(long)]
        quick: bool,
        /// Python with NumPy for the reference implementation (default: python3).
        #[arg(long, value_name = "PATH")]
        python: Option<PathBuf>,
        /// Also replace the marked "Accuracy and cost" section of this README.
        #[arg(long, value_name = "README.md")]
        readme: Option<PathBuf>,
    },
    /// The paper's fifteen intruders against the closed forms; exits 1 on any miss.
    Validate {
        /// Folder for the plots and validate.json.
        #[arg(long, default_value = "out/validate")]
        out: PathBuf,
        /// Print the JSON summary instead of the table.
        #[arg(long)]
        json: bool,
    },
}

/// What went wrong, and with which exit status.
#[derive(Debug)]
pub enum Failure {
    /// Bad input (scene, mesh, arguments): status 2.
    Input(String),
    /// A check missed or an output could not be written: status 1.
    Runtime(anyhow::Error),
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Self {
        Failure::Input(e.to_string())
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Runtime(e)
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Runtime(e.into())
    }
}

/// Runs the command line; `Ok(true)` for success, `Ok(false)` for a failed check.
pub fn run(cli: Cli) -> Result<bool, Failure> {
    match cli.command {
        Some(Command::Force { world, json }) => force(&world, json).map(|()| true),
        Some(Command::Validate { out, json }) => run_validate(&out, json),
        Some(Command::Bench {
            out,
            json,
            quick,
            python,
            readme,
        }) => {
            let report = bench::run(&out, &bench::Options { quick, python })?;
            if let Some(readme) = &readme {
                bench::update_readme(readme, &report.markdown)?;
            }
            print_report(
                json.then_some(&report.json),
                &report.text,
                &format!("written to {}/", out.display()),
                &report.written,
            )?;
            Ok(true)
        }
        Some(Command::Figure { number, out, json }) => {
            let report = if number == 3 {
                figure::impact(&out, &figure::FIGURE3_AIRFLOWS)?
            } else {
                figure::lowering(number, &out)?
            };
            print_report(
                json.then_some(&report.json),
                &report.text,
                &format!("written to {}/", out.display()),
                &report.written,
            )?;
            Ok(report.passed)
        }
        Some(Command::Run {
            world,
            out,
            json,
            ros2,
            record,
        }) => {
            let mut scene = scene::load(&world)?;
            if record.is_some() && scene.robots.is_empty() {
                return Err(Failure::Input(format!(
                    "{}: --record: the recording holds robots' feet and joints: this world has no [[robots]]",
                    world.display()
                )));
            }
            scene.record = record;
            if ros2 && scene.ros2.is_none() {
                if scene.robots.is_empty() {
                    return Err(Failure::Input(format!(
                        "{}: --ros2: the bridge publishes robots' feet and joints: this world has no [[robots]]",
                        world.display()
                    )));
                }
                scene.ros2 = Some(scene::Ros2::default());
            }
            let out = out.unwrap_or_else(|| default_out(&world));
            run_world(&scene, &world.display().to_string(), &out, json).map(|()| true)
        }
        None => {
            // The built-in default world: the hexapod walking on sand.
            // Its robot is found from the source tree's worlds/ folder, or
            // else from ./worlds (a binary run elsewhere says what it missed).
            let built = Path::new(DEFAULT_WORLD_PATH);
            let path = if built.exists() {
                built.to_path_buf()
            } else {
                PathBuf::from("worlds/hexapod.toml")
            };
            let scene = scene::parse(DEFAULT_WORLD, &path)?;
            run_world(
                &scene,
                "built-in hexapod world (worlds/hexapod.toml)",
                &PathBuf::from("out/hexapod"),
                false,
            )
            .map(|()| true)
        }
    }
}

/// The world bare `sandsim` runs: the RHex-style hexapod's tripod gait.
pub const DEFAULT_WORLD: &str = include_str!("../../../worlds/hexapod.toml");

/// Where the default world lives in the source tree (its robots are found
/// from there).
pub const DEFAULT_WORLD_PATH: &str =
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../worlds/hexapod.toml");

/// `out/<stem of the world file>`.
fn default_out(world: &std::path::Path) -> PathBuf {
    let stem = world
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into());
    PathBuf::from("out").join(stem)
}

fn run_world(
    scene: &scene::Scene,
    label: &str,
    out: &std::path::Path,
    json: bool,
) -> Result<(), Failure> {
    let result = run::simulate(scene, true)?;
    let written = run::write_outputs(&result, &scene.medium, out)?;
    print_report(
        json.then(|| result.summary()).as_ref(),
        &run::summary_text(&result, label),
        &format!(
            "summary, trajectories and plots written to {}/",
            out.display()
        ),
        &written,
    )
}

/// Prints `json` if given, else `text`, `heading` and the files written.
fn print_report(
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

fn run_validate(out: &std::path::Path, json: bool) -> Result<bool, Failure> {
    let report = validate::run(out)?;
    print_report(
        json.then_some(&report.json),
        &report.text,
        &format!("plots and validate.json written to {}/", out.display()),
        &report.written,
    )?;
    Ok(report.passed)
}

fn force(world: &std::path::Path, json: bool) -> Result<(), Failure> {
    let scene = scene::load(world)?;
    let mut out = Vec::new();
    for body in &scene.bodies {
        let facets = body.facets(&scene.file)?;
        let state = BodyState {
            world_from_body: body.world_from_body,
            linear_velocity: body.velocity,
            angular_velocity: body.angular_velocity,
        };
        let e = try_evaluate(&scene.medium, &facets, &state).map_err(|err| {
            Failure::Input(format!("{}: {}: {err}", scene.file.display(), body.field()))
        })?;
        out.push((body.name.clone(), e, facets.len()));
    }
    let mut robots = Vec::new();
    for robot in &scene.robots {
        robots.push((robot.name.clone(), robot.initial_feet(&scene)?));
    }
    let mut stdout = std::io::stdout().lock();
    if json {
        let v3 = |v: &nalgebra::Vector3<f64>| json!([v.x, v.y, v.z]);
        let robots: Vec<_> = robots
            .iter()
            .map(|(name, feet)| {
                json!({
                    "name": name,
                    "feet": feet.iter().map(|f| json!({
                        "link": f.link,
                        "force": v3(&f.wrench.force),
                        "torque": v3(&f.wrench.torque),
                        "facets": f.facets,
                        "submerged_facets": f.submerged,
                    })).collect::<Vec<_>>(),
                })
            })
            .collect();
        let bodies: Vec<_> = out
            .iter()
            .map(|(name, e, n)| {
                json!({
                    "name": name,
                    "force": [e.wrench.force.x, e.wrench.force.y, e.wrench.force.z],
                    "torque": [e.wrench.torque.x, e.wrench.torque.y, e.wrench.torque.z],
                    "facets": n,
                    "submerged_facets": e.stats.submerged_facets,
                })
            })
            .collect();
        writeln!(
            stdout,
            "{}",
            serde_json::to_string_pretty(&json!({ "bodies": bodies, "robots": robots }))
                .context("json")?
        )?;
    } else {
        writeln!(
            stdout,
            "{}: granular wrench at the initial state (world frame; torque about the body origin)",
            world.display()
        )?;
        for (name, e, n) in &out {
            let f = e.wrench.force;
            let t = e.wrench.torque;
            writeln!(
                stdout,
                "  {name}: F = [{:.6}, {:.6}, {:.6}] N, T = [{:.6}, {:.6}, {:.6}] N m, {} of {n} facets submerged",
                f.x, f.y, f.z, t.x, t.y, t.z, e.stats.submerged_facets
            )?;
        }
        for (name, feet) in &robots {
            writeln!(
                stdout,
                "  robot {name} (initial pose, each foot pressed straight down; torque about the link origin):"
            )?;
            for foot in feet {
                let (f, t) = (foot.wrench.force, foot.wrench.torque);
                writeln!(
                    stdout,
                    "    {}: F = [{:.6}, {:.6}, {:.6}] N, T = [{:.6}, {:.6}, {:.6}] N m, {} of {} facets submerged",
                    foot.link, f.x, f.y, f.z, t.x, t.y, t.z, foot.submerged, foot.facets
                )?;
            }
        }
    }
    Ok(())
}
