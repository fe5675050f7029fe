//! The paper's probes as URDF robots (worlds/probes_urdf.toml), lowered by a
//! velocity servo, feel the paper's quasi-static F(z) at every depth: the
//! robot path (URDF feet, multibody joint, servo, constraint-following plugin)
//! gives the law's force, as the plain kinematic bodies do.
use sandsim_exact::analytic::Intruder;
use sandsim_scene::simulate;

#[test]
fn each_lowered_probe_feels_the_papers_force() {
    let s =
        sandsim_scene::load(sandsim_acceptance::repo().join("worlds/probes_urdf.toml")).unwrap();
    let run = simulate(&s, &mut []).unwrap();
    let medium = s.law_medium().unwrap();
    let k = medium.pressure_gradient();
    for r in &run.robots {
        let intruder = match r.name.as_str() {
            "sphere" => Intruder::Sphere { radius: 0.0254 },
            "cylinder" => Intruder::Cylinder {
                radius: 0.0127,
                height: 0.1,
            },
            "cone" => Intruder::Cone {
                half_angle: 30f64.to_radians(),
                height: 0.05,
            },
            other => panic!("unexpected robot {other}"),
        };
        let mut worst: f64 = 0.0;
        let mut pairs = r.samples.windows(2).filter(|w| w[0].feet[0].depth > 0.005);
        let count = pairs.clone().count();
        assert!(count > 1000, "{}: {count} samples in the sand", r.name);
        for w in pairs.by_ref() {
            // The force of a step was evaluated at the pose the step started from.
            let depth = w[0].feet[0].depth;
            let exact = intruder.force(medium.law(), k, depth);
            worst = worst.max((w[1].feet[0].force.z / exact - 1.0).abs());
        }
        eprintln!(
            "{}: worst relative error of F(z) below 5 mm: {worst:.2e}",
            r.name
        );
        // Measured 1.0e-3 / 6.8e-4 / 1.5e-3. Two errors add up: the facet
        // mesh (sphere and cylinder at R/50: 3.5e-4 and 6.7e-5; the cone's
        // 96-gon ~2e-4) and the depth the force is paired with: the plugin
        // evaluates at a pose predicted within the step, up to one step's
        // travel v dt = 1e-5 m away, 2e-3 of 5 mm (times the force's power of
        // z: 1 for the cylinder, up to 3 for the cone's tip).
        assert!(worst < 5e-3, "{}: {worst}", r.name);
    }
}

#[test]
fn at_its_initial_pose_a_probe_pressed_down_feels_the_papers_force() {
    // The cylinder probe's flat bottom 2 cm deep (rig at 0.13 m, the bottom
    // 0.15 m below it), as `sandsim force` reports it.
    let mut s = sandsim_scene::Scene {
        file: sandsim_acceptance::repo().join("worlds/cylinder_probe.toml"),
        ..Default::default()
    };
    let mut probe =
        sandsim_scene::model::Robot::new("robots/probes/cylinder_probe.urdf", &["probe"]);
    probe.position = sandsim_scene::model::Vec3([0.0, 0.0, 0.13]);
    probe.fixed = true;
    s.robots.push(probe);
    let wrenches = sandsim_scene::initial_wrenches(&s).unwrap();
    let medium = s.law_medium().unwrap();
    let k = medium.pressure_gradient();
    let exact = Intruder::Cylinder {
        radius: 0.0127,
        height: 0.1,
    }
    .force(medium.law(), k, 0.02);
    let f = nalgebra::Vector3::from(wrenches.robots[0].feet[0].force);
    eprintln!(
        "probe pressed 2 cm deep: {:.6e} N against {exact:.6e} N",
        f.z
    );
    // Measured 6.6e-5 low: the default edge R/50 makes the bottom a 314-gon,
    // whose area is (2 pi / 314)^2 / 6 = 6.7e-5 short of the disc's.
    assert!((f.z / exact - 1.0).abs() < 1e-4, "{} vs {exact}", f.z);
    assert!(f.x.abs() + f.y.abs() < 1e-9 * exact, "{f:?}");
}
