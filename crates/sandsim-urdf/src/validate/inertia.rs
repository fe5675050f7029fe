//! Every link's mass and inertia physically possible, and every joint
//! moving some mass: a link with mass has a positive-definite inertia tensor
//! whose principal moments satisfy the triangle inequality; a link without
//! mass (a frame) has no inertia either; the links beyond each joint that
//! moves have mass, so each degree of freedom has inertia. Without these
//! rapier's mass matrix is singular or indefinite: NaN, or a robot that
//! explodes.

use std::path::Path;

use nalgebra::{Matrix3, SymmetricEigen};

use super::tree::Tree;
use crate::urdf_rs::{self, JointType};
use crate::UrdfError;

/// Smallest principal moment of a link's inertia, as a fraction of its
/// largest: rapier diagonalises the tensor in f32 (relative rounding about
/// 1e-7), so a smaller moment may come out zero or negative there.
pub const CONDITION_MIN: f64 = 1e-6;

/// Smallest positive mass of a link, kg, and smallest principal moment of
/// its inertia, kg m^2: rapier holds them and their inverses in f32.
pub const MASS_MIN: f64 = 1e-9;
/// See [`MASS_MIN`].
pub const MOMENT_MIN: f64 = 1e-18;

/// How far the principal moments may miss the triangle inequality, as a
/// fraction of their sum: tensors printed to six digits round by up to
/// 1e-6 of their entries.
const TRIANGLE_SLACK: f64 = 1e-5;

/// Checks the inertials of `robot` (whose tree is `tree`).
pub(crate) fn check(file: &Path, robot: &urdf_rs::Robot, tree: &Tree) -> Result<(), UrdfError> {
    let fail = |link: &str, message: String| UrdfError::Inertia {
        file: file.to_path_buf(),
        link: link.to_string(),
        message,
    };
    for link in &robot.links {
        let i = &link.inertial;
        let t = &i.inertia;
        let tensor = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        if i.mass.value == 0.0 {
            if tensor != Matrix3::zeros() {
                return Err(fail(
                    &link.name,
                    "has inertia but no mass (a link without mass must have no inertia)".into(),
                ));
            }
            continue;
        }
        if i.mass.value < MASS_MIN {
            return Err(fail(
                &link.name,
                format!(
                    "mass {} kg is below the smallest rapier's f32 holds with its inverse, {MASS_MIN:e} kg (a link without mass has mass 0)",
                    sandsim_law::input::number(i.mass.value)
                ),
            ));
        }
        let mut moments = SymmetricEigen::new(tensor).eigenvalues;
        moments
            .as_mut_slice()
            .sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        let [small, mid, large] = [moments[0], moments[1], moments[2]];
        let shown = format!("principal moments {small:.6e}, {mid:.6e}, {large:.6e} kg m^2");
        if small.is_nan() || small <= CONDITION_MIN * large {
            return Err(fail(
                &link.name,
                format!(
                    "the inertia tensor is not positive definite ({shown}; the smallest must \
                     exceed {CONDITION_MIN:e} of the largest)"
                ),
            ));
        }
        if small < MOMENT_MIN {
            return Err(fail(
                &link.name,
                format!(
                    "its smallest principal moment is below the smallest rapier's f32 holds with its inverse ({shown}; at least {MOMENT_MIN:e})"
                ),
            ));
        }
        if small + mid < large - TRIANGLE_SLACK * (small + mid + large) {
            return Err(fail(
                &link.name,
                format!(
                    "no rigid body has this inertia ({shown}: the two smaller must add up to \
                     the largest at least)"
                ),
            ));
        }
    }
    // The mass beyond each link, from the leaves up (an explicit order: a
    // chain of many links must not overflow the stack).
    let mut order = vec![tree.root];
    let mut k = 0;
    while k < order.len() {
        order.extend(tree.children[order[k]].iter().map(|&j| tree.child[j]));
        k += 1;
    }
    let mut beyond = vec![0.0; robot.links.len()];
    for &l in order.iter().rev() {
        let below: f64 = tree.children[l]
            .iter()
            .map(|&j| beyond[tree.child[j]])
            .sum();
        beyond[l] = robot.links[l].inertial.mass.value + below;
    }
    if beyond[tree.root] == 0.0 {
        return Err(fail(
            &robot.links[tree.root].name,
            "the robot has no mass (no link has an <inertial> with a mass)".into(),
        ));
    }
    for (j, joint) in robot.joints.iter().enumerate() {
        if joint.joint_type != JointType::Fixed && beyond[tree.child[j]] == 0.0 {
            return Err(UrdfError::Immovable {
                file: file.to_path_buf(),
                joint: joint.name.clone(),
            });
        }
    }
    Ok(())
}
