//! A scene built or edited in code is checked as a file is: an invalid edit
//! is an error naming the field, and `Sim::build` refuses it before building
//! anything.
use sandsim_scene::model::{Body, ShapeKind, Vec3};
use sandsim_scene::{Scene, Sim};

fn ball() -> Scene {
    let mut body = Body::new("ball", ShapeKind::Sphere);
    body.radius = Some(0.02);
    body.mass = Some(0.1);
    body.position = Vec3([0.0, 0.0, 0.05]);
    Scene {
        file: "in_code.toml".into(),
        bodies: vec![body],
        ..Default::default()
    }
}

#[test]
fn an_invalid_edit_is_named_and_refused() {
    let good = ball();
    good.validate().unwrap();
    assert!(Sim::build(&good).is_ok());
    let mut bad = good.clone();
    bad.bodies[0].radius = Some(-0.02);
    let e = bad.validate().unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.file.to_str()),
        ("bodies[0].radius", Some("in_code.toml"))
    );
    assert_eq!(Sim::build(&bad).err().unwrap().field, "bodies[0].radius");
    let mut bad = good.clone();
    bad.medium.airflow = 1.0;
    assert_eq!(bad.validate().unwrap_err().field, "medium.airflow");
    let mut bad = good.clone();
    bad.simulation.gravity = Vec3([0.0, f64::NAN, -9.81]);
    assert_eq!(bad.validate().unwrap_err().field, "simulation.gravity[1]");
    let mut bad = good;
    bad.bodies[0].height = Some(0.1);
    let e = bad.validate().unwrap_err();
    assert_eq!(e.field, "bodies[0].height");
    assert!(e.message.contains("not used by shape \"sphere\""), "{e}");
}

#[test]
fn an_edited_medium_changes_the_run() {
    // Up-flow weakens the bed (K scales by 1 - U/Uc): the ball sinks deeper.
    let depth = |airflow: f64| {
        let mut scene = ball();
        scene.simulation.duration = 0.3;
        scene.medium.airflow = airflow;
        sandsim_scene::simulate(&scene, &mut []).unwrap().bodies[0].final_depth
    };
    let (still, blown) = (depth(0.0), depth(0.5));
    assert!(still > 0.0 && blown > still, "{still} m, {blown} m");
}
