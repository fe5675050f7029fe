//! Summing a whole group of facets in closed form (groups wholly submerged and
//! wholly leading or trailing) gives the wrench and the counters of visiting
//! every facet, to rounding, in any pose and twist (under RFT: for bodies
//! moving straight down or up, the only motion its closed form covers).
use nalgebra::{Isometry3, Vector3};
use sandsim_law::{
    evaluate, evaluate_with, BodyState, EvalOptions, FacetMesh, Law, Medium, MediumParams, TriMesh,
};

/// (name, mesh, size in m, extra depth of the body origin in m, least share
/// of the facets that the states below sum by groups)
fn bodies() -> Vec<(&'static str, FacetMesh, f64, f64, f64)> {
    let mesh = |m: TriMesh| FacetMesh::new(m).unwrap();
    vec![
        // 24 648 facets: about half of them in whole groups over the states below.
        (
            "sphere",
            mesh(TriMesh::sphere(0.05, 0.002).unwrap()),
            0.05,
            0.0,
            0.4,
        ),
        // Side facets span the height and radiate from the cap centres: every
        // group is too large to lie wholly on one side; the lanes do it all.
        (
            "cylinder",
            mesh(TriMesh::cylinder(0.02, 0.08, 0.002).unwrap()),
            0.04,
            0.0,
            0.0,
        ),
        (
            "box foot",
            mesh(TriMesh::cuboid(Vector3::new(0.06, 0.04, 0.02), 0.002).unwrap()),
            0.03,
            0.0,
            0.4,
        ),
        // A foot whose body origin is far from its mesh (a link frame at the
        // hip): the closed form's h0 and u . c are large and nearly cancel.
        (
            "offset sphere",
            mesh(
                TriMesh::sphere(0.03, 0.002)
                    .unwrap()
                    .transformed(&Isometry3::translation(0.2, -0.1, -0.3)),
            ),
            0.03,
            // the offset's length: the sphere is below the origin's depth
            0.374,
            0.4,
        ),
    ]
}

fn states(size: f64, extra: f64) -> Vec<BodyState> {
    let mut out = Vec::new();
    for (i, depth) in [0.3, 1.0, 3.0].into_iter().enumerate() {
        for (j, tilt) in [
            Vector3::zeros(),
            Vector3::new(0.4, -0.2, 0.1),
            Vector3::new(-1.2, 0.7, 2.0),
        ]
        .into_iter()
        .enumerate()
        {
            for (v, w) in [
                (Vector3::new(0.0, 0.0, -0.1), Vector3::zeros()),
                (Vector3::new(0.08, 0.0, -0.05), Vector3::zeros()),
                (Vector3::new(0.03, -0.02, -0.1), Vector3::new(0.5, 2.0, 1.0)),
                (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 3.0)),
            ] {
                // Vary the height a little so that no state sits on a symmetry.
                let z = -extra - depth * size + 1e-3 * (i + 3 * j) as f64;
                out.push(BodyState {
                    world_from_body: Isometry3::new(Vector3::new(0.01, -0.02, z), tilt),
                    linear_velocity: v,
                    angular_velocity: w,
                });
            }
        }
    }
    out
}

/// Every facet through the lane loop.
const FACET_BY_FACET: EvalOptions = EvalOptions {
    kernel: sandsim_law::Kernel::Auto,
    group_sums: false,
    parallel: true,
};

/// Evaluates `body` in `state` with and without the group sums and checks
/// that they agree: the same counters, and the wrench to rounding of the
/// terms summed, `stress` the largest stress per unit depth (Pa/m).
/// Returns how many facets the groups summed.
fn agree(name: &str, medium: &Medium, body: &FacetMesh, state: &BodyState, stress: f64) -> usize {
    let each = evaluate_with(medium, body, state, &FACET_BY_FACET);
    let sums = evaluate(medium, body, state);
    assert_eq!(each.stats.grouped_facets, 0);
    assert!(!sums.stats.rejected);
    let stats = sandsim_law::EvalStats {
        grouped_facets: 0,
        ..sums.stats
    };
    assert_eq!(stats, each.stats, "{name}: {state:?}");
    // A different order of summation: a few ulps per facet, on sums
    // of up to 1e4 terms of one sign per face.
    // Rounding is relative to the terms summed, not to the net force
    // (which cancels to nothing for a box spun about a vertical
    // axis): the whole surface at the deepest point's depth.
    let deepest = -state.world_from_body.translation.vector.z + body.reach();
    let scale = stress * body.area() * deepest;
    let df = (sums.wrench.force - each.wrench.force).norm();
    let dt = (sums.wrench.torque - each.wrench.torque).norm();
    assert!(
        df <= 1e-12 * scale,
        "{name}: force off by {df:e} of {scale:e}"
    );
    // Torques about the origin: lever arms up to the reach.
    assert!(
        dt <= 1e-12 * scale * body.reach(),
        "{name}: torque off by {dt:e}"
    );
    sums.stats.grouped_facets
}

#[test]
fn group_sums_equal_the_facet_by_facet_wrench() {
    let medium = Medium::default();
    for (name, body, size, extra, share) in bodies() {
        let (mut grouped, mut visited) = (0, 0);
        for state in states(size, extra) {
            grouped += agree(name, &medium, &body, &state, medium.pressure_gradient());
            visited += body.len();
        }
        assert!(
            grouped as f64 >= share * visited as f64,
            "{name}: only {grouped} of {visited} facets were summed by groups"
        );
    }
}

/// The default medium under RFT, and the largest stress of its fit per unit
/// depth: at most 1.3 zeta (|alpha| below 1.3 on the whole (beta, gamma)
/// square), Pa/m.
fn rft_medium() -> (Medium, f64) {
    let medium = MediumParams {
        law: Law::Rft,
        ..MediumParams::default()
    }
    .validate()
    .unwrap();
    let stress = 1.3 * medium.rft_zeta();
    (medium, stress)
}

#[test]
fn under_rft_group_sums_equal_the_facet_by_facet_wrench_straight_down_or_up() {
    let (medium, stress) = rft_medium();
    for (name, body, size, extra, share) in bodies() {
        let (mut grouped, mut visited) = (0, 0);
        // The states' poses, moving straight down and straight up.
        for pose in states(size, extra).iter().map(|s| s.world_from_body) {
            for vz in [-0.1, 0.07] {
                let state = BodyState::translating(pose, Vector3::new(0.0, 0.0, vz));
                grouped += agree(name, &medium, &body, &state, stress);
                visited += body.len();
            }
        }
        assert!(
            grouped as f64 >= share * visited as f64,
            "{name}: only {grouped} of {visited} facets were summed by groups"
        );
    }
}

#[test]
fn under_rft_in_any_motion_the_groups_skipped_as_trailing_change_nothing() {
    // Sideways and turning, RFT has no closed form for a group, but a
    // group wholly submerged whose bounds say that it wholly trails adds
    // nothing and is skipped: the same counters and wrench as facet by
    // facet, with some groups skipped.
    let (medium, stress) = rft_medium();
    let mut skipped = 0;
    for (name, body, size, extra, _) in bodies() {
        for state in states(size, extra) {
            let vertical = state.angular_velocity == Vector3::zeros()
                && state.linear_velocity.xy() == nalgebra::Vector2::zeros();
            let grouped = agree(name, &medium, &body, &state, stress);
            if !vertical {
                eprintln!("{name}: {grouped} facets skipped");
                skipped += grouped;
            }
        }
    }
    assert!(skipped > 0, "no group skipped");
}
