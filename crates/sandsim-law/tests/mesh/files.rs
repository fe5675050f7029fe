//! Mesh files (binary and ASCII STL, Wavefront OBJ) round-trip exactly and
//! every malformed file gives an error naming what is wrong.

use nalgebra::Vector3;
use sandsim_law::mesh::{LoadInfo, MeshError, MeshFormat, TriMesh};

use super::common::meshes::*;
use super::common::rel;
// ---------------------------------------------------------------- STL

#[test]
fn binary_stl_round_trip() {
    // Dyadic sizes are exact in f32, so the round trip is exact.
    let cube = TriMesh::cuboid(Vector3::new(0.5, 0.25, 1.0), 0.125).unwrap();
    let bytes = binary_stl(&cube, b"binary test");
    let (mesh, info) = TriMesh::from_stl_bytes_with_info(&bytes).unwrap();
    assert_eq!(info.format, MeshFormat::StlBinary);
    assert_eq!(mesh.vertices.len(), cube.vertices.len(), "welded back");
    assert_eq!(
        info.merged_vertices,
        3 * cube.triangles.len() - cube.vertices.len()
    );
    assert_eq!(soup(&mesh), soup(&cube));
    let (_, report) = mesh.prepare().unwrap();
    assert_eq!(report.merged_vertices, 0, "already welded");
    // All coordinates are dyadic, so every term is exact; 1e-12 only guards the summation.
    assert!(rel(report.signed_volume, 0.125) < 1e-12);

    // A sphere goes through f32: positions move by up to ~6e-8 relative,
    // so the volume agrees to ~1e-7 relative; 1e-6 bounds that.
    let sphere = TriMesh::sphere(0.3, 0.05).unwrap();
    let (mesh, report) = TriMesh::from_stl_bytes(&binary_stl(&sphere, b""))
        .unwrap()
        .prepare()
        .unwrap();
    assert_eq!(mesh.vertices.len(), sphere.vertices.len());
    assert!(rel(report.signed_volume, sphere.signed_volume()) < 1e-6);
}

#[test]
fn binary_stl_with_solid_header_loads() {
    let cube = TriMesh::cuboid(Vector3::new(1.0, 1.0, 1.0), 0.5).unwrap();
    let bytes = binary_stl(&cube, b"solid exported by some CAD tool");
    let (mesh, info) = TriMesh::from_stl_bytes_with_info(&bytes).unwrap();
    assert_eq!(info.format, MeshFormat::StlBinary);
    assert_eq!(soup(&mesh), soup(&cube));
    // Truncated "solid" binary: reported as truncation, not as an ASCII
    // syntax error.
    let err = TriMesh::from_stl_bytes(&bytes[..bytes.len() - 7]).unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::StlSizeMismatch {
                declared_triangles: 48,
                expected_bytes: 2484,
                actual_bytes: 2477
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("truncated"));
}

#[test]
fn ascii_stl_round_trip() {
    let sphere = TriMesh::sphere(0.3, 0.05).unwrap();
    let text = ascii_stl(&sphere);
    let (mesh, info) = TriMesh::from_stl_bytes_with_info(text.as_bytes()).unwrap();
    assert_eq!(
        info,
        LoadInfo {
            format: MeshFormat::StlAscii,
            merged_vertices: 3 * sphere.triangles.len() - sphere.vertices.len(),
        }
    );
    assert_eq!(soup(&mesh), soup(&sphere), "exact f64 round trip");
    assert_eq!(mesh.vertices.len(), sphere.vertices.len());
    // Upper case keywords, CRLF line ends, a quad loop, two solids and a
    // NaN normal are all accepted.
    let text = "SOLID a\r\nfacet normal nan nan nan\r\nouter loop\r\nvertex 0 0 0\r\n\
                vertex 1 0 0\r\nvertex 1 1 0\r\nvertex 0 1 0\r\nendloop\r\nendfacet\r\nendsolid a\r\n\
                solid b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 0 1\nvertex 1 1 1\n\
                endloop\nendfacet\nendsolid\n";
    let mesh = TriMesh::from_stl_bytes(text.as_bytes()).unwrap();
    assert_eq!(mesh.triangles.len(), 3);
    // A solid name in Latin-1 (not UTF-8) is still ASCII STL.
    let mut latin1 = b"solid Pi\xe8ce".to_vec();
    latin1.extend_from_slice(
        ascii_stl(&sphere)
            .trim_start_matches("solid test part")
            .as_bytes(),
    );
    let (mesh, info) = TriMesh::from_stl_bytes_with_info(&latin1).unwrap();
    assert_eq!(info.format, MeshFormat::StlAscii);
    assert_eq!(soup(&mesh), soup(&sphere));
}

#[test]
fn stl_errors() {
    let cube = TriMesh::cuboid(Vector3::new(1.0, 1.0, 1.0), 1.0).unwrap();
    let bytes = binary_stl(&cube, b"");
    // Truncated binary.
    let err = TriMesh::from_stl_bytes(&bytes[..bytes.len() - 1]).unwrap_err();
    assert!(
        matches!(
            err,
            MeshError::StlSizeMismatch {
                declared_triangles: 12,
                ..
            }
        ),
        "{err}"
    );
    // Header only, cut inside the count.
    assert!(matches!(
        TriMesh::from_stl_bytes(&bytes[..82]),
        Err(MeshError::UnrecognizedStl { bytes: 82 })
    ));
    // Empty and blank input.
    assert!(matches!(
        TriMesh::from_stl_bytes(b""),
        Err(MeshError::EmptyInput { .. })
    ));
    assert!(matches!(
        TriMesh::from_stl_bytes(b" \n "),
        Err(MeshError::EmptyInput { .. })
    ));
    // Garbage: pseudo-random bytes (fixed LCG) and text that is not STL.
    let mut x: u32 = 12345;
    let garbage: Vec<u8> = (0..1000)
        .map(|_| {
            x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
            (x >> 24) as u8
        })
        .collect();
    assert!(TriMesh::from_stl_bytes(&garbage).is_err());
    assert!(matches!(
        TriMesh::from_stl_bytes(&[b'x'; 300]),
        Err(MeshError::UnrecognizedStl { bytes: 300 })
    ));
    // Zero facets.
    let mut empty = vec![0u8; 84];
    empty[..5].copy_from_slice(b"solid");
    assert!(matches!(
        TriMesh::from_stl_bytes(&empty),
        Err(MeshError::NoTriangles)
    ));
    assert!(matches!(
        TriMesh::from_stl_bytes(b"solid x\nendsolid x\n"),
        Err(MeshError::NoTriangles)
    ));
    // ASCII syntax errors carry the line and what was expected.
    let text = ascii_stl(&cube).replacen("vertex", "vertx", 2);
    match TriMesh::from_stl_bytes(text.as_bytes()).unwrap_err() {
        MeshError::Parse {
            line,
            expected,
            found,
            ..
        } => {
            assert_eq!(line, 4);
            assert!(expected.contains("vertex"));
            assert_eq!(found, "`vertx`");
        }
        other => panic!("unexpected {other}"),
    }
    let text = ascii_stl(&cube).replacen("vertex 5e-1", "vertex 5e-1x", 1);
    assert!(matches!(
        TriMesh::from_stl_bytes(text.as_bytes()),
        Err(MeshError::Parse { .. })
    ));
    let text = ascii_stl(&cube);
    let cut = &text[..text.len() / 2];
    assert!(matches!(
        TriMesh::from_stl_bytes(cut.as_bytes()),
        Err(MeshError::Parse { .. })
    ));
    // Non-finite coordinates name the corner (3 * facet + corner).
    let mut bad = bytes.clone();
    let off = 84 + 50 * 2 + 12 + 12 + 4; // facet 2, corner 1, y
    bad[off..off + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    assert!(matches!(
        TriMesh::from_stl_bytes(&bad),
        Err(MeshError::NonFiniteVertex { index: 7 })
    ));
    let text = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex inf 0 0\n\
                vertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
    assert!(matches!(
        TriMesh::from_stl_bytes(text.as_bytes()),
        Err(MeshError::NonFiniteVertex { index: 1 })
    ));
}

// ---------------------------------------------------------------- OBJ

/// Unit cube [0,1]^3 as OBJ quads, mixing every reference form and negative
/// indices, with statements that must be ignored.
const CUBE_OBJ: &str = "# cube\nmtllib cube.mtl\no cube\n\
v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1 1.0\n\
vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\ng faces\nusemtl steel\ns off\n\
f 1 4 3 2\n\
f 5/1 6/2 7/3 8/1\n\
f 1//1 2//1 6//1 5//1\n\
f 2/1/1 3/2/1 7/3/1 6/1/1\n\
f -5 -1 -2 -6   # 3 7 ... written relative: 4 8 7 3\n\
f 1 5 8 4\n\
l 1 2\n";

#[test]
fn obj_with_quads_slashes_and_negative_indices() {
    let mesh = TriMesh::from_obj_str(CUBE_OBJ).unwrap();
    assert_eq!(mesh.vertices.len(), 8);
    assert_eq!(mesh.triangles.len(), 12, "6 quads fan-triangulated");
    // Negative indices are relative to the 8 vertices read so far.
    assert_eq!(mesh.triangles[8], [3, 7, 6]);
    let (_, report) = mesh.prepare().unwrap();
    assert_eq!(report.flipped_triangles, 0);
    // Coordinates 0 and 1 about the box centre 0.5: every term is exact.
    assert!(rel(report.signed_volume, 1.0) < 1e-15, "exact unit cube");
    // Pentagons are fanned too.
    let penta =
        TriMesh::from_obj_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 2 0\nv 0 1 0\nf 1 2 3 4 5\n")
            .unwrap();
    assert_eq!(penta.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
}

#[test]
fn obj_errors() {
    let parse_line = |text: &str| match TriMesh::from_obj_str(text).unwrap_err() {
        MeshError::Parse { line, format, .. } => {
            assert_eq!(format, "OBJ");
            line
        }
        other => panic!("unexpected {other}"),
    };
    assert_eq!(parse_line("v 0 0 0\nv 1 0\nf 1 2 3\n"), 2);
    assert_eq!(
        parse_line("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n"),
        5,
        "out of range"
    );
    assert_eq!(
        parse_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
        4,
        "index 0"
    );
    assert_eq!(
        parse_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n"),
        4,
        "negative too far"
    );
    assert_eq!(parse_line("v 0 0 0\nv 1 0 0\nf 1 2\n"), 3, "two vertices");
    assert_eq!(parse_line("v 0 0 0\nf a/1 b c\n"), 2);
    assert!(matches!(
        TriMesh::from_obj_str(""),
        Err(MeshError::EmptyInput { .. })
    ));
    assert!(matches!(
        TriMesh::from_obj_str("\n  \n"),
        Err(MeshError::EmptyInput { .. })
    ));
    assert!(matches!(
        TriMesh::from_obj_str("v 0 0 0\n"),
        Err(MeshError::NoTriangles)
    ));
    assert!(matches!(
        TriMesh::from_obj_str("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"),
        Err(MeshError::NonFiniteVertex { index: 1 })
    ));
    // Forward references are allowed when the vertex exists by the end.
    assert!(TriMesh::from_obj_str("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").is_ok());
}

#[test]
fn load_by_extension() {
    let cube = TriMesh::cuboid(Vector3::new(0.5, 0.5, 0.5), 0.25).unwrap();
    let stl = temp_path("cube.STL");
    std::fs::write(&stl, binary_stl(&cube, b"solid cube")).unwrap();
    let ascii = temp_path("cube-ascii.stl");
    std::fs::write(&ascii, ascii_stl(&cube)).unwrap();
    let obj = temp_path("cube.obj");
    std::fs::write(&obj, CUBE_OBJ).unwrap();
    let other = temp_path("cube.ply");
    std::fs::write(&other, "ply\n").unwrap();

    let (m, info) = TriMesh::load_with_info(&stl).unwrap();
    assert_eq!(info.format, MeshFormat::StlBinary);
    assert_eq!(soup(&m), soup(&cube));
    let (m, info) = TriMesh::load_with_info(&ascii).unwrap();
    assert_eq!(info.format, MeshFormat::StlAscii);
    assert_eq!(soup(&m), soup(&cube));
    assert_eq!(TriMesh::load(&obj).unwrap().triangles.len(), 12);
    assert!(matches!(
        TriMesh::load(&other),
        Err(MeshError::UnsupportedFormat { .. })
    ));
    let missing = temp_path("missing.stl");
    let err = TriMesh::load(&missing).unwrap_err();
    assert!(matches!(err, MeshError::Io { .. }));
    assert!(err.to_string().contains("missing.stl"));
    let empty = temp_path("empty.obj");
    std::fs::write(&empty, "").unwrap();
    assert!(matches!(
        TriMesh::load(&empty),
        Err(MeshError::EmptyInput { .. })
    ));
    for p in [stl, ascii, obj, other, empty] {
        let _ = std::fs::remove_file(p);
    }
}
