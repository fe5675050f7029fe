//! The worked example of the README (worlds/probes.toml): each probe's force
//! at its initial state equals its closed form.
use std::f64::consts::PI;

use nalgebra::Point3;
use sandsim_acceptance::initial_state;
use sandsim_exact::analytic;
use sandsim_law::{evaluate, Evaluation, TriMesh};
use sandsim_scene::Scene;

fn eval(s: &Scene, name: &str) -> Evaluation {
    let i = s.bodies.iter().position(|b| b.name == name).unwrap();
    let facets = sandsim_scene::body_facets(s, i).unwrap();
    evaluate(
        &s.law_medium().unwrap(),
        &facets,
        &initial_state(&s.bodies[i]),
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn probes_match_their_closed_forms() {
    let s = sandsim_scene::load(sandsim_acceptance::repo().join("worlds/probes.toml")).unwrap();
    let k = s.law_medium().unwrap().pressure_gradient();
    let body = |name: &str| s.bodies.iter().find(|b| b.name == name).unwrap();

    // Cone: apex 3 cm deep, 30 degrees, edge 0.2 mm on a 2.89 cm base radius:
    // inscribed 907-gon, area error (2 pi / 908)^2 / 6 = 8e-6.
    let cone = eval(&s, "cone");
    let exact = analytic::cone_force(k, 30f64.to_radians(), 0.05, 0.03);
    assert!(
        rel(cone.wrench.force.z, exact) < 1e-5,
        "cone {} vs {exact}",
        cone.wrench.force.z
    );

    // Sphere: lowest point 2 cm deep, default resolution R/50: the inscribed
    // UV sphere's error at z/R = 0.79 is below 4e-4 (validate prints it).
    let sphere = eval(&s, "sphere");
    let exact = analytic::sphere_force(k, 0.0254, 0.02);
    assert!(
        rel(sphere.wrench.force.z, exact) < 4e-4,
        "sphere {} vs {exact}",
        sphere.wrench.force.z
    );
    assert!(
        sphere.wrench.force.z < exact,
        "inscribed meshes underestimate"
    );

    // Foot pad from STL, wholly submerged with its top face just at the surface,
    // descending: the force is K times the column above its lower surface: its
    // own volume (divergence theorem on the STL, independent of the kernel) plus
    // the thin layer between its top face and the surface (the STL's f32
    // coordinates put the top 1e-10 m below it).
    let pad = eval(&s, "foot_pad");
    let mesh =
        TriMesh::load(&sandsim_acceptance::repo().join("robots/probes/foot_pad.stl")).unwrap();
    let volume: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize].coords);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum();
    let top = mesh.vertices.iter().map(|p| p.z).fold(f64::MIN, f64::max)
        + body("foot_pad").world_from_body().translation.z;
    let top_area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize].coords);
            ((b - a).cross(&(c - a))).z.max(0.0) / 2.0
        })
        .sum();
    let volume = volume + top_area * (s.medium.surface - top);
    assert!(
        rel(pad.wrench.force.z, k * volume) < 1e-12,
        "pad {} vs {}",
        pad.wrench.force.z,
        k * volume
    );
    assert!(pad.wrench.force.xy().norm() < 1e-12 * pad.wrench.force.z);

    // Box foot, wholly buried and moving obliquely: its faces either lead or
    // trail as a whole; each leading face contributes K z_c A along -n.
    let foot = body("box_foot");
    let e = eval(&s, "box_foot");
    let (pose, velocity) = (foot.world_from_body(), foot.velocity.vector());
    let size = [0.06, 0.04, 0.01];
    let mut force = nalgebra::Vector3::zeros();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut n = nalgebra::Vector3::zeros();
            n[axis] = sign;
            let n_world = pose.rotation * n;
            if n_world.dot(&velocity) > 0.0 {
                let centre = pose * Point3::from(n * (size[axis] / 2.0));
                let area = size[(axis + 1) % 3] * size[(axis + 2) % 3];
                force -= n_world * (k * -centre.z * area);
            }
        }
    }
    assert!(
        (e.wrench.force - force).norm() < 1e-12 * force.norm(),
        "box {:?} vs {force:?}",
        e.wrench.force
    );
    let _ = PI;
}
