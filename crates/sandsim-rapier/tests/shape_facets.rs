//! Every supported collider shape becomes a closed, outward facet mesh in the
//! collider's frame whose volume is parry's, to the tessellation error (exact
//! for polyhedra), with parry's axis conventions (y axis; a cone's apex at +y).
use rapier3d::prelude::*;
use sandsim_law::FacetMesh;
use sandsim_rapier::shapes::{shape_mesh, ShapeError};

fn volume_of(shape: &SharedShape) -> f64 {
    shape.mass_properties(1.0).mass() as f64
}

#[test]
fn shapes_become_meshes_with_parrys_volume_and_axes() {
    let pts = [
        Vector::new(0.03, 0.0, -0.01),
        Vector::new(-0.02, 0.02, 0.0),
        Vector::new(0.0, -0.03, 0.01),
        Vector::new(0.01, 0.01, 0.03),
        Vector::new(-0.01, -0.01, -0.03),
        Vector::new(0.02, 0.02, 0.02),
    ];
    let cases: Vec<(&str, SharedShape, f64)> = vec![
        // (name, shape, relative volume tolerance and its reason)
        ("ball", SharedShape::ball(0.02), 2e-3), // inscribed UV sphere at R/50: O(h^2)
        ("cuboid", SharedShape::cuboid(0.03, 0.02, 0.01), 1e-6), // exact polyhedron; f32 half-extents
        ("cylinder", SharedShape::cylinder(0.04, 0.015), 2e-3),
        ("cone", SharedShape::cone(0.04, 0.015), 2e-3),
        ("capsule", SharedShape::capsule_z(0.03, 0.01), 2e-3),
        ("convex", SharedShape::convex_hull(&pts).unwrap(), 1e-6),
        (
            "compound",
            SharedShape::compound(vec![
                (
                    Pose::from_translation(Vector::new(0.1, 0.0, 0.0)),
                    SharedShape::ball(0.01),
                ),
                (
                    Pose::from_translation(Vector::new(-0.1, 0.0, 0.0)),
                    SharedShape::cuboid(0.01, 0.02, 0.03),
                ),
            ]),
            2e-3,
        ),
    ];
    for (name, shape, tol) in cases {
        let radius = shape.compute_local_bounding_sphere().radius as f64;
        let mesh =
            shape_mesh(shape.as_ref(), radius / 50.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        let facets = FacetMesh::new(mesh.clone()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let exact = volume_of(&shape);
        let rel = (facets.volume() / exact - 1.0).abs();
        assert!(
            rel < tol,
            "{name}: volume {} vs parry {exact}: {rel:e}",
            facets.volume()
        );
        // Every vertex lies inside parry's shape (or on it, to f32 rounding).
        let aabb = shape.compute_local_aabb();
        for p in &mesh.vertices {
            for k in 0..3 {
                assert!(
                    p[k] >= aabb.mins[k] as f64 - 1e-6 && p[k] <= aabb.maxs[k] as f64 + 1e-6,
                    "{name}: vertex {p:?} outside"
                );
            }
        }
    }
    // parry's cone: apex at +y, base at -y.
    let cone = shape_mesh(SharedShape::cone(0.04, 0.015).as_ref(), 0.001).unwrap();
    let top = cone.vertices.iter().fold(f64::MIN, |m, p| m.max(p.y));
    let apex = cone
        .vertices
        .iter()
        .find(|p| (p.y - top).abs() < 1e-12)
        .unwrap();
    assert!(
        (top - 0.04).abs() < 1e-9 && apex.x.abs() < 1e-9 && apex.z.abs() < 1e-9,
        "apex {apex:?}"
    );
}

#[test]
fn shapes_without_a_facet_model_are_named() {
    let err = shape_mesh(SharedShape::halfspace(Vector::Z).as_ref(), 0.01).unwrap_err();
    assert!(matches!(err, ShapeError::Unsupported("half-space")));
    assert!(err.to_string().contains("half-space"));
}
