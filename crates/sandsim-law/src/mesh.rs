//! TEMPORARY stand-in, replaced by the full mesh module.
use nalgebra::{Point3, Vector3};
use std::f64::consts::PI;

#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    pub vertices: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
}
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshReport {}
#[derive(Clone, Debug, thiserror::Error)]
pub enum MeshError {
    #[error("bad {0}")]
    Bad(&'static str),
}
impl TriMesh {
    pub fn prepare(self) -> Result<(TriMesh, MeshReport), MeshError> {
        Ok((self, MeshReport {}))
    }
    pub fn cuboid(s: Vector3<f64>, _e: f64) -> Result<TriMesh, MeshError> {
        let h = s / 2.0;
        let mut v = vec![];
        for i in 0..8 {
            v.push(Point3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            ));
        }
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let mut t = vec![];
        for q in quads {
            t.push([q[0], q[1], q[2]]);
            t.push([q[0], q[2], q[3]]);
        }
        Ok(TriMesh {
            vertices: v,
            triangles: t,
        })
    }
    pub fn cylinder(r: f64, h: f64, e: f64) -> Result<TriMesh, MeshError> {
        let n = ((2.0 * PI * r / e).ceil() as usize).max(3);
        let mut v = vec![
            Point3::new(0.0, 0.0, -h / 2.0),
            Point3::new(0.0, 0.0, h / 2.0),
        ];
        for i in 0..n {
            let a = 2.0 * PI * i as f64 / n as f64;
            v.push(Point3::new(r * a.cos(), r * a.sin(), -h / 2.0));
            v.push(Point3::new(r * a.cos(), r * a.sin(), h / 2.0));
        }
        let mut t = vec![];
        for i in 0..n as u32 {
            let j = (i + 1) % n as u32;
            let (b0, t0, b1, t1) = (2 + 2 * i, 3 + 2 * i, 2 + 2 * j, 3 + 2 * j);
            t.push([0, b1, b0]);
            t.push([1, t0, t1]);
            t.push([b0, b1, t1]);
            t.push([b0, t1, t0]);
        }
        Ok(TriMesh {
            vertices: v,
            triangles: t,
        })
    }
    pub fn cone(r: f64, h: f64, e: f64) -> Result<TriMesh, MeshError> {
        let n = ((2.0 * PI * r / e).ceil() as usize).max(3);
        let mut v = vec![
            Point3::new(0.0, 0.0, -h / 2.0),
            Point3::new(0.0, 0.0, h / 2.0),
        ];
        for i in 0..n {
            let a = 2.0 * PI * i as f64 / n as f64;
            v.push(Point3::new(r * a.cos(), r * a.sin(), h / 2.0));
        }
        let mut t = vec![];
        for i in 0..n as u32 {
            let j = (i + 1) % n as u32;
            t.push([0, 2 + j, 2 + i]);
            t.push([1, 2 + i, 2 + j]);
        }
        Ok(TriMesh {
            vertices: v,
            triangles: t,
        })
    }
    pub fn prism(n: usize, r: f64, h: f64) -> Result<TriMesh, MeshError> {
        Self::cylinder(r, h, 2.0 * PI * r / n as f64 * 1.0000001)
    }
    pub fn pyramid(n: usize, r: f64, h: f64) -> Result<TriMesh, MeshError> {
        Self::cone(r, h, 2.0 * PI * r / n as f64 * 1.0000001)
    }
    pub fn sphere(r: f64, e: f64) -> Result<TriMesh, MeshError> {
        let nl = ((PI * r / e).ceil() as usize).max(2);
        let nm = ((2.0 * PI * r / e).ceil() as usize).max(3);
        let mut v = vec![Point3::new(0.0, 0.0, -r), Point3::new(0.0, 0.0, r)];
        for k in 1..nl {
            let th = PI * k as f64 / nl as f64;
            for i in 0..nm {
                let a = 2.0 * PI * i as f64 / nm as f64;
                v.push(Point3::new(
                    r * th.sin() * a.cos(),
                    r * th.sin() * a.sin(),
                    -r * th.cos(),
                ));
            }
        }
        let idx = |k: usize, i: usize| (2 + (k - 1) * nm + i % nm) as u32;
        let mut t = vec![];
        for i in 0..nm {
            t.push([0, idx(1, i + 1), idx(1, i)]);
            t.push([1, idx(nl - 1, i), idx(nl - 1, i + 1)]);
        }
        for k in 1..nl - 1 {
            for i in 0..nm {
                t.push([idx(k, i), idx(k, i + 1), idx(k + 1, i + 1)]);
                t.push([idx(k, i), idx(k + 1, i + 1), idx(k + 1, i)]);
            }
        }
        Ok(TriMesh {
            vertices: v,
            triangles: t,
        })
    }
}
