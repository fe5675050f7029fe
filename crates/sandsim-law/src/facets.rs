//! Body-frame facet data, precomputed once per mesh in a structure-of-arrays
//! layout that the wrench kernel streams through.

use nalgebra::{Point3, Vector3};

use crate::mesh::{MeshError, MeshReport, TriMesh};

/// A closed, outward-wound triangle mesh in its body frame, with everything the
/// granular kernel needs precomputed per facet.
///
/// Build it from a [`TriMesh`] with [`FacetMesh::new`], which runs
/// [`TriMesh::prepare`] (drops degenerate facets, repairs inconsistent winding,
/// rejects open or inward-wound meshes).
///
/// ```
/// use sandsim_law::{FacetMesh, TriMesh};
/// let facets = FacetMesh::new(TriMesh::sphere(0.02, 0.004).unwrap()).unwrap();
/// assert!(facets.len() > 100);
/// // volume of the inscribed polyhedron, a little below 4/3 pi r^3
/// assert!((facets.volume() / (4.0 / 3.0 * std::f64::consts::PI * 0.02f64.powi(3)) - 1.0).abs() < 0.02);
/// ```
#[derive(Clone, Debug)]
pub struct FacetMesh {
    pub(crate) hot: Hot,
    /// Vertices of each facet (body frame, m), for clipping at the surface.
    pub(crate) corners: Vec<[Point3<f64>; 3]>,
    aabb_min: Point3<f64>,
    aabb_max: Point3<f64>,
    vertices: Vec<Point3<f64>>,
    volume: f64,
    area: f64,
    reach: f64,
    center: Point3<f64>,
    center_radius: f64,
    report: MeshReport,
}

/// Per-facet arrays read on every evaluation (body frame, SI units).
#[derive(Clone, Debug, Default)]
pub(crate) struct Hot {
    /// Centroid, m.
    pub cx: Vec<f64>,
    pub cy: Vec<f64>,
    pub cz: Vec<f64>,
    /// Outward unit normal.
    pub nx: Vec<f64>,
    pub ny: Vec<f64>,
    pub nz: Vec<f64>,
    /// c x n, m (for the normal speed under rotation and the moment).
    pub mx: Vec<f64>,
    pub my: Vec<f64>,
    pub mz: Vec<f64>,
    /// Area, m^2.
    pub area: Vec<f64>,
    /// Largest distance from the centroid to a vertex, m.
    pub radius: Vec<f64>,
    /// Centroidal second moment of area J = integral (r - c)(r - c)^T dA, m^4
    /// (symmetric: xx, yy, zz, xy, xz, yz).
    pub jxx: Vec<f64>,
    pub jyy: Vec<f64>,
    pub jzz: Vec<f64>,
    pub jxy: Vec<f64>,
    pub jxz: Vec<f64>,
    pub jyz: Vec<f64>,
    /// Q_k = (J e_k) x n for k = x, y, z, m^4: `q[3 k + c]` is component c of Q_k,
    /// so that `(J u) x n = sum_k u_k Q_k`.
    pub q: [Vec<f64>; 9],
    /// Vertex spread E = sum over the vertices of d d^T (d = vertex - centroid),
    /// m^2 (xx, yy, zz, xy, xz, yz): along any unit direction a, every vertex
    /// lies within sqrt(a^T E a) of the centroid. Tighter than `radius` for
    /// slivers, which the kernel then keeps on its fast path.
    pub exx: Vec<f64>,
    pub eyy: Vec<f64>,
    pub ezz: Vec<f64>,
    pub exy: Vec<f64>,
    pub exz: Vec<f64>,
    pub eyz: Vec<f64>,
    /// Bounding sphere `[x, y, z, r]` (m) of each run of [`GROUP`] consecutive
    /// facets: a run wholly above the surface is skipped by the kernel.
    pub groups: Vec<[f64; 4]>,
    /// The lane loop's copy of the data above, [`PACK`] facets per pack
    /// (the last one padded with inert facets: zero area, normal and radius).
    pub packs: Vec<Pack>,
}

/// Facets per [`Pack`]: one AVX-512 register, two AVX2 ones.
pub(crate) const PACK: usize = 8;

/// What the lane loop reads of [`PACK`] consecutive facets, in one
/// contiguous block (one memory stream, fixed-size arrays: no bounds checks,
/// nothing the compiler cannot keep in registers).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
pub(crate) struct Pack {
    /// Centroid x, y, z, m.
    pub c: [[f64; PACK]; 3],
    /// Outward unit normal.
    pub n: [[f64; PACK]; 3],
    /// c x n, m.
    pub m: [[f64; PACK]; 3],
    /// Area, m^2.
    pub area: [f64; PACK],
    /// Largest distance from the centroid to a vertex, m.
    pub radius: [f64; PACK],
    /// Q_k (see [`Hot::q`]), m^4.
    pub q: [[f64; PACK]; 9],
    /// 1 for a facet, 0 for padding.
    pub valid: [f64; PACK],
}

/// Facets per bounding group (a multiple of every lane width).
pub(crate) const GROUP: usize = 64;

impl FacetMesh {
    /// Prepares `mesh` (see [`TriMesh::prepare`]) and precomputes the facet data.
    pub fn new(mesh: TriMesh) -> Result<FacetMesh, MeshError> {
        let (mesh, report) = mesh.prepare()?;
        Ok(Self::from_prepared(&mesh, report))
    }

    fn from_prepared(mesh: &TriMesh, report: MeshReport) -> FacetMesh {
        let n = mesh.triangles.len();
        let mut hot = Hot::default();
        for v in [
            &mut hot.cx,
            &mut hot.cy,
            &mut hot.cz,
            &mut hot.nx,
            &mut hot.ny,
            &mut hot.nz,
            &mut hot.area,
            &mut hot.radius,
            &mut hot.jxx,
            &mut hot.jyy,
            &mut hot.jzz,
            &mut hot.jxy,
            &mut hot.jxz,
            &mut hot.jyz,
            &mut hot.mx,
            &mut hot.my,
            &mut hot.mz,
        ] {
            v.reserve_exact(n);
        }
        let mut corners = Vec::with_capacity(n);
        let mut skipped = 0usize;
        let mut volume = 0.0;
        let mut total_area = 0.0;
        for tri in &mesh.triangles {
            let p = [
                mesh.vertices[tri[0] as usize],
                mesh.vertices[tri[1] as usize],
                mesh.vertices[tri[2] as usize],
            ];
            let cross = (p[1] - p[0]).cross(&(p[2] - p[0]));
            let double_area = cross.norm();
            let area = 0.5 * double_area;
            let normal = cross / double_area;
            if double_area.is_nan() || double_area <= 0.0 || !normal.iter().all(|x| x.is_finite()) {
                // A zero-area sliver that prepare() had to keep to stay closed:
                // it carries no force, and its normal is undefined. Skip it.
                skipped += 1;
                continue;
            }
            let c = Point3::from((p[0].coords + p[1].coords + p[2].coords) / 3.0);
            let d = [p[0] - c, p[1] - c, p[2] - c];
            let radius = d.iter().map(|v| v.norm()).fold(0.0, f64::max);
            // integral of (r-c)(r-c)^T over the triangle = A/12 * sum d_i d_i^T (sum d_i = 0).
            let s = area / 12.0;
            let j = |a: usize, b: usize| {
                s * (d[0][a] * d[0][b] + d[1][a] * d[1][b] + d[2][a] * d[2][b])
            };
            hot.cx.push(c.x);
            hot.cy.push(c.y);
            hot.cz.push(c.z);
            hot.nx.push(normal.x);
            hot.ny.push(normal.y);
            hot.nz.push(normal.z);
            hot.area.push(area);
            hot.radius.push(radius);
            let m = c.coords.cross(&normal);
            hot.mx.push(m.x);
            hot.my.push(m.y);
            hot.mz.push(m.z);
            let jm = nalgebra::Matrix3::new(
                j(0, 0),
                j(0, 1),
                j(0, 2),
                j(0, 1),
                j(1, 1),
                j(1, 2),
                j(0, 2),
                j(1, 2),
                j(2, 2),
            );
            for k in 0..3 {
                let qk = jm.column(k).into_owned().cross(&normal);
                for comp in 0..3 {
                    hot.q[3 * k + comp].push(qk[comp]);
                }
            }
            let e = |a: usize, b: usize| d[0][a] * d[0][b] + d[1][a] * d[1][b] + d[2][a] * d[2][b];
            hot.exx.push(e(0, 0));
            hot.eyy.push(e(1, 1));
            hot.ezz.push(e(2, 2));
            hot.exy.push(e(0, 1));
            hot.exz.push(e(0, 2));
            hot.eyz.push(e(1, 2));
            hot.jxx.push(j(0, 0));
            hot.jyy.push(j(1, 1));
            hot.jzz.push(j(2, 2));
            hot.jxy.push(j(0, 1));
            hot.jxz.push(j(0, 2));
            hot.jyz.push(j(1, 2));
            corners.push(p);
            volume += p[0].coords.dot(&p[1].coords.cross(&p[2].coords)) / 6.0;
            total_area += area;
        }
        debug_assert!(skipped <= report.kept_degenerate);
        hot.groups = (0..hot.area.len())
            .step_by(GROUP)
            .map(|start| {
                let end = (start + GROUP).min(hot.area.len());
                let count = (end - start) as f64;
                let c = (start..end).fold(Vector3::zeros(), |a, i| {
                    a + Vector3::new(hot.cx[i], hot.cy[i], hot.cz[i])
                }) / count;
                let r = (start..end)
                    .map(|i| {
                        (Vector3::new(hot.cx[i], hot.cy[i], hot.cz[i]) - c).norm() + hot.radius[i]
                    })
                    .fold(0.0, f64::max);
                [c.x, c.y, c.z, r]
            })
            .collect();
        hot.packs = (0..hot.area.len())
            .step_by(PACK)
            .map(|start| {
                let mut p = Pack::default();
                for j in 0..PACK.min(hot.area.len() - start) {
                    let i = start + j;
                    p.c[0][j] = hot.cx[i];
                    p.c[1][j] = hot.cy[i];
                    p.c[2][j] = hot.cz[i];
                    p.n[0][j] = hot.nx[i];
                    p.n[1][j] = hot.ny[i];
                    p.n[2][j] = hot.nz[i];
                    p.m[0][j] = hot.mx[i];
                    p.m[1][j] = hot.my[i];
                    p.m[2][j] = hot.mz[i];
                    p.area[j] = hot.area[i];
                    p.radius[j] = hot.radius[i];
                    for k in 0..9 {
                        p.q[k][j] = hot.q[k][i];
                    }
                    p.valid[j] = 1.0;
                }
                p
            })
            .collect();
        let mut aabb_min = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut aabb_max = -aabb_min;
        for p in &mesh.vertices {
            aabb_min = aabb_min.inf(p);
            aabb_max = aabb_max.sup(p);
        }
        let center = Point3::from(
            mesh.vertices.iter().map(|p| p.coords).sum::<Vector3<f64>>()
                / mesh.vertices.len().max(1) as f64,
        );
        FacetMesh {
            hot,
            corners,
            aabb_min,
            aabb_max,
            vertices: mesh.vertices.clone(),
            volume,
            area: total_area,
            reach: mesh
                .vertices
                .iter()
                .map(|p| p.coords.norm())
                .fold(0.0, f64::max),
            center,
            center_radius: mesh
                .vertices
                .iter()
                .map(|p| (p - center).norm())
                .fold(0.0, f64::max),
            report,
        }
    }

    /// Number of facets.
    pub fn len(&self) -> usize {
        self.hot.area.len()
    }

    /// Whether there are no facets (never true for a mesh built by [`FacetMesh::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Enclosed volume, m^3.
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// Total surface area, m^2.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Largest distance of a vertex from the body origin, m.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Mean of the vertices (body frame, m): a point fixed in the solid,
    /// whatever body frame describes it.
    pub fn center(&self) -> Point3<f64> {
        self.center
    }

    /// Largest distance of a vertex from [`FacetMesh::center`], m.
    pub fn center_radius(&self) -> f64 {
        self.center_radius
    }

    /// What [`TriMesh::prepare`] did to the input mesh.
    pub fn report(&self) -> &MeshReport {
        &self.report
    }

    /// The mesh vertices in the body frame, m.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// The corners of facet `i` in the body frame, m.
    pub fn facet(&self, i: usize) -> [Point3<f64>; 3] {
        self.corners[i]
    }

    /// The outward unit normal of facet `i` in the body frame.
    pub fn normal(&self, i: usize) -> Vector3<f64> {
        Vector3::new(self.hot.nx[i], self.hot.ny[i], self.hot.nz[i])
    }

    /// Axis-aligned bounding box in the body frame, m: (min, max).
    pub fn aabb(&self) -> (Point3<f64>, Point3<f64>) {
        (self.aabb_min, self.aabb_max)
    }

    /// Largest of `dir . p` over the bounding box, for a direction `dir` in the body frame.
    pub(crate) fn aabb_support(&self, dir: &Vector3<f64>) -> f64 {
        let c = (self.aabb_min.coords + self.aabb_max.coords) * 0.5;
        let h = (self.aabb_max.coords - self.aabb_min.coords) * 0.5;
        dir.dot(&c) + dir.x.abs() * h.x + dir.y.abs() * h.y + dir.z.abs() * h.z
    }

    /// Largest of `dir . p` over the vertices (exact support), for a body-frame direction.
    pub fn support(&self, dir: &Vector3<f64>) -> f64 {
        self.vertices
            .iter()
            .map(|p| dir.dot(&p.coords))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}
