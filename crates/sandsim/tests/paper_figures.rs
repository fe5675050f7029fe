//! The paper's figures reproduce the closed forms: the lowering worlds hold
//! the fifteen validation intruders, their force curves read back from rapier
//! match F(z) at every airflow (figures 1 and 2), and the impact drops stop at
//! the exact depth at the ends of the U/Uc range (figure 3).
use std::path::Path;

use sandsim::assets::LOWERING_WORLDS;
use sandsim::figure;
use sandsim_exact::analytic::Intruder;
use sandsim_exact::validation::paper_intruders;
use sandsim_scene::Shape;

#[test]
fn lowering_worlds_hold_the_validation_intruders() {
    for (airflow, path, text) in LOWERING_WORLDS {
        let s = sandsim_scene::parse(text, path).unwrap();
        assert_eq!(s.medium.airflow, airflow, "{path}");
        let intruders = paper_intruders();
        assert_eq!(s.bodies.len(), intruders.len(), "{path}");
        for (i, (body, p)) in s.bodies.iter().zip(&intruders).enumerate() {
            let same = match (&s.body_shape(i).unwrap(), p.intruder) {
                (
                    Shape::Cylinder { radius, height },
                    Intruder::Cylinder {
                        radius: r,
                        height: h,
                    },
                ) => *radius == r && *height == h,
                (
                    Shape::Cone { radius, height },
                    Intruder::Cone {
                        half_angle,
                        height: h,
                    },
                ) => {
                    // The world files carry the height to 9 digits.
                    ((radius / height).atan() - half_angle).abs() < 1e-8
                        && (height / h - 1.0).abs() < 1e-8
                }
                (Shape::Sphere { radius }, Intruder::Sphere { radius: r }) => *radius == r,
                _ => false,
            };
            assert!(same, "{path}: {} is not {}", body.name, p.label);
            // Lowered from the surface, straight down.
            let [vx, vy, vz] = body.velocity.0;
            assert!(vz < 0.0 && vx == 0.0 && vy == 0.0);
        }
    }
}

#[test]
fn figure_2_collapses_every_airflow_onto_the_closed_form() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("figure2");
    let _ = std::fs::remove_dir_all(&out);
    let mut files = sandsim_scene::Outputs::open_shared(&out).unwrap();
    let report = figure::lowering(2, &mut files).unwrap();
    files.commit().unwrap();
    eprintln!("{}", report.text);
    assert!(report.passed, "{}", report.text);
    let curves = report.json["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 60, "15 intruders x 4 airflows");
    for c in curves {
        let err = c["max_relative_error"].as_f64().unwrap();
        let name = c["intruder"].as_str().unwrap();
        // The tessellation error at the default resolution, as measured by
        // `sandsim validate` (6.6e-5 cylinders and cones, 3.5e-4 spheres).
        let bound = if name.starts_with("sphere") {
            4e-4
        } else {
            1e-4
        };
        assert!(err < bound, "{c}");
    }
    for family in ["cylinders", "cones", "spheres"] {
        assert!(out.join(format!("figure2_{family}.svg")).exists());
    }
}

#[test]
fn figure_3_drops_stop_at_the_exact_depth_at_the_ends_of_the_airflow_range() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("figure3");
    let _ = std::fs::remove_dir_all(&out);
    let mut files = sandsim_scene::Outputs::open_shared(&out).unwrap();
    let report = figure::impact(&mut files, &[-1.0, 0.95]).unwrap();
    files.commit().unwrap();
    eprintln!("{}", report.text);
    assert!(report.passed, "{}", report.text);
    let points = report.json["points"].as_array().unwrap();
    assert_eq!(points.len(), 16, "2 shapes x 4 heights x 2 airflows");
    for p in points {
        let err = p["relative_error"].as_f64().unwrap().abs();
        assert!(err < figure::IMPACT_TOLERANCE, "{p}");
    }
    // Up-flow weakens the bed: every drop goes deeper at U/Uc = 0.95.
    for p in points.iter().filter(|p| p["airflow"] == -1.0) {
        let deeper = points
            .iter()
            .find(|q| q["airflow"] == 0.95 && q["body"] == p["body"])
            .unwrap();
        assert!(deeper["final_depth"].as_f64() > p["final_depth"].as_f64());
    }
    assert!(out.join("figure3_sphere.svg").exists() && out.join("figure3.json").exists());
}
