//! A mesh body's mass properties are those of the mesh itself at uniform
//! density (DESIGN.md §4), not of the convex hull it collides through: an
//! L-shaped prism has its centre of mass inside the L.
use std::path::Path;

/// An L-shaped prism, 1 cm units: the L (0,0) (2,0) (2,1) (1,1) (1,2) (0,2)
/// extruded from z = 0 to 1, as OBJ (polygons, outward winding).
fn l_prism_obj() -> String {
    let l = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ];
    let mut obj = String::new();
    for z in [0.0, 1.0] {
        for (x, y) in l {
            obj += &format!("v {} {} {}\n", x * 0.01, y * 0.01, z * 0.01);
        }
    }
    obj += "f 6 5 4 3 2 1\n"; // bottom, facing -z
    obj += "f 7 8 9 10 11 12\n"; // top, facing +z
    for i in 0..6 {
        let j = (i + 1) % 6;
        obj += &format!("f {} {} {} {}\n", i + 1, j + 1, j + 7, i + 7);
    }
    obj
}

#[test]
fn a_mesh_body_has_the_mass_properties_of_its_mesh() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mesh_mass");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("l.obj"), l_prism_obj()).unwrap();
    let world = dir.join("world.toml");
    std::fs::write(
        &world,
        "[[bodies]]\nname = \"l\"\nshape = \"mesh\"\nmesh = \"l.obj\"\nmass = 0.3\nposition = [0.0, 0.0, 0.5]\n",
    )
    .unwrap();
    let s = sandsim_scene::load(&world).unwrap();
    let sim = sandsim_scene::Sim::build(&s).unwrap();
    let rb = &sim.world().bodies[sim.bodies()[0].handle];
    let mp = rb.mass_properties();
    // f32 storage: 1e-6 relative.
    assert!((rb.mass() - 0.3).abs() < 1e-6, "mass {}", rb.mass());
    // Centre of the L (two unit squares and one): x = y = (2 * 1 + 1 * 0.5) / 3
    // = 0.8333 cm, z = 0.5 cm; the hull's (with the triangle (2,1) (1,2) (1,1))
    // would be at 0.905 cm.
    let com = mp.local_mprops.local_com;
    let expected = [0.25 / 30.0, 0.25 / 30.0, 0.005];
    for k in 0..3 {
        assert!(
            (com[k] - expected[k]).abs() < 1e-7,
            "com {com:?} vs {expected:?}"
        );
    }
}
