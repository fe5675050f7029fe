//! The burrower (worlds/burrower.toml) digs deeper with every cycle until its
//! ram's effort limit stalls it, and digs more slowly in stronger sand: with
//! a higher alpha mu rho, or with a down-flow of air (U/Uc < 0).
use sandsim_acceptance::robot_scene;
use sandsim_scene::simulate;

/// Depth of the probe's tip (m) at the end of each of the 8 one-second cycles.
fn dig(alpha: f64, airflow: f64) -> Vec<f64> {
    let mut scene = robot_scene("burrower", 1e-3, 8.0);
    scene.medium.alpha = alpha;
    scene.medium.airflow = airflow;
    let run = simulate(&scene, &mut []).unwrap();
    let r = &run.robots[0];
    let probe = r.feet.iter().position(|f| f.link == "probe").unwrap();
    let depths: Vec<f64> = (1..=8)
        .map(|k| {
            let s = r
                .samples
                .iter()
                .rev()
                .find(|s| s.time <= k as f64 + 1e-9)
                .unwrap();
            s.feet[probe].depth
        })
        .collect();
    eprintln!("alpha {alpha}, U/Uc {airflow}: tip depth per cycle {depths:.4?} m");
    depths
}

#[test]
fn each_cycle_digs_deeper_and_stronger_sand_slows_it() {
    let base = dig(35.0, 0.0);
    // A 5 cm stroke per cycle: until the stall the tip gains nearly all of it
    // (the servo's compliance takes a few mm); measured 4.4-6.2 cm.
    for k in 0..5 {
        assert!(
            base[k + 1] > base[k] + 0.03,
            "cycle {}: {} -> {}",
            k + 2,
            base[k],
            base[k + 1]
        );
    }
    // The depth never decreases: the sand does not push the probe back out.
    assert!(base.windows(2).all(|w| w[1] >= w[0] - 1e-4), "{base:?}");
    let stronger = dig(45.0, 0.0);
    let down_flow = dig(35.0, -0.5);
    let (end, strong_end, flow_end) = (base[7], stronger[7], down_flow[7]);
    // The stall depth scales as 1/strength: 35/45 and 1/1.5 of the base.
    assert!(strong_end < 0.9 * end, "alpha 45: {strong_end} vs {end} m");
    assert!(flow_end < 0.9 * end, "U/Uc -0.5: {flow_end} vs {end} m");
}
