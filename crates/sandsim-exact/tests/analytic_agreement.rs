//! At the validation resolution, the kernel reproduces the paper's closed forms
//! for all fifteen intruders to 1e-4, and the error falls with order ~2 in the
//! facet edge length.
use sandsim_exact::validation::{convergence_order, max_error, paper_intruders, sweep};
use sandsim_law::{Law, Medium};

#[test]
fn all_fifteen_intruders_agree_to_1e4() {
    let medium = Medium::default();
    let intruders = paper_intruders();
    assert_eq!(intruders.len(), 15);
    for p in &intruders {
        let samples = sweep(&medium, p, Law::Normal, p.edge_length).unwrap();
        let err = max_error(&samples);
        eprintln!("{:<22} max rel error {err:.2e}", p.label);
        // The accuracy target for the validation resolution.
        assert!(err < 1e-4, "{}: {err:e}", p.label);
        // Inscribed meshes lie inside the true surface: they always underestimate.
        assert!(samples.iter().all(|s| s.computed < s.exact), "{}", p.label);
    }
}

#[test]
fn tangential_law_matches_its_closed_forms() {
    let medium = Medium::default();
    for p in paper_intruders().iter().step_by(3) {
        let err = max_error(&sweep(&medium, p, Law::Tangential, p.edge_length).unwrap());
        eprintln!("{:<22} tangential max rel error {err:.2e}", p.label);
        // Same tessellation error as the normal law (inscribed surface, O(h^2)).
        assert!(err < 1e-4, "{}: {err:e}", p.label);
    }
}

#[test]
fn mesh_error_converges_with_order_two() {
    let medium = Medium::default();
    let intruders = paper_intruders();
    for label in ["cylinder R=1.270cm", "cone 30deg", "sphere R=2.54cm"] {
        let p = intruders.iter().find(|p| p.label == label).unwrap();
        let size = p.intruder.size();
        let (order, coarse, fine) =
            convergence_order(&medium, p, Law::Normal, size / 20.0, size / 40.0).unwrap();
        eprintln!("{label}: error {coarse:.2e} -> {fine:.2e}, order {order:.3}");
        // Inscribed polyhedra: the chord error is O(h^2); 0.15 allows for the
        // discrete ring counts (ceil) not halving exactly.
        assert!((order - 2.0).abs() < 0.15, "{label}: order {order}");
    }
}
