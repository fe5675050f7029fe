//! The text forms of a run's summary and of a scene's initial wrenches.

use sandsim_scene::{InitialWrenches, Recording};

/// The run summary as text, one line per body and two per robot;
/// `wall_time` is the stepping's wall-clock time, s.
pub fn summary_text(result: &Recording, world: &str, wall_time: f64) -> String {
    let mut text = format!(
        "{world}: {} steps of {} s ({} s simulated, {:.2} s wall, {:.1}x real time)\n",
        result.steps,
        result.timestep,
        result.duration,
        wall_time,
        result.duration / wall_time.max(1e-9)
    );
    for b in &result.bodies {
        let rest = b.time_to_rest.map_or("not at rest".to_string(), |t| {
            format!("at rest from {t:.4} s")
        });
        let exact = b
            .exact_final_depth
            .map_or(String::new(), |d| format!(" (exact {d:.6} m)"));
        text.push_str(&format!(
            "  {}: final depth {:.6} m{exact}, max depth {:.6} m, {rest}, max force {:.4} N\n",
            b.name, b.final_depth, b.max_depth, b.max_force
        ));
        if let Some(t) = b.tolerance {
            text.push_str(&format!(
                "    force tolerance {:e}: {} facets (largest checked error {:.2e})\n",
                t.requested, b.facets, t.worst_error
            ));
        }
    }
    for r in &result.robots {
        let cot = r
            .cost_of_transport
            .map_or("-".to_string(), |c| format!("{c:.2}"));
        text.push_str(&format!(
            "  robot {} ({:.3} kg): moved {:.4} m ({:.4} m/s), base sank {:.4} m, peak foot force {:.3} N, work {:.3} J, cost of transport {cot}\n",
            r.name,
            r.mass,
            r.distance,
            r.mean_speed,
            r.start_position.z - r.final_position.z,
            r.peak_foot_force(),
            r.work
        ));
        let sinkage: Vec<String> = r
            .feet
            .iter()
            .map(|f| format!("{} {:.4}", f.link, f.final_depth))
            .collect();
        text.push_str(&format!("    foot depths (m): {}\n", sinkage.join(", ")));
    }
    text
}

/// The initial wrenches of the world `world` as text.
pub fn wrenches_text(world: &str, w: &InitialWrenches) -> String {
    let mut text = format!(
        "{world}: granular wrench at the initial state (world frame; torque about the body origin)\n"
    );
    for b in &w.bodies {
        let (f, t) = (b.force, b.torque);
        text.push_str(&format!(
            "  {}: F = [{:.6}, {:.6}, {:.6}] N, T = [{:.6}, {:.6}, {:.6}] N m, {} of {} facets submerged\n",
            b.name, f[0], f[1], f[2], t[0], t[1], t[2], b.submerged_facets, b.facets
        ));
    }
    for r in &w.robots {
        text.push_str(&format!(
            "  robot {} (initial pose, each foot pressed straight down; torque about the link origin):\n",
            r.name
        ));
        for foot in &r.feet {
            let (f, t) = (foot.force, foot.torque);
            text.push_str(&format!(
                "    {}: F = [{:.6}, {:.6}, {:.6}] N, T = [{:.6}, {:.6}, {:.6}] N m, {} of {} facets submerged\n",
                foot.link, f[0], f[1], f[2], t[0], t[1], t[2], foot.submerged_facets, foot.facets
            ));
        }
    }
    text
}
