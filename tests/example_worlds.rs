//! Every scene under worlds/ loads, every body builds its facet mesh, and the
//! granular wrench at the initial state is finite.
use sandsim::scene;
use sandsim_law::{evaluate, BodyState};

#[test]
fn every_world_loads_and_gives_a_finite_wrench() {
    let worlds = sandsim_acceptance::worlds();
    // drop, fluidised, probes and the six of worlds/paper/.
    assert!(worlds.len() >= 9, "{worlds:?}");
    for path in worlds {
        let s = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            !s.bodies.is_empty() || !s.robots.is_empty(),
            "{}",
            path.display()
        );
        for body in &s.bodies {
            let facets = body.facets(&s.file).unwrap_or_else(|e| panic!("{e}"));
            let state = BodyState {
                world_from_body: body.world_from_body,
                linear_velocity: body.velocity,
                angular_velocity: body.angular_velocity,
            };
            let e = evaluate(&s.medium, &facets, &state);
            assert!(e.wrench.is_finite(), "{}: {}", path.display(), body.name);
        }
    }
}
