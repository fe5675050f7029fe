//! Two identical runs of a robot world give bit-identical outputs: the same
//! summary, CSV files and plots, byte for byte.
use sandsim::run::write_outputs;
use sandsim_acceptance::robot_scene;
use sandsim_scene::{simulate, Outputs};

#[test]
fn two_runs_of_the_trotting_quadruped_are_bit_identical() {
    let scene = robot_scene("quadruped", 1e-3, 2.0);
    let medium = scene.law_medium().unwrap();
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("robot_reruns");
    let _ = std::fs::remove_dir_all(&out);
    let mut files = Vec::new();
    for run in ["a", "b"] {
        let result = simulate(&scene, &mut []).unwrap();
        let mut outputs = Outputs::open(&out.join(run)).unwrap();
        write_outputs(&result, &medium, &mut outputs).unwrap();
        files.push(outputs.commit().unwrap());
    }
    assert_eq!(files[0].len(), files[1].len());
    assert!(files[0].iter().any(|p| p.ends_with("robot_quadruped.csv")));
    for (a, b) in files[0].iter().zip(&files[1]) {
        assert_eq!(a.file_name(), b.file_name());
        let (x, y) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
        assert!(x == y, "{} and {} differ", a.display(), b.display());
    }
}
