//! The bench's kernel section: facets per second of the kernel (as used and
//! its lane loop alone), the same law in NumPy, and the parallel speed-up.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{anyhow, Context, Result};
use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;
use sandsim_law::{evaluate, evaluate_with, BodyState, EvalOptions, FacetMesh, Medium};

use super::measure::seconds_per_call;
use super::schema::{
    KernelCase, KernelCases, KernelJson, NumpyCase, NumpyJson, NumpyOutput, Throughput,
};

/// The NumPy reference of the law (exact clipping, vectorised over facets):
/// `crates/sandsim/src/bench/numpy_law.py`, written beside the case it reads.
const NUMPY_SCRIPT: &str = include_str!("numpy_law.py");

use super::cost::sphere;

pub(super) struct KernelFigures {
    pub(super) json: KernelJson,
    pub(super) text: String,
}

pub(super) fn kernel_section(quick: bool, python: Option<&Path>) -> Result<KernelFigures> {
    let budget = Duration::from_millis(if quick { 20 } else { 1000 });
    let medium = Medium::default();
    let body = sphere(10_000)?;
    let n = body.len();
    let half = BodyState::translating(
        Isometry3::translation(0.0, 0.0, 0.0013),
        Vector3::new(0.0, 0.0, -0.1),
    );
    let buried = BodyState::translating(
        Isometry3::translation(0.0, 0.0, -0.2),
        Vector3::new(0.0, 0.0, -0.1),
    );
    // Tilted, descending obliquely and spinning: the leading line crosses the
    // body and every facet's lead test depends on the rotation.
    let spinning = BodyState {
        world_from_body: Isometry3::new(Vector3::zeros(), Vector3::new(0.3, 0.2, 0.0)),
        linear_velocity: Vector3::new(0.05, 0.0, -0.1),
        angular_velocity: Vector3::new(0.0, 2.0, 1.0),
    };
    let mut text = format!(
        "kernel, {n}-facet sphere, one core (facets per second = {n} / time per evaluation):
"
    );
    let mut cases = Vec::with_capacity(3);
    let mut t_half = f64::NAN;
    for (name, state) in [
        ("half_submerged", &half),
        ("buried", &buried),
        ("tilted_spinning", &spinning),
    ] {
        let stats = evaluate(&medium, &body, state).stats;
        let time = |group_sums: bool| {
            let options = EvalOptions {
                group_sums,
                ..EvalOptions::default()
            };
            seconds_per_call(budget, || {
                black_box(evaluate_with(&medium, &body, black_box(state), &options));
            })
        };
        let (t_kernel, t_lanes) = (time(true), time(false));
        if name == "half_submerged" {
            t_half = t_kernel;
        }
        text += &format!(
            "  {}: {:.1} us = {:.2e} facets/s ({:.0} % of the facets summed by whole groups, {} clipped); the lane loop alone (every facet visited) {:.1} us = {:.2e} facets/s\n",
            name.replace('_', " "),
            t_kernel * 1e6,
            n as f64 / t_kernel,
            100.0 * stats.grouped_facets as f64 / n as f64,
            stats.clipped_facets,
            t_lanes * 1e6,
            n as f64 / t_lanes
        );
        cases.push(KernelCase {
            seconds_per_evaluation: t_kernel,
            facets_per_second: n as f64 / t_kernel,
            grouped_facets: stats.grouped_facets,
            clipped_facets: stats.clipped_facets,
            lane_loop_alone: Throughput {
                seconds_per_evaluation: t_lanes,
                facets_per_second: n as f64 / t_lanes,
            },
        });
    }
    let numpy = numpy_reference(&medium, &body, &half, python, quick);
    let numpy_json = match &numpy {
        Ok(np) => {
            let ours = evaluate(&medium, &body, &half).wrench;
            // Relative force difference, and the torque difference over the
            // torque scale |F| x radius (0.05 m): one figure for both.
            let agree = ((np.force - ours.force).norm() / ours.force.norm())
                .max((np.torque - ours.torque).norm() / ours.force.norm() / 0.05);
            text += &format!(
                "  NumPy {} (numpy_law.py), same mesh and state: {:.0} us per evaluation; sandsim is {:.0}x faster; results agree to {agree:.1e}\n",
                np.version,
                np.seconds * 1e6,
                np.seconds / t_half
            );
            NumpyJson::Ran {
                numpy: np.version.clone(),
                seconds_per_evaluation: np.seconds,
                ratio: np.seconds / t_half,
                agreement: agree,
            }
        }
        Err(e) => {
            text += &format!("  NumPy reference not run: {e:#}\n");
            NumpyJson::Failed {
                error: format!("{e:#}"),
            }
        }
    };
    let parallel = parallel_speedup(&medium, quick)?;
    if let Some(p) = &parallel {
        text += &format!("  {p}\n");
    }
    let [half_submerged, buried, tilted_spinning]: [KernelCase; 3] = cases
        .try_into()
        .map_err(|_| anyhow!("three kernel cases"))?;
    Ok(KernelFigures {
        json: KernelJson {
            facets: n,
            cases: KernelCases {
                half_submerged,
                buried,
                tilted_spinning,
            },
            numpy_reference: numpy_json,
            parallel,
        },
        text,
    })
}

#[cfg(feature = "parallel")]
pub(super) fn parallel_speedup(medium: &Medium, quick: bool) -> Result<Option<String>> {
    let budget = Duration::from_millis(if quick { 20 } else { 1000 });
    let threads = rayon::current_num_threads();
    let mut parts = Vec::new();
    for target in [100_000usize, 1_000_000] {
        if quick && target > 100_000 {
            continue;
        }
        let body = sphere(target)?;
        let half = BodyState::translating(
            Isometry3::translation(0.0, 0.0, 0.0013),
            Vector3::new(0.0, 0.0, -0.1),
        );
        // Interleaved rounds, the median ratio: the second core of a shared
        // machine comes and goes (steal time), and hits both alike.
        let mut rounds = Vec::new();
        for _ in 0..if quick { 1 } else { 7 } {
            let one_thread = EvalOptions {
                parallel: false,
                ..EvalOptions::default()
            };
            let serial = seconds_per_call(budget / 4, || {
                black_box(evaluate_with(medium, &body, black_box(&half), &one_thread));
            });
            let par = seconds_per_call(budget / 4, || {
                black_box(evaluate(medium, &body, black_box(&half)));
            });
            rounds.push((serial / par, serial, par));
        }
        rounds.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (_, serial, par) = rounds[rounds.len() / 2];
        parts.push(format!(
            "{} facets {:.2}x ({:.0} -> {:.0} us)",
            body.len(),
            serial / par,
            serial * 1e6,
            par * 1e6
        ));
    }
    Ok(Some(format!(
        "parallel feature, {threads} threads: {}",
        parts.join(", ")
    )))
}

#[cfg(not(feature = "parallel"))]
pub(super) fn parallel_speedup(_: &Medium, _: bool) -> Result<Option<String>> {
    Ok(None)
}

pub(super) struct NumpyResult {
    pub(super) force: Vector3<f64>,
    pub(super) torque: Vector3<f64>,
    pub(super) seconds: f64,
    pub(super) version: String,
}

/// A scratch folder under the system's temporary folder, removed with
/// everything in it when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Result<Scratch> {
        let dir = std::env::temp_dir().join(format!("sandsim-bench-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Scratch(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

pub(super) fn numpy_reference(
    medium: &Medium,
    body: &FacetMesh,
    state: &BodyState,
    python: Option<&Path>,
    quick: bool,
) -> Result<NumpyResult> {
    // The script's files in a folder of their own, removed when done (not
    // in --out, whose files are only the bench's outputs).
    let scratch = Scratch::new()?;
    let out = scratch.0.as_path();
    let script = out.join("numpy_law.py");
    std::fs::write(&script, NUMPY_SCRIPT)
        .with_context(|| format!("cannot write {}", script.display()))?;
    let mesh_path = out.join("numpy_mesh.bin");
    let mut bytes = Vec::with_capacity(body.len() * 72);
    for t in (0..body.len()).map(|i| body.facet(i)) {
        for p in t {
            for c in p.coords.iter() {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    std::fs::write(&mesh_path, bytes)
        .with_context(|| format!("cannot write {}", mesh_path.display()))?;
    let rotation = state.world_from_body.rotation.to_rotation_matrix();
    let case = NumpyCase {
        triangles: mesh_path.clone(),
        rotation: rotation.matrix().transpose().as_slice().to_vec(), // row-major
        translation: state.world_from_body.translation.vector.as_slice().to_vec(),
        velocity: state.linear_velocity.as_slice().to_vec(),
        surface: medium.surface(),
        k: medium.pressure_gradient(),
        seconds: if quick { 0.2 } else { 3.0 },
    };
    let case_path = out.join("numpy_case.json");
    std::fs::write(&case_path, serde_json::to_string(&case)?)?;
    let python = python.map_or_else(|| PathBuf::from("python3"), Path::to_path_buf);
    let output = std::process::Command::new(&python)
        .arg(&script)
        .arg(&case_path)
        .output()
        .with_context(|| format!("cannot start {}", python.display()))?;
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        return Err(anyhow!(
            "{} {} failed (needs NumPy: pip install numpy, or --python PATH): {}",
            python.display(),
            "numpy_law.py",
            err.lines().last().unwrap_or("")
        ));
    }
    let v: NumpyOutput =
        serde_json::from_slice(&output.stdout).context("NumPy reference output")?;
    Ok(NumpyResult {
        force: Vector3::from(v.force),
        torque: Vector3::from(v.torque),
        seconds: v.seconds_per_evaluation,
        version: v.numpy.unwrap_or_else(|| "?".into()),
    })
}
