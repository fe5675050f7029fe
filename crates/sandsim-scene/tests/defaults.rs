//! A scene file that leaves everything out gets the documented defaults: 1 ms
//! steps for 1 s under 9.81 m/s^2 down with rapier's 4 substeps, the paper's
//! glass beads with the quasi-static term alone, bodies at rest at the origin
//! that move, robots standing with the default servo gains.
use sandsim_law::{Effect, Law, MediumParams};
use sandsim_scene::model::{Motion, Ros2Mode, DEFAULT_GAINS};
use sandsim_urdf::gait::Gait;

#[test]
fn every_left_out_key_takes_its_documented_default() {
    let scene = sandsim_scene::parse(
        "[[bodies]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.02\n\n\
         [[robots]]\nurdf = \"leg.urdf\"\nfeet = [\"foot\"]\n\n[ros2]\n",
        "inline.toml",
    )
    .unwrap();
    let s = &scene.simulation;
    assert_eq!((s.timestep, s.duration, s.substeps), (0.001, 1.0, 4));
    assert_eq!(s.gravity.0, [0.0, 0.0, -9.81]);
    assert_eq!(s.tolerance, None);
    assert_eq!(s.steps(), 1000);
    let m = &scene.medium;
    let paper = MediumParams::default();
    assert_eq!(
        (m.alpha, m.friction, m.density, m.surface, m.airflow, m.drag),
        (35.0, 0.40, 1480.0, 0.0, 0.0, 0.0)
    );
    assert_eq!((m.law, m.wall_friction), (Law::Normal, paper.wall_friction));
    assert_eq!(m.effects, vec![Effect::QuasiStatic]);
    assert_eq!(m.floor, None);
    let b = &scene.bodies[0];
    assert_eq!(b.motion, Motion::Dynamic);
    assert_eq!((b.position.0, b.velocity.0), ([0.0; 3], [0.0; 3]));
    assert_eq!((b.mass, b.resolution, b.tolerance), (None, None, None));
    let r = &scene.robots[0];
    assert_eq!(r.gains, DEFAULT_GAINS);
    assert_eq!((r.controller.start, &r.controller.gait), (0.0, &Gait::Hold));
    assert!(!r.fixed && r.name.is_none() && r.link_resolution.is_empty());
    let ros2 = scene.ros2.as_ref().unwrap();
    assert_eq!((ros2.domain_id, ros2.publish_rate), (0, 100.0));
    assert_eq!((ros2.mode, ros2.pace()), (Ros2Mode::FreeRun, Some(1.0)));
    // The scene's medium for the law: g from the scene's gravity.
    let medium = scene.law_medium().unwrap();
    assert_eq!(
        medium.pressure_gradient(),
        35.0 * 0.40 * 1480.0 * 9.81,
        "K = alpha mu rho g"
    );
}

#[test]
fn a_gait_takes_its_defaults_and_its_angles_in_degrees() {
    let scene = sandsim_scene::parse(
        "[[robots]]\nurdf = \"leg.urdf\"\nfeet = [\"foot\"]\n\
         [robots.controller]\ntype = \"tripod\"\nstart = 0.5\nstance_sweep_deg = 90.0\n\
         tripod_a = [\"a\"]\ntripod_b = [\"b\"]\n",
        "inline.toml",
    )
    .unwrap();
    let c = &scene.robots[0].controller;
    assert_eq!(c.start, 0.5);
    assert_eq!(
        c.gait,
        Gait::Tripod {
            period: 1.0,
            stance_sweep: 90f64.to_radians(),
            duty: 0.5,
            tripod_a: vec!["a".to_string()],
            tripod_b: vec!["b".to_string()],
            direction: 1.0,
        }
    );
}
