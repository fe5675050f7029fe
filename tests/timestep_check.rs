//! A time step too long for a world's granular dynamics is refused past its
//! hard limit (the medium's time scale `sqrt(m/(K A))` on a body or robot,
//! or fewer than ten steps to a gait phase), with one line naming
//! `simulation.timestep` and the largest sensible step; past the sensible
//! step it is noted; the shipped worlds at their own step are neither.
use sandsim_acceptance::{robot_scene, worlds};
use sandsim_scene::{time_scales, Sim, TimeScaleKind};

/// `K = alpha mu rho g` of the paper's glass beads, N/m^3.
const K: f64 = 35.0 * 0.40 * 1480.0 * 9.81;

/// A sphere of 1.27 cm radius and 0.07 kg whose lowest point is `height`
/// above the sand, moving at `speed` straight down, with drag (C = 2).
fn sphere(dt: f64, height: f64, speed: f64) -> sandsim_scene::Scene {
    let text = format!(
        "[simulation]\ntimestep = {dt}\nduration = {}\n\
         [medium]\neffects = [\"quasi_static\", \"inertial_drag\"]\ndrag = 2.0\n\
         [[bodies]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.0127\nmass = 0.07\n\
         position = [0.0, 0.0, {}]\nvelocity = [0.0, 0.0, {}]\n",
        10.0 * dt,
        0.0127 + height,
        -speed
    );
    sandsim_scene::parse(&text, "sphere.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn notes(scene: &sandsim_scene::Scene) -> Vec<String> {
    let sim = Sim::build(scene).unwrap_or_else(|e| panic!("{e}"));
    sim.notes().iter().map(|n| n.to_string()).collect()
}

fn refusal(scene: &sandsim_scene::Scene) -> String {
    match Sim::build(scene) {
        Ok(_) => panic!("a step of {} s was accepted", scene.simulation.timestep),
        Err(e) => {
            let line = e.to_string();
            assert_eq!(e.field, "simulation.timestep", "{line}");
            assert_eq!(line.lines().count(), 1, "{line}");
            line
        }
    }
}

#[test]
fn the_shipped_worlds_at_their_own_step_are_not_noted() {
    for world in worlds() {
        let scene = sandsim_scene::load(&world).unwrap_or_else(|e| panic!("{e}"));
        let sim = Sim::build(&scene).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            sim.notes().is_empty(),
            "{}: {:?}",
            world.display(),
            sim.notes()
        );
    }
}

#[test]
fn the_time_scales_are_those_of_the_law() {
    // The sphere: its facets' projected area is pi R^2 less the
    // tessellation's deficit (under 1e-3 at the default 1/50 of the radius).
    let sim = Sim::build(&sphere(1e-3, 0.2, 0.0)).unwrap();
    let scales = time_scales(&sim);
    let area = std::f64::consts::PI * 0.0127f64.powi(2);
    let TimeScaleKind::Stiffness { area: a, .. } = scales[0].kind else {
        panic!("{scales:?}")
    };
    assert!((a / area - 1.0).abs() < 1e-3, "{a} against {area}");
    // Rapier's mass is f32: 0.07 kg to 1e-7.
    let tau = (0.07 / (K * a)).sqrt();
    assert!((scales[0].seconds / tau - 1.0).abs() < 1e-6, "{scales:?}");
    // The drag at the speed it reaches the sand with from 20 cm, sqrt(2 g h).
    let TimeScaleKind::Drag {
        speed, coefficient, ..
    } = scales[1].kind
    else {
        panic!("{scales:?}")
    };
    assert!(
        (speed - (2.0 * 9.81 * 0.2f64).sqrt()).abs() < 1e-6,
        "{speed}"
    );
    assert!((coefficient / (2.0 * 1480.0 * a) - 1.0).abs() < 1e-12);
    // The hexapod: 5 kg over six C-legs, each projecting 8.6e-3 m^2 along
    // its x axis, the largest of its axes and the vertical (the STL's
    // triangles summed apart from the law: 8.5999998e-3 m^2 along x,
    // 3.0e-3 along y, 8.0e-3 along z).
    let sim = Sim::build(&robot_scene("hexapod", 1e-3, 0.1)).unwrap();
    let scales = time_scales(&sim);
    let TimeScaleKind::Stiffness {
        mass,
        area,
        robot: true,
        ..
    } = scales[0].kind
    else {
        panic!("{scales:?}")
    };
    // Along a collider's own axis the area is exact to rounding.
    assert!((area / (6.0 * 0.0085999998) - 1.0).abs() < 1e-6, "{area}");
    assert!((mass - 5.0).abs() < 1e-6, "{mass}");
    assert!((scales[0].seconds * 1e3 - 21.83).abs() < 0.01, "{scales:?}");
    // Its tripod's stance and swing, half a second each.
    assert_eq!(scales[1].kind, TimeScaleKind::Gait { phase: "stance" });
    assert_eq!(scales[1].seconds, 0.5);
}

#[test]
fn past_the_sands_time_scale_the_step_is_refused() {
    let tau = time_scales(&Sim::build(&sphere(1e-3, 0.05, 0.0)).unwrap())[0].seconds;
    // Just under tau: accepted, with a note on the stiffness (the drag's
    // time scale from 5 cm, m/(b v) = 47.1 ms, is longer than the step).
    let under = notes(&sphere(0.99 * tau, 0.05, 0.0));
    assert_eq!(under.len(), 1, "{under:?}");
    assert!(
        under[0].starts_with("simulation.timestep: ")
            && under[0].contains("for bodies[0] \"ball\": the sand's stiffness")
            && under[0].ends_with("the largest sensible step for this world is 6.52 ms"),
        "{under:?}"
    );
    // Just over: refused.
    let line = refusal(&sphere(1.01 * tau, 0.05, 0.0));
    assert!(line.contains("longer than tau cannot resolve"), "{line}");
    // At a quarter of tau, nothing to say.
    assert!(notes(&sphere(0.25 * tau, 0.05, 0.0)).is_empty());
}

#[test]
fn the_robots_of_the_issue_are_refused() {
    // Issue 17, item 7: the hexapod ended 85.7 m deep at 1 s, 5 m at 0.2 s.
    for dt in [1.0, 0.2] {
        let line = refusal(&robot_scene("hexapod", dt, 10.0 * dt));
        assert!(
            line.contains("for robots[0] \"hexapod\": the sand's stiffness")
                && line.contains("21.8 ms this world allows")
                && line.ends_with("the largest sensible step is 5 ms"),
            "{line}"
        );
    }
    // The quadruped's trot at 32 ms: eight steps to half a stride.
    let line = refusal(&robot_scene("quadruped", 0.032, 0.32));
    assert!(
        line.contains("its gait's half stride, 250 ms") && line.contains("25 ms this world allows"),
        "{line}"
    );
}

#[test]
fn a_fast_entry_is_noted_not_refused() {
    // At 100 m/s the drag's time scale is m / (C rho A v) = 0.467 ms: at
    // 1 ms its depth is 1 % off (docs/numerics.md), not meaningless.
    let noted = notes(&sphere(1e-3, 0.0, 100.0));
    assert_eq!(noted.len(), 1, "{noted:?}");
    assert!(
        noted[0].contains("the inertial drag as it reaches the sand, m/(b v) = 0.467 ms")
            && noted[0].ends_with("the largest sensible step for this world is 0.467 ms"),
        "{noted:?}"
    );
}

#[test]
fn the_refusal_names_the_tightest_limit() {
    // A tripod turning its legs three times a second: 0.15 s of stance, so
    // a limit of 15 ms, tighter than the sand's (its tau, ~22 ms).
    let mut scene = robot_scene("hexapod", 0.018, 0.18);
    let sandsim_urdf::gait::Gait::Tripod { period, .. } = &mut scene.robots[0].controller.gait
    else {
        panic!("the hexapod walks a tripod")
    };
    *period = 0.3;
    let line = refusal(&scene);
    assert!(
        line.contains(
            "15 ms this world allows for robots[0] \"hexapod\": its gait's stance, 150 ms"
        ),
        "{line}"
    );
}
