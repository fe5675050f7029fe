//! For any closed convex mesh descending vertically, the normal-law force equals
//! K times the volume of the column between its lower surface and the free surface.
mod common;

use common::*;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use sandsim_law::{evaluate, FacetMesh, Medium};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn vertical_force_is_column_volume(
        angles in prop::collection::vec((-1.0f64..1.0, 0.0f64..std::f64::consts::TAU), 8..14),
        scale in (0.01f64..0.05, 0.01f64..0.05, 0.01f64..0.05),
        rpy in (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0),
        height in -0.04f64..0.04,
    ) {
        // Random points on an ellipsoid are in general position: every one is a hull vertex.
        let points: Vec<Point3<f64>> = angles
            .iter()
            .map(|&(cos_theta, phi)| {
                let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
                let v = Vector3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
                Point3::new(v.x * scale.0, v.y * scale.1, v.z * scale.2)
            })
            .collect();
        let min_gap = points
            .iter()
            .enumerate()
            .flat_map(|(i, p)| points[i + 1..].iter().map(move |q| (p - q).norm()))
            .fold(f64::INFINITY, f64::min);
        // Distinct points, so that the brute-force hull sees a proper polytope.
        prop_assume!(min_gap > 1e-3 * scale.0.min(scale.1).min(scale.2));
        let (hull_volume, _) = hull_volume_centroid(&points);
        let extent = points.iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
        // Skip nearly flat point sets: their hull is degenerate, not a body.
        prop_assume!(hull_volume > 1e-2 * extent.powi(3));
        let mesh = hull_mesh(&points);
        let body = FacetMesh::new(mesh.clone()).expect("hull is closed and outward");
        let world_from_body = pose([0.003, -0.002, height], [rpy.0, rpy.1, rpy.2]);
        let world: Vec<Point3<f64>> = mesh.vertices.iter().map(|p| world_from_body * p).collect();
        let column = column_points(&world, 0.0, &edges(&mesh));
        let volume = if column.len() >= 4 { hull_volume_centroid(&column).0 } else { 0.0 };
        let medium = Medium::default();
        let e = evaluate(&medium, &body, &descending(world_from_body, 0.05));
        let expected = medium.pressure_gradient() * volume;
        // Rounding only: both sides are exact integrals of the same polyhedron.
        let scale_force = medium.pressure_gradient() * hull_volume;
        prop_assert!((e.wrench.force.z - expected).abs() <= 1e-9 * scale_force,
            "force {} vs K V {}", e.wrench.force.z, expected);
    }
}
