//! Helpers shared by the integration tests: an independent convex-hull volume
//! (brute force over point triples, coplanar faces merged), poses, bodies.
#![allow(dead_code)]

pub mod meshes;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sandsim_law::{BodyState, TriMesh};

/// Volume and centroid of the convex hull of `points`, computed independently of the
/// kernel: every plane through three points that has all points on one side is a
/// face; the face polygon is the set of points on that plane, ordered by angle.
pub fn hull_volume_centroid(points: &[Point3<f64>]) -> (f64, Point3<f64>) {
    let (faces, interior) = hull_faces(points);
    let mut volume = 0.0;
    let mut moment = Vector3::zeros();
    for poly in &faces {
        for k in 1..poly.len() - 1 {
            let (a, b, c) = (poly[0], poly[k], poly[k + 1]);
            let v = ((a - interior).cross(&(b - interior)))
                .dot(&(c - interior))
                .abs()
                / 6.0;
            volume += v;
            moment += (interior.coords + a.coords + b.coords + c.coords) / 4.0 * v;
        }
    }
    (volume, Point3::from(moment / volume))
}

/// The faces of the convex hull of `points` as ordered polygons, and an interior point.
pub fn hull_faces(points: &[Point3<f64>]) -> (Vec<Vec<Point3<f64>>>, Point3<f64>) {
    let scale = points
        .iter()
        .map(|p| p.coords.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let eps = 1e-10 * scale;
    let n = points.len();
    let interior = Point3::from(points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n as f64);
    let mut planes: Vec<(Vector3<f64>, f64)> = Vec::new();
    let mut faces = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let normal = (points[j] - points[i]).cross(&(points[k] - points[i]));
                let len = normal.norm();
                if len < 1e-12 * scale * scale {
                    continue;
                }
                let mut nrm = normal / len;
                let mut off = nrm.dot(&points[i].coords);
                if nrm.dot(&interior.coords) > off {
                    nrm = -nrm;
                    off = -off;
                }
                if points.iter().any(|p| nrm.dot(&p.coords) > off + eps) {
                    continue;
                }
                if planes
                    .iter()
                    .any(|(m, o)| (m - nrm).norm() < 1e-9 && (o - off).abs() < eps)
                {
                    continue;
                }
                planes.push((nrm, off));
                let on: Vec<Point3<f64>> = points
                    .iter()
                    .filter(|p| (nrm.dot(&p.coords) - off).abs() <= eps)
                    .copied()
                    .collect();
                faces.push(convex_polygon_in_plane(&on, &nrm));
            }
        }
    }
    (faces, interior)
}

/// The convex hull (ordered boundary, interior points dropped) of coplanar points
/// in the plane with unit normal `normal`: Andrew's monotone chain in 2-D coordinates.
fn convex_polygon_in_plane(points: &[Point3<f64>], normal: &Vector3<f64>) -> Vec<Point3<f64>> {
    let seed = if normal.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = normal.cross(&seed).normalize();
    let e2 = normal.cross(&e1);
    let mut pts: Vec<(f64, f64, Point3<f64>)> = points
        .iter()
        .map(|p| (p.coords.dot(&e1), p.coords.dot(&e2), *p))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross =
        |o: &(f64, f64, Point3<f64>), a: &(f64, f64, Point3<f64>), b: &(f64, f64, Point3<f64>)| {
            (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
        };
    let mut hull: Vec<(f64, f64, Point3<f64>)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64, Point3<f64>)>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for p in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop();
    }
    hull.into_iter().map(|p| p.2).collect()
}

/// A closed outward triangle mesh of the convex hull of points in general position.
pub fn hull_mesh(points: &[Point3<f64>]) -> TriMesh {
    let (faces, interior) = hull_faces(points);
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let index = |p: &Point3<f64>, vertices: &mut Vec<Point3<f64>>| -> u32 {
        if let Some(i) = vertices.iter().position(|q| q == p) {
            i as u32
        } else {
            vertices.push(*p);
            (vertices.len() - 1) as u32
        }
    };
    for poly in &faces {
        for k in 1..poly.len() - 1 {
            let (a, b, c) = (poly[0], poly[k], poly[k + 1]);
            let outward = (b - a).cross(&(c - a)).dot(&(a - interior)) > 0.0;
            let (ia, ib, ic) = (
                index(&a, &mut vertices),
                index(&b, &mut vertices),
                index(&c, &mut vertices),
            );
            triangles.push(if outward { [ia, ib, ic] } else { [ia, ic, ib] });
        }
    }
    TriMesh {
        vertices,
        triangles,
    }
}

/// The part of the convex body with vertices `world_points` below the plane z = `surface`,
/// extended up to that plane: the column between its lower surface and the free surface.
pub fn column_points(
    world_points: &[Point3<f64>],
    surface: f64,
    edges: &[(usize, usize)],
) -> Vec<Point3<f64>> {
    let mut out = Vec::new();
    for p in world_points.iter().filter(|p| p.z <= surface) {
        out.push(*p);
        out.push(Point3::new(p.x, p.y, surface));
    }
    for &(i, j) in edges {
        let (a, b) = (world_points[i], world_points[j]);
        if (a.z - surface) * (b.z - surface) < 0.0 {
            let t = (surface - a.z) / (b.z - a.z);
            out.push(a + (b - a) * t);
        }
    }
    out
}

/// Edges of a triangle mesh (each undirected edge once).
pub fn edges(mesh: &TriMesh) -> Vec<(usize, usize)> {
    let mut e: Vec<(usize, usize)> = mesh
        .triangles
        .iter()
        .flat_map(|t| {
            [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]
                .map(|(a, b)| (a.min(b) as usize, a.max(b) as usize))
        })
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

/// Pose from a translation (m) and roll, pitch, yaw (rad, fixed axes x, y, z).
pub fn pose(t: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// A state moving down at `speed` (m/s).
pub fn descending(world_from_body: Isometry3<f64>, speed: f64) -> BodyState {
    BodyState::translating(world_from_body, Vector3::new(0.0, 0.0, -speed))
}

/// Relative difference |a - b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
