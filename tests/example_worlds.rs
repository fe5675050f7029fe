//! Every scene under worlds/ loads, every body builds its facet mesh, and the
//! granular wrench at the initial state is finite.
use sandsim_acceptance::initial_state;
use sandsim_law::evaluate;

#[test]
fn every_world_loads_and_gives_a_finite_wrench() {
    let worlds = sandsim_acceptance::worlds();
    // drop, fluidised, probes and the six of worlds/paper/.
    assert!(worlds.len() >= 9, "{worlds:?}");
    for path in worlds {
        let s = sandsim_scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let medium = s.law_medium().unwrap();
        assert!(
            !s.bodies.is_empty() || !s.robots.is_empty(),
            "{}",
            path.display()
        );
        for (i, body) in s.bodies.iter().enumerate() {
            let facets = sandsim_scene::body_facets(&s, i).unwrap_or_else(|e| panic!("{e}"));
            let e = evaluate(&medium, &facets, &initial_state(body));
            assert!(e.wrench.is_finite(), "{}: {}", path.display(), body.name);
        }
    }
}
