//! Skin surface meshes: validated triangle meshes with smooth vertex normals.

use parry3d_f64::math::Point;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{FeatureId, TriMesh};
use thiserror::Error;

use super::spatial::{Pose, Vec3};

/// Why a mesh was rejected.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MeshError {
    /// No vertices or no triangles.
    #[error("the mesh is empty ({vertices} vertices, {triangles} triangles)")]
    Empty {
        /// Vertex count.
        vertices: usize,
        /// Triangle count.
        triangles: usize,
    },
    /// A vertex with NaN or infinite coordinates.
    #[error("vertex {index} has a non-finite coordinate")]
    NonFinite {
        /// Vertex index.
        index: usize,
    },
    /// A triangle naming a vertex that does not exist.
    #[error("triangle {triangle} uses vertex {vertex}, but the mesh has {count} vertices")]
    BadIndex {
        /// Triangle index.
        triangle: usize,
        /// Offending vertex index.
        vertex: u32,
        /// Number of vertices.
        count: usize,
    },
    /// A triangle with (near) zero area.
    #[error("triangle {triangle} is degenerate (area {area:.3e} m²)")]
    Degenerate {
        /// Triangle index.
        triangle: usize,
        /// Its area.
        area: f64,
    },
    /// Too many degenerate triangles to be a surface.
    #[error("{0}")]
    Other(String),
}

/// Triangles smaller than this (m², i.e. 0.01 mm²) are degenerate.
const MIN_AREA: f64 = 1e-8;

/// A closest-point query result on the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The closest point on the surface.
    pub point: Vec3,
    /// Smooth (vertex-interpolated) outward normal there.
    pub normal: Vec3,
    /// Distance from the query point (negative inside, for closed meshes).
    pub distance: f64,
    /// Triangle the point lies on.
    pub triangle: u32,
}

/// A validated skin surface mesh (metres, world frame).
#[derive(Clone)]
pub struct SurfaceMesh {
    mesh: TriMesh,
    vertex_normals: Vec<Vec3>,
}

impl std::fmt::Debug for SurfaceMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "SurfaceMesh({} vertices, {} triangles)",
            self.mesh.vertices().len(),
            self.mesh.indices().len()
        )
    }
}

impl SurfaceMesh {
    /// Build from vertices and triangles, rejecting empty, non-finite, out-of-range and
    /// degenerate input.
    pub fn new(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        if vertices.is_empty() || triangles.is_empty() {
            return Err(MeshError::Empty {
                vertices: vertices.len(),
                triangles: triangles.len(),
            });
        }
        if let Some(index) = vertices
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return Err(MeshError::NonFinite { index });
        }
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&vertex) = tri.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(MeshError::BadIndex {
                    triangle: t,
                    vertex,
                    count: vertices.len(),
                });
            }
            let area = triangle_area(&vertices, tri);
            if area < MIN_AREA {
                return Err(MeshError::Degenerate { triangle: t, area });
            }
        }
        let vertex_normals = vertex_normals(&vertices, &triangles);
        let points = vertices.iter().map(|v| Point::from(*v)).collect();
        let mesh =
            TriMesh::new(points, triangles).map_err(|e| MeshError::Other(format!("{e:?}")))?;
        Ok(SurfaceMesh {
            mesh,
            vertex_normals,
        })
    }

    /// The parry3d mesh, for contact queries.
    pub fn trimesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// Vertices.
    pub fn vertices(&self) -> Vec<Vec3> {
        self.mesh.vertices().iter().map(|p| p.coords).collect()
    }

    /// Triangles.
    pub fn triangles(&self) -> &[[u32; 3]] {
        self.mesh.indices()
    }

    /// Area-weighted vertex normals, one per vertex.
    pub fn vertex_normals(&self) -> &[Vec3] {
        &self.vertex_normals
    }

    /// The closest surface point to `p` with its smooth normal: the vertex normals of the
    /// triangle hit, blended with the point's barycentric weights (Phong normals), so the
    /// normal varies continuously across edges instead of jumping between faces.
    pub fn closest(&self, p: &Vec3) -> SurfacePoint {
        let q = Point::from(*p);
        let (proj, feature) = self.mesh.project_local_point_and_get_feature(&q);
        let tri = match feature {
            FeatureId::Face(f) => f % self.mesh.indices().len() as u32,
            FeatureId::Edge(_) | FeatureId::Vertex(_) | FeatureId::Unknown => {
                self.triangle_near(&proj.point.coords)
            }
        };
        let point = proj.point.coords;
        let normal = self.smooth_normal(tri, &point);
        let d = (p - point).norm();
        let distance = if proj.is_inside { -d } else { d };
        SurfacePoint {
            point,
            normal,
            distance,
            triangle: tri,
        }
    }

    fn triangle_near(&self, p: &Vec3) -> u32 {
        // Edge and vertex features carry no face id; the triangle whose centroid is closest
        // to the projected point is one of those sharing that edge or vertex.
        let v = self.mesh.vertices();
        self.mesh
            .indices()
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let c =
                    (v[t[0] as usize].coords + v[t[1] as usize].coords + v[t[2] as usize].coords)
                        / 3.0;
                (i as u32, (c - p).norm_squared())
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
            .unwrap_or(0)
    }

    fn smooth_normal(&self, tri: u32, p: &Vec3) -> Vec3 {
        let t = self.mesh.indices()[tri as usize];
        let v = self.mesh.vertices();
        let (a, b, c) = (
            v[t[0] as usize].coords,
            v[t[1] as usize].coords,
            v[t[2] as usize].coords,
        );
        let w = barycentric(p, &a, &b, &c);
        let n = self.vertex_normals[t[0] as usize] * w[0]
            + self.vertex_normals[t[1] as usize] * w[1]
            + self.vertex_normals[t[2] as usize] * w[2];
        n.try_normalize(1e-12)
            .unwrap_or_else(|| (b - a).cross(&(c - a)).normalize())
    }

    /// The same mesh moved by a pose.
    pub fn transformed(&self, pose: &Pose) -> SurfaceMesh {
        let vertices = self
            .vertices()
            .iter()
            .map(|v| pose.transform_point(&(*v).into()).coords)
            .collect();
        // A rigid motion keeps every triangle valid.
        SurfaceMesh::new(vertices, self.triangles().to_vec()).unwrap_or_else(|_| self.clone())
    }
}

fn triangle_area(v: &[Vec3], t: &[u32; 3]) -> f64 {
    let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
    0.5 * (b - a).cross(&(c - a)).norm()
}

fn vertex_normals(v: &[Vec3], tris: &[[u32; 3]]) -> Vec<Vec3> {
    let mut n = vec![Vec3::zeros(); v.len()];
    for t in tris {
        let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
        // The cross product's length is twice the area: larger faces weigh more.
        let face = (b - a).cross(&(c - a));
        for &i in t {
            n[i as usize] += face;
        }
    }
    n.into_iter()
        .map(|x| x.try_normalize(1e-15).unwrap_or(Vec3::z()))
        .collect()
}

fn barycentric(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> [f64; 3] {
    let (v0, v1, v2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (v0.dot(&v0), v0.dot(&v1), v1.dot(&v1));
    let (d20, d21) = (v2.dot(&v0), v2.dot(&v1));
    let den = d00 * d11 - d01 * d01;
    if den.abs() < 1e-30 {
        return [1.0 / 3.0; 3];
    }
    let v = (d11 * d20 - d01 * d21) / den;
    let w = (d00 * d21 - d01 * d20) / den;
    [1.0 - v - w, v, w]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let v = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        (v, vec![[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn closest_point_and_normal_on_a_flat_square() {
        let (v, t) = square();
        let m = SurfaceMesh::new(v, t).unwrap();
        let q = m.closest(&Vec3::new(0.3, 0.6, 0.2));
        assert!((q.point - Vec3::new(0.3, 0.6, 0.0)).norm() < 1e-12);
        assert!((q.normal - Vec3::z()).norm() < 1e-12);
        assert!((q.distance - 0.2).abs() < 1e-12);
    }

    #[test]
    fn bad_meshes_are_rejected_with_the_reason() {
        let (mut v, t) = square();
        assert!(matches!(
            SurfaceMesh::new(vec![], t.clone()),
            Err(MeshError::Empty { .. })
        ));
        assert!(matches!(
            SurfaceMesh::new(v.clone(), vec![[0, 1, 9]]),
            Err(MeshError::BadIndex { vertex: 9, .. })
        ));
        assert!(matches!(
            SurfaceMesh::new(v.clone(), vec![[0, 1, 1]]),
            Err(MeshError::Degenerate { .. })
        ));
        v[2].x = f64::NAN;
        assert_eq!(
            SurfaceMesh::new(v, t).unwrap_err(),
            MeshError::NonFinite { index: 2 }
        );
    }
}
