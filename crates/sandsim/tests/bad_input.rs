//! Bad input never panics: each malformed scene or mesh gives one line on
//! stderr naming the file and the field, exit status 2, and writes nothing.
use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh folder for one test, under cargo's per-target temporary directory.
fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bad_input")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn listing(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// Runs `sandsim force WORLD --json` on `scene` (plus extra files) and checks the
/// error contract; returns the stderr line.
fn rejects(name: &str, scene: &str, extra: &[(&str, &[u8])], field: &str) -> String {
    let dir = workdir(name);
    let world = dir.join("world.toml");
    std::fs::write(&world, scene).unwrap();
    for (file, bytes) in extra {
        std::fs::write(dir.join(file), bytes).unwrap();
    }
    let before = listing(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("force")
        .arg(&world)
        .arg("--json")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{name}: status {:?}, stderr {stderr}",
        out.status
    );
    assert!(out.stdout.is_empty(), "{name}: wrote to stdout");
    assert!(!stderr.contains("panicked"), "{name}: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{name}: expected one line, got {stderr:?}");
    assert!(
        lines[0].contains("world.toml"),
        "{name}: file not named: {}",
        lines[0]
    );
    assert!(
        lines[0].contains(field),
        "{name}: field {field} not named: {}",
        lines[0]
    );
    assert_eq!(listing(&dir), before, "{name}: files were written");
    lines[0].to_string()
}

const SPHERE: &str =
    "[[bodies]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.02\nvelocity = [0.0, 0.0, -0.1]\n";

#[test]
fn malformed_toml() {
    let line = rejects(
        "malformed",
        "[[bodies]\nname = \"ball\"\n",
        &[],
        "malformed TOML",
    );
    assert!(line.contains("line 1"), "{line}");
}

#[test]
fn unknown_key() {
    let line = rejects(
        "unknown_key",
        &format!("{SPHERE}radiuss = 0.03\n"),
        &[],
        "bodies[0]",
    );
    assert!(line.contains("radiuss"), "{line}");
}

#[test]
fn unknown_section_key() {
    rejects(
        "unknown_medium_key",
        &format!("[medium]\ndensty = 1480.0\n{SPHERE}"),
        &[],
        "densty",
    );
}

#[test]
fn missing_required_field() {
    rejects(
        "missing_radius",
        "[[bodies]]\nname = \"ball\"\nshape = \"sphere\"\n",
        &[],
        "bodies[0].radius",
    );
}

#[test]
fn missing_shape() {
    let line = rejects(
        "missing_shape",
        "[[bodies]]\nname = \"ball\"\nradius = 0.02\n",
        &[],
        "bodies[0]",
    );
    assert!(line.contains("shape"), "{line}");
}

#[test]
fn non_finite_number() {
    rejects(
        "nan_radius",
        "[[bodies]]\nname = \"ball\"\nshape = \"sphere\"\nradius = nan\n",
        &[],
        "bodies[0].radius",
    );
}

#[test]
fn non_finite_vector_component() {
    rejects(
        "inf_velocity",
        &SPHERE.replace("[0.0, 0.0, -0.1]", "[0.0, inf, -0.1]"),
        &[],
        "bodies[0].velocity[1]",
    );
}

#[test]
fn non_finite_medium_value() {
    rejects(
        "inf_alpha",
        &format!("[medium]\nalpha = inf\n{SPHERE}"),
        &[],
        "medium.alpha",
    );
}

#[test]
fn airflow_at_or_above_one() {
    let line = rejects(
        "airflow_one",
        &format!("[medium]\nairflow = 1.0\n{SPHERE}"),
        &[],
        "medium.airflow",
    );
    assert!(line.contains("fluidised"), "{line}");
    rejects(
        "airflow_big",
        &format!("[medium]\nairflow = 1.7\n{SPHERE}"),
        &[],
        "medium.airflow",
    );
}

#[test]
fn negative_density() {
    rejects(
        "negative_density",
        &format!("[medium]\ndensity = -1480.0\n{SPHERE}"),
        &[],
        "medium.density",
    );
}

#[test]
fn negative_size() {
    rejects(
        "negative_radius",
        &SPHERE.replace("radius = 0.02", "radius = -0.02"),
        &[],
        "bodies[0].radius",
    );
    rejects(
        "negative_box",
        "[[bodies]]\nname = \"b\"\nshape = \"box\"\nsize = [0.1, -0.1, 0.02]\n",
        &[],
        "bodies[0].size[1]",
    );
}

#[test]
fn wrong_type() {
    rejects(
        "string_radius",
        &SPHERE.replace("radius = 0.02", "radius = \"big\""),
        &[],
        "bodies[0].radius",
    );
}

#[test]
fn field_not_used_by_the_shape() {
    rejects(
        "sphere_height",
        &format!("{SPHERE}height = 0.1\n"),
        &[],
        "bodies[0].height",
    );
}

#[test]
fn duplicate_body_name() {
    rejects(
        "duplicate",
        &format!("{SPHERE}{SPHERE}"),
        &[],
        "bodies[1].name",
    );
}

fn mesh_scene(file: &str) -> String {
    format!("[[bodies]]\nname = \"foot\"\nshape = \"mesh\"\nmesh = \"{file}\"\nvelocity = [0.0, 0.0, -0.1]\n")
}

/// ASCII STL of the triangles (each given as three corners).
fn stl(triangles: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut s = String::from("solid test\n");
    for t in triangles {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for v in t {
            s.push_str(&format!("      vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid test\n");
    s.into_bytes()
}

/// A tetrahedron wound outward.
fn tetrahedron() -> Vec<[[f64; 3]; 3]> {
    let (a, b, c, d) = (
        [0.0, 0.0, 0.0],
        [0.03, 0.0, 0.0],
        [0.0, 0.03, 0.0],
        [0.0, 0.0, 0.03],
    );
    vec![[a, c, b], [a, b, d], [a, d, c], [b, c, d]]
}

#[test]
fn missing_mesh_file() {
    let line = rejects(
        "missing_mesh",
        &mesh_scene("nowhere.stl"),
        &[],
        "bodies[0].mesh",
    );
    assert!(line.contains("nowhere.stl"), "{line}");
}

#[test]
fn empty_mesh_file() {
    let line = rejects(
        "empty_mesh",
        &mesh_scene("empty.stl"),
        &[("empty.stl", b"")],
        "bodies[0].mesh",
    );
    assert!(line.contains("empty.stl"), "{line}");
}

#[test]
fn non_closed_mesh() {
    let open = stl(&tetrahedron()[..3]);
    let line = rejects(
        "open_mesh",
        &mesh_scene("open.stl"),
        &[("open.stl", &open)],
        "bodies[0].mesh",
    );
    assert!(
        line.contains("open.stl") && line.contains("closed"),
        "{line}"
    );
}

#[test]
fn inward_wound_mesh() {
    let inward: Vec<[[f64; 3]; 3]> = tetrahedron()
        .into_iter()
        .map(|[a, b, c]| [a, c, b])
        .collect();
    let line = rejects(
        "inward_mesh",
        &mesh_scene("inward.stl"),
        &[("inward.stl", &stl(&inward))],
        "bodies[0].mesh",
    );
    assert!(
        line.contains("inward.stl") && line.contains("inward"),
        "{line}"
    );
}

#[test]
fn garbage_mesh_file() {
    rejects(
        "garbage_mesh",
        &mesh_scene("junk.obj"),
        &[("junk.obj", b"v 0 0 0\nf 1 2 3\n")],
        "bodies[0].mesh",
    );
}

#[test]
fn missing_scene_file() {
    let dir = workdir("missing_scene");
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("force")
        .arg(dir.join("none.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1);
    assert!(stderr.contains("none.toml"));
}

#[test]
fn a_good_mesh_loads() {
    // The control: the same pipeline accepts the outward tetrahedron.
    let dir = workdir("good_mesh");
    std::fs::write(dir.join("tet.stl"), stl(&tetrahedron())).unwrap();
    std::fs::write(dir.join("world.toml"), mesh_scene("tet.stl")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("force")
        .arg(dir.join("world.toml"))
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["bodies"][0]["facets"], 4);
}

#[test]
fn vector_with_extra_components() {
    let line = rejects(
        "long_velocity",
        &SPHERE.replace("[0.0, 0.0, -0.1]", "[0.0, 0.0, -0.1, 5.0]"),
        &[],
        "bodies[0].velocity",
    );
    assert!(line.contains("3 components"), "{line}");
    rejects(
        "long_gravity",
        &format!("[simulation]\ngravity = [0.0, 0.0, -9.81, 12.0]\n{SPHERE}"),
        &[],
        "simulation.gravity",
    );
    rejects(
        "short_size",
        "[[bodies]]\nname = \"b\"\nshape = \"box\"\nsize = [0.1, 0.1]\n",
        &[],
        "bodies[0].size",
    );
}

#[test]
fn values_far_outside_any_physical_range() {
    rejects(
        "huge_radius",
        &SPHERE.replace("radius = 0.02", "radius = 1e100"),
        &[],
        "bodies[0].radius",
    );
    rejects(
        "tiny_radius",
        &SPHERE.replace("radius = 0.02", "radius = 1e-300"),
        &[],
        "bodies[0].radius",
    );
    rejects(
        "far_position",
        &format!("{SPHERE}position = [0.0, 0.0, -1e306]\n"),
        &[],
        "bodies[0].position[2]",
    );
    rejects(
        "fast_velocity",
        &SPHERE.replace("[0.0, 0.0, -0.1]", "[0.0, 0.0, -1e160]"),
        &[],
        "bodies[0].velocity[2]",
    );
    rejects(
        "flat_cone",
        "[[bodies]]\nname = \"c\"\nshape = \"cone\"\nheight = 0.05\nhalf_angle_deg = 89.99999999999\n",
        &[],
        "bodies[0].half_angle_deg",
    );
}

#[test]
fn friction_without_the_quasi_static_term() {
    rejects(
        "friction_alone",
        &format!("[medium]\neffects = [\"tangential_friction\"]\n{SPHERE}"),
        &[],
        "medium.effects",
    );
}

#[test]
fn unimplemented_depth_saturation() {
    rejects(
        "saturation_effect",
        &format!("[medium]\neffects = [\"quasi_static\", \"depth_saturation\"]\n{SPHERE}"),
        &[],
        "medium.effects[1]",
    );
    rejects(
        "saturation_depth",
        &format!("[medium]\nsaturation_depth = 0.1\n{SPHERE}"),
        &[],
        "medium.saturation_depth",
    );
}

#[test]
fn run_needs_the_mass_of_a_dynamic_body() {
    // `sandsim run` checks every body before stepping: nothing is written.
    let dir = workdir("run_without_mass");
    let world = dir.join("world.toml");
    std::fs::write(&world, SPHERE).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("run")
        .arg(&world)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("world.toml") && stderr.contains("bodies[0].mass"),
        "{stderr}"
    );
    assert!(!dir.join("out").exists(), "outputs were written");
}

#[test]
fn timestep_out_of_range() {
    let scene = format!("[simulation]\ntimestep = 1e-50\n{SPHERE}");
    rejects("timestep_tiny", &scene, &[], "simulation.timestep");
    let scene = format!("[simulation]\ntimestep = 5.0\n{SPHERE}");
    rejects("timestep_huge", &scene, &[], "simulation.timestep");
}

#[test]
fn too_many_steps() {
    let scene = format!("[simulation]\ntimestep = 1e-6\nduration = 1e6\n{SPHERE}");
    rejects("too_many_steps", &scene, &[], "simulation.duration");
}

#[test]
fn medium_value_beyond_any_granular_medium() {
    let scene = format!("[medium]\ndensity = 1e30\n{SPHERE}");
    rejects("density_huge", &scene, &[], "medium.density");
    let scene = format!("[medium]\nairflow = -1e300\n{SPHERE}");
    rejects("airflow_huge_downflow", &scene, &[], "medium.airflow");
}

/// A one-link-foot robot: a base on a prismatic joint to a foot whose
/// collision geometry is `foot_geometry`.
fn urdf(foot_geometry: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="leg">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision>
  </link>
  <link name="foot">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    {foot_geometry}
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="foot"/>
    <origin xyz="0 0 -0.1"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0" effort="50" velocity="0.5"/>
  </joint>
</robot>
"#
    )
}

const DISC: &str =
    r#"<collision><geometry><cylinder radius="0.02" length="0.01"/></geometry></collision>"#;

fn robot(extra: &str) -> String {
    format!(
        "[[robots]]\nurdf = \"leg.urdf\"\nposition = [0.0, 0.0, 0.2]\nfeet = [\"foot\"]\n{extra}"
    )
}

#[test]
fn robot_urdf_missing() {
    let line = rejects("robot_urdf_missing", &robot(""), &[], "robots[0].urdf");
    assert!(
        line.contains("leg.urdf") && line.contains("not found"),
        "{line}"
    );
}

#[test]
fn robot_urdf_malformed() {
    let line = rejects(
        "robot_urdf_malformed",
        &robot(""),
        &[("leg.urdf", b"<robot name=\"leg\"><link name=")],
        "robots[0].urdf",
    );
    assert!(line.contains("not a valid URDF"), "{line}");
}

#[test]
fn robot_mesh_missing() {
    let foot =
        urdf(r#"<collision><geometry><mesh filename="meshes/foot.stl"/></geometry></collision>"#);
    let line = rejects(
        "robot_mesh_missing",
        &robot(""),
        &[("leg.urdf", foot.as_bytes())],
        "robots[0].urdf",
    );
    assert!(
        line.contains("link \"foot\"")
            && line.contains("foot.stl")
            && line.contains("does not exist"),
        "{line}"
    );
}

#[test]
fn robot_mesh_unreadable() {
    let foot = urdf(r#"<collision><geometry><mesh filename="foot.stl"/></geometry></collision>"#);
    let line = rejects(
        "robot_mesh_unreadable",
        &robot(""),
        &[
            ("leg.urdf", foot.as_bytes()),
            ("foot.stl", b"solid nothing here"),
        ],
        "robots[0].urdf",
    );
    assert!(
        line.contains("link \"foot\"") && line.contains("foot.stl"),
        "{line}"
    );
}

#[test]
fn robot_package_not_found() {
    let foot = urdf(
        r#"<collision><geometry><mesh filename="package://nowhere/foot.stl"/></geometry></collision>"#,
    );
    let line = rejects(
        "robot_package_not_found",
        &robot(""),
        &[("leg.urdf", foot.as_bytes())],
        "robots[0].urdf",
    );
    assert!(
        line.contains("package://nowhere/foot.stl") && line.contains("not found"),
        "{line}"
    );
}

#[test]
fn robot_feet_pattern_matches_no_link() {
    let line = rejects(
        "robot_feet_no_match",
        &robot("").replace("feet = [\"foot\"]", "feet = [\"toe_.*\"]"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].feet",
    );
    assert!(
        line.contains("\"toe_.*\" matches no link") && line.contains("base, foot"),
        "{line}"
    );
}

#[test]
fn robot_foot_without_collision() {
    let line = rejects(
        "robot_foot_without_collision",
        &robot(""),
        &[("leg.urdf", urdf("").as_bytes())],
        "robots[0].feet",
    );
    assert!(
        line.contains("foot link \"foot\" has no <collision>"),
        "{line}"
    );
}

#[test]
fn robot_controller_joint_unknown() {
    let line = rejects(
        "robot_controller_joint",
        &robot("[robots.controller]\ntype = \"velocity\"\njoints = [\"knee\"]\nvelocity = 0.1\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].controller.joints[0]",
    );
    assert!(
        line.contains("\"knee\" is not an actuated joint") && line.contains("slide"),
        "{line}"
    );
}

#[test]
fn robot_controller_type_unknown() {
    rejects(
        "robot_controller_type",
        &robot("[robots.controller]\ntype = \"moonwalk\"\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].controller",
    );
}

#[test]
fn robot_gains_negative() {
    rejects(
        "robot_gains_negative",
        &robot("gains = { stiffness = -1.0, damping = 0.5 }\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].gains.stiffness",
    );
}

#[test]
fn robot_position_not_finite() {
    rejects(
        "robot_position_not_finite",
        &robot("").replace("[0.0, 0.0, 0.2]", "[0.0, nan, 0.2]"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].position[1]",
    );
}

#[test]
fn robot_resolution_pattern_matches_no_link() {
    let line = rejects(
        "robot_resolution_pattern",
        &robot("link_resolution = [{ links = \"toe\", edge = 0.002 }]\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].link_resolution",
    );
    assert!(
        line.contains("resolution pattern \"toe\" matches no link"),
        "{line}"
    );
}

#[test]
fn ros2_domain_id_out_of_range() {
    rejects(
        "ros2_domain_id",
        &format!("{}\n[ros2]\ndomain_id = 300\n", robot("")),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "ros2.domain_id",
    );
}

#[test]
fn ros2_unknown_mode() {
    rejects(
        "ros2_mode",
        &format!("{}\n[ros2]\nmode = \"sometimes\"\n", robot("")),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "ros2.mode",
    );
}

#[test]
fn ros2_without_a_robot() {
    let line = rejects(
        "ros2_without_robot",
        &format!("{SPHERE}\n[ros2]\n"),
        &[],
        "ros2",
    );
    assert!(line.contains("no [[robots]]"), "{line}");
}

#[test]
fn ros2_namespace_invalid() {
    rejects(
        "ros2_namespace",
        &format!("{}\n[ros2]\nnamespace = \"lab/1st\"\n", robot("")),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "ros2.namespace",
    );
}

#[test]
fn tolerance_out_of_range() {
    let scene = "[[bodies]]\nname = \"s\"\nshape = \"sphere\"\nradius = 0.02\ntolerance = 0.0\n";
    let line = rejects("tolerance_zero", scene, &[], "bodies[0].tolerance");
    assert!(line.contains("must be in (0, 1)"), "{line}");
    let scene = "[simulation]\ntolerance = 2.0\n";
    rejects("tolerance_world", scene, &[], "simulation.tolerance");
}

#[test]
fn tolerance_and_resolution_together() {
    let scene = "[[bodies]]\nname = \"s\"\nshape = \"sphere\"\nradius = 0.02\nresolution = 0.001\ntolerance = 1e-3\n";
    let line = rejects("tolerance_both", scene, &[], "bodies[0].tolerance");
    assert!(line.contains("not both"), "{line}");
}

#[test]
fn tolerance_on_a_mesh() {
    let scene = "[[bodies]]\nname = \"m\"\nshape = \"mesh\"\nmesh = \"m.stl\"\ntolerance = 1e-3\n";
    let line = rejects("tolerance_mesh", scene, &[], "bodies[0].tolerance");
    assert!(line.contains("used as written"), "{line}");
}

#[test]
fn tolerance_out_of_reach() {
    let scene = "[[bodies]]\nname = \"s\"\nshape = \"sphere\"\nradius = 0.02\ntolerance = 1e-9\n";
    let line = rejects("tolerance_reach", scene, &[], "bodies[0].tolerance");
    assert!(line.contains("not reached below"), "{line}");
}
