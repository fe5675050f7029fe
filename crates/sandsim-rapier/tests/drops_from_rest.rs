//! The paper's flat cylinder released at rest above the bed (h = 5, 20,
//! 50 cm), without drag and with C = 2, falls in rapier, enters the sand
//! mid-step and stops at the exact depth of a drop from h: within 0.5 % at
//! dt = 1 ms and 0.05 % at dt = 0.1 ms. The exact solution uses the area of
//! the mesh's own bottom face, so no tessellation error hides the time error.
mod common;

use common::*;
use sandsim_exact::impact::LinearImpact;
use sandsim_rapier::GranularForces;

#[test]
fn released_above_the_bed_it_stops_at_the_exact_depth() {
    for drag in [0.0, 2.0] {
        let medium = beads(0.0, drag);
        for h in [0.05f64, 0.2, 0.5] {
            for (dt, bound) in [(1e-3f32, 5e-3), (1e-4, 5e-4)] {
                let (mut world, body, _) = cylinder_world(-h as f32, dt);
                let mut sand = GranularForces::new(medium.clone());
                let collider = world.bodies[body].colliders()[0];
                sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
                    .unwrap();
                let area = bottom_area(sand.facets(collider).unwrap());
                let exact = LinearImpact::from_drop_height(
                    MASS as f64,
                    G as f64,
                    medium.pressure_gradient() * area,
                    medium.drag_density() * area,
                    h,
                )
                .unwrap()
                .depth()
                .unwrap();
                let mut stopped = false;
                for _ in 0..((1.0 / dt) as usize) {
                    step(&mut world, &mut sand);
                    if depth(&world, body) > 0.0 && world.bodies[body].linvel().length() < 1e-7 {
                        stopped = true;
                        break;
                    }
                }
                assert!(stopped, "C={drag} h={h} dt={dt}: still moving");
                let d = depth(&world, body);
                let err = (d / exact - 1.0).abs();
                eprintln!("C = {drag}, h = {h} m, dt = {dt:.0e} s: depth {d:.7} m vs exact {exact:.7} m ({err:.1e})");
                assert!(err < bound, "C={drag} h={h} dt={dt}: {err:e}");
            }
        }
    }
}
