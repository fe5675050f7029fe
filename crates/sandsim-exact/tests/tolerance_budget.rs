//! A requested force tolerance is met on every validation shape: the paper's
//! fifteen intruders at their validation depths and the bench's tilted
//! cylinder and box foot pushed in obliquely, at the resolution
//! `accuracy::resolution_for` chooses (states it never checked).
use sandsim_exact::accuracy::{ExactShape, cases, errors, resolution_for};
use sandsim_exact::validation::{max_error, paper_intruders, sweep};
use sandsim_law::{FacetMesh, Law, Medium};

#[test]
fn the_chosen_resolution_meets_the_tolerance_on_every_validation_shape() {
    let medium = Medium::default();
    for tolerance in [1e-2, 1e-3] {
        for p in paper_intruders() {
            let choice = resolution_for(&ExactShape::from(p.intruder), tolerance).unwrap();
            let error = max_error(&sweep(&medium, &p, Law::Normal, choice.edge_length).unwrap());
            eprintln!(
                "{tolerance:e} {}: {} facets (edge {:.3e} m), error {error:.2e} at the validation depths",
                p.label, choice.facets, choice.edge_length
            );
            assert!(error <= tolerance, "{}: {error} > {tolerance}", p.label);
        }
        for case in cases().into_iter().skip(3) {
            let choice = resolution_for(&case.shape, tolerance).unwrap();
            let facets = FacetMesh::new(case.shape.mesh(choice.edge_length).unwrap()).unwrap();
            let error = errors(&medium, &case.shape, &facets, &case.states)
                .unwrap()
                .into_iter()
                .fold(0.0, f64::max);
            eprintln!(
                "{tolerance:e} {}: {} facets, error {error:.2e}",
                case.label, choice.facets
            );
            assert!(error <= tolerance, "{}: {error} > {tolerance}", case.label);
        }
    }
}

#[test]
fn a_looser_tolerance_never_costs_more_facets() {
    let shape = ExactShape::Sphere { radius: 0.0254 };
    let facets: Vec<usize> = [3e-2, 1e-2, 3e-3, 1e-3]
        .iter()
        .map(|&t| resolution_for(&shape, t).unwrap().facets)
        .collect();
    assert!(facets.windows(2).all(|w| w[0] <= w[1]), "{facets:?}");
    // A box is exact at its coarsest mesh: 12 triangles.
    let a_box = ExactShape::Cuboid {
        size: nalgebra::Vector3::new(0.06, 0.04, 0.02),
    };
    assert_eq!(resolution_for(&a_box, 1e-9).unwrap().facets, 12);
}

#[test]
fn impossible_tolerances_are_refused_with_the_reason() {
    let shape = ExactShape::Sphere { radius: 0.0254 };
    for bad in [0.0, -1e-3, 1.0, f64::NAN] {
        let e = resolution_for(&shape, bad).unwrap_err().to_string();
        assert!(e.contains("tolerance must be a number in (0, 1)"), "{e}");
    }
    let e = resolution_for(&shape, 1e-9).unwrap_err().to_string();
    assert!(e.contains("not reached below"), "{e}");
}
