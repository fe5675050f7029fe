//! The closed forms a body's run is compared with: the quasi-static force of
//! an upright sphere, cylinder or cone, and the exact final depth of a drop.

use nalgebra::{Isometry3, Vector3};
use sandsim_exact::analytic::Intruder;
use sandsim_exact::impact::{LinearImpact, SphereDrag, SphereImpact};
use sandsim_law::{Effect, FacetMesh, Law, Medium};

use crate::check::Shape;

/// The closed form of an upright (axis along z) sphere, cylinder or cone at
/// `world_from_body`.
pub fn upright_intruder(shape: &Shape, world_from_body: &Isometry3<f64>) -> Option<Intruder> {
    let axis = world_from_body.rotation * Vector3::z();
    let upright = (axis - Vector3::z()).norm() < 1e-9;
    match *shape {
        Shape::Sphere { radius } => Some(Intruder::Sphere { radius }),
        Shape::Cylinder { radius, height } if upright => {
            Some(Intruder::Cylinder { radius, height })
        }
        Shape::Cone { radius, height } if upright => Some(Intruder::Cone {
            half_angle: (radius / height).atan(),
            height,
        }),
        _ => None,
    }
}

/// A body about to fall into the bed, as the exact impact solution sees it.
pub struct FallingBody<'a> {
    /// Its closed form.
    pub intruder: &'a Intruder,
    /// Its facets (their lowest point sets the drop height).
    pub facets: &'a FacetMesh,
    /// Its pose, m.
    pub world_from_body: &'a Isometry3<f64>,
    /// Velocity of its origin, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
}

/// The exact final depth of a body falling vertically onto the bed, m: an
/// upright sphere or flat cylinder, without rotation or side motion, under
/// the normal law and vertical `gravity` (m/s^2), stopping above any `floor`
/// (m). `None` where no exact solution applies.
pub fn exact_depth(
    medium: &Medium,
    gravity: &Vector3<f64>,
    floor: Option<f64>,
    drop: &FallingBody,
) -> Option<f64> {
    let vertical = gravity.xy().norm() == 0.0
        && drop.velocity.xy().norm() == 0.0
        && drop.angular_velocity.norm() == 0.0
        && drop.velocity.z <= 0.0
        && medium.law() == Law::Normal
        && medium.has(Effect::QuasiStatic)
        && !medium.has(Effect::TangentialFriction);
    if !vertical {
        return None;
    }
    let g = gravity.norm();
    let k = medium.pressure_gradient();
    let c_rho = if medium.has(Effect::InertialDrag) {
        medium.drag_density()
    } else {
        0.0
    };
    // Height of the lowest point above the surface, and speed at the surface.
    let height = lowest_point(drop.facets, drop.world_from_body) - medium.surface();
    if height < 0.0 {
        return None; // starts in the sand: not a drop
    }
    let v0 = (drop.velocity.z * drop.velocity.z + 2.0 * g * height).sqrt();
    let mass = drop.mass;
    let depth = match *drop.intruder {
        Intruder::Cylinder { radius, .. } => {
            let area = std::f64::consts::PI * radius * radius;
            LinearImpact::new(mass, g, k * area, c_rho * area, v0)
                .ok()?
                .depth()
                .ok()?
        }
        Intruder::Sphere { radius } => {
            let drag = if c_rho > 0.0 {
                SphereDrag::Element { c_rho }
            } else {
                SphereDrag::None
            };
            SphereImpact::new(mass, g, radius, k, drag, v0)
                .ok()?
                .depth()
                .ok()?
        }
        Intruder::Cone { .. } => return None,
    };
    match floor {
        Some(floor) if medium.surface() - depth <= floor => None,
        _ => Some(depth),
    }
}

/// World height of the lowest vertex of `facets` at `pose`, m.
pub fn lowest_point(facets: &FacetMesh, pose: &Isometry3<f64>) -> f64 {
    let down_in_body = pose.rotation.inverse() * -Vector3::z();
    pose.translation.vector.z - facets.support(&down_in_body)
}
