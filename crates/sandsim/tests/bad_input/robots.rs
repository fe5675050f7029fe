//! A bad robot (URDF missing or malformed, its meshes, patterns, joints,
//! gains, armature) or `[ros2]` table gives one line naming the file and the field,
//! exit status 2.
use super::*;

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
fn robot_controller_key_unknown_or_missing() {
    // Keys of the gait type only; the joints have no default (no robot's
    // joint names are built in).
    rejects(
        "robot_controller_key",
        &robot("[robots.controller]\ntype = \"burrow\"\nram = \"slide\"\nstrok = 0.05\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].controller",
    );
    let line = rejects(
        "robot_controller_missing_joints",
        &robot("[robots.controller]\ntype = \"tripod\"\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].controller",
    );
    assert!(line.contains("tripod_a"), "{line}");
    // `hold` takes no key of its own either.
    let line = rejects(
        "robot_controller_hold_key",
        &robot("[robots.controller]\ntype = \"hold\"\nperiod = 1.0\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].controller",
    );
    assert!(line.contains("period"), "{line}");
}

#[test]
fn robot_coupling_unknown() {
    let line = rejects(
        "robot_coupling_unknown",
        &robot("coupling = \"rigid\"\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].coupling",
    );
    assert!(
        line.contains("rigid") && line.contains("links") && line.contains("multibody"),
        "{line}"
    );
}

#[test]
fn robot_joints_unknown() {
    let line = rejects(
        "robot_joints_unknown",
        &robot("joints = \"soft\"\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].joints",
    );
    assert!(
        line.contains("soft") && line.contains("impulse") && line.contains("multibody"),
        "{line}"
    );
}

#[test]
fn robot_multibody_coupling_without_a_multibody() {
    let line = rejects(
        "robot_multibody_coupling_without_a_multibody",
        &robot("coupling = \"multibody\"\njoints = \"impulse\"\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].coupling",
    );
    assert!(line.contains("coupling = \"links\""), "{line}");
}

#[test]
fn robot_armature_negative() {
    rejects(
        "robot_armature_negative",
        &robot("armature = -0.001\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].armature",
    );
}

#[test]
fn robot_armature_not_finite() {
    rejects(
        "robot_armature_not_finite",
        &robot("armature = { slide = nan }\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].armature.slide",
    );
}

#[test]
fn robot_armature_not_a_number() {
    let line = rejects(
        "robot_armature_not_a_number",
        &robot("armature = \"heavy\"\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].armature",
    );
    assert!(line.contains("a number"), "{line}");
}

#[test]
fn robot_armature_of_a_joint_it_lacks() {
    let line = rejects(
        "robot_armature_of_a_joint_it_lacks",
        &robot("armature = { knee = 0.01 }\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].armature.knee",
    );
    assert!(line.contains("slide"), "{line}");
}

#[test]
fn robot_armature_with_impulse_joints() {
    let line = rejects(
        "robot_armature_with_impulse_joints",
        &robot("joints = \"impulse\"\narmature = 0.01\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].armature",
    );
    assert!(line.contains("multibody"), "{line}");
}

#[test]
fn robot_armature_empty_table() {
    let line = rejects(
        "robot_armature_empty_table",
        &robot("armature = {}\n"),
        &[("leg.urdf", urdf(DISC).as_bytes())],
        "robots[0].armature",
    );
    assert!(line.contains("empty"), "{line}");
}
