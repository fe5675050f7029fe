//! A hostile URDF (a broken link and joint graph, a mass or inertia no rigid
//! body has, numbers rapier cannot hold, a nest that would overflow the
//! parser's stack, a file that is not a regular one) gives one line naming
//! the file and the link, joint or field, exit status 2, and never a panic.
use super::*;

/// A two-link robot: `base` and a `leg` on a revolute joint `hip` about y;
/// `leg_inertial` and `extra` (more links and joints) are spliced in.
fn two_links(leg_inertial: &str, hip: &str, extra: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="r">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <link name="leg">
    {leg_inertial}
    <collision><geometry><box size="0.02 0.02 0.1"/></geometry></collision>
  </link>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="leg"/>
    {hip}
    <limit lower="-1" upper="1" effort="5" velocity="5"/>
  </joint>
  {extra}
</robot>
"#
    )
}

const LEG: &str = r#"<inertial><origin xyz="0 0 -0.05"/><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-5"/></inertial>"#;
const HIP: &str = r#"<origin xyz="0 0 -0.02"/><axis xyz="0 1 0"/>"#;

/// Runs `sandsim force` on a scene of the robot `urdf`; returns the line.
fn refuses(name: &str, urdf: &str) -> String {
    let scene = SCENE;
    let line = rejects(
        name,
        scene,
        &[("r.urdf", urdf.as_bytes())],
        "robots[0].urdf",
    );
    assert!(line.contains("r.urdf"), "{name}: URDF not named: {line}");
    line
}

/// The robot's scene: `r.urdf` at 0.5 m, its foot `leg`.
const SCENE: &str = "[[robots]]\nurdf = \"r.urdf\"\nposition = [0.0, 0.0, 0.5]\nfeet = [\"leg\"]\n";

/// `sandsim force` accepts the robot `urdf`.
fn accepts(name: &str, urdf: &str) {
    let dir = workdir(name);
    std::fs::write(dir.join("r.urdf"), urdf).unwrap();
    std::fs::write(dir.join("world.toml"), SCENE).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .args(["force", "world.toml", "--json"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{name}: {stderr}");
}

#[test]
fn the_two_link_robot_itself_is_accepted() {
    // Every refusal below is of a change to this robot, which is good.
    accepts("two_links_accepted", &two_links(LEG, HIP, ""));
}

#[test]
fn urdf_joint_to_a_link_that_does_not_exist() {
    // The issue's minimal case: one link, one fixed joint to "nope".
    let urdf = r#"<robot name="r"><link name="leg"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
      <joint name="j" type="fixed"><parent link="leg"/><child link="nope"/></joint></robot>"#;
    let line = refuses("urdf_unknown_child", urdf);
    assert!(
        line.contains("joint \"j\": its child link \"nope\" does not exist (links: leg)"),
        "{line}"
    );
}

#[test]
fn urdf_joint_from_a_removed_link() {
    let urdf =
        two_links(LEG, HIP, "").replace("<parent link=\"base\"/>", "<parent link=\"body\"/>");
    let line = refuses("urdf_unknown_parent", &urdf);
    assert!(
        line.contains("joint \"hip\": its parent link \"body\" does not exist"),
        "{line}"
    );
}

#[test]
fn urdf_duplicate_link_names() {
    let extra = format!("<link name=\"leg\">{LEG}</link>");
    let line = refuses("urdf_duplicate_link", &two_links(LEG, HIP, &extra));
    assert!(line.contains("link \"leg\" is declared twice"), "{line}");
}

#[test]
fn urdf_duplicate_joint_names() {
    let extra = format!(
        "<link name=\"toe\">{LEG}</link><joint name=\"hip\" type=\"fixed\"><parent link=\"leg\"/><child link=\"toe\"/></joint>"
    );
    let line = refuses("urdf_duplicate_joint", &two_links(LEG, HIP, &extra));
    assert!(line.contains("joint \"hip\" is declared twice"), "{line}");
}

#[test]
fn urdf_link_with_two_parents() {
    let extra =
        "<joint name=\"again\" type=\"fixed\"><parent link=\"base\"/><child link=\"leg\"/></joint>";
    let line = refuses("urdf_two_parents", &two_links(LEG, HIP, extra));
    assert!(
        line.contains("link \"leg\" is the child of two joints, \"hip\" and \"again\""),
        "{line}"
    );
}

#[test]
fn urdf_joint_from_a_link_to_itself() {
    let extra =
        "<joint name=\"self\" type=\"fixed\"><parent link=\"leg\"/><child link=\"leg\"/></joint>";
    let line = refuses("urdf_self_joint", &two_links(LEG, HIP, extra));
    assert!(
        line.contains("joint \"self\" joins link \"leg\" to itself"),
        "{line}"
    );
}

#[test]
fn urdf_joints_in_a_loop() {
    // base -> leg -> toe -> base: every link has a parent, none is a root.
    let extra = format!(
        "<link name=\"toe\">{LEG}</link>\
         <joint name=\"knee\" type=\"fixed\"><parent link=\"leg\"/><child link=\"toe\"/></joint>\
         <joint name=\"back\" type=\"fixed\"><parent link=\"toe\"/><child link=\"base\"/></joint>"
    );
    let line = refuses("urdf_loop", &two_links(LEG, HIP, &extra));
    assert!(
        line.contains("the joints form a loop through link"),
        "{line}"
    );
}

#[test]
fn urdf_links_in_separate_trees() {
    let extra = format!("<link name=\"spare\">{LEG}</link>");
    let line = refuses("urdf_roots", &two_links(LEG, HIP, &extra));
    assert!(
        line.contains("the links form 2 separate trees, rooted at base, spare"),
        "{line}"
    );
}

#[test]
fn urdf_without_links() {
    let line = refuses("urdf_no_links", "<robot name=\"r\"></robot>");
    assert!(line.contains("the robot has no links"), "{line}");
}

#[test]
fn urdf_nested_50000_deep() {
    // The parser recurses per element: this overflowed its stack (SIGABRT).
    let deep = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<x>".repeat(50_000),
        "</x>".repeat(50_000)
    );
    let line = refuses("urdf_nested", &deep);
    assert!(
        line.contains("elements nested 65 deep, more than the 64 read"),
        "{line}"
    );
}

#[test]
fn urdf_zero_inertia_about_the_joint_axis() {
    // iyy = 0 with the centre of mass below the hip: NaN depths before.
    let leg = LEG.replace("iyy=\"1e-4\"", "iyy=\"0\"");
    let line = refuses("urdf_iyy_zero", &two_links(&leg, HIP, ""));
    assert!(
        line.contains("link \"leg\" inertial: the inertia tensor is not positive definite"),
        "{line}"
    );
}

#[test]
fn urdf_inertia_not_positive_definite() {
    // ixx = iyy = izz = 1e-4 with ixy = 1: the hexapod's base went 1e11 m in 0.3 s before.
    let leg = LEG
        .replace("izz=\"1e-5\"", "izz=\"1e-4\"")
        .replace("ixy=\"0\"", "ixy=\"1\"");
    let line = refuses("urdf_not_pd", &two_links(&leg, HIP, ""));
    assert!(
        line.contains("not positive definite (principal moments -9.999"),
        "{line}"
    );
}

#[test]
fn urdf_inertia_negative() {
    let leg = LEG.replace("ixx=\"1e-4\"", "ixx=\"-1e-4\"");
    let line = refuses("urdf_negative_inertia", &two_links(&leg, HIP, ""));
    assert!(line.contains("not positive definite"), "{line}");
}

#[test]
fn urdf_inertia_no_rigid_body_has() {
    // 1e-5 + 1e-5 < 1e-4 (ixx, izz against iyy): the triangle inequality fails.
    let leg = LEG.replace("ixx=\"1e-4\"", "ixx=\"1e-5\"");
    let line = refuses("urdf_triangle", &two_links(&leg, HIP, ""));
    assert!(
        line.contains("no rigid body has this inertia") && line.contains("1.000000e-4"),
        "{line}"
    );
}

#[test]
fn urdf_inertia_without_mass() {
    let leg = LEG.replace("<mass value=\"0.1\"/>", "<mass value=\"0\"/>");
    let line = refuses("urdf_inertia_no_mass", &two_links(&leg, HIP, ""));
    assert!(line.contains("has inertia but no mass"), "{line}");
}

#[test]
fn urdf_joint_that_moves_no_mass() {
    let line = refuses("urdf_immovable", &two_links("", HIP, ""));
    assert!(line.contains("joint \"hip\" moves no mass"), "{line}");
}

#[test]
fn urdf_joint_rotated_by_1e308() {
    // rapier's f32 made it infinite: NaN rows and exit 0 before.
    let hip = HIP.replace(
        "<origin xyz=\"0 0 -0.02\"/>",
        "<origin xyz=\"0 0 -0.02\" rpy=\"1e308 0 0\"/>",
    );
    let line = refuses("urdf_rpy_huge", &two_links(LEG, &hip, ""));
    assert!(
        line.contains("joint \"hip\" origin rpy: 1e308 is beyond the largest angle (rad), 100"),
        "{line}"
    );
}

#[test]
fn urdf_mass_1e308() {
    let leg = LEG.replace("<mass value=\"0.1\"/>", "<mass value=\"1e308\"/>");
    let line = refuses("urdf_mass_huge", &two_links(&leg, HIP, ""));
    assert!(
        line.contains("link \"leg\" inertial mass: 1e308 is beyond the largest mass (kg), 1000000"),
        "{line}"
    );
}

#[test]
fn urdf_joint_axis_zero() {
    let hip = HIP.replace("0 1 0", "0 0 0");
    let line = refuses("urdf_axis_zero", &two_links(LEG, &hip, ""));
    assert!(
        line.contains("joint \"hip\" axis: must not be zero"),
        "{line}"
    );
}

#[test]
fn urdf_joint_limits_reversed() {
    let urdf =
        two_links(LEG, HIP, "").replace("lower=\"-1\" upper=\"1\"", "lower=\"1\" upper=\"-1\"");
    let line = refuses("urdf_limits_reversed", &urdf);
    assert!(
        line.contains("joint \"hip\" limit: lower 1 is above upper -1"),
        "{line}"
    );
}

#[test]
fn urdf_with_impulse_joints_and_a_link_without_mass() {
    // A massless frame (a camera's, with a visual) on a fixed joint is fine
    // with multibody joints; the loader keeps it as a link of its own.
    let extra = "<link name=\"frame\"><visual><geometry><box size=\"0.01 0.01 0.01\"/></geometry></visual></link><joint name=\"mount\" type=\"fixed\"><parent link=\"leg\"/><child link=\"frame\"/></joint>";
    let urdf = two_links(LEG, HIP, extra);
    accepts("urdf_massless_frame_multibody", &urdf);
    let impulse = format!("{SCENE}joints = \"impulse\"\ncoupling = \"links\"\n");
    let line = rejects(
        "urdf_massless_frame_impulse",
        &impulse,
        &[("r.urdf", urdf.as_bytes())],
        "robots[0].urdf",
    );
    assert!(
        line.contains("link \"frame\" inertial: has no mass: with joints = \"impulse\""),
        "{line}"
    );
}

#[test]
fn urdf_that_is_a_fifo_or_a_device() {
    // Read until memory ran out (/dev/zero) or forever (a FIFO) before.
    let dir = workdir("urdf_fifo_source");
    let fifo = dir.join("pipe.urdf");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    for (name, urdf) in [("dev_zero", "/dev/zero"), ("fifo", fifo.to_str().unwrap())] {
        if name == "fifo" && !made {
            continue;
        }
        let scene = format!(
            "[[robots]]\nurdf = \"{urdf}\"\nposition = [0.0, 0.0, 0.5]\nfeet = [\"leg\"]\n"
        );
        let line = rejects(&format!("urdf_{name}"), &scene, &[], "robots[0].urdf");
        assert!(line.contains("cannot read: not a regular file"), "{line}");
    }
}

#[test]
fn urdf_larger_than_its_limit() {
    // A sparse file: its size is read before any byte.
    let dir = workdir("urdf_large_src");
    let big = dir.join("big.urdf");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(URDF_BYTES_MAX + 1).unwrap();
    let scene = format!(
        "[[robots]]\nurdf = \"{}\"\nposition = [0.0, 0.0, 0.5]\nfeet = [\"leg\"]\n",
        big.display()
    );
    let line = rejects("urdf_large", &scene, &[], "robots[0].urdf");
    assert!(
        line.contains("bytes, more than the 67108864 bytes read at most"),
        "{line}"
    );
}

/// The URDF size limit, 64 MiB (as `sandsim_law::input::URDF_BYTES_MAX`;
/// the message's figure is asserted).
const URDF_BYTES_MAX: u64 = 64 << 20;

#[test]
fn urdf_invalid_utf8_says_where() {
    let urdf = two_links(LEG, HIP, "<!-- \u{0} -->").replace('\u{0}', "\u{1}");
    let mut bytes = urdf.into_bytes();
    let at = bytes.iter().position(|&b| b == 1).unwrap();
    bytes[at] = 0xff;
    let scene = SCENE;
    let line = rejects("urdf_utf8", scene, &[("r.urdf", &bytes)], "robots[0].urdf");
    assert!(
        line.contains(&format!("invalid UTF-8 at line 15, byte {at}")),
        "{line}"
    );
}

#[test]
fn urdf_parser_and_pattern_messages_are_one_line() {
    // An empty <geometry> (the XML parser's two lines) and a feet pattern
    // "(" (the regex crate's four): `rejects` asserts one line.
    let empty = two_links(LEG, HIP, "").replace(
        "<geometry><box size=\"0.02 0.02 0.1\"/></geometry>",
        "<geometry></geometry>",
    );
    refuses("urdf_empty_geometry", &empty);
    let scene = "[[robots]]\nurdf = \"r.urdf\"\nposition = [0.0, 0.0, 0.5]\nfeet = [\"(\"]\n";
    let urdf = two_links(LEG, HIP, "");
    let line = rejects(
        "feet_pattern_paren",
        scene,
        &[("r.urdf", urdf.as_bytes())],
        "robots[0].feet",
    );
    assert!(line.contains("unclosed group"), "{line}");
}

#[test]
fn urdf_names_in_messages_are_cut() {
    // A 1 MB link name was echoed whole.
    let long = "n".repeat(1 << 20);
    let urdf = two_links(LEG, HIP, "").replace(
        "<parent link=\"base\"/>",
        &format!("<parent link=\"{long}\"/>"),
    );
    let line = refuses("urdf_long_name", &urdf);
    assert!(line.len() < 1000, "{} bytes", line.len());
    assert!(
        line.contains("(1048576 characters) does not exist"),
        "{line}"
    );
}

/// A foot whose collision is the mesh `filename`.
fn mesh_foot(filename: &str) -> String {
    two_links(LEG, HIP, "").replace(
        "<box size=\"0.02 0.02 0.1\"/>",
        &format!("<mesh filename=\"{filename}\"/>"),
    )
}

#[test]
fn urdf_foot_mesh_not_closed_names_its_file() {
    // Three faces of a tetrahedron: the message named a collider handle.
    let facet = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        let v = |p: [f64; 3]| format!("vertex {} {} {}\n", p[0], p[1], p[2]);
        format!(
            "facet normal 0 0 0\nouter loop\n{}{}{}endloop\nendfacet\n",
            v(a),
            v(b),
            v(c)
        )
    };
    let (o, x, y, z) = (
        [0.0; 3],
        [0.02, 0.0, 0.0],
        [0.0, 0.02, 0.0],
        [0.0, 0.0, 0.02],
    );
    let stl = format!(
        "solid open\n{}{}{}endsolid open\n",
        facet(o, y, x),
        facet(o, x, z),
        facet(o, z, y)
    );
    let scene = SCENE;
    let line = rejects(
        "urdf_open_foot_mesh",
        scene,
        &[
            ("r.urdf", mesh_foot("open.stl").as_bytes()),
            ("open.stl", stl.as_bytes()),
        ],
        "robots[0].urdf",
    );
    assert!(
        line.contains("link \"leg\": mesh file") && line.contains("open.stl: mesh is not closed"),
        "{line}"
    );
    assert!(!line.contains("ColliderHandle"), "{line}");
}

#[test]
fn urdf_mesh_that_is_a_device() {
    // "/dev/zero does not exist" before: it exists and is not a file.
    let line = refuses("urdf_mesh_dev_zero", &mesh_foot("/dev/zero"));
    assert!(
        line.contains("mesh file /dev/zero: not a regular file"),
        "{line}"
    );
}

#[test]
fn urdf_deep_nest_behind_a_processing_instruction() {
    // RustyXML ends `<?x ? >` at its `>`; a scan that looked for `?>` read
    // the whole nest as one instruction and let it reach the parser.
    let deep = format!("<?x ? ><robot name=\"r\">{}", "<a>".repeat(100_000));
    let line = refuses("urdf_nested_pi", &deep);
    assert!(line.contains("elements nested 65 deep"), "{line}");
}

#[test]
fn urdf_mass_and_inertia_below_what_f32_holds() {
    // Positive definite and triangle-true, but 1e-39 is subnormal in f32:
    // rapier's inverse inertia would be infinite.
    let tiny = LEG
        .replace("ixx=\"1e-4\"", "ixx=\"1e-39\"")
        .replace("iyy=\"1e-4\"", "iyy=\"1e-39\"")
        .replace("izz=\"1e-5\"", "izz=\"1e-39\"");
    let line = refuses("urdf_inertia_tiny", &two_links(&tiny, HIP, ""));
    assert!(
        line.contains("smallest principal moment is below"),
        "{line}"
    );
    let light = LEG.replace("<mass value=\"0.1\"/>", "<mass value=\"1e-50\"/>");
    let line = refuses("urdf_mass_tiny", &two_links(&light, HIP, ""));
    assert!(
        line.contains("mass 1e-50 kg is below the smallest"),
        "{line}"
    );
}

#[test]
fn urdf_with_an_empty_root_on_a_fixed_joint_is_not_welded() {
    // rapier's loader dropped an empty `base_footprint` root and fixed its
    // child to the world: the robot, released 0.5 m up, never fell.
    let extra = "<link name=\"base_footprint\"/><joint name=\"foot_print\" type=\"fixed\"><parent link=\"base_footprint\"/><child link=\"base\"/></joint>";
    let urdf = two_links(LEG, HIP, extra);
    let dir = workdir("urdf_empty_root_falls");
    std::fs::write(dir.join("r.urdf"), urdf).unwrap();
    let scene = format!("[simulation]\nduration = 0.1\n{SCENE}");
    std::fs::write(dir.join("world.toml"), scene).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .args(["run", "world.toml", "--json", "--out", "out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let z = summary["robots"][0]["final_position"][2].as_f64().unwrap();
    // In free fall for 0.1 s from 0.5 m: 0.5 - g t^2 / 2 = 0.451 m (the
    // leg reaches 7 cm below the base: no sand); welded it stays at 0.5.
    assert!((z - 0.451).abs() < 0.002, "{z}");
}
