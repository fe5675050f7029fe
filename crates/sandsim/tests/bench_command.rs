//! `sandsim bench` measures errors against exact values: they fall with the
//! resolution at the orders the geometry predicts, flat faces stay exact, and
//! its NumPy reference computes the same wrench as the kernel.
mod common;

use std::process::Command;

#[test]
fn errors_fall_at_the_predicted_orders_and_numpy_agrees() {
    let dir = common::workdir("bench_command");
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .args(["bench", "--quick", "--json", "--out"])
        .arg(&dir)
        .arg("--python")
        .arg(common::python())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["force"].as_array().unwrap();
    let errors = |case: &str| -> Vec<(u64, f64)> {
        rows.iter()
            .filter(|r| r["case"].as_str().unwrap().starts_with(case))
            .map(|r| (r["facets"].as_u64().unwrap(), r["error"].as_f64().unwrap()))
            .collect()
    };
    for case in ["sphere", "cylinder R", "cone"] {
        let e = errors(case);
        assert!(e.len() >= 4, "{case}: {e:?}");
        // Vertical descent: the inscribed polygon's error falls with every
        // refinement (by about 4 per halving of the edge).
        assert!(
            e.windows(2)
                .all(|w| w[1].0 > w[0].0 && w[1].1 < w[0].1 / 2.5),
            "{case}: {e:?}"
        );
    }
    let order = |case: &str| -> Option<f64> {
        v["convergence_order"]
            .as_array()
            .unwrap()
            .iter()
            .find(|o| o["case"].as_str().unwrap().starts_with(case))
            .unwrap()["order"]
            .as_f64()
    };
    // Second order in the edge descending vertically; first obliquely (the
    // leading line cuts facets); bands allow the coarse rungs' pre-asymptotics.
    for case in ["sphere", "cylinder R", "cone"] {
        let o = order(case).unwrap();
        assert!((o - 2.0).abs() < 0.2, "{case}: order {o}");
    }
    let o = order("cylinder tilted").unwrap();
    assert!((0.7..1.3).contains(&o), "tilted cylinder: order {o}");
    // The box's facets are exact: rounding at every resolution, no order.
    assert!(order("box").is_none());
    assert!(
        errors("box").iter().all(|&(_, e)| e < 1e-13),
        "{:?}",
        errors("box")
    );
    // The text reports the orders too.
    let np = &v["kernel"]["numpy_reference"];
    // Same mesh, same state, same law: only rounding differs.
    let agreement = np["agreement"].as_f64().unwrap_or(f64::NAN);
    assert!(agreement < 1e-12, "NumPy reference: {np}");
    assert!(np["ratio"].as_f64().unwrap() > 0.0);
    for f in [
        "bench.json",
        "pareto.svg",
        "dynamics.svg",
        "accuracy_and_cost.md",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let md = std::fs::read_to_string(dir.join("accuracy_and_cost.md")).unwrap();
    assert!(
        md.contains("Convergence order") && md.contains("faster"),
        "{md}"
    );
}

#[test]
fn the_readme_section_is_replaced_between_its_markers() {
    let dir = common::workdir("bench_readme");
    let readme = dir.join("README.md");
    std::fs::write(
        &readme,
        "# x\nbefore\n<!-- sandsim bench: begin -->\nold table\n<!-- sandsim bench: end -->\nafter\n",
    )
    .unwrap();
    sandsim::bench::update_readme(&readme, "new table\n").unwrap();
    assert_eq!(
        std::fs::read_to_string(&readme).unwrap(),
        "# x\nbefore\n<!-- sandsim bench: begin -->\nnew table\n<!-- sandsim bench: end -->\nafter\n"
    );
    std::fs::write(&readme, "no markers\n").unwrap();
    let e = sandsim::bench::update_readme(&readme, "t")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no section marked"), "{e}");
}
