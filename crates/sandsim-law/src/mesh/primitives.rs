//! Generated primitives, all centred on the body origin with their axis on +z.

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

use nalgebra::{Point3, Vector3};

use super::{MeshError, TriMesh, MAX_GENERATED_TRIANGLES};

/// Checks that a length parameter (m) is finite and positive.
fn positive(parameter: &'static str, value: f64) -> Result<f64, MeshError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MeshError::InvalidParameter { parameter, value })
    }
}

/// `max(min, ceil(length / edge))` as a count, or an error naming
/// `edge_length` when it is absurdly large.
fn divisions(length: f64, edge: f64, min: usize) -> Result<usize, MeshError> {
    let n = (length / edge).ceil();
    if n.is_nan() || n > MAX_GENERATED_TRIANGLES as f64 {
        return Err(too_many("edge_length", edge, n));
    }
    Ok((n as usize).max(min))
}

fn too_many(parameter: &'static str, value: f64, triangles: f64) -> MeshError {
    MeshError::TooManyTriangles {
        parameter,
        value,
        triangles,
        limit: MAX_GENERATED_TRIANGLES,
    }
}

/// Rejects a triangle count above the limit (the count is computed in f64 so
/// it cannot overflow).
fn check_count(parameter: &'static str, value: f64, triangles: f64) -> Result<(), MeshError> {
    if triangles > MAX_GENERATED_TRIANGLES as f64 {
        Err(too_many(parameter, value, triangles))
    } else {
        Ok(())
    }
}

/// Unit circle point at angle `2 pi j / n` (j = 0 on +x, counter-clockwise
/// seen from +z).
fn ring_dir(j: usize, n: usize) -> (f64, f64) {
    let (s, c) = (TAU * j as f64 / n as f64).sin_cos();
    (c, s)
}

impl TriMesh {
    /// UV sphere of `radius` (m) centred on the origin, poles on the z axis.
    ///
    /// Latitude rings lie in horizontal planes (so the silhouette seen along
    /// any horizontal direction through a meridian is a ring polygon); there
    /// are `n_lat = max(2, ceil(pi radius / edge_length))` latitude bands and
    /// `n_lon = max(3, ceil(2 pi radius / edge_length))` meridians, the first
    /// through +x, so no arc between neighbouring vertices is longer than
    /// `edge_length` (m). Bands are split into two triangles per quad and the
    /// polar caps are triangle fans around the poles `(0, 0, ±radius)`. All
    /// vertices lie on the sphere (to rounding); for even `n_lat` the equator
    /// is exactly `z = 0`. Triangles: `2 n_lon (n_lat - 1)`.
    ///
    /// # Errors
    /// [`MeshError::InvalidParameter`] for a non-finite or non-positive
    /// `radius` or `edge_length`; [`MeshError::TooManyTriangles`] beyond
    /// [`MAX_GENERATED_TRIANGLES`].
    pub fn sphere(radius: f64, edge_length: f64) -> Result<TriMesh, MeshError> {
        let r = positive("radius", radius)?;
        let edge = positive("edge_length", edge_length)?;
        let n_lat = divisions(PI * r, edge, 2)?;
        let n_lon = divisions(TAU * r, edge, 3)?;
        check_count(
            "edge_length",
            edge,
            2.0 * n_lon as f64 * (n_lat as f64 - 1.0),
        )?;

        let mut vertices = Vec::with_capacity(n_lon * (n_lat - 1) + 2);
        vertices.push(Point3::new(0.0, 0.0, r));
        for i in 1..n_lat {
            // Measure the polar angle from the nearer pole so both hemispheres
            // are mirror images and the equator (2 i = n_lat) is exact.
            let (z, rho) = if 2 * i == n_lat {
                (0.0, r)
            } else {
                let k = i.min(n_lat - i);
                let (s, c) = (PI * k as f64 / n_lat as f64).sin_cos();
                let z = if 2 * i < n_lat { r * c } else { -r * c };
                (z, r * s)
            };
            for j in 0..n_lon {
                let (cx, sy) = ring_dir(j, n_lon);
                vertices.push(Point3::new(rho * cx, rho * sy, z));
            }
        }
        vertices.push(Point3::new(0.0, 0.0, -r));

        let north = 0u32;
        let south = (vertices.len() - 1) as u32;
        let ring = |i: usize, j: usize| (1 + (i - 1) * n_lon + j % n_lon) as u32;
        let mut triangles = Vec::with_capacity(2 * n_lon * (n_lat - 1));
        for j in 0..n_lon {
            triangles.push([north, ring(1, j), ring(1, j + 1)]);
        }
        for i in 1..n_lat - 1 {
            for j in 0..n_lon {
                let (u0, u1) = (ring(i, j), ring(i, j + 1));
                let (l0, l1) = (ring(i + 1, j), ring(i + 1, j + 1));
                triangles.push([u0, l0, l1]);
                triangles.push([u0, l1, u1]);
            }
        }
        for j in 0..n_lon {
            triangles.push([south, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)]);
        }
        Ok(TriMesh {
            vertices,
            triangles,
        })
    }

    /// Circular cylinder of `radius` and `height` (m), axis on z, from
    /// `z = -height/2` to `z = +height/2`.
    ///
    /// The circle is the inscribed regular polygon with
    /// `n = max(3, ceil(2 pi radius / edge_length))` vertices (the first on +x),
    /// so every rim chord is at most `edge_length` (m) and all vertices lie on
    /// the true surface. The side wall is `2 n` triangles spanning the full
    /// height, *not* subdivided vertically: each side facet is flat and the
    /// granular law integrates the (linear) depth over a flat facet exactly,
    /// so subdividing it would add cost but no accuracy. Caps are fans of `n`
    /// triangles around the centre vertices `(0, 0, ±height/2)`.
    ///
    /// # Errors
    /// [`MeshError::InvalidParameter`] for a non-finite or non-positive
    /// `radius`, `height` or `edge_length`; [`MeshError::TooManyTriangles`]
    /// beyond [`MAX_GENERATED_TRIANGLES`].
    pub fn cylinder(radius: f64, height: f64, edge_length: f64) -> Result<TriMesh, MeshError> {
        let r = positive("radius", radius)?;
        let h = positive("height", height)?;
        let edge = positive("edge_length", edge_length)?;
        let n = divisions(TAU * r, edge, 3)?;
        check_count("edge_length", edge, 4.0 * n as f64)?;
        Ok(prism_mesh(n, r, h))
    }

    /// Circular cone of base `radius` and `height` (m), axis on z, apex down.
    ///
    /// The body origin is the midpoint of the axis: the apex is at
    /// `(0, 0, -height/2)` and the base disc at `z = +height/2`. The base circle
    /// is the inscribed polygon with `n = max(3, ceil(2 pi radius /
    /// edge_length))` vertices (the first on +x); the lateral surface is a fan
    /// of `n` flat triangles from the apex (not subdivided along the
    /// generators, for the reason given at [`TriMesh::cylinder`]) and the base
    /// a fan of `n` triangles around `(0, 0, +height/2)`.
    ///
    /// # Errors
    /// [`MeshError::InvalidParameter`] for a non-finite or non-positive
    /// `radius`, `height` or `edge_length`; [`MeshError::TooManyTriangles`]
    /// beyond [`MAX_GENERATED_TRIANGLES`].
    pub fn cone(radius: f64, height: f64, edge_length: f64) -> Result<TriMesh, MeshError> {
        let r = positive("radius", radius)?;
        let h = positive("height", height)?;
        let edge = positive("edge_length", edge_length)?;
        let n = divisions(TAU * r, edge, 3)?;
        check_count("edge_length", edge, 2.0 * n as f64)?;
        Ok(pyramid_mesh(n, r, h))
    }

    /// Rectangular box centred on the origin with full edge lengths `size`
    /// (m) along x, y and z.
    ///
    /// Each face is a grid of `ceil(size_i / edge_length)` (at least 1) equal
    /// cells per direction, two triangles per cell, so grid edges are at most
    /// `edge_length` (m). The shape is exact at any resolution; grid vertices
    /// on face borders are shared, so the surface is closed.
    ///
    /// # Errors
    /// [`MeshError::InvalidParameter`] (naming `size.x`, `size.y`, `size.z` or
    /// `edge_length`) for non-finite or non-positive values;
    /// [`MeshError::TooManyTriangles`] beyond [`MAX_GENERATED_TRIANGLES`].
    pub fn cuboid(size: Vector3<f64>, edge_length: f64) -> Result<TriMesh, MeshError> {
        let s = [
            positive("size.x", size.x)?,
            positive("size.y", size.y)?,
            positive("size.z", size.z)?,
        ];
        let edge = positive("edge_length", edge_length)?;
        let n = [
            divisions(s[0], edge, 1)?,
            divisions(s[1], edge, 1)?,
            divisions(s[2], edge, 1)?,
        ];
        let (nx, ny, nz) = (n[0] as f64, n[1] as f64, n[2] as f64);
        check_count("edge_length", edge, 4.0 * (nx * ny + ny * nz + nz * nx))?;

        let coord = |axis: usize, i: usize| s[axis] * (i as f64 / n[axis] as f64 - 0.5);
        let mut vertices = Vec::new();
        let mut index: HashMap<[usize; 3], u32> = HashMap::new();
        let mut vertex = |g: [usize; 3]| -> u32 {
            *index.entry(g).or_insert_with(|| {
                vertices.push(Point3::new(coord(0, g[0]), coord(1, g[1]), coord(2, g[2])));
                (vertices.len() - 1) as u32
            })
        };
        let mut triangles = Vec::new();
        // For the face normal to +axis, (u, v) are chosen with u x v = +axis.
        for axis in 0..3 {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            for positive_side in [false, true] {
                let w = if positive_side { n[axis] } else { 0 };
                for i in 0..n[u] {
                    for j in 0..n[v] {
                        let mut g = |di: usize, dj: usize| {
                            let mut c = [0; 3];
                            c[axis] = w;
                            c[u] = i + di;
                            c[v] = j + dj;
                            vertex(c)
                        };
                        let (p00, p10, p11, p01) = (g(0, 0), g(1, 0), g(1, 1), g(0, 1));
                        if positive_side {
                            triangles.push([p00, p10, p11]);
                            triangles.push([p00, p11, p01]);
                        } else {
                            triangles.push([p00, p11, p10]);
                            triangles.push([p00, p01, p11]);
                        }
                    }
                }
            }
        }
        Ok(TriMesh {
            vertices,
            triangles,
        })
    }

    /// Right prism over a regular polygon with `sides` vertices on a circle of
    /// circumradius `radius` (m), first vertex on +x, from `z = -height/2` to
    /// `z = +height/2`. An exact polyhedron with the same layout as
    /// [`TriMesh::cylinder`]: `2 sides` side triangles and two centre fans.
    ///
    /// # Errors
    /// [`MeshError::TooFewSides`] for `sides < 3`;
    /// [`MeshError::InvalidParameter`] for a non-finite or non-positive
    /// `radius` or `height`; [`MeshError::TooManyTriangles`] beyond
    /// [`MAX_GENERATED_TRIANGLES`].
    pub fn prism(sides: usize, radius: f64, height: f64) -> Result<TriMesh, MeshError> {
        if sides < 3 {
            return Err(MeshError::TooFewSides { sides });
        }
        let r = positive("radius", radius)?;
        let h = positive("height", height)?;
        check_count("sides", sides as f64, 4.0 * sides as f64)?;
        Ok(prism_mesh(sides, r, h))
    }

    /// Right pyramid over a regular polygon with `sides` vertices on a circle
    /// of circumradius `radius` (m), apex down, in the cone's frame: apex at
    /// `(0, 0, -height/2)`, base at `z = +height/2`, first base vertex on +x.
    /// An exact polyhedron with the same layout as [`TriMesh::cone`].
    ///
    /// # Errors
    /// [`MeshError::TooFewSides`] for `sides < 3`;
    /// [`MeshError::InvalidParameter`] for a non-finite or non-positive
    /// `radius` or `height`; [`MeshError::TooManyTriangles`] beyond
    /// [`MAX_GENERATED_TRIANGLES`].
    pub fn pyramid(sides: usize, radius: f64, height: f64) -> Result<TriMesh, MeshError> {
        if sides < 3 {
            return Err(MeshError::TooFewSides { sides });
        }
        let r = positive("radius", radius)?;
        let h = positive("height", height)?;
        check_count("sides", sides as f64, 2.0 * sides as f64)?;
        Ok(pyramid_mesh(sides, r, h))
    }
}

/// Prism with `n` sides; vertices: bottom ring 0..n, top ring n..2n, bottom
/// centre 2n, top centre 2n+1.
fn prism_mesh(n: usize, r: f64, h: f64) -> TriMesh {
    let z = 0.5 * h;
    let mut vertices = Vec::with_capacity(2 * n + 2);
    for zz in [-z, z] {
        for j in 0..n {
            let (c, s) = ring_dir(j, n);
            vertices.push(Point3::new(r * c, r * s, zz));
        }
    }
    vertices.push(Point3::new(0.0, 0.0, -z));
    vertices.push(Point3::new(0.0, 0.0, z));
    let b = |j: usize| (j % n) as u32;
    let t = |j: usize| (n + j % n) as u32;
    let (cb, ct) = ((2 * n) as u32, (2 * n + 1) as u32);
    let mut triangles = Vec::with_capacity(4 * n);
    for j in 0..n {
        triangles.push([b(j), b(j + 1), t(j + 1)]);
        triangles.push([b(j), t(j + 1), t(j)]);
        triangles.push([ct, t(j), t(j + 1)]);
        triangles.push([cb, b(j + 1), b(j)]);
    }
    TriMesh {
        vertices,
        triangles,
    }
}

/// Pyramid with `n` sides, apex down; vertices: apex 0, base ring 1..=n,
/// base centre n+1.
fn pyramid_mesh(n: usize, r: f64, h: f64) -> TriMesh {
    let z = 0.5 * h;
    let mut vertices = Vec::with_capacity(n + 2);
    vertices.push(Point3::new(0.0, 0.0, -z));
    for j in 0..n {
        let (c, s) = ring_dir(j, n);
        vertices.push(Point3::new(r * c, r * s, z));
    }
    vertices.push(Point3::new(0.0, 0.0, z));
    let ring = |j: usize| (1 + j % n) as u32;
    let centre = (n + 1) as u32;
    let mut triangles = Vec::with_capacity(2 * n);
    for j in 0..n {
        triangles.push([0, ring(j + 1), ring(j)]);
        triangles.push([centre, ring(j), ring(j + 1)]);
    }
    TriMesh {
        vertices,
        triangles,
    }
}
