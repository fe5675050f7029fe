//! Helpers for the acceptance tests: paths of the repository.
use std::path::PathBuf;

/// The repository root (the workspace folder).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every scene file under `worlds/` (subfolders included), sorted.
pub fn worlds() -> Vec<PathBuf> {
    fn collect(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("a readable folder").flatten() {
            let path = entry.path();
            if path.is_dir() {
                collect(&path, out);
            } else if path.extension().is_some_and(|x| x == "toml") {
                out.push(path);
            }
        }
    }
    let mut v = Vec::new();
    collect(&repo().join("worlds"), &mut v);
    v.sort();
    v
}

/// The example world `worlds/<name>.toml`, stepped at `dt` for `duration` s.
pub fn robot_scene(name: &str, dt: f64, duration: f64) -> sandsim_scene::Scene {
    let mut scene = sandsim_scene::load(repo().join(format!("worlds/{name}.toml")))
        .unwrap_or_else(|e| panic!("{e}"));
    scene.simulation.timestep = dt;
    scene.simulation.duration = duration;
    scene
}

/// The example world's robot with its controller replaced by `hold` from the start.
pub fn standing_scene(name: &str, dt: f64, duration: f64) -> sandsim_scene::Scene {
    let mut scene = robot_scene(name, dt, duration);
    scene.robots[0].controller = sandsim_scene::model::ControllerSpec::default();
    scene
}

/// A body's state at the start of its scene.
pub fn initial_state(body: &sandsim_scene::model::Body) -> sandsim_law::BodyState {
    sandsim_law::BodyState {
        world_from_body: body.world_from_body(),
        linear_velocity: body.velocity.vector(),
        angular_velocity: body.angular_velocity.vector(),
    }
}

/// Every body's and robot's state (positions, velocities, granular forces;
/// base, joints and foot forces) after each of `steps` steps, as bits.
pub fn trace_bits(sim: &mut sandsim_scene::Sim, steps: usize) -> Vec<u64> {
    let mut bits = Vec::new();
    for _ in 0..steps {
        sim.step().unwrap();
        for i in 0..sim.bodies().len() {
            let r = sim.body_reading(i);
            let values = r.position.iter().chain(&r.velocity).chain(&r.force);
            bits.extend(values.map(|x| x.to_bits()));
        }
        for r in 0..sim.robots().len() {
            bits.extend(sim.base_position(r).iter().map(|x| x.to_bits()));
            for j in sim.joint_states(r) {
                bits.extend([j.position.to_bits(), j.velocity.to_bits()]);
            }
            for k in 0..sim.robots()[r].feet().len() {
                bits.extend(sim.foot_wrench(r, k).force.iter().map(|x| x.to_bits()));
            }
        }
    }
    bits
}

/// The figures of a convergence `study` outside their tolerance at its
/// step `rung` (coarsest first) against its finest step. Each figure is
/// printed, and every value checked finite (a NaN would pass any bound).
pub fn outside_tolerance(
    study: &sandsim_scene::convergence::Convergence,
    rung: usize,
) -> Vec<String> {
    let mut misses = Vec::new();
    for f in &study.figures {
        assert!(
            f.values.iter().all(|v| v.is_finite()),
            "{}: {:?}",
            f.name,
            f.values
        );
        eprintln!("{}: {:.5?} {}", f.name, f.values, f.unit);
        if !f.within[rung] {
            let best = f.values[f.values.len() - 1];
            misses.push(format!("{}: {} against {best}", f.name, f.values[rung]));
        }
    }
    misses
}

/// The figures of a convergence `study` whose error at its coarsest step
/// exceeds `relative` of the finest step's value and the tolerance's
/// absolute bound (the bound at 2 ms: 5 %).
pub fn outside_at_coarsest(
    study: &sandsim_scene::convergence::Convergence,
    relative: f64,
) -> Vec<String> {
    study
        .figures
        .iter()
        .filter_map(|f| {
            let best = f.values[f.values.len() - 1];
            let allowed = (relative * best.abs()).max(f.tolerance.absolute);
            (f.errors[0].abs() > allowed).then(|| {
                format!(
                    "{} at the coarsest step: {} against {best}",
                    f.name, f.values[0]
                )
            })
        })
        .collect()
}
