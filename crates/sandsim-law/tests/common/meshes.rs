//! Helpers of the mesh tests: an independent closure check, STL writers,
//! exact volumes and small meshes.

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::path::PathBuf;

use nalgebra::Point3;
use sandsim_law::mesh::TriMesh;

/// Independent closure check: every directed edge occurs exactly once and its
/// reverse occurs too (closed, manifold, consistently wound).
pub fn assert_closed_consistent(mesh: &TriMesh) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &mesh.triangles {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[2] != t[0],
            "repeated index {t:?}"
        );
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(u, v), &n) in &directed {
        assert_eq!(n, 1, "directed edge {u}->{v} used {n} times");
        assert_eq!(directed.get(&(v, u)), Some(&1), "edge {u}->{v} has no twin");
    }
}

/// Binary STL of `mesh` with the given header start (rest zero-padded).
pub fn binary_stl(mesh: &TriMesh, header: &[u8]) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    out[..header.len()].copy_from_slice(header);
    out.extend_from_slice(&(mesh.triangles.len() as u32).to_le_bytes());
    for t in &mesh.triangles {
        out.extend_from_slice(&[0u8; 12]); // normal: ignored by the reader
        for &i in t {
            let p = mesh.vertices[i as usize];
            for c in [p.x, p.y, p.z] {
                out.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0u8; 2]);
    }
    out
}

/// ASCII STL of `mesh`; `{:e}` prints the shortest representation that
/// parses back to the same f64, so the round trip is exact.
pub fn ascii_stl(mesh: &TriMesh) -> String {
    let mut s = String::from("solid test part\n");
    for t in &mesh.triangles {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for &i in t {
            let p = mesh.vertices[i as usize];
            s.push_str(&format!("      vertex {:e} {:e} {:e}\n", p.x, p.y, p.z));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid test part\n");
    s
}

/// Triangles as coordinate triples, for comparing meshes whose vertex
/// numbering differs.
pub fn soup(mesh: &TriMesh) -> Vec<[Point3<f64>; 3]> {
    mesh.triangles
        .iter()
        .map(|t| t.map(|i| mesh.vertices[i as usize]))
        .collect()
}

pub fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("sandsim-mesh-test-{}-{name}", std::process::id()))
}

/// Exact volume of a regular n-gon prism of circumradius r and height h.
pub fn prism_volume(n: usize, r: f64, h: f64) -> f64 {
    0.5 * n as f64 * r * r * (TAU / n as f64).sin() * h
}

/// Edge length that yields exactly `n` segments around a circle of radius r:
/// slightly above 2 pi r / n so that ceil() cannot round up to n + 1.
pub fn edge_for(n: usize, r: f64) -> f64 {
    TAU * r / n as f64 * (1.0 + 1e-9)
}

/// Unit tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward.
pub fn tetrahedron() -> TriMesh {
    TriMesh {
        vertices: vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ],
        triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    }
}

/// Concatenates meshes (no welding).
pub fn union(parts: &[TriMesh]) -> TriMesh {
    let mut out = TriMesh::default();
    for p in parts {
        let base = out.vertices.len() as u32;
        out.vertices.extend_from_slice(&p.vertices);
        out.triangles
            .extend(p.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    out
}

pub fn inverted(mesh: &TriMesh) -> TriMesh {
    TriMesh {
        vertices: mesh.vertices.clone(),
        triangles: mesh.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect(),
    }
}
