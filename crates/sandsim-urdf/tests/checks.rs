//! Every fault the upstream loader would pass over silently is an error of
//! its own, naming the URDF file and the link or pattern at fault; a good
//! description gives its feet as closed meshes.
use std::path::{Path, PathBuf};

use sandsim_law::FacetMesh;
use sandsim_urdf::{describe, UrdfError};

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots")
}

/// The probe leg's URDF with `from` replaced by `to`, written to a fresh
/// folder `name` (with a copy of the foot pad mesh beside it, as `pad.stl`).
fn variant(name: &str, from: &str, to: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("urdf_checks")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(robots().join("probes/probe_leg.urdf")).unwrap();
    assert!(text.contains(from), "{from}");
    let path = dir.join("robot.urdf");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    std::fs::copy(robots().join("probes/foot_pad.stl"), dir.join("pad.stl")).unwrap();
    path
}

fn feet(p: &[&str]) -> Vec<String> {
    p.iter().map(|s| s.to_string()).collect()
}

#[test]
fn the_probe_leg_loads_with_its_foot() {
    let urdf = robots().join("probes/probe_leg.urdf");
    let robot = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap();
    assert_eq!(robot.feet.len(), 1);
    let foot = &robot.feet[0];
    assert_eq!((foot.link.as_str(), foot.parts.len()), ("foot", 1));
    // The package path was resolved to the mesh in robots/probes/.
    let resolved = match &robot.robot.links[foot.link_index].collision[0].geometry {
        sandsim_urdf::urdf_rs::Geometry::Mesh { filename, .. } => PathBuf::from(filename),
        g => panic!("{g:?}"),
    };
    assert_eq!(resolved, robots().join("probes/foot_pad.stl"));
    // The same closed mesh as loaded directly (the 24-gon puck).
    let direct = sandsim_law::TriMesh::load(&resolved).unwrap();
    let a = FacetMesh::new(foot.parts[0].clone()).unwrap();
    let b = FacetMesh::new(direct).unwrap();
    // Bit for bit the same mesh.
    assert!(a.volume() > 0.0 && a.volume() == b.volume());
}

#[test]
fn primitives_and_scales_become_closed_feet() {
    // A box foot with an offset origin, and the pad scaled by 2 in x and mirrored in z.
    let urdf = variant(
        "primitives",
        r#"<collision>
      <geometry><mesh filename="package://probes/foot_pad.stl"/></geometry>
    </collision>"#,
        r#"<collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.01"/></geometry>
    </collision>
    <collision>
      <geometry><mesh filename="pad.stl" scale="2 1 -1"/></geometry>
    </collision>"#,
    );
    let robot = describe(&urdf, &feet(&["fo+t"]), &[robots()], None).unwrap();
    let parts = &robot.feet[0].parts;
    assert_eq!(parts.len(), 2);
    let cube = FacetMesh::new(parts[0].clone()).unwrap();
    // Volume 0.04 * 0.03 * 0.01, centred 1 cm down (rounding only: 1e-12).
    assert!(
        (cube.volume() / 1.2e-5 - 1.0).abs() < 1e-12,
        "{}",
        cube.volume()
    );
    assert!((cube.center().z + 0.01).abs() < 1e-12);
    let pad =
        FacetMesh::new(sandsim_law::TriMesh::load(&robots().join("probes/foot_pad.stl")).unwrap())
            .unwrap();
    let scaled = FacetMesh::new(parts[1].clone()).unwrap();
    // |det| = 2: twice the volume, still outward-wound (positive); rounding only.
    assert!((scaled.volume() / (2.0 * pad.volume()) - 1.0).abs() < 1e-12);
}

fn message(e: &UrdfError) -> String {
    e.to_string()
}

#[test]
fn a_missing_mesh_names_the_link_and_the_file() {
    let urdf = variant(
        "missing",
        "package://probes/foot_pad.stl\"/></geometry>\n    </collision>",
        "gone.stl\"/></geometry>\n    </collision>",
    );
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::MeshMissing { .. }), "{e:?}");
    let m = message(&e);
    assert!(
        m.contains("robot.urdf") && m.contains("\"foot\"") && m.contains("gone.stl"),
        "{m}"
    );
}

#[test]
fn an_unknown_package_lists_where_it_looked() {
    let urdf = variant(
        "package",
        "package://probes/foot_pad.stl\"/></geometry>\n    </collision>",
        "package://nowhere/foot.stl\"/></geometry>\n    </collision>",
    );
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::PackageNotFound { .. }), "{e:?}");
    let m = message(&e);
    assert!(
        m.contains("package://nowhere/foot.stl") && m.contains("nowhere"),
        "{m}"
    );
}

#[test]
fn an_unreadable_mesh_is_an_error_not_a_missing_foot() {
    let urdf = variant(
        "garbage",
        "package://probes/foot_pad.stl\"/></geometry>\n    </collision>",
        "junk.stl\"/></geometry>\n    </collision>",
    );
    std::fs::write(
        urdf.with_file_name("junk.stl"),
        b"solid nothing here\nbroken",
    )
    .unwrap();
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::MeshUnreadable { .. }), "{e:?}");
    assert!(message(&e).contains("junk.stl"));
}

#[test]
fn a_collada_foot_is_refused_with_a_way_out() {
    let urdf = variant(
        "collada",
        "package://probes/foot_pad.stl\"/></geometry>\n    </collision>",
        "foot.dae\"/></geometry>\n    </collision>",
    );
    std::fs::write(urdf.with_file_name("foot.dae"), b"<COLLADA/>").unwrap();
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::MeshUnreadable { .. }), "{e:?}");
    assert!(message(&e).contains("STL or OBJ"));
}

#[test]
fn a_pattern_that_matches_no_link_is_an_error() {
    let urdf = robots().join("probes/probe_leg.urdf");
    let e = describe(&urdf, &feet(&["foot", "toe_.*"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::NoMatch { .. }), "{e:?}");
    let m = message(&e);
    // Whole names: "foo" would not match "foot" either.
    assert!(m.contains("toe_.*") && m.contains("base, foot"), "{m}");
    let e = describe(&urdf, &feet(&["foo"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::NoMatch { .. }), "{e:?}");
}

#[test]
fn an_invalid_pattern_is_an_error() {
    let urdf = robots().join("probes/probe_leg.urdf");
    let e = describe(&urdf, &feet(&["foot_("]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::BadPattern { .. }), "{e:?}");
}

#[test]
fn a_foot_without_collision_geometry_is_an_error() {
    let urdf = variant(
        "no_collision",
        "    <collision>\n      <geometry><mesh filename=\"package://probes/foot_pad.stl\"/></geometry>\n    </collision>\n",
        "",
    );
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::FootWithoutCollision { .. }), "{e:?}");
    assert!(message(&e).contains("\"foot\""));
}

#[test]
fn non_finite_numbers_are_refused_where_they_stand() {
    let urdf = variant(
        "nan",
        "<origin xyz=\"0 0 -0.1\"",
        "<origin xyz=\"0 nan -0.1\"",
    );
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::BadValue { .. }), "{e:?}");
    assert!(
        message(&e).contains("joint \"slide\" origin xyz"),
        "{}",
        message(&e)
    );
    let urdf = variant(
        "negative_size",
        "size=\"0.1 0.1 0.02\"",
        "size=\"0.1 -0.1 0.02\"",
    );
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(
        message(&e).contains("link \"base\" collision[0] geometry"),
        "{}",
        message(&e)
    );
}

#[test]
fn malformed_urdf_and_missing_file() {
    let urdf = variant("malformed", "</robot>", "");
    let e = describe(&urdf, &feet(&["foot"]), &[robots()], None).unwrap_err();
    assert!(matches!(e, UrdfError::Parse { .. }), "{e:?}");
    let e = describe(
        Path::new("/nonexistent/robot.urdf"),
        &feet(&["foot"]),
        &[],
        None,
    )
    .unwrap_err();
    assert!(matches!(e, UrdfError::Read { .. }), "{e:?}");
}
